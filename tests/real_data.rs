//! Real sensor data: logs in other formats and units, a tare segment, spikes
//! gated out, and runs that are never called identified when the numbers
//! say otherwise. Checked against the truth of the simulation each log
//! was made from.

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::analysis::verdict::Status;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::scenario::run_scenario;

fn config(v: serde_json::Value) -> ScenarioConfig {
    serde_json::from_value(v).unwrap()
}

#[test]
fn nonsense_is_never_counted_as_identified() {
    // A 1e5 N bias on Fy: P shrinks as ever, but α goes to 243,848°.
    let r = run_scenario(&config(serde_json::json!({
        "preset": "paper-seq1", "mismatch": { "sensor_bias": [0, 1e5, 0, 0, 0, 0] }, "samples_per_contact": 20
    })))
    .unwrap();
    assert_eq!((r.identified, r.status, r.identified_at), (false, Status::Diverged, None));
    assert!(r.status_note.contains("α = 2.44e5° lies outside −90…90°"), "{}", r.status_note);
    // The run stops where it diverged, instead of choosing moves on nonsense.
    assert_eq!(r.contacts_used, 1);
    // A 100 N bias: F comes out negative.
    let r = run_scenario(&config(serde_json::json!({
        "preset": "paper-seq1", "mismatch": { "sensor_bias": [0, 100, 0, 0, 0, 0] }
    })))
    .unwrap();
    assert_eq!((r.identified, r.status), (false, Status::Diverged));
    assert!(r.status_note.contains("F = −51.3 N lies outside 0…1.00e6 N"), "{}", r.status_note);
    // The presets, and a small bias, stay identified.
    for preset in ["paper-seq1", "paper-seq2", "experiment"] {
        let r = run_scenario(&config(serde_json::json!({ "preset": preset }))).unwrap();
        assert_eq!((r.identified, r.status), (true, Status::Identified), "{preset}");
        assert_eq!(r.status_note, "P determines every state");
    }
}

#[test]
fn readings_far_from_the_model_are_inconsistent_not_identified() {
    // R ten times too small: NIS about 300 a sample, 100 times the 3 expected.
    let sim = run_scenario(&config(
        serde_json::json!({ "preset": "paper-seq1", "measurement_sigma": [0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005] }),
    ))
    .unwrap();
    let nis = sim.consistency.unwrap().nis.value;
    assert!(nis > 300.0, "{nis}");
    assert_eq!((sim.identified, sim.status, sim.identified_at), (false, Status::Inconsistent, None));
    assert!(
        sim.status_note.starts_with("The readings disagree with the model: the mean NIS is"),
        "{}",
        sim.status_note
    );
}
