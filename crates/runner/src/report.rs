//! What `gvcover eval` prints: the evaluation of a scenario as one JSON object or as a table.
//!
//! A [`Report`] borrows the scenario and its evaluation and builds nothing up front. The table
//! reads the evaluation's numbers and flattens no ring; [`Report::write_json`] streams the JSON
//! object to a writer agent by agent, flattening an agent's rings only while its entry is written
//! and only those its [`Geometry`] asks for, so the whole document is never in memory. Numbers are
//! written by serde_json (ryu): the shortest decimal that reads back as the same `f64`, `-0.0`
//! included.
//!
//! Every number is checked to be finite before the first byte is written (JSON has no NaN or
//! infinity, and a `null` in their place would hide a bug): [`Report::new`] checks the scalars,
//! [`Report::with_gradients`] the gradients and [`Report::write_json`] the geometry it will write.

use std::fmt;
use std::io::{self, Write};
use std::str::FromStr;

use gvcover_geometry::{Coord, LineString, MultiPolygon};
use gvcover_partition::{Evaluation, Footprint};
use serde::ser::{Error as _, SerializeSeq, SerializeStruct};
use serde::{Serialize, Serializer};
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
    /// The writer refused the report (a closed pipe, a full disk).
    #[error("cannot write the report")]
    Write(#[source] io::Error),
}

/// What each agent's entry of the JSON report holds besides its numbers.
///
/// The rings are most of a report's size (a flattened disk has about 420 vertices): at 100,000
/// disk sensors, `all` is about 3.5 GB of JSON and `none` about 16 MB. The default is `all`, the
/// document this format has always had: `final.json` of a run, the Python binding's `to_json()`
/// and every reader of `footprint`, `guaranteed_footprint` or `cell` keep working; large swarms
/// ask for less.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Geometry {
    /// No rings: the entries have no `footprint`, `guaranteed_footprint` or `cell` key.
    None,
    /// `footprint` and `guaranteed_footprint`, no `cell`.
    Footprints,
    /// `footprint`, `guaranteed_footprint` and `cell` (the default).
    #[default]
    All,
}

impl Geometry {
    /// The name as the command line spells it: `none`, `footprints` or `all`.
    pub fn name(self) -> &'static str {
        match self {
            Geometry::None => "none",
            Geometry::Footprints => "footprints",
            Geometry::All => "all",
        }
    }

    fn footprints(self) -> bool {
        matches!(self, Geometry::Footprints | Geometry::All)
    }

    fn cells(self) -> bool {
        matches!(self, Geometry::All)
    }
}

impl fmt::Display for Geometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A geometry name that is not `none`, `footprints` or `all`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown geometry `{0}`: expected none, footprints or all")]
pub struct UnknownGeometry(pub String);

impl FromStr for Geometry {
    type Err = UnknownGeometry;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [Geometry::None, Geometry::Footprints, Geometry::All]
            .into_iter()
            .find(|g| g.name() == s)
            .ok_or_else(|| UnknownGeometry(s.to_owned()))
    }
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

/// One agent of the JSON report, built when it is written ([`Report::agent`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentEntry {
    /// Index in the scenario's agent list, from 0.
    pub index: usize,
    /// Coverage quality `f_i` (PTZ); `None` (JSON `null`) for disk sensors.
    pub quality: Option<f64>,
    /// The nominal footprint ring, not closed, flattened with the evaluation's tolerances
    /// ([`gvcover_partition::Footprint::ring`]); absent with [`Geometry::None`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub footprint: Option<Vec<Point>>,
    /// The guaranteed footprint ring, not closed, likewise; empty when the guaranteed footprint is
    /// empty; absent with [`Geometry::None`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guaranteed_footprint: Option<Vec<Point>>,
    /// The cell as GeoJSON `MultiPolygon` coordinates: polygons, each a list of closed rings (the
    /// exterior counter-clockwise first, then holes clockwise, as RFC 7946 recommends); only with
    /// [`Geometry::All`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cell: Option<Vec<Vec<Vec<Point>>>>,
    /// `∫ φ` over the cell.
    pub cell_measure: f64,
    /// `∫ φ` over the covered part of the cell.
    pub covered_measure: f64,
    /// `∂H/∂ξ` of the agent, when computed ([`Report::with_gradients`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gradient: Option<GradientEntry>,
    /// The zoom as a focal length, millimetres, for a camera with `[sensor.camera]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub focal_mm: Option<f64>,
}

