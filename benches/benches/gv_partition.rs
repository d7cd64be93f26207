//! The GV partition and the disk-sensor objective at growing swarm sizes.
//!
//! `n ∈ {100, 300, 1000, 3000, 10000}` disk agents (sensing radius 0.5 m, uncertainty 0.05 m)
//! uniformly at random in `[0, √n]²` ([`uniform_disk_swarm`], seed 42): one agent per square
//! metre, so a partition whose work is local grows linearly in `n`.
//!
//! - group `gv_partition`: [`gv_cells`] with [`DiskPartitionKind::Gv`]; with
//!   `GVCOVER_BENCH_LARGE=1` also `n = 30000` and `n = 100000` (the scale issue's "100,000 agents
//!   in at most 3 s on one thread"; one run takes seconds, so these add a few minutes);
//! - group `awgv_partition`: [`gv_cells`] with [`DiskPartitionKind::Awgv`] on the same positions
//!   with heterogeneous sensing radii drawn uniformly from [`AWGV_RADII_M`]
//!   ([`heterogeneous_disk_swarm`]), up to `n = 10000` (the AWGV issue's target: within 1.3× of
//!   `gv_partition` at the same `n`);
//! - group `evaluate_disk`: [`evaluate_disk`] (the partition, the guaranteed footprints, `H` and
//!   the coverage). One run at `n = 10000` takes seconds, so ten samples would take well over a
//!   minute: that size is measured only with `GVCOVER_BENCH_LARGE=1`, and larger ones never here
//!   (`examples/peak_memory.rs` runs one at 100,000).
//!
//! After the criterion groups, a short manual timing loop fits `ln t = k ln n + c` to the median
//! wall time per `n` (one warm-up run, then a block of 3 to 25 runs lasting at least 0.3 s) and
//! prints `gv_partition fitted exponent: k` (and the same for `evaluate_disk`) to stderr, because
//! criterion does not hand its estimates back to the caller. It also prints, for every `n`, the
//! time per agent relative to that at `n = 1000` (the scale issue's growth criterion: at most 1.5
//! at 100,000). The loop reads the process's on-CPU time over the block (all threads, Linux),
//! which leaves out the time spent waiting for a core on a loaded machine, and prints the
//! exponent and ratios fitted to it as well. The loop runs only for the groups criterion's name
//! filter selects; it is skipped with `GVCOVER_BENCH_FIT=0` and outside criterion's benchmark
//! mode (`--list`, `--test`, `--profile-time`, `cargo test --benches`). The partition's per-agent
//! parallel maps use rayon's global pool: `RAYON_NUM_THREADS=1` measures one thread.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput};
use gvcover_benches::{
    fit_power_law, heterogeneous_disk_swarm, large_sizes, median, per_agent_ratio, process_cpu_ns,
    rayon_threads, timing_loops, uniform_disk_swarm, wants_group,
};
use gvcover_geometry::{Density, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, GvCells, evaluate_disk, gv_cells};
use gvcover_sensing::DiskAgent;

/// Swarm sizes.
const SIZES: [usize; 5] = [100, 300, 1000, 3000, 10000];
/// Further sizes of the `gv_partition` group with `GVCOVER_BENCH_LARGE=1`.
const LARGE_SIZES: [usize; 2] = [30_000, 100_000];
/// The size against which the fit loop compares the time per agent.
const REFERENCE_N: usize = 1000;
/// Seed of the placement.
const SEED: u64 = 42;
/// Sensing radius `r^s`, metres.
const RADIUS_M: f64 = 0.5;
/// Uncertainty radius `r^u`, metres (the issue's `r = 0.05` for 1,000 agents).
const UNCERTAINTY_M: f64 = 0.05;
/// Sizes at or above this are left out of the `evaluate_disk` group unless
/// `GVCOVER_BENCH_LARGE=1`.
const LARGE_OBJECTIVE: usize = 10000;
/// The largest size of the `evaluate_disk` group, whatever the environment.
const MAX_OBJECTIVE: usize = 10000;

