//! Drawing: the estimate traces and the P heatmap, with plotters, on any
//! plotters backend (the app hands it an HTML canvas). A [`Look`] says how: the device-pixel ratio (so text and
//! lines keep their size on HiDPI screens), larger text, heavier lines, and
//! a projector palette.

pub mod heatmap;
pub mod traces;

pub use crate::report::print::{minus, power_of_ten};

use crate::error::{Error, Kind, Num, Result};
use crate::run::plain::Plain;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

/// The charts' font family (a family, not a name, keeps Unicode's case tables out of the .wasm).
pub const FONT: plotters::style::FontFamily<'static> = plotters::style::FontFamily::SansSerif;

/// The smallest text any chart draws, in CSS px at text size 1.
pub const MIN_TEXT: f64 = 13.0;

/// How a chart is drawn.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Look {
    /// The device-pixel ratio: device pixels per CSS pixel.
    pub scale: f64,
    /// Text size multiplier, 1 = normal.
    pub text: f64,
    /// Line width multiplier.
    pub line: f64,
    /// Projector colours: black ink, darker grid and series, a more opaque band.
    pub contrast: bool,
}

impl Default for Look {
    fn default() -> Self {
        Look { scale: 1.0, text: 1.0, line: 1.0, contrast: false }
    }
}

impl Look {
    /// The usual look at a device-pixel ratio.
    pub fn at(scale: f64) -> Self {
        Look { scale, ..Look::default() }
    }

    /// A look as the API takes it: the device-pixel ratio alone, or an
    /// object `{ scale, text, line, contrast }` (each optional); each
    /// multiplier within (0, 16].
    pub fn from_plain(value: Plain) -> Result<Look> {
        let look: Look = match value {
            Plain::Number(scale) => Look::at(scale),
            Plain::Object(_) => {
                // As the derived `Deserialize` reads it (the same errors), in one walk compiled once.
                let mut look = Look::default();
                value.read_fields(&["scale", "text", "line", "contrast"], &mut |i, v| {
                    match i {
                        0 => look.scale = v.read()?,
                        1 => look.text = v.read()?,
                        2 => look.line = v.read()?,
                        _ => look.contrast = v.read()?,
                    }
                    Ok(())
                })?;
                look
            }
            other => {
                return Err(Error::range(
                    Kind::Type,
                    "",
                    "be a device-pixel ratio or an object { scale, text, line, contrast }",
                    other.kind(),
                ))
            }
        };
        for (name, v) in [("scale", look.scale), ("text", look.text), ("line", look.line)] {
            if !(v > 0.0 && v <= 16.0) {
                return Err(Error::range(Kind::Range, name, "lie in (0, 16]", Num(v)));
            }
        }
        Ok(look)
    }

    /// The palette of this look.
    pub fn palette(&self) -> &'static Palette {
        if self.contrast {
            &Palette::PROJECTOR
        } else {
            &Palette::STANDARD
        }
    }

    /// `v` CSS px in device px.
    pub fn px(&self, v: f64) -> i32 {
        (v * self.scale).round() as i32
    }

    /// `v` CSS px that grow with the text (room for a line of text), in device px.
    pub fn tx(&self, v: f64) -> i32 {
        (v * self.text * self.scale).round() as i32
    }

    /// The device-px size of text `size` CSS px at text size 1, never
    /// smaller than [`MIN_TEXT`].
    pub fn text_px(&self, size: f64) -> f64 {
        size.max(MIN_TEXT) * self.text * self.scale
    }

    /// A text style of `size` CSS pixels, scaled for this look.
    pub fn font(&self, size: f64, colour: RGBColor) -> TextStyle<'static> {
        (FONT, self.text_px(size)).into_font().color(&colour)
    }

    /// The same, bold.
    pub fn bold(&self, size: f64, colour: RGBColor) -> TextStyle<'static> {
        (FONT, self.text_px(size)).into_font().style(FontStyle::Bold).color(&colour)
    }

    /// A line `width` CSS px wide, at least one device pixel.
    pub fn stroke(&self, colour: RGBColor, width: f64) -> ShapeStyle {
        colour.stroke_width((width * self.line * self.scale).round().max(1.0) as u32)
    }
}

