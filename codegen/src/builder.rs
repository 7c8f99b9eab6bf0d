//! The `build.rs` front, prost-build style: compile spec files into `OUT_DIR`, one module
//! file each, and an index that declares the modules and lists their kernel ABI tables.
//!
//! ```no_run
//! // build.rs, in `fn main`:
//! let built = vdyn_codegen::Builder::new()
//!     .spec_dir("specs")                 // every *.toml directly in specs/
//!     .dispatch_macro("with_model")      // optional: `with_model!(name, |M| ...)`
//!     .compile();
//! if let Err(e) = built {
//!     eprint!("{e}"); // the located diagnostics, as vdyn-gen prints them
//!     std::process::exit(1);
//! }
//! // src/lib.rs
//! // include!(concat!(env!("OUT_DIR"), "/models.rs"));
//! // ... then `crate::quarter_car::Kernel`, `crate::MODEL_NAMES`, `crate::MODELS`.
//! ```
//! The index ([`Builder::index_file`], default `models.rs`) holds one `pub mod <model>` per
//! spec, `MODEL_NAMES`, `MODELS` (every model's kernel ABI table: what runs models by value,
//! e.g. `vdyn_study::Catalog::new(MODELS)`), and, when asked for, a `#[macro_export]`
//! dispatch macro for code generic over the `Model` traits (the index must then be included
//! at the crate root). Each spec and every file it includes is
//! reported with `cargo:rerun-if-changed`, each warning of a spec with `cargo:warning=`.
//! A spec may include files in its own directory or below;
//! [`Builder::allow_includes_outside_spec_dir`] lifts that. A [`BuildError`] displays (and
//! debug-prints, so `.unwrap()` and `main() -> Result` show the same) every spec's located
//! diagnostics exactly as `vdyn-gen` prints them. Every file is written atomically.

use std::fmt;
use std::path::{Path, PathBuf};

use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use vdyn_spec::LoadOptions;

use crate::{generate, Generated};

/// Compiles a set of spec files.
pub struct Builder {
    specs: Vec<PathBuf>,
    dirs: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    load: LoadOptions,
    index_file: String,
    dispatch_macro: Option<String>,
}

impl Default for Builder {
    fn default() -> Self {
        Builder {
            specs: Vec::new(),
            dirs: Vec::new(),
            out_dir: None,
            load: LoadOptions::default(),
            index_file: "models.rs".into(),
            dispatch_macro: None,
        }
    }
}

/// Why a build failed: every spec's report, rendered as `vdyn-gen` renders it.
pub struct BuildError(pub String);

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// The same text as [`fmt::Display`], not an escaped string: `unwrap()` on a failed build
/// shows the located diagnostics.
impl fmt::Debug for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BuildError {}

impl Builder {
    /// A builder with no specs.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a spec file.
    pub fn spec(mut self, path: impl AsRef<Path>) -> Self {
        self.specs.push(path.as_ref().to_path_buf());
        self
    }

