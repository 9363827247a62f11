//! One fit of the parameters the paper does not print, to every entry it
//! prints of eqs. 15, 17, 18 and 19 together, under each Turn map.
//!
//! The unstated parameters are the force noise σ_F and the moment noise σ_M
//! (with the paper's 200 samples a contact; only σ/√n enters P), the prior
//! σ on the angles and on the offsets, the contact force F, the peg radius
//! r and the initial guess of the angles (shifted together, so that the
//! differences α − β and β − γ stay the paper's first-contact estimates').
//! Paper sequence 1 is played with them (seed 0) and each of the 144
//! printed entries gives a residual in units of its last printed digit
//! (10⁻⁴, or 10⁻⁷ for eq. 19's 10⁻³ × four decimals): an entry the model
//! prints as the paper does has a residual of at most ½. The fit minimises
//! the sum of their squares: a coarse grid, then Nelder–Mead from its best
//! point, restarted once, in logarithms of the positive parameters.
#![allow(non_snake_case)]

use crate::error::Result;
use crate::model::measurement::Geometry;
use crate::model::moves::TurnMap;
use crate::model::presets::{Preset, PAPER_INITIAL, PAPER_NOISE, PAPER_PRIOR_SIGMA, PAPER_TRUTH};
use crate::model::state::{Covariance, PartialState, N};
use crate::report::paper::{EQ15, EQ17, EQ18, EQ19};
use crate::run::config::{ScenarioConfig, DEFAULT_SAMPLES};
use crate::run::session::Session;

/// The parameters the paper leaves unprinted, in user units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Unstated {
    /// σ on the forces Fx, Fy, Fz, in N, with [`DEFAULT_SAMPLES`] samples a contact.
    pub force_noise: f64,
    /// σ on the moments Mx, My, Mz, in N·m.
    pub moment_noise: f64,
    /// Prior σ on α, β and γ, in degrees.
    pub prior_angle_deg: f64,
    /// Prior σ on y and z, in mm.
    pub prior_offset_mm: f64,
    /// The contact force F (truth), in N.
    pub force: f64,
    /// The peg radius r, in mm.
    pub r_mm: f64,
    /// The initial guess of α, β and γ moved together from the presets'
    /// (36°, 5°, 3°), in degrees.
    pub guess_shift_deg: f64,
}

/// Names and units of the parameters, in [`Unstated::to_array`]'s order.
pub const PARAMETERS: [(&str, &str); 7] = [
    ("σ_F, force noise", "N"),
    ("σ_M, moment noise", "N·m"),
    ("prior σ on α, β, γ", "°"),
    ("prior σ on y, z", "mm"),
    ("F, contact force", "N"),
    ("r, peg radius", "mm"),
    ("initial guess of α, β, γ moved by", "°"),
];

/// Bounds the search keeps to, in [`PARAMETERS`]' order: no parameter leaves them.
pub const BOUNDS: [(f64, f64); 7] =
    [(0.005, 2.0), (1e-4, 0.2), (2.0, 40.0), (0.1, 50.0), (0.2, 50.0), (1.0, 60.0), (-10.0, 10.0)];

impl Unstated {
    /// The presets' values (`model::presets`).
    pub fn presets() -> Unstated {
        Unstated {
            force_noise: PAPER_NOISE[0],
            moment_noise: PAPER_NOISE[3],
            prior_angle_deg: PAPER_PRIOR_SIGMA.alpha_deg,
            prior_offset_mm: PAPER_PRIOR_SIGMA.y * 1e3,
            force: PAPER_TRUTH.force,
            r_mm: crate::model::measurement::DEFAULT_R * 1e3,
            guess_shift_deg: 0.0,
        }
    }

