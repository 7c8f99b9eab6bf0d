//! Fig. 11: dynamic tire force `F − F_static` of each compared axle, one row per axle, of
//! every compared model (the paper's pair: leaf against air), on the first road class and
//! lowest speed at which every compared model finished (paper: road A, 20 km/h), first
//! road seed. Left: the first [`WINDOW_S`] s after the discarded transient, short enough to
//! see each oscillation; right: the force's power spectral density over [`PSD_S`] s (at
//! most one road period), which shows the body and wheel-hop modes the history mixes.

use plotters::coord::combinators::IntoLogRange;
use plotters::coord::Shift;
use plotters::prelude::*;
use vdyn_road::spectrum::welch;
use vdyn_study::{axle_force_trace, engine::Outcome, Catalog, ScenarioKey};

use super::{
    compared_models, compared_text, legend_height, legend_width, model_color, model_legend,
    title_height, titled, with_legend, DrawResult, Figure, LegendEntry, Swatch, FONT,
};
use crate::error::CliError;

/// Length of the force history shown, s.
pub const WINDOW_S: f64 = 2.0;

/// Length of the record whose PSD is shown, s (at most one road period).
pub const PSD_S: f64 = 60.0;

/// Length of a Welch segment, s (the nearest power of two of samples, at most the record).
const SEGMENT_S: f64 = 4.0;

/// Highest frequency shown, Hz (lower when the road's band ends below it).
const F_MAX_HZ: f64 = 30.0;

/// Decades of PSD shown below its peak (lower values are drawn on the axis).
const PSD_DECADES: f64 = 5.0;

/// Height of an axle's row, px.
const ROW: u32 = 260;
/// Width of the force-history panels, px.
const HISTORY: u32 = 760;
/// Width of the PSD panels, px.
const SPECTRUM: u32 = 460;

/// One model's curves.
struct Curves {
    color: RGBColor,
    /// Sample times of the history window, s.
    t: Vec<f64>,
    /// Per axle, the force history in the window, kN.
    force: Vec<Vec<f64>>,
    /// Per axle, the PSD up to `f_max`: (frequency Hz, kN²/Hz).
    psd: Vec<Vec<(f64, f64)>>,
}

/// The figure's data.
pub struct AxleForces {
    title: String,
    axles: Vec<String>,
    curves: Vec<Curves>,
    legend: Vec<LegendEntry>,
    /// Highest frequency shown, Hz: [`F_MAX_HZ`], or 10 % above the highest the road
    /// excites at this speed (its band's upper end `n_max` × speed).
    f_max: f64,
}

/// The first road (in the study's order) and lowest speed at which every model of `models`
/// finished its first-variant scenario on the first seed.
fn finished_cell(o: &Outcome, models: &[String]) -> Option<(String, f64, u64)> {
    let c = &o.config;
    let seed = *c.seeds.first()?;
    let mut speeds = c.speeds_kmh.clone();
    speeds.sort_by(f64::total_cmp);
    for road in &c.roads {
        for &speed in &speeds {
            let done = models.iter().all(|m| {
                let key = key(o, m, road, speed, seed);
                o.records.iter().any(|r| r.key == key)
            });
            if done {
                return Some((road.clone(), speed, seed));
            }
        }
    }
    None
}

/// The key of model `m`'s first-variant scenario at `road`, `speed`, `seed`.
fn key(o: &Outcome, m: &str, road: &str, speed_kmh: f64, seed: u64) -> ScenarioKey {
    ScenarioKey {
        model: m.to_string(),
        road: road.to_string(),
        speed_kmh,
        seed,
        overrides: o.variants.of_model(m, 0).to_vec(),
    }
}

