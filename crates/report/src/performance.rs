//! The performance page: the instruction-count history of the gate's workloads over commits
//! (`.ci/perf-history.tsv`, written by `.ci/perf-history`), one chart per workload with every
//! step above the gate's threshold marked with its commit, a table of the latest change of each
//! workload and a table of every step. Written as `README.md` and the charts (SVG and PNG).

use crate::charts::{render_svg, PALETTE};
use crate::render::{save_figure, write_staged};
use crate::{ReportError, ReportFiles};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The thresholds of a step worth marking, in percent, as the gate's defaults: `general-*`
/// (Clarabel) workloads get the larger one.
#[derive(Debug, Clone, Copy)]
pub struct Thresholds {
    /// Every workload but the Clarabel ones.
    pub default: f64,
    /// The `general-*` workloads.
    pub general: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            default: 3.0,
            general: 5.0,
        }
    }
}

impl Thresholds {
    fn of(&self, workload: &str) -> f64 {
        if workload.starts_with("general") {
            self.general
        } else {
            self.default
        }
    }
}

/// One measured commit.
#[derive(Debug, Clone, PartialEq)]
pub struct Commit {
    /// Full hash.
    pub hash: String,
    /// Commit date (ISO 8601).
    pub date: String,
    /// Subject line.
    pub subject: String,
}

/// The history: commits in the order measured (oldest first) and, per workload, its count at
/// each commit that measured it (by commit index).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// Measured commits, oldest first.
    pub commits: Vec<Commit>,
    /// Workload → (commit index, instructions), in commit order.
    pub workloads: BTreeMap<String, Vec<(usize, u64)>>,
}

/// A change between two consecutive measurements of one workload.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Workload.
    pub workload: String,
    /// Index of the earlier commit.
    pub from: usize,
    /// Index of the later commit.
    pub to: usize,
    /// Relative change in percent.
    pub percent: f64,
}

/// Reads a history file: a header line `commit date subject workload instructions`, then one
/// tab-separated row per commit × workload.
pub fn read_history(path: &Path) -> Result<History, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReportError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let bad = |line: usize, message: String| ReportError::Format {
        path: path.to_path_buf(),
        message: format!("line {line}: {message}"),
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h))
            if h.split('\t').collect::<Vec<_>>()
                == ["commit", "date", "subject", "workload", "instructions"] => {}
        _ => {
            return Err(bad(
                1,
                "the header must be `commit date subject workload instructions` (tab-separated)"
                    .into(),
            ))
        }
    }
    let mut history = History::default();
    let mut index = BTreeMap::<String, usize>::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split('\t').collect();
        let [hash, date, subject, workload, instructions] = cells[..] else {
            return Err(bad(i + 1, format!("{} cells, expected 5", cells.len())));
        };
        let count: u64 = instructions.parse().map_err(|_| {
            bad(
                i + 1,
                format!("`{instructions}` is not an instruction count"),
            )
        })?;
        let k = *index.entry(hash.to_string()).or_insert_with(|| {
            history.commits.push(Commit {
                hash: hash.to_string(),
                date: date.to_string(),
                subject: subject.to_string(),
            });
            history.commits.len() - 1
        });
        let series = history.workloads.entry(workload.to_string()).or_default();
        if series.last().is_some_and(|&(last, _)| last == k) {
            return Err(bad(i + 1, format!("{workload} twice at commit {hash}")));
        }
        series.push((k, count));
    }
    Ok(history)
}

impl History {
    /// Every change above its threshold between consecutive measurements of a workload, in
    /// either direction.
    pub fn steps(&self, thresholds: Thresholds) -> Vec<Step> {
        let mut steps = Vec::new();
        for (w, series) in &self.workloads {
            for pair in series.windows(2) {
                let percent = 100.0 * (pair[1].1 as f64 - pair[0].1 as f64) / pair[0].1 as f64;
                if percent.abs() > thresholds.of(w) {
                    steps.push(Step {
                        workload: w.clone(),
                        from: pair[0].0,
                        to: pair[1].0,
                        percent,
                    });
                }
            }
        }
        steps.sort_by(|a, b| a.to.cmp(&b.to).then(a.workload.cmp(&b.workload)));
        steps
    }
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(10)]
}

fn millions(count: u64) -> String {
    format!("{:.2} M", count as f64 / 1e6)
}

