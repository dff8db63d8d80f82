//! The rocket-file reader under fuzzing: a proptest harness (the toolchain is stable, so no
//! `cargo fuzz`) over four families of inputs, each checked against one property
//! (`property.rs`): the reader returns a rocket or an error that names a key or where the
//! syntax broke, in a bounded length; it never panics; a rocket's every number is finite,
//! and the rocket written back by `resolved_toml` reads back to itself.
//!
//! - `bytes`: any bytes (read as UTF-8 with the bad sequences replaced), and bytes drawn from
//!   TOML's punctuation; as JSON too when they parse as JSON.
//! - `documents`: rocket files built from the real keys, with valid and wild values
//!   (`documents.rs`).
//! - `examples`: the files under `examples/` with a few edits (`mutations.rs`).
//! - `json`: rockets as JSON, with edits only JSON can make (`json.rs`).
//!
//! `cargo test` runs each family for 1 500 cases: 1 000 from a fixed seed, then 500 from a
//! random one, which a failure prints with the smallest failing input (written under the
//! target directory) and the command that replays it (`HYDROSTAGE_FUZZ_SEED=0x…
//! HYDROSTAGE_FUZZ_CASES=N cargo test --release -p hydrostage-config --test fuzz NAME`).
//!
//! The ignored `long_run` runs the four in turn, in batches of 2 000 from consecutive seeds,
//! for `HYDROSTAGE_FUZZ_CASES` values (10⁶) or `HYDROSTAGE_FUZZ_MINUTES` minutes (20),
//! whichever comes first, and with `HYDROSTAGE_FUZZ_CORPUS_OUT=DIR` writes the smallest input
//! of every kind of outcome there, from which `tests/fuzz_corpus/` was made (the files named by
//! their kind):
//!
//! ```text
//! HYDROSTAGE_FUZZ_CORPUS_OUT=/tmp/corpus cargo test --release -p hydrostage-config \
//!     --test fuzz long_run -- --ignored --nocapture
//! ```
//!
//! `corpus_keeps_its_outcomes` replays the corpus and checks each file's outcome (`EXPECTED`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod corpus;
mod documents;
mod json;
mod mutations;
mod property;
mod runner;

use std::cell::RefCell;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::strategy::Strategy;

use corpus::{Collector, Expected};
use property::{check, Input};
use runner::{Family, FIXED_SEED};

/// Any bytes, or bytes of TOML's punctuation and a few key letters.
fn bytes() -> BoxedStrategy<Vec<u8>> {
    prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..300),
        "[\\[\\]=\"'a-z_0-9. \n#{},:\\\\-]{0,300}".prop_map(String::into_bytes),
    ]
    .boxed()
}

/// The bytes as TOML text, and as JSON when they are JSON.
fn bytes_inputs(b: &[u8]) -> Vec<Input> {
    let mut inputs = vec![Input::Toml(String::from_utf8_lossy(b).into_owned())];
    if let Ok(v) = serde_json::from_slice::<serde_json::Value>(b) {
        inputs.push(Input::Json(v));
    }
    inputs
}

fn bytes_family() -> Family<BoxedStrategy<Vec<u8>>> {
    Family {
        name: "bytes",
        test: "any_bytes",
        strategy: bytes(),
        inputs: |b| bytes_inputs(b),
    }
}

fn toml_input(text: &str) -> Vec<Input> {
    vec![Input::Toml(text.to_owned())]
}

fn documents_family() -> Family<BoxedStrategy<String>> {
    Family {
        name: "documents",
        test: "generated_rocket_files",
        strategy: documents::document(),
        inputs: |t| toml_input(t),
    }
}

fn examples_family() -> Family<BoxedStrategy<String>> {
    Family {
        name: "examples",
        test: "edited_examples",
        strategy: mutations::mutated_example(mutations::examples()),
        inputs: |t| toml_input(t),
    }
}

fn json_input(v: &serde_json::Value) -> Vec<Input> {
    vec![Input::Json(v.clone())]
}

fn json_family() -> Family<BoxedStrategy<serde_json::Value>> {
    Family {
        name: "json",
        test: "json_rockets",
        strategy: json::json_rocket(),
        inputs: json_input,
    }
}

/// Cases of each family in `cargo test`: from the fixed seed, then from a random one.
const CI_FIXED: u32 = 1_000;
const CI_RANDOM: u32 = 500;

#[test]
fn any_bytes() {
    let met = runner::ci(&bytes_family(), CI_FIXED, CI_RANDOM);
    // One input a value at least: the fixed seed's, whatever HYDROSTAGE_FUZZ_CASES says.
    assert!(met.inputs >= u64::from(CI_FIXED), "{} inputs", met.inputs);
}

#[test]
fn generated_rocket_files() {
    let met = runner::ci(&documents_family(), CI_FIXED, CI_RANDOM);
    // The generator reaches both ends: rockets that read, and many kinds of error.
    assert!(met.rockets > 100, "{} rockets", met.rockets);
    assert!(met.smallest.len() > 30, "{:?}", met.smallest.keys());
}

