//! The studies' shared flags (`sweep`, `optimize`, `montecarlo`, `valve-test`, and the
//! `[uncertainty]` table): errors that name the flag, the value and what is allowed.

use crate::support::{fails, json, run, table1_with, write_rocket};

#[test]
fn study_errors_name_the_flag_the_value_and_what_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["sweep", "--param", "stage.1.water=1..2:3"],
            vec!["stage.1.water", "not a stage field", "water_volume"],
        ),
        (
            vec!["sweep", "--param", "stage.3.water_volume=1mL..2mL:3"],
            vec!["stage.3.water_volume", "the rocket has 2"],
        ),
        (
            vec!["sweep", "--param", "stage.1.water_volume=1mL..2mL:0"],
            vec!["N = 0 is not allowed"],
        ),
        (
            vec!["sweep", "--param", "stage.1.water_volume=1mL..2mL"],
            vec!["START..END:N"],
        ),
        (
            vec!["sweep", "--param", "stage.1.water_volume=1psi..2mL:3"],
            vec!["stage.1.water_volume", "`psi` is a unit of pressure", "mL"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.1.pressure=1e6",
                "--param",
                "stage.2.pressure=1e6",
                "--param",
                "stage.1.dry_mass=1",
            ],
            vec!["one parameter", "or two"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.*.pressure=7atm",
                "--fixed-total-water",
                "0.9L",
            ],
            vec!["--fixed-total-water needs stage.1.water_volume"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.1.water_volume=1mL",
                "--plot",
                "x.jpg",
            ],
            vec!["\".jpg\"", ".svg or .png"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.1.water_volume=1mL",
                "--figure",
                "height",
            ],
            vec!["\"height\"", "apogee_m"],
        ),
        (
            vec!["optimize", "--vary", "stage.1.water_volume=700mL..300mL"],
            vec!["MAX", "expected more than MIN"],
        ),
        (
            vec!["optimize", "--vary", "stage.1.water_volume=300mL"],
            vec!["PATH=MIN..MAX"],
        ),
        (
            vec!["montecarlo"],
            vec!["no uncertain inputs", "[uncertainty]", "normal(MEAN, SD)"],
        ),
        (
            vec!["montecarlo", "--vary", "stage.1.water_volume=normal(600mL)"],
            vec!["stage.1.water_volume", "`normal` takes 2 values"],
        ),
        (
            vec!["montecarlo", "--vary", "stage.1.water_volume=gauss(1,2)"],
            vec!["unknown distribution `gauss`", "uniform(LO, HI)"],
        ),
        (
            vec![
                "montecarlo",
                "--vary",
                "stage.1.water_volume=uniform(2L,1L)",
            ],
            vec!["hi = 0.001 (SI) is not allowed", "at least lo"],
        ),
        (
            vec![
                "montecarlo",
                "--vary",
                "stage.1.water_volume=normal(1,1)",
                "--samples",
                "0",
            ],
            vec!["--samples 0"],
        ),
        (
            vec![
                "valve-test",
                "--bottle-volume",
                "2.5L",
                "--water",
                "2.5L",
                "--gauge-pressure",
                "90psi",
                "--discharged",
                "1mL",
            ],
            vec!["--water = 0.0025", "less than the bottle"],
        ),
        (
            vec![
                "valve-test",
                "--bottle-volume",
                "2.5L",
                "--water",
                "1.8L",
                "--gauge-pressure",
                "90psi",
                "--pressure-difference",
                "7atm",
            ],
            vec![
                "--pressure-difference",
                "opens only after all the water is out",
            ],
        ),
        (
            vec![
                "valve-test",
                "--bottle-volume",
                "2.5L",
                "--water",
                "1.8L",
                "--discharged",
                "1mL",
            ],
            vec!["--pressure", "--gauge-pressure"],
        ),
    ];
    for (args, needles) in cases {
        let e = fails(&args);
        for n in needles {
            assert!(e.contains(n), "{args:?}: {n:?} not in: {e}");
        }
    }
    // A `*` path over stages that differ can be set (both take the value), but has no
    // `nominal` to draw around.
    let out = json(&[
        "sweep",
        "--param",
        "stage.*.dry_mass=150g,200g",
        "--format",
        "json",
    ]);
    assert_eq!(out["rows"][1]["stage.*.dry_mass"], 0.2);
    let r = run(&[
        "montecarlo",
        "--vary",
        "stage.*.dry_mass=normal(180g,1g)",
        "--samples",
        "20",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let e = fails(&[
        "montecarlo",
        "--vary",
        "stage.*.dry_mass=normal(nominal,1g)",
    ]);
    assert!(
        e.contains("`nominal` has no value") && e.contains("different values"),
        "{e}"
    );
    // A bad [uncertainty] table names the file and the key.
    let bad = table1_with(
        "[check_valve]",
        "[uncertainty]\n\"stage.1.water_volume\" = \"normal(600 mL, -1 mL)\"\n\n[check_valve]",
    );
    let path = write_rocket(dir.path(), "bad.toml", &bad);
    let e = fails(&["montecarlo", path.to_str().unwrap()]);
    assert!(
        e.contains("bad.toml")
            && e.contains("uncertainty.\"stage.1.water_volume\"")
            && e.contains("sd"),
        "{e}"
    );
    let bad = table1_with(
        "[check_valve]",
        "[uncertainty]\n\"stage.1.water\" = \"normal(600 mL, 1 mL)\"\n\n[check_valve]",
    );
    let path = write_rocket(dir.path(), "bad2.toml", &bad);
    let e = fails(&["check", path.to_str().unwrap()]);
    assert!(e.contains("not a stage field"), "{e}");
}
