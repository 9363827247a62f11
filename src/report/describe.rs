//! What the canvases show, in words, for screen readers: the scene's pose,
//! force and sliding, each state's estimate ± σ and how this contact moved
//! it, and P in each of its views with what it means. The page keeps each
//! canvas's description current with these, for the run as it stands or
//! after any finished contact ([`Point`]).
#![allow(non_snake_case)]

use crate::analysis::consistency::RunConsistency;
use crate::analysis::observability::Classification;
use crate::filter::estimate::standard_deviations;
use crate::model::moves::{ContactChange, Move};
use crate::model::state::{Covariance, State, DISPLAY_UNITS, F, GAMMA, N, SYMBOLS};
use crate::report::print::{minus, shown};
use crate::run::session::{consistency_of, Session};
use serde::Serialize;

/// One point of a run as the page shows it: the contact being filtered (or
/// the last one finished), or any finished contact, read from its report.
#[derive(Clone, Debug, PartialEq)]
pub struct Point<'a> {
    /// The contact, 1-based.
    pub contact: usize,
    /// Samples filtered, of `samples`.
    pub sample: usize,
    /// Samples the contact has.
    pub samples: usize,
    /// The estimate and its covariance (SI units).
    pub x: State,
    /// Its covariance.
    pub P: Covariance,
    /// Estimate and covariance carried into the contact.
    pub start_x: State,
    /// The covariance carried into the contact.
    pub start_P: Covariance,
    /// The estimate the contact before ended with, in its own frame; `None`
    /// for the first contact.
    pub end_before: Option<State>,
    /// What P says.
    pub classification: Classification,
    /// The true state at the contact; `None` for recorded data.
    pub truth: Option<State>,
    /// +1 before any Turn, −1 after an odd number.
    pub turn_sign: f64,
    /// The change that led to the contact; `None` for the first.
    pub change: Option<&'a ContactChange>,
    /// NEES of the contact and NIS pooled over the contacts up to it;
    /// `None` before a contact is finished.
    pub consistency: Option<RunConsistency>,
}

impl<'a> Point<'a> {
    /// The run as it stands: the contact being filtered, else the last one;
    /// `classification`, what its P says ([`Session::classification`]).
    pub fn live(s: &'a Session, classification: Classification) -> Self {
        let estimate = s.filter();
        let done = s.contacts();
        let (contact, sample, samples, start_x, start_P, change, before) = match (s.active(), done.last()) {
            (Some(a), _) => (a.index, a.next, a.samples.len(), a.prior.x, a.prior.P, a.change.as_ref(), done.last()),
            (None, Some(r)) => {
                let before = done.len().checked_sub(2).map(|i| &done[i]);
                (r.index, r.samples(), r.samples(), r.prior_x, r.prior_P, r.change.as_ref(), before)
            }
            (None, None) => (0, 0, 0, estimate.x, estimate.P, None, None),
        };
        Point {
            contact,
            sample,
            samples,
            x: estimate.x,
            P: estimate.P,
            start_x,
            start_P,
            end_before: before.map(|b| b.x),
            classification,
            truth: s.truth().copied(),
            turn_sign: s.turn_sign(),
            change,
            consistency: s.consistency(),
        }
    }

    /// The run right after its finished contact `k` (1-based); `None` when
    /// there is no such contact.
    pub fn after(s: &'a Session, k: usize) -> Option<Self> {
        let done = s.contacts().get(..k).filter(|_| k > 0)?;
        let r = done.last()?;
        Some(Point {
            contact: r.index,
            sample: r.samples(),
            samples: r.samples(),
            x: r.x,
            P: r.P,
            start_x: r.prior_x,
            start_P: r.prior_P,
            end_before: k.checked_sub(2).map(|i| done[i].x),
            classification: r.classification.clone(),
            truth: r.truth,
            turn_sign: r.turn_sign,
            change: r.change.as_ref(),
            consistency: consistency_of(done),
        })
    }

    /// "Contact 3 · after Tilt +26° · peg turned 180°": the contact, the move
    /// that led to it and the pose it left.
    pub fn caption(&self) -> String {
        let mut parts = vec![format!("Contact {}", self.contact)];
        parts.extend(self.change.map(|c| format!("after {}", minus(c.label()))));
        if self.turn_sign < 0.0 {
            parts.push("peg turned 180°".to_string());
        }
        parts.join(" · ")
    }
}

