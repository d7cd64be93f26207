//! One control step: the partition and the gradients of every agent, then the explicit step
//! (`gvcover_control::Stepper::step`).
//!
//! - `control_step/planning-square`: the six agents of Section 5.2 at the paper's start (the
//!   whole 750-step paper run is 750 of these; its wall time is in `summary.json` of a run);
//! - `ptz_step/N`: `N` PTZ agents at random poses ([`random_ptz_swarm`], seed 42), each footprint
//!   overlapping a few neighbours';
//! - `gv_step/N`: `N` disk agents with GV cells and the gradient law on the scale issue's workload
//!   ([`uniform_disk_swarm`]`(N, 42, 0.5, 0.05)`: uniformly at random in `[0, √N]²`, sensing
//!   radius 0.5 m, uncertainty 0.05 m). A step is the move, `evaluate_disk` of the new state (GV
//!   cells, `H`, coverage) and `disk_gradient` there (the cells again and every agent's gradient);
//! - `gv_gradient/N`: `disk_gradient` alone on the same workload: the partition and the complete
//!   gradient of every agent, without the stepper's evaluation.
//!
//! N = 100, 300, 1,000, and also 3,000 and 10,000 with `GVCOVER_BENCH_LARGE=1` (one PTZ step of
//! 10,000 agents takes tens of seconds). After criterion, a manual timing loop per group (the
//! median of three timed steps per size, wall and on-CPU time) prints the fitted growth exponent
//! and the time per agent to stderr. It runs only for the groups criterion's name filter
//! selects, and not at all with `GVCOVER_BENCH_FIT=0` or outside criterion's benchmark mode
//! (`--list`, `--test`, `--profile-time`, `cargo test --benches`). The per-agent parallel maps
//! use rayon's global pool, so `RAYON_NUM_THREADS=1` measures one thread.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, Throughput};
use gvcover_benches::{
    fit_power_law, large_sizes, median, process_cpu_ns, random_ptz_swarm, timing_loops,
    uniform_disk_swarm, wants_group,
};
use gvcover_control::{Gains, Stepper, StepperConfig, Swarm, disk_gradient, law_by_name};
use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::DiskPartitionKind;
use gvcover_runner::Scenario;
use gvcover_sensing::DiskAgent;

/// Seed of every random swarm.
const SEED: u64 = 42;
/// Sensing radius of the disk agents, metres (the scale issue's workload).
const RADIUS_M: f64 = 0.5;
/// Uncertainty radius of the disk agents, metres.
const UNCERTAINTY_M: f64 = 0.05;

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
        s.density().clone(),
        s.swarm().clone(),
        law,
        config,
        tol,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// A gradient-law stepper over `swarm` with step 0.2 s.
