//! Command-line interface: every subcommand and flag, with the embedded defaults.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

pub use crate::catalog::SpecArgs;

/// vdyn: heavy-vehicle vertical dynamics. Runs the dynamic-load study of Ha et al. (2022),
/// single simulations, the bump validation and benchmarks on the compiled-in models.
#[derive(Debug, Parser)]
#[command(name = "vdyn", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The DLC study: every axle of every model, baseline vs variant (by default the paper's
    /// leaf vs air), roads × speeds (× seeds), in parallel and resumable; writes dlc.csv,
    /// delta_dlc.csv, report.md and plots.
    Study(StudyCommand),
    /// What moves ΔDLC: every parameter with a range in the specs (and any --param) at
    /// each end alone, over roads A, C, E × 20, 60, 100 km/h by default; writes
    /// sensitivity.csv, report.md and a tornado chart, resumable like a study.
    #[command(
        mut_arg("out", |a| a.default_value("sensitivity")),
        mut_arg("roads", |a| a.default_value("A,C,E")),
        mut_arg("speeds", |a| a.default_value("20,60,100"))
    )]
    Sensitivity(SensitivityArgs),
    /// One run: the time series of every named output (deviation from static) as CSV.
    Simulate(SimulateArgs),
    /// The validation scenario (Section 4): a cosine bump under both wheels; ξ4, ξ4−z4
    /// and z̈4, optionally compared with measurements (Pearson r, error of the highest value).
    Bump(BumpArgs),
    /// The compiled-in models (and those of --spec files) with their sizes and content hashes.
    Models(ModelsArgs),
    /// Check spec files as --spec reads them (located errors and warnings; no build).
    Check(crate::cmd::check::CheckArgs),
    /// Measure ns per `derivatives` call and RK4 steps per second.
    Bench(BenchArgs),
    /// A model (compiled in, or a --spec file) as C source or an FMI 2.0 FMU (Model
    /// Exchange and Co-Simulation).
    Export(crate::cmd::export::ExportArgs),
    /// A study as a Slurm job array: writes OUT/slurm/ with the array (task i computes
    /// --shard i/N), a merge job that runs after every task succeeded, and submit.sh.
    Slurm(SlurmArgs),
}

/// The SIMD lanes RK4 scenarios run in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LanesArg {
    /// 8 lanes of AVX-512F.
    Avx512,
    /// 4 lanes of AVX2 and FMA.
    Avx2,
    /// One lane of portable code.
    Single,
}

impl LanesArg {
    /// The instruction set.
    pub fn isa(self) -> vdyn_sim::Isa {
        match self {
            LanesArg::Avx512 => vdyn_sim::Isa::Avx512,
            LanesArg::Avx2 => vdyn_sim::Isa::Avx2,
            LanesArg::Single => vdyn_sim::Isa::Single,
        }
    }
}

/// Road track model choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TracksArg {
    /// The same profile under both wheel paths.
    Identical,
    /// Independent profiles of the same class.
    Independent,
    /// Partially coherent profiles of an isotropic road (needs --track-width).
    Isotropic,
}

/// Integrator choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Classical RK4 with the fixed step --dt.
    Rk4,
    /// Adaptive Dormand–Prince 5(4) (--rtol, --atol), sampled every --dt.
    Dp45,
}

/// Integration settings shared by the simulating commands.
#[derive(Debug, Args, Clone)]
pub struct SimOpts {
    /// Integration step (RK4) or sample interval (DP45), s.
    #[arg(long, default_value_t = vdyn_study::DEFAULT_DT_S, allow_negative_numbers = true)]
    pub dt: f64,
    /// Time integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    pub integrator: IntegratorArg,
    /// Relative tolerance of dp45.
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    pub rtol: f64,
    /// Absolute tolerance of dp45 (m, rad and their rates).
    #[arg(long, default_value_t = 1e-9, allow_negative_numbers = true)]
    pub atol: f64,
    /// Runaway bound: largest distance of a length coordinate from equilibrium, m.
    #[arg(long, default_value_t = vdyn_sim::DEFAULT_RUNAWAY, allow_negative_numbers = true)]
    pub runaway: f64,
    /// Runaway bound: largest distance of an angle coordinate from equilibrium, rad.
    #[arg(long, default_value_t = vdyn_sim::DEFAULT_RUNAWAY_ANGLE, allow_negative_numbers = true)]
    pub runaway_angle: f64,
    /// Parameter override name=value, applied to every model that has it (repeatable),
    /// e.g. --set c_tyre=4000.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Refuse to start a run estimated to take longer than this, hours (the estimate
    /// measures this machine's step time before any work).
    #[arg(long, default_value_t = MAX_HOURS, allow_negative_numbers = true)]
    pub max_hours: f64,
}