    /// The values in [`PARAMETERS`]' order.
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.force_noise,
            self.moment_noise,
            self.prior_angle_deg,
            self.prior_offset_mm,
            self.force,
            self.r_mm,
            self.guess_shift_deg,
        ]
    }

    /// From values in [`PARAMETERS`]' order.
    pub fn from_array(a: [f64; 7]) -> Unstated {
        let [force_noise, moment_noise, prior_angle_deg, prior_offset_mm, force, r_mm, guess_shift_deg] = a;
        Unstated { force_noise, moment_noise, prior_angle_deg, prior_offset_mm, force, r_mm, guess_shift_deg }
    }

    /// Paper sequence 1 with these values, its Turn as `turn` says (seed 0).
    pub fn config(&self, turn: TurnMap) -> ScenarioConfig {
        let f = self.force_noise;
        let m = self.moment_noise;
        let offset = self.prior_offset_mm * 1e-3;
        let angle = self.prior_angle_deg;
        let shift = self.guess_shift_deg;
        ScenarioConfig {
            preset: Some(Preset::PaperSeq1),
            seed: Some(0),
            turn_map: Some(turn),
            noise_sigma: Some([f, f, f, m, m, m]),
            samples_per_contact: Some(DEFAULT_SAMPLES),
            truth: Some(PartialState { force: Some(self.force), ..Default::default() }),
            prior_sigma: Some(PartialState {
                alpha_deg: Some(angle),
                beta_deg: Some(angle),
                gamma_deg: Some(angle),
                y: Some(offset),
                z: Some(offset),
                ..Default::default()
            }),
            initial: Some(PartialState {
                alpha_deg: Some(PAPER_INITIAL.alpha_deg + shift),
                beta_deg: Some(PAPER_INITIAL.beta_deg + shift),
                gamma_deg: Some(PAPER_INITIAL.gamma_deg + shift),
                ..Default::default()
            }),
            geometry: Some(Geometry { r: self.r_mm * 1e-3, ..Geometry::default() }),
            ..Default::default()
        }
    }
}

/// One entry the paper prints: eq. `eq`, row `i`, column `j`, its value in
/// SI units and the unit of its last printed digit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// 15, 17, 18 or 19.
    pub eq: usize,
    /// Row, in state order.
    pub i: usize,
    /// Column, in state order.
    pub j: usize,
    /// As printed, in SI units.
    pub value: f64,
    /// The unit of the last printed digit: 10⁻⁴, or 10⁻⁷ for eq. 19.
    pub unit: f64,
}

/// The paper's equations the fit reads, in the order of sequence 1's contacts.
pub const EQUATIONS: [usize; 4] = [15, 17, 18, 19];

/// Every printed entry of eqs. 15, 17, 18 and 19, equation by equation,
/// row by row.
pub fn entries() -> Vec<Entry> {
    let tables: [(usize, &[[f64; N]; N], f64); 4] =
        [(15, &EQ15, 1.0), (17, &EQ17, 1.0), (18, &EQ18, 1.0), (19, &EQ19, 1e-3)];
    let mut out = Vec::with_capacity(4 * N * N);
    for (eq, table, scale) in tables {
        for (i, row) in table.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                out.push(Entry { eq, i, j, value: v * scale, unit: 1e-4 * scale });
            }
        }
    }
    out
}

/// P after each of sequence 1's four contacts with these values.
pub fn covariances(u: &Unstated, turn: TurnMap) -> Result<Vec<Covariance>> {
    let mut session = Session::new(u.config(turn).resolve()?)?;
    session.run()?;
    Ok(session.contacts().iter().map(|c| c.P).collect())
}

/// Each printed entry's residual, `(model − printed) / unit`, from the
/// covariances of [`covariances`].
pub fn residuals_of(P: &[Covariance], entries: &[Entry]) -> Vec<f64> {
    entries
        .iter()
        .map(|e| {
            let k = EQUATIONS.iter().position(|&q| q == e.eq).unwrap_or(0);
            P.get(k).map_or(f64::INFINITY, |P| (P[(e.i, e.j)] - e.value) / e.unit)
        })
        .collect()
}

/// Whether a residual means the model prints the entry as the paper does.
pub fn prints_the_same(residual: f64) -> bool {
    residual.abs() <= 0.5
}

/// The best fit under one Turn map.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFit {
    /// The Turn map.
    pub turn: TurnMap,
    /// The best parameters found.
    pub best: Unstated,
    /// Each entry's residual at the best parameters, in [`entries`]' order.
    pub residuals: Vec<f64>,
    /// The sum of their squares.
    pub cost: f64,
    /// Each entry: whether any parameter set the search tried printed it
    /// as the paper does.
    pub ever_reached: Vec<bool>,
    /// How many parameter sets the search tried.
    pub evaluations: usize,
}

