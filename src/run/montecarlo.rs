//! Many runs, each with its own random truth and noise, for each strategy
//! and each filter: how many contacts each choice of moves costs, how often
//! it fails within the contact limit, and whether the filter's σ are honest
//! over the batch (ANEES against the truth, pooled NIS against the data).
//!
//! Run `k` draws its truth from `truth_ranges` and its noise from a seed
//! derived from the config's seed and `k`; every strategy and filter sees
//! the same truths and the same noise streams, so the comparison is paired.

use crate::analysis::consistency::Check;
use crate::error::{Error, Kind, Num, Result};
use crate::filter::estimate::standard_deviations;
use crate::filter::estimator::FilterKind;
use crate::model::measurement::INFORMATIVE;
use crate::model::presets::{TruthRanges, TRUTH_STREAM};
use crate::model::rng::Rng;
use crate::model::simulate::NOISE_STREAM;
use crate::model::state::{PerState, N};
use crate::run::config::{check_contact_state, thousands, ScenarioConfig};
use crate::run::plain::Plain;
use crate::run::session::{Data, Session, Setup};
use crate::run::strategy::{Strategy, StrategyKind};
use serde::{Deserialize, Serialize};

/// Default and largest number of runs per strategy.
pub const DEFAULT_RUNS: usize = 2_000;
/// The most runs of one batch.
pub const MAX_RUNS: usize = 100_000;
/// The most strategies one batch compares (each may appear once).
pub const MAX_STRATEGIES: usize = 4;
/// The work budget of a batch: runs × strategies × samples per contact ×
/// the contact limit, in filtered samples at most. 100,000 runs of one
/// strategy at the defaults (about 10 s in WebAssembly; any batch within
/// the budget ends within about that), or 33,000 runs of three.
pub const MAX_BATCH_SAMPLES: usize = 200_000_000;

/// `runMonteCarlo`'s config: every field of a scenario, plus these.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MonteCarloConfig {
    #[cfg_attr(target_arch = "wasm32", serde(flatten))]
    /// The scenario each run starts from (its truth drawn from `truth_ranges`).
    pub scenario: ScenarioConfig,
    /// Runs per strategy (default 2,000, at most 100,000).
    #[cfg_attr(target_arch = "wasm32", tsify(optional))]
    pub runs: Option<usize>,
    /// Strategies to compare (default `["random"]`).
    #[cfg_attr(target_arch = "wasm32", tsify(optional))]
    pub strategies: Option<Vec<StrategyKind>>,
    /// Filters to compare (default: the config's `filter`, or `["ekf"]`).
    #[cfg_attr(target_arch = "wasm32", tsify(optional))]
    pub filters: Option<Vec<FilterKind>>,
    /// Ranges of the random truths; keys left out keep their defaults.
    #[cfg_attr(target_arch = "wasm32", tsify(optional, type = "Partial<TruthRanges>"))]
    pub truth_ranges: Option<TruthRanges>,
}

const BATCH_KEYS: [&str; 4] = ["runs", "strategies", "filters", "truth_ranges"];

/// Truth ranges read as their `Deserialize` reads them (keys left out keep
/// their defaults; the same errors), through `Plain::read_fields`.
fn truth_ranges(value: Plain) -> Result<TruthRanges> {
    let mut ranges = TruthRanges::default();
    value.read_fields(&crate::model::state::KEYS, &mut |i, v| {
        let r = &mut ranges.0;
        let key = match i {
            0 => &mut r.force,
            1 => &mut r.alpha_deg,
            2 => &mut r.beta_deg,
            3 => &mut r.gamma_deg,
            4 => &mut r.y,
            _ => &mut r.z,
        };
        // `null` keeps the default, as the derive's `Option` field does.
        if let Some(range) = v.optional()? {
            *key = range;
        }
        Ok(())
    })?;
    Ok(ranges)
}

