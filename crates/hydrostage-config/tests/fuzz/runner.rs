//! Runs a family of inputs through the property with proptest's runner, from a seed: the
//! fixed one, or a random one printed with any failure so that the run can be replayed.

use std::cell::RefCell;
use std::hash::{BuildHasher, Hasher};

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

use super::corpus::Collector;
use super::property::{check, Input};

/// The seed of every CI run ("hydrostg").
pub const FIXED_SEED: u64 = 0x6879_6472_6f73_7467;

/// The environment variable that fixes the "random" seed, to replay a failure.
pub const SEED_VAR: &str = "HYDROSTAGE_FUZZ_SEED";

/// The environment variable that sets the count of cases: of the random seed in a CI test
/// (so that a failure of the long run's batch replays in one), of the whole long run.
pub const CASES_VAR: &str = "HYDROSTAGE_FUZZ_CASES";

/// The seed given in [`SEED_VAR`] (decimal or `0x` hex), else a random one.
pub fn random_seed() -> u64 {
    if let Ok(text) = std::env::var(SEED_VAR) {
        let t = text.trim();
        let parsed = match t.strip_prefix("0x") {
            Some(hex) => u64::from_str_radix(hex, 16),
            None => t.parse(),
        };
        return parsed.unwrap_or_else(|e| panic!("{SEED_VAR}={text}: {e}"));
    }
    // std's hasher keys are random per process: a seed without another dependency.
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(0);
    h.finish()
}

/// A family: a strategy of values and the inputs each value makes.
pub struct Family<S: Strategy> {
    pub name: &'static str,
    pub test: &'static str,
    pub strategy: S,
    pub inputs: fn(&S::Value) -> Vec<Input>,
}

/// Runs `cases` values of `family` from `seed`; every outcome goes to `collector`.
///
/// # Errors
/// The smallest failing input proptest shrank to, written to a file under
/// `CARGO_TARGET_TMPDIR`, with how it failed and how to replay the run.
pub fn run<S: Strategy>(
    family: &Family<S>,
    seed: u64,
    cases: u32,
    collector: &RefCell<Collector>,
) -> Result<(), String> {
    let config = Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes));
    let inputs = family.inputs;
    let result = runner.run(&family.strategy, |value| {
        for input in inputs(&value) {
            let outcome = check(&input).map_err(TestCaseError::fail)?;
            collector.borrow_mut().record(&input, &outcome);
        }
        Ok(())
    });
    match result {
        Ok(()) => Ok(()),
        Err(TestError::Fail(why, value)) => {
            let failing = inputs(&value)
                .into_iter()
                .find(|i| check(i).is_err())
                .unwrap_or_else(|| inputs(&value).remove(0));
            let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
                "fuzz-failure-{}-{seed:#x}.{}",
                family.name,
                failing.extension()
            ));
            let written = match std::fs::write(&path, failing.text()) {
                Ok(()) => format!("written to {}", path.display()),
                Err(e) => format!("not written ({e})"),
            };
            Err(format!(
                "{} inputs: {why}\ninput ({written}): {failing:?}\nreplay: {SEED_VAR}={seed:#x} \
                 {CASES_VAR}={cases} cargo test --release -p hydrostage-config --test fuzz {}",
                family.name, family.test
            ))
        }
        Err(TestError::Abort(why)) => Err(format!("{} inputs: aborted: {why}", family.name)),
    }
}

/// The CI-sized run of `family`: `fixed` cases from [`FIXED_SEED`], then `random` (or
/// [`CASES_VAR`]) from [`random_seed`].
pub fn ci<S: Strategy>(family: &Family<S>, fixed: u32, random: u32) -> Collector {
    let collector = RefCell::new(Collector::default());
    if let Err(e) = run(family, FIXED_SEED, fixed, &collector) {
        panic!("{e}");
    }
    let random = std::env::var(CASES_VAR).map_or(random, |v| {
        v.trim()
            .parse()
            .unwrap_or_else(|e| panic!("{CASES_VAR}={v}: {e}"))
    });
    let seed = random_seed();
    if let Err(e) = run(family, seed, random, &collector) {
        panic!("{e}");
    }
    collector.into_inner()
}
