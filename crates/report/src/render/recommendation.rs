//! The recommendation that opens a report: per robot, which distribution methods to consider.
//! A method is on the front when no other is at least as good on every criterion and better on
//! one (Pareto); each front member says where it leads, each other method names one that rules
//! it out and on what. Built from the summary alone, so it cannot disagree with the tables.
//!
//! Criteria, in their default order: coverage (poses of W_S where the method is admissible;
//! more is better, compared exactly), balance (mean μ over its admissible poses; lower is
//! better, equal within 1e-9 relative), worst-case time (p99 per solve; lower is better, equal
//! within [`TIME_TIE`] relative, since two runs of one binary differ by that much on a shared
//! machine), and, where the experiment has trajectories, continuity (tension jumps summed over
//! the robot's trajectories; fewer is better, compared exactly). Two balance criteria can be
//! chosen besides (`recommend: {criteria: [...]}`): `margin`, the 5th percentile of the limit
//! margin over the admissible poses (higher is better), and `spread`, the median tension
//! spread (lower is better), both equal within 1e-9 relative.

use super::document::Doc;
use super::format::{and_list, fmt};
use crate::charts::format_duration as fmt_ns;
use crate::data::ProfileRow;
use cablebench_results::summary::SummaryRow;
use cablebench_results::Manifest;

/// Two p99 times within this share of the larger are a tie.
pub(super) const TIME_TIE: f64 = 0.05;

/// A criterion of the recommendation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Criterion {
    Coverage,
    Balance,
    Margin,
    Spread,
    Time,
    Continuity,
}

impl Criterion {
    /// The criterion in a verdict's ranks.
    fn short(self) -> &'static str {
        match self {
            Criterion::Coverage => "on coverage",
            Criterion::Balance => "on balance",
            Criterion::Margin => "on margin",
            Criterion::Spread => "on spread",
            Criterion::Time => "on p99 time",
            Criterion::Continuity => "on continuity",
        }
    }

    fn name(self) -> &'static str {
        match self {
            Criterion::Coverage => "coverage of W_S",
            Criterion::Balance => "balance (mean μ)",
            Criterion::Margin => "limit margin (p5)",
            Criterion::Spread => "tension spread (median)",
            Criterion::Time => "worst-case time (p99)",
            Criterion::Continuity => "continuity (tension jumps)",
        }
    }
}

/// The criteria of `m`'s experiment (`recommend: {criteria: [...]}`), or the default order
/// (names a later version may add are skipped).
pub(super) fn criteria_of(m: &Manifest) -> Vec<Criterion> {
    let named: Vec<Criterion> = m
        .recommend
        .iter()
        .filter_map(|n| match n.as_str() {
            "coverage" => Some(Criterion::Coverage),
            "balance" => Some(Criterion::Balance),
            "margin" => Some(Criterion::Margin),
            "spread" => Some(Criterion::Spread),
            "time" => Some(Criterion::Time),
            "continuity" => Some(Criterion::Continuity),
            _ => None,
        })
        .collect();
    match named.is_empty() {
        false => named,
        true => vec![
            Criterion::Coverage,
            Criterion::Balance,
            Criterion::Time,
            Criterion::Continuity,
        ],
    }
}

/// One method's scores; `None` is worse than any value.
#[derive(Debug, Clone)]
pub(super) struct Scores<'a> {
    pub row: &'a SummaryRow,
    pub coverage: u64,
    pub balance: Option<f64>,
    /// The p5 limit margin and the median spread, where the summary has them.
    pub margin: Option<f64>,
    pub spread: Option<f64>,
    /// p99 per solve (the p95, or the median, in results written before the p99 column).
    pub time: f64,
    pub continuity: Option<u64>,
    /// Where on the grid it misses poses of W_S ([`missed_where`]).
    pub missed_where: Option<String>,
}

