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

pub use crate::scratch::Scratch;

/// A fresh (not yet created) directory under the system's temporary directory, unique to the
/// caller and removed when the guard is dropped, pass or fail: hold it for the whole test.
pub fn scratch(name: &str) -> Scratch {
    Scratch::new(name)
}

/// A file in a scratch directory of its own, which goes with it: the guard derefs to the file's
/// path, and dropping it removes the directory.
#[derive(Debug)]
pub struct ScratchFile {
    file: PathBuf,
    _dir: Scratch,
}

impl ScratchFile {
    /// `dir/name`, which keeps `dir` for as long as it lives.
    pub fn new(dir: Scratch, name: &str) -> Self {
        Self {
            file: dir.join(name),
            _dir: dir,
        }
    }
}

impl std::ops::Deref for ScratchFile {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.file
    }
}

impl AsRef<Path> for ScratchFile {
    fn as_ref(&self) -> &Path {
        &self.file
    }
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

#[test]
fn a_scratch_directory_is_unique_and_removed_when_its_test_panics() {
    let (a, b) = (scratch("same"), scratch("same"));
    assert_ne!(
        *a, *b,
        "two tests naming the same scratch get two directories"
    );
    let mut made = None;
    let unwound = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let dir = scratch("panics");
        std::fs::create_dir_all(dir.join("run/figures")).unwrap();
        std::fs::write(dir.join("run/figures/h.png"), b"x").unwrap();
        made = Some(dir.to_path_buf());
        panic!("a failing test");
    }));
    assert!(unwound.is_err());
    let made = made.unwrap();
    assert!(!made.exists(), "{} is left", made.display());
}
