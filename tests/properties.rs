//! Properties over many runs: P stays symmetric positive semi-definite, the
//! running filter equals the literal equations, the same seed gives the same
//! run bit for bit.
#![allow(non_snake_case)]

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::filter::estimate::{variance_from_samples, CovarianceUpdate, Estimate};

use contact_ekf::filter::ekf::ContactFilter;
use contact_ekf::model::presets::Preset;
use contact_ekf::model::rng::Rng;
use contact_ekf::model::state::PartialState;
use contact_ekf::run::config::{RecordedContact, ScenarioConfig, WrenchRow};
use contact_ekf::run::csv::parse_wrench_csv;
use contact_ekf::run::montecarlo::{run_monte_carlo, MonteCarloConfig};
use contact_ekf::run::scenario::run_scenario;
use contact_ekf::run::session::{Data, Session};
use nalgebra::SymmetricEigen;

#[cfg(not(target_arch = "wasm32"))]
use contact_ekf::run::montecarlo::system_clock;

/// Monte Carlo's clock in WebAssembly, which has no `std::time::Instant`.
#[cfg(target_arch = "wasm32")]
fn system_clock() -> f64 {
    js_sys::Date::now() / 1000.0
}

/// A random but plausible truth and seed.
fn random_config(rng: &mut Rng, form: CovarianceUpdate) -> ScenarioConfig {
    let truth = PartialState {
        force: Some(rng.uniform_in(2.0, 10.0)),
        alpha_deg: Some(rng.uniform_in(20.0, 70.0)),
        beta_deg: Some(rng.uniform_in(-10.0, 10.0)),
        gamma_deg: Some(rng.uniform_in(-15.0, 15.0)),
        y: Some(rng.uniform_in(-0.01, 0.01)),
        z: Some(rng.uniform_in(-0.01, 0.01)),
    };
    let initial = PartialState {
        force: Some(truth.force.unwrap() + rng.uniform_in(-1.0, 1.0)),
        alpha_deg: Some(truth.alpha_deg.unwrap() + rng.uniform_in(-5.0, 5.0)),
        beta_deg: Some(truth.beta_deg.unwrap() + rng.uniform_in(-5.0, 5.0)),
        gamma_deg: Some(truth.gamma_deg.unwrap() + rng.uniform_in(-5.0, 5.0)),
        y: Some(0.0),
        z: Some(0.0),
    };
    ScenarioConfig {
        truth: Some(truth),
        initial: Some(initial),
        seed: Some(rng.next_u64() >> 11),
        covariance_update: Some(form),
        ..Default::default()
    }
}

/// P as the filter computes it, before the symmetrising step: nearly
/// symmetric by itself, and positive semi-definite.
#[test]
fn covariance_stays_symmetric_positive_semi_definite() {
    let mut rng = Rng::new(2024, 0);
    let mut worst_asymmetry = 0.0f64;
    for run in 0..300 {
        let form = if run % 2 == 0 { CovarianceUpdate::Joseph } else { CovarianceUpdate::Standard };
        let config = random_config(&mut rng, form);
        let setup = config.resolve().unwrap();
        let geometry = setup.geometry;
        let mut session = Session::new(setup).unwrap();
        session.run().unwrap();
        for c in session.contacts() {
            let mut filter = ContactFilter::new(&Estimate { x: c.prior_x, P: c.prior_P, form }).unwrap();
            for z in &c.readings {
                filter.update(z, &c.r, c.turn_sign, &geometry).unwrap();
            }
            let raw = filter.raw_covariance();
            let asymmetry = (raw - raw.transpose()).norm() / raw.norm();
            worst_asymmetry = worst_asymmetry.max(asymmetry);
            assert!(asymmetry < 1e-12, "run {run}, contact {}: ‖P − Pᵀ‖/‖P‖ = {asymmetry:e}", c.index);
            // xᵀ P x ≥ 0 for every x is the symmetric part being PSD; scaled by
            // the prior so that millimetres and newtons weigh alike.
            let d =
                nalgebra::DMatrix::from_fn(6, 6, |i, j| raw[(i, j)] / (c.prior_P[(i, i)] * c.prior_P[(j, j)]).sqrt());
            let eig = SymmetricEigen::new((&d + d.transpose()) * 0.5).eigenvalues;
            assert!(eig.min() >= -1e-12, "run {run}, contact {}: eigenvalues {eig:?}", c.index);
            assert_eq!(c.P, filter.estimate().P, "the session keeps the symmetrised P");
        }
    }
    eprintln!("worst asymmetry before symmetrising: {worst_asymmetry:e}");
}

