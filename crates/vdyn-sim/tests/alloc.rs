//! The step loop allocates nothing: a whole run of the leaf vehicle on an ISO road, with the
//! fade-in, the outputs, the DLC statistics of every axle and every road-damage metric at
//! every step, allocates the
//! same few setup buffers (state, input, outputs, stage vectors) whether it records 2 s or
//! 20 s.

mod common;

use common::study_road;
use vdyn_model::ParamSet;
use vdyn_road::{RoadClass, RoadInput};
use vdyn_sim::{simulate, AxleMeter, Integrator, Record, SimSettings};

#[global_allocator]
static GLOBAL: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

fn allocations_during(integrator: Integrator, record_s: f64) -> usize {
    let p = ParamSet::new(&vdyn_kernels::tractor_semitrailer_leaf::ABI).unwrap();
    let road = study_road(RoadClass::C, 1).generate().unwrap();
    let input = RoadInput::for_model(road, 80.0 / 3.6, &p).unwrap();
    let s = SimSettings {
        dt: 1e-3,
        integrator,
        ramp_s: 2.0,
        transient_s: 3.0,
        record_s,
        runaway_limit: vdyn_sim::RunawayLimit::default(),
    };
    let mut meter =
        AxleMeter::new(Record::new(&p, s.record_steps(), 20, 80.0 / 3.6, s.dt).unwrap());
    let before = vdyn_alloc_count::thread_allocations();
    let stats = simulate(&p, &input, &s, &mut meter).unwrap();
    let after = vdyn_alloc_count::thread_allocations();
    assert_eq!(stats.samples, (record_s * 1e3).round() as u64);
    let measured = meter.results().unwrap();
    assert_eq!(measured.axles.len(), p.model().axles.len());
    // Every metric of the table ran: the record (≥ 44 m) is longer than the vehicle.
    for m in vdyn_sim::METRICS {
        let found = match m.scope {
            vdyn_sim::Scope::Axle => measured
                .axles
                .iter()
                .all(|a| a.metrics.contains_key(m.name)),
            vdyn_sim::Scope::Vehicle => measured.metrics.contains_key(m.name),
        };
        assert!(found, "metric {} missing", m.name);
    }
    after - before
}

#[test]
fn the_step_loop_allocates_nothing() {
    let dp45 = Integrator::Dp45 {
        rtol: 1e-6,
        atol: 1e-9,
    };
    for integrator in [Integrator::Rk4, dp45] {
        let short = allocations_during(integrator, 2.0);
        let long = allocations_during(integrator, 20.0);
        assert_eq!(short, long, "{integrator:?}: 18 000 more steps allocated");
        // State, input and outputs, the stepper, and its stage vectors (RK4: 5; DP45: 7
        // stages, the stage state, the trial end and the FSAL pair).
        assert!(short <= 16, "{integrator:?}: {short} setup allocations");
    }
}
