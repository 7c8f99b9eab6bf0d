//! Compile every spec shipped in `model-spec/specs` into a kernel module in `OUT_DIR`, with
//! the index `models.rs`: the modules, `MODEL_NAMES`, `MODELS` and `with_model!`.

fn main() {
    let built = vdyn_codegen::Builder::new()
        .spec_dir("../model-spec/specs")
        .dispatch_macro("with_model")
        .compile();
    if let Err(e) = built {
        // The located diagnostics (spec file, line, column), exactly as vdyn-gen prints them;
        // Cargo shows a failed build script's standard error.
        eprint!("{e}");
        std::process::exit(1);
    }
}
