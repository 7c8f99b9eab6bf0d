//! Every figure for every study shape, checked from its SVG: a one-cell study of the
//! user's own pair (the 6-axle against the 7-axle air semi-trailer), a one-speed study, a
//! partial one (road F, where the vehicle leaves the model's range at speed), four models
//! without a pair, the default study's shape (roads A–F × 9 speeds, on short roads), and a
//! sensitivity's tornado. Checked: the figure names the compared models; every expected
//! series is there with one marker per finished scenario; no line segment spans a missing
//! speed, and every pair of neighbouring finished speeds is joined; the legend lies beside
//! the plots with no data in it; speed ticks are the study's speeds, once each; every ΔDLC
//! cell is drawn with its value or "–"; the force history has 2 s of samples and a PSD; the
//! tornado has a ±1 standard-error bar at the end of every bar.

mod common;
#[path = "common/svg.rs"]
mod svg;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use common::{scratch, stderr, vdyn};
use svg::{texts, Element};

/// Road and record settings that keep every scenario short (200 m, 5 s transient).
const SHORT: [&str; 7] = [
    "--length",
    "200",
    "--transient",
    "5",
    "--no-progress",
    "--threads",
    "2",
];

const LEAF: &str = "tractor_semitrailer_leaf";
const AIR: &str = "tractor_semitrailer_air";
const AIR7: &str = "tractor_semitrailer_air_4axle";

/// What a study compares and over what.
struct Shape<'a> {
    /// The compared models and what the figures call them.
    models: Vec<(&'a str, &'a str)>,
    roads: Vec<&'a str>,
    speeds: Vec<f64>,
    axles: Vec<&'a str>,
}

/// Run `vdyn command` into a scratch directory `name` with `args` and [`SHORT`]; it must
/// finish (exit 0, or 3 when a scenario failed) and write its tables.
fn run(command: &str, name: &str, args: &[&str]) -> PathBuf {
    let out = scratch(name).join("s");
    let mut all = vec![command, "--out", out.to_str().unwrap()];
    all.extend(args);
    all.extend(SHORT);
    let o = vdyn(&all);
    assert!(
        matches!(o.status.code(), Some(0 | 3)),
        "vdyn {all:?}: {}",
        stderr(&o)
    );
    out
}

/// A CSV file as rows of named fields.
fn csv(path: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

/// The figure's title: its lines at the top, joined. Each line fits the figure's width.
fn title(all: &[Element], width: f64) -> String {
    let lines: Vec<&Element> = all
        .iter()
        .filter(|e| e.name == "text" && e.attr("x") == "20" && e.num("y") < 120.0)
        .collect();
    assert!(!lines.is_empty(), "a title");
    for l in &lines {
        // DejaVu Sans averages more than 0.4 em per character.
        let size = l.num("font-size") * 1.24;
        assert!(
            20.0 + 0.4 * size * l.text.chars().count() as f64 <= width,
            "title line `{}` is wider than the figure ({width} px)",
            l.text
        );
    }
    lines
        .iter()
        .map(|l| l.text.as_str())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The legend entry `label`: its colour (of its swatch left of the text), the left edge of
/// the legend column and the entry's row.
fn legend(all: &[Element], label: &str) -> (String, f64, f64) {
    let t = texts(all, label);
    assert_eq!(t.len(), 1, "legend entry `{label}` once");
    let (lx, ly) = t[0].centre();
    let swatch: Vec<&Element> = all
        .iter()
        .filter(|e| e.name == "polyline" || (e.name == "rect" && e.num("width") > 20.0))
        .filter(|e| {
            let (x, y) = e.middle();
            (y - ly).abs() <= 1.0 && x < lx && x > lx - 60.0
        })
        .collect();
    assert!(!swatch.is_empty(), "a swatch left of `{label}`");
    let left = swatch
        .iter()
        .map(|e| e.left())
        .fold(f64::INFINITY, f64::min);
    (swatch[0].color().to_string(), left, ly)
}

/// Filled markers (discs, polygons, small squares) of colour `color`.
fn markers<'a>(all: &'a [Element], color: &str) -> Vec<&'a Element> {
    all.iter()
        .filter(|e| match e.name.as_str() {
            "circle" | "polygon" => true,
            "rect" => e.num("width") <= 10.0 && e.num("height") <= 10.0,
            _ => false,
        })
        .filter(|e| e.color() == color)
        .collect()
}

