//! The README's "Using the crates" snippets, verbatim (`xtask/tests/tidy.rs` checks that every
//! Rust block of that section appears here line for line), run with numbers checked after them.

use std::error::Error;

/// GV cells and `H` for disk sensors over an L-shaped region (the first snippet).
#[test]
#[rustfmt::skip]
#[allow(clippy::print_stdout)]
fn readme_gv_cells_over_an_l_shaped_region() -> Result<(), Box<dyn Error>> {
    use gvcover_partition::prelude::*;

    let region = Region::from_rings(
        &[[0.0, 0.0], [6.0, 0.0], [6.0, 3.0], [3.0, 3.0], [3.0, 6.0], [0.0, 6.0]],
        &[],
    )?;
    let tol = Tolerance::for_region(&region);
    let agents = [
        DiskAgent::new([1.5, 1.5], 1.0, 0.1),
        DiskAgent::new([4.5, 1.5], 1.0, 0.1),
        DiskAgent::new([1.5, 4.5], 1.0, 0.1),
    ];
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol)?;
    let ev = evaluate_disk(&region, &Density::Uniform, &agents, DiskPartitionKind::Gv, &tol)?;
    println!("H = {:.6}, cell 0: {:.6} m²", ev.h, area(&cells.cells[0]));

    // Three disjoint guaranteed disks of radius 0.9, each inside its own cell; the two arms'
    // cells are mirror images, and the cells and the neutral zone make up the 27 m² region.
    let disk = std::f64::consts::PI * 0.9 * 0.9;
    assert!((ev.h - 3.0 * disk).abs() < 1e-3, "{}", ev.h);
    assert!((area(&cells.cells[1]) - area(&cells.cells[2])).abs() < 1e-9);
    let cells_and_neutral: f64 =
        ev.agents.iter().map(|a| a.cell_measure).sum::<f64>() + ev.neutral_measure;
    assert!((cells_and_neutral - 27.0).abs() < 1e-9, "{cells_and_neutral}");
    Ok(())
}

/// A gradient loop of one's own over PTZ cameras (the second snippet).
#[test]
#[rustfmt::skip]
fn readme_gradient_loop_over_ptz_cameras() -> Result<(), Box<dyn Error>> {
    use gvcover_control::prelude::*;

    let region = Region::rect([0.0, 0.0], [6.0, 6.0])?;
    let tol = Tolerance::for_region(&region);
    let camera = PtzCamera::new(PtzLimits::paper()); // z ∈ [0.3, 2.3] m, |h| ≤ 30°, δ ∈ [15°, 35°]
    let mut agents = vec![PtzAgent::new(
        PtzPose::from_degrees([1.0, 1.0, 1.0], 0.0, 0.0, 20.0), // [x, y, z] m, pan, tilt, half FOV °
        Uncertainty::new(0.05, 0.05),
    )];
    let gains = Gains { xy: 0.25, z: 0.25, pan: 5e-4, tilt: 5e-4, zoom: 5e-4 };
    for _ in 0..100 {
        let ev = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol)?;
        let grad = ptz_gradient_with(&region, &Density::Uniform, &camera, &agents, &ev, &tol)?;
        agents = advance_ptz(&camera, &agents, &grad, &gains, 0.2);
    }

    // H rose from the start, and the camera stayed within its limits.
    let start = [PtzAgent::new(
        PtzPose::from_degrees([1.0, 1.0, 1.0], 0.0, 0.0, 20.0),
        Uncertainty::new(0.05, 0.05),
    )];
    let h0 = evaluate_ptz(&region, &Density::Uniform, &camera, &start, &tol)?.h;
    let h = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol)?.h;
    assert!(h > h0, "{h0} → {h}");
    assert!(camera.limits.check(&agents[0].pose).is_ok());
    Ok(())
}
