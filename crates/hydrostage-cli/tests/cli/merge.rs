//! `--shard K/N` and `hydrostage merge`: shards of a sweep and of a Monte Carlo merge into
//! the whole study's output byte for byte; parts of other studies, and bad shards, are
//! refused with messages that name them.

use std::fs;
use std::path::{Path, PathBuf};

use crate::support::{examples, fails, run};

/// Runs `args`, which must succeed, and returns its stdout.
fn ok(args: &[&str]) -> String {
    let r = run(args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    r.stdout
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A 3 × 4 grid flown by dopri5, whose 5 L of first-stage water does not fit the bottle
/// (a row with an error each).
const GRID: [&str; 6] = [
    "--param",
    "stage.1.water_volume=400mL,600mL,5L",
    "--param",
    "check_valve.pressure_difference=2atm..5atm:4",
    "--integrator",
    "dopri5",
];

/// Writes the sweep's shard `k` of `n` (JSON and CSV) under `dir`, and returns the paths.
fn sweep_shard(dir: &Path, k: usize, n: usize, extra: &[&str]) -> (PathBuf, PathBuf) {
    let (json, csv) = (
        dir.join(format!("sweep-{k}-of-{n}.json")),
        dir.join(format!("sweep-{k}-of-{n}.csv")),
    );
    let shard = format!("{k}/{n}");
    let mut args = vec!["sweep"];
    args.extend(GRID);
    args.extend(extra);
    args.extend(["--shard", &shard, "--format", "json", "--csv", s(&csv)]);
    fs::write(&json, ok(&args)).unwrap();
    (json, csv)
}

/// The Monte Carlo of the uncertainty example, dopri5, with second-stage water so uncertain
/// that some draws are negative (failed samples), and the paper's measured apogee placed.
fn mc_args(seed: &str) -> Vec<String> {
    let rocket = examples().join("chang-weng-table1-uncertainty.toml");
    [
        "montecarlo",
        rocket.to_str().unwrap(),
        "--samples",
        "400",
        "--seed",
        seed,
        "--integrator",
        "dopri5",
        "--vary",
        "stage.2.water_volume=normal(nominal,80mL)",
        "--format",
        "json",
    ]
    .map(String::from)
    .to_vec()
}

/// Writes the Monte Carlo's shard `k` of `n` (JSON and samples CSV) under `dir`.
fn mc_shard(dir: &Path, k: usize, n: usize, seed: &str, extra: &[&str]) -> (PathBuf, PathBuf) {
    let (json, csv) = (
        dir.join(format!("mc-{seed}-{k}-of-{n}.json")),
        dir.join(format!("mc-{seed}-{k}-of-{n}.csv")),
    );
    let shard = format!("{k}/{n}");
    let mut args = mc_args(seed);
    args.extend(extra.iter().map(|a| a.to_string()));
    args.extend(["--shard", &shard, "--samples-csv", s(&csv)].map(String::from));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    fs::write(&json, ok(&args)).unwrap();
    (json, csv)
}

#[test]
fn a_sweep_in_three_shards_merges_into_the_whole_sweeps_json_and_csv_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let whole_csv = dir.path().join("whole.csv");
    let mut args = vec!["sweep"];
    args.extend(GRID);
    args.extend(["--format", "json", "--csv", s(&whole_csv)]);
    let whole = ok(&args);
    assert!(whole.contains("\"error\""), "a failed row: {whole}");

    let shards: Vec<(PathBuf, PathBuf)> = (1..=3)
        .map(|k| sweep_shard(dir.path(), k, 3, &[]))
        .collect();
    let part: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&shards[1].0).unwrap()).unwrap();
    // Shard 2/3 of 12 points holds 4..8.
    assert_eq!(part["rows"].as_array().unwrap().len(), 4);
    assert_eq!(part["partial"]["shard"], "2/3");
    assert_eq!(part["partial"]["study"]["kind"], "sweep");

    let merged_csv = dir.path().join("merged.csv");
    let merged = ok(&[
        "merge",
        s(&shards[2].0),
        s(&shards[0].0),
        s(&shards[1].0),
        "--csv",
        s(&merged_csv),
    ]);
    assert_eq!(merged, whole);
    let whole_csv = fs::read_to_string(&whole_csv).unwrap();
    assert_eq!(fs::read_to_string(&merged_csv).unwrap(), whole_csv);
    // A shard's CSV is its block of the whole one: the three, headers after the first
    // dropped, are the whole file.
    let mut joined = String::new();
    for (k, (_, csv)) in shards.iter().enumerate() {
        let text = fs::read_to_string(csv).unwrap();
        let body = if k == 0 {
            &text[..]
        } else {
            text.split_once('\n').unwrap().1
        };
        joined += body;
    }
    assert_eq!(joined, whole_csv);
    // A single shard 1/1 is the whole sweep too.
    let (one, _) = sweep_shard(dir.path(), 1, 1, &[]);
    assert_eq!(ok(&["merge", s(&one)]), whole);
}

