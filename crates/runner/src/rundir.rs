//! Reading a run directory back: the scenario of `final.toml`, the rows of `timeseries.csv` and
//! the agents' states of `trajectory.csv`, for the replay and the figures (`gvcover replay`,
//! `gvcover plot`).
//!
//! The numbers are parsed exactly as written (Rust prints the shortest decimal that reads back to
//! the same `f64`), so a state rebuilt from `trajectory.csv` is the state the run wrote, up to
//! the rounding of angles between degrees and radians.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use gvcover_geometry::Coord;
use thiserror::Error;

use gvcover_partition::PtzAgent;
use gvcover_sensing::{DiskAgent, PtzPose, Uncertainty};
use serde::Deserialize;

use crate::{FailedAgent, Scenario, ScenarioError, Swarm};

/// Why a run directory cannot be read.
#[derive(Debug, Error)]
pub enum RunDirError {
    /// A file of the run is missing or unreadable. Remedy: point at a directory written by
    /// `gvcover run` (it holds `final.toml`, `timeseries.csv` and `trajectory.csv`).
    #[error("{}: cannot read (is this a directory written by `gvcover run`?)", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// `final.toml` is not a valid scenario. Remedy: rerun `gvcover run`; the file is written by it.
    #[error("the run's final.toml is not a valid scenario")]
    Scenario(#[source] ScenarioError),
    /// A CSV file does not have the columns and numbers `gvcover run` writes. Remedy: rerun
    /// `gvcover run`; do not edit its files.
    #[error("{}:{line}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// One row of `timeseries.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesRow {
    /// Time, seconds.
    pub t_s: f64,
    /// The objective `H`.
    pub h: f64,
    /// Coverage, in `[0, 1]`.
    pub coverage: f64,
    /// Quality ratio, in `[0, 1]`.
    pub quality_ratio: f64,
}

/// A run read back from its directory.
#[derive(Debug, Clone)]
pub struct RunData {
    /// The scenario of `final.toml` with every agent of the run, in the scenario's order: the
    /// survivors of `final.toml` at their final state and, for a run with failures
    /// (`[[events]]`), the failed agents where they stopped (their parameters from
    /// `summary.json`'s `failed`).
    pub scenario: Scenario,
    /// `timeseries.csv`, one row per step and the start.
    pub series: Vec<SeriesRow>,
    /// `trajectory.csv`: per step (and the start), its time and each agent's state. Every agent
    /// of [`scenario`](Self::scenario), failed ones included.
    pub trajectory: Trajectory,
    /// The agents that failed, in time order (`summary.json`); empty without failures.
    pub failed: Vec<FailedAgent>,
}

/// The states of `trajectory.csv`, per step (and the start) its time and each agent's state as
/// the file writes it: `[x, y, z, pan_deg, tilt_deg, half_fov_deg]` for PTZ cameras, `[x, y]`
/// for disks.
///
/// The numbers are held in one array, step by step and agent by agent, 8 bytes each: a vector
/// per row cost 40 bytes more a row (1.01 million rows for 10,000 agents and 100 steps), and the
/// file is read a line at a time, never whole (55 MB for those rows).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Each step's time, seconds.
    times: Vec<f64>,
    /// Agents per step.
    agents: usize,
    /// Numbers per state: 6 (PTZ) or 2 (disk).
    width: usize,
    /// `times.len() × agents × width` numbers.
    values: Vec<f64>,
}

impl Trajectory {
    /// Steps, the start included.
    pub fn steps(&self) -> usize {
        self.times.len()
    }

    /// Agents of each step.
    pub fn agents(&self) -> usize {
        self.agents
    }

    /// Each step's time, seconds.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The time of step `k`, seconds.
    pub fn time(&self, k: usize) -> Option<f64> {
        self.times.get(k).copied()
    }

    /// The states of step `k`, agent by agent.
    pub fn step(&self, k: usize) -> Option<std::slice::ChunksExact<'_, f64>> {
        let n = self.agents * self.width;
        let start = k.checked_mul(n)?;
        let values = self.values.get(start..start.checked_add(n)?)?;
        (k < self.times.len() && self.width > 0).then(|| values.chunks_exact(self.width))
    }

    /// The state of agent `i` at step `k`.
    pub fn state(&self, k: usize, i: usize) -> Option<&[f64]> {
        if i >= self.agents {
            return None;
        }
        self.step(k)?.nth(i)
    }
}

