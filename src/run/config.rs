//! A scenario's config, as `runScenario` takes it (every field optional;
//! explicit fields override the preset's), its checks and limits, and its
//! resolution into the set-up a session runs.
//!
//! Angles are in degrees and offsets in metres wherever a person reads or
//! writes them.

use crate::analysis::consistency::chi2_quantile;
use crate::error::{Error, Kind, Num, Result};
use crate::filter::estimate::{variance_from_samples, CovarianceUpdate};
use crate::filter::estimator::FilterKind;
use crate::filter::ukf::UkfParams;
use crate::model::measurement::{Geometry, INFORMATIVE};
use crate::model::moves::{ContactChange, Move, TurnMap};
use crate::model::presets::{Preset, PresetValues, PAPER_TILT_DEG};
use crate::model::rng::Rng;
use crate::model::simulate::{Mismatch, Simulator, NOISE_STREAM};
use crate::model::state::{PartialState, PerState, State, Wrench, CHANNELS, KEYS, M, N};
use crate::run::plain::Plain;
use crate::run::session::{Data, Setup};
use crate::run::strategy::{Strategy, StrategyKind};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Default number of samples a contact gathers (the paper's 200).
pub const DEFAULT_SAMPLES: usize = 200;
/// Default limit on the number of contacts.
pub const DEFAULT_MAX_CONTACTS: usize = 10;
/// Most samples one contact may have.
pub const MAX_SAMPLES: usize = 1_000_000;
/// Largest peg radius or sensor-to-contact distance, in metres.
pub const MAX_LENGTH_M: f64 = 10.0;
/// Largest tilt the random strategy may use, so that one sign always keeps α
/// within its band.
pub const MAX_RANDOM_TILT_DEG: f64 = 40.0;
/// Default tolerances: 0.05 N, 0.5°, 0.5 mm.
pub const DEFAULT_TOLERANCE: PerState<f64> =
    PerState { force: 0.05, alpha_deg: 0.5, beta_deg: 0.5, gamma_deg: 0.5, y: 0.0005, z: 0.0005 };

/// A scenario, as `runScenario` takes it. Every field is optional.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    #[serde(skip_serializing_if = "Option::is_none")]
    /// One of the paper's set-ups; explicit fields override it.
    pub preset: Option<Preset>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The true state (N, °, m); a partial object overrides only its keys.
    pub truth: Option<PartialState>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The filter's first guess (N, °, m).
    pub initial: Option<PartialState>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The prior standard deviations (N, °, m).
    pub prior_sigma: Option<PartialState>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The σ at or below which a state counts as determined (N, °, m).
    pub tolerance: Option<PartialState>,
    /// Simulated sensor noise, σ per channel `Fx … Mz`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_sigma: Option<[f64; M]>,
    /// `R = diag(σ²)` for the filter; absent: R from each contact's data.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measurement_sigma: Option<[f64; M]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// Samples of each contact (default 200).
    pub samples_per_contact: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The time between samples, in s.
    pub sample_period_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The peg radius r and the sensor-to-contact distance L, in m.
    pub geometry: Option<Geometry>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The seed: the same seed gives the same run bit for bit.
    pub seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// "joseph" (default) or "standard", the paper's eq. (5).
    pub covariance_update: Option<CovarianceUpdate>,
    /// The estimator: "ekf" (default), "iekf", "ukf" or "batch".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub filter: Option<FilterKind>,
    /// The UKF's sigma-point scaling (default α 1, β 2, κ 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ukf: Option<UkfParams>,
    /// How a Turn carries α: the paper's eq. 11 (default) or with the force
    /// direction kept, as its eq. 17 reads.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_map: Option<TurnMap>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// How the next move is chosen.
    pub strategy: Option<StrategyKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The moves of the scripted strategy, or those between recorded contacts.
    pub moves: Option<Vec<ContactChange>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The most contacts of a run (default 10).
    pub max_contacts: Option<usize>,
    /// Magnitude of the random strategy's tilt in degrees (default 26).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_deg: Option<f64>,
    /// Unmodelled effects added to the simulated readings.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mismatch: Option<Mismatch>,
    /// Recorded data, one array of `[Fx, Fy, Fz, Mx, My, Mz]` rows per contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measurements: Option<Vec<RecordedContact>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// Whether the result holds per-sample traces.
    pub record_trace: Option<bool>,
    /// Recorded data only: readings taken with no contact, whose mean is
    /// the sensor's bias (subtracted from every reading) and whose
    /// per-channel variance is R (unless `measurement_sigma` is given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tare: Option<Tare>,
    /// Outlier gating: a probability in [0.5, 1), e.g. 0.999. A sample
    /// whose NIS exceeds that quantile of χ²(3) (the three informative
    /// channels) is not used to update; each contact counts its `gated`
    /// samples.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gate: Option<f64>,
}

