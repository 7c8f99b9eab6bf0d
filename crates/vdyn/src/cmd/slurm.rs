//! `vdyn slurm`: a study as a Slurm job array, for a cluster whose nodes share the file
//! system of the study directory and can run this `vdyn` binary.
//!
//! Writes into `OUT/slurm/`:
//! - `shards.sbatch`: an array of N tasks; task `i` runs `vdyn study … --shard i/N`, which
//!   computes its deterministic 1/N of the scenarios into `OUT` with a journal of its own;
//! - `merge.sbatch`: the same study without `--shard`, started when every task succeeded
//!   (`--dependency=afterok`): it reads the shards' journals, computes only what no shard
//!   finished (nothing, normally), and writes the tables and plots, byte-identical to a
//!   single-machine run;
//! - `submit.sh`: submits both and writes the two job ids to `OUT/slurm/jobs`.
//!
//! The study flags are checked here, as `vdyn study` would check them, so a mistake is
//! reported now rather than from the queue.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use vdyn_study::{atomic, check_rk4_steps, scenarios, Variants};

use crate::cli::SlurmArgs;
use crate::error::CliError;

/// The flags of `vdyn slurm` that are not study flags (each takes a value).
const OWN_FLAGS: [&str; 6] = [
    "--shards",
    "--cpus-per-task",
    "--partition",
    "--time",
    "--mem",
    "--job-name",
];

/// Write the scripts of `a`; `argv` are the command's arguments after `slurm`.
pub fn run(a: &SlurmArgs, argv: &[OsString]) -> Result<(), CliError> {
    let s = &a.study;
    for (given, flag, why) in [
        (s.shard.is_some(), "--shard", "each array task sets its own"),
        (s.fresh, "--fresh", "a task must not discard the others' results; start afresh with `vdyn study --fresh` or use a new --out"),
        (s.limit.is_some(), "--limit", "a cluster run computes the whole study"),
        (s.threads.is_some(), "--threads", "each task runs --cpus-per-task threads"),
    ] {
        if given {
            return Err(CliError::Usage(format!("vdyn slurm: leave out {flag}: {why}")));
        }
    }
    if a.cpus_per_task == 0 {
        return Err(CliError::Usage("--cpus-per-task must be at least 1".into()));
    }
    let models = crate::catalog::with_specs(&s.spec)?;
    let c = crate::cmd::study::config(s, &models)?;
    check_rk4_steps(&models.catalog, &c)?;
    let total = scenarios(&c, &Variants::of(&models.catalog, &c)?).len();
    if a.shards == 0 || a.shards > total {
        return Err(CliError::Usage(format!(
            "--shards {}: the study has {total} scenarios, so use 1 to {total} shards",
            a.shards
        )));
    }
    if let Some(t) = &a.time {
        check_time(t)?;
    }
    if let Some(m) = &a.mem {
        check_mem(m)?;
    }
    for (flag, v) in [
        ("--partition", a.partition.as_deref()),
        ("--job-name", Some(&a.job_name[..])),
    ] {
        if let Some(v) = v {
            check_name(flag, v)?;
        }
    }
    let jobs = Jobs::new(a, argv)?;
    let folder = jobs.out.join("slurm");
    std::fs::create_dir_all(&folder).map_err(|e| CliError::Write {
        path: folder.clone(),
        source: e,
    })?;
    for (name, text) in [
        ("shards.sbatch", jobs.shards_script(a)),
        ("merge.sbatch", jobs.merge_script(a)),
        ("submit.sh", jobs.submit_script(a)),
    ] {
        let path = folder.join(name);
        atomic::write(&path, text.as_bytes()).map_err(|e| CliError::Write {
            path: path.clone(),
            source: e,
        })?;
        eprintln!("wrote {}", path.display());
    }
    eprintln!(
        "{total} scenarios in {} shards of ≈ {} each; submit with: sh {}",
        a.shards,
        total.div_ceil(a.shards),
        folder.join("submit.sh").display()
    );
    Ok(())
}

