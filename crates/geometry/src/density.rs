//! Importance densities `φ(q)` and their integrals over polygons and along polylines.

use std::sync::Arc;

use geo::{Coord, LineString, MultiPolygon, Polygon, TriangulateEarcut};
use thiserror::Error;

use crate::boolean::multi_area;
use crate::mixture::Mixture;
use crate::raster::{GridLines, Raster};

/// Why a density cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DensityError {
    /// A mean or covariance entry is NaN or infinite. Remedy: give finite numbers.
    #[error("the Gaussian's mean and covariance must be finite")]
    NonFinite,
    /// The covariance is not symmetric. Remedy: make `[[a, b], [b, c]]` symmetric.
    #[error("the covariance matrix must be symmetric, got off-diagonal entries {0} and {1}")]
    NotSymmetric(f64, f64),
    /// The covariance is not positive definite. Remedy: variances must be positive and
    /// `a c > b²`.
    #[error("the covariance matrix must be positive definite (determinant {det}, trace {trace})")]
    NotPositiveDefinite {
        /// Its determinant.
        det: f64,
        /// Its trace.
        trace: f64,
    },
}

/// A bivariate normal density (Eq. 28 of the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gaussian {
    /// Mean `μ`.
    pub mean: Coord<f64>,
    /// Covariance `Σ`, row-major.
    pub covariance: [[f64; 2]; 2],
    inverse: [[f64; 2]; 2],
    norm: f64,
}

impl Gaussian {
    /// A Gaussian with mean `mean` and covariance `covariance`, which must be symmetric positive
    /// definite.
    pub fn new(mean: Coord<f64>, covariance: [[f64; 2]; 2]) -> Result<Self, DensityError> {
        let [[a, b], [b2, c]] = covariance;
        if ![mean.x, mean.y, a, b, b2, c].iter().all(|v| v.is_finite()) {
            return Err(DensityError::NonFinite);
        }
        if (b - b2).abs() > 1e-12 * (a.abs() + c.abs()) {
            return Err(DensityError::NotSymmetric(b, b2));
        }
        let det = a * c - b * b;
        if !(a > 0.0 && c > 0.0 && det > 0.0) {
            return Err(DensityError::NotPositiveDefinite { det, trace: a + c });
        }
        let inverse = [[c / det, -b / det], [-b / det, a / det]];
        let norm = 1.0 / (2.0 * std::f64::consts::PI * det.sqrt());
        Ok(Self {
            mean,
            covariance,
            inverse,
            norm,
        })
    }

    /// `φ(p)`.
    pub fn value(&self, p: Coord<f64>) -> f64 {
        let (dx, dy) = (p.x - self.mean.x, p.y - self.mean.y);
        let m = &self.inverse;
        let q = dx * (m[0][0] * dx + m[0][1] * dy) + dy * (m[1][0] * dx + m[1][1] * dy);
        self.norm * (-0.5 * q).exp()
    }

    /// The largest value of the density, `1 / (2π sqrt|Σ|)`.
    pub fn peak(&self) -> f64 {
        self.norm
    }

    /// `p ↦ L⁻¹ (p − μ)` with `Σ = L Lᵀ` (Cholesky): the density becomes the standard normal,
    /// and integrals over a region keep their value (the Jacobian cancels the normalisation).
    fn whiten(&self, p: Coord<f64>) -> Coord<f64> {
        let [[a, b], [_, c]] = self.covariance;
        let l11 = a.sqrt();
        let l21 = b / l11;
        let l22 = (c - l21 * l21).sqrt();
        let x = (p.x - self.mean.x) / l11;
        Coord {
            x,
            y: (p.y - self.mean.y - l21 * x) / l22,
        }
    }