/// An unloaded segment: exactly one of `samples` (the first this many
/// samples of the first recorded contact, taken before it touched; they
/// are taken out of it) and `readings` (a separate recording, e.g. another
/// file, with no contact).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tare {
    /// The first this many samples of the first contact were taken before it touched.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Unloaded readings `[Fx, Fy, Fz, Mx, My, Mz]` (N, N·m), recorded apart from the contacts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub readings: Option<RecordedContact>,
}

/// What a tare gives: the mean of its readings, and their variances.
fn tare_of(tare: &Tare, first: &mut Vec<Wrench>) -> Result<(Wrench, Wrench)> {
    let unloaded: Vec<Wrench> = match (tare.samples, &tare.readings) {
        (Some(n), None) => {
            if n < 2 || n >= first.len() {
                return Err(Error::range(
                    Kind::Range,
                    "tare.samples",
                    format!(
                        "lie in 2..={}: at least two unloaded samples, and at least one of the first contact's {} \
                         left to filter",
                        first.len().saturating_sub(1),
                        first.len()
                    ),
                    n,
                ));
            }
            first.drain(..n).collect()
        }
        (None, Some(rows)) => {
            if rows.len() < 2 || rows.len() > MAX_SAMPLES {
                return Err(Error::range(
                    Kind::Range,
                    "tare.readings",
                    format!("hold from 2 to {} readings", thousands(MAX_SAMPLES as u64)),
                    rows.len(),
                ));
            }
            for (k, row) in rows.0.iter().enumerate() {
                if let Some(c) = row.0.iter().position(|v| !(v.is_finite() && v.abs() <= MAX_WRENCH)) {
                    wrench_value(&format!("tare.readings[{k}][{c}] ({})", CHANNELS[c]), row.0[c])?;
                }
            }
            rows.0.iter().map(|r| Wrench::from(r.0)).collect()
        }
        _ => {
            return Err(Error::new(
                Kind::Type,
                "tare",
                "give exactly one of samples (the first contact's first unloaded samples) and readings (a \
                 separate unloaded recording)",
            ))
        }
    };
    let variance = variance_from_samples(&unloaded).map_err(|e| e.context("tare"))?;
    // Readings that never vary (a channel stuck, or copied) give no R: the
    // floor would stand in for it and every sample would be far off.
    let first = unloaded[0];
    if let Some(&c) = INFORMATIVE.iter().find(|&&c| unloaded.iter().all(|z| z[c] == first[c])) {
        return Err(Error::new(
            Kind::Range,
            "tare",
            format!(
                "the unloaded readings of {} never vary, so R cannot come from them; give measurement_sigma, or a \
                 longer unloaded segment",
                CHANNELS[c]
            ),
        ));
    }
    let mean = unloaded.iter().fold(Wrench::zeros(), |a, z| a + z) / unloaded.len() as f64;
    Ok((mean, variance))
}

/// One recorded sample `[Fx, Fy, Fz, Mx, My, Mz]`.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, type = "[number, number, number, number, number, number]")
)]
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WrenchRow(pub [f64; M]);

impl<'de> Deserialize<'de> for WrenchRow {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct RowVisitor;
        impl<'de> Visitor<'de> for RowVisitor {
            type Value = WrenchRow;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an array of 6 numbers [Fx, Fy, Fz, Mx, My, Mz]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<WrenchRow, A::Error> {
                let mut row = [0.0; M];
                let mut n = 0;
                while let Some(v) = seq.next_element::<f64>()? {
                    if n < M {
                        row[n] = v;
                    }
                    n += 1;
                }
                if n != M {
                    return Err(de::Error::custom(format!("expected 6 numbers [Fx, Fy, Fz, Mx, My, Mz], got {n}")));
                }
                Ok(WrenchRow(row))
            }
        }
        d.deserialize_seq(RowVisitor)
    }
}

/// One recorded contact: an array of `[Fx, Fy, Fz, Mx, My, Mz]` rows, or
/// one flat array (a `Float64Array`, say) of six numbers per sample.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, type = "WrenchRow[] | Float64Array | number[]")
)]
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct RecordedContact(pub Vec<WrenchRow>);

impl RecordedContact {
    /// Samples of the contact.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether the contact has no samples.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The samples in order.
    pub fn iter(&self) -> std::slice::Iter<'_, WrenchRow> {
        self.0.iter()
    }
}

