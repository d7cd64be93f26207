//! The gradient of the PTZ coverage objective ([`docs/model.md` §5](https://github.com/gvcover/gvcover/blob/main/docs/model.md#5-quality-partition-ties-neutral-zone-h-eqs-21-24-27-29)
//! and [`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7)).
//!
//! `H = ∫_Ω max_{i : q ∈ C_i^gs} f_i φ`. For agent `i` and `ξ ∈ {x, y, z, θ, h, δ}`, by the Leibniz
//! rule,
//!
//! `∂H/∂ξ_i = ∂f_i/∂ξ · M_i + ∮_{∂C_i^gs ∩ Ω} max(0, f_i − g_i(γ)) φ(γ) (∂γ/∂ξ · n) ds`
//!
//! - `f_i` is the quality at the worst-case altitude `z + r^z` ([`quality_gradient`]); it does not
//!   depend on the position or the pan, so those components have no area term, and because it is
//!   constant in space the area term is `∂f_i/∂ξ` times a measure `M_i`;
//! - `g_i(γ)` is the best quality of the other agents whose guaranteed footprint holds `γ` (0 if
//!   none): the boundary moves from (or into) what those agents cover;
//! - `C_i^gs = (E(z − r^z) ⊖ r^q) ∩ (E(z + r^z) ⊖ r^q)`; each arc moves with its own ellipse, at
//!   altitude `z ∓ r^z` (`∂z'/∂z = 1`), and `∂γ/∂ξ` comes from [`FootprintJacobian`]. For the
//!   paper's erosion the arc is the ellipse with shrunk semi-axes. For the exact erosion the arc is
//!   the inner offset curve `γ(t) − r n(t)` of the base ellipse; since `n · ∂n/∂ξ = 0` its normal
//!   velocity is the base ellipse's `∂γ/∂ξ · n` at the same ellipse parameter
//!   `t = ellipse_param(s)`, and its normal is the base ellipse's.
//!
//! **Ties.** Where the best quality is shared (`|f_i − f_j| ≤` [`Tolerance::quality`]), `H` is not
//! differentiable: raising `f_i` gives agent `i` the whole tie region, lowering it gives it away.
//! The gradient takes the mean of the two one-sided derivatives, which is what a central finite
//! difference measures: the tie regions holding `i` count half in the area term,
//! `M_i = ∫_{W_i} φ + ½ Σ_{ties ∋ i} ∫_{tie ∩ C_i^gs} φ`, and the boundary weight
//! `max(0, f_i − g_i)` is taken as `0` where `g_i ≥ f_i − tol.quality` (moving the boundary within
//! a tied agent's footprint changes nothing to first order).
//!
//! **Boundary integral.** The weight is piecewise constant along each arc; it jumps where the arc
//! crosses `∂Ω` or another agent's guaranteed footprint. Each arc is integrated over its own
//! parameter with the weight evaluated exactly (curved level functions, not the flattened
//! polygons), crossings solved by bisection, and Gauss–Legendre on pieces that meet the flattening
//! tolerance ([`crate::arcs`]). The arc's part outside the other ellipse of `C_i^gs` has weight
//! zero, so the corners of `C_i^gs` are found the same way; each curve is integrated over its whole
//! period rather than over the runs of polygon edges tagged with it, because where the two
//! ellipses nearly coincide (small `r^z`) the flattened polygon's tags are unreliable.
//!
//! **Cost.** With an evaluation at hand ([`ptz_gradient_with`]), the gradient needs no boolean
//! operation and no flattening: the eroded footprints are rebuilt in closed form
//! ([`eroded_footprints`]) and each curve costs a few `sin_cos` per piece. Runs of pieces that
//! provably meet no other boundary are not refined, and runs of weight zero (outside `C_i^gs`,
//! or where a better camera sees) are not visited at all; the knots, weights and integrals are
//! the same as with every piece refined.

use std::borrow::Cow;

use gvcover_geometry::boolean::intersection;
use gvcover_geometry::{
    ConvexRegion, Coord, Density, Ellipse, MultiPolygon, Polygon, Region, Tolerance,
    closed_polygon, ring_bounds,
};
use gvcover_partition::{Evaluation, Footprint, PartitionError, PtzAgent, Tie, quality_partition};
use gvcover_sensing::{
    ErosionMode, FootprintShape, InnerParallelEllipse, PtzCamera, SensingError, check_pose,
    footprint_at, guaranteed_footprint, quality, quality_gradient,
};
use rayon::prelude::*;

