//! The app's controller, natively: what the page shows and does, without a
//! browser. Settings good and bad, every move, links, recorded data, and
//! the words of the status line contact by contact.

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::app::catalogue::catalogue;
use contact_ekf::app::controller::App;
use contact_ekf::app::settings::{settings, InputKind};
use contact_ekf::app::snapshot::{Mode, Snapshot};
use contact_ekf::error::Kind;
use contact_ekf::model::moves::{ContactChange, Move};
use contact_ekf::run::config::{RecordedContact, ScenarioConfig, WrenchRow};
use contact_ekf::run::csv::parse_wrench_csv;

fn finished(app: &mut App) -> Snapshot {
    app.finish_contact().unwrap();
    app.snapshot()
}

/// The status line after every contact of a preset.
fn statuses(preset: &str) -> Vec<(String, String)> {
    let mut app = App::new().unwrap();
    app.load_preset(preset).unwrap();
    let mut out = Vec::new();
    loop {
        let s = finished(&mut app);
        out.push((s.status.main, s.status.detail));
        if !app.next_contact().unwrap() {
            return out;
        }
    }
}

#[test]
fn the_status_line_of_each_preset_contact_by_contact() {
    let next = "The next move of the sequence follows.";
    let first = "Contact 1 done. Known: F; only the sum α + β + γ; one combination of y and z (the moment arm)";
    let want = |rows: &[(&str, &str)]| rows.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect::<Vec<_>>();
    assert_eq!(
        statuses("paper-seq1"),
        want(&[
            (first, next),
            ("Contact 2 done. Known: F, β, y, z; only α + γ", next),
            // The Tilt adds no angle information: the same words after it.
            ("Contact 3 done. Known: F, β, y, z; only α + γ", next),
            (
                "Identified: all six uncertainties determined after 4 contacts",
                "4 contacts made (Paper sequence 1). The log below shows P after each one."
            ),
        ])
    );
    assert_eq!(
        statuses("paper-seq2"),
        want(&[
            (first, next),
            // γ right after the Reverse (paper Fig. 10).
            ("Contact 2 done. Known: F, γ; only α + β; one combination of y and z (the moment arm)", next),
            ("All six determined after contact 3", "The sequence continues with its next move."),
            (
                "Identified: all six uncertainties determined after 3 contacts",
                "4 contacts made (Paper sequence 2). The log below shows P after each one."
            ),
        ])
    );
    assert_eq!(
        statuses("experiment"),
        want(&[
            (first, next),
            ("Contact 2 done. Known: F, γ, y; only α + β", next),
            ("Contact 3 done. Known: F, α, β, γ, y", next),
            (
                "Identified: all six uncertainties determined after 4 contacts",
                "4 contacts made (Experiment). The log below shows P after each one."
            ),
        ])
    );
}

#[test]
fn the_status_line_names_the_strategy_that_picks() {
    let mut app = App::new().unwrap();
    for (strategy, picks) in [
        ("random", "it picks a marked move at random"),
        ("greedy", "it picks the move with the largest predicted gain"),
        ("eigen", "it picks the move that informs the least certain direction of P"),
    ] {
        app.set_setting("strategy", strategy).unwrap();
        let s = finished(&mut app);
        assert!(
            s.status.detail.ends_with(&format!("Press Next contact ({picks}), or pick one yourself.")),
            "{}",
            s.status.detail
        );
        assert_eq!(s.strategy, strategy);
        // Randomise truth keeps the strategy chosen.
        app.randomise_truth().unwrap();
        assert_eq!(app.snapshot().strategy, strategy);
        assert!(app.snapshot().scenario.ends_with(&format!("{strategy} strategy")));
    }
    let s = app.snapshot();
    assert!(s.filtering && s.status.main.starts_with("Contact 1: first contact — filtering sample 0 of 200"));
}

