//! Rocket files built from the real key vocabulary (`docs/rocket-file.md`, `src/raw.rs`),
//! mostly with values a rocket accepts and some with values that break a rule: extreme
//! numbers, the wrong type, units with junk, huge strings, deep nesting; 0 to 20 stages, a
//! check-valve count that may not fit them, optional `[launcher]` (its pad and its tube),
//! `[environment.wind]` (with a profile and the key that goes with it, or not) and
//! `[stage.parachute]` tables (with deployment rules and the keys that go with them, or
//! not), duplicated tables,
//! keys that do not exist, and sections in any order.

use proptest::prelude::*;
use proptest::sample::select;

/// The kind of a key's value, which decides what valid and what wild values look like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Pressure,
    Volume,
    Mass,
    Length,
    Area,
    Temperature,
    Time,
    Plain,
    Density,
    Acceleration,
    GasConstant,
    Speed,
    /// In degrees (a plain number's unit), as the range of its key is given.
    Angle,
    Deploy,
    Text,
    Model,
    Integrator,
    Count,
    Switch,
}

/// The units of each kind as `(name, SI per unit)`; the first is SI itself. Temperatures in
/// C are written from K by the caller.
fn units(kind: Kind) -> &'static [(&'static str, f64)] {
    match kind {
        Kind::Pressure => &[
            ("Pa", 1.0),
            ("kPa", 1e3),
            ("bar", 1e5),
            ("atm", 101_325.0),
            ("psi", 6_894.757_293_168),
        ],
        Kind::Volume => &[("m3", 1.0), ("L", 1e-3), ("mL", 1e-6), ("cm3", 1e-6)],
        Kind::Mass => &[("kg", 1.0), ("g", 1e-3)],
        Kind::Length => &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3)],
        Kind::Area => &[("m2", 1.0), ("cm2", 1e-4), ("mm2", 1e-6)],
        Kind::Temperature => &[("K", 1.0)],
        Kind::Time => &[("s", 1.0), ("ms", 1e-3)],
        Kind::Density => &[("kg/m3", 1.0), ("g/cm3", 1e3)],
        Kind::Acceleration => &[("m/s2", 1.0)],
        Kind::GasConstant => &[("J/(kg K)", 1.0), ("J/kg/K", 1.0)],
        Kind::Speed => &[
            ("m/s", 1.0),
            ("km/h", 1.0 / 3.6),
            ("mph", 0.44704),
            ("kn", 1852.0 / 3600.0),
            ("knots", 1852.0 / 3600.0),
            ("ft/s", 0.3048),
        ],
        // The key's range is in degrees, a plain number's unit.
        Kind::Angle => &[
            ("deg", 1.0),
            ("°", 1.0),
            ("rad", 180.0 / std::f64::consts::PI),
        ],
        _ => &[],
    }
}

/// Every unit name the reader knows, of any kind, and spellings it reads leniently.
const ALL_UNITS: &[&str] = &[
    "Pa",
    "kPa",
    "bar",
    "atm",
    "psi",
    "m3",
    "L",
    "mL",
    "cm3",
    "kg",
    "g",
    "m",
    "cm",
    "mm",
    "m2",
    "cm2",
    "mm2",
    "K",
    "C",
    "°C",
    "s",
    "ms",
    "kg/m3",
    "g/cm3",
    "m/s2",
    "J/(kg K)",
    "J/kg/K",
    "m/s",
    "km/h",
    "mph",
    "kn",
    "knots",
    "ft/s",
    "deg",
    "°",
    "rad",
    "ml",
    "KPA",
    "m^3",
    "m³",
    "mm²",
    "kg / m^3",
    "J/(kg·K)",
    "m/s^2",
    "",
];

/// One key: its name, its kind and the range of valid SI values it takes.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    pub name: &'static str,
    pub kind: Kind,
    pub lo: f64,
    pub hi: f64,
}

const fn key(name: &'static str, kind: Kind, lo: f64, hi: f64) -> Key {
    Key { name, kind, lo, hi }
}

/// A field of a table: one key, or two ways to write the same thing (exactly one expected).
#[derive(Debug, Clone, Copy)]
pub enum Field {
    One(Key),
    Either(Key, Key),
}

pub const ENVIRONMENT: &[Field] = &[
    Field::One(key("ambient_pressure", Kind::Pressure, 9e4, 1.1e5)),
    Field::One(key("air_density", Kind::Density, 1.0, 1.3)),
    Field::One(key("water_density", Kind::Density, 990.0, 1010.0)),
    Field::One(key("gravity", Kind::Acceleration, 9.7, 9.9)),
    Field::One(key("temperature", Kind::Temperature, 270.0, 310.0)),
    Field::One(key("heat_capacity_ratio", Kind::Plain, 1.3, 1.4)),
    Field::One(key("gas_constant", Kind::GasConstant, 280.0, 300.0)),
];

