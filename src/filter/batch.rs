//! The batch estimator: the MAP estimate of the first contact's state over
//! every sample of every contact so far, by damped Gauss–Newton steps.
#![allow(non_snake_case)]

use crate::filter::estimate::{CovarianceUpdate, Estimate, FilterError};
use crate::filter::linalg::informative;
use crate::model::measurement::{measure_reduced, reduce, reduction, Geometry, Reduced, INFORMATIVE, W};
use crate::model::moves::ChangeMap;
use crate::model::state::{congruence, mul, Covariance, State, Wrench, N};
use nalgebra::{SMatrix, Vector3};

type M3 = SMatrix<f64, 3, 3>;

/// The batch estimator stops when its step is below this share of every σ…
pub const BATCH_TOLERANCE: f64 = 1e-10;
/// …or after this many Gauss–Newton steps.
pub const BATCH_ITERATIONS: usize = 50;

/// One contact as the batch estimator sees it: where its frame lies from
/// the first contact's (`x_c = T x₁ + b`, reduced: `w_c = A T x₁ + A b`),
/// its turn sign, and its readings of the informative channels summed.
///
/// The state is the same for every sample of a contact and R is fixed, so
/// `Σₖ ‖zₖ − h‖²_R⁻¹ = n ‖z̄ − h‖²_R⁻¹ + const`: the sum and the count
/// carry everything the samples say.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchContact {
    /// `x_c = T x₁ + b`; the turn sign is `s`.
    frame: ChangeMap,
    AT: SMatrix<f64, W, N>,
    Ab: Reduced,
    s: f64,
    sum: Vector3<f64>,
    n: f64,
    inv_r: Vector3<f64>,
}

impl BatchContact {
    /// A contact in `frame` from the first, with turn sign `s` and
    /// variances `r`, none of its samples taken yet.
    pub fn new(frame: ChangeMap, s: f64, r: &Wrench) -> BatchContact {
        let A = reduction();
        let inv_r = Vector3::from_fn(|m, _| 1.0 / r[INFORMATIVE[m]]);
        BatchContact { AT: mul(&A, &frame.T), Ab: reduce(&frame.b), frame, s, sum: Vector3::zeros(), n: 0.0, inv_r }
    }

    /// The first contact: its own frame.
    pub fn first(s: f64, r: &Wrench) -> BatchContact {
        BatchContact::new(ChangeMap { T: Covariance::identity(), b: State::zeros(), sign_factor: 1.0 }, s, r)
    }

    /// Take one more sample.
    pub fn add(&mut self, z: &Wrench) {
        self.sum += informative(z);
        self.n += 1.0;
    }

    /// The contact after this one, reached by `map`, with variances `r`.
    pub fn then(&self, map: &ChangeMap, r: &Wrench) -> BatchContact {
        let frame = ChangeMap { T: mul(&map.T, &self.frame.T), b: map.state(&self.frame.b), sign_factor: 1.0 };
        BatchContact::new(frame, self.s * map.sign_factor, r)
    }

    /// `h` and `∂h/∂x₁` of this contact at the first contact's state `x₁`.
    fn measure(&self, x1: &State, g: &Geometry) -> (Vector3<f64>, SMatrix<f64, 3, N>) {
        let (h, Hr) = measure_reduced(&(self.AT * x1 + self.Ab), self.s, g);
        (Vector3::from(h), mul(&SMatrix::<f64, 3, W>::from_fn(|m, j| Hr[m][j]), &self.AT))
    }

    /// Residual `z̄ − h`, Jacobian `∂h/∂x₁` and weights `n / r` at `x₁`.
    fn linearise(&self, x1: &State, g: &Geometry) -> (Vector3<f64>, SMatrix<f64, 3, N>, Vector3<f64>) {
        let (h, J) = self.measure(x1, g);
        (self.sum / self.n - h, J, self.inv_r * self.n)
    }
}

/// The MAP estimate of the first contact's state over every sample of every
/// contact so far: it minimises
///
/// ```text
/// (x₁ − x̂₀)ᵀ P₀⁻¹ (x₁ − x̂₀) + Σ_c Σ_k ‖z_ck − h_c(T_c x₁ + b_c)‖²_{R_c⁻¹}
/// ```
///
/// with Gauss–Newton steps, damped (Levenberg–Marquardt) when a step would
/// raise the cost. Its covariance is the inverse Gauss–Newton Hessian at the
/// optimum, carried to the current contact's frame, `T_c P₁ T_cᵀ`. After
/// each sample it solves again from the last optimum.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    prior_x: State,
    prior_info: Covariance,
    /// Every contact so far, the one being filtered last.
    seen: Vec<BatchContact>,
    x1: State,
    P1: Covariance,
    form: CovarianceUpdate,
}

impl Batch {
    /// The estimator over the contacts `seen` (the current one last) from
    /// the first contact's prior; solved at once.
    pub fn new(first: &Estimate, seen: Vec<BatchContact>, g: &Geometry) -> Result<Batch, FilterError> {
        let prior_info = first
            .P
            .cholesky()
            .ok_or(FilterError::NotFactorisable(
                "the first contact's prior P, which the batch estimate weighs by its inverse,",
            ))?
            .inverse();
        let mut batch = Batch { prior_x: first.x, prior_info, seen, x1: first.x, P1: first.P, form: first.form };
        if batch.seen.iter().any(|c| c.n > 0.0) {
            batch.solve(g)?;
        }
        Ok(batch)
    }

