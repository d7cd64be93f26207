//! Sweeps for `gvcover.sweep` (python/gvcover/_sweep.py): the plan of a sweep file, its runs as
//! self-contained tasks that any process can run (a Dask worker), and the output directory of
//! `gvcover sweep` written through the runner's [`Recorder`].
//!
//! A task is a JSON text: the base scenario's text and file name, the run's parameters (TOML
//! values, which JSON carries with their integer or float type), the seed and the perturbation
//! radius, so a worker needs nothing but the package and the files the base scenario names. Its
//! result is the run's row as `results.jsonl` writes it, made by
//! [`run_one`](gvcover_runner::sweep::run_one) on a single-threaded pool of its own, as each run
//! of the command is.

use std::path::{Path, PathBuf};

use gvcover_runner::sweep::{
    Recorder, Row, Shard, Sweep, SweepError as RunnerSweepError, SweepFile, run_one,
};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use serde::{Deserialize, Serialize};

use crate::errors::{chain, io_error};

create_exception!(
    gvcover,
    SweepError,
    PyValueError,
    "An invalid sweep: the sweep file, its base scenario or a generated run is not valid, or the \
     output directory holds another sweep. The message is the text `gvcover sweep` prints."
);

/// The name messages give a sweep passed as a dict (its `base` is relative to the current
/// directory).
const DICT_NAME: &str = "<sweep dict>";

/// One run, as shipped to whoever runs it.
#[derive(Debug, Serialize, Deserialize)]
struct Task {
    base_text: String,
    base_file: PathBuf,
    params: Vec<(String, toml::Value)>,
    seed: Option<u64>,
    perturb_m: f64,
}

fn sweep_error(error: &RunnerSweepError) -> PyErr {
    match error {
        RunnerSweepError::Read { file, source } => {
            io_error(file, source, "cannot read the sweep file")
        }
        RunnerSweepError::Io { path, why, source } => io_error(path, source, why),
        other => SweepError::new_err(chain(other)),
    }
}

/// A sweep file read and every run validated, before anything runs.
#[pyclass(name = "_SweepPlan", module = "gvcover._gvcover", frozen)]
pub(crate) struct PySweepPlan {
    sweep: Sweep,
}

#[pymethods]
impl PySweepPlan {
    /// Reads the sweep file at `path` and its base scenario (relative to the file) and validates
    /// every run.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let sweep = py
            .detach(|| Sweep::load(&path))
            .map_err(|e| sweep_error(&e))?;
        Ok(Self { sweep })
    }

    /// The sweep file given as the JSON text of a dict of its fields; `base` is relative to the
    /// current directory.
    #[staticmethod]
    fn from_json(py: Python<'_>, json: &str) -> PyResult<Self> {
        let table: toml::Table = serde_json::from_str(json).map_err(|e| {
            SweepError::new_err(format!(
                "{DICT_NAME}: not a sweep file's fields (a dict of TOML values; None has no TOML form): {e}"
            ))
        })?;
        let text = toml::to_string(&table)
            .map_err(|e| SweepError::new_err(format!("{DICT_NAME}: {e}")))?;
        let sweep = py
            .detach(|| SweepFile::parse(&text, Path::new(DICT_NAME)).and_then(Sweep::new))
            .map_err(|e| sweep_error(&e))?;
        Ok(Self { sweep })
    }

    /// The sweep's name.
    #[getter]
    fn name(&self) -> String {
        self.sweep.file.name.clone()
    }

    /// A hash of the base scenario, the axes and the ensemble.
    #[getter]
    fn sweep_id(&self) -> String {
        self.sweep.sweep_id.clone()
    }

    /// The fields the axes set, in axis order.
    #[getter]
    fn fields(&self) -> Vec<String> {
        self.sweep.fields()
    }

    fn __len__(&self) -> usize {
        self.sweep.runs.len()
    }

    /// Every run in sweep order, as `(run_id, task)`: `task` is the JSON text `_run_task` takes.
    fn tasks(&self) -> PyResult<Vec<(String, String)>> {
        self.sweep
            .runs
            .iter()
            .map(|run| {
                let task = Task {
                    base_text: self.sweep.base_text.clone(),
                    base_file: self.sweep.file.base.clone(),
                    params: run.params.clone(),
                    seed: run.seed,
                    perturb_m: self.sweep.perturb_m(),
                };
                serde_json::to_string(&task)
                    .map(|t| (run.run_id.clone(), t))
                    .map_err(|e| PyRuntimeError::new_err(format!("cannot write a task: {e}")))
            })
            .collect()
    }

    /// Opens `out` as `gvcover sweep FILE --out OUT` does: refuses a directory of another sweep,
    /// resumes one of this sweep.
    fn recorder(&self, py: Python<'_>, out: PathBuf) -> PyResult<PyRecorder> {
        let recorder = py
            .detach(|| Recorder::open(&self.sweep, Shard::ALL, &out))
            .map_err(|e| sweep_error(&e))?;
        Ok(PyRecorder {
            inner: Some(recorder),
        })
    }
}

/// The output directory of a sweep being made ([`Recorder`]).
#[pyclass(name = "_SweepRecorder", module = "gvcover._gvcover", unsendable)]
pub(crate) struct PyRecorder {
    inner: Option<Recorder>,
}

impl PyRecorder {
    fn open(&mut self) -> PyResult<&mut Recorder> {
        self.inner
            .as_mut()
            .ok_or_else(|| PyRuntimeError::new_err("the sweep's output is finished already"))
    }
}

#[pymethods]
impl PyRecorder {
    /// Whether the run `run_id` is in `results.jsonl` already.
    fn has(&mut self, run_id: &str) -> PyResult<bool> {
        Ok(self.open()?.has(run_id))
    }

    /// Appends the row (a JSON line of `_run_task`) to `results.jsonl`, flushed and synced.
    fn record(&mut self, row: &str) -> PyResult<()> {
        let row: Row = serde_json::from_str(row)
            .map_err(|e| PyValueError::new_err(format!("row: not a result row: {e}")))?;
        self.open()?.record(row).map_err(|e| sweep_error(&e))
    }

    /// Writes `results.jsonl` and `results.csv` in sweep order; returns the rows (JSON lines) and
    /// the ids of runs not recorded.
    fn finish(&mut self) -> PyResult<(Vec<String>, Vec<String>)> {
        let recorder = self
            .inner
            .take()
            .ok_or_else(|| PyRuntimeError::new_err("the sweep's output is finished already"))?;
        let (rows, missing) = recorder.finish().map_err(|e| sweep_error(&e))?;
        let rows = rows.iter().map(row_json).collect::<PyResult<_>>()?;
        Ok((rows, missing))
    }
}

fn row_json(row: &Row) -> PyResult<String> {
    serde_json::to_string(row)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot write a row: {e}")))
}

/// Runs one task of [`PySweepPlan::tasks`] on a single-threaded pool of its own, without the GIL;
/// returns its row as a JSON line. A run that fails is a row with its `error`, not an exception.
#[pyfunction]
pub(crate) fn _run_task(py: Python<'_>, task: &str) -> PyResult<String> {
    let task: Task = serde_json::from_str(task)
        .map_err(|e| PyValueError::new_err(format!("task: not a gvcover sweep task: {e}")))?;
    let row = py.detach(|| {
        let run = || {
            run_one(
                &task.base_text,
                &task.base_file,
                &task.params,
                task.seed,
                task.perturb_m,
                None,
            )
        };
        match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
            Ok(pool) => pool.install(run),
            Err(_) => run(),
        }
    });
    row_json(&row)
}
