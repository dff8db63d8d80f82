//! The paper's parameter studies (Figs. 3-10) as library sweeps over the Table 1 rocket.
//!
//! Each study is Table 1 with a few values fixed ([`DpStudy::fixed`], [`TimeStudy::fixed`])
//! and one coordinate that varies from curve to curve ([`Curves`]); pressures the paper
//! gives in atm are absolute, X × 101 325 Pa. Figs. 3-4 add the check valve's DP as a
//! second coordinate, from 0 to P − P_e (beyond it the valve never lets go); Figs. 5-10
//! fly at the Table 1 DP, 3.75 atm, because the paper does not say which DP they use.

use anyhow::{Context, Result};
use hydrostage::flight::Sample;
use hydrostage::studies::{Axis, ParamPath, Scenario, Selector, StageField, Sweep, Variable};
use hydrostage::{FlightSummary, ATM};
use plotters::chart::SeriesLabelPosition;

/// DP values along Figs. 3 and 4 by default: 0 to 7 atm in steps of 0.1 atm.
pub const DEFAULT_DP_POINTS: usize = 71;

/// Sampling of the time series of Figs. 5-10 unless `--output-interval` is given, s
/// (events are recorded as well, at their exact times).
pub const FIGURE_SAMPLE_INTERVAL_S: f64 = 0.002;

/// The check valve's DP of Figs. 5-10: Table 1's value (the paper does not state theirs), Pa.
pub const TIME_FIGURES_DP_PA: f64 = 3.75 * ATM;

/// P_i1 = P_i2, absolute, Pa.
pub const PRESSURE: ParamPath = ParamPath::Stage {
    stage: Selector::All,
    field: StageField::Pressure,
};

/// Ψ_w1, m³.
pub const WATER1: ParamPath = ParamPath::Stage {
    stage: Selector::One(1),
    field: StageField::WaterVolume,
};

/// Ψ_w2, m³.
pub const WATER2: ParamPath = ParamPath::Stage {
    stage: Selector::One(2),
    field: StageField::WaterVolume,
};

/// The check valve's DP, Pa.
pub const DP: ParamPath = ParamPath::PressureDifference {
    valve: Selector::All,
};

/// The four values a figure's CSV gives for each flight, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// P_i1 = P_i2, absolute, Pa.
    pub pressure_pa: f64,
    /// Ψ_w1, m³.
    pub water1_m3: f64,
    /// Ψ_w2, m³.
    pub water2_m3: f64,
    /// The check valve's DP, Pa.
    pub dp_pa: f64,
}

impl Inputs {
    /// The inputs of the flight that sets `values[i]` at `paths[i]` on `base`: a value set
    /// there, or else `base`'s.
    ///
    /// # Errors
    /// `base` lacks one of the four (a rocket without two stages and a valve), or its two
    /// stages' pressures differ.
    pub fn at(base: &Scenario, paths: &[ParamPath], values: &[f64]) -> Result<Self> {
        let get = |path: ParamPath| -> Result<f64> {
            match paths.iter().rposition(|p| *p == path) {
                Some(k) => values.get(k).copied().context("a path without a value"),
                None => Ok(base.get(&path)?),
            }
        };
        Ok(Self {
            pressure_pa: get(PRESSURE)?,
            water1_m3: get(WATER1)?,
            water2_m3: get(WATER2)?,
            dp_pa: get(DP)?,
        })
    }
}

/// The curves of a figure: one coordinate, its values, and each value's legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// The legend entries, one per value of `axis`.
    pub labels: Vec<String>,
    /// What varies from curve to curve, and its values.
    pub axis: Axis,
}

impl Curves {
    /// `variable` at each `(label, value)`.
    ///
    /// # Errors
    /// No curves, or a value that is not finite.
    fn new(variable: impl Into<Variable>, curves: Vec<(String, f64)>) -> Result<Self> {
        let (labels, values) = curves.into_iter().unzip();
        Ok(Self {
            labels,
            axis: Axis::list(variable, values)?,
        })
    }

