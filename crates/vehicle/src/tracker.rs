//! One vehicle flying to its successive planned set-points: reference, controller and
//! integrator together.
//!
//! Each [`Tracker::track`] call is one coverage step: the planner's new set-point, and the time
//! until the next one. The tracker
//!
//! 1. estimates the set-point's velocity as `(target − previous target) / duration` if that is
//!    within the speed cap, and takes zero otherwise: a set-point that jumps farther than the
//!    vehicle may fly in one step is a destination to stop at, not a moving point to keep pace
//!    with;
//! 2. re-plans the [`Quintic`] reference from the current reference state (position, velocity,
//!    acceleration) to the set-point, arriving with that velocity, over the coverage step or
//!    longer if the speed or acceleration cap requires ([`Quintic::plan_within`]). When that
//!    direct segment takes longer than the coverage step, or no single quintic meets the caps
//!    (it happens when the reference is accelerating and the set-point turns back), it also
//!    tries stopping first ([`Quintic::brake_within`]; nothing to do from rest), then going
//!    from rest to the set-point: by one segment ([`Quintic::plan`]) or, to stop there, by a
//!    cruise at the speed cap between two ramps ([`Quintic::cruise`]), whichever is sooner.
//!    Each piece but the cruise lasts at least the coverage step, and the tracker flies
//!    whichever of the direct segment and the stop-and-go arrives sooner, as a queue of
//!    segments ([`Tracker::segments`]). A single quintic from a reference moving away from the
//!    set-point spends about half the speed cap undoing the start velocity (its velocity is
//!    `(1 − s)² [30 D/T s² − |v0| (1 + 2s − 15s²)]` with `s = t/T`), so it can take twice as
//!    long as stopping and starting again; and from rest it averages only 8/15 of the cap. A
//!    set-point unchanged from the previous call, with the same arrival velocity, keeps the
//!    current reference; so does a re-plan that neither way can make within the caps (a stop
//!    can fail when the acceleration points along a velocity near the cap): the current
//!    segment meets them and ends with zero acceleration, from where a re-plan always can. So
//!    the reference never exceeds the caps, starting from rest;
//! 3. flies `duration / inner_dt` inner steps: at the start of each, the controller computes
//!    the input from the state and the reference at that instant, and RK4 integrates the
//!    vehicle over the inner step with the input held.

use std::collections::VecDeque;

use nalgebra::Vector3;

use crate::controller::{TrackingGains, geometric_control};
use crate::dynamics::State;
use crate::error::{VehicleError, all_finite, finite, positive};
use crate::integrator::rk4_step;
use crate::params::VehicleParams;
use crate::reference::{Quintic, ReferenceLimits, ReferencePoint};

/// Relative distance of `duration / inner_dt` from an integer accepted as a whole number of
/// inner steps (`0.2 / 0.002` is `100.00000000000001` in floating point).
pub const WHOLE_STEPS_TOLERANCE: f64 = 1e-6;

/// Everything a [`Tracker`] needs: the vehicle, the controller gains, the inner step and the
/// reference's caps.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerConfig {
    /// The vehicle.
    pub params: VehicleParams,
    /// The controller gains.
    pub gains: TrackingGains,
    /// The integrator's (and the controller's) step, seconds.
    pub inner_dt_s: f64,
    /// The reference's speed cap, m/s.
    pub max_speed_m_s: f64,
    /// The reference's acceleration cap, m/s².
    pub max_acceleration_m_s2: f64,
    /// The constant desired heading `ψ_d` (angle of the body `x` axis from world `x`), radians.
    pub heading_rad: f64,
}

impl Default for TrackerConfig {
    /// The Crazyflie 2.0 with its default gains, 2 ms inner steps, 1 m/s and 2 m/s² caps,
    /// heading 0.
    fn default() -> Self {
        Self {
            params: VehicleParams::default(),
            gains: TrackingGains::default(),
            inner_dt_s: 0.002,
            max_speed_m_s: 1.0,
            max_acceleration_m_s2: 2.0,
            heading_rad: 0.0,
        }
    }
}

