//! `gvcover.Scenario`: a validated scenario of the runner.

use std::path::PathBuf;
use std::sync::Arc;

use gvcover_runner::session::{state, state_components, swarm_with_state};
use gvcover_runner::{GradientEntry, Scenario, gradients, partition_name, sensor_name};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{array, float_rows};
use crate::errors::{internal, scenario_error};
use crate::evaluation::PyEvaluation;
use crate::pool::install;

/// The file name invalid TOML text is reported under.
const TEXT_NAME: &str = "<string>";

/// A validated scenario: region, density, sensors and agents, and the optional `[control]` and
/// `[vehicle]` tables. Made by `Scenario.load(path)` or `Scenario.from_toml(text)`; immutable.
#[pyclass(name = "Scenario", module = "gvcover", frozen)]
pub(crate) struct PyScenario {
    pub(crate) inner: Arc<Scenario>,
    /// The text it was read from, while its agents are the text's: `to_toml` gives it back as it
    /// is, so a round trip is exact.
    text: Option<Arc<str>>,
}

impl PyScenario {
    pub(crate) fn new(inner: Scenario) -> Self {
        Self {
            inner: Arc::new(inner),
            text: None,
        }
    }

    /// The state of the agents, `(N, 6)` or `(N, 2)`.
    pub(crate) fn state_array<'py>(
        py: Python<'py>,
        scenario: &Scenario,
    ) -> PyResult<Bound<'py, PyAny>> {
        let swarm = scenario.swarm();
        array(
            py,
            state(swarm),
            &[swarm.len(), state_components(swarm).len()],
        )
    }

    /// `scenario` with the agents' state read from `value` (argument `argument`), validated.
    pub(crate) fn with_state_of(
        py: Python<'_>,
        scenario: &Scenario,
        value: &Bound<'_, PyAny>,
        argument: &str,
    ) -> PyResult<Scenario> {
        let swarm = scenario.swarm();
        let values = float_rows(py, value, argument, swarm.len(), state_components(swarm))?;
        let swarm = swarm_with_state(swarm, &values)
            .map_err(|e| PyValueError::new_err(format!("{argument}: {e}")))?;
        Ok(scenario.with_swarm(swarm))
    }

    fn text(&self) -> String {
        match &self.text {
            Some(t) => t.to_string(),
            None => self.inner.to_toml(),
        }
    }
}

/// Rebuilds a pickled scenario: its TOML text, then its state (exact, in radians).
#[pyfunction]
pub(crate) fn _scenario_from_state(
    py: Python<'_>,
    text: &str,
    state: &Bound<'_, PyAny>,
) -> PyResult<PyScenario> {
    let scenario = Scenario::parse(text, TEXT_NAME.as_ref()).map_err(|e| scenario_error(py, &e))?;
    let scenario = PyScenario::with_state_of(py, &scenario, state, "state")?;
    Ok(PyScenario::new(scenario))
}

