//! The runner's errors as Python exceptions.
//!
//! - an invalid scenario: `gvcover.ScenarioError` (a `ValueError`) with the command's message and
//!   `.problems`;
//! - a file that cannot be read or written: the `OSError` subclass of its cause
//!   (`FileNotFoundError`, `PermissionError`, `IsADirectoryError`, `FileExistsError` for an output
//!   directory that holds results);
//! - a refused state or velocity: `ValueError` naming the argument, the agent and the component;
//! - anything else is a bug of gvcover and a `RuntimeError` with the whole chain of causes.

use std::path::Path;

use gvcover_runner::{RunError, ScenarioError as RunnerScenarioError};
use pyo3::create_exception;
use pyo3::exceptions::{
    PyFileExistsError, PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError,
    PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(
    gvcover,
    ScenarioError,
    PyValueError,
    "An invalid scenario. The message is the text `gvcover` prints; `.problems` is a list of \
     dicts {\"line\", \"column\", \"field\", \"value\", \"message\"}, one per problem (line and \
     column from 1, or None where unknown)."
);

/// The error and every cause below it, `a: b: c`, as the command prints it.
pub(crate) fn chain(error: &dyn std::error::Error) -> String {
    gvcover_runner::problem::error_chain(error)
}

/// A bug of gvcover (a valid input the Rust code failed on).
pub(crate) fn internal(error: &dyn std::error::Error) -> PyErr {
    PyRuntimeError::new_err(format!(
        "gvcover failed (a bug; please report it with the scenario): {}",
        chain(error)
    ))
}

/// An I/O error on `path` as the matching `OSError` subclass, with `errno`, `strerror` and
/// `filename` set.
pub(crate) fn io_error(path: &Path, error: &std::io::Error, what: &str) -> PyErr {
    let errno = error.raw_os_error().unwrap_or(0);
    let message = format!("{what}: {error}");
    let filename = path.display().to_string();
    let args = (errno, message, filename);
    match error.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(args),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(args),
        std::io::ErrorKind::IsADirectory => PyIsADirectoryError::new_err(args),
        std::io::ErrorKind::AlreadyExists => PyFileExistsError::new_err(args),
        _ => PyOSError::new_err(args),
    }
}

/// A scenario error of the runner as a Python exception.
pub(crate) fn scenario_error(py: Python<'_>, error: &RunnerScenarioError) -> PyErr {
    match error {
        RunnerScenarioError::Read { file, source }
            if source.kind() != std::io::ErrorKind::InvalidData =>
        {
            io_error(file, source, "cannot read the scenario file")
        }
        _ => {
            let err = ScenarioError::new_err(error.to_string());
            if let Err(e) = set_problems(py, &err, error) {
                return e;
            }
            err
        }
    }
}

fn set_problems(py: Python<'_>, err: &PyErr, error: &RunnerScenarioError) -> PyResult<()> {
    let problems = PyList::empty(py);
    for p in error.problems() {
        let d = PyDict::new(py);
        d.set_item("line", p.line)?;
        d.set_item("column", p.column)?;
        d.set_item("field", &p.path)?;
        d.set_item("value", &p.value)?;
        d.set_item("message", &p.message)?;
        problems.append(d)?;
    }
    err.value(py).setattr("problems", problems)
}

/// A run error as a Python exception; `argument` names what a refused state came from.
pub(crate) fn run_error(error: &RunError, argument: &str) -> PyErr {
    match error {
        RunError::NoControl => PyValueError::new_err(format!("scenario: {error}")),
        RunError::State(e) => PyValueError::new_err(format!("{argument}: {e}")),
        RunError::OutputExists { dir } => PyFileExistsError::new_err((
            17,
            format!(
                "out_dir: {}: the output directory already holds results; choose another or pass \
                 force=True to replace them",
                dir.display()
            ),
            dir.display().to_string(),
        )),
        RunError::Io { path, source } => io_error(path, source, "cannot write"),
        other => internal(other),
    }
}
