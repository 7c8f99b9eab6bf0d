//! One-at-a-time sensitivity of a ΔDLC comparison to the models' parameters
//! (`vdyn sensitivity`).
//!
//! Every parameter with a plausible range in a spec (`range = [lo, hi]`, on each `assumed`
//! or `typical` value of the shipped specs), and any the user names, is set to each end of
//! its range alone, all else nominal. The perturbations are parameter variants of one study
//! ([`StudyConfig::variants`]: the nominal first, then each parameter's low and high end),
//! so they run on the batched engine, resume, shard and merge like any study; a model
//! without the parameter runs its nominal scenarios only.
//!
//! For each parameter, end and compared axle the result is the change from nominal of the
//! ΔDLC and of both models' DLC, averaged over the study's cells (roads × speeds). Every
//! end is compared with the nominal on the same road realisation, so the change's standard
//! error comes from the paired differences: batch by batch for one seed (batch means),
//! seed by seed for several. The error of the average over cells is the average of the
//! cells' errors, an upper bound whatever the cells' correlation (one seed gives every road
//! class the same realisation, scaled).

use std::collections::HashMap;

use crate::models::Catalog;
use vdyn_dlc::{delta_dlc_pct, mean_estimate, Estimate};

use crate::config::StudyConfig;
use crate::engine::Outcome;
use crate::record::ScenarioRecord;
use vdyn_sim::{AxleResult, ConfigError, Integrator, Num, Override};

/// A parameter to perturb, as asked for: `NAME` (its spec range) or `NAME=LO,HI`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamRequest {
    /// Parameter name, as in the specs.
    pub name: String,
    /// The ends, in the spec's unit (`None`: the spec's range).
    pub ends: Option<[f64; 2]>,
}

impl std::str::FromStr for ParamRequest {
    type Err = ConfigError;

    /// Parses `NAME` or `NAME=LO,HI` (finite, `LO < HI`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: &str| ConfigError::BadParamRange(format!("`{s}`: {why}"));
        let (name, ends) = match s.split_once('=') {
            None => (s.trim(), None),
            Some((name, ends)) => {
                let parts: Vec<&str> = ends.split(',').map(str::trim).collect();
                let [lo, hi] = parts.as_slice() else {
                    return Err(bad("expected NAME or NAME=LO,HI"));
                };
                let num = |t: &str| -> Result<f64, ConfigError> {
                    let x: f64 = t
                        .parse()
                        .map_err(|_| bad(&format!("`{t}` is not a number")))?;
                    if x.is_finite() {
                        Ok(x)
                    } else {
                        Err(bad(&format!("`{t}` is not finite")))
                    }
                };
                let (lo, hi) = (num(lo)?, num(hi)?);
                if lo >= hi {
                    return Err(bad("the low end must be below the high end"));
                }
                (name.trim(), Some([lo, hi]))
            }
        };
        if name.is_empty() {
            return Err(bad("the parameter name is empty"));
        }
        Ok(ParamRequest {
            name: name.to_string(),
            ends,
        })
    }
}

/// A perturbed parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Perturbed {
    /// Parameter name.
    pub name: String,
    /// Its unit, as in the spec.
    pub unit: String,
    /// Its source tag (`assumed`, `typical`, `paper`, `derived`).
    pub source: String,
    /// The value of the study (spec default, or `--set`).
    pub nominal: f64,
    /// The low end.
    pub low: f64,
    /// The high end.
    pub high: f64,
    /// The study's models that have it.
    pub models: Vec<String>,
}

impl Perturbed {
    /// The value at end `end` (0 low, 1 high).
    fn end(&self, end: usize) -> f64 {
        if end == 0 {
            self.low
        } else {
            self.high
        }
    }

    /// The variant of end `end` (0 low, 1 high).
    fn variant(&self, end: usize) -> Vec<Override> {
        vec![Override {
            name: self.name.clone(),
            value: self.end(end),
        }]
    }
}

/// What a sensitivity perturbs, and what it could not.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The perturbed parameters, in order: variant `1 + 2i` is parameter `i` at its low end,
    /// `2 + 2i` at its high end; variant 0 is the nominal.
    pub params: Vec<Perturbed>,
    /// Parameters left out, with the reason (an end the model refuses, or one whose RK4
    /// step is beyond the stability limit).
    pub skipped: Vec<(String, String)>,
}

