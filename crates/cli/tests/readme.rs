//! The figures the README quotes from the paper reproduction are the committed results: this
//! test fails when a rerun of `reproduce-paper` changes `results/paper/summary.parquet` and the
//! README is not updated with it.

use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

fn summary() -> DataFrame {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../results/paper/summary.parquet");
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

/// `admissible_percent` or `mean_mu` of method `id` on the paper's grid, as the README prints it.
fn value(df: &DataFrame, id: &str, column: &str) -> String {
    let method = df.column("method").unwrap().str().unwrap();
    let set = df.column("pose_set").unwrap().str().unwrap();
    let values = df.column(column).unwrap().f64().unwrap();
    let row = (0..df.height())
        .find(|&r| method.get(r) == Some(id) && set.get(r) == Some("grid"))
        .unwrap_or_else(|| panic!("{id} is not in the summary"));
    format!("{:.2}", values.get(row).unwrap())
}

#[test]
fn the_readme_quotes_the_committed_paper_results() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"))
            .unwrap();
    let df = summary();
    let ws = value(&df, "static-workspace", "admissible_percent");
    let ps = ["2", "3", "4", "5", "6", "7", "8", "9", "10", "1000", "inf"];
    for (row, reference) in [("unconstrained", "zero"), ("relative", "mid")] {
        let mut want = format!("| {row}, cablebench | {ws} |");
        for p in ps {
            let id = format!("pnorm-p{p}-none-{reference}");
            want.push_str(&format!(" {} |", value(&df, &id, "admissible_percent")));
        }
        assert!(readme.contains(&want), "README lacks the row\n{want}");
    }
    assert!(readme.contains(&format!("({ws} % here)")), "W_S {ws}");
    for (id, quoted) in [
        ("pnorm-p2-none-zero", "vs 91.6 for the unconstrained 2-norm"),
        (
            "pnorm-pinf-lower-zero",
            "vs 94.8 for the sign-constrained ∞-norm",
        ),
    ] {
        let want = format!("{} {quoted}", value(&df, id, "mean_mu"));
        assert!(readme.contains(&want), "README lacks `{want}`");
    }
}

#[test]
fn the_readme_states_the_input_limits_the_code_enforces() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"))
            .unwrap();
    let limits = [
        (
            format!("at most {:e} in magnitude", cablebench_model::MAX_MAGNITUDE),
            "MAX_MAGNITUDE",
        ),
        (
            format!(
                "below {:e} of the tension",
                cablebench_model::MIN_RELATIVE_LOAD
            ),
            "MIN_RELATIVE_LOAD",
        ),
        (
            format!(
                "at most {} MiB",
                cablebench_experiment::MAX_FILE_BYTES / (1024 * 1024)
            ),
            "MAX_FILE_BYTES",
        ),
        (
            format!("at most {}", cablebench_runner::MAX_THREADS),
            "MAX_THREADS",
        ),
        (
            format!("at most {} poses", cablebench_experiment::MAX_POSES),
            "MAX_POSES",
        ),
        (
            format!(
                "at most {} stored samples",
                cablebench_experiment::MAX_STORED_POSES
            ),
            "MAX_STORED_POSES",
        ),
        (
            format!(
                "at most {} values",
                cablebench_runner::grouped(cablebench_results::EXACT_QUANTILE_LIMIT)
            ),
            "EXACT_QUANTILE_LIMIT",
        ),
        (
            format!(
                "within {} % of the exact one",
                100.0 * cablebench_results::SKETCH_RELATIVE_ERROR
            ),
            "SKETCH_RELATIVE_ERROR",
        ),
        (
            format!(
                "an id longer than {} characters",
                cablebench_tda::method::MAX_ID_LEN
            ),
            "MAX_ID_LEN",
        ),
        (
            format!(
                "at most {:e} times the smallest",
                cablebench_tda::methods::pnorm::MAX_WEIGHT_RATIO
            ),
            "MAX_WEIGHT_RATIO",
        ),
        (
            format!(
                "({} GiB with their motions)",
                cablebench_experiment::MAX_STORED_BYTES >> 30
            ),
            "MAX_STORED_BYTES",
        ),
    ];
    for (text, constant) in limits {
        assert!(
            readme.contains(&text),
            "the README does not say `{text}` ({constant} changed?)"
        );
    }
}

