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
use crate::resolvent::Resolvent;
use crate::solve::lu_solve;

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

/// The columns of `A` and `C` that change from the reference (the statistically linearised
/// states, `K`) and the rows of `A` where they change (`R`; every other row of those
/// columns is the reference's).
#[derive(Clone, Copy, Debug)]
pub struct Changing<'a> {
    /// The columns, `K`.
    pub columns: &'a [usize],
    /// The rows of `A` where they differ from the reference, `R`.
    pub rows: &'a [usize],
}

/// A linear system `ẋ = A·x + B·u`, `y = C·x + D·u` prepared for many frequencies and for
/// changes of a few columns of `A` and `C`: a reference `A_r` in the basis of its
/// [`Resolvent`] (`A_r = V·T·W`), the inputs and the output rows in that basis. A system
/// `A = A_r + Δ` whose `Δ` lives in the rows `R` of the columns `K` has (Woodbury)
/// `Eᵀ(iω − A)⁻¹b = (I − P)⁻¹·Eᵀ(iω − A_r)⁻¹b` with `P = Eᵀ(iω − A_r)⁻¹E_R·Δ_R`, a
/// `k × k` system per frequency: one decomposition serves every rms of the linearised
/// states ([`Sweep`]).
#[derive(Clone, Debug)]
pub struct Response {
    res: Resolvent,
    rows: usize,
    /// Outputs after the rows: sums of rows (an axle's force of its wheels').
    sums: Vec<Vec<usize>>,
    /// `C_r·V`, `rows × n` row-major.
    c: Vec<Complex<f64>>,
    /// The channels as one group (identical tracks) and as the left and right groups.
    identical: Vec<Group>,
    sides: Vec<Group>,
    columns: Vec<usize>,
    dep_rows: Vec<usize>,
    /// `A_r` at `R × K` (`|R| × k` row-major) and `C_r` at the columns `K` (`rows × k`).
    a_ref: Vec<f64>,
    c_ref: Vec<f64>,
    /// The rows `K` of `V` (`k × n`) and the columns `R` of `W` (`n × |R|`), row-major.
    ev: Vec<Complex<f64>>,
    wr: Vec<Complex<f64>>,
}

/// The road channels of one track group in the basis, channels at the same offset merged
/// (their inputs are the same signal, so their columns add).
#[derive(Clone, Debug)]
struct Group {
    offsets: Vec<f64>,
    /// `W·B` of the heights and of the rates, per offset.
    bh: Vec<Vec<Complex<f64>>>,
    br: Vec<Vec<Complex<f64>>>,
    /// The rows' `D` of the heights and of the rates, per offset.
    dh: Vec<Vec<f64>>,
    dr: Vec<Vec<f64>>,
}

impl Group {
    /// The channels `chs`: `wb` is `W·B`, `d` the rows' `D`, both over `[heights, rates]`.
    fn of(chs: &[usize], offsets: &[f64], wb: &DMatrix<Complex<f64>>, d: &DMatrix<f64>) -> Group {
        let nr = offsets.len();
        let zero = Complex::new(0.0, 0.0);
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
                    g.bh.push(vec![zero; wb.nrows()]);
                    g.br.push(vec![zero; wb.nrows()]);
                    g.dh.push(vec![0.0; d.nrows()]);
                    g.dr.push(vec![0.0; d.nrows()]);
                    g.offsets.len() - 1
                }
            };
            for (dst, k) in [(&mut g.bh[at], c), (&mut g.br[at], nr + c)] {
                dst.iter_mut()
                    .zip(wb.column(k).iter())
                    .for_each(|(x, v)| *x += v);
            }
            for (dst, k) in [(&mut g.dh[at], c), (&mut g.dr[at], nr + c)] {
                dst.iter_mut()
                    .zip(d.column(k).iter())
                    .for_each(|(x, v)| *x += v);
            }
        }
        g
    }
}

