//! A run told as a lesson, step by step, from its own numbers: the set-up,
//! each move and what it does to the measurement model, each contact and
//! what P learnt from it, and why (which combination of the states the
//! wrench saw), up to *identified*. Nothing here is canned: another truth,
//! noise or move order gives other sentences, each true of its run.
//!
//! The reasons rest on the measurement model (`docs/model.md`): the wrench
//! sees the angles only through θ = α + β + γ (eq. 14, eq. 16 once turned),
//! and the offsets only in Mx, weighted sin θ for y and cos θ for z. A
//! contact's θ, carried through the moves since (each move's map is its own
//! inverse), is a combination of the current angles; an angle is determined
//! when the combinations seen so far isolate it.
#![allow(non_snake_case)]

use crate::analysis::observability::Classification;
use crate::model::moves::{ContactChange, Move, TurnMap};
use crate::model::presets::Preset;
use crate::model::state::{
    Covariance, State, ALPHA, BETA, DISPLAY_UNITS, F, GAMMA, KEYS, N, SYMBOLS, TO_DISPLAY, Y, Z,
};
use crate::report::print::minus;
use crate::run::session::{ContactReport, Session};
use serde::Serialize;

/// The angles, in state order.
const ANGLES: [usize; 3] = [ALPHA, BETA, GAMMA];
/// |ρ| below this no longer links two states (the classification's own test
/// is on the correlation matrix's eigen-directions; this one says "gone").
const UNLINKED: f64 = 0.4;

/// What a step of the lesson shows.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepKind {
    /// Before the first contact: the prior.
    Setup,
    /// A contact has been filtered.
    Contact,
    /// The move about to be made, and what it does to the model.
    Move,
    /// Every state determined.
    Identified,
    /// The run ended with states still undetermined.
    Undetermined,
}

/// One P entry a step names, to print and highlight.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NamedCell {
    /// Row and column in P (state order).
    pub row: usize,
    /// Column.
    pub col: usize,
    /// "σ(β)" on the diagonal, "ρ(α, γ)" off it.
    pub label: String,
    /// The value in the states' display units: "0.12°", "−0.50".
    pub value: String,
    /// P's entry in SI units, four decimals as the paper prints it: "0.0203".
    pub si: String,
}

/// One state a class can predict a contact will determine.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PredictChoice {
    /// The state's key ("beta_deg").
    pub key: &'static str,
    /// Its symbol ("β").
    pub symbol: &'static str,
    /// Whether the contact determined it.
    pub determined: bool,
    /// Why, from the contact's numbers.
    pub reason: String,
}

/// One step of the lesson.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LessonStep {
    /// 1-based.
    pub number: usize,
    /// What the step shows.
    pub kind: StepKind,
    /// "Contact 2 · after the Turn".
    pub title: String,
    /// One to three sentences, from the run's numbers.
    pub text: String,
    /// Contacts filtered when the step is shown (0 before the first).
    pub contacts: usize,
    /// The states the text names, by key.
    pub states: Vec<&'static str>,
    /// The P entries the text names.
    pub cells: Vec<NamedCell>,
    /// The paper's figure and equations the step matches: "Fig. 6 · eqs. 16, 17".
    pub cite: String,
    /// Before a contact: the states still undetermined, each with whether
    /// the contact determines it and why.
    pub predict: Vec<PredictChoice>,
    /// P at this step as a room reads it: σ on the diagonal (display units),
    /// ρ off it, by row.
    pub matrix: Vec<Vec<String>>,
}

/// A run as a lesson.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lesson {
    /// Every step, in order.
    pub steps: Vec<LessonStep>,
}

/// σ of state `i` in its display unit.
fn sigma(P: &Covariance, i: usize) -> f64 {
    P[(i, i)].max(0.0).sqrt() * TO_DISPLAY[i]
}

/// ρ of states `i` and `j`.
fn rho(P: &Covariance, i: usize, j: usize) -> f64 {
    let d = (P[(i, i)] * P[(j, j)]).sqrt();
    if d > 0.0 {
        P[(i, j)] / d
    } else {
        0.0
    }
}

