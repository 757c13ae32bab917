//! `flagella`: the command-line front end. A thin layer over the `flagella` library: parse
//! arguments, read configs, call the library, write files, render errors.

mod commands;
mod diagnostics;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Simulator of bacteria-inspired multi-flagellated robots in Stokes flow.
#[derive(Parser, Debug)]
#[command(name = "flagella", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the 6x6 grand resistance matrix of a rigid set of filaments as JSON.
    Resistance {
        /// TOML configuration (see examples/table1_flagellum.toml).
        config: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Resistance { config } => commands::resistance::run(config),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(2)
        }
    }
}
