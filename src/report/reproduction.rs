//! The paper's printed numbers beside this implementation's, each with its
//! cause: the *Paper vs this implementation* report. `tests/reproduction.rs`
//! computes the rows and keeps the README's table and the app's dialog equal
//! to them.
#![allow(non_snake_case)]

use crate::error::Result;
use crate::model::eigen::{block_eigen, symmetric_eigen};
use crate::model::measurement::Geometry;
use crate::model::moves::TurnMap;
use crate::model::presets::{Preset, PAPER_EXPERIMENT_FINAL, PAPER_NOISE};
use crate::model::state::{Covariance, PerState, State, ALPHA, BETA, GAMMA, N, SYMBOLS, TO_USER, Y, Z};
use crate::report::print::{minus, paper_rows, power_of_ten, shown};
use crate::run::config::ScenarioConfig;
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

/// The report's rows, computed from runs of the presets (seed 0).
pub fn report() -> Result<Vec<Row>> {
    let row =
        |topic: &str, paper: String, here: String, why: String| Row { topic: topic.to_string(), paper, here, why };
    let seq1 = played(Preset::PaperSeq1, TurnMap::PaperEq11, None, None)?;
    let seq1_fixed = played(Preset::PaperSeq1, TurnMap::FixedForceDirection, None, None)?;
    let seq2 = played(Preset::PaperSeq2, TurnMap::PaperEq11, None, None)?;
    let experiment = played(Preset::Experiment, TurnMap::PaperEq11, None, None)?;
    let loud = played(Preset::PaperSeq1, TurnMap::PaperEq11, Some(0.2), None)?;
    let c = seq1.contacts();
    let first = &c[0];
    let mut rows = Vec::new();

    // Eq. 15.
    let P1 = &first.P;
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
    rows.push(row(
        "Eq. 15: F entry",
        "0.0001".to_string(),
        format!("{} (0.2 N of noise: {})", f4(P1[(0, 0)]), f4(loud.contacts()[0].P[(0, 0)])),
        format!(
            "The paper prints no noise level. The presets use {force_noise} N on the forces, which prints 0.0001; \
             0.2 N prints 0.0002."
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
    let printed = |r: f64| -> Result<Vec<Vec<String>>> {
        let s = played(Preset::PaperSeq1, TurnMap::PaperEq11, None, Some(r))?;
        // Eqs. 15, 17 and 18: the first three contacts.
        // A zero's sign is noise: "−0.0000" reads as 0.0000.
        let rows = s.contacts().iter().take(3).flat_map(|c| paper_rows(&c.P).1);
        Ok(rows
            .map(|row| row.into_iter().map(|v| if v == "-0.0000" { "0.0000".to_string() } else { v }).collect())
            .collect())
    };
    let radii = [0.005, 0.0125, 0.025];
    let prints: Vec<Vec<Vec<String>>> = radii.iter().map(|&r| printed(r)).collect::<Result<_>>()?;
    let same = prints.iter().all(|p| *p == prints[1]);
    rows.push(row(
        "Peg radius r (not printed)",
        "not printed".to_string(),
        format!(
            "12.5 mm; r = 5, 12.5 and 25 mm print {} eqs. 15, 17 and 18 in sequence 1",
            if same { "the same" } else { "different" }
        ),
        if same {
            "r enters only the moment Mx, with the offsets: it moves no number of eqs. 15–18 as printed, so no \
             printed number decides it."
        } else {
            "r enters only the moment Mx, with the offsets, and changes the printed matrices."
        }
        .to_string(),
    ));

    // Eq. 17.
    let eq17 = matrix(&EQ17);
    let ones = State::from([0.0, 1.0, 1.0, 1.0, 0.0, 0.0]);
    let null = eq17 * ones;
    let prior_variance = (10f64).to_radians().powi(2);
    rows.push(row(
        "Eq. 17: after the Turn",
        format!(
            "{}; {}; P·(1, 1, 1) = ({})",
            angle_block(&eq17),
            eigenvalues_text(angle_eigenvalues(&eq17)),
            [null[ALPHA], null[BETA], null[GAMMA]].map(f4).join(", ")
        ),
        format!(
            "paper-eq11: {}; {}. fixed-force-direction: {}; {}",
            angle_block(&c[1].P),
            eigenvalues_text(angle_eigenvalues(&c[1].P)),
            angle_block(&seq1_fixed.contacts()[1].P),
            eigenvalues_text(angle_eigenvalues(&seq1_fixed.contacts()[1].P)),
        ),
        format!(
            "Eq. 17 has the null vector (1, 1, 1) and two non-zero eigenvalues: its contact added no angle \
             information beyond the sum. Its largest, {}, exceeds the prior's {}, which no Kalman update can do. \
             The Turn of eq. 11 (β′ = −β) also observes α − β + γ and leaves one eigenvalue; a Turn that keeps \
             the force direction (α′ = α + 2β, β′ = −β) keeps the sum, stretches P and gives eq. 17's pattern. \
             Both are offered: turn_map \"paper-eq11\" (default) and \"fixed-force-direction\".",
            f4(angle_eigenvalues(&eq17)[0]),
            f4(prior_variance)
        ),
    ));
    let eq18 = matrix(&EQ18);
    rows.push(row(
        "Eq. 18: after the Tilt",
        format!("{}; {}", angle_block(&eq18), eigenvalues_text(angle_eigenvalues(&eq18))),
        format!(
            "paper-eq11: {}. fixed-force-direction: {}",
            angle_block(&c[2].P),
            angle_block(&seq1_fixed.contacts()[2].P)
        ),
        "A Tilt only shifts the sum by the known Δ, so it adds no angle information: with eq. 11, P after the \
         Tilt is P after the Turn. The paper's β variance falls from 0.0170 to 0.0002 here, which the model \
         cannot do with either Turn map."
            .to_string(),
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
    rows.push(row(
        "Eq. 19: after the Reverse (× 10⁻³)",
        format!("asymmetric: {}", asymmetric.join(", ")),
        format!(
            "symmetric; smallest eigenvalue {} × 10⁻³; printed × {}",
            minus(format!("{:.2e}", symmetric_eigen(last).0[N - 1] * 1e3)),
            power_of_ten(paper_rows(last).0)
        ),
        format!(
            "Typos: eq. 19 is not symmetric. Read from its upper triangle its smallest eigenvalue is {} × 10⁻³, \
             from its lower triangle {} × 10⁻³: with either sign choice it is indefinite, no covariance, by more \
             than four-decimal rounding can explain (at most 0.0003 × 10⁻³).",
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
    let sum_sd = (ones.transpose() * P1 * ones)[(0, 0)].sqrt() * TO_USER[ALPHA];
    let truth_sum: f64 = first.truth.map_or(f64::NAN, |t| angles_deg(&t).iter().sum());
    // How far the differences α − β and β − γ are from the paper's.
    let p = PAPER_FIRST_ANGLES;
    let off = ((got[0] - got[1]) - (p[0] - p[1])).abs().max(((got[1] - got[2]) - (p[1] - p[2])).abs());
    rows.push(row(
        "First contact, sequence 1: angle estimates",
        format!("{} (sum {:.2}°)", degrees(PAPER_FIRST_ANGLES), PAPER_FIRST_ANGLES.iter().sum::<f64>()),
        format!("{} (sum {:.2}° ± {:.2}°)", degrees(got), got.iter().sum::<f64>(), sum_sd),
        format!(
            "The paper is inconsistent here. The truth sums to {truth_sum:.0}°, and the filter pins the sum to \
             ±{sum_sd:.2}° (1σ); any first guess moves all three angles by the same amount. No initial guess \
             gives a sum 1° low. The presets' guess (36°, 5°, 3°) keeps the paper's differences α − β and \
             β − γ to {off:.2}°; the sum stays the truth's."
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
    rows.push(row(
        "Experiment: truth at the last contact",
        all_states(&PAPER_EXPERIMENT_LAST_TRUTH.to_si()),
        all_states(&final_truth),
        "Signs: by eq. 13 the Reverse makes γ −12°, yet the paper prints +12° and an estimate of +12.42°; it \
         prints truth β +5° beside an estimate of −5.87°, while the Turn makes β −5°. The paper's z changes \
         from 9.48 to 5.5 mm \"from geometry\", which no move of the model carries: z stays 9.48 mm."
            .to_string(),
    ));

    // Which states each contact determines, and how many contacts.
    rows.push(row(
        "Sequence 1: determined after each contact",
        "1: F, y, z · 2: F, y, z (α, β, γ still unidentified) · 3: + β · 4: all".to_string(),
        format!(
            "paper-eq11: {}. fixed-force-direction: {}",
            determined_by_contact(&seq1),
            determined_by_contact(&seq1_fixed)
        ),
        "By its own eqs. 14, 16 and 11 the Turn already determines β. With the force direction kept, the Turn \
         and the Tilt add nothing on the angles and the Reverse leaves α + β linked."
            .to_string(),
    ));
    rows.push(row(
        "Sequence 1: contacts needed",
        "4".to_string(),
        format!("paper-eq11: {}. fixed-force-direction: {}", identified_after(&seq1), identified_after(&seq1_fixed)),
        "Reproduced with eq. 11.".to_string(),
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
