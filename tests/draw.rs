//! The charts, drawn natively to SVG with the code the app draws them with
//! on a canvas: the heatmap prints P as the paper does, the traces carry
//! their labels. (The page draws the Monte Carlo histogram itself:
//! tests/browser/histogram.test.mjs.)

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::draw::traces::Figures;
use contact_ekf::draw::{heatmap, traces, Look, Palette};
use contact_ekf::model::moves::{ContactChange, Move};
use contact_ekf::model::presets::Preset;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::session::Session;
use plotters::prelude::*;

/// In WebAssembly plotters measures text in the browser's DOM (its
/// `style/font/web.rs`: a `<span>`'s `offsetWidth` and `offsetHeight`), and
/// Node has none. This gives it a stand-in `window` whose spans measure text
/// as plotters does natively (`style/font/naive.rs`: em = size / 1.24², width
/// 0.7 em per UTF-8 byte, height em + 0.24 em, each rounded), so that the
/// charts come out as the native tests see them. Natively: nothing to do.
fn measure_text_as_natively() {
    #[cfg(target_arch = "wasm32")]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            js_sys::Function::new_no_args(
                r#"
                const bytes = (s) => new TextEncoder().encode(s).length;
                class Span {
                    textContent = "";
                    style = "";
                    setAttribute(name, value) { if (name === "style") this.style = value; }
                    get em() { return Number(/font-size: ([^;]+)px/.exec(this.style)[1]) / 1.24 / 1.24; }
                    get offsetWidth() { return Math.round(this.em * 0.7 * bytes(this.textContent)); }
                    get offsetHeight() { return Math.round(this.em) + Math.round(this.em * 0.24); }
                    remove() {}
                }
                globalThis.Window = { [Symbol.hasInstance]: (o) => o === globalThis };
                globalThis.HTMLElement = { [Symbol.hasInstance]: (o) => o instanceof Span };
                globalThis.document = { body: { append() {} }, createElement: () => new Span() };
                "#,
            )
            .call0(&wasm_bindgen::JsValue::NULL)
            .unwrap();
        });
    }
}

fn svg(width: u32, height: u32, draw: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>)) -> String {
    measure_text_as_natively();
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
        heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Raw, &Look::at(1.0)).unwrap()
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
        heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Correlation, &Look::at(1.0))
            .unwrap()
    });
    let t = texts(&correlation);
    assert_eq!(t.iter().filter(|s| *s == "\u{2212}0.50").count(), 6, "ρ = −½ between the angles: {t:?}");
}

#[test]
fn the_traces_label_each_panel_and_each_move() {
    let mut session = first_contact();
    session.apply(ContactChange::single(Move::Turn)).unwrap();
    session.step(usize::MAX).unwrap();
    let out = svg(900, 600, |root| traces::draw(root, &session, &[], &Look::at(1.0), &Figures::default()).unwrap());
    let t = texts(&out);
    for title in ["F (N)", "α (°)", "β (°)", "γ (°)", "y (mm)", "z (mm)"] {
        assert!(t.iter().any(|s| s == title), "no panel titled {title}: {t:?}");
    }
    assert!(t.iter().any(|s| s == "Turn 180°"), "the second contact is labelled with its move: {t:?}");
    assert!(t.iter().any(|s| s == "400"), "the sample axis runs over both contacts: {t:?}");
}

/// A `<text>` element as drawn: its text, size in px (the SVG backend writes
/// `font-size` as the size / 1.24; a canvas gets the size itself), and its
/// box as plotters measures it.
#[derive(Debug)]
struct Drawn {
    text: String,
    size: f64,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Drawn {
    fn overlaps(&self, other: &Drawn) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }
}

