//! `gvcover export`: a scenario's or a run's planned swarm as files a ground station or a GIS
//! reads (issue 16; docs/missions.md).
//!
//! The input is a run directory (its `final.toml`, and for `--trajectory` its `trajectory.csv`)
//! or a scenario file (its agents as given). The scenario must be geographic (`region.geojson` or
//! `region.origin_lonlat`) with PTZ agents. Every check (the frame, the separation of the end
//! stations and of the legs, the no-fly zones) runs before anything is written; each file is
//! written under a temporary name and renamed, so a refused or failed export leaves no file.

use std::path::{Path, PathBuf};

use gvcover_geometry::{Coord, MultiPolygon, Polygon, boolean};
use gvcover_mission::{
    AgentMission, MapFeature, Mission, Shape, Station, check, coverage_geojson, coverage_kml,
    qgc_plan, waypoints,
};
use serde_json::{Map, Value, json};
use thiserror::Error;

use crate::output::write_file;
use crate::{Scenario, ScenarioError, Swarm};

/// The cruise speed the legs are checked at when `[control.limits]` gives none, m/s.
pub const DEFAULT_SPEED_M_S: f64 = 5.0;
/// The climb rate of the take-off when `[control.limits]` gives none, m/s.
pub const DEFAULT_CLIMB_M_S: f64 = 2.0;

/// What `gvcover export --format` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// `coverage.geojson`.
    GeoJson,
    /// `uav-<i>.plan` per agent.
    QgcPlan,
    /// `uav-<i>.waypoints` per agent.
    Waypoints,
    /// `coverage.kml`.
    Kml,
}

/// Settings of an export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// The format.
    pub format: ExportFormat,
    /// The output directory (created if missing).
    pub out_dir: PathBuf,
    /// Hold time at the last station, seconds.
    pub hold_s: f64,
    /// Write the planned path, every `k`-th step of the run, instead of the end pose only.
    pub trajectory_every: Option<u64>,
    /// The margin added to the sum of two UAVs' horizontal uncertainties, metres.
    pub min_separation_m: f64,
}

/// Why an export failed.
#[derive(Debug, Error)]
pub enum ExportError {
    /// The scenario (or the run's `final.toml`) is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The input cannot be exported as asked. Remedy: as the message says.
    #[error("{file}: {message}")]
    Input {
        /// The input.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A check refused the mission (two UAVs too close, a leg into a no-fly zone).
    #[error("{file}: refusing to export: {source}")]
    Check {
        /// The input.
        file: PathBuf,
        /// The failed check.
        #[source]
        source: gvcover_mission::CheckError,
    },
    /// The evaluation failed (a bug or an agent state outside the model).
    #[error("{file}: cannot evaluate the swarm: {message}")]
    Evaluate {
        /// The input.
        file: PathBuf,
        /// Why.
        message: String,
    },
    /// Writing an output failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

impl ExportError {
    /// Whether the error is the user's input (exit 2) rather than a failure (exit 1).
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            ExportError::Scenario(_) | ExportError::Input { .. } | ExportError::Check { .. }
        )
    }
}

fn input(file: &Path, message: impl Into<String>) -> ExportError {
    ExportError::Input {
        file: file.to_path_buf(),
        message: message.into(),
    }
}

fn station(a: &gvcover_partition::PtzAgent, focal: Option<f64>) -> Station {
    let p = &a.pose;
    Station {
        q: p.q,
        z_m: p.z_m,
        pan_rad: p.pan_rad,
        tilt_rad: p.tilt_rad,
        half_fov_rad: p.half_fov_rad,
        focal_mm: focal,
    }
}

/// The stations of every `every`-th step of `trajectory.csv`, per agent, ending at the last row.
fn trajectory_stations(
    csv: &str,
    file: &Path,
    agents: usize,
    every: u64,
) -> Result<Vec<Vec<Station>>, ExportError> {
    let mut times: Vec<f64> = Vec::new();
    let mut rows: Vec<(usize, usize, Station)> = Vec::new();
    for (n, line) in csv.lines().enumerate().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .take(8)
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|e| input(file, format!("line {}: {e}", n + 1)))?;
        if f.len() < 8 || !(f[1] >= 0.0) || f[1] as usize >= agents {
            return Err(input(
                file,
                format!("line {}: not a trajectory row for {agents} agents", n + 1),
            ));
        }
        if times.last() != Some(&f[0]) {
            times.push(f[0]);
        }
        rows.push((
            times.len() - 1,
            f[1] as usize,
            Station {
                q: Coord { x: f[2], y: f[3] },
                z_m: f[4],
                pan_rad: f[5].to_radians(),
                tilt_rad: f[6].to_radians(),
                half_fov_rad: f[7].to_radians(),
                focal_mm: None,
            },
        ));
    }
    let last = times.len().saturating_sub(1);
    let mut out = vec![Vec::new(); agents];
    for (k, i, s) in rows {
        if (k as u64).is_multiple_of(every) || k == last {
            out[i].push(s);
        }
    }
    if out.iter().any(Vec::is_empty) {
        return Err(input(file, "has no rows for some agents"));
    }
    Ok(out)
}

