//! The PTZ quality partition (Eqs. 22-24, 29; NOTES.md section 5).
//!
//! `W_i = {q ∈ C_i^gs ∩ Ω : f_i > f_j for every j ≠ i with q ∈ C_j^gs}` (Eq. 22 with its missing
//! condition restored). Qualities closer than [`Tolerance::quality`] are equal: they are grouped
//! into classes (sorted by quality, a new class starts where the gap to the previous quality
//! exceeds the tolerance), and points covered by two or more agents of the best class present form
//! the tie regions `W_c^l` (Eqs. 23-24), one per connected group of overlapping tied agents. Every
//! point of `Ω` is then in exactly one of: some `W_i`, some tie region, the neutral zone.

use gvcover_geometry::boolean::{difference, intersection, union_all};
use gvcover_geometry::{
    CurvedPolygon, Density, LineString, MultiPolygon, Polygon, Region, Tolerance,
};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};

/// A tie region: points covered by several agents of equal best quality.
#[derive(Debug, Clone, PartialEq)]
pub struct Tie {
    /// The tied agents (indices, increasing).
    pub agents: Vec<usize>,
    /// Their common quality (the largest of the group's qualities, which agree to the tolerance).
    pub quality: f64,
    /// `∫ φ` over the tie region.
    pub measure: f64,
    /// The tie region.
    pub region: MultiPolygon<f64>,
}

/// The quality partition of `Ω`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct QualityPartition {
    /// `W_i`, in input order.
    pub cells: Vec<MultiPolygon<f64>>,
    /// The tie regions.
    pub ties: Vec<Tie>,
    /// The quality class of each agent: `0` is the best; agents of one class have equal quality.
    pub class: Vec<usize>,
}

/// The quality partition for guaranteed footprints `footprints` (convex polygons, possibly empty)
/// with qualities `qualities`.
pub fn quality_partition(
    region: &Region,
    density: &Density,
    footprints: &[Polygon<f64>],
    qualities: &[f64],
    tol: &Tolerance,
) -> QualityPartition {
    // Clipped to a frame around Ω first (exactly; every result lies in Ω): a footprint much larger
    // than Ω would otherwise coarsen the boolean operations' snapping grid.
    let clipped: Vec<Polygon<f64>> = footprints
        .iter()
        .map(|p| {
            let convex = CurvedPolygon::from_convex_ring(&p.exterior().0);
            let c = region.frame_clip(&convex, tol);
            if c.is_empty() {
                Polygon::new(LineString::new(vec![]), vec![])
            } else {
                c.to_polygon()
            }
        })
        .collect();
    let footprints = &clipped[..];
    let n = footprints.len();
    let class = quality_classes(qualities, tol.quality);
    let boxes: Vec<Option<AABB<[f64; 2]>>> = footprints.iter().map(bounding_box).collect();
    let tree = RTree::bulk_load(
        boxes
            .iter()
            .enumerate()
            .filter_map(|(i, b)| b.map(|b| GeomWithData::new(Rectangle::from_aabb(b), i)))
            .collect(),
    );
    let overlapping = |i: usize| -> Vec<usize> {
        let Some(b) = boxes[i] else { return vec![] };
        let mut v: Vec<usize> = tree
            .locate_in_envelope_intersecting(b)
            .map(|e| e.data)
            .filter(|&j| j != i)
            .collect();
        v.sort_unstable();
        v
    };
    let neighbours: Vec<Vec<usize>> = (0..n).map(overlapping).collect();
    let in_region: Vec<MultiPolygon<f64>> = footprints
        .iter()
        .zip(&boxes)
        .map(|(p, b)| {
            if b.is_some() {
                region.intersect(p)
            } else {
                MultiPolygon::new(vec![])
            }
        })
        .collect();

    let cells = (0..n)
        .map(|i| {
            if in_region[i].0.is_empty() {
                return MultiPolygon::new(vec![]);
            }
            let blockers = neighbours[i]
                .iter()
                .filter(|&&j| class[j] <= class[i])
                .map(|&j| &footprints[j]);
            difference(&in_region[i], &union_all(blockers))
        })
        .collect();

    let ties = tie_groups(&class, &neighbours, footprints)
        .into_iter()
        .filter_map(|group| {
            let mut pairs = Vec::new();
            for (k, &i) in group.iter().enumerate() {
                for &j in &group[k + 1..] {
                    let both = intersection(
                        &in_region[i],
                        &MultiPolygon::new(vec![footprints[j].clone()]),
                    );
                    pairs.extend(both.0);
                }
            }
            let c = class[group[0]];
            let higher: Vec<usize> = {
                let mut h: Vec<usize> = group
                    .iter()
                    .flat_map(|&i| neighbours[i].iter().copied())
                    .filter(|&j| class[j] < c)
                    .collect();
                h.sort_unstable();
                h.dedup();
                h
            };
            let covered = union_all(pairs.iter());
            let tie_region =
                difference(&covered, &union_all(higher.iter().map(|&j| &footprints[j])));
            if tie_region.0.is_empty() {
                return None;
            }
            let quality = group.iter().map(|&i| qualities[i]).fold(f64::MIN, f64::max);
            let measure = density.integrate(&tie_region);
            Some(Tie {
                agents: group,
                quality,
                measure,
                region: tie_region,
            })
        })
        .collect();

    QualityPartition { cells, ties, class }
}

/// Quality classes: sorted by decreasing quality, a new class wherever the gap to the previous
/// quality exceeds `tol`. Non-finite qualities go to the last class.
pub fn quality_classes(qualities: &[f64], tol: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..qualities.len()).collect();
    let key = |i: usize| {
        if qualities[i].is_finite() {
            qualities[i]
        } else {
            f64::NEG_INFINITY
        }
    };
    order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    let mut class = vec![0; qualities.len()];
    let mut current = 0;
    for w in 0..order.len() {
        if w > 0 && key(order[w - 1]) - key(order[w]) > tol {
            current += 1;
        }
        class[order[w]] = current;
    }
    class
}

/// Connected groups (two or more agents) of the same class whose footprints overlap.
fn tie_groups(
    class: &[usize],
    neighbours: &[Vec<usize>],
    footprints: &[Polygon<f64>],
) -> Vec<Vec<usize>> {
    let n = class.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..n {
        for &j in &neighbours[i] {
            if j > i && class[j] == class[i] {
                let inter = intersection(
                    &MultiPolygon::new(vec![footprints[i].clone()]),
                    &MultiPolygon::new(vec![footprints[j].clone()]),
                );
                if !inter.0.is_empty() {
                    let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let r = find(&mut parent, i);
        groups[r].push(i);
    }
    groups.into_iter().filter(|g| g.len() >= 2).collect()
}

fn bounding_box(p: &Polygon<f64>) -> Option<AABB<[f64; 2]>> {
    let ring = &p.exterior().0;
    if ring.len() < 4 {
        return None;
    }
    let mut min = [f64::INFINITY; 2];
    let mut max = [f64::NEG_INFINITY; 2];
    for c in ring {
        min = [min[0].min(c.x), min[1].min(c.y)];
        max = [max[0].max(c.x), max[1].max(c.y)];
    }
    (min[0].is_finite() && max[0].is_finite() && min[1].is_finite() && max[1].is_finite())
        .then(|| AABB::from_corners(min, max))
}
