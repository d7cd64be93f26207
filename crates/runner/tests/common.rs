//! Shared fixtures of the runner's tests.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use gvcover_runner::{RunOptions, RunSummary, Scenario, run};

/// The shipped scenario files (`scenarios/` at the repository root), as the tests see them:
/// `tests/data/scenarios` is a symbolic link to that directory, which `cargo package` follows, so
/// the packaged crate carries a copy and these tests run from it as well.
pub fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenarios")
}

/// A fresh, empty (not yet created) directory under the system's temporary directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gvcover-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `scenario` to its end into `dir` (which must not hold results), without progress.
pub fn run_to(scenario: &Scenario, dir: &Path) -> RunSummary {
    let stop = AtomicBool::new(false);
    run(
        scenario,
        &RunOptions {
            out_dir: dir.to_path_buf(),
            force: false,
        },
        &stop,
        &mut |_, _| (),
    )
    .unwrap()
}

/// The scenario files shipped in `scenarios/`, sorted.
pub fn shipped_scenarios() -> Vec<PathBuf> {
    toml_files(&scenarios())
}

/// The scenario files shipped in the subdirectory `sub` of the scenarios directory, sorted.
pub fn shipped_scenarios_in(sub: &str) -> Vec<PathBuf> {
    toml_files(&scenarios().join(sub))
}

/// The `.toml` files of `dir`, sorted.
fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// Runs the `gvcover` command with `args` and returns its output.
pub fn gvcover(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs the `gvcover` command with `args`, which must succeed (exit 0; else its stderr is the
/// message).
pub fn gvcover_ok(args: &[&str]) -> std::process::Output {
    let o = gvcover(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "gvcover {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// `gvcover export INPUT --format FORMAT --out OUT EXTRA…`.
pub fn export(input: &Path, format: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "export",
        input.to_str().unwrap(),
        "--format",
        format,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    gvcover(&args)
}

/// [`export`], which must succeed.
pub fn export_ok(input: &Path, format: &str, out: &Path, extra: &[&str]) {
    let o = export(input, format, out, extra);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