fn polygons(p: &Polygon<f64>) -> MultiPolygon<f64> {
    MultiPolygon(vec![p.clone()])
}

fn ring_polygon(ring: Vec<Coord<f64>>) -> MultiPolygon<f64> {
    if ring.len() < 3 {
        return MultiPolygon(vec![]);
    }
    MultiPolygon(vec![Polygon::new(
        gvcover_geometry::LineString(ring),
        vec![],
    )])
}

/// Exports `input` (module docs); returns the files written.
pub fn export(input_path: &Path, options: &ExportOptions) -> Result<Vec<PathBuf>, ExportError> {
    let is_run = input_path.is_dir();
    let file = if is_run {
        input_path.join("final.toml")
    } else {
        input_path.to_path_buf()
    };
    if options.trajectory_every.is_some() && !is_run {
        return Err(input(
            input_path,
            "--trajectory needs a run directory (gvcover run … --out DIR), which has trajectory.csv",
        ));
    }
    if options.trajectory_every == Some(0) {
        return Err(input(
            input_path,
            "--trajectory takes a step count of at least 1",
        ));
    }
    if !(options.hold_s >= 0.0 && options.hold_s.is_finite()) {
        return Err(input(
            input_path,
            format!(
                "--hold-s must be a non-negative number of seconds, got {}",
                options.hold_s
            ),
        ));
    }
    if !(options.min_separation_m >= 0.0 && options.min_separation_m.is_finite()) {
        return Err(input(
            input_path,
            format!(
                "--min-separation-m must be a non-negative number of metres, got {}",
                options.min_separation_m
            ),
        ));
    }
    let scenario = Scenario::load(&file)?;
    let Some(frame) = scenario.geo_frame().copied() else {
        return Err(input(
            &file,
            "has no geographic frame: give region.geojson, or region.origin_lonlat for a region in metres",
        ));
    };
    let Swarm::Ptz { agents, .. } = scenario.swarm() else {
        return Err(input(
            &file,
            "exports PTZ swarms (sensor.kind = \"ptz\"); disk sensors have no altitude or camera",
        ));
    };
    // A run's planned path per agent of final.toml: trajectory.csv's rows of every k-th step
    // (with --trajectory) or of its first and last step only. A run with failures has rows for
    // its failed agents too (summary.json names them); final.toml holds the survivors.
    // The files are named by the agents' indices in the run's scenario (`uav-<i>`), failed
    // agents skipped.
    let failed = if is_run {
        crate::rundir::read_failed(input_path).map_err(|e| input(input_path, e.to_string()))?
    } else {
        Vec::new()
    };
    let ids = crate::rundir::survivors(agents.len() + failed.len(), &failed);
    let run_paths = if is_run {
        let csv_path = input_path.join("trajectory.csv");
        match std::fs::read_to_string(&csv_path) {
            Ok(csv) => {
                let every = options.trajectory_every.unwrap_or(u64::MAX);
                let mut all =
                    trajectory_stations(&csv, &csv_path, ids.len() + failed.len(), every)?;
                Some(
                    ids.iter()
                        .map(|&i| std::mem::take(&mut all[i]))
                        .collect::<Vec<_>>(),
                )
            }
            // Without --trajectory a directory holding only a final.toml is exported like a
            // scenario: each UAV takes off below its station.
            Err(e)
                if e.kind() == std::io::ErrorKind::NotFound
                    && options.trajectory_every.is_none() =>
            {
                None
            }
            Err(e) => return Err(input(&csv_path, format!("cannot read: {e}"))),
        }
    } else {
        None
    };
    let focal = |half_fov_rad: f64| scenario.optics().map(|o| o.focal_mm(half_fov_rad));
    // Each UAV takes off below where the run started (the launch grid of a launched run), or
    // below its first station for a scenario.
    let (paths, launches): (Vec<Vec<Station>>, Vec<Option<Coord<f64>>>) =
        match (options.trajectory_every, run_paths) {
            (Some(_), Some(mut paths)) => {
                for s in paths.iter_mut().flatten() {
                    s.focal_mm = focal(s.half_fov_rad);
                }
                let launches = paths.iter().map(|p| p.first().map(|s| s.q)).collect();
                (paths, launches)
            }
            (_, run_paths) => {
                let stations = agents
                    .iter()
                    .map(|a| vec![station(a, focal(a.pose.half_fov_rad))])
                    .collect();
                let launches = match run_paths {
                    Some(p) => p.iter().map(|p| p.first().map(|s| s.q)).collect(),
                    None => vec![None; agents.len()],
                };
                (stations, launches)
            }
        };
    let limits = scenario.control().map(crate::ControlSpec::limits);
    let speed = limits
        .map(|l| l.horizontal_speed_m_s)
        .filter(|v| v.is_finite())
        .unwrap_or(DEFAULT_SPEED_M_S);
    let climb = limits
        .map(|l| l.climb_m_s)
        .filter(|v| v.is_finite())
        .unwrap_or(DEFAULT_CLIMB_M_S);
    let region = scenario.region();
    let polygon = region.polygon();
    let mission = Mission {
        frame,
        outer: region.outer().to_vec(),
        holes: polygon
            .interiors()
            .iter()
            .map(|h| h.0[..h.0.len().saturating_sub(1)].to_vec())
            .collect(),
        agents: agents
            .iter()
            .zip(paths.into_iter().zip(launches))
            .zip(&ids)
            .map(|((a, (stations, launch)), &i)| AgentMission {
                agent: i,
                launch: launch.unwrap_or(a.pose.q),
                stations,
                horizontal_m: a.uncertainty.horizontal_m,
                vertical_m: a.uncertainty.vertical_m,
            })
            .collect(),
        hold_s: options.hold_s,
        speed_m_s: speed,
        climb_m_s: climb,
    };
    check(&mission, options.min_separation_m).map_err(|source| ExportError::Check {
        file: file.clone(),
        source,
    })?;

    let mut contents: Vec<(String, Vec<u8>)> = Vec::new();
    let json_text = |v: &Value| -> Vec<u8> {
        let mut s = serde_json::to_string_pretty(v).unwrap_or_default();
        s.push('\n');
        s.into_bytes()
    };
    match options.format {
        ExportFormat::QgcPlan => {
            for a in &mission.agents {
                contents.push((
                    format!("uav-{}.plan", a.agent),
                    json_text(&qgc_plan(&mission, a)),
                ));
            }
        }
        ExportFormat::Waypoints => {
            for a in &mission.agents {
                contents.push((
                    format!("uav-{}.waypoints", a.agent),
                    waypoints(&mission, a).into_bytes(),
                ));
            }
        }
        ExportFormat::GeoJson | ExportFormat::Kml => {
            let evaluation = crate::evaluate(&scenario).map_err(|e| ExportError::Evaluate {
                file: file.clone(),
                message: e.to_string(),
            })?;
            let features = map_features(&scenario, &evaluation, &ids);
            if options.format == ExportFormat::GeoJson {
                let mut props = Map::new();
                props.insert("scenario".into(), json!(scenario.name()));
                props.insert("origin_lonlat".into(), json!(frame.origin_lonlat()));
                props.insert("H".into(), json!(evaluation.h));
                props.insert("coverage".into(), json!(evaluation.coverage));
                props.insert("quality_ratio".into(), json!(evaluation.quality_ratio));
                props.insert("region_area_m2".into(), json!(evaluation.region_area));
                props.insert("region_measure".into(), json!(evaluation.region_measure));
                props.insert("neutral_measure".into(), json!(evaluation.neutral_measure));
                contents.push((
                    "coverage.geojson".into(),
                    json_text(&coverage_geojson(&frame, &features, props)),
                ));
            } else {
                contents.push((
                    "coverage.kml".into(),
                    coverage_kml(&frame, scenario.name(), &features).into_bytes(),
                ));
            }
        }
    }
    let dir = &options.out_dir;
    std::fs::create_dir_all(dir).map_err(|source| ExportError::Io {
        path: dir.clone(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, bytes) in contents {
        let path = write_file(dir, &name, &bytes).map_err(|source| ExportError::Io {
            path: dir.join(&name),
            source,
        })?;
        written.push(path);
    }
    Ok(written)
}

/// The features of `coverage.geojson` and `coverage.kml`: region, holes, per agent its cell,
/// footprint, guaranteed footprint and position, the ties and the neutral zone. The scenario's
/// agent `i` is numbered `ids[i]` (its index in the run, which failed agents leave out).
fn map_features(
    scenario: &Scenario,
    e: &gvcover_partition::Evaluation,
    ids: &[usize],
) -> Vec<MapFeature> {
    let id = |i: usize| ids.get(i).copied().unwrap_or(i);
    let region = scenario.region();
    let tol = &e.tolerance;
    let area = |mp: &MultiPolygon<f64>| boolean::multi_area(mp);
    let feature =
        |kind: &str, agent: Option<usize>, shape: Shape, props: Vec<(&str, Value)>| MapFeature {
            kind: kind.into(),
            agent,
            shape,
            properties: props.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
        };
    let mut out = Vec::new();
    let outer = Polygon::new(region.polygon().exterior().clone(), vec![]);
    out.push(feature(
        "region",
        None,
        Shape::Polygons(polygons(region.polygon())),
        vec![
            ("area_m2", json!(e.region_area)),
            ("measure", json!(e.region_measure)),
        ],
    ));
    let _ = outer;
    for (k, h) in region.polygon().interiors().iter().enumerate() {
        let mp = MultiPolygon(vec![Polygon::new(h.clone(), vec![])]);
        out.push(feature(
            "hole",
            None,
            Shape::Polygons(mp.clone()),
            vec![
                ("hole", json!(k)),
                ("area_m2", json!(area(&mp))),
                ("no_fly", json!(true)),
            ],
        ));
    }
    let Swarm::Ptz { agents, .. } = scenario.swarm() else {
        return out;
    };
    let mut covered: Vec<Polygon<f64>> = Vec::new();
    for (i, (a, r)) in agents.iter().zip(&e.agents).enumerate() {
        out.push(feature(
            "cell",
            Some(id(i)),
            Shape::Polygons(r.cell.clone()),
            vec![
                ("area_m2", json!(area(&r.cell))),
                ("measure", json!(r.cell_measure)),
                ("quality", json!(r.quality)),
            ],
        ));
        covered.extend(r.cell.0.iter().cloned());
        let fp = ring_polygon(r.footprint.ring(tol));
        out.push(feature(
            "footprint",
            Some(id(i)),
            Shape::Polygons(fp.clone()),
            vec![("area_m2", json!(area(&fp)))],
        ));
        let gf = ring_polygon(r.guaranteed_footprint.ring(tol));
        out.push(feature(
            "guaranteed_footprint",
            Some(id(i)),
            Shape::Polygons(gf.clone()),
            vec![("area_m2", json!(area(&gf)))],
        ));
        let p = &a.pose;
        out.push(feature(
            "position",
            Some(id(i)),
            Shape::Point { q: p.q, z_m: p.z_m },
            vec![
                ("x_m", json!(p.q.x)),
                ("y_m", json!(p.q.y)),
                ("altitude_m", json!(p.z_m)),
                ("pan_deg", json!(p.pan_rad.to_degrees())),
                ("tilt_deg", json!(p.tilt_rad.to_degrees())),
                ("half_fov_deg", json!(p.half_fov_rad.to_degrees())),
                (
                    "focal_mm",
                    json!(scenario.optics().map(|o| o.focal_mm(p.half_fov_rad))),
                ),
                (
                    "horizontal_uncertainty_m",
                    json!(a.uncertainty.horizontal_m),
                ),
                ("vertical_uncertainty_m", json!(a.uncertainty.vertical_m)),
            ],
        ));
    }
    for (k, t) in e.ties.iter().enumerate() {
        covered.extend(t.region.0.iter().cloned());
        out.push(feature(
            "tie",
            None,
            Shape::Polygons(t.region.clone()),
            vec![
                ("tie", json!(k)),
                (
                    "agents",
                    json!(t.agents.iter().map(|&a| id(a)).collect::<Vec<_>>()),
                ),
                ("quality", json!(t.quality)),
                ("area_m2", json!(area(&t.region))),
                ("measure", json!(t.measure)),
            ],
        ));
    }
    let neutral = boolean::difference(region.multi_polygon(), &boolean::union_all(covered.iter()));
    out.push(feature(
        "neutral",
        None,
        Shape::Polygons(neutral.clone()),
        vec![
            ("area_m2", json!(area(&neutral))),
            ("measure", json!(e.neutral_measure)),
        ],
    ));
    out
}
