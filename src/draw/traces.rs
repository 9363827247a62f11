//! The estimate traces, as the paper's Figs. 5–12 plot them: one panel per
//! state against the sample number across all contacts so far, with the
//! estimate, its ±2σ band, the truth dashed, and a separator at each contact
//! labelled with its move (and its figure number in the paper, when a
//! preset plays the paper's sequence). Or one contact alone, its samples
//! from 1 on their own axes under its caption, as each of the paper's
//! figures shows one contact. The panels stand in one, two or three columns
//! as the canvas is shaped, and each series is thinned to the panel's pixel
//! columns, so a long run draws as fast as a short one.

use super::{minus, text_width, wrap, Look};
use crate::filter::estimate::standard_deviations;
use crate::model::moves::ContactChange;
use crate::model::state::{State, N, SYMBOLS};
use crate::model::state::{DISPLAY_UNITS as UNITS, TO_DISPLAY as DISPLAY};
use crate::run::session::{Session, Trace};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// What the traces show: the whole run, or one contact on its own axes;
/// and the paper's figure numbers, where a preset plays the paper's
/// sequence: contacts `1..=numbered` are Figs. `first`, `first + 1`, ….
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figures {
    /// The contact drawn alone (1-based); `None` for the whole run.
    pub contact: Option<usize>,
    /// The number of the paper's figure of the first contact.
    pub first: usize,
    /// How many contacts carry a figure number.
    pub numbered: usize,
}

const ORDINALS: [&str; 10] =
    ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth"];

impl Figures {
    /// The paper's figure of contact `index` (1-based), if it has one.
    pub fn number(&self, index: usize) -> Option<usize> {
        (1..=self.numbered).contains(&index).then(|| self.first + index - 1)
    }

    /// A contact's caption: "Fig. 7: third contact, after the Tilt +26°",
    /// or "Contact 12, after the Turn 180°" where the paper has no figure.
    pub fn caption(&self, index: usize, change: Option<&ContactChange>) -> String {
        let after = change.map_or(String::new(), |c| format!(", after the {}", minus(c.label())));
        match (self.number(index), ORDINALS.get(index - 1)) {
            (Some(n), Some(nth)) => format!("Fig. {n}: {nth} contact{after}"),
            _ => format!("Contact {index}{after}"),
        }
    }
}

/// One contact's stretch of the traces.
struct Stretch<'a> {
    start: usize,
    /// Samples the contact will have when done.
    len: usize,
    /// The move's label, then shorter ones; none for the first contact.
    labels: Vec<String>,
    truth: Option<State>,
    prior_x: State,
    prior_sd: State,
    trace: &'a Trace,
}

/// A contact's move labels, longest first: "Turn 180° + Reverse sliding",
/// "Turn+Rev.", "#5"; with its figure number first, "Fig. 6: Turn 180°",
/// "Fig. 6", "6", when it has one.
fn labels(number: usize, change: Option<&ContactChange>, figure: Option<usize>) -> Vec<String> {
    let moved = change.map_or_else(Vec::new, |c| vec![minus(c.label()), minus(c.short())]);
    match figure {
        Some(n) => moved
            .first()
            .map(|m| format!("Fig. {n}: {m}"))
            .into_iter()
            .chain([format!("Fig. {n}"), n.to_string()])
            .collect(),
        None if moved.is_empty() => moved,
        None => moved.into_iter().chain([format!("#{number}")]).collect(),
    }
}

fn stretches<'a>(session: &'a Session, figures: &Figures) -> Vec<Stretch<'a>> {
    let mut out = Vec::new();
    let mut start = 0;
    for c in session.contacts() {
        let len = c.samples();
        out.push(Stretch {
            start,
            len,
            labels: labels(c.index, c.change.as_ref(), figures.number(c.index)),
            truth: c.truth,
            prior_x: c.prior_x,
            prior_sd: standard_deviations(&c.prior_P),
            trace: &c.trace,
        });
        start += len;
    }
    if let Some(a) = session.active() {
        out.push(Stretch {
            start,
            len: a.samples.len(),
            labels: labels(a.index, a.change.as_ref(), figures.number(a.index)),
            truth: a.truth,
            prior_x: a.prior.x,
            prior_sd: standard_deviations(&a.prior.P),
            trace: &a.trace,
        });
    }
    out
}

