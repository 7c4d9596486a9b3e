//! Streaming solved batches into Parquet and writing all three files atomically.

use crate::encode::{
    AdmissibilityEncoder, AdmissibilityWriter, BatchEncoder, EncodedGroup, GroupFile, PosesEncoder,
    PosesWriter,
};
use crate::execute::{execute_shard, method_ids, Batch, OutputLayout};
use crate::manifest::{self, HashingWriter, IoErrorSlot};
use crate::summary::SummaryBuilder;
use crate::RunnerError;
use cablebench_experiment::{Plan, Shard};
use cablebench_results::{
    FileDigest, FileRecord, LockError, Manifest, ShardRecord, StageSeconds, ADMISSIBILITY_FILE,
    HISTOGRAM_FILE, HULL_FILE, MANIFEST_FILE, POSES_FILE, PROFILE_FILE, SUMMARY_FILE, TALLIES_FILE,
};
use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Overwrite existing results.
    pub force: bool,
    /// Show a progress line when stderr is a terminal.
    pub progress: bool,
    /// Poses solved and written per batch (one Parquet row group); results do not depend on
    /// it. [`DEFAULT_BATCH_POSES`] unless testing.
    pub batch_poses: usize,
    /// Set (by a signal handler) to stop the run after the batch in progress: the run then
    /// removes its temporary file and fails with [`RunnerError::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
    /// Run one shard of the plan only ([`Plan::shard_ranges`]); the folder then also holds
    /// the shard's mergeable summary state (`tallies.json`) and its manifest says which shard
    /// it is. `None` runs every pose.
    pub shard: Option<Shard>,
}

/// Poses solved and written per batch (one Parquet row group): bounds memory to a few tens of
/// MB whatever the grid, while keeping row groups large enough to read fast.
pub const DEFAULT_BATCH_POSES: usize = 4096;

/// The files a run writes (a shard also writes [`TALLIES_FILE`]).
pub(crate) const FILES: [&str; 8] = [
    POSES_FILE,
    HULL_FILE,
    ADMISSIBILITY_FILE,
    SUMMARY_FILE,
    PROFILE_FILE,
    HISTOGRAM_FILE,
    TALLIES_FILE,
    MANIFEST_FILE,
];

/// A rayon pool with `threads` workers (0: one per core).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, RunnerError> {
    if threads > MAX_THREADS {
        return Err(RunnerError::Threads(threads));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|_| RunnerError::Threads(threads))
}

/// The most worker threads a run accepts: beyond any machine it runs on, and far below what
/// exhausts the operating system's thread limit.
pub const MAX_THREADS: usize = 1024;

/// Creates `dir` and takes its exclusive lock (see [`cablebench_results::lock_folder`]).
pub fn lock_folder(dir: &Path) -> Result<std::fs::File, RunnerError> {
    cablebench_results::lock_folder(dir).map_err(|e| match e {
        LockError::Busy => RunnerError::Busy(dir.to_path_buf()),
        LockError::Io(path, cause) => RunnerError::Io { path, cause },
    })
}

/// Refuses existing results without `force`, checks the folder (created by [`lock_folder`]) is
/// writable and removes an old manifest (so an interrupted overwrite never looks complete).
/// Call with the folder's lock held.
pub(crate) fn prepare_output(out: &Path, force: bool) -> Result<(), RunnerError> {
    remove_stale_temporaries(out);
    if !force {
        if let Some(existing) = FILES.iter().map(|f| out.join(f)).find(|p| p.exists()) {
            return Err(RunnerError::Exists(
                existing.parent().unwrap_or(out).to_path_buf(),
            ));
        }
    }
    // Probe writability before spending minutes solving.
    let probe = out.join(format!(".write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|cause| RunnerError::Io {
        path: out.to_path_buf(),
        cause,
    })?;
    let _ = std::fs::remove_file(&probe);
    // The manifest marks a complete run: remove the old one first so an interrupted overwrite
    // never looks complete.
    remove_if_present(&out.join(MANIFEST_FILE))
}

