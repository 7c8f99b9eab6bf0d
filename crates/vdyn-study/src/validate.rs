//! Checking a configuration against the models of a catalog: every model known, the
//! overrides, the ΔDLC pair and its axles, the RK4 step.

use crate::models::Catalog;

use crate::config::StudyConfig;
use crate::variants::{label, Variants};
use vdyn_sim::{no_duplicates, ConfigError, Integrator, Override};

impl StudyConfig {
    /// Check every setting, with the models looked up in `catalog`; on success the road
    /// classes are canonical upper-case letters. The ΔDLC pair must be two different models
    /// of the study, and both must have every compared axle.
    pub fn validate(&mut self, catalog: &Catalog) -> Result<(), ConfigError> {
        if self.models.is_empty() {
            return Err(ConfigError::Empty("models"));
        }
        for m in &self.models {
            catalog.get(m)?;
        }
        no_duplicates("model", &self.models)?;
        vdyn_sim::no_duplicate_overrides(&self.overrides)?;
        self.validate_settings()?;
        check_overrides(catalog, &self.models, &self.overrides)?;
        for v in &self.variants {
            if v.is_empty() {
                continue;
            }
            let mut all = self.overrides.clone();
            all.extend(v.iter().cloned());
            check_overrides(catalog, &self.models, &all)?;
        }
        no_duplicates(
            "parameter variant",
            &self.variants.iter().map(|v| label(v)).collect::<Vec<_>>(),
        )?;
        let Some(pair) = &self.pair else {
            return Ok(());
        };
        for (role, m) in [("baseline", &pair.baseline), ("variant", &pair.variant)] {
            catalog.get(m)?;
            if !self.models.contains(m) {
                return Err(ConfigError::Inconsistent(format!(
                    "the ΔDLC {role} `{m}` is not one of the study's models ({}): add it to the models (--models) or compare two of them",
                    self.models.join(", ")
                )));
            }
        }
        if pair.baseline == pair.variant {
            return Err(ConfigError::Inconsistent(format!(
                "the ΔDLC baseline and variant are both `{}`: compare two different models",
                pair.baseline
            )));
        }
        for m in [&pair.baseline, &pair.variant] {
            self.check_axles(catalog, m)?;
        }
        Ok(())
    }

    /// Check that model `m` has every compared axle (`compare_axles`), with a hint at its own.
    pub fn check_axles(&self, catalog: &Catalog, m: &str) -> Result<(), ConfigError> {
        let axles = catalog.get(m)?.axles();
        match self
            .compare_axles
            .iter()
            .find(|a| !axles.contains(&a.as_str()))
        {
            Some(a) => Err(ConfigError::Inconsistent(format!(
                "model `{m}` has no axle `{a}` to compare (its axles are {}): give the compared axles with --axles, e.g. --axles {}",
                axles.join(", "),
                axles.join(",")
            ))),
            None => Ok(()),
        }
    }
}

/// Check every override: each must name a parameter of at least one of `models` (of
/// `catalog`), and each model must accept the values it has parameters for.
pub fn check_overrides(
    catalog: &Catalog,
    models: &[String],
    overrides: &[Override],
) -> Result<(), ConfigError> {
    let tables = models
        .iter()
        .map(|m| catalog.get(m))
        .collect::<Result<Vec<_>, _>>()?;
    for o in overrides {
        if !tables.iter().any(|t| t.has_param(&o.name)) {
            return Err(ConfigError::UnknownParam {
                name: o.name.clone(),
                models: models.join(", "),
            });
        }
    }
    for t in &tables {
        t.check_params(overrides)?;
    }
    Ok(())
}

/// Check the RK4 step of every model of a study in each of its parameter variants (nothing
/// to check for DP45, whose step control keeps it stable).
pub fn check_rk4_steps(catalog: &Catalog, c: &StudyConfig) -> Result<(), ConfigError> {
    if c.integrator != Integrator::Rk4 {
        return Ok(());
    }
    let variants = Variants::of(catalog, c)?;
    for m in &c.models {
        let t = catalog.get(m)?;
        for k in 0..variants.len() {
            if variants.repeats(m, k) {
                continue;
            }
            let mut all = c.overrides.clone();
            all.extend(variants.of_model(m, k).iter().cloned());
            t.check_rk4(c, &all)?;
        }
    }
    Ok(())
}
