//! Polygonal regions of interest (`Ω`): an outer ring with optional holes, validated.

use geo::{BooleanOps, Coord, LineString, MultiPolygon, Polygon};
use thiserror::Error;

use crate::clip::{CurveId, CurvedPolygon, clip_convex, clip_convex_if_cut, signed_area};
use crate::{HalfPlane, Tolerance};

/// The curve id of polygon edges that lie on the region's boundary.
pub const REGION_EDGE: CurveId = CurveId(u32::MAX - 1);
use crate::predicates::{orient2d, segments_intersect};

/// A problem with a region's rings. Rings are numbered `0` for the outer ring and `k + 1` for hole
/// `k`; vertices are numbered from `0` in the order given.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RegionError {
    /// A coordinate is NaN or infinite. Remedy: give finite numbers.
    #[error("{ring}: vertex {vertex} is not a finite point")]
    NonFinite {
        /// Which ring.
        ring: RingName,
        /// Which vertex.
        vertex: usize,
    },
    /// Fewer than three distinct vertices. Remedy: a ring needs at least three corners.
    #[error("{ring}: has {distinct} distinct vertices, at least 3 are needed")]
    TooFewVertices {
        /// Which ring.
        ring: RingName,
        /// How many distinct vertices it has.
        distinct: usize,
    },
    /// The ring encloses no area (its vertices are collinear). Remedy: check the coordinates.
    #[error("{ring}: encloses zero area")]
    ZeroArea {
        /// Which ring.
        ring: RingName,
    },
    /// Two edges of one ring cross or touch away from their shared vertex. Remedy: list the
    /// vertices in boundary order, without loops.
    #[error(
        "{ring}: edge {first} (from vertex {first}) and edge {second} intersect; the ring must not cross itself"
    )]
    SelfIntersecting {
        /// Which ring.
        ring: RingName,
        /// Index of the first edge (it starts at this vertex).
        first: usize,
        /// Index of the second edge.
        second: usize,
    },
    /// A hole is not strictly inside the outer ring. Remedy: holes must lie inside the outer ring
    /// without touching it.
    #[error("{ring}: is not strictly inside the outer ring")]
    HoleOutside {
        /// Which hole.
        ring: RingName,
    },
    /// Two holes overlap or touch. Remedy: merge them into one hole.
    #[error("{first} and {second} overlap or touch")]
    HolesOverlap {
        /// One hole.
        first: RingName,
        /// The other.
        second: RingName,
    },
}

/// Names a ring in messages: `outer ring` or `hole k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RingName {
    /// The outer boundary.
    Outer,
    /// Hole number `k` (from 0).
    Hole(usize),
}

impl std::fmt::Display for RingName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RingName::Outer => write!(f, "outer ring"),
            RingName::Hole(k) => write!(f, "hole {k}"),
        }
    }
}

/// A valid region: a simple outer ring (counter-clockwise) with simple, disjoint holes
/// (clockwise) strictly inside it.
///
/// ```
/// use gvcover_geometry::{Coord, Region};
/// let c = |x, y| Coord { x, y };
/// let square = Region::new(vec![c(0.0, 0.0), c(6.0, 0.0), c(6.0, 6.0), c(0.0, 6.0)], vec![]).unwrap();
/// assert_eq!(square.area(), 36.0);
/// assert!(square.is_convex());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    polygon: Polygon<f64>,
    multi: MultiPolygon<f64>,
    convex: bool,
    min: Coord<f64>,
    max: Coord<f64>,
}

/// A polygon clipped to the frame of [`Region::frame_clip`], with its bounding box
/// ([`CurvedPolygon::bounds`]).
pub type FrameClipped = (CurvedPolygon, Option<(Coord<f64>, Coord<f64>)>);

/// [`Region::frame_clip_if_cut`]'s result: the clipped polygon, `None` when the input passes
/// unchanged, and the result's bounding box.
pub type FrameClippedIfCut = (Option<CurvedPolygon>, Option<(Coord<f64>, Coord<f64>)>);

