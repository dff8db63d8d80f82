//! Landing dispersion: where the bodies of many flights come down, per body (branch).
//!
//! **What is accumulated.** For each branch (`main`, `spent-stage-1`, ...): the flights in
//! which the body flew, and of those the landing points `(x, y)` (m east and north of the
//! pad) of the flights in which it landed, as exact integer sums (n, Σx, Σy, Σx², Σy², Σxy,
//! kept as the statistics keep theirs). A flight in which the body flew but did not land (still in the air
//! at `t_max`, or never off the pad) is counted, not averaged. The sums are integers, so
//! any split of the flights (threads, shards) merges to the same bits.
//!
//! **What is reported** ([`Dispersion`]), from the mean `(x̄, ȳ)` and the sample covariance
//! `C = [[σx², c], [c, σy²]]` (with n − 1), each the exact value rounded once:
//!
//! - the 1σ ellipse: semi-axes `√λ₁ ≥ √λ₂`, the square roots of C's eigenvalues
//!   `λ = (σx² + σy²)/2 ± √(((σx² − σy²)/2)² + c²)`, and its orientation, the major axis's
//!   bearing in degrees clockwise from north, in [0, 180) (its angle from east is
//!   `½ atan2(2c, σx² − σy²)`); NaN when the axes are equal (no major axis);
//! - the 95 % ellipse: the same scaled by `√χ²₂(0.95)`: a bivariate normal's points fall
//!   inside it with probability 0.95;
//! - the circular error probable (CEP): the radius about the mean inside which a bivariate
//!   normal with this mean and covariance lands half the time ([`circular_error_probable`]).
//!
//! **Why the CEP is the normal model's.** The empirical CEP, the median distance of the
//! landings from their mean, needs the mean before the distances, so it needs every
//! landing point kept (or a second pass): it does not merge from partial sums, and a
//! million-flight study holds no samples. The normal model's CEP is a function of the
//! covariance alone, so it merges exactly. It is the empirical one's estimate when the
//! landings are close to normal (uncertain inputs each with a small effect); for other
//! clouds (a ring, from a wind direction uniform all round) it is not the median distance.

use crate::physics::wind::bearing_deg;
use serde::{Deserialize, Serialize};

use super::exact::{ExactCoMoments, ExactMoments};
use crate::error::ValidationError;

/// χ²₂(0.95): the 95th percentile of a chi-square with 2 degrees of freedom,
/// `−2 ln(1 − 0.95)` (with two degrees of freedom the chi-square is an exponential of mean
/// 2, so its quantiles are in closed form).
pub const CHI_SQUARE_2_95: f64 = 5.991_464_547_107_979;

/// The names of the branches a rocket of `stages` stages can fly: `main` (the body that
/// carries the top stage) and `spent-stage-N` for each stage N it can drop (every stage
/// but the top), as the flight names them ([`BranchRecord::name`](crate::BranchRecord)).
pub fn branch_names(stages: usize) -> Vec<String> {
    std::iter::once(crate::flight::MAIN_BRANCH.to_owned())
        .chain((1..stages).map(crate::flight::spent_branch_name))
        .collect()
}

/// How one body of one flight came down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Landing {
    /// The flight has no such body (its stages never parted), or it failed.
    Absent,
    /// The body flew but did not land: still in the air at `t_max`, or never off the pad.
    NotLanded,
    /// It landed here.
    At {
        /// m east of the pad.
        x_m: f64,
        /// m north of the pad.
        y_m: f64,
    },
}

/// An ellipse about the mean landing point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipse {
    /// Half the major axis, m.
    pub semi_major_m: f64,
    /// Half the minor axis, m.
    pub semi_minor_m: f64,
    /// The major axis's bearing, degrees clockwise from north, in [0, 180); NaN when the
    /// axes are equal.
    pub orientation_deg: f64,
}

