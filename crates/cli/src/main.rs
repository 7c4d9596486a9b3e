//! The `cablebench` command line: validate experiments, run them, list methods, report.
//!
//! Exit codes: 0 success, 1 run failure (IO, Parquet), 2 invalid input.

use anyhow::{Context, Result};
use cablebench_experiment::ExperimentError;
use cablebench_results::{MANIFEST_FILE, POSES_FILE, SUMMARY_FILE};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

mod cluster;

/// `println!` that returns the write's error instead of panicking, for `?`: a reader that
/// closes the pipe (`cablebench list-methods | head -1`) ends the command quietly (see
/// [`closed_pipe`]), never with a panic.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)?
    }};
}

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// `mi_option_purge_delay` of mimalloc's `mi_option_t` (`include/mimalloc.h`, the same index
/// in its versions 2 and 3): how long freed memory waits before it is returned to the system.
const MI_OPTION_PURGE_DELAY: libmimalloc_sys::mi_option_t = 15;

/// Keeps freed memory in the process instead of returning it to the system after mimalloc's
/// default 10 ms. Each batch of a run frees tens of megabytes (its rows, its encoded pages) that
/// the next batch allocates again: returned, every one of those pages faults and is zeroed by
/// the kernel anew, about 4 % of a paper run's CPU time (32,000 page faults against 1,000).
/// The process then holds its peak memory until it exits, which a run's batches bound. A
/// `MIMALLOC_PURGE_DELAY` in the environment is left to decide. Called first in `main`, before
/// any other thread exists (mimalloc's option setter is not thread safe).
#[allow(unsafe_code)]
fn keep_freed_memory() {
    if std::env::var_os("MIMALLOC_PURGE_DELAY").is_none() {
        // SAFETY: a plain C call with a valid option index and value, made while this is the
        // process's only thread.
        unsafe { libmimalloc_sys::mi_option_set(MI_OPTION_PURGE_DELAY, -1) };
    }
}

/// Benchmark tension-distribution methods of cable-driven parallel robots.
///
/// An experiment file (YAML) names robots, pose sets and method families; `run` solves every
/// combination and writes Parquet results; `report` turns results into tables and charts.
#[derive(Parser)]
#[command(name = "cablebench", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The arguments of `init`.
#[derive(clap::Args)]
struct InitArgs {
    /// Robot file (e.g. experiments/robots/cogiro.yaml).
    robot: PathBuf,
    /// Experiment file to write (default: experiments/<robot file name>-starter.yaml).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Poses of the grid, about.
    #[arg(long, default_value_t = 50_000, value_parser = clap::value_parser!(u64).range(8..=100_000_000))]
    poses: u64,
    /// Overwrite an existing file.
    #[arg(long)]
    force: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Write a starter experiment for a robot file: a grid of its frame, a slice, a straight
    /// move at two rates and every family the robot runs (then `run` and `report` it).
    Init(InitArgs),
    /// Check experiment files without running them.
    Validate {
        /// Experiment files (`experiments/*.yaml`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Run an experiment and write results/<name>/{poses,summary}.parquet and manifest.json.
    Run {
        /// Experiment file.
        file: PathBuf,
        /// Output folder (default: results/<experiment name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads, at most 1024; 0 uses every core.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Overwrite existing results.
        #[arg(long)]
        force: bool,
        /// Poses per batch, i.e. per row group of poses.parquet (results do not depend on it).
        #[arg(long, default_value_t = cablebench_runner::DEFAULT_BATCH_POSES as u32, value_parser = clap::value_parser!(u32).range(1..))]
        batch_poses: u32,
        /// Run only shard K of N (K/N, 1 <= K <= N) of the experiment's poses, into
        /// <out>/shards/K-of-N/; `auto` takes K and N from a Slurm job array
        /// (SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT; the array must be 1-N).
        /// `cablebench merge` combines the shards.
        #[arg(long, value_name = "K/N|auto")]
        shard: Option<String>,
    },
    /// Merge the shards of a sharded run (RESULTS/shards/K-of-N/) into RESULTS/summary.parquet
    /// and manifest.json; poses.parquet stays in the shards' folders. Refuses missing or
    /// incomplete shards, and shards of another experiment file or cablebench build.
    Merge {
        /// Results folder holding shards/ (e.g. results/NAME).
        results: PathBuf,
        /// The experiment file (default: the one the shards' manifests name).
        #[arg(long)]
        experiment: Option<PathBuf>,
        /// Overwrite existing merged results.
        #[arg(long)]
        force: bool,
    },
    /// Write Slurm scripts for a sharded run: a job array of N shards and a merge job that
    /// depends on it, into RESULTS/slurm/; prints the two sbatch commands.
    Slurm {
        /// Experiment file.
        file: PathBuf,
        /// Number of shards (array tasks); `estimate --task-time` suggests one.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
        shards: u32,
        /// Partition (default: the cluster's default partition).
        #[arg(long)]
        partition: Option<String>,
        /// Wall time per task, HH:MM:SS.
        #[arg(long, default_value = "01:00:00", value_name = "HH:MM:SS")]
        time: String,
        /// CPUs per task (the run's threads).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
        cpus_per_task: u32,
        /// Results folder (default: results/<experiment name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write reports/<name>/ (README.md, report.html, SVG and PNG figures) from a results folder.
    Report {
        /// Results folder written by `run` (e.g. results/paper).
        results: PathBuf,
        /// Report folder (default: reports/ and the results folder's name, e.g.
        /// results/frame8-sharded -> reports/frame8-sharded).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Report from manifest.json and summary.parquet alone (no workspace slices); without
        /// it a missing poses.parquet is an error.
        #[arg(long)]
        summary_only: bool,
    },
    /// Run experiments/paper.yaml and write its report: the paper, reproduced, in one command.
    ReproducePaper {
        /// Worker threads, at most 1024; 0 uses every core.
        #[arg(long, default_value_t = 0)]
        threads: usize,
    },
    /// Time a whole experiment: poses/s and solves/s of the solve stage (nothing written), or
    /// with --write the whole run stage, Parquet files included (written to a scratch folder
    /// that is removed afterwards). Prints every repetition and the median.
    Bench {
        /// Experiment file.
        file: PathBuf,
        /// Worker threads, at most 1024; 0 uses every core.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Repetitions (the median is reported).
        #[arg(long, default_value_t = 1)]
        repeat: usize,
        /// Also build and write the Parquet files, as `run` does.
        #[arg(long)]
        write: bool,
        /// Scratch folder for --write (default: a new folder in the system temporary folder).
        #[arg(long)]
        scratch: Option<PathBuf>,
        /// Time only this robot (repeatable; default every robot).
        #[arg(long = "robot", value_name = "ID")]
        robots: Vec<String>,
        /// Time only this pose set (repeatable; default every pose set).
        #[arg(long = "pose-set", value_name = "NAME")]
        pose_sets: Vec<String>,
        /// Time only this method id (repeatable; default every method). The static-workspace
        /// test always runs (it is part of every pose's solve); `--method static-workspace`
        /// alone times it alone.
        #[arg(long = "method", value_name = "ID")]
        methods: Vec<String>,
        /// Save the measurement to RESULTS/bench/<what was timed>.json (e.g. results/NAME), where
        /// the report of that folder states it.
        #[arg(long, value_name = "RESULTS")]
        record: Option<PathBuf>,
    },
    /// Estimate a run without running it: poses, rows, the solving time from a short timed
    /// sample of the experiment's own methods on this machine, the size of poses.parquet from
    /// the sample's rows encoded by the run's writer, and with --task-time the number of
    /// shards (tasks of that wall time) the run needs.
    Estimate {
        /// Experiment file.
        file: PathBuf,
        /// Threads per task, at most 1024; 0 uses every core of this machine.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Wall time per task, HH:MM:SS (as Slurm's --time): how many such tasks the run needs.
        #[arg(long, value_name = "HH:MM:SS")]
        task_time: Option<String>,
    },
    /// Draw the performance history (`.ci/perf-history.tsv`, from `.ci/perf-history`): one
    /// chart per workload over commits with its steps marked, and tables of the latest changes.
    PerfReport {
        /// History file (default: .ci/perf-history.tsv of the current folder, else of the
        /// repository this binary was built from).
        history: Option<PathBuf>,
        /// Output folder (default: reports/performance beside the history's .ci folder).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Step threshold in percent (the gate's default).
        #[arg(long, default_value_t = 3.0)]
        threshold: f64,
        /// Step threshold in percent of the Clarabel (`general-*`) workloads.
        #[arg(long, default_value_t = 5.0)]
        threshold_general: f64,
    },
    /// List the registered method families and their parameters.
    ListMethods,
    /// List the solver settings an experiment's `settings:` block can change, with defaults.
    ListSettings,
    /// Print the JSON Schema of experiment files (for editor validation and completion).
    Schema,
}

fn main() -> ExitCode {
    keep_freed_memory();
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away: what it read was printed, the rest is nobody's.
        Err(err) if closed_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            if let Some(e) = err.downcast_ref::<ExperimentError>() {
                eprintln!("error: {e}");
                ExitCode::from(2)
            } else {
                eprintln!("error: {err:#}");
                ExitCode::from(1)
            }
        }
    }
}

