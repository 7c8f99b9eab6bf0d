vdyn_macro::model!("specs/negative_rate.toml");

fn main() {}
