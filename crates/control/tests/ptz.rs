//! PTZ gradients against central finite differences of `H` from `evaluate_ptz`.

use gvcover_control::{PtzGradient, ptz_gradient};
use gvcover_geometry::{Density, Gaussian, Region, Tolerance};

use gvcover_partition::PtzAgent;
use gvcover_sensing::{ErosionMode, FootprintModel, PtzCamera};

use crate::common::{c, camera, concave, fine, paper_camera, ptz, ptz_fd, square, table2};

const NAMES: [&str; 6] = ["x", "y", "z", "pan", "tilt", "zoom"];

/// Finite-difference step: metres for x, y, z, radians for the angles. With the refined tolerance
/// of [`fine`], `H` is reproducible to about `1e-9` between nearby states (flattening and the
/// boolean operations' snapping), so a step of `1e-3` keeps that noise near `5e-7` in the
/// difference quotient while the truncation error `ε² H‴/6` stays of the same order.
const STEP: f64 = 1e-3;

/// The comparison: `|g − fd| ≤ REL · max(|fd|, FLOOR · max_k |fd_k|)` for every component `k` of
/// every agent checked, the floor relative to the agent's largest component (components that
/// nearly cancel, like the pan of a nadir camera, are judged at that scale): an absolute floor of
/// `2e-6` times the agent's largest component, about the noise of the difference quotient (the
/// largest error seen on such a small component was `2.3e-7` on a scale of `0.28`). A wrong sign in
/// any Jacobian term changes some component by far more (checked by mutation while writing this).
const REL: f64 = 1e-4;
/// See [`REL`].
const FLOOR: f64 = 2e-2;

/// Compares every component of every listed agent; returns the largest scaled error.
fn check(
    region: &Region,
    density: &Density,
    cam: &PtzCamera,
    agents: &[PtzAgent],
    which: &[usize],
) -> f64 {
    check_with(region, density, cam, agents, which, Difference::Central)
}

/// How the finite difference is formed from central differences `D(ε)` of `H`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Difference {
    /// `D(ε)`: error `O(ε²)`.
    Central,
    /// `(4 D(ε/2) − D(ε))/3`: removes the `ε²` term, for states whose `H` has large higher
    /// derivatives (trimmed exact erosions, whose boundaries have corners).
    Richardson,
    /// `2 D(ε/2) − D(ε)`: removes the error linear in `ε` that a tie produces (the two one-sided
    /// branches of `H` have different curvatures, so the central difference is only first-order
    /// accurate there).
    Tie,
}

/// [`check`] with a choice of finite difference.
fn check_with(
    region: &Region,
    density: &Density,
    cam: &PtzCamera,
    agents: &[PtzAgent],
    which: &[usize],
    difference: Difference,
) -> f64 {
    check_tol(
        region,
        density,
        cam,
        agents,
        which,
        difference,
        &fine(region),
        REL,
    )
}

#[allow(clippy::too_many_arguments)]
fn check_tol(
    region: &Region,
    density: &Density,
    cam: &PtzCamera,
    agents: &[PtzAgent],
    which: &[usize],
    difference: Difference,
    tol: &Tolerance,
    rel: f64,
) -> f64 {
    let start = std::time::Instant::now();
    let g: Vec<PtzGradient> = ptz_gradient(region, density, cam, agents, tol).unwrap();
    let mut worst = 0.0_f64;
    for &i in which {
        let gi = g[i].to_array();
        let fd: Vec<f64> = (0..6)
            .map(|k| {
                let d = ptz_fd(region, density, cam, agents, i, k, STEP, tol);
                let half = || ptz_fd(region, density, cam, agents, i, k, 0.5 * STEP, tol);
                match difference {
                    Difference::Central => d,
                    Difference::Richardson => (4.0 * half() - d) / 3.0,
                    Difference::Tie => 2.0 * half() - d,
                }
            })
            .collect();
        let scale = fd.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for k in 0..6 {
            let err = (gi[k] - fd[k]).abs() / fd[k].abs().max(FLOOR * scale);
            eprintln!(
                "agent {i} {:>4}: gradient {:+.9e} fd {:+.9e} scaled error {err:.2e}",
                NAMES[k], gi[k], fd[k]
            );
            worst = worst.max(err);
        }
        for k in 0..6 {
            let err = (gi[k] - fd[k]).abs() / fd[k].abs().max(FLOOR * scale);
            assert!(
                err <= rel,
                "agent {i} component {}: gradient {} vs finite difference {} (scaled error {err:.3e})",
                NAMES[k],
                gi[k],
                fd[k]
            );
        }
    }
    eprintln!(
        "worst scaled error {worst:.2e} ({:.2} s)",
        start.elapsed().as_secs_f64()
    );
    worst
}

