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

use gvcover_control::{ControlError, Swarm};
use serde::Serialize;
use thiserror::Error;

use crate::failure::FailedAgent;
use crate::flight::FlightSummary;
use crate::output::{OutputFile, write_file};
use crate::session::{RunStats, Simulation, StateError, state};
use crate::{EvaluateError, Report, ReportError, Scenario};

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
    /// A state or velocities given to a [`Simulation`] are not allowed. Remedy: fix the agent and
    /// component named.
    #[error(transparent)]
    State(#[from] StateError),
    /// The true coverage of a noisy run could not be measured (`[noise]`): a bug. Remedy: report
    /// it with the scenario file.
    #[error("measuring the true coverage failed at t = {t_s} s")]
    TrueCoverage {
        /// Simulated time, seconds.
        t_s: f64,
        /// What failed.
        #[source]
        source: crate::TrueCoverageError,
    },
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
    /// With `[noise]`: the final coverage by the guaranteed footprints at the estimated
    /// positions (`coverage`); absent without noise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guaranteed_coverage: Option<f64>,
    /// With `[noise]`: the final coverage by the true footprints at the true positions
    /// (noise.rs); absent without noise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub true_coverage: Option<f64>,
    /// With `[communication]`: the final sum of the agents' local objectives
    /// (communication.rs); absent without.
    #[serde(rename = "H_local", skip_serializing_if = "Option::is_none")]
    pub h_local: Option<f64>,
}

