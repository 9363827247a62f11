//! A plain value (null, boolean, number, string, array, object) read whole
//! before the typed read.
//!
//! serde-wasm-bindgen reads a struct by looking up the fields it knows, so an
//! unknown or misspelt key would pass unseen, and an array would read as an
//! object with every field absent. Reading a JS value whole first (objects as
//! all their entries, arrays as sequences, NaN kept as NaN) lets the typed
//! read see every key and refuse what does not belong. It also lets a config
//! be split (the Monte Carlo fields from the scenario's) before reading.

use crate::error::{Error, Kind};
use serde::de::value::StringDeserializer;
use serde::de::{self, Deserialize, DeserializeSeed, Deserializer, IntoDeserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
/// A JavaScript or JSON value read whole.
pub enum Plain {
    /// `null` or `undefined`.
    Null,
    /// A boolean.
    Bool(bool),
    /// A number (NaN and infinities kept).
    Number(f64),
    /// A string.
    Text(String),
    /// An array with something other than numbers in it.
    List(Vec<Plain>),
    /// An array of numbers only (a typed array, or a plain array whose
    /// items are all numbers), read in bulk.
    Numbers(Vec<f64>),
    /// An object's entries, in order.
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

/// An array's items (plain values, or the numbers of a packed array), each
/// error marked with its index.
enum Items {
    Values(std::vec::IntoIter<Plain>),
    Numbers(std::vec::IntoIter<f64>),
}

struct Seq {
    items: Items,
    next: usize,
}

impl Seq {
    fn left(&self) -> usize {
        match &self.items {
            Items::Values(v) => v.len(),
            Items::Numbers(n) => n.len(),
        }
    }
}

// The readers below are generic over what they read, once per type read;
// what does not depend on it is kept in functions of its own, compiled once.

impl Seq {
    /// The next item with its index.
    #[inline(never)]
    fn next_item(&mut self) -> Option<(usize, Plain)> {
        let item = match &mut self.items {
            Items::Values(v) => v.next(),
            Items::Numbers(n) => n.next().map(Plain::Number),
        }?;
        self.next += 1;
        Some((self.next - 1, item))
    }
}

impl<'de> SeqAccess<'de> for Seq {
    type Error = Error;
    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, Error> {
        let Some((index, item)) = self.next_item() else { return Ok(None) };
        seed.deserialize(item).map(Some).map_err(|e| e.at_index(index))
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.left())
    }
}

/// An object's entries, each error marked with its key.
struct Entries {
    entries: std::vec::IntoIter<(String, Plain)>,
    value: Option<(String, Plain)>,
}

impl Entries {
    /// The next key; its entry waits for its value.
    #[inline(never)]
    fn next_key(&mut self) -> Option<String> {
        let (key, value) = self.entries.next()?;
        self.value = Some((key.clone(), value));
        Some(key)
    }

    /// An error in the waiting entry's key, marked with it.
    #[inline(never)]
    fn in_key(&self, e: Error) -> Error {
        e.within(self.value.as_ref().map_or("", |(key, _)| key))
    }

    #[inline(never)]
    fn take_value(&mut self) -> Result<(String, Plain), Error> {
        self.value.take().ok_or_else(|| <Error as de::Error>::custom("a value without its key"))
    }
}

impl<'de> MapAccess<'de> for Entries {
    type Error = Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Error> {
        let Some(key) = self.next_key() else { return Ok(None) };
        seed.deserialize(StringDeserializer::<Error>::new(key)).map(Some).map_err(|e| self.in_key(e))
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let (key, value) = self.take_value()?;
        seed.deserialize(value).map_err(|e| e.within(&key))
    }
}

/// An array with more items than its reader took: `[0.2, …, 'junk']`.
fn refuse_leftovers(total: usize, left: usize) -> Result<(), Error> {
    if left == 0 {
        return Ok(());
    }
    let took = total - left;
    Err(Error::new(Kind::Type, "", format!("expected {took} item{}, got {total}", if took == 1 { "" } else { "s" })))
}

fn visit_seq<'de, V: Visitor<'de>>(items: Items, visitor: V) -> Result<V::Value, Error> {
    let mut seq = Seq { items, next: 0 };
    let total = seq.left();
    let value = visitor.visit_seq(&mut seq)?;
    refuse_leftovers(total, seq.left())?;
    Ok(value)
}

fn visit_number<'de, V: Visitor<'de>>(v: f64, visitor: V) -> Result<V::Value, Error> {
    if v.fract() == 0.0 && v.abs() <= SAFE_INTEGER {
        // Exact: |v| ≤ 2⁵³ − 1 and whole.
        if v >= 0.0 {
            visitor.visit_u64(v as u64)
        } else {
            visitor.visit_i64(v as i64)
        }
    } else {
        visitor.visit_f64(v)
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
            Plain::Number(v) => visit_number(v, visitor),
            Plain::Text(v) => visitor.visit_string(v),
            Plain::List(items) => visit_seq(Items::Values(items.into_iter()), visitor),
            Plain::Numbers(values) => visit_seq(Items::Numbers(values.into_iter()), visitor),
            Plain::Object(entries) => visitor.visit_map(Entries { entries: entries.into_iter(), value: None }),
        }
    }

    /// A struct is read from an object only, never from an array by position.
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        // Straight to `visit_map`: the struct visitors' `visit_seq` is then
        // never called, and leaves the .wasm.
        match self {
            Plain::Object(entries) => visitor.visit_map(Entries { entries: entries.into_iter(), value: None }),
            other => Err(de::Error::invalid_type(other.unexpected(), &"an object")),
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
        tuple_struct map identifier ignored_any
    }
}