/// A good text for each setting, and the value `settings()` then shows.
fn good(name: &str) -> (&'static str, &'static str) {
    match name {
        "seed" => ("17", "17"),
        "tilt_deg" => ("30", "30"),
        "noise_force" => ("0.3", "0.3"),
        "noise_moment" => ("0.02", "0.02"),
        "prior_angle_deg" => ("1000", "1000"),
        "prior_offset_mm" => ("5", "5"),
        "samples" => ("150", "150"),
        "covariance_update" => ("standard", "standard"),
        "turn_map" => ("fixed-force-direction", "fixed-force-direction"),
        "filter" => ("ukf", "ukf"),
        "strategy" => ("greedy", "greedy"),
        "r_mm" => ("10", "10"),
        "l_mm" => ("120", "120"),
        "initial_force" => ("4", "4"),
        "initial_alpha_deg" => ("40", "40"),
        "initial_beta_deg" => ("-2", "-2"),
        "initial_gamma_deg" => ("1.5", "1.5"),
        other => panic!("no good value for {other}"),
    }
}

#[test]
fn every_setting_takes_a_good_value_and_refuses_bad_ones_without_loss() {
    for s in settings() {
        let mut app = App::new().unwrap();
        finished(&mut app);
        app.apply_move(ContactChange::single(Move::Reverse)).unwrap();
        let before = finished(&mut app);
        let before_settings = app.settings().unwrap();
        let mut bad: Vec<String> = ["", "abc", "NaN", "Infinity", "1e400"].map(String::from).to_vec();
        if s.kind != InputKind::Choice {
            bad.extend(["-1e9".to_string(), "4294967496e10".to_string(), format!("{}", s.max * 1.5 + 1.0)]);
        }
        if s.kind == InputKind::Whole {
            bad.push("2.5".to_string());
        }
        if s.min_open {
            bad.push(format!("{}", s.min));
        }
        for text in &bad {
            let e = app.set_setting(s.name, text).expect_err(&format!("{} accepted {text:?}", s.name));
            assert_eq!(e.path, s.name, "{}: {e}", s.name);
            assert!(e.to_string().starts_with(s.label), "{}: {e}", s.name);
            assert_eq!(app.snapshot(), before, "{} = {text:?} changed the session", s.name);
            assert_eq!(app.settings().unwrap(), before_settings);
        }
        let (text, shown) = good(s.name);
        app.set_setting(s.name, text).unwrap_or_else(|e| panic!("{} refused {text}: {e}", s.name));
        assert_eq!(app.settings().unwrap()[s.name].as_deref(), Some(shown), "{}", s.name);
        // A good value starts the run again with it.
        assert_eq!(app.snapshot().contact, 1, "{}", s.name);
    }
    let mut app = App::new().unwrap();
    let e = app.set_setting("colour", "red").unwrap_err();
    assert_eq!((e.kind, e.path.as_str()), (Kind::Type, "name"));
}

#[test]
fn the_page_offers_what_it_draws_in_a_frame_and_the_budget_covers_the_rest() {
    let mut app = App::new().unwrap();
    let e = app.set_setting("samples", "2001").unwrap_err();
    assert_eq!((e.kind, e.path.as_str()), (Kind::Range, "samples"));
    assert_eq!(e.to_string(), "Samples per contact must be a whole number from 2 to 2000, got \"2001\"");
    app.set_setting("samples", "2000").unwrap();
    assert_eq!(app.snapshot().samples, 2000);
    // A link may ask for more; the run's budget refuses what is too much.
    let before = app.snapshot();
    let config = ScenarioConfig { samples_per_contact: Some(500_000), ..Default::default() };
    let e = app.replay(config, Vec::new(), &[]).unwrap_err();
    assert_eq!(e.kind, Kind::Budget);
    assert_eq!(
        e.to_string(),
        "samples_per_contact must keep samples per contact × max_contacts at most 200,000 \
         (the memory of a run that records its traces), got 500,000 × 10 = 5,000,000"
    );
    assert_eq!(app.snapshot(), before);
    // The batch filter solves again over every contact so far at each
    // sample: a link of 61 contacts of 200 samples is within a run's budget
    // but more than the page replays at once, and is refused before it runs.
    let batch: ScenarioConfig = serde_json::from_value(serde_json::json!({
        "filter": "batch", "samples_per_contact": 200, "max_contacts": 61, "tolerance": { "force": 1e-150 }
    }))
    .unwrap();
    let moves = vec![ContactChange::single(Move::Turn); 60];
    let e = app.replay(batch.clone(), moves.clone(), &[true; 60]).unwrap_err();
    assert_eq!((e.kind, e.path.as_str()), (Kind::Budget, "moves"));
    assert!(e.to_string().contains("at most 2,000,000 EKF samples of work, what the page replays at once"), "{e}");
    assert!(e.to_string().ends_with("got 61 contacts with the batch filter = 3,782,000"), "{e}");
    assert_eq!(app.snapshot(), before);
    // A shorter link of the same run replays.
    app.replay(batch, moves[..20].to_vec(), &[true; 20]).unwrap();
}

