//! One PTZ camera of the paper's Section 5.2: its nominal footprint, the footprint it is
//! guaranteed to see under position uncertainty (both erosion modes), and its coverage quality;
//! then a disk sensor's guaranteed disk.
//!
//! `cargo run -p gvcover-sensing --example footprints`
#![allow(clippy::print_stdout, reason = "an example prints its numbers")]

use gvcover_sensing::prelude::*;

fn main() -> Result<(), SensingError> {
    let tol = Tolerance::for_extent(6.0);
    let pose = PtzPose::from_degrees([3.0, 3.0, 1.5], 30.0, 20.0, 25.0);
    let u = Uncertainty::new(0.05, 0.05);
    for erosion in [ErosionMode::Paper, ErosionMode::Exact] {
        let camera = PtzCamera::new(PtzLimits::paper()).with_erosion(erosion);
        let nominal = footprint(&pose, camera.footprint)?;
        let guaranteed = guaranteed_footprint(&camera, &pose, &u, &tol)?;
        let nominal_area = std::f64::consts::PI * nominal.a * nominal.b;
        println!(
            "{erosion:?} erosion: footprint a = {:.6} m, b = {:.6} m, area {:.6} m²; guaranteed {:.6} m² ({} vertices)",
            nominal.a,
            nominal.b,
            nominal_area,
            guaranteed.polygon.area(),
            guaranteed.polygon.points.len()
        );
        assert!(guaranteed.polygon.area() < nominal_area);
        // Every vertex of the guaranteed polygon lies in the nominal footprint.
        assert!(
            guaranteed
                .polygon
                .points
                .iter()
                .all(|&p| nominal.level(p) <= 1e-9)
        );
    }
    let f = quality(&PtzLimits::paper(), &pose, &u)?;
    println!("quality f = {f:.6}");
    assert!(f > 0.0 && f < 1.0);

    // A camera outside its limits is refused with the limit it breaks.
    let high = PtzPose::from_degrees([3.0, 3.0, 5.0], 0.0, 0.0, 25.0);
    match quality(&PtzLimits::paper(), &high, &u) {
        Err(err) => println!("at 5 m: {err}"),
        Ok(f) => panic!("a camera above its altitude limit got a quality {f}"),
    }

    let disk = DiskAgent::new([1.0, 1.0], 0.5, 0.1);
    let g = disk.guaranteed_disk().ok_or(SensingError::NegativeLength {
        field: "guaranteed radius",
        value: 0.0,
    })?;
    println!(
        "disk sensor r^s = 0.5, r^u = 0.1: guaranteed radius {}",
        g.a
    );
    assert_eq!(g.a, 0.4);
    Ok(())
}
