//! The study's figures through `plotters`, each as SVG and PNG:
//! - `fig11_axle_forces`: dynamic tire force `F − F_static` of the compared axles of the
//!   compared models on the first road and lowest speed every one of them finished (paper
//!   Fig. 11: road A, 20 km/h): the first 2 s after the transient (`fig11::WINDOW_S`), and
//!   its power spectral density over 60 s (`fig11::PSD_S`, at most one road period);
//! - `fig12_dlc_vs_speed`: DLC against speed, one panel per road class, every compared
//!   axle of every compared model, with ±1 standard-error bars (paper Fig. 12);
//! - `fig13_delta_dlc_map`: ΔDLC as a speed × road map per axle (the paper's Tables
//!   4–6 as Fig. 13);
//! - `fig14_axle_transfer` and `fig15_axle_force_psd` (`--method spectral|both`): the
//!   linearised models' tyre force per unit road height of each compared axle, log–log
//!   with the modes marked, and one axle's force PSD on road C (`spectra`).
//!
//! - `tornado_delta_dlc` (of `vdyn sensitivity`): the change of ΔDLC per compared axle with
//!   each parameter at either end of its range, ranked, with ±1 standard-error bars.
//!
//! Titles and legends name the compared models (the paper's pair as "leaf" and "air",
//! `vdyn_report::report::pair_labels`); legends sit in a column right of the plots, never
//! over data. Any study shape is drawn: one cell, one speed, one road, many models, and
//! missing scenarios (failed, outside the model's range, not computed yet) as gaps: no line
//! is drawn across a missing speed. A study with parameter variants draws its first
//! variant.
//!
//! PNG text is drawn with DejaVu Sans, embedded in the binary (`assets/`, Bitstream Vera
//! licence) and registered as "sans-serif".

mod fig11;
mod fig12;
mod fig13;
mod spectra;
mod tornado;

use std::path::PathBuf;
use std::sync::Once;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vdyn_report::{report::pair_labels, Tables};
use vdyn_study::{
    engine::Outcome, Catalog, SensitivityRow, SpectralOutcome, StudyConfig, StudyDir,
};

use crate::error::CliError;

/// Result of drawing onto a backend.
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Font family used for every text.
pub const FONT: &str = "sans-serif";

/// Font size of titles, px.
const TITLE_SIZE: u32 = 22;

/// Height of one title line, px.
const TITLE_LINE: u32 = 28;

static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Register the embedded font (once per process).
fn register_font() -> Result<(), CliError> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        if plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_err() {
            result = Err(CliError::Plot {
                path: PathBuf::from("assets/DejaVuSans.ttf"),
                message: "the embedded font is invalid".into(),
            });
        }
    });
    result
}

/// A figure that can be drawn on any backend.
pub trait Figure {
    /// Pixel size.
    fn size(&self) -> (u32, u32);
    /// Draw onto `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Draw `fig` to `base.svg` and `base.png` in the study directory, each replaced
/// atomically (drawn to a temporary file, flushed, renamed).
pub fn render(fig: &impl Figure, dir: &StudyDir, base: &str) -> Result<Vec<PathBuf>, CliError> {
    register_font()?;
    let drawn = |e: Box<dyn std::error::Error>| std::io::Error::other(e.to_string());
    let svg = dir.write_with(&format!("{base}.svg"), |tmp| {
        let root = SVGBackend::new(tmp, fig.size()).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(drawn)
    })?;
    let png = dir.write_with(&format!("{base}.png"), |tmp| {
        let root = BitMapBackend::new(tmp, fig.size()).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(drawn)
    })?;
    Ok(vec![svg, png])
}

/// Width of `text` in `size` px type of the embedded font, px.
fn text_width(text: &str, size: u32) -> u32 {
    // 0.6 em per character if the font cannot lay it out (it is registered before any
    // figure is sized).
    (FONT, size)
        .into_font()
        .box_size(text)
        .map_or(size * 3 / 5 * text.chars().count() as u32, |(w, _)| w)
}

/// `text` broken at spaces into lines at most `width` px wide in `size` px type (a word
/// longer than the width gets a line of its own).
fn wrap(text: &str, size: u32, width: u32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let longer = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if line.is_empty() || text_width(&longer, size) <= width {
            line = longer;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        }
    }
    lines.push(line);
    lines
}

/// The title lines of a figure `width` px wide.
fn title_lines(text: &str, width: u32) -> Vec<String> {
    wrap(text, TITLE_SIZE, width.saturating_sub(40))
}

/// Height of the title `text` at the top of a figure `width` px wide, px.
pub fn title_height(text: &str, width: u32) -> u32 {
    22 + TITLE_LINE * title_lines(text, width).len() as u32
}

/// Clear the figure to white, write `text` as its title (wrapped to the figure's width,
/// [`title_height`]), and return the area below it.
pub fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let width = root.dim_in_pixel().0;
    let (title, body) = root.split_vertically(title_height(text, width));
    let style = (FONT, TITLE_SIZE).into_text_style(&title);
    for (i, line) in title_lines(text, width).iter().enumerate() {
        title.draw_text(line, &style, (20, 14 + (TITLE_LINE as i32) * i as i32))?;
    }
    Ok(body)
}