/// The evaluation of a scenario, ready to print: [`Report::write_json`] streams the JSON object
/// of `gvcover eval --json`, [`Report::table`] is the readable form. It borrows the scenario and
/// the evaluation and holds only the gradients besides.
#[derive(Debug, Clone)]
pub struct Report<'a> {
    scenario: &'a Scenario,
    evaluation: &'a Evaluation,
    gradients: Option<Vec<GradientEntry>>,
    geometry: Geometry,
    /// With failures ([`Report::with_failures`]): the scenario's index of each agent reported.
    alive: Option<Vec<usize>>,
    failed: Vec<crate::FailedAgent>,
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
    #[cfg(test)]
    tests::RINGS.with(|n| n.set(n.get() + 1));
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

/// The first non-finite coordinate of `coords` with its position, if any.
fn first_non_finite<'c>(
    coords: impl IntoIterator<Item = &'c Coord<f64>>,
) -> Option<(usize, usize, f64)> {
    coords.into_iter().enumerate().find_map(|(k, p)| {
        if !p.x.is_finite() {
            Some((k, 0, p.x))
        } else if !p.y.is_finite() {
            Some((k, 1, p.y))
        } else {
            None
        }
    })
}

/// Checks that a footprint flattens to finite points: its closed form is finite (the flattened
/// points of a finite conic are), or its stored ring is.
fn check_footprint(field: &str, footprint: &Footprint) -> Result<(), ReportError> {
    let values: Vec<f64> = match footprint {
        Footprint::Empty => Vec::new(),
        Footprint::Disk { center, radius_m } => vec![center.x, center.y, *radius_m],
        Footprint::Ellipse(e) => vec![e.center.x, e.center.y, e.a, e.b, e.angle_rad],
        Footprint::Ring(points) => {
            return match first_non_finite(points) {
                Some((k, c, value)) => Err(ReportError::NonFinite {
                    field: format!("{field}[{k}][{c}]"),
                    value,
                }),
                None => Ok(()),
            };
        }
    };
    for value in values {
        finite(|| field.to_owned(), value)?;
    }
    Ok(())
}

impl<'a> Report<'a> {
    /// The report of `evaluation`, the evaluation of `scenario`, with [`Geometry::All`] and no
    /// gradients. Checks every number the table and the JSON print besides the geometry and
    /// the gradients; builds nothing.
    pub fn new(scenario: &'a Scenario, evaluation: &'a Evaluation) -> Result<Self, ReportError> {
        let e = evaluation;
        for (name, value) in [
            ("region_area", e.region_area),
            ("region_measure", e.region_measure),
            ("H", e.h),
            ("coverage", e.coverage),
            ("quality_ratio", e.quality_ratio),
            ("neutral_measure", e.neutral_measure),
        ] {
            finite(|| name.to_owned(), value)?;
        }
        for (t, tie) in e.ties.iter().enumerate() {
            finite(|| format!("ties[{t}].quality"), tie.quality)?;
            finite(|| format!("ties[{t}].measure"), tie.measure)?;
        }
        for (i, a) in e.agents.iter().enumerate() {
            if let Some(q) = a.quality {
                finite(|| format!("agents[{i}].quality"), q)?;
            }
            finite(|| format!("agents[{i}].cell_measure"), a.cell_measure)?;
            finite(|| format!("agents[{i}].covered_measure"), a.covered_measure)?;
        }
        Ok(Self {
            scenario,
            evaluation,
            gradients: None,
            geometry: Geometry::default(),
            alive: None,
            failed: Vec::new(),
        })
    }

