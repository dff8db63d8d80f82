//! Streaming statistics in flat memory: running moments and a relative-error quantile
//! sketch.
//!
//! **Percentiles.** A log-bucketed histogram in the manner of DDSketch (Masson, Rim & Lee,
//! VLDB 2019): a value `x > 0` falls in bucket `i = ⌈ln x / ln γ⌉` with
//! `γ = (1 + α) / (1 − α)`, negative values in a mirrored set of buckets, and zero (and
//! subnormals) in a bucket of its own. A bucket stands for `2 γ^i / (γ + 1)`, which is within
//! the relative accuracy `α` of every value in it, so the reported p-th percentile is within
//! `α |x|` of the exact nearest-rank percentile `x` (the `⌈p N⌉`-th smallest of N values).
//! The counts are integers, so the sketch is exact to merge, in any order. Memory depends on
//! the range of the values (about `ln(max / min) / (2 α)` buckets at most), not on their
//! number: 1e-4 over a range of 1 to 100 is at most about 23 000 buckets. The counts sit in
//! a dense window of at most 16 384 consecutive buckets per sign (128 KiB; an insert is an
//! index, not a search), and those outside it in a sorted map, one entry per bucket in use.
//!
//! **Moments.** Exact sums of the values and of their squares (fixed-point integers wide
//! enough for any finite `f64`): the mean and the variance are the exact ones rounded once
//! to the nearest `f64` (the standard deviation is that variance's `f64` square root),
//! whatever the order of the values. So the statistics are bit-identical whatever the
//! number of threads, and a study split into shards whose [`RunningStats`] are merged
//! ([`RunningStats::merge`]) has the very bits of the study run whole. The extremes are
//! taken in IEEE total order (−0 below +0), for the same reason.
//!
//! **State.** [`RunningStats::state`] writes everything as a [`StatsState`] (plain numbers and
//! text: the sums as exact hexadecimal integers, the sketch's counts), and
//! [`RunningStats::from_state`] reads it back, checked, so that the partial statistics of a
//! shard can travel as JSON and be merged elsewhere.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::exact::ExactMoments;
use crate::error::ValidationError;

/// Quantiles to a relative accuracy, in memory that does not grow with the count.
#[derive(Debug, Clone, PartialEq)]
pub struct QuantileSketch {
    relative_accuracy: f64,
    ln_gamma: f64,
    positive: Store,
    negative: Store,
    zeros: u64,
    count: u64,
}

/// The counts of one sign's buckets, by key: a dense window of consecutive keys where
/// the values mostly are (an index per insert, no search), and a sorted map for keys
/// outside it, so that a far outlier costs one map entry, not a window stretched to reach
/// it. Written here because the sketch needs both halves in key order; equal stores are
/// those with equal counts, however they are laid out.
#[derive(Debug, Clone, Default)]
struct Store {
    /// The key of `dense[0]`.
    offset: i32,
    /// Counts of the keys `offset..offset + dense.len()` (zeros included).
    dense: Vec<u64>,
    /// Counts of keys outside the dense window only.
    sparse: BTreeMap<i32, u64>,
}

impl Store {
    /// Most keys the dense window spans (128 KiB of counts).
    const DENSE_MAX: i64 = 1 << 14;
    /// Keys spanned by a new window.
    const DENSE_MIN: i64 = 64;

    /// The dense window's keys, as `[lo, hi)`.
    fn window(&self) -> (i64, i64) {
        let lo = i64::from(self.offset);
        (lo, lo + self.dense.len() as i64)
    }

    fn add(&mut self, key: i32, n: u64) {
        if n == 0 {
            return;
        }
        let (lo, hi) = self.window();
        let k = i64::from(key);
        if (lo..hi).contains(&k) || self.grow_to(k) {
            let (lo, _) = self.window();
            self.dense[(k - lo) as usize] += n;
        } else {
            *self.sparse.entry(key).or_insert(0) += n;
        }
    }

