//! Beyond the paper: choosing contacts by information, combined moves,
//! strategies compared over many runs, and consistency checks.

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::model::moves::{ContactChange, Move};
use contact_ekf::model::presets::Preset;
use contact_ekf::model::simulate::Mismatch;
use contact_ekf::model::state::{ALPHA, BETA, GAMMA};
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::montecarlo::{run_monte_carlo, MonteCarloConfig, MonteCarloResult};
use contact_ekf::run::scenario::run_scenario;
use contact_ekf::run::session::Session;
use contact_ekf::run::strategy::StrategyKind;

#[cfg(not(target_arch = "wasm32"))]
use contact_ekf::run::montecarlo::system_clock;

/// Monte Carlo's clock in WebAssembly, which has no `std::time::Instant`.
#[cfg(target_arch = "wasm32")]
fn system_clock() -> f64 {
    js_sys::Date::now() / 1000.0
}

fn with(kind: StrategyKind, seed: u64) -> ScenarioConfig {
    ScenarioConfig { strategy: Some(kind), seed: Some(seed), ..Default::default() }
}

#[test]
fn greedy_needs_fewer_contacts_than_random_and_never_fails_where_random_succeeds() {
    let (mut random_sum, mut greedy_sum, mut random_ok) = (0, 0, 0);
    let runs = 300;
    for seed in 0..runs {
        let random = run_scenario(&with(StrategyKind::Random, seed)).unwrap();
        let greedy = run_scenario(&with(StrategyKind::Greedy, seed)).unwrap();
        assert!(greedy.identified || !random.identified, "seed {seed}: random identified, greedy did not");
        if random.identified {
            random_ok += 1;
            random_sum += random.contacts_used;
            greedy_sum += greedy.contacts_used;
        }
    }
    let (random_mean, greedy_mean) = (random_sum as f64 / random_ok as f64, greedy_sum as f64 / random_ok as f64);
    assert!(greedy_mean < random_mean, "greedy {greedy_mean} vs random {random_mean}");
    // Three angles, one sum per contact: three contacts is the floor.
    assert!((3.0..3.2).contains(&greedy_mean), "greedy needs {greedy_mean} contacts on average");
    assert!(random_mean > 4.0, "random needs {random_mean} contacts on average");
}

#[test]
fn greedy_and_eigen_choose_combined_moves_and_end_identified() {
    for kind in [StrategyKind::Greedy, StrategyKind::Eigen] {
        let mut combined = 0;
        for seed in 0..100 {
            let r = run_scenario(&with(kind, seed)).unwrap();
            assert!(r.identified, "{kind:?} seed {seed}");
            assert_eq!(r.contacts_used, 3, "{kind:?} seed {seed}");
            combined += r.contacts.iter().filter(|c| c.change.as_ref().is_some_and(|m| m.0.len() > 1)).count();
        }
        assert!(combined > 0, "{kind:?} never combined moves");
    }
}

fn sequence(changes: &[ContactChange], seed: u64) -> Session {
    let mut s = Session::new(ScenarioConfig { seed: Some(seed), ..Default::default() }.resolve().unwrap()).unwrap();
    s.step(usize::MAX).unwrap();
    for c in changes {
        s.apply(c.clone()).unwrap();
        s.step(usize::MAX).unwrap();
    }
    s
}

#[test]
fn turn_and_reverse_in_one_change_determine_alpha_one_contact_sooner() {
    let both = ContactChange(vec![Move::Turn, Move::Reverse]);
    for seed in 0..10 {
        // Together: the second contact observes α − β − γ beside α + β + γ, so α is known at once.
        let together = sequence(std::slice::from_ref(&both), seed);
        let d = together.contacts()[1].classification.determined;
        assert!(d[ALPHA] && !d[BETA] && !d[GAMMA], "seed {seed}: {d:?}");
        // Apart: α is known only after the third contact.
        let apart = sequence(&[ContactChange::single(Move::Turn), ContactChange::single(Move::Reverse)], seed);
        assert!(!apart.contacts()[1].classification.determined[ALPHA]);
        assert!(apart.contacts()[2].classification.determined[ALPHA]);
        // Everything still takes three contacts either way: β and γ need a
        // contact where they enter with opposite signs.
        let finished = sequence(&[both.clone(), ContactChange::single(Move::Turn)], seed);
        assert!(finished.identified() && apart.identified());
    }
}

