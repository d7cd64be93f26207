//! A simulation one step at a time: the loop of `gvcover run` ([`run`](crate::run)) for callers
//! that drive it themselves (the Python package, a learning environment), with the state readable
//! and settable between steps.
//!
//! [`Simulation::step`] is the step of `gvcover run`, which is a loop over it: the scenario's law
//! with its gains, `dt`, limits and monotone mode (the stepper of `gvcover-control`), then, for
//! flown runs, the vehicles fly the planned set-points and the partition is evaluated at their
//! actual positions. [`Simulation::step_with_velocities`] takes the caller's velocities instead of
//! the law's; [`Simulation::set_state`] replaces the state. Both check their input against the
//! scenario's limits ([`StateError`]), so a simulation always holds a state the scenario allows.
//!
//! **The state** of an agent is a row of numbers in SI units and radians:
//! [`PTZ_STATE`] = `x, y, z, pan, tilt, half_fov` for PTZ cameras, [`DISK_STATE`] = `x, y` for disk
//! sensors; a swarm's state is the rows of its agents one after the other ([`state`]). Velocities
//! have the same layout, per second.

use gvcover_control::{
    ControlLaw, LocalLaw, PtzGradient, StepReport, Stepper, StepperConfig, Velocities, law_by_name,
    local_views,
};
use gvcover_geometry::{Coord, Tolerance};
use gvcover_partition::Evaluation;
use thiserror::Error;

use crate::failure::Survivors;
use crate::flight::Fleet;
use crate::simulate::{H_ROUNDING_REL, MAX_HALVINGS, RunError, RunSummary, agent_states};
use crate::{MAX_LENGTH_M, Report, Scenario, Swarm, gradients_with};

/// The state components of a PTZ camera, in row order: metres for `x, y, z`, radians for the
/// angles.
pub const PTZ_STATE: [&str; 6] = ["x", "y", "z", "pan", "tilt", "half_fov"];

/// The state components of a disk sensor, in row order, metres.
pub const DISK_STATE: [&str; 2] = ["x", "y"];

/// The names of the state components of `swarm`'s agents ([`PTZ_STATE`] or [`DISK_STATE`]).
pub fn state_components(swarm: &Swarm) -> &'static [&'static str] {
    match swarm {
        Swarm::Ptz { .. } => &PTZ_STATE,
        Swarm::Disk { .. } => &DISK_STATE,
    }
}

/// The state of `swarm`: each agent's row ([`state_components`]) one after the other.
pub fn state(swarm: &Swarm) -> Vec<f64> {
    match swarm {
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .flat_map(|a| {
                let p = &a.pose;
                [p.q.x, p.q.y, p.z_m, p.pan_rad, p.tilt_rad, p.half_fov_rad]
            })
            .collect(),
        Swarm::Disk { agents, .. } => agents.iter().flat_map(|a| [a.q.x, a.q.y]).collect(),
    }
}

/// Why a state or a velocity was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StateError {
    /// The wrong number of values. Remedy: give one row per agent of [`state_components`].
    #[error("expected {expected} values ({agents} agents × {dim} components), got {got}")]
    Shape {
        /// Agents in the swarm.
        agents: usize,
        /// Components per agent.
        dim: usize,
        /// `agents · dim`.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// One value is not allowed. Remedy: bring it into the range named.
    #[error("agent {index}, {component} = {value}: {expected}")]
    Value {
        /// The agent, from 0.
        index: usize,
        /// The component ([`PTZ_STATE`], [`DISK_STATE`]).
        component: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        expected: String,
    },
}

fn value_error(index: usize, component: &'static str, value: f64, expected: String) -> StateError {
    StateError::Value {
        index,
        component,
        value,
        expected,
    }
}

fn check_shape(swarm: &Swarm, values: &[f64]) -> Result<usize, StateError> {
    let dim = state_components(swarm).len();
    let expected = swarm.len() * dim;
    if values.len() == expected {
        Ok(dim)
    } else {
        Err(StateError::Shape {
            agents: swarm.len(),
            dim,
            expected,
            got: values.len(),
        })
    }
}

