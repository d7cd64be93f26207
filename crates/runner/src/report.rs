//! What `gvcover eval` prints: the evaluation of a scenario as one JSON object or as a table.
//!
//! [`Report::new`] checks that every number is finite (JSON has no NaN or infinity, and a `null`
//! in their place would hide a bug), so a [`Report`] can always be written.

use std::fmt;

use gvcover_geometry::{Coord, LineString, MultiPolygon};
use gvcover_partition::Evaluation;
use serde::Serialize;
use thiserror::Error;

use crate::Scenario;

/// Why an evaluation cannot be reported.
#[derive(Debug, Error)]
pub enum ReportError {
    /// The evaluation holds a NaN or an infinity: a bug in the evaluation, since the scenario was
    /// valid. Remedy: report it, with the scenario file.
    #[error("the evaluation produced a non-finite number: {field} = {value}")]
    NonFinite {
        /// Where in the report, e.g. `agents[2].cell_measure`.
        field: String,
        /// The value.
        value: f64,
    },
    /// Serialising to JSON failed.
    #[error("cannot write the report as JSON")]
    Json(#[source] serde_json::Error),
}

/// A point as `[x, y]`.
pub type Point = [f64; 2];

/// A tie region: points covered by several agents of equal best quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TieEntry {
    /// The tied agents' indices (from 0, increasing).
    pub agents: Vec<usize>,
    /// Their common quality.
    pub quality: f64,
    /// `∫ φ` over the tie region.
    pub measure: f64,
}

/// `∂H/∂ξ` of one agent, in SI units per metre and per radian.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GradientEntry {
    /// A PTZ camera: all six state components.
    Ptz {
        /// `∂H/∂x`.
        x: f64,
        /// `∂H/∂y`.
        y: f64,
        /// `∂H/∂z`.
        z: f64,
        /// `∂H/∂θ` (pan).
        pan: f64,
        /// `∂H/∂h` (tilt).
        tilt: f64,
        /// `∂H/∂δ` (half field of view).
        zoom: f64,
    },
    /// A disk sensor: the ground position.
    Disk {
        /// `∂H/∂x`.
        x: f64,
        /// `∂H/∂y`.
        y: f64,
    },
}

impl GradientEntry {
    fn components(&self) -> Vec<(&'static str, f64)> {
        match *self {
            GradientEntry::Ptz {
                x,
                y,
                z,
                pan,
                tilt,
                zoom,
            } => {
                vec![
                    ("x", x),
                    ("y", y),
                    ("z", z),
                    ("pan", pan),
                    ("tilt", tilt),
                    ("zoom", zoom),
                ]
            }
            GradientEntry::Disk { x, y } => vec![("x", x), ("y", y)],
        }
    }
}

/// One agent of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentEntry {
    /// Index in the scenario's agent list, from 0.
    pub index: usize,
    /// Coverage quality `f_i` (PTZ); `None` (JSON `null`) for disk sensors.
    pub quality: Option<f64>,
    /// The nominal footprint ring, not closed, flattened with the evaluation's tolerances
    /// ([`gvcover_partition::Footprint::ring`]).
    pub footprint: Vec<Point>,
    /// The guaranteed footprint ring, not closed, likewise; empty when the guaranteed footprint is
    /// empty.
    pub guaranteed_footprint: Vec<Point>,
    /// The cell as GeoJSON `MultiPolygon` coordinates: polygons, each a list of closed rings (the
    /// exterior counter-clockwise first, then holes clockwise, as RFC 7946 recommends).
    pub cell: Vec<Vec<Vec<Point>>>,
    /// `∫ φ` over the cell.
    pub cell_measure: f64,
    /// `∫ φ` over the covered part of the cell.
    pub covered_measure: f64,
    /// `∂H/∂ξ` of the agent, when computed ([`Report::with_gradients`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gradient: Option<GradientEntry>,
}

