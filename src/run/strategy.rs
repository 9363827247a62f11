//! How the next contact is chosen.
//!
//! - `random`: the paper's strategy (§3–4), uniformly among the single moves
//!   that excite an undetermined state, from a seeded generator;
//! - `scripted`: given changes, in order;
//! - `greedy`: for every candidate change, single or combined, predict the
//!   covariance the next contact would leave (from the current estimate, the
//!   last contact's R and sample count, no new data) and take the largest
//!   information gain over the undetermined states, the drop in log det of
//!   their block of P;
//! - `eigen`: the idea of the paper's reference \[1\]: the eigenvector v of P
//!   scaled by the prior with the largest eigenvalue, and the change after
//!   which the sensor reading is most sensitive along v (the information a
//!   sample of the next contact carries along v, `Σ (H′ T D v)ₖ² / rₖ`, with
//!   D the prior's σ and H′ the next contact's Jacobian).
//!
//! Greedy and eigen use no randomness; ties go to the change listed first
//! (singles before combinations, in state order).
#![allow(non_snake_case)]

use crate::analysis::observability::Classification;
use crate::error::{Error, Kind, Result};
use crate::filter::ekf::predicted_covariance;
use crate::filter::estimate::{CovarianceUpdate, Estimate};
use crate::model::eigen::symmetric_eigen;
use crate::model::measurement::{measure_with_jacobian, Geometry};
use crate::model::moves::{ContactChange, Move, TurnMap};
use crate::model::rng::Rng;
use crate::model::state::{Covariance, State, Wrench, M, N, SYMBOLS};
use serde::{Deserialize, Serialize};

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
/// Which strategy chooses the moves.
pub enum StrategyKind {
    /// The paper's: uniformly among the moves that excite an undetermined state.
    Random,
    /// The moves given, in order.
    Scripted,
    /// The move of the largest predicted information gain.
    Greedy,
    /// The move that excites P's least determined eigen-direction.
    Eigen,
}

impl StrategyKind {
    /// The strategies that choose for themselves.
    pub const CHOOSING: [StrategyKind; 3] = [StrategyKind::Random, StrategyKind::Greedy, StrategyKind::Eigen];

    /// The name in configs: "random", "scripted", "greedy" or "eigen".
    pub fn name(self) -> &'static str {
        match self {
            StrategyKind::Random => "random",
            StrategyKind::Scripted => "scripted",
            StrategyKind::Greedy => "greedy",
            StrategyKind::Eigen => "eigen",
        }
    }
}

/// Stream of the seed that draws the random strategy's choices.
pub const STRATEGY_STREAM: u64 = 2;

#[derive(Clone, Debug, PartialEq)]
/// A strategy with its state.
pub enum Strategy {
    /// See [`StrategyKind::Random`].
    Random {
        /// The generator of its choices.
        rng: Rng,
    },
    /// See [`StrategyKind::Scripted`].
    Scripted {
        /// The moves, in order.
        moves: Vec<ContactChange>,
        /// The index of the next move to make.
        next: usize,
    },
    /// See [`StrategyKind::Greedy`].
    Greedy,
    /// See [`StrategyKind::Eigen`].
    Eigen,
}

/// A change of contact and why it was made.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// The change to make.
    pub change: ContactChange,
    /// Why, in words.
    pub reason: String,
}

/// What a strategy sees after a contact.
pub struct Context<'a> {
    /// The estimate, in SI units.
    pub x: &'a State,
    /// Its covariance.
    pub P: &'a Covariance,
    /// How P is updated.
    pub form: CovarianceUpdate,
    /// How a Turn carries α.
    pub turn_map: TurnMap,
    /// The last contact's measurement variances and sample count.
    pub r: &'a Wrench,
    /// Samples of a contact.
    pub samples: usize,
    /// The current turn sign.
    pub turn_sign: f64,
    /// The peg radius and the sensor-to-contact distance.
    pub geometry: &'a Geometry,
    /// The prior standard deviations, in SI units.
    pub prior_sigma: &'a State,
    /// What P says now.
    pub classification: &'a Classification,
    /// The single moves that excite an undetermined state.
    pub candidates: &'a [Move],
}

impl Context<'_> {
    fn undetermined(&self) -> Vec<usize> {
        (0..N).filter(|&i| !self.classification.determined[i]).collect()
    }
}

/// Every non-empty combination of the candidate moves: singles first, then
/// pairs, then all three.
pub fn candidate_changes(candidates: &[Move]) -> Vec<ContactChange> {
    let n = candidates.len();
    let mut out = Vec::new();
    for size in 1..=n {
        for mask in 1u32..(1 << n) {
            if mask.count_ones() as usize == size {
                out.push(ContactChange((0..n).filter(|i| mask & (1 << i) != 0).map(|i| candidates[i]).collect()));
            }
        }
    }
    out
}

/// `log det` of the block of `P` on `indices`, or `None` if it is not
/// positive definite.
pub fn log_det(P: &Covariance, indices: &[usize]) -> Option<f64> {
    let mut block = Covariance::identity();
    for &i in indices {
        for &j in indices {
            block[(i, j)] = P[(i, j)];
        }
    }
    let L = block.cholesky()?.unpack();
    Some(2.0 * (0..N).map(|i| libm::log(L[(i, i)])).sum::<f64>())
}

