//! The module's constants and vector types: sizes, names, units, wheels, parameter docs.

use proc_macro2::TokenStream;
use quote::quote;
use vdyn_spec::{Provenance, Track};

use super::expr::{float, index};
use crate::kernel::KernelDesc;

/// A `vdyn_model::Provenance` path.
pub fn provenance(p: Provenance) -> TokenStream {
    match p {
        Provenance::Paper => quote!(::vdyn_model::Provenance::Paper),
        Provenance::Derived => quote!(::vdyn_model::Provenance::Derived),
        Provenance::Typical => quote!(::vdyn_model::Provenance::Typical),
        Provenance::Assumed => quote!(::vdyn_model::Provenance::Assumed),
    }
}

fn track(t: Track) -> TokenStream {
    match t {
        Track::Left => quote!(::vdyn_model::Track::Left),
        Track::Right => quote!(::vdyn_model::Track::Right),
    }
}

fn str_array<S: AsRef<str>>(v: &[S]) -> TokenStream {
    let it = v.iter().map(|s| s.as_ref());
    quote!([#(#it),*])
}

/// Constants, name tables and the vector types.
pub fn items(d: &KernelDesc) -> TokenStream {
    let lay = &d.layout;
    let st = &d.stats;
    let param_infos = lay.params.iter().map(|p| {
        let (name, unit, note) = (&p.name, &p.unit, &p.note);
        let prov = provenance(p.provenance);
        let derived = !p.settable();
        let range = match p.range {
            Some([lo, hi]) => {
                let (lo, hi) = (float(lo), float(hi));
                quote!(Some([#lo, #hi]))
            }
            None => quote!(None),
        };
        quote!(::vdyn_model::ParamInfo { name: #name, unit: #unit, provenance: #prov, note: #note, derived: #derived, range: #range },)
    });
    let coord_names: Vec<&str> = lay.coords.iter().map(|c| c.name.as_str()).collect();
    let coord_units: Vec<&str> = lay.coords.iter().map(|c| c.unit).collect();
    let out_names: Vec<&str> = lay.outputs.iter().map(|o| o.name.as_str()).collect();
    let out_units: Vec<&str> = lay.outputs.iter().map(|o| o.unit.as_str()).collect();
    let (coord_list, coord_units) = (str_array(&coord_names), str_array(&coord_units));
    let (out_list, unit_list) = (str_array(&out_names), str_array(&out_units));
    let ride_names: Vec<&str> = lay.ride.iter().map(|r| r.element.as_str()).collect();
    let ride_list = str_array(&ride_names);
    let axle_list = str_array(&lay.axles);
    let roads = lay.roads.iter().map(|r| {
        let name = &r.name;
        let track = track(r.track);
        quote!(::vdyn_model::RoadChannel { name: #name, track: #track },)
    });
    let wheels = lay.wheels.iter().map(|w| {
        let (name, axle, road, out) = (&w.name, &w.axle, index(w.road), index(w.force_output));
        quote!(::vdyn_model::Wheel { name: #name, axle: #axle, road: #road, force_output: #out },)
    });
    let model_name = &lay.name;
    let model_doc = &lay.doc;
    let (n_lit, ns_lit, nr_lit, ni_lit, no_lit) = (
        index(lay.n_coord()),
        index(lay.n_state()),
        index(lay.n_road()),
        index(lay.n_input()),
        index(lay.outputs.len()),
    );
    let (nride_lit, ncache_lit, nparam_lit, nwheel_lit, naxle_lit) = (
        index(lay.ride.len()),
        index(lay.cache.len()),
        index(lay.params.len()),
        index(lay.wheels.len()),
        index(lay.axles.len()),
    );
    let nstatic_lit = index(lay.n_static());
    let level_names: Vec<&str> = lay
        .levels
        .iter()
        .map(|l| lay.params[l.param].name.as_str())
        .collect();
    let level_list = str_array(&level_names);
    let content_hash = crate::kernel::identity::content_hash(d);
    let ops_lit = index(st.derivatives_kernel_ops);
    let fused_lit = index(st.fused_kernel_ops);
    let stats_doc = format!(
        "Operations per `derivatives` call: {} as expression trees, {} after CSE, {} after hoisting {} fixed (parameter- or ride-only) operations into the cache.",
        st.derivatives_tree_ops, st.derivatives_dag_ops, st.derivatives_kernel_ops, st.hoisted_ops
    );
    quote! {
        use ::vdyn_model::Real;

        /// Model name.
        pub const NAME: &str = #model_name;
        /// What the model is and assumes (the spec's `model.doc`).
        pub const DOC: &str = #model_doc;
        /// The model's identity by content: a hash of its kernel description and its
        /// parameter defaults (a study never reuses a result of another hash).
        pub const CONTENT_HASH: &str = #content_hash;
        /// Number of generalized coordinates.
        pub const N_COORD: usize = #n_lit;
        /// Number of static unknowns: the coordinates, then the parameters the statics
        /// solve for ([`LEVELS`]).
        pub const N_STATIC: usize = #nstatic_lit;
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
        /// Number of cache slots (hoisted fixed work: parameters and ride deflections).
        pub const N_CACHE: usize = #ncache_lit;
        #[doc = #stats_doc]
        pub const OPS_PER_CALL: usize = #ops_lit;
        /// Operations per fused `derivatives_outputs` call.
        pub const FUSED_OPS_PER_CALL: usize = #fused_lit;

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
        /// Parameters the statics solve for with the coordinates (the spec's `solve`): their
        /// names, unknowns `N_COORD..N_STATIC` of the static residual.
        pub const LEVELS: [&str; N_STATIC - N_COORD] = #level_list;
        /// Parameter documentation, in spec order.
        pub const PARAMS: [::vdyn_model::ParamInfo; N_PARAM] = [#(#param_infos)*];

        /// State vector `[q, q̇]`, scalar or in lanes.
        pub type State<R = f64> = [R; N_STATE];
        /// Input vector `[road heights, road rates]`.
        pub type Input<R = f64> = [R; N_INPUT];
        /// Output vector.
        pub type Output<R = f64> = [R; N_OUTPUT];
        /// Generalized coordinates.
        pub type Coords<R = f64> = [R; N_COORD];
        /// The static unknowns: the coordinates, then the values of [`LEVELS`].
        pub type StaticUnknowns<R = f64> = [R; N_STATIC];
    }
}
