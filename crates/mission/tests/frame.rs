//! The local frame against Vincenty's inverse formula on the WGS84 ellipsoid (written here,
//! independently of map_3d), at several latitudes including the southern hemisphere and 65° N.

use gvcover_geometry::Coord;
use gvcover_mission::{LocalFrame, MissionError, compass_deg};

const A: f64 = 6_378_137.0;
const F: f64 = 1.0 / 298.257_223_563;

/// Geodesic distance between two points on WGS84, metres (Vincenty 1975, inverse problem).
fn vincenty(lon1: f64, lat1: f64, lon2: f64, lat2: f64) -> f64 {
    let b = A * (1.0 - F);
    let l = (lon2 - lon1).to_radians();
    let u1 = ((1.0 - F) * lat1.to_radians().tan()).atan();
    let u2 = ((1.0 - F) * lat2.to_radians().tan()).atan();
    let (su1, cu1, su2, cu2) = (u1.sin(), u1.cos(), u2.sin(), u2.cos());
    let mut lambda = l;
    for _ in 0..200 {
        let (sl, cl) = lambda.sin_cos();
        let sin_sigma = ((cu2 * sl).powi(2) + (cu1 * su2 - su1 * cu2 * cl).powi(2)).sqrt();
        if sin_sigma == 0.0 {
            return 0.0;
        }
        let cos_sigma = su1 * su2 + cu1 * cu2 * cl;
        let sigma = sin_sigma.atan2(cos_sigma);
        let sin_alpha = cu1 * cu2 * sl / sin_sigma;
        let cos2_alpha = 1.0 - sin_alpha * sin_alpha;
        let cos_2sm = if cos2_alpha == 0.0 {
            0.0
        } else {
            cos_sigma - 2.0 * su1 * su2 / cos2_alpha
        };
        let c = F / 16.0 * cos2_alpha * (4.0 + F * (4.0 - 3.0 * cos2_alpha));
        let prev = lambda;
        lambda = l
            + (1.0 - c)
                * F
                * sin_alpha
                * (sigma
                    + c * sin_sigma * (cos_2sm + c * cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)));
        if (lambda - prev).abs() < 1e-14 {
            let u_sq = cos2_alpha * (A * A - b * b) / (b * b);
            let ca =
                1.0 + u_sq / 16384.0 * (4096.0 + u_sq * (-768.0 + u_sq * (320.0 - 175.0 * u_sq)));
            let cb = u_sq / 1024.0 * (256.0 + u_sq * (-128.0 + u_sq * (74.0 - 47.0 * u_sq)));
            let ds = cb
                * sin_sigma
                * (cos_2sm
                    + cb / 4.0
                        * (cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)
                            - cb / 6.0
                                * cos_2sm
                                * (-3.0 + 4.0 * sin_sigma * sin_sigma)
                                * (-3.0 + 4.0 * cos_2sm * cos_2sm)));
            return b * ca * (sigma - ds);
        }
    }
    panic!("Vincenty did not converge");
}

/// (lon, lat) origins: Sydney, the equator, Zurich, 65° N (Iceland), Tierra del Fuego.
const ORIGINS: [(f64, f64); 5] = [
    (151.2093, -33.8688),
    (-78.5, 0.0),
    (8.5417, 47.3769),
    (-18.1, 65.0),
    (-68.3, -54.8),
];

/// Points within `r` metres of the origin, on rings in several directions.
fn points(r: f64) -> Vec<Coord<f64>> {
    let mut out = vec![];
    for k in 0..12 {
        let a = (30.0 * k as f64 + 7.0).to_radians();
        for s in [0.1, 0.5, 1.0] {
            out.push(Coord {
                x: s * r * a.cos(),
                y: s * r * a.sin(),
            });
        }
    }
    out
}

#[test]
fn round_trip_below_a_millimetre_within_50_km() {
    for (lon, lat) in ORIGINS {
        let f = LocalFrame::new(lon, lat).unwrap();
        for p in points(50_000.0) {
            let [plon, plat] = f.to_lonlat(p);
            let q = f.to_local(plon, plat);
            let e = (p.x - q.x).hypot(p.y - q.y);
            assert!(e < 1e-3, "({lon}, {lat}) {p:?}: {e} m");
            // And the other way: lon/lat → metres → lon/lat, in metres on the ground.
            let [lon2, lat2] = f.to_lonlat(f.to_local(plon, plat));
            let back = vincenty(plon, plat, lon2, lat2);
            assert!(back < 1e-3, "({lon}, {lat}) {p:?}: {back} m");
        }
    }
}

#[test]
fn plane_distances_match_geodesics_to_1e_5_over_10_km() {
    for (lon, lat) in ORIGINS {
        let f = LocalFrame::new(lon, lat).unwrap();
        let pts = points(10_000.0);
        let mut worst = 0.0f64;
        // From the origin and between pairs of points.
        for (i, p) in pts.iter().enumerate() {
            for q in pts
                .iter()
                .skip(i + 1)
                .step_by(5)
                .chain([&Coord { x: 0.0, y: 0.0 }])
            {
                let plane = (p.x - q.x).hypot(p.y - q.y);
                if plane < 100.0 {
                    continue;
                }
                let [a, b] = f.to_lonlat(*p);
                let [c, d] = f.to_lonlat(*q);
                let geodesic = vincenty(a, b, c, d);
                worst = worst.max((plane - geodesic).abs() / geodesic);
            }
        }
        assert!(worst < 1e-5, "({lon}, {lat}): {worst}");
        // The frame is not trivially exact: the projection does distort at 10 km.
        assert!(worst > 1e-9, "({lon}, {lat}): {worst}");
    }
}

#[test]
fn east_and_north_are_east_and_north() {
    let f = LocalFrame::new(-18.1, 65.0).unwrap();
    let e = f.to_local(-18.09, 65.0);
    assert!(e.x > 400.0 && e.y.abs() < 1.0, "{e:?}");
    let s = LocalFrame::new(151.2093, -33.8688).unwrap();
    let n = s.to_local(151.2093, -33.8588);
    assert!(n.y > 1000.0 && n.x.abs() < 1e-6, "{n:?}");
    assert_eq!(compass_deg(std::f64::consts::PI), 270.0);
    assert!((compass_deg(-std::f64::consts::FRAC_PI_2) - 180.0).abs() < 1e-12);
}

#[test]
fn bad_origins_are_refused() {
    assert!(matches!(
        LocalFrame::new(181.0, 0.0),
        Err(MissionError::LonLatOutOfRange { .. })
    ));
    assert!(matches!(
        LocalFrame::new(0.0, -90.5),
        Err(MissionError::LonLatOutOfRange { .. })
    ));
    assert!(LocalFrame::new(f64::NAN, 0.0).is_err());
    assert!(matches!(
        LocalFrame::new(0.0, 89.5),
        Err(MissionError::PolarOrigin { .. })
    ));
}
