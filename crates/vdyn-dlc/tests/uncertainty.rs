//! Batch-means standard errors, pooling of seeds, and paired ΔDLC.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_dlc::{
    combine, delta_dlc_pct, mean_estimate, paired_delta, BatchStats, DlcError, Estimate,
    DEFAULT_BATCHES,
};

/// Standard normal by Box–Muller.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let (u, v): (f64, f64) = (rng.gen(), rng.gen());
    (-2.0 * (1.0 - u).ln()).sqrt() * (core::f64::consts::TAU * v).cos()
}

/// Records of white or AR(1) noise: (mean batch-means stderr, empirical sd of the DLC).
fn records(phi: f64, n: u64, records: usize, seed: u64) -> (f64, f64) {
    let (f0, sigma) = (40_000.0, 2_000.0);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut dlcs, mut ses) = (Vec::new(), Vec::new());
    for _ in 0..records {
        let mut s = BatchStats::for_record(f0, n, DEFAULT_BATCHES).unwrap();
        let mut e = 0.0;
        let innov = sigma * (1.0 - phi * phi).sqrt();
        for _ in 0..n {
            e = phi * e + innov * normal(&mut rng);
            s.push(f0 + e);
        }
        let d = s.dlc().unwrap();
        dlcs.push(d.value);
        ses.push(d.stderr);
    }
    let spread = mean_estimate(&dlcs).unwrap().stderr * (records as f64).sqrt();
    (ses.iter().sum::<f64>() / records as f64, spread)
}

/// White noise: std estimate from N samples has sd σ/√(2N), so sd(DLC) = σ/(F0·√(2N)).
#[test]
fn batch_stderr_on_white_noise_matches_theory() {
    let n = 20_000;
    let (se, spread) = records(0.0, n, 200, 1);
    let theory = 2_000.0 / 40_000.0 / (2.0 * n as f64).sqrt();
    println!("white: mean batch stderr {se:.3e}, empirical sd {spread:.3e}, theory {theory:.3e}");
    assert!((se / theory - 1.0).abs() < 0.1, "stderr {se} vs {theory}");
    assert!(
        (spread / theory - 1.0).abs() < 0.15,
        "spread {spread} vs {theory}"
    );
}

/// Correlated noise (AR(1), φ = 0.95, correlation time ~20 samples, batches of 2500):
/// the batch-means stderr follows the true spread and the AR(1) theory
/// `σ/(F0·√(2N))·√((1+φ²)/(1−φ²))`, 4.4× the white-noise formula.
#[test]
fn batch_stderr_captures_correlation() {
    let n = 50_000;
    let (se, spread) = records(0.95, n, 200, 2);
    let naive = 2_000.0 / 40_000.0 / (2.0 * n as f64).sqrt();
    println!(
        "AR(1): mean batch stderr {se:.3e}, empirical sd {spread:.3e}, white formula {naive:.3e}"
    );
    let theory = naive * ((1.0 + 0.95f64.powi(2)) / (1.0 - 0.95f64.powi(2))).sqrt();
    println!("AR(1) theory {theory:.3e}");
    assert!(
        (se / theory - 1.0).abs() < 0.15,
        "stderr {se} vs theory {theory}"
    );
    assert!(
        (se / spread - 1.0).abs() < 0.2,
        "stderr {se} vs spread {spread}"
    );
    assert!(spread > 3.0 * naive);
}

#[test]
fn paired_delta_of_identical_inputs_is_zero() {
    let v = [0.11, 0.13, 0.09, 0.12, 0.10];
    assert_eq!(
        paired_delta(&v, &v).unwrap(),
        Estimate {
            value: 0.0,
            stderr: 0.0
        }
    );
}

/// Air = 0.8·leaf + small noise on strongly varying batches: ΔDLC ≈ 20 % with a paired
/// stderr far below what the two unpaired stderrs would give.
#[test]
fn paired_delta_is_sharper_than_unpaired() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let leaf: Vec<f64> = (0..20)
        .map(|_| 0.1 * (1.0 + 0.3 * normal(&mut rng)))
        .collect();
    let air: Vec<f64> = leaf
        .iter()
        .map(|l| 0.8 * l * (1.0 + 0.01 * normal(&mut rng)))
        .collect();
    let d = paired_delta(&leaf, &air).unwrap();
    let (el, ea) = (mean_estimate(&leaf).unwrap(), mean_estimate(&air).unwrap());
    // Unpaired propagation: ΔDLC = 100(1 − a/l), se² ≈ 100²·((se_a/l)² + (a·se_l/l²)²).
    let unpaired = 100.0
        * ((ea.stderr / el.value).powi(2) + (ea.value * el.stderr / el.value.powi(2)).powi(2))
            .sqrt();
    println!("paired ΔDLC {d:.3} %, unpaired stderr {unpaired:.3} %");
    assert!((d.value - 20.0).abs() < 3.0 * d.stderr + 0.1, "{d}");
    assert!(d.stderr < unpaired / 5.0);
    assert!(
        (d.value - delta_dlc_pct(el.value, ea.value)).abs() < 1e-9,
        "ratio of means"
    );
}

#[test]
fn pooling_and_errors() {
    let e = mean_estimate(&[1.0, 2.0, 3.0]).unwrap();
    assert!((e.value - 2.0).abs() < 1e-15 && (e.stderr - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
    let c = combine(&[
        Estimate {
            value: 1.0,
            stderr: 0.3,
        },
        Estimate {
            value: 3.0,
            stderr: 0.4,
        },
    ])
    .unwrap();
    assert!((c.value - 2.0).abs() < 1e-15 && (c.stderr - 0.25).abs() < 1e-15);
    assert_eq!(format!("{c:.2}"), "2.00 ± 0.25");
    assert_eq!(delta_dlc_pct(0.2, 0.15), 25.000000000000007);
    assert!(matches!(
        mean_estimate(&[1.0]),
        Err(DlcError::TooFewValues(1))
    ));
    assert!(matches!(
        mean_estimate(&[1.0, f64::NAN]),
        Err(DlcError::NotFinite(_))
    ));
    assert!(matches!(
        paired_delta(&[1.0, 2.0], &[1.0]),
        Err(DlcError::LengthMismatch { leaf: 2, air: 1 })
    ));
    assert!(matches!(
        paired_delta(&[-1.0, 0.0], &[1.0, 1.0]),
        Err(DlcError::NonPositiveReference(_))
    ));
    assert!(combine(&[]).is_err());
    assert!(matches!(
        BatchStats::for_record(1.0, 10, 1),
        Err(DlcError::BadBatching { .. })
    ));
    assert!(matches!(
        BatchStats::for_record(1.0, 3, 2),
        Err(DlcError::BadBatching { .. })
    ));
    assert!(BatchStats::new(1.0, 1).is_err());
    let mut s = BatchStats::new(1.0, 10).unwrap();
    (0..15).for_each(|k| s.push(k as f64));
    assert_eq!(s.batches().len(), 1);
    assert_eq!(s.total().count(), 15);
    assert!(matches!(s.dlc(), Err(DlcError::TooFewValues(1))));
}
