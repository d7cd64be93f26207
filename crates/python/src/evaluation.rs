//! `gvcover.Evaluation`: the partition, `H` and the coverage figures of a configuration.
//!
//! The numbers come from the runner's evaluation as they are; the geometry (cells and
//! footprints) and the JSON of `gvcover eval --json` are built from it on first use, because a
//! large swarm's rings cost more than its numbers.

use std::sync::{Arc, OnceLock};

use gvcover_partition::Evaluation;
use gvcover_runner::session::state_components;
use gvcover_runner::{AgentEntry, Report, Scenario, evaluate, gradients_with, sensor_name};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::arrays::array;
use crate::errors::internal;
use crate::pool::install;
use crate::scenario::PyScenario;

/// The evaluation of a scenario's agents where they stand: the numbers of `gvcover eval --json`.
/// Immutable; made by `Scenario.evaluate()` and `Simulation.evaluate()`.
#[pyclass(name = "Evaluation", module = "gvcover", frozen)]
pub(crate) struct PyEvaluation {
    /// The scenario with the agents evaluated.
    scenario: Arc<Scenario>,
    evaluation: Arc<Evaluation>,
    /// The report without gradients (cells and footprints), built on first use.
    report: OnceLock<Vec<AgentEntry>>,
    /// `gvcover eval --json`, built on first use.
    json: OnceLock<String>,
}

impl PyEvaluation {
    /// Evaluates `scenario` with the GIL released.
    pub(crate) fn compute(py: Python<'_>, scenario: Arc<Scenario>) -> PyResult<Self> {
        let evaluation = py
            .detach(|| install(|| evaluate(&scenario)))
            .map_err(|e| internal(&e))?;
        Ok(Self::of(scenario, evaluation))
    }

    /// The evaluation `evaluation` of `scenario`.
    pub(crate) fn of(scenario: Arc<Scenario>, evaluation: Evaluation) -> Self {
        Self {
            scenario,
            evaluation: Arc::new(evaluation),
            report: OnceLock::new(),
            json: OnceLock::new(),
        }
    }

    /// The number of agents.
    pub(crate) fn n_agents_of(&self) -> usize {
        self.evaluation.agents.len()
    }

    /// The scenario with the agents evaluated.
    pub(crate) fn scenario_ref(&self) -> &Scenario {
        &self.scenario
    }

    fn report(&self, py: Python<'_>) -> PyResult<&[AgentEntry]> {
        if let Some(r) = self.report.get() {
            return Ok(r);
        }
        let (scenario, evaluation) = (&self.scenario, &self.evaluation);
        let n = evaluation.agents.len();
        let entries = py
            .detach(|| {
                install(|| {
                    let r = Report::new(scenario, evaluation)?;
                    (0..n)
                        .filter_map(|i| r.agent(i))
                        .collect::<Result<Vec<_>, _>>()
                })
            })
            .map_err(|e| internal(&e))?;
        Ok(self.report.get_or_init(|| entries))
    }

    /// `gvcover eval --json` of this configuration, without the newline the command prints.
    pub(crate) fn json(&self, py: Python<'_>) -> PyResult<&str> {
        if let Some(j) = self.json.get() {
            return Ok(j);
        }
        let (scenario, evaluation) = (&self.scenario, &self.evaluation);
        // What `gvcover eval --json` does: the report, its gradients, one line of JSON.
        let json = py.detach(|| {
            install(|| {
                let gradient = gradients_with(scenario, evaluation).map_err(|e| internal(&e))?;
                Report::new(scenario, evaluation)
                    .and_then(|r| r.with_gradients(gradient))
                    .and_then(|r| r.to_json())
                    .map_err(|e| internal(&e))
            })
        })?;
        Ok(self.json.get_or_init(|| json))
    }

    fn per_agent<'py>(
        &self,
        py: Python<'py>,
        value: impl Fn(&gvcover_partition::AgentReport) -> f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let values: Vec<f64> = self.evaluation.agents.iter().map(value).collect();
        let n = values.len();
        array(py, values, &[n])
    }

    /// `gvcover.Geometry(geo_interface)` objects.
    fn geometries<'py>(
        &self,
        py: Python<'py>,
        shapes: Vec<Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyList>> {
        let class = py.import("gvcover")?.getattr("Geometry")?;
        let objects = shapes
            .into_iter()
            .map(|d| class.call1((d,)))
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, objects)
    }
}

/// A GeoJSON geometry dict.
fn geo<'py>(
    py: Python<'py>,
    kind: &str,
    coordinates: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("type", kind)?;
    d.set_item("coordinates", coordinates)?;
    Ok(d)
}

/// A ring of the report (not closed) as a closed GeoJSON ring of `(x, y)` tuples.
fn closed_ring<'py>(py: Python<'py>, ring: &[[f64; 2]]) -> PyResult<Bound<'py, PyList>> {
    let mut points: Vec<(f64, f64)> = ring.iter().map(|p| (p[0], p[1])).collect();
    if let (Some(&first), Some(&last)) = (points.first(), points.last())
        && first != last
    {
        points.push(first);
    }
    PyList::new(py, points)
}

/// A footprint ring as a GeoJSON Polygon (empty coordinates for an empty footprint).
fn polygon<'py>(py: Python<'py>, ring: &[[f64; 2]]) -> PyResult<Bound<'py, PyDict>> {
    let rings = if ring.len() < 3 {
        PyList::empty(py)
    } else {
        PyList::new(py, [closed_ring(py, ring)?])?
    };
    geo(py, "Polygon", rings.into_any())
}

