//! Drawing: the estimate traces and the P heatmap, with plotters, on any
//! plotters backend (the app hands it an HTML canvas). `scale` is the
//! device-pixel ratio, so text and lines keep their size on HiDPI screens.

pub mod heatmap;
pub mod histogram;
pub mod traces;

use plotters::style::RGBColor;

/// Okabe–Ito blue: the estimate and its ±2σ band.
pub const ESTIMATE: RGBColor = RGBColor(0, 114, 178);
/// Okabe–Ito vermillion: the truth.
pub const TRUTH: RGBColor = RGBColor(213, 94, 0);
pub const INK: RGBColor = RGBColor(30, 30, 30);
pub const MUTED: RGBColor = RGBColor(96, 96, 96);
pub const GRID: RGBColor = RGBColor(226, 226, 226);
pub const FONT: &str = "sans-serif";

/// Factor from SI to the unit each state is shown in: N, degrees, mm.
pub const DISPLAY: [f64; 6] =
    [1.0, 180.0 / std::f64::consts::PI, 180.0 / std::f64::consts::PI, 180.0 / std::f64::consts::PI, 1000.0, 1000.0];
/// The unit each state is shown in.
pub const UNITS: [&str; 6] = ["N", "°", "°", "°", "mm", "mm"];

/// A number as people read it: the minus sign, not a hyphen.
pub fn minus(text: String) -> String {
    text.replace('-', "\u{2212}")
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
