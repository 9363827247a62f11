//! One sample of a run as the paper's literal equations (1)–(5) write it:
//! the prior x̂⁻ and P⁻, the measured wrench z and the predicted h(x̂⁻), the
//! innovation ν, the Jacobian H, R, S = H P⁻ Hᵀ + R, the gain K = P⁻ Hᵀ S⁻¹,
//! x̂⁺ and P⁺, and the sample's NIS, in SI units and the state order
//! F, α, β, γ, y, z. The running filter uses a reduced form (see
//! [`crate::filter::ekf`]); these are the literal 6×6 quantities it equals.
#![allow(non_snake_case)]

use crate::error::{Error, Kind, Result};
use crate::filter::ekf::Step;
use crate::filter::estimate::CovarianceUpdate;
use crate::model::measurement::INFORMATIVE;
use crate::model::state::{M, N};
use crate::run::config::ScenarioConfig;
use crate::run::session::Session;
use nalgebra::{SMatrix, SVector};
use serde::Serialize;

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// One sample through the literal eqs. (1)–(5), in SI units (N, rad, m; N·m for moments), states F, α, β, γ, y, z and channels Fx … Mz.
pub struct SampleExplanation {
    /// 1-based.
    pub contact: usize,
    /// 1-based, within the contact.
    pub sample: usize,
    /// −1 after an odd number of Turns (the sensor frame mirrored).
    pub turn_sign: f64,
    /// x̂⁻, the estimate before the sample.
    pub x_prior: [f64; N],
    /// P⁻, its covariance.
    pub P_prior: [[f64; N]; N],
    /// z, the measured wrench (N, N·m).
    pub z: [f64; M],
    /// h(x̂⁻), the wrench the prior predicts (N, N·m).
    pub h: [f64; M],
    /// H, the Jacobian of h at x̂⁻, row by row.
    pub H: [[f64; N]; M],
    /// R, the measurement noise covariance (N², N²·m²).
    pub R: [[f64; M]; M],
    /// S = H P⁻ Hᵀ + R.
    pub S: [[f64; M]; M],
    /// K = P⁻ Hᵀ S⁻¹, the gain.
    pub K: [[f64; M]; N],
    /// ν = z − h(x̂⁻), the innovation (N, N·m).
    pub innovation: [f64; M],
    /// x̂⁺, the estimate after the sample.
    pub x_post: [f64; N],
    /// P⁺, its covariance.
    pub P_post: [[f64; N]; N],
    /// The sample's NIS over all six channels, νᵀ S⁻¹ ν (dimensionless):
    /// χ²(6), mean 6, when the filter is consistent.
    pub nis: f64,
    /// Its part on the informative channels Fy, Fz, Mx, the NIS the run's
    /// consistency check averages: χ²(3), mean 3. The other three have zero
    /// rows of H, so S is R there and they add their noise only, χ²(3).
    pub nis_informative: f64,
    /// The covariance update this sample went through, written out.
    pub update: &'static str,
}

/// `νᵀ S⁻¹ ν` over the [`INFORMATIVE`] channels alone, from the sample's
/// `nis` over all six: S is R on the others (their rows of H are zero), so
/// they add `ν² / R` each.
fn informative_nis(nis: f64, innovation: &SVector<f64, M>, R: &SMatrix<f64, M, M>) -> f64 {
    nis - (0..M).filter(|c| !INFORMATIVE.contains(c)).map(|c| innovation[c] * innovation[c] / R[(c, c)]).sum::<f64>()
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> [[f64; C]; R] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

fn items<const R: usize>(v: &SVector<f64, R>) -> [f64; R] {
    std::array::from_fn(|i| v[i])
}

impl Session {
    /// The next sample of the contact being filtered, through the literal
    /// equations; `None` when no contact is being filtered.
    pub fn explain_next(&self) -> Option<Result<SampleExplanation>> {
        let active = self.active()?;
        let prior = self.filter();
        let z = active.samples[active.next];
        let context = |e: crate::filter::estimate::FilterError| {
            Error::from(e).context(&format!("contact {}, sample {}", active.index, active.next + 1))
        };
        Some(prior.literal_step(&z, &active.r, self.turn_sign(), self.geometry()).map_err(context).map(
            |Step { h, H, R, S, K, innovation, x, P, nis }| SampleExplanation {
                contact: active.index,
                sample: active.next + 1,
                turn_sign: self.turn_sign(),
                x_prior: items(&prior.x),
                P_prior: rows(&prior.P),
                z: items(&z),
                h: items(&h),
                H: rows(&H),
                R: rows(&R),
                S: rows(&S),
                K: rows(&K),
                innovation: items(&innovation),
                x_post: items(&x),
                P_post: rows(&P),
                nis,
                nis_informative: informative_nis(nis, &innovation, &R),
                update: match prior.form {
                    CovarianceUpdate::Standard => "P⁺ = (I − K H) P⁻ (the paper’s eq. 5)",
                    CovarianceUpdate::Joseph => "P⁺ = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ (Joseph form)",
                },
            },
        ))
    }
}

/// Sample `sample` of contact `contact` (both 1-based) of the run `config`
/// describes, its moves chosen as `runScenario` would choose them.
pub fn explain_sample(config: &ScenarioConfig, contact: usize, sample: usize) -> Result<SampleExplanation> {
    if contact == 0 {
        return Err(Error::range(Kind::Range, "contact", "be a whole number from 1", contact));
    }
    let mut session = Session::new(config.resolve()?)?;
    loop {
        let Some(active) = session.active() else {
            return Err(Error::range(
                Kind::Range,
                "contact",
                format!("be at most {}, the contacts this run makes", session.contacts().len()),
                contact,
            ));
        };
        if active.index == contact {
            let samples = active.samples.len();
            if !(1..=samples).contains(&sample) {
                return Err(Error::range(Kind::Range, "sample", format!("lie in 1..={samples}"), sample));
            }
            session.step(sample - 1)?;
            let ended = || Err(Error::new(Kind::State, "contact", format!("contact {contact} ended early")));
            return session.explain_next().unwrap_or_else(ended);
        }
        session.step(usize::MAX)?;
        session.advance()?;
    }
}
