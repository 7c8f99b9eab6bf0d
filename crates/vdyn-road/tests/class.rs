//! ISO 8608 classes: geometric means, limits, classification and parsing.

use vdyn_road::{gd, RoadClass, N0};

#[test]
fn geometric_means_in_micro_m3() {
    let want = [
        16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
    ];
    for (c, w) in RoadClass::ALL.iter().zip(want) {
        assert_eq!(c.gd_n0(), w * 1e-6, "{c}");
    }
}

#[test]
fn limits_are_half_and_double_of_the_mean() {
    assert_eq!(RoadClass::A.limits(), (0.0, 32e-6));
    assert_eq!(RoadClass::B.limits(), (32e-6, 128e-6));
    assert_eq!(RoadClass::H.limits(), (131072e-6, f64::INFINITY));
    for w in RoadClass::ALL.windows(2) {
        assert_eq!(w[0].limits().1, w[1].limits().0, "{} / {}", w[0], w[1]);
        assert_eq!(w[1].limits().0, w[1].gd_n0() / 2.0);
    }
}

#[test]
fn classify() {
    assert_eq!(RoadClass::classify(16e-6), RoadClass::A);
    assert_eq!(RoadClass::classify(40e-6), RoadClass::B);
    assert_eq!(RoadClass::classify(0.0), RoadClass::A);
    assert_eq!(RoadClass::classify(-1.0), RoadClass::A);
    assert_eq!(RoadClass::classify(f64::NAN), RoadClass::A);
    assert_eq!(RoadClass::classify(1.0), RoadClass::H);
    for c in RoadClass::ALL {
        let (lo, hi) = c.limits();
        assert_eq!(RoadClass::classify(c.gd_n0()), c);
        assert_eq!(RoadClass::classify(lo), c, "lower limit belongs to {c}");
        if hi.is_finite() {
            assert_ne!(RoadClass::classify(hi), c, "upper limit is the next class");
            assert_eq!(RoadClass::classify(hi * (1.0 - 1e-12)), c);
        }
    }
}

#[test]
fn waviness_two() {
    let c = RoadClass::D;
    assert_eq!(c.gd(N0), c.gd_n0());
    assert!((c.gd(0.2) - c.gd_n0() / 4.0).abs() < 1e-18);
    assert!((c.gd(0.01) - c.gd_n0() * 100.0).abs() < 1e-12);
    assert!((gd(1.0, 1.0) - 0.01).abs() < 1e-17);
}

#[test]
fn parse_and_display() {
    for c in RoadClass::ALL {
        let s = c.to_string();
        assert_eq!(s.parse::<RoadClass>(), Ok(c));
        assert_eq!(s.to_lowercase().parse::<RoadClass>(), Ok(c));
    }
    assert_eq!(" e ".parse::<RoadClass>(), Ok(RoadClass::E));
    for bad in ["", "I", "AB", "1", "Ä"] {
        let e = bad.parse::<RoadClass>().unwrap_err();
        assert!(e.to_string().contains("A to H"), "{e}");
    }
}