/// The figures' line colours, in order (blue, red, green, purple, orange, cyan).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Line colour of the `i`-th compared axle.
pub fn axle_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// `c` mixed with black (`t` > 0) or white (`t` < 0) by the fraction `|t|`.
pub fn shade(c: RGBColor, t: f64) -> RGBColor {
    let to = if t >= 0.0 { 0.0 } else { 255.0 };
    let t = t.abs().min(1.0);
    let mix = |a: u8| (f64::from(a) + (to - f64::from(a)) * t).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// Line colour of the `i`-th model: the palette with red first (the paper's pair: leaf
/// red, air blue).
pub fn model_color(i: usize) -> RGBColor {
    let k = i % PALETTE.len();
    PALETTE[match k {
        0 => 1,
        1 => 0,
        k => k,
    }]
}

/// Short label of a model of the study `c`: "leaf"/"air" for the paper's pair, else the
/// name.
pub fn model_label(c: &StudyConfig, model: &str) -> String {
    if let Some(p) = &c.pair {
        let [b, v] = pair_labels(p);
        if model == p.baseline {
            return b.into();
        }
        if model == p.variant {
            return v.into();
        }
    }
    model.into()
}

/// A model's legend text: "label: name", or the name alone when it is its label
/// ([`model_label`]).
pub fn model_legend(c: &StudyConfig, model: &str) -> String {
    let label = model_label(c, model);
    if label == model {
        label
    } else {
        format!("{label}: {model}")
    }
}

/// The models the figures compare: the ΔDLC pair, or the study's models.
pub fn compared_models(o: &Outcome) -> Vec<String> {
    match &o.config.pair {
        Some(p) => vec![p.baseline.clone(), p.variant.clone()],
        None => o.config.models.clone(),
    }
}

/// What a title says was compared: "leaf vs air" for the paper's pair, "`A` vs `B`" for
/// another pair, else the models' names.
pub fn compared_text(o: &Outcome) -> String {
    match &o.config.pair {
        Some(p) => {
            let [b, v] = pair_labels(p);
            format!("{b} vs {v}")
        }
        None => o.config.models.join(", "),
    }
}

/// A linear f64 axis with ticks at given values (the study's speeds, the centres of cells).
pub struct Ticked {
    range: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    /// The axis over `range` with ticks at `ticks`.
    pub fn new(range: std::ops::Range<f64>, ticks: Vec<f64>) -> Self {
        Ticked {
            range: range.into(),
            ticks,
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.range()
    }
}

/// The shape of a series' markers (all filled, so that a marker is never drawn as a line).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A disc.
    Circle,
    /// A triangle pointing up.
    Triangle,
    /// A square.
    Square,
    /// A diamond.
    Diamond,
    /// A triangle pointing down.
    TriangleDown,
}

impl Shape {
    /// The `i`-th shape, cycling.
    pub fn nth(i: usize) -> Self {
        const S: [Shape; 5] = [
            Shape::Circle,
            Shape::Triangle,
            Shape::Square,
            Shape::Diamond,
            Shape::TriangleDown,
        ];
        S[i % S.len()]
    }
}

/// Draw a filled marker of `shape` and `color` centred at the pixel `at` of `area`.
pub fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    shape: Shape,
    color: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let style = color.filled();
    let vertices: &[(i32, i32)] = match shape {
        Shape::Circle => return Ok(area.draw(&Circle::new(at, 4, style))?),
        Shape::Triangle => &[(0, -6), (5, 3), (-5, 3)],
        Shape::Square => &[(-4, -4), (4, -4), (4, 4), (-4, 4)],
        Shape::Diamond => &[(0, -5), (5, 0), (0, 5), (-5, 0)],
        Shape::TriangleDown => &[(0, 6), (5, -3), (-5, -3)],
    };
    let points: Vec<(i32, i32)> = vertices
        .iter()
        .map(|&(dx, dy)| (at.0 + dx, at.1 + dy))
        .collect();
    Ok(area.draw(&Polygon::new(points, style))?)
}

/// Dash and gap lengths of the `i`-th line style, px (`None`: solid), cycling.
pub fn dash(i: usize) -> Option<(u32, u32)> {
    const D: [Option<(u32, u32)>; 5] = [
        None,
        Some((8, 5)),
        Some((2, 4)),
        Some((14, 5)),
        Some((4, 8)),
    ];
    D[i % D.len()]
}

/// How a legend entry shows its series.
#[derive(Clone, Copy, Debug)]
pub enum Swatch {
    /// A line, solid or dashed (dash and gap, px), with an optional marker on it.
    Line {
        /// Dash and gap lengths, px; `None`: solid.
        dash: Option<(u32, u32)>,
        /// Stroke width, px.
        width: u32,
        /// The marker.
        marker: Option<Shape>,
    },
    /// A filled block (a bar, drawn at 85 % opacity like the bars).
    Block,
    /// A horizontal ±1 standard-error bar with end caps.
    ErrorBar,
}

