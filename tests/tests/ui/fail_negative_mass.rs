vdyn_macro::model!("specs/negative_mass.toml");

fn main() {}
