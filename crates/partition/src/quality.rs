//! The PTZ quality partition (Eqs. 22-24, 29;
//! [`docs/model.md` §5](https://github.com/gvcover/gvcover/blob/main/docs/model.md#5-quality-partition-ties-neutral-zone-h-eqs-21-24-27-29)).
//!
//! `W_i = {q ∈ C_i^gs ∩ Ω : f_i > f_j for every j ≠ i with q ∈ C_j^gs}` (Eq. 22 with its missing
//! condition restored). Qualities closer than [`Tolerance::quality`] are equal: they are grouped
//! into classes (sorted by quality, a new class starts where the gap to the previous quality
//! exceeds the tolerance), and points covered by two or more agents of the best class present form
//! the tie regions `W_c^l` (Eqs. 23-24), one per connected group of overlapping tied agents. Every
//! point of `Ω` is then in exactly one of: some `W_i`, some tie region, the neutral zone.
//!
//! **Cost.** All work is local: a footprint meets only the few footprints that overlap it, and
//! those are found by exact convex intersection, not by bounding boxes alone. For a convex `Ω`,
//! `W_i` is built exactly from the boundaries of the pieces its better or tied neighbours take
//! from `C_i ∩ Ω` ([`convex_difference`]), whether the pieces are disjoint, overlap one another or
//! lie inside it. Boolean operations (geo's i_overlay) remain for the rest: the tie regions,
//! everything that meets a non-convex `Ω`, and a cell whose exact assembly does not pass its area
//! check (degenerate crossings). The
//! neutral zone is never built: its measure is `∫_Ω φ` minus the covered measure, which is summed
//! per agent over `(C_i ∩ Ω) \ ∪_{j < i} C_j` by inclusion–exclusion of exact convex
//! intersections (no boolean union of all footprints, which grew faster than linearly with the
//! swarm and dominated its cost).

use std::borrow::Cow;
use std::sync::Arc;

use gvcover_geometry::boolean::{difference, union_all};
use gvcover_geometry::{
    ConvexPiece, Coord, CurvedPolygon, Density, HalfPlane, MultiPolygon, PieceOwner, Polygon,
    Region, Tolerance, closed_polygon, convex_difference, convex_piece, difference_by_pieces,
    signed_area, union_measure_convex_among,
};
use rayon::prelude::*;
use rstar::AABB;

use crate::PartitionError;
use crate::reuse::PairCache;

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
    /// `∫_{W_i} φ` ([`Density::integrate`] of each cell), taken while the cell is fresh.
    pub cell_measures: Vec<f64>,
    /// The tie regions.
    pub ties: Vec<Tie>,
    /// The quality class of each agent: `0` is the best; agents of one class have equal quality.
    pub class: Vec<usize>,
    /// `∫ φ` over the neutral zone `Ω \ ∪ C_i^gs`, computed independently of the cells and ties
    /// (module docs), so that `Σ cells + Σ ties + neutral = ∫_Ω φ` is a check, not an identity.
    pub neutral_measure: f64,
    /// The objective `H = Σ_i f_i ∫_{W_i} φ + Σ_l f^l ∫_{W_c^l} φ` (Eq. 29).
    pub h: f64,
}

/// Most inclusion–exclusion terms for the covered measure of one agent before the boolean union
/// takes over (reached only where very many footprints overlap one another).
const MAX_UNION_TERMS: usize = 4096;

/// A guaranteed footprint as the quality partition reads it: a convex counter-clockwise ring.
///
/// Implemented for [`CurvedPolygon`] (such as [`gvcover_sensing::GuaranteedFootprint::polygon`],
/// read where it is, without a copy) and for `geo`'s [`Polygon`] (its exterior ring, converted
/// once). Edge tags are ignored.
pub trait ConvexFootprint: Sync {
    /// The ring, borrowed when it already is a [`CurvedPolygon`].
    fn convex_ring(&self) -> Cow<'_, CurvedPolygon>;
}

impl ConvexFootprint for CurvedPolygon {
    fn convex_ring(&self) -> Cow<'_, CurvedPolygon> {
        Cow::Borrowed(self)
    }
}

impl ConvexFootprint for Polygon<f64> {
    fn convex_ring(&self) -> Cow<'_, CurvedPolygon> {
        Cow::Owned(CurvedPolygon::from_convex_ring(&self.exterior().0))
    }
}

