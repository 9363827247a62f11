//! Properties over many runs: P stays symmetric positive semi-definite, the
//! running filter equals the literal equations, the same seed gives the same
//! run bit for bit.
#![cfg(not(target_arch = "wasm32"))]
#![allow(non_snake_case)]

use contact_ekf::ekf::{variance_from_samples, CovarianceUpdate, Ekf};
use contact_ekf::presets::Preset;
use contact_ekf::rng::Rng;
use contact_ekf::scenario::{run_scenario, ScenarioConfig};
use contact_ekf::session::{Data, Session};
use contact_ekf::state::PartialState;
use nalgebra::SymmetricEigen;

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

#[test]
fn covariance_stays_symmetric_positive_semi_definite() {
    let mut rng = Rng::new(2024, 0);
    for run in 0..300 {
        let form = if run % 2 == 0 { CovarianceUpdate::Joseph } else { CovarianceUpdate::Standard };
        let config = random_config(&mut rng, form);
        let mut session = Session::new(config.resolve().unwrap()).unwrap();
        session.run().unwrap();
        for c in session.contacts() {
            assert_eq!(c.P, c.P.transpose(), "run {run}, contact {}: P not symmetric", c.index);
            let eig = SymmetricEigen::new(c.P).eigenvalues;
            let largest = eig.max();
            assert!(eig.min() >= -1e-12 * largest, "run {run}, contact {}: eigenvalues {eig:?}", c.index);
        }
    }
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
            let mut literal = Ekf { x: c.prior_x, P: c.prior_P, form };
            for z in &samples {
                literal.update_batch(z, &r, c.turn_sign, &geometry).unwrap();
            }
            let dx = (c.x - literal.x).norm() / literal.x.norm();
            let dP = (c.P - literal.P).norm() / literal.P.norm();
            worst = (worst.0.max(dx), worst.1.max(dP));
        }
    }
    eprintln!("worst relative difference: x {:e}, P {:e}", worst.0, worst.1);
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "worst relative difference: x {:e}, P {:e}", worst.0, worst.1);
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
}

/// The runs whose fingerprints are pinned in `tests/data/fingerprints.json`;
/// the WebAssembly tests check the same file, so native and WASM agree bit
/// for bit. `CONTACT_EKF_BLESS=1 cargo test` rewrites it after a deliberate
/// change to the numbers.
#[test]
fn fingerprints_match_the_pinned_runs() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fingerprints.json");
    let pinned: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let bless = std::env::var_os("CONTACT_EKF_BLESS").is_some();
    let mut out = Vec::new();
    for entry in &pinned {
        let config: ScenarioConfig = serde_json::from_value(entry["config"].clone()).unwrap();
        let got = run_scenario(&config).unwrap().fingerprint;
        if !bless {
            assert_eq!(got, entry["fingerprint"].as_str().unwrap(), "config {}", entry["config"]);
        }
        out.push(serde_json::json!({ "config": entry["config"], "fingerprint": got }));
    }
    if bless {
        std::fs::write(path, serde_json::to_string_pretty(&out).unwrap() + "\n").unwrap();
    }
}
