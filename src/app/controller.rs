//! The app's controller: one session, the scenario it came from, and what
//! the page shows of it. The page drives the frame loop and forwards clicks
//! and keys here; everything it prints (the status in plain words, the
//! states panel, the move buttons, the contact log) comes back as plain
//! serde structs, decided here and tested natively.
//!
//! Every method that fails leaves the app as it was.

use crate::analysis::consistency::{Check, RunConsistency};
use crate::app::catalogue;
use crate::app::settings::{setting, table};
use crate::draw::traces::Figures;
use crate::error::{Error, Kind, Result};
use crate::filter::estimate::standard_deviations;
use crate::filter::estimator::FilterKind;
use crate::model::moves::{ContactChange, Move};
use crate::model::presets::{Preset, TruthRanges, PAPER_EXPERIMENT_FINAL, TRUTH_STREAM};
use crate::model::rng::Rng;
use crate::model::state::{PartialState, PerState, State, DISPLAY_UNITS, KEYS, N, SYMBOLS};
use crate::report::describe::{describe, Descriptions};
use crate::report::print::{minus, paper_rows, power_of_ten, shown};
use crate::run::csv;
use crate::run::scenario::{ContactResult, ScenarioConfig, ScenarioResult};
use crate::run::session::{ContactReport, Session, Setup};
use crate::run::strategy::StrategyKind;
use serde::Serialize;
use std::collections::BTreeMap;

/// What the page is running.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// The paper's set-up, contacts chosen by a strategy.
    Default,
    Preset(Preset),
    /// A drawn truth, contacts chosen by a strategy.
    RandomTruth,
    /// Recorded wrench data, following the moves that were made.
    Recorded,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Default => "default",
            Mode::Preset(p) => p.name(),
            Mode::RandomTruth => "random-truth",
            Mode::Recorded => "recorded",
        }
    }
}

pub struct App {
    config: ScenarioConfig,
    mode: Mode,
    session: Session,
    truth_draws: u64,
    /// The filters raced against the run's own on its contacts and samples,
    /// each brought level with the run when it is read.
    race: Vec<Racer>,
}

/// One filter of the race: its run, level with the app's, or why it stopped.
#[derive(Clone, Debug)]
pub struct Racer {
    pub filter: FilterKind,
    /// The app's config its run comes from (with this filter in its place).
    config: ScenarioConfig,
    session: Option<Session>,
    /// Why it stopped, and where the app's run stood then.
    stopped: Option<(String, (usize, usize))>,
}

impl Racer {
    pub fn session(&self) -> Option<&Session> {
        self.session.as_ref()
    }
}

/// A line of the race's legend: the filter, its dash, its NIS (and NEES,
/// with a truth) against their 95% bands, or why it stopped.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RaceRow {
    pub filter: &'static str,
    pub label: &'static str,
    pub short: &'static str,
    /// The dash and gap in CSS px; none: solid (the run's own filter, drawn
    /// with its band).
    pub dash: Option<(f64, f64)>,
    /// Its colour in the standard and the projector look, as `#rrggbb`.
    pub colour: [String; 2],
    pub nis: Option<Check>,
    pub nees: Option<Check>,
    /// The estimate of α now, as the states panel prints it.
    pub alpha: String,
    pub stopped: Option<String>,
}

/// A snapshot of what the page shows, every text ready to print.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Snapshot {
    pub mode: &'static str,
    /// The scenario in words: "Paper sequence 1", "random truth, greedy strategy".
    pub scenario: String,
    /// A scripted run plays through by itself.
    pub auto_play: bool,
    /// The contact being filtered, or the last one.
    pub contact: usize,
    pub filtering: bool,
    pub sample: usize,
    pub samples: usize,
    /// The change that led to this contact, as the API writes it.
    pub change: Option<ContactChange>,
    /// What the robot does while that change animates.
    pub doing: Option<&'static str>,
    pub status: Status,
    /// The caption over the scene.
    pub caption: String,
    pub turn_sign: i32,
    /// User units (degrees, metres), for drawing the scene.
    pub truth: Option<PerState<f64>>,
    pub estimate: PerState<f64>,
    pub states: Vec<StateRow>,
    /// The marked moves and what the numbers on the buttons mean.
    pub candidates: String,
    pub moves: Vec<MoveButton>,
    pub combined: Vec<CombinedOption>,
    pub can_next: bool,
    pub can_step: bool,
    pub identified: bool,
    pub contacts_done: usize,
    pub r: f64,
    pub l: f64,
    pub strategy: &'static str,
    pub consistency: Option<ConsistencyLine>,
    /// Undo can take back a contact (there is one after the first).
    pub can_undo: bool,
    /// A sample has been filtered that Back can take back.
    pub can_step_back: bool,
    /// Why the move buttons are off, when they are.
    pub moves_note: Option<&'static str>,
    /// The canvases in words, for screen readers.
    pub descriptions: Descriptions,
    /// While a preset plays the paper's sequence, contacts
    /// `1..=figures_numbered` are the paper's Figs. `first_figure`, … (the
    /// per-contact view's captions).
    pub first_figure: usize,
    pub figures_numbered: usize,
    /// The race's legend, empty when no filter is raced.
    pub race: Vec<RaceRow>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Status {
    pub main: String,
    pub detail: String,
}

