/* The quarter car for 1 s over a 50 mm cosine bump at 36 km/h, RK4 at 1 ms from the static
 * equilibrium; prints the wheel load (tire force) at 1 s and its highest value, as
 * examples/rust/quarter_car_wheel_load.rs does through the Rust kernel.
 *
 *     vdyn export --model quarter_car --lang c --out gen
 *     cc -std=c99 -O2 -ffp-contract=off -Igen examples/c/quarter_car_wheel_load.c \
 *        gen/quarter_car.c -lm -o wheel_load && ./wheel_load
 */
#include <math.h>
#include <stdio.h>

#include "quarter_car.h"

#define SPEED 10.0  /* m/s */
#define HEIGHT 0.05 /* m */
#define LENGTH 0.5  /* m */
#define START 2.0   /* m from the wheel at t = 0 */
#define DT 1e-3     /* s */
#define STEPS 1000
#define TAU 6.283185307179586

enum { NS = QUARTER_CAR_N_STATE, NI = QUARTER_CAR_N_INPUT };

/* The road under the wheel at time t: height and rate. */
static void road(double t, double u[NI])
{
    const double s = SPEED * t - START;
    if (s >= 0.0 && s <= LENGTH) {
        const double w = TAU * s / LENGTH;
        u[QUARTER_CAR_H_ROAD] = 0.5 * HEIGHT * (1.0 - cos(w));
        u[QUARTER_CAR_HD_ROAD] = SPEED * (0.5 * HEIGHT * TAU / LENGTH * sin(w));
    } else {
        u[QUARTER_CAR_H_ROAD] = 0.0;
        u[QUARTER_CAR_HD_ROAD] = 0.0;
    }
}

/* One classical RK4 step, with the stage arithmetic of vdyn_integrate::Rk4. */
static void rk4_step(const quarter_car_params *p, double t, double x[NS], double h)
{
    double k1[NS], k2[NS], k3[NS], k4[NS], y[NS], u[NI];
    const double w = h / 6.0;
    int i;
    road(t, u);
    quarter_car_derivatives(t, x, u, p, k1);
    for (i = 0; i < NS; i++) y[i] = x[i] + (0.5 * h * 1.0) * k1[i];
    road(t + 0.5 * h, u);
    quarter_car_derivatives(t + 0.5 * h, y, u, p, k2);
    for (i = 0; i < NS; i++) y[i] = x[i] + (0.5 * h * 1.0) * k2[i];
    quarter_car_derivatives(t + 0.5 * h, y, u, p, k3);
    for (i = 0; i < NS; i++) y[i] = x[i] + (h * 1.0) * k3[i];
    road(t + h, u);
    quarter_car_derivatives(t + h, y, u, p, k4);
    for (i = 0; i < NS; i++) {
        double v = x[i];
        v += (w * 1.0) * k1[i];
        v += (w * 2.0) * k2[i];
        v += (w * 2.0) * k3[i];
        v += (w * 1.0) * k4[i];
        x[i] = v;
    }
}

int main(void)
{
    quarter_car_params p;
    double x[NS], u[NI], y[QUARTER_CAR_N_OUTPUT];
    double peak = -INFINITY;
    int k, code = quarter_car_params_init(&p);
    if (code != QUARTER_CAR_OK) {
        fprintf(stderr, "quarter_car_params_init: %s\n", quarter_car_error_message(code));
        return 1;
    }
    quarter_car_equilibrium(&p, x);
    for (k = 0; k < STEPS; k++) {
        const double t1 = (double)(k + 1) * DT;
        rk4_step(&p, (double)k * DT, x, DT);
        road(t1, u);
        quarter_car_outputs(t1, x, u, &p, y);
        peak = fmax(peak, y[QUARTER_CAR_Y_TIRE_FORCE]);
    }
    printf("wheel load at 1 s: %.9f N\n", y[QUARTER_CAR_Y_TIRE_FORCE]);
    printf("highest wheel load: %.9f N\n", peak);
    return 0;
}
