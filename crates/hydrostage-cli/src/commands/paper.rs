//! `hydrostage paper table1` and `hydrostage paper figures`: the paper's results,
//! regenerated.

mod charts;
mod csv;
mod definitions;
pub mod figures;

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Subcommand};

use super::{Format, RunOptions};
use crate::output::text;
use crate::{paper, rocket_file};

/// Regenerate the paper's results.
#[derive(Debug, Args)]
pub struct PaperArgs {
    #[command(subcommand)]
    pub what: PaperCommand,
}

/// Which result.
#[derive(Debug, Subcommand)]
pub enum PaperCommand {
    /// Table 1: measured, the paper's prediction and hydrostage's, with the gaps in per cent.
    Table1 {
        /// How to print it.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
        #[command(flatten)]
        run: RunOptions,
    },
    /// Table 1 and Figs. 3-10 as SVG, PNG and CSV files in a folder (see `figures`).
    ///
    /// Figs. 3-4: maximum height against the check valve's DP. Figs. 5-10: height, velocity
    /// and acceleration of the second stage against time, with the DP of Table 1 (the paper
    /// does not state it); their time series are sampled every 2 ms and at every event
    /// unless --output-interval says otherwise.
    Figures {
        /// The folder to write into (created if missing; files in it are replaced).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// DP values from 0 to P - 1 atm along Figs. 3 and 4 (at least 2).
        #[arg(long, value_name = "N", default_value_t = definitions::DEFAULT_DP_POINTS)]
        dp_points: usize,
        #[command(flatten)]
        run: RunOptions,
    },
}

/// Runs the command.
///
/// # Errors
/// Invalid overrides or a failed flight.
pub fn run(args: &PaperArgs, stdout: &mut dyn Write) -> Result<()> {
    match &args.what {
        PaperCommand::Table1 { format, run } => {
            let mut loaded = rocket_file::builtin_table1();
            run.apply(&mut loaded);
            let s = hydrostage::simulate_summary(
                &loaded.rocket,
                &loaded.environment,
                &loaded.settings,
            )?;
            let c = paper::compare(s.apogee_m);
            match format {
                Format::Text => {
                    write!(stdout, "{}", text::comparison(&c))?;
                    writeln!(
                        stdout,
                        "\n(model {}, integrator {}, {})",
                        loaded.settings.model.as_str(),
                        loaded.settings.integrator.as_str(),
                        text::integration(&loaded.settings)
                    )?;
                }
                Format::Json => {
                    serde_json::to_writer_pretty(&mut *stdout, &c)?;
                    writeln!(stdout)?;
                }
            }
            Ok(())
        }
        PaperCommand::Figures {
            out,
            dp_points,
            run,
        } => {
            let before = file_names(out);
            figures::run(out, *dp_points, run, stdout).map_err(|e| {
                // Part of the set may be written: say which files did not exist before.
                let mut new: Vec<String> = file_names(out)
                    .into_iter()
                    .filter(|name| !before.contains(name))
                    .collect();
                if new.is_empty() {
                    return e;
                }
                new.sort();
                e.context(format!(
                    "--out {}: stopped part-way; new files written there: {}",
                    out.display(),
                    new.join(", ")
                ))
            })
        }
    }
}

/// The names of the files in `dir`, none if it cannot be read (or does not exist).
fn file_names(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .filter(|e| e.file_type().is_ok_and(|t| !t.is_dir()))
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}
