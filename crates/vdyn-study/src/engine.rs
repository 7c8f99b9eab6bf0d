//! The study engine: every missing scenario in parallel, each written to the journal as
//! soon as it is done, so an interrupted study resumes where it stopped.
//!
//! Files in the study directory ([`StudyDir`], held for the run): `study.json` (the
//! configuration; resuming with a different one is an error) and the journals:
//! `scenarios.jsonl` and, of the shards of a sharded run, `shards/K-of-N.jsonl` (one line
//! per finished or failed scenario, in completion order, each with the configuration's
//! fingerprint: lines of another configuration are ignored and counted). A run reads every
//! journal and appends to its own, so a run without a shard over the shards' journals
//! computes only what none of them finished.
//!
//! A shard ([`StudyDir::open_shard`]) computes the scenarios its [`crate::Shard`] owns and
//! nothing else; it writes `study.json` when it is the first (under the directory's
//! configuration lock, so concurrent shards agree on one configuration) and never discards
//! results (`fresh` is refused).
//! Results are always re-read from the journal and put in the canonical scenario order, so
//! they are bit-identical whatever the thread count or interruption history: each scenario
//! is computed by one thread alone, from its key and the configuration only.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;

use crate::budget::{self, Estimate};
use crate::config::scenarios;
use crate::config::StudyConfig;
use crate::dir::StudyDir;
use crate::error::{ModelChanged, StudyError};
use crate::identity::{changed_models, ModelHashes, StoredStudy};
use crate::journal::{self, Journal, Loaded, ModelHashCounts};
use crate::key::ScenarioKey;
use crate::models::Catalog;
use crate::record::{FailureRecord, JournalLine, ScenarioRecord};
use crate::validate::check_rk4_steps;
use crate::variants::Variants;
use crate::verdict::{run_and_classify, Ladder, Rung};
use vdyn_lanes::Isa;
use vdyn_sim::ConfigError;
use vdyn_sim::Integrator;

pub use crate::dir::{JOURNAL_FILE, STUDY_FILE};

/// How to run a study.
#[derive(Debug, Default)]
pub struct RunOptions<'a> {
    /// Worker threads (`None`: one per CPU).
    pub threads: Option<usize>,
    /// Discard any previous results in the directory.
    pub fresh: bool,
    /// Compute at most this many new scenarios (the first ones missing, in canonical order).
    pub limit: Option<usize>,
    /// Set to stop starting new scenarios (running ones finish and are written).
    pub cancel: Option<&'a AtomicBool>,
    /// Refuse to start when the estimated wall time is longer, s (`None`: no limit).
    pub max_wall_s: Option<f64>,
    /// The SIMD lanes RK4 scenarios run in (`None`: the widest this CPU has). Every choice
    /// gives the same numbers.
    pub isa: Option<Isa>,
}

/// Observer of a running study (called from worker threads).
pub trait Progress: Sync {
    /// Before the work starts: the estimated cost of the scenarios to compute.
    fn estimated(&self, _estimate: &Estimate) {}
    /// Before the work starts: scenarios in total, and how many are already done.
    fn start(&self, _total: usize, _done: usize) {}
    /// A scenario finished (`error` is `None` on success).
    fn finished(&self, _key: &ScenarioKey, _error: Option<&str>) {}
}

/// A [`Progress`] that does nothing.
pub struct Quiet;
impl Progress for Quiet {}

/// The results of a study, in canonical scenario order.
#[derive(Debug)]
pub struct Outcome {
    /// The study directory.
    pub dir: PathBuf,
    /// The configuration (validated).
    pub config: StudyConfig,
    /// Its parameter variants, resolved for its models.
    pub variants: Variants,
    /// Finished scenarios.
    pub records: Vec<ScenarioRecord>,
    /// Failed scenarios.
    pub failures: Vec<FailureRecord>,
    /// Scenarios not done (interrupted, cancelled or beyond the limit).
    pub missing: Vec<ScenarioKey>,
    /// Scenarios computed by this run.
    pub computed: usize,
    /// Scenarios found done in the journal.
    pub reused: usize,
    /// Journal lines that were ignored (unreadable, or an unterminated last line).
    pub ignored_lines: usize,
    /// Journal lines of another configuration (another fingerprint, or none), ignored:
    /// their scenarios were computed from this configuration.
    pub foreign_lines: usize,
    /// Journal lines in another line format (written by an earlier vdyn, before the
    /// road-damage metrics) whose scenarios no line of this format has: ignored, their
    /// scenarios computed again by this run.
    pub other_format_lines: usize,
    /// Journal lines of a model that changed since they were computed (another content
    /// hash), by model: ignored, their scenarios computed again by this run.
    pub changed_lines: ModelHashCounts,
    /// The models whose content hash differs from the one `study.json` held: name, the
    /// stored hash (`None`: the study did not record one) and the hash now.
    pub changed_models: Vec<(String, Option<String>, String)>,
}

