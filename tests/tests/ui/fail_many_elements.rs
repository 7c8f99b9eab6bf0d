vdyn_macro::model!("specs/many_elements.toml");

fn main() {}