impl<'de> Deserialize<'de> for RecordedContact {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        /// A row, or one number of a flat array.
        enum Item {
            Row(WrenchRow),
            Number(f64),
        }
        impl<'de> Deserialize<'de> for Item {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct ItemVisitor;
                impl<'de> Visitor<'de> for ItemVisitor {
                    type Value = Item;
                    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                        f.write_str("a row [Fx, Fy, Fz, Mx, My, Mz] or a number of a flat array")
                    }
                    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Item, E> {
                        Ok(Item::Number(v))
                    }
                    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Item, E> {
                        Ok(Item::Number(v as f64))
                    }
                    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Item, E> {
                        Ok(Item::Number(v as f64))
                    }
                    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Item, A::Error> {
                        WrenchRow::deserialize(de::value::SeqAccessDeserializer::new(seq)).map(Item::Row)
                    }
                }
                d.deserialize_any(ItemVisitor)
            }
        }
        struct ContactVisitor;
        impl<'de> Visitor<'de> for ContactVisitor {
            type Value = RecordedContact;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an array of [Fx, Fy, Fz, Mx, My, Mz] rows, or a flat array of 6 numbers per sample")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RecordedContact, A::Error> {
                let mut rows = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(MAX_SAMPLES));
                let mut flat: Vec<f64> = Vec::new();
                while let Some(item) = seq.next_element::<Item>()? {
                    match item {
                        Item::Row(row) if flat.is_empty() => rows.push(row),
                        Item::Number(v) if rows.is_empty() => flat.push(v),
                        _ => return Err(de::Error::custom("mixes rows and bare numbers; give one or the other")),
                    }
                }
                if !flat.is_empty() {
                    if !flat.len().is_multiple_of(M) {
                        return Err(de::Error::custom(format!(
                            "a flat array holds 6 numbers per sample [Fx, Fy, Fz, Mx, My, Mz], got {} numbers",
                            flat.len()
                        )));
                    }
                    rows = flat.chunks_exact(M).map(|c| WrenchRow(std::array::from_fn(|i| c[i]))).collect();
                }
                Ok(RecordedContact(rows))
            }
        }
        d.deserialize_seq(ContactVisitor)
    }
}

/// Measurements given as packed numbers, read without serde's element by
/// element walk; `None` for any other shape (which serde then reads, and
/// refuses with a path where it is wrong).
fn bulk_measurements(value: &Plain) -> Option<Vec<RecordedContact>> {
    let Plain::List(contacts) = value else { return None };
    let row = |c: &[f64]| WrenchRow(std::array::from_fn(|i| c[i]));
    contacts
        .iter()
        .map(|contact| match contact {
            Plain::Numbers(flat) if flat.len().is_multiple_of(M) => {
                Some(RecordedContact(flat.chunks_exact(M).map(row).collect()))
            }
            Plain::List(rows) => rows
                .iter()
                .map(|r| match r {
                    Plain::Numbers(n) if n.len() == M => Some(row(n)),
                    _ => None,
                })
                .collect::<Option<Vec<WrenchRow>>>()
                .map(RecordedContact),
            _ => None,
        })
        .collect()
}

/// Largest σ (noise, R) and largest magnitude of a sensor bias or a recorded
/// reading, in N or N·m: well past any force/torque sensor, small enough
/// that every square and sum the filter forms stays finite.
pub const MAX_WRENCH: f64 = 1e6;
/// The work budget of one run: samples per contact × the contact limit (or,
/// for recorded data, all its samples).
pub const MAX_RUN_SAMPLES: usize = 2_000_000;
/// The work budget of one run, in EKF samples ([`FilterKind::work`]): about
/// 0.7 s natively, whatever the filter.
pub const MAX_RUN_WORK: u64 = 10_000_000;
/// The memory budget of one run that keeps its per-sample traces (the page
/// always does): samples per contact × the contact limit.
pub const MAX_TRACE_SAMPLES: usize = 200_000;
/// The most contacts a run may make.
pub const MAX_CONTACTS: usize = 1000;

fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::range(Kind::Range, field, "be a finite number", Num(v)))
    }
}

fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::range(Kind::Range, field, "be a finite number > 0", Num(v)))
    }
}

/// A finite number of magnitude at most [`MAX_WRENCH`].
fn wrench_value(field: &str, v: f64) -> Result<f64> {
    finite(field, v)?;
    if v.abs() <= MAX_WRENCH {
        Ok(v)
    } else {
        Err(Error::range(Kind::Range, field, format!("lie within ±{MAX_WRENCH:e}"), Num(v)))
    }
}

fn within(field: &str, v: f64, low: f64, high: f64, unit: &str) -> Result<f64> {
    if v.is_finite() && v > low && v < high {
        Ok(v)
    } else {
        Err(Error::range(Kind::Range, field, format!("lie in ({low}{unit}, {high}{unit})"), Num(v)))
    }
}

fn sigmas(field: &str, values: &[f64; M]) -> Result<Wrench> {
    for (c, &v) in values.iter().enumerate() {
        let field = format!("{field}[{c}] ({})", CHANNELS[c]);
        wrench_value(&field, positive(&field, v)?)?;
    }
    Ok(Wrench::from(*values))
}

fn all_positive(field: &str, s: &PerState<f64>) -> Result<State> {
    for (i, v) in s.to_array().into_iter().enumerate() {
        positive(&format!("{field}.{}", KEYS[i]), v)?;
    }
    // Squared in user units times the SI factor: a σ of 1e200 would square to infinity.
    let si = s.to_si();
    if let Some(i) = (0..N).find(|&i| !(si[i] * si[i]).is_finite() || si[i] * si[i] == 0.0) {
        return Err(Error::range(
            Kind::Range,
            format!("{field}.{}", KEYS[i]),
            "square to a finite, non-zero variance",
            Num(s.to_array()[i]),
        ));
    }
    Ok(si)
}

