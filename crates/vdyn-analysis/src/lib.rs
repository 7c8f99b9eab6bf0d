//! Linear and static analysis of vdyn kernels: linearisation at the static equilibrium,
//! modes with their damping ratios and dominant coordinates, and static wheel and axle loads.
//!
//! Everything here works on any model through its kernel ABI (a [`ParamSet`] of a
//! [`vdyn_model::ModelAbi`]); it allocates freely (it is setup work, not a kernel).

use nalgebra::{DMatrix, DVector};
use vdyn_model::ParamSet;

/// Complex numbers of the eigenvalues (`nalgebra`'s, re-exported so callers need no
/// `nalgebra` dependency).
pub use nalgebra::Complex;

/// State-space matrix `A = ∂f/∂x` at state `x` with zero road input, by central differences.
///
/// The step is `1e-6·max(1, |x_k|)` per component: the kernels are smooth at a static
/// equilibrium (every tire in contact, every stop open), so the truncation error is of
/// order `1e-12` relative. A state of another length than the model's gives NaN.
pub fn linearize(p: &ParamSet, x: &[f64]) -> DMatrix<f64> {
    let m = p.model();
    let ns = m.n_state;
    let u = vec![0.0; m.n_input()];
    let mut a = DMatrix::from_element(ns, ns, f64::NAN);
    let (mut fp, mut fm) = (vec![0.0; ns], vec![0.0; ns]);
    if x.len() != ns {
        return a;
    }
    for k in 0..ns {
        let h = 1e-6 * x[k].abs().max(1.0);
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[k] += h;
        xm[k] -= h;
        // The sizes are the model's (checked above; `u` and the values are its own).
        let sized = m.derivatives(0.0, &xp, &u, p.values(), &mut fp).is_ok()
            && m.derivatives(0.0, &xm, &u, p.values(), &mut fm).is_ok();
        debug_assert!(sized);
        for i in 0..ns {
            a[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    a
}

/// The linearised model `ẋ = A·x + B·u`, `y = C·x + D·u` around a state and a zero road
/// input: every partial derivative of the derivatives and the outputs.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// `∂f/∂x` (`n_state × n_state`).
    pub a: DMatrix<f64>,
    /// `∂f/∂u` (`n_state × n_input`; inputs `[heights, rates]`).
    pub b: DMatrix<f64>,
    /// `∂y/∂x` (`n_output × n_state`).
    pub c: DMatrix<f64>,
    /// `∂y/∂u` (`n_output × n_input`).
    pub d: DMatrix<f64>,
}

/// The central difference `(f(+h) − f(−h))/2h` of `eval` along one component: `eval`
/// writes the derivatives and the outputs for a perturbation `±h` into its two buffers.
fn central_column(
    h: f64,
    mut eval: impl FnMut(f64, &mut [f64], &mut [f64]) -> bool,
    (ns, ny): (usize, usize),
) -> Option<(Vec<f64>, Vec<f64>)> {
    let (mut fp, mut fm) = (vec![0.0; ns], vec![0.0; ns]);
    let (mut yp, mut ym) = (vec![0.0; ny], vec![0.0; ny]);
    if !(eval(h, &mut fp, &mut yp) && eval(-h, &mut fm, &mut ym)) {
        return None;
    }
    let df = fp
        .iter()
        .zip(&fm)
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect();
    let dy = yp
        .iter()
        .zip(&ym)
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect();
    Some((df, dy))
}

/// [`central_column`] along state `k` of `x` with the step `step·max(1, |x_k|)`: `eval`
/// writes its two results at a perturbed state.
fn state_column(
    x: &[f64],
    k: usize,
    step: f64,
    mut eval: impl FnMut(&[f64], &mut [f64], &mut [f64]) -> bool,
    sizes: (usize, usize),
) -> Option<(Vec<f64>, Vec<f64>)> {
    let h = step * x[k].abs().max(1.0);
    let mut xs = x.to_vec();
    central_column(
        h,
        |d, f, y| {
            xs[k] = x[k] + d;
            eval(&xs, f, y)
        },
        sizes,
    )
}

/// [`StateSpace`] of the model of `p` at state `x` and a flat road, by central differences
/// with the step `step·max(1, |x_k|)` per state and `step` per input. A model linear around
/// `x` (the quarter car) gives its matrices to rounding (`step = 1e-4`: about 1e-13
/// relative); smooth kinematics add a truncation error of order `step²`. A state of another
/// length than the model's, or a kernel call that fails, gives NaN matrices.
pub fn state_space(p: &ParamSet, x: &[f64], step: f64) -> StateSpace {
    let m = p.model();
    let (ns, ni, ny) = (m.n_state, m.n_input(), m.n_output);
    let mut out = StateSpace {
        a: DMatrix::from_element(ns, ns, f64::NAN),
        b: DMatrix::from_element(ns, ni, f64::NAN),
        c: DMatrix::from_element(ny, ns, f64::NAN),
        d: DMatrix::from_element(ny, ni, f64::NAN),
    };
    if x.len() != ns {
        return out;
    }
    let u0 = vec![0.0; ni];
    let call = |x: &[f64], u: &[f64], f: &mut [f64], y: &mut [f64]| {
        m.derivatives_outputs(0.0, x, u, p.values(), f, y).is_ok()
    };
    for k in 0..ns {
        let col = state_column(x, k, step, |xs, f, y| call(xs, &u0, f, y), (ns, ny));
        if let Some((df, dy)) = col {
            out.a.set_column(k, &DVector::from_vec(df));
            out.c.set_column(k, &DVector::from_vec(dy));
        }
    }
    for k in 0..ni {
        let mut us = u0.clone();
        let col = central_column(
            step,
            |d, f, y| {
                us[k] = d;
                call(x, &us, f, y)
            },
            (ns, ny),
        );
        if let Some((df, dy)) = col {
            out.b.set_column(k, &DVector::from_vec(df));
            out.d.set_column(k, &DVector::from_vec(dy));
        }
    }
    out
}

/// The travel stops' gaps around a state ([`vdyn_model::ModelAbi::stop_gaps`]): two per
/// element of [`vdyn_model::ModelAbi::stops`], to the bump stop and to the rebound stop.
#[derive(Clone, Debug)]
pub struct StopGaps {
    /// The gaps at the state (`2·n_stop`).
    pub gaps: Vec<f64>,
    /// `∂gap/∂x` (`2·n_stop × n_state`).
    pub jacobian: DMatrix<f64>,
}

/// [`StopGaps`] of the model of `p` at state `x`, the Jacobian by central differences with
/// the step of [`state_space`] (`step·max(1, |x_k|)`). A state of another length than the
/// model's, or a kernel call that fails, gives NaN.
pub fn stop_gaps(p: &ParamSet, x: &[f64], step: f64) -> StopGaps {
    let m = p.model();
    let (ns, ng) = (m.n_state, 2 * m.stops.len());
    let mut out = StopGaps {
        gaps: vec![f64::NAN; ng],
        jacobian: DMatrix::from_element(ng, ns, f64::NAN),
    };
    if x.len() != ns {
        return out;
    }
    if m.stop_gaps(x, p.values(), &mut out.gaps).is_err() {
        out.gaps.fill(f64::NAN);
        return out;
    }
    for k in 0..ns {
        let gaps =
            |xs: &[f64], g: &mut [f64], _: &mut [f64]| m.stop_gaps(xs, p.values(), g).is_ok();
        if let Some((dg, _)) = state_column(x, k, step, gaps, (ng, 0)) {
            out.jacobian.set_column(k, &DVector::from_vec(dg));
        }
    }
    out
}

/// One mode of the linearised model.
#[derive(Clone, Debug)]
pub struct Mode {
    /// The eigenvalue `λ` (rad/s), upper half-plane member of a complex pair.
    pub eigenvalue: Complex<f64>,
    /// Undamped natural frequency `|λ|/2π` (Hz).
    pub natural_hz: f64,
    /// Damped frequency `Im λ/2π` (Hz); zero for a real (overdamped) mode.
    pub damped_hz: f64,
    /// Damping ratio `-Re λ/|λ|`.
    pub damping_ratio: f64,
    /// Kinetic-energy share of each coordinate, largest first: `(coordinate, share)`.
    pub participation: Vec<(&'static str, f64)>,
}

impl Mode {
    /// The coordinates carrying at least `min_share` of the mode's kinetic energy, as
    /// `name 62%, name 30%`.
    pub fn dominant(&self, min_share: f64) -> String {
        let parts: Vec<String> = self
            .participation
            .iter()
            .filter(|(_, s)| *s >= min_share)
            .map(|(n, s)| format!("{n} {:.0}%", s * 100.0))
            .collect();
        parts.join(", ")
    }

    /// A short kind name from the dominant coordinate: heave, pitch, roll, rotation
    /// (a joint's angle) or internal (an element's internal coordinate, e.g. an air column).
    pub fn kind(&self) -> &'static str {
        let Some((name, _)) = self.participation.first() else {
            return "none";
        };
        match name.rsplit('.').next() {
            Some("z") => "heave",
            Some("pitch") => "pitch",
            Some("roll") => "roll",
            Some("angle") => "rotation",
            Some("internal") => "internal",
            _ => "other",
        }
    }
}

/// Why a modal analysis failed.
#[derive(Clone, Debug, PartialEq)]
pub enum ModalError {
    /// The equilibrium state is not finite (the statics failed).
    NoEquilibrium,
    /// The eigenvalue solver did not converge.
    Eigen,
    /// The linearised model has a non-finite entry (a parameter so extreme that the
    /// derivatives overflow).
    NotFinite,
}

impl std::fmt::Display for ModalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModalError::NoEquilibrium => write!(f, "the model has no finite static equilibrium"),
            ModalError::Eigen => write!(f, "the eigenvalue iteration did not converge"),
            ModalError::NotFinite => write!(
                f,
                "the linearised model is not finite at the equilibrium (its derivatives overflow)"
            ),
        }
    }
}

