//! Export-time checks of a [`Mission`]: stations apart, legs that keep the UAVs apart, legs that
//! keep out of no-fly zones. The queries are `gvcover-collide`'s (parry2d and parry3d).
//!
//! - **Stations.** Every pair's planned end positions are at least `r^q_i + r^q_j + margin` apart
//!   horizontally (the coverage model needs disjoint uncertainty disks whatever the altitudes).
//! - **Legs between UAVs.** All UAVs take off together, climb vertically at `climb_m_s` from the
//!   ground to their first station's altitude and fly their legs in straight lines at
//!   `speed_m_s` (the altitude changing linearly along a leg), holding at the last station.
//!   Between consecutive breakpoints of two UAVs' paths both move linearly, so their uncertainty
//!   cylinders (the disk of radius `r^q`, widened by the margin for the first of the two, over
//!   `[z − r^z, z + r^z]`) are cast against each other with parry3d's time of impact
//!   (`gvcover_collide::first_contact`); they must never touch. Two UAVs may pass over each
//!   other when their altitude intervals stay apart.
//! - **Legs and no-fly zones.** No leg (nor the vertical take-off) brings a UAV's uncertainty disk
//!   within the zone: the distance from the leg's segment to every hole and no-fly polygon
//!   (parry2d, `gvcover_collide::segment_ring_distance`) is at least `r^q`, and the segment does
//!   not start or end inside one. No-fly zones are prisms of unbounded height.
//!
//! The first failure is returned, pairs in index order, so the message names one pair or leg.
//! `tests/checks.rs` checks the casts against the closed form (the horizontal and vertical
//! windows of two points in uniform motion).

use gvcover_collide::{Cylinder, Disk, disk_gap, first_contact, segment_ring_distance};
use gvcover_geometry::Coord;

use crate::mission::Mission;

/// Why a mission cannot be exported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// Two UAVs' stations are too close. Remedy: run longer, raise the uncertainty, or lower
    /// `--min-separation-m`.
    #[error(
        "UAVs {a} and {b} end {distance_m:.3} m apart horizontally; they need at least {needed_m:.3} m (r^q {ra} + {rb} and the margin {margin_m} m)"
    )]
    Stations {
        /// First agent.
        a: usize,
        /// Second agent.
        b: usize,
        /// Their horizontal distance, metres.
        distance_m: f64,
        /// The separation they need, metres.
        needed_m: f64,
        /// `r^q` of `a`.
        ra: f64,
        /// `r^q` of `b`.
        rb: f64,
        /// The margin, metres.
        margin_m: f64,
    },
    /// Two UAVs' uncertainty cylinders touch while they fly their legs.
    #[error(
        "UAVs {a} and {b} come {distance_m:.3} m apart horizontally and {vertical_m:.3} m vertically at t = {t_s:.1} s while flying their legs (speed {speed_m_s} m/s); they need at least {needed_m:.3} m horizontally or {needed_vertical_m:.3} m vertically"
    )]
    Legs {
        /// First agent.
        a: usize,
        /// Second agent.
        b: usize,
        /// The time of closest approach, seconds after take-off.
        t_s: f64,
        /// The distance then, metres.
        distance_m: f64,
        /// The separation they need, metres.
        needed_m: f64,
        /// Their vertical distance then, metres.
        vertical_m: f64,
        /// The vertical separation that would do instead (`r^z_a + r^z_b`), metres.
        needed_vertical_m: f64,
        /// The cruise speed, m/s.
        speed_m_s: f64,
    },
    /// A leg of a UAV enters (or its uncertainty disk reaches) a no-fly zone.
    #[error(
        "UAV {agent}: leg {leg} ({what}) comes {distance_m:.3} m from no-fly zone {zone} (hole {zone} of the region); its uncertainty radius is {radius_m} m"
    )]
    NoFly {
        /// The agent.
        agent: usize,
        /// The leg, from 0 (the take-off).
        leg: usize,
        /// What the leg is.
        what: String,
        /// The zone's index among the region's holes.
        zone: usize,
        /// The distance from the leg to the zone, metres (0 inside).
        distance_m: f64,
        /// The UAV's horizontal uncertainty radius, metres.
        radius_m: f64,
    },
}

/// Timed path: `(t, position, altitude)` breakpoints, linear in between, constant after.
fn timed_path(m: &Mission, k: usize) -> Vec<(f64, Coord<f64>, f64)> {
    let a = &m.agents[k];
    let mut t = 0.0;
    let mut out = vec![(0.0, a.launch, 0.0)];
    let z0 = a.stations.first().map_or(0.0, |s| s.z_m);
    t += z0 / m.climb_m_s;
    out.push((t, a.launch, z0));
    let mut at = a.launch;
    for s in &a.stations {
        let d = (s.q.x - at.x).hypot(s.q.y - at.y);
        t += d / m.speed_m_s;
        out.push((t, s.q, s.z_m));
        at = s.q;
    }
    out
}

