//! The spectral method against the time-domain study: every shipped model agrees on roads
//! A–C (within 2 standard errors or 2 %) in a diagonal of cells, and `--method both` writes
//! both methods' rows and the comparison.

use vdyn_report::{spectral_report::agrees, write_tables_both};
use vdyn_study::{
    engine::{self, Quiet},
    spectral_study, StudyConfig, StudyDir,
};

use crate::common::paper;

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("vdyn-spectral-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn spectral_agrees_with_the_time_domain_on_roads_a_to_c() {
    let catalog = paper();
    let models: Vec<String> = catalog
        .models()
        .iter()
        .map(|m| m.name.to_string())
        .collect();
    // One cell per road on a diagonal of speeds, on a 400 m road (one period of it: a
    // linear model's variance over the record is the spectral one but for the transient's
    // remainder, so a short road keeps the agreement while the CPU stays small).
    for (road, speed) in [("A", 100.0), ("B", 60.0), ("C", 20.0)] {
        let c = StudyConfig {
            models: models.clone(),
            roads: vec![road.into()],
            speeds_kmh: vec![speed],
            length_m: 400.0,
            pair: None,
            compare_axles: vec!["1".into()],
            ..StudyConfig::default()
        };
        let path = scratch(&format!("{road}{speed}"));
        let dir = StudyDir::open(&path).unwrap();
        let o = engine::run(&catalog, &dir, &c, &Default::default(), &Quiet).unwrap();
        assert!(o.failures.is_empty() && o.missing.is_empty());
        let sp = spectral_study(&catalog, &o.config).unwrap();
        let tables = write_tables_both(&catalog, &dir, &o, &sp).unwrap();
        for m in &models {
            let mut worst = (0.0f64, String::new());
            for t in tables.dlc.iter().filter(|r| &r.model == m) {
                let s = sp
                    .dlc
                    .iter()
                    .find(|x| x.model == t.model && x.axle == t.axle)
                    .expect("a spectral row for every time-domain row");
                let rel = s.dlc / t.dlc - 1.0;
                assert!(
                    agrees(t.dlc, t.dlc_stderr, s.dlc),
                    "{m}, road {road}, {speed} km/h, axle {}: time {} ± {}, spectral {}",
                    t.axle,
                    t.dlc,
                    t.dlc_stderr,
                    s.dlc
                );
                if rel.abs() > worst.0.abs() {
                    worst = (rel, t.axle.clone());
                }
            }
            eprintln!(
                "{m}, road {road}, {speed} km/h: worst axle {} at {:+.3} %",
                worst.1,
                100.0 * worst.0
            );
        }
        let dlc = std::fs::read_to_string(path.join("dlc.csv")).unwrap();
        assert!(dlc.starts_with(
            "method,model,road,speed_kmh,axle,dlc,dlc_stderr,liftoff_fraction,stop_contact\n"
        ));
        // A time-domain row has no stop-contact value, a spectral row a probability.
        assert!(dlc
            .lines()
            .filter(|l| l.starts_with("time,"))
            .all(|l| l.ends_with(',')));
        assert!(dlc.lines().filter(|l| l.starts_with("spectral,")).all(|l| l
            .rsplit(',')
            .next()
            .and_then(|p| p.parse::<f64>().ok())
            .is_some_and(|p| (0.0..=1.0).contains(&p))));
        let time = dlc.lines().filter(|l| l.starts_with("time,")).count();
        let spectral = dlc.lines().filter(|l| l.starts_with("spectral,")).count();
        assert_eq!(time, tables.dlc.len());
        assert_eq!(spectral, time);
        // The spectral rows of the metrics: every axle metric with a Gaussian value, from the
        // axle's spectral DLC, marked as such; the aggregate force has none.
        for r in &sp.metrics {
            let d = sp
                .dlc
                .iter()
                .find(|x| x.model == r.model && Some(&x.axle) == r.axle.as_ref())
                .expect("a DLC row for every metric row");
            assert_eq!(r.estimate, "gaussian");
            assert_eq!(r.value, vdyn_sim::gaussian_fourth_moment(d.dlc));
        }
        assert_eq!(sp.metrics.len(), 2 * sp.dlc.len());
        let metrics = std::fs::read_to_string(path.join("metrics.csv")).unwrap();
        assert!(metrics.starts_with("method,model,road,speed_kmh,axle,metric,estimate,value\n"));
        let time_metrics = metrics.lines().filter(|l| l.starts_with("time,")).count();
        let spectral_metrics = metrics
            .lines()
            .filter(|l| l.starts_with("spectral,"))
            .count();
        assert_eq!(spectral_metrics, sp.metrics.len());
        // Time domain: two per axle, and the vehicle's aggregate force per model.
        assert_eq!(time_metrics, 2 * tables.dlc.len() + models.len());
        let report = std::fs::read_to_string(path.join("report.md")).unwrap();
        assert!(
            report.contains("## Spectral method")
                && report.contains("## Time domain against spectral")
                && report.contains("## Road damage per road class")
                && report.contains("## Road damage per road class, Gaussian estimates")
                && report.contains("## Gaussian stop contact above 1 %")
        );
        let _ = std::fs::remove_dir_all(&path);
    }
}