    /// The inputs of each curve's flight from `base` (for Figs. 3-4, at `base`'s DP).
    ///
    /// # Errors
    /// As [`Inputs::at`].
    pub fn inputs(&self, base: &Scenario) -> Result<Vec<Inputs>> {
        let variable = self.axis.variable();
        let paths = variable.paths();
        self.axis
            .values()
            .iter()
            .map(|&v| {
                let values: Vec<f64> = variable.assignments(v).iter().map(|a| a.1).collect();
                Inputs::at(base, &paths, &values)
            })
            .collect()
    }
}

/// Table 1 in `table1`'s environment and settings, with `fixed` set.
///
/// # Errors
/// A fixed value that the rocket does not accept.
fn base(table1: &Scenario, fixed: &[(ParamPath, f64)]) -> Result<Scenario> {
    table1
        .with_all(fixed)
        .with_context(|| format!("setting {fixed:?} on the Table 1 rocket"))
}

/// Fig. 3 or 4: apogee against DP for three curves.
#[derive(Debug, Clone, PartialEq)]
pub struct DpStudy {
    /// The figure's number.
    pub number: u8,
    /// What varies, in file names: `pressure` or `water`.
    pub by: &'static str,
    /// What varies, in titles: "launch pressure" or "first-stage water".
    pub varies: &'static str,
    /// The conditions, for the notes.
    pub conditions: String,
    /// The values every flight of the figure shares (DP is swept along each curve).
    pub fixed: Vec<(ParamPath, f64)>,
    /// The curves.
    pub curves: Curves,
}

impl DpStudy {
    /// The scenario the study's sweep starts from.
    ///
    /// # Errors
    /// As [`base`].
    pub fn base(&self, table1: &Scenario) -> Result<Scenario> {
        base(table1, &self.fixed)
    }

    /// Every curve at every DP of `dps`: a grid, curve by curve (row-major), so that row
    /// `i * dps.len() + j` is curve `i` at DP `j`.
    pub fn sweep(&self, dps: &Axis) -> Sweep {
        Sweep::Grid {
            rows: self.curves.axis.clone(),
            cols: dps.clone(),
        }
    }

    /// The files' name without extension.
    pub fn stem(&self) -> String {
        format!("fig{}-apogee-vs-dp-by-{}", self.number, self.by)
    }
}

/// Figs. 5-7 (by pressure) or 8-10 (by water): one set of three flights, three figures.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeStudy {
    /// The numbers of the height, velocity and acceleration figures.
    pub numbers: [u8; 3],
    /// What varies, in file names: `pressure` or `water`.
    pub by: &'static str,
    /// What varies, in titles: "launch pressure" or "first-stage water".
    pub varies: &'static str,
    /// The conditions, for the notes.
    pub conditions: String,
    /// The values every flight of the set shares.
    pub fixed: Vec<(ParamPath, f64)>,
    /// The curves.
    pub curves: Curves,
}

impl TimeStudy {
    /// The scenario the study's sweep starts from.
    ///
    /// # Errors
    /// As [`base`].
    pub fn base(&self, table1: &Scenario) -> Result<Scenario> {
        base(table1, &self.fixed)
    }

    /// One flight per curve.
    pub fn sweep(&self) -> Sweep {
        Sweep::One(self.curves.axis.clone())
    }

    /// The name without extension of the files of figure `number`, showing `q`.
    pub fn stem(&self, number: u8, q: &Quantity) -> String {
        format!("fig{number}-{}-by-{}", q.name, self.by)
    }
}

/// `m3` in litres: `0.8 L`.
pub fn litres(m3: f64) -> String {
    format!("{} L", trim(m3 * 1000.0))
}

/// A number with as few decimals as it needs (up to 3).
pub fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `pa` in atm: `3.75 atm`.
pub fn atm(pa: f64) -> String {
    format!("{} atm", trim(pa / ATM))
}

