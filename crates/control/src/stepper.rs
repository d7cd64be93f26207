//! The explicit stepper: single integrators (Eq. 7), one Euler step of `dt` per call, then the
//! state limits of [`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7) (the stepper).
//!
//! A step moves every agent by `dt · K ⊙ v`, `v` the law's direction at the current state
//! ([`Velocities`]) and `K` the [`Gains`] (`K_xy` for both ground coordinates). Then, for PTZ
//! cameras:
//!
//! - `z` is clamped to `[z_min + r^z, z_max − r^z]` (per agent's `r^z`), so that the whole
//!   uncertainty interval stays within the altitude limits;
//! - `δ` is clamped to `[δ_min, δ_max]`, and below `90° − 2 ·` [`HORIZON_MARGIN_RAD`];
//! - `|h|` is clamped to `h_max`, and further to `90° − δ −` [`HORIZON_MARGIN_RAD`], so that
//!   `|h| + δ` stays strictly below `90°` and the footprint stays bounded ([`docs/model.md` §1](https://github.com/gvcover/gvcover/blob/main/docs/model.md#1-ptz-footprint-eqs-2-6)
//!   makes a state beyond the horizon invalid input; the stepper never produces one);
//! - the pan is not wrapped, and ground positions are not confined to `Ω` (the paper's case 2
//!   leaves some outside).
//!
//! Before the state limits, the displacement of each step is capped by the stepper's
//! [`MotionLimits`] (horizontal speed, climb and descent rates, pan, tilt and zoom rates; none by
//! default, set with [`Stepper::with_limits`]), and with [`Stepper::with_keep_in_region`] each
//! agent's uncertainty disk is kept in the region and out of its holes ([`KeepIn`]). With
//! [`Stepper::with_collisions`] overlapping agents first separate and no two uncertainty disks
//! overlap along or at the end of a step ([`crate::collide`]), failed agents ([`Stepper::fail`])
//! included, as obstacles that no longer move. [`Stepper::step_with`] applies these rules and
//! `keep_in_region` to the caller's velocities too: the velocities are the caller's, the safety
//! rules the scenario's.
//!
//! Disk sensors move in `x, y` only. The limits apply after every step whatever the gains, so a
//! state that starts outside them is brought inside by the first step.
//!
//! **Monotone mode.** Explicit steps can overshoot and lower `H`. With
//! [`StepperConfig::monotone`], a step after which `H` is lower than before is retried with half the
//! step, up to [`StepperConfig::max_halvings`] times; the last try is accepted whatever its `H`,
//! and [`StepReport::halvings`] records how many halvings the step took. The clock still advances
//! by the full `dt` (a halving shortens the displacement of that control period, as a smaller gain
//! would), so a run of `n` steps always ends at `t = n · dt`.
//!
//! **Noisy localisation.** With [`Stepper::with_localisation`] the state is the truth and the
//! law, the monotone test and [`Stepper::evaluation`] see the estimate
//! ([`crate::localisation`]); the displacement computed at the estimate moves the truth, with the
//! limits above acting on the truth. The collision rules are the planner's: they see the
//! estimate, each centre known within its `r^q` of the truth, and limit its move so that the
//! *true* uncertainty disks never overlap ([`crate::collide`]).
//!
//! Everything is deterministic: the same inputs give the same states bit for bit.

use std::f64::consts::FRAC_PI_2;

use gvcover_collide::Estimated;
use gvcover_geometry::{Coord, Density, Region, Tolerance};
use std::sync::Mutex;

use gvcover_partition::{
    Evaluation, PtzAgent, PtzReuse, Retain, evaluate_disk, evaluate_ptz, evaluate_ptz_reusing,
};
use gvcover_sensing::{DiskAgent, PtzCamera};

use crate::collide::Step;
use crate::{
    Collisions, ControlError, ControlLaw, Gains, KeepIn, Localisation, MotionLimits, OverlapPolicy,
    PtzGradient, Swarm, Velocities,
};

/// How far below the horizon the stepper keeps `|h| + δ`, radians.
pub const HORIZON_MARGIN_RAD: f64 = 1e-6;

/// Settings of a [`Stepper`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperConfig {
    /// The step `dt`, seconds; finite and positive.
    pub dt_s: f64,
    /// The gains, finite and non-negative.
    pub gains: Gains,
    /// Whether to halve a step after which `H` fell (module docs).
    pub monotone: bool,
    /// The most halvings of one step in monotone mode.
    pub max_halvings: u32,
}

