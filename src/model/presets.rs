//! The paper's two simulated contact sequences and its PUMA 560 experiment,
//! with the values the paper leaves unprinted pinned down (see the
//! reproduction notes in the README).

use crate::model::moves::{ContactChange, Move};
use crate::model::rng::Rng;
use crate::model::simulate::Mismatch;
use crate::model::state::PerState;
use serde::{Deserialize, Serialize};

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
/// The paper's set-ups.
pub enum Preset {
    /// First contact, Turn, Tilt(+26°), Reverse (paper Figs. 5–8).
    #[serde(rename = "paper-seq1")]
    PaperSeq1,
    /// First contact, Reverse, Turn, Tilt(+26°) (paper Figs. 9–12).
    #[serde(rename = "paper-seq2")]
    PaperSeq2,
    /// The PUMA 560 experiment: Reverse, Turn, Tilt(−35°), with model mismatch
    /// (paper Figs. 15–18).
    #[serde(rename = "experiment")]
    Experiment,
}

/// Everything a preset sets. Offsets in metres, angles in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct PresetValues {
    /// The true state (N, °, m).
    pub truth: PerState<f64>,
    /// The filter's first guess (N, °, m).
    pub initial: PerState<f64>,
    /// The prior standard deviations (N, °, m).
    pub prior_sigma: PerState<f64>,
    /// σ of the simulated noise on Fx, Fy, Fz (N) and Mx, My, Mz (N·m).
    pub noise_sigma: [f64; 6],
    /// The time between samples, in s.
    pub sample_period_s: f64,
    /// The moves the paper makes after the first contact.
    pub moves: Vec<ContactChange>,
    /// What the filter's model leaves out of the simulated readings.
    pub mismatch: Mismatch,
}

/// The sensor noise of the simulated presets: 0.14 N on forces (eq. 15's F
/// entry then prints 0.0001, as the paper's does), 0.01 N·m on moments.
pub const PAPER_NOISE: [f64; 6] = [0.14, 0.14, 0.14, 0.01, 0.01, 0.01];
/// The tilt the paper used, in degrees.
pub const PAPER_TILT_DEG: f64 = 26.0;

/// The paper's simulated truth (section 7).
pub const PAPER_TRUTH: PerState<f64> =
    PerState { force: 5.0, alpha_deg: 38.0, beta_deg: 7.0, gamma_deg: 3.0, y: 0.0093, z: 0.0074 };
/// The initial guess of the simulated presets.
pub const PAPER_INITIAL: PerState<f64> =
    PerState { force: 4.5, alpha_deg: 36.0, beta_deg: 5.0, gamma_deg: 3.0, y: 0.0, z: 0.0 };
/// Prior standard deviations: 10° on the angles (eq. 15), 1 N, 8 mm.
pub const PAPER_PRIOR_SIGMA: PerState<f64> =
    PerState { force: 1.0, alpha_deg: 10.0, beta_deg: 10.0, gamma_deg: 10.0, y: 0.008, z: 0.008 };

/// The paper's experimental final estimates (section 8), shown beside ours.
pub const PAPER_EXPERIMENT_FINAL: PerState<f64> =
    PerState { force: 5.137, alpha_deg: 42.57, beta_deg: -5.87, gamma_deg: 12.42, y: -0.0061, z: 0.0038 };

impl Preset {
    /// Every preset, in the page's order.
    pub const ALL: [Preset; 3] = [Preset::PaperSeq1, Preset::PaperSeq2, Preset::Experiment];

