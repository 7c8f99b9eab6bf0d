//! One model's spectral cells: tyre-force variances per axle at a speed and road, with the
//! statistical linearisation's fixed point.

use core::f64::consts::TAU;

use nalgebra::DMatrix;
use vdyn_analysis::Complex;
use vdyn_model::{ParamSet, Track};

use crate::error::SpectralError;
use crate::gauss::normal_cdf;
use crate::grid::Grid;
use crate::linear::{LinearModel, LINEAR_STEP};
use crate::response::{Change, Changing, Inputs, Response, RoadSpectrum, Sweep};

/// Largest number of fixed-point iterations of the statistical linearisation.
pub const MAX_ITERATIONS: usize = 60;
/// The fixed point is reached when no linearised state's rms moves by more than this
/// relative amount in an iteration.
pub const FIXED_POINT_TOL: f64 = 1e-6;
/// Lift-off probabilities above this are flagged: the linear model's Gaussian tyre force
/// then crosses zero often enough that the time-domain study (with lift-off) may differ.
pub const LIFTOFF_FLAG: f64 = 0.01;
/// Stop-contact probabilities above this are flagged, as lift-off: the linear model's
/// Gaussian excursion then reaches a travel stop (a stiffer rate the linearisation does not
/// have) often enough that the time-domain study may differ.
pub const STOP_CONTACT_FLAG: f64 = 0.01;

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
    /// Gaussian probability that a travel stop moving with the axle is in contact (the
    /// largest [`StopSpectrum::contact_probability`] of the stops whose
    /// [`StopSpectrum::axles`] name it; 0 without one).
    pub stop_contact_probability: f64,
    /// Its wheels (indices into the model's wheels).
    pub wheels: Vec<usize>,
}

/// One travel stop in one cell: the Gaussian excursion of its element from the static ride
/// position (the linear model's mean), against the gaps to its stops.
#[derive(Clone, Debug, PartialEq)]
pub struct StopSpectrum {
    /// The element, as in the spec ([`vdyn_model::ModelAbi::stops`]).
    pub element: &'static str,
    /// Gap to the bump stop at the equilibrium: the compression travel (m, or rad for an
    /// angle).
    pub bump_gap: f64,
    /// Gap to the rebound stop at the equilibrium: the rebound travel.
    pub rebound_gap: f64,
    /// Standard deviation of the excursion.
    pub std: f64,
    /// Gaussian probability that the element is in contact with either stop:
    /// `Φ(−bump/σ) + Φ(−rebound/σ)`.
    pub contact_probability: f64,
    /// The axles it moves with (indices into the model's axles): those whose wheels' tyre
    /// forces depend on a state its excursion depends on (none for a stop on a body of its
    /// own, as an equalizer's rocker).
    pub axles: Vec<usize>,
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
    /// Every travel stop, in the model's order ([`vdyn_model::ModelAbi::stops`]).
    pub stops: Vec<StopSpectrum>,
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
}