/// The landing dispersion of one branch (module docs). Figures of fewer than two landings
/// (one for the mean) are NaN.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dispersion {
    /// The branch: `main`, `spent-stage-1`, ...
    pub branch: String,
    /// Flights (of those that gave figures) in which this body flew.
    pub flights: u64,
    /// Of those, the flights in which it landed: the points below.
    pub landed: u64,
    /// Of those, the flights in which it did not land.
    pub not_landed: u64,
    /// Mean landing point, m east of the pad.
    pub mean_x_m: f64,
    /// Mean landing point, m north of the pad.
    pub mean_y_m: f64,
    /// The mean landing point's distance from the pad, m.
    pub mean_range_m: f64,
    /// The mean landing point's bearing from the pad, degrees clockwise from north in
    /// [0, 360) (0 at the pad).
    pub mean_bearing_deg: f64,
    /// Sample standard deviation east, m.
    pub sd_x_m: f64,
    /// Sample standard deviation north, m.
    pub sd_y_m: f64,
    /// Sample covariance of east and north, m².
    pub covariance_xy_m2: f64,
    /// Correlation of east and north, in [−1, 1]; NaN when either spread is 0.
    pub correlation: f64,
    /// The 1σ ellipse.
    pub ellipse_1sigma: Ellipse,
    /// The 95 % ellipse.
    pub ellipse_95: Ellipse,
    /// Circular error probable, m: the normal model's ([`circular_error_probable`]).
    pub cep_m: f64,
}

/// The landing points of one branch as they stream in: exact sums that merge.
#[derive(Debug, Clone, PartialEq)]
pub struct RunningDispersion {
    branch: String,
    flights: u64,
    points: ExactCoMoments,
}

/// Everything a [`RunningDispersion`] holds, as plain numbers and text: the sums as exact
/// hexadecimal integers, as [`StatsState`](super::StatsState) writes them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DispersionState {
    /// The branch.
    pub branch: String,
    /// Flights in which the body flew.
    pub flights: u64,
    /// Of those, the flights in which it landed.
    pub landed: u64,
    /// Σx, in units of 2^−1074 (`0x…p-1074`).
    pub sum_x: String,
    /// Σy, likewise.
    pub sum_y: String,
    /// Σx², in units of 2^−2148 (`0x…p-2148`).
    pub sum_of_squares_x: String,
    /// Σy², likewise.
    pub sum_of_squares_y: String,
    /// Σxy, likewise, signed.
    pub sum_of_products: String,
}

impl RunningDispersion {
    /// No flights yet of the branch `branch`.
    pub fn new(branch: impl Into<String>) -> Self {
        Self {
            branch: branch.into(),
            flights: 0,
            points: ExactCoMoments::new(),
        }
    }

    /// The branch.
    pub fn branch(&self) -> &str {
        &self.branch
    }

    /// Flights in which the body flew.
    pub fn flights(&self) -> u64 {
        self.flights
    }

    /// Of those, flights in which it landed.
    pub fn landed(&self) -> u64 {
        self.points.count()
    }

    /// Adds one flight's `landing` of this body: nothing if [`Landing::Absent`]; a flight
    /// if it did not land; a flight and its point if it landed (a point that is not finite
    /// counts as not landed).
    pub fn record(&mut self, landing: Landing) {
        match landing {
            Landing::Absent => {}
            Landing::NotLanded => self.flights += 1,
            Landing::At { x_m, y_m } => {
                self.flights += 1;
                if x_m.is_finite() && y_m.is_finite() {
                    self.points.add(x_m, y_m);
                }
            }
        }
    }

    /// Adds every flight of `other`: exact, so any grouping of the same flights merges to
    /// the same sums, bit for bit.
    ///
    /// # Errors
    /// `other` is of another branch.
    pub fn merge(&mut self, other: &Self) -> Result<(), ValidationError> {
        if other.branch != self.branch {
            return Err(ValidationError::new(
                "dispersion.branch",
                f64::NAN,
                format!("`{}`, the same branch as this one", self.branch),
            ));
        }
        self.flights += other.flights;
        self.points.merge(&other.points);
        Ok(())
    }

