//! The launch and the wind (issue 16): `[launcher]`'s pad keys (`elevation`, `azimuth`,
//! `rail_length`, `pad_height`) and `[environment.wind]`, every key with its units and
//! default, and every bad value's error naming its key. The ranges are the library's
//! envelope (`crates/hydrostage/src/vehicle/envelope.rs`); the unit factors are those of
//! `units.rs`, so the expected values are the same floating-point products.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use hydrostage::physics::wind::WindProfile;
use hydrostage::{Launcher, Wind};

use super::{close, fails, ok, ONE};

/// ONE on a `[launcher]` table of `keys`.
fn pad(keys: &str) -> String {
    format!("{ONE}[launcher]\n{keys}")
}

/// ONE in a wind of `keys`.
fn wind(keys: &str) -> String {
    format!("[environment.wind]\n{keys}{ONE}")
}

fn launcher_of(text: &str) -> Launcher {
    *ok(text).rocket.launcher()
}

fn wind_of(text: &str) -> Wind {
    ok(text).environment.wind
}

#[test]
fn pad_keys_read_with_their_units_and_defaults() {
    // The agreed example of issue 16.
    let l = launcher_of(&pad(
        "elevation = \"45 deg\"\nazimuth = \"90 deg\"\nrail_length = \"0.5 m\"\n\
         pad_height = \"0.25 m\"\n",
    ));
    assert_eq!(l.elevation, FRAC_PI_4);
    assert_eq!(l.azimuth, FRAC_PI_2);
    assert_eq!((l.rail_length, l.pad_height), (0.5, 0.25));
    assert!(l.tube.is_none(), "only the pad's keys: a pad with no tube");
    // A bare number is degrees, integer or float; rad and ° are read too.
    let l = launcher_of(&pad("elevation = 60\nazimuth = 22.5\n"));
    assert_eq!(l.elevation, 60.0_f64.to_radians());
    assert_eq!(l.azimuth, 22.5_f64.to_radians());
    let l = launcher_of(&pad(
        "elevation = \"1.2 rad\"\nazimuth = \"-90°\"\npad_height = \"25 cm\"\n",
    ));
    assert_eq!(l.elevation, 1.2);
    assert_eq!(l.azimuth, -FRAC_PI_2);
    assert_eq!(l.pad_height, 25.0 * 1e-2);
    // Each key left out takes Launcher::default's: vertical (90°), north, no rail, on the
    // ground; an empty table is the bare pad.
    let l = launcher_of(&pad("rail_length = \"50 cm\"\n"));
    assert_eq!(
        l,
        Launcher {
            rail_length: 50.0 * 1e-2,
            ..Launcher::default()
        }
    );
    assert_eq!(launcher_of(&pad("")), Launcher::default());
    assert_eq!(launcher_of(ONE), Launcher::default());
    assert_eq!(launcher_of(&pad("elevation = 90\n")), Launcher::default());
    // With a tube: both, the tube as without the pad's keys.
    let tube = "tube_outer_diameter = \"15 mm\"\ntube_length = \"30 cm\"\n";
    let l = launcher_of(&pad(&format!("elevation = 80\n{tube}")));
    assert_eq!(l.elevation, 80.0_f64.to_radians());
    assert_eq!(l.tube, launcher_of(&pad(tube)).tube);
    assert!(l.tube.is_some());
}