impl Default for StepperConfig {
    /// `dt = 0.2 s` (Section 5.2), all gains zero, not monotone, at most 10 halvings.
    fn default() -> Self {
        Self {
            dt_s: 0.2,
            gains: Gains::default(),
            monotone: false,
            max_halvings: 10,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The time after the step, seconds (`steps · dt`).
    pub t_s: f64,
    /// `H` after the step.
    pub h: f64,
    /// The coverage after the step ([`Evaluation::coverage`]).
    pub coverage: f64,
    /// The quality ratio after the step ([`Evaluation::quality_ratio`]).
    pub quality_ratio: f64,
    /// `H_after − H_before`: negative when the step lowered `H`.
    pub h_change: f64,
    /// How many times the step was halved (monotone mode; 0 otherwise).
    pub halvings: u32,
}

/// Owns a swarm and advances it under a control law; it does not read any clock.
pub struct Stepper {
    region: Region,
    density: Density,
    swarm: Swarm,
    law: Box<dyn ControlLaw>,
    config: StepperConfig,
    limits: MotionLimits,
    keep_in: Option<KeepIn>,
    collisions: Option<Collisions>,
    tol: Tolerance,
    steps: u64,
    evaluation: Evaluation,
    velocities: Velocities,
    /// Noisy localisation ([`crate::localisation`]): the source of the estimates and the current
    /// estimate, which `evaluation` and `velocities` are of.
    localisation: Option<(Box<dyn Localisation>, Swarm)>,
    /// What one PTZ evaluation leaves for the next ([`gvcover_partition::reuse`]); it changes no
    /// result. In a mutex so that the evaluations stay `&self`.
    reuse: Mutex<PtzReuse>,
    /// The failed agents ([`Stepper::fail`]): obstacles of the collision rules.
    obstacles: Vec<Estimated>,
}

impl std::fmt::Debug for Stepper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stepper")
            .field("law", &self.law.name())
            .field("config", &self.config)
            .field("steps", &self.steps)
            .field("swarm", &self.swarm)
            .finish_non_exhaustive()
    }
}

