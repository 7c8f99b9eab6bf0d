//! Bounds on the work a run asks for: memory and time estimated before any work starts,
//! refused with the estimate when they cannot fit.
//!
//! - **Time**: steps per scenario (`transient/dt + L/v/dt`) times the cost of one step,
//!   measured on this machine with the run's own model, parameters and integrator (the
//!   faster of two runs of 1 000 samples on a flat road, with outputs, DLC statistics and
//!   metrics: a few milliseconds; RK4 in full lanes of the widest instruction set, as the
//!   study runs it, `vdyn_sim::batch::lane_step_cost`, and counted by the share of a vector
//!   a thread's scenarios fill), divided by the threads. DP45 takes more steps on rough
//!   roads, so its estimate is a lower bound; the re-runs of diverged scenarios are not in
//!   it (measured: the default study's estimate is 0.85-0.9× its CPU time).
//! - **Memory**: per worker thread the roads of its scenarios (one per SIMD lane of the
//!   widest instruction set for RK4, [`roads_per_thread`]; of each, both tracks, the
//!   transform's bins and twiddles: 56 bytes per profile sample, [`ROAD_BYTES_PER_SAMPLE`]),
//!   as many records' road-damage metric storage (`vdyn_sim::metric_bytes_per_sample` per
//!   recorded sample) and a stack; per scenario its key and its result, held twice while
//!   the journal is re-read (every axle with its batch DLCs), and its journal line. Compared with the memory
//!   available (`MemAvailable` of `/proc/meminfo`, or a cgroup's limit when smaller).
//! - **Disk**: the journal lines and tables the run adds, or the file a `simulate` writes,
//!   compared with the free space of the file system (`statvfs`, on Unix).
//! - **Threads** are never more than the scenarios to compute (results do not depend on
//!   the thread count).

use std::path::Path;

use vdyn_model::ParamSet;

use crate::models::Catalog;

use crate::config::StudyConfig;
use crate::key::ScenarioKey;
use crate::models::model_axles;
use vdyn_sim::{
    metric_bytes_per_sample, sig, step_cost, ConfigError, Integrator, Num, SimSettings,
};

/// Peak bytes per road-profile sample while a road is generated and driven: two tracks of
/// (height, slope) pairs, the transform's bins and its twiddles (`2·16 + 16 + 8`).
pub const ROAD_BYTES_PER_SAMPLE: f64 = 56.0;
/// Bytes reserved per worker thread for its stack (the Rust default).
pub const STACK_BYTES: f64 = 2.0 * 1024.0 * 1024.0;
/// Bytes of one scenario's key and bookkeeping in memory.
const KEY_BYTES: f64 = 160.0;
/// Bytes of one axle's result in memory, besides its batch DLCs: 160, and its map of two
/// road-damage metrics (two B-tree entries with their names) 200.
const AXLE_BYTES: f64 = 360.0;
/// Bytes of one axle's result in the journal, besides its batch DLCs (JSON text): 260, and
/// its metrics (`"metrics":{"fourth_power":…,"stress_factor":…}`) 90; the vehicle's
/// aggregate force is within the key's bytes.
const AXLE_TEXT_BYTES: f64 = 350.0;
/// Bytes of one number in the journal (JSON text).
const NUMBER_TEXT_BYTES: f64 = 22.0;
/// Bytes of one axle's rows in the tables (`dlc.csv`, `delta_dlc.csv`, `report.md`: 200;
/// `metrics.csv`: two rows of 80).
const TABLE_ROW_BYTES: f64 = 360.0;
/// Estimated wall time above which a run is announced with its estimate, s.
pub const ANNOUNCE_S: f64 = 60.0;

/// The estimated cost of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Scenarios (or runs) to compute.
    pub scenarios: u64,
    /// Worker threads that will run.
    pub threads: usize,
    /// Integration steps (samples) in total.
    pub steps: f64,
    /// Measured time of one step, s (the mean over the models).
    pub step_s: f64,
    /// Estimated wall time, s.
    pub wall_s: f64,
    /// Estimated peak memory, bytes.
    pub memory_bytes: f64,
    /// Estimated disk space the run adds, bytes.
    pub disk_bytes: f64,
    /// True when the time is a lower bound (DP45).
    pub at_least: bool,
}

