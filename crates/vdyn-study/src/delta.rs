//! Tables of results: DLC per model, road, speed and axle (pooled over seeds), and the
//! paired ΔDLC (Eq. 24) of the study's baseline and variant model.

use vdyn_dlc::{delta_dlc_pct, mean_estimate, paired_delta, Estimate};

use vdyn_sim::Override;

use crate::config::{Pair, StudyConfig};
use crate::record::ScenarioRecord;
use crate::variants::Variants;

/// DLC of one axle of one model at one road class and speed.
#[derive(Clone, Debug, PartialEq)]
pub struct DlcRow {
    /// Model name.
    pub model: String,
    /// Parameter variant (index into [`Variants`]; 0 in a study without variants).
    pub variant: usize,
    /// Road class letter.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Axle name.
    pub axle: String,
    /// DLC `std(F)/F_static`: the mean over seeds of each record's DLC.
    pub dlc: f64,
    /// Standard error: one seed, batch means of its record (conservative, see
    /// [`uncertainty_method`]); several seeds, the scatter over seeds `s/√K`.
    pub dlc_stderr: f64,
    /// Fraction of samples with a lifted wheel on this axle, mean over seeds.
    pub liftoff_fraction: f64,
    /// The Gaussian probability that a travel stop moving with the axle is in contact
    /// (spectral rows; `None` for simulated ones, which do not count stop contact).
    pub stop_contact: Option<f64>,
    /// The paper's `rms(F − F_static)/F_static`, mean over seeds.
    pub dlc_rms: f64,
    /// Seeds pooled.
    pub seeds: usize,
}

/// ΔDLC of one axle at one road class and speed: the baseline model against the variant
/// model (the paper's pair: leaf against air springs).
#[derive(Clone, Debug, PartialEq)]
pub struct DeltaRow {
    /// Parameter variant (index into [`Variants`]; 0 in a study without variants).
    pub variant: usize,
    /// The baseline model's name ([`Pair::baseline`]).
    pub baseline_model: String,
    /// The variant model's name ([`Pair::variant`]).
    pub variant_model: String,
    /// Axle name.
    pub axle: String,
    /// Road class letter.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// The baseline model's DLC (mean over seeds).
    pub dlc_baseline: f64,
    /// The variant model's DLC (mean over seeds).
    pub dlc_variant: f64,
    /// `(baseline − variant)/baseline·100` of the two DLCs above: positive when the variant
    /// model loads the road less.
    pub delta_pct: f64,
    /// Its standard error (percentage points): one seed, from the batch DLCs paired batch
    /// by batch on the same road; several seeds, from the DLCs paired seed by seed.
    pub delta_stderr_pct: f64,
    /// Seeds pooled.
    pub seeds: usize,
}

/// One baseline model compared with the ΔDLC pair's variant.
#[derive(Clone, Debug)]
pub struct Compared {
    /// The baseline and the pair's variant.
    pub pair: Pair,
    /// What the baseline is and assumes (its spec's `doc`).
    pub doc: &'static str,
    /// Its ΔDLC rows.
    pub rows: Vec<DeltaRow>,
}

/// The records of one model with the overrides `own` of a variant, road and speed (one per
/// seed present), in seed order.
pub(crate) fn group<'a>(
    c: &StudyConfig,
    records: &'a [ScenarioRecord],
    (model, own): (&str, &[Override]),
    road: &str,
    speed: f64,
) -> Vec<&'a ScenarioRecord> {
    c.seeds
        .iter()
        .filter_map(|&s| {
            records.iter().find(|r| {
                r.key.model == model
                    && r.key.road == road
                    && r.key.speed_kmh == speed
                    && r.key.seed == s
                    && r.key.overrides == own
            })
        })
        .collect()
}

/// How the standard errors of a study with `seeds` road seeds (and `batches` batches per
/// record) are formed.
///
/// One seed: batch means over the record (20 batches). This is conservative for the
/// default one-period records: a whole period of a fixed-amplitude sinusoid sum gives a
/// linear system's variance exactly, whatever the phases, so the scatter of the DLC over
/// seeds is far smaller (measured 0–0.05 × the batch-means value on roads A–D, 0.1–0.5 ×
/// on E–F, where lift-off makes it phase-dependent). Several seeds: the scatter over
/// seeds, which is what an independent road realisation would change.
pub fn uncertainty_method(seeds: usize, batches: usize) -> String {
    if seeds >= 2 {
        format!(
            "scatter over the {seeds} road seeds, s/√K (ΔDLC: DLCs paired seed by seed); \
             pooled over the seeds that finished"
        )
    } else {
        format!(
            "batch means over the record, {batches} batches (ΔDLC: batch DLCs paired batch by \
             batch on the same road); an upper bound for one-period records (vdyn-study README, \
             \"Uncertainty\"): use several seeds for the scatter over road realisations"
        )
    }
}

/// The mean of `v` (NaN for none).
pub(crate) fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x;
        n += 1;
    }
    s / n as f64
}

