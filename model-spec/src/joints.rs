//! The joint kinds as typed identities with their schemas: the fields a `[[joint]]` entry
//! has and what each refers to, the pose components of its body a joint sets (which are
//! then not coordinates of their own), the coordinate it creates, and the rules between
//! its fields. Reading, name resolution, validation and the dimension check of joints all
//! work from this table; only the kinematics (`codegen/src/assemble/kinematics.rs`) and the typed
//! [`crate::JointKind`] know each kind.

use std::collections::HashMap;

use crate::ast::{Expr, JointKind, Pose, Span};

/// A joint kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JointType {
    /// Vertical pin: a point of the body follows a point of another in height.
    Pin,
    /// Dependent beam spanning two points.
    Beam,
    /// Rocker rotating in pitch about a pivot point of a parent body.
    Hinge,
}

/// What a joint field holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldRole {
    /// The body the joint positions (one per joint).
    Target,
    /// Another body.
    Body,
    /// A point; it may not be on the target body.
    Point {
        /// The key of the body field the point must be on, if any.
        on: Option<&'static str>,
    },
    /// A length in metres, parameters only, positive.
    Length,
    /// A position in metres, parameters only, any sign, default 0.
    Offset,
}

/// One field of a joint entry.
#[derive(Clone, Copy, Debug)]
pub struct JointField {
    /// The key.
    pub key: &'static str,
    /// What it holds.
    pub role: FieldRole,
    /// Whether it must be given (an [`FieldRole::Offset`] defaults to 0).
    pub required: bool,
    /// One line for documentation.
    pub doc: &'static str,
}

/// The schema of one joint kind.
#[derive(Clone, Copy, Debug)]
pub struct JointSchema {
    /// The kind.
    pub ty: JointType,
    /// Name as written in `kind = "..."`.
    pub name: &'static str,
    /// Its fields besides `name` and `kind`.
    pub fields: &'static [JointField],
    /// The pose components of the target it sets (they may not be among its dofs).
    pub sets: &'static [Pose],
    /// The coordinate it creates, as `(field name, unit)`: `joint.<field>` in expressions.
    pub coordinate: Option<(&'static str, &'static str)>,
    /// One line for documentation.
    pub doc: &'static str,
}

const fn field(
    key: &'static str,
    role: FieldRole,
    required: bool,
    doc: &'static str,
) -> JointField {
    JointField {
        key,
        role,
        required,
        doc,
    }
}

const PIN: JointSchema = JointSchema {
    ty: JointType::Pin,
    name: "pin",
    fields: &[
        field(
            "parent",
            FieldRole::Point { on: None },
            true,
            "the point the child is pinned to",
        ),
        field("child", FieldRole::Target, true, "the pinned body"),
        field(
            "x",
            FieldRole::Offset,
            false,
            "longitudinal position of the pin on the child, behind its CG",
        ),
        field(
            "y",
            FieldRole::Offset,
            false,
            "lateral position of the pin on the child",
        ),
    ],
    sets: &[Pose::Z],
    coordinate: None,
    doc:
        "the child's point (x, y) follows point `parent` in height; the child's heave is eliminated",
};

const BEAM: JointSchema = JointSchema {
    ty: JointType::Beam,
    name: "beam",
    fields: &[
        field("body", FieldRole::Target, true, "the beam body"),
        field(
            "front",
            FieldRole::Point { on: None },
            true,
            "the front end",
        ),
        field("rear", FieldRole::Point { on: None }, true, "the rear end"),
        field(
            "length",
            FieldRole::Length,
            true,
            "distance between the ends",
        ),
    ],
    sets: &[Pose::Z, Pose::Pitch, Pose::Roll],
    coordinate: None,
    doc: "heave = mean of the ends, pitch = asin((rear - front)/length), no roll",
};

const HINGE: JointSchema = JointSchema {
    ty: JointType::Hinge,
    name: "hinge",
    fields: &[
        field("body", FieldRole::Target, true, "the rotating body"),
        field(
            "parent",
            FieldRole::Body,
            true,
            "the body carrying the pivot",
        ),
        field(
            "pivot",
            FieldRole::Point { on: Some("parent") },
            true,
            "the pivot, on `parent`",
        ),
    ],
    sets: &[Pose::Z, Pose::Pitch, Pose::Roll],
    coordinate: Some(("angle", "rad")),
    doc: "body rotates in pitch about `pivot`, relative to its parent; creates `joint.angle`",
};

impl JointType {
    /// Every joint kind.
    pub const ALL: &'static [JointType] = &[JointType::Pin, JointType::Beam, JointType::Hinge];

    /// Its schema.
    pub fn schema(self) -> &'static JointSchema {
        match self {
            JointType::Pin => &PIN,
            JointType::Beam => &BEAM,
            JointType::Hinge => &HINGE,
        }
    }

    /// Its name as written in `kind = "..."`.
    pub fn name(self) -> &'static str {
        self.schema().name
    }

    /// The kind of that name.
    pub fn from_name(name: &str) -> Option<JointType> {
        JointType::ALL.iter().copied().find(|k| k.name() == name)
    }
}