#[test]
fn every_move_and_every_combined_move_makes_its_change() {
    let names = catalogue();
    let tilt = Move::Tilt { delta_deg: 26.0 };
    for (key, change) in
        names.moves.iter().map(|m| m.key).zip([vec![Move::Turn], vec![tilt], vec![Move::Reverse]]).chain(
            names.combined.iter().map(|c| c.key.as_str()).zip([
                vec![Move::Turn, Move::Reverse],
                vec![tilt, Move::Turn],
                vec![tilt, Move::Reverse],
                vec![tilt, Move::Turn, Move::Reverse],
            ]),
        )
    {
        let mut app = App::new().unwrap();
        let s = finished(&mut app);
        // The button the page shows carries the change it makes.
        let offered = s
            .moves
            .iter()
            .find(|m| m.key == key)
            .map(|m| m.change.clone())
            .or_else(|| s.combined.iter().find(|c| c.key == key).map(|c| c.change.clone()));
        assert_eq!(offered, Some(Some(ContactChange(change.clone()))), "{key}");
        app.apply_move(ContactChange(change.clone())).unwrap();
        let s = app.snapshot();
        assert_eq!((s.contact, s.filtering), (2, true));
        assert_eq!(s.change, Some(ContactChange(change.clone())));
        let turns = change.iter().filter(|m| **m == Move::Turn).count();
        assert_eq!(s.turn_sign, if turns % 2 == 1 { -1 } else { 1 }, "{key}");
        assert!(s.doing.is_some());
    }
    // Gains are shown once a contact is done, and name the unit.
    let mut app = App::new().unwrap();
    let s = finished(&mut app);
    assert!(s.moves.iter().all(|m| m.gain.starts_with('+')));
    assert!(s.candidates.contains("predicted information gain in nats"));
    assert!(s.combined.iter().all(|c| c.label.ends_with(')')));
}

#[test]
fn a_move_mid_contact_finishes_the_contact_first_and_a_failed_one_changes_nothing() {
    let mut app = App::new().unwrap();
    app.step(5).unwrap();
    app.apply_move(ContactChange::single(Move::Turn)).unwrap();
    assert_eq!(app.snapshot().contact, 2);
    assert_eq!(app.session().contacts()[0].samples(), 200);
    // A tilt that takes the true α out of (0°, 90°) is refused as a whole.
    app.finish_contact().unwrap();
    app.step(3).unwrap_or(0);
    let before = app.snapshot();
    let e = app.apply_move(ContactChange::single(Move::Tilt { delta_deg: 80.0 })).unwrap_err();
    assert_eq!(e.kind, Kind::State);
    assert_eq!(app.snapshot(), before);
}

