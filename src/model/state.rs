//! The six uncertainties of one contact, `x = [F, α, β, γ, y, z]` (the paper's
//! order), and the wrench a six-axis sensor measures.
//!
//! Inside the core everything is SI: newtons, radians, metres. The user-facing
//! keys (`force`, `alpha_deg`, …) carry degrees for the angles; [`PerState`]
//! converts between the two.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Number of uncertainties.
pub const N: usize = 6;
/// Number of wrench channels `Fx, Fy, Fz, Mx, My, Mz`.
pub const M: usize = 6;

/// Index of F, the contact force.
pub const F: usize = 0;
/// Index of α, the contact angle.
pub const ALPHA: usize = 1;
/// Index of β, the grasp angle error.
pub const BETA: usize = 2;
/// Index of γ, the friction angle.
pub const GAMMA: usize = 3;
/// Index of y, the lateral offset of the grasp.
pub const Y: usize = 4;
/// Index of z, the axial offset of the grasp.
pub const Z: usize = 5;

/// State vector in SI units.
pub type State = SVector<f64, N>;
/// Error covariance in SI units.
pub type Covariance = SMatrix<f64, N, N>;
/// One six-axis sample `[Fx, Fy, Fz, Mx, My, Mz]` in N and N·m.
pub type Wrench = SVector<f64, M>;

/// The API keys of the states, in state order.
pub const KEYS: [&str; N] = ["force", "alpha_deg", "beta_deg", "gamma_deg", "y", "z"];
/// Symbols as the paper writes them.
pub const SYMBOLS: [&str; N] = ["F", "α", "β", "γ", "y", "z"];
/// Wrench channel names, in channel order.
pub const CHANNELS: [&str; M] = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"];
/// The unit of each channel.
pub const CHANNEL_UNITS: [&str; M] = ["N", "N", "N", "N·m", "N·m", "N·m"];

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Factor from SI to the unit of each state's API key (`alpha_deg` in
/// degrees, `y` in metres).
pub const TO_USER: [f64; N] = [1.0, DEG, DEG, DEG, 1.0, 1.0];
/// Factor from SI to the unit each state is shown in on screen: N, degrees, mm.
pub const TO_DISPLAY: [f64; N] = [1.0, DEG, DEG, DEG, 1000.0, 1000.0];
/// The unit each state is shown in on screen.
pub const DISPLAY_UNITS: [&str; N] = ["N", "°", "°", "°", "mm", "mm"];
/// The unit of each state's API key.
pub const USER_UNITS: [&str; N] = ["N", "°", "°", "°", "m", "m"];
/// The SI unit of each state, as P and the covariance CSV use it.
pub const SI_UNITS: [&str; N] = ["N", "rad", "rad", "rad", "m", "m"];
/// What each state is, in words.
pub const MEANINGS: [&str; N] = [
    "magnitude of the contact force",
    "contact angle between the peg and the surface",
    "grasping angle error (peg tilt in the gripper)",
    "friction angle (force tilt away from the surface normal)",
    "lateral offset of the real contact point",
    "axial offset of the real contact point",
];

/// One value per state, keyed as the API names them.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PerState<T> {
    /// F, the contact force, in N.
    pub force: T,
    /// α, the contact angle, in degrees.
    pub alpha_deg: T,
    /// β, the grasp angle error, in degrees.
    pub beta_deg: T,
    /// γ, the friction angle, in degrees.
    pub gamma_deg: T,
    /// y, the lateral offset, in m.
    pub y: T,
    /// z, the axial offset, in m.
    pub z: T,
}

impl<T> PerState<T> {
    /// From the six values in state order.
    pub fn from_array(a: [T; N]) -> Self {
        let [force, alpha_deg, beta_deg, gamma_deg, y, z] = a;
        PerState { force, alpha_deg, beta_deg, gamma_deg, y, z }
    }
}

impl<T: Copy> PerState<T> {
    /// The six values in state order.
    pub fn to_array(&self) -> [T; N] {
        [self.force, self.alpha_deg, self.beta_deg, self.gamma_deg, self.y, self.z]
    }
}

impl PerState<f64> {
    /// User units (degrees for the angles) from an SI vector.
    pub fn from_si(x: &State) -> Self {
        Self::from_array(std::array::from_fn(|i| x[i] * TO_USER[i]))
    }

    /// The SI vector of values given in user units.
    pub fn to_si(&self) -> State {
        let a = self.to_array();
        State::from_fn(|i, _| a[i] / TO_USER[i])
    }
}

/// The same values with some keys absent: how a config overrides a preset.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartialState {
    #[serde(skip_serializing_if = "Option::is_none")]
    /// F, in N.
    pub force: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// α, in degrees.
    pub alpha_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// β, in degrees.
    pub beta_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// γ, in degrees.
    pub gamma_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// y, in m.
    pub y: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// z, in m.
    pub z: Option<f64>,
}

impl PartialState {
    /// `base` with the keys present here replaced.
    pub fn over(&self, base: PerState<f64>) -> PerState<f64> {
        PerState {
            force: self.force.unwrap_or(base.force),
            alpha_deg: self.alpha_deg.unwrap_or(base.alpha_deg),
            beta_deg: self.beta_deg.unwrap_or(base.beta_deg),
            gamma_deg: self.gamma_deg.unwrap_or(base.gamma_deg),
            y: self.y.unwrap_or(base.y),
            z: self.z.unwrap_or(base.z),
        }
    }
}

/// `a b`, never inlined: each shape's product is one function in the
/// .wasm however many places use it (an unrolled 6×6 product is about
/// 2 KB a copy). The same association as `a * b`, so the same bits.
#[inline(never)]
pub fn mul<const R: usize, const K: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, K>,
    b: &nalgebra::SMatrix<f64, K, C>,
) -> nalgebra::SMatrix<f64, R, C> {
    a * b
}

/// `a p aᵀ`, never inlined, as `a * p * a.transpose()` computes it.
#[inline(never)]
pub fn congruence<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    p: &nalgebra::SMatrix<f64, C, C>,
) -> nalgebra::SMatrix<f64, R, R> {
    a * p * a.transpose()
}
