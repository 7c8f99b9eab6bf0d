//! The kernel functions: one Rust function per [`FnKind`] (the contact check lives with
//! `Params`).

use proc_macro2::TokenStream;
use quote::quote;

use super::expr::{index, print, Printed};
use crate::kernel::{FnKind, Function, KernelDesc};

/// Every kernel function.
pub fn items(d: &KernelDesc) -> TokenStream {
    let fns = d
        .functions
        .iter()
        .filter(|f| f.kind != FnKind::Contact)
        .map(|f| function(d, f));
    quote!(#(#fns)*)
}

/// Row-major matrix destination `name[k][l]` of result `i`.
fn matrix(name: &str, n: usize, i: usize) -> TokenStream {
    let (k, l) = (index(i / n), index(i % n));
    let name = proc_macro2::Ident::new(name, proc_macro2::Span::call_site());
    quote!(#name[#k][#l])
}

/// Vector destination `name[k]`.
fn vector(name: &str, k: usize) -> TokenStream {
    let k = index(k);
    let name = proc_macro2::Ident::new(name, proc_macro2::Span::call_site());
    quote!(#name[#k])
}

fn assigns(results: &[TokenStream], dest: impl Fn(usize) -> TokenStream) -> Vec<TokenStream> {
    results
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let to = dest(k);
            quote!(#to = #e;)
        })
        .collect()
}

fn function(d: &KernelDesc, f: &Function) -> TokenStream {
    let lay = &d.layout;
    let n = lay.n_coord();
    let Printed {
        binds,
        lets,
        results,
    } = print(lay, &f.block, f.kind.reads());
    match f.kind {
        FnKind::Derivatives => {
            let vel_copies = (0..n).map(|k| {
                let (i, j) = (index(k), index(n + k));
                quote!(dx[#i] = x[#j];)
            });
            let acc = assigns(&results, |k| vector("dx", n + k));
            quote! {
                /// State derivative `dx = f(t, x, u)`: straight-line code, no heap, no panics.
                #[inline]
                pub fn derivatives(t: f64, x: &State, u: &Input, p: &Params, dx: &mut State) {
                    #(#binds)*
                    #(#lets)*
                    #(#vel_copies)*
                    #(#acc)*
                }
            }
        }
        FnKind::Outputs => {
            let outs = assigns(&results, |k| vector("y", k));
            quote! {
                /// The named outputs ([`OUTPUTS`]) at a state.
                #[inline]
                pub fn outputs(t: f64, x: &State, u: &Input, p: &Params, y: &mut Output) {
                    #(#binds)*
                    #(#lets)*
                    #(#outs)*
                }
            }
        }
        FnKind::StaticResidual => {
            let outs = assigns(&results, |k| vector("r", k));
            quote! {
                /// Static generalized forces at coordinates `q` (rates and road zero; unilateral
                /// contacts bilateral, travel stops off). Zero at the static equilibrium.
                pub fn static_residual(q: &Coords, p: &Params, r: &mut Coords) {
                    #(#binds)*
                    #(#lets)*
                    #(#outs)*
                }
            }
        }
        FnKind::StaticJacobian => {
            let outs = assigns(&results, |i| matrix("j", n, i));
            quote! {
                /// Jacobian `∂r/∂q` of [`static_residual`].
                pub fn static_jacobian(q: &Coords, p: &Params, j: &mut [[f64; N_COORD]; N_COORD]) {
                    #(#binds)*
                    #(#lets)*
                    #(#outs)*
                }
            }
        }
        FnKind::MassMatrix => {
            let outs = assigns(&results, |i| matrix("mass", n, i));
            quote! {
                /// The mass matrix `M(q)` of the equations `M·q̈ = Q(q, q̇, u)`.
                pub fn mass_matrix(q: &Coords, p: &Params, mass: &mut [[f64; N_COORD]; N_COORD]) {
                    #(#binds)*
                    #(#lets)*
                    #(#outs)*
                }
            }
        }
        FnKind::Energy => {
            let e = &results[0];
            quote! {
                /// Total mechanical energy (J): kinetic, gravitational and elastic (the conservative
                /// part of every law; with every damping coefficient zero it is conserved on a flat road).
                pub fn energy(x: &State, u: &Input, p: &Params) -> f64 {
                    #(#binds)*
                    #(#lets)*
                    #e
                }
            }
        }
        FnKind::RideDeflections => {
            let outs = assigns(&results, |k| vector("out", k));
            quote! {
                /// Deflections at `q` of the elements in [`RIDE_ELEMENTS`].
                pub fn ride_deflections(q: &Coords, p: &Params, out: &mut [f64; N_RIDE]) {
                    #(#binds)*
                    #(#lets)*
                    #(#outs)*
                }
            }
        }
        FnKind::RoadOffsets => {
            let outs = assigns(&results, |k| vector("out", k));
            quote! {
                /// Distance (m) of each road channel's contact behind the front axle's.
                pub fn road_offsets(p: &Params, out: &mut [f64; N_ROAD]) {
                    #(#lets)*
                    #(#outs)*
                }
            }
        }
        FnKind::Contact => quote!(),
    }
}
