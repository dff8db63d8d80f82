//! Shards: a study's points split into N parts that run apart (on other machines, under a
//! distributed engine) and merge back into the result of the study run whole, exactly.
//!
//! **Which points.** Shard K of N (K counted from 1, as the stages are) of a study of P
//! points holds the contiguous indices `⌊(K − 1) P / N⌋ ≤ i < ⌊K P / N⌋`: the shards' sizes
//! differ by at most one, and together they hold every index once. Contiguous rather than
//! strided because a shard's rows are then one block of the whole study's rows, in order (a
//! shard's CSV is a slice of the whole one, and a merge is a concatenation that a missing
//! or repeated part cannot slip through: the blocks must tile 0..P), and a shard is named by
//! two numbers. What strided shards would do better, balance a sweep whose flights grow
//! costlier along its axis, is better done by cutting more shards than there are workers:
//! the engine hands the next one to whichever worker is free.
//!
//! **Exactly.** A sweep's point and a Monte Carlo's sample depend on their index alone (a
//! sample's draws on the seed and its index: [`montecarlo`](super::montecarlo)), so a shard
//! flies exactly the flights the whole study flies there; rows merge by concatenation, and
//! the Monte Carlo's statistics merge exactly ([`statistics`](super::statistics)).

use std::fmt;
use std::ops::Range;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Shard K of N of a study (K from 1): see the module docs for the points it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Shard {
    number: usize,
    count: usize,
}

impl Shard {
    /// The whole study: shard 1 of 1.
    pub const WHOLE: Self = Self {
        number: 1,
        count: 1,
    };

    /// Shard `number` (K, from 1) of `count` (N).
    ///
    /// # Errors
    /// N = 0, K = 0 or K > N.
    pub fn new(number: usize, count: usize) -> Result<Self, ShardError> {
        let problem = if count == 0 {
            Some("N = 0: a study is cut into at least 1 shard".to_owned())
        } else if number == 0 {
            Some("K = 0: shards are counted from 1".to_owned())
        } else if number > count {
            Some(format!("K = {number} is more than N = {count}"))
        } else {
            None
        };
        match problem {
            Some(problem) => Err(ShardError {
                text: format!("{number}/{count}"),
                problem,
            }),
            None => Ok(Self { number, count }),
        }
    }

    /// K, from 1.
    pub fn number(&self) -> usize {
        self.number
    }

    /// N.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether this is the whole study (1 of 1).
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }

    /// The indices this shard holds of a study of `points` points.
    pub fn range(&self, points: usize) -> Range<usize> {
        let at = |k: usize| (k as u128 * points as u128 / self.count as u128) as usize;
        at(self.number - 1)..at(self.number)
    }
}

impl Default for Shard {
    fn default() -> Self {
        Self::WHOLE
    }
}

impl fmt::Display for Shard {
    /// `K/N`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    /// Reads `K/N`, whole numbers with 1 ≤ K ≤ N (spaces around them allowed).
    fn from_str(text: &str) -> Result<Self, ShardError> {
        let fail = |problem: String| ShardError {
            text: text.to_owned(),
            problem,
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| fail("no `/` between K and N".into()))?;
        let whole = |name: &str, s: &str| {
            s.trim().parse::<usize>().map_err(|_| {
                fail(format!(
                    "{name} = \"{}\" is not a whole number",
                    s.trim().chars().take(24).collect::<String>()
                ))
            })
        };
        let (k, n) = (whole("K", k)?, whole("N", n)?);
        Self::new(k, n).map_err(|e| fail(e.problem))
    }
}

impl Serialize for Shard {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Shard {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// A shard that is not one: its text and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShardError {
    /// The shard as given, e.g. `3/x`.
    pub text: String,
    /// What is wrong, e.g. `N = "x" is not a whole number`.
    pub problem: String,
}

impl fmt::Display for ShardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "shard \"{}\": {}; expected K/N, shard K of N with whole numbers 1 ≤ K ≤ N \
             (counted from 1), e.g. 2/8",
            self.text, self.problem
        )
    }
}

