//! The largest mean acceleration over any window of a given length: what an accelerometer
//! that averages over the window reads (1 ms for one logging at 1 kHz).
//!
//! The mean acceleration over `[t, t + w]` is `(V(t + w) − V(t)) / w`. Between the steps
//! an integrator reports, V is interpolated: linearly for a fixed-step run (exactly what
//! Euler's step does) or by the cubic Hermite polynomial through the values and
//! derivatives at both ends for an adaptive run. The window's mean is then piecewise
//! smooth in its start, with its largest values where the window starts or ends at a
//! step, and those are the windows this checks: each step's as it ends, and each step's
//! as it starts once the run has gone `w` past it.

/// The accelerometer's window, s: the mean over 1 ms, as a logger at 1 kHz reads.
pub(super) const ACCELEROMETER_WINDOW: f64 = 1e-3;

/// One reported point of the velocity.
#[derive(Debug, Clone, Copy)]
struct Point {
    t: f64,
    v: f64,
    /// dV/dt arriving at `t` (the end of the step before).
    a_in: f64,
    /// dV/dt leaving `t` (the start of the step after): differs from `a_in` where a phase
    /// changes the forces at an event.
    a_out: f64,
}

/// The largest mean of dV/dt over any window of `width` seconds along one body's path.
#[derive(Debug, Clone)]
pub(super) struct WindowMax {
    width: f64,
    hermite: bool,
    /// The points reported, in time order; those from `head` on are kept: a queue in a
    /// vector, compacted now and then, rather than a `VecDeque`, whose wrapping indices
    /// cost more on this path, which every step of every flight takes.
    points: Vec<Point>,
    /// Index in `points` of the first kept point.
    head: usize,
    /// Index among the kept points of the first whose window starting there has not
    /// reached its end yet.
    open: usize,
    first: Option<(f64, f64)>,
    best: f64,
}

impl WindowMax {
    /// A window of `width` s over velocities interpolated by Hermite cubics (`hermite`) or
    /// linearly between the reported points.
    pub(super) fn new(width: f64, hermite: bool) -> Self {
        Self {
            width,
            hermite,
            points: Vec::with_capacity(16),
            head: 0,
            open: 0,
            first: None,
            best: f64::NEG_INFINITY,
        }
    }

    /// The velocity at `t` on the step from `p0` to `p1`.
    fn interpolate(&self, p0: &Point, p1: &Point, t: f64) -> f64 {
        let h = p1.t - p0.t;
        if h <= 0.0 {
            return p1.v;
        }
        let s = ((t - p0.t) / h).clamp(0.0, 1.0);
        if !self.hermite {
            return p0.v + s * (p1.v - p0.v);
        }
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * p0.v
            + (s3 - 2.0 * s2 + s) * h * p0.a_out
            + (-2.0 * s3 + 3.0 * s2) * p1.v
            + (s3 - s2) * h * p1.a_in
    }

    /// The points kept.
    #[inline]
    fn kept(&self) -> &[Point] {
        &self.points[self.head..]
    }

    /// The velocity at `t`, within the points kept (the last at least).
    fn velocity_at(&self, t: f64) -> f64 {
        let kept = self.kept();
        // How many kept points are at or before t: counted from the end where few are kept
        // (an adaptive run keeps two or three: its steps are about as long as the window),
        // by bisection where many are (a fine fixed step).
        let i = if kept.len() <= 8 {
            let mut i = kept.len();
            while i > 0 && kept[i - 1].t > t {
                i -= 1;
            }
            i
        } else {
            kept.partition_point(|p| p.t <= t)
        };
        match i {
            0 => kept[0].v,
            i if i >= kept.len() => kept[kept.len() - 1].v,
            i => self.interpolate(&kept[i - 1], &kept[i], t),
        }
    }

    /// The body reached `t` with velocity `v` and acceleration `a_in` (the derivative of
    /// the step that ends here).
    pub(super) fn arrive(&mut self, t: f64, v: f64, a_in: f64) {
        self.add(t, v, a_in, a_in);
    }

    /// A step starts at `t` with velocity `v` and acceleration `a` (also the derivative
    /// arriving at `t`, unless [`arrive`](Self::arrive) gave that already).
    pub(super) fn step(&mut self, t: f64, v: f64, a: f64) {
        if let Some(last) = self.points.last_mut() {
            if last.t == t {
                last.a_out = a;
                return;
            }
        }
        self.add(t, v, a, a);
    }

