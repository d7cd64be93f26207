//! Simulating a scenario: the stepper of `gvcover-control` driven over the scenario's `[control]`
//! settings, and the files a run writes.
//!
//! A run writes, in its output directory:
//!
//! - `summary.json`: scenario name, steps taken, final `H`, `coverage`, `quality_ratio`, how many
//!   steps lowered `H` and the largest fall, step halvings (monotone mode), whether the run was
//!   interrupted, the wall time, and each agent's final state with the scenario file's own field
//!   names;
//! - `final.toml`: a valid scenario file whose agents are the final state;
//! - `final.json`: the `gvcover eval --json` document of the final state;
//! - `timeseries.csv`: `t,H,coverage,quality_ratio`, one row per step (and the start);
//! - `trajectory.csv`: `t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg`, one row per step and agent
//!   (disk sensors leave `z` and the angles empty).
//!
//! The time series stream to disk as the run goes, so memory does not grow with the number of
//! steps. Every file is written under a temporary name and renamed when complete
//! ([`OutputFile`]): a run that fails leaves nothing new, and a run stopped by the caller (Ctrl-C)
//! finishes the current step and writes the full set, marked `"interrupted": true`. Outputs are
//! deterministic: the same scenario gives the same bytes, apart from `wall_time_s`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use gvcover_control::{ControlError, Stepper, StepperConfig, Swarm, law_by_name};
use gvcover_geometry::Tolerance;
use serde::Serialize;
use thiserror::Error;

use crate::failure::{FailedAgent, Survivors};
use crate::flight::{Fleet, FlightSummary};
use crate::output::{OutputFile, write_file};
use crate::{EvaluateError, Report, ReportError, Scenario, gradients};

/// The most step halvings monotone mode tries before it accepts a step that lowers `H`.
pub const MAX_HALVINGS: u32 = 10;

/// Changes of `H` smaller than this, relative to `H`, are rounding, not falls: the steps that
/// lowered `H` are those where it fell by more.
pub const H_ROUNDING_REL: f64 = 1e-12;

/// The names of the files a run writes.
pub const OUTPUT_FILES: [&str; 5] = [
    "summary.json",
    "final.toml",
    "final.json",
    "timeseries.csv",
    "trajectory.csv",
];

