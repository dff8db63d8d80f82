//! What one coordinate of a study sets: one parameter, or a constrained pair.

use std::fmt;

use super::params::{ParamError, ParamPath};
use super::scenario::Scenario;
use crate::error::ValidationError;

/// A rule that ties parameters to one free coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Constraint {
    /// `paths[0] + paths[1] = total`: the coordinate is `paths[0]`'s value, and
    /// `paths[1]` is set to `total − value` ("first-stage water from 0.4 to 0.8 L with the
    /// total fixed at 0.9 L"). `total` is in the paths' SI unit.
    FixedTotal {
        /// The free path, then the dependent one.
        paths: [ParamPath; 2],
        /// Their sum, SI.
        total: f64,
    },
}

/// One coordinate of a sweep, an optimisation or a Monte Carlo: what a value sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Variable {
    /// One path takes the value.
    Param(ParamPath),
    /// The value is the free coordinate of a constraint.
    Constrained(Constraint),
}

impl From<ParamPath> for Variable {
    fn from(p: ParamPath) -> Self {
        Self::Param(p)
    }
}

impl From<Constraint> for Variable {
    fn from(c: Constraint) -> Self {
        Self::Constrained(c)
    }
}

impl Variable {
    /// `free + dependent = total`, with `free` as the coordinate.
    pub fn fixed_total(free: ParamPath, dependent: ParamPath, total: f64) -> Self {
        Self::Constrained(Constraint::FixedTotal {
            paths: [free, dependent],
            total,
        })
    }

    /// The paths a value sets, in order: one, or the free then the dependent path.
    pub fn paths(&self) -> Vec<ParamPath> {
        match self {
            Self::Param(p) => vec![*p],
            Self::Constrained(Constraint::FixedTotal { paths, .. }) => paths.to_vec(),
        }
    }

    /// Column names for output: the paths as text.
    pub fn columns(&self) -> Vec<String> {
        self.paths().iter().map(ToString::to_string).collect()
    }

    /// What `value` (SI) sets: `(path, value)` for each of [`Variable::paths`].
    pub fn assignments(&self, value: f64) -> Vec<(ParamPath, f64)> {
        let mut all = Vec::with_capacity(2);
        self.for_each_assignment(value, |p, v| all.push((p, v)));
        all
    }

    /// Calls `f` with each of [`Variable::assignments`], in order, without allocating.
    pub(crate) fn for_each_assignment(&self, value: f64, mut f: impl FnMut(ParamPath, f64)) {
        match *self {
            Self::Param(p) => f(p, value),
            Self::Constrained(Constraint::FixedTotal {
                paths: [a, b],
                total,
            }) => {
                f(a, value);
                f(b, total - value);
            }
        }
    }

    /// The value of the coordinate in `scenario` (for a constraint: its free path's).
    ///
    /// # Errors
    /// As [`Scenario::get`].
    pub fn current(&self, scenario: &Scenario) -> Result<f64, ParamError> {
        scenario.get(&self.paths()[0])
    }

    /// Checks the variable's own numbers.
    ///
    /// # Errors
    /// A fixed total that is not finite, or one whose two paths are the same.
    pub fn validated(self) -> Result<Self, ValidationError> {
        if let Self::Constrained(Constraint::FixedTotal {
            paths: [a, b],
            total,
        }) = self
        {
            if !total.is_finite() {
                return Err(ValidationError::new(
                    format!("{self}"),
                    total,
                    "a finite total",
                ));
            }
            if a == b {
                return Err(ValidationError::new(
                    format!("{self}"),
                    total,
                    "two different paths",
                ));
            }
        }
        Ok(self)
    }

    /// `scenario` with `value` set.
    ///
    /// # Errors
    /// As [`Scenario::with_all`].
    pub fn apply(&self, scenario: &Scenario, value: f64) -> Result<Scenario, ValidationError> {
        scenario.with_all(&self.assignments(value))
    }

    /// `scenario` with `values[i]` set on `variables[i]`, validated once.
    ///
    /// # Errors
    /// As [`Scenario::with_all`]; also when the two slices differ in length.
    pub fn apply_all(
        variables: &[Self],
        scenario: &Scenario,
        values: &[f64],
    ) -> Result<Scenario, ValidationError> {
        if variables.len() != values.len() {
            return Err(ValidationError::new(
                "study.values",
                values.len() as f64,
                format!("one value per variable ({})", variables.len()),
            ));
        }
        let all: Vec<(ParamPath, f64)> = variables
            .iter()
            .zip(values)
            .flat_map(|(var, &v)| var.assignments(v))
            .collect();
        scenario.with_all(&all)
    }
}

impl fmt::Display for Variable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Param(p) => p.fmt(f),
            Self::Constrained(Constraint::FixedTotal {
                paths: [a, b],
                total,
            }) => write!(f, "{a} (with {b} = {total} − {a})"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_total_sets_the_partner() {
        let a = ParamPath::parse("stage.1.water_volume").unwrap();
        let b = ParamPath::parse("stage.2.water_volume").unwrap();
        let v = Variable::fixed_total(a, b, 0.0009);
        let s = v.apply(&Scenario::table1(), 0.0005).unwrap();
        assert_eq!(s.get(&a).unwrap(), 0.0005);
        // 0.0009 − 0.0005 in double precision, as the constraint computes it.
        assert_eq!(s.get(&b).unwrap(), 0.0009 - 0.0005);
        assert_eq!(v.current(&s).unwrap(), 0.0005);
        assert_eq!(
            v.columns(),
            vec!["stage.1.water_volume", "stage.2.water_volume"]
        );
        // The partner's water would not fit the 0.6 L second stage: an error naming it.
        let e = v.apply(&Scenario::table1(), 0.0002).unwrap_err();
        assert_eq!(e.field, "stage.2.water_volume");
        assert_eq!(e.value, 0.0009 - 0.0002);
        assert!(Variable::fixed_total(a, b, f64::NAN).validated().is_err());
        assert!(Variable::fixed_total(a, a, 0.0009).validated().is_err());
        let e = Variable::apply_all(&[v], &Scenario::table1(), &[]).unwrap_err();
        assert_eq!(e.field, "study.values");
    }
}
