//! Noisy localisation: the planner sees estimated positions, the world moves the true ones
//! ([`docs/model.md` §12](https://github.com/gvcover/gvcover/blob/main/docs/model.md#12-noisy-localisation)).
//!
//! A [`Localisation`] turns the true swarm into the swarm the planner sees at a step: the same
//! agents with estimated positions. With [`Stepper::with_localisation`](crate::Stepper::with_localisation)
//! the stepper's state ([`Stepper::swarm`](crate::Stepper::swarm)) is the truth; the law's
//! direction, the monotone test and [`Stepper::evaluation`](crate::Stepper::evaluation) are
//! computed at the estimate ([`Stepper::estimate`](crate::Stepper::estimate)); the displacement
//! `dt · K ⊙ v(estimate)` is applied to the truth, with the motion limits, the state limits and
//! `keep_in_region` acting on the truth as in a run without noise.
//!
//! The method's guarantee needs every estimate within its agent's uncertainty set of the truth
//! (`‖q̂ − q‖ ≤ r^q`, `|ẑ − z| ≤ r^z`): an implementation must keep it ([`within_uncertainty`]
//! checks it). The random draws belong to the caller (the runner's seeded streams); this crate
//! reads no clock and no entropy.

use crate::Swarm;

/// The positions the planner sees (module docs).
pub trait Localisation: Send + Sync {
    /// The swarm the planner sees at step `step` (from 0) when the agents truly are `truth`: the
    /// same agents, in the same order, with their pan, tilt, zoom, radii and uncertainties, and
    /// estimated positions within their uncertainty sets of the true ones. A pure function of
    /// `(step, truth)`, so that runs are deterministic.
    fn estimate(&self, step: u64, truth: &Swarm) -> Swarm;
}

/// Whether every agent of `estimate` lies within its uncertainty set of the same agent of
/// `truth` (horizontally within `r^q`, vertically within `r^z`), up to `slack_m` for the rounding
/// of the offsets; `false` for swarms of different sizes or kinds.
///
/// ```
/// use gvcover_control::prelude::*;
/// use gvcover_control::localisation::within_uncertainty;
/// let truth = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.0, 1.0], 0.5, 0.1)]);
/// let near = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.06, 0.92], 0.5, 0.1)]);
/// let far = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.2, 1.0], 0.5, 0.1)]);
/// assert!(within_uncertainty(&truth, &near, 1e-12));
/// assert!(!within_uncertainty(&truth, &far, 1e-12));
/// ```
pub fn within_uncertainty(truth: &Swarm, estimate: &Swarm, slack_m: f64) -> bool {
    match (truth, estimate) {
        (Swarm::Ptz { agents: t, .. }, Swarm::Ptz { agents: e, .. }) => {
            t.len() == e.len()
                && t.iter().zip(e).all(|(t, e)| {
                    let u = t.uncertainty;
                    (e.pose.q.x - t.pose.q.x).hypot(e.pose.q.y - t.pose.q.y)
                        <= u.horizontal_m + slack_m
                        && (e.pose.z_m - t.pose.z_m).abs() <= u.vertical_m + slack_m
                })
        }
        (Swarm::Disk { agents: t, .. }, Swarm::Disk { agents: e, .. }) => {
            t.len() == e.len()
                && t.iter()
                    .zip(e)
                    .all(|(t, e)| (e.q.x - t.q.x).hypot(e.q.y - t.q.y) <= t.uncertainty_m + slack_m)
        }
        _ => false,
    }
}
