//! Stop contact: the travel stops' gaps as the kernel gives them, and the Gaussian
//! probability of contact against a quarter car's closed-form suspension deflection.

mod common;

use common::QuarterCar;
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_road::{RoadClass, RoadSpec};
use vdyn_spectral::{normal_cdf, RoadSpectrum, SpectralModel, STOP_CONTACT_FLAG};

/// Bump and rebound travels of the quarter car's suspension spring, m.
const BUMP: f64 = 0.04;
const REBOUND: f64 = 0.06;

/// The shipped quarter car with bump and rebound stops on its spring, compiled by the JIT.
fn quarter_car_with_stops() -> &'static ModelAbi {
    let text = include_str!("../../../model-spec/specs/quarter_car.toml");
    let spring = "law = \"spring\"\nbetween = [\"hub\", \"top\"]\nk = \"ks\"\n";
    assert!(text.contains(spring), "the quarter car's spring as written");
    let stops = format!(
        "{spring}stop_compression = \"{BUMP}\"\nstop_rebound = \"{REBOUND}\"\nk_stop = \"4*ks\"\n"
    );
    let text = text
        .replace(spring, &stops)
        .replace("name = \"quarter_car\"", "name = \"quarter_car_stops\"");
    let dir = std::env::temp_dir().join(format!("vdyn-spectral-stops-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("quarter_car_stops.toml");
    std::fs::write(&path, text).unwrap();
    let abi = vdyn_jit::compile_file(&path).expect("the quarter car with stops compiles");
    let _ = std::fs::remove_dir_all(&dir);
    abi
}

#[test]
fn stop_contact_matches_the_closed_form_deflection() {
    let abi = quarter_car_with_stops();
    assert_eq!(abi.stops, ["spring"]);
    let p = ParamSet::new(abi).unwrap();
    // The kernel's gaps at the equilibrium are the travels.
    let mut gaps = [0.0; 2];
    abi.stop_gaps(p.equilibrium(), p.values(), &mut gaps)
        .unwrap();
    assert!(
        (gaps[0] - BUMP).abs() < 1e-15 && (gaps[1] - REBOUND).abs() < 1e-15,
        "{gaps:?}"
    );

    let qc = QuarterCar::of(&p);
    let sm = SpectralModel::new(&p).unwrap();
    for (class, kmh) in [(RoadClass::C, 40.0), (RoadClass::E, 100.0)] {
        let road = RoadSpectrum::of(&RoadSpec::new(class, 1)).unwrap();
        let v = kmh / 3.6;
        let cell = sm.cell(&road, v, None).unwrap();
        // σ² = ∫ |H(2πvn)|²·Gd(n) dn: Simpson's rule over ln n, 2·10⁵ intervals.
        let (a, b) = (road.band.0.ln(), road.band.1.ln());
        let m = 200_000;
        let h = (b - a) / m as f64;
        let var: f64 = (0..=m)
            .map(|i| {
                let n = (a + h * i as f64).exp();
                let w = match i {
                    0 => 1.0,
                    i if i == m => 1.0,
                    i if i % 2 == 1 => 4.0,
                    _ => 2.0,
                };
                w * h / 3.0 * n * qc.deflection(v * n).norm_sqr() * vdyn_road::gd(road.gd_n0, n)
            })
            .sum();
        let sigma = var.sqrt();
        let stop = &cell.stops[0];
        let want = normal_cdf(-BUMP / sigma) + normal_cdf(-REBOUND / sigma);
        eprintln!(
            "road {class:?} at {kmh} km/h: excursion σ {:.6e} m against {sigma:.6e} ({:.1e}), contact {:.6e} against {want:.6e}",
            stop.std,
            stop.std / sigma - 1.0,
            stop.contact_probability
        );
        // The spectral quadrature's error (its spacing follows the quarter car's well-damped
        // modes, ζ/3 ≈ 5 % in ln n) bounds the agreement, as against the road's own sum.
        assert!((stop.std / sigma - 1.0).abs() < 1e-4);
        let own = normal_cdf(-BUMP / stop.std) + normal_cdf(-REBOUND / stop.std);
        assert!((stop.contact_probability / own - 1.0).abs() < 1e-14);
        assert!((stop.contact_probability / want - 1.0).abs() < 1e-3);
        assert_eq!((stop.bump_gap, stop.rebound_gap), (gaps[0], gaps[1]));
        // The spring moves with the only axle.
        assert_eq!(stop.axles, [0]);
        assert_eq!(
            cell.axles[0].stop_contact_probability,
            stop.contact_probability
        );
    }
    // Road E at 100 km/h reaches the stops: flagged; road C at 40 km/h does not.
    let p_of = |class, kmh: f64| {
        let road = RoadSpectrum::of(&RoadSpec::new(class, 1)).unwrap();
        sm.cell(&road, kmh / 3.6, None).unwrap().stops[0].contact_probability
    };
    assert!(p_of(RoadClass::E, 100.0) > STOP_CONTACT_FLAG);
    assert!(p_of(RoadClass::C, 40.0) < STOP_CONTACT_FLAG);
    // A smooth model's classes share one pass: the scaled cell's probabilities are the
    // computed ones.
    let roads: Vec<RoadSpectrum> = [RoadClass::C, RoadClass::E]
        .iter()
        .map(|&k| RoadSpectrum::of(&RoadSpec::new(k, 1)).unwrap())
        .collect();
    let row = sm.cells(&roads, 100.0 / 3.6).unwrap();
    assert_eq!(row[1].iterations, 0, "scaled from road C");
    let direct = p_of(RoadClass::E, 100.0);
    assert!((row[1].stops[0].contact_probability / direct - 1.0).abs() < 1e-12);
}

#[test]
fn leaf_vehicle_stops_sit_at_their_travels_and_move_with_their_axles() {
    let abi = vdyn_kernels::MODELS
        .iter()
        .copied()
        .find(|m| m.name == "tractor_semitrailer_leaf")
        .unwrap();
    let p = ParamSet::new(abi).unwrap();
    let sm = SpectralModel::new(&p).unwrap();
    let road = RoadSpectrum::of(&RoadSpec::new(RoadClass::C, 1)).unwrap();
    let cell = sm.cell(&road, 60.0 / 3.6, None).unwrap();
    let (bump, rebound) = (
        p.get("leaf_bump_travel").unwrap(),
        p.get("leaf_rebound_travel").unwrap(),
    );
    assert_eq!(cell.stops.len(), abi.stops.len());
    for s in &cell.stops {
        eprintln!(
            "{}: gaps {:.4} {:.4}, σ {:.3e}, contact {:.2e}, axles {:?}",
            s.element, s.bump_gap, s.rebound_gap, s.std, s.contact_probability, s.axles
        );
        if s.element.starts_with("spring_") {
            // Every leaf spring: the leaf travels, on an axle.
            assert!((s.bump_gap - bump).abs() < 1e-12, "{}", s.element);
            assert!((s.rebound_gap - rebound).abs() < 1e-12, "{}", s.element);
            assert!(!s.axles.is_empty(), "{}", s.element);
        }
        if s.element.starts_with("rocker_stop_") {
            // An equalizer's rocker turns on a coordinate of its own: no tyre reads it.
            assert!(s.axles.is_empty(), "{}", s.element);
        }
        assert!(s.std > 0.0 && s.contact_probability >= 0.0);
    }
}
