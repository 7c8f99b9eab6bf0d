//! Fig. 12: DLC against speed, one panel per road class, every compared axle (a colour
//! each) of every compared model (a shade, line style and marker each; the paper's pair:
//! leaf solid with discs, air dashed with triangles), with ±1 standard-error bars. A
//! series is drawn as lines only between speeds next to each other in the study: a missing
//! speed leaves a gap. In a one-speed study the series stand side by side around the speed,
//! so that equal values do not hide each other.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vdyn_report::Tables;
use vdyn_study::engine::Outcome;

use super::{
    axle_color, compared_models, compared_text, dash, draw_marker, legend_height, legend_width,
    model_label, shade, title_height, titled, with_legend, DrawResult, Figure, LegendEntry, Shape,
    Swatch, Ticked, FONT,
};

/// Most speed ticks (a study with more speeds has a tick at every k-th).
const MAX_SPEED_TICKS: usize = 12;

/// Panel size, px.
const PANEL: (u32, u32) = (480, 400);

/// Panels per row.
const COLUMNS: usize = 3;

/// How much darker (> 0) or lighter (< 0) each compared model's shade of its axle colour is.
const SHADES: [f64; 4] = [0.0, 0.45, -0.4, 0.7];

/// In a one-speed study, the spacing of the series side by side, as a fraction of the
/// x axis (so that equal DLCs do not hide each other's markers).
const ONE_SPEED_SPACING: f64 = 0.035;

/// One series: the (speed, DLC, stderr) points of one model and axle on one road.
struct Series {
    /// Drawn this far (km/h) right of its speeds: 0 but in a one-speed study.
    offset: f64,
    color: RGBColor,
    dash: Option<(u32, u32)>,
    shape: Shape,
    points: Vec<(f64, f64, f64)>,
}

/// The figure's data.
pub struct DlcVsSpeed {
    title: String,
    roads: Vec<String>,
    /// The study's speeds, ascending.
    speeds: Vec<f64>,
    speed_range: (f64, f64),
    panels: Vec<Vec<Series>>,
    legend: Vec<LegendEntry>,
}

impl DlcVsSpeed {
    /// Collect the DLC rows (first variant) of the compared axles and models.
    pub fn new(o: &Outcome, t: &Tables) -> Self {
        let c = &o.config;
        let models = compared_models(o);
        let mut speeds = c.speeds_kmh.clone();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        let (lo, hi) = (
            speeds.first().copied().unwrap_or(0.0),
            speeds.last().copied().unwrap_or(0.0),
        );
        let pad = if hi > lo { (hi - lo) * 0.06 } else { 10.0 };
        let n = (c.compare_axles.len() * models.len()) as f64;
        let offset = |k: usize| {
            if speeds.len() == 1 {
                (k as f64 - 0.5 * (n - 1.0)) * ONE_SPEED_SPACING * 2.0 * pad
            } else {
                0.0
            }
        };
        let style = |ai: usize, mi: usize| {
            (
                shade(axle_color(ai), SHADES[mi % SHADES.len()]),
                dash(mi),
                Shape::nth(mi),
            )
        };
        let mut legend = Vec::new();
        for (ai, axle) in c.compare_axles.iter().enumerate() {
            for (mi, m) in models.iter().enumerate() {
                let (color, dash, shape) = style(ai, mi);
                legend.push(LegendEntry {
                    label: format!("axle {axle}, {}", model_label(c, m)),
                    color,
                    swatch: Swatch::Line {
                        dash,
                        width: 2,
                        marker: Some(shape),
                    },
                });
            }
        }
        let panels = c
            .roads
            .iter()
            .map(|road| {
                let mut series = Vec::new();
                for (ai, axle) in c.compare_axles.iter().enumerate() {
                    for (mi, m) in models.iter().enumerate() {
                        let mut points: Vec<(f64, f64, f64)> = t
                            .dlc
                            .iter()
                            .filter(|r| {
                                r.variant == 0
                                    && &r.model == m
                                    && &r.road == road
                                    && &r.axle == axle
                            })
                            .map(|r| (r.speed_kmh, r.dlc, r.dlc_stderr))
                            .collect();
                        points.sort_by(|a, b| a.0.total_cmp(&b.0));
                        let (color, dash, shape) = style(ai, mi);
                        series.push(Series {
                            offset: offset(ai * models.len() + mi),
                            color,
                            dash,
                            shape,
                            points,
                        });
                    }
                }
                series
            })
            .collect();
        DlcVsSpeed {
            title: format!(
                "Dynamic load coefficient DLC = std(F)/F_static against speed, ±1 standard error: {}",
                compared_text(o)
            ),
            roads: c.roads.clone(),
            speeds,
            speed_range: (lo - pad, hi + pad),
            panels,
            legend,
        }
    }

