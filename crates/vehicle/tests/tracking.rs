//! Hover and step responses of the default tracker.

use gvcover_vehicle::{Tracker, TrackerConfig};
use nalgebra::Vector3;

/// Coverage step of the paper's runs, seconds.
const STEP_S: f64 = 0.2;

#[test]
fn hover_holds_position_with_zero_error() {
    let start = Vector3::new(1.0, -2.0, 3.0);
    let mut t = Tracker::new(TrackerConfig::default(), start).unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let s = t.track(start, STEP_S).unwrap();
        worst = worst.max(s.max_error_m).max((s.position - start).norm());
    }
    assert!(worst < 1e-9, "hover drifted by {worst} m");
}

/// Flies a 1 m step to `start + offset`, in coverage steps, for 10 s; returns the peak tracking
/// error, the time after which the error stays below 1 cm, and the final distance to the
/// set-point.
fn step_response(offset: Vector3<f64>) -> (f64, f64, f64) {
    let start = Vector3::new(0.0, 0.0, 1.0);
    let target = start + offset;
    let mut t = Tracker::new(TrackerConfig::default(), start).unwrap();
    let mut peak: f64 = 0.0;
    let mut settled_s = 0.0;
    for k in 1..=50 {
        let s = t.track(target, STEP_S).unwrap();
        peak = peak.max(s.max_error_m);
        if s.max_error_m >= 0.01 {
            settled_s = k as f64 * STEP_S;
        }
    }
    (peak, settled_s, (t.position() - target).norm())
}

#[test]
fn unit_steps_converge() {
    let d = 1.0 / 3f64.sqrt();
    for (name, offset) in [
        ("x", Vector3::x()),
        ("z", Vector3::z()),
        ("-z", -Vector3::z()),
        ("diagonal", Vector3::new(d, d, d)),
    ] {
        let (peak, settled_s, final_m) = step_response(offset);
        eprintln!(
            "{name}: peak {peak:.3e} m, below 1 cm after {settled_s} s, final {final_m:.3e} m"
        );
        // Cruising at 1 m/s between ramps peaking at 2 m/s²; the feed-forward keeps the error
        // under 1 mm.
        assert!(peak < 0.002, "{name}: peak error {peak} m");
        assert!(
            settled_s == 0.0,
            "{name}: error above 1 cm until {settled_s} s"
        );
        assert!(
            final_m < 1e-9,
            "{name}: ended {final_m} m from the set-point"
        );
        assert!(
            final_m < 1e-4,
            "{name}: ended {final_m} m from the set-point"
        );
    }
}

#[test]
fn one_metre_initial_error_converges_under_feedback_alone() {
    // The reference jumps by 1 m with no smoothing (the vehicle starts 1 m from a reference at
    // rest), diagonally and along each axis: the feedback alone must bring the error below
    // 1 cm within 3 s (the linearised position loop, ω = 4 rad/s and ζ = 0.7, needs 1.7 s)
    // and the vehicle must stay upright.
    use gvcover_vehicle::{ReferencePoint, State, geometric_control, rk4_step};
    let c = TrackerConfig::default();
    let d = 1.0 / 3f64.sqrt();
    for offset in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
        Vector3::new(d, -d, d),
    ] {
        let reference = ReferencePoint::at_rest(Vector3::new(0.0, 0.0, 2.0));
        let mut s = State::at_rest(reference.position_m + offset);
        let mut below_since_s = None;
        for k in 1..=5000 {
            let out = geometric_control(&c.params, &c.gains, &s, &reference, 0.0);
            s = rk4_step(&c.params, &s, &out.input, c.inner_dt_s);
            assert!(
                s.rotation.matrix()[(2, 2)] > 0.0,
                "{offset:?}: flipped over"
            );
            let e = (s.position_m - reference.position_m).norm();
            match (e < 0.01, below_since_s) {
                (true, None) => below_since_s = Some(k as f64 * c.inner_dt_s),
                (false, _) => below_since_s = None,
                _ => {}
            }
        }
        let t = below_since_s.unwrap();
        eprintln!("{offset:?}: below 1 cm from {t} s");
        assert!(t < 3.0, "{offset:?}: below 1 cm only from {t} s");
        assert!((s.position_m - reference.position_m).norm() < 1e-6);
    }
}