pub const SIMULATION: &[Field] = &[
    Field::One(key("model", Kind::Model, 0.0, 0.0)),
    Field::One(key("integrator", Kind::Integrator, 0.0, 0.0)),
    Field::One(key("dt", Kind::Time, 2e-4, 2e-3)),
    Field::One(key("t_max", Kind::Time, 10.0, 60.0)),
    Field::One(key("max_steps", Kind::Count, 1e6, 1e7)),
    Field::One(key("rtol", Kind::Plain, 1e-8, 1e-4)),
    Field::One(key("atol", Kind::Plain, 1e-8, 1e-4)),
    Field::One(key("output_interval", Kind::Time, 1e-3, 0.1)),
    Field::One(key("polytropic_exponent", Kind::Plain, 1.0, 1.3)),
    Field::One(key("quasi_steady_time", Kind::Time, 0.0, 2e-3)),
];

pub const MENDS: &[&str] = &[
    "no_jet_pressure_thrust",
    "unsteady_outflow",
    "discharge_coefficient",
    "polytropic_gas",
    "compressible_air_phase",
    "air_mass",
    "exact_separation",
];

pub const STAGE: &[Field] = &[
    Field::One(key("name", Kind::Text, 0.0, 0.0)),
    Field::One(key("dry_mass", Kind::Mass, 0.1, 0.3)),
    Field::One(key("bottle_volume", Kind::Volume, 2e-3, 3e-3)),
    Field::One(key("water_volume", Kind::Volume, 1e-4, 8e-4)),
    Field::Either(
        key("pressure", Kind::Pressure, 4e5, 9e5),
        key("gauge_pressure", Kind::Pressure, 3e5, 8e5),
    ),
    Field::Either(
        key("inner_area", Kind::Area, 5e-3, 6e-3),
        key("inner_diameter", Kind::Length, 0.08, 0.087),
    ),
    Field::Either(
        key("outer_area", Kind::Area, 6e-3, 7e-3),
        key("outer_diameter", Kind::Length, 0.088, 0.094),
    ),
    Field::Either(
        key("nozzle_area", Kind::Area, 1e-5, 3e-4),
        key("nozzle_diameter", Kind::Length, 4e-3, 0.02),
    ),
    Field::One(key("drag_coefficient", Kind::Plain, 0.3, 0.7)),
    Field::One(key("discharge_coefficient", Kind::Plain, 0.8, 1.0)),
    Field::One(key("neck_length", Kind::Length, 0.0, 0.05)),
];

pub const VALVE: Key = key("pressure_difference", Kind::Pressure, 1e5, 3e5);

/// `[launcher]`: the pad, and a tube narrower than the narrowest nozzle of [`STAGE`]
/// (1e-5 m²).
pub const LAUNCHER: &[Field] = &[
    Field::One(key("elevation", Kind::Angle, 10.0, 89.0)),
    Field::One(key("azimuth", Kind::Angle, -360.0, 360.0)),
    Field::One(key("rail_length", Kind::Length, 0.0, 2.0)),
    Field::One(key("pad_height", Kind::Length, 0.0, 2.0)),
    Field::Either(
        key("tube_outer_area", Kind::Area, 5e-6, 9e-6),
        key("tube_outer_diameter", Kind::Length, 2.5e-3, 3.3e-3),
    ),
    Field::One(key("tube_length", Kind::Length, 0.0, 0.5)),
    Field::One(key("gas_volume", Kind::Volume, 0.0, 5e-5)),
];

/// `[stage.parachute]` but its deployment rule, which [`parachute`] writes with the key
/// that goes with it.
pub const PARACHUTE: &[Field] = &[
    Field::One(key("drag_coefficient", Kind::Plain, 0.8, 1.5)),
    Field::Either(
        key("area", Kind::Area, 0.01, 0.3),
        key("diameter", Kind::Length, 0.1, 0.6),
    ),
    Field::One(key("delay", Kind::Time, 0.0, 1.0)),
    Field::One(key("inflation_time", Kind::Time, 0.05, 0.5)),
    Field::One(key("max_deploy_speed", Kind::Speed, 5.0, 30.0)),
];

/// `[environment.wind]` but its profile, which [`wind`] writes with the key that goes with
/// it.
pub const WIND: &[Field] = &[
    Field::One(key("speed", Kind::Speed, 0.0, 10.0)),
    Field::One(key("direction", Kind::Angle, 0.0, 360.0)),
    Field::One(key("reference_height", Kind::Length, 2.0, 20.0)),
];

