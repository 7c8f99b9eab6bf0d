//! `Kernel`: the module as a `vdyn_model::Model` and a `vdyn_model::LaneModel`.

use proc_macro2::TokenStream;
use quote::quote;

/// The `Kernel` type and its trait impls, delegating to the module's functions.
pub fn items() -> TokenStream {
    quote! {
        /// This model as data: the kernel ABI table ([`::vdyn_model::abi`]). Its entry points
        /// (scalar, one portable lane, AVX2 and AVX-512 lanes) are compiled once, in the
        /// crate of this module; code that runs models through it is not generic over them.
        pub static ABI: ::vdyn_model::ModelAbi = ::vdyn_model::ModelAbi {
            name: NAME,
            doc: DOC,
            content_hash: CONTENT_HASH,
            ops: OPS_PER_CALL,
            n_coord: N_COORD,
            n_state: N_STATE,
            n_road: N_ROAD,
            n_output: N_OUTPUT,
            n_values: ::vdyn_model::abi::n_values::<Kernel>(),
            coordinates: &COORDINATES,
            coordinate_units: &COORDINATE_UNITS,
            outputs: &OUTPUTS,
            roads: &ROADS,
            wheels: &WHEELS,
            axles: &AXLES,
            stops: &RIDE_ELEMENTS,
            params: &PARAMS,
            programs: &::vdyn_model::abi::ParamFns {
                defaults: abi_defaults,
                refresh: abi_refresh,
            },
            scalar: ::vdyn_model::abi::scalar_fns::<Kernel>(),
            single: ::vdyn_model::abi::single_lane_fns::<Kernel>(),
            avx2: ::vdyn_model::abi::lane_fns::<Kernel>(::vdyn_model::Isa::Avx2),
            avx512: ::vdyn_model::abi::lane_fns::<Kernel>(::vdyn_model::Isa::Avx512),
        };

        /// This model as a [`::vdyn_model::Model`] and a [`::vdyn_model::LaneModel`].
        #[derive(Clone, Copy, Debug, Default)]
        pub struct Kernel;

        impl ::vdyn_model::Model for Kernel {
            const NAME: &'static str = NAME;
            const DOC: &'static str = DOC;
            const CONTENT_HASH: &'static str = CONTENT_HASH;
            const N_COORD: usize = N_COORD;
            const N_STATE: usize = N_STATE;
            const N_ROAD: usize = N_ROAD;
            const N_OUTPUT: usize = N_OUTPUT;
            const OPS: usize = OPS_PER_CALL;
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
                <Kernel as ::vdyn_model::LaneModel>::road_offsets_in(&p.values, out)
            }
            // The scalar bodies are compiled once, in this module's crate (`*_f64`, not
            // `#[inline]`), shared with the ABI's scalar entry points.
            fn derivatives(t: f64, x: &State, u: &Input, p: &Params, dx: &mut State) {
                <Kernel as ::vdyn_model::LaneModel>::derivatives_f64(t, x, u, &p.values, dx)
            }
            fn outputs(t: f64, x: &State, u: &Input, p: &Params, y: &mut Output) {
                <Kernel as ::vdyn_model::LaneModel>::outputs_f64(t, x, u, &p.values, y)
            }
            fn derivatives_outputs(t: f64, x: &State, u: &Input, p: &Params, dx: &mut State, y: &mut Output) {
                <Kernel as ::vdyn_model::LaneModel>::derivatives_outputs_f64(t, x, u, &p.values, dx, y)
            }
            fn mass_matrix(x: &State, p: &Params, out: &mut [f64]) {
                <Kernel as ::vdyn_model::LaneModel>::mass_matrix_in(x, &p.values, out)
            }
            fn energy(x: &State, u: &Input, p: &Params) -> f64 { energy(x, u, &p.values) }
        }

        // SAFETY: `State<R>`, `Input<R>` and `Output<R>` are arrays of `R`, and `Values<R>`
        // is `repr(C)` with every field an `R` (the `LaneModel` contract).
        unsafe impl ::vdyn_model::LaneModel for Kernel {
            type Values<R: Real> = Values<R>;
            type StateOf<R: Real> = State<R>;
            type InputOf<R: Real> = Input<R>;
            type OutputOf<R: Real> = Output<R>;

            fn values(p: &Params) -> &Values { p.values() }
            fn gather<R: Real>(v: &[&Values]) -> Values<R> { Values::gather(v) }
            fn abi() -> &'static ::vdyn_model::ModelAbi { &ABI }
            fn mass_matrix_in(x: &[f64], v: &Values, out: &mut [f64]) {
                let mut q = [0.0; N_COORD];
                for (q, x) in q.iter_mut().zip(x) {
                    *q = *x;
                }
                let mut mm = [[0.0; N_COORD]; N_COORD];
                mass_matrix(&q, v, &mut mm);
                for (d, s) in out.iter_mut().zip(mm.iter().flat_map(|r| r.iter())) {
                    *d = *s;
                }
            }
            fn energy_in(x: &State, u: &Input, v: &Values) -> f64 { energy(x, u, v) }
            fn stop_gaps_in(x: &[f64], v: &Values, out: &mut [f64]) {
                let mut q = [0.0; N_COORD];
                for (q, x) in q.iter_mut().zip(x) {
                    *q = *x;
                }
                let mut gaps = [0.0; 2 * N_RIDE];
                stop_gaps(&q, v, &mut gaps);
                for (d, s) in out.iter_mut().zip(gaps.iter()) {
                    *d = *s;
                }
            }
            fn road_offsets_in(v: &Values, out: &mut [f64]) {
                let mut o = [0.0; N_ROAD];
                road_offsets(v, &mut o);
                for (d, s) in out.iter_mut().zip(o.iter()) {
                    *d = *s;
                }
            }
            fn derivatives_f64(t: f64, x: &State, u: &Input, v: &Values, dx: &mut State) {
                derivatives(t, x, u, v, dx)
            }
            fn outputs_f64(t: f64, x: &State, u: &Input, v: &Values, y: &mut Output) {
                outputs(t, x, u, v, y)
            }
            fn derivatives_outputs_f64(t: f64, x: &State, u: &Input, v: &Values, dx: &mut State, y: &mut Output) {
                derivatives_outputs(t, x, u, v, dx, y)
            }
            #[inline(always)]
            fn derivatives_in<R: Real>(t: R, x: &State<R>, u: &Input<R>, v: &Values<R>, dx: &mut State<R>) {
                derivatives(t, x, u, v, dx)
            }
            #[inline(always)]
            fn derivatives_outputs_in<R: Real>(
                t: R,
                x: &State<R>,
                u: &Input<R>,
                v: &Values<R>,
                dx: &mut State<R>,
                y: &mut Output<R>,
            ) {
                derivatives_outputs(t, x, u, v, dx, y)
            }
        }
    }
}
