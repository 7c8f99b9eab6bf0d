vdyn_macro::model!("specs/huge_rate.toml");

fn main() {}