/// A value to three significant digits (no sign on a zero).
fn sig3(v: f64) -> String {
    let a = v.abs();
    let digits = if a >= 100.0 || a == 0.0 {
        0
    } else if a >= 10.0 {
        1
    } else if a >= 1.0 {
        2
    } else {
        (2.0 - a.log10().floor()).min(9.0) as usize
    };
    let text = format!("{v:.digits$}");
    let zero = text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    minus(if zero { text.trim_start_matches('-').to_string() } else { text })
}

/// σ of state `i` with its unit: "8.16°", "0.0123 N".
fn sigma_text(P: &Covariance, i: usize) -> String {
    let unit = DISPLAY_UNITS[i];
    let space = if unit == "°" { "" } else { " " };
    format!("{}{space}{unit}", sig3(sigma(P, i)))
}

/// ρ to two decimals, "−0.50", "0.03".
fn rho_text(r: f64) -> String {
    let text = format!("{r:.2}");
    minus(if text == "-0.00" { "0.00".to_string() } else { text })
}

fn cell(P: &Covariance, i: usize, j: usize) -> NamedCell {
    let (label, value) = if i == j {
        (format!("σ({})", SYMBOLS[i]), sigma_text(P, i))
    } else {
        (format!("ρ({}, {})", SYMBOLS[i], SYMBOLS[j]), rho_text(rho(P, i, j)))
    };
    let si = format!("{:.4}", P[(i, j)]);
    let si = if si.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { "0.0000".to_string() } else { si };
    NamedCell { row: i, col: j, label, value, si: minus(si) }
}

/// `text` with its first letter a capital when it is a Latin one (a
/// sentence may start with a state's symbol, which keeps its case).
fn capitalised(mut text: String) -> String {
    if let Some(first) = text.get_mut(..1) {
        first.make_ascii_uppercase();
    }
    text
}

