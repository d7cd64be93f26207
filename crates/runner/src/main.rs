//! The `gvcover` command: evaluate a scenario file (`gvcover eval`), simulate it (`gvcover run`,
//! which also writes `replay.html` and `figures/`), redraw a run (`gvcover replay`, `gvcover
//! plot`), explore it live in a browser (`gvcover serve`), run studies (`gvcover sweep`),
//! export a plan for ground stations (`gvcover export`), or check a scenario's guarantee against
//! sampled true positions (`gvcover verify`).
//!
//! Exit codes: 0 on success, 2 for invalid input (a message naming the file, the field, its line
//! and column and what is allowed; an output directory that already holds results), 1 for anything
//! else (a bug, or an I/O failure on output), 130 for a run stopped by Ctrl-C (its outputs are
//! complete up to the last step and marked interrupted); `gvcover verify` exits with 1 when a
//! sample violates the guarantee.

use std::io::{BufWriter, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand, ValueEnum};
use gvcover_partition::Retain;
use gvcover_runner::problem::error_chain as chain;
use gvcover_runner::{
    Distribution, Explorer, Geometry, Progress, Report, ReportError, RunError, RunOptions,
    Scenario, VerifyOptions, evaluate_retaining, evaluate_with_gradients, run_with_progress, serve,
    write_views,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

mod sweep_cmd;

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
        /// No progress (the bar on a terminal, a line every few seconds elsewhere) and no summary.
        #[arg(long, short)]
        quiet: bool,
        /// Run even when the estimated time exceeds the limit (gvcover_runner::work).
        #[arg(long)]
        yes: bool,
        /// Do not write DIR/replay.html.
        #[arg(long)]
        no_replay: bool,
        /// Do not draw DIR/figures/.
        #[arg(long)]
        no_figures: bool,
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
    /// Make the replay page of a run directory: one self-contained HTML file (no network).
    Replay {
        /// A directory written by `gvcover run`.
        dir: PathBuf,
        /// The page to write (default: DIR/replay.html).
        #[arg(long, short, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Draw the figures of a run directory into DIR/figures/.
    Plot {
        /// A directory written by `gvcover run`.
        dir: PathBuf,
    },
    /// Serve a live explorer of a scenario on 127.0.0.1 (Ctrl-C stops it).
    Serve {
        /// The scenario file (TOML, format version 1).
        scenario: PathBuf,
        /// The port (default: a free one); the address is printed.
        #[arg(long, value_name = "P")]
        port: Option<u16>,
    },
    /// Run a sweep file (many runs of one base scenario over parameters and seeds), or merge the
    /// outputs of its shards (`gvcover sweep merge DIR... --out DIR`).
    Sweep(sweep_cmd::SweepArgs),
    /// Export a run's planned swarm (its final.toml) or a scenario's agents as missions and maps
    /// in WGS84: coverage.geojson, uav-N.plan (QGroundControl), uav-N.waypoints
    /// (QGC WPL 110) or coverage.kml (docs/missions.md).
    Export {
        /// A run directory (from `gvcover run --out DIR`) or a scenario file.
        input: PathBuf,
        /// What to write.
        #[arg(long, value_enum)]
        format: ExportFormatArg,
        /// The output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Hold time at the planned station, seconds.
        #[arg(long, value_name = "S", default_value_t = 60.0)]
        hold_s: f64,
        /// Fly the planned path of the run, every K-th step (default 25), instead of going to the
        /// end pose only.
        #[arg(long, value_name = "K", num_args = 0..=1, default_missing_value = "25")]
        trajectory: Option<u64>,
        /// Margin added to the sum of two UAVs' horizontal uncertainties that their stations and
        /// legs must keep, metres.
        #[arg(long, value_name = "M", default_value_t = 1.0)]
        min_separation_m: f64,
    },
}

/// `gvcover export --format`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ExportFormatArg {
    /// coverage.geojson (RFC 7946).
    Geojson,
    /// uav-N.plan (N the agent index) (QGroundControl plan, version 1).
    QgcPlan,
    /// uav-N.waypoints (QGC WPL 110).
    Waypoints,
    /// coverage.kml (Google Earth).
    Kml,
}

