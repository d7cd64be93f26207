//! GV and Voronoi cells of disk sensors.

use gvcover_geometry::boolean::{difference, intersection, multi_area};
use gvcover_geometry::{Coord, Density, Gaussian, MultiPolygon, Region, Tolerance};
use gvcover_partition::awgv::cell_in_region;
use gvcover_partition::{
    DiskPartitionKind, Evaluation, Retain, evaluate_disk, evaluate_disk_retaining, gv_cells,
};
use gvcover_sensing::DiskAgent;
use proptest::prelude::*;

use crate::common::{c, random_region, square};

fn agent(x: f64, y: f64, rs: f64, ru: f64) -> DiskAgent {
    DiskAgent {
        q: c(x, y),
        radius_m: rs,
        uncertainty_m: ru,
    }
}

fn table1() -> Vec<DiskAgent> {
    [
        (0.3, 0.3, 0.45, 0.1),
        (0.4, 0.8, 0.37, 0.12),
        (0.7, 0.4, 0.49, 0.09),
        (0.8, 0.7, 0.35, 0.05),
        (0.6, 1.3, 0.34, 0.06),
        (1.1, 1.2, 0.7, 0.15),
    ]
    .iter()
    .map(|&(x, y, rs, ru)| agent(x, y, rs, ru))
    .collect()
}

/// `∫_{-L}^{L} (L − α sqrt(1 + y²/β²)) dy`: the area of the GV cell of the left agent of a pair on
/// the x axis at `∓c`, inside the square `[−L, L]²` (valid while the branch leaves through the top
/// and bottom edges).
fn gv_pair_area(alpha: f64, cc: f64, l: f64) -> f64 {
    let beta = (cc * cc - alpha * alpha).sqrt();
    let prim = |y: f64| y * (1.0 + y * y / (beta * beta)).sqrt() + beta * (y / beta).asinh();
    2.0 * l * l - alpha * prim(l)
}

#[test]
fn gv_cell_of_a_pair_matches_its_closed_form_in_any_frame() {
    let (alpha, cc, l) = (0.3, 1.0, 10.0);
    let exact = gv_pair_area(alpha, cc, l);
    for angle in [0.0f64, 0.4, 1.3, 2.9] {
        // Rotate and shift the whole configuration; the area is invariant.
        let (s, co) = angle.sin_cos();
        let t = c(3.0, -2.0);
        let rot = |p: Coord<f64>| c(t.x + co * p.x - s * p.y, t.y + s * p.x + co * p.y);
        let region = Region::new(
            vec![rot(c(-l, -l)), rot(c(l, -l)), rot(c(l, l)), rot(c(-l, l))],
            vec![],
        )
        .unwrap();
        let agents = [
            DiskAgent {
                q: rot(c(-cc, 0.0)),
                radius_m: 1.0,
                uncertainty_m: 0.1,
            },
            DiskAgent {
                q: rot(c(cc, 0.0)),
                radius_m: 1.0,
                uncertainty_m: 0.5,
            },
        ];
        let tol = Tolerance::for_extent(region.extent());
        let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
        let area = multi_area(&cells.cells[0]);
        assert!(
            (area - exact).abs() < 1e-4 * exact,
            "angle {angle}: {area} vs {exact}"
        );
        // The other cell is the mirror image.
        let other = multi_area(&cells.cells[1]);
        assert!(
            (other - exact).abs() < 1e-4 * exact,
            "angle {angle}: {other} vs {exact}"
        );
    }
}

#[test]
fn overlapping_uncertainty_gives_empty_cells() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    // 0.1 apart with radii 0.1: the disks overlap (the paper's second start of case 4).
    let agents = [
        agent(5.0, 4.0, 0.45, 0.1),
        agent(5.1, 4.0, 0.37, 0.1),
        agent(5.2, 4.0, 0.49, 0.1),
    ];
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
    assert!(cells.cells.iter().all(|c| c.0.is_empty()));
    let e = evaluate_disk(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    assert_eq!(e.h, 0.0);
    assert!((e.neutral_measure - 36.0).abs() < 1e-12);
    // Tangent disks (exactly r_i + r_j apart) also give empty cells.
    let tangent = [agent(1.0, 1.0, 0.5, 0.25), agent(1.5, 1.0, 0.5, 0.25)];
    let cells = gv_cells(&region, &tangent, DiskPartitionKind::Gv, &tol).unwrap();
    assert!(cells.cells.iter().all(|c| c.0.is_empty()));
}

