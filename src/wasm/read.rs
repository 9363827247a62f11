//! Reading what JavaScript hands over, without ever running its code inside
//! a WebAssembly frame.
//!
//! A getter that throws, a Proxy trap, a revoked Proxy: any JS exception
//! raised while Rust code is on the stack would unwind through WebAssembly
//! without cleanup, leaving the instance poisoned. So a value is first
//! copied into a flat tape by a small JavaScript function (below), called
//! through a binding that catches: it reads every getter and trap, refuses
//! what is too deep or too large before copying it, and hands back plain
//! data only: a `Float64Array` of codes, a `Float64Array` of the numbers of
//! every array of numbers (a typed array is copied in with one `set`), and
//! one string of keys (see [`tape`]). Three copies cross the
//! boundary, however many numbers the value holds.
//!
//! The JavaScript function is compiled once, with `Function`; a page whose
//! Content-Security-Policy forbids that cannot use the package.

use crate::error::{Error, Kind};
use crate::run::plain::{Plain, MAX_DEPTH};
use js_sys::{Array, Float64Array, Function, Reflect};
use wasm_bindgen::{JsCast, JsValue};

/// The most values (numbers, strings, items, keys) one argument may hold:
/// room for the largest recorded run, 2,000,000 samples of six numbers.
pub const MAX_VALUES: usize = 15_000_000;
/// The longest string a config may hold (names and moves are short).
pub const MAX_STRING: usize = 10_000;
/// The most characters all the strings and keys of one argument may hold
/// together: a script of a thousand moves takes a few thousand. Counted
/// before anything is copied into the module, so that a refused value
/// costs no memory.
pub const MAX_TEXT: usize = 1_000_000;

const COPY: &str = r#"
const codes = [];
const strings = [];
// The packed numbers in order: typed arrays, and between them one plain
// array that collects the numbers of plain arrays.
const parts = [];
let loose = [];
let packed = 0;
const stack = [];
let count = 0;
let textTotal = 0;
// The path is kept as keys and indices, and spelt out only for an error.
const where = () => stack.map((p, i) => (typeof p === 'number' ? `[${p}]` : i ? `.${p}` : p)).join('');
const fail = (message) => ({ walker: true, message, path: where() });
const take = (n) => {
  count += n;
  if (count > maxValues) throw fail(`holds more than ${maxValues} values in all`);
};
const text = (s) => {
  if (s.length > maxString) throw fail(`a string of ${s.length} characters, more than the ${maxString} it can take`);
  textTotal += s.length;
  if (textTotal > maxText) throw fail(`holds more than ${maxText} characters of strings and keys in all`);
  if (s.indexOf('\u0000') >= 0) throw fail('a string holds a NUL character');
  strings.push(s);
};
// Each item of an array is read once. Numbers go straight to the packed
// numbers (and `null` comes back); at the first item that is not one, the
// items read so far and the rest come back, to be read as a list.
const read = (v) => {
  const n = v.length;
  take(n);
  const start = loose.length;
  for (let i = 0; i < n; i++) {
    const x = v[i];
    if (typeof x !== 'number') {
      const items = loose.splice(start);
      items.push(x);
      for (let k = i + 1; k < n; k++) items.push(v[k]);
      return items;
    }
    loose.push(x);
  }
  codes.push(7, n);
  packed += n;
  return null;
};
// A list's items; rows of numbers (recorded measurements) without a call of walk each.
const list = (items, depth) => {
  codes.push(5, items.length);
  for (let j = 0; j < items.length; j++) {
    const x = items[j];
    stack.push(j);
    if (Array.isArray(x) && depth + 1 < maxDepth) {
      const rest = read(x);
      if (rest !== null) list(rest, depth + 1);
    } else {
      walk(x, depth + 1);
    }
    stack.pop();
  }
};
const walk = (v, depth) => {
  if (v === null || v === undefined) { codes.push(0); return; }
  const t = typeof v;
  if (t === 'boolean') { codes.push(v ? 2 : 1); return; }
  if (t === 'number') { codes.push(3, v); take(1); return; }
  if (t === 'string') { codes.push(4); text(v); take(1); return; }
  if (t !== 'object') {
    throw fail(`${t === 'bigint' ? 'a BigInt' : 'a ' + t} cannot be read; expected a number, a string, a boolean, an array or an object`);
  }
  if (depth >= maxDepth) throw fail(`nested deeper than ${maxDepth} levels`);
  // A real typed array (a Proxy of one is not a view): its numbers in one copy.
  if (ArrayBuffer.isView(v)) {
    if (v instanceof DataView || v instanceof BigInt64Array || v instanceof BigUint64Array) {
      throw fail('this kind of typed array cannot be read; give a Float64Array or an array of numbers');
    }
    const n = v.length;
    take(n);
    codes.push(7, n);
    if (loose.length) {
      parts.push(loose);
      loose = [];
    }
    parts.push(v);
    packed += n;
    return;
  }
  if (Array.isArray(v)) {
    const rest = read(v);
    if (rest !== null) list(rest, depth);
    return;
  }
  const keys = Object.keys(v);
  take(keys.length);
  codes.push(6, keys.length);
  for (const k of keys) {
    stack.push(k);
    text(k);
    walk(v[k], depth + 1);
    stack.pop();
  }
};
try {
  walk(value, 0);
} catch (e) {
  let walker = false;
  let message = 'an exception';
  try {
    walker = e !== null && typeof e === 'object' && e.walker === true;
    message = walker ? e.message : `reading it threw ${String(e && e.message !== undefined ? e.message : e)}`;
  } catch (_) {
    message = 'reading it threw an exception';
  }
  return { message, path: walker ? e.path : where() };
}
if (loose.length) parts.push(loose);
const numbers = new Float64Array(packed);
let at = 0;
for (const p of parts) {
  numbers.set(p, at);
  at += p.length;
}
return [new Float64Array(codes), numbers, strings.join('\u0000')];
"#;

