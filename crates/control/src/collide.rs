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
//! A stepper that avoids collisions from a start with overlapping disks and the `paper` policy is
//! refused ([`ControlError::OverlappingStart`]): the rule keeps disks apart, it cannot part them.
//! Every comparison keeps the slack of the tolerance's `merge_m`.

use gvcover_collide::{Disk, limit_moves, overlapping_pairs, separation_moves};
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

    /// Replaces the ground move of every agent that overlaps another at the start of the step
    /// (`prev`) by its separating move, capped by `limits` over `dt_s` (module docs).
    pub(crate) fn separate(
        &self,
        prev: &Swarm,
        next: &mut Swarm,
        limits: &MotionLimits,
        dt_s: f64,
    ) {
        if self.overlap != OverlapPolicy::Separate {
            return;
        }
        let disks = disks(prev);
        let moves = separation_moves(&disks);
        if moves.iter().all(Option::is_none) {
            return;
        }
        let mut q = positions(next);
        for (k, m) in moves.iter().enumerate() {
            if let (Some(m), Some(q)) = (m, q.get_mut(k)) {
                let d = limits.horizontal(*m, dt_s);
                *q = Coord {
                    x: disks[k].centre.x + d.x,
                    y: disks[k].centre.y + d.y,
                };
            }
        }
        set_positions(next, &q);
    }

    /// Projects every agent's ground move from `prev` to `next` onto its buffered cell, then
    /// shortens it by `keep_in`'s path check if there is one (module docs).
    pub(crate) fn avoid(&self, prev: &Swarm, next: &mut Swarm, keep_in: Option<&KeepIn>) {
        if !self.avoid {
            return;
        }
        let disks = disks(prev);
        let targets = positions(next);
        let mut moved = limit_moves(&disks, &targets, self.slack_m);
        if let Some(k) = keep_in {
            for ((m, t), d) in moved.iter_mut().zip(&targets).zip(&disks) {
                if m != t {
                    *m = k.shorten(d.centre, *m, d.radius_m);
                }
            }
        }
        set_positions(next, &moved);
    }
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