#[test]
fn every_bad_pad_value_names_its_key() {
    let e = fails(
        &pad("elevation = 0\n"),
        "launcher.elevation",
        &[
            "the value 0 rad (= 0°)",
            "is out of range",
            "from 1°",
            "to 90°",
        ],
    );
    assert_eq!(e.position.map(|p| (p.line, p.column)), Some((11, 13)));
    fails(
        &pad("elevation = \"95 deg\"\n"),
        "launcher.elevation",
        &["(= 95°)", "straight up"],
    );
    fails(
        &pad("elevation = \"0.5 deg\"\n"),
        "launcher.elevation",
        &["(= 0.5°)", "a slide along the ground"],
    );
    fails(
        &pad("elevation = \"45 m\"\n"),
        "launcher.elevation",
        &[
            "\"45 m\"",
            "unit of length",
            "an angle",
            "degrees",
            "deg, °, rad",
        ],
    );
    fails(
        &pad("elevation = true\n"),
        "launcher.elevation",
        &["a boolean", "deg, °, rad"],
    );
    fails(
        &pad("azimuth = nan\n"),
        "launcher.azimuth",
        &["NaN", "a finite angle"],
    );
    fails(
        &pad("azimuth = \"north\"\n"),
        "launcher.azimuth",
        &["does not start with a number", "an angle"],
    );
    fails(
        &pad("rail_length = \"-0.5 m\"\n"),
        "launcher.rail_length",
        &["-0.5", "from 0 to 20 m"],
    );
    fails(
        &pad("rail_length = \"25 m\"\n"),
        "launcher.rail_length",
        &["25", "a few metres"],
    );
    fails(
        &pad("rail_length = \"3 s\"\n"),
        "launcher.rail_length",
        &["unit of time", "a length"],
    );
    fails(
        &pad("pad_height = \"-1 m\"\n"),
        "launcher.pad_height",
        &["-1", "from 0 to 1000 m"],
    );
    fails(
        &pad("angle = 45\n"),
        "launcher.angle",
        &["unknown key `angle`", "elevation", "pad_height"],
    );
    // A tube key brings the tube's required keys with it.
    fails(
        &pad("elevation = 45\ngas_volume = \"10 mL\"\n"),
        "launcher.tube_outer_area",
        &["missing", "launcher.tube_outer_diameter"],
    );
}

#[test]
fn wind_keys_read_with_their_units_and_defaults() {
    // The agreed example of issue 16 (its exponent needs profile = "power", below).
    let w = wind_of(&wind(
        "speed = \"3 m/s\"\ndirection = \"270 deg\"\nreference_height = \"10 m\"\n\
         profile = \"uniform\"\n",
    ));
    assert_eq!(
        w,
        Wind {
            speed: 3.0,
            direction: 270.0_f64.to_radians(),
            reference_height: 10.0,
            profile: WindProfile::Uniform,
        }
    );
    // Each key left out takes Wind::default's: from the north, given at 10 m, uniform; no
    // table is calm.
    assert_eq!(
        wind_of(&wind("speed = 5\n")),
        Wind {
            speed: 5.0,
            ..Wind::default()
        }
    );
    assert_eq!(wind_of(ONE), Wind::default());
    assert_eq!(wind_of(&wind("")), Wind::default());
    // Inline, and as a dotted key, it is the same table.
    let inline = format!("[environment]\nwind = {{ speed = \"3 m/s\", direction = 270 }}\n{ONE}");
    assert_eq!(wind_of(&inline).speed, 3.0);
    assert_eq!(wind_of(&inline).direction, 270.0_f64.to_radians());
    let dotted = format!("[environment]\nwind.speed = \"3 m/s\"\n{ONE}");
    assert_eq!(wind_of(&dotted).speed, 3.0);
    // Speeds in every unit: 10.8 km/h and 3 m/s; the mile 1609.344 m, the nautical mile
    // 1852 m, the foot 0.3048 m.
    for (text, m_s) in [
        ("\"10.8 km/h\"", 3.0),
        ("\"10 mph\"", 4.4704),
        ("\"5 kn\"", 5.0 * 1852.0 / 3600.0),
        ("\"5 knots\"", 5.0 * 1852.0 / 3600.0),
        ("\"10 ft/s\"", 3.048),
    ] {
        let w = wind_of(&wind(&format!("speed = {text}\n")));
        assert!(close(w.speed, m_s), "{text}: {}", w.speed);
    }
    assert_eq!(
        wind_of(&wind("direction = \"1.5 rad\"\n")).direction,
        1.5,
        "rad as given"
    );
    // The profiles and their parameters, with their defaults: 1/7 and 0.03 m.
    assert_eq!(
        wind_of(&wind("speed = 3\nprofile = \"power\"\n")).profile,
        WindProfile::Power {
            exponent: 1.0 / 7.0
        }
    );
    assert_eq!(
        wind_of(&wind("speed = 3\nprofile = \"power\"\nexponent = 0.143\n")).profile,
        WindProfile::Power { exponent: 0.143 }
    );
    assert_eq!(
        wind_of(&wind("speed = 3\nprofile = \"log\"\n")).profile,
        WindProfile::Log {
            roughness_length_m: 0.03
        }
    );
    assert_eq!(
        wind_of(&wind(
            "speed = 3\nprofile = \"log\"\nroughness_length = \"1 cm\"\n"
        ))
        .profile,
        WindProfile::Log {
            roughness_length_m: 1e-2
        }
    );
}

