//! The lesson's narration checked against the run's own numbers, for the
//! paper's three presets and 20 drawn truths: every σ and ρ it quotes, every
//! state it calls determined, every combination of the angles it says a
//! contact's wrench sees (checked on the measurement model itself, through
//! the moves' maps), and every prediction's answer.
#![allow(non_snake_case)]

use contact_ekf::app::controller::App;
use contact_ekf::model::measurement::measure;
use contact_ekf::model::moves::{ContactChange, Move};
use contact_ekf::model::presets::Preset;
use contact_ekf::model::state::{State, ALPHA, BETA, GAMMA, N, SYMBOLS, TO_DISPLAY};
use contact_ekf::report::lesson::{Lesson, StepKind};
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::session::{ContactReport, Session};
use contact_ekf::run::strategy::StrategyKind;

/// The app at each preset and at 20 drawn truths, with its lesson.
fn lessons() -> Vec<(String, App, Lesson)> {
    let mut out = Vec::new();
    for name in ["paper-seq1", "paper-seq2", "experiment"] {
        let mut app = App::new().unwrap();
        app.load_preset(name).unwrap();
        let lesson = app.lesson().unwrap();
        out.push((name.to_string(), app, lesson));
    }
    let mut app = App::new().unwrap();
    app.replay(one_move_at_a_time(), vec![], &[]).unwrap();
    let lesson = app.lesson().unwrap();
    out.push(("one move at a time".to_string(), app, lesson));
    let mut app = App::new().unwrap();
    for i in 0..20 {
        app.randomise_truth().unwrap();
        let lesson = app.lesson().unwrap();
        let mut copy = App::new().unwrap();
        copy.replay(app.link_state().config, vec![], &[]).unwrap();
        let lesson_copy = copy.lesson().unwrap();
        assert_eq!(lesson, lesson_copy, "truth {i}: the same scenario tells the same lesson");
        out.push((format!("truth {i}"), copy, lesson));
    }
    out
}

/// The finished run a lesson tells: the app put at its last step.
fn finished(app: &mut App, lesson: &Lesson) -> Session {
    app.lesson_at(lesson.steps.last().unwrap().contacts).unwrap();
    app.session().clone()
}

/// σ of state `i` in display units.
fn sigma(P: &contact_ekf::model::state::Covariance, i: usize) -> f64 {
    P[(i, i)].sqrt() * TO_DISPLAY[i]
}

fn symbol_index(s: &str) -> usize {
    SYMBOLS.iter().position(|x| *x == s).unwrap_or_else(|| panic!("no state {s}"))
}

/// The number at the start of `text` ("8.17°", "−0.50"), and the rest.
fn number(text: &str) -> (f64, &str) {
    let t = text.trim_start();
    let sign = t.strip_prefix('−').map(|r| (r, -1.0)).unwrap_or((t, 1.0));
    let (body, sign) = sign;
    let mut end = body.find(|c: char| !c.is_ascii_digit()).unwrap_or(body.len());
    if body[end..].starts_with('.') && body[end + 1..].starts_with(|c: char| c.is_ascii_digit()) {
        end += 1 + body[end + 1..].find(|c: char| !c.is_ascii_digit()).unwrap_or(body.len() - end - 1);
    }
    let v: f64 = body[..end].parse().unwrap_or_else(|_| panic!("no number at {t:?}"));
    (sign * v, &body[end..])
}

/// Whether `printed` is `value` as printed to its own digits.
fn prints_as(printed: f64, text: &str, value: f64) -> bool {
    let decimals = text.split('.').nth(1).map_or(0, |d| d.chars().take_while(|c| c.is_ascii_digit()).count());
    (printed - value).abs() <= 0.5 * 10f64.powi(-(decimals as i32)) + 1e-12
}

