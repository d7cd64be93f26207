//! The centroidal law's direction (Section 5.1): from each agent toward the `φ`-weighted centroid
//! of its cell within `Ω`.
//!
//! For a uniform density the centroid is the polygon centroid (shoelace formulas, holes
//! subtracted). For a Gaussian the moments `∫ φ`, `∫ φ x`, `∫ φ y` are integrated over a signed
//! triangle fan of every ring with Radon's degree-5 rule, refined adaptively (four sub-triangles)
//! until the refinement changes the moments by less than [`MOMENT_REL_ACCURACY`] of
//! `peak · area`; signed fans make the result valid for non-convex cells and cells with holes.
//! A mixture of Gaussians is integrated the same way; a raster exactly, by Green's theorem over
//! the grid cells ([`gvcover_geometry::Raster::ring_moments`]).

use gvcover_geometry::{Coord, Density, LineString, MultiPolygon, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, gv_cells};
use gvcover_sensing::DiskAgent;

use crate::ControlError;
use crate::disk::check_agents;

/// Relative accuracy of the adaptive moment quadrature for Gaussian densities.
pub const MOMENT_REL_ACCURACY: f64 = 1e-10;

/// `(centroid of V_i ∩ Ω) − q_i` for every agent, the centroid weighted by `φ`; zero for an agent
/// whose cell is empty (or has zero measure).
pub fn centroid_direction(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Result<Vec<Coord<f64>>, ControlError> {
    check_agents(agents)?;
    let cells = gv_cells(region, agents, kind, tol)?;
    Ok(centroid_direction_in(density, agents, &cells.cells))
}

/// [`centroid_direction`] for cells within `Ω` already computed (one per agent, in order; for
/// example an evaluation's report cells).
pub(crate) fn centroid_direction_in<'a>(
    density: &Density,
    agents: &[DiskAgent],
    cells: impl IntoIterator<Item = &'a MultiPolygon<f64>>,
) -> Vec<Coord<f64>> {
    agents
        .iter()
        .zip(cells)
        .map(|(a, cell)| match weighted_centroid(density, cell) {
            Some(c) => c - a.q,
            None => Coord { x: 0.0, y: 0.0 },
        })
        .collect()
}

/// The `φ`-weighted centroid of a multipolygon, `None` when its measure is zero.
pub fn weighted_centroid(density: &Density, cells: &MultiPolygon<f64>) -> Option<Coord<f64>> {
    let mut m = [0.0; 3];
    for poly in &cells.0 {
        for (k, ring) in std::iter::once(poly.exterior())
            .chain(poly.interiors().iter())
            .enumerate()
        {
            let r = ring_moments(density, ring);
            // The exterior counts positively and holes negatively, whatever the orientations.
            let area_sign = signed_ring_area(ring).signum();
            let sign = if k == 0 { area_sign } else { -area_sign };
            for (mi, ri) in m.iter_mut().zip(r) {
                *mi += sign * ri;
            }
        }
    }
    (m[0] > 0.0 && m[0].is_finite()).then(|| Coord {
        x: m[1] / m[0],
        y: m[2] / m[0],
    })
}

fn signed_ring_area(ring: &LineString<f64>) -> f64 {
    ring.0
        .windows(2)
        .map(|w| w[0].x * w[1].y - w[1].x * w[0].y)
        .sum::<f64>()
        * 0.5
}

/// Signed `(∫ φ, ∫ φ x, ∫ φ y)` over a closed ring (positive for counter-clockwise).
fn ring_moments(density: &Density, ring: &LineString<f64>) -> [f64; 3] {
    let pts = &ring.0;
    if pts.len() < 4 {
        return [0.0; 3];
    }
    match density {
        Density::Uniform => {
            let (mut a, mut mx, mut my) = (0.0, 0.0, 0.0);
            let o = pts[0];
            for w in pts.windows(2) {
                let (p, q) = (w[0] - o, w[1] - o);
                let cr = p.x * q.y - q.x * p.y;
                a += cr;
                mx += (p.x + q.x) * cr;
                my += (p.y + q.y) * cr;
            }
            // Moments about `o`, shifted back.
            let area = 0.5 * a;
            [area, mx / 6.0 + o.x * area, my / 6.0 + o.y * area]
        }
        // Exact, by Green's theorem cell by cell.
        Density::Raster(r) => r.ring_moments(pts),
        Density::Gaussian(_) | Density::Mixture(_) => {
            let g = |p: Coord<f64>| density.value(p);
            let peak = density.sup();
            let o = pts[0];
            let mut total = [0.0; 3];
            for w in pts.windows(2) {
                let (p, q) = (w[0], w[1]);
                let cr = (p - o).x * (q - o).y - (q - o).x * (p - o).y;
                if cr == 0.0 {
                    continue;
                }
                let area = 0.5 * cr.abs();
                let eps = MOMENT_REL_ACCURACY * peak * area.max(f64::MIN_POSITIVE);
                let t = adaptive(&g, o, p, q, eps, 0);
                for (tk, v) in total.iter_mut().zip(t) {
                    *tk += cr.signum() * v;
                }
            }
            total
        }
    }
}

