//! The one module that speaks to JavaScript, and a thin one: every export
//! checks its arguments' types (a `TypeError` naming the argument), reads
//! structured values through `read` (which never lets JS code run inside
//! a WebAssembly frame), calls the core, and hands back plain objects built
//! by serde-wasm-bindgen's JSON-compatible serializer. Core errors become JS `Error`s in one place,
//! `js_error`, with `path`, `kind`, `expected` and `actual` as properties.
//! Nothing panics across the boundary; if a bug ever does, `hasPanicked()`
//! says so and `panicMessage()` says where.
//!
//! The `.d.ts` of the package is typed from the Rust types: each config and
//! result derives `tsify::Tsify` (on wasm32 only), a result is returned as
//! [`Ts<T>`] of its Rust type, and an argument, which stays a `JsValue` for
//! the reader, names its interface with `unchecked_param_type`. What no
//! Rust type derives yet is written in `types`.

mod app;
mod convert;
mod montecarlo;
mod read;
mod types;

pub use app::App;
pub use montecarlo::{run_monte_carlo_js, MonteCarloBatch};

use convert::{
    count_arg, js_error, number_arg, object_arg, read_config, read_value, text_arg, to_js, to_ts, type_error,
};

use crate::error::{Error, Kind, Num};
use crate::filter::estimate::{CovarianceUpdate, Estimate};
use crate::filter::estimator::filter_contact;
use crate::filter::estimator::FilterKind;
use crate::model::measurement::Geometry;
use crate::model::state::{Covariance, State, Wrench, M, N};
use crate::run::scenario::run_scenario;
use std::sync::OnceLock;
use tsify::Ts;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

static PANIC: OnceLock<String> = OnceLock::new();

/// Runs when the module is instantiated: installs the panic hook that records a panic for `hasPanicked()`.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        let _ = PANIC.set(info.to_string());
        console_error_panic_hook::hook(info);
    }));
}

/// Whether the module has panicked: it should not be used again, and the
/// page should say "reload".
#[wasm_bindgen(js_name = hasPanicked)]
pub fn has_panicked() -> bool {
    PANIC.get().is_some()
}

/// The message of the panic, if one happened.
#[wasm_bindgen(js_name = panicMessage)]
pub fn panic_message() -> Option<String> {
    PANIC.get().cloned()
}

/// The names, units, moves, settings and limits the page lists.
#[wasm_bindgen]
pub fn catalogue() -> Result<Ts<crate::app::catalogue::Catalogue>, JsValue> {
    to_ts(&crate::app::catalogue::catalogue())
}

/// Run a scenario to the end: `runScenario(config) → result`. See the README
/// for the fields.
#[wasm_bindgen(js_name = runScenario)]
pub fn run_scenario_js(
    #[wasm_bindgen(unchecked_optional_param_type = "ScenarioConfig | null")] config: JsValue,
) -> Result<Ts<crate::run::scenario::ScenarioResult>, JsValue> {
    let config = read_config(&config, "config")?;
    let result = run_scenario(&config).map_err(js_error)?;
    to_ts(&result)
}

/// Sample `sample` of contact `contact` (both 1-based) of the run `config`
/// describes, as the literal equations (1)–(5) take it: `{ contact, sample,
/// turn_sign, x_prior, P_prior, z, h, H, R, S, K, innovation, x_post, P_post,
/// nis }`, SI units, states in the order F, α, β, γ, y, z.
#[wasm_bindgen(js_name = explainSample)]
pub fn explain_sample_js(
    #[wasm_bindgen(unchecked_param_type = "ScenarioConfig | null | undefined")] config: JsValue,
    #[wasm_bindgen(unchecked_param_type = "number")] contact: JsValue,
    #[wasm_bindgen(unchecked_param_type = "number")] sample: JsValue,
) -> Result<Ts<crate::report::explain::SampleExplanation>, JsValue> {
    let config = read_config(&config, "config")?;
    let (contact, sample) = (count_arg(&contact, "contact")?, count_arg(&sample, "sample")?);
    to_ts(&crate::report::explain::explain_sample(&config, contact, sample).map_err(js_error)?)
}

