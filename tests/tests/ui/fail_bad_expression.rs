vdyn_macro::model!("specs/bad_expression.toml");

fn main() {}