thread_local! {
    static COPIER: Function = Function::new_with_args("value, maxDepth, maxValues, maxString, maxText", COPY);
}

/// `value` as a plain value, or an error naming where (under `what`) it
/// could not be read. Never lets a JS exception through.
pub fn plain(value: &JsValue, what: &str) -> Result<Plain, Error> {
    let limits = [MAX_DEPTH, MAX_VALUES, MAX_STRING, MAX_TEXT].map(|n| JsValue::from(n as f64));
    let args = Array::of5(value, &limits[0], &limits[1], &limits[2], &limits[3]);
    let copied = COPIER
        .with(|f| f.apply(&JsValue::NULL, &args))
        .map_err(|_| Error::new(Kind::Type, what, "could not be read: it threw an exception"))?;
    if !Array::is_array(&copied) {
        // Our own plain object: { message, path }.
        let field = |key: &str| Reflect::get(&copied, &key.into()).ok().and_then(|v| v.as_string()).unwrap_or_default();
        let path = field("path");
        let path = if path.is_empty() { what.to_string() } else { path };
        return Err(Error::new(Kind::Type, path, field("message")));
    }
    let copied: Array = copied.unchecked_into();
    let codes: Float64Array = copied.get(0).unchecked_into();
    let numbers: Float64Array = copied.get(1).unchecked_into();
    let strings = copied.get(2).as_string().unwrap_or_default();
    from_tape(&codes.to_vec(), &numbers.to_vec(), strings.split('\u{0}'))
}

/// The codes of a value's tape: the flat form in which the WebAssembly
/// layer hands over a JavaScript value (see `wasm::read`), one number per
/// code, then its payload.
pub mod tape {
    pub const NULL: f64 = 0.0;
    pub const FALSE: f64 = 1.0;
    pub const TRUE: f64 = 2.0;
    /// Then the number.
    pub const NUMBER: f64 = 3.0;
    /// The next string of the string list.
    pub const TEXT: f64 = 4.0;
    /// Then the count, then that many values.
    pub const LIST: f64 = 5.0;
    /// Then the count, then that many (key from the string list, value).
    pub const OBJECT: f64 = 6.0;
    /// Then the count: that many numbers, taken in turn from the numbers
    /// that come with the tape.
    pub const NUMBERS: f64 = 7.0;
}