/// Every "σ(s) a → b" and "ρ(a, b) u → v" in `text`, checked against P
/// before and after contact `c`.
/// (A link's ρ before is quoted as the contact before printed it, `previous`.)
fn check_quoted(
    text: &str,
    c: &ContactReport,
    before: &contact_ekf::model::state::Covariance,
    previous: &contact_ekf::model::state::Covariance,
    what: &str,
) -> usize {
    let mut checked = 0;
    for (at, _) in text.match_indices("σ(") {
        let rest = &text[at + "σ(".len()..];
        let Some(close) = rest.find(')') else { continue };
        let Some(i) = SYMBOLS.iter().position(|s| *s == &rest[..close]) else { continue };
        let after = &rest[close + 1..];
        if !after.trim_start().starts_with(|ch: char| ch.is_ascii_digit()) {
            continue;
        }
        let (a, tail) = number(after);
        let a_text = after.trim_start();
        assert!(
            prints_as(a, a_text, sigma(before, i)),
            "{what}: σ({}) before is {} not {a}",
            SYMBOLS[i],
            sigma(before, i)
        );
        let Some(tail) = tail.split_once('→') else { continue };
        let (b, _) = number(tail.1);
        assert!(
            prints_as(b, tail.1.trim_start(), sigma(&c.P, i)),
            "{what}: σ({}) after is {}, not {b}",
            SYMBOLS[i],
            sigma(&c.P, i)
        );
        checked += 1;
    }
    for (at, _) in text.match_indices("ρ(") {
        let rest = &text[at + "ρ(".len()..];
        let Some(close) = rest.find(')') else { continue };
        let Some((p, q)) = rest[..close].split_once(", ") else { continue };
        let (i, j) = (symbol_index(p), symbol_index(q));
        let rho = |P: &contact_ekf::model::state::Covariance| P[(i, j)] / (P[(i, i)] * P[(j, j)]).sqrt();
        let after = rest[close + 1..].trim_start();
        let after = after.strip_prefix('=').unwrap_or(after).trim_start();
        if let Some((u, v)) = after.split_once('→').filter(|(u, _)| !u.contains(';')) {
            let (u_value, _) = number(u);
            assert!(prints_as(u_value, u.trim(), rho(previous)), "{what}: ρ({p}, {q}) before is {}", rho(previous));
            let (v_value, _) = number(v);
            assert!(prints_as(v_value, v.trim_start(), rho(&c.P)), "{what}: ρ({p}, {q}) after is {}", rho(&c.P));
        } else {
            let (v_value, _) = number(after);
            assert!(prints_as(v_value, after, rho(&c.P)), "{what}: ρ({p}, {q}) is {}, not {v_value}", rho(&c.P));
        }
        checked += 1;
    }
    checked
}

/// A combination as the lesson prints it ("α − β + γ") as coefficients.
fn coefficients(text: &str) -> [f64; 3] {
    let mut g = [0.0; 3];
    let mut sign = 1.0;
    let mut factor = 1.0;
    for token in text.split_whitespace() {
        match token {
            "+" => sign = 1.0,
            "−" => sign = -1.0,
            t => {
                let (neg, t) = t.strip_prefix('−').map_or((false, t), |r| (true, r));
                let split = t.find(|c: char| !c.is_ascii_digit() && c != '.').unwrap_or(0);
                if split > 0 {
                    factor = t[..split].parse().unwrap();
                }
                let k = ["α", "β", "γ"].iter().position(|s| *s == &t[split..]).unwrap_or_else(|| panic!("{text:?}"));
                g[k] = sign * factor * if neg { -1.0 } else { 1.0 };
                factor = 1.0;
            }
        }
    }
    g
}

/// Checks on the model that contact `k`'s wrench, as a function of the
/// angles at contact 1, sees them only through the combination `g`: a change
/// of the angles that keeps g·(α, β, γ) leaves the wrench as it is, one
/// along g does not.
fn sees_only(session: &Session, k: usize, g: [f64; 3], what: &str) {
    let reports = session.contacts();
    let carry = |x1: &State| {
        let mut x = *x1;
        for c in &reports[1..=k] {
            let map = c.change.as_ref().unwrap().map(session.turn_map(), session.geometry());
            x = map.state(&x);
        }
        x
    };
    let x1 = reports[0].x;
    let s = reports[k].turn_sign;
    let w0 = measure(&carry(&x1), s, session.geometry());
    // Two directions orthogonal to g, and g itself.
    let gv = nalgebra::Vector3::new(g[0], g[1], g[2]);
    let other = if g[0].abs() < 0.9 * gv.norm() { nalgebra::Vector3::x() } else { nalgebra::Vector3::y() };
    let u = gv.cross(&other).normalize();
    let v = gv.cross(&u).normalize();
    let h = 1e-4;
    for (d, should_change) in [(u, false), (v, false), (gv.normalize(), true)] {
        let mut x = x1;
        x[ALPHA] += h * d[0];
        x[BETA] += h * d[1];
        x[GAMMA] += h * d[2];
        let w = measure(&carry(&x), s, session.geometry());
        let moved = (w - w0).abs().max();
        if should_change {
            assert!(moved > 1e-6, "{what}: the wrench does not see {g:?} at all");
        } else {
            assert!(moved < 1e-9, "{what}: the wrench sees more than {g:?} ({moved:e})");
        }
    }
}

