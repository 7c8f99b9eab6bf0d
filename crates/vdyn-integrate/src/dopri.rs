//! Adaptive Dormand–Prince 5(4) with FSAL and PI step-size control.

use core::ops::ControlFlow;

use crate::error::first_non_finite;
use crate::ops::lin;
use crate::state::{assign, State};
use crate::{IntegrateError, Options, Solution, Stats};

// Dormand & Prince (1980), RK5(4)7M.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also row 7 of the tableau: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth- minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Consecutive non-finite trial steps (each 5× shorter) before giving up.
const MAX_NON_FINITE_TRIES: u32 = 20;

/// The step-size controller's memory.
#[derive(Clone, Copy, Debug)]
struct Control {
    /// Next step proposal; 0 until chosen.
    h: f64,
    err_prev: f64,
    rejected_last: bool,
}

impl Control {
    /// Before the first step.
    const START: Control = Control {
        h: 0.0,
        err_prev: 1e-4,
        rejected_last: false,
    };
}

/// The integrator's vectors, made at the first call from the state's length and reused.
#[derive(Clone, Debug)]
struct Work<S> {
    /// The stages `k1 … k7`.
    k: [S; 7],
    /// The stage state, then the error estimate.
    y: S,
    /// The trial step's end state.
    x_new: S,
    /// Where the last step ended and the derivative there (first same as last: the next
    /// step's first stage while the caller continues from exactly that `(t, x)`).
    fsal_x: S,
    fsal_dx: S,
}

impl<S: State> Work<S> {
    fn new(x: &S) -> Self {
        Work {
            k: core::array::from_fn(|_| x.zeros_like()),
            y: x.zeros_like(),
            x_new: x.zeros_like(),
            fsal_x: x.zeros_like(),
            fsal_dx: x.zeros_like(),
        }
    }
}

/// Adaptive explicit Runge–Kutta of order 5 with an embedded order-4 error estimate
/// (Dormand–Prince), as in Hairer's `DOPRI5`: 6 right-hand-side evaluations per step
/// (FSAL), mixed error norm `√(mean((e_i/(atol + rtol·max(|x_i|, |x̃_i|)))²)) ≤ 1`, PI
/// step-size control.
///
/// Output at given times is obtained by stepping exactly to each time
/// ([`advance_to`](Self::advance_to), [`solve_at`](Self::solve_at)), not by dense output:
/// every sample has the full accuracy of a step, at the cost of one shortened step per
/// sample interval when the natural step is longer. The step size and the FSAL derivative
/// carry over between calls. The stage vectors are made at the first call and reused: no
/// step allocates.
#[derive(Clone, Debug)]
pub struct DormandPrince45<S> {
    opts: Options,
    ctl: Control,
    /// The time of the FSAL derivative in `work`, when there is one.
    fsal_t: Option<f64>,
    work: Option<Work<S>>,
    stats: Stats,
}

impl<S: State> DormandPrince45<S> {
    /// A new integrator; fails on invalid options.
    pub fn new(opts: Options) -> Result<Self, IntegrateError> {
        opts.validate()?;
        Ok(DormandPrince45 {
            opts,
            ctl: Control::START,
            fsal_t: None,
            work: None,
            stats: Stats::default(),
        })
    }

    /// The options.
    pub fn options(&self) -> &Options {
        &self.opts
    }

    /// Work done since creation or the last [`reset`](Self::reset).
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The step size the next step will try (0 before the first step).
    pub fn step_size(&self) -> f64 {
        self.ctl.h
    }

    /// Forget the step size, controller memory, FSAL derivative and statistics: call this
    /// before integrating a different right-hand side.
    pub fn reset(&mut self) {
        self.ctl = Control::START;
        self.fsal_t = None;
        self.stats = Stats::default();
    }

    /// Integrate `x' = f(t, x)` from `*t` to exactly `t_end` (`t_end ≥ *t`), updating `t`
    /// and `x`. On error `t` and `x` hold the last accepted step. Returns this call's work.
    pub fn advance_to<F: FnMut(f64, &S, &mut S)>(
        &mut self,
        mut f: F,
        t: &mut f64,
        x: &mut S,
        t_end: f64,
    ) -> Result<Stats, IntegrateError> {
        if !(t.is_finite() && t_end.is_finite() && t_end >= *t) {
            return Err(IntegrateError::InvalidTime { t: *t, t_end });
        }
        if let Some(index) = first_non_finite(x.as_ref()) {
            return Err(IntegrateError::NonFiniteState { t: *t, index });
        }
        let mut st = Stats::default();
        if t_end == *t {
            return Ok(st);
        }
        let w = self.work.get_or_insert_with(|| Work::new(x));
        let [k1, ..] = &mut w.k;
        if self.fsal_t == Some(*t) && same_bits(&w.fsal_x, x) {
            assign(k1, &w.fsal_dx);
        } else {
            f(*t, x, k1);
            st.rhs_evals += 1;
        }
        if let Some(index) = first_non_finite(k1.as_ref()) {
            self.stats += st;
            return Err(IntegrateError::NonFiniteDerivative { t: *t, index });
        }
        if self.ctl.h <= 0.0 {
            self.ctl.h = match self.opts.h_init {
                Some(h) => h,
                None => {
                    st.rhs_evals += 1;
                    initial_step(&self.opts, &mut f, *t, x, w)
                }
            };
        }
        let result = Self::run(&mut self.ctl, self.opts, &mut f, t, x, w, t_end, &mut st);
        assign(&mut w.fsal_x, x);
        let [k1, ..] = &w.k;
        w.fsal_dx.as_mut().copy_from_slice(k1.as_ref());
        self.fsal_t = Some(*t);
        self.stats += st;
        result.map(|()| st)
    }

