// A spec's warnings are compiler warnings (here a wheel mass of 0.04 "kg", probably in t);
// the deliberate type error below makes the fixture fail, so that the warning is recorded.
vdyn_macro::model!("specs/mass_in_tonnes.toml");

fn main() {
    let _ = slip::N_COORD;
    let _: () = 1;
}