/// Writes the performance page for the history file `history` into `out_dir`.
pub fn performance_report(
    history: &Path,
    out_dir: &Path,
    thresholds: Thresholds,
) -> Result<ReportFiles, ReportError> {
    let h = read_history(history)?;
    if h.commits.is_empty() {
        return Err(ReportError::Format {
            path: history.to_path_buf(),
            message: "no measurements (run .ci/perf-history first)".into(),
        });
    }
    let steps = h.steps(thresholds);
    let files = write_staged(out_dir, None, |dir| write_page(&h, &steps, thresholds, dir))?;
    Ok(ReportFiles {
        dir: out_dir.to_path_buf(),
        files,
    })
}

fn write_page(
    h: &History,
    steps: &[Step],
    thresholds: Thresholds,
    dir: &Path,
) -> Result<Vec<String>, ReportError> {
    let mut files = Vec::new();
    let mut md = String::new();
    let first = &h.commits[0];
    let last = &h.commits[h.commits.len() - 1];
    let _ = writeln!(md, "# cablebench performance history\n");
    let _ = writeln!(
        md,
        "Instructions executed by each workload of the performance gate (`.ci/perf-gate`), counted by \
         callgrind, at {} commits from `{}` ({}) to `{}` ({}); only commits that change the sources the \
         workloads are built from are measured. A step is a change above the gate's threshold \
         (+{:.0} %, Clarabel workloads ±{:.0} %) between consecutive measurements; it is marked on \
         the workload's chart with its commit. Generated by `cablebench perf-report` from \
         `.ci/perf-history.tsv`; extend the history with `bash .ci/perf-history`.\n",
        h.commits.len(),
        short(&first.hash),
        &first.date[..first.date.len().min(10)],
        short(&last.hash),
        &last.date[..last.date.len().min(10)],
        thresholds.default,
        thresholds.general,
    );
    md.push_str(&latest_table(h));
    md.push_str(&steps_table(h, steps));
    let _ = writeln!(md, "## Charts\n");
    for (w, series) in &h.workloads {
        let stem = format!("workload-{w}");
        let marks: Vec<&Step> = steps.iter().filter(|s| &s.workload == w).collect();
        let title = format!("{w}: instructions per run over commits");
        let svg = render_svg!((900, 340), |root| workload_chart(
            &root, &title, h, series, &marks
        ))
        .map_err(|message| ReportError::Write {
            path: dir.join(format!("{stem}.svg")),
            message,
        })?;
        save_figure(dir, &stem, &svg)?;
        files.push(format!("{stem}.svg"));
        files.push(format!("{stem}.png"));
        let _ = writeln!(md, "![{title}]({stem}.png)\n");
    }
    let readme = dir.join("README.md");
    std::fs::write(&readme, md).map_err(|e| ReportError::Write {
        path: readme.clone(),
        message: e.to_string(),
    })?;
    files.push("README.md".into());
    Ok(files)
}

/// The table of each workload's latest change.
fn latest_table(h: &History) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "## Latest change per workload\n");
    let _ = writeln!(
        md,
        "| workload | first | previous | latest | latest change | since first | best (commit) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for (w, series) in &h.workloads {
        let (k0, c0) = series[0];
        let (kl, cl) = series[series.len() - 1];
        let prev = series.len().checked_sub(2).map(|i| series[i]);
        let best = series
            .iter()
            .min_by_key(|p| p.1)
            .copied()
            .unwrap_or((kl, cl));
        let change = |a: u64, b: u64| format!("{:+.2} %", 100.0 * (b as f64 - a as f64) / a as f64);
        let _ = writeln!(
            md,
            "| `{w}` | {} (`{}`) | {} | {} (`{}`) | {} | {} | {} (`{}`) |",
            millions(c0),
            short(&h.commits[k0].hash),
            prev.map_or("–".into(), |p| millions(p.1)),
            millions(cl),
            short(&h.commits[kl].hash),
            prev.map_or("–".into(), |p| change(p.1, cl)),
            change(c0, cl),
            millions(best.1),
            short(&h.commits[best.0].hash),
        );
    }
    md
}

/// The table of the steps above the threshold.
fn steps_table(h: &History, steps: &[Step]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "\n## Steps above the threshold\n");
    if steps.is_empty() {
        let _ = writeln!(md, "None.\n");
    } else {
        let _ = writeln!(md, "| commit | date | subject | workload | change |");
        let _ = writeln!(md, "|---|---|---|---|---|");
        for s in steps {
            let c = &h.commits[s.to];
            let _ = writeln!(
                md,
                "| `{}` | {} | {} | `{}` | {:+.2} % |",
                short(&c.hash),
                &c.date[..c.date.len().min(10)],
                c.subject.replace('|', "\\|"),
                s.workload,
                s.percent
            );
        }
        md.push('\n');
    }
    md
}

