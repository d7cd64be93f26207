//! Density integrals: `∫ φ` of a uniform and of a Gaussian importance density over a region with
//! a hole and over a disk clipped to it, checked against closed forms.
//!
//! `cargo run -p gvcover-geometry --example density_integrals`
#![allow(clippy::print_stdout, reason = "an example prints its numbers")]

use gvcover_geometry::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A 10 m × 8 m field with a 2 m × 2 m hole.
    let field = Region::from_rings(
        &[[0.0, 0.0], [10.0, 0.0], [10.0, 8.0], [0.0, 8.0]],
        &[&[[6.0, 5.0], [8.0, 5.0], [8.0, 7.0], [6.0, 7.0]]],
    )?;
    let tol = Tolerance::for_region(&field);
    println!("field area            {:.6} m²", field.area());
    assert_eq!(field.area(), 76.0);

    // A Gaussian of σ = 1 m at (3, 3): nearly all its mass lies in the field, away from the hole.
    let phi = Density::Gaussian(Gaussian::new(
        Coord { x: 3.0, y: 3.0 },
        [[1.0, 0.0], [0.0, 1.0]],
    )?);
    let mass = phi.integrate(field.multi_polygon());
    println!("∫_Ω φ (Gaussian)      {mass:.12}");
    // Outside the field: the strips x < 0 and y < 0, 3σ away: 1 − Φ(3)² ≈ 0.0027.
    let phi3 = 0.998_650_101_968_369_9_f64; // Φ(3)
    assert!((mass - phi3 * phi3).abs() < 1e-6);

    // The disk of radius 2 around the mean, flattened within the chord tolerance.
    let disk = CurvedPolygon::from_region(
        &Ellipse::circle(Coord { x: 3.0, y: 3.0 }, 2.0),
        CurveId(0),
        &tol,
    );
    let in_field = field.intersect_convex(&disk, &tol);
    let uniform = Density::Uniform.integrate(&in_field);
    let gaussian = phi.integrate(&in_field);
    println!(
        "disk area             {uniform:.9} m² (π r² = {:.9})",
        std::f64::consts::PI * 4.0
    );
    println!(
        "∫_disk φ (Gaussian)   {gaussian:.9} (1 − e^(−r²/2σ²) = {:.9})",
        1.0 - (-2.0f64).exp()
    );
    assert!((uniform - std::f64::consts::PI * 4.0).abs() < 1e-3);
    assert!((gaussian - (1.0 - (-2.0f64).exp())).abs() < 1e-4);

    // Its area through the multipolygon helper agrees with the uniform density's integral.
    assert_eq!(area(&in_field), uniform);
    Ok(())
}
