//! Road-damage metrics as a table: each a named [`Metric`] record with its unit, its
//! description (formula and source), how it accumulates over a record and how it finishes,
//! and its Gaussian value from the DLC where one exists (what the spectral method reports).
//!
//! The meter ([`crate::AxleMeter`], and in SIMD lanes [`crate::LaneMeter`]) runs every metric
//! of [`METRICS`] in the step loop, the journal stores each value under its name, and the
//! study's `metrics.csv` and `report.md` iterate the same table. **Adding a metric** touches
//! two files: a file here with its [`Metric`] and, measured from the force history, its
//! record and lane accumulator (a `Record` of one run, `Lanes` of every lane's in vectors,
//! the arithmetic written once, generic over the lane type), and in this file one line in
//! [`METRICS`] and its fields in `Records` and `MetricLanes`.
//!
//! Forces enter as seen by the road: each wheel's total tire force, and each axle's as the
//! sum of its wheels; both against their static values at the equilibrium.

mod aggregate;
mod fourth_power;
mod stress_factor;

use std::collections::BTreeMap;

use vdyn_model::{Real, Track};

/// Every metric, in the order of the tables.
pub static METRICS: &[Metric] = &[
    fourth_power::METRIC,
    stress_factor::METRIC,
    aggregate::METRIC,
];

/// Metric values by metric name (one axle's, or one scenario's).
pub type MetricValues = BTreeMap<String, f64>;

/// What a metric is measured for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// One value per axle.
    Axle,
    /// One value per scenario, over the vehicle's axles.
    Vehicle,
}

/// How the time domain measures a metric.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// Accumulated over the simulated force history (every buffer allocated when the record
    /// is made; none in the step loop).
    Sample,
    /// From the measured DLC by the metric's Gaussian formula ([`Metric::gaussian`]).
    Gaussian,
}

impl Measure {
    /// The name in the tables' `estimate` column: `sample` or `gaussian`.
    pub fn name(&self) -> &'static str {
        match self {
            Measure::Sample => "sample",
            Measure::Gaussian => "gaussian",
        }
    }
}

/// One road-damage metric.
#[derive(Clone, Copy)]
pub struct Metric {
    /// Its name: the key in the journal and the `metric` column of the tables.
    pub name: &'static str,
    /// Its unit (`1`: a ratio).
    pub unit: &'static str,
    /// What it is: its formula and its source.
    pub description: &'static str,
    /// Per axle or per vehicle.
    pub scope: Scope,
    /// How the time domain measures it.
    pub measure: Measure,
    /// Its value for Gaussian forces of DLC `s` (an axle metric), where one exists: the
    /// spectral method's estimate.
    pub gaussian: Option<fn(f64) -> f64>,
    /// Bytes it keeps per recorded sample (the study's memory estimate).
    pub bytes_per_sample: f64,
}

/// Metrics are known by their names (unique in [`METRICS`]).
impl PartialEq for Metric {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

impl std::fmt::Debug for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

/// The metric called `name`.
pub fn metric(name: &str) -> Option<&'static Metric> {
    METRICS.iter().find(|m| m.name == name)
}

/// One wheel as the metrics see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelAt {
    /// The wheel path it runs in.
    pub track: Track,
    /// Distance behind the front axle's contact point, m.
    pub offset_m: f64,
    /// Static tire force, N.
    pub static_n: f64,
}

/// What a metric's accumulator is made for: the vehicle and the record.
#[derive(Clone, Copy, Debug)]
pub struct Setup<'a> {
    /// Static load of each axle, N, in the model's axle order.
    pub static_axles: &'a [f64],
    /// Every wheel, in the model's wheel order.
    pub wheels: &'a [WheelAt],
    /// Forward speed, m/s.
    pub speed_m_s: f64,
    /// Time between samples, s.
    pub dt: f64,
    /// Samples of the record.
    pub samples: u64,
}

/// `new` in the lanes where `live` is 1, `old` where it is 0.
#[inline(always)]
pub(crate) fn keep<R: Real>(live: R, new: R, old: R) -> R {
    R::select_gt(live, R::from(0.5), new, old)
}

/// One record's metrics measured from the force history ([`Measure::Sample`]).
#[derive(Debug)]
pub(crate) struct Records {
    fourth_power: fourth_power::Record,
    aggregate: aggregate::Record,
}

impl Records {
    /// For a record of `setup`, every buffer allocated.
    pub(crate) fn new(setup: &Setup<'_>) -> Self {
        Records {
            fourth_power: fourth_power::Record::new(setup),
            aggregate: aggregate::Record::new(setup),
        }
    }

    /// The values of metric `m` after `samples` samples: one per axle ([`Scope::Axle`]) or
    /// one ([`Scope::Vehicle`]), NaN where the record cannot give one (a record shorter than
    /// the vehicle); none for a metric not measured from the history.
    pub(crate) fn finish(&mut self, m: &Metric, samples: u64) -> Vec<f64> {
        if *m == fourth_power::METRIC {
            self.fourth_power.finish(samples)
        } else if *m == aggregate::METRIC {
            vec![self.aggregate.finish()]
        } else {
            Vec::new()
        }
    }
}

