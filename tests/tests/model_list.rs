//! The index `vdyn_codegen::Builder` generates for the shipped specs: `MODELS` (the kernel
//! ABI tables), `MODEL_NAMES` and `with_model!` list the same models in the same order.

#[test]
fn the_tables_names_and_macro_list_the_same_models() {
    assert_eq!(vdyn_kernels::MODELS.len(), vdyn_kernels::MODEL_NAMES.len());
    for (m, &name) in vdyn_kernels::MODELS.iter().zip(&vdyn_kernels::MODEL_NAMES) {
        assert_eq!(m.name, name);
        let via_macro = vdyn_kernels::with_model!(name, |M| <M as vdyn_model::Model>::N_COORD);
        assert_eq!(via_macro, Some(m.n_coord), "{name}");
    }
    assert_eq!(
        vdyn_kernels::with_model!("no_such_model", |M| <M as vdyn_model::Model>::N_COORD),
        None
    );
}
