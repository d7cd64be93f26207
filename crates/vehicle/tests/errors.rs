//! Invalid parameters give typed errors, never panics.

use gvcover_vehicle::{Tracker, TrackerConfig, VehicleError};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// An edit that makes a default configuration invalid.
type Edit = Box<dyn FnOnce(&mut TrackerConfig)>;

fn new_with(edit: impl FnOnce(&mut TrackerConfig)) -> Result<Tracker, VehicleError> {
    let mut c = TrackerConfig::default();
    edit(&mut c);
    Tracker::new(c, Vector3::zeros())
}

#[test]
fn each_invalid_parameter_is_named() {
    let cases: Vec<(&str, Edit)> = vec![
        ("mass_kg", Box::new(|c| c.params.mass_kg = 0.0)),
        ("mass_kg", Box::new(|c| c.params.mass_kg = f64::NAN)),
        ("gravity_m_s2", Box::new(|c| c.params.gravity_m_s2 = -9.81)),
        (
            "max_thrust_n",
            Box::new(|c| c.params.max_thrust_n = f64::INFINITY),
        ),
        ("min_thrust_n", Box::new(|c| c.params.min_thrust_n = -1.0)),
        (
            "inertia_kg_m2",
            Box::new(|c| c.params.inertia_kg_m2[(1, 1)] = f64::NAN),
        ),
        (
            "max_torque_n_m",
            Box::new(|c| c.params.max_torque_n_m = Some(Vector3::new(1e-3, 0.0, 1e-3))),
        ),
        ("gains.position", Box::new(|c| c.gains.position = 0.0)),
        ("gains.velocity", Box::new(|c| c.gains.velocity = -1.0)),
        ("gains.attitude", Box::new(|c| c.gains.attitude = f64::NAN)),
        (
            "gains.angular_rate",
            Box::new(|c| c.gains.angular_rate = 0.0),
        ),
        ("inner_dt_s", Box::new(|c| c.inner_dt_s = 0.0)),
        ("inner_dt_s", Box::new(|c| c.inner_dt_s = -0.002)),
        ("max_speed_m_s", Box::new(|c| c.max_speed_m_s = 0.0)),
        (
            "max_acceleration_m_s2",
            Box::new(|c| c.max_acceleration_m_s2 = f64::NEG_INFINITY),
        ),
        ("heading_rad", Box::new(|c| c.heading_rad = f64::NAN)),
    ];
    for (field, edit) in cases {
        match new_with(edit) {
            Err(VehicleError::NonFinite { field: f, .. })
            | Err(VehicleError::NonPositive { field: f, .. })
            | Err(VehicleError::Negative { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn non_spd_inertia_is_rejected() {
    for j in [
        Matrix3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(1e-5, -1e-5, 2e-5)),
        Matrix3::new(1e-5, 2e-5, 0.0, 2e-5, 1e-5, 0.0, 0.0, 0.0, 1e-5),
        Matrix3::new(1e-5, 1e-6, 0.0, 0.0, 1e-5, 0.0, 0.0, 0.0, 1e-5),
    ] {
        assert!(
            matches!(
                new_with(|c| c.params.inertia_kg_m2 = j),
                Err(VehicleError::InertiaNotSpd { .. })
            ),
            "{j}"
        );
    }
}

#[test]
fn thrust_that_cannot_hover_is_rejected() {
    assert!(matches!(
        new_with(|c| c.params.max_thrust_n = 0.2),
        Err(VehicleError::ThrustCannotHover { .. })
    ));
    assert!(matches!(
        new_with(|c| c.params.min_thrust_n = 0.3),
        Err(VehicleError::ThrustCannotHover { .. })
    ));
}

#[test]
fn bad_start_target_and_duration_are_rejected() {
    let c = TrackerConfig::default();
    assert!(matches!(
        Tracker::new(c.clone(), Vector3::new(0.0, f64::NAN, 0.0)),
        Err(VehicleError::NonFinite { field: "start", .. })
    ));
    let mut t = Tracker::new(c, Vector3::zeros()).unwrap();
    assert!(matches!(
        t.track(Vector3::new(f64::INFINITY, 0.0, 0.0), 0.2),
        Err(VehicleError::NonFinite {
            field: "target",
            ..
        })
    ));
    assert!(matches!(
        t.track(Vector3::x(), 0.2011),
        Err(VehicleError::NotWholeSteps { .. })
    ));
    assert!(matches!(
        t.track(Vector3::x(), -0.2),
        Err(VehicleError::Negative {
            field: "duration_s",
            ..
        })
    ));
    assert!(matches!(
        t.track(Vector3::x(), f64::NAN),
        Err(VehicleError::NonFinite {
            field: "duration_s",
            ..
        })
    ));
    // The rejected calls changed nothing; a zero duration flies nothing.
    assert_eq!(t.reference(), Vector3::zeros());
    let s = t.track(Vector3::x(), 0.0).unwrap();
    assert_eq!(s.position, Vector3::zeros());
    assert_eq!(s.max_error_m, 0.0);
    // 0.2 / 0.002 is 100.00000000000001 in floating point: still whole.
    assert!(t.track(Vector3::x(), 0.2).is_ok());
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        -1.0..1.0f64,
        -1e3..1e3f64,
    ]
}

proptest! {
    /// Arbitrary (often nonsensical) parameters: `Tracker::new` answers, and a tracker it
    /// accepts flies a step without panicking.
    #[test]
    fn arbitrary_parameters_never_panic(
        mass in any_f64(), jxx in any_f64(), jzz in any_f64(), g in any_f64(), thrust in any_f64(),
        kx in any_f64(), kr in any_f64(), dt in any_f64(), cap in any_f64(),
    ) {
        let mut c = TrackerConfig::default();
        c.params.mass_kg = mass;
        c.params.inertia_kg_m2 = Matrix3::from_diagonal(&Vector3::new(jxx, jxx, jzz));
        c.params.gravity_m_s2 = g;
        c.params.max_thrust_n = thrust;
        c.gains.position = kx;
        c.gains.attitude = kr;
        c.inner_dt_s = dt;
        c.max_speed_m_s = cap;
        if let Ok(mut t) = Tracker::new(c, Vector3::zeros()) {
            let _ = t.track(Vector3::x(), 0.0);
        }
    }
}