impl Region {
    /// Validates and normalises the rings (either orientation, closing vertex optional).
    ///
    /// Returns the first problem found; [`Region::problems`] lists them all.
    pub fn new(outer: Vec<Coord<f64>>, holes: Vec<Vec<Coord<f64>>>) -> Result<Self, RegionError> {
        if let Some(e) = Self::problems(&outer, &holes).into_iter().next() {
            return Err(e);
        }
        let mut outer = clean_ring(&outer);
        if signed_area(&outer) < 0.0 {
            outer.reverse();
        }
        let holes: Vec<Vec<Coord<f64>>> = holes
            .iter()
            .map(|h| {
                let mut h = clean_ring(h);
                if signed_area(&h) > 0.0 {
                    h.reverse();
                }
                h
            })
            .collect();
        let convex = holes.is_empty() && is_convex_ring(&outer);
        let (mut min, mut max) = (outer[0], outer[0]);
        for p in &outer {
            min.x = min.x.min(p.x);
            min.y = min.y.min(p.y);
            max.x = max.x.max(p.x);
            max.y = max.y.max(p.y);
        }
        let close = |mut r: Vec<Coord<f64>>| {
            r.push(r[0]);
            LineString::new(r)
        };
        let polygon = Polygon::new(close(outer), holes.into_iter().map(close).collect());
        let multi = MultiPolygon::new(vec![polygon.clone()]);
        Ok(Self {
            polygon,
            multi,
            convex,
            min,
            max,
        })
    }

    /// The axis-aligned rectangle with corners `min` and `max` (metres), without holes.
    ///
    /// Errors unless both corners are finite and `min < max` in both coordinates.
    ///
    /// ```
    /// use gvcover_geometry::Region;
    /// let field = Region::rect([0.0, 0.0], [6.0, 4.0]).unwrap();
    /// assert_eq!(field.area(), 24.0);
    /// assert!(field.is_convex());
    /// assert!(Region::rect([0.0, 0.0], [0.0, 4.0]).is_err());
    /// ```
    pub fn rect(min: [f64; 2], max: [f64; 2]) -> Result<Self, RegionError> {
        let ([x0, y0], [x1, y1]) = (min, max);
        Self::new(
            vec![
                Coord { x: x0, y: y0 },
                Coord { x: x1, y: y0 },
                Coord { x: x1, y: y1 },
                Coord { x: x0, y: y1 },
            ],
            vec![],
        )
    }

    /// A region from rings given as `[x, y]` pairs (metres), as a scenario file gives them: the
    /// outer ring and the holes, in either orientation, the closing vertex optional.
    ///
    /// ```
    /// use gvcover_geometry::Region;
    /// // An L-shaped region with a square hole.
    /// let l = Region::from_rings(
    ///     &[[0.0, 0.0], [6.0, 0.0], [6.0, 3.0], [3.0, 3.0], [3.0, 6.0], [0.0, 6.0]],
    ///     &[&[[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]],
    /// )
    /// .unwrap();
    /// assert_eq!(l.area(), 27.0 - 1.0);
    /// assert!(!l.is_convex());
    /// ```
    pub fn from_rings(outer: &[[f64; 2]], holes: &[&[[f64; 2]]]) -> Result<Self, RegionError> {
        let ring = |r: &[[f64; 2]]| r.iter().map(|&[x, y]| Coord { x, y }).collect();
        Self::new(ring(outer), holes.iter().map(|h| ring(h)).collect())
    }

    /// Every problem with the rings, in ring order (empty for a valid region).
    pub fn problems(outer: &[Coord<f64>], holes: &[Vec<Coord<f64>>]) -> Vec<RegionError> {
        let mut errors = Vec::new();
        let mut good = Vec::new();
        for (k, ring) in std::iter::once(outer)
            .chain(holes.iter().map(Vec::as_slice))
            .enumerate()
        {
            let name = if k == 0 {
                RingName::Outer
            } else {
                RingName::Hole(k - 1)
            };
            match ring_problems(ring, name) {
                Ok(clean) => good.push((name, clean)),
                Err(mut e) => errors.append(&mut e),
            }
        }
        let Some((RingName::Outer, outer_ring)) = good.first().cloned() else {
            return errors;
        };
        let hole_rings: Vec<_> = good.iter().skip(1).cloned().collect();
        for (name, h) in &hole_rings {
            let inside =
                h.iter().all(|&p| strictly_inside(&outer_ring, p)) && !rings_touch(&outer_ring, h);
            if !inside {
                errors.push(RegionError::HoleOutside { ring: *name });
            }
        }
        for (i, (ni, hi)) in hole_rings.iter().enumerate() {
            for (nj, hj) in hole_rings.iter().skip(i + 1) {
                if rings_touch(hi, hj) || strictly_inside(hi, hj[0]) || strictly_inside(hj, hi[0]) {
                    errors.push(RegionError::HolesOverlap {
                        first: *ni,
                        second: *nj,
                    });
                }
            }
        }
        errors
    }

    /// The region as a `geo` polygon (outer ring counter-clockwise, holes clockwise, rings closed).
    pub fn polygon(&self) -> &Polygon<f64> {
        &self.polygon
    }

