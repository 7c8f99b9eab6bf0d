//! Linearised modes: the quarter car against its closed form, and every mode of the paper's
//! vehicles printed and checked for damping (the undamped axle-mode trap of the model notes).

use std::f64::consts::PI;

use nalgebra::{DMatrix, Matrix4};
use vdyn_analysis::{modes, Mode};
use vdyn_kernels::{
    quarter_car, tractor_semitrailer_air, tractor_semitrailer_air_4axle, tractor_semitrailer_leaf,
    tractor_semitrailer_leaf_4axle, tractor_semitrailer_leaf_frame_dampers,
};
use vdyn_model::{LaneModel, ParamSet};

fn print_modes(name: &str, modes: &[Mode]) {
    println!("modes of {name}:");
    println!(
        "  {:>8} {:>8} {:>7}  {:<9} dominant coordinates",
        "f_n [Hz]", "f_d [Hz]", "zeta", "kind"
    );
    for m in modes {
        println!(
            "  {:8.3} {:8.3} {:7.4}  {:<9} {}",
            m.natural_hz,
            m.damped_hz,
            m.damping_ratio,
            m.kind(),
            m.dominant(0.1)
        );
    }
}

/// Every mode of a vehicle must have at least 1 % damping: a lightly damped mode makes the
/// DLC grow with record length (model notes, "a trap in the printed model").
fn assert_all_damped<M: LaneModel>() {
    let p = M::default_params();
    let ms = modes(&ParamSet::of::<M>(&p)).expect("modal analysis");
    print_modes(M::NAME, &ms);
    assert_eq!(
        ms.iter().filter(|m| m.damped_hz > 0.0).count() * 2
            + ms.iter().filter(|m| m.damped_hz == 0.0).count(),
        M::N_STATE
    );
    let weak: Vec<String> = ms
        .iter()
        .filter(|m| m.damping_ratio < 0.01)
        .map(|m| {
            format!(
                "{:.3} Hz zeta {:.4} ({})",
                m.natural_hz,
                m.damping_ratio,
                m.dominant(0.1)
            )
        })
        .collect();
    assert!(
        weak.is_empty(),
        "{}: modes with less than 1 % damping: {weak:?}",
        M::NAME
    );
}

#[test]
fn leaf_vehicle_modes_are_all_damped() {
    assert_all_damped::<tractor_semitrailer_leaf::Kernel>();
}

#[test]
fn leaf_vehicle_with_frame_dampers_modes_are_all_damped() {
    assert_all_damped::<tractor_semitrailer_leaf_frame_dampers::Kernel>();
}

#[test]
fn four_axle_leaf_variant_modes_are_all_damped() {
    assert_all_damped::<tractor_semitrailer_leaf_4axle::Kernel>();
}

#[test]
fn air_vehicle_modes_are_all_damped() {
    assert_all_damped::<tractor_semitrailer_air::Kernel>();
}

#[test]
fn four_axle_variant_modes_are_all_damped() {
    assert_all_damped::<tractor_semitrailer_air_4axle::Kernel>();
}

fn qc_param(p: &quarter_car::Params, name: &str) -> f64 {
    p.get(name)
        .unwrap_or_else(|| panic!("quarter car has parameter {name}"))
}

#[test]
fn quarter_car_undamped_frequencies_match_closed_form() {
    let mut p = quarter_car::Params::new();
    p.set("cs", 0.0).unwrap();
    p.set("ct", 0.0).unwrap();
    let (ms, mu, ks, kt) = (
        qc_param(&p, "ms"),
        qc_param(&p, "mu"),
        qc_param(&p, "ks"),
        qc_param(&p, "kt"),
    );
    // det(K - w^2 M) = 0: ms*mu*w^4 - (ks*mu + (ks + kt)*ms)*w^2 + ks*kt = 0
    let b = ks * mu + (ks + kt) * ms;
    let disc = (b * b - 4.0 * ms * mu * ks * kt).sqrt();
    let w_body = ((b - disc) / (2.0 * ms * mu)).sqrt() / (2.0 * PI);
    let w_hop = ((b + disc) / (2.0 * ms * mu)).sqrt() / (2.0 * PI);
    let found = modes(&ParamSet::of::<quarter_car::Kernel>(&p)).unwrap();
    print_modes("quarter_car (undamped)", &found);
    assert_eq!(found.len(), 2);
    assert!(
        (found[0].natural_hz - w_body).abs() < 1e-7 * w_body,
        "{} vs {w_body}",
        found[0].natural_hz
    );
    assert!(
        (found[1].natural_hz - w_hop).abs() < 1e-7 * w_hop,
        "{} vs {w_hop}",
        found[1].natural_hz
    );
    assert!(found.iter().all(|m| m.damping_ratio.abs() < 1e-6));
    assert_eq!(found[0].participation[0].0, "sprung.z");
    assert_eq!(found[1].participation[0].0, "wheel.z");
}

#[test]
fn quarter_car_damped_modes_match_hand_state_space() {
    let p = quarter_car::Params::new();
    let (ms, mu, ks, cs, kt, ct) = (
        qc_param(&p, "ms"),
        qc_param(&p, "mu"),
        qc_param(&p, "ks"),
        qc_param(&p, "cs"),
        qc_param(&p, "kt"),
        qc_param(&p, "ct"),
    );
    // x = [zs, zu, vs, vu]
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -ks / ms, ks / ms, -cs / ms, cs / ms,
        ks / mu, -(ks + kt) / mu, cs / mu, -(cs + ct) / mu,
    );
    let a = DMatrix::from_iterator(4, 4, a.iter().copied());
    let mut hand: Vec<_> = a
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|l| l.im > 0.0)
        .collect();
    hand.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    let found = modes(&ParamSet::of::<quarter_car::Kernel>(&p)).unwrap();
    print_modes("quarter_car", &found);
    assert_eq!(found.len(), 2);
    for (m, l) in found.iter().zip(&hand) {
        let zeta = -l.re / l.norm();
        assert!((m.natural_hz - l.norm() / (2.0 * PI)).abs() < 1e-7 * m.natural_hz);
        assert!(
            (m.damping_ratio - zeta).abs() < 1e-7,
            "{} vs {zeta}",
            m.damping_ratio
        );
    }
}
