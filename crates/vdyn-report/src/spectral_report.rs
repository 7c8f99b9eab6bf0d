//! `report.md` sections of the spectral method: its settings, ΔDLC and DLC tables, the
//! statistical linearisation, the Gaussian lift-off flags, and (`--method both`) the
//! per-cell comparison with the time-domain study.

use std::fmt::Write as _;

use vdyn_spectral::{LIFTOFF_FLAG, STOP_CONTACT_FLAG};

use vdyn_study::{DeltaRow, DlcRow, MetricRow, SpectralOutcome, StudyConfig, Variants};

use crate::report::{damage_ranges, delta_section, dlc_ranges, model_line, opt};

/// A time-domain DLC agrees with the spectral one when they differ by at most the larger of
/// this many standard errors of the time-domain value…
pub const AGREE_STDERRS: f64 = 2.0;
/// …and this share of it.
pub const AGREE_RELATIVE: f64 = 0.02;

/// Whether a time-domain DLC `time` (standard error `stderr`) agrees with `spectral`.
pub fn agrees(time: f64, stderr: f64, spectral: f64) -> bool {
    (time - spectral).abs() <= (AGREE_STDERRS * stderr).max(AGREE_RELATIVE * time)
}

/// The text of `report.md` of a study by the spectral method alone.
pub fn spectral_md(
    c: &StudyConfig,
    variants: &Variants,
    sp: &SpectralOutcome,
    docs: &[(&str, &str)],
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Dynamic load coefficient by the spectral method\n");
    let _ = writeln!(
        s,
        "DLC is the standard deviation of the axle's tire force over its static load, here from each model \
         linearised at its static equilibrium and integrated against the ISO 8608 road PSD (no simulation). \
         {} cells.\n",
        sp.cells.len()
    );
    for m in &c.models {
        model_line(&mut s, "", m, docs);
    }
    let _ = writeln!(s);
    spectral_sections(&mut s, c, variants, sp);
    s
}

/// The spectral method's sections: method, ΔDLC tables, DLC ranges, the road-damage
/// metrics' Gaussian estimates, statistical linearisation and lift-off flags.
pub fn spectral_sections(
    s: &mut String,
    c: &StudyConfig,
    variants: &Variants,
    sp: &SpectralOutcome,
) {
    let nodes: Vec<usize> = sp.cells.iter().map(|x| x.cell.nodes).collect();
    let _ = writeln!(s, "## Spectral method\n");
    let _ = writeln!(
        s,
        "Per model, speed and road: the transfer from every road channel (delayed by its offset behind the \
         front axle; the tracks as the time-domain roads have them) to every axle's tire force, `|H|²·Gd(n)` \
         integrated over the band of the generated road's sinusoids ({} to {} cycles/m) by Simpson's rule on \
         {}–{} nodes. Laws not smooth at the equilibrium (the air columns' orifice damping `K·|ẇ|^β`) are \
         statistically linearised: their slope is the expectation over the Gaussian response, iterated with \
         the response's rms to a fixed point (relative change below {}). Tire lift-off and travel stops stay \
         linear. Computed in {:.3} s.\n",
        c.n_min,
        c.n_max,
        nodes.iter().min().copied().unwrap_or(0),
        nodes.iter().max().copied().unwrap_or(0),
        vdyn_spectral::FIXED_POINT_TOL,
        sp.seconds
    );
    if let Some(pair) = &c.pair {
        for k in 0..variants.len() {
            let rows: Vec<DeltaRow> = sp
                .delta
                .iter()
                .filter(|r| r.variant == k)
                .cloned()
                .collect();
            let of = if variants.varied() {
                format!(", spectral, variant `{}`", variants.label(k))
            } else {
                ", spectral".to_string()
            };
            delta_section(s, c, pair, &of, &rows);
        }
    }
    let first: Vec<DlcRow> = sp.dlc.iter().filter(|r| r.variant == 0).cloned().collect();
    dlc_ranges(s, c, &first, true);
    let metrics: Vec<MetricRow> = sp
        .metrics
        .iter()
        .filter(|r| r.variant == 0)
        .cloned()
        .collect();
    damage_ranges(s, c, &metrics, &first, true);
    linearisation(s, c, sp);
    liftoff(s, sp);
    stop_contact(s, sp);
}

