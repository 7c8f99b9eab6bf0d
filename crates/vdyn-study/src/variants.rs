//! Parameter variants of a study ([`crate::StudyConfig::variants`]): a sweep's grid points or a
//! sensitivity's perturbations, each a list of overrides, resolved per model against a
//! catalog so that a model runs only the variants that change its parameters.

use vdyn_sim::{ConfigError, Num, Override};

/// The variants of a study resolved for its models.
#[derive(Clone, Debug, PartialEq)]
pub struct Variants {
    /// Every variant's overrides, in the configuration's order (one empty variant when the
    /// configuration lists none).
    list: Vec<Vec<Override>>,
    /// Per model of the study, per variant: the overrides of the variant the model has.
    of_model: Vec<(String, Vec<Vec<Override>>)>,
}

impl Variants {
    /// The variants `list` (the configuration's; empty: one, the nominal) for models that
    /// have the parameters `has(model, name)` says, in the order of `models`. Resolved
    /// against a catalog by `Variants::of` (in `models.rs`).
    pub(crate) fn resolve(
        list: &[Vec<Override>],
        models: &[String],
        has: impl Fn(&str, &str) -> bool,
    ) -> Self {
        let list = if list.is_empty() {
            vec![Vec::new()]
        } else {
            list.to_vec()
        };
        let of_model = models
            .iter()
            .map(|m| {
                let own = list
                    .iter()
                    .map(|v| v.iter().filter(|o| has(m, &o.name)).cloned().collect())
                    .collect();
                (m.clone(), own)
            })
            .collect();
        Variants { list, of_model }
    }

    /// Number of variants (at least 1).
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Always false: a study has at least one variant.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// True when the study varies parameters (its configuration lists variants).
    pub fn varied(&self) -> bool {
        self.list.len() > 1 || self.list.first().is_some_and(|v| !v.is_empty())
    }

    /// The overrides of variant `v`.
    pub fn overrides(&self, v: usize) -> &[Override] {
        self.list.get(v).map_or(&[], Vec::as_slice)
    }

    /// The overrides of variant `v` that model `model` has (its scenarios' key overrides).
    pub fn of_model(&self, model: &str, v: usize) -> &[Override] {
        self.of_model
            .iter()
            .find(|(m, _)| m == model)
            .and_then(|(_, vs)| vs.get(v))
            .map_or(&[], Vec::as_slice)
    }

    /// True when variant `v` of `model` equals an earlier one: its scenarios are those of
    /// the earlier variant and are not run again.
    pub fn repeats(&self, model: &str, v: usize) -> bool {
        let own = self.of_model(model, v);
        (0..v).any(|u| self.of_model(model, u) == own)
    }

    /// A label of variant `v`: `name=value` of each override, space separated, or
    /// `nominal` for an empty variant.
    pub fn label(&self, v: usize) -> String {
        label(self.overrides(v))
    }
}

/// `name=value` of each override, space separated; `nominal` for none.
pub fn label(overrides: &[Override]) -> String {
    if overrides.is_empty() {
        return "nominal".into();
    }
    overrides
        .iter()
        .map(|o| format!("{}={}", o.name, Num(o.value)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A swept parameter: `name=v1,v2,...` (`vdyn study --sweep`).
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Parameter name, as in the specs.
    pub name: String,
    /// Its values, in the spec's unit, in the order given.
    pub values: Vec<f64>,
}

impl std::str::FromStr for Sweep {
    type Err = ConfigError;

    /// Parses `name=v1,v2,...` (at least one value, each finite, none repeated).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: &str| ConfigError::BadSweep(format!("`{s}`: {why}"));
        let (name, values) = s
            .split_once('=')
            .ok_or_else(|| bad("expected name=v1,v2,..."))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(bad("the parameter name is empty"));
        }
        let mut out = Vec::new();
        for v in values.split(',') {
            let x: f64 = v
                .trim()
                .parse()
                .map_err(|_| bad(&format!("`{}` is not a number", v.trim())))?;
            if !x.is_finite() {
                return Err(bad(&format!("`{}` is not finite", v.trim())));
            }
            if out.contains(&x) {
                return Err(bad(&format!("the value {} is given twice", Num(x))));
            }
            out.push(x);
        }
        Ok(Sweep {
            name: name.to_string(),
            values: out,
        })
    }
}

