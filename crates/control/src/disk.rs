//! The gradient of the disk-sensor objective with GV (or Voronoi) cells ([`docs/model.md` §3](https://github.com/gvcover/gvcover/blob/main/docs/model.md#3-guaranteed-voronoi-cells-eqs-16-18),
//! [`docs/model.md` §5](https://github.com/gvcover/gvcover/blob/main/docs/model.md#5-quality-partition-ties-neutral-zone-h-eqs-21-24-27-29) and [`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7)).
//!
//! `H = Σ_i ∫_{A_i} φ` with `A_i = V_i ∩ C_i ∩ Ω`, `C_i` the guaranteed disk of radius
//! `ρ_i = r^s_i − r^u_i` about `q_i` and `V_i = ⋂_{j≠i} H_ij` the GV cell,
//! `H_ij = {q : ‖q − q_i‖ + r_i ≤ ‖q − q_j‖ − r_j}` (`r = r^u` for GV cells, `r = 0` for Voronoi
//! cells; the disk keeps `ρ_i` in both cases). Moving `q_i` moves three kinds of boundary, and by the
//! Leibniz rule
//!
//! `∂H/∂q_i = ∫_{∂C_i ∩ V_i ∩ Ω} φ n ds + Σ_j ∫_{∂H_ij ∩ C_i ∩ V_i ∩ Ω} φ u_i/‖u_i − u_j‖ ds
//!            − Σ_j ∫_{∂H_ji ∩ C_j ∩ V_j ∩ Ω} φ u_i/‖u_i − u_j‖ ds`
//!
//! with `u_k = (γ − q_k)/‖γ − q_k‖`. Derivation: `∂H_ij` is the zero set of
//! `F = ‖q − q_i‖ − ‖q − q_j‖ + r_i + r_j` (negative inside), whose gradient in `q` is `u_i − u_j`
//! (so `n = (u_i − u_j)/‖u_i − u_j‖`) and whose derivative in `q_i` is `−u_i`; the boundary's normal
//! velocity is `−(∂F/∂q_i)/‖∇_q F‖ = u_i/‖u_i − u_j‖`. For `H_ji` the level is `−F` up to the
//! constant, the outward normal is reversed, and the cell `A_j` loses what `A_i` would gain at the
//! same speed: hence the minus sign. The disk's boundary moves rigidly with `q_i`. `∂Ω` does not
//! move. With equal disks both covering a Voronoi bisector, the two hyperbolic terms cancel.
//!
//! The arcs are found from the tags of the covered cells before the intersection with `Ω`
//! ([`gvcover_partition::gv::covered_cells`]: each cell ∩ its flattened guaranteed disk, built
//! from the disk so that it depends only on the neighbours that cut the disk): edges tagged
//! `CurveId(j)` lie on `∂H_ij`. Each run of
//! such edges is integrated over its hyperbola parameter, slightly extended, with the weight
//! `[γ ∈ C_i][γ ∈ Ω][γ ∈ H_ik for the other tagged k]` evaluated exactly, so the corners are where
//! the curves cross, not where the flattened polygons do ([`crate::arcs`]).

use gvcover_geometry::region::fast_hypot;
use gvcover_geometry::{
    ConvexRegion, Coord, CurveId, CurvedPolygon, Density, HyperbolicHalfPlane, Region, Tolerance,
};
use gvcover_partition::gv::visit_covered_cells;
use gvcover_partition::{
    DiskPartitionKind, Evaluation, PairBoundary, PairConstraint, PairWeight, PartitionError,
    Retain, evaluate_disk_visiting, pair_constraint, pair_weights,
};
use gvcover_sensing::DiskAgent;
use rayon::prelude::*;

use crate::ControlError;
use crate::arcs::{
    Aabb, Cutter, GAUSS3, GAUSS5, QUADRATURE_TURN_RAD, density_cutter, ellipse_knots,
    hyperbola_may_meet, integrate_closed, integrate_weighted_pieces, refine_knots_with_points,
    region_cutters, side_change_root, subdivide_long, weighted_knots,
};

