//! From the file's raw tables to a typed [`Scenario`], collecting every problem on the way.
//!
//! Each check reports into a [`Checker`] and carries on, so that one run lists all the problems of
//! a file. A part that has problems yields `None`, and checks that need it are skipped (an agent's
//! altitude is not compared with an altitude range that is itself invalid).

use std::ops::Range;
use std::path::{Path, PathBuf};

mod geo;
mod launch;
mod maps;

use gvcover_geometry::{Coord, Density, Gaussian, Region, RegionError, RingName};
use gvcover_partition::{DiskPartitionKind, PtzAgent};
use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, Uncertainty, check_pose,
};
use gvcover_vehicle::nalgebra::{Matrix3, Vector3};
use gvcover_vehicle::{TrackerConfig, TrackingGains};
use toml::Spanned;

use crate::control::whole_steps;
use crate::format::{
    DensityKind, GainScaleKind, LawKind, ModelChoice, Num, NumList, OverlapKind, PartitionKind,
    RawAgent, RawControl, RawDensity, RawPartition, RawRegion, RawScenario, RawSensor,
    RawUncertainty, RawVehicle, SensorKind,
};
use crate::problem::{Problem, Source};
use crate::scenario::{DegreeLimits, MAX_AGENTS, MAX_LENGTH_M};
use crate::{ControlLaw, ControlSpec, GainScale, Gains, MotionLimits, Scenario, Swarm};

/// Validates a parsed file.
pub(crate) fn validate(
    raw: RawScenario,
    source: &Source<'_>,
    file: &Path,
) -> Result<Scenario, Vec<Problem>> {
    let mut raw = raw;
    let mut c = Checker {
        source,
        problems: Vec::new(),
        dir: file.parent().map(Path::to_path_buf).unwrap_or_default(),
    };

    let name = match &raw.name {
        None => {
            c.report(
                "name",
                None,
                None,
                "is required: give the scenario a name, e.g. name = \"planning-square\"",
            );
            None
        }
        Some(n) if n.get_ref().trim().is_empty() => {
            c.report(
                "name",
                Some(n.span()),
                Some(format!("{:?}", n.get_ref())),
                "must not be empty",
            );
            None
        }
        Some(n) => Some(n.get_ref().clone()),
    };
    let description = raw.description.as_ref().map(|d| d.get_ref().clone());
    let (region, frame) = match c.region(raw.region.as_ref()) {
        Some((r, f)) => (Some(r), f),
        None => (None, None),
    };
    if let Some(list) = raw.agents.as_mut() {
        c.lonlat_agents(list.get_mut(), frame.as_ref());
    }
    let density = c.density(raw.density.as_ref(), region.as_ref(), frame.as_ref());
    let optics = c.camera(raw.sensor.as_ref());
    let sensor = c.sensor(raw.sensor.as_ref(), optics.as_ref());
    let kind = sensor.as_ref().map(|s| s.kind());
    let uncertainty = c.uncertainty(
        "uncertainty",
        raw.uncertainty.as_ref(),
        kind,
        Uncertainty::default(),
    );
    let partition = c.partition(raw.partition.as_ref(), kind);
    // Take-off (issue 16): agents placed around a launch point (validate/launch.rs).
    c.launch(
        &launch::LaunchFields {
            launch: raw.launch.as_ref(),
            launch_lonlat: raw.launch_lonlat.as_ref(),
            margin: raw.launch_margin_m.as_ref(),
            agents_csv: raw.agents_csv.is_some(),
        },
        raw.agents.as_mut(),
        region.as_ref(),
        frame.as_ref(),
        sensor.as_ref(),
        uncertainty,
    );
    let csv = raw
        .agents_csv
        .as_ref()
        .map(|name| CsvAgents::read(&mut c, name, raw.agents.is_some(), file));
    let agents = match &csv {
        None => c.agents(raw.agents.as_ref(), sensor.as_ref(), uncertainty),
        Some(csv) => csv.as_ref().and_then(|csv| {
            csv.check(&mut c, |k| {
                k.agents(Some(&csv.list), sensor.as_ref(), uncertainty)
            })
        }),
    };
    let control = raw.control.as_ref().and_then(|t| c.control(t, kind));
    let vehicle = match &raw.vehicle {
        None => Some(None),
        Some(t) => c.vehicle(t, kind, control.as_ref()).map(Some),
    };
    // `[[events]]`: agent failures during a run (failure.rs).
    let events = crate::failure::check(
        raw.events.as_ref(),
        raw.agents.as_ref().map(|a| a.get_ref().len()),
        control.as_ref(),
        raw.vehicle.is_some(),
        source,
        &mut c.problems,
    );
    // `[noise]` and `[communication]` (noise.rs, communication.rs).
    let noise = crate::noise::check(
        raw.noise.as_ref(),
        control.as_ref(),
        raw.vehicle.is_some(),
        source,
        &mut c.problems,
    );
    let communication = crate::communication::check(
        raw.communication.as_ref(),
        control.as_ref(),
        source,
        &mut c.problems,
    );
    if let (Some(_), Some(Sensor::Ptz(camera, _)), Some(Agents::Ptz(agents)), Some(list)) =
        (&control, &sensor, &agents, &raw.agents)
    {
        c.altitude_room(camera, agents, list);
    }
    if let (Some(_), Some(Sensor::Ptz(camera, _)), Some(Agents::Ptz(agents)), Some(Some(csv))) =
        (&control, &sensor, &agents, &csv)
    {
        csv.check(&mut c, |k| k.altitude_room(camera, agents, &csv.list));
    }

    let Checker { problems, .. } = c;
    let Some(vehicle) = vehicle else {
        return Err(if problems.is_empty() {
            vec![internal(source)]
        } else {
            problems
        });
    };
    match (
        name,
        region,
        density,
        sensor,
        partition,
        agents,
        problems.is_empty() && events.is_some() && noise.is_some() && communication.is_some(),
    ) {
        (
            Some(name),
            Some(region),
            Some(density),
            Some(sensor),
            Some(partition),
            Some(agents),
            true,
        ) => {
            let (swarm, degree_limits) = match (sensor, agents, partition) {
                (Sensor::Ptz(camera, degrees), Agents::Ptz(agents), _) => {
                    (Swarm::Ptz { camera, agents }, Some(degrees))
                }
                (Sensor::Disk, Agents::Disk(agents), Some(partition)) => {
                    (Swarm::Disk { partition, agents }, None)
                }
                _ => return Err(vec![internal(source)]),
            };
            // `avoid_collisions` keeps disks apart; it cannot part disks that start overlapping.
            if let Some(p) = collision_start(control.as_ref(), &swarm, raw.control.as_ref(), source)
            {
                return Err(vec![p]);
            }
            Ok(Scenario {
                name,
                description,
                region,
                density,
                swarm,
                degree_limits,
                control,
                vehicle,
                events: events.unwrap_or_default(),
                noise: noise.flatten(),
                communication: communication.flatten(),
                agents_from_csv: csv.is_some(),
                frame,
                optics: optics.flatten(),
            })
        }
        _ if problems.is_empty() => Err(vec![internal(source)]),
        _ => Err(problems),
    }
}