/// DLC rows for every model, parameter variant, road, speed and axle with at least one
/// finished seed, in the order models, variants, roads, speeds, axles.
pub fn dlc_rows(c: &StudyConfig, variants: &Variants, records: &[ScenarioRecord]) -> Vec<DlcRow> {
    let mut out = Vec::new();
    for m in &c.models {
        for k in 0..variants.len() {
            dlc_rows_of(c, (m, k, variants.of_model(m, k)), records, &mut out);
        }
    }
    out
}

/// [`dlc_rows`] of model `m`, variant `k` with the model's overrides `own`.
fn dlc_rows_of(
    c: &StudyConfig,
    (m, k, own): (&str, usize, &[Override]),
    records: &[ScenarioRecord],
    out: &mut Vec<DlcRow>,
) {
    for r in &c.roads {
        for &v in &c.speeds_kmh {
            let g = group(c, records, (m, own), r, v);
            let Some(first) = g.first() else { continue };
            for a in &first.axles {
                let per: Vec<_> = g.iter().filter_map(|rec| rec.axle(&a.axle)).collect();
                let e = match per.as_slice() {
                    [] => continue,
                    [one] => Estimate {
                        value: one.dlc,
                        stderr: one.dlc_stderr,
                    },
                    many => {
                        let v: Vec<f64> = many.iter().map(|x| x.dlc).collect();
                        let Ok(e) = mean_estimate(&v) else { continue };
                        e
                    }
                };
                out.push(DlcRow {
                    model: m.to_string(),
                    variant: k,
                    road: r.clone(),
                    speed_kmh: v,
                    axle: a.axle.clone(),
                    dlc: e.value,
                    dlc_stderr: e.stderr,
                    liftoff_fraction: mean(per.iter().map(|x| x.liftoff_fraction)),
                    stop_contact: None,
                    dlc_rms: mean(per.iter().map(|x| x.dlc_rms)),
                    seeds: per.len(),
                });
            }
        }
    }
}

/// ΔDLC rows for every parameter variant, compared axle, road and speed at which both
/// models finished the same seeds, in the order variants, axles, roads, speeds. Empty when
/// the study has no pair.
pub fn delta_rows(
    c: &StudyConfig,
    variants: &Variants,
    records: &[ScenarioRecord],
) -> Vec<DeltaRow> {
    match &c.pair {
        Some(pair) => pair_rows(c, pair, variants, records),
        None => Vec::new(),
    }
}

/// [`delta_rows`] of the pair `pair` (any two models of the study).
pub fn pair_rows(
    c: &StudyConfig,
    pair: &Pair,
    variants: &Variants,
    records: &[ScenarioRecord],
) -> Vec<DeltaRow> {
    let mut out = Vec::new();
    for k in 0..variants.len() {
        let baseline = (pair.baseline.as_str(), variants.of_model(&pair.baseline, k));
        let variant = (pair.variant.as_str(), variants.of_model(&pair.variant, k));
        delta_rows_of(c, k, (baseline, variant), records, &mut out);
    }
    out
}

/// The records of a ΔDLC's baseline and variant model: name and own overrides.
type Sides<'a> = ((&'a str, &'a [Override]), (&'a str, &'a [Override]));

/// [`delta_rows`] of variant `k`.
fn delta_rows_of(
    c: &StudyConfig,
    k: usize,
    (baseline, variant): Sides<'_>,
    records: &[ScenarioRecord],
    out: &mut Vec<DeltaRow>,
) {
    for axle in &c.compare_axles {
        for r in &c.roads {
            for &v in &c.speeds_kmh {
                let base = group(c, records, baseline, r, v);
                let var = group(c, records, variant, r, v);
                let mut pairs = Vec::new();
                for l in &base {
                    let Some(a) = var.iter().find(|a| a.key.seed == l.key.seed) else {
                        continue;
                    };
                    if let (Some(la), Some(aa)) = (l.axle(axle), a.axle(axle)) {
                        pairs.push((la, aa));
                    }
                }
                if pairs.is_empty() {
                    continue;
                }
                let se = match pairs.as_slice() {
                    [(l, a)] => paired_delta(&l.batch_dlcs, &a.batch_dlcs),
                    many => {
                        let l: Vec<f64> = many.iter().map(|(l, _)| l.dlc).collect();
                        let a: Vec<f64> = many.iter().map(|(_, a)| a.dlc).collect();
                        paired_delta(&l, &a)
                    }
                };
                let Ok(se) = se else { continue };
                let dlc_baseline = mean(pairs.iter().map(|(l, _)| l.dlc));
                let dlc_variant = mean(pairs.iter().map(|(_, a)| a.dlc));
                let delta = delta_dlc_pct(dlc_baseline, dlc_variant);
                if !(delta.is_finite() && se.stderr.is_finite()) {
                    continue;
                }
                out.push(DeltaRow {
                    variant: k,
                    baseline_model: baseline.0.to_string(),
                    variant_model: variant.0.to_string(),
                    axle: axle.clone(),
                    road: r.clone(),
                    speed_kmh: v,
                    dlc_baseline,
                    dlc_variant,
                    delta_pct: delta,
                    delta_stderr_pct: se.stderr,
                    seeds: pairs.len(),
                });
            }
        }
    }
}
