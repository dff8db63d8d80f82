//! The check valves between the stages: none for one stage, else one per pair of stages as
//! `[[check_valve]]` tables (two stages may also write a single `[check_valve]`).

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::{OneOrMany, RawCheckValve};
use crate::units::Quantity;

impl Resolver<'_> {
    /// The DPs of the check valves, bottom first; checks that their number fits the stages.
    pub(super) fn valves(
        &mut self,
        raw: Option<&OneOrMany<RawCheckValve>>,
        stages: usize,
    ) -> Result<Vec<f64>, RocketFileError> {
        let count_error = |message: String| Err(self.error("check_valve", None, message));
        let words = self.src.syntax;
        let valves: Vec<&RawCheckValve> =
            match (stages, raw) {
                (1, None) => Vec::new(),
                (1, Some(_)) => return count_error(
                    words
                        .pick(
                            "a single-stage rocket has no check valve; remove the check_valve \
                             section, or add a second [[stage]] above the first",
                            "a single-stage rocket has no check valve; remove `check_valve`, or \
                             add a second stage to the `stage` array",
                        )
                        .into(),
                ),
                (2, None) => {
                    return count_error(
                        words
                            .pick(
                                "missing; a two-stage rocket needs [check_valve] with \
                             pressure_difference (the DP at which the stages separate)",
                                "missing; a two-stage rocket needs a `check_valve` object with \
                             `pressure_difference` (the DP at which the stages separate)",
                            )
                            .into(),
                    )
                }
                (2, Some(OneOrMany::One(v))) => vec![v],
                (n, Some(OneOrMany::Many(v))) if v.len() + 1 == n => v.iter().collect(),
                (n, Some(OneOrMany::One(_))) => {
                    return count_error(words.pick(
                        format!(
                            "{n} stages need {} check valves; write one [[check_valve]] table per \
                         pair of stages (bottom first), not a single [check_valve] table",
                            n - 1
                        ),
                        format!(
                            "{n} stages need {} check valves; give `check_valve` as an array of \
                         objects, one per pair of stages (bottom first), not a single object",
                            n - 1
                        ),
                    ))
                }
                (n, Some(OneOrMany::Many(v))) => {
                    return count_error(format!(
                    "{n} stages need {} check valve(s), one per pair of stages (bottom first); \
                     found {}",
                    n - 1,
                    words.pick(
                        format!("{} [[check_valve]] tables", v.len()),
                        format!("{} objects in the `check_valve` array", v.len())
                    )
                ))
                }
                (n, None) => {
                    return count_error(words.pick(
                        format!(
                            "missing; {n} stages need {} [[check_valve]] tables with \
                         pressure_difference, one per pair of stages (bottom first)",
                            n - 1
                        ),
                        format!(
                            "missing; {n} stages need an array of {} `check_valve` objects with \
                         `pressure_difference`, one per pair of stages (bottom first)",
                            n - 1
                        ),
                    ))
                }
            };
        let single = valves.len() == 1;
        valves
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let key = if single {
                    "check_valve.pressure_difference".to_owned()
                } else {
                    format!("check_valve.{}.pressure_difference", i + 1)
                };
                self.required(&key, &v.pressure_difference, Quantity::Pressure)
            })
            .collect()
    }
}