/// How `a` compares with `b` on `c`: `Greater` when `a` is better.
fn compare(c: Criterion, a: &Scores, b: &Scores) -> std::cmp::Ordering {
    use std::cmp::Ordering::*;
    let lower_better = |x: Option<f64>, y: Option<f64>, tie: f64| match (x, y) {
        (Some(x), Some(y)) if (x - y).abs() <= tie * x.abs().max(y.abs()) => Equal,
        (Some(x), Some(y)) => y.total_cmp(&x),
        (Some(_), None) => Greater,
        (None, Some(_)) => Less,
        (None, None) => Equal,
    };
    match c {
        Criterion::Coverage => a.coverage.cmp(&b.coverage),
        Criterion::Balance => lower_better(a.balance, b.balance, 1e-9),
        // Higher is better: compared as the lower of their negatives.
        Criterion::Margin => lower_better(a.margin.map(|v| -v), b.margin.map(|v| -v), 1e-9),
        Criterion::Spread => lower_better(a.spread, b.spread, 1e-9),
        Criterion::Time => lower_better(
            Some(a.time).filter(|t| t.is_finite()),
            Some(b.time).filter(|t| t.is_finite()),
            TIME_TIE,
        ),
        Criterion::Continuity => match (a.continuity, b.continuity) {
            (Some(x), Some(y)) => y.cmp(&x),
            (Some(_), None) => Greater,
            (None, Some(_)) => Less,
            (None, None) => Equal,
        },
    }
}

/// Whether `a` dominates `b`: at least as good on every criterion, better on one.
fn dominates(criteria: &[Criterion], a: &Scores, b: &Scores) -> bool {
    let orders: Vec<_> = criteria.iter().map(|&c| compare(c, a, b)).collect();
    orders.iter().all(|o| o.is_ge()) && orders.iter().any(|o| o.is_gt())
}

/// A score as the table shows it.
fn shown(c: Criterion, s: &Scores, reference: u64) -> String {
    match c {
        Criterion::Coverage => match reference {
            0 => s.coverage.to_string(),
            n if s.coverage == n => format!("all {n} poses"),
            n => format!(
                "{} % ({} of {n} poses missed{})",
                fmt(100.0 * s.coverage as f64 / n as f64),
                n - s.coverage,
                s.missed_where
                    .as_ref()
                    .map_or(String::new(), |w| format!(", {w}"))
            ),
        },
        Criterion::Balance => s.balance.map_or("–".to_string(), fmt),
        Criterion::Margin => s.margin.map_or("–".to_string(), fmt),
        Criterion::Spread => s.spread.map_or("–".to_string(), fmt),
        Criterion::Time if s.time.is_finite() => fmt_ns(s.time),
        Criterion::Time => "–".to_string(),
        Criterion::Continuity => s.continuity.map_or("–".to_string(), |j| j.to_string()),
    }
}

/// The front (in `scores` order) and, for every other method, the first front member that
/// dominates it.
pub(super) fn front(
    criteria: &[Criterion],
    scores: &[Scores],
) -> (Vec<usize>, Vec<(usize, usize)>) {
    let on_front: Vec<usize> = (0..scores.len())
        .filter(|&i| !scores.iter().any(|o| dominates(criteria, o, &scores[i])))
        .collect();
    let ruled_out = (0..scores.len())
        .filter(|i| !on_front.contains(i))
        .map(|i| {
            let by = on_front
                .iter()
                .copied()
                .find(|&f| dominates(criteria, &scores[f], &scores[i]))
                // A dominating method off the front is itself dominated by a front member,
                // which then dominates this one too (dominance is transitive).
                .unwrap_or(on_front[0]);
            (i, by)
        })
        .collect();
    (on_front, ruled_out)
}

/// What one robot's recommendation is built from.
pub(super) struct Inputs<'a> {
    /// W_S's row on the reference pose set.
    pub ws: &'a SummaryRow,
    /// The robot's rows there.
    pub rows: &'a [&'a SummaryRow],
    /// Its rows on the experiment's trajectories.
    pub trajectory_rows: &'a [&'a SummaryRow],
    /// The reference pose set's profile by height (empty when it is not a grid).
    pub profile: &'a [&'a ProfileRow],
}

/// The z levels of `profile` where `method` admits fewer poses than W_S (`workspace`) holds,
/// as "at z = a–b (k of n levels)", or `None` where it misses none or there is no profile. The
/// distribution methods' admissible poses lie in W_S, so those are where its misses are.
fn missed_where(profile: &[&ProfileRow], workspace: &str, method: &str) -> Option<String> {
    let at = |id: &str| {
        let mut levels: Vec<(f64, u64)> = profile
            .iter()
            .filter(|p| p.method == id)
            .map(|p| (p.z, p.admissible))
            .collect();
        levels.sort_by(|a, b| a.0.total_cmp(&b.0));
        levels
    };
    let (ws, mine) = (at(workspace), at(method));
    if ws.len() < 2 || ws.len() != mine.len() {
        return None;
    }
    let short: Vec<f64> = ws
        .iter()
        .zip(&mine)
        .filter(|(w, m)| w.0 == m.0 && w.1 > m.1)
        .map(|(w, _)| w.0)
        .collect();
    let (first, last) = (short.first()?, short.last()?);
    let z = super::workspaces::z_label;
    Some(match short.len() {
        1 => format!("at z = {}", z(*first)),
        k if k == ws.len() => "at every z level".to_string(),
        k => format!(
            "at z = {}–{} ({k} of {} levels)",
            z(*first),
            z(*last),
            ws.len()
        ),
    })
}

