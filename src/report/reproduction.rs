//! The paper's printed numbers beside this implementation's, each with its
//! cause: the *Paper vs this implementation* report. `tests/reproduction.rs`
//! computes the rows and keeps the README's table and the app's dialog equal
//! to them.
#![allow(non_snake_case)]

use crate::error::Result;
use crate::model::eigen::{block_eigen, symmetric_eigen};
use crate::model::measurement::Geometry;
use crate::model::moves::{geometric_turn, TurnMap};
use crate::model::presets::{Preset, PAPER_EXPERIMENT_FINAL, PAPER_NOISE};
use crate::model::state::{Covariance, PartialState, State, ALPHA, BETA, GAMMA, N, SYMBOLS, TO_USER, Y, Z};
use crate::report::fit::{
    covariances, entries, prints_the_same, residuals_of, Entry, Fits, MapFit, Unstated, EQUATIONS, PARAMETERS,
};
use crate::report::paper::{
    EQ15, EQ15_ANGLES, EQ17, EQ18, EQ19, EQ20_DIAGONAL, PAPER_EXPERIMENT_LAST_TRUTH, PAPER_FIRST_ANGLES,
};
use crate::report::print::{minus, paper_rows, power_of_ten, shown};
use crate::run::config::{ScenarioConfig, DEFAULT_SAMPLES};
use crate::run::session::{ContactReport, Session};

/// One printed number (or claim) of the paper, ours, and why they differ.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Row {
    /// What is compared ("Eq. 15: F entry").
    pub topic: String,
    /// What the paper prints.
    pub paper: String,
    /// What this implementation gives.
    pub here: String,
    /// Why they differ, or that they agree.
    pub why: String,
}

/// A preset played to its end with seed 0, its Turn as `turn` says, its
/// force noise `force_noise` N and its peg radius `r` m when given.
pub fn played(preset: Preset, turn: TurnMap, force_noise: Option<f64>, r: Option<f64>) -> Result<Session> {
    let noise_sigma = force_noise.map(|f| {
        let mut n = PAPER_NOISE;
        n[..3].fill(f);
        n
    });
    let geometry = r.map(|r| Geometry { r, ..Geometry::default() });
    let config = ScenarioConfig {
        preset: Some(preset),
        seed: Some(0),
        turn_map: Some(turn),
        noise_sigma,
        geometry,
        ..Default::default()
    };
    let mut session = Session::new(config.resolve()?)?;
    session.run()?;
    Ok(session)
}

fn matrix(rows: &[[f64; N]; N]) -> Covariance {
    Covariance::from_fn(|i, j| rows[i][j])
}

fn f4(v: f64) -> String {
    minus(format!("{v:.4}"))
}

/// The angle block's eigenvalues, largest first.
fn angle_eigenvalues(P: &Covariance) -> [f64; 3] {
    let (values, _) = block_eigen(P, &[ALPHA, BETA, GAMMA]);
    [values[0], values[1], values[2]]
}

/// "[0.0152 0.0000 −0.0152; …]": the angle block as printed.
fn angle_block(P: &Covariance) -> String {
    let (_, rows) = paper_rows(P);
    let rows: Vec<String> = (ALPHA..=GAMMA).map(|i| minus(rows[i][ALPHA..=GAMMA].join(" "))).collect();
    format!("[{}]", rows.join("; "))
}

fn eigenvalues_text(values: [f64; 3]) -> String {
    format!("eigenvalues {}", values.map(f4).join(", "))
}

/// The states a contact determined: "F, β, y, z", or "none".
fn determined(c: &ContactReport) -> String {
    let known: Vec<&str> = (0..N).filter(|&i| c.classification.determined[i]).map(|i| SYMBOLS[i]).collect();
    if known.is_empty() {
        "none".to_string()
    } else {
        known.join(", ")
    }
}

/// Per contact, what it determined: "1: F · 2: F, β, y, z · …".
fn determined_by_contact(s: &Session) -> String {
    s.contacts().iter().map(|c| format!("{}: {}", c.index, determined(c))).collect::<Vec<_>>().join(" · ")
}

/// "identified after contact 3", or "not identified after 4 contacts".
fn identified_after(s: &Session) -> String {
    match s.contacts().iter().find(|c| c.classification.identified()) {
        Some(c) => format!("identified after contact {}", c.index),
        None => format!("not identified after {} contacts", s.contacts().len()),
    }
}

fn angles_deg(x: &State) -> [f64; 3] {
    [x[ALPHA], x[BETA], x[GAMMA]].map(|v| v * TO_USER[ALPHA])
}

fn degrees(v: [f64; 3]) -> String {
    format!(
        "α {}°, β {}°, γ {}°",
        minus(format!("{:.2}", v[0])),
        minus(format!("{:.2}", v[1])),
        minus(format!("{:.2}", v[2]))
    )
}

/// All six states as shown: "F 5.137 N, α 42.57°, …, z 3.80 mm".
fn all_states(x: &State) -> String {
    let units = [" N", "°", "°", "°", " mm", " mm"];
    (0..N).map(|i| format!("{} {}{}", SYMBOLS[i], shown(i, x[i]), units[i])).collect::<Vec<_>>().join(", ")
}

/// A config played to its end.
fn play(config: ScenarioConfig) -> Result<Session> {
    let mut session = Session::new(config.resolve()?)?;
    session.run()?;
    Ok(session)
}

/// Paper sequence 1 (seed 0) with the presets' values but these.
fn seq1_with(
    turn: TurnMap,
    force: Option<f64>,
    noise: Option<f64>,
    samples: Option<usize>,
    prior_angle_deg: Option<f64>,
) -> Result<Session> {
    let noise_sigma = noise.map(|f| {
        let mut n = PAPER_NOISE;
        n[..3].fill(f);
        n
    });
    let angle = prior_angle_deg;
    play(ScenarioConfig {
        preset: Some(Preset::PaperSeq1),
        seed: Some(0),
        turn_map: Some(turn),
        noise_sigma,
        samples_per_contact: samples,
        truth: force.map(|f| PartialState { force: Some(f), ..Default::default() }),
        prior_sigma: angle.map(|a| PartialState {
            alpha_deg: Some(a),
            beta_deg: Some(a),
            gamma_deg: Some(a),
            ..Default::default()
        }),
        ..Default::default()
    })
}

/// The angle block's product with (1, 1, 1).
fn times_ones(P: &Covariance) -> [f64; 3] {
    let ones = State::from([0.0, 1.0, 1.0, 1.0, 0.0, 0.0]);
    let v = P * ones;
    [v[ALPHA], v[BETA], v[GAMMA]]
}

