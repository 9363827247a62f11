//! The error covariance P as a 6×6 heatmap in a signed, diverging colour map
//! (ColorBrewer RdBu: red positive, blue negative, safe for colour-blind
//! viewers), with the values printed in each cell as the paper prints them
//! (eqs. 15–19).

#![allow(non_snake_case)]

use super::{minus, power_of_ten, FONT, INK, MUTED};
use crate::print::paper_rows;
use crate::state::{Covariance, State, N, SYMBOLS};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Which matrix the heatmap shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// P in SI units (N, rad, m), printed as the paper prints it.
    Raw,
    /// ρᵢⱼ = Pᵢⱼ / √(Pᵢᵢ Pⱼⱼ).
    Correlation,
    /// Pᵢⱼ / (σ₀ᵢ σ₀ⱼ): the share of the prior left (diagonal (σ/σ₀)²).
    Relative,
}

impl View {
    pub const ALL: [View; 3] = [View::Raw, View::Correlation, View::Relative];

    pub fn parse(name: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            View::Raw => "raw",
            View::Correlation => "correlation",
            View::Relative => "relative",
        }
    }

    /// The label of its button.
    pub fn label(self) -> &'static str {
        match self {
            View::Raw => "Raw P",
            View::Correlation => "Correlation",
            View::Relative => "Relative to prior",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            View::Raw => "P in SI units (N, rad, m), printed as the paper prints it",
            View::Correlation => "ρᵢⱼ = Pᵢⱼ / √(Pᵢᵢ Pⱼⱼ)",
            View::Relative => "Pᵢⱼ / (σ₀ᵢ σ₀ⱼ): the share of the prior left",
        }
    }

    fn title(self) -> &'static str {
        match self {
            View::Raw => "P (SI units: N, rad, m)",
            View::Correlation => "Correlation ρ",
            View::Relative => "P relative to the prior, Pᵢⱼ/(σ₀ᵢσ₀ⱼ)",
        }
    }
}

/// RdBu, from −1 (blue) through 0 (white) to +1 (red).
const STOPS: [(f64, (u8, u8, u8)); 7] = [
    (-1.0, (33, 102, 172)),
    (-0.6, (103, 169, 207)),
    (-0.25, (209, 229, 240)),
    (0.0, (247, 247, 247)),
    (0.25, (253, 219, 199)),
    (0.6, (239, 138, 98)),
    (1.0, (178, 24, 43)),
];

/// The colour of `t` in [−1, 1].
pub fn colour(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let k = STOPS.iter().position(|&(s, _)| s >= t).unwrap_or(STOPS.len() - 1).max(1);
    let ((s0, c0), (s1, c1)) = (STOPS[k - 1], STOPS[k]);
    let w = if s1 > s0 { (t - s0) / (s1 - s0) } else { 0.0 };
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * w).round() as u8;
    RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2))
}

/// Decades of magnitude the signed-log colour scale spans.
const DECADES: f64 = 6.0;

