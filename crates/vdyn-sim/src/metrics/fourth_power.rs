//! The fourth-power-law load of each axle: `mean(F⁴)/F_static⁴` over the record.
//!
//! The AASHO road test (1958–60) found pavement wear to grow with about the fourth power of
//! the axle load; applied to the dynamic tire force, the damage an axle does over a road is
//! in proportion to the mean of `F⁴`, so against its static load it does
//! `mean((F/F_static)⁴)` times the damage of the same axle rolling without dynamic load
//! (Cebon 1999, "Handbook of Vehicle–Road Interaction", Sections 9.3 and 10.2). For
//! Gaussian forces this is Eisenmann's `1 + 6s² + 3s⁴` of the DLC `s`
//! ([`super::gaussian_fourth_moment`]).

use vdyn_model::Real;

use super::{gaussian_fourth_moment, keep, Measure, Metric, Scope, Setup};

/// The metric.
pub(super) const METRIC: Metric = Metric {
    name: "fourth_power",
    unit: "1",
    description: "fourth-power-law load: mean((F/F_static)^4) of the axle force over the record \
                  (AASHO road test; Cebon 1999); 1 without dynamic load",
    scope: Scope::Axle,
    measure: Measure::Sample,
    gaussian: Some(gaussian_fourth_moment),
    bytes_per_sample: 0.0,
};

/// One record's: per axle `1/F_static` and the sum of `(F/F_static)⁴`.
#[derive(Debug)]
pub(super) struct Record {
    inv_static: Vec<f64>,
    sums: Vec<f64>,
}

impl Record {
    pub(super) fn new(setup: &Setup<'_>) -> Self {
        Record {
            inv_static: setup.static_axles.iter().map(|f| 1.0 / f).collect(),
            sums: vec![0.0; setup.static_axles.len()],
        }
    }

    /// Per axle, the mean over `samples`.
    pub(super) fn finish(&self, samples: u64) -> Vec<f64> {
        let n = samples as f64;
        self.sums.iter().map(|s| s / n).collect()
    }
}

/// The records of every lane, in vectors.
#[derive(Debug)]
pub(super) struct Lanes<R> {
    inv_static: Vec<R>,
    sums: Vec<R>,
}

impl<R: Real> Lanes<R> {
    pub(super) fn new(axles: usize) -> Self {
        Lanes {
            inv_static: vec![R::from(0.0); axles],
            sums: vec![R::from(0.0); axles],
        }
    }

    /// Lane `i` continues `r`.
    pub(super) fn enter(&mut self, i: usize, r: &Record) {
        for (v, &x) in self.inv_static.iter_mut().zip(&r.inv_static) {
            v.set_lane(i, x);
        }
        for (v, &x) in self.sums.iter_mut().zip(&r.sums) {
            v.set_lane(i, x);
        }
    }

    /// One sample of the axle forces `axles`, in the lanes where `live` is 1.
    #[inline(always)]
    pub(super) fn push(&mut self, axles: &[R], live: R) {
        for ((sum, &inv), &f) in self.sums.iter_mut().zip(&self.inv_static).zip(axles) {
            let r = f * inv;
            let r2 = r * r;
            *sum = keep(live, *sum + r2 * r2, *sum);
        }
    }

    /// Lane `i`'s sums into `r`.
    pub(super) fn leave(&self, i: usize, r: &mut Record) {
        for (x, v) in r.sums.iter_mut().zip(&self.sums) {
            *x = v.lane(i);
        }
    }
}
