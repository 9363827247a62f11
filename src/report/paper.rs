//! The numbers the paper prints, as printed: its covariance matrices
//! (eqs. 15, 17–20) and the estimates and truths of its sections 7 and 8.
//! The reproduction report and the fit of the unstated parameters read them
//! from here.

use crate::model::state::{PerState, N};

/// The paper's eq. 15 as printed (after the first contact, sequence 1).
pub const EQ15: [[f64; N]; N] = [
    [0.0001, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0203, -0.0102, -0.0102, 0.0, 0.0],
    [0.0, -0.0102, 0.0203, -0.0102, 0.0, 0.0],
    [0.0, -0.0102, -0.0102, 0.0203, 0.0, 0.0],
    [0.0; N],
    [0.0; N],
];
/// The paper's eq. 17 as printed (after the Turn, sequence 1).
pub const EQ17: [[f64; N]; N] = [
    [0.0001, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0534, -0.0254, -0.0279, 0.0007, -0.0007],
    [0.0, -0.0254, 0.0170, 0.0085, -0.0004, 0.0005],
    [0.0, -0.0279, 0.0085, 0.0195, -0.0002, 0.0002],
    [0.0, 0.0007, -0.0004, -0.0002, 0.0, 0.0],
    [0.0, -0.0007, 0.0005, 0.0002, 0.0, 0.0],
];
/// Eq. 18 as printed (after the Tilt).
pub const EQ18: [[f64; N]; N] = [
    [0.0001, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0157, -0.0003, -0.0154, 0.0, 0.0],
    [0.0, -0.0003, 0.0002, -0.0001, 0.0, 0.0],
    [0.0, -0.0154, -0.0001, 0.0153, 0.0, 0.0],
    [0.0; N],
    [0.0; N],
];
/// Eq. 19 as printed, in units of 10⁻³ (after the Reverse).
pub const EQ19: [[f64; N]; N] = [
    [0.0406, 0.0188, -0.0164, 0.0000, 0.0006, -0.0009],
    [0.0188, 0.1930, -0.1893, -0.0102, 0.0021, -0.0048],
    [-0.0164, -0.1893, 0.1863, -0.0102, -0.0021, 0.0048],
    [0.0000, -0.0012, -0.0012, 0.0001, 0.0000, 0.0000],
    [0.0006, 0.0021, -0.0021, 0.0000, 0.0000, -0.0001],
    [-0.0009, -0.0048, 0.0048, -0.0000, 0.0001, 0.0002],
];
/// Eq. 20's diagonal as printed, in units of 10⁻⁴ (the experiment's end).
pub const EQ20_DIAGONAL: [f64; N] = [0.1308, 0.1389, 0.1270, 0.0007, 0.0000, 0.0001];

/// The paper's angle block after one contact (eq. 15): diagonal, off-diagonal.
pub const EQ15_ANGLES: (f64, f64) = (0.0203, -0.0102);
/// The paper's first-contact angle estimates in degrees (section 7).
pub const PAPER_FIRST_ANGLES: [f64; 3] = [37.0, 6.02, 4.02];
/// The paper's truth at the experiment's last contact (section 8), in user units.
pub const PAPER_EXPERIMENT_LAST_TRUTH: PerState<f64> =
    PerState { force: 5.0, alpha_deg: 43.0, beta_deg: 5.0, gamma_deg: 12.0, y: -0.0075, z: 0.0055 };