impl MapFit {
    /// How many entries the best fit prints as the paper does.
    pub fn reached(&self) -> usize {
        self.residuals.iter().filter(|r| prints_the_same(**r)).count()
    }

    /// How many entries of equation `eq` the best fit prints as the paper does.
    pub fn reached_in(&self, eq: usize) -> usize {
        entries().iter().zip(&self.residuals).filter(|(e, r)| e.eq == eq && prints_the_same(**r)).count()
    }
}

/// The search's state: the entries, what it has tried, what it found.
struct Search {
    turn: TurnMap,
    entries: Vec<Entry>,
    /// Each entry: whether the fit weighs it.
    weighed: Vec<bool>,
    ever_reached: Vec<bool>,
    evaluations: usize,
}

/// The search's coordinates: logarithms of the positive parameters, the
/// guess's shift as it is.
fn to_coordinates(u: &Unstated) -> [f64; 7] {
    let mut a = u.to_array();
    a[..6].iter_mut().for_each(|v| *v = v.ln());
    a
}

fn from_coordinates(c: &[f64; 7]) -> Unstated {
    let mut a = *c;
    a[..6].iter_mut().for_each(|v| *v = v.exp());
    Unstated::from_array(a)
}

impl Search {
    /// The sum of squared residuals at `c`; outside the bounds, or where
    /// the run fails, infinite.
    fn cost(&mut self, c: &[f64; 7]) -> f64 {
        let u = from_coordinates(c);
        let inside = u.to_array().iter().zip(BOUNDS).all(|(v, (low, high))| (low..=high).contains(v));
        if !inside {
            return f64::INFINITY;
        }
        self.evaluations += 1;
        let Ok(P) = covariances(&u, self.turn) else { return f64::INFINITY };
        let residuals = residuals_of(&P, &self.entries);
        for (seen, r) in self.ever_reached.iter_mut().zip(&residuals) {
            *seen |= prints_the_same(*r);
        }
        let cost: f64 = residuals.iter().zip(&self.weighed).filter(|(_, w)| **w).map(|(r, _)| r * r).sum();
        if cost.is_finite() {
            cost
        } else {
            f64::INFINITY
        }
    }

    /// Nelder–Mead from `start` with initial steps `steps`, at most
    /// `budget` evaluations (standard coefficients 1, 2, ½, ½).
    fn simplex(&mut self, start: [f64; 7], steps: [f64; 7], budget: usize) -> ([f64; 7], f64) {
        let mut points: Vec<([f64; 7], f64)> = Vec::with_capacity(8);
        let first = self.cost(&start);
        points.push((start, first));
        for k in 0..7 {
            let mut p = start;
            p[k] += steps[k];
            let c = self.cost(&p);
            points.push((p, c));
        }
        let until = self.evaluations + budget;
        while self.evaluations < until {
            points.sort_by(|a, b| a.1.total_cmp(&b.1));
            let (best, worst) = (points[0].1, points[7].1);
            if worst - best <= 1e-9 * best.abs().max(1e-9) {
                break;
            }
            let mut centroid = [0.0; 7];
            for (p, _) in &points[..7] {
                for k in 0..7 {
                    centroid[k] += p[k] / 7.0;
                }
            }
            let along = |t: f64| {
                let mut q = [0.0; 7];
                for k in 0..7 {
                    q[k] = centroid[k] + t * (points[7].0[k] - centroid[k]);
                }
                q
            };
            let reflected = along(-1.0);
            let fr = self.cost(&reflected);
            if fr < points[0].1 {
                let expanded = along(-2.0);
                let fe = self.cost(&expanded);
                points[7] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
            } else if fr < points[6].1 {
                points[7] = (reflected, fr);
            } else {
                let contracted = if fr < points[7].1 { along(-0.5) } else { along(0.5) };
                let fc = self.cost(&contracted);
                if fc < fr.min(points[7].1) {
                    points[7] = (contracted, fc);
                } else {
                    let best = points[0].0;
                    for p in points.iter_mut().skip(1) {
                        for (v, b) in p.0.iter_mut().zip(best) {
                            *v = b + 0.5 * (*v - b);
                        }
                        p.1 = self.cost(&p.0);
                    }
                }
            }
        }
        points.sort_by(|a, b| a.1.total_cmp(&b.1));
        points[0]
    }
}

