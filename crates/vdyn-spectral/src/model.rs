//! One model's spectral cells: tyre-force variances per axle at a speed and road, with the
//! statistical linearisation's fixed point.

use core::f64::consts::TAU;

use nalgebra::DMatrix;
use vdyn_analysis::Complex;
use vdyn_model::{ParamSet, Track};

use crate::error::SpectralError;
use crate::gauss::normal_cdf;
use crate::grid::Grid;
use crate::linear::LinearModel;
use crate::response::{Inputs, Prepared, RoadSpectrum};

/// Largest number of fixed-point iterations of the statistical linearisation.
pub const MAX_ITERATIONS: usize = 60;
/// The fixed point is reached when no linearised state's rms moves by more than this
/// relative amount in an iteration.
pub const FIXED_POINT_TOL: f64 = 1e-6;
/// The iteration runs on a grid this many times coarser first…
pub const COARSENING: f64 = 3.0;
/// …until no rms moves by more than this in an iteration.
pub const COARSE_TOL: f64 = 1e-5;
/// Lift-off probabilities above this are flagged: the linear model's Gaussian tyre force
/// then crosses zero often enough that the time-domain study (with lift-off) may differ.
pub const LIFTOFF_FLAG: f64 = 0.01;

/// The tyre force of one axle in one cell.
#[derive(Clone, Debug, PartialEq)]
pub struct AxleSpectrum {
    /// Axle name.
    pub axle: &'static str,
    /// Static axle load, N.
    pub static_load_n: f64,
    /// Standard deviation of the axle force, N.
    pub std_n: f64,
    /// DLC `std/static`.
    pub dlc: f64,
    /// Gaussian probability that one of the axle's wheels lifts off (the largest of its
    /// wheels' `Φ(−F_static/σ)`; equal to the axle's when its wheels move together, as on
    /// identical tracks).
    pub liftoff_probability: f64,
    /// Its wheels (indices into the model's wheels).
    pub wheels: Vec<usize>,
}

/// A statistically linearised state at the fixed point.
#[derive(Clone, Debug, PartialEq)]
pub struct Equivalent {
    /// The state's name (a rate ends in `'`).
    pub state: String,
    /// Its rms in the cell.
    pub rms: f64,
    /// Its equivalent self-coupling `E[∂ẋ_k/∂x_k]` (for an air column's rate: `−c_eq/m`, 1/s).
    pub self_slope: f64,
    /// The tangent's self-coupling at the equilibrium, for comparison.
    pub tangent_self_slope: f64,
}

/// The spectral result of one model at one speed and road.
#[derive(Clone, Debug, PartialEq)]
pub struct CellSpectrum {
    /// Per axle, in the model's axle order.
    pub axles: Vec<AxleSpectrum>,
    /// Standard deviation of each wheel's tire force, N, in the model's wheel order.
    pub wheel_std_n: Vec<f64>,
    /// Gaussian lift-off probability of each wheel, `Φ(−F_static/σ)`.
    pub wheel_liftoff: Vec<f64>,
    /// The statistically linearised states (empty for a model smooth at its equilibrium).
    pub equivalents: Vec<Equivalent>,
    /// Fixed-point iterations (1 without statistical linearisation; 0 for a cell scaled from
    /// another road's, [`SpectralModel::cells`]).
    pub iterations: usize,
    /// Quadrature nodes per pass.
    pub nodes: usize,
}

impl CellSpectrum {
    /// The rms of the linearised states, for starting a neighbouring cell.
    pub fn rms(&self) -> Vec<f64> {
        self.equivalents.iter().map(|e| e.rms).collect()
    }

