vdyn_macro::model!("specs/unknown_body.toml");

fn main() {}
