//! A ΔDLC study of this crate's own models (`specs/`), run through the vdyn-study library:
//! the leaf-sprung wheel station as the baseline, the air-sprung one as the variant, on two
//! ISO 8608 roads at two speeds.
//!
//! `cargo run --release -- OUT` writes `OUT/dlc.csv`, `OUT/delta_dlc.csv` and
//! `OUT/report.md`, and prints the ΔDLC table.

use vdyn_report::write_tables;
use vdyn_study::{engine, Catalog, Pair, StudyConfig, StudyDir};

// The kernels and their ABI tables `MODELS` that build.rs compiled from specs/.
include!(concat!(env!("OUT_DIR"), "/models.rs"));

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "own-study".into());
    let config = StudyConfig {
        models: vec!["station_leaf".into(), "station_air".into()],
        roads: vec!["A".into(), "C".into()],
        speeds_kmh: vec![40.0, 80.0],
        length_m: 500.0,
        transient_s: 10.0,
        pair: Some(Pair {
            baseline: "station_leaf".into(),
            variant: "station_air".into(),
        }),
        compare_axles: vec!["1".into()],
        ..StudyConfig::default()
    };
    let catalog = Catalog::new(MODELS)?;
    let dir = StudyDir::open(&out)?;
    let outcome = engine::run(&catalog, &dir, &config, &Default::default(), &engine::Quiet)?;
    let tables = write_tables(&catalog, &dir, &outcome)?;
    println!("road,speed_kmh,dlc_baseline,dlc_variant,delta_pct");
    for r in &tables.delta {
        println!(
            "{},{},{:.4},{:.4},{:.1}",
            r.road, r.speed_kmh, r.dlc_baseline, r.dlc_variant, r.delta_pct
        );
    }
    for w in &tables.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
