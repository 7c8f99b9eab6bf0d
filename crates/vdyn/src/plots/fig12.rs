//! Fig. 12: DLC against speed, one panel per road class, leaf (solid, circles) and air
//! (dashed, triangles) for every compared axle, with ±1 standard-error bars.

use plotters::coord::Shift;
use plotters::prelude::*;
use vdyn_study::engine::Outcome;
use vdyn_study::Tables;

use super::{axle_color, compared_models, model_label, titled, DrawResult, Figure, FONT};

/// One line: (speed, DLC, stderr) points of one model and axle.
struct Series {
    label: String,
    axle_index: usize,
    model_index: usize,
    points: Vec<(f64, f64, f64)>,
}

/// The figure's data.
pub struct DlcVsSpeed {
    roads: Vec<String>,
    speed_range: (f64, f64),
    panels: Vec<Vec<Series>>,
}

impl DlcVsSpeed {
    /// Collect the DLC rows of the compared axles and models.
    pub fn new(o: &Outcome, t: &Tables) -> Self {
        let c = &o.config;
        let models = compared_models(o);
        let (lo, hi) = c
            .speeds_kmh
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let pad = ((hi - lo) * 0.05).max(2.0);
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
                        series.push(Series {
                            label: format!("axle {axle} {}", model_label(o, m)),
                            axle_index: ai,
                            model_index: mi,
                            points,
                        });
                    }
                }
                series
            })
            .collect();
        DlcVsSpeed {
            roads: c.roads.clone(),
            speed_range: (lo - pad, hi + pad),
            panels,
        }
    }
}

impl Figure for DlcVsSpeed {
    fn size(&self) -> (u32, u32) {
        let cols = self.roads.len().clamp(1, 3) as u32;
        let rows = self.roads.len().div_ceil(3).max(1) as u32;
        (520 * cols, 420 * rows + 50)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(
            root,
            "Dynamic load coefficient against speed (std(F)/F_static, ±1 standard error)",
        )?;
        let cols = self.roads.len().clamp(1, 3);
        let rows = self.roads.len().div_ceil(3).max(1);
        let areas = body.split_evenly((rows, cols));
        for (k, (area, road)) in areas.iter().zip(&self.roads).enumerate() {
            let series = &self.panels[k];
            let ymax = series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1 + p.2))
                .fold(0.0_f64, f64::max)
                .max(1e-3)
                * 1.12;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("ISO 8608 road {road}"), (FONT, 20))
                .margin(12)
                .x_label_area_size(42)
                .y_label_area_size(62)
                .build_cartesian_2d(self.speed_range.0..self.speed_range.1, 0.0..ymax)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| format!("{v:.0}"))
                .x_desc("speed (km/h)")
                .y_desc("DLC")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(WHITE.mix(0.0))
                .draw()?;
            for s in series {
                let color = axle_color(s.axle_index);
                let style = color.stroke_width(2);
                let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0, p.1)).collect();
                let legend_style = style;
                let dashed = s.model_index % 2 == 1;
                let anno = if dashed {
                    chart.draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))?
                } else {
                    chart.draw_series(LineSeries::new(pts.clone(), style))?
                };
                if k == 0 {
                    let gap = if dashed { (8, 13) } else { (11, 11) };
                    anno.label(s.label.clone()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (gap.0, 0)], legend_style)
                            + PathElement::new(vec![(gap.1, 0), (22, 0)], legend_style)
                    });
                }
                if dashed {
                    chart.draw_series(
                        pts.iter()
                            .map(|&p| TriangleMarker::new(p, 5, color.filled())),
                    )?;
                } else {
                    chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
                }
                // ±1 standard error bars.
                chart.draw_series(s.points.iter().map(|&(x, y, e)| {
                    PathElement::new(vec![(x, y - e), (x, y + e)], color.stroke_width(1))
                }))?;
            }
            if k == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperLeft)
                    .label_font((FONT, 14))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK.mix(0.5))
                    .draw()?;
            }
        }
        Ok(())
    }
}
