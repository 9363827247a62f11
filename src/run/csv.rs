//! The CSV files a researcher brings and takes away: recorded wrenches in,
//! samples, traces and covariances out.
//!
//! A wrench file has a header naming `Fx, Fy, Fz, Mx, My, Mz` in any order
//! (N and N·m; a unit after the name, "Fx (N)" or "Fx [N]", is allowed),
//! optionally `t` (s) and `contact` (a whole number from 1). With a `contact`
//! column one file holds every contact; without one it holds one contact.
//! Commas, semicolons or tabs separate the fields; blank lines and lines
//! starting with `#` are skipped.

use crate::error::{Error, Kind, Num, Result};
use crate::model::state::{CHANNELS, KEYS, M, N, SI_UNITS, TO_USER};
use crate::run::config::MAX_CONTACTS;
use crate::run::plain::Plain;
use crate::run::session::Session;
use serde::{Deserialize, Serialize};

/// The states as the covariance CSV names them, before their SI unit.
const SI_NAMES: [&str; N] = ["force", "alpha", "beta", "gamma", "y", "z"];

/// The largest file read, in bytes, and the most data rows.
pub const MAX_BYTES: usize = 50 * 1024 * 1024;
/// The most data rows a CSV file may have.
pub const MAX_ROWS: usize = 1_000_000;

/// The contacts of a wrench file, in contact order, each a list of
/// `[Fx, Fy, Fz, Mx, My, Mz]` rows: what `runScenario` takes as
/// `measurements`.
pub type Measurements = Vec<Vec<[f64; M]>>;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Column {
    Channel(usize),
    Time,
    Contact,
    Ignored,
}

/// What a column's name says it holds: a channel (`Fx … Mz`, ATI's `Tx …
/// Tz`, ROS's `field.wrench.force.x` or `field.force.x`), the time (`t`,
/// `time`, `timestamp`, ROS's `%time` and `field.header.stamp`), the
/// contact number, or nothing this tool reads.
fn column_of(bare: &str) -> Column {
    let name = bare.to_ascii_lowercase();
    let ros = name.strip_prefix("field.").map(|f| f.strip_prefix("wrench.").unwrap_or(f));
    let axis = |a: &str| ["x", "y", "z"].iter().position(|x| *x == a);
    if let Some(field) = ros {
        if let Some(c) = field.strip_prefix("force.").and_then(axis) {
            return Column::Channel(c);
        }
        if let Some(c) = field.strip_prefix("torque.").and_then(axis) {
            return Column::Channel(3 + c);
        }
        if field == "header.stamp" {
            return Column::Time;
        }
        return Column::Ignored;
    }
    match name.as_str() {
        "t" | "time" | "timestamp" | "%time" => Column::Time,
        "contact" => Column::Contact,
        _ => {
            let mut chars = name.chars();
            match (chars.next(), chars.next().and_then(|c| axis(&c.to_string())), chars.next()) {
                (Some('f'), Some(c), None) => Column::Channel(c),
                (Some('m' | 't'), Some(c), None) => Column::Channel(3 + c),
                _ => Column::Ignored,
            }
        }
    }
}

/// A column's name and the unit after it: `Fx (N)`, `Fx [N]`, `Mx N·mm`
/// is not read as a unit (a unit goes in brackets).
fn name_and_unit(field: &str) -> (&str, Option<&str>) {
    let field = field.trim();
    match field.find(['(', '[']) {
        Some(k) => {
            let unit = field[k + 1..].trim_end_matches([')', ']']).trim();
            (field[..k].trim(), Some(unit))
        }
        None => (field, None),
    }
}

/// The units a header may give, with their factor to SI; `None`: counts.
const FORCE_UNITS: [(&str, &str, Option<f64>); 4] = [
    ("n", "N", Some(1.0)),
    ("kn", "kN", Some(1000.0)),
    ("lbf", "lbf", Some(4.448_221_615_260_5)),
    ("counts", "counts", None),
];
const TORQUE_UNITS: [(&str, &str, Option<f64>); 8] = [
    ("nm", "N·m", Some(1.0)),
    ("nmm", "N·mm", Some(1e-3)),
    ("ncm", "N·cm", Some(1e-2)),
    ("lbfin", "lbf·in", Some(0.112_984_829_027_616_7)),
    ("inlbf", "lbf·in", Some(0.112_984_829_027_616_7)),
    ("lbfft", "lbf·ft", Some(1.355_817_948_331_400_4)),
    ("ftlbf", "lbf·ft", Some(1.355_817_948_331_400_4)),
    ("counts", "counts", None),
];
const TIME_UNITS: [(&str, &str, Option<f64>); 5] = [
    ("s", "s", Some(1.0)),
    ("ms", "ms", Some(1e-3)),
    ("us", "µs", Some(1e-6)),
    ("µs", "µs", Some(1e-6)),
    ("ns", "ns", Some(1e-9)),
];

