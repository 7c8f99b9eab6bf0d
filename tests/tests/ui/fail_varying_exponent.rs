vdyn_macro::model!("specs/varying_exponent.toml");

fn main() {}