/// One row of the states panel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateRow {
    pub key: &'static str,
    pub symbol: &'static str,
    /// The estimate as shown ("5.000"), in `unit`.
    pub estimate: String,
    /// Its standard deviation as shown ("0.012"), in `unit`.
    pub sigma: String,
    /// The unit on screen: "N", "°" or "mm".
    pub unit: &'static str,
    pub standing: crate::analysis::observability::Standing,
    /// "determined", "linked to β, γ", "open".
    pub label: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MoveButton {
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

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CombinedOption {
    pub key: String,
    /// "Tilt + Turn (+21.4)".
    pub label: String,
    pub change: Option<ContactChange>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConsistencyLine {
    /// "NEES 5.8 ✓ · NIS 1.01 ✓ (95% bounds)".
    pub text: String,
    /// The bounds, "NEES 5.83 ∈ [1.24, 14.45], NIS 1.01 ∈ [0.96, 1.04]".
    pub detail: String,
    pub consistent: bool,
}

/// One contact of the log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogEntry {
    /// "Contact 2 — Turn 180°".
    pub title: String,
    /// The move that led to it ("Turn 180°"), `None` for the first contact.
    pub move_label: Option<String>,
    pub reason: String,
    /// The table: a header row, then estimate, σ, truth, status (and the
    /// paper's final estimates after the experiment's last contact).
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// P as the paper prints it, as a text block.
    pub p_text: String,
    /// "Dependencies: α–β (ρ −0.50), …. Moves that would help next: …".
    pub notes: String,
    /// "Consistency (95% bounds): NEES …, NIS …."
    pub checks: String,
    pub result: ContactResult,
}

/// What a shareable link holds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Link {
    pub config: ScenarioConfig,
    pub moves: Vec<ContactChange>,
    /// For each move, whether it was made by hand (else the strategy chose it).
    pub by_hand: Vec<bool>,
    /// The run was on recorded data, which the link does not hold.
    pub recorded: bool,
}

/// A session of `config` with `moves` made again, one contact after the
/// other: by hand, or through the strategy when it would choose the same.
fn replayed(config: &ScenarioConfig, moves: impl IntoIterator<Item = (ContactChange, bool)>) -> Result<Session> {
    let mut session = session_for(config)?;
    for (i, (change, by_hand)) in moves.into_iter().enumerate() {
        session.step(usize::MAX)?;
        let made = if by_hand { session.apply(change) } else { session.redo(change) };
        made.map_err(|e| e.context(&format!("moves[{i}]")))?;
    }
    Ok(session)
}

/// Where a run is: contacts made (the one being filtered included) and
/// samples filtered in the last of them.
fn position(session: &Session) -> (usize, usize) {
    match (session.active(), session.contacts().last()) {
        (Some(a), _) => (a.index, a.next),
        (None, Some(c)) => (c.index, c.samples()),
        (None, None) => (0, 0),
    }
}

