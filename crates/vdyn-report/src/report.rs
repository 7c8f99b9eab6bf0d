//! `report.md`: the study settings, the ΔDLC tables of the paper's Section 5 (one per
//! compared axle: speed × road, with per-road and per-axle averages), per-axle averages,
//! DLC ranges per road class, the road-damage metrics per road class, and any failures.

use std::fmt::Write as _;

use vdyn_sim::{Decay, Integrator, Measure, Metric, Num, METRICS};
use vdyn_study::{
    engine::Outcome, Compared, DeltaRow, DlcRow, MetricRow, Pair, Plan, SensitivityRow,
    StudyConfig, Tracks,
};

pub(crate) fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

pub(crate) fn median(v: &[f64]) -> Option<f64> {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

fn list<T: std::fmt::Display>(v: &[T]) -> String {
    v.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The mean ΔDLC of `rows` to one decimal, or – for none.
fn mean_pct<'a>(rows: impl Iterator<Item = &'a DeltaRow>) -> String {
    opt(mean(&rows.map(|x| x.delta_pct).collect::<Vec<_>>()), 1)
}

pub(crate) fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or_else(|| "–".to_string(), |x| format!("{x:.prec$}"))
}

/// Most parameter variants the settings table lists by name.
const MAX_LISTED_VARIANTS: usize = 12;

