//! Any bytes as the top spec file (in a directory of its own, so includes resolve there):
//! the pipeline up to the build-time checks ends in a checked model or located errors.
#![no_main]

use std::path::PathBuf;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir: PathBuf = std::env::temp_dir().join(format!("vdyn-fuzz-text-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the fuzz directory");
    let path = dir.join("spec.toml");
    std::fs::write(&path, data).expect("write the spec");
    if let Err(broken) = vdyn_tests::pipeline::run(&path, false) {
        panic!("{broken}");
    }
});
