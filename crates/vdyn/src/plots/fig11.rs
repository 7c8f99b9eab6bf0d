//! Fig. 11: dynamic tire force `F − F_static` of each compared axle, leaf against air, on
//! the study's first road class at its lowest speed (paper: road A, 20 km/h), over a 10 s
//! window right after the discarded transient, on the first road seed.

use plotters::coord::Shift;
use plotters::prelude::*;
use vdyn_study::engine::Outcome;
use vdyn_study::{axle_force_trace, AxleTrace, Catalog, ScenarioKey};

use super::{compared_models, model_label, titled, DrawResult, Figure, FONT};
use crate::error::CliError;

/// Length of the window, s.
pub const WINDOW_S: f64 = 10.0;

/// The figure's data.
pub struct AxleForces {
    title: String,
    axles: Vec<String>,
    traces: Vec<(String, AxleTrace)>,
}

const COLORS: [RGBColor; 2] = [RGBColor(214, 39, 40), RGBColor(31, 119, 180)];

impl AxleForces {
    /// Simulate the window for each compared model (two short runs); `None` when the study
    /// has no model or road.
    pub fn compute(catalog: &Catalog, o: &Outcome) -> Result<Option<Self>, CliError> {
        let c = &o.config;
        let (Some(road), Some(&speed), Some(&seed)) = (
            c.roads.first(),
            c.speeds_kmh.iter().min_by(|a, b| a.total_cmp(b)),
            c.seeds.first(),
        ) else {
            return Ok(None);
        };
        let mut traces = Vec::new();
        for m in compared_models(o) {
            let key = ScenarioKey {
                model: m.clone(),
                road: road.clone(),
                speed_kmh: speed,
                seed,
                overrides: o.variants.of_model(&m, 0).to_vec(),
            };
            let tr = axle_force_trace(catalog, c, &key, &c.compare_axles, WINDOW_S)?;
            traces.push((model_label(o, &m), tr));
        }
        Ok(Some(AxleForces {
            title: format!(
                "Dynamic tire force F − F_static, road {road}, {speed} km/h, seed {seed}"
            ),
            axles: c.compare_axles.clone(),
            traces,
        }))
    }
}

impl Figure for AxleForces {
    fn size(&self) -> (u32, u32) {
        (1200, 280 * self.axles.len().max(1) as u32 + 50)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let areas = body.split_evenly((self.axles.len().max(1), 1));
        let (t0, t1) = self
            .traces
            .iter()
            .flat_map(|(_, t)| t.t.first().zip(t.t.last()))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (x, y)| {
                (a.min(*x), b.max(*y))
            });
        if !(t0.is_finite() && t1 > t0) {
            return Ok(());
        }
        for (k, (area, axle)) in areas.iter().zip(&self.axles).enumerate() {
            let fmax = self
                .traces
                .iter()
                .flat_map(|(_, t)| t.force[k].iter())
                .fold(0.0_f64, |a, f| a.max(f.abs()))
                .max(1.0)
                * 1.1e-3;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("axle {axle}"), (FONT, 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(64)
                .build_cartesian_2d(t0..t1, -fmax..fmax)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| format!("{v:.0}"))
                .x_desc("t (s)")
                .y_desc("F − F_static (kN)")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 15))
                .light_line_style(WHITE.mix(0.0))
                .draw()?;
            for (i, (label, tr)) in self.traces.iter().enumerate() {
                let color = COLORS[i % COLORS.len()];
                let style = color.stroke_width(if i == 0 { 2 } else { 1 });
                chart
                    .draw_series(LineSeries::new(
                        tr.t.iter().zip(&tr.force[k]).map(|(&t, &f)| (t, f * 1e-3)),
                        style,
                    ))?
                    .label(label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .draw()?;
        }
        Ok(())
    }
}
