//! Degenerate configurations (issue 5): coincident and collinear agents, tangent uncertainty
//! disks, footprints outside the region or covering all of it, very thin regions, coordinates from
//! `1e-3` to `1e5` metres. Every test asserts the mathematically right answer (areas from closed
//! forms, emptiness, tiling sums), not only the absence of a panic.

use gvcover_geometry::boolean::multi_area;
use gvcover_geometry::{CurveId, CurvedPolygon, Density, Ellipse, Gaussian, Region, Tolerance};
use gvcover_partition::{
    DiskPartitionKind, Evaluation, PartitionError, PtzAgent, evaluate_disk, evaluate_ptz, gv_cells,
};
use gvcover_sensing::{DiskAgent, PtzPose, SensingError, Uncertainty, quality};

use crate::common::{c, paper_camera, square};

fn disk(x: f64, y: f64, rs: f64, ru: f64) -> DiskAgent {
    DiskAgent {
        q: c(x, y),
        radius_m: rs,
        uncertainty_m: ru,
    }
}

fn nadir(x: f64, y: f64, z: f64, fov_deg: f64, rq: f64, rz: f64) -> PtzAgent {
    PtzAgent {
        pose: PtzPose {
            q: c(x, y),
            z_m: z,
            pan_rad: 0.0,
            tilt_rad: 0.0,
            half_fov_rad: fov_deg.to_radians(),
        },
        uncertainty: Uncertainty {
            horizontal_m: rq,
            vertical_m: rz,
        },
    }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Region {
    Region::new(vec![c(x0, y0), c(x1, y0), c(x1, y1), c(x0, y1)], vec![]).unwrap()
}

/// The L of a 10 m × 1e-3 m bar along x and one along y, meeting at the origin.
fn thin_l() -> Region {
    let w = 1e-3;
    Region::new(
        vec![
            c(0.0, 0.0),
            c(10.0, 0.0),
            c(10.0, w),
            c(w, w),
            c(w, 10.0),
            c(0.0, 10.0),
        ],
        vec![],
    )
    .unwrap()
}

fn uniform_disk(region: &Region, agents: &[DiskAgent], kind: DiskPartitionKind) -> Evaluation {
    let tol = Tolerance::for_extent(region.extent());
    evaluate_disk(region, &Density::Uniform, agents, kind, &tol).unwrap()
}

fn uniform_ptz(region: &Region, agents: &[PtzAgent]) -> Evaluation {
    let tol = Tolerance::for_extent(region.extent());
    evaluate_ptz(region, &Density::Uniform, &paper_camera(), agents, &tol).unwrap()
}

/// `Σ cells + Σ ties + neutral` of an evaluation.
fn tiled(e: &Evaluation) -> f64 {
    e.agents.iter().map(|a| a.cell_measure).sum::<f64>()
        + e.ties.iter().map(|t| t.measure).sum::<f64>()
        + e.neutral_measure
}

/// The area error boolean operations may introduce on a result of perimeter `perimeter_m`:
/// i_overlay snaps to an integer grid of about `extent · 2^-27`, each vertex by at most one cell.
fn snap_slack(region: &Region, perimeter_m: f64) -> f64 {
    region.extent() * 2f64.powi(-27) * perimeter_m
}

fn close(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

/// `∫_{-Y}^{Y} sqrt(1 + y²/β²) dy`.
fn sqrt_integral(beta: f64, y: f64) -> f64 {
    y * (1.0 + y * y / (beta * beta)).sqrt() + beta * (y / beta).asinh()
}

/// Radius of the guaranteed footprint of a nadir camera: the low footprint `(z − r^z) tan δ`
/// eroded by `r^q` (paper erosion shrinks the radius).
fn nadir_radius(a: &PtzAgent) -> f64 {
    (a.pose.z_m - a.uncertainty.vertical_m) * a.pose.half_fov_rad.tan() - a.uncertainty.horizontal_m
}

// --- Coincident agents -----------------------------------------------------------------------

#[test]
fn coincident_agents_with_uncertainty_get_empty_cells_and_do_not_change_a_third() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let three = [
        disk(2.0, 2.0, 0.8, 0.1),
        disk(2.0, 2.0, 0.8, 0.1),
        disk(4.0, 4.5, 0.8, 0.1),
    ];
    let two = [three[0], three[2]];
    let g3 = gv_cells(&region, &three, DiskPartitionKind::Gv, &tol).unwrap();
    let g2 = gv_cells(&region, &two, DiskPartitionKind::Gv, &tol).unwrap();
    // Their uncertainty disks coincide (c = 0 < α): both cells are empty, by definition.
    assert!(g3.cells[0].0.is_empty() && g3.cells[1].0.is_empty());
    // The third agent's cell is the same against one copy or two.
    let (a3, a2) = (multi_area(&g3.cells[2]), multi_area(&g2.cells[1]));
    assert!(a2 > 10.0, "{a2}");
    assert!(close(a3, a2, 1e-12), "{a3} vs {a2}");
    let e = uniform_disk(&region, &three, DiskPartitionKind::Gv);
    assert_eq!(e.agents[0].covered_measure, 0.0);
    assert_eq!(e.agents[1].covered_measure, 0.0);
    // The third agent's guaranteed disk (radius 0.7) lies in its cell: H is that disk.
    let d = std::f64::consts::PI * 0.7 * 0.7;
    assert!(close(e.h, d, 1e-4), "{} vs {d}", e.h);
    assert!(close(tiled(&e), 36.0, 1e-9), "{}", tiled(&e));
}

#[test]
fn coincident_identical_cameras_form_one_tie_over_their_footprint() {
    let region = square(6.0);
    let a = nadir(3.0, 3.0, 1.0, 20.0, 0.05, 0.05);
    let e = uniform_ptz(&region, &[a, a]);
    assert_eq!(e.ties.len(), 1, "{:?}", e.ties);
    assert_eq!(e.ties[0].agents, vec![0, 1]);
    let r = nadir_radius(&a);
    // Mathematically empty; the difference of two identical polygons may keep snapping dust.
    let dust = snap_slack(&region, 2.0 * std::f64::consts::PI * r);
    assert!(
        e.agents[0].cell_measure <= dust,
        "{}",
        e.agents[0].cell_measure
    );
    assert!(
        e.agents[1].cell_measure <= dust,
        "{}",
        e.agents[1].cell_measure
    );
    let disk = std::f64::consts::PI * r * r;
    assert!(
        close(e.ties[0].measure, disk, 1e-4),
        "{} vs {disk}",
        e.ties[0].measure
    );
    let f = quality(&paper_camera().limits, &a.pose, &a.uncertainty).unwrap();
    assert!(close(e.h, f * disk, 1e-4), "{} vs {}", e.h, f * disk);
    assert!(close(e.coverage, disk / 36.0, 1e-4));
    assert!(close(tiled(&e), 36.0, 1e-7), "{}", tiled(&e));
}

// --- Collinear agents ------------------------------------------------------------------------

#[test]
fn agents_on_a_diagonal_get_voronoi_bands_cut_by_the_bisectors() {
    // Bisectors x + y = 4 and x + y = 8: triangles of area 8 at the corners, 20 between.
    let region = square(6.0);
    let agents = [
        disk(1.0, 1.0, 0.5, 0.0),
        disk(3.0, 3.0, 0.5, 0.0),
        disk(5.0, 5.0, 0.5, 0.0),
    ];
    let e = uniform_disk(&region, &agents, DiskPartitionKind::Voronoi);
    for (a, want) in e.agents.iter().zip([8.0, 20.0, 8.0]) {
        assert!(
            close(a.cell_measure, want, 1e-12),
            "{} vs {want}",
            a.cell_measure
        );
    }
    assert!(e.neutral_measure < 1e-12);
}

#[test]
fn collinear_gv_cells_match_their_hyperbolic_closed_forms() {
    // Agents at x = −2, 0, 2 on the x axis, each with r = 0.3, in the square [−10, 10]². The end
    // agents' cells are bounded by the branch against the middle one alone (foci 2 apart,
    // α = 0.3, β² = 1 − α²); the middle cell is the lens between two such branches, pinched off
    // where 2α sqrt(1 + y²/β²) reaches 2.
    let l = 10.0;
    let region = rect(-l, -l, l, l);
    let alpha: f64 = 0.3;
    let beta = (1.0 - alpha * alpha).sqrt();
    let agents = [
        disk(-2.0, 0.0, 1.0, alpha),
        disk(0.0, 0.0, 1.0, alpha),
        disk(2.0, 0.0, 1.0, alpha),
    ];
    let tol = Tolerance::for_extent(region.extent());
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
    // End cell: ∫_{−L}^{L} (x_b(y) + L) dy with x_b = −1 − α sqrt(1 + y²/β²).
    let end = 2.0 * l * (l - 1.0) - alpha * sqrt_integral(beta, l);
    // Middle cell: ∫_{−Y}^{Y} (2 − 2α sqrt(1 + y²/β²)) dy, Y = β sqrt(1/α² − 1).
    let y_max = beta * (1.0 / (alpha * alpha) - 1.0).sqrt();
    let middle = 4.0 * y_max - 2.0 * alpha * sqrt_integral(beta, y_max);
    let areas: Vec<f64> = cells.cells.iter().map(multi_area).collect();
    // Flattened arcs are inscribed chords within chord_m of the curve: each cell is smaller than
    // its closed form by at most chord_m times the length of its curved boundary (≤ 2 × 22 m).
    let within =
        |got: f64, want: f64| got <= want * (1.0 + 1e-12) && got >= want - 44.0 * tol.chord_m;
    assert!(within(areas[0], end), "{} vs {end}", areas[0]);
    assert!(within(areas[2], end), "{} vs {end}", areas[2]);
    assert!(within(areas[1], middle), "{} vs {middle}", areas[1]);
    assert!(close(areas[0], areas[2], 1e-9), "mirror images: {areas:?}");
    let top = cells.cells[1]
        .0
        .iter()
        .flat_map(|p| p.exterior().0.iter())
        .map(|p| p.y)
        .fold(f64::MIN, f64::max);
    assert!(
        (top - y_max).abs() < 1e-3,
        "the middle cell ends at y = {top}, not {y_max}"
    );
}

// --- Tangent uncertainty disks ---------------------------------------------------------------

/// Area of the GV cell of the left agent of a pair at `∓cc` with radii summing to `2α`, in the
/// square `[−L, L]²`, for `β = sqrt(cc² − α²)` small enough that the branch leaves through the
/// left edge: `2β ∫_α^L sqrt(x²/α² − 1) dx`.
fn thin_pair_area(alpha: f64, cc: f64, l: f64) -> f64 {
    let beta = (cc * cc - alpha * alpha).sqrt();
    let s = (l * l - alpha * alpha).sqrt();
    2.0 * beta / (2.0 * alpha) * (l * s - alpha * alpha * ((l + s) / alpha).ln())
}

#[test]
fn tangent_uncertainty_disks_give_empty_cells_and_a_small_gap_gives_thin_ones() {
    let l = 3.0;
    let region = rect(-l, -l, l, l);
    let tol = Tolerance::for_extent(region.extent());
    let alpha = 0.25;
    let pair = |gap: f64| {
        let cc = alpha + gap / 2.0;
        [disk(-cc, 0.0, 1.0, alpha), disk(cc, 0.0, 1.0, alpha)]
    };
    // Exactly r_i + r_j apart (c = α, also with unequal radii 0.1 + 0.4): empty by c ≤ α.
    let g = gv_cells(&region, &pair(0.0), DiskPartitionKind::Gv, &tol).unwrap();
    assert!(g.cells.iter().all(|c| c.0.is_empty()));
    let unequal = [disk(-0.25, 0.0, 1.0, 0.1), disk(0.25, 0.0, 1.0, 0.4)];
    let g = gv_cells(&region, &unequal, DiskPartitionKind::Gv, &tol).unwrap();
    assert!(g.cells.iter().all(|c| c.0.is_empty()));
    let e = uniform_disk(&region, &pair(0.0), DiskPartitionKind::Gv);
    assert_eq!(e.h, 0.0);
    assert!(close(e.neutral_measure, 36.0, 1e-12));
    // 1 mm apart: thin cells around the rays x ≤ −α and x ≥ α, of the closed-form area.
    let g = gv_cells(&region, &pair(1e-3), DiskPartitionKind::Gv, &tol).unwrap();
    let want = thin_pair_area(alpha, alpha + 5e-4, l);
    for cell in &g.cells {
        let a = multi_area(cell);
        assert!(close(a, want, 1e-3), "{a} vs {want}");
    }
    // 1e-9 m apart: still non-empty, and no larger than the closed form (polygons are inscribed).
    let g = gv_cells(&region, &pair(1e-9), DiskPartitionKind::Gv, &tol).unwrap();
    let want = thin_pair_area(alpha, alpha + 5e-10, l);
    for cell in &g.cells {
        let a = multi_area(cell);
        assert!(a > 0.0 && a <= want * (1.0 + 1e-9), "{a} vs {want}");
    }
}

// --- Footprints outside the region or covering all of it ------------------------------------

#[test]
fn disk_footprint_outside_the_region_covers_nothing_but_keeps_its_voronoi_cell() {
    let region = square(6.0);
    // Agent 1 is 1 m beyond the right edge with a 0.5 m guaranteed disk.
    let agents = [disk(2.0, 3.0, 1.0, 0.0), disk(7.0, 3.0, 0.5, 0.0)];
    let e = uniform_disk(&region, &agents, DiskPartitionKind::Voronoi);
    // Bisector x = 4.5: cells of 27 and 9 m².
    assert!(close(e.agents[0].cell_measure, 27.0, 1e-12));
    assert!(close(e.agents[1].cell_measure, 9.0, 1e-12));
    assert_eq!(e.agents[1].covered_measure, 0.0);
    let d = std::f64::consts::PI;
    assert!(close(e.h, d, 1e-4), "{}", e.h);
    assert!(close(e.coverage, d / 36.0, 1e-4));
    // H over both guaranteed disks (π + π/4): the outside one counts against the quality ratio.
    assert!(
        close(e.quality_ratio, d / (1.25 * d), 1e-4),
        "{}",
        e.quality_ratio
    );
}

#[test]
fn footprints_covering_the_whole_region_give_full_coverage() {
    let region = square(1.0);
    // Disk: a 100 m guaranteed disk over a 1 m square.
    let e = uniform_disk(
        &region,
        &[disk(0.5, 0.5, 100.0, 0.1)],
        DiskPartitionKind::Gv,
    );
    assert!(close(e.coverage, 1.0, 1e-12), "{}", e.coverage);
    assert!(close(e.h, 1.0, 1e-12), "{}", e.h);
    assert!(e.neutral_measure < 1e-12);
    let g = std::f64::consts::PI * 99.9 * 99.9;
    assert!(close(e.quality_ratio, 1.0 / g, 1e-4), "{}", e.quality_ratio);
    // PTZ: a nadir camera at 2.2 m with δ = 35° sees a disk of radius about 1.45 m, which holds
    // the square (corner distance 0.71 m): coverage 1, H = f.
    let a = nadir(0.5, 0.5, 2.2, 35.0, 0.05, 0.05);
    assert!(nadir_radius(&a) > 1.4);
    let e = uniform_ptz(&region, &[a]);
    let f = quality(&paper_camera().limits, &a.pose, &a.uncertainty).unwrap();
    assert!(close(e.coverage, 1.0, 1e-12), "{}", e.coverage);
    assert!(close(e.h, f, 1e-12), "{} vs {f}", e.h);
    assert!(close(e.agents[0].cell_measure, 1.0, 1e-12));
    assert!(e.neutral_measure < 1e-12);
}

#[test]
fn camera_far_outside_the_region_changes_nothing() {
    // Regression: the neutral zone was Ω minus the union of *all* guaranteed footprints, and one
    // 1e5 m away widened the union's snapping grid (4.7e-6 m² off in a 6 m square).
    let region = square(6.0);
    let a = nadir(3.0, 3.0, 1.0, 20.0, 0.05, 0.05);
    let far = nadir(1e5, -1e5, 2.0, 30.0, 0.05, 0.05);
    let alone = uniform_ptz(&region, &[a]);
    let both = uniform_ptz(&region, &[a, far]);
    assert_eq!(both.agents[1].cell_measure, 0.0);
    assert!(close(both.h, alone.h, 1e-12), "{} vs {}", both.h, alone.h);
    assert!(close(both.coverage, alone.coverage, 1e-12));
    assert!(
        close(both.neutral_measure, alone.neutral_measure, 1e-12),
        "{} vs {}",
        both.neutral_measure,
        alone.neutral_measure
    );
}

// --- Very thin regions -----------------------------------------------------------------------

#[test]
fn sliver_region_is_tiled_and_covered_exactly() {
    // 10 m × 1 mm.
    let w = 1e-3;
    let region = rect(0.0, 0.0, 10.0, w);
    assert!(close(region.area(), 10.0 * w, 1e-12));
    let agents = [disk(2.5, w / 2.0, 1.0, 0.0), disk(7.5, w / 2.0, 1.0, 0.0)];
    for kind in [DiskPartitionKind::Voronoi, DiskPartitionKind::Gv] {
        let e = uniform_disk(&region, &agents, kind);
        for a in &e.agents {
            assert!(close(a.cell_measure, 5.0 * w, 1e-9), "{}", a.cell_measure);
            // Each guaranteed disk covers 2 m of the strip's length (up to the flattening).
            assert!(
                close(a.covered_measure, 2.0 * w, 2e-4),
                "{}",
                a.covered_measure
            );
        }
        assert!(close(e.coverage, 0.4, 2e-4), "{}", e.coverage);
    }
    // A nadir camera over the middle: its guaranteed disk crosses the strip over 2ρ.
    let a = nadir(5.0, w / 2.0, 1.0, 20.0, 0.05, 0.05);
    let rho = nadir_radius(&a);
    let e = uniform_ptz(&region, &[a]);
    assert!(
        close(e.agents[0].cell_measure, 2.0 * rho * w, 2e-4),
        "{} vs {}",
        e.agents[0].cell_measure,
        2.0 * rho * w
    );
    let slack = snap_slack(&region, 20.0);
    assert!((tiled(&e) - 10.0 * w).abs() <= slack, "{}", tiled(&e));
}

#[test]
fn l_region_with_a_millimetre_corridor_is_split_along_its_diagonal() {
    let region = thin_l();
    let w = 1e-3;
    let area = 2.0 * 10.0 * w - w * w;
    assert!(close(region.area(), area, 1e-12));
    // Symmetric agents about y = x: the bisector is the diagonal, the cells are mirror images.
    let agents = [disk(5.0, w / 2.0, 0.5, 0.0), disk(w / 2.0, 5.0, 0.5, 0.0)];
    for kind in [DiskPartitionKind::Voronoi, DiskPartitionKind::Gv] {
        let e = uniform_disk(&region, &agents, kind);
        for a in &e.agents {
            assert!(
                (a.cell_measure - area / 2.0).abs() <= snap_slack(&region, 20.0),
                "{:?}: {} vs {}",
                kind,
                a.cell_measure,
                area / 2.0
            );
            assert!(
                close(a.covered_measure, 1.0 * w, 2e-4),
                "{}",
                a.covered_measure
            );
        }
        assert!((tiled(&e) - area).abs() <= 2.0 * snap_slack(&region, 40.0));
    }
    // A camera over the corner covers both arms: ρ of each arm (minus the shared w × w square).
    let a = nadir(0.0, 0.0, 1.0, 20.0, 0.05, 0.0);
    let rho = nadir_radius(&a);
    let e = uniform_ptz(&region, &[a]);
    let want = 2.0 * rho * w - w * w;
    assert!(
        close(e.agents[0].cell_measure, want, 2e-4),
        "{} vs {want}",
        e.agents[0].cell_measure
    );
    assert!((tiled(&e) - area).abs() <= 2.0 * snap_slack(&region, 40.0));
}

// --- Coordinates from 1e-3 to 1e5 metres -----------------------------------------------------

#[test]
fn cells_scale_with_the_region_from_millimetres_to_hundred_kilometres() {
    // The collinear-strip configuration and a GV pair, scaled by s and moved to (o, o).
    for (s, o) in [(1e-3, 0.0), (1.0, 0.0), (1.0, 1e5), (1e4, 0.0), (1e3, 1e5)] {
        let p = |x: f64, y: f64| c(o + s * x, o + s * y);
        let region = Region::new(
            vec![p(0.0, 0.0), p(6.0, 0.0), p(6.0, 6.0), p(0.0, 6.0)],
            vec![],
        )
        .unwrap();
        let strips: Vec<DiskAgent> = (0..5)
            .map(|k| DiskAgent {
                q: p(0.5 + k as f64, 3.0),
                radius_m: 0.3 * s,
                uncertainty_m: 0.0,
            })
            .collect();
        let e = uniform_disk(&region, &strips, DiskPartitionKind::Voronoi);
        for (a, want) in e.agents.iter().zip([6.0, 6.0, 6.0, 6.0, 12.0]) {
            assert!(
                close(a.cell_measure, want * s * s, 1e-9),
                "s {s}, o {o}: {} vs {}",
                a.cell_measure,
                want * s * s
            );
        }
        // A GV pair: the cell areas, relative to s², do not depend on s or o.
        let pair = [
            DiskAgent {
                q: p(2.0, 3.0),
                radius_m: 1.0 * s,
                uncertainty_m: 0.2 * s,
            },
            DiskAgent {
                q: p(4.0, 3.5),
                radius_m: 1.0 * s,
                uncertainty_m: 0.4 * s,
            },
        ];
        let e = uniform_disk(&region, &pair, DiskPartitionKind::Gv);
        let unit = uniform_disk(
            &square(6.0),
            &[disk(2.0, 3.0, 1.0, 0.2), disk(4.0, 3.5, 1.0, 0.4)],
            DiskPartitionKind::Gv,
        );
        for (a, u) in e.agents.iter().zip(&unit.agents) {
            assert!(
                close(a.cell_measure / (s * s), u.cell_measure, 1e-6),
                "s {s}, o {o}: {} vs {}",
                a.cell_measure / (s * s),
                u.cell_measure
            );
        }
        assert!(
            (e.coverage - unit.coverage).abs() < 1e-6,
            "s {s}, o {o}: {} vs {}",
            e.coverage,
            unit.coverage
        );
    }
}

// --- Fuzz regressions ------------------------------------------------------------------------

/// Found by the `partition` fuzz target: a sensing radius of 2e174 m in a non-convex region sent
/// polygons with coordinates beyond i_overlay's range (2^500) into a boolean operation, which
/// panicked ("Invalid adapter bounds: CoordinatesOutOfRange").
#[test]
fn sensing_radius_beyond_boolean_range_does_not_panic() {
    let region = thin_l();
    let agents = [
        disk(12.0, 12.0, 4.0, 1.0),
        disk(3.8e-85, -2.0, 2.0368102562526588e174, 0.4197299153124285),
        disk(-2.0, -2.0, 0.0, 0.0),
    ];
    for kind in [DiskPartitionKind::Voronoi, DiskPartitionKind::Gv] {
        let e = uniform_disk(&region, &agents, kind);
        assert!(e.h.is_finite() && e.h >= 0.0, "{}", e.h);
        assert!((0.0..=1.0).contains(&e.coverage), "{}", e.coverage);
        assert!(e.quality_ratio.is_finite());
        // The cells still tile Ω whatever the radii (the partition ignores them for Voronoi).
        if kind == DiskPartitionKind::Voronoi {
            let sum: f64 = e.agents.iter().map(|a| a.cell_measure).sum();
            assert!(
                (sum - region.area()).abs() <= snap_slack(&region, 40.0),
                "{sum} vs {}",
                region.area()
            );
        }
    }
}

/// Found by the `partition` fuzz target: one guaranteed disk of radius 1e6 m over the L with a
/// 1 mm corridor reported a coverage of 1.95. The disk's polygon went into a boolean operation with
/// Ω as it was, and i_overlay's snapping grid, which scales with the operands' extent (here about
/// 0.015 m), was wider than the corridor.
#[test]
fn disk_much_larger_than_a_thin_region_covers_it_once() {
    let region = thin_l();
    let slack = snap_slack(&region, 40.0) / region.area();
    for others in [
        vec![],
        vec![disk(12.0, 12.0, 4.0, 1.0)],
        vec![disk(5.0, 5.0, 1.0, 1.0)],
    ] {
        let mut agents = vec![disk(-2.0, -2.0, 1e6, 1.0)];
        agents.extend(others);
        for kind in [DiskPartitionKind::Voronoi, DiskPartitionKind::Gv] {
            let e = uniform_disk(&region, &agents, kind);
            assert!(
                (e.coverage - 1.0).abs() <= slack,
                "{kind:?}: coverage {}",
                e.coverage
            );
        }
    }
    // The same for a camera flying at 1e5 m (within limits that allow it): its footprint holds Ω.
    let cam = nadir(5.0, 5.0, 1e5, 30.0, 0.05, 0.05);
    let mut high = paper_camera();
    high.limits.z_max_m = 2e5;
    let tol = Tolerance::for_extent(region.extent());
    let e = evaluate_ptz(&region, &Density::Uniform, &high, &[cam], &tol).unwrap();
    assert!((e.coverage - 1.0).abs() <= slack, "coverage {}", e.coverage);
    assert!(
        e.neutral_measure <= snap_slack(&region, 40.0),
        "{}",
        e.neutral_measure
    );
}

/// Found by the `partition` fuzz target (a 30 s timeout): the guaranteed disk of radius 1e6 m
/// under a Gaussian with σ = 0.1 m; the Green's-theorem integral cut every edge of the 2e5-vertex
/// polygon into pieces of a quarter of a standard deviation, about 1e9 evaluations of `erfc`.
/// Edges wholly beyond 40 σ in the whitened `y`, where the density is exactly zero in `f64`, are
/// now skipped. (Without the fix this test takes minutes rather than failing.)
#[test]
fn disk_of_a_million_metres_under_a_narrow_gaussian_is_integrated() {
    let region = thin_l();
    let tol = Tolerance::for_extent(region.extent());
    let density =
        Density::Gaussian(Gaussian::new(c(-5.0, -5.0), [[0.01, 0.0], [0.0, 0.01]]).unwrap());
    let agents = [
        disk(12.0, 2.72, 4.0, 0.16),
        disk(0.3, -1.66, 1e6, 0.47),
        disk(4.64, 4.64, 0.0074, 0.0),
    ];
    let e = evaluate_disk(&region, &density, &agents, DiskPartitionKind::Gv, &tol).unwrap();
    assert!(e.h.is_finite() && e.h >= 0.0);
    assert!(e.quality_ratio.is_finite() && e.quality_ratio >= 0.0);
    // The big guaranteed disk holds the whole Gaussian (its mean is 6.1 m from the centre).
    let big = CurvedPolygon::from_region(
        &Ellipse::circle(c(0.3, -1.66), 1e6 - 0.47),
        CurveId(0),
        &tol,
    );
    let mass = density.integrate_polygon(&big.to_polygon());
    assert!((mass - 1.0).abs() <= 1e-9, "{mass}");
}

/// Issue 13: a camera at 50 m against a 2.3 m limit gave a quality of 126,700 and an `H` of 9.5e6
/// on a 75 m² region. The library itself refuses it now, naming the agent and the limit.
#[test]
fn camera_outside_its_limits_is_refused_not_extrapolated() {
    let region = Region::rect([0.0, 0.0], [10.0, 7.5]).unwrap();
    let tol = Tolerance::for_extent(region.extent());
    let ok = nadir(5.0, 3.0, 1.0, 20.0, 0.05, 0.05);
    for (bad, field) in [
        (nadir(5.0, 5.0, 50.0, 20.0, 0.05, 0.05), "altitude"),
        (nadir(5.0, 5.0, 1.0, 40.0, 0.05, 0.05), "half field of view"),
    ] {
        let err = evaluate_ptz(
            &region,
            &Density::Uniform,
            &paper_camera(),
            &[ok, bad],
            &tol,
        )
        .unwrap_err();
        let PartitionError::Agent { index, source } = &err else {
            panic!("expected an agent error, got {err:?}");
        };
        assert_eq!(*index, 1);
        assert!(
            matches!(source, SensingError::OutsideLimits { field: f, .. } if *f == field),
            "{source:?}"
        );
        // The cause is in `source()`, not repeated in the message.
        assert_eq!(err.to_string(), "agent 1 has an invalid state");
        let cause = std::error::Error::source(&err).unwrap().to_string();
        assert!(cause.contains("must lie in"), "{cause}");
    }
}

/// A non-finite position is an error of `gv_cells` itself, not a silently empty cell.
#[test]
fn non_finite_disk_agent_is_an_error_of_gv_cells() {
    let region = square(4.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents = [disk(1.0, 1.0, 1.0, 0.1), disk(f64::NAN, 2.0, 1.0, 0.1)];
    let err = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap_err();
    assert!(
        matches!(err, PartitionError::Agent { index: 1, .. }),
        "{err:?}"
    );
}