/// Reached only if a check forgot to report why it yields nothing: a bug, but still no panic.
fn internal(source: &Source<'_>) -> Problem {
    source.problem(
        "",
        None,
        None,
        "internal error: the scenario was rejected without a reason (please report this)",
    )
}

/// The validated `[sensor]` table.
enum Sensor {
    /// The camera, and its angle limits in degrees exactly as the file gives them (agents are
    /// checked against these, so that `half_fov_deg = 35` passes `half_fov_range_deg = [15, 35]`
    /// whatever the rounding of a conversion to radians and back).
    Ptz(PtzCamera, DegreeLimits),
    Disk,
}

impl Sensor {
    fn kind(&self) -> SensorKind {
        match self {
            Sensor::Ptz(..) => SensorKind::Ptz,
            Sensor::Disk => SensorKind::Disk,
        }
    }
}

enum Agents {
    Ptz(Vec<PtzAgent>),
    Disk(Vec<DiskAgent>),
}

/// Collects problems; every check reports and carries on.
struct Checker<'s> {
    source: &'s Source<'s>,
    problems: Vec<Problem>,
    /// The scenario's directory, against which file names in it are resolved.
    dir: PathBuf,
}

/// A number as TOML writes it (`nan`, `inf`, `-inf`, shortest round-trip form otherwise).
fn num_text(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v}")
    }
}

/// A list of numbers, `[1, 2.5]`.
fn list_text(values: &[Num]) -> String {
    let parts: Vec<String> = values.iter().map(|v| num_text(*v.get_ref())).collect();
    format!("[{}]", parts.join(", "))
}

/// A ring of vertices, shortened after eight vertices.
fn ring_text(ring: &[NumList]) -> String {
    const SHOWN: usize = 8;
    let mut parts: Vec<String> = ring
        .iter()
        .take(SHOWN)
        .map(|v| list_text(v.get_ref()))
        .collect();
    if ring.len() > SHOWN {
        parts.push(format!("… ({} vertices)", ring.len()));
    }
    format!("[{}]", parts.join(", "))
}

/// Formats `[lo, hi]`.
fn interval(lo: f64, hi: f64) -> String {
    format!("[{}, {}]", num_text(lo), num_text(hi))
}

const PTZ_ONLY: &str = "applies only to ptz sensors (sensor.kind = \"ptz\")";
const DISK_ONLY: &str = "applies only to disk sensors (sensor.kind = \"disk\")";

