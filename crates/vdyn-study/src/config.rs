//! The study configuration: what to simulate and how. Stored as `study.json`.

use serde::{Deserialize, Serialize};
use vdyn_road::{RoadClass, RoadError, RoadSpec, TrackModel};

use vdyn_sim::{
    no_duplicates, positive, sig, ConfigError, Integrator, Num, Override, RunawayLimit, Scenario,
    SimSettings,
};

use crate::key::ScenarioKey;
use crate::variants::Variants;

/// Version of vdyn, recorded in every `study.json`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// The paper's leaf-spring vehicle (its ΔDLC baseline).
pub const LEAF_MODEL: &str = "tractor_semitrailer_leaf";
/// The paper's air-spring vehicle (its ΔDLC variant).
pub const AIR_MODEL: &str = "tractor_semitrailer_air";
/// ISO 8608 classification band, lower limit (cycles/m).
pub const BAND_N_MIN: f64 = 0.011;
/// ISO 8608 classification band, upper limit (cycles/m).
pub const BAND_N_MAX: f64 = 2.83;
/// Default road length (m): also the profile's period, so a record is exactly one period.
pub const DEFAULT_LENGTH_M: f64 = 2000.0;
/// Default integration step (s).
pub const DEFAULT_DT_S: f64 = 1e-3;
/// Default fade-in time of the road (s).
pub const DEFAULT_RAMP_S: f64 = 2.0;
/// Default discarded transient (s): at least 6 decay times `1/(ζω)` of the slowest mode of
/// either semi-trailer variant (trailer roll: 4.8 s leaf, 4.5 s air).
pub const DEFAULT_TRANSIENT_S: f64 = 30.0;
/// How the right wheel path relates to the left one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Tracks {
    /// The same profile under both wheel paths (the paper's most likely reading).
    #[default]
    Identical,
    /// Independent profiles of the same class.
    Independent,
    /// Partially coherent profiles of an isotropic road, wheel paths `track_width_m` apart.
    Isotropic {
        /// Lateral distance of the wheel paths, m.
        track_width_m: f64,
    },
}

impl Tracks {
    /// The road generator's track model.
    pub fn model(self) -> TrackModel {
        match self {
            Tracks::Identical => TrackModel::Identical,
            Tracks::Independent => TrackModel::Independent,
            Tracks::Isotropic { track_width_m } => TrackModel::Isotropic { track_width_m },
        }
    }
}

/// The two models of a ΔDLC comparison: ΔDLC = (DLC_baseline − DLC_variant)/DLC_baseline.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Pair {
    /// The reference model (the paper's leaf-spring vehicle).
    pub baseline: String,
    /// The compared model (the paper's air-spring vehicle).
    pub variant: String,
}

impl Pair {
    /// The paper's pair: leaf springs as the baseline, air springs as the variant.
    pub fn paper() -> Self {
        Pair {
            baseline: LEAF_MODEL.into(),
            variant: AIR_MODEL.into(),
        }
    }

    /// The ΔDLC pair of a study of `models` given `baseline` and `variant` (either may be
    /// left out): a side not given is the paper's; with neither given, the paper's pair
    /// when both its vehicles are studied, else none. [`StudyConfig::validate`] refuses a
    /// pair outside the models.
    pub fn choose(
        baseline: Option<String>,
        variant: Option<String>,
        models: &[String],
    ) -> Option<Pair> {
        if baseline.is_none() && variant.is_none() {
            let paper = Pair::paper();
            let studied = |m: &String| models.contains(m);
            return (studied(&paper.baseline) && studied(&paper.variant)).then_some(paper);
        }
        Some(Pair {
            baseline: baseline.unwrap_or_else(|| LEAF_MODEL.into()),
            variant: variant.unwrap_or_else(|| AIR_MODEL.into()),
        })
    }
}

/// Everything that determines a study's numbers. Two runs with equal configurations give
/// bit-identical results; a study directory can only be resumed with an equal one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyConfig {
    /// Models to simulate, by compiled-in name.
    pub models: Vec<String>,
    /// ISO 8608 road classes, as letters.
    pub roads: Vec<String>,
    /// Forward speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Road seeds (one road realisation per class and seed, shared by all models and speeds).
    pub seeds: Vec<u64>,
    /// Road length and period, m; each record drives exactly this distance.
    pub length_m: f64,
    /// Lower band limit of the road spectrum, cycles/m.
    pub n_min: f64,
    /// Upper band limit of the road spectrum, cycles/m.
    pub n_max: f64,
    /// Largest sample spacing of the generated profile, m.
    pub dx_m: f64,
    /// Left/right track model.
    pub tracks: Tracks,
    /// Integration step (RK4) or sample interval (DP45), s. Every step is recorded.
    pub dt_s: f64,
    /// Integrator.
    pub integrator: Integrator,
    /// Fade-in time of the road, s.
    pub ramp_s: f64,
    /// Discarded transient from the start, s (includes the fade-in).
    pub transient_s: f64,
    /// Batches per record for the batch-means standard error.
    pub batches: usize,
    /// Runaway bounds on the coordinates' distance from equilibrium.
    pub runaway_limit: RunawayLimit,
    /// Parameter overrides, applied in order.
    pub overrides: Vec<Override>,
    /// Parameter variants: each a list of overrides applied after `overrides`, and every
    /// scenario runs once per variant (`vdyn study --sweep`, `vdyn sensitivity`). A model
    /// with none of a variant's parameters runs it once only, as the first variant it is
    /// equal to. Empty: one variant, `overrides` alone.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variants: Vec<Vec<Override>>,
    /// The two models ΔDLC compares (`None`: no ΔDLC); both among `models`.
    pub pair: Option<Pair>,
    /// Axles reported in the ΔDLC tables and plots.
    pub compare_axles: Vec<String>,
    /// Version of vdyn that wrote the study.
    pub version: String,
}

