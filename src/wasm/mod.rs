//! The one module that speaks to JavaScript. Everything here is a thin
//! wrapper: parse a plain JS object into the core's serde types, call the
//! core, hand back a plain object. Errors become JS `Error`s whose message
//! names the field; nothing panics across the boundary.

mod plain;

use crate::scenario::{run_scenario, ScenarioConfig};
use plain::Plain;
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Deserialize a JS value, naming the path of whatever does not fit.
/// `undefined` and `null` mean "all defaults".
fn from_js<T: DeserializeOwned + Default>(value: JsValue, what: &str) -> Result<T, JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    let plain: Plain = serde_wasm_bindgen::from_value(value).map_err(|e| {
        let e: JsValue = e.into();
        let message = e
            .dyn_ref::<js_sys::Error>()
            .map(|e| String::from(e.message()));
        JsError::new(&format!(
            "{what}: {}",
            message.unwrap_or_else(|| "could not be read".to_string())
        ))
    })?;
    if !matches!(plain, Plain::Object(_)) {
        return Err(JsError::new(&format!(
            "{what}: invalid type: expected an object, got {}",
            plain.kind()
        )));
    }
    serde_path_to_error::deserialize(plain).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("could not build the result: {e}")))
}

/// Run a scenario to the end: `runScenario(config) → result`. See the README
/// for the fields.
#[wasm_bindgen(js_name = runScenario)]
pub fn run_scenario_js(config: JsValue) -> Result<JsValue, JsError> {
    let config: ScenarioConfig = from_js(config, "config")?;
    let result = run_scenario(&config).map_err(|e| JsError::new(&e))?;
    to_js(&result)
}