impl std::error::Error for ModalError {}

/// The state-space matrix at the static equilibrium and the mass matrix there.
struct Linear {
    a: DMatrix<f64>,
    mass: DMatrix<f64>,
}

fn at_equilibrium(p: &ParamSet) -> Result<Linear, ModalError> {
    let x = p.equilibrium();
    if x.iter().any(|v| !v.is_finite()) {
        return Err(ModalError::NoEquilibrium);
    }
    let a = linearize(p, x);
    if a.iter().any(|v| !v.is_finite()) {
        return Err(ModalError::NotFinite);
    }
    let n = p.model().n_coord;
    let mut mass = vec![0.0; n * n];
    if p.model().mass_matrix(x, p.values(), &mut mass).is_err() {
        return Err(ModalError::NotFinite);
    }
    Ok(Linear {
        a,
        mass: DMatrix::from_row_slice(n, n, &mass),
    })
}

/// The eigenvalues of the linearised model at the static equilibrium: one member (the upper
/// half-plane one) of each complex pair, and the real ones. Cheaper than [`modes`] (no mode
/// shapes); [`mode_of`] gives the shape of one.
pub fn eigenvalues(p: &ParamSet) -> Result<Vec<Complex<f64>>, ModalError> {
    pair_members(&at_equilibrium(p)?.a)
}

