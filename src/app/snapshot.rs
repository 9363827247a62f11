//! What the page shows, decided here: the status in plain words, the states
//! panel, the move buttons, the consistency line and the canvases'
//! descriptions, every text ready to print, numbers apart where the page
//! lays them out.

use crate::analysis::consistency::{Check, RunConsistency};
use crate::analysis::observability::Classification;
use crate::analysis::verdict::RunStatus;
use crate::app::catalogue;
use crate::app::log::{check_text, labels};
use crate::app::race::RaceRow;
use crate::draw::traces::Figures;
use crate::filter::estimate::standard_deviations;
use crate::model::measurement::INFORMATIVE;
use crate::model::moves::{ContactChange, Move};
use crate::model::presets::Preset;
use crate::model::state::{PerState, DISPLAY_UNITS, KEYS, N, SYMBOLS};
use crate::report::describe::{describe, Descriptions, Point};
use crate::report::print::{minus, shown};
use crate::run::session::Session;
use crate::run::strategy::StrategyKind;
use serde::Serialize;

/// What the page is running.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// The paper's set-up, contacts chosen by a strategy.
    Default,
    /// One of the paper's presets.
    Preset(Preset),
    /// A drawn truth, contacts chosen by a strategy.
    RandomTruth,
    /// Recorded wrench data, following the moves that were made.
    Recorded,
}

impl Mode {
    /// The mode's name: "default", "recorded" or the preset's.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Default => "default",
            Mode::Preset(p) => p.name(),
            Mode::RandomTruth => "random-truth",
            Mode::Recorded => "recorded",
        }
    }
}

/// A snapshot of what the page shows, every text ready to print.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Snapshot {
    /// The mode's name (see [`Mode::name`]).
    pub mode: &'static str,
    /// The scenario in words: "Paper sequence 1", "random truth, greedy strategy".
    pub scenario: String,
    /// A scripted run plays through by itself.
    pub auto_play: bool,
    /// The contact being filtered, or the last one.
    pub contact: usize,
    /// Whether the current contact still has samples to filter.
    pub filtering: bool,
    /// Samples of the current contact filtered so far.
    pub sample: usize,
    /// Samples the current contact has.
    pub samples: usize,
    /// The change that led to this contact, as the API writes it.
    pub change: Option<ContactChange>,
    /// What the robot does while that change animates.
    pub doing: Option<&'static str>,
    /// The status line.
    pub status: Status,
    /// What the live region says once a contact is done: which contact,
    /// the move that led to it, what it determined, and what comes next;
    /// `None` while a contact is being filtered.
    pub announcement: Option<String>,
    /// The caption over the scene: the contact, the move that led to it, the pose.
    pub caption: String,
    /// +1 before any Turn, −1 after an odd number.
    pub turn_sign: i32,
    /// User units (degrees, metres), for drawing the scene.
    pub truth: Option<PerState<f64>>,
    /// The estimate (N, °, m).
    pub estimate: PerState<f64>,
    /// Each state's row of the states strip.
    pub states: Vec<StateRow>,
    /// NEES and NIS in words; `None` before a contact is finished.
    pub consistency: Option<ConsistencyLine>,
    /// The canvases in words, for screen readers.
    pub descriptions: Descriptions,
    /// The marked moves and what the numbers on the buttons mean.
    pub candidates: String,
    /// The move buttons.
    pub moves: Vec<MoveButton>,
    /// The combined moves offered.
    pub combined: Vec<CombinedOption>,
    /// Whether a next contact can be made.
    pub can_next: bool,
    /// Whether a sample is left to step to.
    pub can_step: bool,
    /// Whether every state is determined.
    pub identified: bool,
    /// Contacts finished.
    pub contacts_done: usize,
    /// The peg radius r, in m.
    pub r: f64,
    /// The sensor-to-contact distance L, in m.
    pub l: f64,
    /// The strategy's name.
    pub strategy: &'static str,
    /// Undo can take back a contact (there is one after the first).
    pub can_undo: bool,
    /// A sample has been filtered that Back can take back.
    pub can_step_back: bool,
    /// Why the move buttons are off, when they are.
    pub moves_note: Option<&'static str>,
    /// While a preset plays the paper's sequence, contacts
    /// `1..=figures_numbered` are the paper's Figs. `first_figure`, … (the
    /// per-contact view's captions).
    pub first_figure: usize,
    /// How many contacts carry the paper's figure numbers.
    pub figures_numbered: usize,
    /// The race's legend, empty when no filter is raced.
    pub race: Vec<RaceRow>,
}

