//! The findings paragraph: coverage of the static workspace, balance and time, with ties and near
//! misses named from the numbers alone.

use super::document::Doc;
use super::format::{and_list, capitalized, fmt};
use crate::charts;
use cablebench_results::summary::SummaryRow;
use cablebench_results::Manifest;

/// The largest share of the static workspace's poses a method may miss and still be counted,
/// in the findings, among those that fall short of it by a few poses rather than by a region.
pub(super) const NEAR_MISS: f64 = 1e-3;

/// A method as the findings name it: its label and, in code, its id.
pub(super) fn named(r: &SummaryRow) -> String {
    format!("{} (`{}`)", r.label, r.method)
}

/// The section's conclusions, generated from its rows so that they cannot go stale: which
/// methods are admissible on the whole static workspace, which of those balance tensions best,
/// and what they cost per solve.
pub(super) fn findings(m: &Manifest, ws: &SummaryRow, rows: &[&SummaryRow], doc: &mut Doc) {
    let mut methods: Vec<&SummaryRow> = rows
        .iter()
        .copied()
        .filter(|r| m.is_distribution(&r.method) && r.status("unsupported") != r.poses)
        .collect();
    if methods.is_empty() {
        return;
    }
    methods.sort_by(|a, b| a.label.cmp(&b.label));
    let (full, partial): (Vec<&SummaryRow>, Vec<&SummaryRow>) = methods
        .iter()
        .copied()
        .partition(|r| r.admissible_poses == ws.admissible_poses);
    let mut text = String::from("**Findings.** ");
    if full.is_empty() {
        text.push_str("No method is admissible on the whole static workspace. ");
    } else if methods.len() == 1 {
        text.push_str(&format!(
            "The one method, {}, is admissible on the whole static workspace ({} % of the poses). ",
            named(full[0]),
            fmt(ws.admissible_percent)
        ));
    } else {
        text.push_str(&format!(
            "{} of {} methods are admissible on the whole static workspace ({} % of the poses): {}. ",
            full.len(),
            methods.len(),
            fmt(ws.admissible_percent),
            full.iter().map(|r| named(r)).collect::<Vec<_>>().join(", ")
        ));
    }
    text.push_str(&shortfall(ws, &partial, full.is_empty()));
    let pool = if full.is_empty() { &methods } else { &full };
    text.push_str(&balance_sentence(pool, full.is_empty()));
    if let Some(robot) = m.robots.iter().find(|r| r.id == ws.robot) {
        text.push_str(&ceiling_sentence(robot));
    }
    text.push_str(&time_sentence(pool));
    doc.para(text);
}

/// The findings' sentence on the ceiling of μ for `robot`: on admissible tensions
/// `μ = max_i |f_i − f_mid,i| ≤ max_i (f_max,i − f_min,i) / 2`, reached when a cable is at a
/// limit, so a reader can tell how far from it the methods' means are and how little room
/// there is to tell them apart. Empty for a robot without cables.
pub(super) fn ceiling_sentence(robot: &cablebench_results::RobotRecord) -> String {
    let ceiling = robot
        .tension_min
        .iter()
        .zip(&robot.tension_max)
        .map(|(lo, hi)| 0.5 * (hi - lo))
        .fold(f64::NEG_INFINITY, f64::max);
    if !ceiling.is_finite() {
        return String::new();
    }
    format!(
        "On admissible tensions μ is at most {} for this robot (half its widest tension range, reached with a cable at a limit). ",
        fmt(ceiling)
    )
}

