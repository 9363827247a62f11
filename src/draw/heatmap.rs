//! The error covariance P as a 6×6 heatmap in a signed, diverging colour map
//! (ColorBrewer RdBu: red positive, blue negative, safe for colour-blind
//! viewers), with the values printed in each cell as the paper prints them
//! (eqs. 15–19), shorter in small cells and not at all in tiny ones. The
//! colour follows the printed value: one that reads zero is white.

#![allow(non_snake_case)]

use super::{minus, power_of_ten, text_width, wrap, Look, FONT};
use crate::model::state::{Covariance, State, N, SYMBOLS};
use crate::report::print::paper_rows;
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
    /// Every view, in the page's order.
    pub const ALL: [View; 3] = [View::Raw, View::Correlation, View::Relative];

    /// The view of this name, if one has it.
    pub fn parse(name: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.name() == name)
    }

    /// The view's name: "raw", "correlation" or "relative".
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
            View::Relative => "Relative",
        }
    }

    /// What the view shows, in words.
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

type Rows = Vec<Vec<String>>;

/// The cells' texts: as the paper prints them (correlations to two
/// decimals), and shorter for small cells (two significant digits of the
/// largest entry, at most three decimals; correlations to one), both over
/// the factor 10^k.
fn texts(m: &Covariance, view: View) -> (i32, Rows, Rows) {
    let print = |decimals: usize, f: f64| -> Rows {
        (0..N).map(|i| (0..N).map(|j| format!("{:.decimals$}", m[(i, j)] * f)).collect()).collect()
    };
    if view == View::Correlation {
        return (0, print(2, 1.0), print(1, 1.0));
    }
    let (k, paper) = paper_rows(m);
    let f = 10f64.powi(-k);
    let top = m.iter().fold(0.0f64, |a, v| a.max((v * f).abs()));
    let decimals = if top > 0.0 { (1 - top.log10().floor() as i32).clamp(0, 3) as usize } else { 3 };
    (k, paper, print(decimals, f))
}

/// Whether a cell's text reads as zero ("0.0000", "-0.00").
fn reads_zero(text: &str) -> bool {
    text.parse::<f64>() == Ok(0.0)
}

