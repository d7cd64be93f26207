//! `[control] avoid_collisions` and `overlap = "separate"`: the stepper's collision rules, with
//! the queries of `gvcover-collide` (the crate that owns them).
//!
//! - **Avoiding collisions** (`Collisions::avoid`). After the law's step (and the motion limits
//!   and `keep_in_region`), each agent's new ground position is projected onto its buffered cell:
//!   the half-planes that keep its horizontal uncertainty disk on its side of every neighbour's,
//!   each pair sharing the gap between them half and half ([`gvcover_collide::limit_moves`]). The
//!   cell is convex and holds the agent's position at the start of the step, so no two disks
//!   overlap at the end of the step nor at any instant of it (each agent moving straight and
//!   uniformly over the step). With `keep_in_region` as well, a projected move is then only
//!   shortened by the keep-in path check ([`KeepIn::shorten`]), never projected again: a shorter
//!   move stays in the convex cell, so both invariants hold.
//! - **Separating** (`Collisions::separate`). With `overlap = "separate"`, an agent whose disk
//!   overlaps another's at the start of a step spends the step moving apart along their line of
//!   centres ([`gvcover_collide::separation_moves`], capped by the horizontal speed limit) instead
//!   of following the law on its ground position; altitude and camera angles still follow the law.
//!   Its separating move is not halved in monotone mode. Once no disk overlaps it, the law takes
//!   over. With the default `overlap = "paper"` overlapping agents follow the law as the paper's
//!   do (a GV cell of an overlapping agent is empty, so the law gives nothing).
//!
//! - **Failed agents** ([`Stepper::fail`](crate::Stepper::fail)) stop where they are and stay
//!   obstacles: a live agent may use the whole gap to a failed agent's disk (the obstacle does not
//!   move), separating moves push only the live agent, and failed agents are never moved.
//! - **Noisy localisation** ([`Stepper::with_localisation`](crate::Stepper::with_localisation)).
//!   The rules are the planner's: they see the estimates, each within its `r^q` of the truth
//!   ([`gvcover_collide::limit_moves_among`] with errors `r^q`), and limit the estimate's move,
//!   which the truth then makes. What is guaranteed is about the truth: if the true disks (radius
//!   `r^q` about the true positions) are apart at the start of a step, they are apart along it
//!   and at its end. The separating moves of `overlap = "separate"` are decided on the estimates
//!   (the planner's GV cells are empty where the estimated disks overlap).
//!
//! A stepper that avoids collisions from a start with overlapping disks and the `paper` policy is
//! refused ([`ControlError::OverlappingStart`]): the rule keeps disks apart, it cannot part them.
//! Every comparison keeps the slack of the tolerance's `merge_m`.

use gvcover_collide::{
    Disk, Estimated, limit_moves, limit_moves_among, overlapping_pairs, separation_moves_among,
};
use gvcover_geometry::{Coord, Tolerance};

use crate::{ControlError, KeepIn, MotionLimits, Swarm};

/// What to do with agents whose uncertainty disks overlap (`control.overlap`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OverlapPolicy {
    /// The paper's behaviour: nothing special (`"paper"`, the default).
    #[default]
    Paper,
    /// Overlapping agents first move apart along their line of centres (`"separate"`).
    Separate,
}

impl OverlapPolicy {
    /// The name used in scenario files: `paper` or `separate`.
    pub fn name(self) -> &'static str {
        match self {
            OverlapPolicy::Paper => "paper",
            OverlapPolicy::Separate => "separate",
        }
    }
}

/// The collision rules of a stepper (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collisions {
    /// Whether every step keeps the uncertainty disks apart (`control.avoid_collisions`).
    pub avoid: bool,
    /// What to do with disks that overlap (`control.overlap`).
    pub overlap: OverlapPolicy,
    slack_m: f64,
}

impl Collisions {
    /// The rules with the slack of `tol.merge_m`.
    pub fn new(avoid: bool, overlap: OverlapPolicy, tol: &Tolerance) -> Self {
        Self {
            avoid,
            overlap,
            slack_m: tol.merge_m,
        }
    }

    /// Whether the rules change anything (`avoid` or `separate`).
    pub fn active(&self) -> bool {
        self.avoid || self.overlap == OverlapPolicy::Separate
    }

    /// Refuses a start the rules cannot keep: disks that overlap when avoiding collisions with the
    /// `paper` policy.
    pub(crate) fn check_start(&self, swarm: &Swarm) -> Result<(), ControlError> {
        if !self.avoid || self.overlap == OverlapPolicy::Separate {
            return Ok(());
        }
        match first_overlap(swarm) {
            Some((a, b, distance_m, needed_m)) => Err(ControlError::OverlappingStart {
                a,
                b,
                distance_m,
                needed_m,
            }),
            None => Ok(()),
        }
    }

