//! Optimisation: the best value of a flight figure over bounded parameters, with argmin.
//!
//! - One variable: Brent's method (argmin's `BrentOpt`), golden sections with parabolic
//!   steps, inside the bounds; it stops when the bracket is about `4 x_tolerance` of the
//!   range wide.
//! - Several: Nelder–Mead (argmin's `NelderMead`). **Bounds**: every variable is mapped to
//!   `u` in [0, 1] (`x = lower + u (upper − lower)`); the simplex moves freely in `u`, the
//!   objective is evaluated at `u` clamped into the box, and a point outside pays a penalty
//!   `(1 + |f|) |u − clamp(u)|²` on top, so the simplex is pushed back in without a wall
//!   the method cannot see. The start is the box's centre, the first simplex steps a
//!   quarter of each range. It stops when the standard deviation of the simplex's costs
//!   falls below `f_tolerance` (in the figure's unit) or after `max_iterations`.
//!
//! Evaluations run one after the other (both methods are sequential), so an optimisation is
//! deterministic. Every evaluation is recorded, in order, for a plot of the objective along
//! the way. An evaluation whose flight fails stops the optimisation with
//! [`StudyError::Evaluation`]: choose bounds inside which every design is valid. The
//! objective is pluggable ([`optimize_fn`]) so that the same code is tested on functions with
//! known optima.

use std::cell::RefCell;

use argmin::core::{CostFunction, Error as ArgminError, Executor, State, TerminationReason};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use argmin_math::{ArgminAdd, ArgminMul, ArgminSub};

use super::figure::{Figure, Goal};
use super::scenario::Scenario;
use super::variable::Variable;
use super::{PointError, Progress, StudyError};
use crate::error::ValidationError;
use crate::flight::FlightSummary;

/// A variable with its bounds, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounded {
    /// What the value sets.
    pub variable: Variable,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound, > `lower`.
    pub upper: f64,
}

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizeSettings {
    /// Most iterations of the method (Brent: one evaluation each; Nelder–Mead: one to
    /// n + 2).
    pub max_iterations: u64,
    /// Brent: the bracket's width at which to stop, as a fraction of the range.
    pub x_tolerance: f64,
    /// Nelder–Mead: the standard deviation of the simplex's objective values at which to
    /// stop, in the objective's unit.
    pub f_tolerance: f64,
}

impl Default for OptimizeSettings {
    /// 200 iterations, `x_tolerance` 1e-5 of the range, `f_tolerance` 1e-9.
    fn default() -> Self {
        Self {
            max_iterations: 200,
            x_tolerance: 1e-5,
            f_tolerance: 1e-9,
        }
    }
}

/// One trial of the objective: a point the optimiser tried and the objective there.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The variables' values, SI (inside the bounds).
    pub values: Vec<f64>,
    /// The objective there (the figure, not the cost minimised).
    pub objective: f64,
}

/// The best point found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The variables' values there, SI, in the order given.
    pub values: Vec<f64>,
    /// The objective there.
    pub objective: f64,
    /// How many times the objective was evaluated.
    pub evaluations: usize,
    /// Iterations of the method.
    pub iterations: u64,
    /// `"brent"` or `"nelder-mead"`.
    pub method: &'static str,
    /// Whether the method met its tolerance (not just its iteration limit).
    pub converged: bool,
    /// Every evaluation, in order.
    pub path: Vec<Trial>,
}

/// The best design found for a flight figure.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimumFlight {
    /// The optimum of the figure.
    pub optimum: Optimum,
    /// Every path the variables set, in order (a fixed-total pair gives two).
    pub columns: Vec<String>,
    /// Their values at the optimum, SI.
    pub column_values: Vec<f64>,
    /// The flight at the optimum (flown once more; not counted in `evaluations`).
    pub summary: FlightSummary,
}

