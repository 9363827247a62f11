//! The CSV files a researcher brings and takes away: recorded wrenches in,
//! samples, traces and covariances out.
//!
//! A wrench file has a header naming `Fx, Fy, Fz, Mx, My, Mz` in any order
//! (N and N·m; a unit after the name, "Fx (N)" or "Fx [N]", is allowed),
//! optionally `t` (s) and `contact` (a whole number from 1). With a `contact`
//! column one file holds every contact; without one it holds one contact.
//! Commas, semicolons or tabs separate the fields; blank lines and lines
//! starting with `#` are skipped.

use crate::error::{Error, Kind, Result};
use crate::model::state::{CHANNELS, KEYS, M, N, SI_UNITS, TO_USER};
use crate::run::config::MAX_CONTACTS;
use crate::run::session::Session;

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

#[derive(Clone, Copy, PartialEq)]
enum Column {
    Channel(usize),
    Time,
    Contact,
}

fn column_of(name: &str) -> Option<Column> {
    let bare = name.split(['(', '[']).next().unwrap_or("").trim().to_ascii_lowercase();
    match bare.as_str() {
        "t" | "time" => Some(Column::Time),
        "contact" => Some(Column::Contact),
        other => CHANNELS.iter().position(|c| c.to_ascii_lowercase() == other).map(Column::Channel),
    }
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

/// Read a wrench file; an error names the line (1-based) and column.
pub fn parse_wrench_csv(text: &str) -> Result<Measurements> {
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
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r'))).filter(|(_, l)| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#')
    });
    let Some((header_line, header)) = lines.next() else {
        return Err(Error::new(Kind::Format, "", "the file is empty: expected a header naming Fx, Fy, Fz, Mx, My, Mz"));
    };
    let delimiter = [',', ';', '\t'].into_iter().find(|d| header.contains(*d)).unwrap_or(',');
    let names: Vec<String> = fields(header, delimiter)
        .map_err(|m| format_error(header_line, None, m))?
        .into_iter()
        .map(|n| n.trim().to_string())
        .collect();
    if names.iter().all(|n| n.parse::<f64>().is_ok()) {
        return Err(format_error(
            header_line,
            None,
            "missing header: the first line holds numbers; expected column names Fx, Fy, Fz, Mx, My, Mz",
        ));
    }
    let mut columns = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let column = column_of(name).ok_or_else(|| {
            format_error(
                header_line,
                Some((k + 1, "")),
                format!("unknown column \"{name}\"; expected Fx, Fy, Fz, Mx, My, Mz, and optionally t and contact"),
            )
        })?;
        if columns.contains(&column) {
            return Err(format_error(header_line, Some((k + 1, "")), format!("\"{name}\" appears twice")));
        }
        columns.push(column);
    }
    for (c, channel) in CHANNELS.iter().enumerate() {
        if !columns.contains(&Column::Channel(c)) {
            return Err(format_error(
                header_line,
                None,
                format!("the header has no {channel} column; it must name Fx, Fy, Fz, Mx, My, Mz"),
            ));
        }
    }

    let mut contacts: Vec<Vec<[f64; M]>> = Vec::new();
    let mut rows = 0;
    for (line, text) in lines {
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
        for (k, (field, column)) in fields.iter().zip(&columns).enumerate() {
            let at = Some((k + 1, names[k].as_str()));
            let field = field.trim();
            if field.is_empty() {
                return Err(format_error(line, at, "empty, expected a number"));
            }
            let value: f64 =
                field.parse().map_err(|_| format_error(line, at, format!("\"{field}\" is not a number")))?;
            if !value.is_finite() {
                return Err(format_error(line, at, format!("{field} is not a finite number")));
            }
            match column {
                Column::Channel(c) => row[*c] = value,
                Column::Time => {}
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
            }
        }
        if contacts.len() < contact {
            contacts.resize_with(contact, Vec::new);
        }
        contacts[contact - 1].push(row);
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
    Ok(contacts)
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

    #[test]
    fn reads_any_column_order_units_and_delimiters() {
        let text = "# recorded 2026-12-01\nMz;My [N·m];Mx;Fz (N);Fy;Fx;t\n0.001;0;0.3;-3.7;-3.3;0.01;0\n\n0;0.002;0.31;-3.6;-3.4;0;0.005\n";
        let m = parse_wrench_csv(text).unwrap();
        assert_eq!(m, vec![vec![[0.01, -3.3, -3.7, 0.3, 0.0, 0.001], [0.0, -3.4, -3.6, 0.31, 0.002, 0.0]]]);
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
        let e = parse_wrench_csv("\u{feff}Fx,Fy,Fz,Mx,My,Tz\n1,2,3,4,5,6\n").unwrap_err();
        assert_eq!(e.path, "line 1, column 6");
        assert_eq!(e.kind, Kind::Format);
    }
}
