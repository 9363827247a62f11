//! The four estimators a run can take each contact's samples through. The
//! moves, the map between contacts (eq. 9), R from the data and the
//! observability test are the same for all of them; only how the samples
//! move the estimate and P differs.
//!
//! | `filter` | estimator |
//! | -------- | --------- |
//! | `ekf`    | the paper's EKF, one linearisation per sample ([`ContactFilter::update`]) |
//! | `iekf`   | iterated EKF: Gauss–Newton re-linearisation per sample ([`ContactFilter::update_iterated`]) |
//! | `ukf`    | unscented KF with Van der Merwe's scaled sigma points ([`Ukf`]) |
//! | `batch`  | the MAP estimate over every sample of every contact so far ([`Batch`]) |
#![allow(non_snake_case)]

use crate::error::{Error, Kind, Result};
use crate::filter::batch::{Batch, BatchContact};
use crate::filter::ekf::ContactFilter;
use crate::filter::estimate::{check_prior, standard_deviations, variance_from_samples, Estimate, FilterError};
use crate::filter::ukf::{Ukf, UkfParams};
use crate::model::measurement::Geometry;
use crate::model::state::{State, Wrench};
use serde::{Deserialize, Serialize};

/// Which estimator a run uses.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FilterKind {
    /// The paper's Extended Kalman Filter.
    #[default]
    Ekf,
    /// Iterated EKF.
    Iekf,
    /// Unscented Kalman Filter.
    Ukf,
    /// Batch MAP estimate (Gauss–Newton with Levenberg–Marquardt damping).
    Batch,
}

impl FilterKind {
    /// Every filter, in the page's order.
    pub const ALL: [FilterKind; 4] = [FilterKind::Ekf, FilterKind::Iekf, FilterKind::Ukf, FilterKind::Batch];

    /// The filter's name in configs: "ekf", "iekf", "ukf" or "batch".
    pub fn name(self) -> &'static str {
        match self {
            FilterKind::Ekf => "ekf",
            FilterKind::Iekf => "iekf",
            FilterKind::Ukf => "ukf",
            FilterKind::Batch => "batch",
        }
    }

    /// What the app calls it.
    pub fn label(self) -> &'static str {
        match self {
            FilterKind::Ekf => "EKF",
            FilterKind::Iekf => "Iterated EKF",
            FilterKind::Ukf => "UKF",
            FilterKind::Batch => "Batch MAP",
        }
    }

    /// For tight spaces (the race's legend).
    pub fn short(self) -> &'static str {
        match self {
            FilterKind::Ekf => "EKF",
            FilterKind::Iekf => "IEKF",
            FilterKind::Ukf => "UKF",
            FilterKind::Batch => "Batch",
        }
    }

    /// The work of a run whose contacts take `samples` samples each, in
    /// EKF samples (one linearisation and one 3×3 update). The iterated EKF
    /// and the UKF cost about 5 a sample (the README's Monte Carlo table).
    /// The batch estimate solves again over every contact so far at each
    /// sample, about 10 for each of them: contact `c` costs `10 c` a sample,
    /// so its work grows with the square of the contacts (100 a sample over
    /// four contacts, as a flat 25 once assumed).
    pub fn work(self, samples: impl IntoIterator<Item = usize>) -> u64 {
        samples
            .into_iter()
            .enumerate()
            .map(|(c, n)| {
                let per_sample = match self {
                    FilterKind::Ekf => 1,
                    FilterKind::Iekf | FilterKind::Ukf => 5,
                    FilterKind::Batch => 10 * (c as u64 + 1),
                };
                per_sample.saturating_mul(n as u64)
            })
            .fold(0u64, u64::saturating_add)
    }

    /// How [`FilterKind::work`] counts, for an error message.
    pub const WORK_NOTE: &'static str = "a sample costs 1 with the EKF, 5 with the iterated EKF or the UKF, and \
         10 × the contacts so far with the batch estimate, which solves again over all of them";

    /// What the filter does, in one sentence.
    pub fn description(self) -> &'static str {
        match self {
            FilterKind::Ekf => "The paper's EKF: one linearisation per sample",
            FilterKind::Iekf => "Gauss–Newton re-linearisation at each sample until the step is below 1e-10 σ",
            FilterKind::Ukf => "Van der Merwe's scaled sigma points (α 1, β 2, κ 0), no linearisation",
            FilterKind::Batch => "The MAP estimate over every sample of every contact so far: the reference",
        }
    }
}