    /// The region as a one-part multipolygon, the form boolean operations take.
    pub fn multi_polygon(&self) -> &MultiPolygon<f64> {
        &self.multi
    }

    /// The outer ring without its closing vertex, counter-clockwise.
    pub fn outer(&self) -> &[Coord<f64>] {
        let r = &self.polygon.exterior().0;
        &r[..r.len() - 1]
    }

    /// Whether the region is convex and holds the bounding box of `poly` (then it holds `poly`:
    /// no clipping by `Ω` is needed); `false` for an empty polygon or a non-convex region.
    pub fn convex_holds_box_of(&self, poly: &CurvedPolygon) -> bool {
        self.convex
            && poly.bounds().is_some_and(|(min, max)| {
                [
                    min,
                    Coord { x: max.x, y: min.y },
                    max,
                    Coord { x: min.x, y: max.y },
                ]
                .into_iter()
                .all(|p| crate::point_in_convex(self.outer(), p))
            })
    }

    /// Whether the region is convex (a convex outer ring and no holes).
    pub fn is_convex(&self) -> bool {
        self.convex
    }

    /// Area in square metres.
    pub fn area(&self) -> f64 {
        let mut a = signed_area(self.outer());
        for h in self.polygon.interiors() {
            a += signed_area(&h.0[..h.0.len() - 1]);
        }
        a
    }

    /// The bounding box `(min, max)`.
    pub fn bounds(&self) -> (Coord<f64>, Coord<f64>) {
        (self.min, self.max)
    }

    /// The diagonal of the bounding box: the length that scales every tolerance.
    pub fn extent(&self) -> f64 {
        (self.max.x - self.min.x).hypot(self.max.y - self.min.y)
    }

    /// Whether `p` lies in the closed region (boundary included).
    pub fn contains(&self, p: Coord<f64>) -> bool {
        if p.x < self.min.x || p.x > self.max.x || p.y < self.min.y || p.y > self.max.y {
            return false;
        }
        let outer = &self.polygon.exterior().0;
        if !in_closed_ring(outer, p) {
            return false;
        }
        self.polygon
            .interiors()
            .iter()
            .all(|h| !in_open_ring(&h.0, p))
    }

    /// `poly ∩ Ω` for any polygon (a boolean operation).
    pub fn intersect(&self, poly: &Polygon<f64>) -> MultiPolygon<f64> {
        if !crate::boolean::is_finite(poly) {
            return MultiPolygon::new(vec![]);
        }
        crate::boolean::sanitize(self.polygon.intersection(poly))
    }

    /// `poly ∩ Ω` for a convex polygon: exact clipping by the edges of a convex region, a boolean
    /// operation otherwise. Polygons wholly inside the region's outer ring are returned as they are
    /// when the region has no holes.
    pub fn intersect_convex(&self, poly: &CurvedPolygon, tol: &Tolerance) -> MultiPolygon<f64> {
        if poly.is_empty() {
            return MultiPolygon::new(vec![]);
        }
        if self.convex {
            // A convex Ω that holds the polygon's bounding box holds the polygon: no clipping.
            if self.convex_holds_box_of(poly) {
                return MultiPolygon::new(vec![poly.to_polygon()]);
            }
            let clipped = self.clip_convex(poly, tol);
            return if clipped.is_empty() {
                MultiPolygon::new(vec![])
            } else {
                MultiPolygon::new(vec![clipped.to_polygon()])
            };
        }
        if let Some((min, max)) = poly.bounds()
            && (max.x < self.min.x
                || min.x > self.max.x
                || max.y < self.min.y
                || min.y > self.max.y)
        {
            return MultiPolygon::new(vec![]);
        }
        self.intersect(&self.frame_clip(poly, tol).to_polygon())
    }

    /// A convex `poly` clipped exactly to Ω's bounding box grown by the extent on every side, so
    /// `frame_clip(poly) ∩ Ω = poly ∩ Ω`. Boolean operations snap to a grid that scales with their
    /// operands' extent; clipping first keeps that grid at Ω's scale when `poly` is much larger
    /// than Ω (a footprint of 1e6 m over a corridor 1e-3 m wide). The margin is wide so that
    /// polygons of Ω's own size, the usual case, pass unchanged and results do not move.
    pub fn frame_clip(&self, poly: &CurvedPolygon, tol: &Tolerance) -> CurvedPolygon {
        if self.in_frame(poly.bounds()) {
            return poly.clone();
        }
        self.clip_to_frame(poly, tol)
    }

