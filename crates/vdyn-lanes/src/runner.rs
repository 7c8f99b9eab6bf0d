//! Many independent runs of one model, integrated in lockstep lanes.
//!
//! A [`Job`] is one run: its parameters, start state, step, length, input and what it does
//! with the states it is shown. The runner ([`run_jobs`]) keeps every lane busy: a lane
//! whose job has ended takes the next job, so runs of different lengths share vectors
//! without waiting for each other. Each lane advances its own step counter with its own step
//! size, and a lane's arithmetic never mixes with another's, so a run's result does not
//! depend on which runs share its vector, on the lane width or on the instruction set.
//!
//! One step of a lane from `t = k·dt`: a fused derivatives-and-outputs call at `(t, x)` (its
//! outputs are those of the state reached by step `k`, shown to [`Job::observe`]), then the
//! three further RK4 stages from one call site (the kernel is inlined twice per lane type,
//! which keeps compile time and instruction cache small). After the step every component is
//! checked in lanes against the job's limits; a lane past them, or not finite, ends with
//! [`End::Left`].

use core::ops::ControlFlow;

use vdyn_model::{Array, LaneModel, Model, Real, Vector};

use crate::dispatch::{run, Isa, LaneTask};

/// One run in a lane.
pub trait Job<M: LaneModel> {
    /// Its parameters.
    fn values(&self) -> &M::Values<f64>;
    /// The state at step 0.
    fn start(&self) -> M::State;
    /// Step size, s.
    fn dt(&self) -> f64;
    /// Steps to take.
    fn steps(&self) -> u64;
    /// The first step whose state [`Job::observe`] is shown.
    fn observe_from(&self) -> u64;
    /// Per component, the value the limits are measured from.
    fn reference(&self) -> &M::State;
    /// Per component, how far it may move from [`Job::reference`] (∞: anywhere finite).
    fn limits(&self) -> &M::State;
    /// Write the input at time `t` into `u`. Called at each stage time once, in increasing
    /// order.
    fn input(&mut self, t: f64, u: &mut M::Input);
    /// The state reached by step `k` (time `t`), with its input and outputs, for every
    /// `k ≥ observe_from()`; `Break` ends the run.
    fn observe(
        &mut self,
        k: u64,
        t: f64,
        x: &M::State,
        u: &M::Input,
        y: &M::Output,
    ) -> ControlFlow<()>;
    /// Whether [`Job::observe`] reads the state (when no lane's job does, the runner does not
    /// copy states out of the lanes at every observed step; `observe` then sees the state of
    /// the last copy).
    fn observes_state(&self) -> bool {
        true
    }
    /// The state after step `k`, which is past the limits: the run ends with [`End::Left`]
    /// next.
    fn left(&mut self, _k: u64, _x: &M::State) {}
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum End {
    /// Every step was taken and every state from `observe_from` on observed.
    Done,
    /// [`Job::observe`] stopped it at step `k`.
    Stopped {
        /// The step.
        k: u64,
    },
    /// The run was stopped from outside before it ended (see [`run_jobs`]).
    Aborted,
    /// After step `k` a component was past its limit or not finite.
    Left {
        /// The step.
        k: u64,
        /// The largest `|x - reference| / limit` (NaN: a component not finite).
        ratio: f64,
        /// The component with that ratio (the first non-finite one for NaN).
        component: usize,
    },
}

/// Run every job of `jobs` in the lanes of `isa` (or the widest available), handing each to
/// `finish` with how it ended, in the order they end. `abort` is asked every
/// [`ABORT_POLL`] steps: once it says yes, every running job ends with [`End::Aborted`] and
/// no further job is taken.
pub fn run_jobs<M, J>(
    isa: Isa,
    jobs: impl Iterator<Item = J>,
    finish: impl FnMut(J, End),
    abort: &dyn Fn() -> bool,
) where
    M: LaneModel,
    J: Job<M>,
{
    run(
        isa,
        Runner {
            jobs,
            finish,
            abort,
            model: core::marker::PhantomData::<fn() -> M>,
        },
    );
}

/// Steps between two questions to `abort`.
pub const ABORT_POLL: u64 = 1024;

struct Runner<'a, M, I, F> {
    jobs: I,
    finish: F,
    abort: &'a dyn Fn() -> bool,
    model: core::marker::PhantomData<fn() -> M>,
}

/// A lane's job and its progress.
struct Lane<J> {
    job: J,
    /// Steps taken.
    k: u64,
    steps: u64,
    dt: f64,
    observe_from: u64,
    /// The state reached by step `k` was shown already.
    observed: bool,
}

impl<J> Lane<J> {
    fn t(&self) -> f64 {
        self.k as f64 * self.dt
    }
}

/// Scalar staging of the lanes' data.
struct Staging<M: Model> {
    u: Vec<M::Input>,
    x: Vec<M::State>,
    y: Vec<M::Output>,
    column: Vec<f64>,
}

