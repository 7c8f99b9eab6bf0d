//! Known answer: the quarter car on one sinusoid against its analytic frequency response.
//!
//! In the linear regime (no lift-off) the steady-state dynamic tire force is
//! `F = (kt + ct·s)(H − Zu)` with `Zu` from the 2-DOF transfer function at `s = iω`; over a
//! whole number of periods the sampled standard deviation of a sinusoid is its amplitude
//! over √2, so DLC = |F|/(√2·F_static).

use vdyn_model::ParamSet;
use vdyn_sim::{model_offsets, simulate, AxleMeter, Integrator, Record, SimSettings, Sinusoid};

/// A complex number, enough for a 2×2 solve.
#[derive(Clone, Copy, Debug)]
struct C(f64, f64);
impl std::ops::Add for C {
    type Output = C;
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
}
impl std::ops::Sub for C {
    type Output = C;
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
}
impl std::ops::Mul for C {
    type Output = C;
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
}
impl std::ops::Div for C {
    type Output = C;
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
}
impl C {
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

fn param(p: &ParamSet, name: &str) -> f64 {
    p.get(name)
        .unwrap_or_else(|| panic!("quarter car has `{name}`"))
}

/// |F_dyn|/|H| at angular frequency w.
fn force_gain(p: &ParamSet, w: f64) -> f64 {
    let (ms, mu, ks, cs, kt, ct) = (
        param(p, "ms"),
        param(p, "mu"),
        param(p, "ks"),
        param(p, "cs"),
        param(p, "kt"),
        param(p, "ct"),
    );
    let s = C(0.0, w);
    let r = |x: f64| C(x, 0.0);
    let susp = r(ks) + r(cs) * s;
    let tire = r(kt) + r(ct) * s;
    // (ms s² + susp) Zs − susp Zu = 0;  −susp Zs + (mu s² + susp + tire) Zu = tire H.
    let a = r(ms) * s * s + susp;
    let d = r(mu) * s * s + susp + tire;
    let zu = tire * a / (a * d - susp * susp);
    (tire * (r(1.0) - zu)).abs()
}

#[test]
fn quarter_car_dlc_matches_the_frequency_response() {
    let p = ParamSet::new(&vdyn_kernels::quarter_car::ABI).unwrap();
    let f_static = vdyn_analysis::static_axle_loads(&p)[0];
    let speed = 20.0;
    let amplitude = 1e-3;
    // 1 Hz (near body bounce), 2 and 5 Hz, 12.5 Hz (wheel hop): whole periods of 1 ms steps.
    for wavelength in [20.0, 10.0, 4.0, 1.6] {
        let road = Sinusoid::new(amplitude, wavelength, speed, model_offsets(&p)).unwrap();
        let f_hz = road.frequency_hz();
        let periods = 20.0;
        let s = SimSettings {
            dt: 1e-3,
            integrator: Integrator::Rk4,
            ramp_s: 2.0,
            transient_s: 30.0,
            record_s: periods / f_hz,
            runaway_limit: vdyn_sim::RunawayLimit::default(),
        };
        let mut meter = AxleMeter::new(Record::new(&p, s.record_steps(), 20, speed, s.dt).unwrap());
        simulate(&p, &road, &s, &mut meter).unwrap();
        let measured = meter.results().unwrap();
        let r = &measured.axles[0];
        let expected = force_gain(&p, 2.0 * std::f64::consts::PI * f_hz) * amplitude
            / (2f64.sqrt() * f_static);
        let rel = (r.dlc - expected).abs() / expected;
        println!(
            "{f_hz:5.2} Hz: DLC {:.6e} simulated, {expected:.6e} analytic, rel. error {rel:.2e}, stderr {:.1e}",
            r.dlc, r.dlc_stderr
        );
        assert_eq!(r.liftoff_fraction, 0.0);
        assert!(rel < 1e-3, "{f_hz} Hz: relative error {rel}");
        // A sinusoidal force F = F_static·(1 + a·sin) of amplitude a = √2·DLC over whole
        // periods: mean((F/F_static)⁴) = 1 + 3a² + 3a⁴/8, lighter-tailed than Gaussian.
        let a2 = 2.0 * expected * expected;
        let fourth = 1.0 + 3.0 * a2 + 3.0 * a2 * a2 / 8.0;
        let measured_fourth = r.metrics["fourth_power"];
        let rel4 = (measured_fourth - fourth).abs() / (fourth - 1.0);
        println!("  fourth-power ratio {measured_fourth:.9} simulated, {fourth:.9} closed form, rel. error of its excess {rel4:.2e}");
        assert!(rel4 < 2e-3, "{f_hz} Hz: fourth-power excess off by {rel4}");
        let gauss = vdyn_sim::gaussian_fourth_moment(r.dlc);
        assert_eq!(r.metrics["stress_factor"], gauss);
        assert!(
            measured_fourth < gauss,
            "a sinusoid has a lighter tail than a Gaussian"
        );
    }
}
