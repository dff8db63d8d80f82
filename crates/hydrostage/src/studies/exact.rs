//! Exact sums of `f64` values and of their squares, for moments that merge exactly.
//!
//! A finite value `x = ±m 2^e` (`m < 2^53`, `e ≥ −1074`) adds the integer `m 2^(e + 1074)`
//! to Σx and `m² 2^(2e + 2148)` to Σx²: fixed-point integers in units of 2^−1074 and 2^−2148,
//! wide enough for 2^64 values of any finite magnitude. Integer sums are exact, so every
//! grouping of the same values (threads, shards, merges in any order) gives the same sums,
//! and the mean and variance worked out from them are the same bits. They are also the
//! exact mean `Σx / n` and the exact sample variance `(n Σx² − (Σx)²) / (n (n − 1))`, each
//! rounded once to the nearest `f64` (ties to even).
//!
//! For pairs `(x, y)` ([`ExactCoMoments`]) the sum of the products Σxy is kept the same way
//! (in units of 2^−2148, signed), so the sample covariance `(n Σxy − Σx Σy) / (n (n − 1))`
//! is likewise the exact one rounded once.
//!
//! The sums sit in 32-bit digits held in `i64` limbs, whose carries are propagated only
//! every 2^29 values (and before any read), so adding a value is a handful of integer
//! operations on fixed storage. Written here rather than taken from a big-integer crate
//! for that reason (num-bigint allocates per operation); the few operations the finish
//! needs (a product, a difference, division by a `u64`, rounding) are below.

use std::cmp::Ordering;

/// Limbs of Σx: |Σx| < 2^64 · 2^1024 = 2^2162 units of 2^−1074, in 69 digits and a sign.
const SUM_LIMBS: usize = 70;
/// Limbs of Σx²: Σx² < 2^64 · 2^2048 = 2^4260 units of 2^−2148, in 134 digits and a sign.
const SQUARE_LIMBS: usize = 135;
/// Unit of Σx: 2^−1074, the smallest subnormal.
pub(crate) const SUM_EXPONENT: i64 = -1074;
/// Unit of Σx²: 2^−2148, the square of that.
pub(crate) const SQUARE_EXPONENT: i64 = -2148;
/// Values added between carry propagations. Each value adds less than 2^33 to a limb, so
/// limbs stay below 2^32 + 2^29 · 2^33 < 2^63.
const CARRY_EVERY: u32 = 1 << 29;
const DIGIT: i64 = 0xffff_ffff;

/// A fixed-point integer of `L` limbs: the sum of `limbs[i] · 2^(32 i)`.
#[derive(Debug, Clone)]
struct Fixed<const L: usize> {
    limbs: [i64; L],
    /// Values added since the carries were last propagated.
    pending: u32,
}

impl<const L: usize> Fixed<L> {
    fn zero() -> Self {
        Self {
            limbs: [0; L],
            pending: 0,
        }
    }

    /// Adds `±magnitude · 2^shift` (`magnitude < 2^106`; `shift` within the range the
    /// caller's unit allows, so that every digit touched is below the sign limb).
    fn add(&mut self, magnitude: u128, shift: u32, negative: bool) {
        let mut k = (shift / 32) as usize;
        let r = shift % 32;
        let mut m = magnitude;
        while m != 0 {
            // A 32-bit piece shifted by r < 32 bits: two digits, each below 2^32.
            let piece = u64::from(m as u32) << r;
            let (lo, hi) = ((piece & DIGIT as u64) as i64, (piece >> 32) as i64);
            if negative {
                self.limbs[k] -= lo;
                self.limbs[k + 1] -= hi;
            } else {
                self.limbs[k] += lo;
                self.limbs[k + 1] += hi;
            }
            m >>= 32;
            k += 1;
        }
        self.pending += 1;
        if self.pending >= CARRY_EVERY {
            self.carry();
        }
    }

    /// Propagates the carries: every limb but the last in `[0, 2^32)`, the last signed.
    fn carry(&mut self) {
        let mut carry = 0i64;
        for limb in &mut self.limbs[..L - 1] {
            let v = *limb + carry;
            *limb = v & DIGIT;
            carry = v >> 32;
        }
        self.limbs[L - 1] += carry;
        self.pending = 0;
    }

    /// Adds `other` (both carried first, so no limb can overflow).
    fn merge(&mut self, other: &Self) {
        let mut other = other.clone();
        other.carry();
        self.carry();
        for (a, b) in self.limbs.iter_mut().zip(other.limbs) {
            *a += b;
        }
        self.carry();
    }

