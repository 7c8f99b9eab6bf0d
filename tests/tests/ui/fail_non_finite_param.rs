vdyn_macro::model!("specs/non_finite_param.toml");

fn main() {}