    /// Widens the dense window to hold key `k` (at least doubling it), if it can stay within
    /// [`Store::DENSE_MAX`] keys; moves the map's keys that fall inside it.
    fn grow_to(&mut self, k: i64) -> bool {
        let (lo, hi) = self.window();
        let (new_lo, new_hi) = if self.dense.is_empty() {
            let lo = k - Self::DENSE_MIN / 2;
            (lo, lo + Self::DENSE_MIN)
        } else {
            let needed = hi.max(k + 1) - lo.min(k);
            if needed > Self::DENSE_MAX {
                return false;
            }
            let span = needed.max(2 * (hi - lo)).min(Self::DENSE_MAX);
            if k < lo {
                (hi - span, hi)
            } else {
                (lo, lo + span)
            }
        };
        // Keys are within ±2^29 (QuantileSketch::key), so the window fits an i32.
        let (Ok(offset), Ok(_)) = (i32::try_from(new_lo), i32::try_from(new_hi)) else {
            return false;
        };
        let mut dense = vec![0; (new_hi - new_lo) as usize];
        for (i, &n) in self.dense.iter().enumerate() {
            dense[(lo - new_lo) as usize + i] = n;
        }
        self.sparse.retain(|&key, n| {
            let key = i64::from(key);
            if (new_lo..new_hi).contains(&key) {
                dense[(key - new_lo) as usize] += *n;
                false
            } else {
                true
            }
        });
        self.offset = offset;
        self.dense = dense;
        true
    }

    /// The keys in use and their counts, in increasing key order.
    fn iter(&self) -> impl DoubleEndedIterator<Item = (i32, u64)> + '_ {
        let offset = self.offset;
        let end = i32::try_from(self.window().1).unwrap_or(i32::MAX);
        let pair = |(&k, &n): (&i32, &u64)| (k, n);
        let dense = self
            .dense
            .iter()
            .enumerate()
            .filter(|&(_, &n)| n > 0)
            .map(move |(i, &n)| (offset + i as i32, n));
        self.sparse
            .range(..offset)
            .map(pair)
            .chain(dense)
            .chain(self.sparse.range(end..).map(pair))
    }

    /// Number of keys in use.
    fn len(&self) -> usize {
        self.sparse.len() + self.dense.iter().filter(|&&n| n > 0).count()
    }
}

impl PartialEq for Store {
    fn eq(&self, other: &Self) -> bool {
        self.iter().eq(other.iter())
    }
}

impl QuantileSketch {
    /// Smallest relative accuracy accepted.
    pub const MIN_RELATIVE_ACCURACY: f64 = 1e-6;
    /// Largest relative accuracy accepted.
    pub const MAX_RELATIVE_ACCURACY: f64 = 0.1;
    /// Bucket keys are within ± this: |ln x / ln γ| < 709 / 2e-6 (|ln x| for normal x over the
    /// smallest ln γ accepted) < 2^29.
    const KEY_LIMIT: i64 = 1 << 29;

    /// An empty sketch whose quantiles are within `relative_accuracy` (α) of the exact ones.
    ///
    /// # Errors
    /// α outside [1e-6, 0.1].
    pub fn new(relative_accuracy: f64) -> Result<Self, ValidationError> {
        let a = relative_accuracy;
        if !(Self::MIN_RELATIVE_ACCURACY..=Self::MAX_RELATIVE_ACCURACY).contains(&a) {
            return Err(ValidationError::new(
                "percentile_relative_accuracy",
                a,
                "a number from 1e-6 to 0.1",
            ));
        }
        Ok(Self {
            relative_accuracy: a,
            ln_gamma: libm::log((1.0 + a) / (1.0 - a)),
            positive: Store::default(),
            negative: Store::default(),
            zeros: 0,
            count: 0,
        })
    }

    /// The relative accuracy α.
    pub fn relative_accuracy(&self) -> f64 {
        self.relative_accuracy
    }

    /// How many values were inserted.
    pub fn count(&self) -> u64 {
        self.count
    }

