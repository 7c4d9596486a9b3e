//! Building the report document once and writing it as Markdown and as HTML.

use crate::charts::{self, render_both};
use crate::data::{load, Family, Results, SummaryRecord};
use crate::ReportError;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The files a report wrote.
#[derive(Debug, Clone)]
pub struct ReportFiles {
    /// The report folder.
    pub dir: PathBuf,
    /// Every file written, relative to `dir`.
    pub files: Vec<String>,
}

enum Block {
    Heading(u8, String),
    Para(String),
    Table {
        header: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Figure {
        caption: String,
        svg: String,
        png: String,
        svg_file: String,
    },
}

fn fmt(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.2}")
    }
}

fn fmt_diff(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:+.2}")
    }
}

fn norm_label(p: f64) -> String {
    if p.is_infinite() {
        "∞".into()
    } else if p.fract() == 0.0 {
        format!("{}", p as i64)
    } else {
        format!("{p}")
    }
}

fn published_of(results: &Results, method: &str) -> (Option<f64>, Option<f64>) {
    let entry = &results.manifest["published"]["methods"][method];
    (entry[0].as_f64(), entry[1].as_f64())
}

/// Writes the report for the results in `results_dir` into `out_dir`.
pub fn generate(results_dir: &Path, out_dir: &Path) -> Result<ReportFiles, ReportError> {
    let results = load(results_dir)?;
    std::fs::create_dir_all(out_dir).map_err(|e| ReportError::Write {
        path: out_dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let name = results.manifest["experiment"]
        .as_str()
        .unwrap_or("experiment")
        .to_string();
    let mut blocks = vec![Block::Heading(1, format!("cablebench report: {name}"))];
    let m = &results.manifest;
    let solve = m["solve_seconds"].as_f64().unwrap_or(f64::NAN);
    // Runs since the streaming writer record how long writing outlasted solving.
    let stage = match m["write_seconds"].as_f64() {
        Some(write) => format!(
            "run stage {:.1} s (solving {solve:.1} s, Parquet writing overlapped with it and {write:.1} s after)",
            solve + write
        ),
        None => format!("solve stage {solve:.1} s"),
    };
    blocks.push(Block::Para(format!(
        "Experiment `{}` (SHA-256 `{}`), cablebench {}, commit `{}`. Run on {} ({}), {} threads, {} poses × {} methods, {stage}. Admissibility tolerance {:e}.",
        m["experiment_file"].as_str().unwrap_or("?"),
        &m["experiment_sha256"].as_str().unwrap_or("?")[..12.min(m["experiment_sha256"].as_str().unwrap_or("?").len())],
        m["cablebench_version"].as_str().unwrap_or("?"),
        m["git_commit"].as_str().map(|c| &c[..12.min(c.len())]).unwrap_or("unknown"),
        m["host"].as_str().unwrap_or("?"),
        m["cpu"].as_str().unwrap_or("?"),
        m["threads"],
        m["poses"],
        m["methods"],
        m["tolerance"].as_f64().unwrap_or(f64::NAN),
    )));
    let published_set = m["published"]["pose_set"].as_str().map(String::from);
    let reference_set = published_set.clone().or_else(|| {
        m["pose_sets"]
            .as_array()
            .and_then(|s| s.iter().find(|p| p["kind"] == "box").or(s.first()))
            .and_then(|p| p["name"].as_str().map(String::from))
    });
    let robots: Vec<String> = results
        .summary
        .iter()
        .map(|r| r.robot.clone())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut files = Vec::new();
    for robot in &robots {
        let set = reference_set.clone().unwrap_or_default();
        let rows: Vec<&SummaryRecord> = results
            .summary
            .iter()
            .filter(|r| &r.robot == robot && r.pose_set == set)
            .collect();
        if rows.is_empty() {
            continue;
        }
        section_for_robot(
            &results,
            robot,
            &set,
            &rows,
            out_dir,
            &mut blocks,
            &mut files,
        )?;
    }
    pose_set_overview(&results, &mut blocks);
    discrepancy(&results, reference_set.as_deref(), &mut blocks);
    if let Some(text) = results.manifest["discussion"].as_str() {
        blocks.push(Block::Heading(2, "Discussion".into()));
        for para in text.split("\n\n").map(str::trim).filter(|p| !p.is_empty()) {
            blocks.push(Block::Para(para.replace('\n', " ")));
        }
    }
    slices(&results, out_dir, &mut blocks, &mut files)?;
    let md = markdown(&blocks);
    let html = html(&name, &blocks);
    for (file, text) in [("README.md", md), ("report.html", html)] {
        let path = out_dir.join(file);
        std::fs::write(&path, text).map_err(|e| ReportError::Write {
            path: path.clone(),
            message: e.to_string(),
        })?;
        files.push(file.to_string());
    }
    Ok(ReportFiles {
        dir: out_dir.to_path_buf(),
        files,
    })
}

fn families(rows: &[&SummaryRecord]) -> (Vec<Family>, Vec<f64>) {
    let fams: BTreeSet<Family> = rows
        .iter()
        .filter(|r| r.objective == "pnorm")
        .map(|r| Family::of(r))
        .collect();
    let mut norms: Vec<f64> = rows
        .iter()
        .filter(|r| r.objective == "pnorm")
        .map(|r| r.p)
        .collect();
    norms.sort_by(f64::total_cmp);
    norms.dedup();
    // The paper's order: unconstrained, sign-constrained, then relative.
    let mut fams: Vec<Family> = fams.into_iter().collect();
    fams.sort_by_key(|f| {
        (
            f.solver.clone(),
            f.reference != "zero",
            f.reference.clone(),
            f.constraint != "none",
            f.constraint.clone(),
            f.objective.clone(),
        )
    });
    (fams, norms)
}

fn section_for_robot(
    results: &Results,
    robot: &str,
    set: &str,
    rows: &[&SummaryRecord],
    out_dir: &Path,
    blocks: &mut Vec<Block>,
    files: &mut Vec<String>,
) -> Result<(), ReportError> {
    let ws = rows.iter().find(|r| r.method == "static-workspace");
    let ws_pct = ws.map_or(f64::NAN, |r| r.percent);
    let ws_paper = results.manifest["published"]["static_workspace"].as_f64();
    let has_paper = results.manifest["published"]["pose_set"].as_str() == Some(set);
    let (fams, norms) = families(rows);
    let find = |f: &Family, p: f64| {
        rows.iter()
            .find(|r| Family::of(r) == *f && (r.p == p || (r.p.is_nan() && p.is_nan())))
            .copied()
    };
    blocks.push(Block::Heading(
        2,
        format!("Robot `{robot}`, pose set `{set}`"),
    ));
    let ws_poses = ws.map_or(0, |r| r.poses);
    blocks.push(Block::Para(format!(
        "{ws_poses} poses; the static workspace W_S (Eq. 9) holds {} % of them.",
        fmt(ws_pct)
    )));
    // Tables 3–6.
    let mut header = vec!["Family".to_string(), "".to_string(), "W_S".to_string()];
    header.extend(norms.iter().map(|p| format!("{}-norm", norm_label(*p))));
    let mut table = Vec::new();
    let mut mu_table = Vec::new();
    for f in &fams {
        let label = match f.paper_table() {
            Some(t) if has_paper => format!("{} (Table {t})", f.label()),
            _ => f.label(),
        };
        let mut ours = vec![label.clone(), "cablebench".into(), fmt(ws_pct)];
        let mut paper = vec![
            String::new(),
            "paper".into(),
            ws_paper.filter(|_| has_paper).map_or("–".into(), fmt),
        ];
        let mut diff = vec![
            String::new(),
            "difference".into(),
            ws_paper
                .filter(|_| has_paper)
                .map_or("–".into(), |v| fmt_diff(ws_pct - v)),
        ];
        let mut mu_ours = vec![label, "cablebench".into()];
        let mut mu_paper = vec![String::new(), "paper".into()];
        let mut mu_diff = vec![String::new(), "difference".into()];
        let mut any_paper = false;
        for &p in &norms {
            let r = find(f, p);
            let (pub_pct, pub_mu) = r.map_or((None, None), |r| {
                if has_paper {
                    published_of(results, &r.method)
                } else {
                    (None, None)
                }
            });
            any_paper |= pub_pct.is_some() || pub_mu.is_some();
            let pct = r.map_or(f64::NAN, |r| r.percent);
            let mu = r.map_or(f64::NAN, |r| r.mean_mu);
            ours.push(fmt(pct));
            paper.push(pub_pct.map_or("–".into(), fmt));
            diff.push(pub_pct.map_or("–".into(), |v| fmt_diff(pct - v)));
            mu_ours.push(fmt(mu));
            mu_paper.push(pub_mu.map_or("–".into(), fmt));
            mu_diff.push(pub_mu.map_or("–".into(), |v| fmt_diff(mu - v)));
        }
        if any_paper {
            // The family name goes on the first of its three rows.
            paper[0] = std::mem::take(&mut ours[0]);
            mu_paper[0] = std::mem::take(&mut mu_ours[0]);
            table.extend([paper, ours, diff]);
            mu_table.extend([mu_paper, mu_ours, mu_diff]);
        } else {
            table.push(ours);
            mu_table.push(mu_ours);
        }
    }
    blocks.push(Block::Heading(
        3,
        "Admissible percentage of the pose set (Tables 3–6)".into(),
    ));
    blocks.push(Block::Table {
        header: header.clone(),
        rows: table,
    });
    blocks.push(Block::Heading(
        3,
        "Force-distribution index μ (Table 7)".into(),
    ));
    blocks.push(Block::Para("μ = mean over the admissible poses of ‖f − f_mid‖_∞ (Eq. 14 on a uniform grid), in the force unit of the robot.".into()));
    let mut mu_header = header.clone();
    mu_header.remove(2);
    blocks.push(Block::Table {
        header: mu_header,
        rows: mu_table,
    });
    // Methods outside the p-norm families.
    let others: Vec<&&SummaryRecord> = rows
        .iter()
        .filter(|r| r.objective != "pnorm" && r.method != "static-workspace")
        .collect();
    if !others.is_empty() {
        blocks.push(Block::Heading(3, "Other methods".into()));
        let rows = others
            .iter()
            .map(|r| {
                vec![
                    format!("`{}`", r.method),
                    fmt(r.percent),
                    fmt(r.mean_mu),
                    fmt(r.median_ns),
                ]
            })
            .collect();
        blocks.push(Block::Table {
            header: vec![
                "method".into(),
                "admissible %".into(),
                "μ".into(),
                "median ns".into(),
            ],
            rows,
        });
    }
    // Fig. 6.
    let groups: Vec<String> = norms.iter().map(|p| norm_label(*p)).collect();
    let series: Vec<(String, Vec<Option<f64>>)> = fams
        .iter()
        .map(|f| {
            (
                f.label(),
                norms
                    .iter()
                    .map(|&p| find(f, p).map(|r| r.percent))
                    .collect(),
            )
        })
        .collect();
    if !series.is_empty() {
        let stem = format!("fig6-{robot}");
        let png = out_dir.join(format!("{stem}.png"));
        let title = format!("Admissible percentage of `{set}`, all methods ({robot})");
        let svg = render_both!((1000, 520), &png, |root| charts::grouped_bars(
            &root,
            &title,
            &groups,
            &series,
            Some((format!("W_S = {} %", fmt(ws_pct)), ws_pct)),
            "admissible poses (%)"
        ))
        .map_err(|e| ReportError::Write {
            path: png.clone(),
            message: e,
        })?;
        add_figure(
            out_dir,
            &stem,
            svg,
            format!("Fig. 6 — {title}. The dashed line is the static workspace."),
            blocks,
            files,
        )?;
    }
    // Timing.
    blocks.push(Block::Heading(3, "Solver timing".into()));
    blocks.push(Block::Para(format!(
        "Wall time per solve on `{set}`, measured inside the run on {} with {} threads (the static-workspace test and every method of a pose share one factorization of W, timed separately). Shared machines are noisy: compare medians within one run.",
        results.manifest["cpu"].as_str().unwrap_or("?"),
        results.manifest["threads"]
    )));
    let timing_rows: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                format!("`{}`", r.method),
                r.solver.clone(),
                format!("{:.0}", r.median_ns),
                format!("{:.0}", r.p95_ns),
                if r.median_ns > 0.0 {
                    format!("{:.0}", 1e9 / r.median_ns)
                } else {
                    "–".into()
                },
            ]
        })
        .collect();
    blocks.push(Block::Table {
        header: vec![
            "method".into(),
            "solver".into(),
            "median ns".into(),
            "p95 ns".into(),
            "solves/s (median)".into(),
        ],
        rows: timing_rows,
    });
    let bars: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|r| (r.method.clone(), r.median_ns, r.p95_ns))
        .collect();
    let stem = format!("timing-{robot}");
    let png = out_dir.join(format!("{stem}.png"));
    let height = 90 + 18 * bars.len() as u32;
    let title = format!("Time per solve ({robot}, {set})");
    let svg = render_both!((1000, height), &png, |root| charts::timing_bars(
        &root, &title, &bars
    ))
    .map_err(|e| ReportError::Write {
        path: png.clone(),
        message: e,
    })?;
    add_figure(
        out_dir,
        &stem,
        svg,
        format!("{title}: median (bar) and p95 (tick), log scale."),
        blocks,
        files,
    )?;
    Ok(())
}