use crate::ControlError;
use crate::arcs::{
    Aabb, Cutter, GAUSS3, GAUSS5, density_cutter, ellipse_knots, integrate_closed,
    integrate_weighted_pieces, region_cutters, side_change_root, weighted_knots,
};
use crate::jacobian::{FootprintJacobian, NormalVelocityIntegral, STATE_DIM};

/// `∂H/∂ξ_i` for one PTZ agent: per metre for `x, y, z`, per radian for the angles.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PtzGradient {
    /// `∂H/∂x`.
    pub x: f64,
    /// `∂H/∂y`.
    pub y: f64,
    /// `∂H/∂z` (altitude).
    pub z: f64,
    /// `∂H/∂θ` (pan).
    pub pan: f64,
    /// `∂H/∂h` (tilt).
    pub tilt: f64,
    /// `∂H/∂δ` (half field of view, the zoom).
    pub zoom: f64,
}

impl PtzGradient {
    /// The components in the order `(x, y, z, θ, h, δ)`.
    pub fn to_array(&self) -> [f64; STATE_DIM] {
        [self.x, self.y, self.z, self.pan, self.tilt, self.zoom]
    }

    /// From components in the order `(x, y, z, θ, h, δ)`.
    pub fn from_array(v: [f64; STATE_DIM]) -> Self {
        let [x, y, z, pan, tilt, zoom] = v;
        Self {
            x,
            y,
            z,
            pan,
            tilt,
            zoom,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// The gradient `∂H/∂ξ_i` of every agent (module docs), in input order.
///
/// Computes the quality partition itself; [`ptz_gradient_with`] reuses an evaluation.
///
/// Agents with an empty guaranteed footprint get the area term only (zero measure: a zero
/// gradient). Errors only for agent states whose footprint is not defined.
pub fn ptz_gradient(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    tol: &Tolerance,
) -> Result<Vec<PtzGradient>, ControlError> {
    let geo = prepare(camera, agents, None, tol)?;
    let polygons: Vec<Polygon<f64>> = geo.iter().map(|g| closed_polygon(&g.ring)).collect();
    let qualities: Vec<f64> = geo.iter().map(|g| g.quality).collect();
    let partition = quality_partition(region, density, &polygons, &qualities, tol)?;
    let measures = area_measures(density, &geo, &partition.cell_measures, &partition.ties);
    Ok(assemble(
        region, density, camera, agents, &geo, &measures, tol,
    ))
}

/// [`ptz_gradient`] with the cells and ties taken from `evaluation`, which must be
/// [`gvcover_partition::evaluate_ptz`] of the same swarm with the same tolerance.
pub fn ptz_gradient_with(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    evaluation: &Evaluation,
    tol: &Tolerance,
) -> Result<Vec<PtzGradient>, ControlError> {
    if evaluation.agents.len() != agents.len() {
        return Err(ControlError::EvaluationMismatch {
            expected: agents.len(),
            got: evaluation.agents.len(),
        });
    }
    let geo = prepare(camera, agents, Some(evaluation), tol)?;
    let cells: Vec<f64> = evaluation.agents.iter().map(|a| a.cell_measure).collect();
    let measures = area_measures(density, &geo, &cells, &evaluation.ties);
    Ok(assemble(
        region, density, camera, agents, &geo, &measures, tol,
    ))
}

/// One agent's guaranteed footprint and the data its boundary integral needs.
struct AgentGeometry<'a> {
    /// The two eroded extreme footprints, `None` when the guaranteed footprint is empty.
    shapes: Option<[Shape; 2]>,
    /// The flattened guaranteed footprint's ring, without a closing vertex (empty when the
    /// footprint is); borrowed from the evaluation when there is one.
    ring: Cow<'a, [Coord<f64>]>,
    /// Its bounding box, grown to hold the curved set.
    bbox: Option<Aabb>,
    /// `f_i`.
    quality: f64,
}

/// One eroded extreme footprint with its Jacobian and a cheap outer test.
struct Shape {
    shape: FootprintShape,
    jacobian: FootprintJacobian,
    /// The ellipse with shrunk semi-axes `(a − r^q, b − r^q)`: the shape itself for the paper's
    /// erosion, a superset of the exact erosion (used to reject points quickly and to find chord
    /// crossings in closed form).
    outer: Ellipse,
    outer_box: Aabb,
    /// For the exact erosion, the base ellipse scaled by `1 − r/min(a, b)` about its centre: a
    /// subset of the erosion (its sum with the disk of radius `r` lies in the base ellipse, since
    /// every support value of the base is at least `min(a, b)`), to accept points quickly.
    inner: Option<Ellipse>,
    /// The ellipse whose parameter drives the boundary: the shape itself (paper erosion) or the
    /// base ellipse (exact erosion, boundary `γ(t) − r n(t)`).
    drawn: Ellipse,
    /// `(sin, cos)` of `drawn`'s angle, once rather than at every boundary point.
    drawn_rotation: (f64, f64),
    /// The inner offset `r` of the boundary from `drawn`: `0` (paper) or `r^q` (exact).
    offset_m: f64,
    /// The shrink of the semi-axes in the Jacobian: `r^q` (paper) or `0` (exact, base ellipse).
    shrink_m: f64,
}

/// A boundary point with what the integrand needs, from one `sin_cos`.
struct BoundaryPoint {
    p: Coord<f64>,
    /// `n |dγ/ds|`: the outward normal times the speed of the boundary parameter.
    normal_speed: Coord<f64>,
    sin: f64,
    cos: f64,
}

impl Shape {
    fn contains(&self, p: Coord<f64>) -> bool {
        if !self.outer_box.contains(p) {
            return false;
        }
        let inside = |e: &Ellipse| {
            let l = e.to_local(p);
            let (u, v) = (l.x / e.a, l.y / e.b);
            u * u + v * v <= 1.0
        };
        if !inside(&self.outer) {
            return false;
        }
        match &self.shape {
            FootprintShape::Ellipse(_) => true,
            FootprintShape::Parallel(s) => {
                self.inner.as_ref().is_some_and(inside) || s.level(p) <= 0.0
            }
        }
    }

    /// The boundary point at parameter `s`: for the paper's erosion the ellipse point
    /// `c + R [A cos t, B sin t]` (`t = s`); for the exact erosion the offset point
    /// `γ(t) − r n(t)` with `t = ellipse_param(s)`, whose outward normal is `n(t)` and whose speed
    /// is `k (1 − r/ρ(t)) |γ′(t)|` (`k = dt/ds`, `ρ = |γ′|³/(ab)` the radius of curvature).
    fn at(&self, s: f64) -> BoundaryPoint {
        let (t, k) = match &self.shape {
            FootprintShape::Ellipse(_) => (s, 1.0),
            FootprintShape::Parallel(pe) => (
                pe.ellipse_param(s),
                1.0 - pe.trim_rad() / std::f64::consts::FRAC_PI_2,
            ),
        };
        let (sin, cos) = t.sin_cos();
        let e = &self.drawn;
        let (a, b) = (e.a, e.b);
        let (es, ec) = self.drawn_rotation;
        let rot = |u: f64, v: f64| Coord {
            x: ec * u - es * v,
            y: es * u + ec * v,
        };
        // J γ′ = R [b cos t, a sin t], the unnormalised outward normal; |J γ′| = |γ′|.
        let jn = rot(b * cos, a * sin);
        let base = rot(a * cos, b * sin);
        let mut p = Coord {
            x: e.center.x + base.x,
            y: e.center.y + base.y,
        };
        let mut factor = k;
        if self.offset_m != 0.0 {
            let speed = jn.x.hypot(jn.y);
            if speed > 0.0 {
                p.x -= self.offset_m * jn.x / speed;
                p.y -= self.offset_m * jn.y / speed;
                factor *= 1.0 - self.offset_m * a * b / (speed * speed * speed);
            }
        }
        BoundaryPoint {
            p,
            normal_speed: Coord {
                x: factor * jn.x,
                y: factor * jn.y,
            },
            sin,
            cos,
        }
    }

    /// The boundary point at parameter `s` (see [`Shape::at`]); for the paper's erosion without
    /// the normal and speed, which the weight tests do not need (the point is computed as `at`
    /// computes it, to the bit).
    fn point(&self, s: f64) -> Coord<f64> {
        if self.offset_m != 0.0 || !matches!(self.shape, FootprintShape::Ellipse(_)) {
            return self.at(s).p;
        }
        let (sin, cos) = s.sin_cos();
        let e = &self.drawn;
        let (es, ec) = self.drawn_rotation;
        let (u, v) = (e.a * cos, e.b * sin);
        Coord {
            x: e.center.x + (ec * u - es * v),
            y: e.center.y + (es * u + ec * v),
        }
    }
}

/// The agents' geometry. Without an evaluation the guaranteed footprints are computed with
/// [`guaranteed_footprint`]; with one, their flattened rings are taken from it and the two eroded
/// footprints are built directly ([`eroded_footprints`]), which skips the flattening and clipping.
fn prepare<'a>(
    camera: &PtzCamera,
    agents: &[PtzAgent],
    evaluation: Option<&'a Evaluation>,
    tol: &Tolerance,
) -> Result<Vec<AgentGeometry<'a>>, ControlError> {
    // Per agent and independent: in parallel, collected in index order, so that the error
    // reported is the first in index order whatever the number of threads.
    let per_agent: Vec<Result<AgentGeometry<'a>, ControlError>> = agents
        .par_iter()
        .enumerate()
        .map(|(index, agent)| {
            let wrap = |source| ControlError::Partition(PartitionError::Agent { index, source });
            let (shapes, ring): (Option<[FootprintShape; 2]>, Cow<'a, [Coord<f64>]>) =
                match evaluation.and_then(|e| e.agents.get(index)) {
                    Some(report) => {
                        let ring = match &report.guaranteed_footprint {
                            Footprint::Ring(points) => Cow::Borrowed(&points[..]),
                            other => Cow::Owned(other.ring(tol)),
                        };
                        let shapes = if ring.len() >= 3 {
                            eroded_footprints(camera, agent).map_err(wrap)?
                        } else {
                            None
                        };
                        (shapes, ring)
                    }
                    None => {
                        let g = guaranteed_footprint(camera, &agent.pose, &agent.uncertainty, tol)
                            .map_err(wrap)?;
                        let ring = if g.polygon.is_empty() {
                            Vec::new()
                        } else {
                            g.polygon.points
                        };
                        let ring = Cow::Owned(ring);
                        (g.shapes, ring)
                    }
                };
            let f = quality(&camera.limits, &agent.pose, &agent.uncertainty).map_err(wrap)?;
            let (rq, rz) = (agent.uncertainty.horizontal_m, agent.uncertainty.vertical_m);
            let pad = 4.0 * tol.chord_m + tol.merge_m;
            let bbox = ring_box(&ring, pad);
            let shapes = match (&shapes, bbox) {
                (Some([lo, hi]), Some(_)) => {
                    let make = |shape: &FootprintShape, z: f64| {
                        let jacobian = FootprintJacobian::new(&agent.pose, z, camera.footprint);
                        let base = shape.base();
                        let (outer, shrink_m, offset_m) = match shape {
                            FootprintShape::Ellipse(e) => (*e, rq, 0.0),
                            FootprintShape::Parallel(p) => (
                                Ellipse::new(base.center, base.a - rq, base.b - rq, base.angle_rad),
                                0.0,
                                p.r,
                            ),
                        };
                        let drawn = match shape {
                            FootprintShape::Ellipse(e) => *e,
                            FootprintShape::Parallel(_) => base,
                        };
                        let scale = 1.0 - offset_m / base.a.min(base.b);
                        let inner = (offset_m > 0.0 && scale > 0.0).then(|| {
                            Ellipse::new(
                                base.center,
                                scale * base.a,
                                scale * base.b,
                                base.angle_rad,
                            )
                        });
                        Shape {
                            shape: *shape,
                            jacobian,
                            outer,
                            outer_box: Aabb::of_ellipse(&outer, pad),
                            inner,
                            drawn,
                            drawn_rotation: drawn.angle_rad.sin_cos(),
                            offset_m,
                            shrink_m,
                        }
                    };
                    Some([make(lo, agent.pose.z_m - rz), make(hi, agent.pose.z_m + rz)])
                }
                _ => None,
            };
            let ring = if ring.len() >= 3 {
                ring
            } else {
                Cow::Owned(Vec::new())
            };
            Ok(AgentGeometry {
                shapes,
                ring,
                bbox,
                quality: f,
            })
        })
        .collect();
    per_agent.into_iter().collect()
}

/// The bounding box of a ring grown by `pad`, `None` for fewer than three points.
fn ring_box(ring: &[Coord<f64>], pad: f64) -> Option<Aabb> {
    if ring.len() < 3 {
        return None;
    }
    let (lo, hi) = ring_bounds(ring)?;
    // `min(x) − pad` is `min(x − pad)`, rounding being monotone.
    Some(Aabb::of_segment(lo, hi, pad))
}

/// The two eroded extreme footprints of a PTZ agent, as [`guaranteed_footprint`] builds them
/// (`None` when `z − r^z ≤ 0` or an erosion is empty), without flattening their intersection.
pub fn eroded_footprints(
    camera: &PtzCamera,
    agent: &PtzAgent,
) -> Result<Option<[FootprintShape; 2]>, SensingError> {
    let (rq, rz) = (agent.uncertainty.horizontal_m, agent.uncertainty.vertical_m);
    let z_lo = agent.pose.z_m - rz;
    check_pose(&agent.pose)?;
    if !(z_lo > 0.0) {
        return Ok(None);
    }
    let erode = |e: Ellipse| match camera.erosion {
        ErosionMode::Paper => {
            FootprintShape::Ellipse(Ellipse::new(e.center, e.a - rq, e.b - rq, e.angle_rad))
        }
        ErosionMode::Exact => FootprintShape::Parallel(InnerParallelEllipse::new(e, rq)),
    };
    let lo = erode(footprint_at(&agent.pose, z_lo, camera.footprint)?);
    let hi = erode(footprint_at(
        &agent.pose,
        agent.pose.z_m + rz,
        camera.footprint,
    )?);
    if lo.region().is_empty() || hi.region().is_empty() {
        return Ok(None);
    }
    Ok(Some([lo, hi]))
}

/// `M_i = ∫_{W_i} φ + ½ Σ_{ties ∋ i} ∫_{tie ∩ C_i} φ` (module docs).
fn area_measures(
    density: &Density,
    geo: &[AgentGeometry],
    cells: &[f64],
    ties: &[Tie],
) -> Vec<f64> {
    let mut m = cells.to_vec();
    for tie in ties {
        for &i in &tie.agents {
            let Some(g) = geo.get(i) else { continue };
            let part = if tie.agents.len() == 2 {
                tie.measure
            } else {
                let own = MultiPolygon::new(vec![closed_polygon(&g.ring)]);
                density.integrate(&intersection(&tie.region, &own))
            };
            if let Some(mi) = m.get_mut(i) {
                *mi += 0.5 * part;
            }
        }
    }
    m
}

fn assemble(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    geo: &[AgentGeometry],
    measures: &[f64],
    tol: &Tolerance,
) -> Vec<PtzGradient> {
    let boxes = BoxIndex::new(geo);
    (0..agents.len())
        .into_par_iter()
        .map(|i| {
            let mut v = boundary_term(region, density, geo, &boxes, i, tol);
            // The state passed the same checks with its quality in the geometry pass.
            let df = quality_gradient(&camera.limits, &agents[i].pose, &agents[i].uncertainty)
                .unwrap_or_default();
            let m = measures.get(i).copied().unwrap_or(0.0);
            v[2] += df.dz * m;
            v[4] += df.dtilt * m;
            v[5] += df.dfov * m;
            PtzGradient::from_array(v)
        })
        .collect()
}

/// Pieces of a footprint curve taken together when testing whether a run of them meets another
/// boundary ([`weighted_knots`]).
const GROUP: usize = 8;

/// The agents' boxes sorted by their left edge, to find the boxes that overlap a given one
/// without scanning every agent: those start at most the widest box's width left of its left
/// edge and no further right than its right edge.
struct BoxIndex {
    /// `(min.x, index)` of every agent with a box, increasing.
    by_left: Vec<(f64, usize)>,
    /// The largest box width.
    widest: f64,
}

impl BoxIndex {
    fn new(geo: &[AgentGeometry]) -> Self {
        let mut by_left: Vec<(f64, usize)> = geo
            .iter()
            .enumerate()
            .filter_map(|(j, g)| g.bbox.map(|b| (b.min.x, j)))
            .collect();
        by_left.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let widest = geo
            .iter()
            .filter_map(|g| g.bbox.map(|b| b.max.x - b.min.x))
            .fold(0.0, f64::max);
        Self { by_left, widest }
    }