/// The value a tape describes: `codes` as [`tape`] lays them out,
/// `numbers` the numbers of its packed arrays in order, and `strings`
/// the keys and strings in the order the tape uses them.
pub fn from_tape<'a>(
    codes: &[f64],
    numbers: &[f64],
    strings: impl IntoIterator<Item = &'a str>,
) -> Result<Plain, Error> {
    struct Reader<'c, S> {
        codes: &'c [f64],
        at: usize,
        numbers: &'c [f64],
        taken: usize,
        strings: S,
    }
    let broken = || Error::new(Kind::Type, "", "the value could not be read (a malformed tape)");
    impl<'a, S: Iterator<Item = &'a str>> Reader<'_, S> {
        fn next(&mut self) -> Option<f64> {
            let v = self.codes.get(self.at).copied();
            self.at += 1;
            v
        }
        fn count(&mut self) -> Option<usize> {
            let n = self.next()?;
            // A count is whole and no larger than what is left of the tape.
            (n >= 0.0 && n.fract() == 0.0 && n <= (self.codes.len() - self.at.min(self.codes.len())) as f64)
                .then_some(n as usize)
        }
        fn text(&mut self) -> Option<String> {
            self.strings.next().map(str::to_string)
        }
        fn value(&mut self, depth: usize) -> Option<Plain> {
            if depth > MAX_DEPTH {
                return None;
            }
            let code = self.next()?;
            Some(match code {
                tape::NULL => Plain::Null,
                tape::FALSE => Plain::Bool(false),
                tape::TRUE => Plain::Bool(true),
                tape::NUMBER => Plain::Number(self.next()?),
                tape::TEXT => Plain::Text(self.text()?),
                tape::LIST => {
                    let n = self.count()?;
                    let mut items = Vec::with_capacity(n);
                    for _ in 0..n {
                        items.push(self.value(depth + 1)?);
                    }
                    Plain::List(items)
                }
                tape::OBJECT => {
                    let n = self.count()?;
                    let mut entries = Vec::with_capacity(n);
                    for _ in 0..n {
                        let key = self.text()?;
                        entries.push((key, self.value(depth + 1)?));
                    }
                    Plain::Object(entries)
                }
                tape::NUMBERS => {
                    let n = self.next()?;
                    let left = self.numbers.len() - self.taken;
                    if !(n >= 0.0 && n.fract() == 0.0 && n <= left as f64) {
                        return None;
                    }
                    let n = n as usize;
                    let values = self.numbers[self.taken..self.taken + n].to_vec();
                    self.taken += n;
                    Plain::Numbers(values)
                }
                _ => return None,
            })
        }
    }
    let mut reader = Reader { codes, at: 0, numbers, taken: 0, strings: strings.into_iter() };
    let value = reader.value(0).ok_or_else(broken)?;
    if reader.at != codes.len() || reader.taken != numbers.len() {
        return Err(broken());
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[wasm_bindgen_test::wasm_bindgen_test]
    fn a_tape_reads_back_as_the_value() {
        use tape::*;
        let codes = [OBJECT, 2.0, NUMBER, 7.0, OBJECT, 1.0, NUMBERS, 3.0];
        let v = from_tape(&codes, &[1.0, 2.5, f64::NAN], ["seed", "x", "a"]).unwrap();
        let Plain::Object(entries) = v else { panic!("not an object") };
        assert_eq!(entries[0], ("seed".to_string(), Plain::Number(7.0)));
        let Plain::Object(inner) = &entries[1].1 else { panic!("not an object") };
        let Plain::Numbers(n) = &inner[0].1 else { panic!("not numbers") };
        assert_eq!(&n[..2], &[1.0, 2.5]);
        assert!(n[2].is_nan());
        // Counts past the end, unknown codes and leftovers are refused.
        assert!(from_tape(&[LIST, 5.0, NULL], &[], []).is_err());
        assert!(from_tape(&[9.0], &[], []).is_err());
        assert!(from_tape(&[NULL, NULL], &[], []).is_err());
        assert!(from_tape(&[NUMBERS, 2.0], &[1.0], []).is_err(), "more numbers than given");
        assert!(from_tape(&[NUMBERS, 1.0], &[1.0, 2.0], []).is_err(), "numbers left over");
        let deep: Vec<f64> = (0..=MAX_DEPTH).flat_map(|_| [LIST, 1.0]).chain([NULL]).collect();
        assert!(from_tape(&deep, &[], []).is_err());
    }
}
