use approx::assert_abs_diff_eq;
use gvcover_geometry::Coord;
use gvcover_sensing::{PtzLimits, PtzPose, Uncertainty, quality, quality_gradient};

const LIMITS: PtzLimits = PtzLimits {
    z_min_m: 0.3,
    z_max_m: 2.3,
    tilt_max_rad: 0.5,
    half_fov_min_rad: 0.25,
    half_fov_max_rad: 0.6,
};

fn pose(z: f64, tilt: f64, fov: f64) -> PtzPose {
    PtzPose {
        q: Coord { x: 0.0, y: 0.0 },
        z_m: z,
        pan_rad: 0.0,
        tilt_rad: tilt,
        half_fov_rad: fov,
    }
}

#[test]
fn quality_is_one_at_the_lower_limits_and_zero_at_the_upper() {
    let none = Uncertainty::default();
    assert_abs_diff_eq!(
        quality(&LIMITS, &pose(0.3, 0.0, 0.25), &none).unwrap(),
        1.0,
        epsilon = 1e-15
    );
    assert_abs_diff_eq!(
        quality(&LIMITS, &pose(2.3, 0.5, 0.6), &none).unwrap(),
        0.0,
        epsilon = 1e-15
    );
    assert_abs_diff_eq!(
        quality(&LIMITS, &pose(2.3, -0.5, 0.6), &none).unwrap(),
        0.0,
        epsilon = 1e-15
    );
    // One term at its midpoint: p = ((1/2)² − 1)² = 9/16.
    let mid = quality(&LIMITS, &pose(1.3, 0.0, 0.25), &none).unwrap();
    assert_abs_diff_eq!(mid, (9.0 / 16.0 + 2.0) / 3.0, epsilon = 1e-15);
}

#[test]
fn quality_uses_the_worst_case_altitude() {
    let u = Uncertainty {
        horizontal_m: 0.0,
        vertical_m: 0.2,
    };
    let with = quality(&LIMITS, &pose(1.0, 0.1, 0.3), &u).unwrap();
    let higher = quality(&LIMITS, &pose(1.2, 0.1, 0.3), &Uncertainty::default()).unwrap();
    assert_abs_diff_eq!(with, higher, epsilon = 1e-15);
}

#[test]
fn quality_gradient_matches_central_differences() {
    let u = Uncertainty {
        horizontal_m: 0.05,
        vertical_m: 0.05,
    };
    let h = 1e-6;
    for (z, tilt, fov) in [(0.5, 0.0, 0.35), (1.7, 0.3, 0.5), (1.1, -0.2, 0.27)] {
        let g = quality_gradient(&LIMITS, &pose(z, tilt, fov), &u).unwrap();
        let f = |z, t, d| quality(&LIMITS, &pose(z, t, d), &u).unwrap();
        assert_abs_diff_eq!(
            g.dz,
            (f(z + h, tilt, fov) - f(z - h, tilt, fov)) / (2.0 * h),
            epsilon = 1e-8
        );
        assert_abs_diff_eq!(
            g.dfov,
            (f(z, tilt, fov + h) - f(z, tilt, fov - h)) / (2.0 * h),
            epsilon = 1e-8
        );
        if tilt != 0.0 {
            assert_abs_diff_eq!(
                g.dtilt,
                (f(z, tilt + h, fov) - f(z, tilt - h, fov)) / (2.0 * h),
                epsilon = 1e-8
            );
        } else {
            assert_eq!(g.dtilt, 0.0);
        }
    }
}

#[test]
fn quality_refuses_states_outside_the_limits() {
    // At z = 50 m against a 2.3 m limit the polynomial would give about 1.3e5 (issue 13).
    let none = Uncertainty::default();
    for (p, field) in [
        (pose(50.0, 0.0, 0.3), "altitude"),
        (pose(0.2, 0.0, 0.3), "altitude"),
        (pose(1.0, 0.51, 0.3), "tilt"),
        (pose(1.0, -0.51, 0.3), "tilt"),
        (pose(1.0, 0.0, 0.2), "half field of view"),
        (pose(1.0, 0.0, 0.61), "half field of view"),
    ] {
        match quality(&LIMITS, &p, &none) {
            Err(gvcover_sensing::SensingError::OutsideLimits { field: f, .. }) => {
                assert_eq!(f, field)
            }
            other => panic!("{p:?}: expected an {field} error, got {other:?}"),
        }
        assert!(quality_gradient(&LIMITS, &p, &none).is_err());
    }
    let negative = Uncertainty::new(0.0, -0.1);
    assert!(quality(&LIMITS, &pose(1.0, 0.0, 0.3), &negative).is_err());
}