/// `summary.json`'s part that a reader of the run needs.
#[derive(Debug, Default, Deserialize)]
struct SummaryPart {
    #[serde(default)]
    failed: Vec<FailedAgent>,
}

/// The failures of the run in `dir` (`summary.json`'s `failed`; none if the run wrote no summary
/// or had no failures).
pub(crate) fn read_failed(dir: &Path) -> Result<Vec<FailedAgent>, RunDirError> {
    let path = dir.join("summary.json");
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(source) => return Err(RunDirError::Read { path, source }),
    };
    let part: SummaryPart = serde_json::from_str(&text).map_err(|e| RunDirError::Csv {
        path: path.clone(),
        line: e.line(),
        message: format!("not the summary `gvcover run` writes: {e}"),
    })?;
    Ok(part.failed)
}

/// The indices, in the whole swarm of `total` agents, of the agents not in `failed`: those of
/// `final.toml`, in order.
pub(crate) fn survivors(total: usize, failed: &[FailedAgent]) -> Vec<usize> {
    (0..total)
        .filter(|i| failed.iter().all(|f| f.agent != *i))
        .collect()
}

/// The swarm of `survivors` (`final.toml`'s agents) with `failed` put back at their indices;
/// a failed agent's state is `state(agent)` (`trajectory.csv`'s, which [`RunData::swarm_at`]
/// sets anyway). `None` if the indices do not fit together.
fn whole_swarm(
    survivors: &Swarm,
    failed: &[FailedAgent],
    state: impl Fn(usize) -> Option<Vec<f64>>,
) -> Option<Swarm> {
    let total = survivors.len() + failed.len();
    let alive = self::survivors(total, failed);
    if alive.len() != survivors.len() {
        return None;
    }
    Some(match survivors {
        Swarm::Ptz { camera, agents } => Swarm::Ptz {
            camera: *camera,
            agents: interleave(agents, failed, |f| {
                let [x, y, z, pan, tilt, fov] = state(f.agent)?[..] else {
                    return None;
                };
                let pose = PtzPose::from_degrees([x, y, z], pan, tilt, fov);
                let u = Uncertainty::new(f.uncertainty.horizontal, f.uncertainty.vertical?);
                Some(PtzAgent::new(pose, u))
            })?,
        },
        Swarm::Disk { partition, agents } => Swarm::Disk {
            partition: *partition,
            agents: interleave(agents, failed, |f| {
                let s = state(f.agent)?;
                let (x, y) = (*s.first()?, *s.get(1)?);
                Some(DiskAgent::new([x, y], f.radius?, f.uncertainty.horizontal))
            })?,
        },
    })
}

/// `live` (in order) with `make(f)` put in at each failed agent's index.
fn interleave<T: Copy>(
    live: &[T],
    failed: &[FailedAgent],
    make: impl Fn(&FailedAgent) -> Option<T>,
) -> Option<Vec<T>> {
    let mut live = live.iter();
    (0..live.len() + failed.len())
        .map(|i| match failed.iter().find(|f| f.agent == i) {
            None => live.next().copied(),
            Some(f) => make(f),
        })
        .collect()
}

fn read(path: &Path) -> Result<String, RunDirError> {
    std::fs::read_to_string(path).map_err(|source| RunDirError::Read {
        path: path.to_path_buf(),
        source,
    })
}

fn number(path: &Path, line: usize, field: &str, text: &str) -> Result<f64, RunDirError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(RunDirError::Csv {
            path: path.to_path_buf(),
            line,
            message: format!("{field} = {text:?} is not a finite number"),
        }),
    }
}

