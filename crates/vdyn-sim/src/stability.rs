//! Numerical instability is not physics: before integrating with RK4, the step is checked
//! against the eigenvalues of the linearised model at its static equilibrium.
//!
//! RK4 applied to `ẋ = λx` multiplies the state by `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`,
//! `z = λ·dt`, each step: the integration of that mode is stable when `|R(z)| ≤ 1`. Along
//! every ray from the origin into the left half-plane the stable set is one interval
//! `(0, r*]` (`r*` = 2.785 on the negative real axis, 2√2 on the imaginary axis, between
//! 2.6 and 3 in between; tested), so each eigenvalue has one largest stable step `r*(arg λ)/|λ|`, and the model's is
//! the smallest of them. A mode that grows physically (`Re λ > 0`) is not a numerical
//! matter; only its oscillation counts (its eigenvalue is taken on the imaginary axis).

use vdyn_analysis::{Complex, Mode};
use vdyn_model::ParamSet;

use crate::error::ConfigError;
use crate::num::{sig, Num};
use crate::params::{unusual_overrides, Override};

/// RK4's amplification factor `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`.
pub fn rk4_amplification(z: Complex<f64>) -> Complex<f64> {
    (((z / 24.0 + 1.0 / 6.0) * z + 0.5) * z + 1.0) * z + 1.0
}

