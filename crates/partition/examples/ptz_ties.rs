//! The PTZ quality partition with ties: four cameras over a 6 m square, two of them with the
//! same state apart from their position, so their overlap is a tie region `W_c` (Eqs. 23-24)
//! shared at their common quality. `H = Σ f_i ∫_{W_i} φ + Σ f^l ∫_{W_c^l} φ` (Eq. 29).
//!
//! `cargo run -p gvcover-partition --example ptz_ties`
#![allow(clippy::print_stdout, reason = "an example prints its numbers")]

use gvcover_partition::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let region = Region::rect([0.0, 0.0], [6.0, 6.0])?;
    let tol = Tolerance::for_region(&region);
    let camera = PtzCamera::new(PtzLimits::paper());
    let u = Uncertainty::new(0.05, 0.05);
    let agents = [
        // Two equal cameras 0.5 m apart: a tie where their footprints overlap.
        PtzAgent::new(PtzPose::from_degrees([2.0, 3.0, 1.2], 0.0, 0.0, 25.0), u),
        PtzAgent::new(PtzPose::from_degrees([2.5, 3.0, 1.2], 0.0, 0.0, 25.0), u),
        // A lower camera (better quality) overlapping the second: it keeps the overlap.
        PtzAgent::new(PtzPose::from_degrees([3.0, 3.0, 0.8], 0.0, 0.0, 20.0), u),
        // One alone in a corner, tilted towards the centre.
        PtzAgent::new(
            PtzPose::from_degrees([5.0, 5.0, 1.0], -135.0, 20.0, 20.0),
            u,
        ),
    ];
    let ev = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol)?;
    println!(
        "H = {:.6}, coverage {:.3} %, quality ratio {:.3} %",
        ev.h,
        100.0 * ev.coverage,
        100.0 * ev.quality_ratio
    );
    println!("agent  quality    W_i m²");
    for (i, a) in ev.agents.iter().enumerate() {
        println!(
            "{i:>5}  {:.6}  {:.6}",
            a.quality.unwrap_or(f64::NAN),
            a.cell_measure
        );
    }
    for t in &ev.ties {
        println!(
            "tie between {:?} at quality {:.6}: {:.6} m²",
            t.agents, t.quality, t.measure
        );
    }
    assert_eq!(ev.ties.len(), 1);
    assert_eq!(ev.ties[0].agents, vec![0, 1]);
    assert!(ev.ties[0].measure > 0.0);

    // H is the quality-weighted sum of the cells and ties, and everything tiles the square.
    let h: f64 = ev
        .agents
        .iter()
        .map(|a| a.quality.unwrap_or(0.0) * a.cell_measure)
        .sum::<f64>()
        + ev.ties.iter().map(|t| t.quality * t.measure).sum::<f64>();
    assert!((h - ev.h).abs() < 1e-12);
    let tiled: f64 = ev.agents.iter().map(|a| a.cell_measure).sum::<f64>()
        + ev.ties.iter().map(|t| t.measure).sum::<f64>()
        + ev.neutral_measure;
    println!("Σ cells + Σ ties + neutral = {tiled:.9} m²");
    assert!((tiled - 36.0).abs() < 1e-6);
    Ok(())
}
