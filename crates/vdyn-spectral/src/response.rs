//! Frequency responses of a linear model to an ISO 8608 road and their variances.
//!
//! The road under channel `c` is the track's profile delayed by the channel's offset
//! `d_c`: at spatial frequency `n` (cycles/m) and speed `v`, `ω = 2π·v·n`, a unit height
//! harmonic gives the input `h_c = e^{−i2πn·d_c}`, `ḣ_c = iω·h_c`. The response of row `r`
//! (a linear combination `C·x + D·u`) to a track is
//! `Y = C·(iωI − A)⁻¹·B(ω) + D(ω)` summed over the track's channels, and its one-sided PSD
//! against the track's displacement PSD `Gd(n)` is `|Y_L|²·Gd + |Y_R|²·Gd +
//! 2γ(n)·Re(Y_L·conj Y_R)·Gd` (`γ`: the tracks' coherence, 1 for identical tracks, 0 for
//! independent ones).

use core::f64::consts::TAU;

use nalgebra::DMatrix;
use vdyn_analysis::Complex;
use vdyn_model::Track;
use vdyn_road::{isotropic_coherence, RoadError, RoadSpec, TrackModel};

use crate::grid::Grid;
use crate::solve::{hessenberg_solve, work_len};

/// An ISO 8608 road as a spectrum: what the time-domain road of a [`RoadSpec`] is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadSpectrum {
    /// `Gd(n0)` of the class, m³.
    pub gd_n0: f64,
    /// Integration band, cycles/m: the generated road's sinusoids `n_i = i/L`,
    /// `i_min..=i_max`, each standing for the band `[n_i − Δn/2, n_i + Δn/2]`.
    pub band: (f64, f64),
    /// How the right track relates to the left.
    pub tracks: TrackModel,
}

impl RoadSpectrum {
    /// The spectrum of the road `spec` generates (its class, the frequencies it sums,
    /// its track model); the seed does not matter.
    pub fn of(spec: &RoadSpec) -> Result<Self, RoadError> {
        let s = spec.sampling()?;
        Ok(RoadSpectrum {
            gd_n0: spec.class.gd_n0(),
            band: ((s.i_min as f64 - 0.5) * s.dn, (s.i_max as f64 + 0.5) * s.dn),
            tracks: spec.tracks,
        })
    }

    /// Coherence of the two tracks at `n` cycles/m.
    pub fn coherence(&self, n: f64) -> f64 {
        match self.tracks {
            TrackModel::Identical => 1.0,
            TrackModel::Independent => 0.0,
            TrackModel::Isotropic { track_width_m } => isotropic_coherence(n, track_width_m),
        }
    }
}

/// A linear system prepared for many frequencies: `A` in Hessenberg form `Qᵀ·A·Q = H`, the
/// inputs of each track and the output rows in that basis.
pub struct Prepared {
    n: usize,
    h: Vec<f64>,
    /// Per track group: the channels, `Qᵀ·B_height` and `Qᵀ·B_rate` columns, `D` columns.
    groups: Vec<Group>,
    cq: DMatrix<f64>,
    rows: usize,
}

struct Group {
    offsets: Vec<f64>,
    bh: Vec<Vec<f64>>,
    br: Vec<Vec<f64>>,
    dh: Vec<Vec<f64>>,
    dr: Vec<Vec<f64>>,
}

impl Group {
    /// The channels `chs` of one track group, channels at the same offset merged (their
    /// inputs are the same signal, so their columns add): `qb` is `Qᵀ·B`, `d` the rows'
    /// `D`, both over `[heights, rates]`.
    fn of(chs: &[usize], offsets: &[f64], qb: &DMatrix<f64>, d: &DMatrix<f64>) -> Group {
        let nr = offsets.len();
        let mut g = Group {
            offsets: Vec::new(),
            bh: Vec::new(),
            br: Vec::new(),
            dh: Vec::new(),
            dr: Vec::new(),
        };
        for &c in chs {
            let at = match g.offsets.iter().position(|&o| o == offsets[c]) {
                Some(at) => at,
                None => {
                    g.offsets.push(offsets[c]);
                    g.bh.push(vec![0.0; qb.nrows()]);
                    g.br.push(vec![0.0; qb.nrows()]);
                    g.dh.push(vec![0.0; d.nrows()]);
                    g.dr.push(vec![0.0; d.nrows()]);
                    g.offsets.len() - 1
                }
            };
            for (dst, m, k) in [
                (&mut g.bh[at], qb, c),
                (&mut g.br[at], qb, nr + c),
                (&mut g.dh[at], d, c),
                (&mut g.dr[at], d, nr + c),
            ] {
                for (x, v) in dst.iter_mut().zip(m.column(k).iter()) {
                    *x += v;
                }
            }
        }
        g
    }
}

/// The inputs of a linear system: `B` and `D` over `[heights, rates]` of `channels`.
pub struct Inputs<'a> {
    /// `∂f/∂u` (`n_state × 2·n_road`).
    pub b: &'a DMatrix<f64>,
    /// `∂y/∂u` of the rows (`rows × 2·n_road`).
    pub d: &'a DMatrix<f64>,
    /// Offsets of the road channels, m.
    pub offsets: &'a [f64],
    /// The track of each channel.
    pub tracks: &'a [Track],
}