/// Whether `err` is a `say!` to a pipe whose reader has closed it: a bare IO error (every
/// other IO error reaches `main` inside a typed error or with context, so a broken pipe while
/// writing result files is still a failure).
fn closed_pipe(err: &anyhow::Error) -> bool {
    err.downcast_ref::<std::io::Error>()
        .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
}

/// The report folder `report RESULTS` writes by default: `reports/` and the results folder's
/// own name, so that the reports of two results folders of one experiment (a sharded run
/// beside an unsharded one) never replace each other. A results folder whose name is not a
/// safe folder name (`.`, say) falls back to the experiment's name.
fn default_report_dir(results: &std::path::Path, experiment: &str) -> Result<PathBuf> {
    let own = std::path::absolute(results)
        .ok()
        .and_then(|p| {
            p.components()
                .rfind(|c| matches!(c, std::path::Component::Normal(_)))
                .map(|c| c.as_os_str().to_string_lossy().to_string())
        })
        .filter(|n| cablebench_results::is_safe_name(n));
    let name = match own {
        Some(name) => name,
        // The experiment's name is a folder name only when safe: never a path.
        None if cablebench_results::is_safe_name(experiment) => experiment.to_string(),
        None => anyhow::bail!(
            "{}: neither the folder's name nor the experiment's (`{}`) is a safe report folder name; pass --out",
            results.display(),
            experiment.chars().take(200).collect::<String>()
        ),
    };
    Ok(PathBuf::from("reports").join(name))
}

fn report(results: &std::path::Path, out: Option<PathBuf>, summary_only: bool) -> Result<()> {
    let manifest = std::fs::read_to_string(results.join(MANIFEST_FILE)).map_err(|e| {
        anyhow::anyhow!(
            "{} holds no complete run (manifest.json: {e})",
            results.display()
        )
    })?;
    let name = serde_json::from_str::<serde_json::Value>(&manifest)
        .map_err(|e| anyhow::anyhow!("{}: {e}", results.join(MANIFEST_FILE).display()))?
        ["experiment"]
        .as_str()
        .unwrap_or("experiment")
        .to_string();
    let out_dir = match out {
        Some(dir) => dir,
        None => default_report_dir(results, &name)?,
    };
    // What the report stage does (the folder it writes is named when it is done).
    eprintln!(
        "report: reading {}, drawing its tables, charts and workspace slices",
        results.display()
    );
    let cancel = interrupt_flag();
    let written = cablebench_report::generate_interruptible(
        results,
        &out_dir,
        summary_only,
        cancel.as_deref(),
    )?;
    say!(
        "report: {} files -> {}",
        written.files.len(),
        written.dir.display()
    );
    Ok(())
}

