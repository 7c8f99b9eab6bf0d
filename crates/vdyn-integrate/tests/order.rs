//! Observed convergence orders of RK4 (4) and fixed-step Dormand–Prince (5).

mod common;

use common::*;
use core::ops::ControlFlow;
use vdyn_integrate::{integrate_fixed, DormandPrince45, Options};

/// Global error at `t_end` of a fixed-step run with `n` steps.
fn rk4_error<const N: usize>(
    f: fn(f64, &[f64; N], &mut [f64; N]),
    exact: fn(f64) -> [f64; N],
    t_end: f64,
    n: u64,
) -> f64 {
    let sol = integrate_fixed(f, 0.0, exact(0.0), t_end / n as f64, n, |_, _| {
        ControlFlow::Continue(())
    })
    .unwrap();
    assert!((sol.t - t_end).abs() < 1e-12);
    err(&sol.x, &exact(t_end))
}

fn dp_error<const N: usize>(
    f: fn(f64, &[f64; N], &mut [f64; N]),
    exact: fn(f64) -> [f64; N],
    t_end: f64,
    n: u64,
) -> f64 {
    let mut dp = DormandPrince45::new(Options::default()).unwrap();
    let mut x = exact(0.0);
    let h = t_end / n as f64;
    for k in 0..n {
        dp.step_fixed(f, k as f64 * h, &mut x, h).unwrap();
    }
    err(&x, &exact(t_end))
}

/// Orders from errors at n, 2n, 4n steps.
fn orders(e: &[f64]) -> Vec<f64> {
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn check(name: &str, errors: [f64; 3], lo: f64, hi: f64) {
    let p = orders(&errors);
    println!(
        "{name}: errors {:.3e} {:.3e} {:.3e}, observed orders {p:.3?}",
        errors[0], errors[1], errors[2]
    );
    for q in p {
        assert!(q > lo && q < hi, "{name}: order {q}");
    }
}

#[test]
fn rk4_is_fourth_order() {
    let e = |n| rk4_error(oscillator, oscillator_exact, 10.0, n);
    check("rk4 oscillator", [e(100), e(200), e(400)], 3.9, 4.1);
    let e = |n| rk4_error(forced, forced_exact, 5.0, n);
    check("rk4 forced", [e(20), e(40), e(80)], 3.9, 4.1);
    let e = |n| rk4_error(riccati, riccati_exact, 3.0, n);
    check("rk4 riccati", [e(40), e(80), e(160)], 3.9, 4.1);
}

#[test]
fn dormand_prince_is_fifth_order() {
    let e = |n| dp_error(oscillator, oscillator_exact, 10.0, n);
    check("dp5 oscillator", [e(25), e(50), e(100)], 4.8, 5.3);
    let e = |n| dp_error(forced, forced_exact, 5.0, n);
    check("dp5 forced", [e(20), e(40), e(80)], 4.8, 5.3);
    // Over longer spans the Riccati problem needs smaller steps to reach the asymptotic regime.
    let e = |n| dp_error(riccati, riccati_exact, 1.0, n);
    check("dp5 riccati", [e(20), e(40), e(80)], 4.8, 5.3);
}