    /// The agents other than `i` with a guaranteed footprint whose boxes overlap `bbox`, in
    /// increasing index order (the order a scan of every agent gives).
    fn overlapping(&self, geo: &[AgentGeometry], i: usize, bbox: &Aabb) -> Vec<usize> {
        // A margin of `1e-9` relative over the rounding of the widths and the difference.
        let reach = bbox.min.x - self.widest - 1e-9 * (bbox.min.x.abs() + self.widest);
        let from = self.by_left.partition_point(|&(x, _)| x < reach);
        let mut out: Vec<usize> = self.by_left[from..]
            .iter()
            .take_while(|&&(x, _)| x <= bbox.max.x)
            .map(|&(_, j)| j)
            .filter(|&j| {
                j != i && geo[j].shapes.is_some() && geo[j].bbox.is_some_and(|b| b.overlaps(bbox))
            })
            .collect();
        out.sort_unstable();
        out
    }
}

/// `∮_{∂C_i ∩ Ω} max(0, f_i − g_i) φ (∂γ/∂ξ · n) ds` for the six components.
fn boundary_term(
    region: &Region,
    density: &Density,
    geo: &[AgentGeometry],
    boxes: &BoxIndex,
    i: usize,
    tol: &Tolerance,
) -> [f64; STATE_DIM] {
    let mut total = [0.0; STATE_DIM];
    let (Some(shapes), Some(bbox)) = (&geo[i].shapes, geo[i].bbox) else {
        return total;
    };
    let fi = geo[i].quality;
    let others: Vec<&AgentGeometry> = boxes
        .overlapping(geo, i, &bbox)
        .into_iter()
        .map(|j| &geo[j])
        .collect();
    let mut cutters = region_cutters(region, &bbox);
    // The weight tests membership in Ω only at points of `∂C_i` (inside both extreme footprints),
    // which lie in the padded box; when Ω is convex (no holes) and holds the box's corners, it
    // holds the box, and the test can be skipped.
    let inside_region = region.is_convex()
        && [
            bbox.min,
            bbox.max,
            Coord {
                x: bbox.min.x,
                y: bbox.max.y,
            },
            Coord {
                x: bbox.max.x,
                y: bbox.min.y,
            },
        ]
        .into_iter()
        .all(|p| region.contains(p));
    for g in &others {
        if let Some(s) = &g.shapes {
            for sh in s {
                cutters.push(Cutter::Ellipse(sh.outer, sh.outer_box));
            }
        }
    }
    let covered_by_better = |p: Coord<f64>| -> f64 {
        let mut best = 0.0_f64;
        for g in &others {
            if g.quality > best
                && g.bbox.is_some_and(|b| b.contains(p))
                && g.shapes
                    .as_ref()
                    .is_some_and(|s| s[0].contains(p) && s[1].contains(p))
            {
                best = g.quality;
            }
        }
        best
    };
    // Without vertical uncertainty the two extreme footprints coincide, and every boundary point
    // would be on both curves: integrate the first over its whole period, once.
    let coincident = shapes[0].shape == shapes[1].shape;
    // A curve that holds the other extreme footprint in its interior (the higher footprint, as a
    // rule: the lower is the higher scaled about a nadir inside it) lies outside it, so its weight
    // is zero everywhere and it contributes nothing; and the other curve, inside it, never meets
    // it, so it is no cutter there. Proven for the paper's erosion, whose shapes are ellipses.
    let holds = |k: usize| match (&shapes[k].shape, &shapes[1 - k].shape) {
        (FootprintShape::Ellipse(e), FootprintShape::Ellipse(f)) => e.holds(f),
        _ => false,
    };
    let outside = [holds(0), holds(1)];
    for k in 0..if coincident { 1 } else { 2 } {
        if outside[k] {
            continue;
        }
        let (curve, other) = (&shapes[k], &shapes[1 - k]);
        let mut own_cutters = cutters.clone();
        own_cutters.extend(density_cutter(density));
        if !outside[1 - k] {
            own_cutters.push(Cutter::Ellipse(other.outer, other.outer_box));
        }
        let weight_at = |p: Coord<f64>| {
            if !(coincident || other.contains(p)) || !(inside_region || region.contains(p)) {
                return 0.0;
            }
            let g = covered_by_better(p);
            // A raster's value is part of the weight, so that its jumps are located exactly.
            if g >= fi - tol.quality {
                0.0
            } else {
                (fi - g) * density.step_factor(p)
            }
        };
        let weight = |t: f64| weight_at(curve.point(t));
        // The weight switches where the curve crosses the other extreme footprint or another
        // agent's (Ω is not in play when it holds the box). A guess from the one ellipse that
        // changes side between the piece's ends: exact for the paper's erosion, whose shapes are
        // these ellipses; for the exact erosion the ellipse only bounds the shape, the guess fails
        // the check on the exact weight (`for_each_piece`), and the switch is bisected.
        let locate = |a: f64, b: f64| {
            if !inside_region {
                return None;
            }
            let (ea, eb) = ((a, curve.point(a)), (b, curve.point(b)));
            let point = |t: f64| curve.point(t);
            own_cutters
                .iter()
                .filter_map(|c| match c {
                    Cutter::Ellipse(e, _) => side_change_root(|p| e.level(p), point, ea, eb),
                    _ => None,
                })
                .reduce(f64::min)
        };
        let integrand = |t: f64| {
            let b = curve.at(t);
            let v = curve
                .jacobian
                .point_velocity_at(b.sin, b.cos, curve.shrink_m);
            let phi = density.smooth_factor(b.p);
            let n = b.normal_speed;
            let mut out = [0.0; STATE_DIM];
            for (o, vk) in out.iter_mut().zip(v.iter()) {
                *o = phi * (vk.x * n.x + vk.y * n.y);
            }
            out
        };
        // The whole curve, not only the runs of polygon edges tagged with it: where the two
        // ellipses nearly coincide (small `r^z`) the flattened polygon's tags are unreliable, while
        // the exact weight decides membership at every point.
        let knots = ellipse_knots(&curve.drawn, tol);
        // For the paper's erosion the boundary is the ellipse `drawn` itself, whose second
        // derivative in its parameter is at most its larger semi-axis: a run of `GROUP` pieces
        // strays from its chord by at most `max(a, b) Δt² / 8`, which lets the runs that meet no
        // other boundary skip the refinement (`weighted_knots`). The exact erosion's offset curve
        // is refined knot by knot.
        let (group, arc_pad) = match (&curve.shape, knots.get(1)) {
            (FootprintShape::Ellipse(_), Some(&t1)) => {
                let dt = GROUP as f64 * (t1 - knots[0]);
                let big = curve.drawn.a.max(curve.drawn.b);
                (GROUP, big * dt * dt / 8.0)
            }
            _ => (1, 0.0),
        };
        // A whole group turns by at most `GROUP` times the knots' turn (`QUADRATURE_TURN_RAD`,
        // 0.8 rad in all), where the five-point rule's error is `~4e-13 · 0.8^11 ≈ 3e-14`
        // relative, as far below the tolerances as the three-point rule's on each piece; a Gaussian density may vary faster than the curve turns, so with one the
        // groups keep their pieces.
        let (knots, knot_weights, whole) = weighted_knots(
            |t| curve.point(t),
            &knots,
            group,
            arc_pad,
            &own_cutters,
            2.0 * tol.chord_m,
            !density.is_uniform(),
            weight_at,
        );
        let part = match (&curve.shape, density.is_uniform()) {
            // On the paper's erosion's ellipse, with a constant density, each piece of constant
            // weight integrates in closed form ([`NormalVelocityIntegral`]): the normal times the
            // speed is `R [b cos t, a sin t]`, and `∂γ/∂ξ` is affine in `(cos t, sin t)`.
            (FootprintShape::Ellipse(_), true) if curve.offset_m == 0.0 => {
                let (a, b) = (curve.drawn.a, curve.drawn.b);
                let (es, ec) = curve.drawn_rotation;
                let closed = NormalVelocityIntegral::new(
                    &curve.jacobian,
                    curve.shrink_m,
                    Coord {
                        x: ec * b,
                        y: es * b,
                    },
                    Coord {
                        x: -es * a,
                        y: ec * a,
                    },
                );
                let phi = density.value(curve.drawn.center);
                integrate_closed(&knots, &knot_weights, weight, locate, |t| {
                    closed.at(t).map(|g| phi * g)
                })
            }
            _ => integrate_weighted_pieces(
                &knots,
                &knot_weights,
                &whole,
                &GAUSS3,
                &GAUSS5,
                weight,
                locate,
                integrand,
            ),
        };
        for (t, p) in total.iter_mut().zip(part) {
            *t += p;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use gvcover_sensing::InnerParallelEllipse;

    use super::*;

    /// A random swarm of both erosion modes as `prepare` builds it.
    fn random_geometry(erosion: ErosionMode, n: usize, seed: u64) -> Vec<AgentGeometry<'static>> {
        use gvcover_sensing::{FootprintModel, PtzLimits, PtzPose, Uncertainty};
        let camera = PtzCamera {
            limits: PtzLimits {
                z_min_m: 0.1,
                z_max_m: 3.0,
                tilt_max_rad: 0.5,
                half_fov_min_rad: 0.26,
                half_fov_max_rad: 0.61,
            },
            footprint: FootprintModel::Paper,
            erosion,
        };
        let mut state = seed;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let side = (n as f64).sqrt();
        let agents: Vec<PtzAgent> = (0..n)
            .map(|k| PtzAgent {
                pose: PtzPose {
                    q: Coord {
                        x: u(0.0, side),
                        y: u(0.0, side),
                    },
                    // A few agents far above the others, whose boxes are the widest.
                    z_m: if k % 17 == 0 {
                        u(2.0, 3.0)
                    } else {
                        u(0.2, 1.5)
                    },
                    pan_rad: u(-3.2, 3.2),
                    tilt_rad: u(-0.4, 0.4),
                    half_fov_rad: u(0.27, 0.6),
                },
                uncertainty: Uncertainty {
                    horizontal_m: 0.05,
                    vertical_m: if k % 5 == 0 { 0.0 } else { 0.05 },
                },
            })
            .collect();
        prepare(&camera, &agents, None, &Tolerance::for_extent(side))
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// The sorted-box index finds exactly the agents, in the order, that a scan of every agent
    /// finds.
    #[test]
    fn box_index_finds_what_a_scan_finds() {
        let geo = random_geometry(ErosionMode::Paper, 300, 0x9e37_79b9_7f4a_7c15);
        let boxes = BoxIndex::new(&geo);
        let mut found = 0;
        for (i, g) in geo.iter().enumerate() {
            let Some(bbox) = g.bbox else { continue };
            let scan: Vec<usize> = (0..geo.len())
                .filter(|&j| {
                    j != i
                        && geo[j].shapes.is_some()
                        && geo[j].bbox.is_some_and(|b| b.overlaps(&bbox))
                })
                .collect();
            found += scan.len();
            assert_eq!(boxes.overlapping(&geo, i, &bbox), scan, "agent {i}");
        }
        assert!(found > 300, "only {found} overlapping boxes");
    }

    /// The weight's boundary point is the integrand's, to the bit, for both erosion modes.
    #[test]
    fn boundary_point_is_the_integrands_point() {
        for erosion in [ErosionMode::Paper, ErosionMode::Exact] {
            for g in random_geometry(erosion, 40, 0x2545_f491_4f6c_dd1d) {
                let Some(shapes) = &g.shapes else { continue };
                for shape in shapes {
                    for k in 0..500 {
                        let t = TAU * k as f64 / 499.0 + 1e-3 * (k % 7) as f64;
                        let (p, q) = (shape.point(t), shape.at(t).p);
                        assert!(
                            p.x.to_bits() == q.x.to_bits() && p.y.to_bits() == q.y.to_bits(),
                            "{erosion:?} at {t}: {p:?} vs {q:?}"
                        );
                    }
                }
            }
        }
    }

    /// The shrunk-axes ellipse holds the exact erosion, and the scaled one lies in it, so they can
    /// reject and accept points for it.
    #[test]
    fn proxies_bracket_the_exact_erosion() {
        for (a, b, r) in [
            (1.0, 0.3, 0.2),
            (0.5, 0.45, 0.05),
            (0.3, 1.0, 0.25),
            (0.6, 0.6, 0.1),
        ] {
            let e = Ellipse::new(Coord { x: 0.2, y: 0.1 }, a, b, 0.4);
            let exact = InnerParallelEllipse::new(e, r);
            let outer = Ellipse::new(e.center, a - r, b - r, e.angle_rad);
            let s = 1.0 - r / f64::min(a, b);
            let inner = Ellipse::new(e.center, s * a, s * b, e.angle_rad);
            for k in 0..720 {
                let t = TAU * k as f64 / 720.0;
                let p = exact.point(t);
                assert!(outer.level(p) <= 1e-12, "outer ({a}, {b}, {r}) at {k}");
                let q = inner.point(t);
                assert!(exact.level(q) <= 1e-12, "inner ({a}, {b}, {r}) at {k}");
            }
        }
    }

    /// The shapes built directly are the ones the sensing crate builds.
    #[test]
    fn eroded_footprints_match_the_guaranteed_footprint() {
        use gvcover_sensing::{FootprintModel, PtzLimits, PtzPose, Uncertainty};
        let limits = PtzLimits {
            z_min_m: 0.1,
            z_max_m: 3.0,
            tilt_max_rad: 0.5,
            half_fov_min_rad: 0.26,
            half_fov_max_rad: 0.61,
        };
        let tol = Tolerance::for_extent(1.0);
        for footprint in [FootprintModel::Paper, FootprintModel::Exact] {
            for erosion in [ErosionMode::Paper, ErosionMode::Exact] {
                let camera = PtzCamera {
                    limits,
                    footprint,
                    erosion,
                };
                for (z, h, rq, rz) in [
                    (1.0, 0.3, 0.05, 0.05),
                    (0.4, -0.2, 0.3, 0.1),
                    (0.2, 0.0, 0.0, 0.25),
                ] {
                    let agent = PtzAgent {
                        pose: PtzPose {
                            q: Coord { x: 0.5, y: 0.2 },
                            z_m: z,
                            pan_rad: 0.7,
                            tilt_rad: h,
                            half_fov_rad: 0.35,
                        },
                        uncertainty: Uncertainty {
                            horizontal_m: rq,
                            vertical_m: rz,
                        },
                    };
                    let g = guaranteed_footprint(&camera, &agent.pose, &agent.uncertainty, &tol)
                        .unwrap_or_else(|_| unreachable!());
                    let mine =
                        eroded_footprints(&camera, &agent).unwrap_or_else(|_| unreachable!());
                    assert_eq!(mine, g.shapes, "{footprint:?} {erosion:?} z {z} h {h}");
                }
            }
        }
    }
}
