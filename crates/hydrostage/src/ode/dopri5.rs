//! Dormand–Prince 5(4) with step-size control, 4th-order dense output and event location.
//!
//! Our own code, about a hundred lines of method: the Rust ODE crates we looked at either
//! have no root finding on the dense output or lose the bracket and report wrong event
//! times (nyx and diffsol, which locate events this way, are the model). No allocation per
//! step: the state is a fixed-size array.
//!
//! Coefficients: Dormand & Prince (1980); error estimate, dense output and step-size
//! heuristics as in Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4–II.6 (`DOPRI5`).

use super::dynamics::{
    crossed, event_values, next_grid_time, Dynamics, Fired, Integrator, Observer, SolverStats,
    Span, Stop, MAX_EVENTS,
};
use super::{StateVec, ACTIVE_SHORT, DIM};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// The 5th-order weights (also the 7th stage: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// 5th minus 4th order weights: the error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Shampine's 4th-order continuous extension).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The Dormand–Prince 5(4) integrator.
///
/// A step is accepted when every component of the embedded error estimate is within its
/// tolerance `atol · error_scale_i + rtol · max(|y_i|, |y_i'|)` (the max norm: stricter
/// than Hairer's RMS norm, under which one badly resolved component can hide behind well
/// resolved ones and the apogee moves by more than the tolerance as it is tightened).
/// Events are
/// located on the dense output by the Illinois method to a few ulps of time; the phase
/// then stops at the first instant at which the event function has reached zero.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5 {
    rtol: f64,
    atol: f64,
    predictive: bool,
}

impl Dopri5 {
    /// With relative tolerance `rtol` and absolute tolerance `atol` (in units of each
    /// component's scale). The caller has validated both.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            predictive: false,
        }
    }

    /// With Gustafsson's predictive step-size control as well (see the step loop): for
    /// solutions whose time scale grows steadily along a phase, as the paper's model's
    /// blow-downs. (The refined model's phases start with transients that end abruptly;
    /// there the prediction gains nothing and loosens the convergence of the apogee:
    /// tightening the tolerance 100-fold then moves the Table 1 apogee by 3.1 times the
    /// tolerance, against 0.53 times without it.)
    pub fn predictive(self) -> Self {
        Self {
            predictive: true,
            ..self
        }
    }

    #[inline]
    fn norm(&self, err: &StateVec, y0: &StateVec, y1: &StateVec, scale: &StateVec) -> f64 {
        self.norm_of::<DIM>(err, y0, y1, scale)
    }

    /// [`Dopri5::norm`] over the first `N` components (the rest are not stepped: their
    /// errors are 0).
    #[inline]
    fn norm_of<const N: usize>(
        &self,
        err: &StateVec,
        y0: &StateVec,
        y1: &StateVec,
        scale: &StateVec,
    ) -> f64 {
        let mut e = [0.0; DIM];
        let mut nan = false;
        for i in 0..N {
            let (a, b) = (y0[i].abs(), y1[i].abs());
            // max(|y0|, |y1|); a NaN in y1 makes the error NaN, rejected below.
            let sc = self.atol * scale[i] + self.rtol * if b > a { b } else { a };
            e[i] = (err[i] / sc).abs();
            nan |= e[i].is_nan();
        }
        if nan {
            return f64::INFINITY; // a trial stage left the model's domain: reject
        }
        // The largest, as a tree: the next step's size waits for it.
        const _: () = assert!(DIM == 9, "the tree below is written for nine components");
        let max = |a: f64, b: f64| if b > a { b } else { a };
        max(
            max(max(e[0], e[1]), max(e[2], e[3])),
            max(max(e[4], e[5]), max(max(e[6], e[7]), e[8])),
        )
    }
}

/// `x^(−1/5)` to within 2 % relative, for `x > 0` (`+∞` or NaN give 0): for the step-size
/// heuristics, without a `powf` call on the path from one step to the next (a `powf` is a
/// noticeable share of a flight's time). The next step waits for this factor, so it is as
/// short a chain as will do: 2 % of a step size is 10 % of its error estimate, well inside
/// the controller's safety factor, and the flights' evaluations and apogees are as with the
/// exact root.
///
/// One step of Newton's method on `y⁻⁵ = x` from a first guess read off the exponent bits
/// (the bits of a positive double are a scaled, biased log2; the guess is within 7.5 %):
/// it takes the relative error e to about 3e², 1.7 %.
fn inverse_fifth_root(x: f64) -> f64 {
    const ONE: i64 = 0x3FF0_0000_0000_0000; // the bits of 1.0
    if !x.is_finite() {
        return 0.0;
    }
    let bits = i64::try_from(x.to_bits()).unwrap_or(i64::MAX);
    let y = f64::from_bits(u64::try_from(ONE - (bits - ONE) / 5).unwrap_or(0));
    let y2 = y * y;
    y * ((6.0 - x * y2 * y2 * y) * 0.2)
}

