//! The Euler integrator on analytic cases, through the public `Dynamics` interface.

use crate::ode::euler::Euler;
use crate::ode::{Dynamics, Integrator, Observer, SolverStats, Span, StateVec, Stop, DIM};

/// Keeps the state at every accepted step.
pub struct Collect(pub Vec<StateVec>);

impl<O> Observer<O> for Collect {
    fn step(&mut self, _t: f64, y: &StateVec, _dy: &StateVec, _out: Option<&O>) {
        self.0.push(*y);
    }
}

const G: f64 = 9.81;

/// Free fall (S' = V, V' = -g) with one event function: `-S` (landing) or `-V` (apogee).
struct FreeFall {
    event: fn(&StateVec) -> f64,
    gravity: f64,
}

impl Dynamics for FreeFall {
    type Output = ();
    fn eval(&self, _t: f64, y: &StateVec) -> (StateVec, ()) {
        ([y[1], -self.gravity, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], ())
    }
    fn event_count(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &StateVec) -> f64 {
        (self.event)(y)
    }
}

fn run(sys: &FreeFall, y0: StateVec, dt: f64, t_end: f64) -> (Stop, SolverStats, Vec<StateVec>) {
    let mut stats = SolverStats::default();
    let mut seen = Collect(Vec::new());
    let stop = Euler::new(dt).integrate(
        sys,
        Span {
            t0: 0.0,
            y0,
            t_end,
            max_steps: 1_000_000,
            step_hint: None,
        },
        &mut stats,
        &mut seen,
    );
    (stop, stats, seen.0)
}

#[test]
fn euler_free_fall_is_exact_to_its_own_recurrence() {
    // Eqs. (18)-(19) with V̇ = -g from S0 = 100 m, V0 = 20 m/s: V_n = V0 - n g dt,
    // S_n = S0 + n V0 dt - g dt² n (n - 1) / 2 exactly (rounding only: 1e-12 relative).
    let dt = 0.01;
    let sys = FreeFall {
        event: |y| -y[0],
        gravity: G,
    };
    let (stop, stats, seen) = run(
        &sys,
        [100.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        dt,
        60.0,
    );
    let Stop::Event { t, y, fired, .. } = stop else {
        panic!("expected the landing event, got {stop:?}");
    };
    assert!(fired.contains(0));
    for (n, s) in seen.iter().enumerate() {
        let n = n as f64;
        let (sn, vn) = (
            100.0 + n * 20.0 * dt - G * dt * dt * n * (n - 1.0) / 2.0,
            20.0 - n * G * dt,
        );
        assert!(
            (s[0] - sn).abs() <= 1e-12 * sn.abs().max(1.0),
            "S_{n}: {} vs {sn}",
            s[0]
        );
        assert!(
            (s[1] - vn).abs() <= 1e-12 * vn.abs().max(1.0),
            "V_{n}: {} vs {vn}",
            s[1]
        );
    }
    // It stops at the end of the first step with S <= 0, not before.
    assert!(y[0] <= 0.0);
    assert!(seen.last().unwrap()[0] > 0.0);
    assert_eq!(stats.steps as usize, seen.len());
    assert!((t - stats.steps as f64 * dt).abs() < 1e-9);
}

#[test]
fn an_event_function_starting_at_zero_fires_once_it_turns_positive() {
    // A body released at S = 0, V = 0 (a stage whose thrust ended the instant it left the
    // pad): Landing's -S is exactly 0 at the start, stays 0 after the first step (V0 = 0)
    // and turns positive after the second. It must fire there, not fall forever.
    let dt = 0.0005;
    let landing = FreeFall {
        event: |y| -y[0],
        gravity: G,
    };
    let (stop, stats, _) = run(&landing, [0.0; DIM], dt, 60.0);
    match stop {
        Stop::Event { y, fired, .. } => {
            assert!(fired.contains(0));
            assert!((y[0] + G * dt * dt).abs() < 1e-15, "S_2 = -g dt²: {}", y[0]);
        }
        other => panic!("expected the landing event after two steps, got {other:?}"),
    }
    assert_eq!(stats.steps, 2);
    // Apogee's -V starts at 0 and is positive after one step.
    let apogee = FreeFall {
        event: |y| -y[1],
        gravity: G,
    };
    let (stop, stats, _) = run(&apogee, [0.0; DIM], dt, 60.0);
    assert!(matches!(stop, Stop::Event { .. }), "{stop:?}");
    assert_eq!(stats.steps, 1);
    // A function that stays at 0 never fires: at rest, the run reaches t_end.
    let rest = FreeFall {
        event: |y| -y[0],
        gravity: 0.0,
    };
    let (stop, stats, _) = run(&rest, [0.0; DIM], 0.1, 1.0);
    assert!(matches!(stop, Stop::End { .. }), "{stop:?}");
    assert_eq!(stats.steps, 10);
    // And one that rises from 0 and comes back through 0 fires on the way back.
    let (stop, _, _) = run(
        &landing,
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        0.01,
        60.0,
    );
    let Stop::Event { t, .. } = stop else {
        panic!("{stop:?}")
    };
    assert!(
        (t - 2.0 / G).abs() < 0.02,
        "landing at {t} s, expected about 2 V0 / g"
    );
}
