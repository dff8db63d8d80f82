//! `[uncertainty]`: the rocket's uncertain inputs for a Monte Carlo, each a parameter path
//! and a distribution.

use hydrostage::studies::{ParamError, ParamPath, Scenario, Uncertain, Variable};

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::{RawUncertainty, Scalar};
use crate::study;

impl Resolver<'_> {
    /// `[uncertainty]`: each key a parameter path that fits the rocket, each value a
    /// distribution as [`study::distribution`] reads it (`nominal` is the rocket's value).
    pub(super) fn uncertainty(
        &self,
        raw: Option<&RawUncertainty>,
        scenario: &Scenario,
    ) -> Result<Vec<Uncertain>, RocketFileError> {
        let Some(RawUncertainty(entries)) = raw else {
            return Ok(Vec::new());
        };
        let mut out: Vec<Uncertain> = Vec::new();
        // In the order of their paths, not of the file: the i-th input draws the i-th
        // number of each sample's stream, so a table written in another order (or read
        // from JSON, or a Python dict, whose keys come sorted) must give the same samples.
        let mut entries: Vec<_> = entries.iter().collect();
        entries.sort_by(|a, b| a.0.get_ref().cmp(b.0.get_ref()));
        for (name, value) in entries {
            let key = format!("uncertainty.\"{}\"", name.get_ref());
            let path = ParamPath::parse(name.get_ref())
                .map_err(|e| self.error(&key, Some(name.span()), e.to_string()))?;
            // A `*` path whose stages differ has no nominal value, but may still be drawn.
            let nominal = match scenario.get(&path) {
                Ok(v) => Ok(v),
                Err(e @ ParamError::Differ { .. }) => Err(e.to_string()),
                Err(e) => return Err(self.error(&key, Some(name.span()), e.to_string())),
            };
            let text = match value.get_ref() {
                Scalar::Text(t) => t,
                other => {
                    return Err(self.error(
                        &key,
                        Some(value.span()),
                        format!(
                            "got {}; expected a string: {}",
                            other.describe(self.src.syntax),
                            study::DISTRIBUTIONS
                        ),
                    ))
                }
            };
            let distribution = study::distribution(&path, text, nominal)
                .map_err(|e| self.error(&key, Some(value.span()), e))?;
            if out.iter().any(|u| u.variable == Variable::Param(path)) {
                return Err(self.error(&key, Some(name.span()), "given twice".to_owned()));
            }
            out.push(Uncertain {
                variable: Variable::Param(path),
                distribution,
            });
        }
        Ok(out)
    }
}