    /// The cell of a linear model on a road whose PSD is `ratio` times this one's: every
    /// standard deviation times `√ratio`, the lift-off probabilities anew (`static_wheels`:
    /// the wheels' static loads).
    fn scaled(&self, ratio: f64, static_wheels: &[f64]) -> CellSpectrum {
        let k = ratio.sqrt();
        let wheel_std_n: Vec<f64> = self.wheel_std_n.iter().map(|s| s * k).collect();
        let wheel_liftoff: Vec<f64> = wheel_std_n
            .iter()
            .zip(static_wheels)
            .map(|(s, f)| normal_cdf(-f / s))
            .collect();
        let axles = self
            .axles
            .iter()
            .map(|a| AxleSpectrum {
                std_n: a.std_n * k,
                dlc: a.dlc * k,
                liftoff_probability: a
                    .wheels
                    .iter()
                    .map(|&w| wheel_liftoff[w])
                    .fold(0.0, f64::max),
                ..a.clone()
            })
            .collect();
        CellSpectrum {
            axles,
            wheel_std_n,
            wheel_liftoff,
            equivalents: self.equivalents.clone(),
            iterations: 0,
            nodes: self.nodes,
        }
    }
}

/// A model ready for spectral cells: its linearisation and the output rows (axle forces,
/// wheel forces, linearised states).
#[derive(Clone, Debug)]
pub struct SpectralModel {
    lin: LinearModel,
    axles: Vec<(&'static str, Vec<usize>)>,
    wheels: Vec<usize>,
    static_wheels: Vec<f64>,
    tracks: Vec<Track>,
}

impl SpectralModel {
    /// The model of `p` linearised at its static equilibrium.
    pub fn new(p: &ParamSet) -> Result<Self, SpectralError> {
        let lin = LinearModel::new(p)?;
        let m = p.model();
        let axles = m
            .axles
            .iter()
            .map(|&a| {
                let w = m
                    .wheels
                    .iter()
                    .filter(|w| w.axle == a)
                    .map(|w| w.force_output);
                (a, w.collect())
            })
            .collect();
        let wheels: Vec<usize> = m.wheels.iter().map(|w| w.force_output).collect();
        let static_wheels = wheels.iter().map(|&o| lin.static_outputs()[o]).collect();
        Ok(SpectralModel {
            axles,
            wheels,
            static_wheels,
            tracks: m.roads.iter().map(|r| r.track).collect(),
            lin,
        })
    }

    /// The linearisation.
    pub fn linear(&self) -> &LinearModel {
        &self.lin
    }

    /// Output rows over the state (`C`) and the input (`D`): every axle's force and every
    /// wheel's force (`forces`), then every linearised state.
    fn rows(&self, c_eq: &DMatrix<f64>, forces: bool) -> (DMatrix<f64>, DMatrix<f64>) {
        let t = self.lin.tangent();
        let (ns, ni) = (t.a.nrows(), t.b.ncols());
        let sl = self.lin.nonsmooth();
        let (axles, wheels) = if forces {
            (&self.axles[..], &self.wheels[..])
        } else {
            (&[][..], &[][..])
        };
        let n = axles.len() + wheels.len() + sl.len();
        let (mut c, mut d) = (DMatrix::zeros(n, ns), DMatrix::zeros(n, ni));
        let mut r = 0;
        for (_, ws) in axles {
            for &o in ws {
                c.set_row(r, &(c.row(r) + c_eq.row(o)));
                d.set_row(r, &(d.row(r) + t.d.row(o)));
            }
            r += 1;
        }
        for &o in wheels {
            c.set_row(r, &c_eq.row(o));
            d.set_row(r, &t.d.row(o));
            r += 1;
        }
        for &k in sl {
            c[(r, k)] = 1.0;
            r += 1;
        }
        (c, d)
    }