/// The value range of panel `i`: estimates and truths, padded, never
/// narrower than eight tolerances.
fn value_range(runs: &[&[Stretch]], i: usize, tolerance: f64) -> (f64, f64) {
    let f = DISPLAY[i];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in runs.iter().copied().flatten() {
        let values = s.truth.iter().chain(std::iter::once(&s.prior_x)).chain(&s.trace.x);
        for x in values {
            lo = lo.min(x[i] * f);
            hi = hi.max(x[i] * f);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(8.0 * tolerance * f);
    let mid = 0.5 * (hi + lo);
    (mid - 0.65 * span, mid + 0.65 * span)
}

/// Rows and columns of the six panels: one column on a tall, narrow
/// canvas (a phone), three on a very wide one (a 4K monitor, a projector).
fn grid(width: u32, height: u32) -> (usize, usize) {
    let aspect = width as f64 / height.max(1) as f64;
    if aspect < 0.75 {
        (6, 1)
    } else if aspect > 2.4 {
        (2, 3)
    } else {
        (3, 2)
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel's chart: samples `0..x_max` across, values `lo..hi` up, room
/// above for a line of text (the title), below for the sample axis when
/// `axis` (the bottom row's panels: all share it), and `right` device px on
/// the right (for half the last sample's label).
fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    look: &Look,
    x_max: f64,
    (lo, hi): (f64, f64),
    axis: bool,
    right: i32,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    ChartBuilder::on(area)
        .margin_top(look.px(5.0) + look.tx(17.0))
        .margin_right(right)
        .margin_left(look.px(4.0))
        .margin_bottom(look.px(if axis { 2.0 } else { 4.0 }))
        .x_label_area_size(if axis { axis_height(look) } else { 0 })
        .y_label_area_size(look.tx(52.0))
        .build_cartesian_2d(0.0..x_max, lo..hi)
}

/// The height of the sample axis under the bottom row.
fn axis_height(look: &Look) -> i32 {
    look.tx(20.0)
}

/// The panels, `rows` × `cols` in reading order, the bottom row taller by
/// the sample axis so that every plot has the same height.
fn panels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (rows, cols): (usize, usize),
    look: &Look,
) -> Vec<DrawingArea<DB, Shift>> {
    let (w, h) = area.dim_in_pixel();
    let row = (h as f64 - axis_height(look) as f64).max(0.0) / rows as f64;
    let xs: Vec<i32> = (1..cols).map(|c| (w as usize * c / cols) as i32).collect();
    let ys: Vec<i32> = (1..rows).map(|r| (row * r as f64).round() as i32).collect();
    area.split_by_breakpoints(xs, ys)
}

/// A move label placed over its contact's stretch.
struct Label {
    text: String,
    /// Left edge, in device px.
    x0: i32,
}

/// The move labels of one top-row panel, left to right, on a line of their
/// own over the panel's title. Each is the longest of its texts that fits
/// its stretch and clears its left neighbour, centred over the stretch;
/// the shortest (the figure's or the contact's number) where none fits the
/// stretch; left out if even that would touch its neighbour. `x` maps a
/// sample to device px; labels lie within `start..right`.
fn place_labels<E>(
    stretches: &[Stretch],
    x: impl Fn(f64) -> i32,
    start: i32,
    right: i32,
    gap: i32,
    mut width: impl FnMut(&str) -> Result<i32, E>,
) -> Result<Vec<Label>, E> {
    let mut end = start - gap;
    let mut out = Vec::new();
    for s in stretches.iter().filter(|s| !s.labels.is_empty()) {
        let (a, b) = (x(s.start as f64), x((s.start + s.len) as f64));
        let room = b - a - gap;
        let last = s.labels.len() - 1;
        for (k, text) in s.labels.iter().enumerate() {
            let w = width(text)?;
            let x1 = ((a + b + w) / 2).min(right).max(start + w);
            let x0 = x1 - w;
            if (w <= room || k == last) && x0 >= end + gap {
                end = x1;
                out.push(Label { text: text.clone(), x0 });
                break;
            }
        }
    }
    Ok(out)
}

/// One stretch's estimate, and the upper and lower edges of its band, with
/// at most two points per pixel column: a column holding more keeps the
/// estimate's lowest and highest points (in their order) and the band's
/// outermost. `points` are (sample, band low, estimate, band high).
fn thin(points: impl Iterator<Item = [f64; 4]>, column: impl Fn(f64) -> i32) -> [Vec<(f64, f64)>; 3] {
    let mut out: [Vec<(f64, f64)>; 3] = Default::default();
    let mut flush = |group: &mut Vec<[f64; 4]>| {
        let [line, upper, lower] = &mut out;
        if group.len() <= 2 {
            for &[x, lo, mid, hi] in group.iter() {
                line.push((x, mid));
                upper.push((x, hi));
                lower.push((x, lo));
            }
        } else {
            let extreme = |k: usize, pick: fn(f64, f64) -> bool| {
                (1..group.len()).fold(0, |best, j| if pick(group[j][k], group[best][k]) { j } else { best })
            };
            let (low, high) = (extreme(2, |a, b| a < b), extreme(2, |a, b| a > b));
            line.push((group[low.min(high)][0], group[low.min(high)][2]));
            if low != high {
                line.push((group[low.max(high)][0], group[low.max(high)][2]));
            }
            let top = group[extreme(3, |a, b| a > b)];
            upper.push((top[0], top[3]));
            let bottom = group[extreme(1, |a, b| a < b)];
            lower.push((bottom[0], bottom[1]));
        }
        group.clear();
    };
    let mut group = Vec::new();
    let mut current = None;
    for p in points {
        let c = column(p[0]);
        if current != Some(c) {
            flush(&mut group);
            current = Some(c);
        }
        group.push(p);
    }
    flush(&mut group);
    out
}

/// The dashes of the filters raced against the run's own (whose line is
/// solid, with its band): (dash, gap) in CSS px, each apart from the others
/// and from the truth's (7, 5) at any scale, and each with its own colour.
pub const DASHES: [(f64, f64); 3] = [(16.0, 6.0), (3.0, 3.0), (9.0, 3.0)];

/// The dash and colour of the `k`-th filter raced (from 0).
pub fn race_style(k: usize, palette: &super::Palette) -> ((f64, f64), RGBColor) {
    let colours = [palette.eigen, palette.scripted, palette.ink];
    (DASHES[k % DASHES.len()], colours[k % colours.len()])
}

/// The stretches drawn: all of them, or contact `figures.contact` alone
/// from sample 0 (the prior) on.
fn shown<'a>(session: &'a Session, figures: &Figures) -> Vec<Stretch<'a>> {
    let mut all = stretches(session, figures);
    match figures.contact.filter(|&k| (1..=all.len()).contains(&k)) {
        Some(k) => {
            let mut alone = all.swap_remove(k - 1);
            alone.start = 0;
            alone.labels.clear();
            vec![alone]
        }
        None => all,
    }
}