/// Removes `path` if it exists.
pub(crate) fn remove_if_present(path: &Path) -> Result<(), RunnerError> {
    if path.exists() {
        std::fs::remove_file(path).map_err(|cause| RunnerError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
    }
    Ok(())
}

/// Runs `plan` and writes its results into `options.out_dir`.
pub fn run(plan: &Plan, options: &RunOptions) -> Result<Manifest, RunnerError> {
    run_with(plan, options, || {})
}

/// [`run`], calling `before_solving` once the output folder is locked and checked (so that
/// what it prints, such as a cost estimate, never precedes a refusal of the folder).
pub fn run_with(
    plan: &Plan,
    options: &RunOptions,
    before_solving: impl FnOnce(),
) -> Result<Manifest, RunnerError> {
    let out = &options.out_dir;
    // Before the folder exists: a refused thread count leaves nothing behind.
    let pool = thread_pool(options.threads)?;
    // Held until the manifest is written: a second run into this folder fails at once.
    let _lock = lock_folder(out)?;
    prepare_output(out, options.force)?;
    before_solving();
    let started = manifest::now_rfc3339();
    let t0 = Instant::now();
    let keep = plan.outputs;
    // Each file is written to a temporary sibling, renamed only when every batch is in: a
    // failed or interrupted run leaves neither.
    let poses_file = keep
        .writes_poses()
        .then(|| TempFile::new(out.join(POSES_FILE)));
    let admissibility_file = keep
        .admissibility
        .then(|| TempFile::new(out.join(ADMISSIBILITY_FILE)));
    let mut summary = SummaryBuilder::new(plan);
    let streamed = stream(
        plan,
        options,
        &pool,
        (poses_file.as_ref(), admissibility_file.as_ref()),
        &mut summary,
        t0,
    );
    if cancelled(options) {
        // The temporary files are removed when dropped; nothing else exists.
        return Err(RunnerError::Interrupted(out.to_path_buf()));
    }
    let streamed = streamed.map_err(|(path, message)| RunnerError::Parquet { path, message })?;
    for file in [poses_file, admissibility_file].into_iter().flatten() {
        file.commit()?;
    }
    let hulls_started = Instant::now();
    let hull_file = write_hulls(plan, options, &pool)?;
    let solve_seconds = streamed.solve_seconds + hulls_started.elapsed().as_secs_f64();
    if cancelled(options) {
        return Err(RunnerError::Interrupted(out.to_path_buf()));
    }
    let summary_started = Instant::now();
    let mut stages = streamed.stages;
    let mut files = write_remaining(plan, options, summary, streamed.records)?;
    stages.summary_files = summary_started.elapsed().as_secs_f64();
    files.extend(hull_file);
    let write_seconds = t0.elapsed().as_secs_f64() - solve_seconds;
    let threads = pool.current_num_threads();
    let times = (solve_seconds, write_seconds);
    let mut manifest = describe_run(plan, threads, started, times, streamed.rows, files);
    manifest.stages = Some(stages);
    if let Some(shard) = options.shard {
        manifest.poses = plan.shard_pose_count(Some(shard));
        manifest.shard = Some(ShardRecord {
            index: shard.index,
            count: shard.count,
            poses: manifest.poses,
        });
    }
    // Serialized inside the write: a failure is an error, never an empty manifest.
    write_atomic(&out.join(MANIFEST_FILE), |path| {
        let json = serde_json::to_string_pretty(&manifest).map_err(|e| e.to_string())?;
        std::fs::write(path, json.as_bytes()).map_err(|e| e.to_string())
    })?;
    Ok(manifest)
}

/// Solves and writes the plan's hulls ([`HULL_FILE`]) when it has some: in a sharded run, the
/// first shard only (the merge takes its file). Otherwise removes an earlier run's file.
fn write_hulls(
    plan: &Plan,
    options: &RunOptions,
    pool: &rayon::ThreadPool,
) -> Result<Option<FileRecord>, RunnerError> {
    let path = options.out_dir.join(HULL_FILE);
    let first_shard = options.shard.is_none_or(|s| s.index == 1);
    if plan.hulls.is_empty() || !first_shard {
        remove_if_present(&path)?;
        return Ok(None);
    }
    let runs = crate::hull::solve_hulls(plan, pool);
    let frame = crate::hull::hull_frame(plan, &runs)
        .map_err(|e| parquet_err(&options.out_dir, HULL_FILE, e))?;
    Ok(Some(write_parquet(&frame, &path)?))
}

/// Whether the run was asked to stop (by a signal).
fn cancelled(options: &RunOptions) -> bool {
    options
        .cancel
        .as_ref()
        .is_some_and(|c| c.load(Ordering::Relaxed))
}

/// After the per-pose files are in place: removes the per-pose and profile files this run does
/// not write (a rerun with other outputs must not leave the previous run's beside the new
/// ones), writes a shard's tallies and the summary files, and returns every file's record.
fn write_remaining(
    plan: &Plan,
    options: &RunOptions,
    summary: SummaryBuilder,
    mut files: Vec<FileRecord>,
) -> Result<Vec<FileRecord>, RunnerError> {
    let out = &options.out_dir;
    if !plan.outputs.writes_poses() {
        remove_if_present(&out.join(POSES_FILE))?;
    }
    if !plan.outputs.admissibility {
        remove_if_present(&out.join(ADMISSIBILITY_FILE))?;
    }
    if options.shard.is_some() {
        let json = serde_json::to_vec(&summary.state()).map_err(|e| RunnerError::Parquet {
            path: out.join(TALLIES_FILE),
            message: e.to_string(),
        })?;
        files.push(write_bytes(&out.join(TALLIES_FILE), &json)?);
    }
    if plan.pose_sets.iter().all(|s| s.poses.z_levels().is_none()) {
        remove_if_present(&out.join(PROFILE_FILE))?;
    }
    files.extend(write_summary(summary, out)?);
    Ok(files)
}

/// The byte sink of a per-pose file: its temporary file, buffered and hashed.
type FileSink = HashingWriter<std::io::BufWriter<std::fs::File>>;

/// Where a per-pose file goes: its final path and its sink's I/O error (so a full disk is
/// reported as itself, not as the encoder's wrapping).
#[derive(Clone)]
struct FilePlace {
    path: PathBuf,
    io: IoErrorSlot,
}

impl FilePlace {
    /// An error on this file, explained by the sink's I/O error if there was one.
    fn err(&self, message: String) -> (PathBuf, String) {
        (self.path.clone(), self.io.explain(message))
    }
}

/// Creates `file`'s temporary file and the encoder and file `new` makes over it: the two
/// halves of a streamed per-pose file, which run on different threads (the encoder, with where
/// the file goes, on the writer thread; the file on the I/O thread).
fn open_stream<E>(
    file: &TempFile,
    new: impl FnOnce(FileSink) -> Result<(E, GroupFile<FileSink>), String>,
) -> Result<((E, FilePlace), OpenFile), (PathBuf, String)> {
    let created = file
        .create()
        .map_err(|e| (file.path.clone(), e.to_string()))?;
    let sink = HashingWriter::new(std::io::BufWriter::new(created));
    let place = FilePlace {
        path: file.path.clone(),
        io: sink.io_errors(),
    };
    let (encoder, file) = new(sink).map_err(|m| place.err(m))?;
    let open = OpenFile {
        file,
        place: place.clone(),
    };
    Ok(((encoder, place), open))
}

/// A per-pose file's half on the I/O thread: its row groups are appended in order.
struct OpenFile {
    file: GroupFile<FileSink>,
    place: FilePlace,
}

impl OpenFile {
    /// Closes the file (its footer, then the sink), recorded as `name`; with the seconds its
    /// hashing took.
    fn finish(self, name: &str) -> Result<(FileRecord, f64), (PathBuf, String)> {
        let place = self.place;
        let sink = self.file.finish().map_err(|m| place.err(m))?;
        let hashing = sink.hash_seconds();
        let record = sink.finish(name).map_err(|e| place.err(e.to_string()))?;
        Ok((record, hashing))
    }
}

/// What streaming the solved batches produced.
struct Streamed {
    /// The per-pose files written.
    records: Vec<FileRecord>,
    /// Rows solved.
    rows: usize,
    /// Seconds from the run's start until the last batch was solved.
    solve_seconds: f64,
    /// The busy time of the fold, the encoding, the writing and the hashing.
    stages: StageSeconds,
}

/// The encoders of the per-pose files being streamed (`poses.parquet`,
/// `admissibility.parquet`), with where each file goes.
type Encoders = (
    Option<(PosesEncoder, FilePlace)>,
    Option<(AdmissibilityEncoder, FilePlace)>,
);

/// The files being streamed, on the I/O thread: `poses.parquet`, `admissibility.parquet`.
type OpenFiles = (Option<OpenFile>, Option<OpenFile>);

/// Which per-pose file an encoded row group belongs to.
#[derive(Debug, Clone, Copy)]
enum Target {
    Poses,
    Admissibility,
}

/// The writer thread: folds each batch received into `summary` while it encodes it into the
/// per-pose files (both as tasks on `pool`, side by side), and hands the encoded groups to the
/// I/O thread (`groups`), until the channel closes; returns the seconds spent folding and
/// encoding.
fn encode_batches(
    receive: std::sync::mpsc::Receiver<Batch<'_>>,
    pool: &rayon::ThreadPool,
    (summary, mut scratch): (&mut SummaryBuilder, Option<SummaryBuilder>),
    encoders: &Encoders,
    groups: std::sync::mpsc::SyncSender<(Target, EncodedGroup)>,
    slowdown: Slowdown,
) -> Result<[Duration; 2], (PathBuf, String)> {
    let (mut folding, mut encoding) = (Duration::ZERO, Duration::ZERO);
    for batch in receive {
        // One batch's fold and encoding are independent: run together, their tasks keep both
        // workers busy where either alone ends with one long task.
        let fold = || {
            let busy = summary.add(&batch);
            busy + scratch.as_mut().map_or(Duration::ZERO, |s| s.add(&batch))
        };
        let (busy, encoded) =
            pool.install(|| rayon::join(fold, || encode_batch(&batch, encoders, slowdown)));
        folding += busy;
        for (target, group, place) in encoded? {
            encoding += group.busy;
            // A closed channel means the I/O thread failed; its error is the one reported.
            groups
                .send((target, group))
                .map_err(|_| place.err("the file writer stopped".into()))?;
        }
    }
    Ok([folding, encoding])
}

/// A batch's row group for one per-pose file, with where it goes.
type Encoded<'e> = (Target, EncodedGroup, &'e FilePlace);

