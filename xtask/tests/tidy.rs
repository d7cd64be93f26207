//! Tidy checks on the repository's text, as rust-analyzer's `xtask/tests/tidy.rs` does: every
//! reference to a file of the repository resolves, every `#anchor` into a markdown file names one
//! of its headings, and no file cites the reading notes that are not in the repository.
//!
//! What counts as a reference, in every `.rs`, `.md` and `.toml` file and in `.ci/run`:
//!
//! - a link to the repository's own files on GitHub,
//!   `https://github.com/gvcover/gvcover/blob/main/<path>#<anchor>` (what doc comments use, since
//!   rustdoc and crates.io render them away from the repository);
//! - a relative markdown link `[text](<path>#<anchor>)` in a `.md` file, resolved from that file;
//! - a path written from the repository root (`docs/…`, `scenarios/…`, `crates/…`, `benches/…`,
//!   `xtask/…`, `fuzz/…`, `.ci/…`, `ARCHITECTURE.md`), with an optional `#anchor`, and a crate's
//!   file named from `crates/` (`partition/src/grid.rs`).
//!
//! Anchors are GitHub's: the heading lower-cased, its letters, digits, `-` and `_` kept, spaces
//! turned into `-`, everything else dropped, `-1`, `-2`… on repeats.

#![allow(clippy::unwrap_used)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The repository's address, as the workspace `repository` field gives it.
const REPOSITORY: &str = "https://github.com/gvcover/gvcover";

/// Paths written from the repository root start with one of these.
const ROOT_PREFIXES: [&str; 8] = [
    "docs/",
    "scenarios/",
    "crates/",
    "benches/",
    "xtask/",
    "fuzz/",
    ".ci/",
    "ARCHITECTURE.md",
];

/// Directories the tools write when they run (`fuzz/.gitignore`): references into them name
/// files that are not committed.
const GENERATED: [&str; 3] = ["fuzz/artifacts", "fuzz/corpus", "fuzz/coverage"];

/// This file: its fixtures are broken references on purpose.
const THIS_FILE: &str = "xtask/tests/tidy.rs";

/// A crate's directory under `crates/`, when a path names it without `crates/`.
const CRATES: [&str; 7] = [
    "geometry",
    "sensing",
    "partition",
    "control",
    "plot",
    "vehicle",
    "runner",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Every text file of the repository that may hold a reference, sorted: build output, version
/// control, fuzzing corpora and symbolic links (the packaged copies of the licences and the
/// scenarios) are left out.
fn text_files(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let meta = std::fs::symlink_metadata(&path).unwrap();
            if meta.file_type().is_symlink() {
                continue;
            }
            if meta.is_dir() {
                let hidden = name.starts_with('.') && name != ".ci" && name != ".cargo";
                let skipped = ["target", "corpus", "artifacts", "node_modules"];
                if !hidden && !skipped.contains(&name.as_str()) {
                    walk(&path, out);
                }
            } else if name.ends_with(".rs")
                || name.ends_with(".md")
                || name.ends_with(".toml")
                || path.ends_with(".ci/run")
            {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(root, &mut out);
    out
}

/// GitHub's anchor for a heading's text.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '-' | '_' => Some(c),
            c if c.is_alphanumeric() => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a markdown text's headings (outside fenced code blocks), repeats numbered as
/// GitHub numbers them.
fn anchors(markdown: &str) -> Vec<String> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = Vec::new();
    let mut fenced = false;
    for line in markdown.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("```") || trimmed.starts_with("~~~") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let hashes = line.chars().take_while(|&c| c == '#').count();
        if !(1..=6).contains(&hashes) || !line[hashes..].starts_with(' ') {
            continue;
        }
        let base = slug(line[hashes..].trim().trim_end_matches('#'));
        let n = seen.entry(base.clone()).or_insert(0);
        out.push(if *n == 0 {
            base.clone()
        } else {
            format!("{base}-{n}")
        });
        *n += 1;
    }
    out
}

/// One reference found in a file: the line, the path as written and where it points to.
#[derive(Debug, Clone, PartialEq)]
struct Reference {
    line: usize,
    written: String,
    target: PathBuf,
    anchor: Option<String>,
    /// Written as a glob (`benches/examples/profile_*`): some file starts with the target.
    glob: bool,
}

