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
