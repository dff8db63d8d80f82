//! The corpus: inputs worth keeping (the smallest example of every kind of error the runs met,
//! and of a rocket read without one), as files under `tests/fuzz_corpus/`, each with its
//! expected outcome in `tests/fuzz_corpus/EXPECTED`; and the collector that finds them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::property::{kind, Input, Outcome};

/// `tests/fuzz_corpus/`.
pub fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_corpus")
}

/// What a corpus file must give.
#[derive(Debug, Clone, PartialEq)]
pub enum Expected {
    /// A rocket: `ok`.
    Ok,
    /// An error naming this key: `key stage.1.dry_mass`.
    Key(String),
    /// An error naming no key, at this line and column: `at 3:7`.
    At(usize, usize),
    /// An error naming neither (a JSON value that is no object): `unnamed`.
    Unnamed,
}

impl Expected {
    /// Reads one outcome as `EXPECTED` writes it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let text = text.trim();
        match text.split_once(' ') {
            None if text == "ok" => Ok(Self::Ok),
            None if text == "unnamed" => Ok(Self::Unnamed),
            Some(("key", k)) => Ok(Self::Key(k.trim().to_owned())),
            Some(("at", pos)) => {
                let (l, c) = pos
                    .split_once(':')
                    .ok_or_else(|| format!("`{pos}`: expected LINE:COLUMN"))?;
                let n = |s: &str| s.trim().parse::<usize>().map_err(|e| format!("`{s}`: {e}"));
                Ok(Self::At(n(l)?, n(c)?))
            }
            _ => Err(format!(
                "`{text}`: expected `ok`, `key KEY`, `at LINE:COLUMN` or `unnamed`"
            )),
        }
    }

    /// The expectation an outcome meets.
    pub fn of(outcome: &Outcome) -> Self {
        match outcome {
            Outcome::Ok => Self::Ok,
            Outcome::Error(e) => match (&e.key, e.position) {
                (Some(k), _) => Self::Key(k.clone()),
                (None, Some(p)) => Self::At(p.line, p.column),
                (None, None) => Self::Unnamed,
            },
        }
    }
}

impl std::fmt::Display for Expected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Ok => write!(f, "ok"),
            Self::Key(k) => write!(f, "key {k}"),
            Self::At(l, c) => write!(f, "at {l}:{c}"),
            Self::Unnamed => write!(f, "unnamed"),
        }
    }
}

/// `EXPECTED`: `FILE OUTCOME` lines (`#` starts a comment line), in file order.
pub fn expected() -> Vec<(String, Expected)> {
    let path = dir().join("EXPECTED");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(i, l)| {
            let (file, outcome) = l
                .trim()
                .split_once(char::is_whitespace)
                .unwrap_or_else(|| panic!("EXPECTED line {}: `{l}`: FILE OUTCOME", i + 1));
            let outcome =
                Expected::parse(outcome).unwrap_or_else(|e| panic!("EXPECTED line {}: {e}", i + 1));
            (file.to_owned(), outcome)
        })
        .collect()
}

/// The input a corpus file holds: a `.toml` file's text, or a `.json` file's value.
pub fn input(file: &str) -> Input {
    let path = dir().join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => Input::Toml(text),
        Some("json") => Input::Json(
            serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        ),
        _ => panic!("{}: a corpus file is .toml or .json", path.display()),
    }
}

/// What the runs met: how many inputs of each outcome, and the smallest input of each kind.
#[derive(Default)]
pub struct Collector {
    /// Inputs read.
    pub inputs: u64,
    /// Of which read as a rocket.
    pub rockets: u64,
    /// The smallest input (in characters) of each kind, with its outcome.
    pub smallest: BTreeMap<String, (usize, Input, Expected)>,
    /// The longest error message, in characters, and the error.
    pub longest_error: (usize, String),
}

impl Collector {
    /// Counts `input` and keeps it if it is the smallest of its kind so far.
    pub fn record(&mut self, input: &Input, outcome: &Outcome) {
        self.inputs += 1;
        let kind = match outcome {
            Outcome::Ok => {
                self.rockets += 1;
                kind(input, outcome)
            }
            Outcome::Error(e) => {
                let shown = e.to_string();
                let n = shown.chars().count();
                if n > self.longest_error.0 {
                    self.longest_error = (n, shown);
                }
                kind(input, outcome)
            }
        };
        let size = input.text().chars().count();
        let smaller = self.smallest.get(&kind).is_none_or(|(s, _, _)| size < *s);
        if smaller {
            self.smallest
                .insert(kind, (size, input.clone(), Expected::of(outcome)));
        }
    }

    /// Writes every kind's smallest input to `out` as `NNN.toml` / `NNN.json`, with
    /// `CANDIDATES` listing each file's outcome and kind, for choosing what joins the corpus.
    pub fn write_candidates(&self, out: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(out)?;
        let mut list = String::new();
        for (i, (kind, (size, input, expected))) in self.smallest.iter().enumerate() {
            let file = format!("{i:03}.{}", input.extension());
            std::fs::write(out.join(&file), input.text())?;
            list += &format!("{file}\t{expected}\t{size} chars\t{kind}\n");
        }
        std::fs::write(out.join("CANDIDATES"), list)
    }
}
