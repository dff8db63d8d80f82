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

#[cfg(test)]
mod tests {
    use super::*;
    use hydrostage::{Environment, Flight, Launcher, Rocket, SimulationSettings};

    fn fly(rocket: &Rocket) -> Flight {
        let settings = SimulationSettings {
            integrator: hydrostage::IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        };
        hydrostage::simulate(rocket, &Environment::default(), &settings).unwrap()
    }

    /// The table as text: its header and rows of cells.
    fn table(flight: &Flight) -> (Vec<String>, Vec<Vec<String>>) {
        let mut bytes = Vec::new();
        write_record(&flight.record, &mut bytes).unwrap();
        let mut reader = ::csv::Reader::from_reader(bytes.as_slice());
        let header = reader.headers().unwrap().iter().map(String::from).collect();
        let rows = reader
            .records()
            .map(|r| r.unwrap().iter().map(String::from).collect())
            .collect();
        (header, rows)
    }

    /// Cell `name` of `row` as a number.
    fn cell(header: &[String], row: &[String], name: &str) -> f64 {
        let i = header.iter().position(|h| h == name).unwrap();
        row[i].parse().unwrap()
    }

    /// The columns in order, written out: the file's format as documented (the branch, the
    /// body's 15 figures, the firing stage, four columns a stage).
    #[test]
    fn the_header_names_every_column_once_in_order() {
        let (header, rows) = table(&fly(&Rocket::chang_weng_table1()));
        let mut expected: Vec<String> = [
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
            "x_m",
            "y_m",
            "z_m",
            "vx_m_s",
            "vy_m_s",
            "vz_m_s",
            "firing_stage",
        ]
        .map(String::from)
        .to_vec();
        for i in 1..=2 {
            for c in ["phase", "pressure_pa", "water_volume_m3", "air_volume_m3"] {
                expected.push(format!("stage{i}_{c}"));
            }
        }
        assert_eq!(header, expected);
        assert!(rows.iter().all(|r| r.len() == header.len()));
    }

    /// Table 1 flies straight up in still air: on every row of both branches the horizontal
    /// position and velocity are 0, and z and vz repeat the height and the vertical velocity.
    #[test]
    fn a_vertical_flight_has_the_3d_columns_on_every_branch() {
        let (header, rows) = table(&fly(&Rocket::chang_weng_table1()));
        for branch in ["main", "spent-stage-1"] {
            let rows: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == branch).collect();
            assert!(rows.len() > 50, "{branch}: {} rows", rows.len());
            for r in rows {
                for c in ["x_m", "y_m", "vx_m_s", "vy_m_s"] {
                    assert_eq!(cell(&header, r, c), 0.0, "{branch} {c}: {r:?}");
                }
                let (z, h) = (cell(&header, r, "z_m"), cell(&header, r, "height_m"));
                let (vz, v) = (cell(&header, r, "vz_m_s"), cell(&header, r, "velocity_m_s"));
                assert!(z.is_finite() && z == h && vz == v, "{branch}: {r:?}");
            }
        }
    }

    /// A 45° launch to the east: the main branch's track runs east (x grows to its landing
    /// point, the summary's), never north or south.
    #[test]
    fn an_angled_flight_runs_east_in_the_x_column() {
        let rocket = Rocket::chang_weng_table1()
            .with_launcher(Launcher {
                elevation: 45f64.to_radians(),
                azimuth: 90f64.to_radians(),
                ..Launcher::default()
            })
            .unwrap();
        let flight = fly(&rocket);
        let (header, rows) = table(&flight);
        let main: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "main").collect();
        let last = main.last().unwrap();
        let landing_x = flight.summary.branches[0].landing_x_m.unwrap();
        assert!(landing_x > 0.0);
        assert_eq!(cell(&header, last, "x_m"), landing_x);
        for r in &main {
            let (x, y) = (cell(&header, r, "x_m"), cell(&header, r, "y_m"));
            assert!(x >= 0.0 && y.abs() <= 1e-6 * landing_x, "{r:?}");
        }
    }
}
