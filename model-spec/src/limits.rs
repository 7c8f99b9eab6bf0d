//! The documented limits of spec input (listed in `README.md`, section "Limits").
//!
//! Every limit bounds the time, memory or stack a spec can make the loader and the generator
//! use; each is generous for a vehicle model (the largest shipped spec is about a tenth of
//! each, or far less) and is reported as a located error that names it.

/// Bytes of one spec file (the top file or an included one).
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Files in one spec: the top file and every file it includes, directly or not.
pub const MAX_FILES: usize = 64;
/// Operators and function calls in one expression.
pub const MAX_EXPR_OPERATORS: usize = 1000;
/// Nesting depth of one expression: parentheses, unary minus, powers and calls.
pub const MAX_EXPR_DEPTH: usize = 64;
/// Parameters of a spec, after merging includes.
pub const MAX_PARAMS: usize = 10_000;
/// Points, roads, elements or outputs (each kind), after template expansion.
pub const MAX_ENTRIES: usize = 4096;
/// Bodies of a spec, and joints (each positions a body).
pub const MAX_BODIES: usize = 256;
/// Generalized coordinates of a model (body dofs, hinge angles, internal coordinates); the
/// generator's work grows with their square.
pub const MAX_COORDINATES: usize = 256;
/// Nesting of a point's height through the points and joints it uses, counted in expression
/// levels: bounds the generator's recursion through the kinematics.
pub const MAX_KINEMATIC_DEPTH: usize = 20_000;
/// Instances of parts in one spec (every `[[use]]`, also of parts used by parts).
pub const MAX_PART_USES: usize = 256;
/// Bytes of one template-set value.
pub const MAX_SET_VALUE_BYTES: usize = 1024;
/// Bytes of text that template expansion may produce in all.
pub const MAX_EXPANDED_BYTES: usize = 16 << 20;

/// The limit on entries of one `[[...]]` kind.
pub(crate) fn section_limit(section: crate::read::Section) -> usize {
    use crate::read::Section;
    match section {
        Section::Body | Section::Joint => MAX_BODIES,
        Section::Point | Section::Road | Section::Element | Section::Output => MAX_ENTRIES,
    }
}

/// "more than N things (the limit)": the common wording of a limit error.
pub(crate) fn exceeded(what: &str, limit: impl std::fmt::Display) -> String {
    format!("more than {limit} {what} (the limit of vdyn-spec)")
}
