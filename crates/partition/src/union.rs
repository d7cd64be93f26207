//! The measure of a union of disks within the region, without a boolean union.
//!
//! The power (Laguerre) diagram of disks `(q_i, r_i)` splits the plane into convex cells
//! `P_i = {p : ‖p − q_i‖² − r_i² ≤ ‖p − q_j‖² − r_j²  ∀ j}`, and the union of the disks is the
//! disjoint union of `D_i ∩ P_i`: a point covered by some disk is covered by the disk of the cell
//! it lies in (its power distance there is the smallest, hence negative). The boundary between
//! `P_i` and `P_j` is the radical axis, a line, and it cuts `D_i` only if the two disks overlap, so
//! each piece is the disk clipped by the half-planes of its overlapping neighbours: local work,
//! exact clipping ([`clip_convex`]) in the order of the neighbours' distances, and one convex
//! (or, for non-convex regions, boolean) intersection with `Ω` per disk. The union of all disks in one boolean operation grows faster
//! than linearly and dominated the evaluation of large swarms.

use gvcover_geometry::{
    Coord, CurveId, CurvedPolygon, Density, Ellipse, HalfPlane, Region, Tolerance, clip_convex,
    clip_convex_if_cut, flattened_disk_area_in,
};
use rayon::prelude::*;

use crate::gv::Index;

/// Curve id of the radical-axis edges.
const RADICAL_AXIS: CurveId = CurveId(u32::MAX - 3);

/// How much wider than its disk, relatively, the box is that a power-cell piece (and a covered
/// cell, `gv.rs`) starts from.
const BOX_MARGIN: f64 = 1e-3;

/// The corners `(min, max)` of the box around the disk `(c, r)` that its power-cell piece and
/// its covered cell start from: [`BOX_MARGIN`] wider than the disk, so that no side is tangent
/// to it (a tangency seen as two crossings or none, as rounding decides, would split the
/// flattened arcs differently at every scale).
pub(crate) fn box_around(c: Coord<f64>, r: f64) -> (Coord<f64>, Coord<f64>) {
    let half = r * (1.0 + BOX_MARGIN);
    (
        Coord {
            x: c.x - half,
            y: c.y - half,
        },
        Coord {
            x: c.x + half,
            y: c.y + half,
        },
    )
}

/// `∫ φ` over `Ω ∩ ∪_i D_i` for the disks `(centre, radius)` (radii `≤ 0` and non-finite entries are
/// no disk). Identical disks count once (the lower index keeps the piece).
pub fn disk_union_measure(
    region: &Region,
    density: &Density,
    disks: &[(Coord<f64>, f64)],
    tol: &Tolerance,
) -> f64 {
    union_measure(region, density, disks, tol, true)
}

