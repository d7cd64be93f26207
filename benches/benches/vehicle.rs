//! The flown paper run: [`gvcover_vehicle::Tracker`] over 750 coverage steps of 0.2 s at 2 ms
//! inner steps (75,000 controller evaluations and RK4 steps) for one vehicle.
//!
//! The paper's run has six vehicles, which fly independently: six times this figure. The
//! target is the six-vehicle 150 s run in a few seconds at most.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gvcover_vehicle::nalgebra::Vector3;
use gvcover_vehicle::{Tracker, TrackerConfig};

/// The coverage step, seconds.
const STEP_S: f64 = 0.2;
/// Coverage steps of the paper's 150 s run.
const STEPS: usize = 750;

/// A slow outward spiral at about 0.1 m/s, as coverage planning moves a set-point.
fn setpoint(t: f64) -> Vector3<f64> {
    let r = 0.3 + 0.004 * t;
    let angle = 0.1 * t / (0.3 + 0.002 * t);
    Vector3::new(
        r * angle.cos(),
        r * angle.sin(),
        1.5 + 0.3 * (0.02 * t).sin(),
    )
}

/// Flies the 750 steps; returns the largest tracking error, so the work cannot be elided.
fn fly(config: &TrackerConfig) -> f64 {
    let mut tracker = Tracker::new(config.clone(), setpoint(0.0))
        .unwrap_or_else(|e| panic!("default tracker: {e}"));
    let mut worst: f64 = 0.0;
    for k in 1..=STEPS {
        let step = tracker
            .track(setpoint(k as f64 * STEP_S), STEP_S)
            .unwrap_or_else(|e| panic!("step {k}: {e}"));
        worst = worst.max(step.max_error_m);
    }
    worst
}

fn vehicle(c: &mut Criterion) {
    let config = TrackerConfig::default();
    let mut group = c.benchmark_group("vehicle");
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("one_vehicle_750_steps", |b| {
        b.iter(|| fly(black_box(&config)))
    });
    group.finish();
}

criterion_group!(benches, vehicle);
criterion_main!(benches);
