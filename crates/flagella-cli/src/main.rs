//! `flagella`: the command-line front end. A thin layer over the `flagella` library: parse
//! arguments, read configs, call the library, write files, render errors.

mod commands;
mod diagnostics;
mod output;
mod plots;
mod progress;
mod stdout;

use clap::{CommandFactory, Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Simulator of bacteria-inspired multi-flagellated robots in Stokes flow.
/// `flagella --version`: the library's version and the commit it was built from.
fn version_and_commit() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| format!("{} (commit {})", flagella::VERSION, flagella::GIT_COMMIT))
}

#[derive(Parser, Debug)]
#[command(name = "flagella", version = version_and_commit(), about, long_about = None)]
struct Cli {
    /// Memory a computation may use (GB); default: 90 % of the machine's available memory.
    /// Runs that need more are refused before they start, naming the key to change.
    #[arg(long, global = true, value_name = "GB")]
    max_memory: Option<f64>,
    /// Print the verb's machine-readable summary (JSON, docs/outputs.md) on stdout and nothing
    /// else there; progress and messages stay on stderr.
    #[arg(long, global = true)]
    json: bool,
    /// Worker threads; default SLURM_CPUS_PER_TASK, else the number of CPUs. Results do not
    /// depend on it.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the 6x6 grand resistance matrix of a rigid set of filaments as JSON.
    Resistance {
        /// TOML configuration (see examples/table1_flagellum.toml).
        config: PathBuf,
        /// Also write resistance.json into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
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
    /// Attitude control (docs/control.md): identify the linear model, solve the paper's
    /// inverse problem, run the open-loop, PID or LQR controller on the pivot (or turn and
    /// swim the free swimmer) and write the outputs of `run` plus the reference and commands.
    Control {
        /// TOML configuration with a `[control]` section (see examples/control_pid.toml).
        config: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out/control")]
        out: PathBuf,
    },
    /// The four locomotion modes of the spin-sign combinations (paper Fig. 4).
    Modes {
        /// TOML configuration; the paper robot if absent.
        config: Option<PathBuf>,
        /// Also write modes.json into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Evaluate a grid over config parameters (docs/sweeps.md): one file per point under
    /// DIR/points, resumable; an unsharded sweep is merged into DIR/results.csv at the end.
    Sweep {
        /// Sweep file (see examples/sweep_pitch_vs_omega.toml).
        sweep: PathBuf,
        /// Output directory; default `out/sweep/NAME`.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only the points with index % K == I (0-based); default from
        /// SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (or _MIN/_MAX).
        #[arg(long, value_name = "I/K")]
        shard: Option<String>,
    },
    /// Regenerate the paper's figures (CSV with units, PNG, SVG), report.md (the paper's claims
    /// checked against our numbers) and figures.json; the parameter grids resume from
    /// DIR/grids after an interruption.
    Figures {
        /// Only these figures, a comma-separated list (e.g.
        /// fig6b_steady_vs_omega,fig5cd_inset_force_ratio), the paper's or the studies beyond
        /// it; the paper's figures if absent. A partial run writes report_<names>.md and
        /// figures_<names>.json, the names joined by `+`.
        #[arg(long, value_name = "NAME[,NAME...]", conflicts_with = "all")]
        only: Option<String>,
        /// Every figure: the paper's and the studies beyond it (reachable_directions,
        /// elastic_modulus, elastic_modulus_deformation, head_wall_drag, attitude_map; these
        /// take tens of minutes on 2 cores).
        #[arg(long)]
        all: bool,
        /// Output directory.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
    },
    /// The velocity field around the robot held at rest with its motors spinning (the head a
    /// regularized Stokeslet surface): flow.vti for ParaView, flow_slice.{png,svg} and
    /// flow_slice_speed.{png,svg} in the plane y = 0, flow.json (docs/bodies.md).
    Flow {
        /// TOML run configuration; the paper robot if absent.
        config: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out/flow")]
        out: PathBuf,
        /// Time (s): the flagella at the phase their motors have turned to.
        #[arg(long, default_value_t = 0.0)]
        time: f64,
        /// Grid points along the robot's longest extent, [4, 200].
        #[arg(long, default_value_t = 40)]
        points: usize,
    },
    /// Merge the point files of a sweep directory into results.csv and results.json
    /// (refuses if points are missing).
    Merge {
        /// Sweep output directory.
        dir: PathBuf,
        /// Directory to write results.csv and results.json into (a directory, like every
        /// verb's --out); default DIR.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print a shell completion script: `flagella completions bash > ~/.local/share/bash-completion/completions/flagella`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Off a terminal (a log, a SLURM job, a pipe) an error stays on unbroken lines, so that its
    // words can be searched for; on a terminal miette wraps it at the width as usual.
    if !std::io::stderr().is_terminal() {
        let _ = miette::set_hook(Box::new(|_| {
            Box::new(miette::MietteHandlerOpts::new().wrap_lines(false).build())
        }));
    }
    if let Some(gb) = cli.max_memory {
        if !(gb.is_finite() && (1e-6..=1e6).contains(&gb)) {
            eprintln!("--max-memory must be a number of GB in [1e-6, 1e6], not {gb}");
            return ExitCode::from(2);
        }
        flagella::limits::set_memory_limit(Some((gb * 1e9) as u64));
    }
    let threads = match cli.threads {
        Some(0) => {
            eprintln!("--threads must be at least 1");
            return ExitCode::from(2);
        }
        Some(n) => Some(n),
        None => match flagella::studies::sweep::threads_from_env() {
            Ok(n) => n,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::from(2);
            }
        },
    };
    if let Some(n) = threads {
        // The first and only global pool: it cannot already exist.
        let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
    }
    let result = match &cli.command {
        Command::Resistance { config, out } => commands::resistance::run(config, out.as_deref()),
        Command::Run { config, out } => commands::run::run(config.as_deref(), out),
        Command::Control { config, out } => commands::control::run(config.as_deref(), out),
        Command::Modes { config, out } => commands::modes::run(config.as_deref(), out.as_deref()),
        Command::Sweep { sweep, out, shard } => {
            commands::sweep::run(sweep, out.as_deref(), shard.as_deref(), threads)
        }
        Command::Figures { only, all, out } => commands::figures::run(only.as_deref(), *all, out),
        Command::Flow {
            config,
            out,
            time,
            points,
        } => commands::flow::run(config.as_deref(), out, *time, *points),
        Command::Merge { dir, out } => commands::sweep::merge(dir, out.as_deref()),
        Command::Completions { shell } => {
            let mut text = Vec::new();
            clap_complete::generate(*shell, &mut Cli::command(), "flagella", &mut text);
            Ok(output::Report::text(String::from_utf8_lossy(&text).into_owned()))
        }
    };
    let result = result.and_then(|report| report.print(cli.json));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(2)
        }
    }
}
