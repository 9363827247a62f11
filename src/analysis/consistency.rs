//! Is the filter honest about its errors? Chi-square checks of the estimate
//! against the truth (NEES) and of the innovations against their predicted
//! covariance (NIS), with their two-sided 95% bounds.
//!
//! - NEES of a contact: `eᵀ P⁻¹ e` with `e = x̂ − x`, χ² with 6 degrees of
//!   freedom when the filter is consistent. Over N runs the mean is χ²(6N)/N.
//! - NIS of a sample: `νᵀ S⁻¹ ν` over the informative channels, χ²(3); the
//!   mean over n samples is χ²(3n)/n. It needs no truth, so it checks
//!   recorded data too.
#![allow(non_snake_case)]

use crate::model::state::{Covariance, State};
use serde::{Deserialize, Serialize};

/// The share of a consistent filter's values the bounds hold.
pub const CONFIDENCE: f64 = 0.95;

/// A value and the bounds a consistent filter keeps it within.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// The statistic itself (NEES or NIS, dimensionless).
    pub value: f64,
    /// The lower 95% χ² bound for it.
    pub low: f64,
    /// The upper 95% χ² bound for it.
    pub high: f64,
    /// Degrees of freedom of the χ² behind the bounds.
    pub dof: usize,
    /// Whether the value lies within the bounds (for the NEES: below `high`).
    pub within: bool,
}

impl Check {
    /// The mean of `count` values that are each χ² with `dof_each` degrees
    /// of freedom when the filter is consistent.
    pub fn mean_of(value: f64, dof_each: usize, count: usize) -> Self {
        let dof = dof_each.saturating_mul(count.max(1));
        let n = count.max(1) as f64;
        let (low, high) = bounds(dof);
        let (low, high) = (low / n, high / n);
        Check { value, low, high, dof, within: value >= low && value <= high }
    }
}

impl Check {
    /// One run's NEES, held to the upper end of its [`CONFIDENCE`] band only:
    /// a filter that claims too much shows as a large NEES, while a single
    /// small one is a lucky estimate, no evidence against the model (a batch
    /// of runs is held to both ends, with [`Check::mean_of`]).
    pub fn single(value: f64, dof: usize) -> Self {
        let (_, high) = bounds(dof);
        Check { value, low: 0.0, high, dof, within: value <= high }
    }
}

/// The two-sided [`CONFIDENCE`] bounds of χ²(dof), remembered: a run asks
/// for the same few degrees of freedom again and again, and each costs a
/// Newton iteration over the incomplete gamma function.
fn bounds(dof: usize) -> (f64, f64) {
    thread_local! {
        static KNOWN: std::cell::RefCell<Vec<(usize, f64, f64)>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    KNOWN.with(|known| {
        if let Some(&(_, low, high)) = known.borrow().iter().find(|k| k.0 == dof) {
            return (low, high);
        }
        let tail = (1.0 - CONFIDENCE) / 2.0;
        let (low, high) = (chi2_quantile(tail, dof), chi2_quantile(1.0 - tail, dof));
        let mut known = known.borrow_mut();
        if known.len() >= 64 {
            known.clear();
        }
        known.push((dof, low, high));
        (low, high)
    })
}

/// A run's verdict: the final estimate against the truth (when there is
/// one) and the innovations of all its samples.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RunConsistency {
    /// NEES of the last contact against the truth; `None` without a truth.
    pub nees: Option<Check>,
    /// NIS pooled over every sample of the run.
    pub nis: Check,
    /// Both within their bounds: nothing suggests the model is wrong.
    pub consistent: bool,
}

/// `eᵀ P⁻¹ e`, or `None` when P is not positive definite.
pub fn nees(estimate: &State, truth: &State, P: &Covariance) -> Option<f64> {
    let e = estimate - truth;
    let chol = P.cholesky()?;
    // A variance near the smallest double (a prior σ of 1e-154) can make the
    // solve overflow: no number, rather than an infinite or NaN one.
    Some(e.dot(&chol.solve(&e))).filter(|v| v.is_finite())
}