#[test]
fn coincident_agents_without_uncertainty_keep_one_cell() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents = [
        agent(2.0, 2.0, 0.5, 0.0),
        agent(2.0, 2.0, 0.5, 0.0),
        agent(4.0, 4.0, 0.5, 0.0),
    ];
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
    assert!((multi_area(&cells.cells[0]) - 18.0).abs() < 1e-9);
    assert!(cells.cells[1].0.is_empty());
    assert!((multi_area(&cells.cells[2]) - 18.0).abs() < 1e-9);
}

#[test]
fn collinear_agents_get_strips() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents: Vec<DiskAgent> = (0..5)
        .map(|k| agent(0.5 + k as f64, 3.0, 0.3, 0.0))
        .collect();
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Voronoi, &tol).unwrap();
    let areas: Vec<f64> = cells.cells.iter().map(multi_area).collect();
    let expected = [6.0, 6.0, 6.0, 6.0, 12.0];
    for (a, e) in areas.iter().zip(expected) {
        assert!((a - e).abs() < 1e-9, "{areas:?}");
    }
}

#[test]
fn a_far_agent_with_a_large_radius_bounds_the_cell() {
    // `docs/model.md#3-guaranteed-voronoi-cells-eqs-16-18`: agents on a line at x = 0 (r 0.1),
    // 2 (r 0.1), 3 (r 1.5). The agent at 3 is not a Delaunay neighbour of the one at 0, yet it
    // gives the tighter bound x ≤ 0.7.
    let region = Region::new(
        vec![c(-5.0, -5.0), c(5.0, -5.0), c(5.0, 5.0), c(-5.0, 5.0)],
        vec![],
    )
    .unwrap();
    let tol = Tolerance::for_extent(region.extent());
    let agents = [
        agent(0.0, 0.0, 1.0, 0.1),
        agent(2.0, 0.0, 1.0, 0.1),
        agent(3.0, 0.0, 1.0, 1.5),
    ];
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
    let max_x = cells.convex[0]
        .points
        .iter()
        .map(|p| p.x)
        .fold(f64::MIN, f64::max);
    assert!((max_x - 0.7).abs() < 1e-9, "{max_x}");
}

#[test]
fn table1_cells_cover_less_than_voronoi_and_voronoi_tiles() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let gv = evaluate_disk(
        &region,
        &Density::Uniform,
        &table1(),
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    let vor = evaluate_disk(
        &region,
        &Density::Uniform,
        &table1(),
        DiskPartitionKind::Voronoi,
        &tol,
    )
    .unwrap();
    let tiled: f64 = vor.agents.iter().map(|a| a.cell_measure).sum();
    assert!((tiled - 36.0).abs() < 1e-9, "{tiled}");
    assert!(vor.neutral_measure < 1e-9);
    assert!(
        gv.neutral_measure > 1.0,
        "the GV cells leave a neutral zone"
    );
    for (g, v) in gv.agents.iter().zip(&vor.agents) {
        assert!(g.cell_measure < v.cell_measure);
    }
    // Agent 6 (r^s 0.7, r^u 0.15) has a guaranteed disk of radius 0.55 that its cell clips.
    assert!(
        gv.quality_ratio > 0.0 && gv.quality_ratio < 1.0,
        "{}",
        gv.quality_ratio
    );
}

#[test]
fn isolated_agent_has_quality_ratio_one() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents = [agent(1.5, 1.5, 0.5, 0.1), agent(4.5, 4.5, 0.5, 0.1)];
    let e = evaluate_disk(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    assert!((e.quality_ratio - 1.0).abs() < 1e-12, "{}", e.quality_ratio);
    let disk = std::f64::consts::PI * 0.4 * 0.4;
    assert!((e.h - 2.0 * disk).abs() < 1e-4 * disk);
}