    /// The value as a sign (`true`: negative) and a magnitude.
    fn to_big(&self) -> (bool, Big) {
        let mut v = self.clone();
        v.carry();
        let negative = v.limbs[L - 1] < 0;
        if negative {
            for limb in &mut v.limbs {
                *limb = -*limb;
            }
            v.carry();
        }
        let mut digits: Vec<u32> = v.limbs[..L - 1].iter().map(|&d| d as u32).collect();
        // The sign limb is now >= 0: its two low digits (it never holds more).
        let top = v.limbs[L - 1] as u64;
        digits.push(top as u32);
        digits.push((top >> 32) as u32);
        (negative, Big::new(digits))
    }

    /// `±magnitude`, if it fits below the sign limb.
    fn from_big(negative: bool, magnitude: &Big) -> Option<Self> {
        if magnitude.0.len() > L - 1 {
            return None;
        }
        let mut v = Self::zero();
        for (limb, &d) in v.limbs.iter_mut().zip(&magnitude.0) {
            *limb = if negative {
                -i64::from(d)
            } else {
                i64::from(d)
            };
        }
        v.carry();
        Some(v)
    }
}

/// The sign and the 53-bit integer significand and exponent of a finite `x`:
/// `|x| = m 2^e`, `e ≥ −1074`.
fn decompose(x: f64) -> (bool, u64, i64) {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1 << 52) - 1);
    let negative = bits >> 63 == 1;
    if biased == 0 {
        (negative, fraction, -1074)
    } else {
        (negative, fraction | 1 << 52, biased - 1075)
    }
}

/// The count, Σx and Σx² of a stream of finite values, exactly.
#[derive(Debug, Clone)]
pub(crate) struct ExactMoments {
    count: u64,
    sum: Fixed<SUM_LIMBS>,
    squares: Fixed<SQUARE_LIMBS>,
}

impl PartialEq for ExactMoments {
    /// Equal sums, however their carries stand.
    fn eq(&self, other: &Self) -> bool {
        self.count == other.count
            && self.sum.to_big() == other.sum.to_big()
            && self.squares.to_big() == other.squares.to_big()
    }
}

impl ExactMoments {
    pub(crate) fn new() -> Self {
        Self {
            count: 0,
            sum: Fixed::zero(),
            squares: Fixed::zero(),
        }
    }

    /// Adds a finite `x` (the caller leaves out the others).
    pub(crate) fn add(&mut self, x: f64) {
        self.count += 1;
        let (negative, m, e) = decompose(x);
        if m == 0 {
            return;
        }
        // e + 1074 in [0, 2045]; 2e + 2148 in [0, 4090]: within both sums' digits.
        self.sum
            .add(u128::from(m), (e - SUM_EXPONENT) as u32, negative);
        let m = u128::from(m);
        self.squares
            .add(m * m, (2 * e - SQUARE_EXPONENT) as u32, false);
    }

    /// Adds every value of `other`.
    pub(crate) fn merge(&mut self, other: &Self) {
        self.count += other.count;
        self.sum.merge(&other.sum);
        self.squares.merge(&other.squares);
    }

    pub(crate) fn count(&self) -> u64 {
        self.count
    }