/// One workload's count (millions of instructions) at each measured commit, with its steps
/// marked (red up, green down) and labelled with their commit.
fn workload_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    h: &History,
    series: &[(usize, u64)],
    steps: &[&Step],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let values: Vec<(f64, f64)> = series
        .iter()
        .map(|&(k, c)| (k as f64, c as f64 / 1e6))
        .collect();
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
    // From zero, so the height of a step reads as its share of the count.
    let top = (hi * 1.15).max(lo + 1e-9);
    let n = h.commits.len().max(2) as f64;
    // Two decimals more than the top's order of magnitude: 0.20 for a 0.2 M count, 48 for 48 M.
    let digits = (1.0 - top.log10().floor()).clamp(0.0, 4.0) as usize;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .margin_right(24)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n - 0.5, 0.0..top)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .x_labels(8)
        .x_label_formatter(&|v| {
            let k = v.round();
            if (v - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < h.commits.len() {
                short(&h.commits[k as usize].hash)[..7].to_string()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|v| format!("{v:.digits$}"))
        .x_desc("commit (oldest left)")
        .y_desc("million instructions")
        .label_style(("sans-serif", 12))
        .draw()?;
    chart.draw_series(LineSeries::new(values.clone(), PALETTE[0].stroke_width(2)))?;
    chart.draw_series(
        values
            .iter()
            .map(|&p| Circle::new(p, 3, PALETTE[0].filled())),
    )?;
    let marked: Vec<(&Step, u64)> = steps
        .iter()
        .filter_map(|s| series.iter().find(|p| p.0 == s.to).map(|p| (*s, p.1)))
        .collect();
    let labels: Vec<String> = marked.iter().map(|(s, _)| step_label(h, s)).collect();
    let anchors: Vec<(i32, i32)> = marked
        .iter()
        .map(|(s, count)| chart.backend_coord(&(s.to as f64, *count as f64 / 1e6)))
        .collect();
    let offsets = label_offsets(&anchors, &labels);
    for (((s, count), label), offset) in marked.iter().zip(labels).zip(offsets) {
        draw_step(&mut chart, s, *count, label, offset)?;
    }
    Ok(())
}

/// A step's label: its commit and change.
fn step_label(h: &History, s: &Step) -> String {
    format!(
        "{} {:+.1} %",
        short(&h.commits[s.to].hash)[..7].to_owned(),
        s.percent
    )
}

/// Pixel size of a label in the charts' 11-pixel sans-serif: an upper bound on a character's
/// advance (digits, lower-case hex and signs are narrower) and the line height.
const LABEL_CHAR_WIDTH: i32 = 7;
const LABEL_HEIGHT: i32 = 14;

/// Half the side of the box a step's marker (a circle of radius 5) keeps free of labels.
const MARKER_HALF: i32 = 6;

/// Offsets (from its point, pixels) of each label of points `anchors`, in order, so that no
/// two labels overlap and none covers a marker: each takes the first free place, nearest
/// levels first, above then below its point, and at each level centred-left, right, then left
/// of it (the first place if none is free).
fn label_offsets(anchors: &[(i32, i32)], labels: &[String]) -> Vec<(i32, i32)> {
    const LEVELS: [i32; 12] = [-20, -34, -48, -62, -76, -90, 8, 22, 36, 50, -104, -118];
    let mut placed: Vec<[i32; 4]> = anchors
        .iter()
        .map(|&(x, y)| {
            let m = MARKER_HALF;
            [x - m, y - m, x + m, y + m]
        })
        .collect();
    let mut out = Vec::new();
    for (&(x, y), label) in anchors.iter().zip(labels) {
        let width = LABEL_CHAR_WIDTH * label.chars().count() as i32;
        let places = LEVELS.iter().flat_map(|&dy| {
            [
                (-30, dy),
                (MARKER_HALF + 2, dy),
                (-width - MARKER_HALF - 2, dy),
            ]
        });
        let at = |(dx, dy): (i32, i32)| [x + dx, y + dy, x + dx + width, y + dy + LABEL_HEIGHT];
        let free = |offset: &(i32, i32)| {
            let b = at(*offset);
            !placed
                .iter()
                .any(|p| b[0] < p[2] && p[0] < b[2] && b[1] < p[3] && p[1] < b[3])
        };
        let offset = places.clone().find(free).unwrap_or((-30, LEVELS[0]));
        placed.push(at(offset));
        out.push(offset);
    }
    out
}

/// Draws the mark of step `s` at its count: a circle, red up or green down, and its `label`
/// at `offset` pixels from it.
fn draw_step<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    s: &Step,
    count: u64,
    label: String,
    offset: (i32, i32),
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let color = if s.percent > 0.0 {
        RGBColor(200, 30, 30)
    } else {
        RGBColor(0, 140, 70)
    };
    let at = (s.to as f64, count as f64 / 1e6);
    chart.draw_series(std::iter::once(
        EmptyElement::at(at)
            + Circle::new((0, 0), 5, color.filled())
            + Text::new(label, offset, ("sans-serif", 11).into_font().color(&color)),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(rows: &str) -> History {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h.tsv");
        std::fs::write(
            &path,
            format!("commit\tdate\tsubject\tworkload\tinstructions\n{rows}"),
        )
        .unwrap();
        read_history(&path).unwrap()
    }

    /// The label boxes `label_offsets` places, in pixels.
    fn boxes(anchors: &[(i32, i32)], labels: &[String]) -> Vec<[i32; 4]> {
        anchors
            .iter()
            .zip(labels)
            .zip(label_offsets(anchors, labels))
            .map(|((&(x, y), l), (dx, dy))| {
                let w = LABEL_CHAR_WIDTH * l.chars().count() as i32;
                [x + dx, y + dy, x + dx + w, y + dy + LABEL_HEIGHT]
            })
            .collect()
    }

    #[test]
    fn step_labels_never_overlap() {
        let label = |i: usize| format!("{i:07x} -{i}.5 %");
        // Steps at neighbouring commits and close counts (the chart of run-paper-pnorm had two
        // such labels drawn over each other, and one over a marker), in a row, and in a
        // cluster of six.
        let cases: Vec<Vec<(i32, i32)>> = vec![
            vec![(700, 70), (716, 80)],
            // The chart's own case: a rise, then two falls at the next commits.
            vec![(785, 70), (801, 83), (817, 103)],
            vec![(700, 70), (716, 90), (732, 102)],
            (0..6).map(|i| (400 + 12 * i, 200 + 5 * i)).collect(),
            vec![(100, 300), (500, 300)],
        ];
        for anchors in cases {
            let labels: Vec<String> = (0..anchors.len()).map(label).collect();
            let b = boxes(&anchors, &labels);
            let overlap =
                |p: [i32; 4], q: [i32; 4]| p[0] < q[2] && q[0] < p[2] && p[1] < q[3] && q[1] < p[3];
            for i in 0..b.len() {
                for j in 0..i {
                    assert!(
                        !overlap(b[i], b[j]),
                        "labels {j} and {i} overlap: {:?} {:?} ({anchors:?})",
                        b[j],
                        b[i]
                    );
                }
                for &(x, y) in &anchors {
                    let m = MARKER_HALF;
                    let marker = [x - m, y - m, x + m, y + m];
                    assert!(
                        !overlap(b[i], marker),
                        "label {i} covers the marker at {x}, {y}"
                    );
                }
            }
        }
        // A lone label keeps the first place, above its point.
        assert_eq!(label_offsets(&[(10, 10)], &[label(1)]), vec![(-30, -20)]);
    }

    #[test]
    fn steps_are_changes_above_the_threshold_between_consecutive_measurements() {
        let h = history(
            "a\t2026-01-01\tfirst\tpnorm\t1000\n\
             a\t2026-01-01\tfirst\tgeneral-p3\t1000\n\
             b\t2026-01-02\tsecond\tpnorm\t1029\n\
             b\t2026-01-02\tsecond\tgeneral-p3\t1040\n\
             c\t2026-01-03\tthird\tpnorm\t1070\n\
             c\t2026-01-03\tthird\tgeneral-p3\t980\n",
        );
        assert_eq!(h.commits.len(), 3);
        let steps = h.steps(Thresholds::default());
        // pnorm: +2.9 % (no step), then +3.98 % (a step); general-p3: +4 % and −5.8 %: only
        // the second exceeds its 5 %.
        assert_eq!(steps.len(), 2, "{steps:?}");
        assert!(steps.iter().all(|s| s.from == 1 && s.to == 2));
        let pnorm = steps.iter().find(|s| s.workload == "pnorm").unwrap();
        assert!((pnorm.percent - 100.0 * 41.0 / 1029.0).abs() < 1e-9);
    }

    #[test]
    fn a_malformed_history_is_refused_with_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h.tsv");
        std::fs::write(
            &path,
            "commit\tdate\tsubject\tworkload\tinstructions\na\tb\tc\td\tlots\n",
        )
        .unwrap();
        let e = read_history(&path).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("`lots`"), "{e}");
        std::fs::write(&path, "no header\n").unwrap();
        assert!(read_history(&path)
            .unwrap_err()
            .to_string()
            .contains("header"));
    }
}
