//! The fourth-power-law load of each axle: `mean(F⁴)/F_static⁴` over the record.
//!
//! The AASHO road test (1958–60) found pavement wear to grow with about the fourth power of
//! the axle load; applied to the dynamic tire force, the damage an axle does over a road is
//! in proportion to the mean of `F⁴`, so against its static load it does
//! `mean((F/F_static)⁴)` times the damage of the same axle rolling without dynamic load
//! (Cebon 1999, "Handbook of Vehicle–Road Interaction", Sections 9.3 and 10.2). For
//! Gaussian forces this is Eisenmann's `1 + 6s² + 3s⁴` of the DLC `s`
//! ([`super::gaussian_fourth_moment`]).

use super::{gaussian_fourth_moment, Accumulator, Measure, Metric, Sample, Scope, Setup};

/// The metric.
pub(super) const METRIC: Metric = Metric {
    name: "fourth_power",
    unit: "1",
    description: "fourth-power-law load: mean((F/F_static)^4) of the axle force over the record \
                  (AASHO road test; Cebon 1999); 1 without dynamic load",
    scope: Scope::Axle,
    measure: Measure::Sample(start),
    gaussian: Some(gaussian_fourth_moment),
    bytes_per_sample: 0.0,
};

/// Per axle, `1/F_static` and the sum of `(F/F_static)⁴`.
struct FourthPower {
    inv_static: Vec<f64>,
    sums: Vec<f64>,
    samples: u64,
}

fn start(setup: &Setup<'_>) -> Box<dyn Accumulator> {
    Box::new(FourthPower {
        inv_static: setup.static_axles.iter().map(|f| 1.0 / f).collect(),
        sums: vec![0.0; setup.static_axles.len()],
        samples: 0,
    })
}

impl Accumulator for FourthPower {
    #[inline]
    fn push(&mut self, s: &Sample<'_>) {
        for ((sum, &inv), &f) in self.sums.iter_mut().zip(&self.inv_static).zip(s.axles) {
            let r = f * inv;
            let r2 = r * r;
            *sum += r2 * r2;
        }
        self.samples += 1;
    }

    fn finish(&mut self, _dlc: &[f64]) -> Vec<f64> {
        let n = self.samples as f64;
        self.sums.iter().map(|s| s / n).collect()
    }
}
