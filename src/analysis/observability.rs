//! What a contact's error covariance says (paper eqs. 6–8), and which moves
//! could teach the filter more.
//!
//! State `i` is *determined* when its standard deviation is at or below its
//! tolerance (physical units: a variance printed to four decimals in SI units
//! cannot show millimetres).
//!
//! The *dependencies* come from the eigen-directions of the correlation
//! matrix `C` of the undetermined states. A direction whose eigenvalue is at
//! most [`PINNED_EIGENVALUE`] is a combination the data pinned down (its
//! variance fell to half what the states' own variances allow, or less).
//! States `i, j` depend on each other when they share the pinned
//! combinations: `|Πᵢⱼ| ≥ `[`SHARED`], with `Π` the projector onto those
//! directions. For two states this is the paper's `|ρ| ≥ ½`. After one
//! contact the angle block is σ²(I − 𝟙𝟙ᵀ/3) (eq. 15): `C` has the eigenvalue
//! 0 along (1, 1, 1) and `Π` has ⅓ off the diagonal, far from either bound,
//! while each pair's ρ sits on −½ itself (−0.49994 with finite data).

#![allow(non_snake_case)]

use crate::model::eigen::symmetric_eigen;
use crate::model::moves::Move;
use crate::model::state::{Covariance, State, ALPHA, BETA, GAMMA, N, SYMBOLS, Y, Z};

/// Largest eigenvalue of the correlation matrix of the undetermined states
/// whose direction counts as pinned down by the data.
pub const PINNED_EIGENVALUE: f64 = 0.5;
/// Smallest `|Πᵢⱼ|` of two states that share the pinned directions: ½ for a
/// pair, ⅓ for three angles of which only the sum is known.
pub const SHARED: f64 = 0.2;
/// The band the random strategy keeps the estimated contact angle in when it
/// picks the sign of a tilt, in degrees.
pub const ALPHA_BAND_DEG: (f64, f64) = (5.0, 85.0);

/// Where one state stands after a P.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Standing {
    /// Its standard deviation is at or below its tolerance.
    Determined,
    /// Undetermined and linked to another undetermined state.
    Dependent,
    /// Undetermined and linked to no other state.
    Undetermined,
}

/// Two undetermined states whose errors are correlated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dependency {
    /// The first state's index in the state order F, α, β, γ, y, z.
    pub a: usize,
    /// The second state's index, after `a`.
    pub b: usize,
    /// Their correlation coefficient, in [−1, 1].
    pub rho: f64,
}

/// The reading of one P matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Classification {
    /// Per state (state order), whether its σ is within its tolerance.
    pub determined: [bool; N],
    /// The pairs of undetermined states linked by a combination the data fixed.
    pub dependencies: Vec<Dependency>,
}

impl Classification {
    /// Classify `P` against tolerances given as standard deviations in SI units.
    #[inline(never)] // one copy for its several callers: the .wasm budget
    pub fn of(P: &Covariance, tolerance: &State) -> Self {
        let sd = State::from_fn(|i, _| P[(i, i)].max(0.0).sqrt());
        // A variance that rounding took to zero or below is no information.
        let determined: [bool; N] = std::array::from_fn(|i| P[(i, i)] > 0.0 && sd[i] <= tolerance[i]);
        // The correlation matrix, the determined states decoupled (their
        // eigenvalue 1 is never pinned).
        let open = |i: usize| !determined[i];
        let C = Covariance::from_fn(|i, j| match (i == j, open(i) && open(j)) {
            (true, _) => 1.0,
            (false, true) => P[(i, j)] / (sd[i] * sd[j]),
            (false, false) => 0.0,
        });
        let (values, vectors) = symmetric_eigen(&C);
        // Πₐᵦ = Σ over the pinned directions v of vₐ vᵦ.
        let shared = |a: usize, b: usize| -> f64 {
            (0..N).filter(|&k| values[k] <= PINNED_EIGENVALUE).map(|k| vectors[(a, k)] * vectors[(b, k)]).sum()
        };
        let mut dependencies = Vec::new();
        for a in (0..N).filter(|&a| open(a)) {
            for b in (a + 1..N).filter(|&b| open(b)) {
                if shared(a, b).abs() >= SHARED {
                    dependencies.push(Dependency { a, b, rho: C[(a, b)] });
                }
            }
        }
        Classification { determined, dependencies }
    }

    /// Every state determined.
    pub fn identified(&self) -> bool {
        self.determined.iter().all(|&d| d)
    }

    /// The dependency between `a` and `b`, if they form one.
    pub fn linked(&self, a: usize, b: usize) -> Option<&Dependency> {
        self.dependencies.iter().find(|d| (d.a, d.b) == (a.min(b), a.max(b)))
    }

