//! The force-element laws as typed identities with their schemas: which arguments a spec
//! entry must and may give, their units and bounds, whether the law is a contact, has travel
//! stops or an internal coordinate.
//!
//! This is data, not physics: the laws themselves live in `codegen/src/laws/`, one file each,
//! chosen by an exhaustive `match` on [`Law`]. Adding a law: a variant here with its schema
//! and argument handles, its file in the generator, its row in `README.md`.
//!
//! Units are written with `D`, the unit of the element's deflection (the unit of its ends:
//! m between heights, 1 (rad) between angles), so that one schema serves translational and
//! rotational elements: a force conjugate to `D` is `J/D` (N, or N·m), a rate `J/D^2`. An
//! exponent may name another argument of the same element (`k_zb` is `J/D*(s/D)^beta`).

use crate::roles::Role;

/// A force law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Law {
    /// Linear spring with optional stops.
    Spring,
    /// Linear viscous damper.
    Damper,
    /// Point-contact tire with lift-off.
    Tire,
    /// GENSYS air spring with an internal air-mass coordinate.
    AirSpring,
}

/// How an element's two ends are written in the spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndsSyntax {
    /// `between = ["a", "b"]`: two expressions; `δ = a - b`.
    Between,
    /// `wheel = "point"`, `road = "channel"`, `axle = "name"`: `δ = road - wheel`.
    Tire,
}

/// What a parameter-only quantity must be, checked at generation and whenever a parameter
/// changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// `> 0` and at most [`MAX_LAW_EXPONENT`]: the exponent of a power law of a rate.
    Exponent,
}

/// The largest exponent of a power law of a rate (the orifice law's `beta`). Flow through
/// an orifice gives 1 (laminar) to 2 (turbulent); 4 leaves room for a progressive valve
/// characteristic, while `|v|^beta` of a suspension's rates (below 10 m/s) stays far from
/// overflow (at `beta = 1e6` it overflows at 1.001 m/s and the run diverges).
pub const MAX_LAW_EXPONENT: f64 = 4.0;

impl Bound {
    /// True when `v` keeps the bound (false for NaN).
    pub fn holds(self, v: f64) -> bool {
        match self {
            Bound::Positive => v > 0.0,
            Bound::NonNegative => v >= 0.0,
            Bound::Exponent => v > 0.0 && v <= MAX_LAW_EXPONENT,
        }
    }
}

/// One argument of a law.
#[derive(Clone, Copy, Debug)]
pub struct ArgSchema {
    /// The key in the spec entry.
    pub key: &'static str,
    /// Its unit, in terms of `D` and the other arguments (see the module docs).
    pub unit: &'static str,
    /// Whether it must be given.
    pub required: bool,
    /// What it must be, if anything.
    pub bound: Option<Bound>,
    /// Its role for the plausibility warnings, when the deflection is a length.
    pub role: Option<Role>,
    /// True for a damping coefficient: with every damping argument zero the law is
    /// conservative (its force is the derivative of its potential).
    pub damping: bool,
    /// One line for documentation.
    pub doc: &'static str,
}

/// A law's travel stops: the arguments that give them (all or none), measured from the
/// static ride position, so an element with stops needs its ride deflection.
#[derive(Clone, Copy, Debug)]
pub struct Stops {
    /// Travel in compression to the bump stop.
    pub compression: Arg,
    /// Travel in extension to the rebound stop.
    pub rebound: Arg,
    /// Rate in the stops.
    pub rate: Arg,
}

/// The schema of one law.
#[derive(Clone, Copy, Debug)]
pub struct LawSchema {
    /// The law.
    pub law: Law,
    /// Name as written in `law = "..."`.
    pub name: &'static str,
    /// How the ends are given.
    pub ends: EndsSyntax,
    /// Its arguments; [`Arg::index`] is the position here.
    pub args: &'static [ArgSchema],
    /// Its travel stops, if it has any.
    pub stops: Option<Stops>,
    /// True for a unilateral contact that must be pressed at the static equilibrium (the
    /// generator checks it; the static form is bilateral).
    pub contact: bool,
    /// True when the element carries an internal coordinate (`element.internal`, unit `D`).
    pub internal: bool,
    /// One line for documentation.
    pub doc: &'static str,
}

/// An argument of a law: the law and the argument's position in its schema.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Arg {
    /// The law.
    pub law: Law,
    /// Position in [`LawSchema::args`].
    pub index: usize,
}

impl Arg {
    const fn of(law: Law, index: usize) -> Arg {
        Arg { law, index }
    }

