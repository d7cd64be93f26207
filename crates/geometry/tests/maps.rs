//! Importance maps: mixtures of Gaussians and rasters, against independent references.

use crate::density::star;
use gvcover_geometry::{
    Coord, Density, Gaussian, LineString, Mixture, MixtureError, Polygon, Raster, RasterError,
};

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

fn poly(pts: &[(f64, f64)], holes: &[&[(f64, f64)]]) -> Polygon<f64> {
    Polygon::new(
        LineString::from(pts.to_vec()),
        holes.iter().map(|h| LineString::from(h.to_vec())).collect(),
    )
}

/// A 7 × 5 raster of 0.5 m × 0.4 m cells at (−0.3, 0.2), values varying from cell to cell (some
/// zero).
fn test_raster() -> Raster {
    let (cols, rows) = (7, 5);
    let values = (0..rows * cols)
        .map(|k| ((k * 7 + 3) % 5) as f64 * 0.75)
        .collect();
    Raster::new(c(-0.3, 0.2), [0.5, 0.4], cols, rows, values).unwrap()
}

#[test]
fn mixture_integral_is_the_weighted_sum_and_matches_triangle_quadrature() {
    let g1 = Gaussian::new(c(1.0, 1.5), [[0.4, 0.1], [0.1, 0.3]]).unwrap();
    let g2 = Gaussian::new(c(2.5, 0.5), [[0.2, 0.0], [0.0, 0.6]]).unwrap();
    let m = Mixture::new(vec![(2.0, g1), (0.5, g2)]).unwrap();
    let d = Density::mixture(m);
    let p = poly(&star(c(1.8, 1.0), &[1.5, 0.9, 1.2], 11, 0.3), &[]);
    let got = d.integrate_polygon(&p);
    let sum = 2.0 * g1.integrate_polygon(&p) + 0.5 * g2.integrate_polygon(&p);
    assert!((got - sum).abs() < 1e-14, "{got} vs {sum}");
    let reference = d.integrate_polygon_by_triangles(&p);
    assert!((got - reference).abs() < 1e-9, "{got} vs {reference}");
    // Far out, the plane holds the total weight.
    let big = poly(
        &[(-40.0, -40.0), (40.0, -40.0), (40.0, 40.0), (-40.0, 40.0)],
        &[],
    );
    assert!((d.integrate_polygon(&big) - 2.5).abs() < 1e-12);
    assert!(
        (d.value(c(1.0, 1.5)) - (2.0 * g1.value(c(1.0, 1.5)) + 0.5 * g2.value(c(1.0, 1.5)))).abs()
            < 1e-15
    );
}

#[test]
fn mixture_rejects_bad_weights() {
    let g = Gaussian::new(c(0.0, 0.0), [[1.0, 0.0], [0.0, 1.0]]).unwrap();
    assert_eq!(Mixture::new(vec![]), Err(MixtureError::Empty));
    assert!(matches!(
        Mixture::new(vec![(1.0, g), (-0.5, g)]),
        Err(MixtureError::Weight { index: 1, .. })
    ));
    assert!(matches!(
        Mixture::new(vec![(f64::NAN, g)]),
        Err(MixtureError::Weight { index: 0, .. })
    ));
    assert_eq!(Mixture::new(vec![(0.0, g)]), Err(MixtureError::AllZero));
}

#[test]
fn raster_over_whole_cells_is_the_sum_of_values_times_area() {
    let r = test_raster();
    let d = Density::raster(r.clone());
    // Cells 1..4 × 1..3: x from 0.2 to 1.7, y from 0.6 to 1.4.
    let p = poly(&[(0.2, 0.6), (1.7, 0.6), (1.7, 1.4), (0.2, 1.4)], &[]);
    let mut want = 0.0;
    for j in 1..3 {
        for i in 1..4 {
            want += r.values()[j * 7 + i] * 0.5 * 0.4;
        }
    }
    let got = d.integrate_polygon(&p);
    assert!((got - want).abs() < 1e-13, "{got} vs {want}");
    // A polygon covering the whole grid and more holds all of it.
    let all: f64 = r.values().iter().sum::<f64>() * 0.2;
    let big = poly(&[(-5.0, -5.0), (9.0, -5.0), (9.0, 9.0), (-5.0, 9.0)], &[]);
    assert!((d.integrate_polygon(&big) - all).abs() < 1e-12);
}

#[test]
fn raster_integral_matches_clipping_by_every_cell() {
    let d = Density::raster(test_raster());
    for (k, p) in [
        poly(&star(c(1.4, 1.2), &[1.1, 0.6, 0.9, 1.3], 13, 0.1), &[]),
        poly(
            &star(c(1.0, 1.1), &[1.6, 1.4], 9, 0.7),
            &[&star(c(1.2, 1.0), &[0.3, 0.5], 7, 0.2)],
        ),
        // Crossing the grid's edge: outside it φ = 0.
        poly(&[(-1.0, -0.5), (2.0, 0.4), (3.9, 2.9), (0.1, 1.7)], &[]),
        // Edges along grid lines.
        poly(&[(0.2, 0.6), (2.2, 0.6), (2.2, 1.8), (0.2, 1.0)], &[]),
    ]
    .iter()
    .enumerate()
    {
        let got = d.integrate_polygon(p);
        let reference = d.integrate_polygon_by_triangles(p);
        assert!(got > 0.0);
        assert!(
            (got - reference).abs() <= 1e-11 * reference.max(1.0),
            "polygon {k}: {got} vs clipping {reference}"
        );
        // The orientation does not matter.
        let mut rev = p.clone();
        rev.exterior_mut(|r| r.0.reverse());
        assert!((d.integrate_polygon(&rev) - got).abs() < 1e-12);
    }
}

#[test]
fn raster_moments_give_the_centroid_of_a_cell() {
    // One positive cell: the centroid of any polygon holding it is the cell's centre.
    let mut values = vec![0.0; 9];
    values[5] = 2.0; // column 2, row 1
    let r = Raster::new(c(0.0, 0.0), [1.0, 2.0], 3, 3, values).unwrap();
    let ring = star(c(1.5, 3.0), &[4.0, 3.5], 12, 0.0);
    let pts: Vec<Coord<f64>> = ring.iter().map(|&(x, y)| c(x, y)).collect();
    let m = r.ring_moments(&pts);
    assert!((m[0] - 4.0).abs() < 1e-12, "{m:?}");
    assert!((m[1] / m[0] - 2.5).abs() < 1e-12, "{m:?}");
    assert!((m[2] / m[0] - 3.0).abs() < 1e-12, "{m:?}");
}

#[test]
fn raster_rejects_bad_input() {
    let o = c(0.0, 0.0);
    assert!(matches!(
        Raster::new(o, [1.0, 1.0], 2, 2, vec![1.0; 3]),
        Err(RasterError::Shape {
            expected: 4,
            got: 3
        })
    ));
    assert!(matches!(
        Raster::new(o, [0.0, 1.0], 1, 1, vec![1.0]),
        Err(RasterError::Georeference { .. })
    ));
    assert_eq!(
        Raster::new(o, [1.0, 1.0], 2, 2, vec![1.0, 1.0, -1.0, 1.0]),
        Err(RasterError::Value {
            column: 0,
            row: 1,
            value: -1.0
        })
    );
    assert!(matches!(
        Raster::new(o, [1.0, 1.0], 1, 1, vec![f64::INFINITY]),
        Err(RasterError::Value { .. })
    ));
    assert_eq!(
        Raster::new(o, [1.0, 1.0], 1, 1, vec![0.0]),
        Err(RasterError::AllZero)
    );
}
