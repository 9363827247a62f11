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
use crate::model::state::{Covariance, ALPHA, BETA, DISPLAY_UNITS, F, GAMMA, KEYS, N, SYMBOLS, TO_DISPLAY, Y, Z};
use crate::report::print::minus;
use crate::run::session::{ContactReport, Session};
use serde::Serialize;
use std::fmt::Write;

/// The angles, in state order.
const ANGLES: [usize; 3] = [ALPHA, BETA, GAMMA];
/// The pairs of angles.
const PAIRS: [(usize, usize); 3] = [(ALPHA, BETA), (ALPHA, GAMMA), (BETA, GAMMA)];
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
    /// P at this step as a room reads it: σ on the diagonal (in N, °, mm,
    /// the states' display units, which the numbers leave out), ρ off it,
    /// by row.
    pub matrix: Vec<Vec<String>>,
}

/// A run as a lesson.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lesson {
    /// Every step, in order.
    pub steps: Vec<LessonStep>,
}

// The sentences are written into one `String` each, piece by piece, by the
// few helpers below (each number goes through `fixed`): the .wasm budget.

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

/// `v` to `digits` decimals, as Rust prints it (a hyphen for a minus).
#[inline(never)]
fn fixed(out: &mut String, v: f64, digits: usize) {
    let _ = write!(out, "{v:.digits$}");
}

/// `v` to `digits` decimals as people read it: the minus sign, and no sign
/// on a value that prints as zero.
#[inline(never)]
fn number(out: &mut String, v: f64, digits: usize) {
    let start = out.len();
    fixed(out, v, digits);
    if out[start..].starts_with('-') {
        let zero = out[start + 1..].bytes().all(|c| c == b'0' || c == b'.');
        out.replace_range(start..start + 1, if zero { "" } else { "\u{2212}" });
    }
}

/// A value to three significant digits (no sign on a zero).
#[inline(never)]
fn sig3(out: &mut String, v: f64) {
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
    number(out, v, digits);
}

/// σ of state `i` with its unit: "8.16°", "0.0123 N".
#[inline(never)]
fn sigma_text(out: &mut String, P: &Covariance, i: usize) {
    sig3(out, sigma(P, i));
    let unit = DISPLAY_UNITS[i];
    if unit != "°" {
        out.push(' ');
    }
    put(out, unit);
}

/// ρ to two decimals, "−0.50", "0.03".
fn rho_text(out: &mut String, r: f64) {
    number(out, r, 2);
}

/// P's entry `(i, j)` as a room reads it: σ on the diagonal, ρ off it.
#[inline(never)]
fn value(out: &mut String, P: &Covariance, i: usize, j: usize) {
    if i == j {
        sigma_text(out, P, i);
    } else {
        rho_text(out, rho(P, i, j));
    }
}

/// "σ(β)" or "ρ(α, γ)".
fn label(out: &mut String, i: usize, j: usize) {
    put(out, if i == j { "σ(" } else { "ρ(" });
    put(out, SYMBOLS[i]);
    if i != j {
        put(out, ", ");
        put(out, SYMBOLS[j]);
    }
    out.push(')');
}

/// `s` appended to `out` (one call, not `push_str` inlined at each of the
/// many pieces: the .wasm budget).
#[inline(never)]
fn put(out: &mut String, s: &str) {
    out.push_str(s);
}

/// `s` as a `String` (one copy of the allocation: the .wasm budget).
#[inline(never)]
fn owned(s: &str) -> String {
    s.to_string()
}

/// The text `write` writes.
fn text(write: impl FnOnce(&mut String)) -> String {
    let mut out = String::new();
    write(&mut out);
    out
}

#[inline(never)]
fn cell(P: &Covariance, i: usize, j: usize) -> NamedCell {
    NamedCell {
        row: i,
        col: j,
        label: text(|o| label(o, i, j)),
        value: text(|o| value(o, P, i, j)),
        si: text(|o| number(o, P[(i, j)], 4)),
    }
}

/// P's entry `(i, j)` added to the cells a step names.
#[inline(never)]
fn add(cells: &mut Vec<NamedCell>, P: &Covariance, i: usize, j: usize) {
    cells.push(cell(P, i, j));
}

/// The first letter from `start` on a capital when it is a Latin one (a
/// sentence may start with a state's symbol, which keeps its case).
fn capitalise(out: &mut str, start: usize) {
    if let Some(first) = out.get_mut(start..start + 1) {
        first.make_ascii_uppercase();
    }
}