/// Every colour the charts use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    /// The background.
    pub paper: RGBColor,
    /// Titles and tick labels.
    pub ink: RGBColor,
    /// Dark values on the heatmap's cells: black, which reads on more of
    /// the scale than a softer ink.
    pub cell_ink: RGBColor,
    /// Secondary text.
    pub muted: RGBColor,
    /// The lines between contacts.
    pub separator: RGBColor,
    /// Axes and ticks.
    pub axis: RGBColor,
    /// Grid lines.
    pub grid: RGBColor,
    /// The estimate and its ±2σ band.
    pub estimate: RGBColor,
    /// The truth.
    pub truth: RGBColor,
    /// Opacity of the ±2σ band.
    pub band: f64,
    /// The race's third series (Okabe–Ito's bluish green).
    pub eigen: RGBColor,
    /// The race's fourth series (Okabe–Ito's reddish purple).
    pub scripted: RGBColor,
    /// The heatmap's diverging scale from −1 through 0 to +1.
    pub heat: [(f64, RGBColor); 7],
    /// The scene's and the uncertainty views' colours, which the page draws.
    pub scene: SceneColours,
}

/// The colours of the scene and the uncertainty views, as CSS colours: the
/// page draws them itself and reads them from the catalogue. Every text
/// colour has at least 4.5:1 contrast on white.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SceneColours {
    /// Text and outlines.
    pub ink: &'static str,
    /// Secondary text.
    pub muted: &'static str,
    /// The estimate, the force and the sensor.
    pub blue: &'static str,
    /// The truth and the friction angle.
    pub vermillion: &'static str,
    /// The surface normal and the observed direction.
    pub green: &'static str,
    /// The scene's orange (CSS colour).
    pub orange: &'static str,
    /// The robot's metal.
    pub steel: &'static str,
    /// The robot's body.
    pub body: &'static str,
    /// The gripper's fingers.
    pub finger: &'static str,
    /// The peg.
    pub peg: &'static str,
    /// The background.
    pub paper: &'static str,
    /// The uncertainty views' grid lines.
    pub grid: &'static str,
    /// The fill of the current 2σ ellipse and ellipsoid: the estimate's blue, faint.
    pub blue_fill: &'static str,
    /// The fill of the plane of the remaining dependency: the green, fainter.
    pub green_fill: &'static str,
    /// The eigen strategy's bars in the Monte Carlo histogram (the random
    /// strategy's are the vermillion, the greedy one's the blue).
    pub eigen: &'static str,
    /// The scripted strategy's bars.
    pub scripted: &'static str,
}

/// ColorBrewer RdBu, from −1 (blue) through 0 (white) to +1 (red): safe for
/// colour-blind viewers, its ends dark enough for a projector.
const RD_BU: [(f64, RGBColor); 7] = [
    (-1.0, RGBColor(33, 102, 172)),
    (-0.6, RGBColor(103, 169, 207)),
    (-0.25, RGBColor(209, 229, 240)),
    (0.0, RGBColor(247, 247, 247)),
    (0.25, RGBColor(253, 219, 199)),
    (0.6, RGBColor(239, 138, 98)),
    (1.0, RGBColor(178, 24, 43)),
];

impl Palette {
    /// Okabe–Ito series on soft greys.
    pub const STANDARD: Palette = Palette {
        paper: WHITE,
        ink: RGBColor(30, 30, 30),
        cell_ink: BLACK,
        muted: RGBColor(96, 96, 96),
        separator: RGBColor(96, 96, 96),
        axis: RGBColor(96, 96, 96),
        grid: RGBColor(226, 226, 226),
        estimate: RGBColor(0, 114, 178),
        truth: RGBColor(213, 94, 0),
        band: 0.2,
        eigen: RGBColor(0, 158, 115),
        scripted: RGBColor(204, 121, 167),
        heat: RD_BU,
        scene: SceneColours {
            ink: "#1e1e1e",
            muted: "#6b6b6b",
            blue: "#0072b2",
            vermillion: "#c15400",
            green: "#00734f",
            orange: "#e69f00",
            steel: "#8d99a6",
            body: "#4a5560",
            finger: "rgba(90, 102, 114, 0.9)",
            peg: "#d9dde2",
            paper: "#ffffff",
            grid: "#e6e6e6",
            blue_fill: "rgba(0, 114, 178, 0.18)",
            green_fill: "rgba(0, 115, 79, 0.10)",
            eigen: "#009e73",
            scripted: "#cc79a7",
        },
    };

