//! Units at the edge: what each kind of quantity accepts and its factor to SI.
//!
//! A plain number is SI, except an angle's, which is in degrees (as launch angles and wind
//! directions are given). A string is a number followed by an optional unit, with or without
//! a space: `"810400 Pa"`, `"600mL"`, `"25 C"`, `"45 deg"`. This is the only place where user
//! units are converted; everything after it is SI (Pa, m³, kg, m, m², K, s, kg/m³, m/s²,
//! J/(kg K), m/s, rad).

/// The kind of a value, which decides the units it accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Pa, kPa, bar, atm, psi (SI: Pa). Absolute or gauge is decided by the key, not the unit.
    Pressure,
    /// m3, L, mL, cm3 (SI: m³).
    Volume,
    /// kg, g (SI: kg).
    Mass,
    /// m, cm, mm (SI: m).
    Length,
    /// m2, cm2, mm2 (SI: m²).
    Area,
    /// K, C (SI: K).
    Temperature,
    /// s, ms (SI: s).
    Time,
    /// No unit: a plain number.
    Dimensionless,
    /// kg/m3, g/cm3 (SI: kg/m³).
    Density,
    /// m/s2 (SI: m/s²).
    Acceleration,
    /// J/(kg K) (SI: J/(kg K)): a specific gas constant.
    GasConstant,
    /// m/s, km/h, mph, kn (knots), ft/s (SI: m/s).
    Speed,
    /// deg, °, rad (SI: rad); a plain number is in degrees.
    Angle,
}

/// One unit: SI value = number × `factor` + `offset`.
struct Unit {
    name: &'static str,
    factor: f64,
    offset: f64,
}

const fn unit(name: &'static str, factor: f64) -> Unit {
    Unit {
        name,
        factor,
        offset: 0.0,
    }
}

/// One pound-force per square inch, Pa (exact by the definitions of lbf and inch).
pub const PSI: f64 = 6_894.757_293_168;
/// 0 °C, K.
pub const ZERO_CELSIUS: f64 = 273.15;

const PRESSURE: &[Unit] = &[
    unit("Pa", 1.0),
    unit("kPa", 1e3),
    unit("bar", 1e5),
    unit("atm", hydrostage::ATM),
    unit("psi", PSI),
];
const VOLUME: &[Unit] = &[
    unit("m3", 1.0),
    unit("L", 1e-3),
    unit("mL", 1e-6),
    unit("cm3", 1e-6),
];
const MASS: &[Unit] = &[unit("kg", 1.0), unit("g", 1e-3)];
const LENGTH: &[Unit] = &[unit("m", 1.0), unit("cm", 1e-2), unit("mm", 1e-3)];
const AREA: &[Unit] = &[unit("m2", 1.0), unit("cm2", 1e-4), unit("mm2", 1e-6)];
const TEMPERATURE: &[Unit] = &[
    unit("K", 1.0),
    Unit {
        name: "C",
        factor: 1.0,
        offset: ZERO_CELSIUS,
    },
    Unit {
        name: "°C",
        factor: 1.0,
        offset: ZERO_CELSIUS,
    },
];
const TIME: &[Unit] = &[unit("s", 1.0), unit("ms", 1e-3)];
const DENSITY: &[Unit] = &[unit("kg/m3", 1.0), unit("g/cm3", 1e3)];
const ACCELERATION: &[Unit] = &[unit("m/s2", 1.0)];
const GAS_CONSTANT: &[Unit] = &[unit("J/(kg K)", 1.0), unit("J/kg/K", 1.0)];
/// One degree, rad: the factor `f64::to_radians` multiplies by.
pub const DEGREE: f64 = std::f64::consts::PI / 180.0;

/// The international mile (1609.344 m), the nautical mile (1852 m) and the foot
/// (0.3048 m), each per its time: exact by their definitions.
const SPEED: &[Unit] = &[
    unit("m/s", 1.0),
    unit("km/h", 1000.0 / 3600.0),
    unit("mph", 1609.344 / 3600.0),
    unit("kn", 1852.0 / 3600.0),
    unit("knots", 1852.0 / 3600.0),
    unit("ft/s", 0.3048),
];
const ANGLE: &[Unit] = &[unit("deg", DEGREE), unit("°", DEGREE), unit("rad", 1.0)];

