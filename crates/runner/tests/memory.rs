//! Memory stays bounded over long runs: the time series and trajectories stream to disk, and a
//! run read back (for its replay and figures) holds its states as numbers, not a vector a row.
//!
//! A separate test binary (not a module of `tests/lib.rs`) because it installs a counting global
//! allocator (the `cap` crate; the workspace forbids `unsafe` code of its own), and the one test
//! it holds must not share the counter with tests running in parallel.

#![allow(missing_docs, clippy::unwrap_used)]

use std::alloc::System;
use std::sync::atomic::AtomicBool;

use cap::Cap;
use gvcover_runner::{RunData, RunOptions, Scenario, run};

#[allow(unreachable_pub)]
mod scratch;
use scratch::Scratch;

/// The system allocator, counting the bytes in use and their peak (the `cap` crate).
#[global_allocator]
static ALLOCATOR: Cap<System> = Cap::new(System, usize::MAX);

/// Runs `steps` steps and returns the peak of bytes in use so far in the process, and the run's
/// directory.
fn peak_after_run(steps: u32) -> (usize, Scratch) {
    let text = format!(
        "name = \"long\"\n[region]\nouter = [[0, 0], [4, 0], [4, 4], [0, 4]]\n[sensor]\nkind = \"disk\"\n\
         [control]\nlaw = \"centroid\"\ndt = 0.01\nduration = {}\n[control.gains]\nxy = 0.5\n\
         [[agents]]\nposition = [0.5, 0.5]\nradius = 0.4\n[[agents]]\nposition = [0.9, 0.6]\nradius = 0.3\n\
         [[agents]]\nposition = [0.6, 1.0]\nradius = 0.35\n",
        f64::from(steps) * 0.01
    );
    let scenario = Scenario::parse(&text, "long.toml".as_ref()).unwrap();
    let dir = Scratch::new(&format!("memory-{steps}"));
    let stop = AtomicBool::new(false);
    let summary = run(
        &scenario,
        &RunOptions {
            out_dir: dir.to_path_buf(),
            force: false,
        },
        &stop,
        &mut |_, _| (),
    )
    .unwrap();
    let peak = ALLOCATOR.max_allocated();
    assert_eq!(summary.steps, u64::from(steps));
    // The files hold every step: memory stayed flat because they streamed, not because nothing
    // was written.
    let rows = std::fs::read_to_string(dir.join("trajectory.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 3 * (steps as usize + 1));
    (peak, dir)
}

#[test]
fn memory_does_not_grow_with_the_steps_and_a_run_reads_back_as_numbers() {
    // The peak only grows, so the long run after the short one can raise it only by what the
    // long run needs beyond the short one.
    let (short, _) = peak_after_run(100);
    let (long, dir) = peak_after_run(3000);
    eprintln!("peak bytes in use: {short} after 100 steps, {long} after 3000 more");
    // Thirty times the steps; the trajectory alone would be about 3000 × 3 rows × 80 bytes =
    // 720 kB if it were kept. Allow a tenth of that for allocator and buffer noise.
    assert!(
        long <= short + 72_000,
        "peak grew from {short} to {long} bytes"
    );

    // Read back for the replay and the figures, the run holds its states in one array: 8 bytes
    // a number (two a disk), and a time per step, beside the time series' four numbers a step.
    // A vector per row was about three times that (24 bytes of vector and 16 of numbers a row,
    // 32 bytes a step).
    let before = ALLOCATOR.allocated();
    let read = RunData::read(&dir).unwrap();
    let held = ALLOCATOR.allocated() - before;
    let steps = read.trajectory.steps();
    assert_eq!(steps, 3001);
    let numbers = steps * (3 * 2 + 1 + 4);
    eprintln!("the run read back holds {held} bytes, {numbers} numbers");
    assert!(
        held <= 8 * numbers + 16_000,
        "{held} bytes for {numbers} numbers"
    );
}
