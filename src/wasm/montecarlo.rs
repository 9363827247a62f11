//! Monte Carlo batches for the page and its Web Workers: the whole batch at
//! once, or a few runs at a time, and the flat form in which a worker hands
//! its runs' outcomes to the page.

use super::convert::{count_arg, js_error, object_arg, read_with, to_js, to_ts};
use crate::error::{Error, Kind, Result};
use crate::model::state::N;
use crate::run::montecarlo::{MonteCarlo, MonteCarloConfig, MonteCarloResult, Outcome};
use crate::run::plain::Plain;
use js_sys::Reflect;
use serde::Deserialize;
use tsify::Ts;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// The page's (or the worker's) clock, in seconds: the batch's [`Clock`](crate::run::montecarlo::Clock).
fn now_seconds() -> f64 {
    performance_now() / 1000.0
}

/// Numbers a run in [`Outcomes`].
pub const OUTCOME_NUMBERS: usize = 12;

/// The outcomes of consecutive runs, as a Web Worker hands them to the
/// page: for each run from `start`, [`OUTCOME_NUMBERS`] numbers (its
/// seconds; its status: 0 failed, 1 done, 2 done with a final error against
/// the truth, 3 with a NEES too; the contact at which it was identified, or
/// −1; the six squared errors in σ; the NEES; the summed NIS and its
/// samples), and the messages of the failed runs in order.
#[derive(Deserialize, tsify::Tsify)]
#[serde(deny_unknown_fields)]
pub struct Outcomes {
    start: usize,
    #[tsify(type = "Float64Array")]
    numbers: Vec<f64>,
    errors: Vec<String>,
}

impl Outcomes {
    /// Read from a plain value as the derived `Deserialize` reads it (the
    /// same chunk, or the same error), in one walk compiled once.
    fn from_plain(value: Plain) -> Result<Outcomes> {
        let mut chunk = Outcomes { start: 0, numbers: Vec::new(), errors: Vec::new() };
        value.read_fields(&["start", "numbers", "errors"], &mut |i, v| {
            let c = &mut chunk;
            match i {
                0 => c.start = v.read()?,
                1 => c.numbers = v.read()?,
                _ => c.errors = v.read()?,
            }
            Ok(())
        })?;
        Ok(chunk)
    }
}

/// Runs' outcomes in the flat form of [`Outcomes`]: the numbers and the messages.
fn encode(runs: &[(Outcome, f64)]) -> (Vec<f64>, Vec<String>) {
    let (mut numbers, mut errors) = (Vec::with_capacity(runs.len() * OUTCOME_NUMBERS), Vec::new());
    for (outcome, seconds) in runs {
        let mut row = [0.0; OUTCOME_NUMBERS];
        row[0] = *seconds;
        row[2] = -1.0;
        match outcome {
            Outcome::Failed(why) => errors.push(why.clone()),
            Outcome::Done { identified_at, last, nis } => {
                row[1] = 1.0;
                if let Some(at) = identified_at {
                    row[2] = *at as f64;
                }
                if let Some((squared, nees)) = last {
                    row[1] = if nees.is_some() { 3.0 } else { 2.0 };
                    row[3..3 + N].copy_from_slice(squared);
                    row[9] = nees.unwrap_or(0.0);
                }
                (row[10], row[11]) = (nis.0, nis.1 as f64);
            }
        }
        numbers.extend_from_slice(&row);
    }
    (numbers, errors)
}

/// The runs a chunk in the flat form holds; an error names the number or
/// the list that is malformed.
fn decode(chunk: &Outcomes) -> Result<Vec<(Outcome, f64)>> {
    if !chunk.numbers.len().is_multiple_of(OUTCOME_NUMBERS) {
        let expected = format!("hold {OUTCOME_NUMBERS} numbers a run");
        return Err(Error::range(Kind::Range, "numbers", expected, format!("{} numbers", chunk.numbers.len())));
    }
    let whole = |v: f64, low: f64, high: f64| v >= low && v <= high && v.fract() == 0.0;
    let mut errors = chunk.errors.iter();
    let mut runs = Vec::with_capacity(chunk.numbers.len() / OUTCOME_NUMBERS);
    for (i, row) in chunk.numbers.chunks_exact(OUTCOME_NUMBERS).enumerate() {
        let bad = |k: usize, expected: &str| {
            Error::range(Kind::Range, format!("numbers[{}]", i * OUTCOME_NUMBERS + k), expected, row[k])
        };
        let outcome = match row[1] {
            0.0 => match errors.next() {
                Some(why) => Outcome::Failed(why.clone()),
                None => return Err(Error::new(Kind::Range, "errors", "holds fewer messages than failed runs")),
            },
            status if whole(status, 1.0, 3.0) => {
                let identified_at = match row[2] {
                    -1.0 => None,
                    at if whole(at, 1.0, u32::MAX as f64) => Some(at as usize),
                    _ => return Err(bad(2, "be −1 or a contact number")),
                };
                if !whole(row[11], 0.0, usize::MAX as f64) {
                    return Err(bad(11, "be a count of samples"));
                }
                let squared = std::array::from_fn(|j| row[3 + j]);
                let last = (status >= 2.0).then_some((squared, (status == 3.0).then_some(row[9])));
                Outcome::Done { identified_at, last, nis: (row[10], row[11] as usize) }
            }
            _ => return Err(bad(1, "be 0 (failed), 1, 2 or 3 (done)")),
        };
        runs.push((outcome, row[0]));
    }
    if errors.next().is_some() {
        return Err(Error::new(Kind::Range, "errors", "holds more messages than failed runs"));
    }
    Ok(runs)
}

