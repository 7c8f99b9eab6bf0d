//! Many independent runs of one model, integrated in lockstep lanes.
//!
//! A [`Job`] is one run: its parameters, start state, step, length, input and what it does
//! with the states it is shown. The runner ([`run_jobs`]) keeps every lane busy: a lane
//! whose job has ended takes the next job, so runs of different lengths share vectors
//! without waiting for each other. Each lane advances its own step counter with its own step
//! size, and a lane's arithmetic never mixes with another's, so a run's result does not
//! depend on which runs share its vector, on the lane width or on the instruction set.
//!
//! The model is a value: its kernel ABI table ([`ModelAbi`]), whose lane entry points for
//! the chosen instruction set the runner calls through function pointers. So the runner is
//! compiled once per lane type, not once per model, and any model that fills the table (a
//! generated module, or a spec compiled at run time) runs in it.
//!
//! One step of a lane from `t = k·dt`: a fused derivatives-and-outputs call at `(t, x)` (its
//! outputs are those of the state reached by step `k`, shown to [`Job::observe`]), then the
//! three further RK4 stages. After the step every component is checked in lanes against
//! the job's limits; a lane past them, or not finite, ends with [`End::Left`].

use core::ops::ControlFlow;

use vdyn_model::abi::{LaneFns, SizeMismatch};
use vdyn_model::isa::{run, Isa, LaneTask};
use vdyn_model::{ModelAbi, Real};
use vdyn_road::{FadedRoad, LaneRoads, RoadInput};

/// One run in a lane. Every buffer it hands over or is shown has the model's size: values
/// `n_values`, states `n_state`, inputs `n_input`, outputs `n_output` (a job whose buffers do
/// not is ended with [`End::Mismatch`] before it starts).
pub trait Job {
    /// Its kernel values (parameters, ride deflections, cache: `vdyn_model::abi`).
    fn values(&self) -> &[f64];
    /// The state at step 0.
    fn start(&self) -> &[f64];
    /// Step size, s.
    fn dt(&self) -> f64;
    /// Steps to take.
    fn steps(&self) -> u64;
    /// The first step whose state [`Job::observe`] is shown.
    fn observe_from(&self) -> u64;
    /// Per component, the value the limits are measured from.
    fn reference(&self) -> &[f64];
    /// Per component, how far it may move from [`Job::reference`] (∞: anywhere finite).
    fn limits(&self) -> &[f64];
    /// Write the input at time `t` into `u`. Called at each stage time once, in increasing
    /// order (unless the runner reads [`Job::road`] instead).
    fn input(&mut self, t: f64, u: &mut [f64]);
    /// The input as a road with its fade-in, when it is one: when every job sharing a
    /// vector has a road of the model's channels, the runner reads the roads in lanes
    /// ([`LaneRoads`]: the bits `input` would write, which it must then be:
    /// [`RoadInput::fill_with`] and [`vdyn_road::fade_in`]) and does not call `input`.
    fn road(&self) -> Option<FadedRoad<'_>> {
        None
    }
    /// The state reached by step `k` (time `t`), with its input and outputs, for every
    /// `k ≥ observe_from()`; `Break` ends the run. Called by [`run_jobs`] (the [`PerJob`]
    /// observer); a job run with an [`Observer`] of its own ([`run_jobs_with`]) is not shown
    /// its states and need not implement it.
    fn observe(&mut self, _k: u64, _t: f64, _x: &[f64], _u: &[f64], _y: &[f64]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// Whether [`Job::observe`] reads the state and input (when no lane's job does, the
    /// runner does not copy them out of the lanes at every observed step; `observe` then
    /// sees those of the last copy).
    fn observes_state(&self) -> bool {
        true
    }
    /// The state after step `k`, which is past the limits: the run ends with [`End::Left`]
    /// next.
    fn left(&mut self, _k: u64, _x: &[f64]) {}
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
    /// A buffer of the job does not have the model's size: it was not run.
    Mismatch(SizeMismatch),
}

/// Run every job of `jobs` on `model` in the lanes of `isa` (or of the widest available, or
/// one portable lane when the model has no entry points for it), showing each job its states
/// ([`Job::observe`]) and handing it to `finish` with how it ended, in the order they end.
/// `abort` is asked every [`ABORT_POLL`] steps: once it says yes, every running job ends
/// with [`End::Aborted`] and no further job is taken.
pub fn run_jobs<J: Job>(
    model: &ModelAbi,
    isa: Isa,
    jobs: impl Iterator<Item = J>,
    finish: impl FnMut(J, End),
    abort: &dyn Fn() -> bool,
) {
    run_jobs_with(model, isa, jobs, &PerJob, finish, abort);
}