/// The wind's profile and the keys that go with it.
pub const PROFILE: Key = key("profile", Kind::Text, 0.0, 0.0);
/// `exponent` of `profile = "power"`.
pub const EXPONENT: Key = key("exponent", Kind::Plain, 0.05, 0.5);
/// `roughness_length` of `profile = "log"`, below the smallest reference height of [`WIND`].
pub const ROUGHNESS_LENGTH: Key = key("roughness_length", Kind::Length, 1e-4, 1.0);

/// The deployment rule and the keys that go with it.
pub const DEPLOY: Key = key("deploy", Kind::Deploy, 0.0, 0.0);
/// `time` of `deploy = "time"`.
pub const DEPLOY_TIME: Key = key("time", Kind::Time, 0.0, 10.0);
/// `height` of `deploy = "height"`.
pub const DEPLOY_HEIGHT: Key = key("height", Kind::Length, 0.0, 50.0);

/// Parameter paths for `[uncertainty]`: every table's, with stage and valve numbers that may
/// not exist, and a few that are no path at all.
const PATHS: &[&str] = &[
    "stage.1.water_volume",
    "stage.2.water_volume",
    "stage.*.pressure",
    "stage.*.dry_mass",
    "stage.1.dry_mass",
    "stage.1.nozzle_area",
    "stage.3.drag_coefficient",
    "stage.0.dry_mass",
    "stage.21.neck_length",
    "stage.1.water",
    "stage.x.dry_mass",
    "check_valve.pressure_difference",
    "check_valve.1.pressure_difference",
    "check_valve.2.pressure_difference",
    "environment.gravity",
    "environment.temperature",
    "environment.heat_capacity_ratio",
    "simulation.dt",
    "simulation.rtol",
    "simulation.model",
    "stage.1",
    "",
    "*",
    "stage..dry_mass",
    "launcher.tube_length",
    "launcher.tube_outer_area",
    "launcher.gas_volume",
    "launcher.colour",
    "launcher.elevation",
    "launcher.azimuth",
    "launcher.rail_length",
    "launcher.pad_height",
    "environment.wind.speed",
    "environment.wind.direction",
    "environment.wind.exponent",
    "environment.wind.roughness_length",
    "environment.wind",
    "stage.1.parachute.area",
    "stage.*.parachute.delay",
    "stage.2.parachute.time",
    "stage.1.parachute.height",
    "stage.1.parachute.max_deploy_speed",
    "stage.1.parachute.size",
    "stage.1.parachute",
];

/// A TOML string literal for `s` (toml writes it, escapes and all).
pub fn quoted(s: &str) -> String {
    toml::Value::String(s.to_owned()).to_string()
}

/// `name` as a TOML key: bare when it may be, quoted otherwise.
pub fn key_text(name: &str) -> String {
    if !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        name.to_owned()
    } else {
        quoted(name)
    }
}

/// A number as TOML writes it (`inf`, `nan` and exponents included).
fn float(x: f64) -> String {
    toml::Value::Float(x).to_string()
}

/// A valid value of `k`: a number in its range, written in SI or in one of its units.
pub fn valid(k: Key) -> BoxedStrategy<String> {
    match k.kind {
        Kind::Text => prop_oneof![
            select(vec!["first", "second", "booster", "top"]).prop_map(quoted),
            "\\PC{0,12}".prop_map(|s| quoted(&s)),
        ]
        .boxed(),
        Kind::Model => select(vec!["chang-weng", "refined"])
            .prop_map(quoted)
            .boxed(),
        Kind::Integrator => select(vec!["euler", "dopri5"]).prop_map(quoted).boxed(),
        // `time` and `height` need their key: [`parachute`] writes those.
        Kind::Deploy => select(vec!["apogee", "separation"])
            .prop_map(quoted)
            .boxed(),
        Kind::Count => prop_oneof![
            Just("10000000".to_owned()),
            Just("1e7".to_owned()),
            (1_000_000u64..20_000_000).prop_map(|n| n.to_string()),
        ]
        .boxed(),
        Kind::Switch => any::<bool>().prop_map(|b| b.to_string()).boxed(),
        Kind::Temperature => (k.lo..=k.hi)
            .prop_flat_map(|t| {
                prop_oneof![
                    Just(float(t)),
                    Just(quoted(&format!("{t} K"))),
                    Just(quoted(&format!("{} C", t - 273.15))),
                ]
            })
            .boxed(),
        kind if units(kind).is_empty() => (k.lo..=k.hi).prop_map(float).boxed(),
        kind => {
            let (lo, hi) = (k.lo, k.hi);
            (lo..=hi, select(units(kind)), any::<bool>())
                .prop_map(move |(x, (unit, factor), spaced)| {
                    if factor == 1.0 && spaced {
                        float(x)
                    } else {
                        let space = if spaced { " " } else { "" };
                        quoted(&format!("{}{space}{unit}", x / factor))
                    }
                })
                .boxed()
        }
    }
}