    /// [`Region::frame_clip`] of an owned polygon, which is returned as it is (not copied) when
    /// it lies in the frame, the usual case, with the result's bounding box
    /// ([`CurvedPolygon::bounds`]).
    pub fn frame_clip_with_bounds(&self, poly: CurvedPolygon, tol: &Tolerance) -> FrameClipped {
        let (clipped, bounds) = self.frame_clip_if_cut(&poly, tol);
        (clipped.unwrap_or(poly), bounds)
    }

    /// [`Region::frame_clip_with_bounds`] of a borrowed polygon: `None` (nothing to copy) when it
    /// lies in the frame, the clipped polygon otherwise, and the result's bounding box.
    pub fn frame_clip_if_cut(&self, poly: &CurvedPolygon, tol: &Tolerance) -> FrameClippedIfCut {
        let bounds = poly.bounds();
        if self.in_frame(bounds) {
            return (None, bounds);
        }
        let clipped = self.clip_to_frame(poly, tol);
        let bounds = clipped.bounds();
        (Some(clipped), bounds)
    }

    /// Whether a polygon with bounding box `bounds` lies in the frame of [`Region::frame_clip`]
    /// (so that it passes unchanged).
    fn in_frame(&self, bounds: Option<(Coord<f64>, Coord<f64>)>) -> bool {
        bounds.is_some_and(|(min, max)| {
            min.x >= self.min.x - self.extent()
                && min.y >= self.min.y - self.extent()
                && max.x <= self.max.x + self.extent()
                && max.y <= self.max.y + self.extent()
        })
    }

    /// `poly` clipped by the four sides of the frame of [`Region::frame_clip`].
    fn clip_to_frame(&self, poly: &CurvedPolygon, tol: &Tolerance) -> CurvedPolygon {
        let pad = self.extent();
        let (lo, hi) = (
            Coord {
                x: self.min.x - pad,
                y: self.min.y - pad,
            },
            Coord {
                x: self.max.x + pad,
                y: self.max.y + pad,
            },
        );
        let corners = [
            lo,
            Coord { x: hi.x, y: lo.y },
            hi,
            Coord { x: lo.x, y: hi.y },
        ];
        let mut out = poly.clone();
        for k in 0..4 {
            if out.is_empty() {
                break;
            }
            if let Some(h) = HalfPlane::left_of(corners[k], corners[(k + 1) % 4]) {
                out = clip_convex(&out, &h, REGION_EDGE, tol);
            }
        }
        out
    }

    /// For a convex region: `poly ∩ Ω` by exact clipping, keeping edge tags (new edges on `∂Ω` are
    /// tagged [`REGION_EDGE`]). For a non-convex region: `poly` clipped by the convex hull of
    /// nothing, i.e. returned unchanged; use [`Region::intersect_convex`] instead.
    pub fn clip_convex(&self, poly: &CurvedPolygon, tol: &Tolerance) -> CurvedPolygon {
        if !self.convex {
            return poly.clone();
        }
        let outer = self.outer();
        let n = outer.len();
        let mut out = poly.clone();
        let mut levels = Vec::with_capacity(poly.points.len());
        for k in 0..n {
            if out.is_empty() {
                break;
            }
            if let Some(h) = HalfPlane::left_of(outer[k], outer[(k + 1) % n])
                && let Some(cut) = clip_convex_if_cut(&out, &h, REGION_EDGE, tol, &mut levels)
            {
                out = cut;
            }
        }
        out
    }
}

/// Removes a closing vertex and consecutive duplicates.
fn clean_ring(ring: &[Coord<f64>]) -> Vec<Coord<f64>> {
    let mut out: Vec<Coord<f64>> = Vec::with_capacity(ring.len());
    for &p in ring {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

fn ring_problems(ring: &[Coord<f64>], name: RingName) -> Result<Vec<Coord<f64>>, Vec<RegionError>> {
    if let Some(vertex) = ring
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(vec![RegionError::NonFinite { ring: name, vertex }]);
    }
    let clean = clean_ring(ring);
    let mut distinct = clean.clone();
    distinct.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    distinct.dedup();
    if distinct.len() < 3 {
        return Err(vec![RegionError::TooFewVertices {
            ring: name,
            distinct: distinct.len(),
        }]);
    }
    let n = clean.len();
    if (0..n).all(|k| orient2d(clean[0], clean[k], clean[(k + 1) % n]) == 0.0) {
        return Err(vec![RegionError::ZeroArea { ring: name }]);
    }
    let mut errors = Vec::new();
    'outer: for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (a0, a1) = (clean[i], clean[(i + 1) % n]);
            let (b0, b1) = (clean[j], clean[(j + 1) % n]);
            let hit = if adjacent {
                // Adjacent edges share one vertex; they may not overlap along a line.
                let (shared, p, q) = if j == i + 1 {
                    (a1, a0, b1)
                } else {
                    (a0, a1, b0)
                };
                orient2d(p, shared, q) == 0.0
                    && (p - shared).x * (q - shared).x + (p - shared).y * (q - shared).y > 0.0
            } else {
                segments_intersect(a0, a1, b0, b1)
            };
            if hit {
                errors.push(RegionError::SelfIntersecting {
                    ring: name,
                    first: i,
                    second: j,
                });
                break 'outer;
            }
        }
    }
    if errors.is_empty() {
        Ok(clean)
    } else {
        Err(errors)
    }
}