impl Quantity {
    /// Every kind, for looking up which kind a misplaced unit belongs to.
    pub const ALL: [Quantity; 13] = [
        Self::Pressure,
        Self::Volume,
        Self::Mass,
        Self::Length,
        Self::Area,
        Self::Temperature,
        Self::Time,
        Self::Dimensionless,
        Self::Density,
        Self::Acceleration,
        Self::GasConstant,
        Self::Speed,
        Self::Angle,
    ];

    /// The kind's name in messages: "pressure", "volume", ...
    pub fn name(self) -> &'static str {
        match self {
            Self::Pressure => "pressure",
            Self::Volume => "volume",
            Self::Mass => "mass",
            Self::Length => "length",
            Self::Area => "area",
            Self::Temperature => "temperature",
            Self::Time => "time",
            Self::Dimensionless => "plain number",
            Self::Density => "density",
            Self::Acceleration => "acceleration",
            Self::GasConstant => "specific gas constant",
            Self::Speed => "speed",
            Self::Angle => "angle",
        }
    }

    /// The SI unit of the kind ("" for a plain number): what a plain number is read in,
    /// except for an angle (see [`plain_unit`](Self::plain_unit)).
    pub fn si_unit(self) -> &'static str {
        match self {
            Self::Pressure => "Pa",
            Self::Volume => "m³",
            Self::Mass => "kg",
            Self::Length => "m",
            Self::Area => "m²",
            Self::Temperature => "K",
            Self::Time => "s",
            Self::Dimensionless => "",
            Self::Density => "kg/m³",
            Self::Acceleration => "m/s²",
            Self::GasConstant => "J/(kg K)",
            Self::Speed => "m/s",
            Self::Angle => "rad",
        }
    }

    /// What a plain number of this kind is in, for messages: the SI unit, or degrees for an
    /// angle.
    pub fn plain_unit(self) -> &'static str {
        match self {
            Self::Angle => "degrees",
            other => other.si_unit(),
        }
    }

    /// A plain number of this kind in SI: as it is, or from degrees for an angle.
    pub fn plain(self, number: f64) -> f64 {
        match self {
            Self::Angle => number * DEGREE,
            _ => number,
        }
    }

    fn example(self) -> &'static str {
        match self {
            Self::Pressure => "\"8 atm\"",
            Self::Volume => "\"600 mL\"",
            Self::Mass => "\"195 g\"",
            Self::Length => "\"21.6 mm\"",
            Self::Area => "\"280 mm2\"",
            Self::Temperature => "\"25 C\"",
            Self::Time => "\"0.5 ms\"",
            Self::Dimensionless => "0.55",
            Self::Density => "\"0.997 g/cm3\"",
            Self::Acceleration => "\"9.81 m/s2\"",
            Self::GasConstant => "\"287.05 J/(kg K)\"",
            Self::Speed => "\"20 m/s\"",
            Self::Angle => "\"45 deg\"",
        }
    }

    fn units(self) -> &'static [Unit] {
        match self {
            Self::Pressure => PRESSURE,
            Self::Volume => VOLUME,
            Self::Mass => MASS,
            Self::Length => LENGTH,
            Self::Area => AREA,
            Self::Temperature => TEMPERATURE,
            Self::Time => TIME,
            Self::Dimensionless => &[],
            Self::Density => DENSITY,
            Self::Acceleration => ACCELERATION,
            Self::GasConstant => GAS_CONSTANT,
            Self::Speed => SPEED,
            Self::Angle => ANGLE,
        }
    }

    /// What a value of this kind may be written as, for error messages, e.g.
    /// `a mass: a number in kg, or a string with a unit such as "195 g" (units: kg, g)`.
    pub fn accepted(self) -> String {
        if self == Self::Dimensionless {
            return "a plain number without a unit, such as 0.55".into();
        }
        let names: Vec<&str> = self.units().iter().map(|u| u.name).collect();
        format!(
            "{} {}: a number in {}, or a string with a unit such as {} (units: {})",
            if matches!(self, Self::Area | Self::Acceleration | Self::Angle) {
                "an"
            } else {
                "a"
            },
            self.name(),
            self.plain_unit(),
            self.example(),
            names.join(", ")
        )
    }

    /// The unit called `name` (already through [`normalize_unit`]) in this kind: the exact
    /// spelling first, then ignoring case where that leaves only one candidate ("ml" is mL,
    /// "KPA" is kPa).
    fn find(self, name: &str) -> Option<&'static Unit> {
        let units = self.units();
        if let Some(u) = units.iter().find(|u| normalize_unit(u.name) == name) {
            return Some(u);
        }
        let mut folded = units
            .iter()
            .filter(|u| normalize_unit(u.name).eq_ignore_ascii_case(name));
        match (folded.next(), folded.next()) {
            (Some(u), None) => Some(u),
            _ => None,
        }
    }
}