/// Symbols joined: "α, β and γ".
fn and_list(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => one.to_string(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// A combination of the angles, "α − β + γ"; integer coefficients print
/// bare, others to two decimals.
fn combination(g: &[f64; 3]) -> String {
    let mut out = String::new();
    for (k, &c) in g.iter().enumerate() {
        if c.abs() < 1e-9 {
            continue;
        }
        let sign = if c < 0.0 { "−" } else { "+" };
        if out.is_empty() {
            if c < 0.0 {
                out.push('−');
            }
        } else {
            out.push_str(&format!(" {sign} "));
        }
        let m = c.abs();
        if (m - 1.0).abs() > 1e-9 {
            if (m - m.round()).abs() < 1e-9 {
                out.push_str(&format!("{}", m.round()));
            } else {
                out.push_str(&format!("{m:.2}"));
            }
        }
        out.push_str(SYMBOLS[ANGLES[k]]);
    }
    out
}

/// The linear part of the map from contact 1's state to contact `to`'s
/// (0-based): the moves' maps since, composed.
fn carried(reports: &[ContactReport], to: usize, turn: TurnMap, session: &Session) -> Covariance {
    let mut A = Covariance::identity();
    for c in &reports[1..=to] {
        if let Some(change) = &c.change {
            A = change.map(turn, session.geometry()).T * A;
        }
    }
    A
}

/// What contact `j` saw, counted in the state as it was at contact 1 (the
/// grasp as first held): θ's gradient over (α, β, γ), θ itself, and the
/// weights of y and z in Mx.
struct Seen {
    contact: usize,
    g: [f64; 3],
    theta_deg: f64,
    yz: [f64; 2],
}

fn seen(reports: &[ContactReport], j: usize, turn: TurnMap, session: &Session) -> Seen {
    // x_j = A x_1 + b, so a function of x_j has gradient Aᵀ ∇ over x_1.
    let A = carried(reports, j, turn, session);
    let x = reports[j].x;
    let t = x[ALPHA] + x[BETA] + x[GAMMA];
    let mut e = State::zeros();
    for a in ANGLES {
        e[a] = 1.0;
    }
    let grad = A.transpose() * e;
    // Mx = s F (cos θ (L + z) − sin θ (r − y)): y weighs sin θ, z cos θ.
    let mut w = State::zeros();
    w[Y] = t.sin();
    w[Z] = t.cos();
    let w = A.transpose() * w;
    Seen { contact: j + 1, g: [grad[ALPHA], grad[BETA], grad[GAMMA]], theta_deg: t.to_degrees(), yz: [w[Y], w[Z]] }
}

/// The distinct angle combinations among `seen`, the first contact of each.
fn distinct(seen: &[Seen]) -> Vec<&Seen> {
    let mut out: Vec<&Seen> = Vec::new();
    for s in seen {
        if !out.iter().any(|o| o.g.iter().zip(&s.g).all(|(a, b)| (a - b).abs() < 1e-9)) {
            out.push(s);
        }
    }
    out
}

/// Coefficients `c` with Σ cᵢ gᵢ = `target`, when the combinations span it.
fn isolate(basis: &[&Seen], target: &[f64; 3]) -> Option<Vec<f64>> {
    let m = basis.len();
    // Least squares by the normal equations, Gaussian elimination with pivoting.
    let mut a = vec![vec![0.0; m + 1]; m];
    for r in 0..m {
        for c in 0..m {
            a[r][c] = (0..3).map(|k| basis[r].g[k] * basis[c].g[k]).sum();
        }
        a[r][m] = (0..3).map(|k| basis[r].g[k] * target[k]).sum();
    }
    for col in 0..m {
        let pivot = (col..m).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() < 1e-9 {
            return None;
        }
        a.swap(col, pivot);
        let pivot_row = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (v, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    let c: Vec<f64> = (0..m).map(|r| a[r][m] / a[r][r]).collect();
    let ok = (0..3).all(|k| {
        let v: f64 = (0..m).map(|r| c[r] * basis[r].g[k]).sum();
        (v - target[k]).abs() < 1e-6
    });
    ok.then_some(c)
}

/// "β is half their difference, ½[(α + β + γ) − (α − β + γ)]" when two
/// combinations are known, else the identity written out.
fn identity_text(sym: &str, basis: &[&Seen], c: &[f64]) -> String {
    let used: Vec<(usize, f64)> = c.iter().copied().enumerate().filter(|(_, v)| v.abs() > 1e-9).collect();
    if let [(a, ca), (b, cb)] = used[..] {
        if (ca.abs() - 0.5).abs() < 1e-9 && (cb.abs() - 0.5).abs() < 1e-9 {
            let (p, q) = if ca > 0.0 { (a, b) } else { (b, a) };
            let (op, what) = if ca * cb > 0.0 { ("+", "sum") } else { ("−", "difference") };
            let formula = format!("½[({}) {op} ({})]", combination(&basis[p].g), combination(&basis[q].g));
            // With two combinations named, "their" is plain.
            return if basis.len() == 2 {
                format!("{sym} is half their {what}, {formula}")
            } else {
                format!("{sym} = {formula}")
            };
        }
    }
    let d = [1.0, 2.0, 4.0].into_iter().find(|d| used.iter().all(|(_, v)| ((v * d) - (v * d).round()).abs() < 1e-6));
    let terms: Vec<String> = used
        .iter()
        .enumerate()
        .map(|(n, &(i, v))| {
            let k = v * d.unwrap_or(1.0);
            let sign = if k < 0.0 {
                "− "
            } else if n > 0 {
                "+ "
            } else {
                ""
            };
            let m = k.abs();
            let m = if (m - 1.0).abs() < 1e-6 { String::new() } else { sig3(m) };
            format!("{sign}{m}({})", combination(&basis[i].g))
        })
        .collect();
    match d {
        Some(d) if d > 1.0 => format!("{sym} = ({})/{d}", terms.join(" ")),
        _ => format!("{sym} = {}", terms.join(" ")),
    }
}

/// What a change does to the measurement model, in words.
fn change_effect(change: &ContactChange, turn: TurnMap) -> String {
    let parts: Vec<String> = change
        .0
        .iter()
        .map(|m| match *m {
            Move::Turn => match turn {
                TurnMap::PaperEq11 => {
                    "turning the peg 180° flips the turn sign s and mirrors the grasp: β → −β, y → −y \
                                       (eq. 11), so the wrench follows eq. 16"
                        .to_string()
                }
                TurnMap::FixedForceDirection => {
                    "turning the peg 180° flips s and β while the force keeps its direction: \
                                                 α → α + 2β, β → −β, y → −y"
                        .to_string()
                }
                TurnMap::Geometry => {
                    "turning the peg 180° flips s and β and moves the contact to the peg's other edge: \
                                      α → α + 2β, β → −β, y → −y, z → z − 2rβ"
                        .to_string()
                }
            },
            Move::Tilt { delta_deg } => format!(
                "tilting the end effector by {}° adds a known angle to the contact: α → α {} {}° (eq. 9)",
                minus(format!("{delta_deg:+}")),
                if delta_deg < 0.0 { "−" } else { "+" },
                delta_deg.abs()
            ),
            Move::Reverse => "reversing the sliding direction turns the friction to the other side: γ → −γ".to_string(),
        })
        .collect();
    capitalised(parts.join("; "))
}

/// The paper's figure of contact `k` (1-based), when the run is a preset
/// still on its script.
fn figure(preset: Option<Preset>, scripted: usize, k: usize) -> Option<usize> {
    let p = preset?;
    (k <= scripted + 1).then(|| p.first_figure() + k - 1)
}

/// The paper's printed P after contact `k` of sequence 1 (eqs. 15, 17–19).
fn printed_p(preset: Option<Preset>, scripted: usize, k: usize) -> Option<usize> {
    (preset == Some(Preset::PaperSeq1) && k <= scripted + 1 && (1..=4).contains(&k)).then(|| [15, 17, 18, 19][k - 1])
}

/// The citation of a contact's step: its figure, the measurement equation
/// it follows (14 before a Turn, 16 after an odd number), its printed P.
fn cite(fig: Option<usize>, turned: bool, eq: Option<usize>) -> String {
    let mut parts = Vec::new();
    if let Some(f) = fig {
        parts.push(format!("Fig. {f}"));
    }
    let mut eqs = vec![if turned { 16 } else { 14 }];
    eqs.extend(eq);
    let eqs: Vec<String> = eqs.iter().map(|e| e.to_string()).collect();
    parts.push(format!("eq{} {}", if eqs.len() > 1 { "s." } else { "." }, eqs.join(", ")));
    parts.join(" · ")
}

/// Pairs linked in `c`, as (a, b, ρ).
fn links(c: &Classification) -> Vec<(usize, usize, f64)> {
    c.dependencies.iter().map(|d| (d.a, d.b, d.rho)).collect()
}

/// The lesson of a finished run: `session` played to its end (identified,
/// its script done, or its contact limit). `preset` names the paper's
/// sequence the run follows, for the figure numbers, while its moves were
/// the script's (`scripted` of them).
pub fn lesson(session: &Session, preset: Option<Preset>, scripted: usize) -> Lesson {
    let reports = session.contacts();
    let turn = session.turn_map();
    let tolerance = session.tolerance();
    let prior = session.prior_sigma();
    let P0 = Covariance::from_diagonal(&prior.component_mul(prior));
    let mut steps = Vec::new();
    let push = |steps: &mut Vec<LessonStep>, mut step: LessonStep, P: &Covariance| {
        step.number = steps.len() + 1;
        step.matrix = (0..N).map(|i| (0..N).map(|j| cell(P, i, j).value).collect()).collect();
        steps.push(step);
    };

    // The set-up.
    let all: Vec<usize> = (0..N).collect();
    let prior_list =
        format!("F {}, α, β, γ {}, y, z {}", sigma_text(&P0, F), sigma_text(&P0, ALPHA), sigma_text(&P0, Y));
    let same_angles =
        ANGLES.iter().all(|&a| (prior[a] - prior[ALPHA]).abs() < 1e-12) && (prior[Y] - prior[Z]).abs() < 1e-12;
    let prior_list = if same_angles {
        prior_list
    } else {
        all.iter().map(|&i| format!("{} {}", SYMBOLS[i], sigma_text(&P0, i))).collect::<Vec<_>>().join(", ")
    };
    push(
        &mut steps,
        LessonStep {
            number: 0,
            kind: StepKind::Setup,
            title: "Before the first contact".to_string(),
            text: format!(
                "The robot holds the peg with an unknown grasp error β and offsets y, z, and will touch the surface at an \
                 unknown contact angle α with friction angle γ; F is the contact force. The filter starts from a guess \
                 with σ {prior_list}: P is diagonal, so no state is determined and none is linked. A state counts as \
                 determined once its σ is within its tolerance (α, β, γ {}, y, z {}).",
                sigma_text(&Covariance::from_diagonal(&tolerance.component_mul(tolerance)), ALPHA),
                sigma_text(&Covariance::from_diagonal(&tolerance.component_mul(tolerance)), Y),
            ),
            contacts: 0,
            states: KEYS.to_vec(),
            cells: all.iter().map(|&i| cell(&P0, i, i)).collect(),
            cite: "eqs. 1–5 (the EKF) · eqs. 6–8 (what P says)".to_string(),
            predict: Vec::new(),
            matrix: Vec::new(),
        },
        &P0,
    );

    let mut turned = false;
    for (k, c) in reports.iter().enumerate() {
        let before = if k == 0 { P0 } else { c.prior_P };
        let was = if k == 0 { Classification::of(&P0, tolerance) } else { reports[k - 1].classification.clone() };
        let now = &c.classification;
        if let Some(change) = &c.change {
            turned ^= change.0.iter().filter(|m| **m == Move::Turn).count() % 2 == 1;
        }
        let all_seen: Vec<Seen> = (0..=k).map(|j| seen(reports, j, turn, session)).collect();
        let A = carried(reports, k, turn, session);
        let analysis = analyse(&all_seen, &A, k, &before, c, &was, turn, session.geometry().r);

        // The move step, before the contact: what the move does; the class
        // predicts.
        if let Some(change) = &c.change {
            let open: Vec<usize> = (0..N).filter(|&i| !was.determined[i]).collect();
            push(
                &mut steps,
                LessonStep {
                    number: 0,
                    kind: StepKind::Move,
                    title: minus(format!("Before contact {}: {}", k + 1, change.label())),
                    text: if open.is_empty() {
                        format!(
                            "{}. {} Every state is already determined: the script makes this move anyway.",
                            change_effect(change, turn),
                            analysis.preview
                        )
                    } else {
                        format!(
                            "{}. {} Which of {} will contact {} determine?",
                            change_effect(change, turn),
                            analysis.preview,
                            and_list(&open.iter().map(|&i| SYMBOLS[i]).collect::<Vec<_>>()),
                            k + 1
                        )
                    },
                    contacts: k,
                    states: open.iter().map(|&i| KEYS[i]).collect(),
                    cells: Vec::new(),
                    cite: "eq. 9 (x′ = T x + b, P′ = T P Tᵀ)".to_string()
                        + if change.0.contains(&Move::Turn) { " · eq. 11" } else { "" },
                    predict: open
                        .iter()
                        .map(|&i| PredictChoice {
                            key: KEYS[i],
                            symbol: SYMBOLS[i],
                            determined: now.determined[i],
                            reason: analysis.reasons[i].clone(),
                        })
                        .collect(),
                    matrix: Vec::new(),
                },
                // The screen shows the contact before, finished.
                &reports[k - 1].P,
            );
        }

        let title = match &c.change {
            None => "Contact 1".to_string(),
            Some(change) => minus(format!("Contact {} · after the {}", k + 1, change.label())),
        };
        push(
            &mut steps,
            LessonStep {
                number: 0,
                kind: StepKind::Contact,
                title,
                text: analysis.text,
                contacts: k + 1,
                states: analysis.states.iter().map(|&i| KEYS[i]).collect(),
                cells: analysis.cells,
                cite: cite(figure(preset, scripted, k + 1), turned, printed_p(preset, scripted, k + 1)),
                predict: Vec::new(),
                matrix: Vec::new(),
            },
            &c.P,
        );
    }

    // The end.
    if let Some(last) = reports.last() {
        let P = &last.P;
        let identified = last.classification.identified();
        let sigmas: Vec<String> = (0..N).map(|i| format!("{} ±{}", SYMBOLS[i], sigma_text(P, i))).collect();
        let open: Vec<&str> = (0..N).filter(|&i| !last.classification.determined[i]).map(|i| SYMBOLS[i]).collect();
        let n = reports.len();
        let text = if identified {
            format!(
                "After {n} contact{}, every σ is within its tolerance ({}): P says the grasp and the contact are \
                 identified, and the robot stops.",
                if n == 1 { "" } else { "s" },
                sigmas.join(", ")
            )
        } else {
            format!(
                "After {n} contact{}, {} {} still undetermined ({}): the run ended before P could say everything.",
                if n == 1 { "" } else { "s" },
                and_list(&open),
                if open.len() == 1 { "is" } else { "are" },
                sigmas.join(", ")
            )
        };
        push(
            &mut steps,
            LessonStep {
                number: 0,
                kind: if identified { StepKind::Identified } else { StepKind::Undetermined },
                title: if identified { "Identified".to_string() } else { "Not yet identified".to_string() },
                text,
                contacts: n,
                states: KEYS.to_vec(),
                cells: (0..N).map(|i| cell(P, i, i)).collect(),
                cite: "eqs. 6–8 (what P says)".to_string(),
                predict: Vec::new(),
                matrix: Vec::new(),
            },
            P,
        );
    }
    Lesson { steps }
}

/// What one contact taught, in words and cells.
struct Analysis {
    /// Before the contact, what it will see (without the answer).
    preview: String,
    /// After it: the narration.
    text: String,
    /// Each state's reason for being determined by it or not.
    reasons: Vec<String>,
    states: Vec<usize>,
    cells: Vec<NamedCell>,
}

#[allow(clippy::too_many_arguments)]
fn analyse(
    seen: &[Seen],
    A: &Covariance,
    k: usize,
    before: &Covariance,
    c: &ContactReport,
    was: &Classification,
    turn: TurnMap,
    r: f64,
) -> Analysis {
    let P = &c.P;
    let now = &c.classification;
    let this = &seen[k];
    let earlier = distinct(&seen[..k]);
    let basis = distinct(seen);
    let new_combination = basis.len() > earlier.len();
    let newly: Vec<usize> = (0..N).filter(|&i| now.determined[i] && !was.determined[i]).collect();
    let mut states = newly.clone();
    let mut cells = Vec::new();
    let from_to = |i: usize| format!("σ({}) {} → {}", SYMBOLS[i], sigma_text(before, i), sigma_text(P, i));

    // The model sentence: what this contact's wrench sees.
    let combo = combination(&this.g);
    let model = if k == 0 {
        format!(
            "One contact's wrench sees the three angles only through θ = {combo} (eq. 14: Fy = −F cos θ, Fz = −F sin θ), \
             so the filter learns F and θ = {:.1}° but not how θ splits into α, β and γ",
            this.theta_deg
        )
    } else if new_combination {
        let which: Vec<String> = earlier.iter().map(|s| s.contact.to_string()).collect();
        let what: Vec<String> = earlier.iter().map(|s| combination(&s.g)).collect();
        format!(
            "With the angles as held at contact 1, this contact's wrench sees {combo} where contact{} {} saw {}",
            if which.len() == 1 { "" } else { "s" },
            and_list(&which.iter().map(String::as_str).collect::<Vec<_>>()),
            and_list(&what.iter().map(String::as_str).collect::<Vec<_>>()),
        )
    } else {
        let same = earlier.iter().find(|s| combination(&s.g) == combo).map(|s| s.contact).unwrap_or(1);
        format!(
            "This contact sees {combo} again, as contact {same} did, only shifted by a known angle: it adds no angle \
             information, but the force now meets the peg at θ = {:.1}°",
            this.theta_deg
        )
    };

    // Each state's reason.
    let mut reasons = vec![String::new(); N];
    // Today's angle i as a combination of the angles at contact 1: a row
    // of A (±1 on its own angle while no Turn mixes α with β).
    let target = |a: usize| -> ([f64; 3], String) {
        let i = ANGLES[a];
        let row = [A[(i, ALPHA)], A[(i, BETA)], A[(i, GAMMA)]];
        let own = (0..3).all(|b| if b == a { row[b].abs() == 1.0 } else { row[b] == 0.0 });
        if own {
            let mut e = [0.0; 3];
            e[a] = 1.0;
            (e, SYMBOLS[i].to_string())
        } else {
            (row, format!("{} (today's {})", combination(&row), SYMBOLS[i]))
        }
    };
    let angle_text = |a: usize| -> String {
        let i = ANGLES[a];
        let (t, name) = target(a);
        match isolate(&basis, &t) {
            Some(coeffs) if basis.len() > 1 => identity_text(&name, &basis, &coeffs),
            _ => {
                let linked: Vec<String> = links(now)
                    .iter()
                    .filter(|(p, q, _)| *p == i || *q == i)
                    .map(|&(p, q, rh)| format!("{} (ρ {})", SYMBOLS[if p == i { q } else { p }], rho_text(rh)))
                    .collect();
                if linked.is_empty() {
                    format!("no combination seen so far isolates {name}")
                } else {
                    format!("no combination seen so far isolates {name}: it stays linked to {}", linked.join(", "))
                }
            }
        }
    };
    for (a, &i) in ANGLES.iter().enumerate() {
        let structural = basis.len() > 1 && isolate(&basis, &target(a).0).is_some();
        let numbers = from_to(i);
        reasons[i] = if now.determined[i] && structural {
            format!("{}: {numbers}", angle_text(a))
        } else if now.determined[i] {
            format!("{numbers}, within its tolerance")
        } else if structural {
            format!("{}, but {numbers} is still above its tolerance", angle_text(a))
        } else {
            format!("{}: {numbers}", angle_text(a))
        };
    }
    reasons[F] = format!("the force's length √(Fy² + Fz²) measures F: {}", from_to(F));
    // y and z: the weightings (sin θ, cos θ) of the contacts seen, as
    // directions in the y–z plane.
    let direction = |s: &Seen| s.yz[0].atan2(s.yz[1]).to_degrees();
    let apart = |a: f64, b: f64| {
        let d = (a - b).rem_euclid(180.0);
        d.min(180.0 - d)
    };
    let spread = seen[..k].iter().map(|s| apart(direction(s), direction(this))).fold(0.0, f64::max);
    for i in [Y, Z] {
        let numbers = from_to(i);
        reasons[i] = if k == 0 {
            format!("Mx weighs y by sin θ and z by cos θ: one contact gives one combination of the two, {numbers}")
        } else if now.determined[i] {
            format!(
                "Mx weighs y by sin θ and z by cos θ, and this contact's weighting (θ = {:.1}°) lies {spread:.0}° from \
                 an earlier one's, so y and z separate: {numbers}",
                this.theta_deg
            )
        } else {
            format!(
                "Mx weighs y by sin θ and z by cos θ, and this contact's weighting (θ = {:.1}°) lies at most \
                 {spread:.0}° from the earlier ones': {numbers}",
                this.theta_deg
            )
        };
    }
    if turn == TurnMap::Geometry && c.change.as_ref().is_some_and(|ch| ch.0.contains(&Move::Turn)) {
        reasons[Z].push_str(&format!(" (the Turn also moves z by 2rβ, r = {:.1} mm)", r * 1000.0));
    }

    // The why sentence: the states this contact determined, with the reason.
    let why = if k == 0 {
        let angles: Vec<String> = ANGLES.iter().map(|&a| sigma_text(before, a)).collect();
        let sum = {
            let mut e = State::zeros();
            for a in ANGLES {
                e[a] = 1.0;
            }
            ((e.transpose() * P * e)[(0, 0)].max(0.0).sqrt()).to_degrees()
        };
        let pairs = [(ALPHA, BETA), (ALPHA, GAMMA), (BETA, GAMMA)];
        let rhos: Vec<String> = pairs.iter().map(|&(a, b)| rho_text(rho(P, a, b))).collect();
        for &(a, b) in &pairs {
            cells.push(cell(P, a, b));
        }
        for a in ANGLES {
            cells.push(cell(P, a, a));
        }
        states.extend(ANGLES);
        let after: Vec<String> = ANGLES.iter().map(|&a| sigma_text(P, a)).collect();
        let once = |v: &[String]| if v.iter().all(|t| *t == v[0]) { v[0].clone() } else { v.join(", ") };
        let rhos = if rhos.iter().all(|t| *t == rhos[0]) {
            format!("ρ = {} between each pair", rhos[0])
        } else {
            format!("ρ {} between them", and_list(&rhos.iter().map(String::as_str).collect::<Vec<_>>()))
        };
        let mut s = format!(
            "σ(F) fell from {} to {} and σ of the sum α + β + γ to {}°, but α, β and γ each only from {} to {}, with \
             {rhos}",
            sigma_text(before, F),
            sigma_text(P, F),
            sig3(sum),
            once(&angles),
            once(&after),
        );
        if !now.determined[Y] && !now.determined[Z] {
            s.push_str(&format!(
                "; y and z enter only through the moment arm cos θ·(L + z) − sin θ·(r − y), one combination of the two: \
                 ρ(y, z) = {}",
                rho_text(rho(P, Y, Z))
            ));
            cells.push(cell(P, Y, Z));
            states.extend([Y, Z]);
        }
        s
    } else {
        let mut parts: Vec<String> = Vec::new();
        for &i in &newly {
            cells.push(cell(P, i, i));
            if i == Z && newly.contains(&Y) {
                // y's reason already says why both separated.
                if let Some(last) = parts.last_mut() {
                    last.push_str(&format!(", {}", from_to(Z)));
                }
            } else {
                parts.push(reasons[i].clone());
            }
        }
        // Links that vanished.
        let gone: Vec<String> = links(was)
            .iter()
            .filter(|&&(a, b, _)| rho(P, a, b).abs() < UNLINKED)
            .map(|&(a, b, _)| {
                cells.push(cell(P, a, b));
                format!(
                    "ρ({}, {}) {} → {}",
                    SYMBOLS[a],
                    SYMBOLS[b],
                    rho_text(rho(before, a, b)),
                    rho_text(rho(P, a, b))
                )
            })
            .collect();
        if !gone.is_empty() {
            parts.push(format!("link{} gone: {}", if gone.len() == 1 { "" } else { "s" }, gone.join(", ")));
        }
        if parts.is_empty() && now.identified() {
            parts.push(format!(
                "P already said everything before this contact; it only tightens each σ: {}",
                (1..N).map(from_to).collect::<Vec<_>>().join(", ")
            ));
            states.extend(1..N);
        } else if parts.is_empty() {
            let open: Vec<usize> = (0..N).filter(|&i| !now.determined[i]).collect();
            for &i in &open {
                cells.push(cell(P, i, i));
            }
            states.extend(&open);
            parts.push(format!(
                "no state crossed its tolerance: {}",
                open.iter().map(|&i| from_to(i)).collect::<Vec<_>>().join(", ")
            ));
        }
        capitalised(parts.join("; "))
    };

    // What P concludes now.
    let known: Vec<&str> = (0..N).filter(|&i| now.determined[i]).map(|i| SYMBOLS[i]).collect();
    let linked: Vec<String> =
        links(now).iter().map(|&(a, b, rh)| format!("{}–{} (ρ {})", SYMBOLS[a], SYMBOLS[b], rho_text(rh))).collect();
    let mut verdict = if known.is_empty() {
        "No state is determined yet".to_string()
    } else {
        format!("Determined now: {}", and_list(&known))
    };
    if !linked.is_empty() {
        verdict.push_str(&format!("; still linked: {}", linked.join(", ")));
    }
    for (a, b, _) in links(now) {
        if !cells.iter().any(|x| (x.row, x.col) == (a, b)) {
            cells.push(cell(P, a, b));
        }
    }
    // In state order, once each (no sort: the .wasm has none).
    let states: Vec<usize> = (0..N).filter(|i| states.contains(i)).collect();

    let preview = if k == 0 {
        String::new()
    } else if new_combination {
        format!("The wrench will see the angles as {combo}.")
    } else {
        format!("The wrench will see the angles as {combo} again, shifted by a known angle.")
    };
    Analysis { preview, text: format!("{model}. {why}. {verdict}."), reasons, states, cells }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_print_as_people_write_them() {
        assert_eq!(combination(&[1.0, 1.0, 1.0]), "α + β + γ");
        assert_eq!(combination(&[1.0, -1.0, 1.0]), "α − β + γ");
        assert_eq!(combination(&[-1.0, 2.0, 0.0]), "−α + 2β");
    }

    #[test]
    fn numbers_keep_three_significant_digits_and_no_signed_zero() {
        assert_eq!(sig3(8.16497), "8.16");
        assert_eq!(sig3(0.0123456), "0.0123");
        assert_eq!(sig3(-0.0), "0");
        assert_eq!(rho_text(-0.001), "0.00");
        assert_eq!(rho_text(-0.4999), "−0.50");
    }
}
