//! The `gvcover` command: evaluate a scenario file (`gvcover eval`).
//!
//! Exit codes: 0 on success, 2 for invalid input (a message naming the file, the field, its line
//! and column and what is allowed), 1 for anything else (a bug or an I/O failure on output).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gvcover_runner::{Report, Scenario, evaluate};

/// Cooperative visual area coverage by UAV swarms under position uncertainty (Liu et al., 2022).
#[derive(Debug, Parser)]
#[command(name = "gvcover", version, about, propagate_version = true)]
struct Cli {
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
    let report = Report::new(&scenario, &evaluation)
        .map_err(|e| Failure::internal(format!("{}: {}", path.display(), chain(&e))))?;
    let text = if json {
        let mut s = report.to_json().map_err(|e| Failure::internal(chain(&e)))?;
        s.push('\n');
        s
    } else {
        report.table().to_string()
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        // A closed pipe (`gvcover eval … | head`) is not a failure of ours.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::internal(format!(
            "cannot write to standard output: {e}"
        ))),
    }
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
    let result = match &cli.command {
        Command::Eval { scenario, json } => eval(scenario, *json),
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