fn drawn(svg: &str) -> Vec<Drawn> {
    measure_text_as_natively();
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let (attrs, rest) = t.split_once('>').unwrap();
            let attr = |name: &str| {
                let start = attrs.find(&format!(" {name}=\"")).unwrap_or_else(|| panic!("no {name} in {attrs}"));
                attrs[start + name.len() + 3..].split('"').next().unwrap().to_string()
            };
            let number = |name: &str| attr(name).parse::<f64>().unwrap();
            let text = rest.split_once("</text>").unwrap().0.trim().to_string();
            let size = number("font-size") * 1.24;
            let style = if attrs.contains("font-weight=\"bold\"") { FontStyle::Bold } else { FontStyle::Normal };
            let (w, h) = FontDesc::new(FontFamily::SansSerif, size, style).box_size(&text).unwrap();
            let (w, h, x, y) = (w as f64, h as f64, number("x"), number("y"));
            let x0 = match attr("text-anchor").as_str() {
                "start" => x,
                "middle" => x - w / 2.0,
                _ => x - w,
            };
            let y0 = match attr("dy").as_str() {
                "0.76em" => y,
                "0.5ex" => y - h / 2.0,
                _ => y - h,
            };
            Drawn { text, size, x0, x1: x0 + w, y0, y1: y0 + h }
        })
        .collect()
}

/// The points of every polyline and polygon.
fn points(svg: &str) -> usize {
    svg.split("points=\"").skip(1).map(|p| p.split('"').next().unwrap().split_whitespace().count()).sum()
}

/// A session of `contacts` contacts of `samples` samples each, the moves
/// taken in turn from turn, tilt, reverse and their combinations.
fn session_with(contacts: usize, samples: usize) -> Session {
    let config = ScenarioConfig {
        preset: Some(Preset::PaperSeq1),
        samples_per_contact: Some(samples),
        max_contacts: Some(contacts),
        record_trace: Some(true),
        ..Default::default()
    };
    let mut session = Session::new(config.resolve().unwrap()).unwrap();
    let tilt = |d: f64| Move::Tilt { delta_deg: d };
    let moves = [
        vec![Move::Turn],
        vec![tilt(26.0)],
        vec![Move::Reverse],
        vec![Move::Turn, Move::Reverse],
        vec![tilt(-35.0), Move::Reverse],
        vec![Move::Turn, tilt(12.5), Move::Reverse],
        vec![Move::Reverse],
    ];
    session.step(usize::MAX).unwrap();
    for m in moves.iter().cycle().take(contacts - 1) {
        session.apply(ContactChange(m.clone())).unwrap();
        session.step(usize::MAX).unwrap();
    }
    session
}

#[test]
fn large_projector_text_is_never_smaller_than_18_px_nor_clipped() {
    let look = Look { text: 1.4, contrast: true, ..Look::default() };
    let session = session_with(8, 200);
    let (p, sigma) = (session.filter().P, *session.prior_sigma());
    let charts: Vec<(&str, u32, u32, String)> = vec![
        (
            "traces",
            900,
            600,
            svg(900, 600, |root| traces::draw(root, &session, &[], &look, &Figures::default()).unwrap()),
        ),
        (
            "traces on a phone",
            390,
            1000,
            svg(390, 1000, |root| traces::draw(root, &session, &[], &look, &Figures::default()).unwrap()),
        ),
        (
            "raw heatmap",
            600,
            640,
            svg(600, 640, |root| heatmap::draw(root, &p, &sigma, heatmap::View::Raw, &look).unwrap()),
        ),
        (
            "small relative heatmap",
            300,
            340,
            svg(300, 340, |root| heatmap::draw(root, &p, &sigma, heatmap::View::Relative, &look).unwrap()),
        ),
    ];
    for (name, width, height, out) in &charts {
        let (width, height) = (*width as f64, *height as f64);
        let texts = drawn(out);
        assert!(texts.len() > 10, "{name}: {texts:?}");
        for t in &texts {
            assert!(t.size >= 18.0, "{name}: {t:?} is smaller than 13 px × 1.4");
            assert!(t.x0 >= 0.0 && t.y0 >= 0.0 && t.x1 <= width && t.y1 <= height, "{name}: {t:?} is clipped");
        }
        // Black ink: no text in the standard grey.
        assert!(!out.contains("#1E1E1E") && out.contains("fill=\"#000000\""), "{name} has no black ink");
    }
    // The charts overlap no text of their own titles, legends and values.
    for (name, _, _, out) in &charts[2..] {
        let texts = drawn(out);
        for (k, a) in texts.iter().enumerate() {
            for b in &texts[k + 1..] {
                assert!(!a.overlaps(b), "{name}: {a:?} overlaps {b:?}");
            }
        }
    }
}

