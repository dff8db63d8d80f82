//! Measured thrust records as text: the test-stand format of the ASEN 2004 load cells and a
//! plain CSV, read into the library's [`ThrustRecord`] with every unit converted to SI here.
//!
//! The test-stand format: header lines that contain `%` (the first names the tab-separated
//! columns with their units, `Load Cell 1 (lbf)  Load Cell 2 (lbf)  Summed Load (lbf)`, and
//! gives `Sampling Frequency 1.652000 kHz`; then `% Water:  1000  grams`, `% Pressure:  40
//! (psi)` (gauge), a temperature, a comment, a group), then one tab-separated line per
//! sample. The summed column is read; a blank water or pressure value is unknown.
//!
//! The CSV: a header naming a `time` and a `thrust` column with the unit in the name
//! (`time_s`, `time_ms`; `thrust_n`, `thrust_lbf`, `thrust_kgf`), then one line of numbers
//! per sample. Other columns are ignored. The fields hold plain numbers, so the lines are
//! split at commas here rather than by a CSV library (no quoting to handle).

use std::fmt;

use hydrostage::measured::ThrustRecord;

use crate::units::PSI;

/// One pound-force, N (exact by its definition: 0.45359237 kg × 9.80665 m/s²).
pub const LBF: f64 = 4.448_221_615_260_5;

/// One kilogram-force, N (standard gravity).
pub const KGF: f64 = 9.806_65;

/// A thrust record that cannot be read: which record, where, and what is accepted.
///
/// Displays as `name:line: column: message` (the line and column when known).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordError {
    /// The record's name as given to [`parse_thrust_record`].
    pub name: String,
    /// The line, from 1.
    pub line: Option<usize>,
    /// The column (its header name) or the header field the error is about.
    pub column: Option<String>,
    /// What is wrong and what is accepted.
    pub message: String,
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
        if let Some(column) = &self.column {
            write!(f, "{column}: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for RecordError {}

/// Reads the thrust record `text`; `name` names it in errors and in the record.
///
/// The format is told by the first non-blank line: the test-stand format when it holds a
/// `%`, a CSV otherwise.
///
/// # Errors
/// No header; a header without the needed columns (the summed load and the sampling
/// frequency; `time` and `thrust`); a unit that is not one of those listed; a sample line
/// with too few fields or a field that is not a number (with its line and column); or a
/// record the library refuses (times not increasing, too few samples).
pub fn parse_thrust_record(text: &str, name: &str) -> Result<ThrustRecord, RecordError> {
    let err = |line: Option<usize>, column: Option<&str>, message: String| RecordError {
        name: name.to_owned(),
        line,
        column: column.map(str::to_owned),
        message,
    };
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty())
        .collect();
    let Some(&(_, first)) = lines.first() else {
        return Err(err(None, None, "the record is empty".into()));
    };
    if first.contains('%') {
        test_stand(&lines, name, &err)
    } else {
        csv(&lines, name, &err)
    }
}

type Err<'a> = &'a dyn Fn(Option<usize>, Option<&str>, String) -> RecordError;

/// A number of a sample line, or an error naming its line and column.
fn number(field: &str, line: usize, column: &str, err: Err<'_>) -> Result<f64, RecordError> {
    let f = field.trim();
    match f.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(err(
            Some(line),
            Some(column),
            format!("`{f}` is not a number (expected a finite decimal number)"),
        )),
    }
}

fn library(e: &hydrostage::ValidationError, err: Err<'_>) -> RecordError {
    err(None, Some(&e.field), format!("{e}"))
}

/// The value after `label` on a header line (`% Water:  1000  grams`): the value field
/// (`None` when blank) and the unit field.
fn header_value<'a>(line: &'a str, label: &str) -> Option<(Option<&'a str>, &'a str)> {
    let fields: Vec<&str> = line.split('\t').map(str::trim).collect();
    let at = fields
        .iter()
        .position(|f| f.trim_start_matches('%').trim() == label)?;
    let value = fields.get(at + 1).copied().filter(|v| !v.is_empty());
    let unit = fields.get(at + 2).copied().unwrap_or("");
    Some((value, unit))
}