#[test]
fn feed_forward_angular_velocity_matches_the_desired_attitude_rate() {
    // Along a closed-loop flight of a quintic step, Ω_d from the analytic feed-forward must
    // match the rate at which R_d actually turns, (R_d(t)ᵀ R_d(t + dt))^∨ / dt, to first order
    // in dt (the forward difference's error, and the thrust's step changes at each sample).
    use gvcover_vehicle::{
        Quintic, ReferenceLimits, ReferencePoint, State, geometric_control, rk4_step,
    };
    use nalgebra::Rotation3;
    let c = TrackerConfig::default();
    let limits = ReferenceLimits {
        max_speed_m_s: 1.0,
        max_acceleration_m_s2: 2.0,
    };
    let start = Vector3::new(0.0, 0.0, 1.0);
    let q = Quintic::plan(
        &ReferencePoint::at_rest(start),
        start + Vector3::new(1.0, -0.5, 0.3),
        Vector3::zeros(),
        0.0,
        &limits,
    );
    let dt = c.inner_dt_s;
    let mut s = State::at_rest(start);
    let mut previous: Option<(Rotation3<f64>, Vector3<f64>)> = None;
    let (mut worst, mut largest): (f64, f64) = (0.0, 0.0);
    for k in 0..1000 {
        let out = geometric_control(&c.params, &c.gains, &s, &q.sample(k as f64 * dt), 0.0);
        if let Some((rd, wd)) = previous {
            let turned = (rd.inverse() * out.desired_rotation).scaled_axis() / dt;
            worst = worst.max((turned - wd).norm());
            largest = largest.max(wd.norm());
        }
        previous = Some((out.desired_rotation, out.desired_angular_velocity_rad_s));
        s = rk4_step(&c.params, &s, &out.input, dt);
    }
    eprintln!("Ω_d: largest {largest:.3} rad/s, worst mismatch {worst:.3e} rad/s");
    assert!(largest > 0.5, "the flight hardly turned: {largest} rad/s");
    assert!(
        worst < 0.02 * largest,
        "mismatch {worst} rad/s against {largest} rad/s"
    );
}

/// Holds `a` for `a_steps` coverage steps from hover at (0, 0, 1), then `b` for `b_steps`;
/// returns the final distance to `b`, the peak tracking error and the peak reference speed.
fn fly_two_setpoints(
    a: Vector3<f64>,
    a_steps: usize,
    b: Vector3<f64>,
    b_steps: usize,
) -> (f64, f64, f64) {
    let mut t = Tracker::new(TrackerConfig::default(), Vector3::new(0.0, 0.0, 1.0)).unwrap();
    let (mut worst, mut fastest): (f64, f64) = (0.0, 0.0);
    for p in std::iter::repeat_n(a, a_steps).chain(std::iter::repeat_n(b, b_steps)) {
        worst = worst.max(t.track(p, STEP_S).unwrap().max_error_m);
        for q in t.segments() {
            fastest = fastest.max(q.peak_speed_m_s());
        }
    }
    ((t.position() - b).norm(), worst, fastest)
}

/// Found by `random_setpoints_stay_finite_and_settle`: the set-point turns back while the
/// reference accelerates toward the previous one. No single quintic met the caps for three steps
/// (the reference flew on toward `a`), and the one that then did, starting at 1 m/s away from
/// `b`, took 9.1 s: 0.195 m short of `b` after 8.2 s. Stopping first, then flying to `b` from
/// rest, arrives in about 5 s.
#[test]
fn setpoint_turning_back_is_reached_within_the_hold() {
    let a = Vector3::new(1.3907987263913737, 0.916453284893733, 2.294620279152949);
    let b = Vector3::new(-1.1543124712382136, -0.8424526351253123, 0.5);
    let (final_m, worst, fastest) = fly_two_setpoints(a, 7, b, 41);
    assert!(final_m < 1e-4, "ended {final_m} m from the set-point");
    assert!(worst < 0.01, "tracking error reached {worst} m");
    assert!(
        fastest <= 1.0 + 1e-9,
        "reference speed reached {fastest} m/s"
    );
}

/// Within reach of `random_setpoints_stay_finite_and_settle`, though its random cases did not
/// find it: corner to opposite corner of its box, 4.7 m from rest. The single rest-to-rest
/// quintic averages 8/15 of the 1 m/s cap and took 8.8 s, 13 mm short of `b` after 8.2 s;
/// cruising at the cap between two 0.75 s ramps takes 5.4 s.
#[test]
fn far_setpoint_from_rest_is_reached_within_the_hold() {
    let a = Vector3::new(1.4999, 1.4999, 2.4999);
    let b = Vector3::new(-1.5, -1.5, 0.5);
    let (final_m, worst, fastest) = fly_two_setpoints(a, 30, b, 41);
    assert!(final_m < 1e-4, "ended {final_m} m from the set-point");
    assert!(worst < 0.01, "tracking error reached {worst} m");
    assert!(
        fastest <= 1.0 + 1e-9,
        "reference speed reached {fastest} m/s"
    );
}