#[test]
fn single_agent_clipped_by_the_region() {
    let region = square(6.0);
    // Nadir point near the corner, tilted toward it: the footprint crosses two edges of Ω.
    let agents = vec![ptz(0.15, 0.3, 1.2, 200.0, 12.0, 22.0)];
    check(&region, &Density::Uniform, &paper_camera(), &agents, &[0]);
}

#[test]
fn two_overlapping_agents_of_different_quality() {
    let region = square(6.0);
    let agents = vec![
        ptz(2.0, 2.0, 1.0, 0.0, 0.0, 25.0),
        ptz(2.35, 2.1, 0.8, 30.0, 10.0, 20.0),
    ];
    check(
        &region,
        &Density::Uniform,
        &paper_camera(),
        &agents,
        &[0, 1],
    );
}

#[test]
fn three_overlapping_agents_exact_footprint_and_exact_erosion() {
    let region = square(6.0);
    let mut agents = vec![
        ptz(3.0, 3.0, 1.1, 40.0, 20.0, 24.0),
        ptz(3.4, 3.3, 0.9, -120.0, 15.0, 19.0),
        ptz(3.1, 3.5, 1.3, 75.0, -25.0, 17.0),
    ];
    // A large horizontal uncertainty on the tilted one: its exact erosion is trimmed (corners).
    agents[2].uncertainty.horizontal_m = 0.12;
    let cam = camera(FootprintModel::Exact, ErosionMode::Exact);
    check_with(
        &region,
        &Density::Uniform,
        &cam,
        &agents,
        &[0, 1, 2],
        Difference::Richardson,
    );
}

#[test]
fn three_agents_paper_footprint_exact_erosion_in_the_concave_region() {
    // Agent 0 straddles the notch corner at (2.5, 1.5): its footprint crosses two edges of Ω.
    let region = concave();
    let agents = vec![
        ptz(2.6, 1.4, 1.4, 135.0, 10.0, 21.0),
        ptz(2.2, 1.2, 1.0, 10.0, 5.0, 18.0),
        ptz(2.3, 1.7, 0.7, -60.0, 0.0, 27.0),
    ];
    let cam = camera(FootprintModel::Paper, ErosionMode::Exact);
    check(&region, &Density::Uniform, &cam, &agents, &[0, 1, 2]);
}

#[test]
fn gaussian_density_exact_footprint() {
    let region = square(6.0);
    // Steep: φ varies by a factor of several across a footprint.
    let g = Gaussian::new(c(2.6, 2.0), [[0.3, 0.05], [0.05, 0.2]]).unwrap();
    let agents = vec![
        ptz(2.3, 2.0, 1.0, 20.0, 18.0, 22.0),
        ptz(2.7, 1.8, 0.9, 160.0, -12.0, 20.0),
    ];
    let cam = camera(FootprintModel::Exact, ErosionMode::Paper);
    // Gaussian integrals add quadrature noise to `H`; a finer flattening keeps the total low.
    let tol = Tolerance::for_extent(region.extent()).refined(1e-2);
    check_tol(
        &region,
        &Density::Gaussian(g),
        &cam,
        &agents,
        &[0, 1],
        Difference::Central,
        &tol,
        REL,
    );
}

#[test]
fn paper_start_with_the_tie_between_agents_one_and_two() {
    // Section 5.2: all six agents of Table 2 have the same quality; agents 0 and 1 (0.1 m apart)
    // overlap in a tie region, so their altitude and zoom derivatives take the tie at one half.
    let region = square(6.0);
    check_with(
        &region,
        &Density::Uniform,
        &paper_camera(),
        &table2(),
        &[0, 1, 5],
        Difference::Tie,
    );
}

