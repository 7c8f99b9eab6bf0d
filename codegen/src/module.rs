//! The emitted kernel module: constants, `Params`, kernel functions and the `Model` impl.

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use vdyn_spec::{ParamValue, Provenance, Spec, Track};

use crate::emit::{float, ident, Emitter, Frame};
use crate::ir::Id;
use crate::program::Program;

/// Operation counts of the emitted functions.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Generalized coordinates.
    pub coordinates: usize,
    /// State components.
    pub states: usize,
    /// Operations of `derivatives` as expression trees (no sharing).
    pub derivatives_tree_ops: f64,
    /// Distinct operations of `derivatives` after CSE, hoisting nothing.
    pub derivatives_dag_ops: usize,
    /// Operations left in `derivatives` per call after CSE and hoisting.
    pub derivatives_kernel_ops: usize,
    /// Operations of `outputs` per call after CSE and hoisting.
    pub outputs_kernel_ops: usize,
    /// Parameter-only operations hoisted into `Params::refresh`.
    pub hoisted_ops: usize,
    /// IR nodes built in all.
    pub graph_nodes: usize,
}

fn usize_lit(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
}

fn provenance(p: Provenance) -> TokenStream {
    match p {
        Provenance::Paper => quote!(::vdyn_model::Provenance::Paper),
        Provenance::Derived => quote!(::vdyn_model::Provenance::Derived),
        Provenance::Typical => quote!(::vdyn_model::Provenance::Typical),
        Provenance::Assumed => quote!(::vdyn_model::Provenance::Assumed),
    }
}