/// A value that breaks a rule, or may: extreme numbers, the wrong type, a unit with junk, a
/// huge string, deep nesting, any text at all.
pub fn wild() -> BoxedStrategy<String> {
    prop_oneof![
        3 => extreme_number(),
        3 => extreme_quantity(),
        2 => wrong_type(),
        3 => junk_unit(),
        1 => huge_string(),
        1 => deep_nesting(),
        1 => "\\PC{0,30}".prop_map(|s| quoted(&s)),
    ]
    .boxed()
}

fn extreme_number() -> BoxedStrategy<String> {
    prop_oneof![
        select(vec![
            i64::MIN.to_string(),
            i64::MAX.to_string(),
            "0".into(),
            "-1".into(),
            "1".into(),
            "1e308".into(),
            "-1e308".into(),
            "1.7976931348623157e308".into(),
            "5e-324".into(),
            "-5e-324".into(),
            "2.2250738585072014e-308".into(),
            "inf".into(),
            "-inf".into(),
            "nan".into(),
            "-0.0".into(),
            "1e-300".into(),
            "9007199254740993".into(),
            "0x7fffffffffffffff".into(),
            "0o777".into(),
            "0b1".into(),
            "1_000_000".into(),
        ]),
        any::<f64>().prop_map(float),
        any::<i64>().prop_map(|i| i.to_string()),
    ]
    .boxed()
}

fn extreme_quantity() -> BoxedStrategy<String> {
    let number = prop_oneof![
        select(vec![
            "1e999", "-1e999", "1e-999", "NaN", "nan", "inf", "-inf", "infinity", "1e", "1e+",
            "1.2.3", ".5", "5.", "+5", "-0", "1__0", "_1", "0x10", "1,5", "١٢", "1e308", "-1e308",
            "5e-324", "",
        ])
        .prop_map(str::to_owned),
        any::<f64>().prop_map(|x| x.to_string()),
        (1usize..500).prop_map(|n| format!("1{}", "0".repeat(n))),
        (1usize..500).prop_map(|n| format!("0.{}1", "0".repeat(n))),
    ];
    (number, select(ALL_UNITS), any::<bool>())
        .prop_map(|(n, u, spaced)| quoted(&format!("{n}{}{u}", if spaced { " " } else { "" })))
        .boxed()
}

fn wrong_type() -> BoxedStrategy<String> {
    select(vec![
        "true",
        "false",
        "[]",
        "[1, 2]",
        "[\"600 mL\"]",
        "{}",
        "{ a = 1 }",
        "{ value = 1, unit = \"mL\" }",
        "1979-05-27",
        "07:32:00",
        "1979-05-27T07:32:00Z",
        "1979-05-27T07:32:00.999999-07:00",
        "\"\"",
        "'600 mL'",
        "\"\"\"600\nmL\"\"\"",
        "[[1], [2.0], [\"a\"]]",
    ])
    .prop_map(str::to_owned)
    .boxed()
}

fn junk_unit() -> BoxedStrategy<String> {
    let number = prop_oneof![
        Just("600".to_owned()),
        Just("1.5e-3".to_owned()),
        any::<f32>().prop_map(|x| x.to_string())
    ];
    let junk = prop_oneof![
        "[a-zA-Z/()^*·²³°µ ]{1,8}",
        select(ALL_UNITS).prop_map(|u| format!("{u}x")),
        select(ALL_UNITS).prop_map(|u| format!("x{u}")),
        select(ALL_UNITS).prop_map(|u| format!("{u} {u}")),
        select(vec![
            "mℓ",
            "ｍＬ",
            "m\u{200b}L",
            "\u{feff}Pa",
            "P\u{301}a",
            "atm\u{0}",
            "psi\n",
            "\u{202e}Pa",
            "°",
            "°F",
            "F",
            "C°",
            "kg/m",
            "m/s",
            "J/(kg K",
            "J/kgK",
            "µL",
            "ML",
            "mm3",
            "KPa",
        ])
        .prop_map(str::to_owned),
        "\\PC{1,12}",
    ];
    (number, junk)
        .prop_map(|(n, j)| quoted(&format!("{n} {j}")))
        .boxed()
}

