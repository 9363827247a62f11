//! Reading what JavaScript hands over, without ever letting its exceptions
//! run through a WebAssembly frame.
//!
//! A getter that throws, a Proxy trap, a revoked Proxy: any JS exception
//! raised while Rust code is on the stack and not caught by the binding
//! would unwind through WebAssembly without cleanup, leaving the instance
//! poisoned. So every step that can run the caller's code (a property read,
//! `Array.isArray` on a revoked Proxy, `Object.keys` through an `ownKeys`
//! trap, a conversion to a string) is a call of a JavaScript built-in
//! through an import marked `catch`, which turns the exception into an
//! `Err`. The walk refuses what is too deep or too large before copying it.
//!
//! An array of numbers is read in bulk: `Array.prototype.every` with
//! `Number.isFinite` checks its items without converting any, then
//! `Float64Array.prototype.set` copies them (a typed array in one copy).
//! Only an array with something else in it (a string, `NaN`, a hole) is
//! read item by item.
//!
//! No JavaScript is compiled at run time (no `eval`, no `Function`) and
//! the module brings no JavaScript of its own, so the package runs under a
//! Content-Security-Policy of `script-src 'self' 'wasm-unsafe-eval'`, and
//! the same `.wasm` binds for every wasm-bindgen target, `no-modules` too.

use crate::error::{Error, Kind};
use crate::run::plain::{Plain, MAX_DEPTH};
use js_sys::{Array, BigInt64Array, BigUint64Array, DataView, Float64Array, Function, JsString};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// The most values (numbers, strings, items, keys) one argument may hold:
/// room for the largest recorded run, 2,000,000 samples of six numbers.
pub const MAX_VALUES: usize = 15_000_000;
/// The longest string a config may hold (names and moves are short).
pub const MAX_STRING: usize = 10_000;
/// The most characters all the strings and keys of one argument may hold
/// together: a script of a thousand moves takes a few thousand. Counted
/// before a string is copied into the module, so that a refused value
/// costs no memory.
pub const MAX_TEXT: usize = 1_000_000;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(catch, js_namespace = Array, js_name = isArray)]
    fn is_array(value: &JsValue) -> Result<bool, JsValue>;
    #[wasm_bindgen(catch, js_namespace = ArrayBuffer, js_name = isView)]
    fn is_view(value: &JsValue) -> Result<bool, JsValue>;
    #[wasm_bindgen(catch, js_namespace = Object, js_name = keys)]
    fn keys(value: &JsValue) -> Result<Array, JsValue>;
    #[wasm_bindgen(catch, js_namespace = Reflect, js_name = get)]
    fn get(target: &JsValue, key: &JsValue) -> Result<JsValue, JsValue>;
    #[wasm_bindgen(catch, js_namespace = Reflect, js_name = get)]
    fn get_index(target: &JsValue, index: u32) -> Result<JsValue, JsValue>;
    #[wasm_bindgen(catch, js_namespace = Reflect, js_name = apply)]
    fn apply(f: &Function, this: &JsValue, args: &Array) -> Result<JsValue, JsValue>;
    /// `Reflect.apply` of a built-in that returns a boolean (`every`).
    #[wasm_bindgen(catch, js_namespace = Reflect, js_name = apply)]
    fn apply_bool(f: &Function, this: &JsValue, args: &Array) -> Result<bool, JsValue>;
    /// `String(value)`, which may run the value's own `toString`.
    #[wasm_bindgen(catch, js_name = String)]
    fn string_of(value: &JsValue) -> Result<JsValue, JsValue>;
    /// A `Float64Array` the reader fills.
    #[wasm_bindgen(js_name = Float64Array)]
    type Copy;
    /// `copy.set(source)`: the items of an array-like (or a typed array)
    /// converted to numbers, read by index and never through an iterator.
    #[wasm_bindgen(catch, method, js_class = Float64Array, js_name = set)]
    fn set_from(this: &Copy, source: &JsValue) -> Result<(), JsValue>;

    #[wasm_bindgen(thread_local_v2, js_namespace = Number, js_name = isFinite)]
    static IS_FINITE: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Array", "prototype"], js_name = every)]
    static EVERY: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Array", "prototype"], js_name = slice)]
    static SLICE: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Array", "prototype"], js_name = concat)]
    static CONCAT: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Array", "prototype"], js_name = map)]
    static MAP: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = Array, js_name = isArray)]
    static IS_ARRAY: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Function", "prototype"], js_name = apply)]
    static FN_APPLY: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Function", "prototype"], js_name = call)]
    static FN_CALL: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = Float64Array, js_name = of)]
    static F64_OF: Function;
    #[wasm_bindgen(thread_local_v2, js_name = Float64Array)]
    static F64: JsValue;
    #[wasm_bindgen(thread_local_v2, js_namespace = ["Function", "prototype"], js_name = bind)]
    static FN_BIND: Function;
    #[wasm_bindgen(thread_local_v2, js_namespace = Float64Array, js_name = prototype)]
    static F64_PROTO: js_sys::Object;
}