    /// For a projector, which washes colours out: black ink and axes, a
    /// darker grid, the same hues darker and more saturated (still apart
    /// for colour-blind viewers), a more opaque band.
    pub const PROJECTOR: Palette = Palette {
        paper: WHITE,
        ink: BLACK,
        cell_ink: BLACK,
        muted: RGBColor(51, 51, 51),
        separator: RGBColor(110, 110, 110),
        axis: BLACK,
        grid: RGBColor(176, 176, 176),
        estimate: RGBColor(0, 80, 138),
        truth: RGBColor(179, 71, 0),
        band: 0.32,
        eigen: RGBColor(0, 110, 80),
        scripted: RGBColor(160, 60, 120),
        heat: RD_BU,
        scene: SceneColours {
            ink: "#000000",
            muted: "#3d3d3d",
            blue: "#005a8c",
            vermillion: "#a94400",
            green: "#00664a",
            orange: "#d98c00",
            steel: "#66727f",
            body: "#252d35",
            finger: "rgba(45, 54, 63, 0.95)",
            peg: "#d4d9de",
            paper: "#ffffff",
            grid: "#c8c8c8",
            blue_fill: "rgba(0, 90, 140, 0.22)",
            green_fill: "rgba(0, 102, 74, 0.14)",
            eigen: "#006e50",
            scripted: "#a03c78",
        },
    };

    /// The colour of `t` in [−1, 1] on the diverging scale.
    pub fn heat(&self, t: f64) -> RGBColor {
        let t = t.clamp(-1.0, 1.0);
        let stops = &self.heat;
        let k = stops.iter().position(|&(s, _)| s >= t).unwrap_or(stops.len() - 1).max(1);
        let ((s0, c0), (s1, c1)) = (stops[k - 1], stops[k]);
        let w = if s1 > s0 { (t - s0) / (s1 - s0) } else { 0.0 };
        let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * w).round() as u8;
        RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2))
    }

    /// Black or paper, whichever reads better on `fill`.
    pub fn text_on(&self, fill: RGBColor) -> RGBColor {
        if contrast(fill, self.cell_ink) >= contrast(fill, self.paper) {
            self.cell_ink
        } else {
            self.paper
        }
    }
}