fn is_path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '/' | '-')
}

/// Splits `text` at its start into a path and an optional `#anchor`; sentence punctuation after
/// the path is not part of it.
fn path_and_anchor(text: &str) -> (String, Option<String>) {
    let end = text.find(|c: char| !is_path_char(c)).unwrap_or(text.len());
    let path = text[..end].trim_end_matches(['.', ',']).to_string();
    let rest = &text[path.len()..];
    let anchor = rest.strip_prefix('#').map(|a| {
        let end = a
            .find(|c: char| !(c.is_alphanumeric() || c == '-' || c == '_'))
            .unwrap_or(a.len());
        a[..end].to_string()
    });
    (path, anchor)
}

/// The references in one file's text; `rel` is the file's path from the root.
fn references(rel: &Path, text: &str) -> Vec<Reference> {
    let mut out = Vec::new();
    let dir = rel.parent().unwrap_or(Path::new(""));
    let markdown = rel.extension().is_some_and(|e| e == "md");
    let blob = [
        format!("{REPOSITORY}/blob/main/"),
        format!("{REPOSITORY}/tree/main/"),
    ];
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        // Links to the repository on GitHub.
        for prefix in &blob {
            for (at, _) in line.match_indices(prefix.as_str()) {
                let (path, anchor) = path_and_anchor(&line[at + prefix.len()..]);
                out.push(Reference {
                    line: line_no,
                    written: line[at..at + prefix.len() + path.len()].to_string(),
                    target: PathBuf::from(&path),
                    anchor,
                    glob: false,
                });
            }
        }
        // Relative markdown links.
        if markdown {
            for (at, _) in line.match_indices("](") {
                let inner = &line[at + 2..];
                let Some(end) = inner.find(')') else { continue };
                let link = inner[..end].split_whitespace().next().unwrap_or("");
                if link.contains("://") || link.starts_with("mailto:") {
                    continue;
                }
                let (path, anchor) = match link.split_once('#') {
                    Some((p, a)) => (p, Some(a.to_string())),
                    None => (link, None),
                };
                let target = if path.is_empty() {
                    rel.to_path_buf()
                } else {
                    dir.join(path)
                };
                out.push(Reference {
                    line: line_no,
                    written: link.to_string(),
                    target,
                    anchor,
                    glob: false,
                });
            }
        }
        // Paths written from the root, or from `crates/`.
        let bytes: Vec<(usize, char)> = line.char_indices().collect();
        for (k, &(at, _)) in bytes.iter().enumerate() {
            if k > 0 && (is_path_char(bytes[k - 1].1) || bytes[k - 1].1 == ':') {
                continue;
            }
            let rest = &line[at..];
            let from_root = ROOT_PREFIXES.iter().any(|p| rest.starts_with(p));
            let in_crate = CRATES.iter().any(|c| {
                rest.strip_prefix(c).is_some_and(|r| {
                    ["/src/", "/tests/", "/examples/", "/benches/"]
                        .iter()
                        .any(|d| r.starts_with(d))
                })
            });
            if !from_root && !in_crate {
                continue;
            }
            let (path, anchor) = path_and_anchor(rest);
            let target = if in_crate {
                Path::new("crates").join(&path)
            } else {
                PathBuf::from(&path)
            };
            out.push(Reference {
                line: line_no,
                written: rest[..path.len()].to_string(),
                target,
                anchor,
                glob: rest[path.len()..].starts_with('*'),
            });
        }
    }
    out
}