fn pair_members(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, ModalError> {
    let eig = a
        .clone()
        .try_schur(1e-14, 10_000)
        .ok_or(ModalError::Eigen)?
        .complex_eigenvalues();
    Ok(eig
        .iter()
        .copied()
        .filter(|l| l.im >= -1e-9 * l.norm().max(1.0))
        .collect())
}

/// The mode of eigenvalue `lambda` (one of [`eigenvalues`]).
pub fn mode_of(p: &ParamSet, lambda: Complex<f64>) -> Result<Mode, ModalError> {
    Ok(mode(&at_equilibrium(p)?, lambda, p.model().coordinates))
}

fn mode(lin: &Linear, lambda: Complex<f64>, names: &'static [&'static str]) -> Mode {
    let n = lin.mass.nrows();
    let shape = eigenvector(&lin.a, lambda);
    let participation = energy_shares(&lin.mass, &shape.rows(0, n).into_owned(), names);
    let w = lambda.norm();
    Mode {
        eigenvalue: lambda,
        natural_hz: w / (2.0 * std::f64::consts::PI),
        damped_hz: lambda.im.max(0.0) / (2.0 * std::f64::consts::PI),
        damping_ratio: if w > 0.0 { -lambda.re / w } else { 0.0 },
        participation,
    }
}