    /// The exact mean rounded to the nearest `f64`; NaN for no values.
    pub(crate) fn mean(&self) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        let (negative, sum) = self.sum.to_big();
        // Two guard digits below the unit: the quotient then holds the rounding bit.
        let (q, rest) = sum.shl_digits(2).div_small(self.count);
        let m = q.to_f64(SUM_EXPONENT - 64, rest);
        if negative {
            -m
        } else {
            m
        }
    }

    /// The exact sample variance, `Σ(x − mean)² / (n − 1)`, rounded to the nearest `f64`;
    /// NaN for fewer than two values.
    pub(crate) fn variance(&self) -> f64 {
        if self.count < 2 {
            return f64::NAN;
        }
        let Some(d) = self.scaled_deviations() else {
            return f64::NAN;
        };
        // ⌊⌊D / n⌋ / (n − 1)⌋ = ⌊D / (n (n − 1))⌋, and the division is exact only if both are.
        let (q, rest1) = d.shl_digits(2).div_small(self.count);
        let (q, rest2) = q.div_small(self.count - 1);
        q.to_f64(SQUARE_EXPONENT - 64, rest1 || rest2)
    }

    /// `n Σx² − (Σx)² = n Σ(x − mean)²` in units of 2^−2148, if not negative (it never is
    /// for values that were added; a state read back from text may be inconsistent).
    fn scaled_deviations(&self) -> Option<Big> {
        let (_, sum) = self.sum.to_big();
        let (negative, squares) = self.squares.to_big();
        if negative {
            return None;
        }
        squares.mul_small(self.count).sub(&sum.mul(&sum))
    }

    /// Σx as text: `0x…p-1074`, a signed hexadecimal integer times its unit.
    pub(crate) fn sum_text(&self) -> String {
        let (negative, m) = self.sum.to_big();
        m.to_text(negative, SUM_EXPONENT)
    }

    /// Σx² as text: `0x…p-2148`.
    pub(crate) fn squares_text(&self) -> String {
        let (negative, m) = self.squares.to_big();
        m.to_text(negative, SQUARE_EXPONENT)
    }

    /// The moments of `count` values whose sums are `sum` and `squares` (as
    /// [`ExactMoments::sum_text`] and [`ExactMoments::squares_text`] write them).
    ///
    /// # Errors
    /// Text that is not such a sum, a sum too large for `count` values, or sums that no
    /// `count` real values have (`n Σx² < (Σx)²`, or values without a count), as the
    /// field's name (`sum`, `sum_of_squares`) and the problem.
    pub(crate) fn from_text(
        count: u64,
        sum: &str,
        squares: &str,
    ) -> Result<Self, (&'static str, String)> {
        let (neg, s) = Big::from_text(sum, SUM_EXPONENT).map_err(|e| ("sum", e))?;
        let (neg2, q) =
            Big::from_text(squares, SQUARE_EXPONENT).map_err(|e| ("sum_of_squares", e))?;
        let too_large = |what| format!("{what} is larger than any {count} finite values have");
        let sum = Fixed::from_big(neg, &s).ok_or(("sum", too_large("the sum")))?;
        let squares =
            Fixed::from_big(neg2, &q).ok_or(("sum_of_squares", too_large("the sum of squares")))?;
        if neg2 && !q.is_zero() {
            return Err((
                "sum_of_squares",
                "a sum of squares is never negative".into(),
            ));
        }
        let m = Self {
            count,
            sum,
            squares,
        };
        if count == 0 && !(s.is_zero() && q.is_zero()) {
            return Err(("sum", "no values (count 0) sum to 0".into()));
        }
        if m.scaled_deviations().is_none() {
            return Err((
                "sum_of_squares",
                format!("n Σx² ≥ (Σx)² for any {count} values; these sums break it"),
            ));
        }
        Ok(m)
    }
}

/// The count, Σx, Σy, Σx², Σy² and Σxy of a stream of finite pairs `(x, y)`, exactly: the
/// moments of a cloud of points (landing points, say).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ExactCoMoments {
    x: ExactMoments,
    y: ExactMoments,
    products: Fixed<SQUARE_LIMBS>,
}

impl<const L: usize> PartialEq for Fixed<L> {
    /// Equal values, however their carries stand.
    fn eq(&self, other: &Self) -> bool {
        self.to_big() == other.to_big()
    }
}

impl ExactCoMoments {
    pub(crate) fn new() -> Self {
        Self {
            x: ExactMoments::new(),
            y: ExactMoments::new(),
            products: Fixed::zero(),
        }
    }

    /// Adds the pair `(x, y)`, both finite (the caller leaves out the others).
    pub(crate) fn add(&mut self, x: f64, y: f64) {
        self.x.add(x);
        self.y.add(y);
        let (nx, mx, ex) = decompose(x);
        let (ny, my, ey) = decompose(y);
        if mx == 0 || my == 0 {
            return;
        }
        // mx my < 2^106; ex + ey + 2148 in [0, 4090]: within the digits of Σxy.
        self.products.add(
            u128::from(mx) * u128::from(my),
            (ex + ey - SQUARE_EXPONENT) as u32,
            nx != ny,
        );
    }

    /// Adds every pair of `other`.
    pub(crate) fn merge(&mut self, other: &Self) {
        self.x.merge(&other.x);
        self.y.merge(&other.y);
        self.products.merge(&other.products);
    }

    pub(crate) fn count(&self) -> u64 {
        self.x.count()
    }

    /// The moments of the first coordinates alone.
    pub(crate) fn x(&self) -> &ExactMoments {
        &self.x
    }

    /// The moments of the second coordinates alone.
    pub(crate) fn y(&self) -> &ExactMoments {
        &self.y
    }

    /// The exact sample covariance `Σ(x − x̄)(y − ȳ) / (n − 1)`, rounded to the nearest
    /// `f64`; NaN for fewer than two pairs.
    pub(crate) fn covariance(&self) -> f64 {
        if self.count() < 2 {
            return f64::NAN;
        }
        let (negative, d) = self.scaled_codeviations();
        let (q, rest1) = d.shl_digits(2).div_small(self.count());
        let (q, rest2) = q.div_small(self.count() - 1);
        let c = q.to_f64(SQUARE_EXPONENT - 64, rest1 || rest2);
        if negative {
            -c
        } else {
            c
        }
    }

    /// `n Σxy − Σx Σy = n Σ(x − x̄)(y − ȳ)` in units of 2^−2148, as a sign (`true`:
    /// negative) and a magnitude.
    fn scaled_codeviations(&self) -> (bool, Big) {
        let (nx, sx) = self.x.sum.to_big();
        let (ny, sy) = self.y.sum.to_big();
        let (np, products) = self.products.to_big();
        difference(
            (np, products.mul_small(self.count())),
            (nx != ny, sx.mul(&sy)),
        )
    }