#[test]
fn a_link_replays_the_run_step_for_step() {
    let mut app = App::new().unwrap();
    app.set_setting("seed", "17").unwrap();
    finished(&mut app);
    app.next_contact().unwrap();
    finished(&mut app);
    app.apply_move(ContactChange::single(Move::Turn)).unwrap();
    finished(&mut app);
    app.next_contact().unwrap();
    finished(&mut app);
    let link = app.link_state();
    assert!(!link.recorded);
    assert_eq!(link.moves.len(), 3);
    // The link as the page writes it: JSON, read back as the API reads it.
    let json = serde_json::to_string(&link.config).unwrap();
    let config: ScenarioConfig = serde_json::from_str(&json).unwrap();
    let mut other = App::new().unwrap();
    assert_eq!(link.by_hand, [false, true, false]);
    other.replay(config, link.moves.clone(), &link.by_hand).unwrap();
    other.finish_contact().unwrap();
    assert_eq!(other.log(), app.log());
    assert_eq!(other.snapshot().status, app.snapshot().status);
    // A bad move fails as a whole and names its place.
    let before = other.snapshot();
    let mut moves = link.moves;
    moves.insert(1, ContactChange::single(Move::Tilt { delta_deg: 80.0 }));
    let e = other.replay(app.scenario_config(), moves, &[]).unwrap_err();
    assert!(e.to_string().starts_with("moves[1]: "), "{e}");
    assert_eq!(other.snapshot(), before);
}

/// A recorded file of `tests/data`, compiled in (WebAssembly has no files).
fn recorded(text: &str) -> Vec<RecordedContact> {
    parse_wrench_csv(text)
        .unwrap()
        .into_iter()
        .map(|c| RecordedContact(c.into_iter().map(WrenchRow).collect()))
        .collect()
}

#[test]
fn recorded_data_plays_the_moves_it_was_made_with() {
    let mut app = App::new().unwrap();
    let moves = vec![
        ContactChange::single(Move::Turn),
        ContactChange::single(Move::Tilt { delta_deg: 26.0 }),
        ContactChange::single(Move::Reverse),
    ];
    let given = ScenarioConfig {
        measurements: Some(recorded(include_str!("data/paper-seq1.csv"))),
        moves: Some(moves),
        ..Default::default()
    };
    app.load_recorded(given).unwrap();
    assert_eq!(app.mode(), Mode::Recorded);
    let settings = app.settings().unwrap();
    assert_eq!(settings["noise_force"], None);
    assert_eq!(settings["samples"], None);
    assert_eq!(app.set_setting("samples", "100").unwrap_err().kind, Kind::State);
    let s = finished(&mut app);
    assert!(s.truth.is_none());
    assert!(s.caption.ends_with("recorded data: the pose shown is the estimate"));
    // The recording decides the moves: none by hand.
    assert!(s.moves.iter().all(|m| m.change.is_none()) && s.combined.iter().all(|c| c.change.is_none()));
    assert_eq!(app.apply_move(ContactChange::single(Move::Turn)).unwrap_err().kind, Kind::State);
    while app.next_contact().unwrap() {
        app.finish_contact().unwrap();
    }
    let s = app.snapshot();
    assert_eq!(s.contacts_done, 4);
    assert!(s.identified);
    assert!(app.link_state().recorded);
    assert!(s.consistency.unwrap().text.starts_with("NIS "));
    // A link made from recorded data replays as recorded data when the data come with it.
    let config =
        ScenarioConfig { measurements: Some(recorded(include_str!("data/paper-seq1.csv"))), ..app.link_state().config };
    let mut other = App::new().unwrap();
    other.replay(config, app.link_state().moves, &[]).unwrap();
    assert_eq!(other.mode(), Mode::Recorded);
}

#[test]
fn the_log_prints_p_as_the_paper_does_and_names_what_helps_next() {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    finished(&mut app);
    let log = app.log();
    assert_eq!(log[0].title, "Contact 1 — First contact");
    assert_eq!(log[0].header[1], "F (N)");
    let names: Vec<&str> = log[0].rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names, ["estimate", "σ", "truth", "status"]);
    let angle_rows: Vec<&str> = log[0].p_text.lines().skip(3).take(3).collect();
    assert_eq!(angle_rows.iter().map(|r| r.matches("0.0203").count()).sum::<usize>(), 3, "{}", log[0].p_text);
    assert_eq!(angle_rows.iter().map(|r| r.matches("−0.0102").count()).sum::<usize>(), 6, "{}", log[0].p_text);
    assert!(log[0].notes.starts_with("Dependencies: α–β (ρ −0.50)"), "{}", log[0].notes);
    assert!(
        log[0].notes.ends_with("Moves that would help next: Tilt +26°, Turn 180°, Reverse sliding."),
        "{}",
        log[0].notes
    );
    assert!(log[0].checks.starts_with("Consistency (95% bounds): NEES "));
}

