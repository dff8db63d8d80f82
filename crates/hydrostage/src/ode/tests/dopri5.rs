//! The Dormand–Prince 5(4) integrator on problems with closed-form solutions.

use crate::ode::dopri5::Dopri5;
use crate::ode::{Dynamics, Integrator, Observer, SolverStats, Span, StateVec, Stop, DIM};

const G: f64 = 9.81;

/// `y0' = -y0` (exponential decay), or the harmonic oscillator `y0' = y1, y1' = -ω² y0`,
/// or vertical flight `S' = V, V' = -g - c V|V|` with event functions -V (apogee) and -S
/// (landing).
enum Problem {
    Decay,
    Oscillator {
        omega: f64,
    },
    Ballistic {
        drag: f64,
    },
    /// As `Ballistic`, watching the landing only (for the leg after the apogee).
    Falling {
        drag: f64,
    },
}

impl Dynamics for Problem {
    type Output = ();
    fn eval(&self, _t: f64, y: &StateVec) -> (StateVec, ()) {
        let dy = match self {
            Self::Decay => [-y[0], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            Self::Oscillator { omega } => [
                y[1],
                -omega * omega * y[0],
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            Self::Ballistic { drag } | Self::Falling { drag } => [
                y[1],
                -G - drag * y[1] * y[1].abs(),
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        };
        (dy, ())
    }
    fn event_count(&self) -> usize {
        match self {
            Self::Ballistic { .. } => 2,
            Self::Falling { .. } => 1,
            _ => 0,
        }
    }
    fn event(&self, i: usize, _t: f64, y: &StateVec) -> f64 {
        match (self, i) {
            (Self::Ballistic { .. }, 0) => -y[1],
            _ => -y[0],
        }
    }
}

/// Collects the output grid points.
#[derive(Default)]
struct Grid {
    interval: Option<f64>,
    points: Vec<(f64, StateVec)>,
    steps: usize,
}

impl Observer<()> for Grid {
    fn step(&mut self, _t: f64, _y: &StateVec, _dy: &StateVec, _out: Option<&()>) {
        self.steps += 1;
    }
    fn output_interval(&self) -> Option<f64> {
        self.interval
    }
    fn grid(&mut self, t: f64, y: &StateVec, _dy: &StateVec, _out: &()) {
        self.points.push((t, *y));
    }
}

fn integrate(p: &Problem, y0: StateVec, t0: f64, t_end: f64, tol: f64) -> (Stop, SolverStats) {
    let mut stats = SolverStats::default();
    let stop = Dopri5::new(tol, tol).integrate(
        p,
        Span {
            t0,
            y0,
            t_end,
            max_steps: 1_000_000,
            step_hint: None,
        },
        &mut stats,
        &mut Grid::default(),
    );
    (stop, stats)
}

fn end_state(stop: Stop) -> (f64, StateVec) {
    match stop {
        Stop::End { t, y } => (t, y),
        other => panic!("expected the end of the span, got {other:?}"),
    }
}

/// Slope of log(error) against log(steps) by least squares.
fn order(points: &[(u64, f64)]) -> f64 {
    let n = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| (p.0 as f64).ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let cov: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -cov / var
}

/// The global error of a 5th-order method falls as N^-5 with the number of steps N:
/// tolerance-proportional control makes N grow as tol^(-1/5). We accept a fitted order
/// from 4 to 6.5 (rounding and the step controller's discreteness spread it).
fn assert_fifth_order(problem: &Problem, y0: StateVec, t_end: f64, exact: impl Fn(f64) -> f64) {
    let mut points = Vec::new();
    for tol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9] {
        let (stop, stats) = integrate(problem, y0, 0.0, t_end, tol);
        let (t, y) = end_state(stop);
        assert_eq!(t, t_end);
        let err = (y[0] - exact(t)).abs();
        assert!(err < 1e3 * tol, "tol {tol}: error {err}");
        points.push((stats.steps, err));
    }
    let p = order(&points);
    assert!((4.0..=6.5).contains(&p), "fitted order {p}: {points:?}");
}

#[test]
fn exponential_decay_converges_at_fifth_order() {
    assert_fifth_order(
        &Problem::Decay,
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        5.0,
        |t| (-t).exp(),
    );
}

#[test]
fn harmonic_oscillator_converges_at_fifth_order() {
    let omega = 2.0 * std::f64::consts::PI;
    assert_fifth_order(
        &Problem::Oscillator { omega },
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        3.0,
        |t| (omega * t).cos(),
    );
}

#[test]
fn free_fall_events_match_the_closed_form() {
    // S0 = 100 m, V0 = 20 m/s, no drag: apogee at V0/g, landing at (V0 + √(V0² + 2 g S0))/g.
    // The solution is a quadratic, which a 5th-order method and its 4th-order dense output
    // reproduce exactly: 1e-9 s is rounding plus the root finder's few ulps.
    let p = Problem::Ballistic { drag: 0.0 };
    let (stop, _) = integrate(
        &p,
        [100.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        0.0,
        60.0,
        1e-6,
    );
    let Stop::Event { t, y, fired, .. } = stop else {
        panic!("{stop:?}")
    };
    assert!(fired.contains(0) && !fired.contains(1));
    assert!((t - 20.0 / G).abs() < 1e-9, "apogee at {t}");
    assert!(
        (y[0] - (100.0 + 400.0 / (2.0 * G))).abs() < 1e-9,
        "apogee {}",
        y[0]
    );
    assert!(y[1] <= 0.0, "the state is on the fired side: V = {}", y[1]);
    let (stop, _) = integrate(&Problem::Falling { drag: 0.0 }, y, t, 60.0, 1e-6);
    let Stop::Event { t, y, fired, .. } = stop else {
        panic!("{stop:?}")
    };
    assert!(fired.contains(0));
    let landing = (20.0 + (400.0_f64 + 2.0 * G * 100.0).sqrt()) / G;
    assert!(
        (t - landing).abs() < 1e-9,
        "landing at {t}, expected {landing}"
    );
    assert!(y[0] <= 0.0 && y[0] > -1e-9, "S = {}", y[0]);
}

#[test]
fn ballistic_flight_with_quadratic_drag_matches_the_closed_form() {
    // V' = -g - c V|V| upward from V0: with v_t = √(g/c), apogee at
    // t_a = (v_t/g) atan(V0/v_t), height gained (v_t²/(2g)) ln(1 + V0²/v_t²). Downward from
    // rest at height H: S(t) = H − (v_t²/g) ln cosh(g t / v_t), so the landing comes at
    // t_a + (v_t/g) acosh(exp(g H / v_t²)). Tolerance 1e-12 for the integrator; the closed
    // forms are met to 1e-9 (s and m).
    let c = 0.004;
    let v_t = (G / c).sqrt();
    let v0 = 45.0;
    let p = Problem::Ballistic { drag: c };
    let (stop, _) = integrate(
        &p,
        [0.5, v0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        0.0,
        60.0,
        1e-12,
    );
    let Stop::Event { t, y, fired, .. } = stop else {
        panic!("{stop:?}")
    };
    assert!(fired.contains(0));
    let t_a = v_t / G * (v0 / v_t).atan();
    let gained = v_t * v_t / (2.0 * G) * (1.0 + v0 * v0 / (v_t * v_t)).ln();
    assert!((t - t_a).abs() < 1e-9, "apogee at {t}, expected {t_a}");
    assert!(
        (y[0] - 0.5 - gained).abs() < 1e-9,
        "apogee {} vs {}",
        y[0],
        0.5 + gained
    );
    let h = y[0];
    let (stop, _) = integrate(&Problem::Falling { drag: c }, y, t, 60.0, 1e-12);
    let Stop::Event { t, fired, .. } = stop else {
        panic!("{stop:?}")
    };
    assert!(fired.contains(0));
    let landing = t_a + v_t / G * (G * h / (v_t * v_t)).exp().acosh();
    assert!(
        (t - landing).abs() < 1e-9,
        "landing at {t}, expected {landing}"
    );
}

#[test]
fn output_grid_points_lie_on_the_dense_solution() {
    // Decay sampled every 0.05 s from t0 = 0.05: points at 0.1, 0.15, ..., 2.0 (the grid
    // is multiples of the interval from t = 0, strictly after t0), each within 10 times the
    // tolerance of e^-t (the dense output is 4th order, the steps 5th).
    let mut grid = Grid {
        interval: Some(0.05),
        ..Grid::default()
    };
    let mut stats = SolverStats::default();
    let y0 = [(-0.05_f64).exp(), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let stop = Dopri5::new(1e-8, 1e-8).integrate(
        &Problem::Decay,
        Span {
            t0: 0.05,
            y0,
            t_end: 2.0,
            max_steps: 10_000,
            step_hint: None,
        },
        &mut stats,
        &mut grid,
    );
    assert!(matches!(stop, Stop::End { .. }));
    assert_eq!(grid.points.len(), 39, "{:?}", grid.points);
    for (k, (t, y)) in grid.points.iter().enumerate() {
        assert!((t - 0.05 * (k + 2) as f64).abs() < 1e-12, "{t}");
        assert!((y[0] - (-t).exp()).abs() < 1e-7, "at {t}: {}", y[0]);
    }
    // Fewer steps than points: the points come from the dense output.
    assert!(grid.steps < 39, "{} steps", grid.steps);
}

/// A clock `y0' = 1` watched by two events: `y0 − 0.5`, and a hump `(y0 − 0.3)(0.6 − y0)`
/// that fires at 0.3 and is back below zero from 0.6 on.
struct Hump;

impl Dynamics for Hump {
    type Output = ();
    fn eval(&self, _t: f64, _y: &StateVec) -> (StateVec, ()) {
        ([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], ())
    }
    fn event_count(&self) -> usize {
        2
    }
    fn event(&self, i: usize, _t: f64, y: &StateVec) -> f64 {
        match i {
            0 => y[0] - 0.5,
            _ => (y[0] - 0.3) * (0.6 - y[0]),
        }
    }
}

#[test]
fn an_event_that_crosses_and_crosses_back_within_the_step_is_found() {
    // One step from 0 to 1 (the clock has no error, so the hinted step is taken). At both
    // ends the hump is below zero, so only the clock's event is seen crossing, at 0.5; the
    // hump, above zero there, must then be found at 0.3, the earlier event.
    let mut stats = SolverStats::default();
    let stop = Dopri5::new(1e-6, 1e-6).integrate(
        &Hump,
        Span {
            t0: 0.0,
            y0: [0.0; DIM],
            t_end: 10.0,
            max_steps: 1000,
            step_hint: Some(1.0),
        },
        &mut stats,
        &mut Grid::default(),
    );
    match stop {
        Stop::Event { t, fired, .. } => {
            assert!((t - 0.3).abs() < 1e-14, "stopped at {t}");
            assert!(fired.contains(1) && !fired.contains(0), "{fired:?}");
        }
        other => panic!("expected the hump's event, got {other:?}"),
    }
    assert_eq!(stats.steps, 1);
}
