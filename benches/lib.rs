//! Shared set-up for the benchmarks: seeded workloads and the arithmetic that summarises them.
//!
//! - [`SplitMix64`] and [`uniform_disk_swarm`]: `n` disk agents placed uniformly at random in the
//!   square `[0, √n]²` (one agent per square metre on average), reproducible from a seed;
//! - [`fit_power_law`] and [`median`]: the growth exponent `k` of `time ≈ C · n^k` fitted to
//!   measured medians; [`per_agent_ratio`]: the time per agent at each size relative to that at
//!   a reference size (the scale issue's "within 1.5× of the time per agent at 1,000");
//! - [`large_sizes`]: whether `GVCOVER_BENCH_LARGE=1` asks for the slow sizes;
//!   [`benchmark_mode`], [`criterion_filter`] and [`wants_group`]: whether a command line
//!   measures, and which groups it asks for;
//!   [`rayon_threads`]: the size of rayon's global pool (`RAYON_NUM_THREADS`);
//!   [`process_cpu_ns`]: the process's on-CPU time, for timings on a loaded machine.
//!
//! Nothing here times anything; the timing lives in the bench targets
//! (`benches/benches/eval.rs`, `benches/benches/gv_partition.rs`, `benches/benches/control.rs`),
//! and `docs/performance.md` reports what they measured. `benches/README.md` says how to run them.

use gvcover_geometry::{Coord, Region};
use gvcover_sensing::DiskAgent;

/// The SplitMix64 generator (Steele, Lea and Flood 2014; the seeding generator of
/// `xoshiro256**`): a 64-bit state advanced by the golden-ratio increment, each output a
/// bijective mix of the state.
///
/// ```
/// use gvcover_benches::SplitMix64;
/// let mut rng = SplitMix64::new(42);
/// assert_eq!(rng.next_u64(), 13_679_457_532_755_275_413);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose first output mixes `seed + 0x9E37_79B9_7F4A_7C15`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)`: the top 53 bits of [`SplitMix64::next_u64`] times `2^-53`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// `n` disk agents placed uniformly at random in the square `Ω = [0, √n]²`, and `Ω`.
///
/// Agent `k` gets `x = √n · u_{2k}` and `y = √n · u_{2k+1}`, where `u_0, u_1, …` are the outputs of
/// [`SplitMix64::next_f64`] seeded with `seed`; every agent has sensing radius `radius_m` and
/// uncertainty radius `uncertainty_m`. The density of agents is one per square metre whatever
/// `n`, so the work per agent of a local algorithm does not depend on `n`.
///
/// # Panics
///
/// If `n == 0` (the square would be degenerate).
///
/// ```
/// use gvcover_benches::uniform_disk_swarm;
/// let (region, agents) = uniform_disk_swarm(100, 42, 0.5, 0.05);
/// assert_eq!(region.area(), 100.0);
/// assert_eq!(agents.len(), 100);
/// assert!(agents.iter().all(|a| region.contains(a.q)));
/// ```
pub fn uniform_disk_swarm(
    n: usize,
    seed: u64,
    radius_m: f64,
    uncertainty_m: f64,
) -> (Region, Vec<DiskAgent>) {
    assert!(n > 0, "uniform_disk_swarm needs at least one agent");
    let side = (n as f64).sqrt();
    let c = |x, y| Coord { x, y };
    let region = Region::new(
        vec![c(0.0, 0.0), c(side, 0.0), c(side, side), c(0.0, side)],
        vec![],
    )
    .expect("a square with a positive side is a valid region");
    let mut rng = SplitMix64::new(seed);
    let agents = (0..n)
        .map(|_| {
            let x = side * rng.next_f64();
            let y = side * rng.next_f64();
            DiskAgent {
                q: c(x, y),
                radius_m,
                uncertainty_m,
            }
        })
        .collect();
    (region, agents)
}

