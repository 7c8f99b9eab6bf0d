//! The spectral method's figures (`vdyn study --method spectral|both`), from every model of
//! the study linearised as its spectral cell found it (first variant) at one road and speed
//! ([`Spectra::cell`]: road [`ROAD`] and [`SPEED_KMH`] when the study has them):
//! - `fig14_axle_transfer`: `|H(f)|`, the tyre force of each compared axle per unit road
//!   height (N/m, identical tracks, every wheel's road delayed by its offset), log–log over
//!   the road's band at that speed, one panel per axle, every model on it, each model's
//!   linearised modes ticked along the panel's top;
//! - `fig15_axle_force_psd`: the force PSD (N²/Hz) of the first compared axle on that road,
//!   one line per model.

use plotters::coord::combinators::IntoLogRange;
use plotters::coord::Shift;
use plotters::prelude::*;
use vdyn_sim::{build_params, ConfigError};
use vdyn_spectral::{RoadSpectrum, SpectralModel};
use vdyn_study::{parse_road, Catalog, SpectralOutcome, StudyConfig, Variants};

use super::{
    dash, legend_height, legend_width, model_color, model_label, model_legend, title_height,
    titled, with_legend, DrawResult, Figure, LegendEntry, Swatch, FONT,
};
use crate::error::CliError;

/// The road class the figures show when the study has it (else its first).
pub const ROAD: &str = "C";

/// The speed the figures show when the study has it (else its middle speed), km/h.
pub const SPEED_KMH: f64 = 60.0;

/// Frequencies per curve, log-spaced over the band.
const POINTS: usize = 800;

/// Decades shown below a chart's largest value (lower values are drawn on the axis).
const DECADES: f64 = 4.0;

/// Size of a transfer panel, px.
const PANEL: (u32, u32) = (520, 440);

/// Size of the PSD chart, px.
const PSD_CHART: (u32, u32) = (820, 480);

/// Length of a mode tick and the spacing of the models' rows of ticks, px.
const TICK: i32 = 9;

/// One model's curves.
struct ModelCurves {
    color: RGBColor,
    dash: Option<(u32, u32)>,
    /// Per compared axle, `|H|` at the frequencies, N/m (`None`: the model has no such
    /// axle).
    transfer: Vec<Option<Vec<f64>>>,
    /// The first compared axle's force PSD at the frequencies, N²/Hz.
    psd: Option<Vec<f64>>,
    /// Natural frequencies of the linearised modes in the band, Hz.
    modes: Vec<f64>,
}

/// The data of both figures.
pub struct Spectra {
    road: String,
    speed_kmh: f64,
    axles: Vec<String>,
    freqs: Vec<f64>,
    models: Vec<ModelCurves>,
    legend: Vec<LegendEntry>,
    /// What the models are linearised for (the statistically linearised ones).
    linearised: String,
}

impl Spectra {
    /// The road and speed the figures show: [`ROAD`] (else the study's first road) and
    /// [`SPEED_KMH`] (else the middle of the study's speeds); `None` for a study without
    /// roads or speeds.
    pub fn cell(c: &StudyConfig) -> Option<(String, f64)> {
        let road = if c.roads.iter().any(|r| r == ROAD) {
            ROAD.to_string()
        } else {
            c.roads.first()?.clone()
        };
        let mut speeds = c.speeds_kmh.clone();
        speeds.sort_by(f64::total_cmp);
        let speed = if speeds.contains(&SPEED_KMH) {
            SPEED_KMH
        } else {
            *speeds.get(speeds.len() / 2)?
        };
        Some((road, speed))
    }

