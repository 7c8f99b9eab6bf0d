//! The study's figures through `plotters`, each as SVG and PNG:
//! - `fig11_axle_forces`: dynamic tire force `F − F_static` of the compared axles, leaf
//!   against air, on the first road class at the lowest speed (paper Fig. 11: road A,
//!   20 km/h), a 10 s window after the transient;
//! - `fig12_dlc_vs_speed`: DLC against speed, one panel per road class, every compared
//!   axle, leaf and air, with ±1 standard-error bars (paper Fig. 12);
//! - `fig13_delta_dlc_map`: ΔDLC as a speed × road heat map per axle (the paper's Tables
//!   4–6 as Fig. 13).
//!
//! - `tornado_delta_dlc` (of `vdyn sensitivity`): the change of ΔDLC per compared axle with
//!   each parameter at either end of its range, ranked.
//!
//! A study with parameter variants draws its first variant.
//!
//! PNG text is drawn with DejaVu Sans, embedded in the binary (`assets/`, Bitstream Vera
//! licence) and registered as "sans-serif".

mod fig11;
mod fig12;
mod fig13;
mod tornado;

use std::path::PathBuf;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use vdyn_study::engine::Outcome;
use vdyn_study::{Catalog, Pair, SensitivityRow, StudyDir, Tables};

use crate::error::CliError;

/// Result of drawing onto a backend.
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Font family used for every text.
pub const FONT: &str = "sans-serif";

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

/// Clear the figure to white, write `text` as its title, and return the area below it.
pub fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(50);
    title.draw_text(text, &(FONT, 22).into_text_style(&title), (20, 14))?;
    Ok(body)
}

/// Line colour of the `i`-th compared axle.
pub fn axle_color(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

/// Short label of a model: "leaf"/"air" for the paper's pair, else the name.
pub fn model_label(o: &Outcome, model: &str) -> String {
    let paper = Pair::paper();
    match &o.config.pair {
        Some(p) if *p == paper && model == paper.baseline => "leaf".into(),
        Some(p) if *p == paper && model == paper.variant => "air".into(),
        _ => model.into(),
    }
}

/// The models the figures compare: the ΔDLC pair, or the study's models.
pub fn compared_models(o: &Outcome) -> Vec<String> {
    match &o.config.pair {
        Some(p) => vec![p.baseline.clone(), p.variant.clone()],
        None => o.config.models.clone(),
    }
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
    if !t.delta.is_empty() {
        files.extend(render(
            &fig13::DeltaMap::new(o, t),
            dir,
            "fig13_delta_dlc_map",
        )?);
    }
    if let Some(fig) = fig11::AxleForces::compute(catalog, o)? {
        files.extend(render(&fig, dir, "fig11_axle_forces")?);
    }
    Ok(files)
}

/// Draw the tornado chart of a sensitivity's ranked `rows` into its directory.
pub fn sensitivity_plots(
    dir: &StudyDir,
    o: &Outcome,
    rows: &[SensitivityRow],
) -> Result<Vec<PathBuf>, CliError> {
    match tornado::Tornado::new(rows, &o.config.compare_axles) {
        Some(fig) => render(&fig, dir, "tornado_delta_dlc"),
        None => Ok(Vec::new()),
    }
}
