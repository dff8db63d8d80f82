//! `hydrostage merge PART...`: the partial results of every shard of one sweep or Monte
//! Carlo (each shard's `--shard K/N --format json`) put back together into what the study
//! run whole prints with `--format json`, byte for byte; and the whole sweep's `--csv`, or
//! the whole Monte Carlo's `--samples-csv` from the shards' own.
//!
//! The parts must be every shard of one study once: the same kind, rocket (as resolved,
//! overrides included) and definition ([`Study`]), and what the library checks (N, the
//! seed, the samples, each shard once: `hydrostage::studies::MergeError`).

use std::fs::File;
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use hydrostage::studies::{Figure, MonteCarloPartial, Shard, SweepResult, SweepRow};
use hydrostage_config::partial::{same_study, Study};
use serde_json::Value;

use super::montecarlo::{self, place, Placing};
use super::sweep::{self, Written, WrittenRows};
use crate::output::atomic::{refuse_inputs, write_atomically};

/// Merge the partial results of every shard of a sweep or a Monte Carlo.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Every shard's `--format json` output (`--shard K/N` of `hydrostage sweep` or
    /// `hydrostage montecarlo`), in any order; for `--samples-csv`, also every shard's
    /// `--samples-csv` file (a PART whose name ends in .csv).
    #[arg(required = true, value_name = "PART")]
    pub parts: Vec<PathBuf>,
    /// Write the whole sweep's CSV (what `hydrostage sweep --csv` writes) to this file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the whole Monte Carlo's samples CSV (what `hydrostage montecarlo
    /// --samples-csv` writes) to this file, from the shards' .csv PARTs.
    #[arg(long, value_name = "FILE")]
    pub samples_csv: Option<PathBuf>,
}

/// One part as read: its file and its JSON.
struct Part {
    path: PathBuf,
    json: Value,
}

impl Part {
    fn name(&self) -> String {
        self.path.display().to_string()
    }

    /// The value at `key` of the part's `partial` object, read as `T`.
    fn partial<T: serde::de::DeserializeOwned>(&self, key: &str) -> Result<T> {
        let v = self.json["partial"]
            .get(key)
            .cloned()
            .unwrap_or(Value::Null);
        serde_json::from_value(v).map_err(|e| anyhow!("{}: partial.{key}: {e}", self.name()))
    }
}