#[test]
fn three_way_tie() {
    // Three nadir cameras of equal quality, pairwise overlapping: one tie group of three, whose
    // region is split by which of them cover each point (the area term takes ½ of the part of the
    // tie region inside each agent's footprint).
    let region = square(6.0);
    let agents = vec![
        ptz(2.0, 2.0, 0.5, 0.0, 0.0, 20.0),
        ptz(2.15, 2.0, 0.5, 0.0, 0.0, 20.0),
        ptz(2.07, 2.13, 0.5, 0.0, 0.0, 20.0),
    ];
    let tol = fine(&region);
    let e =
        gvcover_partition::evaluate_ptz(&region, &Density::Uniform, &paper_camera(), &agents, &tol)
            .unwrap();
    assert_eq!(e.ties.len(), 1);
    assert_eq!(e.ties[0].agents, vec![0, 1, 2]);
    check_with(
        &region,
        &Density::Uniform,
        &paper_camera(),
        &agents,
        &[0, 2],
        Difference::Tie,
    );
}

#[test]
fn invalid_and_empty_swarms() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let cam = paper_camera();
    assert!(
        ptz_gradient(&region, &Density::Uniform, &cam, &[], &tol)
            .unwrap()
            .is_empty()
    );
    let mut agents = table2();
    agents[3].pose.tilt_rad = 75f64.to_radians(); // 75° + 20° is beyond the horizon
    let e = ptz_gradient(&region, &Density::Uniform, &cam, &agents, &tol).unwrap_err();
    assert!(
        matches!(
            e,
            gvcover_control::ControlError::Partition(gvcover_partition::PartitionError::Agent {
                index: 3,
                ..
            })
        ),
        "{e:?}"
    );
    // An agent whose guaranteed footprint is empty (z − r^z ≤ 0) gets a zero gradient.
    let mut agents = table2();
    agents[2].uncertainty.vertical_m = 0.6;
    let g = ptz_gradient(&region, &Density::Uniform, &cam, &agents, &tol).unwrap();
    assert_eq!(g[2], PtzGradient::default());
}

#[test]
fn gradient_from_an_evaluation_equals_the_gradient() {
    // `ptz_gradient_with` takes the cells and rings from `evaluate_ptz` and builds the eroded
    // footprints directly; the result must be the same as computing everything afresh.
    let region = concave();
    let mut agents = table2();
    agents[0].pose.tilt_rad = 0.3;
    agents[2].pose.q = c(2.6, 1.4);
    agents[2].pose.z_m = 1.4;
    agents[4].uncertainty.vertical_m = 0.6; // empty guaranteed footprint
    for erosion in [ErosionMode::Paper, ErosionMode::Exact] {
        let cam = camera(FootprintModel::Exact, erosion);
        let tol = Tolerance::for_extent(region.extent());
        let e = gvcover_partition::evaluate_ptz(&region, &Density::Uniform, &cam, &agents, &tol)
            .unwrap();
        let a = ptz_gradient(&region, &Density::Uniform, &cam, &agents, &tol).unwrap();
        let b =
            gvcover_control::ptz_gradient_with(&region, &Density::Uniform, &cam, &agents, &e, &tol)
                .unwrap();
        for (ga, gb) in a.iter().zip(&b) {
            for (x, y) in ga.to_array().iter().zip(gb.to_array()) {
                assert!((x - y).abs() <= 1e-12 * (1.0 + x.abs()), "{ga:?} vs {gb:?}");
            }
        }
        let short = gvcover_control::ptz_gradient_with(
            &region,
            &Density::Uniform,
            &cam,
            &agents[..3],
            &e,
            &tol,
        );
        assert!(matches!(
            short,
            Err(gvcover_control::ControlError::EvaluationMismatch {
                expected: 3,
                got: 6
            })
        ));
    }
}

