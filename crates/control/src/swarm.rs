//! The state a control law acts on: a swarm of PTZ cameras or of disk sensors, and the gains.

use gvcover_partition::{DiskPartitionKind, PtzAgent};
use gvcover_sensing::{DiskAgent, PtzCamera};

/// A homogeneous swarm: every agent has the same kind of sensor.
#[derive(Debug, Clone, PartialEq)]
pub enum Swarm {
    /// PTZ cameras sharing one camera model.
    Ptz {
        /// Limits, footprint model and erosion mode, shared by all agents.
        camera: PtzCamera,
        /// The agents' poses and uncertainties.
        agents: Vec<PtzAgent>,
    },
    /// Disk sensors with GV (or Voronoi) cells.
    Disk {
        /// Which cells the agents get.
        partition: DiskPartitionKind,
        /// The agents.
        agents: Vec<DiskAgent>,
    },
}

impl Swarm {
    /// A swarm of PTZ cameras sharing `camera`.
    pub fn ptz(camera: PtzCamera, agents: Vec<PtzAgent>) -> Self {
        Swarm::Ptz { camera, agents }
    }

    /// A swarm of disk sensors with `partition` cells.
    ///
    /// ```
    /// use gvcover_control::prelude::*;
    /// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.0, 1.0], 0.5, 0.05)]);
    /// assert_eq!(swarm.len(), 1);
    /// assert!(swarm.ptz_agents().is_none());
    /// assert_eq!(swarm.disk_agents().unwrap()[0].radius_m, 0.5);
    /// ```
    pub fn disk(partition: DiskPartitionKind, agents: Vec<DiskAgent>) -> Self {
        Swarm::Disk { partition, agents }
    }

    /// The PTZ agents, `None` for a disk swarm.
    pub fn ptz_agents(&self) -> Option<&[PtzAgent]> {
        match self {
            Swarm::Ptz { agents, .. } => Some(agents),
            Swarm::Disk { .. } => None,
        }
    }

    /// The disk agents, `None` for a PTZ swarm.
    pub fn disk_agents(&self) -> Option<&[DiskAgent]> {
        match self {
            Swarm::Disk { agents, .. } => Some(agents),
            Swarm::Ptz { .. } => None,
        }
    }

    /// The number of agents.
    pub fn len(&self) -> usize {
        match self {
            Swarm::Ptz { agents, .. } => agents.len(),
            Swarm::Disk { agents, .. } => agents.len(),
        }
    }

    /// Whether the swarm has no agents.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The agents at `indices`, in that order (indices outside the swarm are skipped).
    pub fn subset(&self, indices: &[usize]) -> Swarm {
        match self {
            Swarm::Ptz { camera, agents } => Swarm::Ptz {
                camera: *camera,
                agents: indices
                    .iter()
                    .filter_map(|&i| agents.get(i).copied())
                    .collect(),
            },
            Swarm::Disk { partition, agents } => Swarm::Disk {
                partition: *partition,
                agents: indices
                    .iter()
                    .filter_map(|&i| agents.get(i).copied())
                    .collect(),
            },
        }
    }

    /// `"PTZ"` or `"disk"`, for messages.
    pub fn sensor_name(&self) -> &'static str {
        match self {
            Swarm::Ptz { .. } => "PTZ",
            Swarm::Disk { .. } => "disk",
        }
    }
}

/// Gains `K_ξ` of `u_ξ = K_ξ · (direction)_ξ`; a zero gain freezes that degree of freedom (the
/// default freezes everything).
///
/// ```
/// use gvcover_control::prelude::*;
/// let camera = PtzCamera::new(PtzLimits::paper());
/// let agents = [PtzAgent::new(PtzPose::from_degrees([1.0, 1.0, 1.5], 0.0, 0.0, 20.0), Uncertainty::new(0.0, 0.0))];
/// let direction = PtzGradient { x: 1.0, z: 1.0, pan: 1.0, ..PtzGradient::default() };
/// // Only the position and the pan move; the altitude's gain is zero.
/// let gains = Gains { xy: 0.5, pan: 0.1, ..Gains::default() };
/// let next = advance_ptz(&camera, &agents, &[direction], &gains, 0.2);
/// assert_eq!(next[0].pose.q.x, 1.1);
/// assert_eq!(next[0].pose.z_m, 1.5);
/// assert!((next[0].pose.pan_rad - 0.02).abs() < 1e-15);
/// assert_eq!(gains.named()[3], ("tilt", 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Gains {
    /// `K_x = K_y`, for the ground position.
    pub xy: f64,
    /// `K_z`, for the altitude (PTZ only).
    pub z: f64,
    /// `K_θ`, for the pan (PTZ only).
    pub pan: f64,
    /// `K_h`, for the tilt (PTZ only).
    pub tilt: f64,
    /// `K_δ`, for the half field of view (PTZ only).
    pub zoom: f64,
}

impl Gains {
    /// The gains with their names, in the order `xy, z, pan, tilt, zoom`.
    pub fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("xy", self.xy),
            ("z", self.z),
            ("pan", self.pan),
            ("tilt", self.tilt),
            ("zoom", self.zoom),
        ]
    }
}