/// One entry of a legend.
#[derive(Clone, Debug)]
pub struct LegendEntry {
    /// Its text.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
    /// How it shows the series.
    pub swatch: Swatch,
}

/// Font size of legend labels, px.
const LEGEND_FONT: u32 = 14;
/// Height of a legend row, px.
const LEGEND_ROW: u32 = 24;
/// Width of a legend swatch, px.
const LEGEND_SWATCH: i32 = 34;
/// Space left of the swatches and between swatch and label, px.
const LEGEND_PAD: i32 = 12;

/// Width of a legend column holding `entries`, px.
pub fn legend_width(entries: &[LegendEntry]) -> u32 {
    let text = entries
        .iter()
        .map(|e| text_width(&e.label, LEGEND_FONT))
        .max()
        .unwrap_or(0);
    text + (LEGEND_SWATCH + 3 * LEGEND_PAD) as u32
}

/// Height of a legend of `n` entries, px.
pub fn legend_height(n: usize) -> u32 {
    30 + LEGEND_ROW * n as u32
}

/// Draw `entries` as a column from the top of `area`, which lies outside every plot.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let label = (FONT, LEGEND_FONT)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let (x0, x1) = (LEGEND_PAD, LEGEND_PAD + LEGEND_SWATCH);
    let mid = (x0 + x1) / 2;
    for (k, e) in entries.iter().enumerate() {
        let y = 30 + (LEGEND_ROW as i32) * k as i32;
        match e.swatch {
            Swatch::Line {
                dash,
                width,
                marker: m,
            } => {
                let style = e.color.stroke_width(width);
                match dash {
                    None => area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?,
                    Some((on, off)) => {
                        let mut x = x0;
                        while x < x1 {
                            let end = (x + on as i32).min(x1);
                            area.draw(&PathElement::new(vec![(x, y), (end, y)], style))?;
                            x = end + off as i32;
                        }
                    }
                }
                if let Some(shape) = m {
                    draw_marker(area, (mid, y), shape, e.color)?;
                }
            }
            Swatch::Block => {
                area.draw(&Rectangle::new(
                    [(x0, y - 7), (x1, y + 7)],
                    e.color.mix(0.85).filled(),
                ))?;
            }
            Swatch::ErrorBar => {
                let style = e.color.stroke_width(1);
                area.draw(&PathElement::new(vec![(x0 + 4, y), (x1 - 4, y)], style))?;
                for x in [x0 + 4, x1 - 4] {
                    area.draw(&PathElement::new(vec![(x, y - 4), (x, y + 4)], style))?;
                }
            }
        }
        area.draw(&Text::new(
            e.label.clone(),
            (x1 + LEGEND_PAD, y),
            label.clone(),
        ))?;
    }
    Ok(())
}

/// Split `area` into the plots' part and a legend column of `entries` on its right, and
/// draw the legend.
pub fn with_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let w = area.dim_in_pixel().0;
    let (plots, legend) = area.split_horizontally(w.saturating_sub(legend_width(entries)));
    draw_legend(&legend, entries)?;
    Ok(plots)
}

/// Draw every figure of a finished study into its directory.
pub fn study_plots(
    catalog: &Catalog,
    dir: &StudyDir,
    o: &Outcome,
    t: &Tables,
) -> Result<Vec<PathBuf>, CliError> {
    let mut files = Vec::new();
    if !t.dlc.is_empty() {
        files.extend(render(
            &fig12::DlcVsSpeed::new(o, t),
            dir,
            "fig12_dlc_vs_speed",
        )?);
    }
    if let Some(fig) = fig13::DeltaMap::new(o, t) {
        files.extend(render(&fig, dir, "fig13_delta_dlc_map")?);
    }
    if let Some(fig) = fig11::AxleForces::compute(catalog, o)? {
        files.extend(render(&fig, dir, "fig11_axle_forces")?);
    }
    Ok(files)
}

/// Draw the spectral method's figures of the study `c` (`spectra`: `fig14_axle_transfer`,
/// `fig15_axle_force_psd`) into its directory.
pub fn spectral_plots(
    catalog: &Catalog,
    dir: &StudyDir,
    c: &StudyConfig,
    sp: &SpectralOutcome,
) -> Result<Vec<PathBuf>, CliError> {
    let Some(s) = spectra::Spectra::compute(catalog, c, sp)? else {
        return Ok(Vec::new());
    };
    let mut files = render(&s.transfer(), dir, "fig14_axle_transfer")?;
    if let Some(fig) = s.force_psd() {
        files.extend(render(&fig, dir, "fig15_axle_force_psd")?);
    }
    Ok(files)
}

/// Draw the tornado chart of a sensitivity's ranked `rows` into its directory.
pub fn sensitivity_plots(
    dir: &StudyDir,
    o: &Outcome,
    rows: &[SensitivityRow],
) -> Result<Vec<PathBuf>, CliError> {
    match tornado::Tornado::new(rows, &o.config.compare_axles, &compared_text(o)) {
        Some(fig) => render(&fig, dir, "tornado_delta_dlc"),
        None => Ok(Vec::new()),
    }
}
