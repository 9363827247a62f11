//! What a run's result amounts to. P alone says which states are
//! determined (eqs. 6–8), but it says so of a filter that has diverged as
//! readily as of one that has converged: P shrinks with every sample
//! whatever the readings are. So a run counts as identified only when P
//! determines every state, its estimate lies where a grasp and a contact
//! can and the readings agree with the model.

use crate::model::state::{State, DISPLAY_UNITS, N, SYMBOLS, TO_DISPLAY};
use serde::Serialize;

/// How a run ended.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// P determines every state, and nothing below argues against it.
    Identified,
    /// Some state is still undetermined.
    Undetermined,
    /// The readings disagree with the model by orders of magnitude (the
    /// mean NIS beyond [`INCONSISTENT_FACTOR`] times its expected value):
    /// wrong units, a sensor bias, or R far too small.
    Inconsistent,
    /// The estimate has left every physical range: nothing the filter says
    /// can be trusted. (A P that is no longer a covariance, scaled by its
    /// own diagonal, stops the run with an error before any verdict.)
    Diverged,
}

impl RunStatus {
    /// The status as the API writes it.
    pub fn name(self) -> &'static str {
        match self {
            RunStatus::Identified => "identified",
            RunStatus::Undetermined => "undetermined",
            RunStatus::Inconsistent => "inconsistent",
            RunStatus::Diverged => "diverged",
        }
    }
}

/// The status and a sentence on why.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// How the run ended.
    pub status: RunStatus,
    /// Why, in a sentence that starts with a capital and has no full stop.
    pub reason: String,
}

/// A mean NIS this many times its expected value (its degrees of freedom)
/// is inconsistent: two orders of magnitude, far past any band, and far
/// past what an unmodelled compliance or a small bias gives (the Experiment
/// preset's 3.05 against 3).
pub const INCONSISTENT_FACTOR: f64 = 100.0;

/// Where a state can physically lie: a contact force in (0, 1e6] N; the
/// angles within a half turn (past it an angle has wrapped round and says
/// nothing; a scripted Tilt may well take a true α to 88°, so a quarter
/// turn would be too tight for an honest estimate near it); grasp offsets
/// within 10 m (the longest peg the geometry takes). Beyond them the
/// estimate describes no grasp and no contact.
pub const PHYSICAL: [(f64, f64); N] =
    [(0.0, 1e6), (-180.0, 180.0), (-180.0, 180.0), (-180.0, 180.0), (-10.0, 10.0), (-10.0, 10.0)];

/// The verdict on an estimate `x` (SI units), whose states P determines or
/// not (`determined`), after samples whose mean NIS
/// is `nis_mean` with `dof` degrees of freedom each.
pub fn verdict(x: &State, determined: bool, nis_mean: f64, dof: usize) -> Verdict {
    let user = |i: usize| x[i] * if i == 0 || i >= 4 { 1.0 } else { TO_DISPLAY[i] };
    let unit = |i: usize| match i {
        0 => " N",
        1..=3 => DISPLAY_UNITS[i],
        _ => " m",
    };
    // A force of 0 pushes nothing; every other range is closed.
    let inside = |i: usize| {
        let (lo, hi) = PHYSICAL[i];
        (lo..=hi).contains(&user(i)) && (i > 0 || user(i) > lo)
    };
    if let Some(i) = (0..N).find(|&i| !inside(i)) {
        let (lo, hi) = PHYSICAL[i];
        return Verdict {
            status: RunStatus::Diverged,
            reason: format!(
                "The estimate has left every physical range: {} = {}{} lies outside {}…{}{}, so the filter has \
                 diverged (check the units, a sensor bias, R)",
                SYMBOLS[i],
                shown(user(i)),
                unit(i),
                shown(lo),
                shown(hi),
                unit(i)
            ),
        };
    }
    let expected = dof as f64;
    if nis_mean.is_nan() || nis_mean > INCONSISTENT_FACTOR * expected {
        return Verdict {
            status: RunStatus::Inconsistent,
            reason: format!(
                "The readings disagree with the model: the mean NIS is {} where {expected} is expected, more than \
                 {INCONSISTENT_FACTOR} times, so P's verdict cannot be trusted (check the units, a sensor bias, R)",
                shown(nis_mean)
            ),
        };
    }
    if determined {
        Verdict { status: RunStatus::Identified, reason: "P determines every state".to_string() }
    } else {
        Verdict { status: RunStatus::Undetermined, reason: "P leaves some state undetermined".to_string() }
    }
}

/// A number for a sentence: plain up to 10,000, else in powers of ten.
fn shown(v: f64) -> String {
    if v.abs() < 1e4 {
        let s = format!("{v:.1}");
        signed(s.strip_suffix(".0").map(str::to_string).unwrap_or(s))
    } else {
        signed(format!("{v:.2e}"))
    }
}

/// A leading minus as the typographic one.
fn signed(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) => format!("−{rest}"),
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn healthy() -> State {
        State::from_column_slice(&[5.0, 0.66, 0.12, 0.05, 0.009, 0.007])
    }

    #[test]
    fn a_sound_run_is_identified_or_undetermined() {
        let x = healthy();
        assert_eq!(verdict(&x, true, 3.0, 3).status, RunStatus::Identified);
        assert_eq!(verdict(&x, false, 3.0, 3).status, RunStatus::Undetermined);
        // A compliance or a small bias raises NIS a little: still trusted.
        assert_eq!(verdict(&x, true, 30.0, 3).status, RunStatus::Identified);
    }

    #[test]
    fn an_estimate_out_of_range_has_diverged() {
        let mut x = healthy();
        x[1] = 4256.6; // α 243,885°
        let v = verdict(&x, true, 3.0, 3);
        assert_eq!(v.status, RunStatus::Diverged);
        assert!(v.reason.contains("α = 2.44e5° lies outside −180…180°"), "{}", v.reason);
        let mut x = healthy();
        x[0] = -2.7;
        assert!(verdict(&x, true, 3.0, 3).reason.contains("F = −2.7 N lies outside 0…1.00e6 N"));
        let mut x = healthy();
        x[4] = 4040.0;
        assert!(verdict(&x, true, 3.0, 3).reason.contains("y = 4040 m lies outside −10…10 m"));
        let mut x = healthy();
        x[5] = f64::NAN;
        assert_eq!(verdict(&x, true, 3.0, 3).status, RunStatus::Diverged);
    }

    #[test]
    fn readings_far_from_the_model_are_inconsistent() {
        let x = healthy();
        let v = verdict(&x, true, 2100.0, 3);
        assert_eq!(v.status, RunStatus::Inconsistent);
        assert!(v.reason.contains("the mean NIS is 2100 where 3 is expected"), "{}", v.reason);
        assert_eq!(verdict(&x, true, f64::NAN, 3).status, RunStatus::Inconsistent);
    }
}