    /// The report of a run's survivors: entry `k` is the scenario's agent `alive[k]` (so are the
    /// tie indices), and `failed` lists the others.
    pub fn with_failures(mut self, alive: &[usize], failed: &[crate::FailedAgent]) -> Self {
        self.alive = Some(alive.to_vec());
        self.failed = failed.to_vec();
        self
    }

    /// The scenario's index of the report's agent `k` (itself without failures).
    fn original(&self, k: usize) -> usize {
        self.alive
            .as_ref()
            .and_then(|alive| alive.get(k).copied())
            .unwrap_or(k)
    }

    /// The report with each agent's gradient (one entry per agent, in order).
    pub fn with_gradients(mut self, gradients: Vec<GradientEntry>) -> Result<Self, ReportError> {
        for (i, g) in gradients.iter().enumerate() {
            for (name, value) in g.components() {
                finite(|| format!("agents[{i}].gradient.{name}"), value)?;
            }
        }
        self.gradients = Some(gradients);
        Ok(self)
    }

    /// The report with `geometry` in each agent's JSON entry.
    pub fn with_geometry(mut self, geometry: Geometry) -> Self {
        self.geometry = geometry;
        self
    }

    /// What each agent's JSON entry holds besides its numbers.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    /// The evaluation reported.
    pub fn evaluation(&self) -> &'a Evaluation {
        self.evaluation
    }

    /// Agent `index`'s JSON entry, with the rings of the report's [`Geometry`] flattened now;
    /// `None` past the last agent.
    pub fn agent(&self, index: usize) -> Option<Result<AgentEntry, ReportError>> {
        let a = self.evaluation.agents.get(index)?;
        let i = index;
        let tol = &self.evaluation.tolerance;
        let entry = || -> Result<AgentEntry, ReportError> {
            let (footprint, guaranteed_footprint) = if self.geometry.footprints() {
                (
                    Some(points(
                        &format!("agents[{i}].footprint"),
                        &a.footprint.ring(tol),
                    )?),
                    Some(points(
                        &format!("agents[{i}].guaranteed_footprint"),
                        &a.guaranteed_footprint.ring(tol),
                    )?),
                )
            } else {
                (None, None)
            };
            let cell = if self.geometry.cells() {
                Some(geojson_multipolygon(&format!("agents[{i}].cell"), &a.cell)?)
            } else {
                None
            };
            Ok(AgentEntry {
                index: self.original(i),
                quality: a.quality,
                footprint,
                guaranteed_footprint,
                cell,
                cell_measure: a.cell_measure,
                covered_measure: a.covered_measure,
                gradient: self.gradients.as_ref().and_then(|g| g.get(i).copied()),
                focal_mm: match (self.scenario.optics(), self.scenario.swarm()) {
                    (Some(o), crate::Swarm::Ptz { agents, .. }) => {
                        agents.get(i).map(|a| o.focal_mm(a.pose.half_fov_rad))
                    }
                    _ => None,
                },
            })
        };
        Some(entry())
    }

    /// Checks the geometry [`Report::write_json`] will write, without flattening anything.
    fn check_geometry(&self) -> Result<(), ReportError> {
        for (i, a) in self.evaluation.agents.iter().enumerate() {
            if self.geometry.footprints() {
                check_footprint(&format!("agents[{i}].footprint"), &a.footprint)?;
                check_footprint(
                    &format!("agents[{i}].guaranteed_footprint"),
                    &a.guaranteed_footprint,
                )?;
            }
            if self.geometry.cells() {
                for (k, poly) in a.cell.0.iter().enumerate() {
                    let rings = std::iter::once(poly.exterior()).chain(poly.interiors());
                    for (r, ring) in rings.enumerate() {
                        if let Some((v, c, value)) = first_non_finite(&ring.0) {
                            return Err(ReportError::NonFinite {
                                field: format!("agents[{i}].cell[{k}][{r}][{v}][{c}]"),
                                value,
                            });
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Writes the report as one JSON object on one line (no final newline) to `out`, agent by
    /// agent: at most one agent's rings are in memory at a time. Wrap an unbuffered writer in a
    /// [`std::io::BufWriter`]. Everything is checked before the first byte is written, so an error
    /// leaves nothing written unless the writer itself fails.
    pub fn write_json<W: Write>(&self, out: W) -> Result<(), ReportError> {
        self.check_geometry()?;
        serde_json::to_writer(out, self).map_err(|e| {
            if e.is_io() {
                ReportError::Write(io::Error::from(e))
            } else {
                ReportError::Json(e)
            }
        })
    }

    /// The report as one JSON object on one line: [`Report::write_json`] into a string.
    pub fn to_json(&self) -> Result<String, ReportError> {
        let mut bytes = Vec::new();
        self.write_json(&mut bytes)?;
        String::from_utf8(bytes).map_err(|e| ReportError::Json(serde_json::Error::custom(e)))
    }

    /// The report as a readable table (no geometry, no gradients).
    pub fn table(&self) -> Table<'_> {
        Table {
            scenario: self.scenario,
            evaluation: self.evaluation,
        }
    }
}

/// The JSON object, in the order of the format's keys.
impl Serialize for Report<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let e = self.evaluation;
        let swarm = self.scenario.swarm();
        let ties: Vec<TieEntry> = e
            .ties
            .iter()
            .map(|t| TieEntry {
                agents: t.agents.iter().map(|&i| self.original(i)).collect(),
                quality: t.quality,
                measure: t.measure,
            })
            .collect();
        let fields = if self.failed.is_empty() { 11 } else { 12 };
        let mut s = serializer.serialize_struct("Report", fields)?;
        s.serialize_field("scenario", self.scenario.name())?;
        s.serialize_field("sensor", crate::scenario::sensor_name(swarm))?;
        s.serialize_field("partition", crate::scenario::partition_name(swarm))?;
        s.serialize_field("region_area", &e.region_area)?;
        s.serialize_field("region_measure", &e.region_measure)?;
        s.serialize_field("H", &e.h)?;
        s.serialize_field("coverage", &e.coverage)?;
        s.serialize_field("quality_ratio", &e.quality_ratio)?;
        s.serialize_field("neutral_measure", &e.neutral_measure)?;
        s.serialize_field("ties", &ties)?;
        s.serialize_field("agents", &Agents(self))?;
        if !self.failed.is_empty() {
            s.serialize_field("failed", &self.failed)?;
        }
        s.end()
    }
}

/// The agents' entries, each built as it is written.
struct Agents<'r, 'a>(&'r Report<'a>);

impl Serialize for Agents<'_, '_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let n = self.0.evaluation.agents.len();
        let mut seq = serializer.serialize_seq(Some(n))?;
        for i in 0..n {
            match self.0.agent(i) {
                Some(Ok(entry)) => seq.serialize_element(&entry)?,
                Some(Err(e)) => return Err(S::Error::custom(e)),
                None => break,
            }
        }
        seq.end()
    }
}

