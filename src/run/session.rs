//! A run of the method, contact by contact: the truth (when simulated), the
//! estimate and its covariance, the contacts made so far, and the per-sample
//! traces. A page animates it a few samples at a time with [`Session::step`];
//! a script runs it to the end with [`Session::run`].
//!
//! Every method that fails leaves the session as it was.
#![allow(non_snake_case)]

use crate::analysis::consistency::{nees, Check, RunConsistency};
use crate::analysis::observability::Classification;
use crate::analysis::verdict::{verdict, RunStatus, Verdict};
use crate::error::{Error, Kind, Result};
use crate::filter::batch::BatchContact;
use crate::filter::estimate::{variance_from_samples, CovarianceUpdate, Estimate};
use crate::filter::estimator::{Estimator, FilterKind};
use crate::filter::ukf::UkfParams;
use crate::model::eigen::positive_semi_definite;
use crate::model::measurement::Geometry;
use crate::model::measurement::INFORMATIVE;
use crate::model::moves::{ContactChange, Move, TurnMap};
use crate::model::simulate::Simulator;
use crate::model::state::{Covariance, State, Wrench, ALPHA, N, SYMBOLS, TO_USER};
use crate::run::strategy::{predicted_gains, Choice, Context, Strategy};

/// Where each contact's samples come from.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per session
pub enum Data {
    /// Simulated from a truth that the moves carry along.
    Simulated {
        /// The simulator of the readings.
        sim: Simulator,
        /// The true state of the current contact, in SI units.
        truth: State,
    },
    /// Recorded wrenches, one list per contact; there is no truth.
    Recorded {
        /// Each contact's readings (N, N·m).
        contacts: Vec<Vec<Wrench>>,
    },
}

/// A validated configuration, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The peg radius and the sensor-to-contact distance.
    pub geometry: Geometry,
    /// The first guess, in SI units.
    pub initial: State,
    /// The prior standard deviations, in SI units.
    pub prior_sigma: State,
    /// Standard deviations at or below which a state is determined.
    pub tolerance: State,
    /// `R = diag(σ²)` when given; otherwise R comes from each contact's data.
    pub measurement_sigma: Option<Wrench>,
    /// How P is updated.
    pub form: CovarianceUpdate,
    /// The estimator the samples go through.
    pub filter: FilterKind,
    /// The UKF's scaling.
    pub ukf: UkfParams,
    /// How a Turn carries α.
    pub turn_map: TurnMap,
    /// How the next move is chosen.
    pub strategy: Strategy,
    /// The most contacts of the run.
    pub max_contacts: usize,
    /// Magnitude of the random strategy's tilt, in degrees.
    pub tilt_deg: f64,
    /// The time between samples, in s.
    pub sample_period_s: f64,
    /// Where the readings come from.
    pub data: Data,
    /// Keep the estimate and σ after every sample.
    pub record_trace: bool,
    /// A sample whose NIS exceeds this is not used to update (the `gate`
    /// probability's χ² quantile); `None`: every sample is used.
    pub gate_nis: Option<f64>,
}

impl Setup {
    /// The work of the run's first `contacts` contacts, in EKF samples
    /// ([`FilterKind::work`]).
    pub fn work(&self, contacts: usize) -> u64 {
        match &self.data {
            Data::Simulated { sim, .. } => self.filter.work(std::iter::repeat_n(sim.samples_per_contact, contacts)),
            Data::Recorded { contacts: recorded } => self.filter.work(recorded.iter().take(contacts).map(Vec::len)),
        }
    }
}

/// Estimate and standard deviation after every sample of one contact.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// The estimate after each sample, in SI units.
    pub x: Vec<State>,
    /// The standard deviation after each sample, in SI units.
    pub sd: Vec<State>,
}

impl Trace {
    fn with_capacity(n: usize) -> Self {
        Trace { x: Vec::with_capacity(n), sd: Vec::with_capacity(n) }
    }

    fn push(&mut self, filter: &Estimator) {
        self.x.push(filter.x());
        self.sd.push(filter.sd());
    }
}

fn busy() -> Error {
    Error::new(Kind::State, "", "finish filtering the current contact first")
}