/// Reads `text` as a quantity of `kind` and returns it in SI units.
///
/// `text` is a number with an optional unit after it, with or without a space
/// (`"90 psi"`, `"2.5L"`, `"1e-3 m3"`); without a unit the number is SI, or degrees for an
/// angle ([`Quantity::plain`]). Temperatures in C are shifted to K. Pressures are converted as given: whether they are gauge or absolute
/// is the caller's business.
///
/// # Errors
/// A message (without a key name) when `text` does not start with a number, the unit is
/// unknown, or the unit belongs to another kind; it says what is accepted.
pub fn parse_quantity(text: &str, kind: Quantity) -> Result<f64, String> {
    let trimmed = text.trim();
    let Some((number, rest)) = split_number(trimmed) else {
        return Err(format!(
            "\"{trimmed}\" does not start with a number; expected {}",
            kind.accepted()
        ));
    };
    let rest = rest.trim();
    let unit_name = normalize_unit(rest);
    if unit_name.is_empty() {
        return Ok(kind.plain(number));
    }
    if let Some(u) = kind.find(&unit_name) {
        return Ok(number * u.factor + u.offset);
    }
    match Quantity::ALL.iter().find(|k| k.find(&unit_name).is_some()) {
        Some(other) => Err(format!(
            "`{rest}` is a unit of {}; expected {}",
            other.name(),
            kind.accepted()
        )),
        None => Err(format!(
            "unknown unit `{rest}`; expected {}",
            kind.accepted()
        )),
    }
}

/// Drops spaces, `^` and multiplication signs (`·`, `*`) and turns superscript digits into
/// plain ones: "m/s^2", "m³", "kg / m3" and "J/(kg·K)" become "m/s2", "m3", "kg/m3" and
/// "J/(kgK)".
fn normalize_unit(unit: &str) -> String {
    unit.chars()
        .filter(|c| !c.is_whitespace() && !matches!(c, '^' | '·' | '*'))
        .map(|c| match c {
            '²' => '2',
            '³' => '3',
            c => c,
        })
        .collect()
}

/// Splits a leading decimal number (sign, digits with optional `_` separators, fraction,
/// exponent) from the rest of `text`.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let bytes = text.as_bytes();
    let mut end = 0;
    let mut digits = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        end += 1;
    }
    let mut seen_point = false;
    while let Some(&b) = bytes.get(end) {
        match b {
            b'0'..=b'9' => digits += 1,
            b'_' if digits > 0 => {}
            b'.' if !seen_point => seen_point = true,
            _ => break,
        }
        end += 1;
    }
    if digits == 0 {
        return None;
    }
    // An exponent only when digits follow it, so that a unit starting with `e` stays a unit.
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut exp = end + 1;
        if matches!(bytes.get(exp), Some(b'+' | b'-')) {
            exp += 1;
        }
        if bytes.get(exp).is_some_and(u8::is_ascii_digit) {
            while bytes.get(exp).is_some_and(u8::is_ascii_digit) {
                exp += 1;
            }
            end = exp;
        }
    }
    // `end` only ever advanced over ASCII bytes, so it is a char boundary.
    let (number, rest) = text.split_at(end);
    let number: String = number.chars().filter(|&c| c != '_').collect();
    number.parse::<f64>().ok().map(|n| (n, rest))
}

