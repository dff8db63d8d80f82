//! Study inputs written as text, shared by the front ends: a value of a parameter path with
//! its unit (`stage.1.water_volume` = `"400 mL"`), and a distribution of one
//! (`normal(600 mL, 5 mL)`). The rocket file's `[uncertainty]` table and the CLI's
//! `--param`, `--vary` flags read them here, so that they accept the same units with the
//! same messages as the rest of the rocket file (see `docs/rocket-file.md`).

use hydrostage::studies::{Distribution, ParamPath};

use crate::error::number;
use crate::units::{parse_quantity, Quantity};

/// The kind of quantity a path holds, which decides the units its values accept.
pub fn quantity(path: &ParamPath) -> Quantity {
    match path.unit() {
        "Pa" => Quantity::Pressure,
        "m³" => Quantity::Volume,
        "kg" => Quantity::Mass,
        "m" => Quantity::Length,
        "m²" => Quantity::Area,
        "K" => Quantity::Temperature,
        "s" => Quantity::Time,
        "kg/m³" => Quantity::Density,
        "m/s²" => Quantity::Acceleration,
        "J/(kg K)" => Quantity::GasConstant,
        "m/s" => Quantity::Speed,
        "rad" => Quantity::Angle,
        _ => Quantity::Dimensionless,
    }
}

/// `text` as a value of `path`, in SI: a plain number is SI (an angle's is degrees, as in
/// the rocket file), or a number with a unit of the path's kind (`"400mL"`, `"8 atm"`,
/// `"45 deg"`). Pressures are absolute, as the path's are.
///
/// # Errors
/// A message naming the path and the text, and saying what is accepted.
pub fn value(path: &ParamPath, text: &str) -> Result<f64, String> {
    si(path, text).map_err(|e| format!("{path}: {e}"))
}

/// `text` in SI, with units' messages unprefixed.
fn si(path: &ParamPath, text: &str) -> Result<f64, String> {
    parse_quantity(text, quantity(path))
}

/// A spread of `path` (a standard deviation): as [`value`], but a unit with an offset (°C)
/// counts as a difference, so `1 C` is 1 K, not 274.15 K.
///
/// # Errors
/// As [`value`].
pub fn spread(path: &ParamPath, text: &str) -> Result<f64, String> {
    spread_si(path, text).map_err(|e| format!("{path}: {e}"))
}

fn spread_si(path: &ParamPath, text: &str) -> Result<f64, String> {
    let v = si(path, text)?;
    let trimmed = text.trim();
    let number_len = trimmed
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E')))
        .unwrap_or(trimmed.len());
    let zero = format!("0{}", &trimmed[number_len..]);
    Ok(v - si(path, &zero)?)
}

/// The distributions [`distribution`] reads, for messages.
pub const DISTRIBUTIONS: &str = "normal(MEAN, SD), uniform(LO, HI) or \
     truncated_normal(MEAN, SD, LO, HI); each value a number in SI or with a unit \
     (normal(600 mL, 5 mL)); MEAN, LO or HI may be `nominal`, the rocket's own value";