/// A system's change from the [`Response`]'s reference: `Δ_R` (`|R| × k`) and the output
/// rows' change in the columns `K` (`rows × k`), row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// `Δ_R`'s nonzero entries: row (into `R`), column (into `K`), value.
    a: Vec<(usize, usize, f64)>,
    c: Vec<f64>,
}

impl Response {
    /// The reference `a` (`n × n`), the inputs, the output rows `c` (`rows × n`), further
    /// outputs that are sums of rows (`sums`: the rows of each) and the columns that will
    /// change; `None` when `a`'s Schur iteration does not converge.
    pub fn new(
        a: &DMatrix<f64>,
        inputs: &Inputs<'_>,
        c: &DMatrix<f64>,
        sums: &[Vec<usize>],
        changing: Changing<'_>,
    ) -> Option<Self> {
        let res = Resolvent::new(a)?;
        let (v, w) = (res.to_states(), res.to_basis());
        let n = a.nrows();
        let nr = inputs.offsets.len();
        let wb = w * inputs.b.map(|x| Complex::new(x, 0.0));
        let groups = |sides: Vec<Vec<usize>>| -> Vec<Group> {
            sides
                .iter()
                .map(|chs| Group::of(chs, inputs.offsets, &wb, inputs.d))
                .collect()
        };
        let identical = groups(vec![(0..nr).collect()]);
        let sides = groups(
            [Track::Left, Track::Right]
                .iter()
                .map(|t| (0..nr).filter(|&c| inputs.tracks[c] == *t).collect())
                .collect(),
        );
        let cv = c.map(|x| Complex::new(x, 0.0)) * v;
        let (cols, rows) = (changing.columns, changing.rows);
        Some(Response {
            rows: c.nrows(),
            sums: sums.to_vec(),
            c: (0..c.nrows() * n).map(|k| cv[(k / n, k % n)]).collect(),
            identical,
            sides,
            a_ref: rows
                .iter()
                .flat_map(|&r| cols.iter().map(move |&k| a[(r, k)]))
                .collect(),
            c_ref: (0..c.nrows())
                .flat_map(|r| cols.iter().map(move |&k| c[(r, k)]))
                .collect(),
            ev: cols
                .iter()
                .flat_map(|&k| (0..n).map(move |j| v[(k, j)]))
                .collect(),
            wr: (0..n)
                .flat_map(|j| rows.iter().map(move |&r| w[(j, r)]))
                .collect(),
            columns: cols.to_vec(),
            dep_rows: rows.to_vec(),
            res,
        })
    }

    /// Number of outputs: the rows, then the sums.
    pub fn outputs(&self) -> usize {
        self.rows + self.sums.len()
    }

    /// The eigenvalues of the reference.
    pub fn eigenvalues(&self) -> &[Complex<f64>] {
        self.res.eigenvalues()
    }

    /// The change to the system `a` (`n × n`) with output rows `c` (`rows × n`), which
    /// equal the reference but in the changing columns (and, in `a`, rows).
    pub fn change(&self, a: &DMatrix<f64>, c: &DMatrix<f64>) -> Change {
        let cols = &self.columns;
        let k = cols.len();
        let da = self
            .dep_rows
            .iter()
            .flat_map(|&r| cols.iter().map(move |&c| a[(r, c)]))
            .zip(&self.a_ref)
            .enumerate()
            .map(|(i, (x, r))| (i / k, i % k, x - r))
            .filter(|(_, _, d)| *d != 0.0)
            .collect();
        let dc = (0..self.rows)
            .flat_map(|r| cols.iter().map(move |&k| c[(r, k)]))
            .zip(&self.c_ref)
            .map(|(x, r)| x - r)
            .collect();
        Change { a: da, c: dc }
    }

    /// No change: the reference itself.
    pub fn unchanged(&self) -> Change {
        Change {
            a: Vec::new(),
            c: vec![0.0; self.c_ref.len()],
        }
    }
}