/// The matrix a view shows, and where each value sits on the colour scale.
fn values(P: &Covariance, prior_sigma: &State, view: View) -> (Covariance, Covariance) {
    let m = match view {
        View::Raw => *P,
        View::Correlation => {
            let sd = State::from_fn(|i, _| P[(i, i)].max(0.0).sqrt());
            Covariance::from_fn(|i, j| if sd[i] > 0.0 && sd[j] > 0.0 { P[(i, j)] / (sd[i] * sd[j]) } else { 0.0 })
        }
        View::Relative => Covariance::from_fn(|i, j| P[(i, j)] / (prior_sigma[i] * prior_sigma[j])),
    };
    let t = match view {
        View::Correlation => m,
        _ => {
            // Signed log: the largest magnitude at ±1, DECADES below it at 0.
            let top = m.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(f64::MIN_POSITIVE);
            m.map(|v| {
                let level = ((v.abs() / top).log10() + DECADES) / DECADES;
                v.signum() * level.clamp(0.0, 1.0)
            })
        }
    };
    (m, t)
}

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    P: &Covariance,
    prior_sigma: &State,
    view: View,
    scale: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let px = |v: f64| (v * scale).round() as i32;
    let (m, t) = values(P, prior_sigma, view);
    let (k, rows) = match view {
        View::Correlation => (0, (0..N).map(|i| (0..N).map(|j| format!("{:.2}", m[(i, j)])).collect()).collect()),
        _ => paper_rows(&m),
    };

    let title_font = (FONT, 17.0 * scale).into_font().style(FontStyle::Bold).color(&INK);
    let head_font = (FONT, 18.0 * scale).into_font().style(FontStyle::Bold).color(&INK);
    let small = (FONT, 13.0 * scale).into_font().color(&MUTED);
    let factor = if k != 0 { format!("  × {}", power_of_ten(k)) } else { String::new() };
    root.draw(&Text::new(format!("{}{factor}", view.title()), (px(8.0), px(6.0)), title_font))?;

    let top = px(34.0);
    let left = px(26.0);
    let legend_h = px(30.0);
    let size = ((w as i32 - left - px(6.0)).min(h as i32 - top - px(24.0) - legend_h)).max(60);
    let cell = size / N as i32;
    let value_px = (cell as f64 / 4.3).min(17.0 * scale);
    let centre = Pos::new(HPos::Center, VPos::Center);
    for i in 0..N {
        let y = top + i as i32 * cell;
        let x = left + i as i32 * cell;
        root.draw(&Text::new(SYMBOLS[i], (left - px(12.0), y + cell / 2), head_font.clone().pos(centre)))?;
        root.draw(&Text::new(
            SYMBOLS[i],
            (x + cell / 2, top + N as i32 * cell + px(12.0)),
            head_font.clone().pos(centre),
        ))?;
        for j in 0..N {
            let (x0, y0) = (left + j as i32 * cell, y);
            let fill = colour(t[(i, j)]);
            root.draw(&Rectangle::new([(x0, y0), (x0 + cell - 1, y0 + cell - 1)], fill.filled()))?;
            let luminance = 0.299 * fill.0 as f64 + 0.587 * fill.1 as f64 + 0.114 * fill.2 as f64;
            let ink = if luminance < 140.0 { WHITE } else { INK };
            let font = (FONT, value_px).into_font().color(&ink).pos(centre);
            root.draw(&Text::new(minus(rows[i][j].as_str()), (x0 + cell / 2, y0 + cell / 2), font))?;
        }
    }

    // The colour scale, under the grid.
    let width = N as i32 * cell;
    let (lx, ly) = (left, top + width + px(26.0));
    let bar = px(9.0);
    let steps = 60;
    for s in 0..steps {
        let v = -1.0 + 2.0 * (s as f64 + 0.5) / steps as f64;
        let x0 = lx + width * s / steps;
        let x1 = lx + width * (s + 1) / steps;
        root.draw(&Rectangle::new([(x0, ly), (x1, ly + bar)], colour(v).filled()))?;
    }
    let (low, mid, high) = match view {
        View::Correlation => (minus("-1"), "0".to_string(), "+1".to_string()),
        _ => (minus("-max"), format!("0   (signed log, {} decades)", DECADES as i32), "+max".to_string()),
    };
    let below = ly + bar + px(2.0);
    root.draw(&Text::new(low, (lx, below), small.clone().pos(Pos::new(HPos::Left, VPos::Top))))?;
    root.draw(&Text::new(mid, (lx + width / 2, below), small.clone().pos(Pos::new(HPos::Center, VPos::Top))))?;
    root.draw(&Text::new(high, (lx + width, below), small.pos(Pos::new(HPos::Right, VPos::Top))))?;
    root.present()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_map_is_white_at_zero_and_signed() {
        assert_eq!(colour(0.0), RGBColor(247, 247, 247));
        assert_eq!(colour(1.0), RGBColor(178, 24, 43));
        assert_eq!(colour(-1.0), RGBColor(33, 102, 172));
        assert!(colour(0.5).0 > colour(0.5).2, "positive is red");
        assert!(colour(-0.5).2 > colour(-0.5).0, "negative is blue");
    }
}