/// Every distribution method's scores on the recommendation's criteria.
fn scores_of<'a>(m: &Manifest, inputs: &Inputs<'a>) -> Vec<Scores<'a>> {
    let Inputs {
        ws,
        rows,
        trajectory_rows,
        profile,
    } = *inputs;
    rows.iter()
        .filter(|r| m.is_distribution(&r.method) && r.status("unsupported") != r.poses)
        .map(|r| {
            let jumps: Vec<u64> = trajectory_rows
                .iter()
                .filter(|t| t.method == r.method)
                .filter_map(|t| t.continuity.as_ref().map(|c| c.jumps))
                .collect();
            Scores {
                row: r,
                coverage: r.admissible_in_reference.unwrap_or(r.admissible_poses),
                balance: r.mean_mu,
                margin: r.balance.map(|b| b.margin_p5),
                spread: r.balance.map(|b| b.spread_median),
                // Results written before the p99 column have the p95 instead.
                time: [r.p99_ns, r.p95_ns, r.median_ns]
                    .into_iter()
                    .find(|t| t.is_finite())
                    .unwrap_or(f64::NAN),
                continuity: (!jumps.is_empty()).then(|| jumps.iter().sum()),
                missed_where: missed_where(profile, &ws.method, &r.method),
            }
        })
        .collect()
}

/// The recommendation for one robot from its distribution methods' rows on the reference pose
/// set, W_S's row there, and its rows on trajectories.
pub(super) fn recommendation(
    m: &Manifest,
    criteria: &[Criterion],
    inputs: &Inputs<'_>,
    doc: &mut Doc,
) {
    let ws = inputs.ws;
    let reference = ws.admissible_poses;
    let scores = scores_of(m, inputs);
    if scores.is_empty() {
        return;
    }
    let criteria: Vec<Criterion> = criteria
        .iter()
        .copied()
        .filter(|&c| c != Criterion::Continuity || scores.iter().any(|s| s.continuity.is_some()))
        .collect();
    doc.heading(3, format!("Robot `{}`: which method to run", ws.robot));
    let (on_front, ruled_out) = front(&criteria, &scores);
    doc.para(format!(
        "From {} on pose set `{}`, the criteria in this order: {}. A method is on the front when no other is at least as good on every criterion and better on one; p99 times within {} % count as equal, being within the noise of a shared machine. {}",
        match scores.len() {
            1 => "its one distribution method".to_string(),
            n => format!("its {n} distribution methods"),
        },
        ws.pose_set,
        and_list(&criteria.iter().map(|c| c.name().to_string()).collect::<Vec<_>>()),
        (100.0 * TIME_TIE).round(),
        match on_front.len() {
            1 if scores.len() == 1 => "With one method there is nothing to compare it with.".to_string(),
            1 => "One method is on the front.".to_string(),
            n => format!("{n} methods are on the front."),
        }
    ));
    let mut header = vec!["Method".to_string(), "id".to_string()];
    header.extend(criteria.iter().map(|c| c.name().to_string()));
    header.push("verdict".to_string());
    let mut table = Vec::new();
    for &i in &on_front {
        table.push(line(
            &criteria,
            &scores,
            i,
            reference,
            front_reason(&criteria, &scores, &on_front, i),
        ));
    }
    for &(i, by) in &ruled_out {
        table.push(line(
            &criteria,
            &scores,
            i,
            reference,
            ruled_out_reason(&criteria, &scores, i, by),
        ));
    }
    doc.table(header, table);
}

fn line(
    criteria: &[Criterion],
    scores: &[Scores],
    i: usize,
    reference: u64,
    verdict: String,
) -> Vec<String> {
    let s = &scores[i];
    let mut cells = vec![s.row.label.clone(), format!("`{}`", s.row.method)];
    cells.extend(criteria.iter().map(|&c| shown(c, s, reference)));
    cells.push(verdict);
    cells
}

