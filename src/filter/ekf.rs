//! The Extended Kalman Filter of the paper's eqs. (1)–(5), used as an
//! estimator of a stationary state over the samples of one contact.
//!
//! Notation (Gelb's, as the paper uses it): `x` state, `P` error covariance,
//! `z` measurement, `h(x)` measurement model, `H = ∂h/∂x`, `R` measurement
//! noise covariance, `S = H P Hᵀ + R`, `K = P Hᵀ S⁻¹`. There is no process
//! model: the uncertainties do not change within a contact.
//!
//! Per sample the model is linearised once at the current estimate, then
//!
//! ```text
//! x ← x + K (z − h(x))                              (eq. 2)
//! P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ               (Joseph form, default)
//! P ← (I − K H) P                                   (eq. 5, selectable)
//! ```
//!
//! [`Estimate::update_literal`] is that literal 6×6 form with a Cholesky solve of
//! `S`. [`ContactFilter`] is the form that runs, equal to it in exact
//! arithmetic (tests and the benchmark hold the two within 1e-9 relative):
//!
//! - the model depends on `x` only through `w = A x = (F, θ, y, z)`, so the
//!   filter runs on `w` with `P_w = A P Aᵀ`, and lifts back at the end:
//!   `x = x₀ + B (w − w₀)`, `P = P₀ − B (P_w₀ − P_w) Bᵀ`, `B = P₀ Aᵀ P_w₀⁻¹`
//!   (every EKF correction lies in the span of `P Aᵀ = B P_w`);
//! - with a diagonal `R` the informative channels `Fy, Fz, Mx` are taken one
//!   scalar at a time with the sample's one linearisation, the later
//!   channels' `P Hᵀ`, `S` and innovations corrected step by step (an LDLᵀ of
//!   `S`), and `P` updated once; the other channels have zero rows in `H` and
//!   change nothing.
#![allow(non_snake_case)]

use crate::filter::estimate::{CovarianceUpdate, Estimate, FilterError};
use crate::filter::linalg::{back3, cholesky3, forward3};
use crate::model::measurement::{
    measure_reduced, measure_with_jacobian, reduce, reduction, Geometry, Jacobian, Reduced, INFORMATIVE, W,
};
use crate::model::state::{congruence, mul, Covariance, State, Wrench, M, N};
use nalgebra::SMatrix;

/// One sample through the literal 6×6 equations (1)–(5), every quantity kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// `h(x̂⁻)`, the wrench the prior predicts.
    pub h: Wrench,
    /// `H`, the Jacobian of h at the prior, eq. (14)/(16).
    pub H: Jacobian,
    /// `R`, the measurement noise covariance (N², N·m²).
    pub R: SMatrix<f64, M, M>,
    /// `S = H P⁻ Hᵀ + R`.
    pub S: SMatrix<f64, M, M>,
    /// `K = P⁻ Hᵀ S⁻¹`.
    pub K: SMatrix<f64, N, M>,
    /// `ν = z − h(x̂⁻)`.
    pub innovation: Wrench,
    /// `x̂⁺`, the estimate after the sample (SI units).
    pub x: State,
    /// `P⁺`, its covariance (SI units).
    pub P: Covariance,
    /// `νᵀ S⁻¹ ν`.
    pub nis: f64,
}

impl Estimate {
    /// The same sample through the literal 6×6 equations with a Cholesky
    /// solve of `S`: the reference the fast form is checked against, and
    /// what the page shows of one sample.
    pub fn literal_step(&self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<Step, FilterError> {
        let (h, H) = measure_with_jacobian(&self.x, s, g);
        let R = SMatrix::<f64, M, M>::from_diagonal(r);
        let S = congruence(&H, &self.P) + R;
        let chol = S.cholesky().ok_or(FilterError::NotPositiveDefinite { channel: None, value: f64::NAN })?;
        // K = P Hᵀ S⁻¹ = (S⁻¹ H P)ᵀ, P and S being symmetric.
        let K = chol.solve(&mul(&H, &self.P)).transpose();
        let innovation = z - h;
        let x = self.x + K * innovation;
        let A = Covariance::identity() - mul(&K, &H);
        let P = match self.form {
            CovarianceUpdate::Joseph => congruence(&A, &self.P) + congruence(&K, &R),
            CovarianceUpdate::Standard => mul(&A, &self.P),
        };
        let P = (P + P.transpose()) * 0.5;
        let nis = innovation.dot(&chol.solve(&innovation));
        if !x.iter().chain(P.iter()).chain([&nis]).all(|v| v.is_finite()) {
            return Err(FilterError::NotFinite);
        }
        Ok(Step { h, H, R, S, K, innovation, x, P, nis })
    }

    /// Take one sample through the literal equations.
    pub fn update_literal(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<(), FilterError> {
        let step = self.literal_step(z, r, s, g)?;
        self.x = step.x;
        self.P = step.P;
        Ok(())
    }
}

/// The iterated EKF stops when its step is below this share of every σ…
pub const IEKF_TOLERANCE: f64 = 1e-10;
/// …or after this many linearisations.
pub const IEKF_ITERATIONS: usize = 20;

/// `P_w`, the covariance of the reduced state.
type ReducedCovariance = SMatrix<f64, W, W>;

/// The filter over one contact's samples, on the reduced state `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactFilter {
    prior: Estimate,
    /// `B = P₀ Aᵀ P_w₀⁻¹`.
    B: SMatrix<f64, N, W>,
    w0: Reduced,
    pw0: ReducedCovariance,
    w: Reduced,
    pw: ReducedCovariance,
}

impl ContactFilter {
    /// Start a contact from the estimate and covariance carried into it.
    pub fn new(prior: &Estimate) -> Result<Self, FilterError> {
        let A = reduction();
        let G0 = mul(&prior.P, &A.transpose());
        let pw0 = mul(&A, &G0);
        let pw0 = (pw0 + pw0.transpose()) * 0.5;
        let chol = pw0.cholesky().ok_or(FilterError::ReducedSingular)?;
        let B = chol.solve(&G0.transpose()).transpose();
        let w0 = reduce(&prior.x);
        Ok(ContactFilter { prior: *prior, B, w0, pw0, w: w0, pw: pw0 })
    }