impl Plain {
    /// Read this value as `T`; an error names the path it arose at
    /// (`truth.alpha_deg: …`, `measurements[0][3]: …`).
    pub fn read<T: for<'a> Deserialize<'a>>(self) -> Result<T, Error> {
        T::deserialize(self)
    }

    /// This value read as `Option<T>`: `null` is `None`, anything else is
    /// read as `T`, as serde reads an `Option` field.
    pub fn optional<T: for<'a> Deserialize<'a>>(self) -> Result<Option<T>, Error> {
        match self {
            Plain::Null => Ok(None),
            value => T::deserialize(value).map(Some),
        }
    }

    /// This value read as `Option<T>` by `read` (a hand-written reader),
    /// `null` as `None`.
    pub fn optional_with<T>(self, read: fn(Plain) -> Result<T, Error>) -> Result<Option<T>, Error> {
        match self {
            Plain::Null => Ok(None),
            value => read(value).map(Some),
        }
    }

    /// Read an object as a struct whose fields are `names` (in their
    /// declared order), as serde's derive with `deny_unknown_fields` reads
    /// one through [`Plain::read`], with the same errors in the same order
    /// (`invalid type: …, expected an object`; `unknown field `x`,
    /// expected one of …` at the key; `duplicate field `x``; a field's own
    /// error under its key), but in one walk that is compiled once: `set`
    /// stores the value of field `names[i]`. Fields left out keep what the
    /// caller gave them.
    pub fn read_fields(
        self,
        names: &'static [&'static str],
        set: &mut dyn FnMut(usize, Plain) -> Result<(), Error>,
    ) -> Result<(), Error> {
        self.walk_fields(names, true, &[], set)
    }

    /// [`Plain::read_fields`] for a struct without `deny_unknown_fields`,
    /// whose fields `required` (indices into `names`, in their declared
    /// order) have no default: other keys are passed over, and the first
    /// required field left out is refused as the derive refuses it
    /// (`missing field `x``).
    pub fn read_known_fields(
        self,
        names: &'static [&'static str],
        required: &[usize],
        set: &mut dyn FnMut(usize, Plain) -> Result<(), Error>,
    ) -> Result<(), Error> {
        self.walk_fields(names, false, required, set)
    }

    #[inline(never)]
    fn walk_fields(
        self,
        names: &'static [&'static str],
        deny_unknown: bool,
        required: &[usize],
        set: &mut dyn FnMut(usize, Plain) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let entries = match self {
            Plain::Object(entries) => entries,
            other => return Err(de::Error::invalid_type(other.unexpected(), &"an object")),
        };
        let mut seen = vec![false; names.len()];
        for (key, value) in entries {
            let Some(i) = names.iter().position(|name| *name == key) else {
                if deny_unknown {
                    return Err(<Error as de::Error>::unknown_field(&key, names).within(&key));
                }
                continue;
            };
            if seen[i] {
                return Err(de::Error::duplicate_field(names[i]));
            }
            seen[i] = true;
            set(i, value).map_err(|e| e.within(&key))?;
        }
        match required.iter().find(|&&i| !seen[i]) {
            Some(&i) => Err(de::Error::missing_field(names[i])),
            None => Ok(()),
        }
    }

    /// An array read item by item by `read` (a hand-written reader), each
    /// error marked with its index, as serde reads a `Vec`; anything but an
    /// array is refused as serde refuses it.
    pub fn list_with<T>(self, read: fn(Plain) -> Result<T, Error>) -> Result<Vec<T>, Error> {
        let items: Vec<Plain> = match self {
            Plain::List(items) => items,
            Plain::Numbers(numbers) => numbers.into_iter().map(Plain::Number).collect(),
            other => {
                return match Vec::<de::IgnoredAny>::deserialize(other) {
                    Err(e) => Err(e),
                    Ok(_) => Ok(Vec::new()),
                }
            }
        };
        items.into_iter().enumerate().map(|(i, item)| read(item).map_err(|e| e.at_index(i))).collect()
    }

    /// What kind of value this is, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Plain::Null => "null",
            Plain::Bool(_) => "a boolean",
            Plain::Number(_) => "a number",
            Plain::Text(_) => "a string",
            Plain::List(_) | Plain::Numbers(_) => "an array",
            Plain::Object(_) => "an object",
        }
    }

    fn unexpected(&self) -> de::Unexpected<'_> {
        match self {
            Plain::Null => de::Unexpected::Unit,
            Plain::Bool(v) => de::Unexpected::Bool(*v),
            Plain::Number(v) => de::Unexpected::Float(*v),
            Plain::Text(v) => de::Unexpected::Str(v),
            Plain::List(_) | Plain::Numbers(_) => de::Unexpected::Seq,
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

/// How deep a value read from JavaScript may nest; a scenario needs four.
pub const MAX_DEPTH: usize = 32;
