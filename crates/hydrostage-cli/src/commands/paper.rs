//! `hydrostage paper table1`: the paper's results, regenerated.

use std::io::Write;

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
    }
}
