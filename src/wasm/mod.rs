//! The one module that speaks to JavaScript. Everything here is a thin
//! wrapper: parse a plain JS object into the core's serde types, call the
//! core, hand back a plain object. Errors become JS `Error`s whose message
//! names the field; nothing panics across the boundary.

mod app;

pub use app::App;

use crate::ekf::{filter_contact, CovarianceUpdate, Ekf};
use crate::model::Geometry;
use crate::montecarlo::{MonteCarlo, MonteCarloConfig};
use crate::plain::Plain;
use crate::scenario::{run_scenario, ScenarioConfig};
use crate::state::{Covariance, State, Wrench, M, N};
use serde::Deserialize;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Read a JS scenario config whole, then as a [`ScenarioConfig`], naming the
/// path of whatever does not fit. `undefined` and `null` mean "all defaults".
pub(crate) fn read_config(value: JsValue) -> Result<ScenarioConfig, JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok(ScenarioConfig::default());
    }
    read_plain(value, "config")?.read().map_err(|e| JsError::new(&format!("config: {e}")))
}

/// A JS value read whole, then as `T`, naming the path of whatever does not fit.
pub(crate) fn read_value<T: serde::de::DeserializeOwned>(value: JsValue, what: &str) -> Result<T, JsError> {
    read_any(value, what)?.read().map_err(|e| JsError::new(&e.within(what).to_string()))
}

/// A JS value read whole.
fn read_any(value: JsValue, what: &str) -> Result<Plain, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| {
        let e: JsValue = e.into();
        let message = e.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message()));
        JsError::new(&format!("{what}: {}", message.unwrap_or_else(|| "could not be read".to_string())))
    })
}

/// A JS object read whole.
fn read_plain(value: JsValue, what: &str) -> Result<Plain, JsError> {
    let plain = read_any(value, what)?;
    if !matches!(plain, Plain::Object(_)) {
        return Err(JsError::new(&format!("{what}: invalid type: expected an object, got {}", plain.kind())));
    }
    Ok(plain)
}

pub(crate) fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("could not build the result: {e}")))
}

/// Run a scenario to the end: `runScenario(config) → result`. See the README
/// for the fields.
#[wasm_bindgen(js_name = runScenario)]
pub fn run_scenario_js(config: JsValue) -> Result<JsValue, JsError> {
    let config = read_config(config)?;
    let result = run_scenario(&config).map_err(|e| JsError::new(&e))?;
    to_js(&result)
}

/// Filter one contact's samples, numbers in and out as `Float64Array`s (SI
/// units, state order F, α, β, γ, y, z):
///
/// - `prior`: 42 numbers, the estimate x (6) then P row by row (36);
/// - `samples`: 6 numbers per sample, `Fx, Fy, Fz, Mx, My, Mz`;
/// - `variances`: the diagonal of R (6 numbers), or empty for R from the data;
/// - `turn_sign`: +1 or −1; `r`, `l`: geometry in metres;
/// - `joseph`: the Joseph form (else the paper's eq. 5).
///
/// Returns 42 numbers: x then P.
#[wasm_bindgen(js_name = filterContact)]
#[allow(clippy::too_many_arguments)]
pub fn filter_contact_js(
    prior: &[f64],
    samples: &[f64],
    variances: &[f64],
    turn_sign: f64,
    r: f64,
    l: f64,
    joseph: bool,
) -> Result<Vec<f64>, JsError> {
    let fail = |m: String| JsError::new(&m);
    if prior.len() != N + N * N {
        return Err(fail(format!("prior: expected 42 numbers (x then P), got {}", prior.len())));
    }
    if samples.is_empty() || !samples.len().is_multiple_of(M) {
        return Err(fail(format!("samples: expected 6 numbers per sample, got {}", samples.len())));
    }
    if let Some(i) = prior.iter().chain(samples).chain(variances).position(|v| !v.is_finite()) {
        return Err(fail(format!("value {i} of prior, samples and variances is not a finite number")));
    }
    if !(turn_sign == 1.0 || turn_sign == -1.0) {
        return Err(fail(format!("turn_sign: expected 1 or -1, got {turn_sign}")));
    }
    if !(r > 0.0 && l > 0.0) {
        return Err(fail(format!("geometry: r and l must be > 0, got r = {r}, l = {l}")));
    }
    let variances = match variances.len() {
        0 => None,
        6 if variances.iter().all(|&v| v > 0.0) => Some(Wrench::from_row_slice(variances)),
        _ => return Err(fail("variances: expected 6 numbers > 0, or none for R from the data".to_string())),
    };
    let prior = Ekf {
        x: State::from_row_slice(&prior[..N]),
        P: Covariance::from_row_slice(&prior[N..]),
        form: if joseph { CovarianceUpdate::Joseph } else { CovarianceUpdate::Standard },
    };
    let samples: Vec<Wrench> = samples.chunks_exact(M).map(Wrench::from_row_slice).collect();
    let out = filter_contact(&prior, &samples, variances, turn_sign, &Geometry { r, l }).map_err(fail)?;
    let mut flat = out.x.as_slice().to_vec();
    flat.extend(out.P.transpose().iter());
    Ok(flat)
}