/// [`uniform_disk_swarm`] with heterogeneous sensing radii: the same positions, and each agent's
/// radius drawn uniformly from `radius_range_m` by a second SplitMix64 stream (seed `!seed`), for
/// the additively weighted partition's benchmarks.
///
/// # Panics
///
/// If `n == 0`.
///
/// ```
/// use gvcover_benches::{heterogeneous_disk_swarm, uniform_disk_swarm};
/// let (_, a) = heterogeneous_disk_swarm(100, 42, (0.3, 0.7), 0.05);
/// let (_, u) = uniform_disk_swarm(100, 42, 0.5, 0.05);
/// assert!(a.iter().zip(&u).all(|(a, u)| a.q == u.q));
/// assert!(a.iter().all(|a| (0.3..0.7).contains(&a.radius_m)));
/// ```
pub fn heterogeneous_disk_swarm(
    n: usize,
    seed: u64,
    radius_range_m: (f64, f64),
    uncertainty_m: f64,
) -> (Region, Vec<DiskAgent>) {
    let (region, mut agents) = uniform_disk_swarm(n, seed, radius_range_m.0, uncertainty_m);
    let mut rng = SplitMix64::new(!seed);
    for a in &mut agents {
        a.radius_m = radius_range_m.0 + (radius_range_m.1 - radius_range_m.0) * rng.next_f64();
    }
    (region, agents)
}

/// A least-squares fit of `ln t = k · ln n + c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerFit {
    /// The growth exponent `k`: `1` is linear growth, `2` quadratic.
    pub exponent: f64,
    /// The intercept `c` (natural logarithm of the time at `n = 1`, in the unit of the input).
    pub log_coefficient: f64,
}