/// What the scripts need: absolute paths and the study's own arguments.
struct Jobs {
    vdyn: PathBuf,
    cwd: PathBuf,
    out: PathBuf,
    /// The study flags as given, shell-quoted, without those of `vdyn slurm` itself.
    study: String,
    /// Extra flags every job adds (those not given).
    quiet: &'static str,
}

impl Jobs {
    fn new(a: &SlurmArgs, argv: &[OsString]) -> Result<Self, CliError> {
        let here = |what: &str, e: std::io::Error| {
            CliError::Usage(format!("vdyn slurm: cannot find {what}: {e}"))
        };
        let vdyn = std::env::current_exe().map_err(|e| here("this vdyn binary", e))?;
        let cwd = std::env::current_dir().map_err(|e| here("the working directory", e))?;
        let out = cwd.join(&a.study.out);
        for (what, p) in [
            ("the vdyn binary", &vdyn),
            ("the working directory", &cwd),
            ("--out", &out),
        ] {
            plain_path(what, p)?;
        }
        let mut study = Vec::new();
        let mut args = argv.iter();
        while let Some(arg) = args.next() {
            let text = arg.to_str().ok_or_else(|| {
                CliError::Usage(format!(
                    "vdyn slurm: the argument {arg:?} is not UTF-8 text"
                ))
            })?;
            if OWN_FLAGS.contains(&text) {
                args.next();
                continue;
            }
            if OWN_FLAGS
                .iter()
                .any(|f| text.strip_prefix(f).is_some_and(|r| r.starts_with('=')))
            {
                continue;
            }
            study.push(sh_quote(text));
        }
        Ok(Jobs {
            vdyn,
            cwd,
            out,
            study: study.join(" "),
            quiet: if a.study.no_progress {
                ""
            } else {
                " --no-progress"
            },
        })
    }

    /// The `#SBATCH` lines every job has.
    fn header(&self, a: &SlurmArgs, name: &str, output: &str) -> String {
        let mut h = format!(
            "#!/bin/bash\n#SBATCH --job-name={name}\n#SBATCH --cpus-per-task={}\n#SBATCH --chdir={}\n#SBATCH --output={}\n",
            a.cpus_per_task,
            self.cwd.display(),
            self.out.join("slurm").join(output).display()
        );
        for (flag, v) in [
            ("partition", &a.partition),
            ("time", &a.time),
            ("mem", &a.mem),
        ] {
            if let Some(v) = v {
                h += &format!("#SBATCH --{flag}={v}\n");
            }
        }
        h
    }

    fn shards_script(&self, a: &SlurmArgs) -> String {
        format!(
            "{}#SBATCH --array=1-{n}\n# Written by `vdyn slurm`: task i computes shard i/{n} of the study in {out}.\nset -eu\nexec {vdyn} study {study} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --threads \"$SLURM_CPUS_PER_TASK\"{quiet}\n",
            self.header(a, &a.job_name, "shard-%a.out"),
            n = a.shards,
            out = self.out.display(),
            vdyn = sh_quote(&self.vdyn.to_string_lossy()),
            study = self.study,
            quiet = self.quiet,
        )
    }

    fn merge_script(&self, a: &SlurmArgs) -> String {
        format!(
            "{}# Written by `vdyn slurm`: after every shard, the tables and plots of the study in {out}.\nset -eu\nexec {vdyn} study {study} --threads \"$SLURM_CPUS_PER_TASK\"{quiet}\n",
            self.header(a, &format!("{}-merge", a.job_name), "merge.out"),
            out = self.out.display(),
            vdyn = sh_quote(&self.vdyn.to_string_lossy()),
            study = self.study,
            quiet = self.quiet,
        )
    }