fn merge(results: &std::path::Path, experiment: Option<PathBuf>, force: bool) -> Result<()> {
    let file = match experiment {
        Some(file) => file,
        None => {
            // The experiment file the shards name (they all name the same one, or the merge
            // refuses them for their SHA-256).
            let shards = results.join(cablebench_results::SHARDS_FOLDER);
            let manifest = std::fs::read_dir(&shards)
                .with_context(|| {
                    format!(
                        "no shards: cannot read {}; run `cablebench run FILE --shard K/N` first",
                        shards.display()
                    )
                })?
                .flatten()
                .map(|e| e.path().join(MANIFEST_FILE))
                .find(|p| p.is_file())
                .with_context(|| format!("no complete shard in {}", shards.display()))?;
            let text = std::fs::read_to_string(&manifest)
                .with_context(|| format!("cannot read {}", manifest.display()))?;
            let m: cablebench_results::Manifest = serde_json::from_str(&text)
                .with_context(|| format!("{}: not a manifest", manifest.display()))?;
            PathBuf::from(m.experiment_file)
        }
    };
    let plan = cablebench_experiment::load(&file)?;
    let manifest = cablebench_runner::merge(&plan, results, force)?;
    say!(
        "{}: merged {} shards: {} poses, {} rows -> {}",
        plan.name,
        manifest.merged_shards.unwrap_or(0),
        manifest.poses,
        manifest.rows,
        results.display()
    );
    Ok(())
}

fn slurm(
    file: &std::path::Path,
    shards: usize,
    partition: Option<&str>,
    time: &str,
    cpus: usize,
    out: Option<PathBuf>,
) -> Result<()> {
    // Written into the script in its canonical form, whatever form was given.
    let time = hms_text(
        parse_hms(time)
            .map_err(|e| anyhow::anyhow!("{}", e.to_string().replace("--task-time", "--time")))?,
    );
    let time = time.as_str();
    let plan = cablebench_experiment::load(file)?;
    let results = out.unwrap_or_else(|| PathBuf::from("results").join(&plan.name));
    if shards > plan.pose_count().max(1) {
        anyhow::bail!(
            "--shards {shards}: the experiment has {} poses; at most one shard per pose",
            plan.pose_count()
        );
    }
    let binary = std::env::current_exe().context("cannot locate the cablebench binary")?;
    let workdir = std::env::current_dir().context("cannot read the current folder")?;
    let job = cluster::SlurmJob {
        file,
        name: &plan.name,
        results: &results,
        shards,
        partition,
        time,
        cpus,
    };
    let (run, merge) = cluster::scripts(&job, &binary, &workdir)?;
    let dir = results.join("slurm");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let (run_path, merge_path) = (dir.join("run.sbatch"), dir.join("merge.sbatch"));
    cluster::write_script(&run_path, &run)?;
    cluster::write_script(&merge_path, &merge)?;
    say!(
        "wrote {} ({shards} tasks of {time} on {cpus} CPU(s)) and {}; submit both with:",
        run_path.display(),
        merge_path.display()
    );
    // Quoted for pasting: the scripts' paths hold whatever the results folder's name holds.
    let (run_arg, merge_arg) = (
        cluster::quoted(&run_path.display().to_string()),
        cluster::quoted(&merge_path.display().to_string()),
    );
    say!("  jobid=$(sbatch --parsable {run_arg})");
    say!("  sbatch --dependency=afterok:${{jobid}} {merge_arg}");
    say!(
        "a failed task K reruns alone with `sbatch --array=K {run_arg}`, then submit the merge again"
    );
    Ok(())
}

/// The repository this binary was built from (where `reproduce-paper` and `perf-report` look
/// when the current folder is not one).
fn built_from() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The history and output folder of `perf-report`: as given, or the history of the current
/// folder's repository, else of the one this binary was built from (as `reproduce-paper`), and
/// its `reports/performance`.
fn perf_paths(history: Option<PathBuf>, out: Option<PathBuf>) -> Result<(PathBuf, PathBuf)> {
    const HISTORY: &str = ".ci/perf-history.tsv";
    let repo = match &history {
        Some(_) => PathBuf::from("."),
        None => {
            let built_from = built_from();
            [PathBuf::from("."), built_from.clone()]
                .into_iter()
                .find(|r| r.join(HISTORY).is_file())
                .with_context(|| {
                    format!(
                        "{HISTORY} is neither in the current folder nor in the repository this binary was built from ({}); pass the history file: cablebench perf-report PATH/{HISTORY}",
                        built_from.display()
                    )
                })?
        }
    };
    let history = history.unwrap_or_else(|| repo.join(HISTORY));
    if !history.is_file() {
        anyhow::bail!(
            "cannot read {}: no such file; pass the history file (the repository's {HISTORY}, written by .ci/perf-history)",
            history.display()
        );
    }
    Ok((
        history,
        out.unwrap_or_else(|| repo.join("reports/performance")),
    ))
}

/// The repository whose `experiments/paper.yaml` `reproduce-paper` runs: the current folder
/// when it holds one, else the repository this binary was built from.
fn repository() -> Result<PathBuf> {
    let here = PathBuf::from(".");
    if here.join("experiments/paper.yaml").is_file() {
        return Ok(here);
    }
    let built_from = built_from();
    if built_from.join("experiments/paper.yaml").is_file() {
        return Ok(built_from);
    }
    anyhow::bail!(
        "experiments/paper.yaml is neither in the current folder nor in the repository this binary was built from ({}); run reproduce-paper from the cablebench repository",
        built_from.display()
    )
}