    /// The runs of `points` (ascending speeds) whose speeds are next to each other in the
    /// study: the pieces a line may join.
    fn runs(&self, points: &[(f64, f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let index = |v: f64| self.speeds.iter().position(|&s| s == v);
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut last: Option<usize> = None;
        for &(v, y, _) in points {
            let i = index(v);
            match (runs.last_mut(), last, i) {
                (Some(run), Some(l), Some(i)) if i == l + 1 => run.push((v, y)),
                _ => runs.push(vec![(v, y)]),
            }
            last = i;
        }
        runs
    }

    fn grid(&self) -> (usize, usize) {
        let n = self.roads.len().max(1);
        (n.div_ceil(COLUMNS), n.min(COLUMNS))
    }
}

impl Figure for DlcVsSpeed {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        let w = PANEL.0 * cols as u32 + legend_width(&self.legend);
        let h = (PANEL.1 * rows as u32).max(legend_height(self.legend.len()));
        (w, h + title_height(&self.title, w))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let plots = with_legend(&body, &self.legend)?;
        let (rows, cols) = self.grid();
        let plots = plots.split_vertically(PANEL.1 * rows as u32).0;
        let areas = plots.split_evenly((rows, cols));
        // Ticks at the study's speeds (every k-th of many).
        let every = self.speeds.len().div_ceil(MAX_SPEED_TICKS);
        let ticks: Vec<f64> = self.speeds.iter().copied().step_by(every).collect();
        for (area, (road, series)) in areas.iter().zip(self.roads.iter().zip(&self.panels)) {
            let ymax = series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1 + p.2))
                .fold(0.0_f64, f64::max)
                .max(1e-3)
                * 1.12;
            let x = Ticked::new(self.speed_range.0..self.speed_range.1, ticks.clone());
            let mut chart = ChartBuilder::on(area)
                .caption(format!("ISO 8608 road {road}"), (FONT, 20))
                .margin(12)
                .x_label_area_size(42)
                .y_label_area_size(62)
                .build_cartesian_2d(x, 0.0..ymax)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| format!("{v}"))
                .x_desc("speed (km/h)")
                .y_desc("DLC")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(WHITE.mix(0.0))
                .draw()?;
            if series.iter().all(|s| s.points.is_empty()) {
                let mid = (0.5 * (self.speed_range.0 + self.speed_range.1), 0.5 * ymax);
                let centred = Pos::new(HPos::Center, VPos::Center);
                chart.draw_series(std::iter::once(Text::new(
                    "no finished scenario",
                    mid,
                    (FONT, 16).into_font().color(&BLACK).pos(centred),
                )))?;
            }
            for s in series {
                let style = s.color.stroke_width(2);
                let runs = self.runs(&s.points).into_iter().filter(|r| r.len() > 1);
                for run in runs {
                    let run: Vec<(f64, f64)> =
                        run.iter().map(|&(x, y)| (x + s.offset, y)).collect();
                    match s.dash {
                        None => chart.draw_series(LineSeries::new(run, style))?,
                        Some((on, off)) => {
                            chart.draw_series(DashedLineSeries::new(run, on, off, style))?
                        }
                    };
                }
                // ±1 standard error bars.
                chart.draw_series(s.points.iter().map(|&(x, y, e)| {
                    let x = x + s.offset;
                    PathElement::new(vec![(x, y - e), (x, y + e)], s.color.stroke_width(1))
                }))?;
                for &(x, y, _) in &s.points {
                    let at = chart.backend_coord(&(x + s.offset, y));
                    draw_marker(root, at, s.shape, s.color)?;
                }
            }
        }
        Ok(())
    }
}
