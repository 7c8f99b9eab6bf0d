//! The tornado chart of a sensitivity: for each compared axle, the change of ΔDLC when each
//! parameter is set to the low end (blue) and the high end (red) of its range; parameters
//! ranked by their largest effect, the largest on top (standard errors are in
//! `sensitivity.csv` and report.md).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vdyn_study::SensitivityRow;

use super::{titled, DrawResult, Figure, FONT};

/// Most parameters the chart shows (`sensitivity.csv` and report.md have all).
pub const MAX_BARS: usize = 20;

/// Width of the parameter labels' column, px.
const LABEL_WIDTH: u32 = 300;

/// Colour of the low-end bars.
const LOW: RGBColor = RGBColor(31, 119, 180);
/// Colour of the high-end bars.
const HIGH: RGBColor = RGBColor(214, 39, 40);

/// One parameter's bars on one axle: the change at the low and at the high end.
type Bars = [f64; 2];

/// The figure's data.
pub struct Tornado {
    /// Parameter labels, ranked (largest effect first).
    labels: Vec<String>,
    /// Per compared axle: its name and, per label, its bars (`None`: not computed).
    axles: Vec<(String, Vec<Option<Bars>>)>,
    /// The x range, percentage points.
    span: f64,
}

impl Tornado {
    /// The ranked rows' [`MAX_BARS`] largest parameters on the axles `axles`; `None` when
    /// there are no rows.
    pub fn new(rows: &[SensitivityRow], axles: &[String]) -> Option<Self> {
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
                        let b = r.ends.each_ref().map(|e| e.delta_pct.value);
                        for v in b {
                            span = span.max(v.abs());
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
                            vdyn_study::Num(p.low),
                            vdyn_study::Num(p.high),
                            p.unit
                        )
                    },
                )
            })
            .collect();
        Some(Tornado {
            labels,
            axles: per_axle,
            span: if span > 0.0 { span * 1.1 } else { 1.0 },
        })
    }
}

impl Figure for Tornado {
    fn size(&self) -> (u32, u32) {
        let n = self.labels.len() as u32;
        (
            LABEL_WIDTH + 380 * self.axles.len().max(1) as u32,
            150 + 28 * n,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(
            root,
            "Change of ΔDLC (percentage points) with each parameter at the low (blue) / high (red) end of its range",
        )?;
        let (names, panels) = body.split_horizontally(LABEL_WIDTH);
        let panels = panels.split_evenly((1, self.axles.len().max(1)));
        let n = self.labels.len() as i32;
        // Row 0 at the top: the chart's y runs upward, so label i sits at n - 1 - i.
        let row = |i: usize| n - 1 - i as i32;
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
                .build_cartesian_2d(-self.span..self.span, (0..n - 1).into_segmented())?;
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
                    let (_, y) = chart.backend_coord(&(-self.span, SegmentValue::CenterOf(row(i))));
                    names.draw_text(text, &style, (LABEL_WIDTH as i32 - 8, y - top))?;
                }
            }
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(0.0, SegmentValue::Exact(0)), (0.0, SegmentValue::Exact(n))],
                BLACK.stroke_width(1),
            )))?;
            for (i, b) in bars.iter().enumerate() {
                let Some(b) = b else { continue };
                let y = row(i);
                let halves = [
                    (SegmentValue::Exact(y), SegmentValue::CenterOf(y), LOW),
                    (SegmentValue::CenterOf(y), SegmentValue::Exact(y + 1), HIGH),
                ];
                for (v, (y0, y1, colour)) in b.iter().zip(halves) {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(0.0, y0), (*v, y1)],
                        colour.mix(0.85).filled(),
                    )))?;
                }
            }
        }
        Ok(())
    }
}
