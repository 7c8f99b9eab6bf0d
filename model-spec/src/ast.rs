//! The resolved model spec: what the parser hands to the generator.
//!
//! Every name in every expression has been resolved to a [`Ref`]; templates (`for = [...]`)
//! have been expanded; included files have been merged. Every item keeps the [`Span`] of the
//! spec text it came from so that later stages (the generator) can report located errors.

use crate::laws::{Arg, Law};

pub use crate::range::Range;
pub use crate::source::{FileId, SourceFile, SourceMap, Span};

/// Where a parameter's value comes from (the spec's `source` tag); shared with the kernels.
pub use vdyn_model::Provenance;

/// A scalar parameter.
#[derive(Clone, Debug)]
pub struct Param {
    /// Name (a valid identifier).
    pub name: String,
    /// A literal value or an expression in other parameters.
    pub value: ParamValue,
    /// Unit as written, e.g. `"N/m"`.
    pub unit: String,
    /// Span of the unit string.
    pub unit_span: Span,
    /// Provenance tag.
    pub provenance: Provenance,
    /// One-line source or justification.
    pub note: String,
    /// Plausible range of a literal value (`range = [lo, hi]`, in `unit`), when given.
    pub range: Option<Range>,
    /// `solve = "..."`: the statics choose this parameter, together with the coordinates, so
    /// that this expression (of the kinematics, like an element end) is zero at equilibrium;
    /// the literal value is where the static solve starts. A levelling valve, for instance.
    pub solve: Option<Expr>,
    /// Span of the whole entry.
    pub span: Span,
}

/// Value of a parameter.
#[derive(Clone, Debug)]
pub enum ParamValue {
    /// A finite literal.
    Value(f64),
    /// An expression over other parameters only (acyclic).
    Derived(Expr),
}

/// A parsed, resolved expression.
#[derive(Clone, Debug)]
pub struct Expr {
    /// The expression text after template substitution.
    pub text: String,
    /// Syntax tree.
    pub node: ExprNode,
    /// Span of the string in the spec.
    pub span: Span,
}