/// Finds the best `figure` for `goal` over `variables` from `base`. See the module docs
/// for the methods and the bounds.
///
/// `progress(evaluations, bound)` is called after each evaluation on the calling thread;
/// `bound` is an upper bound on the evaluations the iteration limit allows.
///
/// # Errors
/// [`StudyError::Invalid`] for no variables, bounds not finite or not increasing, or
/// settings out of range; [`StudyError::Evaluation`] when a flight inside the bounds fails
/// or lacks the figure; [`StudyError::Optimizer`] when argmin fails.
pub fn optimize(
    base: &Scenario,
    variables: &[Bounded],
    figure: Figure,
    goal: Goal,
    settings: &OptimizeSettings,
    progress: &Progress<'_>,
) -> Result<OptimumFlight, StudyError> {
    let vars: Vec<Variable> = variables
        .iter()
        .map(|b| b.variable.validated())
        .collect::<Result<_, _>>()?;
    let bounds: Vec<(f64, f64)> = variables.iter().map(|b| (b.lower, b.upper)).collect();
    let objective = |xs: &[f64]| -> Result<f64, PointError> {
        let scenario = Variable::apply_all(&vars, base, xs).map_err(PointError::Invalid)?;
        let summary = scenario.simulate_summary().map_err(PointError::Flight)?;
        figure.of(&summary).ok_or(PointError::NoFigure(figure))
    };
    let optimum = optimize_fn(&bounds, objective, goal, settings, progress)?;
    let scenario = Variable::apply_all(&vars, base, &optimum.values)?;
    let summary = scenario
        .simulate_summary()
        .map_err(|e| StudyError::Evaluation {
            values: optimum.values.clone(),
            error: PointError::Flight(e),
        })?;
    let column_values = vars
        .iter()
        .zip(&optimum.values)
        .flat_map(|(v, &x)| v.assignments(x).into_iter().map(|(_, y)| y))
        .collect();
    Ok(OptimumFlight {
        optimum,
        columns: vars.iter().flat_map(Variable::columns).collect(),
        column_values,
        summary,
    })
}

/// Finds the best value of `f` for `goal` inside `bounds` (one `(lower, upper)` per
/// variable): the same methods as [`optimize`], on any objective. `f` returns the
/// objective, or why it has none at that point (which stops the search).
///
/// # Errors
/// As [`optimize`].
pub fn optimize_fn<F>(
    bounds: &[(f64, f64)],
    f: F,
    goal: Goal,
    settings: &OptimizeSettings,
    progress: &Progress<'_>,
) -> Result<Optimum, StudyError>
where
    F: Fn(&[f64]) -> Result<f64, PointError>,
{
    check(bounds, settings)?;
    let n = bounds.len();
    let single = n == 1;
    let max_evals = if single {
        settings.max_iterations.saturating_add(1)
    } else {
        settings
            .max_iterations
            .saturating_mul(n as u64 + 2)
            .saturating_add(n as u64 + 1)
    };
    let problem = Objective {
        f: &f,
        bounds,
        goal,
        // Nelder–Mead's start unwraps its first n + 1 costs: never fail those.
        tolerant_calls: if single { 0 } else { n + 1 },
        progress,
        max_evals: usize::try_from(max_evals).unwrap_or(usize::MAX),
        record: RefCell::new(Record::default()),
    };
    let (iterations, reason) = if single {
        let solver = BrentOpt::new(0.0, 1.0).set_tolerance(0.0, settings.x_tolerance);
        let run = Executor::new(&problem, solver)
            .configure(|s| s.max_iters(settings.max_iterations))
            .run();
        finish(&problem, run.map(|r| outcome(r.state())))?
    } else {
        let mut simplex = vec![Point(vec![0.5; n])];
        for i in 0..n {
            let mut v = vec![0.5; n];
            v[i] += 0.25;
            simplex.push(Point(v));
        }
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(settings.f_tolerance)
            .map_err(|e| StudyError::Optimizer(e.to_string()))?;
        let run = Executor::new(Simplex(&problem), solver)
            .configure(|s| s.max_iters(settings.max_iterations))
            .run();
        finish(&problem, run.map(|r| outcome(r.state())))?
    };
    let record = problem.record.into_inner();
    let best = record.best.and_then(|i| record.path.get(i)).cloned();
    let Some(best) = best else {
        return Err(StudyError::Optimizer("no evaluation was made".into()));
    };
    Ok(Optimum {
        values: best.values,
        objective: best.objective,
        evaluations: record.path.len(),
        iterations,
        method: if single { "brent" } else { "nelder-mead" },
        converged: reason == Some(TerminationReason::SolverConverged),
        path: record.path,
    })
}