impl Default for StudyConfig {
    /// The paper's study design (Section 5): both semi-trailer variants, fully loaded, roads
    /// A-F, 20-100 km/h in steps of 10, axles 4-6; one road seed of 2000 m; RK4 at 1 ms.
    fn default() -> Self {
        StudyConfig {
            models: vec![LEAF_MODEL.into(), AIR_MODEL.into()],
            roads: ["A", "B", "C", "D", "E", "F"].map(String::from).to_vec(),
            speeds_kmh: (2..=10).map(|k| f64::from(k) * 10.0).collect(),
            seeds: vec![1],
            length_m: DEFAULT_LENGTH_M,
            n_min: BAND_N_MIN,
            n_max: BAND_N_MAX,
            dx_m: vdyn_road::DEFAULT_DX,
            tracks: Tracks::Identical,
            dt_s: DEFAULT_DT_S,
            integrator: Integrator::Rk4,
            ramp_s: DEFAULT_RAMP_S,
            transient_s: DEFAULT_TRANSIENT_S,
            batches: vdyn_dlc::DEFAULT_BATCHES,
            runaway_limit: RunawayLimit::default(),
            overrides: Vec::new(),
            variants: Vec::new(),
            pair: Some(Pair::paper()),
            compare_axles: ["4", "5", "6"].map(String::from).to_vec(),
            version: VERSION.into(),
        }
    }
}

/// Parse a road class letter.
pub fn parse_road(s: &str) -> Result<RoadClass, ConfigError> {
    s.parse()
        .map_err(|_| ConfigError::UnknownRoad(s.to_string()))
}

impl StudyConfig {
    /// Check every setting that involves no model (roads, speeds, seeds, timing, batches);
    /// on success the road classes are canonical upper-case letters. The model checks are
    /// [`StudyConfig::validate`]'s.
    pub(crate) fn validate_settings(&mut self) -> Result<(), ConfigError> {
        if self.roads.is_empty() {
            return Err(ConfigError::Empty("road classes"));
        }
        for r in &mut self.roads {
            *r = parse_road(r)?.to_string();
        }
        no_duplicates("road class", &self.roads)?;
        if self.speeds_kmh.is_empty() {
            return Err(ConfigError::Empty("speeds"));
        }
        for &v in &self.speeds_kmh {
            positive("speed (--speeds, km/h)", v)?;
        }
        no_duplicates("speed", &self.speeds_kmh)?;
        if self.seeds.is_empty() {
            return Err(ConfigError::Empty("seeds"));
        }
        no_duplicates("seed", &self.seeds)?;
        positive("road length (--length, m)", self.length_m)?;
        if let Tracks::Isotropic { track_width_m } = self.tracks {
            positive("track width (--track-width, m)", track_width_m)?;
        }
        // The road generator checks the band, spacing and length against each other.
        self.road_spec(RoadClass::A, self.seeds[0])
            .sampling()
            .map_err(|e| match e {
                RoadError::TooManySamples { samples } => ConfigError::Inconsistent(format!(
                    "a {} m road sampled every {} m or finer needs {} profile samples per track, more than the limit {} (2^24, {} MB per track): use --length {} or shorter",
                    Num(self.length_m),
                    Num(self.dx_m),
                    Num(sig(samples, 3)),
                    vdyn_road::MAX_SAMPLES,
                    vdyn_road::MAX_SAMPLES * 16 / 1_000_000,
                    Num((vdyn_road::MAX_SAMPLES as f64 * self.dx_m).floor())
                )),
                e => e.into(),
            })?;
        if self.batches < 2 {
            return Err(ConfigError::Inconsistent(format!(
                "at least 2 batches are needed for a standard error, got {}",
                self.batches
            )));
        }
        // The timing settings before the speeds, so that their errors name no speed.
        self.settings(self.speeds_kmh[0]).validate_timing()?;
        if self.ramp_s > self.transient_s {
            return Err(ConfigError::Inconsistent(format!(
                "the road fade-in (--ramp {} s) must end within the discarded transient (--transient {} s)",
                Num(self.ramp_s),
                Num(self.transient_s)
            )));
        }
        for &v in &self.speeds_kmh {
            self.sim_settings(v).map_err(|e| {
                ConfigError::Inconsistent(format!(
                    "at {} km/h (a record drives the {} m road once): {e}",
                    Num(v),
                    Num(self.length_m)
                ))
            })?;
            let n = self.record_steps(v);
            if n < 2 * self.batches as u64 {
                return Err(ConfigError::Inconsistent(format!(
                    "a {} m record at {v} km/h has {n} samples, fewer than 2 per batch for {} batches: \
                     use a longer road or a smaller step",
                    self.length_m, self.batches
                )));
            }
        }
        Ok(())
    }

