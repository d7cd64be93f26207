//! keep_in_region: uncertainty disks stay in Ω and out of its holes at every step, for starts on
//! both sides of a hole whose cells' centroids lie inside it.

use gvcover_control::{Gains, KeepIn, Stepper, StepperConfig, Swarm, law_by_name};
use gvcover_geometry::{Density, Region, Tolerance};
use gvcover_partition::DiskPartitionKind;
use gvcover_sensing::DiskAgent;

use crate::common::c;

/// A 10 m square with the hole [4, 6] × [2, 8].
fn holed() -> Region {
    Region::new(
        vec![c(0.0, 0.0), c(10.0, 0.0), c(10.0, 10.0), c(0.0, 10.0)],
        vec![vec![c(4.0, 2.0), c(4.0, 8.0), c(6.0, 8.0), c(6.0, 2.0)]],
    )
    .unwrap()
}

const R: f64 = 0.2;

/// Agents below and above the hole: the centroids of their cells, (5, 2.36) and (5, 7.64), lie
/// inside the hole, so the centroidal law drives both into it.
fn stepper(keep_in: bool) -> Stepper {
    let region = holed();
    let tol = Tolerance::for_extent(region.extent());
    let agents = vec![
        DiskAgent {
            q: c(5.0, 0.5),
            radius_m: 1.0,
            uncertainty_m: R,
        },
        DiskAgent {
            q: c(5.2, 9.5),
            radius_m: 1.0,
            uncertainty_m: R,
        },
    ];
    let s = Stepper::new(
        region,
        Density::Uniform,
        Swarm::Disk {
            partition: DiskPartitionKind::Gv,
            agents,
        },
        law_by_name("centroid").unwrap(),
        StepperConfig {
            dt_s: 0.2,
            gains: Gains {
                xy: 1.0,
                ..Gains::default()
            },
            monotone: false,
            max_halvings: 10,
        },
        tol,
    )
    .unwrap();
    if keep_in { s.with_keep_in_region() } else { s }
}

fn positions(s: &Stepper) -> Vec<gvcover_geometry::Coord<f64>> {
    match s.swarm() {
        Swarm::Disk { agents, .. } => agents.iter().map(|a| a.q).collect(),
        Swarm::Ptz { .. } => panic!(),
    }
}

/// Distance from `p` to the hole [4, 6] × [2, 8] (0 inside).
fn to_hole(p: gvcover_geometry::Coord<f64>) -> f64 {
    let dx = (4.0 - p.x).max(0.0).max(p.x - 6.0);
    let dy = (2.0 - p.y).max(0.0).max(p.y - 8.0);
    dx.hypot(dy)
}

#[test]
fn without_keep_in_the_agents_fly_into_the_hole() {
    let mut s = stepper(false);
    let mut entered = false;
    for _ in 0..60 {
        s.step().unwrap();
        entered |= positions(&s).iter().any(|p| to_hole(*p) < R);
    }
    assert!(entered, "the test case must drive agents into the hole");
}

#[test]
fn keep_in_region_keeps_every_disk_out_of_the_hole_and_in_the_region() {
    let mut s = stepper(true);
    assert!(s.keeps_in_region());
    let k = KeepIn::new(s.region(), s.tolerance());
    let slack = 1e-9;
    let mut previous = positions(&s);
    for step in 0..60 {
        s.step().unwrap();
        let now = positions(&s);
        for (i, (a, b)) in previous.iter().zip(&now).enumerate() {
            assert!(to_hole(*b) >= R - slack, "step {step}, agent {i}: {b:?}");
            assert!(
                b.x >= R - slack
                    && b.x <= 10.0 - R + slack
                    && b.y >= R - slack
                    && b.y <= 10.0 - R + slack
            );
            assert!(k.allows(*b, R));
            // The path of the step too: sample it.
            for t in 1..20 {
                let s = f64::from(t) / 20.0;
                let p = c(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y));
                assert!(
                    to_hole(p) >= R - slack,
                    "step {step}, agent {i}: path at {p:?}"
                );
            }
        }
        previous = now;
    }
    // They end pressed against the hole's ends, on their own sides.
    let end = positions(&s);
    assert!(end[0].y < 2.0 && end[0].y > 1.5, "{:?}", end[0]);
    assert!(end[1].y > 8.0 && end[1].y < 8.5, "{:?}", end[1]);
}

#[test]
fn a_step_across_a_hole_corner_is_cut_short() {
    let region = holed();
    let k = KeepIn::new(&region, &Tolerance::for_extent(region.extent()));
    // From left of the hole's lower-left corner to below it, straight across the corner.
    let old = c(3.0, 3.0);
    let new = c(5.0, 1.0);
    assert!(k.allows(old, R) && k.allows(new, R));
    let end = k.constrain(old, new, R);
    assert!(
        end != new,
        "the diagonal passes within {R} of the corner (4, 2)"
    );
    // The path to the returned point keeps the clearance.
    for t in 0..=20 {
        let s = f64::from(t) / 20.0;
        let p = c(old.x + s * (end.x - old.x), old.y + s * (end.y - old.y));
        assert!(to_hole(p) >= R - 1e-9, "{p:?}");
    }
    // A point in the hole is projected out of it, to the nearest side.
    let out = k.constrain(c(1.0, 5.0), c(4.5, 5.0), R);
    assert!(
        (out.x - (4.0 - R)).abs() < 1e-6 && (out.y - 5.0).abs() < 1e-12,
        "{out:?}"
    );
    // A point outside Ω is brought back in.
    let back = k.constrain(c(9.0, 9.0), c(11.0, 9.0), R);
    assert!((back.x - (10.0 - R)).abs() < 1e-6, "{back:?}");
}

#[test]
fn step_with_keeps_the_caller_out_of_the_hole_and_in_the_region() {
    // The caller flies agent 0 north into the hole at 5 m/s and agent 1 north out of the square.
    let v = gvcover_control::Velocities::Disk(vec![c(0.0, 5.0), c(0.0, 5.0)]);
    for keep_in in [false, true] {
        let mut s = stepper(keep_in);
        for _ in 0..5 {
            s.step_with(&v).unwrap();
        }
        let q = positions(&s);
        if keep_in {
            assert!(to_hole(q[0]) >= R - 1e-9, "{:?}", q[0]);
            assert!(q[1].y <= 10.0 - R + 1e-9, "{:?}", q[1]);
            // Stopped at the hole's side, not before it.
            assert!((q[0].y - (2.0 - R)).abs() < 1e-6, "{:?}", q[0]);
        } else {
            assert!(to_hole(q[0]) < R && q[1].y > 10.0, "{q:?}");
        }
    }
}
