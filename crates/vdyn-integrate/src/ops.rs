//! Stage arithmetic on state vectors.

use crate::state::State;

/// `out = x + h·Σ aⱼ·kⱼ`, the terms added in order.
#[inline(always)]
pub(crate) fn lin<S: State>(out: &mut S, x: &S, h: f64, terms: &[(f64, &S)]) {
    let out = out.as_mut();
    out.copy_from_slice(x.as_ref());
    add_terms(out, h, terms);
}

/// `x += h·Σ aⱼ·kⱼ` in place, the terms added in order (the same operations as [`lin`]
/// from a copy of `x`).
#[inline(always)]
pub(crate) fn add_terms<S: State>(out: &mut [f64], h: f64, terms: &[(f64, &S)]) {
    for &(a, k) in terms {
        let ha = h * a;
        for (o, &ki) in out.iter_mut().zip(k.as_ref()) {
            *o += ha * ki;
        }
    }
}