/// [`run_jobs`] with the states shown to `observer` in the lanes' vectors instead of to each
/// job (its [`Job::observe`] is not called).
pub fn run_jobs_with<J: Job, O: Observer<J>>(
    model: &ModelAbi,
    isa: Isa,
    jobs: impl Iterator<Item = J>,
    observer: &O,
    finish: impl FnMut(J, End),
    abort: &dyn Fn() -> bool,
) {
    let (isa, fns) = lane_fns(model, isa);
    run(
        isa,
        Runner {
            model,
            fns,
            jobs,
            observer,
            finish,
            abort,
        },
    );
}

/// What the runner shows the lanes' states to: the same observation of every lane's job, in
/// vectors of the runner's lane type (a lane's numbers must not depend on the other
/// lanes').
pub trait Observer<J> {
    /// Its state in one runner with lanes of `R`.
    type Lanes<R: Real>: ObserveLanes<R, J>;
    /// That state for a runner of `model` in lanes of `R`.
    fn lanes<R: Real>(&self, model: &ModelAbi) -> Self::Lanes<R>;
}

/// An [`Observer`]'s state in the lanes of one runner. Its methods that compute with `R`
/// must be `#[inline(always)]`: the lane types compile to vector instructions only inside
/// the runner's instruction-set context.
pub trait ObserveLanes<R: Real, J> {
    /// Lane `lane` has taken `job` (at its step 0).
    fn enter(&mut self, lane: usize, job: &mut J);
    /// The states the lanes reached, in vectors; [`Shown::live`] are the lanes whose state
    /// is shown (their jobs' step `k ≥ observe_from`, shown once each). Called once for every
    /// step that any lane shows.
    fn observe(&mut self, shown: &mut Shown<'_, R, J>);
    /// Lane `lane`'s `job` ends with `end` (before it is handed to `finish`).
    fn leave(&mut self, lane: usize, job: &mut J, end: &End);
}

/// The states of the lanes at one step, as an [`ObserveLanes`] is shown them.
pub struct Shown<'s, R, J> {
    /// Per lane: whether its state is shown (a lane not shown has a stale or idle one).
    pub live: &'s [bool],
    /// The states, inputs and outputs, one vector per component.
    pub x: &'s [R],
    /// The inputs.
    pub u: &'s [R],
    /// The outputs.
    pub y: &'s [R],
    lanes: &'s mut [Option<Lane<J>>],
}

impl<R, J> Shown<'_, R, J> {
    /// End lane `i`'s run after this step ([`End::Stopped`]).
    pub fn stop(&mut self, i: usize) {
        if let Some(Some(l)) = self.lanes.get_mut(i) {
            l.stop = true;
        }
    }
}

/// The default [`Observer`]: every job is shown its own state ([`Job::observe`]), copied out
/// of the lanes.
pub struct PerJob;

impl<J: Job> Observer<J> for PerJob {
    type Lanes<R: Real> = PerJobLanes;
    fn lanes<R: Real>(&self, model: &ModelAbi) -> PerJobLanes {
        let n = R::LANES;
        PerJobLanes {
            u: vec![vec![0.0; model.n_input()]; n],
            x: vec![vec![0.0; model.n_state]; n],
            y: vec![vec![0.0; model.n_output]; n],
            column: vec![0.0; n],
        }
    }
}

/// [`PerJob`]'s state: per lane a state, an input and an output copied out of the vectors.
pub struct PerJobLanes {
    u: Vec<Vec<f64>>,
    x: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    column: Vec<f64>,
}

impl<R: Real, J: Job> ObserveLanes<R, J> for PerJobLanes {
    fn enter(&mut self, _lane: usize, _job: &mut J) {}

    #[inline(always)]
    fn observe(&mut self, s: &mut Shown<'_, R, J>) {
        let state = s.lanes.iter().flatten().any(|l| l.job.observes_state());
        if state {
            scatter(s.x, &mut self.x, &mut self.column);
            scatter(s.u, &mut self.u, &mut self.column);
        }
        scatter(s.y, &mut self.y, &mut self.column);
        for i in 0..s.lanes.len() {
            let Some(Some(l)) = s.lanes.get_mut(i).filter(|_| s.live.get(i) == Some(&true)) else {
                continue;
            };
            let t = l.t();
            if l.job
                .observe(l.k, t, &self.x[i], &self.u[i], &self.y[i])
                .is_break()
            {
                s.stop(i);
            }
        }
    }