/// `trajectory.csv` at `path`, streamed line by line: whole steps of `agents` states (PTZ
/// cameras' or disks'), in agent order, each step's rows at one time. `steps` is the number of
/// steps `timeseries.csv` has, which the array is made for (a file with more grows it).
fn read_trajectory(
    path: &Path,
    agents: usize,
    ptz: bool,
    steps: usize,
) -> Result<Trajectory, RunDirError> {
    let io = |source| RunDirError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    // The shortest row `gvcover run` writes (`t,i,x,y,,,,` with one-digit numbers) has 12
    // bytes: so many rows can the file hold, whatever timeseries.csv says.
    let most_rows = file
        .metadata()
        .map_or(0, |m| usize::try_from(m.len() / 12).unwrap_or(usize::MAX));
    let width = if ptz { 6 } else { 2 };
    let mut trajectory = Trajectory {
        times: Vec::with_capacity(steps.min(most_rows)),
        agents,
        width,
        values: Vec::with_capacity(
            steps
                .saturating_mul(agents)
                .min(most_rows)
                .saturating_mul(width),
        ),
    };
    let names = ["x", "y", "z", "pan_deg", "tilt_deg", "half_fov_deg"];
    let mut reader = std::io::BufReader::with_capacity(1 << 16, file);
    let mut text = String::new();
    // Agents read of the step being read.
    let mut filled = 0;
    let mut rows = || -> Result<(), RunDirError> {
        for k in 0.. {
            text.clear();
            if reader.read_line(&mut text).map_err(io)? == 0 {
                break;
            }
            if k == 0 {
                continue;
            }
            let line = k + 1;
            // As `str::lines` ends a line: at `\n`, or at `\r\n`.
            let row = text
                .strip_suffix('\n')
                .map_or(text.as_str(), |r| r.strip_suffix('\r').unwrap_or(r));
            let columns = row.split(',').count();
            if columns < 8 {
                return Err(RunDirError::Csv {
                    path: path.to_path_buf(),
                    line,
                    message: format!("expected at least 8 columns, found {columns}"),
                });
            }
            let mut cols = row.split(',');
            let mut next = || cols.next().unwrap_or_default();
            let t = number(path, line, "t", next())?;
            let index_text = next();
            let index: usize = index_text.trim().parse().map_err(|_| RunDirError::Csv {
                path: path.to_path_buf(),
                line,
                message: format!("agent = {index_text:?} is not an index"),
            })?;
            let mut state = [0.0; 6];
            for (c, v) in state.iter_mut().take(width).enumerate() {
                *v = number(path, line, names[c], next())?;
            }
            if trajectory.times.is_empty() || filled == agents {
                trajectory.times.push(t);
                filled = 0;
            }
            let t_step = trajectory.times.last().copied().unwrap_or(t);
            if index != filled || t.to_bits() != t_step.to_bits() {
                return Err(RunDirError::Csv {
                    path: path.to_path_buf(),
                    line,
                    message: format!(
                        "expected agent {filled} at t = {t_step}, found agent {index} at t = {t}"
                    ),
                });
            }
            trajectory.values.extend_from_slice(&state[..width]);
            filled += 1;
        }
        Ok(())
    };
    if let Err(e) = rows() {
        // A file that is not text says so first, wherever it is not, as when the whole file was
        // read before its rows were.
        if matches!(e, RunDirError::Csv { .. }) {
            let mut rest = String::new();
            while reader.read_line(&mut rest).map_err(io)? > 0 {
                rest.clear();
            }
        }
        return Err(e);
    }
    if trajectory.times.is_empty() || filled != agents {
        return Err(RunDirError::Csv {
            path: path.to_path_buf(),
            line: 1,
            message: format!("expected whole steps of {agents} agents"),
        });
    }
    Ok(trajectory)
}

