//! The steps of `gvcover run` without its outputs: builds the stepper exactly as `gvcover run`
//! does from a scenario's `[control]` table and runs its steps, printing the wall and on-CPU time
//! of the steps alone. Beside `gvcover run`'s own wall time (which includes reading the file,
//! the outputs and the final evaluation's report) it gives what the outputs add (issue 15: at
//! most 15 % for 10,000 disk agents and 100 steps):
//!
//! ```sh
//! RAYON_NUM_THREADS=1 target/release/examples/run_steps target/e2e/scale-10000.toml
//! ```

use std::path::PathBuf;
use std::time::Instant;

use gvcover_benches::process_cpu_ns;
use gvcover_control::{Stepper, StepperConfig, law_by_name};
use gvcover_geometry::Tolerance;
use gvcover_runner::Scenario;

fn main() {
    let Some(file) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: run_steps FILE");
        std::process::exit(2);
    };
    let scenario = match Scenario::load(&file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let Some(spec) = scenario.control() else {
        eprintln!("{}: no [control] table", file.display());
        std::process::exit(2);
    };
    let Some(law) = law_by_name(spec.law().name()) else {
        eprintln!("unknown law");
        std::process::exit(2);
    };
    let config = StepperConfig {
        dt_s: spec.dt_s(),
        gains: spec.gains(),
        monotone: spec.monotone(),
        max_halvings: gvcover_runner::simulate::MAX_HALVINGS,
    };
    let region = scenario.region().clone();
    let tol = Tolerance::for_extent(region.extent());
    let (wall, cpu) = (Instant::now(), process_cpu_ns().unwrap_or(0));
    let stepper = Stepper::new(
        region,
        scenario.density().clone(),
        scenario.swarm().clone(),
        law,
        config,
        tol,
    );
    let mut stepper = match stepper {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let start = (wall.elapsed().as_secs_f64(), process_cpu_ns().unwrap_or(0));
    for _ in 0..spec.steps() {
        if let Err(e) = stepper.step() {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
    let steps_wall = wall.elapsed().as_secs_f64() - start.0;
    let steps_cpu = process_cpu_ns().unwrap_or(0).saturating_sub(start.1) as f64 / 1e9;
    eprintln!(
        "{}: stepper built in {:.3} s ({:.3} s on-CPU); {} steps in {steps_wall:.3} s wall, {steps_cpu:.3} s on-CPU; H = {}",
        scenario.name(),
        start.0,
        start.1.saturating_sub(cpu) as f64 / 1e9,
        spec.steps(),
        stepper.evaluation().h
    );
}
