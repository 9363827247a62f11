//! What a contact's error covariance says (paper eqs. 6–8), and which moves
//! could teach the filter more.
//!
//! State `i` is *determined* when its standard deviation is at or below its
//! tolerance (physical units: a variance printed to four decimals in SI units
//! cannot show millimetres). Undetermined states `i, j` form a *dependency*
//! when `|ρ_ij| = |P_ij| / √(P_ii P_jj) ≥ 0.5`, with ρ read to three decimals
//! as from a printed matrix: after one contact the angle block tends to
//! σ²(I − 𝟙𝟙ᵀ/3) (eq. 15), whose ρ = −½ the finite data leave a hair short.

#![allow(non_snake_case)]

use crate::moves::Move;
use crate::state::{Covariance, State, ALPHA, BETA, GAMMA, N};

/// `|ρ|` at or above which two undetermined states are called dependent.
pub const DEPENDENCY_RHO: f64 = 0.5;
/// The band the random strategy keeps the estimated contact angle in when it
/// picks the sign of a tilt, in degrees.
pub const ALPHA_BAND_DEG: (f64, f64) = (5.0, 85.0);

/// Two undetermined states whose errors are correlated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dependency {
    pub a: usize,
    pub b: usize,
    pub rho: f64,
}

/// The reading of one P matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Classification {
    pub determined: [bool; N],
    pub dependencies: Vec<Dependency>,
}

impl Classification {
    /// Classify `P` against tolerances given as standard deviations in SI units.
    pub fn of(P: &Covariance, tolerance: &State) -> Self {
        let sd = State::from_fn(|i, _| P[(i, i)].max(0.0).sqrt());
        let determined: [bool; N] = std::array::from_fn(|i| sd[i] <= tolerance[i]);
        let mut dependencies = Vec::new();
        for a in 0..N {
            for b in a + 1..N {
                if determined[a] || determined[b] {
                    continue;
                }
                let rho = P[(a, b)] / (sd[a] * sd[b]);
                if (rho.abs() * 1000.0).round() / 1000.0 >= DEPENDENCY_RHO {
                    dependencies.push(Dependency { a, b, rho });
                }
            }
        }
        Classification { determined, dependencies }
    }

    /// Every state determined.
    pub fn identified(&self) -> bool {
        self.determined.iter().all(|&d| d)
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
    use crate::state::{F, Y, Z};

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
        let moves = c.candidates(37.0, 26.0);
        assert_eq!(moves, vec![Move::Tilt { delta_deg: 26.0 }, Move::Turn, Move::Reverse]);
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
        // An estimate of 59° could tilt +26° within the band, but −26° lands nearer its middle.
        assert_eq!(tilt_sign(59.0, 26.0), Some(-26.0));
        assert_eq!(tilt_sign(45.0, 26.0), Some(26.0));
    }

    #[test]
    fn only_offsets_left_means_tilt() {
        let c = Classification { determined: [true, true, true, true, false, true], dependencies: vec![] };
        assert_eq!(c.candidates(70.0, 26.0), vec![Move::Tilt { delta_deg: -26.0 }]);
        let done = Classification { determined: [true; N], dependencies: vec![] };
        assert!(done.candidates(40.0, 26.0).is_empty());
    }
}
