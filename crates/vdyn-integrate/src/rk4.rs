//! The classical fourth-order Runge–Kutta method with a fixed step.

use core::ops::ControlFlow;

use crate::error::first_non_finite;
use crate::ops::{add_terms, lin};
use crate::state::State;
use crate::{IntegrateError, Solution, Stats};

/// Classical RK4: four right-hand-side evaluations per step, global error `O(h⁴)`.
/// The stage vectors are made at the first step and reused: no step allocates.
#[derive(Clone, Debug)]
pub struct Rk4<S> {
    /// `k1, k2, k3, k4` and the stage state.
    stages: Option<[S; 5]>,
}

impl<S> Default for Rk4<S> {
    fn default() -> Self {
        Rk4 { stages: None }
    }
}

impl<S: State> Rk4<S> {
    /// A new RK4 stepper.
    pub fn new() -> Self {
        Self::default()
    }

    /// Advance `x` from `t` to `t + h` in one step. Does not check finiteness (see
    /// [`integrate_fixed`], which does).
    #[inline]
    pub fn step<F: FnMut(f64, &S, &mut S)>(&mut self, mut f: F, t: f64, x: &mut S, h: f64) {
        let [k1, k2, k3, k4, y] = self
            .stages
            .get_or_insert_with(|| core::array::from_fn(|_| x.zeros_like()));
        f(t, x, k1);
        lin(y, x, 0.5 * h, &[(1.0, &*k1)]);
        f(t + 0.5 * h, y, k2);
        lin(y, x, 0.5 * h, &[(1.0, &*k2)]);
        f(t + 0.5 * h, y, k3);
        lin(y, x, h, &[(1.0, &*k3)]);
        f(t + h, y, k4);
        add_terms(
            x.as_mut(),
            h / 6.0,
            &[(1.0, &*k1), (2.0, &*k2), (2.0, &*k3), (1.0, &*k4)],
        );
    }
}

/// Integrate `x' = f(t, x)` from `(t0, x0)` with `n_steps` RK4 steps of size `h`.
///
/// `observer(t, x)` sees the initial state and the state after every step; returning
/// `ControlFlow::Break(())` stops early (`Solution::stopped`). Times are `t0 + k·h`
/// (not accumulated, so they do not drift). After each step the state is checked:
/// a non-finite component stops the run with [`IntegrateError::NonFiniteState`].
pub fn integrate_fixed<S, F, O>(
    mut f: F,
    t0: f64,
    x0: S,
    h: f64,
    n_steps: u64,
    mut observer: O,
) -> Result<Solution<S>, IntegrateError>
where
    S: State,
    F: FnMut(f64, &S, &mut S),
    O: FnMut(f64, &S) -> ControlFlow<()>,
{
    if !(h.is_finite() && h > 0.0) {
        return Err(IntegrateError::InvalidStep { h });
    }
    if !t0.is_finite() {
        return Err(IntegrateError::InvalidTime { t: t0, t_end: t0 });
    }
    if let Some(index) = first_non_finite(x0.as_ref()) {
        return Err(IntegrateError::NonFiniteState { t: t0, index });
    }
    let mut rk = Rk4::new();
    let mut x = x0;
    let mut t = t0;
    let mut stats = Stats::default();
    let mut stopped = observer(t, &x).is_break();
    let mut k = 0;
    while !stopped && k < n_steps {
        rk.step(&mut f, t, &mut x, h);
        k += 1;
        t = t0 + k as f64 * h;
        stats.accepted += 1;
        stats.rhs_evals += 4;
        if let Some(index) = first_non_finite(x.as_ref()) {
            return Err(IntegrateError::NonFiniteState { t, index });
        }
        stopped = observer(t, &x).is_break();
    }
    Ok(Solution {
        t,
        x,
        stats,
        stopped,
    })
}
