//! Distributions of uncertain inputs, sampled by inverse CDF from one uniform number.
//!
//! Every draw takes exactly one uniform `u` in (0, 1) and returns `F⁻¹(u)`: the normal
//! quantile is Acklam's rational approximation (relative error below 1.15e-9) polished by
//! one Halley step on `Φ(x) − p`, with `Φ` from `erfc` of the pure-Rust `libm` crate, so a
//! draw is bit-identical on every platform and needs no loop. The truncated normal draws
//! `u` inside `[Φ(α), Φ(β)]` and inverts it (no rejection, so a narrow window in a far tail
//! costs the same as any other); windows above the mean are mirrored into the lower tail
//! first, where `Φ` keeps its relative precision.
//!
//! The smallest and largest `u` used are 2⁻⁵³ and 1 − 2⁻⁵³, so a normal draw lies within
//! about 8.2 standard deviations of the mean (a truncation of probability about 2e-16).

use std::fmt;

use serde::Serialize;

use crate::error::ValidationError;

/// The distribution of one uncertain input, in the input's SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Distribution {
    /// Normal with `mean` and standard deviation `sd` (`sd = 0`: always the mean).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, >= 0.
        sd: f64,
    },
    /// Uniform on `[lo, hi]` (`lo = hi`: always that value).
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end, >= `lo`.
        hi: f64,
    },
    /// Normal(`mean`, `sd`) conditioned on `[lo, hi]`.
    TruncatedNormal {
        /// Mean of the parent normal.
        mean: f64,
        /// Standard deviation of the parent normal, > 0.
        sd: f64,
        /// Lower end.
        lo: f64,
        /// Upper end, > `lo`.
        hi: f64,
    },
}

impl Distribution {
    /// Checks the numbers.
    ///
    /// # Errors
    /// Any number not finite; `sd < 0` (normal) or `sd <= 0` (truncated); `hi < lo`
    /// (uniform) or `hi <= lo` (truncated); a truncation window that holds no probability
    /// in double precision (more than about 37 standard deviations from the mean).
    pub fn validated(self) -> Result<Self, ValidationError> {
        let finite = |field: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ValidationError::new(
                    format!("distribution.{field}"),
                    v,
                    "a finite number",
                ))
            }
        };
        match self {
            Self::Normal { mean, sd } => {
                finite("mean", mean)?;
                finite("sd", sd)?;
                if sd < 0.0 {
                    return Err(ValidationError::new("distribution.sd", sd, "a number >= 0"));
                }
            }
            Self::Uniform { lo, hi } => {
                finite("lo", lo)?;
                finite("hi", hi)?;
                if hi < lo {
                    return Err(ValidationError::new(
                        "distribution.hi",
                        hi,
                        format!("at least lo ({lo})"),
                    ));
                }
            }
            Self::TruncatedNormal { mean, sd, lo, hi } => {
                finite("mean", mean)?;
                finite("sd", sd)?;
                finite("lo", lo)?;
                finite("hi", hi)?;
                if sd <= 0.0 {
                    return Err(ValidationError::new("distribution.sd", sd, "a number > 0"));
                }
                if hi <= lo {
                    return Err(ValidationError::new(
                        "distribution.hi",
                        hi,
                        format!("more than lo ({lo})"),
                    ));
                }
                let (_, pa, pb) = window(mean, sd, lo, hi);
                if pb.partial_cmp(&pa) != Some(std::cmp::Ordering::Greater) {
                    return Err(ValidationError::new(
                        "distribution.lo",
                        lo,
                        format!(
                            "a window [lo, hi] that holds some probability of Normal({mean}, \
                             {sd}) in double precision (within about 37 sd of the mean)"
                        ),
                    ));
                }
            }
        }
        Ok(self)
    }

    /// The value at quantile `u` (the inverse CDF), for `u` in (0, 1); `u` outside is
    /// clamped to [2⁻⁵³, 1 − 2⁻⁵³]. Meaningful for a [validated](Self::validated)
    /// distribution (an invalid one gives a meaningless number, never a panic).
    pub fn quantile(&self, u: f64) -> f64 {
        self.sampler().quantile(u)
    }

    /// The distribution with what every draw shares worked out once, for many draws.
    pub(crate) fn sampler(self) -> Sampler {
        let window = match self {
            Self::TruncatedNormal { mean, sd, lo, hi } => window(mean, sd, lo, hi),
            Self::Normal { .. } | Self::Uniform { .. } => (false, 0.0, 0.0),
        };
        Sampler {
            distribution: self,
            window,
        }
    }

    /// The mean, SI.
    pub fn mean(&self) -> f64 {
        match *self {
            Self::Normal { mean, .. } => mean,
            Self::Uniform { lo, hi } => 0.5 * (lo + hi),
            Self::TruncatedNormal { mean, sd, lo, hi } => {
                let (a, b) = ((lo - mean) / sd, (hi - mean) / sd);
                let z = normal_cdf(b) - normal_cdf(a);
                mean + sd * (normal_pdf(a) - normal_pdf(b)) / z
            }
        }
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Normal { mean, sd } => write!(f, "normal(mean {mean}, sd {sd})"),
            Self::Uniform { lo, hi } => write!(f, "uniform({lo} to {hi})"),
            Self::TruncatedNormal { mean, sd, lo, hi } => {
                write!(f, "truncated normal(mean {mean}, sd {sd}, {lo} to {hi})")
            }
        }
    }
}

