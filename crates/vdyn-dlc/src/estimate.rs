//! Values with standard errors: across batches, across seeds, and paired differences.

use core::fmt;

use crate::DlcError;

/// An estimate and its standard error (one standard deviation of the estimate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Its standard error.
    pub stderr: f64,
}

impl fmt::Display for Estimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match f.precision() {
            Some(p) => write!(f, "{:.p$} ± {:.p$}", self.value, self.stderr),
            None => write!(f, "{} ± {}", self.value, self.stderr),
        }
    }
}

fn check(values: &[f64]) -> Result<(), DlcError> {
    if values.len() < 2 {
        return Err(DlcError::TooFewValues(values.len()));
    }
    match values.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(DlcError::NotFinite(v)),
        None => Ok(()),
    }
}

/// Sample mean of independent (or batch-mean) values with standard error `s/√K`
/// (`s`: sample standard deviation, ÷(K−1)). Use it for batch values of one record or for
/// one value per seed. At least 2 values.
pub fn mean_estimate(values: &[f64]) -> Result<Estimate, DlcError> {
    check(values)?;
    let k = values.len() as f64;
    let mean = values.iter().sum::<f64>() / k;
    let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
    Ok(Estimate {
        value: mean,
        stderr: (ss / (k - 1.0) / k).sqrt(),
    })
}

/// Combine estimates from independent records of equal weight: the mean value, with the
/// standard error propagated from each record's own, `√(Σ se_i²)/K`. Prefer
/// [`mean_estimate`] of the values when there are many records (≳ 10); this one when
/// there are few and each carries a batch-means standard error. At least 1 estimate.
pub fn combine(estimates: &[Estimate]) -> Result<Estimate, DlcError> {
    if estimates.is_empty() {
        return Err(DlcError::TooFewValues(0));
    }
    let k = estimates.len() as f64;
    let value = estimates.iter().map(|e| e.value).sum::<f64>() / k;
    let var: f64 = estimates.iter().map(|e| e.stderr * e.stderr).sum();
    if !(value.is_finite() && var.is_finite()) {
        return Err(DlcError::NotFinite(value + var));
    }
    Ok(Estimate {
        value,
        stderr: var.sqrt() / k,
    })
}

/// ΔDLC in percent (paper Eq. 24): `(leaf − air)/leaf·100`. Positive when the air
/// suspension loads the road less. NaN or infinite when `leaf` is 0.
pub fn delta_dlc_pct(leaf: f64, air: f64) -> f64 {
    (leaf - air) / leaf * 100.0
}

/// ΔDLC (%) from paired values — per batch of the same road realisation, or per seed —
/// with its standard error.
///
/// Ratio estimator: `R = Σ air_b / Σ leaf_b`, value `100·(1 − R)`; standard error by
/// linearisation from the paired residuals `r_b = air_b − R·leaf_b`:
/// `se = 100·s_r/(√B·mean(leaf))`. Fluctuations common to both suspensions (the same road
/// stretch excites both) cancel in `r_b`, so this is far smaller than the error of either
/// DLC alone. Identical inputs give exactly 0 ± 0.
pub fn paired_delta(leaf: &[f64], air: &[f64]) -> Result<Estimate, DlcError> {
    if leaf.len() != air.len() {
        return Err(DlcError::LengthMismatch {
            leaf: leaf.len(),
            air: air.len(),
        });
    }
    check(leaf)?;
    check(air)?;
    let b = leaf.len() as f64;
    let (sl, sa): (f64, f64) = (leaf.iter().sum(), air.iter().sum());
    if sl <= 0.0 {
        return Err(DlcError::NonPositiveReference(sl / b));
    }
    let r = sa / sl;
    let ss: f64 = leaf
        .iter()
        .zip(air)
        .map(|(l, a)| {
            let e = a - r * l;
            e * e
        })
        .sum();
    let se_r = (ss / (b - 1.0)).sqrt() / (b.sqrt() * sl / b);
    Ok(Estimate {
        value: 100.0 * (1.0 - r),
        stderr: 100.0 * se_r,
    })
}
