//! Agent failures during a run: the `[[events]]` tables of a scenario.
//!
//! ```toml
//! [[events]]
//! at_s = 60.0
//! fail = [1, 4]          # agent indices, from 0
//! ```
//!
//! A failed agent stops where it is and drops out of the partition and of the objective: from the
//! first step at or after `at_s` the swarm that the control law and the evaluation see holds only
//! the agents still alive, and the others re-cover. It does not vanish physically: with
//! `avoid_collisions` (or `overlap = "separate"`) it stays an obstacle of the collision rules
//! where it stopped (`gvcover_control::Stepper::fail`). The outputs keep every agent in the
//! scenario's order (`trajectory.csv` repeats a failed agent's last state) and say which failed
//! and when (`summary.json` and `final.json`: `failed`). `final.toml` holds the survivors.
//!
//! Validation rejects indices outside the swarm, an agent failing twice, a failure
//! of every agent, times outside `(0, control.duration)`, and events without a `[control]` table
//! or with a `[vehicle]` table (flown runs do not lose agents yet).

use std::ops::Range;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::format::RawEvent;
use crate::problem::{Problem, Source};
use crate::{ControlSpec, Swarm};

/// One validated `[[events]]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureEvent {
    /// The time the file gives, seconds.
    pub at_s: f64,
    /// The step at whose start the agents fail: the first step time `k·dt ≥ at_s`.
    pub step: u64,
    /// The agents that fail, by index in the scenario, increasing.
    pub agents: Vec<usize>,
}

/// A failed agent in the outputs (`summary.json` and `final.json`: `failed`).
///
/// Besides the index and the time it carries the agent's own parameters, which `final.toml` (the
/// survivors) no longer holds: with its states in `trajectory.csv` they are what a reader of the
/// run directory ([`RunData`](crate::RunData): `gvcover replay`, the figures, `gvcover export
/// --trajectory`) needs to rebuild the swarm before the failure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FailedAgent {
    /// Its index in the scenario.
    pub agent: usize,
    /// The time it stopped, seconds (a step time). `trajectory.csv`'s row at this time is the
    /// last state planned with it; from the next row on it is out of the partition.
    pub at_s: f64,
    /// Its sensing radius `r^s` (disk sensors), metres; absent for PTZ cameras.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Its position uncertainty, named as in the scenario's `[agents.uncertainty]`.
    pub uncertainty: FailedUncertainty,
}

/// The uncertainty of a [`FailedAgent`], metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FailedUncertainty {
    /// `r^q` (PTZ cameras) or `r^u` (disk sensors).
    pub horizontal: f64,
    /// `r^z` (PTZ cameras); absent for disk sensors.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical: Option<f64>,
}

impl FailedAgent {
    /// Agent `agent` of `swarm`, failed at `at_s` (`None` if there is no such agent).
    fn of(swarm: &Swarm, agent: usize, at_s: f64) -> Option<Self> {
        let (radius, uncertainty) = match swarm {
            Swarm::Ptz { agents, .. } => {
                let u = agents.get(agent)?.uncertainty;
                (
                    None,
                    FailedUncertainty {
                        horizontal: u.horizontal_m,
                        vertical: Some(u.vertical_m),
                    },
                )
            }
            Swarm::Disk { agents, .. } => {
                let a = agents.get(agent)?;
                (
                    Some(a.radius_m),
                    FailedUncertainty {
                        horizontal: a.uncertainty_m,
                        vertical: None,
                    },
                )
            }
        };
        Some(Self {
            agent,
            at_s,
            radius,
            uncertainty,
        })
    }
}

/// The agents of `swarm` at `indices`, in that order (the survivors' swarm); indices outside the
/// swarm are skipped.
pub fn subset(swarm: &Swarm, indices: &[usize]) -> Swarm {
    swarm.subset(indices)
}

/// The whole swarm of a run with failures: the survivors move, the failed agents keep their last
/// state.
#[derive(Debug, Clone)]
pub(crate) struct Survivors {
    /// Every agent's latest state, in the scenario's order.
    all: Swarm,
    /// The indices of the agents alive, increasing: the stepper's agent `k` is agent `alive[k]`.
    alive: Vec<usize>,
    events: Vec<FailureEvent>,
    failed: Vec<FailedAgent>,
}

impl Survivors {
    pub(crate) fn new(swarm: &Swarm, events: &[FailureEvent]) -> Self {
        Self {
            all: swarm.clone(),
            alive: (0..swarm.len()).collect(),
            events: events.to_vec(),
            failed: Vec::new(),
        }
    }

    /// Records the stepper's state `live` (the survivors' latest states).
    fn update(&mut self, live: &Swarm) {
        match (&mut self.all, live) {
            (Swarm::Ptz { agents: all, .. }, Swarm::Ptz { agents, .. }) => {
                for (&i, a) in self.alive.iter().zip(agents) {
                    all[i] = *a;
                }
            }
            (Swarm::Disk { agents: all, .. }, Swarm::Disk { agents, .. }) => {
                for (&i, a) in self.alive.iter().zip(agents) {
                    all[i] = *a;
                }
            }
            // The stepper keeps the sensor kind.
            _ => {}
        }
    }