/// (robot, pose set, method) → (admissible poses, mean μ bits) of a results folder's summary.
type Counts = std::collections::BTreeMap<(String, String, String), (u64, u64)>;

fn counts(results: &std::path::Path) -> Option<Counts> {
    // The summary alone: the verdict needs no per-pose file.
    let (_, summary) = cablebench_report::load_summary(results).ok()?;
    Some(
        summary
            .into_iter()
            .map(|r| {
                (
                    (r.robot, r.pose_set, r.method),
                    (r.admissible_poses, r.mean_mu.unwrap_or(f64::NAN).to_bits()),
                )
            })
            .collect(),
    )
}

/// A duration as `HH:MM:SS` (hours may exceed 99), the form Slurm's `--time` takes.
fn hms_text(duration: Duration) -> String {
    let s = duration.as_secs();
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// `HH:MM:SS` (or `MM:SS`, or seconds; ASCII digits only) as a duration, refusing anything
/// else and zero.
fn parse_hms(text: &str) -> anyhow::Result<Duration> {
    let bad = || {
        anyhow::anyhow!(
            "--task-time `{}`: expected HH:MM:SS, for example 02:00:00",
            text.escape_debug()
        )
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.is_empty() || parts.len() > 3 {
        return Err(bad());
    }
    let mut seconds: u64 = 0;
    for (i, part) in parts.iter().enumerate() {
        // `u64::from_str` takes a leading `+`, which Slurm does not.
        if part.is_empty() || part.len() > 12 || !part.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        let v: u64 = part.parse().map_err(|_| bad())?;
        if i > 0 && v >= 60 {
            return Err(bad());
        }
        seconds = seconds
            .checked_mul(60)
            .and_then(|s| s.checked_add(v))
            .ok_or_else(bad)?;
    }
    if seconds == 0 {
        return Err(anyhow::anyhow!(
            "--task-time `{}`: must be longer than zero",
            text.escape_debug()
        ));
    }
    Ok(Duration::from_secs(seconds))
}

/// Bytes with a unit (kB, MB, GB: powers of 1000).
fn bytes_text(bytes: f64) -> String {
    match bytes {
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        b if b >= 1e3 => format!("{:.1} kB", b / 1e3),
        b => format!("{b:.0} B"),
    }
}

/// What `estimate` prints.
fn estimate_text(
    file: &std::path::Path,
    plan: &cablebench_experiment::Plan,
    estimate: &cablebench_runner::Estimate,
    threads: usize,
    task: Option<Duration>,
) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let methods = plan.methods.len();
    let _ = writeln!(
        out,
        "{}: {} robot(s) × {} pose set(s) × {methods} methods (static-workspace included)",
        file.display(),
        plan.robots.len(),
        plan.pose_sets.len()
    );
    for set in &plan.pose_sets {
        let _ = writeln!(
            out,
            "  pose set `{}`: {} poses",
            set.name,
            cablebench_runner::grouped(set.poses.len())
        );
    }
    let _ = writeln!(
        out,
        "rows of poses.parquet (each robot × pose set it runs, × methods): {}",
        cablebench_runner::grouped(estimate.rows as usize)
    );
    let total = estimate.total();
    let wall = estimate.per_pose_work.div_f64(threads as f64);
    let _ = writeln!(
        out,
        "solving: about {:.1} s of CPU from {} timed poses (every method, W and its factorization, the admissibility of each row), about {:.1} s on {threads} thread(s) if they scale perfectly",
        estimate.per_pose_work.as_secs_f64(),
        estimate.sampled_poses,
        wall.as_secs_f64()
    );
    for m in estimate.slowest().into_iter().take(3) {
        let share = m.time.as_secs_f64() / total.as_secs_f64().max(1e-12);
        let _ = writeln!(
            out,
            "  {} on {} poses: {:.0} % of the solving",
            m.method,
            cablebench_runner::grouped(m.poses),
            100.0 * share
        );
    }
    out.push_str(&heavy_tails_text(estimate));
    out.push_str(&sizes_text(plan, estimate));
    if let Some(task) = task {
        let shards = (wall.as_secs_f64() / task.as_secs_f64()).ceil().max(1.0) as u64;
        let _ = writeln!(
            out,
            "tasks of {} s wall time on {threads} thread(s) each: {shards} (about {:.1} s of solving per task)",
            task.as_secs(),
            wall.as_secs_f64() / shards as f64
        );
        let _ = writeln!(
            out,
            "  as a Slurm job array: cablebench slurm {} --shards {shards} --time {} --cpus-per-task {threads}",
            cluster::quoted(&file.display().to_string()),
            hms_text(task)
        );
    }
    out
}

/// What `estimate` prints of the per-pose files' sizes.
fn sizes_text(
    plan: &cablebench_experiment::Plan,
    estimate: &cablebench_runner::Estimate,
) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    if let (Some(bytes), Some(per_row)) = (estimate.poses_parquet_bytes(), estimate.bytes_per_row) {
        let _ = writeln!(
            out,
            "poses.parquet: about {} ({per_row:.0} bytes per row, from the sampled rows encoded by the run's writer; small samples compress less, so this errs high)",
            bytes_text(bytes)
        );
    }
    if !estimate.output_sizes.is_empty() {
        let _ = writeln!(
            out,
            "size of the per-pose files by `outputs:` choice (upper bounds: samples compress less than a run; the summary and profile are small):"
        );
        let mine = plan.outputs;
        for size in &estimate.output_sizes {
            let _ = writeln!(
                out,
                "  {:<48} {:>10}  {}",
                size.choice,
                bytes_text(size.bytes),
                size.file
            );
        }
        if let Some(bytes) = estimate.experiment_bytes {
            let files = match (mine.writes_poses(), mine.admissibility) {
                (true, true) => "poses.parquet and admissibility.parquet",
                (true, false) => POSES_FILE,
                (false, true) => "admissibility.parquet",
                (false, false) => "no per-pose file",
            };
            let _ = writeln!(
                out,
                "  this experiment's `outputs:` write {files}: about {}",
                bytes_text(bytes)
            );
        }
    }
    out
}

