//! The handle the page holds: one session and the scenario it came from.
//! The page drives the frame loop and calls in to step the filter, make
//! contacts, read a small snapshot and draw the charts.
//!
//! Every method that fails leaves the app as it was.

use super::to_js;
use crate::consistency::RunConsistency;
use crate::csv;
use crate::draw::{self, heatmap::View};
use crate::model::Geometry;
use crate::moves::{ContactChange, Move};
use crate::presets::{Preset, TruthRanges, PAPER_EXPERIMENT_FINAL, TRUTH_STREAM};
use crate::print::paper_rows;
use crate::rng::Rng;
use crate::scenario::{ContactResult, DependencyResult, ScenarioConfig, ScenarioResult};
use crate::session::{standard_deviations, Data, Session, Setup};
use crate::state::{PartialState, PerState, KEYS};
use crate::strategy::StrategyKind;
use plotters::prelude::IntoDrawingArea;
use plotters_canvas::CanvasBackend;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// What the page is running.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// The paper's set-up, contacts chosen by the random strategy.
    Random,
    Preset(Preset),
    /// A drawn truth, contacts chosen by the random strategy.
    RandomTruth,
    /// Recorded wrench data, following the moves that were made.
    Recorded,
}

impl Mode {
    fn label(self) -> &'static str {
        match self {
            Mode::Random => "Random contacts",
            Mode::Preset(Preset::PaperSeq1) => "Paper sequence 1",
            Mode::Preset(Preset::PaperSeq2) => "Paper sequence 2",
            Mode::Preset(Preset::Experiment) => "Experiment",
            Mode::RandomTruth => "Random truth",
            Mode::Recorded => "Recorded data",
        }
    }
}

#[wasm_bindgen]
pub struct App {
    config: ScenarioConfig,
    mode: Mode,
    session: Session,
    truth_draws: u64,
}

/// A snapshot for the page, in user units (degrees, metres).
#[derive(Serialize)]
struct Snapshot {
    mode: &'static str,
    scripted: bool,
    /// The contact being filtered, or the last one.
    contact: usize,
    filtering: bool,
    sample: usize,
    samples: usize,
    change: Option<String>,
    reason: String,
    turn_sign: i32,
    truth: Option<PerState<f64>>,
    estimate: PerState<f64>,
    std: PerState<f64>,
    prior_std: PerState<f64>,
    tolerance: PerState<f64>,
    /// What the current P says, live while filtering.
    determined: PerState<bool>,
    dependencies: Vec<DependencyResult>,
    candidates: Vec<String>,
    /// Which hand-chosen moves would excite an undetermined state.
    excites: Excites,
    tilt_now: Option<f64>,
    identified: bool,
    identified_at: Option<usize>,
    can_advance: bool,
    contacts_done: usize,
    max_contacts: usize,
    r: f64,
    l: f64,
    strategy: &'static str,
    /// The greedy strategy's predicted gain for each candidate change.
    gains: Vec<Gain>,
    consistency: Option<RunConsistency>,
}

#[derive(Serialize)]
struct Gain {
    /// The name `apply_move` takes: "turn+reverse".
    moves: String,
    label: String,
    nats: f64,
}

#[derive(Serialize)]
struct Excites {
    turn: bool,
    tilt: bool,
    reverse: bool,
}

/// One contact of the log: the result as `runScenario` gives it, its move's
/// label, and P printed as the paper prints it.
#[derive(Serialize)]
struct LogEntry {
    label: String,
    /// The moves that would excite what the contact left open, as labels.
    candidates: Vec<String>,
    result: ContactResult,
    /// The power of ten P is printed in, as "× 10⁻⁴", or empty.
    p_factor: String,
    p_rows: Vec<Vec<String>>,
}

#[derive(Serialize)]
struct Log {
    contacts: Vec<LogEntry>,
    /// The paper's final experimental estimates, when running the experiment.
    paper_final: Option<PerState<f64>>,
}

