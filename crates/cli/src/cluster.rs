//! Running on a cluster: `--shard auto` from Slurm's job-array variables, and the sbatch
//! scripts `cablebench slurm` writes (a job array of shards and a merge job after it).

use anyhow::{bail, Context, Result};
use cablebench_experiment::Shard;
use std::path::{Path, PathBuf};

/// The index Slurm job arrays must start at: shard K runs as array task K.
pub const FIRST_ARRAY_INDEX: usize = 1;

/// The job-array variables `--shard auto` reads, all of which Slurm sets in every task of an
/// array (`sbatch --array=1-N`).
pub const ARRAY_VARIABLES: [&str; 4] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_MAX",
];

/// The shard `--shard` names: `K/N`, or `auto` from the job array's variables (read through
/// `var`, the environment in the binary). Every missing or malformed variable is named at once.
pub fn shard_from(text: &str, var: impl Fn(&str) -> Option<String>) -> Result<Shard> {
    if text != "auto" {
        return Shard::parse(text).map_err(|e| anyhow::anyhow!("--shard: {e}"));
    }
    let mut values = [0usize; 4];
    let mut missing = Vec::new();
    let mut malformed = Vec::new();
    for (name, slot) in ARRAY_VARIABLES.iter().zip(&mut values) {
        match var(name) {
            None => missing.push(*name),
            Some(value) => match value.trim().parse::<usize>() {
                Ok(v) => *slot = v,
                Err(_) => malformed.push(format!("{name}=`{}`", value.escape_debug())),
            },
        }
    }
    if !missing.is_empty() || !malformed.is_empty() {
        let mut problems = Vec::new();
        if !missing.is_empty() {
            problems.push(format!("{} not set", missing.join(", ")));
        }
        if !malformed.is_empty() {
            problems.push(format!("not a number: {}", malformed.join(", ")));
        }
        bail!(
            "--shard auto needs {} from a Slurm job array (sbatch --array={FIRST_ARRAY_INDEX}-N): {}; run inside such an array or pass --shard K/N",
            ARRAY_VARIABLES.join(", "),
            problems.join("; ")
        );
    }
    let [index, count, min, max] = values;
    if min != FIRST_ARRAY_INDEX {
        bail!(
            "--shard auto: this job array starts at {min}; shards are numbered from {FIRST_ARRAY_INDEX}, so submit it with --array={FIRST_ARRAY_INDEX}-N (or pass --shard K/N)"
        );
    }
    // `min + count − 1` in checked arithmetic: a count near usize::MAX must not wrap into a
    // match.
    let last = min.checked_add(count).and_then(|end| end.checked_sub(1));
    if count == 0 || last != Some(max) {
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

/// Refuses a value that cannot be written into a script safely: a control character (a
/// newline above all) would end a `#SBATCH` or comment line and make the rest of the value a
/// command the script runs, quoting or not.
pub fn script_value<'t>(what: &str, text: &'t str) -> Result<&'t str> {
    if let Some(c) = text.chars().find(|c| c.is_control()) {
        bail!(
            "{what} `{}` holds the control character {:?}, which a script cannot carry; rename it",
            text.escape_debug(),
            c
        );
    }
    Ok(text)
}

/// [`script_value`] of a path, which must also be UTF-8 (the script is text).
pub fn script_path<'t>(what: &str, path: &'t Path) -> Result<&'t str> {
    let text = path
        .to_str()
        .with_context(|| format!("{what} `{}` is not UTF-8", path.display()))?;
    script_value(what, text)
}