/// The traces of `session`, with the estimates of the filters of `race`
/// (the same contacts and samples; `None`, one that stopped) overlaid in
/// the styles of [`race_style`].
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    session: &Session,
    race: &[Option<&Session>],
    look: &Look,
    figures: &Figures,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let palette = look.palette();
    root.fill(&palette.paper)?;
    let stretches = shown(session, figures);
    // A filter that stopped keeps its place (and so the others their styles).
    let racers: Vec<Vec<Stretch>> = race.iter().map(|s| s.map_or_else(Vec::new, |s| shown(s, figures))).collect();
    // One contact alone: under its caption.
    let caption = figures
        .contact
        .filter(|&k| (1..=session.changes().count()).contains(&k))
        .map(|k| figures.caption(k, session.changes().nth(k - 1).and_then(|(change, _)| change)));
    let total: usize = stretches.iter().map(|s| s.len).sum();
    let per_contact = stretches.first().map_or(200, |s| s.len.max(1));
    let x_max = if caption.is_some() { total.max(1) } else { total.max(4 * per_contact) } as f64;
    let px = |v: f64| look.px(v);
    let label_font = look.font(13.0, palette.ink);
    let title_font = look.bold(17.0, palette.ink);
    let move_font = look.font(13.0, palette.muted);
    let (w, h) = root.dim_in_pixel();
    let (rows, cols) = grid(w, h);
    let titles: Vec<String> = (0..N).map(|i| format!("{} ({})", SYMBOLS[i], UNITS[i])).collect();
    let title_x = |area: &DrawingArea<DB, Shift>| area.get_base_pixel().0 + px(12.0);

    // The move labels of the top row's panels, placed on their sample axes
    // (a line of text above the panels, if the labels need it, moves these
    // panels down but not across).
    let mut widths: Vec<(String, i32)> = Vec::new();
    let mut width = |text: &str, font: &TextStyle| -> Result<i32, DrawingAreaErrorKind<DB::ErrorType>> {
        // A contact number is measured by its count of digits: "#17" as "#00".
        let key = match text.strip_prefix('#') {
            Some(digits) => format!("#{}", "0".repeat(digits.len())),
            None => text.to_string(),
        };
        if let Some((_, w)) = widths.iter().find(|(k, _)| *k == key) {
            return Ok(*w);
        }
        let w = text_width(root, &key, font)?;
        widths.push((key, w));
        Ok(w)
    };
    // The last sample's label is centred on the axis's end: room for its half.
    let right = px(10.0).max(width(&format!("{x_max:.0}"), &label_font)? / 2 + px(3.0));
    let mut labels = Vec::new();
    for area in panels(root, (rows, cols), look).iter().take(cols) {
        let chart = chart(area, look, x_max, (0.0, 1.0), rows == 1, right)?;
        let edge = area.get_base_pixel().0 + area.dim_in_pixel().0 as i32 - px(4.0);
        let x = |v: f64| chart.backend_coord(&(v, 0.0)).0;
        labels.push(place_labels(&stretches, x, area.get_base_pixel().0 + px(4.0), edge, px(6.0), |t| {
            width(t, &move_font)
        })?);
    }
    // The labels' line over the titles, kept whether or not a contact has
    // a label yet, so that the panels do not move when the first one does.
    let raise = px(6.0) + look.tx(17.0);
    // The caption on as many lines as the width needs.
    let caption_line = look.tx(19.0) + px(4.0);
    let caption_lines = match &caption {
        Some(text) => wrap(root, text, &title_font, w as i32 - px(20.0))?,
        None => Vec::new(),
    };
    let above = if caption.is_some() { caption_lines.len() as i32 * caption_line } else { look.tx(13.0) + px(2.0) };
    for (n, line) in caption_lines.into_iter().enumerate() {
        root.draw(&Text::new(line, (px(12.0), px(3.0) + n as i32 * caption_line), title_font.clone()))?;
    }

    let panels = panels(&root.split_vertically(above).1, (rows, cols), look);
    for (i, area) in panels.iter().enumerate().take(N) {
        let f = DISPLAY[i];
        let every: Vec<&[Stretch]> = std::iter::once(&stretches).chain(&racers).map(Vec::as_slice).collect();
        let (lo, hi) = value_range(&every, i, session.tolerance()[i]);
        let clamp = |v: f64| v.clamp(lo, hi);
        let mut chart = chart(area, look, x_max, (lo, hi), i / cols == rows - 1, right)?;
        // As many ticks as fit the panel without their labels touching (a
        // short panel, a projector window's, has room for one value only).
        let (plot_w, plot_h) =
            (chart.plotting_area().dim_in_pixel().0 as f64, chart.plotting_area().dim_in_pixel().1 as f64);
        let tick = look.text_px(13.0);
        let ticks = |room: f64, each: f64| ((room / each) as usize).clamp(2, 5);
        let one = plot_h < 2.0 * 1.9 * tick;
        let label = |v: f64| minus(format!("{v:.prec$}", prec = decimals(hi - lo)));
        chart
            .configure_mesh()
            .x_labels(ticks(plot_w, 3.6 * tick))
            .y_labels(if one { 0 } else { ticks(plot_h, 1.9 * tick) })
            .disable_x_mesh()
            .max_light_lines(0)
            .bold_line_style(look.stroke(palette.grid, 1.0))
            .axis_style(look.stroke(palette.axis, 1.0))
            .label_style(label_font.clone())
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| label(*v))
            .draw()?;
        if one {
            // Room for one value only: the roundest in the panel's range, with its grid line.
            let v = roundest(lo, hi);
            chart.draw_series(std::iter::once(PathElement::new(
                [(0.0, v), (x_max, v)],
                look.stroke(palette.grid, 1.0),
            )))?;
            let (x, y) = chart.backend_coord(&(0.0, v));
            root.draw(&Text::new(
                label(v),
                (x - px(8.0), y),
                label_font.clone().pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }

        for s in &stretches {
            let at = |k: usize| (s.start + k) as f64;
            let points = std::iter::once((s.prior_x, s.prior_sd))
                .chain(s.trace.x.iter().copied().zip(s.trace.sd.iter().copied()))
                .enumerate()
                .map(|(k, (x, sd))| {
                    [at(k), clamp((x[i] - 2.0 * sd[i]) * f), clamp(x[i] * f), clamp((x[i] + 2.0 * sd[i]) * f)]
                });
            let [line, upper, lower] = thin(points, |v| chart.backend_coord(&(v, lo)).0);
            let band: Vec<(f64, f64)> = upper.into_iter().chain(lower.into_iter().rev()).collect();
            chart.draw_series(std::iter::once(Polygon::new(band, palette.estimate.mix(palette.band).filled())))?;
            chart.draw_series(LineSeries::new(line, look.stroke(palette.estimate, 2.0)))?;
            if let Some(t) = s.truth {
                chart.draw_series(DashedLineSeries::new(
                    [(at(0), clamp(t[i] * f)), (at(s.len), clamp(t[i] * f))],
                    px(7.0),
                    px(5.0),
                    look.stroke(palette.truth, 2.0),
                ))?;
            }
            if s.start > 0 {
                chart.draw_series(std::iter::once(PathElement::new(
                    [(at(0), lo), (at(0), hi)],
                    look.stroke(palette.separator, 1.0),
                )))?;
            }
        }
        for (k, run) in racers.iter().enumerate() {
            let ((dash, gap), colour) = race_style(k, palette);
            for s in run {
                let points = std::iter::once(s.prior_x).chain(s.trace.x.iter().copied()).enumerate().map(|(j, x)| {
                    let v = clamp(x[i] * f);
                    [(s.start + j) as f64, v, v, v]
                });
                let [line, _, _] = thin(points, |v| chart.backend_coord(&(v, lo)).0);
                let style = look.stroke(colour, 2.5);
                chart.draw_series(DashedLineSeries::new(line, px(dash), px(gap), style))?;
            }
        }
        let y = chart.backend_coord(&(0.0, hi)).1;
        let bottom = Pos::new(HPos::Left, VPos::Bottom);
        root.draw(&Text::new(titles[i].clone(), (title_x(area), y - px(4.0)), title_font.clone().pos(bottom)))?;
        for l in labels.get(i).into_iter().flatten() {
            let at = (l.x0, y - raise);
            root.draw(&Text::new(l.text.clone(), at, move_font.clone().pos(bottom)))?;
        }
    }
    root.present()
}

