//! The quarter car for 1 s over a 50 mm cosine bump at 36 km/h, RK4 at 1 ms from the static
//! equilibrium; prints the wheel load (tire force) at 1 s and its highest value.
//! `examples/c/quarter_car_wheel_load.c` does the same through the generated C.

use core::f64::consts::TAU;

use vdyn_integrate::Rk4;
use vdyn_kernels::quarter_car as qc;

/// Speed (m/s), bump height (m), length (m) and start (m from the wheel at t = 0).
const SPEED: f64 = 10.0;
const HEIGHT: f64 = 0.05;
const LENGTH: f64 = 0.5;
const START: f64 = 2.0;
/// RK4 step (s) and steps (1 s).
const DT: f64 = 1e-3;
const STEPS: u32 = 1000;

/// The road under the wheel at time `t`: `[height, rate]`.
fn road(t: f64) -> [f64; qc::N_INPUT] {
    let s = SPEED * t - START;
    if (0.0..=LENGTH).contains(&s) {
        let w = TAU * s / LENGTH;
        [
            0.5 * HEIGHT * (1.0 - w.cos()),
            SPEED * (0.5 * HEIGHT * TAU / LENGTH * w.sin()),
        ]
    } else {
        [0.0, 0.0]
    }
}

fn main() {
    let p = qc::Params::new();
    let mut x = p.equilibrium();
    let mut y = [0.0; qc::N_OUTPUT];
    let mut peak = f64::NEG_INFINITY;
    let mut rk = Rk4::new();
    for k in 0..STEPS {
        let t = f64::from(k) * DT;
        rk.step(
            |t, x, dx| qc::derivatives(t, x, &road(t), p.values(), dx),
            t,
            &mut x,
            DT,
        );
        let t1 = f64::from(k + 1) * DT;
        qc::outputs(t1, &x, &road(t1), p.values(), &mut y);
        peak = peak.max(y[0]);
    }
    println!("wheel load at 1 s: {:.9} N", y[0]);
    println!("highest wheel load: {peak:.9} N");
}