#[test]
fn every_bad_wind_value_names_its_key() {
    fails(
        &wind("speed = \"50 m/s\"\n"),
        "environment.wind.speed",
        &["50 (in SI units)", "from 0 to 40 m/s", "gale"],
    );
    fails(
        &wind("speed = \"-1 m/s\"\n"),
        "environment.wind.speed",
        &["-1", "from 0 to 40 m/s"],
    );
    fails(
        &wind("speed = \"3 m\"\n"),
        "environment.wind.speed",
        &["unit of length", "a speed", "km/h, mph, kn, knots, ft/s"],
    );
    fails(
        &wind("direction = nan\n"),
        "environment.wind.direction",
        &["NaN", "a finite angle", "blows from"],
    );
    fails(
        &wind("direction = \"3 m/s\"\n"),
        "environment.wind.direction",
        &["unit of speed", "an angle"],
    );
    fails(
        &wind("direction = \"west\"\n"),
        "environment.wind.direction",
        &["does not start with a number", "deg"],
    );
    fails(
        &wind("reference_height = 0\n"),
        "environment.wind.reference_height",
        &["from 0.01 to 1000 m"],
    );
    fails(
        &wind("profile = \"linear\"\n"),
        "environment.wind.profile",
        &[
            "unknown value \"linear\"",
            "\"uniform\", \"power\", \"log\"",
        ],
    );
    fails(
        &wind("profile = 1\n"),
        "environment.wind.profile",
        &["got the integer 1", "\"uniform\""],
    );
    // A profile's parameter with another profile would be ignored: refused.
    fails(
        &wind("speed = 3\nexponent = 0.143\n"),
        "environment.wind.exponent",
        &[
            "only for profile = \"power\"",
            "this wind's profile is \"uniform\"",
            "remove `exponent`",
        ],
    );
    fails(
        &wind("profile = \"log\"\nexponent = 0.143\n"),
        "environment.wind.exponent",
        &["only for profile = \"power\"", "profile is \"log\""],
    );
    fails(
        &wind("profile = \"power\"\nroughness_length = \"3 cm\"\n"),
        "environment.wind.roughness_length",
        &[
            "only for profile = \"log\"",
            "profile is \"power\"",
            "set profile = \"log\"",
        ],
    );
    fails(
        &wind("profile = \"power\"\nexponent = 0\n"),
        "environment.wind.exponent",
        &["from 0.01 to 1", "1/7 over open ground"],
    );
    fails(
        &wind("profile = \"power\"\nexponent = \"0.2 m\"\n"),
        "environment.wind.exponent",
        &["unit of length", "a plain number"],
    );
    fails(
        &wind("profile = \"log\"\nroughness_length = \"20 m\"\n"),
        "environment.wind.roughness_length",
        &["from 1e-5 to 10 m"],
    );
    fails(
        &wind("reference_height = \"5 m\"\nprofile = \"log\"\nroughness_length = \"5 m\"\n"),
        "environment.wind.roughness_length",
        &["less than the reference height (5 m)"],
    );
    fails(
        &wind("gust = \"5 m/s\"\n"),
        "environment.wind.gust",
        &["unknown key `gust`", "speed", "roughness_length"],
    );
    fails(
        &format!("[environment]\nwind = 3\n{ONE}"),
        "environment.wind",
        &["[environment.wind]"],
    );
}
