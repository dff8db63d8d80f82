//! Sweeps: one parameter over a list or a range, or two as a grid.
//!
//! Points fly in parallel on rayon's current pool; rows come back in point order and are
//! the same whatever the number of threads (each flight is independent and deterministic).
//! A point whose values fail validation, or whose flight fails, is a row whose outcome is
//! the error: the rest of the sweep is unaffected.
//!
//! A [`Shard`] of a sweep ([`sweep_shard`]) flies only its block of the points, with their
//! indices; [`SweepResult::merge`] puts the blocks of every shard back together into the
//! whole sweep's result.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::figure::{Figure, Goal};
use super::scenario::Scenario;
use super::shard::{self, MergeError, Shard};
use super::variable::Variable;
use super::Progress;
use crate::error::{SimulationError, ValidationError};
use crate::flight::FlightSummary;

/// One swept coordinate: a variable and the values it takes (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    variable: Variable,
    values: Vec<f64>,
}

impl Axis {
    /// `variable` over `values`, in the order given.
    ///
    /// # Errors
    /// No values, a value that is not finite, or an invalid variable
    /// ([`Variable::validated`]).
    pub fn list(variable: impl Into<Variable>, values: Vec<f64>) -> Result<Self, ValidationError> {
        let variable = variable.into().validated()?;
        let field = || format!("sweep.{variable}");
        if values.is_empty() {
            return Err(ValidationError::new(field(), 0.0, "at least one value"));
        }
        if let Some(&bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(ValidationError::new(field(), bad, "finite values"));
        }
        Ok(Self { variable, values })
    }

    /// `variable` at `n` evenly spaced values from `start` to `end`, both included
    /// (`start (1 − t) + end t` for `t = i / (n − 1)`, so the ends are exact); `n = 1`
    /// gives `start` alone.
    ///
    /// # Errors
    /// `n = 0`, or `start` or `end` not finite.
    pub fn linear(
        variable: impl Into<Variable>,
        start: f64,
        end: f64,
        n: usize,
    ) -> Result<Self, ValidationError> {
        let variable = variable.into();
        if n == 0 {
            return Err(ValidationError::new(
                format!("sweep.{variable}.n"),
                0.0,
                "at least one point",
            ));
        }
        let values = if n == 1 {
            vec![start]
        } else {
            (0..n)
                .map(|i| {
                    let t = i as f64 / (n - 1) as f64;
                    start * (1.0 - t) + end * t
                })
                .collect()
        };
        Self::list(variable, values)
    }

    /// The variable.
    pub fn variable(&self) -> &Variable {
        &self.variable
    }

    /// The values, SI.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum Sweep {
    /// One coordinate.
    One(Axis),
    /// Two coordinates on a grid, row-major: point `i * cols.len() + j` takes
    /// `rows.values()[i]` and `cols.values()[j]` (the second coordinate varies fastest).
    Grid {
        /// The first (slow) coordinate.
        rows: Axis,
        /// The second (fast) coordinate.
        cols: Axis,
    },
}

impl Sweep {
    /// The coordinates' axes, in order.
    pub fn axes(&self) -> Vec<&Axis> {
        match self {
            Self::One(a) => vec![a],
            Self::Grid { rows, cols } => vec![rows, cols],
        }
    }

    /// Number of points per axis.
    pub fn shape(&self) -> Vec<usize> {
        self.axes().iter().map(|a| a.values.len()).collect()
    }

    /// Number of points (flights).
    pub fn len(&self) -> usize {
        self.shape().iter().product()
    }

    /// Whether there are no points (never, for a sweep built by [`Axis`]'s constructors).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The names of every path a point sets, in order (a fixed-total pair gives two).
    pub fn columns(&self) -> Vec<String> {
        self.axes()
            .iter()
            .flat_map(|a| a.variable.columns())
            .collect()
    }

    /// The coordinates of point `index` (one per axis), SI; `None` past the end.
    pub fn point(&self, index: usize) -> Option<Vec<f64>> {
        match self {
            Self::One(a) => a.values.get(index).map(|&v| vec![v]),
            Self::Grid { rows, cols } => {
                let n = cols.values.len();
                let (i, j) = (index.checked_div(n)?, index.checked_rem(n)?);
                Some(vec![*rows.values.get(i)?, *cols.values.get(j)?])
            }
        }
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow<T = FlightSummary, E = SimulationError> {
    /// The point's index, row-major for a grid.
    pub index: usize,
    /// The coordinates, one per axis, SI.
    pub coordinates: Vec<f64>,
    /// The value of every column of [`SweepResult::columns`], SI (for a fixed-total pair,
    /// the dependent path's `total − value` too).
    pub values: Vec<f64>,
    /// The flight's result, or why there is none (an invalid point is
    /// [`SimulationError::Invalid`]).
    pub outcome: Result<T, E>,
}

/// A finished sweep, or one shard of it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult<T = FlightSummary, E = SimulationError> {
    /// What each of a row's `values` is: parameter paths.
    pub columns: Vec<String>,
    /// Points per axis (`[n]` or `[rows, cols]`) of the whole sweep.
    pub shape: Vec<usize>,
    /// Every point of the shard, in order: all of them for [`Shard::WHOLE`].
    pub rows: Vec<SweepRow<T, E>>,
    /// Which part of the sweep the rows are.
    pub shard: Shard,
}

impl<T, E> SweepResult<T, E> {
    /// The row whose `key` is best for `goal`, among rows that succeeded and have a key;
    /// the first of equals.
    pub fn best_by(&self, goal: Goal, key: impl Fn(&T) -> Option<f64>) -> Option<&SweepRow<T, E>> {
        let mut best: Option<(f64, &SweepRow<T, E>)> = None;
        for row in &self.rows {
            let Some(k) = row.outcome.as_ref().ok().and_then(&key) else {
                continue;
            };
            let better = match best {
                None => true,
                Some((b, _)) => goal.better(k, b),
            };
            if better {
                best = Some((k, row));
            }
        }
        best.map(|(_, r)| r)
    }

