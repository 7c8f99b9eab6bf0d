//! The lane runner: a run's result does not depend on the instruction set, on the runs that
//! share its vector or on their order; it equals a scalar RK4 integration to rounding; a run
//! past its limits ends at the step the scalar check names; the step loop does not allocate.

use std::ops::ControlFlow;

use vdyn_integrate::Rk4;
use vdyn_kernels::quarter_car as qc;
use vdyn_lanes::{run_jobs, End, Isa, Job};
use vdyn_model::abi::value_words;
use vdyn_model::{LaneModel, Model};

#[global_allocator]
static ALLOC: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

type M = qc::Kernel;

/// The quarter car on a sinusoid `h = A·sin(ωt)`; sums every observed tire force.
#[derive(Clone, Debug)]
struct Sine {
    id: usize,
    params: qc::Params,
    values: Vec<f64>,
    reference: qc::State,
    limits: qc::State,
    dt: f64,
    steps: u64,
    from: u64,
    amplitude: f64,
    omega: f64,
    sum: f64,
    observed: u64,
    last: qc::State,
    stop_at: Option<u64>,
}

impl Sine {
    fn new(id: usize) -> Self {
        let mut params = qc::Params::new();
        params
            .set("ks", 313_700.0 * (1.0 + 0.03 * id as f64))
            .unwrap_or_else(|e| panic!("{e}"));
        Sine {
            id,
            reference: params.equilibrium(),
            values: value_words::<M>(&params).to_vec(),
            params,
            limits: [f64::INFINITY; qc::N_STATE],
            dt: 1e-3 * (1.0 + 0.25 * (id % 3) as f64),
            steps: 500 + 137 * id as u64,
            from: 100 + 11 * id as u64,
            amplitude: 0.01 + 0.002 * id as f64,
            omega: 2.0 * std::f64::consts::PI * (1.0 + 0.4 * id as f64),
            sum: 0.0,
            observed: 0,
            last: [0.0; qc::N_STATE],
            stop_at: None,
        }
    }

    fn road(&self, t: f64) -> qc::Input {
        let (a, w) = (self.amplitude, self.omega);
        [a * (w * t).sin(), a * w * (w * t).cos()]
    }
}

