//! The classical RK4 step on lanes: every lane an independent state.

use vdyn_model::{Array, Real};

/// `out = x + h·Σ aⱼ·kⱼ`, component by component (the same operation order as
/// `vdyn-integrate`'s stage arithmetic).
#[inline(always)]
fn lin<R: Real, S: Array<R>>(out: &mut S, x: &S, h: R, terms: &[(f64, &S)]) {
    let out = out.as_mut();
    out.copy_from_slice(x.as_ref());
    for &(a, k) in terms {
        let ha = h * R::from(a);
        for (o, &ki) in out.iter_mut().zip(k.as_ref()) {
            *o = *o + ha * ki;
        }
    }
}

/// The stage of an RK4 step an evaluation belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The second and third stages, at the midpoint `t + h/2`.
    Mid,
    /// The fourth stage, at `t + h`.
    End,
}

/// Advance every lane of `x` from `t` to `t + h` by one RK4 step; `k1 = f(t, x)` is given
/// (a fused derivatives-and-outputs call at the start of the step computes it), and
/// `f(stage, t, x, dx)` evaluates the others. The stage vectors live on the stack; nothing
/// is allocated.
#[inline(always)]
pub fn rk4_step<R: Real, S: Array<R>>(
    mut f: impl FnMut(Stage, R, &S, &mut S),
    t: R,
    x: &mut S,
    h: R,
    k1: &S,
) {
    let zero = S::splat(R::from(0.0));
    let (mut k2, mut k3, mut k4, mut y) = (zero, zero, zero, zero);
    let half = R::from(0.5) * h;
    lin(&mut y, x, half, &[(1.0, k1)]);
    f(Stage::Mid, t + half, &y, &mut k2);
    lin(&mut y, x, half, &[(1.0, &k2)]);
    f(Stage::Mid, t + half, &y, &mut k3);
    lin(&mut y, x, h, &[(1.0, &k3)]);
    f(Stage::End, t + h, &y, &mut k4);
    let x0 = *x;
    lin(
        x,
        &x0,
        h / R::from(6.0),
        &[(1.0, k1), (2.0, &k2), (2.0, &k3), (1.0, &k4)],
    );
}