#[test]
fn every_narration_is_true_of_its_run() {
    for (name, mut app, lesson) in lessons() {
        let session = finished(&mut app, &lesson);
        let reports = session.contacts();
        assert_eq!(lesson.steps[0].kind, StepKind::Setup, "{name}");
        assert_eq!(lesson.steps.len(), 2 * reports.len() + 1, "{name}: set-up, each contact and move, the end");
        let prior = session.prior_sigma();
        let P0 = contact_ekf::model::state::Covariance::from_diagonal(&prior.component_mul(prior));
        let mut quoted = 0;
        for (n, step) in lesson.steps.iter().enumerate() {
            let what = format!("{name}, step {} ({})", step.number, step.title);
            assert_eq!(step.number, n + 1, "{what}");
            let sentences = 1 + step.text.split(". ").skip(1).filter(|s| s.starts_with(char::is_uppercase)).count();
            assert!((1..=4).contains(&sentences), "{what}: {sentences} sentences: {}", step.text);
            match step.kind {
                StepKind::Contact => {
                    let k = step.contacts - 1;
                    let c = &reports[k];
                    let before = if k == 0 { P0 } else { c.prior_P };
                    let previous = if k == 0 { P0 } else { reports[k - 1].P };
                    quoted += check_quoted(&step.text, c, &before, &previous, &what);
                    // The states it calls determined are P's.
                    let determined: Vec<&str> =
                        (0..N).filter(|&i| c.classification.determined[i]).map(|i| SYMBOLS[i]).collect();
                    let said = step.text.split("Determined now: ").nth(1).map(|t| t.split([';', '.']).next().unwrap());
                    let said: Vec<&str> = said
                        .map(|t| t.split([',', ' ']).filter(|w| !w.is_empty() && *w != "and").collect())
                        .unwrap_or_default();
                    assert_eq!(said, determined, "{what}: {}", step.text);
                    // The combinations it says the wrench sees.
                    if let Some(rest) = step.text.split("sees ").nth(1) {
                        let combo =
                            rest.split([' ', '(']).take_while(|w| !w.is_empty() && !["where", "again,"].contains(w));
                        let combo: Vec<&str> = combo.collect();
                        let combo = combo.join(" ");
                        let combo = combo.trim_start_matches("the three angles only through θ = ");
                        if !combo.starts_with("the") {
                            sees_only(&session, k, coefficients(combo), &what);
                        }
                    }
                    // "What knowing only their sum leaves" (eq. 15): the angles' σ
                    // are those of the prior given α + β + γ exactly.
                    if step.text.contains("what knowing only their sum leaves") {
                        let a = [ALPHA, BETA, GAMMA];
                        let column = a.map(|i| a.iter().map(|&j| before[(i, j)]).sum::<f64>());
                        let total: f64 = column.iter().sum();
                        for (n, &i) in a.iter().enumerate() {
                            let left = (before[(i, i)] - column[n] * column[n] / total).sqrt();
                            let ratio = left / c.P[(i, i)].sqrt();
                            assert!((ratio - 1.0).abs() < 0.03, "{what}: σ({}) is {ratio} of eq. 15's", SYMBOLS[i]);
                        }
                        quoted += 1;
                    }
                    for cell in &step.cells {
                        let v = c.P[(cell.row, cell.col)];
                        let (printed, _) = number(&cell.si);
                        assert!(prints_as(printed, &cell.si, v), "{what}: {} is {v}, printed {}", cell.label, cell.si);
                    }
                }
                StepKind::Move => {
                    let k = step.contacts;
                    let was = &reports[k - 1].classification;
                    let open: Vec<&str> = (0..N).filter(|&i| !was.determined[i]).map(|i| SYMBOLS[i]).collect();
                    let asked: Vec<&str> = step.predict.iter().map(|p| p.symbol).collect();
                    assert_eq!(asked, open, "{what}: the states still open are asked");
                    for p in &step.predict {
                        let i = symbol_index(p.symbol);
                        assert_eq!(p.determined, reports[k].classification.determined[i], "{what}: {}", p.symbol);
                        quoted += check_quoted(&p.reason, &reports[k], &reports[k].prior_P, &reports[k - 1].P, &what);
                    }
                }
                StepKind::Identified => assert!(session.identified(), "{what}"),
                StepKind::Undetermined => assert!(!session.identified(), "{what}"),
                StepKind::Setup => assert_eq!(step.contacts, 0),
            }
        }
        assert!(quoted > reports.len(), "{name}: the narration quotes its numbers ({quoted})");
    }
}