    /// Σxy as text: `0x…p-2148`, signed.
    pub(crate) fn products_text(&self) -> String {
        let (negative, m) = self.products.to_big();
        m.to_text(negative, SQUARE_EXPONENT)
    }

    /// The moments of `x` and `y` (each as [`ExactMoments::from_text`] reads it, with the
    /// same count) and of the sum of products `products` (as
    /// [`ExactCoMoments::products_text`] writes it).
    ///
    /// # Errors
    /// As [`ExactMoments::from_text`] for `x` and `y`; for `products`, text that is not such
    /// a sum, one too large, or one that no real pairs with these sums have (the
    /// Cauchy–Schwarz inequality `(n Σxy − Σx Σy)² ≤ (n Σx² − (Σx)²) (n Σy² − (Σy)²)`),
    /// named `sum_of_products`.
    pub(crate) fn from_parts(
        x: ExactMoments,
        y: ExactMoments,
        products: &str,
    ) -> Result<Self, (&'static str, String)> {
        if x.count() != y.count() {
            return Err((
                "count",
                format!(
                    "{} first and {} second coordinates: a pair has both",
                    x.count(),
                    y.count()
                ),
            ));
        }
        let field = "sum_of_products";
        let (negative, p) = Big::from_text(products, SQUARE_EXPONENT).map_err(|e| (field, e))?;
        let products = Fixed::from_big(negative, &p).ok_or((
            field,
            format!(
                "the sum of products is larger than any {} finite pairs have",
                x.count()
            ),
        ))?;
        let m = Self { x, y, products };
        let (_, dxy) = m.scaled_codeviations();
        let bound =
            m.x.scaled_deviations()
                .zip(m.y.scaled_deviations())
                .map(|(dx, dy)| dx.mul(&dy));
        if m.count() == 0 && !p.is_zero() {
            return Err((field, "no pairs (count 0) sum to 0".into()));
        }
        if bound.is_none_or(|b| dxy.mul(&dxy).cmp_magnitude(&b) == Ordering::Greater) {
            return Err((
                field,
                format!(
                    "(n Σxy − Σx Σy)² ≤ (n Σx² − (Σx)²)(n Σy² − (Σy)²) for any {} pairs; these \
                     sums break it",
                    m.count()
                ),
            ));
        }
        Ok(m)
    }
}

/// `a − b` of two signed magnitudes `(negative, magnitude)`.
fn difference(a: (bool, Big), b: (bool, Big)) -> (bool, Big) {
    let ((an, a), (bn, b)) = (a, b);
    if an != bn {
        // a − b = ±(|a| + |b|), with a's sign.
        return (an, a.add(&b));
    }
    match a.sub(&b) {
        Some(d) => (an, d),
        None => (!an, b.sub(&a).unwrap_or_else(|| Big::new(Vec::new()))),
    }
}

/// An unsigned integer in 32-bit digits, least significant first, without leading zeros.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Big(Vec<u32>);

impl Big {
    fn new(mut digits: Vec<u32>) -> Self {
        while digits.last() == Some(&0) {
            digits.pop();
        }
        Self(digits)
    }

    fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    /// `self · 2^(32 k)`.
    fn shl_digits(&self, k: usize) -> Self {
        if self.is_zero() {
            return self.clone();
        }
        let mut d = vec![0; k];
        d.extend_from_slice(&self.0);
        Self(d)
    }

    fn mul_small(&self, n: u64) -> Self {
        let mut out = Vec::with_capacity(self.0.len() + 2);
        let mut carry: u128 = 0;
        for &d in &self.0 {
            let t = u128::from(d) * u128::from(n) + carry;
            out.push(t as u32);
            carry = t >> 32;
        }
        while carry != 0 {
            out.push(carry as u32);
            carry >>= 32;
        }
        Self::new(out)
    }

    fn mul(&self, other: &Self) -> Self {
        let mut out = vec![0u32; self.0.len() + other.0.len()];
        for (i, &a) in self.0.iter().enumerate() {
            let mut carry = 0u64;
            for (j, &b) in other.0.iter().enumerate() {
                // At most (2^32 − 1)² + 2 (2^32 − 1) = 2^64 − 1.
                let t = u64::from(a) * u64::from(b) + u64::from(out[i + j]) + carry;
                out[i + j] = t as u32;
                carry = t >> 32;
            }
            out[i + other.0.len()] = carry as u32;
        }
        Self::new(out)
    }