#[test]
fn move_labels_never_overlap_each_other_or_the_titles() {
    let titles = ["F (N)", "α (°)", "β (°)", "γ (°)", "y (mm)", "z (mm)"];
    for contacts in [8, 40] {
        let session = session_with(contacts, 200);
        let mut labels: Vec<String> = Vec::new();
        for c in session.contacts().iter().skip(1) {
            let change = c.change.as_ref().unwrap();
            let minus = |s: String| s.replace('-', "\u{2212}");
            labels.extend([minus(change.label()), minus(change.short()), format!("#{}", c.index)]);
        }
        for (width, height, look) in [
            (900, 600, Look::at(1.0)),
            (1800, 1200, Look::at(2.0)),
            (390, 1000, Look { text: 1.4, ..Look::default() }),
            (3000, 900, Look { text: 1.4, line: 2.0, contrast: true, ..Look::default() }),
        ] {
            let out = svg(width, height, |root| traces::draw(root, &session, &[], &look, &Figures::default()).unwrap());
            let texts = drawn(&out);
            let placed: Vec<&Drawn> =
                texts.iter().filter(|t| titles.contains(&t.text.as_str()) || labels.contains(&t.text)).collect();
            let moves = placed.len() - 6;
            let case = format!("{contacts} contacts on {width}×{height}");
            assert!(moves >= 1, "{case}: no move is labelled: {placed:?}");
            if contacts == 8 && width == 900 {
                // Room on a laptop for every move.
                assert_eq!(moves, 7 * 2, "{case}: {placed:?}");
            }
            if contacts == 8 && width == 3000 {
                // On three wide panels, short labels.
                assert!(placed.iter().any(|t| t.text == "Turn+Rev."), "{case}: {placed:?}");
            }
            for (k, a) in placed.iter().enumerate() {
                assert!(a.y0 >= 0.0, "{case}: {a:?} is clipped");
                for b in &placed[k + 1..] {
                    assert!(!a.overlaps(b), "{case}: {a:?} overlaps {b:?}");
                }
            }
        }
    }
}

#[test]
fn a_cell_that_prints_zero_is_white() {
    let session = first_contact();
    let mut p = session.filter().P;
    // Far below the last printed decimal, well above the colour scale's floor.
    p[(0, 5)] = 3e-6;
    p[(5, 0)] = 3e-6;
    let out = svg(600, 640, |root| {
        heatmap::draw(root, &p, session.prior_sigma(), heatmap::View::Raw, &Look::at(1.0)).unwrap()
    });
    let rects: Vec<(f64, f64, f64, f64, String)> = out
        .split("<rect")
        .skip(1)
        .map(|r| {
            let attr =
                |name: &str| r.split(&format!(" {name}=\"")).nth(1).unwrap().split('"').next().unwrap().to_string();
            let n = |name: &str| attr(name).parse::<f64>().unwrap();
            (n("x"), n("y"), n("width"), n("height"), attr("fill"))
        })
        .collect();
    let fill_under = |t: &Drawn| {
        let (cx, cy) = ((t.x0 + t.x1) / 2.0, (t.y0 + t.y1) / 2.0);
        let cell = rects.iter().rev().find(|r| r.0 <= cx && cx <= r.0 + r.2 && r.1 <= cy && cy <= r.1 + r.3);
        cell.map(|r| r.4.clone()).unwrap()
    };
    let texts = drawn(&out);
    // A value that rounds to zero prints 0, with no sign.
    assert!(!texts.iter().any(|t| t.text.contains("0.0000") || t.text.starts_with("\u{2212}0.00")), "{texts:?}");
    // The cells' zeros (the colour scale's own 0 is in the small 13 px type).
    let zeros: Vec<&Drawn> = texts.iter().filter(|t| t.text == "0" && t.size > 13.5).collect();
    assert!(zeros.len() > 10, "{texts:?}");
    let white = Palette::STANDARD.heat(0.0);
    assert_eq!(white, RGBColor(0xF7, 0xF7, 0xF7));
    for t in zeros {
        assert_eq!(fill_under(t), "#F7F7F7", "{t:?}");
    }
    let value = texts.iter().find(|t| t.text == "0.0203").unwrap();
    assert_ne!(fill_under(value), "#F7F7F7");
}

