//! The layer rule of `src/lib.rs`: each layer imports only from the layers
//! below it, and no modules import one another in a cycle. Every `crate::`,
//! `super::` and `self::` path in `src/` (comments aside) is read, resolved
//! to the module file it names, and checked.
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
    let Some(open) = tree.find('{') else { return vec![tree.to_string()] };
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

/// Every path a source file's code names that starts at `crate`, `super` or
/// `self`, comments left out. `in_tests` tells for each path whether it
/// stands in an inline `mod tests`, where `super` is the file's own module.
fn paths(text: &str) -> Vec<(String, bool)> {
    let mut code = String::new();
    let mut tests_from = usize::MAX;
    for line in text.lines() {
        let line = line.split("//").next().unwrap_or("");
        if line.trim_start().starts_with("mod tests") && tests_from == usize::MAX {
            tests_from = code.len();
        }
        code.push_str(line);
        code.push('\n');
    }
    let mut found = Vec::new();
    let bytes = code.as_bytes();
    let mut i = 0;
    while i < code.len() {
        let rest = &code[i..];
        let starts = ["use ", "crate::", "super::", "self::"].into_iter().find(|s| rest.starts_with(s));
        let boundary =
            i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_' || bytes[i - 1] == b':');
        match starts {
            Some("use ") if boundary => {
                let end = rest.find(';').unwrap_or(rest.len());
                let tree = rest[4..end].trim();
                if ["crate::", "super::", "self::"].iter().any(|s| tree.starts_with(s)) {
                    found.extend(expand(tree).into_iter().map(|p| (p, i >= tests_from)));
                }
                i += end.max(1);
            }
            Some(s) if s != "use " && boundary => {
                let len = rest.find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).unwrap_or(rest.len());
                found.push((rest[..len].trim_end_matches(':').to_string(), i >= tests_from));
                i += len.max(1);
            }
            _ => i += rest.chars().next().map_or(1, char::len_utf8),
        }
    }
    found
}

/// The module a path names: its longest prefix that is a module of the crate.
fn resolve(path: &str, from: &Module, in_tests: bool, modules: &BTreeSet<Module>) -> Option<Module> {
    let mut segments = path.split("::").map(str::trim).filter(|s| !s.is_empty());
    let mut at: Module = match segments.next()? {
        "crate" => Vec::new(),
        "self" => from.clone(),
        "super" => {
            let mut m = from.clone();
            if !in_tests {
                m.pop();
            }
            m
        }
        _ => return None,
    };
    let mut best = None;
    for s in segments {
        if s == "super" {
            at.pop();
            continue;
        }
        at.push(s.to_string());
        if modules.contains(&at) {
            best = Some(at.clone());
        }
    }
    best.or_else(|| modules.contains(&at).then_some(at))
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
        for (p, in_tests) in paths(text) {
            let Some(to) = resolve(&p, &from, in_tests, &modules) else { continue };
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
fn use_trees_expand_to_every_path() {
    assert_eq!(expand("crate::{a::B, c::{D, e::F}}"), ["crate::a::B", "crate::c::D", "crate::c::e::F"]);
    let found: Vec<String> =
        paths("use crate::x::{Y, z};\nlet a = crate::w::v(1); // crate::not").into_iter().map(|p| p.0).collect();
    assert_eq!(found, ["crate::x::Y", "crate::x::z", "crate::w::v"]);
}
