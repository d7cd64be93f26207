//! Why a sweep could not be read, planned, run or merged.

use std::path::PathBuf;

use thiserror::Error;

use crate::ScenarioError;

/// Why a sweep failed before or around its runs (a run that fails is recorded in its row, not
/// raised). Every variant but [`SweepError::Io`] is invalid input (exit code 2 for the command).
#[derive(Debug, Error)]
pub enum SweepError {
    /// The sweep file could not be read. Remedy: check the path.
    #[error("{}: cannot read the sweep file: {source}", file.display())]
    Read {
        /// The sweep file, as given.
        file: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The sweep file is not valid: every problem found, one per line. Remedy: fix each field
    /// named (`docs/studies.md` describes the format).
    #[error("{}", lines(file, problems))]
    Invalid {
        /// The sweep file.
        file: PathBuf,
        /// Each problem, `FIELD: MESSAGE` (with the line and column when known).
        problems: Vec<String>,
    },
    /// The base scenario could not be read or is not valid. Remedy: fix the base file or the
    /// `base` path (relative to the sweep file).
    #[error("{}: base = {}: the base scenario is not usable", file.display(), base.display())]
    Base {
        /// The sweep file.
        file: PathBuf,
        /// The base scenario, as resolved.
        base: PathBuf,
        /// What is wrong with it.
        #[source]
        source: ScenarioError,
    },
    /// Some generated runs are not valid scenarios (or an axis path does not exist in the format):
    /// each line names the axis, the run and the problem. Remedy: change the axis values.
    #[error("{}", lines(file, problems))]
    Runs {
        /// The sweep file.
        file: PathBuf,
        /// One line per problem (at most a few per axis), `axis K (FIELD), run R of N (...): ...`.
        problems: Vec<String>,
    },
    /// `--shard K/N` is malformed or out of range. Remedy: `0 <= K < N`, `N >= 1`.
    #[error("--shard {given}: {why}")]
    Shard {
        /// The value given.
        given: String,
        /// What is wrong.
        why: String,
    },
    /// The output directory holds the results of another sweep, or of another shard. Remedy:
    /// choose another directory.
    #[error("{}: {why}", dir.display())]
    OtherSweep {
        /// The output directory.
        dir: PathBuf,
        /// What differs.
        why: String,
    },
    /// An output directory's files could not be read or written. Remedy: check the path,
    /// permissions and space.
    #[error("{}: {why}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done.
        why: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

impl SweepError {
    /// Whether the error is the user's input (exit code 2) rather than the machine's.
    pub fn is_input(&self) -> bool {
        !matches!(self, SweepError::Io { .. })
    }
}

/// An error and every cause below it, `a: b: c`: how the command prints errors.
pub fn chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

fn lines(file: &std::path::Path, problems: &[String]) -> String {
    let shown: Vec<String> = problems
        .iter()
        .map(|p| format!("{}: {p}", file.display()))
        .collect();
    shown.join("\n")
}