/// Most parameter variants a study may have (a grid is refused before it is built).
pub const MAX_VARIANTS: usize = 100_000;

/// The grid of `sweeps` as variants: every combination of their values, the first sweep
/// varying slowest. Two sweeps of one parameter, and a grid of more than [`MAX_VARIANTS`]
/// points, are refused.
pub fn grid(sweeps: &[Sweep]) -> Result<Vec<Vec<Override>>, ConfigError> {
    let points = sweeps
        .iter()
        .fold(1.0_f64, |n, s| n * s.values.len() as f64);
    if points > MAX_VARIANTS as f64 {
        return Err(ConfigError::BadSweep(format!(
            "grid: {} points ({}) is more than the {MAX_VARIANTS} parameter variants a study may have",
            Num(points),
            sweeps
                .iter()
                .map(|s| format!("{} × `{}`", s.values.len(), s.name))
                .collect::<Vec<_>>()
                .join(" · ")
        )));
    }
    for (i, s) in sweeps.iter().enumerate() {
        if sweeps[..i].iter().any(|t| t.name == s.name) {
            return Err(ConfigError::BadSweep(format!(
                "`{}` is swept twice: give all its values in one --sweep",
                s.name
            )));
        }
    }
    let mut out: Vec<Vec<Override>> = vec![Vec::new()];
    for s in sweeps {
        out = out
            .into_iter()
            .flat_map(|head| {
                s.values.iter().map(move |&value| {
                    let mut v = head.clone();
                    v.push(Override {
                        name: s.name.clone(),
                        value,
                    });
                    v
                })
            })
            .collect();
    }
    Ok(if sweeps.is_empty() { Vec::new() } else { out })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(s: &str) -> Sweep {
        match s.parse() {
            Ok(s) => s,
            Err(e) => panic!("{s}: {e}"),
        }
    }

    #[test]
    fn a_grid_is_every_combination_first_sweep_slowest() {
        let Ok(g) = grid(&[sweep("a=1,2"), sweep("b=10,20,30")]) else {
            panic!("two sweeps make a grid");
        };
        let labels: Vec<String> = g.iter().map(|v| label(v)).collect();
        assert_eq!(
            labels,
            ["a=1 b=10", "a=1 b=20", "a=1 b=30", "a=2 b=10", "a=2 b=20", "a=2 b=30"]
        );
        assert_eq!(grid(&[]).ok(), Some(Vec::new()));
    }

    #[test]
    fn bad_sweeps_name_the_offending_text() {
        for (text, why) in [
            ("k", "expected name=v1,v2"),
            ("=1,2", "name is empty"),
            ("k=1,x", "`x` is not a number"),
            ("k=1,inf", "`inf` is not finite"),
            ("k=1,2,1", "the value 1 is given twice"),
        ] {
            let Err(e) = text.parse::<Sweep>() else {
                panic!("{text} is refused");
            };
            let msg = e.to_string();
            assert!(msg.contains(text) && msg.contains(why), "{text}: {msg}");
        }
        let Err(e) = grid(&[sweep("k=1"), sweep("k=2")]) else {
            panic!("a parameter swept twice is refused");
        };
        assert!(e.to_string().contains("`k` is swept twice"), "{e}");
        let many: Vec<String> = (0..1000).map(|i| i.to_string()).collect();
        let big = sweep(&format!("a={}", many.join(",")));
        let Err(e) = grid(&[
            big.clone(),
            Sweep {
                name: "b".into(),
                ..big
            },
        ]) else {
            panic!("a grid of 10^6 points is refused");
        };
        assert!(e.to_string().contains("1000000 points"), "{e}");
    }
}
