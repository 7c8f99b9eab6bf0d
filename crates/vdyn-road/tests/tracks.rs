//! Reproducibility and the relation between the two tracks.

mod common;

use common::{corr, octaves};
use vdyn_road::{isotropic_coherence, spectrum, RoadClass, RoadSpec, TrackModel};

fn spec(seed: u64, tracks: TrackModel) -> RoadSpec {
    RoadSpec {
        tracks,
        ..RoadSpec::new(RoadClass::C, seed)
    }
}

#[test]
fn same_seed_same_bits_other_seed_differs() {
    let a = spec(5, TrackModel::Independent).generate().unwrap();
    let b = spec(5, TrackModel::Independent).generate().unwrap();
    let c = spec(6, TrackModel::Independent).generate().unwrap();
    let bits = |p: &vdyn_road::Profile| p.heights().map(f64::to_bits).collect::<Vec<_>>();
    assert_eq!(bits(&a.left), bits(&b.left));
    assert_eq!(bits(&a.right), bits(&b.right));
    assert_ne!(bits(&a.left), bits(&c.left));
    let r = corr(
        &a.left.heights().collect::<Vec<_>>(),
        &c.left.heights().collect::<Vec<_>>(),
    );
    assert!(r.abs() < 0.5, "seeds 5 and 6 correlated: {r}");
}

/// Pins the documented phase stream and synthesis: a change to either shows up here.
#[test]
fn golden_values() {
    let road = RoadSpec {
        length_m: 100.0,
        ..RoadSpec::new(RoadClass::A, 1)
    }
    .generate()
    .unwrap();
    let h: Vec<f64> = road.left.heights().collect();
    let got = [h[0], h[700], h[2000]];
    // Bit-exact: synthesis uses only IEEE arithmetic and `libm`, so this holds on every platform.
    assert_eq!(got.map(f64::to_bits), GOLDEN, "{got:?}");
}

/// Heights (as bits) at samples 0, 700, 2000 of class A, seed 1, L = 100 m.
const GOLDEN: [u64; 3] = [
    13794966212258318591,
    4554598276781806308,
    13792385373877412271,
];

#[test]
fn identical_tracks_are_equal() {
    let road = spec(9, TrackModel::Identical).generate().unwrap();
    assert_eq!(road.left, road.right);
    // Isotropic with zero track width is fully coherent: the same profile.
    let iso = spec(9, TrackModel::Isotropic { track_width_m: 0.0 })
        .generate()
        .unwrap();
    assert_eq!(iso.left, iso.right);
    assert_eq!(iso.left, road.left);
}

/// Independent tracks: slopes (white spectrum, many degrees of freedom) have |r| < 0.05;
/// heights (dominated by a few long waves) have |mean r| < 0.1 over 16 seeds.
#[test]
fn independent_tracks_are_uncorrelated() {
    let mut mean_r = 0.0;
    for seed in 0..16 {
        let road = spec(seed, TrackModel::Independent).generate().unwrap();
        let (hl, hr): (Vec<f64>, Vec<f64>) = (
            road.left.heights().collect(),
            road.right.heights().collect(),
        );
        let (sl, sr): (Vec<f64>, Vec<f64>) =
            (road.left.slopes().collect(), road.right.slopes().collect());
        let rs = corr(&sl, &sr);
        assert!(rs.abs() < 0.05, "seed {seed}: slope r = {rs}");
        mean_r += corr(&hl, &hr) / 16.0;
    }
    println!("mean height correlation over 16 seeds: {mean_r:+.3}");
    assert!(mean_r.abs() < 0.1, "{mean_r}");
}

/// Isotropic tracks: the band-averaged coherence estimate Re(G_LR)/√(G_LL·G_RR) follows
/// γ(n) = 2πnB·K1(2πnB) within 0.1.
#[test]
fn isotropic_coherence_is_reproduced() {
    let b = 1.8;
    let seg = 4096; // on the 0.0305 m grid: 125 m segments
    let (mut gll, mut grr, mut glr, mut freq) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for seed in 0..8 {
        let road = spec(seed, TrackModel::Isotropic { track_width_m: b })
            .generate()
            .unwrap();
        let l: Vec<f64> = road.left.heights().collect();
        let r: Vec<f64> = road.right.heights().collect();
        let s = spectrum::cross_welch(&l, &r, road.left.dx(), seg).unwrap();
        if gll.is_empty() {
            (gll, grr, glr, freq) = (s.gaa, s.gbb, s.gab_re, s.freq);
        } else {
            for j in 0..gll.len() {
                gll[j] += s.gaa[j];
                grr[j] += s.gbb[j];
                glr[j] += s.gab_re[j];
            }
        }
    }
    for (lo, hi) in octaves(0.03, 1.92) {
        let (mut cross, mut auto, mut target, mut count) = (0.0, 0.0, 0.0, 0.0);
        for j in 0..freq.len() {
            if freq[j] >= lo && freq[j] < hi {
                // Weight by the PSD so that the band estimate is a ratio of band powers.
                cross += glr[j];
                auto += (gll[j] * grr[j]).sqrt();
                target += isotropic_coherence(freq[j], b) * (gll[j] * grr[j]).sqrt();
                count += 1.0;
            }
        }
        let (est, want) = (cross / auto, target / auto);
        println!("coherence {lo:.2}-{hi:.2} c/m ({count} bins): estimate {est:.3}, γ {want:.3}");
        assert!((est - want).abs() < 0.1, "band {lo}: {est} vs {want}");
    }
}
