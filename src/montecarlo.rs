//! Many runs, each with its own random truth and noise, for each strategy
//! and each filter: how many contacts each choice of moves costs, how often
//! it fails within the contact limit, and whether the filter's σ are honest
//! over the batch (ANEES against the truth, pooled NIS against the data).
//!
//! Run `k` draws its truth from `truth_ranges` and its noise from a seed
//! derived from the config's seed and `k`; every strategy and filter sees
//! the same truths and the same noise streams, so the comparison is paired.

use crate::consistency::Check;
use crate::error::{Error, Kind, Result};
use crate::filters::FilterKind;
use crate::model::INFORMATIVE;
use crate::plain::Plain;
use crate::presets::{TruthRanges, TRUTH_STREAM};
use crate::rng::Rng;
use crate::scenario::{check_contact_state, thousands, ScenarioConfig};
use crate::session::{standard_deviations, Data, Session, Setup};
use crate::simulate::NOISE_STREAM;
use crate::state::{PerState, N};
use crate::strategy::{Strategy, StrategyKind};
use serde::{Deserialize, Serialize};

/// Default and largest number of runs per strategy.
pub const DEFAULT_RUNS: usize = 2_000;
pub const MAX_RUNS: usize = 100_000;
/// The most strategies one batch compares (each may appear once).
pub const MAX_STRATEGIES: usize = 4;
/// The work budget of a batch: runs × strategies × samples per contact ×
/// the contact limit, in filtered samples at most. 100,000 runs of one
/// strategy at the defaults (about 10 s in WebAssembly; any batch within
/// the budget ends within about that), or 33,000 runs of three.
pub const MAX_BATCH_SAMPLES: usize = 200_000_000;

/// `runMonteCarlo`'s config: every field of a scenario, plus these.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MonteCarloConfig {
    pub scenario: ScenarioConfig,
    /// Runs per strategy (default 2,000, at most 100,000).
    pub runs: Option<usize>,
    /// Strategies to compare (default `["random"]`).
    pub strategies: Option<Vec<StrategyKind>>,
    /// Filters to compare (default: the config's `filter`, or `["ekf"]`).
    pub filters: Option<Vec<FilterKind>>,
    pub truth_ranges: Option<TruthRanges>,
}

const OWN_KEYS: [&str; 4] = ["runs", "strategies", "filters", "truth_ranges"];

/// The Monte Carlo keys of a config.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Own {
    runs: Option<usize>,
    strategies: Option<Vec<StrategyKind>>,
    filters: Option<Vec<FilterKind>>,
    truth_ranges: Option<TruthRanges>,
}

impl MonteCarloConfig {
    /// Read from a plain object: the three Monte Carlo keys apart from the
    /// rest, which is a scenario; an error names its path either way.
    pub fn from_plain(value: Plain) -> Result<Self> {
        let Plain::Object(entries) = value else {
            return Err(Error::new(Kind::Type, "", format!("expected an object, got {}", value.kind())));
        };
        let (own, rest): (Vec<_>, Vec<_>) = entries.into_iter().partition(|(k, _)| OWN_KEYS.contains(&k.as_str()));
        let scenario = ScenarioConfig::from_plain(Plain::Object(rest))?;
        let own: Own = Plain::Object(own).read()?;
        Ok(MonteCarloConfig {
            scenario,
            runs: own.runs,
            strategies: own.strategies,
            filters: own.filters,
            truth_ranges: own.truth_ranges,
        })
    }
}

/// What a batch found for one strategy with one filter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrategyStats {
    pub strategy: StrategyKind,
    pub filter: FilterKind,
    pub runs: usize,
    pub identified: usize,
    /// Share of runs not identified within `max_contacts`.
    pub not_identified: f64,
    /// Over identified runs: contacts until every state was determined.
    pub mean_contacts: Option<f64>,
    pub median_contacts: usize,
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
    pub first_error: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloResult {
    pub runs: usize,
    pub max_contacts: usize,
    pub truth_ranges: TruthRanges,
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

/// What one run of a batch came to.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It stopped on an error, said with the run's number.
    Failed(String),
    /// The contact at which every state was determined, if one was; the
    /// final squared errors in units of the final σ and the final NEES; the
    /// NIS summed over every sample, and the samples.
    Done { identified_at: Option<usize>, last: Option<([f64; N], Option<f64>)>, nis: (f64, usize) },
}

/// Numbers a run in [`Outcomes`].
pub const OUTCOME_NUMBERS: usize = 12;