fn pose_set_overview(results: &Results, blocks: &mut Vec<Block>) {
    let rows: Vec<Vec<String>> = results
        .summary
        .iter()
        .filter(|r| r.method == "static-workspace")
        .map(|r| {
            let info = results.manifest["pose_sets"]
                .as_array()
                .and_then(|s| s.iter().find(|p| p["name"] == r.pose_set.as_str()))
                .cloned()
                .unwrap_or_default();
            vec![
                format!("`{}`", r.robot),
                format!("`{}`", r.pose_set),
                info["kind"].as_str().unwrap_or("?").to_string(),
                info["convention"].as_str().unwrap_or("–").to_string(),
                info["step"].as_f64().map_or("–".into(), |s| format!("{s}")),
                r.poses.to_string(),
                fmt(r.percent),
            ]
        })
        .collect();
    blocks.push(Block::Heading(
        2,
        "Static workspace by robot and pose set".into(),
    ));
    blocks.push(Block::Table {
        header: [
            "robot",
            "pose set",
            "kind",
            "convention",
            "step (m)",
            "poses",
            "W_S %",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
}

fn discrepancy(results: &Results, set: Option<&str>, blocks: &mut Vec<Block>) {
    let published = &results.manifest["published"];
    let Some(source) = published["source"].as_str() else {
        return;
    };
    let set = set.unwrap_or("");
    blocks.push(Block::Heading(2, "Reproduced and not reproduced".into()));
    let ws = results
        .summary
        .iter()
        .find(|r| r.method == "static-workspace" && r.pose_set == set)
        .map_or(f64::NAN, |r| r.percent);
    let mut text = format!("Published values: {source}. ");
    if let Some(paper) = published["static_workspace"].as_f64() {
        let _ = write!(
            text,
            "The static workspace is {} % here against {} % published ({} percentage points). ",
            fmt(ws),
            fmt(paper),
            fmt_diff(ws - paper)
        );
    }
    let mut within = 0;
    let mut total = 0;
    let mut worst: Vec<(f64, String)> = Vec::new();
    let mut mu_within = 0;
    let mut mu_total = 0;
    for r in results.summary.iter().filter(|r| r.pose_set == set) {
        let (pct, mu) = published_of(results, &r.method);
        if let Some(p) = pct {
            total += 1;
            let d = r.percent - p;
            if d.abs() <= 1.0 {
                within += 1;
            }
            worst.push((
                d.abs(),
                format!("`{}` {} vs {}", r.method, fmt(r.percent), fmt(p)),
            ));
        }
        if let Some(m) = mu {
            mu_total += 1;
            if (r.mean_mu - m).abs() <= 0.5 {
                mu_within += 1;
            }
        }
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    let _ = write!(
        text,
        "{within} of {total} published percentages are reproduced within 1 percentage point, and {mu_within} of {mu_total} published μ within 0.5. Largest percentage gaps: {}.",
        worst.iter().take(3).map(|w| w.1.clone()).collect::<Vec<_>>().join("; ")
    );
    blocks.push(Block::Para(text));
}

fn slices(
    results: &Results,
    out_dir: &Path,
    blocks: &mut Vec<Block>,
    files: &mut Vec<String>,
) -> Result<(), ReportError> {
    if results.slices.is_empty() {
        return Ok(());
    }
    blocks.push(Block::Heading(2, "Workspace slices (Figs. 3–5)".into()));
    // Families and norms from the summary, so slices follow the same grouping as the tables.
    let mut by_family: BTreeMap<Family, Vec<(f64, String)>> = BTreeMap::new();
    for r in &results.summary {
        if r.objective == "pnorm" && results.slices.first().is_some_and(|s| s.name == r.pose_set) {
            by_family
                .entry(Family::of(r))
                .or_default()
                .push((r.p, r.method.clone()));
        }
    }
    let mut fams: Vec<(Family, Vec<(f64, String)>)> = by_family.into_iter().collect();
    fams.sort_by_key(|(f, _)| {
        (
            f.solver.clone(),
            f.reference != "zero",
            f.reference.clone(),
            f.constraint != "none",
            f.constraint.clone(),
        )
    });
    for slice in &results.slices {
        let step = slice.xs.get(1).map_or(0.0, |x1| x1 - slice.xs[0]);
        blocks.push(Block::Para(format!("Slice `{}` of robot `{}` at z = {} m, {} × {} poses ({:.0} mm step). Yellow: admissible with the method; light blue: inside W_S but not admissible; dark blue: outside W_S.", slice.name, slice.robot, slice.z, slice.xs.len(), slice.ys.len(), step * 1000.0)));
        for (fam, methods) in &fams {
            let mut methods = methods.clone();
            methods.sort_by(|a, b| a.0.total_cmp(&b.0));
            let panels: Vec<(String, String)> = methods
                .iter()
                .map(|(p, id)| (format!("{}-norm", norm_label(*p)), id.clone()))
                .collect();
            let columns = 4;
            let rows = panels.len().div_ceil(columns) as u32;
            let stem = format!(
                "slice-{}-{}-{}-{}-{}",
                slice.robot, slice.name, fam.constraint, fam.reference, fam.solver
            );
            let png = out_dir.join(format!("{stem}.png"));
            let title = format!("{} — z = {} m ({})", fam.label(), slice.z, slice.robot);
            let svg = render_both!((1200, 90 + 170 * rows), &png, |root| charts::slice_panels(
                &root, &title, slice, &panels, columns
            ))
            .map_err(|e| ReportError::Write {
                path: png.clone(),
                message: e,
            })?;
            add_figure(out_dir, &stem, svg, title, blocks, files)?;
        }
    }
    Ok(())
}

/// Saves a rendered chart as `<stem>.svg` (its PNG is already written) and adds it to the document.
fn add_figure(
    out_dir: &Path,
    stem: &str,
    svg: String,
    caption: String,
    blocks: &mut Vec<Block>,
    files: &mut Vec<String>,
) -> Result<(), ReportError> {
    let path = out_dir.join(format!("{stem}.svg"));
    std::fs::write(&path, &svg).map_err(|e| ReportError::Write {
        path: path.clone(),
        message: e.to_string(),
    })?;
    files.push(format!("{stem}.svg"));
    files.push(format!("{stem}.png"));
    blocks.push(Block::Figure {
        caption,
        svg,
        png: format!("{stem}.png"),
        svg_file: format!("{stem}.svg"),
    });
    Ok(())
}

fn markdown(blocks: &[Block]) -> String {
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "{} {text}\n", "#".repeat(*level as usize));
            }
            Block::Para(text) => {
                let _ = writeln!(out, "{text}\n");
            }
            Block::Table { header, rows } => {
                let _ = writeln!(out, "| {} |", header.join(" | "));
                let _ = writeln!(
                    out,
                    "|{}|",
                    header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
                );
                for r in rows {
                    let _ = writeln!(out, "| {} |", r.join(" | "));
                }
                out.push('\n');
            }
            Block::Figure { caption, png, .. } => {
                let _ = writeln!(out, "![{caption}]({png})\n\n*{caption}*\n");
            }
        }
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Inline code spans in backticks become `<code>`.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(s).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            out.push_str(part);
        }
    }
    out
}

