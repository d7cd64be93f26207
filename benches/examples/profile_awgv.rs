//! One partition of `N` agents with heterogeneous sensing radii (the `awgv_partition` benchmark's
//! swarm: radii uniform in `[0.3, 0.7]` m, uncertainty 0.05 m, seed 42), with AWGV cells or, for
//! comparison on the very same swarm, GV cells; with `gradient` also the disk gradient of the
//! same kind. For instruction counts on a shared machine:
//!
//! `cargo build --release -p gvcover-benches --example profile_awgv`, then
//! `valgrind --tool=callgrind target/release/examples/profile_awgv 1000 awgv` and
//! `... 1000 gv` (add `gradient` as a third argument for the gradient).

use gvcover_benches::heterogeneous_disk_swarm;
use gvcover_control::disk_gradient;
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::{DiskPartitionKind, gv_cells};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let kind = match std::env::args().nth(2).as_deref() {
        Some("gv") => DiskPartitionKind::Gv,
        _ => DiskPartitionKind::Awgv,
    };
    let (region, agents) = heterogeneous_disk_swarm(n, 42, (0.3, 0.7), 0.05);
    let tol = Tolerance::for_extent(region.extent());
    let cells = gv_cells(&region, &agents, kind, &tol)
        .expect("generated agents are finite with non-negative radii");
    let vertices: usize = cells.convex.iter().map(|c| c.points.len()).sum();
    let empty = cells.convex.iter().filter(|c| c.is_empty()).count();
    eprintln!("{n} agents, {kind:?}: {vertices} cell vertices, {empty} empty cells");
    if std::env::args().nth(3).as_deref() == Some("gradient") {
        let g = disk_gradient(&region, &Density::Uniform, &agents, kind, &tol);
        eprintln!("gradient of agent 0: {:?}", g.map(|g| g.first().copied()));
    }
}