    /// Filter one sample `z` with measurement variances `r` (the diagonal of
    /// `R`) and turn sign `s`. On error the filter is left as it was.
    ///
    /// Returns the sample's normalised innovation squared, `νᵀ S⁻¹ ν` over
    /// the informative channels (χ² with 3 degrees of freedom when the
    /// model holds).
    pub fn update(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<f64, FilterError> {
        const C: usize = INFORMATIVE.len();
        let (h, H) = measure_reduced(&self.w, s, g);
        let joseph = self.prior.form == CovarianceUpdate::Joseph;
        let mut P = self.pw;
        let mut w = self.w;
        // Everything the scalar steps need, from the sample's one
        // linearisation: U = P Hᵀ, S = H P Hᵀ + R, innovations z − h.
        let mut U: [[f64; W]; C] =
            std::array::from_fn(|m| std::array::from_fn(|i| (0..W).map(|j| P[(i, j)] * H[m][j]).sum()));
        let mut S = [[0.0; C]; C];
        for m in 0..C {
            for n in m..C {
                S[m][n] = (0..W).map(|j| H[m][j] * U[n][j]).sum::<f64>() + if m == n { r[INFORMATIVE[m]] } else { 0.0 };
            }
        }
        let mut nu: [f64; C] = std::array::from_fn(|m| z[INFORMATIVE[m]] - h[m]);
        // Channel by channel: each step updates the later channels' U, S and
        // innovation as the sequential form would (an LDLᵀ of S).
        let mut gains = [[0.0; W]; C];
        let mut nis = 0.0;
        let mut s_diag = [0.0; C];
        for k in 0..C {
            let s_k = S[k][k];
            if !(s_k > 0.0 && s_k.is_finite()) {
                return Err(FilterError::NotPositiveDefinite { channel: Some(INFORMATIVE[k]), value: s_k });
            }
            let inv = 1.0 / s_k;
            let u = U[k];
            let gain: [f64; W] = std::array::from_fn(|i| u[i] * inv);
            for i in 0..W {
                w[i] += gain[i] * nu[k];
            }
            let row = S[k];
            for m in k + 1..C {
                let f = row[m] * inv;
                for i in 0..W {
                    U[m][i] -= u[i] * f;
                }
                nu[m] -= nu[k] * f;
                for (s_mn, s_kn) in S[m][m..].iter_mut().zip(&row[m..]) {
                    *s_mn -= s_kn * f;
                }
            }
            gains[k] = gain;
            s_diag[k] = s_k;
            nis += nu[k] * nu[k] * inv;
        }
        // P after the three scalar steps, each in the chosen form.
        for i in 0..W {
            for j in i..W {
                let mut d = 0.0;
                for k in 0..C {
                    let (g, u) = (&gains[k], &U[k]);
                    d += if joseph { g[i] * u[j] + u[i] * g[j] - s_diag[k] * g[i] * g[j] } else { g[i] * u[j] };
                }
                let v = P[(i, j)] - d;
                P[(i, j)] = v;
                P[(j, i)] = v;
            }
        }
        if !w.iter().chain(P.iter()).all(|v| v.is_finite()) {
            return Err(FilterError::NotFinite);
        }
        self.w = w;
        self.pw = P;
        Ok(nis)
    }

    /// One sample through the iterated EKF: Gauss–Newton re-linearisation
    /// about the updated estimate,
    ///
    /// ```text
    /// wᵢ₊₁ = ŵ + Kᵢ (z − h(wᵢ) − Hᵢ (ŵ − wᵢ)),   Kᵢ = P Hᵢᵀ (Hᵢ P Hᵢᵀ + R)⁻¹
    /// ```
    ///
    /// from `w₀ = ŵ` until the step is below [`IEKF_TOLERANCE`] of every σ
    /// or after [`IEKF_ITERATIONS`]; `P` from the last linearisation, in the
    /// chosen form. Returns the NIS of the prior's innovation (the first
    /// iteration's, as the EKF's) and the iterations made. On error the
    /// filter is left as it was.
    pub fn update_iterated(
        &mut self,
        z: &Wrench,
        r: &Wrench,
        s: f64,
        g: &Geometry,
    ) -> Result<(f64, usize), FilterError> {
        const C: usize = INFORMATIVE.len();
        let (prior, P) = (self.w, self.pw);
        let sd: [f64; W] = std::array::from_fn(|i| P[(i, i)].max(f64::MIN_POSITIVE).sqrt());
        let (mut w, mut nis, mut iterations) = (prior, 0.0, 0);
        // The last linearisation: H, U = P Hᵀ and the Cholesky factor of S = H U + R.
        let mut last = ([[0.0; W]; C], [[0.0; W]; C], [[0.0; C]; C]);
        while iterations < IEKF_ITERATIONS {
            let (h, H) = measure_reduced(&w, s, g);
            // Only Mx depends on y and z: the force rows have two nonzeros.
            let width = |m: usize| if m < 2 { 2 } else { W };
            let U: [[f64; W]; C] =
                std::array::from_fn(|m| std::array::from_fn(|i| (0..width(m)).map(|j| P[(i, j)] * H[m][j]).sum()));
            let mut S = [[0.0; C]; C];
            for m in 0..C {
                for n in 0..=m {
                    S[m][n] = (0..width(n)).map(|j| H[n][j] * U[m][j]).sum::<f64>();
                }
                S[m][m] += r[INFORMATIVE[m]];
            }
            let L = cholesky3(&S)?;
            let nu: [f64; C] = std::array::from_fn(|m| z[INFORMATIVE[m]] - h[m]);
            if iterations == 0 {
                let y = forward3(&L, &nu);
                nis = y.iter().map(|v| v * v).sum();
            }
            // wᵢ₊₁ = ŵ + U S⁻¹ (ν − H (ŵ − wᵢ))
            let rhs: [f64; C] =
                std::array::from_fn(|m| nu[m] - (0..width(m)).map(|j| H[m][j] * (prior[j] - w[j])).sum::<f64>());
            let y = back3(&L, &forward3(&L, &rhs));
            let next = Reduced::from_fn(|i, _| prior[i] + (0..C).map(|m| U[m][i] * y[m]).sum::<f64>());
            let step = (0..W).map(|i| (next[i] - w[i]).abs() / sd[i]).fold(0.0, f64::max);
            w = next;
            iterations += 1;
            last = (H, U, L);
            if step < IEKF_TOLERANCE || step.is_nan() {
                break;
            }
        }
        // P from the last linearisation, K = U S⁻¹: Joseph
        // (I − KH) P (I − KH)ᵀ + K R Kᵀ = P − K Uᵀ − U Kᵀ + K S Kᵀ, or P − K Uᵀ.
        let (H, U, L) = last;
        let K: [[f64; C]; W] = std::array::from_fn(|i| back3(&L, &forward3(&L, &std::array::from_fn(|m| U[m][i]))));
        let S: [[f64; C]; C] =
            std::array::from_fn(|m| std::array::from_fn(|n| (0..W).map(|j| H[m][j] * U[n][j]).sum::<f64>()));
        let joseph = self.prior.form == CovarianceUpdate::Joseph;
        let mut Pn = P;
        for i in 0..W {
            for j in i..W {
                let ku: f64 = (0..C).map(|m| K[i][m] * U[m][j]).sum();
                let d = if joseph {
                    let uk: f64 = (0..C).map(|m| U[m][i] * K[j][m]).sum();
                    let ksk: f64 = (0..C)
                        .map(|m| {
                            K[i][m]
                                * (0..C)
                                    .map(|n| (S[m][n] + if m == n { r[INFORMATIVE[m]] } else { 0.0 }) * K[j][n])
                                    .sum::<f64>()
                        })
                        .sum();
                    ku + uk - ksk
                } else {
                    ku
                };
                Pn[(i, j)] = P[(i, j)] - d;
                Pn[(j, i)] = Pn[(i, j)];
            }
        }
        if !w.iter().chain(Pn.iter()).chain([&nis]).all(|v| v.is_finite()) {
            return Err(FilterError::NotFinite);
        }
        self.w = w;
        self.pw = Pn;
        Ok((nis, iterations))
    }

    /// The current estimate `x₀ + B (w − w₀)`.
    pub fn x(&self) -> State {
        self.prior.x + self.B * (self.w - self.w0)
    }

    /// The current standard deviations, without forming all of `P`.
    pub fn sd(&self) -> State {
        let D = self.pw0 - self.pw;
        State::from_fn(|i, _| {
            let b = self.B.row(i);
            let v = self.prior.P[(i, i)] - (b * D * b.transpose())[(0, 0)];
            v.max(0.0).sqrt()
        })
    }

    /// `P₀ − B (P_w₀ − P_w) Bᵀ` as computed, before it is symmetrised.
    pub fn raw_covariance(&self) -> Covariance {
        self.prior.P - congruence(&self.B, &(self.pw0 - self.pw))
    }

    /// The current estimate and covariance, P symmetrised.
    pub fn estimate(&self) -> Estimate {
        let P = self.raw_covariance();
        Estimate { x: self.x(), P: (P + P.transpose()) * 0.5, form: self.prior.form }
    }
}

/// The covariance a contact would leave without taking its data: `n`
/// samples linearised at the prior's estimate, each with variances `r`,
/// which is one update with `R / n` (exact for a fixed linearisation).
pub fn predicted_covariance(prior: &Estimate, r: &Wrench, n: usize, s: f64, g: &Geometry) -> Option<Covariance> {
    let (_, H) = measure_with_jacobian(&prior.x, s, g);
    let R = nalgebra::SMatrix::<f64, M, M>::from_diagonal(&(r / n.max(1) as f64));
    let S = congruence(&H, &prior.P) + R;
    let chol = S.cholesky()?;
    let HP = mul(&H, &prior.P);
    let P = prior.P - mul(&HP.transpose(), &chol.solve(&HP));
    Some((P + P.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::measurement::measure;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn prior() -> Estimate {
        let deg = std::f64::consts::PI / 180.0;
        Estimate {
            x: State::from([4.0, 36.0 * deg, 5.0 * deg, 3.0 * deg, 0.0, 0.0]),
            P: Covariance::from_diagonal(&State::from([1.0, 0.0305, 0.0305, 0.0305, 1e-4, 1e-4])),
            form: CovarianceUpdate::Joseph,
        }
    }

    #[test]
    fn sequential_update_equals_the_literal_equations() {
        let g = Geometry::default();
        let deg = std::f64::consts::PI / 180.0;
        let truth = State::from([5.0, 38.0 * deg, 7.0 * deg, 3.0 * deg, 0.0093, 0.0074]);
        let r = Wrench::from([0.04, 0.04, 0.04, 1e-4, 1e-4, 1e-4]);
        for form in [CovarianceUpdate::Joseph, CovarianceUpdate::Standard] {
            let mut batch = Estimate { form, ..prior() };
            let mut fast = ContactFilter::new(&batch).unwrap();
            for k in 0..200 {
                let wobble = ((k * 7919) % 13) as f64 / 13.0 - 0.5;
                let z = measure(&truth, 1.0, &g) + Wrench::from([0.1, 0.2, -0.2, 0.01, 0.0, -0.01]) * wobble;
                fast.update(&z, &r, 1.0, &g).unwrap();
                batch.update_literal(&z, &r, 1.0, &g).unwrap();
            }
            let fast_sd = fast.sd();
            let fast = fast.estimate();
            let dx = (fast.x - batch.x).norm() / batch.x.norm();
            let dp = (fast.P - batch.P).norm() / batch.P.norm();
            for i in 0..N {
                assert!((fast_sd[i] - fast.P[(i, i)].sqrt()).abs() <= 1e-12 * fast_sd[i]);
            }
            assert!(dx < 1e-9 && dp < 1e-9, "{form:?}: relative difference x {dx:e}, P {dp:e}");
        }
    }

    #[test]
    fn a_failed_update_leaves_the_filter_as_it_was() {
        let g = Geometry::default();
        let mut ekf = prior();
        let z = measure(&ekf.x, 1.0, &g);
        let mut filter = ContactFilter::new(&ekf).unwrap();
        let before = filter;
        let bad_r = Wrench::repeat(-1e3);
        assert!(matches!(
            filter.update(&z, &bad_r, 1.0, &g),
            Err(FilterError::NotPositiveDefinite { channel: Some(1), .. })
        ));
        assert_eq!(filter, before);
        ekf.P[(0, 0)] = -10.0;
        let before = ekf;
        assert_eq!(ContactFilter::new(&ekf), Err(FilterError::ReducedSingular));
        assert!(matches!(
            ekf.update_literal(&z, &Wrench::repeat(1e-4), 1.0, &g),
            Err(FilterError::NotPositiveDefinite { .. })
        ));
        assert_eq!(ekf, before);
    }
}