    fn key(&self, magnitude: f64) -> i32 {
        // |x| >= f64::MIN_POSITIVE here, so |ln x / ln γ| < 709 / 2e-6 < 2^31.
        (libm::log(magnitude) / self.ln_gamma).ceil() as i32
    }

    /// Adds `x`; a value that is not finite is ignored (returns `false`).
    pub fn insert(&mut self, x: f64) -> bool {
        if !x.is_finite() {
            return false;
        }
        if x.abs() < f64::MIN_POSITIVE {
            self.zeros += 1;
        } else {
            let k = self.key(x.abs());
            let store = if x > 0.0 {
                &mut self.positive
            } else {
                &mut self.negative
            };
            store.add(k, 1);
        }
        self.count += 1;
        true
    }

    /// Adds every value of `other` (exact: counts add).
    ///
    /// # Errors
    /// The two sketches have different relative accuracies.
    pub fn merge(&mut self, other: &Self) -> Result<(), ValidationError> {
        if other.relative_accuracy != self.relative_accuracy {
            return Err(ValidationError::new(
                "percentile_relative_accuracy",
                other.relative_accuracy,
                format!("the same as this sketch's ({})", self.relative_accuracy),
            ));
        }
        for (k, n) in other.positive.iter() {
            self.positive.add(k, n);
        }
        for (k, n) in other.negative.iter() {
            self.negative.add(k, n);
        }
        self.zeros += other.zeros;
        self.count += other.count;
        Ok(())
    }

    fn value(&self, key: i32) -> f64 {
        let gamma = libm::exp(self.ln_gamma);
        2.0 * libm::exp(f64::from(key) * self.ln_gamma) / (gamma + 1.0)
    }

    /// The nearest-rank `q`-quantile (the `⌈q N⌉`-th smallest value, at least the first),
    /// to within the relative accuracy; `None` when empty or `q` is outside [0, 1].
    pub fn quantile(&self, q: f64) -> Option<f64> {
        if self.count == 0 || !(0.0..=1.0).contains(&q) {
            return None;
        }
        let rank = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0;
        for (k, n) in self.negative.iter().rev() {
            seen += n;
            if seen >= rank {
                return Some(-self.value(k));
            }
        }
        seen += self.zeros;
        if seen >= rank {
            return Some(0.0);
        }
        for (k, n) in self.positive.iter() {
            seen += n;
            if seen >= rank {
                return Some(self.value(k));
            }
        }
        None
    }

    /// Number of buckets in use (a measure of the memory held).
    pub fn buckets(&self) -> usize {
        self.positive.len() + self.negative.len() + usize::from(self.zeros > 0)
    }
}

/// Count, mean, standard deviation, extremes and percentiles of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// What the values are, e.g. `apogee_m` or `stage.1.water_volume`.
    pub name: String,
    /// How many values.
    pub count: u64,
    /// Mean (NaN when there are none).
    pub mean: f64,
    /// Sample standard deviation, with `count − 1` (NaN for fewer than two values).
    pub std: f64,
    /// Smallest value (NaN when there are none).
    pub min: f64,
    /// Largest value (NaN when there are none).
    pub max: f64,
    /// 5th percentile, nearest rank, to the stated relative accuracy (NaN when empty).
    pub p5: f64,
    /// Median, likewise.
    pub p50: f64,
    /// 95th percentile, likewise.
    pub p95: f64,
}

/// Running moments, extremes and a [`QuantileSketch`] of a stream of values.
#[derive(Debug, Clone, PartialEq)]
pub struct RunningStats {
    moments: ExactMoments,
    min: f64,
    max: f64,
    sketch: QuantileSketch,
}

/// Everything a [`RunningStats`] holds, as plain numbers and text (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StatsState {
    /// How many values.
    pub count: u64,
    /// Σx exactly: a signed hexadecimal integer in units of 2^−1074, `0x…p-1074`.
    pub sum: String,
    /// Σx² exactly: likewise in units of 2^−2148, `0x…p-2148`.
    pub sum_of_squares: String,
    /// The smallest value (none when empty).
    pub min: Option<f64>,
    /// The largest value (none when empty).
    pub max: Option<f64>,
    /// The sketch's count of zeros.
    pub zeros: u64,
    /// The sketch's positive buckets: runs of consecutive keys, `KEY:COUNT,COUNT,...`,
    /// separated by spaces, keys increasing.
    pub positive: String,
    /// The sketch's negative buckets (keys of |x|), likewise.
    pub negative: String,
}

