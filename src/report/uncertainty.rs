//! Uncertainty you can see: the 2σ ellipse of any pair of states and the 2σ
//! ellipsoid of α, β, γ (the paper's Figs. 3–4), for the prior and after
//! every contact so far, all carried into the current contact's frame by the
//! moves made since (`x' = T x + b`, `P' = T P Tᵀ`), so that a student sees
//! what each contact's data did. The page draws them (www/uncertainty.js);
//! the numbers come from here, in display units (N, degrees, mm), and it
//! says in words what it draws.
#![allow(non_snake_case)]

use crate::analysis::observability::Classification;
use crate::error::{Error, Kind, Result};
use crate::model::eigen::block_eigen;
use crate::model::moves::ContactChange;
use crate::model::state::{Covariance, State, ALPHA, BETA, GAMMA, N, SYMBOLS, TO_DISPLAY};
use crate::run::session::Session;
use serde::Serialize;

const ANGLES: [usize; 3] = [ALPHA, BETA, GAMMA];

/// One stage of the run: the prior, after a contact, or the contact being filtered.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stage {
    /// 0 for the prior of contact 1; otherwise the contact.
    pub contact: usize,
    /// "prior", "after contact 2 (Turn)", "contact 3, sample 40 of 200".
    pub label: String,
    /// The contact being filtered (drawn strongly; the others faintly).
    pub live: bool,
    /// The pair's 2σ ellipse: centre, then the two semi-axes as vectors,
    /// the longer first.
    pub center: Vec<f64>,
    /// The ellipse's two semi-axes at 2σ, in display units (N, °, mm).
    pub axes: Vec<Vec<f64>>,
    /// The angles' 2σ ellipsoid: centre (α, β, γ) and three semi-axes.
    pub angle_center: Vec<f64>,
    /// The ellipsoid's three semi-axes at 2σ, in degrees.
    pub angle_axes: Vec<Vec<f64>>,
    /// The plane of the angles' remaining dependency (Figs. 3–4), when
    /// there is one.
    pub plane: Option<Plane>,
}

/// A plane through the ellipsoid's centre, spanned by two unit vectors in
/// (α, β, γ), with the relation the data left: "α + β + γ = C".
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plane {
    /// Two directions spanning the plane, in degrees of α, β, γ.
    pub spans: [Vec<f64>; 2],
    /// The relation the plane stands for ("α + β + γ = C").
    pub relation: String,
}

/// What the ellipse and ellipsoid views draw.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Uncertainty {
    /// The two states drawn, 0-based in state order.
    pub pair: [usize; 2],
    /// The stages in order; the last is the current one.
    pub stages: Vec<Stage>,
    /// The truth in the current frame, when simulated.
    pub truth: Option<Vec<f64>>,
    /// The true α, β, γ in degrees; `None` without a truth.
    pub angle_truth: Option<Vec<f64>>,
}

/// The 2σ semi-axes of the block `idx` of `P` (display units), longest
/// first, each as a vector over `idx`.
fn semi_axes(P: &Covariance, idx: &[usize]) -> Vec<Vec<f64>> {
    let shown = Covariance::from_fn(|i, j| P[(i, j)] * TO_DISPLAY[i] * TO_DISPLAY[j]);
    let (values, vectors) = block_eigen(&shown, idx);
    values.iter().zip(vectors).map(|(v, e)| e.iter().map(|c| c * 2.0 * v.max(0.0).sqrt()).collect()).collect()
}

fn shown(x: &State, idx: &[usize]) -> Vec<f64> {
    idx.iter().map(|&i| x[i] * TO_DISPLAY[i]).collect()
}

fn length(v: &[f64]) -> f64 {
    v.iter().map(|c| c * c).sum::<f64>().sqrt()
}