/// The values the settings inputs show.
#[derive(Serialize)]
struct Settings {
    seed: u64,
    tilt_deg: f64,
    /// `None` for recorded data, which has no simulated noise.
    noise_force: Option<f64>,
    noise_moment: Option<f64>,
    prior_angle_deg: f64,
    prior_offset_mm: f64,
    r_mm: f64,
    l_mm: f64,
    initial_force: f64,
    initial_alpha_deg: f64,
    initial_beta_deg: f64,
    initial_gamma_deg: f64,
    samples: Option<usize>,
    covariance_update: &'static str,
    strategy: &'static str,
}

fn err(message: impl AsRef<str>) -> JsError {
    JsError::new(message.as_ref())
}

fn number(label: &str, text: &str) -> Result<f64, JsError> {
    let v: f64 = text.trim().parse().map_err(|_| err(format!("{label}: \"{}\" is not a number", text.trim())))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(format!("{label}: expected a finite number, got {v}")))
    }
}

fn whole(label: &str, text: &str) -> Result<u64, JsError> {
    let v = number(label, text)?;
    if v >= 0.0 && v.fract() == 0.0 && v <= 9_007_199_254_740_991.0 {
        Ok(v as u64)
    } else {
        Err(err(format!("{label}: expected a whole number ≥ 0, got {v}")))
    }
}

/// The page always keeps the per-sample traces: it draws them.
fn session_for(config: &ScenarioConfig) -> Result<Session, JsError> {
    let setup = Setup { record_trace: true, ..config.resolve().map_err(err)? };
    Session::new(setup).map_err(err)
}

impl App {
    /// Replace the scenario, keeping everything as it was if it fails.
    fn restart(&mut self, config: ScenarioConfig, mode: Mode) -> Result<(), JsError> {
        self.session = session_for(&config)?;
        self.config = config;
        self.mode = mode;
        Ok(())
    }
}

