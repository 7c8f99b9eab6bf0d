vdyn_macro::model!("specs/overflow.toml");

fn main() {}