/// Pieces of the guaranteed circle tested as one run against the other boundaries
/// ([`weighted_knots`]). Fewer than for the PTZ footprints (8): a cell's boundary passes near most
/// of its disk's circle, and a smaller run's box is more often clear of it (at 1,000 agents 2,
/// 4 and 8 took 319, 317 and 324 M instructions for the gradient step).
const GROUP: usize = 4;

/// Longest quadrature piece along a GV or Voronoi boundary, as a fraction of the region's extent
/// (straight boundaries have no flattening points, nearly straight ones long pieces).
const STRAIGHT_PIECE_FRACTION: f64 = 1.0 / 256.0;

/// `∂H/∂q_i` for every agent (module docs), in input order.
///
/// Agents with an empty guaranteed disk or an empty cell get zero from their own terms (they may
/// still be pushed by a neighbour's cell). Errors only for invalid agent states (non-finite or
/// negative values).
///
/// ```
/// use gvcover_control::prelude::*;
/// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
/// // A sensor whose guaranteed disk sticks out of the left edge is pushed inwards (+x).
/// let agents = [DiskAgent::new([0.2, 2.0], 0.6, 0.1)];
/// let g = disk_gradient(&region, &Density::Uniform, &agents, DiskPartitionKind::Gv, &Tolerance::for_region(&region)).unwrap();
/// assert!(g[0].x > 0.0 && g[0].y.abs() < 1e-9);
/// ```
pub fn disk_gradient(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Result<Vec<Coord<f64>>, ControlError> {
    check_agents(agents)?;
    // The tagged covered cells before the intersection with Ω are all the gradient reads (Ω
    // enters through the weights), so neither the whole cells nor that intersection are
    // computed; each cell's terms are taken as it is made, and no list of them is kept.
    let weights = pair_weights(agents, kind);
    let parts = visit_covered_cells(region, agents, kind, tol, |j, cell| {
        agent_terms(region, density, agents, &weights, Some(cell), j, tol)
    });
    Ok(sum_terms(agents.len(), parts))
}

pub(crate) fn check_agents(agents: &[DiskAgent]) -> Result<(), ControlError> {
    for (index, agent) in agents.iter().enumerate() {
        agent
            .check()
            .map_err(|source| ControlError::Partition(PartitionError::Agent { index, source }))?;
    }
    Ok(())
}

/// [`disk_gradient`] for covered cells already computed (`covered` as
/// [`gvcover_partition::gv::covered_cells`] gives them, or [`Evaluation::covered_cells`](gvcover_partition::Evaluation::covered_cells),
/// for the same agents and kind).
///
/// Everything it reads of the cells lies in the guaranteed disks, so an agent's gradient is a
/// function of the agents within the safe range ([`crate::safe_range_m`]) bit for bit.
pub fn disk_gradient_with_cells(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    covered: &[CurvedPolygon],
    tol: &Tolerance,
) -> Vec<Coord<f64>> {
    let weights = pair_weights(agents, kind);
    let parts: Vec<Terms> = (0..agents.len())
        .into_par_iter()
        .map(|j| agent_terms(region, density, agents, &weights, covered.get(j), j, tol))
        .collect();
    sum_terms(agents.len(), parts)
}

/// [`evaluate_disk`](gvcover_partition::evaluate_disk) and [`disk_gradient`] in one pass: each
/// covered cell's terms of the gradient are taken as the evaluation makes the cell
/// ([`evaluate_disk_visiting`]), so no list of covered cells is kept (with
/// [`Retain::ReportsOnly`]; at 100,000 agents about 1 GB) and each is read while it is in the
/// cache. Both results are those of the two calls bit for bit; the evaluation keeps what
/// `retain` says.
///
/// ```
/// use gvcover_control::prelude::*;
/// use gvcover_control::evaluate_disk_with_gradient;
/// use gvcover_partition::evaluate::Retain;
/// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let agents = [DiskAgent::new([0.2, 2.0], 0.6, 0.1), DiskAgent::new([1.0, 2.2], 0.6, 0.1)];
/// let (d, kind) = (Density::Uniform, DiskPartitionKind::Gv);
/// let (e, g) = evaluate_disk_with_gradient(&region, &d, &agents, kind, &tol, Retain::ReportsOnly).unwrap();
/// assert_eq!(g, disk_gradient(&region, &d, &agents, kind, &tol).unwrap());
/// assert!(e.covered_cells.is_empty());
/// ```
pub fn evaluate_disk_with_gradient(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    retain: Retain,
) -> Result<(Evaluation, Vec<Coord<f64>>), ControlError> {
    check_agents(agents)?;
    let weights = pair_weights(agents, kind);
    let (evaluation, parts) =
        evaluate_disk_visiting(region, density, agents, kind, tol, retain, |j, cell| {
            agent_terms(region, density, agents, &weights, Some(cell), j, tol)
        })?;
    Ok((evaluation, sum_terms(agents.len(), parts)))
}

/// The gradient from each covered cell's terms, summed in index order (so that it does not
/// depend on the threads).
fn sum_terms(n: usize, parts: Vec<Terms>) -> Vec<Coord<f64>> {
    let mut grad = vec![Coord { x: 0.0, y: 0.0 }; n];
    for (j, t) in parts.into_iter().enumerate() {
        grad[j] = grad[j] + t.own;
        for (i, v) in t.pushes {
            grad[i] = grad[i] + v;
        }
    }
    grad
}

/// What the boundary of agent `j`'s covered set `A_j` contributes: to `∂H/∂q_j`, and to the
/// neighbours whose hyperbolas bound it.
struct Terms {
    own: Coord<f64>,
    pushes: Vec<(usize, Coord<f64>)>,
}

fn agent_terms(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    weights: &[PairWeight],
    cell: Option<&CurvedPolygon>,
    j: usize,
    tol: &Tolerance,
) -> Terms {
    let mut terms = Terms {
        own: Coord { x: 0.0, y: 0.0 },
        pushes: Vec::new(),
    };
    let (Some(disk), Some(cell)) = (agents[j].guaranteed_disk(), cell) else {
        return terms;
    };
    if cell.is_empty() {
        return terms;
    }
    let n = agents.len();
    let qj = agents[j].q;
    let mut tags: Vec<usize> = cell
        .edges
        .iter()
        .filter(|e| e.curve != CurveId::NONE)
        .map(|e| e.curve.0 as usize)
        .filter(|&i| i < n && i != j)
        .collect();
    tags.sort_unstable();
    tags.dedup();
    // Each tagged neighbour's boundary: a branch around `q_j` with the cell inside (GV, and AWGV
    // with a non-negative offset) or around `q_i` with the cell outside (AWGV, negative offset).
    let halves: Vec<(usize, PairBoundary)> = tags
        .iter()
        .filter_map(
            |&i| match pair_constraint(qj, weights[j], agents[i].q, weights[i]) {
                PairConstraint::Bounded(b) => Some((i, b)),
                PairConstraint::Empty | PairConstraint::Free => None,
            },
        )
        .collect();
    let pad = 2.0 * tol.chord_m + tol.merge_m;
    let disk_box = Aabb::of_ellipse(&disk, pad);
    let disk_in = |p: Coord<f64>| disk.level(p) <= 0.0;
    // The weights below ask about the cell only at points of the (closed) guaranteed disk. A
    // hyperbola whose boundary cannot meet the disk has one sign over all of it (its level's
    // Lipschitz bound): it is checked once, at the centre, and left out of the weights; if the
    // disk lies outside it, `A_j` is empty.
    let (near_halves, far): (Vec<_>, Vec<_>) = halves
        .iter()
        .partition(|(_, h)| hyperbola_may_meet(h.curve(), disk.center, disk.a + pad));
    if far.iter().any(|(_, h)| h.level(disk.center) > 0.0) {
        return terms;
    }
    let in_cell = |p: Coord<f64>, except: usize| {
        near_halves
            .iter()
            .all(|(i, h)| *i == except || h.level(p) <= 0.0)
    };
    // Likewise for Ω: when a convex Ω holds the corners of the disk's box it holds the box, and
    // the point-in-polygon test per weight evaluation is skipped.
    let in_region = |p: Coord<f64>| region.contains(p);
    let box_in_region = region.is_convex()
        && [
            disk_box.min,
            Coord {
                x: disk_box.max.x,
                y: disk_box.min.y,
            },
            disk_box.max,
            Coord {
                x: disk_box.min.x,
                y: disk_box.max.y,
            },
        ]
        .into_iter()
        .all(in_region);
    let in_omega = |p: Coord<f64>| box_in_region || in_region(p);

    // The guaranteed disk's own boundary.
    {
        let knots = ellipse_knots(&disk, tol);
        let mut cutters = region_cutters(region, &disk_box);
        cutters.extend(
            near_halves
                .iter()
                .map(|(_, h)| Cutter::Hyperbola(*h.curve())),
        );
        cutters.extend(density_cutter(density));
        // A raster's value is part of the weight, so that its jumps are located exactly.
        let weight_at = |p: Coord<f64>| {
            f64::from(u8::from(in_cell(p, usize::MAX) && in_omega(p))) * density.step_factor(p)
        };
        let weight = |t: f64| weight_at(disk.point(t));
        // A run of `GROUP` pieces of the circle strays from its chord by at most `ρ Δt² / 8`;
        // runs that no boundary can meet keep one weight without refinement
        // ([`weighted_knots`]), and with a constant density, whose integral has a closed form,
        // they are single pieces.
        let arc_pad = knots.get(1).map_or(0.0, |&t1| {
            let dt = GROUP as f64 * (t1 - knots[0]);
            disk.a * dt * dt / 8.0
        });
        let (knots, knot_weights, whole) = weighted_knots(
            |t| disk.point(t),
            &knots,
            GROUP,
            arc_pad,
            &cutters,
            pad,
            !density.is_uniform(),
            weight_at,
        );
        // The weight switches where a hyperbola that changes side between the piece's ends
        // crosses the circle (Ω is not in play when it holds the disk's box).
        let locate = |a: f64, b: f64| {
            if !box_in_region {
                return None;
            }
            let (ea, eb) = ((a, disk.point(a)), (b, disk.point(b)));
            let point = |t: f64| disk.point(t);
            near_halves
                .iter()
                .filter_map(|(_, h)| side_change_root(|p| h.level(p), point, ea, eb))
                .reduce(f64::min)
        };
        terms.own = if density.is_uniform() {
            // `∫ φ (γ'_y, −γ'_x) dt = φ (Δγ_y, −Δγ_x)`: the chord between the ends of each piece
            // of weight one, turned clockwise (points taken from the centre, whose coordinates
            // are smaller than the world's).
            let phi = density.value(disk.center);
            let [gx, gy] = integrate_closed(&knots, &knot_weights, weight, locate, |t| {
                let d = disk.point(t) - disk.center;
                [phi * d.y, -phi * d.x]
            });
            Coord { x: gx, y: gy }
        } else {
            let [gx, gy] = integrate_weighted_pieces(
                &knots,
                &knot_weights,
                &whole,
                &GAUSS3,
                &GAUSS5,
                weight,
                locate,
                |t| {
                    let (p, d) = disk.point_and_tangent(t);
                    let phi = density.smooth_factor(p);
                    [phi * d.y, -phi * d.x]
                },
            );
            Coord { x: gx, y: gy }
        };
    }

    // Runs of cell edges on the hyperbola against each neighbour.
    let max_len = STRAIGHT_PIECE_FRACTION * region.extent();
    // All runs against one neighbour are integrated as one range (a constraint can cut one
    // hyperbola's part of the boundary in two; integrating the runs separately would count the
    // widened ends twice where they overlap, and the gap between them has weight zero).
    let all_runs = runs(cell);
    // A hyperbola that cannot meet the disk bounds no part of `A_j` (the weight holds `[γ ∈ C_j]`).
    for &(i, boundary) in &near_halves {
        let h = *boundary.curve();
        let outer = matches!(boundary, PairBoundary::Outer(_));
        let mut run = all_runs.iter().filter(|r| r.curve == i).peekable();
        if run.peek().is_none() {
            continue;
        }
        let mut near = Aabb::empty();
        let mut params = Vec::new();
        for r in run {
            near = near.union(&run_box(&r.points, pad));
            // The parameter grows or falls monotonically along a run, so its two first and two
            // last vertices are the ones that can be the smallest and largest of all runs.
            let m = r.points.len();
            params.extend(
                r.points
                    .iter()
                    .enumerate()
                    .filter(|&(k, _)| k < 2 || k + 2 >= m)
                    .map(|(_, &p)| h.param(p)),
            );
        }
        if !near.overlaps(&disk_box) {
            continue;
        }
        params.retain(|t| t.is_finite());
        params.sort_by(f64::total_cmp);
        params.dedup();
        if params.len() < 2 {
            continue;
        }
        let (first, second) = (params[0], params[1]);
        let (last, before) = (params[params.len() - 1], params[params.len() - 2]);
        // Widened by a piece each way, and by at least two chords of the flattened disk (the
        // speed along the branch is at least `β`): a run that ends on the disk's flattened circle
        // ends up to a sagitta inside the true one, whose crossing the range must hold.
        let widen = 2.0 * disk.a * tol.max_turn_rad / h.beta();
        // ... and cut to the part of the branch in the closed disk, `|t| ≤ T`: the distance from
        // the focus `q_j` of an inner branch is `c cosh t − α` (from the other focus, an outer
        // branch's, `c cosh t + α`). Outside it the weight is zero; and inside it only
        // neighbours whose boundaries meet `∂H_ji` in `C_j` can cross, which a local view holds
        // ([`crate::safe_range_m`]), so the knots do not depend on the agents far from `i`.
        let reach = if outer {
            disk.a - h.alpha()
        } else {
            disk.a + h.alpha()
        };
        let cosh_t = reach / h.c();
        if !(cosh_t >= 1.0) {
            continue;
        }
        let t_disk = cosh_t.acosh();
        let (lo, hi) = (
            (first - (second - first).max(widen)).max(-t_disk),
            (last + (last - before).max(widen)).min(t_disk),
        );
        if !(hi > lo) {
            continue;
        }
        // Quadrature knots: the flattening's chord bound, but turns of up to
        // `QUADRATURE_TURN_RAD` (all Gauss-Legendre needs), so a few pieces where the cell has a
        // vertex every 0.015 rad.
        let quadrature = Tolerance {
            max_turn_rad: tol.max_turn_rad.max(QUADRATURE_TURN_RAD),
            ..*tol
        };
        let mut arc = Vec::new();
        h.flatten_arc(-t_disk, t_disk, &quadrature, &mut arc);
        let grid: Vec<(f64, Coord<f64>)> = std::iter::once((-t_disk, h.point(-t_disk)))
            .chain(arc.iter().map(|&(p, t)| (t, p)))
            .chain(std::iter::once((t_disk, h.point(t_disk))))
            .collect();
        // The knots are those of the whole part of the branch in the disk, `|t| ≤ T`, a function
        // of the pair and the disk alone, and `[lo, hi]` only chooses which of its pieces are
        // integrated: those that meet it. It cannot be the knots' range itself: the runs' ends
        // are vertices of `j`'s flattened covered cell, placed by every clip of that cell. A
        // neighbour of `j` beyond the safe range of `i` that cuts the box around `C_j` (not
        // `∂H_ji ∩ C_j`) changes the polygon that the boundaries clipped after it are flattened
        // across, and so their chords and the vertices where they end a run, by up to the
        // flattening's accuracy; knots that followed them gave a local view an integral a few
        // ulps off the full-information one (`crates/control/tests/local.rs`). Where two views
        // choose different pieces, those only one of them integrates lie outside the other's
        // widened runs, where the weight is zero, and the pieces both integrate have the same
        // knots, weights and terms, so the sums agree bit for bit.
        let from = grid.partition_point(|&(t, _)| t <= lo).saturating_sub(1);
        let to = grid.partition_point(|&(t, _)| t < hi).min(grid.len() - 1);
        let knots = &grid[from..=to];
        // Nearly straight parts of a hyperbola have long flattening pieces, and straight
        // (Voronoi) boundaries none at all; the integrand varies on the scale of the distance to
        // the foci, so pieces are kept short for the quadrature (each piece is split on its own,
        // so the shared pieces above stay the same). A uniform density needs none: its integral
        // has a closed form ([`focal_antiderivative`]), and the knots only have to separate
        // crossings, for which the flattening's chord bound is enough.
        let subdivided;
        let knots = if density.is_uniform() {
            knots
        } else {
            subdivided = subdivide_long(|t| h.point(t), knots, max_len);
            &subdivided[..]
        };
        // The chords between the knots lie in the knots' box: an edge of `Ω` that misses the box
        // cannot cross them, nor a hyperbola that misses the box's circumscribed disk.
        let knot_box = knots.iter().fold(Aabb::empty(), |b, &(_, p)| {
            b.union(&Aabb::of_segment(p, p, pad))
        });
        let mut cutters = region_cutters(region, &knot_box);
        cutters.push(Cutter::Ellipse(disk, disk_box));
        let (centre, half_diagonal) = knot_box.circumscribed();
        cutters.extend(
            near_halves
                .iter()
                .filter(|(k, g)| *k != i && hyperbola_may_meet(g.curve(), centre, half_diagonal))
                .map(|(_, g)| Cutter::Hyperbola(*g.curve())),
        );
        cutters.extend(density_cutter(density));
        let refined =
            refine_knots_with_points(|t| h.point(t), |p| h.param(p), knots, &cutters, pad);
        let qi = agents[i].q;
        let weight_at = |p: Coord<f64>| {
            f64::from(u8::from(disk_in(p) && in_cell(p, i) && in_omega(p))) * density.step_factor(p)
        };
        let weight = |t: f64| weight_at(h.point(t));
        let knots: Vec<f64> = refined.iter().map(|&(t, _)| t).collect();
        let knot_weights: Vec<f64> = refined.iter().map(|&(_, p)| weight_at(p)).collect();
        // Along the hyperbola the weight switches at the disk's circle or at another hyperbola.
        let locate = |a: f64, b: f64| {
            if !box_in_region {
                return None;
            }
            let (ea, eb) = ((a, h.point(a)), (b, h.point(b)));
            let point = |t: f64| h.point(t);
            let disk_root = side_change_root(|p| disk.level(p), point, ea, eb);
            near_halves
                .iter()
                .filter(|(k, _)| *k != i)
                .filter_map(|(_, g)| side_change_root(|p| g.level(p), point, ea, eb))
                .chain(disk_root)
                .reduce(f64::min)
        };
        // An outer boundary's branch has the neighbour as its own focus: the closed form and the
        // integrand give the two halves the other way round.
        let (qa, qb) = if outer { (qi, qj) } else { (qj, qi) };
        let v = if density.is_uniform() {
            let phi = density.value(qj);
            integrate_closed(&knots, &knot_weights, weight, locate, |t| {
                focal_antiderivative(&h, t).map(|g| phi * g)
            })
        } else {
            integrate_weighted_pieces(
                &knots,
                &knot_weights,
                &[],
                &GAUSS5,
                &GAUSS5,
                weight,
                locate,
                |t| {
                    let (p, f) = focal_integrand(&h, qa, qb, t);
                    f.map(|f| density.smooth_factor(p) * f)
                },
            )
        };
        let v = if outer { [v[2], v[3], v[0], v[1]] } else { v };
        terms.own = terms.own + Coord { x: v[0], y: v[1] };
        terms.pushes.push((i, Coord { x: -v[2], y: -v[3] }));
    }
    terms
}

/// The point at parameter `t` of `∂H_ji` (`h`, built from the cell's owner `q_j` and the
/// neighbour `q_i`) and there `|γ'| (u_j, u_i) / ‖u_j − u_i‖`, the hyperbolic terms of the module
/// docs without the density, as `[own x, own y, neighbour x, neighbour y]`. Zero where the two
/// directions coincide to rounding (only far out on the asymptotes).
fn focal_integrand(
    h: &HyperbolicHalfPlane,
    qj: Coord<f64>,
    qi: Coord<f64>,
    t: f64,
) -> (Coord<f64>, [f64; 4]) {
    let (p, d) = h.point_and_tangent(t);
    let speed = fast_hypot(d.x, d.y);
    let (uj, ui) = (unit(p - qj), unit(p - qi));
    let den = fast_hypot((uj - ui).x, (uj - ui).y);
    if !(den > 0.0) || !den.is_finite() {
        return (p, [0.0; 4]);
    }
    let s = speed / den;
    (p, [s * uj.x, s * uj.y, s * ui.x, s * ui.y])
}

/// An antiderivative in `t` of [`focal_integrand`]: its integral over `[t0, t1]` is
/// `G(t1) − G(t0)`, exactly.
///
/// In the pair frame the branch is `γ = (−α cosh t, β sinh t)` with the owner's focus at
/// `(−c, 0)`, and these are elliptic coordinates `(c cosh μ cos ν, c sinh μ sin ν)` with `μ = t`
/// and `sin ν = β / c`. Split `u_j = ((u_j + u_i) + (u_j − u_i)) / 2` (and `u_i` with the second
/// part negated). `(u_j − u_i)/‖u_j − u_i‖` is the outward unit normal, so its part integrates to
/// half the chord turned clockwise, `(Δγ_y, −Δγ_x) / 2`. `u_j + u_i` is the gradient of
/// `‖γ − q_j‖ + ‖γ − q_i‖ = 2c cosh μ`, tangent to the branch, and the ratio of the two gradients'
/// norms is `|sinh μ| / sin ν`, so the first part is `(c sinh t / (2β)) γ'(t) dt
/// = (c / (2β)) (−α sinh² t, β sinh t cosh t) dt`, whose antiderivative is
/// `(c / (2β)) (−α (sinh t cosh t − t) / 2, β sinh² t / 2)`.
fn focal_antiderivative(h: &HyperbolicHalfPlane, t: f64) -> [f64; 4] {
    let (alpha, beta, c) = (h.alpha(), h.beta(), h.c());
    // One `expm1` for both, with `sinh` accurate relatively near 0 too.
    let em1 = t.exp_m1();
    let e = em1 + 1.0;
    let (sinh, cosh) = (0.5 * (em1 + em1 / e), 0.5 * (e + 1.0 / e));
    let k = c / (2.0 * beta);
    let along = Coord {
        x: -0.5 * k * alpha * (sinh * cosh - t),
        y: 0.5 * k * beta * sinh * sinh,
    };
    // The point relative to the centre (a constant offset would cancel, but costs rounding).
    let at = Coord {
        x: -alpha * cosh,
        y: beta * sinh,
    };
    let ex = h.axis();
    let world = |l: Coord<f64>| Coord {
        x: l.x * ex.x - l.y * ex.y,
        y: l.x * ex.y + l.y * ex.x,
    };
    let (along, at) = (world(along), world(at));
    let normal = Coord {
        x: 0.5 * at.y,
        y: -0.5 * at.x,
    };
    [
        along.x + normal.x,
        along.y + normal.y,
        along.x - normal.x,
        along.y - normal.y,
    ]
}

fn unit(v: Coord<f64>) -> Coord<f64> {
    let n = fast_hypot(v.x, v.y);
    if n > 0.0 {
        Coord {
            x: v.x / n,
            y: v.y / n,
        }
    } else {
        Coord { x: 0.0, y: 0.0 }
    }
}

fn run_box(points: &[Coord<f64>], pad: f64) -> Aabb {
    let mut b = Aabb::of_segment(points[0], points[0], pad);
    for p in points {
        b.min.x = b.min.x.min(p.x - pad);
        b.min.y = b.min.y.min(p.y - pad);
        b.max.x = b.max.x.max(p.x + pad);
        b.max.y = b.max.y.max(p.y + pad);
    }
    b
}

/// A maximal cyclic run of consecutive cell edges on one neighbour's hyperbola.
///
/// The edge tags' parameters are not used: where a later clip splits a straight edge, its tag's
/// parameters are interpolated linearly, and along a straight GV boundary the parameter is not
/// proportional to the length (`y = β sinh t`).
struct Run {
    /// The neighbour.
    curve: usize,
    /// The vertices from the run's first start to its last end.
    points: Vec<Coord<f64>>,
}

/// The cell's runs of edges tagged with a neighbour ([`Run`]).
fn runs(cell: &CurvedPolygon) -> Vec<Run> {
    let m = cell.edges.len();
    if m == 0 || cell.points.len() != m {
        return Vec::new();
    }
    // Start after a change of curve, so that no run wraps around the start.
    let start = (0..m)
        .find(|&k| cell.edges[k].curve != cell.edges[(k + m - 1) % m].curve)
        .unwrap_or(0);
    let mut out = Vec::new();
    let mut k = 0;
    while k < m {
        let e = (start + k) % m;
        let curve = cell.edges[e].curve;
        let mut len = 1;
        while k + len < m && cell.edges[(start + k + len) % m].curve == curve {
            len += 1;
        }
        if curve != CurveId::NONE {
            out.push(Run {
                curve: curve.0 as usize,
                points: (0..=len)
                    .map(|s| cell.points[(start + k + s) % m])
                    .collect(),
            });
        }
        k += len;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form agrees with Gauss–Legendre quadrature of the integrand on many short
    /// pieces, for GV pairs of every shape (nearly straight, strongly curved, the Voronoi
    /// bisector), either branch direction, and intervals on both sides of the vertex.
    #[test]
    fn focal_antiderivative_integrates_the_integrand() {
        let mut checked = 0;
        for (qj, rj, qi, ri) in [
            ((0.0, 0.0), 0.05, (1.0, 0.0), 0.05),
            ((0.3, -0.2), 0.4, (1.1, 0.5), 0.2),
            ((2.0, 1.0), 0.0, (-1.0, 3.0), 0.0),
            ((-0.5, 0.7), 0.01, (-0.4, -1.3), 0.6),
        ] {
            let (qj, qi) = (Coord { x: qj.0, y: qj.1 }, Coord { x: qi.0, y: qi.1 });
            let h = HyperbolicHalfPlane::new(qj, rj, qi, ri);
            for (t0, t1) in [
                (-0.3, 0.4),
                (0.0, 1.5),
                (-2.0, -0.7),
                (1e-4, 2e-4),
                (-1.0, 2.5),
            ] {
                let n = 4000;
                let mut quad = [0.0; 4];
                for k in 0..n {
                    let (a, b) = (
                        t0 + (t1 - t0) * k as f64 / n as f64,
                        t0 + (t1 - t0) * (k + 1) as f64 / n as f64,
                    );
                    for &(s, w) in &GAUSS5 {
                        let (_, f) = focal_integrand(&h, qj, qi, a + s * (b - a));
                        for c in 0..4 {
                            quad[c] += w * (b - a) * f[c];
                        }
                    }
                }
                let (g0, g1) = (focal_antiderivative(&h, t0), focal_antiderivative(&h, t1));
                let scale = quad.iter().map(|v| v.abs()).fold(1e-300, f64::max);
                for c in 0..4 {
                    let closed = g1[c] - g0[c];
                    assert!(
                        (closed - quad[c]).abs() <= 1e-12 * scale,
                        "component {c} on [{t0}, {t1}]: closed form {closed}, quadrature {}",
                        quad[c]
                    );
                }
                checked += 1;
            }
        }
        assert_eq!(checked, 20);
    }
}