/// σ of α + β + γ, in degrees.
fn sum_sd_deg(P: &Covariance) -> f64 {
    let ones = State::from([0.0, 1.0, 1.0, 1.0, 0.0, 0.0]);
    (ones.transpose() * P * ones)[(0, 0)].sqrt() * TO_USER[ALPHA]
}

/// σ_α in degrees, ρ_αβ and σ(α − β) in degrees.
fn alpha_beta(P: &Covariance) -> (f64, f64, f64) {
    let (a, b, ab) = (P[(ALPHA, ALPHA)], P[(BETA, BETA)], P[(ALPHA, BETA)]);
    (a.sqrt() * TO_USER[ALPHA], ab / (a * b).sqrt(), (a + b - 2.0 * ab).sqrt() * TO_USER[ALPHA])
}

fn alpha_beta_text(P: &Covariance) -> String {
    let (sa, rho, sd) = alpha_beta(P);
    format!("σα {sa:.2}°, ρ_αβ {}, σ(α − β) {sd:.2}°", minus(format!("{rho:.3}")))
}

/// The first contact (1-based) after which state `i` is determined.
fn determined_at(s: &Session, i: usize) -> Option<usize> {
    s.contacts().iter().find(|c| c.classification.determined[i]).map(|c| c.index)
}

fn at_contact(k: Option<usize>) -> String {
    k.map_or("never".to_string(), |k| format!("contact {k}"))
}

/// The printed eqs. 15, 17 and 18 of a run, a zero's sign read as noise.
fn printed_15_to_18(s: &Session) -> Vec<Vec<String>> {
    let rows = s.contacts().iter().take(3).flat_map(|c| paper_rows(&c.P).1);
    rows.map(|row| row.into_iter().map(|v| if v == "-0.0000" { "0.0000".to_string() } else { v }).collect()).collect()
}

/// The largest |residual| of equation `eq` in a fit.
fn largest(f: &MapFit, eq: usize) -> f64 {
    entries().iter().zip(&f.residuals).filter(|(e, _)| e.eq == eq).fold(0.0, |m, (_, r)| m.max(r.abs()))
}

fn reached_text(f: &MapFit) -> String {
    let per: Vec<String> = EQUATIONS.iter().map(|&q| format!("{q}: {}", f.reached_in(q))).collect();
    format!("{} of 144 ({})", f.reached(), per.join(", "))
}

/// The report's rows, computed from runs of the presets (seed 0) and from
/// the fits of the unstated parameters.
pub fn report() -> Result<Vec<Row>> {
    report_with(&Fits::compute()?)
}