/// The force and the torque units the importer reads, as a person spells
/// them (the page's lists).
pub fn import_units() -> (Vec<&'static str>, Vec<&'static str>) {
    (distinct(&FORCE_UNITS), distinct(&TORQUE_UNITS))
}

/// The units of a table, each once, in its order.
fn distinct(table: &[(&str, &'static str, Option<f64>)]) -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for (_, n, _) in table {
        if !out.contains(n) {
            out.push(n);
        }
    }
    out
}

/// `unit` looked up in `table`, spelled any common way: `N·mm`, `N-mm`,
/// `Nmm`, `N*mm`, `N mm`, `N.mm` are one unit.
fn unit_in(table: &[(&str, &'static str, Option<f64>)], unit: &str) -> Option<(&'static str, Option<f64>)> {
    // ASCII case only (µ has none to fold), and the Greek mu read as the micro sign.
    let key: String = unit
        .chars()
        .filter(|c| !matches!(c, ' ' | '·' | '⋅' | '*' | '-' | '.' | '×'))
        .map(|c| if c == 'μ' { 'µ' } else { c.to_ascii_lowercase() })
        .collect();
    let key = if key == "count" || key == "cts" { "counts".to_string() } else { key };
    table.iter().find(|(k, _, _)| *k == key).map(|&(_, name, factor)| (name, factor))
}

/// How a log is read where its header does not say: the column of each
/// channel, the units of unit-less columns, and the counts of a sensor
/// that logs raw counts. Every field is optional.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportOptions {
    /// The header name of a column for any of `Fx, Fy, Fz, Mx, My, Mz, t,
    /// contact` whose name the file spells its own way: `{ "Fx": "force_1" }`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub columns: Option<ColumnMap>,
    /// The unit of force columns whose header gives none (default N):
    /// N, kN, lbf or counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_unit: Option<String>,
    /// The unit of torque columns whose header gives none (default N·m):
    /// N·m, N·mm, N·cm, lbf·in, lbf·ft or counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_unit: Option<String>,
    /// Counts per newton, for force columns in counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub counts_per_force: Option<f64>,
    /// Counts per newton-metre, for torque columns in counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub counts_per_torque: Option<f64>,
}

/// Which header name holds each column this tool reads.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct ColumnMap {
    /// The column of the force along x (N unless its header gives a unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub Fx: Option<String>,
    /// The column of the force along y.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub Fy: Option<String>,
    /// The column of the force along z.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub Fz: Option<String>,
    /// The column of the moment about x (N·m unless its header gives a unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub Mx: Option<String>,
    /// The column of the moment about y.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub My: Option<String>,
    /// The column of the moment about z.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub Mz: Option<String>,
    /// The time column (s unless its header gives a unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<String>,
    /// The contact number's column (1, 2, …).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<String>,
}

impl ImportOptions {
    /// The fields in their declared order, as serde's derive names them.
    const FIELDS: &'static [&'static str] =
        &["columns", "force_unit", "torque_unit", "counts_per_force", "counts_per_torque"];

    /// Read from a plain value as the derived `Deserialize` reads it (the
    /// same options, or the same error), in one walk compiled once.
    pub fn from_plain(value: Plain) -> Result<Self> {
        let mut options = ImportOptions::default();
        value.read_fields(Self::FIELDS, &mut |i, v| {
            let o = &mut options;
            match i {
                0 => o.columns = if v == Plain::Null { None } else { Some(ColumnMap::from_plain(v)?) },
                1 => o.force_unit = v.optional()?,
                2 => o.torque_unit = v.optional()?,
                3 => o.counts_per_force = v.optional()?,
                _ => o.counts_per_torque = v.optional()?,
            }
            Ok(())
        })?;
        Ok(options)
    }
}

