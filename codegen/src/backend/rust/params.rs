//! `Params`: defaults → derived values → bounds → cache → statics, and the contact check.

use proc_macro2::TokenStream;
use quote::quote;

use super::expr::{float, index, name, print, Printer, Scalar};
use crate::assemble::Comparison;
use crate::kernel::{FnKind, KernelDesc, Reads};

/// The `Params` struct, its `impl` and `check_contact`.
pub fn items(d: &KernelDesc) -> TokenStream {
    let body = methods(d);
    let contact = contact(d);
    quote! {
        /// A parameter set: the values the kernels read, with derived values, the cache and
        /// the static ride deflections and equilibrium kept consistent by every change.
        #[derive(Clone, Debug)]
        pub struct Params {
            values: Values,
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

fn methods(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let inits = lay
        .params
        .iter()
        .map(|p| {
            let n = name(&p.ident);
            let v = match p.default {
                Some(v) => float(v),
                None => quote!(f64::NAN),
            };
            quote!(#n: #v,)
        })
        .chain(lay.ride.iter().map(|r| {
            let n = name(&r.ident);
            quote!(#n: 0.0,)
        }))
        .chain(lay.cache.iter().map(|c| {
            let n = name(&c.ident);
            quote!(#n: 0.0,)
        }));
    let get_arms = lay.params.iter().map(|p| {
        let (n, s) = (name(&p.ident), &p.name);
        quote!(#s => Some(self.values.#n),)
    });
    let set_arms = lay.params.iter().map(|p| {
        let (n, s) = (name(&p.ident), &p.name);
        if p.settable() {
            quote!(#s => &mut self.values.#n,)
        } else {
            quote!(#s => return Err(::vdyn_model::ParamError::Derived),)
        }
    });
    let ride_fields = lay.ride.iter().map(|r| name(&r.ident));
    let refresh = refresh(d);
    let validate = validate(d);
    quote! {
        impl Params {
            /// The spec's default values. They were checked to have a static equilibrium when
            /// this kernel was generated.
            pub fn new() -> Self {
                let mut p = Params {
                    values: Values { #(#inits)* },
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

            /// What the kernels read.
            pub fn values(&self) -> &Values {
                &self.values
            }

            /// The static equilibrium state on a flat road at height zero.
            pub fn equilibrium(&self) -> State {
                self.equilibrium
            }

            /// Static ride deflections of the elements in [`RIDE_ELEMENTS`].
            pub fn ride(&self) -> [f64; N_RIDE] {
                [#(self.values.#ride_fields),*]
            }

            /// Newton iterations the last static solve took.
            pub fn statics_iterations(&self) -> usize {
                self.iterations
            }

            #refresh

            #validate
        }

        /// The kernel ABI's defaults (`ModelAbi::defaults`): the spec's values, derived
        /// values, cache and statics into `values` (`Values` as doubles) and the static
        /// equilibrium into `equilibrium`; the Newton iterations.
        fn abi_defaults(
            values: &mut [f64],
            equilibrium: &mut [f64],
        ) -> Result<usize, ::vdyn_model::ParamError> {
            abi_store(&Params::new(), values, equilibrium)
        }

        /// The kernel ABI's refresh (`ModelAbi::refresh`): from the set parameters in
        /// `values`, the derived values, cache and statics, in place, and the static
        /// equilibrium; on an error both buffers are left as they were.
        fn abi_refresh(
            values: &mut [f64],
            equilibrium: &mut [f64],
        ) -> Result<usize, ::vdyn_model::ParamError> {
            abi_sizes(values, equilibrium)?;
            // SAFETY: `Values` is `repr(C)` with only `f64` fields, as many as `values`
            // holds (checked), and a slice of `f64` is aligned for it.
            let v = unsafe { ::core::ptr::read(values.as_ptr().cast::<Values>()) };
            let mut p = Params {
                values: v,
                equilibrium: [f64::NAN; N_STATE],
                iterations: 0,
            };
            p.refresh()?;
            abi_store(&p, values, equilibrium)
        }

        /// Both buffers have this model's sizes.
        fn abi_sizes(values: &[f64], equilibrium: &[f64]) -> Result<(), ::vdyn_model::ParamError> {
            if values.len() == ::vdyn_model::abi::n_values::<Kernel>() && equilibrium.len() == N_STATE {
                Ok(())
            } else {
                Err(::vdyn_model::ParamError::Invalid(
                    "kernel ABI: a parameter buffer does not have the model's size",
                ))
            }
        }

        /// `p`'s values and equilibrium into the buffers.
        fn abi_store(
            p: &Params,
            values: &mut [f64],
            equilibrium: &mut [f64],
        ) -> Result<usize, ::vdyn_model::ParamError> {
            abi_sizes(values, equilibrium)?;
            // SAFETY: as in `abi_refresh`.
            unsafe { ::core::ptr::write(values.as_mut_ptr().cast::<Values>(), p.values) };
            for (e, x) in equilibrium.iter_mut().zip(p.equilibrium.iter()) {
                *e = *x;
            }
            Ok(p.iterations)
        }
    }
}

/// `refresh`: derived values, bounds, the cache, then the statics and ride deflections.
fn refresh(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let derived = d.params.derived.iter().map(|(i, b)| {
        let pb = print(lay, b, Reads::Params, Scalar::F64);
        let (stmts, e) = (&pb.stmts, &pb.results[0]);
        let n = name(&lay.params[*i].ident);
        quote!({ let p = &self.values; #(#stmts)* let v = #e; self.values.#n = v; })
    });
    let cache = print(lay, &d.params.cache, Reads::Params, Scalar::F64);
    let cache_stmts = &cache.stmts;
    let cache_assigns = cache.results.iter().zip(&lay.cache).map(|(e, c)| {
        let n = name(&c.ident);
        quote!(self.values.#n = #e;)
    });
    let ride_assigns = lay.ride.iter().enumerate().map(|(k, r)| {
        let (n, k) = (name(&r.ident), index(k));
        quote!(self.values.#n = ride[#k];)
    });
    let n = index(lay.n_coord());
    let starts = lay.levels.iter().enumerate().map(|(k, l)| {
        let (k, v) = (index(lay.n_coord() + k), float(l.unknown_start()));
        quote!(u[#k] = #v;)
    });
    let solved = lay.levels.iter().enumerate().map(|(k, l)| {
        let (k, f, scale) = (index(lay.n_coord() + k), name(&l.ident), float(l.scale));
        quote!(self.values.#f = u[#k] * #scale;)
    });
    let in_range = lay.levels.iter().filter_map(|l| {
        let ([lo, hi], msg) = l.range.as_ref()?;
        let (f, lo, hi) = (name(&l.ident), float(*lo), float(*hi));
        Some(quote!(
            if !(self.values.#f >= #lo && self.values.#f <= #hi) {
                return Err(::vdyn_model::ParamError::Invalid(#msg));
            }
        ))
    });
    // With levels, the solve that retries a singular start (`newton_levelled`).
    let (newton, n_coord) = if lay.levels.is_empty() {
        (quote!(::vdyn_model::statics::newton), None)
    } else {
        (
            quote!(::vdyn_model::statics::newton_levelled),
            Some(quote!(N_COORD)),
        )
    };
    let n_coord = n_coord.into_iter();
    // The cache slots of ride deflections, now that they are set.
    let refill = if lay.ride.is_empty() {
        quote!()
    } else {
        quote!(self.fill_cache();)
    };
    let rederive = if lay.levels.is_empty() {
        quote!()
    } else {
        quote!(self.derive_and_cache()?;)
    };
    quote! {
        /// Derived values, the bounds, then the cache.
        fn derive_and_cache(&mut self) -> Result<(), ::vdyn_model::ParamError> {
            #(#derived)*
            self.validate()?;
            self.fill_cache();
            Ok(())
        }

        /// The cache (of parameters and the static ride deflections).
        fn fill_cache(&mut self) {
            // The cache reads parameters and ride deflections, never itself: a copy is
            // consistent.
            let p = self.values;
            #(#cache_stmts)*
            #(#cache_assigns)*
        }

        /// Recompute derived values, the cache and the statics (with the parameters they
        /// solve for, from the spec's values, then derived values and cache again).
        fn refresh(&mut self) -> Result<(), ::vdyn_model::ParamError> {
            self.derive_and_cache()?;
            let mut u = [0.0; N_STATIC];
            #(#starts)*
            let iterations = #newton(&mut u, #(#n_coord,)* |u, r, j| {
                static_residual(u, &self.values, r);
                static_jacobian(u, &self.values, j);
            })
            .map_err(::vdyn_model::ParamError::Statics)?;
            #(#solved)*
            #(#in_range)*
            #rederive
            let mut q = [0.0; N_COORD];
            q.copy_from_slice(&u[..#n]);
            check_contact(&q, &self.values)?;
            let mut ride = [0.0; N_RIDE];
            ride_deflections(&q, &self.values, &mut ride);
            #(#ride_assigns)*
            #refill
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
    let pr = Printer::new(lay, &d.params.bounds, Scalar::F64);
    let stmts = pr.stmts();
    let checks = pr.results().into_iter().zip(&lay.bounds).map(|(e, b)| {
        let msg = &b.message;
        let (comparison, limit) = b.rule.comparison();
        let limit = proc_macro2::Literal::f64_unsuffixed(limit);
        let holds = match comparison {
            Comparison::Above => quote!(#e > #limit),
            Comparison::AtLeast => quote!(#e >= #limit),
            Comparison::AtMost => quote!(#e <= #limit),
        };
        quote!(if !(#holds) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
    });
    quote! {
        fn validate(&self) -> Result<(), ::vdyn_model::ParamError> {
            let p = &self.values;
            #(#stmts)*
            #(#checks)*
            Ok(())
        }
    }
}

/// `check_contact`: every tire compressed at the equilibrium.
fn contact(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let f = d.function(FnKind::Contact);
    let pb = print(lay, &f.block, f.kind.reads(), Scalar::F64);
    let (binds, stmts) = (&pb.binds, &pb.stmts);
    let conds = pb.results.iter().zip(&lay.wheels).map(|(e, w)| {
        let msg = format!(
            "wheel `{}` does not press on the road at static equilibrium",
            w.name
        );
        quote!(if !(#e > 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
    });
    quote! {
        fn check_contact(q: &Coords, p: &Values) -> Result<(), ::vdyn_model::ParamError> {
            #(#binds)*
            #(#stmts)*
            #(#conds)*
            Ok(())
        }
    }
}