/// Largest `r` with `|R(r·d)| ≤ 1` on all of `(0, r]`, for a unit direction `d` in the
/// closed left half-plane (bisection on the interval, to 1e-12 relative).
fn rk4_boundary(d: Complex<f64>) -> f64 {
    let inside = |r: f64| rk4_amplification(d * r).norm() <= 1.0 + 1e-12;
    let (mut lo, mut hi) = (0.0, 4.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if inside(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The largest stable RK4 step (s) for a mode with eigenvalue `lambda` (1/s); infinite for
/// a mode with no decaying or oscillating part (`λ` real and `≥ 0`).
pub fn rk4_max_step(lambda: Complex<f64>) -> f64 {
    let l = Complex::new(lambda.re.min(0.0), lambda.im);
    let r = l.norm();
    if r == 0.0 {
        f64::INFINITY
    } else {
        rk4_boundary(l / r) / r
    }
}

/// The step limit of a model: the largest stable RK4 step and the mode that sets it.
#[derive(Clone, Debug)]
pub struct StepLimit {
    /// Largest stable RK4 step, s.
    pub max_step_s: f64,
    /// The mode with the smallest stable step.
    pub mode: Mode,
    /// Largest stable step of every eigenvalue, s (for counting the modes a step fails).
    pub steps_s: Vec<f64>,
}

impl StepLimit {
    /// Modes that RK4 with step `dt` integrates unstably.
    pub fn unstable_modes(&self, dt: f64) -> usize {
        self.steps_s
            .iter()
            .filter(|&&h| dt > h * STEP_SLACK)
            .count()
    }
}

/// Relative slack on the limit, for the rounding of the eigenvalues.
const STEP_SLACK: f64 = 1.0 + 1e-9;

/// The RK4 step limit of `M` with parameters `p`; `None` when no mode limits the step or
/// the modal analysis cannot run (a run then goes ahead, and a divergence is classified by
/// re-running with finer steps).
pub fn rk4_limit(p: &ParamSet) -> Option<StepLimit> {
    let eig = vdyn_analysis::eigenvalues(p).ok()?;
    let steps_s: Vec<f64> = eig.iter().map(|&l| rk4_max_step(l)).collect();
    let (i, &max_step_s) = steps_s
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    if !max_step_s.is_finite() {
        return None;
    }
    let mode = vdyn_analysis::mode_of(p, eig[i]).ok()?;
    Some(StepLimit {
        max_step_s,
        mode,
        steps_s,
    })
}

/// The largest step of the 1-2-5 series at most `0.9·x`: a round value with a margin for
/// the stiffening of contacts and stops beyond the linear model.
pub fn round_step_below(x: f64) -> f64 {
    let x = 0.9 * x;
    let k = x.log10().floor();
    // Parsed, so that the value is the exact decimal (`2e-5`, not `2.0000000000000003e-5`).
    let step = |m: u8| format!("{m}e{k}").parse::<f64>().unwrap_or(f64::NAN);
    [5, 2, 1]
        .into_iter()
        .map(step)
        .find(|&s| s <= x)
        .unwrap_or_else(|| step(1))
}

/// Refuse an RK4 step `dt` that is beyond the stability limit of `M` with parameters `p`
/// (`overrides` applied), naming the mode, its frequency and the largest stable step.
pub fn check_rk4_step(p: &ParamSet, overrides: &[Override], dt: f64) -> Result<(), ConfigError> {
    let Some(limit) = rk4_limit(p) else {
        return Ok(());
    };
    if dt <= limit.max_step_s * STEP_SLACK {
        return Ok(());
    }
    let model = p.model();
    let unusual = unusual_overrides(model, overrides);
    let defaults = (!overrides.is_empty())
        .then(|| rk4_limit(&ParamSet::new(model).ok()?).map(|l| l.max_step_s))
        .flatten();
    let mut hint = String::new();
    if !unusual.is_empty() {
        hint.push_str(&format!(
            "; or check the parameters: {}",
            unusual.join("; ")
        ));
    }
    if let Some(h) = defaults {
        hint.push_str(&format!(
            " (with the spec defaults the largest stable step is {} s)",
            Num(sig(h, 3))
        ));
    }
    Err(ConfigError::UnstableStep {
        model: model.name.to_string(),
        dt,
        max_step_s: sig(limit.max_step_s, 3),
        mode: describe(&limit.mode),
        unstable_modes: limit.unstable_modes(dt),
        suggested_s: round_step_below(limit.max_step_s),
        hint,
    })
}

/// `axle_5.z 97%, 8 532 Hz, ζ = 0.62` (an oscillating mode) or `axle_5.z 97%, a
/// relaxation mode, rate 3.1e5 1/s` (a real eigenvalue).
fn describe(m: &Mode) -> String {
    let who = m.dominant(0.1);
    if m.damped_hz > 0.0 {
        format!(
            "{who}: {} Hz, ζ = {:.3}",
            Num(sig(m.natural_hz, 3)),
            m.damping_ratio
        )
    } else {
        format!(
            "{who}: a relaxation mode, rate {} 1/s",
            Num(sig(m.eigenvalue.norm(), 3))
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boundary_of_rk4_on_the_axes() {
        // Negative real axis: 1 − r + r²/2 − r³/6 + r⁴/24 = −1 at r = 2.785293563…
        let real = rk4_max_step(Complex::new(-1.0, 0.0));
        assert!((real - 2.785_293_563_405_282).abs() < 1e-9, "{real}");
        // Imaginary axis: |R(iy)|² = 1 − y⁶/72 + y⁸/576 = 1 at y = √8.
        let imag = rk4_max_step(Complex::new(0.0, 1.0));
        assert!((imag - 8f64.sqrt()).abs() < 1e-9, "{imag}");
        // Scaling: ten times faster, ten times smaller step.
        let l = Complex::new(-300.0, 4000.0);
        assert!((rk4_max_step(l * 10.0) * 10.0 - rk4_max_step(l)).abs() < 1e-15);
        // A growing mode counts by its oscillation only; a static one does not limit.
        assert_eq!(
            rk4_max_step(Complex::new(5.0, 1.0)),
            rk4_max_step(Complex::new(0.0, 1.0))
        );
        assert_eq!(rk4_max_step(Complex::new(0.0, 0.0)), f64::INFINITY);
    }

    #[test]
    fn the_stable_set_on_every_ray_is_one_interval() {
        for k in 0..=400 {
            let th = std::f64::consts::FRAC_PI_2 * (1.0 + k as f64 / 200.0);
            let d = Complex::new(th.cos(), th.sin());
            let r = rk4_boundary(d);
            assert!((2.6..3.0).contains(&r), "{th}: {r}");
            for j in 1..=1000 {
                let x = 4.0 * j as f64 / 1000.0;
                let inside = rk4_amplification(d * x).norm() <= 1.0 + 1e-12;
                assert_eq!(inside, x <= r, "direction {th}, radius {x}, boundary {r}");
            }
        }
    }

    #[test]
    fn round_steps() {
        assert_eq!(round_step_below(4.1e-5), 2e-5);
        assert_eq!(round_step_below(2.9e-3), 2e-3);
        assert_eq!(round_step_below(1.0e-3), 5e-4);
        assert_eq!(round_step_below(6.0e-3), 5e-3);
    }
}
