use std::f64::consts::TAU;

use approx::assert_abs_diff_eq;
use gvcover_geometry::{ConvexRegion, Coord};
use gvcover_sensing::{FootprintModel, PtzPose, footprint};
use proptest::prelude::*;

fn pose(z: f64, pan: f64, tilt: f64, fov: f64) -> PtzPose {
    PtzPose {
        q: Coord { x: 0.7, y: -0.2 },
        z_m: z,
        pan_rad: pan,
        tilt_rad: tilt,
        half_fov_rad: fov,
    }
}

/// The checked sample values of the footprint (`docs/model.md#1-ptz-footprint-eqs-2-6`):
/// `(z, h, δ) → a, b_paper, b_exact, |q_c − q|`.
const SAMPLES: [([f64; 3], [f64; 4]); 2] = [
    ([1.0, 0.3, 0.3], [0.342068, 0.326934, 0.325291, 0.342068]),
    ([2.0, 0.5, 0.26], [0.705735, 0.619803, 0.612765, 1.195168]),
];

#[test]
fn footprints_match_the_sample_values_of_the_notes() {
    for ([z, h, d], [a, b_paper, b_exact, offset]) in SAMPLES {
        for pan in [0.0, 1.1, -2.5] {
            let p = pose(z, pan, h, d);
            let paper = footprint(&p, FootprintModel::Paper).unwrap();
            let exact = footprint(&p, FootprintModel::Exact).unwrap();
            assert_abs_diff_eq!(paper.a, a, epsilon = 1e-6);
            assert_abs_diff_eq!(exact.a, a, epsilon = 1e-6);
            assert_abs_diff_eq!(paper.b, b_paper, epsilon = 1e-6);
            assert_abs_diff_eq!(exact.b, b_exact, epsilon = 1e-6);
            let c = paper.center;
            assert_abs_diff_eq!((c.x - p.q.x).hypot(c.y - p.q.y), offset, epsilon = 1e-6);
            // The centre lies in the pan direction.
            assert_abs_diff_eq!((c.y - p.q.y).atan2(c.x - p.q.x), pan, epsilon = 1e-12);
            assert_eq!(exact.center, c);
        }
    }
}

#[test]
fn nadir_camera_sees_a_circle_centred_below_it() {
    // The two sign typos of Eqs. 4 and 6 would break exactly this.
    for model in [FootprintModel::Paper, FootprintModel::Exact] {
        let p = pose(1.3, 0.4, 0.0, 0.35);
        let e = footprint(&p, model).unwrap();
        assert_abs_diff_eq!(e.a, 1.3 * 0.35_f64.tan(), epsilon = 1e-14);
        assert_abs_diff_eq!(e.b, e.a, epsilon = 1e-14);
        assert_abs_diff_eq!(e.center.x, p.q.x, epsilon = 1e-14);
        assert_abs_diff_eq!(e.center.y, p.q.y, epsilon = 1e-14);
    }
}

/// The angle between the camera axis and the ray from the camera to a ground point.
fn angle_to_axis(p: &PtzPose, ground: Coord<f64>) -> f64 {
    let (s, c) = p.pan_rad.sin_cos();
    let axis = [
        p.tilt_rad.sin() * c,
        p.tilt_rad.sin() * s,
        -p.tilt_rad.cos(),
    ];
    let ray = [ground.x - p.q.x, ground.y - p.q.y, -p.z_m];
    let dot: f64 = axis.iter().zip(ray).map(|(a, r)| a * r).sum();
    let norm = ray.iter().map(|r| r * r).sum::<f64>().sqrt();
    (dot / norm).clamp(-1.0, 1.0).acos()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn exact_footprint_lies_on_the_view_cone(
        z in 0.2..5.0_f64,
        pan in -3.2..3.2_f64,
        tilt in -0.9..0.9_f64,
        fov in 0.05..0.6_f64,
    ) {
        let p = pose(z, pan, tilt, fov);
        let e = footprint(&p, FootprintModel::Exact).unwrap();
        for k in 0..32 {
            let t = TAU * f64::from(k) / 32.0;
            prop_assert!((angle_to_axis(&p, e.point(t)) - fov).abs() < 1e-9, "t = {t}");
        }
        // The paper's `b` is never smaller: its ellipse holds the exact one.
        let paper = footprint(&p, FootprintModel::Paper).unwrap();
        prop_assert!(paper.b >= e.b * (1.0 - 1e-12));
    }
}