impl TrackerConfig {
    /// Checks the vehicle, the gains, the step and the caps.
    pub fn validate(&self) -> Result<(), VehicleError> {
        self.params.validate()?;
        self.gains.validate()?;
        positive("inner_dt_s", self.inner_dt_s)?;
        positive("max_speed_m_s", self.max_speed_m_s)?;
        positive("max_acceleration_m_s2", self.max_acceleration_m_s2)?;
        finite("heading_rad", self.heading_rad)?;
        Ok(())
    }

    fn limits(&self) -> ReferenceLimits {
        ReferenceLimits {
            max_speed_m_s: self.max_speed_m_s,
            max_acceleration_m_s2: self.max_acceleration_m_s2,
        }
    }
}

/// The outcome of one [`Tracker::track`] call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackStep {
    /// The vehicle's position at the end, metres.
    pub position: Vector3<f64>,
    /// The smooth reference's position at the end (not the set-point), metres.
    pub reference: Vector3<f64>,
    /// `position − reference` at the end, metres.
    pub error: Vector3<f64>,
    /// The largest `|position − reference|` at the ends of the inner steps, metres.
    pub max_error_m: f64,
}

/// One vehicle following its planned set-points.
#[derive(Debug, Clone)]
pub struct Tracker {
    config: TrackerConfig,
    state: State,
    /// The reference: the segment being followed, then the ones queued after it, each starting
    /// from the end state of the one before. Never empty.
    segments: VecDeque<Quintic>,
    /// Time since the start of the first segment, seconds.
    segment_time_s: f64,
    last_target: Vector3<f64>,
}

impl Tracker {
    /// A tracker hovering at rest, level, at `start`, its reference standing there.
    pub fn new(config: TrackerConfig, start: Vector3<f64>) -> Result<Self, VehicleError> {
        config.validate()?;
        all_finite("start", start.iter())?;
        Ok(Self {
            config,
            state: State::at_rest(start),
            segments: VecDeque::from([Quintic::hold(start)]),
            segment_time_s: 0.0,
            last_target: start,
        })
    }

    /// Flies for `duration_s` toward the new planned set-point `target`, the reference
    /// re-planned from its current state (see the [module documentation](self)).
    ///
    /// `duration_s` must be a whole number of inner steps (zero is allowed and flies nothing).
    /// Errors: a non-finite `target` or `duration_s`, a negative `duration_s`, or one that is
    /// not a whole number of steps; the tracker is unchanged then.
    pub fn track(
        &mut self,
        target: Vector3<f64>,
        duration_s: f64,
    ) -> Result<TrackStep, VehicleError> {
        all_finite("target", target.iter())?;
        let steps = self.whole_steps(duration_s)?;
        if steps > 0 {
            self.replan(target, duration_s);
        }
        let dt = self.config.inner_dt_s;
        let mut max_error_m: f64 = 0.0;
        for _ in 0..steps {
            let desired = self.desired();
            let control = geometric_control(
                &self.config.params,
                &self.config.gains,
                &self.state,
                &desired,
                self.config.heading_rad,
            );
            self.state = rk4_step(&self.config.params, &self.state, &control.input, dt);
            self.segment_time_s += dt;
            self.advance();
            let error = self.state.position_m - self.reference();
            max_error_m = max_error_m.max(error.norm());
        }
        let reference = self.reference();
        let position = self.state.position_m;
        Ok(TrackStep {
            position,
            reference,
            error: position - reference,
            max_error_m,
        })
    }

    /// The vehicle's position, metres.
    pub fn position(&self) -> Vector3<f64> {
        self.state.position_m
    }

    /// The smooth reference's position now, metres.
    pub fn reference(&self) -> Vector3<f64> {
        self.desired().position_m
    }