/// [`report`], with the fits given.
pub fn report_with(fits: &Fits) -> Result<Vec<Row>> {
    let row =
        |topic: &str, paper: String, here: String, why: String| Row { topic: topic.to_string(), paper, here, why };
    let seq1 = played(Preset::PaperSeq1, TurnMap::PaperEq11, None, None)?;
    let seq1_fixed = played(Preset::PaperSeq1, TurnMap::FixedForceDirection, None, None)?;
    let seq1_geometry = played(Preset::PaperSeq1, TurnMap::Geometry, None, None)?;
    let seq2 = played(Preset::PaperSeq2, TurnMap::PaperEq11, None, None)?;
    let experiment = played(Preset::Experiment, TurnMap::PaperEq11, None, None)?;
    let c = seq1.contacts();
    let first = &c[0];
    let P1 = &first.P;
    let names = TurnMap::ALL.map(TurnMap::name);
    let geometry_fit = &fits.without_19[2];
    let mut rows = Vec::new();

    // One place for what no model does.
    let all_reached = fits.joint.iter().any(|f| f.reached() == entries().len());
    rows.push(row(
        "Eqs. 15–19 together: one model?",
        "one simulation prints eqs. 15, 17, 18 and 19 (144 entries)".to_string(),
        format!(
            "best joint fit of the unstated parameters, entries printed as the paper's: {}",
            (0..3).map(|k| format!("{}: {}", names[k], reached_text(&fits.joint[k]))).collect::<Vec<_>>().join(" · ")
        ),
        format!(
            "{} Fitted to eqs. 15, 17 and 18 alone, the geometry map prints {} of their 108 entries (no residual \
             above {:.1} of the last digit), and eq. 19 is then off by up to {:.0} of its digits. paper-eq11 comes \
             within {:.1} digits of eq. 18 and {:.0} of eq. 17; the fixed-force-direction map gives eq. 17's \
             pattern only. Eq. 19, asymmetric as printed, is printed by no map.",
            if all_reached {
                "A single model reproduces eqs. 15–19."
            } else {
                "No single model reproduces eqs. 15–19: under every Turn map the best joint fit leaves printed \
                 entries it cannot print (the fit table below)."
            },
            geometry_fit.reached_in(15) + geometry_fit.reached_in(17) + geometry_fit.reached_in(18),
            [15, 17, 18].iter().map(|&q| largest(geometry_fit, q)).fold(0.0, f64::max),
            largest(geometry_fit, 19),
            largest(&fits.joint[0], 18),
            largest(&fits.joint[0], 17),
        ),
    ));

    // Eq. 15.
    rows.push(row(
        "Eq. 15: angle block after contact 1",
        format!("{} on the diagonal, {} off it", f4(EQ15_ANGLES.0), f4(EQ15_ANGLES.1)),
        format!(
            "{} to {} on the diagonal, {} off it",
            f4(P1[(ALPHA, ALPHA)]),
            f4(P1[(GAMMA, GAMMA)]),
            f4(P1[(ALPHA, BETA)])
        ),
        "Reproduced: σ²(I − 𝟙𝟙ᵀ/3) with the prior σ = 10°; only the sum α + β + γ is observed.".to_string(),
    ));
    let force_noise = PAPER_NOISE[0];
    let f_entries = |s: &Session| -> String {
        let c = s.contacts();
        let e19 = c.last().map_or(f64::NAN, |c| c.P[(0, 0)] * 1e3);
        format!("{}, {}, {}, {} × 10⁻³", f4(c[0].P[(0, 0)]), f4(c[1].P[(0, 0)]), f4(c[2].P[(0, 0)]), f4(e19))
    };
    let loud = seq1_with(TurnMap::PaperEq11, None, Some(0.2), None, None)?;
    let loud_long = seq1_with(TurnMap::PaperEq11, None, Some(0.2), Some(400), None)?;
    let ratio = c[0].P[(0, 0)] / c.last().map_or(f64::NAN, |c| c.P[(0, 0)]);
    // The force noise (n = 200) at which eq. 19's F entry is the paper's
    // 0.0406 × 10⁻³ (P_FF grows with σ_F), and whether it prints the others.
    let last_ff = |sigma: f64| -> Result<(f64, Vec<f64>)> {
        let s = seq1_with(TurnMap::PaperEq11, None, Some(sigma), None, None)?;
        let ff: Vec<f64> = s.contacts().iter().map(|c| c.P[(0, 0)]).collect();
        Ok((ff.last().copied().unwrap_or(f64::NAN), ff))
    };
    let (mut low, mut high) = (0.1, 0.3);
    for _ in 0..40 {
        let mid = 0.5 * (low + high);
        if last_ff(mid)?.0 < 0.0406e-3 {
            low = mid;
        } else {
            high = mid;
        }
    }
    let sigma_19 = 0.5 * (low + high);
    let (_, ff) = last_ff(sigma_19)?;
    let all_four = ff.iter().zip([0.0001, 0.0001, 0.0001, 0.0406e-3]).enumerate().all(|(k, (v, paper))| {
        let unit = if k == 3 { 1e-7 } else { 1e-4 };
        ((v - paper) / unit).abs() <= 0.5
    });
    let band = format!(
        "σ_F = {sigma_19:.4} N (n = 200) prints eq. 19's F entry as 0.0406 × 10⁻³ and {} eqs. 15, 17 and 18's \
         ({}, {}, {})",
        if all_four { "with it" } else { "misses" },
        f4(ff[0]),
        f4(ff[1]),
        f4(ff[2])
    );
    rows.push(row(
        "Eq. 15: F entry, and the F entries of eqs. 17–19",
        "0.0001; 0.0001, 0.0001, 0.0406 × 10⁻³".to_string(),
        format!(
            "{force_noise} N (presets): {}. 0.2 N: {}. 0.2 N with 400 samples: eq. 15 prints {}",
            f_entries(&seq1),
            f_entries(&loud),
            f4(loud_long.contacts()[0].P[(0, 0)])
        ),
        format!(
            "The presets' {force_noise} N was chosen to print eq. 15's F entry and prints eqs. 17 and 18's as \
             0.0000; 0.2 N prints those and misses eq. 15. Eq. 15 fixes σ/√n, not σ. P_FF falls {ratio:.2}× \
             from contact 1 to 4 (not 4×: the moment arm, and with it what Mx says of F, changes from contact to \
             contact), and the printed values allow up to {:.2}×: {band}.",
            0.00015 / 0.00004055
        ),
    ));
    rows.push(row(
        "Eq. 15: y, z entries",
        "0.0000, read as determined".to_string(),
        format!(
            "{}, {}; σ_y {} mm, σ_z {} mm, ρ_yz {}",
            f4(P1[(Y, Y)]),
            f4(P1[(Z, Z)]),
            shown(Y, P1[(Y, Y)].sqrt()),
            shown(Z, P1[(Z, Z)].sqrt()),
            minus(format!("{:.3}", P1[(Y, Z)] / (P1[(Y, Y)] * P1[(Z, Z)]).sqrt()))
        ),
        "A variance in m² printed to four decimals cannot show millimetres. One contact fixes only the moment arm, \
         one combination of y and z; tolerances in physical units show it."
            .to_string(),
    ));

    // The peg radius, which the paper does not print either.
    let radii = [0.005, 0.0125, 0.025];
    let same_under = |turn: TurnMap| -> Result<bool> {
        let prints: Vec<Vec<Vec<String>>> = radii
            .iter()
            .map(|&r| played(Preset::PaperSeq1, turn, None, Some(r)).map(|s| printed_15_to_18(&s)))
            .collect::<Result<_>>()?;
        Ok(prints.iter().all(|p| *p == prints[1]))
    };
    let same: Vec<bool> = TurnMap::ALL.iter().map(|&t| same_under(t)).collect::<Result<_>>()?;
    let verdict = |k: usize| format!("{}: {}", names[k], if same[k] { "the same" } else { "different" });
    rows.push(row(
        "Peg radius r (not printed)",
        "not printed".to_string(),
        format!(
            "12.5 mm; r = 5, 12.5 and 25 mm print eqs. 15, 17 and 18 in sequence 1: {}",
            (0..3).map(verdict).collect::<Vec<_>>().join(", ")
        ),
        format!(
            "Under eq. 11 and the fixed force direction r enters only the moment Mx, with the offsets, and no \
             printed number decides it. The geometric Turn moves z by −2rβ, so r sets the angle–offset entries \
             of eq. 17: its fit to eqs. 15, 17 and 18 takes r = {:.1} mm.",
            geometry_fit.best.r_mm
        ),
    ));

    // Eq. 17.
    let eq17 = matrix(&EQ17);
    let null = times_ones(&eq17);
    let prior_variance = (10f64).to_radians().powi(2);
    let fixed2 = &seq1_fixed.contacts()[1].P;
    let geometry2 = &seq1_geometry.contacts()[1].P;
    // How far the fixed map's angle block is from eq. 17's, entry by entry.
    let (mut worst, mut at) = (0.0, (ALPHA, ALPHA));
    for i in ALPHA..=GAMMA {
        for j in i..=GAMMA {
            let off = (fixed2[(i, j)] - eq17[(i, j)]).abs() / eq17[(i, j)].abs();
            if off > worst {
                (worst, at) = (off, (i, j));
            }
        }
    }
    let block = |P: &Covariance| {
        Covariance::from_fn(
            |i, j| if (ALPHA..=GAMMA).contains(&i) && (ALPHA..=GAMMA).contains(&j) { P[(i, j)] } else { 0.0 },
        )
    };
    let frobenius = (block(fixed2) - block(&eq17)).norm() / block(&eq17).norm();
    // Every prior σ that prints eq. 15's 0.0203: λmax under the fixed map.
    let lambda_at = |variance: f64| -> Result<f64> {
        let sigma = (1.5 * variance).sqrt().to_degrees();
        let s = seq1_with(TurnMap::FixedForceDirection, None, None, None, Some(sigma))?;
        Ok(angle_eigenvalues(&s.contacts()[1].P)[0])
    };
    let (low, high) = (lambda_at(0.02025)?, lambda_at(0.020349)?);
    rows.push(row(
        "Eq. 17: after the Turn",
        format!(
            "{}; {}; P·(1, 1, 1) = ({})",
            angle_block(&eq17),
            eigenvalues_text(angle_eigenvalues(&eq17)),
            null.map(f4).join(", ")
        ),
        format!(
            "paper-eq11: {}; {}. fixed-force-direction: {}; {}. geometry: {}; {}; αy {}, αz {}",
            angle_block(&c[1].P),
            eigenvalues_text(angle_eigenvalues(&c[1].P)),
            angle_block(fixed2),
            eigenvalues_text(angle_eigenvalues(fixed2)),
            angle_block(geometry2),
            eigenvalues_text(angle_eigenvalues(geometry2)),
            f4(geometry2[(ALPHA, Y)]),
            f4(geometry2[(ALPHA, Z)]),
        ),
        format!(
            "Eq. 17 has the null vector (1, 1, 1) and two non-zero eigenvalues. Eq. 11's Turn observes \
             α − β + γ and leaves one. Only the maps that keep the force direction (α′ = α + 2β) give eq. 17's \
             rank, signs and null vector. The fixed-force-direction map gives only those: its Turn is no Kalman \
             update but a linear map, which can grow a variance (eq. 17's largest, {}, exceeds the prior's {}), \
             and it stretches P to eigenvalues {}; every prior σ that prints eq. 15's 0.0203 gives λmax {} to {}; \
             Pββ = Pγγ = 2σ²/3 = {} always (the paper: 0.0170, 0.0195); entries off by up to {:.0}% ({}{}; {:.1}% in the Frobenius norm); α, β, \
             γ stay unidentified to the end. The geometry map also moves z by −2rβ, so the Turn's moment sees β: \
             Pββ falls to {} and the offset entries appear (the paper: αy 0.0007, αz −0.0007).",
            f4(angle_eigenvalues(&eq17)[0]),
            f4(prior_variance),
            angle_eigenvalues(fixed2).map(f4).join(", "),
            f4(low),
            f4(high),
            f4(fixed2[(BETA, BETA)]),
            worst * 100.0,
            SYMBOLS[at.0],
            SYMBOLS[at.1],
            frobenius * 100.0,
            f4(geometry2[(BETA, BETA)]),
        ),
    ));
    let eq18 = matrix(&EQ18);
    let block_gap = |P: &Covariance| {
        let mut m = 0.0f64;
        for i in ALPHA..=GAMMA {
            for j in ALPHA..=GAMMA {
                m = m.max((P[(i, j)] - eq18[(i, j)]).abs());
            }
        }
        m
    };
    let geometry3 = &seq1_geometry.contacts()[2].P;
    rows.push(row(
        "Eq. 18: after the Tilt",
        format!("{}; {}", angle_block(&eq18), eigenvalues_text(angle_eigenvalues(&eq18))),
        format!(
            "paper-eq11: {} (after contact 2: within {}; after 3: within {}); {}. fixed-force-direction: {}. \
             geometry: {}",
            angle_block(&c[2].P),
            f4(block_gap(&c[1].P)),
            f4(block_gap(&c[2].P)),
            eigenvalues_text(angle_eigenvalues(&c[2].P)),
            angle_block(&seq1_fixed.contacts()[2].P),
            angle_block(geometry3),
        ),
        format!(
            "Reproduced by paper-eq11: its angle block after contacts 2 and 3 is eq. 18's to within {} (λ {} \
             against {}), but under eq. 11 the Turn, not the Tilt, determines β, against the paper's story. A \
             Tilt only shifts the sum by the known Δ and adds no angle information by itself. Under the geometry \
             map it turns the force, separates y from z, and so resolves β through z′ = z − 2rβ: Pββ {} after \
             the Turn, {} after the Tilt (the paper: 0.0170, 0.0002), the paper's story.",
            f4(block_gap(&c[1].P).max(block_gap(&c[2].P))),
            f4(angle_eigenvalues(&c[2].P)[0]),
            f4(angle_eigenvalues(&eq18)[0]),
            f4(geometry2[(BETA, BETA)]),
            f4(geometry3[(BETA, BETA)]),
        ),
    ));
    let eq19 = matrix(&EQ19) * 1e-3;
    let upper = Covariance::from_fn(|i, j| eq19[(i.min(j), i.max(j))]);
    let lower = Covariance::from_fn(|i, j| eq19[(i.max(j), i.min(j))]);
    let smallest = |P: &Covariance| symmetric_eigen(P).0[N - 1] * 1e3;
    let asymmetric: Vec<String> = (0..N)
        .flat_map(|i| (i + 1..N).map(move |j| (i, j)))
        .filter(|&(i, j)| EQ19[i][j] != EQ19[j][i])
        .map(|(i, j)| format!("{}{} {} vs {}", SYMBOLS[i], SYMBOLS[j], f4(EQ19[i][j]), f4(EQ19[j][i])))
        .collect();
    let last = c.last().map(|c| &c.P).unwrap_or(P1);
    let last_geometry = seq1_geometry.contacts().last().map(|c| c.P).unwrap_or(*P1);
    let tolerance = crate::run::config::DEFAULT_TOLERANCE.alpha_deg;
    let (paper_sa, _, _) = alpha_beta(&upper);
    rows.push(row(
        "Eq. 19: after the Reverse (× 10⁻³)",
        format!("{}; asymmetric: {}", alpha_beta_text(&upper), asymmetric.join(", ")),
        format!(
            "paper-eq11: {}, Pαα {:.0}× smaller than the paper's; symmetric; smallest eigenvalue {} × 10⁻³; \
             printed × {}. geometry: {}",
            alpha_beta_text(last),
            upper[(ALPHA, ALPHA)] / last[(ALPHA, ALPHA)],
            minus(format!("{:.2e}", symmetric_eigen(last).0[N - 1] * 1e3)),
            power_of_ten(paper_rows(last).0),
            alpha_beta_text(&last_geometry),
        ),
        format!(
            "The paper's \"all converged\" P still has σα {paper_sa:.2}°: by the {tolerance}° tolerance α and β \
             would be undetermined there, only α + β pinned. paper-eq11's is {:.0}× tighter; the geometric Turn, \
             which learns β only through the offsets, leaves P of the paper's size (Pαα {:.1}× the paper's). Typos: eq. 19 is not \
             symmetric. Read from its upper triangle its smallest eigenvalue is {} × 10⁻³, from its lower \
             triangle {} × 10⁻³: with either sign choice it is indefinite, no covariance, by more than \
             four-decimal rounding can explain (at most 0.0003 × 10⁻³).",
            upper[(ALPHA, ALPHA)] / last[(ALPHA, ALPHA)],
            last_geometry[(ALPHA, ALPHA)] / upper[(ALPHA, ALPHA)],
            f4(smallest(&upper)),
            f4(smallest(&lower))
        ),
    ));
    let end = experiment.contacts().last().map(|c| c.P).unwrap_or(*P1);
    let (k, _) = paper_rows(&end);
    let scale = 10f64.powi(-k);
    rows.push(row(
        "Eq. 20: the experiment's final P, diagonal",
        format!("× 10⁻⁴: {}", EQ20_DIAGONAL.map(f4).join(", ")),
        format!("× {}: {}", power_of_ten(k), (0..N).map(|i| f4(end[(i, i)] * scale)).collect::<Vec<_>>().join(", ")),
        "Not reproducible in detail: the experiment's noise, sample count and compliance are unprinted, and the \
         preset's model mismatch is ours."
            .to_string(),
    ));

    // First-contact estimates.
    let got = angles_deg(&first.x);
    let sum_sd = sum_sd_deg(P1);
    let truth_sum: f64 = first.truth.map_or(f64::NAN, |t| angles_deg(&t).iter().sum());
    let paper_sum: f64 = PAPER_FIRST_ANGLES.iter().sum();
    let p = PAPER_FIRST_ANGLES;
    let off = ((got[0] - got[1]) - (p[0] - p[1])).abs().max(((got[1] - got[2]) - (p[1] - p[2])).abs());
    let light = seq1_with(TurnMap::PaperEq11, Some(1.0), None, None, None)?;
    let light_sd = sum_sd_deg(&light.contacts()[0].P);
    let (light_rows, rows_5) = (paper_rows(&light.contacts()[0].P).1, paper_rows(P1).1);
    let differ: Vec<String> = (0..N)
        .flat_map(|i| (i..N).map(move |j| (i, j)))
        .filter(|&(i, j)| light_rows[i][j].trim_start_matches('-') != rows_5[i][j].trim_start_matches('-'))
        .map(|(i, j)| format!("{}{} {}", SYMBOLS[i], SYMBOLS[j], minus(light_rows[i][j].clone())))
        .collect();
    let eq15_light = if differ.is_empty() {
        "eq. 15 prints the same".to_string()
    } else {
        format!("eq. 15 prints the same but for {}", differ.join(", "))
    };
    rows.push(row(
        "First contact, sequence 1: angle estimates",
        format!("{} (sum {paper_sum:.2}°)", degrees(PAPER_FIRST_ANGLES)),
        format!("{} (sum {:.2}° ± {:.2}°)", degrees(got), got.iter().sum::<f64>(), sum_sd),
        format!(
            "The truth sums to {truth_sum:.0}° and the filter pins the sum to ±σ_sum; any first guess moves all \
             three angles by the same amount, so the paper's sum, 1° low, says how large σ_sum was, which rests \
             on F. With the presets' F = 5 N σ_sum is {sum_sd:.2}° and {paper_sum:.2}° would be a {:.1}σ draw; \
             with F = 1 N {eq15_light}, σ_sum is {light_sd:.2}° and {paper_sum:.2}° is a {:.1}σ draw. The \
             presets' guess (36°, 5°, 3°) keeps the paper's differences α − β and β − γ to {off:.2}°.",
            (truth_sum - paper_sum).abs() / sum_sd,
            (truth_sum - paper_sum).abs() / light_sd,
        ),
    ));

    // The experiment.
    let final_x = experiment.contacts().last().map(|c| c.x).unwrap_or(first.x);
    let final_truth = experiment.contacts().last().and_then(|c| c.truth).unwrap_or(first.x);
    rows.push(row(
        "Experiment: final estimates",
        all_states(&PAPER_EXPERIMENT_FINAL.to_si()),
        all_states(&final_x),
        "The preset adds a model mismatch (a compliance rotation and a sensor bias) of the kind the paper blames; \
         its numbers are not the paper's robot."
            .to_string(),
    ));
    let first_truth = experiment.contacts()[0].truth.unwrap_or(first.x);
    let last_truth = PAPER_EXPERIMENT_LAST_TRUTH.to_si();
    let r_exp = (first_truth[Z] - last_truth[Z]) / (2.0 * first_truth[BETA].sin());
    let turned = geometric_turn(&first_truth, r_exp);
    rows.push(row(
        "Experiment: truth at the last contact",
        all_states(&PAPER_EXPERIMENT_LAST_TRUTH.to_si()),
        all_states(&final_truth),
        format!(
            "Signs: by eq. 13 the Reverse makes γ −12°, yet the paper prints +12° and an estimate of +12.42°. A \
             convention in which the Turn also flips γ explains it: if the sliding is commanded in the tool's \
             frame, the turned tool slides the other way in the world, so Reverse then Turn gives +12°. The paper \
             prints truth β +5° beside an estimate of −5.87°, while the Turn makes β −5°. Its y and z at the last \
             contact are the exact geometric Turn's with r = {:.1} mm: y {} mm, z {} mm (docs/turn-derivation.md); \
             the presets' maps keep z at 9.48 mm.",
            r_exp * 1e3,
            shown(Y, turned[Y]),
            shown(Z, turned[Z])
        ),
    ));

    // Which states each contact determines, and how many contacts.
    rows.push(row(
        "Sequence 1: determined after each contact",
        "1: F, y, z · 2: F, y, z (α, β, γ still unidentified) · 3: + β · 4: all".to_string(),
        format!(
            "paper-eq11: {}. fixed-force-direction: {}. geometry: {}",
            determined_by_contact(&seq1),
            determined_by_contact(&seq1_fixed),
            determined_by_contact(&seq1_geometry)
        ),
        format!(
            "By its own eqs. 14, 16 and 11 the Turn already determines β. With the force direction kept, the Turn \
             and the Tilt add nothing on the angles and the Reverse leaves α + β linked. The geometric Turn \
             leaves β to the Tilt, as the paper tells it (σβ {:.2}° after the Turn, {:.2}° after the Tilt), if \
             not to the 0.5° tolerance.",
            seq1_geometry.contacts()[1].P[(BETA, BETA)].sqrt().to_degrees(),
            seq1_geometry.contacts()[2].P[(BETA, BETA)].sqrt().to_degrees()
        ),
    ));
    rows.push(row(
        "Sequence 1: contacts needed",
        "4".to_string(),
        format!(
            "paper-eq11: {}. fixed-force-direction: {}. geometry: {}",
            identified_after(&seq1),
            identified_after(&seq1_fixed),
            identified_after(&seq1_geometry)
        ),
        {
            let with: Vec<&str> = [(&seq1, names[0]), (&seq1_fixed, names[1]), (&seq1_geometry, names[2])]
                .iter()
                .filter(|(s, _)| s.contacts().iter().position(|c| c.classification.identified()) == Some(3))
                .map(|(_, n)| *n)
                .collect();
            format!(
                "Reproduced with {}. The geometric Turn leaves α and β within a degree or two at the end, like \
                 eq. 19's σα (row above), so by the 0.5° tolerance they stay undetermined.",
                if with.is_empty() { "no map".to_string() } else { with.join(" and ") }
            )
        },
    ));
    rows.push(row(
        "Sequence 2: determined after each contact",
        "1: F, y, z · 2: + γ (Fig. 10) · 3: not stated · 4: all".to_string(),
        determined_by_contact(&seq2),
        "γ is determined right after the Reverse, as Fig. 10 shows.".to_string(),
    ));
    rows.push(row(
        "Sequence 2: contacts needed",
        "4".to_string(),
        identified_after(&seq2),
        "After the Reverse and the Turn, the three angle rows α + β + γ, α + β − γ and α − β − γ are \
         independent, so the Tilt is not needed."
            .to_string(),
    ));

    // The dependency test.
    let rho = P1[(ALPHA, BETA)] / (P1[(ALPHA, ALPHA)] * P1[(BETA, BETA)]).sqrt();
    rows.push(row(
        "Dependency test after contact 1",
        format!(
            "ρ_αβ = {} from the printed eq. 15: α, β, γ dependent",
            minus(format!("{:.3}", EQ15_ANGLES.1 / EQ15_ANGLES.0))
        ),
        format!("ρ_αβ = {}; linked: {}", minus(format!("{rho:.5}")), first.classification.describe()),
        "With equal angle priors ρ is exactly −½ in the limit, and finite data leave it a hair short, so |ρ| ≥ ½ \
         sits on its boundary. The test reads the eigen-directions of the correlation matrix instead: (1, 1, 1) \
         has eigenvalue near 0, far from any bound."
            .to_string(),
    ));
    Ok(rows)
}