    /// Replaces the ground move of every agent that overlaps another or an obstacle at the start
    /// of the step by its separating move, capped by `limits` over `dt_s` (module docs). `seen` is
    /// the swarm the planner sees at the start of the step (the estimate of `truth`, or `truth`
    /// itself), `obstacles` the failed agents' disks as the planner saw them; the move is added to
    /// the true position.
    pub(crate) fn separate(
        &self,
        step: Step<'_>,
        next: &mut Swarm,
        limits: &MotionLimits,
        dt_s: f64,
    ) {
        if self.overlap != OverlapPolicy::Separate {
            return;
        }
        let disks = disks(step.seen);
        let fixed: Vec<Disk> = step.obstacles.iter().map(|o| o.disk).collect();
        let moves = separation_moves_among(&disks, &fixed);
        if moves.iter().all(Option::is_none) {
            return;
        }
        let start = positions(step.truth);
        let mut q = positions(next);
        for (k, m) in moves.iter().enumerate() {
            if let (Some(m), Some(q), Some(p)) = (m, q.get_mut(k), start.get(k)) {
                let d = limits.horizontal(*m, dt_s);
                *q = Coord {
                    x: p.x + d.x,
                    y: p.y + d.y,
                };
            }
        }
        set_positions(next, &q);
    }

    /// Projects every agent's ground move from `step.truth` to `next` onto its buffered cell
    /// among the others and the obstacles, as the planner sees them (`step.seen`, each known within
    /// its `r^q` of the truth when `step.noisy`), then shortens it by `keep_in`'s path check if
    /// there is one (module docs).
    pub(crate) fn avoid(&self, step: Step<'_>, next: &mut Swarm, keep_in: Option<&KeepIn>) {
        if !self.avoid {
            return;
        }
        let truth = disks(step.truth);
        let targets = positions(next);
        let mut moved = if step.noisy {
            // The planner's rule on the estimates (module docs): the move of each estimate,
            // limited, is the move of the truth.
            let seen: Vec<Estimated> = disks(step.seen)
                .into_iter()
                .map(|disk| Estimated {
                    disk,
                    error_m: disk.radius_m,
                })
                .collect();
            let seen_targets: Vec<Coord<f64>> = seen
                .iter()
                .zip(&truth)
                .zip(&targets)
                .map(|((s, t), x)| Coord {
                    x: s.disk.centre.x + (x.x - t.centre.x),
                    y: s.disk.centre.y + (x.y - t.centre.y),
                })
                .collect();
            let limited = limit_moves_among(&seen, &seen_targets, step.obstacles, self.slack_m);
            limited
                .iter()
                .zip(&seen_targets)
                .zip(seen.iter().zip(&truth).zip(&targets))
                .map(|((l, st), ((s, t), x))| {
                    if l == st {
                        *x
                    } else {
                        Coord {
                            x: t.centre.x + (l.x - s.disk.centre.x),
                            y: t.centre.y + (l.y - s.disk.centre.y),
                        }
                    }
                })
                .collect()
        } else if step.obstacles.is_empty() {
            limit_moves(&truth, &targets, self.slack_m)
        } else {
            let exact: Vec<Estimated> = truth.iter().copied().map(Estimated::exact).collect();
            limit_moves_among(&exact, &targets, step.obstacles, self.slack_m)
        };
        if let Some(k) = keep_in {
            for ((m, t), d) in moved.iter_mut().zip(&targets).zip(&truth) {
                if m != t {
                    *m = k.shorten(d.centre, *m, d.radius_m);
                }
            }
        }
        set_positions(next, &moved);
    }
}

/// What the collision rules of one step know: the true state at its start, the swarm the planner
/// sees there, whether that is an estimate, and the obstacles (failed agents) as the planner saw
/// them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step<'a> {
    /// The true state at the start of the step.
    pub(crate) truth: &'a Swarm,
    /// The planner's view of it (`truth` itself without noisy localisation).
    pub(crate) seen: &'a Swarm,
    /// Whether `seen` is an estimate, each centre within its `r^q` of the truth.
    pub(crate) noisy: bool,
    /// The failed agents' disks as the planner saw them, with their errors.
    pub(crate) obstacles: &'a [Estimated],
}

/// The first pair of agents (in index order) whose uncertainty disks overlap, with the distance
/// between their ground positions and the sum of their radii.
pub fn first_overlap(swarm: &Swarm) -> Option<(usize, usize, f64, f64)> {
    let disks = disks(swarm);
    overlapping_pairs(&disks, 0.0).first().map(|&(a, b, gap)| {
        let needed = disks[a].radius_m + disks[b].radius_m;
        (a, b, gap + needed, needed)
    })
}

/// Each agent's horizontal uncertainty disk.
pub fn disks(swarm: &Swarm) -> Vec<Disk> {
    match swarm {
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .map(|a| Disk {
                centre: a.pose.q,
                radius_m: a.uncertainty.horizontal_m,
            })
            .collect(),
        Swarm::Disk { agents, .. } => agents
            .iter()
            .map(|a| Disk {
                centre: a.q,
                radius_m: a.uncertainty_m,
            })
            .collect(),
    }
}

fn positions(swarm: &Swarm) -> Vec<Coord<f64>> {
    disks(swarm).iter().map(|d| d.centre).collect()
}

fn set_positions(swarm: &mut Swarm, q: &[Coord<f64>]) {
    match swarm {
        Swarm::Ptz { agents, .. } => {
            for (a, q) in agents.iter_mut().zip(q) {
                a.pose.q = *q;
            }
        }
        Swarm::Disk { agents, .. } => {
            for (a, q) in agents.iter_mut().zip(q) {
                a.q = *q;
            }
        }
    }
}
