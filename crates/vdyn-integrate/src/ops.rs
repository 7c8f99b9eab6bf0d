//! Stage arithmetic on fixed-size vectors.

use vdyn_model::Vector;

/// `out = x + h·Σ a_j·k_j`, component by component. The term list lives on the caller's
/// stack; with constant coefficients the loop is unrolled and vectorised after inlining.
#[inline(always)]
pub(crate) fn lin<S: Vector>(out: &mut S, x: &S, h: f64, terms: &[(f64, &S)]) {
    let out = out.as_mut();
    out.copy_from_slice(x.as_ref());
    for &(a, k) in terms {
        let ha = h * a;
        for (o, &ki) in out.iter_mut().zip(k.as_ref()) {
            *o += ha * ki;
        }
    }
}