/// `batch` encoded for each per-pose file being written (the admissibility file first).
fn encode_batch<'e>(
    batch: &Batch<'_>,
    (poses, admissibility): &'e Encoders,
    slowdown: Slowdown,
) -> Result<Vec<Encoded<'e>>, (PathBuf, String)> {
    let mut out = Vec::new();
    if let (Slowdown::Encode, Some((encoder, place))) = (slowdown, poses) {
        encoder.encode(batch).map_err(|m| place.err(m))?;
    }
    if let Some((encoder, place)) = admissibility {
        let group = encoder.encode(batch).map_err(|m| place.err(m))?;
        out.push((Target::Admissibility, group, place));
    }
    if let Some((encoder, place)) = poses {
        let group = encoder.encode(batch).map_err(|m| place.err(m))?;
        out.push((Target::Poses, group, place));
    }
    Ok(out)
}

/// The I/O thread: appends each encoded group received to its file (writing and hashing it),
/// until the channel closes; returns the files, to be finished, and the seconds spent writing.
/// It runs beside the writer thread, so that the next batch is folded and encoded while one is
/// written: done on the writer thread, writing left both cores idle about a tenth of the run.
fn write_groups(
    receive: std::sync::mpsc::Receiver<(Target, EncodedGroup)>,
    (mut poses, mut admissibility): OpenFiles,
) -> Result<(OpenFiles, Duration), (PathBuf, String)> {
    let mut writing = Duration::ZERO;
    for (target, group) in receive {
        let open = match target {
            Target::Poses => poses.as_mut(),
            Target::Admissibility => admissibility.as_mut(),
        };
        let Some(open) = open else { continue };
        let started = Instant::now();
        open.file.write(group).map_err(|m| open.place.err(m))?;
        writing += started.elapsed();
    }
    Ok(((poses, admissibility), writing))
}