fn export_command(
    input: &std::path::Path,
    options: &gvcover_runner::ExportOptions,
) -> Result<(), Failure> {
    match gvcover_runner::export(input, options) {
        Ok(files) => {
            let mut err = std::io::stderr().lock();
            for f in files {
                let _ = writeln!(err, "wrote {}", f.display());
            }
            Ok(())
        }
        Err(e) if e.is_input() => Err(Failure::input(chain(&e))),
        Err(e) => Err(Failure::internal(chain(&e))),
    }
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

fn eval(path: &std::path::Path, json: bool, geometry: Geometry) -> Result<(), Failure> {
    let scenario = Scenario::load(path).map_err(Failure::input)?;
    let failed =
        |e: &dyn std::error::Error| Failure::internal(format!("{}: {}", path.display(), chain(e)));
    // The table prints no gradient and computes none; `--json` takes it in the evaluation's
    // pass. Neither keeps the cells (Retain::ReportsOnly).
    let (evaluation, gradient) = if json {
        let (e, g) = evaluate_with_gradients(&scenario).map_err(|e| failed(&e))?;
        (e, Some(g))
    } else {
        let e = evaluate_retaining(&scenario, Retain::ReportsOnly).map_err(|e| failed(&e))?;
        (e, None)
    };
    let report = Report::new(&scenario, &evaluation).map_err(|e| failed(&e))?;
    let mut out = BufWriter::new(std::io::stdout().lock());
    let written = if let Some(gradient) = gradient {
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
    let terminal = std::io::stderr().is_terminal();
    let target = if quiet || !terminal {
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
    // Off a terminal (a log, a pipe), a line every few seconds instead of the bar.
    let mut lines = (!quiet && !terminal).then(|| ProgressLines::new(scenario.name()));
    let result = run_with_progress(&scenario, options, &stop, &mut |p| {
        bar.set_position(p.step);
        if let Some(lines) = &mut lines {
            lines.report(p);
        }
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
    // A flown run whose vehicles left the uncertainty sets the plan assumed: its guarantees do not
    // hold, so say so on stderr as well as in summary.json (even with --quiet).
    if let Some(flight) = summary.vehicle.as_ref().filter(|f| !f.within_uncertainty) {
        let _ = writeln!(
            std::io::stderr().lock(),
            "warning: {}: a vehicle left its uncertainty set after the {} s transient (largest deviation {:.3} m horizontally, {:.3} m vertically): the guaranteed footprints assumed r^q and r^z do not hold; see summary.json (vehicle.within_uncertainty = false)",
            summary.scenario,
            flight.transient_s,
            flight.max_horizontal_deviation_m,
            flight.max_vertical_deviation_m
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

/// Seconds between two progress lines off a terminal.
const PROGRESS_LINE_S: f64 = 5.0;

/// Progress off a terminal: one line on stderr every [`PROGRESS_LINE_S`] seconds, with the step,
/// the simulated time, `H`, the coverage and the estimated time left.
struct ProgressLines {
    name: String,
    started: std::time::Instant,
    last: std::time::Instant,
}

impl ProgressLines {
    fn new(name: &str) -> Self {
        let now = std::time::Instant::now();
        Self {
            name: name.to_owned(),
            started: now,
            last: now,
        }
    }

    fn report(&mut self, p: &Progress) {
        if self.last.elapsed().as_secs_f64() < PROGRESS_LINE_S || p.step >= p.total {
            return;
        }
        self.last = std::time::Instant::now();
        let elapsed = self.started.elapsed().as_secs_f64();
        let eta = elapsed / p.step.max(1) as f64 * (p.total - p.step) as f64;
        let _ = writeln!(
            std::io::stderr(),
            "{}: step {}/{}, t = {:.2} s, H = {:.6}, coverage {:.2} %, ETA {:.0} s",
            self.name,
            p.step,
            p.total,
            p.t_s,
            p.h,
            100.0 * p.coverage,
            eta
        );
    }
}

/// `replay.html` and `figures/` of the run in `dir` (after `gvcover run`, or by `gvcover replay`
/// and `gvcover plot`).
fn views(
    dir: &std::path::Path,
    replay: bool,
    figures: bool,
    output: Option<&std::path::Path>,
    quiet: bool,
) -> Result<(), Failure> {
    if !replay && !figures {
        return Ok(());
    }
    let page = output.map_or_else(|| dir.join("replay.html"), std::path::Path::to_path_buf);
    let fig_dir = dir.join("figures");
    let views = write_views(
        dir,
        replay.then_some(page.as_path()),
        figures.then_some(fig_dir.as_path()),
    )
    .map_err(|e| {
        let f = if e.is_input() {
            Failure::input
        } else {
            Failure::internal
        };
        f(chain(&e))
    })?;
    if !quiet {
        let mut err = std::io::stderr().lock();
        if let Some(info) = &views.replay {
            let _ = writeln!(
                err,
                "replay: {} ({} frames of {} steps, {:.1} MB)",
                page.display(),
                info.frames,
                info.steps,
                info.bytes as f64 / 1e6
            );
        }
        if !views.figures.is_empty() {
            let _ = writeln!(
                err,
                "figures: {} files in {}",
                views.figures.len(),
                fig_dir.display()
            );
        }
    }
    Ok(())
}

/// `gvcover serve`: the live explorer until Ctrl-C.
fn explore(path: &std::path::Path, port: u16) -> Result<(), Failure> {
    let scenario = Scenario::load(path).map_err(Failure::input)?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = Arc::clone(&stop);
        if let Err(e) = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst)) {
            return Err(Failure::internal(format!(
                "cannot install the Ctrl-C handler: {e}"
            )));
        }
    }
    let mut ready = |address: std::net::SocketAddr| {
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "gvcover serve: http://{address}/ (Ctrl-C stops)");
        let _ = out.flush();
    };
    serve(Explorer::new(scenario), port, &stop, &mut ready)
        .map_err(|e| Failure::input(chain(&e)))?;
    let _ = writeln!(std::io::stderr(), "gvcover serve: stopped");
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
            no_replay,
            no_figures,
        } => simulate(
            scenario,
            &RunOptions {
                out_dir: out.clone(),
                force: *force,
            },
            *quiet,
            *yes,
        )
        .or_else(|f| match f.code {
            // An interrupted run wrote its results up to the last step: show those too.
            130 => views(out, !*no_replay, !*no_figures, None, *quiet).and(Err(f)),
            _ => Err(f),
        })
        .and_then(|()| views(out, !*no_replay, !*no_figures, None, *quiet)),
        Command::Replay { dir, output } => views(dir, true, false, output.as_deref(), false),
        Command::Plot { dir } => views(dir, false, true, None, false),
        Command::Serve { scenario, port } => explore(scenario, port.unwrap_or(0)),
        Command::Sweep(args) => sweep_cmd::sweep(args),
        Command::Export {
            input,
            format,
            out,
            hold_s,
            trajectory,
            min_separation_m,
        } => export_command(
            input,
            &gvcover_runner::ExportOptions {
                format: match format {
                    ExportFormatArg::Geojson => gvcover_runner::ExportFormat::GeoJson,
                    ExportFormatArg::QgcPlan => gvcover_runner::ExportFormat::QgcPlan,
                    ExportFormatArg::Waypoints => gvcover_runner::ExportFormat::Waypoints,
                    ExportFormatArg::Kml => gvcover_runner::ExportFormat::Kml,
                },
                out_dir: out.clone(),
                hold_s: *hold_s,
                trajectory_every: *trajectory,
                min_separation_m: *min_separation_m,
            },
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