impl std::error::Error for ShardError {}

/// Why parts cannot be merged into the result of one study. Parts are named by their
/// position in the list (from 0); [`MergeError::describe`] words the message with the
/// caller's names for them (file names), [`Display`](fmt::Display) as `part 1`, `part 2`...
#[derive(Debug, Clone, PartialEq)]
pub enum MergeError {
    /// No parts at all.
    NoParts,
    /// A part is of a different study than the first part.
    Differs {
        /// The part.
        part: usize,
        /// What differs: `seed`, `samples`, `number of shards N`, `columns`, ...
        what: String,
        /// Its value in that part.
        value: String,
        /// Its value in the first part.
        first: String,
    },
    /// Two parts are the same shard.
    Duplicate {
        /// The shard.
        shard: Shard,
        /// The parts that are both it.
        parts: (usize, usize),
    },
    /// Shards of the study are missing.
    Missing {
        /// The first missing shard numbers (at most 10).
        numbers: Vec<usize>,
        /// How many are missing.
        missing: usize,
        /// N.
        count: usize,
    },
    /// A part does not hold what its shard holds.
    Range {
        /// The part.
        part: usize,
        /// Its shard.
        shard: Shard,
        /// What it should hold: the indices of that shard's points or samples.
        expected: Range<usize>,
        /// How many it holds.
        found: usize,
        /// What it holds: `points` (a sweep) or `samples` (a Monte Carlo).
        unit: &'static str,
    },
    /// A part's content cannot be what a shard wrote.
    Corrupt {
        /// The part.
        part: usize,
        /// The key at fault, e.g. `figures.apogee_m.sum`.
        field: String,
        /// What is wrong with it.
        problem: String,
    },
}

impl MergeError {
    /// The message, naming part `i` by `name(i)` (a file name, say).
    pub fn describe(&self, name: &dyn Fn(usize) -> String) -> String {
        match self {
            Self::NoParts => "nothing to merge: give the partial results of every shard".into(),
            Self::Differs {
                part,
                what,
                value,
                first,
            } => format!(
                "{} and {} are parts of different studies: {what} {value} in {}, {first} in {}",
                name(*part),
                name(0),
                name(*part),
                name(0)
            ),
            Self::Duplicate { shard, parts } => format!(
                "shard {shard} is given twice: {} and {}",
                name(parts.0),
                name(parts.1)
            ),
            Self::Missing {
                numbers,
                missing,
                count,
            } => {
                let list: Vec<String> = numbers.iter().map(|k| format!("{k}/{count}")).collect();
                let more = if *missing > numbers.len() {
                    format!(" and {} more", missing - numbers.len())
                } else {
                    String::new()
                };
                format!(
                    "missing {}: {}{more}; a merge needs every shard 1/{count} to \
                     {count}/{count} once",
                    if *missing == 1 { "shard" } else { "shards" },
                    list.join(", ")
                )
            }
            Self::Range {
                part,
                shard,
                expected,
                found,
                unit,
            } => format!(
                "{} holds {found} {unit}, but shard {shard} holds {} (indices {}..{}): it is not \
                 that shard's output as written",
                name(*part),
                expected.len(),
                expected.start,
                expected.end
            ),
            Self::Corrupt {
                part,
                field,
                problem,
            } => format!("{}: {field}: {problem}", name(*part)),
        }
    }
}

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(&|i| format!("part {}", i + 1)))
    }
}

impl std::error::Error for MergeError {}