/// Iterations and why argmin stopped.
fn outcome<S: State>(state: &S) -> (u64, Option<TerminationReason>) {
    (state.get_iter(), state.get_termination_reason().cloned())
}

fn check(bounds: &[(f64, f64)], s: &OptimizeSettings) -> Result<(), ValidationError> {
    if bounds.is_empty() {
        return Err(ValidationError::new(
            "optimize.variables",
            0.0,
            "at least one variable",
        ));
    }
    for (i, &(lo, hi)) in bounds.iter().enumerate() {
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(ValidationError::new(
                format!("optimize.{}.upper", i + 1),
                hi,
                format!("finite bounds with upper > lower ({lo})"),
            ));
        }
    }
    if s.max_iterations == 0 {
        return Err(ValidationError::new(
            "optimize.max_iterations",
            0.0,
            "at least 1",
        ));
    }
    for (field, v) in [
        ("optimize.x_tolerance", s.x_tolerance),
        ("optimize.f_tolerance", s.f_tolerance),
    ] {
        if !(v.is_finite() && v > 0.0 && v < 1.0) {
            return Err(ValidationError::new(field, v, "a number > 0 and < 1"));
        }
    }
    Ok(())
}

/// Turns argmin's outcome into ours: a recorded evaluation failure wins over argmin's
/// error (it caused it).
fn finish<F>(
    problem: &Objective<'_, F>,
    run: Result<(u64, Option<TerminationReason>), ArgminError>,
) -> Result<(u64, Option<TerminationReason>), StudyError>
where
    F: Fn(&[f64]) -> Result<f64, PointError>,
{
    if let Some((values, error)) = problem.record.borrow().failure.clone() {
        return Err(StudyError::Evaluation { values, error });
    }
    run.map_err(|e| StudyError::Optimizer(e.to_string()))
}

#[derive(Debug, Default)]
struct Record {
    path: Vec<Trial>,
    /// Index in `path` of the lowest cost so far (first of equals).
    best: Option<usize>,
    best_cost: f64,
    calls: usize,
    failure: Option<(Vec<f64>, PointError)>,
}

/// The problem argmin sees: a cost in normalised coordinates.
struct Objective<'a, F> {
    f: &'a F,
    bounds: &'a [(f64, f64)],
    goal: Goal,
    tolerant_calls: usize,
    progress: &'a Progress<'a>,
    max_evals: usize,
    record: RefCell<Record>,
}

