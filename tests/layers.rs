//! The layer rule of `src/lib.rs`: each layer imports only from the layers
//! below it, and no modules import one another in a cycle. Every path in the
//! code of `src/` (comments and strings aside) that starts at `crate::`,
//! `super::`, `self::` or a child module is read, resolved to the module file
//! it names, and checked; a re-export (`pub use child::X`) counts as an import.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, lowest first, as `src/lib.rs` lists them.
const LAYERS: [&str; 9] = ["error", "model", "filter", "analysis", "run", "report", "draw", "app", "wasm"];

/// A module's path from the crate root, e.g. `["run", "session"]`.
type Module = Vec<String>;

/// The module a source file holds, from its path under `src/`.
fn module_of(path: &str) -> Module {
    let path = path.trim_end_matches(".rs");
    let mut parts: Module = path.split('/').map(str::to_string).collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

/// The paths a `use` tree names: `a::{b, c::{d, e}}` gives `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        // `a::b as c` names `a::b`.
        return vec![tree.split(" as ").next().unwrap_or(tree).trim().to_string()];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let (mut depth, mut start, mut items) = (0, 0, Vec::new());
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    items.into_iter().filter(|s| !s.trim().is_empty()).flat_map(|s| expand(&format!("{prefix}{}", s.trim()))).collect()
}