    /// Number of points of the whole sweep.
    pub fn points(&self) -> usize {
        self.shape.iter().product()
    }

    /// The same rows with each outcome turned by `f` (to the form a front end writes and
    /// reads back, for instance).
    pub fn map_outcomes<U, F>(
        self,
        mut f: impl FnMut(Result<T, E>) -> Result<U, F>,
    ) -> SweepResult<U, F> {
        SweepResult {
            columns: self.columns,
            shape: self.shape,
            rows: self
                .rows
                .into_iter()
                .map(|r| SweepRow {
                    index: r.index,
                    coordinates: r.coordinates,
                    values: r.values,
                    outcome: f(r.outcome),
                })
                .collect(),
            shard: self.shard,
        }
    }

    /// The whole sweep from the results of all its shards, in any order: their rows in
    /// index order, exactly the rows of the sweep run whole.
    ///
    /// # Errors
    /// No parts; parts of different sweeps (other columns or shape), of different numbers
    /// of shards, the same shard twice or a shard missing; a part whose rows are not its
    /// shard's block of the points.
    pub fn merge(parts: Vec<Self>) -> Result<Self, MergeError> {
        let Some(first) = parts.first() else {
            return Err(MergeError::NoParts);
        };
        let (columns, shape) = (first.columns.clone(), first.shape.clone());
        for (i, p) in parts.iter().enumerate() {
            let differs = |what: &str, value: String, first: String| MergeError::Differs {
                part: i,
                what: what.into(),
                value,
                first,
            };
            if p.columns != columns {
                return Err(differs(
                    "parameters",
                    format!("{:?}", p.columns),
                    format!("{columns:?}"),
                ));
            }
            if p.shape != shape {
                return Err(differs(
                    "shape",
                    format!("{:?}", p.shape),
                    format!("{shape:?}"),
                ));
            }
        }
        let shards: Vec<Shard> = parts.iter().map(|p| p.shard).collect();
        let order = shard::tile(&shards)?;
        for (i, p) in parts.iter().enumerate() {
            let expected = p.shard.range(p.points());
            let indices_ok = p.rows.len() == expected.len()
                && p.rows
                    .iter()
                    .zip(expected.clone())
                    .all(|(r, k)| r.index == k);
            if !indices_ok {
                return Err(MergeError::Range {
                    part: i,
                    shard: p.shard,
                    expected,
                    found: p.rows.len(),
                    unit: "points",
                });
            }
        }
        let mut parts: Vec<Option<Self>> = parts.into_iter().map(Some).collect();
        let mut rows = Vec::with_capacity(shape.iter().product());
        for k in order {
            if let Some(p) = parts[k].take() {
                rows.extend(p.rows);
            }
        }
        Ok(Self {
            columns,
            shape,
            rows,
            shard: Shard::WHOLE,
        })
    }
}

impl SweepResult<FlightSummary> {
    /// The row with the best `figure` for `goal`.
    pub fn best(&self, figure: Figure, goal: Goal) -> Option<&SweepRow> {
        self.best_by(goal, |s| figure.of(s))
    }
}

/// Flies every point of `sweep` from `base` (summary only).
///
/// `progress(done, total)` is called once per finished flight, from the worker threads:
/// each call has a distinct `done` from 1 to `total`, but calls from different threads
/// may arrive slightly out of order.
pub fn sweep(base: &Scenario, sweep: &Sweep, progress: &Progress<'_>) -> SweepResult {
    sweep_with(base, sweep, Scenario::simulate_summary, progress)
}

/// As [`sweep`], with `eval` instead of a summary flight at each point (for instance
/// [`Scenario::simulate`] to keep the time series, or a closure that keeps one figure).
pub fn sweep_with<T, F>(
    base: &Scenario,
    sweep: &Sweep,
    eval: F,
    progress: &Progress<'_>,
) -> SweepResult<T>
where
    T: Send,
    F: Fn(&Scenario) -> Result<T, SimulationError> + Sync,
{
    sweep_shard_with(base, sweep, Shard::WHOLE, eval, progress)
}

/// As [`sweep`], flying only the points of `shard` ([`Shard::range`] of the sweep's
/// points): each row exactly the whole sweep's row of that index. `progress` counts the
/// shard's flights.
pub fn sweep_shard(
    base: &Scenario,
    sweep: &Sweep,
    shard: Shard,
    progress: &Progress<'_>,
) -> SweepResult {
    sweep_shard_with(base, sweep, shard, Scenario::simulate_summary, progress)
}

/// As [`sweep_with`], flying only the points of `shard`.
pub fn sweep_shard_with<T, F>(
    base: &Scenario,
    sweep: &Sweep,
    shard: Shard,
    eval: F,
    progress: &Progress<'_>,
) -> SweepResult<T>
where
    T: Send,
    F: Fn(&Scenario) -> Result<T, SimulationError> + Sync,
{
    let axes = sweep.axes();
    let variables: Vec<Variable> = axes.iter().map(|a| a.variable).collect();
    let range = shard.range(sweep.len());
    let total = range.len();
    let done = AtomicUsize::new(0);
    let points: Vec<(usize, Vec<f64>)> = range
        .filter_map(|i| sweep.point(i).map(|p| (i, p)))
        .collect();
    let rows = points
        .into_par_iter()
        .map(|(index, coordinates)| {
            let values = variables
                .iter()
                .zip(&coordinates)
                .flat_map(|(v, &x)| v.assignments(x).into_iter().map(|(_, y)| y))
                .collect();
            let outcome = Variable::apply_all(&variables, base, &coordinates)
                .map_err(SimulationError::from)
                .and_then(|s| eval(&s));
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            SweepRow {
                index,
                coordinates,
                values,
                outcome,
            }
        })
        .collect();
    SweepResult {
        columns: sweep.columns(),
        shape: sweep.shape(),
        rows,
        shard,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::no_progress;
    use crate::studies::params::ParamPath;

    fn p(s: &str) -> ParamPath {
        ParamPath::parse(s).unwrap()
    }

    #[test]
    fn linear_ranges_include_both_ends_exactly() {
        let a = Axis::linear(p("stage.1.water_volume"), 0.0004, 0.0008, 5).unwrap();
        assert_eq!(a.values().len(), 5);
        assert_eq!(a.values()[0], 0.0004);
        assert_eq!(a.values()[4], 0.0008);
        // Midpoint: 0.0004 × 0.5 + 0.0008 × 0.5, to within a few ulp (1.1e-19 here).
        assert!((a.values()[2] - 0.0006).abs() <= 5e-19);
        assert_eq!(
            Axis::linear(p("stage.1.pressure"), 7e5, 8e5, 1)
                .unwrap()
                .values(),
            &[7e5]
        );
        assert!(Axis::linear(p("stage.1.pressure"), 7e5, 8e5, 0).is_err());
        assert!(Axis::list(p("stage.1.pressure"), vec![]).is_err());
        assert!(Axis::list(p("stage.1.pressure"), vec![1.0, f64::INFINITY]).is_err());
    }

    #[test]
    fn grid_is_row_major_and_invalid_points_are_rows_with_errors() {
        let rows = Axis::list(p("stage.*.pressure"), vec![6e5, 7e5]).unwrap();
        let cols = Axis::list(p("check_valve.pressure_difference"), vec![1e5, -1.0, 3e5]).unwrap();
        let sweep_def = Sweep::Grid { rows, cols };
        assert_eq!(sweep_def.len(), 6);
        let calls = AtomicUsize::new(0);
        let count = |_: usize, total: usize| {
            assert_eq!(total, 6);
            calls.fetch_add(1, Ordering::Relaxed);
        };
        let r = sweep_with(
            &Scenario::table1(),
            &sweep_def,
            |s| {
                Ok(s.get(&p("check_valve.pressure_difference"))
                    .unwrap_or(f64::NAN))
            },
            &count,
        );
        assert_eq!(calls.load(Ordering::Relaxed), 6);
        assert_eq!(r.shape, vec![2, 3]);
        assert_eq!(
            r.columns,
            vec!["stage.*.pressure", "check_valve.pressure_difference"]
        );
        for (k, row) in r.rows.iter().enumerate() {
            assert_eq!(row.index, k);
            assert_eq!(row.coordinates, row.values);
            let (i, j) = (k / 3, k % 3);
            assert_eq!(row.values[0], [6e5, 7e5][i]);
            assert_eq!(row.values[1], [1e5, -1.0, 3e5][j]);
            if j == 1 {
                let Err(SimulationError::Invalid(e)) = &row.outcome else {
                    panic!("row {k} should be invalid: {:?}", row.outcome)
                };
                assert_eq!(e.field, "check_valve.pressure_difference");
            } else {
                assert_eq!(row.outcome, Ok(row.values[1]));
            }
        }
        assert_eq!(
            r.best_by(Goal::Maximize, |&v| Some(v)).map(|r| r.index),
            Some(2),
            "first of equals"
        );
        let _ = no_progress;
    }
}