    /// The preset's set-up.
    pub fn values(self) -> PresetValues {
        let tilt = |delta_deg| ContactChange::single(Move::Tilt { delta_deg });
        let turn = ContactChange::single(Move::Turn);
        let reverse = ContactChange::single(Move::Reverse);
        let paper = |moves| PresetValues {
            truth: PAPER_TRUTH,
            initial: PAPER_INITIAL,
            prior_sigma: PAPER_PRIOR_SIGMA,
            noise_sigma: PAPER_NOISE,
            sample_period_s: 0.001,
            moves,
            mismatch: Mismatch::default(),
        };
        match self {
            Preset::PaperSeq1 => paper(vec![turn, tilt(PAPER_TILT_DEG), reverse]),
            Preset::PaperSeq2 => paper(vec![reverse, turn, tilt(PAPER_TILT_DEG)]),
            Preset::Experiment => PresetValues {
                truth: PerState { force: 5.0, alpha_deg: 78.0, beta_deg: 5.0, gamma_deg: 12.0, y: 0.0077, z: 0.00948 },
                initial: PerState { force: 4.5, alpha_deg: 75.0, beta_deg: 3.0, gamma_deg: 10.0, y: 0.0, z: 0.0 },
                prior_sigma: PAPER_PRIOR_SIGMA,
                noise_sigma: PAPER_NOISE,
                sample_period_s: 0.005,
                moves: vec![reverse, turn, tilt(-35.0)],
                mismatch: Mismatch { compliance_deg_per_newton: 0.2, sensor_bias: [0.0, 0.05, -0.05, 0.002, 0.0, 0.0] },
            },
        }
    }

    /// The paper's figure of the preset's first contact: its later
    /// contacts are the figures after it (Figs. 5–8, 9–12, 15–18).
    pub fn first_figure(self) -> usize {
        match self {
            Preset::PaperSeq1 => 5,
            Preset::PaperSeq2 => 9,
            Preset::Experiment => 15,
        }
    }

    /// The preset's name in configs: "paper-seq1", "paper-seq2" or "experiment".
    pub fn name(self) -> &'static str {
        match self {
            Preset::PaperSeq1 => "paper-seq1",
            Preset::PaperSeq2 => "paper-seq2",
            Preset::Experiment => "experiment",
        }
    }
}

/// Ranges a random truth is drawn from, uniformly and independently per
/// state, in user units (`{ "force": [3, 8], "alpha_deg": [25, 55], … }`);
/// keys left out keep their defaults.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null, type = "PerState<[number, number]>"))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(transparent)]
pub struct TruthRanges(pub PerState<[f64; 2]>);

impl<'de> Deserialize<'de> for TruthRanges {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Given {
            force: Option<[f64; 2]>,
            alpha_deg: Option<[f64; 2]>,
            beta_deg: Option<[f64; 2]>,
            gamma_deg: Option<[f64; 2]>,
            y: Option<[f64; 2]>,
            z: Option<[f64; 2]>,
        }
        let g = Given::deserialize(d)?;
        let base = TruthRanges::default().0;
        Ok(TruthRanges(PerState {
            force: g.force.unwrap_or(base.force),
            alpha_deg: g.alpha_deg.unwrap_or(base.alpha_deg),
            beta_deg: g.beta_deg.unwrap_or(base.beta_deg),
            gamma_deg: g.gamma_deg.unwrap_or(base.gamma_deg),
            y: g.y.unwrap_or(base.y),
            z: g.z.unwrap_or(base.z),
        }))
    }
}

/// Stream of the seed that draws random truths.
pub const TRUTH_STREAM: u64 = 3;

impl Default for TruthRanges {
    /// Around the paper's set-up, within what its prior (10° on the angles)
    /// calls plausible.
    fn default() -> Self {
        TruthRanges(PerState {
            force: [3.0, 8.0],
            alpha_deg: [25.0, 55.0],
            beta_deg: [-10.0, 10.0],
            gamma_deg: [-12.0, 12.0],
            y: [-0.01, 0.01],
            z: [-0.01, 0.01],
        })
    }
}

impl TruthRanges {
    /// A truth drawn uniformly within the ranges (N, °, m).
    pub fn draw(&self, rng: &mut Rng) -> PerState<f64> {
        PerState::from_array(self.0.to_array().map(|[low, high]| rng.uniform_in(low, high)))
    }
}