/// `text` with its comments, strings and character literals blanked out
/// (each of their characters a space, newlines kept), so that only code is read.
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let at = |k: usize| c.get(i + k).copied().unwrap_or('\0');
        let skip_to = |end: usize, out: &mut String| {
            let end = end.min(c.len());
            out.extend(c[i..end].iter().map(|&ch| blank(ch)));
            end
        };
        if at(0) == '/' && at(1) == '/' {
            let end = (i..c.len()).find(|&k| c[k] == '\n').unwrap_or(c.len());
            i = skip_to(end, &mut out);
        } else if at(0) == '/' && at(1) == '*' {
            let (mut depth, mut k) = (0, i);
            while k < c.len() {
                if c[k] == '/' && c.get(k + 1) == Some(&'*') {
                    depth += 1;
                    k += 2;
                } else if c[k] == '*' && c.get(k + 1) == Some(&'/') {
                    depth -= 1;
                    k += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    k += 1;
                }
            }
            i = skip_to(k, &mut out);
        } else if at(0) == 'r' && (at(1) == '"' || at(1) == '#') && (i == 0 || !ident(c[i - 1])) {
            let hashes = (1..).take_while(|&k| at(k) == '#').count();
            if at(1 + hashes) != '"' {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let close: String = std::iter::once('"').chain(std::iter::repeat_n('#', hashes)).collect();
            let body = i + 2 + hashes;
            let rest: String = c[body.min(c.len())..].iter().collect();
            let end = rest.find(&close).map_or(c.len(), |b| body + rest[..b].chars().count() + close.len());
            i = skip_to(end, &mut out);
        } else if at(0) == '"' {
            let mut k = i + 1;
            while k < c.len() && c[k] != '"' {
                k += if c[k] == '\\' { 2 } else { 1 };
            }
            i = skip_to(k + 1, &mut out);
        } else if at(0) == '\'' && (at(1) == '\\' || at(2) == '\'') {
            // A character literal ('x', '\n', '\u{2212}'); a lifetime ('a) is code.
            let end = (i + 2..c.len()).find(|&k| c[k] == '\'').map_or(c.len(), |k| k + 1);
            i = skip_to(end, &mut out);
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Every path a source file's code names that starts at `crate`, `super` or
/// `self`, or at one of `children` (the file's child modules, named as a
/// relative path), with the inline modules (`mod tests { … }`) it stands in.
fn paths(text: &str, children: &[String]) -> Vec<(String, Vec<String>)> {
    let code = code_only(text);
    let bytes = code.as_bytes();
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let word_at = |i: usize| -> &str {
        let len = code[i..].find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(code.len() - i);
        &code[i..i + len]
    };
    let rooted = |p: &str| ["crate::", "super::", "self::"].iter().any(|s| p.starts_with(s));
    let relative = |p: &str| children.iter().any(|c| p.starts_with(&format!("{c}::")) || p == c);
    let (mut found, mut inline, mut depth) = (Vec::new(), Vec::<(String, usize)>::new(), 0usize);
    let names = |inline: &[(String, usize)]| inline.iter().map(|(n, _)| n.clone()).collect::<Vec<String>>();
    let mut i = 0;
    while i < code.len() {
        let b = bytes[i];
        let boundary = i == 0 || !(ident(bytes[i - 1]) || bytes[i - 1] == b':');
        if b == b'{' {
            depth += 1;
        } else if b == b'}' {
            depth = depth.saturating_sub(1);
            if inline.last().is_some_and(|(_, d)| *d == depth) {
                inline.pop();
            }
        }
        if !boundary || !(b.is_ascii_alphabetic() || b == b'_') {
            i += code[i..].chars().next().map_or(1, char::len_utf8);
            continue;
        }
        let word = word_at(i);
        let rest = &code[i + word.len()..];
        if word == "mod" {
            let name = word_at(i + 3 + rest.len() - rest.trim_start().len());
            let after = rest.trim_start()[name.len()..].trim_start();
            if !name.is_empty() && after.starts_with('{') {
                inline.push((name.to_string(), depth));
            }
        } else if word == "use" {
            let end = rest.find(';').unwrap_or(rest.len());
            for p in expand(&rest[..end]) {
                let p = p.split_whitespace().collect::<String>();
                if rooted(&p) {
                    found.push((p, names(&inline)));
                } else if inline.is_empty() && relative(&p) {
                    found.push((format!("self::{p}"), names(&inline)));
                }
            }
            i += word.len() + end;
            continue;
        } else if rest.starts_with("::")
            && (["crate", "super", "self"].contains(&word) || inline.is_empty() && children.iter().any(|c| c == word))
        {
            let len =
                code[i..].find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).unwrap_or(code.len() - i);
            let p = code[i..i + len].trim_end_matches(':');
            found.push((if rooted(p) { p.to_string() } else { format!("self::{p}") }, names(&inline)));
            i += len;
            continue;
        }
        i += word.len();
    }
    found
}

/// The module a path names from module `from` (within its file's inline
/// modules `inline`): the longest prefix of the path that is a module of
/// the crate.
fn resolve(path: &str, from: &Module, inline: &[String], modules: &BTreeSet<Module>) -> Option<Module> {
    let mut segments = path.split("::").map(str::trim).filter(|s| !s.is_empty());
    let here: Module = from.iter().chain(inline).cloned().collect();
    let mut at: Module = match segments.next()? {
        "crate" => Vec::new(),
        "self" => here,
        "super" => here[..here.len().saturating_sub(1)].to_vec(),
        _ => return None,
    };
    for s in segments {
        if s == "super" {
            at.pop();
        } else {
            at.push(s.to_string());
        }
    }
    (0..=at.len()).rev().map(|n| at[..n].to_vec()).find(|m| modules.contains(m))
}

/// What breaks the layer rule in `files` (path under `src/`, text): an
/// upward import or a cycle, one line each.
fn violations(files: &[(String, String)]) -> Vec<String> {
    let modules: BTreeSet<Module> = files.iter().map(|(p, _)| module_of(p)).collect();
    let layer = |m: &Module| m.first().and_then(|top| LAYERS.iter().position(|l| l == top));
    let mut graph: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    let mut broken = Vec::new();
    for (path, text) in files {
        let from = module_of(path);
        let Some(from_layer) = layer(&from) else { continue };
        let children: Vec<String> = modules
            .iter()
            .filter(|m| m.len() == from.len() + 1 && m.starts_with(&from))
            .map(|m| m[from.len()].clone())
            .collect();
        for (p, inline) in paths(text, &children) {
            let Some(to) = resolve(&p, &from, &inline, &modules) else { continue };
            if to == from || to.is_empty() {
                continue;
            }
            match layer(&to) {
                Some(to_layer) if to_layer > from_layer => {
                    broken.push(format!("{path} imports {p}: layer {} above {}", LAYERS[to_layer], LAYERS[from_layer]))
                }
                _ => {}
            }
            graph.entry(from.clone()).or_default().insert(to);
        }
    }
    // A cycle is a module reached again from itself.
    for start in graph.keys() {
        let mut stack = vec![(start.clone(), vec![start.clone()])];
        let mut seen = BTreeSet::new();
        while let Some((m, trail)) = stack.pop() {
            for next in graph.get(&m).into_iter().flatten() {
                if next == start {
                    // Each cycle once, from its first module in order.
                    let names: Vec<String> = trail.iter().map(|m| m.join("::")).collect();
                    let first = (0..names.len()).min_by_key(|&i| &names[i]).unwrap_or(0);
                    let mut turned: Vec<&str> =
                        names[first..].iter().chain(&names[..first]).map(String::as_str).collect();
                    turned.push(turned[0]);
                    broken.push(format!("cycle: {}", turned.join(" → ")));
                } else if seen.insert(next.clone()) {
                    let mut t = trail.clone();
                    t.push(next.clone());
                    stack.push((next.clone(), t));
                }
            }
        }
    }
    broken.sort();
    broken.dedup();
    broken
}

fn sources(dir: &Path, under: &Path, out: &mut Vec<(String, String)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "bin") {
                sources(&path, under, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            let name = path.strip_prefix(under).unwrap().to_string_lossy().replace('\\', "/");
            out.push((name, std::fs::read_to_string(&path).unwrap()));
        }
    }
}

