//! The reports' footprints: the compact form flattens to the rings the reports used to carry
//! (built here as the evaluation built them before), and keeps the exact shapes.

use gvcover_geometry::{CurveId, CurvedPolygon, Density, Ellipse, Tolerance, flattened_ring};
use gvcover_partition::{
    DiskPartitionKind, Footprint, PtzAgent, SENSING_CURVE, evaluate_disk, evaluate_ptz,
};
use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzPose, Uncertainty, footprint, guaranteed_footprint,
};
use proptest::prelude::*;

use crate::common::{c, paper_camera, square};

/// The sensing ring a disk agent's report carried: the flattened circle, empty for `r^s = 0`.
fn old_disk_ring(a: &DiskAgent, tol: &Tolerance) -> Vec<gvcover_geometry::Coord<f64>> {
    if a.radius_m > 0.0 {
        flattened_ring(&Ellipse::circle(a.q, a.radius_m), tol)
    } else {
        Vec::new()
    }
}

/// The guaranteed ring a disk agent's report carried.
fn old_guaranteed_disk_ring(a: &DiskAgent, tol: &Tolerance) -> Vec<gvcover_geometry::Coord<f64>> {
    match a.guaranteed_disk() {
        Some(disk) => CurvedPolygon::from_region(&disk, SENSING_CURVE, tol).points,
        None => Vec::new(),
    }
}

fn disk_swarm() -> impl Strategy<Value = Vec<DiskAgent>> {
    proptest::collection::vec(
        (
            0.0..10.0f64,
            0.0..10.0f64,
            prop_oneof![Just(0.0), 0.01..3.0f64],
            prop_oneof![Just(0.0), 0.0..1.0f64],
        ),
        1..8,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x, y, rs, ru)| DiskAgent {
                q: c(x, y),
                radius_m: rs,
                uncertainty_m: ru,
            })
            .collect()
    })
}

fn ptz_swarm() -> impl Strategy<Value = Vec<PtzAgent>> {
    let l = paper_camera().limits;
    proptest::collection::vec(
        (
            0.0..10.0f64,
            0.0..10.0f64,
            l.z_min_m + 0.05..l.z_max_m - 0.05,
            -3.2..3.2f64,
            -l.tilt_max_rad..l.tilt_max_rad,
            l.half_fov_min_rad..l.half_fov_max_rad,
            // Up to erosions that leave nothing, and z − r^z ≤ 0.
            prop_oneof![Just(0.0), 0.0..1.5f64],
            prop_oneof![Just(0.0), 0.0..2.5f64],
        ),
        1..6,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x, y, z, pan, tilt, fov, rq, rz)| PtzAgent {
                pose: PtzPose {
                    q: c(x, y),
                    z_m: z,
                    pan_rad: pan,
                    tilt_rad: tilt,
                    half_fov_rad: fov,
                },
                uncertainty: Uncertainty {
                    horizontal_m: rq,
                    vertical_m: rz,
                },
            })
            .collect()
    })
}