/// A deliberate slowdown of one writing stage, for the performance gate's own test
/// (`.ci/perf-gate-selftest` proves that the gate's whole-run workloads catch a slower summary
/// fold or encoder): `CABLEBENCH_GATE_SLOWDOWN=summary` folds every batch a second time into a
/// scratch summary, `encode` encodes every batch of `poses.parquet` a second time. Unset, or any
/// other value, changes nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slowdown {
    None,
    Summary,
    Encode,
}

impl Slowdown {
    fn from_env() -> Self {
        match std::env::var("CABLEBENCH_GATE_SLOWDOWN").as_deref() {
            Ok("summary") => Slowdown::Summary,
            Ok("encode") => Slowdown::Encode,
            _ => Slowdown::None,
        }
    }
}

/// Opens the per-pose files of `plan` that are written (`poses`, `admissibility`), each split
/// into its encoder and its file ([`open_stream`]).
fn open_streams(
    plan: &Plan,
    (poses_file, admissibility_file): (Option<&TempFile>, Option<&TempFile>),
) -> Result<(Encoders, OpenFiles), (PathBuf, String)> {
    let ids = method_ids(plan);
    let layout = OutputLayout::of(plan);
    let new_poses = |sink| {
        PosesWriter::for_plan(sink, plan, &ids, &layout, plan.outputs).map(PosesWriter::into_parts)
    };
    let (poses_encoder, poses) = poses_file
        .map(|t| open_stream(t, new_poses))
        .transpose()?
        .unzip();
    let new_admissibility =
        |sink| AdmissibilityWriter::new(sink, &ids).map(AdmissibilityWriter::into_parts);
    let (admissibility_encoder, admissibility) = admissibility_file
        .map(|t| open_stream(t, new_admissibility))
        .transpose()?
        .unzip();
    Ok((
        (poses_encoder, admissibility_encoder),
        (poses, admissibility),
    ))
}

