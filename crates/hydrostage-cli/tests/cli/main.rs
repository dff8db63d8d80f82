//! The `hydrostage` binary, run as a user runs it: exit codes, stdout, stderr, files.
//! One module per command; `support` runs the binary and reads what it writes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod check;
mod compare;
mod montecarlo;
mod optimize;
mod paper;
mod simulate;
mod study;
mod support;
mod sweep;
mod valve_test;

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