impl<F> Objective<'_, F>
where
    F: Fn(&[f64]) -> Result<f64, PointError>,
{
    fn evaluate(&self, u: &[f64]) -> Result<f64, ArgminError> {
        let mut rec = self.record.borrow_mut();
        rec.calls += 1;
        let tolerant = rec.calls <= self.tolerant_calls;
        if rec.failure.is_some() {
            return if tolerant {
                Ok(f64::INFINITY)
            } else {
                Err(ArgminError::msg("an evaluation failed"))
            };
        }
        let clamped: Vec<f64> = u.iter().map(|v| v.clamp(0.0, 1.0)).collect();
        let outside: f64 = u.iter().zip(&clamped).map(|(a, b)| (a - b) * (a - b)).sum();
        let x: Vec<f64> = clamped
            .iter()
            .zip(self.bounds)
            .map(|(&c, &(lo, hi))| (lo * (1.0 - c) + hi * c).clamp(lo, hi))
            .collect();
        drop(rec);
        let value = (self.f)(&x).and_then(|v| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(PointError::NotFinite(v))
            }
        });
        let mut rec = self.record.borrow_mut();
        match value {
            Ok(v) => {
                let cost = self.goal.cost(v) + (1.0 + v.abs()) * outside;
                rec.path.push(Trial {
                    values: x,
                    objective: v,
                });
                if rec.best.is_none() || cost < rec.best_cost {
                    rec.best = Some(rec.path.len() - 1);
                    rec.best_cost = cost;
                }
                (self.progress)(rec.path.len(), self.max_evals);
                Ok(cost)
            }
            Err(e) => {
                rec.failure = Some((x, e));
                if tolerant {
                    Ok(f64::INFINITY)
                } else {
                    Err(ArgminError::msg("an evaluation failed"))
                }
            }
        }
    }
}

impl<F> CostFunction for &Objective<'_, F>
where
    F: Fn(&[f64]) -> Result<f64, PointError>,
{
    type Param = f64;
    type Output = f64;

    fn cost(&self, u: &f64) -> Result<f64, ArgminError> {
        self.evaluate(std::slice::from_ref(u))
    }
}

/// A point of the simplex in normalised coordinates (argmin-math's vector arithmetic for
/// it, so that argmin need not bring in its `Vec` support and rand with it).
#[derive(Debug, Clone, PartialEq)]
struct Point(Vec<f64>);

impl ArgminAdd<Point, Point> for Point {
    fn add(&self, other: &Point) -> Point {
        Point(self.0.iter().zip(&other.0).map(|(a, b)| a + b).collect())
    }
}

impl ArgminSub<Point, Point> for Point {
    fn sub(&self, other: &Point) -> Point {
        Point(self.0.iter().zip(&other.0).map(|(a, b)| a - b).collect())
    }
}

impl ArgminMul<f64, Point> for Point {
    fn mul(&self, k: &f64) -> Point {
        Point(self.0.iter().map(|a| a * k).collect())
    }
}

/// The Nelder–Mead view of the same problem.
struct Simplex<'p, 'a, F>(&'p Objective<'a, F>);

