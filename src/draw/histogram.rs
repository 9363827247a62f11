//! A Monte Carlo batch as a histogram: for each strategy, the share of runs
//! that needed k contacts to determine every state, and the share never
//! identified within the contact limit.

use super::{ESTIMATE, FONT, GRID, INK, MUTED, TRUTH};
use crate::montecarlo::MonteCarloResult;
use crate::strategy::StrategyKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One colour per strategy (Okabe–Ito).
pub fn colour(kind: StrategyKind) -> RGBColor {
    match kind {
        StrategyKind::Random => TRUTH,
        StrategyKind::Greedy => ESTIMATE,
        StrategyKind::Eigen => RGBColor(0, 158, 115),
        StrategyKind::Scripted => RGBColor(204, 121, 167),
    }
}

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    result: &MonteCarloResult,
    scale: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let px = |v: f64| (v * scale).round() as i32;
    let groups = result.max_contacts + 1; // 1..=max, then "not identified"
    let share = |s: &crate::montecarlo::StrategyStats, g: usize| {
        let count =
            if g < result.max_contacts { s.histogram.get(g + 1).copied().unwrap_or(0) } else { s.runs - s.identified };
        100.0 * count as f64 / s.runs.max(1) as f64
    };
    let top = result.strategies.iter().flat_map(|s| (0..groups).map(move |g| share(s, g))).fold(10.0f64, f64::max);
    let label_font = (FONT, 13.0 * scale).into_font().color(&INK);
    let mut chart = ChartBuilder::on(root)
        .margin(px(8.0))
        .margin_top(px(26.0))
        .x_label_area_size(px(22.0))
        .y_label_area_size(px(40.0))
        .build_cartesian_2d(0.0..groups as f64, 0.0..top * 1.08)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .max_light_lines(0)
        .bold_line_style(GRID)
        .axis_style(MUTED)
        .label_style(label_font.clone())
        .x_labels(0)
        .y_label_formatter(&|v| format!("{v:.0}%"))
        .draw()?;
    // One label under each group's middle: its number of contacts, or "none".
    let under = label_font.clone().pos(Pos::new(HPos::Center, VPos::Top));
    for g in 0..groups {
        let text = if g + 1 < groups { (g + 1).to_string() } else { "none".to_string() };
        let (x, y) = chart.backend_coord(&(g as f64 + 0.5, 0.0));
        root.draw(&Text::new(text, (x, y + px(4.0)), under.clone()))?;
    }
    let n = result.strategies.len().max(1) as f64;
    let width = 0.8 / n;
    for (k, s) in result.strategies.iter().enumerate() {
        let c = colour(s.strategy);
        chart.draw_series((0..groups).map(|g| {
            let x0 = g as f64 + 0.1 + k as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width * 0.92, share(s, g))], c.filled())
        }))?;
    }
    let title = (FONT, 15.0 * scale).into_font().style(FontStyle::Bold).color(&INK);
    root.draw(&Text::new("Contacts until every state was determined (share of runs)", (px(8.0), px(4.0)), title))?;
    let (w, _) = root.dim_in_pixel();
    let mut x = w as i32 - px(8.0);
    for s in result.strategies.iter().rev() {
        let name = s.strategy.name();
        let text_w = px(8.0 * name.len() as f64 + 20.0);
        x -= text_w;
        root.draw(&Rectangle::new([(x, px(30.0)), (x + px(12.0), px(42.0))], colour(s.strategy).filled()))?;
        root.draw(&Text::new(
            name,
            (x + px(16.0), px(36.0)),
            label_font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    root.present()
}