    /// `∫_P φ` over a polygon with holes, by Green's theorem.
    ///
    /// In whitened coordinates (`p ↦ L⁻¹ (p − μ)`, `φ` the standard normal `ψ(x) ψ(y)`),
    /// `∫∫_P ψ(x) ψ(y) dx dy = ∮_{∂P} M(x, y) dy` with `∂M/∂x = ψ(x) ψ(y)`: `M = Φ(x) ψ(y)`, or
    /// `M = −Φ(−x) ψ(y)` (they differ by a function of `y` alone, whose integral around a closed
    /// ring vanishes), whichever is smaller on the ring, so that rings far out in a tail keep
    /// their relative accuracy. `Φ` is the normal CDF through `erfc` ([`libm`], correctly rounded
    /// to about an ulp). Each edge is cut into pieces of at most [`GREEN_PIECE`] whitened units and
    /// integrated by five-point Gauss–Legendre; on such pieces the integrand is analytic and
    /// varies slowly, and the rule's error is below `1e-13` of the total mass (tests compare with
    /// the adaptive triangle quadrature). Each ring counts with the sign of its orientation, so
    /// the result does not depend on how the rings are oriented: outer rings add, holes subtract.
    ///
    /// Written by hand because no well-kept crate integrates a bivariate normal over a polygon.
    pub fn integrate_polygon(&self, poly: &Polygon<f64>) -> f64 {
        let ring = |r: &geo::LineString<f64>| {
            let pts: Vec<Coord<f64>> = r.0.iter().map(|&p| self.whiten(p)).collect();
            green_ring(&pts).abs()
        };
        let outer = ring(poly.exterior());
        let holes: f64 = poly.interiors().iter().map(ring).fold(0.0, |a, b| a + b);
        (outer - holes).max(0.0)
    }
}

/// Largest whitened length of one Gauss–Legendre piece in [`Gaussian::integrate_polygon`].
pub const GREEN_PIECE: f64 = 0.25;

/// Whitened `|y|` beyond which the standard normal density underflows to exactly `0.0`.
const NEGLIGIBLE_Y: f64 = 40.0;

/// The standard normal density.
fn std_normal_pdf(x: f64) -> f64 {
    const INV_SQRT_TAU: f64 = 0.398_942_280_401_432_7;
    INV_SQRT_TAU * (-0.5 * x * x).exp()
}

/// The standard normal CDF `Φ(x) = erfc(−x/√2)/2`.
fn std_normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x * std::f64::consts::FRAC_1_SQRT_2)
}

/// `∮ M dy` around the closed ring `pts` (whitened; the closing vertex may repeat the first),
/// with `M = Φ(x) ψ(y)` or `−Φ(−x) ψ(y)` chosen by the side of the ring's vertex mean.
fn green_ring(pts: &[Coord<f64>]) -> f64 {
    if pts.len() < 3 || pts.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return 0.0;
    }
    let mean_x = pts.iter().map(|p| p.x).fold(0.0, |a, b| a + b) / pts.len() as f64;
    let right = mean_x > 0.0;
    let m = |p: Coord<f64>| {
        let cdf = if right {
            -std_normal_cdf(-p.x)
        } else {
            std_normal_cdf(p.x)
        };
        cdf * std_normal_pdf(p.y)
    };
    let n = pts.len();
    let mut total = 0.0;
    for k in 0..n {
        let (a, b) = (pts[k], pts[(k + 1) % n]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        if dy == 0.0 {
            continue;
        }
        // Where |y| ≥ 40 (whitened), ψ(y) < e^-800 is exactly 0 in f64 and the edge adds exactly
        // nothing: skip it rather than cut it into pieces. Without this, a polygon much larger than
        // the Gaussian (a 1e6 m disk under σ = 0.1 m) took minutes.
        if (a.y >= NEGLIGIBLE_Y && b.y >= NEGLIGIBLE_Y)
            || (a.y <= -NEGLIGIBLE_Y && b.y <= -NEGLIGIBLE_Y)
        {
            continue;
        }
        let len = dx.hypot(dy);
        // Whole pieces, at least one; the cast is of a small positive whole number.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let pieces = (len / GREEN_PIECE).ceil().clamp(1.0, 1e6) as usize;
        let step = 1.0 / pieces as f64;
        let mut edge = 0.0;
        for j in 0..pieces {
            let s0 = j as f64 * step;
            edge += GAUSS5
                .iter()
                .map(|&(u, w)| {
                    let s = s0 + u * step;
                    w * m(Coord {
                        x: a.x + s * dx,
                        y: a.y + s * dy,
                    })
                })
                .fold(0.0, |a, b| a + b);
        }
        total += edge * step * dy;
    }
    total
}

/// The importance density over the region.
///
/// Cheap to clone: the mixture's and the raster's data are shared.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Density {
    /// `φ ≡ 1`: integrals are areas.
    #[default]
    Uniform,
    /// A normalised bivariate Gaussian.
    Gaussian(Gaussian),
    /// A weighted sum of Gaussians ([`Mixture`]): smooth, like a Gaussian.
    Mixture(Arc<Mixture>),
    /// A piecewise-constant grid ([`Raster`]), `0` outside it.
    Raster(Arc<Raster>),
}

