//! One value of any kind, read and checked: a quantity in its unit (converted to SI), a
//! string, a choice by name, a whole number. A quantity or a number that a library field
//! takes as is is noted with where it was written, so that a later rejection by the
//! library points at what the user wrote.

use toml::Spanned;

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::{Field, Scalar};
use crate::units::{parse_quantity, Quantity};

impl Resolver<'_> {
    /// `field` as a quantity of `kind`, in SI (a plain number is SI, or degrees for an
    /// angle: [`Quantity::plain`]).
    pub(super) fn number(
        &self,
        key: &str,
        value: &Spanned<Scalar>,
        kind: Quantity,
    ) -> Result<f64, RocketFileError> {
        let span = Some(value.span());
        match value.get_ref() {
            Scalar::Integer(i) => Ok(kind.plain(*i as f64)),
            Scalar::Float(f) => Ok(kind.plain(*f)),
            Scalar::Text(t) => {
                parse_quantity(t, kind).map_err(|m| self.error(key, span, format!("\"{t}\": {m}")))
            }
            other => Err(self.error(
                key,
                span,
                format!(
                    "got {}; expected {}",
                    other.describe(self.src.syntax),
                    kind.accepted()
                ),
            )),
        }
    }

    /// An optional quantity taken as is for the library field of the same name.
    pub(super) fn optional(
        &mut self,
        key: &str,
        field: &Field,
        kind: Quantity,
    ) -> Result<Option<f64>, RocketFileError> {
        let Some(value) = field else { return Ok(None) };
        let v = self.number(key, value, kind)?;
        self.note(key, key, value.span(), None);
        if kind == Quantity::Angle {
            // A rejection shows the angle in degrees too, as it was most likely written.
            if let Some(o) = self.origins.last_mut() {
                o.angle = true;
            }
        }
        Ok(Some(v))
    }

    /// A required quantity taken as is.
    pub(super) fn required(
        &mut self,
        key: &str,
        field: &Field,
        kind: Quantity,
    ) -> Result<f64, RocketFileError> {
        self.optional(key, field, kind)?
            .ok_or_else(|| self.error(key, None, format!("missing; expected {}", kind.accepted())))
    }

    /// An optional string.
    pub(super) fn text(&self, key: &str, field: &Field) -> Result<Option<String>, RocketFileError> {
        match field.as_ref().map(|v| (v.get_ref(), v.span())) {
            None => Ok(None),
            Some((Scalar::Text(t), _)) => Ok(Some(t.clone())),
            Some((other, span)) => Err(self.error(
                key,
                Some(span),
                format!(
                    "got {}; expected a string in quotes",
                    other.describe(self.src.syntax)
                ),
            )),
        }
    }

    /// An optional choice by name: `from_name` reads it, `options` (every value, with
    /// `name`) are listed when it is not one of them. Both come from the library, so a new
    /// model or integrator needs no change here.
    pub(super) fn choice<T: Copy>(
        &self,
        key: &str,
        field: &Field,
        options: &[T],
        name: fn(T) -> &'static str,
        from_name: fn(&str) -> Option<T>,
    ) -> Result<Option<T>, RocketFileError> {
        let accepted = options
            .iter()
            .map(|&o| format!("\"{}\"", name(o)))
            .collect::<Vec<_>>()
            .join(", ");
        let Some(value) = field else { return Ok(None) };
        match value.get_ref() {
            Scalar::Text(t) => match from_name(t) {
                Some(o) => Ok(Some(o)),
                None => Err(self.error(
                    key,
                    Some(value.span()),
                    format!("unknown value \"{t}\"; expected one of {accepted}"),
                )),
            },
            other => Err(self.error(
                key,
                Some(value.span()),
                format!(
                    "got {}; expected one of {accepted}",
                    other.describe(self.src.syntax)
                ),
            )),
        }
    }

    /// An optional whole number from 0 to `i64::MAX` (`10000000` or `1e7`): a TOML integer,
    /// so that `hydrostage check` can write it back as one.
    pub(super) fn count(
        &mut self,
        key: &str,
        field: &Field,
    ) -> Result<Option<u64>, RocketFileError> {
        let Some(value) = field else { return Ok(None) };
        let n = match value.get_ref() {
            Scalar::Integer(i) => u64::try_from(*i).ok(),
            // `i64::MAX as f64` is 2^63: every whole float below it fits an i64.
            Scalar::Float(f) if f.fract() == 0.0 && *f >= 0.0 && *f < i64::MAX as f64 => {
                Some(*f as u64)
            }
            _ => None,
        };
        match n {
            Some(n) => {
                self.note(key, key, value.span(), None);
                Ok(Some(n))
            }
            None => Err(self.error(
                key,
                Some(value.span()),
                format!(
                    "got {}; expected a whole number from 1 to {} (TOML's largest integer), \
                     such as 10000000",
                    value.get_ref().describe(self.src.syntax),
                    i64::MAX
                ),
            )),
        }
    }
}
