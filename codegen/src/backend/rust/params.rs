//! `Params`: defaults → derived values → bounds → cache → statics, and the contact check.

use proc_macro2::TokenStream;
use quote::quote;

use super::expr::{float, ident, index, print, Printer};
use crate::kernel::{FnKind, KernelDesc, Reads};

/// The `Params` struct, its `impl` and `check_contact`.
pub fn items(d: &KernelDesc) -> TokenStream {
    let fields = fields(d);
    let body = methods(d);
    let contact = contact(d);
    quote! {
        /// Parameter values, with derived values, hoisted parameter-only work, the static ride
        /// deflections and the static equilibrium kept current by every change.
        #[derive(Clone, Debug)]
        pub struct Params {
            #(#fields)*
            ride: [f64; N_RIDE],
            cache: [f64; N_CACHE],
            equilibrium: State,
            iterations: usize,
        }

        impl Default for Params {
            fn default() -> Self {
                Self::new()
            }
        }

        #body

        #contact
    }
}

fn fields(d: &KernelDesc) -> Vec<TokenStream> {
    d.layout
        .params
        .iter()
        .map(|p| {
            let name = ident(&p.name);
            let doc = format!(
                "`{}` [{}] ({}): {}",
                p.name,
                p.unit,
                p.provenance.as_str(),
                p.note
            );
            quote!(#[doc = #doc] #name: f64,)
        })
        .collect()
}

fn methods(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let param_inits = lay.params.iter().map(|p| {
        let name = ident(&p.name);
        let v = match p.default {
            Some(v) => float(v),
            None => quote!(f64::NAN),
        };
        quote!(#name: #v,)
    });
    let get_arms = lay.params.iter().map(|p| {
        let (name, s) = (ident(&p.name), &p.name);
        quote!(#s => Some(self.#name),)
    });
    let set_arms = lay.params.iter().map(|p| {
        let (name, s) = (ident(&p.name), &p.name);
        match p.default {
            Some(_) => quote!(#s => &mut self.#name,),
            None => quote!(#s => return Err(::vdyn_model::ParamError::Derived),),
        }
    });
    let refresh = refresh(d);
    let validate = validate(d);
    quote! {
        impl Params {
            /// The spec's default values. They were checked to have a static equilibrium when
            /// this kernel was generated.
            pub fn new() -> Self {
                let mut p = Params {
                    #(#param_inits)*
                    ride: [0.0; N_RIDE],
                    cache: [0.0; N_CACHE],
                    equilibrium: [f64::NAN; N_STATE],
                    iterations: 0,
                };
                // Defaults were verified at generation; on the impossible failure the
                // equilibrium stays NaN, which every consumer detects.
                let _ = p.refresh();
                p
            }

            /// Value of a parameter (set or derived) by name.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    #(#get_arms)*
                    _ => None,
                }
            }

            /// Set a parameter by name; derived values and the statics are recomputed. On any
            /// error the previous values are kept.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), ::vdyn_model::ParamError> {
                if !value.is_finite() {
                    return Err(::vdyn_model::ParamError::NotFinite);
                }
                let before = self.clone();
                let slot: &mut f64 = match name {
                    #(#set_arms)*
                    _ => return Err(::vdyn_model::ParamError::Unknown),
                };
                *slot = value;
                match self.refresh() {
                    Ok(()) => Ok(()),
                    Err(e) => {
                        *self = before;
                        Err(e)
                    }
                }
            }

            /// The static equilibrium state on a flat road at height zero.
            pub fn equilibrium(&self) -> State {
                self.equilibrium
            }

            /// Static ride deflections of the elements in [`RIDE_ELEMENTS`].
            pub fn ride(&self) -> [f64; N_RIDE] {
                self.ride
            }

            /// Newton iterations the last static solve took.
            pub fn statics_iterations(&self) -> usize {
                self.iterations
            }

            #refresh

            #validate
        }
    }
}

/// `refresh`: derived values, bounds, the cache, then the statics.
fn refresh(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let derived_assigns = d.params.derived.iter().map(|(i, b)| {
        let pb = print(lay, b, Reads::Params);
        let lets = &pb.lets;
        let e = &pb.results[0];
        let name = ident(&lay.params[*i].name);
        quote!({ let p = &*self; #(#lets)* let v = #e; self.#name = v; })
    });
    let cache = print(lay, &d.params.cache, Reads::Params);
    let cache_lets = &cache.lets;
    let cache_assigns = cache.results.iter().enumerate().map(|(k, e)| {
        let k = index(k);
        quote!(cache[#k] = #e;)
    });
    quote! {
        /// Recompute derived values, the cache and the statics.
        fn refresh(&mut self) -> Result<(), ::vdyn_model::ParamError> {
            #(#derived_assigns)*
            self.validate()?;
            let mut cache = [0.0; N_CACHE];
            {
                let p = &*self;
                #(#cache_lets)*
                #(#cache_assigns)*
            }
            self.cache = cache;
            let mut q = [0.0; N_COORD];
            let iterations = ::vdyn_model::statics::newton(&mut q, |q, r, j| {
                static_residual(q, self, r);
                static_jacobian(q, self, j);
            })
            .map_err(::vdyn_model::ParamError::Statics)?;
            check_contact(&q, self)?;
            let mut ride = [0.0; N_RIDE];
            ride_deflections(&q, self, &mut ride);
            self.ride = ride;
            self.iterations = iterations;
            let mut x = [0.0; N_STATE];
            x[..N_COORD].copy_from_slice(&q);
            self.equilibrium = x;
            Ok(())
        }
    }
}

/// `validate`: masses, inertias and law arguments within their bounds.
fn validate(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let b = &d.params.bounds;
    let pr = Printer::new(lay, b);
    let lets = pr.lets(b);
    let checks = pr.results(b).into_iter().zip(&lay.bounds).map(|(e, b)| {
        let msg = &b.message;
        if b.strict {
            quote!(if !(#e > 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
        } else {
            quote!(if !(#e >= 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
        }
    });
    quote! {
        fn validate(&self) -> Result<(), ::vdyn_model::ParamError> {
            let p = self;
            #(#lets)*
            #(#checks)*
            Ok(())
        }
    }
}

/// `check_contact`: every tire compressed at the equilibrium.
fn contact(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let f = d.function(FnKind::Contact);
    let pb = print(lay, &f.block, f.kind.reads());
    let (binds, lets) = (&pb.binds, &pb.lets);
    let conds = pb.results.iter().zip(&lay.wheels).map(|(e, w)| {
        let msg = format!(
            "wheel `{}` does not press on the road at static equilibrium",
            w.name
        );
        quote!(if !(#e > 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
    });
    quote! {
        fn check_contact(q: &Coords, p: &Params) -> Result<(), ::vdyn_model::ParamError> {
            #(#binds)*
            #(#lets)*
            #(#conds)*
            Ok(())
        }
    }
}