/// The methods whose sampled iterations are heavy-tailed, with what a long pose costs: their
/// share above rests on the few poses of the run that iterate long, which the sample may miss.
fn heavy_tails_text(estimate: &cablebench_runner::Estimate) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    for m in estimate.methods.iter().filter(|m| m.heavy_tailed()) {
        let (median, max) = m.iterations;
        let limit = if m.at_limit > 0 {
            format!(", {} sampled pose(s) at its iteration limit", m.at_limit)
        } else {
            String::new()
        };
        let cost = m.per_iteration.map_or(String::new(), |t| {
            format!(
                "; about {} per iteration, so {} iterations cost {}",
                cablebench_report::format_duration(t.as_secs_f64() * 1e9),
                cablebench_runner::grouped(max as usize),
                cablebench_report::format_duration((t * max).as_secs_f64() * 1e9)
            )
        });
        let _ = writeln!(
            out,
            "  heavy tail: {} iterates {} times on the median sampled pose and up to {}{limit}{cost}: its time above may be low if more poses of the run iterate that long",
            m.method,
            cablebench_runner::grouped(median as usize),
            cablebench_runner::grouped(max as usize)
        );
    }
    out
}

/// The workers `--threads N` means: N, or one per core for 0.
fn worker_count(threads: usize) -> usize {
    match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    }
}

/// Shortest estimated run that is announced: shorter runs start without a word.
const ANNOUNCE_FROM: Duration = Duration::from_secs(3);

/// Before a run: its cost from a short timed sample of its own poses, and the methods that
/// take most of it, when the run is long enough for that to matter.
fn announce_cost(plan: &cablebench_experiment::Plan, threads: usize) {
    let threads = worker_count(threads);
    let estimate = cablebench_runner::estimate(plan, cablebench_runner::SAMPLE_POSES);
    let total = estimate.total();
    let wall = total.div_f64(threads as f64);
    if wall < ANNOUNCE_FROM {
        return;
    }
    eprintln!(
        "estimate from {} timed poses: about {:.0} s of solving on {threads} thread(s)",
        estimate.sampled_poses,
        wall.as_secs_f64()
    );
    for m in estimate.slowest().into_iter().take(3) {
        let share = m.time.as_secs_f64() / total.as_secs_f64().max(1e-12);
        if share < 0.10 {
            break;
        }
        eprintln!(
            "  {} on {} poses: about {:.0} s, {:.0} % of this run",
            m.method,
            cablebench_runner::grouped(m.poses),
            m.time.div_f64(threads as f64).as_secs_f64(),
            100.0 * share
        );
    }
    eprint!("{}", heavy_tails_text(&estimate));
}

fn reproduce_paper(threads: usize) -> Result<()> {
    let repo = repository()?;
    let file = repo.join("experiments/paper.yaml");
    let plan = cablebench_experiment::load(&file)?;
    let out_dir = repo.join("results").join(&plan.name);
    let committed = counts(&out_dir);
    let options = cablebench_runner::RunOptions {
        out_dir: out_dir.clone(),
        threads,
        force: true,
        progress: true,
        batch_poses: cablebench_runner::DEFAULT_BATCH_POSES,
        cancel: interrupt_flag(),
        shard: None,
    };
    announce_cost(&plan, threads);
    let manifest = cablebench_runner::run(&plan, &options)?;
    warn_notes(&plan);
    say!(
        "{}: {} rows; solved in {:.2} s, written in {:.2} s on {} -> {}",
        plan.name,
        manifest.rows,
        manifest.solve_seconds,
        manifest.write_seconds,
        threads_text(manifest.threads),
        out_dir.display()
    );
    let report_dir = repo.join("reports").join(&plan.name);
    report(&out_dir, Some(report_dir.clone()), false)?;
    // Did the rerun reproduce the numbers that were there (admissible counts and mean μ, to the
    // bit; timing, host and commit always change)?
    match (committed, counts(&out_dir)) {
        (Some(before), Some(after)) if before == after => say!(
            "the reproduced numbers equal the previous results ({} summary rows, admissible counts and mean μ to the bit)",
            after.len()
        ),
        (Some(before), Some(after)) => {
            let changed = after
                .iter()
                .filter(|(k, v)| before.get(*k) != Some(*v))
                .count();
            say!(
                "the reproduced numbers DIFFER from the previous results in {changed} of {} summary rows (see git diff {})",
                after.len(),
                out_dir.join(SUMMARY_FILE).display()
            );
        }
        _ => say!("no previous results to compare with"),
    }
    say!(
        "wrote {} and {}",
        report_dir.join("README.md").display(),
        report_dir.join("report.html").display()
    );
    Ok(())
}

/// What `bench` times and where it records it.
struct BenchTarget {
    robots: Vec<String>,
    pose_sets: Vec<String>,
    methods: Vec<String>,
    record: Option<PathBuf>,
}