#[pymethods]
impl PyScenario {
    /// Reads and validates the scenario file at `path` (str or os.PathLike).
    ///
    /// Raises FileNotFoundError (or another OSError) when the file cannot be read, ScenarioError
    /// when it is not a valid scenario.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        if path.as_os_str().as_encoded_bytes().contains(&0) {
            return Err(PyValueError::new_err(
                "path: must not contain a NUL character",
            ));
        }
        let text = std::fs::read_to_string(&path);
        let parsed = py.detach(|| match &text {
            Ok(text) => Scenario::parse(text, &path),
            Err(_) => Scenario::load(&path),
        });
        let scenario = parsed.map_err(|e| scenario_error(py, &e))?;
        Ok(Self {
            inner: Arc::new(scenario),
            text: text.ok().map(Arc::from),
        })
    }

    /// Validates the scenario in `text` (a scenario file's contents). Raises ScenarioError, whose
    /// messages name the file `<string>`.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        let scenario = py
            .detach(|| Scenario::parse(text, TEXT_NAME.as_ref()))
            .map_err(|e| scenario_error(py, &e))?;
        Ok(Self {
            inner: Arc::new(scenario),
            text: Some(Arc::from(text)),
        })
    }

    /// The scenario as the text of a scenario file. For a scenario read from a file or text, that
    /// text; otherwise the runner writes it (angles in degrees, as `final.toml`).
    fn to_toml(&self) -> String {
        self.text()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The optional description.
    #[getter]
    fn description(&self) -> Option<&str> {
        self.inner.description()
    }

    /// `"ptz"` or `"disk"`.
    #[getter]
    fn sensor(&self) -> &'static str {
        sensor_name(self.inner.swarm())
    }

    /// `"quality"` (PTZ), `"gv"` or `"voronoi"` (disk).
    #[getter]
    fn partition(&self) -> &'static str {
        partition_name(self.inner.swarm())
    }

    /// The number of agents N.
    #[getter]
    fn n_agents(&self) -> usize {
        self.inner.swarm().len()
    }

    /// The names of the state components, in column order: `("x", "y", "z", "pan", "tilt",
    /// "half_fov")` for PTZ cameras, `("x", "y")` for disk sensors.
    #[getter]
    fn state_components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, state_components(self.inner.swarm()))
    }

    /// The agents' state, a new float64 array: (N, 6) x, y, z [m], pan, tilt, half_fov [rad] for
    /// PTZ cameras; (N, 2) x, y [m] for disk sensors.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Self::state_array(py, &self.inner)
    }

    /// The same scenario with the agents at `state` (shape as `Scenario.state`), validated against
    /// the sensor limits: ValueError naming the agent and the component otherwise.
    fn with_state(&self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self::new(Self::with_state_of(
            py,
            &self.inner,
            state,
            "state",
        )?))
    }

    /// The control law (`"gradient"` or `"centroid"`), or None without a `[control]` table.
    #[getter]
    fn law(&self) -> Option<&'static str> {
        self.inner.control().map(|c| c.law().name())
    }

    /// The time step `control.dt` in seconds, or None without a `[control]` table.
    #[getter]
    fn dt(&self) -> Option<f64> {
        self.inner.control().map(|c| c.dt_s())
    }

    /// `control.duration` in seconds, or None without a `[control]` table.
    #[getter]
    fn duration(&self) -> Option<f64> {
        self.inner.control().map(|c| c.duration_s())
    }

    /// Evaluates the agents where they stand (the numbers of `gvcover eval --json`). Releases the
    /// GIL while it works.
    fn evaluate(&self, py: Python<'_>) -> PyResult<PyEvaluation> {
        PyEvaluation::compute(py, Arc::clone(&self.inner))
    }

    /// `∂H/∂ξ` of every agent where it stands, a float64 array: (N, 6) per metre for x, y, z and
    /// per radian for pan, tilt and zoom (half_fov) for PTZ cameras; (N, 2) for disk sensors.
    fn gradient<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let scenario = Arc::clone(&self.inner);
        let entries = py
            .detach(|| install(|| gradients(&scenario)))
            .map_err(|e| internal(&e))?;
        let dim = state_components(self.inner.swarm()).len();
        let mut values = Vec::with_capacity(entries.len() * dim);
        for g in &entries {
            match *g {
                GradientEntry::Ptz {
                    x,
                    y,
                    z,
                    pan,
                    tilt,
                    zoom,
                } => values.extend([x, y, z, pan, tilt, zoom]),
                GradientEntry::Disk { x, y } => values.extend([x, y]),
            }
        }
        array(py, values, &[entries.len(), dim])
    }

    /// Pickles as the TOML text and the exact state.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py
            .import("gvcover._gvcover")?
            .getattr("_scenario_from_state")?;
        let args = (self.text(), Self::state_array(py, &self.inner)?);
        PyTuple::new(py, [rebuild, args.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "<gvcover.Scenario {:?}: {} {} agents>",
            self.inner.name(),
            self.inner.swarm().len(),
            sensor_name(self.inner.swarm())
        )
    }
}
