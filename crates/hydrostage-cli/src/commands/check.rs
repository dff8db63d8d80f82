//! `hydrostage check ROCKET.toml`: validate a file and show it resolved in SI.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use crate::rocket_file;

/// Validate a rocket file and print the rocket it resolves to, in SI.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Rocket file (TOML).
    pub rocket: PathBuf,
}

/// Runs the command.
///
/// # Errors
/// The file cannot be read or is invalid.
pub fn run(args: &CheckArgs, stdout: &mut dyn Write) -> Result<()> {
    let loaded = rocket_file::load(&args.rocket)?;
    writeln!(
        stdout,
        "# {}: valid. The rocket it describes, in SI (pressures absolute):",
        args.rocket.display()
    )?;
    write!(stdout, "{}", rocket_file::resolved_toml(&loaded))?;
    Ok(())
}
