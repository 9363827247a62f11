//! The small linear algebra the filters share: a 3×3 Cholesky factor and
//! its two triangular solves (the informative channels `Fy, Fz, Mx`).
#![allow(non_snake_case)]

use crate::filter::estimate::FilterError;
use crate::model::measurement::INFORMATIVE;
use crate::model::state::Wrench;
use nalgebra::Vector3;

/// The lower Cholesky factor of a 3×3 `S` (its lower triangle read).
pub(crate) fn cholesky3(S: &[[f64; 3]; 3]) -> Result<[[f64; 3]; 3], FilterError> {
    let mut L = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let v = S[i][j] - (0..j).map(|k| L[i][k] * L[j][k]).sum::<f64>();
            if i == j {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(FilterError::NotPositiveDefinite { channel: Some(INFORMATIVE[i]), value: v });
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

/// A sample's readings of the informative channels `Fy, Fz, Mx`.
pub fn informative(z: &Wrench) -> Vector3<f64> {
    Vector3::from_fn(|m, _| z[INFORMATIVE[m]])
}