/// Numbers given as a `Float64Array` or an array, at most `max` of them.
fn numbers_arg(value: &JsValue, name: &str, max: usize) -> Result<Vec<f64>, JsValue> {
    // A real Float64Array (a Proxy of one is not a view) is copied in one go;
    // anything else goes through the reader, which runs no JS in here.
    if js_sys::ArrayBuffer::is_view(value) && value.is_instance_of::<js_sys::Float64Array>() {
        let array: &js_sys::Float64Array = value.unchecked_ref();
        let n = array.length() as usize;
        if n > max {
            return Err(js_error(Error::range(Kind::Range, name, format!("hold at most {max} numbers"), n)));
        }
        return Ok(array.to_vec());
    }
    if !(value.is_object() && js_sys::Array::is_array(value)) {
        return Err(type_error(name, "a Float64Array or an array of numbers", value));
    }
    let numbers: Vec<f64> = read_value(value, name)?;
    if numbers.len() > max {
        return Err(js_error(Error::range(Kind::Range, name, format!("hold at most {max} numbers"), numbers.len())));
    }
    Ok(numbers)
}

/// Filter one contact's samples, numbers in and out as `Float64Array`s (SI
/// units, state order F, α, β, γ, y, z):
///
/// - `prior`: 42 numbers, the estimate x (6) then P row by row (36), P
///   symmetric positive semi-definite;
/// - `samples`: 6 numbers per sample, `Fx, Fy, Fz, Mx, My, Mz`;
/// - `variances`: the diagonal of R (6 numbers), or empty for R from the data;
/// - `turn_sign`: +1 or −1; `r`, `l`: geometry in metres;
/// - `joseph`: the Joseph form (else the paper's eq. 5);
/// - `filter`: "ekf" (when absent), "iekf", "ukf" (α 1, β 2, κ 0) or
///   "batch" (the MAP estimate of the contact).
///
/// Returns 42 numbers: x then P.
#[wasm_bindgen(js_name = filterContact)]
#[allow(non_snake_case, clippy::too_many_arguments)] // the positional API of filterContact
pub fn filter_contact_js(
    #[wasm_bindgen(unchecked_param_type = "Float64Array | number[]")] prior: JsValue,
    #[wasm_bindgen(unchecked_param_type = "Float64Array | number[]")] samples: JsValue,
    #[wasm_bindgen(unchecked_param_type = "Float64Array | number[]")] variances: JsValue,
    #[wasm_bindgen(unchecked_param_type = "1 | -1")] turn_sign: JsValue,
    #[wasm_bindgen(unchecked_param_type = "number")] r: JsValue,
    #[wasm_bindgen(unchecked_param_type = "number")] l: JsValue,
    #[wasm_bindgen(unchecked_param_type = "boolean")] joseph: JsValue,
    #[wasm_bindgen(unchecked_optional_param_type = "FilterKind")] filter: JsValue,
) -> Result<Vec<f64>, JsValue> {
    let fail = |path: &str, expected: &str, actual: String| js_error(Error::range(Kind::Range, path, expected, actual));
    let prior = numbers_arg(&prior, "prior", N + N * N)?;
    let samples = numbers_arg(&samples, "samples", M * crate::run::config::MAX_SAMPLES)?;
    let variances = numbers_arg(&variances, "variances", M)?;
    let turn_sign = number_arg(&turn_sign, "turn_sign")?;
    let (r, l) = (number_arg(&r, "r")?, number_arg(&l, "l")?);
    let joseph = joseph.as_bool().ok_or_else(|| type_error("joseph", "a boolean", &joseph))?;
    let filter = match filter.is_undefined() {
        true => FilterKind::Ekf,
        false => read_value::<FilterKind>(&filter, "filter")?,
    };
    if prior.len() != N + N * N {
        return Err(fail("prior", "hold 42 numbers (x then P)", prior.len().to_string()));
    }
    if samples.is_empty() || !samples.len().is_multiple_of(M) {
        return Err(fail("samples", "hold 6 numbers per sample", samples.len().to_string()));
    }
    for (name, values) in [("prior", &prior), ("samples", &samples), ("variances", &variances)] {
        if let Some(i) = values.iter().position(|v| !(v.is_finite() && v.abs() <= 1e12)) {
            return Err(fail(&format!("{name}[{i}]"), "be a finite number within ±1e12", Num(values[i]).to_string()));
        }
    }
    if !(turn_sign == 1.0 || turn_sign == -1.0) {
        return Err(fail("turn_sign", "be 1 or -1", Num(turn_sign).to_string()));
    }
    crate::run::config::check_geometry(&Geometry { r, l }, "").map_err(js_error)?;
    let variances = match variances.len() {
        0 => None,
        6 if variances.iter().all(|&v| v > 0.0) => Some(Wrench::from_row_slice(&variances)),
        _ => {
            return Err(fail("variances", "hold 6 numbers > 0, or none for R from the data", format!("{variances:?}")))
        }
    };
    let P = Covariance::from_row_slice(&prior[N..]);
    crate::filter::estimate::check_prior(&P).map_err(|e| js_error(e.context("prior")))?;
    let prior = Estimate {
        x: State::from_row_slice(&prior[..N]),
        P,
        form: if joseph { CovarianceUpdate::Joseph } else { CovarianceUpdate::Standard },
    };
    let samples: Vec<Wrench> = samples.chunks_exact(M).map(Wrench::from_row_slice).collect();
    let (g, ukf) = (Geometry { r, l }, Default::default());
    let out = filter_contact(&prior, &samples, variances, turn_sign, &g, filter, ukf).map_err(js_error)?;
    let mut flat = out.x.as_slice().to_vec();
    flat.extend(out.P.transpose().iter());
    if flat.iter().any(|v| !v.is_finite()) {
        return Err(js_error(Error::new(Kind::Numerical, "", "the result is not finite: the data are too extreme")));
    }
    Ok(flat)
}

