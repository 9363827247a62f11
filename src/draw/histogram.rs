//! A Monte Carlo batch as a histogram: for each strategy, the share of runs
//! that needed k contacts to determine every state, and the share never
//! identified within the contact limit.

use super::{text_width, wrap, Look, Palette};
use crate::error::Error;
use crate::filter::estimator::FilterKind;
use crate::run::montecarlo::MonteCarloResult;
use crate::run::plain::Plain;
use crate::run::strategy::StrategyKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Deserialize;

/// One colour per strategy (Okabe–Ito).
pub fn colour(palette: &Palette, kind: StrategyKind) -> RGBColor {
    match kind {
        StrategyKind::Random => palette.truth,
        StrategyKind::Greedy => palette.estimate,
        StrategyKind::Eigen => palette.eigen,
        StrategyKind::Scripted => palette.scripted,
    }
}

/// Every how many groups to label: the first of 1, 2, 5, 10, 20, 50, …
/// groups that holds `needed` groups (a label's width and a gap); `groups`
/// or more when none does.
fn step(needed: f64, groups: usize) -> usize {
    let mut decade = 1;
    while decade < groups {
        if let Some(k) = [1, 2, 5].into_iter().find(|&k| (k * decade) as f64 >= needed) {
            return k * decade;
        }
        decade *= 10;
    }
    decade
}

/// What the histogram reads of a [`MonteCarloResult`], and all that the
/// page hands back for it (the rest of the result is not read).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Bars {
    /// The most contacts a run could take (the histogram's width).
    pub max_contacts: usize,
    /// One row of bars per strategy and filter.
    pub strategies: Vec<BarRow>,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Deserialize)]
/// The bars of one strategy and filter.
pub struct BarRow {
    /// The strategy.
    pub strategy: StrategyKind,
    #[serde(default)]
    /// The filter.
    pub filter: FilterKind,
    /// Runs made.
    pub runs: usize,
    /// Runs identified.
    pub identified: usize,
    /// Runs identified after k contacts, at index k − 1.
    pub histogram: Vec<usize>,
}

impl Bars {
    /// Read from a plain value as the derived `Deserialize` reads it (the
    /// same bars, or the same error), in walks compiled once.
    pub fn from_plain(value: Plain) -> Result<Bars, Error> {
        let (mut max_contacts, mut strategies) = (0, Vec::new());
        value.read_known_fields(&["max_contacts", "strategies"], &[0, 1], &mut |i, v| {
            match i {
                0 => max_contacts = v.read()?,
                _ => strategies = v.list_with(BarRow::from_plain)?,
            }
            Ok(())
        })?;
        Ok(Bars { max_contacts, strategies })
    }
}

impl BarRow {
    fn from_plain(value: Plain) -> Result<BarRow, Error> {
        let mut row = BarRow {
            strategy: StrategyKind::Random,
            filter: FilterKind::default(),
            runs: 0,
            identified: 0,
            histogram: Vec::new(),
        };
        let names = &["strategy", "filter", "runs", "identified", "histogram"];
        value.read_known_fields(names, &[0, 2, 3, 4], &mut |i, v| {
            let r = &mut row;
            match i {
                0 => r.strategy = v.read()?,
                1 => r.filter = v.read()?,
                2 => r.runs = v.read()?,
                3 => r.identified = v.read()?,
                _ => r.histogram = v.read()?,
            }
            Ok(())
        })?;
        Ok(row)
    }
}

impl From<&MonteCarloResult> for Bars {
    fn from(r: &MonteCarloResult) -> Bars {
        let strategies = r
            .strategies
            .iter()
            .map(|s| BarRow {
                strategy: s.strategy,
                filter: s.filter,
                runs: s.runs,
                identified: s.identified,
                histogram: s.histogram.clone(),
            })
            .collect();
        Bars { max_contacts: r.max_contacts, strategies }
    }
}

/// The items, each once, in the order they first come.
fn distinct<T: PartialEq>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut out = Vec::new();
    for item in items {
        if !out.contains(&item) {
            out.push(item);
        }
    }
    out
}