/// What every stage asks of a joint, by kind.
impl JointKind {
    /// Its kind.
    pub fn ty(&self) -> JointType {
        match self {
            JointKind::Pin { .. } => JointType::Pin,
            JointKind::Beam { .. } => JointType::Beam,
            JointKind::Hinge { .. } => JointType::Hinge,
        }
    }

    /// The body it positions.
    pub fn target(&self) -> usize {
        match self {
            JointKind::Pin { child, .. } => *child,
            JointKind::Beam { body, .. } | JointKind::Hinge { body, .. } => *body,
        }
    }

    /// The points it refers to, in schema order.
    pub fn points(&self) -> Vec<usize> {
        match self {
            JointKind::Pin { parent, .. } => vec![*parent],
            JointKind::Beam { front, rear, .. } => vec![*front, *rear],
            JointKind::Hinge { pivot, .. } => vec![*pivot],
        }
    }

    /// The bodies other than the target it refers to.
    pub fn bodies(&self) -> Vec<usize> {
        match self {
            JointKind::Pin { .. } | JointKind::Beam { .. } => Vec::new(),
            JointKind::Hinge { parent, .. } => vec![*parent],
        }
    }

    /// Its parameter-only expressions, with their keys.
    pub fn exprs(&self) -> Vec<(&'static str, &Expr)> {
        match self {
            JointKind::Pin { x, y, .. } => vec![("x", x), ("y", y)],
            JointKind::Beam { length, .. } => vec![("length", length)],
            JointKind::Hinge { .. } => Vec::new(),
        }
    }
}

/// A joint field after name resolution.
#[derive(Clone, Debug)]
pub enum Resolved {
    /// A body index.
    Body(usize),
    /// A point index.
    Point(usize),
    /// A parameter-only expression.
    Expr(Expr),
}

/// The resolved fields of one joint entry, by key.
pub(crate) struct Fields {
    /// The fields given.
    pub map: HashMap<&'static str, Resolved>,
    /// The entry's span, for defaults.
    pub span: Span,
}

impl Fields {
    // A field that is missing or did not resolve has its error reported already: index 0
    // or the default stands in.
    fn body(&mut self, key: &str) -> usize {
        match self.map.remove(key) {
            Some(Resolved::Body(b)) => b,
            _ => 0,
        }
    }

    fn point(&mut self, key: &str) -> usize {
        match self.map.remove(key) {
            Some(Resolved::Point(p)) => p,
            _ => 0,
        }
    }

    fn expr(&mut self, key: &str) -> Expr {
        match self.map.remove(key) {
            Some(Resolved::Expr(e)) => e,
            _ => Expr::number(0.0, self.span),
        }
    }
}

/// Builds the typed joint from its resolved fields.
pub(crate) fn build(ty: JointType, mut f: Fields) -> JointKind {
    match ty {
        JointType::Pin => JointKind::Pin {
            parent: f.point("parent"),
            child: f.body("child"),
            x: f.expr("x"),
            y: f.expr("y"),
        },
        JointType::Beam => JointKind::Beam {
            body: f.body("body"),
            front: f.point("front"),
            rear: f.point("rear"),
            length: f.expr("length"),
        },
        JointType::Hinge => JointKind::Hinge {
            body: f.body("body"),
            parent: f.body("parent"),
            pivot: f.point("pivot"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_one_target_and_builds_back_its_fields() {
        for &ty in JointType::ALL {
            let s = ty.schema();
            assert_eq!(JointType::from_name(s.name), Some(ty));
            let targets = s.fields.iter().filter(|f| f.role == FieldRole::Target);
            assert_eq!(targets.count(), 1, "{}", s.name);
            let mut fields = HashMap::new();
            for (i, f) in s.fields.iter().enumerate() {
                let v = match f.role {
                    FieldRole::Target | FieldRole::Body => Resolved::Body(10 + i),
                    FieldRole::Point { on } => {
                        if let Some(on) = on {
                            assert!(s
                                .fields
                                .iter()
                                .any(|g| g.key == on && g.role == FieldRole::Body));
                        }
                        Resolved::Point(10 + i)
                    }
                    FieldRole::Length | FieldRole::Offset => Resolved::Expr(Expr::number(
                        i as f64,
                        Span {
                            file: crate::ast::FileId(0),
                            start: 0,
                            end: 0,
                        },
                    )),
                };
                fields.insert(f.key, v);
            }
            let span = Span {
                file: crate::ast::FileId(0),
                start: 0,
                end: 0,
            };
            let kind = build(ty, Fields { map: fields, span });
            assert_eq!(kind.ty(), ty);
            let target = s
                .fields
                .iter()
                .position(|f| f.role == FieldRole::Target)
                .unwrap();
            assert_eq!(kind.target(), 10 + target, "{}", s.name);
            let mut points = kind.points();
            points.sort_unstable();
            let want: Vec<usize> = s
                .fields
                .iter()
                .enumerate()
                .filter(|(_, f)| matches!(f.role, FieldRole::Point { .. }))
                .map(|(i, _)| 10 + i)
                .collect();
            assert_eq!(points, want, "{}", s.name);
        }
    }
}
