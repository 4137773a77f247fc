//! A figure lives in one place: the README and `docs/` repeat only what a record holds.
//!
//! - The README's speed table is a verbatim copy of the summary table of `docs/performance.md`
//!   (the first table under its `### Summary` heading), and every cell of that summary is the
//!   kdrt/Embree cell of the trace or build bench's table it summarises.
//! - `docs/api-coverage.md` states how many functions kdrt exports ("kdrt exports **N**
//!   functions"), and that number is the count of functions `include/kdrt.h` declares (cbindgen
//!   writes one declaration an export; `tests/header.rs` keeps the header equal to `src/capi`).

use std::path::Path;

fn read(relative: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The lines of the section that starts at the line `heading` and ends at the next heading of
/// the same or a higher level. Panics unless exactly one line is `heading`.
fn section<'a>(text: &'a str, heading: &str) -> Vec<&'a str> {
    let lines: Vec<&str> = text.lines().collect();
    let starts: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].trim_end() == heading).collect();
    assert_eq!(starts.len(), 1, "expected one line `{heading}`, found {}", starts.len());
    let level = heading.chars().take_while(|&c| c == '#').count();
    assert!(level > 0, "`{heading}` is not a heading");
    let rest = &lines[starts[0] + 1..];
    let end = rest
        .iter()
        .position(|line| {
            let hashes = line.chars().take_while(|&c| c == '#').count();
            hashes > 0 && hashes <= level && line[hashes..].starts_with(' ')
        })
        .unwrap_or(rest.len());
    rest[..end].to_vec()
}

/// The markdown tables of a section, in order, each as its rows of cells (header first, the
/// `|---|` row left out).
fn tables(lines: &[&str]) -> Vec<Vec<Vec<String>>> {
    let mut tables = Vec::new();
    let mut current: Vec<Vec<String>> = Vec::new();
    for line in lines {
        let line = line.trim();
        if line.starts_with('|') {
            let cells: Vec<String> = line.trim_matches('|').split('|').map(|c| c.trim().to_string()).collect();
            if !cells.iter().all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':'))) {
                current.push(cells);
            }
        } else if !current.is_empty() {
            tables.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        tables.push(current);
    }
    tables
}

fn raw_table<'a>(lines: &[&'a str]) -> Vec<&'a str> {
    lines.iter().map(|l| l.trim()).skip_while(|l| !l.starts_with('|')).take_while(|l| l.starts_with('|')).collect()
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column `{name}` in {header:?}"))
}

/// The kdrt/Embree cell of the row of `table` whose columns `keys` hold the given values.
fn ratio(table: &[Vec<String>], keys: &[(&str, &str)]) -> Option<String> {
    let header = &table[0];
    let ratio = column(header, "kdrt/Embree");
    let keys: Vec<(usize, &str)> = keys.iter().map(|&(name, value)| (column(header, name), value)).collect();
    let rows: Vec<&Vec<String>> =
        table[1..].iter().filter(|row| keys.iter().all(|&(i, value)| row[i] == value)).collect();
    assert!(rows.len() <= 1, "more than one row for {keys:?}");
    rows.first().map(|row| row[ratio].clone())
}

const SUMMARY: &str = "### Summary";

#[test]
fn readme_speed_table_is_the_performance_summary() {
    let readme = read("README.md");
    let performance = read("docs/performance.md");
    let copy = raw_table(&section(&readme, "## Speed"));
    let summary = raw_table(&section(&performance, SUMMARY));
    assert!(summary.len() > 2, "docs/performance.md's `{SUMMARY}` has no table");
    assert_eq!(
        copy, summary,
        "the README's speed table (under `## Speed`) differs from docs/performance.md's `{SUMMARY}` table: copy that table into the README"
    );
}