impl RunningStats {
    /// Empty, with percentiles to `relative_accuracy`.
    ///
    /// # Errors
    /// As [`QuantileSketch::new`].
    pub fn new(relative_accuracy: f64) -> Result<Self, ValidationError> {
        Ok(Self {
            moments: ExactMoments::new(),
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sketch: QuantileSketch::new(relative_accuracy)?,
        })
    }

    /// Adds `x`; a value that is not finite is ignored.
    pub fn push(&mut self, x: f64) {
        if !self.sketch.insert(x) {
            return;
        }
        self.moments.add(x);
        self.take_extremes(x, x);
    }

    fn take_extremes(&mut self, lo: f64, hi: f64) {
        if lo.total_cmp(&self.min).is_lt() {
            self.min = lo;
        }
        if hi.total_cmp(&self.max).is_gt() {
            self.max = hi;
        }
    }

    /// Adds every value of `other`: exact, so any grouping of the same values merges to
    /// the same statistics, bit for bit.
    ///
    /// # Errors
    /// The two have different percentile accuracies.
    pub fn merge(&mut self, other: &Self) -> Result<(), ValidationError> {
        self.sketch.merge(&other.sketch)?;
        self.moments.merge(&other.moments);
        if other.count() > 0 {
            self.take_extremes(other.min, other.max);
        }
        Ok(())
    }

    /// How many values.
    pub fn count(&self) -> u64 {
        self.moments.count()
    }

    /// The relative accuracy of the percentiles.
    pub fn relative_accuracy(&self) -> f64 {
        self.sketch.relative_accuracy()
    }

    /// The summary, named `name`.
    pub fn summary(&self, name: impl Into<String>) -> Stats {
        let empty = self.count() == 0;
        let or_nan = |v: f64| if empty { f64::NAN } else { v };
        let pct = |q: f64| {
            self.sketch
                .quantile(q)
                .map_or(f64::NAN, |v| v.clamp(self.min, self.max))
        };
        Stats {
            name: name.into(),
            count: self.count(),
            mean: self.moments.mean(),
            std: self.moments.variance().sqrt(),
            min: or_nan(self.min),
            max: or_nan(self.max),
            p5: pct(0.05),
            p50: pct(0.5),
            p95: pct(0.95),
        }
    }

    /// Everything held, as plain numbers and text.
    pub fn state(&self) -> StatsState {
        let some = |v: f64| (self.count() > 0).then_some(v);
        StatsState {
            count: self.count(),
            sum: self.moments.sum_text(),
            sum_of_squares: self.moments.squares_text(),
            min: some(self.min),
            max: some(self.max),
            zeros: self.sketch.zeros,
            positive: runs_text(&self.sketch.positive),
            negative: runs_text(&self.sketch.negative),
        }
    }

