//! Every function `include/kdrt.h` declares says, in its doc comment, what NULL does, which
//! errors it sets and whether it is thread-safe, as Embree's man pages say for each call (the
//! README promises it). The doc comments are the Rust ones of `src/capi`, which cbindgen copies;
//! each states the three in sentences of a fixed form, so that a missing one is found here:
//!
//! - `NULL: ...` what a NULL handle or pointer argument does;
//! - `Errors: ...` the `KDRT_ERROR_*` codes the call sets, or `none`;
//! - `Thread safety: ...` saying `thread-safe` or `not thread-safe`, and for what.

use std::path::Path;

/// The functions the header declares, each with the doc comment above it (its `//` lines).
fn documented_functions(header: &str) -> Vec<(String, String)> {
    let lines: Vec<&str> = header.lines().collect();
    let mut found = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        // A declaration is one line, `type name(args);`, outside the C++ inline helpers.
        let is_declaration = !line.starts_with(char::is_whitespace)
            && !line.starts_with("//")
            && !line.starts_with("inline ")
            && line.ends_with(");");
        let Some(name) = is_declaration.then(|| function_name(line)).flatten() else { continue };
        let doc: Vec<&str> = lines[..i]
            .iter()
            .rev()
            .take_while(|l| l.starts_with("//"))
            .map(|l| l.trim_start_matches('/').trim())
            .collect();
        let doc = doc.into_iter().rev().collect::<Vec<_>>().join(" ");
        found.push((name, doc));
    }
    found
}

/// The name of the `kdrt` function a declaration line declares.
fn function_name(line: &str) -> Option<String> {
    let open = line.find('(')?;
    let name = line[..open].rsplit(|c: char| !c.is_alphanumeric() && c != '_').next()?;
    name.starts_with("kdrt").then(|| name.to_string())
}

/// The text of the sentence of `doc` that starts with `label`, up to the next label or the
/// `# Safety` section.
fn sentence<'a>(doc: &'a str, label: &str) -> Option<&'a str> {
    let start = doc.find(label)? + label.len();
    let rest = &doc[start..];
    let end = ["NULL:", "Errors:", "Thread safety:", "# Safety"].iter().filter_map(|l| rest.find(l)).min();
    Some(rest[..end.unwrap_or(rest.len())].trim())
}

#[test]
fn every_function_says_what_null_does_which_errors_it_sets_and_whether_it_is_thread_safe() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/kdrt.h");
    let header = std::fs::read_to_string(path).expect("include/kdrt.h is readable");
    let functions = documented_functions(&header);
    assert!(functions.len() > 100, "the header declares every function ({} found)", functions.len());
    let mut missing = Vec::new();
    for (name, doc) in &functions {
        match sentence(doc, "NULL:") {
            Some(text) if !text.is_empty() => {}
            _ => missing.push(format!("{name}: no `NULL:` sentence")),
        }
        match sentence(doc, "Errors:") {
            Some(text) if text.starts_with("none") || text.contains("KDRT_ERROR_") => {}
            _ => missing.push(format!("{name}: no `Errors:` sentence naming the KDRT_ERROR_* codes (or none)")),
        }
        match sentence(doc, "Thread safety:") {
            Some(text) if text.contains("thread-safe") => {}
            _ => missing.push(format!("{name}: no `Thread safety:` sentence saying thread-safe or not thread-safe")),
        }
    }
    assert!(missing.is_empty(), "{} doc comments lack a sentence:\n{}", missing.len(), missing.join("\n"));
}
