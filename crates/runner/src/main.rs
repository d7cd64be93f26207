//! The `gvcover` command: evaluate a scenario file (`gvcover eval`), simulate it (`gvcover run`),
//! or check its guarantee against sampled true positions (`gvcover verify`).
//!
//! Exit codes: 0 on success, 2 for invalid input (a message naming the file, the field, its line
//! and column and what is allowed; an output directory that already holds results), 1 for anything
//! else (a bug, or an I/O failure on output), 130 for a run stopped by Ctrl-C (its outputs are
//! complete up to the last step and marked interrupted); `gvcover verify` exits with 1 when a
//! sample violates the guarantee.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand, ValueEnum};
use gvcover_runner::{
    Distribution, Report, RunError, RunOptions, Scenario, VerifyOptions, evaluate, gradients, run,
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
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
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
    /// Check the guarantee by Monte Carlo: draw every agent's true position in its uncertainty
    /// set, and check that each guaranteed footprint lies inside the true footprint and that the
    /// true coverage is at least the guaranteed one. Exit 1 when a sample violates it.
    Verify {
        /// The scenario file (TOML, format version 1).
        scenario: PathBuf,
        /// Number of samples.
        #[arg(long, value_name = "N", default_value_t = gvcover_runner::verify::DEFAULT_SAMPLES)]
        samples: u64,
        /// Seed of the draws: the same seed gives the same result.
        #[arg(long, value_name = "S", default_value_t = 1)]
        seed: u64,
        /// How true positions are drawn in the uncertainty sets.
        #[arg(long, value_enum, default_value_t = DistributionArg::Uniform)]
        distribution: DistributionArg,
        /// Print one JSON object instead of the summary.
        #[arg(long)]
        json: bool,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
    },
}

/// `--distribution`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum DistributionArg {
    /// Uniform in the disk and in the altitude interval.
    Uniform,
    /// A normal distribution (standard deviation r/2 on each axis) truncated to the set.
    Gaussian,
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

fn eval(path: &std::path::Path, json: bool) -> Result<(), Failure> {
    let scenario = Scenario::load(path).map_err(Failure::input)?;
    let evaluation = evaluate(&scenario)
        .map_err(|e| Failure::internal(format!("{}: {}", path.display(), chain(&e))))?;
    let gradient = gradients(&scenario)
        .map_err(|e| Failure::internal(format!("{}: {}", path.display(), chain(&e))))?;
    let report = Report::new(&scenario, &evaluation)
        .and_then(|r| r.with_gradients(gradient))
        .map_err(|e| Failure::internal(format!("{}: {}", path.display(), chain(&e))))?;
    let text = if json {
        let mut s = report.to_json().map_err(|e| Failure::internal(chain(&e)))?;
        s.push('\n');
        s
    } else {
        report.table().to_string()
    };
    print(&text)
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
    let bar = progress_bar(steps, "steps", scenario.name(), quiet);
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

/// A progress bar on stderr counting `len` `unit`s, hidden with `--quiet` or when stderr is not a
/// terminal.
fn progress_bar(len: u64, unit: &str, name: &str, quiet: bool) -> ProgressBar {
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(len), target);
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{prefix}} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} (eta {{eta}})"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_prefix(name.to_owned());
    bar
}

/// Writes `text` to standard output; a closed pipe (`gvcover eval … | head`) is not a failure of
/// ours.
fn print(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::internal(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

fn check(
    path: &std::path::Path,
    options: &VerifyOptions,
    json: bool,
    quiet: bool,
) -> Result<(), Failure> {
    if options.samples == 0 {
        return Err(Failure::input("--samples must be at least 1"));
    }
    let scenario = Scenario::load(path).map_err(Failure::input)?;
    let bar = progress_bar(options.samples, "samples", scenario.name(), quiet);
    let result = gvcover_runner::verify(&scenario, options, &|done| bar.set_position(done));
    bar.finish_and_clear();
    let verification =
        result.map_err(|e| Failure::internal(format!("{}: {}", path.display(), chain(&e))))?;
    let text = if json {
        let mut s = verification
            .to_json()
            .map_err(|e| Failure::internal(chain(&e)))?;
        s.push('\n');
        s
    } else {
        verification.to_string()
    };
    print(&text)?;
    if verification.violations > 0 {
        return Err(Failure::internal(format!(
            "{}: {} of {} samples violate the guarantee (the worst is sample {}): a bug in the model or the geometry",
            path.display(),
            verification.violations,
            verification.samples,
            verification.worst.sample
        )));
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
        Command::Eval { scenario, json } => eval(scenario, *json),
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
        Command::Verify {
            scenario,
            samples,
            seed,
            distribution,
            json,
            quiet,
        } => check(
            scenario,
            &VerifyOptions {
                samples: *samples,
                seed: *seed,
                distribution: match distribution {
                    DistributionArg::Uniform => Distribution::Uniform,
                    DistributionArg::Gaussian => Distribution::Gaussian,
                },
            },
            *json,
            *quiet,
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