    /// The system with the linearised states at rms `sigmas`, its rows as [`Self::rows`].
    fn prepared(
        &self,
        sigmas: &[f64],
        road: &RoadSpectrum,
        forces: bool,
    ) -> (DMatrix<f64>, Prepared) {
        let (a, c_eq) = self.lin.equivalent(sigmas);
        let (c, d) = self.rows(&c_eq, forces);
        let t = self.lin.tangent();
        let inputs = Inputs {
            b: &t.b,
            d: &d,
            offsets: self.lin.offsets(),
            tracks: &self.tracks,
        };
        let identical = road.tracks == vdyn_road::TrackModel::Identical;
        let prepared = Prepared::new(&a, &inputs, &c, identical);
        (a, prepared)
    }

    /// The quadrature for `a` at `speed` over `road`'s band: relative spacing a third of
    /// the smallest damping ratio of the modes near the band (0.25 %–5 %), uniform spacing
    /// a quarter of the oscillation period `1/span` the wheelbase gives (`coarsening` times
    /// both).
    fn grid(&self, a: &DMatrix<f64>, road: &RoadSpectrum, speed: f64, coarsening: f64) -> Grid {
        let (lo, hi) = road.band;
        let (f_lo, f_hi) = (0.5 * lo * speed, 2.0 * hi * speed);
        // No eigenvalues (the iteration did not converge): the finest relative spacing.
        let eigen = eigenvalues(a);
        let eigen_ok = eigen.is_some();
        let zeta = eigen
            .unwrap_or_default()
            .iter()
            .filter(|l| l.im > 0.0)
            .filter(|l| (f_lo..=f_hi).contains(&(l.norm() / TAU)))
            .map(|l| -l.re / l.norm())
            .fold(f64::INFINITY, f64::min);
        let relative = if zeta.is_finite() || eigen_ok {
            (zeta / 3.0).clamp(0.0025, 0.05)
        } else {
            0.0025
        };
        let off = self.lin.offsets();
        let span = off.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - off.iter().copied().fold(f64::INFINITY, f64::min);
        let band_step = (hi - lo) / 32.0;
        let step = if span > 0.0 {
            (1.0 / (4.0 * span)).min(band_step)
        } else {
            band_step
        };
        Grid::new(lo, hi, coarsening * relative, coarsening * step)
    }

    /// The cell at `speed_mps` on `road`: the statistical linearisation iterated to its
    /// fixed point (from `start`, the rms of the linearised states, or from the road's rate
    /// rms; on a grid [`COARSENING`] times coarser until the rms move by less than
    /// [`COARSE_TOL`], then on the full grid to [`FIXED_POINT_TOL`]), then each axle's force
    /// variance. Models smooth at their equilibrium take one pass.
    pub fn cell(
        &self,
        road: &RoadSpectrum,
        speed_mps: f64,
        start: Option<&[f64]>,
    ) -> Result<CellSpectrum, SpectralError> {
        self.cell_on(road, speed_mps, start, None)
    }

