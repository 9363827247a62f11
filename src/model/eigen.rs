//! Symmetric eigendecomposition of a 6×6 matrix by cyclic Jacobi rotations.
//!
//! Written here rather than taken from nalgebra's `SymmetricEigen`, which
//! gives the same eigenvalues (the test below holds the two together) but
//! adds 9.5 KB to the `.wasm` for a routine of a few dozen lines. Like
//! everything in the model it uses only +, −, ×, ÷ and √, so the eigen
//! strategy's choices are the same bits natively and in WebAssembly.
#![allow(non_snake_case)]

use crate::model::state::{Covariance, State, N};

/// Eigenvalues in descending order and the matching unit eigenvectors as the
/// columns of the second matrix.
#[inline(never)] // one copy for its several callers: the .wasm budget
pub fn symmetric_eigen(A: &Covariance) -> (State, Covariance) {
    let mut a = (A + A.transpose()) * 0.5;
    let mut v = Covariance::identity();
    let scale: f64 = a.iter().map(|x| x * x).sum();
    for _ in 0..64 {
        let off: f64 = (0..N).flat_map(|p| (p + 1..N).map(move |q| (p, q))).map(|(p, q)| a[(p, q)] * a[(p, q)]).sum();
        if off <= 1e-32 * scale || off == 0.0 {
            break;
        }
        for p in 0..N {
            for q in p + 1..N {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = if theta.abs() > 1e150 {
                    0.5 / theta
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..N {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..N {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..N {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
    }
    // Descending, ties in index order: an insertion sort of six indices
    // (the slice sort would bring 9 KB of code into the .wasm for them).
    let mut order: [usize; N] = std::array::from_fn(|i| i);
    for k in 1..N {
        let mut j = k;
        while j > 0 && a[(order[j], order[j])].total_cmp(&a[(order[j - 1], order[j - 1])]).is_gt() {
            order.swap(j, j - 1);
            j -= 1;
        }
    }
    let values = State::from_fn(|i, _| a[(order[i], order[i])]);
    let vectors = Covariance::from_fn(|r, c| v[(r, order[c])]);
    (values, vectors)
}

/// Eigenvalues (descending) and unit eigenvectors of the symmetric block of
/// `A` on the states `idx`, each vector in the order of `idx`. The block is
/// taken as positive semi-definite, as a covariance's is: the other states
/// are set below any of its eigenvalues, out of the way.
pub fn block_eigen(A: &Covariance, idx: &[usize]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let floor = -1.0 - A.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let block = Covariance::from_fn(|i, j| match (idx.contains(&i), idx.contains(&j)) {
        (true, true) => A[(i, j)],
        _ if i == j => floor,
        _ => 0.0,
    });
    let (values, vectors) = symmetric_eigen(&block);
    let k = idx.len();
    (values.iter().take(k).copied().collect(), (0..k).map(|c| idx.iter().map(|&r| vectors[(r, c)]).collect()).collect())
}

/// Whether `P` scaled by `sigma` (`Pᵢⱼ / σᵢσⱼ`) has no eigenvalue below
/// `−tolerance`: a Cholesky factorisation of the scaled matrix plus
/// `tolerance · I`, which succeeds exactly then, and costs a fraction of an
/// eigendecomposition. `Err` carries the smallest eigenvalue, for the message.
pub fn positive_semi_definite(P: &Covariance, sigma: &State, tolerance: f64) -> Result<(), f64> {
    let scaled = Covariance::from_fn(|i, j| P[(i, j)] / (sigma[i] * sigma[j]));
    let shifted = scaled + Covariance::identity() * tolerance;
    if shifted.iter().all(|v| v.is_finite()) && shifted.cholesky().is_some() {
        return Ok(());
    }
    let (values, _) = symmetric_eigen(&scaled);
    Err(values.iter().copied().fold(f64::INFINITY, |m, v| if v.is_nan() { f64::NAN } else { m.min(v) }))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn decomposes_a_covariance() {
        let B = Covariance::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j { 6.0 } else { 0.0 });
        let A = B * B.transpose();
        let (values, vectors) = symmetric_eigen(&A);
        let rebuilt = vectors * Covariance::from_diagonal(&values) * vectors.transpose();
        assert!((rebuilt - A).norm() < 1e-10 * A.norm());
        assert!((vectors.transpose() * vectors - Covariance::identity()).norm() < 1e-12);
        assert!(values.iter().zip(values.iter().skip(1)).all(|(a, b)| a >= b));
        let reference = nalgebra::SymmetricEigen::new(A).eigenvalues;
        let mut sorted: Vec<f64> = reference.iter().copied().collect();
        sorted.sort_by(|a, b| b.total_cmp(a));
        for (got, want) in values.iter().zip(&sorted) {
            assert!((got - want).abs() < 1e-9 * want.abs().max(1.0));
        }
        // The Cholesky test agrees with the eigenvalues on either side of the tolerance.
        let sigma = State::repeat(1.0);
        let smallest = values[N - 1];
        let shifted = A - Covariance::identity() * (smallest + 1e-6);
        assert!(positive_semi_definite(&shifted, &sigma, 1e-9).is_err());
        let barely = A - Covariance::identity() * (smallest - 1e-6);
        assert!(positive_semi_definite(&barely, &sigma, 1e-9).is_ok());
        let e = positive_semi_definite(&shifted, &sigma, 1e-9).unwrap_err();
        assert!((e + 1e-6).abs() < 1e-8, "{e}");
    }

    #[test]
    fn decomposes_a_block() {
        let mut A = Covariance::identity() * 9.0;
        A[(1, 1)] = 2.0;
        A[(3, 3)] = 2.0;
        A[(1, 3)] = 1.0;
        A[(3, 1)] = 1.0;
        let (values, vectors) = block_eigen(&A, &[1, 3]);
        assert!((values[0] - 3.0).abs() < 1e-12 && (values[1] - 1.0).abs() < 1e-12, "{values:?}");
        let h = 0.5f64.sqrt();
        assert!((vectors[0][0].abs() - h).abs() < 1e-12 && (vectors[0][0] - vectors[0][1]).abs() < 1e-12);
        assert!((vectors[1][0] + vectors[1][1]).abs() < 1e-12);
    }
}