/// The angles' remaining dependency as a plane: all three linked, the plane
/// the observed sum leaves free (across its smallest axis); two linked, the
/// plane of those two (the third is determined, Fig. 4).
fn dependency_plane(c: &Classification, axes: &[Vec<f64>]) -> Option<Plane> {
    let angles = ANGLES;
    let open: Vec<usize> = angles.into_iter().filter(|&i| !c.determined[i]).collect();
    let unit = |v: &[f64]| {
        let l = length(v);
        (l > 0.0).then(|| v.iter().map(|x| x / l).collect())
    };
    match *open.as_slice() {
        [a, b, d] if c.linked(a, b).is_some() && c.linked(a, d).is_some() && c.linked(b, d).is_some() => {
            Some(Plane { spans: [unit(&axes[0])?, unit(&axes[1])?], relation: "α + β + γ = C".to_string() })
        }
        [a, b] => {
            let rho = c.linked(a, b)?.rho;
            let e = |i: usize| angles.iter().map(|&k| if k == i { 1.0 } else { 0.0 }).collect();
            let sign = if rho < 0.0 { '+' } else { '−' };
            Some(Plane { spans: [e(a), e(b)], relation: format!("{} {sign} {} = C", SYMBOLS[a], SYMBOLS[b]) })
        }
        _ => None,
    }
}

/// Carry `x, P` from the frame of contact `from` into that of contact `to`
/// through the changes made in between.
fn carried(
    session: &Session,
    changes: &[Option<&ContactChange>],
    from: usize,
    to: usize,
    x: State,
    P: Covariance,
) -> (State, Covariance) {
    let turn = session.turn_map();
    changes[from..to].iter().flatten().fold((x, P), |(x, P), change| {
        let map = change.map(turn, session.geometry());
        (map.state(&x), map.covariance(&P))
    })
}

/// The ellipses of `pair` and the angle ellipsoids of the run so far, or
/// `at` its finished contact k as they stood right after it.
pub fn uncertainty(session: &Session, pair: [usize; 2], at: Option<usize>) -> Result<Uncertainty> {
    let [a, b] = pair;
    if a >= N || b >= N || a == b {
        return Err(Error::range(
            Kind::Range,
            "pair",
            format!("be two different states, each in 0..{N}"),
            format!("{a}, {b}"),
        ));
    }
    let done = session.contacts();
    if let Some(k) = at.filter(|k| !(1..=done.len()).contains(k)) {
        return Err(Error::range(
            Kind::Range,
            "contact",
            format!("lie in 1..={} (the contacts finished)", done.len()),
            k,
        ));
    }
    // changes[k]: the change that led to contact k + 1 (1-based contacts).
    let mut changes: Vec<Option<&ContactChange>> = session.changes().map(|(change, _)| change).collect();
    changes.truncate(at.unwrap_or(changes.len()));
    let current = changes.len();
    let (done, active) = match at {
        Some(k) => (&done[..k], None),
        None => (done, session.active()),
    };
    let tolerance = session.tolerance();
    // A stage in the frame of its contact (the prior: of contact 1), carried into the current one.
    let stage = |contact: usize, label: String, live: bool, x: State, P: Covariance, c: &Classification| {
        let (x, P) = carried(session, &changes, contact.max(1), current, x, P);
        let angle_axes = semi_axes(&P, &ANGLES);
        Stage {
            contact,
            label,
            live,
            center: shown(&x, &pair),
            axes: semi_axes(&P, &pair),
            angle_center: shown(&x, &ANGLES),
            plane: dependency_plane(c, &angle_axes),
            angle_axes,
        }
    };
    let mut stages = Vec::new();
    let first_prior = done.first().map(|c| (c.prior_x, c.prior_P));
    if let Some((x, P)) = first_prior.or(active.map(|a| (a.prior.x, a.prior.P))) {
        stages.push(stage(0, "prior".to_string(), false, x, P, &Classification::of(&P, tolerance)));
    }
    for c in done {
        let moved = c.change.as_ref().map_or(String::new(), |m| format!(" ({})", m.short()));
        stages.push(stage(c.index, format!("after contact {}{moved}", c.index), false, c.x, c.P, &c.classification));
    }
    if let Some(active) = active {
        let estimate = session.filter();
        let label = format!("contact {}, sample {} of {}", active.index, active.next, active.samples.len());
        stages.push(stage(
            active.index,
            label,
            true,
            estimate.x,
            estimate.P,
            &Classification::of(&estimate.P, tolerance),
        ));
    }
    let truth = match at {
        Some(k) => done[k - 1].truth.as_ref(),
        None => session.truth(),
    };
    Ok(Uncertainty {
        pair,
        stages,
        truth: truth.map(|t| shown(t, &pair)),
        angle_truth: truth.map(|t| shown(t, &ANGLES)),
    })
}
