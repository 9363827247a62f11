//! The handle the page holds: [`crate::app::controller::App`], forwarded. Arguments are
//! type-checked, values converted, errors turned into JS `Error`s; the
//! decisions are all the controller's.

use super::convert::{canvas_arg, count_arg, js_error, look_arg, read_config, read_value, text_arg, to_js, to_ts};
use crate::app::controller::Link;
use crate::app::snapshot::Snapshot;
use crate::draw::{self, heatmap::View};
use crate::error::{Error, Kind};
use crate::model::moves::ContactChange;
use plotters::prelude::IntoDrawingArea;
use tsify::Ts;
use wasm_bindgen::prelude::*;

/// Names and setting texts are short.
const MAX_NAME: usize = 1000;

/// The app's controller as the page holds it: settings, moves, undo, links, the race and what the page shows.
#[wasm_bindgen]
pub struct App(crate::app::controller::App);

/// A contact number (1-based) that may be `null` or left out.
fn optional_contact(value: &JsValue) -> Result<Option<usize>, JsValue> {
    if value.is_null() || value.is_undefined() {
        Ok(None)
    } else {
        count_arg(value, "contact").map(Some)
    }
}

fn drawing(what: &str) -> impl Fn(String) -> JsValue + '_ {
    move |e| js_error(Error::new(Kind::State, "", format!("drawing the {what}: {e}")))
}

