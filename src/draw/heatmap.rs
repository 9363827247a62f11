//! The error covariance P as a 6×6 heatmap in a signed, diverging colour map
//! (ColorBrewer RdBu: red positive, blue negative, safe for colour-blind
//! viewers), with the values printed in each cell as the paper prints them
//! (eqs. 15–19), shorter in small cells and not at all in tiny ones. The
//! colour follows the printed value: one that reads zero is white.

#![allow(non_snake_case)]

use super::{minus, power_of_ten, text_width, wrap, Look, FONT};
use crate::model::state::{Covariance, State, N, SYMBOLS, TO_DISPLAY};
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

    /// The title over the compact values: σ on the diagonal, ρ off it.
    fn compact_title(self) -> &'static str {
        match self {
            View::Raw => "σ (N, °, mm) and ρ",
            View::Correlation => "Correlation ρ",
            View::Relative => "σ/σ₀ and ρ",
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

/// `text` as printed: a value that rounds to zero ("-0.0000") is "0", without a sign.
fn unsigned_zero(text: String) -> String {
    if reads_zero(&text) {
        "0".to_string()
    } else {
        text
    }
}

/// A σ in at most four characters, three significant digits where they fit:
/// "14.1", "8.17", ".801", ".009"; under 0.0005, "4e-4".
fn compact_sigma(v: f64) -> String {
    let text = match v {
        v if v >= 99.95 => format!("{v:.0}"),
        v if v >= 9.995 => format!("{v:.1}"),
        v if v >= 0.9995 => format!("{v:.2}"),
        v if v >= 0.0005 => format!("{v:.3}").replacen("0.", ".", 1),
        v => format!("{v:.0e}"),
    };
    unsigned_zero(text)
}

/// A correlation in at most four characters: ".50", "-.99", "0"; one that
/// rounds to ±1.00, "1" or "-1".
fn compact_rho(v: f64) -> String {
    unsigned_zero(format!("{v:.2}").replacen("0.", ".", 1).replace("1.00", "1"))
}

/// The cells' texts. As the paper prints them (correlations to two
/// decimals), over the factor 10^k; and compact, for small cells: each
/// state's σ on the diagonal (in its display unit, N, ° and mm, in the raw
/// view; σ/σ₀ in the relative one) and the correlations ρ off it, four
/// characters at most. A value that rounds to zero prints 0, with no sign.
fn texts(P: &Covariance, m: &Covariance, prior_sigma: &State, view: View) -> (i32, Rows, Rows) {
    let sd = |i: usize| P[(i, i)].max(0.0).sqrt();
    let compact = (0..N)
        .map(|i| {
            (0..N)
                .map(|j| match (i == j, view) {
                    (true, View::Raw) => compact_sigma(sd(i) * TO_DISPLAY[i]),
                    (true, View::Relative) => compact_sigma(sd(i) / prior_sigma[i]),
                    (true, View::Correlation) => compact_rho(m[(i, i)]),
                    (false, _) if sd(i) > 0.0 && sd(j) > 0.0 => compact_rho(P[(i, j)] / (sd(i) * sd(j))),
                    (false, _) => "0".to_string(),
                })
                .collect()
        })
        .collect();
    let (k, paper) = match view {
        View::Correlation => (0, (0..N).map(|i| (0..N).map(|j| format!("{:.2}", m[(i, j)])).collect()).collect()),
        _ => paper_rows(m),
    };
    let paper = paper.into_iter().map(|row: Vec<String>| row.into_iter().map(unsigned_zero).collect()).collect();
    (k, paper, compact)
}

/// Whether a cell's text reads as zero ("0.0000", "-0.00", "0").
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
    let (k, paper, compact) = texts(P, &m, prior_sigma, view);
    let title_font = look.bold(17.0, palette.ink);
    let small = look.font(13.0, palette.muted);
    let text_w = |s: &str| text_width(root, s, &small);
    let legend_line = look.tx(13.0) + px(2.0);
    let title_line = look.tx(17.0) + px(3.0);
    let left = look.tx(18.0) + px(8.0);
    let symbols_row = px(3.0) + look.tx(18.0);

    // The values at a size that suits the cell, never under 13 px × text
    // (18 px on a projector, 13 px on a phone): the paper's four decimals,
    // else the compact σ and ρ, else none. A layout: the title,
    // and the colour scale under the grid or beside it, whichever gives the
    // larger cells; its 0 at the scale's middle, the note on the signed log
    // on a line of its own.
    struct Layout {
        title: Vec<String>,
        top: i32,
        cell: i32,
        beside: bool,
        note: Vec<String>,
    }
    let value_px = |cell: i32| (cell as f64 / 4.3).clamp(look.text_px(13.0), look.text_px(24.0));
    // The largest size from `value_px` down to 13 px × text at which `rows` fit a cell.
    let size_for = |rows: &Rows, cell: i32| -> Result<Option<f64>, DrawingAreaErrorKind<DB::ErrorType>> {
        // Digits as 0s (digits are of one width): the same text from frame to frame, measured once.
        let widest = rows.iter().flatten().max_by_key(|s| s.chars().count()).map_or("", |s| s.as_str());
        let widest: String = widest.chars().map(|c| if c.is_ascii_digit() { '0' } else { c }).collect();
        let top = value_px(cell);
        let width = text_width(root, &minus(&widest), &TextStyle::from((FONT, top).into_font()))?.max(1);
        let size = top.min(top * (cell - px(6.0)) as f64 / width as f64);
        Ok((size >= look.text_px(13.0) && size as i32 <= cell - px(4.0)).then_some(size))
    };
    let layout = |compact: bool, beside: bool| -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
        let factor = if k != 0 && !compact { format!("  ×\u{a0}{}", power_of_ten(k)) } else { String::new() };
        let name = if compact { view.compact_title() } else { view.title() };
        let title = wrap(root, &format!("{name}{factor}"), &title_font, w - px(16.0))?;
        let top = px(14.0) + title.len() as i32 * title_line;
        let (low, mid, high) = scale_labels(view, compact);
        let side = px(8.0) + px(9.0) + px(4.0) + text_w(&low)?.max(text_w(&mid)?).max(text_w(&high)?) + px(4.0);
        let note = note(view, compact);
        let (cell, note) = if beside {
            let cell = (w - left - side).min(h - top - symbols_row - px(4.0)).max(60) / N as i32;
            // The note beside the scale, between its top and its middle.
            let lines = if note.is_empty() { vec![] } else { wrap(root, &note, &small, side - px(21.0))? };
            let room = N as i32 * cell / 2 - legend_line * 3 / 2;
            if lines.len() as i32 * legend_line > room
                || lines.iter().any(|l| text_w(l).unwrap_or(i32::MAX) > side - px(21.0))
            {
                return Ok(Layout { title, top, cell: 0, beside, note: lines });
            }
            (cell, lines)
        } else {
            let lines = if note.is_empty() { vec![] } else { wrap(root, &note, &small, w - px(8.0))? };
            let under = symbols_row + px(5.0) + px(11.0) + (1 + lines.len() as i32) * legend_line + px(2.0);
            ((w - left - px(6.0)).min(h - top - under).max(60) / N as i32, lines)
        };
        Ok(Layout { title, top, cell, beside, note })
    };
    // Of the scale under the grid and beside it, the layout with the larger cells.
    let best = |compact: bool| -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
        let (a, b) = (layout(compact, false)?, layout(compact, true)?);
        Ok(if b.cell > a.cell { b } else { a })
    };
    let as_paper = best(false)?;
    let (shown, compact, size, layout) = match size_for(&paper, as_paper.cell)? {
        Some(size) => (Some(&paper), false, size, as_paper),
        None => {
            let small = best(true)?;
            match size_for(&compact, small.cell)? {
                Some(size) => (Some(&compact), true, size, small),
                None => (None, false, 0.0, as_paper),
            }
        }
    };
    let Layout { title, top, cell, beside, note } = layout;
    for (n, line) in title.iter().enumerate() {
        root.draw(&Text::new(line.clone(), (px(8.0), px(6.0) + n as i32 * title_line), title_font.clone()))?;
    }
    let value_font = TextStyle::from((FONT, size).into_font());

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
            // The colour follows the printed value: one that reads 0 is
            // white. Compact, the colour is ρ's; a σ on the diagonal is
            // outlined on white.
            let text = shown.unwrap_or(&paper)[i][j].as_str();
            let level = match (compact, i == j) {
                (true, true) if view != View::Correlation => 0.0,
                (true, _) => text.parse::<f64>().unwrap_or(0.0),
                _ if reads_zero(text) => 0.0,
                _ => t[(i, j)],
            };
            let fill = palette.heat(level);
            root.draw(&Rectangle::new([(x0, y0), (x0 + cell - 1, y0 + cell - 1)], fill.filled()))?;
            if compact && i == j && view != View::Correlation {
                let edge = look.stroke(palette.axis, 1.0);
                root.draw(&Rectangle::new(
                    [(x0 + px(1.0), y0 + px(1.0)), (x0 + cell - px(2.0), y0 + cell - px(2.0))],
                    edge,
                ))?;
            }
            if shown.is_some() {
                let ink = palette.text_on(fill);
                let font = value_font.clone().color(&ink).pos(centre);
                root.draw(&Text::new(minus(text), (x0 + cell / 2, y0 + cell / 2), font))?;
            }
        }
    }

    // The colour scale, under the grid or beside it.
    let (low, mid, high) = scale_labels(view, compact);
    let span = N as i32 * cell;
    let bar = px(9.0);
    let steps = 60;
    let at = |h: HPos, v: VPos| small.clone().pos(Pos::new(h, v));
    if beside {
        let (lx, ly) = (left + span + px(8.0), top);
        for s in 0..steps {
            let v = 1.0 - 2.0 * (s as f64 + 0.5) / steps as f64;
            let (y0, y1) = (ly + span * s / steps, ly + span * (s + 1) / steps);
            root.draw(&Rectangle::new([(lx, y0), (lx + bar, y1)], palette.heat(v).filled()))?;
        }
        let x = lx + bar + px(4.0);
        root.draw(&Text::new(high, (x, ly), at(HPos::Left, VPos::Top)))?;
        root.draw(&Text::new(mid, (x, ly + span / 2), at(HPos::Left, VPos::Center)))?;
        root.draw(&Text::new(low, (x, ly + span), at(HPos::Left, VPos::Bottom)))?;
        for (n, line) in note.iter().enumerate() {
            root.draw(&Text::new(
                line.clone(),
                (x, ly + (n as i32 + 1) * legend_line + px(4.0)),
                at(HPos::Left, VPos::Top),
            ))?;
        }
    } else {
        let (lx, ly) = (left, grid_bottom + symbols_row + px(5.0));
        for s in 0..steps {
            let v = -1.0 + 2.0 * (s as f64 + 0.5) / steps as f64;
            let (x0, x1) = (lx + span * s / steps, lx + span * (s + 1) / steps);
            root.draw(&Rectangle::new([(x0, ly), (x1, ly + bar)], palette.heat(v).filled()))?;
        }
        let below = ly + bar + px(2.0);
        root.draw(&Text::new(low, (lx, below), at(HPos::Left, VPos::Top)))?;
        root.draw(&Text::new(mid, (lx + span / 2, below), at(HPos::Center, VPos::Top)))?;
        root.draw(&Text::new(high, (lx + span, below), at(HPos::Right, VPos::Top)))?;
        for (n, line) in note.iter().enumerate() {
            // Centred under the scale, as far as the canvas allows.
            let half = text_w(line)? / 2;
            let x = (lx + span / 2).min(w - px(4.0) - half).max(px(4.0) + half);
            root.draw(&Text::new(
                line.clone(),
                (x, below + (n as i32 + 1) * legend_line),
                at(HPos::Center, VPos::Top),
            ))?;
        }
    }
    root.present()
}