/// Checks that `shards` (one per part, in the parts' order) are every shard of one study
/// exactly once, and returns the parts' positions in shard order.
///
/// # Errors
/// [`MergeError::NoParts`], [`MergeError::Differs`] (a different N),
/// [`MergeError::Duplicate`] or [`MergeError::Missing`].
pub fn tile(shards: &[Shard]) -> Result<Vec<usize>, MergeError> {
    let Some(first) = shards.first() else {
        return Err(MergeError::NoParts);
    };
    let count = first.count();
    let mut order: std::collections::BTreeMap<usize, usize> = Default::default();
    for (part, shard) in shards.iter().enumerate() {
        if shard.count() != count {
            return Err(MergeError::Differs {
                part,
                what: "the number of shards N".into(),
                value: format!("{} (shard {shard})", shard.count()),
                first: format!("{count} (shard {first})"),
            });
        }
        if let Some(&earlier) = order.get(&shard.number()) {
            return Err(MergeError::Duplicate {
                shard: *shard,
                parts: (earlier, part),
            });
        }
        order.insert(shard.number(), part);
    }
    if order.len() < count {
        let numbers = (1..=count)
            .filter(|k| !order.contains_key(k))
            .take(10)
            .collect();
        return Err(MergeError::Missing {
            numbers,
            missing: count - order.len(),
            count,
        });
    }
    Ok(order.into_values().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_every_index_once_in_order_with_sizes_within_one() {
        for points in [0, 1, 2, 7, 100, 101, 1000] {
            for count in [1, 2, 3, 7, 8, 200] {
                let mut next = 0;
                let mut sizes = Vec::new();
                for k in 1..=count {
                    let r = Shard::new(k, count).unwrap().range(points);
                    assert_eq!(r.start, next, "{k}/{count} of {points}");
                    next = r.end;
                    sizes.push(r.len());
                }
                assert_eq!(next, points);
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1, "{count} shards of {points}: {sizes:?}");
            }
        }
        assert_eq!(Shard::WHOLE.range(10), 0..10);
        let big = Shard::new(usize::MAX, usize::MAX).unwrap();
        assert_eq!(big.range(usize::MAX), usize::MAX - 1..usize::MAX);
    }

    #[test]
    fn shard_text_reads_and_bad_shards_say_what_is_wrong() {
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
        assert_eq!(" 3 / 3 ".parse::<Shard>().unwrap().to_string(), "3/3");
        for (text, problem) in [
            ("0/3", "K = 0: shards are counted from 1"),
            ("4/3", "K = 4 is more than N = 3"),
            ("1/0", "N = 0: a study is cut into at least 1 shard"),
            ("3/x", "N = \"x\" is not a whole number"),
            ("-1/3", "K = \"-1\" is not a whole number"),
            ("3", "no `/` between K and N"),
        ] {
            let e = text.parse::<Shard>().unwrap_err();
            assert_eq!(e.problem, problem, "{text}");
            let message = e.to_string();
            assert!(
                message.starts_with(&format!("shard \"{text}\": {problem}; expected K/N")),
                "{message}"
            );
        }
        assert_eq!(Shard::new(0, 3).unwrap_err().text, "0/3");
    }

    #[test]
    fn tiling_refuses_other_counts_duplicates_and_gaps() {
        let s = |k, n| Shard::new(k, n).unwrap();
        assert_eq!(tile(&[s(2, 3), s(3, 3), s(1, 3)]), Ok(vec![2, 0, 1]));
        assert_eq!(tile(&[]), Err(MergeError::NoParts));
        let e = tile(&[s(1, 3), s(2, 4)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "part 2 and part 1 are parts of different studies: the number of shards N \
             4 (shard 2/4) in part 2, 3 (shard 1/3) in part 1"
        );
        let e = tile(&[s(1, 3), s(2, 3), s(1, 3)]).unwrap_err();
        assert_eq!(e.to_string(), "shard 1/3 is given twice: part 1 and part 3");
        let e = tile(&[s(1, 3), s(3, 3)]).unwrap_err();
        assert_eq!(
            e.describe(&|i| ["a.json", "b.json"][i].to_owned()),
            "missing shard: 2/3; a merge needs every shard 1/3 to 3/3 once"
        );
        let e = tile(&[s(5, 100)]).unwrap_err();
        assert!(e.to_string().starts_with(
            "missing shards: 1/100, 2/100, 3/100, 4/100, 6/100, 7/100, 8/100, 9/100, 10/100, \
             11/100 and 89 more; a merge"
        ));
    }
}