impl AxleForces {
    /// Simulate [`PSD_S`] s of each compared model (one short run each); `None` when no
    /// road and speed has a finished scenario of every compared model.
    pub fn compute(catalog: &Catalog, o: &Outcome) -> Result<Option<Self>, CliError> {
        let c = &o.config;
        let models = compared_models(o);
        let Some((road, speed, seed)) = finished_cell(o, &models) else {
            return Ok(None);
        };
        let dt = c.dt_s;
        let window = (WINDOW_S / dt).round() as usize;
        let f_max = F_MAX_HZ.min(1.1 * c.n_max * speed / 3.6);
        let mut curves = Vec::new();
        let mut legend = Vec::new();
        let mut psd_s = 0.0_f64;
        let mut segment_s = 0.0_f64;
        for (i, m) in models.iter().enumerate() {
            let k = key(o, m, &road, speed, seed);
            let tr = axle_force_trace(catalog, c, &k, &c.compare_axles, PSD_S)?;
            let n = tr.t.len();
            psd_s = psd_s.max(n as f64 * dt);
            // The power of two of samples nearest SEGMENT_S, at most the record's.
            let nearest = 2f64.powf((SEGMENT_S / dt).log2().round());
            let seg = if n >= 4 {
                (nearest as usize).clamp(4, 1 << n.ilog2())
            } else {
                0
            };
            segment_s = seg as f64 * dt;
            let psd = tr
                .force
                .iter()
                .map(|f| {
                    let kn: Vec<f64> = f.iter().map(|x| x * 1e-3).collect();
                    welch(&kn, dt, seg).map_or_else(Vec::new, |(fr, g)| {
                        fr.into_iter()
                            .zip(g)
                            .filter(|&(f, g)| f <= f_max && g > 0.0)
                            .collect()
                    })
                })
                .collect();
            let w = window.min(n);
            let color = model_color(i);
            legend.push(LegendEntry {
                label: model_legend(c, m),
                color,
                swatch: Swatch::Line {
                    dash: None,
                    width: 2,
                    marker: None,
                },
            });
            curves.push(Curves {
                color,
                t: tr.t[..w].to_vec(),
                force: tr
                    .force
                    .iter()
                    .map(|f| f[..w].iter().map(|x| x * 1e-3).collect())
                    .collect(),
                psd,
            });
        }
        Ok(Some(AxleForces {
            title: format!(
                "Dynamic tire force F − F_static, {}: road {road}, {speed} km/h, seed {seed}. \
                 Left: the first {WINDOW_S} s after the transient; right: its PSD over {} s \
                 (Welch, {} s Hann segments)",
                compared_text(o),
                vdyn_sim::Num(vdyn_sim::sig(psd_s, 3)),
                vdyn_sim::Num(vdyn_sim::sig(segment_s, 2)),
            ),
            axles: c.compare_axles.clone(),
            curves,
            legend,
            f_max,
        }))
    }
}

impl Figure for AxleForces {
    fn size(&self) -> (u32, u32) {
        let w = HISTORY + SPECTRUM + legend_width(&self.legend);
        let h = (ROW * self.axles.len().max(1) as u32).max(legend_height(self.legend.len()));
        (w, h + title_height(&self.title, w))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let plots = with_legend(&body, &self.legend)?;
        let plots = plots
            .split_vertically(ROW * self.axles.len().max(1) as u32)
            .0;
        let rows = plots.split_evenly((self.axles.len().max(1), 1));
        let (t0, t1) = self
            .curves
            .iter()
            .flat_map(|c| c.t.first().zip(c.t.last()))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (x, y)| {
                (a.min(*x), b.max(*y))
            });
        if !(t0.is_finite() && t1 > t0) {
            return Ok(());
        }
        for (k, (row, axle)) in rows.iter().zip(&self.axles).enumerate() {
            let (left, right) = row.split_horizontally(HISTORY);
            let fmax = self
                .curves
                .iter()
                .flat_map(|c| c.force[k].iter())
                .fold(0.0_f64, |a, f| a.max(f.abs()))
                .max(1e-3)
                * 1.1;
            let mut chart = ChartBuilder::on(&left)
                .caption(format!("axle {axle}: force history"), (FONT, 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(64)
                .build_cartesian_2d(t0..t1, -fmax..fmax)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| format!("{v:.1}"))
                .y_label_formatter(&|v| format!("{}", vdyn_sim::Num(vdyn_sim::sig(*v, 3))))
                .x_desc("t (s)")
                .y_desc("F − F_static (kN)")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 15))
                .light_line_style(WHITE.mix(0.0))
                .draw()?;
            for (i, c) in self.curves.iter().enumerate() {
                let style = c.color.stroke_width(if i == 0 { 2 } else { 1 });
                chart.draw_series(LineSeries::new(
                    c.t.iter().zip(&c.force[k]).map(|(&t, &f)| (t, f)),
                    style,
                ))?;
            }
            let (glo, ghi) = self
                .curves
                .iter()
                .flat_map(|c| c.psd[k].iter().map(|p| p.1))
                .fold((f64::INFINITY, 0.0_f64), |(a, b), g| (a.min(g), b.max(g)));
            if ghi <= 0.0 {
                continue;
            }
            // At least two decades, at most PSD_DECADES.
            let glo = glo.clamp(ghi * 10f64.powf(-PSD_DECADES), ghi * 1e-2) * 0.5;
            let mut psd = ChartBuilder::on(&right)
                .caption(format!("axle {axle}: PSD"), (FONT, 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(72)
                .build_cartesian_2d(0.0..self.f_max, (glo..ghi * 2.0).log_scale())?;
            psd.configure_mesh()
                .y_labels(5)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .x_desc("frequency (Hz)")
                .y_desc("PSD (kN²/Hz)")
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 15))
                .light_line_style(WHITE.mix(0.0))
                .draw()?;
            for (i, c) in self.curves.iter().enumerate() {
                let style = c.color.stroke_width(if i == 0 { 2 } else { 1 });
                psd.draw_series(LineSeries::new(
                    c.psd[k].iter().map(|&(f, g)| (f, g.max(glo))),
                    style,
                ))?;
            }
        }
        Ok(())
    }
}
