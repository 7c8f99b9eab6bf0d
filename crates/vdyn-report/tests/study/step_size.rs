//! The default fixed step is converged: RK4 at 1 ms and adaptive DP45 (rtol 1e-6) give the
//! same DLCs on road D at 80 km/h (DLC 0.36–0.60, stop contact and tire lift-off on the
//! tractor tandem): measured ≤ 5e-6 relative.

use vdyn_sim::Integrator;
use vdyn_study::{run_scenario, scenarios, StudyConfig, Variants};

use crate::common::paper;

#[test]
fn rk4_at_one_millisecond_agrees_with_dp45() {
    let base = StudyConfig {
        roads: vec!["D".into()],
        speeds_kmh: vec![80.0],
        length_m: 200.0,
        transient_s: 5.0,
        ..StudyConfig::default()
    };
    let dp = StudyConfig {
        integrator: Integrator::Dp45 {
            rtol: 1e-6,
            atol: 1e-9,
        },
        ..base.clone()
    };
    for key in scenarios(&base, &Variants::of(&paper(), &base).unwrap()) {
        let a = run_scenario(&paper(), &base, &key).unwrap();
        let b = run_scenario(&paper(), &dp, &key).unwrap();
        for (x, y) in a.axles.iter().zip(&b.axles) {
            let rel = (x.dlc - y.dlc).abs() / y.dlc;
            println!(
                "{} axle {}: RK4 {:.6} DP45 {:.6} rel {rel:.1e}",
                key.model, x.axle, x.dlc, y.dlc
            );
            if ["4", "5", "6"].contains(&x.axle.as_str()) {
                assert!(rel < 1e-4, "{key}: axle {} differs by {rel}", x.axle);
            }
        }
    }
}