/// A finite ground coordinate within [`MAX_LENGTH_M`].
fn check_length(index: usize, component: &'static str, value: f64) -> Result<f64, StateError> {
    if !value.is_finite() {
        return Err(value_error(
            index,
            component,
            value,
            "must be a finite number".into(),
        ));
    }
    if value.abs() > MAX_LENGTH_M {
        return Err(value_error(
            index,
            component,
            value,
            format!("must be at most {MAX_LENGTH_M:e} m in magnitude (gvcover's limit on lengths)"),
        ));
    }
    Ok(value)
}

fn check_in(
    index: usize,
    component: &'static str,
    value: f64,
    (lo, hi): (f64, f64),
    unit: &str,
    field: &str,
) -> Result<f64, StateError> {
    if !value.is_finite() {
        return Err(value_error(
            index,
            component,
            value,
            "must be a finite number".into(),
        ));
    }
    if !(lo <= value && value <= hi) {
        return Err(value_error(
            index,
            component,
            value,
            format!("must lie in [{lo}, {hi}] {unit} ({field})"),
        ));
    }
    Ok(value)
}

/// `swarm` with the state `values` ([`state`]), checked against the scenario's limits as a
/// scenario file's agents are: finite numbers, ground positions within [`MAX_LENGTH_M`], and for
/// PTZ cameras the altitude in `sensor.altitude_range`, `|tilt| ≤ h_max`, the half field of view
/// in its range and `|tilt| + half_fov` below the horizon. Uncertainties and radii are kept.
pub fn swarm_with_state(swarm: &Swarm, values: &[f64]) -> Result<Swarm, StateError> {
    let dim = check_shape(swarm, values)?;
    let mut out = swarm.clone();
    match &mut out {
        Swarm::Ptz { camera, agents } => {
            let l = camera.limits;
            for (i, (a, row)) in agents.iter_mut().zip(values.chunks_exact(dim)).enumerate() {
                let x = check_length(i, "x", row[0])?;
                let y = check_length(i, "y", row[1])?;
                let z = check_in(
                    i,
                    "z",
                    row[2],
                    (l.z_min_m, l.z_max_m),
                    "m",
                    "sensor.altitude_range",
                )?;
                let pan = row[3];
                if !pan.is_finite() {
                    return Err(value_error(i, "pan", pan, "must be a finite number".into()));
                }
                let tilt = check_in(
                    i,
                    "tilt",
                    row[4],
                    (-l.tilt_max_rad, l.tilt_max_rad),
                    "rad",
                    "sensor.tilt_max_deg",
                )?;
                let fov = check_in(
                    i,
                    "half_fov",
                    row[5],
                    (l.half_fov_min_rad, l.half_fov_max_rad),
                    "rad",
                    "sensor.half_fov_range_deg",
                )?;
                if tilt.abs() + fov >= std::f64::consts::FRAC_PI_2 {
                    return Err(value_error(
                        i,
                        "tilt",
                        tilt,
                        format!(
                            "|tilt| + half_fov = {} rad reaches the horizon; it must be below π/2 \
                             for the footprint to be bounded",
                            tilt.abs() + fov
                        ),
                    ));
                }
                a.pose.q = Coord { x, y };
                a.pose.z_m = z;
                a.pose.pan_rad = pan;
                a.pose.tilt_rad = tilt;
                a.pose.half_fov_rad = fov;
                if let Err(e) = gvcover_sensing::check_pose(&a.pose) {
                    return Err(value_error(i, "tilt", tilt, e.to_string()));
                }
            }
        }
        Swarm::Disk { agents, .. } => {
            for (i, (a, row)) in agents.iter_mut().zip(values.chunks_exact(dim)).enumerate() {
                a.q = Coord {
                    x: check_length(i, "x", row[0])?,
                    y: check_length(i, "y", row[1])?,
                };
            }
        }
    }
    Ok(out)
}

