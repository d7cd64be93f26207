//! How much work a run asks for, so that the command can say so before it starts.
//!
//! The estimate is the number of agent-steps (agents × steps) times a measured cost per
//! agent-step: about 0.13 ms for PTZ cameras (the six-agent Section 5.2 square takes 0.57 s for
//! 750 steps on one core of the reference machine, and `ptz_step/1000` 120 ms,
//! `docs/performance.md`), about 0.07 ms for disk sensors (`gv_step/1000`: 67 ms), and twice that
//! for flown runs (the partition is evaluated at the planned and at the
//! actual positions). It is a rough figure, right within a factor of a few, and it is only used to
//! ask for confirmation: a run whose estimate exceeds [`CONFIRM_ABOVE_S`] needs `--yes`.

use std::fmt;

use crate::{Scenario, Swarm};

/// Runs estimated to take longer than this, in seconds, need `--yes`.
pub const CONFIRM_ABOVE_S: f64 = 1800.0;

/// Measured cost of one PTZ agent-step, seconds (see the module docs).
pub const PTZ_AGENT_STEP_S: f64 = 0.13e-3;

/// Measured cost of one disk agent-step, seconds.
pub const DISK_AGENT_STEP_S: f64 = 0.07e-3;

/// The estimated work of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Agents.
    pub agents: usize,
    /// Steps.
    pub steps: u64,
    /// Estimated wall time on one core, seconds.
    pub seconds: f64,
}

impl Estimate {
    /// Whether the run needs `--yes`.
    pub fn needs_confirmation(&self) -> bool {
        self.seconds > CONFIRM_ABOVE_S
    }
}

impl fmt::Display for Estimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} agents × {} steps, estimated {:.0} s on one core (more than the {:.0} s limit)",
            self.agents, self.steps, self.seconds, CONFIRM_ABOVE_S
        )
    }
}

/// The estimate for `scenario`'s `[control]` settings (no steps without one).
pub fn estimate(scenario: &Scenario) -> Estimate {
    let steps = scenario.control().map_or(0, |c| c.steps());
    let agents = scenario.swarm().len();
    let per = match scenario.swarm() {
        Swarm::Ptz { .. } => PTZ_AGENT_STEP_S,
        Swarm::Disk { .. } => DISK_AGENT_STEP_S,
    } * if scenario.vehicle().is_some() {
        2.0
    } else {
        1.0
    };
    // Agent counts and steps far below 2^53: the conversions are exact.
    #[allow(clippy::cast_precision_loss)]
    let seconds = agents as f64 * steps as f64 * per;
    Estimate {
        agents,
        steps,
        seconds,
    }
}