/// Resolves `..` and `.` without touching the file system (a reference may point at a file
/// that does not exist).
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// The problems with `references` of the file `rel` under `root`, one line each.
fn broken(root: &Path, rel: &Path, references: &[Reference]) -> Vec<String> {
    let mut problems = Vec::new();
    let mut anchors_of: BTreeMap<PathBuf, Vec<String>> = BTreeMap::new();
    for r in references {
        let target = normalise(&r.target);
        let full = root.join(&target);
        if GENERATED.iter().any(|g| target.starts_with(g)) {
            continue;
        }
        let exists = if r.glob {
            let (dir, stem) = (full.parent().unwrap(), full.file_name());
            let stem = stem.map(|s| s.to_string_lossy().into_owned());
            std::fs::read_dir(dir).is_ok_and(|mut entries| {
                entries.any(|e| {
                    let name = e.unwrap().file_name().to_string_lossy().into_owned();
                    stem.as_ref().is_none_or(|s| name.starts_with(s.as_str()))
                })
            })
        } else {
            full.exists()
        };
        if !exists {
            problems.push(format!(
                "{}:{}: `{}`: no file or directory {}",
                rel.display(),
                r.line,
                r.written,
                target.display()
            ));
            continue;
        }
        let Some(anchor) = &r.anchor else { continue };
        if target.extension().is_none_or(|e| e != "md") {
            continue;
        }
        let known = anchors_of
            .entry(target.clone())
            .or_insert_with(|| anchors(&std::fs::read_to_string(&full).unwrap()));
        if !known.contains(anchor) {
            problems.push(format!(
                "{}:{}: `{}#{anchor}`: {} has no heading with that anchor (it has: {})",
                rel.display(),
                r.line,
                r.written,
                target.display(),
                known.join(", ")
            ));
        }
    }
    problems
}