#[test]
fn every_layer_imports_only_from_below_and_no_module_is_in_a_cycle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &src, &mut files);
    assert!(files.len() > 30, "found only {} source files", files.len());
    let broken = violations(&files);
    assert!(broken.is_empty(), "the layer rule is broken:\n{}", broken.join("\n"));
}

#[test]
fn every_top_level_module_is_a_layer() {
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let declared: Vec<&str> =
        lib.lines().filter_map(|l| l.trim().strip_prefix("pub mod ")).map(|m| m.trim_end_matches(';')).collect();
    assert_eq!(declared, LAYERS, "src/lib.rs declares its layers in this order");
}

fn file(path: &str, text: &str) -> (String, String) {
    (path.to_string(), text.to_string())
}

#[test]
fn the_check_finds_an_upward_import_and_a_cycle() {
    let files = [
        file("model/mod.rs", "pub mod a;\npub mod b;"),
        file("model/a.rs", "use crate::model::b::B;\n// use crate::run::x;"),
        file("model/b.rs", "use crate::model::{a::A, c};\nfn f() { crate::run::x::go() }"),
        file("run/mod.rs", "pub mod x;"),
        file("run/x.rs", "use super::super::model::a::A;\n#[cfg(test)]\nmod tests {\n    use super::*;\n}"),
    ];
    assert_eq!(
        violations(&files),
        [
            "cycle: model::a → model::b → model::a",
            "cycle: model::a → model::b → run::x → model::a",
            "model/b.rs imports crate::run::x::go: layer run above model"
        ]
    );
    let fine =
        [file("model/mod.rs", "pub mod a;"), file("model/a.rs", "use crate::error::Error;"), file("error.rs", "")];
    assert!(violations(&fine).is_empty());
}

#[test]
fn the_check_reads_parents_aliases_relative_paths_and_code_after_strings() {
    let files = [
        file("error.rs", ""),
        // A parent that re-exports its child, which imports the parent back.
        file("wasm/mod.rs", "mod app;\npub use app::App;\npub fn js() { read::plain() }\nmod read;"),
        file("wasm/app.rs", "use super::js;\npub struct App;"),
        file("wasm/read.rs", "pub fn plain() {}"),
        file("run/mod.rs", "pub mod x;"),
        file("run/x.rs", "pub fn go() {}"),
        file("model/mod.rs", "pub mod a;\npub mod b;\npub mod c;"),
        // An alias, and a path after a string holding "//".
        file("model/a.rs", "use crate::run as r;"),
        file("model/b.rs", "fn f() { let u = \"a//b\"; crate::run::x::go(); }"),
        // Strings, comments and an inline test module's `super` are not imports.
        file(
            "model/c.rs",
            "const S: &str = \"crate::run::x\"; /* crate::run */ const C: char = '\"';\n\
             #[cfg(test)]\nmod tests {\n    use super::*;\n}\nfn g<'a>(s: &'a str) {}",
        ),
    ];
    assert_eq!(
        violations(&files),
        [
            "cycle: wasm → wasm::app → wasm",
            "model/a.rs imports crate::run: layer run above model",
            "model/b.rs imports crate::run::x::go: layer run above model",
        ]
    );
}

#[test]
fn use_trees_expand_to_every_path() {
    assert_eq!(expand("crate::{a::B, c::{D, e::F as G}}"), ["crate::a::B", "crate::c::D", "crate::c::e::F"]);
    let found: Vec<String> =
        paths("use crate::x::{Y, z};\nlet a = crate::w::v(1); // crate::not", &[]).into_iter().map(|p| p.0).collect();
    assert_eq!(found, ["crate::x::Y", "crate::x::z", "crate::w::v"]);
    let inside = paths("mod tests {\n    use super::*;\n}\nuse self::k::L;", &[]);
    assert_eq!(inside, [("super::*".to_string(), vec!["tests".to_string()]), ("self::k::L".to_string(), vec![])]);
}
