//! The reference facts of the model (docs: "Reference facts a correct
//! implementation shows"), checked on full runs.
#![allow(non_snake_case)]

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::model::moves::{ContactChange, Move, TurnMap};
use contact_ekf::model::presets::Preset;
use contact_ekf::model::state::{ALPHA, BETA, F, GAMMA, N, Y, Z};
use contact_ekf::report::print::paper_rows;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::scenario::run_scenario;
use contact_ekf::run::session::{ContactReport, Session};

fn preset(p: Preset, seed: u64) -> ScenarioConfig {
    ScenarioConfig { preset: Some(p), seed: Some(seed), ..Default::default() }
}

/// A session after its first contact (paper-seq1 set-up).
fn first_contact(seed: u64) -> Session {
    let mut s = Session::new(preset(Preset::PaperSeq1, seed).resolve().unwrap()).unwrap();
    s.step(usize::MAX).unwrap();
    s
}

fn after(change: ContactChange, seed: u64) -> ContactReport {
    let mut s = first_contact(seed);
    s.apply(change).unwrap();
    s.step(usize::MAX).unwrap();
    s.contacts()[1].clone()
}

#[test]
fn first_contact_angle_block_is_eq_15() {
    for seed in 0..20 {
        let s = first_contact(seed);
        let (k, rows) = paper_rows(&s.contacts()[0].P);
        assert_eq!(k, 0);
        for i in [ALPHA, BETA, GAMMA] {
            for j in [ALPHA, BETA, GAMMA] {
                let want = if i == j { "0.0203" } else { "-0.0102" };
                assert_eq!(rows[i][j], want, "seed {seed}: P[{i}][{j}]");
            }
        }
        // The rest prints as the paper's eq. (15) does.
        assert!(["0.0001", "0.0002"].contains(&rows[F][F].as_str()), "P_FF prints {}", rows[F][F]);
        for i in [Y, Z] {
            assert!(rows[i][i] == "0.0000", "P[{i}][{i}] prints {}", rows[i][i]);
        }
    }
}

#[test]
fn first_contact_observes_only_the_angle_sum() {
    let s = first_contact(3);
    let c = &s.contacts()[0];
    assert_eq!(c.classification.determined, [true, false, false, false, false, false]);
    // The sum α + β + γ is known to a small fraction of a degree…
    let var_sum: f64 = [ALPHA, BETA, GAMMA].iter().flat_map(|&i| [ALPHA, BETA, GAMMA].map(|j| c.P[(i, j)])).sum();
    assert!(var_sum.sqrt().to_degrees() < 0.5, "σ(α+β+γ) = {}°", var_sum.sqrt().to_degrees());
    // …and the three angles depend on one another.
    let pairs: Vec<(usize, usize)> = c.classification.dependencies.iter().map(|d| (d.a, d.b)).collect();
    for pair in [(ALPHA, BETA), (ALPHA, GAMMA), (BETA, GAMMA)] {
        assert!(pairs.contains(&pair), "missing dependency {pair:?} in {pairs:?}");
    }
    assert_eq!(c.candidates, vec![Move::Tilt { delta_deg: 26.0 }, Move::Turn, Move::Reverse]);
}

#[test]
fn one_contact_determines_one_combination_of_y_and_z() {
    let s = first_contact(5);
    let c = &s.contacts()[0];
    let tol = 0.0005;
    assert!(c.P[(Y, Y)].sqrt() > 5.0 * tol && c.P[(Z, Z)].sqrt() > 5.0 * tol);
    // The moment arm: Mx moves with sin θ · y + cos θ · z.
    let theta = c.x[ALPHA] + c.x[BETA] + c.x[GAMMA];
    let v = [theta.sin(), theta.cos()];
    let var = v[0] * v[0] * c.P[(Y, Y)] + 2.0 * v[0] * v[1] * c.P[(Y, Z)] + v[1] * v[1] * c.P[(Z, Z)];
    assert!(var.sqrt() < tol, "σ of the moment-arm combination {} m", var.sqrt());
    assert!(c.classification.dependencies.iter().any(|d| (d.a, d.b) == (Y, Z) && d.rho.abs() > 0.9));
}

#[test]
fn each_move_determines_what_it_excites() {
    for seed in 0..10 {
        let turn = after(ContactChange::single(Move::Turn), seed);
        assert_eq!(turn.classification.determined[ALPHA..=GAMMA], [false, true, false], "Turn, seed {seed}");
        let reverse = after(ContactChange::single(Move::Reverse), seed);
        assert_eq!(reverse.classification.determined[ALPHA..=GAMMA], [false, false, true], "Reverse, seed {seed}");
        let tilt = after(ContactChange::single(Move::Tilt { delta_deg: 26.0 }), seed);
        assert_eq!(tilt.classification.determined[ALPHA..=GAMMA], [false, false, false], "Tilt, seed {seed}");
        // Tilt turns the force direction, which separates y from z.
        assert!(tilt.classification.determined[Y] && tilt.classification.determined[Z], "Tilt, seed {seed}");
    }
}