const RADON_A: f64 = 0.101_286_507_323_456_34;
const RADON_B: f64 = 0.470_142_064_105_115_1;
const RADON_WA: f64 = 0.125_939_180_544_827_15;
const RADON_WB: f64 = 0.132_394_152_788_506_2;

/// Unsigned moments of one triangle by Radon's 7-point rule.
fn radon(g: &dyn Fn(Coord<f64>) -> f64, a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> [f64; 3] {
    let area = 0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs();
    let at = |l0: f64, l1: f64, l2: f64, w: f64, out: &mut [f64; 3]| {
        let p = Coord {
            x: l0 * a.x + l1 * b.x + l2 * c.x,
            y: l0 * a.y + l1 * b.y + l2 * c.y,
        };
        let v = w * g(p);
        out[0] += v;
        out[1] += v * p.x;
        out[2] += v * p.y;
    };
    let mut s = [0.0; 3];
    let third = 1.0 / 3.0;
    at(third, third, third, 0.225, &mut s);
    let (pa, pb) = (1.0 - 2.0 * RADON_A, 1.0 - 2.0 * RADON_B);
    for (l0, l1, l2) in [
        (RADON_A, RADON_A, pa),
        (RADON_A, pa, RADON_A),
        (pa, RADON_A, RADON_A),
    ] {
        at(l0, l1, l2, RADON_WA, &mut s);
    }
    for (l0, l1, l2) in [
        (RADON_B, RADON_B, pb),
        (RADON_B, pb, RADON_B),
        (pb, RADON_B, RADON_B),
    ] {
        at(l0, l1, l2, RADON_WB, &mut s);
    }
    s.map(|v| v * area)
}

fn adaptive(
    g: &dyn Fn(Coord<f64>) -> f64,
    a: Coord<f64>,
    b: Coord<f64>,
    c: Coord<f64>,
    eps: f64,
    depth: u32,
) -> [f64; 3] {
    let mid = |p: Coord<f64>, q: Coord<f64>| Coord {
        x: 0.5 * (p.x + q.x),
        y: 0.5 * (p.y + q.y),
    };
    let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
    let coarse = radon(g, a, b, c);
    let parts = [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)];
    let mut fine = [0.0; 3];
    for &(p, q, r) in &parts {
        let v = radon(g, p, q, r);
        for k in 0..3 {
            fine[k] += v[k];
        }
    }
    // The first moments are compared at the scale of the triangle's own coordinates.
    let scale = 1.0 + a.x.abs().max(a.y.abs());
    let diff = (0..3)
        .map(|k| (fine[k] - coarse[k]).abs() / if k == 0 { 1.0 } else { scale })
        .fold(0.0, f64::max);
    if diff <= eps || depth >= 10 {
        return fine;
    }
    let mut out = [0.0; 3];
    for &(p, q, r) in &parts {
        let v = adaptive(g, p, q, r, 0.25 * eps, depth + 1);
        for k in 0..3 {
            out[k] += v[k];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use gvcover_geometry::{Gaussian, Polygon};

    use super::*;

    fn square(x0: f64, y0: f64, s: f64, ccw: bool) -> LineString<f64> {
        let mut v = vec![
            (x0, y0),
            (x0 + s, y0),
            (x0 + s, y0 + s),
            (x0, y0 + s),
            (x0, y0),
        ];
        if !ccw {
            v.reverse();
        }
        LineString::from(v)
    }

    #[test]
    fn centroid_of_a_square_with_a_hole() {
        // 4×4 square at the origin minus the unit square at (2, 2)..(3, 3): moments
        // (16·2 − 1·2.5) / 15 in both coordinates.
        let poly = Polygon::new(
            square(0.0, 0.0, 4.0, false),
            vec![square(2.0, 2.0, 1.0, true)],
        );
        let mp = MultiPolygon::new(vec![poly]);
        let c = weighted_centroid(&Density::Uniform, &mp).unwrap_or(Coord { x: 0.0, y: 0.0 });
        let want = (32.0 - 2.5) / 15.0;
        assert!(
            (c.x - want).abs() < 1e-12 && (c.y - want).abs() < 1e-12,
            "{c:?}"
        );
        let g = Density::Gaussian(
            Gaussian::new(Coord { x: 2.0, y: 2.0 }, [[100.0, 0.0], [0.0, 100.0]])
                .unwrap_or_else(|_| unreachable!()),
        );
        // A very wide Gaussian is nearly uniform.
        let cg = weighted_centroid(&g, &mp).unwrap_or(Coord { x: 0.0, y: 0.0 });
        assert!(
            (cg.x - want).abs() < 2e-3 && (cg.y - want).abs() < 2e-3,
            "{cg:?}"
        );
    }
}