    /// The statistics `state` describes, with percentiles to `relative_accuracy`.
    ///
    /// # Errors
    /// An invalid accuracy (as [`QuantileSketch::new`], named `percentile_relative_accuracy`),
    /// or a state that no stream of values has: the key of `state` at fault (`sum`,
    /// `min`, `positive`, ...) and what is wrong with it.
    pub fn from_state(
        relative_accuracy: f64,
        state: &StatsState,
    ) -> Result<Self, (String, String)> {
        let sketch_error = |e: ValidationError| (e.field.clone(), e.to_string());
        let mut sketch = QuantileSketch::new(relative_accuracy).map_err(sketch_error)?;
        let moments = ExactMoments::from_text(state.count, &state.sum, &state.sum_of_squares)
            .map_err(|(k, m)| (k.to_owned(), m))?;
        sketch.positive = parse_runs(&state.positive).map_err(|m| ("positive".to_owned(), m))?;
        sketch.negative = parse_runs(&state.negative).map_err(|m| ("negative".to_owned(), m))?;
        sketch.zeros = state.zeros;
        let buckets = |s: &Store| s.iter().try_fold(0u64, |a, (_, n)| a.checked_add(n));
        let total = buckets(&sketch.positive)
            .zip(buckets(&sketch.negative))
            .and_then(|(p, n)| p.checked_add(n)?.checked_add(state.zeros));
        if total != Some(state.count) {
            return Err((
                "count".into(),
                format!(
                    "{} values, but the sketch's buckets and zeros hold {}",
                    state.count,
                    total.map_or("more than 2^64".into(), |t| t.to_string())
                ),
            ));
        }
        sketch.count = state.count;
        let (min, max) = match (state.min, state.max, state.count) {
            (None, None, 0) => (f64::INFINITY, f64::NEG_INFINITY),
            (Some(lo), Some(hi), n) if n > 0 => {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err((
                        "min".into(),
                        format!("min {lo} and max {hi} must be finite, min ≤ max"),
                    ));
                }
                (lo, hi)
            }
            _ => {
                return Err((
                    "min".into(),
                    format!(
                        "min and max are given exactly when there are values ({})",
                        state.count
                    ),
                ))
            }
        };
        Ok(Self {
            moments,
            min,
            max,
            sketch,
        })
    }
}

/// A store's counts as runs of consecutive keys: `KEY:COUNT,COUNT,... KEY:...`.
fn runs_text(store: &Store) -> String {
    let mut out = String::new();
    let mut last: Option<i32> = None;
    for (k, n) in store.iter() {
        if last.is_some_and(|l| i64::from(l) + 1 == i64::from(k)) {
            out.push(',');
        } else {
            if last.is_some() {
                out.push(' ');
            }
            out += &format!("{k}:");
        }
        out += &n.to_string();
        last = Some(k);
    }
    out
}