/// The evaluation of a scenario, ready to print. Serialises to the JSON object of `gvcover eval
/// --json`; [`Report::table`] is the readable form.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The scenario's name.
    pub scenario: String,
    /// `ptz` or `disk`.
    pub sensor: &'static str,
    /// `quality`, `gv` or `voronoi`.
    pub partition: &'static str,
    /// Area of the region, square metres.
    pub region_area: f64,
    /// `∫_Ω φ`.
    pub region_measure: f64,
    /// The objective `H`.
    #[serde(rename = "H")]
    pub h: f64,
    /// Covered fraction of `∫_Ω φ`, in `[0, 1]`.
    pub coverage: f64,
    /// The quality ratio, in `[0, 1]` (PTZ: `H / ∫_Ω φ`; disk: `H / Σ ∫_{C^gs} φ`).
    pub quality_ratio: f64,
    /// `∫ φ` over the neutral zone.
    pub neutral_measure: f64,
    /// Tie regions (PTZ only; empty otherwise).
    pub ties: Vec<TieEntry>,
    /// One entry per agent, in the scenario's order.
    pub agents: Vec<AgentEntry>,
    /// Agents that failed during a run (`[[events]]`): they are not in `agents`, whose `index`
    /// and tie `agents` keep the scenario's numbering. Absent without failures.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub failed: Vec<crate::FailedAgent>,
}

/// Returns `value` if it is finite, with a negative zero (an empty sum, a zero gradient times a
/// negative sign) written as `0`; else the error naming `field`.
fn finite(field: impl FnOnce() -> String, value: f64) -> Result<f64, ReportError> {
    if value.is_finite() {
        Ok(value + 0.0)
    } else {
        Err(ReportError::NonFinite {
            field: field(),
            value,
        })
    }
}

fn points(field: &str, ring: &[Coord<f64>]) -> Result<Vec<Point>, ReportError> {
    ring.iter()
        .enumerate()
        .map(|(k, p)| {
            Ok([
                finite(|| format!("{field}[{k}][0]"), p.x)?,
                finite(|| format!("{field}[{k}][1]"), p.y)?,
            ])
        })
        .collect()
}

/// Twice the signed area of a closed ring.
fn twice_signed_area(ring: &[Point]) -> f64 {
    ring.windows(2)
        .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
        .sum()
}

/// A ring closed and oriented for GeoJSON, or `None` if it has fewer than three distinct corners.
fn geojson_ring(
    field: &str,
    ring: &LineString<f64>,
    counter_clockwise: bool,
) -> Result<Option<Vec<Point>>, ReportError> {
    let mut pts = points(field, &ring.0)?;
    pts.dedup();
    if pts.first() != pts.last()
        && let Some(&first) = pts.first()
    {
        pts.push(first);
    }
    if pts.len() < 4 {
        return Ok(None);
    }
    if (twice_signed_area(&pts) > 0.0) != counter_clockwise {
        pts.reverse();
    }
    Ok(Some(pts))
}

/// GeoJSON `MultiPolygon` coordinates; degenerate rings (and polygons whose exterior is
/// degenerate) are left out.
fn geojson_multipolygon(
    field: &str,
    mp: &MultiPolygon<f64>,
) -> Result<Vec<Vec<Vec<Point>>>, ReportError> {
    let mut out = Vec::with_capacity(mp.0.len());
    for (k, poly) in mp.0.iter().enumerate() {
        let Some(exterior) = geojson_ring(&format!("{field}[{k}][0]"), poly.exterior(), true)?
        else {
            continue;
        };
        let mut rings = vec![exterior];
        for (h, hole) in poly.interiors().iter().enumerate() {
            if let Some(r) = geojson_ring(&format!("{field}[{k}][{}]", h + 1), hole, false)? {
                rings.push(r);
            }
        }
        out.push(rings);
    }
    Ok(out)
}

