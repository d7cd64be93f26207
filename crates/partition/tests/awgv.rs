//! The additively weighted GV partition: closed forms for a pair (both signs of the offset), the
//! GV cells bit for bit at equal sensing radii, the Apollonius diagram at zero uncertainty, and
//! the invariants of every disk partition.

use gvcover_geometry::boolean::{intersection, multi_area};
use gvcover_geometry::{Coord, Density, MultiPolygon, Region, Tolerance};
use gvcover_partition::awgv::pair_offset;
use gvcover_partition::{DiskPartitionKind, evaluate_disk, gv_cells, pair_weights};
use gvcover_sensing::DiskAgent;
use proptest::prelude::*;

use crate::common::{SplitMix, c, random_region, square};

fn agent(x: f64, y: f64, rs: f64, ru: f64) -> DiskAgent {
    DiskAgent {
        q: c(x, y),
        radius_m: rs,
        uncertainty_m: ru,
    }
}

/// The area of `{x ≤ −α sqrt(1 + y²/β²)}` (the convex side of the branch around the left focus of
/// a pair at `∓c`) within `[−L, L]²`, while the branch leaves through the top and bottom edges.
fn branch_area(alpha: f64, cc: f64, l: f64) -> f64 {
    let beta = (cc * cc - alpha * alpha).sqrt();
    let prim = |y: f64| y * (1.0 + y * y / (beta * beta)).sqrt() + beta * (y / beta).asinh();
    2.0 * l * l - alpha * prim(l)
}

fn square_about_origin(l: f64) -> Region {
    Region::new(vec![c(-l, -l), c(l, -l), c(l, l), c(-l, l)], vec![]).unwrap()
}

/// A pair on the x axis at `∓1` with the left agent's sensing radius larger by more than the
/// uncertainties: the offset of the left agent is negative, its boundary is the branch around
/// the right agent, and its cell (not convex) is the square less that branch's convex side.
#[test]
fn negative_offset_takes_the_other_branch() {
    let (cc, l) = (1.0, 10.0);
    let region = square_about_origin(l);
    let tol = Tolerance::for_extent(region.extent());
    // 2a = r_i + r_j + R_j − R_i = 0.1 + 0.2 + 0.5 − 1.4 = −0.6.
    let agents = [agent(-cc, 0.0, 1.4, 0.1), agent(cc, 0.0, 0.5, 0.2)];
    let w = pair_weights(&agents, DiskPartitionKind::Awgv);
    let a = pair_offset(w[0], w[1]);
    assert!((a + 0.3).abs() < 1e-15, "{a}");
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
    let left = multi_area(&cells.cells[0]);
    let want = 4.0 * l * l - branch_area(-a, cc, l);
    assert!((left - want).abs() < 1e-4 * want, "{left} vs {want}");
    // The left cell reaches past the midpoint, to x = −a = 0.3 on the axis.
    assert!(contains(&cells.cells[0], c(0.299, 0.0)));
    assert!(!contains(&cells.cells[0], c(0.301, 0.0)));
    assert!(!contains(&cells.cells[1], c(0.301, 0.0)));
    // Off the axis the boundary bends round the right agent: the cell is not convex.
    assert!(contains(&cells.cells[0], c(2.0, 9.5)));
    assert!(contains(&cells.cells[0], c(2.0, -9.5)));
    assert!(!contains(&cells.cells[0], c(2.0, 0.0)));
    assert!(
        cells.convex[0].area() > 4.0 * l * l * 0.5,
        "more than half the square"
    );
    // The right agent's offset: 2a = 0.1 + 0.2 + 1.4 − 0.5 = 1.2, GV's branch shape.
    let right = multi_area(&cells.cells[1]);
    let a_right = pair_offset(w[1], w[0]);
    assert!((a_right - 0.6).abs() < 1e-15);
    let want_right = branch_area(a_right, cc, l);
    assert!(
        (right - want_right).abs() < 1e-4 * want_right,
        "{right} vs {want_right}"
    );
}

