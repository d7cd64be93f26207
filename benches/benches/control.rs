//! One control step: the partition and the gradients of every agent, then the explicit step
//! (`gvcover_control::Stepper::step`).
//!
//! - `control_step/planning-square`: the six agents of Section 5.2 at the paper's start (the
//!   whole 750-step paper run is 750 of these; its wall time is in `summary.json` of a run);
//! - `ptz_step/N`: `N` PTZ agents at random poses ([`random_ptz_swarm`], seed 42), each footprint
//!   overlapping a few neighbours', N = 100, 300, 1,000 (and 3,000, 10,000 with
//!   `GVCOVER_BENCH_LARGE=1`; one step of 10,000 takes seconds). After criterion, a manual timing
//!   loop prints the fitted growth exponent.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, Throughput};
use gvcover_benches::{fit_power_law, median, random_ptz_swarm};
use gvcover_control::{Gains, Stepper, StepperConfig, Swarm, law_by_name};
use gvcover_geometry::{Density, Tolerance};
use gvcover_runner::Scenario;

fn paper_stepper() -> Stepper {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/paper/5.2-case1-square.toml");
    let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let c = s.control().unwrap_or_else(|| panic!("no [control]"));
    let law = law_by_name("gradient").unwrap_or_else(|| panic!("no gradient law"));
    let config = StepperConfig {
        dt_s: c.dt_s(),
        gains: c.gains(),
        monotone: false,
        max_halvings: 10,
    };
    let tol = Tolerance::for_extent(s.region().extent());
    Stepper::new(
        s.region().clone(),
        *s.density(),
        s.swarm().clone(),
        law,
        config,
        tol,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn random_stepper(n: usize) -> Stepper {
    let (region, camera, agents) = random_ptz_swarm(n, 42);
    let law = law_by_name("gradient").unwrap_or_else(|| panic!("no gradient law"));
    let gains = Gains {
        xy: 0.25,
        z: 0.25,
        pan: 0.0005,
        tilt: 0.0005,
        zoom: 0.0005,
    };
    let config = StepperConfig {
        dt_s: 0.2,
        gains,
        monotone: false,
        max_halvings: 10,
    };
    let tol = Tolerance::for_extent(region.extent());
    Stepper::new(
        region,
        Density::Uniform,
        Swarm::Ptz { camera, agents },
        law,
        config,
        tol,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn sizes() -> Vec<usize> {
    let mut n = vec![100, 300, 1000];
    if std::env::var_os("GVCOVER_BENCH_LARGE").is_some() {
        n.extend([3000, 10_000]);
    }
    n
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("control_step");
    group.measurement_time(Duration::from_secs(5));
    group.bench_function("planning-square", |b| {
        b.iter_batched(
            paper_stepper,
            |mut s| black_box(s.step()),
            BatchSize::LargeInput,
        )
    });
    group.finish();
    let mut group = c.benchmark_group("ptz_step");
    group
        .sample_size(10)
        .sampling_mode(criterion::SamplingMode::Flat)
        .measurement_time(Duration::from_secs(5));
    for n in sizes() {
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(n.to_string(), |b| {
            b.iter_batched(
                || random_stepper(n),
                |mut s| black_box(s.step()),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
    c.final_summary();
    // Growth: the median of three timed steps at each size, fitted as time ∝ N^k.
    let points: Vec<(f64, f64)> = sizes()
        .into_iter()
        .map(|n| {
            let times: Vec<f64> = (0..3)
                .map(|_| {
                    let mut s = random_stepper(n);
                    let t = Instant::now();
                    let _ = black_box(s.step());
                    t.elapsed().as_secs_f64()
                })
                .collect();
            #[allow(clippy::cast_precision_loss)]
            let n = n as f64;
            (n, median(&times).unwrap_or(f64::NAN))
        })
        .collect();
    if let Some(fit) = fit_power_law(&points) {
        eprintln!(
            "ptz_step fitted exponent: {:.3} (time ∝ N^k over {:?})",
            fit.exponent, points
        );
    }
}
