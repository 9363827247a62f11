//! The one table of names the page and the API share: the states with their
//! symbols and units, the moves and combined moves, the presets, the
//! strategies, the heatmap views, the settings with their screen labels and
//! ranges (from [`crate::app::settings`]), and the limits. The page builds its lists and labels from
//! [`catalogue`]; nothing else writes them down.

use crate::app::settings::{named, settings, Named, SettingEntry, PAGE_SAMPLES};
use crate::draw::{Palette, SceneColours};
use crate::filter::estimate::CovarianceUpdate;
use crate::model::moves::{ContactChange, Move};
use crate::model::presets::Preset;
use crate::model::state::{
    CHANNELS, CHANNEL_UNITS, DISPLAY_UNITS, KEYS, MEANINGS, N, SI_UNITS, SYMBOLS, TO_DISPLAY, USER_UNITS,
};
use crate::run::config::{MAX_CONTACTS, MAX_RUN_SAMPLES, MAX_SAMPLES, MAX_TRACE_SAMPLES, MAX_WRENCH};
use crate::run::csv::{MAX_BYTES, MAX_ROWS};
use crate::run::montecarlo::{MAX_BATCH_SAMPLES, MAX_RUNS, MAX_STRATEGIES};
use crate::run::strategy::StrategyKind;
use serde::Serialize;

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The names, units, moves, settings, limits and colours the page lists, from one source.
pub struct Catalogue {
    /// The six states in state order.
    pub states: Vec<StateEntry>,
    /// The sensor channels in order: Fx, Fy, Fz (N), Mx, My, Mz (N·m).
    pub channels: [&'static str; 6],
    /// The unit of each channel: N or N·m.
    pub channel_units: [&'static str; 6],
    /// The single moves, in the order of the move buttons.
    pub moves: Vec<MoveEntry>,
    /// The combined moves the page offers, in the order of its list.
    pub combined: Vec<CombinedEntry>,
    /// The presets, as `runScenario`'s `preset` names them.
    pub presets: Vec<Named>,
    /// The strategies that choose moves (random, greedy, eigen).
    pub strategies: Vec<Named>,
    /// The views of the P heatmap.
    pub views: Vec<Named>,
    /// Every setting with its screen label, unit and range.
    pub settings: Vec<SettingEntry>,
    /// The limits on input and work, as the README's table lists them.
    pub limits: Limits,
    /// The units the importer reads where a log's header gives none.
    pub import_units: ImportUnits,
    /// The scene's colours: `normal`, and `contrast` for projector mode.
    pub palettes: Palettes,
}

/// The units of the importer's unit fields.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImportUnits {
    /// N first: the unit a header without one is read in.
    pub force: Vec<&'static str>,
    /// N·m first.
    pub torque: Vec<&'static str>,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The scene's colours in the normal look and in projector mode.
pub struct Palettes {
    /// The normal look.
    pub normal: SceneColours,
    /// Projector mode: darker colours on white.
    pub contrast: SceneColours,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// One state as the page lists it.
pub struct StateEntry {
    /// The API key: `force`, `alpha_deg`, …
    pub key: &'static str,
    /// Its symbol: F, α, β, γ, y, z.
    pub symbol: &'static str,
    /// What it is, in words ("contact angle").
    pub meaning: &'static str,
    /// The unit of the API key, the unit on screen, and the SI unit of P.
    pub unit: &'static str,
    /// The unit the page shows it in (N, °, mm).
    pub display_unit: &'static str,
    /// The unit of P and `filterContact` (N, rad, m).
    pub si_unit: &'static str,
    /// Factor from SI to the unit on screen.
    pub to_display: f64,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// One move as the page's buttons show it.
pub struct MoveEntry {
    /// `turn`, `tilt`, `reverse`: the name of the button and of its key.
    pub key: &'static str,
    /// The button's text ("Turn 180°").
    pub label: &'static str,
    /// The symbol of the state the move excites.
    pub excites: &'static str,
    /// The keyboard shortcut.
    pub shortcut: &'static str,
    /// What the robot does, in words.
    pub action: &'static str,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// A combined move (several moves in one change of contact).
pub struct CombinedEntry {
    /// `tilt+turn`: the keys of its moves in state order.
    pub key: String,
    /// Its label ("Turn + Reverse").
    pub label: String,
    /// The keys of the moves it makes, in order.
    pub moves: Vec<&'static str>,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The limits on input and work (counts, and bytes where named so).
pub struct Limits {
    /// The largest CSV file read, in bytes.
    pub max_file_bytes: usize,
    /// The most data rows of a CSV file.
    pub max_rows: usize,
    /// The most samples per contact the API takes.
    pub max_samples: usize,
    /// The most samples per contact the page offers.
    pub page_samples: usize,
    /// The most samples of one run (samples per contact × contacts).
    pub max_run_samples: usize,
    /// The most samples of one run that records traces.
    pub max_trace_samples: usize,
    /// The largest `max_contacts`.
    pub max_contacts: usize,
    /// The most Monte Carlo runs of one batch.
    pub max_runs: usize,
    /// The most strategies (and filters) of one batch.
    pub max_strategies: usize,
    /// A batch's budget of runs × rows × samples × contacts, cost-weighted.
    pub max_batch_samples: usize,
    /// The largest σ, bias or reading, in N or N·m.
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

impl Preset {
    /// The preset's button label ("Paper sequence 1").
    pub fn label(self) -> &'static str {
        match self {
            Preset::PaperSeq1 => "Paper sequence 1",
            Preset::PaperSeq2 => "Paper sequence 2",
            Preset::Experiment => "Experiment",
        }
    }

    /// What the preset plays, in one sentence.
    pub fn description(self) -> &'static str {
        match self {
            Preset::PaperSeq1 => "Turn, Tilt +26°, Reverse (paper Figs. 5–8)",
            Preset::PaperSeq2 => "Reverse, Turn, Tilt +26° (paper Figs. 9–12)",
            Preset::Experiment => "The PUMA 560 experiment, with model mismatch (paper Figs. 15–18)",
        }
    }
}

impl StrategyKind {
    /// The strategy's label in the page's selector.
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

impl CovarianceUpdate {
    /// The update's name in configs: "joseph" or "standard".
    pub fn name(self) -> &'static str {
        match self {
            CovarianceUpdate::Joseph => "joseph",
            CovarianceUpdate::Standard => "standard",
        }
    }
}

/// The catalogue the page builds its lists from.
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
        channel_units: CHANNEL_UNITS,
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
        import_units: {
            let (force, torque) = crate::run::csv::import_units();
            ImportUnits { force, torque }
        },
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
        palettes: Palettes { normal: Palette::STANDARD.scene, contrast: Palette::PROJECTOR.scene },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
        assert_eq!(c.settings.iter().filter(|s| s.kind == crate::app::settings::InputKind::Choice).count(), 4);
    }
}