impl Stepper {
    /// A stepper at `t = 0`; evaluates the initial state and the law's direction there.
    ///
    /// Errors for an invalid step or gain, an empty altitude range, an agent state whose footprint
    /// is not defined, or a law that does not apply to the swarm.
    pub fn new(
        region: Region,
        density: Density,
        swarm: Swarm,
        law: Box<dyn ControlLaw>,
        config: StepperConfig,
        tol: Tolerance,
    ) -> Result<Self, ControlError> {
        if !(config.dt_s > 0.0 && config.dt_s.is_finite()) {
            return Err(ControlError::InvalidStep { dt_s: config.dt_s });
        }
        for (field, value) in config.gains.named() {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(ControlError::InvalidGain { field, value });
            }
        }
        if let Swarm::Ptz { camera, agents } = &swarm {
            for (index, a) in agents.iter().enumerate() {
                let (min_m, max_m) = altitude_range(camera, a);
                if !(min_m <= max_m) {
                    return Err(ControlError::EmptyAltitudeRange {
                        index,
                        min_m,
                        max_m,
                    });
                }
            }
        }
        let mut reuse = PtzReuse::default();
        let (evaluation, velocities) =
            evaluate_and_steer(&*law, &region, &density, &swarm, &tol, &mut reuse)?;
        Ok(Self {
            region,
            density,
            swarm,
            law,
            config,
            limits: MotionLimits::UNLIMITED,
            keep_in: None,
            collisions: None,
            tol,
            steps: 0,
            evaluation,
            velocities,
            localisation: None,
            reuse: Mutex::new(reuse),
            obstacles: Vec::new(),
        })
    }

    /// The same stepper with noisy localisation ([`crate::localisation`]): from now on the state
    /// is the truth, and the law, the monotone test and [`evaluation`](Self::evaluation) see
    /// `localisation`'s estimate of it, drawn anew at every step. Errors as [`Stepper::new`] for
    /// an estimate whose footprint is not defined.
    pub fn with_localisation(
        mut self,
        localisation: Box<dyn Localisation>,
    ) -> Result<Self, ControlError> {
        let (estimate, evaluation) = self.planned(&self.swarm, self.steps, Some(&*localisation))?;
        self.velocities = self.law.velocities_evaluated(
            &self.region,
            &self.density,
            estimate.as_ref().unwrap_or(&self.swarm),
            &evaluation,
            &self.tol,
        )?;
        self.evaluation = evaluation;
        self.localisation = estimate.map(|e| (localisation, e));
        Ok(self)
    }

    /// What the planner sees of `truth` at step `step` (the estimate of `localisation` if
    /// `Some`, or the truth itself) and what `work` makes of it with the stepper's reuse cache.
    fn seen_by_planner<T>(
        &self,
        truth: &Swarm,
        step: u64,
        localisation: Option<&dyn Localisation>,
        work: impl FnOnce(&Swarm, &mut PtzReuse) -> Result<T, ControlError>,
    ) -> Result<(Option<Swarm>, T), ControlError> {
        let estimate = localisation.map(|l| l.estimate(step, truth));
        let seen = estimate.as_ref().unwrap_or(truth);
        let mut reuse = self
            .reuse
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let done = work(seen, &mut reuse)?;
        Ok((estimate, done))
    }

    /// What the planner sees of `truth` at step `step`, and its evaluation
    /// ([`seen_by_planner`](Self::seen_by_planner)).
    fn planned(
        &self,
        truth: &Swarm,
        step: u64,
        localisation: Option<&dyn Localisation>,
    ) -> Result<(Option<Swarm>, Evaluation), ControlError> {
        self.seen_by_planner(truth, step, localisation, |seen, reuse| {
            evaluate_swarm_reusing(&self.region, &self.density, seen, &self.tol, reuse)
        })
    }

    /// [`planned`](Self::planned) and the law's directions for what the planner sees: in one
    /// pass where the law can ([`ControlLaw::evaluate_with_velocities`]: the gradient law on a
    /// disk swarm, whose evaluation then keeps no covered cell), otherwise the evaluation and
    /// then [`ControlLaw::velocities_evaluated`]. The same results bit for bit either way.
    fn planned_with_velocities(
        &self,
        truth: &Swarm,
        step: u64,
        localisation: Option<&dyn Localisation>,
    ) -> Result<(Option<Swarm>, Evaluation, Velocities), ControlError> {
        let (estimate, (e, v)) =
            self.seen_by_planner(truth, step, localisation, |seen, reuse| {
                evaluate_and_steer(
                    &*self.law,
                    &self.region,
                    &self.density,
                    seen,
                    &self.tol,
                    reuse,
                )
            })?;
        Ok((estimate, e, v))
    }

    /// The source of the estimates, if any.
    fn localisation(&self) -> Option<&dyn Localisation> {
        self.localisation.as_ref().map(|(l, _)| &**l)
    }

    /// The swarm the planner sees: the estimate of the state with noisy localisation
    /// ([`with_localisation`](Self::with_localisation)), otherwise the state itself.
    pub fn estimate(&self) -> &Swarm {
        self.localisation.as_ref().map_or(&self.swarm, |(_, e)| e)
    }

    /// The same stepper with the displacement of every later step capped by `limits` (module
    /// docs). Errors for a limit that is not positive.
    ///
    /// ```
    /// use gvcover_control::MotionLimits;
    /// use gvcover_control::prelude::*;
    /// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
    /// let tol = Tolerance::for_region(&region);
    /// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([0.2, 2.0], 0.5, 0.0)]);
    /// let gains = Gains { xy: 10.0, ..Gains::default() };
    /// let config = StepperConfig { dt_s: 0.2, gains, ..StepperConfig::default() };
    /// let limits = MotionLimits { horizontal_speed_m_s: 0.1, ..MotionLimits::UNLIMITED };
    /// let mut stepper = Stepper::new(region, Density::Uniform, swarm, Box::new(GradientLaw), config, tol)
    ///     .unwrap()
    ///     .with_limits(limits)
    ///     .unwrap();
    /// stepper.step().unwrap();
    /// // The gradient asks for 0.2 s × 10 × 0.92 m/s; the vehicle flies 0.1 m/s for 0.2 s.
    /// let q = stepper.swarm().disk_agents().unwrap()[0].q;
    /// assert!(((q.x - 0.2).hypot(q.y - 2.0) - 0.02).abs() < 1e-12, "{q:?}");
    /// assert!(q.x > 0.2);
    /// ```
    pub fn with_limits(mut self, limits: MotionLimits) -> Result<Self, ControlError> {
        limits.check()?;
        self.limits = limits;
        Ok(self)
    }

    /// The same stepper with `keep_in_region`: after every later step each agent's uncertainty
    /// disk lies in the region and outside its holes, and so did its path ([`KeepIn`]).
    ///
    /// ```
    /// use gvcover_control::prelude::*;
    /// // A 10 m square with a no-fly square [4, 6]²: alone, the agent's centroid is (5, 5), in
    /// // the hole, and a step of the centroid law with gain 0.6 would end at (4.2, 5.2).
    /// let region = Region::from_rings(
    ///     &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
    ///     &[&[[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]]],
    /// ).unwrap();
    /// let tol = Tolerance::for_region(&region);
    /// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([3.0, 5.5], 1.0, 0.3)]);
    /// let gains = Gains { xy: 0.6, ..Gains::default() };
    /// let config = StepperConfig { dt_s: 1.0, gains, ..StepperConfig::default() };
    /// let mut stepper = Stepper::new(region, Density::Uniform, swarm, Box::new(CentroidLaw), config, tol)
    ///     .unwrap()
    ///     .with_keep_in_region();
    /// stepper.step().unwrap();
    /// // Its uncertainty disk (0.3 m) stops at the hole's side x = 4.
    /// let q = stepper.swarm().disk_agents().unwrap()[0].q;
    /// assert!((q.x - 3.7).abs() < 1e-6 && (q.y - 5.2).abs() < 1e-9, "{q:?}");
    /// ```
    pub fn with_keep_in_region(mut self) -> Self {
        self.keep_in = Some(KeepIn::new(&self.region, &self.tol));
        self
    }

    /// Whether the stepper keeps the agents in the region ([`Stepper::with_keep_in_region`]).
    pub fn keeps_in_region(&self) -> bool {
        self.keep_in.is_some()
    }

    /// The same stepper with the collision rules of [`Collisions`] (`avoid_collisions`,
    /// `overlap`) applied to every later step. Errors when collisions are to be avoided with the
    /// `paper` overlap policy and two disks already overlap ([`ControlError::OverlappingStart`]).
    pub fn with_collisions(
        mut self,
        avoid: bool,
        overlap: OverlapPolicy,
    ) -> Result<Self, ControlError> {
        let c = Collisions::new(avoid, overlap, &self.tol);
        c.check_start(&self.swarm)?;
        self.collisions = c.active().then_some(c);
        Ok(self)
    }

    /// The collision rules, if any ([`Stepper::with_collisions`]).
    pub fn collisions(&self) -> Option<&Collisions> {
        self.collisions.as_ref()
    }

    /// The motion limits of a step.
    pub fn limits(&self) -> &MotionLimits {
        &self.limits
    }

    /// The state after a move of `dt` along the current velocities: the motion limits, then the
    /// scenario's rules ([`apply_rules`](Self::apply_rules)).
    fn candidate(&self, dt: f64) -> Swarm {
        let mut candidate = advance_limited(
            &self.swarm,
            &self.velocities,
            &self.config.gains,
            dt,
            &self.limits,
        );
        self.apply_rules(&mut candidate);
        candidate
    }

    /// One step (module docs). On error the state is unchanged.
    pub fn step(&mut self) -> Result<StepReport, ControlError> {
        let h_before = self.evaluation.h;
        let mut dt = self.config.dt_s;
        let mut halvings = 0;
        let (swarm, seen, evaluation, velocities) = if self.config.monotone {
            let (swarm, evaluation) = loop {
                let candidate = self.candidate(dt);
                let (seen, e) = self.planned(&candidate, self.steps + 1, self.localisation())?;
                if e.h < h_before && halvings < self.config.max_halvings {
                    dt *= 0.5;
                    halvings += 1;
                    continue;
                }
                break ((candidate, seen), e);
            };
            let (swarm, seen) = swarm;
            let velocities = self.law.velocities_evaluated(
                &self.region,
                &self.density,
                seen.as_ref().unwrap_or(&swarm),
                &evaluation,
                &self.tol,
            )?;
            (swarm, seen, evaluation, velocities)
        } else {
            // No candidate is refused: the evaluation and the law's directions in one pass where
            // the law can.
            let candidate = self.candidate(dt);
            let (seen, e, v) =
                self.planned_with_velocities(&candidate, self.steps + 1, self.localisation())?;
            (candidate, seen, e, v)
        };
        if let (Some((_, estimate)), Some(seen)) = (&mut self.localisation, seen) {
            *estimate = seen;
        }
        self.swarm = swarm;
        self.evaluation = evaluation;
        self.velocities = velocities;
        self.steps += 1;
        Ok(StepReport {
            t_s: self.time_s(),
            h: self.evaluation.h,
            coverage: self.evaluation.coverage,
            quality_ratio: self.evaluation.quality_ratio,
            h_change: self.evaluation.h - h_before,
            halvings,
        })
    }

    /// Replaces the state, keeping the clock: evaluates the new state and the law's direction
    /// there. The caller keeps the state within the limits (the runner validates it). On error
    /// the stepper is unchanged.
    pub fn set_swarm(&mut self, swarm: Swarm) -> Result<(), ControlError> {
        self.set_swarm_at(swarm, self.steps)
    }

    /// [`set_swarm`](Self::set_swarm) for the state of step `step` (the estimate's draw).
    fn set_swarm_at(&mut self, swarm: Swarm, step: u64) -> Result<(), ControlError> {
        let (seen, evaluation, velocities) =
            self.planned_with_velocities(&swarm, step, self.localisation())?;
        if let (Some((_, estimate)), Some(seen)) = (&mut self.localisation, seen) {
            *estimate = seen;
        }
        self.swarm = swarm;
        self.evaluation = evaluation;
        self.velocities = velocities;
        Ok(())
    }

    /// One step with the caller's velocities in place of the law's: every agent moves by
    /// `dt · v` (no gains, no halving in monotone mode), then the state limits apply as in
    /// [`step`](Self::step) (module docs). Velocities of the other kind of sensor move nothing,
    /// agents beyond the end of `velocities` do not move. The motion limits
    /// ([`with_limits`](Self::with_limits)) do not apply: the velocities are the caller's. The
    /// safety rules do, as in [`step`](Self::step): `overlap = "separate"`, `keep_in_region` and
    /// `avoid_collisions` ([`with_keep_in_region`](Self::with_keep_in_region),
    /// [`with_collisions`](Self::with_collisions)) limit the move. On error the state is
    /// unchanged.
    ///
    /// ```
    /// use gvcover_control::prelude::*;
    /// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
    /// let tol = Tolerance::for_region(&region);
    /// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.0, 1.0], 0.5, 0.0)]);
    /// let config = StepperConfig { dt_s: 0.5, ..StepperConfig::default() };
    /// let mut stepper = Stepper::new(region, Density::Uniform, swarm, Box::new(GradientLaw), config, tol).unwrap();
    /// let east = Velocities::Disk(vec![Coord { x: 1.0, y: 0.0 }]);
    /// assert_eq!(east.len(), 1);
    /// stepper.step_with(&east).unwrap();
    /// assert_eq!(stepper.swarm().disk_agents().unwrap()[0].q, Coord { x: 1.5, y: 1.0 });
    /// ```
    pub fn step_with(&mut self, velocities: &Velocities) -> Result<StepReport, ControlError> {
        let h_before = self.evaluation.h;
        let unit = Gains {
            xy: 1.0,
            z: 1.0,
            pan: 1.0,
            tilt: 1.0,
            zoom: 1.0,
        };
        let mut candidate = advance(&self.swarm, velocities, &unit, self.config.dt_s);
        self.apply_rules(&mut candidate);
        self.set_swarm_at(candidate, self.steps + 1)?;
        self.steps += 1;
        Ok(StepReport {
            t_s: self.time_s(),
            h: self.evaluation.h,
            coverage: self.evaluation.coverage,
            quality_ratio: self.evaluation.quality_ratio,
            h_change: self.evaluation.h - h_before,
            halvings: 0,
        })
    }

    /// The scenario's rules on the state after a move from the current state to `candidate`:
    /// `overlap = "separate"`, `keep_in_region`, `avoid_collisions`, in that order (module docs).
    fn apply_rules(&self, candidate: &mut Swarm) {
        let step = Step {
            truth: &self.swarm,
            seen: self.estimate(),
            noisy: self.localisation.is_some(),
            obstacles: &self.obstacles,
        };
        if let Some(c) = &self.collisions {
            c.separate(step, candidate, &self.limits, self.config.dt_s);
        }
        if let Some(k) = &self.keep_in {
            keep_in(k, &self.swarm, candidate);
        }
        if let Some(c) = &self.collisions {
            c.avoid(step, candidate, self.keep_in.as_ref());
        }
    }

    /// The agents at `agents` (indices into the current swarm) fail: they leave the swarm, which
    /// goes on without them from where it is (evaluated as [`set_swarm`](Self::set_swarm) does),
    /// and stay where they stopped as obstacles of the collision rules
    /// ([`with_collisions`](Self::with_collisions)): their uncertainty disks as the planner last
    /// saw them ([`estimate`](Self::estimate)), known within `r^q` of the truth with noisy
    /// localisation. Errors for an index outside the swarm or the failure of every agent; on
    /// error the stepper is unchanged.
    ///
    /// ```
    /// use gvcover_control::OverlapPolicy;
    /// use gvcover_control::prelude::*;
    /// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
    /// let tol = Tolerance::for_region(&region);
    /// let agents = vec![DiskAgent::new([1.0, 2.0], 0.5, 0.2), DiskAgent::new([1.5, 2.0], 0.5, 0.2)];
    /// let swarm = Swarm::disk(DiskPartitionKind::Gv, agents);
    /// let gains = Gains { xy: 10.0, ..Gains::default() };
    /// let config = StepperConfig { dt_s: 1.0, gains, ..StepperConfig::default() };
    /// let mut s = Stepper::new(region, Density::Uniform, swarm, Box::new(CentroidLaw), config, tol)
    ///     .unwrap()
    ///     .with_collisions(true, OverlapPolicy::Paper)
    ///     .unwrap();
    /// s.fail(&[1]).unwrap();
    /// assert_eq!(s.swarm().len(), 1);
    /// // Alone, agent 0 heads for the square's centre (2, 2), through the failed agent at
    /// // (1.5, 2): it uses the whole gap of 0.1 m between their disks, and no more.
    /// s.step().unwrap();
    /// let q = s.swarm().disk_agents().unwrap()[0].q;
    /// assert!((q.x - 1.1).abs() < 1e-9 && (q.y - 2.0).abs() < 1e-9, "{q:?}");
    /// ```
    pub fn fail(&mut self, agents: &[usize]) -> Result<(), ControlError> {
        let n = self.swarm.len();
        if let Some(&index) = agents.iter().find(|&&i| i >= n) {
            return Err(ControlError::UnknownAgent { index, agents: n });
        }
        let keep: Vec<usize> = (0..n).filter(|k| !agents.contains(k)).collect();
        if keep.is_empty() {
            return Err(ControlError::NoAgentLeft { agents: n });
        }
        let noisy = self.localisation.is_some();
        let seen = crate::collide::disks(self.estimate());
        let failed: Vec<Estimated> = (0..n)
            .filter(|k| agents.contains(k))
            .map(|k| Estimated {
                disk: seen[k],
                error_m: if noisy { seen[k].radius_m } else { 0.0 },
            })
            .collect();
        self.set_swarm(self.swarm.subset(&keep))?;
        self.obstacles.extend(failed);
        Ok(())
    }

    /// The failed agents' uncertainty disks as the planner saw them when they failed, with the
    /// bound on their distance to the truth ([`fail`](Self::fail)), in failure order.
    pub fn obstacles(&self) -> &[Estimated] {
        &self.obstacles
    }

    /// The current state.
    pub fn swarm(&self) -> &Swarm {
        &self.swarm
    }

    /// The time of the current state, seconds: the number of steps taken times `dt`.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * self.config.dt_s
    }

    /// The number of steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The evaluation of the current state (with noisy localisation, of its
    /// [`estimate`](Self::estimate)). With a law that evaluates and steers in one pass
    /// ([`ControlLaw::evaluate_with_velocities`]: the gradient law on disk sensors) it keeps no
    /// tagged or covered cells ([`Retain::ReportsOnly`]); its figures and reports are those of
    /// [`evaluate_swarm`] bit for bit.
    pub fn evaluation(&self) -> &Evaluation {
        &self.evaluation
    }

    /// The law's direction at the current state (for gradient laws, `∂H/∂ξ`), before the gains.
    pub fn last_velocities(&self) -> &Velocities {
        &self.velocities
    }

    /// The law being run.
    pub fn law(&self) -> &dyn ControlLaw {
        self.law.as_ref()
    }

    /// The settings.
    pub fn config(&self) -> &StepperConfig {
        &self.config
    }

    /// The region.
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// The density.
    pub fn density(&self) -> &Density {
        &self.density
    }

    /// How many of the stepper's PTZ evaluations so far rebuilt the candidate pairs of
    /// overlapping footprints, and how many reused those of an earlier evaluation
    /// ([`gvcover_partition::reuse`]); `(0, 0)` for disk swarms.
    pub fn reuse_counts(&self) -> (u64, u64) {
        let reuse = self
            .reuse
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        (reuse.rebuilds(), reuse.reuses())
    }

    /// The tolerance every evaluation uses.
    pub fn tolerance(&self) -> &Tolerance {
        &self.tol
    }
}

