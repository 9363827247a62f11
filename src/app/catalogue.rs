//! The one table of names the page and the API share: the states with their
//! symbols and units, the moves and combined moves, the presets, the
//! strategies, the heatmap views, the settings with their screen labels and
//! ranges, and the limits. The page builds its lists and labels from
//! [`catalogue`]; nothing else writes them down.

use crate::filter::estimate::CovarianceUpdate;
use crate::filter::estimator::FilterKind;
use crate::model::moves::{ContactChange, Move, TurnMap};
use crate::model::presets::Preset;
use crate::model::state::{CHANNELS, DISPLAY_UNITS, KEYS, MEANINGS, N, SI_UNITS, SYMBOLS, TO_DISPLAY, USER_UNITS};
use crate::run::csv::{MAX_BYTES, MAX_ROWS};
use crate::run::montecarlo::{MAX_BATCH_SAMPLES, MAX_RUNS, MAX_STRATEGIES};
use crate::run::scenario::{
    MAX_CONTACTS, MAX_LENGTH_M, MAX_RANDOM_TILT_DEG, MAX_RUN_SAMPLES, MAX_SAMPLES, MAX_TRACE_SAMPLES, MAX_WRENCH,
};
use crate::run::strategy::StrategyKind;
use serde::Serialize;

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Catalogue {
    pub states: Vec<StateEntry>,
    pub channels: [&'static str; 6],
    /// The single moves, in the order of the move buttons.
    pub moves: Vec<MoveEntry>,
    /// The combined moves the page offers, in the order of its list.
    pub combined: Vec<CombinedEntry>,
    pub presets: Vec<Named>,
    pub strategies: Vec<Named>,
    pub covariance_updates: Vec<Named>,
    pub views: Vec<Named>,
    pub settings: Vec<SettingEntry>,
    pub limits: Limits,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateEntry {
    /// The API key: `force`, `alpha_deg`, …
    pub key: &'static str,
    pub symbol: &'static str,
    pub meaning: &'static str,
    /// The unit of the API key, the unit on screen, and the SI unit of P.
    pub unit: &'static str,
    pub display_unit: &'static str,
    pub si_unit: &'static str,
    /// Factor from SI to the unit on screen.
    pub to_display: f64,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MoveEntry {
    /// `turn`, `tilt`, `reverse`: the name of the button and of its key.
    pub key: &'static str,
    pub label: &'static str,
    /// The symbol of the state the move excites.
    pub excites: &'static str,
    /// The keyboard shortcut.
    pub shortcut: &'static str,
    pub action: &'static str,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CombinedEntry {
    /// `tilt+turn`: the keys of its moves in state order.
    pub key: String,
    pub label: String,
    pub moves: Vec<&'static str>,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Named {
    pub name: &'static str,
    pub label: &'static str,
    pub description: &'static str,
}

/// What kind of input a setting takes.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum InputKind {
    Number,
    Whole,
    Choice,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettingEntry {
    /// The name `set_setting` takes.
    pub name: &'static str,
    /// The screen label, which error messages on the page use and screen
    /// readers read.
    pub label: &'static str,
    /// The label printed beside the input, where space is short.
    pub short: &'static str,
    pub unit: &'static str,
    pub kind: InputKind,
    /// Bounds, in the setting's unit; `min_open`: the bound itself is refused.
    pub min: f64,
    pub min_open: bool,
    pub max: f64,
    /// For a choice: its names and labels.
    pub choices: Vec<Named>,
    /// The config path the setting writes, so an error about it finds it.
    pub path: &'static str,
    /// Where the page puts it: `run` (the main settings row) or `setup`
    /// (geometry and initial guess, beside the data import).
    pub group: &'static str,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limits {
    pub max_file_bytes: usize,
    pub max_rows: usize,
    pub max_samples: usize,
    /// The most samples per contact the page offers.
    pub page_samples: usize,
    pub max_run_samples: usize,
    pub max_trace_samples: usize,
    pub max_contacts: usize,
    pub max_runs: usize,
    pub max_strategies: usize,
    pub max_batch_samples: usize,
    pub max_wrench: f64,
}

impl Move {
    /// The name of its button and catalogue entry.
    pub fn key(&self) -> &'static str {
        match self {
            Move::Turn => "turn",
            Move::Tilt { .. } => "tilt",
            Move::Reverse => "reverse",
        }
    }
}

impl ContactChange {
    /// `tilt+turn`: the keys of its moves, as the catalogue names it.
    pub fn key(&self) -> String {
        self.0.iter().map(Move::key).collect::<Vec<_>>().join("+")
    }

    /// What the robot is doing while the change animates.
    pub fn doing(&self) -> &'static str {
        match self.0.as_slice() {
            [Move::Turn] => "Turning the peg 180°…",
            [Move::Tilt { .. }] => "Tilting the end effector…",
            [Move::Reverse] => "Reversing the sliding direction…",
            _ => "Making a combined move…",
        }
    }
}

/// The moves of the combined list, in state order of what they excite.
pub const COMBINED: [&[&str]; 4] =
    [&["turn", "reverse"], &["tilt", "turn"], &["tilt", "reverse"], &["tilt", "turn", "reverse"]];

const MOVE_LABELS: [(&str, &str, &str, &str, &str); 3] = [
    ("turn", "Turn 180°", "β", "T", "rotate the peg 180° about the gripper axis"),
    ("tilt", "Tilt α", "α", "A", "rotate the end effector by the known Δα"),
    ("reverse", "Reverse sliding", "γ", "R", "reverse the sliding direction"),
];

fn move_label(key: &str) -> &'static str {
    match key {
        "turn" => "Turn",
        "tilt" => "Tilt",
        _ => "Reverse",
    }
}