/// The range the `awgv_partition` group draws sensing radii from, metres (mean 0.5, the GV
/// workload's radius).
const AWGV_RADII_M: (f64, f64) = (0.3, 0.7);

/// The `awgv_partition` group's workloads: the sizes of [`SIZES`], heterogeneous radii.
fn awgv_workloads() -> Vec<Workload> {
    SIZES
        .iter()
        .map(|&n| {
            Workload::new(
                n,
                heterogeneous_disk_swarm(n, SEED, AWGV_RADII_M, UNCERTAINTY_M),
            )
        })
        .collect()
}

fn awgv_partition(w: &Workload) -> GvCells {
    gv_cells(&w.region, &w.agents, DiskPartitionKind::Awgv, &w.tol)
        .expect("generated agents are finite with non-negative radii")
}

/// The workloads of the `evaluate_disk` group and fit.
fn objective_loads(loads: &[Workload]) -> impl Iterator<Item = &Workload> {
    let large = large_sizes();
    loads
        .iter()
        .filter(move |w| w.n <= MAX_OBJECTIVE && (large || w.n < LARGE_OBJECTIVE))
}

/// One workload: the region, its tolerances and the agents.
struct Workload {
    n: usize,
    region: Region,
    tol: Tolerance,
    agents: Vec<DiskAgent>,
}

impl Workload {
    /// A generated swarm with the tolerances of its region.
    fn new(n: usize, (region, agents): (Region, Vec<DiskAgent>)) -> Self {
        let tol = Tolerance::for_extent(region.extent());
        Self {
            n,
            region,
            tol,
            agents,
        }
    }
}

/// The workloads of every size asked for (the large ones only with `GVCOVER_BENCH_LARGE=1`).
fn workloads() -> Vec<Workload> {
    let large: &[usize] = if large_sizes() { &LARGE_SIZES } else { &[] };
    SIZES
        .iter()
        .chain(large)
        .map(|&n| Workload::new(n, uniform_disk_swarm(n, SEED, RADIUS_M, UNCERTAINTY_M)))
        .collect()
}

/// The GV cells, returned whole so that none of the work can be optimised away (they are dropped
/// inside the timing either way).
fn partition(w: &Workload) -> GvCells {
    gv_cells(&w.region, &w.agents, DiskPartitionKind::Gv, &w.tol)
        .expect("generated agents are finite with non-negative radii")
}

fn objective(w: &Workload) -> f64 {
    evaluate_disk(
        &w.region,
        &Density::Uniform,
        &w.agents,
        DiskPartitionKind::Gv,
        &w.tol,
    )
    .expect("generated agents are finite with non-negative radii")
    .h
}

/// Settings for groups whose largest case takes a large fraction of a second per run: flat
/// sampling (every sample the same number of iterations, so at least `sample_size` runs rather
/// than the 55 of linear sampling), ten samples and a short measurement window.
fn configure(group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
}

