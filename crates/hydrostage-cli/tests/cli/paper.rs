//! `hydrostage paper table1` and `hydrostage paper figures`.

use std::fs;
use std::path::Path;

use crate::support::{assert_png_drawn, column, f, groups, json, read_csv, run, Run};

/// The time figures' file stems, each with the CSV column it plots.
const TIME_FIGURES: [(&str, &str); 6] = [
    ("fig5-height-by-pressure", "height_m"),
    ("fig6-velocity-by-pressure", "velocity_m_s"),
    ("fig7-acceleration-by-pressure", "acceleration_m_s2"),
    ("fig8-height-by-water", "height_m"),
    ("fig9-velocity-by-water", "velocity_m_s"),
    ("fig10-acceleration-by-water", "acceleration_m_s2"),
];

/// Runs `paper figures --out DIR`, which must succeed.
fn paper_figures(dir: &Path) -> Run {
    let r = run(&["paper", "figures", "--out", dir.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    r
}

#[test]
fn paper_table1_reproduces_the_papers_error_range() {
    let r = run(&["paper", "table1"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for needle in ["76.67 ± 0.62", "80.35", "3.96 - 5.65", "hydrostage"] {
        assert!(r.stdout.contains(needle), "no {needle:?} in\n{}", r.stdout);
    }
    let v = json(&["paper", "table1", "--format", "json"]);
    let gap = v["gap_to_paper_percent"].as_f64().unwrap();
    assert!(gap.abs() < 3.0, "{gap}");
}

#[test]
fn paper_figures_writes_every_figure_as_svg_png_and_csv() {
    let tmp = tempfile::tempdir().unwrap();
    // A folder that does not exist yet is created.
    let dir = tmp.path().join("figures");
    let r = paper_figures(&dir);
    // Not a terminal: no progress bar.
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(r.stdout.contains("wrote 27 files"), "{}", r.stdout);
    assert!(r.stdout.contains("3.75 atm"), "{}", r.stdout);

    let mut stems = vec![
        "table1",
        "fig3-apogee-vs-dp-by-pressure",
        "fig4-apogee-vs-dp-by-water",
    ];
    stems.extend(TIME_FIGURES.iter().map(|t| t.0));
    let mut expected: Vec<String> = stems
        .iter()
        .flat_map(|s| ["csv", "svg", "png"].map(|e| format!("{s}.{e}")))
        .collect();
    expected.sort();
    let mut found: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    // Every file, and nothing else (no temporary files).
    assert_eq!(found, expected);
    for stem in &stems {
        assert!(
            r.stdout.contains(stem),
            "{stem} not in the summary:\n{}",
            r.stdout
        );
    }

    // Pictures: the right size, drawn, and SVGs with their axis descriptions as text.
    for stem in &stems {
        let size = if *stem == "table1" {
            (900, 620)
        } else {
            (1000, 680)
        };
        assert_png_drawn(&dir.join(format!("{stem}.png")), size);
        let svg = fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{stem}.svg");
        let labels: &[&str] = match *stem {
            "table1" => &[
                "maximum height S (m)",
                "measured",
                "paper (theory)",
                "hydrostage",
            ],
            s if s.contains("-vs-dp-") => &[
                "check-valve pressure difference DP (atm)",
                "maximum height S of the second stage (m)",
            ],
            s if s.contains("-height-") => &["time t (s)", "height S (m)", "DP = 3.75 atm"],
            s if s.contains("-velocity-") => &["time t (s)", "velocity V (m/s)"],
            _ => &["time t (s)", "acceleration dV/dt (m/s²)"],
        };
        for label in labels {
            assert!(svg.contains(label), "{stem}.svg has no {label:?}");
        }
    }
    let fig3 = fs::read_to_string(dir.join("fig3-apogee-vs-dp-by-pressure.svg")).unwrap();
    for legend in ["P = 6 atm", "P = 7 atm", "P = 8 atm"] {
        assert!(fig3.contains(legend), "fig3 legend has no {legend:?}");
    }

    // Data: headers with units, the expected rows.
    let (header, rows) = read_csv(&dir.join("table1.csv"));
    assert_eq!(
        header,
        [
            "source",
            "apogee_m",
            "spread_m",
            "gap_to_paper_percent",
            "error_vs_measured_min_percent",
            "error_vs_measured_max_percent"
        ]
    );
    let sources: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(sources, ["measured", "paper", "hydrostage"]);
    assert_eq!(rows[0][1], "76.67");
    assert_eq!(rows[1][1], "80.35");

    for stem in [
        "fig3-apogee-vs-dp-by-pressure",
        "fig4-apogee-vs-dp-by-water",
    ] {
        let (header, rows) = read_csv(&dir.join(format!("{stem}.csv")));
        assert_eq!(
            header,
            [
                "pressure_pa",
                "pressure_atm",
                "water1_m3",
                "water2_m3",
                "dp_pa",
                "dp_atm",
                "separated",
                "apogee_m",
                "apogee_time_s",
                "separation_time_s",
                "separation_height_m"
            ]
        );
        // Three curves of 71 DP values, 0 to 7 atm (8 atm less ambient).
        assert_eq!(rows.len(), 3 * 71, "{stem}");
        let dp = column(&header, "dp_atm");
        assert_eq!(f(&rows[0][dp]), 0.0);
        assert!((f(&rows[70][dp]) - 7.0).abs() < 1e-9, "{}", rows[70][dp]);
    }

    for (i, (stem, quantity)) in TIME_FIGURES.iter().enumerate() {
        let (header, rows) = read_csv(&dir.join(format!("{stem}.csv")));
        assert_eq!(
            header,
            [
                "pressure_pa",
                "pressure_atm",
                "water1_m3",
                "water2_m3",
                "dp_pa",
                "time_s",
                quantity
            ]
        );
        let key = column(&header, if i < 3 { "pressure_pa" } else { "water1_m3" });
        let series = groups(&rows, key);
        assert_eq!(series.len(), 3, "{stem}: three curves");
        for (_, g) in &series {
            let t: Vec<f64> = g.iter().map(|r| f(&r[5])).collect();
            assert_eq!(t[0], 0.0, "{stem}");
            assert!(t.windows(2).all(|w| w[1] > w[0]), "{stem}: time order");
            // Sampled every 2 ms over a flight of about 8 s, plus the events.
            let expected = (t[t.len() - 1] / 0.002) as usize;
            assert!(
                (expected..expected + 20).contains(&g.len()),
                "{stem}: {} rows for {} s",
                g.len(),
                t[t.len() - 1]
            );
            assert!(g.iter().all(|r| f(&r[4]) == 3.75 * 101_325.0), "{stem}: DP");
        }
        // The three figures of a set show the same flights.
        let sibling = TIME_FIGURES[i / 3 * 3].0;
        let (_, first) = read_csv(&dir.join(format!("{sibling}.csv")));
        assert_eq!(rows.len(), first.len(), "{stem} vs {sibling}");
    }
}

/// The largest value of column `name` per curve (grouped by `key`), in file order.
fn peaks(dir: &Path, stem: &str, key: &str, name: &str) -> Vec<f64> {
    let (header, rows) = read_csv(&dir.join(format!("{stem}.csv")));
    let (k, c) = (column(&header, key), column(&header, name));
    groups(&rows, k)
        .iter()
        .map(|(_, g)| g.iter().map(|r| f(&r[c])).fold(f64::MIN, f64::max))
        .collect()
}

fn rising(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] > w[0])
}

/// The conclusions Chang & Weng draw from Figs. 3-10 (their section "Results and
/// discussion" and the numbered conclusions), checked on the data `paper figures` writes.
#[test]
fn paper_figures_show_the_papers_trends() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    paper_figures(dir);

    // Fig. 3: "the greater the pressure difference that the one-way check valve can
    // withstand, the higher the flight height" (for every pressure, while the stages still
    // separate); and a higher pressure flies higher. In hydrostage the curves cross between
    // about 1.8 and 3.1 atm, where a lower pressure has already emptied its first stage
    // before the valve lets go and a higher one has not (the paper: a higher pressure
    // "needs to withstand a greater pressure difference so that the water in the first stage
    // can be completely discharged"), so the pressure order is checked below and above that.
    let (header, rows) = read_csv(&dir.join("fig3-apogee-vs-dp-by-pressure.csv"));
    let (p, dp, sep, apogee) = (
        column(&header, "pressure_atm"),
        column(&header, "dp_atm"),
        column(&header, "separated"),
        column(&header, "apogee_m"),
    );
    let curves = groups(&rows, p);
    let mut best = Vec::new();
    for (pressure, g) in &curves {
        let separated: Vec<f64> = g
            .iter()
            .filter(|r| r[sep] == "true")
            .map(|r| f(&r[apogee]))
            .collect();
        assert!(
            separated.windows(2).all(|w| w[1] >= w[0]),
            "{pressure} atm: height falls with DP"
        );
        // The stages separate up to DP = P - 1 atm and not beyond.
        let last = g.iter().rev().find(|r| r[sep] == "true").unwrap();
        assert!(
            (f(&last[dp]) - (pressure - 1.0)).abs() < 0.051,
            "{pressure} atm"
        );
        best.push(separated.iter().copied().fold(f64::MIN, f64::max));
    }
    assert!(rising(&best), "highest flight per pressure: {best:?}");
    for i in (0..=15).chain(35..=50) {
        let at: Vec<f64> = curves.iter().map(|(_, g)| f(&g[i][apogee])).collect();
        assert!(rising(&at), "DP = {} atm: {at:?}", f(&curves[0].1[i][dp]));
    }

    // Fig. 4: with a valve strong enough, more first-stage water flies the second stage
    // higher; "if the one-way check valve cannot withstand enough pressure difference, the
    // flight height of the second stage may be lower" with more water.
    let (header, rows) = read_csv(&dir.join("fig4-apogee-vs-dp-by-water.csv"));
    let (w, apogee) = (column(&header, "water1_m3"), column(&header, "apogee_m"));
    let curves = groups(&rows, w);
    for (water, g) in &curves {
        let h: Vec<f64> = g.iter().map(|r| f(&r[apogee])).collect();
        assert!(
            h.windows(2).all(|w| w[1] >= w[0]),
            "{water} m³: height falls with DP"
        );
    }
    let at = |i: usize| -> Vec<f64> { curves.iter().map(|(_, g)| f(&g[i][apogee])).collect() };
    assert!(rising(&at(70)), "DP = 7 atm: {:?}", at(70));
    for i in 5..=20 {
        let mut h = at(i);
        h.reverse();
        assert!(
            rising(&h),
            "DP = {} atm: more water should fly lower: {:?}",
            i as f64 / 10.0,
            at(i)
        );
    }

    // Figs. 5-7: "as the air pressure within the two-stage water rocket increases, the flight
    // height increases, and the maximum flight velocity and maximum flight acceleration also
    // increase".
    for (stem, quantity) in &TIME_FIGURES[..3] {
        let v = peaks(dir, stem, "pressure_pa", quantity);
        assert!(rising(&v), "{stem}: peak {quantity} for 6, 7, 8 atm: {v:?}");
    }

    // Figs. 8-10: from Ψw1 = 0.5 to 0.65 to 0.8 L (of 0.9 L in all), the maximum velocity and
    // acceleration keep rising while the height peaks at 0.65 L: "an optimal flight height
    // is reached for a fixed total water amount".
    let h = peaks(dir, "fig8-height-by-water", "water1_m3", "height_m");
    assert!(
        h[1] > h[0] && h[1] > h[2],
        "apogee for 0.5, 0.65, 0.8 L: {h:?}"
    );
    for (stem, quantity) in &TIME_FIGURES[4..] {
        let v = peaks(dir, stem, "water1_m3", quantity);
        assert!(
            rising(&v),
            "{stem}: peak {quantity} for 0.5, 0.65, 0.8 L: {v:?}"
        );
    }
}
