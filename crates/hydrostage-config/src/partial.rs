//! What a shard's partial result says about its study, so that every front end refuses to
//! merge parts of different studies with the same message.
//!
//! A [`Study`] is the rocket as resolved (the rocket file that [`resolved_toml`] writes: the
//! rocket, its environment and every simulation setting, overrides included) and the
//! study's own definition (a sweep's axes and values, a Monte Carlo's inputs and their
//! distributions), each number written so that it reads back bit for bit. The library
//! checks the rest (shards, seed, sample count: `hydrostage::studies::MergeError`).

use hydrostage::studies::{Sweep, Uncertain};
use serde::{Deserialize, Serialize};

use crate::{resolved_toml, LoadedRocket};

/// What identifies a study: parts whose studies differ are never merged.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Study {
    /// `sweep` or `montecarlo`.
    pub kind: String,
    /// The rocket file of the rocket flown, resolved (plain SI, every setting written).
    pub rocket: String,
    /// The study's definition, one line per axis or input (and per front-end option that
    /// changes its output).
    pub definition: Vec<String>,
}

impl Study {
    /// A sweep of `loaded`.
    pub fn sweep(loaded: &LoadedRocket, sweep: &Sweep) -> Self {
        let definition = sweep
            .axes()
            .iter()
            .map(|a| {
                let values: Vec<String> = a.values().iter().map(|v| v.to_string()).collect();
                format!("{} = {}", a.variable(), values.join(", "))
            })
            .collect();
        Self {
            kind: "sweep".into(),
            rocket: resolved_toml(loaded),
            definition,
        }
    }

    /// A Monte Carlo of `loaded` with `inputs` drawn.
    pub fn monte_carlo(loaded: &LoadedRocket, inputs: &[Uncertain]) -> Self {
        Self {
            kind: "montecarlo".into(),
            rocket: resolved_toml(loaded),
            definition: inputs
                .iter()
                .map(|u| format!("{} ~ {}", u.variable, u.distribution))
                .collect(),
        }
    }
}

/// Checks that every part's study is the first part's; `name(i)` names part `i`.
///
/// # Errors
/// The first part whose study differs, and how: its kind, the first line of the resolved
/// rocket that differs, or the first line of the definition.
pub fn same_study(studies: &[&Study], name: &dyn Fn(usize) -> String) -> Result<(), String> {
    let Some(first) = studies.first() else {
        return Ok(());
    };
    for (i, s) in studies.iter().enumerate().skip(1) {
        let (a, b) = (name(0), name(i));
        let lead = format!("{b} and {a} are parts of different studies");
        if s.kind != first.kind {
            return Err(format!("{lead}: {b} is a {}, {a} a {}", s.kind, first.kind));
        }
        if s.rocket != first.rocket {
            let (line, x, y) = first_difference(&first.rocket, &s.rocket);
            return Err(format!(
                "{lead}: their rockets differ (resolved, line {line}: `{y}` in {b}, `{x}` in {a})"
            ));
        }
        if s.definition != first.definition {
            let what = if s.kind == "sweep" {
                "parameters"
            } else {
                "inputs"
            };
            // The first line that differs (one list may be a prefix of the other).
            let k = (0..)
                .find(|&k| first.definition.get(k) != s.definition.get(k))
                .unwrap_or(0);
            let line = |d: &Study| {
                d.definition
                    .get(k)
                    .map_or("nothing".into(), |l| format!("`{l}`"))
            };
            return Err(format!(
                "{lead}: their {what} differ ({} in {b}, {} in {a})",
                line(s),
                line(first)
            ));
        }
    }
    Ok(())
}

/// The first line (from 1) at which `a` and `b` differ, and that line of each (its runs of
/// spaces made one).
fn first_difference(a: &str, b: &str) -> (usize, String, String) {
    let (mut la, mut lb) = (a.lines(), b.lines());
    let squeeze = |l: Option<&str>| {
        l.map_or("(the end)".into(), |l| {
            l.split_whitespace().collect::<Vec<_>>().join(" ")
        })
    };
    let mut n = 0;
    loop {
        n += 1;
        match (la.next(), lb.next()) {
            (Some(x), Some(y)) if x == y => continue,
            (x, y) => return (n, squeeze(x), squeeze(y)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydrostage::studies::{Axis, Distribution, ParamPath};

    fn p(s: &str) -> ParamPath {
        ParamPath::parse(s).unwrap()
    }

    #[test]
    fn studies_of_other_rockets_or_definitions_are_told_apart() {
        let table1 = crate::builtin_table1();
        let mut other = table1.clone();
        other.settings.dt = 0.00025;
        let axis =
            |v: &[f64]| Sweep::One(Axis::list(p("stage.1.water_volume"), v.to_vec()).unwrap());
        let input = |sd| Uncertain {
            variable: p("stage.*.pressure").into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd,
            },
        };
        let name = |i: usize| ["a.json", "b.json", "c.json"][i].to_owned();
        let a = Study::sweep(&table1, &axis(&[4e-4, 5.5e-4, 7e-4]));
        assert_eq!(
            a.definition,
            ["stage.1.water_volume = 0.0004, 0.00055, 0.0007"]
        );
        assert_eq!(same_study(&[&a, &a.clone(), &a.clone()], &name), Ok(()));

        let e = same_study(
            &[
                &a,
                &a.clone(),
                &Study::sweep(&other, &axis(&[4e-4, 5.5e-4, 7e-4])),
            ],
            &name,
        );
        assert_eq!(
            e.unwrap_err(),
            "c.json and a.json are parts of different studies: their rockets differ \
             (resolved, line 17: `dt = 0.00025 # s, euler only` in c.json, \
             `dt = 0.0005 # s, euler only` in a.json)"
        );
        let e = same_study(
            &[&a, &Study::sweep(&table1, &axis(&[4e-4, 5.5e-4, 7.1e-4]))],
            &name,
        )
        .unwrap_err();
        assert!(
            e.starts_with(
                "b.json and a.json are parts of different studies: their parameters differ"
            ),
            "{e}"
        );
        let m = Study::monte_carlo(&table1, &[input(5000.0)]);
        assert_eq!(
            m.definition,
            ["stage.*.pressure ~ normal(mean 810400, sd 5000)"]
        );
        let e = same_study(&[&a, &m], &name).unwrap_err();
        assert!(e.ends_with("b.json is a montecarlo, a.json a sweep"), "{e}");
        let e = same_study(&[&m, &Study::monte_carlo(&table1, &[input(5001.0)])], &name);
        assert_eq!(
            e.unwrap_err(),
            "b.json and a.json are parts of different studies: their inputs differ \
             (`stage.*.pressure ~ normal(mean 810400, sd 5001)` in b.json, \
             `stage.*.pressure ~ normal(mean 810400, sd 5000)` in a.json)"
        );
        let more = Study::monte_carlo(&table1, &[input(5000.0), input(1.0)]);
        let e = same_study(&[&m, &more], &name).unwrap_err();
        assert!(
            e.ends_with(
                "(`stage.*.pressure ~ normal(mean 810400, sd 1)` in b.json, nothing in a.json)"
            ),
            "{e}"
        );
    }
}
