//! The exact intersection of two convex polygons, and the measure of a union of convex polygons by
//! inclusion–exclusion.
//!
//! Written by hand: geo's boolean operations (i_overlay) would do the intersection, but they snap
//! to an integer grid and cost a sweep over both rings, and [`clip_convex`] by each of the second
//! polygon's edges costs a pass over the first polygon per edge: about `n · m` for two flattened
//! footprints of several hundred vertices, which dominated the quality partition. The convex case
//! needs neither. Here the second polygon's edges are taken in order; their outward normals turn
//! counter-clockwise, so the vertex of the first polygon farthest along the normal moves forward
//! around it (rotating calipers) and is found by walking on from the previous one. An edge whose
//! half-plane holds that vertex holds the whole polygon and costs nothing; an edge that cuts it
//! removes the run of vertices outside (contiguous, by convexity) and puts in the two crossings,
//! solved on the edges themselves as [`clip_convex`] solves them. The work is about `n + m` plus
//! a copy of the ring per cut.

use geo::Coord;

use crate::{CurvedPolygon, EdgeTag, HalfPlane, Tolerance, signed_area};

/// `p ∩ q` for two convex counter-clockwise rings (no repeated closing vertex), as a polygon with
/// straight edges (no curve tags).
///
/// Exact in the sense of [`clip_convex`](crate::clip_convex): every crossing is solved on the
/// edges themselves; vertices closer than [`Tolerance::merge_m`] are merged, and the result is
/// empty when it has no more area than [`Tolerance::sliver_m2`].
///
/// ```
/// use gvcover_geometry::{CurvedPolygon, Tolerance, convex_intersection};
/// use geo::Coord;
/// let a = CurvedPolygon::rectangle(Coord { x: 0.0, y: 0.0 }, Coord { x: 2.0, y: 2.0 });
/// let b = CurvedPolygon::rectangle(Coord { x: 1.0, y: 1.5 }, Coord { x: 3.0, y: 3.0 });
/// let both = convex_intersection(&a.points, &b.points, &Tolerance::for_extent(3.0));
/// assert!((both.area() - 0.5).abs() < 1e-15);
/// ```
pub fn convex_intersection(p: &[Coord<f64>], q: &[Coord<f64>], tol: &Tolerance) -> CurvedPolygon {
    let (Some((pmin, pmax)), Some((qmin, qmax))) = (ring_bounds(p), ring_bounds(q)) else {
        return CurvedPolygon::empty();
    };
    if p.len() < 3
        || q.len() < 3
        || pmax.x < qmin.x
        || qmax.x < pmin.x
        || pmax.y < qmin.y
        || qmax.y < pmin.y
    {
        return CurvedPolygon::empty();
    }
    let merge2 = tol.merge_m * tol.merge_m;
    let close = |a: Coord<f64>, b: Coord<f64>| {
        let d = b - a;
        d.x * d.x + d.y * d.y <= merge2
    };
    let mut ring: Vec<Coord<f64>> = p.to_vec();
    let mut next: Vec<Coord<f64>> = Vec::with_capacity(p.len() + 2);
    let m = q.len();
    // Index of the vertex farthest along the current normal; `None` until the first edge.
    let mut far: Option<usize> = None;
    for k in 0..m {
        let Some(h) = HalfPlane::left_of(q[k], q[(k + 1) % m]) else {
            continue;
        };
        let level = |c: Coord<f64>| h.normal.x * c.x + h.normal.y * c.y - h.offset;
        let n = ring.len();
        let mut f = match far {
            Some(f) => f,
            None => (0..n)
                .max_by(|&a, &b| level(ring[a]).total_cmp(&level(ring[b])))
                .unwrap_or(0),
        };
        for _ in 0..n {
            let g = (f + 1) % n;
            if level(ring[g]) > level(ring[f]) {
                f = g;
            } else {
                break;
            }
        }
        far = Some(f);
        if !(level(ring[f]) > 0.0) {
            if level(ring[f]).is_nan() {
                return CurvedPolygon::empty();
            }
            continue;
        }
        // The run of outside vertices around `f`, from `s` to `e` (cyclic).
        let (mut s, mut e, mut run) = (f, f, 1);
        while run < n && level(ring[(s + n - 1) % n]) > 0.0 {
            s = (s + n - 1) % n;
            run += 1;
        }
        while run < n && level(ring[(e + 1) % n]) > 0.0 {
            e = (e + 1) % n;
            run += 1;
        }
        if run == n {
            return CurvedPolygon::empty();
        }
        let (before, after) = (ring[(s + n - 1) % n], ring[(e + 1) % n]);
        let crossing = |a: Coord<f64>, b: Coord<f64>| {
            let (la, lb) = (level(a), level(b));
            let t = (la / (la - lb)).clamp(0.0, 1.0);
            Coord {
                x: a.x + t * (b.x - a.x),
                y: a.y + t * (b.y - a.y),
            }
        };
        let entry_out = crossing(before, ring[s]);
        let exit_out = crossing(ring[e], after);
        // The inside vertices from `after` to `before`, then the two crossings.
        next.clear();
        let kept = n - run;
        let start = (e + 1) % n;
        if start + kept <= n {
            next.extend_from_slice(&ring[start..start + kept]);
        } else {
            next.extend_from_slice(&ring[start..]);
            next.extend_from_slice(&ring[..kept - (n - start)]);
        }
        if next.last().is_none_or(|&l| !close(l, entry_out)) {
            next.push(entry_out);
        }
        if next.last().is_none_or(|&l| !close(l, exit_out)) && !close(next[0], exit_out) {
            next.push(exit_out);
        }
        std::mem::swap(&mut ring, &mut next);
        if ring.len() < 3 {
            return CurvedPolygon::empty();
        }
        // The farthest vertex along the next normal is the exit crossing or after it.
        far = Some(ring.len() - 1);
    }
    if ring.len() < 3 || signed_area(&ring) <= tol.sliver_m2 {
        return CurvedPolygon::empty();
    }
    let edges = vec![EdgeTag::STRAIGHT; ring.len()];
    CurvedPolygon {
        points: ring,
        edges,
    }
}

