//! The headless API: [`run_scenario`] takes a
//! [`ScenarioConfig`] and returns a
//! [`ScenarioResult`]. The WebAssembly export `runScenario` is this function
//! on plain JS objects; the field names here are the API.
//!
//! Angles are in degrees and offsets in metres wherever a person reads or
//! writes them; `covariance` is in SI units (N, rad, m).

use crate::analysis::consistency::{Check, RunConsistency};
use crate::analysis::verdict::RunStatus;
use crate::error::Result;
use crate::filter::estimate::standard_deviations;
use crate::filter::estimator::FilterKind;
use crate::model::measurement::INFORMATIVE;
use crate::model::moves::{ContactChange, Move};
use crate::model::state::{PerState, State, KEYS, M, N};
use crate::run::config::ScenarioConfig;
use crate::run::session::{ContactReport, Session};

use serde::Serialize;

/// What `runScenario` returns.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioResult {
    /// Each contact made, in order.
    pub contacts: Vec<ContactResult>,
    /// Every state determined after the last contact, by an estimate that
    /// has not diverged, on readings that agree with the model: `status`
    /// is `"identified"`.
    pub identified: bool,
    /// The first contact after which every state was determined, when the
    /// run is identified.
    pub identified_at: Option<usize>,
    /// `"identified"`, `"undetermined"` (a state is still open when the
    /// run stops), `"inconsistent"` (the mean NIS is more than 100 times
    /// its expected value: wrong units, a bias, R far too small) or
    /// `"diverged"` (the estimate left every physical range, or P is no
    /// covariance by its own scale; the run stops there).
    pub status: RunStatus,
    /// Why, in a sentence.
    pub status_note: String,
    /// Contacts made.
    pub contacts_used: usize,
    /// The estimator the samples went through.
    pub filter: FilterKind,
    /// NEES of the final estimate and NIS of all samples, with their 95%
    /// bounds; `consistent` is false when either falls outside.
    pub consistency: Option<RunConsistency>,
    /// FNV-1a hash of the bits of every estimate and covariance: equal
    /// fingerprints mean bit-for-bit equal runs (natively and in WebAssembly).
    pub fingerprint: String,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// One contact of a run.
pub struct ContactResult {
    /// Its number, from 1.
    pub index: usize,
    #[serde(rename = "move")]
    /// The move that led to it; `None` for the first contact.
    pub change: Option<ContactChange>,
    /// Why the move was made, in words.
    pub reason: String,
    /// +1 before any Turn, −1 after an odd number.
    pub turn_sign: i32,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The true state at this contact (N, °, m); `None` for recorded data.
    pub truth: Option<PerState<f64>>,
    /// The estimate after the contact (N, °, m).
    pub estimate: PerState<f64>,
    /// Its standard deviations (N, °, m).
    pub std: PerState<f64>,
    /// 6×6, SI units, state order F, α, β, γ, y, z.
    pub covariance: [[f64; N]; N],
    /// Per state, whether its σ is within its tolerance.
    pub determined: PerState<bool>,
    /// The linked pairs of undetermined states.
    pub dependencies: Vec<DependencyResult>,
    /// The moves the strategy could choose next.
    pub candidates: Vec<Move>,
    /// √R used for this contact, per channel.
    pub measurement_sigma: [f64; M],
    /// Samples filtered.
    pub samples: usize,
    /// Samples the gate kept out of the update (0 without a `gate`).
    pub gated: usize,
    /// Mean NIS per sample used, with its 95% bounds.
    pub nis: Check,
    /// NEES of the contact's final estimate against the truth.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nees: Option<Check>,
    /// What the contact taught, for the information ledger.
    pub information: Information,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// Per-sample estimates and σ, with `record_trace`.
    pub trace: Option<TraceResult>,
}

/// What one contact taught: the drop in log det P over it (in nats, as the
/// move buttons' predicted gains count them), each state's σ carried in and
/// left after it, and the sample at which a σ came within its tolerance.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Information {
    /// log det P carried in − log det P after; `None` when either is singular.
    pub nats: Option<f64>,
    /// Each state's σ before the contact (N, °, m).
    pub std_before: PerState<f64>,
    /// Each state's σ after it (N, °, m).
    pub std_after: PerState<f64>,
    /// The 1-based sample of this contact after which the state's σ was
    /// first within its tolerance (`None`: not in this contact; with no
    /// traces kept, the contact's last sample stands for when).
    pub crossed_at: PerState<Option<usize>>,
}

