//! The step loop allocates nothing: a whole RK4 run of the leaf vehicle on an ISO road, with
//! the fade-in, the outputs and the DLC statistics of every axle at every step.

use vdyn_kernels::tractor_semitrailer_leaf::Kernel as Leaf;
use vdyn_model::Model;
use vdyn_road::{RoadClass, RoadInput};
use vdyn_study::{simulate, AxleMeter, Integrator, SimSettings, StudyConfig};

#[global_allocator]
static GLOBAL: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

fn allocations_during(integrator: Integrator) -> usize {
    let p = Leaf::default_params();
    let road = StudyConfig::default()
        .road_spec(RoadClass::C, 1)
        .generate()
        .unwrap();
    let input = RoadInput::for_model::<Leaf>(road, 80.0 / 3.6, &p).unwrap();
    let s = SimSettings {
        dt: 1e-3,
        integrator,
        ramp_s: 2.0,
        transient_s: 3.0,
        record_s: 20.0,
        runaway_limit: vdyn_study::RunawayLimit::default(),
    };
    let mut meter = AxleMeter::new::<Leaf>(&p, s.record_steps(), 20).unwrap();
    let before = vdyn_alloc_count::thread_allocations();
    let stats = simulate::<Leaf, _, _>(&p, &input, &s, &mut meter).unwrap();
    let after = vdyn_alloc_count::thread_allocations();
    assert_eq!(stats.samples, 20_000);
    assert_eq!(meter.results().unwrap().len(), Leaf::axles().len());
    after - before
}

#[test]
fn the_step_loop_allocates_nothing() {
    let rk4 = allocations_during(Integrator::Rk4);
    let dp45 = allocations_during(Integrator::Dp45 {
        rtol: 1e-6,
        atol: 1e-9,
    });
    assert_eq!(rk4, 0, "RK4 run allocated");
    assert!(
        dp45 <= 1,
        "DP45 run: {dp45} allocations (one is its boxed integrator)"
    );
}
