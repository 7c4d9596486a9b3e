//! The `external` family: a tension-distribution method written in any language, run as a
//! separate process that speaks the protocol of `plugins/PROTOCOL.md` ([`crate::plugin`]).
//!
//! cablebench starts the command once per worker thread, sends each batch of poses
//! (`W`, `w`, `f_min`, `f_max`, `f_mid` and the pose's number) and reads back per pose the
//! tensions, a status, an iteration count and the method's own time. The method's equation
//! and reference are the plugin's; what this family claims is only this:
//!
//! - **Every answer is checked, not trusted.** A `solved` answer whose tensions miss
//!   `W f = w` by more than the tolerance, or violate the limits the variant's `constraint`
//!   says the plugin enforces, is stored as `wrong-answer` (never admissible); admissibility
//!   is judged from the tensions exactly as for the built-in methods.
//! - **A misbehaving plugin fails its batch, not the run.** A plugin that exits, hangs past
//!   `timeout`, breaks the protocol or answers for the wrong number of poses fails its batch
//!   (rows `plugin-error`), is killed, and is not started again: later batches fail at once,
//!   and the run's notes say what happened, with the end of the plugin's stderr.
//! - **Its own time and the harness's are separate.** A row's time is what the plugin
//!   measured for that pose (a plugin solving a whole batch at once divides its time evenly);
//!   the `overhead_ns` output is the batch's round trip (encoding, pipes, decoding) minus the
//!   plugin's own times, divided evenly over the batch's poses.
//!
//! The conformance suite runs `plugins/python/p2_stdlib.py` (the unconstrained 2-norm in pure
//! Python, through the helper `plugins/python/cablebench_plugin.py`) against the built-in
//! `pnorm` p = 2, so the protocol's encoding is held to an independent computation.

use crate::method::{
    resolve_params, Choice, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, OutputInfo,
    ParamError, ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::plugin::{
    frame_header, split_command, status_of_code, FrameKind, PluginCommand, PluginPool,
    PROTOCOL_VERSION,
};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::DVector;
use std::time::{Duration, Instant};

/// The `external` family.
pub struct ExternalFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "external",
    title: "external",
    summary: "a method in any language, run as a separate process speaking the protocol of plugins/PROTOCOL.md; every answer is checked",
    params: &[
        ParamInfo {
            name: "name",
            summary: "the variant's name in ids and labels (letters, digits, `.`, `_`, `-`)",
            kind: ParamKind::Text,
            default: None,
            id_style: IdStyle::Value,
            examples: &[],
        },
        ParamInfo {
            name: "command",
            summary: "the program and its arguments (split at spaces, quotes keep spaces; no shell; relative paths from the directory cablebench runs in)",
            kind: ParamKind::Text,
            default: None,
            id_style: IdStyle::Hidden,
            examples: &[],
        },
        ParamInfo {
            name: "constraint",
            summary: "the limits the plugin claims its answers satisfy: an answer violating them is a wrong answer",
            kind: ParamKind::Word(&[
                Choice {
                    value: "none",
                    label: "",
                },
                Choice {
                    value: "lower",
                    label: "f ≥ f_min",
                },
                Choice {
                    value: "box",
                    label: "f_min ≤ f ≤ f_max",
                },
            ]),
            default: Some("none"),
            id_style: IdStyle::ValueUnlessDefault,
            examples: &[],
        },
        ParamInfo {
            name: "timeout",
            summary: "seconds a batch may take before the plugin is killed (> 0)",
            kind: ParamKind::Number,
            default: Some("60"),
            id_style: IdStyle::NameValueUnlessDefault,
            examples: &[],
        },
        ParamInfo {
            name: "batch",
            summary: "poses per batch sent to the plugin (a whole number, 1 to 1000000)",
            kind: ParamKind::Number,
            default: Some("4096"),
            id_style: IdStyle::NameValueUnlessDefault,
            examples: &[],
        },
    ],
    role: FamilyRole::Distribution,
    sweep: None,
    cost: None,
    outputs: &[OutputInfo {
        name: "overhead_ns",
        unit: "ns",
        summary: "the protocol's cost per pose: the batch's round trip minus the plugin's own times, over the batch's poses; null where the batch failed",
    }],
};