fn test_stand(
    lines: &[(usize, &str)],
    name: &str,
    err: Err<'_>,
) -> Result<ThrustRecord, RecordError> {
    let (header_line, header) = lines[0];
    let columns: Vec<&str> = header
        .split('\t')
        .map(|c| c.trim().trim_start_matches('%').trim())
        .collect();
    let Some(summed) = columns
        .iter()
        .position(|c| c.to_ascii_lowercase().starts_with("summed"))
    else {
        return Err(err(
            Some(header_line),
            None,
            format!("no `Summed Load (lbf)` column among {columns:?}"),
        ));
    };
    let scale = match unit_in_parentheses(columns[summed]) {
        Some("lbf") => LBF,
        Some("N") => 1.0,
        other => {
            return Err(err(
                Some(header_line),
                Some(columns[summed]),
                format!(
                    "unknown unit `{}`: expected (lbf) or (N)",
                    other.unwrap_or("")
                ),
            ))
        }
    };
    let rate_hz = sampling_frequency(&columns)
        .ok_or_else(|| {
            err(
                Some(header_line),
                None,
                "no `Sampling Frequency <number> kHz` (or Hz) in the first header line".into(),
            )
        })?
        .map_err(|m| err(Some(header_line), Some("Sampling Frequency"), m))?;

    let header_end = lines
        .iter()
        .position(|(_, l)| !l.contains('%'))
        .unwrap_or(lines.len());
    let mut water_kg = None;
    let mut pressure_pa = None;
    for &(n, l) in &lines[1..header_end] {
        if let Some((Some(v), unit)) = header_value(l, "Water:") {
            let factor = match unit {
                "grams" | "g" => 1e-3,
                "kg" => 1.0,
                _ => {
                    return Err(err(
                        Some(n),
                        Some("Water"),
                        format!("unknown unit `{unit}`: expected grams, g or kg"),
                    ))
                }
            };
            water_kg = Some(number(v, n, "Water", err)? * factor);
        }
        if let Some((Some(v), unit)) = header_value(l, "Pressure:") {
            let factor = match unit.trim_matches(|c| c == '(' || c == ')') {
                "psi" => PSI,
                "kPa" => 1e3,
                "Pa" => 1.0,
                _ => {
                    return Err(err(
                        Some(n),
                        Some("Pressure"),
                        format!("unknown unit `{unit}`: expected (psi), (kPa) or (Pa), gauge"),
                    ))
                }
            };
            pressure_pa = Some(number(v, n, "Pressure", err)? * factor);
        }
    }
    let mut time_s = Vec::with_capacity(lines.len());
    let mut thrust_n = Vec::with_capacity(lines.len());
    for (k, &(n, l)) in lines[header_end..].iter().enumerate() {
        if l.contains('%') {
            return Err(err(
                Some(n),
                None,
                "a header line (with `%`) among the samples".into(),
            ));
        }
        let fields: Vec<&str> = l.split('\t').collect();
        let Some(field) = fields.get(summed) else {
            return Err(err(
                Some(n),
                Some(columns[summed]),
                format!(
                    "{} field(s), the summed load is field {}",
                    fields.len(),
                    summed + 1
                ),
            ));
        };
        thrust_n.push(number(field, n, columns[summed], err)? * scale);
        time_s.push(k as f64 / rate_hz);
    }
    let mut record = ThrustRecord::new(name, time_s, thrust_n)
        .and_then(|r| r.with_sample_rate_hz(rate_hz))
        .map_err(|e| library(&e, err))?;
    if let Some(m) = water_kg {
        record = record.with_water_mass_kg(m).map_err(|e| library(&e, err))?;
    }
    if let Some(p) = pressure_pa {
        record = record
            .with_gauge_pressure_pa(p)
            .map_err(|e| library(&e, err))?;
    }
    Ok(record)
}

/// `lbf` of `Summed Load (lbf)`.
fn unit_in_parentheses(column: &str) -> Option<&str> {
    let open = column.rfind('(')?;
    let close = column[open..].find(')')? + open;
    Some(column[open + 1..close].trim())
}

