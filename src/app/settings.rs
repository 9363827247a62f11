//! The one table of the page's settings. Each setting is written down once,
//! here: its name, screen label, unit and range (what the catalogue lists),
//! how its value is read from a run's set-up (what the inputs show) and how
//! it is written into a config (what `set_setting` does). Adding a setting
//! is one entry of [`table`].

use crate::error::{Error, Kind, Result};
use crate::filter::estimate::CovarianceUpdate;
use crate::filter::estimator::FilterKind;
use crate::model::moves::TurnMap;
use crate::model::state::{PartialState, TO_USER};
use crate::report::print::setting_value;
use crate::run::config::{ScenarioConfig, MAX_LENGTH_M, MAX_RANDOM_TILT_DEG, MAX_WRENCH};
use crate::run::session::{Data, Setup};
use crate::run::strategy::StrategyKind;
use serde::Serialize;

/// What kind of input a setting takes.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum InputKind {
    /// A real number.
    Number,
    /// A whole number.
    Whole,
    /// One of named choices.
    Choice,
}

/// A setting as the catalogue lists it.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettingEntry {
    /// The name `set_setting` takes.
    pub name: &'static str,
    /// The screen label, which error messages on the page use and screen
    /// readers read.
    pub label: &'static str,
    /// The label printed beside the input, where space is short.
    pub short: &'static str,
    /// The unit its input is typed in (°, mm, N; empty when none).
    pub unit: &'static str,
    /// What kind of input it is.
    pub kind: InputKind,
    /// Bounds, in the setting's unit; `min_open`: the bound itself is refused.
    pub min: f64,
    /// Whether `min` itself is refused.
    pub min_open: bool,
    /// The largest value taken, in the setting's unit.
    pub max: f64,
    /// For a choice: its names and labels.
    pub choices: Vec<Named>,
    /// The config path the setting writes, so an error about it finds it.
    pub path: &'static str,
    /// Where the page puts it: `run` (the main settings row) or `setup`
    /// (geometry and initial guess, beside the data import).
    pub group: &'static str,
}

/// A choice's name, its label and what it means.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Named {
    /// The name in configs and links.
    pub name: &'static str,
    /// The label on screen.
    pub label: &'static str,
    /// What it means, in one sentence.
    pub description: &'static str,
}

/// The most samples per contact the page offers: its ten contacts' traces
/// then draw within a frame (`make bench`); the API takes up to
/// [`MAX_SAMPLES`](crate::run::config::MAX_SAMPLES), within its budgets.
pub const PAGE_SAMPLES: usize = 2_000;

/// A value checked against its setting: a number within its bounds, or one
/// of its choices by name.
#[derive(Clone, Copy, Debug)]
pub enum Given<'a> {
    /// A number, in the setting's unit.
    Number(f64),
    /// A choice, by name.
    Choice(&'a str),
}

impl Given<'_> {
    fn number(self) -> f64 {
        match self {
            Given::Number(v) => v,
            Given::Choice(_) => f64::NAN,
        }
    }

    /// The item of `all` whose name is the choice.
    fn choice<T: Copy>(self, all: &[T], name: impl Fn(T) -> &'static str) -> Option<T> {
        let Given::Choice(text) = self else { return None };
        all.iter().copied().find(|&t| name(t) == text)
    }
}

/// The value a setting shows for a run's config and set-up; `None` where it
/// does not apply (the simulated noise and sample count of recorded data).
type Read = fn(&ScenarioConfig, &Setup) -> Option<String>;
/// Write a checked value into a config, given the set-up it has now.
type Write = fn(&mut ScenarioConfig, &Setup, Given);

/// One setting: what the catalogue lists, how it is read and written.
pub struct Setting {
    /// What the catalogue lists of it.
    pub entry: SettingEntry,
    read: Read,
    write: Write,
    /// Only a simulated run has it: recorded data refuses it.
    simulated_only: bool,
}

impl Setting {
    /// The text its input shows for `config`, resolved as `setup`.
    pub fn read(&self, config: &ScenarioConfig, setup: &Setup) -> Option<String> {
        (self.read)(config, setup)
    }