    fn leave(&mut self, _lane: usize, _job: &mut J, _end: &End) {}
}

/// The instruction set to run `model` on when `isa` is asked for, and its entry points: `isa`
/// or, when this CPU or the model's table lacks it, the widest narrower one both have
/// (every model has `Single`).
pub fn lane_fns(model: &ModelAbi, isa: Isa) -> (Isa, LaneFns) {
    Isa::ALL
        .into_iter()
        .skip_while(|&i| i != isa)
        .filter(|i| i.available())
        .find_map(|i| model.lanes(i).map(|f| (i, *f)))
        .unwrap_or((Isa::Single, model.single))
}

/// Steps between two questions to `abort`.
pub const ABORT_POLL: u64 = 1024;

struct Runner<'a, I, O, F> {
    model: &'a ModelAbi,
    fns: LaneFns,
    jobs: I,
    observer: &'a O,
    finish: F,
    abort: &'a dyn Fn() -> bool,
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
    /// The observer ended the run ([`Shown::stop`]).
    stop: bool,
}

impl<J> Lane<J> {
    fn t(&self) -> f64 {
        self.k as f64 * self.dt
    }
}

/// The first buffer of `job` that does not have `model`'s size.
fn mismatch(model: &ModelAbi, job: &impl Job) -> Option<SizeMismatch> {
    let n = model.n_state;
    let check = SizeMismatch::check;
    check("values", job.values().len(), model.n_values)
        .and_then(|()| check("start", job.start().len(), n))
        .and_then(|()| check("reference", job.reference().len(), n))
        .and_then(|()| check("limits", job.limits().len(), n))
        .err()
}

/// The lane buffers of one kernel call.
struct Call<'b, R> {
    t: R,
    x: &'b [R],
    u: &'b [R],
    v: &'b [R],
}

impl<I, O, F> Runner<'_, I, O, F> {
    /// `dx = f(t, x, u)` in every lane, and the outputs into `y` when given.
    #[inline(always)]
    fn kernel<R: Real>(&self, c: Call<'_, R>, dx: &mut [R], y: Option<&mut [R]>) {
        let f = if y.is_some() {
            self.fns.derivatives_outputs
        } else {
            self.fns.derivatives
        };
        let y = y.map_or(core::ptr::null_mut(), |y| y.as_mut_ptr().cast::<f64>());
        // SAFETY: `R` is the lane type of `self.fns` (checked in `run`: one lane type per
        // width, and the dispatch chose the table's instruction set, which the CPU has);
        // every buffer is a `Vec<R>` of the model's size (allocated in `run`), so sized and
        // aligned for `R`; `dx` and `y` are exclusive.
        unsafe {
            f(
                (&c.t as *const R).cast::<f64>(),
                c.x.as_ptr().cast::<f64>(),
                c.u.as_ptr().cast::<f64>(),
                c.v.as_ptr().cast::<f64>(),
                dx.as_mut_ptr().cast::<f64>(),
                y,
            );
        }
    }
}

