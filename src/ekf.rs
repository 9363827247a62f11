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
//! [`Ekf::update_batch`] is that literal 6×6 form with a Cholesky solve of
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

use crate::error::{Error, Kind, Result};
use crate::filters::{Estimator, FilterKind, Seen, UkfParams};
use crate::model::{
    measure_reduced, measure_with_jacobian, reduce, reduction, Geometry, Jacobian, Reduced, INFORMATIVE, W,
};
use crate::state::{congruence, mul, Covariance, State, Wrench, CHANNELS, M, N};
use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};
use std::fmt;

/// How `P` is updated after each sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CovarianceUpdate {
    /// `(I − K H) P (I − K H)ᵀ + K R Kᵀ`: keeps `P` positive semi-definite
    /// under rounding.
    #[default]
    Joseph,
    /// `(I − K H) P`: the paper's eq. (5).
    Standard,
}

/// A sample the filter could not take; the filter is left as it was.
#[derive(Clone, Debug, PartialEq)]
pub enum EkfError {
    /// `S` (or one channel's innovation variance) is not positive definite.
    NotPositiveDefinite { channel: Option<usize>, value: f64 },
    /// The update produced a NaN or an infinity.
    NotFinite,
    /// The covariance of the reduced state `(F, θ, y, z)` is singular, so the
    /// fast form cannot start (the literal form may still run).
    ReducedSingular,
    /// A matrix one of the other filters factorises is not positive definite.
    NotFactorisable(&'static str),
    /// The batch estimate did not settle within this many steps.
    NotConverged(usize),
}

impl fmt::Display for EkfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EkfError::NotPositiveDefinite { channel: Some(c), value } => write!(
                f,
                "the innovation variance of channel {} is {value:e}, not positive: check R and P",
                CHANNELS[*c]
            ),
            EkfError::NotPositiveDefinite { channel: None, .. } => {
                write!(f, "S = H P Hᵀ + R is not positive definite: its Cholesky factorisation failed")
            }
            EkfError::NotFinite => write!(f, "the update produced a NaN or an infinite value"),
            EkfError::NotConverged(n) => write!(
                f,
                "the batch estimate did not converge in {n} Gauss–Newton steps: the readings are too far from the model"
            ),
            EkfError::NotFactorisable(what) => {
                write!(f, "{what} is not positive definite: its Cholesky factorisation failed")
            }
            EkfError::ReducedSingular => {
                write!(f, "the covariance of (F, θ = α + β + γ, y, z) is singular: its Cholesky factorisation failed")
            }
        }
    }
}

impl std::error::Error for EkfError {}

impl From<EkfError> for Error {
    fn from(e: EkfError) -> Self {
        Error::new(Kind::Numerical, "", e.to_string())
    }
}

/// Estimate and covariance, with the covariance update form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ekf {
    pub x: State,
    pub P: Covariance,
    pub form: CovarianceUpdate,
}

/// One sample through the literal 6×6 equations (1)–(5), every quantity kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// `h(x̂⁻)`, the wrench the prior predicts.
    pub h: Wrench,
    pub H: Jacobian,
    pub R: SMatrix<f64, M, M>,
    /// `S = H P⁻ Hᵀ + R`.
    pub S: SMatrix<f64, M, M>,
    /// `K = P⁻ Hᵀ S⁻¹`.
    pub K: SMatrix<f64, N, M>,
    /// `ν = z − h(x̂⁻)`.
    pub innovation: Wrench,
    pub x: State,
    pub P: Covariance,
    /// `νᵀ S⁻¹ ν`.
    pub nis: f64,
}

impl Ekf {
    /// The same sample through the literal 6×6 equations with a Cholesky
    /// solve of `S`: the reference the fast form is checked against, and
    /// what the page shows of one sample.
    pub fn literal_step(&self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<Step, EkfError> {
        let (h, H) = measure_with_jacobian(&self.x, s, g);
        let R = SMatrix::<f64, M, M>::from_diagonal(r);
        let S = congruence(&H, &self.P) + R;
        let chol = S.cholesky().ok_or(EkfError::NotPositiveDefinite { channel: None, value: f64::NAN })?;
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
            return Err(EkfError::NotFinite);
        }
        Ok(Step { h, H, R, S, K, innovation, x, P, nis })
    }

    /// Take one sample through the literal equations.
    pub fn update_batch(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<(), EkfError> {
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

/// The lower Cholesky factor of a 3×3 `S` (its lower triangle read).
pub(crate) fn cholesky3(S: &[[f64; 3]; 3]) -> Result<[[f64; 3]; 3], EkfError> {
    let mut L = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let v = S[i][j] - (0..j).map(|k| L[i][k] * L[j][k]).sum::<f64>();
            if i == j {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(EkfError::NotPositiveDefinite { channel: Some(INFORMATIVE[i]), value: v });
                }
                L[i][i] = v.sqrt();
            } else {
                L[i][j] = v / L[j][j];
            }
        }
    }
    Ok(L)
}

