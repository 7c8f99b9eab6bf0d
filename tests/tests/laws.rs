//! Piecewise laws through a generated kernel: the leaf spring's stops (continuous force, rate
//! `k` inside the travel and `k_stop` beyond, travels measured from the ride position) and the
//! tire's lift-off.

use vdyn_kernels::tractor_semitrailer_leaf as leaf;
use vdyn_model::Model;

fn output(name: &str) -> usize {
    leaf::OUTPUTS
        .iter()
        .position(|o| *o == name)
        .unwrap_or_else(|| panic!("no output {name}"))
}

fn coord(name: &str) -> usize {
    leaf::COORDINATES.iter().position(|c| *c == name).unwrap()
}

/// Spring force of `spring_4L` and tire force of `tire_4L` with axle 4 moved by `dz` from
/// equilibrium.
fn forces(p: &leaf::Params, dz: f64) -> (f64, f64) {
    let mut x = p.equilibrium();
    x[coord("axle_4.z")] += dz;
    let mut y = [0.0; leaf::N_OUTPUT];
    leaf::outputs(0.0, &x, &[0.0; leaf::N_INPUT], p.values(), &mut y);
    let tire = leaf::WHEELS
        .iter()
        .find(|w| w.name == "tire_4L")
        .unwrap()
        .force_output;
    (y[output("spring_force_4L")], y[tire])
}

#[test]
fn leaf_spring_stops_are_continuous_with_the_stop_rate_beyond_the_travel() {
    let p = leaf::Params::new();
    let get = |n: &str| leaf::Kernel::get_param(&p, n).unwrap();
    let (k, k_stop) = (get("C_t"), get("C_t_stop"));
    let (bump, rebound) = (get("leaf_bump_travel"), get("leaf_rebound_travel"));
    let slope = |a: f64, b: f64| (forces(&p, b).0 - forces(&p, a).0) / (b - a);
    let h = 1e-4;
    // Moving the axle up compresses the spring (deflection = axle - seat).
    assert!((slope(0.0, h) / k - 1.0).abs() < 1e-9);
    assert!((slope(bump - 2.0 * h, bump - h) / k - 1.0).abs() < 1e-9);
    assert!((slope(bump + h, bump + 2.0 * h) / k_stop - 1.0).abs() < 1e-9);
    assert!((slope(-rebound + h, -rebound + 2.0 * h) / k - 1.0).abs() < 1e-9);
    assert!((slope(-rebound - 2.0 * h, -rebound - h) / k_stop - 1.0).abs() < 1e-9);
    // Continuity at the stops: across ±1 nm the force changes by no more than the stop
    // rate allows (a discontinuous law would jump by k·travel, kilonewtons).
    for edge in [bump, -rebound] {
        let jump = forces(&p, edge + 1e-9).0 - forces(&p, edge - 1e-9).0;
        assert!(
            jump.abs() <= 2.5e-9 * k_stop,
            "force jumps by {jump} N at {edge} m"
        );
    }
}

#[test]
fn tire_lifts_off_instead_of_pulling() {
    let p = leaf::Params::new();
    let (_, static_tire) = forces(&p, 0.0);
    assert!(static_tire > 0.0);
    let kt = leaf::Kernel::get_param(&p, "CL_t").unwrap();
    // Lift the axle beyond the tire's static compression: the contact force is zero, not negative.
    let compression = static_tire / kt;
    let (_, lifted) = forces(&p, compression * 1.5);
    assert_eq!(lifted, 0.0);
    let (_, touching) = forces(&p, compression * 0.5);
    assert!((touching - 0.5 * static_tire).abs() < 1e-6 * static_tire);
}