/// Why front member `i` is there: its rank on each criterion among the front (ties share a
/// rank), and the members it ties with on every criterion.
fn front_reason(criteria: &[Criterion], scores: &[Scores], on_front: &[usize], i: usize) -> String {
    let ordinal = |k: usize| match (k % 10, k % 100) {
        (1, r) if r != 11 => format!("{k}st"),
        (2, r) if r != 12 => format!("{k}nd"),
        (3, r) if r != 13 => format!("{k}rd"),
        _ => format!("{k}th"),
    };
    let ranks: Vec<String> = criteria
        .iter()
        .map(|&c| {
            let better = on_front
                .iter()
                .filter(|&&j| compare(c, &scores[j], &scores[i]).is_gt())
                .count();
            format!("{} {}", ordinal(better + 1), c.short())
        })
        .collect();
    let twins: Vec<String> = on_front
        .iter()
        .filter(|&&j| j != i)
        .filter(|&&j| {
            criteria
                .iter()
                .all(|&c| compare(c, &scores[i], &scores[j]).is_eq())
        })
        .map(|&j| format!("`{}`", scores[j].row.method))
        .collect();
    let mut text = match on_front.len() {
        1 => "the front's one method: best or tied on every criterion".to_string(),
        n => format!("front, of {n}: {}", ranks.join(", ")),
    };
    if !twins.is_empty() {
        text.push_str(&format!(
            "; tied on every criterion with {}",
            twins.join(", ")
        ));
    }
    text
}