fn linearisation(s: &mut String, c: &StudyConfig, sp: &SpectralOutcome) {
    let _ = writeln!(s, "## Statistical linearisation\n");
    for m in &c.models {
        let cells: Vec<_> = sp.cells.iter().filter(|x| &x.model == m).collect();
        let Some(first) = cells.first() else { continue };
        if first.cell.equivalents.is_empty() {
            let _ = writeln!(
                s,
                "- `{m}`: smooth at its equilibrium (tangent linearisation)."
            );
            continue;
        }
        let it: Vec<usize> = cells.iter().map(|x| x.cell.iterations).collect();
        let ratio: Vec<f64> = cells
            .iter()
            .flat_map(|x| x.cell.equivalents.iter())
            .map(|e| e.self_slope / e.tangent_self_slope)
            .collect();
        let rms: Vec<f64> = cells
            .iter()
            .flat_map(|x| x.cell.equivalents.iter())
            .map(|e| e.rms)
            .collect();
        let names: Vec<String> = first
            .cell
            .equivalents
            .iter()
            .map(|e| format!("`{}`", e.state))
            .collect();
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let _ = writeln!(
            s,
            "- `{m}`: {} statistically linearised ({}); rms {:.3}–{:.3}; equivalent self-damping \
             {:.2}–{:.2} × the tangent's; {}–{} iterations.",
            names.len(),
            names.join(", "),
            lo(&rms),
            hi(&rms),
            lo(&ratio),
            hi(&ratio),
            it.iter().min().copied().unwrap_or(0),
            it.iter().max().copied().unwrap_or(0)
        );
    }
    let _ = writeln!(s);
}

/// A section of the axle cells whose Gaussian probability of something exceeds a flag.
struct Flag<'a> {
    /// What (the section is "Gaussian {what} above {flag} %").
    what: &'a str,
    /// The sentence when no cell is flagged.
    clear: String,
    /// What a flagged cell means (after "N axle cells: ").
    means: &'a str,
    /// The probability of a row.
    value: fn(&DlcRow) -> f64,
    /// The flag.
    flag: f64,
}

fn liftoff(s: &mut String, sp: &SpectralOutcome) {
    flagged(
        s,
        sp,
        &Flag {
            what: "lift-off",
            clear: format!(
                "No cell: the linear model's tire forces stay positive with probability above {} % everywhere.",
                100.0 * (1.0 - LIFTOFF_FLAG)
            ),
            means: "there the linear answer's assumption (every tire in contact) fails often enough that \
                    the time-domain study, which lets tires lift off, can differ.",
            value: |r| r.liftoff_fraction,
            flag: LIFTOFF_FLAG,
        },
    );
}

fn stop_contact(s: &mut String, sp: &SpectralOutcome) {
    flagged(
        s,
        sp,
        &Flag {
            what: "stop contact",
            clear: format!(
                "No cell: every travel stop that moves with an axle stays clear of its stops with probability above {} % everywhere.",
                100.0 * (1.0 - STOP_CONTACT_FLAG)
            ),
            means: "there a travel stop that moves with the axle is reached often enough that the \
                    time-domain study, whose stops are stiffer than the linear model, can differ.",
            value: |r| r.stop_contact.unwrap_or(0.0),
            flag: STOP_CONTACT_FLAG,
        },
    );
    // Stops on no axle (an equalizer's rocker): the largest probability of any cell.
    let worst = sp
        .cells
        .iter()
        .flat_map(|c| c.cell.stops.iter().map(move |st| (c, st)))
        .filter(|(_, st)| st.axles.is_empty())
        .max_by(|a, b| a.1.contact_probability.total_cmp(&b.1.contact_probability));
    if let Some((c, st)) = worst {
        let _ = writeln!(
            s,
            "Stops that move with no axle: the largest contact probability is {:.2e} (`{}` of `{}`, road {}, {} km/h).\n",
            st.contact_probability, st.element, c.model, c.road, c.speed_kmh
        );
    }
}

fn flagged(s: &mut String, sp: &SpectralOutcome, f: &Flag<'_>) {
    let flagged: Vec<&DlcRow> = sp.dlc.iter().filter(|r| (f.value)(r) > f.flag).collect();
    let _ = writeln!(s, "## Gaussian {} above {} %\n", f.what, 100.0 * f.flag);
    if flagged.is_empty() {
        let _ = writeln!(s, "{}\n", f.clear);
        return;
    }
    let _ = writeln!(s, "{} axle cells: {}\n", flagged.len(), f.means);
    let _ = writeln!(
        s,
        "| model | road | speeds (km/h) | axles | largest probability |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | ---: |");
    let mut groups: Vec<(&str, &str)> = flagged
        .iter()
        .map(|r| (r.model.as_str(), r.road.as_str()))
        .collect();
    groups.dedup();
    for (m, road) in groups {
        let sel: Vec<&&DlcRow> = flagged
            .iter()
            .filter(|r| r.model == m && r.road == road)
            .collect();
        let mut speeds: Vec<f64> = sel.iter().map(|r| r.speed_kmh).collect();
        speeds.dedup();
        let mut axles: Vec<&str> = sel.iter().map(|r| r.axle.as_str()).collect();
        axles.sort_unstable();
        axles.dedup();
        let worst = sel.iter().map(|r| (f.value)(r)).fold(0.0, f64::max);
        let speeds: Vec<String> = speeds.iter().map(f64::to_string).collect();
        let _ = writeln!(
            s,
            "| `{m}` | {road} | {} | {} | {:.1} % |",
            speeds.join(", "),
            axles.join(", "),
            100.0 * worst
        );
    }
    let _ = writeln!(s);
}