/// `n` items written by `item`, separated by ", " and the last by `last`:
/// "α, β and γ" with `last` " and ".
#[inline(never)]
fn list(out: &mut String, n: usize, last: &str, item: &mut dyn FnMut(&mut String, usize)) {
    for k in 0..n {
        if k > 0 {
            put(out, if k + 1 == n { last } else { ", " });
        }
        item(out, k);
    }
}

/// States' symbols joined: "α, β and γ".
fn symbols(out: &mut String, states: &[usize]) {
    list(out, states.len(), " and ", &mut |o, k| put(o, SYMBOLS[states[k]]));
}

/// "σ(β) 8.16° → 0.41°".
#[inline(never)]
fn from_to(out: &mut String, before: &Covariance, P: &Covariance, i: usize) {
    label(out, i, i);
    out.push(' ');
    sigma_text(out, before, i);
    put(out, " → ");
    sigma_text(out, P, i);
}

/// A combination of the angles, "α − β + γ"; integer coefficients print
/// bare, others to two decimals.
#[inline(never)]
fn combination(out: &mut String, g: &[f64; 3]) {
    let start = out.len();
    for (k, &c) in g.iter().enumerate() {
        if c.abs() < 1e-9 {
            continue;
        }
        if out.len() > start {
            put(out, if c < 0.0 { " − " } else { " + " });
        } else if c < 0.0 {
            out.push('−');
        }
        let m = c.abs();
        if (m - 1.0).abs() > 1e-9 {
            let whole = (m - m.round()).abs() < 1e-9;
            fixed(out, if whole { m.round() } else { m }, if whole { 0 } else { 2 });
        }
        put(out, SYMBOLS[ANGLES[k]]);
    }
}

/// What contact `contact` (1-based) saw, counted in the state as it was at
/// contact 1 (the grasp as first held): θ's gradient over (α, β, γ), θ
/// itself, and the weights of y and z in Mx.
struct Seen {
    contact: usize,
    g: [f64; 3],
    theta_deg: f64,
    yz: [f64; 2],
}

/// What contact `c` saw, `A` the linear part of the map from contact 1's
/// state to its own (the moves' maps since, composed).
#[inline(never)]
fn seen(A: &Covariance, c: &ContactReport) -> Seen {
    // x_c = A x_1 + b, so a function of x_c has gradient Aᵀ ∇ over x_1:
    // θ = α + β + γ has ∇ 1 on each angle; Mx = s F (cos θ (L + z) −
    // sin θ (r − y)) weighs y by sin θ and z by cos θ.
    let x = c.x;
    let t = x[ALPHA] + x[BETA] + x[GAMMA];
    let (sin, cos) = libm::sincos(t);
    let g = |m: usize| A[(ALPHA, m)] + A[(BETA, m)] + A[(GAMMA, m)];
    let w = |m: usize| A[(Y, m)] * sin + A[(Z, m)] * cos;
    Seen { contact: c.index, g: [g(ALPHA), g(BETA), g(GAMMA)], theta_deg: t.to_degrees(), yz: [w(Y), w(Z)] }
}

/// The distinct angle combinations among `seen`, the first contact of each.
#[inline(never)]
fn distinct(seen: &[Seen]) -> Vec<&Seen> {
    let mut out: Vec<&Seen> = Vec::new();
    for s in seen {
        if !out.iter().any(|o| (0..3).all(|k| (o.g[k] - s.g[k]).abs() < 1e-9)) {
            out.push(s);
        }
    }
    out
}

/// The most distinct combinations there are: the moves' maps of the angles
/// (a Turn, a Reverse, each its own inverse, and the Tilt's shift) make a
/// group of four.
const MAX_BASIS: usize = 4;