/// The panel (index into `captions`) that the point `p` lies in: the nearest caption in
/// the lowest row of captions above it.
fn panel(captions: &[(f64, f64)], p: (f64, f64)) -> usize {
    let row = captions
        .iter()
        .map(|c| c.1)
        .filter(|&y| y <= p.1 + 1.0)
        .fold(f64::NEG_INFINITY, f64::max);
    (0..captions.len())
        .filter(|&i| (captions[i].1 - row).abs() < 2.0)
        .min_by(|&a, &b| {
            (captions[a].0 - p.0)
                .abs()
                .total_cmp(&(captions[b].0 - p.0).abs())
        })
        .unwrap_or_else(|| panic!("{p:?} lies under no panel caption"))
}

/// Check `fig12_dlc_vs_speed.svg` of the study `s` in `dir` against its `dlc.csv`.
fn fig12(dir: &Path, s: &Shape) {
    let (all, width) = svg::read(&dir.join("fig12_dlc_vs_speed.svg"));
    let dlc = csv(&dir.join("dlc.csv"));
    let head = title(&all, width);
    for (_, label) in &s.models {
        assert!(
            head.contains(label),
            "fig12's title `{head}` names `{label}`"
        );
    }
    let captions: Vec<(f64, f64)> = s
        .roads
        .iter()
        .map(|r| {
            let t = texts(&all, &format!("ISO 8608 road {r}"));
            assert_eq!(t.len(), 1, "one panel for road {r}");
            t[0].centre()
        })
        .collect();
    // Speed ticks: the study's speeds, once each per panel.
    let mut ticks: Vec<Vec<String>> = vec![Vec::new(); captions.len()];
    for t in all.iter().filter(|e| {
        e.name == "text" && e.attr("text-anchor") == "middle" && e.text.parse::<f64>().is_ok()
    }) {
        ticks[panel(&captions, t.centre())].push(t.text.clone());
    }
    let mut want: Vec<String> = s.speeds.iter().map(|v| format!("{v}")).collect();
    want.sort();
    for (k, mut got) in ticks.into_iter().enumerate() {
        got.sort();
        assert_eq!(got, want, "speed ticks of road {}", s.roads[k]);
    }
    let mut colors = Vec::new();
    for axle in &s.axles {
        for (model, label) in &s.models {
            let (color, left, row) = legend(&all, &format!("axle {axle}, {label}"));
            assert!(!colors.contains(&color), "a colour of its own: {color}");
            colors.push(color.clone());
            // In the legend column: only the swatch's own marker.
            let own: Vec<&Element> = markers(&all, &color)
                .into_iter()
                .filter(|m| m.centre().0 >= left)
                .collect();
            assert_eq!(
                own.len(),
                1,
                "axle {axle} {label}: data in the legend column"
            );
            assert!((own[0].centre().1 - row).abs() <= 1.0);
            for (k, road) in s.roads.iter().enumerate() {
                let mut present: Vec<f64> = dlc
                    .iter()
                    .filter(|r| r["model"] == *model && r["road"] == *road && r["axle"] == *axle)
                    .map(|r| r["speed_kmh"].parse().unwrap())
                    .collect();
                present.sort_by(f64::total_cmp);
                let what = format!("road {road}, axle {axle}, {label}");
                let mut xs: Vec<f64> = markers(&all, &color)
                    .into_iter()
                    .map(Element::centre)
                    .filter(|&p| p.0 < left && panel(&captions, p) == k)
                    .map(|p| p.0)
                    .collect();
                xs.sort_by(f64::total_cmp);
                assert_eq!(
                    xs.len(),
                    present.len(),
                    "{what}: one marker per finished speed"
                );
                let next = |a: f64, b: f64| {
                    let i = s.speeds.iter().position(|&v| v == a).unwrap();
                    s.speeds.get(i + 1) == Some(&b)
                };
                let segments: Vec<((f64, f64), (f64, f64))> = all
                    .iter()
                    .filter(|e| e.name == "polyline" && e.color() == color)
                    .map(Element::points)
                    .filter(|p| p[0].0 < left && panel(&captions, p[0]) == k)
                    .flat_map(|p| p.windows(2).map(|w| (w[0], w[1])).collect::<Vec<_>>())
                    .collect();
                let mut joined = vec![false; xs.len().saturating_sub(1)];
                for (a, b) in segments {
                    let (lo, hi) = (a.0.min(b.0), a.0.max(b.0));
                    if hi - lo < 0.5 {
                        assert!(
                            xs.iter().any(|x| (x - lo).abs() <= 1.0),
                            "{what}: a vertical line at x = {lo} is at no finished speed"
                        );
                        continue;
                    }
                    let k = (0..joined.len()).find(|&i| {
                        xs[i] - 1.0 <= lo
                            && hi <= xs[i + 1] + 1.0
                            && next(present[i], present[i + 1])
                    });
                    match k {
                        Some(i) => joined[i] = true,
                        None => panic!(
                            "{what}: a line segment {a:?}–{b:?} spans a missing speed (finished: {present:?} at x {xs:?})"
                        ),
                    }
                }
                for (i, j) in joined.iter().enumerate() {
                    if next(present[i], present[i + 1]) {
                        assert!(
                            *j,
                            "{what}: no line between {} and {} km/h",
                            present[i],
                            present[i + 1]
                        );
                    }
                }
            }
        }
    }
}