impl Information {
    /// The ledger line of a contact.
    pub fn of(c: &ContactReport, tolerance: &State) -> Self {
        let all: Vec<usize> = (0..N).collect();
        let log_det = |m: &crate::model::state::Covariance| crate::run::strategy::log_det(m, &all);
        let (before, after) = (standard_deviations(&c.prior_P), standard_deviations(&c.P));
        let crossed_at = std::array::from_fn(|i| {
            if before[i] <= tolerance[i] || after[i] > tolerance[i] {
                return None;
            }
            Some(c.trace.sd.iter().position(|sd| sd[i] <= tolerance[i]).map_or(c.samples(), |k| k + 1))
        });
        Information {
            nats: log_det(&c.prior_P).zip(log_det(&c.P)).map(|(b, a)| b - a).filter(|v| v.is_finite()),
            std_before: PerState::from_si(&before),
            std_after: PerState::from_si(&after),
            crossed_at: PerState::from_array(crossed_at),
        }
    }
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
/// Two linked undetermined states.
pub struct DependencyResult {
    /// The first state's key.
    pub a: &'static str,
    /// The second state's key.
    pub b: &'static str,
    /// Their correlation coefficient, in [−1, 1].
    pub rho: f64,
}

/// Estimate and standard deviation after every sample, per state.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TraceResult {
    /// The estimate after each sample, per state (N, °, m).
    pub estimate: PerState<Vec<f64>>,
    /// The standard deviation after each sample, per state (N, °, m).
    pub std: PerState<Vec<f64>>,
}

/// Run a scenario to the end.
///
/// ```
/// use contact_ekf::model::presets::Preset;
/// use contact_ekf::run::config::ScenarioConfig;
/// use contact_ekf::run::scenario::run_scenario;
///
/// // The paper's first sequence: Turn, Tilt +26°, Reverse.
/// let config = ScenarioConfig { preset: Some(Preset::PaperSeq1), ..Default::default() };
/// let result = run_scenario(&config).unwrap();
/// assert!(result.identified);
/// assert_eq!(result.contacts_used, 4);
/// // Eq. (15): after the first contact only the sum α + β + γ is seen.
/// let p = result.contacts[0].covariance;
/// assert!((p[1][1] - 0.0203).abs() < 5e-5 && (p[1][2] + 0.0102).abs() < 5e-5);
///
/// // A bad value is an error naming the field; nothing runs.
/// let bad = ScenarioConfig { samples_per_contact: Some(1), ..Default::default() };
/// let e = run_scenario(&bad).unwrap_err();
/// assert_eq!(e.path, "samples_per_contact");
/// ```
pub fn run_scenario(config: &ScenarioConfig) -> Result<ScenarioResult> {
    let setup = config.resolve()?;
    let mut session = Session::new(setup)?;
    session.run()?;
    Ok(ScenarioResult::of(&session, config.record_trace.unwrap_or(false)))
}

impl ScenarioResult {
    /// The result of a session so far.
    pub fn of(session: &Session, with_trace: bool) -> Self {
        let contacts: Vec<ContactResult> =
            session.contacts().iter().map(|c| ContactResult::of(c, session.tolerance(), with_trace)).collect();
        let verdict = session.verdict();
        let identified = verdict.status == RunStatus::Identified;
        let identified_at =
            session.contacts().iter().find(|c| identified && c.classification.identified()).map(|c| c.index);
        ScenarioResult {
            consistency: session.consistency(),
            identified,
            identified_at,
            status: verdict.status,
            status_note: verdict.reason,
            contacts_used: contacts.len(),
            filter: session.filter_kind(),
            contacts,
            fingerprint: fingerprint(session.contacts().iter().flat_map(|c| c.x.iter().chain(c.P.iter()).copied())),
        }
    }
}

/// FNV-1a hash of the bits of `values`, as 16 hex digits: equal
/// fingerprints mean bit-for-bit equal numbers.
pub fn fingerprint(values: impl IntoIterator<Item = f64>) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for byte in v.to_bits().to_le_bytes() {
            hash = (hash ^ byte as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{hash:016x}")
}

fn per_state_columns(rows: &[State]) -> PerState<Vec<f64>> {
    let column = |i: usize| rows.iter().map(|x| x[i] * crate::model::state::TO_USER[i]).collect();
    PerState::from_array(std::array::from_fn(column))
}

impl ContactResult {
    /// A contact's result.
    pub fn of(c: &ContactReport, tolerance: &State, with_trace: bool) -> Self {
        ContactResult {
            index: c.index,
            change: c.change.clone(),
            reason: c.reason.clone(),
            turn_sign: c.turn_sign as i32,
            truth: c.truth.as_ref().map(PerState::from_si),
            estimate: PerState::from_si(&c.x),
            std: PerState::from_si(&standard_deviations(&c.P)),
            covariance: std::array::from_fn(|i| std::array::from_fn(|j| c.P[(i, j)])),
            determined: PerState::from_array(c.classification.determined),
            dependencies: c
                .classification
                .dependencies
                .iter()
                .map(|d| DependencyResult { a: KEYS[d.a], b: KEYS[d.b], rho: d.rho })
                .collect(),
            candidates: c.candidates.clone(),
            measurement_sigma: std::array::from_fn(|i| c.r[i].sqrt()),
            samples: c.samples(),
            gated: c.gated,
            nis: Check::mean_of(c.nis, INFORMATIVE.len(), c.used()),
            nees: c.nees.map(|v| Check::single(v, N)),
            information: Information::of(c, tolerance),
            trace: with_trace
                .then(|| TraceResult { estimate: per_state_columns(&c.trace.x), std: per_state_columns(&c.trace.sd) }),
        }
    }
}

// ---------------------------------------------------------------- validation