/// The README's whitespace-insensitive form: the figures are checked in running text
/// that may be re-wrapped.
fn squeezed(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn the_readme_quotes_the_committed_workspace_speed_records() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = squeezed(&std::fs::read_to_string(root.join("README.md")).unwrap());
    let results = root.join("results/wrench-workspaces");
    // The bench records, by the method they time beside the test.
    let mut records = std::collections::BTreeMap::new();
    for entry in std::fs::read_dir(results.join("bench")).unwrap() {
        let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        let r: serde_json::Value = serde_json::from_str(&text).unwrap();
        let last = r["methods"].as_array().unwrap().last().unwrap().clone();
        records.insert(last.as_str().unwrap().to_string(), r);
    }
    let median = |m: &str| records[m]["median_seconds"].as_f64().unwrap();
    let runs: Vec<f64> = records["wrench-feasible"]["runs_seconds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let (lo, hi) = runs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let test = median("static-workspace");
    for want in [
        format!("factorization included, {test:.2} s"),
        format!(
            "the wrench-feasible workspace {:.2} s (runs {lo:.2}–{hi:.2} s)",
            median("wrench-feasible")
        ),
        format!(
            "the capacity margin of the box {:.2} s, that is {:.2} times",
            median("capacity-margin"),
            (median("capacity-margin") - test) / test
        ),
    ] {
        assert!(readme.contains(&want), "README lacks `{want}`");
    }
    // Per solve, from the committed summary.
    let df = ParquetReader::new(std::fs::File::open(results.join("summary.parquet")).unwrap())
        .finish()
        .unwrap();
    let per_solve = |id: &str| {
        let (method, robot, set) = (
            df.column("method").unwrap().str().unwrap(),
            df.column("robot").unwrap().str().unwrap(),
            df.column("pose_set").unwrap().str().unwrap(),
        );
        let row = (0..df.height())
            .find(|&r| {
                method.get(r) == Some(id)
                    && robot.get(r) == Some("cogiro-scaled")
                    && set.get(r) == Some("grid")
            })
            .unwrap();
        df.column("median_ns")
            .unwrap()
            .f64()
            .unwrap()
            .get(row)
            .unwrap()
    };
    let (margin, alone) = (per_solve("capacity-margin"), per_solve("static-workspace"));
    let want = format!(
        "margin takes {margin:.0} ns (median), {:.1} times the {alone:.0} ns",
        margin / alone
    );
    assert!(readme.contains(&want), "README lacks `{want}`");
}

/// The README's estimate of the cluster example states the experiment's exact pose and row
/// counts (the times and the size in that block are a measurement).
#[test]
fn the_readme_states_the_cluster_example_s_poses_and_rows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let plan =
        cablebench_experiment::load(&root.join("experiments/cluster-orientation-sweep.yaml"))
            .unwrap();
    let grouped = cablebench_runner::grouped;
    for set in &plan.pose_sets {
        let line = format!(
            "  pose set `{}`: {} poses\n",
            set.name,
            grouped(set.poses.len())
        );
        assert!(readme.contains(&line), "README lacks {line:?}");
    }
    // Every method of the plan, the static-workspace test included.
    let rows = plan.pose_count() * plan.methods.len();
    let line = format!(
        "rows of poses.parquet (each robot × pose set it runs, × methods): {}\n",
        grouped(rows)
    );
    assert!(readme.contains(&line), "README lacks {line:?}");
    assert!(readme.contains("slurm experiments/cluster-orientation-sweep.yaml --shards "));
}

/// The README's sentence on the sign-constrained variants: how many of them there are, how
/// many poses of the static workspace each misses and how many poses it has, from the
/// committed summary.
#[test]
fn the_readme_says_how_much_of_the_static_workspace_the_sign_constrained_variants_miss() {
    let readme = squeezed(
        &std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"))
            .unwrap(),
    );
    let df = summary();
    let method = df.column("method").unwrap().str().unwrap();
    let set = df.column("pose_set").unwrap().str().unwrap();
    let admitted = df.column("admissible_poses").unwrap().u64().unwrap();
    let on_grid = |r: usize| set.get(r) == Some("grid");
    let ws = (0..df.height())
        .find(|&r| on_grid(r) && method.get(r) == Some("static-workspace"))
        .and_then(|r| admitted.get(r))
        .unwrap();
    let lower: Vec<u64> = (0..df.height())
        .filter(|&r| {
            on_grid(r)
                && method
                    .get(r)
                    .is_some_and(|m| m.starts_with("pnorm-") && m.contains("-lower-"))
        })
        .map(|r| admitted.get(r).unwrap())
        .collect();
    let missed: std::collections::BTreeSet<u64> = lower.iter().map(|a| ws - a).collect();
    assert_eq!(
        missed.len(),
        1,
        "the variants miss different counts: {missed:?}"
    );
    let missed = missed.first().unwrap();
    let want = format!(
        "but for {missed} of its {ws} poses: all {} of them report",
        lower.len()
    );
    assert!(readme.contains(&want), "the README lacks `{want}`");
}