/// `∫ φ` over the union of convex polygons, by inclusion–exclusion: `Σ μ(P_a) − Σ μ(P_a ∩ P_b) +
/// …`, every intersection computed exactly with [`convex_intersection`] and measured by `measure`.
/// A branch stops at the first empty intersection (its supersets are empty too), so sparse
/// overlaps cost few terms. `None` when more than `max_terms` non-empty terms would be needed (the
/// caller then takes another method).
pub fn union_measure_convex(
    pieces: &[&CurvedPolygon],
    measure: &impl Fn(&CurvedPolygon) -> f64,
    max_terms: usize,
    tol: &Tolerance,
) -> Option<f64> {
    struct Search<'a, F> {
        pieces: &'a [&'a CurvedPolygon],
        measure: &'a F,
        tol: &'a Tolerance,
        terms: usize,
        max_terms: usize,
    }
    impl<F: Fn(&CurvedPolygon) -> f64> Search<'_, F> {
        /// `Σ` over the non-empty intersections of `current` with subsets of `pieces[start..]`
        /// (at least one), each with the sign `sign` times `(−1)^(size − 1)`.
        fn below(&mut self, current: &CurvedPolygon, start: usize, sign: f64) -> Option<f64> {
            let mut total = 0.0;
            for k in start..self.pieces.len() {
                let next = convex_intersection(&current.points, &self.pieces[k].points, self.tol);
                if next.is_empty() {
                    continue;
                }
                self.terms += 1;
                if self.terms > self.max_terms {
                    return None;
                }
                total += sign * (self.measure)(&next);
                total += self.below(&next, k + 1, -sign)?;
            }
            Some(total)
        }
    }
    let mut search = Search {
        pieces,
        measure,
        tol,
        terms: 0,
        max_terms,
    };
    let mut total = 0.0;
    for (k, p) in pieces.iter().enumerate() {
        if p.is_empty() {
            continue;
        }
        search.terms += 1;
        if search.terms > max_terms {
            return None;
        }
        total += measure(p);
        total += search.below(p, k + 1, -1.0)?;
    }
    Some(total)
}

