//! Standard errors: one seed uses batch means, several seeds the scatter over seeds; and
//! why batch means are conservative for one-period records (phases drop out of a whole
//! period of a linear response to a fixed-amplitude sinusoid sum).

use vdyn_study::{delta_rows, dlc_rows, run_scenario, scenarios, Pair, StudyConfig, Variants};

use crate::common::paper;

fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

#[test]
fn several_seeds_use_the_scatter_over_seeds() {
    let c = StudyConfig {
        roads: vec!["B".into()],
        speeds_kmh: vec![60.0],
        seeds: vec![1, 2, 3, 4],
        length_m: 200.0,
        transient_s: 5.0,
        ..StudyConfig::default()
    };
    let variants = Variants::of(&paper(), &c).unwrap();
    let records: Vec<_> = scenarios(&c, &variants)
        .iter()
        .map(|k| run_scenario(&paper(), &c, k).unwrap())
        .collect();
    let rows = dlc_rows(&c, &variants, &records);
    let pair = Pair::paper();
    for model in [&pair.baseline, &pair.variant] {
        let per: Vec<&vdyn_sim::AxleResult> = records
            .iter()
            .filter(|r| &r.key.model == model)
            .map(|r| r.axle("4").unwrap())
            .collect();
        let dlcs: Vec<f64> = per.iter().map(|a| a.dlc).collect();
        let batch_se = per.iter().map(|a| a.dlc_stderr).sum::<f64>() / per.len() as f64;
        let row = rows
            .iter()
            .find(|r| &r.model == model && r.axle == "4")
            .unwrap();
        assert_eq!(row.seeds, 4);
        assert!((row.dlc - dlcs.iter().sum::<f64>() / 4.0).abs() < 1e-15);
        assert!((row.dlc_stderr - sd(&dlcs) / 2.0).abs() < 1e-15);
        println!(
            "{model}: DLC {:.5}, scatter over seeds {:.2e}, batch-means stderr {:.2e}",
            row.dlc,
            sd(&dlcs),
            batch_se
        );
        // Road B at 60 km/h is linear (no lift-off): one road period gives the DLC almost
        // independently of the phases.
        assert!(sd(&dlcs) < 0.2 * batch_se);
    }
    let d = delta_rows(&c, &variants, &records);
    assert_eq!(d.len(), 3);
    assert!(d.iter().all(|r| r.seeds == 4 && r.delta_stderr_pct < 0.1));
}