/// The coarse grid the search starts from: every combination of these
/// values (the prior σ on the angles and the guess as the presets').
const GRID: [&[f64]; 5] =
    [&[0.07, 0.14, 0.28], &[0.005, 0.01, 0.02], &[2.0, 4.0, 8.0, 16.0], &[1.0, 2.5, 5.0, 10.0], &[6.0, 12.0, 24.0]];

/// The best fit of the unstated parameters under `turn` to every printed
/// entry of eqs. 15, 17, 18 and 19.
pub fn fit(turn: TurnMap) -> Result<MapFit> {
    fit_to(turn, &EQUATIONS)
}

/// The best fit under `turn` to the printed entries of `equations` alone
/// (the residuals and [`MapFit::cost`] still cover every entry).
pub fn fit_to(turn: TurnMap, equations: &[usize]) -> Result<MapFit> {
    let entries = entries();
    let weighed = entries.iter().map(|e| equations.contains(&e.eq)).collect();
    let mut search = Search { turn, ever_reached: vec![false; entries.len()], entries, weighed, evaluations: 0 };
    let base = Unstated::presets();
    let mut best = (to_coordinates(&base), search.cost(&to_coordinates(&base)));
    for &f in GRID[0] {
        for &m in GRID[1] {
            for &o in GRID[2] {
                for &force in GRID[3] {
                    for &r in GRID[4] {
                        let u =
                            Unstated { force_noise: f, moment_noise: m, prior_offset_mm: o, force, r_mm: r, ..base };
                        let c = to_coordinates(&u);
                        let cost = search.cost(&c);
                        if cost < best.1 {
                            best = (c, cost);
                        }
                    }
                }
            }
        }
    }
    let steps = [0.3, 0.3, 0.05, 0.3, 0.3, 0.3, 1.0];
    let once = search.simplex(best.0, steps, 700);
    let small = steps.map(|s| s / 3.0);
    let (c, _) = search.simplex(once.0, small, 400);
    let best = from_coordinates(&c);
    let P = covariances(&best, turn)?;
    let residuals = residuals_of(&P, &search.entries);
    let cost = residuals.iter().map(|r| r * r).sum();
    Ok(MapFit { turn, best, residuals, cost, ever_reached: search.ever_reached, evaluations: search.evaluations })
}

/// The best fit under every Turn map, in [`TurnMap::ALL`]'s order.
pub fn fit_all() -> Result<Vec<MapFit>> {
    TurnMap::ALL.iter().map(|&t| fit(t)).collect()
}

/// The fits the report shows: under each Turn map, to all four printed
/// equations together and to eqs. 15, 17 and 18 alone.
#[derive(Clone, Debug, PartialEq)]
pub struct Fits {
    /// To eqs. 15, 17, 18 and 19 together, in [`TurnMap::ALL`]'s order.
    pub joint: Vec<MapFit>,
    /// To eqs. 15, 17 and 18 alone, in [`TurnMap::ALL`]'s order.
    pub without_19: Vec<MapFit>,
}

impl Fits {
    /// Both fits under every map (about a second natively).
    pub fn compute() -> Result<Fits> {
        let without: Vec<MapFit> = TurnMap::ALL.iter().map(|&t| fit_to(t, &[15, 17, 18])).collect::<Result<_>>()?;
        Ok(Fits { joint: fit_all()?, without_19: without })
    }

    /// Each entry under map `k`: whether either search printed it as the
    /// paper does with any parameter set it tried.
    pub fn reachable(&self, k: usize) -> Vec<bool> {
        self.joint[k].ever_reached.iter().zip(&self.without_19[k].ever_reached).map(|(a, b)| *a || *b).collect()
    }
}