fn ring_bounds(ring: &[Coord<f64>]) -> Option<(Coord<f64>, Coord<f64>)> {
    let first = *ring.first()?;
    let (mut lo, mut hi) = (first, first);
    for p in ring {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boolean::{intersection, multi_area, union_all};
    use crate::{CurveId, Ellipse, clip_convex};
    use geo::MultiPolygon;

    fn ellipse(x: f64, y: f64, a: f64, b: f64, angle: f64, tol: &Tolerance) -> CurvedPolygon {
        CurvedPolygon::from_region(&Ellipse::new(Coord { x, y }, a, b, angle), CurveId(0), tol)
    }

    /// The walk gives the polygon that clipping by every edge gives, and its area agrees with the boolean
    /// intersection.
    #[test]
    fn matches_clipping_by_every_edge_and_the_boolean_intersection() {
        let tol = Tolerance::for_extent(4.0);
        let a = ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol);
        for (x, y, angle) in [
            (1.2, 0.3, 1.0),
            (0.1, 0.0, 0.0),
            (-1.5, 0.5, 2.0),
            (3.0, 0.0, 0.0),
        ] {
            let b = ellipse(x, y, 0.8, 0.5, angle, &tol);
            let got = convex_intersection(&a.points, &b.points, &tol);
            let mut full = a.clone();
            let n = b.points.len();
            for k in 0..n {
                if let Some(h) = HalfPlane::left_of(b.points[k], b.points[(k + 1) % n]) {
                    full = clip_convex(&full, &h, CurveId(1), &tol);
                }
            }
            assert_eq!(got.is_empty(), full.is_empty(), "at ({x}, {y})");
            assert!(
                (got.area() - full.area()).abs() <= 1e-12 * a.area(),
                "at ({x}, {y}): {} vs {}",
                got.area(),
                full.area()
            );
            let reference = multi_area(&intersection(
                &MultiPolygon::new(vec![a.to_polygon()]),
                &MultiPolygon::new(vec![b.to_polygon()]),
            ));
            assert!(
                (got.area() - reference).abs() <= 1e-8 * a.area(),
                "{} vs {reference}",
                got.area()
            );
        }
    }

    /// Random pairs of flattened ellipses and polygons, including identical, nested, disjoint and
    /// nearly tangent ones: the walk and clipping by every edge give the same area.
    #[test]
    fn random_pairs_match_clipping_by_every_edge() {
        let tol = Tolerance::for_extent(4.0);
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..400 {
            let a = ellipse(
                u(-0.5, 0.5),
                u(-0.5, 0.5),
                u(0.1, 1.0),
                u(0.05, 1.0),
                u(0.0, 3.2),
                &tol,
            );
            let b = match case % 4 {
                0 => a.clone(),
                1 => ellipse(
                    u(-0.5, 0.5),
                    u(-0.5, 0.5),
                    u(0.01, 0.3),
                    u(0.01, 0.3),
                    u(0.0, 3.2),
                    &tol,
                ),
                2 => CurvedPolygon::rectangle(
                    Coord {
                        x: u(-1.5, 0.0),
                        y: u(-1.5, 0.0),
                    },
                    Coord {
                        x: u(0.0, 1.5),
                        y: u(0.0, 1.5),
                    },
                ),
                _ => ellipse(
                    u(-1.5, 1.5),
                    u(-1.5, 1.5),
                    u(0.1, 1.0),
                    u(0.05, 1.0),
                    u(0.0, 3.2),
                    &tol,
                ),
            };
            for (p, q) in [(&a, &b), (&b, &a)] {
                let got = convex_intersection(&p.points, &q.points, &tol);
                let mut full = p.clone();
                let n = q.points.len();
                for k in 0..n {
                    if let Some(h) = HalfPlane::left_of(q.points[k], q.points[(k + 1) % n]) {
                        full = clip_convex(&full, &h, CurveId(1), &tol);
                    }
                }
                let scale = p.area().min(q.area());
                assert!(
                    (got.area() - full.area()).abs() <= 1e-12 * scale,
                    "case {case}: {} vs {}",
                    got.area(),
                    full.area()
                );
                assert!(signed_area(&got.points) >= 0.0, "case {case}: clockwise");
            }
        }
    }

    /// Inclusion–exclusion agrees with the boolean union, and gives up beyond its term budget.
    #[test]
    fn union_measure_matches_the_boolean_union() {
        let tol = Tolerance::for_extent(4.0);
        let pieces = [
            ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol),
            ellipse(0.8, 0.2, 0.7, 0.5, 1.2, &tol),
            ellipse(0.3, -0.4, 0.6, 0.6, 0.0, &tol),
            ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol), // a duplicate
            ellipse(3.0, 3.0, 0.5, 0.2, 0.0, &tol), // disjoint
        ];
        let refs: Vec<&CurvedPolygon> = pieces.iter().collect();
        let got = union_measure_convex(&refs, &|p: &CurvedPolygon| p.area(), 1000, &tol)
            .unwrap_or(f64::NAN);
        let polys: Vec<_> = pieces.iter().map(CurvedPolygon::to_polygon).collect();
        let reference = multi_area(&union_all(polys.iter()));
        assert!(
            (got - reference).abs() <= 1e-8 * reference,
            "{got} vs {reference}"
        );
        assert_eq!(
            union_measure_convex(&refs, &|p: &CurvedPolygon| p.area(), 5, &tol),
            None
        );
    }
}