/// The argument lists of the built-ins the rows of a list are read with,
/// made once: `[Array.isArray]`; `[row => Float64Array.of(...row)]` as
/// `Function.prototype.apply` bound to `Float64Array.of`; and
/// `[typed => typed.length]` as `Function.prototype.call` bound to the
/// typed arrays' `length` getter. All three are built-ins, none compiled.
struct RowTools {
    is_array: Array,
    of_row: Array,
    length_of: Array,
}

thread_local! {
    static ROW_TOOLS: Option<RowTools> = (|| {
        let bind = |f: &Function, args: Array| FN_BIND.with(|bind| apply(bind, f, &args)).ok();
        let is_array = IS_ARRAY.with(|f| Array::of1(f));
        let of_row = F64_OF.with(|of| F64.with(|f64| FN_APPLY.with(|a| bind(a, Array::of2(of, f64)))))?;
        let typed = F64_PROTO.with(|p| js_sys::Object::get_prototype_of(p));
        let descriptor = js_sys::Object::get_own_property_descriptor(&typed, &"length".into());
        let getter = js_sys::Reflect::get(&descriptor, &"get".into()).ok()?;
        let length_of = FN_CALL.with(|call| bind(call, Array::of1(&getter)))?;
        Some(RowTools { is_array, of_row: Array::of1(&of_row), length_of: Array::of1(&length_of) })
    })();
}

/// Rows of a list read together, this many at a time: a chunk's copies stay
/// small whatever the rows hold, and the count of values is checked after
/// each.
const ROWS_AT_ONCE: u32 = 64;

/// Why a value could not be read, and where.
struct Fail {
    message: String,
    path: String,
}

/// One step of the path to the value being read.
enum Step {
    Key(String),
    Index(usize),
}

struct Walk {
    stack: Vec<Step>,
    count: usize,
    text_total: usize,
    /// `[Number.isFinite]`, the argument list of `every`.
    finite: Array,
}

impl Walk {
    /// The path as the error names it: `moves[2].tilt_deg`.
    fn path(&self) -> String {
        let mut out = String::new();
        for (i, step) in self.stack.iter().enumerate() {
            match step {
                Step::Index(k) => out.push_str(&format!("[{k}]")),
                Step::Key(k) if i > 0 => {
                    out.push('.');
                    out.push_str(k);
                }
                Step::Key(k) => out.push_str(k),
            }
        }
        out
    }

    fn fail(&self, message: impl Into<String>) -> Fail {
        Fail { message: message.into(), path: self.path() }
    }

    /// What a caught exception says: `reading it threw <its message>`.
    fn threw(&self, e: JsValue) -> Fail {
        let said = if e.is_object() || e.is_function() {
            match get(&e, &"message".into()) {
                Ok(m) if !m.is_undefined() => Ok(m),
                Ok(_) => Ok(e),
                Err(_) => Err(()),
            }
        } else {
            Ok(e)
        };
        let text = said.and_then(|v| string_of(&v).ok().and_then(|s| s.as_string()).ok_or(()));
        self.fail(match text {
            Ok(text) => format!("reading it threw {text}"),
            Err(()) => "reading it threw an exception".to_string(),
        })
    }

    fn take(&mut self, n: usize) -> Result<(), Fail> {
        self.count = self.count.saturating_add(n);
        if self.count > MAX_VALUES {
            return Err(self.fail(format!("holds more than {MAX_VALUES} values in all")));
        }
        Ok(())
    }

    /// A JS string, its length checked before it is copied.
    fn text(&mut self, s: &JsValue) -> Result<String, Fail> {
        let n = s.unchecked_ref::<JsString>().length() as usize;
        if n > MAX_STRING {
            return Err(self.fail(format!("a string of {n} characters, more than the {MAX_STRING} it can take")));
        }
        self.text_total += n;
        if self.text_total > MAX_TEXT {
            return Err(self.fail(format!("holds more than {MAX_TEXT} characters of strings and keys in all")));
        }
        let s = s.as_string().unwrap_or_default();
        if s.contains('\0') {
            return Err(self.fail("a string holds a NUL character"));
        }
        Ok(s)
    }