    /// Each model of `c` linearised at its cell of `sp` ([`Self::cell`], first variant) and
    /// its transfer functions and force PSD over the road's band; `None` when no model has
    /// that cell.
    pub fn compute(
        catalog: &Catalog,
        c: &StudyConfig,
        sp: &SpectralOutcome,
    ) -> Result<Option<Self>, CliError> {
        let Some((road, speed_kmh)) = Self::cell(c) else {
            return Ok(None);
        };
        let seed = c.seeds.first().copied().unwrap_or(1);
        let spectrum =
            RoadSpectrum::of(&c.road_spec(parse_road(&road)?, seed)).map_err(ConfigError::from)?;
        let v = speed_kmh / 3.6;
        let (lo, hi) = (spectrum.band.0.max(1e-6) * v, spectrum.band.1 * v);
        let ratio = (hi / lo).max(1.0);
        let freqs: Vec<f64> = (0..POINTS)
            .map(|i| lo * ratio.powf(i as f64 / (POINTS - 1) as f64))
            .collect();
        let variants = Variants::of(catalog, c)?;
        let mut models = Vec::new();
        let mut legend = Vec::new();
        let mut linearised = Vec::new();
        for (i, m) in c.models.iter().enumerate() {
            let Some(cell) = sp.cell(m, 0, &road, speed_kmh) else {
                continue;
            };
            let mut overrides = c.overrides.clone();
            overrides.extend(variants.of_model(m, 0).iter().cloned());
            let p = build_params(catalog.get(m)?.0, &overrides)?;
            let sm = SpectralModel::new(&p).map_err(|e| {
                ConfigError::Inconsistent(format!(
                    "the spectral figures cannot linearise `{m}`: {e}"
                ))
            })?;
            let sigma = cell.cell.rms();
            let index = |axle: &str| cell.cell.axles.iter().position(|a| a.axle == axle);
            let h = sm.axle_transfer(&sigma, v, &freqs);
            let transfer: Vec<Option<Vec<f64>>> = c
                .compare_axles
                .iter()
                .map(|axle| index(axle).map(|k| h[k].iter().map(|z| z.norm()).collect()))
                .collect();
            let psd = match c.compare_axles.first().and_then(|a| index(a)) {
                Some(k) => sm.axle_psd(&sigma, &spectrum, v, &freqs).into_iter().nth(k),
                None => None,
            };
            let modes = sm
                .modes(&sigma)
                .into_iter()
                .map(|(f, _)| f)
                .filter(|f| (lo..=hi).contains(f))
                .collect();
            if !sigma.is_empty() {
                linearised.push(model_label(c, m));
            }
            let (color, dash) = (model_color(i), dash(i));
            legend.push(LegendEntry {
                label: model_legend(c, m),
                color,
                swatch: Swatch::Line {
                    dash,
                    width: 2,
                    marker: None,
                },
            });
            models.push(ModelCurves {
                color,
                dash,
                transfer,
                psd,
                modes,
            });
        }
        if models.is_empty() {
            return Ok(None);
        }
        let linearised = if linearised.is_empty() {
            String::new()
        } else {
            format!(
                "; {} statistically linearised for road {road}",
                linearised.join(", ")
            )
        };
        Ok(Some(Spectra {
            road,
            speed_kmh,
            axles: c.compare_axles.clone(),
            freqs,
            models,
            legend,
            linearised,
        }))
    }