impl Plan {
    /// The study's parameter variants: the nominal, then each parameter's two ends.
    pub fn variants(&self) -> Vec<Vec<Override>> {
        let mut out = vec![Vec::new()];
        for p in &self.params {
            out.push(p.variant(0));
            out.push(p.variant(1));
        }
        out
    }
}

/// The sensitivity plan of `c` (its models, overrides and integrator) for `catalog`:
/// every ranged parameter of the models (unless `only`) and every request, each at most
/// once (a request's ends replace the spec's range). A request naming no parameter of the
/// models is an error; an end a model refuses, or whose RK4 step is unstable, leaves the
/// parameter out with the reason.
pub fn plan(
    catalog: &Catalog,
    c: &StudyConfig,
    requests: &[ParamRequest],
    only: bool,
) -> Result<Plan, ConfigError> {
    let tables = c
        .models
        .iter()
        .map(|m| Ok((m.clone(), catalog.get(m)?)))
        .collect::<Result<Vec<_>, ConfigError>>()?;
    // The candidates: (name, ends or None for the spec range), in first-seen order.
    let mut wanted: Vec<(String, Option<[f64; 2]>)> = Vec::new();
    if !only {
        for (_, t) in &tables {
            // A solved parameter's range is a check of the statics, not an input to vary.
            for info in t.param_info() {
                if info.range.is_some()
                    && !info.derived
                    && !wanted.iter().any(|(n, _)| n == info.name)
                {
                    wanted.push((info.name.to_string(), None));
                }
            }
        }
    }
    for r in requests {
        if !tables.iter().any(|(_, t)| t.has_param(&r.name)) {
            return Err(ConfigError::UnknownParam {
                name: r.name.clone(),
                models: c.models.join(", "),
            });
        }
        match wanted.iter_mut().find(|(n, _)| *n == r.name) {
            Some(w) => w.1 = r.ends.or(w.1),
            None => wanted.push((r.name.clone(), r.ends)),
        }
    }
    let mut out = Plan {
        params: Vec::new(),
        skipped: Vec::new(),
    };
    for (name, ends) in wanted {
        let having: Vec<_> = tables.iter().filter(|(_, t)| t.has_param(&name)).collect();
        let Some((_, first)) = having.first() else {
            continue;
        };
        let info = first.param_info().iter().find(|i| i.name == name);
        let Some(info) = info else { continue };
        if info.derived {
            out.skipped.push((
                name.clone(),
                "it is derived from other parameters and cannot be set".into(),
            ));
            continue;
        }
        let Some([low, high]) = ends.or(info.range) else {
            out.skipped.push((
                name.clone(),
                "the spec gives it no range: name its ends, --param NAME=LO,HI".into(),
            ));
            continue;
        };
        let Some(nominal) = first.param_value(&c.overrides, &name) else {
            continue;
        };
        let p = Perturbed {
            name: name.clone(),
            unit: info.unit.to_string(),
            source: info.provenance.as_str().to_string(),
            nominal,
            low,
            high,
            models: having.iter().map(|(m, _)| m.clone()).collect(),
        };
        match refusal(c, &p, &having) {
            Some(why) => out.skipped.push((name, why)),
            None => out.params.push(p),
        }
    }
    Ok(out)
}

/// Why one end of `p` cannot run in a model that has it, or `None`.
fn refusal(
    c: &StudyConfig,
    p: &Perturbed,
    having: &[&(String, crate::models::StudyModel)],
) -> Option<String> {
    for end in 0..2 {
        let mut all = c.overrides.clone();
        all.extend(p.variant(end));
        for (m, t) in having {
            let checked = t.check_params(&all).and_then(|()| {
                if c.integrator == Integrator::Rk4 {
                    t.check_rk4(c, &all)
                } else {
                    Ok(())
                }
            });
            if let Err(e) = checked {
                return Some(format!(
                    "at its {} end {} {} `{m}` cannot run: {e}",
                    ["low", "high"][end],
                    Num(p.end(end)),
                    p.unit
                ));
            }
        }
    }
    None
}

/// The change of one parameter's end on one compared axle, averaged over the cells.
#[derive(Clone, Debug, PartialEq)]
pub struct EndChange {
    /// ΔDLC at the end minus ΔDLC at the nominal, percentage points.
    pub delta_pct: Estimate,
    /// The baseline model's DLC at the end minus at the nominal.
    pub dlc_baseline: Estimate,
    /// The variant model's DLC at the end minus at the nominal.
    pub dlc_variant: Estimate,
}

