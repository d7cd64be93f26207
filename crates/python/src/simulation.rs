//! `gvcover.Simulation` and the results of `Simulation.run`.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use gvcover_runner::session::{RunStats, state, state_components};
use gvcover_runner::simulate::summary_json;
use gvcover_runner::{RunFiles, RunOptions, STEP_MULTIPLE_REL_TOL, Scenario, Simulation};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{array, float_rows};
use crate::errors::{internal, run_error};
use crate::evaluation::{PyEvaluation, dim};
use crate::pool::install;
use crate::scenario::PyScenario;

/// A simulation of a scenario with its `[control]` table, one step at a time: the steps of
/// `gvcover run`, or the caller's own velocities. A Simulation is not shared between threads.
#[pyclass(name = "Simulation", module = "gvcover")]
pub(crate) struct PySimulation {
    sim: Simulation,
}

/// What one step did, as a dict.
fn step_info<'py>(
    py: Python<'py>,
    report: &gvcover_control::StepReport,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", report.t_s)?;
    d.set_item("H", report.h)?;
    d.set_item("coverage", report.coverage)?;
    d.set_item("quality_ratio", report.quality_ratio)?;
    d.set_item("H_change", report.h_change)?;
    d.set_item("halvings", report.halvings)?;
    Ok(d)
}

/// The rows a run records: the time series and the trajectory.
#[derive(Default)]
struct Rows {
    t: Vec<f64>,
    h: Vec<f64>,
    coverage: Vec<f64>,
    quality_ratio: Vec<f64>,
    trajectory: Vec<f64>,
    flight: Option<Vec<f64>>,
    /// The extra columns of `timeseries.csv` (`Simulation::series_columns`: `true_coverage`
    /// with `[noise]`, `H_local` with `[communication]`) and their values.
    extras: Vec<(String, Vec<f64>)>,
}

/// Every extra column `timeseries.csv` can have, in its order.
const EXTRA_COLUMNS: [&str; 2] = ["true_coverage", "H_local"];

impl Rows {
    fn record(&mut self, sim: &Simulation, t_s: f64) {
        let e = sim.evaluation();
        self.t.push(t_s);
        self.h.push(e.h);
        self.coverage.push(e.coverage);
        self.quality_ratio.push(e.quality_ratio);
        self.trajectory.extend(state(sim.actual_swarm()));
        if self.extras.is_empty() {
            self.extras = sim
                .series_columns()
                .into_iter()
                .map(|c| (c.to_owned(), Vec::new()))
                .collect();
        }
        for ((_, column), &v) in self.extras.iter_mut().zip(sim.series_extras()) {
            column.push(v);
        }
        if let Some(rows) = sim.flight_rows() {
            self.flight
                .get_or_insert_with(Vec::new)
                .extend(rows.iter().flatten());
        }
    }
}

impl PySimulation {
    fn n(&self) -> usize {
        self.sim.swarm().len()
    }

    fn components(&self) -> &'static [&'static str] {
        state_components(self.sim.swarm())
    }

    /// The number of steps in `duration` seconds (None: to the scenario's duration).
    fn steps_for(&self, duration: Option<f64>) -> PyResult<u64> {
        let Some(d) = duration else {
            return Ok(self.sim.steps_planned().saturating_sub(self.sim.steps()));
        };
        let dt = self.sim.dt_s();
        if !(d >= 0.0 && d.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "duration: must be a finite number of seconds, at least 0, got {d}"
            )));
        }
        let n = (d / dt).round();
        if (n * dt - d).abs() > STEP_MULTIPLE_REL_TOL * d.max(dt) {
            return Err(PyValueError::new_err(format!(
                "duration: must be a whole multiple of the step dt = {dt} s, got {d} s \
                 (duration / dt = {})",
                d / dt
            )));
        }
        if n > 1e12 {
            return Err(PyValueError::new_err(format!(
                "duration: {d} s is {n} steps of {dt} s, more than 10^12"
            )));
        }
        // A whole number in [0, 10^12]: exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(n as u64)
    }
}

#[pymethods]
impl PySimulation {
    /// A simulation of `scenario` at t = 0, with the scenario's `[control]` table (law, dt,
    /// duration, gains, monotone) and `[vehicle]` table if any. ValueError without `[control]`.
    #[new]
    fn new(py: Python<'_>, scenario: PyRef<'_, PyScenario>) -> PyResult<Self> {
        let inner: Arc<Scenario> = Arc::clone(&scenario.inner);
        let sim = py
            .detach(|| install(|| Simulation::new(&inner)))
            .map_err(|e| run_error(&e, "scenario"))?;
        Ok(Self { sim })
    }