fn html(name: &str, blocks: &[Block]) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cablebench report: {}</title>\n<style>body{{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222}}table{{border-collapse:collapse;margin:1em 0;font-size:13px}}td,th{{border:1px solid #bbb;padding:3px 7px;text-align:right}}td:first-child,th:first-child{{text-align:left}}figure{{margin:1.5em 0}}figcaption{{font-style:italic;color:#444}}code{{background:#f3f3f3;padding:0 3px}}svg{{max-width:100%;height:auto}}</style></head><body>\n",
        escape(name)
    );
    for b in blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "<h{level}>{}</h{level}>", inline(text));
            }
            Block::Para(text) => {
                let _ = writeln!(out, "<p>{}</p>", inline(text));
            }
            Block::Table { header, rows } => {
                out.push_str("<table><thead><tr>");
                for h in header {
                    let _ = write!(out, "<th>{}</th>", inline(h));
                }
                out.push_str("</tr></thead><tbody>\n");
                for r in rows {
                    out.push_str("<tr>");
                    for c in r {
                        let _ = write!(out, "<td>{}</td>", inline(c));
                    }
                    out.push_str("</tr>\n");
                }
                out.push_str("</tbody></table>\n");
            }
            Block::Figure {
                caption,
                svg,
                svg_file,
                ..
            } => {
                let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
                let _ = writeln!(
                    out,
                    "<figure id=\"{}\">{body}<figcaption>{}</figcaption></figure>",
                    escape(svg_file),
                    inline(caption)
                );
            }
        }
    }
    out.push_str("</body></html>\n");
    out
}