/// Check `fig13_delta_dlc_map.svg` of the study `s` in `dir` against its
/// `delta_dlc.csv`: every cell of every axle, with its value or "–".
fn fig13(dir: &Path, s: &Shape) {
    let (all, width) = svg::read(&dir.join("fig13_delta_dlc_map.svg"));
    let delta = csv(&dir.join("delta_dlc.csv"));
    let (baseline, variant) = (s.models[0].0, s.models[1].0);
    for r in &delta {
        assert_eq!(
            (r["baseline_model"].as_str(), r["variant_model"].as_str()),
            (baseline, variant),
            "delta_dlc.csv names the pair"
        );
    }
    let head = title(&all, width);
    if s.models[0].1 == "leaf" {
        assert!(head.contains("(DLC_leaf − DLC_air)/DLC_leaf"), "{head}");
    } else {
        assert!(
            head.contains(&format!("baseline {baseline}, variant {variant}")),
            "{head}"
        );
    }
    let mut want = Vec::new();
    for axle in &s.axles {
        assert_eq!(
            texts(&all, &format!("axle {axle}")).len(),
            1,
            "a panel for axle {axle}"
        );
        for road in &s.roads {
            for v in &s.speeds {
                let row = delta.iter().find(|r| {
                    r["axle"] == *axle
                        && r["road"] == *road
                        && r["speed_kmh"].parse::<f64>() == Ok(*v)
                });
                want.push(row.map_or_else(
                    || "–".to_string(),
                    |r| format!("{:.1}", r["delta_dlc_pct"].parse::<f64>().unwrap()),
                ));
            }
        }
    }
    if want.iter().any(|w| w == "–") {
        assert!(head.contains("grey –: no result"), "{head}");
    }
    let mut got: Vec<String> = all
        .iter()
        .filter(|e| {
            e.name == "text" && e.attr("text-anchor") == "middle" && e.attr("dy") == "0.5ex"
        })
        .map(|e| e.text.clone())
        .collect();
    got.sort();
    want.sort();
    assert_eq!(got, want, "the ΔDLC cells");
}

/// Check `fig11_axle_forces.svg` of the study `s` in `dir`: per compared model and axle a
/// 2 s force history (2000 samples of 1 ms) and a PSD.
fn fig11(dir: &Path, s: &Shape) {
    let (all, width) = svg::read(&dir.join("fig11_axle_forces.svg"));
    let head = title(&all, width);
    assert!(head.contains("the first 2 s after the transient"), "{head}");
    for (model, label) in &s.models {
        let entry = if model == label {
            model.to_string()
        } else {
            format!("{label}: {model}")
        };
        let (color, left, _) = legend(&all, &entry);
        let lines: Vec<usize> = all
            .iter()
            .filter(|e| e.name == "polyline" && e.color() == color)
            .map(Element::points)
            .filter(|p| p[0].0 < left)
            .map(|p| p.len())
            .collect();
        let history = lines.iter().filter(|&&n| n == 2000).count();
        assert_eq!(
            history,
            s.axles.len(),
            "{label}: a 2 s history per axle: {lines:?}"
        );
        let psd: Vec<usize> = lines
            .iter()
            .copied()
            .filter(|&n| n > 20 && n < 2000)
            .collect();
        assert_eq!(
            psd.len(),
            s.axles.len(),
            "{label}: a PSD per axle: {lines:?}"
        );
        assert!(psd.iter().all(|&n| n == psd[0]), "{psd:?}");
    }
}