/// A model ready for spectral cells: its linearisation, the output rows (axle forces,
/// wheel forces) and the [`Response`] at the reference linearisation
/// ([`SpectralModel::reference_rms`]).
#[derive(Clone, Debug)]
pub struct SpectralModel {
    lin: LinearModel,
    axles: Vec<(&'static str, Vec<usize>)>,
    wheels: Vec<usize>,
    static_wheels: Vec<f64>,
    stops: Vec<Stop>,
    /// The stops' excursions over the states (`stops × n_state`).
    excursion: DMatrix<f64>,
    reference: Vec<f64>,
    dependent: Vec<usize>,
    response: Response,
}

/// A travel stop of the model: its gaps at the equilibrium and the axles it moves with.
#[derive(Clone, Debug)]
struct Stop {
    element: &'static str,
    bump_gap: f64,
    rebound_gap: f64,
    axles: Vec<usize>,
}

/// A state's entry in a row counts for the stops' axles when it exceeds this share of the
/// row's largest entry (central differences give independent states exact zeros).
const SHARED_STATE_TOL: f64 = 1e-9;

/// The states (indices) whose entries of `row` exceed [`SHARED_STATE_TOL`] of its largest.
fn states_of(row: &[f64]) -> Vec<usize> {
    let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (0..row.len())
        .filter(|&k| row[k].abs() > SHARED_STATE_TOL * scale)
        .collect()
}

/// The road of the reference linearisation: class C…
const REFERENCE_ROAD: vdyn_road::RoadClass = vdyn_road::RoadClass::C;
/// …at 60 km/h.
const REFERENCE_SPEED_MPS: f64 = 60.0 / 3.6;

impl SpectralModel {
    /// The model of `p` linearised at its static equilibrium, and its response at the
    /// reference linearisation.
    pub fn new(p: &ParamSet) -> Result<Self, SpectralError> {
        let lin = LinearModel::new(p)?;
        let m = p.model();
        let axles: Vec<(&'static str, Vec<usize>)> = m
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
        let (stops, excursion) = stops_of(p, &lin, &axles)?;
        let road = RoadSpectrum::of(&vdyn_road::RoadSpec::new(REFERENCE_ROAD, 1))?;
        let reference = vec![road_rate_rms(&road, REFERENCE_SPEED_MPS); lin.nonsmooth().len()];
        let probes: Vec<Vec<f64>> = [0.1, 1.0, 10.0]
            .iter()
            .map(|f| reference.iter().map(|s| s * f).collect())
            .collect();
        let dependent = lin.dependent_rows(&probes);
        let (a, c_eq) = lin.equivalent(&reference);
        let tracks: Vec<Track> = m.roads.iter().map(|r| r.track).collect();
        let t = lin.tangent();
        let d = output_rows(&wheels, &t.d, &DMatrix::zeros(stops.len(), t.d.ncols()));
        let inputs = Inputs {
            b: &t.b,
            d: &d,
            offsets: lin.offsets(),
            tracks: &tracks,
        };
        let changing = Changing {
            columns: lin.nonsmooth(),
            rows: &dependent,
        };
        let c = output_rows(&wheels, &c_eq, &excursion);
        // Each axle's force: the sum of its wheels' rows.
        let sums: Vec<Vec<usize>> = axles
            .iter()
            .map(|(_, ws)| {
                ws.iter()
                    .filter_map(|o| wheels.iter().position(|w| w == o))
                    .collect()
            })
            .collect();
        let response = Response::new(&a, &inputs, &c, &sums, changing).ok_or_else(|| {
            SpectralError::NotFinite {
                model: m.name,
                what: "the eigenvalues of the reference linearisation did not converge".into(),
            }
        })?;
        Ok(SpectralModel {
            axles,
            wheels,
            static_wheels,
            stops,
            excursion,
            reference,
            dependent,
            response,
            lin,
        })
    }

    /// The linearisation.
    pub fn linear(&self) -> &LinearModel {
        &self.lin
    }

    /// The rms of the linearised states at which the [`Response`] is decomposed: the road
    /// rate's ([`road_rate_rms`]) on class C at 60 km/h over `vdyn_road`'s default band. Any
    /// damped reference gives the same cells (the change from it is exact, a low-rank
    /// update); a damped one keeps the reference's resolvent bounded on the band.
    pub fn reference_rms(&self) -> &[f64] {
        &self.reference
    }

    /// The change from the reference of the model linearised at the rms `sigmas`, with the
    /// equivalent `A`.
    fn change(&self, sigmas: &[f64]) -> Result<(DMatrix<f64>, Change), SpectralError> {
        let (a, c_eq) = self.lin.equivalent(sigmas);
        if a.iter().any(|v| !v.is_finite()) {
            return Err(SpectralError::NotFinite {
                model: self.lin.params().model().name,
                what: "a statistically linearised column".into(),
            });
        }
        if !self.lin.changes_only_in(&a, &self.dependent) {
            return Err(SpectralError::NotFinite {
                model: self.lin.params().model().name,
                what: format!(
                    "a statistically linearised column changes outside the rows {:?} its probes found",
                    self.dependent
                ),
            });
        }
        let c = output_rows(&self.wheels, &c_eq, &self.excursion);
        let ch = self.response.change(&a, &c);
        Ok((a, ch))
    }

    /// The quadrature at `speed` over `road`'s band: relative spacing a third of the smallest
    /// damping ratio of the reference linearisation's modes near the band (0.25 %–5 %),
    /// uniform spacing a quarter of the oscillation period `1/span` the wheelbase gives.
    /// One quadrature per speed and band, whatever a cell's fixed point: a cell does not
    /// depend on where its iteration started.
    fn grid(&self, road: &RoadSpectrum, speed: f64) -> Grid {
        let (lo, hi) = road.band;
        let (f_lo, f_hi) = (0.5 * lo * speed, 2.0 * hi * speed);
        let zeta = self
            .response
            .eigenvalues()
            .iter()
            .filter(|l| l.im > 0.0)
            .filter(|l| (f_lo..=f_hi).contains(&(l.norm() / TAU)))
            .map(|l| -l.re / l.norm())
            .fold(f64::INFINITY, f64::min);
        let relative = (zeta / 3.0).clamp(0.0025, 0.05);
        let off = self.lin.offsets();
        let span = off.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - off.iter().copied().fold(f64::INFINITY, f64::min);
        let band_step = (hi - lo) / 32.0;
        let step = if span > 0.0 {
            (1.0 / (4.0 * span)).min(band_step)
        } else {
            band_step
        };
        Grid::new(lo, hi, relative, step)
    }

    /// The [`Sweep`] of the response over `grid` at `speed_mps` for `road`'s tracks.
    fn sweep(
        &self,
        grid: &Grid,
        road: &RoadSpectrum,
        speed_mps: f64,
    ) -> Result<Sweep<'_>, SpectralError> {
        let identical = road.tracks == vdyn_road::TrackModel::Identical;
        Sweep::new(&self.response, grid, speed_mps, identical).ok_or_else(|| {
            SpectralError::Response {
                model: self.lin.params().model().name,
                speed_mps,
                what: "a frequency of the band is an eigenvalue of the reference linearisation"
                    .into(),
            }
        })
    }

