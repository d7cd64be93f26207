//! Scratch directories for the runner's tests: unique to the test, removed when it ends.
//!
//! Shared by the integration tests (`tests/lib.rs` through `common.rs`, `tests/memory.rs`) and
//! the library's unit tests (`src/lib.rs` includes this file under `cfg(test)`).

use std::ffi::OsStr;
use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A path under the system's temporary directory that no other scratch directory names (not
/// yet created), removed with everything in it when the guard is dropped: at the end of the test
/// that holds it, whether the test passes or panics (the unwinding drops it).
///
/// The name is `gvcover-test-NAME-PID-K`: the process id keeps parallel test processes apart,
/// and `K`, counted in the process, keeps apart the tests that run in parallel threads of one
/// process, even where they pass the same `NAME`.
///
/// Written here rather than taken from `tempfile`: its `TempDir` creates the directory, and
/// many of these tests need a path that does not exist yet (`gvcover run --out DIR` creates it,
/// a refusal leaves nothing).
#[derive(Debug)]
pub struct Scratch(PathBuf);

impl Scratch {
    /// A fresh scratch path; `name` says which test it belongs to.
    pub fn new(name: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let k = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("gvcover-test-{name}-{}-{k}", std::process::id()));
        // Left by a killed process that had the same id, if any.
        let _ = std::fs::remove_dir_all(&dir);
        Self(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        // Nothing to do if the test never created it; no panic in a drop during unwinding.
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

impl Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<OsStr> for Scratch {
    fn as_ref(&self) -> &OsStr {
        self.0.as_os_str()
    }
}