#[test]
fn undo_takes_back_the_last_contact_bit_for_bit() {
    let mut app = App::new().unwrap();
    app.set_setting("seed", "17").unwrap();
    app.next_contact().unwrap();
    app.apply_move(ContactChange::single(Move::Turn)).unwrap();
    app.finish_contact().unwrap();
    let (session, fingerprint) = (app.session().clone(), app.result().fingerprint);
    assert!(app.snapshot().can_undo);
    // A contact by the strategy, half filtered, then one by hand, finished.
    app.next_contact().unwrap();
    app.step(50).unwrap();
    app.undo_contact().unwrap();
    assert_eq!(app.result().fingerprint, fingerprint);
    assert!(*app.session() == session, "undo mid-contact rebuilt another session");
    app.apply_move(ContactChange::single(Move::Reverse)).unwrap();
    app.finish_contact().unwrap();
    app.undo_contact().unwrap();
    assert!(*app.session() == session, "undo of a finished contact rebuilt another session");
    // Down to the first contact, which cannot be taken back.
    for _ in 0..2 {
        app.undo_contact().unwrap();
    }
    let first = app.snapshot();
    assert_eq!((first.contact, first.filtering, first.can_undo), (1, false, false));
    let err = app.undo_contact().unwrap_err();
    assert_eq!(err.kind, Kind::State);
    assert_eq!(app.snapshot(), first);
}

#[test]
fn step_back_takes_back_one_sample_and_crosses_into_the_contact_before() {
    let mut app = App::new().unwrap();
    assert!(!app.snapshot().can_step_back);
    assert_eq!(app.step_back().unwrap_err().kind, Kind::State);
    app.step(10).unwrap();
    let at9 = {
        let mut other = App::new().unwrap();
        other.step(9).unwrap();
        other.session().clone()
    };
    app.step_back().unwrap();
    assert!(*app.session() == at9);
    // From sample 0 of contact 2 back into contact 1, one sample from its end.
    app.next_contact().unwrap();
    let s = app.snapshot();
    assert_eq!((s.contact, s.sample), (2, 0));
    app.step_back().unwrap();
    let s = app.snapshot();
    assert_eq!((s.contact, s.sample, s.samples, s.filtering), (1, 199, 200, true));
    // Filtering that last sample again gives the contact as it was.
    let mut again = App::new().unwrap();
    again.finish_contact().unwrap();
    app.step(1).unwrap();
    assert!(*app.session() == *again.session());
}

#[test]
fn reset_all_restores_the_defaults_and_a_preset_brings_its_own_settings() {
    let fresh = App::new().unwrap();
    let mut app = App::new().unwrap();
    app.set_setting("noise_force", "0.5").unwrap();
    app.set_setting("seed", "99").unwrap();
    app.set_setting("strategy", "greedy").unwrap();
    // The preset runs as the paper's, whatever was set before.
    let mut preset = App::new().unwrap();
    preset.load_preset("paper-seq1").unwrap();
    preset.finish_contact().unwrap();
    app.load_preset("paper-seq1").unwrap();
    app.finish_contact().unwrap();
    assert_eq!(app.result().fingerprint, preset.result().fingerprint);
    app.reset_all().unwrap();
    assert_eq!(app.snapshot(), fresh.snapshot());
    assert_eq!(app.settings().unwrap(), fresh.settings().unwrap());
}

/// Paper sequence 1 played through: the snapshot right after each contact.
fn after_each_contact(preset: &str) -> (App, Vec<Snapshot>) {
    let mut app = App::new().unwrap();
    app.load_preset(preset).unwrap();
    let mut out = Vec::new();
    loop {
        out.push(finished(&mut app));
        if !app.next_contact().unwrap() {
            return (app, out);
        }
    }
}

