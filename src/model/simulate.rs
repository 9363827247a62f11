//! The truth simulator: what the wrist sensor would read during one contact,
//! `z = h(x_true) + bias + noise`, with an optional model mismatch of the kind
//! the paper blames for its experimental bias.

use crate::model::measurement::{measure, Geometry};
use crate::model::rng::Rng;
use crate::model::state::{State, Wrench, BETA, F, M};
use serde::{Deserialize, Serialize};

/// What the filter's model leaves out, for the experiment preset.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mismatch {
    /// The peg yields in the gripper by this many degrees per newton of
    /// contact force, an unmodelled rotation added to β in the readings.
    #[serde(default)]
    pub compliance_deg_per_newton: f64,
    /// A constant offset on each channel `Fx … Mz` (N, N·m).
    #[serde(default)]
    pub sensor_bias: [f64; M],
}

/// Generates the samples of each contact from the truth.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulator {
    /// The peg radius and the sensor-to-contact distance.
    pub geometry: Geometry,
    /// Standard deviation of the sensor noise per channel.
    pub noise_sigma: Wrench,
    /// Samples of each contact.
    pub samples_per_contact: usize,
    /// The model mismatch added to the readings.
    pub mismatch: Mismatch,
    /// The generator of the noise.
    pub rng: Rng,
}

/// Stream of the seed that draws sensor noise.
pub const NOISE_STREAM: u64 = 1;

impl Simulator {
    /// The readings of one contact at `truth` with turn sign `s`.
    pub fn contact(&mut self, truth: &State, s: f64) -> Vec<Wrench> {
        let mut seen = *truth;
        seen[BETA] += (self.mismatch.compliance_deg_per_newton * truth[F]).to_radians();
        let clean = measure(&seen, s, &self.geometry) + Wrench::from(self.mismatch.sensor_bias);
        (0..self.samples_per_contact)
            .map(|_| clean + Wrench::from_fn(|c, _| self.noise_sigma[c] * self.rng.normal()))
            .collect()
    }
}