/// Relative accuracy of the adaptive triangle quadrature
/// ([`Density::integrate_polygon_by_triangles`]), measured against `peak · area` of the polygon.
pub const QUADRATURE_REL_ACCURACY: f64 = 1e-10;

impl Density {
    /// A mixture density.
    pub fn mixture(m: Mixture) -> Self {
        Density::Mixture(Arc::new(m))
    }

    /// A raster density.
    pub fn raster(r: Raster) -> Self {
        Density::Raster(Arc::new(r))
    }

    /// `φ(p)`.
    pub fn value(&self, p: Coord<f64>) -> f64 {
        match self {
            Density::Uniform => 1.0,
            Density::Gaussian(g) => g.value(p),
            Density::Mixture(m) => m.value(p),
            Density::Raster(r) => r.value(p),
        }
    }

    /// An upper bound of `φ` over the plane: `1`, a Gaussian's peak, the sum of a mixture's
    /// weighted peaks, a raster's largest value.
    pub fn sup(&self) -> f64 {
        match self {
            Density::Uniform => 1.0,
            Density::Gaussian(g) => g.peak(),
            Density::Mixture(m) => m.peak_bound(),
            Density::Raster(r) => r.max(),
        }
    }

    /// `φ = step_factor · smooth_factor`, the first piecewise constant (a raster's value; `1`
    /// for the others), the second smooth (`1` for a raster). Boundary integrals
    /// `∫ w φ F ds` along curves put the first into their piecewise-constant weight `w`, whose
    /// switches are located exactly at the [`Density::grid_lines`], and the second into the
    /// smooth integrand, which quadrature integrates.
    pub fn step_factor(&self, p: Coord<f64>) -> f64 {
        match self {
            Density::Raster(r) => r.value(p),
            _ => 1.0,
        }
    }

    /// The smooth factor of `φ` ([`Density::step_factor`]).
    pub fn smooth_factor(&self, p: Coord<f64>) -> f64 {
        match self {
            Density::Raster(_) => 1.0,
            _ => self.value(p),
        }
    }

    /// The lines along which `φ` jumps, for a raster.
    pub fn grid_lines(&self) -> Option<GridLines> {
        match self {
            Density::Raster(r) => Some(*r.lines()),
            _ => None,
        }
    }

    /// Whether `φ` is constant (integrals are exact areas).
    pub fn is_uniform(&self) -> bool {
        matches!(self, Density::Uniform)
    }

    /// `∫_P φ` over a polygon with holes.
    ///
    /// Exact for a uniform density. For a Gaussian, by Green's theorem in whitened coordinates
    /// ([`Gaussian::integrate_polygon`]): a line integral along the rings with the normal CDF in
    /// closed form, accurate to about `1e-13` of `∫ φ` over the plane.
    ///
    /// ```
    /// use gvcover_geometry::{Coord, Density, Gaussian, Polygon, LineString};
    /// let g = Density::Gaussian(Gaussian::new(Coord { x: 0.0, y: 0.0 }, [[1.0, 0.0], [0.0, 1.0]]).unwrap());
    /// let big = Polygon::new(LineString::from(vec![(-9.0, -9.0), (9.0, -9.0), (9.0, 9.0), (-9.0, 9.0), (-9.0, -9.0)]), vec![]);
    /// assert!((g.integrate_polygon(&big) - 1.0).abs() < 1e-12);
    /// // The quarter plane x, y > 0 holds a quarter of the mass.
    /// let quarter = Polygon::new(LineString::from(vec![(0.0, 0.0), (9.0, 0.0), (9.0, 9.0), (0.0, 9.0), (0.0, 0.0)]), vec![]);
    /// assert!((g.integrate_polygon(&quarter) - 0.25).abs() < 1e-12);
    /// ```
    pub fn integrate_polygon(&self, poly: &Polygon<f64>) -> f64 {
        match self {
            Density::Uniform => multi_area(&MultiPolygon::new(vec![poly.clone()])),
            Density::Gaussian(g) => g.integrate_polygon(poly),
            Density::Mixture(m) => m.integrate_polygon(poly),
            Density::Raster(r) => r.integrate_polygon(poly),
        }
    }

