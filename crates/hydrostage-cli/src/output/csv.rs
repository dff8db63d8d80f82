//! The time series of every branch as one CSV table, units in the headers.

use std::io::Write;

use anyhow::Result;
use hydrostage::FlightRecord;

/// Writes every sample of every branch: one row per sample, a `branch` column first, then
/// the body's figures, then four columns per stage (empty where the stage is not part of
/// that body at that instant).
///
/// # Errors
/// The writer fails.
pub fn write_record(record: &FlightRecord, out: &mut dyn Write) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let stage_count = record.branches.first().map_or(0, |b| b.stage_count);
    let mut header: Vec<String> = [
        "branch",
        "time_s",
        "height_m",
        "velocity_m_s",
        "acceleration_m_s2",
        "mass_kg",
        "thrust_n",
        "drag_n",
        "jet_velocity_m_s",
        "mass_flow_kg_s",
        "firing_stage",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 1..=stage_count {
        header.push(format!("stage{i}_phase"));
        header.push(format!("stage{i}_pressure_pa"));
        header.push(format!("stage{i}_water_volume_m3"));
        header.push(format!("stage{i}_air_volume_m3"));
    }
    w.write_record(&header)?;
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for branch in &record.branches {
        for (i, s) in branch.samples().iter().enumerate() {
            row.clear();
            row.push(branch.name.clone());
            for v in [
                s.time_s,
                s.height_m,
                s.velocity_m_s,
                s.acceleration_m_s2,
                s.mass_kg,
                s.thrust_n,
                s.drag_n,
                s.jet_velocity_m_s,
                s.mass_flow_kg_s,
            ] {
                row.push(v.to_string());
            }
            row.push(s.firing_stage.to_string());
            for slot in branch.stages_at(i) {
                match slot {
                    Some(st) => {
                        row.push(st.phase.as_str().to_string());
                        row.push(st.pressure_pa.to_string());
                        row.push(st.water_volume_m3.to_string());
                        row.push(st.air_volume_m3.to_string());
                    }
                    None => row.extend(std::iter::repeat_n(String::new(), 4)),
                }
            }
            w.write_record(&row)?;
        }
    }
    w.flush()?;
    Ok(())
}
