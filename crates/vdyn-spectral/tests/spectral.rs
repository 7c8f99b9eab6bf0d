//! The spectral method against closed forms: the quarter car's transfer function, the
//! orifice law's equivalent damping, and the quadrature against the road's own sum.

mod common;

use common::QuarterCar;
use vdyn_model::{ModelAbi, ParamSet};
use vdyn_road::{RoadClass, RoadSpec};
use vdyn_spectral::{Grid, RoadSpectrum, SpectralModel};

fn model(name: &str) -> &'static ModelAbi {
    vdyn_kernels::MODELS
        .iter()
        .copied()
        .find(|m| m.name == name)
        .expect("a shipped model")
}

fn params(name: &str) -> ParamSet {
    ParamSet::new(model(name)).expect("defaults")
}

#[test]
fn quarter_car_matches_its_closed_form_transfer_function() {
    let p = params("quarter_car");
    let qc = QuarterCar::of(&p);
    let sm = SpectralModel::new(&p).unwrap();
    assert!(sm.linear().nonsmooth().is_empty());
    let freqs: Vec<f64> = (0..=60)
        .map(|k| 0.05 * 10f64.powf(k as f64 / 20.0))
        .collect();
    let h = sm.axle_transfer(&[], 20.0, &freqs);
    let mut worst = 0.0f64;
    for (f, got) in freqs.iter().zip(&h[0]) {
        let want = qc.tyre_force(*f);
        worst = worst.max((got - want).norm() / want.norm());
    }
    eprintln!(
        "quarter car: largest relative error {worst:e} over {} frequencies",
        freqs.len()
    );
    assert!(worst <= 1e-10, "largest relative error {worst:e}");
}

#[test]
fn orifice_damping_is_linearised_to_its_gaussian_expectation() {
    let p = params("tractor_semitrailer_air");
    let sm = SpectralModel::new(&p).unwrap();
    let lin = sm.linear();
    let m = p.model();
    // One air column per trailer air spring, each found by its non-smooth rate.
    assert_eq!(lin.nonsmooth().len(), 6, "{:?}", lin.nonsmooth());
    for &k in lin.nonsmooth() {
        assert!(k >= m.n_coord, "a rate");
        assert!(
            m.coordinates[k - m.n_coord].ends_with("internal"),
            "{}",
            lin.state_name(k)
        );
    }
    let get = |n: &str| p.get(n).expect(n);
    let (kzb, beta, clam, mass) = (get("K_zb"), get("beta"), get("C_lam"), get("M_air"));
    for sigma in [0.01, 0.1, 0.5] {
        let k = lin.nonsmooth()[0];
        let (col, _) = lin.equivalent_columns(k, sigma);
        // E|s|^(β−1) for s ~ N(0, σ²): σ^p·2^(p/2)·Γ((p+1)/2)/√π, p = β − 1 = 0.8.
        let p08 = beta - 1.0;
        let gamma_09 = 1.068_628_702_119_319_4;
        let e = sigma.powf(p08) * 2f64.powf(p08 / 2.0) * gamma_09 / core::f64::consts::PI.sqrt();
        let want = -(clam + kzb * beta * e) / mass;
        let got = col[k];
        assert!(
            ((got - want) / want).abs() < 2e-4,
            "σ = {sigma}: {got} against {want}"
        );
    }
}

#[test]
fn quadrature_matches_the_roads_own_sum_of_sinusoids() {
    // The time-domain road is Σ √(2·Gd(n_i)·Δn)·cos(...) at n_i = i/L: a linear model's
    // variance over one period is Σ |H(n_i)|²·Gd(n_i)·Δn. The spectral grid must agree.
    for name in ["tractor_semitrailer_leaf", "tractor_semitrailer_air"] {
        let p = params(name);
        let sm = SpectralModel::new(&p).unwrap();
        let mut spec = RoadSpec::new(RoadClass::C, 1);
        (spec.n_min, spec.n_max) = (0.011, 2.83);
        let road = RoadSpectrum::of(&spec).unwrap();
        let s = spec.sampling().unwrap();
        let sum = Grid {
            nodes: (s.i_min..=s.i_max).map(|i| i as f64 * s.dn).collect(),
            weights: vec![s.dn; s.i_max - s.i_min + 1],
        };
        for speed_kmh in [20.0, 100.0] {
            let v = speed_kmh / 3.6;
            let cell = sm.cell(&road, v, None).unwrap();
            let sigma = cell.rms();
            let exact = sm.axle_variances(&sigma, &road, v, &sum).unwrap();
            for (a, e) in cell.axles.iter().zip(&exact) {
                let rel = (a.std_n / e.sqrt() - 1.0).abs();
                eprintln!(
                    "{name} {speed_kmh} km/h axle {}: DLC {:.5}, {rel:.1e} from the sum of {} sinusoids ({} nodes, {} iterations)",
                    a.axle, a.dlc, sum.nodes.len(), cell.nodes, cell.iterations
                );
                assert!(
                    rel < 1e-4,
                    "{name} {speed_kmh} km/h axle {}: {rel:e} ({} nodes)",
                    a.axle,
                    cell.nodes
                );
            }
        }
    }
}

#[test]
fn table_finds_the_cells_one_cell_at_a_time_finds() {
    // The table starts each fixed point from its neighbours'; the cells are the same to the
    // fixed point's tolerance (the quadrature depends on the speed and band only).
    let p = params("tractor_semitrailer_air");
    let sm = SpectralModel::new(&p).unwrap();
    let roads: Vec<RoadSpectrum> = [RoadClass::A, RoadClass::C, RoadClass::E]
        .iter()
        .map(|&k| RoadSpectrum::of(&RoadSpec::new(k, 1)).unwrap())
        .collect();
    let speeds = [30.0 / 3.6, 60.0 / 3.6, 90.0 / 3.6];
    let table = sm.table(&roads, &speeds).unwrap();
    let (mut worst, mut alone_iterations, mut table_iterations) = (0.0f64, 0, 0);
    for (row, &v) in table.iter().zip(&speeds) {
        for (cell, road) in row.iter().zip(&roads) {
            let alone = sm.cell(road, v, None).unwrap();
            alone_iterations += alone.iterations;
            table_iterations += cell.iterations;
            for (a, b) in cell.axles.iter().zip(&alone.axles) {
                worst = worst.max((a.dlc / b.dlc - 1.0).abs());
            }
        }
    }
    eprintln!(
        "table against single cells: largest relative DLC difference {worst:.1e}, \
         {table_iterations} iterations against {alone_iterations}"
    );
    assert!(worst < 1e-5, "{worst:e}");
    assert!(table_iterations < alone_iterations);
}

#[test]
fn every_shipped_model_has_cells() {
    // The reference's Schur decomposition and a cell for every shipped model (the 4-axle
    // air vehicle's complex Schur iteration does not converge: its real one does).
    let road = RoadSpectrum::of(&RoadSpec::new(RoadClass::C, 1)).unwrap();
    for m in vdyn_kernels::MODELS {
        let p = ParamSet::new(m).expect("defaults");
        let sm = SpectralModel::new(&p).unwrap_or_else(|e| panic!("{}: {e}", m.name));
        let cell = sm.cell(&road, 60.0 / 3.6, None).unwrap();
        assert!(
            cell.axles.iter().all(|a| a.dlc > 0.0 && a.dlc.is_finite()),
            "{}",
            m.name
        );
    }
}