/// A [`Response`] at every node of a quadrature at one speed, with everything that does not
/// depend on the change cached per node: the reference's responses to each track group
/// (`u = (iω − T)⁻¹·W·b(ω)`), `X = (iω − T)⁻¹·W·E_R`, their rows `K` (`w0 = V_K·u`,
/// `G = V_K·X`) and the direct feedthrough. A pass for a [`Change`] then costs one `k × k`
/// solve per node ([`Sweep::state_variances`]), and `O(rows·n)` more for the output rows
/// ([`Sweep::output_variances`]).
pub struct Sweep<'a> {
    resp: &'a Response,
    groups: &'a [Group],
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// Per node: `u` (`n × groups`), `X` (`n × |R|`), `w0` (`k × groups`), `G` (`k × |R|`),
    /// the feedthrough (`groups × rows`), all row-major.
    u: Vec<Complex<f64>>,
    x: Vec<Complex<f64>>,
    w0: Vec<Complex<f64>>,
    g: Vec<Complex<f64>>,
    feed: Vec<Complex<f64>>,
}

/// Work buffers of one node's solve.
struct Work {
    m: Vec<Complex<f64>>,
    s: Vec<Complex<f64>>,
    t: Vec<Complex<f64>>,
    z: Vec<Complex<f64>>,
}