fn settings(s: &mut String, o: &Outcome, decays: &[Decay]) {
    let c = &o.config;
    let tracks = match c.tracks {
        Tracks::Identical => "identical left and right".to_string(),
        Tracks::Independent => "independent left and right".to_string(),
        Tracks::Isotropic { track_width_m } => {
            format!("isotropic road, wheel paths {track_width_m} m apart")
        }
    };
    let integrator = match c.integrator {
        Integrator::Rk4 => format!("RK4, fixed step {} ms", c.dt_s * 1e3),
        Integrator::Dp45 { rtol, atol } => format!(
            "Dormand–Prince 5(4), rtol {rtol:e}, atol {atol:e}, sampled every {} ms",
            c.dt_s * 1e3
        ),
    };
    let (vmin, vmax) = c
        .speeds_kmh
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &v| (a.min(v), b.max(v)));
    let overrides = if c.overrides.is_empty() {
        "none (spec defaults)".to_string()
    } else {
        c.overrides
            .iter()
            .map(|o| format!("`{}` = {}", o.name, o.value))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(s, "## Settings\n\n| setting | value |\n| --- | --- |");
    let _ = writeln!(
        s,
        "| models | {} |",
        c.models
            .iter()
            .map(|m| format!("`{m}`"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "| road classes | {} (ISO 8608, waviness 2), band {}–{} cycles/m, {tracks} tracks |",
        list(&c.roads),
        c.n_min,
        c.n_max
    );
    let _ = writeln!(s, "| speeds | {} km/h |", list(&c.speeds_kmh));
    let _ = writeln!(s, "| road seeds | {} (one realisation per class and seed, shared by both models and all speeds) |", list(&c.seeds));
    let _ = writeln!(
        s,
        "| road length | {} m, also the profile's period: each record drives it exactly once ({:.1}–{:.1} s) |",
        c.length_m,
        c.record_s(vmax),
        c.record_s(vmin)
    );
    let _ = writeln!(s, "| integrator | {integrator}; every step recorded |");
    let _ = writeln!(
        s,
        "| transient | first {} s discarded; road faded in over the first {} s |",
        c.transient_s, c.ramp_s
    );
    for d in decays {
        let _ = writeln!(
            s,
            "| slowest mode, `{}` | {:.3} Hz, ζ = {:.4} ({}): decay time {:.2} s, transient = {:.1} decay times |",
            d.model,
            d.natural_hz,
            d.damping_ratio,
            d.dominant,
            d.tau_s,
            c.transient_s / d.tau_s
        );
    }
    let _ = writeln!(s, "| parameter overrides | {overrides} |");
    if o.variants.varied() {
        let n = o.variants.len();
        let labels = if n <= MAX_LISTED_VARIANTS {
            (0..n)
                .map(|k| format!("`{}`", o.variants.label(k)))
                .collect::<Vec<_>>()
                .join(", ")
        } else {
            "listed in the `variant` column of dlc.csv".to_string()
        };
        let _ = writeln!(
            s,
            "| parameter variants | {n}: {labels} (after the overrides; a model runs only those that change its parameters) |"
        );
    }
    let _ = writeln!(
        s,
        "| DLC | standard deviation of the axle's tire force (sum of its wheels) / static axle load from the equilibrium |"
    );
    let _ = writeln!(
        s,
        "| uncertainty (± one standard error) | {} |",
        vdyn_study::uncertainty_method(c.seeds.len(), c.batches)
    );
    let _ = writeln!(s, "| vdyn | {} |\n", c.version);
}

fn delta_table(s: &mut String, c: &StudyConfig, axle: &str, rows: &[DeltaRow]) -> Option<f64> {
    let rows: Vec<&DeltaRow> = rows.iter().filter(|r| r.axle == axle).collect();
    let cell = |road: &str, v: f64| rows.iter().find(|r| r.road == road && r.speed_kmh == v);
    let _ = writeln!(s, "### Axle {axle}: ΔDLC (%)\n");
    let _ = writeln!(s, "| speed (km/h) | {} |", c.roads.join(" | "));
    let _ = writeln!(s, "| ---: |{}", " ---: |".repeat(c.roads.len()));
    for &v in &c.speeds_kmh {
        let cells: Vec<String> = c
            .roads
            .iter()
            .map(|r| opt(cell(r, v).map(|x| x.delta_pct), 1))
            .collect();
        let _ = writeln!(s, "| {v} | {} |", cells.join(" | "));
    }
    let road_means: Vec<String> = c
        .roads
        .iter()
        .map(|r| mean_pct(rows.iter().copied().filter(|x| &x.road == r)))
        .collect();
    let _ = writeln!(s, "| **mean** | {} |", road_means.join(" | "));
    let all: Vec<f64> = rows.iter().map(|x| x.delta_pct).collect();
    let se: Vec<f64> = rows.iter().map(|x| x.delta_stderr_pct).collect();
    let avg = mean(&all);
    let _ = writeln!(
        s,
        "\nAverage over the table (axle {axle}): **{} %**. Standard error of an entry: median ± {}, largest ± {} percentage points.\n",
        opt(avg, 1),
        opt(median(&se), 2),
        opt(se.iter().copied().reduce(f64::max), 2)
    );
    avg
}

/// The models a range table shows: the ΔDLC pair (baseline, variant), or every model.
fn compared_models(c: &StudyConfig) -> Vec<&String> {
    match &c.pair {
        Some(p) => vec![&p.baseline, &p.variant],
        None => c.models.iter().collect(),
    }
}

/// The DLC ranges of `rows` per road class; `spectral`: the rows are the spectral
/// method's (lift-off a Gaussian probability, no standard error).
pub(crate) fn dlc_ranges(s: &mut String, c: &StudyConfig, rows: &[DlcRow], spectral: bool) {
    let _ = writeln!(
        s,
        "## DLC ranges per road class (axles {}, every finished speed)\n",
        c.compare_axles.join(", ")
    );
    let models = compared_models(c);
    let _ = write!(s, "| road |");
    for m in &models {
        let _ = write!(
            s,
            " `{m}` DLC | lift-off, max | rel. stderr, median | speeds |"
        );
    }
    let _ = writeln!(
        s,
        "\n| --- |{}",
        " ---: | ---: | ---: | ---: |".repeat(models.len())
    );
    for r in &c.roads {
        let _ = write!(s, "| {r} |");
        for m in &models {
            let sel: Vec<&DlcRow> = rows
                .iter()
                .filter(|x| &x.model == *m && &x.road == r && c.compare_axles.contains(&x.axle))
                .collect();
            let d: Vec<f64> = sel.iter().map(|x| x.dlc).collect();
            let lo = d.iter().copied().reduce(f64::min);
            let hi = d.iter().copied().reduce(f64::max);
            let lift = sel.iter().map(|x| x.liftoff_fraction).reduce(f64::max);
            let rel: Vec<f64> = sel.iter().map(|x| x.dlc_stderr / x.dlc).collect();
            let speeds = c
                .speeds_kmh
                .iter()
                .filter(|&&v| sel.iter().any(|x| x.speed_kmh == v))
                .count();
            let range = match (lo, hi) {
                (Some(a), Some(b)) => format!("{a:.4}–{b:.4}"),
                _ => "–".into(),
            };
            let lift = lift.map_or_else(|| "–".into(), |x| format!("{:.2} %", 100.0 * x));
            let rel = median(&rel).map_or_else(|| "–".into(), |x| format!("{:.1} %", 100.0 * x));
            let _ = write!(s, " {range} | {lift} | {rel} | {speeds} |");
        }
        let _ = writeln!(s);
    }
    if spectral {
        let _ = writeln!(
            s,
            "\nLift-off: the largest Gaussian probability that a wheel of the axle has zero \
             contact force, Φ(−F_static/σ) of the linear model. The spectral DLC is an expectation \
             over road realisations: it has no sampling error.\n"
        );
        return;
    }
    let gap = rows
        .iter()
        .map(|x| ((x.dlc_rms - x.dlc) / x.dlc).abs())
        .fold(0.0_f64, f64::max);
    let _ = writeln!(
        s,
        "\nLift-off: fraction of recorded samples in which any wheel of the axle has zero contact \
         force. rel. stderr: batch-means standard error over the DLC. The paper's RMS form of \
         Eqs. 22–23, rms(F − F_static)/F_static, differs from the reported standard deviation by \
         at most {:.3} % of the DLC here.\n",
        100.0 * gap
    );
}

/// The road-damage metrics of `rows` per road class: for each compared model and metric,
/// the range over the compared axles (an axle metric) and the finished speeds; below, every
/// metric with its unit and formula and, where a metric measured from the force history has
/// a Gaussian value (`dlc`: the DLC rows of the same study), how far the forces are from
/// Gaussian. `spectral`: the rows are the spectral method's Gaussian estimates.
pub(crate) fn damage_ranges(
    s: &mut String,
    c: &StudyConfig,
    rows: &[MetricRow],
    dlc: &[DlcRow],
    spectral: bool,
) {
    let metrics: Vec<&'static Metric> = METRICS
        .iter()
        .filter(|m| rows.iter().any(|r| r.metric.name == m.name))
        .collect();
    if metrics.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "## Road damage per road class{} (axles {}, every finished speed)\n",
        if spectral { ", Gaussian estimates" } else { "" },
        c.compare_axles.join(", ")
    );
    let models = compared_models(c);
    let _ = write!(s, "| road |");
    for m in &models {
        for x in &metrics {
            let _ = write!(s, " `{m}` {} |", x.name);
        }
    }
    let _ = writeln!(
        s,
        "\n| --- |{}",
        " ---: |".repeat(models.len() * metrics.len())
    );
    for r in &c.roads {
        let _ = write!(s, "| {r} |");
        for m in &models {
            for x in &metrics {
                let v: Vec<f64> = rows
                    .iter()
                    .filter(|row| {
                        &row.model == *m
                            && &row.road == r
                            && row.metric.name == x.name
                            && row
                                .axle
                                .as_ref()
                                .is_none_or(|a| c.compare_axles.contains(a))
                    })
                    .map(|row| row.value)
                    .collect();
                let lo = v.iter().copied().reduce(f64::min);
                let hi = v.iter().copied().reduce(f64::max);
                let range = match (lo, hi) {
                    (Some(a), Some(b)) => format!("{a:.4}–{b:.4}"),
                    _ => "–".into(),
                };
                let _ = write!(s, " {range} |");
            }
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s);
    for x in &metrics {
        let how = if spectral {
            "gaussian"
        } else {
            x.measure.name()
        };
        let _ = writeln!(
            s,
            "- `{}` (unit {}, {how}): {}.",
            x.name, x.unit, x.description
        );
    }
    if !spectral {
        non_gaussian(s, c, rows, dlc);
    }
    let _ = writeln!(s);
}

/// The largest relative difference of a metric measured from the force history from its
/// Gaussian value at the cell's DLC (where the force distribution is furthest from
/// Gaussian) over the compared axles, per metric that has a Gaussian value.
fn non_gaussian(s: &mut String, c: &StudyConfig, rows: &[MetricRow], dlc: &[DlcRow]) {
    for x in METRICS.iter().filter(|m| m.measure == Measure::Sample) {
        let Some(g) = x.gaussian else { continue };
        let worst = rows
            .iter()
            .filter(|r| {
                r.metric.name == x.name
                    && r.axle.as_ref().is_some_and(|a| c.compare_axles.contains(a))
            })
            .filter_map(|r| {
                let d = dlc.iter().find(|d| {
                    d.model == r.model
                        && d.variant == r.variant
                        && d.road == r.road
                        && d.speed_kmh == r.speed_kmh
                        && Some(&d.axle) == r.axle.as_ref()
                })?;
                Some((r.value / g(d.dlc) - 1.0, r))
            })
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
        if let Some((excess, r)) = worst {
            let _ = writeln!(
                s,
                "- `{}` against its Gaussian value at the measured DLC, axles {}: largest difference {:+.2} % (`{}`, road {}, {} km/h, axle {}); \
                 above it the forces have a heavier tail than Gaussian (lift-off, stops), below it a lighter one (a dominant sinusoid).",
                x.name,
                c.compare_axles.join(", "),
                100.0 * excess,
                r.model,
                r.road,
                Num(r.speed_kmh),
                r.axle_label()
            );
        }
    }
}

/// The ΔDLC tables of `pair` (one per compared axle) and their averages per axle; `of`
/// names the variant in the heading.
pub(crate) fn delta_section(
    s: &mut String,
    c: &StudyConfig,
    pair: &Pair,
    of: &str,
    delta: &[DeltaRow],
) {
    let _ = writeln!(
        s,
        "## ΔDLC per axle (`{}` vs `{}`{of})\n",
        pair.baseline, pair.variant
    );
    let mut avgs = Vec::new();
    for a in &c.compare_axles {
        avgs.push((a.clone(), delta_table(s, c, a, delta)));
    }
    let _ = writeln!(
        s,
        "### Averages per axle\n\n| axle | mean ΔDLC (%) |\n| --- | ---: |"
    );
    for (a, v) in &avgs {
        let _ = writeln!(s, "| {a} | {} |", opt(*v, 1));
    }
    let all: Vec<f64> = delta.iter().map(|x| x.delta_pct).collect();
    let _ = writeln!(s, "| all | {} |\n", opt(mean(&all), 1));
}

/// Every baseline of `compared` (the pair's first) against the pair's variant, side by
/// side, each with its spec's `doc`: per-axle averages and, per compared axle, every cell
/// (first variant).
fn side_by_side(s: &mut String, c: &StudyConfig, compared: &[Compared]) {
    let all: Vec<(&str, Vec<&DeltaRow>)> = compared
        .iter()
        .map(|x| {
            let first = x.rows.iter().filter(|r| r.variant == 0).collect();
            (x.pair.baseline.as_str(), first)
        })
        .collect();
    let names: Vec<String> = all.iter().map(|(m, _)| format!("`{m}`")).collect();
    let variant = compared.first().map_or("", |x| x.pair.variant.as_str());
    let _ = writeln!(
        s,
        "## ΔDLC against `{variant}`, side by side: {}\n",
        names.join(" / ")
    );
    for x in compared.iter().filter(|x| !x.doc.is_empty()) {
        let _ = writeln!(s, "- `{}`: {}", x.pair.baseline, x.doc);
    }
    let _ = writeln!(
        s,
        "\n| axle | {} |\n| --- |{}",
        names.join(" | "),
        " ---: |".repeat(all.len())
    );
    for a in &c.compare_axles {
        let cells: Vec<String> = all
            .iter()
            .map(|(_, rows)| mean_pct(rows.iter().copied().filter(|r| &r.axle == a)))
            .collect();
        let _ = writeln!(s, "| {a} | {} |", cells.join(" | "));
    }
    let _ = writeln!(s, "\nMean ΔDLC (%) over the table of each axle.\n");
    for a in &c.compare_axles {
        let _ = writeln!(s, "### Axle {a}: ΔDLC (%), {}\n", names.join(" / "));
        let _ = writeln!(s, "| speed (km/h) | {} |", c.roads.join(" | "));
        let _ = writeln!(s, "| ---: |{}", " ---: |".repeat(c.roads.len()));
        for &v in &c.speeds_kmh {
            let cells: Vec<String> = c
                .roads
                .iter()
                .map(|r| {
                    all.iter()
                        .map(|(_, rows)| {
                            opt(
                                rows.iter()
                                    .find(|x| &x.axle == a && &x.road == r && x.speed_kmh == v)
                                    .map(|x| x.delta_pct),
                                1,
                            )
                        })
                        .collect::<Vec<_>>()
                        .join(" / ")
                })
                .collect();
            let _ = writeln!(s, "| {v} | {} |", cells.join(" | "));
        }
        let _ = writeln!(s);
    }
}

/// The failures and the scenarios not computed yet, if any.
fn not_in_tables(s: &mut String, o: &Outcome) {
    if o.failures.is_empty() && o.missing.is_empty() {
        return;
    }
    let _ = writeln!(s, "## Not in the tables\n");
    if o.failures.iter().any(|f| f.out_of_range) {
        let _ = writeln!(
            s,
            "Scenarios *outside the model's range* were stopped when a coordinate passed its \
             runaway bound: the vehicle is thrown off the road (on the roughest roads at speed \
             every wheel leaves it) or a body angle leaves the small-angle kinematics. They have \
             no DLC (shown as –).\n"
        );
    }
    for f in &o.failures {
        let what = if f.out_of_range {
            "outside the model's range"
        } else {
            "failed"
        };
        let _ = writeln!(s, "- {what}: {}: {}", f.key, f.error);
    }
    for k in &o.missing {
        let _ = writeln!(s, "- not computed yet: {k}");
    }
    let _ = writeln!(s);
}

/// A change with its standard error, in percentage points.
fn pp(e: &vdyn_dlc::Estimate) -> String {
    format!("{:+.2} ± {:.2}", e.value, e.stderr)
}

/// The text of a sensitivity's `report.md`: the settings, the parameters ranked by their
/// largest effect on the ΔDLC of a compared axle, those left out, and any failures.
pub fn sensitivity_md(
    o: &Outcome,
    plan: &Plan,
    rows: &[SensitivityRow],
    decays: &[Decay],
) -> String {
    let c = &o.config;
    let mut s = String::new();
    let _ = writeln!(s, "# Sensitivity of ΔDLC to the model parameters\n");
    let (baseline, variant) = c
        .pair
        .as_ref()
        .map_or(("?", "?"), |p| (p.baseline.as_str(), p.variant.as_str()));
    let _ = writeln!(
        s,
        "Each parameter below is set to each end of its range alone, everything else nominal, and \
         the study's cells (roads {} × {} km/h) are run again on the same road realisations. \
         Shown: the change of ΔDLC (`{baseline}` vs `{variant}`, Eq. 24), in percentage points, \
         averaged over the cells, ± its standard error ({}; the average's error is the mean of \
         the cells' errors, an upper bound). `sensitivity.csv` has the DLC changes of both models \
         too. {} parameters perturbed, {} of {} scenarios finished.\n",
        c.roads.join(", "),
        list(&c.speeds_kmh),
        if c.seeds.len() >= 2 {
            "paired seed by seed"
        } else {
            "batch means of the paired batch differences"
        },
        plan.params.len(),
        o.records.len(),
        o.records.len() + o.failures.len() + o.missing.len()
    );
    settings(&mut s, o, decays);
    let _ = writeln!(s, "## Parameters ranked by effect\n");
    let mut nominal = String::new();
    for a in &c.compare_axles {
        if let Some(r) = rows.iter().find(|r| &r.axle == a) {
            let _ = write!(nominal, " axle {a} {:.1} %;", r.delta_nominal_pct);
        }
    }
    if !nominal.is_empty() {
        let _ = writeln!(
            s,
            "Nominal ΔDLC, mean over the cells:{}\n",
            nominal.trim_end_matches(';')
        );
    }
    let _ = write!(s, "| rank | parameter | source | nominal | low – high |");
    for a in &c.compare_axles {
        let _ = write!(s, " axle {a}: low end | axle {a}: high end |");
    }
    let _ = writeln!(
        s,
        "\n| ---: | --- | --- | ---: | ---: |{}",
        " ---: | ---: |".repeat(c.compare_axles.len())
    );
    let mut names: Vec<&str> = Vec::new();
    for r in rows {
        if !names.contains(&r.param.name.as_str()) {
            names.push(&r.param.name);
        }
    }
    for (rank, name) in names.iter().enumerate() {
        let mine: Vec<&SensitivityRow> = rows.iter().filter(|r| r.param.name == *name).collect();
        let Some(p) = mine.first().map(|r| &r.param) else {
            continue;
        };
        // A dimensionless parameter's unit "1" is left out.
        let unit = if p.unit == "1" { "" } else { p.unit.as_str() };
        let _ = write!(
            s,
            "| {} | `{}` | {} | {} {unit} | {} – {} |",
            rank + 1,
            p.name,
            p.source,
            vdyn_sim::Num(p.nominal),
            vdyn_sim::Num(p.low),
            vdyn_sim::Num(p.high)
        );
        for a in &c.compare_axles {
            match mine.iter().find(|r| &r.axle == a) {
                Some(r) => {
                    let _ = write!(
                        s,
                        " {} | {} |",
                        pp(&r.ends[0].delta_pct),
                        pp(&r.ends[1].delta_pct)
                    );
                }
                None => {
                    let _ = write!(s, " – | – |");
                }
            }
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s);
    if !plan.skipped.is_empty() {
        let _ = writeln!(s, "## Left out\n");
        for (name, why) in &plan.skipped {
            let _ = writeln!(s, "- `{name}`: {why}");
        }
        let _ = writeln!(s);
    }
    not_in_tables(&mut s, o);
    s
}

/// What report.md and the figures call the two models of `pair`: "leaf" and "air" for the
/// paper's pair ([`Pair::paper`]), else the models' names.
pub fn pair_labels(pair: &Pair) -> [&str; 2] {
    if *pair == Pair::paper() {
        ["leaf", "air"]
    } else {
        [pair.baseline.as_str(), pair.variant.as_str()]
    }
}

/// The first sentence of a spec's `doc`: up to the first full stop outside parentheses
/// that ends the text or is followed by a space and a capitalised word ("Ha et al. (2022)",
/// "(Eqs. A7, A10)" and "Eqs. A7" do not end one); the whole text if it has none.
pub fn first_sentence(doc: &str) -> &str {
    let doc = doc.trim();
    let mut depth = 0usize;
    for (i, ch) in doc.char_indices() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => depth = depth.saturating_sub(1),
            '.' if depth == 0 => {
                let mut rest = doc[i + 1..].chars();
                match (rest.next(), rest.next(), rest.next()) {
                    (None, _, _) => return doc,
                    (Some(' '), Some(a), Some(b)) if a.is_uppercase() && b.is_lowercase() => {
                        return &doc[..=i]
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    doc
}

/// The line of the report's list of models: `model`, its role, and the first sentence of
/// its spec's `doc` (`docs`: model name and doc) when known.
pub(crate) fn model_line(s: &mut String, role: &str, model: &str, docs: &[(&str, &str)]) {
    let doc = docs
        .iter()
        .find(|(m, _)| *m == model)
        .map(|(_, d)| first_sentence(d))
        .filter(|d| !d.is_empty());
    match doc {
        Some(d) => {
            let _ = writeln!(s, "- {role}`{model}`: {d}");
        }
        None => {
            let _ = writeln!(s, "- {role}`{model}`");
        }
    }
}

/// The report's title and opening paragraph: what was compared, by name (the paper's
/// leaf/air wording only for the paper's pair), and the models, each with the first
/// sentence of its spec's `doc`.
fn opening(s: &mut String, o: &Outcome, docs: &[(&str, &str)]) {
    let c = &o.config;
    let finished = format!(
        "{} of {} scenarios finished.",
        o.records.len(),
        o.records.len() + o.failures.len() + o.missing.len()
    );
    let dlc = "DLC is the **standard deviation** of the axle's tire force over its static load";
    match &c.pair {
        Some(pair) if *pair == Pair::paper() => {
            let _ = writeln!(s, "# Dynamic load coefficient: leaf vs air suspension\n");
            let _ = writeln!(
                s,
                "The paper's study (Ha et al. 2022, Section 5) computed by vdyn: ΔDLC = (DLC_leaf − DLC_air)/DLC_leaf · 100 \
                 (Eq. 24) of the semi-trailer axles, where {dlc}. Positive ΔDLC: the air suspension loads the road less. \
                 {finished}\n"
            );
        }
        Some(pair) => {
            let (b, v) = (&pair.baseline, &pair.variant);
            let _ = writeln!(s, "# Dynamic load coefficient: `{b}` vs `{v}`\n");
            let _ = writeln!(
                s,
                "ΔDLC = (DLC_baseline − DLC_variant)/DLC_baseline · 100 (Eq. 24 of Ha et al. 2022) of axle{} {}, \
                 the baseline being `{b}` and the variant `{v}`, where {dlc}. Positive ΔDLC: `{v}` loads the road \
                 less than `{b}`. {finished}\n",
                if c.compare_axles.len() == 1 { "" } else { "s" },
                c.compare_axles.join(", ")
            );
        }
        None => {
            let names: Vec<String> = c.models.iter().map(|m| format!("`{m}`")).collect();
            let _ = writeln!(s, "# Dynamic load coefficient of {}\n", names.join(", "));
            let _ = writeln!(s, "The DLC of every axle, where {dlc}. {finished}\n");
        }
    }
    let mut listed: Vec<&str> = Vec::new();
    if let Some(pair) = &c.pair {
        model_line(s, "baseline ", &pair.baseline, docs);
        model_line(s, "variant ", &pair.variant, docs);
        listed.extend([pair.baseline.as_str(), pair.variant.as_str()]);
    }
    for m in c.models.iter().filter(|m| !listed.contains(&m.as_str())) {
        model_line(s, "", m, docs);
    }
    let _ = writeln!(s);
}

/// The text of `report.md`: the compared models by name, each with the first sentence of
/// its spec's `doc` (`docs`: model name and doc), the settings, the ΔDLC tables, the DLC
/// ranges and what is not in the tables.
pub fn report_md(
    o: &Outcome,
    dlc: &[DlcRow],
    delta: &[DeltaRow],
    metrics: &[MetricRow],
    also: &[Compared],
    decays: &[Decay],
    docs: &[(&str, &str)],
) -> String {
    let c = &o.config;
    let mut s = String::new();
    opening(&mut s, o, docs);
    settings(&mut s, o, decays);
    if let Some(pair) = &c.pair {
        for k in 0..o.variants.len() {
            let rows: Vec<DeltaRow> = delta.iter().filter(|r| r.variant == k).cloned().collect();
            let of = if o.variants.varied() {
                format!(", variant `{}`", o.variants.label(k))
            } else {
                String::new()
            };
            delta_section(&mut s, c, pair, &of, &rows);
        }
        if !also.is_empty() {
            side_by_side(&mut s, c, also);
        }
    } else {
        let _ = writeln!(s, "No ΔDLC: the study compares no pair of models.\n");
    }
    if o.variants.varied() {
        let _ = writeln!(
            s,
            "The DLC ranges below are those of the first variant, `{}`; `dlc.csv` has every variant.\n",
            o.variants.label(0)
        );
    }
    let first: Vec<DlcRow> = dlc.iter().filter(|r| r.variant == 0).cloned().collect();
    dlc_ranges(&mut s, c, &first, false);
    let first_metrics: Vec<MetricRow> =
        metrics.iter().filter(|r| r.variant == 0).cloned().collect();
    damage_ranges(&mut s, c, &first_metrics, &first, false);
    let refined: Vec<_> = o
        .records
        .iter()
        .filter_map(|r| r.refined.as_ref().map(|n| (&r.key, n)))
        .collect();
    if !refined.is_empty() {
        let _ = writeln!(s, "## Recomputed with a finer step\n");
        for (k, note) in refined {
            let _ = writeln!(s, "- {k}: {note}");
        }
        let _ = writeln!(s);
    }
    not_in_tables(&mut s, o);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_sentence_of_a_doc_skips_abbreviations_and_parentheses() {
        assert_eq!(
            first_sentence(
                "Six-axle tractor semi-trailer of Ha et al. (Actuators 2022) as printed: \
                 dampers moved by the equalizers (Eqs. A7, A10). Constant forward speed."
            ),
            "Six-axle tractor semi-trailer of Ha et al. (Actuators 2022) as printed: \
             dampers moved by the equalizers (Eqs. A7, A10)."
        );
        assert_eq!(
            first_sentence("A fourth axle 1.31 m behind the sixth. Same load."),
            "A fourth axle 1.31 m behind the sixth."
        );
        assert_eq!(
            first_sentence("Dampers between frame and axle, not at the seats of Eqs. A7 and A10."),
            "Dampers between frame and axle, not at the seats of Eqs. A7 and A10."
        );
        assert_eq!(first_sentence("No full stop"), "No full stop");
        assert_eq!(first_sentence(" One. "), "One.");
        assert_eq!(first_sentence(""), "");
    }

    #[test]
    fn only_the_paper_s_pair_is_called_leaf_and_air() {
        assert_eq!(pair_labels(&Pair::paper()), ["leaf", "air"]);
        let own = Pair {
            baseline: "tractor_semitrailer_air".into(),
            variant: "tractor_semitrailer_air_4axle".into(),
        };
        assert_eq!(
            pair_labels(&own),
            ["tractor_semitrailer_air", "tractor_semitrailer_air_4axle"]
        );
        let swapped = Pair {
            baseline: Pair::paper().variant,
            variant: Pair::paper().baseline,
        };
        assert_eq!(pair_labels(&swapped), [AIR, LEAF]);
    }

    const LEAF: &str = vdyn_study::LEAF_MODEL;
    const AIR: &str = vdyn_study::AIR_MODEL;
}
