//! The roles of values for the plausibility warnings: what a mass, a rate or a length is
//! (an unsprung mass, a tire stiffness, a travel, ...). Law schemas name the role of each
//! argument; `units::plausible` holds the typical range of each.

/// What a value is, for its typical range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// The mass of a body carrying a wheel.
    UnsprungMass,
    /// The mass of a body with coordinates of its own and no wheel.
    SprungMass,
    /// The mass of a body a joint positions.
    LinkMass,
    /// `sqrt(inertia / mass)` of a body.
    RadiusOfGyration,
    /// A spring rate between heights.
    SpringRate,
    /// A damping rate between heights.
    DampingRate,
    /// A tire's stiffness.
    TireStiffness,
    /// A tire's damping.
    TireDamping,
    /// A travel to a stop.
    Travel,
    /// A point's or a pin's position on a body.
    Position,
    /// A linkage length.
    Length,
    /// A road channel's offset.
    RoadOffset,
    /// Gravitational acceleration.
    Gravity,
    /// The exponent of an orifice's damping law.
    OrificeExponent,
}

impl Role {
    /// Every role.
    pub const ALL: &'static [Role] = &[
        Role::UnsprungMass,
        Role::SprungMass,
        Role::LinkMass,
        Role::RadiusOfGyration,
        Role::SpringRate,
        Role::DampingRate,
        Role::TireStiffness,
        Role::TireDamping,
        Role::Travel,
        Role::Position,
        Role::Length,
        Role::RoadOffset,
        Role::Gravity,
        Role::OrificeExponent,
    ];

    /// Its table in `plausible.toml`.
    pub fn key(self) -> &'static str {
        match self {
            Role::UnsprungMass => "unsprung_mass",
            Role::SprungMass => "sprung_mass",
            Role::LinkMass => "link_mass",
            Role::RadiusOfGyration => "radius_of_gyration",
            Role::SpringRate => "spring_rate",
            Role::DampingRate => "damping_rate",
            Role::TireStiffness => "tire_stiffness",
            Role::TireDamping => "tire_damping",
            Role::Travel => "travel",
            Role::Position => "position",
            Role::Length => "length",
            Role::RoadOffset => "road_offset",
            Role::Gravity => "gravity",
            Role::OrificeExponent => "orifice_exponent",
        }
    }
}