/// Draw P in `view` on `area`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    P: &Covariance,
    prior_sigma: &State,
    view: View,
    look: &Look,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let palette = look.palette();
    root.fill(&palette.paper)?;
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let px = |v: f64| look.px(v);
    let (m, t) = values(P, prior_sigma, view);
    let (k, paper, short) = texts(&m, view);

    let title_font = look.bold(17.0, palette.ink);
    let small = look.font(13.0, palette.muted);
    let factor = if k != 0 { format!("  ×\u{a0}{}", power_of_ten(k)) } else { String::new() };
    let title = wrap(root, &format!("{}{factor}", view.title()), &title_font, w - px(16.0))?;
    let title_line = look.tx(17.0) + px(3.0);
    for (n, line) in title.iter().enumerate() {
        root.draw(&Text::new(line.clone(), (px(8.0), px(6.0) + n as i32 * title_line), title_font.clone()))?;
    }

    // The colour scale's labels: its ends, and its middle between them if
    // there is room, else on lines of their own below.
    let (low, mid, high) = match view {
        View::Correlation => (minus("-1"), "0".to_string(), "+1".to_string()),
        _ => (minus("-max"), format!("0   (signed log, {} decades)", DECADES as i32), "+max".to_string()),
    };
    let text_w = |s: &str| text_width(root, s, &small);
    let (low_w, mid_w, high_w) = (text_w(&low)?, text_w(&mid)?, text_w(&high)?);
    let legend_line = look.tx(13.0) + px(2.0);
    let top = px(14.0) + title.len() as i32 * title_line;
    let left = look.tx(18.0) + px(8.0);
    // The side of a cell, with `lines` lines of labels under the colour scale.
    let cell_for = |lines: i32| {
        let under = px(8.0) + look.tx(18.0) + px(11.0) + lines * legend_line + px(2.0);
        (w - left - px(6.0)).min(h - top - under).max(60) / N as i32
    };
    let mid_apart = mid_w + 2 * (low_w.max(high_w) + px(6.0)) > N as i32 * cell_for(1);
    let mid_lines = if mid_apart { wrap(root, &mid, &small, w - px(8.0))? } else { vec![mid] };
    let cell = cell_for(mid_apart as i32 + mid_lines.len() as i32);

    // The values at a size that suits the cell. The paper's four decimals may
    // shrink to 10 px in the normal look (a projector keeps 13 × text); then
    // shorter values; else none.
    let value_px = (cell as f64 / 4.3).clamp(look.text_px(13.0), look.text_px(24.0));
    let floor_px = if look.contrast { value_px } else { value_px.min(10.0 * look.text * look.scale) };
    // The largest size from `value_px` down to `floor` at which `rows` fit a cell.
    let size_for = |rows: &Rows, floor: f64| -> Result<Option<f64>, DrawingAreaErrorKind<DB::ErrorType>> {
        let widest = rows.iter().flatten().max_by_key(|s| s.len()).map_or("", |s| s.as_str());
        let width = text_width(root, &minus(widest), &TextStyle::from((FONT, value_px).into_font()))?.max(1);
        let size = value_px.min(value_px * (cell - px(6.0)) as f64 / width as f64);
        Ok((size >= floor && size as i32 <= cell - px(4.0)).then_some(size))
    };
    let shown = match (size_for(&paper, floor_px)?, size_for(&short, value_px)?) {
        (Some(size), _) => Some((&paper, size)),
        (None, Some(size)) => Some((&short, size)),
        (None, None) => None,
    };
    let value_font = TextStyle::from((FONT, shown.map_or(value_px, |(_, size)| size)).into_font());
    let shown = shown.map(|(rows, _)| rows);

    // The state symbols, smaller over narrow columns.
    let head_px = (cell as f64 / 1.5).clamp(look.text_px(13.0), look.text_px(18.0));
    let head_font = TextStyle::from((FONT, head_px).into_font().style(FontStyle::Bold)).color(&palette.ink);
    let centre = Pos::new(HPos::Center, VPos::Center);
    let grid_bottom = top + N as i32 * cell;
    for i in 0..N {
        let y = top + i as i32 * cell;
        let x = left + i as i32 * cell;
        root.draw(&Text::new(SYMBOLS[i], (left / 2 + px(1.0), y + cell / 2), head_font.clone().pos(centre)))?;
        root.draw(&Text::new(
            SYMBOLS[i],
            (x + cell / 2, grid_bottom + px(3.0) + look.tx(9.0)),
            head_font.clone().pos(centre),
        ))?;
        for j in 0..N {
            let (x0, y0) = (left + j as i32 * cell, y);
            // The colour follows the printed value: one that reads 0 is white.
            let text = shown.unwrap_or(&short)[i][j].as_str();
            let fill = palette.heat(if reads_zero(text) { 0.0 } else { t[(i, j)] });
            root.draw(&Rectangle::new([(x0, y0), (x0 + cell - 1, y0 + cell - 1)], fill.filled()))?;
            if shown.is_some() {
                let ink = palette.text_on(fill);
                let font = value_font.clone().color(&ink).pos(centre);
                root.draw(&Text::new(minus(text), (x0 + cell / 2, y0 + cell / 2), font))?;
            }
        }
    }

    // The colour scale, under the grid.
    let width = N as i32 * cell;
    let (lx, ly) = (left, grid_bottom + px(8.0) + look.tx(18.0));
    let bar = px(9.0);
    let steps = 60;
    for s in 0..steps {
        let v = -1.0 + 2.0 * (s as f64 + 0.5) / steps as f64;
        let x0 = lx + width * s / steps;
        let x1 = lx + width * (s + 1) / steps;
        root.draw(&Rectangle::new([(x0, ly), (x1, ly + bar)], palette.heat(v).filled()))?;
    }
    let below = ly + bar + px(2.0);
    let at = |h: HPos| small.clone().pos(Pos::new(h, VPos::Top));
    root.draw(&Text::new(low, (lx, below), at(HPos::Left)))?;
    root.draw(&Text::new(high, (lx + width, below), at(HPos::Right)))?;
    for (n, line) in mid_lines.iter().enumerate() {
        // Centred under the scale, as far as the canvas allows.
        let half = text_w(line)? / 2;
        let x = (lx + width / 2).min(w - px(4.0) - half).max(px(4.0) + half);
        root.draw(&Text::new(
            line.clone(),
            (x, below + (mid_apart as usize + n) as i32 * legend_line),
            at(HPos::Center),
        ))?;
    }
    root.present()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::Palette;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn colour_map_is_white_at_zero_and_signed() {
        for p in [Palette::STANDARD, Palette::PROJECTOR] {
            let colour = |t| p.heat(t);
            assert_eq!(colour(0.0), RGBColor(247, 247, 247));
            assert_eq!(colour(1.0), RGBColor(178, 24, 43));
            assert_eq!(colour(-1.0), RGBColor(33, 102, 172));
            assert!(colour(0.5).0 > colour(0.5).2, "positive is red");
            assert!(colour(-0.5).2 > colour(-0.5).0, "negative is blue");
        }
    }

    #[test]
    fn shorter_texts_keep_the_factor() {
        let mut P = Covariance::zeros();
        P[(1, 1)] = 0.0203;
        P[(1, 2)] = -0.0102;
        P[(0, 0)] = 0.00004;
        let (k, paper, short) = texts(&P, View::Raw);
        assert_eq!(k, 0);
        assert_eq!((paper[1][1].as_str(), paper[1][2].as_str(), paper[0][0].as_str()), ("0.0203", "-0.0102", "0.0000"));
        assert_eq!((short[1][1].as_str(), short[1][2].as_str()), ("0.020", "-0.010"));
        assert!(reads_zero(&paper[0][0]) && reads_zero("-0.00") && !reads_zero("0.0001"));
        P[(1, 1)] = 0.1389e-4;
        P[(1, 2)] = 0.0;
        let (k, paper, short) = texts(&P, View::Raw);
        assert_eq!((k, paper[1][1].as_str(), short[1][1].as_str()), (-4, "0.1389", "0.14"));
    }
}