impl Checker<'_> {
    fn report(
        &mut self,
        path: impl Into<String>,
        span: Option<Range<usize>>,
        value: Option<String>,
        message: impl Into<String>,
    ) {
        let p = self.source.problem(path, span, value, message);
        self.problems.push(p);
    }

    /// Reports a field that the sensor kind does not use.
    /// Reports `field` as not applying here. The path is formatted only then (`format_args!`):
    /// most fields are absent, and a scenario of 100,000 agents checks three per agent.
    fn forbid<T>(&mut self, path: impl std::fmt::Display, field: Option<&Spanned<T>>, why: &str) {
        if let Some(f) = field {
            self.report(path.to_string(), Some(f.span()), None, why);
        }
    }

    fn require<'a, T>(
        &mut self,
        path: &str,
        field: Option<&'a Spanned<T>>,
        at: Option<Range<usize>>,
        hint: &str,
    ) -> Option<&'a Spanned<T>> {
        if field.is_none() {
            self.report(path, at, None, format!("is required: {hint}"));
        }
        field
    }

    /// A finite number.
    fn finite(&mut self, path: &str, n: &Num) -> Option<f64> {
        let v = *n.get_ref();
        if v.is_finite() {
            Some(v)
        } else {
            self.report(
                path,
                Some(n.span()),
                Some(num_text(v)),
                "must be a finite number",
            );
            None
        }
    }

    /// A finite length or coordinate, at most [`MAX_LENGTH_M`] in magnitude.
    fn length(&mut self, path: &str, n: &Num) -> Option<f64> {
        let v = self.finite(path, n)?;
        if v.abs() > MAX_LENGTH_M {
            self.report(
                path,
                Some(n.span()),
                Some(num_text(v)),
                format!(
                    "must be at most {MAX_LENGTH_M:e} m in magnitude (gvcover's limit on lengths)"
                ),
            );
            return None;
        }
        Some(v)
    }

    /// A finite, non-negative length.
    fn non_negative_length(&mut self, path: &str, n: &Num) -> Option<f64> {
        let v = self.length(path, n)?;
        if v < 0.0 {
            self.report(
                path,
                Some(n.span()),
                Some(num_text(v)),
                "must not be negative",
            );
            return None;
        }
        Some(v)
    }

    /// A list with one of the allowed lengths, each element checked by `element`.
    fn list(
        &mut self,
        path: &str,
        list: &NumList,
        lengths: &[usize],
        shape: &str,
        mut element: impl FnMut(&mut Self, &str, &Num) -> Option<f64>,
    ) -> Option<Vec<f64>> {
        let values = list.get_ref();
        if !lengths.contains(&values.len()) {
            self.report(
                path,
                Some(list.span()),
                Some(list_text(values)),
                format!(
                    "must have {shape}, got {} value{}",
                    values.len(),
                    if values.len() == 1 { "" } else { "s" }
                ),
            );
            return None;
        }
        let checked: Vec<Option<f64>> = values
            .iter()
            .enumerate()
            .map(|(k, v)| element(self, &format!("{path}[{k}]"), v))
            .collect();
        checked.into_iter().collect()
    }

    /// `[min, max]` with finite `min < max`.
    fn range(&mut self, path: &str, list: &NumList) -> Option<(f64, f64)> {
        let v = self.list(path, list, &[2], "2 values [min, max]", |c, p, n| {
            c.finite(p, n)
        })?;
        let (lo, hi) = (v[0], v[1]);
        if lo >= hi {
            self.report(
                path,
                Some(list.span()),
                Some(list_text(list.get_ref())),
                "the minimum (first value) must be below the maximum (second value)",
            );
            return None;
        }
        Some((lo, hi))
    }

    fn region(
        &mut self,
        table: Option<&Spanned<RawRegion>>,
    ) -> Option<(Region, Option<gvcover_mission::LocalFrame>)> {
        let table = self.require(
            "region",
            table,
            None,
            "a [region] table with outer = [[x, y], …]",
        )?;
        let raw = table.get_ref();
        if let Some(file) = &raw.geojson {
            let dir = self.dir.clone();
            return self
                .geo_region(table, file, &dir)
                .map(|(r, f)| (r, Some(f)));
        }
        let frame = self.local_origin(raw);
        let outer = self.require(
            "region.outer",
            raw.outer.as_ref(),
            Some(table.span()),
            "the outer ring, [[x, y], …] in metres",
        )?;
        let outer_ring = self.ring("region.outer", outer);
        let mut holes = Vec::new();
        let mut holes_ok = true;
        if let Some(hs) = &raw.holes {
            for (k, h) in hs.get_ref().iter().enumerate() {
                match self.ring(&format!("region.holes[{k}]"), h) {
                    Some(r) => holes.push(r),
                    None => holes_ok = false,
                }
            }
        }
        let outer_ring = outer_ring?;
        if !holes_ok {
            return None;
        }
        let ring_at = |name: RingName| -> (String, &Spanned<Vec<NumList>>) {
            match (name, &raw.holes) {
                (RingName::Hole(k), Some(hs)) if k < hs.get_ref().len() => {
                    (format!("region.holes[{k}]"), &hs.get_ref()[k])
                }
                _ => ("region.outer".to_string(), outer),
            }
        };
        let problems = Region::problems(&outer_ring, &holes);
        for e in &problems {
            let (ring, message) = match e {
                RegionError::NonFinite { ring, vertex } => {
                    (*ring, format!("vertex {vertex} is not a finite point"))
                }
                RegionError::TooFewVertices { ring, distinct } => (
                    *ring,
                    format!("has {distinct} distinct vertices, a ring needs at least 3"),
                ),
                RegionError::ZeroArea { ring } => (
                    *ring,
                    "encloses zero area (its vertices are collinear)".to_string(),
                ),
                RegionError::SelfIntersecting {
                    ring,
                    first,
                    second,
                } => (
                    *ring,
                    format!(
                        "edges {first} and {second} intersect (edge k runs from vertex k to the next, counting \
                         distinct consecutive vertices); the ring must not cross or touch itself"
                    ),
                ),
                RegionError::HoleOutside { ring } => (
                    *ring,
                    "must lie strictly inside region.outer, without touching it".to_string(),
                ),
                RegionError::HolesOverlap { first, second } => {
                    let (other, _) = ring_at(*second);
                    (
                        *first,
                        format!("overlaps or touches {other}; merge them into one hole"),
                    )
                }
            };
            let (path, spanned) = ring_at(ring);
            self.report(
                path,
                Some(spanned.span()),
                Some(ring_text(spanned.get_ref())),
                message,
            );
        }
        if !problems.is_empty() {
            return None;
        }
        match Region::new(outer_ring, holes) {
            Ok(r) => Some((r, frame?)),
            Err(e) => {
                self.report("region", Some(table.span()), None, e.to_string());
                None
            }
        }
    }

    /// A ring of `[x, y]` vertices.
    fn ring(&mut self, path: &str, ring: &Spanned<Vec<NumList>>) -> Option<Vec<Coord<f64>>> {
        let vertices: Vec<Option<Coord<f64>>> = ring
            .get_ref()
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let xy = self.list(
                    &format!("{path}[{k}]"),
                    v,
                    &[2],
                    "2 coordinates [x, y]",
                    |c, p, n| c.length(p, n),
                )?;
                Some(Coord { x: xy[0], y: xy[1] })
            })
            .collect();
        vertices.into_iter().collect()
    }

    fn density(
        &mut self,
        table: Option<&Spanned<RawDensity>>,
        region: Option<&Region>,
        frame: Option<&gvcover_mission::LocalFrame>,
    ) -> Option<Density> {
        let Some(table) = table else {
            return Some(Density::Uniform);
        };
        let raw = table.get_ref();
        let kind = raw
            .kind
            .as_ref()
            .map_or(DensityKind::Uniform, |k| *k.get_ref());
        // Importance maps (issue 16): validate/maps.rs.
        if !self.map_fields_fit(kind, raw) {
            return None;
        }
        match kind {
            DensityKind::Mixture => self.mixture(table, frame),
            DensityKind::Raster => self.raster(table, region, frame),
            DensityKind::Uniform => {
                let why = "applies only to kind = \"gaussian\"";
                self.forbid("density.mean", raw.mean.as_ref(), why);
                self.forbid("density.covariance", raw.covariance.as_ref(), why);
                (raw.mean.is_none() && raw.covariance.is_none()).then_some(Density::Uniform)
            }
            DensityKind::Gaussian => {
                let hint = "for kind = \"gaussian\"";
                let mean = self.require(
                    "density.mean",
                    raw.mean.as_ref(),
                    Some(table.span()),
                    &format!("[x, y] in metres {hint}"),
                );
                let mean = mean.and_then(|m| {
                    self.list("density.mean", m, &[2], "2 values [x, y]", |c, p, n| {
                        c.length(p, n)
                    })
                });
                let cov = self.require(
                    "density.covariance",
                    raw.covariance.as_ref(),
                    Some(table.span()),
                    &format!("[[a, b], [b, c]] in square metres {hint}"),
                );
                let cov = cov.and_then(|cov| self.covariance(cov));
                let (mean, cov) = (mean?, cov?);
                match Gaussian::new(
                    Coord {
                        x: mean[0],
                        y: mean[1],
                    },
                    cov,
                ) {
                    Ok(g) => Some(Density::Gaussian(g)),
                    Err(e) => {
                        let spanned = raw.covariance.as_ref()?;
                        let text: Vec<String> = spanned
                            .get_ref()
                            .iter()
                            .map(|r| list_text(r.get_ref()))
                            .collect();
                        self.report(
                            "density.covariance",
                            Some(spanned.span()),
                            Some(format!("[{}]", text.join(", "))),
                            e.to_string(),
                        );
                        None
                    }
                }
            }
        }
    }

    fn covariance(&mut self, cov: &Spanned<Vec<NumList>>) -> Option<[[f64; 2]; 2]> {
        self.covariance_at("density.covariance", cov)
    }

    /// A 2 × 2 matrix of finite numbers at `path`.
    fn covariance_at(&mut self, path: &str, cov: &Spanned<Vec<NumList>>) -> Option<[[f64; 2]; 2]> {
        let rows = cov.get_ref();
        if rows.len() != 2 {
            let text: Vec<String> = rows.iter().map(|r| list_text(r.get_ref())).collect();
            self.report(
                path,
                Some(cov.span()),
                Some(format!("[{}]", text.join(", "))),
                format!(
                    "must be a 2 × 2 matrix [[a, b], [b, c]], got {} rows",
                    rows.len()
                ),
            );
            return None;
        }
        let r0 = self.list(
            &format!("{path}[0]"),
            &rows[0],
            &[2],
            "2 values",
            |c, p, n| c.finite(p, n),
        );
        let r1 = self.list(
            &format!("{path}[1]"),
            &rows[1],
            &[2],
            "2 values",
            |c, p, n| c.finite(p, n),
        );
        let (r0, r1) = (r0?, r1?);
        Some([[r0[0], r0[1]], [r1[0], r1[1]]])
    }

    fn sensor(
        &mut self,
        table: Option<&Spanned<RawSensor>>,
        optics: Option<&Option<crate::CameraOptics>>,
    ) -> Option<Sensor> {
        let table = self.require(
            "sensor",
            table,
            None,
            "a [sensor] table with kind = \"ptz\" or \"disk\"",
        )?;
        let raw = table.get_ref();
        let kind = self.require(
            "sensor.kind",
            raw.kind.as_ref(),
            Some(table.span()),
            "\"ptz\" or \"disk\"",
        )?;
        match kind.get_ref() {
            SensorKind::Disk => {
                self.forbid(
                    "sensor.altitude_range",
                    raw.altitude_range.as_ref(),
                    PTZ_ONLY,
                );
                self.forbid("sensor.tilt_max_deg", raw.tilt_max_deg.as_ref(), PTZ_ONLY);
                self.forbid(
                    "sensor.half_fov_range_deg",
                    raw.half_fov_range_deg.as_ref(),
                    PTZ_ONLY,
                );
                self.forbid("sensor.footprint", raw.footprint.as_ref(), PTZ_ONLY);
                self.forbid("sensor.erosion", raw.erosion.as_ref(), PTZ_ONLY);
                self.forbid("sensor.camera", raw.camera.as_ref(), PTZ_ONLY);
                let clean = raw.altitude_range.is_none()
                    && raw.tilt_max_deg.is_none()
                    && raw.half_fov_range_deg.is_none()
                    && raw.footprint.is_none()
                    && raw.erosion.is_none()
                    && raw.camera.is_none();
                clean.then_some(Sensor::Disk)
            }
            SensorKind::Ptz => {
                let at = Some(table.span());
                let z = self.require(
                    "sensor.altitude_range",
                    raw.altitude_range.as_ref(),
                    at.clone(),
                    "[z_min, z_max] in metres",
                );
                let z = z.and_then(|z| {
                    let (lo, hi) = self.range("sensor.altitude_range", z)?;
                    if lo <= 0.0 || hi > MAX_LENGTH_M {
                        self.report(
                            "sensor.altitude_range",
                            Some(z.span()),
                            Some(list_text(z.get_ref())),
                            format!("altitudes must lie in (0, {MAX_LENGTH_M:e}] m"),
                        );
                        return None;
                    }
                    Some((lo, hi))
                });
                let tilt = self.require(
                    "sensor.tilt_max_deg",
                    raw.tilt_max_deg.as_ref(),
                    at.clone(),
                    "h_max in degrees, in (0, 90)",
                );
                let tilt = tilt.and_then(|t| {
                    let v = self.finite("sensor.tilt_max_deg", t)?;
                    if !(v > 0.0 && v < 90.0) {
                        self.report(
                            "sensor.tilt_max_deg",
                            Some(t.span()),
                            Some(num_text(v)),
                            "must lie strictly between 0 and 90",
                        );
                        return None;
                    }
                    Some(v)
                });
                let from_camera = match optics {
                    Some(Some(o)) if raw.half_fov_range_deg.is_none() => {
                        Some(Some(o.half_fov_range_deg()))
                    }
                    Some(Some(_)) => {
                        self.report(
                            "sensor.half_fov_range_deg",
                            raw.half_fov_range_deg.as_ref().map(|f| f.span()),
                            None,
                            "give either half_fov_range_deg or [sensor.camera], not both",
                        );
                        Some(None)
                    }
                    // An invalid [sensor.camera] was reported already.
                    None => Some(None),
                    Some(None) => None,
                };
                let fov = match from_camera {
                    Some(range) => range,
                    None => self.half_fov_range(raw, at),
                };
                let footprint = match raw.footprint.as_ref().map(|f| *f.get_ref()) {
                    None | Some(ModelChoice::Paper) => FootprintModel::Paper,
                    Some(ModelChoice::Exact) => FootprintModel::Exact,
                };
                let erosion = match raw.erosion.as_ref().map(|f| *f.get_ref()) {
                    None | Some(ModelChoice::Paper) => ErosionMode::Paper,
                    Some(ModelChoice::Exact) => ErosionMode::Exact,
                };
                let ((z_min, z_max), tilt_max, (d_min, d_max)) = (z?, tilt?, fov?);
                let limits = PtzLimits {
                    z_min_m: z_min,
                    z_max_m: z_max,
                    tilt_max_rad: tilt_max.to_radians(),
                    half_fov_min_rad: d_min.to_radians(),
                    half_fov_max_rad: d_max.to_radians(),
                };
                Some(Sensor::Ptz(
                    PtzCamera {
                        limits,
                        footprint,
                        erosion,
                    },
                    DegreeLimits {
                        tilt_max,
                        half_fov: (d_min, d_max),
                    },
                ))
            }
        }
    }

    /// `[sensor.camera]`: `None` if it is invalid (reported), `Some(None)` if absent.
    fn camera(
        &mut self,
        table: Option<&Spanned<RawSensor>>,
    ) -> Option<Option<crate::CameraOptics>> {
        let Some(cam) = table.and_then(|t| t.get_ref().camera.as_ref()) else {
            return Some(None);
        };
        let raw = cam.get_ref();
        let at = Some(cam.span());
        let pair = |c: &mut Self, path: &str, list: Option<&NumList>, hint: &str| {
            let list = c.require(path, list.map(|l| l as &Spanned<_>), at.clone(), hint)?;
            let v = c.list(path, list, &[2], "2 values in millimetres", |c, p, n| {
                c.finite(p, n)
            })?;
            if !(v[0] > 0.0 && v[1] > 0.0) {
                c.report(
                    path,
                    Some(list.span()),
                    Some(list_text(list.get_ref())),
                    "must be positive (millimetres)",
                );
                return None;
            }
            Some((v[0], v[1], list.span()))
        };
        let sensor = pair(
            self,
            "sensor.camera.sensor_mm",
            raw.sensor_mm.as_ref(),
            "[width, height] of the image sensor in mm, e.g. [6.17, 4.55]",
        );
        let focal = pair(
            self,
            "sensor.camera.focal_mm_range",
            raw.focal_mm_range.as_ref(),
            "[shortest, longest] focal length in mm, e.g. [4.5, 108.0]",
        );
        let ((w, h, _), (f0, f1, span)) = (sensor?, focal?);
        if f0 >= f1 {
            self.report(
                "sensor.camera.focal_mm_range",
                Some(span),
                None,
                "the shortest focal length (first value) must be below the longest (second value)",
            );
            return None;
        }
        Some(Some(crate::CameraOptics {
            sensor_mm: [w, h],
            focal_mm_range: [f0, f1],
        }))
    }

    /// `sensor.half_fov_range_deg`.
    fn half_fov_range(&mut self, raw: &RawSensor, at: Option<Range<usize>>) -> Option<(f64, f64)> {
        let fov = self.require(
            "sensor.half_fov_range_deg",
            raw.half_fov_range_deg.as_ref(),
            at,
            "[delta_min, delta_max] in degrees, or a [sensor.camera] table",
        );
        fov.and_then(|f| {
            let (lo, hi) = self.range("sensor.half_fov_range_deg", f)?;
            if !(lo > 0.0 && hi < 90.0) {
                self.report(
                    "sensor.half_fov_range_deg",
                    Some(f.span()),
                    Some(list_text(f.get_ref())),
                    "half fields of view must lie strictly between 0 and 90",
                );
                return None;
            }
            Some((lo, hi))
        })
    }

    /// `[uncertainty]` or an agent's override of it, on top of `base`.
    fn uncertainty(
        &mut self,
        path: &str,
        table: Option<&Spanned<RawUncertainty>>,
        kind: Option<SensorKind>,
        base: Uncertainty,
    ) -> Uncertainty {
        let Some(table) = table else { return base };
        let raw = table.get_ref();
        let mut u = base;
        if let Some(h) = &raw.horizontal
            && let Some(v) = self.non_negative_length(&format!("{path}.horizontal"), h)
        {
            u.horizontal_m = v;
        }
        if let Some(v) = &raw.vertical {
            if kind == Some(SensorKind::Disk) {
                self.report(
                    format!("{path}.vertical"),
                    Some(v.span()),
                    Some(num_text(*v.get_ref())),
                    PTZ_ONLY,
                );
            } else if let Some(v) = self.non_negative_length(&format!("{path}.vertical"), v) {
                u.vertical_m = v;
            }
        }
        u
    }

    /// `Some(None)` for PTZ sensors, `Some(Some(kind))` for disk sensors.
    fn partition(
        &mut self,
        table: Option<&Spanned<RawPartition>>,
        kind: Option<SensorKind>,
    ) -> Option<Option<DiskPartitionKind>> {
        let chosen = table.and_then(|t| t.get_ref().kind.as_ref());
        let name = |k: PartitionKind| match k {
            PartitionKind::Quality => "quality",
            PartitionKind::Gv => "gv",
            PartitionKind::Voronoi => "voronoi",
            PartitionKind::Awgv => "awgv",
        };
        match (kind?, chosen) {
            (SensorKind::Ptz, None) => Some(None),
            (SensorKind::Ptz, Some(k)) => match k.get_ref() {
                PartitionKind::Quality => Some(None),
                other => {
                    let value = format!("{:?}", name(*other));
                    self.report(
                        "partition.kind",
                        Some(k.span()),
                        Some(value),
                        "ptz sensors use kind = \"quality\"",
                    );
                    None
                }
            },
            (SensorKind::Disk, None) => Some(Some(DiskPartitionKind::Gv)),
            (SensorKind::Disk, Some(k)) => match k.get_ref() {
                PartitionKind::Gv => Some(Some(DiskPartitionKind::Gv)),
                PartitionKind::Voronoi => Some(Some(DiskPartitionKind::Voronoi)),
                PartitionKind::Awgv => Some(Some(DiskPartitionKind::Awgv)),
                PartitionKind::Quality => {
                    self.report(
                        "partition.kind",
                        Some(k.span()),
                        Some("\"quality\"".into()),
                        "disk sensors use kind = \"gv\" (the default), \"voronoi\" or \"awgv\"",
                    );
                    None
                }
            },
        }
    }

    fn agents(
        &mut self,
        list: Option<&Spanned<Vec<Spanned<RawAgent>>>>,
        sensor: Option<&Sensor>,
        uncertainty: Uncertainty,
    ) -> Option<Agents> {
        let list = self.require("agents", list, None, "at least one [[agents]] entry")?;
        let entries = list.get_ref();
        if entries.is_empty() {
            self.report(
                "agents",
                Some(list.span()),
                Some("[]".into()),
                "needs at least one agent",
            );
            return None;
        }
        if entries.len() > MAX_AGENTS {
            self.report(
                "agents",
                Some(list.span()),
                None,
                format!(
                    "has {} entries; at most {MAX_AGENTS} agents are allowed",
                    entries.len()
                ),
            );
            return None;
        }
        match sensor {
            None => {
                // The sensor is missing or invalid: still check what does not depend on it.
                for (i, a) in entries.iter().enumerate() {
                    self.agent_common(i, a, None, uncertainty);
                }
                None
            }
            Some(Sensor::Ptz(camera, degrees)) => {
                let agents: Vec<Option<PtzAgent>> = entries
                    .iter()
                    .enumerate()
                    .map(|(i, a)| self.ptz_agent(i, a, camera, *degrees, uncertainty))
                    .collect();
                agents
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(Agents::Ptz)
            }
            Some(Sensor::Disk) => {
                let agents: Vec<Option<DiskAgent>> = entries
                    .iter()
                    .enumerate()
                    .map(|(i, a)| self.disk_agent(i, a, uncertainty))
                    .collect();
                agents
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(Agents::Disk)
            }
        }
    }

    /// The checks that hold whatever the sensor: position, finite numbers, uncertainty.
    fn agent_common(
        &mut self,
        i: usize,
        agent: &Spanned<RawAgent>,
        kind: Option<SensorKind>,
        base: Uncertainty,
    ) -> (Option<Vec<f64>>, Uncertainty) {
        let raw = agent.get_ref();
        let path = format!("agents[{i}].position");
        let (lengths, shape, hint): (&[usize], _, _) = match kind {
            Some(SensorKind::Ptz) => (
                &[3],
                "3 values [x, y, z] for ptz sensors",
                "[x, y, z] in metres",
            ),
            Some(SensorKind::Disk) => (
                &[2, 3],
                "2 values [x, y] (or 3, z is ignored) for disk sensors",
                "[x, y] in metres",
            ),
            None => (&[2, 3], "2 or 3 values [x, y, z]", "[x, y, z] in metres"),
        };
        let position = self
            .require(&path, raw.position.as_ref(), Some(agent.span()), hint)
            .and_then(|p| self.list(&path, p, lengths, shape, |c, p, n| c.length(p, n)));
        if kind.is_none() {
            for (field, value) in [
                ("pan_deg", &raw.pan_deg),
                ("tilt_deg", &raw.tilt_deg),
                ("half_fov_deg", &raw.half_fov_deg),
            ] {
                if let Some(v) = value {
                    self.finite(&format!("agents[{i}].{field}"), v);
                }
            }
            if let Some(r) = &raw.radius {
                self.non_negative_length(&format!("agents[{i}].radius"), r);
            }
        }
        let u = self.uncertainty(
            &format!("agents[{i}].uncertainty"),
            raw.uncertainty.as_ref(),
            kind,
            base,
        );
        (position, u)
    }

    /// A simulation keeps each agent's altitude in `[z_min + r^z, z_max − r^z]` (the
    /// stepper of [`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7)), which must not be empty.
    fn altitude_room(
        &mut self,
        camera: &PtzCamera,
        agents: &[PtzAgent],
        list: &Spanned<Vec<Spanned<RawAgent>>>,
    ) {
        let (lo, hi) = (camera.limits.z_min_m, camera.limits.z_max_m);
        for (i, (a, raw)) in agents.iter().zip(list.get_ref()).enumerate() {
            let rz = a.uncertainty.vertical_m;
            if lo + rz >= hi - rz {
                self.report(
                    format!("agents[{i}]"),
                    Some(raw.span()),
                    Some(format!("vertical uncertainty {}", num_text(rz))),
                    format!(
                        "a simulation keeps the altitude in [z_min + r^z, z_max - r^z] = [{}, {}], which is empty: \
                         the vertical uncertainty must be below half of sensor.altitude_range, {}",
                        num_text(lo + rz),
                        num_text(hi - rz),
                        num_text(0.5 * (hi - lo))
                    ),
                );
            }
        }
    }

    fn ptz_agent(
        &mut self,
        i: usize,
        agent: &Spanned<RawAgent>,
        camera: &PtzCamera,
        degrees: DegreeLimits,
        base: Uncertainty,
    ) -> Option<PtzAgent> {
        let raw = agent.get_ref();
        let (position, uncertainty) = self.agent_common(i, agent, Some(SensorKind::Ptz), base);
        self.forbid(
            format_args!("agents[{i}].radius"),
            raw.radius.as_ref(),
            DISK_ONLY,
        );
        let l = camera.limits;
        let (z_min, z_max) = (l.z_min_m, l.z_max_m);
        let tilt_max = degrees.tilt_max;
        let (d_min, d_max) = degrees.half_fov;
        let mut ok = position.is_some() && raw.radius.is_none();

        if let (Some(p), Some(spanned)) = (&position, &raw.position) {
            let z = p[2];
            if !(z_min..=z_max).contains(&z) {
                let span = spanned.get_ref()[2].span();
                self.report(
                    format!("agents[{i}].position[2]"),
                    Some(span),
                    Some(num_text(z)),
                    format!(
                        "the altitude must lie in {} (sensor.altitude_range)",
                        interval(z_min, z_max)
                    ),
                );
                ok = false;
            }
        }
        let pan = match &raw.pan_deg {
            None => Some(0.0),
            Some(p) => self.finite(&format!("agents[{i}].pan_deg"), p),
        };
        let tilt = match &raw.tilt_deg {
            None => Some(0.0),
            Some(t) => {
                let path = format!("agents[{i}].tilt_deg");
                self.finite(&path, t).inspect(|&v| {
                    if v.abs() > tilt_max {
                        let allowed = interval(-tilt_max, tilt_max);
                        self.report(
                            &path,
                            Some(t.span()),
                            Some(num_text(v)),
                            format!("must lie in {allowed} (sensor.tilt_max_deg)"),
                        );
                    }
                })
            }
        };
        let fov_path = format!("agents[{i}].half_fov_deg");
        let fov = self
            .require(
                &fov_path,
                raw.half_fov_deg.as_ref(),
                Some(agent.span()),
                "the half field of view delta in degrees",
            )
            .and_then(|f| {
                let v = self.finite(&fov_path, f)?;
                if !(d_min..=d_max).contains(&v) {
                    let allowed = interval(d_min, d_max);
                    self.report(
                        &fov_path,
                        Some(f.span()),
                        Some(num_text(v)),
                        format!("must lie in {allowed} (sensor.half_fov_range_deg)"),
                    );
                    ok = false;
                }
                Some(v)
            });
        if let (Some(t), Some(d)) = (tilt, fov) {
            if t.abs() > tilt_max {
                ok = false;
            }
            if t.abs() + d >= 90.0 {
                let (path, span) = match &raw.tilt_deg {
                    Some(s) => (format!("agents[{i}].tilt_deg"), s.span()),
                    None => (
                        fov_path.clone(),
                        raw.half_fov_deg.as_ref().map_or(agent.span(), |f| f.span()),
                    ),
                };
                let value = if path.ends_with("tilt_deg") {
                    num_text(t)
                } else {
                    num_text(d)
                };
                self.report(
                    path,
                    Some(span),
                    Some(value),
                    format!(
                        "|tilt_deg| + half_fov_deg = {} + {} = {} reaches the horizon; it must be below 90 for the \
                         footprint to be bounded",
                        num_text(t.abs()),
                        num_text(d),
                        num_text(t.abs() + d)
                    ),
                );
                ok = false;
            }
        }
        let (p, pan, tilt, fov) = (position?, pan?, tilt?, fov?);
        if !ok {
            return None;
        }
        let pose = PtzPose {
            q: Coord { x: p[0], y: p[1] },
            z_m: p[2],
            pan_rad: pan.to_radians(),
            tilt_rad: tilt.to_radians(),
            half_fov_rad: fov.to_radians(),
        };
        // The checks above imply the sensing crate's own; this catches a rounding edge in the
        // conversion to radians (|h| + δ a hair below 90° becoming π/2).
        if let Err(e) = check_pose(&pose) {
            self.report(
                format!("agents[{i}]"),
                Some(agent.span()),
                None,
                e.to_string(),
            );
            return None;
        }
        Some(PtzAgent { pose, uncertainty })
    }

    fn disk_agent(
        &mut self,
        i: usize,
        agent: &Spanned<RawAgent>,
        base: Uncertainty,
    ) -> Option<DiskAgent> {
        let raw = agent.get_ref();
        let (position, uncertainty) = self.agent_common(i, agent, Some(SensorKind::Disk), base);
        self.forbid(
            format_args!("agents[{i}].pan_deg"),
            raw.pan_deg.as_ref(),
            PTZ_ONLY,
        );
        self.forbid(
            format_args!("agents[{i}].tilt_deg"),
            raw.tilt_deg.as_ref(),
            PTZ_ONLY,
        );
        self.forbid(
            format_args!("agents[{i}].half_fov_deg"),
            raw.half_fov_deg.as_ref(),
            PTZ_ONLY,
        );
        let path = format!("agents[{i}].radius");
        let radius = self
            .require(
                &path,
                raw.radius.as_ref(),
                Some(agent.span()),
                "the sensing radius r^s in metres for disk sensors",
            )
            .and_then(|r| self.non_negative_length(&path, r));
        let (p, radius) = (position?, radius?);
        if raw.pan_deg.is_some() || raw.tilt_deg.is_some() || raw.half_fov_deg.is_some() {
            return None;
        }
        let agent_ = DiskAgent {
            q: Coord { x: p[0], y: p[1] },
            radius_m: radius,
            uncertainty_m: uncertainty.horizontal_m,
        };
        if let Err(e) = agent_.check() {
            self.report(
                format!("agents[{i}]"),
                Some(agent.span()),
                None,
                e.to_string(),
            );
            return None;
        }
        Some(agent_)
    }

    /// `[vehicle]`: PTZ only, with a `[control]` table whose step is a whole number of inner steps.
    fn vehicle(
        &mut self,
        table: &Spanned<RawVehicle>,
        kind: Option<SensorKind>,
        control: Option<&ControlSpec>,
    ) -> Option<TrackerConfig> {
        let raw = table.get_ref();
        if kind == Some(SensorKind::Disk) {
            self.report("vehicle", Some(table.span()), None, "the vehicle layer flies ptz agents (sensor.kind = \"ptz\"); disk scenarios stay kinematic");
            return None;
        }
        let mut ok = true;
        let mut config = TrackerConfig::default();
        let mut positive = |c: &mut Self, path: &str, n: &Option<Num>, unit: &str| -> Option<f64> {
            let n = n.as_ref()?;
            match c.finite(path, n) {
                Some(v) if v > 0.0 => Some(v),
                Some(v) => {
                    c.report(
                        path,
                        Some(n.span()),
                        Some(num_text(v)),
                        format!("must be positive ({unit})"),
                    );
                    ok = false;
                    None
                }
                None => {
                    ok = false;
                    None
                }
            }
        };
        if let Some(m) = positive(self, "vehicle.mass_kg", &raw.mass_kg, "kilograms") {
            config.params.mass_kg = m;
        }
        if let Some(t) = positive(self, "vehicle.max_thrust_n", &raw.max_thrust_n, "newtons") {
            config.params.max_thrust_n = t;
        }
        if let Some(dt) = positive(self, "vehicle.inner_dt", &raw.inner_dt, "seconds") {
            config.inner_dt_s = dt;
        }
        if let Some(v) = positive(self, "vehicle.max_speed", &raw.max_speed, "m/s") {
            config.max_speed_m_s = v;
        }
        if let Some(a) = positive(
            self,
            "vehicle.max_acceleration",
            &raw.max_acceleration,
            "m/s²",
        ) {
            config.max_acceleration_m_s2 = a;
        }
        let mut bad_inertia = false;
        if let Some(list) = &raw.inertia_kg_m2 {
            let values: Vec<f64> = list.get_ref().iter().map(|v| *v.get_ref()).collect();
            if values.len() == 3 && values.iter().all(|v| v.is_finite() && *v > 0.0) {
                config.params.inertia_kg_m2 =
                    Matrix3::from_diagonal(&Vector3::new(values[0], values[1], values[2]));
            } else {
                self.report(
                    "vehicle.inertia_kg_m2",
                    Some(list.span()),
                    Some(list_text(list.get_ref())),
                    "must be the three positive principal moments [Ixx, Iyy, Izz] in kg·m²",
                );
                bad_inertia = true;
            }
        }
        config.gains = TrackingGains::for_vehicle(&config.params);
        if let Some(g) = &raw.gains {
            let g = g.get_ref();
            if let Some(v) = positive(self, "vehicle.gains.position", &g.position, "N/m") {
                config.gains.position = v;
            }
            if let Some(v) = positive(self, "vehicle.gains.velocity", &g.velocity, "N·s/m") {
                config.gains.velocity = v;
            }
            if let Some(v) = positive(self, "vehicle.gains.attitude", &g.attitude, "N·m") {
                config.gains.attitude = v;
            }
            if let Some(v) = positive(
                self,
                "vehicle.gains.angular_rate",
                &g.angular_rate,
                "N·m·s/rad",
            ) {
                config.gains.angular_rate = v;
            }
        }
        if !ok || bad_inertia {
            return None;
        }
        if let Err(e) = config.validate() {
            self.report("vehicle", Some(table.span()), None, e.to_string());
            return None;
        }
        match control {
            None => {
                self.report(
                    "vehicle",
                    Some(table.span()),
                    None,
                    "flies the set-points of a simulation: add a [control] table",
                );
                None
            }
            Some(c) => {
                let ratio = c.dt_s() / config.inner_dt_s;
                if (ratio - ratio.round()).abs() > 1e-9 * ratio || ratio.round() < 1.0 {
                    let at = raw.inner_dt.as_ref().map_or(table.span(), |n| n.span());
                    self.report(
                        "vehicle.inner_dt",
                        Some(at),
                        Some(num_text(config.inner_dt_s)),
                        format!(
                            "must divide control.dt = {} into a whole number of steps",
                            num_text(c.dt_s())
                        ),
                    );
                    return None;
                }
                Some(config)
            }
        }
    }

    fn control(
        &mut self,
        table: &Spanned<RawControl>,
        kind: Option<SensorKind>,
    ) -> Option<ControlSpec> {
        let raw = table.get_ref();
        let at = Some(table.span());
        let law = self.require(
            "control.law",
            raw.law.as_ref(),
            at.clone(),
            "\"gradient\" or \"centroid\"",
        );
        let law = law.and_then(|l| match (l.get_ref(), kind) {
            (LawKind::Gradient, _) => Some(ControlLaw::Gradient),
            (LawKind::Centroid, Some(SensorKind::Ptz)) => {
                self.report(
                    "control.law",
                    Some(l.span()),
                    Some("\"centroid\"".into()),
                    "the centroid law moves disk sensors to the centroids of their cells (Section 5.1); ptz \
                     sensors use law = \"gradient\"",
                );
                None
            }
            (LawKind::Centroid, _) => Some(ControlLaw::Centroid),
        });
        let positive = |c: &mut Self, path: &str, n: &Num| {
            let v = c.finite(path, n)?;
            if v <= 0.0 {
                c.report(
                    path,
                    Some(n.span()),
                    Some(num_text(v)),
                    "must be positive (seconds)",
                );
                return None;
            }
            Some(v)
        };
        let dt = self.require(
            "control.dt",
            raw.dt.as_ref(),
            at.clone(),
            "the time step in seconds",
        );
        let dt = dt.and_then(|d| positive(self, "control.dt", d));
        let duration = self.require(
            "control.duration",
            raw.duration.as_ref(),
            at,
            "the simulated time in seconds",
        );
        let duration = duration.and_then(|d| positive(self, "control.duration", d));
        let steps = match (dt, duration, &raw.duration) {
            (Some(dt), Some(duration), Some(spanned)) => {
                let steps = whole_steps(dt, duration);
                if steps.is_none() {
                    self.report(
                        "control.duration",
                        Some(spanned.span()),
                        Some(num_text(duration)),
                        format!(
                            "must be a whole multiple of control.dt = {} (duration / dt = {}), within a relative {:e}",
                            num_text(dt),
                            num_text(duration / dt),
                            crate::control::STEP_MULTIPLE_REL_TOL
                        ),
                    );
                }
                steps
            }
            _ => None,
        };
        let monotone = raw.monotone.as_ref().is_some_and(|m| *m.get_ref());
        let gains = self.gains(raw, kind, table.span());
        let limits = self.limits(raw, kind);
        let scale = match raw.gains.as_ref().and_then(|g| g.get_ref().scale.as_ref()) {
            Some(s) if *s.get_ref() == GainScaleKind::Region => GainScale::Region,
            _ => GainScale::Absolute,
        };
        let overlap = match raw.overlap.as_ref().map(|o| *o.get_ref()) {
            Some(OverlapKind::Separate) => gvcover_control::OverlapPolicy::Separate,
            _ => gvcover_control::OverlapPolicy::Paper,
        };
        Some(
            ControlSpec::new(law?, dt?, duration?, steps?, monotone, gains?)
                .with_scale_and_limits(scale, limits?)
                .with_keep_in_region(raw.keep_in_region.as_ref().is_some_and(|k| *k.get_ref()))
                .with_collisions(
                    raw.avoid_collisions.as_ref().is_some_and(|k| *k.get_ref()),
                    overlap,
                ),
        )
    }

    /// Reports `path` (a PTZ-only number) when the sensor is a disk; whether it did.
    fn refuse_for_disk(&mut self, path: &str, n: &Num, kind: Option<SensorKind>) -> bool {
        let disk = kind == Some(SensorKind::Disk);
        if disk {
            self.report(path, Some(n.span()), Some(num_text(*n.get_ref())), PTZ_ONLY);
        }
        disk
    }

    /// `[control.limits]`: each limit positive and finite, unlimited where not given.
    fn limits(&mut self, raw: &RawControl, kind: Option<SensorKind>) -> Option<MotionLimits> {
        let Some(table) = &raw.limits else {
            return Some(MotionLimits::UNLIMITED);
        };
        let l = table.get_ref();
        let mut ok = true;
        let mut limit = |c: &mut Self, name: &str, n: &Option<Num>, unit: &str, ptz_only: bool| {
            let n = n.as_ref()?;
            let path = format!("control.limits.{name}");
            if ptz_only && c.refuse_for_disk(&path, n, kind) {
                ok = false;
                return None;
            }
            match c.finite(&path, n) {
                Some(v) if v > 0.0 => Some(v),
                Some(v) => {
                    c.report(
                        &path,
                        Some(n.span()),
                        Some(num_text(v)),
                        format!("must be positive ({unit}); leave it out for no limit"),
                    );
                    ok = false;
                    None
                }
                None => {
                    ok = false;
                    None
                }
            }
        };
        let inf = f64::INFINITY;
        let deg = |v: Option<f64>| v.map_or(inf, f64::to_radians);
        let out = MotionLimits {
            horizontal_speed_m_s: limit(
                self,
                "horizontal_speed",
                &l.horizontal_speed,
                "m/s",
                false,
            )
            .unwrap_or(inf),
            climb_m_s: limit(self, "climb_rate", &l.climb_rate, "m/s", true).unwrap_or(inf),
            descent_m_s: limit(self, "descent_rate", &l.descent_rate, "m/s", true).unwrap_or(inf),
            pan_rate_rad_s: deg(limit(
                self,
                "pan_rate_deg_s",
                &l.pan_rate_deg_s,
                "°/s",
                true,
            )),
            tilt_rate_rad_s: deg(limit(
                self,
                "tilt_rate_deg_s",
                &l.tilt_rate_deg_s,
                "°/s",
                true,
            )),
            zoom_rate_rad_s: deg(limit(
                self,
                "zoom_rate_deg_s",
                &l.zoom_rate_deg_s,
                "°/s",
                true,
            )),
        };
        ok.then_some(out)
    }

    fn gains(
        &mut self,
        raw: &RawControl,
        kind: Option<SensorKind>,
        at: Range<usize>,
    ) -> Option<Gains> {
        let Some(table) = &raw.gains else {
            self.report(
                "control.gains",
                Some(at),
                None,
                "is required: a [control.gains] table, e.g. xy = 0.25, z = 0.25, pan = 0.0005, tilt = 0.0005, \
                 zoom = 0.0005 (the paper's Section 5.2), or scale = \"region\" with gains relative to the region \
                 (docs/model.md); a gain left out is 0 and freezes that degree of freedom",
            );
            return None;
        };
        let g = table.get_ref();
        let mut ok = true;
        let mut gain = |c: &mut Self, name: &str, n: &Option<Num>, ptz_only: bool| -> f64 {
            let Some(n) = n else { return 0.0 };
            let path = format!("control.gains.{name}");
            if ptz_only && c.refuse_for_disk(&path, n, kind) {
                ok = false;
                return 0.0;
            }
            match c.finite(&path, n) {
                Some(v) if v >= 0.0 => v,
                Some(v) => {
                    c.report(
                        &path,
                        Some(n.span()),
                        Some(num_text(v)),
                        "must not be negative",
                    );
                    ok = false;
                    0.0
                }
                None => {
                    ok = false;
                    0.0
                }
            }
        };
        let gains = Gains {
            xy: gain(self, "xy", &g.xy, false),
            z: gain(self, "z", &g.z, true),
            pan: gain(self, "pan", &g.pan, true),
            tilt: gain(self, "tilt", &g.tilt, true),
            zoom: gain(self, "zoom", &g.zoom, true),
        };
        ok.then_some(gains)
    }
}

