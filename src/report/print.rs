//! The P matrix printed as the paper prints it (eqs. 15–20): SI units, four
//! decimals, with a common power-of-ten factor when every entry is small.
#![allow(non_snake_case)]

use crate::model::state::{Covariance, N, SYMBOLS};

/// The power of ten the paper would factor out: `k ≤ 0` such that the largest
/// entry divided by `10^k` prints with a non-zero leading digit at four
/// decimals (eq. 19 uses 10⁻³, eq. 20 10⁻⁴); 0 when the largest prints as is.
pub fn scale_exponent(P: &Covariance) -> i32 {
    let largest = P.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if largest == 0.0 || largest >= 0.01 {
        return 0;
    }
    (largest.log10().floor() as i32 + 1).min(0)
}

/// The rows of `P / 10^k`, each entry to four decimals.
pub fn paper_rows(P: &Covariance) -> (i32, Vec<Vec<String>>) {
    let k = scale_exponent(P);
    let f = 10f64.powi(-k);
    let rows = (0..N).map(|i| (0..N).map(|j| format!("{:.4}", P[(i, j)] * f)).collect()).collect();
    (k, rows)
}

/// A plain-text block: a header of state symbols, then the rows.
pub fn paper_text(P: &Covariance) -> String {
    let (k, rows) = paper_rows(P);
    let mut out = String::new();
    if k != 0 {
        out.push_str(&format!("× 10^{k}\n"));
    }
    for s in SYMBOLS {
        out.push_str(&format!("{s:>9}"));
    }
    out.push('\n');
    for row in rows {
        for v in row {
            out.push_str(&format!("{v:>9}"));
        }
        out.push('\n');
    }
    out
}

/// A number as people read it: the minus sign, not a hyphen.
pub fn minus(text: impl Into<String>) -> String {
    text.into().replace('-', "\u{2212}")
}

/// `10` raised to `k`, written with superscripts: "10⁻⁴".
pub fn power_of_ten(k: i32) -> String {
    let digits: String = k
        .unsigned_abs()
        .to_string()
        .chars()
        .map(|c| "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().nth(c as usize - '0' as usize).unwrap_or(c))
        .collect();
    format!("10{}{digits}", if k < 0 { "⁻" } else { "" })
}

/// A state's value in the unit it is shown in: N to 3 decimals, degrees to
/// 2, millimetres to 2.
pub fn shown(i: usize, si: f64) -> String {
    let v = si * crate::model::state::TO_DISPLAY[i];
    minus(if i == crate::model::state::F { format!("{v:.3}") } else { format!("{v:.2}") })
}

/// A setting's value as its input shows it: up to ten significant digits,
/// no trailing zeros (1000, not 1000.0000000000001).
pub fn setting_value(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (9 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let text = format!("{v:.digits$}");
    let text = if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { &text };
    text.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn scale_factor_as_in_eqs_19_and_20() {
        let mut P = Covariance::zeros();
        P[(1, 1)] = 0.0203;
        assert_eq!(scale_exponent(&P), 0);
        P[(1, 1)] = 0.193e-3;
        assert_eq!(scale_exponent(&P), -3);
        P[(1, 1)] = 0.1389e-4;
        assert_eq!(scale_exponent(&P), -4);
        let (k, rows) = paper_rows(&P);
        assert_eq!(k, -4);
        assert_eq!(rows[1][1], "0.1389");
    }

    #[test]
    fn values_as_people_read_them() {
        assert_eq!(setting_value(1000.0000000000001), "1000");
        assert_eq!(setting_value(12.5), "12.5");
        assert_eq!(setting_value(0.2), "0.2");
        assert_eq!(setting_value(128.49999999999997), "128.5");
        assert_eq!(setting_value(26.0), "26");
        assert_eq!(minus("-26°"), "−26°");
        assert_eq!(power_of_ten(-4), "10⁻⁴");
        assert_eq!(shown(crate::model::state::Y, -0.0093), "−9.30");
    }
}
