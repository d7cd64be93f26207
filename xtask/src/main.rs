//! Project automation: `cargo xtask <command>`.
//!
//! - `reproduce [--check] [--no-figures]`: run every scenario of `scenarios/paper/` and the
//!   sensitivity variants, write `docs/reproduction.md`, `docs/reproduction.json` and the figures
//!   in `docs/figures/`; with `--check`, regenerate the tables in memory and fail if the committed
//!   ones are stale.

mod figures;
mod paper;
mod reproduce;

use std::path::PathBuf;

use anyhow::{Result, bail};

const USAGE: &str = "usage: cargo xtask reproduce [--check] [--no-figures]";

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
