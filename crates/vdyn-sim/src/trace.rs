//! Time series recorders: the dynamic tire force of chosen axles, and every named output,
//! both as deviations from their static values.

use vdyn_model::{ModelAbi, ParamSet};

use crate::error::{ConfigError, SimError};
use crate::params::build_params;
use crate::scenario::Scenario;
use crate::simulate::{simulate, Recorder};

pub use vdyn_analysis::static_outputs;

/// Records `F − F_static` of chosen axles (sum of their wheels' tire forces), every step.
#[derive(Clone, Debug)]
pub struct AxleTrace {
    wheels: Vec<Vec<usize>>,
    statics: Vec<f64>,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Per axle, the dynamic force at each sample time, N.
    pub force: Vec<Vec<f64>>,
}

impl AxleTrace {
    /// A trace of `axles` (by name) with room for `capacity` samples; `None` if `M` lacks
    /// one of them.
    pub fn new(p: &ParamSet, axles: &[String], capacity: usize) -> Option<Self> {
        let y0 = static_outputs(p);
        let mut wheels = Vec::new();
        let mut statics = Vec::new();
        for a in axles {
            let w: Vec<usize> = p
                .model()
                .wheels
                .iter()
                .filter(|w| w.axle == a.as_str())
                .map(|w| w.force_output)
                .collect();
            if w.is_empty() {
                return None;
            }
            statics.push(w.iter().map(|&i| y0[i]).sum());
            wheels.push(w);
        }
        Some(AxleTrace {
            force: vec![Vec::with_capacity(capacity); wheels.len()],
            wheels,
            statics,
            t: Vec::with_capacity(capacity),
        })
    }
}

impl Recorder for AxleTrace {
    fn record(&mut self, t: f64, _x: &[f64], _u: &[f64], y: &[f64]) {
        self.t.push(t);
        for ((w, f0), out) in self.wheels.iter().zip(&self.statics).zip(&mut self.force) {
            out.push(w.iter().map(|&i| y[i]).sum::<f64>() - f0);
        }
    }
}

/// The dynamic tire force of `axles` of `model` in scenario `sc` over the first `window_s`
/// seconds after the transient (at most one road period).
pub fn trace(
    model: &'static ModelAbi,
    sc: &Scenario,
    axles: &[String],
    window_s: f64,
) -> Result<AxleTrace, SimError> {
    let p = build_params(model, &sc.overrides)?;
    let road = sc.road_input(&p)?;
    let mut s = sc.settings;
    s.record_s = window_s.min(s.record_s);
    let mut tr = AxleTrace::new(&p, axles, s.record_steps() as usize).ok_or_else(|| {
        ConfigError::Inconsistent(format!(
            "model `{}` lacks one of the axles {}",
            model.name,
            axles.join(", ")
        ))
    })?;
    simulate(&p, &road, &s, &mut tr)?;
    Ok(tr)
}