#[test]
fn small_heatmap_cells_print_sigma_and_rho_then_none() {
    let session = first_contact();
    let draw = |w, h, look: Look| {
        texts(&svg(w, h, |root| {
            heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Raw, &look).unwrap()
        }))
    };
    let projector = Look { text: 1.4, contrast: true, ..Look::at(1.0) };
    // The paper's four decimals where they fit at 13 px; else σ and ρ.
    assert!(draw(600, 640, Look::at(1.0)).iter().any(|s| s == "0.0203"));
    let laptop = draw(400, 430, Look::at(1.0));
    assert!(laptop.iter().any(|s| s == "8.17") && !laptop.iter().any(|s| s == "0.0203"), "{laptop:?}");
    // A projector keeps its 18 px and prints σ (8.16° for each angle) and ρ
    // (−0.50 between them, −0.98 between y and z) instead, then none.
    let compact = draw(500, 540, projector);
    assert_eq!(compact[0], "σ (N, °, mm) and ρ", "{compact:?}");
    assert_eq!(compact.iter().filter(|s| *s == "8.17").count(), 3, "{compact:?}");
    assert_eq!(compact.iter().filter(|s| *s == "\u{2212}.50").count(), 6, "{compact:?}");
    assert!(!compact.iter().any(|s| s == "0.0203"), "{compact:?}");
    let tiny = draw(200, 220, projector);
    assert!(!tiny.iter().any(|s| s.contains('.')), "{tiny:?}");
    assert!(!draw(120, 130, Look::at(1.0)).iter().any(|s| s.contains('.')));
}

#[test]
fn a_projector_heatmap_prints_sigma_and_rho_at_18_px_and_shows_the_y_z_link() {
    // A 1280×590 projector window's heat canvas (367 × 320 CSS px), one
    // contact in: every value printed, at 18 px or more, and none overlapping.
    let session = first_contact();
    let look = Look { text: 1.4, contrast: true, ..Look::at(1.0) };
    // Natively plotters measures text at 0.7 em per UTF-8 byte, wider than a
    // browser's glyphs: the same cells need a larger canvas here.
    let out = svg(720, 560, |root| {
        heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Raw, &look).unwrap()
    });
    let texts = drawn(&out);
    let values: Vec<&Drawn> =
        texts.iter().filter(|t| t.text.chars().any(|c| c.is_ascii_digit()) && t.size < 30.0).collect();
    assert!(values.len() >= 36, "{texts:?}");
    for t in &texts {
        assert!(t.size >= 18.0, "{t:?}");
    }
    for (k, a) in texts.iter().enumerate() {
        for b in &texts[k + 1..] {
            assert!(!a.overlaps(b), "{a:?} overlaps {b:?}");
        }
    }
    // σ of the angles 8.17°, of y and z in mm (not blank, as m² are), and
    // ρ of y and z −1 (and the colour scale's −1): one combination of them is known.
    let t: Vec<&str> = texts.iter().map(|t| t.text.as_str()).collect();
    assert_eq!(t.iter().filter(|s| **s == "8.17").count(), 3, "{t:?}");
    assert!(t.contains(&"5.11") && t.contains(&"5.65"), "{t:?}");
    assert_eq!(t.iter().filter(|s| **s == "\u{2212}1").count(), 3, "{t:?}");
    // The colour scale's 0 stands at its middle, under or beside the grid.
    assert!(t.contains(&"0") && t.contains(&"+1") && t.contains(&"\u{2212}1"), "{t:?}");
}

#[test]
fn the_colour_scale_centres_its_0_and_keeps_the_note_apart() {
    let session = first_contact();
    for (w, h) in [(600, 640), (900, 500)] {
        let out = svg(w, h, |root| {
            heatmap::draw(root, &session.filter().P, session.prior_sigma(), heatmap::View::Raw, &Look::at(1.0)).unwrap()
        });
        let texts = drawn(&out);
        let find = |s: &str| texts.iter().find(|t| t.text == s).unwrap_or_else(|| panic!("no {s} in {texts:?}"));
        let zero = texts.iter().rev().find(|t| t.text == "0").unwrap();
        let (low, high) = (find("\u{2212}max"), find("+max"));
        let note = texts.iter().find(|t| t.text.contains("signed log")).unwrap_or_else(|| panic!("{texts:?}"));
        let (mid_x, mid_y) = ((low.x0 + high.x1) / 2.0, (high.y0 + low.y1) / 2.0);
        let centre = ((zero.x0 + zero.x1) / 2.0, (zero.y0 + zero.y1) / 2.0);
        if (low.y0 - high.y0).abs() < 1.0 {
            assert!((centre.0 - mid_x).abs() <= 2.0, "{w}×{h}: 0 at {centre:?}, the scale's middle at {mid_x}");
        } else {
            assert!((centre.1 - mid_y).abs() <= 2.0, "{w}×{h}: 0 at {centre:?}, the scale's middle at {mid_y}");
        }
        assert!(!note.overlaps(zero) && !note.overlaps(low) && !note.overlaps(high), "{note:?}");
    }
}