impl Expr {
    /// A number, standing at `span` (for defaults).
    pub fn number(v: f64, span: Span) -> Expr {
        Expr {
            text: format!("{v}"),
            node: ExprNode::Num(v),
            span,
        }
    }
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^` (right-associative, binds tighter than unary minus on its left: `-a^2 = -(a^2)`)
    Pow,
}

/// A function call of the expression language: a math function of the one table
/// ([`vdyn_model::func`]) or a time derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    /// `sin(x)`, `min(a, b)`, ...: see [`vdyn_model::func::Func`].
    Math(MathFunc),
    /// `rate(x)`: total time derivative (outputs only)
    Rate,
    /// `accel(x)`: second total time derivative, using the accelerations (outputs only)
    Accel,
}

/// The math functions, shared with the generator and the runtime.
pub use vdyn_model::func::{Binary, Func as MathFunc, Unary};

/// Expression syntax tree.
#[derive(Clone, Debug)]
pub enum ExprNode {
    /// Numeric literal.
    Num(f64),
    /// A resolved name.
    Ref(Ref),
    /// Unary minus.
    Neg(Box<ExprNode>),
    /// Binary operation.
    Bin(BinOp, Box<ExprNode>, Box<ExprNode>),
    /// Function call (arity checked).
    Call(Func, Vec<ExprNode>),
}

/// What a name in an expression refers to. Indices point into the [`Spec`]'s vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ref {
    /// Time `t` (s).
    Time,
    /// A parameter: `name`.
    Param(usize),
    /// A point's vertical position: `name`.
    Point(usize),
    /// A body pose component: `body.z`, `body.pitch`, `body.roll`.
    Pose(usize, Pose),
    /// The coordinate a joint creates (`joint.angle` of a hinge: rad, relative to its parent
    /// body's pitch); see [`crate::joints::JointSchema::coordinate`].
    JointCoord(usize),
    /// A quantity of an element: `element.force`, `element.deflection`, `element.internal`.
    Element(usize, ElementQty),
    /// A road channel's height: `road_name`.
    Road(usize),
}

/// A component of a body's pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pose {
    /// Heave of the centre of gravity (m, up positive).
    Z,
    /// Pitch (rad); a point at `x` metres behind the CG moves by `x·sin(pitch)`.
    Pitch,
    /// Roll (rad); a point at `y` metres to the left moves by `y·sin(roll)`.
    Roll,
}

/// A quantity of an element that outputs may read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementQty {
    /// The element's force (N, or N·m between angles: the unit `J/D` of the law schemas),
    /// positive in compression; for a tire the total contact force.
    Force,
    /// The element's deflection `δ` (the unit `D` of its ends), positive in compression.
    Deflection,
    /// The element's internal coordinate (the air spring's air-mass displacement `w`, `D`).
    Internal,
}

/// A rigid body.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name.
    pub name: String,
    /// Mass (kg), an expression over parameters.
    pub mass: Expr,
    /// Pitch inertia about the CG (kg·m²), if the body pitches.
    pub pitch_inertia: Option<Expr>,
    /// Roll inertia about the CG (kg·m²), if the body rolls.
    pub roll_inertia: Option<Expr>,
    /// Pose components that are generalized coordinates of their own.
    pub dofs: Vec<Pose>,
    /// Span of the entry.
    pub span: Span,
}

/// A named point whose vertical position is an expression of the coordinates.
#[derive(Clone, Debug)]
pub struct Point {
    /// Name.
    pub name: String,
    /// How its height is defined.
    pub def: PointDef,
    /// Span of the entry.
    pub span: Span,
}

/// Definition of a point's height.
#[derive(Clone, Debug)]
pub enum PointDef {
    /// Fixed on a body: `z + x·sin(pitch) + y·sin(roll) + plus`.
    OnBody {
        /// Index of the body.
        body: usize,
        /// Longitudinal offset behind the CG (m).
        x: Expr,
        /// Lateral offset to the left (m).
        y: Expr,
        /// Optional additional height term.
        plus: Option<Expr>,
    },
    /// Any expression of coordinates, other points and parameters.
    Expr(Expr),
}

/// A joint: it eliminates pose components by making them functions of other coordinates,
/// or creates a coordinate of its own.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Name.
    pub name: String,
    /// Kind and arguments.
    pub kind: JointKind,
    /// Span of the entry.
    pub span: Span,
}

/// The joint kinds.
#[derive(Clone, Debug)]
pub enum JointKind {
    /// Vertical pin: the point (`x`, `y`) of body `child` follows point `parent` in height;
    /// the child's heave is eliminated.
    Pin {
        /// The point (on the parent body) the child is pinned to.
        parent: usize,
        /// The child body.
        child: usize,
        /// Longitudinal position of the pin on the child, behind its CG (m).
        x: Expr,
        /// Lateral position of the pin on the child (m).
        y: Expr,
    },
    /// Dependent beam: body `body` spans points `front` and `rear`, `length` apart; its heave is
    /// their mean and its pitch `asin((rear - front)/length)`.
    Beam {
        /// The beam body.
        body: usize,
        /// Front end point.
        front: usize,
        /// Rear end point.
        rear: usize,
        /// Distance between the ends (m).
        length: Expr,
    },
    /// Hinge: body `body` rotates in pitch about point `pivot` of body `parent`; creates the
    /// coordinate `joint.angle` (relative to the parent's pitch); the body's heave is the pivot's.
    Hinge {
        /// The rotating body.
        body: usize,
        /// The body carrying the pivot.
        parent: usize,
        /// The pivot point (on `parent`).
        pivot: usize,
    },
}

/// Left or right road track; shared with the kernels.
pub use vdyn_model::Track;

/// A road input channel.
#[derive(Clone, Debug)]
pub struct Road {
    /// Name.
    pub name: String,
    /// The track it runs in.
    pub track: Track,
    /// Distance of the contact point behind the front axle (m), an expression over parameters.
    pub offset: Expr,
    /// Span of the entry.
    pub span: Span,
}

/// A force element.
#[derive(Clone, Debug)]
pub struct Element {
    /// Name.
    pub name: String,
    /// Its law.
    pub law: Law,
    /// Span of the law string.
    pub law_span: Span,
    /// The two ends: deflection `δ = ends[0] - ends[1]` (compression positive when `ends[0]`
    /// is the lower body). For a tire: `[road height, wheel point]`.
    pub ends: [Expr; 2],
    /// Law arguments (validated against the law's schema), in spec order.
    pub args: Vec<(Arg, Expr)>,
    /// For tires: the road channel index.
    pub road: Option<usize>,
    /// For tires: the axle name the wheel belongs to.
    pub axle: Option<String>,
    /// Span of the entry.
    pub span: Span,
}

/// A named output.
#[derive(Clone, Debug)]
pub struct Output {
    /// Name.
    pub name: String,
    /// Its value; may use `rate()`, `accel()` and element quantities.
    pub expr: Expr,
    /// Unit as written.
    pub unit: String,
    /// Span of the unit string.
    pub unit_span: Span,
    /// Span of the entry.
    pub span: Span,
}

/// A whole resolved spec.
#[derive(Clone, Debug)]
pub struct Spec {
    /// Model name (a valid Rust identifier).
    pub name: String,
    /// One-paragraph description.
    pub doc: String,
    /// Parameters in an order where every derived one follows what it uses.
    pub params: Vec<Param>,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Points.
    pub points: Vec<Point>,
    /// Joints.
    pub joints: Vec<Joint>,
    /// Road channels.
    pub roads: Vec<Road>,
    /// Force elements.
    pub elements: Vec<Element>,
    /// Outputs.
    pub outputs: Vec<Output>,
    /// Index of the parameter that holds gravitational acceleration (the spec's `model.gravity`).
    pub gravity: usize,
    /// The files it came from.
    pub sources: SourceMap,
    /// Warnings (plausibility of values): the spec is valid, but a value looks like a slip.
    pub warnings: Vec<crate::diag::Diagnostic>,
}