fn stepper(region: Region, swarm: Swarm, gains: Gains) -> Stepper {
    let law = law_by_name("gradient").unwrap_or_else(|| panic!("no gradient law"));
    let config = StepperConfig {
        dt_s: 0.2,
        gains,
        monotone: false,
        max_halvings: 10,
    };
    let tol = Tolerance::for_extent(region.extent());
    Stepper::new(region, Density::Uniform, swarm, law, config, tol)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn ptz_stepper(n: usize) -> Stepper {
    let (region, camera, agents) = random_ptz_swarm(n, SEED);
    let gains = Gains {
        xy: 0.25,
        z: 0.25,
        pan: 0.0005,
        tilt: 0.0005,
        zoom: 0.0005,
    };
    stepper(region, Swarm::Ptz { camera, agents }, gains)
}

fn gv_stepper(n: usize) -> Stepper {
    let (region, agents) = uniform_disk_swarm(n, SEED, RADIUS_M, UNCERTAINTY_M);
    let gains = Gains {
        xy: 0.25,
        ..Gains::default()
    };
    let swarm = Swarm::Disk {
        partition: DiskPartitionKind::Gv,
        agents,
    };
    stepper(region, swarm, gains)
}

/// The workload of `gv_gradient/N`.
struct DiskLoad {
    region: Region,
    tol: Tolerance,
    agents: Vec<DiskAgent>,
}

impl DiskLoad {
    fn new(n: usize) -> Self {
        let (region, agents) = uniform_disk_swarm(n, SEED, RADIUS_M, UNCERTAINTY_M);
        let tol = Tolerance::for_extent(region.extent());
        Self {
            region,
            tol,
            agents,
        }
    }

    /// The GV partition and every agent's gradient.
    fn gradient(&self) -> Vec<Coord<f64>> {
        disk_gradient(
            &self.region,
            &Density::Uniform,
            &self.agents,
            DiskPartitionKind::Gv,
            &self.tol,
        )
        .unwrap_or_else(|e| panic!("generated agents are valid: {e}"))
    }
}

fn sizes() -> Vec<usize> {
    let mut n = vec![100, 300, 1000];
    if large_sizes() {
        n.extend([3000, 10_000]);
    }
    n
}

/// Settings for groups whose largest case takes a large fraction of a second or more per run.
fn configure(group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    group
        .sample_size(10)
        .sampling_mode(criterion::SamplingMode::Flat)
        .measurement_time(Duration::from_secs(5));
}

/// A criterion group of one stepper step per size.
fn bench_steps(c: &mut Criterion, name: &str, make: fn(usize) -> Stepper) {
    let mut group = c.benchmark_group(name);
    configure(&mut group);
    for n in sizes() {
        group.throughput(Throughput::Elements(n as u64));
        // `iter_batched_ref`: the stepper made by the setup is dropped outside the measurement.
        // A step drops the evaluation it replaces, as every step of a run does; dropping the
        // whole stepper (every agent's state, the new evaluation) happens once per run, not per
        // step, and `iter_batched` timed it with each step.
        group.bench_function(n.to_string(), |b| {
            b.iter_batched_ref(|| make(n), |s| black_box(s.step()), BatchSize::LargeInput)
        });
    }
    group.finish();
}

/// Growth of one group: the median of three timed runs of `run` at each size (each on a fresh
/// `setup(n)`, untimed), wall time and the process's on-CPU time (all threads, which leaves out
/// the waiting for a core on a loaded machine), each fitted as time ∝ N^k; printed to stderr.
fn fit<T, R>(label: &str, setup: impl Fn(usize) -> T, run: impl Fn(&mut T) -> R) {
    let mut wall_points = Vec::new();
    let mut cpu_points = Vec::new();
    for n in sizes() {
        let mut wall = Vec::new();
        let mut cpu = Vec::new();
        for _ in 0..3 {
            let mut s = setup(n);
            let c = process_cpu_ns();
            let t = Instant::now();
            black_box(run(&mut s));
            wall.push(t.elapsed().as_secs_f64());
            if let (Some(a), Some(b)) = (c, process_cpu_ns()) {
                cpu.push(b.saturating_sub(a) as f64 * 1e-9);
            }
        }
        let t = median(&wall).unwrap_or(f64::NAN);
        let c = median(&cpu);
        let cpu_text = c.map_or(String::from("n/a"), |c| format!("{:.3} ms", c * 1e3));
        eprintln!(
            "{label} n={n:>5}: median of 3 {:>10.3} ms wall ({:>7.1} µs per agent), on-CPU {cpu_text}",
            t * 1e3,
            t * 1e6 / n as f64
        );
        wall_points.push((n as f64, t));
        if let Some(c) = c {
            cpu_points.push((n as f64, c));
        }
    }
    match fit_power_law(&wall_points) {
        Some(fit) => eprintln!(
            "{label} fitted exponent: {:.3} (time ∝ N^k over N = {:?})",
            fit.exponent,
            sizes()
        ),
        None => eprintln!("{label} fitted exponent: not available (degenerate timings)"),
    }
    if cpu_points.len() == wall_points.len()
        && let Some(fit) = fit_power_law(&cpu_points)
    {
        eprintln!("{label} fitted exponent (on-CPU time): {:.3}", fit.exponent);
    }
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("control_step");
    group.measurement_time(Duration::from_secs(5));
    group.bench_function("planning-square", |b| {
        b.iter_batched_ref(
            paper_stepper,
            |s| black_box(s.step()),
            BatchSize::LargeInput,
        )
    });
    group.finish();
    bench_steps(&mut c, "ptz_step", ptz_stepper);
    bench_steps(&mut c, "gv_step", gv_stepper);
    let mut group = c.benchmark_group("gv_gradient");
    configure(&mut group);
    for n in sizes() {
        let load = DiskLoad::new(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(n.to_string(), |b| b.iter(|| black_box(load.gradient())));
    }
    group.finish();
    c.final_summary();

    let Some(filter) = timing_loops() else {
        return;
    };
    let filter = filter.as_deref();
    eprintln!(
        "timing loops on {} rayon thread(s)",
        gvcover_benches::rayon_threads()
    );
    if wants_group(filter, "ptz_step") {
        fit("ptz_step", ptz_stepper, |s| s.step());
    }
    if wants_group(filter, "gv_step") {
        fit("gv_step", gv_stepper, |s| s.step());
    }
    if wants_group(filter, "gv_gradient") {
        fit("gv_gradient", DiskLoad::new, |l| l.gradient());
    }
}