    /// `config` with this setting set from the text of its input; an error
    /// names the setting by its screen label.
    pub fn written(&self, config: &ScenarioConfig, setup: &Setup, text: &str) -> Result<ScenarioConfig> {
        let s = &self.entry;
        if self.simulated_only && matches!(setup.data, Data::Recorded { .. }) {
            return Err(Error::new(Kind::State, s.name, "recorded data has no simulated noise or sample count")
                .labelled(s.label));
        }
        let given = if s.kind == InputKind::Choice {
            let text = text.trim();
            if !s.choices.iter().any(|c| c.name == text) {
                let names: Vec<&str> = s.choices.iter().map(|c| c.name).collect();
                let expected = format!("be one of {}", names.join(", "));
                return Err(Error::range(Kind::Type, s.name, expected, format!("\"{text}\"")).labelled(s.label));
            }
            Given::Choice(text)
        } else {
            Given::Number(self.number(text)?)
        };
        let mut config = config.clone();
        (self.write)(&mut config, setup, given);
        Ok(config)
    }

    /// The number a setting's text holds, within the setting's bounds.
    fn number(&self, text: &str) -> Result<f64> {
        let s = &self.entry;
        let text = text.trim();
        let unit = if s.unit.is_empty() { String::new() } else { format!(" {}", s.unit) };
        let (low, high) = (setting_value(s.min), setting_value(s.max));
        let expected = match (s.kind, s.min_open) {
            (InputKind::Whole, _) => format!("be a whole number from {low} to {high}"),
            (_, true) => format!("be a number above {low}{unit} and at most {high}{unit}"),
            (_, false) => format!("be a number from {low}{unit} to {high}{unit}"),
        };
        let refuse = || Error::range(Kind::Range, s.name, expected.clone(), format!("\"{text}\"")).labelled(s.label);
        let v: f64 = text.parse().map_err(|_| refuse())?;
        let whole_ok = s.kind != InputKind::Whole || v.fract() == 0.0;
        let low_ok = if s.min_open { v > s.min } else { v >= s.min };
        if v.is_finite() && whole_ok && low_ok && v <= s.max {
            Ok(v)
        } else {
            Err(refuse())
        }
    }

    /// An error from the scenario, shown with the setting's label when it
    /// is about the field the setting writes.
    pub fn labelled(&self, e: Error) -> Error {
        let s = &self.entry;
        if e.path.starts_with(s.path) {
            let mut e = e.labelled(s.label);
            e.path = s.name.to_string();
            e
        } else {
            e
        }
    }
}

/// The setting called `name`.
pub fn setting(name: &str) -> Result<Setting> {
    let mut all = table();
    match all.iter().position(|s| s.entry.name == name) {
        Some(i) => Ok(all.swap_remove(i)),
        None => {
            let names: Vec<&str> = all.iter().map(|s| s.entry.name).collect();
            Err(Error::new(
                Kind::Type,
                "name",
                format!("unknown setting \"{name}\", expected one of {}", names.join(", ")),
            ))
        }
    }
}

/// The settings as the catalogue lists them, in the page's order.
pub fn settings() -> Vec<SettingEntry> {
    table().into_iter().map(|s| s.entry).collect()
}

/// A named choice with its label and description.
pub fn named(name: &'static str, label: &'static str, description: &'static str) -> Named {
    Named { name, label, description }
}

/// A setting shown as a number.
fn shown(v: f64) -> Option<String> {
    Some(setting_value(v))
}