impl Prepared {
    /// `A` (`n × n`), the inputs, and the output rows `C` (`rows × n`); with identical
    /// tracks every channel is one group (one solve per frequency), else the left and the
    /// right channels are two.
    pub fn new(a: &DMatrix<f64>, inputs: &Inputs<'_>, c: &DMatrix<f64>, identical: bool) -> Self {
        let n = a.nrows();
        let (q, h) = a.clone().hessenberg().unpack();
        let qt = q.transpose();
        let nr = inputs.offsets.len();
        let qb = &qt * inputs.b;
        let sides: Vec<Vec<usize>> = if identical {
            vec![(0..nr).collect()]
        } else {
            [Track::Left, Track::Right]
                .iter()
                .map(|t| (0..nr).filter(|&c| inputs.tracks[c] == *t).collect())
                .collect()
        };
        let groups = sides
            .into_iter()
            .map(|chs| Group::of(&chs, inputs.offsets, &qb, inputs.d))
            .collect();
        Prepared {
            n,
            h: (0..n * n).map(|k| h[(k / n, k % n)]).collect(),
            groups,
            cq: c * q,
            rows: c.nrows(),
        }
    }

    /// Number of output rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The responses of every row to a unit harmonic of each track group at `n` cycles/m
    /// and `speed` m/s, into `out[group][row]`; `false` when `iω` is an eigenvalue.
    pub fn respond(
        &self,
        n: f64,
        speed: f64,
        scratch: &mut Scratch,
        out: &mut [Vec<Complex<f64>>],
    ) -> bool {
        let omega = TAU * speed * n;
        let iw = Complex::new(0.0, omega);
        for (g, y) in self.groups.iter().zip(out.iter_mut()) {
            scratch
                .z
                .iter_mut()
                .for_each(|z| *z = Complex::new(0.0, 0.0));
            y.iter_mut().for_each(|v| *v = Complex::new(0.0, 0.0));
            for (c, &d) in g.offsets.iter().enumerate() {
                let phase = Complex::from_polar(1.0, -TAU * n * d);
                for i in 0..self.n {
                    scratch.z[i] += (g.bh[c][i] + iw * g.br[c][i]) * phase;
                }
                for (r, v) in y.iter_mut().enumerate() {
                    *v += (g.dh[c][r] + iw * g.dr[c][r]) * phase;
                }
            }
            if !hessenberg_solve(&self.h, self.n, omega, &mut scratch.z, &mut scratch.work) {
                return false;
            }
            for (r, v) in y.iter_mut().enumerate() {
                let row = self.cq.row(r);
                let mut s = Complex::new(0.0, 0.0);
                for (k, z) in scratch.z.iter().enumerate() {
                    s += row[k] * z;
                }
                *v += s;
            }
        }
        true
    }

    /// The buffers [`Prepared::respond`] needs, and its output.
    pub fn scratch(&self) -> (Scratch, Vec<Vec<Complex<f64>>>) {
        (
            Scratch {
                z: vec![Complex::new(0.0, 0.0); self.n],
                work: vec![Complex::new(0.0, 0.0); work_len(self.n)],
            },
            vec![vec![Complex::new(0.0, 0.0); self.rows]; self.groups.len()],
        )
    }

    /// The one-sided PSD of every row at `n` cycles/m against `road` (units² per cycle/m),
    /// from the responses `y` of [`Prepared::respond`].
    pub fn psd(road: &RoadSpectrum, n: f64, y: &[Vec<Complex<f64>>], out: &mut [f64]) {
        let gd = vdyn_road::gd(road.gd_n0, n);
        match y {
            [one] => {
                for (o, v) in out.iter_mut().zip(one) {
                    *o = v.norm_sqr() * gd;
                }
            }
            [l, r, ..] => {
                let gamma = road.coherence(n);
                for ((o, a), b) in out.iter_mut().zip(l).zip(r) {
                    *o = (a.norm_sqr() + b.norm_sqr() + 2.0 * gamma * (a * b.conj()).re) * gd;
                }
            }
            [] => out.fill(0.0),
        }
    }

    /// The variance of every row over `grid` at `speed` m/s against `road`; `None` when
    /// a response is not finite.
    pub fn variances(&self, road: &RoadSpectrum, speed: f64, grid: &Grid) -> Option<Vec<f64>> {
        let (mut scratch, mut y) = self.scratch();
        let mut psd = vec![0.0; self.rows];
        let mut var = vec![0.0; self.rows];
        for (&n, &w) in grid.nodes.iter().zip(&grid.weights) {
            if !self.respond(n, speed, &mut scratch, &mut y) {
                return None;
            }
            Self::psd(road, n, &y, &mut psd);
            for (v, p) in var.iter_mut().zip(&psd) {
                *v += w * p;
            }
        }
        var.iter().all(|v| v.is_finite()).then_some(var)
    }
}

/// Work buffers of [`Prepared::respond`].
pub struct Scratch {
    z: Vec<Complex<f64>>,
    work: Vec<Complex<f64>>,
}