impl<'a> Sweep<'a> {
    /// The sweep of `resp` over `grid` at `speed` m/s, the channels as one group
    /// (`identical` tracks) or as the left and right groups; `None` when a node's `iω` is
    /// an eigenvalue of the reference.
    pub fn new(resp: &'a Response, grid: &Grid, speed: f64, identical: bool) -> Option<Self> {
        let groups: &[Group] = if identical {
            &resp.identical
        } else {
            &resp.sides
        };
        let (n, ng, k, nr, rows) = (
            resp.res.size(),
            groups.len(),
            resp.columns.len(),
            resp.dep_rows.len(),
            resp.rows,
        );
        let count = grid.nodes.len();
        let zero = Complex::new(0.0, 0.0);
        let mut s = Sweep {
            resp,
            groups,
            nodes: grid.nodes.clone(),
            weights: grid.weights.clone(),
            u: vec![zero; count * n * ng],
            x: Vec::with_capacity(count * n * nr),
            w0: vec![zero; count * k * ng],
            g: vec![zero; count * k * nr],
            feed: vec![zero; count * ng * rows],
        };
        for (i, &nu) in grid.nodes.iter().enumerate() {
            let omega = TAU * speed * nu;
            let iw = Complex::new(0.0, omega);
            let u = &mut s.u[i * n * ng..(i + 1) * n * ng];
            let feed = &mut s.feed[i * ng * rows..(i + 1) * ng * rows];
            for (gi, grp) in groups.iter().enumerate() {
                for (c, &d) in grp.offsets.iter().enumerate() {
                    let phase = Complex::from_polar(1.0, -TAU * nu * d);
                    for j in 0..n {
                        u[j * ng + gi] += (grp.bh[c][j] + iw * grp.br[c][j]) * phase;
                    }
                    for r in 0..rows {
                        feed[gi * rows + r] += (grp.dh[c][r] + iw * grp.dr[c][r]) * phase;
                    }
                }
            }
            if !resp.res.solve(omega, u, ng) {
                return None;
            }
            let at = s.x.len();
            s.x.extend_from_slice(&resp.wr);
            let x = &mut s.x[at..];
            if !resp.res.solve(omega, x, nr) {
                return None;
            }
            for a in 0..k {
                let ev = &resp.ev[a * n..(a + 1) * n];
                for gi in 0..ng {
                    s.w0[(i * k + a) * ng + gi] = (0..n).map(|j| ev[j] * u[j * ng + gi]).sum();
                }
                for r in 0..nr {
                    s.g[(i * k + a) * nr + r] = (0..n).map(|j| ev[j] * x[j * nr + r]).sum();
                }
            }
        }
        Some(s)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the sweep has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn work(&self) -> Work {
        let (n, ng, k, nr) = (
            self.resp.res.size(),
            self.groups.len(),
            self.resp.columns.len(),
            self.resp.dep_rows.len(),
        );
        let zero = Complex::new(0.0, 0.0);
        Work {
            m: vec![zero; k * k],
            s: vec![zero; k * ng],
            t: vec![zero; nr * ng],
            z: vec![zero; n * ng],
        }
    }

    /// The changing states' responses at node `i` into `w.s` (`k × groups`):
    /// `(I − G·Δ_R)·s = w0`; `false` when singular.
    fn states(&self, i: usize, ch: &Change, w: &mut Work) -> bool {
        let (ng, k, nr) = (
            self.groups.len(),
            self.resp.columns.len(),
            self.resp.dep_rows.len(),
        );
        if k == 0 {
            return true;
        }
        let g = &self.g[i * k * nr..(i + 1) * k * nr];
        w.m.fill(Complex::new(0.0, 0.0));
        for a in 0..k {
            w.m[a * k + a] = Complex::new(1.0, 0.0);
        }
        for &(r, b, d) in &ch.a {
            for a in 0..k {
                w.m[a * k + b] -= g[a * nr + r] * d;
            }
        }
        w.s.copy_from_slice(&self.w0[i * k * ng..(i + 1) * k * ng]);
        lu_solve(&mut w.m, k, &mut w.s, ng)
    }

    /// The variances of the changing states (in the order of [`Changing::columns`]) over
    /// the sweep against `road`, into `out`; `false` when a response is not finite.
    pub fn state_variances(&self, ch: &Change, road: &RoadSpectrum, out: &mut [f64]) -> bool {
        let (ng, k) = (self.groups.len(), self.resp.columns.len());
        let mut w = self.work();
        let mut psd_k = vec![0.0; k];
        out.fill(0.0);
        for (i, (&nu, &wt)) in self.nodes.iter().zip(&self.weights).enumerate() {
            if !self.states(i, ch, &mut w) {
                return false;
            }
            psd(road, nu, ng, |gi, a| w.s[a * ng + gi], &mut psd_k);
            out.iter_mut().zip(&psd_k).for_each(|(o, p)| *o += wt * p);
        }
        out.iter().all(|v| v.is_finite())
    }

    /// The responses of every output to a unit harmonic of each track group at node `i`,
    /// into `y` (`groups × outputs`, row-major); `false` when singular.
    fn respond(&self, i: usize, ch: &Change, w: &mut Work, y: &mut [Complex<f64>]) -> bool {
        let resp = self.resp;
        let (n, ng, k, nr, rows) = (
            resp.res.size(),
            self.groups.len(),
            resp.columns.len(),
            resp.dep_rows.len(),
            resp.rows,
        );
        if !self.states(i, ch, w) {
            return false;
        }
        // t = Δ_R·s, z = u + X·t: the state responses in the basis.
        w.t.fill(Complex::new(0.0, 0.0));
        for &(r, b, d) in &ch.a {
            for gi in 0..ng {
                w.t[r * ng + gi] += w.s[b * ng + gi] * d;
            }
        }
        let u = &self.u[i * n * ng..(i + 1) * n * ng];
        let x = &self.x[i * n * nr..(i + 1) * n * nr];
        for j in 0..n {
            for gi in 0..ng {
                let xt: Complex<f64> = (0..nr).map(|r| x[j * nr + r] * w.t[r * ng + gi]).sum();
                w.z[gi * n + j] = u[j * ng + gi] + xt;
            }
        }
        let feed = &self.feed[i * ng * rows..(i + 1) * ng * rows];
        let outs = resp.outputs();
        for gi in 0..ng {
            let z = &w.z[gi * n..(gi + 1) * n];
            let y = &mut y[gi * outs..(gi + 1) * outs];
            for r in 0..rows {
                let c = &resp.c[r * n..(r + 1) * n];
                let cz: Complex<f64> = c.iter().zip(z).map(|(c, z)| c * z).sum();
                let dc: Complex<f64> = (0..k).map(|b| ch.c[r * k + b] * w.s[b * ng + gi]).sum();
                y[r] = cz + dc + feed[gi * rows + r];
            }
            for (e, sum) in resp.sums.iter().enumerate() {
                y[rows + e] = sum.iter().map(|&r| y[r]).sum();
            }
        }
        true
    }

    /// The variance of every output over the sweep against `road`; `None` when a response
    /// is not finite.
    pub fn output_variances(&self, ch: &Change, road: &RoadSpectrum) -> Option<Vec<f64>> {
        let rows = self.resp.outputs();
        let mut w = self.work();
        let mut y = vec![Complex::new(0.0, 0.0); self.groups.len() * rows];
        let mut p = vec![0.0; rows];
        let mut var = vec![0.0; rows];
        for (i, (&nu, &wt)) in self.nodes.iter().zip(&self.weights).enumerate() {
            if !self.respond(i, ch, &mut w, &mut y) {
                return None;
            }
            psd(
                road,
                nu,
                self.groups.len(),
                |gi, r| y[gi * rows + r],
                &mut p,
            );
            var.iter_mut().zip(&p).for_each(|(v, p)| *v += wt * p);
        }
        var.iter().all(|v| v.is_finite()).then_some(var)
    }

    /// The responses of every output to a unit harmonic of the first track group at each
    /// node (`nodes × outputs`); NaN where singular.
    pub fn responses(&self, ch: &Change) -> Vec<Vec<Complex<f64>>> {
        let rows = self.resp.outputs();
        let mut w = self.work();
        let mut y = vec![Complex::new(0.0, 0.0); self.groups.len() * rows];
        (0..self.nodes.len())
            .map(|i| {
                if self.respond(i, ch, &mut w, &mut y) {
                    y[..rows].to_vec()
                } else {
                    vec![Complex::new(f64::NAN, f64::NAN); rows]
                }
            })
            .collect()
    }

    /// The one-sided PSD of every output at each node against `road` (units² per cycle/m,
    /// `nodes × outputs`); NaN where singular.
    pub fn output_psd(&self, ch: &Change, road: &RoadSpectrum) -> Vec<Vec<f64>> {
        let rows = self.resp.outputs();
        let mut w = self.work();
        let mut y = vec![Complex::new(0.0, 0.0); self.groups.len() * rows];
        let mut p = vec![0.0; rows];
        (0..self.nodes.len())
            .map(|i| {
                if self.respond(i, ch, &mut w, &mut y) {
                    psd(
                        road,
                        self.nodes[i],
                        self.groups.len(),
                        |g, r| y[g * rows + r],
                        &mut p,
                    );
                    p.clone()
                } else {
                    vec![f64::NAN; rows]
                }
            })
            .collect()
    }
}

/// The one-sided PSD at `n` cycles/m against `road` of rows whose response to each of
/// `groups` track groups is `value(group, row)`, into `out` (units² per cycle/m): one group
/// `|Y|²·Gd`, two `(|Y_L|² + |Y_R|² + 2γ·Re(Y_L·conj Y_R))·Gd`.
fn psd(
    road: &RoadSpectrum,
    n: f64,
    groups: usize,
    value: impl Fn(usize, usize) -> Complex<f64>,
    out: &mut [f64],
) {
    let gd = vdyn_road::gd(road.gd_n0, n);
    match groups {
        0 => out.fill(0.0),
        1 => {
            for (r, o) in out.iter_mut().enumerate() {
                *o = value(0, r).norm_sqr() * gd;
            }
        }
        _ => {
            let gamma = road.coherence(n);
            for (r, o) in out.iter_mut().enumerate() {
                let (a, b) = (value(0, r), value(1, r));
                *o = (a.norm_sqr() + b.norm_sqr() + 2.0 * gamma * (a * b.conj()).re) * gd;
            }
        }
    }
}
