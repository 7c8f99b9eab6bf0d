vdyn_macro::model!("specs/include_dev_zero.toml");

fn main() {}