/// Solves the plan (or `options.shard` of it) batch by batch, adding each batch to `summary`
/// and streaming its rows into the per-pose files `(poses, admissibility)` that are written;
/// `t0` is the run's start.
///
/// Three stages overlap: this thread has later batches solved (its work as pool tasks) while a
/// writer thread folds and encodes batch k + 1 (as tasks on the same pool, so the cores stay
/// busy with whichever work is ready) and an I/O thread writes and hashes batch k. Each hands
/// over through a small bounded channel (three solved batches, two encoded groups), so at most
/// five batches' rows (three waiting, one being solved, one being encoded) and three encoded
/// groups are alive at a time.
fn stream(
    plan: &Plan,
    options: &RunOptions,
    pool: &rayon::ThreadPool,
    (poses_file, admissibility_file): (Option<&TempFile>, Option<&TempFile>),
    summary: &mut SummaryBuilder,
    t0: Instant,
) -> Result<Streamed, (PathBuf, String)> {
    let (encoders, files) = open_streams(plan, (poses_file, admissibility_file))?;
    let poses_path = options.out_dir.join(POSES_FILE);
    let mut rows = 0usize;
    std::thread::scope(|scope| {
        // Three solved batches may wait for the writer: with one, the solver stopped whenever
        // the writer's tasks (which the pool takes after the solver's own) fell behind, and the
        // writer's last tasks of a batch then ran with a core idle.
        let (send, receive) = std::sync::mpsc::sync_channel::<Batch<'_>>(3);
        let (send_group, receive_group) = std::sync::mpsc::sync_channel(2);
        let slowdown = Slowdown::from_env();
        let scratch = (slowdown == Slowdown::Summary).then(|| SummaryBuilder::new(plan));
        let io = scope.spawn(move || write_groups(receive_group, files));
        // The fold and the encoding of a batch run on the writer thread (their work as pool
        // tasks) while this thread has the next ones solved: neither waits for the other.
        let encoders = &encoders;
        let encoder = scope.spawn(move || {
            let summaries = (summary, scratch);
            encode_batches(receive, pool, summaries, encoders, send_group, slowdown)
        });
        // This thread is no pool worker: while it waits for the writer to take a batch, every
        // worker can fold and encode.
        let solved = execute_shard(
            plan,
            options.shard,
            pool,
            options.progress,
            options.batch_poses,
            |batch| {
                if cancelled(options) {
                    return Err(());
                }
                rows += batch.rows.len();
                // A closed channel means the writer failed; its error is reported below.
                send.send(batch).map_err(|_| ())
            },
        );
        drop(send);
        let solve_seconds = t0.elapsed().as_secs_f64();
        let panicked = |what: &str| (poses_path.clone(), format!("the {what} thread panicked"));
        let encoded = encoder.join().map_err(|_| panicked("Parquet writer"))?;
        // The I/O thread's error first: a failed write stops the writer thread too.
        let (files, writing) = io.join().map_err(|_| panicked("file writer"))??;
        let [folding, encoding] = encoded?;
        solved.map_err(|()| (poses_path.clone(), "the Parquet writer stopped".to_string()))?;
        let mut stages = StageSeconds {
            summary_fold: folding.as_secs_f64(),
            encode: encoding.as_secs_f64(),
            write: writing.as_secs_f64(),
            ..StageSeconds::default()
        };
        let records = finish_streams(files, &mut stages)?;
        Ok(Streamed {
            records,
            rows,
            solve_seconds,
            stages,
        })
    })
}

