//! The spectral method (`vdyn study --method spectral|both`): a second producer of the
//! study's DLC and ΔDLC rows, from each model linearised at its equilibrium
//! ([`vdyn_spectral`]) instead of simulated. One cell per model, variant, road and speed;
//! seeds do not enter (the spectral DLC is the expectation over road realisations).

use std::fmt;
use std::str::FromStr;
use std::time::Instant;

use vdyn_dlc::delta_dlc_pct;
use vdyn_spectral::{AxleSpectrum, CellSpectrum, RoadSpectrum, SpectralModel};

use vdyn_sim::{build_params, ConfigError};

use crate::config::StudyConfig;
use crate::delta::{DeltaRow, DlcRow};
use crate::error::StudyError;
use crate::metric_rows::{gaussian_metrics, MetricRow};
use crate::models::Catalog;
use crate::variants::Variants;

/// How a study computes its DLC.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// Time-domain simulation of every scenario (the default; its files are as before).
    #[default]
    Time,
    /// The linearised models in the frequency domain.
    Spectral,
    /// Both, and a per-cell comparison in `report.md`.
    Both,
}

impl Method {
    /// Whether the study simulates.
    pub fn time(self) -> bool {
        matches!(self, Method::Time | Method::Both)
    }

    /// Whether the study computes spectra.
    pub fn spectral(self) -> bool {
        matches!(self, Method::Spectral | Method::Both)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Method::Time => "time",
            Method::Spectral => "spectral",
            Method::Both => "both",
        })
    }
}

impl FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "time" => Ok(Method::Time),
            "spectral" => Ok(Method::Spectral),
            "both" => Ok(Method::Both),
            _ => Err(format!(
                "unknown method {s:?}: expected time, spectral or both"
            )),
        }
    }
}

/// One spectral cell of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralCell {
    /// Model name.
    pub model: String,
    /// Parameter variant (index into [`Variants`]).
    pub variant: usize,
    /// Road class letter.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// The result.
    pub cell: CellSpectrum,
}

/// The spectral study of a configuration.
#[derive(Clone, Debug)]
pub struct SpectralOutcome {
    /// Every cell, in the order models, variants, speeds, roads.
    pub cells: Vec<SpectralCell>,
    /// DLC rows in [`crate::dlc_rows`]' order; `dlc_stderr` is 0 (an expectation has no
    /// sampling error), `liftoff_fraction` the Gaussian lift-off probability and
    /// `stop_contact` the Gaussian stop-contact probability.
    pub dlc: Vec<DlcRow>,
    /// ΔDLC rows in [`crate::delta_rows`]' order, standard errors 0.
    pub delta: Vec<DeltaRow>,
    /// The road-damage metrics that have a Gaussian value ([`crate::gaussian_metrics`] of
    /// each axle's spectral DLC), in [`crate::metric_rows`]' order, marked `gaussian`.
    pub metrics: Vec<MetricRow>,
    /// Wall time of the computation, s.
    pub seconds: f64,
}

impl SpectralOutcome {
    /// The cell of `model`, variant `k`, `road` and `speed`.
    pub fn cell(&self, model: &str, k: usize, road: &str, speed: f64) -> Option<&SpectralCell> {
        self.cells
            .iter()
            .find(|c| c.model == model && c.variant == k && c.road == road && c.speed_kmh == speed)
    }
}

