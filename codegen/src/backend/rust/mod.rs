//! The Rust backend: a kernel module as `quote` tokens (formatted by prettyplease).
//!
//! The module holds constants and name tables ([`consts`]), the `Values` the kernels read
//! ([`values`]), `Params` with its parameter programs and statics ([`params`]), the kernel
//! functions, generic over the scalar ([`kernels`]), and the `vdyn_model::Model` and
//! `LaneModel` impls ([`model`]). [`expr`] spells expressions and statements.

pub mod consts;
pub mod expr;
pub mod kernels;
pub mod model;
pub mod params;
pub mod values;

use proc_macro2::TokenStream;
use quote::quote;

use super::Backend;
use crate::kernel::KernelDesc;

pub use expr::ident;

/// Prints the module's items (the caller wraps them in `mod name { ... }`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Rust;

impl Backend for Rust {
    type Output = TokenStream;

    fn emit(&self, d: &KernelDesc) -> TokenStream {
        let consts = consts::items(d);
        let values = values::items(d);
        let params = params::items(d);
        let kernels = kernels::items(d);
        let model = model::items();
        quote! {
            #consts
            #values
            #params
            #kernels
            #model
        }
    }
}