/// Smallest eigenvalue of P scaled by its own diagonal (`Pᵢⱼ / √(PᵢᵢPⱼⱼ)`,
/// a correlation matrix) that still counts as ≥ 0: rounding leaves a healthy
/// run's near −1e-15, even at correlations of −0.9999.
pub const PSD_TOLERANCE: f64 = 1e-9;

/// P after a contact must be a covariance: every variance positive and the
/// matrix scaled by its own diagonal positive semi-definite. (Scaled by the
/// prior instead, a P whose variances have shrunk a millionfold hides an
/// indefinite block.) A P that is not says that rounding has eaten the
/// information (data far from the model), so the run stops with an error
/// rather than count it as knowledge.
pub fn check_covariance(P: &Covariance) -> Result<()> {
    let why = match (0..N).find(|&i| P[(i, i)].is_nan() || P[(i, i)] <= 0.0) {
        Some(i) => format!("the variance of {} is {:.3e}", SYMBOLS[i], P[(i, i)]),
        None => {
            let sd = State::from_fn(|i, _| P[(i, i)].sqrt());
            match positive_semi_definite(P, &sd, PSD_TOLERANCE) {
                Ok(()) => return Ok(()),
                Err(smallest) => format!("smallest eigenvalue of P scaled by its own diagonal: {smallest:.3e}"),
            }
        }
    };
    Err(Error::new(
        Kind::Numerical,
        "",
        format!(
            "P is no longer a covariance ({why}): the readings are too far from the model for the filter \
             (check the units, a sensor bias, R)"
        ),
    ))
}

/// The consistency of a run whose finished contacts are `contacts`: NEES of
/// the last, NIS pooled over every sample they used; `None` for none.
pub fn consistency_of(contacts: &[ContactReport]) -> Option<RunConsistency> {
    let last = contacts.last()?;
    let samples: usize = contacts.iter().map(ContactReport::used).sum();
    let nis_sum: f64 = contacts.iter().map(|c| c.nis * c.used() as f64).sum();
    let nis = Check::mean_of(nis_sum / samples.max(1) as f64, INFORMATIVE.len(), samples);
    let nees = last.nees.map(|v| Check::single(v, N));
    Some(RunConsistency { nees, nis, consistent: nis.within && nees.is_none_or(|c| c.within) })
}

/// What one finished contact taught the filter.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactReport {
    /// 1-based.
    pub index: usize,
    /// The change that led to this contact (`None` for the first).
    pub change: Option<ContactChange>,
    /// Why that change was made.
    pub reason: String,
    /// The change was chosen by hand, not by the strategy.
    pub by_hand: bool,
    /// +1 before any Turn, −1 after an odd number.
    pub turn_sign: f64,
    /// The true state, in SI units; `None` for recorded data.
    pub truth: Option<State>,
    /// Estimate and covariance carried into the contact (`T x + b`, `T P Tᵀ`).
    pub prior_x: State,
    /// P at the start of the contact.
    pub prior_P: Covariance,
    /// The estimate after the contact, in SI units.
    pub x: State,
    /// Its covariance, in SI units.
    pub P: Covariance,
    /// What P says after the contact.
    pub classification: Classification,
    /// The moves that would excite a state this contact left undetermined.
    pub candidates: Vec<Move>,
    /// The measurement variances used (diagonal of R).
    pub r: Wrench,
    /// The wrench readings the contact was filtered on.
    pub readings: Vec<Wrench>,
    /// Mean NIS per sample used over the contact (see [`crate::analysis::consistency`]).
    pub nis: f64,
    /// Samples the gate kept out of the update (their NIS past its limit).
    pub gated: usize,
    /// NEES of the final estimate against the truth, when there is one.
    pub nees: Option<f64>,
    /// Estimate and σ after every sample (empty unless traces are recorded).
    pub trace: Trace,
}

impl ContactReport {
    /// Samples the contact was filtered on.
    pub fn samples(&self) -> usize {
        self.readings.len()
    }

    /// Samples that updated the estimate: all but those gated.
    pub fn used(&self) -> usize {
        self.readings.len() - self.gated
    }
}

