//! The `[control]` table: which control law a simulation runs, its step and duration, its gains.
//!
//! `gvcover eval` ignores it; the simulation reads it from [`Scenario::control`](crate::Scenario::control).

/// Relative tolerance with which `duration` must be a whole multiple of `dt`:
/// `|duration − round(duration / dt) · dt| ≤ STEP_MULTIPLE_REL_TOL · duration`.
pub const STEP_MULTIPLE_REL_TOL: f64 = 1e-9;

/// The control law ([`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlLaw {
    /// Gradient ascent on the objective `H`, `u_ξ = K_ξ ∂H/∂ξ` (Eqs. 30-37; Section 5.2 for PTZ
    /// cameras, and for disk sensors with GV cells).
    Gradient,
    /// Disk sensors move toward the centroid of their GV (or Voronoi) cell (Section 5.1).
    Centroid,
}

impl ControlLaw {
    /// The name used in scenario files: `gradient` or `centroid`.
    pub fn name(self) -> &'static str {
        match self {
            ControlLaw::Gradient => "gradient",
            ControlLaw::Centroid => "centroid",
        }
    }
}

/// Gains `K_ξ` of the control law, each finite and non-negative; a gain the file does not give
/// is `0` (that degree of freedom does not move).
pub use gvcover_control::Gains;

/// Validated simulation settings: `dt > 0`, `duration > 0` and a whole number of steps of `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlSpec {
    law: ControlLaw,
    dt_s: f64,
    duration_s: f64,
    steps: u64,
    monotone: bool,
    gains: Gains,
}

impl ControlSpec {
    /// Assembles settings that validation has already checked.
    pub(crate) fn new(
        law: ControlLaw,
        dt_s: f64,
        duration_s: f64,
        steps: u64,
        monotone: bool,
        gains: Gains,
    ) -> Self {
        Self {
            law,
            dt_s,
            duration_s,
            steps,
            monotone,
            gains,
        }
    }

    /// The control law.
    pub fn law(&self) -> ControlLaw {
        self.law
    }

    /// The time step `dt`, seconds.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The simulated duration, seconds.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The number of steps, `duration / dt` rounded to the nearest whole number (at least 1).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The file's `monotone` flag (default `false`): whether the simulation must not accept a step
    /// where `H` falls. Its exact use belongs to the simulation.
    pub fn monotone(&self) -> bool {
        self.monotone
    }

    /// The gains.
    pub fn gains(&self) -> Gains {
        self.gains
    }
}

/// The number of steps of `dt` in `duration`, or `None` when `duration` is not a whole multiple
/// of `dt` within [`STEP_MULTIPLE_REL_TOL`]. Both must be finite and positive.
pub(crate) fn whole_steps(dt_s: f64, duration_s: f64) -> Option<u64> {
    let n = (duration_s / dt_s).round();
    if !(n >= 1.0 && n.is_finite()) {
        return None;
    }
    // `n` is a positive whole number below 2^64 or the cast saturates; both are fine here.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let steps = n as u64;
    ((n * dt_s - duration_s).abs() <= STEP_MULTIPLE_REL_TOL * duration_s).then_some(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_step_gives_750_steps() {
        assert_eq!(whole_steps(0.2, 150.0), Some(750));
        assert_eq!(whole_steps(0.1, 30.0), Some(300));
        assert_eq!(whole_steps(0.5, 0.5), Some(1));
    }

    #[test]
    fn duration_that_is_not_a_multiple_of_dt_is_refused() {
        assert_eq!(whole_steps(0.2, 150.1), None);
        assert_eq!(whole_steps(0.3, 1.0), None);
        assert_eq!(whole_steps(1.0, 0.4), None);
        assert_eq!(whole_steps(1.0, 0.6), None);
    }
}