impl std::fmt::Display for Estimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} scenario(s), {} integration steps at ≈ {} µs each: {}{} on {} thread(s), ≈ {} of memory, ≈ {} of disk",
            self.scenarios,
            Num(sig(self.steps, 3)),
            Num(sig(self.step_s * 1e6, 2)),
            if self.at_least { "at least " } else { "≈ " },
            duration(self.wall_s),
            self.threads,
            bytes(self.memory_bytes),
            bytes(self.disk_bytes)
        )
    }
}

/// `45 s`, `12 min`, `3.2 h`, `41 days`, `2.1e6 years`.
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{} s", Num(sig(s, 2)))
    } else if s < 7200.0 {
        format!("{} min", Num(sig(s / 60.0, 2)))
    } else if s < 3.0 * 86400.0 {
        format!("{} h", Num(sig(s / 3600.0, 2)))
    } else if s < 1000.0 * 86400.0 {
        format!("{} days", Num(sig(s / 86400.0, 2)))
    } else {
        format!("{} years", Num(sig(s / (365.25 * 86400.0), 2)))
    }
}

/// `512 MB`, `3.2 GB`, `2.7e5 TB`.
pub fn bytes(b: f64) -> String {
    if b < 1e9 {
        format!("{} MB", Num(sig(b / 1e6, 2)))
    } else if b < 1e12 {
        format!("{} GB", Num(sig(b / 1e9, 2)))
    } else {
        format!("{} TB", Num(sig(b / 1e12, 2)))
    }
}

/// The memory this process may still use, bytes: `MemAvailable` of `/proc/meminfo`, or
/// the cgroup's `memory.max − memory.current` when that is smaller; `None` elsewhere.
pub fn available_memory() -> Option<f64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        t.lines()
            .find_map(|l| l.strip_prefix("MemAvailable:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
            .map(|kb| kb * 1024.0)
    });
    let cgroup = || -> Option<f64> {
        let read = |f: &str| -> Option<f64> {
            std::fs::read_to_string(format!("/sys/fs/cgroup/{f}"))
                .ok()?
                .trim()
                .parse()
                .ok()
        };
        Some(read("memory.max")? - read("memory.current").unwrap_or(0.0))
    };
    match (meminfo, cgroup()) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// The space free for this user on the file system of `dir` (which must exist), bytes;
/// `None` where it cannot be asked.
pub fn free_disk(dir: &Path) -> Option<f64> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        let path = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
        let mut st = std::mem::MaybeUninit::<libc::statvfs>::uninit();
        // SAFETY: `path` is a NUL-terminated string and `st` points to writable memory of
        // the size of `statvfs`, which the call fills completely when it returns 0.
        let st = unsafe {
            if libc::statvfs(path.as_ptr(), st.as_mut_ptr()) != 0 {
                return None;
            }
            st.assume_init()
        };
        #[allow(clippy::unnecessary_cast)] // the field types differ between platforms
        Some(st.f_bavail as f64 * st.f_frsize as f64)
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        None
    }
}

/// Bytes one scenario adds on disk: its journal line and its rows of the tables.
fn disk_bytes(axles: usize, batches: usize) -> f64 {
    let (a, b) = (axles as f64, batches as f64);
    KEY_BYTES + a * (AXLE_TEXT_BYTES + NUMBER_TEXT_BYTES * b) + a * TABLE_ROW_BYTES
}

/// Bytes of one scenario's result: in memory (twice while the journal is re-read) and as
/// its journal line (read whole).
fn result_bytes(axles: usize, batches: usize) -> f64 {
    let (a, b) = (axles as f64, batches as f64);
    KEY_BYTES + 2.0 * a * (AXLE_BYTES + 8.0 * b) + a * (AXLE_TEXT_BYTES + NUMBER_TEXT_BYTES * b)
}

/// The largest axle count of the models of `c`.
fn max_axles(catalog: &Catalog, c: &StudyConfig) -> Result<usize, ConfigError> {
    let mut n = 0;
    for m in &c.models {
        n = n.max(model_axles(catalog, m)?.len());
    }
    Ok(n)
}

