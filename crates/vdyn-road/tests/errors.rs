//! Invalid specifications and inputs give clear errors, never panics.

use vdyn_model::Track;
use vdyn_road::{Profile, RoadClass, RoadError, RoadInput, RoadSpec, TrackModel};

fn base() -> RoadSpec {
    RoadSpec::new(RoadClass::B, 0)
}

#[test]
fn spec_errors() {
    let cases: Vec<(RoadSpec, &str)> = vec![
        (
            RoadSpec {
                length_m: 50.0,
                ..base()
            },
            "shorter than the longest wavelength",
        ),
        (
            RoadSpec {
                n_min: 10.0,
                ..base()
            },
            "empty frequency band",
        ),
        (
            RoadSpec {
                n_min: 12.0,
                ..base()
            },
            "empty frequency band",
        ),
        (RoadSpec { dx: 0.0, ..base() }, "`dx` must be positive"),
        (RoadSpec { dx: -0.1, ..base() }, "`dx` must be positive"),
        (RoadSpec { dx: 0.06, ..base() }, "does not resolve n_max"),
        (
            RoadSpec {
                length_m: f64::NAN,
                ..base()
            },
            "`length_m` must be finite",
        ),
        (
            RoadSpec {
                n_max: f64::INFINITY,
                ..base()
            },
            "`n_max` must be finite",
        ),
        (
            RoadSpec {
                n_min: -0.01,
                ..base()
            },
            "`n_min` must be positive",
        ),
        (
            RoadSpec {
                length_m: 1e7,
                ..base()
            },
            "samples, more than the limit",
        ),
        (
            RoadSpec {
                tracks: TrackModel::Isotropic {
                    track_width_m: -1.0,
                },
                ..base()
            },
            "`track_width_m` must be positive",
        ),
        (
            RoadSpec {
                n_min: 0.015,
                n_max: 0.019,
                length_m: 100.0,
                ..base()
            },
            "empty frequency band",
        ),
    ];
    for (spec, msg) in cases {
        let e = spec.generate().unwrap_err();
        assert!(e.to_string().contains(msg), "{spec:?}: {e}");
    }
    // The minimum length is allowed.
    assert!(RoadSpec {
        length_m: 100.0,
        ..base()
    }
    .generate()
    .is_ok());
    assert_eq!(
        RoadSpec {
            length_m: 99.0,
            ..base()
        }
        .generate()
        .unwrap_err(),
        RoadError::TooShort {
            length_m: 99.0,
            min_m: 100.0
        }
    );
}

#[test]
fn input_and_profile_errors() {
    let road = RoadSpec {
        length_m: 100.0,
        ..base()
    }
    .generate()
    .unwrap();
    let e = RoadInput::new(road.clone(), 10.0, vec![0.0, 1.0], vec![Track::Left]).unwrap_err();
    assert!(
        matches!(
            e,
            RoadError::LengthMismatch {
                left: 2,
                right: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = RoadInput::new(road.clone(), f64::NAN, vec![], vec![]).unwrap_err();
    assert!(e.to_string().contains("`speed` must be finite"));
    let e = RoadInput::new(road, 1.0, vec![f64::INFINITY], vec![Track::Left]).unwrap_err();
    assert!(e.to_string().contains("`offsets`"));
    assert!(Profile::new(0.0, 0.1, &[], &[]).is_err());
    assert!(Profile::new(0.0, 0.1, &[1.0], &[1.0, 2.0]).is_err());
    assert!(Profile::new(0.0, 0.0, &[1.0], &[1.0]).is_err());
    assert!(Profile::new(0.0, 0.1, &[f64::NAN], &[1.0]).is_err());
}