#[test]
fn one_cell_of_an_own_pair_names_the_models_everywhere() {
    let dir = run(
        "study",
        "one-cell",
        &[
            "--models",
            &format!("{AIR},{AIR7}"),
            "--baseline",
            AIR,
            "--variant",
            AIR7,
            "--roads",
            "C",
            "--speeds",
            "60",
        ],
    );
    let s = Shape {
        models: vec![(AIR, AIR), (AIR7, AIR7)],
        roads: vec!["C"],
        speeds: vec![60.0],
        axles: vec!["4", "5", "6"],
    };
    fig12(&dir, &s);
    fig13(&dir, &s);
    fig11(&dir, &s);
    let delta = std::fs::read_to_string(dir.join("delta_dlc.csv")).unwrap();
    assert!(
        delta.starts_with(
            "axle,road,speed_kmh,baseline_model,variant_model,dlc_baseline,dlc_variant,"
        ),
        "{delta}"
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.starts_with(&format!(
            "# Dynamic load coefficient: `{AIR}` vs `{AIR7}`\n"
        )),
        "{report}"
    );
    assert!(
        report.contains(&format!(
            "Positive ΔDLC: `{AIR7}` loads the road less than `{AIR}`"
        )),
        "{report}"
    );
    assert!(
        report.contains(&format!("- baseline `{AIR}`: Six-axle tractor semi-trailer of Ha et al. (Actuators 2022): tractor on leaf springs with a walking-beam tandem, semi-trailer on GENSYS air springs (one internal air-mass coordinate each).\n")),
        "the baseline with the first sentence of its doc: {report}"
    );
    assert!(
        report.contains(&format!("- variant `{AIR7}`: Variant of tractor_semitrailer_air with a fourth semi-trailer axle")),
        "{report}"
    );
    for wrong in ["DLC_leaf", "leaf vs air", "air suspension"] {
        assert!(!report.contains(wrong), "`{wrong}` in {report}");
    }
}

#[test]
fn one_speed_has_one_tick_per_panel_and_its_points_beside_the_legend() {
    let dir = run(
        "study",
        "one-speed",
        &["--roads", "A,C,E", "--speeds", "80"],
    );
    let s = Shape {
        models: vec![(LEAF, "leaf"), (AIR, "air")],
        roads: vec!["A", "C", "E"],
        speeds: vec![80.0],
        axles: vec!["4", "5", "6"],
    };
    fig12(&dir, &s);
    fig13(&dir, &s);
    fig11(&dir, &s);
}

#[test]
fn a_partial_study_leaves_gaps_not_lines_across_them() {
    let speeds = "20,30,40,50,60,70,80,90,100";
    // Road seed 5 on 200 m: the air vehicle leaves the model's range on road F at 40 and
    // 90 km/h, and finishes at the speeds either side.
    let dir = run(
        "study",
        "partial",
        &["--roads", "D,F", "--speeds", speeds, "--seed", "5"],
    );
    let dlc = csv(&dir.join("dlc.csv"));
    let done = |v: &str| {
        dlc.iter()
            .any(|r| r["model"] == AIR && r["road"] == "F" && r["speed_kmh"] == v)
    };
    let inner = speeds.split(',').collect::<Vec<_>>();
    assert!(
        inner
            .windows(3)
            .any(|w| done(w[0]) && !done(w[1]) && done(w[2])),
        "a speed missing between two finished ones (choose another --seed if the models changed)"
    );
    let s = Shape {
        models: vec![(LEAF, "leaf"), (AIR, "air")],
        roads: vec!["D", "F"],
        speeds: speeds.split(',').map(|v| v.parse().unwrap()).collect(),
        axles: vec!["4", "5", "6"],
    };
    fig12(&dir, &s);
    fig13(&dir, &s);
    fig11(&dir, &s);
}