/// `L⁻¹ b`.
pub(crate) fn forward3(L: &[[f64; 3]; 3], b: &[f64; 3]) -> [f64; 3] {
    let mut y = [0.0; 3];
    for i in 0..3 {
        y[i] = (b[i] - (0..i).map(|k| L[i][k] * y[k]).sum::<f64>()) / L[i][i];
    }
    y
}

/// `L⁻ᵀ y`.
pub(crate) fn back3(L: &[[f64; 3]; 3], y: &[f64; 3]) -> [f64; 3] {
    let mut x = [0.0; 3];
    for i in (0..3).rev() {
        x[i] = (y[i] - (i + 1..3).map(|k| L[k][i] * x[k]).sum::<f64>()) / L[i][i];
    }
    x
}

/// `P_w`, the covariance of the reduced state.
type ReducedCovariance = SMatrix<f64, W, W>;

/// The filter over one contact's samples, on the reduced state `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactFilter {
    prior: Ekf,
    /// `B = P₀ Aᵀ P_w₀⁻¹`.
    B: SMatrix<f64, N, W>,
    w0: Reduced,
    pw0: ReducedCovariance,
    w: Reduced,
    pw: ReducedCovariance,
}

impl ContactFilter {
    /// Start a contact from the estimate and covariance carried into it.
    pub fn new(prior: &Ekf) -> Result<Self, EkfError> {
        let A = reduction();
        let G0 = mul(&prior.P, &A.transpose());
        let pw0 = mul(&A, &G0);
        let pw0 = (pw0 + pw0.transpose()) * 0.5;
        let chol = pw0.cholesky().ok_or(EkfError::ReducedSingular)?;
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
    pub fn update(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<f64, EkfError> {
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
                return Err(EkfError::NotPositiveDefinite { channel: Some(INFORMATIVE[k]), value: s_k });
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
            return Err(EkfError::NotFinite);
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
    pub fn update_iterated(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<(f64, usize), EkfError> {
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
            return Err(EkfError::NotFinite);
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
    pub fn ekf(&self) -> Ekf {
        let P = self.raw_covariance();
        Ekf { x: self.x(), P: (P + P.transpose()) * 0.5, form: self.prior.form }
    }
}

/// Filter all of one contact's samples from `prior` with the estimator
/// `kind`, with `R = diag(r)` or, when `r` is `None`, R from the samples
/// themselves. A prior that is positive semi-definite but singular in the
/// reduced state (θ known exactly, say) runs the EKF through the literal
/// equations instead.
pub fn filter_contact(
    prior: &Ekf,
    samples: &[Wrench],
    r: Option<Wrench>,
    s: f64,
    g: &Geometry,
    kind: FilterKind,
    ukf: UkfParams,
) -> Result<Ekf> {
    let r = match r {
        Some(r) => r,
        None => variance_from_samples(samples)?,
    };
    let at = |k: usize| move |e: EkfError| Error::from(e).context(&format!("sample {}", k + 1));
    // The batch estimate of one contact: every sample in, one solve.
    let batch = || {
        let mut seen = Seen::first(s, &r);
        samples.iter().for_each(|z| seen.add(z));
        (*prior, vec![seen])
    };
    let out = match Estimator::start(kind, prior, ukf, g, batch) {
        Ok(Estimator::Batch(b)) => b.ekf(),
        Ok(mut filter) => {
            for (k, z) in samples.iter().enumerate() {
                filter.update(z, &r, s, g).map_err(at(k))?;
            }
            filter.ekf()
        }
        Err(EkfError::ReducedSingular) if kind == FilterKind::Ekf => {
            let mut ekf = *prior;
            for (k, z) in samples.iter().enumerate() {
                ekf.update_batch(z, &r, s, g).map_err(at(k))?;
            }
            ekf
        }
        Err(e) => return Err(Error::from(e).context("prior")),
    };
    // Rounding can leave a P that is no longer a covariance: refuse it rather than hand it back.
    check_prior(&out.P).map_err(|e| {
        Error::new(
            Kind::Numerical,
            "",
            format!("the filtered P is no longer a covariance ({e}): the readings are too far from the model"),
        )
    })?;
    Ok(out)
}

/// A covariance a caller hands in (`filterContact`'s prior): symmetric,
/// with no negative variance, and positive semi-definite once scaled by
/// its own standard deviations (a zero variance, a state known exactly, is
/// allowed; the literal form then runs).
pub fn check_prior(P: &Covariance) -> Result<()> {
    let sd = State::from_fn(|i, _| if P[(i, i)] > 0.0 { P[(i, i)].sqrt() } else { 1.0 });
    if let Some(i) = (0..N).find(|&i| P[(i, i)] < 0.0) {
        return Err(Error::range(Kind::Numerical, format!("P[{i}][{i}]"), "be a variance ≥ 0", P[(i, i)]));
    }
    for i in 0..N {
        for j in i + 1..N {
            if (P[(i, j)] - P[(j, i)]).abs() > 1e-9 * sd[i] * sd[j] {
                return Err(Error::new(
                    Kind::Numerical,
                    "P",
                    format!("must be symmetric: P[{i}][{j}] = {:e} but P[{j}][{i}] = {:e}", P[(i, j)], P[(j, i)]),
                ));
            }
        }
    }
    crate::eigen::positive_semi_definite(P, &sd, 1e-9).map_err(|smallest| {
        Error::new(
            Kind::Numerical,
            "P",
            format!("must be positive semi-definite: its smallest eigenvalue, scaled, is {smallest:.3e}"),
        )
    })
}

/// The covariance a contact would leave without taking its data: `n`
/// samples linearised at the prior's estimate, each with variances `r`,
/// which is one update with `R / n` (exact for a fixed linearisation).
pub fn predicted_covariance(prior: &Ekf, r: &Wrench, n: usize, s: f64, g: &Geometry) -> Option<Covariance> {
    let (_, H) = measure_with_jacobian(&prior.x, s, g);
    let R = nalgebra::SMatrix::<f64, M, M>::from_diagonal(&(r / n.max(1) as f64));
    let S = congruence(&H, &prior.P) + R;
    let chol = S.cholesky()?;
    let HP = mul(&H, &prior.P);
    let P = prior.P - mul(&HP.transpose(), &chol.solve(&HP));
    Some((P + P.transpose()) * 0.5)
}

/// The smallest variance R takes from data, so that a channel that happens
/// to be constant cannot make `S` singular.
pub const R_FLOOR: f64 = 1e-12;

/// `R` from a contact's own samples (paper §4, "having gathered the force
/// data, work out R"): the per-channel sample variance, floored at
/// [`R_FLOOR`]. Needs at least two samples, and readings whose variance is
/// finite.
pub fn variance_from_samples(samples: &[Wrench]) -> Result<Wrench> {
    if samples.len() < 2 {
        return Err(Error::new(
            Kind::Range,
            "",
            format!(
                "{} sample(s): working out R from the data needs at least 2 (or give measurement_sigma)",
                samples.len()
            ),
        ));
    }
    let n = samples.len() as f64;
    let mean = samples.iter().fold(Wrench::zeros(), |acc, z| acc + z) / n;
    let mut var = Wrench::zeros();
    for z in samples {
        let d = z - mean;
        var += d.component_mul(&d);
    }
    var /= n - 1.0;
    if let Some(c) = (0..M).find(|&c| !var[c].is_finite()) {
        return Err(Error::new(
            Kind::Numerical,
            "",
            format!("the variance of the {} readings is not finite: the values are too large", CHANNELS[c]),
        ));
    }
    Ok(var.map(|v| v.max(R_FLOOR)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::measure;

    fn prior() -> Ekf {
        let deg = std::f64::consts::PI / 180.0;
        Ekf {
            x: State::from([4.0, 36.0 * deg, 5.0 * deg, 3.0 * deg, 0.0, 0.0]),
            P: Covariance::from_diagonal(&State::from([1.0, 0.0305, 0.0305, 0.0305, 1e-4, 1e-4])),
            form: CovarianceUpdate::Joseph,
        }
    }

    #[test]
    fn sequential_update_equals_the_batch_equations() {
        let g = Geometry::default();
        let deg = std::f64::consts::PI / 180.0;
        let truth = State::from([5.0, 38.0 * deg, 7.0 * deg, 3.0 * deg, 0.0093, 0.0074]);
        let r = Wrench::from([0.04, 0.04, 0.04, 1e-4, 1e-4, 1e-4]);
        for form in [CovarianceUpdate::Joseph, CovarianceUpdate::Standard] {
            let mut batch = Ekf { form, ..prior() };
            let mut fast = ContactFilter::new(&batch).unwrap();
            for k in 0..200 {
                let wobble = ((k * 7919) % 13) as f64 / 13.0 - 0.5;
                let z = measure(&truth, 1.0, &g) + Wrench::from([0.1, 0.2, -0.2, 0.01, 0.0, -0.01]) * wobble;
                fast.update(&z, &r, 1.0, &g).unwrap();
                batch.update_batch(&z, &r, 1.0, &g).unwrap();
            }
            let fast_sd = fast.sd();
            let fast = fast.ekf();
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
            Err(EkfError::NotPositiveDefinite { channel: Some(1), .. })
        ));
        assert_eq!(filter, before);
        ekf.P[(0, 0)] = -10.0;
        let before = ekf;
        assert_eq!(ContactFilter::new(&ekf), Err(EkfError::ReducedSingular));
        assert!(matches!(
            ekf.update_batch(&z, &Wrench::repeat(1e-4), 1.0, &g),
            Err(EkfError::NotPositiveDefinite { .. })
        ));
        assert_eq!(ekf, before);
    }

    #[test]
    fn variance_from_samples_is_the_sample_variance_floored() {
        let samples = [Wrench::from([1.0, 2.0, 0.0, 0.0, 0.0, 0.0]), Wrench::from([3.0, 2.0, 0.0, 0.0, 0.0, 0.0])];
        let v = variance_from_samples(&samples).unwrap();
        assert_eq!(v[0], 2.0);
        assert_eq!(v[1], R_FLOOR);
        assert!(variance_from_samples(&samples[..1]).is_err());
        let huge = [Wrench::repeat(1e308), Wrench::repeat(-1e308)];
        assert!(variance_from_samples(&huge).unwrap_err().to_string().contains("not finite"));
    }
}
