//! Project automation: `cargo xtask <command>`.
//!
//! - `reproduce [--check] [--no-figures]`: run every scenario of `scenarios/paper/` and the
//!   sensitivity variants, write `docs/reproduction.md`, `docs/reproduction.json` and the figures
//!   in `docs/figures/`; with `--check`, regenerate the tables in memory and fail if the committed
//!   ones are stale.
//! - `perf-plot [--criterion DIR] [--out FILE] [--table] [--no-plot]`: draw the criterion medians
//!   of the scale benchmarks against `N` on log-log axes, with the C++ reference figures, in
//!   `docs/figures/performance-loglog.png`; `--table` also prints a markdown table of the medians.
//! - `failure-figure`: run the PTZ manuscript's failure case (`scenarios/failure-square.toml`)
//!   and draw `docs/figures/failure-square-partition.png` and `failure-square-series.png`.
//! - `noise-figures`: draw `docs/figures/noise-coverage.png` (true against guaranteed coverage
//!   over `scenarios/noise-square.toml`) and the communication-range study
//!   (`communication-range.csv`, `communication-range.png`).
//! - `collide-figure`: draw `docs/figures/crowded-fail-noise-clearance.png`, the smallest gaps
//!   between uncertainty disks over `scenarios/crowded-fail-noise.toml`.

mod collide;
mod failure;
mod figures;
mod noise;
mod paper;
mod perf;
mod reproduce;
mod studies;

use std::path::PathBuf;

use anyhow::{Result, bail};

const USAGE: &str = "usage: cargo xtask reproduce [--check] [--no-figures]
       cargo xtask perf-plot [--criterion DIR] [--out FILE] [--table] [--no-plot]
       cargo xtask failure-figure
       cargo xtask noise-figures
       cargo xtask collide-figure";

/// The workspace root: the parent of this crate's directory.
fn root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map_or(here.clone(), PathBuf::from)
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("reproduce") => {
            let mut options = reproduce::Options {
                check: false,
                no_figures: false,
            };
            for a in &args[1..] {
                match a.as_str() {
                    "--check" => options.check = true,
                    "--no-figures" => options.no_figures = true,
                    other => bail!("unknown option {other:?}\n{USAGE}"),
                }
            }
            reproduce::reproduce(&root(), &options)
        }
        Some("perf-plot") => {
            let mut options = perf::Options::defaults(&root());
            let mut rest = args[1..].iter();
            while let Some(a) = rest.next() {
                let mut value = |name: &str| {
                    rest.next()
                        .map(PathBuf::from)
                        .ok_or_else(|| anyhow::anyhow!("{name} needs a path\n{USAGE}"))
                };
                match a.as_str() {
                    "--criterion" => options.criterion = value("--criterion")?,
                    "--out" => options.out = value("--out")?,
                    "--table" => options.table = true,
                    "--no-plot" => options.no_plot = true,
                    other => bail!("unknown option {other:?}\n{USAGE}"),
                }
            }
            perf::perf_plot(&options)
        }
        Some("failure-figure") => failure::failure_figure(&root()),
        Some("noise-figures") => noise::noise_figures(&root()),
        Some("collide-figure") => collide::collide_figure(&root()),
        Some("-h" | "--help") => {
            eprintln!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("{USAGE}");
            std::process::exit(2);
        }
    }
}
