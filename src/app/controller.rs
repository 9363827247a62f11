//! The app's controller: one session, the scenario it came from, and what
//! the page shows of it. The page drives the frame loop and forwards clicks
//! and keys here; everything it prints (the status in plain words, the
//! states panel, the move buttons, the contact log: [`crate::app::snapshot`],
//! [`crate::app::log`]) comes back as plain serde structs, decided here and
//! tested natively.
//!
//! Every method that fails leaves the app as it was.

use crate::app::log::{log, LogEntry};
use crate::app::race::{Race, RaceRow};
use crate::app::replay::{played_out, position, replayed, session_for};
use crate::app::settings::{setting, table};
use crate::app::snapshot::{contact_view, snapshot, Mode, Snapshot};
use crate::draw::traces::Figures;
use crate::error::{Error, Kind, Result};
use crate::filter::estimator::FilterKind;
use crate::model::moves::ContactChange;
use crate::model::presets::{Preset, TruthRanges, TRUTH_STREAM};
use crate::model::rng::Rng;
use crate::model::state::PartialState;
use crate::report::describe::Point;
use crate::report::lesson::{lesson, Lesson};
use crate::run::config::ScenarioConfig;
use crate::run::csv;
use crate::run::scenario::ScenarioResult;
use crate::run::session::Session;
use crate::run::strategy::StrategyKind;
use serde::Serialize;
use std::collections::BTreeMap;

/// The app's controller: the session, its settings, moves, undo, links and the race; every decision the page shows.
#[derive(Clone)]
pub struct App {
    config: ScenarioConfig,
    mode: Mode,
    session: Session,
    truth_draws: u64,
    /// The filters raced against the run's own on its contacts and samples,
    /// each brought level with the run by every change to it.
    race: Race,
    /// The moves of the run the lesson tells, each with whether it was made
    /// by hand; `None` before a lesson is asked for.
    lesson: Option<Vec<(ContactChange, bool)>>,
}

/// The greedy strategy's round on a challenge's truth and noise.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GreedyRound {
    /// The contacts it needs to determine every state; `None` when it does
    /// not within the contact limit.
    pub contacts: Option<usize>,
    /// Its moves after the first contact, in order, as the page labels
    /// them ("Turn 180°", "Reverse sliding").
    pub moves: Vec<String>,
}

/// What a shareable link holds.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Link {
    /// The scenario, as `runScenario` takes it, without its truth.
    pub config: ScenarioConfig,
    /// The moves made after the first contact, in order.
    pub moves: Vec<ContactChange>,
    /// For each move, whether it was made by hand (else the strategy chose it).
    pub by_hand: Vec<bool>,
    /// The run was on recorded data, which the link does not hold.
    pub recorded: bool,
}

impl App {
    /// The paper's set-up with contacts chosen at random, first contact made.
    pub fn new() -> Result<App> {
        let config = ScenarioConfig { strategy: Some(StrategyKind::Random), ..Default::default() };
        let session = session_for(&config)?;
        Ok(App { config, mode: Mode::Default, session, truth_draws: 0, race: Race::default(), lesson: None })
    }

    /// The running session.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// What the app is running: a preset, the default set-up or recorded data.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Replace the scenario, keeping everything as it was if it fails.
    fn restart(&mut self, config: ScenarioConfig, mode: Mode) -> Result<()> {
        self.session = session_for(&config)?;
        self.config = config;
        self.mode = mode;
        self.lesson = None;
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
        changes_of(&self.session)
    }

    /// Where the run is: contacts made (the one being filtered included) and
    /// samples filtered in the last of them.
    fn position(&self) -> (usize, usize) {
        position(&self.session)
    }

    /// Race `filters` against the run's own filter (which is left out of
    /// them) on the same contacts and samples; none ends the race.
    pub fn set_race(&mut self, filters: &[FilterKind]) {
        self.race = Race::of(filters);
        self.advance_race();
    }

    /// `f` of the runs of the filters raced (the run's own left out), each
    /// level with the run; `None` for one that stopped.
    pub fn with_race<T>(&self, f: impl FnOnce(&[Option<&Session>]) -> T) -> T {
        f(&self.race.sessions(self.session.filter_kind()))
    }

