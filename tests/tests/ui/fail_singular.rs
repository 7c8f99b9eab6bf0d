vdyn_macro::model!("specs/singular.toml");

fn main() {}