/// Draw the histogram of contacts needed on `area`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    result: &Bars,
    look: &Look,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let palette = look.palette();
    root.fill(&palette.paper)?;
    let (w, _) = root.dim_in_pixel();
    let w = w as i32;
    let px = |v: f64| look.px(v);
    let groups = result.max_contacts + 1; // 1..=max, then "not identified"

    // The filters in their order; a strategy's rows with later filters lighter.
    let filters = distinct(result.strategies.iter().map(|s| s.filter));
    let shade = |c: RGBColor, filter: FilterKind| {
        let f = filters.iter().position(|&x| x == filter).unwrap_or(0) as f64;
        let t = 0.7 * f / (filters.len() - 1).max(1) as f64;
        let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * t).round() as u8;
        RGBColor(mix(c.0, palette.paper.0), mix(c.1, palette.paper.1), mix(c.2, palette.paper.2))
    };
    let colour_of = |k: usize| {
        let s = &result.strategies[k];
        shade(colour(palette, s.strategy), s.filter)
    };
    let share = |s: &BarRow, g: usize| {
        let count =
            if g < result.max_contacts { s.histogram.get(g + 1).copied().unwrap_or(0) } else { s.runs - s.identified };
        100.0 * count as f64 / s.runs.max(1) as f64
    };
    let top = result.strategies.iter().flat_map(|s| (0..groups).map(move |g| share(s, g))).fold(10.0f64, f64::max);
    let label_font = look.font(13.0, palette.ink);
    let text_w = |s: &str| text_width(root, s, &label_font);

    // The title, then the legend in rows from the right, above the chart.
    let title_font = look.bold(15.0, palette.ink);
    let title = wrap(root, "Contacts until every state was determined (share of runs)", &title_font, w - px(16.0))?;
    let title_line = look.tx(15.0) + px(3.0);
    for (n, line) in title.iter().enumerate() {
        root.draw(&Text::new(line.clone(), (px(8.0), px(4.0) + n as i32 * title_line), title_font.clone()))?;
    }
    // The legend, left to right in rows: one chip a row of bars; comparing
    // filters, one a strategy in its colour and one a filter in its shade.
    let entries: Vec<(String, RGBColor)> = if filters.len() > 1 {
        let strategies = distinct(result.strategies.iter().map(|s| s.strategy));
        let kinds = strategies.iter().map(|&k| (k.name().to_string(), colour(palette, k)));
        kinds.chain(filters.iter().map(|&f| (f.label().to_string(), shade(palette.muted, f)))).collect()
    } else {
        result.strategies.iter().enumerate().map(|(k, s)| (s.strategy.name().to_string(), colour_of(k))).collect()
    };
    let chip = look.tx(12.0);
    let legend_line = look.tx(13.0) + px(6.0);
    let mut y = px(8.0) + title.len() as i32 * title_line;
    let mut x = px(8.0);
    for (name, c) in entries {
        let entry = chip + px(4.0) + text_w(&name)? + px(12.0);
        if x + entry > w - px(8.0) + px(12.0) && x > px(8.0) {
            (x, y) = (px(8.0), y + legend_line);
        }
        let middle = y + legend_line / 2;
        root.draw(&Rectangle::new([(x, middle - chip / 2), (x + chip, middle + chip / 2)], c.filled()))?;
        let style = label_font.clone().pos(Pos::new(HPos::Left, VPos::Center));
        root.draw(&Text::new(name, (x + chip + px(4.0), middle), style))?;
        x += entry;
    }

    let mut chart = ChartBuilder::on(root)
        .margin(px(8.0))
        .margin_top(y + legend_line + px(4.0))
        .x_label_area_size(look.tx(13.0) + px(9.0))
        .y_label_area_size(look.tx(40.0))
        .build_cartesian_2d(0.0..groups as f64, 0.0..top * 1.08)?;
    // As many values up the side as fit without touching.
    let values = ((chart.plotting_area().dim_in_pixel().1 as f64 / (1.9 * look.text_px(13.0))) as usize).clamp(1, 6);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .max_light_lines(0)
        .bold_line_style(look.stroke(palette.grid, 1.0))
        .axis_style(look.stroke(palette.axis, 1.0))
        .label_style(label_font.clone())
        .x_labels(0)
        .y_labels(values)
        .y_label_formatter(&|v| format!("{v:.0}%"))
        .draw()?;

    // Under each group's middle, its number of contacts (every few groups
    // when they are narrow, and none too close to "none"), and "none" under
    // the last.
    let under = label_font.clone().pos(Pos::new(HPos::Center, VPos::Top));
    let middle = |g: usize| chart.backend_coord(&(g as f64 + 0.5, 0.0));
    let gap = px(6.0);
    let group_w = chart.plotting_area().dim_in_pixel().0 as f64 / groups as f64;
    let widest = text_w(&result.max_contacts.to_string())?;
    let every = step((widest + gap) as f64 / group_w, groups);
    let (none_x, none_y) = middle(groups - 1);
    let none_w = text_w("none")?;
    // Under its bar, or as near as the canvas allows.
    let none_left = none_x.min(w - px(2.0) - none_w / 2) - none_w / 2;
    let from_left = label_font.clone().pos(Pos::new(HPos::Left, VPos::Top));
    root.draw(&Text::new("none", (none_left, none_y + px(4.0)), from_left))?;
    for n in (every..groups).step_by(every) {
        let (x, y) = middle(n - 1);
        let text = n.to_string();
        if x + text_w(&text)? / 2 + gap <= none_left {
            root.draw(&Text::new(text, (x, y + px(4.0)), under.clone()))?;
        }
    }

    let n = result.strategies.len().max(1) as f64;
    let width = 0.8 / n;
    for (k, s) in result.strategies.iter().enumerate() {
        let c = colour_of(k);
        chart.draw_series((0..groups).map(|g| {
            let x0 = g as f64 + 0.1 + k as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width * 0.92, share(s, g))], c.filled())
        }))?;
    }
    root.present()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// `Bars::from_plain` reads every value as the derived `Deserialize`
    /// does: the same bars, or the same error.
    #[test]
    fn bars_from_plain_read_as_the_derive_does() {
        let row = r#"{"strategy": "greedy", "runs": 10, "identified": 9, "histogram": [0, 4, 5], "errors": 0}"#;
        for json in [
            format!(r#"{{"max_contacts": 10, "strategies": [{row}], "runs": 10, "fingerprint": "x"}}"#),
            format!(r#"{{"strategies": [{row}], "max_contacts": 3}}"#),
            r#"{"max_contacts": 10, "strategies": []}"#.to_string(),
            r#"{"max_contacts": 10}"#.to_string(),
            r#"{"strategies": []}"#.to_string(),
            r#"{"max_contacts": -1, "strategies": []}"#.to_string(),
            r#"{"max_contacts": 10, "strategies": {}}"#.to_string(),
            r#"{"max_contacts": 10, "strategies": 3}"#.to_string(),
            r#"{"max_contacts": 10, "strategies": [1, 2]}"#.to_string(),
            r#"{"max_contacts": 10, "strategies": [{"strategy": "greedy"}]}"#.to_string(),
            r#"{"max_contacts": 10, "strategies": [{"runs": 1, "identified": 1, "histogram": []}]}"#.to_string(),
            format!(r#"{{"max_contacts": 10, "strategies": [{row}, {{"strategy": "x"}}]}}"#),
            r#"{"max_contacts": 10, "strategies": [{"strategy": "random", "filter": null}]}"#.to_string(),
            r#"{"max_contacts": 10, "strategies": [{"strategy": "random", "filter": "ukf", "runs": 1,
                "identified": 0, "histogram": [1, "a"]}]}"#
                .to_string(),
            r#"[]"#.to_string(),
        ] {
            let plain: Plain = serde_json::from_str(&json).unwrap();
            assert_eq!(Bars::from_plain(plain.clone()), plain.read::<Bars>(), "{json}");
        }
        let twice = Plain::Object(vec![("max_contacts".into(), Plain::Null), ("max_contacts".into(), Plain::Null)]);
        assert_eq!(Bars::from_plain(twice.clone()), twice.read::<Bars>());
    }
}