impl<I, O, F, J> LaneTask for Runner<'_, I, O, F>
where
    J: Job,
    I: Iterator<Item = J>,
    O: Observer<J>,
    F: FnMut(J, End),
{
    type Output = ();

    #[inline(always)]
    fn run<R: Real>(mut self) {
        let n = R::LANES;
        if n != self.fns.lanes {
            return;
        }
        let m = self.model;
        let (ns, ni, no, nv) = (m.n_state, m.n_input(), m.n_output, m.n_values);
        let mut observer = self.observer.lanes::<R>(m);
        let mut lanes: Vec<Option<Lane<J>>> = (0..n).map(|_| None).collect();
        // Per lane: its start state (new lanes) and the input its job writes.
        let mut start = vec![vec![0.0; ns]; n];
        let mut inputs = vec![vec![0.0; ni]; n];
        let mut column = vec![0.0; n];
        let zero = R::from(0.0);
        let mut x = vec![zero; ns];
        let (mut u, mut u_mid, mut u_end) = (vec![zero; ni], vec![zero; ni], vec![zero; ni]);
        let (mut k1, mut y) = (vec![zero; ns], vec![zero; no]);
        let (mut next, mut k, mut stage_x) = (vec![zero; ns], vec![zero; ns], vec![zero; ns]);
        // Reciprocal limits: the check multiplies (an infinite limit gives 0, and a
        // non-finite component still gives NaN).
        let (mut reference, mut inv_limit) = (vec![zero; ns], vec![zero; ns]);
        let mut values = vec![zero; nv];
        let mut have_values = false;
        // Per lane: its steps taken as a float and its step (0 in idle lanes), so that
        // `t = k·dt` is one product in lanes, the product the scalar count gives.
        let (mut steps_taken, mut h) = (zero, zero);
        let mut live = vec![false; n];
        // The state of a lane that left its limits.
        let mut state = vec![0.0; ns];
        // The lane each lane's data comes from (idle lanes repeat a live one).
        let mut src: Vec<usize> = (0..n).collect();
        // The roads of the lanes, when every lane's job is a road of the model's channels.
        let mut roads = LaneRoads::<R>::new(m.n_road);
        let mut road_lanes = false;
        // A lane ended since the data was gathered.
        let mut dirty = true;
        let mut polled = 0;
        loop {
            // Idle lanes take new jobs; then every lane's data is gathered again.
            let mut fresh = vec![false; 0];
            for (i, slot) in lanes.iter_mut().enumerate() {
                while slot.is_none() {
                    let Some(mut job) = self.jobs.next() else {
                        break;
                    };
                    if let Some(e) = mismatch(m, &job) {
                        (self.finish)(job, End::Mismatch(e));
                        continue;
                    }
                    start[i].copy_from_slice(job.start());
                    job.input(0.0, &mut inputs[i]);
                    observer.enter(i, &mut job);
                    *slot = Some(Lane {
                        k: 0,
                        steps: job.steps(),
                        dt: job.dt(),
                        observe_from: job.observe_from(),
                        observed: false,
                        stop: false,
                        job,
                    });
                    fresh.resize(n, false);
                    fresh[i] = true;
                }
            }
            let Some(first) = lanes.iter().position(Option::is_some) else {
                return;
            };
            let refreshed = dirty || !fresh.is_empty();
            if refreshed {
                dirty = false;
                fresh.resize(n, false);
                // Idle lanes repeat a live lane: valid numbers whose results are ignored.
                for (i, s) in src.iter_mut().enumerate() {
                    *s = if lanes[i].is_some() { i } else { first };
                }
                let jobs: Vec<&J> = src
                    .iter()
                    .filter_map(|&s| lanes[s].as_ref().map(|l| &l.job))
                    .collect();
                for (c, v) in values.iter_mut().enumerate() {
                    *v = R::from_fn(|i| jobs[i].values()[c]);
                }
                have_values = true;
                for c in 0..ns {
                    reference[c] = R::from_fn(|i| jobs[i].reference()[c]);
                    inv_limit[c] = R::from_fn(|i| 1.0 / jobs[i].limits()[c]);
                    // Running lanes keep their state, new lanes take their start state.
                    x[c].store(&mut column);
                    for (i, &f) in fresh.iter().enumerate() {
                        if f {
                            column[i] = start[i][c];
                        }
                    }
                    let col = &column;
                    x[c] = R::from_fn(|i| col[src[i]]);
                }
                for (i, &s) in src.iter().enumerate() {
                    copy_row(&mut inputs, s, i);
                }
                let lane = |i: usize| lanes[i].as_ref();
                steps_taken = R::from_fn(|i| lane(i).map_or(0.0, |l| l.k as f64));
                h = R::from_fn(|i| lane(i).map_or(0.0, |l| l.dt));
                road_lanes = ni == 2 * m.n_road
                    && jobs
                        .iter()
                        .all(|j| j.road().is_some_and(|r| r.input.channels() == m.n_road));
                if road_lanes {
                    roads.load(|i| match jobs[i].road() {
                        Some(r) => r,
                        None => unreachable!("every lane's job has a road"),
                    });
                }
            }
            if !have_values {
                return;
            }
            let t = steps_taken * h;
            let half = R::from(0.5) * h;
            if !road_lanes {
                transpose_in(&inputs, &mut u);
            } else if refreshed {
                // Otherwise `u` is the input the last step ended with.
                roads.fill(t, &mut u, |i| lane_road(&lanes, &src, i));
            }
            let call = Call {
                t,
                x: &x,
                u: &u,
                v: &values,
            };
            self.kernel(call, &mut k1, Some(&mut y));

            // Show each lane the state its last step reached; end the lanes that are done.
            let mut any_live = false;
            let mut any_end = false;
            for (l, s) in lanes.iter().zip(live.iter_mut()) {
                *s = false;
                if let Some(l) = l.as_ref().filter(|l| !l.observed) {
                    *s = l.k >= l.observe_from;
                    any_live |= *s;
                    any_end |= l.k >= l.steps;
                }
            }
            if any_live {
                observer.observe(&mut Shown {
                    live: &live,
                    x: &x,
                    u: &u,
                    y: &y,
                    lanes: &mut lanes,
                });
            }
            let mut ended = false;
            if any_live || any_end {
                for (i, slot) in lanes.iter_mut().enumerate() {
                    let Some(l) = slot.as_mut().filter(|l| !l.observed) else {
                        continue;
                    };
                    l.observed = true;
                    let end = if l.stop {
                        End::Stopped { k: l.k }
                    } else if l.k >= l.steps {
                        End::Done
                    } else {
                        continue;
                    };
                    if let Some(mut l) = slot.take() {
                        observer.leave(i, &mut l.job, &end);
                        (self.finish)(l.job, end);
                    }
                    ended = true;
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
                    for (i, slot) in lanes.iter_mut().enumerate() {
                        if let Some(mut l) = slot.take() {
                            observer.leave(i, &mut l.job, &End::Aborted);
                            (self.finish)(l.job, End::Aborted);
                        }
                    }
                    return;
                }
            }

            // The inputs of the midpoint and the end of the step, then the step.
            let t_end = (steps_taken + R::from(1.0)) * h;
            if road_lanes {
                let road_of = |i: usize| lane_road(&lanes, &src, i);
                roads.fill(t + half, &mut u_mid, road_of);
                roads.fill(t_end, &mut u_end, road_of);
            } else {
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if let Some(l) = slot {
                        l.job.input(l.t() + 0.5 * l.dt, &mut inputs[i]);
                    }
                }
                transpose_in(&inputs, &mut u_mid);
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if let Some(l) = slot {
                        l.job.input((l.k + 1) as f64 * l.dt, &mut inputs[i]);
                    }
                }
                transpose_in(&inputs, &mut u_end);
            }
            // RK4 from k1: the three further stages, each from `x` and the last stage's
            // slope, and the sum `next` built as the slopes come (one pass over the state
            // per stage; the operations of `vdyn-integrate`'s RK4, component by component).
            let h6 = h / R::from(6.0);
            let h3 = h6 * R::from(2.0);
            first_stage(&mut next, &mut stage_x, &x, &k1, (h6, half));
            for (c, us, step) in [(half, &u_mid, half), (half, &u_mid, h)] {
                let call = Call {
                    t: t + c,
                    x: &stage_x,
                    u: us,
                    v: &values,
                };
                self.kernel(call, &mut k, None);
                next_stage(&mut next, &mut stage_x, &x, &k, (h3, step));
            }
            let call = Call {
                t: t + h,
                x: &stage_x,
                u: &u_end,
                v: &values,
            };
            self.kernel(call, &mut k, None);
            let (worst, sum) = last_stage(&mut next, &k, h6, &reference, &inv_limit);
            core::mem::swap(&mut x, &mut next);
            if road_lanes {
                // The next step starts with this step's end input.
                core::mem::swap(&mut u, &mut u_end);
            }
            steps_taken = steps_taken + R::from(1.0);
            for l in lanes.iter_mut().flatten() {
                l.k += 1;
                l.observed = false;
            }

            // Past the limit, or NaN (the sum is not above -1 only when it is NaN).
            let past_mask = (R::gt_mask(worst, R::from(1.0)) | !R::gt_mask(sum, R::from(-1.0)))
                & (u32::MAX >> (32 - n));
            let past = |i: usize| past_mask & (1 << i) != 0;
            if past_mask != 0 && (0..n).any(|i| lanes[i].is_some() && past(i)) {
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if slot.is_some() && past(i) {
                        if let Some(mut l) = slot.take() {
                            for (v, xc) in state.iter_mut().zip(&x) {
                                *v = xc.lane(i);
                            }
                            let (ratio, component) =
                                furthest(&state, l.job.reference(), l.job.limits());
                            l.job.left(l.k, &state);
                            let end = End::Left {
                                k: l.k,
                                ratio,
                                component,
                            };
                            observer.leave(i, &mut l.job, &end);
                            (self.finish)(l.job, end);
                        }
                    }
                }
                dirty = true;
            }
        }
    }
}