/// The evaluation of `swarm` and `law`'s directions there: in one pass where the law can
/// ([`ControlLaw::evaluate_with_velocities`], the evaluation then keeping no cells), otherwise
/// [`evaluate_swarm_reusing`] and then [`ControlLaw::velocities_evaluated`]. The same results
/// bit for bit either way.
fn evaluate_and_steer(
    law: &dyn ControlLaw,
    region: &Region,
    density: &Density,
    swarm: &Swarm,
    tol: &Tolerance,
    reuse: &mut PtzReuse,
) -> Result<(Evaluation, Velocities), ControlError> {
    if let Some(fused) =
        law.evaluate_with_velocities(region, density, swarm, tol, Retain::ReportsOnly)
    {
        return fused;
    }
    let evaluation = evaluate_swarm_reusing(region, density, swarm, tol, reuse)?;
    let velocities = law.velocities_evaluated(region, density, swarm, &evaluation, tol)?;
    Ok((evaluation, velocities))
}

/// Evaluates a swarm with the partition crate: [`evaluate_ptz`] or [`evaluate_disk`].
///
/// ```
/// use gvcover_control::prelude::*;
/// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
/// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([2.0, 2.0], 1.0, 0.1)]);
/// let ev = evaluate_swarm(&region, &Density::Uniform, &swarm, &Tolerance::for_region(&region)).unwrap();
/// assert!((ev.h - std::f64::consts::PI * 0.81).abs() < 1e-3);
/// ```
pub fn evaluate_swarm(
    region: &Region,
    density: &Density,
    swarm: &Swarm,
    tol: &Tolerance,
) -> Result<Evaluation, ControlError> {
    Ok(match swarm {
        Swarm::Ptz { camera, agents } => evaluate_ptz(region, density, camera, agents, tol)?,
        Swarm::Disk { partition, agents } => {
            evaluate_disk(region, density, agents, *partition, tol)?
        }
    })
}