/// `[x, y, z]` on a timed path at time `t`.
fn position_at(path: &[(f64, Coord<f64>, f64)], t: f64) -> [f64; 3] {
    for w in path.windows(2) {
        let ((t0, p0, z0), (t1, p1, z1)) = (w[0], w[1]);
        if t <= t1 {
            if t1 <= t0 {
                return [p1.x, p1.y, z1];
            }
            let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
            return [
                p0.x + s * (p1.x - p0.x),
                p0.y + s * (p1.y - p0.y),
                z0 + s * (z1 - z0),
            ];
        }
    }
    path.last().map_or([0.0; 3], |p| [p.1.x, p.1.y, p.2])
}

/// Runs every check of the module docs with the separation margin `margin_m`.
pub fn check(m: &Mission, margin_m: f64) -> Result<(), CheckError> {
    let n = m.agents.len();
    // Stations.
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (&m.agents[i], &m.agents[j]);
            let (Some(p), Some(q)) = (a.stations.last(), b.stations.last()) else {
                continue;
            };
            let needed = a.horizontal_m + b.horizontal_m + margin_m;
            let gap = disk_gap(
                &Disk {
                    centre: p.q,
                    radius_m: a.horizontal_m + margin_m,
                },
                &Disk {
                    centre: q.q,
                    radius_m: b.horizontal_m,
                },
            );
            let d = gap + needed;
            if gap < 0.0 {
                return Err(CheckError::Stations {
                    a: a.agent,
                    b: b.agent,
                    distance_m: d,
                    needed_m: needed,
                    ra: a.horizontal_m,
                    rb: b.horizontal_m,
                    margin_m,
                });
            }
        }
    }
    // No-fly zones.
    for a in &m.agents {
        let mut at = a.launch;
        let legs = std::iter::once((a.launch, "take-off".to_string())).chain(
            a.stations
                .iter()
                .enumerate()
                .map(|(k, s)| (s.q, format!("to station {k}"))),
        );
        for (leg, (to, what)) in legs.enumerate() {
            for (zone, ring) in m.holes.iter().enumerate() {
                let d = segment_ring_distance(at, to, ring);
                if d < a.horizontal_m || (d == 0.0 && a.horizontal_m == 0.0) {
                    return Err(CheckError::NoFly {
                        agent: a.agent,
                        leg,
                        what,
                        zone,
                        distance_m: d,
                        radius_m: a.horizontal_m,
                    });
                }
            }
            at = to;
        }
    }
    // Legs between UAVs: the uncertainty cylinders in uniform motion between breakpoints.
    let paths: Vec<Vec<(f64, Coord<f64>, f64)>> = (0..n).map(|k| timed_path(m, k)).collect();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (&m.agents[i], &m.agents[j]);
            let needed = a.horizontal_m + b.horizontal_m + margin_m;
            let mut times: Vec<f64> = paths[i].iter().chain(&paths[j]).map(|p| p.0).collect();
            times.sort_by(f64::total_cmp);
            times.dedup();
            let cylinder = |p: [f64; 3], r: f64, h: f64| Cylinder {
                centre: p,
                radius_m: r,
                half_height_m: h,
            };
            for w in times.windows(2) {
                let (t0, t1) = (w[0], w[1]);
                let dt = t1 - t0;
                let velocity = |path: &[(f64, Coord<f64>, f64)]| {
                    let (p, q) = (position_at(path, t0), position_at(path, t1));
                    [(q[0] - p[0]) / dt, (q[1] - p[1]) / dt, (q[2] - p[2]) / dt]
                };
                let (va, vb) = (velocity(&paths[i]), velocity(&paths[j]));
                let ca = cylinder(
                    position_at(&paths[i], t0),
                    a.horizontal_m + margin_m,
                    a.vertical_m,
                );
                let cb = cylinder(position_at(&paths[j], t0), b.horizontal_m, b.vertical_m);
                if let Some(tau) = first_contact(&ca, va, &cb, vb, dt) {
                    let t = t0 + tau;
                    let (p, q) = (position_at(&paths[i], t), position_at(&paths[j], t));
                    return Err(CheckError::Legs {
                        a: a.agent,
                        b: b.agent,
                        t_s: t,
                        distance_m: (p[0] - q[0]).hypot(p[1] - q[1]),
                        needed_m: needed,
                        vertical_m: (p[2] - q[2]).abs(),
                        needed_vertical_m: a.vertical_m + b.vertical_m,
                        speed_m_s: m.speed_m_s,
                    });
                }
            }
        }
    }
    Ok(())
}
