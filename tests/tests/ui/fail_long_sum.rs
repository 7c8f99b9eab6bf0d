vdyn_macro::model!("specs/long_sum.toml");

fn main() {}