#[test]
fn the_canvases_are_described_in_words_that_follow_the_run() {
    let (_, snaps) = after_each_contact("paper-seq1");
    let d = &snaps[0].descriptions;
    assert!(
        d.scene.starts_with("Contact 1. The peg touches the surface at a contact angle α of 38.00°"),
        "{}",
        d.scene
    );
    assert!(d.scene.contains("The dashed outline is the estimate: α 37.33°"), "{}", d.scene);
    assert!(d.traces.starts_with("Estimates ± σ at contact 1, sample 200 of 200"), "{}", d.traces);
    assert!(d.traces.contains("F 4.998 ± 0.009 N, up 0.498 N, σ down from 1.000 N"), "{}", d.traces);
    // One contact links the three angles: ρ = −0.50 between each pair.
    assert!(d.heatmap.raw.contains("α–β −0.50"), "{}", d.heatmap.raw);
    assert!(d.heatmap.raw.contains("only the sum α + β + γ"), "{}", d.heatmap.raw);
    let d = &snaps[1].descriptions;
    assert!(d.scene.starts_with("Contact 2, after Turn 180°, peg turned 180°."), "{}", d.scene);
    assert!(d.traces.contains("β ") && d.traces.contains("σ down from"), "{}", d.traces);
    assert!(!d.heatmap.raw.contains("α–β"), "the Turn separates β: {}", d.heatmap.raw);
}

#[test]
fn the_scene_names_the_sliding_direction_and_a_reverse_swaps_it() {
    let (_, snaps) = after_each_contact("paper-seq1");
    let scene = |k: usize| snaps[k - 1].descriptions.scene.clone();
    for k in 1..=3 {
        assert!(
            scene(k).contains("It slides to the left along the surface, against the force’s lean."),
            "{}",
            scene(k)
        );
    }
    // Contact 4 follows the Reverse: γ changes sign, and the sliding its side.
    assert!(scene(4).contains("leans γ −"), "{}", scene(4));
    assert!(
        scene(4).contains("It slides to the right along the surface, against the force’s lean, reversed by this move."),
        "{}",
        scene(4)
    );
}

#[test]
fn each_view_of_p_is_described_as_it_shows_p() {
    let (_, snaps) = after_each_contact("paper-seq1");
    let h = &snaps[0].descriptions.heatmap;
    assert!(h.raw.starts_with("The error covariance P at contact 1"), "{}", h.raw);
    // Correlation: ρ, the strong pairs with their values, and what ±1 means.
    assert!(
        h.correlation.starts_with("The correlations ρ of P, each from −1 to +1, at contact 1"),
        "{}",
        h.correlation
    );
    assert!(h.correlation.contains("α–β −0.50, α–γ −0.50, β–γ −0.50"), "{}", h.correlation);
    assert!(!h.correlation.contains("Standard deviations"), "{}", h.correlation);
    // Relative: each σ over its prior σ; F's shrinks most (0.009 N of 1 N).
    assert!(
        h.relative.starts_with(
            "P relative to the prior: each σ as a share of its prior σ, 1 where nothing is learnt, at contact 1"
        ),
        "{}",
        h.relative
    );
    assert!(h.relative.contains("F 0.009"), "{}", h.relative);
    let last = &snaps[3].descriptions.heatmap;
    assert!(
        last.correlation.contains("the states are apart") || last.correlation.contains("|ρ| of 0.3"),
        "{}",
        last.correlation
    );
    assert_ne!(last.raw, last.relative);
}

#[test]
fn after_the_tilt_the_traces_describe_the_jump_at_the_contact_change_apart_from_the_trend() {
    let (_, snaps) = after_each_contact("paper-seq1");
    let traces = &snaps[2].descriptions.traces;
    let alpha = traces.split("; ").find(|row| row.starts_with("α ")).expect(traces);
    // The Tilt turns α by +26° as contact 3 starts; the data then hardly move it.
    assert!(alpha.contains("up 26.00° at the contact change, then steady"), "{alpha}");
    // A state the move does not carry has no jump.
    let force = traces.split(": ").nth(1).expect(traces).split("; ").next().unwrap();
    assert!(!force.contains("contact change"), "{force}");
}

