//! gvcover's side of the comparison with the C++ reference (docs/performance.md, "Against the C++
//! reference"): a disk evaluation of the scale workload ([`uniform_disk_swarm`]`(N, 42, 0.5,
//! 0.05)`, GV cells, uniform density) `REPEAT` times, printing the on-CPU time per evaluation
//! (mean and least, [`process_cpu_ns`]) and `H`. One evaluation is the work the reference harness
//! does: every agent's GV cell, its intersection with the guaranteed disk and the covered measures
//! (plus the coverage of the union of the disks, which the reference does not compute).
//!
//! `MODE` says what the evaluation keeps: `reports` (the default, `Retain::ReportsOnly`, what
//! `gvcover eval`'s table runs: each covered measure in closed form from the disk's box clipped
//! by the neighbours, no covered polygon built) or `cells` (`evaluate_disk`: the covered cells
//! built, clipped by the flattened disk, and kept for a gradient).
//!
//! ```sh
//! cargo build --release -p gvcover-benches --example side_by_side
//! RAYON_NUM_THREADS=1 target/release/examples/side_by_side 1000 5 [reports|cells]
//! ```

use gvcover_benches::{process_cpu_ns, uniform_disk_swarm};
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::{DiskPartitionKind, Retain, evaluate_disk_retaining};

/// The partition of the comparison: GV cells.
const GV: DiskPartitionKind = DiskPartitionKind::Gv;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let repeat: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1).max(1);
    let (mode, retain) = match args.next().as_deref() {
        None | Some("reports") => ("reports", Retain::ReportsOnly),
        Some("cells") => ("cells", Retain::ForGradient),
        Some(other) => {
            eprintln!("side_by_side: MODE is `reports` or `cells`, not `{other}`");
            std::process::exit(2);
        }
    };
    let (region, agents) = uniform_disk_swarm(n, 42, 0.5, 0.05);
    let tol = Tolerance::for_extent(region.extent());
    let (mut total, mut least, mut h) = (0u64, u64::MAX, f64::NAN);
    for _ in 0..repeat {
        let start = process_cpu_ns().unwrap_or(0);
        let e = evaluate_disk_retaining(&region, &Density::Uniform, &agents, GV, &tol, retain);
        let took = process_cpu_ns().unwrap_or(0).saturating_sub(start);
        match e {
            Ok(e) => h = e.h,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        }
        total += took;
        least = least.min(took);
    }
    eprintln!(
        "gvcover n={n} repeat={repeat} mode={mode} cpu_ms_mean={:.3} cpu_ms_min={:.3} H={h:.9}",
        total as f64 / repeat as f64 / 1e6,
        least as f64 / 1e6
    );
}