/// A [`Distribution`] with the truncated normal's window (`Φ` at its ends, two `erfc`)
/// computed once: [`Sampler::quantile`] is [`Distribution::quantile`], bit for bit (the
/// latter is the former), with less work per draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sampler {
    distribution: Distribution,
    /// The truncated normal's [`window`]; unused by the other kinds.
    window: (bool, f64, f64),
}

impl Sampler {
    /// As [`Distribution::quantile`].
    pub(crate) fn quantile(&self, u: f64) -> f64 {
        let u = u.clamp(U_MIN, 1.0 - U_MIN);
        match self.distribution {
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(u),
            // max/min, not clamp: no panic even on an unvalidated lo > hi.
            Distribution::Uniform { lo, hi } => (lo + (hi - lo) * u).max(lo).min(hi),
            Distribution::TruncatedNormal { mean, sd, lo, hi } => {
                let (mirror, pa, pb) = self.window;
                let z = normal_quantile(pa + u * (pb - pa));
                let x = if mirror { mean - sd * z } else { mean + sd * z };
                x.max(lo).min(hi)
            }
        }
    }
}

/// 2⁻⁵³: the smallest uniform used (and 1 − 2⁻⁵³, exact in f64, the largest).
const U_MIN: f64 = 1.0 / (1u64 << 53) as f64;

