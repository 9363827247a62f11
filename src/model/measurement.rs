//! The measurement model: the wrench at the sensor for a peg touching a
//! surface (paper eqs. 14 and 16).
//!
//! With `θ = α + β + γ` and the turn sign `s` (+1 before any turn, −1 after an
//! odd number of turns):
//!
//! ```text
//! Fx = 0
//! Fy = −s·F·cos θ
//! Fz = −F·sin θ
//! Mx =  s·F·( cos θ·(L + z) − sin θ·(r − y) )
//! My = 0
//! Mz = 0
//! ```
//!
//! `s = +1` is eq. (14), `s = −1` eq. (16). The angles enter only through
//! their sum θ: one contact observes α + β + γ, never the three apart (the
//! paper's Fig. 3), and the channels `Fx, My, Mz` carry none. The filter
//! works on that reduced form, [`measure_reduced`]. Sines and cosines come
//! from `libm`, so a run gives the same bits natively and in WebAssembly.
#![allow(non_snake_case)]

use crate::model::state::{State, Wrench, ALPHA, BETA, F, GAMMA, M, N, Y, Z};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The paper's constant distance from the force sensor to the ideal contact
/// point along the gripper axis, in metres.
pub const PAPER_L: f64 = 0.1285;
/// Default peg radius in metres (the paper prints none).
pub const DEFAULT_R: f64 = 0.0125;

/// Measurement Jacobian `H = ∂h/∂x` (channels × states).
pub type Jacobian = SMatrix<f64, M, N>;

/// Peg radius `r` and sensor-to-contact distance `L`, in metres.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Geometry {
    /// The peg radius r, in m.
    pub r: f64,
    /// The distance L from the sensor to the contact, in m.
    pub l: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry { r: DEFAULT_R, l: PAPER_L }
    }
}

/// The measurement depends on `x` only through `w = A x = (F, θ, y, z)`.
pub const W: usize = 4;
/// The reduced state `w`.
pub type Reduced = SVector<f64, W>;
/// The channels that carry information, `Fy, Fz, Mx`; the rows of `H` for
/// `Fx, My, Mz` are identically zero.
pub const INFORMATIVE: [usize; 3] = [1, 2, 3];

/// `A`, the map from `x` to `w`: θ = α + β + γ, the rest unchanged.
pub fn reduction() -> SMatrix<f64, W, N> {
    let mut A = SMatrix::<f64, W, N>::zeros();
    A[(0, F)] = 1.0;
    A[(1, ALPHA)] = 1.0;
    A[(1, BETA)] = 1.0;
    A[(1, GAMMA)] = 1.0;
    A[(2, Y)] = 1.0;
    A[(3, Z)] = 1.0;
    A
}

/// `w = A x`.
pub fn reduce(x: &State) -> Reduced {
    Reduced::new(x[F], x[ALPHA] + x[BETA] + x[GAMMA], x[Y], x[Z])
}

/// `h` and `∂h/∂w` on the [`INFORMATIVE`] channels, sharing one sine and
/// cosine: the whole of eqs. (14)/(16).
#[inline(always)]
pub fn measure_reduced(w: &Reduced, s: f64, g: &Geometry) -> ([f64; 3], [[f64; W]; 3]) {
    let (force, theta) = (w[0], w[1]);
    let (sin, cos) = libm::sincos(theta);
    let arm_z = g.l + w[3];
    let arm_y = g.r - w[2];
    let moment_per_force = cos * arm_z - sin * arm_y;
    let h = [-s * force * cos, -force * sin, s * force * moment_per_force];
    let H = [
        [-s * cos, s * force * sin, 0.0, 0.0],
        [-sin, -force * cos, 0.0, 0.0],
        [s * moment_per_force, -s * force * (sin * arm_z + cos * arm_y), s * force * sin, s * force * cos],
    ];
    (h, H)
}

/// The predicted wrench `h(x)` for turn sign `s` (eqs. 14/16).
pub fn measure(x: &State, s: f64, g: &Geometry) -> Wrench {
    measure_with_jacobian(x, s, g).0
}

/// `h(x)` on all six channels and the full Jacobian `H(x) = ∂h/∂w · A`.
pub fn measure_with_jacobian(x: &State, s: f64, g: &Geometry) -> (Wrench, Jacobian) {
    let (hr, Hr) = measure_reduced(&reduce(x), s, g);
    let mut h = Wrench::zeros();
    let mut Hw = SMatrix::<f64, M, W>::zeros();
    for (k, &c) in INFORMATIVE.iter().enumerate() {
        h[c] = hr[k];
        for j in 0..W {
            Hw[(c, j)] = Hr[k][j];
        }
    }
    (h, Hw * reduction())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn jacobian_by_central_differences(x: &State, s: f64, g: &Geometry) -> Jacobian {
        let mut J = Jacobian::zeros();
        for j in 0..N {
            let step = 1e-6 * x[j].abs().max(1e-3);
            let mut up = *x;
            let mut down = *x;
            up[j] += step;
            down[j] -= step;
            let column = (measure(&up, s, g) - measure(&down, s, g)) / (2.0 * step);
            J.set_column(j, &column);
        }
        J
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let g = Geometry::default();
        let points = [
            State::from([5.0, 0.663, 0.122, 0.052, 0.0093, 0.0074]),
            State::from([2.0, 1.36, -0.09, -0.21, -0.007, 0.0095]),
            State::from([9.0, 0.2, 0.3, 0.1, 0.0, -0.004]),
        ];
        for x in &points {
            for s in [1.0, -1.0] {
                let (_, H) = measure_with_jacobian(x, s, &g);
                let fd = jacobian_by_central_differences(x, s, &g);
                for i in 0..M {
                    for j in 0..N {
                        let scale = H[(i, j)].abs().max(1e-3);
                        assert!(
                            (H[(i, j)] - fd[(i, j)]).abs() / scale < 1e-6,
                            "H[{i},{j}] = {} but finite differences give {} at {x:?}, s = {s}",
                            H[(i, j)],
                            fd[(i, j)]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn turn_sign_gives_the_papers_two_forms() {
        // eq. (14) against eq. (16) at the same state: Fy and Mx change sign, Fz does not.
        let g = Geometry::default();
        let x = State::from([5.0, 0.663, 0.122, 0.052, 0.0093, 0.0074]);
        let a = measure(&x, 1.0, &g);
        let b = measure(&x, -1.0, &g);
        assert_eq!(a[1], -b[1]);
        assert_eq!(a[2], b[2]);
        assert_eq!(a[3], -b[3]);
        let theta: f64 = x[1] + x[2] + x[3];
        let mx = -5.0 * theta.sin() * (g.r - x[4]) + 5.0 * theta.cos() * (PAPER_L + x[5]);
        assert!((a[3] - mx).abs() < 1e-12);
    }
}