    /// An array's length, as a count of values.
    fn length(&mut self, v: &JsValue) -> Result<usize, Fail> {
        let n = get(v, &"length".into()).map_err(|e| self.threw(e))?.as_f64().unwrap_or(0.0);
        let n = if n.is_nan() || n < 0.0 { 0.0 } else { n.floor() };
        if n > MAX_VALUES as f64 {
            return Err(self.fail(format!("holds more than {MAX_VALUES} values in all")));
        }
        let n = n as usize;
        self.take(n)?;
        Ok(n)
    }

    /// The numbers of an array-like (or typed array) of `n` items, in one
    /// copy, written by `set` straight into the vector through a view of
    /// the module's memory.
    fn bulk(&self, v: &JsValue, n: usize) -> Result<Vec<f64>, JsValue> {
        let mut out: Vec<f64> = vec![0.0; n];
        // SAFETY: the view covers `out`'s n elements, which stay allocated and
        // in place while `set` writes them, and it is dropped before `out` is
        // used again. Should the caller's code, run by `set`, grow the memory,
        // the view is detached and `set` throws (caught) instead of writing.
        let view: Copy = unsafe { Float64Array::view_mut_raw(out.as_mut_ptr(), n) }.unchecked_into();
        view.set_from(v)?;
        drop(view);
        Ok(out)
    }

    /// An array: its numbers in bulk when they are all finite numbers, else
    /// item by item, as `Numbers` while they are numbers and as a `List`
    /// from the first that is not.
    fn array(&mut self, v: &JsValue, depth: usize) -> Result<Plain, Fail> {
        let n = self.length(v)?;
        if EVERY.with(|every| apply_bool(every, v, &self.finite)).map_err(|e| self.threw(e))? {
            // A hole passes `every` and reads as NaN: then item by item.
            if let Ok(numbers) = self.bulk(v, n) {
                if numbers.iter().all(|x| x.is_finite()) {
                    return Ok(Plain::Numbers(numbers));
                }
            }
        }
        if depth + 1 < MAX_DEPTH {
            let count = self.count;
            match self.rows(v, n) {
                Some(rows) => return Ok(Plain::List(rows)),
                None => self.count = count,
            }
        }
        let mut numbers = Vec::with_capacity(n.min(1 << 16));
        for i in 0..n {
            let x = get_index(v, i as u32).map_err(|e| self.threw(e))?;
            if let Some(x) = x.as_f64() {
                numbers.push(x);
                continue;
            }
            let mut items: Vec<Plain> = numbers.into_iter().map(Plain::Number).collect();
            items.reserve(n - i);
            // The numbers read so far count again as items, as every other item does.
            self.take(items.len())?;
            self.stack.push(Step::Index(i));
            items.push(self.item(&x, depth)?);
            self.stack.pop();
            for j in i + 1..n {
                self.stack.push(Step::Index(j));
                let x = get_index(v, j as u32).map_err(|e| self.threw(e))?;
                items.push(self.item(&x, depth)?);
                self.stack.pop();
            }
            return Ok(Plain::List(items));
        }
        Ok(Plain::Numbers(numbers))
    }

