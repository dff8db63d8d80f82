//! The CSV files of `hydrostage paper figures`: Table 1, and each figure's data (SI, plus
//! atm for pressures), one row per flight or per sample.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use hydrostage::ATM;

use super::definitions::Quantity;
use super::figures::{DpResult, TimeResult};
use crate::output::atomic::write_atomically;
use crate::paper::Comparison;

/// Where a figure's CSV rows go.
pub type Writer<'a> = csv::Writer<&'a mut dyn Write>;

/// Writes `DIR/STEM.csv` with `fill`, atomically, and adds it to `files`.
///
/// # Errors
/// The file cannot be written, or `fill` fails.
pub fn write_csv(
    dir: &Path,
    stem: &str,
    files: &mut Vec<PathBuf>,
    fill: impl FnOnce(&mut Writer<'_>) -> Result<()>,
) -> Result<()> {
    let path = dir.join(format!("{stem}.csv"));
    write_atomically(&path, |w| {
        let mut writer = csv::Writer::from_writer(w);
        fill(&mut writer)?;
        writer.flush()?;
        Ok(())
    })
    .with_context(|| format!("writing {}", path.display()))?;
    files.push(path);
    Ok(())
}

/// A value, or an empty cell.
fn number(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// Table 1: measured, the paper's and hydrostage's apogee, with the gaps in per cent.
///
/// # Errors
/// A row cannot be written.
pub fn table1_csv(c: &Comparison, w: &mut Writer<'_>) -> Result<()> {
    w.write_record([
        "source",
        "apogee_m",
        "spread_m",
        "gap_to_paper_percent",
        "error_vs_measured_min_percent",
        "error_vs_measured_max_percent",
    ])?;
    w.write_record([
        "measured".to_string(),
        c.measured_apogee_m.to_string(),
        c.measured_spread_m.to_string(),
        String::new(),
        String::new(),
        String::new(),
    ])?;
    w.write_record([
        "paper".to_string(),
        c.paper_apogee_m.to_string(),
        String::new(),
        "0".to_string(),
        c.paper_error_percent[0].to_string(),
        c.paper_error_percent[1].to_string(),
    ])?;
    w.write_record([
        "hydrostage".to_string(),
        c.hydrostage_apogee_m.to_string(),
        String::new(),
        c.gap_to_paper_percent.to_string(),
        c.hydrostage_error_percent[0].to_string(),
        c.hydrostage_error_percent[1].to_string(),
    ])?;
    Ok(())
}

const DP_HEADER: [&str; 11] = [
    "pressure_pa",
    "pressure_atm",
    "water1_m3",
    "water2_m3",
    "dp_pa",
    "dp_atm",
    "separated",
    "apogee_m",
    "apogee_time_s",
    "separation_time_s",
    "separation_height_m",
];

/// Fig. 3 or 4: one row per flight, curve by curve, DP rising along each.
///
/// # Errors
/// A row cannot be written.
pub fn dp_csv(r: &DpResult, w: &mut Writer<'_>) -> Result<()> {
    w.write_record(DP_HEADER)?;
    for curve in &r.curves {
        for p in &curve.points {
            let (v, s) = (&p.inputs, &p.summary);
            let sep = s.separation();
            w.write_record([
                v.pressure_pa.to_string(),
                (v.pressure_pa / ATM).to_string(),
                v.water1_m3.to_string(),
                v.water2_m3.to_string(),
                v.dp_pa.to_string(),
                (v.dp_pa / ATM).to_string(),
                sep.is_some().to_string(),
                s.apogee_m.to_string(),
                s.apogee_time_s.to_string(),
                number(sep.map(|p| p.time_s)),
                number(sep.map(|p| p.height_m)),
            ])?;
        }
    }
    Ok(())
}

/// One of Figs. 5-10: `q` at every sample of the main branch, curve by curve.
///
/// # Errors
/// A row cannot be written.
pub fn time_csv(r: &TimeResult, q: &Quantity, w: &mut Writer<'_>) -> Result<()> {
    w.write_record([
        "pressure_pa",
        "pressure_atm",
        "water1_m3",
        "water2_m3",
        "dp_pa",
        "time_s",
        q.column,
    ])?;
    for curve in &r.curves {
        let v = &curve.inputs;
        let fixed = [
            v.pressure_pa.to_string(),
            (v.pressure_pa / ATM).to_string(),
            v.water1_m3.to_string(),
            v.water2_m3.to_string(),
            v.dp_pa.to_string(),
        ];
        for s in curve.main_branch().map_or(&[][..], |b| b.samples()) {
            let mut row = fixed.to_vec();
            row.push(s.time_s.to_string());
            row.push((q.value)(s).to_string());
            w.write_record(&row)?;
        }
    }
    Ok(())
}
