//! Architecture invariant: `gvcover-vehicle` depends on no other gvcover crate.
//!
//! The manifest is parsed, not searched as text: `cargo package` rewrites it (workspace
//! inheritance resolved, `[dependencies.name]` tables), and this test must pass from the packaged
//! crate as well as in the workspace.

use toml::{Table, Value};

fn manifest() -> Table {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .expect("the crate's Cargo.toml is readable");
    text.parse().expect("the crate's Cargo.toml is valid TOML")
}

/// Every dependency table of a manifest: `[dependencies]`, `[dev-dependencies]`,
/// `[build-dependencies]` and their `[target.'cfg'.*]` forms, as (table name, crate names).
/// A renamed dependency (`alias = { package = "real" }`) is listed by its real name.
fn dependency_tables(manifest: &Table) -> Vec<(String, Vec<String>)> {
    let mut scopes: Vec<(String, &Table)> = vec![(String::new(), manifest)];
    if let Some(Value::Table(targets)) = manifest.get("target") {
        for (cfg, t) in targets {
            if let Value::Table(t) = t {
                scopes.push((format!("target.{cfg}."), t));
            }
        }
    }
    let mut out = Vec::new();
    for (prefix, scope) in scopes {
        for kind in [
            "dependencies",
            "dev-dependencies",
            "dev_dependencies",
            "build-dependencies",
            "build_dependencies",
        ] {
            let Some(Value::Table(deps)) = scope.get(kind) else {
                continue;
            };
            let mut names: Vec<String> = deps
                .iter()
                .map(|(name, spec)| match spec.get("package") {
                    Some(Value::String(real)) => real.clone(),
                    _ => name.clone(),
                })
                .collect();
            names.sort();
            out.push((format!("{prefix}{kind}"), names));
        }
    }
    out
}

#[test]
fn depends_on_no_other_gvcover_crate() {
    let tables = dependency_tables(&manifest());
    assert!(
        tables.iter().any(|(kind, _)| kind == "dependencies"),
        "no [dependencies] table found in {tables:?}"
    );
    for (kind, names) in &tables {
        let ours: Vec<&String> = names.iter().filter(|n| n.starts_with("gvcover-")).collect();
        assert!(
            ours.is_empty(),
            "gvcover-vehicle must stand alone, found {ours:?} in [{kind}]"
        );
    }
    // Only the two declared dependencies outside dev-dependencies.
    let normal: Vec<&Vec<String>> = tables
        .iter()
        .filter(|(kind, _)| !kind.contains("dev"))
        .map(|(_, names)| names)
        .collect();
    assert_eq!(
        normal,
        [&vec!["nalgebra".to_string(), "thiserror".to_string()]]
    );
}

#[test]
fn dependency_tables_read_renamed_and_target_specific_entries() {
    // The parser above is what the invariant rests on: check it finds what a text search would
    // miss in a rewritten manifest.
    let m: Table = r#"
        [dependencies.nalgebra]
        version = "0.35"
        [target.'cfg(unix)'.dependencies]
        geo = { package = "gvcover-geometry", version = "0.1" }
    "#
    .parse()
    .expect("valid TOML");
    let tables = dependency_tables(&m);
    assert_eq!(
        tables,
        [
            ("dependencies".to_string(), vec!["nalgebra".to_string()]),
            (
                "target.cfg(unix).dependencies".to_string(),
                vec!["gvcover-geometry".to_string()]
            ),
        ]
    );
}
