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

use crate::ekf::{back3, cholesky3, forward3, ContactFilter, CovarianceUpdate, Ekf, EkfError};
use crate::model::{measure_reduced, reduce, reduction, Geometry, Reduced, INFORMATIVE, W};
use crate::moves::ChangeMap;
use crate::state::{congruence, mul, Covariance, State, Wrench, N};
use nalgebra::{SMatrix, Vector3};
use serde::{Deserialize, Serialize};

/// Which estimator a run uses.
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
    pub const ALL: [FilterKind; 4] = [FilterKind::Ekf, FilterKind::Iekf, FilterKind::Ukf, FilterKind::Batch];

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

    pub fn description(self) -> &'static str {
        match self {
            FilterKind::Ekf => "The paper's EKF: one linearisation per sample",
            FilterKind::Iekf => "Gauss–Newton re-linearisation at each sample until the step is below 1e-10 σ",
            FilterKind::Ukf => "Van der Merwe's scaled sigma points (α 1, β 2, κ 0), no linearisation",
            FilterKind::Batch => "The MAP estimate over every sample of every contact so far: the reference",
        }
    }
}

/// The UKF's scaling: `λ = α² (n + κ) − n`; `β` weighs the centre point
/// in the covariance (2 is optimal for a Gaussian prior).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UkfParams {
    pub alpha: f64,
    pub beta: f64,
    pub kappa: f64,
}

impl Default for UkfParams {
    fn default() -> Self {
        UkfParams { alpha: 1.0, beta: 2.0, kappa: 0.0 }
    }
}

impl UkfParams {
    /// `n + λ = α² (n + κ)`, which must be positive.
    pub fn scale(&self) -> f64 {
        self.alpha * self.alpha * (N as f64 + self.kappa)
    }

    /// Mean and covariance weights, centre point first.
    pub fn weights(&self) -> ([f64; 2], [f64; 2]) {
        let c = self.scale();
        let lambda = c - N as f64;
        let (m0, wi) = (lambda / c, 0.5 / c);
        ([m0, wi], [m0 + 1.0 - self.alpha * self.alpha + self.beta, wi])
    }
}

type M3 = SMatrix<f64, 3, 3>;
type Sigmas = [State; 2 * N + 1];

/// The unscented filter over the full state (`n = 6`): for each sample the
/// sigma points `x`, `x ± Lᵢ` with `L L ᵀ = (n + λ) P` (the columns of the
/// lower Cholesky factor, as filterpy's `MerweScaledSigmaPoints`), then
///
/// ```text
/// ẑ = Σ Wmᵢ h(χᵢ),  S = Σ Wcᵢ (h(χᵢ) − ẑ)(…)ᵀ + R,  Pxz = Σ Wcᵢ (χᵢ − x)(h(χᵢ) − ẑ)ᵀ
/// K = Pxz S⁻¹,  x ← x + K (z − ẑ),  P ← P − K S Kᵀ
/// ```
///
/// There is no process noise: the state does not change within a contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ukf {
    pub x: State,
    pub P: Covariance,
    pub params: UkfParams,
    /// Kept for the contacts after (the UKF updates P as `P − K S Kᵀ`).
    pub form: CovarianceUpdate,
}

impl Ukf {
    /// The sigma points of `(x, P)`; an error when `(n + λ) P` has no
    /// Cholesky factor.
    fn sigma_points(&self) -> Result<Sigmas, EkfError> {
        let L = (self.P * self.params.scale())
            .cholesky()
            .ok_or(EkfError::NotFactorisable("(n + λ) P, whose Cholesky factor gives the UKF's sigma points,"))?
            .l();
        let mut points = [self.x; 2 * N + 1];
        for i in 0..N {
            points[1 + i] += L.column(i);
            points[1 + N + i] -= L.column(i);
        }
        Ok(points)
    }