/// [`evaluate_swarm`] with the state `reuse` carried from earlier evaluations: the same result
/// bit for bit ([`gvcover_partition::reuse`]); disk swarms do not use it.
pub fn evaluate_swarm_reusing(
    region: &Region,
    density: &Density,
    swarm: &Swarm,
    tol: &Tolerance,
    reuse: &mut PtzReuse,
) -> Result<Evaluation, ControlError> {
    Ok(match swarm {
        Swarm::Ptz { camera, agents } => {
            evaluate_ptz_reusing(region, density, camera, agents, tol, reuse)?
        }
        Swarm::Disk { .. } => evaluate_swarm(region, density, swarm, tol)?,
    })
}

/// The former name of [`evaluate_swarm`] (it clashed with the module
/// `gvcover_partition::evaluate`).
#[deprecated(since = "0.2.0", note = "renamed `evaluate_swarm`")]
pub fn evaluate(
    region: &Region,
    density: &Density,
    swarm: &Swarm,
    tol: &Tolerance,
) -> Result<Evaluation, ControlError> {
    evaluate_swarm(region, density, swarm, tol)
}

/// Moves every agent of `next` (the step from `prev`) as [`KeepIn::constrain`] says.
fn keep_in(k: &KeepIn, prev: &Swarm, next: &mut Swarm) {
    match (prev, next) {
        (Swarm::Ptz { agents: old, .. }, Swarm::Ptz { agents: new, .. }) => {
            for (o, n) in old.iter().zip(new.iter_mut()) {
                n.pose.q = k.constrain(o.pose.q, n.pose.q, n.uncertainty.horizontal_m);
            }
        }
        (Swarm::Disk { agents: old, .. }, Swarm::Disk { agents: new, .. }) => {
            for (o, n) in old.iter().zip(new.iter_mut()) {
                n.q = k.constrain(o.q, n.q, n.uncertainty_m);
            }
        }
        _ => {}
    }
}