fn huge_string() -> BoxedStrategy<String> {
    let size = select(vec![121usize, 1_000, 10_000, 200_000]);
    (size, 0..6u8)
        .prop_map(|(n, shape)| {
            let s = match shape {
                0 => "x".repeat(n),
                1 => format!("1 {}", "a ".repeat(n / 2)),
                2 => format!("{} Pa", "9".repeat(n)),
                3 => format!("600 {}", "é".repeat(n)),
                4 => format!("normal({}, 1)", "1 ".repeat(n / 2)),
                _ => "é ".repeat(n / 2),
            };
            quoted(&s)
        })
        .boxed()
}

fn deep_nesting() -> BoxedStrategy<String> {
    (1usize..=40, any::<bool>(), 0usize..=400)
        .prop_map(|(depth, table, raw)| {
            if raw > 300 {
                // Past toml's nesting limit, as raw brackets.
                format!("{}{}", "[".repeat(raw), "]".repeat(raw))
            } else if table {
                format!("{}1{}", "{ a = ".repeat(depth), " }".repeat(depth))
            } else {
                format!("{}1{}", "[".repeat(depth), "]".repeat(depth))
            }
        })
        .boxed()
}

/// One of `options`, by weight; options of weight 0 are left out.
fn weighted<T: std::fmt::Debug + 'static>(
    options: Vec<(u32, BoxedStrategy<T>)>,
) -> BoxedStrategy<T> {
    let options: Vec<_> = options.into_iter().filter(|(w, _)| *w > 0).collect();
    proptest::strategy::Union::new_weighted(options).boxed()
}

/// A value for `k` at the document's level of chaos: 0 (always valid), 1 (mostly), 2 (often wild).
fn value(k: Key, chaos: u8) -> BoxedStrategy<Option<String>> {
    let (valid_w, absent_w, wild_w) = match chaos {
        0 => (1, 0, 0),
        1 => (60, 1, 2),
        _ => (6, 1, 3),
    };
    weighted(vec![
        (valid_w, valid(k).prop_map(Some).boxed()),
        (absent_w, Just(None).boxed()),
        (wild_w, wild().prop_map(Some).boxed()),
    ])
}

/// The lines of one field: `key = value`, or for an either-or field one of them, both or
/// neither.
fn field(f: Field, chaos: u8) -> BoxedStrategy<Vec<String>> {
    let line = |k: Key, v: Option<String>| v.map(|v| format!("{} = {v}", k.name));
    match f {
        Field::One(k) => value(k, chaos)
            .prop_map(move |v| line(k, v).into_iter().collect())
            .boxed(),
        Field::Either(a, b) => {
            let odd = if chaos == 0 { 0 } else { 1 };
            (
                weighted(vec![
                    (20, Just(0u8).boxed()),
                    (20, Just(1u8).boxed()),
                    (odd, Just(2u8).boxed()),
                    (odd, Just(3u8).boxed()),
                ]),
                value(a, chaos),
                value(b, chaos),
            )
                .prop_map(move |(which, va, vb)| {
                    let (la, lb) = (line(a, va), line(b, vb));
                    match which {
                        0 => la.into_iter().collect(),
                        1 => lb.into_iter().collect(),
                        2 => la.into_iter().chain(lb).collect(),
                        _ => Vec::new(),
                    }
                })
                .boxed()
        }
    }
}

/// The body of a table with `fields`, plus at higher chaos a key that does not exist.
fn body(fields: &'static [Field], chaos: u8) -> BoxedStrategy<Vec<String>> {
    let lines: Vec<BoxedStrategy<Vec<String>>> = fields.iter().map(|&f| field(f, chaos)).collect();
    let extra = if chaos == 0 {
        Just(Vec::new()).boxed()
    } else {
        proptest::collection::vec(junk_line(), 0..=usize::from(chaos - 1)).boxed()
    };
    (lines, extra)
        .prop_map(|(lines, extra)| lines.into_iter().flatten().chain(extra).collect())
        .boxed()
}

/// A line that does not belong: an unknown or misspelt key, a dotted key, a stray value.
fn junk_line() -> BoxedStrategy<String> {
    let name = prop_oneof![
        select(vec![
            "colour",
            "dry-mass",
            "Dry_Mass",
            "drymass",
            "stage",
            "stages",
            "mends",
            "pressure ",
            "stage.dry_mass",
            "simulation.dt",
            "environment.gravity",
            "\u{0}",
            "ключ",
            "",
        ])
        .prop_map(str::to_owned),
        "[a-z_]{1,20}",
        (1usize..3000).prop_map(|n| "k".repeat(n)),
    ];
    let value = prop_oneof![wild(), Just("1".to_owned())];
    (name, value)
        .prop_map(|(n, v)| {
            if n.contains('.') && !n.contains(' ') {
                format!("{n} = {v}")
            } else {
                format!("{} = {v}", key_text(&n))
            }
        })
        .boxed()
}