#[test]
fn the_caption_and_the_announcement_name_the_move_that_led_to_each_contact() {
    let (_, snaps) = after_each_contact("paper-seq1");
    let captions: Vec<&str> = snaps.iter().map(|s| s.caption.as_str()).collect();
    assert_eq!(
        captions,
        [
            "Contact 1",
            "Contact 2 · after Turn 180° · peg turned 180°",
            "Contact 3 · after Tilt +26° · peg turned 180°",
            "Contact 4 · after Reverse sliding · peg turned 180°",
        ]
    );
    // The scene's description repeats it.
    for s in &snaps {
        let said = s.caption.replace(" · ", ", ");
        assert!(s.descriptions.scene.starts_with(&format!("{said}. ")), "{}", s.descriptions.scene);
    }
    let heard: Vec<String> = snaps.iter().map(|s| s.announcement.clone().unwrap()).collect();
    assert_eq!(
        heard[1],
        "Contact 2 done. Known: F, β, y, z; only α + γ. The Turn 180° determined β, y, z. The next move of the sequence follows."
    );
    assert_eq!(
        heard[2],
        "Contact 3 done. Known: F, β, y, z; only α + γ. The Tilt +26° determined nothing new. The next move of the sequence follows."
    );
    assert!(heard[0].contains("The first contact determined F."), "{}", heard[0]);
    assert!(
        heard[3].starts_with("Identified") && heard[3].contains("The Reverse sliding determined α, γ."),
        "{}",
        heard[3]
    );
    assert_eq!(heard.iter().collect::<std::collections::BTreeSet<_>>().len(), heard.len(), "{heard:?}");
    // Nothing is announced while a contact is being filtered.
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    app.step(3).unwrap();
    assert_eq!(app.snapshot().announcement, None);
}

#[test]
fn per_contact_shows_the_run_as_it_stood_right_after_that_contact() {
    use contact_ekf::model::state::{ALPHA, BETA, Y, Z};
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    let mut live = Vec::new();
    loop {
        app.finish_contact().unwrap();
        let pairs = [[Y, Z], [ALPHA, BETA]].map(|pair| app.uncertainty(pair, None).unwrap());
        live.push((app.snapshot().view(), app.covariance(None).unwrap(), pairs));
        if !app.next_contact().unwrap() {
            break;
        }
    }
    assert_eq!(live.len(), 4);
    for (i, (view, p, pairs)) in live.iter().enumerate() {
        let k = i + 1;
        assert_eq!(&app.snapshot_after(k).unwrap().view(), view, "contact {k}");
        assert_eq!(&app.covariance(Some(k)).unwrap(), p, "contact {k}");
        let at = [[Y, Z], [ALPHA, BETA]].map(|pair| app.uncertainty(pair, Some(k)).unwrap());
        assert_eq!(&at, pairs, "contact {k}");
    }
    // Mid-contact too: the views of the finished contacts stay as they were.
    app.reset().unwrap();
    app.finish_contact().unwrap();
    app.next_contact().unwrap();
    app.step(50).unwrap();
    assert_eq!(app.snapshot_after(1).unwrap().view(), live[0].0);
    assert_ne!(app.snapshot().view(), live[0].0);
    for k in [0, 2, 5] {
        assert_eq!(app.snapshot_after(k).unwrap_err().kind, Kind::Range, "contact {k}");
        assert_eq!(app.covariance(Some(k)).unwrap_err().kind, Kind::Range, "contact {k}");
        assert_eq!(app.uncertainty([Y, Z], Some(k)).unwrap_err().kind, Kind::Range, "contact {k}");
    }
}

#[test]
fn the_consistency_line_says_its_nis_is_over_the_three_informative_channels() {
    let (_, snaps) = after_each_contact("paper-seq1");
    let line = snaps[3].consistency.as_ref().unwrap();
    assert!(line.text.contains("NIS on 3 channels, mean 3"), "{}", line.text);
    assert!(
        line.detail.contains("the NIS counts the 3 informative channels Fy, Fz, Mx, so its mean is 3"),
        "{}",
        line.detail
    );
}

