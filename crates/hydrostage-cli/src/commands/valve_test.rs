//! `hydrostage valve-test`: the paper's pressure-difference test of the check valve (its
//! Fig. 2 and "Pressure Differences Test") as a calculator. Both stages are charged to the
//! same pressure through the valve; water is let out of the first stage until the stages
//! let go; the first stage's pressure then is Eq. (13), `P1 = P0 (Ψ0 / (Ψ0 + ΔW))^k`, and
//! the valve's DP is `P0 − P1`. The reverse gives the water a valve of a given DP lets out.

use std::io::Write;

use anyhow::{anyhow, bail, Result};
use clap::{ArgGroup, Args};
use hydrostage::studies::{ValveTest, ValveTestResult};
use hydrostage::ATM;
use hydrostage_config::units::{parse_quantity, Quantity, PSI};

use super::sweep::Ordered;
use super::Format;

/// The check valve's pressure-difference test (the paper's Fig. 2).
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("charge").required(true).args(["pressure", "gauge_pressure"])))]
#[command(group(ArgGroup::new("measured").required(true).args(["discharged", "pressure_difference"])))]
pub struct ValveTestArgs {
    /// The first stage's bottle volume (m³ or with a unit: 2.5L).
    #[arg(long, value_name = "VOLUME")]
    pub bottle_volume: String,
    /// The water in the first stage before the test (1800mL in the paper's test).
    #[arg(long, value_name = "VOLUME")]
    pub water: String,
    /// The charge pressure, absolute (Pa or with a unit).
    #[arg(long, value_name = "PRESSURE")]
    pub pressure: Option<String>,
    /// The charge pressure above ambient, as a pump's gauge reads it (90psi in the paper).
    #[arg(long, value_name = "PRESSURE")]
    pub gauge_pressure: Option<String>,
    /// The ambient pressure a gauge pressure is above.
    #[arg(long, value_name = "PRESSURE", default_value = "101325 Pa")]
    pub ambient_pressure: String,
    /// The water let out of the first stage when the stages let go: gives the valve's DP.
    #[arg(long, value_name = "VOLUME")]
    pub discharged: Option<String>,
    /// The valve's DP: gives the water it lets out before it opens.
    #[arg(long, value_name = "PRESSURE")]
    pub pressure_difference: Option<String>,
    /// k, the isentropic exponent of the air.
    #[arg(long, value_name = "K", default_value_t = 1.4)]
    pub heat_capacity_ratio: f64,
    /// How to print the result.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

fn quantity(flag: &str, text: &str, kind: Quantity) -> Result<f64> {
    parse_quantity(text, kind).map_err(|e| anyhow!("{flag}: {e}"))
}

/// The library's field names as the flags that set them.
fn flag_of(field: &str) -> &str {
    match field {
        "valve_test.bottle_volume" => "--bottle-volume",
        "valve_test.water_volume" => "--water",
        "valve_test.charge_pressure" => "--pressure (absolute)",
        "valve_test.heat_capacity_ratio" => "--heat-capacity-ratio",
        "valve_test.discharged_water" => "--discharged",
        "valve_test.pressure_difference" => "--pressure-difference",
        other => other,
    }
}

fn rejected(e: hydrostage::ValidationError) -> anyhow::Error {
    anyhow!(
        "{} = {} (SI) is not allowed: expected {}",
        flag_of(&e.field),
        e.value,
        e.allowed
    )
}

/// Runs the command.
///
/// # Errors
/// A bad value or unit, or values the test cannot have (water not less than the bottle,
/// more discharged than loaded, a DP above the most the water allows).
pub fn run(args: &ValveTestArgs, stdout: &mut dyn Write) -> Result<()> {
    let bottle = quantity("--bottle-volume", &args.bottle_volume, Quantity::Volume)?;
    let water = quantity("--water", &args.water, Quantity::Volume)?;
    let ambient = quantity(
        "--ambient-pressure",
        &args.ambient_pressure,
        Quantity::Pressure,
    )?;
    let (p0, gauge) = match (&args.pressure, &args.gauge_pressure) {
        (Some(p), None) => (quantity("--pressure", p, Quantity::Pressure)?, None),
        (None, Some(g)) => {
            let g = quantity("--gauge-pressure", g, Quantity::Pressure)?;
            if !(g.is_finite() && g >= 0.0) {
                bail!("--gauge-pressure = {g} Pa is not allowed: expected a gauge pressure >= 0");
            }
            (ambient + g, Some(g))
        }
        _ => bail!("give exactly one of --pressure (absolute) and --gauge-pressure"),
    };
    let test = ValveTest::new(bottle, water, p0, args.heat_capacity_ratio).map_err(rejected)?;
    let result = match (&args.discharged, &args.pressure_difference) {
        (Some(d), None) => test
            .pressure_difference(quantity("--discharged", d, Quantity::Volume)?)
            .map_err(rejected)?,
        (None, Some(dp)) => test
            .discharged_water(quantity("--pressure-difference", dp, Quantity::Pressure)?)
            .map_err(rejected)?,
        _ => bail!("give exactly one of --discharged and --pressure-difference"),
    };
    let forward = args.discharged.is_some();
    match args.format {
        Format::Text => write!(
            stdout,
            "{}",
            report(&test, &result, bottle, water, p0, gauge, ambient, forward)
        )?,
        Format::Json => {
            let mut e = Ordered::default();
            for (k, v) in [
                ("bottle_volume_m3", bottle),
                ("water_volume_m3", water),
                ("charge_pressure_pa", p0),
                ("ambient_pressure_pa", ambient),
                ("heat_capacity_ratio", args.heat_capacity_ratio),
                ("initial_air_volume_m3", test.initial_air_volume()),
                ("discharged_water_m3", result.discharged_water_m3),
                ("air_volume_m3", result.air_volume_m3),
                ("first_stage_pressure_pa", result.first_stage_pressure_pa),
                ("pressure_difference_pa", result.pressure_difference_pa),
                ("max_pressure_difference_pa", test.max_pressure_difference()),
            ] {
                e.push(k, v);
            }
            serde_json::to_writer_pretty(&mut *stdout, &e)?;
            writeln!(stdout)?;
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn report(
    test: &ValveTest,
    r: &ValveTestResult,
    bottle: f64,
    water: f64,
    p0: f64,
    gauge: Option<f64>,
    ambient: f64,
    forward: bool,
) -> String {
    let ml = |v: f64| format!("{:.2} mL", v * 1e6);
    let pressure = |p: f64| {
        format!(
            "{:.0} Pa absolute ({:.4} atm; {:.2} psi gauge)",
            p,
            p / ATM,
            (p - ambient) / PSI
        )
    };
    let mut out = String::new();
    out += &format!(
        "first stage: bottle {}, water {}, air {} at the charge\n",
        ml(bottle),
        ml(water),
        ml(test.initial_air_volume())
    );
    out += &format!("charge P0:   {}", pressure(p0));
    if let Some(g) = gauge {
        out += &format!(
            ", from {:.2} psi gauge + {:.0} Pa ambient",
            g / PSI,
            ambient
        );
    }
    out += "\n";
    if forward {
        out += &format!("discharged:  {} (given)\n", ml(r.discharged_water_m3));
    } else {
        out += &format!(
            "valve DP:    {:.0} Pa = {:.4} atm = {:.2} psi (given)\n",
            r.pressure_difference_pa,
            r.pressure_difference_pa / ATM,
            r.pressure_difference_pa / PSI
        );
    }
    out += &format!("air at separation: {} = Ψ0 + ΔW\n", ml(r.air_volume_m3));
    out += &format!(
        "first stage at separation, Eq. (13) P1 = P0 (Ψ0/Ψ)^k: {}\n",
        pressure(r.first_stage_pressure_pa)
    );
    if forward {
        out += &format!(
            "valve DP = P0 − P1: {:.0} Pa = {:.4} atm = {:.2} psi\n",
            r.pressure_difference_pa,
            r.pressure_difference_pa / ATM,
            r.pressure_difference_pa / PSI
        );
    } else {
        out += &format!(
            "water let out before the valve opens: {}\n",
            ml(r.discharged_water_m3)
        );
    }
    out += &format!(
        "(the most this test can measure, all the water out: {:.0} Pa = {:.4} atm)\n",
        test.max_pressure_difference(),
        test.max_pressure_difference() / ATM
    );
    out
}