/// Refuse a study of `c`'s models, roads and speeds with `seeds` seeds whose results alone
/// cannot fit in memory; checked before the list of seeds is built.
pub fn check_scenario_count(
    catalog: &Catalog,
    c: &StudyConfig,
    seeds: u64,
) -> Result<(), ConfigError> {
    let Some(available) = available_memory() else {
        return Ok(());
    };
    let per = result_bytes(max_axles(catalog, c)?, c.batches);
    let variants = c.variants.len().max(1);
    let shape = (c.models.len() * variants * c.roads.len() * c.speeds_kmh.len()) as f64;
    let n = shape * seeds as f64;
    if n * per <= available {
        return Ok(());
    }
    let fit = (available / per).floor();
    Err(ConfigError::OverBudget(format!(
        "{} seed(s) make {} scenarios ({} models × {variants} parameter variants × {} roads × {} speeds × {} seeds), whose results alone need ≈ {} of memory; {} are available, enough for {} scenarios: use --seeds {} or fewer",
        seeds,
        Num(n),
        c.models.len(),
        c.roads.len(),
        c.speeds_kmh.len(),
        seeds,
        bytes(n * per),
        bytes(available),
        Num(fit),
        ((fit / shape).floor() as u64).max(1)
    )))
}

/// The roads a worker thread holds at once: one per lane of the widest SIMD instruction set
/// of this CPU for RK4 (the lanes of a vector each run a scenario), one for DP45.
pub fn roads_per_thread(c: &StudyConfig) -> usize {
    match c.integrator {
        Integrator::Rk4 => vdyn_lanes::Isa::best().lanes(),
        Integrator::Dp45 { .. } => 1,
    }
}

/// The estimated cost of computing `todo` (scenarios of `c`) on `threads` threads.
pub fn study_estimate(
    catalog: &Catalog,
    c: &StudyConfig,
    todo: &[&ScenarioKey],
    threads: usize,
) -> Result<Estimate, ConfigError> {
    let threads = threads.clamp(1, todo.len().max(1));
    let mut steps = 0.0;
    let mut cpu_s = 0.0;
    let mut costs = Vec::new();
    let Some(&first) = todo.first() else {
        return Ok(Estimate {
            scenarios: 0,
            threads,
            steps: 0.0,
            step_s: 0.0,
            wall_s: 0.0,
            memory_bytes: 0.0,
            disk_bytes: 0.0,
            at_least: false,
        });
    };
    let probe = c.sim_settings(first.speed_kmh)?;
    // RK4 runs in lanes, whose step costs a whole vector however few of its lanes are busy:
    // with fewer scenarios per thread than lanes, each costs the vector's share it fills.
    let lanes = roads_per_thread(c) as f64;
    let per_thread = (todo.len() as f64 / threads as f64).ceil();
    let occupancy = lanes / per_thread.clamp(1.0, lanes);
    for m in &c.models {
        let cost = catalog.get(m)?.step_cost(c, &probe)?;
        let Some(cost) = cost.map(|s| s * occupancy) else {
            continue;
        };
        costs.push(cost);
        for k in todo.iter().filter(|k| &k.model == m) {
            let n = c.sim_settings(k.speed_kmh)?;
            let s = (n.transient_steps() + n.record_steps()) as f64;
            steps += s;
            cpu_s += s * cost;
        }
    }
    let samples = todo
        .iter()
        .filter_map(|k| {
            let class = crate::config::parse_road(&k.road).ok()?;
            c.road_spec(class, k.seed).sampling().ok()
        })
        .map(|s| s.samples as f64)
        .fold(0.0, f64::max);
    let recorded = todo
        .iter()
        .map(|k| c.record_steps(k.speed_kmh) as f64)
        .fold(0.0, f64::max);
    let axles = max_axles(catalog, c)?;
    let roads = roads_per_thread(c) as f64;
    let per_run = ROAD_BYTES_PER_SAMPLE * samples + metric_bytes_per_sample() * recorded;
    let memory_bytes = threads as f64 * (roads * per_run + STACK_BYTES)
        + todo.len() as f64 * result_bytes(axles, c.batches);
    Ok(Estimate {
        scenarios: todo.len() as u64,
        threads,
        steps,
        step_s: costs.iter().sum::<f64>() / costs.len().max(1) as f64,
        wall_s: cpu_s / threads as f64,
        memory_bytes,
        disk_bytes: todo.len() as f64 * disk_bytes(axles, c.batches),
        at_least: c.integrator != Integrator::Rk4,
    })
}