#[test]
fn predicted_gains_rank_the_moves_as_the_next_contact_bears_out() {
    let mut s = Session::new(ScenarioConfig::default().resolve().unwrap()).unwrap();
    s.step(usize::MAX).unwrap();
    let gains = s.predicted_gains();
    assert_eq!(gains.len(), 7);
    let gain = |words: &str| gains.iter().find(|(c, _)| c.words() == words).unwrap().1;
    // A Tilt alone brings no angle information; a Turn or a Reverse does.
    assert!(gain("Turn") > gain("Tilt") + 5.0 && gain("Reverse") > gain("Tilt") + 5.0, "{gains:?}");
    // The prediction holds up: after the Turn, β's σ is what it predicted.
    let before = s.contacts()[0].P;
    s.apply(ContactChange::single(Move::Turn)).unwrap();
    s.step(usize::MAX).unwrap();
    let after = s.contacts()[1].P;
    let open = [ALPHA, BETA, GAMMA, 4, 5];
    let logdet = |p: &contact_ekf::model::state::Covariance| {
        let mut b = contact_ekf::model::state::Covariance::identity();
        for &i in &open {
            for &j in &open {
                b[(i, j)] = p[(i, j)];
            }
        }
        b.determinant().ln()
    };
    let actual = logdet(&before) - logdet(&after);
    assert!((actual - gain("Turn")).abs() < 0.1 * actual, "predicted {} nats, got {actual}", gain("Turn"));
}

#[test]
fn clean_runs_are_consistent_over_a_batch() {
    for preset in [Preset::PaperSeq1, Preset::PaperSeq2] {
        let runs = 400;
        let (mut sum, mut within) = (0.0, 0);
        for seed in 0..runs {
            let r =
                run_scenario(&ScenarioConfig { preset: Some(preset), seed: Some(seed), ..Default::default() }).unwrap();
            let c = r.consistency.unwrap();
            let nees = c.nees.unwrap();
            sum += nees.value;
            within += c.consistent as usize;
        }
        let mean = sum / runs as f64;
        let band = contact_ekf::analysis::consistency::Check::mean_of(mean, 6, runs as usize);
        assert!(band.within, "{preset:?}: mean NEES {mean} outside [{}, {}]", band.low, band.high);
        // Per run NIS against its 95% band and NEES against the band's upper
        // end (97.5%): some 93% of clean runs pass both, and at most a few
        // per cent fewer or more by chance.
        assert!((0.88..0.995).contains(&(within as f64 / runs as f64)), "{preset:?}: {within} of {runs} consistent");
        // The preset itself, with its default seed, passes.
        let r = run_scenario(&ScenarioConfig { preset: Some(preset), ..Default::default() }).unwrap();
        assert!(r.consistency.unwrap().consistent, "{preset:?} seed 0 flagged");
    }
}

#[test]
fn the_mismatched_experiment_is_flagged_and_the_clean_one_is_not() {
    let flagged = run_scenario(&ScenarioConfig { preset: Some(Preset::Experiment), ..Default::default() }).unwrap();
    let c = flagged.consistency.unwrap();
    assert!(!c.consistent);
    let nees = c.nees.unwrap();
    assert!(nees.value > 10.0 * nees.high, "NEES {} against {}", nees.value, nees.high);
    let clean =
        ScenarioConfig { preset: Some(Preset::Experiment), mismatch: Some(Mismatch::default()), ..Default::default() };
    assert!(run_scenario(&clean).unwrap().consistency.unwrap().consistent);
}