/// The rate of `Sampling Frequency 1.652000 kHz`, Hz: `None` without such a column, an
/// error message for a bad number or unit.
fn sampling_frequency(columns: &[&str]) -> Option<Result<f64, String>> {
    let column = columns
        .iter()
        .find(|c| c.starts_with("Sampling Frequency"))?;
    let words: Vec<&str> = column["Sampling Frequency".len()..]
        .split_whitespace()
        .collect();
    let parsed = match words.as_slice() {
        [v, unit] => match (v.parse::<f64>(), *unit) {
            (Ok(v), "kHz") if v.is_finite() && v > 0.0 => Ok(v * 1e3),
            (Ok(v), "Hz") if v.is_finite() && v > 0.0 => Ok(v),
            (Ok(_), "kHz" | "Hz") => Err(format!("`{v}` is not a rate > 0")),
            (Ok(_), u) => Err(format!("unknown unit `{u}`: expected kHz or Hz")),
            (Err(_), _) => Err(format!("`{v}` is not a number")),
        },
        _ => Err(format!(
            "`{column}`: expected `Sampling Frequency <number> kHz` (or Hz)"
        )),
    };
    Some(parsed)
}

fn csv(lines: &[(usize, &str)], name: &str, err: Err<'_>) -> Result<ThrustRecord, RecordError> {
    let (header_line, header) = lines[0];
    let columns: Vec<String> = header
        .split(',')
        .map(|c| c.trim().trim_matches('"').to_ascii_lowercase())
        .collect();
    if columns.iter().all(|c| c.parse::<f64>().is_ok()) {
        return Err(err(
            Some(header_line),
            None,
            "no header: the first line must name the columns, e.g. `time_s,thrust_n` \
             (time in s or ms, thrust in n, lbf or kgf)"
                .into(),
        ));
    }
    let find = |quantity: &str, units: &[(&str, f64)]| -> Result<(usize, f64), RecordError> {
        let Some(at) = columns
            .iter()
            .position(|c| c == quantity || c.starts_with(&format!("{quantity}_")))
        else {
            return Err(err(
                Some(header_line),
                Some(quantity),
                format!(
                    "no `{quantity}` column among {columns:?}: expected {}",
                    names(quantity, units)
                ),
            ));
        };
        let unit = columns[at]
            .strip_prefix(quantity)
            .unwrap_or("")
            .trim_start_matches('_');
        match units.iter().find(|(u, _)| *u == unit) {
            Some(&(_, factor)) => Ok((at, factor)),
            None => Err(err(
                Some(header_line),
                Some(&columns[at]),
                format!("unknown unit `{unit}`: expected {}", names(quantity, units)),
            )),
        }
    };
    let (time_at, time_factor) = find("time", &[("s", 1.0), ("ms", 1e-3)])?;
    let (thrust_at, thrust_factor) = find("thrust", &[("n", 1.0), ("lbf", LBF), ("kgf", KGF)])?;
    let mut time_s = Vec::with_capacity(lines.len());
    let mut thrust_n = Vec::with_capacity(lines.len());
    for &(n, l) in &lines[1..] {
        let fields: Vec<&str> = l.split(',').collect();
        let get = |at: usize| {
            fields.get(at).copied().ok_or_else(|| {
                err(
                    Some(n),
                    Some(&columns[at]),
                    format!(
                        "{} field(s), the header has {}",
                        fields.len(),
                        columns.len()
                    ),
                )
            })
        };
        time_s.push(number(get(time_at)?, n, &columns[time_at], err)? * time_factor);
        thrust_n.push(number(get(thrust_at)?, n, &columns[thrust_at], err)? * thrust_factor);
    }
    // Name the offending line for a time out of order, which the library knows by index.
    if let Some(i) = (1..time_s.len()).find(|&i| time_s[i] <= time_s[i - 1]) {
        return Err(err(
            Some(lines[i + 1].0),
            Some(&columns[time_at]),
            format!(
                "a time not after the one before it ({} s, then {} s)",
                time_s[i - 1],
                time_s[i]
            ),
        ));
    }
    ThrustRecord::new(name, time_s, thrust_n).map_err(|e| library(&e, err))
}

fn names(quantity: &str, units: &[(&str, f64)]) -> String {
    units
        .iter()
        .map(|(u, _)| format!("`{quantity}_{u}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests;
