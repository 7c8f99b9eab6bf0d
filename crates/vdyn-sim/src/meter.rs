//! The load recorder: per axle, the sum of its wheels' tire forces into batch statistics
//! (the DLC), and every road-damage metric of [`crate::METRICS`] over the same forces.

use serde::{Deserialize, Serialize};
use vdyn_dlc::BatchStats;
use vdyn_model::ParamSet;

use crate::error::SimError;
use crate::metrics::{Accumulator, Measure, MetricValues, Sample, Scope, Setup, WheelAt, METRICS};
use crate::simulate::Recorder;
use crate::source::model_offsets;

/// DLC results of one axle over one record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxleResult {
    /// Axle name, as in the spec ("1".."6").
    pub axle: String,
    /// Static axle load (sum of its wheels at the equilibrium), N.
    pub static_load_n: f64,
    /// DLC `std(F)/F_static` of the whole record.
    pub dlc: f64,
    /// Its batch-means standard error.
    pub dlc_stderr: f64,
    /// The paper's form `rms(F − F_static)/F_static` (Eqs. 22-23).
    pub dlc_rms: f64,
    /// Fraction of recorded samples in which any wheel of the axle had zero contact force.
    pub liftoff_fraction: f64,
    /// Mean axle force, N.
    pub mean_n: f64,
    /// Smallest axle force, N.
    pub min_n: f64,
    /// Largest axle force, N.
    pub max_n: f64,
    /// DLC of each batch (for paired ΔDLC).
    pub batch_dlcs: Vec<f64>,
    /// The axle's road-damage metrics by name ([`crate::METRICS`] of [`Scope::Axle`]).
    #[serde(default, skip_serializing_if = "MetricValues::is_empty")]
    pub metrics: MetricValues,
}

/// What a record measured: every axle's results and the vehicle's metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Per axle, in the model's axle order.
    pub axles: Vec<AxleResult>,
    /// The vehicle's road-damage metrics by name ([`crate::METRICS`] of [`Scope::Vehicle`]).
    pub metrics: MetricValues,
}

struct Axle {
    name: &'static str,
    /// Its wheels, as indices into the meter's wheels.
    wheels: Vec<usize>,
    stats: BatchStats,
    liftoff: u64,
}

/// Records, per axle, the sum of its wheels' tire forces ([`vdyn_model::Wheel::force_output`])
/// against the axle's static load from the outputs at equilibrium, counts the samples in
/// which any of its wheels has lifted off (force ≤ 0), and feeds the wheel and axle forces
/// of every sample to the metrics of [`crate::METRICS`]. Every buffer is allocated by
/// [`AxleMeter::new`]; recording a sample allocates nothing.
pub struct AxleMeter {
    axles: Vec<Axle>,
    /// Each wheel's force output, in the model's wheel order.
    outputs: Vec<usize>,
    /// This sample's wheel and axle forces, N.
    wheel_f: Vec<f64>,
    axle_f: Vec<f64>,
    /// The accumulators of the metrics measured from the force history, in [`METRICS`]
    /// order.
    accumulators: Vec<Box<dyn Accumulator>>,
    samples: u64,
}

impl AxleMeter {
    /// A meter for every axle of the model of `p` over a record of `n_samples` taken every
    /// `dt` seconds at `speed_m_s`, in `n_batches` batches.
    pub fn new(
        p: &ParamSet,
        n_samples: u64,
        n_batches: usize,
        speed_m_s: f64,
        dt: f64,
    ) -> Result<Self, SimError> {
        let model = p.model();
        let loads = vdyn_analysis::static_axle_loads(p);
        let wheel_loads = vdyn_analysis::static_wheel_loads(p);
        let offsets = model_offsets(p);
        let axles = model
            .axles
            .iter()
            .zip(&loads)
            .map(|(&name, &f_static)| {
                let wheels = model
                    .wheels
                    .iter()
                    .enumerate()
                    .filter(|(_, w)| w.axle == name)
                    .map(|(i, _)| i)
                    .collect();
                Ok(Axle {
                    name,
                    wheels,
                    stats: BatchStats::for_record(f_static, n_samples, n_batches)?,
                    liftoff: 0,
                })
            })
            .collect::<Result<_, SimError>>()?;
        let wheels: Vec<WheelAt> = model
            .wheels
            .iter()
            .zip(&wheel_loads)
            .map(|(w, &static_n)| WheelAt {
                track: model
                    .roads
                    .get(w.road)
                    .map_or(vdyn_model::Track::Left, |r| r.track),
                offset_m: offsets.get(w.road).copied().unwrap_or(0.0),
                static_n,
            })
            .collect();
        let setup = Setup {
            static_axles: &loads,
            wheels: &wheels,
            speed_m_s,
            dt,
            samples: n_samples,
        };
        let accumulators = METRICS
            .iter()
            .filter_map(|m| match m.measure {
                Measure::Sample(start) => Some(start(&setup)),
                Measure::Gaussian => None,
            })
            .collect();
        Ok(AxleMeter {
            axles,
            outputs: model.wheels.iter().map(|w| w.force_output).collect(),
            wheel_f: vec![0.0; model.wheels.len()],
            axle_f: vec![0.0; model.axles.len()],
            accumulators,
            samples: 0,
        })
    }

