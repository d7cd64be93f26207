//! Reading a run directory back: the scenario of `final.toml`, the rows of `timeseries.csv` and
//! the agents' states of `trajectory.csv`, for the replay and the figures (`gvcover replay`,
//! `gvcover plot`).
//!
//! The numbers are parsed exactly as written (Rust prints the shortest decimal that reads back to
//! the same `f64`), so a state rebuilt from `trajectory.csv` is the state the run wrote, up to
//! the rounding of angles between degrees and radians.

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
    /// `trajectory.csv`: per step (and the start), its time and each agent's state as the file
    /// writes it: `[x, y, z, pan_deg, tilt_deg, half_fov_deg]` for PTZ cameras, `[x, y]` for disks.
    /// Every agent of [`scenario`](Self::scenario), failed ones included.
    pub states: Vec<(f64, Vec<Vec<f64>>)>,
    /// The agents that failed, in time order (`summary.json`); empty without failures.
    pub failed: Vec<FailedAgent>,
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

impl RunData {
    /// Reads the run in `dir`.
    pub fn read(dir: &Path) -> Result<Self, RunDirError> {
        let toml_path = dir.join("final.toml");
        let text = read(&toml_path)?;
        let scenario = Scenario::parse(&text, &toml_path).map_err(RunDirError::Scenario)?;
        let series_path = dir.join("timeseries.csv");
        let mut series = Vec::new();
        let series_text = read(&series_path)?;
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
        let mut states: Vec<(f64, Vec<Vec<f64>>)> = Vec::new();
        for (k, row) in read(&path)?.lines().enumerate().skip(1) {
            let line = k + 1;
            let cols: Vec<&str> = row.split(',').collect();
            if cols.len() < 8 {
                return Err(RunDirError::Csv {
                    path,
                    line,
                    message: format!("expected at least 8 columns, found {}", cols.len()),
                });
            }
            let t = number(&path, line, "t", cols[0])?;
            let index: usize = cols[1].trim().parse().map_err(|_| RunDirError::Csv {
                path: path.clone(),
                line,
                message: format!("agent = {:?} is not an index", cols[1]),
            })?;
            let names = ["x", "y", "z", "pan_deg", "tilt_deg", "half_fov_deg"];
            let width = if ptz { 6 } else { 2 };
            let state = (0..width)
                .map(|c| number(&path, line, names[c], cols[2 + c]))
                .collect::<Result<Vec<f64>, _>>()?;
            let starts_step = states.last().is_none_or(|(_, s)| s.len() == agents);
            if starts_step {
                states.push((t, Vec::with_capacity(agents)));
            }
            let Some((t_step, step)) = states.last_mut() else {
                continue;
            };
            if index != step.len() || t.to_bits() != t_step.to_bits() {
                return Err(RunDirError::Csv {
                    path,
                    line,
                    message: format!(
                        "expected agent {} at t = {t_step}, found agent {index} at t = {t}",
                        step.len()
                    ),
                });
            }
            step.push(state);
        }
        if states.last().is_some_and(|(_, s)| s.len() != agents) || states.is_empty() {
            return Err(RunDirError::Csv {
                path,
                line: 1,
                message: format!("expected whole steps of {agents} agents"),
            });
        }
        if states.len() != series.len() {
            return Err(RunDirError::Csv {
                path: series_path,
                line: 1,
                message: format!(
                    "{} rows, but trajectory.csv has {} steps",
                    series.len(),
                    states.len()
                ),
            });
        }
        let scenario = if failed.is_empty() {
            scenario
        } else {
            let last = states.last().map(|(_, s)| s);
            let swarm = whole_swarm(scenario.swarm(), &failed, |i| {
                last.and_then(|s| s.get(i)).cloned()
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
            states,
            failed,
        })
    }

    /// The agents out of the partition at step `k`, increasing: those failed by then (a failed
    /// agent's last planned row is the one at its `at_s`).
    pub fn failed_by(&self, k: usize) -> Vec<usize> {
        let t = self.states.get(k).map_or(0.0, |s| s.0);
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
        let Some((_, states)) = self.states.get(k) else {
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