/// The step-size controller's factor `0.9 · err^(−1/5)` for a step of error `err` (taken
/// as at least 1e-10: no error is no reason to grow without bound).
fn step_factor(err: f64) -> f64 {
    0.9 * inverse_fifth_root(err.max(1e-10))
}

/// The memory term of the stabilised (PI) controller: with it the factor of a step of
/// error `err` after an accepted step of error `err_prev` (taken as at least 1e-4) is
/// `0.9 · err^(−α) · err_prev^β` = [`step_factor`]`(err) · (err^(3/4) err_prev)^(1/25)`, with
/// Hairer's β = 0.04 and α = 1/5 − 0.75 β (*Solving ODEs II*, IV.2, and `DOPRI5`'s
/// default). Where the step is held by the stability boundary rather than by accuracy (the
/// refined model's unsteady water phase, whose outflow relaxes in a fraction of a
/// millisecond), the standard controller alternates growing steps with rejected ones; the
/// memory of the last error damps that (Table 1: 2 rejected steps rather than 10, the
/// apogee 0.04 mm lower). Written with the fifth roots and square roots the path already
/// has, not `powf`.
fn pi_memory(err: f64, err_prev: f64) -> f64 {
    let root = err.sqrt();
    let memory = root * root.sqrt() * err_prev.max(1e-4);
    // z^(1/25) = (z^(−1/5))^(−1/5).
    inverse_fifth_root(inverse_fifth_root(memory))
}

/// `y + h f`.
fn euler_step(y: &StateVec, h: f64, f: &StateVec) -> StateVec {
    let mut out = *y;
    for (o, fi) in out.iter_mut().zip(f) {
        *o += h * fi;
    }
    out
}

/// The dense output of one step from `y0` over `h`.
struct Dense {
    y0: StateVec,
    r2: StateVec,
    r3: StateVec,
    r4: StateVec,
    r5: StateVec,
}

impl Dense {
    fn at(&self, theta: f64) -> StateVec {
        let s = 1.0 - theta;
        let mut y = self.y0;
        for (i, v) in y.iter_mut().enumerate() {
            *v += theta * (self.r2[i] + s * (self.r3[i] + theta * (self.r4[i] + s * self.r5[i])));
        }
        y
    }
}

impl Integrator for Dopri5 {
    fn integrate<D: Dynamics, O: Observer<D::Output> + ?Sized>(
        &self,
        sys: &D,
        span: Span,
        stats: &mut SolverStats,
        observer: &mut O,
    ) -> Stop {
        if sys.active() == ACTIVE_SHORT {
            self.run::<ACTIVE_SHORT, D, O>(sys, span, stats, observer)
        } else {
            self.run::<DIM, D, O>(sys, span, stats, observer)
        }
    }
}

