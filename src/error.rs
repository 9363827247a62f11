//! The one error type of the core. Every fallible call returns an [`Error`]
//! that names where the problem is (the field path of a config,
//! `truth.alpha_deg`, `measurements[0][3]`; a line and column of a CSV
//! file; a contact and sample of a run), what kind of problem it is, and,
//! for a value out of range, what was expected and what was given.
//!
//! The WebAssembly layer turns it into a JS `Error` in one place, with
//! `path`, `kind`, `expected` and `actual` as properties, so a page can mark
//! the input at fault. A page shows it with a screen label in place of the
//! path ([`Error::labelled`]); the API keeps the path.

use serde::de;
use serde::Serialize;
use std::fmt;

/// What kind of problem an [`Error`] reports.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A value of the wrong type, an unknown field, a malformed move.
    Type,
    /// A number or count outside what the field allows.
    Range,
    /// A config whose fields are each fine but that together ask for more
    /// work or memory than the budget allows.
    Budget,
    /// A CSV file that cannot be read.
    Format,
    /// The filter cannot take the data: a covariance that is not positive
    /// definite, a result that is not finite.
    Numerical,
    /// A call that does not fit the state of the run (a move while a contact
    /// is being filtered, a contact past the limit).
    State,
}

impl Kind {
    /// The kind's name: "type", "range", "budget", "format", "numerical" or "state".
    pub fn name(self) -> &'static str {
        match self {
            Kind::Type => "type",
            Kind::Range => "range",
            Kind::Budget => "budget",
            Kind::Format => "format",
            Kind::Numerical => "numerical",
            Kind::State => "state",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
/// An error with the field it concerns, its kind, and what was expected and found.
pub struct Error {
    /// What kind of error it is.
    pub kind: Kind,
    /// Where: a field path (`noise_sigma[2]`), `line 4, column 2 (Fy)`,
    /// `contact 3, sample 17`; empty when the whole input is at fault.
    pub path: String,
    /// For a value out of range: what the field takes ("lie in (0°, 90°)")
    /// and what was given. Boxed, with the label, to keep `Result`s small.
    range: Option<Box<(String, String)>>,
    /// The message after the subject, when there is no expected/actual pair.
    message: String,
    /// Shown in place of the path (a page's screen label).
    label: Option<Box<str>>,
}

impl Error {
    /// `{path} must {expected}, got {actual}`.
    pub fn range(kind: Kind, path: impl Into<String>, expected: impl Into<String>, actual: impl fmt::Display) -> Self {
        Self::ranged(kind, path.into(), expected.into(), actual.to_string())
    }

    // The generic constructors' one body, compiled once for their many
    // callers.
    #[inline(never)]
    fn ranged(kind: Kind, path: String, expected: String, actual: String) -> Self {
        Error { kind, path, range: Some(Box::new((expected, actual))), message: String::new(), label: None }
    }

    /// `{path}: {message}`, or the bare message when the path is empty.
    pub fn new(kind: Kind, path: impl Into<String>, message: impl Into<String>) -> Self {
        Self::plain(kind, path.into(), message.into())
    }

    #[inline(never)]
    fn plain(kind: Kind, path: String, message: String) -> Self {
        Error { kind, path, range: None, message, label: None }
    }

    /// The same error, for a value that sits under `key` of an object.
    pub fn within(mut self, key: &str) -> Self {
        self.path = match self.path.chars().next() {
            None => key.to_string(),
            Some('[') => format!("{key}{}", self.path),
            Some(_) => format!("{key}.{}", self.path),
        };
        self
    }

    /// The same error, for a value that sits at `index` of an array.
    pub fn at_index(mut self, index: usize) -> Self {
        self.path = match self.path.chars().next() {
            None => format!("[{index}]"),
            Some('[') => format!("[{index}]{}", self.path),
            Some(_) => format!("[{index}].{}", self.path),
        };
        self
    }

    /// The same error under a prefix that is not a field, such as
    /// `contact 3` or `strategies: greedy`: `{prefix}: {message}`.
    pub fn context(mut self, prefix: &str) -> Self {
        if self.range.is_some() {
            self.message = self.to_string();
            self.range = None;
        } else if !self.path.is_empty() {
            self.message = format!("{}: {}", self.path, self.message);
        }
        self.path = prefix.to_string();
        self
    }

    /// The same error shown with `label` as its subject (the path stays).
    pub fn labelled(mut self, label: &str) -> Self {
        self.label = Some(label.into());
        self
    }

    /// For a value out of range: what the field takes.
    pub fn expected(&self) -> Option<&str> {
        self.range.as_ref().map(|r| r.0.as_str())
    }

    /// For a value out of range: what was given.
    pub fn actual(&self) -> Option<&str> {
        self.range.as_ref().map(|r| r.1.as_str())
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let subject = self.label.as_deref().unwrap_or(&self.path);
        match (self.range.as_deref(), subject.is_empty()) {
            (Some((e, a)), false) => write!(f, "{subject} must {e}, got {a}"),
            (Some((e, a)), true) => write!(f, "must {e}, got {a}"),
            (None, false) => write!(f, "{subject}: {}", self.message),
            (None, true) => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for Error {}

impl serde::de::Error for Error {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Error::new(Kind::Type, "", msg.to_string())
    }

    // serde's own wording, with the value described by `unexpected`: serde
    // quotes a string with `{:?}`, whose Unicode tables cost the .wasm 10 KB.
    fn invalid_type(unexp: de::Unexpected, exp: &dyn de::Expected) -> Self {
        Error::new(Kind::Type, "", format!("invalid type: {}, expected {exp}", unexpected(unexp)))
    }

    fn invalid_value(unexp: de::Unexpected, exp: &dyn de::Expected) -> Self {
        Error::new(Kind::Type, "", format!("invalid value: {}, expected {exp}", unexpected(unexp)))
    }
}

/// A value as serde's `Unexpected` describes it ("string \"abc\"", "integer
/// `3`", "floating point `2.0`", "map"), word for word. A string is quoted
/// as Rust's `{:?}` quotes it, `\"`, `\\`, `\t`, `\r`, `\n`, `\0` and the
/// other control characters as `\u{..}`, and so are the invisible format
/// characters a CSV exported on Windows or a pasted config can carry (a
/// byte-order mark, a zero-width space, a direction mark). Unlike `{:?}`, a
/// combining mark or an unassigned code point is printed as it is.
fn unexpected(u: de::Unexpected) -> String {
    use de::Unexpected::*;
    match u {
        Bool(b) => format!("boolean `{b}`"),
        Unsigned(i) => format!("integer `{i}`"),
        Signed(i) => format!("integer `{i}`"),
        Float(f) => {
            let mut s = format!("floating point `{f}");
            if f.is_finite() && !s.contains('.') {
                s.push_str(".0");
            }
            s + "`"
        }
        Char(c) => format!("character `{c}`"),
        Str(s) => {
            let mut q = String::from("string \"");
            for c in s.chars() {
                match c {
                    '"' => q.push_str("\\\""),
                    '\\' => q.push_str("\\\\"),
                    '\t' => q.push_str("\\t"),
                    '\r' => q.push_str("\\r"),
                    '\n' => q.push_str("\\n"),
                    '\0' => q.push_str("\\0"),
                    c if c.is_control() || invisible(c) => q.push_str(&format!("\\u{{{:x}}}", c as u32)),
                    c => q.push(c),
                }
            }
            q.push('"');
            q
        }
        Bytes(_) => "byte array".into(),
        Unit => "unit value".into(),
        Option => "Option value".into(),
        NewtypeStruct => "newtype struct".into(),
        Seq => "sequence".into(),
        Map => "map".into(),
        Enum => "enum".into(),
        UnitVariant => "unit variant".into(),
        NewtypeVariant => "newtype variant".into(),
        TupleVariant => "tuple variant".into(),
        StructVariant => "struct variant".into(),
        Other(other) => other.into(),
    }
}

/// The format characters `{:?}` escapes that a text file or a paste brings:
/// the soft hyphen, the zero-width and direction marks, the line and
/// paragraph separators, the word joiner and the byte-order mark.
fn invisible(c: char) -> bool {
    matches!(c, '\u{ad}' | '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2060}'..='\u{2064}' | '\u{feff}')
}

/// A result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A number as an error message shows what was given: as typed for
/// everyday magnitudes, in exponent form for huge and tiny ones (1e308,
/// not 309 digits).
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v.is_finite() && v != 0.0 && !(1e-4..1e9).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn paths_and_labels() {
        let e = Error::range(Kind::Range, "alpha_deg", "lie in (0°, 90°)", 95).within("truth");
        assert_eq!(e.to_string(), "truth.alpha_deg must lie in (0°, 90°), got 95");
        assert_eq!(e.path, "truth.alpha_deg");
        assert_eq!(e.clone().labelled("True α").to_string(), "True α must lie in (0°, 90°), got 95");
        let e = Error::new(Kind::Type, "", "expected f64").at_index(3).at_index(0).within("measurements");
        assert_eq!(e.to_string(), "measurements[0][3]: expected f64");
        let e = Error::new(Kind::Numerical, "", "S is not positive definite").context("contact 2, sample 5");
        assert_eq!(e.to_string(), "contact 2, sample 5: S is not positive definite");
        let e = Error::range(Kind::Range, "moves[0].tilt_deg", "be non-zero", 0).context("contact 2");
        assert_eq!(e.to_string(), "contact 2: moves[0].tilt_deg must be non-zero, got 0");
        assert_eq!(Num(1e308).to_string(), "1e308");
        assert_eq!(Num(-2.5e-7).to_string(), "-2.5e-7");
        assert_eq!(Num(95.0).to_string(), "95");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(f64::INFINITY).to_string(), "inf");
    }

    #[test]
    fn values_are_described_as_serde_describes_them() {
        use de::Unexpected::*;
        let texts = [
            "",
            "abc",
            "say \"hi\"",
            "C:\\logs\\run.csv",
            "tab\there",
            "a\r\nb",
            "nul\0",
            "\u{7}bell",
            "\u{7f}\u{85}\u{9f}",
            "Fx [N·mm]",
            "α + β + γ",
            "\u{feff}Fx",
            "zero\u{200b}width",
            "\u{200e}\u{202e}",
            "\u{2028}\u{2029}",
            "soft\u{ad}hyphen",
            "\u{2060}",
            "naïve 日本 🙂",
            "'single'",
        ];
        for t in texts {
            assert_eq!(unexpected(Str(t)), Str(t).to_string(), "{t:?}");
        }
        let others = [
            Bool(true),
            Unsigned(7),
            Signed(-3),
            Float(2.0),
            Float(-0.5),
            Float(1e300),
            Float(f64::NAN),
            Float(f64::INFINITY),
            Char('x'),
            Bytes(b"ab"),
            Unit,
            Option,
            NewtypeStruct,
            Seq,
            Map,
            Enum,
            UnitVariant,
            NewtypeVariant,
            TupleVariant,
            StructVariant,
            Other("a thing"),
        ];
        for u in others {
            assert_eq!(unexpected(u), u.to_string());
        }
        let e = <Error as de::Error>::invalid_type(Str("\u{feff}3"), &"a number");
        assert_eq!(e.to_string(), "invalid type: string \"\\u{feff}3\", expected a number");
    }
}