    /// [`Self::cell`] on the quadratures `grids` (full and coarse; `None`: chosen for this
    /// cell's first linearisation, [`Self::grids`]).
    fn cell_on(
        &self,
        road: &RoadSpectrum,
        speed_mps: f64,
        start: Option<&[f64]>,
        grids: Option<&(Grid, Grid)>,
    ) -> Result<CellSpectrum, SpectralError> {
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(SpectralError::Speed(speed_mps));
        }
        let model = self.lin.params().model().name;
        let not_finite = |what: &str| SpectralError::Response {
            model,
            speed_mps,
            what: what.into(),
        };
        let eigen = "a frequency of the band is an eigenvalue of the linearised model";
        let sl = self.lin.nonsmooth();
        let mut sigma: Vec<f64> = match start {
            Some(s) if s.len() == sl.len() && s.iter().all(|v| v.is_finite() && *v > 0.0) => {
                s.to_vec()
            }
            _ => vec![road_rate_rms(road, speed_mps); sl.len()],
        };
        let own;
        let (fine, coarse) = match grids {
            Some(g) => g,
            None => {
                own = self.grids(&sigma, road, speed_mps);
                &own
            }
        };
        let mut on_fine = sl.is_empty();
        let mut previous: Option<(Vec<f64>, Vec<f64>)> = None;
        let mut iteration = 0;
        loop {
            iteration += 1;
            // The full grid's passes give every row: the one that shows the fixed point is
            // the result.
            let grid = if on_fine { fine } else { coarse };
            let (a, prepared) = self.prepared(&sigma, road, on_fine);
            let var = prepared
                .variances(road, speed_mps, grid)
                .ok_or_else(|| not_finite(eigen))?;
            let first_state = var.len() - sl.len();
            let found: Vec<f64> = var[first_state..].iter().map(|v| v.sqrt()).collect();
            let moved: Vec<f64> = found
                .iter()
                .zip(&sigma)
                .map(|(f, s)| f.ln() - s.ln())
                .collect();
            if moved.iter().any(|m| !m.is_finite()) {
                return Err(not_finite(
                    "the rms of a statistically linearised state is zero or not finite",
                ));
            }
            let (worst, size) = moved
                .iter()
                .enumerate()
                .map(|(i, m)| (i, m.abs()))
                .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            if size <= if on_fine { FIXED_POINT_TOL } else { COARSE_TOL } {
                if on_fine {
                    return Ok(self.result(&a, &var, &sigma, iteration, fine.nodes.len()));
                }
                // The fine grid's fixed point is near: its own secant from here.
                on_fine = true;
                previous = None;
                continue;
            }
            if iteration >= MAX_ITERATIONS {
                return Err(SpectralError::NoFixedPoint {
                    model,
                    speed_mps,
                    state: self.lin.state_name(sl[worst]),
                    iterations: iteration,
                    previous: sigma[worst],
                    last: found[worst],
                });
            }
            let next = secant_step(&sigma, &moved, previous.as_ref());
            previous = Some((sigma.clone(), moved));
            sigma = next;
        }
    }

    /// The full and the [`COARSENING`] times coarser quadrature at `speed_mps` over
    /// `road`'s band, for the linearised states at rms `sigma`.
    fn grids(&self, sigma: &[f64], road: &RoadSpectrum, speed_mps: f64) -> (Grid, Grid) {
        let (a, _) = self.lin.equivalent(sigma);
        (
            self.grid(&a, road, speed_mps, 1.0),
            self.grid(&a, road, speed_mps, COARSENING),
        )
    }

    /// The cells at `speed_mps` on each of `roads`, each started from the previous one's
    /// linearised rms scaled by the roads' amplitude ratio. For a model smooth at its
    /// equilibrium, roads that differ in their class only share one pass: its variances
    /// scale with `Gd(n0)` exactly.
    pub fn cells(
        &self,
        roads: &[RoadSpectrum],
        speed_mps: f64,
    ) -> Result<Vec<CellSpectrum>, SpectralError> {
        let mut out: Vec<CellSpectrum> = Vec::with_capacity(roads.len());
        let mut last: Option<(&RoadSpectrum, Vec<f64>)> = None;
        // One quadrature per band: chosen at the first road's linearisation.
        let mut grids: Option<((f64, f64), (Grid, Grid))> = None;
        for road in roads {
            let linear = self.lin.nonsmooth().is_empty();
            let same = |r: &RoadSpectrum| r.band == road.band && r.tracks == road.tracks;
            let cell = match (&last, out.last()) {
                (Some((prev, _)), Some(cell)) if linear && same(prev) => {
                    cell.scaled(road.gd_n0 / prev.gd_n0, &self.static_wheels)
                }
                _ => {
                    let start: Option<Vec<f64>> = last.as_ref().map(|(prev, s)| {
                        s.iter()
                            .map(|x| x * (road.gd_n0 / prev.gd_n0).sqrt())
                            .collect()
                    });
                    if grids.as_ref().is_none_or(|(band, _)| *band != road.band) {
                        let sigma = start.clone().unwrap_or_else(|| {
                            vec![road_rate_rms(road, speed_mps); self.lin.nonsmooth().len()]
                        });
                        grids = Some((road.band, self.grids(&sigma, road, speed_mps)));
                    }
                    let g = grids.as_ref().map(|(_, g)| g);
                    self.cell_on(road, speed_mps, start.as_deref(), g)?
                }
            };
            last = Some((road, cell.rms()));
            out.push(cell);
        }
        Ok(out)
    }

