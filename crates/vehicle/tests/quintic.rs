//! The quintic reference: boundary conditions and caps.

use approx::assert_relative_eq;
use gvcover_vehicle::{Quintic, ReferenceLimits, ReferencePoint};
use nalgebra::Vector3;
use proptest::prelude::*;

/// Dense check of the peak speed and acceleration: 10⁴ samples.
fn sampled_peaks(q: &Quintic) -> (f64, f64) {
    let n = 10_000;
    (0..=n)
        .map(|i| q.sample(q.duration_s() * i as f64 / n as f64))
        .fold((0.0f64, 0.0f64), |(v, a), r| {
            (
                v.max(r.velocity_m_s.norm()),
                a.max(r.acceleration_m_s2.norm()),
            )
        })
}

fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

#[test]
fn rest_to_rest_takes_the_textbook_duration() {
    let limits = ReferenceLimits {
        max_speed_m_s: 0.5,
        max_acceleration_m_s2: 100.0,
    };
    let start = ReferencePoint::at_rest(Vector3::new(1.0, 1.0, 1.0));
    let q = Quintic::plan(
        &start,
        Vector3::new(1.0, 3.0, 1.0),
        Vector3::zeros(),
        0.2,
        &limits,
    );
    // 15/8 · 2 m / 0.5 m/s.
    assert_relative_eq!(q.duration_s(), 7.5, max_relative = 1e-12);
    assert_relative_eq!(q.peak_speed_m_s(), 0.5, max_relative = 1e-9);
    let mid = q.sample(3.75);
    assert_relative_eq!(mid.position_m, Vector3::new(1.0, 2.0, 1.0), epsilon = 1e-12);
    assert_relative_eq!(mid.velocity_m_s.y, 0.5, max_relative = 1e-12);
}

#[test]
fn segment_continues_uniformly_after_its_end() {
    let start = ReferencePoint::at_rest(Vector3::zeros());
    let q = Quintic::new(&start, Vector3::x(), Vector3::y(), 2.0);
    let r = q.sample(3.0);
    assert_eq!(r.position_m, Vector3::new(1.0, 1.0, 0.0));
    assert_eq!(r.velocity_m_s, Vector3::y());
    assert_eq!(r.acceleration_m_s2, Vector3::zeros());
}

proptest! {
    #[test]
    fn boundary_conditions_are_met(
        p0 in vec3(), v0 in vec3(), a0 in vec3(), p1 in vec3(), v1 in vec3(), t in 0.05..5.0f64,
    ) {
        let start = ReferencePoint { position_m: p0, velocity_m_s: v0, acceleration_m_s2: a0, ..ReferencePoint::at_rest(p0) };
        let q = Quintic::new(&start, p1, v1, t);
        let s = q.sample(0.0);
        prop_assert_eq!(s.position_m, p0);
        prop_assert_eq!(s.velocity_m_s, v0);
        prop_assert_eq!(s.acceleration_m_s2, a0);
        // The polynomial just before T against the exact end state (scale: the terms' size).
        let e = q.sample(t * (1.0 - 1e-12));
        let scale = 1.0 + p0.norm() + p1.norm() + (v0.norm() + v1.norm()) * t + a0.norm() * t * t;
        prop_assert!((e.position_m - p1).norm() < 1e-9 * scale);
        prop_assert!((e.velocity_m_s - v1).norm() < 1e-9 * scale / t);
        prop_assert!(e.acceleration_m_s2.norm() < 1e-9 * scale / (t * t));
        let end = q.sample(t);
        prop_assert_eq!(end.position_m, p1);
        prop_assert_eq!(end.velocity_m_s, v1);
    }

    #[test]
    fn planned_segment_respects_the_caps(
        p0 in vec3(), v0 in vec3(), p1 in vec3(), v1 in vec3(), t_min in 0.0..1.0f64,
    ) {
        // Start and end speeds inside the cap (the cap is raised otherwise), start acceleration
        // zero: the guarantee of `Quintic::plan` (a start acceleration can make every duration
        // exceed the caps; see its documentation).
        let v0 = v0 * 0.25;
        let v1 = v1 * 0.25;
        let a0 = Vector3::zeros();
        let limits = ReferenceLimits { max_speed_m_s: 1.0, max_acceleration_m_s2: 2.0 };
        let start = ReferencePoint { position_m: p0, velocity_m_s: v0, acceleration_m_s2: a0, ..ReferencePoint::at_rest(p0) };
        let q = Quintic::plan(&start, p1, v1, t_min, &limits);
        prop_assert!(q.duration_s() >= t_min);
        let (v, a) = sampled_peaks(&q);
        prop_assert!(v <= 1.0 + 1e-9, "peak speed {} over {} s", v, q.duration_s());
        prop_assert!(a <= 2.0 + 1e-9, "peak acceleration {} over {} s", a, q.duration_s());
        // The fast peak search agrees with the dense sampling.
        prop_assert!((q.peak_speed_m_s() - v).abs() < 1e-6);
    }
}