#[test]
fn edited_examples() {
    let met = runner::ci(&examples_family(), CI_FIXED, CI_RANDOM);
    assert!(met.rockets > 10, "{} rockets", met.rockets);
}

#[test]
fn json_rockets() {
    let met = runner::ci(&json_family(), CI_FIXED, CI_RANDOM);
    assert!(met.rockets > 50, "{} rockets", met.rockets);
}

/// Every corpus file keeps the property and gives its expected outcome, and every file in
/// the folder is listed in `EXPECTED`.
#[test]
fn corpus_keeps_its_outcomes() {
    let expected = corpus::expected();
    let mut listed: Vec<String> = expected.iter().map(|(f, _)| f.clone()).collect();
    listed.sort();
    let mut files: Vec<String> = std::fs::read_dir(corpus::dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f != "EXPECTED")
        .collect();
    files.sort();
    assert_eq!(
        files, listed,
        "files in tests/fuzz_corpus/ vs those EXPECTED lists"
    );
    let mut failures = Vec::new();
    for (file, want) in &expected {
        let got = check(&corpus::input(file)).map(|o| Expected::of(&o));
        match got {
            Ok(got) if got == *want => {}
            Ok(got) => failures.push(format!("{file}: {got}, expected {want}")),
            Err(e) => failures.push(format!("{file}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn env_number(name: &str, default: f64) -> f64 {
    std::env::var(name).map_or(default, |v| {
        v.trim()
            .parse()
            .unwrap_or_else(|e| panic!("{name}={v}: {e}"))
    })
}

/// The long run: the four families in turn, in batches from consecutive seeds, until
/// `HYDROSTAGE_FUZZ_CASES` values (10⁶) or `HYDROSTAGE_FUZZ_MINUTES` minutes (20) are reached.
/// Prints the count, the time, what the runs met and the seed of each batch.
#[test]
#[ignore = "long: minutes of fuzzing; run with --ignored --nocapture"]
fn long_run() {
    let cases = env_number(runner::CASES_VAR, 1e6) as u64;
    let minutes = env_number("HYDROSTAGE_FUZZ_MINUTES", 20.0);
    let base =
        std::env::var(runner::SEED_VAR).map_or(FIXED_SEED ^ 0x5eed, |_| runner::random_seed());
    const BATCH: u32 = 2_000;
    let start = Instant::now();
    let budget = Duration::from_secs_f64(minutes * 60.0);
    let (bytes, documents, examples, json) = (
        bytes_family(),
        documents_family(),
        examples_family(),
        json_family(),
    );
    let mut done: u64 = 0;
    let mut per_family = [0u64; 4];
    let total = RefCell::new(Collector::default());
    let mut batch: u64 = 0;
    while done < cases && start.elapsed() < budget {
        let seed = base.wrapping_add(batch);
        let n = BATCH.min((cases - done) as u32);
        let f = (batch % 4) as usize;
        let result = match f {
            0 => runner::run(&bytes, seed, n, &total),
            1 => runner::run(&documents, seed, n, &total),
            2 => runner::run(&examples, seed, n, &total),
            _ => runner::run(&json, seed, n, &total),
        };
        if let Err(e) = result {
            panic!(
                "after {done} values in {:.0} s (batch {batch}, seed {seed:#x}):\n{e}",
                start.elapsed().as_secs_f64()
            );
        }
        done += u64::from(n);
        per_family[f] += u64::from(n);
        batch += 1;
        if batch.is_multiple_of(40) {
            let t = total.borrow();
            println!(
                "{done} values, {} inputs, {} rockets, {} kinds, in {:.0} s",
                t.inputs,
                t.rockets,
                t.smallest.len(),
                start.elapsed().as_secs_f64()
            );
        }
    }
    let t = total.into_inner();
    println!(
        "long run: {done} values ({} bytes, {} documents, {} examples, {} json) from seeds \
         {base:#x}..{:#x}, {} inputs read ({} rockets), no failure, in {:.1} s",
        per_family[0],
        per_family[1],
        per_family[2],
        per_family[3],
        base.wrapping_add(batch),
        t.inputs,
        t.rockets,
        start.elapsed().as_secs_f64()
    );
    println!(
        "{} kinds of outcome; the longest error: {} characters: {}",
        t.smallest.len(),
        t.longest_error.0,
        t.longest_error.1.chars().take(400).collect::<String>()
    );
    for (kind, (size, _, expected)) in &t.smallest {
        println!("  {size:>7} chars  {expected:<40}  {kind}");
    }
    if let Ok(out) = std::env::var("HYDROSTAGE_FUZZ_CORPUS_OUT") {
        t.write_candidates(std::path::Path::new(&out)).unwrap();
        println!("candidates written to {out}");
    }
}
