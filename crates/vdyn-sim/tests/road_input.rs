//! The road input of a real kernel: channel offsets from the kernel, delays, and the
//! fade-in seen by the model (heights times r(t), rates by the product rule).

mod common;

use common::study_road;
use vdyn_model::{ModelAbi, ParamSet, Track};
use vdyn_road::{RoadClass, RoadInput};
use vdyn_sim::{model_offsets, ramp, simulate, Integrator, Recorder, SimSettings};

/// The leaf vehicle.
const LEAF: &ModelAbi = &vdyn_kernels::tractor_semitrailer_leaf::ABI;

#[test]
fn road_input_for_the_leaf_kernel_uses_its_offsets() {
    let p = ParamSet::new(LEAF).unwrap();
    let road = study_road(RoadClass::C, 3).generate().unwrap();
    let v = 60.0 / 3.6;
    let input = RoadInput::for_model(road.clone(), v, &p).unwrap();
    let offsets = model_offsets(&p);
    assert_eq!(input.offsets(), offsets.as_slice());
    assert_eq!(input.channels(), LEAF.n_road);
    // Per axle (through its wheels' channels): one offset, increasing front to rear, the
    // front axle at 0.
    let per_axle: Vec<f64> = LEAF
        .axles
        .iter()
        .map(|a| {
            let chans: Vec<usize> = LEAF
                .wheels
                .iter()
                .filter(|w| w.axle == *a)
                .map(|w| w.road)
                .collect();
            let o = offsets[chans[0]];
            assert!(
                chans.iter().all(|&ch| offsets[ch] == o),
                "axle {a}: wheels at one offset"
            );
            o
        })
        .collect();
    println!("axle offsets: {per_axle:?}");
    assert_eq!(per_axle[0], 0.0);
    assert!(per_axle.windows(2).all(|w| w[1] > w[0]), "{per_axle:?}");
    // Each channel reads its track delayed by its offset.
    let mut u = [0.0; 24];
    let t = 7.3;
    input.fill(t, &mut u);
    for (i, ch) in LEAF.roads.iter().enumerate() {
        let prof = match ch.track {
            Track::Left => &road.left,
            Track::Right => &road.right,
        };
        let x = v * t - offsets[i];
        assert_eq!(u[i], prof.height(x));
        assert!((u[LEAF.n_road + i] - v * prof.slope(x)).abs() < 1e-12);
    }
    // The rear axle meets at t + Δ/v what the front axle met at t.
    let last = LEAF.wheels.last().unwrap().road;
    let mut later = [0.0; 24];
    input.fill(t + offsets[last] / v, &mut later);
    assert!((later[last] - u[0]).abs() < 1e-12);
}

struct Inputs(Vec<(f64, f64, f64)>);
impl Recorder for Inputs {
    fn record(&mut self, t: f64, _x: &[f64], u: &[f64], _y: &[f64]) {
        self.0.push((t, u[0], u[u.len() / 2]));
    }
}

#[test]
fn the_fade_in_scales_heights_and_rates_consistently() {
    assert_eq!(ramp(0.0, 2.0), (0.0, 0.0));
    assert_eq!(ramp(2.0, 2.0), (1.0, 0.0));
    assert_eq!(ramp(5.0, 0.0), (1.0, 0.0));
    let (r, rd) = ramp(0.5, 2.0);
    let h = 1e-6;
    assert!((rd - (ramp(0.5 + h, 2.0).0 - ramp(0.5 - h, 2.0).0) / (2.0 * h)).abs() < 1e-8);
    assert!((r - 0.5 * (1.0 - (std::f64::consts::PI * 0.25).cos())).abs() < 1e-15);
    // Record the input the model sees from the start: the rate is d/dt of the height.
    let p = ParamSet::new(LEAF).unwrap();
    let road = study_road(RoadClass::D, 1).generate().unwrap();
    let input = RoadInput::for_model(road, 2.0, &p).unwrap();
    let s = SimSettings {
        dt: 1e-3,
        integrator: Integrator::Rk4,
        ramp_s: 2.0,
        transient_s: 0.0,
        record_s: 3.0,
        runaway_limit: vdyn_sim::RunawayLimit::default(),
    };
    let mut rec = Inputs(Vec::new());
    simulate(&p, &input, &s, &mut rec).unwrap();
    let mut raw = [0.0; 24];
    for &(t, h, hd) in &rec.0 {
        input.fill(t, &mut raw);
        let (r, rd) = ramp(t, 2.0);
        assert_eq!(h, r * raw[0]);
        assert!((hd - (r * raw[LEAF.n_road] + rd * raw[0])).abs() < 1e-15);
    }
    assert!(rec.0.iter().any(|r| r.1 != 0.0));
    for w in rec.0.windows(3) {
        let fd = (w[2].1 - w[0].1) / (w[2].0 - w[0].0);
        assert!(
            (fd - w[1].2).abs() < 1e-2 * (1e-3 + w[1].2.abs()),
            "t = {}: {fd} vs {}",
            w[1].0,
            w[1].2
        );
    }
}

/// A flat road that turns NaN at `t_bad` in channel `k`.
struct Broken {
    n: usize,
    k: usize,
    t_bad: f64,
}

impl vdyn_sim::RoadSource for Broken {
    fn channels(&self) -> usize {
        self.n
    }
    fn fill(&self, t: f64, u: &mut [f64]) {
        u.fill(0.0);
        if t >= self.t_bad {
            u[self.k] = f64::NAN;
        }
    }
}

#[test]
fn a_non_finite_road_input_stops_the_run_naming_the_channel() {
    let p = ParamSet::new(LEAF).unwrap();
    for integrator in [
        Integrator::Rk4,
        Integrator::Dp45 {
            rtol: 1e-6,
            atol: 1e-9,
        },
    ] {
        let s = SimSettings {
            dt: 1e-3,
            integrator,
            ramp_s: 0.0,
            transient_s: 0.0,
            record_s: 1.0,
            runaway_limit: vdyn_sim::RunawayLimit::default(),
        };
        let road = Broken {
            n: LEAF.n_road,
            k: 2,
            t_bad: 0.5,
        };
        let mut rec = Inputs(Vec::new());
        let e = simulate(&p, &road, &s, &mut rec).unwrap_err();
        let msg = e.to_string();
        let channel = LEAF.roads[2].name;
        assert!(
            msg.contains(&format!("the height of channel `{channel}`")) && msg.contains("NaN"),
            "{integrator:?}: {msg}"
        );
        assert!(msg.starts_with("at t = 0.5"), "{integrator:?}: {msg}");
        assert!(
            rec.0.len() < 510,
            "{integrator:?}: recorded past the bad input"
        );
    }
}