    /// The figures (module docs).
    pub fn summary(&self) -> Dispersion {
        let (x, y) = (self.points.x(), self.points.y());
        let (mean_x, mean_y) = (x.mean(), y.mean());
        let (var_x, var_y, cov) = (x.variance(), y.variance(), self.points.covariance());
        let (sd_x, sd_y) = (var_x.sqrt(), var_y.sqrt());
        let correlation = if sd_x > 0.0 && sd_y > 0.0 {
            (cov / (sd_x * sd_y)).clamp(-1.0, 1.0)
        } else {
            f64::NAN
        };
        let (l1, l2, orientation) = principal_axes(var_x, var_y, cov);
        let one = Ellipse {
            semi_major_m: l1.sqrt(),
            semi_minor_m: l2.sqrt(),
            orientation_deg: orientation,
        };
        let k = CHI_SQUARE_2_95.sqrt();
        Dispersion {
            branch: self.branch.clone(),
            flights: self.flights,
            landed: self.landed(),
            not_landed: self.flights.saturating_sub(self.landed()),
            mean_x_m: mean_x,
            mean_y_m: mean_y,
            mean_range_m: mean_x.hypot(mean_y),
            mean_bearing_deg: bearing_deg(mean_x, mean_y),
            sd_x_m: sd_x,
            sd_y_m: sd_y,
            covariance_xy_m2: cov,
            correlation,
            ellipse_1sigma: one,
            ellipse_95: Ellipse {
                semi_major_m: k * one.semi_major_m,
                semi_minor_m: k * one.semi_minor_m,
                ..one
            },
            cep_m: circular_error_probable(l1, l2),
        }
    }

    /// Everything held, as plain numbers and text.
    pub fn state(&self) -> DispersionState {
        let (x, y) = (self.points.x(), self.points.y());
        DispersionState {
            branch: self.branch.clone(),
            flights: self.flights,
            landed: self.landed(),
            sum_x: x.sum_text(),
            sum_y: y.sum_text(),
            sum_of_squares_x: x.squares_text(),
            sum_of_squares_y: y.squares_text(),
            sum_of_products: self.points.products_text(),
        }
    }

    /// The accumulator `state` describes.
    ///
    /// # Errors
    /// A state that no flights give: the key at fault (`sum_x`, `sum_of_products`,
    /// `landed`, ...) and what is wrong with it.
    pub fn from_state(state: &DispersionState) -> Result<Self, (String, String)> {
        if state.landed > state.flights {
            return Err((
                "landed".into(),
                format!(
                    "{} landings in {} flights: a body lands at most once a flight",
                    state.landed, state.flights
                ),
            ));
        }
        let axis = |suffix: &str, sum: &str, squares: &str| {
            ExactMoments::from_text(state.landed, sum, squares).map_err(|(k, m)| {
                let key = if k == "sum" { "sum" } else { "sum_of_squares" };
                (format!("{key}_{suffix}"), m)
            })
        };
        let x = axis("x", &state.sum_x, &state.sum_of_squares_x)?;
        let y = axis("y", &state.sum_y, &state.sum_of_squares_y)?;
        let points = ExactCoMoments::from_parts(x, y, &state.sum_of_products)
            .map_err(|(k, m)| (k.to_owned(), m))?;
        Ok(Self {
            branch: state.branch.clone(),
            flights: state.flights,
            points,
        })
    }
}

/// The eigenvalues `λ₁ ≥ λ₂ ≥ 0` of `[[a, c], [c, b]]` and the bearing of the eigenvector
/// of `λ₁`, degrees clockwise from north in [0, 180) (NaN when `λ₁ = λ₂`); all NaN when
/// any input is.
fn principal_axes(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    if a.is_nan() || b.is_nan() || c.is_nan() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let half = (a - b) / 2.0;
    let h = half.hypot(c);
    let m = (a + b) / 2.0;
    // λ₂ of a covariance is ≥ 0; rounding can take a near-singular one a few ulp below.
    let (l1, l2) = (m + h, (m - h).max(0.0));
    if h == 0.0 {
        return (l1, l2, f64::NAN);
    }
    // The major axis's angle from east, counter-clockwise; a bearing is 90° less it.
    let from_east = 0.5 * (2.0 * c).atan2(a - b);
    (l1, l2, wrap(90.0 - from_east.to_degrees(), 180.0))
}

