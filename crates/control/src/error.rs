//! Errors of the control layer.

use gvcover_partition::PartitionError;
use thiserror::Error;

/// Why a gradient, a command or a step cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// An agent's state is outside the domain where its footprint or quality is defined
    /// (non-finite values, a pose outside the camera's limits, `|h| + δ ≥ 90°`, negative radii).
    /// Its message is the partition error's, which names the agent; the cause is its source.
    /// Remedy: fix that agent.
    #[error(transparent)]
    Partition(PartitionError),
    /// The law does not apply to this kind of sensor (the centroidal law is defined for disk
    /// sensors only). Remedy: choose a law the sensor supports (`gradient` for PTZ cameras).
    #[error("the {law} law is not defined for {sensor} sensors")]
    UnsupportedLaw {
        /// The law's name.
        law: &'static str,
        /// The kind of sensor it was asked for.
        sensor: &'static str,
    },
    /// The time step is not a finite positive number. Remedy: give `dt > 0`.
    #[error("the time step must be finite and positive, got {dt_s} s")]
    InvalidStep {
        /// The step, seconds.
        dt_s: f64,
    },
    /// A gain is negative or not finite. Remedy: give finite non-negative gains (`0` freezes that
    /// degree of freedom).
    #[error("the {field} gain must be finite and non-negative, got {value}")]
    InvalidGain {
        /// Which gain.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// An agent's altitude range `[z_min + r^z, z_max − r^z]` is empty: its vertical uncertainty
    /// exceeds half the camera's altitude range. Remedy: lower `r^z` or widen `[z_min, z_max]`.
    #[error(
        "agent {index}: the altitude range [z_min + r^z, z_max − r^z] = [{min_m}, {max_m}] m is empty"
    )]
    EmptyAltitudeRange {
        /// Index of the agent, from 0.
        index: usize,
        /// `z_min + r^z`, metres.
        min_m: f64,
        /// `z_max − r^z`, metres.
        max_m: f64,
    },
    /// A motion limit (`MotionLimits`) is not positive. Remedy: give positive limits
    /// (`f64::INFINITY` for none).
    #[error("the {field} limit must be positive, got {value}")]
    InvalidLimit {
        /// Which limit.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// Scale-free gains need a region of finite positive extent and density mass. Remedy: a
    /// region with a non-zero area and a density that is not zero over it.
    #[error(
        "scale-free gains need a positive extent and density mass, got {extent_m} m and {mass}"
    )]
    InvalidScale {
        /// The region's extent, metres.
        extent_m: f64,
        /// `∫_Ω φ`.
        mass: f64,
    },
    /// An evaluation handed in does not belong to the swarm (different number of agents). Remedy:
    /// evaluate the same swarm that the gradient is asked for.
    #[error("the evaluation has {got} agents, the swarm {expected}")]
    EvaluationMismatch {
        /// Number of agents in the swarm.
        expected: usize,
        /// Number of agents in the evaluation.
        got: usize,
    },
    /// Collisions are to be avoided (`avoid_collisions`) but two agents' horizontal uncertainty
    /// disks already overlap, which the rule cannot undo. Remedy: move the agents apart, or let
    /// them separate first (`overlap = "separate"`, [`OverlapPolicy::Separate`](crate::OverlapPolicy)).
    #[error(
        "agents {a} and {b} start with overlapping uncertainty disks ({distance_m} m apart, r^q sum {needed_m} m): collision avoidance cannot part them"
    )]
    OverlappingStart {
        /// First agent, from 0.
        a: usize,
        /// Second agent.
        b: usize,
        /// The distance between their ground positions, metres.
        distance_m: f64,
        /// The sum of their horizontal uncertainty radii, metres.
        needed_m: f64,
    },
    /// An agent index names no agent of the swarm ([`Stepper::fail`](crate::Stepper::fail)).
    /// Remedy: use indices from 0 to the number of agents − 1.
    #[error("agent {index} is not in the swarm of {agents} agents")]
    UnknownAgent {
        /// The index given.
        index: usize,
        /// The number of agents.
        agents: usize,
    },
    /// Every agent would fail ([`Stepper::fail`](crate::Stepper::fail)). Remedy: keep at least
    /// one agent alive.
    #[error("all {agents} agents would fail: at least one must remain")]
    NoAgentLeft {
        /// The number of agents.
        agents: usize,
    },
}

impl From<PartitionError> for ControlError {
    fn from(e: PartitionError) -> Self {
        ControlError::Partition(e)
    }
}
