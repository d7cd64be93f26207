//! The buffered cell of one agent: the convex set of centres that keep its uncertainty disk on its
//! side of every neighbour, and the projection of a move onto it (parry2d's `ConvexPolygon`).
//!
//! Each constraint is a half-plane `(x − p) · n ≤ offset` on the agent's centre `x`, with `p` its
//! position at the start of the step and `offset ≥ 0`, so `p` itself is always in the cell and,
//! the cell being convex, so is the whole straight move from `p` to any point of it.

use gvcover_geometry::Coord;
use parry2d_f64::math::Vector;
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::ConvexPolygon;

/// One constraint `(x − p) · normal ≤ offset_m` of a [`BufferedCell`] (`normal` a unit vector).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// Unit normal, pointing out of the allowed side (toward the neighbour).
    pub normal: Coord<f64>,
    /// How far `x` may go along `normal` from `p`, metres; non-negative.
    pub offset_m: f64,
}

impl HalfPlane {
    /// `(x − p) · normal` for `y = x − p`.
    fn along(&self, y: Vector) -> f64 {
        y.x * self.normal.x + y.y * self.normal.y
    }
}

/// The half-planes of one agent around its position `p`, and their intersection with a square
/// around `p` as a parry convex polygon (module docs).
#[derive(Debug, Clone)]
pub struct BufferedCell {
    origin: Coord<f64>,
    constraints: Vec<HalfPlane>,
    /// The cell within `reach_m` of `p`, in coordinates relative to `p`; `None` when it has no
    /// interior (the agent is pinned between neighbours).
    polygon: Option<ConvexPolygon>,
}

impl BufferedCell {
    /// The cell of the agent at `origin` with `constraints`, built within a square of half-side
    /// `reach_m` around it: projections of points within `reach_m / 2` of `origin` are exact.
    pub fn new(origin: Coord<f64>, constraints: Vec<HalfPlane>, reach_m: f64) -> Self {
        let r = reach_m.max(f64::MIN_POSITIVE);
        let mut ring = vec![
            Vector::new(-r, -r),
            Vector::new(r, -r),
            Vector::new(r, r),
            Vector::new(-r, r),
        ];
        for h in &constraints {
            ring = clip(&ring, h);
            if ring.len() < 3 {
                break;
            }
        }
        let polygon = if ring.len() >= 3 {
            ConvexPolygon::from_convex_polyline(ring)
        } else {
            None
        };
        Self {
            origin,
            constraints,
            polygon,
        }
    }

    /// Whether `x` satisfies every constraint.
    pub fn contains(&self, x: Coord<f64>) -> bool {
        let y = Vector::new(x.x - self.origin.x, x.y - self.origin.y);
        self.constraints.iter().all(|h| h.along(y) <= h.offset_m)
    }

    /// The point of the cell nearest to `target` (`target` itself when the cell holds it; the
    /// origin when the cell has no interior). The result satisfies every constraint exactly as
    /// [`contains`](Self::contains) evaluates them: parry's projection is pulled back toward the
    /// origin by the few ulps it may lie outside.
    pub fn project(&self, target: Coord<f64>) -> Coord<f64> {
        if self.contains(target) {
            return target;
        }
        let Some(polygon) = &self.polygon else {
            return self.origin;
        };
        let y = Vector::new(target.x - self.origin.x, target.y - self.origin.y);
        let mut p = polygon.project_local_point(y, true).point;
        // Rounding: scale the projection toward the origin until every constraint holds.
        let mut scale: f64 = 1.0;
        for h in &self.constraints {
            let t = h.along(p);
            if t > h.offset_m {
                scale = scale.min(if t > 0.0 { h.offset_m / t } else { 0.0 });
            }
        }
        if scale < 1.0 {
            p *= scale.max(0.0);
            if !self.constraints.iter().all(|h| h.along(p) <= h.offset_m) {
                p = Vector::ZERO;
            }
        }
        Coord {
            x: self.origin.x + p.x,
            y: self.origin.y + p.y,
        }
    }
}

/// The convex ring `ring` cut by the half-plane `along(y) ≤ offset` (Sutherland–Hodgman).
fn clip(ring: &[Vector], h: &HalfPlane) -> Vec<Vector> {
    let n = ring.len();
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        let (fa, fb) = (h.along(a) - h.offset_m, h.along(b) - h.offset_m);
        if fa <= 0.0 {
            out.push(a);
        }
        if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
            let s = fa / (fa - fb);
            out.push(a + (b - a) * s);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn a_point_outside_one_half_plane_is_projected_onto_its_line() {
        let cell = BufferedCell::new(
            c(1.0, 1.0),
            vec![HalfPlane {
                normal: c(1.0, 0.0),
                offset_m: 0.5,
            }],
            10.0,
        );
        let p = cell.project(c(3.0, 2.0));
        assert!(
            (p.x - 1.5).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12,
            "{p:?}"
        );
        assert_eq!(cell.project(c(1.2, 0.0)), c(1.2, 0.0));
    }

    #[test]
    fn a_pinned_agent_stays() {
        let cell = BufferedCell::new(
            c(0.0, 0.0),
            vec![
                HalfPlane {
                    normal: c(1.0, 0.0),
                    offset_m: 0.0,
                },
                HalfPlane {
                    normal: c(-1.0, 0.0),
                    offset_m: 0.0,
                },
            ],
            4.0,
        );
        assert_eq!(cell.project(c(1.0, 0.3)), c(0.0, 0.0));
    }

    #[test]
    fn a_corner_projection_satisfies_both_constraints() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let cell = BufferedCell::new(
            c(100.0, -50.0),
            vec![
                HalfPlane {
                    normal: c(1.0, 0.0),
                    offset_m: 0.1,
                },
                HalfPlane {
                    normal: c(s, s),
                    offset_m: 0.05,
                },
            ],
            8.0,
        );
        let p = cell.project(c(102.0, -49.0));
        assert!(cell.contains(p));
        assert!((p.x - 100.1).abs() < 1e-9, "{p:?}");
    }
}