    /// What P says, in plain words: the determined states, then the
    /// combinations the dependencies pin down ("only the sum α + β + γ", a
    /// sum where ρ < 0 and a difference where ρ > 0, "one combination of y
    /// and z"); "nothing yet" when there is neither.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        let known: Vec<&str> = (0..N).filter(|&i| self.determined[i]).map(|i| SYMBOLS[i]).collect();
        if !known.is_empty() {
            parts.push(known.join(", "));
        }
        let angles: Vec<usize> = [ALPHA, BETA, GAMMA].into_iter().filter(|&i| !self.determined[i]).collect();
        match *angles.as_slice() {
            [a, b, c] if self.linked(a, b).is_some() && self.linked(a, c).is_some() && self.linked(b, c).is_some() => {
                parts.push("only the sum α + β + γ".to_string())
            }
            [a, b] => {
                if let Some(d) = self.linked(a, b) {
                    let sign = if d.rho < 0.0 { '+' } else { '−' };
                    parts.push(format!("only {} {sign} {}", SYMBOLS[a], SYMBOLS[b]));
                }
            }
            _ => {}
        }
        if !self.determined[Y] && !self.determined[Z] && self.linked(Y, Z).is_some() {
            parts.push("one combination of y and z (the moment arm)".to_string());
        }
        if parts.is_empty() {
            "nothing yet".to_string()
        } else {
            parts.join("; ")
        }
    }

    /// Each state's standing, as the states panel shows it: "determined",
    /// "linked to β, γ", or "open".
    pub fn standing(&self, i: usize) -> (Standing, String) {
        if self.determined[i] {
            return (Standing::Determined, "determined".to_string());
        }
        let others: Vec<&str> = self
            .dependencies
            .iter()
            .filter_map(|d| match (d.a == i, d.b == i) {
                (true, _) => Some(SYMBOLS[d.b]),
                (_, true) => Some(SYMBOLS[d.a]),
                _ => None,
            })
            .collect();
        if others.is_empty() {
            (Standing::Undetermined, "open".to_string())
        } else {
            (Standing::Dependent, format!("linked to {}", others.join(", ")))
        }
    }

    /// The moves that excite an undetermined state, in state order: Tilt for
    /// α, Turn for β, Reverse for γ; Tilt alone when only F, y or z remain.
    /// The tilt's sign keeps the estimated α inside [`ALPHA_BAND_DEG`].
    pub fn candidates(&self, alpha_estimate_deg: f64, tilt_deg: f64) -> Vec<Move> {
        let tilt = tilt_sign(alpha_estimate_deg, tilt_deg).map(|delta_deg| Move::Tilt { delta_deg });
        let mut out = Vec::new();
        if !self.determined[ALPHA] {
            out.extend(tilt);
        }
        if !self.determined[BETA] {
            out.push(Move::Turn);
        }
        if !self.determined[GAMMA] {
            out.push(Move::Reverse);
        }
        if out.is_empty() && !self.identified() {
            out.extend(tilt);
        }
        out
    }
}

