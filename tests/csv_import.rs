//! Recorded wrench data in, results out: the sample files, the bad files,
//! and a round trip through CSV that changes nothing.

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::model::moves::{ContactChange, Move};
use contact_ekf::model::presets::Preset;
use contact_ekf::run::config::{RecordedContact, ScenarioConfig, WrenchRow};
use contact_ekf::run::csv::{covariance_csv, parse_wrench_csv, readings_csv, traces_csv, MAX_BYTES};
use contact_ekf::run::scenario::run_scenario;
use contact_ekf::run::session::Session;

/// The files of `tests/data` these tests read, compiled in (WebAssembly has
/// no files): every file `bad-csv.json` names must be listed here.
const DATA: &[(&str, &str)] = &[
    ("bad-csv.json", include_str!("data/bad-csv.json")),
    ("paper-seq1.csv", include_str!("data/paper-seq1.csv")),
    ("experiment-contact-1.csv", include_str!("data/experiment-contact-1.csv")),
    ("experiment-contact-2.csv", include_str!("data/experiment-contact-2.csv")),
    ("experiment-contact-3.csv", include_str!("data/experiment-contact-3.csv")),
    ("experiment-contact-4.csv", include_str!("data/experiment-contact-4.csv")),
    ("bad/missing-header.csv", include_str!("data/bad/missing-header.csv")),
    ("bad/wrong-column.csv", include_str!("data/bad/wrong-column.csv")),
    ("bad/missing-mz.csv", include_str!("data/bad/missing-mz.csv")),
    ("bad/column-count.csv", include_str!("data/bad/column-count.csv")),
    ("bad/not-a-number.csv", include_str!("data/bad/not-a-number.csv")),
    ("bad/nan.csv", include_str!("data/bad/nan.csv")),
    ("bad/infinity.csv", include_str!("data/bad/infinity.csv")),
    ("bad/empty-field.csv", include_str!("data/bad/empty-field.csv")),
    ("bad/empty-contact.csv", include_str!("data/bad/empty-contact.csv")),
    ("bad/header-only.csv", include_str!("data/bad/header-only.csv")),
    ("bad/bad-contact.csv", include_str!("data/bad/bad-contact.csv")),
    ("bad/duplicate.csv", include_str!("data/bad/duplicate.csv")),
    ("bad/empty.csv", include_str!("data/bad/empty.csv")),
];

fn data(name: &str) -> String {
    let found = DATA.iter().find(|(file, _)| *file == name);
    found.unwrap_or_else(|| panic!("tests/data/{name} is not in csv_import.rs's DATA")).1.to_string()
}

fn recorded(measurements: Vec<Vec<[f64; 6]>>, moves: Vec<ContactChange>, preset: Preset) -> ScenarioConfig {
    ScenarioConfig {
        preset: Some(preset),
        measurements: Some(
            measurements.into_iter().map(|c| RecordedContact(c.into_iter().map(WrenchRow).collect())).collect(),
        ),
        moves: Some(moves),
        ..Default::default()
    }
}

#[test]
fn every_bad_file_gives_its_message() {
    let table: Vec<serde_json::Value> = serde_json::from_str(&data("bad-csv.json")).unwrap();
    assert!(table.len() >= 12);
    for case in table {
        let file = case["file"].as_str().unwrap();
        let err = parse_wrench_csv(&data(file)).expect_err(file);
        assert_eq!(err.to_string(), case["error"].as_str().unwrap(), "{file}");
    }
}

#[test]
fn files_too_big_or_too_long_are_refused_with_the_reason() {
    let big = "Fx,Fy,Fz,Mx,My,Mz\n".to_string() + &"0,1,2,3,4,5\n".repeat(MAX_BYTES / 12 + 10);
    assert_eq!(
        parse_wrench_csv(&big).unwrap_err().to_string(),
        "the file must be at most 50 MB, as this tool reads, got 50.0 MB"
    );
    let long = "Fx,Fy,Fz,Mx,My,Mz\n".to_string() + &"0,1,2,3,4,5\n".repeat(1_000_001);
    assert_eq!(
        parse_wrench_csv(&long).unwrap_err().to_string(),
        "the file has more than 1000000 data rows, more than this tool reads"
    );
}

#[test]
fn the_sample_files_run_to_identified_with_no_truth() {
    let seq1 = parse_wrench_csv(&data("paper-seq1.csv")).unwrap();
    assert_eq!(seq1.iter().map(Vec::len).collect::<Vec<_>>(), [200; 4]);
    let moves = Preset::PaperSeq1.values().moves;
    let r = run_scenario(&recorded(seq1, moves, Preset::PaperSeq1)).unwrap();
    assert!(r.identified && r.contacts.iter().all(|c| c.truth.is_none() && c.nees.is_none()));
    assert!(r.consistency.unwrap().consistent, "clean data passes NIS");

    // One file per contact, the columns in another order.
    let experiment: Vec<Vec<[f64; 6]>> =
        (1..=4).map(|k| parse_wrench_csv(&data(&format!("experiment-contact-{k}.csv"))).unwrap().remove(0)).collect();
    let r = run_scenario(&recorded(experiment, Preset::Experiment.values().moves, Preset::Experiment)).unwrap();
    assert_eq!(r.contacts.len(), 4);
    assert!((r.contacts[3].estimate.alpha_deg - 43.0).abs() < 2.0);
}

#[test]
fn simulate_export_import_gives_identical_estimates() {
    let config = ScenarioConfig {
        preset: Some(Preset::PaperSeq2),
        seed: Some(21),
        record_trace: Some(true),
        ..Default::default()
    };
    let mut simulated = Session::new(config.resolve().unwrap()).unwrap();
    simulated.run().unwrap();
    let csv = readings_csv(&simulated);
    let moves: Vec<ContactChange> = simulated.contacts()[1..].iter().map(|c| c.change.clone().unwrap()).collect();
    assert_eq!(
        moves,
        vec![
            ContactChange::single(Move::Reverse),
            ContactChange::single(Move::Turn),
            ContactChange::single(Move::Tilt { delta_deg: 26.0 })
        ]
    );
    let replay_config = ScenarioConfig {
        record_trace: Some(true),
        ..recorded(parse_wrench_csv(&csv).unwrap(), moves, Preset::PaperSeq2)
    };
    let mut replayed = Session::new(replay_config.resolve().unwrap()).unwrap();
    replayed.run().unwrap();
    assert_eq!(replayed.contacts().len(), 4);
    for (a, b) in simulated.contacts().iter().zip(replayed.contacts()) {
        assert_eq!(a.x, b.x, "contact {}", a.index);
        assert_eq!(a.P, b.P, "contact {}", a.index);
        assert_eq!(a.readings, b.readings);
    }
    assert_eq!(traces_csv(&simulated), traces_csv(&replayed));
    assert_eq!(covariance_csv(&simulated), covariance_csv(&replayed));
    let traces = traces_csv(&simulated);
    assert_eq!(traces.lines().count(), 1 + 4 * 200);
    assert!(traces.starts_with("contact,sample,force,alpha_deg,beta_deg,gamma_deg,y,z,std_force,"));
    assert_eq!(covariance_csv(&simulated).lines().count(), 1 + 4 * 6);
}
