//! How the next contact is chosen: the paper's random strategy (§3–4), or a
//! script of moves.

use crate::moves::{ContactChange, Move};
use crate::rng::Rng;
use crate::state::SYMBOLS;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrategyKind {
    Random,
    Scripted,
}

/// Stream of the seed that draws the random strategy's choices.
pub const STRATEGY_STREAM: u64 = 2;

#[derive(Clone, Debug, PartialEq)]
pub enum Strategy {
    /// Pick uniformly among the moves that excite an undetermined state.
    Random { rng: Rng },
    /// Make these changes in order.
    Scripted { moves: Vec<ContactChange>, next: usize },
}

/// A change of contact and why it was made.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    pub change: ContactChange,
    pub reason: String,
}

impl Strategy {
    pub fn random(seed: u64) -> Self {
        Strategy::Random { rng: Rng::new(seed, STRATEGY_STREAM) }
    }

    /// The next change, given the candidates of the last contact and which
    /// states it left undetermined; `None` when there is nothing left to do.
    pub fn choose(&mut self, candidates: &[Move], undetermined: &[usize]) -> Option<Choice> {
        match self {
            Strategy::Random { rng } => {
                if candidates.is_empty() {
                    return None;
                }
                let pick = candidates[rng.below(candidates.len())];
                let names: Vec<&str> = undetermined.iter().map(|&i| SYMBOLS[i]).collect();
                let among: Vec<String> = candidates.iter().map(Move::label).collect();
                let reason = format!(
                    "picked at random among {} (undetermined: {}); it excites {}",
                    among.join(", "),
                    names.join(", "),
                    SYMBOLS[pick.excites()]
                );
                Some(Choice { change: ContactChange::single(pick), reason })
            }
            Strategy::Scripted { moves, next } => {
                let change = moves.get(*next)?.clone();
                let reason = format!("scripted move {} of {}", *next + 1, moves.len());
                *next += 1;
                Some(Choice { change, reason })
            }
        }
    }

    /// Index of the next scripted move (for error messages).
    pub fn script_position(&self) -> Option<usize> {
        match self {
            Strategy::Scripted { next, .. } => Some(*next),
            Strategy::Random { .. } => None,
        }
    }
}
