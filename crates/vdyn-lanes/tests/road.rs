//! Jobs whose input is a road (`Job::road`): the runner reads the roads in lanes, and every
//! run gets the bits it gets through its own scalar `Job::input`, on every instruction set
//! and in any company.

use std::ops::ControlFlow;

use vdyn_kernels::quarter_car as qc;
use vdyn_lanes::{run_jobs, End, Isa, Job};
use vdyn_model::abi::value_words;
use vdyn_model::{LaneModel, Track};
use vdyn_road::{fade_in, Cursor, FadedRoad, RoadClass, RoadInput, RoadSpec};

#[global_allocator]
static ALLOC: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

type M = qc::Kernel;

/// The quarter car on an ISO road, faded in; records every observed tyre force and input.
struct OnRoad {
    id: usize,
    /// Whether it offers its road to the runner (else only `input`).
    offers_road: bool,
    values: Vec<f64>,
    start: qc::State,
    limits: qc::State,
    dt: f64,
    steps: u64,
    road: RoadInput,
    cursors: Vec<Cursor>,
    ramp_s: f64,
    /// Whether `observe` records (it allocates).
    records: bool,
    forces: Vec<u64>,
    inputs: Vec<u64>,
}

impl OnRoad {
    fn new(id: usize, offers_road: bool) -> Self {
        let params = qc::Params::new();
        let class = [RoadClass::B, RoadClass::D, RoadClass::F][id % 3];
        let road = match RoadSpec::new(class, id as u64).generate() {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
        let speed = 5.0 + 3.3 * id as f64;
        let road = match RoadInput::new(road, speed, vec![0.0], vec![Track::Left]) {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
        OnRoad {
            id,
            offers_road,
            values: value_words::<M>(&params).to_vec(),
            start: params.equilibrium(),
            limits: [f64::INFINITY; qc::N_STATE],
            dt: [1e-3, 5e-4, 2.5e-4][id % 3],
            steps: 300 + 97 * id as u64,
            cursors: road.cursors(),
            road,
            ramp_s: 0.05 * (id % 4) as f64,
            records: true,
            forces: Vec::new(),
            inputs: Vec::new(),
        }
    }
}

impl Job for OnRoad {
    fn values(&self) -> &[f64] {
        &self.values
    }
    fn start(&self) -> &[f64] {
        &self.start
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn steps(&self) -> u64 {
        self.steps
    }
    fn observe_from(&self) -> u64 {
        10
    }
    fn reference(&self) -> &[f64] {
        &self.start
    }
    fn limits(&self) -> &[f64] {
        &self.limits
    }
    fn input(&mut self, t: f64, u: &mut [f64]) {
        self.road.fill_with(t, u, &mut self.cursors);
        fade_in(1, self.ramp_s, t, u);
    }
    fn road(&self) -> Option<FadedRoad<'_>> {
        self.offers_road.then_some(FadedRoad {
            input: &self.road,
            ramp_s: self.ramp_s,
        })
    }
    fn observe(&mut self, _k: u64, _t: f64, _x: &[f64], u: &[f64], y: &[f64]) -> ControlFlow<()> {
        if self.records {
            self.forces.push(y[0].to_bits());
            self.inputs.extend(u.iter().map(|v| v.to_bits()));
        }
        ControlFlow::Continue(())
    }
}

/// Every job's `(id, end, forces, inputs)`, sorted by id.
type Outcome = (usize, End, Vec<u64>, Vec<u64>);

fn results(isa: Isa, jobs: Vec<OnRoad>) -> Vec<Outcome> {
    let mut out = Vec::new();
    run_jobs(
        M::abi(),
        isa,
        jobs.into_iter(),
        |j, end| out.push((j.id, end, j.forces, j.inputs)),
        &|| false,
    );
    out.sort_by_key(|r| r.0);
    out
}

#[test]
fn roads_read_in_lanes_give_every_run_the_bits_of_its_own_input() {
    let n = 11;
    let scalar = results(Isa::Single, (0..n).map(|i| OnRoad::new(i, false)).collect());
    assert_eq!(scalar.len(), n);
    assert!(scalar.iter().all(|r| r.1 == End::Done && !r.2.is_empty()));
    // The forces shown are the tyre's (it carries the car), not stale zeros.
    for r in &scalar {
        let carrying = r.2.iter().filter(|&&f| f64::from_bits(f) > 1000.0).count();
        assert!(carrying * 2 > r.2.len(), "job {}", r.0);
    }
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        let roads = results(isa, (0..n).map(|i| OnRoad::new(i, true)).collect());
        assert_eq!(roads, scalar, "{isa:?}: roads in lanes");
        // A vector of road jobs and input jobs reads every input scalar: the same bits.
        let mixed = results(isa, (0..n).map(|i| OnRoad::new(i, i % 2 == 0)).collect());
        assert_eq!(mixed, scalar, "{isa:?}: mixed");
        // In other company and order.
        let reversed = results(isa, (0..n).rev().map(|i| OnRoad::new(i, true)).collect());
        assert_eq!(reversed, scalar, "{isa:?}: reversed");
    }
}

#[test]
fn the_step_loop_reading_roads_in_lanes_does_not_allocate() {
    let count = |steps: u64| {
        let mut job = OnRoad::new(1, true);
        (job.steps, job.records) = (steps, false);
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