    /// The transfer-function figure.
    pub fn transfer(&self) -> Transfer<'_> {
        Transfer {
            s: self,
            title: format!(
                "Tyre force per unit road height |H(f)| of each axle, linearised models at {} km/h \
                 (identical tracks, each wheel's road delayed by its offset{}); ticks along the top: each model's linearised modes",
                self.speed_kmh, self.linearised
            ),
        }
    }

    /// The force-PSD figure (`None` when no model has the first compared axle).
    pub fn force_psd(&self) -> Option<ForcePsd<'_>> {
        let axle = self.axles.first()?;
        self.models.iter().any(|m| m.psd.is_some()).then(|| ForcePsd {
            s: self,
            title: format!(
                "PSD of the axle {axle} tyre force on ISO 8608 road {} at {} km/h, linearised models{}",
                self.road, self.speed_kmh, self.linearised
            ),
        })
    }

    /// `(frequency, value)` of `values` where it is finite and positive (a log axis).
    fn points<'a>(&'a self, values: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
        self.freqs
            .iter()
            .copied()
            .zip(values.iter().copied())
            .filter(|&(_, y)| y.is_finite() && y > 0.0)
    }

    /// Draw `curves` (one per model, `None` skipped) on a log–log chart in `area`, each
    /// model's modes ticked along the top when `modes`.
    fn chart<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        (caption, y_desc): (&str, &str),
        curves: &[Option<&[f64]>],
        modes: bool,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (f_lo, f_hi) = (self.freqs[0], self.freqs[self.freqs.len() - 1]);
        let ymax = curves
            .iter()
            .flatten()
            .flat_map(|c| self.points(c).map(|p| p.1))
            .fold(0.0_f64, f64::max);
        if ymax <= 0.0 {
            return Ok(());
        }
        let ymin = curves
            .iter()
            .flatten()
            .flat_map(|c| self.points(c).map(|p| p.1))
            .fold(f64::INFINITY, f64::min)
            .max(ymax * 10f64.powf(-DECADES))
            * 0.5;
        let ytop = ymax * if modes { 6.0 } else { 2.0 };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, (FONT, 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(72)
            .build_cartesian_2d((f_lo..f_hi).log_scale(), (ymin..ytop).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("frequency (Hz)")
            .y_desc(y_desc)
            .x_label_formatter(&|v| format!("{}", vdyn_sim::Num(vdyn_sim::sig(*v, 2))))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for (m, c) in self.models.iter().zip(curves) {
            let Some(c) = c else { continue };
            let style = m.color.stroke_width(2);
            let pts: Vec<(f64, f64)> = self.points(c).map(|(f, y)| (f, y.max(ymin))).collect();
            match m.dash {
                None => chart.draw_series(LineSeries::new(pts, style))?,
                Some((on, off)) => chart.draw_series(DashedLineSeries::new(pts, on, off, style))?,
            };
        }
        if modes {
            let top = chart.backend_coord(&(f_lo, ytop)).1;
            for (i, m) in self.models.iter().enumerate() {
                let y0 = top + 2 + (TICK + 2) * i as i32;
                for &f in &m.modes {
                    let x = chart.backend_coord(&(f, ytop)).0;
                    root.draw(&PathElement::new(
                        vec![(x, y0), (x, y0 + TICK)],
                        m.color.stroke_width(2),
                    ))?;
                }
            }
        }
        Ok(())
    }
}

/// Fig. 14: `|H(f)|` per compared axle ([`Spectra::transfer`]).
pub struct Transfer<'a> {
    s: &'a Spectra,
    title: String,
}

impl Figure for Transfer<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.s.axles.len().max(1) as u32;
        let w = PANEL.0 * n + legend_width(&self.s.legend);
        let h = PANEL.1.max(legend_height(self.s.legend.len()));
        (w, h + title_height(&self.title, w))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let plots = with_legend(&body, &self.s.legend)?;
        let plots = plots.split_vertically(PANEL.1).0;
        let panels = plots.split_evenly((1, self.s.axles.len().max(1)));
        for (k, (area, axle)) in panels.iter().zip(&self.s.axles).enumerate() {
            let curves: Vec<Option<&[f64]>> = self
                .s
                .models
                .iter()
                .map(|m| m.transfer[k].as_deref())
                .collect();
            let caption = format!("axle {axle}");
            self.s
                .chart(root, area, (&caption, "|H| (N/m)"), &curves, true)?;
        }
        Ok(())
    }
}

/// Fig. 15: the first compared axle's force PSD ([`Spectra::force_psd`]).
pub struct ForcePsd<'a> {
    s: &'a Spectra,
    title: String,
}

impl Figure for ForcePsd<'_> {
    fn size(&self) -> (u32, u32) {
        let w = PSD_CHART.0 + legend_width(&self.s.legend);
        let h = PSD_CHART.1.max(legend_height(self.s.legend.len()));
        (w, h + title_height(&self.title, w))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = titled(root, &self.title)?;
        let plots = with_legend(&body, &self.s.legend)?;
        let plots = plots.split_vertically(PSD_CHART.1).0;
        let curves: Vec<Option<&[f64]>> = self.s.models.iter().map(|m| m.psd.as_deref()).collect();
        let caption = format!("road {}", self.s.road);
        self.s
            .chart(root, &plots, (&caption, "PSD (N²/Hz)"), &curves, false)
    }
}