/// The first pass after `k1`: `next = x + w·k1` and the second stage's `x + c·k1`.
#[inline(always)]
fn first_stage<R: Real>(next: &mut [R], stage_x: &mut [R], x: &[R], k1: &[R], (w, c): (R, R)) {
    for (((n, s), &x), &k) in next.iter_mut().zip(stage_x.iter_mut()).zip(x).zip(k1) {
        *n = x + w * k;
        *s = x + c * k;
    }
}

/// A middle pass: `next += w·k` and the next stage's `x + c·k`.
#[inline(always)]
fn next_stage<R: Real>(next: &mut [R], stage_x: &mut [R], x: &[R], k: &[R], (w, c): (R, R)) {
    for (((n, s), &x), &k) in next.iter_mut().zip(stage_x.iter_mut()).zip(x).zip(k) {
        *n = *n + w * k;
        *s = x + c * k;
    }
}

/// The last pass: `next += w·k`, the step's end; and per lane the largest
/// `|next_c - reference_c|·inv_limit_c` over the components and their sum, in four
/// independent running maxima and sums (one dependency chain would bound the loop by the
/// compare latency).
#[inline(always)]
fn last_stage<R: Real>(next: &mut [R], k: &[R], w: R, reference: &[R], inv_limit: &[R]) -> (R, R) {
    let zero = R::from(0.0);
    let (mut worst, mut sum) = ([zero; 4], [zero; 4]);
    let parts = next.iter_mut().zip(k).zip(reference).zip(inv_limit);
    for (c, (((n, &k), &r), &inv)) in parts.enumerate() {
        *n = *n + w * k;
        let d = (*n - r).abs() * inv;
        let j = c % 4;
        worst[j] = R::select_gt(worst[j], d, worst[j], d);
        sum[j] = sum[j] + d;
    }
    let (w01, w23) = (
        R::select_gt(worst[0], worst[1], worst[0], worst[1]),
        R::select_gt(worst[2], worst[3], worst[2], worst[3]),
    );
    (
        R::select_gt(w01, w23, w01, w23),
        (sum[0] + sum[1]) + (sum[2] + sum[3]),
    )
}