/// The contact being filtered.
#[derive(Clone, Debug, PartialEq)]
pub struct Active {
    /// 1-based.
    pub index: usize,
    /// The change that led to the contact; `None` for the first.
    pub change: Option<ContactChange>,
    /// Why it was made, in words.
    pub reason: String,
    /// Whether a person chose it rather than the strategy.
    pub by_hand: bool,
    /// The true state at the contact, in SI units; `None` for recorded data.
    pub truth: Option<State>,
    /// Estimate and covariance carried into the contact.
    pub prior: Estimate,
    filter: Estimator,
    /// The readings (N, N·m).
    pub samples: Vec<Wrench>,
    /// The measurement variances of the channels (N², N²·m²).
    pub r: Wrench,
    /// Samples filtered so far.
    pub next: usize,
    nis_sum: f64,
    /// Samples gated so far.
    pub gated: usize,
    /// The estimates and σ after each sample.
    pub trace: Trace,
}

#[derive(Clone, Debug, PartialEq)]
/// A run of the method, contact by contact and sample by sample.
pub struct Session {
    geometry: Geometry,
    tolerance: State,
    measurement_sigma: Option<Wrench>,
    max_contacts: usize,
    tilt_deg: f64,
    sample_period_s: f64,
    prior_sigma: State,
    record_trace: bool,
    gate_nis: Option<f64>,
    estimate: Estimate,
    filter: FilterKind,
    ukf: UkfParams,
    turn_map: TurnMap,
    turn_sign: f64,
    data: Data,
    strategy: Strategy,
    contacts: Vec<ContactReport>,
    active: Option<Active>,
}

impl Session {
    /// A session with its first contact made and ready to filter.
    pub fn new(setup: Setup) -> Result<Self> {
        let P = Covariance::from_diagonal(&setup.prior_sigma.component_mul(&setup.prior_sigma));
        let mut session = Session {
            geometry: setup.geometry,
            tolerance: setup.tolerance,
            measurement_sigma: setup.measurement_sigma,
            max_contacts: setup.max_contacts,
            tilt_deg: setup.tilt_deg,
            sample_period_s: setup.sample_period_s,
            prior_sigma: setup.prior_sigma,
            record_trace: setup.record_trace,
            gate_nis: setup.gate_nis,
            estimate: Estimate { x: setup.initial, P, form: setup.form },
            filter: setup.filter,
            ukf: setup.ukf,
            turn_map: setup.turn_map,
            turn_sign: 1.0,
            data: setup.data,
            strategy: setup.strategy,
            contacts: Vec::new(),
            active: None,
        };
        session.begin(None, "first contact: every uncertainty unknown".to_string(), false)?;
        Ok(session)
    }

    /// The peg radius and the sensor-to-contact distance.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The time between samples, in s.
    pub fn sample_period_s(&self) -> f64 {
        self.sample_period_s
    }

    /// The tolerances, in SI units.
    pub fn tolerance(&self) -> &State {
        &self.tolerance
    }

    /// The prior standard deviations of the first contact.
    pub fn prior_sigma(&self) -> &State {
        &self.prior_sigma
    }

    /// The most contacts of the run.
    pub fn max_contacts(&self) -> usize {
        self.max_contacts
    }

    /// What the current P says (mid-contact while filtering), and the moves
    /// that would excite what it leaves undetermined.
    pub fn classification(&self) -> (Classification, Vec<Move>) {
        let estimate = self.filter();
        let c = Classification::of(&estimate.P, &self.tolerance);
        let candidates = c.candidates(estimate.x[ALPHA] * TO_USER[ALPHA], self.tilt_deg);
        (c, candidates)
    }

    /// Whether the strategy would make another contact now.
    pub fn can_advance(&self) -> bool {
        self.next_choice().is_ok_and(|c| c.is_some())
    }

    /// The tilt a hand-chosen "Tilt α" makes now: the configured magnitude,
    /// signed to keep the estimated α in band.
    pub fn tilt_now(&self) -> Option<f64> {
        crate::analysis::observability::tilt_sign(self.filter().x[ALPHA] * TO_USER[ALPHA], self.tilt_deg)
    }

    /// The contacts filtered to the end.
    pub fn contacts(&self) -> &[ContactReport] {
        &self.contacts
    }