impl MonteCarloConfig {
    /// Read from a plain object: the four Monte Carlo keys apart from the
    /// rest, which is a scenario; an error names its path either way.
    pub fn from_plain(value: Plain) -> Result<Self> {
        let Plain::Object(entries) = value else {
            return Err(Error::new(Kind::Type, "", format!("expected an object, got {}", value.kind())));
        };
        let (batch, rest): (Vec<_>, Vec<_>) = entries.into_iter().partition(|(k, _)| BATCH_KEYS.contains(&k.as_str()));
        let scenario = ScenarioConfig::from_plain(Plain::Object(rest))?;
        let mut config = MonteCarloConfig { scenario, ..Default::default() };
        Plain::Object(batch).read_fields(&BATCH_KEYS, &mut |i, v| {
            let c = &mut config;
            match i {
                0 => c.runs = v.optional()?,
                1 => c.strategies = v.optional()?,
                2 => c.filters = v.optional()?,
                _ => c.truth_ranges = v.optional_with(truth_ranges)?,
            }
            Ok(())
        })?;
        Ok(config)
    }
}

/// What a batch found for one strategy with one filter.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrategyStats {
    /// The strategy.
    pub strategy: StrategyKind,
    /// The filter.
    pub filter: FilterKind,
    /// Runs made.
    pub runs: usize,
    /// Runs identified within `max_contacts`.
    pub identified: usize,
    /// Share of runs not identified within `max_contacts`.
    pub not_identified: f64,
    /// Over identified runs: contacts until every state was determined.
    pub mean_contacts: Option<f64>,
    /// The median contacts of the identified runs.
    pub median_contacts: usize,
    /// The most contacts an identified run needed.
    pub max_contacts_needed: usize,
    /// `histogram[k]`: identified runs that needed k contacts (index 0 unused).
    pub histogram: Vec<usize>,
    /// RMS over runs of the final error in units of the final σ, per state.
    pub error_sigma: PerState<f64>,
    /// Mean NEES of the final estimates (ANEES), against χ²(6·runs)/runs.
    pub nees: Check,
    /// NIS pooled over every sample of every run, against χ²(3·samples)/samples.
    pub nis: Check,
    /// Mean time of one run, in seconds (not part of the fingerprint).
    pub seconds_per_run: f64,
    /// Runs that stopped on an error (a tilt that leaves (0°, 90°), say).
    pub errors: usize,
    /// The message of the first run that failed, if one did.
    pub first_error: Option<String>,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
/// A Monte Carlo batch's result: one row per strategy and filter.
pub struct MonteCarloResult {
    /// Runs per row.
    pub runs: usize,
    /// The most contacts a run could take.
    pub max_contacts: usize,
    /// The ranges the truths were drawn from (N, °, m).
    pub truth_ranges: TruthRanges,
    /// One row per strategy and filter.
    pub strategies: Vec<StrategyStats>,
    /// Hash of the bits of every statistic: equal fingerprints mean the
    /// same batch, natively and in WebAssembly.
    pub fingerprint: String,
}

/// Running sums for one strategy.
#[derive(Clone, Debug, Default)]
struct Tally {
    histogram: Vec<usize>,
    identified: usize,
    done: usize,
    squared_error: [f64; N],
    nees_sum: f64,
    nees_count: usize,
    nis_sum: f64,
    nis_count: usize,
    seconds: f64,
    errors: usize,
    first_error: Option<String>,
}

/// One row of the table the app shows (see [`MonteCarloResult::table`]).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TableRow {
    /// The strategy's name.
    pub strategy: &'static str,
    /// The filter's label, when the batch compares filters.
    pub filter: Option<&'static str>,
    /// Over the runs that were identified; `None` when none was.
    pub mean_contacts: Option<f64>,
    /// The median contacts of the identified runs.
    pub median_contacts: usize,
    /// The most contacts an identified run needed.
    pub max_contacts: usize,
    /// The share of runs not identified, in per cent.
    pub not_identified_percent: f64,
    /// The ANEES with its 95% band and whether it lies within (print 2 decimals).
    pub nees: Check,
    /// The pooled NIS with its band (print 3 decimals: its band is narrow).
    pub nis: Check,
    /// The largest of the six final errors in σ.
    pub worst_error_sigma: f64,
    /// The time a run, in ms.
    pub ms_per_run: f64,
}

