//! `flagella`: the command-line front end. A thin layer over the `flagella` library: parse
//! arguments, read configs, call the library, write files, render errors.

mod commands;
mod diagnostics;
mod output;
#[allow(dead_code)]
mod plot;
mod progress;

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
    /// Simulate the robot (default: the paper's robot on the pivot, counter-rotating at
    /// 20.94 rad/s) and write timeseries.csv, summary.json, plots and a ParaView series.
    Run {
        /// TOML configuration (see examples/paper_robot.toml); the paper robot if absent.
        config: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out/run")]
        out: PathBuf,
    },
    /// The four locomotion modes of the spin-sign combinations (paper Fig. 4).
    Modes {
        /// TOML configuration; the paper robot if absent.
        config: Option<PathBuf>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Resistance { config } => commands::resistance::run(config),
        Command::Run { config, out } => commands::run::run(config.as_deref(), out),
        Command::Modes { config, json } => commands::modes::run(config.as_deref(), *json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(2)
        }
    }
}