/// One contact's estimator, whichever the run uses.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per contact
pub enum Estimator {
    /// The paper's EKF, eqs. (1)–(5).
    Ekf(ContactFilter),
    /// The iterated EKF (Gauss–Newton re-linearisation per sample).
    Iekf(ContactFilter),
    /// The unscented filter.
    Ukf(Ukf),
    /// The batch MAP estimate over every sample so far.
    Batch(Batch),
}

impl Estimator {
    /// The estimator `kind` of a contact that starts from `prior`, with the
    /// UKF's scaling `ukf`. The batch estimate is given, by `batch` (called
    /// for it alone), the first contact's prior and the contacts it sees.
    pub fn start(
        kind: FilterKind,
        prior: &Estimate,
        ukf: UkfParams,
        g: &Geometry,
        batch: impl FnOnce() -> (Estimate, Vec<BatchContact>),
    ) -> Result<Estimator, FilterError> {
        Ok(match kind {
            FilterKind::Ekf => Estimator::Ekf(ContactFilter::new(prior)?),
            FilterKind::Iekf => Estimator::Iekf(ContactFilter::new(prior)?),
            FilterKind::Ukf => Estimator::Ukf(Ukf { x: prior.x, P: prior.P, params: ukf, form: prior.form }),
            FilterKind::Batch => {
                let (first, seen) = batch();
                Estimator::Batch(Batch::new(&first, seen, g)?)
            }
        })
    }

    /// Which of the four filters this is.
    pub fn kind(&self) -> FilterKind {
        match self {
            Estimator::Ekf(_) => FilterKind::Ekf,
            Estimator::Iekf(_) => FilterKind::Iekf,
            Estimator::Ukf(_) => FilterKind::Ukf,
            Estimator::Batch(_) => FilterKind::Batch,
        }
    }

    /// Filter one sample; returns its NIS over the informative channels.
    /// On error the estimator is left as it was.
    pub fn update(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<f64, FilterError> {
        match self {
            Estimator::Ekf(f) => f.update(z, r, s, g),
            Estimator::Iekf(f) => f.update_iterated(z, r, s, g).map(|(nis, _)| nis),
            Estimator::Ukf(f) => f.update(z, r, s, g),
            Estimator::Batch(f) => f.update(z, r, g),
        }
    }

    /// The current estimate, in SI units.
    pub fn x(&self) -> State {
        match self {
            Estimator::Ekf(f) | Estimator::Iekf(f) => f.x(),
            Estimator::Ukf(f) => f.x,
            Estimator::Batch(f) => f.estimate().x,
        }
    }

    /// The current standard deviations, √diag P, in SI units.
    pub fn sd(&self) -> State {
        match self {
            Estimator::Ekf(f) | Estimator::Iekf(f) => f.sd(),
            other => standard_deviations(&other.estimate().P),
        }
    }

    /// Estimate and covariance, P symmetrised.
    pub fn estimate(&self) -> Estimate {
        match self {
            Estimator::Ekf(f) | Estimator::Iekf(f) => f.estimate(),
            Estimator::Ukf(f) => Estimate { x: f.x, P: (f.P + f.P.transpose()) * 0.5, form: f.form },
            Estimator::Batch(f) => f.estimate(),
        }
    }
}

/// Filter all of one contact's samples from `prior` with the estimator
/// `kind`, with `R = diag(r)` or, when `r` is `None`, R from the samples
/// themselves. A prior that is positive semi-definite but singular in the
/// reduced state (θ known exactly, say) runs the EKF through the literal
/// equations instead.
pub fn filter_contact(
    prior: &Estimate,
    samples: &[Wrench],
    r: Option<Wrench>,
    s: f64,
    g: &Geometry,
    kind: FilterKind,
    ukf: UkfParams,
) -> Result<Estimate> {
    let r = match r {
        Some(r) => r,
        None => variance_from_samples(samples)?,
    };
    let at = |k: usize| move |e: FilterError| Error::from(e).context(&format!("sample {}", k + 1));
    // The batch estimate of one contact: every sample in, one solve.
    let batch = || {
        let mut seen = BatchContact::first(s, &r);
        samples.iter().for_each(|z| seen.add(z));
        (*prior, vec![seen])
    };
    let out = match Estimator::start(kind, prior, ukf, g, batch) {
        Ok(Estimator::Batch(b)) => b.estimate(),
        Ok(mut filter) => {
            for (k, z) in samples.iter().enumerate() {
                filter.update(z, &r, s, g).map_err(at(k))?;
            }
            filter.estimate()
        }
        Err(FilterError::ReducedSingular) if kind == FilterKind::Ekf => {
            let mut ekf = *prior;
            for (k, z) in samples.iter().enumerate() {
                ekf.update_literal(z, &r, s, g).map_err(at(k))?;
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
