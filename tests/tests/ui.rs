//! The `model!` proc-macro: a valid spec compiles into a usable module; each kind of bad spec
//! fails to compile with an error naming the spec file, line and column (snapshots in
//! `tests/ui/*.stderr`; regenerate with `TRYBUILD=overwrite`).

#[test]
fn model_macro() {
    let t = trybuild::TestCases::new();
    t.pass("tests/ui/pass_*.rs");
    t.compile_fail("tests/ui/fail_*.rs");
}