/// Emit the module body (items only; the caller wraps it in `mod name { ... }`).
pub fn emit(spec: &Spec, prog: &Program) -> (TokenStream, Stats) {
    let sys = &prog.sys;
    let g = &sys.graph;
    let n = sys.coords.len();
    let n_road = spec.roads.len();
    let n_out = prog.outputs.len();
    let n_ride = sys.ride.len();
    let param_names: Vec<String> = spec.params.iter().map(|p| p.name.clone()).collect();
    let coord_names: Vec<String> = sys.coords.iter().map(|c| c.name.clone()).collect();
    let road_names: Vec<String> = spec.roads.iter().map(|r| r.name.clone()).collect();
    let mut em = Emitter::new(g, &param_names, &coord_names, &road_names, &sys.hints);

    // derivatives
    let deriv = em.block(&prog.accel, Frame::Kernel);
    let deriv_binds = em.leaf_bindings(&deriv.leaves, Frame::Kernel, n, n_road);
    let deriv_lets = &deriv.lets;
    let vel_copies = (0..n).map(|k| {
        let (i, j) = (usize_lit(k), usize_lit(n + k));
        quote!(dx[#i] = x[#j];)
    });
    let acc_assigns = deriv.outs.iter().enumerate().map(|(k, e)| {
        let j = usize_lit(n + k);
        quote!(dx[#j] = #e;)
    });

    // outputs
    let outs = em.block(&prog.outputs, Frame::Kernel);
    let out_binds = em.leaf_bindings(&outs.leaves, Frame::Kernel, n, n_road);
    let out_lets = &outs.lets;
    let out_assigns = outs.outs.iter().enumerate().map(|(k, e)| {
        let k = usize_lit(k);
        quote!(y[#k] = #e;)
    });

    // statics
    let sres = em.block(&sys.static_residual, Frame::Static);
    let sres_binds = em.leaf_bindings(&sres.leaves, Frame::Static, n, n_road);
    let sres_lets = &sres.lets;
    let sres_assigns = sres.outs.iter().enumerate().map(|(k, e)| {
        let k = usize_lit(k);
        quote!(r[#k] = #e;)
    });
    let sjac = em.block(&prog.static_jacobian, Frame::Static);
    let sjac_binds = em.leaf_bindings(&sjac.leaves, Frame::Static, n, n_road);
    let sjac_lets = &sjac.lets;
    let sjac_assigns = sjac.outs.iter().enumerate().map(|(i, e)| {
        let (k, l) = (usize_lit(i / n), usize_lit(i % n));
        quote!(j[#k][#l] = #e;)
    });
    let mm = em.block(&sys.mass, Frame::Static);
    let mm_binds = em.leaf_bindings(&mm.leaves, Frame::Static, n, n_road);
    let mm_lets = &mm.lets;
    let mm_assigns = mm.outs.iter().enumerate().map(|(i, e)| {
        let (k, l) = (usize_lit(i / n), usize_lit(i % n));
        quote!(mass[#k][#l] = #e;)
    });
    let en = em.block(&[sys.energy], Frame::Kernel);
    let en_binds = em.leaf_bindings(&en.leaves, Frame::Kernel, n, n_road);
    let en_lets = &en.lets;
    let en_out = &en.outs[0];
    let ride_roots: Vec<Id> = sys.ride.iter().map(|(_, d)| *d).collect();
    let ride = em.block(&ride_roots, Frame::Static);
    let ride_binds = em.leaf_bindings(&ride.leaves, Frame::Static, n, n_road);
    let ride_lets = &ride.lets;
    let ride_assigns = ride.outs.iter().enumerate().map(|(k, e)| {
        let k = usize_lit(k);
        quote!(out[#k] = #e;)
    });
    let offsets = em.block(&sys.road_offsets, Frame::Kernel);
    let offset_lets = &offsets.lets;
    let offset_assigns = offsets.outs.iter().enumerate().map(|(k, e)| {
        let k = usize_lit(k);
        quote!(out[#k] = #e;)
    });

    // Contact check at equilibrium: every tire compressed.
    let tire_roots: Vec<Id> = sys.wheels.iter().map(|w| w.deflection).collect();
    let tire_block = em.block(&tire_roots, Frame::Static);
    let tire_binds = em.leaf_bindings(&tire_block.leaves, Frame::Static, n, n_road);
    let tire_lets = &tire_block.lets;
    let tire_conds = tire_block.outs.iter().zip(&sys.wheels).map(|(e, w)| {
        let msg = format!(
            "wheel `{}` does not press on the road at static equilibrium",
            w.name
        );
        quote!(if !(#e > 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
    });

    // Validity: masses, inertias and law arguments within their bounds.
    let bound_roots: Vec<Id> = sys.bounds.iter().map(|b| b.value).collect();
    let positive_block = em.block(&bound_roots, Frame::Params);
    let positive_lets = &positive_block.lets;
    let validity_checks = positive_block.outs.iter().zip(&sys.bounds).map(|(e, b)| {
        let msg = b.message();
        if b.strict {
            quote!(if !(#e > 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
        } else {
            quote!(if !(#e >= 0.0) { return Err(::vdyn_model::ParamError::Invalid(#msg)); })
        }
    });

    // Params::refresh: derived values, then the cache (hoisted work of every block above).
    let hoisted: Vec<Id> = em.cache.clone();
    let cache_block = em.block(&hoisted, Frame::Params);
    let cache_lets = &cache_block.lets;
    let n_cache = hoisted.len();
    let cache_assigns = cache_block.outs.iter().enumerate().map(|(k, e)| {
        let k = usize_lit(k);
        quote!(cache[#k] = #e;)
    });
    let derived_assigns = sys.derived.iter().map(|&(i, id)| {
        let b = em.block(&[id], Frame::Params);
        let lets = &b.lets;
        let e = &b.outs[0];
        let name = ident(&spec.params[i].name);
        quote!({ let p = &*self; #(#lets)* let v = #e; self.#name = v; })
    });
    let derived_assigns: Vec<TokenStream> = derived_assigns.collect();

    // Params struct.
    let param_fields = spec.params.iter().map(|p| {
        let name = ident(&p.name);
        let doc = format!(
            "`{}` [{}] ({}): {}",
            p.name,
            p.unit,
            p.provenance.as_str(),
            p.note
        );
        quote!(#[doc = #doc] #name: f64,)
    });
    let param_inits = spec.params.iter().map(|p| {
        let name = ident(&p.name);
        let v = match p.value {
            ParamValue::Value(v) => float(v),
            ParamValue::Derived(_) => quote!(f64::NAN),
        };
        quote!(#name: #v,)
    });
    let get_arms = spec.params.iter().map(|p| {
        let name = ident(&p.name);
        let s = &p.name;
        quote!(#s => Some(self.#name),)
    });
    let set_arms = spec.params.iter().map(|p| {
        let name = ident(&p.name);
        let s = &p.name;
        match p.value {
            ParamValue::Value(_) => quote!(#s => &mut self.#name,),
            ParamValue::Derived(_) => quote!(#s => return Err(::vdyn_model::ParamError::Derived),),
        }
    });
    let param_infos = spec.params.iter().map(|p| {
        let (name, unit, note) = (&p.name, &p.unit, &p.note);
        let prov = provenance(p.provenance);
        let derived = matches!(p.value, ParamValue::Derived(_));
        quote!(::vdyn_model::ParamInfo { name: #name, unit: #unit, provenance: #prov, note: #note, derived: #derived },)
    });
    let n_param = spec.params.len();

    let names = |v: &[String]| {
        let it = v.iter();
        quote!([#(#it),*])
    };
    let coord_list = names(&coord_names);
    let unit_names: Vec<String> = sys.coords.iter().map(|c| c.unit.to_string()).collect();
    let coord_units = names(&unit_names);
    let out_names: Vec<String> = sys.outputs.iter().map(|o| o.name.clone()).collect();
    let out_units: Vec<String> = sys.outputs.iter().map(|o| o.unit.clone()).collect();
    let out_list = names(&out_names);
    let unit_list = names(&out_units);
    let ride_names: Vec<String> = sys.ride.iter().map(|(n, _)| n.clone()).collect();
    let ride_list = names(&ride_names);
    let axle_list = names(&sys.axles);
    let n_axle = sys.axles.len();
    let roads = spec.roads.iter().map(|r| {
        let name = &r.name;
        let track = match r.track {
            Track::Left => quote!(::vdyn_model::Track::Left),
            Track::Right => quote!(::vdyn_model::Track::Right),
        };
        quote!(::vdyn_model::RoadChannel { name: #name, track: #track },)
    });
    let n_wheel = sys.wheels.len();
    let wheels = sys.wheels.iter().map(|w| {
        let (name, axle, road, out) = (
            &w.name,
            &w.axle,
            usize_lit(w.road),
            usize_lit(w.force_output),
        );
        quote!(::vdyn_model::Wheel { name: #name, axle: #axle, road: #road, force_output: #out },)
    });
    let model_name = &spec.name;
    let (n_lit, ns_lit, nr_lit, ni_lit, no_lit) = (
        usize_lit(n),
        usize_lit(2 * n),
        usize_lit(n_road),
        usize_lit(2 * n_road),
        usize_lit(n_out),
    );
    let (nride_lit, ncache_lit, nparam_lit, nwheel_lit, naxle_lit) = (
        usize_lit(n_ride),
        usize_lit(n_cache),
        usize_lit(n_param),
        usize_lit(n_wheel),
        usize_lit(n_axle),
    );
    let stats = Stats {
        coordinates: n,
        states: 2 * n,
        derivatives_tree_ops: crate::emit::tree_ops(g, &prog.accel),
        derivatives_dag_ops: crate::emit::dag_ops(g, &prog.accel),
        derivatives_kernel_ops: deriv.ops,
        outputs_kernel_ops: outs.ops,
        hoisted_ops: cache_block.ops,
        graph_nodes: g.len(),
    };
    let ops_lit = usize_lit(stats.derivatives_kernel_ops);
    let stats_doc = format!(
        "Operations per `derivatives` call: {} as expression trees, {} after CSE, {} after hoisting {} parameter-only operations into `Params::refresh`.",
        stats.derivatives_tree_ops, stats.derivatives_dag_ops, stats.derivatives_kernel_ops, stats.hoisted_ops
    );

    let tokens = quote! {
        use ::vdyn_model::math as m;

        /// Model name.
        pub const NAME: &str = #model_name;
        /// Number of generalized coordinates.
        pub const N_COORD: usize = #n_lit;
        /// Number of state components `[q, q̇]`.
        pub const N_STATE: usize = #ns_lit;
        /// Number of road channels.
        pub const N_ROAD: usize = #nr_lit;
        /// Number of inputs `[heights, rates]`.
        pub const N_INPUT: usize = #ni_lit;
        /// Number of named outputs.
        pub const N_OUTPUT: usize = #no_lit;
        /// Number of parameters.
        pub const N_PARAM: usize = #nparam_lit;
        /// Number of elements measured from the static ride position.
        pub const N_RIDE: usize = #nride_lit;
        /// Number of wheels.
        pub const N_WHEEL: usize = #nwheel_lit;
        /// Number of axles.
        pub const N_AXLE: usize = #naxle_lit;
        const N_CACHE: usize = #ncache_lit;
        #[doc = #stats_doc]
        pub const OPS_PER_CALL: usize = #ops_lit;

        /// Names of the generalized coordinates.
        pub const COORDINATES: [&str; N_COORD] = #coord_list;
        /// Units of the generalized coordinates: `m` or `rad`.
        pub const COORDINATE_UNITS: [&str; N_COORD] = #coord_units;
        /// Names of the outputs.
        pub const OUTPUTS: [&str; N_OUTPUT] = #out_list;
        /// Units of the outputs.
        pub const OUTPUT_UNITS: [&str; N_OUTPUT] = #unit_list;
        /// Elements whose law is measured from the static ride position.
        pub const RIDE_ELEMENTS: [&str; N_RIDE] = #ride_list;
        /// Axle names, in spec order.
        pub const AXLES: [&str; N_AXLE] = #axle_list;
        /// Road channels.
        pub const ROADS: [::vdyn_model::RoadChannel; N_ROAD] = [#(#roads)*];
        /// Wheels.
        pub const WHEELS: [::vdyn_model::Wheel; N_WHEEL] = [#(#wheels)*];
        /// Parameter documentation, in spec order.
        pub const PARAMS: [::vdyn_model::ParamInfo; N_PARAM] = [#(#param_infos)*];

        /// State vector `[q, q̇]`.
        pub type State = [f64; N_STATE];
        /// Input vector `[road heights, road rates]`.
        pub type Input = [f64; N_INPUT];
        /// Output vector.
        pub type Output = [f64; N_OUTPUT];
        /// Generalized coordinates.
        pub type Coords = [f64; N_COORD];

        /// Parameter values, with derived values, hoisted parameter-only work, the static ride
        /// deflections and the static equilibrium kept current by every change.
        #[derive(Clone, Debug)]
        pub struct Params {
            #(#param_fields)*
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

            fn validate(&self) -> Result<(), ::vdyn_model::ParamError> {
                let p = self;
                #(#positive_lets)*
                #(#validity_checks)*
                Ok(())
            }
        }

        fn check_contact(q: &Coords, p: &Params) -> Result<(), ::vdyn_model::ParamError> {
            #(#tire_binds)*
            #(#tire_lets)*
            #(#tire_conds)*
            Ok(())
        }

        /// State derivative `dx = f(t, x, u)`: straight-line code, no heap, no panics.
        #[inline]
        pub fn derivatives(t: f64, x: &State, u: &Input, p: &Params, dx: &mut State) {
            #(#deriv_binds)*
            #(#deriv_lets)*
            #(#vel_copies)*
            #(#acc_assigns)*
        }

        /// The named outputs ([`OUTPUTS`]) at a state.
        #[inline]
        pub fn outputs(t: f64, x: &State, u: &Input, p: &Params, y: &mut Output) {
            #(#out_binds)*
            #(#out_lets)*
            #(#out_assigns)*
        }

        /// Static generalized forces at coordinates `q` (rates and road zero; unilateral
        /// contacts bilateral, travel stops off). Zero at the static equilibrium.
        pub fn static_residual(q: &Coords, p: &Params, r: &mut Coords) {
            #(#sres_binds)*
            #(#sres_lets)*
            #(#sres_assigns)*
        }

        /// Jacobian `∂r/∂q` of [`static_residual`].
        pub fn static_jacobian(q: &Coords, p: &Params, j: &mut [[f64; N_COORD]; N_COORD]) {
            #(#sjac_binds)*
            #(#sjac_lets)*
            #(#sjac_assigns)*
        }

        /// The mass matrix `M(q)` of the equations `M·q̈ = Q(q, q̇, u)`.
        pub fn mass_matrix(q: &Coords, p: &Params, mass: &mut [[f64; N_COORD]; N_COORD]) {
            #(#mm_binds)*
            #(#mm_lets)*
            #(#mm_assigns)*
        }

        /// Total mechanical energy (J): kinetic, gravitational and elastic (the conservative
        /// part of every law; with every damping coefficient zero it is conserved on a flat road).
        pub fn energy(x: &State, u: &Input, p: &Params) -> f64 {
            #(#en_binds)*
            #(#en_lets)*
            #en_out
        }

        /// Deflections at `q` of the elements in [`RIDE_ELEMENTS`].
        pub fn ride_deflections(q: &Coords, p: &Params, out: &mut [f64; N_RIDE]) {
            #(#ride_binds)*
            #(#ride_lets)*
            #(#ride_assigns)*
        }

        /// Distance (m) of each road channel's contact behind the front axle's.
        pub fn road_offsets(p: &Params, out: &mut [f64; N_ROAD]) {
            #(#offset_lets)*
            #(#offset_assigns)*
        }

        /// This model as a [`::vdyn_model::Model`].
        #[derive(Clone, Copy, Debug, Default)]
        pub struct Kernel;

        impl ::vdyn_model::Model for Kernel {
            const NAME: &'static str = NAME;
            const N_COORD: usize = N_COORD;
            const N_STATE: usize = N_STATE;
            const N_ROAD: usize = N_ROAD;
            const N_OUTPUT: usize = N_OUTPUT;
            type State = State;
            type Input = Input;
            type Output = Output;
            type Params = Params;

            fn coordinate_names() -> &'static [&'static str] { &COORDINATES }
            fn coordinate_units() -> &'static [&'static str] { &COORDINATE_UNITS }
            fn output_names() -> &'static [&'static str] { &OUTPUTS }
            fn road_channels() -> &'static [::vdyn_model::RoadChannel] { &ROADS }
            fn wheels() -> &'static [::vdyn_model::Wheel] { &WHEELS }
            fn axles() -> &'static [&'static str] { &AXLES }
            fn param_info() -> &'static [::vdyn_model::ParamInfo] { &PARAMS }
            fn default_params() -> Params { Params::new() }
            fn get_param(p: &Params, name: &str) -> Option<f64> { p.get(name) }
            fn set_param(p: &mut Params, name: &str, value: f64) -> Result<(), ::vdyn_model::ParamError> { p.set(name, value) }
            fn equilibrium(p: &Params) -> State { p.equilibrium() }
            fn road_offsets(p: &Params, out: &mut [f64]) {
                let mut o = [0.0; N_ROAD];
                road_offsets(p, &mut o);
                for (d, s) in out.iter_mut().zip(o.iter()) {
                    *d = *s;
                }
            }
            #[inline]
            fn derivatives(t: f64, x: &State, u: &Input, p: &Params, dx: &mut State) { derivatives(t, x, u, p, dx) }
            #[inline]
            fn outputs(t: f64, x: &State, u: &Input, p: &Params, y: &mut Output) { outputs(t, x, u, p, y) }
            fn mass_matrix(x: &State, p: &Params, out: &mut [f64]) {
                let mut q = [0.0; N_COORD];
                q.copy_from_slice(&x[..N_COORD]);
                let mut mm = [[0.0; N_COORD]; N_COORD];
                mass_matrix(&q, p, &mut mm);
                for (d, s) in out.iter_mut().zip(mm.iter().flat_map(|r| r.iter())) {
                    *d = *s;
                }
            }
            fn energy(x: &State, u: &Input, p: &Params) -> f64 { energy(x, u, p) }
        }
    };
    (tokens, stats)
}
