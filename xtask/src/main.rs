//! Project automation: `cargo xtask <command>`.
//!
//! `reproduce` (regenerate the paper's figures and tables) arrives with the reproduction issue; until
//! then the command says so and fails, rather than pretending to have done something.

use anyhow::{Result, bail};

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("reproduce") => {
            bail!("`cargo xtask reproduce` is not implemented yet (see the reproduction issue)")
        }
        _ => {
            eprintln!("usage: cargo xtask <reproduce>");
            std::process::exit(2);
        }
    }
}