/// `velocities` ([`state`] layout, per second) for one step of `dt_s` from `swarm`: finite, and
/// keeping the ground positions within [`MAX_LENGTH_M`] and the pan finite (the other components
/// are limited by the step).
fn checked_velocities(swarm: &Swarm, values: &[f64], dt_s: f64) -> Result<Velocities, StateError> {
    let dim = check_shape(swarm, values)?;
    let components = state_components(swarm);
    for (i, row) in values.chunks_exact(dim).enumerate() {
        for (k, &v) in row.iter().enumerate() {
            if !v.is_finite() {
                return Err(value_error(
                    i,
                    components[k],
                    v,
                    "must be a finite number".into(),
                ));
            }
        }
    }
    let ground = |i: usize, component: &'static str, from: f64, v: f64| {
        let to = from + dt_s * v;
        if to.abs() <= MAX_LENGTH_M {
            Ok(())
        } else {
            Err(value_error(
                i,
                component,
                v,
                format!(
                    "moves the agent to {component} = {to} m in one step of {dt_s} s, beyond \
                     gvcover's limit of {MAX_LENGTH_M:e} m on lengths"
                ),
            ))
        }
    };
    Ok(match swarm {
        Swarm::Ptz { agents, .. } => {
            let mut out = Vec::with_capacity(agents.len());
            for (i, (a, r)) in agents.iter().zip(values.chunks_exact(dim)).enumerate() {
                ground(i, "x", a.pose.q.x, r[0])?;
                ground(i, "y", a.pose.q.y, r[1])?;
                let pan = a.pose.pan_rad + dt_s * r[3];
                if !pan.is_finite() {
                    return Err(value_error(
                        i,
                        "pan",
                        r[3],
                        "makes the pan infinite in one step".into(),
                    ));
                }
                out.push(PtzGradient {
                    x: r[0],
                    y: r[1],
                    z: r[2],
                    pan: r[3],
                    tilt: r[4],
                    zoom: r[5],
                });
            }
            Velocities::Ptz(out)
        }
        Swarm::Disk { agents, .. } => {
            let mut out = Vec::with_capacity(agents.len());
            for (i, (a, r)) in agents.iter().zip(values.chunks_exact(dim)).enumerate() {
                ground(i, "x", a.q.x, r[0])?;
                ground(i, "y", a.q.y, r[1])?;
                out.push(Coord { x: r[0], y: r[1] });
            }
            Velocities::Disk(out)
        }
    })
}

/// What a run has done so far: the counts `summary.json` reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunStats {
    /// Steps taken.
    pub steps: u64,
    /// Steps asked for.
    pub steps_planned: u64,
    /// `H` at the start of the run.
    pub h_initial: f64,
    /// Steps after which `H` was lower than before (by more than [`H_ROUNDING_REL`] of it).
    pub steps_h_fell: u64,
    /// The largest fall of `H` over one step (0 if it never fell).
    pub largest_h_fall: f64,
    /// Step halvings made by monotone mode, in all.
    pub halvings: u64,
}

impl RunStats {
    /// A run of `steps_planned` steps that starts at `h_initial`.
    pub fn new(steps_planned: u64, h_initial: f64) -> Self {
        Self {
            steps: 0,
            steps_planned,
            h_initial,
            steps_h_fell: 0,
            largest_h_fall: 0.0,
            halvings: 0,
        }
    }

    /// Counts one step.
    pub fn add(&mut self, report: &StepReport) {
        self.steps += 1;
        let h_before = report.h - report.h_change;
        if report.h_change < -H_ROUNDING_REL * h_before.abs() {
            self.steps_h_fell += 1;
            self.largest_h_fall = self.largest_h_fall.max(-report.h_change);
        }
        self.halvings += u64::from(report.halvings);
    }
}