fn bench(
    file: &std::path::Path,
    threads: usize,
    repeat: usize,
    write: bool,
    scratch: Option<PathBuf>,
    target: BenchTarget,
) -> Result<()> {
    let plan = bench_plan(file, &target)?;
    let pool = cablebench_runner::thread_pool(threads)?;
    let threads = pool.current_num_threads();
    let solves = plan.pose_count() * plan.methods.len();
    say!(
        "{}: {} poses x {} methods (static-workspace included) = {solves} solves, {threads} threads, {}",
        plan.name,
        plan.pose_count(),
        plan.methods.len(),
        if write { "solve + Parquet writing" } else { "solve stage only" }
    );
    let own_scratch = scratch.is_none();
    let dir = scratch.unwrap_or_else(|| {
        std::env::temp_dir().join(format!("cablebench-bench-{}", std::process::id()))
    });
    // Our own scratch folder goes however the benchmark ends (an error, an interrupt).
    let _scratch = (write && own_scratch).then(|| RemoveOnDrop(dir.clone()));
    let cancel = interrupt_flag();
    let mut totals = Vec::with_capacity(repeat);
    let mut solve_times = Vec::with_capacity(repeat);
    let mut written_bytes: Vec<(String, u64)> = Vec::new();
    let mut stages = Vec::new();
    for run in 1..=repeat {
        let timed = if write {
            bench_written(&plan, threads, &dir, cancel.clone())?
        } else {
            bench_solved(&plan, &pool)
        };
        say_repetition(run, &timed, plan.pose_count(), solves)?;
        totals.push(timed.total);
        solve_times.push(timed.solve);
        stages.extend(timed.stages);
        written_bytes = timed.files;
    }
    let total = cablebench_results::median(&totals);
    say!(
        "median of {repeat}: {total:.2} s wall (solve {:.2} s): {:.0} poses/s, {:.0} solves/s",
        cablebench_results::median(&solve_times),
        plan.pose_count() as f64 / total,
        solves as f64 / total
    );
    if !written_bytes.is_empty() {
        let files: Vec<String> = written_bytes
            .iter()
            .map(|(name, bytes)| format!("{name} {}", bytes_text(*bytes as f64)))
            .collect();
        say!("files written: {}", files.join(", "));
    }
    if let Some(results) = &target.record {
        let mut record = cablebench_runner::bench_record(&plan, threads, write, &totals);
        record.written_bytes = written_bytes;
        record.stages = stages;
        let label = cablebench_runner::bench_label(
            &target.robots,
            &target.pose_sets,
            &target.methods,
            threads,
            write,
        );
        let path = cablebench_runner::write_bench_record(results, &label, &record)?;
        say!("recorded -> {}", path.display());
    }
    Ok(())
}

/// The experiment in `file` restricted to `target`'s robots, pose sets and methods.
fn bench_plan(file: &Path, target: &BenchTarget) -> Result<cablebench_experiment::Plan> {
    // `static-workspace` names the test every pose runs anyway: alone, it times the test alone.
    let is_test = |m: &String| m == cablebench_results::STATIC_WORKSPACE_ID;
    let methods: Vec<String> = target
        .methods
        .iter()
        .filter(|m| !is_test(m))
        .cloned()
        .collect();
    let mut plan = cablebench_experiment::load(file)?.restricted(
        &target.robots,
        &target.pose_sets,
        &methods,
    )?;
    if methods.is_empty() && !target.methods.is_empty() {
        plan.methods
            .retain(|m| cablebench_tda::runs_always(m.meta()));
    }
    Ok(plan)
}

/// One timed repetition of `bench`.
struct BenchRun {
    /// Seconds solving.
    solve: f64,
    /// Seconds writing beyond the solve.
    written: f64,
    /// Wall seconds in all.
    total: f64,
    /// The files written and their sizes (none for the solve stage alone).
    files: Vec<(String, u64)>,
    /// The writing side's stages (none for the solve stage alone).
    stages: Option<cablebench_results::StageSeconds>,
}

/// Prints repetition `run` of `bench`: its times and rates, and its stages when it wrote.
fn say_repetition(run: usize, timed: &BenchRun, poses: usize, solves: usize) -> Result<()> {
    let (solve, total) = (timed.solve, timed.total);
    say!(
        "  run {run}: {total:.2} s wall (solve {solve:.2} s{}): {:.0} poses/s, {:.0} solves/s",
        match timed.stages {
            Some(_) => format!(", write {:.2} s", timed.written),
            None => String::new(),
        },
        poses as f64 / total,
        solves as f64 / total
    );
    if let Some(stages) = &timed.stages {
        say!("         {}", stages_text(stages));
    }
    Ok(())
}

/// "1 thread", "2 threads".
fn threads_text(threads: usize) -> String {
    match threads {
        1 => "1 thread".to_string(),
        n => format!("{n} threads"),
    }
}

/// The split of a written run's time beside solving, as `bench` prints it.
fn stages_text(s: &cablebench_results::StageSeconds) -> String {
    format!(
        "thread time beside solving: summary fold {:.2} s, encoding {:.2} s, writing {:.2} s \
         (of which hashing {:.2} s), summary files {:.2} s",
        s.summary_fold, s.encode, s.write, s.hash, s.summary_files
    )
}

