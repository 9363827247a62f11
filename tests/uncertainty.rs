//! The ellipse and ellipsoid views' numbers: what one contact and each move
//! do to the 2σ ellipses, carried into the current contact's frame.

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::app::controller::App;
use contact_ekf::error::Kind;
use contact_ekf::model::state::{ALPHA, BETA, Y, Z};
use contact_ekf::report::uncertainty::Stage;

fn length(v: &[f64]) -> f64 {
    v.iter().map(|c| c * c).sum::<f64>().sqrt()
}

fn ratio(s: &Stage) -> f64 {
    length(&s.axes[1]) / length(&s.axes[0])
}

fn seq1() -> App {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    app.finish_contact().unwrap();
    app
}

#[test]
fn one_contact_shrinks_the_offsets_to_a_line_along_the_moment_arm() {
    let app = seq1();
    let u = app.uncertainty([Y, Z], None).unwrap();
    let [prior, after] = [&u.stages[0], &u.stages[1]];
    assert_eq!((prior.contact, prior.label.as_str()), (0, "prior"));
    // The prior: a circle of 2σ = 16 mm.
    assert!((length(&prior.axes[0]) - 16.0).abs() < 1e-9 && (ratio(prior) - 1.0).abs() < 1e-9);
    // After one contact: a line, 2σ 15 mm long and a fraction of a millimetre wide.
    assert!(ratio(after) < 0.1, "{:?}", after.axes);
    assert!(length(&after.axes[1]) < 1.0, "{:?}", after.axes);
    // Along the moment arm: y and z move together in one combination.
    assert!(after.axes[0][0] * after.axes[0][1] < 0.0, "{:?}", after.axes);
    let truth = u.truth.unwrap();
    assert!((truth[0] - 9.3).abs() < 1e-9 && (truth[1] - 7.4).abs() < 1e-9, "{truth:?}");
}

#[test]
fn the_turn_collapses_the_angle_ellipse_and_earlier_ones_are_carried_over() {
    let mut app = seq1();
    let u = app.uncertainty([ALPHA, BETA], None).unwrap();
    let after = &u.stages[1];
    // Only the sum is known: a diagonal ellipse across α + β (its long axis along (1, −1)), √3 : 1.
    assert!((ratio(after) - 1.0 / 3f64.sqrt()).abs() < 0.01, "{}", ratio(after));
    assert!(after.axes[0][0] * after.axes[0][1] < 0.0);
    // The angles' remaining dependency: the plane α + β + γ = C, across (1, 1, 1).
    let plane = after.plane.as_ref().unwrap();
    assert_eq!(plane.relation, "α + β + γ = C");
    for v in &plane.spans {
        assert!((v[0] + v[1] + v[2]).abs() < 1e-6, "{v:?}");
    }
    // The ellipsoid is a disc: its smallest semi-axis is a fraction of a degree.
    assert!(length(&after.angle_axes[2]) < 0.5 && length(&after.angle_axes[1]) > 10.0, "{:?}", after.angle_axes);

    app.next_contact().unwrap(); // the Turn
    app.finish_contact().unwrap();
    let u = app.uncertainty([ALPHA, BETA], None).unwrap();
    assert_eq!(u.stages.len(), 3);
    let [_, carried, now] = [&u.stages[0], &u.stages[1], &u.stages[2]];
    assert_eq!(now.label, "after contact 2 (Turn)");
    // Carried into the turned frame (β → −β), contact 1's ellipse lies along (1, 1).
    assert!(carried.axes[0][0] * carried.axes[0][1] > 0.0);
    assert!((carried.center[1] + 6.33).abs() < 0.01, "{:?}", carried.center);
    // The Turn collapses it to a line along α: β is determined.
    assert!(ratio(now) < 0.05 && now.axes[0][1].abs() < 0.05 * now.axes[0][0].abs(), "{:?}", now.axes);
    let plane = now.plane.as_ref().unwrap();
    assert_eq!(plane.relation, "α + γ = C");
    assert_eq!(plane.spans, [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(u.angle_truth.map(|t| (t[1] * 1e9).round() / 1e9), Some(-7.0));
}

#[test]
fn the_live_stage_follows_the_samples_and_bad_pairs_are_refused() {
    let mut app = App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    app.step(40).unwrap();
    let u = app.uncertainty([Y, Z], None).unwrap();
    let live = u.stages.last().unwrap();
    assert!(live.live);
    assert_eq!(live.label, "contact 1, sample 40 of 200");
    for pair in [[1, 1], [6, 0], [0, usize::MAX]] {
        let e = app.uncertainty(pair, None).unwrap_err();
        assert_eq!((e.kind, e.path.as_str()), (Kind::Range, "pair"));
    }
}