    /// The current estimate and covariance (mid-contact while filtering).
    pub fn filter(&self) -> Estimate {
        self.active.as_ref().map_or(self.estimate, |a| a.filter.estimate())
    }

    /// How a Turn carries α in this run.
    pub fn turn_map(&self) -> TurnMap {
        self.turn_map
    }

    /// +1 before any Turn, −1 after an odd number.
    pub fn turn_sign(&self) -> f64 {
        self.turn_sign
    }

    /// The true state of the current contact, when simulated.
    pub fn truth(&self) -> Option<&State> {
        match &self.data {
            Data::Simulated { truth, .. } => Some(truth),
            Data::Recorded { .. } => None,
        }
    }

    /// Each contact made so far, the one being filtered last: the change
    /// that led to it (none for the first) and whether it was chosen by hand.
    pub fn changes(&self) -> impl Iterator<Item = (Option<&ContactChange>, bool)> {
        let finished = self.contacts.iter().map(|c| (c.change.as_ref(), c.by_hand));
        finished.chain(self.active.as_ref().map(|a| (a.change.as_ref(), a.by_hand)))
    }

    /// The contact being filtered, if one is.
    pub fn active(&self) -> Option<&Active> {
        self.active.as_ref()
    }

    /// Every state determined after the last finished contact, by an
    /// estimate that has not diverged, on readings that agree with the
    /// model ([`Session::verdict`]).
    pub fn identified(&self) -> bool {
        self.verdict().status == RunStatus::Identified
    }

    /// What the run amounts to after its last finished contact.
    pub fn verdict(&self) -> Verdict {
        match (self.contacts.last(), self.consistency()) {
            (Some(last), Some(c)) => verdict(&last.x, last.classification.identified(), c.nis.value, INFORMATIVE.len()),
            _ => Verdict { status: RunStatus::Undetermined, reason: "No contact is finished yet".to_string() },
        }
    }

    /// Filter up to `n` samples of the active contact; returns how many were
    /// filtered. The contact's report is made when its last sample is in.
    /// On an error nothing is kept: the session is as it was before the call.
    pub fn step(&mut self, n: usize) -> Result<usize> {
        let Some(active) = self.active.as_mut() else {
            return Ok(0);
        };
        let (filter, next, nis_sum, gated, traced) =
            (active.filter.clone(), active.next, active.nis_sum, active.gated, active.trace.x.len());
        let undo = |active: &mut Active| {
            active.filter = filter;
            active.next = next;
            active.nis_sum = nis_sum;
            active.gated = gated;
            active.trace.x.truncate(traced);
            active.trace.sd.truncate(traced);
        };
        let end = active.samples.len().min(next.saturating_add(n));
        for k in next..end {
            // With a gate, the filter before the sample, to take it back.
            let before = self.gate_nis.map(|_| active.filter.clone());
            match active.filter.update(&active.samples[k], &active.r, self.turn_sign, &self.geometry) {
                Ok(nis) => match (self.gate_nis, before) {
                    (Some(limit), Some(before)) if nis.is_nan() || nis > limit => {
                        active.filter = before;
                        active.gated += 1;
                    }
                    _ => active.nis_sum += nis,
                },
                Err(e) => {
                    let e = Error::from(e).context(&format!("contact {}, sample {}", active.index, k + 1));
                    undo(active);
                    return Err(e);
                }
            }
            if self.record_trace {
                active.trace.push(&active.filter);
            }
            active.next = k + 1;
        }
        if active.next == active.samples.len() {
            let estimate = active.filter.estimate();
            if let Err(e) = check_covariance(&estimate.P) {
                let e = e.context(&format!("contact {}", active.index));
                undo(active);
                return Err(e);
            }
            self.finish_contact();
        }
        Ok(end - next)
    }

    /// Filter the rest of the active contact, then let the strategy choose and
    /// make contacts until it has nothing left to do.
    pub fn run(&mut self) -> Result<()> {
        loop {
            self.step(usize::MAX)?;
            if !self.advance()? {
                return Ok(());
            }
        }
    }