impl<M, J, I, F> LaneTask for Runner<'_, M, I, F>
where
    M: LaneModel,
    J: Job<M>,
    I: Iterator<Item = J>,
    F: FnMut(J, End),
{
    type Output = ();

    #[inline(always)]
    fn run<R: Real>(mut self) {
        let n = R::LANES;
        let mut lanes: Vec<Option<Lane<J>>> = (0..n).map(|_| None).collect();
        let mut st = Staging::<M> {
            u: vec![M::Input::zeros(); n],
            x: vec![M::State::zeros(); n],
            y: vec![M::Output::zeros(); n],
            column: vec![0.0; n],
        };
        let zero = R::from(0.0);
        let mut x = M::StateOf::<R>::splat(zero);
        let (mut u, mut u_mid, mut u_end) = (
            M::InputOf::<R>::splat(zero),
            M::InputOf::<R>::splat(zero),
            M::InputOf::<R>::splat(zero),
        );
        let (mut k1, mut y) = (x, M::OutputOf::<R>::splat(zero));
        // Reciprocal limits: the check multiplies (an infinite limit gives 0, and a
        // non-finite component still gives NaN).
        let (mut reference, mut inv_limit) = (x, x);
        let mut values: Option<M::Values<R>> = None;
        let mut ratios = vec![0.0; n];
        // A lane ended since the data was gathered.
        let mut dirty = true;
        let mut polled = 0;
        loop {
            // Idle lanes take new jobs; then every lane's data is gathered again.
            let mut fresh = vec![false; 0];
            for (i, slot) in lanes.iter_mut().enumerate() {
                if slot.is_none() {
                    if let Some(mut job) = self.jobs.next() {
                        st.x[i] = job.start();
                        job.input(0.0, &mut st.u[i]);
                        *slot = Some(Lane {
                            k: 0,
                            steps: job.steps(),
                            dt: job.dt(),
                            observe_from: job.observe_from(),
                            observed: false,
                            job,
                        });
                        fresh.resize(n, false);
                        fresh[i] = true;
                    }
                }
            }
            let Some(first) = lanes.iter().position(Option::is_some) else {
                return;
            };
            if dirty || !fresh.is_empty() {
                dirty = false;
                fresh.resize(n, false);
                // Idle lanes repeat a live lane: valid numbers whose results are ignored.
                let src: Vec<usize> = (0..n)
                    .map(|i| if lanes[i].is_some() { i } else { first })
                    .collect();
                let jobs: Vec<&J> = src
                    .iter()
                    .filter_map(|&s| lanes[s].as_ref().map(|l| &l.job))
                    .collect();
                let vs: Vec<&M::Values<f64>> = jobs.iter().map(|j| j.values()).collect();
                values = Some(M::gather::<R>(&vs));
                for c in 0..M::N_STATE {
                    reference.as_mut()[c] = R::from_fn(|i| jobs[i].reference().as_ref()[c]);
                    inv_limit.as_mut()[c] = R::from_fn(|i| 1.0 / jobs[i].limits().as_ref()[c]);
                    // Running lanes keep their state, new lanes take their start state.
                    x.as_ref()[c].store(&mut st.column);
                    for (i, &f) in fresh.iter().enumerate() {
                        if f {
                            st.column[i] = st.x[i].as_ref()[c];
                        }
                    }
                    let col = &st.column;
                    x.as_mut()[c] = R::from_fn(|i| col[src[i]]);
                }
                for (i, &s) in src.iter().enumerate() {
                    if s != i {
                        st.u[i] = st.u[s];
                    }
                }
            }
            let Some(v) = values.as_ref() else {
                return;
            };
            let t = R::from_fn(|i| lanes[i].as_ref().map_or(0.0, Lane::t));
            let h = R::from_fn(|i| lanes[i].as_ref().map_or(0.0, |l| l.dt));
            let half = R::from(0.5) * h;
            transpose_in::<M, R>(&st.u, &mut u);
            M::derivatives_outputs_in(t, &x, &u, v, &mut k1, &mut y);

            // Show each lane the state its last step reached; end the lanes that are done.
            let mut ended = false;
            if lanes
                .iter()
                .flatten()
                .any(|l| !l.observed && (l.k >= l.observe_from || l.k >= l.steps))
            {
                if lanes.iter().flatten().any(|l| l.job.observes_state()) {
                    scatter::<R>(x.as_ref(), &mut st.x, &mut st.column);
                }
                scatter::<R>(y.as_ref(), &mut st.y, &mut st.column);
                for (i, slot) in lanes.iter_mut().enumerate() {
                    let Some(l) = slot else { continue };
                    if l.observed {
                        continue;
                    }
                    l.observed = true;
                    let mut end = None;
                    if l.k >= l.observe_from {
                        let flow = l.job.observe(l.k, l.t(), &st.x[i], &st.u[i], &st.y[i]);
                        if flow.is_break() {
                            end = Some(End::Stopped { k: l.k });
                        }
                    }
                    if end.is_none() && l.k >= l.steps {
                        end = Some(End::Done);
                    }
                    if let Some(end) = end {
                        if let Some(l) = slot.take() {
                            (self.finish)(l.job, end);
                        }
                        ended = true;
                    }
                }
            }
            if ended {
                // Refill; the survivors repeat this first stage (the same numbers).
                dirty = true;
                continue;
            }

            polled += 1;
            if polled >= ABORT_POLL {
                polled = 0;
                if (self.abort)() {
                    for slot in lanes.iter_mut() {
                        if let Some(l) = slot.take() {
                            (self.finish)(l.job, End::Aborted);
                        }
                    }
                    return;
                }
            }

            // The inputs of the midpoint and the end of the step, then the step.
            for (i, slot) in lanes.iter_mut().enumerate() {
                if let Some(l) = slot {
                    l.job.input(l.t() + 0.5 * l.dt, &mut st.u[i]);
                }
            }
            transpose_in::<M, R>(&st.u, &mut u_mid);
            for (i, slot) in lanes.iter_mut().enumerate() {
                if let Some(l) = slot {
                    l.job.input((l.k + 1) as f64 * l.dt, &mut st.u[i]);
                }
            }
            transpose_in::<M, R>(&st.u, &mut u_end);
            // RK4 from k1: one call site for the three further stages, so the kernel is
            // inlined (and compiled for the instruction set) twice, not four times.
            let h6 = h / R::from(6.0);
            let mut next = x;
            axpy(&mut next, h6, &k1);
            let mut k = k1;
            for (c, us, w) in [(half, &u_mid, 2.0), (half, &u_mid, 2.0), (h, &u_end, 1.0)] {
                let mut stage_x = x;
                axpy(&mut stage_x, c, &k);
                M::derivatives_in(t + c, &stage_x, us, v, &mut k);
                axpy(&mut next, h6 * R::from(w), &k);
            }
            x = next;
            for l in lanes.iter_mut().flatten() {
                l.k += 1;
                l.observed = false;
            }

            // Limits, in lanes: the largest |x - reference| / limit (NaN wins).
            let mut worst = zero;
            for c in 0..M::N_STATE {
                let d = (x.as_ref()[c] - reference.as_ref()[c]).abs() * inv_limit.as_ref()[c];
                worst = R::select_gt(worst, d, worst, d);
            }
            worst.store(&mut ratios);
            // Past the limit, or NaN.
            let past = |i: usize| ratios[i] > 1.0 || ratios[i].is_nan();
            if (0..n).any(|i| lanes[i].is_some() && past(i)) {
                scatter::<R>(x.as_ref(), &mut st.x, &mut st.column);
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if slot.is_some() && past(i) {
                        if let Some(mut l) = slot.take() {
                            let (ratio, component) =
                                furthest::<M>(&st.x[i], l.job.reference(), l.job.limits());
                            l.job.left(l.k, &st.x[i]);
                            (self.finish)(
                                l.job,
                                End::Left {
                                    k: l.k,
                                    ratio,
                                    component,
                                },
                            );
                        }
                    }
                }
                dirty = true;
            }
        }
    }
}