    fn result(
        &self,
        a: &DMatrix<f64>,
        var: &[f64],
        sigma: &[f64],
        iterations: usize,
        nodes: usize,
    ) -> CellSpectrum {
        let nw = self.wheels.len();
        let na = self.axles.len();
        let wheel_std: Vec<f64> = (0..nw).map(|w| var[na + w].sqrt()).collect();
        let wheel_p: Vec<f64> = wheel_std
            .iter()
            .zip(&self.static_wheels)
            .map(|(s, f)| normal_cdf(-f / s))
            .collect();
        let m = self.lin.params().model();
        let axles = self
            .axles
            .iter()
            .enumerate()
            .map(|(i, (name, ws))| {
                let static_load_n: f64 = ws.iter().map(|&o| self.lin.static_outputs()[o]).sum();
                let std_n = var[i].sqrt();
                let wheels: Vec<usize> = (0..m.wheels.len())
                    .filter(|&w| m.wheels[w].axle == *name)
                    .collect();
                let liftoff_probability = wheels.iter().map(|&w| wheel_p[w]).fold(0.0, f64::max);
                AxleSpectrum {
                    axle: name,
                    static_load_n,
                    std_n,
                    dlc: std_n / static_load_n,
                    liftoff_probability,
                    wheels,
                }
            })
            .collect();
        let tangent = &self.lin.tangent().a;
        let equivalents = self
            .lin
            .nonsmooth()
            .iter()
            .zip(sigma)
            .map(|(&k, &s)| Equivalent {
                state: self.lin.state_name(k),
                rms: s,
                self_slope: a[(k, k)],
                tangent_self_slope: tangent[(k, k)],
            })
            .collect();
        CellSpectrum {
            axles,
            wheel_std_n: wheel_std,
            wheel_liftoff: wheel_p,
            equivalents,
            iterations,
            nodes,
        }
    }

    /// The variance of each axle's force at `speed_mps` on `road` over the quadrature
    /// `grid`, with the linearised states at rms `sigma` (no fixed point); `None` when a
    /// response is not finite. For checking a quadrature against another.
    pub fn axle_variances(
        &self,
        sigma: &[f64],
        road: &RoadSpectrum,
        speed_mps: f64,
        grid: &Grid,
    ) -> Option<Vec<f64>> {
        let (_, prepared) = self.prepared(sigma, road, true);
        let mut v = prepared.variances(road, speed_mps, grid)?;
        v.truncate(self.axles.len());
        Some(v)
    }

    /// The transfer functions from a unit road height (identical tracks, every channel
    /// delayed by its offset) to each axle's tyre force, N/m, at `freqs_hz` and
    /// `speed_mps`, with the linearised states at rms `sigma` (as a cell found them).
    pub fn axle_transfer(
        &self,
        sigma: &[f64],
        speed_mps: f64,
        freqs_hz: &[f64],
    ) -> Vec<Vec<Complex<f64>>> {
        let road = RoadSpectrum {
            gd_n0: 0.0,
            band: (0.0, 0.0),
            tracks: vdyn_road::TrackModel::Identical,
        };
        let (_, prepared) = self.prepared(sigma, &road, true);
        let (mut scratch, mut y) = prepared.scratch();
        let mut out = vec![Vec::with_capacity(freqs_hz.len()); self.axles.len()];
        for &f in freqs_hz {
            let ok = prepared.respond(f / speed_mps, speed_mps, &mut scratch, &mut y);
            for (a, o) in out.iter_mut().enumerate() {
                o.push(if ok {
                    y[0][a]
                } else {
                    Complex::new(f64::NAN, f64::NAN)
                });
            }
        }
        out
    }

