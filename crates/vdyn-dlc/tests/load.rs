//! Known answers of the streaming load statistics.

use core::f64::consts::TAU;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_dlc::{DlcError, LoadStats};

#[test]
fn sinusoid_dlc_is_amplitude_over_root_two() {
    let (f0, a) = (52_000.0, 6_500.0);
    let mut s = LoadStats::new(f0).unwrap();
    // 400 whole periods of 0.25 s at 1 kHz.
    let n = 100_000;
    for k in 0..n {
        let t = k as f64 * 1e-3;
        s.push(f0 + a * (TAU * 4.0 * t + 0.3).sin());
    }
    let want = a / (2f64.sqrt() * f0);
    println!("sinusoid DLC {:.9} vs {want:.9}", s.dlc());
    assert!((s.dlc() / want - 1.0).abs() < 1e-6);
    assert!((s.dlc_rms() / want - 1.0).abs() < 1e-6);
    assert!((s.mean() - f0).abs() < 1e-6);
    assert!(s.max() <= f0 + a && s.max() > f0 + a * 0.9999);
    assert_eq!(s.liftoff_fraction(), 0.0);
    assert_eq!(s.count(), n);
}

#[test]
fn dlc_rms_exceeds_dlc_when_mean_shifts() {
    let mut s = LoadStats::new(1000.0).unwrap();
    for k in 0..1000 {
        s.push(1100.0 + if k % 2 == 0 { 50.0 } else { -50.0 });
    }
    assert!((s.dlc() - 0.05).abs() < 1e-12);
    assert!((s.dlc_rms() - (0.05f64.powi(2) + 0.1f64.powi(2)).sqrt()).abs() < 1e-12);
}

fn two_pass(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (m, x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n)
}

#[test]
fn welford_matches_two_pass_and_merge_matches_sequential() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // A heavy-axle-like signal: 1e5 N mean, 3 kN spread, with a slow drift.
    let x: Vec<f64> = (0..200_000)
        .map(|k| 1e5 + 3e3 * (rng.gen::<f64>() - 0.5) + 1e3 * (k as f64 * 1e-4).sin())
        .collect();
    let mut s = LoadStats::new(1e5).unwrap();
    x.iter().for_each(|&v| s.push(v));
    let (m, var) = two_pass(&x);
    let (em, ev) = ((s.mean() - m).abs() / m, (s.variance() - var).abs() / var);
    println!("Welford vs two-pass: mean {em:.1e}, variance {ev:.1e} relative");
    assert!(em < 1e-12 && ev < 1e-12);
    let (mut a, mut b) = (LoadStats::new(1e5).unwrap(), LoadStats::new(1e5).unwrap());
    x[..70_001].iter().for_each(|&v| a.push(v));
    x[70_001..].iter().for_each(|&v| b.push(v));
    a.merge(&b).unwrap();
    assert_eq!(a.count(), s.count());
    assert!((a.variance() - var).abs() / var < 1e-12 && (a.mean() - m).abs() / m < 1e-12);
    assert_eq!((a.min(), a.max()), (s.min(), s.max()));
    let other = LoadStats::new(2e5).unwrap();
    assert!(matches!(
        a.merge(&other),
        Err(DlcError::StaticLoadMismatch { .. })
    ));
}

#[test]
fn liftoff_fraction_is_exact() {
    let mut s = LoadStats::new(10.0).unwrap();
    // 1000 samples, of which exactly 37 are ≤ 0 (including 5 exact zeros).
    for k in 0..1000 {
        let f = if k < 32 {
            -1.0 - k as f64
        } else if k < 37 {
            0.0
        } else {
            10.0 + (k % 7) as f64
        };
        s.push(f);
    }
    assert_eq!(s.liftoff_fraction(), 37.0 / 1000.0);
    assert_eq!(s.min(), -32.0);
}

#[test]
fn empty_and_invalid() {
    let s = LoadStats::new(1.0).unwrap();
    assert!(
        s.mean().is_nan() && s.dlc().is_nan() && s.min().is_nan() && s.liftoff_fraction().is_nan()
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = LoadStats::new(bad).unwrap_err();
        assert!(e
            .to_string()
            .contains("static load must be finite and positive"));
    }
    let mut s = LoadStats::new(1.0).unwrap();
    s.push(f64::NAN);
    assert!(s.dlc().is_nan(), "a NaN sample stays visible");
}