#[test]
fn long_traces_draw_a_bounded_number_of_points() {
    let long = session_with(10, 20_000);
    assert_eq!(long.contacts().iter().map(|c| c.trace.x.len()).sum::<usize>(), 200_000);
    let out = svg(900, 600, |root| traces::draw(root, &long, &[], &Look::at(1.0), &Figures::default()).unwrap());
    let n = points(&out);
    assert!(n <= 6 * 3_000, "{n} points for 6 panels");
    // A first contact of 200 samples on a wide canvas: every sample drawn.
    let short = first_contact();
    let out = svg(1800, 1000, |root| traces::draw(root, &short, &[], &Look::at(1.0), &Figures::default()).unwrap());
    let estimate = format!("stroke=\"#{:02X}{:02X}{:02X}\"", 0, 114, 178);
    let lines: Vec<usize> = out
        .split("<polyline")
        .skip(1)
        .filter(|p| p.contains(&estimate))
        .map(|p| p.split("points=\"").nth(1).unwrap().split('"').next().unwrap().split_whitespace().count())
        .collect();
    assert_eq!(lines, vec![201; 6], "the prior and 200 samples in each panel");
}

#[test]
fn a_figure_shows_one_contact_on_its_own_axes_under_the_papers_number() {
    let mut app = contact_ekf::app::controller::App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    for _ in 0..2 {
        app.finish_contact().unwrap();
        app.next_contact().unwrap();
    }
    app.finish_contact().unwrap();
    assert_eq!((app.snapshot().first_figure, app.snapshot().figures_numbered), (5, 3));
    let figure = app.figures(Some(3)).unwrap();
    let changes: Vec<_> = app.session().contacts().iter().map(|c| c.change.clone()).collect();
    let captions: Vec<String> = changes.iter().enumerate().map(|(k, c)| figure.caption(k + 1, c.as_ref())).collect();
    assert_eq!(
        captions,
        [
            "Fig. 5: first contact",
            "Fig. 6: second contact, after the Turn 180°",
            "Fig. 7: third contact, after the Tilt +26°"
        ]
    );
    let out = svg(900, 600, |root| traces::draw(root, app.session(), &[], &Look::at(1.0), &figure).unwrap());
    let t = texts(&out);
    assert!(t.iter().any(|s| s == "Fig. 7: third contact, after the Tilt +26°"), "{t:?}");
    // Its samples from 0 to 200 across, not the run's 600.
    assert!(t.iter().any(|s| s == "200") && !t.iter().any(|s| s == "400"), "{t:?}");
    // The whole run labels each contact with its figure.
    let whole = svg(1800, 600, |root| {
        traces::draw(root, app.session(), &[], &Look::at(1.0), &app.figures(None).unwrap()).unwrap()
    });
    let t = texts(&whole);
    assert!(t.iter().any(|s| s == "Fig. 6: Turn 180°"), "{t:?}");
    assert!(t.iter().any(|s| s == "Fig. 5"), "{t:?}");
    // A move off the paper's script has no figure; a contact not made is refused.
    app.apply_move(ContactChange::single(Move::Turn)).unwrap();
    assert_eq!(app.snapshot().figures_numbered, 3);
    let change = ContactChange::single(Move::Turn);
    assert_eq!(app.figures(None).unwrap().caption(4, Some(&change)), "Contact 4, after the Turn 180°");
    assert_eq!(app.figures(Some(5)).unwrap_err().path, "contact");
    assert_eq!(app.figures(Some(0)).unwrap_err().path, "contact");
}