/// The readable form of a [`Report`] (see [`Report::table`]): the evaluation's numbers only.
#[derive(Debug, Clone, Copy)]
pub struct Table<'a> {
    scenario: &'a Scenario,
    evaluation: &'a Evaluation,
}

impl fmt::Display for Table<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = self.evaluation;
        let swarm = self.scenario.swarm();
        writeln!(f, "scenario         {}", self.scenario.name())?;
        writeln!(
            f,
            "sensor           {} (partition: {})",
            crate::scenario::sensor_name(swarm),
            crate::scenario::partition_name(swarm)
        )?;
        writeln!(f, "region area      {:.6} m²", e.region_area)?;
        writeln!(f, "region measure   {:.6}", e.region_measure)?;
        writeln!(f, "H                {:.6}", e.h)?;
        writeln!(f, "coverage         {:.2} %", 100.0 * e.coverage)?;
        writeln!(f, "quality ratio    {:.2} %", 100.0 * e.quality_ratio)?;
        writeln!(f, "neutral measure  {:.6}", e.neutral_measure)?;
        writeln!(f)?;
        writeln!(
            f,
            "{:>5}  {:>10}  {:>14}  {:>15}",
            "agent", "quality", "cell measure", "covered measure"
        )?;
        for (index, a) in e.agents.iter().enumerate() {
            let q = a
                .quality
                .map_or_else(|| "-".to_string(), |q| format!("{q:.6}"));
            writeln!(
                f,
                "{:>5}  {:>10}  {:>14.6}  {:>15.6}",
                index, q, a.cell_measure, a.covered_measure
            )?;
        }
        writeln!(f)?;
        if e.ties.is_empty() {
            writeln!(f, "ties             none")?;
        } else {
            writeln!(
                f,
                "{:<16}  {:>10}  {:>14}",
                "tie agents", "quality", "measure"
            )?;
            for t in &e.ties {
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
    use std::cell::Cell;
    use std::path::Path;

    thread_local! {
        /// Rings flattened or converted for a report on this thread ([`points`] counts them).
        pub(super) static RINGS: Cell<usize> = const { Cell::new(0) };
    }

    fn rings() -> usize {
        RINGS.with(Cell::get)
    }

    fn shipped(name: &str) -> Scenario {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/scenarios")
            .join(name);
        Scenario::load(&path).expect("a shipped scenario")
    }

    #[test]
    fn the_table_builds_no_ring_and_the_json_builds_only_what_its_geometry_asks() {
        for name in ["gv-square.toml", "planning-square.toml"] {
            let s = shipped(name);
            let e = crate::evaluate(&s).expect("evaluates");
            let n = e.agents.len();
            let report = Report::new(&s, &e).expect("finite");
            let before = rings();
            let table = report.table().to_string();
            assert!(table.contains("H  "), "{table}");
            assert_eq!(rings(), before, "{name}: the table flattened a ring");
            let json_rings = |g: Geometry| {
                let r = report.clone().with_geometry(g);
                let start = rings();
                let text = r.to_json().expect("writes");
                (rings() - start, text)
            };
            let (none, text) = json_rings(Geometry::None);
            assert_eq!(none, 0, "{name}: --geometry none flattened a ring");
            let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
            for a in v["agents"].as_array().expect("agents") {
                for key in ["footprint", "guaranteed_footprint", "cell"] {
                    assert!(a.get(key).is_none(), "{name}: {key} with --geometry none");
                }
                assert!(a["cell_measure"].is_f64());
            }
            let (footprints, text) = json_rings(Geometry::Footprints);
            assert_eq!(footprints, 2 * n, "{name}: two rings per agent");
            let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
            assert!(v["agents"][0].get("cell").is_none());
            assert!(v["agents"][0]["footprint"].is_array());
            let (all, text) = json_rings(Geometry::All);
            assert!(all > 2 * n, "{name}: the cells' rings too");
            let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
            assert!(v["agents"][0]["cell"].is_array());
        }
    }

    #[test]
    fn json_numbers_read_back_bit_for_bit() {
        let s = shipped("planning-square.toml");
        let e = crate::evaluate(&s).expect("evaluates");
        let g = crate::gradients_with(&s, &e).expect("gradients");
        let report = Report::new(&s, &e)
            .and_then(|r| r.with_gradients(g.clone()))
            .expect("finite");
        let text = report.to_json().expect("writes");
        // Every number after `"key":`, parsed by Rust's correctly rounded parser (serde_json's
        // default parser may miss the last bit; it has a `float_roundtrip` feature for that).
        let numbers = |key: &str| -> Vec<u64> {
            text.match_indices(&format!("\"{key}\":"))
                .map(|(at, m)| {
                    let rest = &text[at + m.len()..];
                    let end = rest.find([',', '}', ']']).expect("a number ends");
                    rest[..end].parse::<f64>().expect("a number").to_bits()
                })
                .collect()
        };
        assert_eq!(numbers("H"), [e.h.to_bits()]);
        assert_eq!(numbers("coverage"), [e.coverage.to_bits()]);
        let cells: Vec<u64> = e.agents.iter().map(|a| a.cell_measure.to_bits()).collect();
        assert_eq!(numbers("cell_measure"), cells);
        let zooms: Vec<u64> = g
            .iter()
            .map(|g| match *g {
                GradientEntry::Ptz { zoom, .. } => zoom.to_bits(),
                GradientEntry::Disk { .. } => panic!("a PTZ gradient"),
            })
            .collect();
        assert_eq!(numbers("zoom"), zooms);
        // Shortest round-trip forms, negative zero kept (it reads back as -0.0).
        let values = [0.1, -0.0, 1e-300, 2.5e20, 1.0, 1.0 / 3.0, f64::MIN_POSITIVE];
        for v in values {
            let text = serde_json::to_string(&v).expect("JSON");
            assert_eq!(
                text.parse::<f64>().map(f64::to_bits),
                Ok(v.to_bits()),
                "{text}"
            );
            // No longer than the shortest round-trip form Rust itself prints (plus `.0`).
            assert!(
                text.len() <= format!("{v:e}").len().max(format!("{v}").len()) + 2,
                "{text}"
            );
        }
        assert_eq!(serde_json::to_string(&-0.0).expect("JSON"), "-0.0");
        assert_eq!(serde_json::to_string(&0.1).expect("JSON"), "0.1");
    }

    #[test]
    fn a_failing_writer_is_a_write_error() {
        struct Full;
        impl Write for Full {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::new(io::ErrorKind::BrokenPipe, "closed"))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let s = shipped("gv-square.toml");
        let e = crate::evaluate(&s).expect("evaluates");
        let err = Report::new(&s, &e)
            .expect("finite")
            .write_json(Full)
            .expect_err("the writer fails");
        match err {
            ReportError::Write(io) => assert_eq!(io.kind(), io::ErrorKind::BrokenPipe),
            other => panic!("not a write error: {other:?}"),
        }
    }

    #[test]
    fn a_non_finite_cell_vertex_is_found_before_anything_is_written() {
        let s = shipped("gv-square.toml");
        let mut e = crate::evaluate(&s).expect("evaluates");
        e.agents[2].cell.0[0].exterior_mut(|r| r.0[1].y = f64::INFINITY);
        let report = Report::new(&s, &e).expect("the scalars are finite");
        let mut out = Vec::new();
        let err = report.write_json(&mut out).expect_err("non-finite");
        assert!(out.is_empty(), "nothing written");
        assert_eq!(
            err.to_string(),
            "the evaluation produced a non-finite number: agents[2].cell[0][0][1][1] = inf"
        );
        // Without the cells in the report it is not read.
        assert!(report.with_geometry(Geometry::Footprints).to_json().is_ok());
    }

    #[test]
    fn geometry_names_parse_and_print() {
        for g in [Geometry::None, Geometry::Footprints, Geometry::All] {
            assert_eq!(g.name().parse::<Geometry>(), Ok(g));
            assert_eq!(g.to_string(), g.name());
        }
        assert_eq!(Geometry::default(), Geometry::All);
        assert_eq!(
            "cells"
                .parse::<Geometry>()
                .expect_err("unknown")
                .to_string(),
            "unknown geometry `cells`: expected none, footprints or all"
        );
    }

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
