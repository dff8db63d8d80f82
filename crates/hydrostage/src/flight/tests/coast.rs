//! The closed-form coast (`flight::coast` over `physics::ballistic`) against Dormand–Prince
//! at a tolerance of 1e-12 on the same ODE.

use crate::flight::coast::{self as ballistic, Watches};
use crate::models::state::{vertical, HEIGHT, VELOCITY};
use crate::ode::dopri5::Dopri5;
use crate::ode::{Dynamics, Integrator, Observer, SolverStats, Span, StateVec, Stop};
use crate::physics::ballistic::Ballistic;

const G: f64 = 9.81;

/// `S' = V`, `V' = −g − k V|V|`, watching the apogee (`−V`, event 0) and the landing (`−S`,
/// event 1), or the landing alone (event 0).
struct Coast {
    k: f64,
    apogee: bool,
}

impl Coast {
    fn watches(&self) -> Watches {
        if self.apogee {
            Watches {
                apogee: Some(0),
                landing: Some(1),
            }
        } else {
            Watches {
                apogee: None,
                landing: Some(0),
            }
        }
    }
}

impl Dynamics for Coast {
    type Output = ();
    fn eval(&self, _t: f64, y: &StateVec) -> (StateVec, ()) {
        (
            vertical([
                y[VELOCITY],
                -G - self.k * y[VELOCITY] * y[VELOCITY].abs(),
                0.0,
                0.0,
                0.0,
            ]),
            (),
        )
    }
    fn event_count(&self) -> usize {
        1 + usize::from(self.apogee)
    }
    fn event(&self, i: usize, _t: f64, y: &StateVec) -> f64 {
        if self.apogee && i == 0 {
            -y[VELOCITY]
        } else {
            -y[HEIGHT]
        }
    }
}

/// What the observer saw: step starts and grid points, `(t, S, V)`.
#[derive(Default)]
struct Seen {
    interval: Option<f64>,
    steps: Vec<(f64, f64, f64)>,
    grid: Vec<(f64, f64, f64)>,
}

impl Observer<()> for Seen {
    fn step(&mut self, t: f64, y: &StateVec, _dy: &StateVec, _out: Option<&()>) {
        self.steps.push((t, y[HEIGHT], y[VELOCITY]));
    }
    fn output_interval(&self) -> Option<f64> {
        self.interval
    }
    fn grid(&mut self, t: f64, y: &StateVec, _dy: &StateVec, _out: &()) {
        self.grid.push((t, y[HEIGHT], y[VELOCITY]));
    }
}

fn span(t0: f64, s0: f64, v0: f64, t_end: f64) -> Span {
    Span {
        t0,
        y0: vertical([s0, v0, 0.0, 0.0, 0.0]),
        t_end,
        max_steps: 1_000_000,
        step_hint: None,
    }
}

/// Both ways from `(t0, S0, V0)` to the first event or `t_end`, with observers.
fn both(sys: &Coast, span: Span, seen: (&mut Seen, &mut Seen)) -> (Stop, Stop, SolverStats) {
    let mut stats = SolverStats::default();
    let numeric = Dopri5::new(1e-12, 1e-12).integrate(sys, span, &mut stats, seen.0);
    let mut closed_stats = SolverStats::default();
    let closed = ballistic::integrate(
        sys,
        &Ballistic {
            gravity: G,
            k: sys.k,
        },
        sys.watches(),
        span,
        None,
        &mut closed_stats,
        seen.1,
    );
    assert_eq!(closed_stats.steps, 0, "a closed form takes no steps");
    (numeric, closed, closed_stats)
}

/// The two stops agree: the same kind, the same events, time and state to `tol`.
#[track_caller]
fn agree(what: &str, numeric: Stop, closed: Stop, tol: f64) -> (f64, StateVec) {
    match (numeric, closed) {
        (
            Stop::Event {
                t: tn,
                y: yn,
                fired: fn_,
                ..
            },
            Stop::Event {
                t: tc,
                y: yc,
                fired: fc,
                ..
            },
        ) => {
            assert_eq!(fn_, fc, "{what}: events fired");
            assert!((tn - tc).abs() < tol, "{what}: event at {tc}, dopri5 {tn}");
            for i in 0..2 {
                assert!(
                    (yn[i] - yc[i]).abs() < tol,
                    "{what}: y[{i}] = {}, dopri5 {}",
                    yc[i],
                    yn[i]
                );
            }
            (tc, yc)
        }
        (Stop::End { t: tn, y: yn }, Stop::End { t: tc, y: yc }) => {
            assert_eq!(tn, tc, "{what}: end time");
            for i in 0..2 {
                assert!(
                    (yn[i] - yc[i]).abs() < tol,
                    "{what}: y[{i}] = {}, dopri5 {}",
                    yc[i],
                    yn[i]
                );
            }
            (tc, yc)
        }
        (n, c) => panic!("{what}: closed form stopped with {c:?}, dopri5 with {n:?}"),
    }
}

