//! The `gvcover` command: evaluate a scenario file (`gvcover eval`) or simulate it (`gvcover run`).
//!
//! Exit codes: 0 on success, 2 for invalid input (a message naming the file, the field, its line
//! and column and what is allowed; an output directory that already holds results), 1 for anything
//! else (a bug, or an I/O failure on output), 130 for a run stopped by Ctrl-C (its outputs are
//! complete up to the last step and marked interrupted).

use std::io::{BufWriter, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};
use gvcover_runner::{
    Geometry, Report, ReportError, RunError, RunOptions, Scenario, evaluate, gradients_with, run,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Cooperative visual area coverage by UAV swarms under position uncertainty (Liu et al., 2022).
#[derive(Debug, Parser)]
#[command(name = "gvcover", version, about, propagate_version = true)]
struct Cli {
    /// Worker threads for the per-agent work (default: one per core). Results do not depend on it.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate a scenario where its agents stand: guaranteed footprints, the partition, `H` and
    /// the coverage figures.
    Eval {
        /// The scenario file (TOML, format version 1).
        scenario: PathBuf,
        /// Print one JSON object instead of the table (with each agent's gradient).
        #[arg(long)]
        json: bool,
        /// With --json: the rings in each agent's entry (none: numbers only; footprints: the
        /// footprint and guaranteed footprint; all: those and the cell).
        #[arg(long, value_enum, value_name = "WHAT", requires = "json", default_value_t = Geometry::All)]
        geometry: Geometry,
    },
    /// Simulate a scenario with its `[control]` settings and write the results to a directory:
    /// summary.json, final.toml, final.json, timeseries.csv, trajectory.csv.
    Run {
        /// The scenario file (TOML, format version 1), with a `[control]` table.
        scenario: PathBuf,
        /// The output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Replace results already in the output directory.
        #[arg(long)]
        force: bool,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
        /// Run even when the estimated time exceeds the limit (gvcover_runner::work).
        #[arg(long)]
        yes: bool,
    },
}

/// How a command failed: the message to print and the exit code.
struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    fn input(message: impl ToString) -> Self {
        Self {
            code: 2,
            message: message.to_string(),
        }
    }

    fn internal(message: impl ToString) -> Self {
        Self {
            code: 1,
            message: message.to_string(),
        }
    }
}

/// The error and every cause below it, `a: b: c`.
fn chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

fn eval(path: &std::path::Path, json: bool, geometry: Geometry) -> Result<(), Failure> {
    let scenario = Scenario::load(path).map_err(Failure::input)?;
    let failed =
        |e: &dyn std::error::Error| Failure::internal(format!("{}: {}", path.display(), chain(e)));
    let evaluation = evaluate(&scenario).map_err(|e| failed(&e))?;
    let report = Report::new(&scenario, &evaluation).map_err(|e| failed(&e))?;
    let mut out = BufWriter::new(std::io::stdout().lock());
    let written = if json {
        // The gradient reuses the evaluation's cells; the table prints none, so it computes none.
        let gradient = gradients_with(&scenario, &evaluation).map_err(|e| failed(&e))?;
        let report = report
            .with_gradients(gradient)
            .map_err(|e| failed(&e))?
            .with_geometry(geometry);
        match report.write_json(&mut out) {
            Ok(()) => writeln!(out),
            Err(ReportError::Write(e)) => Err(e),
            Err(e) => return Err(failed(&e)),
        }
    } else {
        write!(out, "{}", report.table())
    };
    match written.and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        // A closed pipe (`gvcover eval … | head`) is not a failure of ours.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::internal(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

fn simulate(
    path: &std::path::Path,
    options: &RunOptions,
    quiet: bool,
    yes: bool,
) -> Result<(), Failure> {
    let scenario = Scenario::load(path).map_err(Failure::input)?;
    let estimate = gvcover_runner::work::estimate(&scenario);
    if estimate.needs_confirmation() && !yes {
        return Err(Failure::input(format!(
            "{}: {estimate}; pass --yes to run it anyway",
            path.display()
        )));
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        // First Ctrl-C: finish the current step and write everything; a second one: leave now.
        let stop = Arc::clone(&stop);
        let handler = ctrlc::set_handler(move || {
            if stop.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
        if let Err(e) = handler {
            return Err(Failure::internal(format!(
                "cannot install the Ctrl-C handler: {e}"
            )));
        }
    }
    let steps = scenario.control().map_or(0, |c| c.steps());
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(steps), target);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} steps, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_prefix(scenario.name().to_owned());
    let result = run(&scenario, options, &stop, &mut |done, _| {
        bar.set_position(done)
    });
    bar.finish_and_clear();
    let summary = result.map_err(|e| match e {
        RunError::NoControl | RunError::OutputExists { .. } => {
            Failure::input(format!("{}: {}", path.display(), chain(&e)))
        }
        other => Failure::internal(format!("{}: {}", path.display(), chain(&other))),
    })?;
    if !quiet {
        let mut err = std::io::stderr().lock();
        let _ = writeln!(
            err,
            "{}: {} of {} steps, t = {} s: H = {:.6}, coverage {:.2} %, quality ratio {:.2} %; H fell in {} steps (at most {:.3e}); {:.2} s; results in {}",
            summary.scenario,
            summary.steps,
            summary.steps_planned,
            summary.t_s,
            summary.h,
            100.0 * summary.coverage,
            100.0 * summary.quality_ratio,
            summary.steps_h_fell,
            summary.largest_h_fall,
            summary.wall_time_s,
            options.out_dir.display()
        );
    }
    if summary.interrupted {
        return Err(Failure {
            code: 130,
            message: "interrupted: the results are complete up to the last step".into(),
        });
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with code 0; usage errors are invalid input.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    if let Some(n) = cli.threads {
        if n == 0 {
            let _ = writeln!(std::io::stderr(), "error: --threads must be at least 1");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            let _ = writeln!(std::io::stderr(), "error: cannot start {n} threads: {e}");
            return ExitCode::from(1);
        }
    }
    let result = match &cli.command {
        Command::Eval {
            scenario,
            json,
            geometry,
        } => eval(scenario, *json, *geometry),
        Command::Run {
            scenario,
            out,
            force,
            quiet,
            yes,
        } => simulate(
            scenario,
            &RunOptions {
                out_dir: out.clone(),
                force: *force,
            },
            *quiet,
            *yes,
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            let mut err = std::io::stderr().lock();
            let _ = writeln!(err, "error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
