//! The unscented Kalman filter, with Van der Merwe's scaled sigma points
//! (filterpy's `MerweScaledSigmaPoints`), on the full state.
#![allow(non_snake_case)]

use crate::filter::estimate::{CovarianceUpdate, FilterError};
use crate::filter::linalg::{back3, cholesky3, forward3};
use crate::model::measurement::{measure_reduced, reduce, Geometry, INFORMATIVE};
use crate::model::state::{Covariance, State, Wrench, N};
use serde::{Deserialize, Serialize};

/// The UKF's scaling: `λ = α² (n + κ) − n`; `β` weighs the centre point
/// in the covariance (2 is optimal for a Gaussian prior).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UkfParams {
    /// α, the spread of the sigma points (0 < α ≤ 10).
    pub alpha: f64,
    /// β, the prior knowledge of the distribution (2 for a Gaussian).
    pub beta: f64,
    /// κ, the secondary scaling (κ > −6).
    pub kappa: f64,
}

impl Default for UkfParams {
    fn default() -> Self {
        UkfParams { alpha: 1.0, beta: 2.0, kappa: 0.0 }
    }
}

impl UkfParams {
    /// `n + λ = α² (n + κ)`, which must be positive.
    pub fn scale(&self) -> f64 {
        self.alpha * self.alpha * (N as f64 + self.kappa)
    }

    /// Mean and covariance weights, centre point first.
    pub fn weights(&self) -> ([f64; 2], [f64; 2]) {
        let c = self.scale();
        let lambda = c - N as f64;
        let (m0, wi) = (lambda / c, 0.5 / c);
        ([m0, wi], [m0 + 1.0 - self.alpha * self.alpha + self.beta, wi])
    }
}

type Sigmas = [State; 2 * N + 1];

/// The unscented filter over the full state (`n = 6`): for each sample the
/// sigma points `x`, `x ± Lᵢ` with `L L ᵀ = (n + λ) P` (the columns of the
/// lower Cholesky factor, as filterpy's `MerweScaledSigmaPoints`), then
///
/// ```text
/// ẑ = Σ Wmᵢ h(χᵢ),  S = Σ Wcᵢ (h(χᵢ) − ẑ)(…)ᵀ + R,  Pxz = Σ Wcᵢ (χᵢ − x)(h(χᵢ) − ẑ)ᵀ
/// K = Pxz S⁻¹,  x ← x + K (z − ẑ),  P ← P − K S Kᵀ
/// ```
///
/// There is no process noise: the state does not change within a contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ukf {
    /// The estimate, in SI units.
    pub x: State,
    /// Its covariance, in SI units.
    pub P: Covariance,
    /// The sigma points' scaling.
    pub params: UkfParams,
    /// Kept for the contacts after (the UKF updates P as `P − K S Kᵀ`).
    pub form: CovarianceUpdate,
}

impl Ukf {
    /// The sigma points of `(x, P)`; an error when `(n + λ) P` has no
    /// Cholesky factor.
    fn sigma_points(&self) -> Result<Sigmas, FilterError> {
        let L = (self.P * self.params.scale())
            .cholesky()
            .ok_or(FilterError::NotFactorisable("(n + λ) P, whose Cholesky factor gives the UKF's sigma points,"))?
            .l();
        let mut points = [self.x; 2 * N + 1];
        for i in 0..N {
            points[1 + i] += L.column(i);
            points[1 + N + i] -= L.column(i);
        }
        Ok(points)
    }

    /// Filter one sample; returns its NIS. On error the filter is left as
    /// it was.
    pub fn update(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<f64, FilterError> {
        const C: usize = INFORMATIVE.len();
        let points = self.sigma_points()?;
        let ([m0, mi], [c0, ci]) = self.params.weights();
        let weight = |k: usize, centre: f64, other: f64| if k == 0 { centre } else { other };
        let hs: [[f64; C]; 2 * N + 1] = std::array::from_fn(|k| measure_reduced(&reduce(&points[k]), s, g).0);
        let mut zp = [0.0; C];
        for (k, h) in hs.iter().enumerate() {
            for m in 0..C {
                zp[m] += h[m] * weight(k, m0, mi);
            }
        }
        let mut S: [[f64; C]; C] =
            std::array::from_fn(|m| std::array::from_fn(|n| if m == n { r[INFORMATIVE[m]] } else { 0.0 }));
        let mut Pxz = [[0.0; C]; N];
        for (k, h) in hs.iter().enumerate() {
            let c = weight(k, c0, ci);
            let dz: [f64; C] = std::array::from_fn(|m| h[m] - zp[m]);
            for m in 0..C {
                for n in 0..C {
                    S[m][n] += dz[m] * dz[n] * c;
                }
                for i in 0..N {
                    Pxz[i][m] += (points[k][i] - self.x[i]) * dz[m] * c;
                }
            }
        }
        let L = cholesky3(&S)?;
        // K = Pxz S⁻¹, row by row.
        let K: [[f64; C]; N] = std::array::from_fn(|i| back3(&L, &forward3(&L, &Pxz[i])));
        let nu: [f64; C] = std::array::from_fn(|m| z[INFORMATIVE[m]] - zp[m]);
        let nis = forward3(&L, &nu).iter().map(|v| v * v).sum::<f64>();
        let x = self.x + State::from_fn(|i, _| (0..C).map(|m| K[i][m] * nu[m]).sum::<f64>());
        // P − K S Kᵀ
        let KS: [[f64; C]; N] =
            std::array::from_fn(|i| std::array::from_fn(|n| (0..C).map(|m| K[i][m] * S[m][n]).sum()));
        let P = Covariance::from_fn(|i, j| self.P[(i, j)] - (0..C).map(|n| KS[i][n] * K[j][n]).sum::<f64>());
        if !x.iter().chain(P.iter()).chain([&nis]).all(|v| v.is_finite()) {
            return Err(FilterError::NotFinite);
        }
        self.x = x;
        self.P = P;
        Ok(nis)
    }
}