/// Figs. 3 and 4.
///
/// # Errors
/// None in practice: the curves' values are finite constants.
pub fn dp_studies() -> Result<[DpStudy; 2]> {
    let (w1, w2) = (0.0008, 0.0001);
    Ok([
        DpStudy {
            number: 3,
            by: "pressure",
            varies: "launch pressure",
            conditions: format!("Ψw1 = {}, Ψw2 = {}", litres(w1), litres(w2)),
            fixed: vec![(WATER1, w1), (WATER2, w2)],
            curves: Curves::new(
                PRESSURE,
                [6.0, 7.0, 8.0]
                    .iter()
                    .map(|&p| (format!("P = {p} atm"), p * ATM))
                    .collect(),
            )?,
        },
        DpStudy {
            number: 4,
            by: "water",
            varies: "first-stage water",
            conditions: format!("P = 8 atm, Ψw2 = {}", litres(w2)),
            fixed: vec![(PRESSURE, 8.0 * ATM), (WATER2, w2)],
            curves: Curves::new(
                WATER1,
                [0.0004, 0.0006, 0.0008]
                    .iter()
                    .map(|&w| (format!("Ψw1 = {}", litres(w)), w))
                    .collect(),
            )?,
        },
    ])
}

/// Figs. 5-7 and 8-10.
///
/// # Errors
/// None in practice: the curves' values are finite constants.
pub fn time_studies() -> Result<[TimeStudy; 2]> {
    let dp = TIME_FIGURES_DP_PA;
    let total_water = 0.0009;
    Ok([
        TimeStudy {
            numbers: [5, 6, 7],
            by: "pressure",
            varies: "launch pressure",
            conditions: "Ψw1 = 0.8 L, Ψw2 = 0.1 L".into(),
            fixed: vec![(WATER1, 0.0008), (WATER2, 0.0001), (DP, dp)],
            curves: Curves::new(
                PRESSURE,
                [6.0, 7.0, 8.0]
                    .iter()
                    .map(|&p| (format!("P = {p} atm"), p * ATM))
                    .collect(),
            )?,
        },
        TimeStudy {
            numbers: [8, 9, 10],
            by: "water",
            varies: "first-stage water",
            conditions: "P = 8 atm, Ψw1 + Ψw2 = 0.9 L".into(),
            fixed: vec![(PRESSURE, 8.0 * ATM), (DP, dp)],
            // Ψw2 = 0.9 L − Ψw1, as the sweep's fixed total sets it.
            curves: Curves::new(
                Variable::fixed_total(WATER1, WATER2, total_water),
                [0.0005, 0.00065, 0.0008]
                    .iter()
                    .map(|&w| {
                        let label =
                            format!("Ψw1 = {}, Ψw2 = {}", litres(w), litres(total_water - w));
                        (label, w)
                    })
                    .collect(),
            )?,
        },
    ])
}

/// The DP values of a sweep: `points` values from 0 to `max_pa`, Pa, each `max_pa × i /
/// (n − 1)` rounded once ([`Axis::linear`] computes `max_pa × (i / (n − 1))`, which rounds
/// twice: 8 of the 71 default values come out differently).
pub fn dp_grid(max_pa: f64, points: usize) -> Vec<f64> {
    let last = (points - 1) as f64;
    (0..points).map(|i| max_pa * i as f64 / last).collect()
}

/// What a time figure shows.
pub struct Quantity {
    /// In titles and file names: `height`.
    pub name: &'static str,
    /// The axis description.
    pub axis: &'static str,
    /// The CSV column.
    pub column: &'static str,
    /// The unit, for the summary on stdout.
    pub unit: &'static str,
    /// The value at a sample.
    pub value: fn(&Sample) -> f64,
    /// The flight's largest value.
    pub peak: fn(&FlightSummary) -> f64,
    /// Whether the figure shows only the powered part of the flight.
    pub zoom_to_thrust: bool,
    /// Where the legend covers no line.
    pub legend: SeriesLabelPosition,
}

