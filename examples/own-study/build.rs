//! Compile this crate's own specs (every `*.toml` in `specs/`; `specs/parts/` is included by
//! them) into kernels and their ABI tables `MODELS`, exactly as `vdyn-kernels` does for the
//! shipped ones.

fn main() {
    if let Err(e) = vdyn_codegen::Builder::new().spec_dir("specs").compile() {
        eprint!("{e}");
        std::process::exit(1);
    }
}