/// Read a sensor's log: `importWrenchCsv(text, options?) → { measurements,
/// sample_period_s, columns, header_line }`. Metadata lines before the
/// header, ATI's and ROS's column names, units in the header (converted to
/// SI), raw counts and a time column are read; `options` maps columns the
/// names do not match and gives the units and counts the header does not.
#[wasm_bindgen(js_name = importWrenchCsv)]
pub fn import_wrench_csv_js(
    #[wasm_bindgen(unchecked_param_type = "string")] text: JsValue,
    #[wasm_bindgen(unchecked_optional_param_type = "ImportOptions | null")] options: JsValue,
) -> Result<Ts<crate::run::csv::WrenchImport>, JsValue> {
    let text = text_arg(&text, "text", crate::run::csv::MAX_BYTES)?;
    let options = import_options(&options)?;
    to_ts(&crate::run::csv::import_wrench_csv(&text, &options).map_err(js_error)?)
}

/// The header a log's import would read, or the line before its first
/// line of numbers: `wrenchCsvHeader(text, options?) → { line, names }`,
/// for a page to offer its columns to map.
#[wasm_bindgen(js_name = wrenchCsvHeader)]
pub fn wrench_csv_header_js(
    #[wasm_bindgen(unchecked_param_type = "string")] text: JsValue,
    #[wasm_bindgen(unchecked_optional_param_type = "ImportOptions | null")] options: JsValue,
) -> Result<Ts<crate::run::csv::CsvHeader>, JsValue> {
    let text = text_arg(&text, "text", crate::run::csv::MAX_BYTES)?;
    let options = import_options(&options)?;
    to_ts(&crate::run::csv::wrench_csv_header(&text, &options).map_err(js_error)?)
}

fn import_options(value: &JsValue) -> Result<crate::run::csv::ImportOptions, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(Default::default());
    }
    crate::run::csv::ImportOptions::from_plain(object_arg(value, "options")?).map_err(js_error)
}

/// Read a wrench CSV file: `parseWrenchCsv(text) → measurements`, one array
/// of `[Fx, Fy, Fz, Mx, My, Mz]` rows per contact, or an `Error` naming the
/// line and column.
#[wasm_bindgen(js_name = parseWrenchCsv, unchecked_return_type = "WrenchRow[][]")]
pub fn parse_wrench_csv_js(#[wasm_bindgen(unchecked_param_type = "string")] text: JsValue) -> Result<JsValue, JsValue> {
    let text = text_arg(&text, "text", crate::run::csv::MAX_BYTES)?;
    let contacts = crate::run::csv::parse_wrench_csv(&text).map_err(js_error)?;
    to_js(&contacts)
}