    fn add(&self, other: &Self) -> Self {
        let n = self.0.len().max(other.0.len());
        let mut out = Vec::with_capacity(n + 1);
        let mut carry = 0u64;
        for i in 0..n {
            let t = u64::from(self.0.get(i).copied().unwrap_or(0))
                + u64::from(other.0.get(i).copied().unwrap_or(0))
                + carry;
            out.push(t as u32);
            carry = t >> 32;
        }
        out.push(carry as u32);
        Self::new(out)
    }

    /// `self − other`, or `None` when that is negative.
    fn sub(&self, other: &Self) -> Option<Self> {
        if self.cmp_magnitude(other) == Ordering::Less {
            return None;
        }
        let mut out = Vec::with_capacity(self.0.len());
        let mut borrow = 0i64;
        for (i, &a) in self.0.iter().enumerate() {
            let b = other.0.get(i).copied().unwrap_or(0);
            let mut t = i64::from(a) - i64::from(b) - borrow;
            borrow = i64::from(t < 0);
            if t < 0 {
                t += 1 << 32;
            }
            out.push(t as u32);
        }
        Some(Self::new(out))
    }

    fn cmp_magnitude(&self, other: &Self) -> Ordering {
        self.0
            .len()
            .cmp(&other.0.len())
            .then_with(|| self.0.iter().rev().cmp(other.0.iter().rev()))
    }

    /// `⌊self / n⌋` (n ≥ 1) and whether the remainder is not zero.
    fn div_small(&self, n: u64) -> (Self, bool) {
        let n = u128::from(n.max(1));
        let mut out = vec![0u32; self.0.len()];
        let mut rem: u128 = 0;
        for (o, &d) in out.iter_mut().zip(&self.0).rev() {
            let cur = (rem << 32) | u128::from(d);
            *o = (cur / n) as u32;
            rem = cur % n;
        }
        (Self::new(out), rem != 0)
    }

    fn bit_len(&self) -> u64 {
        match self.0.last() {
            None => 0,
            Some(&top) => 32 * (self.0.len() as u64 - 1) + u64::from(32 - top.leading_zeros()),
        }
    }

    fn bit(&self, i: u64) -> bool {
        self.0
            .get((i / 32) as usize)
            .is_some_and(|&d| (d >> (i % 32)) & 1 == 1)
    }

    /// Whether any bit below bit `i` is set.
    fn any_below(&self, i: u64) -> bool {
        let (whole, part) = ((i / 32) as usize, i % 32);
        self.0.iter().take(whole).any(|&d| d != 0)
            || self
                .0
                .get(whole)
                .is_some_and(|&d| part > 0 && d & ((1u32 << part) - 1) != 0)
    }

    /// Bits `from..from + 64`, as a number.
    fn bits_from(&self, from: u64) -> u64 {
        (0..64).fold(0u64, |acc, k| acc | (u64::from(self.bit(from + k)) << k))
    }

    /// `self · 2^exponent`, plus less than one unit of 2^exponent more when `sticky`, rounded
    /// to the nearest `f64` (ties to even; beyond the largest finite value, infinity). The
    /// callers give at least two bits below 2^−1074, so that the rounding bit is known.
    fn to_f64(&self, exponent: i64, sticky: bool) -> f64 {
        let bits = self.bit_len() as i64;
        if bits == 0 {
            return 0.0;
        }
        // The lowest bit kept: 53 significant bits, and none below 2^−1074.
        let cut = (bits - 53).max(-1074 - exponent);
        if cut <= 0 {
            // Every bit fits: the value is exact (up to the sticky part, below 2^−1074).
            return compose(self.bits_from(0), exponent);
        }
        let cut = cut as u64;
        let mut m = self.bits_from(cut);
        let round = self.bit(cut - 1);
        let rest = sticky || self.any_below(cut - 1);
        if round && (rest || m & 1 == 1) {
            m += 1;
        }
        compose(m, exponent + cut as i64)
    }

    /// `±0x…p{exponent}`.
    fn to_text(&self, negative: bool, exponent: i64) -> String {
        let sign = if negative && !self.is_zero() { "-" } else { "" };
        let mut hex = String::new();
        for (i, d) in self.0.iter().rev().enumerate() {
            if i == 0 {
                hex += &format!("{d:x}");
            } else {
                hex += &format!("{d:08x}");
            }
        }
        if hex.is_empty() {
            hex.push('0');
        }
        format!("{sign}0x{hex}p{exponent}")
    }