    /// Filter one sample; returns its NIS. On error the filter is left as
    /// it was.
    pub fn update(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<f64, EkfError> {
        const C: usize = INFORMATIVE.len();
        let points = self.sigma_points()?;
        let ([m0, mi], [c0, ci]) = self.params.weights();
        let weight = |k: usize, centre: f64, other: f64| if k == 0 { centre } else { other };
        let hs: [[f64; C]; 2 * N + 1] = std::array::from_fn(|k| measure_reduced(&reduce(&points[k]), s, g).0);
        let mut zp = [0.0; C];
        for (k, h) in hs.iter().enumerate() {
            for m in 0..C {
                zp[m] += h[m] * weight(k, m0, mi);
            }
        }
        let mut S: [[f64; C]; C] =
            std::array::from_fn(|m| std::array::from_fn(|n| if m == n { r[INFORMATIVE[m]] } else { 0.0 }));
        let mut Pxz = [[0.0; C]; N];
        for (k, h) in hs.iter().enumerate() {
            let c = weight(k, c0, ci);
            let dz: [f64; C] = std::array::from_fn(|m| h[m] - zp[m]);
            for m in 0..C {
                for n in 0..C {
                    S[m][n] += dz[m] * dz[n] * c;
                }
                for i in 0..N {
                    Pxz[i][m] += (points[k][i] - self.x[i]) * dz[m] * c;
                }
            }
        }
        let L = cholesky3(&S)?;
        // K = Pxz S⁻¹, row by row.
        let K: [[f64; C]; N] = std::array::from_fn(|i| back3(&L, &forward3(&L, &Pxz[i])));
        let nu: [f64; C] = std::array::from_fn(|m| z[INFORMATIVE[m]] - zp[m]);
        let nis = forward3(&L, &nu).iter().map(|v| v * v).sum::<f64>();
        let x = self.x + State::from_fn(|i, _| (0..C).map(|m| K[i][m] * nu[m]).sum::<f64>());
        // P − K S Kᵀ
        let KS: [[f64; C]; N] =
            std::array::from_fn(|i| std::array::from_fn(|n| (0..C).map(|m| K[i][m] * S[m][n]).sum()));
        let P = Covariance::from_fn(|i, j| self.P[(i, j)] - (0..C).map(|n| KS[i][n] * K[j][n]).sum::<f64>());
        if !x.iter().chain(P.iter()).chain([&nis]).all(|v| v.is_finite()) {
            return Err(EkfError::NotFinite);
        }
        self.x = x;
        self.P = P;
        Ok(nis)
    }
}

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
pub struct Seen {
    /// `x_c = T x₁ + b`; the turn sign is `s`.
    frame: ChangeMap,
    AT: SMatrix<f64, W, N>,
    Ab: Reduced,
    s: f64,
    sum: Vector3<f64>,
    n: f64,
    inv_r: Vector3<f64>,
}

impl Seen {
    /// A contact in `frame` from the first, with turn sign `s` and
    /// variances `r`, none of its samples taken yet.
    pub fn new(frame: ChangeMap, s: f64, r: &Wrench) -> Seen {
        let A = reduction();
        let inv_r = Vector3::from_fn(|m, _| 1.0 / r[INFORMATIVE[m]]);
        Seen { AT: mul(&A, &frame.T), Ab: reduce(&frame.b), frame, s, sum: Vector3::zeros(), n: 0.0, inv_r }
    }

    /// The first contact: its own frame.
    pub fn first(s: f64, r: &Wrench) -> Seen {
        Seen::new(ChangeMap { T: Covariance::identity(), b: State::zeros(), sign_factor: 1.0 }, s, r)
    }

    /// Take one more sample.
    pub fn add(&mut self, z: &Wrench) {
        self.sum += informative(z);
        self.n += 1.0;
    }

