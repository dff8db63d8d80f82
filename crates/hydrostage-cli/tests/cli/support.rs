//! Running the binary and reading what it writes: shared by every command's tests.

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

/// The binary under test.
pub fn hydrostage() -> Command {
    Command::cargo_bin("hydrostage").unwrap()
}

/// The workspace's `examples` folder.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// What a run of the binary gave.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the binary with `args` and keeps its exit code and output.
pub fn run(args: &[&str]) -> Run {
    let out = hydrostage().args(args).output().unwrap();
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

/// A failed run: non-zero exit, a message on stderr, nothing on stdout, never a panic.
pub fn fails(args: &[&str]) -> String {
    let r = run(args);
    assert_ne!(r.code, 0, "{args:?} should fail; stdout: {}", r.stdout);
    assert!(
        r.stdout.is_empty(),
        "{args:?} printed to stdout: {}",
        r.stdout
    );
    assert!(
        !r.stderr.contains("panicked"),
        "{args:?} panicked: {}",
        r.stderr
    );
    assert!(!r.stderr.contains("RUST_BACKTRACE"), "{}", r.stderr);
    r.stderr
}

/// A successful run's stdout, parsed as JSON.
pub fn json(args: &[&str]) -> Value {
    let r = run(args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap()
}

/// Writes `text` to `DIR/NAME` and returns the path.
pub fn write_rocket(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path
}

/// The Table 1 example file with `replace` (which it must contain) replaced by `with`.
pub fn table1_with(replace: &str, with: &str) -> String {
    let text = fs::read_to_string(examples().join("chang-weng-table1.toml")).unwrap();
    assert!(text.contains(replace), "the example has no {replace:?}");
    text.replace(replace, with)
}

/// Compares `actual` with the snapshot file, or rewrites it when UPDATE_SNAPSHOTS is set.
pub fn snapshot(name: &str, actual: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(name);
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        fs::write(&path, actual).unwrap();
        return;
    }
    let expected = fs::read_to_string(&path).unwrap_or_else(|_| {
        panic!(
            "no snapshot {}; run with UPDATE_SNAPSHOTS=1",
            path.display()
        )
    });
    assert_eq!(
        actual, expected,
        "output differs from {}; if the change is intended, rerun with UPDATE_SNAPSHOTS=1 and \
         review the diff",
        name
    );
}

/// Decodes a PNG: (width, height, RGB(A) bytes, bytes per pixel).
pub fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let decoder = png::Decoder::new(fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    (info.width, info.height, buf, channels)
}

/// A PNG of `size` with a white background, dark text and coloured lines: at least 1 % of
/// its pixels are not white, and some are coloured (not grey).
pub fn assert_png_drawn(path: &Path, size: (u32, u32)) {
    let (w, h, buf, channels) = decode_png(path);
    assert_eq!((w, h), size, "{}", path.display());
    let pixels: Vec<&[u8]> = buf.chunks(channels).collect();
    assert_eq!(
        pixels[0][..3],
        [255, 255, 255],
        "{}: background",
        path.display()
    );
    let inked = pixels.iter().filter(|p| p[..3] != [255, 255, 255]).count();
    assert!(
        inked * 100 > pixels.len(),
        "{}: only {inked} of {} pixels drawn",
        path.display(),
        pixels.len()
    );
    let coloured = pixels
        .iter()
        .filter(|p| {
            let (lo, hi) = (p[..3].iter().min().unwrap(), p[..3].iter().max().unwrap());
            hi - lo > 60
        })
        .count();
    assert!(
        coloured > 500,
        "{}: {coloured} coloured pixels",
        path.display()
    );
}

/// Reads a CSV: its header and rows.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// The index of column `name`.
pub fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Rows of a figure's CSV grouped by the value of `key`, in file order: (key, rows).
pub fn groups(rows: &[Vec<String>], key: usize) -> Vec<(f64, Vec<Vec<String>>)> {
    let mut out: Vec<(f64, Vec<Vec<String>>)> = Vec::new();
    for r in rows {
        let k: f64 = r[key].parse().unwrap();
        match out.last_mut() {
            Some((last, g)) if *last == k => g.push(r.clone()),
            _ => out.push((k, vec![r.clone()])),
        }
    }
    out
}

/// A CSV cell as a number.
pub fn f(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

/// The Table 1 rocket file with both stages' water set to these SI values (written in
/// their shortest exact form, so the flight sees the same f64s as the study did).
pub fn table1_with_water(dir: &Path, name: &str, w1: f64, w2: f64) -> PathBuf {
    let text = table1_with(
        "water_volume = \"600 mL\"",
        &format!("water_volume = {w1:?}"),
    );
    assert!(text.contains("water_volume = \"120 mL\""));
    let text = text.replace(
        "water_volume = \"120 mL\"",
        &format!("water_volume = {w2:?}"),
    );
    write_rocket(dir, name, &text)
}

pub const FIGURES: [&str; 6] = [
    "apogee_m",
    "apogee_time_s",
    "max_velocity_m_s",
    "max_acceleration_m_s2",
    "flight_time_s",
    "separation_time_s",
];

/// A figure of `simulate --format json` by its study name.
pub fn simulated(summary: &Value, figure: &str) -> f64 {
    match figure {
        "separation_time_s" => summary["separation"]["time_s"].as_f64().unwrap(),
        name => summary[name].as_f64().unwrap(),
    }
}