    /// Reads `±0x…p{exponent}`.
    fn from_text(text: &str, exponent: i64) -> Result<(bool, Self), String> {
        let bad = || {
            format!(
                "\"{}\" is not an exact sum: expected a hexadecimal integer and its unit, \
                 0x1f4p{exponent} or -0x1f4p{exponent}",
                text.chars().take(40).collect::<String>()
            )
        };
        let (negative, rest) = match text.strip_prefix('-') {
            Some(r) => (true, r),
            None => (false, text),
        };
        let rest = rest.strip_prefix("0x").ok_or_else(bad)?;
        let (hex, unit) = rest.split_once('p').ok_or_else(bad)?;
        if unit != exponent.to_string() || hex.is_empty() {
            return Err(bad());
        }
        let mut digits = Vec::with_capacity(hex.len() / 8 + 1);
        let bytes = hex.as_bytes();
        for chunk in bytes.rchunks(8) {
            let s = std::str::from_utf8(chunk).map_err(|_| bad())?;
            if !s.bytes().all(|b| b.is_ascii_hexdigit()) {
                return Err(bad());
            }
            digits.push(u32::from_str_radix(s, 16).map_err(|_| bad())?);
        }
        Ok((negative, Self::new(digits)))
    }
}

/// `m · 2^e` as an `f64` (`m < 2^54`, `e ≥ −1074`; infinity beyond the largest).
fn compose(mut m: u64, mut e: i64) -> f64 {
    if m == 0 {
        return 0.0;
    }
    while m >= 1 << 53 {
        // Only 2^53 itself (a rounding that carried out), which drops an exact zero.
        m >>= 1;
        e += 1;
    }
    while m < 1 << 52 && e > -1074 {
        m <<= 1;
        e -= 1;
    }
    if m < 1 << 52 {
        // Subnormal: e = −1074, and the bits are the significand.
        return f64::from_bits(m);
    }
    let biased = e + 1075;
    if biased >= 2047 {
        return f64::INFINITY;
    }
    f64::from_bits(((biased as u64) << 52) | (m & ((1 << 52) - 1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moments(values: &[f64]) -> ExactMoments {
        let mut m = ExactMoments::new();
        values.iter().for_each(|&v| m.add(v));
        m
    }

    /// A small deterministic generator (SplitMix64).
    fn next(s: &mut u64) -> u64 {
        *s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    #[test]
    fn rounding_to_f64_is_correct_to_nearest_even() {
        // The reference: u128 → f64 conversion rounds to nearest, ties to even, and scaling
        // by 2^−64 is exact in the normal range.
        let mut s = 1;
        for _ in 0..20_000 {
            let bits = next(&mut s) % 128;
            let v = (u128::from(next(&mut s)) << 64 | u128::from(next(&mut s))) >> bits;
            let big = Big::new(vec![
                v as u32,
                (v >> 32) as u32,
                (v >> 64) as u32,
                (v >> 96) as u32,
            ]);
            let expected = v as f64 * 2f64.powi(-64);
            assert_eq!(big.to_f64(-64, false).to_bits(), expected.to_bits(), "{v}");
        }
        // Ties: 2^53 + 1 is halfway between 2^53 and 2^53 + 2 (to even: down), 2^53 + 3
        // between 2^53 + 2 and 2^53 + 4 (to even: up); a sticky bit breaks a tie upward.
        let t = |v: u64, sticky| Big::new(vec![v as u32, (v >> 32) as u32]).to_f64(0, sticky);
        assert_eq!(t((1 << 53) + 1, false), 9_007_199_254_740_992.0);
        assert_eq!(t((1 << 53) + 3, false), 9_007_199_254_740_996.0);
        // Subnormals and their ties: half the smallest subnormal rounds to even (0), a bit
        // more than half to the smallest; overflow to infinity.
        let tiny = Big::new(vec![2]);
        assert_eq!(tiny.to_f64(-1076, false), 0.0);
        assert_eq!(tiny.to_f64(-1076, true), 5e-324);
        assert_eq!(
            Big::new(vec![6]).to_f64(-1076, false),
            1e-323,
            "1.5 units: to even, 2"
        );
        assert_eq!(
            Big::new(vec![3]).to_f64(-1076, false),
            5e-324,
            "0.75 units: 1"
        );
        assert_eq!(Big::new(vec![1]).to_f64(1024, false), f64::INFINITY);
        assert_eq!(Big::new(vec![1]).to_f64(1023, false), 2f64.powi(1023));
    }

    #[test]
    fn mean_and_variance_are_the_exact_ones_rounded_once() {
        // Integers k·2^−20 with |k| < 2^12, n = 1000: Σk and n Σk² − (Σk)² are exact in
        // i128 and below 2^53, so one f64 division of them is the exact value rounded once,
        // and the powers of two scale it exactly.
        let mut s = 7;
        for shift in [0.0, 2f64.powi(30)] {
            let ks: Vec<i64> = (0..1000)
                .map(|_| (next(&mut s) % 8191) as i64 - 4095)
                .collect();
            let scale = 2f64.powi(-20);
            let values: Vec<f64> = ks.iter().map(|&k| shift + k as f64 * scale).collect();
            let m = moments(&values);
            let n = ks.len() as i128;
            let sum: i128 = ks.iter().map(|&k| i128::from(k)).sum();
            let sq: i128 = ks.iter().map(|&k| i128::from(k) * i128::from(k)).sum();
            let mean = shift + (sum as f64 / n as f64) * scale;
            if shift == 0.0 {
                assert_eq!(m.mean().to_bits(), mean.to_bits());
            } else {
                // 2^30 plus a mean of 2^−20 units: the nearest f64 is within half its ulp,
                // 2^−23, of the exact mean (the reference's own error is ~2^−53 of 2^−8).
                let exact_part = (sum as f64 / n as f64) * scale;
                assert!((m.mean() - shift - exact_part).abs() <= 2f64.powi(-23) * (1.0 + 1e-9));
            }
            let d = n * sq - sum * sum;
            assert!(d < 1 << 53);
            let var = (d as f64 / (n * (n - 1)) as f64) * scale * scale;
            assert_eq!(m.variance().to_bits(), var.to_bits(), "shift {shift}");
        }
    }

    #[test]
    fn sums_that_floating_point_loses_are_exact() {
        // (1e16 + 1 − 1e16) / 3: a float fold gives 0 or 2/3, the exact mean is 1/3.
        assert_eq!(moments(&[1e16, 1.0, -1e16]).mean(), 1.0 / 3.0);
        // Equal values have no spread at all, whatever they are.
        assert_eq!(moments(&[0.1; 7]).variance(), 0.0);
        assert_eq!(moments(&[78.6; 3]).mean(), 78.6);
        // The extremes of f64 neither overflow the mean nor lose the subnormals.
        assert_eq!(moments(&[f64::MAX, f64::MAX]).mean(), f64::MAX);
        assert_eq!(moments(&[f64::MAX, -f64::MAX]).variance(), f64::INFINITY);
        assert_eq!(moments(&[5e-324, 5e-324, 5e-324]).mean(), 5e-324);
        assert_eq!(moments(&[5e-324, 0.0]).mean(), 0.0, "a tie, to even");
        assert_eq!(moments(&[-2.5, -3.5]).mean(), -3.0);
        assert_eq!(moments(&[-2.5, -3.5]).variance(), 0.5);
        assert!(moments(&[]).mean().is_nan());
        assert!(moments(&[1.0]).variance().is_nan());
        assert_eq!(moments(&[1.0, 3.0]).variance(), 2.0);
    }

    #[test]
    fn any_split_merges_to_the_same_sums_and_text_round_trips() {
        let mut s = 3;
        let values: Vec<f64> = (0..5000)
            .map(|_| {
                let u = next(&mut s);
                let mag = f64::from_bits(u >> 2 & 0x7fef_ffff_ffff_ffff);
                if u & 1 == 1 {
                    -mag
                } else {
                    mag
                }
            })
            .collect();
        let whole = moments(&values);
        for cut in [0, 1, 1234, 4999, 5000] {
            let (a, b) = values.split_at(cut);
            let mut ab = moments(a);
            ab.merge(&moments(b));
            let mut ba = moments(b);
            ba.merge(&moments(a));
            assert_eq!(ab, whole);
            assert_eq!(ba, whole);
            assert_eq!(ab.mean().to_bits(), whole.mean().to_bits());
            assert_eq!(ba.variance().to_bits(), whole.variance().to_bits());
        }
        let back = ExactMoments::from_text(whole.count(), &whole.sum_text(), &whole.squares_text())
            .unwrap();
        assert_eq!(back, whole);
        // −1.5 = −3 · 2^−1 = −3 · 2^1073 units of 2^−1074, and 3 · 2^1073 = 0x6 · 16^268.
        assert_eq!(
            moments(&[-1.5]).sum_text(),
            format!("-0x6{}p-1074", "0".repeat(268))
        );
        assert_eq!(moments(&[]).sum_text(), "0x0p-1074");
    }

    fn co_moments(pairs: &[(f64, f64)]) -> ExactCoMoments {
        let mut m = ExactCoMoments::new();
        pairs.iter().for_each(|&(x, y)| m.add(x, y));
        m
    }

    #[test]
    fn the_covariance_is_the_exact_one_rounded_once() {
        // Integers k·2^−20 as in the variance test: n Σkl − Σk Σl is exact in i128 and
        // below 2^53, so one f64 division is the exact covariance rounded once.
        let mut s = 11;
        let mut k = || (next(&mut s) % 8191) as i64 - 4095;
        let pairs: Vec<(i64, i64)> = (0..1000).map(|_| (k(), k())).collect();
        let scale = 2f64.powi(-20);
        for (shift_x, shift_y) in [(0.0, 0.0), (-37.0, 2f64.powi(20))] {
            let values: Vec<(f64, f64)> = pairs
                .iter()
                .map(|&(a, b)| (shift_x + a as f64 * scale, shift_y + b as f64 * scale))
                .collect();
            let m = co_moments(&values);
            let n = pairs.len() as i128;
            let sa: i128 = pairs.iter().map(|p| i128::from(p.0)).sum();
            let sb: i128 = pairs.iter().map(|p| i128::from(p.1)).sum();
            let sab: i128 = pairs
                .iter()
                .map(|p| i128::from(p.0) * i128::from(p.1))
                .sum();
            let d = n * sab - sa * sb;
            assert!(d.abs() < 1 << 53);
            let cov = (d as f64 / (n * (n - 1)) as f64) * scale * scale;
            assert_eq!(m.covariance().to_bits(), cov.to_bits(), "shift {shift_x}");
            assert_eq!(m.count(), 1000);
        }
        // Signs: y = −x gives the negative of the variance; x = y its variance.
        let line: Vec<(f64, f64)> = [1.0, 2.0, 4.0].iter().map(|&x| (x, -x)).collect();
        assert_eq!(co_moments(&line).covariance(), -7.0 / 3.0);
        assert_eq!(co_moments(&line).x().variance(), 7.0 / 3.0);
        assert_eq!(co_moments(&[(1.0, 1.0), (3.0, 3.0)]).covariance(), 2.0);
        // Zeros add to the count, not to the sums: (0, 5), (2, 1): cov = (2·2 − 2·6)/2 = −4.
        assert_eq!(co_moments(&[(0.0, 5.0), (2.0, 1.0)]).covariance(), -4.0);
        assert!(co_moments(&[(1.0, 2.0)]).covariance().is_nan());
    }

    #[test]
    fn pairs_merge_to_the_same_sums_in_any_split_and_read_back_checked() {
        let mut s = 5;
        let pairs: Vec<(f64, f64)> = (0..3000)
            .map(|_| {
                let u = next(&mut s);
                let a = f64::from_bits(u >> 2 & 0x7fef_ffff_ffff_ffff);
                let b = (next(&mut s) % 1000) as f64 - 500.25;
                (if u & 1 == 1 { -a } else { a }, b)
            })
            .collect();
        let whole = co_moments(&pairs);
        for cut in [0, 1, 1777, 3000] {
            let (a, b) = pairs.split_at(cut);
            let mut ba = co_moments(b);
            ba.merge(&co_moments(a));
            assert_eq!(ba, whole);
            assert_eq!(ba.covariance().to_bits(), whole.covariance().to_bits());
        }
        let read = |m: &ExactCoMoments, products: &str| {
            let part = |e: &ExactMoments| {
                ExactMoments::from_text(e.count(), &e.sum_text(), &e.squares_text()).unwrap()
            };
            ExactCoMoments::from_parts(part(m.x()), part(m.y()), products)
        };
        let small = co_moments(&[(1.0, 2.0), (3.0, -1.0), (0.5, 0.5)]);
        assert_eq!(read(&small, &small.products_text()).unwrap(), small);
        assert_eq!(read(&whole, &whole.products_text()).unwrap(), whole);
        // Σxy = −0.75 here; 10 000 breaks Cauchy–Schwarz; text that is no sum is refused.
        let big = co_moments(&[(100.0, 0.0)]).x().squares_text();
        for bad in [big.as_str(), "0x1p-1074", "zz"] {
            assert_eq!(read(&small, bad).unwrap_err().0, "sum_of_products", "{bad}");
        }
        let other = co_moments(&[(1.0, 2.0)]);
        let e = ExactCoMoments::from_parts(small.x().clone(), other.y().clone(), "0x0p-2148");
        assert_eq!(e.unwrap_err().0, "count");
    }

    #[test]
    fn text_that_is_no_sum_is_refused_with_its_field() {
        let ok = moments(&[1.0, 2.0]);
        let (sum, sq) = (ok.sum_text(), ok.squares_text());
        for (count, a, b, field) in [
            (2, "0x12", sq.as_str(), "sum"),
            (2, "0xzzp-1074", sq.as_str(), "sum"),
            (2, "12p-1074", sq.as_str(), "sum"),
            (2, sum.as_str(), "0x1p-1074", "sum_of_squares"),
            (2, sum.as_str(), "-0x1p-2148", "sum_of_squares"),
            (0, sum.as_str(), sq.as_str(), "sum"),
            (1, sum.as_str(), sq.as_str(), "sum_of_squares"),
        ] {
            let e = ExactMoments::from_text(count, a, b).unwrap_err();
            assert_eq!(e.0, field, "{a} {b}: {}", e.1);
        }
        let huge = format!("0x1{}p-1074", "0".repeat(8 * 70));
        assert_eq!(ExactMoments::from_text(2, &huge, &sq).unwrap_err().0, "sum");
    }
}