    /// Bring the filters raced level with the run: the race's one step,
    /// taken by every method that changes the run, so that reading it
    /// replays nothing.
    fn advance_race(&mut self) {
        let own = self.session.filter_kind();
        if self.race.racing(own) {
            let (target, changes) = (self.position(), self.changes());
            self.race.advance(own, &self.config, target, &changes);
        }
    }

    /// The race's legend: the run's own filter first, then the others.
    pub fn race_rows(&self) -> Vec<RaceRow> {
        self.race.rows(self.session.filter_kind(), &self.session)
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
        let (first, numbered) = match self.paper_sequence() {
            Some(p) => (p.first_figure(), self.session.changes().take_while(|&(_, by_hand)| !by_hand).count()),
            None => (0, 0),
        };
        Ok(Figures { contact, first, numbered })
    }

    /// The preset whose sequence the run follows, for the paper's figures
    /// and printed P: none where its script was given other moves.
    fn paper_sequence(&self) -> Option<Preset> {
        match self.mode {
            Mode::Preset(p) if self.config.moves.as_ref().is_none_or(|m| *m == p.values().moves) => Some(p),
            _ => None,
        }
    }

    /// The 2σ ellipses of the states `pair` and the α, β, γ ellipsoids, for
    /// the prior and after every contact, in the current contact's frame; or,
    /// `at` a finished contact, as they stood right after it.
    pub fn uncertainty(&self, pair: [usize; 2], at: Option<usize>) -> Result<crate::report::uncertainty::Uncertainty> {
        crate::report::uncertainty::uncertainty(&self.session, pair, at)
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
        let truth = drawn_truth(&mut rng);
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
            tare: None,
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
        snapshot(&self.session, self.mode, self.figures(None).unwrap_or_default(), self.race_rows())
    }