/// The outcomes of consecutive runs, as a Web Worker hands them to the
/// page: for each run from `start`, [`OUTCOME_NUMBERS`] numbers (its
/// seconds; its status: 0 failed, 1 done, 2 done with a final error against
/// the truth, 3 with a NEES too; the contact at which it was identified, or
/// −1; the six squared errors in σ; the NEES; the summed NIS and its
/// samples), and the messages of the failed runs in order.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outcomes {
    pub start: usize,
    pub numbers: Vec<f64>,
    pub errors: Vec<String>,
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
    tallies: Vec<Tally>,
    next: usize,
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
    /// A batch within the work budget of [`MAX_BATCH_SAMPLES`].
    pub fn new(config: &MonteCarloConfig) -> Result<Self> {
        MonteCarlo::with_budget(config, MAX_BATCH_SAMPLES)
    }

    /// A batch of at most `budget` filtered samples' work (the native
    /// command-line tool, which has every core and can be stopped, allows
    /// more than the page).
    pub fn with_budget(config: &MonteCarloConfig, budget: usize) -> Result<Self> {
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
                    format!("truth_ranges.{}", crate::state::KEYS[i]),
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
        let cost: usize = rows.iter().map(|&(_, f)| cost_per_sample(f)).sum();
        let work = runs.saturating_mul(cost).saturating_mul(samples).saturating_mul(max_contacts);
        if work > budget {
            return Err(Error::range(
                Kind::Budget,
                "runs",
                format!(
                    "keep runs × rows × samples per contact × max_contacts at most {} (the work of one batch; \
                     a row is a strategy with a filter, and {})",
                    thousands(budget),
                    COST_NOTE
                ),
                format!(
                    "{} × {} × {} × {} = {}",
                    thousands(runs),
                    cost,
                    thousands(samples),
                    max_contacts,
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
            next: 0,
        })
    }

    /// Runs to do in all (runs × rows).
    pub fn total(&self) -> usize {
        self.runs * self.rows.len()
    }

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
        let start = now_seconds();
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
                let identified_at = session.contacts().iter().find(|c| c.classification.identified()).map(|c| c.index);
                let last = session.contacts().last().zip(session.truth()).map(|(last, t)| {
                    let sd = standard_deviations(&last.P);
                    let squared = std::array::from_fn(|i| {
                        let e = (last.x[i] - t[i]) / sd[i];
                        e * e
                    });
                    (squared, last.nees)
                });
                let samples = session.contacts().iter().map(|c| c.samples()).sum();
                let nis = session.contacts().iter().map(|c| c.nis * c.samples() as f64).sum();
                Outcome::Done { identified_at, last, nis: (nis, samples) }
            }
        };
        (outcome, now_seconds() - start)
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

    /// The outcomes of up to `count` runs from `start`, as numbers (what a
    /// Web Worker sends back; see [`Outcomes`]).
    pub fn outcomes(&self, start: usize, count: usize) -> Outcomes {
        let end = self.total().min(start.saturating_add(count));
        let mut chunk = Outcomes { start, ..Default::default() };
        for index in start.min(end)..end {
            let (outcome, seconds) = self.outcome(index);
            let mut row = [0.0; OUTCOME_NUMBERS];
            row[0] = seconds;
            row[2] = -1.0;
            match outcome {
                Outcome::Failed(why) => chunk.errors.push(why),
                Outcome::Done { identified_at, last, nis } => {
                    row[1] = 1.0;
                    if let Some(at) = identified_at {
                        row[2] = at as f64;
                    }
                    if let Some((squared, nees)) = last {
                        row[1] = if nees.is_some() { 3.0 } else { 2.0 };
                        row[3..3 + N].copy_from_slice(&squared);
                        row[9] = nees.unwrap_or(0.0);
                    }
                    (row[10], row[11]) = (nis.0, nis.1 as f64);
                }
            }
            chunk.numbers.extend_from_slice(&row);
        }
        chunk
    }

    /// Record a chunk made by [`MonteCarlo::outcomes`], perhaps by another
    /// batch of the same config on another thread, when its runs are the
    /// next ones: the same bits as [`MonteCarlo::step`]. The chunk is checked
    /// whole first: one out of turn or malformed is an error naming what is
    /// wrong, and the batch stays as it was. Returns how many runs are done.
    pub fn record_outcomes(&mut self, chunk: Outcomes) -> Result<usize> {
        if chunk.start != self.next {
            return Err(Error::range(
                Kind::State,
                "start",
                format!("be {}, the next run to record", self.next),
                chunk.start,
            ));
        }
        let count = chunk.numbers.len() / OUTCOME_NUMBERS;
        if !chunk.numbers.len().is_multiple_of(OUTCOME_NUMBERS) || count > self.total() - self.next {
            return Err(Error::range(
                Kind::Range,
                "numbers",
                format!("hold {OUTCOME_NUMBERS} numbers a run for at most the {} runs left", self.total() - self.next),
                format!("{} numbers", chunk.numbers.len()),
            ));
        }
        let whole = |v: f64, low: f64, high: f64| v >= low && v <= high && v.fract() == 0.0;
        let mut errors = chunk.errors.into_iter();
        let mut outcomes = Vec::with_capacity(count);
        for (i, row) in chunk.numbers.chunks_exact(OUTCOME_NUMBERS).enumerate() {
            let bad = |k: usize, expected: &str| {
                Error::range(Kind::Range, format!("numbers[{}]", i * OUTCOME_NUMBERS + k), expected, row[k])
            };
            if !(row[0] >= 0.0 && row[0].is_finite()) {
                return Err(bad(0, "be the run's seconds, finite and ≥ 0"));
            }
            let outcome = match row[1] {
                0.0 => match errors.next() {
                    Some(why) => Outcome::Failed(why),
                    None => return Err(Error::new(Kind::Range, "errors", "holds fewer messages than failed runs")),
                },
                status if whole(status, 1.0, 3.0) => {
                    let identified_at = match row[2] {
                        -1.0 => None,
                        at if whole(at, 1.0, self.max_contacts as f64) => Some(at as usize),
                        _ => return Err(bad(2, &format!("be −1 or a contact in 1..={}", self.max_contacts))),
                    };
                    if !whole(row[11], 0.0, usize::MAX as f64) {
                        return Err(bad(11, "be a count of samples"));
                    }
                    let squared = std::array::from_fn(|j| row[3 + j]);
                    let last = (status >= 2.0).then_some((squared, (status == 3.0).then_some(row[9])));
                    Outcome::Done { identified_at, last, nis: (row[10], row[11] as usize) }
                }
                _ => return Err(bad(1, "be 0 (failed), 1, 2 or 3 (done)")),
            };
            outcomes.push((outcome, row[0]));
        }
        if errors.next().is_some() {
            return Err(Error::new(Kind::Range, "errors", "holds more messages than failed runs"));
        }
        for (outcome, seconds) in outcomes {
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
        let fingerprint = crate::scenario::fingerprint(numbers);
        Ok(MonteCarloResult {
            runs: self.runs,
            max_contacts: self.max_contacts,
            truth_ranges: self.ranges,
            strategies,
            fingerprint,
        })
    }
}

