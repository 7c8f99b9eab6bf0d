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
    /// `k ≥ observe_from()`; `Break` ends the run.
    fn observe(&mut self, k: u64, t: f64, x: &[f64], u: &[f64], y: &[f64]) -> ControlFlow<()>;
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
/// one portable lane when the model has no entry points for it), handing each to `finish`
/// with how it ended, in the order they end. `abort` is asked every [`ABORT_POLL`] steps:
/// once it says yes, every running job ends with [`End::Aborted`] and no further job is
/// taken.
pub fn run_jobs<J: Job>(
    model: &ModelAbi,
    isa: Isa,
    jobs: impl Iterator<Item = J>,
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
            finish,
            abort,
        },
    );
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

struct Runner<'a, I, F> {
    model: &'a ModelAbi,
    fns: LaneFns,
    jobs: I,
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
}

impl<J> Lane<J> {
    fn t(&self) -> f64 {
        self.k as f64 * self.dt
    }
}

/// Scalar staging of the lanes' data: per lane a state, an input and an output.
struct Staging {
    u: Vec<Vec<f64>>,
    x: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    column: Vec<f64>,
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

impl<I, F, J> Runner<'_, I, F>
where
    J: Job,
    I: Iterator<Item = J>,
    F: FnMut(J, End),
{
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

impl<I, F, J> LaneTask for Runner<'_, I, F>
where
    J: Job,
    I: Iterator<Item = J>,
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
        let mut lanes: Vec<Option<Lane<J>>> = (0..n).map(|_| None).collect();
        let mut st = Staging {
            u: vec![vec![0.0; ni]; n],
            x: vec![vec![0.0; ns]; n],
            y: vec![vec![0.0; no]; n],
            column: vec![0.0; n],
        };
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
        let mut ratios = vec![0.0; n];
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
                    st.x[i].copy_from_slice(job.start());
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
                    x[c].store(&mut st.column);
                    for (i, &f) in fresh.iter().enumerate() {
                        if f {
                            st.column[i] = st.x[i][c];
                        }
                    }
                    let col = &st.column;
                    x[c] = R::from_fn(|i| col[src[i]]);
                }
                for (i, &s) in src.iter().enumerate() {
                    for c in 0..ni {
                        st.u[i][c] = st.u[s][c];
                    }
                }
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
            let t = R::from_fn(|i| lanes[i].as_ref().map_or(0.0, Lane::t));
            let h = R::from_fn(|i| lanes[i].as_ref().map_or(0.0, |l| l.dt));
            let half = R::from(0.5) * h;
            if !road_lanes {
                transpose_in(&st.u, &mut u);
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
            let mut ended = false;
            if lanes
                .iter()
                .flatten()
                .any(|l| !l.observed && (l.k >= l.observe_from || l.k >= l.steps))
            {
                if lanes.iter().flatten().any(|l| l.job.observes_state()) {
                    scatter(&x, &mut st.x, &mut st.column);
                    if road_lanes {
                        scatter(&u, &mut st.u, &mut st.column);
                    }
                }
                scatter(&y, &mut st.y, &mut st.column);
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
            if road_lanes {
                let road_of = |i: usize| lane_road(&lanes, &src, i);
                roads.fill(t + half, &mut u_mid, road_of);
                let t_end =
                    R::from_fn(|i| lanes[i].as_ref().map_or(0.0, |l| (l.k + 1) as f64 * l.dt));
                roads.fill(t_end, &mut u_end, road_of);
            } else {
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if let Some(l) = slot {
                        l.job.input(l.t() + 0.5 * l.dt, &mut st.u[i]);
                    }
                }
                transpose_in(&st.u, &mut u_mid);
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if let Some(l) = slot {
                        l.job.input((l.k + 1) as f64 * l.dt, &mut st.u[i]);
                    }
                }
                transpose_in(&st.u, &mut u_end);
            }
            // RK4 from k1: the three further stages, each from `x` and the last stage's
            // slope (`k1` for the first).
            let h6 = h / R::from(6.0);
            add_scaled(&mut next, &x, h6, &k1);
            for (stage, (c, us, w)) in [(half, &u_mid, 2.0), (half, &u_mid, 2.0), (h, &u_end, 1.0)]
                .into_iter()
                .enumerate()
            {
                add_scaled(&mut stage_x, &x, c, if stage == 0 { &k1 } else { &k });
                let call = Call {
                    t: t + c,
                    x: &stage_x,
                    u: us,
                    v: &values,
                };
                self.kernel(call, &mut k, None);
                axpy(&mut next, h6 * R::from(w), &k);
            }
            core::mem::swap(&mut x, &mut next);
            if road_lanes {
                // The next step starts with this step's end input.
                core::mem::swap(&mut u, &mut u_end);
            }
            for l in lanes.iter_mut().flatten() {
                l.k += 1;
                l.observed = false;
            }

            // Limits, in lanes: the largest |x - reference| / limit (NaN wins).
            let mut worst = zero;
            for c in 0..ns {
                let d = (x[c] - reference[c]).abs() * inv_limit[c];
                worst = R::select_gt(worst, d, worst, d);
            }
            worst.store(&mut ratios);
            // Past the limit, or NaN.
            let past = |i: usize| ratios[i] > 1.0 || ratios[i].is_nan();
            if (0..n).any(|i| lanes[i].is_some() && past(i)) {
                scatter(&x, &mut st.x, &mut st.column);
                for (i, slot) in lanes.iter_mut().enumerate() {
                    if slot.is_some() && past(i) {
                        if let Some(mut l) = slot.take() {
                            let (ratio, component) =
                                furthest(&st.x[i], l.job.reference(), l.job.limits());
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

/// `y += a·x`, component by component (the operation order of `vdyn-integrate`'s RK4).
#[inline(always)]
fn axpy<R: Real>(y: &mut [R], a: R, x: &[R]) {
    for (y, &x) in y.iter_mut().zip(x) {
        *y = *y + a * x;
    }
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

/// `out = x + a·k`, component by component (the copy of `x` and the [`axpy`] in one pass:
/// the same operations).
#[inline(always)]
fn add_scaled<R: Real>(out: &mut [R], x: &[R], a: R, k: &[R]) {
    for ((o, &x), &k) in out.iter_mut().zip(x).zip(k) {
        *o = x + a * k;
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