/// Each cell of the summary is the kdrt/Embree cell of the bench table it summarises: the
/// single-ray and packet tables under `### Tracing`, the build table under `### Builds`.
#[test]
fn performance_summary_cells_are_the_bench_tables() {
    let performance = read("docs/performance.md");
    let summary = &tables(&section(&performance, SUMMARY))[0];
    let tracing = tables(&section(&performance, "### Tracing"));
    assert!(tracing.len() >= 2, "`### Tracing` holds a single-ray table and a packet table");
    let (rays, packets) = (&tracing[0], &tracing[1]);
    let builds = &tables(&section(&performance, "### Builds"))[0];
    let header = &summary[0];
    assert_eq!(header[0], "scene");
    let mut checked = 0;
    for row in &summary[1..] {
        let scene = row[0].as_str();
        for (name, cell) in header.iter().zip(row).skip(1) {
            let (expected, what): (Vec<Option<String>>, String) = if let Some(quality) = name.strip_suffix(" commit") {
                (
                    vec![ratio(builds, &[("scene", scene), ("quality", quality)])],
                    format!("the build table's {scene} {quality} row"),
                )
            } else if let Some(shapes) = name.strip_prefix("packets of ") {
                let (size, shapes) = shapes.split_once(": ").expect("`packets of N: AxB / CxD`");
                let expected = shapes
                    .split(" / ")
                    .map(|shape| ratio(packets, &[("scene", scene), ("packet", size), ("shape", shape)]))
                    .collect();
                (expected, format!("the packet table's {scene} rows of {size}, {shapes}"))
            } else {
                (
                    vec![ratio(rays, &[("scene", scene), ("kind", name.as_str())])],
                    format!("the ray table's {scene} {name} row"),
                )
            };
            let expected: Vec<String> = expected.into_iter().map(|e| e.unwrap_or_else(|| "–".to_string())).collect();
            assert_eq!(
                cell,
                &expected.join(" / "),
                "docs/performance.md's summary, {scene} `{name}`: {what} says otherwise"
            );
            checked += 1;
        }
    }
    assert!(checked >= 16, "the summary has too few cells to check ({checked})");
}

/// The functions `include/kdrt.h` declares: a line at the start of a line that names a
/// `kdrt...(` function and ends with `);`, not an inline definition or a typedef.
fn header_functions() -> Vec<String> {
    let header = read("include/kdrt.h");
    let mut names: Vec<String> = header
        .lines()
        .filter(|line| {
            line.starts_with(|c: char| c.is_ascii_alphabetic())
                && !line.starts_with("typedef")
                && !line.starts_with("inline")
                && !line.starts_with("static")
        })
        .filter_map(|line| {
            let start = line.find("kdrt")?;
            let name: String = line[start..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            line[start + name.len()..].starts_with('(').then_some(name)
        })
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The number after `phrase` in `text`, as in "kdrt exports **109** functions".
fn number_after(text: &str, phrase: &str) -> usize {
    let at = text.find(phrase).unwrap_or_else(|| panic!("no `{phrase}` in the text"));
    let digits: String =
        text[at + phrase.len()..].trim_start_matches('*').chars().take_while(char::is_ascii_digit).collect();
    digits.parse().unwrap_or_else(|_| panic!("no number after `{phrase}`"))
}

#[test]
fn api_coverage_counts_the_exported_functions() {
    let coverage = read("docs/api-coverage.md").split_whitespace().collect::<Vec<_>>().join(" ");
    let at = coverage.find("kdrt exports ").expect("docs/api-coverage.md says `kdrt exports **N** functions: ...`");
    let sentence = &coverage[at..at + coverage[at..].find(" extensions").unwrap_or(coverage.len() - at)];
    let stated = number_after(sentence, "kdrt exports ");
    let twins = number_after(sentence, "a twin of each of the ");
    let initialisers = number_after(sentence, "each of Embree's ");
    let extensions = number_after(sentence, "and kdrt's ");
    let exported = header_functions();
    // Embree's exported symbols, its inline context initialisers (exported by kdrt), and kdrt's
    // own functions.
    assert_eq!(
        stated,
        twins + initialisers + extensions,
        "docs/api-coverage.md: {stated} functions should be {twins} twins, {initialisers} initialisers and {extensions} extensions"
    );
    assert_eq!(
        exported.len(),
        stated,
        "include/kdrt.h declares {} functions, docs/api-coverage.md says kdrt exports {stated}: {exported:?}",
        exported.len()
    );
}