/// The quality partition for guaranteed footprints `footprints` (convex, possibly empty; see
/// [`ConvexFootprint`]) with qualities `qualities`.
///
/// Errors when the two slices differ in length or a quality is not a number in `[0, 1]`.
///
/// Local work per agent, in parallel and collected in index order (the result does not depend on
/// the number of threads):
///
/// - `C_i ∩ Ω` by exact convex clipping ([`Region::intersect_convex`]; a boolean operation only
///   for non-convex `Ω`);
/// - the overlapping pairs by exact convex intersection ([`convex_piece`]) of the
///   candidates whose bounding boxes meet; the lens `C_i ∩ C_j` is kept;
/// - `W_i = (C_i ∩ Ω) \ ∪ C_j` over the overlapping `j` of a class at least as good: nothing to
///   do when there is none, an exact difference when `Ω` is convex ([`convex_difference`]), one
///   boolean difference where that does not answer or `Ω` is not convex;
/// - the neutral measure from the covered one, `Σ_i ∫ (C_i ∩ Ω) \ ∪_{j < i} C_j`, each term by
///   inclusion–exclusion of exact convex intersections of the lenses, measured within `Ω`.
///
/// ```
/// use gvcover_partition::prelude::*;
/// use gvcover_partition::quality_partition;
/// let region = Region::rect([0.0, 0.0], [4.0, 2.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let square = |x0: f64| Region::rect([x0, 0.5], [x0 + 1.0, 1.5]).unwrap().polygon().clone();
/// // Two unit squares overlapping by half; the better one (0.8) keeps the overlap.
/// let p = quality_partition(&region, &Density::Uniform, &[square(1.0), square(1.5)], &[0.5, 0.8], &tol)
///     .unwrap();
/// assert!((p.cell_measures[0] - 0.5).abs() < 1e-12);
/// assert!((p.cell_measures[1] - 1.0).abs() < 1e-12);
/// assert!((p.h - (0.5 * 0.5 + 0.8 * 1.0)).abs() < 1e-12);
/// assert!((p.neutral_measure - (8.0 - 1.5)).abs() < 1e-12);
/// ```
pub fn quality_partition<F: ConvexFootprint>(
    region: &Region,
    density: &Density,
    footprints: &[F],
    qualities: &[f64],
    tol: &Tolerance,
) -> Result<QualityPartition, PartitionError> {
    if footprints.len() != qualities.len() {
        return Err(PartitionError::LengthMismatch {
            footprints: footprints.len(),
            qualities: qualities.len(),
        });
    }
    if let Some((index, &value)) = qualities
        .iter()
        .enumerate()
        .find(|&(_, f)| !(0.0..=1.0).contains(f))
    {
        return Err(PartitionError::InvalidQuality { index, value });
    }
    let rings: Vec<Cow<'_, CurvedPolygon>> =
        footprints.par_iter().map(|f| f.convex_ring()).collect();
    let rings: Vec<&CurvedPolygon> = rings.iter().map(|c| c.as_ref()).collect();
    Ok(partition_checked(
        region,
        density,
        &rings,
        qualities,
        tol,
        &mut PairCache::one_shot(),
    ))
}

/// The former name of [`quality_partition`] for [`CurvedPolygon`] rings, which it now accepts.
#[deprecated(
    since = "0.2.0",
    note = "use `quality_partition`, which takes these rings too"
)]
pub fn quality_partition_convex(
    region: &Region,
    density: &Density,
    footprints: &[CurvedPolygon],
    qualities: &[f64],
    tol: &Tolerance,
) -> Result<QualityPartition, PartitionError> {
    quality_partition(region, density, footprints, qualities, tol)
}

