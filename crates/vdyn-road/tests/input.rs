//! RoadInput::fill writes each channel's delayed height and rate.

use vdyn_model::Track;
use vdyn_road::{Profile, RoadClass, RoadInput, RoadSpec, TrackModel};

fn input(speed: f64) -> RoadInput {
    let road = RoadSpec {
        tracks: TrackModel::Independent,
        ..RoadSpec::new(RoadClass::D, 3)
    }
    .generate()
    .unwrap();
    let offsets = vec![0.0, 0.0, 3.6, 3.6, 11.2, 12.5];
    let tracks = vec![
        Track::Left,
        Track::Right,
        Track::Left,
        Track::Right,
        Track::Left,
        Track::Right,
    ];
    RoadInput::new(road, speed, offsets, tracks).unwrap()
}

#[test]
fn fill_writes_delayed_heights_and_rates() {
    let v = 80.0 / 3.6;
    let inp = input(v);
    let mut u = [0.0; 12];
    for &t in &[0.0, 0.013, 1.0, 47.3, 89.99, 250.0] {
        inp.fill(t, &mut u);
        for i in 0..6 {
            let p = if i % 2 == 0 {
                &inp.road().left
            } else {
                &inp.road().right
            };
            let x = v * t - inp.offsets()[i];
            assert_eq!(u[i], p.height(x), "height ch{i} t={t}");
            assert_eq!(u[6 + i], v * p.slope(x), "rate ch{i} t={t}");
        }
    }
}

/// The rate is the time derivative of the height the channel sees.
#[test]
fn rate_is_time_derivative_of_height() {
    let v = 15.0;
    let inp = input(v);
    let (mut a, mut b, mut m) = ([0.0; 12], [0.0; 12], [0.0; 12]);
    let dt = 1e-8; // small: curvature jumps at sample points spoil wider differences
    for k in 0..200 {
        let t = 0.37 * k as f64;
        inp.fill(t - dt, &mut a);
        inp.fill(t + dt, &mut b);
        inp.fill(t, &mut m);
        for i in 0..6 {
            let fd = (b[i] - a[i]) / (2.0 * dt);
            assert!(
                (fd - m[6 + i]).abs() < 1e-6 * (1.0 + m[6 + i].abs()),
                "ch{i} t={t}: {fd} vs {}",
                m[6 + i]
            );
        }
    }
}

#[test]
fn profile_is_periodic_and_continuous() {
    let p = input(10.0).road().left.clone();
    let period = p.period();
    for &x in &[0.0, 0.5, 123.456, 1999.99] {
        assert!((p.height(x) - p.height(x + period)).abs() < 1e-12);
        assert!((p.height(x) - p.height(x - 3.0 * period)).abs() < 1e-12);
    }
    // Continuity of height and slope across sample points.
    let dx = p.dx();
    for k in [1usize, 17, 4000] {
        let x = k as f64 * dx;
        let e = 1e-9 * dx;
        let jump = p.height(x + e) - p.height(x - e) - 2.0 * e * p.slope(x);
        assert!(jump.abs() < 1e-13, "{jump}"); // limited by rounding of x ± e
        assert!((p.slope(x - e) - p.slope(x + e)).abs() < 1e-8);
    }
    assert!(p.height(f64::NAN).is_nan() && p.slope(f64::INFINITY).is_nan());
}

#[test]
fn wrong_input_length_gives_nan_not_panic() {
    let inp = input(10.0);
    let mut u = [0.0; 5];
    inp.fill(1.0, &mut u);
    assert!(u.iter().all(|v| v.is_nan()));
}

#[test]
fn custom_profile() {
    let p = Profile::new(10.0, 0.5, &[0.0, 1.0, 0.0, -1.0], &[0.0, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(p.height(10.5), 1.0);
    assert_eq!(p.height(10.25), 0.5);
    assert_eq!(p.height(12.5), 1.0); // period 2 m
    assert_eq!(p.slope(10.0), 0.0);
    assert!((p.slope(10.25) - 3.0).abs() < 1e-12); // 1.5·Δh/dx at mid-interval
}