    /// The step loop of [`advance_to`](Self::advance_to).
    #[allow(clippy::too_many_arguments)]
    fn run<F: FnMut(f64, &S, &mut S)>(
        ctl: &mut Control,
        o: Options,
        f: &mut F,
        t: &mut f64,
        x: &mut S,
        w: &mut Work<S>,
        t_end: f64,
        st: &mut Stats,
    ) -> Result<(), IntegrateError> {
        let expo = 0.2 - 0.75 * o.beta;
        let mut non_finite = 0;
        loop {
            if st.accepted + st.rejected >= o.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t: *t,
                    steps: o.max_steps,
                });
            }
            let natural = ctl.h.min(o.h_max);
            let remaining = t_end - *t;
            let landing = 1.01 * natural >= remaining;
            let h = if landing { remaining } else { natural };
            if h <= 16.0 * f64::EPSILON * t.abs().max(t_end.abs()) && !landing {
                // Shrinking because trial states were non-finite: say so.
                return Err(if non_finite > 0 {
                    non_finite_error(*t + h, &w.x_new, &w.k[6])
                } else {
                    IntegrateError::StepSizeUnderflow { t: *t, h }
                });
            }
            let err = attempt(f, o, *t, x, h, w);
            st.rhs_evals += 6;
            if err <= 1.0 {
                non_finite = 0;
                st.accepted += 1;
                *t = if landing { t_end } else { *t + h };
                assign(x, &w.x_new);
                w.k.swap(0, 6);
                let fac11 = err.powf(expo);
                let fac = (fac11 / ctl.err_prev.powf(o.beta) / o.safety)
                    .clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
                let mut h_new = h / fac;
                if ctl.rejected_last {
                    h_new = h_new.min(h);
                }
                ctl.err_prev = err.max(1e-4);
                ctl.rejected_last = false;
                // A step shortened to land on `t_end` says little about the next one.
                ctl.h = if landing && h < natural {
                    h_new.max(natural)
                } else {
                    h_new
                };
                if landing {
                    return Ok(());
                }
            } else if err.is_finite() {
                st.rejected += 1;
                let fac11 = err.powf(expo);
                ctl.h = h / (fac11 / o.safety).min(1.0 / o.fac_min);
                ctl.rejected_last = true;
            } else {
                // Overflow in a too-long step, or a right-hand side that fails beyond here.
                st.rejected += 1;
                non_finite += 1;
                if non_finite > MAX_NON_FINITE_TRIES {
                    return Err(non_finite_error(*t + h, &w.x_new, &w.k[6]));
                }
                ctl.h = h * o.fac_min;
                ctl.rejected_last = true;
            }
        }
    }

    /// Integrate from `(t0, x0)` and call `observer(t, x)` at each of `times`
    /// (non-decreasing, `≥ t0`; a time equal to `t0` observes the initial state).
    /// The observer can stop the run with `ControlFlow::Break(())`.
    pub fn solve_at<F, I, O>(
        &mut self,
        mut f: F,
        t0: f64,
        x0: S,
        times: I,
        mut observer: O,
    ) -> Result<Solution<S>, IntegrateError>
    where
        F: FnMut(f64, &S, &mut S),
        I: IntoIterator<Item = f64>,
        O: FnMut(f64, &S) -> ControlFlow<()>,
    {
        let (mut t, mut x) = (t0, x0);
        let mut stats = Stats::default();
        for ts in times {
            stats += self.advance_to(&mut f, &mut t, &mut x, ts)?;
            if observer(t, &x).is_break() {
                return Ok(Solution {
                    t,
                    x,
                    stats,
                    stopped: true,
                });
            }
        }
        Ok(Solution {
            t,
            x,
            stats,
            stopped: false,
        })
    }

    /// One step of size `h` without error control (fifth-order solution). Returns the
    /// error-estimate norm (≤ 1 means the step would have been accepted). Evaluates
    /// `f(t, x)` afresh; the adaptive state (step size, FSAL) is left alone.
    pub fn step_fixed<F: FnMut(f64, &S, &mut S)>(
        &mut self,
        mut f: F,
        t: f64,
        x: &mut S,
        h: f64,
    ) -> Result<f64, IntegrateError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(IntegrateError::InvalidStep { h });
        }
        let w = self.work.get_or_insert_with(|| Work::new(x));
        f(t, x, &mut w.k[0]);
        let err = attempt(&mut f, self.opts, t, x, h, w);
        self.stats.accepted += 1;
        self.stats.rhs_evals += 7;
        if let Some(index) = first_non_finite(w.x_new.as_ref()) {
            return Err(IntegrateError::NonFiniteState { t: t + h, index });
        }
        assign(x, &w.x_new);
        Ok(err)
    }
}