    /// The scenario simulated (its initial agents).
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario::new(self.sim.scenario().clone())
    }

    /// The (planned) state, a new float64 array: (N, 6) x, y, z [m], pan, tilt, half_fov [rad]
    /// for PTZ cameras, (N, 2) x, y [m] for disk sensors. Setting it validates it against the
    /// sensor limits (ValueError naming the agent and the component) and keeps the clock.
    #[getter]
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.sim.state(), &[self.n(), self.components().len()])
    }

    #[setter]
    fn set_state(&mut self, py: Python<'_>, value: Bound<'_, PyAny>) -> PyResult<()> {
        let values = float_rows(py, &value, "state", self.n(), self.components())?;
        let sim = &mut self.sim;
        py.detach(|| install(|| sim.set_state(&values)))
            .map_err(|e| run_error(&e, "state"))
    }

    /// The names of the state components, in column order.
    #[getter]
    fn state_components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.components())
    }

    /// The simulated time, seconds (steps × dt).
    #[getter]
    fn t(&self) -> f64 {
        self.sim.time_s()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// The step dt, seconds.
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt_s()
    }

    /// The scenario's duration in steps (`control.duration / control.dt`).
    #[getter]
    fn steps_planned(&self) -> u64 {
        self.sim.steps_planned()
    }

    /// The number of agents N.
    #[getter]
    fn n_agents(&self) -> usize {
        self.n()
    }

    /// H at the current state.
    #[getter(H)]
    fn h(&self) -> f64 {
        self.sim.evaluation().h
    }

    /// The coverage at the current state.
    #[getter]
    fn coverage(&self) -> f64 {
        self.sim.evaluation().coverage
    }

    /// The quality ratio at the current state.
    #[getter]
    fn quality_ratio(&self) -> f64 {
        self.sim.evaluation().quality_ratio
    }

    /// One step of dt. Without `velocity`: the scenario's law, exactly as `gvcover run` steps.
    /// With `velocity` (shape as `state`, per second): every agent moves by dt · velocity, then
    /// the limits apply (altitude, tilt and zoom are clamped) and the scenario's keep_in_region,
    /// avoid_collisions and overlap rules limit the ground move as in the law's steps; a velocity that is not finite or
    /// would take an agent beyond 10^6 m is a ValueError and nothing moves. Returns a dict
    /// {"t", "H", "coverage", "quality_ratio", "H_change", "halvings"}. Releases the GIL.
    #[pyo3(signature = (velocity = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        velocity: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let report = match velocity {
            None => {
                let sim = &mut self.sim;
                py.detach(|| install(|| sim.step()))
                    .map_err(|e| run_error(&e, "velocity"))?
            }
            Some(v) => {
                let values = float_rows(py, &v, "velocity", self.n(), self.components())?;
                let sim = &mut self.sim;
                py.detach(|| install(|| sim.step_with_velocities(&values)))
                    .map_err(|e| run_error(&e, "velocity"))?
            }
        };
        step_info(py, &report)
    }

    /// The evaluation of the current state (for flown runs, at the vehicles' actual positions).
    fn evaluate(&self) -> PyEvaluation {
        let evaluation = match self.sim.final_evaluation() {
            Ok(e) => e.into_owned(),
            Err(_) => self.sim.evaluation().clone(),
        };
        PyEvaluation::of(Arc::new(self.sim.current_scenario()), evaluation)
    }

    /// Steps with the scenario's law for `duration` seconds (a whole multiple of dt; None: until
    /// the scenario's duration), calling `callback(sim)` after every step; a callback that returns
    /// a false value other than None stops the run there (marked interrupted). Ctrl-C raises
    /// KeyboardInterrupt between two steps and leaves the simulation at the last step done.
    /// Returns a `RunResults` with the start and every step.
    #[pyo3(signature = (duration = None, callback = None))]
    fn run(
        slf: &Bound<'_, Self>,
        duration: Option<f64>,
        callback: Option<Bound<'_, PyAny>>,
    ) -> PyResult<PyRunResults> {
        let py = slf.py();
        let started = Instant::now();
        let (total, mut stats, mut rows) = {
            let this = slf.borrow();
            let total = this.steps_for(duration)?;
            let mut rows = Rows::default();
            rows.record(&this.sim, this.sim.time_s());
            let stats = RunStats::new(total, this.sim.evaluation().h);
            (total, stats, rows)
        };
        let mut interrupted = false;
        while stats.steps < total {
            py.check_signals()?;
            {
                let mut this = slf.borrow_mut();
                let sim = &mut this.sim;
                let report = py
                    .detach(|| install(|| sim.step()))
                    .map_err(|e| run_error(&e, "scenario"))?;
                stats.add(&report);
                rows.record(&this.sim, report.t_s);
            }
            if let Some(callback) = &callback {
                let answer = callback.call1((slf,))?;
                if !answer.is_none() && !answer.is_truthy()? {
                    interrupted = stats.steps < total;
                    break;
                }
            }
        }
        let this = slf.borrow();
        let mut summary = this.sim.summary(&stats, interrupted);
        summary.wall_time_s = started.elapsed().as_secs_f64();
        let summary = summary_json(&summary).map_err(|e| internal(&e))?;
        let current = Arc::new(this.sim.current_scenario());
        let final_toml = current.to_toml();
        let final_evaluation = this
            .sim
            .final_evaluation()
            .map_err(|e| run_error(&e, "scenario"))?
            .into_owned();
        let n = this.n();
        Ok(PyRunResults {
            rows,
            n,
            dim: this.components().len(),
            summary_json: summary,
            final_toml,
            final_evaluation: Py::new(py, PyEvaluation::of(current, final_evaluation))?,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<gvcover.Simulation of {:?}: {} agents, t = {} s, H = {}>",
            self.sim.scenario().name(),
            self.n(),
            self.sim.time_s(),
            self.sim.evaluation().h
        )
    }
}