impl Report {
    /// The report of `evaluation`, the evaluation of `scenario`.
    pub fn new(scenario: &Scenario, evaluation: &Evaluation) -> Result<Self, ReportError> {
        let e = evaluation;
        let ties = e
            .ties
            .iter()
            .enumerate()
            .map(|(t, tie)| {
                Ok(TieEntry {
                    agents: tie.agents.clone(),
                    quality: finite(|| format!("ties[{t}].quality"), tie.quality)?,
                    measure: finite(|| format!("ties[{t}].measure"), tie.measure)?,
                })
            })
            .collect::<Result<_, ReportError>>()?;
        let agents = e
            .agents
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let quality = match a.quality {
                    Some(q) => Some(finite(|| format!("agents[{i}].quality"), q)?),
                    None => None,
                };
                Ok(AgentEntry {
                    index: i,
                    quality,
                    footprint: points(
                        &format!("agents[{i}].footprint"),
                        &a.footprint.ring(&e.tolerance),
                    )?,
                    guaranteed_footprint: points(
                        &format!("agents[{i}].guaranteed_footprint"),
                        &a.guaranteed_footprint.ring(&e.tolerance),
                    )?,
                    cell: geojson_multipolygon(&format!("agents[{i}].cell"), &a.cell)?,
                    cell_measure: finite(|| format!("agents[{i}].cell_measure"), a.cell_measure)?,
                    covered_measure: finite(
                        || format!("agents[{i}].covered_measure"),
                        a.covered_measure,
                    )?,
                    gradient: None,
                })
            })
            .collect::<Result<_, ReportError>>()?;
        let swarm = scenario.swarm();
        Ok(Self {
            scenario: scenario.name().to_owned(),
            sensor: crate::scenario::sensor_name(swarm),
            partition: crate::scenario::partition_name(swarm),
            region_area: finite(|| "region_area".into(), e.region_area)?,
            region_measure: finite(|| "region_measure".into(), e.region_measure)?,
            h: finite(|| "H".into(), e.h)?,
            coverage: finite(|| "coverage".into(), e.coverage)?,
            quality_ratio: finite(|| "quality_ratio".into(), e.quality_ratio)?,
            neutral_measure: finite(|| "neutral_measure".into(), e.neutral_measure)?,
            ties,
            agents,
            failed: Vec::new(),
        })
    }

    /// The report of a run's survivors: entry `k` is the scenario's agent `alive[k]` (so are the
    /// tie indices), and `failed` lists the others.
    pub fn with_failures(mut self, alive: &[usize], failed: &[crate::FailedAgent]) -> Self {
        let original = |k: usize| alive.get(k).copied().unwrap_or(k);
        for a in &mut self.agents {
            a.index = original(a.index);
        }
        for t in &mut self.ties {
            for i in &mut t.agents {
                *i = original(*i);
            }
        }
        self.failed = failed.to_vec();
        self
    }

    /// The report with each agent's gradient (one entry per agent, in order).
    pub fn with_gradients(mut self, gradients: Vec<GradientEntry>) -> Result<Self, ReportError> {
        for (i, (agent, g)) in self.agents.iter_mut().zip(gradients).enumerate() {
            for (name, value) in g.components() {
                finite(|| format!("agents[{i}].gradient.{name}"), value)?;
            }
            agent.gradient = Some(g);
        }
        Ok(self)
    }

    /// The report as one JSON object on one line.
    pub fn to_json(&self) -> Result<String, ReportError> {
        serde_json::to_string(self).map_err(ReportError::Json)
    }

    /// The report as a readable table.
    pub fn table(&self) -> Table<'_> {
        Table(self)
    }
}

/// The readable form of a [`Report`] (see [`Report::table`]).
#[derive(Debug, Clone, Copy)]
pub struct Table<'a>(&'a Report);