impl ColumnMap {
    /// The fields in their declared order, as serde's derive names them.
    const FIELDS: &'static [&'static str] = &["Fx", "Fy", "Fz", "Mx", "My", "Mz", "t", "contact"];

    /// Read from a plain value as the derived `Deserialize` reads it.
    pub fn from_plain(value: Plain) -> Result<Self> {
        let mut map = ColumnMap::default();
        value.read_fields(Self::FIELDS, &mut |i, v| {
            let m = &mut map;
            let column = match i {
                0 => &mut m.Fx,
                1 => &mut m.Fy,
                2 => &mut m.Fz,
                3 => &mut m.Mx,
                4 => &mut m.My,
                5 => &mut m.Mz,
                6 => &mut m.t,
                _ => &mut m.contact,
            };
            *column = v.optional()?;
            Ok(())
        })?;
        Ok(map)
    }

    /// Each column mapped, with the header name that holds it.
    fn mapped(&self) -> impl Iterator<Item = (&'static str, Column, &str)> {
        let channels = [&self.Fx, &self.Fy, &self.Fz, &self.Mx, &self.My, &self.Mz];
        let rest = [(&self.t, "t", Column::Time), (&self.contact, "contact", Column::Contact)];
        channels
            .into_iter()
            .enumerate()
            .map(|(c, v)| (v, CHANNELS[c], Column::Channel(c)))
            .chain(rest)
            .filter_map(|(v, key, column)| v.as_deref().map(|name| (key, column, name)))
    }
}

/// One column of an imported log, as it was read.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImportedColumn {
    /// The header's text.
    pub name: String,
    /// `Fx … Mz`, `t`, `contact`, or `ignored`.
    pub role: String,
    /// The unit read (`N·mm`, `counts`, `s`…), or `""`.
    pub unit: String,
    /// The unit was not in the header: the option's, or SI.
    pub assumed: bool,
    /// The factor to SI (N, N·m, s) each value was multiplied by.
    pub to_si: f64,
}

/// A wrench log read: its contacts in SI units, and how it was read.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WrenchImport {
    /// One array of `[Fx, Fy, Fz, Mx, My, Mz]` rows (N, N·m) per contact:
    /// what `runScenario` takes as `measurements`.
    #[cfg_attr(target_arch = "wasm32", tsify(type = "WrenchRow[][]"))]
    pub measurements: Measurements,
    /// The median step of the time column within a contact, in s; `None`
    /// without one.
    pub sample_period_s: Option<f64>,
    /// Every column of the header, in order.
    pub columns: Vec<ImportedColumn>,
    /// The 1-based line of the header; lines before it (a logger's
    /// metadata) are skipped.
    pub header_line: usize,
}

/// The fields of one line, split at `delimiter`; a field may be quoted
/// (`"Fx (N)"`, with `""` for a quote inside), as spreadsheets write them.
fn fields(line: &str, delimiter: char) -> std::result::Result<Vec<String>, &'static str> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    loop {
        // Leading blanks, then an optional quoted part.
        while chars.peek().is_some_and(|c| *c == ' ' && delimiter != ' ') {
            chars.next();
        }
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next() {
                    None => return Err("a quoted field is not closed on its line"),
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        field.push('"');
                    }
                    Some('"') => break,
                    Some(c) => field.push(c),
                }
            }
            while chars.peek().is_some_and(|c| *c == ' ') {
                chars.next();
            }
            match chars.peek() {
                None => {}
                Some(c) if *c == delimiter => {}
                Some(_) => return Err("text follows a closing quote"),
            }
        }
        loop {
            match chars.next() {
                None => {
                    out.push(std::mem::take(&mut field));
                    return Ok(out);
                }
                Some(c) if c == delimiter => {
                    out.push(std::mem::take(&mut field));
                    break;
                }
                Some(c) => field.push(c),
            }
        }
    }
}

fn format_error(line: usize, column: Option<(usize, &str)>, message: impl Into<String>) -> Error {
    let path = match column {
        Some((k, "")) => format!("line {line}, column {k}"),
        Some((k, name)) => format!("line {line}, column {k} ({name})"),
        None => format!("line {line}"),
    };
    Error::new(Kind::Format, path, message)
}

/// Lines before the header a file may hold (a logger's metadata).
pub const MAX_METADATA_LINES: usize = 200;

/// Read a wrench file with no options; an error names the line (1-based)
/// and column.
pub fn parse_wrench_csv(text: &str) -> Result<Measurements> {
    import_wrench_csv(text, &ImportOptions::default()).map(|i| i.measurements)
}

/// The lines of `text` that hold something: 1-based numbers, comments
/// (`#`) and blank lines left out.
fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r'))).filter(|(_, l)| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#')
    })
}

/// The delimiter of a line: comma, semicolon or tab, whichever it holds.
fn delimiter_of(line: &str) -> char {
    [',', ';', '\t'].into_iter().find(|d| line.contains(*d)).unwrap_or(',')
}