/// What `Simulation.run` recorded: the time series, the trajectory, the summary and the final
/// evaluation. Immutable.
#[pyclass(name = "RunResults", module = "gvcover", frozen)]
pub(crate) struct PyRunResults {
    rows: Rows,
    n: usize,
    dim: usize,
    summary_json: String,
    final_toml: String,
    final_evaluation: Py<PyEvaluation>,
}

impl PyRunResults {
    fn rows(&self) -> usize {
        self.rows.t.len()
    }
}

/// Rebuilds pickled results from their arrays and texts.
#[pyfunction]
pub(crate) fn _results_from_state(
    py: Python<'_>,
    state: &Bound<'_, PyDict>,
) -> PyResult<PyRunResults> {
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        state
            .get_item(key)?
            .ok_or_else(|| PyValueError::new_err(format!("state: no {key:?}")))
    };
    let final_evaluation: Py<PyEvaluation> = get("final")?.extract()?;
    let (n, dim) = {
        let e = final_evaluation.get();
        (e.n_agents_of(), dim(e.scenario_ref()))
    };
    let series = |key: &str| -> PyResult<Vec<f64>> {
        let v = get(key)?;
        let len: usize = v.len()?;
        float_rows(
            py,
            &v.call_method1("reshape", ((len, 1),))?,
            key,
            len,
            &[key],
        )
    };
    let t = series("t")?;
    let rows = t.len();
    let h = series("H")?;
    let coverage = series("coverage")?;
    let quality_ratio = series("quality_ratio")?;
    for (name, v) in [
        ("H", &h),
        ("coverage", &coverage),
        ("quality_ratio", &quality_ratio),
    ] {
        if v.len() != rows {
            return Err(PyValueError::new_err(format!(
                "state: {name} has {} rows, t {rows}",
                v.len()
            )));
        }
    }
    let mut extras = Vec::new();
    for name in EXTRA_COLUMNS {
        if state.get_item(name)?.is_some() {
            let v = series(name)?;
            if v.len() != rows {
                return Err(PyValueError::new_err(format!(
                    "state: {name} has {} rows, t {rows}",
                    v.len()
                )));
            }
            extras.push((name.to_owned(), v));
        }
    }
    let components: Vec<&str> = vec!["value"; dim];
    let trajectory = float_rows(
        py,
        &get("trajectory")?.call_method1("reshape", ((rows * n, dim),))?,
        "trajectory",
        rows * n,
        &components,
    )?;
    let flight = match get("flight")? {
        f if f.is_none() => None,
        f => Some(float_rows(
            py,
            &f.call_method1("reshape", ((rows * n, 6),))?,
            "flight",
            rows * n,
            &["value"; 6],
        )?),
    };
    Ok(PyRunResults {
        rows: Rows {
            t,
            h,
            coverage,
            quality_ratio,
            trajectory,
            flight,
            extras,
        },
        n,
        dim,
        summary_json: get("summary_json")?.extract()?,
        final_toml: get("final_toml")?.extract()?,
        final_evaluation,
    })
}