    /// Add every `*.toml` directly in a directory (sorted by name; listed by
    /// [`Builder::compile`], which reports a directory it cannot read).
    pub fn spec_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.dirs.push(dir.as_ref().to_path_buf());
        self
    }

    /// Let specs include files outside their own directory tree (refused by default, so that
    /// a spec cannot make the build read arbitrary files).
    pub fn allow_includes_outside_spec_dir(mut self) -> Self {
        self.load.includes_outside_spec_dir = true;
        self
    }

    /// Where to write (default: `$OUT_DIR`).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// The index's file name in the output directory (default `models.rs`).
    pub fn index_file(mut self, name: impl Into<String>) -> Self {
        self.index_file = name.into();
        self
    }

    /// Also declare `#[macro_export] macro_rules! <name>`: `name!(model, |M| body)` runs
    /// `body` with `M` the model's `Kernel` type, giving `Some(body)` or `None` for an unknown
    /// name. Its paths start at `$crate`, so the index must be included at the crate root.
    pub fn dispatch_macro(mut self, name: impl Into<String>) -> Self {
        self.dispatch_macro = Some(name.into());
        self
    }

    /// The spec files: those added one by one, then each directory's `*.toml`.
    fn spec_files(&self) -> Result<Vec<PathBuf>, String> {
        let mut all = self.specs.clone();
        for dir in &self.dirs {
            println!("cargo:rerun-if-changed={}", dir.display());
            let entries = std::fs::read_dir(dir)
                .map_err(|e| format!("cannot list spec directory {}: {e}\n", dir.display()))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect();
            found.sort();
            all.extend(found);
        }
        Ok(all)
    }

    /// Generate every spec; write `<name>.rs` per model and the index. Returns the models.
    pub fn compile(self) -> Result<Vec<Generated>, BuildError> {
        let out = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| BuildError("OUT_DIR is not set (not in a build script?)".into()))?,
        };
        let specs = self.spec_files().map_err(BuildError)?;
        let mut done: Vec<(PathBuf, Generated)> = Vec::new();
        let mut errors = String::new();
        for spec in &specs {
            println!("cargo:rerun-if-changed={}", spec.display());
            match vdyn_spec::load_with(spec, &self.load).and_then(|s| generate(&s)) {
                Ok(g) => {
                    for s in &g.sources {
                        println!("cargo:rerun-if-changed={}", s.display());
                    }
                    for line in g.warnings.to_string().lines() {
                        println!("cargo:warning={line}");
                    }
                    if let Some((first, _)) = done.iter().find(|(_, d)| d.name == g.name) {
                        errors.push_str(&format!(
                            "error: specs {} and {} both define model `{}`\n",
                            first.display(),
                            spec.display(),
                            g.name
                        ));
                        continue;
                    }
                    let path = out.join(format!("{}.rs", g.name));
                    if let Err(e) = crate::export::atomic::write(&path, g.items_source().as_bytes())
                    {
                        errors.push_str(&format!("cannot write {}: {e}\n", path.display()));
                    }
                    done.push((spec.clone(), g));
                }
                Err(report) => errors.push_str(&report.to_string()),
            }
        }
        if errors.is_empty() {
            let include_dir = self.out_dir.as_deref();
            let index = self.index(&done, include_dir);
            let path = out.join(&self.index_file);
            if let Err(e) = crate::export::atomic::write(&path, index.as_bytes()) {
                errors.push_str(&format!("cannot write {}: {e}\n", path.display()));
            }
        }
        if errors.is_empty() {
            Ok(done.into_iter().map(|(_, g)| g).collect())
        } else {
            Err(BuildError(errors))
        }
    }

    /// The index: module declarations, names, the ABI tables and the dispatch macro.
    /// `include_dir` is the explicit output directory (modules are included from
    /// `$OUT_DIR` otherwise).
    fn index(&self, models: &[(PathBuf, Generated)], include_dir: Option<&Path>) -> String {
        let modules = models.iter().map(|(spec, g)| {
            let file = format!("{}.rs", g.name);
            let include = match include_dir {
                Some(dir) => {
                    let p = dir.join(&file).display().to_string();
                    quote!(include!(#p);)
                }
                None => {
                    let rel = format!("/{file}");
                    quote!(include!(concat!(env!("OUT_DIR"), #rel));)
                }
            };
            let shown = spec
                .file_name()
                .map_or_else(|| spec.display().to_string(), |f| f.to_string_lossy().into());
            let s = &g.stats;
            let doc = format!(
                "{}\n\nGenerated from `{shown}`: {} coordinates, {} states; {} operations per `derivatives` call ({} as expression trees, {} after CSE).",
                g.doc,
                s.coordinates,
                s.states,
                s.derivatives_kernel_ops,
                s.derivatives_tree_ops,
                s.derivatives_dag_ops
            );
            crate::module_tokens(&g.name, &doc, include)
        });
        let names: Vec<&str> = models.iter().map(|(_, g)| g.name.as_str()).collect();
        let count = proc_macro2::Literal::usize_unsuffixed(names.len());
        let abis = names.iter().map(|n| {
            let m = crate::backend::rust::ident(n);
            quote!(&#m::ABI)
        });
        let mut items = quote! {
            /// Names of every compiled-in model, in the order the specs were compiled.
            pub const MODEL_NAMES: [&str; #count] = [#(#names),*];

            /// Every compiled-in model as data (the kernel ABI), in the order of
            /// [`MODEL_NAMES`]: what code that runs models by value takes.
            pub static MODELS: [&::vdyn_model::ModelAbi; #count] = [#(#abis),*];
        };
        if let Some(mac) = &self.dispatch_macro {
            items.extend(dispatch_macro(mac, &names));
        }
        let file: TokenStream = modules.chain([items]).collect();
        let header = "// Generated by vdyn-codegen's Builder from the specs listed in each module's documentation. Do not edit.\n\n";
        match syn::parse2::<syn::File>(file) {
            Ok(f) => format!("{header}{}", prettyplease::unparse(&f)),
            Err(e) => unreachable!("the index always parses: {e}"),
        }
    }
}

/// `macro_rules! <name>`: a run-time model name to generic code.
fn dispatch_macro(name: &str, models: &[&str]) -> TokenStream {
    let mac = format_ident!("{}", name);
    let arms = models.iter().map(|n| {
        let m = crate::backend::rust::ident(n);
        quote!(#n => { type $M = $crate::#m::Kernel; ::core::option::Option::Some($body) })
    });
    let doc = format!(
        "Run generic code on the model named at run time: `{name}!(name, |M| f::<M>())` gives `Some(result)`, or `None` for an unknown name."
    );
    quote! {
        #[doc = #doc]
        #[macro_export]
        macro_rules! #mac {
            ($name:expr, |$M:ident| $body:expr) => {
                match $name {
                    #(#arms)*
                    _ => ::core::option::Option::None,
                }
            };
        }
    }
}
