//! A plain value (null, boolean, number, string, array, object) read whole
//! before the typed read.
//!
//! serde-wasm-bindgen reads a struct by looking up the fields it knows, so an
//! unknown or misspelt key would pass unseen, and an array would read as an
//! object with every field absent. Reading a JS value whole first (objects as
//! all their entries, arrays as sequences, NaN kept as NaN) lets the typed
//! read see every key and refuse what does not belong. It also lets a config
//! be split (the Monte Carlo fields from the scenario's) before reading.

use serde::de::value::StringDeserializer;
use serde::de::{self, Deserialize, DeserializeSeed, Deserializer, IntoDeserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum Plain {
    Null,
    Bool(bool),
    Number(f64),
    Text(String),
    List(Vec<Plain>),
    Object(Vec<(String, Plain)>),
}

impl<'de> Deserialize<'de> for Plain {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct PlainVisitor;
        impl<'de> Visitor<'de> for PlainVisitor {
            type Value = Plain;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a plain JavaScript value")
            }
            fn visit_unit<E>(self) -> Result<Plain, E> {
                Ok(Plain::Null)
            }
            fn visit_none<E>(self) -> Result<Plain, E> {
                Ok(Plain::Null)
            }
            fn visit_bool<E>(self, v: bool) -> Result<Plain, E> {
                Ok(Plain::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Plain, E> {
                Ok(Plain::Number(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Plain, E> {
                Ok(Plain::Number(v as f64))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Plain, E> {
                Ok(Plain::Number(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<Plain, E> {
                Ok(Plain::Text(v.to_string()))
            }
            fn visit_string<E>(self, v: String) -> Result<Plain, E> {
                Ok(Plain::Text(v))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Plain, A::Error> {
                let mut items = Vec::new();
                while let Some(v) = seq.next_element()? {
                    items.push(v);
                }
                Ok(Plain::List(items))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Plain, A::Error> {
                let mut entries = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, Plain>()? {
                    entries.push((k, v));
                }
                Ok(Plain::Object(entries))
            }
        }
        d.deserialize_any(PlainVisitor)
    }
}

/// One step of the path to a value: a key of an object or an index of an array.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// An error, with the path of the value it arose at.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    path: Vec<Step>,
    message: String,
}

impl Error {
    fn at(mut self, step: Step) -> Self {
        self.path.insert(0, step);
        self
    }

    /// The same error, for a value that sits under `key`.
    pub fn within(self, key: &str) -> Self {
        self.at(Step::Key(key.to_string()))
    }
}

impl fmt::Display for Error {
    /// `truth.alpha_deg: …`, `measurements[0][3]: …`, or the bare message.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, step) in self.path.iter().enumerate() {
            match step {
                Step::Key(k) if i == 0 => write!(f, "{k}")?,
                Step::Key(k) => write!(f, ".{k}")?,
                Step::Index(n) => write!(f, "[{n}]")?,
            }
        }
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, ": {}", self.message)
        }
    }
}

impl std::error::Error for Error {}

impl de::Error for Error {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Error { path: Vec::new(), message: msg.to_string() }
    }
}

/// An array's items, each error marked with its index.
struct Items {
    items: std::vec::IntoIter<Plain>,
    next: usize,
}

impl<'de> SeqAccess<'de> for Items {
    type Error = Error;
    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, Error> {
        let Some(item) = self.items.next() else { return Ok(None) };
        let index = self.next;
        self.next += 1;
        seed.deserialize(item).map(Some).map_err(|e| e.at(Step::Index(index)))
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

/// An object's entries, each error marked with its key.
struct Entries {
    entries: std::vec::IntoIter<(String, Plain)>,
    value: Option<(String, Plain)>,
}

impl<'de> MapAccess<'de> for Entries {
    type Error = Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Error> {
        let Some((key, value)) = self.entries.next() else { return Ok(None) };
        let read = seed
            .deserialize(StringDeserializer::<Error>::new(key.clone()))
            .map_err(|e| e.at(Step::Key(key.clone())))?;
        self.value = Some((key, value));
        Ok(Some(read))
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let (key, value) = self.value.take().ok_or_else(|| de::Error::custom("a value without its key"))?;
        seed.deserialize(value).map_err(|e| e.at(Step::Key(key)))
    }
}

/// Largest integer a JS number holds exactly.
const SAFE_INTEGER: f64 = 9_007_199_254_740_991.0;

impl<'de> Deserializer<'de> for Plain {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Plain::Null => visitor.visit_unit(),
            Plain::Bool(v) => visitor.visit_bool(v),
            Plain::Number(v) if v.fract() == 0.0 && v.abs() <= SAFE_INTEGER => {
                if v >= 0.0 {
                    visitor.visit_u64(v as u64)
                } else {
                    visitor.visit_i64(v as i64)
                }
            }
            Plain::Number(v) => visitor.visit_f64(v),
            Plain::Text(v) => visitor.visit_string(v),
            Plain::List(items) => visitor.visit_seq(Items { items: items.into_iter(), next: 0 }),
            Plain::Object(entries) => visitor.visit_map(Entries { entries: entries.into_iter(), value: None }),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self {
            Plain::Null => visitor.visit_none(),
            other => visitor.visit_some(other),
        }
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        match self {
            Plain::Text(v) => visitor.visit_enum(IntoDeserializer::<Error>::into_deserializer(v)),
            other => Err(de::Error::invalid_type(other.unexpected(), &"a string")),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf unit unit_struct newtype_struct seq tuple
        tuple_struct map struct identifier ignored_any
    }
}

impl Plain {
    /// Read this value as `T`; an error names the path it arose at
    /// (`truth.alpha_deg: …`, `measurements[0][3]: …`).
    pub fn read<T: for<'a> Deserialize<'a>>(self) -> Result<T, Error> {
        T::deserialize(self)
    }

    /// What kind of value this is, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Plain::Null => "null",
            Plain::Bool(_) => "a boolean",
            Plain::Number(_) => "a number",
            Plain::Text(_) => "a string",
            Plain::List(_) => "an array",
            Plain::Object(_) => "an object",
        }
    }

    fn unexpected(&self) -> de::Unexpected<'_> {
        match self {
            Plain::Null => de::Unexpected::Unit,
            Plain::Bool(v) => de::Unexpected::Bool(*v),
            Plain::Number(v) => de::Unexpected::Float(*v),
            Plain::Text(v) => de::Unexpected::Str(v),
            Plain::List(_) => de::Unexpected::Seq,
            Plain::Object(_) => de::Unexpected::Map,
        }
    }
}

impl<'de> IntoDeserializer<'de, Error> for Plain {
    type Deserializer = Plain;
    fn into_deserializer(self) -> Plain {
        self
    }
}
