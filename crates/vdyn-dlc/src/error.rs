//! Why a statistic cannot be formed.

use core::fmt;

/// An invalid input to a DLC statistic.
#[derive(Clone, Debug, PartialEq)]
pub enum DlcError {
    /// The static load is not finite and positive.
    BadStaticLoad(f64),
    /// Two accumulators with different static loads were merged.
    StaticLoadMismatch {
        /// Static load of the receiver, N.
        left: f64,
        /// Static load of the other, N.
        right: f64,
    },
    /// A batch length below 2 samples, or a record too short for the batches asked.
    BadBatching {
        /// Samples per batch that would result.
        batch_len: u64,
        /// Batches asked for (0 when not applicable).
        batches: usize,
    },
    /// Fewer than two values (batches or records) to estimate an uncertainty from.
    TooFewValues(usize),
    /// Paired value lists differ in length.
    LengthMismatch {
        /// Leaf-spring values.
        leaf: usize,
        /// Air-spring values.
        air: usize,
    },
    /// A value is NaN or infinite.
    NotFinite(f64),
    /// The reference (leaf) values average to zero or less.
    NonPositiveReference(f64),
}

impl fmt::Display for DlcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DlcError::BadStaticLoad(v) => {
                write!(f, "static load must be finite and positive, got {v} N")
            }
            DlcError::StaticLoadMismatch { left, right } => write!(
                f,
                "cannot merge load statistics with different static loads ({left} N and {right} N)"
            ),
            DlcError::BadBatching { batch_len, batches } => write!(
                f,
                "batches need at least 2 samples each and at least 2 batches \
                 (got {batches} batches of {batch_len} samples)"
            ),
            DlcError::TooFewValues(n) => write!(
                f,
                "need at least 2 values to estimate a standard error, got {n}"
            ),
            DlcError::LengthMismatch { leaf, air } => write!(
                f,
                "paired lists differ in length: {leaf} leaf values, {air} air values"
            ),
            DlcError::NotFinite(v) => write!(f, "value is not finite: {v}"),
            DlcError::NonPositiveReference(v) => {
                write!(
                    f,
                    "leaf-spring reference DLC must be positive, got mean {v}"
                )
            }
        }
    }
}

impl std::error::Error for DlcError {}