/// The committed paper report: its "Which method to run" table's verdict of method `id`.
fn verdict(report: &str, id: &str) -> String {
    let table = &report[report.find("## Which method to run").unwrap()..];
    let line = table
        .lines()
        .find(|l| l.contains(&format!("| `{id}` |")))
        .unwrap_or_else(|| panic!("{id} is not in the recommendation"));
    line.trim_end_matches('|')
        .rsplit('|')
        .next()
        .unwrap()
        .trim()
        .to_string()
}

#[test]
fn the_paper_discussion_s_agreement_with_the_paper_s_conclusion_holds() {
    // Each claim of the discussion's paragraph on the paper's conclusion (experiments/paper.yaml),
    // against the committed summary and report.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let yaml = squeezed(&std::fs::read_to_string(repo.join("experiments/paper.yaml")).unwrap());
    assert!(yaml.contains("within 5 % of mu's ceiling of every other"));
    let report = std::fs::read_to_string(repo.join("reports/paper/README.md")).unwrap();
    let df = summary();
    let method = df.column("method").unwrap().str().unwrap();
    let set = df.column("pose_set").unwrap().str().unwrap();
    let admitted = df.column("admissible_poses").unwrap().u64().unwrap();
    let mean_mu = df.column("mean_mu").unwrap().f64().unwrap();
    let rows: Vec<usize> = (0..df.height())
        .filter(|&r| set.get(r) == Some("grid"))
        .collect();
    let of = |id: &str| *rows.iter().find(|&&r| method.get(r) == Some(id)).unwrap();
    let ws = admitted.get(of("static-workspace")).unwrap();
    // The unconstrained 2-norm and the relative infinity norm are on the front, the latter
    // covering all of W_S.
    for id in ["pnorm-p2-none-zero", "pnorm-pinf-none-mid"] {
        assert!(verdict(&report, id).starts_with("front"), "{id}");
    }
    assert_eq!(admitted.get(of("pnorm-pinf-none-mid")), Some(ws));
    // Every sign-constrained p-norm misses exactly one pose; all but the relative infinity norm
    // are ruled out by the unconstrained relative infinity norm.
    let lower: Vec<&str> = rows
        .iter()
        .filter_map(|&r| method.get(r))
        .filter(|m| m.starts_with("pnorm-") && m.contains("-lower-"))
        .collect();
    assert!(lower.len() >= 20);
    for id in &lower {
        assert_eq!(ws - admitted.get(of(id)).unwrap(), 1, "{id}");
        let v = verdict(&report, id);
        if *id == "pnorm-pinf-lower-mid" {
            assert!(v.starts_with("front"), "{id}: {v}");
        } else {
            assert!(
                v.starts_with("ruled out by `pnorm-pinf-none-mid`"),
                "{id}: {v}"
            );
        }
    }
    // Mean μ within 5 % of its ceiling (half the widest tension range: 100 kg) of each other.
    let mus: Vec<f64> = rows.iter().filter_map(|&r| mean_mu.get(r)).collect();
    let spread = mus.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - mus.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(spread <= 0.05 * 100.0, "mean μ spreads over {spread}");
}