/// One parameter's effect on one compared axle.
#[derive(Clone, Debug, PartialEq)]
pub struct SensitivityRow {
    /// The parameter.
    pub param: Perturbed,
    /// The compared axle.
    pub axle: String,
    /// Cells (road × speed) finished at the nominal and both ends.
    pub cells: usize,
    /// ΔDLC at the nominal, mean over those cells, %.
    pub delta_nominal_pct: f64,
    /// The changes at the low end (`[0]`) and the high end (`[1]`).
    pub ends: [EndChange; 2],
}

impl SensitivityRow {
    /// The largest magnitude of the ΔDLC change at either end, percentage points.
    pub fn effect(&self) -> f64 {
        self.ends[0]
            .delta_pct
            .value
            .abs()
            .max(self.ends[1].delta_pct.value.abs())
    }
}

/// Records of an outcome by scenario id.
fn by_id(records: &[ScenarioRecord]) -> HashMap<String, &ScenarioRecord> {
    records.iter().map(|r| (r.key.id(), r)).collect()
}

/// One seed's quantities at one cell and axle: (whole-record value, per-batch values) of
/// the ΔDLC change and the two DLC changes.
type SeedChange = [(f64, Vec<f64>); 3];

/// The three changes from nominal (`n`) to end (`e`) for one seed: ΔDLC, baseline DLC,
/// variant DLC, each whole-record and per batch.
fn seed_change(n: (&AxleResult, &AxleResult), e: (&AxleResult, &AxleResult)) -> Option<SeedChange> {
    let b = n.0.batch_dlcs.len();
    if [n.1, e.0, e.1].iter().any(|a| a.batch_dlcs.len() != b) {
        return None;
    }
    let d = |l: f64, a: f64| delta_dlc_pct(l, a);
    let batch = |f: &dyn Fn(usize) -> f64| (0..b).map(f).collect::<Vec<f64>>();
    Some([
        (
            d(e.0.dlc, e.1.dlc) - d(n.0.dlc, n.1.dlc),
            batch(&|i| {
                d(e.0.batch_dlcs[i], e.1.batch_dlcs[i]) - d(n.0.batch_dlcs[i], n.1.batch_dlcs[i])
            }),
        ),
        (
            e.0.dlc - n.0.dlc,
            batch(&|i| e.0.batch_dlcs[i] - n.0.batch_dlcs[i]),
        ),
        (
            e.1.dlc - n.1.dlc,
            batch(&|i| e.1.batch_dlcs[i] - n.1.batch_dlcs[i]),
        ),
    ])
}

/// A cell's estimate from its seeds: one seed, the whole-record value with the batch-means
/// error of the paired batch differences; several, the mean over seeds with `s/√K`.
fn cell_estimate(per_seed: &[&(f64, Vec<f64>)]) -> Option<Estimate> {
    match per_seed {
        [] => None,
        [(value, batches)] => mean_estimate(batches).ok().map(|e| Estimate {
            value: *value,
            stderr: e.stderr,
        }),
        many => mean_estimate(&many.iter().map(|(v, _)| *v).collect::<Vec<_>>()).ok(),
    }
}

/// The mean of cell estimates, with the mean of their errors (an upper bound on the error
/// of the mean whatever the cells' correlation).
fn over_cells(cells: &[Estimate]) -> Estimate {
    let n = cells.len() as f64;
    Estimate {
        value: cells.iter().map(|e| e.value).sum::<f64>() / n,
        stderr: cells.iter().map(|e| e.stderr).sum::<f64>() / n,
    }
}