/// One run of `plan` written into `dir` as `run` writes it.
fn bench_written(
    plan: &cablebench_experiment::Plan,
    threads: usize,
    dir: &Path,
    cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
) -> Result<BenchRun> {
    // Each repetition writes new files, as a first run does: deleting the previous
    // repetition's 0.5 GB outside the timing also drops its unwritten pages.
    for name in [
        POSES_FILE,
        cablebench_results::ADMISSIBILITY_FILE,
        SUMMARY_FILE,
        cablebench_results::PROFILE_FILE,
        MANIFEST_FILE,
    ] {
        let path = dir.join(name);
        if path.exists() {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    let start = std::time::Instant::now();
    let options = cablebench_runner::RunOptions {
        out_dir: dir.to_path_buf(),
        threads,
        force: true,
        progress: false,
        batch_poses: cablebench_runner::DEFAULT_BATCH_POSES,
        cancel,
        shard: None,
    };
    let manifest = cablebench_runner::run(plan, &options)?;
    warn_notes(plan);
    Ok(BenchRun {
        solve: manifest.solve_seconds,
        written: manifest.write_seconds,
        total: start.elapsed().as_secs_f64(),
        stages: manifest.stages,
        files: manifest
            .files
            .iter()
            .map(|f| (f.name.clone(), f.bytes))
            .collect(),
    })
}

/// One run of `plan`'s solve stage: the same batched loop as `run`, each solved batch dropped
/// instead of written.
fn bench_solved(
    plan: &cablebench_experiment::Plan,
    pool: &cablebench_runner::ThreadPool,
) -> BenchRun {
    let start = std::time::Instant::now();
    let solved: Result<(), std::convert::Infallible> = cablebench_runner::execute_batches(
        plan,
        pool,
        false,
        cablebench_runner::DEFAULT_BATCH_POSES,
        |_| Ok(()),
    );
    let Ok(()) = solved;
    let total = start.elapsed().as_secs_f64();
    BenchRun {
        solve: total,
        written: 0.0,
        total,
        files: Vec::new(),
        stages: None,
    }
}

/// Removes a folder when dropped.
struct RemoveOnDrop(PathBuf);

impl Drop for RemoveOnDrop {
    fn drop(&mut self) {
        if self.0.exists() {
            if let Err(e) = std::fs::remove_dir_all(&self.0) {
                eprintln!(
                    "warning: cannot remove the scratch folder {}: {e}",
                    self.0.display()
                );
            }
        }
    }
}

/// A flag set by the first SIGINT or SIGTERM, for the runner to stop at the next batch and
/// remove its temporary files; a second signal ends the process at once.
fn interrupt_flag() -> Option<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, 130, flag.clone()).ok()?;
        signal_hook::flag::register(signal, flag.clone()).ok()?;
    }
    Some(flag)
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Init(args) => init(args),
        Command::Validate { files } => validate(&files),
        Command::Estimate {
            file,
            threads,
            task_time,
        } => estimate(&file, threads, task_time.as_deref()),
        Command::Run {
            file,
            out,
            threads,
            force,
            batch_poses,
            shard,
        } => run(&file, out, threads, force, batch_poses, shard),
        Command::Report {
            results,
            out,
            summary_only,
        } => report(&results, out, summary_only),
        Command::Merge {
            results,
            experiment,
            force,
        } => merge(&results, experiment, force),
        Command::Slurm {
            file,
            shards,
            partition,
            time,
            cpus_per_task,
            out,
        } => slurm(
            &file,
            shards as usize,
            partition.as_deref(),
            &time,
            cpus_per_task as usize,
            out,
        ),
        Command::ReproducePaper { threads } => reproduce_paper(threads),
        Command::PerfReport {
            history,
            out,
            threshold,
            threshold_general,
        } => perf_report(history, out, threshold, threshold_general),
        Command::Bench {
            file,
            threads,
            repeat,
            write,
            scratch,
            robots,
            pose_sets,
            methods,
            record,
        } => bench(
            &file,
            threads,
            repeat.max(1),
            write,
            scratch,
            BenchTarget {
                robots,
                pose_sets,
                methods,
                record,
            },
        ),
        Command::ListMethods => list_methods(),
        Command::ListSettings => list_settings(),
        Command::Schema => schema(),
    }
}

/// `schema`: the JSON schema of experiment files.
fn schema() -> Result<()> {
    let schema = serde_json::to_string_pretty(&cablebench_experiment::json_schema())?;
    say!("{schema}");
    Ok(())
}

/// `init`: the starter experiment of `robot`, written atomically and loaded back before it is
/// kept (a file that would not load is never left behind).
fn init(args: InitArgs) -> Result<()> {
    let InitArgs {
        robot,
        out,
        poses,
        force,
    } = args;
    let robot = robot.as_path();
    let model = cablebench_experiment::load_robot(robot)?;
    let stem = robot
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let name = match cablebench_results::is_safe_name(&format!("{stem}-starter")) {
        true => format!("{stem}-starter"),
        false => "starter".to_string(),
    };
    let out = out.unwrap_or_else(|| Path::new("experiments").join(format!("{name}.yaml")));
    if out.exists() && !force {
        anyhow::bail!("{} exists; pass --force to overwrite it", out.display());
    }
    let dir = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let file = relative_path(&dir, robot)?;
    let id = match cablebench_results::is_safe_name(&stem) {
        true => stem.as_str(),
        false => "robot",
    };
    let text =
        cablebench_experiment::starter_experiment(&model, &name, (id, &file), poses as usize);
    let tmp = dir.join(format!(".{name}.yaml.tmp-{}", std::process::id()));
    std::fs::write(&tmp, &text).with_context(|| format!("cannot write {}", tmp.display()))?;
    // Loaded from its final folder's point of view: the robot path is relative to it.
    let checked = cablebench_experiment::load(&tmp);
    let plan = match checked {
        Ok(plan) => plan,
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            return Err(anyhow::anyhow!(
                "the starter experiment for {} does not load: {e}",
                robot.display()
            ));
        }
    };
    std::fs::rename(&tmp, &out).with_context(|| format!("cannot write {}", out.display()))?;
    say!(
        "wrote {}: {} poses, {} methods + static-workspace; next: cablebench run {} && cablebench report results/{name}",
        out.display(),
        plan.pose_count(),
        plan.methods.len() - 1,
        out.display()
    );
    Ok(())
}

/// `to` relative to the folder `from` (both resolved), as the experiment file writes it.
fn relative_path(from: &Path, to: &Path) -> Result<String> {
    let from = from
        .canonicalize()
        .with_context(|| format!("cannot resolve {}", from.display()))?;
    let to = to
        .canonicalize()
        .with_context(|| format!("cannot resolve {}", to.display()))?;
    let (a, b): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut path = PathBuf::new();
    for _ in common..a.len() {
        path.push("..");
    }
    for c in &b[common..] {
        path.push(c);
    }
    Ok(path.to_string_lossy().to_string())
}