/// What the page shows of the run at one point, as it stands or right after
/// a finished contact (*Per contact*): the [`Snapshot`]'s fields of the same
/// names.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)] // the snapshot's fields, documented there
pub struct ContactView {
    pub caption: String,
    pub turn_sign: i32,
    pub truth: Option<PerState<f64>>,
    pub estimate: PerState<f64>,
    pub states: Vec<StateRow>,
    pub consistency: Option<ConsistencyLine>,
    pub descriptions: Descriptions,
}

impl Snapshot {
    /// The snapshot with the scene, the states, the consistency line and
    /// the descriptions of `view`.
    pub fn showing(self, view: ContactView) -> Snapshot {
        let ContactView { caption, turn_sign, truth, estimate, states, consistency, descriptions } = view;
        Snapshot { caption, turn_sign, truth, estimate, states, consistency, descriptions, ..self }
    }

    /// Its scene, states, consistency line and descriptions.
    pub fn view(&self) -> ContactView {
        ContactView {
            caption: self.caption.clone(),
            turn_sign: self.turn_sign,
            truth: self.truth,
            estimate: self.estimate,
            states: self.states.clone(),
            consistency: self.consistency.clone(),
            descriptions: self.descriptions.clone(),
        }
    }
}

/// The page's view of `session` at `at`.
pub fn contact_view(s: &Session, at: &Point) -> ContactView {
    let sd = standard_deviations(&at.P);
    let states = (0..N)
        .map(|i| {
            let (standing, label) = at.classification.standing(i);
            StateRow {
                key: KEYS[i],
                symbol: SYMBOLS[i],
                estimate: shown(i, at.x[i]),
                sigma: shown(i, sd[i]),
                unit: DISPLAY_UNITS[i],
                standing,
                label,
            }
        })
        .collect();
    let mut caption = at.caption();
    if at.truth.is_none() {
        caption.push_str(" · recorded data: the pose shown is the estimate");
    }
    ContactView {
        caption,
        turn_sign: at.turn_sign as i32,
        truth: at.truth.as_ref().map(PerState::from_si),
        estimate: PerState::from_si(&at.x),
        states,
        consistency: at.consistency.as_ref().map(consistency_line),
        descriptions: describe(at, s.tolerance(), s.prior_sigma()),
    }
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The status line, in two parts.
pub struct Status {
    /// What the filter knows, in words.
    pub main: String,
    /// Which move was made and why.
    pub detail: String,
}

/// One row of the states panel.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateRow {
    /// The state's key ("alpha_deg").
    pub key: &'static str,
    /// Its symbol ("α").
    pub symbol: &'static str,
    /// The estimate as shown ("5.000"), in `unit`.
    pub estimate: String,
    /// Its standard deviation as shown ("0.012"), in `unit`.
    pub sigma: String,
    /// The unit on screen: "N", "°" or "mm".
    pub unit: &'static str,
    /// Determined, dependent or undetermined.
    pub standing: crate::analysis::observability::Standing,
    /// "determined", "linked to β, γ", "open".
    pub label: String,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// One move button.
pub struct MoveButton {
    /// The move's key ("turn").
    pub key: &'static str,
    /// What pressing it makes, as `apply_move` takes it; `None` when the move
    /// cannot be made now.
    pub change: Option<ContactChange>,
    /// It excites an undetermined state (the button is marked ●).
    pub excites: bool,
    /// "+17.1": the predicted information gain in nats, or empty.
    pub gain: String,
    /// For screen readers and the tooltip.
    pub description: String,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// One combined move the page offers.
pub struct CombinedOption {
    /// Its key ("turn+reverse").
    pub key: String,
    /// "Tilt + Turn (+21.4)".
    pub label: String,
    /// The change it makes; `None` when it cannot be made now.
    pub change: Option<ContactChange>,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// The consistency line under the states.
pub struct ConsistencyLine {
    /// "NEES 5.8 ✓ · NIS 1.01 ✓ (95% bounds)".
    pub text: String,
    /// The bounds, "NEES 5.83 ∈ [1.24, 14.45], NIS 1.01 ∈ [0.96, 1.04]".
    pub detail: String,
    /// Whether NEES and NIS are within their bands.
    pub consistent: bool,
}

fn consistency_line(c: &RunConsistency) -> ConsistencyLine {
    let mark = |name: &str, k: &Check, digits: usize| {
        format!("{name} {:.digits$} {}", k.value, if k.within { '✓' } else { '✗' })
    };
    let parts: Vec<String> = c.nees.iter().map(|k| mark("NEES", k, 1)).chain([mark("NIS", &c.nis, 2)]).collect();
    let parts = parts.join(" · ");
    // The NIS counts the channels H informs; Inside one sample's counts all six.
    let n = INFORMATIVE.len();
    let nis = format!("NIS on {n} channels, mean {n}");
    // What a mark outside its band says, in words a newcomer reads.
    let nees = c.nees.iter().find(|k| !k.within).map(|k| {
        if k.value > k.high {
            "over-confident, the estimate is further from the truth than P claims"
        } else {
            "under-confident, the estimate is closer to the truth than P claims"
        }
    });
    let readings = (!c.nis.within).then_some(if c.nis.value > c.nis.high {
        "the readings scatter more than the model and R predict"
    } else {
        "the readings scatter less than R says"
    });
    let why: Vec<&str> = nees.into_iter().chain(readings).collect();
    let text = if c.consistent {
        format!("{parts} (95% bounds; {nis})")
    } else {
        format!("{parts}: {} ({nis})", why.join("; "))
    };
    let detail: Vec<String> = c.nees.iter().map(|k| check_text("NEES", k)).chain([check_text("NIS", &c.nis)]).collect();
    let detail = format!(
        "{}; the NIS counts the {n} informative channels Fy, Fz, Mx, so its mean is {n}{}",
        detail.join(", "),
        if c.consistent {
            ""
        } else {
            ". A consistent filter falls outside a 95% band in one run of 20 by chance; run after run, \
             the model or R does not fit"
        }
    );
    ConsistencyLine { text, detail, consistent: c.consistent }
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

/// What the page shows of `session`, run in `mode`, its traces numbered as
/// `figures` and `race` its race's legend.
pub fn snapshot(s: &Session, mode: Mode, figures: Figures, race: Vec<RaceRow>) -> Snapshot {
    let (c, candidates) = s.classification();
    let (contact, filtering, sample, samples, change, reason) = match (s.active(), s.contacts().last()) {
        (Some(a), _) => (a.index, true, a.next, a.samples.len(), a.change.clone(), a.reason.clone()),
        (None, Some(r)) => (r.index, false, r.samples(), r.samples(), r.change.clone(), r.reason.clone()),
        (None, None) => (0, false, 0, 0, None, String::new()),
    };
    let at = Point::live(s, c);
    let room = s.contacts().len() + usize::from(filtering) < s.max_contacts() && mode != Mode::Recorded;
    let gains: Vec<(String, f64)> =
        s.predicted_gains().into_iter().map(|(change, nats)| (change.key(), nats)).collect();
    let gain = |key: &str| gains.iter().find(|(k, _)| k == key).map(|(_, g)| *g);
    let gain_text = |key: &str| gain(key).map_or(String::new(), |g| format!("+{g:.1}"));
    let tilt = s.tilt_now().map(|delta_deg| Move::Tilt { delta_deg });
    let single = |key: &str| match key {
        "turn" => Some(Move::Turn),
        "reverse" => Some(Move::Reverse),
        _ => tilt,
    };
    let names = catalogue::catalogue();
    let moves = names
        .moves
        .into_iter()
        .map(|m| {
            let made = single(m.key).filter(|_| room);
            let excites = candidates.iter().any(|c| c.key() == m.key);
            let mut description = format!(
                "{}: {}",
                made.map_or(m.label.to_string(), |mv| minus(mv.label())),
                if excites { "excites an undetermined state" } else { "excites nothing undetermined" }
            );
            if let Some(g) = gain(m.key) {
                description.push_str(&format!("; predicted information gain {g:.1} nats"));
            }
            if m.key == "tilt" && tilt.is_none() {
                description = "No tilt of Δα keeps the estimated α within [5°, 85°]".to_string();
            }
            MoveButton {
                key: m.key,
                change: made.map(ContactChange::single),
                excites,
                gain: gain_text(m.key),
                description,
            }
        })
        .collect();
    let combined = names
        .combined
        .into_iter()
        .map(|entry| {
            let parts: Option<Vec<Move>> = entry.moves.iter().map(|k| single(k)).collect();
            let g = gain_text(&entry.key);
            CombinedOption {
                label: if g.is_empty() { entry.label } else { format!("{} ({g})", entry.label) },
                change: parts.filter(|_| room).map(ContactChange),
                key: entry.key,
            }
        })
        .collect();
    let candidates_text = if candidates.is_empty() {
        "Every state is determined.".to_string()
    } else {
        let mut t = format!("Marked (●): {}", labels(&candidates));
        if !gains.is_empty() {
            t.push_str("; +n on a button: its predicted information gain in nats");
        }
        t
    };
    let geometry = s.geometry();
    let status = status(
        s,
        mode,
        &Position { filtering, contact, sample, samples, change: change.as_ref(), reason: &reason },
        &at.classification,
    );
    let ContactView { caption, turn_sign, truth, estimate, states, consistency, descriptions } = contact_view(s, &at);
    Snapshot {
        mode: mode.name(),
        scenario: scenario_words(s, mode),
        auto_play: s.strategy().kind() == StrategyKind::Scripted,
        contact,
        filtering,
        sample,
        samples,
        doing: change.as_ref().map(ContactChange::doing),
        change: change.clone(),
        announcement: (!filtering && contact > 0).then(|| announcement(s, &status)),
        status,
        caption,
        turn_sign,
        truth,
        estimate,
        states,
        consistency,
        descriptions,
        candidates: candidates_text,
        moves,
        combined,
        can_next: filtering || s.can_advance(),
        can_step: filtering,
        identified: !filtering && s.identified(),
        contacts_done: s.contacts().len(),
        r: geometry.r,
        l: geometry.l,
        strategy: s.strategy().kind().name(),
        can_undo: contact > 1,
        can_step_back: contact > 1 || sample > 0,
        moves_note: (mode == Mode::Recorded)
            .then_some("The recording fixed the moves: Next contact plays the next recorded contact."),
        race,
        first_figure: figures.first,
        figures_numbered: figures.numbered,
    }
}

/// What the live region says when the last contact is done: the status line
/// with, between its parts, the move that led to the contact and what it
/// determined ("Tilt +26° determined nothing new"), so that two contacts
/// that leave P saying the same still read apart.
fn announcement(s: &Session, status: &Status) -> String {
    let done = s.contacts();
    let Some(last) = done.last() else { return format!("{}. {}", status.main, status.detail) };
    let before = match done.len().checked_sub(2) {
        Some(i) => done[i].classification.determined,
        None => [false; N],
    };
    let new: Vec<&str> =
        (0..N).filter(|&i| last.classification.determined[i] && !before[i]).map(|i| SYMBOLS[i]).collect();
    let what = last.change.as_ref().map_or("The first contact".to_string(), |c| format!("The {}", minus(c.label())));
    let learned = if new.is_empty() { "nothing new".to_string() } else { new.join(", ") };
    format!("{}. {what} determined {learned}. {}", status.main, status.detail)
}

/// The scenario in words, for the status line.
fn scenario_words(session: &Session, mode: Mode) -> String {
    let strategy = session.strategy().kind();
    match mode {
        Mode::Preset(p) if strategy == StrategyKind::Scripted => p.label().to_string(),
        Mode::Preset(p) => format!("{}, {} strategy", p.label(), strategy.name()),
        Mode::Recorded => "recorded data".to_string(),
        Mode::RandomTruth => format!("random truth, {} strategy", strategy.name()),
        Mode::Default => format!("the paper’s set-up, {} strategy", strategy.name()),
    }
}

/// Where the run stands: the contact being filtered (or the last one), its
/// samples, and the change and reason that led to it.
struct Position<'a> {
    filtering: bool,
    contact: usize,
    sample: usize,
    samples: usize,
    change: Option<&'a ContactChange>,
    reason: &'a str,
}

/// The status line: what the filter is doing or knows, and what comes next.
fn status(s: &Session, mode: Mode, at: &Position, c: &Classification) -> Status {
    let Position { filtering, contact, sample, samples, change, reason } = *at;
    let what = change.map_or("first contact".to_string(), |c| minus(c.label()));
    if filtering {
        return Status {
            main: format!("Contact {contact}: {what} — filtering sample {sample} of {samples}"),
            detail: minus(reason),
        };
    }
    let verdict = s.verdict();
    match verdict.status {
        RunStatus::Diverged => {
            return Status {
                main: format!("Diverged at contact {contact}: not identified"),
                detail: format!("{}. The run stops here.", verdict.reason),
            }
        }
        RunStatus::Inconsistent if s.contacts().last().is_some_and(|r| r.classification.identified()) => {
            return Status {
                main: format!(
                    "Inconsistent after contact {contact}: P says all six are determined, but not identified"
                ),
                detail: format!("{}.", verdict.reason),
            }
        }
        _ => {}
    }
    let identified_at = s.contacts().iter().find(|r| r.classification.identified()).map(|r| r.index);
    let can_advance = s.can_advance();
    let strategy = s.strategy().kind();
    match (s.identified(), can_advance, identified_at) {
        (true, false, Some(at)) => {
            return Status {
                main: format!("Identified: all six uncertainties determined after {}", plural(at, "contact")),
                detail: format!(
                    "{} made ({}). The log below shows P after each one.",
                    plural(s.contacts().len(), "contact"),
                    scenario_words(s, mode)
                ),
            }
        }
        (true, true, _) => {
            return Status {
                main: format!("All six determined after contact {contact}"),
                detail: "The sequence continues with its next move.".to_string(),
            }
        }
        _ => {}
    }
    let open: Vec<&str> = (0..N).filter(|&i| !c.determined[i]).map(|i| SYMBOLS[i]).collect();
    let detail = if !can_advance && s.contacts().len() >= s.max_contacts() {
        format!("The contact limit ({}) is reached. Reset or pick another scenario.", s.max_contacts())
    } else if mode == Mode::Recorded && !can_advance {
        "The recording is done: every contact it holds is filtered.".to_string()
    } else if strategy == StrategyKind::Scripted && can_advance {
        "The next move of the sequence follows.".to_string()
    } else if strategy == StrategyKind::Scripted {
        "The sequence is done. Choose a move by hand, or Reset.".to_string()
    } else {
        format!("Still open: {}. Press Next contact ({}), or pick one yourself.", open.join(", "), strategy.picks())
    };
    Status { main: format!("Contact {contact} done. Known: {}", c.describe()), detail }
}