/// The settings the page offers, in its order.
pub fn table() -> Vec<Setting> {
    let entry = |name, label, unit, kind, (min, min_open, max), path, group| SettingEntry {
        name,
        label,
        short: label,
        unit,
        kind,
        min,
        min_open,
        max,
        choices: Vec::new(),
        path,
        group,
    };
    let number =
        |name, label, unit, bounds, path, group| entry(name, label, unit, InputKind::Number, bounds, path, group);
    let choice = |name, label, choices, path| SettingEntry {
        choices,
        ..entry(name, label, "", InputKind::Choice, (0.0, false, 0.0), path, "run")
    };
    let setting = |entry, read: Read, write: Write| Setting { entry, read, write, simulated_only: false };
    let above = |max: f64| (0.0, true, max);
    let angle = |max: f64| (-max, true, max);
    vec![
        setting(
            entry("seed", "Seed", "", InputKind::Whole, (0.0, false, 9_007_199_254_740_991.0), "seed", "run"),
            |c, _| Some(c.seed.unwrap_or(0).to_string()),
            |c, _, v| c.seed = Some(v.number() as u64),
        ),
        setting(
            number("tilt_deg", "Δα", "°", above(MAX_RANDOM_TILT_DEG), "tilt_deg", "run"),
            |_, s| shown(s.tilt_deg),
            |c, _, v| c.tilt_deg = Some(v.number()),
        ),
        Setting {
            simulated_only: true,
            ..setting(
                number("noise_force", "Force σ", "N", above(MAX_WRENCH), "noise_sigma", "run"),
                |_, s| noise(s).map(|n| setting_value(n[0])),
                |c, s, v| c.noise_sigma = Some(noise_with(s, 0..3, v.number())),
            )
        },
        Setting {
            simulated_only: true,
            ..setting(
                number("noise_moment", "Moment σ", "N·m", above(MAX_WRENCH), "noise_sigma", "run"),
                |_, s| noise(s).map(|n| setting_value(n[3])),
                |c, s, v| c.noise_sigma = Some(noise_with(s, 3..6, v.number())),
            )
        },
        setting(
            number("prior_angle_deg", "Prior σ α β γ", "°", above(1e4), "prior_sigma", "run"),
            |_, s| shown(s.prior_sigma[1] * TO_USER[1]),
            |c, _, v| {
                let (p, v) = (c.prior_sigma.unwrap_or_default(), Some(v.number()));
                c.prior_sigma = Some(PartialState { alpha_deg: v, beta_deg: v, gamma_deg: v, ..p })
            },
        ),
        setting(
            number("prior_offset_mm", "Prior σ y z", "mm", above(1e5), "prior_sigma", "run"),
            |_, s| shown(s.prior_sigma[4] * 1000.0),
            |c, _, v| {
                let (p, m) = (c.prior_sigma.unwrap_or_default(), Some(v.number() / 1000.0));
                c.prior_sigma = Some(PartialState { y: m, z: m, ..p })
            },
        ),
        Setting {
            simulated_only: true,
            ..setting(
                SettingEntry {
                    short: "Samples",
                    ..entry(
                        "samples",
                        "Samples per contact",
                        "",
                        InputKind::Whole,
                        (2.0, false, PAGE_SAMPLES as f64),
                        "samples_per_contact",
                        "run",
                    )
                },
                |_, s| match &s.data {
                    Data::Simulated { sim, .. } => Some(sim.samples_per_contact.to_string()),
                    Data::Recorded { .. } => None,
                },
                |c, _, v| c.samples_per_contact = Some(v.number() as usize),
            )
        },
        setting(
            choice(
                "covariance_update",
                "P update",
                vec![
                    named(CovarianceUpdate::Joseph.name(), "Joseph", "(I − KH) P (I − KH)ᵀ + K R Kᵀ"),
                    named(CovarianceUpdate::Standard.name(), "eq. (5)", "(I − KH) P, as the paper prints it"),
                ],
                "covariance_update",
            ),
            |_, s| Some(s.form.name().to_string()),
            |c, _, v| {
                c.covariance_update = v.choice(&[CovarianceUpdate::Joseph, CovarianceUpdate::Standard], |u| u.name())
            },
        ),
        setting(
            choice(
                "turn_map",
                "Turn map",
                vec![
                    named(TurnMap::PaperEq11.name(), "eq. (11)", "β′ = −β, α kept: the paper's eq. (11)"),
                    named(
                        TurnMap::FixedForceDirection.name(),
                        "force kept",
                        "α′ = α + 2β, β′ = −β: the force keeps its direction, the rank of the paper's eq. (17)",
                    ),
                    named(
                        TurnMap::Geometry.name(),
                        "geometry",
                        "α′ = α + 2β, β′ = −β, y′ = −y, z′ = z − 2rβ: the Turn of Figs. 1–2, the contact at the peg's other edge",
                    ),
                ],
                "turn_map",
            ),
            |_, s| Some(s.turn_map.name().to_string()),
            |c, _, v| c.turn_map = v.choice(&TurnMap::ALL, TurnMap::name),
        ),
        setting(
            choice(
                "filter",
                "Filter",
                FilterKind::ALL.into_iter().map(|f| named(f.name(), f.label(), f.description())).collect(),
                "filter",
            ),
            |_, s| Some(s.filter.name().to_string()),
            |c, _, v| c.filter = v.choice(&FilterKind::ALL, FilterKind::name),
        ),
        setting(
            choice(
                "strategy",
                "Strategy",
                STRATEGIES.into_iter().map(|k| named(k.name(), k.label(), k.picks())).collect(),
                "strategy",
            ),
            |_, s| Some(s.strategy.kind().name().to_string()),
            |c, _, v| c.strategy = v.choice(&STRATEGIES, StrategyKind::name),
        ),
        setting(
            number("r_mm", "Peg radius r", "mm", above(MAX_LENGTH_M * 1000.0), "geometry.r", "setup"),
            |_, s| shown(s.geometry.r * 1000.0),
            |c, _, v| {
                let g = c.geometry.unwrap_or_default();
                c.geometry = Some(crate::model::measurement::Geometry { r: v.number() / 1000.0, ..g })
            },
        ),
        setting(
            SettingEntry {
                short: "L",
                ..number(
                    "l_mm",
                    "Sensor-to-contact distance L",
                    "mm",
                    above(MAX_LENGTH_M * 1000.0),
                    "geometry.l",
                    "setup",
                )
            },
            |_, s| shown(s.geometry.l * 1000.0),
            |c, _, v| {
                let g = c.geometry.unwrap_or_default();
                c.geometry = Some(crate::model::measurement::Geometry { l: v.number() / 1000.0, ..g })
            },
        ),
        setting(
            number("initial_force", "Initial F", "N", above(MAX_WRENCH), "initial.force", "setup"),
            |_, s| shown(s.initial[0]),
            |c, _, v| c.initial = Some(PartialState { force: Some(v.number()), ..c.initial.unwrap_or_default() }),
        ),
        setting(
            SettingEntry {
                short: "α₀",
                ..number("initial_alpha_deg", "Initial α", "°", above(90.0), "initial.alpha_deg", "setup")
            },
            |_, s| shown(s.initial[1] * TO_USER[1]),
            |c, _, v| c.initial = Some(PartialState { alpha_deg: Some(v.number()), ..c.initial.unwrap_or_default() }),
        ),
        setting(
            SettingEntry {
                short: "β₀",
                ..number("initial_beta_deg", "Initial β", "°", angle(45.0), "initial.beta_deg", "setup")
            },
            |_, s| shown(s.initial[2] * TO_USER[2]),
            |c, _, v| c.initial = Some(PartialState { beta_deg: Some(v.number()), ..c.initial.unwrap_or_default() }),
        ),
        setting(
            SettingEntry {
                short: "γ₀",
                ..number("initial_gamma_deg", "Initial γ", "°", angle(45.0), "initial.gamma_deg", "setup")
            },
            |_, s| shown(s.initial[3] * TO_USER[3]),
            |c, _, v| c.initial = Some(PartialState { gamma_deg: Some(v.number()), ..c.initial.unwrap_or_default() }),
        ),
    ]
}

