//! The fixed part of every C source: the scalar helpers and the static-equilibrium Newton
//! solver, line for line the arithmetic of `vdyn_model::math::powi`, `vdyn_model::math::sign`,
//! `vdyn_model::linalg::lu_solve` and `vdyn_model::statics::newton`, so the equilibrium is the
//! same to the bit.

use super::names::Names;
use crate::ir::Unary;
use crate::kernel::{Block, Expr, KernelDesc, Stmt};

fn fill(template: &str, c: &Names) -> String {
    template.replace("{p}", &c.lower).replace("{P}", &c.upper)
}

/// The scalar helpers the model's expressions call (only those, so none is unused).
pub fn helpers(d: &KernelDesc, c: &Names) -> String {
    let blocks = d
        .functions
        .iter()
        .map(|f| &f.block)
        .chain(d.params.derived.iter().map(|(_, b)| b))
        .chain([&d.params.bounds, &d.params.cache]);
    let (mut powi, mut sign) = (false, false);
    for b in blocks {
        visit(b, &mut |e| match e {
            Expr::Powi(_, n) if !matches!(n, 2 | 3) => powi = true,
            Expr::Call(Unary::Sign, _) => sign = true,
            _ => {}
        });
    }
    let mut s = String::new();
    if powi {
        s.push_str(&fill(POWI, c));
    }
    if sign {
        s.push_str(&fill(SIGN, c));
    }
    s
}

/// The static-equilibrium solver; with `levels` (parameters the statics solve for) also its
/// retrying driver `newton_levelled`.
pub fn newton(c: &Names, levels: bool) -> String {
    let mut s = fill(NEWTON, c);
    if levels {
        s.push_str(&fill(NEWTON_LEVELLED, c));
    }
    s
}

/// Call `f` on every expression node of a block.
fn visit(b: &Block, f: &mut dyn FnMut(&Expr)) {
    fn walk(e: &Expr, f: &mut dyn FnMut(&Expr)) {
        f(e);
        match e {
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                walk(a, f);
                walk(b, f);
            }
            Expr::Powf(a, b) => {
                walk(a, f);
                walk(b, f);
            }
            Expr::Neg(a) | Expr::Powi(a, _) | Expr::Call(_, a) => walk(a, f),
            Expr::Select(v) => v.iter().for_each(|e| walk(e, f)),
            Expr::MulAdd(v) | Expr::MulSub(v) | Expr::NegMulAdd(v) => {
                v.iter().for_each(|e| walk(e, f))
            }
            Expr::Const(_) | Expr::Leaf(_) | Expr::Var(_) | Expr::Cache(_) => {}
        }
    }
    for st in &b.stmts {
        match st {
            Stmt::Let { expr, .. } => walk(expr, f),
            Stmt::SinCos { arg, .. } => walk(arg, f),
        }
    }
    b.results.iter().for_each(|e| walk(e, f));
}

const POWI: &str = r#"/* x^n by repeated squaring (vdyn_model::math::powi). */
static double {p}_powi(double x, int n)
{
    double result = 1.0;
    double base = x;
    unsigned k = n < 0 ? 0u - (unsigned)n : (unsigned)n;
    while (k > 0u) {
        if (k & 1u) {
            result *= base;
        }
        base *= base;
        k >>= 1;
    }
    return n < 0 ? 1.0 / result : result;
}

"#;