/// Why a run failed.
#[derive(Debug, Error)]
pub enum RunError {
    /// The scenario has no `[control]` table. Remedy: add one (law, dt, duration, gains).
    #[error(
        "the scenario has no [control] table: a run needs control.law, control.dt, control.duration and control.gains"
    )]
    NoControl,
    /// The output directory already holds results. Remedy: choose another directory, or pass
    /// `--force` to replace them.
    #[error("{}: the output directory already holds results; choose another or pass --force to replace them", dir.display())]
    OutputExists {
        /// The directory.
        dir: PathBuf,
    },
    /// A file or directory could not be written. Remedy: check the path, permissions and space.
    #[error("{}: cannot write", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The control law failed on a state the scenario allows: a bug. Remedy: report it with the
    /// scenario file.
    #[error("the simulation failed at t = {t_s} s")]
    Control {
        /// Simulated time when it failed, seconds.
        t_s: f64,
        /// What failed.
        #[source]
        source: ControlError,
    },
    /// The gradient of the final state failed: a bug. Remedy: report it with the scenario file.
    #[error("cannot evaluate the final state")]
    Final(#[source] EvaluateError),
    /// A vehicle could not fly (its parameters passed validation, so this is a bug). Remedy:
    /// report it with the scenario file.
    #[error("the vehicle layer failed")]
    Vehicle(#[source] gvcover_vehicle::VehicleError),
    /// The final state could not be reported (a non-finite number): a bug.
    #[error("cannot report the final state")]
    Report(#[source] ReportError),
}

/// Where and how a run writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunOptions {
    /// The output directory (created if missing).
    pub out_dir: PathBuf,
    /// Replace results already in the directory.
    pub force: bool,
}

/// One agent's final state, with the scenario file's field names.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum AgentState {
    /// A PTZ camera.
    Ptz {
        /// `[x, y, z]`, metres.
        position: [f64; 3],
        /// Pan, degrees.
        pan_deg: f64,
        /// Tilt, degrees.
        tilt_deg: f64,
        /// Half field of view, degrees.
        half_fov_deg: f64,
    },
    /// A disk sensor.
    Disk {
        /// `[x, y]`, metres.
        position: [f64; 2],
        /// Sensing radius, metres.
        radius: f64,
    },
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// The scenario's name.
    pub scenario: String,
    /// The control law.
    pub law: &'static str,
    /// Steps taken.
    pub steps: u64,
    /// Steps the scenario asked for.
    pub steps_planned: u64,
    /// Simulated time reached, seconds.
    pub t_s: f64,
    /// Final `H`.
    #[serde(rename = "H")]
    pub h: f64,
    /// `H` at the start.
    #[serde(rename = "H_initial")]
    pub h_initial: f64,
    /// Final coverage, in `[0, 1]`.
    pub coverage: f64,
    /// Final quality ratio, in `[0, 1]`.
    pub quality_ratio: f64,
    /// Steps after which `H` was lower than before (by more than [`H_ROUNDING_REL`] of it).
    pub steps_h_fell: u64,
    /// The largest fall of `H` over one step (0 if it never fell).
    pub largest_h_fall: f64,
    /// Step halvings made by monotone mode, in all.
    pub halvings: u64,
    /// Whether the run was stopped before its planned end.
    pub interrupted: bool,
    /// Wall-clock time of the run, seconds (the one field that differs between identical runs).
    pub wall_time_s: f64,
    /// Final state of each agent, in input order (for flown runs, the vehicles' actual positions).
    pub agents: Vec<AgentState>,
    /// What the vehicles did, for flown runs (`[vehicle]` in the scenario).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<FlightSummary>,
    /// The agents that failed (`[[events]]`), in time order; absent without failures.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub failed: Vec<FailedAgent>,
}

/// The final states in the scenario file's terms.
fn agent_states(swarm: &Swarm) -> Vec<AgentState> {
    match swarm {
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .map(|a| {
                let p = &a.pose;
                AgentState::Ptz {
                    position: [p.q.x, p.q.y, p.z_m],
                    pan_deg: p.pan_rad.to_degrees(),
                    tilt_deg: p.tilt_rad.to_degrees(),
                    half_fov_deg: p.half_fov_rad.to_degrees(),
                }
            })
            .collect(),
        Swarm::Disk { agents, .. } => agents
            .iter()
            .map(|a| AgentState::Disk {
                position: [a.q.x, a.q.y],
                radius: a.radius_m,
            })
            .collect(),
    }
}

/// Whether `dir` holds any file a run writes.
fn holds_results(dir: &Path) -> bool {
    OUTPUT_FILES.iter().any(|f| dir.join(f).exists())
}

/// Rows of `trajectory.csv` for the swarm at time `t`; for flown runs, each row ends with the
/// vehicle's reference and error.
fn trajectory_rows(
    out: &mut impl Write,
    t: f64,
    swarm: &Swarm,
    flight: Option<&[gvcover_vehicle::TrackStep]>,
) -> std::io::Result<()> {
    match swarm {
        Swarm::Ptz { agents, .. } => {
            for (i, a) in agents.iter().enumerate() {
                let p = &a.pose;
                write!(
                    out,
                    "{t},{i},{},{},{},{},{},{}",
                    p.q.x,
                    p.q.y,
                    p.z_m,
                    p.pan_rad.to_degrees(),
                    p.tilt_rad.to_degrees(),
                    p.half_fov_rad.to_degrees()
                )?;
                if let Some(step) = flight.and_then(|f| f.get(i)) {
                    let (r, e) = (step.reference, step.error);
                    write!(out, ",{},{},{},{},{},{}", r.x, r.y, r.z, e.x, e.y, e.z)?;
                }
                writeln!(out)?;
            }
        }
        Swarm::Disk { agents, .. } => {
            for (i, a) in agents.iter().enumerate() {
                writeln!(out, "{t},{i},{},{},,,,", a.q.x, a.q.y)?;
            }
        }
    }
    Ok(())
}