#[test]
fn zero_vertical_uncertainty_counts_the_boundary_once() {
    // With r^z = 0 both extreme footprints are the same ellipse: every boundary point lies on
    // both, and a membership test of one against the other is a coin toss. Found by the property
    // test: the gradient of an agent wholly inside Ω must have no ground component (translating
    // it changes nothing), and must match finite differences when Ω clips it.
    let region = square(4.0);
    let tol = Tolerance::for_extent(region.extent());
    let mut inside = ptz(2.0, 2.0, 1.46, -94.0, -27.2, 19.0);
    inside.uncertainty.vertical_m = 0.0;
    inside.uncertainty.horizontal_m = 0.0;
    let g = ptz_gradient(&region, &Density::Uniform, &paper_camera(), &[inside], &tol).unwrap();
    assert!(g[0].x.abs() < 1e-9 && g[0].y.abs() < 1e-9, "{:?}", g[0]);
    let mut clipped = inside;
    clipped.pose.q = c(0.5, 0.5);
    // Ω's corner is near: H has large third derivatives, hence the Richardson combination.
    check_with(
        &region,
        &Density::Uniform,
        &paper_camera(),
        &[clipped],
        &[0],
        Difference::Richardson,
    );
}

#[test]
fn nearly_coincident_extreme_footprints_close_the_boundary() {
    // r^z = 3.5e-5 with the nadir point outside the footprint: the two extreme footprints cross
    // at a grazing angle, and the flattened polygon's edge tags say little about which curve
    // bounds the guaranteed footprint where. Found by the property test (it integrated only the
    // tagged runs then): the ground gradient of an agent wholly inside Ω must vanish.
    let region = square(4.0);
    let tol = Tolerance::for_extent(region.extent());
    let mut a = ptz(0.5, 0.5, 0.45, 0.0, -19.12, 15.47);
    a.uncertainty.vertical_m = 3.462_542_259_875_897e-5;
    a.uncertainty.horizontal_m = 0.0;
    a.pose.q = c(1.5, 1.5);
    let g = ptz_gradient(&region, &Density::Uniform, &paper_camera(), &[a], &tol).unwrap();
    assert!(g[0].x.abs() < 1e-8 && g[0].y.abs() < 1e-8, "{:?}", g[0]);
}

/// PTZ gradients with a raster density (values jumping between 0.25 m cells) and with a mixture
/// of Gaussians, against central differences of `H`. With a raster, `H` is only piecewise smooth
/// (its second derivative jumps where a footprint's corner-free boundary turns tangent to a grid
/// line or a crossing of two boundaries meets one), so the difference is taken over 0.1 mm with
/// a flattening a hundred times finer than the default, where it settles (see the disk test).
#[test]
fn gradients_with_a_raster_and_a_mixture_match_finite_differences() {
    let region = square(6.0);
    let agents = vec![
        ptz(2.3, 2.0, 1.0, 20.0, 18.0, 22.0),
        ptz(2.7, 1.8, 0.9, 160.0, -12.0, 20.0),
    ];
    let cam = camera(FootprintModel::Paper, ErosionMode::Paper);
    let tol = Tolerance::for_extent(region.extent()).refined(1e-2);
    let raster = crate::disk::test_raster(6.0);
    let g = ptz_gradient(&region, &raster, &cam, &agents, &tol).unwrap();
    for (i, gi) in g.iter().enumerate() {
        let gi = gi.to_array();
        let fd: Vec<f64> = (0..6)
            .map(|k| ptz_fd(&region, &raster, &cam, &agents, i, k, 0.1 * STEP, &tol))
            .collect();
        let scale = fd.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(scale > 1e-3, "{fd:?}");
        for k in 0..6 {
            let err = (gi[k] - fd[k]).abs() / fd[k].abs().max(FLOOR * scale);
            eprintln!(
                "raster agent {i} {:>4}: gradient {:+.9e} fd {:+.9e} scaled error {err:.2e}",
                NAMES[k], gi[k], fd[k]
            );
            assert!(
                err <= REL,
                "raster agent {i} {}: {} vs {}",
                NAMES[k],
                gi[k],
                fd[k]
            );
        }
    }
    check_tol(
        &region,
        &crate::disk::test_mixture(),
        &cam,
        &agents,
        &[0, 1],
        Difference::Central,
        &tol,
        REL,
    );
}