    /// The cell at `speed_mps` on `road`: the statistical linearisation iterated to its
    /// fixed point (from `start`, the rms of the linearised states, or from the road's rate
    /// rms) until no rms moves by more than [`FIXED_POINT_TOL`], then each axle's force
    /// variance. Models smooth at their equilibrium take one pass.
    pub fn cell(
        &self,
        road: &RoadSpectrum,
        speed_mps: f64,
        start: Option<&[f64]>,
    ) -> Result<CellSpectrum, SpectralError> {
        check_speed(speed_mps)?;
        let k = self.lin.nonsmooth().len();
        let hint = match start {
            Some(s) if s.len() == k && s.iter().all(|v| v.is_finite() && *v > 0.0) => Hint {
                sigma: s.to_vec(),
                slopes: vec![FIRST_SLOPE; k],
            },
            _ => self.first_hint(road, speed_mps),
        };
        let grid = self.grid(road, speed_mps);
        let sweep = self.sweep(&grid, road, speed_mps)?;
        Ok(self.cell_on(&sweep, road, speed_mps, hint)?.0)
    }

    /// The start without a neighbouring cell: the road's rate rms for every state.
    fn first_hint(&self, road: &RoadSpectrum, speed_mps: f64) -> Hint {
        let k = self.lin.nonsmooth().len();
        Hint {
            sigma: vec![road_rate_rms(road, speed_mps); k],
            slopes: vec![FIRST_SLOPE; k],
        }
    }

