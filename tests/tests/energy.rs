//! Energy balance: with every damping coefficient zero and the road flat, the total
//! mechanical energy (kinetic + gravitational + elastic, emitted by the generator) is
//! conserved over 10 s of free vibration; with damping it only decreases. Plus the observed
//! convergence order of RK4 on a generated kernel.

use std::ops::ControlFlow;

use vdyn_integrate::integrate_fixed;
use vdyn_kernels::{
    quarter_car, rigid_truck, tractor_semitrailer_air, tractor_semitrailer_leaf,
    tractor_semitrailer_leaf_4axle,
};
use vdyn_model::{Model, Vector};

/// RK4 step of the energy checks: 1/100 of the fastest period (the 35 Hz equalizer modes).
const H_ENERGY: f64 = 1e-4;

/// Integrate free vibration from the equilibrium displaced by `kick` (coordinate name,
/// offset) with RK4 at step `h` for `t_end`; returns (energy at start, energies along the way).
fn free_vibration<M: Model>(
    p: &M::Params,
    kick: &[(&str, f64)],
    h: f64,
    t_end: f64,
) -> (f64, Vec<f64>) {
    let mut x = M::equilibrium(p);
    for (name, dq) in kick {
        let k = M::coordinate_names()
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("{} has no coordinate {name}", M::NAME));
        x.as_mut()[k] += dq;
    }
    let u = M::Input::zeros();
    let e0 = M::energy(&x, &u, p);
    let mut energies = Vec::new();
    let steps = (t_end / h).round() as u64;
    integrate_fixed(
        |t, x: &M::State, dx: &mut M::State| M::derivatives(t, x, &u, p, dx),
        0.0,
        x,
        h,
        steps,
        |_, x| {
            energies.push(M::energy(x, &u, p));
            ControlFlow::Continue(())
        },
    )
    .expect("free vibration integrates");
    (e0, energies)
}

fn without_damping<M: Model>(names: &[&str]) -> M::Params {
    let mut p = M::default_params();
    for n in names {
        M::set_param(&mut p, n, 0.0)
            .unwrap_or_else(|e| panic!("{}: cannot zero {n}: {e}", M::NAME));
    }
    p
}

/// Energy drift relative to the energy the kick put in.
fn drift<M: Model>(p: &M::Params, kick: &[(&str, f64)]) -> f64 {
    let e_eq = M::energy(&M::equilibrium(p), &M::Input::zeros(), p);
    let (e0, es) = free_vibration::<M>(p, kick, H_ENERGY, 10.0);
    let worst = es.iter().fold(0.0_f64, |m, e| m.max((e - e0).abs()));
    worst / (e0 - e_eq)
}

#[test]
fn quarter_car_conserves_energy_without_damping() {
    let p = without_damping::<quarter_car::Kernel>(&["cs", "ct"]);
    let d = drift::<quarter_car::Kernel>(&p, &[("sprung.z", 0.02), ("wheel.z", -0.005)]);
    println!("quarter car: relative energy drift {d:e}");
    assert!(d < 1e-8, "drift {d:e}");
}

#[test]
fn leaf_vehicle_conserves_energy_without_damping() {
    type M = tractor_semitrailer_leaf::Kernel;
    let p = without_damping::<M>(&["K1", "K23", "K_t", "c_tyre", "c_pivot"]);
    // Small enough that no tire lifts off and no stop is reached: the motion stays smooth.
    let kick = [
        ("tractor.z", 0.01),
        ("trailer.pitch", 0.002),
        ("axle_5.z", 0.003),
        ("rocker_45L.angle", 0.005),
        ("tractor.roll", 0.005),
    ];
    let d = drift::<M>(&p, &kick);
    println!("leaf vehicle: relative energy drift {d:e}");
    assert!(d < 1e-7, "drift {d:e}");
}

#[test]
fn air_vehicle_conserves_energy_without_damping() {
    type M = tractor_semitrailer_air::Kernel;
    // kt_loss and mu_air zero the orifice and laminar losses of the air column.
    let p = without_damping::<M>(&["K1", "K23", "K_t", "c_tyre", "kt_loss", "mu_air"]);
    let kick = [
        ("tractor.z", 0.01),
        ("trailer.pitch", 0.002),
        ("axle_6.z", 0.003),
        ("air_4L.internal", 0.003),
    ];
    let d = drift::<M>(&p, &kick);
    println!("air vehicle: relative energy drift {d:e}");
    assert!(d < 1e-7, "drift {d:e}");
}

#[test]
fn four_axle_leaf_vehicle_conserves_energy_without_damping() {
    type M = tractor_semitrailer_leaf_4axle::Kernel;
    let p = without_damping::<M>(&["K1", "K23", "K_t", "c_tyre", "c_pivot"]);
    let kick = [
        ("tractor.z", 0.01),
        ("trailer.pitch", 0.002),
        ("axle_7.z", 0.003),
        ("rocker_67R.angle", 0.005),
    ];
    let d = drift::<M>(&p, &kick);
    println!("4-axle leaf vehicle: relative energy drift {d:e}");
    assert!(d < 1e-7, "drift {d:e}");
}

#[test]
fn rigid_truck_conserves_energy_without_damping() {
    type M = rigid_truck::Kernel;
    // The parts' parameters carry the uses' prefixes: rear_kt_loss, rear_mu_air.
    let p = without_damping::<M>(&["c_front", "c_rear", "c_tyre", "rear_kt_loss", "rear_mu_air"]);
    let kick = [
        ("truck.z", 0.01),
        ("truck.pitch", 0.002),
        ("front_axle_1.z", 0.003),
        ("rear_air_2L.internal", 0.003),
        ("truck.roll", 0.003),
    ];
    let d = drift::<M>(&p, &kick);
    println!("rigid truck: relative energy drift {d:e}");
    assert!(d < 1e-7, "drift {d:e}");
}

#[test]
fn damping_only_dissipates() {
    type M = tractor_semitrailer_air::Kernel;
    let p = M::default_params();
    let (e0, es) = free_vibration::<M>(&p, &[("tractor.z", 0.02), ("axle_4.z", 0.005)], 5e-4, 5.0);
    let mut last = e0;
    for e in es {
        assert!(
            e <= last + 1e-9 * e0.abs(),
            "energy rose from {last} to {e}"
        );
        last = e;
    }
}

#[test]
fn rk4_converges_at_fourth_order_on_a_generated_kernel() {
    // Linear regime of the quarter car (no lift-off): error against a fine reference.
    let p = quarter_car::Params::new();
    let run = |h: f64| {
        let mut x = quarter_car::Kernel::equilibrium(&p);
        x[0] += 0.02;
        let u = [0.0; 2];
        let sol = integrate_fixed(
            |t, x: &[f64; 4], dx: &mut [f64; 4]| quarter_car::derivatives(t, x, &u, p.values(), dx),
            0.0,
            x,
            h,
            (1.0 / h).round() as u64,
            |_, _| ControlFlow::Continue(()),
        )
        .unwrap();
        sol.x
    };
    let reference = run(1e-5);
    let err = |h: f64| {
        let x = run(h);
        (0..4)
            .map(|k| (x[k] - reference[k]).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(4e-3), err(2e-3));
    let order = (e1 / e2).log2();
    println!("quarter car RK4: errors {e1:e}, {e2:e}, observed order {order:.2}");
    assert!((3.8..4.2).contains(&order), "observed order {order}");
}