/// The findings' sentence on balance among `pool` (the methods admissible on all of the static
/// workspace, or all methods when `all` is set): the best mean μ and every method tied at it,
/// or, for a single method, its own.
pub(super) fn balance_sentence(pool: &[&SummaryRow], all: bool) -> String {
    let finite: Vec<&&SummaryRow> = pool.iter().filter(|r| r.mean_mu.is_some()).collect();
    let Some(best) = finite
        .iter()
        .filter_map(|r| r.mean_mu)
        .min_by(f64::total_cmp)
    else {
        return String::new();
    };
    if let [only] = pool {
        return format!(
            "{} balances tensions at mean μ {}. ",
            named(only),
            fmt(best)
        );
    }
    let tied: Vec<String> = finite
        .iter()
        .filter(|r| r.mean_mu == Some(best))
        .map(|r| named(r))
        .collect();
    let among = if all { "all methods" } else { "those" };
    if tied.len() == 1 {
        format!(
            "Among {among}, {} balances tensions best (mean μ {}). ",
            tied[0],
            fmt(best)
        )
    } else {
        format!(
            "Among {among}, {} methods tie for the best balance (mean μ {}): {}. ",
            tied.len(),
            fmt(best),
            and_list(&tied)
        )
    }
}

/// The findings' sentence on the median time per solve over `pool`: its range, or the one time
/// when a single method (or every method) takes it.
pub(super) fn time_sentence(pool: &[&SummaryRow]) -> String {
    let timed: Vec<&&SummaryRow> = pool.iter().filter(|r| r.median_ns.is_finite()).collect();
    let fast = timed
        .iter()
        .min_by(|a, b| a.median_ns.total_cmp(&b.median_ns));
    let slow = timed
        .iter()
        .max_by(|a, b| a.median_ns.total_cmp(&b.median_ns));
    let (Some(fast), Some(slow)) = (fast, slow) else {
        return String::new();
    };
    if timed.len() == 1 {
        format!(
            "{} takes {} per solve (median).",
            capitalized(&named(fast)),
            charts::format_duration(fast.median_ns)
        )
    } else if fast.median_ns == slow.median_ns {
        format!(
            "Each of them takes {} per solve (median).",
            charts::format_duration(fast.median_ns)
        )
    } else {
        format!(
            "Median time per solve ranges from {} for {} to {} for {}.",
            charts::format_duration(fast.median_ns),
            named(fast),
            charts::format_duration(slow.median_ns),
            named(slow)
        )
    }
}

/// The findings' sentence on the methods admissible on less than the static workspace `ws`:
/// how many, those that miss only a sliver of it (at most [`NEAR_MISS`] of its poses, such as
/// poses where the limits can be met only within the admissibility tolerance) told apart from
/// those that miss a region of it, and the lowest share. Empty when `partial` is; `every`
/// says that `partial` is every method (none reaches all of the static workspace).
pub(super) fn shortfall(ws: &SummaryRow, partial: &[&SummaryRow], every: bool) -> String {
    if partial.is_empty() {
        return String::new();
    }
    let missed = |r: &SummaryRow| ws.admissible_poses.saturating_sub(r.admissible_poses);
    let (near, far): (Vec<&SummaryRow>, Vec<&SummaryRow>) = partial
        .iter()
        .copied()
        .partition(|r| (missed(r) as f64) <= NEAR_MISS * ws.admissible_poses as f64);
    let mut text = if every && partial.len() == 1 {
        "The only method falls short of it".to_string()
    } else if every {
        format!("All {} fall short of it", partial.len())
    } else {
        format!("The other {} fall short of it", partial.len())
    };
    if let Some(most) = near.iter().map(|r| missed(r)).max() {
        let share = 100.0 * most as f64 / ws.admissible_poses.max(1) as f64;
        let by = format!(
            "by at most {} of its {} poses ({} %)",
            most,
            ws.admissible_poses,
            charts::significant(share, 3)
        );
        match (far.is_empty(), near.len()) {
            (true, _) => text.push_str(&format!(" {by}")),
            (false, 1) => text.push_str(&format!(": {} {by}", named(near[0]))),
            (false, n) => text.push_str(&format!(": {n} of them {by}")),
        }
    }
    if let Some(worst) = far
        .iter()
        .min_by(|a, b| a.admissible_percent.total_cmp(&b.admissible_percent))
    {
        let others = match (near.is_empty(), far.len()) {
            (true, _) => String::new(),
            (false, 1) => " the other one".to_string(),
            (false, n) => format!(" the other {n}"),
        };
        text.push_str(&format!(
            ",{others} down to {} % for {}",
            fmt(worst.admissible_percent),
            named(worst)
        ));
    }
    text.push_str(". ");
    text
}
