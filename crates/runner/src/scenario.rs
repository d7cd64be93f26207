//! A validated scenario: region, density, sensors and agents, and the optional control settings.
//!
//! [`Scenario::load`] reads a TOML file (format version 1, described in the project README) and
//! checks everything a user can get wrong, reporting every problem at once with the field path
//! and line and column ([`ScenarioError`]). A [`Scenario`] that exists is valid: its region is a
//! [`Region`], its density a [`Density`], every agent's state lies within the camera limits and
//! has a bounded footprint.

use std::path::Path;

use gvcover_geometry::{Density, Region};
use gvcover_partition::DiskPartitionKind;
use toml::de::DeTable;

use crate::format::RawScenario;
use crate::problem::Source;
use crate::{ControlSpec, ScenarioError};

/// The most agents a scenario may have.
pub const MAX_AGENTS: usize = 100_000;

/// The largest magnitude, in metres, of any coordinate or length in a scenario (vertices,
/// positions, altitudes, radii, uncertainties). It keeps every derived quantity finite; real
/// scenarios are many orders of magnitude smaller.
pub const MAX_LENGTH_M: f64 = 1e6;

/// The agents and their sensor model: the swarm type of `gvcover-control`, so a scenario's swarm
/// is handed to the stepper as it is.
pub use gvcover_control::Swarm;

/// The sensor kind as written in scenario files: `ptz` or `disk`.
pub fn sensor_name(swarm: &Swarm) -> &'static str {
    match swarm {
        Swarm::Ptz { .. } => "ptz",
        Swarm::Disk { .. } => "disk",
    }
}

/// The partition kind as written in scenario files: `quality`, `gv`, `voronoi` or `awgv`.
pub fn partition_name(swarm: &Swarm) -> &'static str {
    match swarm {
        Swarm::Ptz { .. } => "quality",
        Swarm::Disk {
            partition: DiskPartitionKind::Gv,
            ..
        } => "gv",
        Swarm::Disk {
            partition: DiskPartitionKind::Voronoi,
            ..
        } => "voronoi",
        Swarm::Disk {
            partition: DiskPartitionKind::Awgv,
            ..
        } => "awgv",
    }
}

/// `sensor.tilt_max_deg` and `sensor.half_fov_range_deg` exactly as the file gives them, so that
/// agents are checked in the file's own degrees (`half_fov_deg = 35` passes
/// `half_fov_range_deg = [15, 35]` whatever the rounding of a conversion to radians and back) and
/// written back in them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DegreeLimits {
    pub(crate) tilt_max: f64,
    pub(crate) half_fov: (f64, f64),
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub(crate) name: String,
    pub(crate) description: Option<String>,
    pub(crate) region: Region,
    pub(crate) density: Density,
    pub(crate) swarm: Swarm,
    /// For PTZ swarms, the angle limits as written in the file.
    pub(crate) degree_limits: Option<DegreeLimits>,
    pub(crate) control: Option<ControlSpec>,
    /// The vehicles that fly the planned set-points, if the file has a `[vehicle]` table.
    pub(crate) vehicle: Option<gvcover_vehicle::TrackerConfig>,
    /// Agent failures during a run (`[[events]]`), in file order.
    pub(crate) events: Vec<crate::FailureEvent>,
    /// Noisy localisation in runs (`[noise]`).
    pub(crate) noise: Option<crate::NoiseSpec>,
    /// A limited communication range in runs (`[communication]`).
    pub(crate) communication: Option<crate::CommunicationSpec>,
    /// Whether the agents came from an `agents_csv` file (a run then writes its final agents as
    /// `final-agents.csv` too).
    pub(crate) agents_from_csv: bool,
    /// The geographic frame of the local coordinates (`region.geojson` or `region.origin_lonlat`).
    pub(crate) frame: Option<gvcover_mission::LocalFrame>,
    /// The camera's optics, if the file has `[sensor.camera]`.
    pub(crate) optics: Option<crate::CameraOptics>,
}