/// A table: its column heads, and its rows, each led by its row head.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Table {
    /// The column heads.
    pub head: Vec<String>,
    /// The rows; the first cell of each is its head.
    pub rows: Vec<Vec<String>>,
}

/// " ✓" when the paper's number is reproduced, " ✗" when not.
fn mark(ok: bool) -> &'static str {
    if ok {
        " ✓"
    } else {
        " ✗"
    }
}

/// An entry's name: row and column symbols, "αβ".
fn entry_name(e: &Entry) -> String {
    format!("{}{}", SYMBOLS[e.i], SYMBOLS[e.j])
}

/// The entries no search reached, equation by equation: "17: αα, αβ; 19: …".
fn unreachable_text(reachable: &[bool]) -> String {
    let all = entries();
    let parts: Vec<String> = EQUATIONS
        .iter()
        .filter_map(|&q| {
            let names: Vec<String> = all
                .iter()
                .zip(reachable)
                .filter(|(e, ok)| e.eq == q && !**ok && (e.i <= e.j || EQ_TABLE(q)[e.i][e.j] != EQ_TABLE(q)[e.j][e.i]))
                .map(|(e, _)| entry_name(e))
                .collect();
            (!names.is_empty()).then(|| format!("eq. {q}: {}", names.join(" ")))
        })
        .collect();
    if parts.is_empty() {
        "none".to_string()
    } else {
        parts.join("; ")
    }
}