/// `[z_min + r^z, z_max − r^z]` for one agent.
fn altitude_range(camera: &PtzCamera, agent: &PtzAgent) -> (f64, f64) {
    let rz = agent.uncertainty.vertical_m;
    (camera.limits.z_min_m + rz, camera.limits.z_max_m - rz)
}

/// `x` limited to `[lo, hi]` without panicking (`lo` wins if the range is inverted; NaN stays NaN).
fn limit(x: f64, lo: f64, hi: f64) -> f64 {
    if x > hi {
        hi.max(lo)
    } else if x < lo {
        lo
    } else {
        x
    }
}

/// The state after moving by `dt · K ⊙ v` and applying the limits (module docs).
///
/// Directions of the other kind of swarm move nothing. [`advance_ptz`] and [`advance_disk`] do
/// the same for a list of agents of one kind, without the enum.
pub fn advance(swarm: &Swarm, velocities: &Velocities, gains: &Gains, dt_s: f64) -> Swarm {
    advance_limited(swarm, velocities, gains, dt_s, &MotionLimits::UNLIMITED)
}

/// The state after moving by `dt · K ⊙ v` with each displacement capped by `limits`, then the
/// state limits (module docs).
pub fn advance_limited(
    swarm: &Swarm,
    velocities: &Velocities,
    gains: &Gains,
    dt_s: f64,
    limits: &MotionLimits,
) -> Swarm {
    match (swarm, velocities) {
        (Swarm::Ptz { camera, agents }, Velocities::Ptz(v)) => Swarm::Ptz {
            camera: *camera,
            agents: agents
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    let g = v.get(i).copied().unwrap_or_default();
                    move_ptz(camera, a, &g, gains, dt_s, limits)
                })
                .collect(),
        },
        (Swarm::Disk { partition, agents }, Velocities::Disk(v)) => Swarm::Disk {
            partition: *partition,
            agents: agents
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    let g = v.get(i).copied().unwrap_or(Coord { x: 0.0, y: 0.0 });
                    let d = limits.horizontal(
                        Coord {
                            x: dt_s * gains.xy * g.x,
                            y: dt_s * gains.xy * g.y,
                        },
                        dt_s,
                    );
                    DiskAgent {
                        q: Coord {
                            x: a.q.x + d.x,
                            y: a.q.y + d.y,
                        },
                        ..*a
                    }
                })
                .collect(),
        },
        // Directions of the other kind of swarm: nothing moves.
        (s, _) => s.clone(),
    }
}

