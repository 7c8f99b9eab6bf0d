//! The kernel functions: one generic Rust function per [`FnKind`] (the contact check lives
//! with `Params`). The hot ones (`derivatives`, `outputs`, `derivatives_outputs`) are
//! `#[inline(always)]`, so that a caller compiled for wider SIMD (a `#[target_feature]`
//! function of the batched engine) compiles the whole body for it.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::expr::{index, print, Printed, Scalar};
use crate::backend::infix::{dest, Dest};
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

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// `dest = result;` for every result of a function of `kind`.
fn assigns(kind: FnKind, n: (usize, usize), results: &[TokenStream]) -> Vec<TokenStream> {
    results
        .iter()
        .enumerate()
        .filter_map(|(k, e)| {
            let to = match dest(kind, n.0, n.1, k) {
                Dest::Vector(name, i) => {
                    let (name, i) = (ident(name), index(i));
                    quote!(#name[#i])
                }
                Dest::Matrix(name, i, j) => {
                    let (name, i, j) = (ident(name), index(i), index(j));
                    quote!(#name[#i][#j])
                }
                Dest::Return | Dest::Check(_) => return None,
            };
            Some(quote!(#to = #e;))
        })
        .collect()
}

/// `dx[k] = x[n + k]` for every coordinate.
fn rate_copies(n: usize) -> Vec<TokenStream> {
    (0..n)
        .map(|k| {
            let (i, j) = (index(k), index(n + k));
            quote!(dx[#i] = x[#j];)
        })
        .collect()
}

fn function(d: &KernelDesc, f: &Function) -> TokenStream {
    let lay = &d.layout;
    let n = lay.n_coord();
    let Printed {
        binds,
        stmts,
        results,
    } = print(lay, &f.block, f.kind.reads(), Scalar::Generic);
    let body = quote!(#(#binds)* #(#stmts)*);
    match f.kind {
        FnKind::Derivatives => {
            let rates = rate_copies(n);
            let acc = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// State derivative `dx = f(t, x, u)`: straight-line code, no heap, no panics.
                #[inline(always)]
                pub fn derivatives<R: Real>(t: R, x: &State<R>, u: &Input<R>, p: &Values<R>, dx: &mut State<R>) {
                    #body
                    #(#rates)*
                    #(#acc)*
                }
            }
        }
        FnKind::Outputs => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// The named outputs ([`OUTPUTS`]) at a state.
                #[inline(always)]
                pub fn outputs<R: Real>(t: R, x: &State<R>, u: &Input<R>, p: &Values<R>, y: &mut Output<R>) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::DerivativesOutputs => {
            let rates = rate_copies(n);
            let acc = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// [`derivatives`] and [`outputs`] in one call, every common subexpression
                /// computed once.
                #[inline(always)]
                pub fn derivatives_outputs<R: Real>(
                    t: R,
                    x: &State<R>,
                    u: &Input<R>,
                    p: &Values<R>,
                    dx: &mut State<R>,
                    y: &mut Output<R>,
                ) {
                    #body
                    #(#rates)*
                    #(#acc)*
                }
            }
        }
        FnKind::StaticResidual => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// Static generalized forces at coordinates `q` (rates and road zero; unilateral
                /// contacts bilateral, travel stops off). Zero at the static equilibrium.
                /// With parameters the statics solve for (`solve`), `q` and `r` go on past the
                /// coordinates: their values and their conditions (see [`LEVELS`]).
                pub fn static_residual<R: Real>(q: &StaticUnknowns<R>, p: &Values<R>, r: &mut StaticUnknowns<R>) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::StaticJacobian => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// Jacobian `∂r/∂q` of [`static_residual`].
                pub fn static_jacobian<R: Real>(q: &StaticUnknowns<R>, p: &Values<R>, j: &mut [[R; N_STATIC]; N_STATIC]) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::MassMatrix => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// The mass matrix `M(q)` of the equations `M·q̈ = Q(q, q̇, u)`.
                pub fn mass_matrix<R: Real>(q: &Coords<R>, p: &Values<R>, mass: &mut [[R; N_COORD]; N_COORD]) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::Energy => {
            let e = &results[0];
            quote! {
                /// Total mechanical energy (J): kinetic, gravitational and elastic (the conservative
                /// part of every law; with every damping coefficient zero it is conserved on a flat road).
                pub fn energy<R: Real>(x: &State<R>, u: &Input<R>, p: &Values<R>) -> R {
                    #body
                    #e
                }
            }
        }
        FnKind::RideDeflections => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// Deflections at `q` of the elements in [`RIDE_ELEMENTS`].
                pub fn ride_deflections<R: Real>(q: &Coords<R>, p: &Values<R>, out: &mut [R; N_RIDE]) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::StopGaps => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// Gaps at `q` of each element in [`RIDE_ELEMENTS`] to its bump stop (the
                /// compression travel less the excursion from the ride position) and to its
                /// rebound stop (the rebound travel plus the excursion); negative in contact.
                pub fn stop_gaps<R: Real>(q: &Coords<R>, p: &Values<R>, out: &mut [R; 2 * N_RIDE]) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::RoadOffsets => {
            let outs = assigns(f.kind, (n, lay.n_static()), &results);
            quote! {
                /// Distance (m) of each road channel's contact behind the front axle's.
                pub fn road_offsets<R: Real>(p: &Values<R>, out: &mut [R; N_ROAD]) {
                    #body
                    #(#outs)*
                }
            }
        }
        FnKind::Contact => quote!(),
    }
}