/// [`disk_union_measure`]; `closed_form: false` clips every piece (the tests' reference for the
/// closed form).
fn union_measure(
    region: &Region,
    density: &Density,
    disks: &[(Coord<f64>, f64)],
    tol: &Tolerance,
    closed_form: bool,
) -> f64 {
    let valid = |&(c, r): &(Coord<f64>, f64)| {
        r > 0.0 && r.is_finite() && c.x.is_finite() && c.y.is_finite()
    };
    // The partition's index of neighbours by distance (a bucket grid for a swarm spread through
    // its box): the disks that may overlap disk `i` come first.
    let index = Index::of_points(
        &disks
            .iter()
            .enumerate()
            .filter(|(_, d)| valid(d))
            .map(|(i, &(c, _))| (c, i))
            .collect::<Vec<_>>(),
    );
    let r_max = disks
        .iter()
        .filter(|d| valid(d))
        .map(|d| d.1)
        .fold(0.0, f64::max);
    let closed_form = closed_form && density.is_uniform();
    // Each disk's piece is independent: in parallel, summed in index order afterwards, so the
    // result does not depend on the number of threads.
    let pieces: Vec<f64> = disks
        .par_iter()
        .enumerate()
        .map(|(i, &(qi, ri))| {
            if !valid(&(qi, ri)) {
                return 0.0;
            }
            // The power cell within a box around the disk first (straight cuts of a polygon of a
            // few vertices), then the disk: its boundary is flattened only where the cell is. The
            // box is a little wider than the disk so that no side is tangent to it: a tangency
            // seen as two crossings or none (rounding decides, differently at every scale) would
            // split the flattened arcs differently.
            let disk = Ellipse::circle(qi, ri);
            let (min, max) = box_around(qi, ri);
            let mut piece = CurvedPolygon::rectangle(min, max);
            let mut levels = Vec::new();
            let reach = ri + r_max;
            for (d, j) in index.by_distance(qi) {
                if d > reach || piece.is_empty() {
                    break;
                }
                if j == i {
                    continue;
                }
                let (qj, rj) = disks[j];
                let n = qj - qi;
                let d2 = n.x * n.x + n.y * n.y;
                if d2 >= (ri + rj) * (ri + rj) {
                    continue; // disjoint or tangent: the radical axis misses the disk
                }
                if d2 == 0.0 {
                    // Concentric: the larger disk holds the smaller; equal disks go to the lower index.
                    if rj > ri || (rj == ri && j < i) {
                        piece = CurvedPolygon::empty();
                    }
                    continue;
                }
                // 2 p·(q_j − q_i) ≤ ‖q_j‖² − ‖q_i‖² − r_j² + r_i².
                let len = d2.sqrt();
                let c = 0.5
                    * ((qj.x * qj.x + qj.y * qj.y) - (qi.x * qi.x + qi.y * qi.y) - rj * rj
                        + ri * ri);
                let h = HalfPlane {
                    normal: Coord {
                        x: n.x / len,
                        y: n.y / len,
                    },
                    offset: c / len,
                };
                if let Some(cut) = clip_convex_if_cut(&piece, &h, RADICAL_AXIS, tol, &mut levels) {
                    piece = cut;
                }
            }
            if piece.is_empty() {
                return 0.0;
            }
            // With a uniform density and the piece inside a convex `Ω`, the measure is the area
            // of the flattened disk within the piece, in closed form (the clipped disk, hundreds
            // of vertices, was most of this function's time).
            if closed_form
                && region.convex_holds_box_of(&piece)
                && let Some(a) = flattened_disk_area_in(&piece.points, &disk, tol)
            {
                return a;
            }
            piece = clip_convex(&piece, &disk, CurveId(0), tol);
            if piece.is_empty() {
                0.0
            } else {
                density.integrate(&region.intersect_convex(&piece, tol))
            }
        })
        .collect();
    pieces.iter().fold(0.0, |a, b| a + b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gvcover_geometry::boolean::{intersection, union_all};

    fn square(side: f64) -> Region {
        let c = |x, y| Coord { x, y };
        Region::new(
            vec![c(0.0, 0.0), c(side, 0.0), c(side, side), c(0.0, side)],
            vec![],
        )
        .unwrap()
    }

    /// The closed-form measure of each piece is the clipped piece's to rounding: random swarms of
    /// overlapping disks of unequal radii, at the paper's 6 m scale and over a 400 m field, some
    /// disks across `∂Ω` (those are clipped either way).
    #[test]
    fn the_closed_form_is_the_clipped_measure() {
        let mut state = 11u64;
        let mut next = || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        for side in [6.0, 400.0] {
            for n in [5, 40, 200] {
                let region = square(side);
                let tol = Tolerance::for_extent(region.extent());
                let spacing = side / (n as f64).sqrt();
                let disks: Vec<_> = (0..n)
                    .map(|_| {
                        let q = Coord {
                            x: side * (1.1 * next() - 0.05),
                            y: side * (1.1 * next() - 0.05),
                        };
                        (q, spacing * (0.1 + 0.8 * next()))
                    })
                    .collect();
                let closed = union_measure(&region, &Density::Uniform, &disks, &tol, true);
                let clipped = union_measure(&region, &Density::Uniform, &disks, &tol, false);
                assert!(
                    (closed - clipped).abs() <= 1e-12 * region.area(),
                    "{side} m, {n} disks: {closed} vs {clipped}"
                );
                assert!(closed > 0.0);
            }
        }
    }

    #[test]
    fn agrees_with_the_boolean_union() {
        let region = square(4.0);
        let tol = Tolerance::for_extent(region.extent());
        let c = |x, y| Coord { x, y };
        let disks = [
            (c(1.0, 1.0), 0.8),
            (c(1.5, 1.2), 0.5),
            (c(1.0, 1.0), 0.8), // identical to the first
            (c(3.9, 3.9), 0.6), // partly outside
            (c(2.2, 1.0), 0.3),
            (c(1.0, 1.0), 0.2), // inside the first, concentric
            (c(9.0, 9.0), 0.5), // outside the region
            (c(2.0, 3.0), 0.0), // no disk
        ];
        let got = disk_union_measure(&region, &Density::Uniform, &disks, &tol);
        let polys: Vec<_> = disks
            .iter()
            .filter(|d| d.1 > 0.0)
            .map(|&(q, r)| {
                CurvedPolygon::from_region(&Ellipse::circle(q, r), CurveId(0), &tol).to_polygon()
            })
            .collect();
        let reference = Density::Uniform.integrate(&intersection(
            region.multi_polygon(),
            &union_all(polys.iter()),
        ));
        assert!(
            (got - reference).abs() < 1e-7 * reference,
            "{got} vs {reference}"
        );
    }
}