/// [`quality_partition`] of checked input: one quality in `[0, 1]` per ring, with the candidate
/// pairs of overlapping footprints from `pairs` (which changes no result, [`crate::reuse`]).
pub(crate) fn partition_checked<R: std::borrow::Borrow<CurvedPolygon> + Sync>(
    region: &Region,
    density: &Density,
    footprints: &[R],
    qualities: &[f64],
    tol: &Tolerance,
    pairs: &mut PairCache,
) -> QualityPartition {
    // Clipped to a frame around Ω first (exactly; every result lies in Ω): a footprint much larger
    // than Ω would otherwise coarsen the boolean operations' snapping grid.
    // Each footprint's bounding box comes along, once for the frame, the pair search and the
    // containment test.
    let (clipped, bounds): (Vec<Option<CurvedPolygon>>, Vec<Bounds>) = footprints
        .par_iter()
        .map(|p| {
            let p: &CurvedPolygon = p.borrow();
            let (c, b) = region.frame_clip_if_cut(p, tol);
            match c {
                Some(c) if c.is_empty() => (Some(CurvedPolygon::empty()), None),
                c => (c, if p.is_empty() { None } else { b }),
            }
        })
        .unzip();
    let convex: Vec<&CurvedPolygon> = clipped
        .iter()
        .zip(footprints)
        .map(|(c, p)| c.as_ref().unwrap_or(p.borrow()))
        .collect();
    let n = convex.len();
    let class = quality_classes(qualities, tol.quality);
    let overlaps = overlapping_pairs(&convex, &bounds, tol, pairs);
    // For a convex Ω, `C_i ∩ Ω` is convex and kept as a ring for the exact differences below.
    let in_region: Vec<InRegion> = convex
        .par_iter()
        .zip(bounds.par_iter())
        .map(|(c, b)| {
            if c.is_empty() {
                InRegion::Empty
            } else if region.is_convex() {
                if box_inside_convex(region, *b) {
                    return InRegion::Whole;
                }
                let a = region.clip_convex(c, tol);
                if a.is_empty() {
                    InRegion::Empty
                } else {
                    InRegion::Convex(a.points)
                }
            } else {
                let mp = region.intersect_convex(c, tol);
                if mp.0.is_empty() {
                    InRegion::Empty
                } else {
                    InRegion::General(mp)
                }
            }
        })
        .collect();
    // `C_i ∩ Ω` as a multipolygon, built where it is needed (a cell without blockers, a boolean
    // fallback, a non-uniform density).
    let own_polygon = |i: usize| match &in_region[i] {
        InRegion::Empty => MultiPolygon::new(vec![]),
        InRegion::Whole => MultiPolygon::new(vec![convex[i].to_polygon()]),
        InRegion::Convex(ring) => MultiPolygon::new(vec![closed_polygon(ring)]),
        InRegion::General(mp) => mp.clone(),
    };
    // `∫_{C_i ∩ Ω} φ`; for a uniform density the ring's area, as `Density::integrate` of the
    // multipolygon computes it, without building it.
    let own_measure = |i: usize| match (&in_region[i], density.is_uniform()) {
        (InRegion::Empty, _) => 0.0,
        (InRegion::Whole, true) => signed_area(&convex[i].points).abs(),
        (InRegion::Convex(ring), true) => signed_area(ring).abs(),
        (InRegion::General(mp), _) => density.integrate(mp),
        _ => density.integrate(&own_polygon(i)),
    };
    let polygon = |j: usize| convex[j].to_polygon();

    let cell = |i: usize| -> MultiPolygon<f64> {
        if matches!(in_region[i], InRegion::Empty) {
            return MultiPolygon::new(vec![]);
        }
        let blocking: Vec<&Overlap> = overlaps[i]
            .iter()
            .filter(|o| class[o.other] <= class[i])
            .collect();
        let blockers: Vec<usize> = blocking.iter().map(|o| o.other).collect();
        if blockers.is_empty() {
            return own_polygon(i);
        }
        // A whole footprint's ring is the footprint's own (not copied into `in_region`).
        let (ring, whole) = match &in_region[i] {
            InRegion::Whole => (Some(&convex[i].points[..]), true),
            InRegion::Convex(ring) => (Some(&ring[..]), false),
            _ => (None, false),
        };
        if let Some(ring) = ring {
            // `C_i ∩ Ω = C_i`: the lenses are the pieces; otherwise they are recomputed
            // within `C_i ∩ Ω`.
            let result = if whole {
                let pieces: Vec<(&ConvexPiece, PieceOwner)> =
                    blocking.iter().map(|o| (&*o.lens, o.own)).collect();
                difference_by_pieces(ring, &pieces, tol)
            } else {
                let rings: Vec<&[Coord<f64>]> =
                    blockers.iter().map(|&j| &convex[j].points[..]).collect();
                convex_difference(ring, &rings, tol)
            };
            return match result {
                Ok(cell) => cell,
                // `(C_i ∩ Ω) \ ∪ (C_i ∩ Ω ∩ C_j)`, smaller operands than the footprints.
                Err(pieces) => difference(&own_polygon(i), &union_all(pieces.iter())),
            };
        }
        let own = own_polygon(i);
        match blockers.as_slice() {
            [one] => difference(&own, &MultiPolygon::new(vec![polygon(*one)])),
            _ => {
                let others: Vec<Polygon<f64>> = blockers.iter().map(|&j| polygon(j)).collect();
                difference(&own, &union_all(others.iter()))
            }
        }
    };
    let (cells, cell_measures): (Vec<MultiPolygon<f64>>, Vec<f64>) = (0..n)
        .into_par_iter()
        .map(|i| {
            let c = cell(i);
            let m = density.integrate(&c);
            (c, m)
        })
        .unzip();

    let measure_in_region = |p: &CurvedPolygon| density.integrate(&region.intersect_convex(p, tol));
    let covered: Vec<f64> = (0..n)
        .into_par_iter()
        .map(|i| {
            if matches!(in_region[i], InRegion::Empty) {
                return 0.0;
            }
            let earlier: Vec<&Overlap> = overlaps[i].iter().filter(|o| o.other < i).collect();
            let own = own_measure(i);
            if earlier.is_empty() {
                return own;
            }
            // Two lenses `C_i ∩ C_a`, `C_i ∩ C_b` meet only within `C_a ∩ C_b`: not where `a` and
            // `b` were found not to overlap.
            let may_meet = |x: usize, y: usize| {
                let (a, b) = (earlier[x].other, earlier[y].other);
                overlaps[a].binary_search_by(|o| o.other.cmp(&b)).is_ok()
            };
            let earlier: Vec<&CurvedPolygon> = earlier.iter().map(|o| o.lens.polygon()).collect();
            let taken = union_measure_convex_among(
                &earlier,
                &may_meet,
                &measure_in_region,
                MAX_UNION_TERMS,
                tol,
            )
            .unwrap_or_else(|| {
                let lenses: Vec<Polygon<f64>> = earlier.iter().map(|l| l.to_polygon()).collect();
                let union = union_all(lenses.iter());
                density.integrate(&gvcover_geometry::boolean::intersection(
                    region.multi_polygon(),
                    &union,
                ))
            });
            (own - taken).max(0.0)
        })
        .collect();
    let region_measure = density.integrate_polygon(region.polygon());
    let neutral_measure = (region_measure - covered.iter().sum::<f64>()).max(0.0);

    let groups = tie_groups(&class, &overlaps);
    let ties: Vec<Tie> = groups
        .into_par_iter()
        .map(|group| {
            let mut pairs = Vec::new();
            for &i in &group {
                for o in &overlaps[i] {
                    if o.other > i && group.binary_search(&o.other).is_ok() {
                        pairs.extend(region.intersect_convex(o.lens.polygon(), tol).0);
                    }
                }
            }
            let c = class[group[0]];
            let higher: Vec<usize> = {
                let mut h: Vec<usize> = group
                    .iter()
                    .flat_map(|&i| overlaps[i].iter().map(|o| o.other))
                    .filter(|&j| class[j] < c)
                    .collect();
                h.sort_unstable();
                h.dedup();
                h
            };
            let covered = union_all(pairs.iter());
            let tie_region = if higher.is_empty() {
                covered
            } else {
                let higher: Vec<Polygon<f64>> = higher.iter().map(|&j| polygon(j)).collect();
                difference(&covered, &union_all(higher.iter()))
            };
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
        .collect::<Vec<Option<Tie>>>()
        .into_iter()
        .flatten()
        .collect();

    // `H = Σ_i f_i ∫_{W_i} φ + Σ_l f^l ∫_{W_c^l} φ` (Eq. 29), summed in index order.
    let h = cell_measures
        .iter()
        .zip(qualities)
        .map(|(m, f)| f * m)
        .chain(ties.iter().map(|t| t.quality * t.measure))
        .fold(0.0, |acc, x| acc + x);
    QualityPartition {
        cells,
        cell_measures,
        ties,
        class,
        neutral_measure,
        h,
    }
}

/// A footprint's bounding box `(min, max)` ([`CurvedPolygon::bounds`]), `None` when empty.
type Bounds = Option<(Coord<f64>, Coord<f64>)>;

/// `C_i ∩ Ω`.
enum InRegion {
    /// Empty.
    Empty,
    /// The whole (frame-clipped) footprint `C_i`, whose ring is the footprint's own.
    Whole,
    /// Convex (for a convex `Ω`) and smaller than `C_i`: its ring.
    Convex(Vec<Coord<f64>>),
    /// Otherwise (a non-convex `Ω`), from a boolean operation.
    General(MultiPolygon<f64>),
}

/// Another agent whose guaranteed footprint overlaps this one's (with positive area).
#[derive(Debug, Clone)]
struct Overlap {
    /// Its index.
    other: usize,
    /// The lens `C_i ∩ C_j` (one for both agents of the pair: its first operand is the footprint
    /// of the lower index).
    lens: Arc<ConvexPiece>,
    /// Which operand of the lens this agent's footprint is.
    own: PieceOwner,
}

/// For every agent, the agents whose footprints overlap its own, increasing, with the lens:
/// candidates whose bounding boxes meet (from `pairs`, [`crate::reuse`]), confirmed by exact
/// convex intersection (each pair once).
fn overlapping_pairs(
    convex: &[&CurvedPolygon],
    bounds: &[Bounds],
    tol: &Tolerance,
    pairs: &mut PairCache,
) -> Vec<Vec<Overlap>> {
    let n = convex.len();
    let boxes: Vec<Option<AABB<[f64; 2]>>> = bounds.iter().map(|&b| bounding_box(b)).collect();
    let candidates = pairs.pairs(&boxes);
    let later: Vec<Vec<Overlap>> = candidates
        .into_par_iter()
        .enumerate()
        .map(|(i, js)| {
            js.into_iter()
                .filter_map(|j| {
                    let lens = convex_piece(&convex[i].points, &convex[j].points, tol)?;
                    Some(Overlap {
                        other: j,
                        lens: Arc::new(lens),
                        own: PieceOwner::First,
                    })
                })
                .collect()
        })
        .collect();
    let mut all: Vec<Vec<Overlap>> = vec![Vec::new(); n];
    for (i, list) in later.iter().enumerate() {
        for o in list {
            all[o.other].push(Overlap {
                other: i,
                lens: Arc::clone(&o.lens),
                own: PieceOwner::Second,
            });
        }
    }
    for (i, list) in later.into_iter().enumerate() {
        // The entries from lower indices came first, in increasing order; these are all higher.
        all[i].extend(list);
    }
    all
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

/// Connected groups (two or more agents, increasing) of the same class whose footprints overlap.
fn tie_groups(class: &[usize], overlaps: &[Vec<Overlap>]) -> Vec<Vec<usize>> {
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
        for o in &overlaps[i] {
            let j = o.other;
            if j > i && class[j] == class[i] {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                parent[a.max(b)] = a.min(b);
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

/// Whether the bounding box `bounds` of a polygon `p` ([`CurvedPolygon::bounds`], `None` when
/// empty) lies in every half-plane of the convex region's edges, tested at the box corner
/// farthest along each outward normal (whose level is at least every vertex's, the products and
/// the sum being monotone in the coordinates): then [`Region::clip_convex`] would return `p`
/// unchanged, and need not visit its vertices once per edge.
fn box_inside_convex(region: &Region, bounds: Bounds) -> bool {
    let Some((lo, hi)) = bounds else {
        return false;
    };
    let outer = region.outer();
    let n = outer.len();
    (0..n).all(|k| match HalfPlane::left_of(outer[k], outer[(k + 1) % n]) {
        None => true,
        Some(h) => {
            let x = if h.normal.x >= 0.0 { hi.x } else { lo.x };
            let y = if h.normal.y >= 0.0 { hi.y } else { lo.y };
            h.normal.x * x + h.normal.y * y - h.offset <= 0.0
        }
    })
}

/// The R-tree box of a polygon's bounds ([`CurvedPolygon::bounds`], `None` when empty); `None`
/// when not finite.
fn bounding_box(bounds: Bounds) -> Option<AABB<[f64; 2]>> {
    let (min, max) = bounds?;
    (min.x.is_finite() && max.x.is_finite() && min.y.is_finite() && max.y.is_finite())
        .then(|| AABB::from_corners([min.x, min.y], [max.x, max.y]))
}