/// Fits `ln t = k · ln n + c` to the points `(n, t)` by ordinary least squares.
///
/// `None` when fewer than two points have positive, finite `n` and `t`, or when all those `n` are
/// equal; other points are ignored.
///
/// ```
/// use gvcover_benches::fit_power_law;
/// let fit = fit_power_law(&[(10.0, 3.0), (100.0, 30.0), (1000.0, 300.0)]).unwrap();
/// assert!((fit.exponent - 1.0).abs() < 1e-12);
/// ```
pub fn fit_power_law(points: &[(f64, f64)]) -> Option<PowerFit> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(n, t)| n.is_finite() && t.is_finite() && *n > 0.0 && *t > 0.0)
        .map(|(n, t)| (n.ln(), t.ln()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let m = logs.len() as f64;
    let mean_x = logs.iter().map(|p| p.0).sum::<f64>() / m;
    let mean_y = logs.iter().map(|p| p.1).sum::<f64>() / m;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    if !(sxx > 0.0) {
        return None;
    }
    let exponent = sxy / sxx;
    Some(PowerFit {
        exponent,
        log_coefficient: mean_y - exponent * mean_x,
    })
}

/// The median of `samples` (the mean of the two middle values for an even count); `None` when
/// empty or when a sample is NaN.
///
/// ```
/// assert_eq!(gvcover_benches::median(&[3.0, 1.0, 2.0]), Some(2.0));
/// ```
pub fn median(samples: &[f64]) -> Option<f64> {
    if samples.is_empty() || samples.iter().any(|s| s.is_nan()) {
        return None;
    }
    let mut s = samples.to_vec();
    s.sort_by(f64::total_cmp);
    let mid = s.len() / 2;
    Some(if s.len() % 2 == 1 {
        s[mid]
    } else {
        0.5 * (s[mid - 1] + s[mid])
    })
}

/// Whether the environment variable `GVCOVER_BENCH_LARGE` is `1`: the benches then add the sizes
/// whose single run takes seconds (and so whose criterion group takes minutes).
pub fn large_sizes() -> bool {
    std::env::var("GVCOVER_BENCH_LARGE").is_ok_and(|v| v == "1")
}

/// The number of threads of rayon's global pool, which the per-agent parallel maps of
/// `partition` and `control` use: the machine's cores unless `RAYON_NUM_THREADS` says otherwise.
pub fn rayon_threads() -> usize {
    rayon::current_num_threads()
}

/// Nanoseconds all threads of this process have spent on a CPU, the sum of
/// `/proc/self/task/*/schedstat` (Linux); `None` elsewhere. The work runs on rayon's pool
/// threads, not on the thread that calls the partition (which only waits), so every thread is
/// counted: with `RAYON_NUM_THREADS=1` this is the one-thread time, with more threads the total
/// over them (plus the little the idle workers spin). Unlike wall time it leaves out the time
/// spent waiting for a core, which matters on a machine shared with other jobs. The kernel
/// brings the counters up to date only at scheduler ticks and context switches, so one reading
/// can lag by a tick (a few milliseconds): read it around a block of runs that lasts much longer
/// than that.
pub fn process_cpu_ns() -> Option<u64> {
    let mut total = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let path = task.ok()?.path().join("schedstat");
        // A thread that ended between the listing and the read has nothing left to count.
        let Ok(text) = std::fs::read_to_string(path) else {
            continue;
        };
        total += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

/// Whether a criterion command line runs the benchmarks, as criterion 0.8 decides: `--bench`
/// (which `cargo bench` passes) without `--test`, `--list` or `--profile-time`. `cargo test
/// --benches` passes no `--bench`, and criterion then runs each benchmark once as a test; the
/// benches' own timing loops follow the same rule, so a test run stays quick.
///
/// ```
/// use gvcover_benches::benchmark_mode;
/// assert!(benchmark_mode(["--bench", "gv_step"]));
/// assert!(!benchmark_mode(["gv_step"]));
/// assert!(!benchmark_mode(["--bench", "--list"]));
/// assert!(!benchmark_mode(["--bench", "--profile-time", "5"]));
/// ```
pub fn benchmark_mode<S: AsRef<str>>(args: impl IntoIterator<Item = S>) -> bool {
    let mut bench = false;
    for a in args {
        match a.as_ref() {
            "--bench" => bench = true,
            "--test" | "--list" | "--profile-time" => return false,
            _ => {}
        }
    }
    bench
}

/// The name filter of a criterion command line (the first argument that is neither an option nor
/// an option's value), if any: `cargo bench --bench control -- gv_step --quick` gives `gv_step`.
/// The benches' own timing loops use it to skip groups that were not asked for.
///
/// ```
/// let args = ["--bench", "--sample-size", "10", "gv_step/1000", "--quick"];
/// assert_eq!(gvcover_benches::criterion_filter(args), Some("gv_step/1000".to_owned()));
/// ```
pub fn criterion_filter<S: AsRef<str>>(args: impl IntoIterator<Item = S>) -> Option<String> {
    /// Criterion 0.8's options that take a value as the next argument.
    const WITH_VALUE: [&str; 19] = [
        "-c",
        "--color",
        "-s",
        "--save-baseline",
        "-b",
        "--baseline",
        "--baseline-lenient",
        "--load-baseline",
        "--sample-size",
        "--warm-up-time",
        "--measurement-time",
        "--nresamples",
        "--noise-threshold",
        "--confidence-level",
        "--significance-level",
        "--profile-time",
        "--plotting-backend",
        "--output-format",
        "--format",
    ];
    let mut args = args.into_iter();
    while let Some(a) = args.next() {
        let a = a.as_ref();
        if WITH_VALUE.contains(&a) {
            args.next();
        } else if !a.starts_with('-') {
            return Some(a.to_owned());
        }
    }
    None
}

/// Whether this bench process should run the manual timing loops after criterion (not with
/// `GVCOVER_BENCH_FIT=0`, nor outside criterion's benchmark mode, [`benchmark_mode`]), and if so
/// criterion's name filter from the command line ([`criterion_filter`]).
pub fn timing_loops() -> Option<Option<String>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let wanted = std::env::var("GVCOVER_BENCH_FIT").map_or(true, |v| v != "0");
    (wanted && benchmark_mode(&args)).then(|| criterion_filter(&args))
}

/// Whether a bench's timing loop for `group` should run under the criterion `filter` (the
/// filter names the group, or a benchmark of it such as `gv_step/1000`, or is absent).
///
/// ```
/// use gvcover_benches::wants_group;
/// assert!(wants_group(None, "gv_step"));
/// assert!(wants_group(Some("gv_step/1000"), "gv_step"));
/// assert!(wants_group(Some("step"), "gv_step"));
/// assert!(!wants_group(Some("ptz_step"), "gv_step"));
/// ```
pub fn wants_group(filter: Option<&str>, group: &str) -> bool {
    filter.is_none_or(|f| group.contains(f) || f.starts_with(&format!("{group}/")))
}

/// For every point `(n, t)`, `(n, (t / n) / (t_ref / n_ref))`: the time per agent relative to the
/// time per agent at `reference_n`. A local algorithm keeps the ratio near 1; the scale issue asks
/// for at most 1.5 at 100,000 agents against 1,000.
///
/// `None` when no point has `n == reference_n`, or when that point's `n` or `t` is not positive
/// and finite. When several points have `n == reference_n`, the first is the reference.
///
/// ```
/// use gvcover_benches::per_agent_ratio;
/// let r = per_agent_ratio(&[(1000.0, 2.0), (10000.0, 30.0)], 1000.0).unwrap();
/// assert_eq!(r, vec![(1000.0, 1.0), (10000.0, 1.5)]);
/// ```
pub fn per_agent_ratio(points: &[(f64, f64)], reference_n: f64) -> Option<Vec<(f64, f64)>> {
    let &(n_ref, t_ref) = points.iter().find(|(n, _)| *n == reference_n)?;
    let per_ref = t_ref / n_ref;
    if !(per_ref > 0.0 && per_ref.is_finite()) {
        return None;
    }
    Some(points.iter().map(|&(n, t)| (n, t / n / per_ref)).collect())
}

/// `n` PTZ agents at random poses over the square `[0, √n · 1.2]²` (Section 5.2's camera limits),
/// placed with [`SplitMix64`] from `seed`: ground position, altitude in `[0.5, 1.5]` m, pan, tilt
/// within ±20° and half field of view in `[16°, 30°]`, in that order per agent; uncertainty
/// `r^q = r^z = 0.05` m. At these densities each footprint overlaps a few neighbours'.
///
/// Returns the region, the camera and the agents. Panics for `n = 0` (no region).
pub fn random_ptz_swarm(
    n: usize,
    seed: u64,
) -> (
    Region,
    gvcover_sensing::PtzCamera,
    Vec<gvcover_partition::PtzAgent>,
) {
    use gvcover_sensing::{
        ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, Uncertainty,
    };
    assert!(n > 0, "a swarm needs at least one agent");
    #[allow(clippy::cast_precision_loss)]
    let side = (n as f64).sqrt() * 1.2;
    let c = |x, y| Coord { x, y };
    let region = Region::new(
        vec![c(0.0, 0.0), c(side, 0.0), c(side, side), c(0.0, side)],
        vec![],
    )
    .unwrap_or_else(|e| panic!("square region: {e}"));
    let camera = PtzCamera {
        limits: PtzLimits {
            z_min_m: 0.3,
            z_max_m: 2.3,
            tilt_max_rad: 30f64.to_radians(),
            half_fov_min_rad: 15f64.to_radians(),
            half_fov_max_rad: 35f64.to_radians(),
        },
        footprint: FootprintModel::Paper,
        erosion: ErosionMode::Paper,
    };
    let mut rng = SplitMix64::new(seed);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let agents = (0..n)
        .map(|_| gvcover_partition::PtzAgent {
            pose: PtzPose {
                q: c(u(0.0, side), u(0.0, side)),
                z_m: u(0.5, 1.5),
                pan_rad: u(-std::f64::consts::PI, std::f64::consts::PI),
                tilt_rad: u(-20.0, 20.0).to_radians(),
                half_fov_rad: u(16.0, 30.0).to_radians(),
            },
            uncertainty: Uncertainty {
                horizontal_m: 0.05,
                vertical_m: 0.05,
            },
        })
        .collect();
    (region, camera, agents)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values computed independently in Python 3 with integer arithmetic:
    /// `s = (s + 0x9E3779B97F4A7C15) % 2**64`, then the two multiply-xorshift rounds, from
    /// `s = 42`.
    #[test]
    fn splitmix64_matches_reference_outputs() {
        let mut rng = SplitMix64::new(42);
        let got: Vec<u64> = (0..4).map(|_| rng.next_u64()).collect();
        assert_eq!(
            got,
            [
                13_679_457_532_755_275_413,
                2_949_826_092_126_892_291,
                5_139_283_748_462_763_858,
                6_349_198_060_258_255_764,
            ]
        );
    }

    /// `x_k = √n · (out_{2k} >> 11) · 2^-53`, `y_k` from `out_{2k+1}`, computed in Python 3 for
    /// seed 42; the values are exact products of doubles, so they must agree to the last bit.
    #[test]
    fn first_agents_match_reference_coordinates() {
        let (_, agents) = uniform_disk_swarm(100, 42, 0.5, 0.05);
        assert_eq!(agents[0].q.x, 7.415648787718233);
        assert_eq!(agents[0].q.y, 1.599103928769201);
        assert_eq!(agents[1].q.x, 2.786011302551387);
        assert_eq!(agents[1].q.y, 3.4419071652363753);
        let (region, agents) = uniform_disk_swarm(1000, 42, 0.5, 0.05);
        assert_eq!(agents[0].q.x, 23.450340497056093);
        assert_eq!(agents[0].q.y, 5.056810630234332);
        assert_eq!(agents[1].q.x, 8.810141303034857);
        assert_eq!(agents[1].q.y, 10.884266137000465);
        assert_eq!(agents[1].radius_m, 0.5);
        assert_eq!(agents[1].uncertainty_m, 0.05);
        assert_eq!(
            region.bounds().1,
            Coord {
                x: 1000f64.sqrt(),
                y: 1000f64.sqrt()
            }
        );
    }

    #[test]
    fn swarm_is_deterministic_and_seed_dependent() {
        let (_, a) = uniform_disk_swarm(50, 7, 0.5, 0.05);
        let (_, b) = uniform_disk_swarm(50, 7, 0.5, 0.05);
        let (_, c) = uniform_disk_swarm(50, 8, 0.5, 0.05);
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn uniform_numbers_have_the_expected_mean() {
        let mut rng = SplitMix64::new(1);
        let n = 100_000;
        let mean = (0..n).map(|_| rng.next_f64()).sum::<f64>() / n as f64;
        // Standard error of the mean of U(0, 1) is sqrt(1/12 / n) ≈ 0.0009; allow 5 of them.
        assert!((mean - 0.5).abs() < 0.0046, "mean {mean}");
    }

    #[test]
    fn fit_recovers_exponent_and_coefficient_of_exact_power_law() {
        let pts: Vec<(f64, f64)> = [100.0, 300.0, 1000.0, 3000.0, 10000.0]
            .iter()
            .map(|&n: &f64| (n, 2.5e-6 * n.powf(1.3)))
            .collect();
        let fit = fit_power_law(&pts).expect("five valid points");
        assert!((fit.exponent - 1.3).abs() < 1e-12, "{fit:?}");
        assert!(
            (fit.log_coefficient - 2.5e-6f64.ln()).abs() < 1e-10,
            "{fit:?}"
        );
    }

    #[test]
    fn fit_is_least_squares_for_noisy_points() {
        // ln n = 0, 1, 2 and ln t = 0, 2, 2: means 1 and 4/3, Sxy = Sxx = 2, so the least-squares
        // line has slope 1 and intercept 4/3 - 1 = 1/3.
        let e = std::f64::consts::E;
        let fit = fit_power_law(&[(1.0, 1.0), (e, e * e), (e * e, e * e)]).expect("three points");
        assert!((fit.exponent - 1.0).abs() < 1e-12, "{fit:?}");
        assert!((fit.log_coefficient - 1.0 / 3.0).abs() < 1e-12, "{fit:?}");
    }

    #[test]
    fn fit_rejects_degenerate_input() {
        assert_eq!(fit_power_law(&[]), None);
        assert_eq!(fit_power_law(&[(10.0, 1.0)]), None);
        assert_eq!(fit_power_law(&[(10.0, 1.0), (10.0, 2.0)]), None);
        assert_eq!(
            fit_power_law(&[(10.0, 1.0), (0.0, 2.0), (20.0, f64::NAN)]),
            None
        );
    }

    #[test]
    fn per_agent_ratio_is_relative_to_the_reference_size() {
        let pts = [(100.0, 0.5), (1000.0, 4.0), (100_000.0, 600.0)];
        let r = per_agent_ratio(&pts, 1000.0).expect("reference present");
        // Per agent: 5 ms, 4 ms and 6 ms against 4 ms.
        assert_eq!(r.len(), 3);
        assert!((r[0].1 - 1.25).abs() < 1e-12, "{r:?}");
        assert!((r[1].1 - 1.0).abs() < 1e-12, "{r:?}");
        assert!((r[2].1 - 1.5).abs() < 1e-12, "{r:?}");
        assert_eq!(per_agent_ratio(&pts, 300.0), None);
        assert_eq!(per_agent_ratio(&[(1000.0, 0.0), (10.0, 1.0)], 1000.0), None);
        assert_eq!(per_agent_ratio(&[(1000.0, f64::NAN)], 1000.0), None);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn process_cpu_time_advances_while_this_thread_works() {
        let before = process_cpu_ns().expect("Linux has /proc/self/task/*/schedstat");
        let start = std::time::Instant::now();
        let mut x = 0u64;
        while start.elapsed() < std::time::Duration::from_millis(50) {
            x = std::hint::black_box(x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1));
        }
        let after = process_cpu_ns().expect("still there");
        assert!(after > before, "{before} -> {after}");
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[5.0, 1.0, 4.0, 2.0, 3.0]), Some(3.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[1.0, f64::NAN]), None);
    }
}