/// A plausible contact state: F > 0, α in (0°, 90°), β and γ in (−45°, 45°),
/// offsets within ±0.1 m.
pub fn check_contact_state(field: &str, s: &PerState<f64>) -> Result<State> {
    positive(&format!("{field}.force"), s.force)?;
    wrench_value(&format!("{field}.force"), s.force)?;
    within(&format!("{field}.alpha_deg"), s.alpha_deg, 0.0, 90.0, "°")?;
    within(&format!("{field}.beta_deg"), s.beta_deg, -45.0, 45.0, "°")?;
    within(&format!("{field}.gamma_deg"), s.gamma_deg, -45.0, 45.0, "°")?;
    within(&format!("{field}.y"), s.y, -0.1, 0.1, " m")?;
    within(&format!("{field}.z"), s.z, -0.1, 0.1, " m")?;
    Ok(s.to_si())
}

fn check_moves(moves: &[ContactChange]) -> Result<()> {
    for (i, change) in moves.iter().enumerate() {
        for (j, m) in change.0.iter().enumerate() {
            if let Move::Tilt { delta_deg } = m {
                let field = if change.0.len() == 1 {
                    format!("moves[{i}].tilt_deg")
                } else {
                    format!("moves[{i}][{j}].tilt_deg")
                };
                if !(delta_deg.is_finite() && *delta_deg != 0.0 && delta_deg.abs() < 90.0) {
                    return Err(Error::range(
                        Kind::Range,
                        field,
                        "be a non-zero number of degrees within (−90°, 90°)",
                        Num(*delta_deg),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `a × b`, refused over `limit` with an error that names the product.
fn within_budget(path: &str, what: &str, a: usize, b: usize, limit: usize, why: &str) -> Result<()> {
    let product = (a as u64).saturating_mul(b as u64);
    if product <= limit as u64 {
        return Ok(());
    }
    Err(Error::range(
        Kind::Budget,
        path,
        format!("keep {what} at most {} ({why})", thousands(limit as u64)),
        format!("{} × {} = {}", thousands(a as u64), thousands(b as u64), thousands(product)),
    ))
}

/// The peg's radius `r` and the sensor-to-contact distance `l`: lengths in
/// (0, [`MAX_LENGTH_M`]] m. An error names the field as `prefix` + `r` or `l`.
pub fn check_geometry(g: &Geometry, prefix: &str) -> Result<()> {
    for (field, v) in [("r", g.r), ("l", g.l)] {
        if !(v.is_finite() && v > 0.0 && v <= MAX_LENGTH_M) {
            let expected = format!("be a length in (0, {MAX_LENGTH_M}] m");
            return Err(Error::range(Kind::Range, format!("{prefix}{field}"), expected, Num(v)));
        }
    }
    Ok(())
}

/// The UKF's scaling, checked: `0 < α ≤ 10`, `κ > −6` (so that
/// `n + λ = α² (n + κ) > 0`), every value finite and within ±1000.
pub fn check_ukf(p: UkfParams) -> Result<UkfParams> {
    let checks = [
        ("ukf.alpha", p.alpha, p.alpha > 0.0 && p.alpha <= 10.0, "lie in (0, 10]"),
        ("ukf.beta", p.beta, p.beta.abs() <= 1000.0, "lie in [−1000, 1000]"),
        ("ukf.kappa", p.kappa, p.kappa > -(N as f64) && p.kappa <= 1000.0, "lie in (−6, 1000] (n + κ > 0, n = 6)"),
    ];
    for (field, v, ok, rule) in checks {
        if !ok {
            return Err(Error::range(Kind::Range, field, rule, Num(v)));
        }
    }
    Ok(p)
}

/// 1234567 as "1,234,567".
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

// The config's objects read as their derived `Deserialize` reads them (the
// same values, the same errors), through `Plain::read_fields`: the fields
// in their declared order, the container's defaults as the start.

fn partial_state(value: Plain) -> Result<PartialState> {
    let mut state = PartialState::default();
    value.read_fields(&KEYS, &mut |i, v| {
        let s = &mut state;
        let key = match i {
            0 => &mut s.force,
            1 => &mut s.alpha_deg,
            2 => &mut s.beta_deg,
            3 => &mut s.gamma_deg,
            4 => &mut s.y,
            _ => &mut s.z,
        };
        *key = v.optional()?;
        Ok(())
    })?;
    Ok(state)
}

fn geometry(value: Plain) -> Result<Geometry> {
    let mut g = Geometry::default();
    value.read_fields(&["r", "l"], &mut |i, v| {
        *(if i == 0 { &mut g.r } else { &mut g.l }) = v.read()?;
        Ok(())
    })?;
    Ok(g)
}

fn ukf_params(value: Plain) -> Result<UkfParams> {
    let mut p = UkfParams::default();
    value.read_fields(&["alpha", "beta", "kappa"], &mut |i, v| {
        match i {
            0 => p.alpha = v.read()?,
            1 => p.beta = v.read()?,
            _ => p.kappa = v.read()?,
        }
        Ok(())
    })?;
    Ok(p)
}

fn mismatch(value: Plain) -> Result<Mismatch> {
    let mut m = Mismatch::default();
    value.read_fields(&["compliance_deg_per_newton", "sensor_bias"], &mut |i, v| {
        match i {
            0 => m.compliance_deg_per_newton = v.read()?,
            _ => m.sensor_bias = v.read()?,
        }
        Ok(())
    })?;
    Ok(m)
}

fn tare(value: Plain) -> Result<Tare> {
    let mut t = Tare::default();
    value.read_fields(&["samples", "readings"], &mut |i, v| {
        match i {
            0 => t.samples = v.optional()?,
            _ => t.readings = v.optional()?,
        }
        Ok(())
    })?;
    Ok(t)
}

impl ScenarioConfig {
    /// The fields in their declared order, as serde's derive names them.
    pub const FIELDS: &'static [&'static str] = &[
        "preset",
        "truth",
        "initial",
        "prior_sigma",
        "tolerance",
        "noise_sigma",
        "measurement_sigma",
        "samples_per_contact",
        "sample_period_s",
        "geometry",
        "seed",
        "covariance_update",
        "filter",
        "ukf",
        "turn_map",
        "strategy",
        "moves",
        "max_contacts",
        "tilt_deg",
        "mismatch",
        "measurements",
        "record_trace",
        "tare",
        "gate",
    ];

    /// Read a config from a plain value, as `runScenario` does. Recorded
    /// measurements that come as packed numbers (a `Float64Array` per
    /// contact, or rows of six numbers) are taken in bulk; everything else,
    /// and any measurements of another shape, is read field by field, so that
    /// an error names its path.
    pub fn from_plain(value: Plain) -> Result<Self> {
        let Plain::Object(mut entries) = value else {
            return Err(Error::new(Kind::Type, "", format!("invalid type: expected an object, got {}", value.kind())));
        };
        let bulk = entries
            .iter()
            .position(|(k, _)| k == "measurements")
            .and_then(|i| bulk_measurements(&entries[i].1).map(|m| (i, m)));
        let measurements = bulk.map(|(i, m)| {
            entries.remove(i);
            m
        });
        let mut config = ScenarioConfig::default();
        Plain::Object(entries).read_fields(Self::FIELDS, &mut |i, v| {
            let c = &mut config;
            match i {
                0 => c.preset = v.optional()?,
                1 => c.truth = v.optional_with(partial_state)?,
                2 => c.initial = v.optional_with(partial_state)?,
                3 => c.prior_sigma = v.optional_with(partial_state)?,
                4 => c.tolerance = v.optional_with(partial_state)?,
                5 => c.noise_sigma = v.optional()?,
                6 => c.measurement_sigma = v.optional()?,
                7 => c.samples_per_contact = v.optional()?,
                8 => c.sample_period_s = v.optional()?,
                9 => c.geometry = v.optional_with(geometry)?,
                10 => c.seed = v.optional()?,
                11 => c.covariance_update = v.optional()?,
                12 => c.filter = v.optional()?,
                13 => c.ukf = v.optional_with(ukf_params)?,
                14 => c.turn_map = v.optional()?,
                15 => c.strategy = v.optional()?,
                16 => c.moves = v.optional()?,
                17 => c.max_contacts = v.optional()?,
                18 => c.tilt_deg = v.optional()?,
                19 => c.mismatch = v.optional_with(mismatch)?,
                20 => c.measurements = v.optional()?,
                21 => c.record_trace = v.optional()?,
                22 => c.tare = v.optional_with(tare)?,
                _ => c.gate = v.optional()?,
            }
            Ok(())
        })?;
        if measurements.is_some() {
            config.measurements = measurements;
        }
        Ok(config)
    }

    /// Merge over the preset and check every value; the error names the field.
    pub fn resolve(&self) -> Result<Setup> {
        let preset = self.preset.unwrap_or(Preset::PaperSeq1).values();
        let PresetValues { truth, initial, prior_sigma, noise_sigma, sample_period_s, moves: preset_moves, mismatch } =
            preset;
        let recorded = self.measurements.is_some();

        let initial = check_contact_state("initial", &self.initial.unwrap_or_default().over(initial))?;
        let prior_sigma = all_positive("prior_sigma", &self.prior_sigma.unwrap_or_default().over(prior_sigma))?;
        let tolerance = all_positive("tolerance", &self.tolerance.unwrap_or_default().over(DEFAULT_TOLERANCE))?;
        let measurement_sigma = self.measurement_sigma.as_ref().map(|s| sigmas("measurement_sigma", s)).transpose()?;
        let sample_period_s = positive("sample_period_s", self.sample_period_s.unwrap_or(sample_period_s))?;
        let geometry = self.geometry.unwrap_or_default();
        check_geometry(&geometry, "geometry.")?;
        let tilt_deg = self.tilt_deg.unwrap_or(PAPER_TILT_DEG);
        if !(tilt_deg.is_finite() && tilt_deg > 0.0 && tilt_deg <= MAX_RANDOM_TILT_DEG) {
            return Err(Error::range(
                Kind::Range,
                "tilt_deg",
                format!("lie in (0°, {MAX_RANDOM_TILT_DEG}°]"),
                Num(tilt_deg),
            ));
        }
        let max_contacts = self.max_contacts.unwrap_or(DEFAULT_MAX_CONTACTS);
        if !(1..=MAX_CONTACTS).contains(&max_contacts) {
            return Err(Error::range(Kind::Range, "max_contacts", format!("lie in 1..={MAX_CONTACTS}"), max_contacts));
        }
        let record_trace = self.record_trace.unwrap_or(false);
        let seed = self.seed.unwrap_or(0);

        // Which moves, and who picks them.
        let kind = match (self.strategy, self.preset, &self.moves) {
            (Some(k), _, _) => k,
            (None, _, Some(_)) => StrategyKind::Scripted,
            (None, Some(_), None) => StrategyKind::Scripted,
            (None, None, None) if recorded => StrategyKind::Scripted,
            (None, None, None) => StrategyKind::Random,
        };
        // Recorded data follows only the moves given with it.
        let moves = match (&self.moves, recorded) {
            (Some(m), _) => m.clone(),
            (None, true) => Vec::new(),
            (None, false) => preset_moves,
        };
        check_moves(&moves)?;
        if recorded && kind != StrategyKind::Scripted {
            return Err(Error::new(
                Kind::Type,
                "strategy",
                format!(
                    "recorded measurements follow the moves that were made; use \"scripted\" with moves, not \"{}\"",
                    kind.name()
                ),
            ));
        }
        if kind == StrategyKind::Scripted && moves.len() + 1 > max_contacts {
            return Err(Error::new(
                Kind::Range,
                "moves",
                format!(
                    "{} moves make {} contacts, more than max_contacts ({max_contacts})",
                    moves.len(),
                    moves.len() + 1
                ),
            ));
        }
        let strategy = Strategy::new(kind, seed, moves.clone());

        let mut tare_sigma = None;
        let data = match &self.measurements {
            Some(contacts) => {
                for (field, given) in [
                    ("truth", self.truth.is_some()),
                    ("noise_sigma", self.noise_sigma.is_some()),
                    ("samples_per_contact", self.samples_per_contact.is_some()),
                    ("mismatch", self.mismatch.is_some()),
                ] {
                    if given {
                        return Err(Error::new(
                            Kind::Type,
                            field,
                            "only simulated runs take it; recorded measurements bring their own data",
                        ));
                    }
                }
                if contacts.is_empty() {
                    return Err(Error::range(Kind::Range, "measurements", "hold at least one contact", "none"));
                }
                if contacts.len() > max_contacts {
                    return Err(Error::new(
                        Kind::Range,
                        "measurements",
                        format!("{} contacts, more than max_contacts ({max_contacts})", contacts.len()),
                    ));
                }
                if moves.len() + 1 != contacts.len() {
                    return Err(Error::new(
                        Kind::Range,
                        "moves",
                        format!(
                            "recorded data with {} contacts needs {} moves (moves[m] precedes contact m+2), got {}",
                            contacts.len(),
                            contacts.len() - 1,
                            moves.len()
                        ),
                    ));
                }
                let total: usize = contacts.iter().map(RecordedContact::len).sum();
                if total > MAX_RUN_SAMPLES {
                    return Err(Error::range(
                        Kind::Budget,
                        "measurements",
                        format!("hold at most {} samples in all", thousands(MAX_RUN_SAMPLES as u64)),
                        thousands(total as u64),
                    ));
                }
                if record_trace && total > MAX_TRACE_SAMPLES {
                    return Err(Error::range(
                        Kind::Budget,
                        "measurements",
                        format!(
                            "hold at most {} samples in all when record_trace is on",
                            thousands(MAX_TRACE_SAMPLES as u64)
                        ),
                        thousands(total as u64),
                    ));
                }
                let mut out = Vec::with_capacity(contacts.len());
                for (m, rows) in contacts.iter().enumerate() {
                    let needed = if measurement_sigma.is_some() || self.tare.is_some() { 1 } else { 2 };
                    if rows.len() < needed {
                        return Err(Error::new(
                            Kind::Range,
                            format!("measurements[{m}]"),
                            format!(
                                "{} sample(s); a contact needs at least {needed}{}",
                                rows.len(),
                                if needed == 2 {
                                    " to work out R from its data (or give measurement_sigma)"
                                } else {
                                    ""
                                }
                            ),
                        ));
                    }
                    if rows.len() > MAX_SAMPLES {
                        return Err(Error::new(
                            Kind::Range,
                            format!("measurements[{m}]"),
                            format!("{} samples, more than {MAX_SAMPLES}", rows.len()),
                        ));
                    }
                    // The field is named only when a value is refused: this runs per number.
                    for (k, row) in rows.iter().enumerate() {
                        if let Some(c) = row.0.iter().position(|v| !(v.is_finite() && v.abs() <= MAX_WRENCH)) {
                            wrench_value(&format!("measurements[{m}][{k}][{c}] ({})", CHANNELS[c]), row.0[c])?;
                        }
                    }
                    out.push(rows.iter().map(|r| Wrench::from(r.0)).collect());
                }
                if let Some(tare) = &self.tare {
                    let (bias, variance) = tare_of(tare, &mut out[0])?;
                    for z in out.iter_mut().flatten() {
                        *z -= bias;
                    }
                    tare_sigma = Some(variance.map(f64::sqrt));
                }
                Data::Recorded { contacts: out }
            }
            None => {
                if self.tare.is_some() {
                    return Err(Error::new(
                        Kind::Type,
                        "tare",
                        "only recorded measurements take it; a simulated sensor has no bias to tare",
                    ));
                }
                let truth = check_contact_state("truth", &self.truth.unwrap_or_default().over(truth))?;
                let noise_sigma = sigmas("noise_sigma", self.noise_sigma.as_ref().unwrap_or(&noise_sigma))?;
                let samples_per_contact = self.samples_per_contact.unwrap_or(DEFAULT_SAMPLES);
                let needed = if measurement_sigma.is_some() { 1 } else { 2 };
                if !(needed..=MAX_SAMPLES).contains(&samples_per_contact) {
                    return Err(Error::range(
                        Kind::Range,
                        "samples_per_contact",
                        format!(
                            "lie in {needed}..={MAX_SAMPLES}{}",
                            if needed == 2 { " (R is worked out from each contact's samples)" } else { "" }
                        ),
                        samples_per_contact,
                    ));
                }
                let (limit, why) = if record_trace {
                    (MAX_TRACE_SAMPLES, "the memory of a run that records its traces")
                } else {
                    (MAX_RUN_SAMPLES, "the work of one run")
                };
                let what = "samples per contact × max_contacts";
                within_budget("samples_per_contact", what, samples_per_contact, max_contacts, limit, why)?;
                let mismatch = self.mismatch.unwrap_or(if self.preset == Some(Preset::Experiment) {
                    mismatch
                } else {
                    Mismatch::default()
                });
                let c = mismatch.compliance_deg_per_newton;
                if !(c.is_finite() && c.abs() <= 90.0) {
                    return Err(Error::range(
                        Kind::Range,
                        "mismatch.compliance_deg_per_newton",
                        "be a finite number within ±90",
                        Num(c),
                    ));
                }
                for (c, &v) in mismatch.sensor_bias.iter().enumerate() {
                    wrench_value(&format!("mismatch.sensor_bias[{c}] ({})", CHANNELS[c]), v)?;
                }
                let sim = Simulator {
                    geometry,
                    noise_sigma,
                    samples_per_contact,
                    mismatch,
                    rng: Rng::new(seed, NOISE_STREAM),
                };
                Data::Simulated { sim, truth }
            }
        };

        let filter = self.filter.unwrap_or_default();
        let (path, samples): (&str, Vec<usize>) = match &data {
            Data::Recorded { contacts } => ("measurements", contacts.iter().map(Vec::len).collect()),
            Data::Simulated { sim, .. } => ("max_contacts", vec![sim.samples_per_contact; max_contacts]),
        };
        let work = filter.work(samples.iter().copied());
        if work > MAX_RUN_WORK {
            let shape = match &data {
                Data::Recorded { .. } => {
                    format!("{} samples in {} contacts", thousands(samples.iter().sum::<usize>() as u64), samples.len())
                }
                Data::Simulated { sim, .. } => {
                    format!("{} samples × {max_contacts} contacts", thousands(sim.samples_per_contact as u64))
                }
            };
            return Err(Error::range(
                Kind::Budget,
                path,
                format!(
                    "keep the run's work at most {} EKF samples (the work of one run; {})",
                    thousands(MAX_RUN_WORK),
                    FilterKind::WORK_NOTE
                ),
                format!("{shape} with the {} filter = {}", filter.name(), thousands(work)),
            ));
        }

        let gate_nis = match self.gate {
            None => None,
            Some(p) if (0.5..1.0).contains(&p) => Some(chi2_quantile(p, INFORMATIVE.len())),
            Some(p) => {
                return Err(Error::range(
                    Kind::Range,
                    "gate",
                    "be a probability from 0.5 up to, not including, 1 (e.g. 0.999)",
                    Num(p),
                ))
            }
        };

        Ok(Setup {
            gate_nis,
            geometry,
            initial,
            prior_sigma,
            tolerance,
            measurement_sigma: measurement_sigma.or(tare_sigma),
            form: self.covariance_update.unwrap_or_default(),
            filter,
            ukf: check_ukf(self.ukf.unwrap_or_default())?,
            turn_map: self.turn_map.unwrap_or_default(),
            strategy,
            max_contacts,
            tilt_deg,
            sample_period_s,
            data,
            record_trace,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// `from_plain`'s own walk reads every config as the derived
    /// `Deserialize` does: the same config, or the same error (kind, path,
    /// message).
    #[test]
    fn from_plain_reads_as_the_derive_does() {
        let table: Vec<serde_json::Value> =
            serde_json::from_str(include_str!("../../tests/data/bad-configs.json")).unwrap();
        let mut configs: Vec<serde_json::Value> = table.iter().map(|case| case["config"].clone()).collect();
        configs.extend(
            [
                r#"{}"#,
                r#"{"preset": "experiment", "seed": 3, "truth": null, "moves": ["turn", {"tilt_deg": 26}]}"#,
                r#"{"bogus": 1, "seed": "x"}"#,
                r#"{"seed": "x", "bogus": 1}"#,
                r#"{"geometry": {"r": 0.01, "l": 0.1, "q": 1}}"#,
                r#"{"geometry": [0.01, 0.1]}"#,
                r#"{"ukf": {"alpha": "a"}}"#,
                r#"{"tare": {"samples": 10, "readings": 3}}"#,
                r#"{"mismatch": {"sensor_bias": [1, 2]}}"#,
                r#"{"record_trace": 1, "gate": true}"#,
                r#"{"measurements": [[[1, 2, 3, 4, 5, 6]], [1, 2, 3, 4, 5, 6]], "moves": ["turn"]}"#,
                r#"{"measurements": [[[1, 2, 3, 4, 5, "x"]]]}"#,
                r#"{"filter": "kalman"}"#,
                r#"{"covariance_update": 5, "turn_map": "eq17"}"#,
                r#"{"strategy": "greedy", "max_contacts": 1.5, "tilt_deg": null}"#,
                r#"{"truth": {"force": 5, "y": null}, "initial": {"z": "x"}, "tolerance": null}"#,
                r#"{"prior_sigma": {"alpha": 3}}"#,
                r#"{"geometry": {"r": null}}"#,
                r#"{"geometry": {"l": 0.2}, "ukf": {"kappa": 1, "beta": 3}}"#,
                r#"{"ukf": {"gamma": 1}}"#,
                r#"{"mismatch": {"compliance_deg_per_newton": 0.1}}"#,
                r#"{"mismatch": {"bias": 1}}"#,
                r#"{"mismatch": {"sensor_bias": null}}"#,
                r#"{"tare": {"samples": null, "readings": [[1, 2, 3, 4, 5, 6], [1, 2, 3, 4, 5, 7]]}}"#,
                r#"{"tare": {"rows": 2}}"#,
                r#"{"tare": []}"#,
            ]
            .map(|json| serde_json::from_str(json).unwrap()),
        );
        for json in configs {
            let plain: Plain = serde_json::from_value(json.clone()).unwrap();
            let derived = plain.clone().read::<ScenarioConfig>();
            assert_eq!(ScenarioConfig::from_plain(plain), derived, "{json}");
        }
        // A key given twice (JSON allows it) is refused as the derive refuses it.
        let twice = || Plain::Object(vec![("seed".into(), Plain::Number(1.0)), ("seed".into(), Plain::Number(2.0))]);
        let e = ScenarioConfig::from_plain(twice()).unwrap_err();
        assert_eq!(Err(e.clone()), twice().read::<ScenarioConfig>());
        assert_eq!(e.to_string(), "duplicate field `seed`");
        let nested = Plain::Object(vec![(
            "truth".into(),
            Plain::Object(vec![("y".into(), Plain::Number(0.0)), ("y".into(), Plain::Number(0.0))]),
        )]);
        let e = ScenarioConfig::from_plain(nested.clone()).unwrap_err();
        assert_eq!(Err(e.clone()), nested.read::<ScenarioConfig>());
        assert_eq!(e.to_string(), "truth: duplicate field `y`");
        let e = ScenarioConfig::from_plain(Plain::Object(vec![("bogus".into(), Plain::Null)])).unwrap_err();
        assert_eq!(e.path, "bogus");
        assert!(e.to_string().starts_with("bogus: unknown field `bogus`, expected one of `preset`, `truth`"), "{e}");
        assert!(e.to_string().ends_with("`tare`, `gate`"), "{e}");
    }

    #[test]
    fn junk_after_the_items_and_states_by_position_are_refused() {
        let read =
            |json: &str| -> Result<ScenarioConfig, Error> { serde_json::from_str::<Plain>(json).unwrap().read() };
        let e = read(r#"{"noise_sigma": [0.2, 0.2, 0.2, 0.01, 0.01, 0.01, "junk", {}]}"#).unwrap_err();
        assert_eq!(e.path, "noise_sigma");
        assert!(e.to_string().contains("expected 6 items, got 8"), "{e}");
        let e = read(r#"{"truth": [5, 38, 7, 3, 0.0093, 0.0074]}"#).unwrap_err();
        assert!(e.to_string().contains("truth: invalid type: sequence, expected an object"), "{e}");
        let packed = Plain::Object(vec![("noise_sigma".into(), Plain::Numbers(vec![0.2; 7]))]);
        assert!(packed.read::<ScenarioConfig>().is_err());
    }
}