/// PTZ agents after one explicit step `ξ + dt · K ⊙ ∂H/∂ξ` along `directions` (one per agent;
/// a missing one is zero), with the state limits of the module docs applied: the whole altitude
/// uncertainty interval within `[z_min, z_max]`, `δ` within its range, `|h| ≤ h_max` and
/// `|h| + δ` below the horizon.
///
/// ```
/// use gvcover_control::prelude::*;
/// let camera = PtzCamera::new(PtzLimits::paper());
/// let agents = vec![PtzAgent::new(PtzPose::from_degrees([1.0, 1.0, 2.2], 0.0, 0.0, 20.0), Uncertainty::new(0.05, 0.05))];
/// let up = PtzGradient { z: 10.0, x: 1.0, ..PtzGradient::default() };
/// let gains = Gains { xy: 0.5, z: 0.5, ..Gains::default() };
/// let next = advance_ptz(&camera, &agents, &[up], &gains, 0.2);
/// assert_eq!(next[0].pose.q.x, 1.1);
/// assert_eq!(next[0].pose.z_m, 2.3 - 0.05); // clamped so that z + r^z stays within z_max
/// ```
pub fn advance_ptz(
    camera: &PtzCamera,
    agents: &[PtzAgent],
    directions: &[PtzGradient],
    gains: &Gains,
    dt_s: f64,
) -> Vec<PtzAgent> {
    agents
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let g = directions.get(i).copied().unwrap_or_default();
            move_ptz(camera, a, &g, gains, dt_s, &MotionLimits::UNLIMITED)
        })
        .collect()
}