/// A section: its header and body, as lines.
fn section(header: &'static str, body: BoxedStrategy<Vec<String>>) -> BoxedStrategy<Vec<String>> {
    body.prop_map(move |b| std::iter::once(header.to_owned()).chain(b).collect())
        .boxed()
}

fn simulation(chaos: u8) -> BoxedStrategy<Vec<String>> {
    let mends: Vec<BoxedStrategy<Option<String>>> = MENDS
        .iter()
        .map(|&m| {
            let k = key(m, Kind::Switch, 0.0, 0.0);
            prop_oneof![
                3 => Just(None),
                2 => value(k, chaos).prop_map(move |v| v.map(|v| format!("{m} = {v}"))),
            ]
            .boxed()
        })
        .collect();
    (body(SIMULATION, chaos), mends, any::<bool>())
        .prop_map(|(b, mends, dotted)| {
            let mends: Vec<String> = mends.into_iter().flatten().collect();
            let mut lines: Vec<String> = std::iter::once("[simulation]".to_owned())
                .chain(b)
                .collect();
            if dotted {
                lines.extend(mends.iter().map(|m| format!("mends.{m}")));
            } else if !mends.is_empty() {
                lines.push("[simulation.mends]".to_owned());
                lines.extend(mends);
            }
            lines
        })
        .boxed()
}

/// The lines of a `[stage.parachute]` table: its fields and a deployment rule with the key it
/// takes; at higher chaos a rule without its key, a key without its rule, or an unknown rule.
fn parachute(chaos: u8) -> BoxedStrategy<Vec<String>> {
    let line = |k: Key, v: String| format!("{} = {v}", k.name);
    let odd = u32::from(chaos);
    let rule = weighted(vec![
        (3, Just(Vec::new()).boxed()),
        (
            3,
            valid(DEPLOY)
                .prop_map(move |v| vec![line(DEPLOY, v)])
                .boxed(),
        ),
        (
            2,
            value(DEPLOY_TIME, chaos)
                .prop_map(move |v| {
                    std::iter::once("deploy = \"time\"".to_owned())
                        .chain(v.map(|v| line(DEPLOY_TIME, v)))
                        .collect()
                })
                .boxed(),
        ),
        (
            2,
            value(DEPLOY_HEIGHT, chaos)
                .prop_map(move |v| {
                    std::iter::once("deploy = \"height\"".to_owned())
                        .chain(v.map(|v| line(DEPLOY_HEIGHT, v)))
                        .collect()
                })
                .boxed(),
        ),
        (
            odd,
            (valid(DEPLOY), valid(DEPLOY_TIME), valid(DEPLOY_HEIGHT))
                .prop_map(move |(d, t, h)| {
                    vec![
                        line(DEPLOY, d),
                        line(DEPLOY_TIME, t),
                        line(DEPLOY_HEIGHT, h),
                    ]
                })
                .boxed(),
        ),
        (
            odd,
            prop_oneof![
                select(vec!["\"landing\"", "\"Apogee\"", "\"\"", "\"time \""])
                    .prop_map(str::to_owned),
                wild()
            ]
            .prop_map(move |d| vec![format!("deploy = {d}")])
            .boxed(),
        ),
    ]);
    (body(PARACHUTE, chaos), rule)
        .prop_map(|(b, r)| {
            std::iter::once("[stage.parachute]".to_owned())
                .chain(b)
                .chain(r)
                .collect()
        })
        .boxed()
}

/// The lines of an `[environment.wind]` table: its fields and a profile with the key it
/// takes, or none; at higher chaos a profile's key with another profile, or an unknown one.
fn wind(chaos: u8) -> BoxedStrategy<Vec<String>> {
    let line = |k: Key, v: String| format!("{} = {v}", k.name);
    let odd = u32::from(chaos);
    let profile = weighted(vec![
        (3, Just(Vec::new()).boxed()),
        (2, Just(vec!["profile = \"uniform\"".to_owned()]).boxed()),
        (
            2,
            value(EXPONENT, chaos)
                .prop_map(move |v| {
                    std::iter::once("profile = \"power\"".to_owned())
                        .chain(v.map(|v| line(EXPONENT, v)))
                        .collect()
                })
                .boxed(),
        ),
        (
            2,
            value(ROUGHNESS_LENGTH, chaos)
                .prop_map(move |v| {
                    std::iter::once("profile = \"log\"".to_owned())
                        .chain(v.map(|v| line(ROUGHNESS_LENGTH, v)))
                        .collect()
                })
                .boxed(),
        ),
        (
            odd,
            (valid(EXPONENT), valid(ROUGHNESS_LENGTH))
                .prop_map(move |(e, r)| vec![line(EXPONENT, e), line(ROUGHNESS_LENGTH, r)])
                .boxed(),
        ),
        (
            odd,
            prop_oneof![
                select(vec!["\"linear\"", "\"Power\"", "\"\"", "\"log \""]).prop_map(str::to_owned),
                wild()
            ]
            .prop_map(move |p| vec![format!("{} = {p}", PROFILE.name)])
            .boxed(),
        ),
    ]);
    (body(WIND, chaos), profile)
        .prop_map(|(b, p)| {
            std::iter::once("[environment.wind]".to_owned())
                .chain(b)
                .chain(p)
                .collect()
        })
        .boxed()
}

