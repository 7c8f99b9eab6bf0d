vdyn_macro::model!("specs/road_acceleration.toml");

fn main() {}