/// The spectral cells of one model with the overrides `overrides`, every speed and road of
/// `c` ([`SpectralModel::table`]), in the order speeds, roads.
pub fn model_cells(
    catalog: &Catalog,
    c: &StudyConfig,
    model: &str,
    overrides: &[vdyn_sim::Override],
) -> Result<Vec<(String, f64, CellSpectrum)>, StudyError> {
    let abi = catalog.get(model)?.0;
    let p = build_params(abi, overrides)?;
    let fail = |what: String| StudyError::Config(ConfigError::Inconsistent(what));
    let sm = SpectralModel::new(&p).map_err(|e| {
        fail(format!(
            "the spectral method cannot linearise `{model}`: {e}"
        ))
    })?;
    let roads = c
        .roads
        .iter()
        .map(|r| {
            let class = crate::config::parse_road(r)?;
            let seed = c.seeds.first().copied().unwrap_or(1);
            Ok(RoadSpectrum::of(&c.road_spec(class, seed)).map_err(ConfigError::from)?)
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    let speeds: Vec<f64> = c.speeds_kmh.iter().map(|v| v / 3.6).collect();
    let table = sm
        .table(&roads, &speeds)
        .map_err(|e| fail(format!("the spectral method failed for `{model}`: {e}")))?;
    Ok(c.speeds_kmh
        .iter()
        .zip(table)
        .flat_map(|(&v, row)| {
            c.roads
                .iter()
                .cloned()
                .zip(row)
                .map(move |(r, cell)| (r, v, cell))
        })
        .collect())
}

/// The spectral study of `c` (validated) over the models of `catalog`.
pub fn spectral_study(catalog: &Catalog, c: &StudyConfig) -> Result<SpectralOutcome, StudyError> {
    let t0 = Instant::now();
    let variants = Variants::of(catalog, c)?;
    let mut cells = Vec::new();
    for m in &c.models {
        let mut done: Vec<(Vec<vdyn_sim::Override>, usize)> = Vec::new();
        for k in 0..variants.len() {
            let own = variants.of_model(m, k).to_vec();
            // A variant the model does not see is the first equal one's cells again.
            let cells_k = match done.iter().find(|(o, _)| *o == own) {
                Some(&(_, first)) => cells
                    .iter()
                    .filter(|x: &&SpectralCell| x.model == *m && x.variant == first)
                    .map(|x| SpectralCell {
                        variant: k,
                        ..x.clone()
                    })
                    .collect(),
                None => {
                    let mut all = c.overrides.clone();
                    all.extend(own.iter().cloned());
                    model_cells(catalog, c, m, &all)?
                        .into_iter()
                        .map(|(road, speed_kmh, cell)| SpectralCell {
                            model: m.clone(),
                            variant: k,
                            road,
                            speed_kmh,
                            cell,
                        })
                        .collect::<Vec<_>>()
                }
            };
            if !done.iter().any(|(o, _)| *o == own) {
                done.push((own, k));
            }
            cells.extend(cells_k);
        }
    }
    let mut out = SpectralOutcome {
        cells,
        dlc: Vec::new(),
        delta: Vec::new(),
        metrics: Vec::new(),
        seconds: 0.0,
    };
    out.dlc = dlc_rows(c, &variants, &out);
    out.metrics = metric_rows(c, &variants, &out);
    out.delta = delta_rows(c, &variants, &out);
    out.seconds = t0.elapsed().as_secs_f64();
    Ok(out)
}

/// Call `f` with every model, variant, road, speed and axle of `o`, in the order of the
/// time-domain rows (models, variants, roads, speeds, axles).
fn each_axle(
    c: &StudyConfig,
    variants: &Variants,
    o: &SpectralOutcome,
    mut f: impl FnMut(&SpectralCell, &AxleSpectrum),
) {
    for m in &c.models {
        for k in 0..variants.len() {
            for r in &c.roads {
                for &v in &c.speeds_kmh {
                    let Some(cell) = o.cell(m, k, r, v) else {
                        continue;
                    };
                    for a in &cell.cell.axles {
                        f(cell, a);
                    }
                }
            }
        }
    }
}

fn dlc_rows(c: &StudyConfig, variants: &Variants, o: &SpectralOutcome) -> Vec<DlcRow> {
    let mut rows = Vec::new();
    each_axle(c, variants, o, |cell, a| {
        rows.push(DlcRow {
            model: cell.model.clone(),
            variant: cell.variant,
            road: cell.road.clone(),
            speed_kmh: cell.speed_kmh,
            axle: a.axle.to_string(),
            dlc: a.dlc,
            dlc_stderr: 0.0,
            liftoff_fraction: a.liftoff_probability,
            stop_contact: Some(a.stop_contact_probability),
            dlc_rms: a.dlc,
            seeds: 0,
        });
    });
    rows
}

/// The Gaussian estimates of the road-damage metrics from each axle's spectral DLC.
fn metric_rows(c: &StudyConfig, variants: &Variants, o: &SpectralOutcome) -> Vec<MetricRow> {
    let mut rows = Vec::new();
    each_axle(c, variants, o, |cell, a| {
        for (metric, value) in gaussian_metrics(a.dlc) {
            rows.push(MetricRow {
                model: cell.model.clone(),
                variant: cell.variant,
                road: cell.road.clone(),
                speed_kmh: cell.speed_kmh,
                axle: Some(a.axle.to_string()),
                metric,
                estimate: "gaussian",
                value,
                seeds: 0,
            });
        }
    });
    rows
}

fn delta_rows(c: &StudyConfig, variants: &Variants, o: &SpectralOutcome) -> Vec<DeltaRow> {
    let Some(pair) = &c.pair else {
        return Vec::new();
    };
    let dlc = |m: &str, k: usize, r: &str, v: f64, axle: &str| {
        o.cell(m, k, r, v)
            .and_then(|x| x.cell.axles.iter().find(|a| a.axle == axle))
            .map(|a| a.dlc)
    };
    let mut rows = Vec::new();
    for k in 0..variants.len() {
        for axle in &c.compare_axles {
            for r in &c.roads {
                for &v in &c.speeds_kmh {
                    let (Some(b), Some(a)) = (
                        dlc(&pair.baseline, k, r, v, axle),
                        dlc(&pair.variant, k, r, v, axle),
                    ) else {
                        continue;
                    };
                    rows.push(DeltaRow {
                        variant: k,
                        baseline_model: pair.baseline.clone(),
                        variant_model: pair.variant.clone(),
                        axle: axle.clone(),
                        road: r.clone(),
                        speed_kmh: v,
                        dlc_baseline: b,
                        dlc_variant: a,
                        delta_pct: delta_dlc_pct(b, a),
                        delta_stderr_pct: 0.0,
                        seeds: 0,
                    });
                }
            }
        }
    }
    rows
}