fn dot3(u: &[f64; 3], v: &[f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// Coefficients `c` with Σ cᵢ gᵢ = `target`, when the combinations span it.
#[inline(never)]
fn isolate(basis: &[&Seen], target: &[f64; 3]) -> Option<[f64; MAX_BASIS]> {
    let m = basis.len();
    if m > MAX_BASIS {
        return None;
    }
    // Least squares by the normal equations, Gaussian elimination with pivoting.
    let mut a = [[0.0; MAX_BASIS + 1]; MAX_BASIS];
    for r in 0..m {
        for c in 0..m {
            a[r][c] = dot3(&basis[r].g, &basis[c].g);
        }
        a[r][m] = dot3(&basis[r].g, target);
    }
    for col in 0..m {
        // The largest pivot, the last of equal ones.
        let mut pivot = col;
        for x in col + 1..m {
            if a[x][col].abs().total_cmp(&a[pivot][col].abs()).is_ge() {
                pivot = x;
            }
        }
        if a[pivot][col].abs() < 1e-9 {
            return None;
        }
        a.swap(col, pivot);
        let p = a[col];
        for (r, row) in a.iter_mut().enumerate().take(m) {
            if r != col {
                let f = row[col] / p[col];
                for j in col..=m {
                    row[j] -= f * p[j];
                }
            }
        }
    }
    let mut c = [0.0; MAX_BASIS];
    for r in 0..m {
        c[r] = a[r][m] / a[r][r];
    }
    let ok = (0..3).all(|k| {
        let mut v = 0.0;
        for r in 0..m {
            v += c[r] * basis[r].g[k];
        }
        (v - target[k]).abs() < 1e-6
    });
    ok.then_some(c)
}

/// "β is half their difference, ½[(α + β + γ) − (α − β + γ)]" when two
/// combinations are known, else the identity written out.
#[inline(never)]
fn identity_text(out: &mut String, name: &str, basis: &[&Seen], c: &[f64; MAX_BASIS]) {
    let mut used = [(0, 0.0); MAX_BASIS];
    let mut n = 0;
    for (i, &v) in c.iter().enumerate() {
        if v.abs() > 1e-9 {
            used[n] = (i, v);
            n += 1;
        }
    }
    let used = &used[..n];
    put(out, name);
    if let [(a, ca), (b, cb)] = *used {
        if (ca.abs() - 0.5).abs() < 1e-9 && (cb.abs() - 0.5).abs() < 1e-9 {
            let (p, q) = if ca > 0.0 { (a, b) } else { (b, a) };
            let sum = ca * cb > 0.0;
            // With two combinations named, "their" is plain.
            put(
                out,
                match (basis.len() == 2, sum) {
                    (true, true) => " is half their sum, ½[(",
                    (true, false) => " is half their difference, ½[(",
                    _ => " = ½[(",
                },
            );
            combination(out, &basis[p].g);
            put(out, if sum { ") + (" } else { ") − (" });
            combination(out, &basis[q].g);
            put(out, ")]");
            return;
        }
    }
    let d = [1.0, 2.0, 4.0].into_iter().find(|d| used.iter().all(|(_, v)| ((v * d) - (v * d).round()).abs() < 1e-6));
    let over = d.filter(|&d| d > 1.0);
    put(out, if over.is_some() { " = (" } else { " = " });
    for (n, &(i, v)) in used.iter().enumerate() {
        let k = v * d.unwrap_or(1.0);
        put(
            out,
            if k < 0.0 {
                "− "
            } else if n > 0 {
                "+ "
            } else {
                ""
            },
        );
        let m = k.abs();
        if (m - 1.0).abs() >= 1e-6 {
            sig3(out, m);
        }
        out.push('(');
        combination(out, &basis[i].g);
        out.push(')');
        if n + 1 < used.len() {
            out.push(' ');
        }
    }
    if let Some(d) = over {
        put(out, ")/");
        fixed(out, d, 0);
    }
}

/// What a change does to the measurement model, in words.
#[inline(never)]
fn change_effect(out: &mut String, change: &ContactChange, turn: TurnMap) {
    let start = out.len();
    for (n, m) in change.0.iter().enumerate() {
        if n > 0 {
            put(out, "; ");
        }
        match *m {
            Move::Turn => put(
                out,
                match turn {
                    TurnMap::PaperEq11 => {
                        "turning the peg 180° flips the turn sign s and mirrors the grasp: β → −β, y → −y (eq. 11), so \
                     the wrench follows eq. 16"
                    }
                    TurnMap::FixedForceDirection => {
                        "turning the peg 180° flips s and β while the force keeps its direction: α → α + 2β, β → −β, \
                     y → −y"
                    }
                    TurnMap::Geometry => {
                        "turning the peg 180° flips s and β and moves the contact to the peg's other edge: α → α + 2β, \
                     β → −β, y → −y, z → z − 2rβ"
                    }
                },
            ),
            Move::Tilt { delta_deg } => {
                put(out, "tilting the end effector by ");
                put(out, &minus(format!("{delta_deg:+}")));
                put(out, "° adds a known angle to the contact: α → α ");
                put(out, if delta_deg < 0.0 { "− " } else { "+ " });
                let _ = write!(out, "{}", delta_deg.abs());
                put(out, "° (eq. 9)");
            }
            Move::Reverse => put(out, "reversing the sliding direction turns the friction to the other side: γ → −γ"),
        }
    }
    capitalise(out, start);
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
    let mut out = String::new();
    if let Some(f) = fig {
        let _ = write!(out, "Fig. {f} · ");
    }
    put(
        &mut out,
        match (turned, eq.is_some()) {
            (false, false) => "eq. 14",
            (true, false) => "eq. 16",
            (false, true) => "eqs. 14, ",
            (true, true) => "eqs. 16, ",
        },
    );
    if let Some(e) = eq {
        let _ = write!(out, "{e}");
    }
    out
}

/// The keys of the states `named`, in state order.
fn keys(named: [bool; N]) -> Vec<&'static str> {
    (0..N).filter(|&i| named[i]).map(|i| KEYS[i]).collect()
}

/// The states for which `f` holds, in state order.
fn states(f: impl Fn(usize) -> bool) -> Vec<usize> {
    (0..N).filter(|&i| f(i)).collect()
}

/// `step` numbered and with P's matrix, as the lesson's next.
#[inline(never)]
fn push(steps: &mut Vec<LessonStep>, mut step: LessonStep, P: &Covariance) {
    step.number = steps.len() + 1;
    // The units stand in the table's headings (N, °, mm), not in each cell.
    step.matrix = (0..N)
        .map(|i| (0..N).map(|j| text(|o| if i == j { sig3(o, sigma(P, i)) } else { value(o, P, i, j) })).collect())
        .collect();
    steps.push(step);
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

    // The set-up.
    let mut s = String::from(
        "The robot holds the peg with an unknown grasp error β and offsets y, z, and will touch the surface at an \
         unknown contact angle α with friction angle γ; F is the contact force. The filter starts from a guess with \
         σ ",
    );
    let same_angles =
        ANGLES.iter().all(|&a| (prior[a] - prior[ALPHA]).abs() < 1e-12) && (prior[Y] - prior[Z]).abs() < 1e-12;
    let grouped = |s: &mut String, P: &Covariance, with_f: bool| {
        if with_f {
            put(s, "F ");
            sigma_text(s, P, F);
            put(s, ", ");
        }
        put(s, "α, β, γ ");
        sigma_text(s, P, ALPHA);
        put(s, ", y, z ");
        sigma_text(s, P, Y);
    };
    if same_angles {
        grouped(&mut s, &P0, true);
    } else {
        list(&mut s, N, ", ", &mut |s, i| {
            put(s, SYMBOLS[i]);
            s.push(' ');
            sigma_text(s, &P0, i);
        });
    }
    put(
        &mut s,
        ": P is diagonal, so no state is determined and none is linked. A state counts as determined once its σ is \
         within its tolerance (",
    );
    grouped(&mut s, &Covariance::from_diagonal(&tolerance.component_mul(tolerance)), true);
    put(
        &mut s,
        "); two states not yet determined are linked while the data has fixed a combination of them but not each.",
    );
    push(
        &mut steps,
        LessonStep {
            number: 0,
            kind: StepKind::Setup,
            title: owned("Before the first contact"),
            text: s,
            contacts: 0,
            states: KEYS.to_vec(),
            cells: (0..N).map(|i| cell(&P0, i, i)).collect(),
            cite: owned("eqs. 1–5 (the EKF) · eqs. 6–8 (what P says)"),
            predict: Vec::new(),
            matrix: Vec::new(),
        },
        &P0,
    );

    let mut turned = false;
    // The moves made since contact 1, whose map's linear part carries its
    // state to the current contact's.
    let mut since = ContactChange(Vec::new());
    let mut all_seen: Vec<Seen> = Vec::new();
    for (k, c) in reports.iter().enumerate() {
        let before = if k == 0 { P0 } else { c.prior_P };
        let was = if k == 0 { Classification::of(&P0, tolerance) } else { reports[k - 1].classification.clone() };
        let now = &c.classification;
        if let Some(change) = &c.change {
            turned ^= change.0.iter().filter(|m| **m == Move::Turn).count() % 2 == 1;
            since.0.extend_from_slice(&change.0);
        }
        let A = since.map(turn, session.geometry()).T;
        all_seen.push(seen(&A, c));
        let analysis = analyse(&all_seen, &A, k, &before, c, &was, turn, session.geometry().r);

        // The move step, before the contact: what the move does; the class
        // predicts.
        if let Some(change) = &c.change {
            let open = states(|i| !was.determined[i]);
            let mut s = String::new();
            change_effect(&mut s, change, turn);
            put(&mut s, ". ");
            put(&mut s, &analysis.preview);
            if open.is_empty() {
                put(&mut s, " Every state is already determined: the script makes this move anyway.");
            } else if let [one] = open[..] {
                let _ = write!(s, " Will contact {} determine {}?", k + 1, SYMBOLS[one]);
            } else {
                put(&mut s, " Which of ");
                symbols(&mut s, &open);
                let _ = write!(s, " will contact {} determine?", k + 1);
            }
            let cite = if change.0.contains(&Move::Turn) {
                "eq. 9 (x′ = T x + b, P′ = T P Tᵀ) · eq. 11"
            } else {
                "eq. 9 (x′ = T x + b, P′ = T P Tᵀ)"
            };
            push(
                &mut steps,
                LessonStep {
                    number: 0,
                    kind: StepKind::Move,
                    title: minus(format!("Before contact {}: {}", k + 1, change.label())),
                    text: s,
                    contacts: k,
                    states: open.iter().map(|&i| KEYS[i]).collect(),
                    cells: Vec::new(),
                    cite: owned(cite),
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
            None => owned("Contact 1"),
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
                states: keys(analysis.states),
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
        let n = reports.len();
        let mut s = String::new();
        let _ = write!(s, "After {n} contact{}, ", if n == 1 { "" } else { "s" });
        let open = states(|i| !last.classification.determined[i]);
        if identified {
            put(&mut s, "every σ is within its tolerance (σ ");
        } else {
            symbols(&mut s, &open);
            put(&mut s, if open.len() == 1 { " is still undetermined (σ " } else { " are still undetermined (σ " });
        }
        list(&mut s, N, ", ", &mut |s, i| {
            put(s, SYMBOLS[i]);
            s.push(' ');
            sigma_text(s, P, i);
        });
        put(
            &mut s,
            if identified {
                "): P says the grasp and the contact are identified, and the robot stops."
            } else {
                "): the run ended before P could say everything."
            },
        );
        // The states strip reads the last contact's frame: the moves' map
        // (eq. 9) has flipped some signs since contact 1.
        let A = since.map(turn, session.geometry()).T;
        let flipped = states(|i| A[(i, i)] < 0.0);
        if !flipped.is_empty() {
            put(&mut s, " The estimates are the last contact's: ");
            symbols(&mut s, &flipped);
            put(&mut s, if flipped.len() == 1 { " reads" } else { " read" });
            put(&mut s, " with the opposite sign to contact 1's (the moves' map, eq. 9).");
        }
        // Determined is not true: a state P has pinned can still sit far
        // from the truth when the data hold what the model leaves out.
        if let Some(truth) = &last.truth {
            let far =
                states(|i| last.classification.determined[i] && (last.x[i] - truth[i]).abs() > 3.0 * P[(i, i)].sqrt());
            if !far.is_empty() {
                put(&mut s, " Yet ");
                symbols(&mut s, &far);
                put(&mut s, if far.len() == 1 { " lies" } else { " each lie" });
                put(
                    &mut s,
                    " more than 3σ from the truth: P sees the noise, not what the model leaves out (a mismatch).",
                );
            }
        }
        push(
            &mut steps,
            LessonStep {
                number: 0,
                kind: if identified { StepKind::Identified } else { StepKind::Undetermined },
                title: owned(if identified { "Identified" } else { "Not yet identified" }),
                text: s,
                contacts: n,
                states: KEYS.to_vec(),
                cells: (0..N).map(|i| cell(P, i, i)).collect(),
                cite: owned("eqs. 6–8 (what P says)"),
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
    /// The states the narration names.
    states: [bool; N],
    cells: Vec<NamedCell>,
}

/// Whether the prior `P0` (diagonal, from the prior σ) gives the three
/// angles one σ₀, and the angles' σ and ρ in `P` are what knowing their sum
/// exactly leaves of it (eq. 15, σ₀²(I − 𝟙𝟙ᵀ/3): σ₀√(2/3) each and
/// ρ = −½), within 3% of each σ and 0.03 of each ρ.
fn sum_alone(P0: &Covariance, P: &Covariance) -> bool {
    let s0 = sigma(P0, ALPHA);
    ANGLES.iter().all(|&a| {
        (sigma(P0, a) / s0 - 1.0).abs() < 1e-9 && (sigma(P, a) / (s0 * (2.0f64 / 3.0).sqrt()) - 1.0).abs() <= 0.03
    }) && PAIRS.iter().all(|&(a, b)| (rho(P, a, b) + 0.5).abs() <= 0.03)
}

/// `(a − b).rem_euclid(180)` folded to the angle between two lines, without
/// `fmod`: |a − b| ≤ 360, and each subtraction of 180 is exact.
fn apart(a: f64, b: f64) -> f64 {
    let mut d = a - b;
    while d >= 180.0 {
        d -= 180.0;
    }
    while d <= -180.0 {
        d = -(-d - 180.0);
    }
    if d < 0.0 {
        d += 180.0;
    }
    d.min(180.0 - d)
}

#[allow(clippy::too_many_arguments)]
#[inline(never)]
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
    let newly = states(|i| now.determined[i] && !was.determined[i]);
    let mut named = [false; N];
    for &i in &newly {
        named[i] = true;
    }
    let mut cells = Vec::new();
    let combo = text(|o| combination(o, &this.g));

    // Each state's reason.
    let mut reasons = vec![String::new(); N];
    for (a, &i) in ANGLES.iter().enumerate() {
        // Today's angle i as a combination of the angles at contact 1: a row
        // of A (±1 on its own angle while no Turn mixes α with β).
        let row = [A[(i, ALPHA)], A[(i, BETA)], A[(i, GAMMA)]];
        let own = (0..3).all(|b| if b == a { row[b].abs() == 1.0 } else { row[b] == 0.0 });
        let mut t = [0.0; 3];
        let mut name = String::new();
        if own {
            t[a] = 1.0;
            put(&mut name, SYMBOLS[i]);
        } else {
            t = row;
            combination(&mut name, &row);
            let _ = write!(name, " (today's {})", SYMBOLS[i]);
        }
        let coeffs = isolate(&basis, &t).filter(|_| basis.len() > 1);
        let determined = now.determined[i];
        let s = &mut reasons[i];
        if determined && coeffs.is_none() {
            from_to(s, before, P, i);
            put(s, ", within its tolerance");
            continue;
        }
        match &coeffs {
            Some(coeffs) => identity_text(s, &name, &basis, coeffs),
            None => {
                put(s, "no combination seen so far isolates ");
                put(s, &name);
                let mut linked = now.dependencies.iter().filter(|d| d.a == i || d.b == i).peekable();
                if linked.peek().is_some() {
                    put(s, ": it stays linked to ");
                }
                for (n, d) in linked.enumerate() {
                    if n > 0 {
                        put(s, ", ");
                    }
                    put(s, SYMBOLS[if d.a == i { d.b } else { d.a }]);
                    put(s, " (ρ ");
                    rho_text(s, d.rho);
                    s.push(')');
                }
            }
        }
        let still = coeffs.is_some() && !determined;
        put(s, if still { ", but " } else { ": " });
        from_to(s, before, P, i);
        if still {
            put(s, " is still above its tolerance");
        }
    }
    put(&mut reasons[F], "the force's length √(Fy² + Fz²) measures F: ");
    from_to(&mut reasons[F], before, P, F);
    // y and z: the weightings (sin θ, cos θ) of the contacts seen, as
    // directions in the y–z plane.
    let direction = |s: &Seen| libm::atan2(s.yz[0], s.yz[1]).to_degrees();
    let spread = seen[..k].iter().map(|s| apart(direction(s), direction(this))).fold(0.0, f64::max);
    let mirrored = c.change.as_ref().is_some_and(|ch| ch.0.contains(&Move::Turn));
    for i in [Y, Z] {
        let s = &mut reasons[i];
        put(s, "Mx weighs y by sin θ and z by cos θ");
        if k == 0 {
            put(s, ": one contact gives one combination of the two, ");
        } else {
            put(s, ", and this contact's weighting (θ = ");
            fixed(s, this.theta_deg, 1);
            // y and z separate once either is determined; the other may
            // still be above its tolerance.
            let separate = now.determined[Y] || now.determined[Z];
            put(s, if separate { "°) lies " } else { "°) lies at most " });
            fixed(s, spread, 0);
            put(
                s,
                if separate && mirrored {
                    "° from an earlier one's (the Turn mirrors y → −y, which turns the weighting far more than θ \
                     moved), so y and z separate: "
                } else if separate {
                    "° from an earlier one's, so y and z separate: "
                } else {
                    "° from the earlier ones': "
                },
            );
        }
        from_to(s, before, P, i);
        if k > 0 && !now.determined[i] {
            put(s, ", still above its tolerance (no longer linked, not yet determined)");
        }
    }
    if turn == TurnMap::Geometry && c.change.as_ref().is_some_and(|ch| ch.0.contains(&Move::Turn)) {
        put(&mut reasons[Z], " (the Turn also moves z by 2rβ, r = ");
        fixed(&mut reasons[Z], r * 1000.0, 1);
        put(&mut reasons[Z], " mm)");
    }

    // The model sentence: what this contact's wrench sees.
    let mut s = String::new();
    if k == 0 {
        let _ = write!(
            s,
            "One contact's wrench sees the three angles only through θ = {combo} (eq. 14: Fy = −F cos θ, Fz = −F sin \
             θ), so the filter learns F and θ = "
        );
        fixed(&mut s, this.theta_deg, 1);
        put(&mut s, "° but not how θ splits into α, β and γ");
    } else if new_combination {
        let _ = write!(s, "In the angles of contact 1 (before any move flipped them), this contact's wrench sees {combo} where contact");
        put(&mut s, if earlier.len() == 1 { " " } else { "s " });
        list(&mut s, earlier.len(), " and ", &mut |o, n| {
            let _ = write!(o, "{}", earlier[n].contact);
        });
        put(&mut s, " saw ");
        list(&mut s, earlier.len(), " and ", &mut |o, n| combination(o, &earlier[n].g));
    } else {
        let same = earlier.iter().find(|e| text(|o| combination(o, &e.g)) == combo).map_or(1, |e| e.contact);
        let _ = write!(
            s,
            "This contact sees {combo} again, as contact {same} did, only shifted by a known angle: it adds no angle \
             information, but the force now meets the peg at θ = "
        );
        fixed(&mut s, this.theta_deg, 1);
        s.push('°');
    }
    put(&mut s, ". ");

    // The why sentence: the states this contact determined, with the reason.
    if k == 0 {
        let mut sum = 0.0;
        for a in ANGLES {
            let mut column = 0.0;
            for b in ANGLES {
                column += P[(b, a)];
            }
            sum += column;
        }
        let sum = sum.max(0.0).sqrt().to_degrees();
        for (a, b) in PAIRS {
            add(&mut cells, P, a, b);
        }
        for a in ANGLES {
            add(&mut cells, P, a, a);
            named[a] = true;
        }
        // Three values, written once when they print the same.
        let once = |s: &mut String, v: [String; 3]| {
            if v[1] == v[0] && v[2] == v[0] {
                put(s, &v[0]);
            } else {
                list(s, 3, ", ", &mut |s, n| put(s, &v[n]));
            }
        };
        put(&mut s, "σ(F) fell from ");
        sigma_text(&mut s, before, F);
        put(&mut s, " to ");
        sigma_text(&mut s, P, F);
        put(&mut s, " and σ of the sum α + β + γ to ");
        sig3(&mut s, sum);
        put(&mut s, "°, but α, β and γ each only from ");
        once(&mut s, ANGLES.map(|a| text(|o| sigma_text(o, before, a))));
        put(&mut s, " to ");
        once(&mut s, ANGLES.map(|a| text(|o| sigma_text(o, P, a))));
        put(&mut s, ", with ");
        let rhos = PAIRS.map(|(a, b)| text(|o| rho_text(o, rho(P, a, b))));
        if rhos[1] == rhos[0] && rhos[2] == rhos[0] {
            let _ = write!(s, "ρ = {} between each pair", rhos[0]);
        } else {
            put(&mut s, "ρ ");
            list(&mut s, 3, " and ", &mut |s, n| put(s, &rhos[n]));
            put(&mut s, " between them");
        }
        if sum_alone(before, P) {
            put(
                &mut s,
                ", what knowing only their sum leaves (eq. 15, σ₀²(I − 𝟙𝟙ᵀ/3): σ₀√(2/3) each and ρ = −½, as the three \
                 must still add up to it)",
            );
        }
        if !now.determined[Y] && !now.determined[Z] {
            put(
                &mut s,
                "; y and z enter only through the moment arm cos θ·(L + z) − sin θ·(r − y), one combination of the \
                 two: ρ(y, z) = ",
            );
            rho_text(&mut s, rho(P, Y, Z));
            add(&mut cells, P, Y, Z);
            named[Y] = true;
            named[Z] = true;
        }
    } else {
        let start = s.len();
        let part = |s: &mut String| {
            if s.len() > start {
                put(s, "; ");
            }
        };
        for &i in &newly {
            add(&mut cells, P, i, i);
            if i == Z && newly.contains(&Y) {
                // y's reason already says why both separated.
                put(&mut s, ", ");
                from_to(&mut s, before, P, Z);
            } else {
                part(&mut s);
                put(&mut s, &reasons[i]);
            }
        }
        // Links that vanished.
        let mut gone = was.dependencies.iter().filter(|d| rho(P, d.a, d.b).abs() < UNLINKED).peekable();
        if gone.peek().is_some() {
            part(&mut s);
            put(&mut s, "no longer linked: ");
        }
        for (n, d) in gone.enumerate() {
            add(&mut cells, P, d.a, d.b);
            if n > 0 {
                put(&mut s, ", ");
            }
            label(&mut s, d.a, d.b);
            s.push(' ');
            // As the contact before printed it (not as the move carried it).
            rho_text(&mut s, d.rho);
            put(&mut s, " → ");
            rho_text(&mut s, rho(P, d.a, d.b));
        }
        if s.len() == start {
            let open = if now.identified() {
                put(&mut s, "P already said everything before this contact; it only tightens each σ: ");
                states(|i| i > 0)
            } else {
                let open = states(|i| !now.determined[i]);
                for &i in &open {
                    add(&mut cells, P, i, i);
                }
                put(&mut s, "no state crossed its tolerance: ");
                open
            };
            for &i in &open {
                named[i] = true;
            }
            list(&mut s, open.len(), ", ", &mut |s, n| from_to(s, before, P, open[n]));
        }
        capitalise(&mut s, start);
    }
    put(&mut s, ". ");

    // What P concludes now.
    let known = states(|i| now.determined[i]);
    if known.is_empty() {
        put(&mut s, "No state is determined yet");
    } else {
        put(&mut s, "Determined now: ");
        symbols(&mut s, &known);
    }
    for (n, d) in now.dependencies.iter().enumerate() {
        put(&mut s, if n == 0 { "; still linked: " } else { ", " });
        put(&mut s, SYMBOLS[d.a]);
        s.push('–');
        put(&mut s, SYMBOLS[d.b]);
        put(&mut s, " (ρ ");
        rho_text(&mut s, d.rho);
        s.push(')');
        if !cells.iter().any(|x| (x.row, x.col) == (d.a, d.b)) {
            add(&mut cells, P, d.a, d.b);
        }
    }
    s.push('.');

    let preview = if k == 0 {
        String::new()
    } else if new_combination {
        format!("The wrench will see the angles as {combo}.")
    } else {
        format!("The wrench will see the angles as {combo} again, shifted by a known angle.")
    };
    Analysis { preview, text: s, reasons, states: named, cells }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_print_as_people_write_them() {
        let combination = |g: [f64; 3]| text(|o| combination(o, &g));
        assert_eq!(combination([1.0, 1.0, 1.0]), "α + β + γ");
        assert_eq!(combination([1.0, -1.0, 1.0]), "α − β + γ");
        assert_eq!(combination([-1.0, 2.0, 0.0]), "−α + 2β");
    }

    #[test]
    fn numbers_keep_three_significant_digits_and_no_signed_zero() {
        let sig3 = |v: f64| text(|o| sig3(o, v));
        let rho_text = |v: f64| text(|o| rho_text(o, v));
        assert_eq!(sig3(8.16497), "8.16");
        assert_eq!(sig3(0.0123456), "0.0123");
        assert_eq!(sig3(-0.0), "0");
        assert_eq!(rho_text(-0.001), "0.00");
        assert_eq!(rho_text(-0.4999), "−0.50");
    }
}