/// Closes the per-pose files streamed, adding their hashing time to `stages`; their records.
fn finish_streams(
    (poses, admissibility): OpenFiles,
    stages: &mut StageSeconds,
) -> Result<Vec<FileRecord>, (PathBuf, String)> {
    let mut records = Vec::new();
    if let Some(file) = admissibility {
        let (record, hashing) = file.finish(ADMISSIBILITY_FILE)?;
        records.push(record);
        stages.hash += hashing;
    }
    if let Some(file) = poses {
        let (record, hashing) = file.finish(POSES_FILE)?;
        records.push(record);
        stages.hash += hashing;
    }
    Ok(records)
}

/// Writes `summary.parquet` and, when the plan has a grid pose set, [`PROFILE_FILE`] into
/// `out`, returning their records.
pub(crate) fn write_summary(
    summary: SummaryBuilder,
    out: &Path,
) -> Result<Vec<FileRecord>, RunnerError> {
    let mut files = Vec::new();
    let profile = summary
        .profile()
        .map_err(|e| parquet_err(out, PROFILE_FILE, e))?;
    if let Some(profile) = profile {
        files.push(write_parquet(&profile, &out.join(PROFILE_FILE))?);
    }
    let histograms = summary
        .histograms()
        .map_err(|e| parquet_err(out, HISTOGRAM_FILE, e))?;
    match histograms {
        Some(h) => files.push(write_parquet(&h, &out.join(HISTOGRAM_FILE))?),
        None => remove_if_present(&out.join(HISTOGRAM_FILE))?,
    }
    let summary_df = summary
        .finish()
        .map_err(|e| parquet_err(out, SUMMARY_FILE, e))?;
    files.push(write_parquet(&summary_df, &out.join(SUMMARY_FILE))?);
    Ok(files)
}

/// The manifest of a finished run of `plan` (every pose; a shard's sets its own count).
pub(crate) fn describe_run(
    plan: &Plan,
    threads: usize,
    started: String,
    (solve_seconds, write_seconds): (f64, f64),
    rows: usize,
    files: Vec<FileRecord>,
) -> Manifest {
    let (methods, families) = manifest::method_records(plan);
    Manifest {
        experiment: plan.name.clone(),
        experiment_file: plan.source_path.display().to_string(),
        experiment_sha256: manifest::sha256_hex(plan.source_text.as_bytes()),
        experiment_text: plan.source_text.clone(),
        build_commit: manifest::build_commit(),
        experiment_commit: manifest::experiment_commit(&plan.source_path),
        cablebench_version: env!("CARGO_PKG_VERSION").to_string(),
        host: manifest::host(),
        cpu: manifest::cpu(),
        threads,
        started,
        finished: manifest::now_rfc3339(),
        solve_seconds,
        write_seconds,
        stages: None,
        poses: plan.pose_count(),
        rows,
        tolerance: plan.tolerance,
        settings: manifest::setting_records(&plan.settings),
        methods,
        families,
        statuses: manifest::status_names(),
        pose_sets: manifest::pose_set_records(plan),
        robots: manifest::robot_records(plan),
        cable_outputs: manifest::cable_output_records(plan),
        published: manifest::published_record(plan),
        discussion: plan.discussion.clone(),
        recommend: plan.recommend.clone(),
        files,
        shard: None,
        merged_shards: None,
        outputs: plan.outputs,
        reference_workspace: cablebench_results::STATIC_WORKSPACE_ID.to_string(),
    }
}

fn parquet_err(out: &Path, file: &str, e: impl std::fmt::Display) -> RunnerError {
    RunnerError::Parquet {
        path: out.join(file),
        message: e.to_string(),
    }
}