    /// [`Self::cell`] over the quadrature of `sweep`, from `hint`; with the hint the
    /// fixed point leaves for a neighbouring cell.
    fn cell_on(
        &self,
        sweep: &Sweep<'_>,
        road: &RoadSpectrum,
        speed_mps: f64,
        hint: Hint,
    ) -> Result<(CellSpectrum, Hint), SpectralError> {
        let model = self.lin.params().model().name;
        let not_finite = |what: &str| SpectralError::Response {
            model,
            speed_mps,
            what: what.into(),
        };
        let eigen = "a frequency of the band is an eigenvalue of the linearised model";
        let sl = self.lin.nonsmooth();
        let Hint {
            mut sigma,
            mut slopes,
        } = hint;
        let mut var = vec![0.0; sl.len()];
        let mut previous: Option<(Vec<f64>, Vec<f64>)> = None;
        let mut iteration = 0;
        loop {
            iteration += 1;
            let (a, ch) = self.change(&sigma)?;
            if !sweep.state_variances(&ch, road, &mut var) {
                return Err(not_finite(eigen));
            }
            let found: Vec<f64> = var.iter().map(|v| v.sqrt()).collect();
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
            if size <= FIXED_POINT_TOL {
                let var = sweep
                    .output_variances(&ch, road)
                    .ok_or_else(|| not_finite(eigen))?;
                let cell = self.result(&a, &var, &sigma, iteration, sweep.len());
                return Ok((cell, Hint { sigma, slopes }));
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
            let next = secant_step(&sigma, &moved, previous.as_ref(), &mut slopes);
            previous = Some((sigma.clone(), moved));
            sigma = next;
        }
    }

    /// The cells at `speed_mps` on each of `roads` ([`Self::table`] of one speed).
    pub fn cells(
        &self,
        roads: &[RoadSpectrum],
        speed_mps: f64,
    ) -> Result<Vec<CellSpectrum>, SpectralError> {
        Ok(self
            .table(roads, &[speed_mps])?
            .pop()
            .expect("one speed, one row"))
    }

    /// The cells at every speed (m/s) on each of `roads`, one row per speed: each as
    /// [`Self::cell`] would find it (to the fixed point's tolerance), its iteration started
    /// from its neighbours' fixed points — the previous road's at this speed times the
    /// ratio the previous speed saw between the two roads (`ln σ` bilinear), else the same
    /// road's at the two previous speeds (`ln σ` linear in `ln v`), else the previous
    /// road's scaled by the roads' PSD ratio through the iteration's slopes, else the
    /// previous speed's. Roads of one band and track model share a speed's quadrature and
    /// its [`Sweep`]. For a model smooth at its equilibrium, roads that differ in their
    /// class only share one pass: its variances scale with `Gd(n0)`.
    pub fn table(
        &self,
        roads: &[RoadSpectrum],
        speeds_mps: &[f64],
    ) -> Result<Vec<Vec<CellSpectrum>>, SpectralError> {
        let linear = self.lin.nonsmooth().is_empty();
        let mut table: Vec<Vec<CellSpectrum>> = Vec::with_capacity(speeds_mps.len());
        let mut hints: Vec<Vec<Hint>> = Vec::with_capacity(speeds_mps.len());
        for (i, &v) in speeds_mps.iter().enumerate() {
            check_speed(v)?;
            let mut row: Vec<CellSpectrum> = Vec::with_capacity(roads.len());
            let mut row_hints: Vec<Hint> = Vec::with_capacity(roads.len());
            let mut sweep: Option<(&RoadSpectrum, Sweep<'_>)> = None;
            for (j, road) in roads.iter().enumerate() {
                let same = |r: &RoadSpectrum| r.band == road.band && r.tracks == road.tracks;
                let before = j.checked_sub(1).map(|p| &roads[p]);
                if let (true, Some(prev), Some(cell)) = (linear, before, row.last()) {
                    if same(prev) {
                        row.push(self.scaled(cell, road.gd_n0 / prev.gd_n0));
                        row_hints.push(self.first_hint(road, v));
                        continue;
                    }
                }
                let hint = match (i, j) {
                    (1.., 1..) => row_hints[j - 1].parallel(&hints[i - 1][j], &hints[i - 1][j - 1]),
                    (2.., 0) => hints[i - 1][0].extrapolated(
                        speeds_mps[i - 1],
                        &hints[i - 2][0],
                        speeds_mps[i - 2],
                        v,
                    ),
                    (0, 1..) => row_hints[j - 1].scaled(road.gd_n0 / roads[j - 1].gd_n0),
                    (1, 0) => hints[0][0].clone(),
                    (0, 0) => self.first_hint(road, v),
                };
                if sweep.as_ref().is_none_or(|(r, _)| !same(r)) {
                    let grid = self.grid(road, v);
                    sweep = Some((road, self.sweep(&grid, road, v)?));
                }
                let (_, s) = sweep.as_ref().expect("a sweep for this road");
                let (cell, found) = self.cell_on(s, road, v, hint)?;
                row.push(cell);
                row_hints.push(found);
            }
            table.push(row);
            hints.push(row_hints);
        }
        Ok(table)
    }

    /// The cell of the output variances `var` (the wheels, the stops, the axles) with the
    /// linearised states at rms `sigma` and the equivalent `a`.
    fn result(
        &self,
        a: &DMatrix<f64>,
        var: &[f64],
        sigma: &[f64],
        iterations: usize,
        nodes: usize,
    ) -> CellSpectrum {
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
        let std: Vec<f64> = var.iter().map(|v| v.sqrt()).collect();
        self.cell_of(&std, equivalents, iterations, nodes)
    }

    /// The cell of a smooth model on a road whose PSD is `ratio` times `cell`'s: every
    /// standard deviation times `√ratio`, the probabilities anew.
    fn scaled(&self, cell: &CellSpectrum, ratio: f64) -> CellSpectrum {
        let k = ratio.sqrt();
        let std: Vec<f64> = cell
            .wheel_std_n
            .iter()
            .chain(cell.stops.iter().map(|s| &s.std))
            .chain(cell.axles.iter().map(|a| &a.std_n))
            .map(|s| s * k)
            .collect();
        self.cell_of(&std, cell.equivalents.clone(), 0, cell.nodes)
    }

    /// The cell of the standard deviations `std` of the outputs (the wheels, the stops,
    /// the axles): DLC, the Gaussian lift-off and stop-contact probabilities.
    fn cell_of(
        &self,
        std: &[f64],
        equivalents: Vec<Equivalent>,
        iterations: usize,
        nodes: usize,
    ) -> CellSpectrum {
        let (nw, ns) = (self.wheels.len(), self.stops.len());
        let wheel_std = std[..nw].to_vec();
        let wheel_p: Vec<f64> = wheel_std
            .iter()
            .zip(&self.static_wheels)
            .map(|(s, f)| upper_tail(*f, *s))
            .collect();
        let stops: Vec<StopSpectrum> = self
            .stops
            .iter()
            .zip(&std[nw..nw + ns])
            .map(|(s, &sd)| StopSpectrum {
                element: s.element,
                bump_gap: s.bump_gap,
                rebound_gap: s.rebound_gap,
                std: sd,
                contact_probability: upper_tail(s.bump_gap, sd) + upper_tail(s.rebound_gap, sd),
                axles: s.axles.clone(),
            })
            .collect();
        let m = self.lin.params().model();
        let axles = self
            .axles
            .iter()
            .enumerate()
            .map(|(i, (name, ws))| {
                let static_load_n: f64 = ws.iter().map(|&o| self.lin.static_outputs()[o]).sum();
                let std_n = std[nw + ns + i];
                let wheels: Vec<usize> = (0..m.wheels.len())
                    .filter(|&w| m.wheels[w].axle == *name)
                    .collect();
                let liftoff_probability = wheels.iter().map(|&w| wheel_p[w]).fold(0.0, f64::max);
                let stop_contact_probability = stops
                    .iter()
                    .filter(|s| s.axles.contains(&i))
                    .map(|s| s.contact_probability)
                    .fold(0.0, f64::max);
                AxleSpectrum {
                    axle: name,
                    static_load_n,
                    std_n,
                    dlc: std_n / static_load_n,
                    liftoff_probability,
                    stop_contact_probability,
                    wheels,
                }
            })
            .collect();
        CellSpectrum {
            axles,
            wheel_std_n: wheel_std,
            wheel_liftoff: wheel_p,
            stops,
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
        let (_, ch) = self.change(sigma).ok()?;
        let sweep = self.sweep(grid, road, speed_mps).ok()?;
        let mut v = sweep.output_variances(&ch, road)?;
        Some(v.split_off(self.wheels.len() + self.stops.len()))
    }

    /// The nodes `f/v` (cycles/m) of `freqs_hz` at `speed_mps`, unweighted.
    fn nodes_of(freqs_hz: &[f64], speed_mps: f64) -> Grid {
        Grid {
            nodes: freqs_hz.iter().map(|f| f / speed_mps).collect(),
            weights: vec![0.0; freqs_hz.len()],
        }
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
        let nan = vec![vec![Complex::new(f64::NAN, f64::NAN); freqs_hz.len()]; self.axles.len()];
        let Ok((_, ch)) = self.change(sigma) else {
            return nan;
        };
        let Ok(sweep) = self.sweep(&Self::nodes_of(freqs_hz, speed_mps), &road, speed_mps) else {
            return nan;
        };
        let y = sweep.responses(&ch);
        let nw = self.wheels.len() + self.stops.len();
        (0..self.axles.len())
            .map(|a| y.iter().map(|row| row[nw + a]).collect())
            .collect()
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
        let nan = vec![vec![f64::NAN; freqs_hz.len()]; self.axles.len()];
        let Ok((_, ch)) = self.change(sigma) else {
            return nan;
        };
        let Ok(sweep) = self.sweep(&Self::nodes_of(freqs_hz, speed_mps), road, speed_mps) else {
            return nan;
        };
        let psd = sweep.output_psd(&ch, road);
        let nw = self.wheels.len() + self.stops.len();
        // G(f) = Gd-weighted PSD per cycle/m over v: per Hz.
        (0..self.axles.len())
            .map(|a| psd.iter().map(|row| row[nw + a] / speed_mps).collect())
            .collect()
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

/// The response's rows over `m`'s columns: each wheel's force row of `m` (`C` or `D` of the
/// outputs), then the rows of `extra` (the stops' excursions over the same columns).
fn output_rows(wheels: &[usize], m: &DMatrix<f64>, extra: &DMatrix<f64>) -> DMatrix<f64> {
    let nw = wheels.len();
    DMatrix::from_fn(nw + extra.nrows(), m.ncols(), |r, c| {
        if r < nw {
            m[(wheels[r], c)]
        } else {
            extra[(r - nw, c)]
        }
    })
}

/// `P(X > gap)` for `X ~ N(0, σ²)`: `Φ(−gap/σ)`; for `σ = 0`, 0 when the gap is positive
/// and 1 when it is not.
fn upper_tail(gap: f64, sigma: f64) -> f64 {
    if sigma > 0.0 {
        normal_cdf(-gap / sigma)
    } else if gap > 0.0 {
        0.0
    } else {
        1.0
    }
}

/// The travel stops of the model of `p` ([`vdyn_analysis::stop_gaps`] at its equilibrium):
/// each stop's gaps, the axles it moves with (a wheel force of the axle and its excursion
/// share a state in the tangent), and the excursions' rows over the states (`−∂gap_bump/∂x`).
fn stops_of(
    p: &ParamSet,
    lin: &LinearModel,
    axles: &[(&'static str, Vec<usize>)],
) -> Result<(Vec<Stop>, DMatrix<f64>), SpectralError> {
    let m = p.model();
    let sg = vdyn_analysis::stop_gaps(p, p.equilibrium(), LINEAR_STEP);
    if sg
        .gaps
        .iter()
        .chain(sg.jacobian.iter())
        .any(|v| !v.is_finite())
    {
        return Err(SpectralError::NotFinite {
            model: m.name,
            what: "the travel stops' gaps".into(),
        });
    }
    let excursion = DMatrix::from_fn(m.stops.len(), m.n_state, |j, k| -sg.jacobian[(2 * j, k)]);
    let c = &lin.tangent().c;
    let row = |mat: &DMatrix<f64>, r: usize| mat.row(r).iter().copied().collect::<Vec<f64>>();
    let stops = m
        .stops
        .iter()
        .enumerate()
        .map(|(j, &element)| {
            let moves = states_of(&row(&excursion, j));
            let axles = axles
                .iter()
                .enumerate()
                .filter(|(_, (_, ws))| {
                    ws.iter()
                        .any(|&o| states_of(&row(c, o)).iter().any(|k| moves.contains(k)))
                })
                .map(|(i, _)| i)
                .collect();
            Stop {
                element,
                bump_gap: sg.gaps[2 * j],
                rebound_gap: sg.gaps[2 * j + 1],
                axles,
            }
        })
        .collect();
    Ok((stops, excursion))
}

/// The eigenvalues of `a` (`None` when the Schur iteration does not converge in 10 000
/// steps: nalgebra's unbounded default can loop).
fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let schur = a.clone().try_schur(1e-14, 10_000)?;
    Some(schur.complex_eigenvalues().iter().copied().collect())
}

/// `Ok` for a positive finite speed.
fn check_speed(speed_mps: f64) -> Result<(), SpectralError> {
    if speed_mps.is_finite() && speed_mps > 0.0 {
        Ok(())
    } else {
        Err(SpectralError::Speed(speed_mps))
    }
}

/// The rms of the road's rate `ḣ = v·dh/dx` over its band at `speed` m/s: the start of the
/// statistical linearisation when no neighbouring cell gives one.
pub fn road_rate_rms(road: &RoadSpectrum, speed: f64) -> f64 {
    // ∫ (2πvn)²·Gd(n0)·(n0/n)² dn = (2πv·n0)²·Gd(n0)·(b − a).
    let (a, b) = road.band;
    TAU * speed * vdyn_road::N0 * (road.gd_n0 * (b - a)).sqrt()
}

/// The slope `g'` of the fixed-point iteration's residual before any secant: the relaxation
/// that suits an equivalent damping `∝ σ^0.8`.
const FIRST_SLOPE: f64 = -2.0;

/// One step of the fixed-point iteration `ln σ ← ln σ + g` solved as `g(ln σ) = 0` per
/// state by the secant through the previous iterate (without one: `slopes`, a neighbouring
/// cell's or [`FIRST_SLOPE`]), steps at most a factor e² and slopes kept in `[−20, −0.05]`
/// so that it always moves towards the fixed point; `slopes` becomes the ones used.
fn secant_step(
    sigma: &[f64],
    moved: &[f64],
    previous: Option<&(Vec<f64>, Vec<f64>)>,
    slopes: &mut [f64],
) -> Vec<f64> {
    sigma
        .iter()
        .zip(moved)
        .zip(slopes.iter_mut())
        .enumerate()
        .map(|(i, ((&s, &g), slope))| {
            let secant = previous
                .and_then(|(ps, pg)| {
                    let dl = s.ln() - ps[i].ln();
                    (dl != 0.0).then(|| (g - pg[i]) / dl)
                })
                .filter(|d| d.is_finite());
            *slope = secant.unwrap_or(*slope).clamp(-20.0, -0.05);
            let step = (-g / *slope).clamp(-2.0, 2.0);
            s * step.exp()
        })
        .collect()
}

/// Where a cell's fixed point is searched from: the linearised states' rms and the slopes
/// of the iteration's residual, both per state.
#[derive(Clone, Debug)]
struct Hint {
    sigma: Vec<f64>,
    slopes: Vec<f64>,
}

impl Hint {
    /// The hint for a road whose PSD is `ratio` times this cell's: the fixed point of
    /// `ln σ_out = c + ½·ln ratio + (1 + g')·ln σ` moves by `½·ln ratio/(−g')`.
    fn scaled(&self, ratio: f64) -> Hint {
        Hint {
            sigma: self
                .sigma
                .iter()
                .zip(&self.slopes)
                .map(|(s, g)| s * (0.5 * ratio.ln() / -g).exp())
                .collect(),
            slopes: self.slopes.clone(),
        }
    }

    /// The hint from this cell (the previous road at this speed) and the two cells of the
    /// previous speed, `up` (this road) and `diagonal` (the previous road): `ln σ` changes
    /// from road to road as it did at the previous speed. The slopes are `up`'s.
    fn parallel(&self, up: &Hint, diagonal: &Hint) -> Hint {
        let sigma = self
            .sigma
            .iter()
            .zip(&up.sigma)
            .zip(&diagonal.sigma)
            .map(|((s, u), d)| s * u / d)
            .collect();
        self.moved_to(sigma, &up.slopes)
    }

    /// The hint at `v` from this cell at `v1` and an earlier one at `v0`: `ln σ` linear in
    /// `ln v`.
    fn extrapolated(&self, v1: f64, earlier: &Hint, v0: f64, v: f64) -> Hint {
        let t = (v / v1).ln() / (v1 / v0).ln();
        let sigma = self
            .sigma
            .iter()
            .zip(&earlier.sigma)
            .map(|(s1, s0)| s1 * (s1 / s0).powf(t))
            .collect();
        self.moved_to(sigma, &self.slopes)
    }

    /// The hint at the rms `sigma` with `slopes`, or at this one's rms when `sigma` is not
    /// positive and finite (an extrapolation from a degenerate neighbour).
    fn moved_to(&self, sigma: Vec<f64>, slopes: &[f64]) -> Hint {
        Hint {
            sigma: if sigma.iter().all(|s| s.is_finite() && *s > 0.0) {
                sigma
            } else {
                self.sigma.clone()
            },
            slopes: slopes.to_vec(),
        }
    }
}