#[pymethods]
impl PyRunResults {
    /// A dict of float64 arrays, one entry per row of `timeseries.csv` (the start and every
    /// step): "t" [s], "H", "coverage", "quality_ratio", and "true_coverage" with `[noise]`,
    /// "H_local" with `[communication]`.
    #[getter]
    fn timeseries<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let rows = self.rows();
        for (key, values) in [
            ("t", &self.rows.t),
            ("H", &self.rows.h),
            ("coverage", &self.rows.coverage),
            ("quality_ratio", &self.rows.quality_ratio),
        ] {
            d.set_item(key, array(py, values.clone(), &[rows])?)?;
        }
        for (key, values) in &self.rows.extras {
            d.set_item(key, array(py, values.clone(), &[rows])?)?;
        }
        Ok(d)
    }

    /// The agents' states, float64 (steps + 1, N, 6) or (steps + 1, N, 2), as `Simulation.state`
    /// (for flown runs, at the vehicles' actual positions, as `trajectory.csv`).
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(
            py,
            self.rows.trajectory.clone(),
            &[self.rows(), self.n, self.dim],
        )
    }

    /// For flown runs, each vehicle's reference and tracking error, float64 (steps + 1, N, 6):
    /// ref_x, ref_y, ref_z, err_x, err_y, err_z [m]; None for kinematic runs.
    #[getter]
    fn flight<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.rows
            .flight
            .as_ref()
            .map(|f| array(py, f.clone(), &[self.rows(), self.n, 6]))
            .transpose()
    }

    /// `summary.json` as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.summary_json.as_str(),))
    }

    /// The evaluation of the final state (`final.json`).
    #[getter]
    fn final_evaluation(&self, py: Python<'_>) -> Py<PyEvaluation> {
        self.final_evaluation.clone_ref(py)
    }

    /// The steps recorded (rows − 1).
    #[getter]
    fn steps(&self) -> usize {
        self.rows().saturating_sub(1)
    }

    /// Writes the files of `gvcover run --out`: summary.json, final.toml, final.json,
    /// timeseries.csv, trajectory.csv, each complete or not at all. FileExistsError when the
    /// directory already holds results, unless `force`.
    #[pyo3(signature = (out_dir, force = false))]
    fn write(&self, py: Python<'_>, out_dir: PathBuf, force: bool) -> PyResult<()> {
        let evaluation = self.final_evaluation.get();
        let final_json = evaluation.json(py)?.to_owned();
        let scenario = evaluation.scenario_ref();
        let options = RunOptions { out_dir, force };
        let flown = self.rows.flight.is_some();
        let (rows, n, dim) = (&self.rows, self.n, self.dim);
        let (summary, final_toml) = (&self.summary_json, &self.final_toml);
        py.detach(|| {
            let columns: Vec<&str> = rows.extras.iter().map(|(c, _)| c.as_str()).collect();
            let mut files =
                RunFiles::create_with_columns(&options, scenario.swarm(), flown, &columns)?;
            for (k, &t) in rows.t.iter().enumerate() {
                let state = &rows.trajectory[k * n * dim..(k + 1) * n * dim];
                let flight: Option<Vec<[f64; 6]>> = rows.flight.as_ref().map(|f| {
                    f[k * n * 6..(k + 1) * n * 6]
                        .chunks_exact(6)
                        .map(|c| [c[0], c[1], c[2], c[3], c[4], c[5]])
                        .collect()
                });
                let extra: Vec<f64> = rows.extras.iter().map(|(_, v)| v[k]).collect();
                files.record_with(
                    t,
                    (rows.h[k], rows.coverage[k], rows.quality_ratio[k]),
                    &extra,
                    state,
                    flight.as_deref(),
                )?;
            }
            files.finish(&final_json, final_toml, || Ok(summary.clone()))
        })
        .map_err(|e| run_error(&e, "out_dir"))
    }

    /// Pickles as its arrays and texts.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py
            .import("gvcover._gvcover")?
            .getattr("_results_from_state")?;
        let d = self.timeseries(py)?;
        d.set_item("trajectory", self.trajectory(py)?)?;
        d.set_item("flight", self.flight(py)?)?;
        d.set_item("summary_json", &self.summary_json)?;
        d.set_item("final_toml", &self.final_toml)?;
        d.set_item("final", self.final_evaluation.clone_ref(py))?;
        let args = PyTuple::new(py, [d.into_any()])?;
        PyTuple::new(py, [rebuild, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "<gvcover.RunResults: {} steps of {} agents>",
            self.steps(),
            self.n
        )
    }
}