    fn add(&mut self, t: f64, v: f64, a_in: f64, a_out: f64) {
        if !(t.is_finite() && v.is_finite()) {
            return;
        }
        let p = Point { t, v, a_in, a_out };
        let Some(last) = self.points.last_mut() else {
            self.first = Some((t, v));
            self.points.push(p);
            return;
        };
        if t <= last.t {
            // A repeat of the last instant: keep its first velocity, take the new slopes.
            last.a_in = a_in;
            last.a_out = a_out;
            return;
        }
        let last = *last;
        let w = self.width;
        // Windows that start at a kept point and end within this step.
        let n = self.points.len();
        let mut open = self.head + self.open;
        while open < n {
            let start = self.points[open];
            if start.t + w > t {
                break;
            }
            let end = self.interpolate(&last, &p, start.t + w);
            self.best = self.best.max((end - start.v) / w);
            open += 1;
        }
        self.open = open - self.head;
        self.points.push(p);
        // The window that ends here: within this step when it is longer than the window
        // (as an adaptive run's mostly are), else wherever it starts.
        let from = t - w;
        if from >= last.t {
            let v0 = self.interpolate(&last, &p, from);
            self.best = self.best.max((v - v0) / w);
        } else if from >= self.points[self.head].t {
            let v0 = self.velocity_at(from);
            self.best = self.best.max((v - v0) / w);
        }
        // Keep one point at or before t − w (to interpolate the next windows' starts);
        // every earlier one's window has closed.
        while self.points.len() - self.head > 2
            && self.points[self.head + 1].t <= from
            && self.open > 0
        {
            self.head += 1;
            self.open -= 1;
        }
        if self.head >= 64 && 2 * self.head >= self.points.len() {
            self.points.drain(..self.head);
            self.head = 0;
        }
    }

    /// The largest mean over any full window, or, for a path shorter than the window, the
    /// mean over the whole path (`None` for a path of one instant).
    pub(super) fn max(&self) -> Option<f64> {
        if self.best > f64::NEG_INFINITY {
            return Some(self.best);
        }
        let (t0, v0) = self.first?;
        let last = self.points.last()?;
        (last.t > t0).then(|| (last.v - v0) / (last.t - t0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest 1 ms mean of a known velocity, sampled at `times`.
    fn run(hermite: bool, times: &[f64], v: impl Fn(f64) -> (f64, f64)) -> f64 {
        let mut w = WindowMax::new(1e-3, hermite);
        for &t in times {
            let (vel, acc) = v(t);
            w.step(t, vel, acc);
        }
        w.max().unwrap()
    }

    #[test]
    fn a_constant_acceleration_reads_as_itself_at_any_sampling() {
        let times: Vec<f64> = (0..100).map(|i| (i as f64 * 0.37e-3).powf(1.1)).collect();
        for hermite in [false, true] {
            let m = run(hermite, &times, |t| (3.0 + 50.0 * t, 50.0));
            assert!((m - 50.0).abs() < 1e-9, "{m}");
        }
    }

    #[test]
    fn a_short_pulse_is_averaged_over_the_window() {
        // A 0.2 ms rectangular pulse of 10 000 m/s² (V ramps by 2 m/s), sampled every
        // 10 µs, linearly: the 1 ms mean is 2 m/s / 1 ms = 2000 m/s², not 10 000.
        let v = |t: f64| {
            let ramp = ((t - 0.005) / 0.2e-3).clamp(0.0, 1.0);
            let a = if (0.005..0.0052).contains(&t) {
                1e4
            } else {
                0.0
            };
            (2.0 * ramp, a)
        };
        let times: Vec<f64> = (0..1000).map(|i| i as f64 * 1e-5).collect();
        let m = run(false, &times, v);
        assert!((m - 2000.0).abs() < 1e-6, "{m}");
    }

    #[test]
    fn hermite_interpolation_finds_a_peak_between_coarse_steps() {
        // V = sin(2π f t) with f = 100 Hz: the largest mean over w = 1 ms is
        // 2 sin(π f w) / w; sampled every 0.7 ms, Hermite cubics through the exact slopes
        // find it within 1e-3 relative.
        let f = 100.0;
        let om = 2.0 * std::f64::consts::PI * f;
        let exact = 2.0 * (std::f64::consts::PI * f * 1e-3).sin() / 1e-3;
        let times: Vec<f64> = (0..100).map(|i| i as f64 * 0.7e-3).collect();
        let m = run(true, &times, |t| ((om * t).sin(), om * (om * t).cos()));
        assert!((m / exact - 1.0).abs() < 1e-3, "{m} vs {exact}");
    }

    #[test]
    fn a_path_shorter_than_the_window_gives_its_whole_mean() {
        let mut w = WindowMax::new(1e-3, true);
        w.step(0.0, 1.0, 0.0);
        w.step(0.5e-3, 2.0, 0.0);
        assert_eq!(w.max(), Some(2000.0));
        let mut one = WindowMax::new(1e-3, true);
        one.step(0.0, 1.0, 5.0);
        assert_eq!(one.max(), None);
    }

    #[test]
    fn a_jump_in_the_slope_at_an_event_is_kept_on_each_side() {
        // 0 m/s² up to t = 1 ms, then 1000 m/s², steps of 0.4 ms; the slope arriving at
        // the event (0) and the one leaving it (1000) are both given, so the Hermite
        // pieces are exact: the largest mean is 1000 (the last full millisecond).
        let mut w = WindowMax::new(1e-3, true);
        for i in 0..3 {
            w.step(i as f64 * 0.4e-3, 0.0, 0.0);
        }
        w.arrive(1e-3, 0.0, 0.0);
        w.step(1e-3, 0.0, 1000.0);
        for i in 1..10 {
            let t = 1e-3 + i as f64 * 0.4e-3;
            w.step(t, 1000.0 * (t - 1e-3), 1000.0);
        }
        assert!((w.max().unwrap() - 1000.0).abs() < 1e-9);
    }
}
