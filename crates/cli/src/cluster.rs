//! Running on a cluster: `--shard auto` from Slurm's job-array variables, and the sbatch
//! scripts `cablebench slurm` writes (a job array of shards and a merge job after it).

use anyhow::{bail, Context, Result};
use cablebench_experiment::Shard;
use std::path::{Path, PathBuf};

/// The index Slurm job arrays must start at: shard K runs as array task K.
pub const FIRST_ARRAY_INDEX: usize = 1;

/// The shard `--shard` names: `K/N`, or `auto` from the job array's variables (read through
/// `var`, the environment in the binary).
pub fn shard_from(text: &str, var: impl Fn(&str) -> Option<String>) -> Result<Shard> {
    if text != "auto" {
        return Shard::parse(text).map_err(|e| anyhow::anyhow!("--shard: {e}"));
    }
    let number = |name: &str| -> Result<usize> {
        let value = var(name).with_context(|| {
            format!(
                "--shard auto: {name} is not set; run inside a Slurm job array (sbatch --array={FIRST_ARRAY_INDEX}-N) or pass --shard K/N"
            )
        })?;
        value
            .trim()
            .parse()
            .with_context(|| format!("--shard auto: {name}=`{value}` is not a number"))
    };
    let index = number("SLURM_ARRAY_TASK_ID")?;
    let count = number("SLURM_ARRAY_TASK_COUNT")?;
    let min = number("SLURM_ARRAY_TASK_MIN")?;
    let max = number("SLURM_ARRAY_TASK_MAX")?;
    if min != FIRST_ARRAY_INDEX {
        bail!(
            "--shard auto: this job array starts at {min}; shards are numbered from {FIRST_ARRAY_INDEX}, so submit it with --array={FIRST_ARRAY_INDEX}-N (or pass --shard K/N)"
        );
    }
    if max != min + count - 1 {
        bail!(
            "--shard auto: this job array ({count} tasks from {min} to {max}) is not {FIRST_ARRAY_INDEX}-N with step 1; submit it with --array={FIRST_ARRAY_INDEX}-N (or pass --shard K/N)"
        );
    }
    Shard::new(index, count).map_err(|e| anyhow::anyhow!("--shard auto: {e}"))
}

/// What `cablebench slurm` was asked for.
pub struct SlurmJob<'a> {
    /// The experiment file, as the user named it.
    pub file: &'a Path,
    /// Experiment name (for job names).
    pub name: &'a str,
    /// Results folder of the run.
    pub results: &'a Path,
    /// Number of shards (array tasks).
    pub shards: usize,
    /// Partition, when not the cluster's default.
    pub partition: Option<&'a str>,
    /// Wall time per task, `HH:MM:SS`.
    pub time: &'a str,
    /// CPUs per task (the run's threads).
    pub cpus: usize,
}

/// Quotes `text` for a POSIX shell.
fn quoted(text: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "/._-+:=@%,".contains(c);
    if !text.is_empty() && text.chars().all(plain) {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}

/// The two scripts: the job array (one shard per task) and the merge job.
pub fn scripts(job: &SlurmJob<'_>, binary: &Path, workdir: &Path) -> (String, String) {
    let logs = job.results.join("slurm");
    let header = |name: &str, time: &str, cpus: usize| {
        let mut h = format!(
            "#!/bin/bash\n#SBATCH --job-name={}\n#SBATCH --time={time}\n#SBATCH --cpus-per-task={cpus}\n#SBATCH --ntasks=1\n",
            quoted(name)
        );
        if let Some(p) = job.partition {
            h.push_str(&format!("#SBATCH --partition={}\n", quoted(p)));
        }
        h
    };
    let bin = quoted(&binary.display().to_string());
    let file = quoted(&job.file.display().to_string());
    let results = quoted(&job.results.display().to_string());
    let run = format!(
        "{}#SBATCH --array={FIRST_ARRAY_INDEX}-{n}\n#SBATCH --output={log}/shard-%a-of-{n}.log\n\
# Shard K of {n} of {file}, written to {results}/shards/K-of-{n}/ (atomically: a killed task\n\
# leaves no shard that looks complete). N is written here, not read from the array, so a\n\
# failed task can be resubmitted alone: sbatch --array=K {script}\n\
set -euo pipefail\ncd {dir}\n\
exec {bin} run {file} --out {results} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\" --force\n",
        header(&format!("cablebench-{}", job.name), job.time, job.cpus),
        n = job.shards,
        log = quoted(&logs.display().to_string()),
        script = quoted(&logs.join("run.sbatch").display().to_string()),
        dir = quoted(&workdir.display().to_string()),
        cpus = job.cpus,
    );
    let merge = format!(
        "{}#SBATCH --output={log}/merge.log\n\
# Merges the {n} shards of {file} into {results}/summary.parquet and manifest.json; it\n\
# refuses, naming them, shards that are missing, incomplete or from another build or file.\n\
set -euo pipefail\ncd {dir}\n\
exec {bin} merge {results} --experiment {file} --force\n",
        header(&format!("cablebench-{}-merge", job.name), "00:30:00", 1),
        n = job.shards,
        log = quoted(&logs.display().to_string()),
        dir = quoted(&workdir.display().to_string()),
    );
    (run, merge)
}

/// Writes `text` to `path` through a temporary file and a rename, executable.
pub fn write_script(path: &Path, text: &str) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    let tmp: PathBuf = path.with_extension("sbatch.tmp");
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::set_permissions(&tmp, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("cannot make {} executable", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            pairs
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn auto_takes_the_array_task_and_refuses_other_arrays() {
        let array = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
        ];
        assert_eq!(
            shard_from("auto", env(&array)).unwrap(),
            Shard::new(3, 4).unwrap()
        );
        assert_eq!(
            shard_from("2/5", env(&[])).unwrap(),
            Shard::new(2, 5).unwrap()
        );
        let missing = shard_from("auto", env(&[])).unwrap_err().to_string();
        assert!(
            missing.contains("SLURM_ARRAY_TASK_ID is not set"),
            "{missing}"
        );
        let from_zero = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
        ];
        let e = shard_from("auto", env(&from_zero)).unwrap_err().to_string();
        assert!(
            e.contains("starts at 0") && e.contains("--array=1-N"),
            "{e}"
        );
        let strided = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
        ];
        let e = shard_from("auto", env(&strided)).unwrap_err().to_string();
        assert!(e.contains("step 1"), "{e}");
        assert!(shard_from("5/4", env(&[])).is_err());
    }

    #[test]
    fn scripts_quote_paths_and_name_the_shard_count() {
        let job = SlurmJob {
            file: Path::new("experiments/my sweep.yaml"),
            name: "sweep",
            results: Path::new("results/sweep"),
            shards: 8,
            partition: Some("short"),
            time: "01:00:00",
            cpus: 4,
        };
        let (run, merge) = scripts(
            &job,
            Path::new("/opt/cb/cablebench"),
            Path::new("/home/u/w"),
        );
        assert!(run.contains("#SBATCH --array=1-8\n"), "{run}");
        assert!(run.contains("#SBATCH --partition=short\n"));
        assert!(run.contains("--shard \"${SLURM_ARRAY_TASK_ID}/8\""));
        assert!(run.contains("'experiments/my sweep.yaml'"));
        assert!(run.contains("cd /home/u/w\n"));
        assert!(merge.contains("merge results/sweep --experiment 'experiments/my sweep.yaml'"));
        assert_eq!(quoted("it's"), r"'it'\''s'");
    }
}