/// A whole number, also written in scientific notation (`1e9`), with a message that says
/// what is expected.
pub fn whole<T: TryFrom<u64>>(s: &str) -> Result<T, String> {
    let t = s.trim();
    let n = t.parse::<u64>().ok().or_else(|| {
        let x: f64 = t.parse().ok()?;
        (x.fract() == 0.0 && (0.0..=u64::MAX as f64).contains(&x)).then_some(x as u64)
    });
    let n = n.ok_or_else(|| format!("expected a whole number ≥ 0 (e.g. 20 or 1e6), got `{s}`"))?;
    T::try_from(n).map_err(|_| format!("{n} is too large for this setting"))
}

/// Default of `--max-hours`.
pub const MAX_HOURS: f64 = 24.0;

/// Road and record settings shared by `study` and `simulate`.
#[derive(Debug, Args, Clone)]
pub struct RoadOpts {
    /// Road length = profile period = distance recorded, m.
    #[arg(long, default_value_t = vdyn_study::DEFAULT_LENGTH_M, allow_negative_numbers = true)]
    pub length: f64,
    /// Lower band limit of the road spectrum, cycles/m.
    #[arg(long, default_value_t = vdyn_study::BAND_N_MIN, allow_negative_numbers = true)]
    pub band_min: f64,
    /// Upper band limit of the road spectrum, cycles/m.
    #[arg(long, default_value_t = vdyn_study::BAND_N_MAX, allow_negative_numbers = true)]
    pub band_max: f64,
    /// Left/right track model.
    #[arg(long, value_enum, default_value_t = TracksArg::Identical)]
    pub tracks: TracksArg,
    /// Distance between the wheel paths for --tracks isotropic, m.
    #[arg(long, allow_negative_numbers = true)]
    pub track_width: Option<f64>,
    /// Discarded transient from the start, s (the road fades in during it).
    #[arg(long, default_value_t = vdyn_study::DEFAULT_TRANSIENT_S, allow_negative_numbers = true)]
    pub transient: f64,
    /// Fade-in time of the road, s.
    #[arg(long, default_value_t = vdyn_study::DEFAULT_RAMP_S, allow_negative_numbers = true)]
    pub ramp: f64,
}