impl MethodFamily for ExternalFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let bad = |name: &'static str, message: String| ParamError::BadValue {
            family: SPEC.name,
            name,
            message,
        };
        let name = values.word("name");
        let valid_char = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-');
        if name.len() > 40 || !name.chars().all(valid_char) {
            return Err(bad(
                "name",
                format!("`{name}` must be at most 40 letters, digits, `.`, `_` or `-`"),
            ));
        }
        let argv = split_command(&values.word("command")).map_err(|e| bad("command", e))?;
        if let Err(e) = findable(&argv[0]) {
            return Err(bad("command", e));
        }
        let timeout = values.number("timeout").unwrap_or(f64::NAN);
        if !(timeout > 0.0 && timeout.is_finite()) {
            return Err(bad(
                "timeout",
                format!("`{timeout}` is not a number of seconds > 0"),
            ));
        }
        let batch = values.number("batch").unwrap_or(f64::NAN);
        if !((1.0..=1e6).contains(&batch) && batch.fract() == 0.0) {
            return Err(bad(
                "batch",
                format!("`{batch}` is not a whole number from 1 to 1000000"),
            ));
        }
        let constraint = match values.word("constraint").as_str() {
            "lower" => Constraint::Lower,
            "box" => Constraint::Box,
            _ => Constraint::None,
        };
        let meta = MethodMeta::new(&SPEC, values.into_values());
        Ok(Box::new(External {
            hello: hello_json(&meta, constraint),
            meta,
            argv,
            timeout: Duration::from_secs_f64(timeout),
            batch: batch as usize,
            constraint,
            pools: std::sync::Mutex::new(Vec::new()),
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        let text = |t: &str| ParamValue::Text(t.into());
        vec![ParamMap::from([
            ("name".to_string(), text("p2-stdlib")),
            (
                "command".to_string(),
                text(&format!("python3 '{}'", stdlib_plugin_path())),
            ),
        ])]
    }

    fn counterpart(&self, _params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        // The conformance plugin is the unconstrained, absolute 2-norm.
        let text = |t: &str| ParamValue::Text(t.into());
        Some((
            "pnorm",
            ParamMap::from([
                ("p".to_string(), ParamValue::Number(2.0)),
                ("constraint".to_string(), text("none")),
                ("reference".to_string(), text("zero")),
            ]),
        ))
    }
}

/// The conformance suite's plugin, in this repository.
fn stdlib_plugin_path() -> String {
    let crate_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    crate_dir
        .join("../../plugins/python/p2_stdlib.py")
        .to_string_lossy()
        .into_owned()
}

/// Whether `program` can be started: a path that exists, or a name found on `PATH`.
fn findable(program: &str) -> Result<(), String> {
    let path = std::path::Path::new(program);
    if program.contains(std::path::MAIN_SEPARATOR) || program.contains('/') {
        return if path.is_file() {
            Ok(())
        } else {
            Err(format!("the program `{program}` does not exist"))
        };
    }
    let on_path = std::env::var_os("PATH")
        .is_some_and(|dirs| std::env::split_paths(&dirs).any(|d| d.join(program).is_file()));
    if on_path {
        Ok(())
    } else {
        Err(format!("the program `{program}` is not on PATH"))
    }
}

/// The handshake's description of the variant, as JSON.
fn hello_json(meta: &MethodMeta, constraint: Constraint) -> String {
    let quoted = |s: &str| {
        let mut out = String::from('"');
        for c in s.chars() {
            match c {
                '"' => out.push_str("\\\""),
                '\\' => out.push_str("\\\\"),
                c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
                c => out.push(c),
            }
        }
        out.push('"');
        out
    };
    let name = meta
        .value("name")
        .map(|v| v.to_string())
        .unwrap_or_default();
    let constraint = match constraint {
        Constraint::None => "none",
        Constraint::Lower => "lower",
        Constraint::Box => "box",
    };
    format!(
        "{{\"protocol\": {PROTOCOL_VERSION}, \"method\": {}, \"name\": {}, \"constraint\": {}}}",
        quoted(meta.id()),
        quoted(&name),
        quoted(constraint)
    )
}

/// One variant: a plugin command and its processes (one pool per cable count met).
#[derive(Debug)]
pub struct External {
    meta: MethodMeta,
    argv: Vec<String>,
    timeout: Duration,
    batch: usize,
    constraint: Constraint,
    hello: String,
    pools: std::sync::Mutex<Vec<std::sync::Arc<PluginPool>>>,
}

impl External {
    /// The pool of processes for robots with `cables` cables (the handshake names the count).
    fn pool(&self, cables: usize) -> std::sync::Arc<PluginPool> {
        let mut pools = self.pools.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = pools.iter().find(|p| p.command().cables == cables) {
            return std::sync::Arc::clone(p);
        }
        let pool = std::sync::Arc::new(PluginPool::new(PluginCommand {
            argv: self.argv.clone(),
            timeout: self.timeout,
            hello: self.hello.clone(),
            cables,
        }));
        pools.push(std::sync::Arc::clone(&pool));
        pool
    }
}

impl External {
    /// [`TensionDistribution::solve_batch`] of problems that all have `n` cables: one frame
    /// (split at `batch` poses), answers decoded per pose.
    fn solve_group(
        &self,
        problems: &[&Problem],
        pose_ids: &[u64],
        n: usize,
    ) -> Vec<(Solution, u64)> {
        let mut out = Vec::with_capacity(problems.len());
        for (group, ids) in problems.chunks(self.batch).zip(pose_ids.chunks(self.batch)) {
            let m = group.len();
            let start = Instant::now();
            let frame = encode_batch(group, ids, n);
            let Ok(answers) = self.pool(n).solve(frame, m) else {
                out.extend((0..m).map(|_| failed_answer(n)));
                continue;
            };
            let own: u64 = answers
                .own_ns
                .iter()
                .fold(0u64, |a, &b| a.saturating_add(b));
            let total = start.elapsed().as_nanos() as u64;
            let overhead = total.saturating_sub(own) as f64 / m as f64;
            out.extend((0..m).map(|k| {
                let status = status_of_code(answers.status[k]).unwrap_or(Status::PluginError);
                let mut s = if status.has_tensions() {
                    let f = &answers.tensions[k * n..(k + 1) * n];
                    Solution::solved(DVector::from_column_slice(f), answers.iterations[k])
                } else {
                    Solution::failed(n, status, answers.iterations[k])
                };
                s.status = status;
                s.outputs = vec![overhead];
                (s, answers.own_ns[k])
            }));
        }
        out
    }
}

/// A pose of a batch the plugin failed: `plugin-error`, no overhead, no time.
fn failed_answer(n: usize) -> (Solution, u64) {
    let mut s = Solution::failed(n, Status::PluginError, 0);
    s.outputs = vec![f64::NAN];
    (s, 0)
}

/// The `Solve` frame of `problems` (all with `n` cables), numbered `pose_ids`.
fn encode_batch(problems: &[&Problem], pose_ids: &[u64], n: usize) -> Vec<u8> {
    let m = problems.len();
    let len = 8 + 8 * m + 8 * m * (6 * n + 6 + 3 * n);
    let mut out = Vec::with_capacity(16 + len);
    out.extend_from_slice(&frame_header(FrameKind::Solve, len));
    out.extend_from_slice(&(m as u32).to_le_bytes());
    out.extend_from_slice(&(n as u32).to_le_bytes());
    for &id in pose_ids {
        out.extend_from_slice(&id.to_le_bytes());
    }
    let mut put = |v: f64| out.extend_from_slice(&v.to_le_bytes());
    for p in problems {
        for r in 0..6 {
            for c in 0..n {
                put(p.w[(r, c)]);
            }
        }
    }
    for p in problems {
        p.wrench.iter().for_each(|&v| put(v));
    }
    for p in problems {
        p.f_min.iter().for_each(|&v| put(v));
    }
    for p in problems {
        p.f_max.iter().for_each(|&v| put(v));
    }
    for p in problems {
        for (lo, hi) in p.f_min.iter().zip(p.f_max.iter()) {
            put(0.5 * (lo + hi));
        }
    }
    debug_assert_eq!(out.len(), 16 + len);
    out
}

impl TensionDistribution for External {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        format!("the plugin `{}` (plugins/PROTOCOL.md)", self.argv.join(" "))
    }

    fn guarantees(&self) -> Constraint {
        self.constraint
    }

    fn supports(&self, _cables: usize) -> Result<(), String> {
        Ok(())
    }

    fn solve(&self, problem: &Problem) -> Solution {
        self.solve_batch(&[problem], &[0])
            .pop()
            .map_or_else(|| failed_answer(problem.cable_count()).0, |(s, _)| s)
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }

    fn batch_size(&self) -> Option<usize> {
        Some(self.batch)
    }

    fn solve_batch(&self, problems: &[&Problem], pose_ids: &[u64]) -> Vec<(Solution, u64)> {
        if pose_ids.len() != problems.len() {
            return problems
                .iter()
                .map(|p| failed_answer(p.cable_count()))
                .collect();
        }
        // One batch per cable count (a run's batch is one robot's; a caller may mix).
        let mut answers: Vec<Option<(Solution, u64)>> = vec![None; problems.len()];
        let mut counts: Vec<usize> = problems.iter().map(|p| p.cable_count()).collect();
        counts.sort_unstable();
        counts.dedup();
        for n in counts {
            let members: Vec<usize> = (0..problems.len())
                .filter(|&k| problems[k].cable_count() == n)
                .collect();
            let group: Vec<&Problem> = members.iter().map(|&k| problems[k]).collect();
            let ids: Vec<u64> = members.iter().map(|&k| pose_ids[k]).collect();
            let solved = self.solve_group(&group, &ids, n);
            for (k, answer) in members.into_iter().zip(solved) {
                answers[k] = Some(answer);
            }
        }
        answers
            .into_iter()
            .zip(problems)
            .map(|(a, p)| a.unwrap_or_else(|| failed_answer(p.cable_count())))
            .collect()
    }

    fn broken_claim_status(&self) -> Status {
        Status::WrongAnswer
    }

    fn notes(&self) -> Vec<String> {
        let pools = self.pools.lock().unwrap_or_else(|e| e.into_inner());
        pools
            .iter()
            .filter_map(|p| p.failure())
            .map(|f| {
                format!(
                    "`{}`: {f}; the rows of that batch and of every later one say plugin-error",
                    self.meta.id()
                )
            })
            .collect()
    }
}