/// The final states in the scenario file's terms.
pub(crate) fn agent_states(swarm: &Swarm) -> Vec<AgentState> {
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

/// Rows of `trajectory.csv` at time `t` for a `state` ([`state`] layout) of PTZ cameras (`ptz`)
/// or disk sensors; for flown runs, each row ends with the vehicle's reference and error.
fn trajectory_rows(
    out: &mut impl Write,
    t: f64,
    ptz: bool,
    state: &[f64],
    flight: Option<&[[f64; 6]]>,
) -> std::io::Result<()> {
    if ptz {
        for (i, p) in state.chunks_exact(6).enumerate() {
            write!(
                out,
                "{t},{i},{},{},{},{},{},{}",
                p[0],
                p[1],
                p[2],
                p[3].to_degrees(),
                p[4].to_degrees(),
                p[5].to_degrees()
            )?;
            if let Some([rx, ry, rz, ex, ey, ez]) = flight.and_then(|f| f.get(i)) {
                write!(out, ",{rx},{ry},{rz},{ex},{ey},{ez}")?;
            }
            writeln!(out)?;
        }
    } else {
        for (i, p) in state.chunks_exact(2).enumerate() {
            writeln!(out, "{t},{i},{},{},,,,", p[0], p[1])?;
        }
    }
    Ok(())
}

/// The files of a run being written (module docs): [`record`](Self::record) streams a row of
/// `timeseries.csv` and the rows of `trajectory.csv`, [`finish`](Self::finish) writes the rest.
/// Dropped unfinished, it leaves nothing new.
#[derive(Debug)]
pub struct RunFiles {
    dir: PathBuf,
    ptz: bool,
    series: OutputFile,
    trajectory: OutputFile,
    /// Columns of `timeseries.csv` after `quality_ratio` ([`Simulation::series_columns`]).
    extra_columns: usize,
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunError {
    let path = path.to_path_buf();
    move |source| RunError::Io { path, source }
}

impl RunFiles {
    /// Prepares `options.out_dir` (created if missing; results already there are refused, or
    /// with `force` replaced) for a run of `swarm`'s kind of sensor, with the vehicle columns
    /// when `flown`.
    pub fn create(options: &RunOptions, swarm: &Swarm, flown: bool) -> Result<Self, RunError> {
        Self::create_with_columns(options, swarm, flown, &[])
    }

    /// [`RunFiles::create`] with the columns `extra` after `quality_ratio` in `timeseries.csv`
    /// ([`Simulation::series_columns`]); [`record_with`](Self::record_with) gives their values.
    pub fn create_with_columns(
        options: &RunOptions,
        swarm: &Swarm,
        flown: bool,
        extra: &[&str],
    ) -> Result<Self, RunError> {
        let dir = &options.out_dir;
        if dir.exists() && holds_results(dir) {
            if !options.force {
                return Err(RunError::OutputExists { dir: dir.clone() });
            }
            // The summary marks a complete set: remove the old one first, so that old and new
            // files are never mistaken for one run.
            let old = dir.join("summary.json");
            if old.exists() {
                std::fs::remove_file(&old).map_err(io_error(&old))?;
            }
        }
        std::fs::create_dir_all(dir).map_err(io_error(dir))?;
        let mut series = OutputFile::create(dir, "timeseries.csv").map_err(io_error(dir))?;
        let mut trajectory = OutputFile::create(dir, "trajectory.csv").map_err(io_error(dir))?;
        let mut series_header = String::from("t,H,coverage,quality_ratio");
        for name in extra {
            series_header.push(',');
            series_header.push_str(name);
        }
        writeln!(series, "{series_header}").map_err(io_error(series.path()))?;
        let header = if flown {
            "t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg,ref_x,ref_y,ref_z,err_x,err_y,err_z"
        } else {
            "t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg"
        };
        writeln!(trajectory, "{header}").map_err(io_error(trajectory.path()))?;
        Ok(Self {
            dir: dir.clone(),
            ptz: matches!(swarm, Swarm::Ptz { .. }),
            series,
            trajectory,
            extra_columns: extra.len(),
        })
    }

    /// The rows of time `t_s`: `H`, coverage and quality ratio, the agents' `state`
    /// ([`state`] layout) and, for flown runs, the vehicles' `flight` rows
    /// ([`Simulation::flight_rows`]).
    pub fn record(
        &mut self,
        t_s: f64,
        values: (f64, f64, f64),
        state: &[f64],
        flight: Option<&[[f64; 6]]>,
    ) -> Result<(), RunError> {
        self.record_with(t_s, values, &[], state, flight)
    }

    /// [`record`](Self::record) with the values of the extra columns
    /// ([`create_with_columns`](Self::create_with_columns)); missing values are left empty.
    pub fn record_with(
        &mut self,
        t_s: f64,
        (h, coverage, quality_ratio): (f64, f64, f64),
        extra: &[f64],
        state: &[f64],
        flight: Option<&[[f64; 6]]>,
    ) -> Result<(), RunError> {
        let mut row = format!("{t_s},{h},{coverage},{quality_ratio}");
        for k in 0..self.extra_columns {
            row.push(',');
            if let Some(v) = extra.get(k) {
                row.push_str(&v.to_string());
            }
        }
        writeln!(self.series, "{row}").map_err(io_error(self.series.path()))?;
        trajectory_rows(&mut self.trajectory, t_s, self.ptz, state, flight)
            .map_err(io_error(self.trajectory.path()))
    }

    /// Writes `final.json` (`final_json`, without its newline) and `final.toml`, completes the
    /// streamed files, and writes `summary.json` last (the text `summary` returns), so that its
    /// presence says the set is complete.
    pub fn finish(
        self,
        final_json: &str,
        final_toml: &str,
        summary: impl FnOnce() -> Result<String, RunError>,
    ) -> Result<(), RunError> {
        let dir = &self.dir;
        write_file(dir, "final.json", format!("{final_json}\n").as_bytes())
            .map_err(io_error(dir))?;
        write_file(dir, "final.toml", final_toml.as_bytes()).map_err(io_error(dir))?;
        self.commit(summary)
    }

    /// [`RunFiles::finish`] with `final.json` streamed from `report` (never the whole document
    /// in memory) and the final scenario written back (`final.toml`, and
    /// `final-agents.csv` beside it for agents that came from a CSV file).
    pub fn finish_streamed(
        self,
        report: &Report<'_>,
        final_scenario: &Scenario,
        summary: impl FnOnce() -> Result<String, RunError>,
    ) -> Result<(), RunError> {
        write_final_json(&self.dir, report)?;
        crate::write::write_final_scenario(&self.dir, final_scenario)
            .map_err(io_error(&self.dir))?;
        self.commit(summary)
    }

    /// Commits the CSVs, then writes `summary.json` last.
    fn commit(self, summary: impl FnOnce() -> Result<String, RunError>) -> Result<(), RunError> {
        let dir = &self.dir;
        let series_path = self.series.path().to_path_buf();
        self.series.commit().map_err(io_error(&series_path))?;
        let trajectory_path = self.trajectory.path().to_path_buf();
        self.trajectory
            .commit()
            .map_err(io_error(&trajectory_path))?;
        let text = summary()?;
        write_file(dir, "summary.json", format!("{text}\n").as_bytes()).map_err(io_error(dir))?;
        Ok(())
    }
}

/// `summary.json` as its text (without the final newline).
pub fn summary_json(summary: &RunSummary) -> Result<String, RunError> {
    serde_json::to_string_pretty(summary).map_err(|e| RunError::Report(ReportError::Json(e)))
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
    run_with_progress(scenario, options, stop, &mut |p: &Progress| {
        progress(p.step, p.total)
    })
}

/// Where a run stands after a step, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Steps done.
    pub step: u64,
    /// Steps planned.
    pub total: u64,
    /// Simulated time, seconds.
    pub t_s: f64,
    /// `H` after the step.
    pub h: f64,
    /// Coverage after the step, in `[0, 1]`.
    pub coverage: f64,
}

/// [`run`], with `progress` told the step, the time, `H` and the coverage after every step.
pub fn run_with_progress(
    scenario: &Scenario,
    options: &RunOptions,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    scenario.control().ok_or(RunError::NoControl)?;
    let mut sim = Simulation::new(scenario)?;
    let mut files = RunFiles::create_with_columns(
        options,
        scenario.swarm(),
        scenario.vehicle().is_some(),
        &sim.series_columns(),
    )?;
    let e = sim.evaluation();
    let mut stats = RunStats::new(sim.steps_planned(), e.h);
    files.record_with(
        0.0,
        (e.h, e.coverage, e.quality_ratio),
        sim.series_extras(),
        &state(&sim.all_agents()),
        sim.flight_rows().as_deref(),
    )?;
    let total = stats.steps_planned;
    let mut interrupted = false;
    while stats.steps < total {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        let report = sim.step()?;
        stats.add(&report);
        files.record_with(
            report.t_s,
            (report.h, report.coverage, report.quality_ratio),
            sim.series_extras(),
            &state(&sim.all_agents()),
            sim.flight_rows().as_deref(),
        )?;
        progress(&Progress {
            step: stats.steps,
            total,
            t_s: report.t_s,
            h: report.h,
            coverage: report.coverage,
        });
    }

    // A failure due at the last step (`[[events]]`) still takes effect.
    if !interrupted {
        sim.apply_failures()?;
    }
    let mut summary = sim.summary(&stats, interrupted);
    let final_scenario = sim.current_scenario();
    let final_evaluation = sim.final_evaluation()?;
    let report = sim.report_of(&final_scenario, &final_evaluation)?;
    files.finish_streamed(&report, &final_scenario, || {
        summary.wall_time_s = started.elapsed().as_secs_f64();
        summary_json(&summary)
    })?;
    Ok(summary)
}

/// `final.json`, streamed into its [`OutputFile`] (the eval report's one JSON writer).
fn write_final_json(dir: &Path, report: &Report<'_>) -> Result<(), RunError> {
    let io = |source| RunError::Io {
        path: dir.join("final.json"),
        source,
    };
    let mut file = OutputFile::create(dir, "final.json").map_err(io)?;
    match report.write_json(&mut file) {
        Ok(()) => {}
        Err(ReportError::Write(e)) => return Err(io(e)),
        Err(e) => return Err(RunError::Report(e)),
    }
    file.write_all(b"\n").map_err(io)?;
    file.commit().map_err(io)?;
    Ok(())
}
