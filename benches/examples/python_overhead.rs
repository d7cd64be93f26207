//! The Rust side of the Python package's overhead measurement (`crates/python/benches/overhead.py`
//! runs it interleaved with the same work through the package): loads a scenario file and either
//! steps `gvcover_runner::Simulation` (`step N`: N steps of the scenario's law, what
//! `Simulation.step()` calls) or evaluates it (`eval N`: N evaluations, what `Scenario.evaluate()`
//! calls), then prints the on-CPU seconds per operation (all threads; run with
//! `RAYON_NUM_THREADS=1` for the one-thread time).
//!
//! `cargo run --release -p gvcover-benches --example python_overhead -- FILE step 20`

use std::path::PathBuf;

use gvcover_benches::process_cpu_ns;
use gvcover_runner::{Scenario, Simulation, evaluate};

fn fail(message: &str) -> ! {
    eprintln!("python_overhead: {message}");
    std::process::exit(2);
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(mode), Some(n)) = (args.next(), args.next(), args.next()) else {
        fail("usage: python_overhead FILE step|eval N");
    };
    let n: u32 = n
        .parse()
        .unwrap_or_else(|_| fail("N must be a whole number"));
    let scenario = Scenario::load(&PathBuf::from(path)).unwrap_or_else(|e| fail(&e.to_string()));
    let cpu = || process_cpu_ns().unwrap_or_else(|| fail("no /proc/self/task/*/schedstat"));
    let seconds = match mode.as_str() {
        "step" => {
            let mut sim = Simulation::new(&scenario).unwrap_or_else(|e| fail(&e.to_string()));
            let start = cpu();
            for _ in 0..n {
                sim.step().unwrap_or_else(|e| fail(&e.to_string()));
            }
            cpu() - start
        }
        "eval" => {
            let start = cpu();
            for _ in 0..n {
                let e = evaluate(&scenario).unwrap_or_else(|e| fail(&e.to_string()));
                std::hint::black_box(e);
            }
            cpu() - start
        }
        other => fail(&format!("unknown mode {other:?}: step or eval")),
    };
    // Nanoseconds of on-CPU time, far below 2^53.
    #[allow(clippy::cast_precision_loss)]
    let per_op = seconds as f64 * 1e-9 / f64::from(n);
    let mut out = std::io::stdout().lock();
    use std::io::Write;
    if writeln!(out, "{per_op}").is_err() {
        std::process::exit(1);
    }
}