impl Scenario {
    /// Reads and validates the scenario file at `path`.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Validates the scenario in `text`; `file` names it in messages.
    ///
    /// ```
    /// use gvcover_runner::Scenario;
    /// let text = r#"
    /// name = "one-disk"
    /// [region]
    /// outer = [[0, 0], [2, 0], [2, 2], [0, 2]]
    /// [sensor]
    /// kind = "disk"
    /// [[agents]]
    /// position = [1, 1]
    /// radius = 0.5
    /// "#;
    /// let s = Scenario::parse(text, "one.toml".as_ref()).unwrap();
    /// assert_eq!(s.swarm().len(), 1);
    /// assert_eq!(s.region().area(), 4.0);
    ///
    /// let bad = text.replace("radius = 0.5", "radius = -0.5");
    /// let e = Scenario::parse(&bad, "one.toml".as_ref()).unwrap_err();
    /// assert_eq!(e.to_string(), "one.toml:9:10: agents[0].radius = -0.5: must not be negative");
    /// ```
    pub fn parse(text: &str, file: &Path) -> Result<Self, ScenarioError> {
        let source = Source::new(text);
        let invalid = |problems| ScenarioError::Invalid {
            file: file.to_path_buf(),
            problems,
        };
        let (root, errors) = DeTable::parse_recoverable(text);
        if !errors.is_empty() {
            let mut problems: Vec<_> = errors
                .iter()
                .map(|e| (e.span(), source.toml_problem(e, None, true)))
                .collect();
            problems.sort_by_key(|(span, _)| span.as_ref().map_or(usize::MAX, |s| s.start));
            return Err(invalid(problems.into_iter().map(|(_, p)| p).collect()));
        }
        let raw: RawScenario =
            serde::Deserialize::deserialize(toml::de::Deserializer::from(root.clone()))
                .map_err(|e| invalid(vec![source.toml_problem(&e, Some(root.get_ref()), false)]))?;
        crate::validate::validate(raw, &source, file).map_err(invalid)
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The optional description.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// The region `Ω`.
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// The importance density `φ`.
    pub fn density(&self) -> &Density {
        &self.density
    }

    /// The agents and their sensors.
    pub fn swarm(&self) -> &Swarm {
        &self.swarm
    }

    /// The same scenario with another swarm of the same sensor kind (a simulation's final state).
    ///
    /// The caller keeps the states valid; the stepper of `gvcover-control` applies the scenario's
    /// limits after every step.
    pub fn with_swarm(&self, swarm: Swarm) -> Scenario {
        Scenario {
            swarm,
            ..self.clone()
        }
    }

    /// The vehicle layer, if the file has a `[vehicle]` table: each PTZ agent is a quadrotor that
    /// flies its planned set-points (`gvcover-vehicle`); without it, runs are kinematic.
    pub fn vehicle(&self) -> Option<&gvcover_vehicle::TrackerConfig> {
        self.vehicle.as_ref()
    }

    /// The WGS84 frame of the scenario's metres, if the region is geographic (`region.geojson`,
    /// or `region.origin_lonlat` with a region in metres): east is `x`, north is `y`.
    pub fn geo_frame(&self) -> Option<&gvcover_mission::LocalFrame> {
        self.frame.as_ref()
    }

    /// The camera's optics (`[sensor.camera]`): each agent's zoom as a focal length.
    pub fn optics(&self) -> Option<&crate::CameraOptics> {
        self.optics.as_ref()
    }

    /// The control settings, if the file has a `[control]` table.
    pub fn control(&self) -> Option<&ControlSpec> {
        self.control.as_ref()
    }

    /// Agent failures during a run (`[[events]]`), in file order; empty without failures.
    pub fn events(&self) -> &[crate::FailureEvent] {
        &self.events
    }

    /// Noisy localisation in runs (`[noise]`), if the file has the table.
    pub fn noise(&self) -> Option<&crate::NoiseSpec> {
        self.noise.as_ref()
    }

    /// The communication range of runs (`[communication]`), if the file has the table.
    pub fn communication(&self) -> Option<&crate::CommunicationSpec> {
        self.communication.as_ref()
    }

    /// The same scenario without its `[[events]]` (a run's survivors, whose indices the events
    /// no longer match).
    pub fn without_events(&self) -> Scenario {
        Scenario {
            events: Vec::new(),
            ..self.clone()
        }
    }
}