    /// The road of class `class` and seed `seed`.
    pub fn road_spec(&self, class: RoadClass, seed: u64) -> RoadSpec {
        RoadSpec {
            class,
            length_m: self.length_m,
            n_min: self.n_min,
            n_max: self.n_max,
            dx: self.dx_m,
            seed,
            tracks: self.tracks.model(),
        }
    }

    /// Recorded time at `speed_kmh`: one road period, `L/v`, s.
    pub fn record_s(&self, speed_kmh: f64) -> f64 {
        self.length_m / (speed_kmh / 3.6)
    }

    /// Recorded samples at `speed_kmh`.
    pub fn record_steps(&self, speed_kmh: f64) -> u64 {
        (self.record_s(speed_kmh) / self.dt_s).round() as u64
    }

    /// Simulation settings of one scenario at `speed_kmh`.
    pub fn sim_settings(&self, speed_kmh: f64) -> Result<SimSettings, ConfigError> {
        let s = self.settings(speed_kmh);
        s.validate()?;
        Ok(s)
    }

    /// Simulation settings at `speed_kmh`, unchecked.
    fn settings(&self, speed_kmh: f64) -> SimSettings {
        SimSettings {
            dt: self.dt_s,
            integrator: self.integrator,
            ramp_s: self.ramp_s,
            transient_s: self.transient_s,
            record_s: self.record_s(speed_kmh),
            runaway_limit: self.runaway_limit,
        }
    }

    /// The overrides of scenario `key`: the study's, then its variant's.
    pub fn overrides_of(&self, key: &ScenarioKey) -> Vec<Override> {
        let mut all = self.overrides.clone();
        all.extend(key.overrides.iter().cloned());
        all
    }

    /// Scenario `key` as the values one run needs: its overrides, road realisation, speed
    /// and checked settings.
    pub fn scenario(&self, key: &ScenarioKey) -> Result<Scenario, ConfigError> {
        Ok(Scenario {
            overrides: self.overrides_of(key),
            road: self.road_spec(parse_road(&key.road)?, key.seed),
            speed_kmh: key.speed_kmh,
            settings: self.sim_settings(key.speed_kmh)?,
            batches: self.batches,
        })
    }

    /// The configuration's fingerprint: FNV-1a (64 bit) of its JSON form, as 16 hex digits.
    /// Every journal line carries it, so a line of another configuration is recognised.
    pub fn fingerprint(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
        format!("{hash:016x}")
    }

    /// The first setting in which `other` differs from `self`: `(name, self's value,
    /// other's value)` as JSON text, or `None` when they are equal.
    pub fn first_difference(&self, other: &StudyConfig) -> Option<(String, String, String)> {
        let a = serde_json::to_value(self).ok()?;
        let b = serde_json::to_value(other).ok()?;
        let (serde_json::Value::Object(a), serde_json::Value::Object(b)) = (a, b) else {
            return None;
        };
        for (k, va) in &a {
            let vb = b.get(k).cloned().unwrap_or(serde_json::Value::Null);
            if *va != vb {
                return Some((k.clone(), va.to_string(), vb.to_string()));
            }
        }
        b.keys()
            .find(|k| !a.contains_key(*k))
            .map(|k| (k.clone(), "null".into(), b[k].to_string()))
    }
}

/// Every scenario of a configuration with its `variants`, in the canonical order: models,
/// variants, roads, speeds and seeds as listed (a variant that repeats an earlier one for a
/// model is left out for it). Results are always reported in this order.
pub fn scenarios(c: &StudyConfig, variants: &Variants) -> Vec<ScenarioKey> {
    let mut out = Vec::new();
    for m in &c.models {
        for k in 0..variants.len() {
            if variants.repeats(m, k) {
                continue;
            }
            for r in &c.roads {
                for &v in &c.speeds_kmh {
                    for &seed in &c.seeds {
                        out.push(ScenarioKey {
                            model: m.clone(),
                            road: r.clone(),
                            speed_kmh: v,
                            seed,
                            overrides: variants.of_model(m, k).to_vec(),
                        });
                    }
                }
            }
        }
    }
    out
}
