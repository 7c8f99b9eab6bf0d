//! The registry `vdyn_codegen::Builder` generates for the shipped specs: every compiled
//! model by name through a `ModelTask`, nothing for an unknown name, the same models as
//! `with_model!` and `MODEL_NAMES`.

use vdyn_kernels::Models;
use vdyn_model::{LaneModel, ModelTask, Registry};

/// The model's name and coordinate count, through generic code.
struct Describe;

impl ModelTask for Describe {
    type Output = (&'static str, usize);
    fn run<M: LaneModel>(self) -> Self::Output {
        (M::NAME, M::N_COORD)
    }
}

/// Code generic over the registry, as a study engine would be.
fn describe_all<R: Registry>() -> Vec<(&'static str, usize)> {
    R::names()
        .iter()
        .filter_map(|n| R::dispatch(n, Describe))
        .collect()
}

#[test]
fn every_compiled_model_runs_by_name() {
    assert_eq!(Models::names(), vdyn_kernels::MODEL_NAMES);
    let all = describe_all::<Models>();
    assert_eq!(all.len(), Models::names().len());
    for (&name, (got, n)) in Models::names().iter().zip(&all) {
        assert_eq!(name, *got);
        let via_macro = vdyn_kernels::with_model!(name, |M| <M as vdyn_model::Model>::N_COORD);
        assert_eq!(via_macro, Some(*n), "{name}");
        assert!(Models::contains(name));
    }
    assert_eq!(Models::dispatch("no_such_model", Describe), None);
    assert!(!Models::contains("no_such_model"));
}