#[cfg(test)]
mod tests {
    use super::*;
    use Quantity::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    fn q(text: &str, kind: Quantity) -> f64 {
        parse_quantity(text, kind).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    #[test]
    fn every_pressure_unit() {
        assert_eq!(q("810400 Pa", Pressure), 810_400.0);
        assert_eq!(q("810.4 kPa", Pressure), 810_400.0);
        assert_eq!(q("1 bar", Pressure), 1e5);
        assert_eq!(q("1 atm", Pressure), 101_325.0);
        assert!(close(q("3.75 atm", Pressure), 379_968.75));
        assert!(close(q("90 psi", Pressure), 620_528.156_385_12));
        assert!((q("90 psi", Pressure) - 620_528.2).abs() < 0.05);
        assert!(close(q("1 psi", Pressure), 6_894.757_293_168));
    }

    #[test]
    fn every_volume_unit() {
        assert_eq!(q("0.0025 m3", Volume), 0.0025);
        assert!(close(q("2.5 L", Volume), 0.0025));
        assert!(close(q("600 mL", Volume), 0.0006));
        assert!(close(q("600 cm3", Volume), 0.0006));
        assert!(close(q("600 ml", Volume), 0.0006));
        assert!(close(q("2.5 l", Volume), 0.0025));
        assert!(close(q("600 cm³", Volume), 0.0006));
    }

    #[test]
    fn every_mass_length_area_unit() {
        assert_eq!(q("0.195 kg", Mass), 0.195);
        assert!(close(q("195 g", Mass), 0.195));
        assert!(close(q("195 G", Mass), 0.195));
        assert_eq!(q("2 m", Length), 2.0);
        assert!(close(q("10 cm", Length), 0.1));
        assert!(close(q("21.6 mm", Length), 0.0216));
        assert_eq!(q("0.00567 m2", Area), 0.00567);
        assert!(close(q("56.7 cm2", Area), 0.00567));
        assert!(close(q("280 mm2", Area), 0.00028));
        assert!(close(q("280 mm²", Area), 0.00028));
    }

    #[test]
    fn every_temperature_time_density_acceleration_unit() {
        assert_eq!(q("298.15 K", Temperature), 298.15);
        assert!(close(q("25 C", Temperature), 298.15));
        assert!(close(q("25 °C", Temperature), 298.15));
        assert!(close(q("-10 C", Temperature), 263.15));
        assert!(close(q("25 c", Temperature), 298.15));
        assert_eq!(q("0.5 s", Time), 0.5);
        assert!(close(q("0.5 ms", Time), 0.0005));
        assert_eq!(q("997 kg/m3", Density), 997.0);
        assert!(close(q("0.997 g/cm3", Density), 997.0));
        assert!(close(q("1.1839 kg / m^3", Density), 1.1839));
        assert_eq!(q("9.81 m/s2", Acceleration), 9.81);
        assert_eq!(q("9.81 m/s^2", Acceleration), 9.81);
        assert_eq!(q("20 m/s", Speed), 20.0);
        assert!((q("72 km/h", Speed) - 20.0).abs() < 1e-12);
        assert_eq!(q("1.77 cm^2", Area), 1.77 * 1e-4);
        assert_eq!(q("0.55", Dimensionless), 0.55);
        assert_eq!(q("287.05 J/(kg K)", GasConstant), 287.05);
        assert_eq!(q("287.05 J/(kg·K)", GasConstant), 287.05);
        assert_eq!(q("287.05J/(kg*K)", GasConstant), 287.05);
        assert_eq!(q("296.8 J/kg/K", GasConstant), 296.8);
        assert_eq!(q("287.05 j/(KG k)", GasConstant), 287.05);
        assert_eq!(q("287.05", GasConstant), 287.05);
        let e = parse_quantity("287 J/kg", GasConstant).unwrap_err();
        assert!(e.contains("unknown unit `J/kg`"), "{e}");
        assert!(e.contains("J/(kg K)"), "{e}");
        let e = parse_quantity("287 J/(kg K)", Dimensionless).unwrap_err();
        assert!(e.contains("unit of specific gas constant"), "{e}");
    }

    #[test]
    fn every_speed_and_angle_unit() {
        // Speeds: the mile is 1609.344 m, the nautical mile 1852 m, the foot 0.3048 m
        // (exact by definition); 10 mph = 4.4704 m/s, 10 kn = 5.144 m/s.
        assert_eq!(q("3 m/s", Speed), 3.0);
        assert!(close(q("36 km/h", Speed), 10.0));
        assert!(close(q("10 mph", Speed), 4.4704));
        assert!(close(q("10 kn", Speed), 18520.0 / 3600.0));
        assert!(close(q("10 knots", Speed), 18520.0 / 3600.0));
        assert!(close(q("10 ft/s", Speed), 3.048));
        assert!(close(q("10 MPH", Speed), 4.4704));
        // Angles: degrees by `f64::to_radians`'s factor, so 45 deg is π/4 and 90 deg π/2
        // exactly; a plain number is degrees, in text or not.
        assert_eq!(q("45 deg", Angle), std::f64::consts::FRAC_PI_4);
        assert_eq!(q("90deg", Angle), std::f64::consts::FRAC_PI_2);
        assert_eq!(q("90 °", Angle), std::f64::consts::FRAC_PI_2);
        assert_eq!(q("90°", Angle), std::f64::consts::FRAC_PI_2);
        assert_eq!(q("270 DEG", Angle), 270.0_f64.to_radians());
        assert_eq!(q("0.5 rad", Angle), 0.5);
        assert_eq!(q("30", Angle), 30.0_f64.to_radians());
        assert!((q("30 deg", Angle) - std::f64::consts::FRAC_PI_6).abs() < 1e-15);
        assert_eq!(Angle.plain(180.0), std::f64::consts::PI);
        assert_eq!(Length.plain(180.0), 180.0);
        let e = parse_quantity("45 °C", Angle).unwrap_err();
        assert!(e.contains("unit of temperature"), "{e}");
        assert!(e.contains("a number in degrees"), "{e}");
        assert!(e.contains("deg, °, rad"), "{e}");
        let e = parse_quantity("45 grad", Angle).unwrap_err();
        assert!(e.contains("unknown unit `grad`"), "{e}");
        let e = parse_quantity("3 kn", Length).unwrap_err();
        assert!(e.contains("unit of speed"), "{e}");
    }

    #[test]
    fn spacing_case_and_number_forms() {
        assert_eq!(q("810400Pa", Pressure), 810_400.0);
        assert_eq!(q("  810400   Pa ", Pressure), 810_400.0);
        assert_eq!(q("810_400 pa", Pressure), 810_400.0);
        assert_eq!(q("810.4 KPA", Pressure), 810_400.0);
        assert_eq!(q("8.104e5 Pa", Pressure), 810_400.0);
        assert_eq!(q("8.104E+5", Pressure), 810_400.0);
        assert!(close(q(".5 L", Volume), 0.0005));
        assert!(close(q("+5. mm", Length), 0.005));
        assert_eq!(q("-3 Pa", Pressure), -3.0);
        // No unit: SI.
        assert_eq!(q("101325", Pressure), 101_325.0);
        assert_eq!(q("300", Temperature), 300.0);
    }

    #[test]
    fn wrong_kind_unknown_unit_and_no_number() {
        let e = parse_quantity("3 L", Mass).unwrap_err();
        assert!(e.contains("`L` is a unit of volume"), "{e}");
        assert!(e.contains("kg, g"), "{e}");
        let e = parse_quantity("3 lb", Mass).unwrap_err();
        assert!(e.contains("unknown unit `lb`"), "{e}");
        let e = parse_quantity("1 Pa", Dimensionless).unwrap_err();
        assert!(e.contains("unit of pressure"), "{e}");
        assert!(e.contains("without a unit"), "{e}");
        for bad in ["", "Pa", "abc", "-", ".", "e5 Pa", "inf", "NaN"] {
            let e = parse_quantity(bad, Pressure).unwrap_err();
            assert!(e.contains("does not start with a number"), "{bad}: {e}");
        }
        let e = parse_quantity("2.5e L", Volume).unwrap_err();
        assert!(e.contains("unknown unit `e L`"), "{e}");
        let e = parse_quantity("1.2.3 m", Length).unwrap_err();
        assert!(e.contains("unknown unit `.3 m`"), "{e}");
        assert!(parse_quantity("8 atm atm", Pressure).is_err());
        assert!(parse_quantity("8 MPa", Pressure).is_err());
    }

    #[test]
    fn every_kind_describes_itself() {
        for kind in Quantity::ALL {
            let accepted = kind.accepted();
            assert!(accepted.contains(kind.si_unit()), "{accepted}");
            for u in kind.units() {
                // Every listed unit reads back as itself at a factor of 1 from `1 unit`.
                let text = format!("1 {}", u.name);
                assert_eq!(parse_quantity(&text, kind), Ok(u.factor + u.offset));
                assert!(accepted.contains(u.name), "{accepted}");
                // A unit name belongs to one kind only, so "a unit of X" is unambiguous.
                for other in Quantity::ALL.iter().filter(|&&o| o != kind) {
                    assert!(
                        other.find(&normalize_unit(u.name)).is_none(),
                        "{} in {other:?}",
                        u.name
                    );
                }
            }
        }
    }
}