fn named(name: &'static str, label: &'static str, description: &'static str) -> Named {
    Named { name, label, description }
}

impl Preset {
    pub fn label(self) -> &'static str {
        match self {
            Preset::PaperSeq1 => "Paper sequence 1",
            Preset::PaperSeq2 => "Paper sequence 2",
            Preset::Experiment => "Experiment",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Preset::PaperSeq1 => "Turn, Tilt +26°, Reverse (paper Figs. 5–8)",
            Preset::PaperSeq2 => "Reverse, Turn, Tilt +26° (paper Figs. 9–12)",
            Preset::Experiment => "The PUMA 560 experiment, with model mismatch (paper Figs. 15–18)",
        }
    }
}

impl StrategyKind {
    pub fn label(self) -> &'static str {
        match self {
            StrategyKind::Random => "random (paper)",
            StrategyKind::Greedy => "greedy (information)",
            StrategyKind::Eigen => "eigen (reference [1])",
            StrategyKind::Scripted => "the sequence’s script",
        }
    }

    /// How *Next contact* picks, in words.
    pub fn picks(self) -> &'static str {
        match self {
            StrategyKind::Random => "it picks a marked move at random",
            StrategyKind::Greedy => "it picks the move with the largest predicted gain",
            StrategyKind::Eigen => "it picks the move that informs the least certain direction of P",
            StrategyKind::Scripted => "it makes the sequence’s next move",
        }
    }
}

/// The most samples per contact the page offers: its ten contacts' traces
/// then draw within a frame (`make bench`); the API takes up to
/// [`MAX_SAMPLES`], within its budgets.
pub const PAGE_SAMPLES: usize = 2_000;

/// The settings the page offers, in its order.
pub fn settings() -> Vec<SettingEntry> {
    let number = |name, label, unit, min, min_open, max, path, group| SettingEntry {
        name,
        label,
        short: label,
        unit,
        kind: InputKind::Number,
        min,
        min_open,
        max,
        choices: Vec::new(),
        path,
        group,
    };
    let choice = |name, label, choices, path| SettingEntry {
        name,
        label,
        short: label,
        unit: "",
        kind: InputKind::Choice,
        min: 0.0,
        min_open: false,
        max: 0.0,
        choices,
        path,
        group: "run",
    };
    let angles = 1e4;
    vec![
        SettingEntry {
            kind: InputKind::Whole,
            ..number("seed", "Seed", "", 0.0, false, 9_007_199_254_740_991.0, "seed", "run")
        },
        number("tilt_deg", "Δα", "°", 0.0, true, MAX_RANDOM_TILT_DEG, "tilt_deg", "run"),
        number("noise_force", "Force σ", "N", 0.0, true, MAX_WRENCH, "noise_sigma", "run"),
        number("noise_moment", "Moment σ", "N·m", 0.0, true, MAX_WRENCH, "noise_sigma", "run"),
        number("prior_angle_deg", "Prior σ α β γ", "°", 0.0, true, angles, "prior_sigma", "run"),
        number("prior_offset_mm", "Prior σ y z", "mm", 0.0, true, 1e5, "prior_sigma", "run"),
        SettingEntry {
            kind: InputKind::Whole,
            short: "Samples",
            ..number(
                "samples",
                "Samples per contact",
                "",
                2.0,
                false,
                PAGE_SAMPLES as f64,
                "samples_per_contact",
                "run",
            )
        },
        choice(
            "covariance_update",
            "P update",
            vec![
                named(CovarianceUpdate::Joseph.name(), "Joseph", "(I − KH) P (I − KH)ᵀ + K R Kᵀ"),
                named(CovarianceUpdate::Standard.name(), "eq. (5)", "(I − KH) P, as the paper prints it"),
            ],
            "covariance_update",
        ),
        choice(
            "turn_map",
            "Turn map",
            vec![
                named(TurnMap::PaperEq11.name(), "eq. (11)", "β′ = −β, α kept: the paper's eq. (11)"),
                named(
                    TurnMap::FixedForceDirection.name(),
                    "force kept",
                    "α′ = α + 2β, β′ = −β: the force keeps its direction, the pattern of the paper's eq. (17)",
                ),
            ],
            "turn_map",
        ),
        choice(
            "filter",
            "Filter",
            FilterKind::ALL.into_iter().map(|f| named(f.name(), f.label(), f.description())).collect(),
            "filter",
        ),
        choice(
            "strategy",
            "Strategy",
            StrategyKind::CHOOSING
                .into_iter()
                .chain([StrategyKind::Scripted])
                .map(|k| named(k.name(), k.label(), k.picks()))
                .collect(),
            "strategy",
        ),
        number("r_mm", "Peg radius r", "mm", 0.0, true, MAX_LENGTH_M * 1000.0, "geometry.r", "setup"),
        SettingEntry {
            short: "L",
            ..number(
                "l_mm",
                "Sensor-to-contact distance L",
                "mm",
                0.0,
                true,
                MAX_LENGTH_M * 1000.0,
                "geometry.l",
                "setup",
            )
        },
        number("initial_force", "Initial F", "N", 0.0, true, MAX_WRENCH, "initial.force", "setup"),
        SettingEntry {
            short: "α₀",
            ..number("initial_alpha_deg", "Initial α", "°", 0.0, true, 90.0, "initial.alpha_deg", "setup")
        },
        SettingEntry {
            short: "β₀",
            ..number("initial_beta_deg", "Initial β", "°", -45.0, true, 45.0, "initial.beta_deg", "setup")
        },
        SettingEntry {
            short: "γ₀",
            ..number("initial_gamma_deg", "Initial γ", "°", -45.0, true, 45.0, "initial.gamma_deg", "setup")
        },
    ]
}