impl Outcome {
    /// True when every scenario finished.
    pub fn complete(&self) -> bool {
        self.failures.is_empty() && self.missing.is_empty()
    }
}

/// Whether `dir` holds a study, and if so, that it is the study `config`: the content
/// hashes of its models as stored (`None`: no study there).
fn stored_study(dir: &StudyDir, config: &StudyConfig) -> Result<Option<ModelHashes>, StudyError> {
    let path = dir.file(STUDY_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(StudyError::io(&path, e)),
    };
    let stored: StoredStudy =
        serde_json::from_str(&text).map_err(|e| StudyError::BadStudyFile {
            path: path.clone(),
            reason: e.to_string(),
        })?;
    match stored.config.first_difference(config) {
        Some((setting, stored, requested)) => Err(StudyError::Mismatch {
            dir: dir.path().to_path_buf(),
            setting,
            stored,
            requested,
        }),
        None => Ok(Some(stored.model_hashes)),
    }
}

/// Replace `study.json` atomically with `config` and the hashes of its models.
fn write_study(
    dir: &StudyDir,
    config: &StudyConfig,
    hashes: &ModelHashes,
) -> Result<(), StudyError> {
    let stored = StoredStudy {
        config: config.clone(),
        model_hashes: hashes.clone(),
    };
    let text = serde_json::to_string_pretty(&stored)
        .map_err(|e| StudyError::io(dir.file(STUDY_FILE), std::io::Error::other(e)))?;
    dir.write(STUDY_FILE, (text + "\n").as_bytes())?;
    Ok(())
}

/// Start the study `config` in `dir` from nothing: the journals go first (a journal
/// without its configuration is never read), then `study.json` is replaced atomically.
fn start_over(
    dir: &StudyDir,
    config: &StudyConfig,
    hashes: &ModelHashes,
) -> Result<(), StudyError> {
    dir.remove_journals()?;
    write_study(dir, config, hashes)
}

/// The content hash of every model of `config`, from `catalog`.
fn model_hashes(catalog: &Catalog, config: &StudyConfig) -> Result<ModelHashes, ConfigError> {
    config
        .models
        .iter()
        .map(|m| Ok((m.clone(), catalog.get(m)?.content_hash().to_string())))
        .collect()
}

/// What the journals of a directory hold.
#[derive(Default)]
struct Journals {
    /// The lines of every journal; an unterminated last line counts as unreadable.
    all: Loaded,
    /// The length of this run's own journal up to its last complete line.
    own_len: u64,
    /// True when this run's own journal ends in an unterminated line.
    own_truncated: bool,
}

/// Read every journal of `dir` ([`StudyDir::journals`]) for the configuration with
/// fingerprint `fingerprint` and the models of `models`.
fn read_journals(
    dir: &StudyDir,
    fingerprint: &str,
    models: &ModelHashes,
) -> Result<Journals, StudyError> {
    let own = dir.journal_path();
    let mut out = Journals::default();
    for path in dir.journals()? {
        let l = journal::read(&path, fingerprint, models)?;
        if path == own {
            (out.own_len, out.own_truncated) = (l.complete_len, l.truncated_tail);
        }
        out.all.lines.extend(l.lines);
        out.all.unreadable += l.unreadable + usize::from(l.truncated_tail);
        out.all.foreign += l.foreign;
        out.all.other_format.extend(l.other_format);
        for (model, n) in l.changed {
            *out.all.changed.entry(model).or_default() += n;
        }
    }
    Ok(out)
}

/// The journal's lines by scenario id (first line wins).
fn by_id(loaded: Loaded) -> HashMap<String, JournalLine> {
    let mut done = HashMap::new();
    for l in loaded.lines {
        done.entry(l.key().id()).or_insert(l);
    }
    done
}