    /// What the strategy would do next, on a copy of it: the copy after the
    /// choice, and the choice. `None` when it would make no contact.
    fn next_choice(&self) -> Result<Option<(Strategy, Choice)>> {
        if self.active.is_some() || self.contacts.len() >= self.max_contacts {
            return Ok(None);
        }
        // A diverged filter would choose its moves on nonsense: the run stops.
        if self.verdict().status == RunStatus::Diverged {
            return Ok(None);
        }
        let Some(last) = self.contacts.last() else { return Ok(None) };
        let mut strategy = self.strategy.clone();
        Ok(strategy.choose(&self.context(last))?.map(|choice| (strategy, choice)))
    }

    /// What a strategy sees after the contact `last`.
    fn context<'a>(&'a self, last: &'a ContactReport) -> Context<'a> {
        Context {
            x: &last.x,
            P: &last.P,
            form: self.estimate.form,
            turn_map: self.turn_map,
            r: &last.r,
            samples: last.samples(),
            turn_sign: last.turn_sign,
            geometry: &self.geometry,
            prior_sigma: &self.prior_sigma,
            classification: &last.classification,
            candidates: &last.candidates,
        }
    }

    /// The greedy strategy's predicted gain for each candidate change after
    /// the last contact (empty while a contact is being filtered).
    pub fn predicted_gains(&self) -> Vec<(ContactChange, f64)> {
        match (&self.active, self.contacts.last()) {
            (None, Some(last)) => predicted_gains(&self.context(last)),
            _ => Vec::new(),
        }
    }

    /// How the next move is chosen.
    pub fn strategy(&self) -> &Strategy {
        &self.strategy
    }

    /// The consistency of the run so far: NEES of the last contact, NIS
    /// pooled over every sample filtered.
    pub fn consistency(&self) -> Option<RunConsistency> {
        consistency_of(&self.contacts)
    }

    /// Let the strategy choose the next contact and make it. `Ok(false)` when
    /// it chooses none (identified, script done, or contact limit reached).
    pub fn advance(&mut self) -> Result<bool> {
        if self.active.is_some() {
            return Err(busy());
        }
        let position = self.strategy.script_position();
        let Some((strategy, choice)) = self.next_choice()? else {
            return Ok(false);
        };
        self.begin(Some(choice.change), choice.reason, false).map_err(|e| match position {
            Some(i) => e.context(&format!("moves[{i}]")),
            None => e,
        })?;
        self.strategy = strategy;
        Ok(true)
    }

    /// Make the next contact with a change chosen by hand.
    pub fn apply(&mut self, change: ContactChange) -> Result<()> {
        if self.active.is_some() {
            return Err(busy());
        }
        self.begin(Some(change), "chosen by hand".to_string(), true)
    }

    /// Make again a change a run made before: through the strategy when it
    /// would choose that change (so it keeps its state and its reason), else
    /// by hand.
    pub fn redo(&mut self, change: ContactChange) -> Result<()> {
        match self.next_choice()? {
            Some((strategy, choice)) if choice.change == change => {
                self.begin(Some(choice.change), choice.reason, false)?;
                self.strategy = strategy;
                Ok(())
            }
            _ => self.apply(change),
        }
    }

