//! Bad configs give an error naming the field and what was expected, from
//! Rust as from JS (the WebAssembly tests read the same table).

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::plain::Plain;
use contact_ekf::run::scenario::run_scenario;

/// Parse and run as `runScenario` does: the value read whole, then as a
/// config, then the run.
fn run(config: &serde_json::Value) -> Result<(), String> {
    let plain: Plain = serde_json::from_value(config.clone()).unwrap();
    let config: ScenarioConfig = plain.read().map_err(|e| format!("config: {e}"))?;
    run_scenario(&config).map(|_| ()).map_err(|e| e.to_string())
}

#[test]
fn every_bad_config_names_what_is_wrong() {
    let table: Vec<serde_json::Value> = serde_json::from_str(include_str!("data/bad-configs.json")).unwrap();
    assert!(table.len() > 30);
    for case in &table {
        let err = run(&case["config"]).expect_err(&format!("accepted {}", case["config"]));
        for part in case["error"].as_array().unwrap() {
            let part = part.as_str().unwrap();
            assert!(err.contains(part), "config {}\n  error: {err}\n  lacks: {part}", case["config"]);
        }
    }
}

#[test]
fn recorded_measurements_run_without_truth() {
    // Two contacts recorded from a simulation, fed back as data.
    let sim =
        run_scenario(&ScenarioConfig { samples_per_contact: Some(50), moves: Some(vec![]), ..Default::default() })
            .unwrap();
    assert_eq!(sim.contacts.len(), 1);
    let config: ScenarioConfig = serde_json::from_value(serde_json::json!({
        "measurements": [
            [[0.01, -3.35, -3.72, 0.345, 0.0, 0.0], [-0.02, -3.31, -3.70, 0.342, 0.001, 0.0], [0.0, -3.36, -3.75, 0.35, 0.0, -0.001]],
            [[0.0, 3.9, -3.1, -0.41, 0.0, 0.0], [0.01, 3.85, -3.12, -0.405, 0.0, 0.001], [0.0, 3.88, -3.09, -0.409, 0.0, 0.0]]
        ],
        "moves": ["turn"]
    }))
    .unwrap();
    let r = run_scenario(&config).unwrap();
    assert_eq!(r.contacts.len(), 2);
    assert!(r.contacts.iter().all(|c| c.truth.is_none()));
    assert_eq!(r.contacts[1].turn_sign, -1);
    assert_eq!(r.contacts[1].samples, 3);
}
