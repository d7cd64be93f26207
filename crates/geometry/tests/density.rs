//! Density integrals.

use gvcover_geometry::{
    Coord, CurveId, CurvedPolygon, Density, Ellipse, Gaussian, LineString, Polygon, Tolerance,
    line_integral,
};

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    Polygon::new(
        LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]),
        vec![],
    )
}

/// `erfc` by its continued fraction (test reference only, for large arguments).
fn libm_erfc(x: f64) -> f64 {
    // erfc(x) = exp(−x²)/√π · 1/(x + 1/2/(x + 1/(x + 3/2/(x + …)))) for x > 0.
    let mut f = x;
    for k in (1..200).rev() {
        f = x + (k as f64 / 2.0) / f;
    }
    (-x * x).exp() / std::f64::consts::PI.sqrt() / f
}

/// Standard normal CDF by a high-accuracy series (test reference only).
fn big_phi(x: f64) -> f64 {
    // erf via its Taylor series for |x| ≤ 6 (converges; terms shrink after ~x² steps).
    let z = x / std::f64::consts::SQRT_2;
    let mut term = z;
    let mut sum = z;
    for n in 1..200 {
        term *= -z * z / n as f64;
        sum += term / (2 * n + 1) as f64;
    }
    0.5 * (1.0 + 2.0 / std::f64::consts::PI.sqrt() * sum)
}

#[test]
fn gaussian_over_a_rectangle_matches_the_normal_cdf() {
    let g = Gaussian::new(c(2.6, 2.0), [[0.5, 0.0], [0.0, 0.8]]).unwrap();
    let d = Density::Gaussian(g);
    let (x0, y0, x1, y1) = (0.0, 0.0, 6.0, 3.0);
    let px = big_phi((x1 - 2.6) / 0.5f64.sqrt()) - big_phi((x0 - 2.6) / 0.5f64.sqrt());
    let py = big_phi((y1 - 2.0) / 0.8f64.sqrt()) - big_phi((y0 - 2.0) / 0.8f64.sqrt());
    let got = d.integrate_polygon(&rect(x0, y0, x1, y1));
    assert!((got - px * py).abs() < 1e-12, "{got} vs {}", px * py);
    let by_triangles = d.integrate_polygon_by_triangles(&rect(x0, y0, x1, y1));
    assert!(
        (by_triangles - px * py).abs() < 1e-9,
        "{by_triangles} vs {}",
        px * py
    );
}

/// A star-shaped ring of `n` vertices around `centre` with radii from `radii` (cycled).
pub(crate) fn star(centre: Coord<f64>, radii: &[f64], n: usize, phase: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let t = phase + std::f64::consts::TAU * k as f64 / n as f64;
            let r = radii[k % radii.len()];
            (centre.x + r * t.cos(), centre.y + r * t.sin())
        })
        .collect()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// The line-integral form agrees with the independent triangle quadrature on random
    /// non-convex polygons with a hole, near the mean and far out in a tail, in either ring
    /// orientation.
    #[test]
    fn green_form_agrees_with_triangle_quadrature(
        mx in -3.0..3.0_f64, my in -3.0..3.0_f64,
        sx in 0.3..2.0_f64, sy in 0.3..2.0_f64, rho in -0.8..0.8_f64,
        cx in -8.0..8.0_f64, cy in -8.0..8.0_f64,
        radii in proptest::collection::vec(1.0..3.0_f64, 3..7),
        n in 12usize..40, phase in 0.0..1.0_f64, clockwise in proptest::bool::ANY,
    ) {
        let cov = [[sx * sx, rho * sx * sy], [rho * sx * sy, sy * sy]];
        let d = Density::Gaussian(Gaussian::new(c(mx, my), cov).unwrap());
        let mut outer = star(c(cx, cy), &radii, n, phase);
        let mut hole = star(c(cx, cy), &[0.4, 0.6], 9, 0.1);
        if clockwise {
            outer.reverse();
        } else {
            hole.reverse();
        }
        outer.push(outer[0]);
        hole.push(hole[0]);
        let poly = Polygon::new(LineString::from(outer), vec![LineString::from(hole)]);
        let (green, tri) = (d.integrate_polygon(&poly), d.integrate_polygon_by_triangles(&poly));
        let g = match d { Density::Gaussian(g) => g, _ => unreachable!() };
        let scale = g.peak() * 60.0;
        proptest::prop_assert!((green - tri).abs() <= 1e-9 * scale + 1e-6 * tri, "{green} vs {tri}");
        proptest::prop_assert!(green >= 0.0);
    }
}

#[test]
fn correlated_gaussian_integrates_to_one_and_halves_on_a_line_through_the_mean() {
    let g = Gaussian::new(c(1.0, -1.0), [[1.0, 0.6], [0.6, 0.5]]).unwrap();
    let d = Density::Gaussian(g);
    let all = d.integrate_polygon(&rect(-12.0, -14.0, 14.0, 12.0));
    assert!((all - 1.0).abs() < 1e-12, "{all}");
    let half = d.integrate_polygon(&rect(1.0, -14.0, 14.0, 12.0));
    assert!((half - 0.5).abs() < 1e-12, "{half}");
    // Far out in a tail the relative accuracy holds: P(x − 1 > 8) = Φ(−8) ≈ 6.2e-16.
    let tail = d.integrate_polygon(&rect(9.0, -40.0, 30.0, 40.0));
    let exact = 0.5 * libm_erfc(8.0 / std::f64::consts::SQRT_2);
    assert!((tail - exact).abs() < 1e-6 * exact, "{tail} vs {exact}");
}

#[test]
fn gaussian_over_a_disk_matches_the_rayleigh_law() {
    // Isotropic: P(‖q − μ‖ ≤ R) = 1 − exp(−R²/(2σ²)).
    let s2 = 0.7;
    let d = Density::Gaussian(Gaussian::new(c(0.0, 0.0), [[s2, 0.0], [0.0, s2]]).unwrap());
    let r = 1.1;
    let disk = CurvedPolygon::from_region(
        &Ellipse::circle(c(0.0, 0.0), r),
        CurveId(0),
        &Tolerance::for_extent(3.0),
    );
    let got = d.integrate_polygon(&disk.to_polygon());
    let exact = 1.0 - (-r * r / (2.0 * s2)).exp();
    assert!((got - exact).abs() < 1e-4 * exact, "{got} vs {exact}");
}

#[test]
fn invalid_covariances_are_rejected() {
    use gvcover_geometry::DensityError;
    assert!(matches!(
        Gaussian::new(c(0.0, 0.0), [[1.0, 0.2], [0.3, 1.0]]),
        Err(DensityError::NotSymmetric(..))
    ));
    assert!(matches!(
        Gaussian::new(c(0.0, 0.0), [[1.0, 2.0], [2.0, 1.0]]),
        Err(DensityError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        Gaussian::new(c(f64::NAN, 0.0), [[1.0, 0.0], [0.0, 1.0]]),
        Err(DensityError::NonFinite)
    ));
}

#[test]
fn line_integral_is_exact_for_polynomials() {
    let pts = [c(0.0, 0.0), c(3.0, 4.0), c(3.0, 10.0)];
    // ∫ x² ds: first segment length 5 with x = 3s → 5·3 = 15; second: x = 3, length 6 → 54.
    let v = line_integral(&pts, |p| p.x * p.x);
    assert!((v - 69.0).abs() < 1e-12, "{v}");
}
