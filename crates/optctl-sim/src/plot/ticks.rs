//! Tick and value text: at most 6 significant digits, trailing zeros removed, no "-0",
//! plain decimals for 1e-3 <= |v| < 1e5 and `<mantissa>e<exponent>` outside.

/// The text of tick value `v` on an axis spanning `span` (> 0; values within 1e-9 span of
/// zero are zero: the "-0.0" or "1.4e-17" that tick arithmetic leaves there). NaN and
/// infinities, which no axis holds, read "n/a".
pub fn tick_text(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if v == 0.0 || (span.is_finite() && span > 0.0 && v.abs() < 1e-9 * span) {
        return "0".into();
    }
    number_text(v)
}

/// A value with 6 significant digits and no trailing zeros (`1e7`, `2.5e-5`, `0.3`,
/// `-12.5`); zero (also -0) reads `0`, non-finite values `n/a`.
pub fn number_text(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    let sci = format!("{v:.5e}");
    let (mant, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if !(1e-3..1e5).contains(&a) || !(-3..5).contains(&exp) {
        return format!("{}e{exp}", trim(mant));
    }
    // 6 significant digits: 5 - exp decimals.
    let decimals = usize::try_from(5 - exp).unwrap_or(0);
    let s = trim(&format!("{v:.decimals$}"));
    if s == "-0" { "0".into() } else { s }
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_values() {
        assert_eq!(tick_text(-0.0, 1.0), "0");
        assert_eq!(tick_text(-1.3877787807814457e-17, 1.0), "0");
        assert_eq!(tick_text(1e7, 2e7), "1e7");
        assert_eq!(tick_text(10_000_000.0, 1.0), "1e7");
        assert_eq!(tick_text(1e-5, 1e-5), "1e-5");
        assert_eq!(tick_text(2.5e-5, 1e-4), "2.5e-5");
        assert_eq!(tick_text(0.1 + 0.2, 1.0), "0.3");
        assert_eq!(tick_text(-0.5, 1.0), "-0.5");
        assert_eq!(tick_text(99_999.0, 1e5), "99999");
        assert_eq!(tick_text(100_000.0, 1e5), "1e5");
        assert_eq!(tick_text(0.001, 0.01), "0.001");
        assert_eq!(tick_text(-1e-20, 1e-19), "-1e-20");
        assert_eq!(tick_text(f64::NAN, 1.0), "n/a");
        assert_eq!(tick_text(f64::NEG_INFINITY, 1.0), "n/a");
        assert_eq!(number_text(-12.5), "-12.5");
        assert_eq!(number_text(std::f64::consts::FRAC_PI_2), "1.5708");
    }

    #[test]
    fn no_text_reads_minus_zero_or_a_giant() {
        for k in -400..400 {
            let v = f64::from(k) * 0.05 - 3.0 * f64::EPSILON;
            let s = tick_text(v, 40.0);
            assert!(s != "-0" && s != "-0.0", "{v}: {s}");
            assert!(s.len() <= 12, "{v}: {s}");
        }
        for e in -30..30 {
            let s = tick_text(10f64.powi(e), 1.0);
            assert!(s.len() <= 6, "1e{e}: {s}");
            assert!(!s.contains("NaN") && !s.contains("inf"));
        }
    }
}
