// A spec with an error: the error is reported, and the module is still declared (a
// stand-in with the generated API), so code using it adds no errors of its own.
vdyn_macro::model!("specs/unknown_body.toml");

fn main() {
    let p = mini::Params::new();
    let x = p.equilibrium();
    let mut dx = [0.0; mini::N_STATE];
    mini::derivatives(0.0, &x, &[0.0; mini::N_INPUT], p.values(), &mut dx);
    let _: &[&str] = &mini::COORDINATES;
    let _ = <mini::Kernel as vdyn_model::Model>::NAME;
}