/// A `[[stage]]` table, with a `[stage.parachute]` table after it or not.
fn stage(chaos: u8) -> BoxedStrategy<Vec<String>> {
    (
        section("[[stage]]", body(STAGE, chaos)),
        prop_oneof![3 => Just(Vec::new()), 1 => parachute(chaos)],
    )
        .prop_map(|(s, p)| s.into_iter().chain(p).collect())
        .boxed()
}

fn uncertainty(chaos: u8) -> BoxedStrategy<Vec<String>> {
    let distribution = weighted(vec![
        (
            8,
            select(vec![
                "normal(nominal, 1 g)",
                "normal(600 mL, 5 mL)",
                "normal(nominal, 2 psi)",
                "uniform(1, 2)",
                "uniform(nominal, nominal)",
                "truncated_normal(nominal, 0.1 atm, 3 atm, 4.5 atm)",
                "normal(nominal, 0.1)",
                "truncnormal(nominal, 1, 0, 2)",
            ])
            .prop_map(quoted)
            .boxed(),
        ),
        (
            u32::from(chaos),
            select(vec![
                "normal(",
                "normal)",
                "normal()",
                "normal(1)",
                "normal(1, 2, 3)",
                "gauss(1, 2)",
                "normal(1e999, 1)",
                "normal(1, -1)",
                "uniform(2, 1)",
                "normal(nominal, nominal)",
                "truncated_normal(1, 1, 2, 1)",
                "normal((1), 2)",
                "normal(1,, 2)",
                "NORMAL(1, 2)",
                "normal(1 Pa, 2 mL)",
                "normal(nan, 1)",
                "uniform(-inf, inf)",
                "normal(1, 0)",
            ])
            .prop_map(quoted)
            .boxed(),
        ),
        (u32::from(chaos), wild()),
    ]);
    proptest::collection::vec((select(PATHS), distribution), 0..4)
        .prop_map(|entries| {
            std::iter::once("[uncertainty]".to_owned())
                .chain(
                    entries
                        .into_iter()
                        .map(|(p, d)| format!("{} = {d}", quoted(p))),
                )
                .collect()
        })
        .boxed()
}

/// Lines that break the document's shape: a table given twice, `[stage]` for `[[stage]]`,
/// an array of a table that is one, a table that does not exist, a stray value.
fn disorder() -> BoxedStrategy<Vec<String>> {
    select(vec![
        vec!["[environment]", "gravity = 9.81"],
        vec!["[simulation]"],
        vec!["[simulation.mends]", "air_mass = false"],
        vec!["[[environment]]"],
        vec!["[stage]", "dry_mass = 1"],
        vec!["[[stage]]"],
        vec!["[check_valve]", "pressure_difference = 1"],
        vec!["[[check_valve]]", "pressure_difference = \"3 atm\""],
        vec!["[uncertainty]"],
        vec!["[rocket]", "name = \"x\""],
        vec!["[stage.1]", "dry_mass = 1"],
        vec!["name = \"again\""],
        vec!["simulation.dt = 0.001"],
        vec!["stage = 1"],
        vec!["[[simulation.mends]]"],
        vec!["[environment.gravity]"],
        vec!["[ stage ]"],
        vec!["[\"stage\"]"],
        vec!["[launcher]"],
        vec!["[[launcher]]"],
        vec!["[launcher]", "tube_length = 1"],
        vec!["[launcher]", "elevation = 45"],
        vec!["[environment.wind]", "speed = 3"],
        vec!["[[environment.wind]]"],
        vec!["environment.wind = 3"],
        vec!["[stage.parachute]", "area = 1"],
        vec!["[[stage.parachute]]"],
        vec!["[stage.1.parachute]"],
        vec!["launcher = 1"],
        vec!["=", "[", "]]", "\"", "'''"],
    ])
    .prop_map(|lines| lines.into_iter().map(str::to_owned).collect())
    .boxed()
}

