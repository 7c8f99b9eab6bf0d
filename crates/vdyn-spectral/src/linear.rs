//! The model linearised at its static equilibrium, with the columns of laws that are not
//! smooth there found and replaced by their Gaussian expectation (statistical linearisation).

use nalgebra::{DMatrix, DVector};
use vdyn_analysis::{state_space, StateSpace};
use vdyn_model::ParamSet;

use crate::error::SpectralError;
use crate::gauss::normal_rule;

/// Relative step of the linearisation (see [`vdyn_analysis::state_space`]).
pub const LINEAR_STEP: f64 = 1e-4;

/// Ratio of the two steps whose slopes decide whether a state's column is smooth.
const SMOOTHNESS_RATIO: f64 = 16.0;

/// A column whose slopes at the two steps differ by more than this share of its largest
/// entry is not smooth at the equilibrium: a law like `|ẇ|^β·sign(ẇ)` (β = 1.8: the slopes
/// differ by 16^0.8 ≈ 9×), not a smooth nonlinearity (kinematics: a relative change of
/// order `(16·step)²`, 3e-6).
const SMOOTHNESS_TOL: f64 = 1e-3;

/// A row of a statistically linearised column whose equivalent differs from the tangent by
/// at most this share of the column's largest entry is the tangent's: the difference is
/// the rule's rounding (a kinematic row `q̇ = v` gives 1 ± 1e-16).
const DEPENDENT_TOL: f64 = 1e-12;

/// The model of a parameter set linearised at its static equilibrium on a flat road.
#[derive(Clone, Debug)]
pub struct LinearModel {
    params: ParamSet,
    x0: Vec<f64>,
    f0: Vec<f64>,
    y0: Vec<f64>,
    tangent: StateSpace,
    nonsmooth: Vec<usize>,
    offsets: Vec<f64>,
    rule: (Vec<f64>, Vec<f64>),
}

