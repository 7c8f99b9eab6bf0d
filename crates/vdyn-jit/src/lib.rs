//! Any spec, run at once: its kernel description compiled to machine code by Cranelift into
//! the kernel ABI ([`vdyn_model::ModelAbi`]) while the program runs.
//!
//! [`compile_file`] reads a spec (with every diagnostic of a build: file, line, column),
//! generates its kernel description with `vdyn-codegen` and compiles every entry point of the
//! ABI: the scalar kernels, the lane kernels (one portable lane, and 4 lanes as two `f64x2`
//! halves on x86-64 with AVX2 and FMA) and the parameter programs (derived values, bounds,
//! cache, the statics). The result runs everywhere a compiled-in model runs — the study
//! engine, `simulate`, `bump`, `bench`, the modal checks — and gives the compiled kernels'
//! numbers:
//!
//! - the scalar kernel, bit for bit: the same operations in the same order (the one infix
//!   walk of every backend), products and sums rounded separately, the platform's libm;
//! - the lane kernels, bit for bit with every compiled lane type: fused multiply-adds and
//!   vdyn's own elementary functions (`Lanes<1>`'s, which every lane type reproduces).
//!
//! A compiled model lives as long as the program (its code and tables are never freed), so
//! it is a `&'static ModelAbi` like a compiled-in one.
//!
//! ```no_run
//! let model = vdyn_jit::compile_file("my_vehicle.toml".as_ref())?;
//! let p = vdyn_model::ParamSet::new(model)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod emit;
mod inline;
mod module;
mod params;
mod shims;

use std::path::Path;
use std::time::Instant;

use vdyn_codegen::kernel::KernelDesc;
use vdyn_model::ModelAbi;
pub use vdyn_spec::LoadOptions;

pub use module::JitError;

/// A model compiled while the program runs, with what it cost.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The model.
    pub model: &'static ModelAbi,
    /// Reading and checking the spec and generating its kernel description, s.
    pub generate_s: f64,
    /// Compiling the description to machine code, s.
    pub compile_s: f64,
    /// The spec's warnings, rendered with their locations (empty when there are none).
    pub warnings: String,
}

/// Read, check, generate and compile the spec at `path` (includes and parts resolved as
/// at build time). A spec error is the same located report as at build time.
pub fn compile_file(path: &Path) -> Result<&'static ModelAbi, JitError> {
    compile_file_with(path, &LoadOptions::default()).map(|c| c.model)
}

/// [`compile_file`] with the spec's load options (e.g. a parts library), timed.
pub fn compile_file_with(path: &Path, options: &LoadOptions) -> Result<Compiled, JitError> {
    let t0 = Instant::now();
    let described = vdyn_spec::load_with(path, options)
        .and_then(|spec| vdyn_codegen::describe(&spec))
        .map_err(|r| JitError::Spec(r.to_string()))?;
    let generate_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let model = compile(&described.desc)?;
    let warnings = if described.warnings.diagnostics.is_empty() {
        String::new()
    } else {
        described.warnings.to_string()
    };
    Ok(Compiled {
        model,
        generate_s,
        compile_s: t1.elapsed().as_secs_f64(),
        warnings,
    })
}

/// Compile a kernel description (`vdyn_codegen::describe`) into the kernel ABI.
pub fn compile(desc: &KernelDesc) -> Result<&'static ModelAbi, JitError> {
    module::compile(desc)
}