/// `session` of the race's `filter` (or a new one) brought to where the
/// app's run of `config` is, `target`, after `changes`: the samples it lacks
/// filtered and the same changes made, or replayed from the start when it
/// went another way or is ahead.
fn level(
    session: Option<Session>,
    filter: FilterKind,
    config: &ScenarioConfig,
    target: (usize, usize),
    changes: &[(ContactChange, bool)],
) -> Result<Session> {
    let same_way = |s: &Session| {
        let made: Vec<Option<&ContactChange>> = s.changes().skip(1).map(|(c, _)| c).collect();
        position(s) <= target && made.iter().zip(changes).all(|(a, (b, _))| *a == Some(b))
    };
    let mut s = match session {
        Some(s) if same_way(&s) => s,
        _ => session_for(&ScenarioConfig { filter: Some(filter), ..config.clone() })?,
    };
    while position(&s).0 < target.0 {
        s.step(usize::MAX)?;
        let (change, by_hand) = changes[position(&s).0 - 1].clone();
        if by_hand { s.apply(change) } else { s.redo(change) }?;
    }
    s.step(target.1 - position(&s).1)?;
    Ok(s)
}

/// The page always keeps the per-sample traces: it draws them.
fn session_for(config: &ScenarioConfig) -> Result<Session> {
    let setup: Setup = ScenarioConfig { record_trace: Some(true), ..config.clone() }.resolve()?;
    Session::new(setup)
}

fn check_text(name: &str, c: &Check) -> String {
    format!("{name} {:.2} {} [{:.2}, {:.2}]", c.value, if c.within { '∈' } else { '∉' }, c.low, c.high)
}