#[test]
fn every_reference_to_a_repository_file_resolves() {
    let root = root();
    let files = text_files(&root);
    assert!(
        files.len() > 50,
        "only {} text files found under {}",
        files.len(),
        root.display()
    );
    let mut problems = Vec::new();
    let mut count = 0;
    for file in &files {
        let rel = file.strip_prefix(&root).unwrap();
        if rel == Path::new(THIS_FILE) {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap();
        let refs = references(rel, &text);
        count += refs.len();
        problems.extend(broken(&root, rel, &refs));
    }
    assert!(
        count > 100,
        "only {count} references found: is the scan broken?"
    );
    assert!(
        problems.is_empty(),
        "{} broken references:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// `FILE:LINE: TEXT` (relative to `root`) of every line of `files` that contains `needle`.
fn lines_containing(
    root: &Path,
    files: impl IntoIterator<Item = PathBuf>,
    needle: &str,
) -> Vec<String> {
    let mut found = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for (i, line) in text.lines().enumerate() {
            if line.contains(needle) {
                let rel = file.strip_prefix(root).unwrap();
                found.push(format!("{}:{}: {}", rel.display(), i + 1, line.trim()));
            }
        }
    }
    found
}

#[test]
fn no_file_cites_the_reading_notes_outside_the_repository() {
    // The name is assembled so that this file does not mention it.
    let needle = ["NOTES", ".md"].concat();
    let root = root();
    let found = lines_containing(&root, text_files(&root), &needle);
    assert!(
        found.is_empty(),
        "{needle} is not in the repository; cite the section of docs/model.md instead:\n{}",
        found.join("\n")
    );
}

#[test]
fn no_crate_reads_files_outside_itself() {
    // A published crate's tests run from its package, where `../../scenarios` does not exist:
    // shipped files are reached through the crate (`crates/runner/tests/data/scenarios`).
    // `"../..` catches `join("../..")` as well as `"../../scenarios`.
    let needle = ["\"", "../", ".."].concat();
    let root = root();
    let rust = text_files(&root.join("crates"))
        .into_iter()
        .filter(|f| f.extension().is_some_and(|e| e == "rs"));
    let found = lines_containing(&root, rust, &needle);
    assert!(
        found.is_empty(),
        "paths outside the crate, missing from its package:\n{}",
        found.join("\n")
    );
}

#[test]
fn slugs_are_githubs() {
    assert_eq!(
        slug("1. PTZ footprint (Eqs. 2-6)"),
        "1-ptz-footprint-eqs-2-6"
    );
    assert_eq!(
        slug("5. Quality partition, ties, neutral zone, `H` (Eqs. 21-24, 27, 29)"),
        "5-quality-partition-ties-neutral-zone-h-eqs-21-24-27-29"
    );
    assert_eq!(
        slug("8. Control (Eqs. 30-37, NOTES §6-7)"),
        "8-control-eqs-30-37-notes-6-7"
    );
    assert_eq!(slug("`gvcover eval --json`"), "gvcover-eval---json");
    let md = "# A\n## Same\n```\n## not a heading\n```\n## Same\n";
    assert_eq!(anchors(md), ["a", "same", "same-1"]);
}

#[test]
fn the_scan_finds_and_rejects_broken_references() {
    // A scratch repository: one document with one heading, one source file citing it.
    let root = std::env::temp_dir().join(format!("gvcover-tidy-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("docs")).unwrap();
    std::fs::write(
        root.join("docs/model.md"),
        "# Model\n## 2. Guaranteed footprint\n",
    )
    .unwrap();
    let source = format!(
        "//! See [the model]({REPOSITORY}/blob/main/docs/model.md#2-guaranteed-footprint).\n\
         //! And [gone]({REPOSITORY}/blob/main/docs/model.md#3-gone), docs/{missing}.md,\n\
         //! `docs/model.md#2-guaranteed-footprint`, partition/src/grid.rs, ../../docs/x.md.\n",
        // Not written out, or the scan of this very file would find it.
        missing = "missing",
    );
    let refs = references(Path::new("crates/x/src/lib.rs"), &source);
    let written: Vec<&str> = refs.iter().map(|r| r.written.as_str()).collect();
    assert_eq!(
        written,
        [
            "https://github.com/gvcover/gvcover/blob/main/docs/model.md",
            "https://github.com/gvcover/gvcover/blob/main/docs/model.md",
            "docs/missing.md",
            "docs/model.md",
            "partition/src/grid.rs",
        ]
    );
    let problems = broken(&root, Path::new("crates/x/src/lib.rs"), &refs);
    assert_eq!(problems.len(), 3, "{problems:#?}");
    assert!(problems[0].contains("#3-gone"), "{}", problems[0]);
    assert!(problems[1].contains("docs/missing.md"), "{}", problems[1]);
    assert!(
        problems[2].contains("crates/partition/src/grid.rs"),
        "{}",
        problems[2]
    );

    // Relative markdown links resolve from the document's directory; `#x` alone is the document.
    let md = "[up](../README.md) [self](#model) [bad](#nope) [web](https://example.com/a.md)\n";
    let refs = references(Path::new("docs/model.md"), md);
    assert_eq!(refs.len(), 3);
    std::fs::write(root.join("README.md"), "# R\n").unwrap();
    let problems = broken(&root, Path::new("docs/model.md"), &refs);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    assert!(problems[0].contains("#nope"), "{}", problems[0]);
    std::fs::remove_dir_all(&root).unwrap();
}

/// The Rust blocks of the README's "Using the crates" section, each a list of its trimmed,
/// non-empty lines.
fn readme_rust_blocks(readme: &str) -> Vec<Vec<String>> {
    let section = readme
        .split("\n## ")
        .find(|s| s.starts_with("Using the crates"))
        .unwrap_or("");
    let mut blocks = Vec::new();
    let mut current: Option<Vec<String>> = None;
    for line in section.lines() {
        let t = line.trim();
        match &mut current {
            None if t == "```rust" => current = Some(Vec::new()),
            Some(_) if t == "```" => blocks.extend(current.take()),
            Some(block) if !t.is_empty() => block.push(t.to_string()),
            _ => {}
        }
    }
    blocks
}

/// Whether `block` appears in `text` line for line (trimmed, blank lines ignored).
fn appears_in(block: &[String], text: &str) -> bool {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    block.is_empty()
        || lines
            .windows(block.len())
            .any(|w| w.iter().zip(block).all(|(a, b)| *a == b.as_str()))
}

/// The README's code is tested code: every Rust block of "Using the crates" appears verbatim in
/// `crates/control/tests/readme.rs`, which runs each one and checks its numbers.
#[test]
fn readme_snippets_are_the_tested_ones() {
    let root = root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let tests = std::fs::read_to_string(root.join("crates/control/tests/readme.rs")).unwrap();
    let blocks = readme_rust_blocks(&readme);
    assert!(blocks.len() >= 2, "found {} Rust blocks", blocks.len());
    for block in &blocks {
        assert!(
            appears_in(block, &tests),
            "README snippet starting {:?} is not in crates/control/tests/readme.rs",
            block.first()
        );
    }
    // The check can fail: a changed line is not found.
    let mut changed = blocks[0].clone();
    changed[1].push_str(" // changed");
    assert!(!appears_in(&changed, &tests));
}