/// The component furthest past its limit: `(ratio, index)`, the first NaN ratio if any.
fn furthest(x: &[f64], reference: &[f64], limits: &[f64]) -> (f64, usize) {
    let mut best = (0.0, 0);
    for (c, ((x, r), l)) in x.iter().zip(reference).zip(limits).enumerate() {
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

/// The road input of lane `i`, which takes its data from lane `src[i]`.
#[inline(always)]
fn lane_road<'a, J: Job>(
    lanes: &'a [Option<Lane<J>>],
    src: &[usize],
    i: usize,
) -> Option<&'a RoadInput> {
    let l = lanes.get(*src.get(i)?)?.as_ref()?;
    l.job.road().map(|r| r.input)
}

/// Row `to` of `rows` becomes a copy of row `from`.
fn copy_row(rows: &mut [Vec<f64>], from: usize, to: usize) {
    if from == to {
        return;
    }
    let (low, high) = rows.split_at_mut(from.max(to));
    let (a, b) = (low.get_mut(from.min(to)), high.first_mut());
    if let (Some(a), Some(b)) = (a, b) {
        let (src, dst) = if from < to { (a, b) } else { (b, a) };
        dst.copy_from_slice(src);
    }
}

/// Lane inputs into vectors.
#[inline(always)]
fn transpose_in<R: Real>(from: &[Vec<f64>], to: &mut [R]) {
    for (c, v) in to.iter_mut().enumerate() {
        *v = R::from_fn(|i| from.get(i).and_then(|u| u.get(c)).copied().unwrap_or(0.0));
    }
}

/// Vectors into per-lane records.
#[inline(always)]
fn scatter<R: Real>(from: &[R], to: &mut [Vec<f64>], column: &mut [f64]) {
    for (c, v) in from.iter().enumerate() {
        v.store(column);
        for (rec, &val) in to.iter_mut().zip(column.iter()) {
            if let Some(slot) = rec.get_mut(c) {
                *slot = val;
            }
        }
    }
}
