//! The leg checks (parry3d's time of impact, through gvcover-collide) against the closed form:
//! two points in uniform motion are closer than `R` horizontally on one interval of time and
//! within `Z` vertically on another; the cylinders touch where the two overlap.

use gvcover_geometry::Coord;
use gvcover_mission::{AgentMission, CheckError, LocalFrame, Mission, Station, check};
use proptest::prelude::*;

fn station(x: f64, y: f64, z: f64) -> Station {
    Station {
        q: Coord { x, y },
        z_m: z,
        pan_rad: 0.0,
        tilt_rad: 0.0,
        half_fov_rad: 0.3,
        focal_mm: None,
    }
}

fn agent(k: usize, launch: [f64; 2], stations: Vec<Station>, r: f64, rz: f64) -> AgentMission {
    AgentMission {
        agent: k,
        launch: Coord {
            x: launch[0],
            y: launch[1],
        },
        stations,
        horizontal_m: r,
        vertical_m: rz,
    }
}

fn mission(agents: Vec<AgentMission>) -> Mission {
    Mission {
        frame: LocalFrame::new(8.0, 47.0).unwrap(),
        outer: vec![],
        holes: vec![],
        agents,
        hold_s: 10.0,
        speed_m_s: 2.0,
        climb_m_s: 1.0,
    }
}

/// `[t, x, y, z]` breakpoints of an agent's flight, as the module docs define it.
fn breakpoints(m: &Mission, a: &AgentMission) -> Vec<[f64; 4]> {
    let z0 = a.stations[0].z_m;
    let mut out = vec![
        [0.0, a.launch.x, a.launch.y, 0.0],
        [z0 / m.climb_m_s, a.launch.x, a.launch.y, z0],
    ];
    for s in &a.stations {
        let last = out[out.len() - 1];
        let d = (s.q.x - last[1]).hypot(s.q.y - last[2]);
        out.push([last[0] + d / m.speed_m_s, s.q.x, s.q.y, s.z_m]);
    }
    out
}

fn at(p: &[[f64; 4]], t: f64) -> [f64; 3] {
    for w in p.windows(2) {
        if t <= w[1][0] {
            let s = if w[1][0] > w[0][0] {
                ((t - w[0][0]) / (w[1][0] - w[0][0])).clamp(0.0, 1.0)
            } else {
                1.0
            };
            return [0, 1, 2].map(|k| w[0][k + 1] + s * (w[1][k + 1] - w[0][k + 1]));
        }
    }
    let l = p[p.len() - 1];
    [l[1], l[2], l[3]]
}

/// The closed form: the first time the two agents' cylinders touch (horizontal distance below
/// `R` and vertical below `Z` at once), interval by interval.
fn first_touch(m: &Mission, margin: f64) -> Option<f64> {
    let (a, b) = (&m.agents[0], &m.agents[1]);
    let (pa, pb) = (breakpoints(m, a), breakpoints(m, b));
    let (r, z) = (
        a.horizontal_m + b.horizontal_m + margin,
        a.vertical_m + b.vertical_m,
    );
    let mut times: Vec<f64> = pa.iter().chain(&pb).map(|p| p[0]).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    for w in times.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let rel = |t: f64| {
            let (p, q) = (at(&pa, t), at(&pb, t));
            [q[0] - p[0], q[1] - p[1], q[2] - p[2]]
        };
        let (d0, d1) = (rel(t0), rel(t1));
        let v = [0, 1, 2].map(|k| (d1[k] - d0[k]) / (t1 - t0));
        // Horizontal window: |d0 + τ v| ≤ r.
        let qa = v[0] * v[0] + v[1] * v[1];
        let qb = 2.0 * (d0[0] * v[0] + d0[1] * v[1]);
        let qc = d0[0] * d0[0] + d0[1] * d0[1] - r * r;
        let h = if qa == 0.0 {
            (qc <= 0.0).then_some((0.0, t1 - t0))
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            (disc >= 0.0).then(|| {
                (
                    (-qb - disc.sqrt()) / (2.0 * qa),
                    (-qb + disc.sqrt()) / (2.0 * qa),
                )
            })
        };
        let zw = if v[2] == 0.0 {
            (d0[2].abs() <= z).then_some((f64::NEG_INFINITY, f64::INFINITY))
        } else {
            let (u0, u1) = ((-z - d0[2]) / v[2], (z - d0[2]) / v[2]);
            Some((u0.min(u1), u0.max(u1)))
        };
        if let (Some(h), Some(zw)) = (h, zw) {
            let lo = h.0.max(zw.0).max(0.0);
            let hi = h.1.min(zw.1).min(t1 - t0);
            if lo <= hi {
                return Some(t0 + lo);
            }
        }
    }
    None
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Two UAVs whose stations are far apart fly crossing legs at random altitudes: the check
    /// refuses the mission exactly when the closed form finds a touch, at the same time.
    #[test]
    fn leg_conflicts_match_the_closed_form(
        ya in -20.0f64..20.0, yb in -20.0f64..20.0,
        za in 5.0f64..15.0, zb in 5.0f64..15.0,
        r in 0.5f64..3.0, rz in 0.2f64..2.0, margin in 0.0f64..1.0,
    ) {
        // A flies west to east, B south to north; both end 60 m apart or more.
        let a = agent(0, [-40.0, ya], vec![station(-30.0, ya, za), station(30.0, ya, za)], r, rz);
        let b = agent(1, [yb, -40.0], vec![station(yb, -30.0, zb), station(yb, 30.0, zb)], r, rz);
        let m = mission(vec![a, b]);
        let want = first_touch(&m, margin);
        // Grazing cases (a touch that a 1 % change of the radii would create or remove) test
        // rounding at tangency, not the query.
        let grazing = |k: f64| {
            let mut m2 = m.clone();
            for g in &mut m2.agents { g.horizontal_m *= k; g.vertical_m *= k; }
            first_touch(&m2, margin * k).is_some()
        };
        prop_assume!(grazing(0.99) == want.is_some() && grazing(1.01) == want.is_some());
        match (check(&m, margin), want) {
            (Ok(()), None) => {}
            (Err(CheckError::Legs { t_s, .. }), Some(t)) => prop_assert!((t_s - t).abs() < 1e-4, "{t_s} vs {t}"),
            (got, want) => prop_assert!(false, "check {got:?}, closed form {want:?}"),
        }
    }
}

#[test]
fn uavs_crossing_at_altitudes_apart_pass_and_at_one_altitude_are_refused() {
    let a = |z| {
        agent(
            0,
            [-40.0, 0.0],
            vec![station(-30.0, 0.0, z), station(30.0, 0.0, z)],
            1.0,
            0.5,
        )
    };
    let b = agent(
        1,
        [0.0, -40.0],
        vec![station(0.0, -30.0, 10.0), station(0.0, 30.0, 10.0)],
        1.0,
        0.5,
    );
    // 2 m above: the altitude intervals [11.5, 12.5] and [9.5, 10.5] never meet.
    assert_eq!(check(&mission(vec![a(12.0), b.clone()]), 0.5), Ok(()));
    match check(&mission(vec![a(10.0), b]), 0.5) {
        Err(CheckError::Legs {
            a: 0,
            b: 1,
            needed_m,
            ..
        }) => assert!((needed_m - 2.5).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
}