fn rings_touch(a: &[Coord<f64>], b: &[Coord<f64>]) -> bool {
    let (n, m) = (a.len(), b.len());
    (0..n).any(|i| (0..m).any(|j| segments_intersect(a[i], a[(i + 1) % n], b[j], b[(j + 1) % m])))
}

fn is_convex_ring(ring: &[Coord<f64>]) -> bool {
    let n = ring.len();
    (0..n).all(|k| orient2d(ring[k], ring[(k + 1) % n], ring[(k + 2) % n]) >= 0.0)
}

/// Winding number of a closed-or-open ring around `p` (non-zero inside), with exact orientation.
fn winding(ring: &[Coord<f64>], p: Coord<f64>) -> (i32, bool) {
    let n = ring.len();
    let mut w = 0;
    let mut on_boundary = false;
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        if a == b {
            continue;
        }
        let o = orient2d(a, b, p);
        if o == 0.0
            && p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y)
        {
            on_boundary = true;
        }
        if a.y <= p.y {
            if b.y > p.y && o > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && o < 0.0 {
            w -= 1;
        }
    }
    (w, on_boundary)
}

fn in_closed_ring(ring: &[Coord<f64>], p: Coord<f64>) -> bool {
    let (w, on) = winding(ring, p);
    on || w != 0
}

fn in_open_ring(ring: &[Coord<f64>], p: Coord<f64>) -> bool {
    let (w, on) = winding(ring, p);
    !on && w != 0
}

fn strictly_inside(ring: &[Coord<f64>], p: Coord<f64>) -> bool {
    in_open_ring(ring, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn bow_tie_is_self_intersecting() {
        let e = Region::new(
            vec![c(0.0, 0.0), c(1.0, 1.0), c(1.0, 0.0), c(0.0, 1.0)],
            vec![],
        )
        .unwrap_err();
        assert!(matches!(e, RegionError::SelfIntersecting { .. }), "{e}");
    }

    #[test]
    fn collinear_ring_has_zero_area() {
        let e = Region::new(vec![c(0.0, 0.0), c(1.0, 1.0), c(2.0, 2.0)], vec![]).unwrap_err();
        assert_eq!(
            e,
            RegionError::ZeroArea {
                ring: RingName::Outer
            }
        );
    }

    #[test]
    fn clockwise_ring_with_closing_vertex_is_normalised() {
        let r = Region::new(
            vec![
                c(0.0, 0.0),
                c(0.0, 2.0),
                c(3.0, 2.0),
                c(3.0, 0.0),
                c(0.0, 0.0),
            ],
            vec![],
        )
        .unwrap();
        assert_eq!(r.area(), 6.0);
        assert_eq!(r.outer().len(), 4);
    }

    #[test]
    fn holes_must_be_inside_and_disjoint() {
        let outer = vec![c(0.0, 0.0), c(10.0, 0.0), c(10.0, 10.0), c(0.0, 10.0)];
        let h1 = vec![c(1.0, 1.0), c(3.0, 1.0), c(3.0, 3.0), c(1.0, 3.0)];
        let h2 = vec![c(2.0, 2.0), c(4.0, 2.0), c(4.0, 4.0), c(2.0, 4.0)];
        let outside = vec![c(9.0, 9.0), c(11.0, 9.0), c(11.0, 11.0), c(9.0, 11.0)];
        let problems = Region::problems(&outer, &[h1.clone(), h2, outside]);
        assert_eq!(
            problems,
            vec![
                RegionError::HoleOutside {
                    ring: RingName::Hole(2)
                },
                RegionError::HolesOverlap {
                    first: RingName::Hole(0),
                    second: RingName::Hole(1)
                },
            ]
        );
        let r = Region::new(outer, vec![h1]).unwrap();
        assert_eq!(r.area(), 96.0);
        assert!(!r.contains(c(2.0, 2.0)));
        assert!(
            r.contains(c(1.0, 2.0)),
            "the hole's boundary belongs to the region"
        );
        assert!(r.contains(c(5.0, 5.0)));
        assert!(!r.is_convex());
    }
}