#[test]
fn a_monte_carlo_in_three_shards_merges_into_the_whole_runs_json_and_samples_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let whole_csv = dir.path().join("whole.csv");
    let mut args = mc_args("3");
    args.extend(["--samples-csv".to_owned(), s(&whole_csv).to_owned()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let whole = ok(&args);
    let w: serde_json::Value = serde_json::from_str(&whole).unwrap();
    assert!(
        w["failures"].as_u64().unwrap() > 2,
        "failed samples: {whole}"
    );
    assert!(w["measured"]["percentile"].is_number(), "{whole}");

    let shards: Vec<(PathBuf, PathBuf)> = (1..=3)
        .map(|k| mc_shard(dir.path(), k, 3, "3", &[]))
        .collect();
    let part: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&shards[0].0).unwrap()).unwrap();
    assert_eq!(
        part["samples"], 133,
        "shard 1/3 of 400 holds samples 0..133"
    );
    let state = &part["partial"]["result"]["figures"][0];
    assert!(
        state["sum"].as_str().unwrap().ends_with("p-1074"),
        "{state}"
    );
    assert!(state["positive"].as_str().unwrap().contains(':'), "{state}");

    let merged_csv = dir.path().join("merged.csv");
    let merged = ok(&[
        "merge",
        s(&shards[1].0),
        s(&shards[2].0),
        s(&shards[0].0),
        s(&shards[2].1),
        s(&shards[0].1),
        s(&shards[1].1),
        "--samples-csv",
        s(&merged_csv),
    ]);
    assert_eq!(merged, whole);
    assert_eq!(
        fs::read_to_string(&merged_csv).unwrap(),
        fs::read_to_string(&whole_csv).unwrap()
    );
    // The statistics of one shard are its own samples', not the whole run's.
    assert_ne!(part["apogee_m"], w["apogee_m"]);
    // So are its landings; their exact sums travel in the partial, and merged they are the
    // whole run's (the byte-for-byte equality above holds `landing` too).
    let landing = &part["partial"]["result"]["dispersion"][1];
    assert_eq!(landing["branch"], "spent-stage-1");
    assert!(
        landing["sum_of_products"]
            .as_str()
            .unwrap()
            .ends_with("p-2148"),
        "{landing}"
    );
    assert_eq!(w["landing"]["main"]["flights"], w["succeeded"]);
    assert_ne!(
        part["landing"]["main"]["flights"],
        w["landing"]["main"]["flights"]
    );
}

