//! Flown runs: each PTZ agent is a quadrotor (`gvcover-vehicle`) that flies the set-points the
//! coverage law plans, one coverage step at a time.
//!
//! The planner runs on its own (kinematic) state, as in a kinematic run; the vehicles track its
//! positions through their dynamics and controller; the partition, `H` and the coverage figures
//! are evaluated at the vehicles' actual positions (with the planned camera angles: the gimbal and
//! zoom are taken as exact). The uncertainty radii are the bound the planner assumes, so the run
//! reports whether the vehicles stayed within them of the plan after the initial transient.

use gvcover_control::Swarm;
use gvcover_geometry::Coord;
use gvcover_vehicle::nalgebra::Vector3;
use gvcover_vehicle::{TrackStep, Tracker, TrackerConfig, VehicleError};
use serde::Serialize;

/// How long after the start tracking errors do not count against the uncertainty radii, seconds.
pub const TRANSIENT_S: f64 = 2.0;

/// What a flown run reports about its vehicles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightSummary {
    /// The largest `|actual − reference|` over the run, metres (the vehicle's smooth reference).
    pub max_tracking_error_m: f64,
    /// The same after the transient.
    pub max_tracking_error_after_transient_m: f64,
    /// The largest horizontal distance between an agent's actual and planned positions after the
    /// transient, metres.
    pub max_horizontal_deviation_m: f64,
    /// The largest vertical distance between actual and planned altitudes after the transient,
    /// metres.
    pub max_vertical_deviation_m: f64,
    /// The transient left out of the two deviations, seconds.
    pub transient_s: f64,
    /// Whether, after the transient, every agent stayed within its horizontal uncertainty radius
    /// `r^q` and its vertical uncertainty `r^z` of the plan: the assumption the guaranteed
    /// footprints rest on.
    pub within_uncertainty: bool,
}

/// The vehicles of a flown run.
pub(crate) struct Fleet {
    trackers: Vec<Tracker>,
    /// The last step of each vehicle.
    last: Vec<TrackStep>,
    summary: FlightSummary,
}

fn position(swarm: &Swarm) -> Vec<(Vector3<f64>, f64, f64)> {
    match swarm {
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .map(|a| {
                let p = &a.pose;
                (
                    Vector3::new(p.q.x, p.q.y, p.z_m),
                    a.uncertainty.horizontal_m,
                    a.uncertainty.vertical_m,
                )
            })
            .collect(),
        // Validation admits vehicles for PTZ swarms only.
        Swarm::Disk { .. } => Vec::new(),
    }
}

impl Fleet {
    /// Vehicles hovering at the planned start positions.
    pub(crate) fn new(config: &TrackerConfig, planned: &Swarm) -> Result<Self, VehicleError> {
        let trackers = position(planned)
            .into_iter()
            .map(|(p, _, _)| Tracker::new(config.clone(), p))
            .collect::<Result<Vec<_>, _>>()?;
        let last = trackers
            .iter()
            .map(|t| TrackStep {
                position: t.position(),
                reference: t.reference(),
                error: Vector3::zeros(),
                max_error_m: 0.0,
            })
            .collect();
        let summary = FlightSummary {
            max_tracking_error_m: 0.0,
            max_tracking_error_after_transient_m: 0.0,
            max_horizontal_deviation_m: 0.0,
            max_vertical_deviation_m: 0.0,
            transient_s: TRANSIENT_S,
            within_uncertainty: true,
        };
        Ok(Self {
            trackers,
            last,
            summary,
        })
    }

    /// Flies every vehicle for `dt_s` toward its planned position; `t_s` is the time at the end.
    pub(crate) fn fly(&mut self, planned: &Swarm, dt_s: f64, t_s: f64) -> Result<(), VehicleError> {
        let after = t_s > TRANSIENT_S;
        for ((tracker, last), (target, rq, rz)) in self
            .trackers
            .iter_mut()
            .zip(&mut self.last)
            .zip(position(planned))
        {
            let step = tracker.track(target, dt_s)?;
            let s = &mut self.summary;
            s.max_tracking_error_m = s.max_tracking_error_m.max(step.max_error_m);
            if after {
                s.max_tracking_error_after_transient_m =
                    s.max_tracking_error_after_transient_m.max(step.max_error_m);
                let d = step.position - target;
                let (horizontal, vertical) = (d.x.hypot(d.y), d.z.abs());
                s.max_horizontal_deviation_m = s.max_horizontal_deviation_m.max(horizontal);
                s.max_vertical_deviation_m = s.max_vertical_deviation_m.max(vertical);
                if horizontal > rq || vertical > rz {
                    s.within_uncertainty = false;
                }
            }
            *last = step;
        }
        Ok(())
    }

    /// The planned swarm with every agent at its vehicle's actual position.
    pub(crate) fn actual(&self, planned: &Swarm) -> Swarm {
        let mut swarm = planned.clone();
        if let Swarm::Ptz { agents, .. } = &mut swarm {
            for (a, step) in agents.iter_mut().zip(&self.last) {
                a.pose.q = Coord {
                    x: step.position.x,
                    y: step.position.y,
                };
                a.pose.z_m = step.position.z;
            }
        }
        swarm
    }

    /// The last step of each vehicle: reference and error for `trajectory.csv`.
    pub(crate) fn last(&self) -> &[TrackStep] {
        &self.last
    }

    /// The summary so far.
    pub(crate) fn summary(&self) -> &FlightSummary {
        &self.summary
    }
}
