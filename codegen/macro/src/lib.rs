//! `model!`: compile a vdyn spec into a kernel module at compile time.
//!
//! ```ignore
//! vdyn_macro::model!("specs/quarter_car.toml");   // path relative to this source file
//! let p = quarter_car::Params::new();
//! ```
//! The macro expands to `pub mod <model name> { ... }` (the crate must depend on
//! `vdyn-model`, which the generated code calls for its math and its `Model` trait). A spec
//! error becomes a compile error that names the spec file, line and column, and the module
//! is still declared, as a stand-in with the same API and no bodies
//! (`vdyn_codegen::stub`), so that code using it reports nothing more. A spec's warnings
//! (plausibility of values) become compiler warnings. Every file the spec reads is
//! `include_str!`-ed, so Cargo rebuilds when a spec changes.
//!
//! The generator runs on a thread of its own with a large stack, and a panic in it becomes a
//! compile error too: whatever the spec, rustc itself never crashes.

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
    let text = match vdyn_spec::files::read_spec_file(&path) {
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
    // The module travels back as text: `proc_macro2` tokens are not `Send`, and only this
    // thread may build the compiler's own.
    let result = on_generator_thread(|| {
        vdyn_spec::load_str(&written, &text, Some(&dir))
            .and_then(|spec| vdyn_codegen::generate(&spec))
            .map(|g| (g.module().to_string(), g.sources, g.warnings.to_string()))
            .map_err(|report| {
                let stub = vdyn_spec::declared_model_name(&text)
                    .and_then(|name| vdyn_codegen::stub(&name))
                    .map(|g| g.module().to_string());
                (report, stub)
            })
    });
    match result {
        Err(internal) => {
            let msg = format!("vdyn's generator failed on `{written}` (a bug; please report it with the spec): {internal}");
            syn::Error::new(lit.span(), msg).to_compile_error().into()
        }
        Ok(Ok((module, sources, warnings))) => {
            let module: proc_macro2::TokenStream = match module.parse() {
                Ok(m) => m,
                Err(e) => {
                    let msg = format!("vdyn's generator produced tokens that do not parse (a bug; please report it with the spec): {e}");
                    return syn::Error::new(lit.span(), msg).to_compile_error().into();
                }
            };
            // Every file read (the spec first, then its includes) is `include_str!`-ed so that
            // Cargo rebuilds when any of them changes.
            let files: Vec<PathBuf> = std::iter::once(path.clone())
                // Includes are reported as the loader opened them (already under `dir`).
                .chain(sources.iter().skip(1).map(|p| {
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
            let warnings = warning_tokens(&warnings, lit.span());
            quote!(
                #(#deps)*
                #warnings
                #module
            )
            .into()
        }
        Ok(Err((report, stub))) => {
            // rustc prints its own `error: ` before the message.
            let msg = report.to_string();
            let msg = msg.trim_end();
            let msg = msg.strip_prefix("error: ").unwrap_or(msg);
            let error = syn::Error::new(lit.span(), msg).to_compile_error();
            let stub: proc_macro2::TokenStream =
                stub.and_then(|s| s.parse().ok()).unwrap_or_default();
            quote!(#error #stub).into()
        }
    }
}

/// The spec's warnings as compiler warnings: stable Rust gives a proc-macro no warning of
/// its own, so each is the deprecation note of a constant used right away (the
/// `proc-macro-warning` technique), located at the macro's argument.
fn warning_tokens(rendered: &str, span: proc_macro2::Span) -> proc_macro2::TokenStream {
    let mut out = proc_macro2::TokenStream::new();
    for (i, w) in rendered.split("\nwarning: ").enumerate() {
        let w = w.trim();
        if w.is_empty() {
            continue;
        }
        let text = w.strip_prefix("warning: ").unwrap_or(w);
        let note = format!("vdyn spec: {text}");
        let name = quote::format_ident!("vdyn_spec_warning_{}", i, span = span);
        out.extend(quote::quote_spanned!(span=>
            const _: () = {
                #[deprecated(note = #note)]
                #[allow(non_upper_case_globals)]
                const #name: () = ();
                #name
            };
        ));
    }
    out
}

/// Stack of the generator's thread.
const GENERATOR_STACK_BYTES: usize = 512 << 20;

/// Runs `f` on a thread with a large stack (on this one if no thread can be had); a panic
/// comes back as its message.
///
/// Off the macro's own thread the compiler's token API is not available, so `proc_macro2`
/// is switched to its fallback for the duration (the switch is global; the macro's thread
/// only waits meanwhile) and back afterwards.
fn on_generator_thread<T: Send>(f: impl FnOnce() -> T + Send) -> Result<T, String> {
    let message = |panic: Box<dyn std::any::Any + Send>| {
        panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "it panicked".into())
    };
    // The closure is handed over through a slot, so that it is still here if no thread starts.
    let slot = std::sync::Mutex::new(Some(f));
    let take = || slot.lock().ok().and_then(|mut f| f.take());
    proc_macro2::fallback::force();
    let spawned = std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .name("vdyn-generator".into())
            .stack_size(GENERATOR_STACK_BYTES)
            .spawn_scoped(scope, || take().map(|f| f()));
        worker.map(|handle| handle.join().map_err(message))
    });
    proc_macro2::fallback::unforce();
    match spawned {
        Ok(Ok(Some(value))) => Ok(value),
        Ok(Ok(None)) => Err("the generator's thread found no work".into()),
        Ok(Err(panic)) => Err(panic),
        Err(_) => match take() {
            Some(f) => std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(message),
            None => Err("the generator could not be started".into()),
        },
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