/// The strategies the Strategy setting offers.
const STRATEGIES: [StrategyKind; 4] =
    [StrategyKind::CHOOSING[0], StrategyKind::CHOOSING[1], StrategyKind::CHOOSING[2], StrategyKind::Scripted];

/// The simulated noise σ of a set-up, per channel; `None` for recorded data.
fn noise(setup: &Setup) -> Option<[f64; 6]> {
    match &setup.data {
        Data::Simulated { sim, .. } => Some(sim.noise_sigma.into()),
        Data::Recorded { .. } => None,
    }
}

/// The set-up's noise σ with `channels` set to `v`.
fn noise_with(setup: &Setup, channels: std::ops::Range<usize>, v: f64) -> [f64; 6] {
    let mut n = noise(setup).unwrap_or([0.0; 6]);
    n[channels].fill(v);
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Every setting shows what was written into it: its read and its write
    /// are the two halves of one entry.
    #[test]
    fn every_setting_reads_back_what_it_wrote() {
        let config = ScenarioConfig::default();
        let setup = config.resolve().unwrap();
        for s in table() {
            let e = &s.entry;
            let text = match e.kind {
                InputKind::Choice => e.choices.last().unwrap().name.to_string(),
                InputKind::Whole => setting_value((e.min + e.max.min(1e4)).div_euclid(2.0).max(e.min + 1.0)),
                InputKind::Number => setting_value(0.3 * e.max.min(50.0) + 0.7 * e.min.max(-10.0)),
            };
            let written = s.written(&config, &setup, &text).unwrap_or_else(|err| panic!("{}: {err}", e.name));
            let shown = s.read(&written, &written.resolve().unwrap());
            assert_eq!(shown.as_deref(), Some(text.as_str()), "{} written as {text}", e.name);
            let other = setting(e.name).unwrap();
            assert!(other.written(&config, &setup, "not a value").is_err(), "{}", e.name);
        }
    }
}