/// Quotes `text` for a POSIX shell (and for sbatch's reading of `#SBATCH` lines, which
/// takes the same single quotes).
pub fn quoted(text: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "/._-+:=@%,".contains(c);
    if !text.is_empty() && text.chars().all(plain) {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}

/// The two scripts: the job array (one shard per task) and the merge job. Every value written
/// into them is quoted, and one with a control character is refused ([`script_value`]).
pub fn scripts(job: &SlurmJob<'_>, binary: &Path, workdir: &Path) -> Result<(String, String)> {
    script_path("the experiment file", job.file)?;
    script_value("the experiment name", job.name)?;
    script_path("the results folder", job.results)?;
    script_path("the cablebench binary", binary)?;
    script_path("the current folder", workdir)?;
    if let Some(p) = job.partition {
        script_value("--partition", p)?;
        if p.is_empty() {
            bail!("--partition is empty; leave it out for the cluster's default partition");
        }
    }
    script_value("--time", job.time)?;
    let logs = job.results.join("slurm");
    let header = |name: &str, time: &str, cpus: usize| {
        let mut h = format!(
            "#!/bin/bash\n#SBATCH --job-name={}\n#SBATCH --time={}\n#SBATCH --cpus-per-task={cpus}\n#SBATCH --ntasks=1\n",
            quoted(name),
            quoted(time)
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
    Ok((run, merge))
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
            missing.contains("SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX not set"),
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
        )
        .unwrap();
        assert!(run.contains("#SBATCH --array=1-8\n"), "{run}");
        assert!(run.contains("#SBATCH --partition=short\n"));
        assert!(run.contains("--shard \"${SLURM_ARRAY_TASK_ID}/8\""));
        assert!(run.contains("'experiments/my sweep.yaml'"));
        assert!(run.contains("cd /home/u/w\n"));
        assert!(merge.contains("merge results/sweep --experiment 'experiments/my sweep.yaml'"));
        assert_eq!(quoted("it's"), r"'it'\''s'");
    }

    fn job<'a>(file: &'a Path, results: &'a Path, partition: Option<&'a str>) -> SlurmJob<'a> {
        SlurmJob {
            file,
            name: "sweep",
            results,
            shards: 2,
            partition,
            time: "01:00:00",
            cpus: 1,
        }
    }

    #[test]
    fn a_control_character_in_any_value_written_into_a_script_is_refused() {
        let (file, results) = (Path::new("x.yaml"), Path::new("out"));
        let (bin, dir) = (Path::new("/opt/cablebench"), Path::new("/home/u"));
        let hostile = "short\ntouch pwned\n#";
        let cases: Vec<(&str, SlurmJob, &Path, &Path)> = vec![
            ("--partition", job(file, results, Some(hostile)), bin, dir),
            (
                "the results folder",
                job(file, Path::new(hostile), None),
                bin,
                dir,
            ),
            (
                "the experiment file",
                job(Path::new(hostile), results, None),
                bin,
                dir,
            ),
            (
                "the cablebench binary",
                job(file, results, None),
                Path::new(hostile),
                dir,
            ),
            (
                "the current folder",
                job(file, results, None),
                bin,
                Path::new(hostile),
            ),
            (
                "the experiment name",
                SlurmJob {
                    name: hostile,
                    ..job(file, results, None)
                },
                bin,
                dir,
            ),
            (
                "--time",
                SlurmJob {
                    time: "01:00:00\rtouch pwned",
                    ..job(file, results, None)
                },
                bin,
                dir,
            ),
        ];
        for (what, job, bin, dir) in cases {
            let e = scripts(&job, bin, dir).unwrap_err().to_string();
            assert!(
                e.starts_with(what) && e.contains("control character"),
                "{what}: {e}"
            );
        }
        let tab = job(file, results, Some("a\tb"));
        assert!(scripts(&tab, bin, dir).is_err());
        assert!(scripts(&job(file, results, Some("")), bin, dir).is_err());
    }

    /// The scripts run by bash with shell metacharacters in every value: the values arrive as
    /// single arguments and nothing in them runs. (`printf` stands in for the binary.)
    #[test]
    fn metacharacters_in_values_arrive_as_arguments_and_never_run() {
        let root = std::env::temp_dir().join(format!("cablebench-sbatch-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let workdir = root.join("w $(touch pwned-dir) `touch pwned-tick` 'q\"");
        std::fs::create_dir_all(&workdir).unwrap();
        let file = PathBuf::from("e $(touch pwned-file);touch pwned-semi 'x'.yaml");
        let results = PathBuf::from("o u$(touch pwned-out)t");
        let printf = PathBuf::from("/usr/bin/printf");
        let job = SlurmJob {
            partition: Some("p;touch pwned-partition"),
            ..job(&file, &results, None)
        };
        let (run, merge) = scripts(&job, &printf, &workdir).unwrap();
        for (name, text) in [("run", run), ("merge", merge)] {
            // printf's format is the first argument: prefix one that prints each argument.
            let text = text.replace(
                &format!("exec {} ", quoted(&printf.display().to_string())),
                "exec /usr/bin/printf '[%s]\\n' ",
            );
            let script = root.join(format!("{name}.sh"));
            std::fs::write(&script, &text).unwrap();
            let out = std::process::Command::new("bash")
                .arg(&script)
                .current_dir(&root)
                .env("SLURM_ARRAY_TASK_ID", "1")
                .output()
                .unwrap();
            assert!(out.status.success(), "{name}: {out:?}\n{text}");
            let printed = String::from_utf8(out.stdout).unwrap();
            assert!(
                printed.contains(&format!("[{}]", file.display())),
                "{printed}"
            );
            assert!(
                printed.contains(&format!("[{}]", results.display())),
                "{printed}"
            );
            for folder in [&root, &workdir] {
                let planted: Vec<_> = std::fs::read_dir(folder)
                    .unwrap()
                    .flatten()
                    .filter(|e| e.file_name().to_string_lossy().starts_with("pwned"))
                    .collect();
                assert!(planted.is_empty(), "{name}: {planted:?}");
            }
        }
        let _ = std::fs::remove_dir_all(&root);
    }

    /// Random values with shell metacharacters, quotes, control characters and non-ASCII text
    /// in the partition, the experiment file and the results folder: a script is refused
    /// (a control character) or, run by bash, passes every value as one argument, verbatim,
    /// and runs nothing else. Fixed seed, 120 cases.
    #[test]
    fn random_values_are_refused_or_arrive_verbatim() {
        use proptest::prelude::*;
        use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
        let root =
            std::env::temp_dir().join(format!("cablebench-sbatch-prop-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        // Metacharacters, quotes, spaces and non-ASCII text (U+2028 is a line separator but
        // not a control character); a control character is put into one value in a fifth of
        // the cases.
        let value = "[a-z$`'\";|&<>(){}*?! \\\\\u{e9}\u{2028}-]{1,16}";
        let control = prop_oneof![
            4 => Just(None),
            1 => (
                0usize..3,
                0usize..16,
                prop::sample::select(vec!['\n', '\r', '\t', '\u{7f}', '\u{1b}'])
            )
                .prop_map(Some),
        ];
        let config = Config {
            cases: 120,
            failure_persistence: None,
            ..Config::default()
        };
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]);
        let mut runner = TestRunner::new_with_rng(config, rng);
        runner
            .run(
                &(value, value, value, control),
                |(partition, file, results, control)| {
                    let mut values = [partition, file, results];
                    if let Some((which, at, c)) = control {
                        let v = &mut values[which];
                        let at = v.char_indices().nth(at).map_or(v.len(), |(i, _)| i);
                        v.insert(at, c);
                    }
                    let [partition, file, results] = values;
                    let (file_path, results_path) = (PathBuf::from(&file), PathBuf::from(&results));
                    let job = SlurmJob {
                        partition: Some(&partition),
                        ..job(&file_path, &results_path, None)
                    };
                    let printf = Path::new("/usr/bin/printf");
                    let hostile = [&partition, &file, &results]
                        .iter()
                        .any(|v| v.chars().any(|c| c.is_control()));
                    let Ok((run, _)) = scripts(&job, printf, &root) else {
                        prop_assert!(hostile, "refused without a control character");
                        return Ok(());
                    };
                    prop_assert!(!hostile, "a control character was written");
                    let text =
                        run.replace("exec /usr/bin/printf ", "exec /usr/bin/printf '[%s]\\n' ");
                    let out = std::process::Command::new("bash")
                        .arg("-c")
                        .arg(&text)
                        .current_dir(&root)
                        .env("SLURM_ARRAY_TASK_ID", "1")
                        .output()
                        .unwrap();
                    prop_assert!(out.status.success(), "{out:?}\n{text}");
                    let printed = String::from_utf8(out.stdout).unwrap();
                    prop_assert!(printed.contains(&format!("[{file}]\n")), "{printed}");
                    prop_assert!(printed.contains(&format!("[{results}]\n")), "{printed}");
                    let planted = std::fs::read_dir(&root).unwrap().count();
                    prop_assert_eq!(planted, 0, "a command in a value ran");
                    Ok(())
                },
            )
            .unwrap();
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn auto_names_every_missing_variable_at_once_and_never_wraps() {
        let e = shard_from(
            "auto",
            env(&[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "2"),
            ]),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX not set"),
            "{e}"
        );
        let e = shard_from("auto", env(&[("SLURM_ARRAY_TASK_ID", "x")]))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX not set"
            ) && e.contains("SLURM_ARRAY_TASK_ID=`x`"),
            "{e}"
        );
        let huge = usize::MAX.to_string();
        let wrapping = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", huge.as_str()),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", huge.as_str()),
        ];
        let e = shard_from("auto", env(&wrapping)).unwrap_err().to_string();
        assert!(e.contains("step 1"), "{e}");
    }
}