/// Run (or resume) the study `config` of the models of `catalog` (e.g.
/// `vdyn_kernels::MODELS`, or the `MODELS` `vdyn_codegen::Builder` generated for a crate's
/// own specs) in `dir`. Nothing in `dir` changes before the configuration is validated (the RK4 step against every model's stability limit
/// included), compared with the stored one, and the work it asks for is estimated and
/// found to fit in memory and in `opts.max_wall_s` ([`budget`]).
pub fn run(
    catalog: &Catalog,
    dir: &StudyDir,
    config: &StudyConfig,
    opts: &RunOptions<'_>,
    progress: &dyn Progress,
) -> Result<Outcome, StudyError> {
    let mut config = config.clone();
    config.validate(catalog)?;
    check_rk4_steps(catalog, &config)?;
    let fingerprint = config.fingerprint();
    let journal_path = dir.journal_path();
    if let (Some(shard), true) = (dir.shard(), opts.fresh) {
        return Err(StudyError::Config(ConfigError::BadShard(format!(
            "shard {shard} with --fresh: a shard never discards the results of the others; start the whole study afresh without --shard, or use a new directory"
        ))));
    }
    // Held until the configuration is stored: concurrent shards agree on one.
    let config_lock = dir.config_lock()?;
    let hashes = model_hashes(catalog, &config)?;
    let stored = if opts.fresh {
        None
    } else {
        stored_study(dir, &config)?
    };
    let changed = stored
        .as_ref()
        .map(|s| changed_models(s, &hashes))
        .unwrap_or_default();
    let recorded_change = changed.iter().find(|(_, old, _)| old.is_some());
    if let (Some(shard), Some((model, Some(old), new))) = (dir.shard(), recorded_change) {
        // Shards of one study run one build of its models: never two versions of a model
        // into one directory.
        return Err(StudyError::ModelChanged(Box::new(ModelChanged {
            dir: dir.path().to_path_buf(),
            shard: shard.to_string(),
            model: model.clone(),
            stored: old.clone(),
            compiled: new.clone(),
        })));
    }
    let resumable = stored.is_some();
    let mut loaded = if resumable {
        read_journals(dir, &fingerprint, &hashes)?
    } else {
        Journals::default()
    };
    let ignored_lines = loaded.all.unreadable;
    let foreign_lines = loaded.all.foreign;
    let changed_lines = loaded.all.changed.clone();
    let (complete_len, truncated_tail) = (loaded.own_len, loaded.own_truncated);
    let old_format = std::mem::take(&mut loaded.all.other_format);
    let done = by_id(loaded.all);
    // Lines of an earlier format count only while no line of this one has their scenario
    // (once recomputed, the old lines stay in the journal but are not news).
    let other_format_lines = old_format
        .iter()
        .filter(|id| !done.contains_key(*id))
        .count();
    let variants = Variants::of(catalog, &config)?;
    let mut all = scenarios(&config, &variants);
    if let Some(shard) = dir.shard() {
        all = all
            .into_iter()
            .enumerate()
            .filter_map(|(i, k)| shard.owns(i).then_some(k))
            .collect();
    }
    let mut missing: Vec<&ScenarioKey> =
        all.iter().filter(|k| !done.contains_key(&k.id())).collect();
    let reused = all.len() - missing.len();
    if let Some(n) = opts.limit {
        missing.truncate(n);
    }
    let threads = opts.threads.unwrap_or_else(rayon::current_num_threads);
    let estimate = budget::study_estimate(catalog, &config, &missing, threads)?;
    budget::check(&estimate, Some(dir.path()), opts.max_wall_s)?;
    progress.estimated(&estimate);
    if !resumable {
        start_over(dir, &config, &hashes)?;
    } else {
        if !changed.is_empty() {
            write_study(dir, &config, &hashes)?;
        }
        if truncated_tail {
            journal::cut_tail(&journal_path, complete_len)?;
        }
    }
    drop(config_lock);
    progress.start(reused + missing.len(), reused);
    let journal = Journal::open(&journal_path, &fingerprint, &hashes)?;
    let write_error: Mutex<Option<StudyError>> = Mutex::new(None);
    let stop = AtomicBool::new(false);
    let computed = AtomicUsize::new(0);
    // One scenario's journal line is written at once; a write failure stops the work.
    let emit = |key: &ScenarioKey, line: JournalLine| {
        if let Err(e) = journal.append(&line) {
            stop.store(true, Ordering::SeqCst);
            let mut slot = write_error
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            slot.get_or_insert(e);
            return;
        }
        computed.fetch_add(1, Ordering::SeqCst);
        let err = match &line {
            JournalLine::Failed(f) => Some(f.error.as_str()),
            JournalLine::Done(_) => None,
        };
        progress.finished(key, err);
    };
    let go_on = || {
        let cancelled = opts.cancel.is_some_and(|c| c.load(Ordering::SeqCst));
        !cancelled && !stop.load(Ordering::SeqCst)
    };
    let isa = opts.isa.unwrap_or_else(Isa::best);
    let work = || -> Result<(), StudyError> {
        if config.integrator == Integrator::Rk4 {
            lanes_by_model(
                catalog,
                &config,
                &missing,
                estimate.threads,
                isa,
                &go_on,
                &emit,
            )?;
        } else {
            missing.par_iter().with_max_len(1).for_each(|key| {
                if go_on() {
                    emit(key, run_and_classify(catalog, &config, key));
                }
            });
        }
        Ok(())
    };
    match opts.threads {
        // No more threads than scenarios: the results do not depend on the count.
        Some(_) => rayon::ThreadPoolBuilder::new()
            .num_threads(estimate.threads)
            .build()
            .map_err(|e| StudyError::ThreadPool {
                threads: estimate.threads,
                reason: e.to_string(),
            })?
            .install(work)?,
        None => work()?,
    }
    drop(journal);
    if let Some(e) = write_error
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
    {
        return Err(e);
    }
    // Re-read everything from the journals: the results do not depend on which run
    // computed them.
    let done = by_id(read_journals(dir, &fingerprint, &hashes)?.all);
    let mut records = Vec::new();
    let mut failures = Vec::new();
    let mut still_missing = Vec::new();
    for k in all {
        match done.get(&k.id()) {
            Some(JournalLine::Done(r)) => records.push(r.clone()),
            Some(JournalLine::Failed(f)) => failures.push(f.clone()),
            None => still_missing.push(k),
        }
    }
    Ok(Outcome {
        dir: dir.path().to_path_buf(),
        config,
        variants,
        records,
        failures,
        missing: still_missing,
        computed: computed.into_inner(),
        reused,
        ignored_lines,
        foreign_lines,
        other_format_lines,
        changed_lines,
        changed_models: changed,
    })
}