/// `vdyn study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Output directory (created; an existing study there is resumed).
    #[arg(long, default_value = "study")]
    pub out: PathBuf,
    /// Models, comma separated (default: the paper's two vehicles, or with --spec the
    /// specs' models).
    #[arg(long, value_delimiter = ',')]
    pub models: Option<Vec<String>>,
    /// Specs compiled while the command runs.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// ISO 8608 road classes, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "A,B,C,D,E,F")]
    pub roads: Vec<String>,
    /// Speeds in km/h, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "20,30,40,50,60,70,80,90,100",
        allow_negative_numbers = true
    )]
    pub speeds: Vec<f64>,
    /// Number of road seeds (realisations per class).
    #[arg(long, default_value_t = 1, value_parser = whole::<u64>)]
    pub seeds: u64,
    /// First road seed.
    #[arg(long, default_value_t = 1, value_parser = whole::<u64>)]
    pub seed: u64,
    /// Batches per record for the batch-means standard error.
    #[arg(long, default_value_t = vdyn_dlc::DEFAULT_BATCHES, value_parser = whole::<usize>)]
    pub batches: usize,
    /// The reference model of ΔDLC, one of --models (default: the paper's leaf-spring
    /// vehicle when both of the paper's vehicles are studied, else no ΔDLC).
    #[arg(long, conflicts_with = "leaf")]
    pub baseline: Option<String>,
    /// The compared model of ΔDLC, one of --models (default: the paper's air-spring vehicle
    /// when both of the paper's vehicles are studied, else no ΔDLC).
    #[arg(long, conflicts_with = "air")]
    pub variant: Option<String>,
    /// The paper's name of --baseline (its leaf-spring vehicle).
    #[arg(long)]
    pub leaf: Option<String>,
    /// The paper's name of --variant (its air-spring vehicle).
    #[arg(long)]
    pub air: Option<String>,
    /// Compute only shard K of N (1 ≤ K ≤ N): every N-th scenario, into the same directory
    /// with a journal of its own, alongside the other shards; no tables. The same command
    /// without --shard then merges the shards' journals and writes the tables.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<vdyn_study::Shard>,
    /// Axles of the ΔDLC tables and plots, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "4,5,6")]
    pub axles: Vec<String>,
    /// Sweep a parameter over values, a scenario dimension: NAME=V1,V2,... (repeatable;
    /// several sweeps make a grid, the first varying slowest). Applied after --set to every
    /// model that has the parameter; the tables get a `variant` column and report.md one
    /// ΔDLC table per variant.
    #[arg(long = "sweep", value_name = "NAME=V1,V2,...")]
    pub sweep: Vec<vdyn_study::Sweep>,
    /// Worker threads (default: one per CPU; never more than the scenarios to compute).
    #[arg(long, value_parser = whole::<usize>)]
    pub threads: Option<usize>,
    /// SIMD lanes of the RK4 scenarios (default: the widest this CPU has; one not available
    /// falls back to it). Every choice gives the same numbers.
    #[arg(long, value_enum)]
    pub lanes: Option<LanesArg>,
    /// Discard previous results in the output directory.
    #[arg(long)]
    pub fresh: bool,
    /// Compute at most this many new scenarios, then write the tables (resume later).
    #[arg(long, value_parser = whole::<usize>)]
    pub limit: Option<usize>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print what the study would compute (scenarios by model, cells, parameter variants,
    /// seeds) and its estimated cost, then exit without running or writing anything.
    #[arg(long)]
    pub plan: bool,
    /// No progress bar.
    #[arg(long)]
    pub no_progress: bool,
    /// Road and record settings.
    #[command(flatten)]
    pub road: RoadOpts,
    /// Integration settings.
    #[command(flatten)]
    pub sim: SimOpts,
}

/// `vdyn study`: the study's flags and how DLC is computed.
#[derive(Debug, Args)]
pub struct StudyCommand {
    /// The study.
    #[command(flatten)]
    pub study: StudyArgs,
    /// How DLC is computed: `time` (every scenario simulated), `spectral` (each model
    /// linearised at its equilibrium, in the frequency domain; no simulation, seeds do not
    /// enter) or `both` (and a per-cell comparison in report.md). With `spectral` or `both`
    /// the tables get a first column `method`.
    #[arg(long, default_value = "time")]
    pub method: vdyn_study::Method,
}

/// `vdyn sensitivity`: the flags of `vdyn study` (other defaults for --out, --roads and
/// --speeds; no --sweep), and which parameters to perturb.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// The study whose ΔDLC is perturbed.
    #[command(flatten)]
    pub study: StudyArgs,
    /// Also perturb this parameter: NAME (the ends of its spec range) or NAME=LO,HI (these
    /// ends, in the spec's unit); repeatable.
    #[arg(long = "param", value_name = "NAME[=LO,HI]")]
    pub param: Vec<vdyn_study::ParamRequest>,
    /// Perturb only the --param parameters, not every ranged one.
    #[arg(long, requires = "param")]
    pub only: bool,
}

/// `vdyn simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Model name (see `vdyn models`; default with one --spec: its model).
    #[arg(long)]
    pub model: Option<String>,
    /// Specs compiled while the command runs.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// ISO 8608 road class.
    #[arg(long)]
    pub road: String,
    /// Speed, km/h.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: f64,
    /// Road seed.
    #[arg(long, default_value_t = 1, value_parser = whole::<u64>)]
    pub seed: u64,
    /// Output CSV file.
    #[arg(long, default_value = "run.csv")]
    pub out: PathBuf,
    /// Write every N-th step only.
    #[arg(long, default_value_t = 1, value_parser = whole::<u64>)]
    pub every: u64,
    /// Road and record settings.
    #[command(flatten)]
    pub road_opts: RoadOpts,
    /// Integration settings.
    #[command(flatten)]
    pub sim: SimOpts,
}

