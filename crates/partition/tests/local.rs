//! The local quality partition (exact convex overlaps, lenses, inclusion–exclusion for the covered
//! measure) against the construction it replaced: every cell by one boolean difference of `C_i ∩ Ω`
//! and the union of every other footprint of a class at least as good, the neutral zone as `Ω`
//! minus the boolean union of all footprints. A blocker the overlap test wrongly dropped, a lens or
//! an inclusion–exclusion term computed wrong, would show here as a cell or a neutral measure that
//! differs by far more than the boolean operations' snapping.

use gvcover_geometry::boolean::{difference, intersection, multi_area, union_all};
use gvcover_geometry::{Density, LineString, MultiPolygon, Polygon, Region, Tolerance};
use gvcover_partition::quality_partition;
use gvcover_sensing::{PtzPose, Uncertainty, guaranteed_footprint, quality};
use proptest::prelude::*;

use crate::common::{c, paper_camera, random_region, square};

/// Dense swarms over `[0, 10]²` whose qualities come from a few discrete poses, so that footprints
/// overlap in twos and threes and equal qualities (ties) are common.
fn dense_swarm() -> impl Strategy<Value = Vec<(PtzPose, Uncertainty)>> {
    proptest::collection::vec(
        (
            0.0..10.0f64,
            0.0..10.0f64,
            0usize..3,
            -3.2..3.2f64,
            0usize..3,
            0usize..3,
            0.0..0.08f64,
            0.0..0.05f64,
        ),
        2..60,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x, y, z, pan, tilt, fov, rq, rz)| {
                (
                    PtzPose {
                        q: c(x, y),
                        z_m: [0.8, 1.2, 1.6][z],
                        pan_rad: pan,
                        tilt_rad: [-0.3, 0.0, 0.25][tilt],
                        half_fov_rad: [0.3, 0.4, 0.5][fov],
                    },
                    Uncertainty {
                        horizontal_m: rq,
                        vertical_m: rz,
                    },
                )
            })
            .collect()
    })
}

fn footprints(agents: &[(PtzPose, Uncertainty)], tol: &Tolerance) -> (Vec<Polygon<f64>>, Vec<f64>) {
    let cam = paper_camera();
    agents
        .iter()
        .map(|(pose, u)| {
            let g = guaranteed_footprint(&cam, pose, u, tol).unwrap();
            let polygon = if g.polygon.is_empty() {
                Polygon::new(LineString::new(vec![]), vec![])
            } else {
                g.polygon.to_polygon()
            };
            (polygon, quality(&cam.limits, pose, u).unwrap())
        })
        .unzip()
}

fn check(region: &Region, agents: &[(PtzPose, Uncertainty)]) -> Result<(), TestCaseError> {
    let tol = Tolerance::for_extent(region.extent());
    let (polys, qualities) = footprints(agents, &tol);
    let p = quality_partition(region, &Density::Uniform, &polys, &qualities, &tol).unwrap();
    let omega = region.multi_polygon();
    let slack = 1e-8 * region.area();
    let mut in_cells = 0.0;
    for i in 0..polys.len() {
        let own = intersection(omega, &MultiPolygon::new(vec![polys[i].clone()]));
        let blockers = (0..polys.len())
            .filter(|&j| j != i && p.class[j] <= p.class[i])
            .map(|j| &polys[j]);
        let reference = difference(&own, &union_all(blockers));
        let got = &p.cells[i];
        let apart =
            multi_area(&difference(got, &reference)) + multi_area(&difference(&reference, got));
        prop_assert!(
            apart <= slack,
            "W_{i}: {} against {} (symmetric difference {apart})",
            multi_area(got),
            multi_area(&reference)
        );
        in_cells += multi_area(got);
    }
    let covered = multi_area(&intersection(omega, &union_all(polys.iter())));
    let neutral = region.area() - covered;
    prop_assert!(
        (p.neutral_measure - neutral).abs() <= slack,
        "neutral {} against {neutral}",
        p.neutral_measure
    );
    // What the cells leave of the covered set is the tie regions.
    let ties: f64 = p.ties.iter().map(|t| t.measure).sum();
    prop_assert!(
        (ties - (covered - in_cells)).abs() <= slack,
        "ties {ties} against {}",
        covered - in_cells
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn local_partition_equals_the_boolean_construction(region in random_region(), agents in dense_swarm()) {
        check(&region, &agents)?;
    }
}

/// Five cameras stacked within 0.3 m of each other, of different qualities: every point of the
/// middle is covered four or five times, so the covered measure needs the inclusion–exclusion terms
/// of every order.
#[test]
fn stacked_cameras_equal_the_boolean_construction() {
    let agents: Vec<(PtzPose, Uncertainty)> = (0..5)
        .map(|k| {
            let t = f64::from(k);
            (
                PtzPose {
                    q: c(2.0 + 0.07 * t, 2.0 - 0.05 * t),
                    z_m: 0.9 + 0.1 * t,
                    pan_rad: 0.6 * t,
                    tilt_rad: 0.05 * t - 0.1,
                    half_fov_rad: 0.35 + 0.02 * t,
                },
                Uncertainty {
                    horizontal_m: 0.03,
                    vertical_m: 0.02,
                },
            )
        })
        .collect();
    check(&square(4.0), &agents).unwrap();
}

/// Three equal cameras in a row, overlapping pairwise, with a better one over the middle: one tie
/// group, part of it taken by the better camera.
#[test]
fn tie_group_under_a_better_camera_equals_the_boolean_construction() {
    let pose = |x: f64, z: f64| PtzPose {
        q: c(x, 2.0),
        z_m: z,
        pan_rad: 0.0,
        tilt_rad: 0.0,
        half_fov_rad: 0.4,
    };
    let u = Uncertainty {
        horizontal_m: 0.02,
        vertical_m: 0.02,
    };
    let agents = [
        (pose(1.0, 1.2), u),
        (pose(1.6, 1.2), u),
        (pose(2.2, 1.2), u),
        (pose(1.6, 0.8), u),
    ];
    let region = square(4.0);
    let tol = Tolerance::for_extent(region.extent());
    let (polys, qualities) = footprints(&agents, &tol);
    let p = quality_partition(&region, &Density::Uniform, &polys, &qualities, &tol).unwrap();
    assert_eq!(p.ties.len(), 1);
    assert_eq!(p.ties[0].agents, vec![0, 1, 2]);
    check(&region, &agents).unwrap();
}
