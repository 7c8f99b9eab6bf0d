//! The meter in lanes: every lane's results are those of its record measured alone (the
//! scalar [`AxleMeter`]), bit for bit, whatever records share the vector, when they start,
//! and at which speeds (the aggregate force's delays); taking a sample allocates nothing.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_model::{Lanes, ParamSet};
use vdyn_sim::{AxleMeter, LaneMeter, Measured, Record};

#[global_allocator]
static GLOBAL: vdyn_alloc_count::CountingAllocator = vdyn_alloc_count::CountingAllocator;

type L = Lanes<4>;

/// Lane `i`'s record: its length, speed and the step it starts at.
fn plan(i: usize) -> (u64, f64, u64) {
    [
        (4000, 20.0, 0),
        (3000, 27.5, 350),
        (5000, 13.9, 10),
        (2500, 24.0, 1200),
    ][i]
}

/// The outputs at step `k`: every wheel's force about its static load, some lift-offs.
fn outputs(p: &ParamSet, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let model = p.model();
    let loads = vdyn_analysis::static_wheel_loads(p);
    let mut y = vec![0.0; model.n_output];
    for (w, f0) in model.wheels.iter().zip(loads) {
        let x: f64 = rng.gen_range(-0.3..2.3);
        y[w.force_output] = (f0 * x).max(0.0);
    }
    y
}

#[test]
fn every_lane_measures_what_its_record_measures_alone() {
    let p = ParamSet::new(&vdyn_kernels::tractor_semitrailer_air::ABI).unwrap();
    let (dt, batches) = (1e-3, 5);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let steps = (0..4).map(|i| plan(i).2 + plan(i).0).max().unwrap_or(0);
    let samples: Vec<Vec<f64>> = (0..steps).map(|_| outputs(&p, &mut rng)).collect();

    let mut meter = LaneMeter::<L>::new(p.model());
    let mut lane_results: Vec<Option<Measured>> = vec![None; 4];
    let n_out = p.model().n_output;
    let mut y = vec![L::from(0.0); n_out];
    let mut allocations = 0;
    for k in 0..=steps {
        let mut live = [false; 4];
        for (i, l) in live.iter_mut().enumerate() {
            let (len, speed, from) = plan(i);
            if k == from {
                let r = Record::new(&p, len, batches, speed, dt).unwrap();
                meter.enter(i, r);
            }
            if k == from + len {
                let mut r = meter.leave(i).expect("the lane's record");
                assert_eq!(r.samples(), len);
                lane_results[i] = Some(r.results().unwrap());
            }
            *l = k >= from && k < from + len;
        }
        if k == steps {
            break;
        }
        // Each lane sees its own record's sample sequence: sample `k - from`.
        for (c, v) in y.iter_mut().enumerate() {
            *v = L::from_fn(|i| {
                let j = k.saturating_sub(plan(i).2) as usize;
                samples.get(j).map_or(0.0, |s| s[c])
            });
        }
        let before = vdyn_alloc_count::thread_allocations();
        meter.record(&y, &live);
        allocations += vdyn_alloc_count::thread_allocations() - before;
    }
    assert_eq!(allocations, 0, "taking samples allocated");

    for (i, got) in lane_results.iter().enumerate() {
        let (len, speed, _) = plan(i);
        let mut alone = AxleMeter::new(Record::new(&p, len, batches, speed, dt).unwrap());
        for s in samples.iter().take(len as usize) {
            alone.record_outputs(s);
        }
        let expected = alone.results().unwrap();
        let got = got.as_ref().expect("lane measured");
        assert_eq!(got, &expected, "lane {i}");
        assert!(got.metrics.contains_key("aggregate_p95"), "lane {i}");
        assert!(got.axles.iter().any(|a| a.liftoff_fraction > 0.0));
    }
}