/// `a ≥ c` empties the small agent's cell; `a ≤ −c` leaves the large one unconstrained.
#[test]
fn offsets_beyond_the_foci_empty_or_free_a_cell() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    // d = 0.5, 2a for the small agent = 0 + 0 + 1.5 − 0.5 = 1 ≥ d.
    let agents = [agent(3.0, 3.0, 0.5, 0.0), agent(3.5, 3.0, 1.5, 0.0)];
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
    assert!(cells.convex[0].is_empty());
    assert!(cells.cells[0].0.is_empty());
    assert!((multi_area(&cells.cells[1]) - 36.0).abs() < 1e-9);
}

/// With `a = 0` (equal sensing radii, no uncertainty) the boundary is the bisector.
#[test]
fn zero_offset_is_the_bisector() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents = [agent(1.0, 3.0, 0.8, 0.0), agent(3.0, 3.0, 0.8, 0.0)];
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
    assert!((multi_area(&cells.cells[0]) - 12.0).abs() < 1e-12);
    assert!((multi_area(&cells.cells[1]) - 24.0).abs() < 1e-12);
}

/// Table 1's swarm in the 6 × 6 square: AWGV gives the large sensors more of their guaranteed
/// disks than GV, so `H` rises; both leave a neutral zone, and no cell is empty.
#[test]
fn table1_awgv_covers_more_than_gv() {
    let agents: Vec<DiskAgent> = [
        (0.3, 0.3, 0.45, 0.1),
        (0.4, 0.8, 0.37, 0.12),
        (0.7, 0.4, 0.49, 0.09),
        (0.8, 0.7, 0.35, 0.05),
        (0.6, 1.3, 0.34, 0.06),
        (1.1, 1.2, 0.7, 0.15),
    ]
    .iter()
    .map(|&(x, y, rs, ru)| agent(x, y, rs, ru))
    .collect();
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let gv = evaluate_disk(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    let aw = evaluate_disk(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Awgv,
        &tol,
    )
    .unwrap();
    assert!(aw.h > gv.h, "AWGV {} vs GV {}", aw.h, gv.h);
    assert!(aw.neutral_measure > 0.0 && gv.neutral_measure > 0.0);
    // Agent 6, the largest sensor, gains the most.
    assert!(aw.agents[5].covered_measure > gv.agents[5].covered_measure);
    // The coverage of the union of guaranteed disks does not depend on the partition.
    assert!((aw.coverage - gv.coverage).abs() < 1e-12);
}

/// Exact AWGV membership margin of `p` for agent `i`: `min_j (‖p − q_j‖ − ‖p − q_i‖ − 2a_ij)`.
fn margin(agents: &[DiskAgent], i: usize, p: Coord<f64>) -> f64 {
    let w = pair_weights(agents, DiskPartitionKind::Awgv);
    let dist = |k: usize| (p - agents[k].q).x.hypot((p - agents[k].q).y);
    (0..agents.len())
        .filter(|&j| j != i)
        .map(|j| dist(j) - dist(i) - 2.0 * pair_offset(w[i], w[j]))
        .fold(f64::INFINITY, f64::min)
}

/// The total length of a multipolygon's rings.
fn perimeter(mp: &MultiPolygon<f64>) -> f64 {
    mp.0.iter()
        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
        .flat_map(|r| r.0.windows(2))
        .map(|w| (w[1] - w[0]).x.hypot((w[1] - w[0]).y))
        .sum()
}

fn contains(mp: &MultiPolygon<f64>, p: Coord<f64>) -> bool {
    gvcover_geometry::boolean::contains_point(mp, p)
}

/// Random swarms with sensing radii in `[0.3, 2]` and uncertainties in `[0, max_r)`.
fn swarm(max_r: f64) -> impl Strategy<Value = (Region, Vec<DiskAgent>)> {
    (
        random_region(),
        proptest::collection::vec((0.0..10.0f64, 0.0..10.0f64, 0.3..2.0f64, 0.0..1.0f64), 2..9),
    )
        .prop_map(move |(region, pts)| {
            let agents = pts
                .into_iter()
                .map(|(x, y, rs, u)| agent(x, y, rs, u * max_r))
                .collect();
            (region, agents)
        })
}

/// Agent 0 lies above `Ω`, outside the box the cells are built in, and a small neighbour's outer
/// branch (negative offset) splits that box in two: the walk of the outer clip assumes a polygon
/// star-shaped about the agent, so the cell lost the part on one side of the branch (found by
/// the proptest below; a point inside `Ω` with margin 0.044 was missed).
#[test]
fn agent_outside_the_frame_keeps_its_cell_on_both_sides_of_an_outer_branch() {
    let region = Region::new(
        vec![
            c(7.984725007158792, 7.140256259208219),
            c(1.6167756743687307, 6.787866104686337),
            c(3.25, 5.0),
            c(5.0, 3.25),
        ],
        vec![],
    )
    .unwrap();
    let agents = [
        agent(
            6.796233359821932,
            9.352472637282638,
            1.2668192504811004,
            0.0,
        ),
        agent(
            3.6998029540510835,
            3.341376516523538,
            1.7796090451194742,
            0.20683686499371715,
        ),
        agent(
            7.7493624574123405,
            6.447417800760824,
            0.4437615448973647,
            0.2418517202167654,
        ),
        agent(
            6.848548734615901,
            8.56116609852798,
            0.3769761688627103,
            0.12125352301378779,
        ),
    ];
    let tol = Tolerance::for_extent(region.extent());
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
    let missed = c(5.412624388444938, 6.802559626735069);
    assert!(margin(&agents, 0, missed) > 0.04);
    assert!(contains(&cells.cells[0], missed));
    // Every point of a 200 × 200 grid over Ω's box is in exactly the cells whose constraints it
    // meets, away from the boundaries (the proptest's flattening allowance).
    let (min, max) = region.bounds();
    let mut checked = 0;
    for k in 0..200 * 200 {
        let (u, v) = ((k % 200) as f64 + 0.5, (k / 200) as f64 + 0.5);
        let p = c(
            min.x + (max.x - min.x) * u / 200.0,
            min.y + (max.y - min.y) * v / 200.0,
        );
        if !region.contains(p) {
            continue;
        }
        for i in 0..agents.len() {
            let m = margin(&agents, i, p);
            if m.abs() > 2.0 * tol.chord_m + 1e-12 {
                assert_eq!(
                    contains(&cells.cells[i], p),
                    m > 0.0,
                    "agent {i} at {p:?}, margin {m}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 10_000, "{checked}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// Cells are pairwise disjoint and within `Ω`; sampled points are in agent `i`'s cell
    /// polygon exactly when they satisfy `i`'s constraints (so each cell is the one of its index),
    /// up to the flattening tolerance; points in no cell are the neutral zone, and cells plus
    /// neutral zone make up `Ω`.
    #[test]
    fn awgv_cells_are_disjoint_in_the_region_and_exact((region, agents) in swarm(0.3), seed in any::<u64>()) {
        let tol = Tolerance::for_extent(region.extent());
        let cells = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
        let slack = 1e-7 * region.area();
        let mut in_cells = 0.0;
        for i in 0..agents.len() {
            for j in i + 1..agents.len() {
                // Chords of a branch seen from its concave side stray up to `chord_m` across it
                // (see the Apollonius test below).
                let along = tol.chord_m * perimeter(&cells.cells[i]).min(perimeter(&cells.cells[j]));
                let overlap = multi_area(&intersection(&cells.cells[i], &cells.cells[j]));
                prop_assert!(overlap <= slack + along, "cells {i} and {j} overlap by {overlap}");
            }
            let inside = multi_area(&intersection(&cells.cells[i], region.multi_polygon()));
            let area = multi_area(&cells.cells[i]);
            prop_assert!((area - inside).abs() <= slack, "cell {i} leaves Ω by {}", area - inside);
            in_cells += area;
        }
        let mut rng = SplitMix(seed);
        let (min, max) = region.bounds();
        let samples = 3000;
        let (mut in_region, mut neutral) = (0usize, 0usize);
        for _ in 0..samples {
            let p = c(min.x + (max.x - min.x) * rng.next_f64(), min.y + (max.y - min.y) * rng.next_f64());
            let omega = region.contains(p);
            let mut owners = 0;
            for i in 0..agents.len() {
                let m = margin(&agents, i, p);
                let exact = omega && m >= 0.0;
                let poly = contains(&cells.cells[i], p);
                owners += usize::from(poly);
                if exact != poly {
                    prop_assert!(m.abs() <= 2.0 * tol.chord_m + 1e-12, "agent {i} at {p:?}: exact {exact}, polygon {poly}, margin {m}");
                }
            }
            prop_assert!(owners <= 1, "{p:?} in {owners} cells");
            in_region += usize::from(omega);
            neutral += usize::from(omega && owners == 0);
        }
        // The neutral zone's share of the sampled Ω agrees with Ω less the cells (binomial
        // sampling error: 5 standard deviations).
        if in_region > 500 {
            let fraction = neutral as f64 / in_region as f64;
            let want = 1.0 - in_cells / region.area();
            let sd = (want.clamp(0.01, 0.99) * (1.0 - want.clamp(0.01, 0.99)) / in_region as f64).sqrt();
            prop_assert!((fraction - want).abs() <= 5.0 * sd + 0.01, "neutral {fraction} vs {want}");
        }
    }

    /// Equal sensing radii: the AWGV cells are the GV cells, bit for bit.
    #[test]
    fn equal_sensing_radii_give_the_gv_cells((region, agents) in swarm(0.3), radius in 0.2..3.0f64) {
        let agents: Vec<DiskAgent> = agents.into_iter().map(|a| DiskAgent { radius_m: radius, ..a }).collect();
        let tol = Tolerance::for_extent(region.extent());
        let gv = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
        let aw = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
        prop_assert_eq!(gv, aw);
    }

    /// Zero uncertainty: the cells are the Apollonius (additively weighted Voronoi) diagram of the
    /// sensing disks, `q` going to the agent with the least `‖q − q_i‖ − R_i`, against a
    /// brute-force sampler; they tile `Ω`.
    #[test]
    fn zero_uncertainty_gives_the_apollonius_diagram((region, agents) in swarm(0.0), seed in any::<u64>()) {
        let tol = Tolerance::for_extent(region.extent());
        let cells = gv_cells(&region, &agents, DiskPartitionKind::Awgv, &tol).unwrap();
        // Where the diagram's boundary is a branch seen from its concave side, that cell's chords
        // lie in the neighbour's cell, at most `chord_m` from the curve: the cells overlap along it
        // by less than `chord_m` times its length, on top of the boolean operations' snapping.
        let tiled: f64 = cells.cells.iter().map(multi_area).sum();
        let boundary: f64 = cells.cells.iter().map(perimeter).sum();
        prop_assert!((tiled - region.area()).abs() <= 1e-7 * region.area() + tol.chord_m * boundary, "cells sum to {tiled}, Ω has {}", region.area());
        let mut rng = SplitMix(seed);
        let (min, max) = region.bounds();
        for _ in 0..2000 {
            let p = c(min.x + (max.x - min.x) * rng.next_f64(), min.y + (max.y - min.y) * rng.next_f64());
            if !region.contains(p) {
                continue;
            }
            let power = |k: usize| (p - agents[k].q).x.hypot((p - agents[k].q).y) - agents[k].radius_m;
            let mut order: Vec<usize> = (0..agents.len()).collect();
            order.sort_by(|&a, &b| power(a).total_cmp(&power(b)));
            let (best, second) = (order[0], order[1]);
            let gap = power(second) - power(best);
            let owner = (0..agents.len()).find(|&i| contains(&cells.cells[i], p));
            if gap > 2.0 * tol.chord_m + 1e-12 {
                prop_assert_eq!(owner, Some(best), "{:?}: gap {}", p, gap);
            }
        }
    }
}