/// Runs the command.
///
/// # Errors
/// A part that cannot be read or is not a shard's partial result, parts of different
/// studies or not every shard once, a samples CSV that does not fit the run, or an output
/// that cannot be written.
pub fn run(args: &MergeArgs, stdout: &mut dyn Write) -> Result<()> {
    let inputs: Vec<Option<&Path>> = args.parts.iter().map(|p| Some(p.as_path())).collect();
    refuse_inputs(
        &[
            ("--csv", args.csv.as_deref()),
            ("--samples-csv", args.samples_csv.as_deref()),
        ],
        &inputs,
    )?;
    let is_csv = |p: &PathBuf| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let (csvs, jsons): (Vec<&PathBuf>, Vec<&PathBuf>) = args.parts.iter().partition(|p| is_csv(p));
    match (args.samples_csv.is_some(), csvs.is_empty()) {
        (true, true) => bail!(
            "--samples-csv needs every shard's --samples-csv file among the PARTs (files \
             ending in .csv)"
        ),
        (false, false) => bail!(
            "{} is a CSV file: give --samples-csv FILE to merge the shards' samples CSV files",
            csvs[0].display()
        ),
        _ => {}
    }
    let mut parts = Vec::with_capacity(jsons.len());
    for path in jsons {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let json: Value = serde_json::from_str(&text)
            .map_err(|e| anyhow!("{}: not JSON: {e}", path.display()))?;
        if !json.get("partial").is_some_and(Value::is_object) {
            bail!(
                "{} is not a shard's partial result: it has no `partial` object (write one \
                 with `hydrostage sweep|montecarlo ... --shard K/N --format json`)",
                path.display()
            );
        }
        parts.push(Part {
            path: path.clone(),
            json,
        });
    }
    if parts.is_empty() {
        bail!("no shard's --format json output among the PARTs: nothing to merge");
    }
    let studies = parts
        .iter()
        .map(|p| p.partial::<Study>("study"))
        .collect::<Result<Vec<_>>>()?;
    let name = |i: usize| parts[i].name();
    same_study(&studies.iter().collect::<Vec<_>>(), &name).map_err(|e| anyhow!(e))?;
    let out = match studies[0].kind.as_str() {
        "sweep" => {
            if args.samples_csv.is_some() {
                bail!("--samples-csv is for a Monte Carlo's samples; these parts are of a sweep (--csv writes its rows)");
            }
            let merged = merge_sweep(&parts)?;
            if let Some(path) = &args.csv {
                write_atomically(path, |w| sweep::write_csv(&merged, w))
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            sweep::json(&merged)
        }
        "montecarlo" => {
            if args.csv.is_some() {
                bail!(
                    "--csv is for a sweep's rows; these parts are of a Monte Carlo (--samples-csv \
                     merges its shards' samples CSV files)"
                );
            }
            let (out, samples, header) = merge_monte_carlo(&parts)?;
            if let Some(path) = &args.samples_csv {
                write_atomically(path, |w| merge_samples(&csvs, samples, &header, w))
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            out
        }
        other => bail!(
            "{}: partial.study.kind: `{other}` is not a study that merges (sweep, montecarlo)",
            parts[0].name()
        ),
    };
    serde_json::to_writer_pretty(&mut *stdout, &out)?;
    writeln!(stdout)?;
    Ok(())
}

/// The sweep's rows from every part, merged.
fn merge_sweep(parts: &[Part]) -> Result<WrittenRows> {
    let mut results = Vec::with_capacity(parts.len());
    for part in parts {
        let field = |key: &str| -> Result<&Value> {
            part.json
                .get(key)
                .ok_or_else(|| anyhow!("{}: no `{key}`: not a sweep's JSON", part.name()))
        };
        let columns: Vec<String> = serde_json::from_value(field("parameters")?.clone())
            .map_err(|e| anyhow!("{}: parameters: {e}", part.name()))?;
        let shape: Vec<usize> = serde_json::from_value(field("shape")?.clone())
            .map_err(|e| anyhow!("{}: shape: {e}", part.name()))?;
        let shard: Shard = part.partial("shard")?;
        let start = shard.range(shape.iter().product()).start;
        let Some(rows) = field("rows")?.as_array() else {
            bail!("{}: rows: not a list", part.name());
        };
        let rows = rows
            .iter()
            .enumerate()
            .map(|(i, row)| {
                read_row(row, &columns)
                    .map(|(values, outcome)| SweepRow {
                        index: start + i,
                        coordinates: Vec::new(),
                        values,
                        outcome,
                    })
                    .map_err(|e| anyhow!("{}: rows[{i}]: {e}", part.name()))
            })
            .collect::<Result<Vec<_>>>()?;
        results.push(SweepResult {
            columns,
            shape,
            rows,
            shard,
        });
    }
    SweepResult::merge(results).map_err(|e| anyhow!(e.describe(&|i| parts[i].name())))
}

/// One row of a sweep's JSON: the columns' values, and the figures and warnings or the
/// error.
fn read_row(row: &Value, columns: &[String]) -> Result<(Vec<f64>, Result<Written, String>)> {
    let values = columns
        .iter()
        .map(|c| {
            row.get(c)
                .and_then(Value::as_f64)
                .ok_or_else(|| anyhow!("`{c}` is not a number"))
        })
        .collect::<Result<Vec<_>>>()?;
    if let Some(e) = row.get("error") {
        let e = e.as_str().ok_or_else(|| anyhow!("`error` is not text"))?;
        return Ok((values, Err(e.to_owned())));
    }
    let figures = Figure::ALL
        .iter()
        .map(|f| match row.get(f.name()) {
            Some(Value::Null) => Ok(None),
            Some(v) => v
                .as_f64()
                .map(Some)
                .ok_or_else(|| anyhow!("`{}` is not a number", f.name())),
            None => Err(anyhow!("no `{}`", f.name())),
        })
        .collect::<Result<Vec<_>>>()?;
    let warnings: Vec<String> = row
        .get("warnings")
        .cloned()
        .map(serde_json::from_value)
        .ok_or_else(|| anyhow!("neither `warnings` nor `error`"))?
        .map_err(|e| anyhow!("warnings: {e}"))?;
    Ok((values, Ok(Written { figures, warnings })))
}

/// The Monte Carlo's JSON from every part, its number of samples and its samples CSV's
/// header.
fn merge_monte_carlo(parts: &[Part]) -> Result<(sweep::Ordered, usize, Vec<String>)> {
    let mut results = Vec::with_capacity(parts.len());
    let mut placing: Option<Placing> = None;
    for (i, part) in parts.iter().enumerate() {
        results.push(part.partial::<MonteCarloPartial>("result")?);
        let p: Option<Placing> = part.partial("measured")?;
        let (this, first) = (p.map(|p| p.measured), placing.map(|p| p.measured));
        if i > 0 && this != first {
            let say = |m: Option<montecarlo::Measured>| {
                m.map_or("none".into(), |m| {
                    format!("{} ± {} m", m.apogee_m, m.spread_m)
                })
            };
            bail!(
                "{} and {} are parts of different studies: measured apogee {} in {}, {} in {}",
                part.name(),
                parts[0].name(),
                say(this),
                part.name(),
                say(first),
                parts[0].name()
            );
        }
        placing = match (placing, p) {
            (None, p) => p,
            (Some(a), Some(b)) => Some(Placing {
                below: a.below + b.below,
                ties: a.ties + b.ties,
                within: a.within + b.within,
                ..a
            }),
            (Some(a), None) => Some(a),
        };
    }
    let merged =
        MonteCarloPartial::merge(results).map_err(|e| anyhow!(e.describe(&|i| parts[i].name())))?;
    let placed = placing.map(|p| place(&p, merged.succeeded));
    let header = montecarlo::samples_header(&merged.columns, &merged.branches());
    Ok((montecarlo::json(&merged, placed), merged.samples, header))
}

/// Copies the rows of the shards' samples CSV files into `out`, in sample order, after
/// checking that each has the run's header and that together they hold samples 0 to
/// `samples − 1` once each, in order.
fn merge_samples(
    files: &[&PathBuf],
    samples: usize,
    header: &[String],
    out: &mut dyn Write,
) -> Result<()> {
    let open = |path: &Path| -> Result<csv::Reader<BufReader<File>>> {
        let f = File::open(path).with_context(|| format!("reading {}", path.display()))?;
        let mut r = csv::Reader::from_reader(BufReader::new(f));
        let head: Vec<String> = r
            .headers()
            .with_context(|| format!("reading {}", path.display()))?
            .iter()
            .map(str::to_owned)
            .collect();
        if head != header {
            bail!(
                "{}: its header is not this run's samples CSV header ({})",
                path.display(),
                header.join(",")
            );
        }
        Ok(r)
    };
    let index = |path: &Path, record: &csv::ByteRecord| -> Result<usize> {
        record
            .get(0)
            .and_then(|b| std::str::from_utf8(b).ok())
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| anyhow!("{}: a row whose sample is not an index", path.display()))
    };
    // First pass: each file's first sample (files without rows hold nothing).
    let mut order = Vec::with_capacity(files.len());
    for &path in files {
        let mut record = csv::ByteRecord::new();
        if open(path)?.read_byte_record(&mut record)? {
            order.push((index(path, &record)?, path));
        }
    }
    order.sort();
    let mut w = csv::Writer::from_writer(out);
    w.write_record(header)?;
    let mut next = 0usize;
    for (_, path) in order {
        let mut r = open(path)?;
        let mut record = csv::ByteRecord::new();
        while r.read_byte_record(&mut record)? {
            let i = index(path, &record)?;
            if i != next {
                bail!(
                    "{}: sample {i} where sample {next} was due: the samples CSV files must be \
                     every shard's once (samples 0..{samples} of this run in all)",
                    path.display()
                );
            }
            w.write_byte_record(&record)?;
            next += 1;
        }
    }
    if next != samples {
        bail!(
            "the samples CSV files hold samples 0..{next}, but the run has {samples}: a shard's \
             file is missing"
        );
    }
    w.flush()?;
    Ok(())
}
