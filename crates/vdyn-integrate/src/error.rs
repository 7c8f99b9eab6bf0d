//! Why an integration stopped.

use core::fmt;

/// An integration failure. Every variant names the model time at which it happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrateError {
    /// A state component became NaN or infinite.
    NonFiniteState {
        /// Time of the offending state, s.
        t: f64,
        /// Index of the first non-finite component.
        index: usize,
    },
    /// The right-hand side returned NaN or infinity at a finite state.
    NonFiniteDerivative {
        /// Time of the evaluation, s.
        t: f64,
        /// Index of the first non-finite component.
        index: usize,
    },
    /// The step size needed to meet the tolerances fell below the resolution of `t`.
    StepSizeUnderflow {
        /// Time reached, s.
        t: f64,
        /// Step size that was rejected, s.
        h: f64,
    },
    /// The step limit of one call was reached before its end time.
    TooManySteps {
        /// Time reached, s.
        t: f64,
        /// The limit (accepted plus rejected steps).
        steps: u64,
    },
    /// A start or end time is not finite, or the end lies before the start.
    InvalidTime {
        /// Current time, s.
        t: f64,
        /// Requested end time, s.
        t_end: f64,
    },
    /// A fixed step size is not finite and positive.
    InvalidStep {
        /// The step size, s.
        h: f64,
    },
    /// An integrator option is out of range.
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for IntegrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::NonFiniteState { t, index } => {
                write!(f, "state component {index} became non-finite at t = {t} s")
            }
            IntegrateError::NonFiniteDerivative { t, index } => write!(
                f,
                "right-hand side component {index} is non-finite at t = {t} s (state finite)"
            ),
            IntegrateError::StepSizeUnderflow { t, h } => write!(
                f,
                "step size underflow at t = {t} s: h = {h:e} s is below the resolution of t \
                 (stiff or discontinuous right-hand side, or tolerances too tight)"
            ),
            IntegrateError::TooManySteps { t, steps } => {
                write!(f, "step limit of {steps} steps reached at t = {t} s")
            }
            IntegrateError::InvalidTime { t, t_end } => write!(
                f,
                "cannot integrate from t = {t} s to t = {t_end} s: times must be finite and non-decreasing"
            ),
            IntegrateError::InvalidStep { h } => {
                write!(f, "step size must be finite and positive, got {h}")
            }
            IntegrateError::InvalidOption { name, value } => {
                write!(f, "integrator option `{name}` out of range: {value}")
            }
        }
    }
}

impl std::error::Error for IntegrateError {}

/// Index of the first non-finite entry.
#[inline]
pub(crate) fn first_non_finite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}