    /// The vehicle's full state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The configuration.
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// The reference segment being followed.
    pub fn segment(&self) -> &Quintic {
        &self.segments[0]
    }

    /// The segment being followed, then those queued after it (a stop before the way to the
    /// set-point; see the [module documentation](self)).
    pub fn segments(&self) -> impl ExactSizeIterator<Item = &Quintic> {
        self.segments.iter()
    }

    /// The reference now.
    fn desired(&self) -> ReferencePoint {
        self.segments[0].sample(self.segment_time_s)
    }

    /// Moves on to the next queued segment once the current one has ended.
    fn advance(&mut self) {
        while self.segments.len() > 1 && self.segment_time_s >= self.segments[0].duration_s() {
            self.segment_time_s -= self.segments[0].duration_s();
            self.segments.pop_front();
        }
    }

    /// `duration_s / inner_dt_s` as a whole number.
    fn whole_steps(&self, duration_s: f64) -> Result<usize, VehicleError> {
        let dt = self.config.inner_dt_s;
        let not_whole = VehicleError::NotWholeSteps {
            duration_s,
            inner_dt_s: dt,
        };
        finite("duration_s", duration_s)?;
        if duration_s < 0.0 {
            return Err(VehicleError::Negative {
                field: "duration_s",
                value: duration_s,
            });
        }
        let ratio = duration_s / dt;
        let steps = ratio.round();
        if (ratio - steps).abs() > WHOLE_STEPS_TOLERANCE * steps.max(1.0) || steps > u32::MAX as f64
        {
            return Err(not_whole);
        }
        Ok(steps as usize)
    }

    /// Steps 1 and 2 of the module documentation.
    fn replan(&mut self, target: Vector3<f64>, duration_s: f64) {
        let moved = target - self.last_target;
        let arrival = if moved.norm() <= self.config.max_speed_m_s * duration_s {
            moved / duration_s
        } else {
            Vector3::zeros()
        };
        self.last_target = target;
        let last = &self.segments[self.segments.len() - 1];
        if target == last.end_position_m() && arrival == last.end_velocity_m_s() {
            return;
        }
        let start = self.desired();
        let limits = self.config.limits();
        let direct = Quintic::plan_within(&start, target, arrival, duration_s, &limits);
        // Nothing arrives sooner than a direct segment of the coverage step itself.
        let direct_is_shortest = direct
            .as_ref()
            .is_some_and(|q| q.duration_s() <= duration_s);
        let stop_first = if direct_is_shortest {
            None
        } else {
            stop_then_go(&start, target, arrival, duration_s, &limits)
        };
        let plan = match (direct, stop_first) {
            (Some(q), Some(s)) if total_duration_s(&s) < q.duration_s() => s,
            (Some(q), _) => VecDeque::from([q]),
            (None, Some(s)) => s,
            (None, None) => return,
        };
        self.segments = plan;
        self.segment_time_s = 0.0;
    }
}

/// The reference brought to rest within the caps in at least `duration_s`
/// ([`Quintic::brake_within`]; nothing if it is at rest), then the quickest way from rest to
/// `target` arriving with `arrival`: a single segment ([`Quintic::plan`], which from rest always
/// meets the caps) lasting at least `duration_s`, or, to stop there, a cruise at the speed cap
/// ([`Quintic::cruise`]) if it arrives sooner. `None` if no stop meets the caps.
fn stop_then_go(
    start: &ReferencePoint,
    target: Vector3<f64>,
    arrival: Vector3<f64>,
    duration_s: f64,
    limits: &ReferenceLimits,
) -> Option<VecDeque<Quintic>> {
    let mut plan = VecDeque::new();
    let at_rest =
        if start.velocity_m_s == Vector3::zeros() && start.acceleration_m_s2 == Vector3::zeros() {
            ReferencePoint::at_rest(start.position_m)
        } else {
            let stop = Quintic::brake_within(start, duration_s, limits)?;
            let end = stop.sample(stop.duration_s());
            plan.push_back(stop);
            end
        };
    let go = Quintic::plan(&at_rest, target, arrival, duration_s, limits);
    let cruise = if arrival == Vector3::zeros() {
        Quintic::cruise(at_rest.position_m, target, duration_s, limits)
    } else {
        None
    };
    match cruise {
        Some(c) if c.iter().map(Quintic::duration_s).sum::<f64>() < go.duration_s() => {
            plan.extend(c);
        }
        _ => plan.push_back(go),
    }
    Some(plan)
}

