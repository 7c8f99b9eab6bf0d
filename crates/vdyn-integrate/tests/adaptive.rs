//! The adaptive integrator meets its tolerance and its error scales with it.

mod common;

use common::*;
use core::ops::ControlFlow;
use vdyn_integrate::{DormandPrince45, Options};

/// Max global error over 10 periods of the oscillator, sampled every 1 s (sparse enough
/// that sampling does not limit the step).
fn oscillator_run(rtol: f64) -> (f64, vdyn_integrate::Stats) {
    let mut dp = DormandPrince45::new(Options::with_tolerances(rtol, rtol * 1e-3)).unwrap();
    let t_end = 20.0 * core::f64::consts::PI;
    let n = t_end as usize;
    let times = (0..=n).map(|k| k as f64).chain(core::iter::once(t_end));
    let mut worst = 0.0_f64;
    let sol = dp
        .solve_at(oscillator, 0.0, [1.0, 0.0], times, |t, x| {
            worst = worst.max(err(x, &oscillator_exact(t)));
            ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(sol.t, t_end);
    (worst, sol.stats)
}

#[test]
fn oscillator_error_follows_tolerance() {
    let mut prev: Option<f64> = None;
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let (e, stats) = oscillator_run(rtol);
        println!(
            "rtol {rtol:.0e}: max error over 10 periods {e:.2e} ({:.2}×rtol), {stats:?}",
            e / rtol
        );
        assert!(e < 10.0 * rtol, "rtol {rtol}: error {e}");
        if let Some(p) = prev {
            // 100× tighter tolerance: error falls about 100× (at least 50×).
            assert!(p / e > 50.0, "error ratio {}", p / e);
        }
        prev = Some(e);
    }
}

#[test]
fn nonlinear_and_forced_problems_meet_tolerance() {
    for rtol in [1e-5, 1e-8] {
        let mut dp = DormandPrince45::new(Options::with_tolerances(rtol, rtol)).unwrap();
        let (mut t, mut x) = (0.0, riccati_exact(0.0));
        for k in 1..=50 {
            let te = 0.1 * k as f64;
            dp.advance_to(riccati, &mut t, &mut x, te).unwrap();
            assert_eq!(t, te);
            let e = err(&x, &riccati_exact(te));
            assert!(e < 10.0 * rtol, "riccati rtol {rtol} t {te}: {e}");
        }
        let mut dp = DormandPrince45::new(Options::with_tolerances(rtol, rtol)).unwrap();
        let (mut t, mut x) = (0.0, forced_exact(0.0));
        dp.advance_to(forced, &mut t, &mut x, 20.0).unwrap();
        let e = err(&x, &forced_exact(20.0));
        assert!(e < 10.0 * rtol, "forced rtol {rtol}: {e}");
    }
}

/// Sampling does not change the trajectory much, and the FSAL derivative is reused between
/// calls: continuing from the state where the last call ended costs 6 evaluations per step.
#[test]
fn fsal_reuse_and_sample_cost() {
    let mut dp = DormandPrince45::new(Options::with_tolerances(1e-8, 1e-11)).unwrap();
    let (mut t, mut x) = (0.0, [1.0, 0.0]);
    dp.advance_to(oscillator, &mut t, &mut x, 1.0).unwrap();
    let s = dp.advance_to(oscillator, &mut t, &mut x, 2.0).unwrap();
    assert_eq!(s.rhs_evals, 6 * (s.accepted + s.rejected), "{s:?}");
    // Changing the state in between forces a fresh evaluation.
    x[0] += 1e-9;
    let s = dp.advance_to(oscillator, &mut t, &mut x, 3.0).unwrap();
    assert_eq!(s.rhs_evals, 6 * (s.accepted + s.rejected) + 1, "{s:?}");
    // Zero-length advance does nothing.
    assert_eq!(
        dp.advance_to(oscillator, &mut t, &mut x, 3.0)
            .unwrap()
            .rhs_evals,
        0
    );
}

/// `h_max` bounds every step.
#[test]
fn h_max_is_respected() {
    let opts = Options {
        h_max: 0.01,
        ..Options::with_tolerances(1e-3, 1e-3)
    };
    let mut dp = DormandPrince45::new(opts).unwrap();
    let (mut t, mut x) = (0.0, [1.0, 0.0]);
    let s = dp.advance_to(oscillator, &mut t, &mut x, 1.0).unwrap();
    assert!(s.accepted >= 100, "{s:?}");
}