impl Job for Sine {
    fn values(&self) -> &[f64] {
        &self.values
    }
    fn start(&self) -> &[f64] {
        &self.reference
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn steps(&self) -> u64 {
        self.steps
    }
    fn observe_from(&self) -> u64 {
        self.from
    }
    fn reference(&self) -> &[f64] {
        &self.reference
    }
    fn limits(&self) -> &[f64] {
        &self.limits
    }
    fn input(&mut self, t: f64, u: &mut [f64]) {
        u.copy_from_slice(&self.road(t));
    }
    fn observe(&mut self, k: u64, _t: f64, x: &[f64], _u: &[f64], y: &[f64]) -> ControlFlow<()> {
        self.sum += y[0];
        self.observed += 1;
        self.last.copy_from_slice(x);
        if self.stop_at == Some(k) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Every job's `(id, end, sum, observed, last state)`, sorted by id.
fn results(isa: Isa, jobs: Vec<Sine>) -> Vec<(usize, End, u64, u64, Vec<u64>)> {
    let mut out = Vec::new();
    run_jobs(
        M::abi(),
        isa,
        jobs.into_iter(),
        |j, end| {
            out.push((
                j.id,
                end,
                j.sum.to_bits(),
                j.observed,
                j.last.iter().map(|v| v.to_bits()).collect(),
            ))
        },
        &|| false,
    );
    out.sort_by_key(|r| r.0);
    out
}

#[test]
fn results_do_not_depend_on_instruction_set_company_or_order() {
    let jobs: Vec<Sine> = (0..13).map(Sine::new).collect();
    let reference = results(Isa::Single, jobs.clone());
    assert_eq!(reference.len(), 13);
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        assert_eq!(results(isa, jobs.clone()), reference, "{}", isa.name());
        let mut reversed = jobs.clone();
        reversed.reverse();
        assert_eq!(results(isa, reversed), reference, "{} reversed", isa.name());
        for j in [0, 5, 12] {
            let alone = results(isa, vec![jobs[j].clone()]);
            assert_eq!(alone[0], reference[j], "{} job {j} alone", isa.name());
        }
    }
}

#[test]
fn lanes_equal_a_scalar_rk4_run_to_rounding() {
    let jobs: Vec<Sine> = (0..6).map(Sine::new).collect();
    let mut lane_results = Vec::new();
    run_jobs(
        M::abi(),
        Isa::best(),
        jobs.clone().into_iter(),
        |j, end| {
            assert_eq!(end, End::Done);
            lane_results.push(j);
        },
        &|| false,
    );
    lane_results.sort_by_key(|j| j.id);
    for (job, lane) in jobs.iter().zip(&lane_results) {
        let mut x = job.params.equilibrium();
        let (mut sum, mut observed) = (0.0, 0);
        let mut rk = Rk4::new();
        for k in 0..=job.steps {
            let t = k as f64 * job.dt;
            if k >= job.from {
                let mut y = [0.0; qc::N_OUTPUT];
                M::outputs(t, &x, &job.road(t), &job.params, &mut y);
                sum += y[0];
                observed += 1;
            }
            if k < job.steps {
                rk.step(
                    |t, x, dx| M::derivatives(t, x, &job.road(t), &job.params, dx),
                    t,
                    &mut x,
                    job.dt,
                );
            }
        }
        assert_eq!(observed, lane.observed, "job {}", job.id);
        assert!(
            (sum - lane.sum).abs() <= 1e-9 * sum.abs(),
            "job {}: {sum} vs {}",
            job.id,
            lane.sum
        );
        for (a, b) in x.iter().zip(&lane.last) {
            assert!(
                (a - b).abs() <= 1e-9 * (1.0 + a.abs()),
                "job {}: {a} vs {b}",
                job.id
            );
        }
    }
}

#[test]
fn a_run_past_its_limits_ends_where_a_scalar_check_says_and_others_go_on() {
    let mut jobs: Vec<Sine> = (0..5).map(Sine::new).collect();
    // Job 2: the wheel may move 1 mm from equilibrium; job 3 stops itself.
    jobs[2].limits[1] = 1e-3;
    jobs[3].stop_at = Some(jobs[3].from + 7);
    let mut scalar_k = None;
    {
        let job = &jobs[2];
        let mut x = job.params.equilibrium();
        let mut rk = Rk4::new();
        for k in 0..job.steps {
            let t = k as f64 * job.dt;
            rk.step(
                |t, x, dx| M::derivatives(t, x, &job.road(t), &job.params, dx),
                t,
                &mut x,
                job.dt,
            );
            if (x[1] - job.reference[1]).abs() > 1e-3 {
                scalar_k = Some(k + 1);
                break;
            }
        }
    }
    let scalar_k = scalar_k.unwrap_or_else(|| panic!("the scalar run never left"));
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        let r = results(isa, jobs.clone());
        match r[2].1 {
            End::Left {
                k,
                component,
                ratio,
            } => {
                assert_eq!((k, component), (scalar_k, 1), "{}", isa.name());
                assert!(ratio > 1.0);
            }
            other => panic!("{}: job 2 ended {other:?}", isa.name()),
        }
        assert_eq!(
            r[3].1,
            End::Stopped {
                k: jobs[3].from + 7
            }
        );
        assert_eq!(r[3].3, 8);
        for i in [0, 1, 4] {
            assert_eq!(r[i].1, End::Done, "{} job {i}", isa.name());
        }
    }
}

#[test]
fn the_step_loop_does_not_allocate() {
    let count = |steps: u64| {
        let mut job = Sine::new(1);
        job.steps = steps;
        let before = vdyn_alloc_count::thread_allocations();
        run_jobs(
            M::abi(),
            Isa::best(),
            std::iter::once(job),
            |_, _| {},
            &|| false,
        );
        vdyn_alloc_count::thread_allocations() - before
    };
    assert_eq!(count(200_000), count(1_000));
}

#[test]
fn an_abort_ends_every_running_job_and_starts_no_more() {
    let jobs: Vec<Sine> = (0..20)
        .map(|i| {
            let mut j = Sine::new(i);
            j.steps = 100_000;
            j
        })
        .collect();
    let asked = std::cell::Cell::new(0);
    let mut ends = Vec::new();
    run_jobs(
        M::abi(),
        Isa::best(),
        jobs.into_iter(),
        |j, end| ends.push((j.id, end)),
        &|| {
            asked.set(asked.get() + 1);
            asked.get() > 2
        },
    );
    let lanes = Isa::best().lanes();
    assert_eq!(ends.len(), lanes, "only the running jobs end");
    assert!(ends.iter().all(|(_, e)| *e == End::Aborted));
    assert_eq!(asked.get(), 3);
}

#[test]
fn a_job_whose_buffers_do_not_fit_the_model_is_refused_and_the_others_run() {
    let mut bad = Sine::new(1);
    bad.values.pop();
    let n = bad.values.len();
    let r = results(Isa::best(), vec![Sine::new(0), bad, Sine::new(2)]);
    assert_eq!(r[0].1, End::Done);
    assert_eq!(
        r[1].1,
        End::Mismatch(vdyn_model::abi::SizeMismatch {
            buffer: "values",
            len: n,
            expected: n + 1
        })
    );
    assert_eq!(r[2].1, End::Done);
}
