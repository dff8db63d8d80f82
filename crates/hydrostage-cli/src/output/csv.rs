//! The time series of every branch as one CSV table, units in the headers.

use std::io::Write;

use anyhow::Result;
use hydrostage::{FlightRecord, Sample, StageSample};

/// Writes every sample of every branch: one row per sample, a `branch` column first, then
/// the body's figures, then four columns per stage (empty where the stage is not part of
/// that body at that instant).
///
/// # Errors
/// The writer fails.
pub fn write_record(record: &FlightRecord, out: &mut dyn Write) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let stage_count = record.branches.first().map_or(0, |b| b.stage_count);
    let mut header: Vec<String> = std::iter::once("branch")
        .chain(Sample::COLUMNS)
        .chain(["firing_stage"])
        .map(str::to_string)
        .collect();
    for i in 1..=stage_count {
        header.push(format!("stage{i}_phase"));
        header.extend(StageSample::COLUMNS.iter().map(|c| format!("stage{i}_{c}")));
    }
    w.write_record(&header)?;
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for branch in &record.branches {
        for (i, s) in branch.samples().iter().enumerate() {
            row.clear();
            row.push(branch.name.clone());
            for v in s.values() {
                row.push(v.to_string());
            }
            row.push(s.firing_stage.to_string());
            for slot in branch.stages_at(i) {
                match slot {
                    Some(st) => {
                        row.push(st.label().to_string());
                        row.extend(st.values().iter().map(f64::to_string));
                    }
                    None => row.extend(std::iter::repeat_n(
                        String::new(),
                        1 + StageSample::COLUMNS.len(),
                    )),
                }
            }
            w.write_record(&row)?;
        }
    }
    w.flush()?;
    Ok(())
}
