//! `evaluate` of a scenario file `REPEAT` times (default: `scenarios/planning-square.toml`, 100),
//! for profilers: `valgrind --tool=callgrind target/release/examples/profile_eval FILE 100`
//! counts instructions, which is steadier than wall time on a shared machine.

use std::path::PathBuf;

use gvcover_runner::{Scenario, evaluate};

fn main() {
    let mut args = std::env::args().skip(1);
    let file = args.next().map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/planning-square.toml"),
        PathBuf::from,
    );
    let repeat: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100);
    let scenario = match Scenario::load(&file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut h = 0.0;
    for _ in 0..repeat {
        h = evaluate(&scenario).map(|e| e.h).unwrap_or(f64::NAN);
    }
    eprintln!("{}: H = {h} ({repeat} evaluations)", scenario.name());
}