    /// A list of `n` rows of finite numbers (recorded measurements), read
    /// [`ROWS_AT_ONCE`] rows at a time with a dozen calls: the rows checked to
    /// be arrays, concatenated and checked to hold finite numbers only, their
    /// lengths taken from typed copies. `None` for anything else (a hole, a
    /// string, an exception, a length that changed), which the caller then
    /// reads item by item and reports.
    fn rows(&mut self, v: &JsValue, n: usize) -> Option<Vec<Plain>> {
        let mut items = Vec::with_capacity(n);
        ROW_TOOLS.with(|tools| {
            let tools = tools.as_ref()?;
            let mut start = 0;
            while start < n {
                let end = (start + ROWS_AT_ONCE as usize).min(n);
                let bounds = Array::of2(&(start as f64).into(), &(end as f64).into());
                let chunk = SLICE.with(|slice| apply(slice, v, &bounds)).ok()?;
                if !EVERY.with(|every| apply_bool(every, &chunk, &tools.is_array)).ok()? {
                    return None;
                }
                // `[].concat(...rows)`: the rows' items in one array (30 times
                // faster than `flat` in V8), holes kept as holes.
                let flat = CONCAT.with(|concat| apply(concat, &Array::new(), chunk.unchecked_ref())).ok()?;
                if !EVERY.with(|every| apply_bool(every, &flat, &self.finite)).ok()? {
                    return None;
                }
                let typed = MAP.with(|map| apply(map, &chunk, &tools.of_row)).ok()?;
                let lengths = MAP.with(|map| apply(map, &typed, &tools.length_of)).ok()?;
                let lengths = self.bulk(&lengths, end - start).ok()?;
                let mut total = 0usize;
                for &len in &lengths {
                    if !(len >= 0.0 && len.fract() == 0.0 && len <= MAX_VALUES as f64) {
                        return None;
                    }
                    total += len as usize;
                }
                self.take(total).ok()?;
                if get(&flat, &"length".into()).ok()?.as_f64() != Some(total as f64) {
                    return None;
                }
                // A hole passes `every` and reads as NaN.
                let numbers = self.bulk(&flat, total).ok()?;
                if !numbers.iter().all(|x| x.is_finite()) {
                    return None;
                }
                let mut at = 0;
                for &len in &lengths {
                    let len = len as usize;
                    items.push(Plain::Numbers(numbers[at..at + len].to_vec()));
                    at += len;
                }
                start = end;
            }
            Some(items)
        })
    }

    /// An item of a list: an array in it (a row of recorded numbers) read
    /// without the checks a value at the top needs.
    fn item(&mut self, x: &JsValue, depth: usize) -> Result<Plain, Fail> {
        if depth + 1 < MAX_DEPTH && is_array(x).map_err(|e| self.threw(e))? {
            return self.array(x, depth + 1);
        }
        self.value(x, depth + 1)
    }

    fn value(&mut self, v: &JsValue, depth: usize) -> Result<Plain, Fail> {
        if v.is_null() || v.is_undefined() {
            return Ok(Plain::Null);
        }
        if let Some(b) = v.as_bool() {
            return Ok(Plain::Bool(b));
        }
        if let Some(x) = v.as_f64() {
            self.take(1)?;
            return Ok(Plain::Number(x));
        }
        if v.is_string() {
            let s = self.text(v)?;
            self.take(1)?;
            return Ok(Plain::Text(s));
        }
        if !v.is_object() {
            let what = if v.is_bigint() {
                "a BigInt"
            } else if v.is_symbol() {
                "a symbol"
            } else if v.is_function() {
                "a function"
            } else {
                "this value"
            };
            return Err(self.fail(format!(
                "{what} cannot be read; expected a number, a string, a boolean, an array or an object"
            )));
        }
        if depth >= MAX_DEPTH {
            return Err(self.fail(format!("nested deeper than {MAX_DEPTH} levels")));
        }
        // A real typed array (a Proxy of one is not a view): its numbers in one copy.
        if is_view(v).map_err(|e| self.threw(e))? {
            if v.is_instance_of::<DataView>()
                || v.is_instance_of::<BigInt64Array>()
                || v.is_instance_of::<BigUint64Array>()
            {
                return Err(
                    self.fail("this kind of typed array cannot be read; give a Float64Array or an array of numbers")
                );
            }
            let n = self.length(v)?;
            return self.bulk(v, n).map(Plain::Numbers).map_err(|e| self.threw(e));
        }
        if is_array(v).map_err(|e| self.threw(e))? {
            return self.array(v, depth);
        }
        let keys = keys(v).map_err(|e| self.threw(e))?;
        let n = keys.length() as usize;
        self.take(n)?;
        let mut entries = Vec::with_capacity(n);
        for i in 0..n {
            let key = keys.get(i as u32);
            let name = self.text(&key)?;
            self.stack.push(Step::Key(name.clone()));
            let x = get(v, &key).map_err(|e| self.threw(e))?;
            let x = self.value(&x, depth + 1)?;
            self.stack.pop();
            entries.push((name, x));
        }
        Ok(Plain::Object(entries))
    }
}

/// `value` as a plain value, or an error naming where (under `what`) it
/// could not be read. Never lets a JS exception through.
pub fn plain(value: &JsValue, what: &str) -> Result<Plain, Error> {
    let finite = IS_FINITE.with(|f| Array::of1(f));
    let mut walk = Walk { stack: Vec::new(), count: 0, text_total: 0, finite };
    walk.value(value, 0).map_err(|Fail { message, path }| {
        let path = if path.is_empty() { what.to_string() } else { path };
        Error::new(Kind::Type, path, message)
    })
}