/// A log's header: its 1-based line and its column names.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CsvHeader {
    /// The header's line, 1-based.
    pub line: usize,
    /// Its column names, in order.
    pub names: Vec<String>,
    /// The channels (`Fx … Mz`) no column names or maps: a page asks the
    /// user to map them.
    pub unmatched: Vec<String>,
}

impl CsvHeader {
    fn new(line: usize, names: Vec<String>, options: &ImportOptions) -> Result<CsvHeader> {
        let roles = roles(line, &names, options)?;
        let unmatched =
            (0..M).filter(|c| !roles.contains(&Column::Channel(*c))).map(|c| CHANNELS[c].to_string()).collect();
        Ok(CsvHeader { line, names, unmatched })
    }
}

/// The header's line and names, as [`import_wrench_csv`] would take them:
/// the first line that names three channels or more (or a column of
/// `options.columns`), else the line before the first line of numbers,
/// for the page to offer its columns to map.
pub fn wrench_csv_header(text: &str, options: &ImportOptions) -> Result<CsvHeader> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mapped: Vec<&str> = options.columns.iter().flat_map(ColumnMap::mapped).map(|(_, _, name)| name).collect();
    let mut previous: Option<(usize, Vec<String>)> = None;
    for (line, content) in content_lines(text).take(MAX_METADATA_LINES + 1) {
        let names: Vec<String> = match fields(content, delimiter_of(content)) {
            Ok(f) => f.into_iter().map(|n| n.trim().to_string()).collect(),
            Err(_) => continue,
        };
        let channels = names
            .iter()
            .filter(|n| mapped.contains(&n.as_str()) || matches!(column_of(name_and_unit(n).0), Column::Channel(_)))
            .count();
        if channels >= 3 {
            return CsvHeader::new(line, names, options);
        }
        let numbers = names.iter().filter(|n| n.parse::<f64>().is_ok()).count();
        if names.len() >= 6 && numbers * 2 >= names.len() {
            return match previous {
                Some((line, names)) => CsvHeader::new(line, names, options),
                None => Err(format_error(
                    line,
                    None,
                    "missing header: the first line holds numbers; expected column names Fx, Fy, Fz, Mx, My, Mz",
                )),
            };
        }
        previous = Some((line, names));
    }
    match previous {
        None => Err(Error::new(Kind::Format, "", "the file is empty: expected a header naming Fx, Fy, Fz, Mx, My, Mz")),
        Some(_) => Err(Error::new(
            Kind::Format,
            "",
            format!(
                "no header in the first {MAX_METADATA_LINES} lines names Fx, Fy, Fz, Mx, My, Mz (or Tx, Ty, Tz, or \
                 ROS's field.wrench.force.x …), and no line of numbers follows one"
            ),
        )),
    }
}

/// What each header name stands for: a column `options.columns` maps, else
/// what its name says (of several time columns, the sensor's own stamp,
/// then a plain time, then ROS's time of receipt, `%time`).
fn roles(line: usize, names: &[String], options: &ImportOptions) -> Result<Vec<Column>> {
    let mut mapped: Vec<(Column, &str)> = Vec::new();
    for (key, column, name) in options.columns.iter().flat_map(ColumnMap::mapped) {
        if let Some((other, _)) = mapped.iter().find(|(_, n)| *n == name) {
            let other = match other {
                Column::Channel(c) => CHANNELS[*c],
                Column::Time => "t",
                _ => "contact",
            };
            return Err(Error::new(
                Kind::Range,
                format!("columns.{key}"),
                format!("\"{name}\" is mapped to {other} already; each column holds one quantity"),
            ));
        }
        if !names.iter().any(|n| n == name) {
            return Err(Error::new(
                Kind::Range,
                format!("columns.{key}"),
                format!("the header (line {line}) has no column \"{name}\"; it has {}", quoted(names)),
            ));
        }
        mapped.push((column, name));
    }
    let rank = |name: &str| match name_and_unit(name).0 {
        n if column_of(n) != Column::Time => None,
        "field.header.stamp" => Some(0),
        "%time" => Some(2),
        _ => Some(1),
    };
    let time = (0..names.len()).filter_map(|k| rank(&names[k]).map(|r| (r, k))).min().map(|(_, k)| k);
    let mut out: Vec<Column> = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let automatic = match column_of(name_and_unit(name).0) {
            Column::Time if time != Some(k) => Column::Ignored,
            c => c,
        };
        let column = match mapped.iter().find(|(_, n)| n == name) {
            Some((c, _)) => *c,
            None if mapped.iter().any(|(c, _)| *c == automatic) => Column::Ignored,
            None => automatic,
        };
        if column != Column::Ignored && out.contains(&column) {
            return Err(format_error(line, Some((k + 1, "")), format!("\"{name}\" appears twice")));
        }
        out.push(column);
    }
    Ok(out)
}