const SIGN: &str = r#"/* -1, 0 or +1; 0 at 0 and NaN (vdyn_model::math::sign). */
static double {p}_sign(double x)
{
    return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

"#;

const NEWTON: &str = r#"/* Solve a.x = b in place by LU with partial pivoting (vdyn_model::linalg::lu_solve); b
   becomes x, a is destroyed. Returns 0, or 1 when a pivot is below 1e-14 times the largest
   entry (singular). */
static int {p}_lu_solve(double a[{P}_N_STATIC][{P}_N_STATIC], double b[{P}_N_STATIC])
{
    const int n = {P}_N_STATIC;
    double scale = 0.0;
    double tiny;
    int row, col, k;
    for (row = 0; row < n; row++) {
        for (k = 0; k < n; k++) {
            scale = fmax(scale, fabs(a[row][k]));
        }
    }
    tiny = scale * 1e-14;
    for (col = 0; col < n; col++) {
        int pivot = col;
        double pivot_size;
        for (row = col + 1; row < n; row++) {
            if (fabs(a[row][col]) > fabs(a[pivot][col])) {
                pivot = row;
            }
        }
        pivot_size = fabs(a[pivot][col]);
        if (isnan(pivot_size) || pivot_size <= tiny) {
            return 1;
        }
        if (pivot != col) {
            double tmp;
            for (k = 0; k < n; k++) {
                tmp = a[col][k];
                a[col][k] = a[pivot][k];
                a[pivot][k] = tmp;
            }
            tmp = b[col];
            b[col] = b[pivot];
            b[pivot] = tmp;
        }
        for (row = col + 1; row < n; row++) {
            const double factor = a[row][col] / a[col][col];
            if (factor != 0.0) {
                for (k = col; k < n; k++) {
                    a[row][k] -= factor * a[col][k];
                }
                b[row] -= factor * b[col];
            }
        }
    }
    for (col = n - 1; col >= 0; col--) {
        double acc = b[col];
        for (k = col + 1; k < n; k++) {
            acc -= a[col][k] * b[k];
        }
        b[col] = acc / a[col][col];
    }
    return 0;
}

/* Newton's method on the static residual from q (vdyn_model::statics::newton): stops when
   the update is below 1e-14 (1 + |q|inf), at most 50 iterations. The unknowns from `held`
   on stay where they are (vdyn_model::statics::hold_levels); held = N_STATIC solves all.
   Returns {P}_OK or a {P}_E_STATICS_* code. */
static int {p}_newton(const {p}_params *p, double q[{P}_N_STATIC], int held, int *iterations)
{
    double r[{P}_N_STATIC];
    double jac[{P}_N_STATIC][{P}_N_STATIC];
    int iter, i, c;
    for (iter = 1; iter <= 50; iter++) {
        double step = 0.0;
        double size = 0.0;
        {p}_static_residual(q, p, r);
        {p}_static_jacobian(q, p, jac);
        for (i = held; i < {P}_N_STATIC; i++) {
            r[i] = 0.0;
            for (c = 0; c < {P}_N_STATIC; c++) {
                jac[i][c] = 0.0;
                jac[c][i] = 0.0;
            }
            jac[i][i] = 1.0;
        }
        for (i = 0; i < {P}_N_STATIC; i++) {
            if (!isfinite(r[i])) {
                return {P}_E_STATICS_NOT_FINITE;
            }
        }
        if ({p}_lu_solve(jac, r) != 0) {
            return {P}_E_STATICS_SINGULAR;
        }
        for (i = 0; i < {P}_N_STATIC; i++) {
            q[i] -= r[i];
            step = fmax(step, fabs(r[i]));
            size = fmax(size, fabs(q[i]));
        }
        if (!isfinite(step)) {
            return {P}_E_STATICS_NOT_FINITE;
        }
        if (step <= 1e-14 * (1.0 + size)) {
            *iterations = iter;
            return {P}_OK;
        }
    }
    return {P}_E_STATICS_NO_CONVERGENCE;
}
"#;

const NEWTON_LEVELLED: &str = r#"
/* The statics with levels (vdyn_model::statics::newton_levelled): all unknowns from q;
   when that meets a singular Jacobian, the coordinates alone (levels held), then all again
   from there; when that fails too, the first solve's result. */
static int {p}_newton_levelled(const {p}_params *p, double q[{P}_N_STATIC], int *iterations)
{
    double start[{P}_N_STATIC];
    int k, code, first = 0, more = 0;
    for (k = 0; k < {P}_N_STATIC; k++) start[k] = q[k];
    code = {p}_newton(p, q, {P}_N_STATIC, iterations);
    if (code != {P}_E_STATICS_SINGULAR || {P}_N_COORD >= {P}_N_STATIC) return code;
    for (k = 0; k < {P}_N_STATIC; k++) q[k] = start[k];
    if ({p}_newton(p, q, {P}_N_COORD, &first) == {P}_OK
        && {p}_newton(p, q, {P}_N_STATIC, &more) == {P}_OK) {
        *iterations = first + more;
        return {P}_OK;
    }
    for (k = 0; k < {P}_N_STATIC; k++) q[k] = start[k];
    return {p}_newton(p, q, {P}_N_STATIC, iterations);
}
"#;