/// What one run of a batch came to.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It stopped on an error, said with the run's number.
    Failed(String),
    /// The contact at which every state was determined, if one was; the
    /// final squared errors in units of the final σ and the final NEES; the
    /// NIS summed over every sample, and the samples.
    Done {
        /// The contact (1-based) after which every state was determined.
        identified_at: Option<usize>,
        /// The final squared errors in units of σ², per state, and the final NEES.
        last: Option<([f64; N], Option<f64>)>,
        /// The NIS summed over every sample, and the number of samples.
        nis: (f64, usize),
    },
}

/// The largest NIS sum, squared error or NEES a recorded run may hold: far
/// past any real run, small enough that a batch's sums stay finite.
pub const MAX_RUN_VALUE: f64 = 1e100;

/// A clock in seconds, for the time per run. The core has none of its
/// own: natively it is [`system_clock`], in WebAssembly the page's
/// `performance.now`, which the binding passes in.
pub type Clock = fn() -> f64;

/// Seconds since the first call, from the operating system's monotonic clock.
#[cfg(not(target_arch = "wasm32"))]
pub fn system_clock() -> f64 {
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64()
}

/// A batch in progress, advanced a few runs at a time (so a worker can
/// report progress and be cancelled between steps).
#[derive(Clone, Debug)]
pub struct MonteCarlo {
    setups: Vec<Setup>,
    /// Strategy and filter of each row, strategies outermost.
    rows: Vec<(StrategyKind, FilterKind)>,
    ranges: TruthRanges,
    seed: u64,
    runs: usize,
    max_contacts: usize,
    /// The most samples a run can filter: samples per contact × the contact limit.
    samples_per_run: usize,
    tallies: Vec<Tally>,
    next: usize,
    clock: Clock,
}

/// The first item that an earlier one repeats.
fn repeated<T: PartialEq>(items: &[T]) -> Option<&T> {
    items.iter().enumerate().find_map(|(i, x)| items[..i].contains(x).then_some(x))
}