impl CovarianceUpdate {
    pub fn name(self) -> &'static str {
        match self {
            CovarianceUpdate::Joseph => "joseph",
            CovarianceUpdate::Standard => "standard",
        }
    }
}

pub fn catalogue() -> Catalogue {
    Catalogue {
        states: (0..N)
            .map(|i| StateEntry {
                key: KEYS[i],
                symbol: SYMBOLS[i],
                meaning: MEANINGS[i],
                unit: USER_UNITS[i],
                display_unit: DISPLAY_UNITS[i],
                si_unit: SI_UNITS[i],
                to_display: TO_DISPLAY[i],
            })
            .collect(),
        channels: CHANNELS,
        moves: MOVE_LABELS
            .iter()
            .map(|&(key, label, excites, shortcut, action)| MoveEntry { key, label, excites, shortcut, action })
            .collect(),
        combined: COMBINED
            .iter()
            .map(|moves| CombinedEntry {
                key: moves.join("+"),
                label: moves.iter().map(|k| move_label(k)).collect::<Vec<_>>().join(" + "),
                moves: moves.to_vec(),
            })
            .collect(),
        presets: Preset::ALL.into_iter().map(|p| named(p.name(), p.label(), p.description())).collect(),
        strategies: StrategyKind::CHOOSING.into_iter().map(|k| named(k.name(), k.label(), k.picks())).collect(),
        covariance_updates: settings()
            .into_iter()
            .find(|s| s.name == "covariance_update")
            .map(|s| s.choices)
            .unwrap_or_default(),
        views: crate::draw::heatmap::View::ALL
            .into_iter()
            .map(|v| named(v.name(), v.label(), v.description()))
            .chain([
                named("ellipse", "2σ ellipse", "The 2σ ellipse of a pair of states, now and after each earlier contact"),
                named(
                    "ellipsoid",
                    "α β γ 3-D",
                    "The α, β, γ 2σ ellipsoid with the observed sum (1, 1, 1) and the plane of the remaining dependency (Figs. 3–4)",
                ),
            ])
            .collect(),
        settings: settings(),
        limits: Limits {
            max_file_bytes: MAX_BYTES,
            max_rows: MAX_ROWS,
            max_samples: MAX_SAMPLES,
            page_samples: PAGE_SAMPLES,
            max_run_samples: MAX_RUN_SAMPLES,
            max_trace_samples: MAX_TRACE_SAMPLES,
            max_contacts: MAX_CONTACTS,
            max_runs: MAX_RUNS,
            max_strategies: MAX_STRATEGIES,
            max_batch_samples: MAX_BATCH_SAMPLES,
            max_wrench: MAX_WRENCH,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combined_keys_are_the_keys_of_their_changes() {
        let tilt = Move::Tilt { delta_deg: 26.0 };
        let change = ContactChange(vec![tilt, Move::Turn, Move::Reverse]);
        assert_eq!(change.key(), "tilt+turn+reverse");
        let c = catalogue();
        assert!(c.combined.iter().any(|e| e.key == change.key() && e.label == "Tilt + Turn + Reverse"));
        // Every combination the strategies rank is in the page's list.
        for change in crate::run::strategy::candidate_changes(&[tilt, Move::Turn, Move::Reverse]) {
            assert!(change.0.len() == 1 || c.combined.iter().any(|e| e.key == change.key()), "{}", change.key());
        }
        assert_eq!(c.states[4].display_unit, "mm");
        assert_eq!(c.settings.iter().filter(|s| s.kind == InputKind::Choice).count(), 4);
    }
}