#[test]
fn short_traces_keep_every_label_apart_and_label_the_sample_axis_once() {
    // A 1280×590 projector window's traces (573 × 199 CSS px, text at 18 px), a
    // laptop's, and a wide monitor's, after four contacts.
    let session = session_with(4, 200);
    let projector = Look { text: 1.385, line: 1.8, contrast: true, ..Look::default() };
    for (width, height, look) in
        [(573, 199, &projector), (573, 150, &projector), (489, 316, &projector), (900, 600, &Look::at(1.0))]
    {
        let out = svg(width, height, |root| traces::draw(root, &session, &[], look, &Figures::default()).unwrap());
        let texts = drawn(&out);
        let case = format!("{width}×{height}");
        for (k, a) in texts.iter().enumerate() {
            for b in &texts[k + 1..] {
                assert!(!a.overlaps(b), "{case}: {a:?} overlaps {b:?}");
            }
        }
        // The sample axis under the bottom row only; a value on every panel.
        let axis: Vec<&Drawn> = texts.iter().filter(|t| t.text.parse::<u32>().is_ok_and(|v| v >= 100)).collect();
        assert!(!axis.is_empty(), "{case}: no sample axis");
        assert!(
            axis.iter().all(|t| (t.y0 - axis[0].y0).abs() < 1.0),
            "{case}: sample axes at several heights: {axis:?}"
        );
        assert!(axis[0].y1 > height as f64 - 30.0, "{case}: the sample axis is not at the bottom: {axis:?}");
        let values = texts.iter().filter(|t| t.text.contains('.') || t.text == "0").count();
        assert!(values >= 6, "{case}: {values} values on the y axes");
    }
}

#[test]
fn whole_run_labels_stand_on_one_line_of_their_own_and_the_last_tick_is_whole() {
    // Paper sequence 1 after its four contacts, in a 1280×590 projector
    // window's traces (573 × 241), and on a 4K wall at projector scale 2.
    let mut app = contact_ekf::app::controller::App::new().unwrap();
    app.load_preset("paper-seq1").unwrap();
    for _ in 0..3 {
        app.finish_contact().unwrap();
        app.next_contact().unwrap();
    }
    app.finish_contact().unwrap();
    let projector = Look { text: 1.4, line: 1.8, contrast: true, ..Look::default() };
    let wall = Look { scale: 2.0, ..projector };
    let titles = ["F (N)", "α (°)", "β (°)", "γ (°)", "y (mm)", "z (mm)"];
    for (width, height, look, figure) in [
        (573, 241, projector, None),
        (573, 241, projector, Some(4)),
        (2 * 2300, 2 * 1500, wall, None),
        (2 * 2300, 2 * 1500, wall, Some(4)),
    ] {
        let figures = app.figures(figure).unwrap();
        let out = svg(width, height, |root| traces::draw(root, app.session(), &[], &look, &figures).unwrap());
        let texts = drawn(&out);
        let case = format!("{width}×{height}, figure {figure:?}");
        for t in &texts {
            assert!(
                t.x0 >= 0.0 && t.x1 <= width as f64 && t.y0 >= 0.0 && t.y1 <= height as f64,
                "{case}: {t:?} is clipped"
            );
        }
        if figure.is_some() {
            continue;
        }
        let title_top =
            texts.iter().filter(|t| titles.contains(&t.text.as_str())).map(|t| t.y0).fold(f64::INFINITY, f64::min);
        let figs: Vec<&Drawn> = texts
            .iter()
            .filter(|t| t.text.starts_with("Fig. ") || (t.text.len() == 1 && "5678".contains(t.text.as_str())))
            .filter(|t| t.y0 < title_top)
            .collect();
        // Every contact labelled, Fig. 8 too, on one line over the titles.
        for n in ["5", "6", "7", "8"] {
            assert!(
                figs.iter().any(|t| t.text.ends_with(n) || t.text.starts_with(&format!("Fig. {n}"))),
                "{case}: no Fig. {n}: {figs:?}"
            );
        }
        assert!(figs.iter().all(|t| (t.y0 - figs[0].y0).abs() < 1.0 && t.y1 <= title_top), "{case}: {figs:?}");
    }
}
