//! The library's modules read bottom up: no file of `src/` imports another round a loop, and
//! each top-level module imports only the layers below it (`docs/architecture.md`).
//!
//! The graph has an edge from file `a` to file `b` when `a` names a path into `b` (`crate::`,
//! `super::` or `self::`, with `use` groups expanded) outside comments and unit tests; a path
//! into a module's child counts as one into the file that holds the child.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The top-level modules, lowest layer first; a module may import only those before it.
const LAYERS: &[&[&str]] =
    &[&["error", "mesh", "rng"], &["geometry"], &["kdtree"], &["simd"], &["robust"], &["scene"], &["capi"]];

/// Module path (`simd::pack`, `""` for the crate root) to source text, for every file of `src/`.
fn modules(dir: &Path, prefix: &[String], out: &mut BTreeMap<String, String>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        let name = path.file_stem().and_then(|s| s.to_str()).expect("a UTF-8 name").to_string();
        if path.is_dir() {
            let mut inner = prefix.to_vec();
            inner.push(name);
            modules(&path, &inner, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let mut parts = prefix.to_vec();
            if name != "mod" && name != "lib" {
                parts.push(name);
            }
            out.insert(parts.join("::"), std::fs::read_to_string(&path).expect("a readable file"));
        }
    }
}

/// The text that counts: comment lines and the unit tests (`#[cfg(test)] mod tests`, last in
/// a file by convention) dropped.
fn code(text: &str) -> String {
    let kept: Vec<&str> = text.lines().filter(|l| !l.trim_start().starts_with("//")).collect();
    let kept = kept.join("\n");
    let tests = kept.find("#[cfg(test)]\nmod tests").unwrap_or(kept.len());
    kept[..tests].to_string()
}

/// Every path starting with `crate`, `super` or `self` in `code`, `use` groups expanded:
/// `crate::a::{b, c::D}` gives `crate::a::b` and `crate::a::c::D`.
fn paths(code: &str) -> Vec<Vec<String>> {
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts_word = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        let head = ["crate::", "super::", "self::"].iter().find(|h| code[i..].starts_with(**h));
        match head {
            Some(_) if starts_word => {
                let (found, end) = path_at(code, i);
                out.extend(found);
                i = end;
            }
            _ => i += 1,
        }
    }
    out
}

/// The paths of the path (or `use` tree) starting at byte `start`, and where it ends.
fn path_at(code: &str, start: usize) -> (Vec<Vec<String>>, usize) {
    let bytes = code.as_bytes();
    let mut segments = Vec::new();
    let mut i = start;
    loop {
        let word_start = i;
        while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
            i += 1;
        }
        if i > word_start {
            segments.push(code[word_start..i].to_string());
        }
        if code[i..].starts_with("::{") {
            let open = i + 2;
            let close = matching_brace(code, open);
            let mut out = Vec::new();
            for item in split_top_level(&code[open + 1..close]) {
                let item = item.trim();
                if item.is_empty() || item == "self" {
                    continue;
                }
                let (inner, _) = path_at(item, 0);
                out.extend(inner.into_iter().map(|tail| segments.iter().cloned().chain(tail).collect()));
            }
            return (out, close + 1);
        }
        if code[i..].starts_with("::") && i > word_start {
            i += 2;
            continue;
        }
        return (vec![segments], i.max(start + 1));
    }
}

/// The index of the `}` closing the `{` at `open`.
fn matching_brace(code: &str, open: usize) -> usize {
    let mut depth = 0;
    for (i, c) in code[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return open + i;
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced braces in a use group")
}

/// `a, b::{c, d}, e` split at its top-level commas.
fn split_top_level(group: &str) -> Vec<&str> {
    let (mut out, mut depth, mut from) = (Vec::new(), 0, 0);
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&group[from..i]);
                from = i + 1;
            }
            _ => {}
        }
    }
    out.push(&group[from..]);
    out
}

