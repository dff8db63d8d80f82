//! A resolved rocket written back as a rocket file: plain SI numbers, absolute pressures,
//! areas instead of diameters, angles in radians and every default written out (the launch
//! and the wind when they are not the defaults: a vertical pad on the ground, calm air).

use hydrostage::physics::wind::WindProfile;
use hydrostage::studies::{Distribution, Variable};
use hydrostage::Mends;
use hydrostage::{Deploy, Environment, Launcher, Parachute, SimulationSettings, Stage, Wind};

use super::study;
use super::units::Quantity;
use super::LoadedRocket;

/// The resolved rocket as a rocket file in plain SI numbers (gauge pressures made absolute,
/// diameters turned into areas, every default written out). [`parse`](super::parse) accepts
/// it and resolves it to the same values, bit for bit.
pub fn resolved_toml(loaded: &LoadedRocket) -> String {
    let rocket = &loaded.rocket;
    let mut out = String::from(
        "# Resolved by hydrostage: plain SI numbers (Pa absolute, m³, kg, m, m², K, s, m/s;\n\
         # angles as \"… rad\"), every default written out. This is a rocket file as well.\n",
    );
    out += &format!("name = {}\n", quoted(rocket.name()));
    environment(&mut out, &loaded.environment);
    simulation(&mut out, &loaded.settings);
    launcher(&mut out, rocket.launcher());
    for stage in rocket.stages() {
        self::stage(&mut out, stage);
    }
    let header = if rocket.valves().len() == 1 {
        "[check_valve]"
    } else {
        "[[check_valve]]"
    };
    for valve in rocket.valves() {
        out += &format!("\n{header}\n");
        entry(
            &mut out,
            "pressure_difference",
            valve.pressure_difference(),
            "Pa",
        );
    }
    if !loaded.uncertainty.is_empty() {
        out += "\n[uncertainty]                   # SI, as the parameter paths are\n";
        for u in &loaded.uncertainty {
            // An angle's plain number is degrees: its SI values carry their unit.
            let unit = match u.variable {
                Variable::Param(p) if study::quantity(&p) == Quantity::Angle => " rad",
                _ => "",
            };
            out += &format!(
                "{} = {}\n",
                quoted(&u.variable.to_string()),
                quoted(&distribution(&u.distribution, unit))
            );
        }
    }
    out
}

/// A distribution as `[uncertainty]` reads it, SI numbers in their shortest exact form,
/// each followed by `unit` (empty but for angles).
fn distribution(d: &Distribution, unit: &str) -> String {
    match *d {
        Distribution::Normal { mean, sd } => format!("normal({mean:?}{unit}, {sd:?}{unit})"),
        Distribution::Uniform { lo, hi } => format!("uniform({lo:?}{unit}, {hi:?}{unit})"),
        Distribution::TruncatedNormal { mean, sd, lo, hi } => {
            format!("truncated_normal({mean:?}{unit}, {sd:?}{unit}, {lo:?}{unit}, {hi:?}{unit})")
        }
    }
}

fn environment(out: &mut String, env: &Environment) {
    *out += "\n[environment]\n";
    entry(out, "ambient_pressure", env.ambient_pressure, "Pa");
    entry(out, "air_density", env.air_density, "kg/m³");
    entry(out, "water_density", env.water_density, "kg/m³");
    entry(out, "gravity", env.gravity, "m/s²");
    entry(out, "temperature", env.temperature, "K");
    entry(out, "heat_capacity_ratio", env.heat_capacity_ratio, "");
    entry(out, "gas_constant", env.gas_constant, "J/(kg K)");
    wind(out, &env.wind);
}

/// `[environment.wind]`, when the wind is not the default (calm, uniform, given at 10 m).
fn wind(out: &mut String, w: &Wind) {
    if *w == Wind::default() {
        return;
    }
    *out += "\n[environment.wind]\n";
    entry(out, "speed", w.speed, "m/s, at reference_height");
    angle(
        out,
        "direction",
        w.direction,
        "where it blows from, clockwise from north",
    );
    entry(out, "reference_height", w.reference_height, "m");
    *out += &format!("profile = {}\n", quoted(w.profile.as_str()));
    match w.profile {
        WindProfile::Uniform => {}
        WindProfile::Power { exponent } => entry(out, "exponent", exponent, ""),
        WindProfile::Log { roughness_length_m } => {
            entry(out, "roughness_length", roughness_length_m, "m");
        }
    }
}

fn simulation(out: &mut String, s: &SimulationSettings) {
    *out += "\n[simulation]\n";
    *out += &format!("model = {}\n", quoted(s.model.as_str()));
    *out += &format!("integrator = {}\n", quoted(s.integrator.as_str()));
    entry(out, "dt", s.dt, "s, euler only");
    entry(out, "t_max", s.t_max, "s");
    *out += &format!("max_steps = {}\n", s.max_steps);
    // Not set: the model's default, said so (and left unset, so that the file reads back
    // the same).
    let (rtol, atol) = s.tolerances();
    for (key, set, value, unit) in [
        ("rtol", s.rtol, rtol, "dopri5 only"),
        ("atol", s.atol, atol, "dopri5 only, scaled"),
    ] {
        match set {
            Some(v) => entry(out, key, v, unit),
            None => *out += &format!("# {key} not set: the model's default, {value:?}\n"),
        }
    }
    match s.output_interval {
        Some(dt) => entry(out, "output_interval", dt, "s"),
        None => *out += "# output_interval not set: a sample at every step\n",
    }
    match s.polytropic_exponent {
        Some(n) => entry(out, "polytropic_exponent", n, "refined only"),
        None => {
            *out += "# polytropic_exponent not set: environment.heat_capacity_ratio (adiabatic)\n"
        }
    }
    entry(
        out,
        "quasi_steady_time",
        s.quasi_steady_time,
        "s, refined only",
    );
    mends(out, &s.mends);
}

