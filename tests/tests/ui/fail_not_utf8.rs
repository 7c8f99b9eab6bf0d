vdyn_macro::model!("specs/not_utf8.toml");

fn main() {}