#[test]
fn many_models_without_a_pair_each_get_a_series() {
    // Not both of the paper's vehicles: no pair.
    let models = [
        "tractor_semitrailer_leaf_frame_dampers",
        "tractor_semitrailer_leaf_4axle",
        AIR,
        AIR7,
    ];
    let dir = run(
        "study",
        "many",
        &[
            "--models",
            &models.join(","),
            "--roads",
            "C",
            "--speeds",
            "40,80",
        ],
    );
    let s = Shape {
        models: models.iter().map(|m| (*m, *m)).collect(),
        roads: vec!["C"],
        speeds: vec![40.0, 80.0],
        axles: vec!["4", "5", "6"],
    };
    fig12(&dir, &s);
    fig11(&dir, &s);
    assert!(
        !dir.join("fig13_delta_dlc_map.svg").exists(),
        "no pair, no ΔDLC map"
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.starts_with(
            "# Dynamic load coefficient of `tractor_semitrailer_leaf_frame_dampers`, "
        ),
        "{report}"
    );
    // Each model with the first sentence of its spec's doc, "Eqs. A7" not ending it.
    assert!(
        report.contains("\n- `tractor_semitrailer_leaf_frame_dampers`: Variant of tractor_semitrailer_leaf with the semi-trailer's dampers between frame and axle, not at the equalized spring seats of Eqs. A7 and A10.\n"),
        "{report}"
    );
}

#[test]
fn the_default_study_s_shape() {
    let dir = run("study", "default", &[]);
    let s = Shape {
        models: vec![(LEAF, "leaf"), (AIR, "air")],
        roads: vec!["A", "B", "C", "D", "E", "F"],
        speeds: (2..=10).map(|v| f64::from(v) * 10.0).collect(),
        axles: vec!["4", "5", "6"],
    };
    fig12(&dir, &s);
    fig13(&dir, &s);
    fig11(&dir, &s);
}

#[test]
fn the_tornado_has_a_standard_error_bar_at_the_end_of_every_bar() {
    let dir = run(
        "sensitivity",
        "tornado",
        &[
            "--only",
            "--param",
            "c_pivot",
            "--param",
            "c_tyre=1500,3000",
            "--roads",
            "C",
            "--speeds",
            "60",
        ],
    );
    let (all, width) = svg::read(&dir.join("tornado_delta_dlc.svg"));
    let head = title(&all, width);
    assert!(head.contains("leaf vs air"), "{head}");
    let left = [
        "low end of the range",
        "high end of the range",
        "±1 standard error",
    ]
    .map(|l| legend(&all, l).1)
    .into_iter()
    .fold(f64::INFINITY, f64::min);
    let rows = csv(&dir.join("sensitivity.csv"));
    let bars: Vec<&Element> = all
        .iter()
        .filter(|e| {
            e.name == "rect" && matches!(e.color(), "#1F77B4" | "#D62728") && e.num("x") < left
        })
        .collect();
    assert_eq!(
        bars.len(),
        2 * rows.len(),
        "a low and a high bar per parameter and axle"
    );
    let errors: Vec<Vec<(f64, f64)>> = all
        .iter()
        .filter(|e| e.name == "polyline" && e.color() == "#282828")
        .map(Element::points)
        .filter(|p| p.len() == 2 && p[0].1 == p[1].1 && p[0].0 < left)
        .collect();
    let with_error = rows
        .iter()
        .flat_map(|r| {
            ["low", "high"].map(|e| {
                r[&format!("delta_dlc_change_{e}_stderr_pct")]
                    .parse::<f64>()
                    .unwrap()
            })
        })
        .filter(|&e| e > 0.0)
        .count();
    assert!(with_error > 0);
    assert_eq!(
        errors.len(),
        with_error,
        "an error bar per bar with a standard error"
    );
    for p in &errors {
        let (xc, y) = (0.5 * (p[0].0 + p[1].0), p[0].1);
        assert!(
            bars.iter().any(|b| {
                let (x0, w, y0, h) = (b.num("x"), b.num("width"), b.num("y"), b.num("height"));
                y0 <= y && y <= y0 + h && ((xc - x0).abs() <= 1.5 || (xc - x0 - w).abs() <= 1.5)
            }),
            "the error bar {p:?} is centred on the end of a bar"
        );
    }
}