    /// Its schema.
    pub fn schema(self) -> &'static ArgSchema {
        &self.law.schema().args[self.index]
    }

    /// Its key.
    pub fn key(self) -> &'static str {
        self.schema().key
    }
}

/// Handles of the spring's arguments.
pub mod spring {
    use super::{Arg, Law};
    /// Rate.
    pub const K: Arg = Arg::of(Law::Spring, 0);
    /// Compression travel to the bump stop.
    pub const STOP_COMPRESSION: Arg = Arg::of(Law::Spring, 1);
    /// Rebound travel to the rebound stop.
    pub const STOP_REBOUND: Arg = Arg::of(Law::Spring, 2);
    /// Rate in the stops.
    pub const K_STOP: Arg = Arg::of(Law::Spring, 3);
}

/// Handles of the damper's arguments.
pub mod damper {
    use super::{Arg, Law};
    /// Damping rate.
    pub const C: Arg = Arg::of(Law::Damper, 0);
}

/// Handles of the tire's arguments.
pub mod tire {
    use super::{Arg, Law};
    /// Vertical stiffness.
    pub const K: Arg = Arg::of(Law::Tire, 0);
    /// Vertical damping.
    pub const C: Arg = Arg::of(Law::Tire, 1);
}

/// Handles of the air spring's arguments.
pub mod air_spring {
    use super::{Arg, Law};
    /// Stiffness of spring and reservoir together.
    pub const C_EZ: Arg = Arg::of(Law::AirSpring, 0);
    /// Stiffness of the reservoir branch.
    pub const C_VZ: Arg = Arg::of(Law::AirSpring, 1);
    /// Equivalent mass of the air column.
    pub const MASS: Arg = Arg::of(Law::AirSpring, 2);
    /// Orifice damping coefficient.
    pub const K_ZB: Arg = Arg::of(Law::AirSpring, 3);
    /// Orifice damping exponent.
    pub const BETA: Arg = Arg::of(Law::AirSpring, 4);
    /// Static load set by the levelling valve.
    pub const PRELOAD: Arg = Arg::of(Law::AirSpring, 5);
    /// Laminar pipe loss.
    pub const C_LAM: Arg = Arg::of(Law::AirSpring, 6);
}

const fn arg(
    key: &'static str,
    unit: &'static str,
    required: bool,
    bound: Option<Bound>,
    role: Option<Role>,
    doc: &'static str,
) -> ArgSchema {
    ArgSchema {
        key,
        unit,
        required,
        bound,
        role,
        damping: false,
        doc,
    }
}

/// A damping coefficient (see [`ArgSchema::damping`]).
const fn damping(mut a: ArgSchema) -> ArgSchema {
    a.damping = true;
    a
}

use Bound::{Exponent, NonNegative, Positive};

const SPRING: LawSchema = LawSchema {
    law: Law::Spring,
    name: "spring",
    ends: EndsSyntax::Between,
    args: &[
        arg("k", "J/D^2", true, Some(NonNegative), Some(Role::SpringRate), "rate"),
        arg("stop_compression", "D", false, Some(Positive), Some(Role::Travel), "compression travel from the ride position to the bump stop"),
        arg("stop_rebound", "D", false, Some(Positive), Some(Role::Travel), "rebound travel from the ride position to the rebound stop"),
        arg("k_stop", "J/D^2", false, Some(NonNegative), Some(Role::SpringRate), "rate in the stops"),
    ],
    stops: Some(Stops {
        compression: spring::STOP_COMPRESSION,
        rebound: spring::STOP_REBOUND,
        rate: spring::K_STOP,
    }),
    contact: false,
    internal: false,
    doc: "linear spring F = k·δ, with optional bump and rebound stops (travels measured from the static ride position, stop rate k_stop)",
};

const DAMPER: LawSchema = LawSchema {
    law: Law::Damper,
    name: "damper",
    ends: EndsSyntax::Between,
    args: &[damping(arg(
        "c",
        "J*s/D^2",
        true,
        Some(NonNegative),
        Some(Role::DampingRate),
        "damping rate",
    ))],
    stops: None,
    contact: false,
    internal: false,
    doc: "linear viscous damper F = c·δ̇",
};

const TIRE: LawSchema = LawSchema {
    law: Law::Tire,
    name: "tire",
    ends: EndsSyntax::Tire,
    args: &[
        arg("k", "J/D^2", true, Some(Positive), Some(Role::TireStiffness), "vertical stiffness"),
        damping(arg("c", "J*s/D^2", false, Some(NonNegative), Some(Role::TireDamping), "vertical damping")),
    ],
    stops: None,
    contact: true,
    internal: false,
    doc: "point-contact tire on a road channel: F = max(0, k·δ + c·δ̇), lift-off when the wheel leaves the road",
};