    /// If agents fail at the start of step `step` (time `t_s`), their indices in the stepper's
    /// swarm `live` (the survivors until then), increasing; `None` when nothing happens then.
    pub(crate) fn fail_at(&mut self, step: u64, t_s: f64, live: &Swarm) -> Option<Vec<usize>> {
        let failing: Vec<usize> = self
            .events
            .iter()
            .filter(|e| e.step == step)
            .flat_map(|e| e.agents.iter().copied())
            .collect();
        if failing.is_empty() {
            return None;
        }
        self.update(live);
        let local: Vec<usize> = (0..self.alive.len())
            .filter(|&k| failing.contains(&self.alive[k]))
            .collect();
        self.alive.retain(|i| !failing.contains(i));
        let mut failing = failing;
        failing.sort_unstable();
        let all = &self.all;
        self.failed.extend(
            failing
                .into_iter()
                .filter_map(|agent| FailedAgent::of(all, agent, t_s)),
        );
        Some(local)
    }

    /// Every agent's latest state with the stepper's state `live`, without recording it:
    /// `live` itself while no agent has failed.
    pub(crate) fn merged<'s>(&'s self, live: &'s Swarm) -> std::borrow::Cow<'s, Swarm> {
        if self.failed.is_empty() {
            return std::borrow::Cow::Borrowed(live);
        }
        let mut copy = self.clone();
        copy.update(live);
        std::borrow::Cow::Owned(copy.all)
    }

    /// The indices of the agents alive.
    pub(crate) fn alive(&self) -> &[usize] {
        &self.alive
    }

    /// The failures so far, in time order.
    pub(crate) fn failed(&self) -> &[FailedAgent] {
        &self.failed
    }
}

/// Validates the `[[events]]` tables against the swarm's size and the run, reporting every
/// problem to `problems`.
pub(crate) fn check(
    events: Option<&Spanned<Vec<Spanned<RawEvent>>>>,
    agents: Option<usize>,
    control: Option<&ControlSpec>,
    vehicle: bool,
    source: &Source<'_>,
    problems: &mut Vec<Problem>,
) -> Option<Vec<FailureEvent>> {
    let Some(events) = events else {
        return Some(Vec::new());
    };
    let mut report = |path: String, span: Range<usize>, value: Option<String>, why: String| {
        problems.push(source.problem(path, Some(span), value, why));
    };
    let Some(control) = control else {
        report(
            "events".into(),
            events.span(),
            None,
            "agents fail during a run: add a [control] table".into(),
        );
        return None;
    };
    if vehicle {
        report(
            "events".into(),
            events.span(),
            None,
            "failures are not supported in flown runs ([vehicle]) yet".into(),
        );
        return None;
    }
    let mut ok = true;
    let mut out = Vec::new();
    let mut seen: Vec<(usize, usize)> = Vec::new();
    for (e, event) in events.get_ref().iter().enumerate() {
        let raw = event.get_ref();
        let at = match &raw.at_s {
            None => {
                report(
                    format!("events[{e}].at_s"),
                    event.span(),
                    None,
                    "is required: the time in seconds when the agents fail".into(),
                );
                None
            }
            Some(n) => {
                let v = *n.get_ref();
                if v.is_finite() && v > 0.0 && v < control.duration_s() {
                    Some(v)
                } else {
                    report(
                        format!("events[{e}].at_s"),
                        n.span(),
                        Some(format!("{v}")),
                        format!(
                            "must lie in the run, (0, {}) s (control.duration)",
                            control.duration_s()
                        ),
                    );
                    None
                }
            }
        };
        let mut indices = Vec::new();
        match &raw.fail {
            None => report(
                format!("events[{e}].fail"),
                event.span(),
                None,
                "is required: the indices of the agents that fail, e.g. fail = [1, 4]".into(),
            ),
            Some(list) if list.get_ref().is_empty() => report(
                format!("events[{e}].fail"),
                list.span(),
                None,
                "must name at least one agent".into(),
            ),
            Some(list) => {
                for (k, index) in list.get_ref().iter().enumerate() {
                    let path = format!("events[{e}].fail[{k}]");
                    let v = *index.get_ref();
                    match (usize::try_from(v), agents) {
                        (Ok(i), Some(n)) if i < n => {
                            if let Some(&(first, _)) = seen.iter().find(|(_, j)| *j == i) {
                                report(
                                    path,
                                    index.span(),
                                    Some(v.to_string()),
                                    format!("agent {i} already fails in events[{first}]"),
                                );
                            } else {
                                seen.push((e, i));
                                indices.push(i);
                            }
                        }
                        (_, Some(n)) => report(
                            path,
                            index.span(),
                            Some(v.to_string()),
                            format!(
                                "is not an agent index: the scenario has agents 0 to {}",
                                n.saturating_sub(1)
                            ),
                        ),
                        // The agents themselves are invalid: reported there.
                        (_, None) => ok = false,
                    }
                }
            }
        }
        match at {
            Some(at_s) if !indices.is_empty() => {
                let dt = control.dt_s();
                // The first step time k·dt at or after `at_s`, forgiving rounding of at_s/dt.
                let k = (at_s / dt * (1.0 - crate::STEP_MULTIPLE_REL_TOL)).ceil();
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let step = (k.max(1.0) as u64).min(control.steps());
                indices.sort_unstable();
                out.push(FailureEvent {
                    at_s,
                    step,
                    agents: indices,
                });
            }
            _ => ok = false,
        }
    }
    if let Some(n) = agents
        && seen.len() >= n
        && n > 0
    {
        report(
            "events".into(),
            events.span(),
            None,
            format!("every one of the {n} agents fails: at least one must remain"),
        );
        return None;
    }
    ok.then_some(out)
}