#[test]
fn closed_form_coasts_match_dopri5_at_1e_12() {
    // Up to the apogee and down to the landing, from below and above the terminal velocity
    // (v_t = 49.5 m/s at k = 0.004 /m), and without drag. Tolerance 1e-9 s, m and m/s:
    // dopri5 at 1e-12 and the root finder's few ulps, over flights of up to ~10 s and
    // ~300 m (measured: at most 2.6e-12 s, 2.8e-11 m, 5.9e-12 m/s).
    for (k, s0, v0) in [
        (0.004, 0.5, 45.0),  // up, below v_t
        (0.004, 2.0, 120.0), // up, above v_t
        (0.004, 300.0, 0.0), // down from rest
        (0.004, 80.0, -20.0),
        (0.004, 300.0, -110.0), // down, above v_t: slows towards it
        (0.004, 300.0, -(G / 0.004_f64).sqrt()), // down at v_t
        (0.0, 100.0, 20.0),     // the parabola
        (0.0, 50.0, -10.0),
        (1e-13, 100.0, 20.0), // below the drag-free threshold
    ] {
        let what = format!("k {k}, S0 {s0}, V0 {v0}");
        let sys = Coast {
            k,
            apogee: v0 > 0.0,
        };
        let (numeric, closed, _) = both(
            &sys,
            span(1.0, s0, v0, 60.0),
            (&mut Seen::default(), &mut Seen::default()),
        );
        let (t, y) = agree(&what, numeric, closed, 1e-9);
        if v0 > 0.0 {
            assert_eq!(y[VELOCITY], 0.0, "{what}: V = 0 at the apogee");
            let down = Coast { k, apogee: false };
            let (numeric, closed, _) = both(
                &down,
                span(t, y[HEIGHT], y[VELOCITY], 60.0),
                (&mut Seen::default(), &mut Seen::default()),
            );
            agree(&format!("{what}, down"), numeric, closed, 1e-9);
        } else {
            assert_eq!(y[HEIGHT], 0.0, "{what}: S = 0 at the landing");
        }
    }
}

#[test]
fn closed_form_stops_at_t_end_and_samples_like_the_integrator() {
    // Stopped at t_end before the apogee, then before the landing: the state there. The
    // output grid (every 0.05 s from t = 0) at the same instants as dopri5's, the states
    // within 1e-9 (dopri5's come from its dense output, 4th order: measured 1.7e-11).
    let sys = Coast {
        k: 0.006,
        apogee: true,
    };
    for t_end in [2.0, 6.0] {
        let (mut a, mut b) = (
            Seen {
                interval: Some(0.05),
                ..Seen::default()
            },
            Seen {
                interval: Some(0.05),
                ..Seen::default()
            },
        );
        let (numeric, closed, stats) = both(&sys, span(0.87, 31.7, 36.0, t_end), (&mut a, &mut b));
        if t_end < 3.0 {
            agree("t_end before the apogee", numeric, closed, 1e-9);
            assert_eq!(a.grid.len(), b.grid.len());
            for (x, y) in a.grid.iter().zip(&b.grid) {
                assert_eq!(x.0, y.0);
                assert!(
                    (x.1 - y.1).abs() < 1e-9 && (x.2 - y.2).abs() < 1e-9,
                    "{x:?} {y:?}"
                );
            }
            // One evaluation at the start (the observer's first step), one per grid point.
            assert_eq!(stats.evaluations, 1 + b.grid.len() as u64);
            assert_eq!(b.steps.len(), 1);
        } else {
            // Past the apogee: the closed form stops there, as dopri5 does.
            agree("t_end after the apogee", numeric, closed, 1e-9);
        }
    }
    let down = Coast {
        k: 0.006,
        apogee: false,
    };
    let (numeric, closed, _) = both(
        &down,
        span(3.8, 78.2, 0.0, 5.0),
        (&mut Seen::default(), &mut Seen::default()),
    );
    agree("t_end before the landing", numeric, closed, 1e-9);
}

#[test]
fn edge_starts_fire_as_the_integrators_fire() {
    let stats = &mut SolverStats::default();
    let coast = Ballistic {
        gravity: G,
        k: 0.01,
    };
    let run = |sys: &Coast, s0: f64, v0: f64, stats: &mut SolverStats| {
        ballistic::integrate(
            sys,
            &coast,
            sys.watches(),
            span(0.0, s0, v0, 60.0),
            None,
            stats,
            &mut Seen::default(),
        )
    };
    // At rest on the ground, off the pad, watching the apogee: both functions start at
    // exactly 0 and fire as soon as V < 0 and S < 0, that is at once.
    let both_armed = Coast {
        k: 0.01,
        apogee: true,
    };
    match run(&both_armed, 0.0, 0.0, stats) {
        Stop::Event { t, y, fired, .. } => {
            assert_eq!(t, 0.0);
            assert!(fired.contains(0) && fired.contains(1));
            assert_eq!((y[HEIGHT], y[VELOCITY]), (0.0, 0.0));
        }
        other => panic!("{other:?}"),
    }
    // Below the ground the landing's −S starts positive: it never fires (as an
    // integrator's sign test), and the coast runs to t_end.
    let landing = Coast {
        k: 0.01,
        apogee: false,
    };
    assert!(matches!(
        run(&landing, -1.0, -5.0, stats),
        Stop::End { t, .. } if t == 60.0
    ));
    // A bad coefficient is not flown: NonFinite, as an integrator would report.
    let bad = ballistic::integrate(
        &landing,
        &Ballistic {
            gravity: G,
            k: f64::NAN,
        },
        landing.watches(),
        span(0.0, 10.0, 0.0, 60.0),
        None,
        stats,
        &mut Seen::default(),
    );
    assert!(matches!(bad, Stop::NonFinite { .. }), "{bad:?}");
}