/// `degrees` in [0, `period`) (`rem_euclid` can round a tiny negative angle up to the
/// period itself).
fn wrap(degrees: f64, period: f64) -> f64 {
    let w = degrees.rem_euclid(period);
    if w >= period {
        0.0
    } else {
        w
    }
}

/// Nodes of the quadrature over a half period in [`within_circle`].
const CEP_NODES: usize = 256;

/// `P(|Z| ≤ r)` for `Z` normal with mean 0 and covariance `diag(l1, l2)`.
///
/// Written in whitened polar coordinates `Z = (√l1 ρ cos φ, √l2 ρ sin φ)`, where ρ is
/// Rayleigh (`P(ρ > s) = exp(−s²/2)`) and φ uniform and independent of it: `|Z| ≤ r` is
/// `ρ² (l1 cos²φ + l2 sin²φ) ≤ r²`, so
/// `P = 1 − (1/π) ∫₀^π exp(−r² / (2 (l1 cos²φ + l2 sin²φ))) dφ`
/// (with `l1 = l2` it is the Rayleigh `1 − exp(−r²/2l)`, with `l2 = 0` Craig's form of
/// `erf(r/√(2 l1))`: J. W. Craig, "A new, simple and exact result for calculating the
/// probability of error for two-dimensional signal constellations", IEEE MILCOM 1991).
/// The integrand is smooth and π-periodic, so the midpoint rule converges faster than any
/// power of the nodes; it is even about π/2, so the half period is summed. 256 nodes on the
/// half period are within 1e-14 of the integral for every ratio l2/l1 in [0, 1] (against
/// 10⁵ nodes).
fn within_circle(r: f64, l1: f64, l2: f64) -> f64 {
    let step = std::f64::consts::FRAC_PI_2 / CEP_NODES as f64;
    let mut sum = 0.0;
    for k in 0..CEP_NODES {
        let phi = (k as f64 + 0.5) * step;
        let (s, c) = phi.sin_cos();
        let spread = l1 * c * c + l2 * s * s;
        if spread > 0.0 {
            sum += (-r * r / (2.0 * spread)).exp();
        }
    }
    1.0 - sum / CEP_NODES as f64
}