/// A whole rocket file at a random level of chaos.
pub fn document() -> BoxedStrategy<String> {
    prop_oneof![1 => Just(0u8), 4 => Just(1u8), 3 => Just(2u8)]
        .prop_flat_map(document_at)
        .boxed()
}

/// A whole rocket file at chaos `chaos` (0: every value valid, 1: mostly, 2: often wild).
pub fn document_at(chaos: u8) -> BoxedStrategy<String> {
    let stages = prop_oneof![
        8 => 1usize..=3,
        1 => 0usize..=20,
    ];
    let valve_bodies = proptest::collection::vec(
        value(VALVE, chaos).prop_map(|v| v.map(|v| format!("pressure_difference = {v}"))),
        21,
    );
    let odd = u32::from(chaos);
    let valve_shift = weighted(vec![
        (12, Just(0i32).boxed()),
        (odd, Just(-1).boxed()),
        (odd, Just(1).boxed()),
        (odd, Just(-30).boxed()),
    ]);
    let one_valve_form = any::<bool>();
    let name = prop_oneof![
        Just(None),
        valid(key("name", Kind::Text, 0.0, 0.0)).prop_map(Some),
        wild().prop_map(Some)
    ];
    let optional =
        |s: BoxedStrategy<Vec<String>>| prop_oneof![1 => Just(Vec::new()), 1 => s].boxed();
    let disorder_count = if chaos == 2 { 0..3usize } else { 0..1 };
    (
        name,
        optional(section("[environment]", body(ENVIRONMENT, chaos))),
        optional(simulation(chaos)),
        stages.prop_flat_map(move |n| proptest::collection::vec(stage(chaos), n)),
        (valve_bodies, valve_shift, one_valve_form),
        (
            prop_oneof![3 => Just(Vec::new()), 1 => uncertainty(chaos)],
            prop_oneof![
                2 => Just(Vec::new()),
                1 => section("[launcher]", body(LAUNCHER, chaos)),
            ],
            prop_oneof![2 => Just(Vec::new()), 1 => wind(chaos)],
        ),
        proptest::collection::vec((disorder(), any::<prop::sample::Index>()), disorder_count),
        any::<bool>(),
    )
        .prop_map(
            |(
                name,
                env,
                sim,
                stages,
                (valves, shift, one_form),
                (unc, launcher, wind),
                disorder,
                reorder,
            )| {
                let n_valves = (stages.len() as i32 - 1 + shift).clamp(0, 21) as usize;
                let valve_header = if n_valves == 1 && one_form {
                    "[check_valve]"
                } else {
                    "[[check_valve]]"
                };
                let valves: Vec<Vec<String>> = valves
                    .into_iter()
                    .take(n_valves)
                    .map(|v| std::iter::once(valve_header.to_owned()).chain(v).collect())
                    .collect();
                let mut blocks: Vec<Vec<String>> = vec![env, wind, sim, launcher];
                blocks.extend(stages);
                blocks.extend(valves);
                blocks.push(unc);
                if reorder {
                    // Tables in another order than the usual one (still a valid file).
                    blocks.reverse();
                }
                for (lines, at) in disorder {
                    let i = at.index(blocks.len() + 1);
                    blocks.insert(i, lines);
                }
                let mut text = String::new();
                if let Some(name) = name {
                    text += &format!("name = {name}\n");
                }
                for block in blocks.into_iter().filter(|b| !b.is_empty()) {
                    text.push('\n');
                    for line in block {
                        text += &line;
                        text.push('\n');
                    }
                }
                text
            },
        )
        .boxed()
}

/// Every key of every table, for edits and inserted lines.
pub fn all_keys() -> Vec<Key> {
    [ENVIRONMENT, SIMULATION, STAGE, LAUNCHER, WIND, PARACHUTE]
        .iter()
        .flat_map(|fields| fields.iter())
        .flat_map(|f| match *f {
            Field::One(k) => vec![k],
            Field::Either(a, b) => vec![a, b],
        })
        .chain([
            VALVE,
            DEPLOY,
            DEPLOY_TIME,
            DEPLOY_HEIGHT,
            EXPONENT,
            ROUGHNESS_LENGTH,
        ])
        .collect()
}

/// A line of a rocket file: a key of any table with a valid or wild value, a header, or junk
/// (for inserting into other files).
pub fn any_line() -> BoxedStrategy<String> {
    let keys = all_keys();
    prop_oneof![
        4 => select(keys).prop_flat_map(|k| {
            prop_oneof![valid(k), wild()].prop_map(move |v| format!("{} = {v}", k.name))
        }),
        2 => disorder().prop_map(|lines| lines.join("\n")),
        1 => junk_line(),
        1 => "\\PC{0,40}",
    ]
    .boxed()
}