/// The WCAG contrast ratio of two colours, from 1 to 21.
pub fn contrast(a: RGBColor, b: RGBColor) -> f64 {
    let luminance = |c: RGBColor| {
        let linear = |v: u8| {
            let v = v as f64 / 255.0;
            if v <= 0.04045 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * linear(c.0) + 0.7152 * linear(c.1) + 0.0722 * linear(c.2)
    };
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

thread_local! {
    /// The widths measured so far, by font and text: plotters measures text
    /// in the browser by adding it to the page and laying the page out, so
    /// the charts measure each text once, not at every frame.
    static WIDTHS: std::cell::RefCell<Vec<(String, u32)>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The width of `text` in `style`, in device px. The browser measures bold
/// text at the regular weight, so bold gets 10% more.
pub fn text_width<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
) -> std::result::Result<i32, DrawingAreaErrorKind<DB::ErrorType>> {
    let key = format!("{} {} {} {text}", style.font.get_name(), style.font.get_style().as_str(), style.font.get_size());
    let known = WIDTHS.with_borrow(|all| all.iter().find(|(k, _)| *k == key).map(|&(_, w)| w));
    let w = match known {
        Some(w) => w,
        None => {
            // The browser measures a text in a box as wide as its window,
            // where it would break at its spaces (a phone's canvas is wider
            // in device px than its window in CSS px): with no-break spaces
            // it stays on one line.
            let nowrap = if cfg!(target_arch = "wasm32") { text.replace(' ', "\u{a0}") } else { text.to_string() };
            let w = root.estimate_text_size(&nowrap, style)?.0;
            WIDTHS.with_borrow_mut(|all| {
                if all.len() >= 512 {
                    all.clear();
                }
                all.push((key, w));
            });
            w
        }
    };
    Ok((if matches!(style.font.get_style(), FontStyle::Bold) { w + w.div_ceil(10) } else { w }) as i32)
}

/// `text` broken at spaces into lines no wider than `width` (a word wider
/// than that gets a line of its own); as it is when it fits.
pub fn wrap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
    width: i32,
) -> std::result::Result<Vec<String>, DrawingAreaErrorKind<DB::ErrorType>> {
    let fits = |line: &str| Ok(text_width(root, line, style)? <= width);
    if fits(text)? {
        return Ok(vec![text.to_string()]);
    }
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        match lines.last_mut() {
            Some(line) if fits(&format!("{line} {word}"))? => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    Ok(lines)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn every_text_colour_reads_on_white_and_on_every_cell() {
        for p in [Palette::STANDARD, Palette::PROJECTOR] {
            for (name, c) in [("ink", p.ink), ("muted", p.muted)] {
                assert!(contrast(c, p.paper) >= 4.5, "{name} {c:?}: {:.2}", contrast(c, p.paper));
            }
            // The scene's text colours, as the page reads them.
            let s = p.scene;
            for (name, css) in
                [("ink", s.ink), ("muted", s.muted), ("blue", s.blue), ("vermillion", s.vermillion), ("green", s.green)]
            {
                let byte = |i: usize| u8::from_str_radix(&css[i..i + 2], 16).unwrap();
                let c = RGBColor(byte(1), byte(3), byte(5));
                assert!(contrast(c, p.paper) >= 4.5, "scene {name} {css}: {:.2}", contrast(c, p.paper));
            }
            for k in 0..=200 {
                let fill = p.heat(-1.0 + k as f64 / 100.0);
                let c = contrast(fill, p.text_on(fill));
                assert!(c >= 4.5, "value text on {fill:?}: {c:.2}");
            }
        }
        assert!((contrast(WHITE, BLACK) - 21.0).abs() < 1e-9);
    }

    #[test]
    fn the_projector_palette_is_darker() {
        let (s, p) = (Palette::STANDARD, Palette::PROJECTOR);
        for (a, b) in
            [(s.ink, p.ink), (s.muted, p.muted), (s.grid, p.grid), (s.estimate, p.estimate), (s.truth, p.truth)]
        {
            assert!(contrast(b, WHITE) > contrast(a, WHITE), "{b:?} is not darker than {a:?}");
        }
        assert!(p.band > s.band);
    }

    #[test]
    fn a_look_is_a_number_or_an_object() {
        let number = |v: f64| Look::from_plain(Plain::Number(v));
        let object = |entries: &[(&str, Plain)]| {
            Look::from_plain(Plain::Object(entries.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()))
        };
        assert_eq!(number(2.0).unwrap(), Look::at(2.0));
        let look = object(&[("text", Plain::Number(1.4)), ("contrast", Plain::Bool(true))]).unwrap();
        assert_eq!(look, Look { text: 1.4, contrast: true, ..Look::default() });
        for (e, path) in [
            (number(0.0), "scale"),
            (number(f64::NAN), "scale"),
            (object(&[("text", Plain::Number(f64::INFINITY))]), "text"),
            (object(&[("line", Plain::Number(17.0))]), "line"),
        ] {
            let e = e.unwrap_err();
            assert_eq!((e.kind, e.path.as_str()), (Kind::Range, path), "{e}");
        }
        let e = object(&[("size", Plain::Number(2.0))]).unwrap_err();
        assert_eq!((e.kind, e.path.as_str()), (Kind::Type, "size"), "{e}");
        let e = object(&[("contrast", Plain::Number(1.0))]).unwrap_err();
        assert_eq!((e.kind, e.path.as_str()), (Kind::Type, "contrast"), "{e}");
        // An object reads as the derived `Deserialize` reads it.
        for entries in [
            vec![],
            vec![("scale", Plain::Number(2.0)), ("line", Plain::Number(3.0)), ("contrast", Plain::Bool(false))],
            vec![("scale", Plain::Null)],
            vec![("text", Plain::Text("big".into())), ("size", Plain::Number(1.0))],
            vec![("size", Plain::Number(1.0)), ("text", Plain::Text("big".into()))],
            vec![("line", Plain::Number(2.0)), ("line", Plain::Number(3.0))],
        ] {
            let plain = Plain::Object(entries.iter().map(|(k, v)| (k.to_string(), v.clone())).collect());
            assert_eq!(Look::from_plain(plain.clone()), plain.read::<Look>(), "{entries:?}");
        }
        let e = Look::from_plain(Plain::Text("2".into())).unwrap_err();
        assert_eq!(
            e.to_string(),
            "must be a device-pixel ratio or an object { scale, text, line, contrast }, got a string"
        );
    }
}