#[wasm_bindgen]
impl App {
    /// The paper's set-up with contacts chosen at random, first contact made.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<App, JsValue> {
        crate::app::controller::App::new().map(App).map_err(js_error)
    }

    /// An independent copy of the app, its run and settings: the page keeps
    /// the Lab's run while the Lesson tells a copy of it.
    pub fn copy(&self) -> App {
        App(self.0.clone())
    }

    /// Start one of the paper's presets: "paper-seq1", "paper-seq2", "experiment".
    #[wasm_bindgen(js_name = loadPreset)]
    pub fn load_preset(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Preset")] name: JsValue,
    ) -> Result<(), JsValue> {
        self.0.load_preset(&text_arg(&name, "name", MAX_NAME)?).map_err(js_error)
    }

    /// Start the current scenario again from its first contact.
    pub fn reset(&mut self) -> Result<(), JsValue> {
        self.0.reset().map_err(js_error)
    }

    /// Every setting, the strategy and the seed back to their defaults.
    #[wasm_bindgen(js_name = resetAll)]
    pub fn reset_all(&mut self) -> Result<(), JsValue> {
        self.0.reset_all().map_err(js_error)
    }

    /// Take back the last contact, rebuilt from the seed and the moves.
    #[wasm_bindgen(js_name = undoContact)]
    pub fn undo_contact(&mut self) -> Result<(), JsValue> {
        self.0.undo_contact().map_err(js_error)
    }

    /// Take back the last sample filtered.
    #[wasm_bindgen(js_name = stepBack)]
    pub fn step_back(&mut self) -> Result<(), JsValue> {
        self.0.step_back().map_err(js_error)
    }

    /// Draw a new true state at random and start again.
    #[wasm_bindgen(js_name = randomiseTruth)]
    pub fn randomise_truth(&mut self) -> Result<(), JsValue> {
        self.0.randomise_truth().map_err(js_error)
    }

    /// Change one setting from the text of its input (names in `catalogue().settings`).
    #[wasm_bindgen(js_name = setSetting)]
    pub fn set_setting(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        #[wasm_bindgen(unchecked_param_type = "string")] text: JsValue,
    ) -> Result<(), JsValue> {
        let (name, text) = (text_arg(&name, "name", MAX_NAME)?, text_arg(&text, "text", MAX_NAME)?);
        self.0.set_setting(&name, &text).map_err(js_error)
    }

    /// Race these filters (an array of `"ekf"`, `"iekf"`, `"ukf"`,
    /// `"batch"`) against the run's own on its contacts and samples; an
    /// empty array ends the race.
    #[wasm_bindgen(js_name = setRace)]
    pub fn set_race(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "FilterKind[]")] filters: JsValue,
    ) -> Result<(), JsValue> {
        let filters: Vec<crate::filter::estimator::FilterKind> = read_value(&filters, "filters")?;
        self.0.set_race(&filters);
        Ok(())
    }

    /// The text each settings input shows, by setting name (`null`: does not apply).
    #[wasm_bindgen(unchecked_return_type = "Settings")]
    pub fn settings(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.settings().map_err(js_error)?)
    }

    /// Filter up to `n` samples of the current contact; returns how many.
    pub fn step(&mut self, #[wasm_bindgen(unchecked_param_type = "number")] n: JsValue) -> Result<f64, JsValue> {
        let n = count_arg(&n, "n")?;
        self.0.step(n).map(|k| k as f64).map_err(js_error)
    }

    /// Filter the rest of the current contact's samples.
    #[wasm_bindgen(js_name = finishContact)]
    pub fn finish_contact(&mut self) -> Result<(), JsValue> {
        self.0.finish_contact().map_err(js_error)
    }

    /// Let the strategy choose the next contact and make it; `false` when it
    /// has nothing left to do.
    #[wasm_bindgen(js_name = nextContact)]
    pub fn next_contact(&mut self) -> Result<bool, JsValue> {
        self.0.next_contact().map_err(js_error)
    }

    /// Make the next contact with a change chosen by hand, as the API writes
    /// moves: `"turn"`, `{ tilt_deg: 26 }`, `["turn", "reverse"]`.
    #[wasm_bindgen(js_name = applyMove)]
    pub fn apply_move(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ContactChange")] change: JsValue,
    ) -> Result<(), JsValue> {
        let change: ContactChange = read_value(&change, "change")?;
        self.0.apply_move(change).map_err(js_error)
    }

    /// A snapshot of what the page shows; with `contact` (1-based, a
    /// finished one), its scene, states, consistency line and descriptions
    /// as they stood right after that contact.
    pub fn state(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "number | null")] contact: JsValue,
    ) -> Result<Ts<Snapshot>, JsValue> {
        match optional_contact(&contact)? {
            None => to_ts(&self.0.snapshot()),
            Some(k) => to_ts(&self.0.snapshot_after(k).map_err(js_error)?),
        }
    }

    /// The run told as a lesson: the scenario from its first contact, the
    /// moves made so far, then the strategy's or the script's to the end.
    pub fn lesson(&mut self) -> Result<Ts<crate::report::lesson::Lesson>, JsValue> {
        to_ts(&self.0.lesson().map_err(js_error)?)
    }

    /// Put the run at a lesson's step: `contacts` contacts filtered.
    #[wasm_bindgen(js_name = lessonAt)]
    pub fn lesson_at(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "number")] contacts: JsValue,
    ) -> Result<(), JsValue> {
        self.0.lesson_at(count_arg(&contacts, "contacts")?).map_err(js_error)
    }

    /// Start round `round` (0, 1, …) of the challenge `seed`: a drawn truth,
    /// the moves chosen by hand.
    #[wasm_bindgen(js_name = startChallenge)]
    pub fn start_challenge(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "number")] seed: JsValue,
        #[wasm_bindgen(unchecked_param_type = "number")] round: JsValue,
    ) -> Result<(), JsValue> {
        let seed = count_arg(&seed, "seed")? as u64;
        self.0.start_challenge(seed, count_arg(&round, "round")?).map_err(js_error)
    }

    /// The greedy strategy on the same truth and noise: `{ contacts, moves }`,
    /// the contacts it needs (`null` when it does not determine every state
    /// within the limit) and its moves, labelled.
    #[wasm_bindgen(js_name = greedyRound)]
    pub fn greedy_round(&self) -> Result<Ts<crate::app::controller::GreedyRound>, JsValue> {
        to_ts(&self.0.greedy_round().map_err(js_error)?)
    }

    /// The scenario as `runScenario` would take it, without its truth.
    #[wasm_bindgen(js_name = scenarioConfig)]
    pub fn scenario_config(&self) -> Result<Ts<crate::run::config::ScenarioConfig>, JsValue> {
        to_ts(&self.0.scenario_config())
    }

    /// Run recorded wrench data: `{ measurements, moves }` as `runScenario` takes them.
    #[wasm_bindgen(js_name = loadRecorded)]
    pub fn load_recorded(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ScenarioConfig")] recorded: JsValue,
    ) -> Result<(), JsValue> {
        if recorded.is_undefined() || recorded.is_null() {
            return Err(js_error(Error::new(Kind::Type, "recorded", "expected { measurements, moves }")));
        }
        let given = read_config(&recorded, "recorded")?;
        self.0.load_recorded(given).map_err(js_error)
    }

    /// The run as `runScenario` returns it, with the per-sample traces.
    pub fn result(&self) -> Result<Ts<crate::run::scenario::ScenarioResult>, JsValue> {
        to_ts(&self.0.result())
    }

    /// The samples of every contact as a CSV file (N and N·m).
    #[wasm_bindgen(js_name = readingsCsv)]
    pub fn readings_csv(&self) -> String {
        self.0.readings_csv()
    }

    /// The per-sample estimates and σ as a CSV file, in user units (N, °, mm).
    #[wasm_bindgen(js_name = tracesCsv)]
    pub fn traces_csv(&self) -> String {
        self.0.traces_csv()
    }

    /// Each contact's P as a CSV file, in SI units (N, rad, m).
    #[wasm_bindgen(js_name = covarianceCsv)]
    pub fn covariance_csv(&self) -> String {
        self.0.covariance_csv()
    }

    /// What a shareable link holds: `{ config, moves, recorded }`.
    #[wasm_bindgen(js_name = linkState)]
    pub fn link_state(&self) -> Result<Ts<Link>, JsValue> {
        to_ts(&self.0.link_state())
    }

    /// Open a shared link: start `config` and make `moves` again, by hand
    /// where `by_hand` (optional, one boolean per move) says so. Fails as a
    /// whole, leaving the app as it was.
    pub fn replay(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ScenarioConfig | null | undefined")] config: JsValue,
        #[wasm_bindgen(unchecked_param_type = "ContactChange[]")] moves: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "boolean[] | null")] by_hand: JsValue,
    ) -> Result<(), JsValue> {
        let config = read_config(&config, "config")?;
        let moves: Vec<ContactChange> = read_value(&moves, "moves")?;
        let by_hand: Vec<bool> =
            if by_hand.is_undefined() || by_hand.is_null() { Vec::new() } else { read_value(&by_hand, "by_hand")? };
        self.0.replay(config, moves, &by_hand).map_err(js_error)
    }

    /// The samples each contact has so far, for the *Inside one sample* slider.
    #[wasm_bindgen(js_name = samplesMade)]
    pub fn samples_made(&self) -> Vec<f64> {
        self.0.samples_made().into_iter().map(|n| n as f64).collect()
    }

    /// The 2σ ellipses of states `a` and `b` (0-based, state order) and the
    /// α, β, γ ellipsoids, for the prior and after every contact so far; with
    /// `contact` (1-based, finished), as they stood right after it.
    pub fn uncertainty(
        &self,
        #[wasm_bindgen(unchecked_param_type = "number")] a: JsValue,
        #[wasm_bindgen(unchecked_param_type = "number")] b: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "number | null")] contact: JsValue,
    ) -> Result<Ts<crate::report::uncertainty::Uncertainty>, JsValue> {
        let pair = [count_arg(&a, "a")?, count_arg(&b, "b")?];
        to_ts(&self.0.uncertainty(pair, optional_contact(&contact)?).map_err(js_error)?)
    }

    /// One sample through eqs. (1)–(5), as `explainSample` gives it:
    /// contact and sample 1-based, or both `null` for the next sample to be
    /// filtered (the last one, when the run is done).
    pub fn explain(
        &self,
        #[wasm_bindgen(unchecked_param_type = "number | null")] contact: JsValue,
        #[wasm_bindgen(unchecked_param_type = "number | null")] sample: JsValue,
    ) -> Result<Ts<crate::report::explain::SampleExplanation>, JsValue> {
        let at = if contact.is_null() && sample.is_null() {
            None
        } else {
            Some((count_arg(&contact, "contact")?, count_arg(&sample, "sample")?))
        };
        to_ts(&self.0.explain(at).map_err(js_error)?)
    }

    /// Every finished contact, for the contact log.
    #[wasm_bindgen(unchecked_return_type = "LogEntry[]")]
    pub fn log(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.log())
    }

    /// Draw the estimate traces on `canvas` (its pixel size as set by the
    /// page); `look` is the device-pixel ratio or `{ scale, text, line, contrast }`;
    /// `contact` (1-based) draws that contact alone, as a figure of the
    /// paper, and `null` or nothing the whole run.
    #[wasm_bindgen(js_name = drawTraces)]
    pub fn draw_traces(
        &self,
        #[wasm_bindgen(unchecked_param_type = "HTMLCanvasElement")] canvas: JsValue,
        #[wasm_bindgen(unchecked_param_type = "number | Look")] look: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "number | null")] contact: JsValue,
    ) -> Result<(), JsValue> {
        let look = look_arg(&look)?;
        let figures = self.0.figures(optional_contact(&contact)?).map_err(js_error)?;
        let area = canvas_arg(canvas, "canvas")?.into_drawing_area();
        self.0
            .with_race(|race| draw::traces::draw(&area, self.0.session(), race, &look, &figures))
            .map_err(|e| drawing("traces")(e.to_string()))
    }

    /// Draw the P heatmap: `view` is one of `catalogue().views`, `look` as
    /// for `draw_traces`; `contact` (1-based, finished) draws P right after
    /// it, `null` or nothing P now.
    #[wasm_bindgen(js_name = drawHeatmap)]
    pub fn draw_heatmap(
        &self,
        #[wasm_bindgen(unchecked_param_type = "HTMLCanvasElement")] canvas: JsValue,
        #[wasm_bindgen(unchecked_param_type = "\"raw\" | \"correlation\" | \"relative\"")] view: JsValue,
        #[wasm_bindgen(unchecked_param_type = "number | Look")] look: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "number | null")] contact: JsValue,
    ) -> Result<(), JsValue> {
        let name = text_arg(&view, "view", MAX_NAME)?;
        let view = View::parse(&name).ok_or_else(|| {
            js_error(Error::new(
                Kind::Type,
                "view",
                format!("unknown view \"{name}\", expected raw, correlation or relative"),
            ))
        })?;
        let look = look_arg(&look)?;
        let p = self.0.covariance(optional_contact(&contact)?).map_err(js_error)?;
        let area = canvas_arg(canvas, "canvas")?.into_drawing_area();
        draw::heatmap::draw(&area, &p, self.0.session().prior_sigma(), view, &look)
            .map_err(|e| drawing("heatmap")(e.to_string()))
    }
}
