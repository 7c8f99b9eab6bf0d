//! Backends: printers of a [`KernelDesc`], one per target language.
//!
//! A backend reads the description only (layout, scheduled function bodies, parameter
//! programs); it decides spelling, never what is computed. Every backend passes the same
//! behaviour tests against the same description.

pub mod c;
pub mod infix;
pub mod rust;

use crate::kernel::KernelDesc;

/// A printer of kernel descriptions.
pub trait Backend {
    /// What the backend produces: tokens, source files, ...
    type Output;

    /// Print one model.
    fn emit(&self, desc: &KernelDesc) -> Self::Output;
}
