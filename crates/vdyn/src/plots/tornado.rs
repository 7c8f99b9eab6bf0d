//! The tornado chart of a sensitivity: for each compared axle, the change of ΔDLC when each
//! parameter is set to the low end (blue) and the high end (red) of its range, each bar
//! with its ±1 standard error (of the sensitivity rows, as in `sensitivity.csv` and
//! report.md); parameters ranked by their largest effect, the largest on top.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vdyn_study::SensitivityRow;

use super::{
    legend_height, legend_width, title_height, titled, with_legend, DrawResult, Figure,
    LegendEntry, Swatch, FONT,
};

/// Most parameters the chart shows (`sensitivity.csv` and report.md have all).
pub const MAX_BARS: usize = 20;

/// Width of the parameter labels' column, px.
const LABEL_WIDTH: u32 = 300;

/// Width of an axle's panel, px.
const PANEL_WIDTH: u32 = 380;

/// Colour of the low-end bars.
const LOW: RGBColor = RGBColor(31, 119, 180);
/// Colour of the high-end bars.
const HIGH: RGBColor = RGBColor(214, 39, 40);
/// Colour of the standard-error bars.
const ERROR: RGBColor = RGBColor(40, 40, 40);

/// One parameter's bars on one axle: the change at the low and at the high end, each with
/// its standard error, percentage points.
type Bars = [(f64, f64); 2];

/// The figure's data.
pub struct Tornado {
    title: String,
    /// Parameter labels, ranked (largest effect first).
    labels: Vec<String>,
    /// Per compared axle: its name and, per label, its bars (`None`: not computed).
    axles: Vec<(String, Vec<Option<Bars>>)>,
    /// The x range, percentage points.
    span: f64,
    legend: Vec<LegendEntry>,
}

impl Tornado {
    /// The ranked rows' [`MAX_BARS`] largest parameters on the axles `axles` of the pair
    /// `compared` (its name in the title); `None` when there are no rows.
    pub fn new(rows: &[SensitivityRow], axles: &[String], compared: &str) -> Option<Self> {
        let mut names: Vec<&str> = Vec::new();
        for r in rows {
            if !names.contains(&r.param.name.as_str()) && names.len() < MAX_BARS {
                names.push(&r.param.name);
            }
        }
        if names.is_empty() {
            return None;
        }
        let mut span = 0.0_f64;
        let per_axle = axles
            .iter()
            .map(|a| {
                let bars = names
                    .iter()
                    .map(|n| {
                        let r = rows.iter().find(|r| r.param.name == *n && &r.axle == a)?;
                        let b = r
                            .ends
                            .each_ref()
                            .map(|e| (e.delta_pct.value, e.delta_pct.stderr));
                        for (v, e) in b {
                            span = span.max(v.abs() + if e.is_finite() { e } else { 0.0 });
                        }
                        Some(b)
                    })
                    .collect();
                (a.clone(), bars)
            })
            .collect();
        let labels = names
            .iter()
            .map(|n| {
                let p = rows.iter().find(|r| r.param.name == *n).map(|r| &r.param);
                p.map_or_else(
                    || n.to_string(),
                    |p| {
                        format!(
                            "{} [{}, {}] {}",
                            p.name,
                            vdyn_sim::Num(p.low),
                            vdyn_sim::Num(p.high),
                            p.unit
                        )
                    },
                )
            })
            .collect();
        let legend = vec![
            LegendEntry {
                label: "low end of the range".into(),
                color: LOW,
                swatch: Swatch::Block,
            },
            LegendEntry {
                label: "high end of the range".into(),
                color: HIGH,
                swatch: Swatch::Block,
            },
            LegendEntry {
                label: "±1 standard error".into(),
                color: ERROR,
                swatch: Swatch::ErrorBar,
            },
        ];
        Some(Tornado {
            title: format!(
                "Change of ΔDLC ({compared}), percentage points, with each parameter at the low / high end of its range"
            ),
            labels,
            axles: per_axle,
            span: if span > 0.0 { span * 1.1 } else { 1.0 },
            legend,
        })
    }
}

impl Tornado {
    /// Height of the panels, px: a row per parameter, at least a readable chart.
    fn plot_height(&self) -> u32 {
        (100 + 34 * self.labels.len() as u32).max(220)
    }
}

impl Figure for Tornado {
    fn size(&self) -> (u32, u32) {
        let w =
            LABEL_WIDTH + PANEL_WIDTH * self.axles.len().max(1) as u32 + legend_width(&self.legend);
        let h = self.plot_height().max(legend_height(self.legend.len()));
        (w, h + title_height(&self.title, w))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let plots = with_legend(&body, &self.legend)?;
        let n = self.labels.len();
        let plots = plots.split_vertically(self.plot_height()).0;
        let (names, panels) = plots.split_horizontally(LABEL_WIDTH);
        let panels = panels.split_evenly((1, self.axles.len().max(1)));
        // Row 0 at the top: the chart's y runs upward, so label i spans [n - 1 - i, n - i].
        let row = |i: usize| (n - 1 - i) as f64;
        let style = (FONT, 13)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Right, VPos::Center));
        for (k, (area, (axle, bars))) in panels.iter().zip(&self.axles).enumerate() {
            let mut chart = ChartBuilder::on(area)
                .caption(format!("axle {axle}"), (FONT, 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(0)
                .build_cartesian_2d(-self.span..self.span, 0.0..n as f64)?;
            chart
                .configure_mesh()
                .disable_y_mesh()
                .disable_y_axis()
                .x_labels(7)
                .x_desc("ΔDLC change (pp)")
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 14))
                .draw()?;
            if k == 0 {
                // The labels, right-aligned in the area left of the first panel, each at
                // its row's centre.
                let (_, top) = names.get_base_pixel();
                for (i, text) in self.labels.iter().enumerate() {
                    let (_, y) = chart.backend_coord(&(-self.span, row(i) + 0.5));
                    names.draw_text(text, &style, (LABEL_WIDTH as i32 - 8, y - top))?;
                }
            }
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), (0.0, n as f64)],
                BLACK.stroke_width(1),
            )))?;
            for (i, b) in bars.iter().enumerate() {
                let Some(b) = b else { continue };
                let y = row(i);
                // The low end in the row's lower half, the high end in its upper half.
                let halves = [(y + 0.08, y + 0.5, LOW), (y + 0.5, y + 0.92, HIGH)];
                for (&(v, e), (y0, y1, colour)) in b.iter().zip(halves) {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(0.0, y0), (v, y1)],
                        colour.mix(0.85).filled(),
                    )))?;
                    if !(e.is_finite() && e > 0.0) {
                        continue;
                    }
                    let yc = 0.5 * (y0 + y1);
                    let line = ERROR.stroke_width(1);
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(v - e, yc), (v + e, yc)],
                        line,
                    )))?;
                    let cap = 0.25 * (y1 - y0);
                    chart.draw_series(
                        [v - e, v + e]
                            .into_iter()
                            .map(|x| PathElement::new(vec![(x, yc - cap), (x, yc + cap)], line)),
                    )?;
                }
            }
        }
        Ok(())
    }
}