    /// Samples recorded so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The results per axle, in the model's axle order, and the vehicle's metrics. Fails if
    /// any DLC statistic is not finite; a metric the record cannot give (a record shorter
    /// than the vehicle) is left out.
    pub fn results(&mut self) -> Result<Measured, SimError> {
        let mut axles = self
            .axles
            .iter()
            .map(|a| {
                let total = a.stats.total();
                let dlc = a.stats.dlc()?;
                let r = AxleResult {
                    axle: a.name.to_string(),
                    static_load_n: total.f_static(),
                    dlc: dlc.value,
                    dlc_stderr: dlc.stderr,
                    dlc_rms: total.dlc_rms(),
                    liftoff_fraction: a.liftoff as f64 / self.samples.max(1) as f64,
                    mean_n: total.mean(),
                    min_n: total.min(),
                    max_n: total.max(),
                    batch_dlcs: a.stats.batch_dlcs().collect(),
                    metrics: MetricValues::new(),
                };
                let all = [r.dlc, r.dlc_stderr, r.dlc_rms, r.mean_n, r.min_n, r.max_n];
                if all.iter().chain(&r.batch_dlcs).all(|v| v.is_finite()) {
                    Ok(r)
                } else {
                    Err(SimError::NonFiniteResult(format!(
                        "tire force statistics of axle {} are not finite",
                        a.name
                    )))
                }
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        let dlc: Vec<f64> = axles.iter().map(|a| a.dlc).collect();
        let mut vehicle = MetricValues::new();
        let mut acc = self.accumulators.iter_mut();
        for m in METRICS {
            let values = match m.measure {
                Measure::Sample(_) => acc.next().map_or_else(Vec::new, |a| a.finish(&dlc)),
                Measure::Gaussian => dlc
                    .iter()
                    .map(|&s| m.gaussian.map_or(f64::NAN, |g| g(s)))
                    .collect(),
            };
            let finite = |v: &&f64| v.is_finite();
            match m.scope {
                Scope::Axle => {
                    for (a, v) in axles.iter_mut().zip(&values).filter(|(_, v)| finite(v)) {
                        a.metrics.insert(m.name.to_string(), *v);
                    }
                }
                Scope::Vehicle => {
                    if let Some(v) = values.first().filter(finite) {
                        vehicle.insert(m.name.to_string(), *v);
                    }
                }
            }
        }
        Ok(Measured {
            axles,
            metrics: vehicle,
        })
    }
}

impl Recorder for AxleMeter {
    #[inline]
    fn record(&mut self, _t: f64, _x: &[f64], _u: &[f64], y: &[f64]) {
        self.record_outputs(y);
    }
}

impl AxleMeter {
    /// Record one sample from the outputs `y` of a model (its wheels' tire forces).
    #[inline]
    pub fn record_outputs(&mut self, y: &[f64]) {
        for (f, &o) in self.wheel_f.iter_mut().zip(&self.outputs) {
            *f = y.get(o).copied().unwrap_or(f64::NAN);
        }
        for (a, af) in self.axles.iter_mut().zip(&mut self.axle_f) {
            let mut sum = 0.0;
            let mut lifted = false;
            for &w in &a.wheels {
                let f = self.wheel_f[w];
                sum += f;
                lifted |= f <= 0.0;
            }
            a.stats.push(sum);
            a.liftoff += u64::from(lifted);
            *af = sum;
        }
        let s = Sample {
            axles: &self.axle_f,
            wheels: &self.wheel_f,
        };
        for acc in &mut self.accumulators {
            acc.push(&s);
        }
        self.samples += 1;
    }
}
