//! `Kernel`: the module as a `vdyn_model::Model`.

use proc_macro2::TokenStream;
use quote::quote;

/// The `Kernel` type and its `Model` impl, delegating to the module's functions.
pub fn items() -> TokenStream {
    quote! {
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
    }
}
