//! The load recorder: per axle, the sum of its wheels' tire forces into batch statistics
//! (the DLC), and every road-damage metric of [`crate::METRICS`] over the same forces.

use serde::{Deserialize, Serialize};
use vdyn_dlc::{BatchStats, LaneLoad};
use vdyn_model::{ModelAbi, ParamSet, Real};

use crate::error::SimError;
use crate::metrics::{Measure, MetricLanes, MetricValues, Records, Scope, Setup, WheelAt, METRICS};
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

/// One axle's part of a record.
#[derive(Debug)]
struct Axle {
    name: &'static str,
    stats: BatchStats,
    /// Samples in which any of its wheels had lifted off.
    liftoff: u64,
}

/// One run's record, as the meter fills it: per axle its batches, and every metric's
/// buffers, all allocated when it is made ([`Record::new`]). It is filled in a lane of a
/// [`LaneMeter`] (between [`LaneMeter::enter`] and [`LaneMeter::leave`]); [`AxleMeter`] is one
/// in a lane of `f64`.
#[derive(Debug)]
pub struct Record {
    model: &'static ModelAbi,
    axles: Vec<Axle>,
    metrics: Records,
    samples: u64,
}

impl Record {
    /// A record for every axle of the model of `p` of `n_samples` taken every `dt` seconds
    /// at `speed_m_s`, in `n_batches` batches.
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
                Ok(Axle {
                    name,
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
        Ok(Record {
            model,
            axles,
            metrics: Records::new(&setup),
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
        let samples = self.samples;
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
                    liftoff_fraction: a.liftoff as f64 / samples.max(1) as f64,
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
        for m in METRICS {
            let values = match m.measure {
                Measure::Sample => self.metrics.finish(m, samples),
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

/// A lane's record while it is filled: its axles' batches (the running batch is in the
/// meter's vectors) and how many samples its running batch still takes.
#[derive(Debug)]
struct Slot {
    model: &'static ModelAbi,
    axles: Vec<Axle>,
    samples: u64,
    left_in_batch: u64,
}

/// Records of one model in every lane of `R` (see [`Record`]): per axle, the sum of its
/// wheels' tire forces ([`vdyn_model::Wheel::force_output`]) into batch statistics against the
/// axle's static load, the samples in which any of its wheels has lifted off (force ≤ 0), and
/// every metric of [`crate::METRICS`] over the wheel and axle forces, computed for all lanes
/// at once with the arithmetic of one lane, so a lane's results are those of the record
/// alone. Taking a sample allocates nothing; the methods that compute in lanes are inlined
/// into their caller (see [`vdyn_lanes::ObserveLanes`]).
#[derive(Debug)]
pub struct LaneMeter<R> {
    /// Each wheel's force output, in the model's wheel order.
    outputs: Vec<usize>,
    /// Per axle: its wheels.
    axle_wheels: Vec<Vec<usize>>,
    slots: Vec<Option<Slot>>,
    /// Per axle, the running batch of every lane; the lift-offs.
    loads: Vec<LaneLoad<R>>,
    lifted: Vec<R>,
    metrics: MetricLanes<R>,
    /// This sample's wheel and axle forces, N.
    wheel_f: Vec<R>,
    axle_f: Vec<R>,
}

impl<R: Real> LaneMeter<R> {
    /// A meter for the model `model` with no records.
    pub fn new(model: &ModelAbi) -> Self {
        let axles = model.axles.len();
        let wheels = model.wheels.len();
        let zero = R::from(0.0);
        LaneMeter {
            outputs: model.wheels.iter().map(|w| w.force_output).collect(),
            axle_wheels: model
                .axles
                .iter()
                .map(|&name| {
                    let on_axle = model.wheels.iter().enumerate();
                    on_axle
                        .filter(|(_, w)| w.axle == name)
                        .map(|(i, _)| i)
                        .collect()
                })
                .collect(),
            slots: (0..R::LANES).map(|_| None).collect(),
            loads: vec![LaneLoad::new(); axles],
            lifted: vec![zero; axles],
            metrics: MetricLanes::new(axles, wheels),
            wheel_f: vec![zero; wheels],
            axle_f: vec![zero; axles],
        }
    }

    /// Lane `i` fills `record` (a new one, with no samples) from now on.
    pub fn enter(&mut self, i: usize, record: Record) {
        let Some(slot) = self.slots.get_mut(i) else {
            return;
        };
        let left_in_batch = batch_len(&record.axles);
        for (a, l) in record.axles.iter().zip(&mut self.lifted) {
            l.set_lane(i, a.liftoff as f64);
        }
        for l in &mut self.loads {
            l.clear(i);
        }
        self.metrics.enter(i, record.metrics);
        *slot = Some(Slot {
            model: record.model,
            axles: record.axles,
            samples: record.samples,
            left_in_batch,
        });
    }

    /// The record lane `i` filled (none for an empty lane), which leaves it.
    pub fn leave(&mut self, i: usize) -> Option<Record> {
        let mut slot = self.slots.get_mut(i)?.take()?;
        for (a, (l, lifted)) in slot
            .axles
            .iter_mut()
            .zip(self.loads.iter_mut().zip(&self.lifted))
        {
            let partial = l.take(i, a.stats.f_static());
            if partial.count() > 0 {
                // The running batch started empty: it cannot be refused.
                let _ = a.stats.push_batch(partial);
            }
            a.liftoff = lifted.lane(i) as u64;
        }
        Some(Record {
            model: slot.model,
            axles: slot.axles,
            metrics: self.metrics.leave(i)?,
            samples: slot.samples,
        })
    }

    /// One sample from the outputs `y` of the model (its wheels' tire forces), in the lanes
    /// where `live` is true.
    #[inline(always)]
    pub fn record(&mut self, y: &[R], live: &[bool]) {
        let (zero, one) = (R::from(0.0), R::from(1.0));
        let live_mask = R::from_fn(|i| {
            let filled = self.slots.get(i).is_some_and(Option::is_some);
            if filled && live.get(i) == Some(&true) {
                1.0
            } else {
                0.0
            }
        });
        for (f, &o) in self.wheel_f.iter_mut().zip(&self.outputs) {
            *f = y.get(o).copied().unwrap_or(R::from(f64::NAN));
        }
        for (((wheels, af), load), lifted) in self
            .axle_wheels
            .iter()
            .zip(&mut self.axle_f)
            .zip(&mut self.loads)
            .zip(&mut self.lifted)
        {
            let mut sum = zero;
            let mut any = zero;
            for &w in wheels {
                let f = self.wheel_f.get(w).copied().unwrap_or(zero);
                sum = sum + f;
                // 1 where this wheel is off the road (a NaN force counts: its mean is NaN).
                any = R::select_gt(f, zero, any, one);
            }
            load.push(sum, live_mask);
            *lifted = *lifted + any * live_mask;
            *af = sum;
        }
        self.metrics
            .push(&self.axle_f, &self.wheel_f, live, live_mask);
        for i in 0..R::LANES {
            let Some(Some(slot)) = self.slots.get_mut(i) else {
                continue;
            };
            if live.get(i) != Some(&true) {
                continue;
            }
            slot.samples += 1;
            slot.left_in_batch -= 1;
            if slot.left_in_batch == 0 {
                // A batch is complete: into the lane's record, and a new one begins.
                for (a, l) in slot.axles.iter_mut().zip(&mut self.loads) {
                    let b = l.take(i, a.stats.f_static());
                    let _ = a.stats.push_batch(b);
                }
                slot.left_in_batch = batch_len(&slot.axles);
            }
        }
    }
}

/// The samples of one batch of a record's axles (the same for all; none without axles).
fn batch_len(axles: &[Axle]) -> u64 {
    axles.first().map_or(u64::MAX, |a| a.stats.batch_len())
}

/// Records, per axle, the sum of its wheels' tire forces against the axle's static load, and
/// every metric of [`crate::METRICS`] over the same forces: one [`Record`] filled in a
/// [`LaneMeter`] of one `f64` lane (the scalar runs; the lane runs give the same numbers).
/// Every buffer is allocated by [`AxleMeter::new`]; recording a sample allocates nothing.
pub struct AxleMeter {
    lane: LaneMeter<f64>,
    /// The record, once it has left the lane ([`AxleMeter::results`]).
    record: Option<Record>,
}

impl AxleMeter {
    /// A meter filling `record`, from its first sample on (a new record).
    pub fn new(record: Record) -> Self {
        let mut lane = LaneMeter::new(record.model);
        lane.enter(0, record);
        AxleMeter { lane, record: None }
    }

    /// Samples recorded so far.
    pub fn samples(&self) -> u64 {
        match (&self.record, self.lane.slots.first()) {
            (Some(r), _) => r.samples,
            (None, Some(Some(s))) => s.samples,
            _ => 0,
        }
    }

    /// The results per axle, in the model's axle order, and the vehicle's metrics
    /// ([`Record::results`]). Ends the record: later samples are not taken.
    pub fn results(&mut self) -> Result<Measured, SimError> {
        if let Some(r) = self.lane.leave(0) {
            self.record = Some(r);
        }
        match &mut self.record {
            Some(r) => r.results(),
            None => Err(SimError::NotRun),
        }
    }

    /// Record one sample from the outputs `y` of a model (its wheels' tire forces).
    #[inline]
    pub fn record_outputs(&mut self, y: &[f64]) {
        self.lane.record(y, &[true]);
    }
}

impl Recorder for AxleMeter {
    #[inline]
    fn record(&mut self, _t: f64, _x: &[f64], _u: &[f64], y: &[f64]) {
        self.record_outputs(y);
    }
}
