//! How numbers and lists read in the report: one formatter per kind of value.

pub(crate) fn fmt(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.2}")
    }
}

/// [`fmt`] of a value that may be null (a dash).
pub(crate) fn fmt_opt(v: Option<f64>) -> String {
    fmt(v.unwrap_or(f64::NAN))
}

pub(super) fn fmt_diff(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:+.2}")
    }
}

/// A size in bytes, in the largest unit (decimal: kB, MB, GB) that keeps it at least 1.
pub(super) fn fmt_bytes(bytes: u64) -> String {
    let v = bytes as f64;
    match v {
        _ if v >= 1e9 => format!("{:.2} GB", v / 1e9),
        _ if v >= 1e6 => format!("{:.1} MB", v / 1e6),
        _ if v >= 1e3 => format!("{:.1} kB", v / 1e3),
        _ => format!("{bytes} B"),
    }
}

/// A per-pose output's statistic: whole-number outputs (unit `count`, `cable` or `obstacle`)
/// as whole numbers, or halves (an even count's median is the mean of its two middle
/// values), where a sketched median lands within 0.5 % of one; other outputs to four
/// significant digits.
pub(crate) fn fmt_output(v: f64, unit: &str) -> String {
    if matches!(unit, "count" | "cable" | "obstacle") && v.is_finite() {
        let half = (2.0 * v).round() / 2.0;
        if (v - half).abs() <= 5e-3 * half.abs().max(1.0) {
            return cablebench_results::format_number(half);
        }
    }
    crate::charts::significant(v, 4)
}

pub(crate) fn fmt_count(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.0}")
    }
}

/// A sweep-axis value as a column heading: `3`, `2.5`, `∞`.
pub(super) fn sweep_label(v: f64) -> String {
    if v == f64::INFINITY {
        "∞".into()
    } else {
        cablebench_results::format_number(v)
    }
}

/// The first `n` characters of `s` (not bytes: manifest strings may be multibyte).
pub(super) fn prefix(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

/// `text` with its first letter upper-case, to begin a sentence with a label.
pub(super) fn capitalized(text: &str) -> String {
    let mut chars = text.chars();
    chars.next().map_or(String::new(), |first| {
        first.to_uppercase().chain(chars).collect()
    })
}

/// Names `items` as prose: `a`, `a and b`, `a, b and c`.
pub(super) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// `no unit`, or `in` and the unit in words ([`unit_words`]).
pub(crate) fn unit_phrase(unit: &str) -> String {
    match unit {
        "1" => "no unit".into(),
        unit => format!("in {}", unit_words(unit)),
    }
}

/// A declared output's unit ([`cablebench_tda::OutputInfo::unit`]) in words, for a colour bar or
/// a column's description: the robot-relative units named as such, since a robot file sets its
/// own force and length units.
pub(crate) fn unit_words(unit: &str) -> String {
    match unit {
        "1" => "no unit".into(),
        "force" => "the robot's force unit".into(),
        "length" => "the robot's length unit".into(),
        "deg" => "degrees".into(),
        "count" => "a count".into(),
        "cable" => "a cable's number".into(),
        "obstacle" => "an obstacle's number".into(),
        "wrench" => {
            "wrench units (force on the force components, force × length on the moments)".into()
        }
        "force^r" => "the robot's force unit to the power r, W's nullspace dimension".into(),
        other => other.to_string(),
    }
}

/// [`unit_words`] short enough for a colour bar's label (about 16 characters).
pub(crate) fn unit_short(unit: &str) -> String {
    match unit {
        "1" => "no unit".into(),
        "force" => "force unit".into(),
        "length" => "length unit".into(),
        "deg" => "degrees".into(),
        "count" => "count".into(),
        "cable" => "cable number".into(),
        "obstacle" => "obstacle number".into(),
        "wrench" => "wrench units".into(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::{fmt_output, unit_short, unit_words};

    #[test]
    fn units_are_words_a_reader_knows() {
        // The capacity margin's colour bar once read "in wrench".
        assert_eq!(unit_short("wrench"), "wrench units");
        assert!(unit_words("wrench").contains("force × length"));
        assert_eq!(unit_words("force"), "the robot's force unit");
        // Every short form fits the colour bar strip (about 16 characters at 12 px).
        for unit in [
            "1", "force", "length", "deg", "count", "cable", "obstacle", "wrench", "force^r",
        ] {
            assert!(unit_short(unit).chars().count() <= 16, "{unit}");
        }
    }

    #[test]
    fn whole_number_outputs_print_as_whole_numbers() {
        // A sketched median of vertex counts, an exact even-count median, an exact count.
        assert_eq!(fmt_output(4.003, "count"), "4");
        assert_eq!(fmt_output(4.5, "count"), "4.5");
        assert_eq!(fmt_output(64.0, "count"), "64");
        assert_eq!(fmt_output(3.0, "cable"), "3");
        assert_eq!(fmt_output(0.0, "count"), "0");
        // Other units keep four significant digits.
        assert_eq!(fmt_output(4.003, "1"), "4.003");
        assert_eq!(fmt_output(0.0, "length"), "0");
    }
}