#[test]
fn merge_refuses_parts_that_are_not_every_shard_of_one_study() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (a, b, c) = (
        sweep_shard(d, 1, 3, &[]).0,
        sweep_shard(d, 2, 3, &[]).0,
        sweep_shard(d, 3, 3, &[]).0,
    );
    let name = |p: &PathBuf| p.display().to_string();

    let msg = fails(&["merge", s(&a), s(&c)]);
    assert!(
        msg.contains("missing shard: 2/3; a merge needs every shard 1/3 to 3/3 once"),
        "{msg}"
    );
    let msg = fails(&["merge", s(&a), s(&b), s(&b), s(&c)]);
    assert!(msg.contains("shard 2/3 is given twice"), "{msg}");
    let other_n = sweep_shard(d, 2, 4, &[]).0;
    let msg = fails(&["merge", s(&a), s(&other_n), s(&c)]);
    assert!(
        msg.contains("the number of shards N 4 (shard 2/4)") && msg.contains(&name(&other_n)),
        "{msg}"
    );
    // Another rocket: the same grid with a rocket file's other step limit.
    let other_rocket = {
        let dir2 = d.join("other");
        fs::create_dir(&dir2).unwrap();
        sweep_shard(&dir2, 2, 3, &["--t-max", "30"]).0
    };
    let msg = fails(&["merge", s(&a), s(&other_rocket), s(&c)]);
    assert!(
        msg.contains(&format!(
            "{} and {} are parts of different studies: their rockets differ",
            name(&other_rocket),
            name(&a)
        )) && msg.contains("t_max = 30"),
        "{msg}"
    );

    let (m1, s1) = mc_shard(d, 1, 2, "1", &[]);
    let (m2, s2) = mc_shard(d, 2, 2, "1", &[]);
    let (m2_seed, _) = mc_shard(d, 2, 2, "2", &[]);
    let msg = fails(&["merge", s(&m1), s(&m2_seed)]);
    assert!(msg.contains("seed 2 in"), "{msg}");
    let wide = d.join("wide");
    fs::create_dir(&wide).unwrap();
    let (m2_wide, _) = mc_shard(
        &wide,
        2,
        2,
        "1",
        &["--vary", "stage.1.pressure=normal(nominal,3psi)"],
    );
    let msg = fails(&["merge", s(&m1), s(&m2_wide)]);
    assert!(msg.contains("their inputs differ"), "{msg}");
    let msg = fails(&["merge", s(&m1), s(&a)]);
    assert!(msg.contains("is a sweep"), "{msg}");

    // Outputs that are not partial results, and CSVs without their flag, or short of one.
    let whole = d.join("whole.json");
    let mut args = vec!["sweep"];
    args.extend(GRID);
    args.extend(["--format", "json"]);
    fs::write(&whole, ok(&args)).unwrap();
    let msg = fails(&["merge", s(&whole)]);
    assert!(msg.contains("has no `partial` object"), "{msg}");
    let garbage = d.join("garbage.json");
    fs::write(&garbage, "{\"partial\": ").unwrap();
    assert!(fails(&["merge", s(&garbage)]).contains("not JSON"));
    let msg = fails(&["merge", s(&m1), s(&m2), s(&s1)]);
    assert!(msg.contains("give --samples-csv FILE"), "{msg}");
    let out = d.join("samples.csv");
    let msg = fails(&["merge", s(&m1), s(&m2), s(&s1), "--samples-csv", s(&out)]);
    assert!(msg.contains("a shard's file is missing"), "{msg}");
    assert!(!out.exists(), "no half-written output");
    let msg = fails(&[
        "merge",
        s(&m1),
        s(&m2),
        s(&s1),
        s(&s2),
        s(&s2),
        "--samples-csv",
        s(&out),
    ]);
    assert!(msg.contains("sample 200 where sample 400 was due"), "{msg}");
    assert!(!out.exists(), "no half-written output");
    let msg = fails(&["merge", s(&m1), s(&m2), "--csv", s(&out)]);
    assert!(msg.contains("--csv is for a sweep"), "{msg}");
    let msg = fails(&["merge", s(&a), s(&b), s(&c), "--csv", s(&a)]);
    assert!(
        msg.contains("--csv"),
        "an output over an input is refused: {msg}"
    );
    assert!(fs::read_to_string(&a).unwrap().contains("\"partial\""));
}

#[test]
fn bad_shards_are_refused_naming_the_flag_and_what_is_wrong() {
    for (cmd, shard, problem) in [
        ("sweep", "0/3", "K = 0: shards are counted from 1"),
        ("sweep", "4/3", "K = 4 is more than N = 3"),
        (
            "montecarlo",
            "1/0",
            "N = 0: a study is cut into at least 1 shard",
        ),
        ("montecarlo", "3/x", "N = \"x\" is not a whole number"),
    ] {
        let mut args = vec![cmd, "--shard", shard];
        if cmd == "sweep" {
            args.extend(["--param", "stage.1.water_volume=400mL,500mL"]);
        } else {
            args.extend(["--vary", "stage.1.pressure=normal(nominal,3psi)"]);
        }
        let msg = fails(&args);
        assert!(
            msg.contains(&format!(
                "'--shard <K/N>': shard \"{shard}\": {problem}; expected K/N"
            )),
            "{cmd} --shard {shard}: {msg}"
        );
    }
    let msg = fails(&["merge"]);
    assert!(msg.contains("PART"), "{msg}");
}
