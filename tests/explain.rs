//! One sample through the literal equations (1)–(5), as `explainSample`
//! shows it: equal to the running filter after every sample, and to the
//! equations written out by hand.
#![allow(non_snake_case)]

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::error::Kind;
use contact_ekf::model::presets::Preset;
use contact_ekf::model::state::{M, N};
use contact_ekf::report::explain::explain_sample;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::session::Session;

fn relative(a: impl IntoIterator<Item = f64>, b: impl IntoIterator<Item = f64>) -> f64 {
    let (mut diff, mut size) = (0.0, 0.0);
    for (x, y) in a.into_iter().zip(b) {
        diff += (x - y) * (x - y);
        size += y * y;
    }
    (diff / size.max(f64::MIN_POSITIVE)).sqrt()
}

fn flat<const C: usize>(m: &[[f64; C]]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

#[test]
fn every_sample_equals_the_running_filter() {
    let configs = [Preset::PaperSeq1, Preset::PaperSeq2, Preset::Experiment]
        .into_iter()
        .map(|p| ScenarioConfig { preset: Some(p), ..Default::default() })
        .chain((0..4).map(|seed| ScenarioConfig { seed: Some(seed), ..Default::default() }));
    let (mut worst_x, mut worst_P, mut samples) = (0.0f64, 0.0f64, 0);
    for config in configs {
        let mut session = Session::new(config.resolve().unwrap()).unwrap();
        loop {
            while let Some(e) = session.explain_next() {
                let e = e.unwrap();
                session.step(1).unwrap();
                let after = session.filter();
                worst_x = worst_x.max(relative(e.x_post, after.x.iter().copied()));
                worst_P = worst_P.max(relative(flat(&e.P_post), after.P.iter().copied()));
                samples += 1;
            }
            if !session.advance().unwrap() {
                break;
            }
        }
    }
    eprintln!("{samples} samples: worst relative difference x {worst_x:e}, P {worst_P:e}");
    assert!(samples >= 5000);
    assert!(worst_x < 1e-9 && worst_P < 1e-9, "x {worst_x:e}, P {worst_P:e}");
}

#[test]
fn the_quantities_are_the_equations_written_out() {
    let config = ScenarioConfig { preset: Some(Preset::PaperSeq1), ..Default::default() };
    let e = explain_sample(&config, 2, 37).unwrap();
    assert_eq!((e.contact, e.sample, e.turn_sign), (2, 37, -1.0));
    let mat = |rows: &[[f64; M]], i: usize, j: usize| rows[i][j];
    // ν = z − h; S = H P Hᵀ + R; K S = P Hᵀ; x⁺ = x⁻ + K ν.
    for c in 0..M {
        assert_eq!(e.innovation[c], e.z[c] - e.h[c]);
    }
    for a in 0..M {
        for b in 0..M {
            let hph: f64 = (0..N).map(|i| (0..N).map(|j| e.H[a][i] * e.P_prior[i][j] * e.H[b][j]).sum::<f64>()).sum();
            assert!((e.S[a][b] - hph - mat(&e.R, a, b)).abs() <= 1e-12 * e.S[a][a].abs().max(1.0));
        }
    }
    for i in 0..N {
        for b in 0..M {
            let ks: f64 = (0..M).map(|a| e.K[i][a] * e.S[a][b]).sum();
            let ph: f64 = (0..N).map(|j| e.P_prior[i][j] * e.H[b][j]).sum();
            assert!((ks - ph).abs() <= 1e-9 * ph.abs().max(1e-12), "K S ≠ P Hᵀ at {i},{b}: {ks} vs {ph}");
        }
        let moved: f64 = (0..M).map(|a| e.K[i][a] * e.innovation[a]).sum();
        assert!((e.x_post[i] - e.x_prior[i] - moved).abs() <= 1e-12 * e.x_prior[i].abs().max(1.0));
    }
    // Fx, My and Mz carry no information: their rows of H and columns of K are zero.
    for c in [0, 4, 5] {
        assert!(e.H[c].iter().all(|&v| v == 0.0), "H row {c}");
        assert!((0..N).all(|i| e.K[i][c] == 0.0), "K column {c}");
    }
    assert!(e.nis > 0.0 && e.nis.is_finite());
    // The next sample starts where this one ended (the running filter's
    // estimate, equal to the literal one to rounding).
    let next = explain_sample(&config, 2, 38).unwrap();
    assert!(relative(next.x_prior, e.x_post) < 1e-12);
    assert!(relative(flat(&next.P_prior), flat(&e.P_post)) < 1e-12);
}

#[test]
fn a_contact_or_sample_the_run_does_not_have_is_refused_by_name() {
    let config = ScenarioConfig { preset: Some(Preset::PaperSeq1), ..Default::default() };
    for (contact, sample, path, text) in [
        (0, 1, "contact", "contact must be a whole number from 1, got 0"),
        (5, 1, "contact", "contact must be at most 4, the contacts this run makes, got 5"),
        (1, 0, "sample", "sample must lie in 1..=200, got 0"),
        (4, 201, "sample", "sample must lie in 1..=200, got 201"),
    ] {
        let e = explain_sample(&config, contact, sample).unwrap_err();
        assert_eq!((e.kind, e.path.as_str(), e.to_string().as_str()), (Kind::Range, path, text));
    }
}

#[test]
fn the_nis_of_one_sample_counts_six_channels_and_the_runs_the_three_informative_ones() {
    use contact_ekf::app::controller::App;
    use contact_ekf::model::measurement::INFORMATIVE;
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    app.finish_contact().unwrap();
    let samples = 200;
    let (mut all, mut informative) = (0.0, 0.0);
    for j in 1..=samples {
        let e = app.explain(Some((1, j))).unwrap();
        // S is R on the channels H does not inform, apart from the others:
        // they add ν²/R, their noise alone, to the six channels' NIS.
        for z in (0..M).filter(|c| !INFORMATIVE.contains(c)) {
            assert_eq!(e.H[z], [0.0; N], "sample {j}");
            assert!((0..M).all(|c| c == z || e.S[z][c] == 0.0), "sample {j}: {:?}", e.S[z]);
            assert_eq!(e.S[z][z], e.R[z][z], "sample {j}");
        }
        let zero: f64 = (0..M).filter(|c| !INFORMATIVE.contains(c)).map(|c| e.innovation[c].powi(2) / e.R[c][c]).sum();
        assert!(
            (e.nis - (e.nis_informative + zero)).abs() <= 1e-9 * e.nis,
            "sample {j}: {} vs {} + {zero}",
            e.nis,
            e.nis_informative
        );
        all += e.nis;
        informative += e.nis_informative;
    }
    let (all, informative) = (all / samples as f64, informative / samples as f64);
    // The run's own NIS of the contact is the informative part's mean.
    let run = app.result().contacts[0].nis;
    assert!((informative - run.value).abs() <= 1e-9 * run.value, "{informative} vs the run's {}", run.value);
    assert_eq!(run.dof, 3 * samples);
    assert!(run.within, "{run:?}");
    // Six channels: mean 6, within the 95% bounds of χ²(1200)/200.
    assert!((5.53..=6.49).contains(&all), "mean NIS over six channels {all}");
}
