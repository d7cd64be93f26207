//! A planned mission in the local frame: per agent, where it takes off and the stations it flies
//! to, with the camera pointing at each; the input of every export format.
//!
//! Conventions (docs/missions.md): `x` east and `y` north in metres in the [`LocalFrame`]; `z` the
//! altitude above the take-off point (MAVLink's `GLOBAL_RELATIVE_ALT`); the pan `θ` is the angle
//! of the tilt direction counter-clockwise from east; the tilt `h` is signed, from nadir, toward
//! `(cos θ, sin θ)`; `δ` the half field of view of the cone.

use gvcover_geometry::Coord;

use crate::{LocalFrame, compass_deg};

/// One pose of an agent to fly to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Ground position (east, north), metres.
    pub q: Coord<f64>,
    /// Altitude above the take-off point, metres.
    pub z_m: f64,
    /// Pan `θ`, radians counter-clockwise from east.
    pub pan_rad: f64,
    /// Signed tilt from nadir `h`, radians.
    pub tilt_rad: f64,
    /// Half field of view `δ`, radians.
    pub half_fov_rad: f64,
    /// The focal length that gives `δ`, millimetres, for a camera with a known sensor.
    pub focal_mm: Option<f64>,
}

impl Station {
    /// The gimbal pitch, degrees: 0 level, −90 straight down (`|h| − 90`).
    pub fn gimbal_pitch_deg(&self) -> f64 {
        self.tilt_rad.abs().to_degrees() - 90.0
    }

    /// The gimbal's compass yaw, degrees clockwise from north in `[0, 360)`: the direction the
    /// camera leans toward (`θ` for `h ≥ 0`, `θ + π` for `h < 0`). At `h = 0` the camera looks
    /// straight down and the yaw only turns the image; it is still `θ`.
    pub fn gimbal_yaw_deg(&self) -> f64 {
        let toward = if self.tilt_rad < 0.0 {
            self.pan_rad + std::f64::consts::PI
        } else {
            self.pan_rad
        };
        compass_deg(toward)
    }

    /// The yaw as MAVLink's gimbal commands take it, degrees in `(−180, 180]`.
    pub fn gimbal_yaw_signed_deg(&self) -> f64 {
        let y = self.gimbal_yaw_deg();
        if y > 180.0 { y - 360.0 } else { y }
    }
}

/// One agent's mission.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentMission {
    /// The agent's index in the scenario, from 0.
    pub agent: usize,
    /// The take-off point on the ground (east, north), metres.
    pub launch: Coord<f64>,
    /// The stations in flying order; the last is the planned end pose.
    pub stations: Vec<Station>,
    /// Horizontal uncertainty radius `r^q`, metres.
    pub horizontal_m: f64,
    /// Vertical uncertainty `r^z`, metres.
    pub vertical_m: f64,
}

/// A swarm's mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// The frame of the local coordinates.
    pub frame: LocalFrame,
    /// The region's exterior ring (the inclusion geofence), metres, not closed.
    pub outer: Vec<Coord<f64>>,
    /// Its holes and no-fly zones (exclusion geofences), metres, not closed.
    pub holes: Vec<Vec<Coord<f64>>>,
    /// The agents, in index order.
    pub agents: Vec<AgentMission>,
    /// Hold time at the last station, seconds.
    pub hold_s: f64,
    /// Horizontal cruise speed the legs are flown at, m/s.
    pub speed_m_s: f64,
    /// Climb rate of the take-off, m/s.
    pub climb_m_s: f64,
}

impl Mission {
    /// `[lon, lat]` of a local point.
    pub fn lonlat(&self, p: Coord<f64>) -> [f64; 2] {
        self.frame.to_lonlat(p)
    }
}
