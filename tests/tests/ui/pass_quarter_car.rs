// The macro front: a shipped spec becomes a module usable like the build.rs kernels.
vdyn_macro::model!("../../../model-spec/specs/quarter_car.toml");

fn main() {
    let p = quarter_car::Params::new();
    let x = p.equilibrium();
    let mut dx = [0.0; quarter_car::N_STATE];
    quarter_car::derivatives(0.0, &x, &[0.0; quarter_car::N_INPUT], p.values(), &mut dx);
    assert!(dx.iter().all(|v| v.abs() < 1e-9));
    assert_eq!(quarter_car::COORDINATES, ["sprung.z", "wheel.z"]);
}
