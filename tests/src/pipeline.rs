//! Runs a spec through the generator's stages up to the build-time checks and states what
//! every spec input must end in: a model that passed the checks, or located diagnostics.
//! With the JIT stage, a checked model is also compiled by `vdyn-jit`, starts from its
//! defaults and takes ten RK4 steps.

use std::path::Path;

use vdyn_spec::{Diagnostic, Report, SourceMap};

/// How a spec ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Loaded, assembled, lowered and checked.
    Generated,
    /// Rejected by a stage with these (located) diagnostics.
    Rejected {
        /// `spec`, `assemble` or `check`.
        stage: &'static str,
        /// The first diagnostic's message.
        first: String,
    },
}

/// Loads the spec file at `path` and runs `assemble → program::lower → check`.
///
/// `Err` when the outcome breaks the contract: a diagnostic without a location in a file of
/// the report, or no diagnostic at all.
pub fn run(path: &Path, jit: bool) -> Result<Outcome, String> {
    stages(vdyn_spec::load(path), jit)
}

/// [`run`] on a spec given as text (named `display`, includes relative to `base_dir`).
pub fn run_text(display: &str, text: &str, base_dir: &Path, jit: bool) -> Result<Outcome, String> {
    stages(vdyn_spec::load_str(display, text, Some(base_dir)), jit)
}

fn stages(loaded: Result<vdyn_spec::Spec, Report>, jit: bool) -> Result<Outcome, String> {
    let spec = match loaded {
        Ok(spec) => spec,
        Err(report) => return rejected("spec", &report),
    };
    let sys = match vdyn_codegen::assemble::assemble(&spec) {
        Ok(sys) => sys,
        Err(d) => return rejected("assemble", &Report::new(spec.sources.clone(), d)),
    };
    let prog = vdyn_codegen::program::lower(sys);
    match vdyn_codegen::check::check(&spec, &prog) {
        Ok(_) if jit => {
            jit_steps(&vdyn_codegen::kernel::describe(&spec, &prog))?;
            Ok(Outcome::Generated)
        }
        Ok(_) => Ok(Outcome::Generated),
        Err(d) => rejected("check", &Report::new(spec.sources.clone(), d)),
    }
}

/// Compile a checked model with the JIT, start from its defaults (the build-time check
/// found their statics) and take ten RK4 steps of 1 ms on a flat road.
fn jit_steps(desc: &vdyn_codegen::kernel::KernelDesc) -> Result<(), String> {
    let model =
        vdyn_jit::compile(desc).map_err(|e| format!("the JIT refused a checked model: {e}"))?;
    let p = vdyn_model::ParamSet::new(model)
        .map_err(|e| format!("a checked model's defaults fail in the JIT: {e}"))?;
    let u = vec![0.0; model.n_input()];
    let mut x = p.equilibrium().to_vec();
    let mut rk = vdyn_integrate::Rk4::new();
    let mut sized = true;
    for k in 0..10 {
        rk.step(
            |t, x, dx| sized &= model.derivatives(t, x, &u, p.values(), dx).is_ok(),
            k as f64 * 1e-3,
            &mut x,
            1e-3,
        );
    }
    if sized {
        Ok(())
    } else {
        Err("the JIT model's buffers do not have its sizes".into())
    }
}

fn rejected(stage: &'static str, report: &Report) -> Result<Outcome, String> {
    let rendered = report.to_string();
    let Some(first) = report.diagnostics.first() else {
        return Err(format!("stage `{stage}` failed without a diagnostic"));
    };
    for d in &report.diagnostics {
        if !located(d, &report.sources) {
            return Err(format!(
                "stage `{stage}` gave an unlocated diagnostic:\n{}",
                d.render(&report.sources)
            ));
        }
    }
    if !rendered.contains("--> ") {
        return Err(format!(
            "the report does not render a location:\n{rendered}"
        ));
    }
    Ok(Outcome::Rejected {
        stage,
        first: first.message.clone(),
    })
}

/// True when the diagnostic points into a file of the report, inside its text.
fn located(d: &Diagnostic, sources: &SourceMap) -> bool {
    d.span.is_some_and(|s| {
        sources
            .file(s.file)
            .is_some_and(|f| s.start <= s.end && s.end <= f.text.len().max(s.start))
            && sources
                .file(s.file)
                .is_some_and(|f| s.start <= f.text.len())
    })
}