/// The column each header name stands for, with its unit's factor to SI.
fn read_header(line: usize, names: &[String], options: &ImportOptions) -> Result<Vec<(Column, ImportedColumn)>> {
    let roles = roles(line, names, options)?;
    let si = |table: &[(&str, &'static str, Option<f64>)], given: &Option<String>, field: &str| -> Result<_> {
        match given {
            None => Ok((table[0].1, table[0].2, true)),
            Some(u) => unit_in(table, u).map(|(n, f)| (n, f, true)).ok_or_else(|| {
                Error::new(
                    Kind::Range,
                    field,
                    format!("\"{u}\" is not a unit this tool reads; expected {}", spelled(table)),
                )
            }),
        }
    };
    let force_default = si(&FORCE_UNITS, &options.force_unit, "force_unit")?;
    let torque_default = si(&TORQUE_UNITS, &options.torque_unit, "torque_unit")?;
    let counts = |per: Option<f64>, field: &str, what: &str, k: usize, name: &str| -> Result<f64> {
        match per {
            Some(c) if c.is_finite() && c > 0.0 => Ok(1.0 / c),
            Some(c) => Err(Error::range(Kind::Range, field, "be a positive finite number", Num(c))),
            None => Err(format_error(
                line,
                Some((k + 1, name)),
                format!("the column is in counts: give {field}, the sensor's counts per {what}"),
            )),
        }
    };
    let mut out: Vec<(Column, ImportedColumn)> = Vec::with_capacity(names.len());
    for (k, (name, &column)) in names.iter().zip(&roles).enumerate() {
        let (bare, unit) = name_and_unit(name);
        let at = Some((k + 1, name.as_str()));
        let (unit, factor, assumed) = match column {
            Column::Channel(c) => {
                let (table, default, what) = if c < 3 {
                    (&FORCE_UNITS[..], force_default, "force")
                } else {
                    (&TORQUE_UNITS[..], torque_default, "torque")
                };
                let (unit, factor, assumed) = match unit {
                    None => default,
                    Some(u) => match unit_in(table, u) {
                        Some((n, f)) => (n, f, false),
                        None => {
                            let other = if c < 3 { &TORQUE_UNITS[..] } else { &FORCE_UNITS[..] };
                            let why = if unit_in(other, u).is_some() {
                                format!("\"{u}\" is not a {what} unit")
                            } else {
                                format!("unknown {what} unit \"{u}\"")
                            };
                            return Err(format_error(line, at, format!("{why}; expected {}", spelled(table))));
                        }
                    },
                };
                let factor = match factor {
                    Some(f) => f,
                    None if c < 3 => counts(options.counts_per_force, "counts_per_force", "newton", k, name)?,
                    None => counts(options.counts_per_torque, "counts_per_torque", "newton-metre", k, name)?,
                };
                (unit, factor, assumed)
            }
            Column::Time => {
                // ROS writes nanoseconds, and says nothing.
                let ros = bare.starts_with('%') || bare.starts_with("field.");
                match unit {
                    None if ros => ("ns", 1e-9, true),
                    None => ("s", 1.0, true),
                    Some(u) => match unit_in(&TIME_UNITS, u) {
                        Some((n, Some(f))) => (n, f, false),
                        _ => {
                            return Err(format_error(
                                line,
                                at,
                                format!("unknown time unit \"{u}\"; expected {}", spelled(&TIME_UNITS)),
                            ))
                        }
                    },
                }
            }
            Column::Contact | Column::Ignored => ("", 1.0, false),
        };
        let role = match column {
            Column::Channel(c) => CHANNELS[c],
            Column::Time => "t",
            Column::Contact => "contact",
            Column::Ignored => "ignored",
        };
        out.push((
            column,
            ImportedColumn {
                name: name.clone(),
                role: role.to_string(),
                unit: unit.to_string(),
                assumed,
                to_si: factor,
            },
        ));
    }
    for (c, channel) in CHANNELS.iter().enumerate() {
        if !out.iter().any(|(col, _)| *col == Column::Channel(c)) {
            return Err(format_error(
                line,
                None,
                format!(
                    "the header has no {channel} column; it must name Fx, Fy, Fz, Mx, My, Mz (Tx, Ty, Tz, and ROS's \
                     field.wrench.force.x … are read too), or map it: its columns are {}",
                    quoted(names)
                ),
            ));
        }
    }
    Ok(out)
}

fn quoted(names: &[String]) -> String {
    names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
}

/// The units of a table as a person spells them: "N, kN, lbf or counts".
fn spelled(table: &[(&str, &'static str, Option<f64>)]) -> String {
    let names = distinct(table);
    let (last, rest) = names.split_last().expect("a unit table is not empty");
    format!("{} or {last}", rest.join(", "))
}

/// Read a wrench log: comment and metadata lines before its header, any
/// column order, the common names (ATI's, ROS's), units in the header
/// converted to SI, raw counts, a time column for the sample period, and
/// columns mapped by `options` where the names cannot be matched. An error
/// names the line (1-based) and column.
pub fn import_wrench_csv(text: &str, options: &ImportOptions) -> Result<WrenchImport> {
    if text.len() > MAX_BYTES {
        return Err(Error::range(
            Kind::Budget,
            "",
            format!("be at most {} MB, as this tool reads", MAX_BYTES / 1048576),
            format!("{:.1} MB", text.len() as f64 / 1048576.0),
        )
        .labelled("the file"));
    }
    // Excel's "CSV UTF-8" starts with a byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let CsvHeader { line: header_line, names, .. } = wrench_csv_header(text, options)?;
    let header = content_lines(text).find(|(l, _)| *l == header_line).map_or("", |(_, h)| h);
    let delimiter = delimiter_of(header);
    let mut columns = read_header(header_line, &names, options)?;
    // A logger that says it writes counts (ATI's "Counts per Force") is not
    // read as newtons by default.
    let assumed_si = columns.iter().any(|(c, i)| match c {
        Column::Channel(k) => i.assumed && if *k < 3 { &options.force_unit } else { &options.torque_unit }.is_none(),
        _ => false,
    });
    if let Some((line, said)) = content_lines(text)
        .take_while(|(l, _)| *l < header_line)
        .find(|(_, l)| assumed_si && l.to_ascii_lowercase().contains("counts per"))
    {
        return Err(format_error(
            line,
            None,
            format!(
                "the file says \"{}\", but its header gives no units: its readings may be raw counts; give \
                 force_unit and torque_unit (\"counts\", with counts_per_force and counts_per_torque, or N and \
                 N·m)",
                said.trim()
            ),
        ));
    }

    let mut contacts: Vec<Vec<[f64; M]>> = Vec::new();
    let mut times: Vec<Vec<f64>> = Vec::new();
    let mut time_origin: Option<i64> = None;
    let mut rows = 0;
    for (line, text) in content_lines(text).filter(|(l, _)| *l > header_line) {
        rows += 1;
        if rows > MAX_ROWS {
            return Err(Error::new(
                Kind::Budget,
                "",
                format!("the file has more than {MAX_ROWS} data rows, more than this tool reads"),
            ));
        }
        let fields = fields(text, delimiter).map_err(|m| format_error(line, None, m))?;
        if fields.len() != columns.len() {
            return Err(format_error(
                line,
                None,
                format!("{} columns, the header has {}", fields.len(), columns.len()),
            ));
        }
        let mut row = [0.0; M];
        let mut contact = 1usize;
        let mut time = None;
        for (k, field) in fields.iter().enumerate() {
            let (column, info) = &mut columns[k];
            if *column == Column::Ignored {
                continue;
            }
            let at = Some((k + 1, names[k].as_str()));
            let field = field.trim();
            if field.is_empty() {
                return Err(format_error(line, at, "empty, expected a number"));
            }
            let value: f64 = match field.parse() {
                Ok(v) => v,
                // A logger's clock time ("10:15:23 AM") is no number: the
                // column is left out, and sample_period_s comes from the config.
                Err(_) if *column == Column::Time && rows == 1 => {
                    (*column, info.role) = (Column::Ignored, "ignored".to_string());
                    continue;
                }
                Err(_) => return Err(format_error(line, at, format!("\"{field}\" is not a number"))),
            };
            if !value.is_finite() {
                return Err(format_error(line, at, format!("{field} is not a finite number")));
            }
            match column {
                Column::Channel(c) => row[*c] = value * info.to_si,
                // Integer stamps (ROS's nanoseconds since 1970, past 2⁵³)
                // are counted from the file's first, exactly.
                Column::Time => match field.parse::<i64>() {
                    Ok(stamp) => {
                        let origin = *time_origin.get_or_insert(stamp);
                        time = Some(stamp.wrapping_sub(origin) as f64 * info.to_si);
                    }
                    Err(_) => time = Some(value * info.to_si),
                },
                Column::Contact => {
                    if !(value >= 1.0 && value.fract() == 0.0 && value <= MAX_CONTACTS as f64) {
                        return Err(format_error(
                            line,
                            at,
                            format!("{field} is not a contact number (a whole number from 1 to {MAX_CONTACTS})"),
                        ));
                    }
                    contact = usize::try_from(value as u64).unwrap_or(MAX_CONTACTS);
                }
                Column::Ignored => {}
            }
        }
        if let Some(c) = row.iter().position(|v| !v.is_finite()) {
            return Err(format_error(line, Some((c + 1, CHANNELS[c])), "too large once converted to SI"));
        }
        if contacts.len() < contact {
            contacts.resize_with(contact, Vec::new);
            times.resize_with(contact, Vec::new);
        }
        contacts[contact - 1].push(row);
        if let Some(t) = time {
            times[contact - 1].push(t);
        }
    }
    if rows == 0 {
        return Err(format_error(header_line, None, "no data rows after the header: the contact is empty"));
    }
    if let Some(empty) = contacts.iter().position(Vec::is_empty) {
        return Err(Error::new(
            Kind::Format,
            "",
            format!("contact {} has no rows: contacts must be numbered 1, 2, 3, … without gaps", empty + 1),
        ));
    }
    let mut steps: Vec<f64> =
        times.iter().flat_map(|t| t.windows(2).map(|w| w[1] - w[0])).filter(|d| *d > 0.0 && d.is_finite()).collect();
    let sample_period_s = median(&mut steps);
    Ok(WrenchImport {
        measurements: contacts,
        sample_period_s,
        columns: columns.into_iter().map(|(_, c)| c).collect(),
        header_line,
    })
}

/// The median of `values` (the upper one of an even count), by
/// quickselect: a step lost or doubled here and there leaves the sample
/// period as it is. `None` when there are none.
fn median(values: &mut [f64]) -> Option<f64> {
    let k = values.len() / 2;
    let (mut lo, mut hi) = (0, values.len().checked_sub(1)?);
    while lo < hi {
        let pivot = values[(lo + hi) / 2];
        let (mut i, mut j) = (lo, hi);
        while i <= j {
            while values[i] < pivot {
                i += 1;
            }
            while values[j] > pivot {
                j -= 1;
            }
            if i <= j {
                values.swap(i, j);
                i += 1;
                if j == 0 {
                    break;
                }
                j -= 1;
            }
        }
        if k <= j {
            hi = j;
        } else if k >= i {
            lo = i;
        } else {
            break;
        }
    }
    Some(values[k])
}

/// The readings of every contact of a session as one wrench file, with `t`
/// from the sample period: what `parse_wrench_csv` reads back.
pub fn readings_csv(session: &Session) -> String {
    let mut out = format!("contact,t,{}\n", CHANNELS.join(","));
    for c in session.contacts() {
        for (k, z) in c.readings.iter().enumerate() {
            out.push_str(&format!("{},{}", c.index, k as f64 * session.sample_period_s()));
            for v in z.iter() {
                out.push_str(&format!(",{v}"));
            }
            out.push('\n');
        }
    }
    out
}

/// The estimate and σ after every sample (user units: degrees for angles),
/// one row per sample across all contacts.
pub fn traces_csv(session: &Session) -> String {
    let mut out = String::from("contact,sample");
    for key in KEYS {
        out.push_str(&format!(",{key}"));
    }
    for key in KEYS {
        out.push_str(&format!(",std_{key}"));
    }
    out.push('\n');
    for c in session.contacts() {
        for (k, (x, sd)) in c.trace.x.iter().zip(&c.trace.sd).enumerate() {
            out.push_str(&format!("{},{}", c.index, k + 1));
            for v in x.iter().chain(sd.iter()).enumerate().map(|(i, v)| v * TO_USER[i % N]) {
                out.push_str(&format!(",{v}"));
            }
            out.push('\n');
        }
    }
    out
}

/// Each contact's P after its last sample, six rows per contact, in SI
/// units: the rows and columns are named by state and SI unit (`alpha_rad`),
/// since the angles' entries are in rad², not degrees.
pub fn covariance_csv(session: &Session) -> String {
    let names: Vec<String> = (0..N).map(|i| format!("{}_{}", SI_NAMES[i], SI_UNITS[i])).collect();
    let mut out = format!("contact,row,{}\n", names.join(","));
    for c in session.contacts() {
        for (i, name) in names.iter().enumerate() {
            out.push_str(&format!("{},{name}", c.index));
            for j in 0..N {
                out.push_str(&format!(",{}", c.P[(i, j)]));
            }
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// `ImportOptions::from_plain` reads every value as the derived
    /// `Deserialize` does: the same options, or the same error.
    #[test]
    fn options_from_plain_read_as_the_derive_does() {
        for json in [
            r#"{}"#,
            r#"{"force_unit": "kN", "torque_unit": null, "counts_per_force": 1000000, "counts_per_torque": 2.5}"#,
            r#"{"columns": {"Fx": "force_1", "t": "time", "contact": null}}"#,
            r#"{"columns": {"Fx": "force_1", "Fq": "x"}}"#,
            r#"{"columns": {"Fx": 3}}"#,
            r#"{"columns": ["Fx"]}"#,
            r#"{"columns": "Fx"}"#,
            r#"{"force_unit": 3, "bogus": 1}"#,
            r#"{"bogus": 1, "force_unit": 3}"#,
            r#"{"counts_per_force": "many"}"#,
            r#"[]"#,
            r#"7"#,
        ] {
            let plain: Plain = serde_json::from_str(json).unwrap();
            assert_eq!(ImportOptions::from_plain(plain.clone()), plain.read::<ImportOptions>(), "{json}");
        }
        let twice = || {
            let map = Plain::Object(vec![("Fx".into(), Plain::Text("a".into())), ("Fx".into(), Plain::Null)]);
            Plain::Object(vec![("columns".into(), map)])
        };
        let e = ImportOptions::from_plain(twice()).unwrap_err();
        assert_eq!(Err(e.clone()), twice().read::<ImportOptions>());
        assert_eq!(e.to_string(), "columns: duplicate field `Fx`");
    }

    #[test]
    fn reads_any_column_order_units_and_delimiters() {
        let text = "# recorded 2026-12-01\nMz;My [N·m];Mx;Fz (N);Fy;Fx;t\n0.001;0;0.3;-3.7;-3.3;0.01;0\n\n0;0.002;0.31;-3.6;-3.4;0;0.005\n";
        let m = parse_wrench_csv(text).unwrap();
        assert_eq!(m, vec![vec![[0.01, -3.3, -3.7, 0.3, 0.0, 0.001], [0.0, -3.4, -3.6, 0.31, 0.002, 0.0]]]);
    }

    #[test]
    fn the_median_is_the_middle_value() {
        assert_eq!(median(&mut []), None);
        assert_eq!(median(&mut [2.0]), Some(2.0));
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(3.0));
        let mut steps: Vec<f64> = (0..1001).map(|k| ((k * 7919) % 1001) as f64).collect();
        assert_eq!(median(&mut steps), Some(500.0));
        let mut equal = vec![0.001; 999];
        equal.extend([0.002, 0.0005, 0.003]);
        assert_eq!(median(&mut equal), Some(0.001));
    }

    #[test]
    fn a_contact_column_splits_the_file() {
        let text = "contact,Fx,Fy,Fz,Mx,My,Mz\n1,0,1,2,3,0,0\n2,0,4,5,6,0,0\n1,0,7,8,9,0,0\n";
        let m = parse_wrench_csv(text).unwrap();
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].len(), 2);
        assert_eq!(m[1], vec![[0.0, 4.0, 5.0, 6.0, 0.0, 0.0]]);
    }

    #[test]
    fn a_byte_order_mark_and_quoted_headers_are_read() {
        let text = "\u{feff}\"Fx (N)\",\"Fy (N)\",\"Fz (N)\",\"Mx (N·m)\",My,\"Mz\"\r\n0.5,\"-3.25\",-3.7,0.3,0,0\r\n";
        assert_eq!(parse_wrench_csv(text).unwrap(), vec![vec![[0.5, -3.25, -3.7, 0.3, 0.0, 0.0]]]);
        let e = parse_wrench_csv("Fx,Fy,Fz,Mx,My,Mz\n\"1,2,3,4,5,6\n").unwrap_err();
        assert_eq!(e.to_string(), "line 2: a quoted field is not closed on its line");
        let e = parse_wrench_csv("\u{feff}Fx,Fy,Fz,Mx,My,Mz (N·dm)\n1,2,3,4,5,6\n").unwrap_err();
        assert_eq!(e.path, "line 1, column 6 (Mz (N·dm))");
        assert_eq!(e.kind, Kind::Format);
    }
}