/// Removes temporary files (`.NAME.tmp-PID`) that a killed run left in `out`. Called with the
/// folder's lock held, so no live run can own them.
fn remove_stale_temporaries(out: &Path) {
    let Ok(entries) = std::fs::read_dir(out) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        let ours = FILES
            .iter()
            .any(|f| name.starts_with(&format!(".{f}.tmp-")));
        if ours {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `bytes` to `path` atomically, returning its record.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<FileRecord, RunnerError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    write_atomic(path, |tmp| {
        std::fs::write(tmp, bytes).map_err(|e| e.to_string())
    })?;
    Ok(FileRecord {
        name,
        bytes: bytes.len() as u64,
        digest: FileDigest::of(bytes),
    })
}

/// A file written through a temporary sibling (`.NAME.tmp-PID`): [`TempFile::commit`] renames
/// it into place; dropped uncommitted, the temporary file is removed.
pub(crate) struct TempFile {
    path: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

impl TempFile {
    fn new(path: PathBuf) -> Self {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        TempFile {
            path,
            tmp,
            committed: false,
        }
    }

    fn create(&self) -> std::io::Result<std::fs::File> {
        std::fs::File::create(&self.tmp)
    }

    fn commit(mut self) -> Result<(), RunnerError> {
        self.committed = true;
        std::fs::rename(&self.tmp, &self.path).map_err(|cause| RunnerError::Io {
            path: self.path.clone(),
            cause,
        })
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes through a temporary sibling and renames, so a failure leaves no complete-looking file.
pub(crate) fn write_atomic(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), RunnerError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    if let Err(message) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(RunnerError::Parquet {
            path: path.to_path_buf(),
            message,
        });
    }
    std::fs::rename(&tmp, path).map_err(|cause| RunnerError::Io {
        path: path.to_path_buf(),
        cause,
    })
}

pub(crate) fn write_parquet(df: &DataFrame, path: &Path) -> Result<FileRecord, RunnerError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let mut record = None;
    write_atomic(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        record = Some(frame_to(df, std::io::BufWriter::new(file), &name)?);
        Ok(())
    })?;
    Ok(record.expect("written above"))
}

/// Encodes `df` as Parquet into `sink`, returning the record of the bytes written as `name`;
/// an I/O failure is reported as itself ("No space left on device"), not as the encoder's
/// wrapping of it.
fn frame_to<W: std::io::Write>(df: &DataFrame, sink: W, name: &str) -> Result<FileRecord, String> {
    let sink = HashingWriter::new(sink);
    let io = sink.io_errors();
    let written = crate::encode::write_frame(df, sink).map_err(|m| io.explain(m))?;
    written.finish(name).map_err(|e| io.explain(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::frame_to;
    use polars::prelude::*;

    /// A disk that is full from the first byte.
    struct Full;

    impl std::io::Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::from_raw_os_error(28))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// The I/O thread's half of a run writing to a full disk (Linux's `/dev/full`): the row
    /// group's write fails, and the error named is the disk's, with the file's path.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_full_disk_while_streaming_is_reported_by_the_file_writer() {
        use super::{write_groups, FilePlace, OpenFile, Target};
        use crate::encode::{AdmissibilityWriter, BatchEncoder};
        use crate::execute::{Batch, Rows};
        use crate::manifest::HashingWriter;
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("Linux has /dev/full");
        let sink = HashingWriter::new(std::io::BufWriter::new(full));
        let io = sink.io_errors();
        let ids = ["a".to_string(), "b".to_string()];
        let (encoder, file) = AdmissibilityWriter::new(sink, &ids).unwrap().into_parts();
        // Enough poses that the group is larger than the sink's buffer.
        let poses = 20_000;
        let rows = Rows {
            admissible: (0..2 * poses).map(|r| r % 3 == 0).collect(),
            ..Rows::default()
        };
        let batch = Batch {
            robot: "r",
            pose_set: "grid",
            cables: 8,
            first_pose: 0,
            poses: (0..poses)
                .map(|i| cablebench_model::Pose::at(nalgebra::Vector3::new(i as f64, 0.0, 1.0)))
                .collect(),
            motions: None,
            rows,
        };
        let group = encoder.encode(&batch).unwrap();
        let path = std::path::PathBuf::from("out/admissibility.parquet");
        let place = FilePlace {
            path: path.clone(),
            io,
        };
        let (send, receive) = std::sync::mpsc::sync_channel(1);
        send.send((Target::Admissibility, group)).unwrap();
        drop(send);
        let Err((at, message)) = write_groups(receive, (None, Some(OpenFile { file, place })))
        else {
            panic!("writing to a full disk succeeded");
        };
        assert_eq!(at, path);
        assert!(message.contains("No space left on device"), "{message}");
    }

    #[test]
    fn a_full_disk_is_reported_as_a_full_disk() {
        let df = df!("x" => [1.0f64, 2.0, 3.0]).unwrap();
        let message = frame_to(&df, Full, "summary.parquet").unwrap_err();
        assert!(message.contains("No space left on device"), "{message}");
        assert!(frame_to(&df, Vec::new(), "summary.parquet").is_ok());
    }
}