const AIR_SPRING: LawSchema = LawSchema {
    law: Law::AirSpring,
    name: "air_spring",
    ends: EndsSyntax::Between,
    args: &[
        arg("c_ez", "J/D^2", true, Some(NonNegative), Some(Role::SpringRate), "stiffness of spring and reservoir together"),
        arg("c_vz", "J/D^2", true, Some(NonNegative), Some(Role::SpringRate), "stiffness of the reservoir branch"),
        arg("mass", "J*s^2/D^2", true, Some(Positive), None, "equivalent mass of the air column in the pipe"),
        damping(arg("k_zb", "J/D*(s/D)^beta", true, Some(NonNegative), None, "orifice damping coefficient")),
        arg("beta", "1", true, Some(Exponent), Some(Role::OrificeExponent), "orifice damping exponent"),
        arg("preload", "J/D", true, None, None, "static load the levelling valve sets"),
        damping(arg("c_lam", "J*s/D^2", false, Some(NonNegative), None, "laminar pipe loss")),
    ],
    stops: None,
    contact: false,
    internal: true,
    doc: "GENSYS air spring: F = preload + c_ez·δ + c_vz·(δ - w), mass·ẅ = c_vz·(δ - w) - k_zb·|ẇ|^beta·sign(ẇ) - c_lam·ẇ (optional laminar pipe loss)",
};

impl Law {
    /// Every law.
    pub const ALL: &'static [Law] = &[Law::Spring, Law::Damper, Law::Tire, Law::AirSpring];

    /// Its schema.
    pub fn schema(self) -> &'static LawSchema {
        match self {
            Law::Spring => &SPRING,
            Law::Damper => &DAMPER,
            Law::Tire => &TIRE,
            Law::AirSpring => &AIR_SPRING,
        }
    }

    /// Its name as written in `law = "..."`.
    pub fn name(self) -> &'static str {
        self.schema().name
    }

    /// The law of that name.
    pub fn from_name(name: &str) -> Option<Law> {
        Law::ALL.iter().copied().find(|l| l.name() == name)
    }

    /// Its arguments, with their handles.
    pub fn args(self) -> impl Iterator<Item = (Arg, &'static ArgSchema)> {
        self.schema()
            .args
            .iter()
            .enumerate()
            .map(move |(index, s)| (Arg { law: self, index }, s))
    }

    /// The argument of that key.
    pub fn arg(self, key: &str) -> Option<Arg> {
        self.args().find(|(_, s)| s.key == key).map(|(a, _)| a)
    }
}

impl LawSchema {
    /// The groups of arguments that must be given all together or not at all.
    pub fn together(&self) -> Option<[Arg; 3]> {
        self.stops.map(|s| [s.compression, s.rebound, s.rate])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handles_name_their_arguments() {
        let cases = [
            (spring::K, "k"),
            (spring::STOP_COMPRESSION, "stop_compression"),
            (spring::STOP_REBOUND, "stop_rebound"),
            (spring::K_STOP, "k_stop"),
            (damper::C, "c"),
            (tire::K, "k"),
            (tire::C, "c"),
            (air_spring::C_EZ, "c_ez"),
            (air_spring::C_VZ, "c_vz"),
            (air_spring::MASS, "mass"),
            (air_spring::K_ZB, "k_zb"),
            (air_spring::BETA, "beta"),
            (air_spring::PRELOAD, "preload"),
            (air_spring::C_LAM, "c_lam"),
        ];
        for (a, key) in cases {
            assert_eq!(a.key(), key);
            assert_eq!(a.law.arg(key), Some(a));
        }
        let total: usize = Law::ALL.iter().map(|l| l.schema().args.len()).sum();
        assert_eq!(total, cases.len(), "every argument has a handle");
    }

    #[test]
    fn schemas_are_consistent() {
        for &law in Law::ALL {
            let s = law.schema();
            assert_eq!(s.law, law);
            assert_eq!(Law::from_name(s.name), Some(law));
            for (i, a) in s.args.iter().enumerate() {
                assert!(!s.args[..i].iter().any(|b| b.key == a.key), "{}", a.key);
            }
            if let Some(group) = s.together() {
                assert!(group.iter().all(|a| a.law == law && !a.schema().required));
            }
        }
    }
}