/// The sensitivity rows of a finished study `o` run with the variants of `plan`: one per
/// parameter and compared axle that finished at least one cell at the nominal and both
/// ends, ranked by [`SensitivityRow::effect`] (largest over the axles first; ties by name).
pub fn sensitivity_rows(o: &Outcome, plan: &Plan) -> Vec<SensitivityRow> {
    let c = &o.config;
    let Some(pair) = &c.pair else {
        return Vec::new();
    };
    let records = by_id(&o.records);
    let mut rows = Vec::new();
    for (i, p) in plan.params.iter().enumerate() {
        for axle in &c.compare_axles {
            let mut cells: [[Vec<Estimate>; 3]; 2] = Default::default();
            let mut nominal = Vec::new();
            for road in &c.roads {
                for &speed in &c.speeds_kmh {
                    // The baseline's and the variant's result of variant k, one seed.
                    let side = |k: usize, seed: u64| {
                        let of = |model: &str| {
                            let key = crate::key::ScenarioKey {
                                model: model.to_string(),
                                road: road.clone(),
                                speed_kmh: speed,
                                seed,
                                overrides: o.variants.of_model(model, k).to_vec(),
                            };
                            records.get(&key.id()).and_then(|r| r.axle(axle))
                        };
                        Some((of(&pair.baseline)?, of(&pair.variant)?))
                    };
                    let Some((est, n)) = cell_changes(&c.seeds, i, &side) else {
                        continue;
                    };
                    for (end, qs) in est.iter().enumerate() {
                        for (q, e) in qs.iter().enumerate() {
                            cells[end][q].push(*e);
                        }
                    }
                    nominal.push(n);
                }
            }
            if nominal.is_empty() {
                continue;
            }
            let end = |e: usize| EndChange {
                delta_pct: over_cells(&cells[e][0]),
                dlc_baseline: over_cells(&cells[e][1]),
                dlc_variant: over_cells(&cells[e][2]),
            };
            rows.push(SensitivityRow {
                param: p.clone(),
                axle: axle.clone(),
                cells: nominal.len(),
                delta_nominal_pct: nominal.iter().sum::<f64>() / nominal.len() as f64,
                ends: [end(0), end(1)],
            });
        }
    }
    rank(&mut rows);
    rows
}

/// The baseline's and the variant model's result on one axle.
type Sides<'a> = (&'a AxleResult, &'a AxleResult);

/// One cell's changes for parameter `i` (variants `1 + 2i`, `2 + 2i`): per end, the
/// estimates of the ΔDLC and both DLC changes over the `seeds` that finished at the
/// nominal and both ends (`side(variant, seed)`), and the nominal ΔDLC, mean over those
/// seeds; `None` when no seed finished or an estimate cannot be formed.
fn cell_changes<'a>(
    seeds: &[u64],
    i: usize,
    side: &dyn Fn(usize, u64) -> Option<Sides<'a>>,
) -> Option<([[Estimate; 3]; 2], f64)> {
    let mut changes: [Vec<SeedChange>; 2] = Default::default();
    let mut nominal = Vec::new();
    for &seed in seeds {
        let (Some(n), Some(lo), Some(hi)) =
            (side(0, seed), side(1 + 2 * i, seed), side(2 + 2 * i, seed))
        else {
            continue;
        };
        let (Some(l), Some(h)) = (seed_change(n, lo), seed_change(n, hi)) else {
            continue;
        };
        nominal.push(delta_dlc_pct(n.0.dlc, n.1.dlc));
        changes[0].push(l);
        changes[1].push(h);
    }
    let estimate = |end: usize, q: usize| {
        cell_estimate(&changes[end].iter().map(|s| &s[q]).collect::<Vec<_>>())
    };
    let mut out = [[Estimate {
        value: 0.0,
        stderr: 0.0,
    }; 3]; 2];
    for (end, qs) in out.iter_mut().enumerate() {
        for (q, e) in qs.iter_mut().enumerate() {
            *e = estimate(end, q)?;
        }
    }
    Some((out, nominal.iter().sum::<f64>() / nominal.len() as f64))
}

/// Order rows by their parameter's largest effect over the axles (descending; ties by
/// name), keeping each parameter's axles together in the study's order.
fn rank(rows: &mut [SensitivityRow]) {
    let mut top: HashMap<String, f64> = HashMap::new();
    for r in rows.iter() {
        let e = top.entry(r.param.name.clone()).or_insert(0.0);
        *e = e.max(r.effect());
    }
    rows.sort_by(|a, b| {
        let (ea, eb) = (top[&a.param.name], top[&b.param.name]);
        eb.total_cmp(&ea)
            .then_with(|| a.param.name.cmp(&b.param.name))
    });
}

