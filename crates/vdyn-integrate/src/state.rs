//! The state types the integrators step ([`State`], from `vdyn-model`).

pub use vdyn_model::State;

/// Copy `src` into `dst` (same length).
#[inline]
pub(crate) fn assign<S: State>(dst: &mut S, src: &S) {
    dst.as_mut().copy_from_slice(src.as_ref());
}
