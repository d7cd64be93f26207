//! One GV partition of `N` agents (the benchmark workload), and with a second argument
//! `evaluate` also `evaluate_disk`, for profilers:
//! `cargo build --release -p gvcover-benches --example profile_gv` and then, for example,
//! `valgrind --tool=callgrind target/release/examples/profile_gv 1000`, whose instruction count is
//! steadier than wall time on a shared machine.

use gvcover_benches::uniform_disk_swarm;
use gvcover_geometry::Tolerance;
use gvcover_partition::{DiskPartitionKind, gv_cells};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let (region, agents) = uniform_disk_swarm(n, 42, 0.5, 0.05);
    let tol = Tolerance::for_extent(region.extent());
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol);
    let vertices: usize = cells.convex.iter().map(|c| c.points.len()).sum();
    eprintln!("{n} agents: {vertices} cell vertices");
    if std::env::args().nth(2).as_deref() == Some("evaluate") {
        let e = gvcover_partition::evaluate_disk(
            &region,
            &gvcover_geometry::Density::Uniform,
            &agents,
            DiskPartitionKind::Gv,
            &tol,
        );
        eprintln!("coverage {:?}", e.map(|e| e.coverage));
    }
}
