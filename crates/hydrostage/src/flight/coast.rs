//! A coast flown in closed form ([`crate::physics::ballistic`]) as an integrator would fly
//! it: the same [`Stop`] values, the observer's steps and output grid, the apogee and the
//! landing at their exact instants. The driver uses it for adaptive runs only
//! (`analytic_coast`); the paper's Euler procedure steps its coast as the paper does.

use crate::models::state::{HEIGHT, VELOCITY};
use crate::ode::{next_grid_time, Dynamics, Fired, Observer, SolverStats, Span, StateVec, Stop};
use crate::physics::ballistic::{Ballistic, Fall, Rise};

/// Spacing of the samples a closed-form coast reports to a record without an output grid
/// (`output_interval`), s: multiples of it from t = 0, so that plots stay smooth (an
/// adaptive integrator samples a coast at its steps, a few per second).
pub const SAMPLE_SPACING: f64 = 0.01;

/// The event functions of a coast phase, by index: the apogee (`−V`) and the landing
/// (`−S`), each fired as the integrators fire them (from negative to zero or positive, or
/// from exactly zero to positive).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Watches {
    /// Index of the apogee event, if watched.
    pub apogee: Option<usize>,
    /// Index of the landing event, if watched.
    pub landing: Option<usize>,
}

/// A whole coast from its start: the rise (if it starts upward), then the fall.
struct Path {
    t0: f64,
    y0: StateVec,
    rise: Option<Rise>,
    /// Start of the fall (the apogee, or `t0`), s, and its height, m.
    t_top: f64,
    s_top: f64,
    fall: Fall,
    /// Whether the fall ends on the ground (the landing is watched and can fire).
    lands: bool,
}

impl Path {
    fn at(&self, t: f64) -> StateVec {
        let mut y = self.y0;
        match self.rise {
            Some(rise) if t < self.t_top => {
                let (gain, v) = rise.at(t - self.t0);
                y[HEIGHT] = (self.y0[HEIGHT] + gain).min(self.s_top);
                y[VELOCITY] = v;
            }
            _ => {
                let (drop, w) = self.fall.at(t - self.t_top);
                let s = self.s_top - drop;
                // Above the ground until the landing, whatever the rounding.
                y[HEIGHT] = if self.lands { s.max(0.0) } else { s };
                y[VELOCITY] = -w;
            }
        }
        y
    }
}

/// Flies the coast of `sys` from `span.t0` until the apogee or the landing of `watches`
/// fires or `span.t_end` is reached, in closed form, as an integrator would: the same
/// [`Stop`] values (an event's state is the event's, `V = 0` at the apogee and `S = 0` at
/// the landing; no step hint), `observer.step` at the start, and the record's samples.
///
/// `sys` must be a ballistic coast with motion `coast` and no other events; it is evaluated
/// only for the quantities the observer records (forces, mass). Samples: on the observer's
/// output grid if it has one (`observer.grid`, as the integrators), otherwise every
/// `spacing` s if given (`observer.step`, strictly before the stop, whose state the caller
/// records). Adds its evaluations to `stats`, and no steps.
pub fn integrate<D: Dynamics, O: Observer<D::Output> + ?Sized>(
    sys: &D,
    coast: &Ballistic,
    watches: Watches,
    span: Span,
    spacing: Option<f64>,
    stats: &mut SolverStats,
    observer: &mut O,
) -> Stop {
    let Span { t0, y0, t_end, .. } = span;
    let (dy, out) = sys.eval(t0, &y0);
    stats.evaluations += 1;
    observer.step(t0, &y0, &dy, Some(&out));
    let (s0, v0) = (y0[HEIGHT], y0[VELOCITY]);
    if !(s0.is_finite() && v0.is_finite() && coast.is_valid()) {
        return Stop::NonFinite { t: t0 };
    }

    let rise = (v0 > 0.0).then(|| coast.rise(v0));
    let (t_top, s_top) = rise.map_or((t0, s0), |r| (t0 + r.duration, s0 + r.gain));
    // The landing's −S is below zero all the way down to the ground from a start at or
    // above it (from exactly S = 0 it fires as soon as S < 0: at once on the way down).
    let lands = watches.landing.is_some() && s_top >= 0.0;
    let w0 = if rise.is_some() { 0.0 } else { -v0 };
    let reach = if lands {
        s_top
    } else {
        // At most this far by t_end (drag only slows a fall from below v_t, and above it
        // the fall is slower than this bound too).
        let left = (t_end - t_top).max(0.0);
        left * (w0 + 0.5 * coast.gravity * left)
    };
    let fall = coast.fall(w0, reach);
    let path = Path {
        t0,
        y0,
        rise,
        t_top,
        s_top,
        fall,
        lands,
    };

    // The apogee's −V fires at the top of a rise, or at once from V = 0 (V < 0 right after).
    let apogee = watches.apogee.and_then(|i| {
        if rise.is_some() {
            Some((i, t_top))
        } else {
            (v0 == 0.0).then_some((i, t0))
        }
    });
    // The landing ends the fall from the top; it stops this phase only if no apogee comes
    // first, or if the top is on the ground (then both fire at once).
    let landing = watches
        .landing
        .filter(|_| lands && (apogee.is_none() || s_top <= 0.0))
        .map(|i| (i, t_top + fall.time_to(s_top)));
    let first = [apogee, landing]
        .into_iter()
        .flatten()
        .map(|(_, t)| t)
        .fold(f64::INFINITY, f64::min);
    let t_stop = first.min(t_end);

    let interval = observer.output_interval();
    let mut sample = |t: f64, grid: bool, stats: &mut SolverStats| {
        let y = path.at(t);
        let (dy, out) = sys.eval(t, &y);
        stats.evaluations += 1;
        if grid {
            observer.grid(t, &y, &dy, &out);
        } else {
            observer.step(t, &y, &dy, Some(&out));
        }
    };
    if let Some(interval) = interval {
        let mut t = next_grid_time(t0, interval);
        while t <= t_stop {
            sample(t, true, stats);
            t = next_grid_time(t, interval);
        }
    } else if let Some(spacing) = spacing {
        let mut t = next_grid_time(t0, spacing);
        while t < t_stop {
            sample(t, false, stats);
            t = next_grid_time(t, spacing);
        }
    }

    if first > t_end {
        let y = path.at(t_end);
        return if y.iter().all(|v| v.is_finite()) {
            Stop::End { t: t_end, y }
        } else {
            Stop::NonFinite { t: t_end }
        };
    }
    let mut fired = Fired::default();
    for (i, t) in [apogee, landing].into_iter().flatten() {
        if t == first {
            fired.insert(i);
        }
    }
    // The event's state: at the apogee the top of the rise (or the start), V = 0; at the
    // landing the ground, with the speed of the fall.
    let mut y = y0;
    if apogee.is_some_and(|(_, t)| t == first) {
        y[HEIGHT] = s_top;
        y[VELOCITY] = 0.0;
    } else {
        y[VELOCITY] = -fall.speed(first - t_top);
    }
    if landing.is_some_and(|(_, t)| t == first) {
        y[HEIGHT] = 0.0;
    }
    if !y.iter().all(|v| v.is_finite()) {
        return Stop::NonFinite { t: first };
    }
    Stop::Event {
        t: first,
        y,
        fired,
        step_hint: f64::NAN,
    }
}