/// A scenario being simulated (module docs).
pub struct Simulation {
    scenario: Scenario,
    law: &'static str,
    stepper: Stepper,
    fleet: Option<Fleet>,
    /// For flown runs after their first step: the swarm at the vehicles' actual positions and its
    /// evaluation.
    flown: Option<(Swarm, Evaluation)>,
    h_previous: f64,
    /// The scenario's `[[events]]`: the stepper holds the survivors only (failure.rs).
    survivors: Survivors,
    /// `[communication]`: the law each agent runs on its neighbourhood, for `H_local`.
    local: Option<(Box<dyn ControlLaw>, f64)>,
    /// The extra columns of `timeseries.csv` at the current state ([`Self::series_columns`]).
    extras: Vec<f64>,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("scenario", &self.scenario.name())
            .field("stepper", &self.stepper)
            .field("flown", &self.fleet.is_some())
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// A simulation of `scenario` with its `[control]` settings, at `t = 0`: evaluates the
    /// initial state and the law's direction there.
    pub fn new(scenario: &Scenario) -> Result<Self, RunError> {
        let spec = scenario.control().ok_or(RunError::NoControl)?;
        let region = scenario.region().clone();
        let tol = Tolerance::for_extent(region.extent());
        let law_name = spec.law().name();
        let mut law = law_by_name(law_name).ok_or(RunError::NoControl)?;
        // `[communication]`: each agent runs the law on its own neighbourhood (communication.rs).
        let local = match scenario.communication() {
            Some(c) => {
                let inner = law_by_name(law_name).ok_or(RunError::NoControl)?;
                law = Box::new(LocalLaw::new(law, c.range_m));
                Some((inner, c.range_m))
            }
            None => None,
        };
        // Scale-free gains made absolute, motion limits and keep_in_region (issue 16).
        let gains = spec
            .stepper_gains(&region, scenario.density())
            .map_err(|source| RunError::Control { t_s: 0.0, source })?;
        let config = StepperConfig {
            dt_s: spec.dt_s(),
            gains,
            monotone: spec.monotone(),
            max_halvings: MAX_HALVINGS,
        };
        let stepper = Stepper::new(
            region,
            scenario.density().clone(),
            scenario.swarm().clone(),
            law,
            config,
            tol,
        )
        .and_then(|s| s.with_limits(spec.limits()))
        .map(|s| {
            if spec.keep_in_region() {
                s.with_keep_in_region()
            } else {
                s
            }
        })
        .and_then(|s| s.with_collisions(spec.avoid_collisions(), spec.overlap()))
        // `[noise]`: the planner sees estimates of the true state (noise.rs).
        .and_then(|s| match scenario.noise() {
            Some(n) => s.with_localisation(Box::new(crate::SampledLocalisation::new(*n))),
            None => Ok(s),
        })
        .map_err(|source| RunError::Control { t_s: 0.0, source })?;
        let fleet = match scenario.vehicle() {
            Some(config) => Some(Fleet::new(config, stepper.swarm()).map_err(RunError::Vehicle)?),
            None => None,
        };
        let h_previous = stepper.evaluation().h;
        let mut sim = Self {
            scenario: scenario.clone(),
            law: law_name,
            stepper,
            fleet,
            flown: None,
            h_previous,
            survivors: Survivors::new(scenario.swarm(), scenario.events()),
            local,
            extras: Vec::new(),
        };
        sim.refresh_extras()?;
        Ok(sim)
    }