/// Simulates `scenario` and writes its outputs (module docs).
///
/// `progress(done, total)` is called after every step. When `stop` becomes true the run ends
/// after the current step and writes everything up to it, marked interrupted.
pub fn run(
    scenario: &Scenario,
    options: &RunOptions,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    let spec = scenario.control().ok_or(RunError::NoControl)?;
    let dir = &options.out_dir;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| RunError::Io { path, source }
    };
    if dir.exists() && holds_results(dir) {
        if !options.force {
            return Err(RunError::OutputExists { dir: dir.clone() });
        }
        // The summary marks a complete set: remove the old one first, so that old and new files
        // are never mistaken for one run.
        let old = dir.join("summary.json");
        if old.exists() {
            std::fs::remove_file(&old).map_err(io(&old))?;
        }
    }
    std::fs::create_dir_all(dir).map_err(io(dir))?;

    let region = scenario.region().clone();
    let tol = Tolerance::for_extent(region.extent());
    let law_name = spec.law().name();
    let law = law_by_name(law_name).ok_or(RunError::NoControl)?;
    let config = StepperConfig {
        dt_s: spec.dt_s(),
        gains: spec.gains(),
        monotone: spec.monotone(),
        max_halvings: MAX_HALVINGS,
    };
    let control = |t_s| move |source| RunError::Control { t_s, source };
    let mut stepper = Stepper::new(
        region,
        *scenario.density(),
        scenario.swarm().clone(),
        law,
        config,
        tol,
    )
    .map_err(control(0.0))?;
    // `[[events]]`: agents that fail drop out of the stepper's swarm (failure.rs).
    let mut survivors = Survivors::new(scenario.swarm(), scenario.events());

    let mut fleet = match scenario.vehicle() {
        Some(config) => Some(Fleet::new(config, stepper.swarm()).map_err(RunError::Vehicle)?),
        None => None,
    };
    let mut series = OutputFile::create(dir, "timeseries.csv").map_err(io(dir))?;
    let mut trajectory = OutputFile::create(dir, "trajectory.csv").map_err(io(dir))?;
    let write_err = |f: &OutputFile| io(f.path());
    writeln!(series, "t,H,coverage,quality_ratio").map_err(write_err(&series))?;
    let header = if fleet.is_some() {
        "t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg,ref_x,ref_y,ref_z,err_x,err_y,err_z"
    } else {
        "t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg"
    };
    writeln!(trajectory, "{header}").map_err(write_err(&trajectory))?;
    let e = stepper.evaluation();
    let h_initial = e.h;
    writeln!(series, "0,{},{},{}", e.h, e.coverage, e.quality_ratio).map_err(write_err(&series))?;
    trajectory_rows(
        &mut trajectory,
        0.0,
        stepper.swarm(),
        fleet.as_ref().map(Fleet::last),
    )
    .map_err(write_err(&trajectory))?;
    // For flown runs: the evaluation at the vehicles' actual positions, and its H.
    let mut flown: Option<(Swarm, gvcover_partition::Evaluation)> = None;
    let mut h_previous = h_initial;

    let total = spec.steps();
    let (mut steps, mut fell, mut largest_fall, mut halvings) = (0u64, 0u64, 0.0f64, 0u64);
    let mut interrupted = false;
    while steps < total {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        let t_s = steps as f64 * spec.dt_s();
        if let Some(swarm) = survivors.fail_at(steps, t_s, stepper.swarm()) {
            stepper = restart(&stepper, swarm, t_s)?;
        }
        let mut report = stepper.step().map_err(control(t_s))?;
        steps += 1;
        // The stepper's clock restarts with the survivors: the run's clock is the step count.
        report.t_s = steps as f64 * spec.dt_s();
        if let Some(fleet) = &mut fleet {
            fleet
                .fly(stepper.swarm(), spec.dt_s(), report.t_s)
                .map_err(RunError::Vehicle)?;
            let actual = fleet.actual(stepper.swarm());
            let e = gvcover_control::evaluate_swarm(
                stepper.region(),
                stepper.density(),
                &actual,
                stepper.tolerance(),
            )
            .map_err(control(report.t_s))?;
            report.h = e.h;
            report.coverage = e.coverage;
            report.quality_ratio = e.quality_ratio;
            report.h_change = e.h - h_previous;
            flown = Some((actual, e));
        }
        h_previous = report.h;
        let h_before = report.h - report.h_change;
        if report.h_change < -H_ROUNDING_REL * h_before.abs() {
            fell += 1;
            largest_fall = largest_fall.max(-report.h_change);
        }
        halvings += u64::from(report.halvings);
        writeln!(
            series,
            "{},{},{},{}",
            report.t_s, report.h, report.coverage, report.quality_ratio
        )
        .map_err(write_err(&series))?;
        let shown = match &flown {
            Some((swarm, _)) => swarm,
            None => survivors.all(stepper.swarm()),
        };
        trajectory_rows(
            &mut trajectory,
            report.t_s,
            shown,
            fleet.as_ref().map(Fleet::last),
        )
        .map_err(write_err(&trajectory))?;
        progress(steps, total);
    }

    let t_end = steps as f64 * spec.dt_s();
    if !interrupted && let Some(swarm) = survivors.fail_at(steps, t_end, stepper.swarm()) {
        stepper = restart(&stepper, swarm, t_end)?;
    }
    let (final_swarm, e) = match &flown {
        Some((swarm, e)) => (swarm, e),
        None => (stepper.swarm(), stepper.evaluation()),
    };
    let final_scenario = scenario.with_swarm(final_swarm.clone()).without_events();
    let gradient = gradients(&final_scenario).map_err(RunError::Final)?;
    let report = Report::new(&final_scenario, e)
        .and_then(|r| r.with_gradients(gradient))
        .map_err(RunError::Report)?
        .with_failures(survivors.alive(), survivors.failed());
    let mut summary = RunSummary {
        scenario: scenario.name().to_owned(),
        law: law_name,
        steps,
        steps_planned: total,
        t_s: t_end,
        h: e.h,
        h_initial,
        coverage: e.coverage,
        quality_ratio: e.quality_ratio,
        steps_h_fell: fell,
        largest_h_fall: largest_fall,
        halvings,
        interrupted,
        wall_time_s: 0.0,
        agents: agent_states(match &flown {
            Some(_) => final_swarm,
            None => survivors.all(stepper.swarm()),
        }),
        vehicle: fleet.as_ref().map(|f| f.summary().clone()),
        failed: survivors.failed().to_vec(),
    };
    let json = report.to_json().map_err(RunError::Report)?;
    write_file(dir, "final.json", format!("{json}\n").as_bytes()).map_err(io(dir))?;
    write_file(dir, "final.toml", final_scenario.to_toml().as_bytes()).map_err(io(dir))?;
    let series_path = series.path().to_path_buf();
    series.commit().map_err(io(&series_path))?;
    let trajectory_path = trajectory.path().to_path_buf();
    trajectory.commit().map_err(io(&trajectory_path))?;
    summary.wall_time_s = started.elapsed().as_secs_f64();
    let text = serde_json::to_string_pretty(&summary)
        .map_err(|e| RunError::Report(ReportError::Json(e)))?;
    // The summary is written last: its presence says the set is complete.
    write_file(dir, "summary.json", format!("{text}\n").as_bytes()).map_err(io(dir))?;
    Ok(summary)
}

/// A stepper for the survivors `swarm` at time `t_s`, with `stepper`'s region, density, law and
/// settings.
fn restart(stepper: &Stepper, swarm: Swarm, t_s: f64) -> Result<Stepper, RunError> {
    let law = law_by_name(stepper.law().name()).ok_or(RunError::NoControl)?;
    Stepper::new(
        stepper.region().clone(),
        *stepper.density(),
        swarm,
        law,
        *stepper.config(),
        *stepper.tolerance(),
    )
    .map_err(|source| RunError::Control { t_s, source })
}
