//! Fig. 13: ΔDLC maps, one panel per compared axle: road class across, speed up, cells
//! coloured by ΔDLC (blue: the air suspension loads the road less) and labelled with the
//! value; a colour bar on the right.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vdyn_study::engine::Outcome;
use vdyn_study::Tables;

use super::{titled, DrawResult, Figure, FONT};

/// The figure's data.
pub struct DeltaMap {
    roads: Vec<String>,
    speeds: Vec<f64>,
    axles: Vec<String>,
    /// Per axle, `cells[speed][road]`.
    cells: Vec<Vec<Vec<Option<f64>>>>,
    limit: f64,
}

impl DeltaMap {
    /// Collect the ΔDLC rows.
    pub fn new(o: &Outcome, t: &Tables) -> Self {
        let c = &o.config;
        let mut speeds = c.speeds_kmh.clone();
        speeds.sort_by(f64::total_cmp);
        let cells: Vec<Vec<Vec<Option<f64>>>> = c
            .compare_axles
            .iter()
            .map(|a| {
                speeds
                    .iter()
                    .map(|&v| {
                        c.roads
                            .iter()
                            .map(|r| {
                                t.delta
                                    .iter()
                                    .find(|d| {
                                        d.variant == 0
                                            && &d.axle == a
                                            && &d.road == r
                                            && d.speed_kmh == v
                                    })
                                    .map(|d| d.delta_pct)
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let limit = t
            .delta
            .iter()
            .map(|d| d.delta_pct.abs())
            .fold(1.0_f64, f64::max);
        DeltaMap {
            roads: c.roads.clone(),
            speeds,
            axles: c.compare_axles.clone(),
            cells,
            limit,
        }
    }
}

/// Diverging colour: red (−limit) – white (0) – blue (+limit).
fn color(v: f64, limit: f64) -> RGBColor {
    let s = (v / limit).clamp(-1.0, 1.0);
    let mix =
        |a: u8, b: u8, t: f64| (f64::from(a) + (f64::from(b) - f64::from(a)) * t).round() as u8;
    let (end, t) = if s >= 0.0 {
        ((33, 102, 172), s)
    } else {
        ((178, 24, 43), -s)
    };
    RGBColor(mix(247, end.0, t), mix(247, end.1, t), mix(247, end.2, t))
}

impl Figure for DeltaMap {
    fn size(&self) -> (u32, u32) {
        (440 * self.axles.len().max(1) as u32 + 130, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(
            root,
            "ΔDLC = (DLC_leaf − DLC_air)/DLC_leaf · 100 (%), blue: air suspension lower",
        )?;
        let (maps, bar) = body.split_horizontally(body.dim_in_pixel().0 - 130);
        let panels = maps.split_evenly((1, self.axles.len().max(1)));
        let (nr, ns) = (self.roads.len(), self.speeds.len());
        let centered = Pos::new(HPos::Center, VPos::Center);
        for ((area, axle), cells) in panels.iter().zip(&self.axles).zip(&self.cells) {
            let roads = self.roads.clone();
            let speeds = self.speeds.clone();
            let mut chart = ChartBuilder::on(area)
                .caption(format!("axle {axle}"), (FONT, 20))
                .margin(12)
                .x_label_area_size(42)
                .y_label_area_size(58)
                .build_cartesian_2d(
                    (0..nr as i32 - 1).into_segmented(),
                    (0..ns as i32 - 1).into_segmented(),
                )?;
            let label = |v: &SegmentValue<i32>, names: &[String]| match v {
                SegmentValue::CenterOf(i) => usize::try_from(*i)
                    .ok()
                    .and_then(|i| names.get(i).cloned())
                    .unwrap_or_default(),
                _ => String::new(),
            };
            let speed_names: Vec<String> = speeds.iter().map(|v| format!("{v}")).collect();
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(nr + 1)
                .y_labels(ns + 1)
                .x_label_formatter(&|v| label(v, &roads))
                .y_label_formatter(&|v| label(v, &speed_names))
                .x_desc("ISO 8608 road class")
                .y_desc("speed (km/h)")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .draw()?;
            for (j, row) in cells.iter().enumerate() {
                for (i, v) in row.iter().enumerate() {
                    let (x, y) = (i as i32, j as i32);
                    let fill = v.map_or(RGBColor(200, 200, 200), |v| color(v, self.limit));
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [
                            (SegmentValue::Exact(x), SegmentValue::Exact(y)),
                            (SegmentValue::Exact(x + 1), SegmentValue::Exact(y + 1)),
                        ],
                        fill.filled(),
                    )))?;
                    let text = v.map_or_else(|| "–".to_string(), |v| format!("{v:.1}"));
                    chart.draw_series(std::iter::once(Text::new(
                        text,
                        (SegmentValue::CenterOf(x), SegmentValue::CenterOf(y)),
                        (FONT, 15).into_font().color(&BLACK).pos(centered),
                    )))?;
                }
            }
        }
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(54)
            .margin_right(62)
            .set_label_area_size(LabelAreaPosition::Right, 50)
            .build_cartesian_2d(0.0..1.0, -self.limit..self.limit)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("ΔDLC (%)")
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .draw()?;
        let n = 60;
        let step = 2.0 * self.limit / f64::from(n);
        cb.draw_series((0..n).map(|k| {
            let y = -self.limit + f64::from(k) * step;
            Rectangle::new(
                [(0.0, y), (1.0, y + step)],
                color(y + 0.5 * step, self.limit).filled(),
            )
        }))?;
        Ok(())
    }
}