#[test]
fn a_mark_outside_its_band_says_what_it_means() {
    // The experiment's unmodelled effects: its NEES is over its bound.
    let (_, snaps) = after_each_contact("experiment");
    let line = snaps.last().unwrap().consistency.as_ref().unwrap();
    assert!(!line.consistent);
    assert!(
        line.text.contains(": over-confident, the estimate is further from the truth than P claims (NIS on 3"),
        "{}",
        line.text
    );
    assert!(!line.text.contains("does not fit"), "{}", line.text);
    assert!(
        line.detail.ends_with("in one run of 20 by chance; run after run, the model or R does not fit"),
        "{}",
        line.detail
    );
    // A consistent run says only its bounds.
    let (_, snaps) = after_each_contact("paper-seq1");
    let line = snaps[3].consistency.as_ref().unwrap();
    assert!(line.consistent && line.text.ends_with("(95% bounds; NIS on 3 channels, mean 3)"), "{}", line.text);
    assert!(!line.detail.contains("by chance"), "{}", line.detail);
}

#[test]
fn each_contact_says_what_it_taught_and_when_each_state_came_within_tolerance() {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    while {
        app.finish_contact().unwrap();
        app.next_contact().unwrap()
    } {}
    let result = app.result();
    let info: Vec<_> = result.contacts.iter().map(|c| &c.information).collect();
    assert!(info.iter().all(|i| i.nats.unwrap() > 0.0), "every contact gains information");
    // The first contact determines F; the Turn, β (paper sequence 1 after eq. 16).
    assert!(info[0].crossed_at.force.is_some() && info[0].crossed_at.beta_deg.is_none());
    assert_eq!((info[0].std_before.force, info[0].std_before.alpha_deg), (1.0, 10.0));
    let beta = info[1].crossed_at.beta_deg.unwrap();
    let sd = &result.contacts[1].trace.as_ref().unwrap().std.beta_deg;
    assert!(sd[beta - 1] <= 0.5 && (beta == 1 || sd[beta - 2] > 0.5), "β's σ crosses 0.5° at sample {beta}");
    // A state already within its tolerance does not cross again.
    assert!(info[2].crossed_at.force.is_none());
}

#[test]
fn inside_one_sample_follows_the_filter_or_shows_any_sample_made_so_far() {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    app.step(36).unwrap();
    // Following: the sample about to be filtered; Step then does what it shows.
    let next = app.explain(None).unwrap();
    assert_eq!((next.contact, next.sample), (1, 37));
    app.step(1).unwrap();
    assert_eq!(app.explain(Some((1, 37))).unwrap(), next);
    // Any sample of any contact so far, rebuilt from the seed and the moves.
    app.finish_contact().unwrap();
    app.next_contact().unwrap();
    app.step(10).unwrap();
    assert_eq!(app.samples_made(), vec![200, 11]);
    let config = ScenarioConfig { preset: Some(contact_ekf::model::presets::Preset::PaperSeq1), ..Default::default() };
    assert_eq!(
        app.explain(Some((1, 150))).unwrap(),
        contact_ekf::report::explain::explain_sample(&config, 1, 150).unwrap()
    );
    assert_eq!(app.explain(Some((2, 12))).unwrap_err().path, "sample");
    assert_eq!(app.explain(Some((3, 1))).unwrap_err().path, "contact");
}

#[test]
fn a_diverged_run_says_so_and_stops() {
    let mut app = App::new().unwrap();
    let config: ScenarioConfig = serde_json::from_value(serde_json::json!({
        "preset": "paper-seq1", "mismatch": { "sensor_bias": [0, 1e5, 0, 0, 0, 0] }, "samples_per_contact": 20
    }))
    .unwrap();
    app.replay(config, Vec::new(), &[]).unwrap();
    let done = finished(&mut app);
    assert_eq!(done.status.main, "Diverged at contact 1: not identified");
    assert!(done
        .status
        .detail
        .starts_with("The estimate has left every physical range: α = 2.44e5° lies outside −180…180°"));
    assert!(done.status.detail.ends_with("The run stops here."), "{}", done.status.detail);
    assert!(!done.identified);
    assert!(!done.can_next);
}
