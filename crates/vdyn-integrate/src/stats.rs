//! Work counters and the result of a run.

use core::ops::AddAssign;

/// Work done by an integrator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (adaptive methods only).
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

impl AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.rhs_evals += o.rhs_evals;
    }
}

/// Where a driver stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<S> {
    /// Final time, s.
    pub t: f64,
    /// Final state.
    pub x: S,
    /// Work done.
    pub stats: Stats,
    /// True when the observer asked to stop before the end.
    pub stopped: bool,
}
