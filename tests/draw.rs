//! The charts, drawn natively to SVG with the code the app draws them with
//! on a canvas: the heatmap prints P as the paper does, the traces and the
//! Monte Carlo histogram carry their labels.
#![cfg(not(target_arch = "wasm32"))]

use contact_ekf::draw::{heatmap, histogram, traces};
use contact_ekf::montecarlo::{run_monte_carlo, MonteCarloConfig};
use contact_ekf::presets::Preset;
use contact_ekf::scenario::ScenarioConfig;
use contact_ekf::session::Session;
use contact_ekf::strategy::StrategyKind;
use plotters::prelude::*;

fn svg(width: u32, height: u32, draw: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>)) -> String {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        draw(&root);
    }
    out
}

/// The text of every `<text>` element, in order.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim().to_string()))
        .collect()
}

fn first_contact() -> Session {
    let config = ScenarioConfig { preset: Some(Preset::PaperSeq1), record_trace: Some(true), ..Default::default() };
    let mut session = Session::new(config.resolve().unwrap()).unwrap();
    session.step(usize::MAX).unwrap();
    session
}

#[test]
fn the_heatmap_prints_eq_15_after_the_first_contact() {
    let session = first_contact();
    let out = svg(600, 640, |root| {
        heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Raw, 1.0).unwrap()
    });
    let t = texts(&out);
    assert!(t[0].starts_with("P (SI units: N, rad, m)"), "{:?}", t[0]);
    // Eq. (15): 0.0203 on the angle diagonal, −0.0102 off it (with the minus sign).
    assert_eq!(t.iter().filter(|s| *s == "0.0203").count(), 3, "{t:?}");
    assert_eq!(t.iter().filter(|s| *s == "\u{2212}0.0102").count(), 6, "{t:?}");
    for symbol in ["F", "α", "β", "γ", "y", "z"] {
        assert_eq!(t.iter().filter(|s| *s == symbol).count(), 2, "{symbol} labels a row and a column");
    }
    let correlation = svg(600, 640, |root| {
        heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Correlation, 1.0).unwrap()
    });
    let t = texts(&correlation);
    assert_eq!(t.iter().filter(|s| *s == "\u{2212}0.50").count(), 6, "ρ = −½ between the angles: {t:?}");
}

#[test]
fn the_traces_label_each_panel_and_each_move() {
    let mut session = first_contact();
    session.apply(contact_ekf::moves::ContactChange::single(contact_ekf::moves::Move::Turn)).unwrap();
    session.step(usize::MAX).unwrap();
    let out = svg(900, 600, |root| traces::draw(root, &session, 1.0).unwrap());
    let t = texts(&out);
    for title in ["F (N)", "α (°)", "β (°)", "γ (°)", "y (mm)", "z (mm)"] {
        assert!(t.iter().any(|s| s == title), "no panel titled {title}: {t:?}");
    }
    assert!(t.iter().any(|s| s == "Turn"), "the second contact is labelled with its move: {t:?}");
    assert!(t.iter().any(|s| s == "400"), "the sample axis runs over both contacts: {t:?}");
}

#[test]
fn the_histogram_has_a_labelled_x_axis() {
    let config = MonteCarloConfig {
        runs: Some(60),
        strategies: Some(vec![StrategyKind::Random, StrategyKind::Greedy]),
        ..Default::default()
    };
    let result = run_monte_carlo(&config).unwrap();
    let out = svg(800, 300, |root| histogram::draw(root, &result, 1.0).unwrap());
    let t = texts(&out);
    assert!(t.iter().any(|s| s.starts_with("Contacts until every state was determined")), "{t:?}");
    for label in ["1", "2", "3", "10", "none"] {
        assert!(t.iter().any(|s| s == label), "no x label {label}: {t:?}");
    }
    assert!(t.iter().any(|s| s.ends_with('%')), "the y axis is in % of runs: {t:?}");
    assert!(t.iter().any(|s| s == "random") && t.iter().any(|s| s == "greedy"), "a legend per strategy: {t:?}");
}