/// The information gain (nats) each candidate change is predicted to bring
/// over the undetermined states, in the order of [`candidate_changes`]. A
/// change whose covariance cannot be predicted (a factorisation fails) is
/// left out, so every gain is finite.
pub fn predicted_gains(ctx: &Context) -> Vec<(ContactChange, f64)> {
    let open = ctx.undetermined();
    let Some(before) = log_det(ctx.P, &open) else { return Vec::new() };
    candidate_changes(ctx.candidates)
        .into_iter()
        .filter_map(|change| {
            let map = change.map(ctx.turn_map, ctx.geometry);
            let prior = Estimate { x: map.state(ctx.x), P: map.covariance(ctx.P), form: ctx.form };
            let after = predicted_covariance(&prior, ctx.r, ctx.samples, ctx.turn_sign * map.sign_factor, ctx.geometry)
                .and_then(|P| log_det(&P, &open))?;
            let gain = before - after;
            gain.is_finite().then_some((change, gain))
        })
        .collect()
}

/// For each candidate change, the information one sample of the next
/// contact would carry along the largest-variance direction of P scaled by
/// the prior; and that direction (in scaled units).
pub fn eigen_alignment(ctx: &Context) -> (Vec<(ContactChange, f64)>, State) {
    let scaled = Covariance::from_fn(|i, j| ctx.P[(i, j)] / (ctx.prior_sigma[i] * ctx.prior_sigma[j]));
    let (_, vectors) = symmetric_eigen(&scaled);
    let v: State = vectors.column(0).into_owned();
    let direction = v.component_mul(ctx.prior_sigma);
    let scores = candidate_changes(ctx.candidates)
        .into_iter()
        .map(|change| {
            let map = change.map(ctx.turn_map, ctx.geometry);
            let (_, H) = measure_with_jacobian(&map.state(ctx.x), ctx.turn_sign * map.sign_factor, ctx.geometry);
            let u = H * map.T * direction;
            (change, (0..M).map(|k| u[k] * u[k] / ctx.r[k]).sum::<f64>())
        })
        .filter(|(_, score)| score.is_finite())
        .collect();
    (scores, v)
}

/// The first entry with the largest score.
fn best(scores: &[(ContactChange, f64)]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, (_, s)) in scores.iter().enumerate() {
        if best.is_none_or(|b| *s > scores[b].1) {
            best = Some(i);
        }
    }
    best
}

fn list(scores: &[(ContactChange, f64)], unit: &str) -> String {
    scores.iter().map(|(c, s)| format!("{} {s:.2}{unit}", c.label())).collect::<Vec<_>>().join(", ")
}

impl Strategy {
    /// The strategy of this kind, seeded, with the scripted moves.
    pub fn new(kind: StrategyKind, seed: u64, moves: Vec<ContactChange>) -> Self {
        match kind {
            StrategyKind::Random => Strategy::Random { rng: Rng::new(seed, STRATEGY_STREAM) },
            StrategyKind::Scripted => Strategy::Scripted { moves, next: 0 },
            StrategyKind::Greedy => Strategy::Greedy,
            StrategyKind::Eigen => Strategy::Eigen,
        }
    }

    /// Which strategy this is.
    pub fn kind(&self) -> StrategyKind {
        match self {
            Strategy::Random { .. } => StrategyKind::Random,
            Strategy::Scripted { .. } => StrategyKind::Scripted,
            Strategy::Greedy => StrategyKind::Greedy,
            Strategy::Eigen => StrategyKind::Eigen,
        }
    }

    /// The next change, or `None` when there is nothing left to do. An
    /// error when moves are left but the strategy cannot rank them.
    pub fn choose(&mut self, ctx: &Context) -> Result<Option<Choice>> {
        let unranked = |name: &str| {
            Error::new(
                Kind::Numerical,
                "",
                format!(
                    "the {name} strategy cannot rank any candidate move: the covariance it would predict is not \
                     positive definite (the readings may not fit the model, or R is far off)"
                ),
            )
        };
        Ok(match self {
            Strategy::Scripted { moves, next } => {
                let Some(change) = moves.get(*next).cloned() else { return Ok(None) };
                let reason = format!("scripted move {} of {}", *next + 1, moves.len());
                *next += 1;
                Some(Choice { change, reason })
            }
            _ if ctx.candidates.is_empty() => None,
            Strategy::Random { rng } => {
                let pick = ctx.candidates[rng.below(ctx.candidates.len())];
                let names: Vec<&str> = ctx.undetermined().iter().map(|&i| SYMBOLS[i]).collect();
                let among: Vec<String> = ctx.candidates.iter().map(Move::label).collect();
                let reason = format!(
                    "picked at random among {} (undetermined: {}); it excites {}",
                    among.join(", "),
                    names.join(", "),
                    SYMBOLS[pick.excites()]
                );
                Some(Choice { change: ContactChange::single(pick), reason })
            }
            Strategy::Greedy => {
                let gains = predicted_gains(ctx);
                let i = best(&gains).ok_or_else(|| unranked("greedy"))?;
                let reason = format!("largest predicted information gain ({})", list(&gains, " nats"));
                Some(Choice { change: gains[i].0.clone(), reason })
            }
            Strategy::Eigen => {
                let (scores, _) = eigen_alignment(ctx);
                let i = best(&scores).ok_or_else(|| unranked("eigen"))?;
                let reason = format!(
                    "most information along the largest-variance direction of P/σ₀² (per sample: {})",
                    list(&scores, "")
                );
                Some(Choice { change: scores[i].0.clone(), reason })
            }
        })
    }

    /// Index of the next scripted move (for error messages).
    pub fn script_position(&self) -> Option<usize> {
        match self {
            Strategy::Scripted { next, .. } => Some(*next),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn combinations_come_singles_first() {
        let c = candidate_changes(&[Move::Tilt { delta_deg: 26.0 }, Move::Turn, Move::Reverse]);
        let labels: Vec<String> = c.iter().map(ContactChange::words).collect();
        assert_eq!(
            labels,
            ["Tilt", "Turn", "Reverse", "Tilt+Turn", "Tilt+Reverse", "Turn+Reverse", "Tilt+Turn+Reverse"]
        );
    }
}
