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

/// Paper sequence 1 as a sensor would log it: each contact's readings, the
/// moves made, and the truth after the last contact (user units).
fn recorded_run() -> (Vec<Vec<[f64; 6]>>, serde_json::Value, [f64; 6]) {
    use contact_ekf::run::session::Session;
    let config = config(serde_json::json!({ "preset": "paper-seq1" }));
    let mut s = Session::new(config.resolve().unwrap()).unwrap();
    s.run().unwrap();
    let contacts: Vec<Vec<[f64; 6]>> =
        s.contacts().iter().map(|c| c.readings.iter().map(|z| std::array::from_fn(|i| z[i])).collect()).collect();
    let moves: Vec<_> = s.contacts().iter().filter_map(|c| c.change.clone()).collect();
    let t = s.contacts().last().unwrap().truth.unwrap();
    let to_user = contact_ekf::model::state::TO_USER;
    (contacts, serde_json::to_value(moves).unwrap(), std::array::from_fn(|i| t[i] * to_user[i]))
}

/// A log with a +2 N bias on Fz and +0.05 N·m on Mx, two 40 N spikes on Fy
/// in the first contact, and `tare` unloaded samples before it (the bias
/// plus the sensor's noise, taken from the last contact's scatter).
fn biased_log(tare: usize) -> (Vec<Vec<[f64; 6]>>, serde_json::Value, [f64; 6]) {
    let (mut contacts, moves, truth) = recorded_run();
    let bias = [0.0, 0.0, 2.0, 0.05, 0.0, 0.0];
    let last = contacts.last().unwrap().clone();
    let mean: [f64; 6] = std::array::from_fn(|i| last.iter().map(|z| z[i]).sum::<f64>() / last.len() as f64);
    let unloaded: Vec<[f64; 6]> = last.iter().take(tare).map(|z| std::array::from_fn(|i| z[i] - mean[i])).collect();
    for z in contacts.iter_mut().flatten() {
        for i in 0..6 {
            z[i] += bias[i];
        }
    }
    contacts[0][50][1] += 40.0;
    contacts[0][120][1] -= 40.0;
    let mut first: Vec<[f64; 6]> = unloaded.iter().map(|z| std::array::from_fn(|i| z[i] + bias[i])).collect();
    first.extend(contacts[0].iter().copied());
    contacts[0] = first;
    (contacts, moves, truth)
}

fn run_log(
    contacts: &[Vec<[f64; 6]>],
    moves: &serde_json::Value,
    extra: serde_json::Value,
) -> contact_ekf::run::scenario::ScenarioResult {
    let mut v = serde_json::json!({ "preset": "paper-seq1", "measurements": contacts, "moves": moves });
    for (k, x) in extra.as_object().unwrap() {
        v[k] = x.clone();
    }
    run_scenario(&config(v)).unwrap()
}

#[test]
fn a_tare_segment_and_a_gate_recover_the_truth_from_a_biased_log_with_spikes() {
    let (contacts, moves, truth) = biased_log(100);
    let err = |r: &contact_ekf::run::scenario::ScenarioResult| {
        let e = r.contacts.last().unwrap().estimate.to_array();
        std::array::from_fn::<f64, 6, _>(|i| e[i] - truth[i])
    };
    // As the log is, the tare segment filtered as if in contact: F and the
    // angles are far off, and nothing says identified.
    let plain = run_log(&contacts, &moves, serde_json::json!({}));
    let e = err(&plain);
    assert!(e[0].abs() > 0.3, "F error {}", e[0]);
    assert!(!plain.identified, "{:?}", plain.status);
    // The first 100 samples as the tare: the bias is subtracted and R comes
    // from the unloaded readings; the gate keeps the two spikes out.
    let fixed = run_log(&contacts, &moves, serde_json::json!({ "tare": { "samples": 100 }, "gate": 0.999 }));
    assert_eq!(fixed.status, Status::Identified, "{}", fixed.status_note);
    let e = err(&fixed);
    let sd = fixed.contacts.last().unwrap().std.to_array();
    for i in 0..6 {
        assert!(e[i].abs() < 4.0 * sd[i], "state {i}: error {} against σ {}", e[i], sd[i]);
    }
    assert!(fixed.contacts[0].gated >= 2, "gated {}", fixed.contacts[0].gated);
    assert!(fixed.contacts.iter().map(|c| c.gated).sum::<usize>() <= 10);
    assert_eq!(fixed.contacts[0].samples, contacts[0].len() - 100);
    assert!(fixed.consistency.unwrap().nis.value < 4.0);
    // Without the gate the spikes pull the estimate; the tare alone is not enough.
    let tare_only = run_log(&contacts, &moves, serde_json::json!({ "tare": { "samples": 100 } }));
    assert!(tare_only.consistency.unwrap().nis.value > fixed.consistency.unwrap().nis.value);
    // The same tare as a separate recording gives the same run.
    let readings: Vec<[f64; 6]> = contacts[0][..100].to_vec();
    let mut rest = contacts.clone();
    rest[0].drain(..100);
    let separate = run_log(&rest, &moves, serde_json::json!({ "tare": { "readings": readings }, "gate": 0.999 }));
    assert_eq!(separate.fingerprint, fixed.fingerprint);
}

#[test]
fn a_bad_tare_or_gate_is_refused_by_name() {
    let (contacts, moves, _) = biased_log(10);
    let refused = |extra: serde_json::Value| {
        let mut v = serde_json::json!({ "preset": "paper-seq1", "measurements": contacts, "moves": moves });
        for (k, x) in extra.as_object().unwrap() {
            v[k] = x.clone();
        }
        run_scenario(&config(v)).unwrap_err().to_string()
    };
    assert!(refused(serde_json::json!({ "gate": 1.0 }))
        .starts_with("gate must be a probability from 0.5 up to, not including, 1"));
    assert!(refused(serde_json::json!({ "gate": 0.2 })).starts_with("gate must be"));
    assert!(refused(serde_json::json!({ "tare": { "samples": 1 } })).starts_with("tare.samples must lie in 2..="));
    assert!(refused(serde_json::json!({ "tare": { "samples": 100000 } })).starts_with("tare.samples must lie in 2..="));
    assert!(refused(serde_json::json!({ "tare": {} })).starts_with("tare: give exactly one of samples"));
    assert!(refused(serde_json::json!({ "tare": { "readings": [[0, 0, 0, 0, 0, 0]] } }))
        .starts_with("tare.readings must hold from 2"));
    let sim = run_scenario(&config(serde_json::json!({ "tare": { "samples": 10 } }))).unwrap_err().to_string();
    assert!(sim.starts_with("tare: only recorded measurements take it"), "{sim}");
}
