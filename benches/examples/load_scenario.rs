//! The time to read and validate a scenario file (`Scenario::load`), `REPEAT` times (default 5):
//! the least and the mean wall time, for the `agents_csv` target (100,000 agents in at most
//! 0.3 s) and to compare it with the same agents as `[[agents]]` tables:
//!
//! ```sh
//! cargo run --release -p gvcover-benches --example scale_scenario -- 100000 target/e2e tables
//! target/release/examples/load_scenario target/e2e/scale-100000.toml
//! target/release/examples/load_scenario target/e2e/scale-100000-tables.toml
//! ```

use std::path::PathBuf;
use std::time::Instant;

use gvcover_runner::Scenario;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(file) = args.next().map(PathBuf::from) else {
        eprintln!("usage: load_scenario FILE [REPEAT]");
        std::process::exit(2);
    };
    let repeat: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5).max(1);
    let (mut total, mut least, mut agents) = (0.0f64, f64::INFINITY, 0);
    for _ in 0..repeat {
        let start = Instant::now();
        match Scenario::load(&file) {
            Ok(s) => agents = s.swarm().len(),
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        }
        let took = start.elapsed().as_secs_f64();
        total += took;
        least = least.min(took);
    }
    eprintln!(
        "{}: {agents} agents read and validated in {:.3} s (least of {repeat}; mean {:.3} s)",
        file.display(),
        least,
        total / repeat as f64
    );
}