    /// The run right after its finished contact `k` (1-based).
    fn after(&self, k: usize) -> Result<Point<'_>> {
        Point::after(&self.session, k).ok_or_else(|| {
            let done = self.session.contacts().len();
            Error::range(Kind::Range, "contact", format!("lie in 1..={done} (the contacts finished)"), k)
        })
    }

    /// What the page shows now, its scene, states, consistency line and
    /// descriptions as they stood right after the finished contact `k`
    /// (1-based), for *Per contact*.
    pub fn snapshot_after(&self, k: usize) -> Result<Snapshot> {
        Ok(self.snapshot().showing(contact_view(&self.session, &self.after(k)?)))
    }

    /// P right after the finished contact `k` (1-based), or now (`None`).
    pub fn covariance(&self, k: Option<usize>) -> Result<crate::model::state::Covariance> {
        k.map_or(Ok(self.session.filter().P), |k| Ok(self.after(k)?.P))
    }

    /// The scenario as `runScenario` would take it, without its truth: the
    /// base of a Monte Carlo batch.
    pub fn scenario_config(&self) -> ScenarioConfig {
        ScenarioConfig { truth: None, ..self.config.clone() }
    }

    /// Run recorded wrench data, `{ measurements, moves, tare, gate,
    /// sample_period_s }` as `runScenario` takes them, keeping the current
    /// prior, geometry, tolerances and R.
    pub fn load_recorded(&mut self, given: ScenarioConfig) -> Result<()> {
        let ScenarioConfig { measurements, moves, tare, gate, sample_period_s, .. } = given;
        if measurements.is_none() {
            return Err(Error::new(Kind::Type, "measurements", "recorded data needs its measurements"));
        }
        let config = ScenarioConfig {
            measurements,
            moves,
            tare,
            gate,
            sample_period_s: sample_period_s.or(self.config.sample_period_s),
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

    /// The samples of every contact as a CSV file (N and N·m).
    pub fn readings_csv(&self) -> String {
        csv::readings_csv(&self.session)
    }

    /// The per-sample estimates and σ as a CSV file, in user units.
    pub fn traces_csv(&self) -> String {
        csv::traces_csv(&self.session)
    }

    /// Each contact's P as a CSV file, in SI units.
    pub fn covariance_csv(&self) -> String {
        csv::covariance_csv(&self.session)
    }

    /// What a shareable link holds: the scenario (without recorded data) and
    /// the changes of contact made so far.
    pub fn link_state(&self) -> Link {
        Link {
            config: ScenarioConfig { measurements: None, tare: None, ..self.config.clone() },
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

    /// The current run told as a lesson, step by step: the scenario from its
    /// first contact, the moves made so far, and then the strategy's (or the
    /// script's) to the end. The app's run is not changed; [`App::lesson_at`]
    /// then puts it at a step.
    pub fn lesson(&mut self) -> Result<Lesson> {
        let finished = played_out(&self.config, self.changes())?;
        let moves = changes_of(&finished);
        let preset = self.paper_sequence();
        let scripted = if preset.is_some() { moves.iter().take_while(|(_, by_hand)| !by_hand).count() } else { 0 };
        self.lesson = Some(moves);
        Ok(lesson(&finished, preset, scripted))
    }

    /// The run at a lesson's step: `contacts` contacts filtered (0: the first
    /// made and none of its samples), the lesson's moves made.
    pub fn lesson_at(&mut self, contacts: usize) -> Result<()> {
        let moves = self.lesson.as_ref().ok_or_else(|| Error::new(Kind::State, "", "no lesson has been asked for"))?;
        if contacts > moves.len() + 1 {
            return Err(Error::range(Kind::Range, "contacts", format!("lie in 0..={}", moves.len() + 1), contacts));
        }
        let mut session = replayed(&self.config, moves.iter().take(contacts.saturating_sub(1)).cloned())?;
        if contacts > 0 {
            session.step(usize::MAX)?;
        }
        self.session = session;
        self.advance_race();
        Ok(())
    }

    /// Start round `round` of the challenge `seed`: a truth drawn from them
    /// (as Randomise truth draws one), the noise of `seed`, moves chosen by
    /// hand. The same seed and round give every student the same run.
    pub fn start_challenge(&mut self, seed: u64, round: usize) -> Result<()> {
        let mut rng = Rng::new(seed.wrapping_add(round as u64), TRUTH_STREAM);
        let config = ScenarioConfig {
            seed: Some(seed.wrapping_add(round as u64)),
            truth: Some(drawn_truth(&mut rng)),
            strategy: Some(StrategyKind::Greedy),
            ..Default::default()
        };
        self.restart(config, Mode::RandomTruth)
    }

    /// What the greedy strategy does with the current scenario, on the same
    /// truth and noise: the moves it makes and the contacts it needs to
    /// determine every state.
    pub fn greedy_round(&self) -> Result<GreedyRound> {
        let config = ScenarioConfig { strategy: Some(StrategyKind::Greedy), moves: None, ..self.config.clone() };
        let finished = played_out(&config, Vec::new())?;
        let moves = finished.contacts().iter().filter_map(|c| c.change.as_ref().map(ContactChange::label)).collect();
        Ok(GreedyRound { contacts: finished.identified().then(|| finished.contacts().len()), moves })
    }

    /// Every finished contact, for the contact log.
    pub fn log(&self) -> Vec<LogEntry> {
        log(&self.session, self.mode == Mode::Preset(Preset::Experiment))
    }
}

/// The changes of contact `session` has made, the one being filtered
/// included, each with whether it was made by hand.
#[inline(never)] // one copy for its several callers: the .wasm budget
fn changes_of(session: &Session) -> Vec<(ContactChange, bool)> {
    session.changes().filter_map(|(change, by_hand)| Some((change?.clone(), by_hand))).collect()
}

/// A truth drawn within the default ranges.
fn drawn_truth(rng: &mut Rng) -> PartialState {
    let t = TruthRanges::default().draw(rng);
    PartialState {
        force: Some(t.force),
        alpha_deg: Some(t.alpha_deg),
        beta_deg: Some(t.beta_deg),
        gamma_deg: Some(t.gamma_deg),
        y: Some(t.y),
        z: Some(t.z),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::state::F;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