/// The circular error probable of a bivariate normal whose covariance has the eigenvalues
/// `l1 ≥ l2 ≥ 0` (m²): the radius r about its mean with `P(|Z| ≤ r) = ½`, m (the median
/// of the Hoyt distribution: R. S. Hoyt, "Probability functions for the modulus and angle
/// of the normal complex variate", Bell System Technical Journal 26, 1947). Found by
/// bisection on the probability in a circle (`within_circle`) to the last bit it resolves,
/// between the degenerate case's `Φ⁻¹(¾) √l1 = 0.6745 √l1` (all the spread on one axis: the
/// least probability in a circle) and the circular case's `√(2 ln 2) √l1 = 1.1774 √l1` (the
/// most). 0 for no spread; NaN for a NaN, `l2 < 0` or `l1 < l2`.
pub fn circular_error_probable(l1: f64, l2: f64) -> f64 {
    if l1.is_nan() || l2.is_nan() || l2 < 0.0 || l1 < l2 {
        return f64::NAN;
    }
    if l1 == 0.0 {
        return 0.0;
    }
    let sigma = l1.sqrt();
    let (mut lo, mut hi) = (0.67 * sigma, 1.18 * sigma);
    loop {
        let mid = lo + (hi - lo) / 2.0;
        if mid <= lo || mid >= hi {
            return hi;
        }
        if within_circle(mid, l1, l2) < 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud(points: &[(f64, f64)]) -> RunningDispersion {
        let mut d = RunningDispersion::new("main");
        for &(x_m, y_m) in points {
            d.record(Landing::At { x_m, y_m });
        }
        d
    }

    /// Φ⁻¹(¾), the upper quartile of the standard normal: 0.674489750196081743 (to 18
    /// digits, from tables of the normal quantile), as the nearest f64.
    const PHI_INV_3_4: f64 = 0.674_489_750_196_081_7;

    /// Relative difference.
    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn a_sample_with_a_known_covariance_has_its_closed_form_figures() {
        // Deviations (2, 2), (−2, 0), (2, 0), (−2, 0), (0, −2) about (100, −50): Σdx² = 16,
        // Σdx dy = 4, Σdy² = 8 over n − 1 = 4, so C = [[4, 1], [1, 2]] exactly; its
        // eigenvalues are 3 ± √2, the major axis is at ½ atan2(2, 2) = 22.5° from east
        // (bearing 67.5°), the correlation 1/√8. Tolerance 1e-15 relative: the sums and C
        // are exact; the square roots and the eigenvalues' formula round a few times.
        let d = cloud(&[
            (102.0, -48.0),
            (98.0, -50.0),
            (102.0, -50.0),
            (98.0, -50.0),
            (100.0, -52.0),
        ])
        .summary();
        assert_eq!((d.flights, d.landed, d.not_landed), (5, 5, 0));
        assert_eq!((d.mean_x_m, d.mean_y_m), (100.0, -50.0));
        assert_eq!(
            (d.sd_x_m, d.sd_y_m, d.covariance_xy_m2),
            (2.0, 2f64.sqrt(), 1.0)
        );
        assert!(rel(d.correlation, 1.0 / 8f64.sqrt()) < 1e-15);
        assert!(rel(d.mean_range_m, 50.0 * 5f64.sqrt()) < 1e-15);
        // The mean is east-south-east: 90° + atan(50/100).
        assert!(rel(d.mean_bearing_deg, 90.0 + 0.5f64.atan().to_degrees()) < 1e-15);
        let e = d.ellipse_1sigma;
        assert!(
            rel(e.semi_major_m, (3.0 + 2f64.sqrt()).sqrt()) < 1e-15,
            "{e:?}"
        );
        assert!(
            rel(e.semi_minor_m, (3.0 - 2f64.sqrt()).sqrt()) < 1e-15,
            "{e:?}"
        );
        assert!((e.orientation_deg - 67.5).abs() < 1e-12, "{e:?}");
        let k = 5.991_464_547_107_979f64.sqrt();
        assert!(rel(d.ellipse_95.semi_major_m, k * e.semi_major_m) < 1e-15);
        assert!(rel(d.ellipse_95.semi_minor_m, k * e.semi_minor_m) < 1e-15);
        assert_eq!(d.ellipse_95.orientation_deg, e.orientation_deg);
        // χ²₂(0.95) = −2 ln 0.05.
        assert!(rel(CHI_SQUARE_2_95, -2.0 * 0.05f64.ln()) < 1e-15);
    }

    #[test]
    fn the_orientation_is_the_major_axis_bearing_from_north() {
        // Spread along east (bearing 90), north (0), north-east (45), north-west (135).
        // Tolerance 1e-12 degrees: atan2 and the degree conversion round.
        for (points, bearing) in [
            (vec![(-3.0, 0.0), (3.0, 0.0), (0.0, 1.0), (0.0, -1.0)], 90.0),
            (vec![(0.0, -3.0), (0.0, 3.0), (1.0, 0.0), (-1.0, 0.0)], 0.0),
            (vec![(-2.0, -2.0), (2.0, 2.0), (1.0, -1.0)], 45.0),
            (vec![(-2.0, 2.0), (2.0, -2.0), (1.0, 1.0)], 135.0),
        ] {
            let o = cloud(&points).summary().ellipse_1sigma.orientation_deg;
            assert!((o - bearing).abs() < 1e-12, "{points:?}: {o}");
        }
        // A round cloud has no major axis.
        let round = cloud(&[(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]).summary();
        assert!(round.ellipse_1sigma.orientation_deg.is_nan());
        assert_eq!(round.correlation, 0.0);
    }

    /// P(|Z| ≤ r) by another route, for the CEP's reference: the integral over the minor
    /// axis y of the normal density times the chance that |x| ≤ √(r² − y²),
    /// `∫ φ(y/σ2)/σ2 erf(√(r² − y²)/(σ1√2)) dy`, with `y = r sin t` (which takes away the
    /// square root's end-point singularity) and Simpson's rule on 20 000 panels.
    fn within_by_simpson(r: f64, l1: f64, l2: f64) -> f64 {
        let (s1, s2) = (l1.sqrt(), l2.sqrt());
        let f = |t: f64| {
            let (y, w) = (r * t.sin(), r * t.cos());
            let density =
                (-0.5 * (y / s2).powi(2)).exp() / (s2 * (2.0 * std::f64::consts::PI).sqrt());
            density * libm::erf(w / (s1 * std::f64::consts::SQRT_2)) * w
        };
        let n = 20_000;
        let (a, b) = (-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
        let h = (b - a) / n as f64;
        let mut sum = f(a) + f(b);
        for k in 1..n {
            sum += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    }

    #[test]
    fn the_cep_has_its_closed_forms_and_agrees_with_another_quadrature() {
        // Circular: 1 − exp(−r²/2σ²) = ½ at r = σ √(2 ln 2). Degenerate (a line): the median
        // of |N(0, σ²)|, σ Φ⁻¹(¾). Tolerance 1e-13 relative: the quadrature's 1e-14
        // over the slope of P at the CEP (about 0.5 per σ).
        let sigma = 2f64.sqrt();
        let circular = circular_error_probable(2.0, 2.0);
        assert!(
            rel(circular, sigma * (2.0 * 2f64.ln()).sqrt()) < 1e-13,
            "{circular}"
        );
        let line = circular_error_probable(5.0, 0.0);
        assert!(rel(line, 5f64.sqrt() * PHI_INV_3_4) < 1e-13, "{line}");
        // Between them, against Simpson on the minor-axis integral (its error below 1e-12
        // of P, so of the CEP): P(CEP) = ½ there, and the CEP rises with the minor axis.
        let mut last = line / 5f64.sqrt();
        for ratio in [0.01, 0.1, 0.3, 0.5, 0.8, 0.99] {
            let cep = circular_error_probable(1.0, ratio * ratio);
            assert!(
                (within_by_simpson(cep, 1.0, ratio * ratio) - 0.5).abs() < 1e-12,
                "ratio {ratio}: CEP {cep}"
            );
            assert!(cep > last, "ratio {ratio}: {cep} after {last}");
            last = cep;
        }
        // It scales with the spread, and the edge cases.
        assert!(
            rel(
                circular_error_probable(400.0, 100.0),
                20.0 * circular_error_probable(1.0, 0.25)
            ) < 1e-13
        );
        assert_eq!(circular_error_probable(0.0, 0.0), 0.0);
        assert!(circular_error_probable(f64::NAN, 0.0).is_nan());
        assert!(circular_error_probable(1.0, -1.0).is_nan());
    }

    #[test]
    fn the_cep_of_known_sets_is_their_covariance_s() {
        // (±1, ±1): C = (4/3) I, so CEP = √(4/3) √(2 ln 2). A line y = 2x through
        // (−1, −2), (0, 0), (1, 2): λ₁ = 10/2 = 5 along it, λ₂ = 0, so CEP = √5 Φ⁻¹(¾).
        // Tolerance 1e-13 relative (as above).
        let square = cloud(&[(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]).summary();
        assert!(
            rel(
                square.cep_m,
                (4.0f64 / 3.0).sqrt() * (2.0 * 2f64.ln()).sqrt()
            ) < 1e-13
        );
        let line = cloud(&[(-1.0, -2.0), (0.0, 0.0), (1.0, 2.0)]).summary();
        assert!(rel(line.cep_m, 5f64.sqrt() * PHI_INV_3_4) < 1e-13);
        assert_eq!(line.ellipse_1sigma.semi_minor_m, 0.0);
        assert!(rel(line.ellipse_1sigma.semi_major_m, 5f64.sqrt()) < 1e-15);
        assert!(rel(line.correlation, 1.0) < 1e-15);
        // Bearing of the line's direction (1, 2): atan2(1, 2) from north.
        assert!((line.ellipse_1sigma.orientation_deg - 0.5f64.atan().to_degrees()).abs() < 1e-12);
    }

    #[test]
    fn flights_that_did_not_land_are_counted_not_averaged() {
        let mut d = cloud(&[(1.0, 2.0), (3.0, 4.0)]);
        d.record(Landing::NotLanded);
        d.record(Landing::Absent);
        d.record(Landing::At {
            x_m: f64::NAN,
            y_m: 0.0,
        });
        let s = d.summary();
        assert_eq!((s.flights, s.landed, s.not_landed), (4, 2, 2));
        assert_eq!((s.mean_x_m, s.mean_y_m), (2.0, 3.0));
        // One landing: a mean, no spread; none: nothing.
        let one = cloud(&[(3.0, -4.0)]).summary();
        assert_eq!(one.mean_range_m, 5.0);
        // South-east by east: 180° − atan(3/4). Tolerance 1e-12 degrees (atan2 rounds).
        assert!((one.mean_bearing_deg - (180.0 - 0.75f64.atan().to_degrees())).abs() < 1e-12);
        assert!(one.sd_x_m.is_nan() && one.cep_m.is_nan() && one.ellipse_95.semi_major_m.is_nan());
        let none = RunningDispersion::new("spent-stage-1").summary();
        assert_eq!((none.flights, none.landed), (0, 0));
        assert!(none.mean_x_m.is_nan() && none.correlation.is_nan());
        // Every landing on one point: no spread at all.
        let still = cloud(&[(0.0, 0.0); 4]).summary();
        assert_eq!((still.cep_m, still.ellipse_1sigma.semi_major_m), (0.0, 0.0));
        assert_eq!(still.mean_bearing_deg, 0.0);
    }

    /// A small deterministic generator (SplitMix64), as uniform numbers in [0, 1).
    fn uniforms(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = s;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^= z >> 31;
                (z >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }

    #[test]
    fn any_split_merges_to_the_bits_of_the_whole_and_states_read_back() {
        let u = uniforms(4001, 3);
        let points: Vec<(f64, f64)> = u
            .chunks(2)
            .map(|p| {
                (
                    40.0 + 7.0 * p[0],
                    -3.0 + 2.0 * p[0] + p.get(1).copied().unwrap_or(0.3),
                )
            })
            .collect();
        let whole = cloud(&points);
        for parts in [2, 3, 7] {
            let size = points.len().div_ceil(parts);
            let mut merged = RunningDispersion::new("main");
            for piece in points.chunks(size).rev() {
                merged.merge(&cloud(piece)).unwrap();
            }
            assert_eq!(merged, whole, "{parts} parts");
            assert_eq!(
                format!("{:?}", merged.summary()),
                format!("{:?}", whole.summary()),
                "every figure to the last bit"
            );
        }
        assert!(whole
            .clone()
            .merge(&RunningDispersion::new("spent-stage-1"))
            .is_err());
        let state = whole.state();
        let back = RunningDispersion::from_state(&state).unwrap();
        assert_eq!(back, whole);
        assert_eq!(back.state(), state);
        let empty = RunningDispersion::new("spent-stage-2");
        assert_eq!(
            RunningDispersion::from_state(&empty.state()).unwrap(),
            empty
        );
    }

    #[test]
    fn a_state_no_flights_give_is_refused_with_its_key() {
        let mut d = cloud(&[(1.0, 2.0), (2.0, 0.5), (4.0, 4.0)]);
        d.record(Landing::NotLanded);
        let state = d.state();
        let refused = |edit: &dyn Fn(&mut DispersionState)| {
            let mut st = state.clone();
            edit(&mut st);
            RunningDispersion::from_state(&st).unwrap_err().0
        };
        assert_eq!(refused(&|s| s.landed = 5), "landed");
        assert_eq!(refused(&|s| s.landed = 2), "sum_of_squares_x");
        assert_eq!(refused(&|s| s.sum_y = "0x1".into()), "sum_y");
        assert_eq!(
            refused(&|s| s.sum_of_squares_y = "-0x1p-2148".into()),
            "sum_of_squares_y"
        );
        assert_eq!(
            refused(&|s| s.sum_of_products = s.sum_of_squares_x.clone()),
            "sum_of_products"
        );
    }

    #[test]
    fn branch_names_are_main_and_every_stage_but_the_top() {
        assert_eq!(branch_names(1), ["main"]);
        assert_eq!(branch_names(3), ["main", "spent-stage-1", "spent-stage-2"]);
    }
}
