//! `Values<R>`: everything the kernels read (parameters, cache slots, ride deflections), as
//! named fields generic over the scalar, and its gathering into lanes.

use proc_macro2::TokenStream;
use quote::quote;

use super::expr::name;
use crate::kernel::KernelDesc;

/// The `Values` struct and its lane gathering.
pub fn items(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let mut fields = Vec::new();
    let mut idents = Vec::new();
    for p in &lay.params {
        let doc = format!(
            "`{}` [{}] ({}): {}",
            p.name,
            p.unit,
            p.provenance.as_str(),
            p.note
        );
        let n = name(&p.ident);
        fields.push(quote!(#[doc = #doc] pub #n: R,));
        idents.push(n);
    }
    for r in &lay.ride {
        let doc = format!(
            "Static ride deflection of `{}` (m), set by the statics.",
            r.element
        );
        let n = name(&r.ident);
        fields.push(quote!(#[doc = #doc] pub #n: R,));
        idents.push(n);
    }
    for c in &lay.cache {
        let doc = format!("Cache: `{}`.", c.formula);
        let n = name(&c.ident);
        fields.push(quote!(#[doc = #doc] pub #n: R,));
        idents.push(n);
    }
    quote! {
        /// What the kernels read: parameter values (spec order), the static ride deflections
        /// and the cache of parameter-only work, in the scalar `R` (`f64`, or lanes of
        /// independent parameter sets). Kept consistent by [`Params`]; gather lanes with
        /// [`Values::gather`].
        ///
        /// `repr(C)` with every field an `R`: the kernel ABI reads it as `N` consecutive `R`s.
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[repr(C)]
        pub struct Values<R = f64> {
            #(#fields)*
        }

        impl<R: Real> Values<R> {
            /// Lane `i` from the parameter set `v[i]`; lanes beyond `v.len()` repeat the last
            /// set (an empty `v` gives NaN everywhere).
            pub fn gather(v: &[&Values]) -> Self {
                let lane = |i: usize| v.get(i).or(v.last()).copied();
                Values {
                    #(#idents: R::from_fn(|i| lane(i).map_or(f64::NAN, |s| s.#idents)),)*
                }
            }
        }
    }
}
