//! The DLC recorder: per axle, the sum of its wheels' tire forces into batch statistics.

use serde::{Deserialize, Serialize};
use vdyn_dlc::BatchStats;
use vdyn_model::ParamSet;

use crate::error::SimError;
use crate::simulate::Recorder;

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
}

struct Axle {
    name: &'static str,
    wheels: Vec<usize>,
    stats: BatchStats,
    liftoff: u64,
}

/// Records, per axle, the sum of its wheels' tire forces ([`vdyn_model::Wheel::force_output`])
/// against the axle's static load from the outputs at equilibrium, and counts the samples in
/// which any of its wheels has lifted off (force ≤ 0).
pub struct AxleMeter {
    axles: Vec<Axle>,
    samples: u64,
}

impl AxleMeter {
    /// A meter for every axle of the model of `p` over a record of `n_samples`, in
    /// `n_batches` batches.
    pub fn new(p: &ParamSet, n_samples: u64, n_batches: usize) -> Result<Self, SimError> {
        let model = p.model();
        let loads = vdyn_analysis::static_axle_loads(p);
        let axles = model
            .axles
            .iter()
            .zip(loads)
            .map(|(&name, f_static)| {
                let wheels = model
                    .wheels
                    .iter()
                    .filter(|w| w.axle == name)
                    .map(|w| w.force_output)
                    .collect();
                Ok(Axle {
                    name,
                    wheels,
                    stats: BatchStats::for_record(f_static, n_samples, n_batches)?,
                    liftoff: 0,
                })
            })
            .collect::<Result<_, SimError>>()?;
        Ok(AxleMeter { axles, samples: 0 })
    }

    /// Samples recorded so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The results per axle, in the model's axle order. Fails if any is not finite.
    pub fn results(&self) -> Result<Vec<AxleResult>, SimError> {
        self.axles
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
            .collect()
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
        for a in &mut self.axles {
            let mut sum = 0.0;
            let mut lifted = false;
            for &w in &a.wheels {
                let f = y.get(w).copied().unwrap_or(f64::NAN);
                sum += f;
                lifted |= f <= 0.0;
            }
            a.stats.push(sum);
            a.liftoff += u64::from(lifted);
        }
        self.samples += 1;
    }
}