/// Rebuilds a pickled evaluation: the scenario and the state evaluated, evaluated again (the
/// evaluation is deterministic, so the numbers are the same bit for bit).
#[pyfunction]
pub(crate) fn _evaluation_from_state(
    py: Python<'_>,
    scenario: PyRef<'_, PyScenario>,
) -> PyResult<PyEvaluation> {
    PyEvaluation::compute(py, Arc::clone(&scenario.inner))
}

#[pymethods]
impl PyEvaluation {
    /// The objective H.
    #[getter(H)]
    fn h(&self) -> f64 {
        self.evaluation.h
    }

    /// The covered fraction of ∫_Ω φ, in [0, 1].
    #[getter]
    fn coverage(&self) -> f64 {
        self.evaluation.coverage
    }

    /// The quality ratio, in [0, 1] (PTZ: H / ∫_Ω φ; disk: H / Σ ∫_{C^gs} φ).
    #[getter]
    fn quality_ratio(&self) -> f64 {
        self.evaluation.quality_ratio
    }

    /// ∫_Ω φ.
    #[getter]
    fn region_measure(&self) -> f64 {
        self.evaluation.region_measure
    }

    /// The area of Ω, square metres.
    #[getter]
    fn region_area(&self) -> f64 {
        self.evaluation.region_area
    }

    /// ∫ φ over the neutral zone.
    #[getter]
    fn neutral_measure(&self) -> f64 {
        self.evaluation.neutral_measure
    }

    /// The number of agents N.
    #[getter]
    fn n_agents(&self) -> usize {
        self.evaluation.agents.len()
    }

    /// `"ptz"` or `"disk"`.
    #[getter]
    fn sensor(&self) -> &'static str {
        sensor_name(self.scenario.swarm())
    }

    /// ∫ φ over each agent's cell, float64 (N,).
    #[getter]
    fn cell_measure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_agent(py, |a| a.cell_measure)
    }

    /// ∫ φ over the covered part of each agent's cell, float64 (N,).
    #[getter]
    fn covered_measure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_agent(py, |a| a.covered_measure)
    }

    /// Each agent's coverage quality f_i, float64 (N,); NaN for disk sensors.
    #[getter]
    fn quality<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_agent(py, |a| a.quality.unwrap_or(f64::NAN))
    }

    /// The agents' state evaluated, float64 (N, 6) or (N, 2), as `Scenario.state`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyScenario::state_array(py, &self.scenario)
    }

    /// The scenario with the agents evaluated.
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario::new((*self.scenario).clone())
    }

    /// Each agent's cell, a list of N `gvcover.Geometry` MultiPolygons (`__geo_interface__`, so
    /// `shapely.geometry.shape(cell)` works); exteriors counter-clockwise, holes clockwise.
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let report = self.report(py)?;
        let shapes = report
            .iter()
            .map(|a| {
                let polygons = a
                    .cell
                    .as_deref()
                    .unwrap_or(&[])
                    .iter()
                    .map(|rings| {
                        let rings = rings
                            .iter()
                            .map(|r| PyList::new(py, r.iter().map(|p| (p[0], p[1]))))
                            .collect::<PyResult<Vec<_>>>()?;
                        PyList::new(py, rings)
                    })
                    .collect::<PyResult<Vec<_>>>()?;
                geo(py, "MultiPolygon", PyList::new(py, polygons)?.into_any())
            })
            .collect::<PyResult<Vec<_>>>()?;
        self.geometries(py, shapes)
    }

    /// Each agent's guaranteed footprint C^gs, a list of N `gvcover.Geometry` Polygons (the
    /// flattened ring of `gvcover eval --json`; empty when the guaranteed footprint is).
    #[getter]
    fn guaranteed_footprints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let report = self.report(py)?;
        let shapes = report
            .iter()
            .map(|a| polygon(py, a.guaranteed_footprint.as_deref().unwrap_or(&[])))
            .collect::<PyResult<Vec<_>>>()?;
        self.geometries(py, shapes)
    }

    /// Each agent's nominal footprint, a list of N `gvcover.Geometry` Polygons.
    #[getter]
    fn footprints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let report = self.report(py)?;
        let shapes = report
            .iter()
            .map(|a| polygon(py, a.footprint.as_deref().unwrap_or(&[])))
            .collect::<PyResult<Vec<_>>>()?;
        self.geometries(py, shapes)
    }

    /// Tie regions (PTZ): a list of dicts {"agents": [i, ...], "quality": f, "measure": m}.
    #[getter]
    fn ties<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let ties = self
            .evaluation
            .ties
            .iter()
            .map(|t| {
                let d = PyDict::new(py);
                d.set_item("agents", t.agents.clone())?;
                d.set_item("quality", t.quality)?;
                d.set_item("measure", t.measure)?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, ties)
    }

    /// Exactly the JSON object `gvcover eval --json` prints for this configuration (without the
    /// final newline), gradients included.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        Ok(self.json(py)?.to_owned())
    }

    /// Pickles as the scenario evaluated (which pickles as its text and exact state).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py
            .import("gvcover._gvcover")?
            .getattr("_evaluation_from_state")?;
        let scenario = Bound::new(py, PyScenario::new((*self.scenario).clone()))?;
        let args = PyTuple::new(py, [scenario.into_any()])?;
        PyTuple::new(py, [rebuild, args.into_any()])
    }

    fn __repr__(&self) -> String {
        let e = &self.evaluation;
        format!(
            "<gvcover.Evaluation of {:?}: {} agents, H = {}, coverage = {:.4}, quality_ratio = {:.4}>",
            self.scenario.name(),
            e.agents.len(),
            e.h,
            e.coverage,
            e.quality_ratio
        )
    }
}

/// The number of state components of `scenario`'s agents.
pub(crate) fn dim(scenario: &Scenario) -> usize {
    state_components(scenario.swarm()).len()
}