/// Why method `i` is ruled out: the front member `by` dominates it, on these criteria.
fn ruled_out_reason(criteria: &[Criterion], scores: &[Scores], i: usize, by: usize) -> String {
    let better: Vec<String> = criteria
        .iter()
        .filter(|&&c| compare(c, &scores[by], &scores[i]).is_gt())
        .map(|&c| c.name().to_string())
        .collect();
    format!(
        "ruled out by `{}`: as good on every criterion, better on {}",
        scores[by].row.method,
        and_list(&better)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::tests::row;

    fn scored(method: &str, coverage: u64, mu: Option<f64>, p99: f64) -> SummaryRow {
        let mut r = row(method, coverage, 100);
        r.mean_mu = mu;
        r.p99_ns = p99;
        r
    }

    fn scores(rows: &[SummaryRow]) -> Vec<Scores<'_>> {
        rows.iter()
            .map(|r| Scores {
                row: r,
                coverage: r.admissible_poses,
                balance: r.mean_mu,
                margin: r.balance.map(|b| b.margin_p5),
                spread: r.balance.map(|b| b.spread_median),
                time: r.p99_ns,
                continuity: None,
                missed_where: None,
            })
            .collect()
    }

    const CRITERIA: [Criterion; 3] = [Criterion::Coverage, Criterion::Balance, Criterion::Time];

    #[test]
    fn the_front_is_every_undominated_method_and_ties_stay_on_it() {
        let rows = [
            // Full coverage, balanced, slow.
            scored("a", 100, Some(10.0), 5000.0),
            // The same scores as `a` (its time within the 5 % tie): a tie, both on the front.
            scored("b", 100, Some(10.0), 4900.0),
            // Fast but covers less: a trade-off on the front.
            scored("c", 90, Some(12.0), 500.0),
            // Worse than `c` on everything: ruled out by it.
            scored("d", 80, Some(13.0), 800.0),
            // No admissible pose (no μ) and slow: ruled out.
            scored("e", 0, None, 9000.0),
        ];
        let s = scores(&rows);
        let (front, ruled_out) = front(&CRITERIA, &s);
        assert_eq!(front, vec![0, 1, 2]);
        assert_eq!(ruled_out, vec![(3, 2), (4, 0)]);
        assert_eq!(
            front_reason(&CRITERIA, &s, &front, 0),
            "front, of 3: 1st on coverage, 1st on balance, 2nd on p99 time; tied on every criterion with `b`"
        );
        assert_eq!(
            front_reason(&CRITERIA, &s, &front, 2),
            "front, of 3: 3rd on coverage, 3rd on balance, 1st on p99 time"
        );
        let why = ruled_out_reason(&CRITERIA, &s, 3, 2);
        assert!(
            why.contains("`c`")
                && why.contains("coverage of W_S, balance (mean μ) and worst-case time (p99)"),
            "{why}"
        );
    }

    #[test]
    fn a_time_just_past_the_tie_decides() {
        // 6 % slower on p99 with equal coverage and balance: dominated.
        let rows = [
            scored("a", 100, Some(1.0), 1000.0),
            scored("b", 100, Some(1.0), 1060.0),
        ];
        let s = scores(&rows);
        assert_eq!(front(&CRITERIA, &s), (vec![0], vec![(1, 0)]));
        // A criterion list without time: a tie again.
        let (f, _) = front(&[Criterion::Coverage, Criterion::Balance], &s);
        assert_eq!(f, vec![0, 1]);
    }

    #[test]
    fn the_readme_states_the_time_tie() {
        let readme = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"),
        )
        .unwrap();
        let stated = format!(
            "p99 per solve, equal within {} %",
            (100.0 * TIME_TIE).round()
        );
        assert!(readme.contains(&stated), "the README should say `{stated}`");
    }

    #[test]
    fn coverage_names_the_poses_missed() {
        let rows = [scored("a", 97, Some(1.0), 1.0)];
        let s = scores(&rows);
        assert_eq!(
            shown(Criterion::Coverage, &s[0], 100),
            "97.00 % (3 of 100 poses missed)"
        );
        assert_eq!(shown(Criterion::Coverage, &s[0], 97), "all 97 poses");
    }

    #[test]
    fn a_larger_margin_and_a_smaller_spread_are_better() {
        let balanced = |method: &str, margin: f64, spread: f64| {
            let mut r = scored(method, 100, Some(1.0), 1.0);
            r.balance = Some(cablebench_results::summary::Balance {
                margin_min: 0.0,
                margin_p5: margin,
                margin_median: margin,
                spread_median: spread,
                spread_max: spread,
            });
            r
        };
        // `a` keeps more slack, `b` spreads less: each wins one criterion.
        let rows = [balanced("a", 20.0, 50.0), balanced("b", 10.0, 40.0)];
        let s = scores(&rows);
        assert_eq!(front(&[Criterion::Margin], &s), (vec![0], vec![(1, 0)]));
        assert_eq!(front(&[Criterion::Spread], &s), (vec![1], vec![(0, 1)]));
        let both = [Criterion::Margin, Criterion::Spread];
        assert_eq!(front(&both, &s).0, vec![0, 1]);
        // A method without balance columns (older results) is worse than any with them.
        let rows = [balanced("a", 20.0, 50.0), scored("c", 100, Some(1.0), 1.0)];
        let s = scores(&rows);
        assert_eq!(front(&both, &s), (vec![0], vec![(1, 0)]));
        assert_eq!(shown(Criterion::Margin, &s[1], 100), "–");
    }

    #[test]
    fn a_method_that_misses_poses_says_where() {
        let level = |method: &str, z: f64, admissible: u64| ProfileRow {
            robot: "r".into(),
            pose_set: "grid".into(),
            method: method.into(),
            z,
            poses: 10,
            admissible,
        };
        let rows = [
            level("ws", 0.075, 8),
            level("ws", 0.225, 9),
            level("ws", 0.375, 10),
            level("a", 0.075, 6),
            level("a", 0.225, 7),
            level("a", 0.375, 10),
            level("b", 0.075, 8),
            level("b", 0.225, 9),
            level("b", 0.375, 9),
            level("c", 0.075, 0),
            level("c", 0.225, 0),
            level("c", 0.375, 0),
        ];
        let profile: Vec<&ProfileRow> = rows.iter().collect();
        assert_eq!(
            missed_where(&profile, "ws", "a").as_deref(),
            Some("at z = 0.075–0.225 (2 of 3 levels)")
        );
        assert_eq!(
            missed_where(&profile, "ws", "b").as_deref(),
            Some("at z = 0.375")
        );
        assert_eq!(
            missed_where(&profile, "ws", "c").as_deref(),
            Some("at every z level")
        );
        assert_eq!(missed_where(&profile, "ws", "ws"), None);
        assert_eq!(missed_where(&[], "ws", "a"), None);
        // In the coverage cell.
        let r = scored("a", 95, Some(1.0), 1.0);
        let mut s = scores(std::slice::from_ref(&r));
        s[0].missed_where = missed_where(&profile, "ws", "a");
        assert_eq!(
            shown(Criterion::Coverage, &s[0], 100),
            "95.00 % (5 of 100 poses missed, at z = 0.075–0.225 (2 of 3 levels))"
        );
    }
}
