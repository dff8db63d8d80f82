//! The `hydrostage` binary, run as a user runs it: exit codes, stdout, stderr, files.
//! One module per command; `support` runs the binary and reads what it writes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod check;
mod compare;
mod fit;
mod merge;
mod montecarlo;
mod optimize;
#[cfg(unix)]
mod output;
mod paper;
mod readme;
mod simulate;
mod study;
mod support;
mod sweep;
mod thrust;
mod valve_test;

use std::path::Path;

use support::{fails, run};

#[test]
fn help_and_version_work() {
    let r = run(&["--help"]);
    assert_eq!(r.code, 0);
    for cmd in ["simulate", "paper", "check"] {
        assert!(r.stdout.contains(cmd), "{}", r.stdout);
    }
    assert_eq!(run(&["--version"]).code, 0);
    let msg = fails(&["fly"]);
    assert!(msg.contains("fly"), "{msg}");
}

/// The models' descriptions in `simulate --help` name their documents, and every document
/// a help text names is in the repository.
#[test]
fn help_names_documents_in_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let commands = [
        "simulate",
        "paper",
        "compare",
        "check",
        "sweep",
        "optimize",
        "montecarlo",
        "merge",
        "valve-test",
        "serve",
    ];
    for cmd in commands {
        let r = run(&[cmd, "--help"]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let named: Vec<&str> = r
            .stdout
            .split(|c: char| c.is_whitespace() || "()[],;".contains(c))
            .filter(|w| w.starts_with("docs/") && w.ends_with(".md"))
            .collect();
        for doc in &named {
            assert!(root.join(doc).is_file(), "`{cmd} --help` names {doc}");
        }
        if cmd == "simulate" {
            assert!(named.contains(&"docs/models/chang-weng.md"), "{}", r.stdout);
            assert!(named.contains(&"docs/models/refined.md"), "{}", r.stdout);
        }
    }
}