/// Maps 64 random bits to a uniform number in (0, 1): `(k + 1/2) / 2⁵²` for the top 52
/// bits `k`, so neither end is ever reached (every value is exact in f64), the values are
/// symmetric about 1/2, and the map is the same everywhere.
pub fn open_unit(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

/// The truncation window in the lower tail: whether it was mirrored, and `Φ` at its
/// standardised ends.
fn window(mean: f64, sd: f64, lo: f64, hi: f64) -> (bool, f64, f64) {
    let (a, b) = ((lo - mean) / sd, (hi - mean) / sd);
    if a > 0.0 {
        // Entirely above the mean: sample −X on [−b, −a], in the lower tail.
        (true, normal_cdf(-b), normal_cdf(-a))
    } else {
        (false, normal_cdf(a), normal_cdf(b))
    }
}

/// Standard normal density.
pub fn normal_pdf(z: f64) -> f64 {
    libm::exp(-0.5 * z * z) / (2.0 * std::f64::consts::PI).sqrt()
}

/// Standard normal CDF Φ(z) = erfc(−z/√2) / 2, with full relative precision in the lower
/// tail.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile Φ⁻¹(p) for p in (0, 1) (NaN outside): Acklam's rational
/// approximation refined by one Halley step.
pub fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    if p > 0.5 {
        // 1 − p is exact here (Sterbenz), and the lower half keeps the precision.
        return -normal_quantile(1.0 - p);
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let x = if p < 0.024_25 {
        let q = (-2.0 * libm::log(p)).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    // Halley: f(x) = Φ(x) − p, f' = φ(x), f'' = −x φ(x).
    let e = normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * libm::exp(0.5 * x * x);
    x - u / (1.0 + 0.5 * x * u)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic uniforms for tests: open_unit over a SplitMix64 stream.
    fn uniforms(n: usize) -> impl Iterator<Item = f64> {
        let mut s = 12_345u64;
        (0..n).map(move |_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            open_unit(z ^ (z >> 31))
        })
    }

    fn mean_sd(xs: &[f64]) -> (f64, f64) {
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
        (m, v.sqrt())
    }

    /// Φ by Simpson's rule on the density, independent of erfc: ∫ from −12 to z.
    fn cdf_by_quadrature(z: f64) -> f64 {
        let (a, n) = (-12.0, 20_000);
        let h = (z - a) / n as f64;
        let f = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let mut s = f(a) + f(z);
        for i in 1..n {
            s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn the_quantile_inverts_the_cdf() {
        // Tolerance: x to double precision after one Halley step from Acklam's 1.15e-9,
        // seen through Φ: an error of a few ulp in x moves Φ(x) by a relative
        // (φ / Φ) |x| ε ≈ (1 + x²) ε, so 8 (1 + x²) ε relative on p (upper half: on 1 − p).
        for &p in &[
            1e-300,
            1e-20,
            1e-9,
            0.001,
            0.024_25,
            0.1,
            0.3,
            0.5,
            0.7,
            0.975,
            1.0 - 1e-12,
        ] {
            let x = normal_quantile(p);
            let (target, back) = if p > 0.5 {
                (1.0 - p, normal_cdf(-x))
            } else {
                (p, normal_cdf(x))
            };
            let tol = 8.0 * (1.0 + x * x) * f64::EPSILON;
            assert!(
                ((back - target) / target).abs() < tol,
                "p = {p:e}: x = {x}, Φ = {back:e}"
            );
        }
        // Known values (Abramowitz & Stegun, table 26.5): Φ⁻¹(0.975) = 1.959963984540054.
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-14);
        assert_eq!(normal_quantile(0.5), 0.0);
        assert!(normal_quantile(0.0).is_nan() && normal_quantile(1.0).is_nan());
        // erfc-based Φ against quadrature: 1e-10 absolute (Simpson, h = 6e-4).
        for z in [-3.0, -1.0, 0.0, 0.5, 2.0] {
            assert!(
                (normal_cdf(z) - cdf_by_quadrature(z)).abs() < 1e-10,
                "z = {z}"
            );
        }
    }

    #[test]
    fn normal_draws_have_the_stated_mean_and_sd() {
        // 1e5 draws: the mean within 4 standard errors (sd / √n) and the sd within 4 of its
        // standard errors (about sd / √(2n)).
        let d = Distribution::Normal {
            mean: 0.0006,
            sd: 0.00002,
        }
        .validated()
        .unwrap();
        let n = 100_000;
        let xs: Vec<f64> = uniforms(n).map(|u| d.quantile(u)).collect();
        let (m, s) = mean_sd(&xs);
        let se = 0.00002 / (n as f64).sqrt();
        assert!((m - 0.0006).abs() < 4.0 * se, "mean {m}");
        assert!(
            (s - 0.00002).abs() < 4.0 * 0.00002 / (2.0 * n as f64).sqrt(),
            "sd {s}"
        );
        let zero_sd = Distribution::Normal { mean: 3.0, sd: 0.0 };
        assert_eq!(zero_sd.quantile(0.123), 3.0);
    }

    #[test]
    fn uniform_draws_stay_in_bounds_with_the_stated_mean() {
        // Mean within 4 standard errors ((hi − lo) / √(12 n)).
        let d = Distribution::Uniform { lo: 2.0, hi: 5.0 }
            .validated()
            .unwrap();
        let n = 100_000;
        let xs: Vec<f64> = uniforms(n).map(|u| d.quantile(u)).collect();
        assert!(xs.iter().all(|&x| (2.0..=5.0).contains(&x)));
        let (m, s) = mean_sd(&xs);
        assert!((m - 3.5).abs() < 4.0 * 3.0 / (12.0 * n as f64).sqrt());
        assert!((s - 3.0 / 12f64.sqrt()).abs() < 0.01, "sd {s}");
        assert_eq!(d.quantile(0.0), 2.0 + 3.0 * U_MIN);
    }

    #[test]
    fn truncated_normal_stays_in_bounds_with_its_known_mean() {
        // Mean of Normal(μ, σ) on [lo, hi]: μ + σ (φ(a) − φ(b)) / (Φ(b) − Φ(a)), with Φ by
        // quadrature here (not erfc); the sample mean within 4 standard errors, using the
        // sample sd (the truncated sd is smaller than σ).
        let cases = [
            (0.0, 1.0, -1.0, 2.0),  // straddles the mean
            (0.0, 1.0, 1.5, 4.0),   // above the mean: mirrored
            (0.0, 1.0, -6.0, -2.5), // lower tail
            (10.0, 2.0, 10.0, 11.0),
        ];
        let n = 100_000;
        for (mean, sd, lo, hi) in cases {
            let d = Distribution::TruncatedNormal { mean, sd, lo, hi }
                .validated()
                .unwrap();
            let xs: Vec<f64> = uniforms(n).map(|u| d.quantile(u)).collect();
            assert!(xs.iter().all(|&x| (lo..=hi).contains(&x)), "{d}");
            let (a, b) = ((lo - mean) / sd, (hi - mean) / sd);
            let expected = mean
                + sd * (normal_pdf(a) - normal_pdf(b))
                    / (cdf_by_quadrature(b) - cdf_by_quadrature(a));
            let (m, s) = mean_sd(&xs);
            assert!(
                (m - expected).abs() < 4.0 * s / (n as f64).sqrt(),
                "{d}: {m} vs {expected}"
            );
            assert!(
                (d.mean() - expected).abs() < 1e-9 * sd,
                "{d}: analytic mean"
            );
        }
        // A far-tail window still samples inside it (inverse CDF, no rejection loop).
        let far = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            lo: 30.0,
            hi: 31.0,
        };
        let far = far.validated().unwrap();
        assert!(uniforms(1000)
            .map(|u| far.quantile(u))
            .all(|x| (30.0..=31.0).contains(&x)));
    }

    #[test]
    fn bad_numbers_are_rejected() {
        let bad = [
            Distribution::Normal {
                mean: f64::NAN,
                sd: 1.0,
            },
            Distribution::Normal {
                mean: 0.0,
                sd: -1.0,
            },
            Distribution::Uniform { lo: 1.0, hi: 0.0 },
            Distribution::TruncatedNormal {
                mean: 0.0,
                sd: 0.0,
                lo: 0.0,
                hi: 1.0,
            },
            Distribution::TruncatedNormal {
                mean: 0.0,
                sd: 1.0,
                lo: 1.0,
                hi: 1.0,
            },
            Distribution::TruncatedNormal {
                mean: 0.0,
                sd: 1.0,
                lo: 50.0,
                hi: 60.0,
            },
        ];
        for d in bad {
            assert!(d.validated().is_err(), "{d}");
        }
        assert_eq!(open_unit(0), U_MIN);
        assert_eq!(open_unit(u64::MAX), 1.0 - U_MIN);
        assert!(open_unit(u64::MAX) < 1.0);
    }
}
