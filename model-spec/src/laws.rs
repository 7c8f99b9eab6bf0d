//! The schema of every force-element law: which arguments a spec entry must and may give.
//!
//! This is data, not physics: the laws themselves live in `codegen/src/laws/`, one file each.

/// How an element's two ends are written in the spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndsSyntax {
    /// `between = ["a", "b"]`: two expressions; `δ = a - b`.
    Between,
    /// `wheel = "point"`, `road = "channel"`, `axle = "name"`: `δ = road - wheel`.
    Tire,
}

/// The argument schema of one law.
#[derive(Clone, Copy, Debug)]
pub struct LawSchema {
    /// Law name as written in `law = "..."`.
    pub name: &'static str,
    /// How the ends are given.
    pub ends: EndsSyntax,
    /// Arguments that must be present.
    pub required: &'static [&'static str],
    /// Arguments that may be present.
    pub optional: &'static [&'static str],
    /// Groups of optional arguments that must be given all together or not at all.
    pub all_or_none: &'static [&'static [&'static str]],
    /// Arguments that must be positive (checked at generation and whenever a parameter changes).
    pub positive: &'static [&'static str],
    /// Arguments that must not be negative.
    pub non_negative: &'static [&'static str],
    /// True when the element carries an internal coordinate (`element.internal`).
    pub internal: bool,
    /// One line for documentation.
    pub doc: &'static str,
}

/// Every law the generator implements.
pub const LAWS: &[LawSchema] = &[
    LawSchema {
        name: "spring",
        ends: EndsSyntax::Between,
        required: &["k"],
        optional: &["stop_compression", "stop_rebound", "k_stop"],
        all_or_none: &[&["stop_compression", "stop_rebound", "k_stop"]],
        positive: &["stop_compression", "stop_rebound"],
        non_negative: &["k", "k_stop"],
        internal: false,
        doc: "linear spring F = k·δ, with optional bump and rebound stops (travels measured from the static ride position, stop rate k_stop)",
    },
    LawSchema {
        name: "damper",
        ends: EndsSyntax::Between,
        required: &["c"],
        optional: &[],
        all_or_none: &[],
        positive: &[],
        non_negative: &["c"],
        internal: false,
        doc: "linear viscous damper F = c·δ̇",
    },
    LawSchema {
        name: "tire",
        ends: EndsSyntax::Tire,
        required: &["k"],
        optional: &["c"],
        all_or_none: &[],
        positive: &["k"],
        non_negative: &["c"],
        internal: false,
        doc: "point-contact tire on a road channel: F = max(0, k·δ + c·δ̇), lift-off when the wheel leaves the road",
    },
    LawSchema {
        name: "air_spring",
        ends: EndsSyntax::Between,
        required: &["c_ez", "c_vz", "mass", "k_zb", "beta", "preload"],
        optional: &["c_lam"],
        all_or_none: &[],
        positive: &["mass", "beta"],
        non_negative: &["c_ez", "c_vz", "k_zb", "c_lam"],
        internal: true,
        doc: "GENSYS air spring: F = preload + c_ez·δ + c_vz·(δ - w), mass·ẅ = c_vz·(δ - w) - k_zb·|ẇ|^beta·sign(ẇ) - c_lam·ẇ (optional laminar pipe loss)",
    },
];

/// The schema of the law of that name.
pub fn law(name: &str) -> Option<&'static LawSchema> {
    LAWS.iter().find(|l| l.name == name)
}
