//! `gvcover sweep FILE --out DIR [--jobs J] [--shard K/N] [--keep-runs]` and
//! `gvcover sweep merge DIR... --out DIR`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use clap::{Args, Subcommand};
use gvcover_runner::sweep::{ExecuteOptions, Outcome, Row, Shard, Sweep, SweepError, execute};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::Failure;

/// Run a sweep file: every run of the product of its axes (and seeds), in parallel, into
/// DIR/results.jsonl and DIR/results.csv; started again, it resumes.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// The sweep file (TOML, version 1; docs/studies.md).
    #[arg(required = true)]
    file: Option<PathBuf>,
    /// The output directory (created if missing; resumed if it holds this sweep).
    #[arg(long, value_name = "DIR", required = true)]
    out: Option<PathBuf>,
    /// Runs at a time, each single-threaded (default: one per core).
    #[arg(long, value_name = "J")]
    jobs: Option<usize>,
    /// Run only the K-th of N deterministic shares of the runs (0 <= K < N).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Keep each run's output directory under DIR/runs/RUN_ID/.
    #[arg(long)]
    keep_runs: bool,
    /// No progress.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Merge the output directories of shards of one sweep into the table an unsharded sweep
    /// gives.
    Merge {
        /// The shards' output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
}

fn sweep_failure(e: &SweepError) -> Failure {
    let text = crate::chain(e);
    if e.is_input() {
        Failure::input(text)
    } else {
        Failure::internal(text)
    }
}

/// Exit code 1 naming the failed runs (and the missing ones of a merge), or success.
fn verdict(outcome: &Outcome, quiet: bool) -> Result<(), Failure> {
    let failed: Vec<&Row> = outcome.failed();
    if !quiet {
        let _ = writeln!(
            std::io::stderr(),
            "{} runs recorded ({} resumed from an earlier start), {} failed",
            outcome.rows.len(),
            outcome.resumed,
            failed.len()
        );
    }
    let mut lines = Vec::new();
    for r in &failed {
        lines.push(format!(
            "run {} failed: {}",
            r.run_id,
            r.error.as_deref().unwrap_or_default()
        ));
    }
    if !outcome.missing.is_empty() {
        lines.push(format!(
            "{} runs of the sweep are in no shard's results (first: {}): run the missing shards and merge again",
            outcome.missing.len(),
            outcome.missing[0]
        ));
    }
    if lines.is_empty() {
        Ok(())
    } else {
        Err(Failure::internal(format!(
            "{} of {} runs failed or are missing:\n{}",
            failed.len() + outcome.missing.len(),
            outcome.rows.len() + outcome.missing.len(),
            lines.join("\n")
        )))
    }
}

fn format_eta(s: f64) -> String {
    // Whole seconds of a finite, non-negative estimate.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let s = if s.is_finite() {
        s.max(0.0).round() as u64
    } else {
        0
    };
    format!("{}h{:02}m{:02}s", s / 3600, (s / 60) % 60, s % 60)
}

pub(crate) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    if let Some(SweepCommand::Merge { dirs, out }) = &args.merge {
        let outcome = gvcover_runner::sweep::merge(dirs, out).map_err(|e| sweep_failure(&e))?;
        return verdict(&outcome, args.quiet);
    }
    let (Some(file), Some(out)) = (&args.file, &args.out) else {
        return Err(Failure::input("usage: gvcover sweep FILE --out DIR"));
    };
    let shard = match &args.shard {
        Some(s) => s.parse::<Shard>().map_err(|e| sweep_failure(&e))?,
        None => Shard::ALL,
    };
    let jobs = match args.jobs {
        Some(0) => return Err(Failure::input("--jobs must be at least 1")),
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
    };
    let sweep = Sweep::load(file).map_err(|e| sweep_failure(&e))?;
    let total = sweep.runs.iter().filter(|r| shard.holds(r.index)).count();
    let terminal = !args.quiet && std::io::stderr().is_terminal();
    let bar = ProgressBar::with_draw_target(
        Some(total as u64),
        if terminal {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} (eta {msg})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(sweep.file.name.clone());
    let quiet = args.quiet;
    let outcome = execute(
        &sweep,
        &ExecuteOptions {
            out_dir: out.clone(),
            jobs,
            shard,
            keep_runs: args.keep_runs,
        },
        &mut |p| {
            if terminal {
                bar.set_position(p.done as u64);
                bar.set_message(format_eta(p.eta_s));
            } else if !quiet {
                let what = match (&p.row.error, p.row.coverage) {
                    (Some(e), _) => format!("failed: {e}"),
                    (None, Some(c)) => format!("coverage {:.2} %", 100.0 * c),
                    (None, None) => String::new(),
                };
                let _ = writeln!(
                    std::io::stderr(),
                    "{}: {}/{} runs, {} failed, eta {}: {} {what}",
                    sweep.file.name,
                    p.done,
                    p.total,
                    p.failed,
                    format_eta(p.eta_s),
                    p.row.run_id
                );
            }
        },
    );
    bar.finish_and_clear();
    let outcome = outcome.map_err(|e| sweep_failure(&e))?;
    verdict(&outcome, args.quiet)
}