/// The component furthest past its limit: `(ratio, index)`, the first NaN ratio if any.
fn furthest<M: Model>(x: &M::State, reference: &M::State, limits: &M::State) -> (f64, usize) {
    let mut best = (0.0, 0);
    let pairs = x
        .as_ref()
        .iter()
        .zip(reference.as_ref())
        .zip(limits.as_ref());
    for (c, ((x, r), l)) in pairs.enumerate() {
        let ratio = (x - r).abs() / l;
        if ratio.is_nan() {
            return (ratio, c);
        }
        if ratio > best.0 {
            best = (ratio, c);
        }
    }
    best
}

/// `y += a·x`, component by component (the operation order of `vdyn-integrate`'s RK4).
#[inline(always)]
fn axpy<R: Real, S: Array<R>>(y: &mut S, a: R, x: &S) {
    for (y, &x) in y.as_mut().iter_mut().zip(x.as_ref()) {
        *y = *y + a * x;
    }
}

/// Lane inputs into vectors.
#[inline(always)]
fn transpose_in<M: LaneModel, R: Real>(from: &[M::Input], to: &mut M::InputOf<R>) {
    for (c, v) in to.as_mut().iter_mut().enumerate() {
        *v = R::from_fn(|i| from.get(i).map_or(0.0, |u| u.as_ref()[c]));
    }
}

/// Vectors into per-lane records.
#[inline(always)]
fn scatter<R: Real>(from: &[R], to: &mut [impl AsMut<[f64]>], column: &mut [f64]) {
    for (c, v) in from.iter().enumerate() {
        v.store(column);
        for (rec, &val) in to.iter_mut().zip(column.iter()) {
            rec.as_mut()[c] = val;
        }
    }
}