/// The seed of run `k`.
fn run_seed(seed: u64, k: usize) -> u64 {
    let mut z = seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl MonteCarlo {
    /// A batch within the work budget of [`MAX_BATCH_SAMPLES`], timed by `clock`.
    pub fn new(config: &MonteCarloConfig, clock: Clock) -> Result<Self> {
        MonteCarlo::with_budget(config, MAX_BATCH_SAMPLES, clock)
    }

    /// A batch of at most `budget` filtered samples' work (the native
    /// command-line tool, which has every core and can be stopped, allows
    /// more than the page).
    pub fn with_budget(config: &MonteCarloConfig, budget: usize, clock: Clock) -> Result<Self> {
        let s = &config.scenario;
        if s.truth.is_some() {
            return Err(Error::new(
                Kind::Type,
                "truth",
                "a Monte Carlo batch draws each run's truth from truth_ranges",
            ));
        }
        if s.measurements.is_some() {
            return Err(Error::new(Kind::Type, "measurements", "a Monte Carlo batch simulates its runs"));
        }
        let runs = config.runs.unwrap_or(DEFAULT_RUNS);
        if !(1..=MAX_RUNS).contains(&runs) {
            return Err(Error::range(Kind::Range, "runs", format!("lie in 1..={MAX_RUNS}"), runs));
        }
        let kinds = config.strategies.clone().unwrap_or(vec![StrategyKind::Random]);
        if kinds.is_empty() || kinds.len() > MAX_STRATEGIES {
            return Err(Error::range(
                Kind::Range,
                "strategies",
                format!("name from 1 to {MAX_STRATEGIES} strategies"),
                kinds.len(),
            ));
        }
        if let Some(k) = repeated(&kinds) {
            return Err(Error::new(Kind::Type, "strategies", format!("\"{}\" appears twice", k.name())));
        }
        let filters = config.filters.clone().unwrap_or(vec![s.filter.unwrap_or_default()]);
        if filters.is_empty() {
            return Err(Error::range(Kind::Range, "filters", "name from 1 to 4 filters", 0));
        }
        if let Some(f) = repeated(&filters) {
            return Err(Error::new(Kind::Type, "filters", format!("\"{}\" appears twice", f.name())));
        }
        let rows: Vec<(StrategyKind, FilterKind)> =
            kinds.iter().flat_map(|&k| filters.iter().map(move |&f| (k, f))).collect();
        let ranges = config.truth_ranges.unwrap_or_default();
        let (low, high) = (ranges.0.to_array().map(|r| r[0]), ranges.0.to_array().map(|r| r[1]));
        for (i, [a, b]) in ranges.0.to_array().into_iter().enumerate() {
            if a.partial_cmp(&b).is_none_or(|o| o.is_gt()) {
                return Err(Error::range(
                    Kind::Range,
                    format!("truth_ranges.{}", crate::model::state::KEYS[i]),
                    "be [low, high] with low ≤ high",
                    format!("[{a}, {b}]"),
                ));
            }
        }
        check_contact_state("truth_ranges (low ends)", &PerState::from_array(low))?;
        check_contact_state("truth_ranges (high ends)", &PerState::from_array(high))?;
        let setups = rows
            .iter()
            .map(|&(kind, filter)| {
                let config = ScenarioConfig {
                    strategy: Some(kind),
                    filter: Some(filter),
                    truth: Some(Default::default()),
                    ..s.clone()
                };
                let mut setup = config.resolve().map_err(|e| e.context(&format!("strategies: {}", kind.name())))?;
                setup.record_trace = false;
                Ok(setup)
            })
            .collect::<Result<Vec<Setup>>>()?;
        let max_contacts = setups[0].max_contacts;
        let samples = match &setups[0].data {
            Data::Simulated { sim, .. } => sim.samples_per_contact,
            Data::Recorded { .. } => 0,
        };
        // One run of every row, in EKF samples; in u64: a 32-bit usize
        // (WebAssembly) would saturate and misstate the product.
        let per_run = rows
            .iter()
            .map(|&(_, f)| f.work(std::iter::repeat_n(samples, max_contacts)))
            .fold(0u64, u64::saturating_add);
        let work = (runs as u64).saturating_mul(per_run);
        if work > budget as u64 {
            return Err(Error::range(
                Kind::Budget,
                "runs",
                format!(
                    "keep runs × the work of one run of every row at most {} EKF samples (the work of one \
                     batch; a row is a strategy with a filter, a run makes up to max_contacts contacts of \
                     samples_per_contact samples, and {})",
                    thousands(budget as u64),
                    FilterKind::WORK_NOTE
                ),
                format!(
                    "{} × {} ({} samples × {max_contacts} contacts) = {}",
                    thousands(runs as u64),
                    thousands(per_run),
                    thousands(samples as u64),
                    thousands(work)
                ),
            ));
        }
        Ok(MonteCarlo {
            tallies: vec![Tally { histogram: vec![0; max_contacts + 1], ..Default::default() }; rows.len()],
            setups,
            rows,
            ranges,
            seed: s.seed.unwrap_or(0),
            runs,
            max_contacts,
            samples_per_run: samples.saturating_mul(max_contacts),
            next: 0,
            clock,
        })
    }

    /// Runs to do in all (runs × rows).
    pub fn total(&self) -> usize {
        self.runs * self.rows.len()
    }

    /// Runs done so far.
    pub fn done(&self) -> usize {
        self.next
    }

    /// Do up to `n` more runs; returns how many are done in all.
    pub fn step(&mut self, n: usize) -> usize {
        let end = self.total().min(self.next.saturating_add(n));
        while self.next < end {
            let (outcome, seconds) = self.outcome(self.next);
            self.record(outcome, seconds);
        }
        self.next
    }

    /// Run `index` of the batch (run `index / rows` of row `index % rows`),
    /// on its own: its seeds come from its index, so
    /// runs can be made in any order or at once on several threads, and
    /// [`MonteCarlo::record`]ed in index order give the same bits.
    /// Also returns the seconds it took.
    pub fn outcome(&self, index: usize) -> (Outcome, f64) {
        let start = (self.clock)();
        let (k, which) = (index / self.rows.len(), index % self.rows.len());
        let seed = run_seed(self.seed, k);
        let truth = self.ranges.draw(&mut Rng::new(seed, TRUTH_STREAM)).to_si();
        let mut setup = self.setups[which].clone();
        if let Data::Simulated { sim, truth: t } = &mut setup.data {
            *t = truth;
            sim.rng = Rng::new(seed, NOISE_STREAM);
        }
        setup.strategy = match &setup.strategy {
            Strategy::Scripted { moves, .. } => Strategy::Scripted { moves: moves.clone(), next: 0 },
            other => Strategy::new(other.kind(), seed, Vec::new()),
        };
        let outcome = match Session::new(setup).and_then(|mut s| s.run().map(|_| s)) {
            Err(e) => Outcome::Failed(format!("run {}: {e}", k + 1)),
            Ok(session) => {
                let identified = session.identified();
                let identified_at =
                    session.contacts().iter().find(|c| identified && c.classification.identified()).map(|c| c.index);
                let last = session.contacts().last().zip(session.truth()).map(|(last, t)| {
                    let sd = standard_deviations(&last.P);
                    let squared = std::array::from_fn(|i| {
                        let e = (last.x[i] - t[i]) / sd[i];
                        e * e
                    });
                    (squared, last.nees)
                });
                let samples = session.contacts().iter().map(|c| c.used()).sum();
                let nis = session.contacts().iter().map(|c| c.nis * c.used() as f64).sum();
                Outcome::Done { identified_at, last, nis: (nis, samples) }
            }
        };
        (outcome, (self.clock)() - start)
    }

    /// Add the outcome of the next run, which took `seconds`, to the tallies.
    pub fn record(&mut self, outcome: Outcome, seconds: f64) {
        let tally = &mut self.tallies[self.next % self.rows.len()];
        tally.seconds += seconds;
        match outcome {
            Outcome::Failed(why) => {
                tally.errors += 1;
                tally.first_error.get_or_insert(why);
            }
            Outcome::Done { identified_at, last, nis } => {
                tally.nis_sum += nis.0;
                tally.nis_count += nis.1;
                if let Some(at) = identified_at {
                    tally.identified += 1;
                    tally.histogram[at] += 1;
                }
                if let Some((squared, nees)) = last {
                    for (sum, e) in tally.squared_error.iter_mut().zip(squared) {
                        *sum += e;
                    }
                    if let Some(v) = nees {
                        tally.nees_sum += v;
                        tally.nees_count += 1;
                    }
                }
            }
        }
        tally.done += 1;
        self.next += 1;
    }

    /// The outcomes of up to `count` runs from `start`, each with the
    /// seconds it took, made without recording them (what a Web Worker
    /// makes for the page to record).
    pub fn outcomes(&self, start: usize, count: usize) -> Vec<(Outcome, f64)> {
        let end = self.total().min(start.saturating_add(count));
        (start.min(end)..end).map(|index| self.outcome(index)).collect()
    }

    /// Record `runs`, made by [`MonteCarlo::outcomes`] from `start`, perhaps
    /// by another batch of the same config on another thread, when they are
    /// the next ones: the same bits as [`MonteCarlo::step`]. They are checked
    /// whole first: runs out of turn, too many, or an outcome no run can
    /// have are an error naming it, and the batch stays as it was. Returns
    /// how many runs are done.
    pub fn record_runs(&mut self, start: usize, runs: Vec<(Outcome, f64)>) -> Result<usize> {
        if start != self.next {
            return Err(Error::range(Kind::State, "start", format!("be {}, the next run to record", self.next), start));
        }
        let left = self.total() - self.next;
        if runs.len() > left {
            return Err(Error::range(Kind::Range, "runs", format!("be at most the {left} runs left"), runs.len()));
        }
        for (i, (outcome, seconds)) in runs.iter().enumerate() {
            let at = |field: &str| format!("runs[{i}].{field}");
            if !(*seconds >= 0.0 && seconds.is_finite()) {
                return Err(Error::range(Kind::Range, at("seconds"), "be finite and ≥ 0", *seconds));
            }
            let Outcome::Done { identified_at, last, nis } = outcome else { continue };
            if let Some(c) = identified_at.filter(|c| !(1..=self.max_contacts).contains(c)) {
                let expected = format!("be a contact in 1..={}", self.max_contacts);
                return Err(Error::range(Kind::Range, at("identified_at"), expected, c));
            }
            let value = |v: f64| (0.0..=MAX_RUN_VALUE).contains(&v);
            if !value(nis.0) {
                return Err(Error::range(
                    Kind::Range,
                    at("nis"),
                    format!("be from 0 to {MAX_RUN_VALUE:e}"),
                    Num(nis.0),
                ));
            }
            if nis.1 > self.samples_per_run {
                let expected = format!("be at most {}, the samples a run can filter", self.samples_per_run);
                return Err(Error::range(Kind::Range, at("samples"), expected, nis.1));
            }
            if let Some((squared, nees)) = last {
                let expected = format!("be from 0 to {MAX_RUN_VALUE:e}");
                if let Some(k) = (0..N).find(|&k| !value(squared[k])) {
                    return Err(Error::range(
                        Kind::Range,
                        at(&format!("squared_error[{k}]")),
                        expected,
                        Num(squared[k]),
                    ));
                }
                if let Some(v) = nees.filter(|&v| !value(v)) {
                    return Err(Error::range(Kind::Range, at("nees"), expected, Num(v)));
                }
            }
        }
        for (outcome, seconds) in runs {
            self.record(outcome, seconds);
        }
        Ok(self.next)
    }

    /// The statistics of the runs done so far; an error when runs were done
    /// and every one of them failed, which no statistic can describe.
    pub fn result(&self) -> Result<MonteCarloResult> {
        if self.next > 0 && self.tallies.iter().all(|t| t.errors == t.done) {
            let first = self.tallies.iter().find_map(|t| t.first_error.clone()).unwrap_or_default();
            return Err(Error::new(Kind::Numerical, "", format!("every run of the batch failed; the first: {first}")));
        }
        let strategies: Vec<StrategyStats> = self
            .rows
            .iter()
            .zip(&self.tallies)
            .map(|(&(strategy, filter), t)| {
                let mut cumulative = 0;
                let median_contacts = t
                    .histogram
                    .iter()
                    .position(|&c| {
                        cumulative += c;
                        t.identified > 0 && 2 * cumulative >= t.identified
                    })
                    .unwrap_or(0);
                let contacts: usize = t.histogram.iter().enumerate().map(|(k, c)| k * c).sum();
                let evaluated = (t.done - t.errors).max(1) as f64;
                StrategyStats {
                    strategy,
                    filter,
                    runs: t.done,
                    identified: t.identified,
                    not_identified: if t.done == 0 { 0.0 } else { (t.done - t.identified) as f64 / t.done as f64 },
                    mean_contacts: (t.identified > 0).then(|| contacts as f64 / t.identified as f64),
                    median_contacts,
                    max_contacts_needed: t.histogram.iter().rposition(|&c| c > 0).unwrap_or(0),
                    histogram: t.histogram.clone(),
                    error_sigma: PerState::from_array(t.squared_error.map(|s| (s / evaluated).sqrt())),
                    nees: Check::mean_of(t.nees_sum / t.nees_count.max(1) as f64, N, t.nees_count),
                    nis: Check::mean_of(t.nis_sum / t.nis_count.max(1) as f64, INFORMATIVE.len(), t.nis_count),
                    seconds_per_run: t.seconds / t.done.max(1) as f64,
                    errors: t.errors,
                    first_error: t.first_error.clone(),
                }
            })
            .collect();
        let numbers = strategies.iter().flat_map(|s: &StrategyStats| {
            let counts = s.histogram.iter().chain([&s.identified, &s.errors]).map(|&c| c as f64);
            let values = s.error_sigma.to_array().into_iter().chain([s.nees.value, s.mean_contacts.unwrap_or(0.0)]);
            // The NIS of filters other than the paper's is new: the EKF's rows keep their old fingerprints.
            let values = values.chain((s.filter != FilterKind::Ekf).then_some(s.nis.value));
            counts.chain(values).collect::<Vec<f64>>()
        });
        let fingerprint = crate::run::scenario::fingerprint(numbers);
        Ok(MonteCarloResult {
            runs: self.runs,
            max_contacts: self.max_contacts,
            truth_ranges: self.ranges,
            strategies,
            fingerprint,
        })
    }
}

/// Run a whole batch.
pub fn run_monte_carlo(config: &MonteCarloConfig, clock: Clock) -> Result<MonteCarloResult> {
    let mut mc = MonteCarlo::new(config, clock)?;
    mc.step(usize::MAX);
    mc.result()
}

impl MonteCarloResult {
    /// The table the app shows, one row per strategy and filter: the
    /// strategy (with the filter when the batch compares filters), mean
    /// contacts, median, most, share not identified, ANEES and pooled NIS
    /// with their bands and verdicts, the worst final error in σ and the
    /// time a run took. Cells are values, not text: the page formats them.
    pub fn table(&self) -> Vec<TableRow> {
        let compares = self.strategies.iter().any(|t| t.filter != self.strategies[0].filter);
        self.strategies
            .iter()
            .map(|s| TableRow {
                strategy: s.strategy.name(),
                filter: compares.then(|| s.filter.label()),
                mean_contacts: s.mean_contacts,
                median_contacts: s.median_contacts,
                max_contacts: s.max_contacts_needed,
                not_identified_percent: 100.0 * s.not_identified,
                nees: s.nees,
                nis: s.nis,
                worst_error_sigma: s.error_sigma.to_array().into_iter().fold(0.0f64, f64::max),
                ms_per_run: 1000.0 * s.seconds_per_run,
            })
            .collect()
    }

    /// Two tables, a blank line between: one row per strategy, filter and
    /// number of contacts, then a summary row per strategy and filter, every
    /// statistic of the table with its band. What the app's "Export CSV" writes.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("strategy,filter,contacts,runs,share\n");
        for s in &self.strategies {
            let (strategy, filter) = (s.strategy.name(), s.filter.name());
            for (k, &c) in s.histogram.iter().enumerate().skip(1) {
                out.push_str(&format!("{strategy},{filter},{k},{c},{:.6}\n", c as f64 / s.runs.max(1) as f64));
            }
            out.push_str(&format!(
                "{strategy},{filter},not identified,{},{:.6}\n",
                s.runs - s.identified,
                s.not_identified
            ));
        }
        out.push_str(
            "\nstrategy,filter,runs,identified,not_identified_share,mean_contacts,median_contacts,max_contacts_needed,",
        );
        out.push_str("mean_nees,nees_low,nees_high,nees_within,pooled_nis,nis_low,nis_high,nis_within,");
        out.push_str("error_sigma_force,error_sigma_alpha,error_sigma_beta,error_sigma_gamma,error_sigma_y,error_sigma_z,errors,seconds_per_run\n");
        for s in &self.strategies {
            let check = |c: &Check| format!("{:.4},{:.4},{:.4},{}", c.value, c.low, c.high, c.within);
            let e = s.error_sigma.to_array().map(|v| format!("{v:.4}")).join(",");
            out.push_str(&format!(
                "{},{},{},{},{:.6},{},{},{},{},{},{e},{},{:.6}\n",
                s.strategy.name(),
                s.filter.name(),
                s.runs,
                s.identified,
                s.not_identified,
                s.mean_contacts.map_or(String::new(), |m| format!("{m:.4}")),
                s.median_contacts,
                s.max_contacts_needed,
                check(&s.nees),
                check(&s.nis),
                s.errors,
                s.seconds_per_run
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// `truth_ranges` reads every value as `TruthRanges`' `Deserialize`
    /// does: the same ranges, or the same error.
    #[test]
    fn truth_ranges_read_as_their_deserialize_does() {
        for json in [
            r#"{}"#,
            r#"{"force": [4, 6], "z": null, "alpha_deg": [30, 50]}"#,
            r#"{"force": [4, 6, 8]}"#,
            r#"{"force": "wide"}"#,
            r#"{"forces": [4, 6]}"#,
            r#"{"y": [0, "x"], "bogus": 1}"#,
            r#"[[4, 6]]"#,
        ] {
            let plain: Plain = serde_json::from_str(json).unwrap();
            assert_eq!(truth_ranges(plain.clone()), plain.read::<TruthRanges>(), "{json}");
        }
        let twice = Plain::Object(vec![("y".into(), Plain::Null), ("y".into(), Plain::Null)]);
        assert_eq!(truth_ranges(twice.clone()).unwrap_err().to_string(), "duplicate field `y`");
        assert_eq!(truth_ranges(twice.clone()), twice.read::<TruthRanges>());
    }
}
