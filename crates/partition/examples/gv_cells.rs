//! Guaranteed Voronoi cells of nine disk sensors over a concave region with two holes, and the
//! invariants they keep: the cells are disjoint, lie in the region, and with the neutral zone
//! tile it; each agent's covered measure is its guaranteed disk within its cell.
//!
//! `cargo run -p gvcover-partition --example gv_cells`
#![allow(clippy::print_stdout, reason = "an example prints its numbers")]

use gvcover_partition::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A U-shaped region (the paper's concave case is similar) with two square holes.
    let region = Region::from_rings(
        &[
            [0.0, 0.0],
            [9.0, 0.0],
            [9.0, 9.0],
            [6.0, 9.0],
            [6.0, 3.0],
            [3.0, 3.0],
            [3.0, 9.0],
            [0.0, 9.0],
        ],
        &[
            &[[1.0, 5.0], [2.0, 5.0], [2.0, 6.0], [1.0, 6.0]],
            &[[7.0, 1.0], [8.0, 1.0], [8.0, 2.0], [7.0, 2.0]],
        ],
    )?;
    let tol = Tolerance::for_region(&region);
    let agents: Vec<DiskAgent> = [
        [1.5, 1.5],
        [4.5, 1.5],
        [7.5, 1.0],
        [1.5, 4.0],
        [1.5, 7.5],
        [7.5, 4.0],
        [7.5, 7.5],
        [2.0, 2.5],
        [8.0, 3.0],
    ]
    .iter()
    .enumerate()
    .map(|(i, &q)| DiskAgent::new(q, 0.8 + 0.1 * i as f64, 0.1))
    .collect();

    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol)?;
    let ev = evaluate_disk(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &tol,
    )?;
    println!(
        "region area {:.6} m², H = {:.6}, coverage {:.2} %",
        region.area(),
        ev.h,
        100.0 * ev.coverage
    );
    println!("agent  cell m²    covered m²");
    for (i, (cell, report)) in cells.cells.iter().zip(&ev.agents).enumerate() {
        println!(
            "{i:>5}  {:>9.6}  {:>9.6}",
            area(cell),
            report.covered_measure
        );
        assert_eq!(area(cell), report.cell_measure);
        assert!(report.covered_measure <= report.cell_measure + 1e-12);
    }
    // The cells and the neutral zone tile the region (to the boolean operations' snapping).
    let in_cells: f64 = ev.agents.iter().map(|a| a.cell_measure).sum();
    println!(
        "Σ cells + neutral = {:.9} m²",
        in_cells + ev.neutral_measure
    );
    assert!((in_cells + ev.neutral_measure - region.area()).abs() < 1e-6);
    // Agents 0 and 7 are 1.12 m apart with r^u = 0.1: their cells stop short of each other,
    // leaving a neutral strip between the two hyperbola branches.
    assert!(ev.neutral_measure > 0.0);
    Ok(())
}