/// The spectral figures of `dir`: `|H(f)|` with a panel per axle of `axles`, every model of
/// `models` (name, label) in the legend and drawn left of it with its modes ticked along the
/// top of every panel; the force PSD of the first axle on `road`; both at `speed` km/h, with
/// their axis labels and units, and as PNG.
fn spectral_figures(dir: &Path, models: &[(&str, &str)], axles: &[&str], road: &str, speed: f64) {
    for base in ["fig14_axle_transfer", "fig15_axle_force_psd"] {
        let png = std::fs::read(dir.join(format!("{base}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{base}.png is a PNG");
        let svg = std::fs::read_to_string(dir.join(format!("{base}.svg"))).unwrap();
        assert!(
            svg.trim_start().starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{base}.svg is one <svg> element"
        );
    }
    let (all, width) = svg::read(&dir.join("fig14_axle_transfer.svg"));
    let head = title(&all, width);
    assert!(head.contains(&format!("at {speed} km/h")), "{head}");
    assert!(head.contains("ticks along the top"), "{head}");
    assert_eq!(texts(&all, "frequency (Hz)").len(), axles.len());
    assert_eq!(texts(&all, "|H| (N/m)").len(), axles.len());
    let captions: Vec<(f64, f64)> = axles
        .iter()
        .map(|a| {
            let t = texts(&all, &format!("axle {a}"));
            assert_eq!(t.len(), 1, "the caption of axle {a}");
            t[0].centre()
        })
        .collect();
    for (model, label) in models {
        let (color, left, _) = legend(&all, &format!("{label}: {model}"));
        let drawn: Vec<Vec<(f64, f64)>> = all
            .iter()
            .filter(|e| e.name == "polyline" && e.color() == color)
            .map(Element::points)
            .filter(|p| p[0].0 < left)
            .collect();
        // Mode ticks: vertical strokes 9 px long; the curve: every other stroke.
        let (ticks, curve): (Vec<_>, Vec<_>) = drawn
            .iter()
            .partition(|p| p.len() == 2 && p[0].0 == p[1].0 && (p[1].1 - p[0].1 - 9.0).abs() < 0.5);
        for (k, axle) in axles.iter().enumerate() {
            let ticked = ticks.iter().filter(|p| panel(&captions, p[0]) == k).count();
            assert!(
                ticked > 0,
                "{label}: modes ticked in the panel of axle {axle}"
            );
            let points: usize = curve
                .iter()
                .filter(|p| panel(&captions, p[0]) == k)
                .map(|p| p.len())
                .sum();
            assert!(
                points > 200,
                "{label}: a curve of |H| of axle {axle} ({points} points)"
            );
        }
    }
    let (all, width) = svg::read(&dir.join("fig15_axle_force_psd.svg"));
    let head = title(&all, width);
    assert!(
        head.contains(&format!(
            "axle {} tyre force on ISO 8608 road {road} at {speed} km/h",
            axles[0]
        )),
        "{head}"
    );
    assert_eq!(texts(&all, "frequency (Hz)").len(), 1);
    assert_eq!(texts(&all, "PSD (N²/Hz)").len(), 1);
    for (model, label) in models {
        legend(&all, &format!("{label}: {model}"));
    }
}

#[test]
fn the_spectral_figures_show_every_model_at_road_c_and_60_km_h_or_the_middle_speed() {
    let pair = [(LEAF, "leaf"), (AIR, "air")];
    let axles = ["4", "5", "6"];
    let both = run(
        "study",
        "spectral-both",
        &["--method", "both", "--roads", "C", "--speeds", "60"],
    );
    spectral_figures(&both, &pair, &axles, "C", 60.0);
    // Neither road C nor 60 km/h: the first road and the middle speed.
    let spectral = run(
        "study",
        "spectral-only",
        &[
            "--method",
            "spectral",
            "--roads",
            "A,B",
            "--speeds",
            "20,50,100",
            "--axles",
            "5,6",
        ],
    );
    spectral_figures(&spectral, &pair, &["5", "6"], "A", 50.0);
    let none = run(
        "study",
        "spectral-no-plots",
        &[
            "--method",
            "spectral",
            "--roads",
            "C",
            "--speeds",
            "60",
            "--no-plots",
        ],
    );
    assert!(none.join("dlc.csv").exists());
    for base in ["fig14_axle_transfer", "fig15_axle_force_psd"] {
        for ext in ["svg", "png"] {
            assert!(
                !none.join(format!("{base}.{ext}")).exists(),
                "--no-plots: no {base}.{ext}"
            );
        }
    }
}