/// Exact GV membership: `p ∈ Ω` and `‖p − q_i‖ + r_i ≤ ‖p − q_j‖ − r_j` for every `j ≠ i`;
/// also returns the margin `min_j (‖p − q_j‖ − r_j − ‖p − q_i‖ − r_i)`.
fn gv_margin(agents: &[DiskAgent], radii: &[f64], i: usize, p: Coord<f64>) -> f64 {
    let di = (p - agents[i].q).x.hypot((p - agents[i].q).y);
    (0..agents.len())
        .filter(|&j| j != i)
        .map(|j| (p - agents[j].q).x.hypot((p - agents[j].q).y) - radii[j] - di - radii[i])
        .fold(f64::INFINITY, f64::min)
}

fn contains(mp: &MultiPolygon<f64>, p: Coord<f64>) -> bool {
    gvcover_geometry::boolean::contains_point(mp, p)
}

fn swarm() -> impl Strategy<Value = (Region, Vec<DiskAgent>)> {
    (
        random_region(),
        proptest::collection::vec((0.0..10.0f64, 0.0..10.0f64, 0.0..0.3f64), 2..9),
    )
        .prop_map(|(region, pts)| {
            let agents = pts
                .into_iter()
                .map(|(x, y, r)| agent(x, y, 1.0, r))
                .collect();
            (region, agents)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn gv_cells_are_disjoint_inside_voronoi_and_inside_the_region((region, agents) in swarm()) {
        let tol = Tolerance::for_extent(region.extent());
        let gv = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
        let vor = gv_cells(&region, &agents, DiskPartitionKind::Voronoi, &tol).unwrap();
        // Boolean operations snap to an integer grid of about extent · 2^-27 (i_overlay), so
        // areas computed through them agree to about 1e-8 relative.
        let slack = 1e-7 * region.area();
        for i in 0..agents.len() {
            for j in i + 1..agents.len() {
                let overlap = multi_area(&intersection(&gv.cells[i], &gv.cells[j]));
                prop_assert!(overlap <= slack, "GV cells {i} and {j} overlap by {overlap}");
            }
            let outside_voronoi = multi_area(&difference(&gv.cells[i], &vor.cells[i]));
            prop_assert!(outside_voronoi <= slack, "V_{i}^g ⊄ V_{i} by {outside_voronoi}");
            let outside_region = multi_area(&difference(&gv.cells[i], region.multi_polygon()));
            prop_assert!(outside_region <= slack, "cell {i} leaves Ω by {outside_region}");
        }
        let tiled: f64 = vor.cells.iter().map(multi_area).sum();
        prop_assert!((tiled - region.area()).abs() <= 1e-7 * region.area(), "Voronoi cells sum to {tiled}, Ω has {}", region.area());
    }

    #[test]
    fn gv_cell_polygons_agree_with_exact_membership((region, agents) in swarm(), seed in any::<u64>()) {
        let tol = Tolerance::for_extent(region.extent());
        let gv = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
        let radii: Vec<f64> = agents.iter().map(|a| a.uncertainty_m).collect();
        let mut rng = crate::common::SplitMix(seed);
        let (min, max) = region.bounds();
        for _ in 0..2000 {
            let p = c(min.x + (max.x - min.x) * rng.next_f64(), min.y + (max.y - min.y) * rng.next_f64());
            for i in 0..agents.len() {
                let margin = gv_margin(&agents, &radii, i, p);
                let exact = region.contains(p) && margin >= 0.0;
                let poly = contains(&gv.cells[i], p);
                if exact != poly {
                    // Only points within the flattening tolerance of a curved boundary may differ
                    // (the margin changes at most twice as fast as the distance).
                    prop_assert!(margin.abs() <= 2.0 * tol.chord_m + 1e-12, "agent {i} at {p:?}: exact {exact}, polygon {poly}, margin {margin}");
                }
            }
        }
    }
}

/// A swarm of 64–150 agents (enough for the bucket grid) over a square of side `side` (the paper's
/// 6 m or a 400 m field), some outside `Ω`, with a kind of cells; AWGV agents get unequal sensing
/// radii.
fn crowd() -> impl Strategy<Value = (Region, Vec<DiskAgent>, DiskPartitionKind)> {
    (
        prop_oneof![Just(6.0f64), Just(400.0f64)],
        proptest::collection::vec(
            (-0.05..1.05f64, -0.05..1.05f64, 0.02..0.2f64, 0.0..0.02f64),
            64..150,
        ),
        prop_oneof![
            Just(DiskPartitionKind::Gv),
            Just(DiskPartitionKind::Voronoi),
            Just(DiskPartitionKind::Awgv)
        ],
    )
        .prop_map(|(side, pts, kind)| {
            let agents = pts
                .into_iter()
                .map(|(x, y, r, u)| {
                    let rs = if kind == DiskPartitionKind::Awgv {
                        r
                    } else {
                        0.1
                    };
                    agent(side * x, side * y, side * rs, side * u)
                })
                .collect();
            (square(side), agents, kind)
        })
}

/// The uniform density, or a Gaussian off the centre of the square of side `side`.
fn crowd_density(side: f64, gaussian: bool) -> Density {
    if !gaussian {
        return Density::Uniform;
    }
    let s2 = (0.3 * side).powi(2);
    let centre = c(0.3 * side, 0.6 * side);
    Density::Gaussian(Gaussian::new(centre, [[s2, 0.0], [0.0, 0.5 * s2]]).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// `Retain::ReportsOnly` keeps no cell and changes nothing else, bit for bit (`gvcover eval`'s
    /// table relies on it), for the three kinds of cells, under a uniform and a Gaussian density.
    #[test]
    fn an_evaluation_that_keeps_only_reports_is_the_full_one_without_its_cells(
        (region, agents, kind) in crowd(),
        gaussian in any::<bool>(),
    ) {
        let side = region.extent();
        let density = crowd_density(side, gaussian);
        let tol = Tolerance::for_extent(region.extent());
        let full = evaluate_disk(&region, &density, &agents, kind, &tol).unwrap();
        let lean = evaluate_disk_retaining(&region, &density, &agents, kind, &tol, Retain::ReportsOnly).unwrap();
        prop_assert!(lean.gv_cells.is_empty() && lean.covered_cells.is_empty());
        prop_assert_eq!(full.covered_cells.len(), agents.len());
        prop_assert_eq!(full.gv_cells.len(), agents.len());
        let stripped = Evaluation { gv_cells: Vec::new(), covered_cells: Vec::new(), ..full };
        prop_assert_eq!(format!("{lean:?}"), format!("{stripped:?}"));
    }

    /// Each covered measure is the measure of the covered cell the evaluation keeps, within `Ω`:
    /// where it is taken in closed form (a uniform density, `Ω` holding the cell) to rounding,
    /// elsewhere exactly, at 6 m and 400 m, for GV, Voronoi and AWGV cells.
    #[test]
    fn each_covered_measure_is_the_measure_of_its_covered_cell(
        (region, agents, kind) in crowd(),
        gaussian in any::<bool>(),
    ) {
        let side = region.extent();
        let density = crowd_density(side, gaussian);
        let tol = Tolerance::for_extent(side);
        let e = evaluate_disk(&region, &density, &agents, kind, &tol).unwrap();
        for (i, (report, cell)) in e.agents.iter().zip(&e.covered_cells).enumerate() {
            let clipped = density.integrate(&cell_in_region(&region, cell, kind, &tol));
            let disk = agents[i].guaranteed_disk().map_or(0.0, |d| d.a * d.a);
            prop_assert!(
                (report.covered_measure - clipped).abs() <= 1e-13 * disk.max(f64::MIN_POSITIVE),
                "agent {i}: {} against the cell's {clipped}", report.covered_measure
            );
        }
    }
}
