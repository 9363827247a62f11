//! `runScenario` as a JavaScript caller uses it, run under Node with
//! `wasm-pack test --node`: plain objects in, plain objects out, `Error`s
//! that name the field.
#![cfg(target_arch = "wasm32")]

use contact_ekf::wasm::run_scenario_js;
use js_sys::{Array, Function, Reflect, JSON};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn js(source: &str) -> JsValue {
    Function::new_no_args(&format!("return ({source});")).call0(&JsValue::NULL).unwrap()
}

fn get(v: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(v.clone(), |v, key| match key.parse::<u32>() {
        Ok(i) => Reflect::get_u32(&v, i).unwrap(),
        Err(_) => Reflect::get(&v, &key.into()).unwrap(),
    })
}

fn num(v: &JsValue, path: &str) -> f64 {
    get(v, path).as_f64().unwrap_or_else(|| panic!("{path} is not a number"))
}

fn run(config: JsValue) -> Result<JsValue, String> {
    run_scenario_js(config).map(JsValue::from).map_err(|e| {
        assert!(e.is_instance_of::<js_sys::Error>(), "thrown value is not an Error");
        String::from(e.unchecked_into::<js_sys::Error>().message())
    })
}

#[wasm_bindgen_test]
fn paper_sequence_1_as_plain_objects() {
    let r = run(js(r#"{ preset: "paper-seq1" }"#)).unwrap();
    assert_eq!(get(&r, "identified"), JsValue::TRUE);
    assert_eq!(num(&r, "contacts_used"), 4.0);
    assert!(get(&r, "contacts.0.move").is_null());
    assert_eq!(get(&r, "contacts.1.move").as_string().as_deref(), Some("turn"));
    assert_eq!(num(&r, "contacts.2.move.tilt_deg"), 26.0);
    assert_eq!(get(&r, "contacts.3.move").as_string().as_deref(), Some("reverse"));
    assert_eq!(num(&r, "contacts.1.turn_sign"), -1.0);
    // eq. (15) in the covariance, SI units, state order F, α, β, γ, y, z.
    for i in 1..4 {
        for j in 1..4 {
            let v = num(&r, &format!("contacts.0.covariance.{i}.{j}"));
            let want = if i == j { 0.0203 } else { -0.0102 };
            assert!((v - want).abs() < 5e-5, "P[{i}][{j}] = {v}");
        }
    }
    assert_eq!(get(&r, "contacts.0.determined.force"), JsValue::TRUE);
    assert_eq!(get(&r, "contacts.0.determined.alpha_deg"), JsValue::FALSE);
    assert_eq!(num(&r, "contacts.0.truth.alpha_deg"), 38.0);
    assert!((num(&r, "contacts.3.estimate.alpha_deg") - 64.0).abs() < 0.5);
    assert!(num(&r, "contacts.3.std.y") < 0.0005);
    let deps: Array = get(&r, "contacts.0.dependencies").unchecked_into();
    assert!(deps.iter().any(|d| get(&d, "a").as_string().as_deref() == Some("alpha_deg")
        && get(&d, "b").as_string().as_deref() == Some("beta_deg")));
    let candidates = JSON::stringify(&get(&r, "contacts.0.candidates")).unwrap();
    assert_eq!(String::from(candidates), r#"[{"tilt_deg":26},"turn","reverse"]"#);
    assert!(get(&r, "contacts.0.trace").is_undefined());
}

#[wasm_bindgen_test]
fn traces_hold_one_value_per_sample() {
    let r = run(js(r#"{ preset: "paper-seq2", samples_per_contact: 120, record_trace: true }"#)).unwrap();
    for key in ["force", "alpha_deg", "beta_deg", "gamma_deg", "y", "z"] {
        for what in ["estimate", "std"] {
            let a: Array = get(&r, &format!("contacts.1.trace.{what}.{key}")).unchecked_into();
            assert_eq!(a.length(), 120, "{what}.{key}");
        }
    }
    let last = num(&r, "contacts.1.trace.estimate.gamma_deg.119");
    assert_eq!(last, num(&r, "contacts.1.estimate.gamma_deg"));
}

#[wasm_bindgen_test]
fn same_bits_as_native() {
    let pinned: Array = JSON::parse(include_str!("data/fingerprints.json")).unwrap().unchecked_into();
    assert!(pinned.length() >= 5);
    // Recorded data and Monte Carlo entries are checked from Node (tests/node).
    for entry in pinned.iter().filter(|e| get(e, "csv").is_undefined() && get(e, "monte_carlo").is_undefined()) {
        let config = get(&entry, "config");
        let r = run(config.clone()).unwrap();
        assert_eq!(
            get(&r, "fingerprint").as_string(),
            get(&entry, "fingerprint").as_string(),
            "config {}",
            String::from(JSON::stringify(&config).unwrap())
        );
    }
}

#[wasm_bindgen_test]
fn defaults_run_the_random_strategy() {
    let r = run(JsValue::UNDEFINED).unwrap();
    assert!(num(&r, "contacts_used") >= 2.0);
    let again = run(js("{}")).unwrap();
    assert_eq!(get(&r, "fingerprint").as_string(), get(&again, "fingerprint").as_string());
}

#[wasm_bindgen_test]
fn every_bad_config_throws_an_error_naming_the_field() {
    let table: Array = JSON::parse(include_str!("data/bad-configs.json")).unwrap().unchecked_into();
    for case in table.iter() {
        let config = get(&case, "config");
        let shown = String::from(JSON::stringify(&config).unwrap());
        let message = run(config).expect_err(&format!("accepted {shown}"));
        let parts: Array = get(&case, "error").unchecked_into();
        for part in parts.iter() {
            let part = part.as_string().unwrap();
            assert!(message.contains(&part), "config {shown}\n  error: {message}\n  lacks: {part}");
        }
    }
}

#[wasm_bindgen_test]
fn values_json_cannot_carry_are_refused_too() {
    let cases = [
        ("{ truth: { alpha_deg: NaN } }", "truth.alpha_deg must lie in (0°, 90°), got NaN"),
        (
            "{ noise_sigma: [0.2, 0.2, Infinity, 0.01, 0.01, 0.01] }",
            "noise_sigma[2] (Fz) must be a finite number > 0, got inf",
        ),
        ("{ prior_sigma: { force: -Infinity } }", "prior_sigma.force must be a finite number > 0"),
        ("{ moves: [{ tilt_deg: NaN }] }", "moves[0].tilt_deg must be a non-zero number of degrees"),
        (
            "{ measurements: [[[0, -3.3, -3.7, 0.34, 0, 0], [0, -3.3, NaN, 0.34, 0, 0]]] }",
            "measurements[0][1][2] (Fz) must be a finite number, got NaN",
        ),
        ("42", "config: invalid type"),
        ("[1, 2]", "config: invalid type"),
        (r#""paper-seq1""#, "config: invalid type"),
    ];
    for (source, want) in cases {
        let message = run(js(source)).expect_err(source);
        assert!(message.contains(want), "{source}\n  error: {message}\n  lacks: {want}");
    }
}

#[wasm_bindgen_test]
fn monte_carlo_as_plain_objects() {
    let r = contact_ekf::wasm::run_monte_carlo_js(js(r#"{ runs: 50, strategies: ["random", "greedy"], seed: 4 }"#))
        .map(JsValue::from)
        .unwrap();
    assert_eq!(num(&r, "runs"), 50.0);
    assert_eq!(get(&r, "strategies.0.strategy").as_string().as_deref(), Some("random"));
    assert_eq!(get(&r, "strategies.1.strategy").as_string().as_deref(), Some("greedy"));
    assert_eq!(num(&r, "strategies.1.median_contacts"), 3.0);
    let hist: Array = get(&r, "strategies.0.histogram").unchecked_into();
    assert_eq!(hist.length(), 11);
    let within = get(&r, "strategies.0.nees.within");
    assert!(within.as_bool().is_some());
    // Stepped as a worker steps it, the batch ends in the same place.
    let mut batch =
        contact_ekf::wasm::MonteCarloBatch::new(js(r#"{ runs: 50, strategies: ["random", "greedy"], seed: 4 }"#))
            .unwrap();
    assert_eq!(batch.total(), 100.0);
    while batch.step(JsValue::from(7)).unwrap() < 100.0 {}
    let stepped = JsValue::from(batch.result().unwrap());
    // Every statistic is in the fingerprint; only the time per run differs.
    assert_eq!(get(&stepped, "fingerprint").as_string(), get(&r, "fingerprint").as_string());
    assert!(num(&stepped, "strategies.0.seconds_per_run") > 0.0);
    assert!(batch.csv().unwrap().starts_with("strategy,filter,contacts,runs,share\n"));
    let err = contact_ekf::wasm::run_monte_carlo_js(js("{ runs: -3 }"))
        .map_err(|e| String::from(e.unchecked_into::<js_sys::Error>().message()));
    assert!(err.unwrap_err().contains("runs"));
}

#[wasm_bindgen_test]
fn wrench_csv_parses_into_measurements_runscenario_takes() {
    let m = contact_ekf::wasm::parse_wrench_csv_js(include_str!("data/paper-seq1.csv").into()).unwrap();
    let contacts: Array = m.clone().unchecked_into();
    assert_eq!(contacts.length(), 4);
    assert_eq!(get(&m, "0").unchecked_into::<Array>().length(), 200);
    let config = js_sys::Object::new();
    Reflect::set(&config, &"measurements".into(), &m).unwrap();
    Reflect::set(&config, &"moves".into(), &js(r#"["turn", { tilt_deg: 26 }, "reverse"]"#)).unwrap();
    Reflect::set(&config, &"preset".into(), &"paper-seq1".into()).unwrap();
    let r = run(config.into()).unwrap();
    assert_eq!(get(&r, "identified"), JsValue::TRUE);
    assert!(get(&r, "contacts.0.truth").is_undefined());
    let err = contact_ekf::wasm::parse_wrench_csv_js(include_str!("data/bad/not-a-number.csv").into())
        .map_err(|e| String::from(e.unchecked_into::<js_sys::Error>().message()));
    assert_eq!(err.unwrap_err(), "line 4, column 4 (Mx): \"abc\" is not a number");
}