/// The printed table of equation `q`.
#[allow(non_snake_case)]
fn EQ_TABLE(q: usize) -> &'static [[f64; N]; N] {
    match q {
        15 => &EQ15,
        17 => &EQ17,
        18 => &EQ18,
        _ => &EQ19,
    }
}

fn parameter_text(i: usize, v: f64) -> String {
    let (_, unit) = PARAMETERS[i];
    let digits = match i {
        0 => 3,
        1 => 4,
        6 => 2,
        _ => 1,
    };
    let (low, high) = crate::report::fit::BOUNDS[i];
    let edge = (v - low).abs() <= 1e-3 * (high - low) || (high - v).abs() <= 1e-3 * (high - low);
    let space = if unit == "°" { "" } else { " " };
    minus(format!("{v:.digits$}{space}{unit}{}", if edge { " (at the search's bound)" } else { "" }))
}

/// The fit of the unstated parameters, under each Turn map beside the
/// presets' values: the best parameters, how many printed entries each
/// prints as the paper does, and which entries no parameter set reached.
pub fn fit_table(fits: &Fits) -> Result<Table> {
    let presets = Unstated::presets();
    let presets_P = covariances(&presets, TurnMap::PaperEq11)?;
    let presets_residuals = residuals_of(&presets_P, &entries());
    let presets_fit = MapFit {
        turn: TurnMap::PaperEq11,
        best: presets,
        cost: presets_residuals.iter().map(|r| r * r).sum(),
        ever_reached: presets_residuals.iter().map(|r| prints_the_same(*r)).collect(),
        residuals: presets_residuals,
        evaluations: 1,
    };
    let columns: Vec<&MapFit> = std::iter::once(&presets_fit).chain(fits.joint.iter()).collect();
    let mut head = vec!["what".to_string(), "presets (paper-eq11)".to_string()];
    head.extend(fits.joint.iter().map(|f| format!("{} fit", f.turn.name())));
    let mut rows = Vec::new();
    let per = |label: String, cell: &dyn Fn(&MapFit) -> String| -> Vec<String> {
        std::iter::once(label).chain(columns.iter().map(|f| cell(f))).collect()
    };
    // What each preset value was chosen to match, before this fit.
    let chosen = [
        "it prints eq. 15's F entry",
        "a round value, which no printed number sees under eq. 11",
        "it gives eq. 15's angle block",
        "a round value, with which eq. 15's y, z print 0.0000",
        "the experiment's 5 N",
        "a plausible peg, which no printed number sees under eq. 11",
        "the first contact's α − β, β − γ",
    ];
    for (i, (name, _)) in PARAMETERS.iter().enumerate() {
        let mut row = per(name.to_string(), &|f| parameter_text(i, f.best.to_array()[i]));
        row[1] = format!("{} (chosen: {})", row[1], chosen[i]);
        rows.push(row);
    }
    let root = (DEFAULT_SAMPLES as f64).sqrt();
    rows.push(per("σ_F/√n, σ_M/√n (n = 200)".to_string(), &|f| {
        format!("{:.4} N, {:.5} N·m", f.best.force_noise / root, f.best.moment_noise / root)
    }));
    for q in EQUATIONS {
        rows.push(per(format!("eq. {q}: entries printed as the paper's (largest residual)"), &|f| {
            format!("{} of 36 ({:.1})", f.reached_in(q), largest(f, q))
        }));
    }
    rows.push(per("all 144: printed as the paper's; Σ residual²".to_string(), &|f| {
        format!("{}; {:.4e}", f.reached(), f.cost)
    }));
    let alone = |k: usize| &fits.without_19[k];
    let mut row = vec!["fitted to eqs. 15, 17, 18 alone: parameters".to_string(), "—".to_string()];
    row.extend((0..3).map(|k| {
        let a = alone(k).best.to_array();
        (0..7).map(|i| parameter_text(i, a[i])).collect::<Vec<_>>().join(", ")
    }));
    rows.push(row);
    let mut row = vec![
        "fitted to eqs. 15, 17, 18 alone: printed of 108 (largest residual); eq. 19's largest".to_string(),
        "—".to_string(),
    ];
    row.extend((0..3).map(|k| {
        let f = alone(k);
        let n: usize = [15, 17, 18].iter().map(|&q| f.reached_in(q)).sum();
        let worst = [15, 17, 18].iter().map(|&q| largest(f, q)).fold(0.0, f64::max);
        format!("{n} ({worst:.1}); {:.0}", largest(f, 19))
    }));
    rows.push(row);
    let mut row = vec!["entries no parameter set tried prints as the paper's".to_string(), "—".to_string()];
    row.extend((0..3).map(|k| unreachable_text(&fits.reachable(k))));
    rows.push(row);
    let mut row = vec!["parameter sets tried (grid, then Nelder–Mead)".to_string(), "—".to_string()];
    row.extend((0..3).map(|k| format!("{} + {}", fits.joint[k].evaluations, alone(k).evaluations)));
    rows.push(row);
    Ok(Table { head, rows })
}