fn consistency_line(c: &RunConsistency) -> ConsistencyLine {
    let mark = |name: &str, k: &Check, digits: usize| {
        format!("{name} {:.digits$} {}", k.value, if k.within { '✓' } else { '✗' })
    };
    let parts: Vec<String> = c.nees.iter().map(|k| mark("NEES", k, 1)).chain([mark("NIS", &c.nis, 2)]).collect();
    let parts = parts.join(" · ");
    let text = if c.consistent { format!("{parts} (95% bounds)") } else { format!("{parts}: the model does not fit") };
    let detail: Vec<String> = c.nees.iter().map(|k| check_text("NEES", k)).chain([check_text("NIS", &c.nis)]).collect();
    ConsistencyLine { text, detail: detail.join(", "), consistent: c.consistent }
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn dependency_text(c: &ContactReport) -> String {
    c.classification
        .dependencies
        .iter()
        .map(|d| format!("{}–{} (ρ {})", SYMBOLS[d.a], SYMBOLS[d.b], minus(format!("{:.2}", d.rho))))
        .collect::<Vec<_>>()
        .join(", ")
}

fn labels(moves: &[Move]) -> String {
    minus(moves.iter().map(Move::label).collect::<Vec<_>>().join(", "))
}

impl App {
    /// The paper's set-up with contacts chosen at random, first contact made.
    pub fn new() -> Result<App> {
        let config = ScenarioConfig { strategy: Some(StrategyKind::Random), ..Default::default() };
        let session = session_for(&config)?;
        Ok(App { config, mode: Mode::Default, session, truth_draws: 0, race: Vec::new() })
    }

    pub fn session(&self) -> &Session {
        &self.session
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Replace the scenario, keeping everything as it was if it fails.
    fn restart(&mut self, config: ScenarioConfig, mode: Mode) -> Result<()> {
        self.session = session_for(&config)?;
        self.config = config;
        self.mode = mode;
        self.advance_race();
        Ok(())
    }

    /// Start one of the paper's presets: "paper-seq1", "paper-seq2", "experiment".
    pub fn load_preset(&mut self, name: &str) -> Result<()> {
        let preset = Preset::ALL.into_iter().find(|p| p.name() == name).ok_or_else(|| {
            Error::new(
                Kind::Type,
                "name",
                format!("unknown preset \"{name}\", expected paper-seq1, paper-seq2 or experiment"),
            )
        })?;
        // A preset brings its own settings, so that it always reproduces its run.
        let config = ScenarioConfig { preset: Some(preset), ..Default::default() };
        self.restart(config, Mode::Preset(preset))
    }

    /// Start again from the first contact with the same scenario and seed.
    pub fn reset(&mut self) -> Result<()> {
        self.restart(self.config.clone(), self.mode)
    }

    /// Every setting, the strategy and the seed back to their defaults: the
    /// app as it opens.
    pub fn reset_all(&mut self) -> Result<()> {
        *self = App::new()?;
        Ok(())
    }

    /// The changes of contact made so far, the one being filtered included,
    /// each with whether it was made by hand.
    fn changes(&self) -> Vec<(ContactChange, bool)> {
        self.session.changes().filter_map(|(change, by_hand)| Some((change?.clone(), by_hand))).collect()
    }

    /// Where the run is: contacts made (the one being filtered included) and
    /// samples filtered in the last of them.
    fn position(&self) -> (usize, usize) {
        position(&self.session)
    }

    /// Race `filters` against the run's own filter (which is left out of
    /// them) on the same contacts and samples; none ends the race.
    pub fn set_race(&mut self, filters: &[FilterKind]) {
        let racers = FilterKind::ALL
            .into_iter()
            .filter(|f| filters.contains(f))
            .map(|filter| Racer { filter, config: ScenarioConfig::default(), session: None, stopped: None })
            .collect();
        self.race = racers;
        self.advance_race();
    }

    /// `f` of the runs of the filters raced (the run's own left out), each
    /// level with the run; `None` for one that stopped.
    pub fn with_race<T>(&self, f: impl FnOnce(&[Option<&Session>]) -> T) -> T {
        let own = self.session.filter_kind();
        let runs: Vec<Option<&Session>> = self.race.iter().filter(|r| r.filter != own).map(Racer::session).collect();
        f(&runs)
    }

    /// Bring the filters raced level with the run (the run's own filter is
    /// skipped while it is one of them): the race's one step, taken by every
    /// method that changes the run, so that reading it replays nothing.
    fn advance_race(&mut self) {
        let own = self.session.filter_kind();
        if !self.race.iter().any(|r| r.filter != own) {
            return;
        }
        let (target, changes) = (self.position(), self.changes());
        for racer in self.race.iter_mut().filter(|r| r.filter != own) {
            if racer.config != self.config {
                (racer.config, racer.session, racer.stopped) = (self.config.clone(), None, None);
            }
            if racer.stopped.as_ref().is_some_and(|(_, at)| *at <= target) {
                continue;
            }
            match level(racer.session.take(), racer.filter, &racer.config, target, &changes) {
                Ok(session) => (racer.session, racer.stopped) = (Some(session), None),
                Err(e) => racer.stopped = Some((e.to_string(), target)),
            }
        }
    }

    /// The race's legend: the run's own filter first, then the others.
    pub fn race_rows(&self) -> Vec<RaceRow> {
        let race = &self.race;
        if race.is_empty() {
            return Vec::new();
        }
        let own = self.session.filter_kind();
        let row = |filter: FilterKind, k: Option<usize>, session: Option<&Session>, stopped: Option<String>| {
            let consistency = session.and_then(Session::consistency);
            let style = |p: &crate::draw::Palette| match k {
                Some(k) => crate::draw::traces::race_style(k, p),
                None => ((0.0, 0.0), p.estimate),
            };
            let hex = |p| {
                let c = style(p).1;
                format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
            };
            RaceRow {
                filter: filter.name(),
                label: filter.label(),
                short: filter.short(),
                dash: k.map(|_| style(&crate::draw::Palette::STANDARD).0),
                colour: [hex(&crate::draw::Palette::STANDARD), hex(&crate::draw::Palette::PROJECTOR)],
                nis: consistency.map(|c| c.nis),
                nees: consistency.and_then(|c| c.nees),
                alpha: session.map_or(String::new(), |s| {
                    let e = s.filter();
                    format!("{} ± {} °", shown(1, e.x[1]), shown(1, standard_deviations(&e.P)[1]))
                }),
                stopped,
            }
        };
        let others = race.iter().filter(|r| r.filter != own);
        std::iter::once(row(own, None, Some(&self.session), None))
            .chain(others.enumerate().map(|(k, r)| row(r.filter, Some(k), r.session(), r.stopped.clone().map(|s| s.0))))
            .collect()
    }

    /// Rebuild the run from its scenario and seed up to an earlier point:
    /// `contacts` contacts made, the last filtered to `samples` (all of them
    /// when that is its length). The same config and moves give the same
    /// session bit for bit.
    fn rebuild(&mut self, contacts: usize, samples: usize) -> Result<()> {
        self.session = self.rebuilt(contacts, samples)?;
        self.advance_race();
        Ok(())
    }

    fn rebuilt(&self, contacts: usize, samples: usize) -> Result<Session> {
        let mut session = replayed(&self.config, self.changes().into_iter().take(contacts.saturating_sub(1)))?;
        session.step(samples)?;
        Ok(session)
    }

    /// The samples each contact has so far (the one being filtered: those
    /// filtered and the next), for the *Inside one sample* slider.
    pub fn samples_made(&self) -> Vec<usize> {
        let finished = self.session.contacts().iter().map(|c| c.samples());
        finished.chain(self.session.active().map(|a| (a.next + 1).min(a.samples.len()))).collect()
    }

    /// Sample `sample` of contact `contact` (1-based) through the literal
    /// equations, for the *Inside one sample* panel; `None`: the next sample
    /// to be filtered, or the last one of a finished run.
    pub fn explain(&self, at: Option<(usize, usize)>) -> Result<crate::report::explain::SampleExplanation> {
        let made = self.samples_made();
        let last = (made.len(), made.last().copied().unwrap_or(0));
        let (contact, sample) = at.unwrap_or(last);
        if !(1..=made.len()).contains(&contact) {
            return Err(Error::range(
                Kind::Range,
                "contact",
                format!("lie in 1..={} (the contacts made)", made.len()),
                contact,
            ));
        }
        if !(1..=made[contact - 1]).contains(&sample) {
            return Err(Error::range(Kind::Range, "sample", format!("lie in 1..={}", made[contact - 1]), sample));
        }
        let next = self.session.active().map(|a| (a.index, a.next + 1));
        let rebuilt;
        let session = if next == Some((contact, sample)) {
            &self.session
        } else {
            rebuilt = self.rebuilt(contact, sample - 1)?;
            &rebuilt
        };
        let ended = || Err(Error::new(Kind::State, "sample", "that sample is not being filtered"));
        session.explain_next().unwrap_or_else(ended)
    }

    /// The traces to draw: the whole run (`None`) or contact `contact`
    /// alone, with the paper's figure numbers while a preset plays the
    /// paper's sequence (a contact made by another move has none).
    pub fn figures(&self, contact: Option<usize>) -> Result<Figures> {
        let made = self.position().0;
        if let Some(k) = contact.filter(|k| !(1..=made).contains(k)) {
            return Err(Error::range(Kind::Range, "contact", format!("lie in 1..={made} (the contacts made)"), k));
        }
        // A contact made by hand leaves the paper's script, and so do the ones after it.
        let (first, numbered) = match self.mode {
            Mode::Preset(p) => (p.first_figure(), self.session.changes().take_while(|&(_, by_hand)| !by_hand).count()),
            _ => (0, 0),
        };
        Ok(Figures { contact, first, numbered })
    }

    /// The 2σ ellipses of the states `pair` and the α, β, γ ellipsoids, for
    /// the prior and after every contact, in the current contact's frame.
    pub fn uncertainty(&self, pair: [usize; 2]) -> Result<crate::report::uncertainty::Uncertainty> {
        crate::report::uncertainty::uncertainty(&self.session, pair)
    }

    /// Take back the last contact: the run as it stood when the one before
    /// it was done. The first contact cannot be taken back (Reset starts it again).
    pub fn undo_contact(&mut self) -> Result<()> {
        let (contacts, _) = self.position();
        if contacts < 2 {
            return Err(Error::new(Kind::State, "", "there is no contact to take back: this is the first"));
        }
        self.rebuild(contacts - 1, usize::MAX)
    }

    /// Take back the last sample filtered, into the contact before when this
    /// one has none yet.
    pub fn step_back(&mut self) -> Result<()> {
        match self.position() {
            (0 | 1, 0) => Err(Error::new(Kind::State, "", "no sample has been filtered yet")),
            (contacts, 0) => {
                let before = self.session.contacts().last().map_or(0, |c| c.samples());
                self.rebuild(contacts - 1, before - 1)
            }
            (contacts, samples) => self.rebuild(contacts, samples - 1),
        }
    }

    /// A new truth drawn within the default ranges (seeded by the seed and
    /// the number of draws so far), contacts chosen by the current strategy
    /// (random when the current one follows a script).
    pub fn randomise_truth(&mut self) -> Result<()> {
        let mut rng = Rng::new(self.config.seed.unwrap_or(0).wrapping_add(self.truth_draws), TRUTH_STREAM);
        let t = TruthRanges::default().draw(&mut rng);
        let truth = PartialState {
            force: Some(t.force),
            alpha_deg: Some(t.alpha_deg),
            beta_deg: Some(t.beta_deg),
            gamma_deg: Some(t.gamma_deg),
            y: Some(t.y),
            z: Some(t.z),
        };
        let strategy = match self.session.strategy().kind() {
            StrategyKind::Scripted => StrategyKind::Random,
            other => other,
        };
        let config = ScenarioConfig {
            preset: None,
            truth: Some(truth),
            strategy: Some(strategy),
            moves: None,
            mismatch: None,
            measurements: None,
            ..self.config.clone()
        };
        self.restart(config, Mode::RandomTruth)?;
        self.truth_draws += 1;
        Ok(())
    }

    /// Change one setting from the text of its input and start again with
    /// it; an error names the setting by its screen label and changes nothing.
    pub fn set_setting(&mut self, name: &str, text: &str) -> Result<()> {
        let s = setting(name)?;
        let config = s.written(&self.config, &self.config.resolve()?, text)?;
        self.restart(config, self.mode).map_err(|e| s.labelled(e))
    }

    /// The text each settings input shows, by setting name; `None` for a
    /// setting that does not apply (noise and samples of recorded data).
    pub fn settings(&self) -> Result<BTreeMap<&'static str, Option<String>>> {
        let setup = self.config.resolve()?;
        // Inserted one by one: `BTreeMap::from` would sort, and bring a sort into the .wasm.
        let mut map = BTreeMap::new();
        for s in table() {
            map.insert(s.entry.name, s.read(&self.config, &setup));
        }
        Ok(map)
    }

    /// Filter up to `n` samples of the current contact; returns how many.
    pub fn step(&mut self, n: usize) -> Result<usize> {
        let done = self.session.step(n)?;
        self.advance_race();
        Ok(done)
    }

    /// Filter the rest of the current contact.
    pub fn finish_contact(&mut self) -> Result<()> {
        self.step(usize::MAX).map(|_| ())
    }

    /// Let the strategy choose the next contact and make it (finishing the
    /// current one first); `false` when it has nothing left to do.
    pub fn next_contact(&mut self) -> Result<bool> {
        self.after_contact(Session::advance)
    }

    /// Finish the contact being filtered, then `make` the next: all of it or,
    /// on an error, nothing. Each step is itself all-or-nothing, so the
    /// session is copied for the undo only when there are two steps.
    fn after_contact<T>(&mut self, make: impl FnOnce(&mut Session) -> Result<T>) -> Result<T> {
        let outcome = if self.session.active().is_none() {
            make(&mut self.session)
        } else {
            let before = self.session.clone();
            let outcome = self.session.step(usize::MAX).and_then(|_| make(&mut self.session));
            if outcome.is_err() {
                self.session = before;
            }
            outcome
        };
        if outcome.is_ok() {
            self.advance_race();
        }
        outcome
    }

    /// Make the next contact with a change chosen by hand (finishing the
    /// current one first). Recorded data follows the moves that were made.
    pub fn apply_move(&mut self, change: ContactChange) -> Result<()> {
        if self.mode == Mode::Recorded {
            return Err(Error::new(
                Kind::State,
                "",
                "recorded data follows the moves that were made with it; Next contact plays the next one",
            ));
        }
        self.after_contact(|s| s.apply(change))
    }

    /// What the page shows now.
    pub fn snapshot(&self) -> Snapshot {
        let s = &self.session;
        let figures = self.figures(None).unwrap_or_default();
        let ekf = s.filter();
        let (c, candidates) = s.classification();
        let (contact, filtering, sample, samples, change, reason) = match (s.active(), s.contacts().last()) {
            (Some(a), _) => (a.index, true, a.next, a.samples.len(), a.change.clone(), a.reason.clone()),
            (None, Some(r)) => (r.index, false, r.samples(), r.samples(), r.change.clone(), r.reason.clone()),
            (None, None) => (0, false, 0, 0, None, String::new()),
        };
        let sd = standard_deviations(&ekf.P);
        let states = (0..N)
            .map(|i| {
                let (standing, label) = c.standing(i);
                StateRow {
                    key: KEYS[i],
                    symbol: SYMBOLS[i],
                    estimate: shown(i, ekf.x[i]),
                    sigma: shown(i, sd[i]),
                    unit: DISPLAY_UNITS[i],
                    standing,
                    label,
                }
            })
            .collect();
        let room = s.contacts().len() + usize::from(filtering) < s.max_contacts() && self.mode != Mode::Recorded;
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
        let mut caption = format!("Contact {contact}{}", if s.turn_sign() < 0.0 { " · peg turned 180°" } else { "" });
        if s.truth().is_none() {
            caption.push_str(" · recorded data: the pose shown is the estimate");
        }
        let geometry = s.geometry();
        Snapshot {
            mode: self.mode.name(),
            scenario: self.scenario_words(),
            auto_play: s.strategy().kind() == StrategyKind::Scripted,
            contact,
            filtering,
            sample,
            samples,
            doing: change.as_ref().map(ContactChange::doing),
            change: change.clone(),
            status: self.status(filtering, contact, sample, samples, change.as_ref(), &reason, &c),
            caption,
            turn_sign: s.turn_sign() as i32,
            truth: s.truth().map(PerState::from_si),
            estimate: PerState::from_si(&ekf.x),
            states,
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
            consistency: s.consistency().as_ref().map(consistency_line),
            can_undo: contact > 1,
            can_step_back: contact > 1 || sample > 0,
            moves_note: (self.mode == Mode::Recorded)
                .then_some("The recording fixed the moves: Next contact plays the next recorded contact."),
            descriptions: describe(s, &c),
            race: self.race_rows(),
            first_figure: figures.first,
            figures_numbered: figures.numbered,
        }
    }

    /// The scenario in words, for the status line.
    fn scenario_words(&self) -> String {
        let strategy = self.session.strategy().kind();
        match self.mode {
            Mode::Preset(p) if strategy == StrategyKind::Scripted => p.label().to_string(),
            Mode::Preset(p) => format!("{}, {} strategy", p.label(), strategy.name()),
            Mode::Recorded => "recorded data".to_string(),
            Mode::RandomTruth => format!("random truth, {} strategy", strategy.name()),
            Mode::Default => format!("the paper’s set-up, {} strategy", strategy.name()),
        }
    }

    /// The status line: what the filter is doing or knows, and what comes next.
    #[allow(clippy::too_many_arguments)]
    fn status(
        &self,
        filtering: bool,
        contact: usize,
        sample: usize,
        samples: usize,
        change: Option<&ContactChange>,
        reason: &str,
        c: &crate::analysis::observability::Classification,
    ) -> Status {
        let s = &self.session;
        let what = change.map_or("first contact".to_string(), |c| minus(c.label()));
        if filtering {
            return Status {
                main: format!("Contact {contact}: {what} — filtering sample {sample} of {samples}"),
                detail: minus(reason),
            };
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
                        self.scenario_words()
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
        } else if self.mode == Mode::Recorded && !can_advance {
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

    /// The scenario as `runScenario` would take it, without its truth: the
    /// base of a Monte Carlo batch.
    pub fn scenario_config(&self) -> ScenarioConfig {
        ScenarioConfig { truth: None, ..self.config.clone() }
    }

    /// Run recorded wrench data, `{ measurements, moves }` as `runScenario`
    /// takes them, keeping the current prior, geometry, tolerances and R.
    pub fn load_recorded(&mut self, given: ScenarioConfig) -> Result<()> {
        let ScenarioConfig { measurements, moves, .. } = given;
        if measurements.is_none() {
            return Err(Error::new(Kind::Type, "measurements", "recorded data needs its measurements"));
        }
        let config = ScenarioConfig {
            measurements,
            moves,
            preset: None,
            truth: None,
            strategy: None,
            noise_sigma: None,
            samples_per_contact: None,
            mismatch: None,
            ..self.config.clone()
        };
        self.restart(config, Mode::Recorded)
    }

    /// The run as `runScenario` returns it, with the per-sample traces.
    pub fn result(&self) -> ScenarioResult {
        ScenarioResult::of(&self.session, true)
    }

    pub fn readings_csv(&self) -> String {
        csv::readings_csv(&self.session)
    }

    pub fn traces_csv(&self) -> String {
        csv::traces_csv(&self.session)
    }

    pub fn covariance_csv(&self) -> String {
        csv::covariance_csv(&self.session)
    }

    /// What a shareable link holds: the scenario (without recorded data) and
    /// the changes of contact made so far.
    pub fn link_state(&self) -> Link {
        Link {
            config: ScenarioConfig { measurements: None, ..self.config.clone() },
            moves: self.session.contacts().iter().filter_map(|c| c.change.clone()).collect(),
            by_hand: self.session.contacts().iter().filter(|c| c.change.is_some()).map(|c| c.by_hand).collect(),
            recorded: self.mode == Mode::Recorded,
        }
    }

    /// Open a shared link: start `config` and make `moves` again, one
    /// contact after the other, each by hand where `by_hand` says so (else
    /// through the strategy when it would choose it). Fails as a whole,
    /// leaving the app as it was.
    pub fn replay(&mut self, config: ScenarioConfig, moves: Vec<ContactChange>, by_hand: &[bool]) -> Result<()> {
        let hand = |i: usize| by_hand.get(i) == Some(&true);
        let session = replayed(&config, moves.into_iter().enumerate().map(|(i, change)| (change, hand(i))))?;
        let mode = match config.preset {
            _ if config.measurements.is_some() => Mode::Recorded,
            _ if config.truth.is_some() => Mode::RandomTruth,
            Some(p) => Mode::Preset(p),
            None => Mode::Default,
        };
        self.session = session;
        self.config = config;
        self.mode = mode;
        self.advance_race();
        Ok(())
    }

    /// Every finished contact, for the contact log.
    pub fn log(&self) -> Vec<LogEntry> {
        let contacts = self.session.contacts();
        let header: Vec<String> = std::iter::once(String::new())
            .chain((0..N).map(|i| format!("{} ({})", SYMBOLS[i], DISPLAY_UNITS[i])))
            .collect();
        contacts
            .iter()
            .map(|c| {
                let row = |name: &str, values: &State| {
                    std::iter::once(name.to_string()).chain((0..N).map(|i| shown(i, values[i]))).collect::<Vec<_>>()
                };
                let mut rows = vec![row("estimate", &c.x), row("σ", &standard_deviations(&c.P))];
                rows.extend(c.truth.map(|t| row("truth", &t)));
                rows.push(
                    std::iter::once("status".to_string())
                        .chain(
                            c.classification
                                .determined
                                .iter()
                                .map(|&d| if d { "determined" } else { "open" }.to_string()),
                        )
                        .collect(),
                );
                let last = c.index == contacts.len();
                if last && self.mode == Mode::Preset(Preset::Experiment) {
                    rows.push(row("paper’s final", &PAPER_EXPERIMENT_FINAL.to_si()));
                }
                let (k, p_rows) = paper_rows(&c.P);
                let factor = if k == 0 { String::new() } else { format!("  × {}", power_of_ten(k)) };
                let mut p_text =
                    format!("P{factor}\n{}\n", SYMBOLS.iter().map(|s| format!("{s:>9}")).collect::<String>());
                let printed: Vec<String> =
                    p_rows.iter().map(|r| r.iter().map(|v| format!("{:>9}", minus(v.as_str()))).collect()).collect();
                p_text.push_str(&printed.join("\n"));
                let deps = dependency_text(c);
                let mut notes = if deps.is_empty() { String::new() } else { format!("Dependencies: {deps}. ") };
                notes.push_str(&if c.candidates.is_empty() {
                    "Everything determined.".to_string()
                } else {
                    format!("Moves that would help next: {}.", labels(&c.candidates))
                });
                let result = ContactResult::of(c, self.session.tolerance(), false);
                let checks: Vec<String> =
                    result.nees.iter().map(|k| check_text("NEES", k)).chain([check_text("NIS", &result.nis)]).collect();
                let move_label = c.change.as_ref().map(|ch| minus(ch.label()));
                LogEntry {
                    title: format!("Contact {} — {}", c.index, move_label.as_deref().unwrap_or("First contact")),
                    move_label,
                    reason: minus(c.reason.as_str()),
                    header: header.clone(),
                    rows,
                    p_text,
                    notes,
                    checks: format!("Consistency (95% bounds): {}.", checks.join(", ")),
                    result,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::state::F;

    #[test]
    fn the_default_app_has_made_its_first_contact() {
        let app = App::new().unwrap();
        let s = app.snapshot();
        assert!(s.filtering);
        assert_eq!((s.contact, s.sample, s.samples), (1, 0, 200));
        assert_eq!(s.states[F].symbol, "F");
        assert!(s.status.main.starts_with("Contact 1: first contact — filtering sample 0 of 200"));
    }
}