#[test]
fn tilt_adds_no_angle_information() {
    let s = first_contact(8);
    let before = s.contacts()[0].P;
    let tilt = after(ContactChange::single(Move::Tilt { delta_deg: 26.0 }), 8);
    for i in [ALPHA, BETA, GAMMA] {
        let ratio = tilt.P[(i, i)] / before[(i, i)];
        assert!((ratio - 1.0).abs() < 0.02, "variance of state {i} changed by {ratio}");
    }
}

#[test]
fn both_paper_sequences_end_identified() {
    for seed in 0..20 {
        for p in [Preset::PaperSeq1, Preset::PaperSeq2] {
            let r = run_scenario(&preset(p, seed)).unwrap();
            assert_eq!(r.contacts.len(), 4, "{p:?}");
            assert!(r.identified, "{p:?} seed {seed}: {:?}", r.contacts[3].determined);
            let moves: Vec<_> = r.contacts.iter().map(|c| c.change.clone()).collect();
            assert_eq!(moves[0], None);
        }
    }
}

#[test]
fn sequence_2_determines_gamma_right_after_the_reverse() {
    for seed in 0..20 {
        let r = run_scenario(&preset(Preset::PaperSeq2, seed)).unwrap();
        assert!(!r.contacts[0].determined.gamma_deg);
        assert_eq!(r.contacts[1].change, Some(ContactChange::single(Move::Reverse)));
        assert!(r.contacts[1].determined.gamma_deg, "seed {seed}");
        assert!(!r.contacts[1].determined.alpha_deg && !r.contacts[1].determined.beta_deg);
    }
}

#[test]
fn sequence_1_determines_beta_at_the_turn() {
    // The paper reports β resolved only after the Tilt; its own equations
    // resolve it at the Turn (reproduction notes).
    let r = run_scenario(&preset(Preset::PaperSeq1, 0)).unwrap();
    assert!(r.contacts[1].determined.beta_deg);
    assert!(!r.contacts[2].determined.alpha_deg && !r.contacts[2].determined.gamma_deg);
    assert!(r.contacts[3].determined.alpha_deg && r.contacts[3].determined.gamma_deg);
}

#[test]
fn final_estimates_are_close_to_the_truth() {
    for p in [Preset::PaperSeq1, Preset::PaperSeq2] {
        let r = run_scenario(&preset(p, 11)).unwrap();
        let last = r.contacts.last().unwrap();
        let (t, e, sd) = (last.truth.unwrap().to_array(), last.estimate.to_array(), last.std.to_array());
        for i in 0..N {
            assert!((t[i] - e[i]).abs() < 4.0 * sd[i], "{p:?} state {i}: truth {} estimate {} ± {}", t[i], e[i], sd[i]);
        }
    }
}

#[test]
fn random_strategy_picks_among_candidates_and_stops_when_identified() {
    let (mut contacts, mut identified) = (0, 0);
    let runs = 200;
    for seed in 0..runs {
        let config = ScenarioConfig { seed: Some(seed), ..Default::default() };
        let r = run_scenario(&config).unwrap();
        if r.identified {
            identified += 1;
            contacts += r.contacts_used;
            assert_eq!(r.identified_at, Some(r.contacts_used));
        } else {
            // Tilt excites α but cannot determine it: a run of tilts can
            // use up the contact limit.
            assert_eq!(r.contacts_used, 10, "seed {seed} stopped early unidentified");
        }
        for (a, b) in r.contacts.iter().zip(&r.contacts[1..]) {
            let m = b.change.as_ref().unwrap();
            assert_eq!(m.0.len(), 1);
            assert!(a.candidates.contains(&m.0[0]), "seed {seed}: {m:?} not among {:?}", a.candidates);
        }
    }
    assert!(identified >= runs * 95 / 100, "{identified} of {runs} identified");
    let mean = contacts as f64 / identified as f64;
    assert!((3.5..6.0).contains(&mean), "mean contacts {mean}");
}

#[test]
fn the_map_carries_estimate_and_covariance_into_the_next_contact() {
    let mut s = first_contact(2);
    let change = ContactChange(vec![Move::Turn, Move::Reverse]);
    s.apply(change.clone()).unwrap();
    s.step(usize::MAX).unwrap();
    let (c1, c2) = (&s.contacts()[0], &s.contacts()[1]);
    let map = change.map(TurnMap::PaperEq11, s.geometry());
    assert_eq!(c2.prior_x, map.T * c1.x + map.b);
    assert_eq!(c2.prior_P, map.T * c1.P * map.T.transpose());
    assert_eq!(c2.turn_sign, -1.0);
    assert_eq!(c2.truth.unwrap(), map.state(&c1.truth.unwrap()));
}

#[test]
fn experiment_preset_runs_reverse_turn_tilt_to_alpha_43() {
    let r = run_scenario(&preset(Preset::Experiment, 0)).unwrap();
    assert_eq!(r.contacts.len(), 4);
    let last = r.contacts.last().unwrap();
    assert!((last.truth.unwrap().alpha_deg - 43.0).abs() < 1e-9);
    assert!(r.identified);
}
