//! The never-panics generator driven by the fuzzer: the input's first eight bytes seed a
//! case of `vdyn_tests::specgen`, so libFuzzer's coverage guidance explores the generator's
//! choices; each case is checked like in `tests/tests/never_panics.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rand::SeedableRng;

fuzz_target!(|data: &[u8]| {
    let mut seed = [0u8; 8];
    for (s, d) in seed.iter_mut().zip(data) {
        *s = *d;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(u64::from_le_bytes(seed));
    let case = vdyn_tests::specgen::case(&mut rng);
    let dir = std::env::temp_dir()
        .join(format!("vdyn-fuzz-gen-{}", std::process::id()))
        .join("spec");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap_or(&dir));
    std::fs::create_dir_all(&dir).expect("create the fuzz directory");
    std::fs::write(dir.join("spec.toml"), &case.top).expect("write the spec");
    for (path, bytes) in &case.files {
        let p = dir.join(path);
        if path.ends_with('/') {
            let _ = std::fs::create_dir_all(&p);
        } else {
            if let Some(parent) = p.parent() {
                let _ = std::fs::create_dir_all(parent);
            }
            let _ = std::fs::write(&p, bytes);
        }
    }
    if let Err(broken) = vdyn_tests::pipeline::run(&dir.join("spec.toml"), false) {
        panic!("{broken}\nmutations: {:?}", case.mutations);
    }
});
