//! The `build.rs` route of embedding, as a user crate takes it: the quarter car compiled by
//! `vdyn_codegen::Builder` into `OUT_DIR` (included by tests/tests/embed_rust.rs).

fn main() {
    let spec = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../model-spec/specs/quarter_car.toml");
    if let Err(e) = vdyn_codegen::Builder::new().spec(spec).compile() {
        eprint!("{e}");
        std::process::exit(1);
    }
}
