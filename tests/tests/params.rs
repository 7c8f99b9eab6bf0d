//! Changing parameters at run time: derived values and the statics follow, and a change that
//! makes no physical sense is refused with the old values kept.

use vdyn_kernels::{tractor_semitrailer_air as air, tractor_semitrailer_leaf as leaf};
use vdyn_model::ParamError;

#[test]
fn negative_damping_is_refused_and_the_old_values_kept() {
    let mut p = leaf::Params::new();
    let before = p.get("c_tire_dual").unwrap();
    let err = p.set("c_tyre", -5.0).unwrap_err();
    assert_eq!(
        err,
        ParamError::Invalid("argument `c` of element `tire_1L` must be non-negative")
    );
    assert_eq!(p.get("c_tyre"), leaf::Params::new().get("c_tyre"));
    assert_eq!(p.get("c_tire_dual"), Some(before));
}

#[test]
fn derived_values_and_statics_follow_a_change() {
    let mut p = air::Params::new();
    let c_ez = p.get("C_ez").unwrap();
    let eq = p.equilibrium();
    let p0 = p.get("p0").unwrap();
    p.set("p0", 1.1 * p0).unwrap();
    // Eq. 16: C_ez is proportional to p0.
    assert!((p.get("C_ez").unwrap() / c_ez - 1.1).abs() < 1e-12);
    assert_ne!(p.equilibrium(), eq);
    let mut dx = [0.0; air::N_STATE];
    air::derivatives(
        0.0,
        &p.equilibrium(),
        &[0.0; air::N_INPUT],
        p.values(),
        &mut dx,
    );
    assert!(
        dx.iter().all(|v| v.abs() < 1e-8),
        "not at rest after the change"
    );
}

#[test]
fn unknown_derived_and_non_finite_are_refused() {
    let mut p = leaf::Params::new();
    assert_eq!(p.set("no_such_parameter", 1.0), Err(ParamError::Unknown));
    assert_eq!(p.set("b1", 1.0), Err(ParamError::Derived));
    assert_eq!(p.set("m1", f64::NAN), Err(ParamError::NotFinite));
    assert_eq!(
        p.set("m1", -1.0),
        Err(ParamError::Invalid(
            "mass of body `tractor` must be at least 1 g (0.001 kg)"
        ))
    );
    // Positive but below any vehicle part: refused the same way.
    assert_eq!(
        p.set("m1", 1e-300),
        Err(ParamError::Invalid(
            "mass of body `tractor` must be at least 1 g (0.001 kg)"
        ))
    );
    assert_eq!(p.get("m1"), leaf::Params::new().get("m1"));
}

#[test]
fn a_levelling_setting_outside_its_range_is_refused_by_every_backend() {
    // `p0` far below the load's pressure: the statics would set the levelling valve
    // beyond the springs' stroke (`air_level`'s range). Rust, the JIT and C refuse it alike
    // (C: tests/tests/embed_c.rs checks every check's message).
    let mut p = air::Params::new();
    let before = p.get("air_level");
    let got = p.set("p0", 2.0e5);
    let Err(ParamError::Invalid(why)) = got else {
        panic!("p0 = 2e5 Pa accepted: air_level = {:?}", p.get("air_level"));
    };
    assert!(
        why.starts_with("the statics solve `air_level` outside its range [-0.16, 0.16] m"),
        "{why}"
    );
    assert_eq!(p.get("air_level"), before, "the old values are kept");
    let jit = vdyn_jit::compile_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../model-spec/specs/tractor_semitrailer_air.toml"),
    )
    .unwrap();
    let mut q = vdyn_model::ParamSet::new(jit).unwrap();
    assert_eq!(q.set("p0", 2.0e5), Err(ParamError::Invalid(why)));
    // A pressure that carries the load levels within the range.
    assert!(p.set("p0", 8.5e5).is_ok());
}

#[test]
fn an_orifice_exponent_beyond_the_power_laws_bound_is_refused() {
    // `beta = 1e6`: |w'|^beta overflows at 1.001 m/s and the run diverges; refused when set,
    // with the old value kept. The bound is `vdyn_spec::laws::MAX_LAW_EXPONENT`.
    let mut p = air::Params::new();
    let beta = p.get("beta").unwrap();
    for bad in [1e6, vdyn_spec::laws::MAX_LAW_EXPONENT * 1.01] {
        let Err(ParamError::Invalid(why)) = p.set("beta", bad) else {
            panic!("beta = {bad} was accepted")
        };
        assert!(
            why.starts_with("argument `beta` of element `air_")
                && why.ends_with("must be at most 4"),
            "{why}"
        );
        assert_eq!(p.get("beta"), Some(beta));
    }
    assert_eq!(
        p.set("beta", 0.0),
        Err(ParamError::Invalid(
            "argument `beta` of element `air_4L` must be positive"
        ))
    );
    // The bound itself is a valid exponent.
    p.set("beta", vdyn_spec::laws::MAX_LAW_EXPONENT).unwrap();
}