    /// `∫_P φ` by triangle quadrature: the polygon is triangulated (earcut) and each triangle
    /// integrated with Radon's 7-point rule (degree 5), bisected adaptively (four sub-triangles)
    /// until the rule and its refinement agree to [`QUADRATURE_REL_ACCURACY`] of `peak · area`.
    ///
    /// Slower than [`Density::integrate_polygon`] and independent of it: the tests use it as the
    /// reference for the line-integral form. A raster, whose value jumps, is instead integrated
    /// by clipping every ring with every cell its box meets and summing value times area.
    pub fn integrate_polygon_by_triangles(&self, poly: &Polygon<f64>) -> f64 {
        let area = multi_area(&MultiPolygon::new(vec![poly.clone()]));
        let smooth = |value: &dyn Fn(Coord<f64>) -> f64, peak: f64| {
            if area <= 0.0 {
                return 0.0;
            }
            let eps = QUADRATURE_REL_ACCURACY * peak * area;
            poly.earcut_triangles_iter()
                .map(|t| {
                    let (a, b, c) = (t.v1(), t.v2(), t.v3());
                    let ta = 0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs();
                    adaptive_triangle(value, a, b, c, eps * ta / area, 0)
                })
                .fold(0.0, |a, b| a + b)
        };
        match self {
            Density::Uniform => area,
            Density::Gaussian(g) => smooth(&|p| g.value(p), g.peak()),
            Density::Mixture(m) => smooth(&|p| m.value(p), m.peak_bound()),
            Density::Raster(r) => raster_by_clipping(r, poly),
        }
    }

    /// `∫ φ` over a multipolygon.
    pub fn integrate(&self, mp: &MultiPolygon<f64>) -> f64 {
        match self {
            Density::Uniform => multi_area(mp),
            _ => {
                mp.0.iter()
                    .map(|p| self.integrate_polygon(p))
                    .fold(0.0, |a, b| a + b)
            }
        }
    }
}

const RADON_A: f64 = 0.101_286_507_323_456_34; // (6 − √15)/21
const RADON_B: f64 = 0.470_142_064_105_115_1; // (6 + √15)/21
const RADON_WA: f64 = 0.125_939_180_544_827_15; // (155 − √15)/1200
const RADON_WB: f64 = 0.132_394_152_788_506_2; // (155 + √15)/1200

/// `∫_P φ` for a raster by clipping each ring of `P` with each cell that its box meets
/// (Sutherland–Hodgman against the cell's four sides, which gives the exact area of a simple ring
/// inside a convex window even when the ring is not convex), value times area summed, holes
/// subtracted.
fn raster_by_clipping(r: &Raster, poly: &Polygon<f64>) -> f64 {
    let ring_mass = |ring: &LineString<f64>| {
        let pts: Vec<Coord<f64>> = ring.0.clone();
        let Some((min, max)) = crate::clip::ring_bounds(&pts) else {
            return 0.0;
        };
        let lines = r.lines();
        let (o, d) = (lines.origin, lines.cell);
        let index = |u: f64, o: f64, d: f64, n: usize| {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let k = ((u - o) / d).floor().clamp(0.0, n as f64) as usize;
            k
        };
        let (i0, i1) = (
            index(min.x, o.x, d.x, lines.columns),
            index(max.x, o.x, d.x, lines.columns),
        );
        let (j0, j1) = (
            index(min.y, o.y, d.y, lines.rows),
            index(max.y, o.y, d.y, lines.rows),
        );
        let mut total = 0.0;
        for j in j0..=j1.min(lines.rows.saturating_sub(1)) {
            for i in i0..=i1.min(lines.columns.saturating_sub(1)) {
                let v = r.values()[j * lines.columns + i];
                if v == 0.0 {
                    continue;
                }
                let lo = Coord {
                    x: o.x + d.x * i as f64,
                    y: o.y + d.y * j as f64,
                };
                let hi = Coord {
                    x: o.x + d.x * (i + 1) as f64,
                    y: o.y + d.y * (j + 1) as f64,
                };
                total += v * clipped_area(&pts, lo, hi);
            }
        }
        total
    };
    let outer = ring_mass(poly.exterior());
    let holes: f64 = poly
        .interiors()
        .iter()
        .map(ring_mass)
        .fold(0.0, |a, b| a + b);
    (outer - holes).max(0.0)
}

