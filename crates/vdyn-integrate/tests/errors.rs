//! Failures are reported as errors naming the time (and component), never as panics.

use core::ops::ControlFlow;
use vdyn_integrate::{integrate_fixed, DormandPrince45, IntegrateError, Options};

fn go(_: f64, _: &[f64; 3]) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

#[test]
fn rk4_reports_first_non_finite_component() {
    // Component 1 blows up at t = 1 (y' = y², y(0) = 1); component 0 stays finite.
    let f = |_t: f64, x: &[f64; 3], dx: &mut [f64; 3]| *dx = [0.0, x[1] * x[1], 0.0];
    let e = integrate_fixed(f, 0.0, [1.0, 1.0, 1.0], 0.01, 1000, go).unwrap_err();
    match e {
        IntegrateError::NonFiniteState { t, index } => {
            assert_eq!(index, 1);
            assert!(t > 0.9 && t < 1.2, "{t}");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .contains("state component 1 became non-finite at t = "),
        "{e}"
    );
}

#[test]
fn dp_reports_non_finite_derivative_at_start() {
    let f = |_t: f64, _x: &[f64; 3], dx: &mut [f64; 3]| *dx = [0.0, 0.0, f64::NAN];
    let mut dp = DormandPrince45::new(Options::default()).unwrap();
    let (mut t, mut x) = (0.5, [0.0; 3]);
    let e = dp.advance_to(f, &mut t, &mut x, 1.0).unwrap_err();
    assert_eq!(e, IntegrateError::NonFiniteDerivative { t: 0.5, index: 2 });
}

#[test]
fn dp_reports_where_the_right_hand_side_fails() {
    // A model that produces NaN in component 0 once t > 0.3.
    let f = |t: f64, x: &[f64; 3], dx: &mut [f64; 3]| {
        *dx = [if t > 0.3 { f64::NAN } else { -x[0] }, 0.0, 0.0];
    };
    let mut dp = DormandPrince45::new(Options::default()).unwrap();
    let (mut t, mut x) = (0.0, [1.0; 3]);
    let e = dp.advance_to(f, &mut t, &mut x, 1.0).unwrap_err();
    match e {
        IntegrateError::NonFiniteState { t: tb, index } => {
            assert_eq!(index, 0);
            assert!((tb - 0.3).abs() < 1e-6, "{tb}");
        }
        other => panic!("{other:?}"),
    }
    // The state is the last accepted one, before the failure.
    assert!(t <= 0.3 && x[0].is_finite());
}

#[test]
fn dp_blow_up_is_an_error() {
    let f = |_t: f64, x: &[f64; 1], dx: &mut [f64; 1]| dx[0] = x[0] * x[0];
    let mut dp = DormandPrince45::new(Options::default()).unwrap();
    let (mut t, mut x) = (0.0, [1.0]);
    let e = dp.advance_to(f, &mut t, &mut x, 2.0).unwrap_err();
    assert!(
        matches!(
            e,
            IntegrateError::StepSizeUnderflow { .. } | IntegrateError::NonFiniteState { .. }
        ),
        "{e:?}"
    );
    // The numerical solution may step just past the singularity at t = 1 before failing.
    assert!(t > 0.999 && t < 1.01, "{t}");
    println!("blow-up: {e}");
}

#[test]
fn step_limit_and_invalid_input() {
    let osc = |_t: f64, x: &[f64; 2], dx: &mut [f64; 2]| *dx = [x[1], -x[0]];
    let opts = Options {
        max_steps: 10,
        ..Options::default()
    };
    let mut dp = DormandPrince45::new(opts).unwrap();
    let (mut t, mut x) = (0.0, [1.0, 0.0]);
    let e = dp.advance_to(osc, &mut t, &mut x, 100.0).unwrap_err();
    assert!(
        matches!(e, IntegrateError::TooManySteps { steps: 10, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("step limit of 10 steps"));
    for t_end in [t - 1.0, f64::NAN, f64::INFINITY] {
        let e = dp.advance_to(osc, &mut t, &mut x, t_end).unwrap_err();
        assert!(matches!(e, IntegrateError::InvalidTime { .. }), "{e:?}");
    }
    let mut bad = [f64::NAN, 0.0];
    let t_end = t + 1.0;
    let e = dp.advance_to(osc, &mut t, &mut bad, t_end).unwrap_err();
    assert!(matches!(e, IntegrateError::NonFiniteState { index: 0, .. }));
    // Samples out of order.
    let mut dp = DormandPrince45::new(Options::default()).unwrap();
    let e = dp
        .solve_at(osc, 0.0, [1.0, 0.0], [0.5, 0.2], |_, _| {
            ControlFlow::Continue(())
        })
        .unwrap_err();
    assert!(matches!(e, IntegrateError::InvalidTime { .. }));
    for h in [0.0, -1.0, f64::NAN] {
        let e = integrate_fixed(
            osc,
            0.0,
            [1.0, 0.0],
            h,
            10,
            |_, _| ControlFlow::Continue(()),
        )
        .unwrap_err();
        assert!(
            matches!(e, IntegrateError::InvalidStep { h: got } if got.to_bits() == h.to_bits())
        );
    }
}

#[test]
fn invalid_options() {
    let d = Options::default();
    for (o, name) in [
        (Options { rtol: -1.0, ..d }, "rtol"),
        (
            Options {
                rtol: f64::NAN,
                ..d
            },
            "rtol",
        ),
        (Options { atol: 0.0, ..d }, "atol"),
        (Options { h_max: 0.0, ..d }, "h_max"),
        (
            Options {
                h_init: Some(-1.0),
                ..d
            },
            "h_init",
        ),
        (Options { safety: 1.5, ..d }, "safety"),
        (Options { fac_min: 0.0, ..d }, "fac_min"),
        (Options { fac_max: 0.5, ..d }, "fac_max"),
        (Options { beta: 0.3, ..d }, "beta"),
        (Options { max_steps: 0, ..d }, "max_steps"),
    ] {
        let e = DormandPrince45::<[f64; 1]>::new(o).unwrap_err();
        assert!(
            matches!(e, IntegrateError::InvalidOption { name: n, .. } if n == name),
            "{e:?}"
        );
        assert!(e.to_string().contains(name));
    }
}

#[test]
fn early_stop_by_observer() {
    let osc = |_t: f64, x: &[f64; 2], dx: &mut [f64; 2]| *dx = [x[1], -x[0]];
    let sol = integrate_fixed(osc, 0.0, [1.0, 0.0], 0.1, 100, |t, _| {
        if t >= 0.5 - 1e-12 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert!(sol.stopped && sol.stats.accepted == 5 && (sol.t - 0.5).abs() < 1e-12);
    let mut dp = DormandPrince45::new(Options::default()).unwrap();
    let times = (0..100).map(|k| k as f64 * 0.1);
    let sol = dp
        .solve_at(osc, 0.0, [1.0, 0.0], times, |t, _| {
            if t >= 0.3 - 1e-12 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert!(sol.stopped && (sol.t - 0.3).abs() < 1e-12);
}