/// The work of one sample for each filter, in EKF samples: the time of a
/// run with it over the time with the EKF (the README's Monte Carlo table).
fn cost_per_sample(filter: FilterKind) -> usize {
    match filter {
        FilterKind::Ekf => 1,
        FilterKind::Iekf | FilterKind::Ukf => 5,
        FilterKind::Batch => 25,
    }
}

const COST_NOTE: &str =
    "a sample costs 1 with the EKF, 5 with the iterated EKF or the UKF and 25 with the batch estimate";

/// A clock, in seconds, for the time per run.
#[cfg(not(target_arch = "wasm32"))]
fn now_seconds() -> f64 {
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64()
}
#[cfg(target_arch = "wasm32")]
use crate::wasm::now_seconds;

/// Run a whole batch.
pub fn run_monte_carlo(config: &MonteCarloConfig) -> Result<MonteCarloResult> {
    let mut mc = MonteCarlo::new(config)?;
    mc.step(usize::MAX);
    mc.result()
}

impl MonteCarloResult {
    /// A row's name: its strategy, with its filter when the batch compares filters.
    fn name(&self, s: &StrategyStats) -> String {
        match self.strategies.iter().any(|t| t.filter != s.filter) {
            true => format!("{} · {}", s.strategy.name(), s.filter.label()),
            false => s.strategy.name().to_string(),
        }
    }

    /// The table the app shows, one row per strategy and filter, every cell
    /// as printed: strategy (with the filter when the batch compares
    /// filters), mean contacts, median, most, share not identified, ANEES
    /// and pooled NIS with their bands and verdicts, the worst final error
    /// in σ and the time a run took. A verdict out of its band is ✗.
    pub fn table(&self) -> Vec<Vec<String>> {
        let band = |c: &Check, digits: usize| {
            format!(
                "{:.digits$} ({:.digits$}–{:.digits$}) {}",
                c.value,
                c.low,
                c.high,
                if c.within { '✓' } else { '✗' }
            )
        };
        self.strategies
            .iter()
            .map(|s| {
                let worst = s.error_sigma.to_array().into_iter().fold(0.0f64, f64::max);
                vec![
                    self.name(s),
                    s.mean_contacts.map_or("—".to_string(), |m| format!("{m:.2}")),
                    s.median_contacts.to_string(),
                    s.max_contacts_needed.to_string(),
                    format!("{:.2}%", 100.0 * s.not_identified),
                    band(&s.nees, 2),
                    band(&s.nis, 3),
                    format!("≤ {worst:.2}"),
                    format!("{:.2} ms", 1000.0 * s.seconds_per_run),
                ]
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
