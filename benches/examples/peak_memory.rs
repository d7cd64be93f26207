//! Peak resident memory of the GV partition of `N` agents (default 100,000) on the scale
//! workload ([`uniform_disk_swarm`]`(N, 42, 0.5, 0.05)`), and with a second argument `evaluate`
//! also of `evaluate_disk` (cells, guaranteed discs, `H` and coverage) of the same swarm:
//!
//! ```sh
//! cargo run --release -p gvcover-benches --example peak_memory -- 100000 evaluate
//! ```
//!
//! Prints to stderr, after each stage, the process's peak resident set size so far (`VmHWM` in
//! `/proc/self/status`, Linux; "not available" elsewhere) and the stage's wall time; after the
//! evaluation also the cell vertices it keeps (most of its memory). The scale
//! issue asks for a peak under 1 GiB at 100,000 agents. The peak is the whole process's, so the
//! first line (after generating the agents) is the baseline the computation adds to. The parallel
//! maps use rayon's global pool (`RAYON_NUM_THREADS`); more threads hold more cells in flight.

use std::time::Instant;

use gvcover_benches::{rayon_threads, uniform_disk_swarm};
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::{DiskPartitionKind, evaluate_disk, gv_cells};

/// The scale issue's memory target, bytes.
const TARGET_BYTES: u64 = 1 << 30;

/// The peak resident set size of this process so far, bytes: the `VmHWM` line of
/// `/proc/self/status` (Linux), `None` where there is no such file or line.
fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut fields = line.split_whitespace().skip(1);
    let value: u64 = fields.next()?.parse().ok()?;
    match fields.next() {
        Some("kB") => Some(value * 1024),
        _ => None,
    }
}

/// Prints the peak so far after `stage`, which took `seconds`.
fn report(stage: &str, seconds: f64) {
    match peak_resident_bytes() {
        Some(b) => eprintln!(
            "{stage:<28} {seconds:>8.3} s   peak resident {:>8.1} MiB ({:.1} % of 1 GiB)",
            b as f64 / (1u64 << 20) as f64,
            100.0 * b as f64 / TARGET_BYTES as f64
        ),
        None => eprintln!("{stage:<28} {seconds:>8.3} s   peak resident: not available"),
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = match args.next().map(|a| a.parse()) {
        None => 100_000,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("usage: peak_memory [N > 0] [evaluate]");
            std::process::exit(2);
        }
    };
    let evaluate = args.next().as_deref() == Some("evaluate");
    eprintln!("{n} agents, {} rayon thread(s)", rayon_threads());

    let start = Instant::now();
    let (region, agents) = uniform_disk_swarm(n, 42, 0.5, 0.05);
    let tol = Tolerance::for_extent(region.extent());
    report("agents generated", start.elapsed().as_secs_f64());

    let start = Instant::now();
    let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol)
        .expect("generated agents are finite with non-negative radii");
    let seconds = start.elapsed().as_secs_f64();
    let vertices: usize = cells.convex.iter().map(|c| c.points.len()).sum();
    report("GV partition", seconds);
    eprintln!("  {vertices} convex cell vertices");
    drop(cells);

    if evaluate {
        let start = Instant::now();
        let e = evaluate_disk(
            &region,
            &Density::Uniform,
            &agents,
            DiskPartitionKind::Gv,
            &tol,
        );
        let seconds = start.elapsed().as_secs_f64();
        report("evaluate_disk", seconds);
        match e {
            Ok(e) => {
                eprintln!("  H = {:.6}, coverage {:.6}", e.h, e.coverage);
                // What the evaluation keeps per agent: the tagged convex cells (reused by the
                // gradient) and the cells within Ω (the reports).
                let tagged: usize = e.gv_cells.iter().map(|c| c.points.len()).sum();
                let in_region: usize = e
                    .agents
                    .iter()
                    .flat_map(|a| &a.cell.0)
                    .map(|p| {
                        p.exterior().0.len()
                            + p.interiors().iter().map(|r| r.0.len()).sum::<usize>()
                    })
                    .sum();
                eprintln!(
                    "  kept: {tagged} tagged cell vertices, {in_region} vertices of the cells within Ω"
                );
            }
            Err(e) => eprintln!("  evaluate_disk failed: {e}"),
        }
    }
}