/// The [`Records`] of every lane of `R`, their running sums in vectors.
#[derive(Debug)]
pub(crate) struct MetricLanes<R> {
    fourth_power: fourth_power::Lanes<R>,
    aggregate: aggregate::Lanes<R>,
    /// Each lane's records (the aggregate's are with its lanes).
    fourth_power_records: Vec<Option<fourth_power::Record>>,
}

impl<R: Real> MetricLanes<R> {
    /// For a vehicle of `axles` axles and `wheels` wheels.
    pub(crate) fn new(axles: usize, wheels: usize) -> Self {
        MetricLanes {
            fourth_power: fourth_power::Lanes::new(axles),
            aggregate: aggregate::Lanes::new(wheels),
            fourth_power_records: (0..R::LANES).map(|_| None).collect(),
        }
    }

    /// Lane `i` continues `r`.
    pub(crate) fn enter(&mut self, i: usize, r: Records) {
        self.fourth_power.enter(i, &r.fourth_power);
        self.aggregate.enter(i, r.aggregate);
        if let Some(slot) = self.fourth_power_records.get_mut(i) {
            *slot = Some(r.fourth_power);
        }
    }

    /// One sample of the axle and wheel forces, N, in the lanes of `live` (1 in `live_mask`).
    #[inline(always)]
    pub(crate) fn push(&mut self, axles: &[R], wheels: &[R], live: &[bool], live_mask: R) {
        self.fourth_power.push(axles, live_mask);
        self.aggregate.push(wheels, live);
    }

    /// Lane `i`'s records, which leave it.
    pub(crate) fn leave(&mut self, i: usize) -> Option<Records> {
        let mut fourth_power = self.fourth_power_records.get_mut(i)?.take()?;
        self.fourth_power.leave(i, &mut fourth_power);
        Some(Records {
            fourth_power,
            aggregate: self.aggregate.leave(i)?,
        })
    }
}

/// `E[(F/F_static)⁴]` of Gaussian forces `F ~ N(F_static, (s·F_static)²)` with DLC `s`:
/// `1 + 6s² + 3s⁴` (the moments 1, 0, s², 0, 3s⁴ of `F/F_static − 1`).
pub fn gaussian_fourth_moment(s: f64) -> f64 {
    let s2 = s * s;
    1.0 + 6.0 * s2 + 3.0 * s2 * s2
}