/// Modes at the static equilibrium, sorted by natural frequency. A complex pair is listed
/// once; real eigenvalues (overdamped or static modes) are listed with damping ratio 1 or -1.
pub fn modes(p: &ParamSet) -> Result<Vec<Mode>, ModalError> {
    let lin = at_equilibrium(p)?;
    let mut out: Vec<Mode> = pair_members(&lin.a)?
        .into_iter()
        .map(|l| mode(&lin, l, p.model().coordinates))
        .collect();
    out.sort_by(|a, b| a.natural_hz.total_cmp(&b.natural_hz));
    Ok(out)
}

/// Eigenvector of `a` for eigenvalue `lambda` by inverse iteration with a slightly shifted
/// complex `A - λI`.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda + Complex::new(1e-9 * lambda.norm().max(1.0), 1e-9 * lambda.norm().max(1.0));
    let mut m: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
    for i in 0..n {
        m[(i, i)] -= shift;
    }
    let lu = m.lu();
    let mut v = DVector::from_element(n, Complex::new(1.0, 0.0));
    for _ in 0..3 {
        if let Some(next) = lu.solve(&v) {
            let norm = next.norm();
            if norm > 0.0 && norm.is_finite() {
                v = next / Complex::new(norm, 0.0);
            }
        }
    }
    v
}

/// Kinetic-energy share of each coordinate in a mode shape `v`: `|Re(conj(v_k)·(M v)_k)|`,
/// normalised, largest first.
fn energy_shares(
    mass: &DMatrix<f64>,
    v: &DVector<Complex<f64>>,
    names: &'static [&'static str],
) -> Vec<(&'static str, f64)> {
    let mc: DMatrix<Complex<f64>> = mass.map(|x| Complex::new(x, 0.0));
    let mv = &mc * v;
    let e: Vec<f64> = (0..v.len())
        .map(|k| (v[k].conj() * mv[k]).re.abs())
        .collect();
    let total: f64 = e.iter().sum();
    let mut shares: Vec<(&'static str, f64)> = names
        .iter()
        .zip(e)
        .map(|(n, x)| (*n, if total > 0.0 { x / total } else { 0.0 }))
        .collect();
    shares.sort_by(|a, b| b.1.total_cmp(&a.1));
    shares
}

/// Static load (N) of every wheel at the equilibrium, in the model's wheel order.
pub fn static_wheel_loads(p: &ParamSet) -> Vec<f64> {
    let m = p.model();
    let y = static_outputs(p);
    m.wheels
        .iter()
        .map(|w| y.get(w.force_output).copied().unwrap_or(f64::NAN))
        .collect()
}

/// The outputs at the static equilibrium on a flat road (NaN where the equilibrium is
/// not finite).
pub fn static_outputs(p: &ParamSet) -> Vec<f64> {
    let m = p.model();
    let u = vec![0.0; m.n_input()];
    let mut y = vec![f64::NAN; m.n_output];
    // The sizes are the model's: its own parameter set and equilibrium, buffers sized here.
    let sized = m
        .outputs(0.0, p.equilibrium(), &u, p.values(), &mut y)
        .is_ok();
    debug_assert!(sized);
    y
}

/// Static load (N) of every axle (sum of its wheels), in the model's axle order.
pub fn static_axle_loads(p: &ParamSet) -> Vec<f64> {
    let m = p.model();
    let wheel = static_wheel_loads(p);
    m.axles
        .iter()
        .map(|a| {
            m.wheels
                .iter()
                .zip(&wheel)
                .filter(|(w, _)| w.axle == *a)
                .map(|(_, f)| f)
                .sum()
        })
        .collect()
}
