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
        allow_on_items(quote! {
            #consts
            #values
            #params
            #kernels
            #model
        })
    }
}

/// The lints generated code does not follow, allowed on every generated item so that the
/// module needs no `#[allow]` where it is embedded: names from the spec (`CL_t`, `z_wheel_1L`),
/// fully parenthesised expressions, arguments a function does not read, the parts of the
/// module a user does not call, and clippy's style and pedantic advice on machine-written
/// arithmetic.
pub const ALLOWED_LINTS: &str = "non_snake_case, unused_parens, unused_variables, dead_code, \
     clippy::all, clippy::pedantic, clippy::nursery";

/// `#[allow(ALLOWED_LINTS)]` on every top-level item.
fn allow_on_items(items: TokenStream) -> TokenStream {
    let mut file: syn::File =
        syn::parse2(items).unwrap_or_else(|e| unreachable!("generated code always parses: {e}"));
    let lints: TokenStream = ALLOWED_LINTS
        .parse()
        .unwrap_or_else(|e| unreachable!("lint names are tokens: {e}"));
    let attr: syn::Attribute = syn::parse_quote!(#[allow(#lints)]);
    for item in &mut file.items {
        let attrs = match item {
            syn::Item::Const(i) => &mut i.attrs,
            syn::Item::Fn(i) => &mut i.attrs,
            syn::Item::Impl(i) => &mut i.attrs,
            syn::Item::Struct(i) => &mut i.attrs,
            syn::Item::Type(i) => &mut i.attrs,
            syn::Item::Use(i) => &mut i.attrs,
            _ => continue,
        };
        attrs.insert(0, attr.clone());
    }
    file.items.iter().map(|i| quote!(#i)).collect()
}
