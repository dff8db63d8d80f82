//! `hydrostage`: the command line of the hydrostage water-rocket simulator.

mod commands;
mod output;
mod plot;

// Rocket files, the JSON summary and the paper's figures are shared with the web and Python
// front ends (crate hydrostage-config); the commands name them as `crate::rocket_file`,
// `crate::json` and `crate::paper`.
use hydrostage_config as rocket_file;
use hydrostage_config::{json, paper};

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// hydrostage: water-rocket flights with check-valve staging (Chang & Weng).
#[derive(Debug, Parser)]
#[command(name = "hydrostage", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Fly a rocket (the paper's Table 1 rocket if no file is given) and report it.
    Simulate(commands::simulate::SimulateArgs),
    /// Regenerate the paper's results.
    Paper(commands::paper::PaperArgs),
    /// Fly one rocket with the paper's model (Euler and converged) and the refined model,
    /// and show what each mend of the refined model is worth.
    Compare(commands::compare::CompareArgs),
    /// Validate a rocket file and print the resolved rocket in SI.
    Check(commands::check::CheckArgs),
    /// Sweep one parameter (a curve) or two (a grid) and report every flight's figures.
    Sweep(commands::sweep::SweepArgs),
    /// Find the parameters, within bounds, that give the highest apogee (or another figure).
    Optimize(commands::optimize::OptimizeArgs),
    /// Calibrate rocket parameters against thrust records and observed flight figures.
    Fit(commands::fit::FitArgs),
    /// Fly many rockets with uncertain inputs, seeded, and summarise the spread of the
    /// figures.
    Montecarlo(commands::montecarlo::MonteCarloArgs),
    /// Merge the partial results of every shard of a sweep or a Monte Carlo (each run with
    /// --shard K/N --format json) into the whole study's JSON, exactly.
    Merge(commands::merge::MergeArgs),
    /// Fire one stage held on a test stand (the refined model by default) and report its
    /// thrust: impulse, burn time, peaks, specific impulse.
    Thrust(commands::thrust::ThrustArgs),
    /// The paper's pressure-difference test of the check valve: its DP from the water let
    /// out, or the water let out by a valve of a given DP.
    ValveTest(commands::valve_test::ValveTestArgs),
    /// Serve the web page and its JSON API on 127.0.0.1 (see README, "The web page").
    Serve(commands::serve::ServeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = match &cli.command {
        Command::Simulate(a) => commands::simulate::run(a, &mut out),
        Command::Paper(a) => commands::paper::run(a, &mut out),
        Command::Compare(a) => commands::compare::run(a, &mut out),
        Command::Check(a) => commands::check::run(a, &mut out),
        Command::Sweep(a) => commands::sweep::run(a, &mut out),
        Command::Optimize(a) => commands::optimize::run(a, &mut out),
        Command::Fit(a) => commands::fit::run(a, &mut out),
        Command::Montecarlo(a) => commands::montecarlo::run(a, &mut out),
        Command::Merge(a) => commands::merge::run(a, &mut out),
        Command::Thrust(a) => commands::thrust::run(a, &mut out),
        Command::ValveTest(a) => commands::valve_test::run(a, &mut out),
        Command::Serve(a) => commands::serve::run(a, &mut out),
    };
    let flushed = out.flush();
    match result.and(flushed.map_err(Into::into)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A closed pipe (`hydrostage simulate | head`) is not an error worth a message.
            // serde_json wraps the I/O error of the writer it was given, so look through it.
            let broken_pipe = e.chain().any(|cause| {
                cause
                    .downcast_ref::<std::io::Error>()
                    .map(std::io::Error::kind)
                    .or_else(|| {
                        cause
                            .downcast_ref::<serde_json::Error>()
                            .and_then(serde_json::Error::io_error_kind)
                    })
                    == Some(std::io::ErrorKind::BrokenPipe)
            });
            if broken_pipe {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