/// The residual of every printed entry at each map's joint fit, in units
/// of the entry's last printed digit, row by row.
pub fn residual_table(fits: &Fits) -> Table {
    let mut head = vec!["equation".to_string()];
    head.extend(fits.joint.iter().map(|f| format!("{} fit", f.turn.name())));
    let rows = EQUATIONS
        .iter()
        .enumerate()
        .map(|(k, q)| {
            let mut row = vec![format!("eq. {q}")];
            row.extend(fits.joint.iter().map(|f| {
                (0..N)
                    .map(|i| {
                        (0..N)
                            .map(|j| minus(format!("{:.1}", f.residuals[k * N * N + i * N + j])))
                            .collect::<Vec<_>>()
                            .join(" ")
                    })
                    .collect::<Vec<_>>()
                    .join(" / ")
            }));
            row
        })
        .collect();
    Table { head, rows }
}

/// The printed numbers each Turn map reproduces, side by side: each map
/// with the presets' values (seed 0), and the geometry map with its fit to
/// eqs. 15, 17 and 18.
pub fn maps_table(fits: &Fits) -> Result<Table> {
    let fitted = fits.without_19[2].best.config(TurnMap::Geometry);
    let mut seq1: Vec<Session> =
        TurnMap::ALL.iter().map(|&t| played(Preset::PaperSeq1, t, None, None)).collect::<Result<_>>()?;
    seq1.push(play(fitted.clone())?);
    let mut seq2: Vec<Session> =
        TurnMap::ALL.iter().map(|&t| played(Preset::PaperSeq2, t, None, None)).collect::<Result<_>>()?;
    seq2.push(play(ScenarioConfig { preset: Some(Preset::PaperSeq2), ..fitted })?);
    let experiment: Vec<Session> =
        TurnMap::ALL.iter().map(|&t| played(Preset::Experiment, t, None, None)).collect::<Result<_>>()?;
    let mut head = vec!["printed number".to_string(), "the paper".to_string()];
    head.extend(TurnMap::ALL.iter().map(|t| t.name().to_string()));
    head.push("geometry, fitted to eqs. 15, 17, 18".to_string());
    let mut rows = Vec::new();
    let mut add = |what: &str, paper: String, cells: Vec<String>| {
        let mut row = vec![what.to_string(), paper];
        row.extend(cells);
        row.resize(6, "—".to_string());
        rows.push(row);
    };
    let eq17 = matrix(&EQ17);
    let same4 = |a: f64, b: f64| f4(a) == f4(b);
    let paper_null = times_ones(&eq17);
    add(
        "eq. 17: P·(1, 1, 1) after the Turn",
        format!("({})", paper_null.map(f4).join(", ")),
        seq1.iter()
            .map(|s| {
                let v = times_ones(&s.contacts()[1].P);
                let ok = v.iter().all(|x| x.abs() < 0.00015);
                format!("({}){}", v.map(f4).join(", "), mark(ok))
            })
            .collect(),
    );
    let paper_l = angle_eigenvalues(&eq17);
    add(
        "eq. 17: eigenvalues of the angle block",
        paper_l.map(f4).join(", "),
        seq1.iter()
            .map(|s| {
                let l = angle_eigenvalues(&s.contacts()[1].P);
                let ok = l.iter().zip(paper_l).all(|(a, b)| same4(*a, b));
                format!("{}{}", l.map(f4).join(", "), mark(ok))
            })
            .collect(),
    );
    add(
        "eq. 17: Pββ, Pγγ",
        format!("{}, {}", f4(EQ17[BETA][BETA]), f4(EQ17[GAMMA][GAMMA])),
        seq1.iter()
            .map(|s| {
                let P = &s.contacts()[1].P;
                let ok = same4(P[(BETA, BETA)], EQ17[BETA][BETA]) && same4(P[(GAMMA, GAMMA)], EQ17[GAMMA][GAMMA]);
                format!("{}, {}{}", f4(P[(BETA, BETA)]), f4(P[(GAMMA, GAMMA)]), mark(ok))
            })
            .collect(),
    );
    add(
        "eq. 17: αy, αz, βy, βz",
        [EQ17[ALPHA][Y], EQ17[ALPHA][Z], EQ17[BETA][Y], EQ17[BETA][Z]].map(f4).join(", "),
        seq1.iter()
            .map(|s| {
                let P = &s.contacts()[1].P;
                let v = [P[(ALPHA, Y)], P[(ALPHA, Z)], P[(BETA, Y)], P[(BETA, Z)]];
                let paper = [EQ17[ALPHA][Y], EQ17[ALPHA][Z], EQ17[BETA][Y], EQ17[BETA][Z]];
                let ok = v.iter().zip(paper).all(|(a, b)| same4(*a, b));
                let signs = v.iter().zip(paper).all(|(a, b)| a.signum() == b.signum() && a.abs() >= 0.00005);
                format!(
                    "{}{}",
                    v.map(f4).join(", "),
                    if ok {
                        " ✓"
                    } else if signs {
                        " (signs ✓)"
                    } else {
                        " ✗"
                    }
                )
            })
            .collect(),
    );
    add(
        "eq. 18: Pββ after the Tilt",
        f4(EQ18[BETA][BETA]),
        seq1.iter()
            .map(|s| {
                let v = s.contacts()[2].P[(BETA, BETA)];
                format!("{}{}", f4(v), mark(same4(v, EQ18[BETA][BETA])))
            })
            .collect(),
    );
    add(
        "β resolved at the Tilt: Pββ after contacts 1, 2 (Turn), 3 (Tilt)",
        format!("{}, {}, {}", f4(EQ15[BETA][BETA]), f4(EQ17[BETA][BETA]), f4(EQ18[BETA][BETA])),
        seq1.iter()
            .map(|s| {
                let v: Vec<f64> = s.contacts().iter().take(3).map(|c| c.P[(BETA, BETA)]).collect();
                // The Turn leaves at least half the variance, the Tilt takes nine tenths of what is left.
                let ok = v[1] >= 0.5 * v[0] && v[2] <= 0.1 * v[1];
                format!("{}{}", v.iter().map(|x| f4(*x)).collect::<Vec<_>>().join(", "), mark(ok))
            })
            .collect(),
    );
    let upper = Covariance::from_fn(|i, j| EQ19[i.min(j)][i.max(j)] * 1e-3);
    let (sa, _, _) = alpha_beta(&upper);
    add(
        "eq. 19: σα, ρ_αβ, σ(α − β)",
        alpha_beta_text(&upper),
        seq1.iter()
            .map(|s| {
                let P = s.contacts().last().map(|c| c.P).unwrap_or_else(Covariance::zeros);
                let (a, _, _) = alpha_beta(&P);
                format!("{}{}", alpha_beta_text(&P), mark(format!("{a:.1}") == format!("{sa:.1}")))
            })
            .collect(),
    );
    add(
        "sequence 1: identified after",
        "contact 4".to_string(),
        seq1.iter()
            .map(|s| {
                let k = s.contacts().iter().find(|c| c.classification.identified()).map(|c| c.index);
                format!("{}{}", at_contact(k), mark(k == Some(4)))
            })
            .collect(),
    );
    add(
        "sequence 2: γ determined after",
        "contact 2, the Reverse (Fig. 10)".to_string(),
        seq2.iter()
            .map(|s| {
                let k = determined_at(s, GAMMA);
                format!("{}{}", at_contact(k), mark(k == Some(2)))
            })
            .collect(),
    );
    add(
        "sequence 2: identified after",
        "contact 4".to_string(),
        seq2.iter()
            .map(|s| {
                let k = s.contacts().iter().find(|c| c.classification.identified()).map(|c| c.index);
                format!("{}{}", at_contact(k), mark(k == Some(4)))
            })
            .collect(),
    );
    let paper_last = PAPER_EXPERIMENT_LAST_TRUTH.to_si();
    add(
        "experiment: α, β, γ, y, z at the last contact (truth)",
        format!(
            "{}°, {}°, {}°, {} mm, {} mm",
            shown(ALPHA, paper_last[ALPHA]),
            shown(BETA, paper_last[BETA]),
            shown(GAMMA, paper_last[GAMMA]),
            shown(Y, paper_last[Y]),
            shown(Z, paper_last[Z])
        ),
        experiment
            .iter()
            .map(|s| {
                let t = s.contacts().last().and_then(|c| c.truth).unwrap_or_else(State::zeros);
                let ok = [ALPHA, BETA, GAMMA, Y, Z].iter().all(|&i| shown(i, t[i]) == shown(i, paper_last[i]));
                format!(
                    "{}°, {}°, {}°, {} mm, {} mm{}",
                    shown(ALPHA, t[ALPHA]),
                    shown(BETA, t[BETA]),
                    shown(GAMMA, t[GAMMA]),
                    shown(Y, t[Y]),
                    shown(Z, t[Z]),
                    mark(ok)
                )
            })
            .collect(),
    );
    Ok(Table { head, rows })
}