/// `validate`: loads each experiment and prints what it holds.
fn validate(files: &[PathBuf]) -> Result<()> {
    for file in files {
        let plan = cablebench_experiment::load(file)?;
        say!(
            "{}: ok ({} robot(s), {} pose set(s), {} poses, {} methods + static-workspace)",
            file.display(),
            plan.robots.len(),
            plan.pose_sets.len(),
            plan.pose_count(),
            plan.methods
                .iter()
                .filter(|m| !cablebench_tda::runs_always(m.meta()))
                .count()
        );
    }
    Ok(())
}

/// `estimate`: times a sample of the experiment and prints the projected cost.
fn estimate(file: &Path, threads: usize, task_time: Option<&str>) -> Result<()> {
    let task = task_time.map(parse_hms).transpose()?;
    let plan = cablebench_experiment::load(file)?;
    // The run's own refusal of a thread count, so both commands say the same.
    if threads > cablebench_runner::MAX_THREADS {
        return Err(cablebench_runner::RunnerError::Threads(threads).into());
    }
    let threads = worker_count(threads);
    let estimate = cablebench_runner::estimate_with_size(&plan, cablebench_runner::SAMPLE_POSES)
        .map_err(|e| anyhow::anyhow!("encoding the sample: {e}"))?;
    say!(
        "{}",
        estimate_text(file, &plan, &estimate, threads, task).trim_end()
    );
    Ok(())
}

/// `run`: executes the experiment (or one shard of it) into its results folder.
fn run(
    file: &Path,
    out: Option<PathBuf>,
    threads: usize,
    force: bool,
    batch_poses: u32,
    shard: Option<String>,
) -> Result<()> {
    let shard = shard
        .as_deref()
        .map(|s| cluster::shard_from(s, |name| std::env::var(name).ok()))
        .transpose()?;
    let plan = cablebench_experiment::load(file)?;
    if let Some(s) = shard {
        // As `slurm` refuses: a shard with no pose could never be merged.
        if s.count > plan.pose_count().max(1) {
            anyhow::bail!(
                "--shard {s}: the experiment has {} poses; at most one shard per pose",
                plan.pose_count()
            );
        }
    }
    let results = out.unwrap_or_else(|| PathBuf::from("results").join(&plan.name));
    let out_dir = match shard {
        Some(s) => results
            .join(cablebench_results::SHARDS_FOLDER)
            .join(s.folder_name()),
        None => results,
    };
    let options = cablebench_runner::RunOptions {
        out_dir: out_dir.clone(),
        threads,
        force,
        progress: true,
        batch_poses: batch_poses as usize,
        cancel: interrupt_flag(),
        shard,
    };
    // The estimate is printed once the folder is locked and checked, never before a
    // refusal of it.
    let manifest = cablebench_runner::run_with(&plan, &options, || {
        if shard.is_none() {
            announce_cost(&plan, threads);
        }
    })?;
    warn_notes(&plan);
    say!(
        "{}: {} poses x {} methods = {} rows; solved in {:.2} s, written in {:.2} s on {} -> {}",
        plan.name,
        manifest.poses,
        manifest.methods.len(),
        manifest.rows,
        manifest.solve_seconds,
        manifest.write_seconds,
        threads_text(manifest.threads),
        out_dir.display()
    );
    Ok(())
}

/// Prints, once on stderr, what the run's methods noted that their rows alone do not say (a
/// plugin that failed, with its last words).
fn warn_notes(plan: &cablebench_experiment::Plan) {
    for note in plan.methods.iter().flat_map(|m| m.notes()) {
        eprintln!("warning: {note}");
    }
}

/// `perf-report`: renders the benchmark history with its regression thresholds.
fn perf_report(
    history: Option<PathBuf>,
    out: Option<PathBuf>,
    threshold: f64,
    threshold_general: f64,
) -> Result<()> {
    for t in [threshold, threshold_general] {
        if !(t.is_finite() && t > 0.0) {
            anyhow::bail!("a threshold must be a positive percentage, not {t}");
        }
    }
    let thresholds = cablebench_report::Thresholds {
        default: threshold,
        general: threshold_general,
    };
    let (history, out) = perf_paths(history, out)?;
    let written = cablebench_report::performance_report(&history, &out, thresholds)?;
    say!(
        "performance report: {} files -> {}",
        written.files.len(),
        written.dir.display()
    );
    Ok(())
}

/// `list-methods`: every registered family with its parameters, sweep axis and outputs.
fn list_methods() -> Result<()> {
    for fam in cablebench_tda::REGISTRY {
        if fam.always_runs() {
            say!(
                "{}\n    always runs (do not list it): {}",
                fam.name(),
                fam.summary()
            );
            continue;
        }
        say!("{}\n    {}", fam.name(), fam.summary());
        for p in fam.params() {
            // A parameter without a default must be given in every method entry.
            let default = p
                .default
                .map_or(" (required)".to_string(), |d| format!(" (default {d})"));
            say!("    {}: {}{default}", p.name, p.summary);
        }
        if let Some(axis) = fam.spec().sweep {
            say!("    (reports chart along {axis})");
        }
        for o in fam.spec().outputs {
            say!("    output column {} [{}]: {}", o.name, o.unit, o.summary);
        }
    }
    Ok(())
}

/// `list-settings`: every solver setting with its default.
fn list_settings() -> Result<()> {
    let defaults = cablebench_tda::Settings::default();
    for info in cablebench_tda::Settings::FIELDS {
        let value = defaults.get(info.name).unwrap_or(f64::NAN);
        let value = match info.kind {
            cablebench_tda::SettingKind::Count => format!("{value}"),
            cablebench_tda::SettingKind::Positive => format!("{value:e}"),
        };
        say!("{} (default {value})", info.name);
        say!("    {}", info.summary.trim());
    }
    Ok(())
}