/// Whether `change` holds a Reverse.
fn reverses(change: Option<&ContactChange>) -> bool {
    change.is_some_and(|c| c.0.contains(&Move::Reverse))
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The canvases in words, for screen readers.
pub struct Descriptions {
    /// The scene: the move, the pose, the force and the sliding.
    pub scene: String,
    /// The traces: each state's estimate ± σ and what this contact did to it.
    pub traces: String,
    /// The heat panel in each of its views of P.
    pub heatmap: HeatDescriptions,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// P in words, one text a view of the heat panel.
pub struct HeatDescriptions {
    /// Raw P: each state's σ, the strongly correlated pairs and what P says.
    pub raw: String,
    /// The correlations ρ: the strong ones and what they mean.
    pub correlation: String,
    /// σ relative to the prior: how far each state has narrowed.
    pub relative: String,
}

/// State `i`'s value with its unit: "5.000 N", "37.38°", "7.00 mm".
fn with_unit(i: usize, si: f64) -> String {
    let space = if DISPLAY_UNITS[i] == "°" { "" } else { " " };
    format!("{}{space}{}", shown(i, si), DISPLAY_UNITS[i])
}

fn pose(x: &State) -> String {
    (1..N).map(|i| format!("{} {}", SYMBOLS[i], with_unit(i, x[i]))).collect::<Vec<_>>().join(", ")
}

/// The three descriptions of the run at `at`; `tolerance`, the standard
/// deviations at or below which a state is determined, and `prior_sigma`,
/// those of the first contact's prior.
pub fn describe(at: &Point, tolerance: &State, prior_sigma: &State) -> Descriptions {
    let sd = standard_deviations(&at.P);
    let start_sd = standard_deviations(&at.start_P);
    let Point { contact, sample, samples, .. } = *at;
    let where_ = format!("contact {contact}, sample {sample} of {samples}");

    let caption = at.caption().replacen(" · ", ", ", usize::MAX);
    let shown_pose = at.truth.unwrap_or(at.x);
    let mut scene = format!(
        "{caption}. The peg touches the surface at a contact angle α of {}, held with a grasp error β of {} and offsets y {}, z {}. The force, {}, leans γ {} from the surface normal: the friction angle. It slides to the {} along the surface, against the force’s lean{}.",
        with_unit(1, shown_pose[1]),
        with_unit(2, shown_pose[2]),
        with_unit(4, shown_pose[4]),
        with_unit(5, shown_pose[5]),
        with_unit(F, shown_pose[F]),
        with_unit(3, shown_pose[3]),
        if shown_pose[GAMMA] >= 0.0 { "left" } else { "right" },
        if reverses(at.change) { ", reversed by this move" } else { "" },
    );
    scene.push_str(&if at.truth.is_some() {
        format!(" The dashed outline is the estimate: {}.", pose(&at.x))
    } else {
        " Recorded data has no truth: the pose drawn is the estimate.".to_string()
    });

    let rows: Vec<String> = (0..N)
        .map(|i| {
            let moved = |by: f64| {
                if by.abs() < tolerance[i] {
                    None
                } else {
                    Some(format!("{} {}", if by > 0.0 { "up" } else { "down" }, with_unit(i, by.abs())))
                }
            };
            // The move carries the estimate into the new contact's frame
            // (a Tilt turns α by its Δ): that jump is the move's, not the data's.
            let carried_in = at.end_before.and_then(|x| moved(at.start_x[i] - x[i]));
            let trend = moved(at.x[i] - at.start_x[i]).unwrap_or_else(|| "steady".to_string());
            let jump = carried_in.map_or(String::new(), |j| format!("{j} at the contact change, then "));
            let narrowed = if sd[i] < 0.5 * start_sd[i] {
                format!(", σ down from {}", with_unit(i, start_sd[i]))
            } else {
                String::new()
            };
            format!("{} {} ± {}, {jump}{trend}{narrowed}", SYMBOLS[i], shown(i, at.x[i]), with_unit(i, sd[i]))
        })
        .collect();
    let traces = format!("Estimates ± σ at {where_}, and what this contact did: {}.", rows.join("; "));

    // The pairs in state order, each with its correlation.
    let links: Vec<(f64, usize, usize)> = (0..N)
        .flat_map(|i| (i + 1..N).map(move |j| (i, j)))
        .filter_map(|(i, j)| {
            let rho = at.P[(i, j)] / (sd[i] * sd[j]);
            (rho.is_finite() && rho.abs() >= 0.3).then_some((rho, i, j))
        })
        .collect();
    let named: Vec<String> =
        links.iter().map(|(rho, i, j)| minus(format!("{}–{} {rho:+.2}", SYMBOLS[*i], SYMBOLS[*j]))).collect();
    let linked = if links.is_empty() {
        "No two states are strongly correlated.".to_string()
    } else {
        format!("Strongly correlated: {}.", named.join(", "))
    };
    let known = format!("What P says: known {}.", at.classification.describe());
    let sigmas: Vec<String> = (0..N).map(|i| format!("{} {}", SYMBOLS[i], with_unit(i, sd[i]))).collect();
    let raw =
        format!("The error covariance P at {where_}. Standard deviations: {}. {linked} {known}", sigmas.join(", "));
    let correlation = format!(
        "The correlations ρ of P, each from −1 to +1, at {where_}. {} {known}",
        if links.is_empty() {
            "Every |ρ| off the diagonal is below 0.3: the states are apart.".to_string()
        } else {
            format!("|ρ| of 0.3 or more: {}; a ρ near ±1 leaves only a sum or a difference known.", named.join(", "))
        }
    );
    let ratios: Vec<String> = (0..N).map(|i| format!("{} {}", SYMBOLS[i], ratio(sd[i] / prior_sigma[i]))).collect();
    let relative = format!(
        "P relative to the prior: each σ as a share of its prior σ, 1 where nothing is learnt, at {where_}. {}. {known}",
        ratios.join(", ")
    );
    Descriptions { scene, traces, heatmap: HeatDescriptions { raw, correlation, relative } }
}

/// σ over its prior σ: "0.012", "1.00", "below 0.001".
fn ratio(r: f64) -> String {
    if r < 0.001 {
        "below 0.001".to_string()
    } else if r < 0.1 {
        format!("{r:.3}")
    } else {
        format!("{r:.2}")
    }
}