/// Hairer's starting step: from the sizes of `x`, `f(t, x)` (in `w.k[0]`) and an estimate
/// of the second derivative, aiming at a first step just within the tolerance.
fn initial_step<S: State, F: FnMut(f64, &S, &mut S)>(
    o: &Options,
    f: &mut F,
    t: f64,
    x: &S,
    w: &mut Work<S>,
) -> f64 {
    let scaled_rms = |v: &S, scale_by: &S| -> f64 {
        let sum: f64 = v
            .as_ref()
            .iter()
            .zip(scale_by.as_ref())
            .map(|(vi, xi)| {
                let r = vi / (o.atol + o.rtol * xi.abs());
                r * r
            })
            .sum();
        (sum / v.as_ref().len().max(1) as f64).sqrt()
    };
    let [k1, k2, ..] = &mut w.k;
    let d0 = scaled_rms(x, x);
    let d1 = scaled_rms(k1, x);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(o.h_max);
    let x1 = &mut w.y;
    lin(x1, x, h0, &[(1.0, &*k1)]);
    f(t + h0, x1, k2);
    for (d, k) in k2.as_mut().iter_mut().zip(k1.as_ref()) {
        *d -= k;
    }
    let d2 = scaled_rms(k2, x) / h0;
    let dm = d1.max(d2);
    let h1 = if dm.is_nan() || dm <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(0.2)
    };
    let h = (100.0 * h0).min(h1).min(o.h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        1e-6_f64.min(o.h_max)
    }
}

/// One Dormand–Prince trial step from `(t, x)` with first stage `k1`: writes the fifth-order
/// solution to `x_new` and `f(t + h, x_new)` to `k7`, and returns the error norm (NaN if
/// anything became non-finite).
#[inline]
fn attempt<S: State, F: FnMut(f64, &S, &mut S)>(
    f: &mut F,
    o: Options,
    t: f64,
    x: &S,
    h: f64,
    w: &mut Work<S>,
) -> f64 {
    let [k1, k2, k3, k4, k5, k6, k7] = &mut w.k;
    let (y, x_new) = (&mut w.y, &mut w.x_new);
    lin(y, x, h, &[(A21, &*k1)]);
    f(t + C2 * h, y, k2);
    lin(y, x, h, &[(A31, &*k1), (A32, &*k2)]);
    f(t + C3 * h, y, k3);
    lin(y, x, h, &[(A41, &*k1), (A42, &*k2), (A43, &*k3)]);
    f(t + C4 * h, y, k4);
    lin(
        y,
        x,
        h,
        &[(A51, &*k1), (A52, &*k2), (A53, &*k3), (A54, &*k4)],
    );
    f(t + C5 * h, y, k5);
    lin(
        y,
        x,
        h,
        &[
            (A61, &*k1),
            (A62, &*k2),
            (A63, &*k3),
            (A64, &*k4),
            (A65, &*k5),
        ],
    );
    f(t + h, y, k6);
    lin(
        x_new,
        x,
        h,
        &[(B1, &*k1), (B3, &*k3), (B4, &*k4), (B5, &*k5), (B6, &*k6)],
    );
    f(t + h, x_new, k7);
    // The error estimate h·Σ (b_j − b̂_j)·k_j, in y (from zero).
    y.as_mut().fill(0.0);
    crate::ops::add_terms(
        y.as_mut(),
        h,
        &[
            (E1, &*k1),
            (E3, &*k3),
            (E4, &*k4),
            (E5, &*k5),
            (E6, &*k6),
            (E7, &*k7),
        ],
    );
    let mut sum = 0.0;
    for ((e, a), b) in y.as_ref().iter().zip(x.as_ref()).zip(x_new.as_ref()) {
        let r = e / (o.atol + o.rtol * a.abs().max(b.abs()));
        sum += r * r;
    }
    (sum / y.as_ref().len().max(1) as f64).sqrt()
}

/// The error for a trial step to `t` whose state `x` or end derivative `dx` is non-finite.
fn non_finite_error<S: State>(t: f64, x: &S, dx: &S) -> IntegrateError {
    match first_non_finite(x.as_ref()) {
        Some(index) => IntegrateError::NonFiniteState { t, index },
        None => IntegrateError::NonFiniteDerivative {
            t,
            index: first_non_finite(dx.as_ref()).unwrap_or(0),
        },
    }
}

/// Bitwise equality of two vectors.
fn same_bits<S: State>(a: &S, b: &S) -> bool {
    a.as_ref()
        .iter()
        .zip(b.as_ref())
        .all(|(p, q)| p.to_bits() == q.to_bits())
}