impl fmt::Display for Table<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self.0;
        writeln!(f, "scenario         {}", r.scenario)?;
        writeln!(
            f,
            "sensor           {} (partition: {})",
            r.sensor, r.partition
        )?;
        writeln!(f, "region area      {:.6} m²", r.region_area)?;
        writeln!(f, "region measure   {:.6}", r.region_measure)?;
        writeln!(f, "H                {:.6}", r.h)?;
        writeln!(f, "coverage         {:.2} %", 100.0 * r.coverage)?;
        writeln!(f, "quality ratio    {:.2} %", 100.0 * r.quality_ratio)?;
        writeln!(f, "neutral measure  {:.6}", r.neutral_measure)?;
        writeln!(f)?;
        writeln!(
            f,
            "{:>5}  {:>10}  {:>14}  {:>15}",
            "agent", "quality", "cell measure", "covered measure"
        )?;
        for a in &r.agents {
            let q = a
                .quality
                .map_or_else(|| "-".to_string(), |q| format!("{q:.6}"));
            writeln!(
                f,
                "{:>5}  {:>10}  {:>14.6}  {:>15.6}",
                a.index, q, a.cell_measure, a.covered_measure
            )?;
        }
        writeln!(f)?;
        if r.ties.is_empty() {
            writeln!(f, "ties             none")?;
        } else {
            writeln!(
                f,
                "{:<16}  {:>10}  {:>14}",
                "tie agents", "quality", "measure"
            )?;
            for t in &r.ties {
                let agents: Vec<String> = t.agents.iter().map(usize::to_string).collect();
                writeln!(
                    f,
                    "{:<16}  {:>10.6}  {:>14.6}",
                    agents.join(", "),
                    t.quality,
                    t.measure
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gvcover_geometry::Polygon;

    #[test]
    fn negative_zero_is_reported_as_zero() {
        let v = finite(|| "h".into(), -0.0).unwrap();
        assert_eq!(v.to_bits(), 0.0f64.to_bits());
        assert_eq!(serde_json::to_string(&v).unwrap(), "0.0");
        assert!(finite(|| "h".into(), f64::NAN).is_err());
    }

    #[test]
    fn cell_rings_are_closed_and_oriented_for_geojson() {
        // A clockwise square with a counter-clockwise hole, neither closed.
        let outer = LineString::from(vec![(0.0, 0.0), (0.0, 2.0), (2.0, 2.0), (2.0, 0.0)]);
        let hole = LineString::from(vec![(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)]);
        let mut poly = Polygon::new(outer, vec![hole]);
        // geo closes rings; reopen the exterior to test the closing too.
        poly.exterior_mut(|r| {
            r.0.pop();
        });
        let degenerate = Polygon::new(LineString::from(vec![(5.0, 5.0), (6.0, 6.0)]), vec![]);
        let cells = geojson_multipolygon("cell", &MultiPolygon::new(vec![poly, degenerate]))
            .expect("finite");
        assert_eq!(cells.len(), 1, "the degenerate polygon is left out");
        let rings = &cells[0];
        assert_eq!(rings.len(), 2);
        for r in rings {
            assert_eq!(r.first(), r.last(), "closed");
            assert_eq!(r.len(), 5);
        }
        assert!(
            twice_signed_area(&rings[0]) > 0.0,
            "exterior counter-clockwise"
        );
        assert!(twice_signed_area(&rings[1]) < 0.0, "hole clockwise");
        assert_eq!(twice_signed_area(&rings[0]), 8.0);
    }

    #[test]
    fn non_finite_coordinate_is_an_error_naming_the_field() {
        let ring = [
            Coord { x: 0.0, y: 0.0 },
            Coord {
                x: f64::NAN,
                y: 1.0,
            },
        ];
        let e = points("agents[3].footprint", &ring).expect_err("NaN");
        assert_eq!(
            e.to_string(),
            "the evaluation produced a non-finite number: agents[3].footprint[1][0] = NaN"
        );
    }
}
