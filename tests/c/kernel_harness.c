/* Evaluates a generated C kernel on states read from standard input, for the comparison
 * with the Rust kernel (tests/tests/embed_c.rs). Built with -DMODEL=<name> -DPREFIX=<NAME>
 * -DHEADER="<name>.h". Every double travels as the 16 hex digits of its bits.
 *
 * Input lines, answered one output line each:
 *   P <index> <value>   params_set: prints the return code and the equilibrium
 *   M <code>            prints the error message of a code
 *   S <t> <x...> <u...> prints dx, y (separate calls), dx, y (fused), energy, mass matrix
 *   G                   prints the return codes of calls with a null pointer and with a
 *                       NaN road input (derivatives, outputs, fused, equilibrium, mass
 *                       matrix), then 1 if energy gave NaN for both, else 0
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include HEADER

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)
#define F(name) CAT(MODEL, name)
#define K(name) CAT(PREFIX, name)

static double read_bits(char **cursor)
{
    unsigned long long bits = strtoull(*cursor, cursor, 16);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static void put(double v)
{
    unsigned long long bits;
    memcpy(&bits, &v, sizeof bits);
    printf(" %016llx", bits);
}

int main(void)
{
    static char line[1 << 16];
    F(params) p;
    int code = F(params_init)(&p);
    int k;
    printf("%d", code);
    for (k = 0; k < K(N_STATE); k++) put(p.equilibrium[k]);
    printf("\n");
    fflush(stdout);
    while (fgets(line, sizeof line, stdin)) {
        char *c = line + 1;
        if (line[0] == 'P') {
            int index = (int)strtol(c, &c, 10);
            double value = read_bits(&c);
            code = F(params_set)(&p, index, value);
            printf("%d", code);
            for (k = 0; k < K(N_STATE); k++) put(p.equilibrium[k]);
        } else if (line[0] == 'M') {
            printf("%s", F(error_message)((int)strtol(c, &c, 10)));
        } else if (line[0] == 'S') {
            double t = read_bits(&c);
            double x[K(N_STATE)], u[K(N_INPUT) + 1], dx[K(N_STATE)], y[K(N_OUTPUT) + 1];
            double mass[K(N_COORD)][K(N_COORD)];
            int i, j;
            for (k = 0; k < K(N_STATE); k++) x[k] = read_bits(&c);
            for (k = 0; k < K(N_INPUT); k++) u[k] = read_bits(&c);
            F(derivatives)(t, x, u, &p, dx);
            for (k = 0; k < K(N_STATE); k++) put(dx[k]);
            F(outputs)(t, x, u, &p, y);
            for (k = 0; k < K(N_OUTPUT); k++) put(y[k]);
            F(derivatives_outputs)(t, x, u, &p, dx, y);
            for (k = 0; k < K(N_STATE); k++) put(dx[k]);
            for (k = 0; k < K(N_OUTPUT); k++) put(y[k]);
            put(F(energy)(x, u, &p));
            F(mass_matrix)(x, &p, mass);
            for (i = 0; i < K(N_COORD); i++)
                for (j = 0; j < K(N_COORD); j++) put(mass[i][j]);
        } else if (line[0] == 'G') {
            double x[K(N_STATE)], u[K(N_INPUT) + 1], dx[K(N_STATE)], y[K(N_OUTPUT) + 1];
            for (k = 0; k < K(N_STATE); k++) x[k] = p.equilibrium[k];
            for (k = 0; k < K(N_INPUT); k++) u[k] = 0.0;
            printf("%d %d %d %d %d", F(derivatives)(0.0, NULL, u, &p, dx),
                   F(outputs)(0.0, x, u, NULL, y), F(derivatives_outputs)(0.0, x, u, &p, dx, NULL),
                   F(equilibrium)(NULL, x), F(mass_matrix)(x, &p, NULL));
            u[0] = strtod("nan", NULL);
            printf(" %d %d %d", F(derivatives)(0.0, x, u, &p, dx), F(outputs)(0.0, x, u, &p, y),
                   F(derivatives_outputs)(0.0, x, u, &p, dx, y));
            printf(" %d", F(energy)(x, u, &p) != F(energy)(x, u, &p) &&
                              F(energy)(NULL, u, &p) != F(energy)(NULL, u, &p));
            printf(" %d", F(equilibrium)(&p, x));
        } else {
            continue;
        }
        printf("\n");
        fflush(stdout);
    }
    return 0;
}
