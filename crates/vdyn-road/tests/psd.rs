//! The generated profiles have the ISO 8608 PSD and RMS, and match the sinusoid sum.

mod common;

use common::{octaves, rms};
use core::f64::consts::TAU;
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_road::{spectrum, RoadClass, RoadSpec};

/// Welch PSD of 8 seeds (class C, default spec), read through `height(x)` off the sample
/// grid, averaged per octave band, is within 10 % of Gd(n) from 0.02 to 5.12 cycles/m.
#[test]
fn welch_psd_matches_gd_per_octave() {
    let dxs = 0.04;
    let seg = 8192; // 327.7 m segments: resolution 0.003 cycles/m.
    let mut sum: Option<(Vec<f64>, Vec<f64>)> = None;
    let seeds = 8;
    for seed in 0..seeds {
        let road = RoadSpec::new(RoadClass::C, seed).generate().unwrap();
        let x: Vec<f64> = (0..50_000)
            .map(|k| road.left.height(0.013 + k as f64 * dxs))
            .collect();
        let (f, g) = spectrum::welch(&x, dxs, seg).unwrap();
        match &mut sum {
            None => sum = Some((f, g)),
            Some((_, acc)) => acc.iter_mut().zip(&g).for_each(|(a, b)| *a += b),
        }
    }
    let (f, g) = sum.unwrap();
    let mut worst = 0.0_f64;
    for (lo, hi) in octaves(0.02, 5.12) {
        let (mut est, mut target) = (0.0, 0.0);
        for (fi, gi) in f.iter().zip(&g) {
            if *fi >= lo && *fi < hi {
                est += gi / seeds as f64;
                target += RoadClass::C.gd(*fi);
            }
        }
        let err = est / target - 1.0;
        println!("band {lo:.3}-{hi:.3} c/m: PSD error {:+.1} %", 100.0 * err);
        worst = worst.max(err.abs());
    }
    println!("worst octave-band PSD error: {:.1} %", 100.0 * worst);
    assert!(worst < 0.10, "worst band error {worst}");
}

/// The slope spectrum is flat, `(2πn)²·Gd(n)`, up to the top of the band (checks the
/// slope samples and the Hermite derivative together), within 10 % per octave to 5 c/m and
/// over 5-9.5 c/m.
#[test]
fn slope_psd_is_white() {
    let road = RoadSpec::new(RoadClass::B, 3).generate().unwrap();
    let dxs = 0.02;
    let x: Vec<f64> = (0..100_000)
        .map(|k| road.left.slope(0.007 + k as f64 * dxs))
        .collect();
    let (f, g) = spectrum::welch(&x, dxs, 4096).unwrap();
    let white = TAU * TAU * RoadClass::B.gd_n0() * 0.01;
    for (lo, hi) in octaves(0.32, 5.12) {
        let band: Vec<f64> = f
            .iter()
            .zip(&g)
            .filter(|(fi, _)| **fi >= lo && **fi < hi)
            .map(|(_, gi)| *gi)
            .collect();
        let err = band.iter().sum::<f64>() / band.len() as f64 / white - 1.0;
        println!("slope band {lo:.2}-{hi:.2}: {:+.1} %", 100.0 * err);
        assert!(err.abs() < 0.10, "band {lo}: {err}");
    }
    // Top of the band, where the default spacing (0.0305 m) puts 3.3-6.6 samples per wave.
    let top: Vec<f64> = f
        .iter()
        .zip(&g)
        .filter(|(fi, _)| **fi >= 5.0 && **fi < 9.5)
        .map(|(_, gi)| *gi)
        .collect();
    let err = top.iter().sum::<f64>() / top.len() as f64 / white - 1.0;
    println!("slope band 5.0-9.5: {:+.1} %", 100.0 * err);
    assert!(err.abs() < 0.10, "top band: {err}");
}