impl<F> CostFunction for Simplex<'_, '_, F>
where
    F: Fn(&[f64]) -> Result<f64, PointError>,
{
    type Param = Point;
    type Output = f64;

    fn cost(&self, u: &Point) -> Result<f64, ArgminError> {
        self.0.evaluate(&u.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::no_progress;

    #[test]
    fn brent_finds_the_top_of_a_parabola() {
        // f(x) = 5 − (x − 0.3)² on [−1, 2]: maximum 5 at 0.3. Tolerance: the bracket,
        // 4 × x_tolerance × range = 1.2e-4, is the guarantee; Brent's parabolic steps
        // land exactly on a parabola's vertex, so it does far better.
        let s = OptimizeSettings::default();
        let o = optimize_fn(
            &[(-1.0, 2.0)],
            |x| Ok(5.0 - (x[0] - 0.3).powi(2)),
            Goal::Maximize,
            &s,
            &no_progress,
        )
        .unwrap();
        assert!(
            (o.values[0] - 0.3).abs() < 4.0 * s.x_tolerance * 3.0,
            "{o:?}"
        );
        assert!((o.objective - 5.0).abs() < 1e-8);
        assert!(o.converged);
        assert_eq!(o.method, "brent");
        assert_eq!(o.path.len(), o.evaluations);
        assert!(o.path.iter().all(|e| (-1.0..=2.0).contains(&e.values[0])));
        assert!(o.path.iter().all(|e| e.objective <= o.objective));
    }

    #[test]
    fn nelder_mead_finds_the_minimum_of_rosenbrock_and_a_quadratic() {
        // Rosenbrock (1 − x)² + 100 (y − x²)² on [−2, 2]², minimum 0 at (1, 1); a shifted
        // quadratic with its minimum at (0.7, −1.2). Tolerance 1e-3 in x: with f_tolerance
        // 1e-14 the simplex ends far smaller, and a Rosenbrock value f within 1e-10 puts x
        // within about 1e-4 of (1, 1) along the valley.
        let s = OptimizeSettings {
            max_iterations: 2000,
            f_tolerance: 1e-14,
            ..Default::default()
        };
        let rosen = |x: &[f64]| Ok((1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2));
        let o = optimize_fn(
            &[(-2.0, 2.0), (-2.0, 2.0)],
            rosen,
            Goal::Minimize,
            &s,
            &no_progress,
        )
        .unwrap();
        assert_eq!(o.method, "nelder-mead");
        assert!(o.converged, "{} iterations", o.iterations);
        assert!(
            (o.values[0] - 1.0).abs() < 1e-3 && (o.values[1] - 1.0).abs() < 1e-3,
            "{o:?}"
        );
        let quad = |x: &[f64]| Ok(3.0 + (x[0] - 0.7).powi(2) + 2.0 * (x[1] + 1.2).powi(2));
        let o = optimize_fn(
            &[(0.0, 1.0), (-3.0, 0.0)],
            quad,
            Goal::Minimize,
            &s,
            &no_progress,
        )
        .unwrap();
        assert!((o.values[0] - 0.7).abs() < 1e-3 && (o.values[1] + 1.2).abs() < 1e-3);
        assert!((o.objective - 3.0).abs() < 1e-6);
    }

    #[test]
    fn bounds_hold_when_the_optimum_is_outside() {
        // Maximise x + y on [0, 1] × [0, 2]: the corner (1, 2). Every evaluation stays in
        // the box (clamping); the corner is approached to 1e-3.
        let s = OptimizeSettings {
            max_iterations: 500,
            f_tolerance: 1e-12,
            ..Default::default()
        };
        let o = optimize_fn(
            &[(0.0, 1.0), (0.0, 2.0)],
            |x| Ok(x[0] + x[1]),
            Goal::Maximize,
            &s,
            &no_progress,
        )
        .unwrap();
        assert!(o
            .path
            .iter()
            .all(|e| (0.0..=1.0).contains(&e.values[0]) && (0.0..=2.0).contains(&e.values[1])));
        assert!((o.objective - 3.0).abs() < 1e-3, "{o:?}");
    }

    #[test]
    fn a_failed_evaluation_stops_with_the_point_and_bad_settings_are_errors() {
        for bounds in [vec![(0.0, 1.0)], vec![(0.0, 1.0), (0.0, 1.0)]] {
            let e = optimize_fn(
                &bounds,
                |x| {
                    if x[0] > 0.55 {
                        Err(PointError::NotFinite(f64::INFINITY))
                    } else {
                        Ok(x[0])
                    }
                },
                Goal::Maximize,
                &OptimizeSettings::default(),
                &no_progress,
            )
            .unwrap_err();
            let StudyError::Evaluation { values, error } = e else {
                panic!("{e:?}")
            };
            assert!(values[0] > 0.55 && error == PointError::NotFinite(f64::INFINITY));
        }
        let ok = |x: &[f64]| Ok(x[0]);
        let s = OptimizeSettings::default();
        for bounds in [vec![], vec![(1.0, 1.0)], vec![(0.0, f64::NAN)]] {
            assert!(matches!(
                optimize_fn(&bounds, ok, Goal::Maximize, &s, &no_progress),
                Err(StudyError::Invalid(_))
            ));
        }
        let bad = OptimizeSettings {
            x_tolerance: 0.0,
            ..s
        };
        assert!(optimize_fn(&[(0.0, 1.0)], ok, Goal::Maximize, &bad, &no_progress).is_err());
    }
}