impl RunData {
    /// Reads the run in `dir`.
    pub fn read(dir: &Path) -> Result<Self, RunDirError> {
        let toml_path = dir.join("final.toml");
        let text = read(&toml_path)?;
        let scenario = Scenario::parse(&text, &toml_path).map_err(RunDirError::Scenario)?;
        let series_path = dir.join("timeseries.csv");
        let series_text = read(&series_path)?;
        let mut series = Vec::with_capacity(series_text.lines().count().saturating_sub(1));
        // `t,H,coverage,quality_ratio`, then the columns of `[noise]` and `[communication]`
        // (`Simulation::series_columns`), which the header names.
        let width = series_text
            .lines()
            .next()
            .map_or(4, |h| h.split(',').count().max(4));
        for (k, row) in series_text.lines().enumerate().skip(1) {
            let cols: Vec<&str> = row.split(',').collect();
            if cols.len() != width {
                return Err(RunDirError::Csv {
                    path: series_path,
                    line: k + 1,
                    message: format!(
                        "expected {width} columns (t,H,coverage,quality_ratio and the header's \
                         others), found {}",
                        cols.len()
                    ),
                });
            }
            let n = |c: usize, name: &str| number(&series_path, k + 1, name, cols[c]);
            series.push(SeriesRow {
                t_s: n(0, "t")?,
                h: n(1, "H")?,
                coverage: n(2, "coverage")?,
                quality_ratio: n(3, "quality_ratio")?,
            });
        }
        let failed = read_failed(dir)?;
        let agents = scenario.swarm().len() + failed.len();
        let ptz = matches!(scenario.swarm(), Swarm::Ptz { .. });
        let path = dir.join("trajectory.csv");
        let trajectory = read_trajectory(&path, agents, ptz, series.len())?;
        if trajectory.steps() != series.len() {
            return Err(RunDirError::Csv {
                path: series_path,
                line: 1,
                message: format!(
                    "{} rows, but trajectory.csv has {} steps",
                    series.len(),
                    trajectory.steps()
                ),
            });
        }
        let scenario = if failed.is_empty() {
            scenario
        } else {
            let last = trajectory.steps().saturating_sub(1);
            let swarm = whole_swarm(scenario.swarm(), &failed, |i| {
                trajectory.state(last, i).map(<[f64]>::to_vec)
            })
            .ok_or_else(|| RunDirError::Csv {
                path: dir.join("summary.json"),
                line: 1,
                message: format!(
                    "its failed agents do not fit final.toml's {} agents and trajectory.csv's {agents}",
                    scenario.swarm().len()
                ),
            })?;
            scenario.with_swarm(swarm)
        };
        Ok(Self {
            scenario,
            series,
            trajectory,
            failed,
        })
    }

    /// The agents out of the partition at step `k`, increasing: those failed by then (a failed
    /// agent's last planned row is the one at its `at_s`).
    pub fn failed_by(&self, k: usize) -> Vec<usize> {
        let t = self.trajectory.time(k).unwrap_or(0.0);
        let mut out: Vec<usize> = self
            .failed
            .iter()
            .filter(|f| t > f.at_s + 1e-9 * f.at_s.abs().max(1.0))
            .map(|f| f.agent)
            .collect();
        out.sort_unstable();
        out
    }

    /// The indices of the agents in the partition at step `k`: all but [`failed_by`].
    ///
    /// [`failed_by`]: Self::failed_by
    pub fn alive_at(&self, k: usize) -> Vec<usize> {
        let out = self.failed_by(k);
        (0..self.scenario.swarm().len())
            .filter(|i| out.binary_search(i).is_err())
            .collect()
    }

    /// The swarm of the agents in the partition at step `k` (0 is the start; [`alive_at`]), with
    /// their states of that step.
    ///
    /// [`alive_at`]: Self::alive_at
    pub fn swarm_at(&self, k: usize) -> Swarm {
        let whole = self.whole_swarm_at(k);
        if self.failed.is_empty() {
            return whole;
        }
        crate::failure::subset(&whole, &self.alive_at(k))
    }

    /// Every agent of the run (failed ones included) with its state of step `k`.
    pub fn whole_swarm_at(&self, k: usize) -> Swarm {
        let mut swarm = self.scenario.swarm().clone();
        let Some(states) = self.trajectory.step(k) else {
            return swarm;
        };
        match &mut swarm {
            Swarm::Ptz { agents, .. } => {
                for (a, s) in agents.iter_mut().zip(states) {
                    if let [x, y, z, pan, tilt, fov] = s[..] {
                        a.pose.q = Coord { x, y };
                        a.pose.z_m = z;
                        a.pose.pan_rad = pan.to_radians();
                        a.pose.tilt_rad = tilt.to_radians();
                        a.pose.half_fov_rad = fov.to_radians();
                    }
                }
            }
            Swarm::Disk { agents, .. } => {
                for (a, s) in agents.iter_mut().zip(states) {
                    if let [x, y, ..] = s[..] {
                        a.q = Coord { x, y };
                    }
                }
            }
        }
        swarm
    }

    /// The scenario with the states of step `k`.
    pub fn scenario_at(&self, k: usize) -> Scenario {
        self.scenario.with_swarm(self.swarm_at(k))
    }
}