/// Run a Monte Carlo batch to the end: `runMonteCarlo(config) → result`,
/// the fields of `runScenario` plus `runs`, `strategies`, `truth_ranges`.
#[wasm_bindgen(js_name = runMonteCarlo)]
pub fn run_monte_carlo_js(
    #[wasm_bindgen(unchecked_optional_param_type = "MonteCarloConfig | null")] config: JsValue,
) -> Result<Ts<MonteCarloResult>, JsValue> {
    let mut batch = MonteCarloBatch::new(config)?;
    batch.0.step(usize::MAX);
    batch.result()
}

/// A Monte Carlo batch advanced a few runs at a time, for a Web Worker that
/// reports progress and can be stopped between steps.
#[wasm_bindgen(js_name = MonteCarlo)]
pub struct MonteCarloBatch(MonteCarlo);

#[wasm_bindgen(js_class = MonteCarlo)]
impl MonteCarloBatch {
    /// A batch of runs, made a few at a time with `step(n)`: the config as `runMonteCarlo` takes it.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_optional_param_type = "MonteCarloConfig | null")] config: JsValue,
    ) -> Result<MonteCarloBatch, JsValue> {
        let config = read_with(&config, "config", MonteCarloConfig::from_plain)?;
        MonteCarlo::new(&config, now_seconds).map(MonteCarloBatch).map_err(js_error)
    }

    /// Runs to do in all (runs × strategies).
    pub fn total(&self) -> f64 {
        self.0.total() as f64
    }

    /// Do up to `n` more runs; returns how many are done in all.
    pub fn step(&mut self, #[wasm_bindgen(unchecked_param_type = "number")] n: JsValue) -> Result<f64, JsValue> {
        Ok(self.0.step(count_arg(&n, "n")?) as f64)
    }

    /// Runs recorded so far.
    pub fn done(&self) -> f64 {
        self.0.done() as f64
    }

    /// Make up to `count` runs from `start` without recording them:
    /// `{ start, numbers: Float64Array, errors }`, for another batch of the
    /// same config to `record` (a worker makes them, the page records them).
    pub fn outcomes(
        &self,
        #[wasm_bindgen(unchecked_param_type = "number")] start: JsValue,
        #[wasm_bindgen(unchecked_param_type = "number")] count: JsValue,
    ) -> Result<Ts<Outcomes>, JsValue> {
        let start = count_arg(&start, "start")?;
        let (numbers, errors) = encode(&self.0.outcomes(start, count_arg(&count, "count")?));
        let object = js_sys::Object::new();
        let errors: js_sys::Array = errors.iter().map(|e| JsValue::from_str(e)).collect();
        for (key, value) in [
            ("start", JsValue::from(start as f64)),
            ("numbers", js_sys::Float64Array::from(&numbers[..]).into()),
            ("errors", errors.into()),
        ] {
            Reflect::set(&object, &key.into(), &value)?;
        }
        Ok(Ts::new_unchecked(object.into()))
    }

    /// Record the next runs, made by `outcomes`; returns how many are done.
    /// A chunk out of turn or malformed is an error, and nothing of it is recorded.
    pub fn record(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Outcomes")] outcomes: JsValue,
    ) -> Result<f64, JsValue> {
        let chunk = Outcomes::from_plain(object_arg(&outcomes, "outcomes")?).map_err(js_error)?;
        let runs = decode(&chunk).map_err(|e| js_error(e.within("outcomes")))?;
        Ok(self.0.record_runs(chunk.start, runs).map_err(|e| js_error(e.within("outcomes")))? as f64)
    }

    /// The statistics of the runs done so far.
    pub fn result(&self) -> Result<Ts<MonteCarloResult>, JsValue> {
        to_ts(&self.0.result().map_err(js_error)?)
    }

    /// The statistics as CSV.
    pub fn csv(&self) -> Result<String, JsValue> {
        self.0.result().map(|r| r.to_csv()).map_err(js_error)
    }

    /// The table the app shows, one row per strategy and filter (see `MonteCarloResult::table`).
    #[wasm_bindgen(unchecked_return_type = "TableRow[]")]
    pub fn table(&self) -> Result<JsValue, JsValue> {
        to_js(&self.0.result().map_err(js_error)?.table())
    }
}
