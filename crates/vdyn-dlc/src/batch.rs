//! One record split into contiguous batches, for the DLC and its standard error.

use crate::{mean_estimate, DlcError, Estimate, LoadStats};

/// Default number of batches per record. With 20 batches the standard error is itself
/// known to about ±16 % (`1/√(2(B−1))`); each batch of a 100–400 s record then spans
/// 5–20 s, several times the decay time `1/(ζω)` of the lightly damped body modes that
/// dominate the force's correlation (about 1 s for ζ = 0.1 at 1.5 Hz).
pub const DEFAULT_BATCHES: usize = 20;

/// Load statistics of a record, kept per contiguous batch of `batch_len` samples.
///
/// The DLC is taken from the whole record; its standard error by batch means: the DLC of
/// each complete batch, `se = sd(batch DLCs)/√B`. This holds when a batch is much longer
/// than the force's correlation time. Batch DLCs omit the variation of the mean between
/// batches, so they are slightly below the whole-record DLC; they are used only for the
/// spread. Samples after the last complete batch count in the total only.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchStats {
    batch_len: u64,
    done: Vec<LoadStats>,
    current: LoadStats,
}

impl BatchStats {
    /// Batches of `batch_len` samples (at least 2) for a channel with static load `f_static`.
    pub fn new(f_static: f64, batch_len: u64) -> Result<Self, DlcError> {
        if batch_len < 2 {
            return Err(DlcError::BadBatching {
                batch_len,
                batches: 0,
            });
        }
        Ok(BatchStats {
            batch_len,
            done: Vec::new(),
            current: LoadStats::new(f_static)?,
        })
    }

    /// `n_batches` (at least 2; [`DEFAULT_BATCHES`] is a good choice) equal batches of a
    /// record of `n_samples`, with room reserved so that pushing never reallocates.
    pub fn for_record(f_static: f64, n_samples: u64, n_batches: usize) -> Result<Self, DlcError> {
        let batch_len = n_samples / (n_batches.max(1) as u64);
        if n_batches < 2 || batch_len < 2 {
            return Err(DlcError::BadBatching {
                batch_len,
                batches: n_batches,
            });
        }
        let mut s = Self::new(f_static, batch_len)?;
        s.done.reserve_exact(n_batches);
        Ok(s)
    }

    /// Add one force sample, N.
    #[inline]
    pub fn push(&mut self, f: f64) {
        self.current.push(f);
        if self.current.count() == self.batch_len {
            self.done.push(self.current);
            self.current.clear();
        }
    }

    /// Add a stretch of samples accumulated elsewhere ([`crate::LaneLoad`]) from the start of
    /// a batch: a complete batch, or the record's last samples. The same statistics as
    /// pushing its samples one by one.
    pub fn push_batch(&mut self, s: LoadStats) -> Result<(), DlcError> {
        if self.current.count() > 0 || s.count() > self.batch_len || s.f_static() != self.f_static()
        {
            return Err(DlcError::BadBatching {
                batch_len: s.count(),
                batches: self.done.len(),
            });
        }
        if s.count() == self.batch_len {
            self.done.push(s);
        } else {
            self.current = s;
        }
        Ok(())
    }

    /// Static load of the channel, N.
    pub fn f_static(&self) -> f64 {
        self.current.f_static()
    }

    /// Samples per batch.
    pub fn batch_len(&self) -> u64 {
        self.batch_len
    }

    /// The complete batches.
    pub fn batches(&self) -> &[LoadStats] {
        &self.done
    }

    /// DLC of each complete batch.
    pub fn batch_dlcs(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.done.iter().map(LoadStats::dlc)
    }

    /// Statistics of the whole record.
    pub fn total(&self) -> LoadStats {
        let mut t = self.current;
        for b in &self.done {
            // All batches share the static load: merging cannot fail.
            let _ = t.merge(b);
        }
        t
    }

    /// Whole-record DLC `std(F)/F_static` with its batch-means standard error.
    /// Needs at least 2 complete batches.
    pub fn dlc(&self) -> Result<Estimate, DlcError> {
        let se = self.batch_estimate(LoadStats::dlc)?.stderr;
        Ok(Estimate {
            value: self.total().dlc(),
            stderr: se,
        })
    }

    /// Mean and batch-means standard error of any per-batch statistic, e.g.
    /// `|s| s.liftoff_fraction()`. Needs at least 2 complete batches.
    pub fn batch_estimate(&self, stat: impl Fn(&LoadStats) -> f64) -> Result<Estimate, DlcError> {
        let values: Vec<f64> = self.done.iter().map(stat).collect();
        mean_estimate(&values)
    }
}