/// The unsigned area of a ring clipped to the box `[lo, hi]` (Sutherland–Hodgman).
fn clipped_area(ring: &[Coord<f64>], lo: Coord<f64>, hi: Coord<f64>) -> f64 {
    let mut pts = ring.to_vec();
    // (axis, bound, keep-below) for the four sides.
    for (axis_x, bound, below) in [
        (true, lo.x, false),
        (true, hi.x, true),
        (false, lo.y, false),
        (false, hi.y, true),
    ] {
        let inside = |p: &Coord<f64>| {
            let u = if axis_x { p.x } else { p.y };
            if below { u <= bound } else { u >= bound }
        };
        let mut out = Vec::with_capacity(pts.len() + 4);
        let n = pts.len();
        for k in 0..n {
            let (a, b) = (pts[k], pts[(k + 1) % n]);
            let (ia, ib) = (inside(&a), inside(&b));
            if ia {
                out.push(a);
            }
            if ia != ib {
                let (ua, ub) = if axis_x { (a.x, b.x) } else { (a.y, b.y) };
                let s = (bound - ua) / (ub - ua);
                let mut p = Coord {
                    x: a.x + s * (b.x - a.x),
                    y: a.y + s * (b.y - a.y),
                };
                if axis_x {
                    p.x = bound
                } else {
                    p.y = bound
                }
                out.push(p);
            }
        }
        pts = out;
        if pts.is_empty() {
            return 0.0;
        }
    }
    let n = pts.len();
    let twice: f64 = (0..n)
        .map(|k| {
            let (a, b) = (pts[k], pts[(k + 1) % n]);
            (a.x - lo.x) * (b.y - lo.y) - (b.x - lo.x) * (a.y - lo.y)
        })
        .fold(0.0, |a, b| a + b);
    0.5 * twice.abs()
}

/// Radon's 7-point degree-5 rule on the triangle `a, b, c`.
fn radon7(g: &dyn Fn(Coord<f64>) -> f64, a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> f64 {
    let area = 0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs();
    let at = |l0: f64, l1: f64, l2: f64| {
        g(Coord {
            x: l0 * a.x + l1 * b.x + l2 * c.x,
            y: l0 * a.y + l1 * b.y + l2 * c.y,
        })
    };
    let centre = at(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0);
    let (pa, pb) = (1.0 - 2.0 * RADON_A, 1.0 - 2.0 * RADON_B);
    let sa = at(RADON_A, RADON_A, pa) + at(RADON_A, pa, RADON_A) + at(pa, RADON_A, RADON_A);
    let sb = at(RADON_B, RADON_B, pb) + at(RADON_B, pb, RADON_B) + at(pb, RADON_B, RADON_B);
    area * (0.225 * centre + RADON_WA * sa + RADON_WB * sb)
}

fn adaptive_triangle(
    g: &dyn Fn(Coord<f64>) -> f64,
    a: Coord<f64>,
    b: Coord<f64>,
    c: Coord<f64>,
    eps: f64,
    depth: u32,
) -> f64 {
    let mid = |p: Coord<f64>, q: Coord<f64>| Coord {
        x: 0.5 * (p.x + q.x),
        y: 0.5 * (p.y + q.y),
    };
    let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
    let coarse = radon7(g, a, b, c);
    let parts = [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)];
    let fine: f64 = parts
        .iter()
        .map(|&(p, q, r)| radon7(g, p, q, r))
        .fold(0.0, |a, b| a + b);
    if (fine - coarse).abs() <= eps || depth >= 10 {
        return fine;
    }
    parts
        .iter()
        .map(|&(p, q, r)| adaptive_triangle(g, p, q, r, 0.25 * eps, depth + 1))
        .fold(0.0, |a, b| a + b)
}

/// Gauss–Legendre nodes and weights on `[0, 1]`, five points (exact for degree 9).
pub const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_0, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_5, 0.239_314_335_249_683_2),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_2),
    (0.953_089_922_969_332, 0.118_463_442_528_094_5),
];

/// `∫ f ds` along the polyline `points` (open), with five-point Gauss–Legendre on every segment.
pub fn line_integral(points: &[Coord<f64>], f: impl Fn(Coord<f64>) -> f64) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let len = (b - a).x.hypot((b - a).y);
            len * GAUSS5
                .iter()
                .map(|&(s, wt)| wt * f(crate::region::lerp(a, b, s)))
                .fold(0.0, |a, b| a + b)
        })
        .fold(0.0, |a, b| a + b)
}