fn mends(out: &mut String, m: &Mends) {
    *out += "\n[simulation.mends]  # refined model only\n";
    for name in Mends::NAMES {
        // Every name in NAMES has a switch; the library's test `names_round_trip` says so.
        if let Some(on) = m.get(name) {
            *out += &format!("{name} = {on}\n");
        }
    }
}

fn stage(out: &mut String, s: &Stage) {
    *out += "\n[[stage]]\n";
    *out += &format!("name = {}\n", quoted(s.name()));
    entry(out, "dry_mass", s.dry_mass(), "kg");
    entry(out, "bottle_volume", s.bottle_volume(), "m³");
    entry(out, "water_volume", s.water_volume(), "m³");
    entry(out, "pressure", s.pressure(), "Pa, absolute");
    entry(out, "inner_area", s.inner_area(), "m²");
    entry(out, "outer_area", s.outer_area(), "m²");
    entry(out, "nozzle_area", s.nozzle_area(), "m²");
    entry(out, "drag_coefficient", s.drag_coefficient(), "");
    entry(
        out,
        "discharge_coefficient",
        s.discharge_coefficient(),
        "refined only",
    );
    entry(out, "neck_length", s.neck_length(), "m, refined only");
    if let Some(p) = s.parachute() {
        parachute(out, p);
    }
}

/// `[launcher]`, when the rocket has a tube or its pad is not the default (a vertical pad on
/// the ground with no rail): the pad's four keys when it is not the default, the tube's keys
/// with a tube (neither: no table).
fn launcher(out: &mut String, l: &Launcher) {
    let d = Launcher::default();
    let pad = [l.elevation, l.azimuth, l.rail_length, l.pad_height]
        != [d.elevation, d.azimuth, d.rail_length, d.pad_height];
    if l.tube.is_none() && !pad {
        return;
    }
    *out += "\n[launcher]\n";
    if pad {
        angle(out, "elevation", l.elevation, "above the horizon");
        angle(out, "azimuth", l.azimuth, "clockwise from north");
        entry(out, "rail_length", l.rail_length, "m");
        entry(
            out,
            "pad_height",
            l.pad_height,
            "m, above the landing plane",
        );
    }
    if let Some(tube) = &l.tube {
        entry(out, "tube_outer_area", tube.outer_area(), "m²");
        entry(out, "tube_length", tube.length(), "m, inside the rocket");
        entry(out, "gas_volume", tube.gas_volume(), "m³, behind the tube");
    }
}

/// `[stage.parachute]`: the sub-table of the `[[stage]]` just written.
fn parachute(out: &mut String, p: &Parachute) {
    let spec = p.spec();
    *out += "\n[stage.parachute]\n";
    entry(out, "drag_coefficient", spec.drag_coefficient, "");
    entry(out, "area", spec.area, "m²");
    *out += &format!("deploy = {}\n", quoted(spec.deploy.as_str()));
    match spec.deploy {
        Deploy::Time { time_s } => entry(out, "time", time_s, "s after lift-off"),
        Deploy::Height { height_m } => entry(out, "height", height_m, "m, on the way down"),
        Deploy::Apogee | Deploy::Separation => {}
    }
    entry(out, "delay", spec.delay, "s");
    entry(out, "inflation_time", spec.inflation_time, "s");
    match spec.max_deploy_speed {
        Some(v) => entry(out, "max_deploy_speed", v, "m/s"),
        None => *out += "# max_deploy_speed not set: no limit\n",
    }
}

/// `key = value  # unit`, with the shortest text that reads back as the same f64.
fn entry(out: &mut String, key: &str, value: f64, unit: &str) {
    let number = if value.is_nan() {
        "nan".to_owned()
    } else {
        // Debug prints the shortest round-trip form, always with a `.` or an exponent,
        // which TOML reads as a float ("inf" and "-inf" are TOML too).
        format!("{value:?}")
    };
    let line = format!("{key} = {number}");
    *out += &if unit.is_empty() {
        format!("{line}\n")
    } else {
        format!("{line:<30}  # {unit}\n")
    };
}

/// `key = "value rad"  # degrees, what`: an angle in radians, written with its unit (a
/// plain number is read as degrees) in the shortest text that reads back as the same f64.
fn angle(out: &mut String, key: &str, value: f64, what: &str) {
    let line = format!("{key} = \"{value:?} rad\"");
    // The comment to 9 decimals, so that 45° shows as 45, not 45.00000000000001.
    let degrees = (value.to_degrees() * 1e9).round() / 1e9;
    *out += &format!("{line:<30}  # {degrees}°, {what}\n");
}

/// A TOML basic string, escaped.
fn quoted(text: &str) -> String {
    toml::Value::String(text.to_owned()).to_string()
}
