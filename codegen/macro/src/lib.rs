//! `model!`: compile a vdyn spec into a kernel module at compile time.
//!
//! ```ignore
//! vdyn_macro::model!("specs/quarter_car.toml");   // path relative to this source file
//! let p = quarter_car::Params::new();
//! ```
//! The macro expands to `pub mod <model name> { ... }` (the crate must depend on
//! `vdyn-model`, which the generated code calls for its math and its `Model` trait). A spec
//! error becomes a compile error that names the spec file, line and column. Every file the
//! spec reads is `include_str!`-ed, so Cargo rebuilds when a spec changes.

use std::path::{Path, PathBuf};

use proc_macro::TokenStream;
use quote::quote;
use syn::{parse_macro_input, LitStr};

/// Expand a spec file (path relative to the invoking source file) into a kernel module.
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    let lit = parse_macro_input!(input as LitStr);
    let written = lit.value();
    let base = source_dir();
    let path = base.join(&written);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            let msg = format!("cannot read spec `{written}`: {e}");
            return syn::Error::new(lit.span(), msg).to_compile_error().into();
        }
    };
    let dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| base.clone());
    let result = vdyn_spec::load_str(&written, &text, Some(&dir))
        .and_then(|spec| vdyn_codegen::generate(&spec));
    match result {
        Ok(generated) => {
            let module = generated.module();
            // Every file read (the spec first, then its includes) is `include_str!`-ed so that
            // Cargo rebuilds when any of them changes.
            let files: Vec<PathBuf> = std::iter::once(path.clone())
                // Includes are reported as the loader opened them (already under `dir`).
                .chain(generated.sources.iter().skip(1).map(|p| {
                    if p.is_absolute() || p.exists() {
                        p.clone()
                    } else {
                        dir.join(p)
                    }
                }))
                .map(|p| std::fs::canonicalize(&p).unwrap_or(p))
                .collect();
            let deps = files.iter().map(|p| {
                let s = p.display().to_string();
                quote!(
                    const _: &str = include_str!(#s);
                )
            });
            quote!(
                #(#deps)*
                #module
            )
            .into()
        }
        Err(report) => {
            // rustc prints its own `error: ` before the message.
            let msg = report.to_string();
            let msg = msg.trim_end();
            let msg = msg.strip_prefix("error: ").unwrap_or(msg);
            syn::Error::new(lit.span(), msg).to_compile_error().into()
        }
    }
}

/// Directory of the source file that invoked the macro (like `include_str!`), falling back to
/// the crate's manifest directory.
fn source_dir() -> PathBuf {
    let from_span = proc_macro::Span::call_site()
        .local_file()
        .and_then(|f| f.parent().map(Path::to_path_buf));
    from_span
        .or_else(|| std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from))
        .unwrap_or_default()
}