#[test]
fn the_turn_is_told_as_the_paper_tells_it() {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    let lesson = app.lesson().unwrap();
    let turn = lesson.steps.iter().find(|s| s.title == "Contact 2 · after the Turn 180°").unwrap();
    assert!(turn.text.contains("sees α − β + γ where contact 1 saw α + β + γ"), "{}", turn.text);
    assert!(turn.text.contains("β is half their difference"), "{}", turn.text);
    assert_eq!(turn.cite, "Fig. 6 · eqs. 16, 17");
    assert!(turn.states.contains(&"beta_deg"));
    assert!(turn.cells.iter().any(|c| (c.row, c.col) == (BETA, BETA)));
    let first = &lesson.steps[1];
    assert!(first.text.contains("only through θ = α + β + γ"), "{}", first.text);
    assert!(first.cells.iter().any(|c| c.si == "0.0203") && first.cells.iter().any(|c| c.si == "−0.0102"));
    assert_eq!(first.cite, "Fig. 5 · eqs. 14, 15");
    assert!(
        first.text.contains("what knowing only their sum leaves (eq. 15, σ₀²(I − 𝟙𝟙ᵀ/3): σ₀√(2/3) each and ρ = −½"),
        "{}",
        first.text
    );
    // The Tilt adds no angle information; the Reverse separates α and γ.
    let tilt = &lesson.steps[5];
    assert!(tilt.text.contains("adds no angle information"), "{}", tilt.text);
    let reverse = &lesson.steps[7];
    assert!(
        reverse.text.contains("γ = ½[(α − β + γ) − (α − β − γ)]") && reverse.text.contains("α = ½["),
        "{}",
        reverse.text
    );
    assert_eq!(lesson.steps.last().unwrap().kind, StepKind::Identified);
    // Every tolerance is named, F's too, and what "linked" means.
    assert!(lesson.steps[0].text.contains("(F 0.0500 N, α, β, γ 0.500°, y, z 0.500 mm)"), "{}", lesson.steps[0].text);
    assert!(lesson.steps[0].text.contains("linked while the data has fixed a combination of them but not each"));
    assert!(reverse.text.contains("no longer linked: ρ(α, γ)"), "{}", reverse.text);
    // The end names its σ as σ, and the signs the moves flipped since contact 1.
    let end = &lesson.steps.last().unwrap().text;
    assert!(end.contains("every σ is within its tolerance (σ F 0.0048"), "{end}");
    assert!(end.ends_with("β, γ and y read with the opposite sign to contact 1's (the moves' map, eq. 9)."), "{end}");
    // A question about one state asks about it by name.
    app.load_preset("experiment").unwrap();
    let lesson = app.lesson().unwrap();
    assert!(lesson.steps[6].text.ends_with("Will contact 4 determine z?"), "{}", lesson.steps[6].text);
    // A state not determined by a contact that separated y and z says so.
    let z = lesson.steps[2].predict.iter().find(|p| p.key == "z").unwrap();
    assert!(
        !z.determined && z.reason.ends_with(", still above its tolerance (no longer linked, not yet determined)"),
        "{}",
        z.reason
    );
}

/// The Lesson's third sequence: paper sequence 1's truth, the Tilt first.
fn one_move_at_a_time() -> ScenarioConfig {
    ScenarioConfig {
        preset: Some(Preset::PaperSeq1),
        strategy: Some(StrategyKind::Scripted),
        moves: Some(vec![
            ContactChange(vec![Move::Tilt { delta_deg: 26.0 }]),
            ContactChange(vec![Move::Turn]),
            ContactChange(vec![Move::Reverse]),
        ]),
        ..Default::default()
    }
}

#[test]
fn a_tilt_first_separates_y_from_z_and_cites_none_of_the_papers_figures() {
    let mut app = App::new().unwrap();
    app.replay(one_move_at_a_time(), vec![], &[]).unwrap();
    let lesson = app.lesson().unwrap();
    let tilt = lesson.steps.iter().find(|s| s.title == "Contact 2 · after the Tilt +26°").unwrap();
    assert!(tilt.text.contains("adds no angle information"), "{}", tilt.text);
    assert!(tilt.text.contains("so y and z separate"), "{}", tilt.text);
    assert_eq!(keys_determined(&lesson, 3), ["y", "z"], "the Tilt's question");
    assert_eq!(keys_determined(&lesson, 5), ["beta_deg"], "the Turn's question");
    assert_eq!(lesson.steps.last().unwrap().kind, StepKind::Identified);
    // The paper's figures and printed P are of its own order of moves.
    for step in &lesson.steps {
        assert!(!step.cite.contains("Fig.") && !step.cite.contains("17"), "step {}: {}", step.number, step.cite);
    }
    assert_eq!(app.snapshot().figures_numbered, 0, "the traces number no contact as the paper's figure");
    app.load_preset("paper-seq1").unwrap();
    assert_eq!(app.lesson().unwrap().steps[3].cite, "Fig. 6 · eqs. 16, 17");
    assert_eq!(app.snapshot().figures_numbered, 1);
}

