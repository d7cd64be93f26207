//! Export-time checks of a [`Mission`]: stations apart, legs that keep the UAVs apart, legs that
//! keep out of no-fly zones.
//!
//! - **Stations.** Every pair's planned end positions are at least `r^q_i + r^q_j + margin` apart
//!   horizontally.
//! - **Legs between UAVs.** All UAVs take off together, climb vertically at `climb_m_s` to their
//!   first station's altitude and fly their legs in straight lines at `speed_m_s`, holding at the
//!   last station. Between consecutive breakpoints of two UAVs' paths both move linearly, so their
//!   horizontal distance has a closed-form minimum (the time of closest approach of two points in
//!   uniform motion, clamped to the interval); it must stay at least `r^q_i + r^q_j + margin`.
//!   The check is on horizontal distance alone: the uncertainty cylinders are taken as unbounded
//!   in height, which is conservative (two UAVs stacked vertically are refused too).
//! - **Legs and no-fly zones.** No leg (nor the vertical take-off) brings a UAV's uncertainty disk
//!   within the zone: the distance from the leg's segment to every hole and no-fly polygon is at
//!   least `r^q`, and the segment does not start or end inside one. No-fly zones are prisms of
//!   unbounded height.
//!
//! The first failure is returned, pairs in index order, so the message names one pair or leg.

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
    /// Two UAVs come too close while flying their legs.
    #[error(
        "UAVs {a} and {b} come {distance_m:.3} m apart at t = {t_s:.1} s while flying their legs (speed {speed_m_s} m/s); they need at least {needed_m:.3} m"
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

/// Timed horizontal path: `(t, position)` breakpoints, linear in between, constant after.
fn timed_path(m: &Mission, k: usize) -> Vec<(f64, Coord<f64>)> {
    let a = &m.agents[k];
    let mut t = 0.0;
    let mut out = vec![(0.0, a.launch)];
    let z0 = a.stations.first().map_or(0.0, |s| s.z_m);
    t += z0 / m.climb_m_s;
    out.push((t, a.launch));
    let mut at = a.launch;
    for s in &a.stations {
        let d = (s.q.x - at.x).hypot(s.q.y - at.y);
        t += d / m.speed_m_s;
        out.push((t, s.q));
        at = s.q;
    }
    out
}

fn position_at(path: &[(f64, Coord<f64>)], t: f64) -> Coord<f64> {
    for w in path.windows(2) {
        let ((t0, p0), (t1, p1)) = (w[0], w[1]);
        if t <= t1 {
            if t1 <= t0 {
                return p1;
            }
            let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
            return Coord {
                x: p0.x + s * (p1.x - p0.x),
                y: p0.y + s * (p1.y - p0.y),
            };
        }
    }
    path.last().map_or(Coord { x: 0.0, y: 0.0 }, |p| p.1)
}

/// The smallest `|d0 + s (d1 − d0)|` over `s ∈ [0, 1]`, and its `s`.
fn closest(d0: Coord<f64>, d1: Coord<f64>) -> (f64, f64) {
    let v = Coord {
        x: d1.x - d0.x,
        y: d1.y - d0.y,
    };
    let vv = v.x * v.x + v.y * v.y;
    let s = if vv > 0.0 {
        (-(d0.x * v.x + d0.y * v.y) / vv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((d0.x + s * v.x).hypot(d0.y + s * v.y), s)
}

/// Distance from point `p` to segment `ab`.
fn point_segment(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> f64 {
    closest(
        Coord {
            x: a.x - p.x,
            y: a.y - p.y,
        },
        Coord {
            x: b.x - p.x,
            y: b.y - p.y,
        },
    )
    .0
}

/// Whether segments `ab` and `cd` cross or touch.
fn segments_cross(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>, d: Coord<f64>) -> bool {
    gvcover_geometry::segments_intersect(a, b, c, d)
}

/// Distance between segments `ab` and `cd` (0 if they cross).
fn segment_segment(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>, d: Coord<f64>) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    point_segment(a, c, d)
        .min(point_segment(b, c, d))
        .min(point_segment(c, a, b))
        .min(point_segment(d, a, b))
}

/// Whether `p` lies inside the ring (even-odd rule).
fn inside(ring: &[Coord<f64>], p: Coord<f64>) -> bool {
    let mut c = false;
    let n = ring.len();
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
}

/// Distance from segment `ab` to the zone bounded by `ring` (0 when it enters it).
fn segment_zone(a: Coord<f64>, b: Coord<f64>, ring: &[Coord<f64>]) -> f64 {
    if inside(ring, a) || inside(ring, b) {
        return 0.0;
    }
    let n = ring.len();
    (0..n)
        .map(|k| segment_segment(a, b, ring[k], ring[(k + 1) % n]))
        .fold(f64::INFINITY, f64::min)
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
            let d = (p.q.x - q.q.x).hypot(p.q.y - q.q.y);
            let needed = a.horizontal_m + b.horizontal_m + margin_m;
            if d < needed {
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
                let d = segment_zone(at, to, ring);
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
    // Legs between UAVs.
    let paths: Vec<Vec<(f64, Coord<f64>)>> = (0..n).map(|k| timed_path(m, k)).collect();
    for i in 0..n {
        for j in i + 1..n {
            let needed = m.agents[i].horizontal_m + m.agents[j].horizontal_m + margin_m;
            let mut times: Vec<f64> = paths[i].iter().chain(&paths[j]).map(|p| p.0).collect();
            times.sort_by(f64::total_cmp);
            times.dedup();
            for w in times.windows(2) {
                let (t0, t1) = (w[0], w[1]);
                let rel = |t: f64| {
                    let (p, q) = (position_at(&paths[i], t), position_at(&paths[j], t));
                    Coord {
                        x: p.x - q.x,
                        y: p.y - q.y,
                    }
                };
                let (d, s) = closest(rel(t0), rel(t1));
                if d < needed {
                    return Err(CheckError::Legs {
                        a: m.agents[i].agent,
                        b: m.agents[j].agent,
                        t_s: t0 + s * (t1 - t0),
                        distance_m: d,
                        needed_m: needed,
                        speed_m_s: m.speed_m_s,
                    });
                }
            }
        }
    }
    Ok(())
}