/// Run a Monte Carlo batch to the end: `runMonteCarlo(config) → result`,
/// the fields of `runScenario` plus `runs`, `strategies`, `truth_ranges`.
#[wasm_bindgen(js_name = runMonteCarlo)]
pub fn run_monte_carlo_js(config: JsValue) -> Result<JsValue, JsError> {
    let mut batch = MonteCarloBatch::new(config)?;
    batch.step(u32::MAX);
    batch.result()
}

/// A Monte Carlo batch advanced a few runs at a time, for a Web Worker that
/// reports progress and can be stopped between steps.
#[wasm_bindgen(js_name = MonteCarlo)]
pub struct MonteCarloBatch(MonteCarlo);

#[wasm_bindgen(js_class = MonteCarlo)]
impl MonteCarloBatch {
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<MonteCarloBatch, JsError> {
        // The config splits itself and names paths: read it without a second tracker.
        let config = if config.is_undefined() || config.is_null() {
            MonteCarloConfig::default()
        } else {
            MonteCarloConfig::deserialize(read_plain(config, "config")?)
                .map_err(|e| JsError::new(&format!("config: {e}")))?
        };
        MonteCarlo::new(&config).map(MonteCarloBatch).map_err(|e| JsError::new(&e))
    }

    /// Runs to do in all (runs × strategies).
    pub fn total(&self) -> u32 {
        self.0.total() as u32
    }

    /// Do up to `n` more runs; returns how many are done in all.
    pub fn step(&mut self, n: u32) -> u32 {
        self.0.step(n as usize) as u32
    }

    /// The statistics of the runs done so far.
    pub fn result(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.result())
    }

    /// The statistics as CSV.
    pub fn csv(&self) -> String {
        self.0.result().to_csv()
    }
}

/// Draw a Monte Carlo result as a histogram of contacts needed, per strategy.
#[wasm_bindgen(js_name = drawMonteCarlo)]
pub fn draw_monte_carlo(canvas: web_sys::HtmlCanvasElement, result: JsValue, scale: f64) -> Result<(), JsError> {
    use plotters::prelude::IntoDrawingArea;
    // Our own output coming back: no path tracking needed to read it.
    let result: crate::montecarlo::MonteCarloResult =
        serde_wasm_bindgen::from_value(result).map_err(|e| JsError::new(&format!("result: {e}")))?;
    let backend = plotters_canvas::CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| JsError::new("the histogram canvas has no 2-D context"))?;
    crate::draw::histogram::draw(&backend.into_drawing_area(), &result, scale)
        .map_err(|e| JsError::new(&format!("drawing the histogram: {e}")))
}

/// Read a wrench CSV file: `parseWrenchCsv(text) → measurements`, one array
/// of `[Fx, Fy, Fz, Mx, My, Mz]` rows per contact, or an `Error` naming the
/// line and column.
#[wasm_bindgen(js_name = parseWrenchCsv)]
pub fn parse_wrench_csv_js(text: &str) -> Result<JsValue, JsError> {
    let contacts = crate::csv::parse_wrench_csv(text).map_err(|e| JsError::new(&e))?;
    to_js(&contacts)
}