/// RMS height equals sqrt(Σ Gd(n_i)Δn) exactly over one period (Parseval) and the band
/// integral sqrt(∫ Gd dn) within 3 %, for every class.
#[test]
fn rms_matches_band_integral() {
    for class in RoadClass::ALL {
        let spec = RoadSpec::new(class, 11);
        let s = spec.sampling().unwrap();
        let road = spec.generate().unwrap();
        let h: Vec<f64> = road.left.heights().collect();
        let sum: f64 = (s.i_min..=s.i_max)
            .map(|i| class.gd(i as f64 * s.dn) * s.dn)
            .sum();
        // ∫ Gd0 (n0/n)² dn from n_min to n_max.
        let integral = class.gd_n0() * 0.01 * (1.0 / spec.n_min - 1.0 / spec.n_max);
        let r = rms(&h);
        assert!(
            (r / sum.sqrt() - 1.0).abs() < 1e-12,
            "{class}: {r} vs {}",
            sum.sqrt()
        );
        let err = r / integral.sqrt() - 1.0;
        if class == RoadClass::A {
            println!(
                "class A rms {r:.5e} m, integral {:.5e} m, {:+.2} %",
                integral.sqrt(),
                100.0 * err
            );
        }
        assert!(err.abs() < 0.03, "{class}: {err}");
    }
}

/// The profile equals the documented sinusoid sum, rebuilt here from the documented phase
/// stream: exactly on the grid, and within the Hermite error between samples.
#[test]
fn equals_direct_sum_from_documented_stream() {
    let spec = RoadSpec {
        length_m: 100.0,
        n_max: 2.0,
        ..RoadSpec::new(RoadClass::D, 42)
    };
    let s = spec.sampling().unwrap();
    let road = spec.generate().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    rng.set_stream(0);
    let terms: Vec<(f64, f64, f64)> = (s.i_min..=s.i_max)
        .map(|i| {
            let n = i as f64 * s.dn;
            let phi = TAU * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64);
            ((2.0 * RoadClass::D.gd(n) * s.dn).sqrt(), n, phi)
        })
        .collect();
    let exact = |x: f64| -> (f64, f64) {
        terms.iter().fold((0.0, 0.0), |(h, d), &(a, n, phi)| {
            let arg = TAU * n * x + phi;
            (h + a * arg.cos(), d - TAU * n * a * arg.sin())
        })
    };
    let hs: Vec<f64> = road.left.heights().collect();
    let ds: Vec<f64> = road.left.slopes().collect();
    let (h_rms, d_rms) = (rms(&hs), rms(&ds));
    for k in (0..s.samples).step_by(97) {
        let (h, d) = exact(k as f64 * s.dx);
        assert!((hs[k] - h).abs() < 1e-12 * h_rms, "grid {k}");
        assert!((ds[k] - d).abs() < 1e-11 * d_rms, "grid {k}");
    }
    let (mut eh, mut ed) = (0.0_f64, 0.0_f64);
    for j in 0..2000 {
        let x = -37.0 + j as f64 * 0.0871; // off-grid, negative and beyond one period
        let (h, d) = exact(x);
        eh = eh.max((road.left.height(x) - h).abs() / h_rms);
        ed = ed.max((road.left.slope(x) - d).abs() / d_rms);
    }
    println!(
        "Hermite max error (n_max = 2, dx = {:.4} m): height {eh:.2e}, slope {ed:.2e} of rms",
        s.dx
    );
    assert!(eh < 1e-4 && ed < 1e-2, "height {eh}, slope {ed}");
}

/// The default sampling: 2 km, 65536 samples (dx = 0.0305 m), frequencies 20..=20000.
#[test]
fn default_sampling() {
    let s = RoadSpec::new(RoadClass::A, 0).sampling().unwrap();
    assert_eq!((s.i_min, s.i_max, s.samples), (20, 20_000, 65_536));
    assert!((s.dx - 2000.0 / 65536.0).abs() < 1e-15 && (s.dn - 5e-4).abs() < 1e-18);
}
