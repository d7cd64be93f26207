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

/// Per-step caps on the motion (`[control.limits]`), in SI units and radians per second.
pub use gvcover_control::MotionLimits;

/// What agents whose uncertainty disks overlap do (`control.overlap`): `paper` or `separate`.
pub use gvcover_control::OverlapPolicy;

/// How `[control.gains]` is read (`control.gains.scale`, docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GainScale {
    /// The gains are the `K_ξ` of `u_ξ = K_ξ ∂H/∂ξ` as they are (the paper's values; the default).
    #[default]
    Absolute,
    /// The gains are relative to the region: lengths times `D²/M`, angles times `1/M`, with `D`
    /// the region's extent and `M = ∫_Ω φ` ([`gvcover_control::region_gains`]), so that the same
    /// numbers give the same motion at every scale.
    Region,
}

impl GainScale {
    /// The name used in scenario files: `absolute` or `region`.
    pub fn name(self) -> &'static str {
        match self {
            GainScale::Absolute => "absolute",
            GainScale::Region => "region",
        }
    }
}

/// Validated simulation settings: `dt > 0`, `duration > 0` and a whole number of steps of `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlSpec {
    law: ControlLaw,
    dt_s: f64,
    duration_s: f64,
    steps: u64,
    monotone: bool,
    gains: Gains,
    gain_scale: GainScale,
    limits: MotionLimits,
    keep_in_region: bool,
    avoid_collisions: bool,
    overlap: OverlapPolicy,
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
            gain_scale: GainScale::Absolute,
            limits: MotionLimits::UNLIMITED,
            keep_in_region: false,
            avoid_collisions: false,
            overlap: OverlapPolicy::Paper,
        }
    }

    /// The same settings with `avoid_collisions` and `overlap` set (issue 17 part 5).
    pub(crate) fn with_collisions(self, avoid_collisions: bool, overlap: OverlapPolicy) -> Self {
        Self {
            avoid_collisions,
            overlap,
            ..self
        }
    }

    /// `control.avoid_collisions` (default `false`): every step keeps the agents' horizontal
    /// uncertainty disks apart, along the move and at its end (`gvcover_control::Collisions`).
    pub fn avoid_collisions(&self) -> bool {
        self.avoid_collisions
    }

    /// `control.overlap` (default `paper`): what agents whose uncertainty disks overlap do.
    pub fn overlap(&self) -> OverlapPolicy {
        self.overlap
    }

    /// The same settings with gains read as `scale` and the motion capped by `limits`.
    pub(crate) fn with_scale_and_limits(self, gain_scale: GainScale, limits: MotionLimits) -> Self {
        Self {
            gain_scale,
            limits,
            ..self
        }
    }

    /// The same settings with `keep_in_region` set.
    pub(crate) fn with_keep_in_region(self, keep_in_region: bool) -> Self {
        Self {
            keep_in_region,
            ..self
        }
    }

    /// `control.keep_in_region` (default `false`): every step keeps each agent's horizontal
    /// uncertainty disk in the region and out of its holes (`gvcover_control::KeepIn`).
    pub fn keep_in_region(&self) -> bool {
        self.keep_in_region
    }

    /// How the file's gains are read (`control.gains.scale`).
    pub fn gain_scale(&self) -> GainScale {
        self.gain_scale
    }

    /// The per-step motion limits (`[control.limits]`; unlimited without it).
    pub fn limits(&self) -> MotionLimits {
        self.limits
    }

    /// The gains `K_ξ` the stepper applies over `region` with density `density`: the file's gains
    /// as they are, or made absolute by [`gvcover_control::region_gains`].
    pub fn stepper_gains(
        &self,
        region: &gvcover_geometry::Region,
        density: &gvcover_geometry::Density,
    ) -> Result<Gains, gvcover_control::ControlError> {
        match self.gain_scale {
            GainScale::Absolute => Ok(self.gains),
            GainScale::Region => gvcover_control::region_gains(
                self.gains,
                region.extent(),
                density.integrate(region.multi_polygon()),
            ),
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

    /// The gains as the file gives them (see [`ControlSpec::gain_scale`] and
    /// [`ControlSpec::stepper_gains`]).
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