/// The per-cell comparison of the time-domain rows `time` with the spectral ones: a
/// summary per model (cells within [`AGREE_STDERRS`] standard errors or [`AGREE_RELATIVE`],
/// the worst cells on roads A–C and overall) and every cell.
pub fn comparison_md(s: &mut String, c: &StudyConfig, time: &[DlcRow], sp: &SpectralOutcome) {
    let pairs: Vec<(&DlcRow, &DlcRow)> = time
        .iter()
        .filter_map(|t| {
            sp.dlc
                .iter()
                .find(|x| {
                    x.model == t.model
                        && x.variant == t.variant
                        && x.road == t.road
                        && x.speed_kmh == t.speed_kmh
                        && x.axle == t.axle
                })
                .map(|x| (t, x))
        })
        .collect();
    let _ = writeln!(s, "## Time domain against spectral\n");
    let _ = writeln!(
        s,
        "A cell agrees when the DLCs differ by at most {AGREE_STDERRS} time-domain standard errors or {} % of the \
         time-domain DLC, whichever is larger. Per model, the worst cell is the one farthest outside (or \
         closest to) that bound.\n",
        100.0 * AGREE_RELATIVE
    );
    let _ = writeln!(
        s,
        "| model | cells | agree | worst on roads A–C | worst overall |"
    );
    let _ = writeln!(s, "| --- | ---: | ---: | --- | --- |");
    let score = |(t, x): &(&DlcRow, &DlcRow)| {
        (t.dlc - x.dlc).abs() / (AGREE_STDERRS * t.dlc_stderr).max(AGREE_RELATIVE * t.dlc)
    };
    let describe = |p: Option<&(&DlcRow, &DlcRow)>| {
        p.map_or_else(
            || "–".to_string(),
            |(t, x)| {
                format!(
                    "{} at {} km/h, axle {}: {:.4} ± {:.4} against {:.4} ({:+.1} %)",
                    t.road,
                    t.speed_kmh,
                    t.axle,
                    t.dlc,
                    t.dlc_stderr,
                    x.dlc,
                    100.0 * (x.dlc / t.dlc - 1.0)
                )
            },
        )
    };
    for m in &c.models {
        let mine: Vec<&(&DlcRow, &DlcRow)> = pairs.iter().filter(|(t, _)| &t.model == m).collect();
        let ok = mine
            .iter()
            .filter(|p| agrees(p.0.dlc, p.0.dlc_stderr, p.1.dlc))
            .count();
        let worst = |roads: &[&str]| {
            mine.iter()
                .copied()
                .filter(|(t, _)| roads.is_empty() || roads.contains(&t.road.as_str()))
                .max_by(|a, b| score(a).total_cmp(&score(b)))
        };
        let _ = writeln!(
            s,
            "| `{m}` | {} | {ok} | {} | {} |",
            mine.len(),
            describe(worst(&["A", "B", "C"])),
            describe(worst(&[]))
        );
    }
    let _ = writeln!(s, "\n### Every cell\n");
    let _ = writeln!(
        s,
        "| model | road | speed (km/h) | axle | DLC time | ± stderr | DLC spectral | spectral/time − 1 | lift-off time | lift-off Gaussian | agree |"
    );
    let _ = writeln!(
        s,
        "| --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |"
    );
    for (t, x) in &pairs {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {:.4} | {:.4} | {:.4} | {:+.2} % | {:.2} % | {} % | {} |",
            t.model,
            t.road,
            t.speed_kmh,
            t.axle,
            t.dlc,
            t.dlc_stderr,
            x.dlc,
            100.0 * (x.dlc / t.dlc - 1.0),
            100.0 * t.liftoff_fraction,
            opt(Some(100.0 * x.liftoff_fraction), 2),
            if agrees(t.dlc, t.dlc_stderr, x.dlc) {
                "yes"
            } else {
                "no"
            }
        );
    }
    let _ = writeln!(s);
}