/// The colour scale's labels: its low end, its middle and its high end.
fn scale_labels(view: View, compact: bool) -> (String, String, String) {
    if compact || view == View::Correlation {
        (minus("-1"), "0".to_string(), "+1".to_string())
    } else {
        (minus("-max"), "0".to_string(), "+max".to_string())
    }
}

/// What the colour scale's note says: its signed log, where it has one.
fn note(view: View, compact: bool) -> String {
    if compact || view == View::Correlation {
        String::new()
    } else {
        format!("signed log, {DECADES} decades")
    }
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
    fn compact_texts_are_sigma_and_rho_in_four_characters() {
        let mut P = Covariance::zeros();
        P[(1, 1)] = 0.0203;
        P[(2, 2)] = 0.0203;
        P[(1, 2)] = -0.0102;
        P[(2, 1)] = -0.0102;
        P[(0, 0)] = 1e-4;
        P[(4, 4)] = 6.4e-5;
        P[(5, 5)] = 6.4e-5;
        P[(4, 5)] = -6.3e-5;
        P[(0, 4)] = -1e-13;
        let prior = State::from_fn(|i, _| [1.0, 0.1425, 0.1425, 0.1425, 0.008, 0.008][i]);
        let (k, paper, compact) = texts(&P, &P, &prior, View::Raw);
        assert_eq!(k, 0);
        assert_eq!((paper[1][1].as_str(), paper[1][2].as_str(), paper[0][0].as_str()), ("0.0203", "-0.0102", "0.0001"));
        // Rounding to zero prints 0, without a sign.
        assert_eq!((paper[0][4].as_str(), paper[4][0].as_str(), paper[3][3].as_str()), ("0", "0", "0"));
        // σ in N, ° and mm; ρ between the angles −½, between y and z −0.98.
        assert_eq!(compact[0][0], ".010");
        assert_eq!(compact[1][1], "8.16");
        assert_eq!((compact[1][2].as_str(), compact[4][5].as_str(), compact[4][4].as_str()), ("-.50", "-.98", "8.00"));
        assert_eq!((compact[0][4].as_str(), compact[3][3].as_str(), compact[3][1].as_str()), ("0", "0", "0"));
        assert!(compact.iter().flatten().all(|s| s.chars().count() <= 4), "{compact:?}");
        let (_, _, relative) = texts(&P, &P, &prior, View::Relative);
        assert_eq!((relative[4][4].as_str(), relative[0][0].as_str()), ("1.00", ".010"));
        assert_eq!(
            (compact_rho(-0.9996), compact_rho(0.999), compact_rho(-0.004)),
            ("-1".into(), "1".into(), "0".into())
        );
        assert_eq!(
            (compact_sigma(123.4), compact_sigma(14.14), compact_sigma(0.0094), compact_sigma(0.0004)),
            ("123".into(), "14.1".into(), ".009".into(), "4e-4".into())
        );
        assert!(reads_zero("0.0000") && reads_zero("-0.00") && !reads_zero("0.0001"));
    }
}