/// The regularised lower incomplete gamma function P(a, x).
fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let log_front = a * libm::log(x) - x - libm::lgamma(a);
    if x < a + 1.0 {
        // Series.
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        sum * libm::exp(log_front)
    } else {
        // Continued fraction for Q(a, x) (modified Lentz).
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let step = d * c;
            h *= step;
            if (step - 1.0).abs() < 1e-16 {
                break;
            }
        }
        1.0 - libm::exp(log_front) * h
    }
}

/// The χ² distribution function with `k` degrees of freedom.
pub fn chi2_cdf(x: f64, k: usize) -> f64 {
    gamma_p(k as f64 / 2.0, x / 2.0)
}

/// The density of χ² with `k` degrees of freedom.
fn chi2_pdf(x: f64, k: usize) -> f64 {
    let a = k as f64 / 2.0;
    libm::exp((a - 1.0) * libm::log(x) - x / 2.0 - a * std::f64::consts::LN_2 - libm::lgamma(a))
}

/// The `p`-quantile of χ² with `k` degrees of freedom: Newton's method from
/// the Wilson–Hilferty approximation, bisection where Newton would stray.
pub fn chi2_quantile(p: f64, k: usize) -> f64 {
    let k_f = k as f64;
    // Wilson–Hilferty, with the normal quantile from its rational approximation.
    let t = libm::sqrt(-2.0 * libm::log(if p < 0.5 { p } else { 1.0 - p }));
    let z0 = t
        - (2.515517 + 0.802853 * t + 0.010328 * t * t) / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
    let z = if p < 0.5 { -z0 } else { z0 };
    let c = 2.0 / (9.0 * k_f);
    let mut x = (k_f * (1.0 - c + z * libm::sqrt(c)).powi(3)).max(1e-8);
    let (mut low, mut high) = (0.0, k_f + 40.0 * libm::sqrt(2.0 * k_f) + 40.0);
    for _ in 0..100 {
        let f = chi2_cdf(x, k) - p;
        if f < 0.0 {
            low = x;
        } else {
            high = x;
        }
        let step = f / chi2_pdf(x, k);
        let mut next = x - step;
        if !(next > low && next < high && next.is_finite()) {
            next = 0.5 * (low + high);
        }
        if (next - x).abs() <= 1e-13 * x {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn quantiles_match_the_tables() {
        // 2.5% and 97.5% points, from scipy.stats.chi2.ppf.
        for (p, k, want) in [
            (0.025, 6, 1.2373442457912027),
            (0.975, 6, 14.44937533544792),
            (0.025, 3, 0.21579528262389785),
            (0.975, 3, 9.348403604496148),
            (0.975, 600, 669.7691522164112),
            (0.025, 600, 534.0185504659327),
            (0.975, 12000, 12305.526158142953),
            (0.025, 12000, 11698.262408215567),
        ] {
            let got = chi2_quantile(p, k);
            assert!((got - want).abs() < 1e-9 * want, "χ²({k}) {p}-quantile: {got}, tables say {want}");
        }
    }

    #[test]
    fn nees_of_a_one_sigma_error_is_one() {
        let P = Covariance::from_diagonal(&State::from([4.0, 1.0, 1.0, 1.0, 1.0, 1.0]));
        let truth = State::zeros();
        let estimate = State::from([2.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((nees(&estimate, &truth, &P).unwrap() - 1.0).abs() < 1e-12);
        let c = Check::mean_of(6.0, 6, 1);
        assert!(c.within && (c.low - 1.2373).abs() < 1e-3 && (c.high - 14.4494).abs() < 1e-3);
        // One run: only a NEES above the band (14.45) speaks against the model.
        let one = Check::single(0.9, 6);
        assert!(one.within && one.low == 0.0 && (one.high - 14.4494).abs() < 1e-3);
        assert!(!Check::single(15.0, 6).within);
    }
}
