//! The contact log: each finished contact's move and reason, its table of
//! estimates, σ, truth and status, P as the paper prints it, its
//! dependencies and consistency checks.

use crate::analysis::consistency::Check;
use crate::filter::estimate::standard_deviations;
use crate::model::moves::Move;
use crate::model::presets::PAPER_EXPERIMENT_FINAL;
use crate::model::state::{State, DISPLAY_UNITS, N, SYMBOLS};
use crate::report::print::{minus, paper_rows, power_of_ten, shown};
use crate::run::scenario::ContactResult;
use crate::run::session::{ContactReport, Session};
use serde::Serialize;

/// One contact of the log.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogEntry {
    /// "Contact 2 — Turn 180°".
    pub title: String,
    /// The move that led to it ("Turn 180°"), `None` for the first contact.
    pub move_label: Option<String>,
    /// Why the move was made, in words.
    pub reason: String,
    /// The table: a header row, then estimate, σ, truth, status (and the
    /// paper's final estimates after the experiment's last contact).
    pub header: Vec<String>,
    /// Its rows, as printed.
    pub rows: Vec<Vec<String>>,
    /// P as the paper prints it, as a text block.
    pub p_text: String,
    /// "Dependencies: α–β (ρ −0.50), …. Moves that would help next: …".
    pub notes: String,
    /// "Consistency (95% bounds): NEES …, NIS …."
    pub checks: String,
    /// The contact as `runScenario` reports it.
    pub result: ContactResult,
}

/// Every finished contact of `session`, for the contact log; `experiment`:
/// the run is the paper's experiment, whose final estimates the last
/// contact's table adds.
pub fn log(session: &Session, experiment: bool) -> Vec<LogEntry> {
    let contacts = session.contacts();
    let header: Vec<String> = std::iter::once(String::new())
        .chain((0..N).map(|i| format!("{} ({})", SYMBOLS[i], DISPLAY_UNITS[i])))
        .collect();
    contacts
        .iter()
        .map(|c| {
            let row = |name: &str, values: &State| {
                std::iter::once(name.to_string()).chain((0..N).map(|i| shown(i, values[i]))).collect::<Vec<_>>()
            };
            let mut rows = vec![row("estimate", &c.x), row("σ", &standard_deviations(&c.P))];
            rows.extend(c.truth.map(|t| row("truth", &t)));
            rows.push(
                std::iter::once("status".to_string())
                    .chain(
                        c.classification.determined.iter().map(|&d| if d { "determined" } else { "open" }.to_string()),
                    )
                    .collect(),
            );
            let last = c.index == contacts.len();
            if last && experiment {
                rows.push(row("paper’s final", &PAPER_EXPERIMENT_FINAL.to_si()));
            }
            let (k, p_rows) = paper_rows(&c.P);
            let factor = if k == 0 { String::new() } else { format!("  × {}", power_of_ten(k)) };
            let mut p_text = format!("P{factor}\n{}\n", SYMBOLS.iter().map(|s| format!("{s:>9}")).collect::<String>());
            let printed: Vec<String> =
                p_rows.iter().map(|r| r.iter().map(|v| format!("{:>9}", minus(v.as_str()))).collect()).collect();
            p_text.push_str(&printed.join("\n"));
            let deps = dependency_text(c);
            let mut notes = if deps.is_empty() { String::new() } else { format!("Dependencies: {deps}. ") };
            notes.push_str(&if c.candidates.is_empty() {
                "Everything determined.".to_string()
            } else {
                format!("Moves that would help next: {}.", labels(&c.candidates))
            });
            let result = ContactResult::of(c, session.tolerance(), false);
            let checks: Vec<String> =
                result.nees.iter().map(|k| check_text("NEES", k)).chain([check_text("NIS", &result.nis)]).collect();
            let move_label = c.change.as_ref().map(|ch| minus(ch.label()));
            LogEntry {
                title: format!("Contact {} — {}", c.index, move_label.as_deref().unwrap_or("First contact")),
                move_label,
                reason: minus(c.reason.as_str()),
                header: header.clone(),
                rows,
                p_text,
                notes,
                checks: format!("Consistency (95% bounds): {}.", checks.join(", ")),
                result,
            }
        })
        .collect()
}

/// A check with its bounds: "NIS 1.01 ∈ [0.96, 1.04]".
pub fn check_text(name: &str, c: &Check) -> String {
    format!("{name} {:.2} {} [{:.2}, {:.2}]", c.value, if c.within { '∈' } else { '∉' }, c.low, c.high)
}

/// The dependencies P shows after a contact: "α–β (ρ −0.50), …".
pub fn dependency_text(c: &ContactReport) -> String {
    c.classification
        .dependencies
        .iter()
        .map(|d| format!("{}–{} (ρ {})", SYMBOLS[d.a], SYMBOLS[d.b], minus(format!("{:.2}", d.rho))))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Moves' labels in a list.
pub fn labels(moves: &[Move]) -> String {
    minus(moves.iter().map(Move::label).collect::<Vec<_>>().join(", "))
}