    fn begin(&mut self, change: Option<ContactChange>, reason: String, by_hand: bool) -> Result<()> {
        if self.contacts.len() >= self.max_contacts {
            return Err(Error::new(Kind::State, "", format!("max_contacts ({}) reached", self.max_contacts)));
        }
        let index = self.contacts.len() + 1;
        let mut estimate = self.estimate;
        let mut turn_sign = self.turn_sign;
        // Only the simulator and its truth change; recorded data is read in place.
        let mut simulated = match &self.data {
            Data::Simulated { sim, truth } => Some((sim.clone(), *truth)),
            Data::Recorded { .. } => None,
        };
        if let Some(change) = &change {
            let map = change.map(self.turn_map, &self.geometry);
            estimate.x = map.state(&estimate.x);
            estimate.P = map.covariance(&estimate.P);
            turn_sign *= map.sign_factor;
            let (alpha, whose) = match &mut simulated {
                Some((_, truth)) => {
                    *truth = map.state(truth);
                    (truth[ALPHA], "true")
                }
                None => (estimate.x[ALPHA], "estimated"),
            };
            let alpha_deg = alpha * TO_USER[ALPHA];
            if !(alpha_deg > 0.0 && alpha_deg < 90.0) {
                return Err(Error::new(
                    Kind::State,
                    "",
                    format!(
                        "{} takes the {whose} contact angle α to {alpha_deg:.1}°, outside (0°, 90°)",
                        change.label()
                    ),
                ));
            }
        }
        let (samples, truth) = match &mut simulated {
            Some((sim, truth)) => (sim.contact(truth, turn_sign), Some(*truth)),
            None => {
                let recorded = match &self.data {
                    Data::Recorded { contacts } => contacts.get(index - 1),
                    Data::Simulated { .. } => None,
                };
                let recorded = recorded.ok_or_else(|| {
                    Error::new(Kind::State, "", format!("there is no recorded data for contact {index}"))
                })?;
                (recorded.clone(), None)
            }
        };
        let r = match self.measurement_sigma {
            Some(sigma) => sigma.component_mul(&sigma),
            None => variance_from_samples(&samples).map_err(|e| e.context(&format!("contact {index}")))?,
        };
        let filter = self.estimator(&estimate, change.as_ref(), turn_sign, &r).map_err(|e| {
            Error::new(
                Kind::Numerical,
                format!("contact {index}"),
                format!("the carried-over covariance cannot start a contact: {e}"),
            )
        })?;
        let trace = if self.record_trace { Trace::with_capacity(samples.len()) } else { Trace::default() };
        self.active = Some(Active {
            index,
            change,
            reason,
            by_hand,
            truth,
            prior: estimate,
            filter,
            samples,
            r,
            next: 0,
            nis_sum: 0.0,
            gated: 0,
            trace,
        });
        self.estimate = estimate;
        self.turn_sign = turn_sign;
        if let (Data::Simulated { sim, truth }, Some((new_sim, new_truth))) = (&mut self.data, simulated) {
            *sim = new_sim;
            *truth = new_truth;
        }
        Ok(())
    }

    /// The estimator of the next contact, which starts from `prior` (in its
    /// frame, reached by `change`) with turn sign `s` and variances `r`.
    fn estimator(
        &self,
        prior: &Estimate,
        change: Option<&ContactChange>,
        s: f64,
        r: &Wrench,
    ) -> std::result::Result<Estimator, crate::filter::estimate::FilterError> {
        // The batch estimate: from the first contact's prior, every finished
        // contact in its frame from the first, then this one.
        let batch = || {
            let first =
                self.contacts.first().map_or(*prior, |c| Estimate { x: c.prior_x, P: c.prior_P, form: prior.form });
            let mut seen: Vec<BatchContact> = Vec::with_capacity(self.contacts.len() + 1);
            for c in &self.contacts {
                let mut next = match (seen.last(), &c.change) {
                    (Some(last), Some(change)) => last.then(&change.map(self.turn_map, &self.geometry), &c.r),
                    _ => BatchContact::first(c.turn_sign, &c.r),
                };
                c.readings.iter().for_each(|z| next.add(z));
                seen.push(next);
            }
            seen.push(match (seen.last(), change) {
                (Some(last), Some(change)) => last.then(&change.map(self.turn_map, &self.geometry), r),
                _ => BatchContact::first(s, r),
            });
            (first, seen)
        };
        Estimator::start(self.filter, prior, self.ukf, &self.geometry, batch)
    }

    /// The estimator the run uses.
    pub fn filter_kind(&self) -> FilterKind {
        self.filter
    }

    fn finish_contact(&mut self) {
        let Some(active) = self.active.take() else {
            return;
        };
        self.estimate = active.filter.estimate();
        let (classification, candidates) = self.classification();
        self.contacts.push(ContactReport {
            index: active.index,
            change: active.change,
            reason: active.reason,
            by_hand: active.by_hand,
            turn_sign: self.turn_sign,
            truth: active.truth,
            prior_x: active.prior.x,
            prior_P: active.prior.P,
            x: self.estimate.x,
            P: self.estimate.P,
            classification,
            candidates,
            r: active.r,
            nis: active.nis_sum / (active.samples.len() - active.gated).max(1) as f64,
            gated: active.gated,
            readings: active.samples,
            nees: active.truth.and_then(|t| nees(&self.estimate.x, &t, &self.estimate.P)),
            trace: active.trace,
        });
    }
}
