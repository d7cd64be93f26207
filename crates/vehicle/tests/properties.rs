//! Random set-point sequences: the flight stays finite and settles on the last set-point.

use gvcover_vehicle::{Tracker, TrackerConfig};
use nalgebra::Vector3;
use proptest::prelude::*;

/// Distance from the final set-point allowed after 8 s of settling, metres.
const SETTLED_M: f64 = 1e-4;

fn setpoint() -> impl Strategy<Value = Vector3<f64>> {
    (-1.5..1.5f64, -1.5..1.5f64, 0.5..2.5f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Each set-point held for 1 to 10 coverage steps of 0.2 s (so the reference is often
    /// re-planned in mid-flight, while moving and accelerating), then the last one for 8 s.
    #[test]
    fn random_setpoints_stay_finite_and_settle(
        seq in prop::collection::vec((setpoint(), 1usize..=10), 1..=6),
    ) {
        let mut t = Tracker::new(TrackerConfig::default(), Vector3::new(0.0, 0.0, 1.0)).unwrap();
        let mut worst: f64 = 0.0;
        let mut fastest: f64 = 0.0;
        for (p, hold) in &seq {
            for _ in 0..*hold {
                let s = t.track(*p, 0.2).unwrap();
                prop_assert!(t.state().is_finite());
                worst = worst.max(s.max_error_m);
                for q in t.segments() {
                    fastest = fastest.max(q.peak_speed_m_s());
                }
            }
        }
        // The reference keeps to the 1 m/s speed cap through every re-plan.
        prop_assert!(fastest <= 1.0 + 1e-9, "reference speed reached {} m/s", fastest);
        let last = seq[seq.len() - 1].0;
        for _ in 0..40 {
            let s = t.track(last, 0.2).unwrap();
            prop_assert!(t.state().is_finite());
            worst = worst.max(s.max_error_m);
        }
        let d = (t.position() - last).norm();
        prop_assert!(d < SETTLED_M, "ended {} m from the last set-point", d);
        // Re-planning mid-flight keeps the reference smooth: the tracking error stays small.
        prop_assert!(worst < 0.01, "tracking error reached {} m", worst);
    }
}