/// The estimated cost of one run of `M` with parameters `p` and settings `s` that keeps
/// `bytes_per_sample` bytes of every recorded sample in memory and writes
/// `disk_per_sample` bytes of it to a file.
pub fn run_estimate(
    p: &ParamSet,
    s: &SimSettings,
    bytes_per_sample: f64,
    disk_per_sample: f64,
) -> Estimate {
    let steps = (s.transient_steps() + s.record_steps()) as f64;
    let step_s = step_cost(p, s).unwrap_or(0.0);
    Estimate {
        scenarios: 1,
        threads: 1,
        steps,
        step_s,
        wall_s: steps * step_s,
        memory_bytes: STACK_BYTES + s.record_steps() as f64 * bytes_per_sample,
        disk_bytes: s.record_steps() as f64 * disk_per_sample,
        at_least: s.integrator != Integrator::Rk4,
    }
}

/// Refuse an estimate that needs more memory than is available, more disk than is free
/// where its files go (`dir`, when given), or more time than `max_wall_s` (when given).
pub fn check(e: &Estimate, dir: Option<&Path>, max_wall_s: Option<f64>) -> Result<(), ConfigError> {
    if let Some(available) = available_memory() {
        if e.memory_bytes > available {
            return Err(ConfigError::OverBudget(format!(
                "this run needs {e}, but {} of memory are available: use fewer --threads, a shorter --length or fewer scenarios",
                bytes(available)
            )));
        }
    }
    if let Some((dir, free)) = dir.and_then(|d| free_disk(d).map(|f| (d, f))) {
        if e.disk_bytes > free {
            return Err(ConfigError::OverBudget(format!(
                "this run needs {e}, but {} has {} free: free space, write elsewhere, or write less (--every N for simulate, fewer scenarios for a study)",
                dir.display(),
                bytes(free)
            )));
        }
    }
    if let Some(limit) = max_wall_s {
        if e.wall_s > limit {
            return Err(ConfigError::OverBudget(format!(
                "this run would take {e}, beyond the limit of {} (--max-hours): use a larger --dt, a shorter --length, fewer scenarios, compute part of it now with --limit N (the study resumes), or raise --max-hours",
                duration(limit)
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_sizes_read_well() {
        assert_eq!(duration(18.0), "18 s");
        assert_eq!(duration(1500.0), "25 min");
        assert_eq!(duration(47.0 * 3600.0), "47 h");
        assert_eq!(duration(312.0 * 86400.0), "310 days");
        assert_eq!(bytes(5.12e8), "510 MB");
        assert_eq!(bytes(3.2e14), "320 TB");
    }

    #[test]
    fn every_lane_holds_a_road_in_the_memory_estimate() {
        let Ok(catalog) = Catalog::new(vdyn_kernels::MODELS) else {
            panic!("the shipped models are a catalog");
        };
        let rk4 = StudyConfig::default();
        let variants = match crate::variants::Variants::of(&catalog, &rk4) {
            Ok(v) => v,
            Err(e) => panic!("{e}"),
        };
        let keys = crate::config::scenarios(&rk4, &variants);
        let todo: Vec<&ScenarioKey> = keys.iter().take(4).collect();
        let samples = |c: &StudyConfig| match c.road_spec(vdyn_road::RoadClass::C, 1).sampling() {
            Ok(s) => s.samples as f64,
            Err(e) => panic!("{e}"),
        };
        let road = ROAD_BYTES_PER_SAMPLE * samples(&rk4);
        let memory = |c: &StudyConfig| match study_estimate(&catalog, c, &todo, 2) {
            Ok(e) => e.memory_bytes,
            Err(e) => panic!("{e}"),
        };
        let lanes = vdyn_lanes::Isa::best().lanes() as f64;
        let rk4_memory = memory(&rk4);
        assert!(
            rk4_memory >= 2.0 * lanes * road,
            "{rk4_memory} for {lanes} lanes"
        );
        let mut dp45 = rk4.clone();
        dp45.integrator = Integrator::Dp45 {
            rtol: 1e-6,
            atol: 1e-9,
        };
        let dp45_memory = memory(&dp45);
        assert!(
            (2.0 * road..2.0 * road + 1e8).contains(&dp45_memory),
            "{dp45_memory}"
        );
    }

    #[test]
    fn a_result_costs_kilobytes() {
        // Six axles, 20 batches: the default study's records.
        let b = result_bytes(6, 20);
        assert!((3e3..2e4).contains(&b), "{b}");
    }
}
