//! Why inputs go through the project's own reader (`wasm::read`) and not
//! `serde_wasm_bindgen::from_value`, which the results use: on a config
//! with a throwing getter or a Proxy `get` trap, `from_value` lets the JS
//! exception run through the WebAssembly frames that called it (its
//! property reads are not `catch` imports), so no
//! Rust code sees an `Err`, no destructor runs, and whatever the aborted
//! frames held (a `RefCell` borrow of the App, say) stays held. The reader
//! turns the same input into an `Err` that becomes a `TypeError`.
#![cfg(target_arch = "wasm32")]

use contact_ekf::run::config::ScenarioConfig;
use js_sys::Function;
use wasm_bindgen::prelude::*;
use wasm_bindgen_test::wasm_bindgen_test;

fn js(source: &str) -> JsValue {
    Function::new_no_args(&format!("return ({source});")).call0(&JsValue::NULL).unwrap()
}

/// What calling `f` from JS does: `"returned"`, or `"threw: <message>"`
/// when an exception came out of the WebAssembly call.
fn from_js(f: &Closure<dyn FnMut()>) -> String {
    let call =
        Function::new_with_args("f", "try { f(); return 'returned'; } catch (e) { return 'threw: ' + e.message; }");
    call.call1(&JsValue::NULL, f.as_ref().unchecked_ref()).unwrap().as_string().unwrap()
}

const HOSTILE: [&str; 2] =
    ["{ get seed() { throw new Error('getter'); } }", "new Proxy({ seed: 1 }, { get() { throw new Error('trap'); } })"];

#[wasm_bindgen_test]
fn serde_wasm_bindgen_lets_a_getter_or_a_trap_throw_through_wasm() {
    for source in HOSTILE {
        let value = js(source);
        let reached_the_end = std::rc::Rc::new(std::cell::Cell::new(false));
        let flag = reached_the_end.clone();
        let f = Closure::<dyn FnMut()>::new(move || {
            let _ = serde_wasm_bindgen::from_value::<ScenarioConfig>(value.clone());
            flag.set(true);
        });
        let outcome = from_js(&f);
        assert!(outcome.starts_with("threw: "), "{source}: {outcome}");
        assert!(!reached_the_end.get(), "{source}: from_value returned");
    }
}

#[wasm_bindgen_test]
fn the_own_reader_turns_them_into_type_errors() {
    for source in HOSTILE {
        let e = contact_ekf::wasm::run_scenario_js(js(source)).map(JsValue::from).unwrap_err();
        assert!(e.is_instance_of::<js_sys::TypeError>(), "{source}");
    }
}
