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
    // The rectangle's mass minus the hole's, from the normal CDF Φ at the edges' distances in σ:
    // (Φ(7) − Φ(−3)) (Φ(5) − Φ(−3)) − (Φ(5) − Φ(3)) (Φ(4) − Φ(2)).
    let cdf = |k: i32| match k {
        -3 => 0.001_349_898_031_630_095_7,
        2 => 0.977_249_868_051_820_8,
        3 => 0.998_650_101_968_369_9,
        4 => 0.999_968_328_758_166_9,
        5 => 0.999_999_713_348_428_1,
        _ => 0.999_999_999_998_720_1, // Φ(7)
    };
    let expected = (cdf(7) - cdf(-3)) * (cdf(5) - cdf(-3)) - (cdf(5) - cdf(3)) * (cdf(4) - cdf(2));
    println!("closed form           {expected:.12}");
    assert!((mass - expected).abs() < 1e-9);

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
