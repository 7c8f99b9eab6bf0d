vdyn_macro::model!("specs/duplicate_name.toml");

fn main() {}
