//! The Python package `gvcover` (the extension module `gvcover._gvcover`): scenarios,
//! evaluations and simulations of the gvcover runner with numpy arrays in and out.
//!
//! Everything goes through `gvcover-runner`: [`Scenario::load`](gvcover_runner::Scenario::load)
//! and `parse` validate scenarios, [`Report`](gvcover_runner::Report) writes the JSON of
//! `gvcover eval --json`, [`Simulation`](gvcover_runner::Simulation) steps exactly as `gvcover run`
//! steps and [`RunFiles`](gvcover_runner::RunFiles) writes the files of `gvcover run --out`. This
//! crate only converts: Python objects and numpy arrays to the runner's types and back, the
//! runner's errors to Python exceptions (a Rust panic must never reach Python, so nothing here
//! unwraps), and it releases the GIL while the Rust code works.
//!
//! The Python side of the package (`python/gvcover/`: `__init__.py`, the stubs, `py.typed`) and
//! its tests (`tests/`, pytest) are beside this crate; `docs/python.md` documents the API.

use pyo3::prelude::*;

mod arrays;
mod errors;
mod evaluation;
mod pool;
mod scenario;
mod simulation;
mod sweep;

/// The extension module: its classes, `set_threads`, and `ScenarioError`.
#[pymodule]
fn _gvcover(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<evaluation::PyEvaluation>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<simulation::PyRunResults>()?;
    m.add_class::<sweep::PySweepPlan>()?;
    m.add_class::<sweep::PyRecorder>()?;
    m.add_function(wrap_pyfunction!(sweep::_run_task, m)?)?;
    m.add_function(wrap_pyfunction!(pool::set_threads, m)?)?;
    m.add_function(wrap_pyfunction!(pool::get_threads, m)?)?;
    // Rebuilders for pickle.
    m.add_function(wrap_pyfunction!(scenario::_scenario_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::_evaluation_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::_results_from_state, m)?)?;
    m.add("ScenarioError", m.py().get_type::<errors::ScenarioError>())?;
    m.add("SweepError", m.py().get_type::<sweep::SweepError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