/// Reads [`runs_text`]: keys increasing, within the sketch's range, counts at least 1.
fn parse_runs(text: &str) -> Result<Store, String> {
    let mut store = Store::default();
    let mut next_free: Option<i64> = None;
    for run in text.split_whitespace() {
        let bad = |why: &str| {
            format!(
                "\"{}\" is not a run of bucket counts ({why}): expected KEY:COUNT,COUNT,... \
                 with keys increasing",
                run.chars().take(40).collect::<String>()
            )
        };
        let (key, counts) = run.split_once(':').ok_or_else(|| bad("no `:`"))?;
        let key: i64 = key
            .parse()
            .map_err(|_| bad("the key is not a whole number"))?;
        if next_free.is_some_and(|f| key < f) {
            return Err(bad("keys out of order"));
        }
        let mut k = key;
        for c in counts.split(',') {
            let n: u64 = c
                .parse()
                .map_err(|_| bad("a count is not a whole number"))?;
            if n == 0 {
                return Err(bad("a count of 0"));
            }
            if k.abs() > QuantileSketch::KEY_LIMIT {
                return Err(bad("a key outside the sketch's range"));
            }
            store.add(k as i32, n);
            k += 1;
        }
        next_free = Some(k);
    }
    Ok(store)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator for test data (SplitMix64).
    fn data(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = s;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^= z >> 31;
                let u = (z >> 11) as f64 / (1u64 << 53) as f64;
                // Spread over several decades, both signs, and some exact zeros.
                if z.is_multiple_of(17) {
                    0.0
                } else {
                    (u * 12.0 - 4.0).exp() * if z.is_multiple_of(3) { -1.0 } else { 1.0 }
                }
            })
            .collect()
    }

    #[test]
    fn quantiles_are_within_the_relative_accuracy_of_the_exact_nearest_rank() {
        // Tolerance: the sketch's guarantee α |x| (module docs), plus 4 ulp of rounding.
        for alpha in [1e-4, 1e-2] {
            let values = data(20_001, 7);
            let mut sketch = QuantileSketch::new(alpha).unwrap();
            for &v in &values {
                sketch.insert(v);
            }
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let n = sorted.len();
            for q in [0.0, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 1.0] {
                let rank = ((q * n as f64).ceil() as usize).clamp(1, n);
                let exact = sorted[rank - 1];
                let got = sketch.quantile(q).unwrap();
                assert!(
                    (got - exact).abs()
                        <= alpha * exact.abs() * (1.0 + 1e-12) + 4.0 * f64::EPSILON * exact.abs(),
                    "α = {alpha}, q = {q}: {got} vs exact {exact}"
                );
            }
            assert!(sketch.quantile(1.5).is_none());
        }
    }

    #[test]
    fn merging_is_exact_and_order_free() {
        let values = data(5_000, 3);
        let mut whole = QuantileSketch::new(1e-3).unwrap();
        values.iter().for_each(|&v| {
            whole.insert(v);
        });
        let (a, b) = values.split_at(1_234);
        let mut left = QuantileSketch::new(1e-3).unwrap();
        let mut right = QuantileSketch::new(1e-3).unwrap();
        a.iter().for_each(|&v| {
            left.insert(v);
        });
        b.iter().for_each(|&v| {
            right.insert(v);
        });
        let mut ab = left.clone();
        ab.merge(&right).unwrap();
        let mut ba = right;
        ba.merge(&left).unwrap();
        assert_eq!(ab, whole);
        assert_eq!(ba, whole);
        assert!(left.merge(&QuantileSketch::new(1e-2).unwrap()).is_err());
        assert!(QuantileSketch::new(0.0).is_err());
    }

    #[test]
    fn a_store_is_its_counts_however_it_is_laid_out() {
        // Keys far apart (map entries), then near ones (the dense window grows and takes
        // in the map's keys that it now covers), in two orders: the same counts, in key
        // order, and so equal.
        let keys: Vec<i32> = [0, 40_000, -40_000, 5, 100, -60, 16_000, 39_990, 7, 5, 5]
            .into_iter()
            .chain((0..3_000).map(|i| (i * 7919) % 20_000 - 2_000))
            .collect();
        let mut a = Store::default();
        let mut b = Store::default();
        for &k in &keys {
            a.add(k, 1);
        }
        for &k in keys.iter().rev() {
            b.add(k, 2);
            b.add(k, 0);
        }
        let mut expected = BTreeMap::new();
        for &k in &keys {
            *expected.entry(k).or_insert(0u64) += 1;
        }
        let got: Vec<(i32, u64)> = a.iter().collect();
        assert_eq!(got, expected.into_iter().collect::<Vec<_>>());
        assert_eq!(a.len(), got.len());
        assert!(a.dense.len() as i64 <= Store::DENSE_MAX);
        assert!(!a.sparse.is_empty(), "the far keys stay in the map");
        assert!(a
            .sparse
            .keys()
            .all(|&k| !(a.offset..a.offset + a.dense.len() as i32).contains(&k)));
        assert_ne!(a, b, "counts differ");
        let mut c = Store::default();
        for (k, n) in b.iter().rev() {
            c.add(k, n / 2);
        }
        assert_eq!(a, c);
        assert!(a
            .iter()
            .rev()
            .map(|(k, _)| k)
            .eq(got.iter().rev().map(|&(k, _)| k)));
    }

    #[test]
    fn moments_match_a_two_pass_computation() {
        // Tolerance 1e-12 relative: Welford against the two-pass formula, both in f64.
        let values: Vec<f64> = data(10_000, 11).iter().map(|v| 80.0 + v).collect();
        let mut s = RunningStats::new(1e-4).unwrap();
        values.iter().for_each(|&v| s.push(v));
        s.push(f64::NAN);
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let st = s.summary("x");
        assert_eq!(st.count, 10_000, "NaN ignored");
        assert!(((st.mean - mean) / mean).abs() < 1e-12);
        assert!(((st.std - var.sqrt()) / var.sqrt()).abs() < 1e-12);
        assert_eq!(st.min, values.iter().copied().fold(f64::INFINITY, f64::min));
        assert_eq!(
            st.max,
            values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        );
        assert!(st.p5 <= st.p50 && st.p50 <= st.p95);
        let empty = RunningStats::new(1e-4).unwrap().summary("e");
        assert!(empty.mean.is_nan() && empty.std.is_nan() && empty.p50.is_nan());
    }

    fn stats_of(values: &[f64]) -> RunningStats {
        let mut s = RunningStats::new(1e-4).unwrap();
        values.iter().for_each(|&v| s.push(v));
        s
    }

    fn bits(s: &Stats) -> Vec<u64> {
        [s.mean, s.std, s.min, s.max, s.p5, s.p50, s.p95]
            .iter()
            .map(|v| v.to_bits())
            .collect()
    }

    #[test]
    fn running_stats_merge_to_the_bits_of_the_whole_in_any_split() {
        let values: Vec<f64> = data(6_000, 5).iter().map(|v| 78.0 + v).collect();
        let whole = stats_of(&values);
        for parts in [1, 2, 3, 7] {
            let size = values.len().div_ceil(parts);
            let pieces: Vec<RunningStats> = values.chunks(size).map(stats_of).collect();
            // Merged in reverse order, to show the order does not matter either.
            let mut merged = RunningStats::new(1e-4).unwrap();
            for p in pieces.iter().rev() {
                merged.merge(p).unwrap();
            }
            assert_eq!(merged, whole, "{parts} parts");
            assert_eq!(bits(&merged.summary("x")), bits(&whole.summary("x")));
        }
        let mut empty = RunningStats::new(1e-4).unwrap();
        empty.merge(&RunningStats::new(1e-4).unwrap()).unwrap();
        assert_eq!(empty.count(), 0);
        assert!(empty.merge(&RunningStats::new(1e-3).unwrap()).is_err());
        // −0 sorts below +0 whichever comes first.
        assert!(stats_of(&[0.0, -0.0]).summary("z").min.is_sign_negative());
        assert!(stats_of(&[-0.0, 0.0]).summary("z").min.is_sign_negative());
    }

    #[test]
    fn a_state_reads_back_as_the_same_statistics() {
        let values = data(3_000, 9);
        let s = stats_of(&values);
        let state = s.state();
        assert!(state.positive.contains(':') && state.negative.contains(':'));
        let back = RunningStats::from_state(1e-4, &state).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.state(), state);
        let empty = RunningStats::new(1e-4).unwrap();
        assert_eq!(
            RunningStats::from_state(1e-4, &empty.state()).unwrap(),
            empty
        );
        assert_eq!(empty.state().min, None);
    }

    #[test]
    fn a_state_no_stream_has_is_refused_with_its_key() {
        let state = stats_of(&[1.0, 2.0, 2.5]).state();
        let refused = |edit: &dyn Fn(&mut StatsState)| {
            let mut st = state.clone();
            edit(&mut st);
            RunningStats::from_state(1e-4, &st).unwrap_err().0
        };
        assert_eq!(refused(&|s| s.count = 4), "count");
        assert_eq!(refused(&|s| s.count = 1), "sum_of_squares");
        assert_eq!(refused(&|s| s.zeros = 1), "count");
        assert_eq!(refused(&|s| s.positive = "x:1".into()), "positive");
        assert_eq!(refused(&|s| s.positive = "5:1 3:1,1".into()), "positive");
        assert_eq!(refused(&|s| s.positive = "5:0,1,1,1".into()), "positive");
        assert_eq!(refused(&|s| s.negative = "9999999999:1".into()), "negative");
        assert_eq!(refused(&|s| s.min = None), "min");
        assert_eq!(refused(&|s| s.min = Some(3.0)), "min");
        assert_eq!(refused(&|s| s.sum = "0x1".into()), "sum");
        assert_eq!(
            RunningStats::from_state(0.5, &state).unwrap_err().0,
            "percentile_relative_accuracy"
        );
    }
}
