//! The kernel ABI (`vdyn_model::ModelAbi`) of every shipped model against its `Model`
//! trait: the same metadata, and parameter sets built through the ABI's parameter programs
//! equal the generated `Params` bit for bit — at the defaults and after changing every
//! settable parameter (accepted or refused alike).

use vdyn_kernels::with_model;
use vdyn_model::abi::value_words;
use vdyn_model::{LaneModel, ParamSet};

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn check<M: LaneModel>() {
    let abi = M::abi();
    assert_eq!(abi.name, M::NAME);
    assert_eq!(abi.content_hash, M::CONTENT_HASH);
    assert_eq!(
        (abi.n_coord, abi.n_state, abi.n_road),
        (M::N_COORD, M::N_STATE, M::N_ROAD)
    );
    assert_eq!(abi.n_output, M::N_OUTPUT);
    assert_eq!(abi.coordinates, M::coordinate_names());
    assert_eq!(abi.outputs, M::output_names());
    assert_eq!(abi.axles, M::axles());
    assert_eq!(abi.params.len(), M::param_info().len());
    let p = M::default_params();
    let mut set = ParamSet::new(abi).unwrap_or_else(|e| panic!("{}: {e}", M::NAME));
    assert_eq!(
        bits(set.values()),
        bits(value_words::<M>(&p)),
        "{}",
        M::NAME
    );
    assert_eq!(bits(set.equilibrium()), bits(M::equilibrium(&p).as_ref()));
    let mut typed = p;
    for info in M::param_info() {
        let value = M::get_param(&typed, info.name).unwrap_or(f64::NAN);
        assert_eq!(set.get(info.name).map(f64::to_bits), Some(value.to_bits()));
        for factor in [1.01, -1.0] {
            let a = M::set_param(&mut typed, info.name, value * factor);
            let b = set.set(info.name, value * factor);
            assert_eq!(a, b, "{}: {} × {factor}", M::NAME, info.name);
            let v = value_words::<M>(&typed);
            assert_eq!(bits(set.values()), bits(v), "{}: {}", M::NAME, info.name);
            assert_eq!(
                bits(set.equilibrium()),
                bits(M::equilibrium(&typed).as_ref())
            );
        }
    }
    assert_eq!(
        set.set("no_such_parameter", 1.0),
        M::set_param(&mut typed, "no_such_parameter", 1.0)
    );
    assert_eq!(
        set.set("g", f64::NAN),
        M::set_param(&mut typed, "g", f64::NAN)
    );
}

#[test]
fn the_abi_of_every_model_is_its_model_trait() {
    for name in vdyn_kernels::MODEL_NAMES {
        with_model!(name, |M| check::<M>());
    }
    assert_eq!(vdyn_kernels::MODELS.len(), vdyn_kernels::MODEL_NAMES.len());
    for (m, n) in vdyn_kernels::MODELS.iter().zip(vdyn_kernels::MODEL_NAMES) {
        assert_eq!(m.name, n);
    }
}

#[test]
fn a_non_finite_road_input_is_an_error_naming_its_channel() {
    use vdyn_model::abi::CallError;
    for m in vdyn_kernels::MODELS {
        let Ok(p) = vdyn_model::ParamSet::new(m) else {
            panic!("{}: defaults", m.name);
        };
        let x = p.equilibrium();
        let (mut dx, mut y) = (vec![0.0; m.n_state], vec![0.0; m.n_output]);
        for (k, bad) in [(0, f64::NAN), (m.n_road, f64::INFINITY)] {
            let mut u = vec![0.0; m.n_input()];
            u[k] = bad;
            let v = p.values();
            let errors = [
                m.derivatives(0.0, x, &u, v, &mut dx).err(),
                m.outputs(0.0, x, &u, v, &mut y).err(),
                m.derivatives_outputs(0.0, x, &u, v, &mut dx, &mut y).err(),
                m.energy(x, &u, v).err(),
            ];
            for e in errors {
                let Some(CallError::InputNotFinite {
                    index,
                    kind,
                    channel,
                    ..
                }) = e
                else {
                    panic!("{}: input {k} = {bad} gave {e:?}", m.name);
                };
                assert_eq!(index, k);
                assert_eq!(kind, if k < m.n_road { "height" } else { "rate" });
                assert_eq!(channel, m.roads[0].name);
            }
        }
    }
}
