//! One GV partition of `N` agents (the benchmark workload), and with a second argument also one
//! of the heavier computations on the same swarm, for profilers:
//!
//! - `evaluate`: `evaluate_disk` (cells, guaranteed discs, `H`, coverage);
//! - `gradient`: `disk_gradient` (the cells again and every agent's gradient: `gv_gradient/N`);
//! - `step`: one `Stepper::step` with the gradient law (`gv_step/N`), after building the stepper
//!   (which itself evaluates the start and takes its gradient, so this runs two of each).
//!
//! `cargo build --release -p gvcover-benches --example profile_gv` and then, for example,
//! `valgrind --tool=callgrind target/release/examples/profile_gv 1000 gradient`, whose
//! instruction count is steadier than wall time on a shared machine.

use gvcover_benches::uniform_disk_swarm;
use gvcover_control::{Gains, Stepper, StepperConfig, Swarm, disk_gradient, law_by_name};
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::{DiskPartitionKind, evaluate_disk, gv_cells};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let (region, agents) = uniform_disk_swarm(n, 42, 0.5, 0.05);
    let tol = Tolerance::for_extent(region.extent());
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol)
        .expect("generated agents are finite with non-negative radii");
    let vertices: usize = cells.convex.iter().map(|c| c.points.len()).sum();
    eprintln!("{n} agents: {vertices} cell vertices");
    drop(cells);
    let kind = DiskPartitionKind::Gv;
    match std::env::args().nth(2).as_deref() {
        None => {}
        Some("evaluate") => {
            let e = evaluate_disk(&region, &Density::Uniform, &agents, kind, &tol);
            eprintln!("coverage {:?}", e.map(|e| e.coverage));
        }
        Some("gradient") => {
            let g = disk_gradient(&region, &Density::Uniform, &agents, kind, &tol);
            eprintln!("gradient of agent 0: {:?}", g.map(|g| g.first().copied()));
        }
        Some("step") => {
            let Some(law) = law_by_name("gradient") else {
                eprintln!("no gradient law");
                std::process::exit(1);
            };
            let config = StepperConfig {
                dt_s: 0.2,
                gains: Gains {
                    xy: 0.25,
                    ..Gains::default()
                },
                monotone: false,
                max_halvings: 10,
            };
            let swarm = Swarm::Disk {
                partition: kind,
                agents,
            };
            let report = Stepper::new(region, Density::Uniform, swarm, law, config, tol)
                .and_then(|mut s| s.step());
            eprintln!("step: {report:?}");
        }
        Some(other) => {
            eprintln!("unknown mode {other:?}: expected evaluate, gradient or step");
            std::process::exit(2);
        }
    }
}
