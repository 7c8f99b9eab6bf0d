//! Fig. 13: ΔDLC maps, one panel per compared axle: road class across, speed up, cells
//! coloured by ΔDLC (blue: the variant loads the road less) and labelled with the value,
//! grey "–" where there is none (a scenario failed, left the model's range or is not
//! computed yet); a colour bar on the right. Any number of roads and speeds, one cell
//! included.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vdyn_report::Tables;
use vdyn_study::{engine::Outcome, Pair};

use super::{title_height, titled, DrawResult, Figure, Ticked, FONT};

/// Width of the colour bar's column, px.
const BAR: u32 = 130;

/// Fill of a cell without a value.
const NONE: RGBColor = RGBColor(200, 200, 200);

/// The figure's data.
pub struct DeltaMap {
    title: String,
    roads: Vec<String>,
    speeds: Vec<f64>,
    axles: Vec<String>,
    /// Per axle, `cells[speed][road]`.
    cells: Vec<Vec<Vec<Option<f64>>>>,
    limit: f64,
}

impl DeltaMap {
    /// Collect the ΔDLC rows of the first variant; `None` without a pair or rows.
    pub fn new(o: &Outcome, t: &Tables) -> Option<Self> {
        let c = &o.config;
        let pair = c.pair.as_ref()?;
        if t.delta.is_empty() {
            return None;
        }
        let mut speeds = c.speeds_kmh.clone();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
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
        let limit = cells
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .map(|d| d.abs())
            .fold(1.0_f64, f64::max);
        let gaps = cells.iter().flatten().flatten().any(Option::is_none);
        let title = if *pair == Pair::paper() {
            "ΔDLC = (DLC_leaf − DLC_air)/DLC_leaf · 100 (%), blue: air suspension lower".to_string()
        } else {
            let (b, v) = (&pair.baseline, &pair.variant);
            format!(
                "ΔDLC = (DLC_baseline − DLC_variant)/DLC_baseline · 100 (%), baseline {b}, variant {v}; blue: {v} lower"
            )
        };
        let title = if gaps {
            format!(
                "{title}; grey –: no result (failed, outside the model's range or not computed)"
            )
        } else {
            title
        };
        Some(DeltaMap {
            title,
            roads: c.roads.clone(),
            speeds,
            axles: c.compare_axles.clone(),
            cells,
            limit,
        })
    }

    fn panel(&self) -> (u32, u32) {
        let (nr, ns) = (self.roads.len() as u32, self.speeds.len() as u32);
        (
            (130 + 52 * nr).clamp(300, 440),
            (150 + 44 * ns).clamp(320, 900),
        )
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

/// The name of the cell whose centre is at `v` (cells are unit intervals from 0).
fn centre_label(v: f64, names: &[String]) -> String {
    let i = v - 0.5;
    if i.fract() != 0.0 || i < 0.0 {
        return String::new();
    }
    names.get(i as usize).cloned().unwrap_or_default()
}

impl Figure for DeltaMap {
    fn size(&self) -> (u32, u32) {
        let (pw, ph) = self.panel();
        let w = pw * self.axles.len().max(1) as u32 + BAR;
        (w, ph + title_height(&self.title, w))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let (maps, bar) = body.split_horizontally(body.dim_in_pixel().0.saturating_sub(BAR));
        let panels = maps.split_evenly((1, self.axles.len().max(1)));
        let (nr, ns) = (self.roads.len(), self.speeds.len());
        let centered = Pos::new(HPos::Center, VPos::Center);
        let speed_names: Vec<String> = self.speeds.iter().map(|v| format!("{v}")).collect();
        let centres = |n: usize| (0..n).map(|i| i as f64 + 0.5).collect::<Vec<_>>();
        for ((area, axle), cells) in panels.iter().zip(&self.axles).zip(&self.cells) {
            let mut chart = ChartBuilder::on(area)
                .caption(format!("axle {axle}"), (FONT, 20))
                .margin(12)
                .x_label_area_size(42)
                .y_label_area_size(58)
                .build_cartesian_2d(
                    Ticked::new(0.0..nr as f64, centres(nr)),
                    Ticked::new(0.0..ns as f64, centres(ns)),
                )?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_label_formatter(&|v| centre_label(*v, &self.roads))
                .y_label_formatter(&|v| centre_label(*v, &speed_names))
                .x_desc("ISO 8608 road class")
                .y_desc("speed (km/h)")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .draw()?;
            for (j, row) in cells.iter().enumerate() {
                for (i, v) in row.iter().enumerate() {
                    let (x, y) = (i as f64, j as f64);
                    let fill = v.map_or(NONE, |v| color(v, self.limit));
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x, y), (x + 1.0, y + 1.0)],
                        fill.filled(),
                    )))?;
                    let text = v.map_or_else(|| "–".to_string(), |v| format!("{v:.1}"));
                    // White on the darkest cells.
                    let ink = match v {
                        Some(v) if v.abs() > 0.6 * self.limit => WHITE,
                        _ => BLACK,
                    };
                    chart.draw_series(std::iter::once(Text::new(
                        text,
                        (x + 0.5, y + 0.5),
                        (FONT, 15).into_font().color(&ink).pos(centered),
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
