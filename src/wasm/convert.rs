//! What every export shares: arguments type-checked (a `TypeError` naming
//! the argument), structured values read through [`read`](super::read)
//! (which never lets JS code run inside a WebAssembly frame), results built
//! by serde-wasm-bindgen, and core errors turned into JS `Error`s in one
//! place, [`js_error`].

use super::read;
use crate::error::{Error, Kind, Num};
use crate::run::config::ScenarioConfig;
use crate::run::plain::Plain;
use js_sys::Reflect;
use serde::de::DeserializeOwned;
use serde::Serialize;
use tsify::{Ts, Tsify};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// A core error as a JS `Error` (a `TypeError` for a value of the wrong
/// kind), with its `path`, `kind`, `expected` and `actual`.
pub(crate) fn js_error(e: Error) -> JsValue {
    let err: js_sys::Error = if e.kind == Kind::Type {
        js_sys::TypeError::new(&e.to_string()).into()
    } else {
        js_sys::Error::new(&e.to_string())
    };
    let set = |key: &str, value: JsValue| {
        let _ = Reflect::set(&err, &key.into(), &value);
    };
    set("path", e.path.as_str().into());
    set("kind", e.kind.name().into());
    set("expected", e.expected().map_or(JsValue::NULL, JsValue::from));
    set("actual", e.actual().map_or(JsValue::NULL, JsValue::from));
    err.into()
}

/// `value` read as `T`; `what` names it when the value as a whole is wrong.
pub(crate) fn read_value<T: DeserializeOwned>(value: &JsValue, what: &str) -> Result<T, JsValue> {
    let plain = read::plain(value, what).map_err(js_error)?;
    plain.read().map_err(|e| js_error(e.within(what)))
}

/// A config read by its own `from_plain`; `undefined` and `null` mean "all
/// defaults". `what` names it when the value as a whole is wrong.
pub(crate) fn read_with<T: Default>(
    value: &JsValue,
    what: &str,
    from_plain: impl FnOnce(Plain) -> crate::error::Result<T>,
) -> Result<T, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    let plain = read::plain(value, what).map_err(js_error)?;
    from_plain(plain).map_err(|e| js_error(if e.path.is_empty() { e.context(what) } else { e }))
}

/// A scenario config (see [`read_with`]).
pub(crate) fn read_config(value: &JsValue, what: &str) -> Result<ScenarioConfig, JsValue> {
    read_with(value, what, ScenarioConfig::from_plain)
}

/// A value that must be an object, read whole.
pub(crate) fn object_arg(value: &JsValue, what: &str) -> Result<Plain, JsValue> {
    let plain = read::plain(value, what).map_err(js_error)?;
    if !matches!(plain, Plain::Object(_)) {
        return Err(js_error(Error::new(
            Kind::Type,
            what,
            format!("invalid type: expected an object, got {}", plain.kind()),
        )));
    }
    Ok(plain)
}

pub(crate) fn type_error(name: &str, expected: &str, got: &JsValue) -> JsValue {
    let kind = if got.is_null() { "null".to_string() } else { got.js_typeof().as_string().unwrap_or_default() };
    let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    js_error(Error::range(Kind::Type, name, format!("be {expected}"), format!("{article} {kind}")))
}

/// A string argument, refused before it is copied when it is longer than `max`.
pub(crate) fn text_arg(value: &JsValue, name: &str, max: usize) -> Result<String, JsValue> {
    if !value.is_string() {
        return Err(type_error(name, "a string", value));
    }
    let length = value.unchecked_ref::<js_sys::JsString>().length() as usize;
    if length > max {
        return Err(js_error(Error::range(
            Kind::Budget,
            name,
            format!("be at most {max} characters long"),
            format!("{length} characters"),
        )));
    }
    Ok(value.as_string().unwrap_or_default())
}

/// A number argument.
pub(crate) fn number_arg(value: &JsValue, name: &str) -> Result<f64, JsValue> {
    value.as_f64().ok_or_else(|| type_error(name, "a number", value))
}

/// A count argument: a whole number ≥ 0; counts past what this machine
/// holds mean "all".
pub(crate) fn count_arg(value: &JsValue, name: &str) -> Result<usize, JsValue> {
    let v = number_arg(value, name)?;
    if !(v >= 0.0 && (v.fract() == 0.0 || v.is_infinite())) {
        return Err(js_error(Error::range(Kind::Range, name, "be a whole number ≥ 0", Num(v))));
    }
    Ok(if v >= usize::MAX as f64 { usize::MAX } else { v as usize })
}

/// A plain JS value built from `value` as `JSON.parse` would build it from
/// its JSON: objects for structs and maps, arrays, `null` for `None`.
pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_error(Error::new(Kind::Numerical, "", format!("could not build the result: {e}"))))
}

/// [`to_js`], typed in the `.d.ts` as the interface `T` derives.
pub(crate) fn to_ts<T: Serialize + Tsify>(value: &T) -> Result<Ts<T>, JsValue> {
    to_js(value).map(Ts::new_unchecked)
}

/// A canvas argument with its 2-D context, as plotters draws on it.
pub(crate) fn canvas_arg(value: JsValue, name: &str) -> Result<plotters_canvas::CanvasBackend, JsValue> {
    let canvas: web_sys::HtmlCanvasElement =
        value.dyn_into().map_err(|v: JsValue| type_error(name, "an HTMLCanvasElement", &v))?;
    plotters_canvas::CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| js_error(Error::new(Kind::State, name, "has no 2-D context")))
}

/// How to draw a chart: the device-pixel ratio alone, or `{ scale, text,
/// line, contrast }` (each optional; see [`crate::draw::Look`]).
pub(crate) fn look_arg(value: &JsValue) -> Result<crate::draw::Look, JsValue> {
    let plain = read::plain(value, "look").map_err(js_error)?;
    crate::draw::Look::from_plain(plain).map_err(|e| js_error(e.within("look")))
}