/// A committed record of `reports/performance/` as JSON.
fn performance_record(name: &str) -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../reports/performance")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// The README's side-by-side figures (the paper's run stage beside an old build, the p2-only
/// grid beside NumPy) are the committed records of `bench/side-by-side` and
/// `bench/numpy/compare`: a new measurement without the README updated fails here.
#[test]
fn the_readme_quotes_the_committed_side_by_side_records() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = squeezed(&std::fs::read_to_string(root.join("README.md")).unwrap());
    let number = |v: &serde_json::Value, key: &str| v[key].as_f64().unwrap();
    let old = performance_record("side-by-side.json");
    let stage = |key: &str| old["new_stage_medians"][key].as_f64().unwrap();
    let numpy = performance_record("numpy-p2.json");
    let (ours, theirs) = (
        number(&numpy, "cablebench_median_seconds"),
        number(&numpy, "numpy_median_seconds"),
    );
    for want in [
        format!(
            "`{}` {:.2} s, this build {:.2} s",
            old["old_commit"].as_str().unwrap(),
            number(&old, "old_median_seconds"),
            number(&old, "new_median_seconds")
        ),
        {
            // Each round's slowdown against the old build, in whole percent.
            let slowdowns: Vec<i64> = old["rounds"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| {
                    let ratio = number(r, "new_seconds") / number(r, "old_seconds");
                    ((ratio - 1.0) * 100.0).round() as i64
                })
                .collect();
            let (least, most) = (
                slowdowns.iter().min().unwrap(),
                slowdowns.iter().max().unwrap(),
            );
            format!("({least:+} % to {most:+} % round by round)")
        },
        {
            // The medians' ratio, in whole percent, with its direction.
            let ratio = number(&old, "new_median_seconds") / number(&old, "old_median_seconds");
            let percent = ((ratio - 1.0) * 100.0).round() as i64;
            match percent {
                p if p > 0 => format!("this record puts it {p} % slower"),
                p if p < 0 => format!("this record puts it {} % faster", -p),
                _ => "this record puts the two level".to_string(),
            }
        },
        format!(
            "summary fold {:.2} s, encoding {:.2} s, writing {:.2} s (of which hashing {:.2} s), \
             summary files {:.2} s",
            stage("summary_fold"),
            stage("encode"),
            stage("write"),
            stage("hash"),
            stage("summary_files")
        ),
        format!(
            "cablebench {ours:.3} s, NumPy {theirs:.3} s ({:.2}× faster",
            theirs / ours
        ),
        {
            // The median of the rounds' own ratios (each round's two runs back to back).
            let rounds = |key: &str| -> Vec<f64> {
                numpy[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            };
            let ratios: Vec<f64> = rounds("numpy_rounds_seconds")
                .iter()
                .zip(rounds("cablebench_rounds_seconds"))
                .map(|(t, o)| t / o)
                .collect();
            let median = cablebench_results::median(&ratios);
            format!("the median of the rounds' own ratios {median:.2}×")
        },
        format!(
            "both count the same {} admissible poses",
            numpy["admissible_numpy"].as_u64().unwrap()
        ),
        format!(
            "Medians of {} rounds (record:",
            numpy["cablebench_rounds_seconds"].as_array().unwrap().len()
        ),
        format!(
            "Medians of {} rounds: `{}`",
            old["rounds"].as_array().unwrap().len(),
            old["old_commit"].as_str().unwrap()
        ),
    ] {
        assert!(readme.contains(&want), "README lacks `{want}`");
    }
    assert_eq!(numpy["admissible_numpy"], numpy["admissible_cablebench"]);
}

/// `seconds` as the README writes a duration: `7 min 24 s`, `58 s`.
fn minutes(seconds: u64) -> String {
    match seconds / 60 {
        0 => format!("{seconds} s"),
        m => format!("{m} min {:02} s", seconds % 60),
    }
}

/// The README's build figures (the two commands on a fresh clone, the sizes, the latest CI run)
/// are the committed record of `bench/fresh-clone`: a new measurement without the README
/// updated fails here.
#[test]
fn the_readme_quotes_the_committed_build_record() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = squeezed(&std::fs::read_to_string(root.join("README.md")).unwrap());
    let build = performance_record("build.json");
    let whole = |key: &str| build[key].as_u64().unwrap();
    let ci = &build["ci_latest"];
    for want in [
        format!(
            "the first command took {} ({} of it building",
            minutes(whole("reproduce_paper_seconds")),
            minutes(whole("reproduce_paper_build_seconds"))
        ),
        format!(
            "with `target/` at {} MB and the binary at {} MB",
            whole("target_after_reproduce_paper_mb"),
            whole("binary_mb")
        ),
        format!(
            "the tests then took {} more ({} of it building",
            minutes(whole("tests_seconds")),
            minutes(whole("tests_build_seconds"))
        ),
        format!(
            "Building both is {}",
            minutes(whole("reproduce_paper_build_seconds") + whole("tests_build_seconds"))
        ),
        format!("with `target/` at {} MB", whole("target_after_tests_mb")),
        format!(
            "took {} on the latest fresh clone (`{}`, `target/` at most {} MB",
            minutes(ci["seconds"].as_u64().unwrap()),
            ci["commit"].as_str().unwrap(),
            ci["peak_target_mb"].as_u64().unwrap()
        ),
    ] {
        assert!(readme.contains(&want), "README lacks `{want}`");
    }
}