/// The signed tilt of magnitude Δ that keeps the estimated α within the
/// band, nearest its middle (so an estimate that is still uncertain is least
/// likely to tilt the true α out of (0°, 90°)); `+Δ` on a tie. `None` when
/// neither sign keeps it in.
pub fn tilt_sign(alpha_estimate_deg: f64, magnitude_deg: f64) -> Option<f64> {
    let (low, high) = ALPHA_BAND_DEG;
    let middle = 0.5 * (low + high);
    let m = magnitude_deg.abs();
    [m, -m]
        .into_iter()
        .filter(|d| (low..=high).contains(&(alpha_estimate_deg + d)))
        .min_by(|a, b| (alpha_estimate_deg + a - middle).abs().total_cmp(&(alpha_estimate_deg + b - middle).abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::state::F;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn reads_determined_states_and_dependencies() {
        let tol = State::from([0.05, 0.0087, 0.0087, 0.0087, 0.0005, 0.0005]);
        let s2 = 0.0305;
        let mut P = Covariance::zeros();
        P[(F, F)] = 1e-4;
        for i in [ALPHA, BETA, GAMMA] {
            for j in [ALPHA, BETA, GAMMA] {
                P[(i, j)] = if i == j { s2 * 2.0 / 3.0 } else { -s2 / 3.0 };
            }
        }
        P[(Y, Y)] = 1e-8;
        P[(Z, Z)] = 1e-8;
        let c = Classification::of(&P, &tol);
        assert_eq!(c.determined, [true, false, false, false, true, true]);
        assert_eq!(c.dependencies.len(), 3);
        assert!(c.dependencies.iter().all(|d| (d.rho + 0.5).abs() < 1e-12));
        // Finite data leave ρ a hair short of −½ (the paper's first contact:
        // −0.49994), and a prior that is not quite equal moves it further;
        // the three angles are linked all the same.
        for shrink in [0.99989, 0.9, 0.6] {
            let mut Q = P;
            for i in [ALPHA, BETA, GAMMA] {
                for j in [ALPHA, BETA, GAMMA] {
                    if i != j {
                        Q[(i, j)] *= shrink;
                    }
                }
            }
            let c = Classification::of(&Q, &tol);
            assert_eq!(c.dependencies.len(), 3, "ρ = {}", -0.5 * shrink);
        }
        let moves = c.candidates(37.0, 26.0);
        assert_eq!(moves, vec![Move::Tilt { delta_deg: 26.0 }, Move::Turn, Move::Reverse]);
    }

    #[test]
    fn a_pair_depends_from_rho_one_half_and_a_pinned_state_alone_on_nothing() {
        let tol = State::repeat(1e-6);
        let pair = |rho: f64| {
            let mut P = Covariance::identity();
            P[(Y, Z)] = rho;
            P[(Z, Y)] = rho;
            Classification::of(&P, &tol).dependencies.len()
        };
        assert_eq!(pair(0.49), 0);
        assert_eq!(pair(-0.51), 1);
        assert_eq!(pair(0.95), 1);
        // β pinned on its own, α + γ pinned as a sum: α and γ depend, β on nothing.
        let sum = State::from([0.0, 1.0, 0.0, 1.0, 0.0, 0.0]) / 2f64.sqrt();
        let mut P = Covariance::identity() - sum * sum.transpose() * 0.999;
        P[(BETA, BETA)] = 0.01;
        let c = Classification::of(&P, &tol);
        assert_eq!(c.dependencies.len(), 1);
        assert!(c.linked(ALPHA, GAMMA).is_some_and(|d| d.rho < -0.99));
    }

    #[test]
    fn tilt_sign_keeps_alpha_in_band() {
        assert_eq!(tilt_sign(38.0, 26.0), Some(26.0));
        assert_eq!(tilt_sign(78.0, 35.0), Some(-35.0));
        assert_eq!(tilt_sign(60.0, 26.0), Some(-26.0));
        assert_eq!(tilt_sign(45.0, 60.0), None);
        // 59° could tilt +26° within the band, but −26° lands nearer its middle.
        assert_eq!(tilt_sign(59.0, 26.0), Some(-26.0));
        assert_eq!(tilt_sign(45.0, 26.0), Some(26.0));
        // Nearer the low end, the positive tilt; at either end of the band, the only sign left.
        assert_eq!(tilt_sign(30.0, 26.0), Some(26.0));
        assert_eq!(tilt_sign(84.0, 26.0), Some(-26.0));
        assert_eq!(tilt_sign(6.0, 26.0), Some(26.0));
        // A negative magnitude means the same tilt.
        assert_eq!(tilt_sign(38.0, -26.0), Some(26.0));
    }

    #[test]
    fn only_offsets_left_means_tilt() {
        let c = Classification { determined: [true, true, true, true, false, true], dependencies: vec![] };
        assert_eq!(c.candidates(70.0, 26.0), vec![Move::Tilt { delta_deg: -26.0 }]);
        let done = Classification { determined: [true; N], dependencies: vec![] };
        assert!(done.candidates(40.0, 26.0).is_empty());
    }

    #[test]
    fn a_variance_rounded_to_zero_or_below_is_not_information() {
        let tol = State::repeat(1.0);
        let mut P = Covariance::identity() * 1e-4;
        P[(ALPHA, ALPHA)] = -1.4e-17;
        P[(BETA, BETA)] = 0.0;
        let c = Classification::of(&P, &tol);
        assert_eq!(c.determined, [true, false, false, true, true, true]);
        assert!(!c.identified());
    }

    #[test]
    fn describes_what_p_says_in_words() {
        let dep = |a, b, rho| Dependency { a, b, rho };
        let first = Classification {
            determined: [true, false, false, false, false, false],
            dependencies: vec![dep(ALPHA, BETA, -0.5), dep(ALPHA, GAMMA, -0.5), dep(BETA, GAMMA, -0.5), dep(Y, Z, 0.9)],
        };
        assert_eq!(first.describe(), "F; only the sum α + β + γ; one combination of y and z (the moment arm)");
        assert_eq!(first.standing(BETA), (Standing::Dependent, "linked to α, γ".to_string()));
        assert_eq!(first.standing(F), (Standing::Determined, "determined".to_string()));
        let turned = Classification {
            determined: [true, false, true, false, true, true],
            dependencies: vec![dep(ALPHA, GAMMA, -0.7)],
        };
        assert_eq!(turned.describe(), "F, β, y, z; only α + γ");
        let differing = Classification { dependencies: vec![dep(ALPHA, GAMMA, 0.7)], ..turned.clone() };
        assert_eq!(differing.describe(), "F, β, y, z; only α − γ");
        let unlinked = Classification { determined: [false; N], dependencies: vec![] };
        assert_eq!(unlinked.describe(), "nothing yet");
        assert_eq!(unlinked.standing(Z), (Standing::Undetermined, "open".to_string()));
    }
}