/// Header of `sensitivity.csv`.
pub const SENSITIVITY_HEADER: &str = "parameter,unit,source,nominal,low,high,axle,cells,\
delta_dlc_nominal_pct,\
delta_dlc_change_low_pct,delta_dlc_change_low_stderr_pct,\
delta_dlc_change_high_pct,delta_dlc_change_high_stderr_pct,\
dlc_baseline_change_low,dlc_baseline_change_low_stderr,\
dlc_baseline_change_high,dlc_baseline_change_high_stderr,\
dlc_variant_change_low,dlc_variant_change_low_stderr,\
dlc_variant_change_high,dlc_variant_change_high_stderr";

/// The text of `sensitivity.csv`: one row per parameter and compared axle, ranked.
pub fn sensitivity_csv(rows: &[SensitivityRow]) -> String {
    use std::fmt::Write as _;
    let mut s = format!("{SENSITIVITY_HEADER}\n");
    for r in rows {
        let p = &r.param;
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            p.name,
            p.unit,
            p.source,
            p.nominal,
            p.low,
            p.high,
            r.axle,
            r.cells,
            r.delta_nominal_pct
        );
        for e in &r.ends {
            let _ = write!(s, ",{},{}", e.delta_pct.value, e.delta_pct.stderr);
        }
        for q in [
            |e: &EndChange| e.dlc_baseline,
            |e: &EndChange| e.dlc_variant,
        ] {
            for e in &r.ends {
                let x = q(e);
                let _ = write!(s, ",{},{}", x.value, x.stderr);
            }
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_parse_and_bad_ones_name_the_text() {
        let Ok(r) = "k_t".parse::<ParamRequest>() else {
            panic!("a name alone is a request");
        };
        assert_eq!(r.ends, None);
        let Ok(r) = "k_t = 1e6, 2e6".parse::<ParamRequest>() else {
            panic!("a name with ends is a request");
        };
        assert_eq!((r.name.as_str(), r.ends), ("k_t", Some([1e6, 2e6])));
        for (text, why) in [
            ("k=1", "expected NAME or NAME=LO,HI"),
            ("k=2,1", "low end must be below"),
            ("k=1,x", "`x` is not a number"),
            ("k=1,nan", "`nan` is not finite"),
            ("=1,2", "name is empty"),
        ] {
            let Err(e) = text.parse::<ParamRequest>() else {
                panic!("{text} is refused");
            };
            let msg = e.to_string();
            assert!(msg.contains(text) && msg.contains(why), "{text}: {msg}");
        }
    }

    fn axle(dlc: f64, batches: &[f64]) -> AxleResult {
        AxleResult {
            axle: "4".into(),
            static_load_n: 1.0,
            dlc,
            dlc_stderr: 0.0,
            dlc_rms: dlc,
            liftoff_fraction: 0.0,
            mean_n: 1.0,
            min_n: 1.0,
            max_n: 1.0,
            batch_dlcs: batches.to_vec(),
            metrics: Default::default(),
        }
    }

    #[test]
    fn a_change_is_paired_batch_by_batch() {
        // Nominal ΔDLC 50 %; at the end the baseline's DLC rises by 0.1 in every batch but
        // one, so the change has a small paired error.
        let n = (axle(0.2, &[0.2, 0.2, 0.2, 0.2]), axle(0.1, &[0.1; 4]));
        let e = (axle(0.3, &[0.3, 0.3, 0.3, 0.32]), axle(0.1, &[0.1; 4]));
        let Some(ch) = seed_change((&n.0, &n.1), (&e.0, &e.1)) else {
            panic!("equal batch counts pair");
        };
        assert!((ch[0].0 - (200.0 / 3.0 - 50.0)).abs() < 1e-12);
        assert!((ch[1].0 - 0.1).abs() < 1e-12);
        assert_eq!(ch[2].0, 0.0);
        let Some(est) = cell_estimate(&[&ch[1]]) else {
            panic!("one seed has a batch-means error");
        };
        assert_eq!(est.value, ch[1].0);
        // Batch changes 0.1, 0.1, 0.1, 0.12: s = 0.01, s/√4 = 0.005.
        assert!((est.stderr - 0.005).abs() < 1e-12, "{}", est.stderr);
        let mean = over_cells(&[
            Estimate {
                value: 1.0,
                stderr: 0.2,
            },
            Estimate {
                value: 3.0,
                stderr: 0.4,
            },
        ]);
        assert_eq!((mean.value, mean.stderr), (2.0, 0.30000000000000004));
    }
}
