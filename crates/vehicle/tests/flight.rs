//! The paper's flight (Figs. 11, 13, 15): six vehicles, 750 coverage steps of 0.2 s, each
//! flying to set-points that move smoothly as coverage planning makes them.

use gvcover_vehicle::{Tracker, TrackerConfig};
use nalgebra::Vector3;

/// The scenario's horizontal uncertainty radius, metres: the bound on the tracking error.
const UNCERTAINTY_RADIUS_M: f64 = 0.05;

/// Vehicle `i`'s planned set-point at time `t`: an outward spiral about its own centre, about
/// 0.1 m/s, with a slow altitude change.
fn spiral(i: usize, t: f64) -> Vector3<f64> {
    let centre = Vector3::new(2.0 * (i % 3) as f64, 2.0 * (i / 3) as f64, 1.5);
    let phase = i as f64;
    let r = 0.3 + 0.004 * t;
    let angle = phase + 0.1 * t / (0.3 + 0.002 * t);
    centre
        + Vector3::new(
            r * angle.cos(),
            r * angle.sin(),
            0.3 * (0.02 * t + phase).sin(),
        )
}

#[test]
fn six_vehicles_track_750_coverage_steps_within_the_uncertainty_radius() {
    let step_s = 0.2;
    let mut worst_after_2s: f64 = 0.0;
    let mut worst_to_setpoint: f64 = 0.0;
    for i in 0..6 {
        // Start at rest 0.2 m below the first set-point, as after take-off.
        let start = spiral(i, 0.0) - Vector3::new(0.0, 0.0, 0.2);
        let mut t = Tracker::new(TrackerConfig::default(), start).unwrap();
        for k in 1..=750 {
            let target = spiral(i, k as f64 * step_s);
            let s = t.track(target, step_s).unwrap();
            assert!(t.state().is_finite());
            if k as f64 * step_s > 2.0 {
                worst_after_2s = worst_after_2s.max(s.max_error_m);
                worst_to_setpoint = worst_to_setpoint.max((s.position - target).norm());
            }
        }
    }
    eprintln!(
        "max tracking error after 2 s: {worst_after_2s:.3e} m; max distance to the set-point at step ends: {worst_to_setpoint:.3e} m"
    );
    assert!(worst_after_2s < UNCERTAINTY_RADIUS_M, "{worst_after_2s}");
    // Measured 1.2 mm: a bound four times that catches a regression long before the radius.
    assert!(worst_after_2s < 0.005, "{worst_after_2s}");
    // The reference reaches each set-point within its step, so the vehicle is also close to
    // the planner's set-points themselves.
    assert!(
        worst_to_setpoint < UNCERTAINTY_RADIUS_M,
        "{worst_to_setpoint}"
    );
}
