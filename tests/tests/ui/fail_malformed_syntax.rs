vdyn_macro::model!("specs/malformed_syntax.toml");

fn main() {}