/// Bytes every metric keeps per recorded sample of one scenario.
pub fn metric_bytes_per_sample() -> f64 {
    METRICS.iter().map(|m| m.bytes_per_sample).sum()
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    /// The values of `metric` over a record of `samples` taken every `dt` at `speed`, the
    /// wheels' forces at sample `k` given by `force(k, wheel)` (axle `i`'s force the sum of
    /// the wheels `axles[i]`), in one lane of `f64`.
    fn run(
        metric: &Metric,
        wheels: &[WheelAt],
        axles: &[&[usize]],
        (samples, dt, speed): (u64, f64, f64),
        force: impl Fn(u64, usize) -> f64,
    ) -> Vec<f64> {
        let static_axles: Vec<f64> = axles
            .iter()
            .map(|w| w.iter().map(|&i| wheels[i].static_n).sum())
            .collect();
        let setup = Setup {
            static_axles: &static_axles,
            wheels,
            speed_m_s: speed,
            dt,
            samples,
        };
        assert_eq!(metric.measure, Measure::Sample, "{}", metric.name);
        let mut lanes = MetricLanes::<f64>::new(axles.len(), wheels.len());
        lanes.enter(0, Records::new(&setup));
        let mut w = vec![0.0; wheels.len()];
        let mut a = vec![0.0; axles.len()];
        for k in 0..samples {
            for (i, f) in w.iter_mut().enumerate() {
                *f = force(k, i);
            }
            for (f, ws) in a.iter_mut().zip(axles) {
                *f = ws.iter().map(|&i| w[i]).sum();
            }
            lanes.push(&a, &w, &[true], 1.0);
        }
        let mut records = lanes.leave(0).expect("the lane's records");
        records.finish(metric, samples)
    }

    fn wheel(track: Track, offset_m: f64, static_n: f64) -> WheelAt {
        WheelAt {
            track,
            offset_m,
            static_n,
        }
    }

    #[test]
    fn the_table_is_consistent() {
        for (i, m) in METRICS.iter().enumerate() {
            assert!(
                METRICS[..i].iter().all(|o| o.name != m.name),
                "{} twice",
                m.name
            );
            assert_eq!(metric(m.name).map(|x| x.name), Some(m.name));
            if let Measure::Gaussian = m.measure {
                assert!(
                    m.gaussian.is_some(),
                    "{} needs its Gaussian formula",
                    m.name
                );
                assert_eq!(
                    m.scope,
                    Scope::Axle,
                    "a Gaussian formula is of an axle's DLC"
                );
            }
            assert!(!m.description.is_empty() && !m.unit.is_empty());
        }
        assert_eq!(metric_bytes_per_sample(), 16.0);
    }

    #[test]
    fn a_constant_force_gives_one() {
        let wheels = [
            wheel(Track::Left, 0.0, 2.0e4),
            wheel(Track::Right, 0.0, 2.0e4),
            wheel(Track::Left, 3.3, 4.0e4),
            wheel(Track::Right, 3.3, 4.0e4),
        ];
        let axles: [&[usize]; 2] = [&[0, 1], &[2, 3]];
        for m in METRICS {
            let values = match m.measure {
                Measure::Sample => run(m, &wheels, &axles, (2000, 1e-3, 20.0), |_, w| {
                    wheels[w].static_n
                }),
                Measure::Gaussian => vec![m.gaussian.map_or(f64::NAN, |g| g(0.0)); 2],
            };
            for v in values {
                assert!((v - 1.0).abs() < 1e-14, "{}: {v}", m.name);
            }
        }
    }

    #[test]
    fn a_gaussian_force_gives_eisenmanns_stress_factor() {
        // F = F_static·(1 + s·z), z standard normal (Box–Muller): E[(F/F_static)⁴] is
        // 1 + 6s² + 3s⁴ (the Gaussian moments 1, 3 of z², z⁴).
        let s = 0.15;
        let f0 = 5.0e4;
        let n = 2_000_000;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let z: Vec<f64> = (0..n)
            .map(|_| {
                let (u1, u2): (f64, f64) = (rng.gen(), rng.gen());
                (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
            })
            .collect();
        let wheels = [wheel(Track::Left, 0.0, f0)];
        let v = run(
            &fourth_power::METRIC,
            &wheels,
            &[&[0]],
            (n as u64, 1e-3, 20.0),
            |k, _| f0 * (1.0 + s * z[k as usize]),
        );
        let expected = gaussian_fourth_moment(s);
        // The sample mean of (1 + s·z)⁴ has a standard error of about 4.5e-4 here.
        assert!((v[0] - expected).abs() < 1.5e-3, "{} vs {expected}", v[0]);
        assert!((expected - (1.0 + 6.0 * 0.0225 + 3.0 * 0.0225 * 0.0225)).abs() < 1e-15);
    }

    #[test]
    fn the_aggregate_force_reads_every_tire_where_it_passes() {
        // Left path: a front and a rear tire 1.234 m apart (12.34 samples at 10 m/s and
        // 10 ms) on a road whose force grows linearly along it, h(x) = F_static·(1 + c·x):
        // the front tire sees h(v·t), the rear h(v·t − a). Read where each passes, both give
        // h(x), so A(x) = (1 + c·x)⁴ exactly (the interpolation is exact on a linear
        // history). Right path: constant forces, A = 1: the left path is the larger.
        let (v, dt, a, c, f0) = (10.0, 0.01, 1.234, 0.02, 3.0e4);
        let n = 500_u64;
        let wheels = [
            wheel(Track::Left, 0.0, f0),
            wheel(Track::Right, 0.0, f0),
            wheel(Track::Left, a, f0),
            wheel(Track::Right, a, f0),
        ];
        let h = |x: f64| f0 * (1.0 + c * x);
        let got = run(
            &aggregate::METRIC,
            &wheels,
            &[&[0, 1], &[2, 3]],
            (n, dt, v),
            |k, w| {
                let t = k as f64 * dt;
                match w {
                    0 => h(v * t),
                    2 => h(v * t - a),
                    _ => f0,
                }
            },
        );
        // Positions from the first sample at which the rear tire has passed a point the
        // front tire's record covers: k ≥ ⌈a/(v·dt)⌉ = 13, x_k = v·t_k − a.
        let mut expected: Vec<f64> = (13..n)
            .map(|k| (1.0 + c * (v * k as f64 * dt - a)).powi(4))
            .collect();
        expected.sort_by(f64::total_cmp);
        let h95 = 0.95 * (expected.len() - 1) as f64;
        let lo = h95.floor() as usize;
        let p95 = expected[lo] + (h95 - lo as f64) * (expected[lo + 1] - expected[lo]);
        assert!((got[0] - p95).abs() < 1e-12 * p95, "{} vs {p95}", got[0]);
    }

    #[test]
    fn a_record_shorter_than_the_vehicle_has_no_aggregate() {
        let wheels = [wheel(Track::Left, 0.0, 1.0), wheel(Track::Left, 14.0, 1.0)];
        let v = run(
            &aggregate::METRIC,
            &wheels,
            &[&[0], &[1]],
            (100, 1e-3, 20.0),
            |_, _| 1.0,
        );
        assert!(v[0].is_nan(), "14 m of vehicle, 2 m of record: {}", v[0]);
    }

    #[test]
    fn the_percentile_is_linear_between_order_statistics() {
        let mut v: Vec<f64> = (1..=101).rev().map(f64::from).collect();
        assert_eq!(aggregate::percentile(&mut v, 0.95), 96.0);
        assert_eq!(aggregate::percentile(&mut [2.0, 1.0], 0.95), 1.95);
        assert_eq!(aggregate::percentile(&mut [4.0], 0.95), 4.0);
        assert!(aggregate::percentile(&mut [], 0.95).is_nan());
    }
}