impl LinearModel {
    /// The model of `p` at its static equilibrium: the tangent state space, the road
    /// channels' offsets, and the states whose columns are not smooth there (found by
    /// comparing the central slopes at two steps, [`LinearModel::nonsmooth`]).
    pub fn new(p: &ParamSet) -> Result<Self, SpectralError> {
        let m = p.model();
        let x0 = p.equilibrium().to_vec();
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(SpectralError::NoEquilibrium(m.name));
        }
        let not_finite = |what: &str| SpectralError::NotFinite {
            model: m.name,
            what: what.to_string(),
        };
        let tangent = state_space(p, &x0, LINEAR_STEP);
        for (name, mat) in [
            ("A", &tangent.a),
            ("B", &tangent.b),
            ("C", &tangent.c),
            ("D", &tangent.d),
        ] {
            if mat.iter().any(|v| !v.is_finite()) {
                return Err(not_finite(&format!("matrix {name}")));
            }
        }
        let coarse = state_space(p, &x0, LINEAR_STEP * SMOOTHNESS_RATIO);
        let nonsmooth = (0..m.n_state)
            .filter(|&k| {
                let (fine, wide) = (tangent.a.column(k), coarse.a.column(k));
                let scale = fine.amax().max(wide.amax());
                scale > 0.0 && (wide - fine).amax() > SMOOTHNESS_TOL * scale
            })
            .collect();
        let (mut f0, mut y0) = (vec![0.0; m.n_state], vec![0.0; m.n_output]);
        let u0 = vec![0.0; m.n_input()];
        m.derivatives_outputs(0.0, &x0, &u0, p.values(), &mut f0, &mut y0)
            .map_err(|e| not_finite(&e.to_string()))?;
        let mut offsets = vec![0.0; m.n_road];
        m.road_offsets(p.values(), &mut offsets)
            .map_err(|e| not_finite(&e.to_string()))?;
        Ok(LinearModel {
            params: p.clone(),
            x0,
            f0,
            y0,
            tangent,
            nonsmooth,
            offsets,
            rule: normal_rule(),
        })
    }

    /// The parameter set.
    pub fn params(&self) -> &ParamSet {
        &self.params
    }

    /// The tangent state space at the equilibrium.
    pub fn tangent(&self) -> &StateSpace {
        &self.tangent
    }

    /// The outputs at the equilibrium (static loads).
    pub fn static_outputs(&self) -> &[f64] {
        &self.y0
    }

    /// Each road channel's distance behind the front axle's contact point, m.
    pub fn offsets(&self) -> &[f64] {
        &self.offsets
    }

    /// The rows of `A` in which the [`LinearModel::nonsmooth`] columns' equivalents at any of
    /// the rms values `probes` (one list per probe, one rms per such state) differ from the
    /// tangent by more than rounding: where a statistical linearisation changes `A`
    /// (the shipped air vehicles: each air column's own acceleration).
    pub fn dependent_rows(&self, probes: &[Vec<f64>]) -> Vec<usize> {
        let mut rows = Vec::new();
        for sigmas in probes {
            for (&k, &s) in self.nonsmooth.iter().zip(sigmas) {
                let (col, _) = self.equivalent_columns(k, s);
                rows.extend(changed_rows(col.as_slice(), &self.tangent.a, k));
            }
        }
        rows.sort_unstable();
        rows.dedup();
        rows
    }

    /// Whether the equivalent `a` (as [`LinearModel::equivalent`]) differs from the tangent
    /// in the nonsmooth columns only at `rows` (up to rounding, as
    /// [`LinearModel::dependent_rows`]).
    pub fn changes_only_in(&self, a: &DMatrix<f64>, rows: &[usize]) -> bool {
        self.nonsmooth.iter().all(|&k| {
            let col: Vec<f64> = a.column(k).iter().copied().collect();
            changed_rows(&col, &self.tangent.a, k)
                .iter()
                .all(|i| rows.contains(i))
        })
    }

    /// The states (indices into `[q, q̇]`) whose columns of `A` are not smooth at the
    /// equilibrium: each is statistically linearised ([`LinearModel::equivalent_columns`]).
    /// The shipped air vehicles: the air columns' rates (orifice law `K·|ẇ|^β`).
    pub fn nonsmooth(&self) -> &[usize] {
        &self.nonsmooth
    }

    /// The name of state `k`: a coordinate, or its rate with a `'`.
    pub fn state_name(&self, k: usize) -> String {
        let m = self.params.model();
        match m.coordinates.get(k) {
            Some(c) => (*c).to_string(),
            None => format!("{}'", m.coordinates.get(k - m.n_coord).unwrap_or(&"?")),
        }
    }

    /// The columns `k` of `A` and `C` statistically linearised for a Gaussian state of rms
    /// `sigma` about the equilibrium (the others held there): `E[∂f/∂x_k]`, computed by
    /// Stein's identity as `E[(f(x₀ + s·e_k) − f(x₀))·s]/σ²` with the Gauss–Hermite rule
    /// (no derivative of the law is needed). Exact for a linear column; for a law
    /// `K·|s|^β·sign(s)` it is `K·β·E|s|^(β−1)` (Roberts & Spanos). A non-positive
    /// `sigma` gives the tangent column.
    pub fn equivalent_columns(&self, k: usize, sigma: f64) -> (DVector<f64>, DVector<f64>) {
        if sigma.is_nan() || sigma <= 0.0 {
            return (
                self.tangent.a.column(k).into_owned(),
                self.tangent.c.column(k).into_owned(),
            );
        }
        let m = self.params.model();
        let (ns, ny) = (m.n_state, m.n_output);
        let (mut a, mut c) = (DVector::zeros(ns), DVector::zeros(ny));
        let (mut f, mut y) = (vec![0.0; ns], vec![0.0; ny]);
        let u0 = vec![0.0; m.n_input()];
        let mut x = self.x0.clone();
        let second: f64 = self
            .rule
            .0
            .iter()
            .zip(&self.rule.1)
            .map(|(x, w)| w * x * x)
            .sum();
        for (xi, w) in self.rule.0.iter().zip(&self.rule.1) {
            x[k] = self.x0[k] + sigma * xi;
            let ok = m
                .derivatives_outputs(0.0, &x, &u0, self.params.values(), &mut f, &mut y)
                .is_ok();
            if !ok {
                return (
                    DVector::from_element(ns, f64::NAN),
                    DVector::from_element(ny, f64::NAN),
                );
            }
            let s = w * xi / (sigma * second);
            for i in 0..ns {
                a[i] += s * (f[i] - self.f0[i]);
            }
            for i in 0..ny {
                c[i] += s * (y[i] - self.y0[i]);
            }
        }
        (a, c)
    }

    /// `A` and `C` with the [`LinearModel::nonsmooth`] columns statistically linearised
    /// for the rms values `sigmas` (one per such state, in that order).
    pub fn equivalent(&self, sigmas: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let (mut a, mut c) = (self.tangent.a.clone(), self.tangent.c.clone());
        for (&k, &s) in self.nonsmooth.iter().zip(sigmas) {
            let (ak, ck) = self.equivalent_columns(k, s);
            a.set_column(k, &ak);
            c.set_column(k, &ck);
        }
        (a, c)
    }
}

/// The rows where `col` differs from column `k` of `tangent` by more than rounding
/// ([`DEPENDENT_TOL`] of the larger column's largest entry), or either is NaN.
fn changed_rows(col: &[f64], tangent: &DMatrix<f64>, k: usize) -> Vec<usize> {
    let t = tangent.column(k);
    let scale = col
        .iter()
        .chain(t.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    col.iter()
        .zip(t.iter())
        .enumerate()
        .filter(|(_, (e, t))| {
            let d = (*e - *t).abs();
            d > DEPENDENT_TOL * scale || d.is_nan()
        })
        .map(|(i, _)| i)
        .collect()
}