/// How long the segments last together, seconds.
fn total_duration_s(plan: &VecDeque<Quintic>) -> f64 {
    plan.iter().map(Quintic::duration_s).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unchanged_setpoint_keeps_the_segment() {
        let mut t = Tracker::new(TrackerConfig::default(), Vector3::zeros()).unwrap();
        let half = Vector3::new(0.5, 0.0, 0.0);
        t.track(half, 0.2).unwrap();
        let first = t.segment().clone();
        // A 0.5 m jump is beyond one step at 1 m/s: the reference stops at the set-point, in the
        // rest-to-rest time √(5.77 D / a_max) = 1.2 s (too short a way for a cruise).
        assert_eq!(t.segments().len(), 1);
        assert_eq!(first.end_velocity_m_s(), Vector3::zeros());
        let expected_s = (crate::reference::REST_TO_REST_PEAK_ACCELERATION * 0.5 / 2.0).sqrt();
        assert!((first.duration_s() - expected_s).abs() < 1e-12);
        t.track(half, 0.2).unwrap();
        assert_eq!(t.segment(), &first);
        assert!((t.segment_time_s - 0.4).abs() < 1e-12);
    }

    #[test]
    fn far_setpoint_is_reached_cruising_at_the_speed_cap() {
        let mut t = Tracker::new(TrackerConfig::default(), Vector3::zeros()).unwrap();
        t.track(Vector3::x(), 0.2).unwrap();
        // 1 m from rest: ramps of 0.75 s to and from 1 m/s (0.375 m each) around 0.25 s of
        // cruise, 1.75 s against the single quintic's 15/8 s.
        let durations: Vec<f64> = t.segments().map(Quintic::duration_s).collect();
        assert_eq!(durations.len(), 3);
        for (d, expected) in durations.iter().zip([0.75, 0.25, 0.75]) {
            assert!((d - expected).abs() < 1e-12, "{durations:?}");
        }
        let last = t.segments().last().unwrap().clone();
        assert_eq!(last.end_position_m(), Vector3::x());
        // The queue moves on as the segments end, and an unchanged set-point keeps it.
        for _ in 0..3 {
            t.track(Vector3::x(), 0.2).unwrap();
        }
        assert_eq!(t.segments().len(), 2);
        assert!((t.segment_time_s - 0.05).abs() < 1e-9);
        for _ in 0..5 {
            t.track(Vector3::x(), 0.2).unwrap();
        }
        assert_eq!(t.segment(), &last);
        assert!((t.reference() - Vector3::x()).norm() < 1e-12);
    }

    #[test]
    fn slowly_moving_setpoint_is_met_with_its_velocity() {
        let mut t = Tracker::new(TrackerConfig::default(), Vector3::zeros()).unwrap();
        t.track(Vector3::new(0.02, 0.0, 0.0), 0.2).unwrap();
        let arrival = t.segment().end_velocity_m_s();
        assert!(
            (arrival - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-15,
            "{arrival}"
        );
        assert!((t.segment().duration_s() - 0.2).abs() < 1e-12);
    }

    #[test]
    fn whole_steps_accepts_rounding_and_rejects_fractions() {
        let t = Tracker::new(TrackerConfig::default(), Vector3::zeros()).unwrap();
        assert_eq!(t.whole_steps(0.2), Ok(100));
        assert_eq!(t.whole_steps(0.0), Ok(0));
        assert!(t.whole_steps(0.003).is_err());
    }
}