    /// The cost at `x₁`, constants left out.
    fn cost(&self, x1: &State, g: &Geometry) -> f64 {
        let d = x1 - self.prior_x;
        let data: f64 = self
            .seen
            .iter()
            .filter(|c| c.n > 0.0)
            .map(|c| {
                let (e, _, q) = c.linearise(x1, g);
                e.component_mul(&e).dot(&q)
            })
            .sum();
        d.dot(&mul(&self.prior_info, &d)) + data
    }

    /// Minimise the cost from the current estimate.
    fn solve(&mut self, g: &Geometry) -> Result<(), FilterError> {
        // The step is measured against the σ before this solve.
        let sd = State::from_fn(|i, _| self.P1[(i, i)].sqrt());
        let mut x = self.x1;
        let mut cost = None;
        let mut damping = 0.0;
        for _ in 0..BATCH_ITERATIONS {
            let mut hessian = self.prior_info;
            let mut gradient = mul(&self.prior_info, &(self.prior_x - x));
            for c in self.seen.iter().filter(|c| c.n > 0.0) {
                let (e, J, q) = c.linearise(&x, g);
                let Jq = SMatrix::<f64, N, 3>::from_fn(|i, m| J[(m, i)] * q[m]);
                hessian += mul(&Jq, &J);
                gradient += mul(&Jq, &e);
            }
            let chol =
                hessian.cholesky().ok_or(FilterError::NotFactorisable("the batch estimate's Gauss–Newton Hessian"))?;
            // Levenberg–Marquardt: a step of more than a σ is damped until it lowers the cost.
            loop {
                let step = if damping == 0.0 {
                    chol.solve(&gradient)
                } else {
                    let damped = hessian + Covariance::from_diagonal(&hessian.diagonal()) * damping;
                    damped
                        .cholesky()
                        .ok_or(FilterError::NotFactorisable("the batch estimate's damped Hessian"))?
                        .solve(&gradient)
                };
                let size = (0..N).map(|i| step[i].abs() / sd[i]).fold(0.0, f64::max);
                if size < BATCH_TOLERANCE {
                    return self.keep(x + step, chol.inverse());
                }
                let next = x + step;
                if size <= 1.0 {
                    x = next;
                    cost = None;
                    damping = 0.0;
                    break;
                }
                let before = *cost.get_or_insert_with(|| self.cost(&x, g));
                let after = self.cost(&next, g);
                if after <= before {
                    (x, cost) = (next, Some(after));
                    damping = if damping < 1e-9 { 0.0 } else { damping / 10.0 };
                    break;
                }
                damping = if damping == 0.0 { 1e-6 } else { damping * 10.0 };
                if damping > 1e12 {
                    // No step lowers the cost: this is the optimum to rounding.
                    return self.keep(x, chol.inverse());
                }
            }
        }
        Err(FilterError::NotConverged(BATCH_ITERATIONS))
    }

    fn keep(&mut self, x: State, P1: Covariance) -> Result<(), FilterError> {
        if !x.iter().chain(P1.iter()).all(|v| v.is_finite()) {
            return Err(FilterError::NotFinite);
        }
        self.x1 = x;
        self.P1 = (P1 + P1.transpose()) * 0.5;
        Ok(())
    }

    fn current(&self) -> &BatchContact {
        self.seen.last().expect("a batch always holds its current contact")
    }

    /// Take one sample of the current contact and solve again; returns the
    /// sample's NIS against the estimate before it. On error the estimator
    /// is left as it was.
    pub fn update(&mut self, z: &Wrench, r: &Wrench, g: &Geometry) -> Result<f64, FilterError> {
        let (h, J) = self.current().measure(&self.x1, g);
        let S = congruence(&J, &self.P1) + M3::from_fn(|i, j| if i == j { r[INFORMATIVE[i]] } else { 0.0 });
        let nu = informative(z) - h;
        let nis = S
            .cholesky()
            .ok_or(FilterError::NotPositiveDefinite { channel: None, value: f64::NAN })?
            .solve(&nu)
            .dot(&nu);
        // A failed solve leaves x₁ and P₁ as they were; the sample is taken back.
        let current = self.seen.last_mut().expect("a batch always holds its current contact");
        let before = (current.sum, current.n);
        current.add(z);
        if let Err(e) = self.solve(g) {
            let current = self.seen.last_mut().expect("a batch always holds its current contact");
            (current.sum, current.n) = before;
            return Err(e);
        }
        Ok(nis)
    }

    /// The estimate and covariance in the current contact's frame.
    pub fn estimate(&self) -> Estimate {
        let frame = &self.current().frame;
        let P = frame.covariance(&self.P1);
        Estimate { x: frame.state(&self.x1), P: (P + P.transpose()) * 0.5, form: self.form }
    }
}