/// The states that step `n`'s question (1-based) finds its contact determined.
fn keys_determined(lesson: &Lesson, n: usize) -> Vec<&'static str> {
    lesson.steps[n - 1].predict.iter().filter(|p| p.determined).map(|p| p.key).collect()
}

#[test]
fn another_truth_tells_another_lesson() {
    let texts: std::collections::BTreeSet<String> =
        lessons().into_iter().map(|(_, _, l)| l.steps[3].text.clone() + &l.steps[1].text).collect();
    assert!(texts.len() >= 20, "only {} different narrations of 23 runs", texts.len());
}

#[test]
fn the_app_goes_to_any_step_and_back() {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq2").unwrap();
    let lesson = app.lesson().unwrap();
    let live = {
        let mut other = App::new().unwrap();
        other.load_preset("paper-seq2").unwrap();
        let mut snaps = vec![other.snapshot()];
        for _ in 0..4 {
            other.finish_contact().unwrap();
            snaps.push(other.snapshot());
            other.next_contact().unwrap();
        }
        snaps
    };
    for step in lesson.steps.iter().rev() {
        app.lesson_at(step.contacts).unwrap();
        let snap = app.snapshot();
        assert_eq!(snap.contacts_done, step.contacts, "{}", step.title);
        assert_eq!(snap.states, live[step.contacts].states, "{}", step.title);
    }
    assert!(app.lesson_at(6).is_err(), "past the lesson's end");
    let before = app.snapshot();
    assert!(App::new().unwrap().lesson_at(1).is_err(), "no lesson asked for");
    assert_eq!(app.snapshot(), before);
}

#[test]
fn a_challenge_is_the_same_for_everyone_and_scored_against_greedy() {
    let mut a = App::new().unwrap();
    let mut b = App::new().unwrap();
    a.start_challenge(1234, 2).unwrap();
    b.start_challenge(1234, 2).unwrap();
    assert_eq!(a.snapshot(), b.snapshot());
    a.start_challenge(1234, 3).unwrap();
    assert_ne!(a.snapshot().truth, b.snapshot().truth, "another round, another truth");
    let round = b.greedy_round().unwrap();
    let greedy = round.contacts.expect("greedy identifies the drawn truth");
    assert!((2..=6).contains(&greedy), "greedy needs {greedy} contacts");
    assert_eq!(round.moves.len(), greedy - 1, "a move before each contact after the first: {:?}", round.moves);
    // By hand: the same moves the greedy strategy would make reach the same count.
    let mut c = App::new().unwrap();
    c.start_challenge(1234, 2).unwrap();
    while !c.snapshot().identified {
        assert!(c.next_contact().unwrap());
        c.finish_contact().unwrap();
    }
    assert_eq!(c.snapshot().contacts_done, greedy);
    let made: Vec<String> = c.log().iter().skip(1).map(|e| e.move_label.clone().unwrap()).collect();
    assert_eq!(made, round.moves, "the moves greedy makes are the ones it names");
}

#[test]
fn determined_is_not_true_where_the_model_leaves_something_out() {
    // The experiment's data hold a compliance and a sensor bias the filter
    // does not model: its end names the determined states more than 3σ off.
    let mut app = App::new().unwrap();
    app.load_preset("experiment").unwrap();
    let lesson = app.lesson().unwrap();
    let session = finished(&mut app, &lesson);
    let last = session.contacts().last().unwrap();
    let truth = last.truth.unwrap();
    let far: Vec<&str> = (0..N)
        .filter(|&i| last.classification.determined[i] && (last.x[i] - truth[i]).abs() > 3.0 * last.P[(i, i)].sqrt())
        .map(|i| SYMBOLS[i])
        .collect();
    assert!(!far.is_empty(), "the experiment's mismatch biases some state past 3σ");
    let end = &lesson.steps.last().unwrap().text;
    let said = end.split(" Yet ").nth(1).expect(end).split(" lie").next().unwrap().trim_end_matches(" each");
    let said: Vec<&str> = said.split([',', ' ']).filter(|w| !w.is_empty() && *w != "and").collect();
    assert_eq!(said, far, "{end}");
    assert!(end.contains("more than 3σ from the truth: P sees the noise, not what the model leaves out"), "{end}");
    // Paper sequence 1 has no mismatch: its end says nothing of the kind.
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    assert!(!app.lesson().unwrap().steps.last().unwrap().text.contains(" Yet "));
}