/// The quantities of a time study's three figures, in the order of their numbers.
pub const QUANTITIES: [Quantity; 3] = [
    Quantity {
        name: "height",
        axis: "height S (m)",
        column: "height_m",
        unit: "m",
        value: |s| s.height_m,
        peak: |s| s.apogee_m,
        legend: SeriesLabelPosition::LowerMiddle,
        zoom_to_thrust: false,
    },
    Quantity {
        name: "velocity",
        axis: "velocity V (m/s)",
        column: "velocity_m_s",
        unit: "m/s",
        value: |s| s.velocity_m_s,
        peak: |s| s.max_velocity_m_s,
        legend: SeriesLabelPosition::UpperRight,
        zoom_to_thrust: false,
    },
    Quantity {
        name: "acceleration",
        axis: "acceleration dV/dt (m/s²)",
        column: "acceleration_m_s2",
        unit: "m/s²",
        value: |s| s.acceleration_m_s2,
        peak: |s| s.max_acceleration_m_s2,
        legend: SeriesLabelPosition::UpperRight,
        zoom_to_thrust: true,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dp_grid_runs_from_zero_to_the_last_separating_dp() {
        let g = dp_grid(7.0 * ATM, 71);
        assert_eq!(g.len(), 71);
        assert_eq!(g[0], 0.0);
        assert_eq!(g[70], 7.0 * ATM);
        assert!((g[10] - ATM).abs() < 1e-6);
    }

    #[test]
    fn studies_change_pressure_water_and_dp_only() {
        let table1 = Scenario::table1();
        let [_, by_water] = time_studies().unwrap();
        let base = by_water.base(&table1).unwrap();
        let sweep = by_water.sweep();
        let first = Variable::apply_all(
            &[*sweep.axes()[0].variable()],
            &base,
            &sweep.point(0).unwrap(),
        )
        .unwrap();
        let (r, t) = (&first.rocket, &table1.rocket);
        assert_eq!(r.stages()[0].pressure(), 810_600.0);
        assert_eq!(r.stages()[1].pressure(), 810_600.0);
        assert_eq!(r.stages()[0].water_volume(), 0.0005);
        assert_eq!(r.stages()[1].water_volume(), 0.0009 - 0.0005);
        assert_eq!(r.valves()[0].pressure_difference(), 3.75 * ATM);
        assert_eq!(r.stages()[0].nozzle_area(), t.stages()[0].nozzle_area());
        assert_eq!(r.stages()[1].dry_mass(), t.stages()[1].dry_mass());
        assert_eq!(first.environment, table1.environment);
        assert_eq!(first.settings, table1.settings);
    }

    #[test]
    fn the_studies_are_the_papers() {
        let table1 = Scenario::table1();
        let [f3, f4] = dp_studies().unwrap();
        let inputs = |c: &Curves, base: &Scenario| c.inputs(base).unwrap();
        let p: Vec<f64> = inputs(&f3.curves, &f3.base(&table1).unwrap())
            .iter()
            .map(|i| i.pressure_pa / ATM)
            .collect();
        assert_eq!(p, [6.0, 7.0, 8.0]);
        let f4_inputs = inputs(&f4.curves, &f4.base(&table1).unwrap());
        let w: Vec<f64> = f4_inputs.iter().map(|i| i.water1_m3).collect();
        assert_eq!(w, [0.0004, 0.0006, 0.0008]);
        assert!(f4_inputs.iter().all(|i| i.pressure_pa == 8.0 * ATM));
        let [a, b] = time_studies().unwrap();
        let a_inputs = inputs(&a.curves, &a.base(&table1).unwrap());
        assert!(a_inputs.iter().all(|i| i.dp_pa == 3.75 * ATM));
        for i in inputs(&b.curves, &b.base(&table1).unwrap()) {
            assert!((i.water1_m3 + i.water2_m3 - 0.0009).abs() < 1e-12);
            assert_eq!(i.pressure_pa, 8.0 * ATM);
        }
    }
}
