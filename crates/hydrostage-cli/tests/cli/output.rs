//! How every command writes its output files: no temporary file left by a kill or a
//! killed run, symlinks and special files respected, inputs never overwritten, and a
//! partial `paper figures` that says which files are new.

use std::fs;
use std::path::Path;
use std::process::{Command as Process, Stdio};
use std::time::{Duration, Instant};

use crate::support::{examples, fails, hydrostage, run};

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `simulate ROCKET --csv PATH` with the Table 1 rocket, which must succeed.
fn simulate_csv(csv: &Path) {
    let rocket = examples().join("chang-weng-table1.toml");
    let r = run(&[
        "simulate",
        rocket.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn an_output_over_the_input_is_refused_and_the_input_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let rocket = tmp.path().join("rocket.toml");
    fs::copy(examples().join("chang-weng-table1.toml"), &rocket).unwrap();
    let before = fs::read(&rocket).unwrap();
    let r = rocket.to_str().unwrap();
    // The same file under another spelling, and through a symlink, is the same input.
    let other_spelling = tmp.path().join(".").join("rocket.toml");
    let link = tmp.path().join("link.toml");
    std::os::unix::fs::symlink(&rocket, &link).unwrap();
    for (cmd, flag, out) in [
        ("simulate", "--csv", rocket.clone()),
        ("simulate", "--json", other_spelling),
        ("simulate", "--plot", tmp.path().join("rocket.toml")),
        ("sweep", "--csv", link.clone()),
    ] {
        let mut args = vec![cmd, r, flag, out.to_str().unwrap()];
        if cmd == "sweep" {
            args.extend(["--param", "stage.1.water_volume=400mL,500mL"]);
        }
        let msg = fails(&args);
        assert!(msg.contains(flag), "{args:?}: {msg}");
        assert!(msg.contains(out.to_str().unwrap()), "{args:?}: {msg}");
        assert!(msg.contains("input"), "{args:?}: {msg}");
        assert_eq!(fs::read(&rocket).unwrap(), before, "{args:?}");
    }
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(names(tmp.path()), ["link.toml", "rocket.toml"]);
}

#[test]
fn a_symlink_is_followed_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let direct = tmp.path().join("direct.csv");
    simulate_csv(&direct);
    let real = tmp.path().join("data").join("real.csv");
    fs::create_dir(real.parent().unwrap()).unwrap();
    fs::write(&real, "old").unwrap();
    let link = tmp.path().join("link.csv");
    std::os::unix::fs::symlink("data/real.csv", &link).unwrap();
    simulate_csv(&link);
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read(&real).unwrap(), fs::read(&direct).unwrap());
    // A link to a file not there yet creates that file.
    let dangling = tmp.path().join("dangling.csv");
    std::os::unix::fs::symlink("data/new.csv", &dangling).unwrap();
    simulate_csv(&dangling);
    assert!(fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        fs::read(tmp.path().join("data/new.csv")).unwrap(),
        fs::read(&direct).unwrap()
    );
    assert_eq!(names(&tmp.path().join("data")), ["new.csv", "real.csv"]);
}

#[test]
fn a_special_file_is_written_straight_through() {
    use std::os::unix::fs::FileTypeExt;
    simulate_csv(Path::new("/dev/null"));
    assert!(fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());

    // A FIFO: a reader gets the same bytes as a regular file, and the FIFO stays one.
    let tmp = tempfile::tempdir().unwrap();
    let direct = tmp.path().join("direct.csv");
    simulate_csv(&direct);
    let fifo = tmp.path().join("pipe.csv");
    let made = Process::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read(fifo).unwrap())
    };
    simulate_csv(&fifo);
    assert_eq!(reader.join().unwrap(), fs::read(&direct).unwrap());
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(names(tmp.path()), ["direct.csv", "pipe.csv"]);
}

#[test]
fn stale_temporary_files_of_dead_processes_are_swept_and_nothing_else() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // No process has a PID this high (Linux caps them at 2^22).
    let dead = ".out.csv.4000000000.tmp";
    let alive = format!(".out.csv.{}.tmp", std::process::id());
    let others = [
        "notes.tmp",
        ".out.csv.4000000000.tmp.keep",
        ".out.csv.40x.tmp",
        "out.csv.4000000000.tmp",
    ];
    for name in [dead, alive.as_str()].iter().chain(&others) {
        fs::write(dir.join(name), "x").unwrap();
    }
    // A folder named like ours is not ours to remove.
    fs::create_dir(dir.join(".folder.4000000001.tmp")).unwrap();
    simulate_csv(&dir.join("out.csv"));
    let mut expected: Vec<String> = others.iter().map(|s| (*s).to_owned()).collect();
    expected.extend([alive, ".folder.4000000001.tmp".into(), "out.csv".into()]);
    expected.sort();
    assert_eq!(names(dir), expected);
}

/// Starts a long `montecarlo --samples-csv`, sends `signal` once its temporary file
/// exists, and checks that the process ended by that signal and left no file behind.
fn killed_while_writing(signal: &str, number: i32) {
    use std::os::unix::process::ExitStatusExt;
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("samples.csv");
    let rocket = examples().join("chang-weng-table1-uncertainty.toml");
    let bin = hydrostage().get_program().to_owned();
    let mut child = Process::new(bin)
        .args([
            "montecarlo",
            rocket.to_str().unwrap(),
            "--samples",
            "10000000",
            "--samples-csv",
            csv.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let tmp_name = format!(".samples.csv.{}.tmp", child.id());
    let start = Instant::now();
    while !tmp.path().join(&tmp_name).exists() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no temporary file"
        );
        assert!(child.try_wait().unwrap().is_none(), "ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    let sent = Process::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(number), "{status:?}");
    assert!(names(tmp.path()).is_empty(), "{:?}", names(tmp.path()));
}

#[test]
fn sigterm_while_writing_leaves_no_temporary_file() {
    killed_while_writing("-TERM", 15);
}

#[test]
fn sigint_while_writing_leaves_no_temporary_file() {
    killed_while_writing("-INT", 2);
}

#[test]
fn paper_figures_stopped_part_way_names_the_new_files() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("figures");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("table1.csv"), "old").unwrap();
    // A folder where the Table 1 PNG goes: the set stops after table1.csv and .svg.
    fs::create_dir(out.join("table1.png")).unwrap();
    let msg = fails(&[
        "paper",
        "figures",
        "--out",
        out.to_str().unwrap(),
        "--dp-points",
        "2",
    ]);
    assert!(msg.contains("--out"), "{msg}");
    assert!(msg.contains("new files written there: table1.svg"), "{msg}");
    assert!(!msg.contains("table1.csv,"), "{msg}");
    assert!(msg.contains("table1.png"), "{msg}");
    assert_eq!(names(&out), ["table1.csv", "table1.png", "table1.svg"]);
}
