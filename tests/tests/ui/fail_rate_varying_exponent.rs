vdyn_macro::model!("specs/rate_varying_exponent.toml");

fn main() {}
