vdyn_macro::model!("specs/deep_nesting.toml");

fn main() {}