    /// The names of the columns `timeseries.csv` adds after `quality_ratio` for this scenario:
    /// `true_coverage` with `[noise]`, `H_local` with `[communication]`, in that order.
    pub fn series_columns(&self) -> Vec<&'static str> {
        let mut names = Vec::new();
        if self.scenario.noise().is_some() {
            names.push("true_coverage");
        }
        if self.local.is_some() {
            names.push("H_local");
        }
        names
    }

    /// The values of [`series_columns`](Self::series_columns) at the current state.
    pub fn series_extras(&self) -> &[f64] {
        &self.extras
    }

    /// The true coverage at the current state with `[noise]` ([`crate::true_coverage`] of the
    /// true swarm), `None` without.
    pub fn true_coverage(&self) -> Option<f64> {
        self.scenario.noise().map(|_| self.extras[0])
    }

    /// `H_local` at the current state with `[communication]`
    /// ([`gvcover_control::LocalViews::h_local`] of the swarm the planner sees), `None` without.
    pub fn h_local(&self) -> Option<f64> {
        self.local
            .as_ref()
            .and_then(|_| self.extras.last().copied())
    }

    /// Recomputes [`series_extras`](Self::series_extras) for the current state.
    fn refresh_extras(&mut self) -> Result<(), RunError> {
        let t_s = self.stepper.time_s();
        let (region, density, tol) = (
            self.stepper.region(),
            self.stepper.density(),
            self.stepper.tolerance(),
        );
        self.extras.clear();
        if self.scenario.noise().is_some() {
            let measure = self.stepper.evaluation().region_measure;
            let c = crate::true_coverage(region, density, self.stepper.swarm(), measure, tol)
                .map_err(|source| RunError::TrueCoverage { t_s, source })?;
            self.extras.push(c);
        }
        if let Some((law, range_m)) = &self.local {
            let views = local_views(
                law.as_ref(),
                region,
                density,
                self.stepper.estimate(),
                *range_m,
                tol,
            )
            .map_err(|source| RunError::Control { t_s, source })?;
            self.extras.push(views.h_local);
        }
        Ok(())
    }

    /// The swarm the planner sees: the estimate of [`swarm`](Self::swarm) with `[noise]`,
    /// otherwise the swarm itself.
    pub fn estimate(&self) -> &Swarm {
        self.stepper.estimate()
    }

    /// The evaluation `final.json` and `gvcover eval` of the current scenario give: with
    /// `[noise]`, that of the true state (the planner's, [`evaluation`](Self::evaluation), is of
    /// its estimate); otherwise [`evaluation`](Self::evaluation).
    pub fn final_evaluation(&self) -> Result<std::borrow::Cow<'_, Evaluation>, RunError> {
        if self.scenario.noise().is_none() {
            return Ok(std::borrow::Cow::Borrowed(self.evaluation()));
        }
        gvcover_control::evaluate_swarm(
            self.stepper.region(),
            self.stepper.density(),
            self.stepper.swarm(),
            self.stepper.tolerance(),
        )
        .map(std::borrow::Cow::Owned)
        .map_err(|source| RunError::Control {
            t_s: self.stepper.time_s(),
            source,
        })
    }

    /// Applies the scenario's failures (`[[events]]`) due at the current step: the agents named
    /// leave the stepper's swarm, which goes on with the survivors from where they are (the
    /// clock keeps running). [`step`](Self::step) and
    /// [`step_with_velocities`](Self::step_with_velocities) call it first; call it after the last
    /// step for a failure due then. Returns whether agents failed.
    pub fn apply_failures(&mut self) -> Result<bool, RunError> {
        let (step, t_s) = (self.stepper.steps(), self.stepper.time_s());
        let Some(failing) = self.survivors.fail_at(step, t_s, self.stepper.swarm()) else {
            return Ok(false);
        };
        // The failed agents stay where they stopped, obstacles of the collision rules.
        self.stepper
            .fail(&failing)
            .map_err(|source| RunError::Control { t_s, source })?;
        if self.fleet.is_none() {
            self.h_previous = self.stepper.evaluation().h;
        }
        self.refresh_extras()?;
        Ok(true)
    }

    /// The failures so far, in time order (`[[events]]`).
    pub fn failed(&self) -> &[crate::FailedAgent] {
        self.survivors.failed()
    }

    /// Every agent of the scenario where it is, in the scenario's order: the survivors from
    /// [`actual_swarm`](Self::actual_swarm), the failed agents where they stopped.
    /// `trajectory.csv` and `summary.json` show it.
    pub fn all_agents(&self) -> std::borrow::Cow<'_, Swarm> {
        self.survivors.merged(self.actual_swarm())
    }

    /// One step of the scenario's law, exactly as `gvcover run` steps. On error the state is
    /// unchanged.
    pub fn step(&mut self) -> Result<StepReport, RunError> {
        self.apply_failures()?;
        let t_s = self.stepper.time_s();
        let report = self
            .stepper
            .step()
            .map_err(|source| RunError::Control { t_s, source })?;
        self.after_step(report)
    }

    /// One step of `dt` with the caller's `velocities` ([`state`] layout, per second, for the
    /// agents alive after [`apply_failures`](Self::apply_failures)) instead of the law's: every agent moves by `dt · v`, without gains or halvings, then the limits of
    /// the scenario apply as after every step (altitude, tilt and zoom are clamped), and so do its
    /// safety rules (`keep_in_region`, `avoid_collisions`, `overlap = "separate"`:
    /// `gvcover_control::Stepper::step_with`). Velocities
    /// that are not finite, or would take a ground position beyond [`MAX_LENGTH_M`], are refused
    /// with the state unchanged.
    pub fn step_with_velocities(&mut self, velocities: &[f64]) -> Result<StepReport, RunError> {
        self.apply_failures()?;
        let v = checked_velocities(self.stepper.swarm(), velocities, self.dt_s())
            .map_err(RunError::State)?;
        let t_s = self.stepper.time_s();
        let report = self
            .stepper
            .step_with(&v)
            .map_err(|source| RunError::Control { t_s, source })?;
        self.after_step(report)
    }

    /// The vehicles fly the step just planned (flown runs), and the report takes their figures.
    fn after_step(&mut self, mut report: StepReport) -> Result<StepReport, RunError> {
        if let Some(fleet) = &mut self.fleet {
            let dt_s = self.stepper.config().dt_s;
            fleet
                .fly(self.stepper.swarm(), dt_s, report.t_s)
                .map_err(RunError::Vehicle)?;
            let actual = fleet.actual(self.stepper.swarm());
            let e = gvcover_control::evaluate_swarm(
                self.stepper.region(),
                self.stepper.density(),
                &actual,
                self.stepper.tolerance(),
            )
            .map_err(|source| RunError::Control {
                t_s: report.t_s,
                source,
            })?;
            report.h = e.h;
            report.coverage = e.coverage;
            report.quality_ratio = e.quality_ratio;
            report.h_change = e.h - self.h_previous;
            self.flown = Some((actual, e));
        }
        self.h_previous = report.h;
        self.refresh_extras()?;
        Ok(report)
    }

    /// Replaces the (planned) state with `values` ([`state`] layout), checked as
    /// [`swarm_with_state`] checks it; the clock goes on. For flown runs the vehicles stay where
    /// they are and fly toward the new plan from the next step on.
    pub fn set_state(&mut self, values: &[f64]) -> Result<(), RunError> {
        let swarm = swarm_with_state(self.stepper.swarm(), values).map_err(RunError::State)?;
        let t_s = self.stepper.time_s();
        self.stepper
            .set_swarm(swarm)
            .map_err(|source| RunError::Control { t_s, source })?;
        if self.fleet.is_none() {
            self.h_previous = self.stepper.evaluation().h;
        }
        self.refresh_extras()
    }

    /// The (planned) state, [`state`] layout.
    pub fn state(&self) -> Vec<f64> {
        state(self.stepper.swarm())
    }

    /// The law's direction at the current (planned) state, before the gains, in the [`state`]
    /// layout: what [`step`](Self::step) moves along (for gradient laws, `∂H/∂ξ`).
    pub fn law_direction(&self) -> Vec<f64> {
        match self.stepper.last_velocities() {
            Velocities::Ptz(v) => v.iter().flat_map(PtzGradient::to_array).collect(),
            Velocities::Disk(v) => v.iter().flat_map(|c| [c.x, c.y]).collect(),
        }
    }

    /// The planned swarm: what the law steps and [`set_state`](Self::set_state) replaces.
    pub fn swarm(&self) -> &Swarm {
        self.stepper.swarm()
    }

    /// The swarm where it is: for flown runs after their first step, the planned swarm at the
    /// vehicles' actual positions; otherwise the planned swarm. `trajectory.csv` shows it.
    pub fn actual_swarm(&self) -> &Swarm {
        self.flown
            .as_ref()
            .map_or(self.stepper.swarm(), |(swarm, _)| swarm)
    }

    /// The evaluation of [`actual_swarm`](Self::actual_swarm).
    pub fn evaluation(&self) -> &Evaluation {
        self.flown
            .as_ref()
            .map_or(self.stepper.evaluation(), |(_, e)| e)
    }

    /// For flown runs, each vehicle's last reference and tracking error, `[ref_x, ref_y, ref_z,
    /// err_x, err_y, err_z]` in metres (the extra columns of `trajectory.csv`).
    pub fn flight_rows(&self) -> Option<Vec<[f64; 6]>> {
        self.fleet.as_ref().map(|f| {
            f.last()
                .iter()
                .map(|s| {
                    let (r, e) = (s.reference, s.error);
                    [r.x, r.y, r.z, e.x, e.y, e.z]
                })
                .collect()
        })
    }

    /// Whether the scenario flies vehicles (`[vehicle]`).
    pub fn is_flown(&self) -> bool {
        self.fleet.is_some()
    }

    /// The simulated time, seconds: steps taken times `dt`.
    pub fn time_s(&self) -> f64 {
        self.stepper.time_s()
    }

    /// Steps taken since the start.
    pub fn steps(&self) -> u64 {
        self.stepper.steps()
    }

    /// The step `dt`, seconds.
    pub fn dt_s(&self) -> f64 {
        self.stepper.config().dt_s
    }

    /// The scenario's number of steps (`control.duration / control.dt`).
    pub fn steps_planned(&self) -> u64 {
        self.scenario.control().map_or(0, |c| c.steps())
    }

    /// The control law's name.
    pub fn law(&self) -> &'static str {
        self.law
    }

    /// The scenario simulated, with its initial agents.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The scenario with the agents where they are ([`actual_swarm`](Self::actual_swarm)): the
    /// survivors only, without `[[events]]`.
    pub fn current_scenario(&self) -> Scenario {
        self.scenario
            .with_swarm(self.actual_swarm().clone())
            .without_events()
    }

    /// The report of the current state with its gradients: `final.json` of a run, the object
    /// `gvcover eval --json` prints for `scenario`, which must be
    /// [`current_scenario`](Self::current_scenario) (the report borrows it). The gradient reuses
    /// the current evaluation's cells.
    pub fn report<'a>(&'a self, scenario: &'a Scenario) -> Result<Report<'a>, RunError> {
        self.report_of(scenario, self.evaluation())
    }

    /// [`report`](Self::report) with `evaluation` ([`final_evaluation`](Self::final_evaluation),
    /// which differs from [`evaluation`](Self::evaluation) with `[noise]`).
    pub fn report_of<'a>(
        &'a self,
        scenario: &'a Scenario,
        evaluation: &'a Evaluation,
    ) -> Result<Report<'a>, RunError> {
        let gradient = gradients_with(scenario, evaluation).map_err(RunError::Final)?;
        Report::new(scenario, evaluation)
            .and_then(|r| r.with_gradients(gradient))
            .map(|r| r.with_failures(self.survivors.alive(), self.survivors.failed()))
            .map_err(RunError::Report)
    }

    /// `summary.json` for a run with `stats` (its wall time left at 0).
    pub fn summary(&self, stats: &RunStats, interrupted: bool) -> RunSummary {
        let e = self.evaluation();
        RunSummary {
            scenario: self.scenario.name().to_owned(),
            law: self.law,
            steps: stats.steps,
            steps_planned: stats.steps_planned,
            t_s: self.time_s(),
            h: e.h,
            h_initial: stats.h_initial,
            coverage: e.coverage,
            quality_ratio: e.quality_ratio,
            steps_h_fell: stats.steps_h_fell,
            largest_h_fall: stats.largest_h_fall,
            halvings: stats.halvings,
            interrupted,
            wall_time_s: 0.0,
            agents: agent_states(&self.all_agents()),
            vehicle: self.fleet.as_ref().map(|f| f.summary().clone()),
            failed: self.survivors.failed().to_vec(),
            guaranteed_coverage: self.true_coverage().map(|_| e.coverage),
            true_coverage: self.true_coverage(),
            h_local: self.h_local(),
        }
    }
}
