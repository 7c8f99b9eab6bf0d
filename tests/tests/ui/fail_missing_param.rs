vdyn_macro::model!("specs/missing_param.toml");

fn main() {}
