//! What the canvases show, in words, for screen readers: the scene's pose
//! and force, each state's estimate ± σ and how this contact moved it, and
//! the large entries of P with what they mean. The page keeps each canvas's
//! description current with these.
#![allow(non_snake_case)]

use crate::analysis::observability::Classification;
use crate::filter::estimate::standard_deviations;
use crate::model::state::{State, DISPLAY_UNITS, F, N, SYMBOLS};
use crate::report::print::{minus, shown};
use crate::run::session::Session;
use serde::Serialize;

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The canvases in words, for screen readers.
pub struct Descriptions {
    /// The scene: the pose and the force.
    pub scene: String,
    /// The traces: each state's estimate ± σ and what this contact did to it.
    pub traces: String,
    /// The heatmap: each state's σ, the strongly correlated pairs and what P says.
    pub heatmap: String,
}

/// State `i`'s value with its unit: "5.000 N", "37.38°", "7.00 mm".
fn with_unit(i: usize, si: f64) -> String {
    let space = if DISPLAY_UNITS[i] == "°" { "" } else { " " };
    format!("{}{space}{}", shown(i, si), DISPLAY_UNITS[i])
}

fn pose(x: &State) -> String {
    (1..N).map(|i| format!("{} {}", SYMBOLS[i], with_unit(i, x[i]))).collect::<Vec<_>>().join(", ")
}

/// The three descriptions of the session as it stands.
pub fn describe(session: &Session, c: &Classification) -> Descriptions {
    let estimate = session.filter();
    let sd = standard_deviations(&estimate.P);
    let (contact, sample, samples, start_x, start_sd) = match (session.active(), session.contacts().last()) {
        (Some(a), _) => (a.index, a.next, a.samples.len(), a.prior.x, standard_deviations(&a.prior.P)),
        (None, Some(r)) => (r.index, r.samples(), r.samples(), r.prior_x, standard_deviations(&r.prior_P)),
        (None, None) => (0, 0, 0, estimate.x, sd),
    };
    let turned = if session.turn_sign() < 0.0 { ", the peg turned 180°" } else { "" };
    let at = format!("contact {contact}, sample {sample} of {samples}");

    let shown_pose = session.truth().copied().unwrap_or(estimate.x);
    let mut scene = format!(
        "Contact {contact}{turned}. The peg touches the surface at a contact angle α of {}, held with a grasp error β of {} and offsets y {}, z {}. The force, {}, leans γ {} from the surface normal: the friction angle.",
        with_unit(1, shown_pose[1]),
        with_unit(2, shown_pose[2]),
        with_unit(4, shown_pose[4]),
        with_unit(5, shown_pose[5]),
        with_unit(F, shown_pose[F]),
        with_unit(3, shown_pose[3]),
    );
    scene.push_str(&if session.truth().is_some() {
        format!(" The dashed outline is the estimate: {}.", pose(&estimate.x))
    } else {
        " Recorded data has no truth: the pose drawn is the estimate.".to_string()
    });

    let tolerance = session.tolerance();
    let rows: Vec<String> = (0..N)
        .map(|i| {
            let moved = estimate.x[i] - start_x[i];
            let trend = if moved.abs() < tolerance[i] {
                "steady".to_string()
            } else {
                format!("{} {}", if moved > 0.0 { "up" } else { "down" }, with_unit(i, moved.abs()))
            };
            let narrowed = if sd[i] < 0.5 * start_sd[i] {
                format!(", σ down from {}", with_unit(i, start_sd[i]))
            } else {
                String::new()
            };
            format!("{} {} ± {}, {trend}{narrowed}", SYMBOLS[i], shown(i, estimate.x[i]), with_unit(i, sd[i]))
        })
        .collect();
    let traces = format!("Estimates ± σ at {at}, and what this contact did: {}.", rows.join("; "));

    // The pairs in state order, each with its correlation.
    let links: Vec<(f64, usize, usize)> = (0..N)
        .flat_map(|i| (i + 1..N).map(move |j| (i, j)))
        .filter_map(|(i, j)| {
            let rho = estimate.P[(i, j)] / (sd[i] * sd[j]);
            (rho.is_finite() && rho.abs() >= 0.3).then_some((rho, i, j))
        })
        .collect();
    let linked = if links.is_empty() {
        "No two states are strongly correlated.".to_string()
    } else {
        let named: Vec<String> =
            links.iter().map(|(rho, i, j)| minus(format!("{}–{} {rho:+.2}", SYMBOLS[*i], SYMBOLS[*j]))).collect();
        format!("Strongly correlated: {}.", named.join(", "))
    };
    let sigmas: Vec<String> = (0..N).map(|i| format!("{} {}", SYMBOLS[i], with_unit(i, sd[i]))).collect();
    let heatmap = format!(
        "The error covariance P at {at}. Standard deviations: {}. {linked} What P says: known {}.",
        sigmas.join(", "),
        c.describe()
    );
    Descriptions { scene, traces, heatmap }
}