/// A table in Markdown (the README's).
pub fn table_markdown(t: &Table) -> String {
    let cell = |t: &str| t.replace('|', "\\|");
    let line = |cells: &[String]| format!("| {} |\n", cells.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | "));
    let mut out = line(&t.head);
    out.push_str(&format!("|{}\n", " --- |".repeat(t.head.len())));
    for r in &t.rows {
        out.push_str(&line(r));
    }
    out
}

/// A table's rows as HTML (the app's dialog), each cell labelled with its
/// column's head for the narrow layout.
pub fn table_html(t: &Table) -> String {
    t.rows
        .iter()
        .map(|r| {
            let mut out = format!("<tr><th scope=\"row\">{}</th>", escape(&r[0]));
            for (k, c) in r.iter().enumerate().skip(1) {
                out.push_str(&format!("<td data-label=\"{}\">{}</td>", escape(&t.head[k]), escape(c)));
            }
            out.push_str("</tr>\n");
            out
        })
        .collect()
}

/// A table's head as HTML.
pub fn table_head_html(t: &Table) -> String {
    let cells: String = t.head.iter().map(|h| format!("<th scope=\"col\">{}</th>", escape(h))).collect();
    format!("<tr>{cells}</tr>")
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The rows as a Markdown table (the README's).
pub fn markdown(rows: &[Row]) -> String {
    let cell = |t: &str| t.replace('|', "\\|");
    let mut out = String::from("| what | the paper | this implementation | why |\n| --- | --- | --- | --- |\n");
    for r in rows {
        out.push_str(&format!("| {} | {} | {} | {} |\n", cell(&r.topic), cell(&r.paper), cell(&r.here), cell(&r.why)));
    }
    out
}

/// The rows as the body of an HTML table (the app's dialog).
pub fn html(rows: &[Row]) -> String {
    rows.iter()
        .map(|r| {
            format!(
                "<tr><th scope=\"row\">{}</th><td data-label=\"The paper\">{}</td>\
                 <td data-label=\"This implementation\">{}</td><td data-label=\"Why\">{}</td></tr>\n",
                escape(&r.topic),
                escape(&r.paper),
                escape(&r.here),
                escape(&r.why)
            )
        })
        .collect()
}