#[test]
fn disk_report_keeps_the_disks_exactly() {
    let region = square(4.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents = [
        DiskAgent {
            q: c(1.0, 1.5),
            radius_m: 0.7,
            uncertainty_m: 0.2,
        },
        DiskAgent {
            q: c(3.0, 2.5),
            radius_m: 0.3,
            uncertainty_m: 0.3, // r^u = r^s: empty guaranteed disk
        },
        DiskAgent {
            q: c(2.0, 3.0),
            radius_m: 0.0,
            uncertainty_m: 0.0,
        },
    ];
    let e = evaluate_disk(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    assert_eq!(e.tolerance, tol);
    let r = &e.agents;
    assert_eq!(
        r[0].footprint,
        Footprint::Disk {
            center: c(1.0, 1.5),
            radius_m: 0.7
        }
    );
    assert_eq!(
        r[0].guaranteed_footprint,
        Footprint::Disk {
            center: c(1.0, 1.5),
            radius_m: 0.7 - 0.2
        }
    );
    assert_eq!(r[1].guaranteed_footprint, Footprint::Empty);
    assert!(r[1].guaranteed_footprint.is_empty());
    assert!(!r[1].footprint.is_empty());
    assert_eq!(r[2].footprint, Footprint::Empty);
    // Exact, not a polygon: a finer tolerance gives a finer ring of the same circle.
    let fine = tol.refined(0.01);
    let ring = r[0].footprint.ring(&fine);
    assert!(ring.len() > 10 * r[0].footprint.ring(&tol).len() / 2);
    for p in &ring {
        assert!(((p.x - 1.0).hypot(p.y - 1.5) - 0.7).abs() < 1e-12);
    }
}

#[test]
fn ptz_report_keeps_the_nominal_ellipse_and_the_partitioned_ring() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let camera = paper_camera();
    let agent = PtzAgent {
        pose: PtzPose {
            q: c(2.0, 3.0),
            z_m: 1.2,
            pan_rad: 0.4,
            tilt_rad: 0.2,
            half_fov_rad: 0.45,
        },
        uncertainty: Uncertainty {
            horizontal_m: 0.05,
            vertical_m: 0.1,
        },
    };
    let e = evaluate_ptz(&region, &Density::Uniform, &camera, &[agent], &tol).unwrap();
    let fp = footprint(&agent.pose, camera.footprint).unwrap();
    assert_eq!(e.agents[0].footprint, Footprint::Ellipse(fp));
    let g = guaranteed_footprint(&camera, &agent.pose, &agent.uncertainty, &tol).unwrap();
    assert_eq!(
        e.agents[0].guaranteed_footprint,
        Footprint::Ring(g.polygon.points)
    );
    // The whole guaranteed footprint is the agent's cell (alone, inside Ω): the ring is the one
    // the partition measured.
    let area = gvcover_geometry::signed_area(&e.agents[0].guaranteed_footprint.ring(&tol));
    assert!((e.agents[0].cell_measure - area).abs() < 1e-7 * area);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Every ring of a disk evaluation is, bit for bit, the ring the report used to store, and
    /// emptiness agrees with it.
    #[test]
    fn disk_rings_are_the_old_report_rings(agents in disk_swarm(), voronoi in any::<bool>()) {
        let region = square(10.0);
        let tol = Tolerance::for_extent(region.extent());
        let kind = if voronoi { DiskPartitionKind::Voronoi } else { DiskPartitionKind::Gv };
        let e = evaluate_disk(&region, &Density::Uniform, &agents, kind, &tol).unwrap();
        for (a, r) in agents.iter().zip(&e.agents) {
            let old = old_disk_ring(a, &tol);
            prop_assert_eq!(r.footprint.ring(&e.tolerance), old.clone());
            prop_assert_eq!(r.footprint.is_empty(), old.len() < 3);
            let old = old_guaranteed_disk_ring(a, &tol);
            prop_assert_eq!(r.guaranteed_footprint.ring(&e.tolerance), old.clone());
            prop_assert_eq!(r.guaranteed_footprint.is_empty(), old.len() < 3);
        }
    }

    /// Every ring of a PTZ evaluation is, bit for bit, the ring the report used to store (the
    /// flattened footprint ellipse, the guaranteed footprint's polygon), for both footprint
    /// models and both erosions, empty guaranteed footprints included.
    #[test]
    fn ptz_rings_are_the_old_report_rings(
        agents in ptz_swarm(),
        exact_footprint in any::<bool>(),
        exact_erosion in any::<bool>(),
    ) {
        let region = square(10.0);
        let tol = Tolerance::for_extent(region.extent());
        let mut camera = paper_camera();
        if exact_footprint {
            camera.footprint = FootprintModel::Exact;
        }
        if exact_erosion {
            camera.erosion = ErosionMode::Exact;
        }
        let e = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol).unwrap();
        for (a, r) in agents.iter().zip(&e.agents) {
            let fp = footprint(&a.pose, camera.footprint).unwrap();
            let old = CurvedPolygon::from_region(&fp, CurveId(0), &tol).points;
            prop_assert_eq!(r.footprint.ring(&e.tolerance), old.clone());
            prop_assert_eq!(r.footprint.is_empty(), old.len() < 3);
            let g = guaranteed_footprint(&camera, &a.pose, &a.uncertainty, &tol).unwrap();
            prop_assert_eq!(r.guaranteed_footprint.ring(&e.tolerance), g.polygon.points.clone());
            prop_assert_eq!(r.guaranteed_footprint.is_empty(), g.is_empty());
        }
    }
}
