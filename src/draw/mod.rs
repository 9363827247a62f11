//! Drawing: the estimate traces and the P heatmap, with plotters, on any
//! plotters backend (the app hands it an HTML canvas). `scale` is the
//! device-pixel ratio, so text and lines keep their size on HiDPI screens.

pub mod heatmap;
pub mod histogram;
pub mod traces;

pub use crate::print::{minus, power_of_ten};

use plotters::style::RGBColor;

/// Okabe–Ito blue: the estimate and its ±2σ band.
pub const ESTIMATE: RGBColor = RGBColor(0, 114, 178);
/// Okabe–Ito vermillion: the truth.
pub const TRUTH: RGBColor = RGBColor(213, 94, 0);
pub const INK: RGBColor = RGBColor(30, 30, 30);
pub const MUTED: RGBColor = RGBColor(96, 96, 96);
pub const GRID: RGBColor = RGBColor(226, 226, 226);
pub const FONT: &str = "sans-serif";