impl Dopri5 {
    /// [`Integrator::integrate`] stepping the first `N` components of the state (the rest
    /// carried as they are).
    fn run<const N: usize, D: Dynamics, O: Observer<D::Output> + ?Sized>(
        &self,
        sys: &D,
        span: Span,
        stats: &mut SolverStats,
        observer: &mut O,
    ) -> Stop {
        let Span {
            t0,
            y0,
            t_end,
            max_steps,
            step_hint,
        } = span;
        let scale = sys.error_scale();
        let n_events = sys.event_count().min(MAX_EVENTS);
        let mut g = event_values(sys, t0, &y0);
        // The event values one accepted step back, and that step's size (none yet).
        let mut g_back = [0.0; MAX_EVENTS];
        let mut h_back = 0.0_f64;
        let interval = observer.output_interval();
        let mut next_grid = interval.map_or(f64::INFINITY, |dt| next_grid_time(t0, dt));

        let (mut t, mut y) = (t0, y0);
        let (mut k1, out0) = sys.eval(t, &y);
        stats.evaluations += 1;
        observer.step(t, &y, &k1, Some(&out0));
        let mut h = match step_hint {
            Some(h) if h.is_finite() && h > 0.0 => h.min(t_end - t),
            _ => self.initial_step(sys, t, &y, &k1, &scale, t_end - t, stats),
        };
        let mut steps = 0;
        let mut rejected_last = false;
        // The size and error of the last accepted step of this phase.
        let mut last_accepted: Option<(f64, f64)> = None;
        loop {
            if t >= t_end {
                return Stop::End { t, y };
            }
            if steps >= max_steps {
                return Stop::StepLimit { t };
            }
            // A step reaches at most twice as far as the secant of each located event's
            // function over the last step says the event is: past a phase's end its
            // functions are continuations, and a step that strides far into one fails its
            // error test (one such rejection at the end of nearly every phase) or, accepted,
            // carries the continuation's error into the state at the event.
            if h_back > 0.0 {
                for i in 0..n_events {
                    let slope = (g[i] - g_back[i]) / h_back;
                    if g[i] < 0.0 && slope > 0.0 && sys.event_located(i) {
                        let reach = -2.0 * g[i] / slope;
                        if reach < h {
                            h = reach.max(1e-3 * h);
                        }
                    }
                }
            }
            let last = t + h >= t_end;
            let smallest = 4.0 * f64::EPSILON * t.abs().max(1e-3);
            if last {
                h = t_end - t;
                if h <= smallest {
                    // Within rounding of the end (an event located just before it): nothing
                    // is left to integrate.
                    return Stop::End { t, y };
                }
            }
            if !(h.is_finite() && h > smallest) {
                return Stop::StepSizeUnderflow { t };
            }
            // The stages. Each is a chain through the right-hand side, so the step's time is
            // the sum of their latencies: the weights carry h, and each sum adds its newest
            // stage last, so that everything but one multiply-add is ready before it is.
            let w = |a: f64| h * a;
            let (a31, a32) = (w(A31), w(A32));
            let (a41, a42, a43) = (w(A41), w(A42), w(A43));
            let (a51, a52, a53, a54) = (w(A51), w(A52), w(A53), w(A54));
            let (a61, a62, a63, a64, a65) = (w(A61), w(A62), w(A63), w(A64), w(A65));
            let (b1, b3, b4, b5, b6) = (w(B1), w(B3), w(B4), w(B5), w(B6));
            let mut yt = y;
            for i in 0..N {
                yt[i] = y[i] + w(A21) * k1[i];
            }
            let k2 = sys.rate(t + C2 * h, &yt);
            for i in 0..N {
                yt[i] = (y[i] + a31 * k1[i]) + a32 * k2[i];
            }
            let k3 = sys.rate(t + C3 * h, &yt);
            for i in 0..N {
                yt[i] = (y[i] + (a41 * k1[i] + a42 * k2[i])) + a43 * k3[i];
            }
            let k4 = sys.rate(t + C4 * h, &yt);
            for i in 0..N {
                yt[i] = (y[i] + (a51 * k1[i] + a52 * k2[i] + a53 * k3[i])) + a54 * k4[i];
            }
            let k5 = sys.rate(t + C5 * h, &yt);
            for i in 0..N {
                yt[i] =
                    (y[i] + (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i])) + a65 * k5[i];
            }
            let k6 = sys.rate(t + h, &yt);
            let mut y1 = y;
            for i in 0..N {
                y1[i] = (y[i] + (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i])) + b6 * k6[i];
            }
            let t1 = if last { t_end } else { t + h };
            // FSAL: the end of this step is the start of the next, where the observer may
            // want the model's outputs too.
            let (k7, out7) = if observer.wants_output() {
                let (k, o) = sys.eval(t1, &y1);
                (k, Some(o))
            } else {
                (sys.rate(t1, &y1), None)
            };
            stats.evaluations += 6;
            let (e1, e3, e4, e5, e6, e7) = (w(E1), w(E3), w(E4), w(E5), w(E6), w(E7));
            let mut err_vec = [0.0; DIM];
            for i in 0..N {
                err_vec[i] =
                    e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i];
            }
            let err = self.norm_of::<N>(&err_vec, &y, &y1, &scale);
            if !err.is_finite() || err > 1.0 {
                // Reject: shrink, with the safety factor 0.8 rather than 0.9 (as MATLAB's
                // ode45 does after a failure: a step that fails is often one past the range
                // where its error goes as h^5, so 0.9 would often fail again), and more
                // cautiously still after a non-finite trial.
                stats.rejected_steps += 1;
                rejected_last = true;
                h *= if err.is_finite() {
                    (0.8 / 0.9 * step_factor(err)).max(0.2)
                } else {
                    0.25
                };
                continue;
            }
            steps += 1;
            stats.steps += 1;
            if !y1.iter().all(|v| v.is_finite()) {
                return Stop::NonFinite { t: t1 };
            }

            // Events: sign changes over the step, located on the dense output.
            let mut g1 = [0.0; MAX_EVENTS];
            let mut any = false;
            for i in 0..n_events {
                g1[i] = sys.event(i, t1, &y1);
                any |= crossed(g[i], g1[i]);
            }
            let dense = || {
                let mut d = Dense {
                    y0: y,
                    r2: [0.0; DIM],
                    r3: [0.0; DIM],
                    r4: [0.0; DIM],
                    r5: [0.0; DIM],
                };
                for i in 0..N {
                    d.r2[i] = y1[i] - y[i];
                    d.r3[i] = h * k1[i] - d.r2[i];
                    d.r4[i] = d.r2[i] - h * k7[i] - d.r3[i];
                    d.r5[i] = h
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                }
                d
            };
            let mut grid_until =
                |next_grid: &mut f64, t_stop: f64, dense: &Dense, stats: &mut SolverStats| {
                    while *next_grid <= t_stop {
                        let tg = *next_grid;
                        let yg = if tg >= t1 { y1 } else { dense.at((tg - t) / h) };
                        let (dyg, outg) = sys.eval(tg, &yg);
                        stats.evaluations += 1;
                        observer.grid(tg, &yg, &dyg, &outg);
                        *next_grid = next_grid_time(tg, interval.unwrap_or(f64::INFINITY));
                    }
                };
            if any {
                let dense = dense();
                let mut theta = [f64::INFINITY; MAX_EVENTS];
                for i in 0..n_events {
                    if crossed(g[i], g1[i]) {
                        theta[i] = if sys.event_located(i) {
                            locate(
                                |th| sys.event(i, t + th * h, &dense.at(th)),
                                g[i],
                                g1[i],
                                h,
                                t,
                            )
                        } else {
                            1.0
                        };
                    }
                }
                let earliest = |theta: &[f64; MAX_EVENTS]| {
                    theta
                        .iter()
                        .take(n_events)
                        .copied()
                        .fold(f64::INFINITY, f64::min)
                };
                let mut first = earliest(&theta);
                if first < 1.0 {
                    // An event function may cross and cross back within a step that another
                    // event ends early (a function of a state continued past that event):
                    // look at each of the others again at the earliest instant found.
                    let y_first = dense.at(first);
                    for i in 0..n_events {
                        if theta[i].is_finite() {
                            continue;
                        }
                        let gi = sys.event(i, t + first * h, &y_first);
                        if crossed(g[i], gi) {
                            theta[i] = if sys.event_located(i) {
                                let span = first;
                                span * locate(
                                    |u| sys.event(i, t + u * span * h, &dense.at(u * span)),
                                    g[i],
                                    gi,
                                    span * h,
                                    t,
                                )
                            } else {
                                first
                            };
                        }
                    }
                    first = earliest(&theta);
                }
                let tol = 8.0 * f64::EPSILON * (t.abs() + h) / h;
                let mut fired = Fired::default();
                for (i, th) in theta.iter().enumerate().take(n_events) {
                    if *th <= first + tol {
                        fired.insert(i);
                    }
                }
                let (t_star, y_star) = if first >= 1.0 {
                    (t1, y1)
                } else {
                    (t + first * h, dense.at(first))
                };
                if interval.is_some() {
                    grid_until(&mut next_grid, t_star, &dense, stats);
                }
                // What the controller would try next from this step's error.
                let step_hint = h * step_factor(err).clamp(0.2, 10.0);
                return Stop::Event {
                    t: t_star,
                    y: y_star,
                    fired,
                    step_hint,
                };
            }
            if interval.is_some() && next_grid <= t1 {
                grid_until(&mut next_grid, t1, &dense(), stats);
            }
            t = t1;
            y = y1;
            k1 = k7;
            g_back = g;
            h_back = h;
            g = g1;
            if t < t_end {
                // (At t_end the caller records the final state itself.)
                observer.step(t, &y, &k1, out7.as_ref());
            }
            // Next step size (no growth right after a rejection). With predictive control,
            // unless the step followed a rejection, also Gustafsson's predictive factor,
            // which follows the trend of the errors, and the larger of the two: where the
            // solution's time scale grows along the phase (the paper's blow-downs), the
            // standard factor alone keeps each error far below the tolerance (0.16 of it in
            // the paper's air phases, the steps growing by 30 % each); the predictive one
            // lets them grow as fast as the tolerance allows.
            let mut fac = step_factor(err);
            let e = err.max(1e-10);
            match (self.predictive, last_accepted) {
                (true, Some((h_prev, e_prev))) if !rejected_last => {
                    fac = fac.max(fac * (h / h_prev) * inverse_fifth_root(e / e_prev));
                }
                (false, Some((_, e_prev))) => fac *= pi_memory(e, e_prev),
                _ => {}
            }
            last_accepted = Some((h, e));
            h *= if rejected_last {
                fac.clamp(0.2, 1.0)
            } else {
                fac.clamp(0.2, 10.0)
            };
            rejected_last = false;
        }
    }
}