/// Reads a distribution of `path` written as `normal(MEAN, SD)`, `uniform(LO, HI)` or
/// `truncated_normal(MEAN, SD, LO, HI)`, each argument a value of the path with or without
/// a unit, or `nominal` for `nominal` (the rocket's own value, SI; or why it has none, as
/// for `stage.*.dry_mass` when the stages differ, an error only if `nominal` is used). The
/// result is validated.
///
/// # Errors
/// A message naming the path and what was written, and saying what is accepted: an unknown
/// name, the wrong number of arguments, a bad value, or numbers the distribution refuses
/// (a negative SD, `hi` below `lo`, ...).
pub fn distribution(
    path: &ParamPath,
    text: &str,
    nominal: Result<f64, String>,
) -> Result<Distribution, String> {
    let bad = |why: String| {
        format!(
            "{path}: \"{}\": {why}; expected {DISTRIBUTIONS}",
            text.trim()
        )
    };
    let trimmed = text.trim();
    let Some((name, rest)) = trimmed.split_once('(') else {
        return Err(bad("not a distribution".into()));
    };
    let Some(inside) = rest.trim_end().strip_suffix(')') else {
        return Err(bad("missing the closing `)`".into()));
    };
    let args: Vec<&str> = inside.split(',').map(str::trim).collect();
    let name = name.trim().to_ascii_lowercase().replace('-', "_");
    let arity = match name.as_str() {
        "normal" | "uniform" => 2,
        "truncated_normal" | "truncnormal" => 4,
        _ => return Err(bad(format!("unknown distribution `{}`", name))),
    };
    if args.len() != arity || args.iter().any(|a| a.is_empty()) {
        return Err(bad(format!(
            "`{name}` takes {arity} values, got `{}`",
            inside.trim()
        )));
    }
    let at = |i: usize| -> Result<f64, String> {
        if args[i].eq_ignore_ascii_case("nominal") {
            nominal
                .clone()
                .map_err(|e| bad(format!("`nominal` has no value: {e}")))
        } else {
            si(path, args[i]).map_err(&bad)
        }
    };
    let sd = |i: usize| -> Result<f64, String> { spread_si(path, args[i]).map_err(&bad) };
    let d = match arity {
        2 if name == "normal" => Distribution::Normal {
            mean: at(0)?,
            sd: sd(1)?,
        },
        2 => Distribution::Uniform {
            lo: at(0)?,
            hi: at(1)?,
        },
        _ => Distribution::TruncatedNormal {
            mean: at(0)?,
            sd: sd(1)?,
            lo: at(2)?,
            hi: at(3)?,
        },
    };
    d.validated().map_err(|e| {
        bad(format!(
            "{} = {} (SI) is not allowed: expected {}",
            e.field.trim_start_matches("distribution."),
            number(e.value),
            e.allowed
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> ParamPath {
        ParamPath::parse(s).unwrap()
    }

    #[test]
    fn values_take_the_paths_units() {
        // 400 mL = 400 × 1e-6 m³; 8 atm = 8 × 101 325 Pa (the factors of units.rs, so the
        // same floating-point products).
        assert_eq!(
            value(&p("stage.1.water_volume"), "400mL").unwrap(),
            400.0 * 1e-6
        );
        assert_eq!(value(&p("stage.*.pressure"), "8 atm").unwrap(), 810_600.0);
        assert_eq!(value(&p("stage.2.dry_mass"), "0.174").unwrap(), 0.174);
        assert_eq!(value(&p("simulation.dt"), "0.5 ms").unwrap(), 0.5 * 1e-3);
        let e = value(&p("stage.1.water_volume"), "3 psi").unwrap_err();
        assert!(
            e.starts_with("stage.1.water_volume") && e.contains("pressure"),
            "{e}"
        );
        assert!(e.contains("mL"), "{e}");
    }

    #[test]
    fn angle_and_wind_paths_take_angles_and_speeds() {
        // 30° is π/6: `f64::to_radians`'s factor π/180 times 30 is within an ulp of it.
        let elevation = p("launcher.elevation");
        let v = value(&elevation, "30 deg").unwrap();
        assert!((v - std::f64::consts::FRAC_PI_6).abs() < 1e-15, "{v}");
        assert_eq!(value(&elevation, "30deg").unwrap(), v);
        assert_eq!(
            value(&elevation, "30").unwrap(),
            v,
            "a plain number is degrees"
        );
        assert_eq!(value(&elevation, "0.5 rad").unwrap(), 0.5);
        assert_eq!(
            value(&p("launcher.azimuth"), "90°").unwrap(),
            std::f64::consts::FRAC_PI_2
        );
        assert_eq!(
            value(&p("environment.wind.direction"), "270 deg").unwrap(),
            270.0_f64.to_radians()
        );
        assert_eq!(value(&p("launcher.rail_length"), "50 cm").unwrap(), 0.5);
        assert_eq!(value(&p("launcher.pad_height"), "0.25").unwrap(), 0.25);
        assert_eq!(value(&p("environment.wind.speed"), "5").unwrap(), 5.0);
        assert!((value(&p("environment.wind.speed"), "36 km/h").unwrap() - 10.0).abs() < 1e-12);
        assert_eq!(
            value(&p("environment.wind.reference_height"), "10 m").unwrap(),
            10.0
        );
        assert_eq!(value(&p("environment.wind.exponent"), "0.2").unwrap(), 0.2);
        assert_eq!(
            value(&p("environment.wind.roughness_length"), "3 cm").unwrap(),
            0.03
        );
        let e = value(&elevation, "30 m").unwrap_err();
        assert!(e.starts_with("launcher.elevation: "), "{e}");
        assert!(
            e.contains("unit of length") && e.contains("deg, °, rad"),
            "{e}"
        );
        let e = value(&p("environment.wind.speed"), "3 m").unwrap_err();
        assert!(e.contains("unit of length") && e.contains("knots"), "{e}");
        // A spread of an angle in degrees: 5° either way.
        assert_eq!(
            spread(&p("environment.wind.direction"), "5 deg").unwrap(),
            5.0_f64.to_radians()
        );
        assert_eq!(
            distribution(
                &p("environment.wind.direction"),
                "normal(270 deg, 10)",
                Ok(0.0)
            )
            .unwrap(),
            Distribution::Normal {
                mean: 270.0_f64.to_radians(),
                sd: 10.0_f64.to_radians()
            }
        );
    }

    #[test]
    fn spreads_of_temperatures_are_differences() {
        assert_eq!(spread(&p("environment.temperature"), "2 C").unwrap(), 2.0);
        assert_eq!(spread(&p("environment.temperature"), "2").unwrap(), 2.0);
        assert_eq!(
            spread(&p("stage.1.water_volume"), "5 mL").unwrap(),
            5.0 * 1e-6
        );
    }

    #[test]
    fn distributions_read_with_units_and_nominal() {
        let w = p("stage.1.water_volume");
        assert_eq!(
            distribution(&w, "normal(600 mL, 5 mL)", Ok(0.0)).unwrap(),
            Distribution::Normal {
                mean: 600.0 * 1e-6,
                sd: 5.0 * 1e-6
            }
        );
        assert_eq!(
            distribution(&w, " uniform( nominal , 0.0007 )", Ok(6e-4)).unwrap(),
            Distribution::Uniform { lo: 6e-4, hi: 7e-4 }
        );
        assert_eq!(
            distribution(&w, "truncated_normal(nominal, 5mL, 590mL, 610mL)", Ok(6e-4)).unwrap(),
            Distribution::TruncatedNormal {
                mean: 6e-4,
                sd: 5.0 * 1e-6,
                lo: 590.0 * 1e-6,
                hi: 610.0 * 1e-6
            }
        );
    }

    #[test]
    fn bad_distributions_name_the_path_the_text_and_what_is_allowed() {
        let w = p("stage.1.water_volume");
        for (text, needle) in [
            ("gauss(1, 2)", "unknown distribution `gauss`"),
            ("normal(1)", "`normal` takes 2 values"),
            ("normal(1, 2", "closing"),
            ("600 mL", "not a distribution"),
            ("normal(600 mL, -5 mL)", "sd = -0.00000499"),
            ("uniform(2 L, 1 L)", "hi = 0.001 (SI) is not allowed"),
            ("normal(600 psi, 1 mL)", "unit of pressure"),
        ] {
            let e = distribution(&w, text, Ok(6e-4)).unwrap_err();
            assert!(e.starts_with("stage.1.water_volume: "), "{e}");
            assert!(e.contains(needle), "{text}: {e}");
            assert!(e.contains("truncated_normal(MEAN, SD, LO, HI)"), "{e}");
        }
    }
}