// `agents_csv` (issue 15): the agents as the rows of a CSV file, checked by the same rules as
// `[[agents]]` tables, with the CSV file's lines and columns in the messages.

/// A scenario's `agents_csv` file, read into raw agents.
struct CsvAgents {
    /// The file, relative to the scenario file's directory.
    path: PathBuf,
    text: String,
    list: Spanned<Vec<Spanned<RawAgent>>>,
}

impl CsvAgents {
    /// Reads `agents_csv`; `None` (with the problems reported) if it cannot be read or parsed, or
    /// if the scenario has `[[agents]]` tables too.
    fn read(
        c: &mut Checker<'_>,
        name: &Spanned<String>,
        has_tables: bool,
        file: &Path,
    ) -> Option<CsvAgents> {
        let value = Some(format!("{:?}", name.get_ref()));
        if has_tables {
            c.report(
                "agents_csv",
                Some(name.span()),
                value,
                "give the agents either as [[agents]] tables or in agents_csv, not both",
            );
            return None;
        }
        let path = file
            .parent()
            .unwrap_or_else(|| Path::new(""))
            .join(name.get_ref());
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) => {
                c.report(
                    "agents_csv",
                    Some(name.span()),
                    value,
                    format!(
                        "cannot read {}: {e} (the path is relative to the scenario file)",
                        path.display()
                    ),
                );
                return None;
            }
        };
        let (list, problems) = crate::agents_csv::read_rows(&text);
        let csv = CsvAgents { path, text, list };
        if problems.is_empty() {
            return Some(csv);
        }
        csv.check(c, |k| {
            for p in problems {
                k.report(p.path, Some(p.span), p.value, p.message);
            }
        });
        None
    }

    /// Runs `check` against the CSV text and adds its problems, located in the CSV file, to `c`.
    fn check<T>(&self, c: &mut Checker<'_>, check: impl FnOnce(&mut Checker<'_>) -> T) -> T {
        let source = Source::new(&self.text);
        let mut k = Checker {
            source: &source,
            problems: Vec::new(),
            dir: c.dir.clone(),
        };
        let result = check(&mut k);
        c.problems.extend(k.problems.into_iter().map(|p| Problem {
            file: Some(self.path.clone()),
            ..p
        }));
        result
    }
}

/// The problem of a start that `avoid_collisions` cannot keep: two uncertainty disks overlap and
/// `control.overlap` is `paper` (issue 17 part 5).
fn collision_start(
    control: Option<&ControlSpec>,
    swarm: &Swarm,
    raw: Option<&Spanned<RawControl>>,
    source: &Source<'_>,
) -> Option<Problem> {
    let spec = control?;
    if !spec.avoid_collisions() || spec.overlap() != gvcover_control::OverlapPolicy::Paper {
        return None;
    }
    let (a, b, distance_m, needed_m) = gvcover_control::first_overlap(swarm)?;
    let span = raw
        .and_then(|r| r.get_ref().avoid_collisions.as_ref())
        .map(Spanned::span);
    Some(source.problem(
        "control.avoid_collisions",
        span,
        Some("true".into()),
        format!(
            "agents[{a}] and agents[{b}] start with overlapping uncertainty disks ({} m apart, their radii add up to {} m); collision avoidance keeps disks apart but cannot part them: move the agents apart or set control.overlap = \"separate\"",
            num_text(distance_m),
            num_text(needed_m)
        ),
    ))
}