impl Dopri5 {
    /// A first step from the size of the solution and of its derivatives (Hairer's
    /// `HINIT`), one extra evaluation.
    #[allow(clippy::too_many_arguments)]
    fn initial_step<D: Dynamics>(
        &self,
        sys: &D,
        t: f64,
        y: &StateVec,
        f0: &StateVec,
        scale: &StateVec,
        h_max: f64,
        stats: &mut SolverStats,
    ) -> f64 {
        let zero = [0.0; DIM];
        let d0 = self.norm(y, &zero, &zero, scale).max(0.0);
        let d1 = self.norm(f0, y, y, scale);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(h_max);
        let y1 = euler_step(y, h0, f0);
        let f1 = sys.rate(t + h0, &y1);
        stats.evaluations += 1;
        let df = euler_step(&f1, -1.0, f0);
        let d2 = self.norm(&df, y, y, scale) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            // (0.01 / max(d1, d2))^(1/5)
            inverse_fifth_root(100.0 * d1.max(d2))
        };
        (100.0 * h0).min(h1).min(h_max)
    }
}

/// The first θ in (0, 1] at which `f(θ)` has fired, with `f(0) = g0` not fired and
/// `f(1) = g1` fired, by the Illinois variant of regula falsi. Returns the fired end of a
/// bracket a few ulps of time wide, so that the state there is past the event.
fn locate(f: impl Fn(f64) -> f64, g0: f64, g1: f64, h: f64, t: f64) -> f64 {
    let strict = g0 == 0.0;
    let fired = |v: f64| if strict { v > 0.0 } else { v >= 0.0 };
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let (mut flo, mut fhi) = (g0, g1);
    let tol = 4.0 * f64::EPSILON * (t.abs() + h) / h;
    let mut side = 0;
    for _ in 0..200 {
        if hi - lo <= tol {
            break;
        }
        let mut th = (lo * fhi - hi * flo) / (fhi - flo);
        if !(th.is_finite() && th > lo && th < hi) {
            th = 0.5 * (lo + hi);
        }
        // Keep half a tolerance from either end: near the root the secant point lands
        // within a hair of the end that has stopped moving, and this nudge puts the next
        // point across the root, so the bracket collapses instead of creeping.
        let margin = 0.5 * tol;
        th = th.clamp(lo + margin, hi - margin);
        let v = f(th);
        if fired(v) {
            hi = th;
            fhi = v;
            if v == 0.0 {
                // An exact root (a function linear in a state, as a mass reaching zero):
                // the secant would land on it again and again while bisection creeps up
                // from below; nothing before it has fired but within rounding.
                break;
            }
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        } else {
            lo = th;
            flo = v;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_fifth_root_to_two_percent() {
        let mut x = 1e-300_f64;
        while x < 1e300 {
            let exact = x.powf(-0.2);
            let got = inverse_fifth_root(x);
            assert!(
                ((got - exact) / exact).abs() < 0.02,
                "{x}: {got} vs {exact}"
            );
            x *= 1.37;
        }
        assert_eq!(inverse_fifth_root(f64::INFINITY), 0.0);
        assert_eq!(step_factor(0.0), step_factor(1e-10));
        assert_eq!(step_factor(f64::INFINITY).clamp(0.2, 10.0), 0.2);
    }

    #[test]
    fn illinois_finds_a_root_to_a_few_ulps_in_few_evaluations() {
        use std::cell::Cell;
        // Roots of θ³ − c on (0, 1): c^(1/3); and of a steep exponential.
        for c in [0.001, 0.3, 0.7, 0.999] {
            let calls = Cell::new(0);
            let f = |th: f64| {
                calls.set(calls.get() + 1);
                th * th * th - c
            };
            let root = locate(f, -c, 1.0 - c, 1.0, 0.0);
            assert!((root - c.cbrt()).abs() < 1e-14, "{c}: {root}");
            assert!(root * root * root - c >= 0.0, "the fired side");
            assert!(calls.get() <= 16, "{c}: {} evaluations", calls.get());
        }
        let root = locate(
            |th| (20.0 * th).exp() - 2.0,
            -1.0,
            20f64.exp() - 2.0,
            1.0,
            0.0,
        );
        assert!((root - 2f64.ln() / 20.0).abs() < 1e-14, "{root}");
    }
}
