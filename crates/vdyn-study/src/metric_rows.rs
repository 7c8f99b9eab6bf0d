//! The road-damage rows of a study: every metric of [`vdyn_sim::METRICS`] per model,
//! variant, road, speed and axle (or the vehicle), pooled over seeds, from the time-domain
//! records; the spectral method makes the same rows from its Gaussian estimates
//! ([`crate::spectral`]).

use vdyn_sim::{Metric, Scope, METRICS};

use crate::config::StudyConfig;
use crate::delta::{group, mean};
use crate::record::ScenarioRecord;
use crate::variants::Variants;

/// One metric of one axle (or of the vehicle) of one model at one road class and speed.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricRow {
    /// Model name.
    pub model: String,
    /// Parameter variant (index into [`Variants`]; 0 in a study without variants).
    pub variant: usize,
    /// Road class letter.
    pub road: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Axle name; `None` for a metric of the vehicle ([`Scope::Vehicle`]).
    pub axle: Option<String>,
    /// The metric.
    pub metric: &'static Metric,
    /// How the value was formed: `sample` (from the simulated force history) or `gaussian`
    /// (the Gaussian formula of a DLC: every spectral row, and a time-domain metric measured
    /// that way).
    pub estimate: &'static str,
    /// The value, mean over seeds.
    pub value: f64,
    /// Seeds pooled (0 for a spectral row).
    pub seeds: usize,
}

impl MetricRow {
    /// The `axle` cell of the tables: the axle's name, or `vehicle`.
    pub fn axle_label(&self) -> &str {
        self.axle.as_deref().unwrap_or("vehicle")
    }
}

/// Metric rows for every model, variant, road, speed, axle and metric with at least one
/// finished seed that has the metric, in the order models, variants, roads, speeds, axles
/// (the vehicle last), metrics in table order.
pub fn metric_rows(
    c: &StudyConfig,
    variants: &Variants,
    records: &[ScenarioRecord],
) -> Vec<MetricRow> {
    let mut out = Vec::new();
    for m in &c.models {
        for k in 0..variants.len() {
            let own = variants.of_model(m, k);
            for r in &c.roads {
                for &v in &c.speeds_kmh {
                    let g = group(c, records, (m, own), r, v);
                    let Some(first) = g.first() else { continue };
                    let row = |axle: Option<&str>, metric: &'static Metric, values: Vec<f64>| {
                        (!values.is_empty()).then(|| MetricRow {
                            model: m.clone(),
                            variant: k,
                            road: r.clone(),
                            speed_kmh: v,
                            axle: axle.map(str::to_string),
                            metric,
                            estimate: metric.measure.name(),
                            seeds: values.len(),
                            value: mean(values.into_iter()),
                        })
                    };
                    for a in &first.axles {
                        for metric in METRICS.iter().filter(|x| x.scope == Scope::Axle) {
                            let values = g
                                .iter()
                                .filter_map(|rec| rec.axle(&a.axle)?.metrics.get(metric.name))
                                .copied()
                                .collect();
                            out.extend(row(Some(&a.axle), metric, values));
                        }
                    }
                    for metric in METRICS.iter().filter(|x| x.scope == Scope::Vehicle) {
                        let values = g
                            .iter()
                            .filter_map(|rec| rec.metrics.get(metric.name))
                            .copied()
                            .collect();
                        out.extend(row(None, metric, values));
                    }
                }
            }
        }
    }
    out
}

/// The Gaussian estimates of every axle metric that has one ([`Metric::gaussian`]) for an
/// axle of DLC `dlc`: what the spectral method reports.
pub fn gaussian_metrics(dlc: f64) -> impl Iterator<Item = (&'static Metric, f64)> {
    METRICS
        .iter()
        .filter(|m| m.scope == Scope::Axle)
        .filter_map(move |m| Some((m, (m.gaussian?)(dlc))))
}

#[cfg(test)]
mod tests {
    use vdyn_sim::{AxleResult, MetricValues};

    use super::*;
    use crate::key::ScenarioKey;

    fn record(seed: u64, fourth: Option<f64>, aggregate: Option<f64>) -> ScenarioRecord {
        let named = |name: &str, v: Option<f64>| -> MetricValues {
            v.map(|v| (name.to_string(), v)).into_iter().collect()
        };
        ScenarioRecord {
            key: ScenarioKey {
                model: "m".into(),
                road: "A".into(),
                speed_kmh: 50.0,
                seed,
                overrides: Vec::new(),
            },
            samples: 10,
            axles: vec![AxleResult {
                axle: "1".into(),
                static_load_n: 1.0,
                dlc: 0.1,
                dlc_stderr: 0.0,
                dlc_rms: 0.1,
                liftoff_fraction: 0.0,
                mean_n: 1.0,
                min_n: 1.0,
                max_n: 1.0,
                batch_dlcs: vec![0.1, 0.1],
                metrics: named("fourth_power", fourth),
            }],
            metrics: named("aggregate_p95", aggregate),
            refined: None,
        }
    }

    #[test]
    fn a_metric_is_the_mean_over_the_seeds_that_have_it() {
        let c = StudyConfig {
            models: vec!["m".into()],
            roads: vec!["A".into()],
            speeds_kmh: vec![50.0],
            seeds: vec![1, 2, 3],
            ..StudyConfig::default()
        };
        let variants = Variants::resolve(&[], &c.models, |_, _| false);
        let records = [
            record(1, Some(1.0), Some(2.0)),
            record(2, Some(3.0), None),
            record(3, None, None),
        ];
        let rows = metric_rows(&c, &variants, &records);
        let names: Vec<(&str, &str, f64, usize)> = rows
            .iter()
            .map(|r| (r.axle_label(), r.metric.name, r.value, r.seeds))
            .collect();
        assert_eq!(
            names,
            [
                ("1", "fourth_power", 2.0, 2),
                ("vehicle", "aggregate_p95", 2.0, 1)
            ]
        );
        assert_eq!(rows[0].estimate, "sample");
    }
}