#[wasm_bindgen]
impl App {
    /// The paper's set-up with contacts chosen at random, first contact made.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<App, JsError> {
        let config = ScenarioConfig { strategy: Some(StrategyKind::Random), ..Default::default() };
        let session = session_for(&config)?;
        Ok(App { config, mode: Mode::Random, session, truth_draws: 0 })
    }

    /// Start one of the paper's presets: "paper-seq1", "paper-seq2", "experiment".
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsError> {
        let preset = Preset::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| err(format!("unknown preset \"{name}\", expected paper-seq1, paper-seq2 or experiment")))?;
        let config = ScenarioConfig {
            preset: Some(preset),
            truth: None,
            strategy: None,
            moves: None,
            mismatch: None,
            ..self.config.clone()
        };
        self.restart(config, Mode::Preset(preset))
    }

    /// Start again from the first contact with the same scenario and seed.
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.restart(self.config.clone(), self.mode)
    }

    /// A new truth drawn within the default ranges (seeded by the seed and
    /// the number of draws so far), contacts chosen at random.
    pub fn randomise_truth(&mut self) -> Result<(), JsError> {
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
        let config = ScenarioConfig {
            preset: None,
            truth: Some(truth),
            strategy: Some(StrategyKind::Random),
            moves: None,
            mismatch: None,
            ..self.config.clone()
        };
        self.restart(config, Mode::RandomTruth)?;
        self.truth_draws += 1;
        Ok(())
    }

    /// Change one setting from the text of its input and start again with
    /// it; an error names what is wrong and changes nothing.
    pub fn set_setting(&mut self, name: &str, text: &str) -> Result<(), JsError> {
        let mut config = self.config.clone();
        let current = config.resolve().map_err(err)?;
        let noise = match &current.data {
            Data::Simulated { sim, .. } => sim.noise_sigma,
            Data::Recorded { .. } => return Err(err("recorded data has no simulated noise")),
        };
        match name {
            "seed" => config.seed = Some(whole("seed", text)?),
            "tilt_deg" => config.tilt_deg = Some(number("Δα", text)?),
            "noise_force" => {
                let v = number("force noise σ", text)?;
                config.noise_sigma = Some([v, v, v, noise[3], noise[4], noise[5]]);
            }
            "noise_moment" => {
                let v = number("moment noise σ", text)?;
                config.noise_sigma = Some([noise[0], noise[1], noise[2], v, v, v]);
            }
            "prior_angle_deg" => {
                let v = number("prior σ of the angles", text)?;
                let p = config.prior_sigma.unwrap_or_default();
                config.prior_sigma =
                    Some(PartialState { alpha_deg: Some(v), beta_deg: Some(v), gamma_deg: Some(v), ..p });
            }
            "prior_offset_mm" => {
                let v = number("prior σ of y and z", text)? / 1000.0;
                let p = config.prior_sigma.unwrap_or_default();
                config.prior_sigma = Some(PartialState { y: Some(v), z: Some(v), ..p });
            }
            "samples" => config.samples_per_contact = Some(whole("samples per contact", text)? as usize),
            "r_mm" | "l_mm" => {
                let label = if name == "r_mm" { "peg radius r" } else { "sensor-to-contact distance L" };
                let mm = number(label, text)?;
                if mm <= 0.0 {
                    return Err(err(format!("{label}: expected a length > 0 mm, got {mm}")));
                }
                let v = mm / 1000.0;
                let g = config.geometry.unwrap_or_default();
                config.geometry = Some(if name == "r_mm" { Geometry { r: v, ..g } } else { Geometry { l: v, ..g } });
            }
            "initial_force" | "initial_alpha_deg" | "initial_beta_deg" | "initial_gamma_deg" => {
                let v = Some(number(&format!("initial {}", &name["initial_".len()..]), text)?);
                let p = config.initial.unwrap_or_default();
                config.initial = Some(match name {
                    "initial_force" => PartialState { force: v, ..p },
                    "initial_alpha_deg" => PartialState { alpha_deg: v, ..p },
                    "initial_beta_deg" => PartialState { beta_deg: v, ..p },
                    _ => PartialState { gamma_deg: v, ..p },
                });
            }
            "strategy" => {
                config.strategy = Some(
                    StrategyKind::CHOOSING
                        .into_iter()
                        .chain([StrategyKind::Scripted])
                        .find(|k| k.name() == text)
                        .ok_or_else(|| {
                            err(format!("strategy: expected random, greedy, eigen or scripted, got \"{text}\""))
                        })?,
                )
            }
            "covariance_update" => {
                config.covariance_update = Some(match text {
                    "joseph" => crate::ekf::CovarianceUpdate::Joseph,
                    "standard" => crate::ekf::CovarianceUpdate::Standard,
                    other => {
                        return Err(err(format!("covariance update: expected joseph or standard, got \"{other}\"")))
                    }
                })
            }
            other => return Err(err(format!("unknown setting \"{other}\""))),
        }
        self.restart(config, self.mode)
    }

    /// The values the settings inputs show.
    pub fn settings(&self) -> Result<JsValue, JsError> {
        let setup = self.config.resolve().map_err(err)?;
        let (noise, samples) = match &setup.data {
            Data::Simulated { sim, .. } => (Some(sim.noise_sigma), Some(sim.samples_per_contact)),
            Data::Recorded { .. } => (None, None),
        };
        to_js(&Settings {
            seed: self.config.seed.unwrap_or(0),
            tilt_deg: setup.tilt_deg,
            noise_force: noise.map(|n| n[0]),
            noise_moment: noise.map(|n| n[3]),
            prior_angle_deg: setup.prior_sigma[1].to_degrees(),
            prior_offset_mm: setup.prior_sigma[4] * 1000.0,
            r_mm: setup.geometry.r * 1000.0,
            l_mm: setup.geometry.l * 1000.0,
            initial_force: setup.initial[0],
            initial_alpha_deg: setup.initial[1].to_degrees(),
            initial_beta_deg: setup.initial[2].to_degrees(),
            initial_gamma_deg: setup.initial[3].to_degrees(),
            samples,
            covariance_update: match setup.form {
                crate::ekf::CovarianceUpdate::Joseph => "joseph",
                crate::ekf::CovarianceUpdate::Standard => "standard",
            },
            strategy: setup.strategy.kind().name(),
        })
    }

    /// Filter up to `n` samples of the current contact; returns how many.
    pub fn step(&mut self, n: u32) -> Result<u32, JsError> {
        self.session.step(n as usize).map(|k| k as u32).map_err(err)
    }

    /// Filter the rest of the current contact.
    pub fn finish_contact(&mut self) -> Result<(), JsError> {
        self.session.step(usize::MAX).map(|_| ()).map_err(err)
    }

    /// Let the strategy choose the next contact and make it; `false` when it
    /// has nothing left to do.
    pub fn next_contact(&mut self) -> Result<bool, JsError> {
        self.session.advance().map_err(err)
    }

    /// Make the next contact with moves chosen by hand: "turn", "tilt",
    /// "reverse", or several joined by "+". The tilt takes Δα with the sign
    /// that keeps the estimated α in band.
    pub fn apply_move(&mut self, name: &str) -> Result<(), JsError> {
        let mut moves = Vec::new();
        for part in name.split('+') {
            moves.push(match part.trim() {
                "turn" => Move::Turn,
                "reverse" => Move::Reverse,
                "tilt" => Move::Tilt {
                    delta_deg: self
                        .session
                        .tilt_now()
                        .ok_or_else(|| err("no tilt of Δα keeps the estimated α within [5°, 85°]"))?,
                },
                other => return Err(err(format!("unknown move \"{other}\", expected turn, tilt or reverse"))),
            });
        }
        self.session.apply(ContactChange(moves)).map_err(err)
    }

    /// A snapshot of what the page shows.
    pub fn state(&self) -> Result<JsValue, JsError> {
        let s = &self.session;
        let ekf = s.filter();
        let (c, candidates) = s.classification();
        let (contact, filtering, sample, samples, change, reason) = match (s.active(), s.contacts().last()) {
            (Some(a), _) => (a.index, true, a.next, a.samples.len(), a.change.as_ref(), a.reason.clone()),
            (None, Some(r)) => (r.index, false, r.samples(), r.samples(), r.change.as_ref(), r.reason.clone()),
            (None, None) => (0, false, 0, 0, None, String::new()),
        };
        let geometry = s.geometry();
        to_js(&Snapshot {
            mode: self.mode.label(),
            scripted: s.strategy().kind() == StrategyKind::Scripted,
            contact,
            filtering,
            sample,
            samples,
            change: change.map(ContactChange::label),
            reason,
            turn_sign: s.turn_sign() as i32,
            truth: s.truth().map(PerState::from_si),
            estimate: PerState::from_si(&ekf.x),
            std: PerState::from_si(&standard_deviations(&ekf.P)),
            prior_std: PerState::from_si(s.prior_sigma()),
            tolerance: PerState::from_si(s.tolerance()),
            determined: PerState::from_array(c.determined),
            dependencies: c
                .dependencies
                .iter()
                .map(|d| DependencyResult { a: KEYS[d.a], b: KEYS[d.b], rho: d.rho })
                .collect(),
            candidates: candidates.iter().map(Move::label).collect(),
            excites: Excites {
                turn: candidates.contains(&Move::Turn),
                tilt: candidates.iter().any(|m| matches!(m, Move::Tilt { .. })),
                reverse: candidates.contains(&Move::Reverse),
            },
            tilt_now: s.tilt_now(),
            identified: !filtering && s.identified(),
            identified_at: s.contacts().iter().find(|r| r.classification.identified()).map(|r| r.index),
            can_advance: s.can_advance(),
            contacts_done: s.contacts().len(),
            max_contacts: s.max_contacts(),
            r: geometry.r,
            l: geometry.l,
            strategy: s.strategy().kind().name(),
            gains: s
                .predicted_gains()
                .into_iter()
                .map(|(c, nats)| Gain { moves: c.words().to_lowercase(), label: c.label(), nats })
                .collect(),
            consistency: s.consistency(),
        })
    }

    /// The scenario as `runScenario` would take it, without its truth: the
    /// base of a Monte Carlo batch.
    pub fn scenario_config(&self) -> Result<JsValue, JsError> {
        to_js(&ScenarioConfig { truth: None, ..self.config.clone() })
    }

    /// Run recorded wrench data, `{ measurements, moves }` as `runScenario`
    /// takes them (`measurements` as `parseWrenchCsv` gives them, `moves` the
    /// moves that preceded contacts 2, 3, …), keeping the current prior,
    /// geometry and tolerances.
    pub fn load_recorded(&mut self, recorded: JsValue) -> Result<(), JsError> {
        let given = super::read_config(recorded)?;
        let config = ScenarioConfig {
            measurements: given.measurements,
            moves: given.moves,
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
    pub fn result(&self) -> Result<JsValue, JsError> {
        to_js(&ScenarioResult::of(&self.session, true))
    }

    /// The readings of every contact as a wrench CSV file.
    pub fn readings_csv(&self) -> String {
        csv::readings_csv(&self.session)
    }

    /// The estimate and σ after every sample, as CSV.
    pub fn traces_csv(&self) -> String {
        csv::traces_csv(&self.session)
    }

    /// Each contact's P, as CSV.
    pub fn covariance_csv(&self) -> String {
        csv::covariance_csv(&self.session)
    }

    /// What a shareable link holds: the scenario (without recorded data) and
    /// the changes of contact made so far.
    pub fn link_state(&self) -> Result<JsValue, JsError> {
        let changes: Vec<ContactChange> = self.session.contacts().iter().filter_map(|c| c.change.clone()).collect();
        #[derive(Serialize)]
        struct Link<'a> {
            config: ScenarioConfig,
            moves: &'a [ContactChange],
            recorded: bool,
        }
        let recorded = self.mode == Mode::Recorded;
        let config = ScenarioConfig { measurements: None, ..self.config.clone() };
        to_js(&Link { config, moves: &changes, recorded })
    }

    /// Open a shared link: start `config` and make `moves` again, one
    /// contact after the other. Fails as a whole, leaving the app as it was.
    pub fn replay(&mut self, config: JsValue, moves: JsValue) -> Result<(), JsError> {
        let config: ScenarioConfig = super::read_config(config)?;
        let moves: Vec<ContactChange> = super::read_value(moves, "moves")?;
        let mut session = session_for(&config)?;
        for (i, change) in moves.into_iter().enumerate() {
            session.step(usize::MAX).map_err(err)?;
            session.redo(change).map_err(|e| err(format!("moves[{i}]: {e}")))?;
        }
        let mode = match config.preset {
            _ if config.truth.is_some() => Mode::RandomTruth,
            Some(p) if config.strategy.is_none() => Mode::Preset(p),
            _ => Mode::Random,
        };
        self.session = session;
        self.config = config;
        self.mode = mode;
        Ok(())
    }

    /// Every finished contact, for the contact log.
    pub fn log(&self) -> Result<JsValue, JsError> {
        let contacts = self
            .session
            .contacts()
            .iter()
            .map(|c| {
                let (k, p_rows) = paper_rows(&c.P);
                LogEntry {
                    label: c.change.as_ref().map_or("First contact".to_string(), ContactChange::label),
                    candidates: c.candidates.iter().map(Move::label).collect(),
                    result: ContactResult::of(c, false),
                    p_factor: if k == 0 { String::new() } else { format!("× {}", draw::power_of_ten(k)) },
                    p_rows,
                }
            })
            .collect();
        let paper_final = (self.mode == Mode::Preset(Preset::Experiment)).then_some(PAPER_EXPERIMENT_FINAL);
        to_js(&Log { contacts, paper_final })
    }

    /// Draw the estimate traces on `canvas` (its pixel size as set by the page).
    pub fn draw_traces(&self, canvas: HtmlCanvasElement, scale: f64) -> Result<(), JsError> {
        let backend =
            CanvasBackend::with_canvas_object(canvas).ok_or_else(|| err("the traces canvas has no 2-D context"))?;
        draw::traces::draw(&backend.into_drawing_area(), &self.session, scale)
            .map_err(|e| err(format!("drawing the traces: {e}")))
    }

    /// Draw the P heatmap: `view` is "raw", "correlation" or "relative".
    pub fn draw_heatmap(&self, canvas: HtmlCanvasElement, view: &str, scale: f64) -> Result<(), JsError> {
        let view = View::parse(view)
            .ok_or_else(|| err(format!("unknown view \"{view}\", expected raw, correlation or relative")))?;
        let backend =
            CanvasBackend::with_canvas_object(canvas).ok_or_else(|| err("the heatmap canvas has no 2-D context"))?;
        let covariance = self.session.filter().P;
        draw::heatmap::draw(&backend.into_drawing_area(), &covariance, self.session.prior_sigma(), view, scale)
            .map_err(|e| err(format!("drawing the heatmap: {e}")))
    }
}
