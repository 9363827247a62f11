//! What every estimator shares: the estimate it carries between samples and
//! contacts (`x`, `P` and the covariance update form), the error a sample
//! it cannot take gives, the checks of a covariance handed in, and R worked
//! out from a contact's own samples.
#![allow(non_snake_case)]

use crate::error::{Error, Kind, Result};
use crate::model::state::{Covariance, State, Wrench, CHANNELS, M, N};
use serde::{Deserialize, Serialize};
use std::fmt;

/// How `P` is updated after each sample.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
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
pub enum FilterError {
    /// `S` (or one channel's innovation variance) is not positive definite.
    NotPositiveDefinite {
        /// The channel (0-based, Fx … Mz) whose variance failed; `None` for S as a whole.
        channel: Option<usize>,
        /// The offending variance or pivot.
        value: f64,
    },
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

impl fmt::Display for FilterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FilterError::NotPositiveDefinite { channel: Some(c), value } => write!(
                f,
                "the innovation variance of channel {} is {value:e}, not positive: check R and P",
                CHANNELS[*c]
            ),
            FilterError::NotPositiveDefinite { channel: None, .. } => {
                write!(f, "S = H P Hᵀ + R is not positive definite: its Cholesky factorisation failed")
            }
            FilterError::NotFinite => write!(f, "the update produced a NaN or an infinite value"),
            FilterError::NotConverged(n) => write!(
                f,
                "the batch estimate did not converge in {n} Gauss–Newton steps: the readings are too far from the model"
            ),
            FilterError::NotFactorisable(what) => {
                write!(f, "{what} is not positive definite: its Cholesky factorisation failed")
            }
            FilterError::ReducedSingular => {
                write!(f, "the covariance of (F, θ = α + β + γ, y, z) is singular: its Cholesky factorisation failed")
            }
        }
    }
}

impl std::error::Error for FilterError {}

impl From<FilterError> for Error {
    fn from(e: FilterError) -> Self {
        Error::new(Kind::Numerical, "", e.to_string())
    }
}

/// Estimate and covariance, with the covariance update form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The estimate x̂, in SI units (N, rad, m).
    pub x: State,
    /// Its error covariance P, in SI units.
    pub P: Covariance,
    /// How P is updated: Joseph form or the paper's eq. (5).
    pub form: CovarianceUpdate,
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
    crate::model::eigen::positive_semi_definite(P, &sd, 1e-9).map_err(|smallest| {
        Error::new(
            Kind::Numerical,
            "P",
            format!("must be positive semi-definite: its smallest eigenvalue, scaled, is {smallest:.3e}"),
        )
    })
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

/// The standard deviations `σᵢ = √Pᵢᵢ` of a covariance.
pub fn standard_deviations(P: &Covariance) -> State {
    State::from_fn(|i, _| P[(i, i)].max(0.0).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
