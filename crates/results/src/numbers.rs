//! How numbers are written as text in ids, labels and JSON files: one definition, so that a
//! number written by one crate reads back in another (JSON has no infinity or NaN).

/// The text of positive infinity.
pub const INFINITY_TEXT: &str = "inf";
/// The text of negative infinity.
pub const NEG_INFINITY_TEXT: &str = "-inf";
/// The text of NaN.
pub const NAN_TEXT: &str = "nan";

/// The text of a non-finite `v` (`inf`, `-inf`, `nan`); `None` for a finite one.
pub fn non_finite_text(v: f64) -> Option<&'static str> {
    if v.is_nan() {
        Some(NAN_TEXT)
    } else if v.is_infinite() {
        Some(if v > 0.0 {
            INFINITY_TEXT
        } else {
            NEG_INFINITY_TEXT
        })
    } else {
        None
    }
}

/// The inverse of [`non_finite_text`].
pub fn parse_non_finite(text: &str) -> Option<f64> {
    match text {
        INFINITY_TEXT => Some(f64::INFINITY),
        NEG_INFINITY_TEXT => Some(f64::NEG_INFINITY),
        NAN_TEXT => Some(f64::NAN),
        _ => None,
    }
}

/// `3`, `2.5`, `1e-7`, `8e307`, `inf` or `NaN`: numbers as they appear in ids and messages, in the
/// shortest form that reads back to the same double. Magnitudes from 1e-4 to below 1e15 are
/// written out; others in scientific form, so that no number takes hundreds of digits.
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        // Messages quote a NaN as Rust prints it; JSON files use [`NAN_TEXT`].
        "NaN".into()
    } else if let Some(text) = non_finite_text(v) {
        text.into()
    } else if v.abs() >= 1e15 || (v != 0.0 && v.abs() < 1e-4) {
        format!("{v:e}")
    } else if v == 0.0 && v.is_sign_negative() {
        "-0".into()
    } else if v.fract() == 0.0 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every written number reads back to the same double (Rust's float parser is the
    /// independent side), non-finite ones through [`parse_non_finite`].
    #[test]
    fn written_numbers_read_back_exactly() {
        let values = [
            0.0,
            -0.0,
            1.0,
            2.5,
            -3.0,
            1e-4,
            9.99e-5,
            1e-7,
            123456.789,
            1e15,
            8e307,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
        ];
        for v in values {
            let text = format_number(v);
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
        }
        for v in [f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(parse_non_finite(&format_number(v)), Some(v));
        }
        assert!(parse_non_finite(non_finite_text(f64::NAN).unwrap())
            .unwrap()
            .is_nan());
        assert_eq!(format_number(f64::NAN), "NaN");
        assert_eq!(format_number(3.0), "3");
        assert_eq!(format_number(1e-7), "1e-7");
        assert_eq!(parse_non_finite("lower"), None);
    }
}
