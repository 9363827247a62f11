//! The estimate traces, as the paper's Figs. 5–12 plot them: one panel per
//! state against the sample number across all contacts so far, with the
//! estimate, its ±2σ band, the truth dashed, and a separator at each contact
//! labelled with its move.

use super::{minus, ESTIMATE, FONT, GRID, INK, MUTED, TRUTH};
use crate::moves::ContactChange;
use crate::session::{standard_deviations, Session, Trace};
use crate::state::{State, N, SYMBOLS};
use crate::state::{DISPLAY_UNITS as UNITS, TO_DISPLAY as DISPLAY};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One contact's stretch of the traces.
struct Stretch<'a> {
    start: usize,
    /// Samples the contact will have when done.
    len: usize,
    label: Option<String>,
    truth: Option<State>,
    prior_x: State,
    prior_sd: State,
    trace: &'a Trace,
}

fn stretches(session: &Session) -> Vec<Stretch<'_>> {
    let mut out = Vec::new();
    let mut start = 0;
    for c in session.contacts() {
        let len = c.samples();
        out.push(Stretch {
            start,
            len,
            label: c.change.as_ref().map(ContactChange::words),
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
            label: a.change.as_ref().map(ContactChange::words),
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
fn value_range(stretches: &[Stretch], i: usize, tolerance: f64) -> (f64, f64) {
    let f = DISPLAY[i];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in stretches {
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

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    session: &Session,
    scale: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let stretches = stretches(session);
    let total: usize = stretches.iter().map(|s| s.len).sum();
    let per_contact = stretches.first().map_or(200, |s| s.len.max(1));
    let x_max = total.max(4 * per_contact) as f64;
    let px = |v: f64| (v * scale).round() as i32;
    let label_font = (FONT, 13.0 * scale).into_font().color(&INK);
    let title_font = (FONT, 17.0 * scale).into_font().style(FontStyle::Bold).color(&INK);
    let move_font = (FONT, 13.0 * scale).into_font().color(&MUTED);

    for (i, area) in root.split_evenly((3, 2)).iter().enumerate().take(N) {
        let f = DISPLAY[i];
        let (lo, hi) = value_range(&stretches, i, session.tolerance()[i]);
        let clamp = |v: f64| v.clamp(lo, hi);
        let mut chart = ChartBuilder::on(area)
            .margin_top(px(22.0))
            .margin_right(px(10.0))
            .margin_left(px(4.0))
            .margin_bottom(px(2.0))
            .x_label_area_size(px(20.0))
            .y_label_area_size(px(52.0))
            .build_cartesian_2d(0.0..x_max, lo..hi)?;
        chart
            .configure_mesh()
            .x_labels(5)
            .y_labels(5)
            .disable_x_mesh()
            .max_light_lines(0)
            .bold_line_style(GRID)
            .axis_style(MUTED)
            .label_style(label_font.clone())
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| minus(format!("{v:.prec$}", prec = decimals(hi - lo))))
            .draw()?;

        for s in &stretches {
            let at = |k: usize| (s.start + k) as f64;
            let points = || {
                std::iter::once((s.prior_x, s.prior_sd))
                    .chain(s.trace.x.iter().copied().zip(s.trace.sd.iter().copied()))
                    .enumerate()
            };
            let band: Vec<(f64, f64)> = points()
                .map(|(k, (x, sd))| (at(k), clamp((x[i] + 2.0 * sd[i]) * f)))
                .chain(
                    points()
                        .collect::<Vec<_>>()
                        .into_iter()
                        .rev()
                        .map(|(k, (x, sd))| (at(k), clamp((x[i] - 2.0 * sd[i]) * f))),
                )
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(band, ESTIMATE.mix(0.2).filled())))?;
            chart.draw_series(LineSeries::new(
                points().map(|(k, (x, _))| (at(k), clamp(x[i] * f))),
                ESTIMATE.stroke_width(px(2.0).max(1) as u32),
            ))?;
            if let Some(t) = s.truth {
                chart.draw_series(DashedLineSeries::new(
                    [(at(0), clamp(t[i] * f)), (at(s.len), clamp(t[i] * f))],
                    px(7.0),
                    px(5.0),
                    TRUTH.stroke_width(px(2.0).max(1) as u32),
                ))?;
            }
            if s.start > 0 {
                chart.draw_series(std::iter::once(PathElement::new(
                    [(at(0), lo), (at(0), hi)],
                    MUTED.stroke_width(px(1.0).max(1) as u32),
                )))?;
                if let (true, Some(label)) = (i < 2, &s.label) {
                    let (x, y) = chart.backend_coord(&(at(0) + s.len as f64 / 2.0, hi));
                    let style = move_font.clone().pos(Pos::new(HPos::Center, VPos::Bottom));
                    root.draw(&Text::new(label.clone(), (x, y - px(3.0)), style))?;
                }
            }
        }
        let (x, y) = chart.backend_coord(&(0.0, hi));
        let title = format!("{} ({})", SYMBOLS[i], UNITS[i]);
        root.draw(&Text::new(
            title,
            (x - px(44.0), y - px(4.0)),
            title_font.clone().pos(Pos::new(HPos::Left, VPos::Bottom)),
        ))?;
    }
    root.present()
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