    fn submit_script(&self, a: &SlurmArgs) -> String {
        format!(
            "#!/bin/sh\n# Written by `vdyn slurm`: submits the {n} shards of the study in {out} as one job array,\n# and the merge to run once every shard succeeded.\nset -eu\nhere=$(cd \"$(dirname \"$0\")\" && pwd)\narray=$(sbatch --parsable \"$here/shards.sbatch\")\narray=${{array%%;*}}\nmerge=$(sbatch --parsable --dependency=afterok:\"$array\" \"$here/merge.sbatch\")\nmerge=${{merge%%;*}}\necho \"$array $merge\" > \"$here/jobs\"\necho \"submitted job array $array ({n} shards) and merge job $merge; logs in $here\"\n",
            n = a.shards,
            out = self.out.display(),
        )
    }
}

/// `text` quoted for the shell, as one word.
fn sh_quote(text: &str) -> String {
    if !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+@%".contains(c))
    {
        return text.to_string();
    }
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// Refuse a path `#SBATCH` lines cannot hold (white space, quotes or control characters).
fn plain_path(what: &str, p: &Path) -> Result<(), CliError> {
    let text = p.to_str().unwrap_or("");
    if text.is_empty()
        || text
            .chars()
            .any(|c| c.is_whitespace() || c.is_control() || "'\"\\".contains(c))
    {
        return Err(CliError::Usage(format!(
            "vdyn slurm: {what} is {}, a path the job scripts cannot hold (it must be UTF-8 without white space, quotes or backslashes): use another",
            p.display()
        )));
    }
    Ok(())
}

/// Refuse a `--time` that is not in one of Slurm's formats.
fn check_time(t: &str) -> Result<(), CliError> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, t),
    };
    let parts: Vec<&str> = rest.split(':').collect();
    let ok = days.is_none_or(digits) && parts.iter().all(|p| digits(p)) && parts.len() <= 3;
    if ok || t == "UNLIMITED" || t == "INFINITE" {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "--time {t}: not a Slurm time limit; use minutes (90), M:S, H:M:S (2:00:00), D-H, D-H:M or D-H:M:S (1-12:00:00)"
    )))
}

/// Refuse a `--mem` that is not in Slurm's format.
fn check_mem(m: &str) -> Result<(), CliError> {
    let number = m
        .strip_suffix(['K', 'M', 'G', 'T', 'k', 'm', 'g', 't'])
        .unwrap_or(m);
    if !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit()) {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "--mem {m}: not a Slurm memory size; use a whole number of megabytes, or one with a K, M, G or T suffix (e.g. 4G)"
    )))
}

/// Refuse a partition or job name an `#SBATCH` line cannot hold.
fn check_name(flag: &str, v: &str) -> Result<(), CliError> {
    if !v.is_empty()
        && v.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.,+".contains(c))
    {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "{flag} `{v}`: use letters, digits and - _ . , + only"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_formats_are_checked() {
        for ok in ["90", "30:00", "2:00:00", "1-12", "1-12:30", "1-12:30:00"] {
            assert!(check_time(ok).is_ok(), "{ok}");
        }
        for bad in ["", "1h", "1-", "-3", "1:2:3:4", "1-2:3:4:5", "a:00"] {
            let e = check_time(bad).unwrap_err().to_string();
            assert!(e.contains("--time") && e.contains("H:M:S"), "{bad}: {e}");
        }
        for ok in ["4000", "4G", "512m"] {
            assert!(check_mem(ok).is_ok(), "{ok}");
        }
        for bad in ["", "G", "4 G", "4GB", "-1"] {
            assert!(
                check_mem(bad).unwrap_err().to_string().contains("--mem"),
                "{bad}"
            );
        }
        assert!(check_name("--partition", "gpu-long").is_ok());
        assert!(check_name("--partition", "a b").is_err());
    }

    #[test]
    fn words_are_quoted_for_the_shell_only_when_needed() {
        assert_eq!(sh_quote("--speeds=20,30"), "--speeds=20,30");
        assert_eq!(sh_quote("a b"), "'a b'");
        assert_eq!(sh_quote("it's"), r"'it'\''s'");
        assert_eq!(sh_quote(""), "''");
    }
}
