use gvcover_geometry::{Coord, Tolerance};
use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, SensingError,
    Uncertainty, footprint, guaranteed_footprint,
};

fn pose(z: f64, tilt_deg: f64, fov_deg: f64) -> PtzPose {
    PtzPose {
        q: Coord { x: 0.0, y: 0.0 },
        z_m: z,
        pan_rad: 0.0,
        tilt_rad: tilt_deg.to_radians(),
        half_fov_rad: fov_deg.to_radians(),
    }
}

#[test]
fn beyond_the_horizon_is_an_error_not_a_clamp() {
    for (tilt, fov) in [(60.0, 30.0), (-60.0, 30.0), (55.0, 40.0)] {
        let e = footprint(&pose(1.0, tilt, fov), FootprintModel::Paper).unwrap_err();
        assert!(matches!(e, SensingError::BeyondHorizon { .. }), "{e}");
        assert!(e.to_string().contains("horizon"));
    }
    assert!(footprint(&pose(1.0, 59.0, 30.0), FootprintModel::Exact).is_ok());
}

#[test]
fn non_positive_altitude_and_bad_half_fov_are_errors() {
    for z in [0.0, -1.0] {
        let e = footprint(&pose(z, 0.0, 20.0), FootprintModel::Paper).unwrap_err();
        assert_eq!(e, SensingError::NonPositiveAltitude { z_m: z });
    }
    for fov in [0.0, -5.0, 90.0, 120.0] {
        let e = footprint(&pose(1.0, 0.0, fov), FootprintModel::Paper).unwrap_err();
        assert!(
            matches!(e, SensingError::HalfFovOutOfRange { .. }),
            "δ = {fov}: {e}"
        );
    }
    let mut p = pose(1.0, 0.0, 20.0);
    p.q.x = f64::NAN;
    assert!(matches!(
        footprint(&p, FootprintModel::Paper),
        Err(SensingError::NonFinite { field: "x", .. })
    ));
}

#[test]
fn negative_or_non_finite_uncertainty_is_an_error() {
    let limits = PtzLimits {
        z_min_m: 0.3,
        z_max_m: 2.3,
        tilt_max_rad: 0.5,
        half_fov_min_rad: 0.25,
        half_fov_max_rad: 0.6,
    };
    let cam = PtzCamera {
        limits,
        footprint: FootprintModel::Paper,
        erosion: ErosionMode::Exact,
    };
    let tol = Tolerance::for_extent(1.0);
    let bad = Uncertainty {
        horizontal_m: -0.1,
        vertical_m: 0.0,
    };
    let e = guaranteed_footprint(&cam, &pose(1.0, 0.0, 20.0), &bad, &tol).unwrap_err();
    assert!(matches!(e, SensingError::NegativeLength { .. }), "{e}");
    let nan = Uncertainty {
        horizontal_m: 0.0,
        vertical_m: f64::NAN,
    };
    assert!(matches!(
        guaranteed_footprint(&cam, &pose(1.0, 0.0, 20.0), &nan, &tol),
        Err(SensingError::NonFinite { .. })
    ));
    let disk = DiskAgent {
        q: Coord { x: 0.0, y: 0.0 },
        radius_m: 0.5,
        uncertainty_m: -0.01,
    };
    assert!(matches!(
        disk.check(),
        Err(SensingError::NegativeLength { .. })
    ));
    let covered = DiskAgent {
        q: Coord { x: 0.0, y: 0.0 },
        radius_m: 0.5,
        uncertainty_m: 0.5,
    };
    assert!(covered.check().is_ok() && covered.guaranteed_disk().is_none());
}