#[test]
fn recorded_data_gets_a_nis_check_and_no_nees() {
    let sim = run_scenario(&ScenarioConfig {
        preset: Some(Preset::PaperSeq1),
        record_trace: Some(false),
        ..Default::default()
    })
    .unwrap();
    assert!(sim.contacts.iter().all(|c| c.nees.is_some() && c.nis.within));
    let config: ScenarioConfig = serde_json::from_value(serde_json::json!({
        "measurements": [[[0.01, -3.35, -3.72, 0.345, 0.0, 0.0], [-0.02, -3.31, -3.70, 0.342, 0.001, 0.0], [0.0, -3.36, -3.75, 0.35, 0.0, -0.001]]]
    }))
    .unwrap();
    let r = run_scenario(&config).unwrap();
    assert!(r.contacts[0].nees.is_none());
    assert!(r.consistency.unwrap().nees.is_none());
    assert_eq!(r.contacts[0].nis.dof, 9);
}

#[test]
fn monte_carlo_compares_strategies_on_the_same_runs() {
    let config = MonteCarloConfig {
        runs: Some(400),
        strategies: Some(vec![StrategyKind::Random, StrategyKind::Greedy, StrategyKind::Eigen]),
        ..Default::default()
    };
    // The same config gives the same batch (all but the time it took).
    let untimed = |mut r: MonteCarloResult| {
        r.strategies.iter_mut().for_each(|s| s.seconds_per_run = 0.0);
        r
    };
    let r = run_monte_carlo(&config, system_clock).unwrap();
    assert_eq!(
        untimed(r.clone()),
        untimed(run_monte_carlo(&config, system_clock).unwrap()),
        "the same config gives the same batch"
    );
    let [random, greedy, eigen] = [&r.strategies[0], &r.strategies[1], &r.strategies[2]];
    for s in [random, greedy, eigen] {
        assert_eq!(s.runs, 400);
        assert_eq!(s.errors, 0, "{:?}: {:?}", s.strategy, s.first_error);
        assert_eq!(s.histogram.iter().sum::<usize>(), s.identified);
        assert!((s.not_identified - (400 - s.identified) as f64 / 400.0).abs() < 1e-12);
        for e in s.error_sigma.to_array() {
            assert!((0.8..1.3).contains(&e), "{:?}: final error {e} σ", s.strategy);
        }
    }
    assert!(greedy.mean_contacts.unwrap() < random.mean_contacts.unwrap());
    assert!(random.max_contacts_needed >= 8, "random's longest run took {}", random.max_contacts_needed);
    assert_eq!(greedy.median_contacts, 3);
    let table = r.table();
    assert_eq!(table.len(), 3);
    assert_eq!((table[1].strategy, table[1].filter), ("greedy", None), "one filter: rows named by strategy alone");
    assert_eq!(table[1].median_contacts, 3);
    for (row, s) in table.iter().zip(&r.strategies) {
        assert_eq!((row.nees, row.nis), (s.nees, s.nis));
        assert!((3.0..3.1).contains(&row.nis.value), "{:?}", row.nis);
        assert!(row.worst_error_sigma >= s.error_sigma.alpha_deg && row.ms_per_run > 0.0, "{row:?}");
        assert_eq!(row.not_identified_percent, 100.0 * s.not_identified);
    }
    let csv = r.to_csv();
    assert!(csv.starts_with("strategy,filter,contacts,runs,share\nrandom,ekf,1,0,0.000000\n"), "{csv}");
    assert_eq!(csv.lines().filter(|l| l.starts_with("greedy,ekf,")).count(), 10 + 1 + 1);
    // The summary: every statistic of the table, the bands as numbers.
    let summary: Vec<&str> = csv.split("\n\n").nth(1).unwrap().lines().collect();
    let header: Vec<&str> = summary[0].split(',').collect();
    assert_eq!(header.len(), 24);
    assert_eq!(&header[..2], ["strategy", "filter"]);
    for row in &summary[1..] {
        assert_eq!(row.split(',').count(), header.len(), "{row}");
    }
    let random: Vec<&str> = summary[1].split(',').collect();
    let at = |name: &str| random[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(at("pooled_nis").parse::<f64>().unwrap(), (r.strategies[0].nis.value * 1e4).round() / 1e4);
    assert_eq!(at("nis_within"), r.strategies[0].nis.within.to_string());
}

#[test]
fn monte_carlo_refuses_what_it_cannot_do() {
    let parse = |v: serde_json::Value| -> Result<MonteCarloConfig, String> {
        let plain: contact_ekf::run::plain::Plain = serde_json::from_value(v).unwrap();
        MonteCarloConfig::from_plain(plain).map_err(|e| e.to_string())
    };
    let cases = [
        (serde_json::json!({ "runs": 0 }), "runs must lie in 1..=100000, got 0"),
        (serde_json::json!({ "runs": 200000 }), "runs must lie in 1..=100000, got 200000"),
        (serde_json::json!({ "strategies": [] }), "strategies must name from 1 to 4 strategies, got 0"),
        (serde_json::json!({ "strategies": ["random", "greedy", "random"] }), "strategies: \"random\" appears twice"),
        (
            serde_json::json!({ "runs": 100000, "strategies": ["random", "greedy"], "samples_per_contact": 20000, "max_contacts": 100 }),
            "runs must keep runs × the work of one run of every row at most 200,000,000 EKF samples (the work of one batch; a row is a strategy with a filter, a run makes up to max_contacts contacts of samples_per_contact samples, and a sample costs 1 with the EKF, 5 with the iterated EKF or the UKF, and 10 × the contacts so far with the batch estimate, which solves again over all of them), got 100,000 × 4,000,000 (20,000 samples × 100 contacts) = 400,000,000,000",
        ),
        (
            serde_json::json!({ "runs": 10000, "filters": ["ekf", "batch"] }),
            "got 10,000 × 112,000 (200 samples × 10 contacts) = 1,120,000,000",
        ),
        (serde_json::json!({ "filters": [] }), "filters must name from 1 to 4 filters, got 0"),
        (serde_json::json!({ "filters": ["ukf", "ukf"] }), "filters: \"ukf\" appears twice"),
        (
            serde_json::json!({ "truth": { "force": 5 } }),
            "truth: a Monte Carlo batch draws each run's truth from truth_ranges",
        ),
        (
            serde_json::json!({ "truth_ranges": { "force": [8, 3] } }),
            "truth_ranges.force must be [low, high] with low ≤ high, got [8, 3]",
        ),
        (
            serde_json::json!({ "truth_ranges": { "alpha_deg": [10, 95] } }),
            "truth_ranges (high ends).alpha_deg must lie in (0°, 90°), got 95",
        ),
    ];
    for (json, want) in cases {
        let err = parse(json.clone())
            .and_then(|c| run_monte_carlo(&c, system_clock).map(|_| ()).map_err(|e| e.to_string()))
            .expect_err(&json.to_string());
        assert!(err.contains(want), "{json}: {err}");
    }
    for (json, want) in [
        (serde_json::json!({ "strategies": ["random", "annealing"] }), "strategies[1]: unknown variant `annealing`"),
        (serde_json::json!({ "filters": ["ekf", "kalman"] }), "filters[1]: unknown variant `kalman`"),
        (serde_json::json!({ "runz": 10 }), "unknown field `runz`"),
        (serde_json::json!({ "truth_ranges": { "force": [3] } }), "truth_ranges.force: invalid length 1"),
        (serde_json::json!({ "noise_sigma": [0.2] }), "noise_sigma: invalid length 1"),
    ] {
        let err = parse(json.clone()).map(|_| ()).expect_err(&json.to_string());
        assert!(err.contains(want), "{json}: {err}");
    }
}

#[test]
fn a_batch_made_in_chunks_elsewhere_and_recorded_in_order_is_the_same_batch() {
    use contact_ekf::model::presets::TruthRanges;
    use contact_ekf::run::montecarlo::{MonteCarlo, Outcome};
    type Runs = Vec<(Outcome, f64)>;
    // Wide angles: some runs tilt past 90° and fail, so messages travel too.
    let mut ranges = TruthRanges::default();
    ranges.0.alpha_deg = [6.0, 84.0];
    let config = MonteCarloConfig {
        runs: Some(150),
        strategies: Some(vec![StrategyKind::Random, StrategyKind::Greedy]),
        truth_ranges: Some(ranges),
        ..Default::default()
    };
    let mut whole = MonteCarlo::new(&config, system_clock).unwrap();
    whole.step(usize::MAX);
    let want = whole.result().unwrap();
    assert!(want.strategies.iter().any(|s| s.errors > 0), "no run failed: the messages go untested");

    // Two "workers" make chunks in an order of their own; the page records them in order.
    let (a, b) = (MonteCarlo::new(&config, system_clock).unwrap(), MonteCarlo::new(&config, system_clock).unwrap());
    let mut chunks: Vec<(usize, Runs)> =
        (0..300).step_by(37).map(|start| (start, if start % 2 == 0 { &a } else { &b }.outcomes(start, 37))).collect();
    assert_eq!(chunks.last().unwrap().1.len(), 300 % 37);
    chunks.reverse();
    let mut merged = MonteCarlo::new(&config, system_clock).unwrap();
    let before = merged.result().unwrap();
    let (first, rest) = chunks.split_last().unwrap();

    // Out of turn, too many or impossible: an error naming it, and nothing recorded.
    let bad = |f: &dyn Fn(&mut Runs)| {
        let mut c = first.1.clone();
        f(&mut c);
        (0, c)
    };
    let done = |identified_at| Outcome::Done { identified_at, last: None, nis: (3.0, 1) };
    let forged = |nis: f64, samples: usize, last| Outcome::Done { identified_at: None, last, nis: (nis, samples) };
    let cases: Vec<((usize, Runs), &str)> = vec![
        (rest[0].clone(), "start must be 0, the next run to record, got"),
        (bad(&|c| c.extend(a.outcomes(0, 300))), "runs must be at most the 300 runs left, got 337"),
        (bad(&|c| c[1] = (done(Some(11)), 0.0)), "runs[1].identified_at must be a contact in 1..=10, got 11"),
        (bad(&|c| c[1] = (done(Some(0)), 0.0)), "runs[1].identified_at must be a contact in 1..=10, got 0"),
        (bad(&|c| c[0].1 = f64::NAN), "runs[0].seconds must be finite and ≥ 0, got NaN"),
        (bad(&|c| c[2].1 = -1.0), "runs[2].seconds must be finite and ≥ 0, got -1"),
        // Forged numbers: every value of a run is checked, so a batch's sums stay finite.
        (bad(&|c| c[1] = (forged(f64::NAN, 1, None), 0.0)), "runs[1].nis must be from 0 to 1e100, got NaN"),
        (bad(&|c| c[1] = (forged(-1e306, 1, None), 0.0)), "runs[1].nis must be from 0 to 1e100, got -1e306"),
        (bad(&|c| c[1] = (forged(1e308, 1, None), 0.0)), "runs[1].nis must be from 0 to 1e100, got 1e308"),
        (
            bad(&|c| c[1] = (forged(3.0, 4_294_967_295, None), 0.0)),
            "runs[1].samples must be at most 2000, the samples a run can filter, got 4294967295",
        ),
        (
            bad(&|c| c[1] = (forged(3.0, 1, Some(([1.0, 1.0, f64::INFINITY, 1.0, 1.0, 1.0], None))), 0.0)),
            "runs[1].squared_error[2] must be from 0 to 1e100, got inf",
        ),
        (
            bad(&|c| c[1] = (forged(3.0, 1, Some(([1.0; 6], Some(-2.0)))), 0.0)),
            "runs[1].nees must be from 0 to 1e100, got -2",
        ),
    ];
    for ((start, runs), want) in cases {
        let err = merged.record_runs(start, runs).unwrap_err().to_string();
        assert!(err.starts_with(want), "{err}");
        assert_eq!(merged.done(), 0);
    }
    assert_eq!(merged.result().unwrap(), before, "a refused chunk changed the batch");

    merged.record_runs(first.0, first.1.clone()).unwrap();
    for (start, runs) in rest.iter().rev() {
        merged.record_runs(*start, runs.clone()).unwrap();
    }
    assert_eq!(merged.done(), 300);
    let got = merged.result().unwrap();
    assert_eq!(got.fingerprint, want.fingerprint);
    let untimed = |mut r: MonteCarloResult| {
        r.strategies.iter_mut().for_each(|s| s.seconds_per_run = 0.0);
        r
    };
    assert_eq!(untimed(got), untimed(want));
    assert!(merged.outcomes(300, 10).is_empty());
}