proptest! {
    /// With any start acceleration, `plan_within` gives a segment within the caps or none.
    #[test]
    fn plan_within_meets_the_caps_or_declines(
        p0 in vec3(), v0 in vec3(), a0 in vec3(), p1 in vec3(), v1 in vec3(),
    ) {
        let limits = ReferenceLimits { max_speed_m_s: 1.0, max_acceleration_m_s2: 2.0 };
        let start = ReferencePoint {
            position_m: p0,
            velocity_m_s: v0 * 0.25,
            acceleration_m_s2: a0 * 0.5,
            ..ReferencePoint::at_rest(p0)
        };
        if let Some(q) = Quintic::plan_within(&start, p1, v1 * 0.25, 0.2, &limits) {
            let (v, a) = sampled_peaks(&q);
            prop_assert!(v <= 1.0 + 1e-9, "peak speed {}", v);
            prop_assert!(a <= 2.0 + 1e-9, "peak acceleration {}", a);
        }
    }
}

proptest! {
    /// A stop, where there is one, lasts at least its minimum, ends at rest where it says, and
    /// meets the caps.
    #[test]
    fn brake_stops_within_the_caps_or_declines(
        p0 in vec3(), v0 in vec3(), a0 in vec3(), t_min in 0.0..0.5f64,
    ) {
        let limits = ReferenceLimits { max_speed_m_s: 1.0, max_acceleration_m_s2: 2.0 };
        let start = ReferencePoint {
            position_m: p0,
            velocity_m_s: v0 * 0.25,
            acceleration_m_s2: a0 * 0.5,
            ..ReferencePoint::at_rest(p0)
        };
        if let Some(q) = Quintic::brake_within(&start, t_min, &limits) {
            prop_assert!(q.duration_s() >= t_min);
            prop_assert_eq!(q.end_velocity_m_s(), Vector3::zeros());
            // The polynomial itself comes to rest at the end position.
            let end = q.sample(q.duration_s() * (1.0 - 1e-12));
            prop_assert!((end.position_m - q.end_position_m()).norm() < 1e-9);
            prop_assert!(end.velocity_m_s.norm() < 1e-9);
            let (v, a) = sampled_peaks(&q);
            prop_assert!(v <= 1.0 + 1e-9, "peak speed {}", v);
            prop_assert!(a <= 2.0 + 1e-9, "peak acceleration {}", a);
        }
    }
}

/// Found by the property above: from rest, a tiny `T_min` and a far end point, the search's
/// lengthenings (10⁴ times the first duration) stopped short of any duration meeting the caps, and
/// the best infeasible one (2.9 % over the speed cap) was returned.
#[test]
fn tiny_minimum_duration_still_meets_the_caps() {
    let limits = ReferenceLimits {
        max_speed_m_s: 1.0,
        max_acceleration_m_s2: 2.0,
    };
    let start = ReferencePoint::at_rest(Vector3::new(1.6696944821192765, 0.0, 0.0));
    let q = Quintic::plan(
        &start,
        Vector3::new(0.0, 1.8200956808645783, 0.0),
        Vector3::new(0.0, -0.25 * 1.6064552544161295, 0.0),
        0.0004446642845586729,
        &limits,
    );
    let (v, a) = sampled_peaks(&q);
    assert!(
        v <= 1.0 + 1e-9 && a <= 2.0 + 1e-9,
        "peaks {v} m/s, {a} m/s² over {} s",
        q.duration_s()
    );
}