    /// The contact after this one, reached by `map`, with variances `r`.
    pub fn then(&self, map: &ChangeMap, r: &Wrench) -> Seen {
        let frame = ChangeMap { T: mul(&map.T, &self.frame.T), b: map.state(&self.frame.b), sign_factor: 1.0 };
        Seen::new(frame, self.s * map.sign_factor, r)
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
    seen: Vec<Seen>,
    x1: State,
    P1: Covariance,
    form: CovarianceUpdate,
}

impl Batch {
    /// The estimator over the contacts `seen` (the current one last) from
    /// the first contact's prior; solved at once.
    pub fn new(first: &Ekf, seen: Vec<Seen>, g: &Geometry) -> Result<Batch, EkfError> {
        let prior_info = first
            .P
            .cholesky()
            .ok_or(EkfError::NotFactorisable(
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
    fn solve(&mut self, g: &Geometry) -> Result<(), EkfError> {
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
                hessian.cholesky().ok_or(EkfError::NotFactorisable("the batch estimate's Gauss–Newton Hessian"))?;
            // Levenberg–Marquardt: a step of more than a σ is damped until it lowers the cost.
            loop {
                let step = if damping == 0.0 {
                    chol.solve(&gradient)
                } else {
                    let damped = hessian + Covariance::from_diagonal(&hessian.diagonal()) * damping;
                    damped
                        .cholesky()
                        .ok_or(EkfError::NotFactorisable("the batch estimate's damped Hessian"))?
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
        Err(EkfError::NotConverged(BATCH_ITERATIONS))
    }

    fn keep(&mut self, x: State, P1: Covariance) -> Result<(), EkfError> {
        if !x.iter().chain(P1.iter()).all(|v| v.is_finite()) {
            return Err(EkfError::NotFinite);
        }
        self.x1 = x;
        self.P1 = (P1 + P1.transpose()) * 0.5;
        Ok(())
    }

    fn current(&self) -> &Seen {
        self.seen.last().expect("a batch always holds its current contact")
    }

    /// Take one sample of the current contact and solve again; returns the
    /// sample's NIS against the estimate before it. On error the estimator
    /// is left as it was.
    pub fn update(&mut self, z: &Wrench, r: &Wrench, g: &Geometry) -> Result<f64, EkfError> {
        let (h, J) = self.current().measure(&self.x1, g);
        let S = congruence(&J, &self.P1) + M3::from_fn(|i, j| if i == j { r[INFORMATIVE[i]] } else { 0.0 });
        let nu = informative(z) - h;
        let nis =
            S.cholesky().ok_or(EkfError::NotPositiveDefinite { channel: None, value: f64::NAN })?.solve(&nu).dot(&nu);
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
    pub fn ekf(&self) -> Ekf {
        let frame = &self.current().frame;
        let P = frame.covariance(&self.P1);
        Ekf { x: frame.state(&self.x1), P: (P + P.transpose()) * 0.5, form: self.form }
    }
}

/// One contact's estimator, whichever the run uses.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per contact
pub enum Estimator {
    Ekf(ContactFilter),
    Iekf(ContactFilter),
    Ukf(Ukf),
    Batch(Batch),
}

impl Estimator {
    /// The estimator `kind` of a contact that starts from `prior`, with the
    /// UKF's scaling `ukf`. The batch estimate is given, by `batch` (called
    /// for it alone), the first contact's prior and the contacts it sees.
    pub fn start(
        kind: FilterKind,
        prior: &Ekf,
        ukf: UkfParams,
        g: &Geometry,
        batch: impl FnOnce() -> (Ekf, Vec<Seen>),
    ) -> Result<Estimator, EkfError> {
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
    pub fn update(&mut self, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> Result<f64, EkfError> {
        match self {
            Estimator::Ekf(f) => f.update(z, r, s, g),
            Estimator::Iekf(f) => f.update_iterated(z, r, s, g).map(|(nis, _)| nis),
            Estimator::Ukf(f) => f.update(z, r, s, g),
            Estimator::Batch(f) => f.update(z, r, g),
        }
    }

    pub fn x(&self) -> State {
        match self {
            Estimator::Ekf(f) | Estimator::Iekf(f) => f.x(),
            Estimator::Ukf(f) => f.x,
            Estimator::Batch(f) => f.ekf().x,
        }
    }

    pub fn sd(&self) -> State {
        match self {
            Estimator::Ekf(f) | Estimator::Iekf(f) => f.sd(),
            other => crate::session::standard_deviations(&other.ekf().P),
        }
    }

    /// Estimate and covariance, P symmetrised.
    pub fn ekf(&self) -> Ekf {
        match self {
            Estimator::Ekf(f) | Estimator::Iekf(f) => f.ekf(),
            Estimator::Ukf(f) => Ekf { x: f.x, P: (f.P + f.P.transpose()) * 0.5, form: f.form },
            Estimator::Batch(f) => f.ekf(),
        }
    }
}

/// A sample's readings of the informative channels `Fy, Fz, Mx`.
fn informative(z: &Wrench) -> Vector3<f64> {
    Vector3::from_fn(|m, _| z[INFORMATIVE[m]])
}
