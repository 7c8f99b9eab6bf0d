//! The cost of the study directory's guarantees: taking and releasing the exclusive lock,
//! replacing a 10 KB table atomically (temporary file, fsync, rename, fsync of the
//! directory) against a plain `std::fs::write`, and appending one journal line with its
//! fsync. On the file system of `std::env::temp_dir()`.
//!
//! `cargo bench -p vdyn-study --features bench --bench study_dir`

use criterion::{criterion_group, criterion_main, Criterion};
use vdyn_study::{atomic, journal::Journal, FailureRecord, JournalLine, ScenarioKey, StudyDir};

fn study_dir(c: &mut Criterion) {
    let base = std::env::temp_dir().join(format!("vdyn-bench-dir-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let table = vec![b'x'; 10_000];
    let mut g = c.benchmark_group("study_dir");
    g.bench_function("lock_and_release", |b| {
        b.iter(|| drop(StudyDir::open(base.join("s")).unwrap()))
    });
    g.bench_function("plain_write_10kB", |b| {
        b.iter(|| std::fs::write(base.join("plain.csv"), &table).unwrap())
    });
    g.bench_function("atomic_write_10kB", |b| {
        b.iter(|| atomic::write(&base.join("atomic.csv"), &table).unwrap())
    });
    let journal = Journal::open(
        &base.join("scenarios.jsonl"),
        "0123456789abcdef",
        &Default::default(),
    )
    .unwrap();
    let line = JournalLine::Failed(FailureRecord {
        key: ScenarioKey {
            model: "tractor_semitrailer_leaf".into(),
            road: "F".into(),
            speed_kmh: 100.0,
            seed: 1,
            overrides: Vec::new(),
        },
        error: "e".repeat(1500),
        out_of_range: true,
    });
    g.bench_function("journal_append_1.5kB", |b| {
        b.iter(|| journal.append(&line).unwrap())
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&base);
}

criterion_group!(benches, study_dir);
criterion_main!(benches);