#[test]
fn running_filter_equals_the_literal_equations_in_every_contact() {
    let mut rng = Rng::new(77, 0);
    let mut configs: Vec<ScenarioConfig> = [Preset::PaperSeq1, Preset::PaperSeq2, Preset::Experiment]
        .into_iter()
        .map(|p| ScenarioConfig { preset: Some(p), ..Default::default() })
        .collect();
    configs.extend((0..20).map(|i| {
        random_config(&mut rng, if i % 2 == 0 { CovarianceUpdate::Joseph } else { CovarianceUpdate::Standard })
    }));
    let mut worst = (0.0f64, 0.0f64);
    for config in &configs {
        let setup = config.resolve().unwrap();
        let Data::Simulated { mut sim, .. } = setup.data.clone() else { unreachable!() };
        let geometry = setup.geometry;
        let form = setup.form;
        let mut session = Session::new(setup).unwrap();
        session.run().unwrap();
        for c in session.contacts() {
            // The same readings the session drew, in the same order.
            let samples = sim.contact(&c.truth.unwrap(), c.turn_sign);
            let r = variance_from_samples(&samples).unwrap();
            assert_eq!(r, c.r);
            let mut literal = Estimate { x: c.prior_x, P: c.prior_P, form };
            for z in &samples {
                literal.update_literal(z, &r, c.turn_sign, &geometry).unwrap();
            }
            let dx = (c.x - literal.x).norm() / literal.x.norm();
            let dP = (c.P - literal.P).norm() / literal.P.norm();
            worst = (worst.0.max(dx), worst.1.max(dP));
        }
    }
    eprintln!("worst relative difference: x {:e}, P {:e}", worst.0, worst.1);
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "worst relative difference: x {:e}, P {:e}", worst.0, worst.1);
}

/// The fingerprints of twenty random configs, as lines `fingerprint <i> <hex>`.
#[cfg(not(target_arch = "wasm32"))]
fn fingerprint_lines() -> Vec<String> {
    let mut rng = Rng::new(9, 0);
    (0..20)
        .map(|i| {
            let config = random_config(&mut rng, CovarianceUpdate::Joseph);
            format!("fingerprint {i} {}", run_scenario(&config).unwrap().fingerprint)
        })
        .collect()
}

/// Run by `same_seed_same_run_bit_for_bit` in a second process (native
/// only: WebAssembly has no processes).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn print_fingerprints_for_a_second_process() {
    if std::env::var_os("CONTACT_EKF_SECOND_PROCESS").is_some() {
        // The harness prints the test's name on the line the output starts.
        println!();
        for line in fingerprint_lines() {
            println!("{line}");
        }
    }
}

#[test]
fn same_seed_same_run_bit_for_bit() {
    let mut rng = Rng::new(9, 0);
    for _ in 0..20 {
        let config = random_config(&mut rng, CovarianceUpdate::Joseph);
        let a = run_scenario(&config).unwrap();
        let b = run_scenario(&config).unwrap();
        assert_eq!(a, b);
        let other = ScenarioConfig { seed: Some(config.seed.unwrap() + 1), ..config };
        assert_ne!(run_scenario(&other).unwrap().fingerprint, a.fingerprint);
    }
    // And in another process, which starts from nothing this one has set up
    // (native only: WebAssembly has no processes).
    #[cfg(not(target_arch = "wasm32"))]
    {
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "print_fingerprints_for_a_second_process", "--nocapture", "--test-threads=1"])
            .env("CONTACT_EKF_SECOND_PROCESS", "1")
            .output()
            .unwrap();
        assert!(out.status.success());
        let theirs: Vec<String> = String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .filter(|l| l.starts_with("fingerprint "))
            .map(String::from)
            .collect();
        assert_eq!(theirs, fingerprint_lines());
    }
}

/// The runs whose fingerprints are pinned in `tests/data/fingerprints.json`:
/// scenarios (with `csv`: recorded data read from that file under
/// `tests/data`) and Monte Carlo batches (`monte_carlo`). The Node tests run
/// the same file through the WebAssembly package, so native and WebAssembly
/// agree bit for bit. `CONTACT_EKF_BLESS=1 cargo test` rewrites it after a
/// deliberate change to the numbers.
#[test]
fn fingerprints_match_the_pinned_runs() {
    let pinned: Vec<serde_json::Value> = serde_json::from_str(include_str!("data/fingerprints.json")).unwrap();
    // Blessing writes the file: native only.
    let bless = cfg!(not(target_arch = "wasm32")) && std::env::var_os("CONTACT_EKF_BLESS").is_some();
    let mut out = Vec::new();
    for entry in &pinned {
        let got = if let Some(mc) = entry.get("monte_carlo") {
            let plain: contact_ekf::run::plain::Plain = serde_json::from_value(mc.clone()).unwrap();
            run_monte_carlo(&MonteCarloConfig::from_plain(plain).unwrap(), system_clock).unwrap().fingerprint
        } else {
            let mut config: ScenarioConfig = serde_json::from_value(entry["config"].clone()).unwrap();
            if let Some(file) = entry.get("csv").and_then(|f| f.as_str()) {
                // The recorded files the pinned runs read, compiled in (WebAssembly has no files).
                let text = match file {
                    "paper-seq1.csv" => include_str!("data/paper-seq1.csv"),
                    "experiment-contact-1.csv" => include_str!("data/experiment-contact-1.csv"),
                    _ => panic!("tests/data/{file} is not in fingerprints_match_the_pinned_runs's list"),
                };
                let contacts = parse_wrench_csv(text).unwrap();
                config.measurements = Some(
                    contacts.into_iter().map(|c| RecordedContact(c.into_iter().map(WrenchRow).collect())).collect(),
                );
            }
            run_scenario(&config).unwrap().fingerprint
        };
        if !bless {
            assert_eq!(got, entry["fingerprint"].as_str().unwrap(), "{entry}");
        }
        let mut blessed = entry.clone();
        blessed["fingerprint"] = got.into();
        out.push(blessed);
    }
    if bless {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fingerprints.json");
        std::fs::write(path, serde_json::to_string_pretty(&out).unwrap() + "\n").unwrap();
    }
}