/// `vdyn bump`.
#[derive(Debug, Args)]
pub struct BumpArgs {
    /// Model name; it needs the outputs xi4, xi4_minus_z4, z4_acc and an axle "4" (default:
    /// the paper's air-sprung vehicle, or with one --spec its model).
    #[arg(long)]
    pub model: Option<String>,
    /// Specs compiled while the command runs.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// Speeds in km/h, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "10,20,30",
        allow_negative_numbers = true
    )]
    pub speeds: Vec<f64>,
    /// Bump height, m (the paper's 50 mm).
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub height: f64,
    /// Bump length along the road, m (not given in the paper: assumed).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub bump_length: f64,
    /// Time written before axle 4 reaches the bump, s.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub before: f64,
    /// Time written after axle 4 reaches the bump, s.
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    pub after: f64,
    /// Measured data to compare with: CSV with header speed_kmh,t,xi4,xi4_minus_z4,z4_acc.
    #[arg(long)]
    pub measured: Option<PathBuf>,
    /// Output CSV of the simulated series (same format as the measured file).
    #[arg(long, default_value = "bump.csv")]
    pub out: PathBuf,
    /// Integration settings.
    #[command(flatten)]
    pub sim: SimOpts,
}

/// `vdyn models`.
#[derive(Debug, Args)]
pub struct ModelsArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Specs compiled while the command runs (listed with the compiled-in models).
    #[command(flatten)]
    pub spec: SpecArgs,
}

/// `vdyn bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Only this model (default: every compiled-in model, or with --spec the specs' models).
    #[arg(long)]
    pub model: Option<String>,
    /// Specs compiled while the command runs.
    #[command(flatten)]
    pub spec: SpecArgs,
    /// `derivatives` calls to time per model.
    #[arg(long, default_value_t = 1_000_000, value_parser = whole::<u64>)]
    pub calls: u64,
    /// RK4 steps of a road run to time per model (per scenario in the batched loop).
    #[arg(long, default_value_t = 100_000, value_parser = whole::<u64>)]
    pub steps: u64,
    /// Runs of every measurement (the median and the spread are reported).
    #[arg(long, default_value_t = 5, value_parser = whole::<usize>)]
    pub repeats: usize,
    /// Print a JSON array, one object per model.
    #[arg(long)]
    pub json: bool,
    /// SIMD lanes of the lane-call and batched-loop measurements (default: the widest this
    /// CPU has; a model without them, such as a JIT model without AVX-512, falls back to
    /// its widest, reported in `isa`): compare kernels at one instruction set.
    #[arg(long, value_enum)]
    pub lanes: Option<LanesArg>,
    /// Refuse to start a bench estimated to take longer than this, hours.
    #[arg(long, default_value_t = MAX_HOURS, allow_negative_numbers = true)]
    pub max_hours: f64,
}

/// `vdyn slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// The study, with the flags of `vdyn study` (except --shard, --fresh, --limit and
    /// --threads, which the jobs set).
    #[command(flatten)]
    pub study: StudyArgs,
    /// Array tasks: the study is split into this many shards.
    #[arg(long, value_parser = whole::<usize>)]
    pub shards: usize,
    /// CPUs of each task, which are its worker threads.
    #[arg(long, default_value_t = 1, value_parser = whole::<usize>)]
    pub cpus_per_task: usize,
    /// Partition (queue) of the jobs (default: the cluster's default).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each job in Slurm's format: minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S.
    #[arg(long)]
    pub time: Option<String>,
    /// Memory of each job in Slurm's format: a whole number of megabytes, or with a K, M,
    /// G or T suffix (e.g. 4G).
    #[arg(long)]
    pub mem: Option<String>,
    /// Name of the jobs (the merge job adds `-merge`).
    #[arg(long, default_value = "vdyn-study")]
    pub job_name: String,
}
