//! A generated module needs no `#[allow]` from the crate that embeds it, by either route:
//! `model!`, and `include!` of the file `vdyn_codegen::Builder` writes (tests/build.rs). This
//! file denies every warning, clippy's pedantic and nursery groups included (CI runs clippy
//! on it with `-D warnings`).
#![deny(warnings, clippy::all, clippy::pedantic, clippy::nursery)]

vdyn_macro::model!("../../model-spec/specs/quarter_car.toml");
vdyn_macro::model!("../../model-spec/specs/tractor_semitrailer_air.toml");

/// The Builder's quarter car, included as a user's `src/lib.rs` would.
mod built {
    include!(concat!(env!("OUT_DIR"), "/quarter_car.rs"));
}

#[test]
fn embedded_modules_compile_without_allows_and_agree() {
    let p = quarter_car::Params::new();
    let x = p.equilibrium();
    let (u, mut dx) = ([0.0; quarter_car::N_INPUT], [0.0; quarter_car::N_STATE]);
    quarter_car::derivatives(0.0, &x, &u, p.values(), &mut dx);
    assert!(dx.iter().all(|v| v.abs() < 1e-9), "{dx:?}");
    let b = built::Params::new();
    let same = |a: &f64, b: &f64| a.to_bits() == b.to_bits();
    assert!(b.equilibrium().iter().zip(&x).all(|(a, b)| same(a, b)));
    let air = tractor_semitrailer_air::Params::new();
    assert!(air.equilibrium().iter().all(|v| v.is_finite()));
}