    /// The one-sided PSD of each axle's tyre force, N²/Hz, at `freqs_hz` for `road` at
    /// `speed_mps` with the linearised states at rms `sigma`.
    pub fn axle_psd(
        &self,
        sigma: &[f64],
        road: &RoadSpectrum,
        speed_mps: f64,
        freqs_hz: &[f64],
    ) -> Vec<Vec<f64>> {
        let (_, prepared) = self.prepared(sigma, road, true);
        let (mut scratch, mut y) = prepared.scratch();
        let mut psd = vec![0.0; prepared.rows()];
        let mut out = vec![Vec::with_capacity(freqs_hz.len()); self.axles.len()];
        for &f in freqs_hz {
            let n = f / speed_mps;
            let ok = prepared.respond(n, speed_mps, &mut scratch, &mut y);
            Prepared::psd(road, n, &y, &mut psd);
            for (a, o) in out.iter_mut().enumerate() {
                // G(f) = Gd-weighted PSD per cycle/m over v: per Hz.
                o.push(if ok { psd[a] / speed_mps } else { f64::NAN });
            }
        }
        out
    }

    /// The modes of the linearised model with the states at rms `sigma`: natural frequency
    /// (Hz) and damping ratio of each complex pair, by frequency.
    pub fn modes(&self, sigma: &[f64]) -> Vec<(f64, f64)> {
        let (a, _) = self.lin.equivalent(sigma);
        let mut m: Vec<(f64, f64)> = eigenvalues(&a)
            .unwrap_or_default()
            .iter()
            .filter(|l| l.im > 0.0)
            .map(|l| (l.norm() / TAU, -l.re / l.norm()))
            .collect();
        m.sort_by(|a, b| a.0.total_cmp(&b.0));
        m
    }
}

/// The eigenvalues of `a` (`None` when the Schur iteration does not converge in 10 000
/// steps: nalgebra's unbounded default can loop).
fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let schur = a.clone().try_schur(1e-14, 10_000)?;
    Some(schur.complex_eigenvalues().iter().copied().collect())
}

/// The rms of the road's rate `ḣ = v·dh/dx` over its band at `speed` m/s: the start of the
/// statistical linearisation when no neighbouring cell gives one.
pub fn road_rate_rms(road: &RoadSpectrum, speed: f64) -> f64 {
    // ∫ (2πvn)²·Gd(n0)·(n0/n)² dn = (2πv·n0)²·Gd(n0)·(b − a).
    let (a, b) = road.band;
    TAU * speed * vdyn_road::N0 * (road.gd_n0 * (b - a)).sqrt()
}

/// One step of the fixed-point iteration `ln σ ← ln σ + g` solved as `g(ln σ) = 0` per
/// state by the secant through the previous iterate (`g' = −2` at the first: the
/// relaxation that suits an equivalent damping `∝ σ^0.8`), steps at most a factor e² and
/// slopes kept in `[−20, −0.05]` so that it always moves towards the fixed point.
fn secant_step(sigma: &[f64], moved: &[f64], previous: Option<&(Vec<f64>, Vec<f64>)>) -> Vec<f64> {
    sigma
        .iter()
        .zip(moved)
        .enumerate()
        .map(|(i, (&s, &g))| {
            let slope = previous
                .and_then(|(ps, pg)| {
                    let dl = s.ln() - ps[i].ln();
                    (dl != 0.0).then(|| (g - pg[i]) / dl)
                })
                .filter(|d| d.is_finite())
                .unwrap_or(-2.0)
                .clamp(-20.0, -0.05);
            let step = (-g / slope).clamp(-2.0, 2.0);
            s * step.exp()
        })
        .collect()
}