/// Disk agents after one explicit step `q + dt · K_xy · v` along `directions` (one per agent; a
/// missing one is zero).
///
/// ```
/// use gvcover_control::prelude::*;
/// let agents = [DiskAgent::new([1.0, 1.0], 0.5, 0.05)];
/// let gains = Gains { xy: 2.0, ..Gains::default() };
/// let next = advance_disk(&agents, &[Coord { x: 1.0, y: -0.5 }], &gains, 0.1);
/// assert_eq!((next[0].q.x, next[0].q.y), (1.2, 0.9));
/// ```
pub fn advance_disk(
    agents: &[DiskAgent],
    directions: &[Coord<f64>],
    gains: &Gains,
    dt_s: f64,
) -> Vec<DiskAgent> {
    agents
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let g = directions
                .get(i)
                .copied()
                .unwrap_or(Coord { x: 0.0, y: 0.0 });
            DiskAgent {
                q: Coord {
                    x: a.q.x + dt_s * gains.xy * g.x,
                    y: a.q.y + dt_s * gains.xy * g.y,
                },
                ..*a
            }
        })
        .collect()
}

fn move_ptz(
    camera: &PtzCamera,
    a: &PtzAgent,
    g: &crate::PtzGradient,
    k: &Gains,
    dt: f64,
    m: &MotionLimits,
) -> PtzAgent {
    let l = &camera.limits;
    let p = &a.pose;
    let (z_lo, z_hi) = altitude_range(camera, a);
    let z = limit(p.z_m + m.vertical(dt * k.z * g.z, dt), z_lo, z_hi);
    let fov = limit(
        p.half_fov_rad + m.zoom(dt * k.zoom * g.zoom, dt),
        l.half_fov_min_rad,
        l.half_fov_max_rad.min(FRAC_PI_2 - 2.0 * HORIZON_MARGIN_RAD),
    );
    let tilt_max = l
        .tilt_max_rad
        .min(FRAC_PI_2 - fov - HORIZON_MARGIN_RAD)
        .max(0.0);
    let tilt = limit(
        p.tilt_rad + m.tilt(dt * k.tilt * g.tilt, dt),
        -tilt_max,
        tilt_max,
    );
    let d = m.horizontal(
        Coord {
            x: dt * k.xy * g.x,
            y: dt * k.xy * g.y,
        },
        dt,
    );
    let mut out = *a;
    out.pose.q = Coord {
        x: p.q.x + d.x,
        y: p.q.y + d.y,
    };
    out.pose.z_m = z;
    out.pose.pan_rad = p.pan_rad + m.pan(dt * k.pan * g.pan, dt);
    out.pose.tilt_rad = tilt;
    out.pose.half_fov_rad = fov;
    out
}