/// The value in `lo..=hi` that is a multiple of the largest step 1, 2 or 5
/// × 10ᵏ that has one there.
fn roundest(lo: f64, hi: f64) -> f64 {
    let span = (hi - lo).abs().max(f64::MIN_POSITIVE);
    let mut decade = 10f64.powf(span.log10().ceil() + 1.0);
    while decade > span / 1e3 {
        for step in [decade, decade / 2.0, decade / 5.0] {
            let v = (lo / step).ceil() * step;
            if v <= hi {
                return v + 0.0; // not −0
            }
        }
        decade /= 10.0;
    }
    (lo + hi) / 2.0
}

/// Decimals for tick labels over a span.
fn decimals(span: f64) -> usize {
    match span {
        s if s >= 20.0 => 0,
        s if s >= 2.0 => 1,
        s if s >= 0.2 => 2,
        _ => 3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_one_value_of_a_short_axis_is_the_roundest_in_its_range() {
        assert_eq!(roundest(1.2, 4.8), 2.0);
        assert_eq!(roundest(2.9, 6.1), 5.0);
        assert_eq!(roundest(-3.0, 0.5), 0.0);
        assert_eq!(roundest(36.2, 39.9), 38.0);
        assert_eq!(roundest(4.98, 5.004), 5.0);
        assert_eq!(roundest(7.0, 7.0), 7.0);
    }

    #[test]
    fn the_panel_grid_follows_the_canvas_shape() {
        assert_eq!(grid(390, 1400), (6, 1));
        assert_eq!(grid(900, 600), (3, 2));
        assert_eq!(grid(3840, 1000), (2, 3));
    }

    #[test]
    fn thinning_keeps_sparse_points_and_the_extremes_of_dense_columns() {
        let sparse: Vec<[f64; 4]> = (0..10).map(|k| [k as f64, -1.0, k as f64, 1.0]).collect();
        let [line, upper, lower] = thin(sparse.iter().copied(), |x| (x / 2.0) as i32);
        assert_eq!(line.len(), 10);
        assert_eq!((upper.len(), lower.len()), (10, 10));
        // Four samples in one column: the estimate's low and high, the band's outer edges.
        let dense = [[0.0, -1.0, 3.0, 1.0], [1.0, -5.0, -2.0, 2.0], [2.0, -1.0, 7.0, 9.0], [3.0, -1.0, 0.0, 1.0]];
        let [line, upper, lower] = thin(dense.iter().copied(), |_| 0);
        assert_eq!(line, vec![(1.0, -2.0), (2.0, 7.0)]);
        assert_eq!((upper, lower), (vec![(2.0, 9.0)], vec![(1.0, -5.0)]));
    }
}