fn bench(c: &mut Criterion, loads: &[Workload]) {
    let mut group = c.benchmark_group("gv_partition");
    configure(&mut group);
    for w in loads {
        group.throughput(Throughput::Elements(w.n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(w.n), w, |b, w| {
            b.iter(|| partition(black_box(w)))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("awgv_partition");
    configure(&mut group);
    for w in &awgv_workloads() {
        group.throughput(Throughput::Elements(w.n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(w.n), w, |b, w| {
            b.iter(|| awgv_partition(black_box(w)))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("evaluate_disk");
    configure(&mut group);
    for w in objective_loads(loads) {
        group.throughput(Throughput::Elements(w.n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(w.n), w, |b, w| {
            b.iter(|| objective(black_box(w)))
        });
    }
    group.finish();
}

/// Shortest block of timed runs, seconds: long against the lag of [`process_cpu_ns`].
const MIN_BLOCK_S: f64 = 0.3;

/// One size's timings.
struct Timing {
    /// Median wall time of one run, seconds.
    wall_s: f64,
    /// Mean on-CPU time of one run over the block, seconds, when available.
    cpu_s: Option<f64>,
    /// Number of timed runs.
    reps: usize,
}

/// Times `f`: one untimed warm-up run, then a block of at least three runs lasting about
/// [`MIN_BLOCK_S`] (at most 25 runs).
fn time_block<T>(mut f: impl FnMut() -> T) -> Timing {
    let start = Instant::now();
    black_box(f());
    let warm_s = start.elapsed().as_secs_f64();
    let reps = ((MIN_BLOCK_S / warm_s).ceil() as usize).clamp(3, 25);
    let cpu_start = process_cpu_ns();
    let wall: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .collect();
    let cpu_s = match (cpu_start, process_cpu_ns()) {
        (Some(a), Some(b)) => Some(b.saturating_sub(a) as f64 * 1e-9 / reps as f64),
        _ => None,
    };
    Timing {
        wall_s: median(&wall).expect("at least one finite sample"),
        cpu_s,
        reps,
    }
}

/// Times `f` at every size, prints the medians, the fitted exponents and the time per agent
/// relative to [`REFERENCE_N`] to stderr.
fn fit<'a>(
    label: &str,
    loads: impl IntoIterator<Item = &'a Workload>,
    f: impl Fn(&Workload) -> f64,
) {
    let mut wall_points = Vec::new();
    let mut cpu_points = Vec::new();
    for w in loads {
        let t = time_block(|| f(w));
        let cpu_text = t
            .cpu_s
            .map_or(String::from("n/a"), |c| format!("{:.3} ms", c * 1e3));
        eprintln!(
            "{label} n={:>5}: median {:>10.3} ms wall ({:>7.2} µs per agent), mean on-CPU {cpu_text}, {} runs",
            w.n,
            t.wall_s * 1e3,
            t.wall_s * 1e6 / w.n as f64,
            t.reps,
        );
        let (wall, cpu) = (t.wall_s, t.cpu_s);
        wall_points.push((w.n as f64, wall));
        if let Some(c) = cpu {
            cpu_points.push((w.n as f64, c));
        }
    }
    match fit_power_law(&wall_points) {
        Some(fit) => eprintln!("{label} fitted exponent: {:.3}", fit.exponent),
        None => eprintln!("{label} fitted exponent: not available (degenerate timings)"),
    }
    if cpu_points.len() == wall_points.len()
        && let Some(fit) = fit_power_law(&cpu_points)
    {
        eprintln!("{label} fitted exponent (on-CPU time): {:.3}", fit.exponent);
    }
    let reference = REFERENCE_N as f64;
    let ratios = |points: &[(f64, f64)]| {
        per_agent_ratio(points, reference).map(|r| {
            r.iter()
                .map(|(n, q)| format!("{n}: {q:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
    };
    match ratios(&wall_points) {
        Some(text) => eprintln!("{label} time per agent ÷ that at n={REFERENCE_N} (wall): {text}"),
        None => eprintln!("{label} time per agent ratio: no timing at n={REFERENCE_N}"),
    }
    if cpu_points.len() == wall_points.len()
        && let Some(text) = ratios(&cpu_points)
    {
        eprintln!("{label} time per agent ÷ that at n={REFERENCE_N} (on-CPU): {text}");
    }
}

fn main() {
    let loads = workloads();
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c, &loads);
    c.final_summary();

    let Some(filter) = timing_loops() else {
        return;
    };
    let filter = filter.as_deref();
    eprintln!("timing loops on {} rayon thread(s)", rayon_threads());
    if wants_group(filter, "gv_partition") {
        fit("gv_partition", &loads, |w| partition(w).cells.len() as f64);
    }
    if wants_group(filter, "awgv_partition") {
        fit("awgv_partition", &awgv_workloads(), |w| {
            awgv_partition(w).cells.len() as f64
        });
    }
    if wants_group(filter, "evaluate_disk") {
        fit("evaluate_disk", objective_loads(&loads), objective);
    }
}
