//! The options that read and process measured thrust records, shared by `hydrostage
//! thrust --measured` and `hydrostage fit --thrust-records`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use hydrostage::measured::{self, Baseline, HighPass, Processing, ThrustRecord, Zero};

/// How a burn is read, and how a record is processed before it is.
#[derive(Debug, Clone, Args)]
pub struct RecordOptions {
    /// The thrust that ends a burn (and starts it, without --start-threshold), N.
    #[arg(long, value_name = "NEWTONS", default_value_t = 5.0)]
    pub threshold: f64,
    /// The thrust that starts a measured record's burn, N: above the stand's shaking
    /// before the release, which a low threshold takes for the start.
    #[arg(long, value_name = "NEWTONS")]
    pub start_threshold: Option<f64>,
    /// The quiet stretch at a record's start that gives its zero, s.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.25)]
    pub zero_window: f64,
    /// The baseline taken off a record after its zero.
    #[arg(long, value_enum, default_value_t = BaselineArg::None)]
    pub baseline: BaselineArg,
    /// Undo a first-order high-pass signal chain: `fit` (its time constant from the
    /// post-burn recovery) or a time constant in seconds.
    #[arg(long, value_name = "fit|SECONDS")]
    pub high_pass: Option<String>,
    /// The moving average behind the records' smoothed curves, s.
    #[arg(long, value_name = "SECONDS", default_value_t = measured::PEAK_WINDOW_S)]
    pub moving_average: f64,
}

/// `--baseline` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BaselineArg {
    /// No baseline beyond the zero.
    None,
    /// A constant: the post-burn level.
    Constant,
    /// Rising linearly from the zero at the start to the post-burn level.
    Linear,
}

impl RecordOptions {
    /// The processing the options ask for.
    ///
    /// # Errors
    /// A `--high-pass` that is neither `fit` nor a number.
    pub fn processing(&self) -> Result<Processing> {
        let high_pass = match self.high_pass.as_deref() {
            None => HighPass::None,
            Some("fit") => HighPass::FITTED,
            Some(v) => HighPass::Given {
                time_constant_s: v.parse().map_err(|_| {
                    anyhow::anyhow!(
                        "--high-pass: `{v}` is not `fit` or a time constant in seconds (e.g. 0.3)"
                    )
                })?,
            },
        };
        Ok(Processing {
            zero: Zero::Auto {
                first_s: self.zero_window,
            },
            start_threshold_n: self.start_threshold.unwrap_or(self.threshold),
            end_threshold_n: self.threshold,
            baseline: match self.baseline {
                BaselineArg::None => Baseline::None,
                BaselineArg::Constant => Baseline::Constant,
                BaselineArg::Linear => Baseline::LinearToPostBurn,
            },
            moving_average_s: self.moving_average,
            high_pass,
            ..Processing::default()
        })
    }

    /// The processing in words, for a report's heading.
    pub fn describe(&self) -> String {
        let start = self
            .start_threshold
            .map_or(String::new(), |s| format!(", burns from {s} N"));
        format!(
            "zero from the first {} s, baseline {:?}, high-pass {}, {} ms moving average{start}",
            self.zero_window,
            self.baseline,
            self.high_pass.as_deref().unwrap_or("none"),
            self.moving_average * 1000.0
        )
    }
}

/// Reads every record at `paths`, each named by its file name.
///
/// # Errors
/// A file that cannot be read, or a record that is not one (its line named).
pub fn read_records(paths: &[PathBuf]) -> Result<Vec<(PathBuf, ThrustRecord)>> {
    paths
        .iter()
        .map(|path| {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            let record = hydrostage_config::parse_thrust_record(&text, &file_name(path))?;
            Ok((path.clone(), record))
        })
        .collect()
}

fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into(),
    )
}