/// The file a path named in module `current` leads to: the longest module prefix of the
/// resolved path. Re-exports at the crate root (`crate::Scene`) lead to the module they come
/// from, `root_items`.
fn resolve(
    current: &str,
    path: &[String],
    modules: &BTreeMap<String, String>,
    root_items: &BTreeMap<String, String>,
) -> Option<String> {
    let mut base: Vec<String> =
        if current.is_empty() { Vec::new() } else { current.split("::").map(String::from).collect() };
    let mut rest = path;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            rest = &rest[1..];
            if let Some(module) = rest.first().and_then(|item| root_items.get(item)) {
                base.push(module.clone());
                rest = &rest[1..];
            }
        }
        Some("super") => {
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        Some("self") => rest = &rest[1..],
        _ => return None,
    }
    let mut full: Vec<String> = base.into_iter().chain(rest.iter().cloned()).collect();
    while !full.is_empty() {
        let key = full.join("::");
        if modules.contains_key(&key) {
            return Some(key);
        }
        full.pop();
    }
    None
}

/// The items `src/lib.rs` re-exports, with the module each comes from.
fn root_items(lib: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for line in code(lib).lines() {
        let Some(rest) = line.trim().strip_prefix("pub use ") else { continue };
        let rest = rest.trim_end_matches(';');
        let Some((module, items)) = rest.split_once("::") else { continue };
        let items = items.trim_start_matches('{').trim_end_matches('}');
        for item in items.split(',') {
            out.insert(item.trim().to_string(), module.to_string());
        }
    }
    out
}

/// The file-level import graph of `src/`.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mut files = BTreeMap::new();
    modules(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &[], &mut files);
    let roots = root_items(&files[""]);
    let mut edges = BTreeMap::new();
    for (module, text) in &files {
        let targets: BTreeSet<String> = paths(&code(text))
            .iter()
            .filter_map(|p| resolve(module, p, &files, &roots))
            .filter(|t| t != module && !t.starts_with(&format!("{module}::")) && !t.is_empty())
            .filter(|t| module.is_empty() || !module.starts_with(&format!("{t}::")))
            .collect();
        edges.insert(module.clone(), targets);
    }
    edges
}

/// A cycle of `edges`, if any (depth-first search, three colours).
fn find_cycle(edges: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        done: &mut BTreeSet<String>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|n| n == node) {
            return Some(stack[at..].to_vec());
        }
        if done.contains(node) {
            return None;
        }
        stack.push(node.to_string());
        for next in edges.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, edges, done, stack) {
                return Some(cycle);
            }
        }
        stack.pop();
        done.insert(node.to_string());
        None
    }
    let (mut done, mut stack) = (BTreeSet::new(), Vec::new());
    edges.keys().find_map(|node| visit(node, edges, &mut done, &mut stack))
}

#[test]
fn no_file_imports_another_round_a_loop() {
    let edges = graph();
    assert!(edges.len() > 40, "the walk found {} files only", edges.len());
    assert!(edges["scene::committed"].contains("robust"), "the parser must see `use crate::robust::{{..}}`");
    if let Some(cycle) = find_cycle(&edges) {
        panic!("import cycle: {}", cycle.join(" -> "));
    }
}

#[test]
fn each_layer_imports_only_the_layers_below() {
    let rank = |module: &str| {
        let top = module.split("::").next().unwrap_or_default();
        LAYERS.iter().position(|layer| layer.contains(&top))
    };
    let mut wrong = Vec::new();
    for (from, targets) in graph() {
        let Some(from_rank) = rank(&from) else { continue };
        for to in targets {
            let to_rank = rank(&to).unwrap_or_else(|| panic!("{to} is in no layer of LAYERS"));
            if to_rank > from_rank {
                wrong.push(format!("{from} -> {to}"));
            }
        }
    }
    assert!(wrong.is_empty(), "imports of a higher layer: {wrong:?}");
}

#[test]
fn the_search_finds_a_planted_cycle_and_passes_a_tree() {
    let graph = |pairs: &[(&str, &str)]| {
        let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in pairs {
            edges.entry(a.to_string()).or_default().insert(b.to_string());
            edges.entry(b.to_string()).or_default();
        }
        edges
    };
    let tree = graph(&[("scene", "simd"), ("scene", "geometry"), ("simd", "geometry")]);
    assert_eq!(find_cycle(&tree), None);
    let looped = graph(&[("scene", "simd"), ("simd", "kdtree"), ("kdtree", "scene"), ("kdtree", "geometry")]);
    let cycle = find_cycle(&looped).expect("the planted cycle");
    assert_eq!(cycle.len(), 3, "{cycle:?}");
    let parsed = paths("use crate::a::{b, c::{D, E}};\nsuper::super::f()");
    assert_eq!(parsed.len(), 4, "{parsed:?}");
    assert_eq!(parsed[2], ["crate", "a", "c", "E"]);
}