/// Every scenario of `missing` in SIMD lanes: `threads` workers take scenarios from one
/// shared queue per model (models in their canonical order), each integrating as many at
/// once as its lanes hold; a lane that finishes takes the next scenario. Every scenario's
/// numbers are those it has alone (see `vdyn-lanes`), so neither the thread count nor the
/// company of a scenario changes the results.
///
/// Each queue holds its longest runs first. A diverged scenario climbs its [`Ladder`] of
/// finer steps in rounds: the scenarios that need a re-run at one rung are run together, in
/// lanes, once the round before has ended (a re-run no longer holds up the lanes of the
/// scenarios still running).
fn lanes_by_model<'k>(
    catalog: &Catalog,
    config: &StudyConfig,
    missing: &[&'k ScenarioKey],
    threads: usize,
    isa: Isa,
    go_on: &(dyn Fn() -> bool + Sync),
    emit: &(dyn Fn(&ScenarioKey, JournalLine) + Sync),
) -> Result<(), StudyError> {
    let position: HashMap<String, usize> = missing
        .iter()
        .enumerate()
        .map(|(i, k)| (k.id(), i))
        .collect();
    let mut round: Vec<Ladder<'k>> = missing.iter().map(|k| Ladder::new(config, k)).collect();
    while !round.is_empty() && go_on() {
        // One queue per model and rung (a rung is one configuration), in canonical order.
        let mut groups: Vec<(&str, usize, &StudyConfig, Vec<&'k ScenarioKey>)> = Vec::new();
        for l in &round {
            let (model, rung) = (l.key().model.as_str(), l.rung());
            match groups.iter_mut().find(|g| g.0 == model && g.1 == rung) {
                Some(g) => g.3.push(l.key()),
                None => groups.push((model, rung, l.config(), vec![l.key()])),
            }
        }
        let queues = groups
            .into_iter()
            .map(|(m, _, cfg, mut keys)| {
                // Longest first (a study's runs cover one distance, so the slow ones take
                // the most steps), so the lanes that run while the queue drains hold short
                // runs.
                keys.sort_by_key(|k| std::cmp::Reverse(cfg.record_steps(k.speed_kmh)));
                Ok((catalog.get(m)?, cfg.clone(), keys, AtomicUsize::new(0)))
            })
            .collect::<Result<Vec<_>, ConfigError>>()?;
        let waiting: Mutex<HashMap<String, Ladder<'k>>> = Mutex::new(
            std::mem::take(&mut round)
                .into_iter()
                .map(|l| (l.key().id(), l))
                .collect(),
        );
        let next: Mutex<Vec<Ladder<'k>>> = Mutex::new(Vec::new());
        rayon::scope(|s| {
            for _ in 0..threads.max(1) {
                s.spawn(|_| {
                    for (model, cfg, keys, taken) in &queues {
                        let mut take = std::iter::from_fn(|| {
                            if !go_on() {
                                return None;
                            }
                            keys.get(taken.fetch_add(1, Ordering::SeqCst)).copied()
                        });
                        let mut done = |key: &'k ScenarioKey, result| {
                            let ladder = lock(&waiting).remove(&key.id());
                            let Some(ladder) = ladder else { return };
                            match ladder.after(result) {
                                Rung::Decided(line) => emit(key, line),
                                Rung::Again(l) => lock(&next).push(*l),
                            }
                        };
                        model.run_lanes(cfg, &mut take, isa, &mut done, &|| !go_on());
                    }
                });
            }
        });
        round = next
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        // Canonical order, whichever thread finished first.
        round.sort_by_key(|l| position.get(&l.key().id()).copied());
    }
    Ok(())
}

/// The value behind `m`, also after a panic of another holder.
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
