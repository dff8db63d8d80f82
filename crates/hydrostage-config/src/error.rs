//! The error of a rocket file: which file, which key, where, and what is accepted.

use std::fmt;
use std::ops::Range;

/// A line and column in a rocket file, both counted from 1 (columns in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, in characters.
    pub column: usize,
}

/// A rocket file that cannot be read, parsed or accepted.
///
/// Displays as `file:line:column: key: message` (the position and key when known), e.g.
/// `rocket.toml:14:11: stage.1.dry_mass: "3 L": `L` is a unit of volume; expected a mass: ...`.
#[derive(Debug, Clone, PartialEq)]
pub struct RocketFileError {
    /// The file name as given to [`parse`](super::parse) or [`load`](super::load).
    pub file: String,
    /// The dotted key the error is about, e.g. `stage.2.nozzle_area` (stages numbered from
    /// 1 at the bottom); `None` for syntax and I/O errors.
    pub key: Option<String>,
    /// Where in the file, when known.
    pub position: Option<Position>,
    /// What is wrong and what is accepted.
    pub message: String,
}

impl fmt::Display for RocketFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(p) = self.position {
            write!(f, ":{}:{}", p.line, p.column)?;
        }
        write!(f, ": ")?;
        if let Some(key) = &self.key {
            write!(f, "{key}: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for RocketFileError {}

/// Words (runs without white space) longer than this many characters are cut in messages.
const LONGEST_WORD: usize = 120;

/// `text` with every word longer than [`LONGEST_WORD`] characters cut to its first 60 and
/// the count of the rest: a key or a value quoted from the file may be megabytes long, and
/// an error message must stay readable. Text without such a word comes back as it is.
pub(crate) fn readable(text: String) -> String {
    if text
        .split_whitespace()
        .all(|w| w.chars().count() <= LONGEST_WORD)
    {
        return text;
    }
    let mut out = String::with_capacity(4 * LONGEST_WORD);
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let n = word.chars().count();
        if n > LONGEST_WORD {
            out.extend(word.chars().take(60));
            out.push_str(&format!("… ({} more characters)", n - 60));
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_whitespace() {
            flush(&mut word, &mut out);
            out.push(c);
        } else {
            word.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// What a rocket is written in: the rocket file's TOML, or the same schema as JSON (the web
/// API, Python's dicts). Messages that name the format's own shapes (`[[stage]]` tables or
/// an array of objects) are worded in the one the rocket came in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Syntax {
    /// A rocket file; values have positions in its text.
    Toml,
    /// A JSON value; values have no position worth giving (the caller's text, if any, is
    /// not ours).
    Json,
}

impl Syntax {
    /// `toml` for a rocket file, `json` for a JSON rocket.
    pub fn pick<T>(self, toml: T, json: T) -> T {
        match self {
            Self::Toml => toml,
            Self::Json => json,
        }
    }
}

/// The text being parsed and its name: makes errors with positions.
#[derive(Clone, Copy)]
pub(super) struct Source<'a> {
    pub name: &'a str,
    pub text: &'a str,
    pub syntax: Syntax,
}

impl Source<'_> {
    /// An error about `key`, at `span` of the text when known (a JSON rocket's errors have
    /// no position).
    pub fn error(
        &self,
        key: impl Into<String>,
        span: Option<Range<usize>>,
        message: impl Into<String>,
    ) -> RocketFileError {
        RocketFileError {
            file: self.name.to_owned(),
            key: Some(readable(key.into())),
            position: match self.syntax {
                Syntax::Toml => span.and_then(|s| self.position(s.start)),
                Syntax::Json => None,
            },
            message: readable(message.into()),
        }
    }

    /// An error that is about no key (syntax, I/O).
    pub fn bare(&self, message: impl Into<String>) -> RocketFileError {
        RocketFileError {
            file: self.name.to_owned(),
            key: None,
            position: None,
            message: readable(message.into()),
        }
    }

    /// The line and column of byte `offset`.
    pub fn position(&self, offset: usize) -> Option<Position> {
        let before = self.text.get(..offset)?;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Some(Position {
            line: before.matches('\n').count() + 1,
            column: before[line_start..].chars().count() + 1,
        })
    }

    /// A best-effort dotted key for the line holding byte `offset`: the `key` of a
    /// `key = value` line inside the last table header above it (`[[stage]]` headers counted
    /// from 1), or the header itself. Used for toml's own errors, which carry only a span.
    pub fn key_at(&self, offset: usize) -> Option<String> {
        let before = self.text.get(..offset)?;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.text[line_start..]
            .find('\n')
            .map_or(self.text.len(), |i| line_start + i);
        let line = self.text[line_start..line_end].trim();
        let mut table: Option<String> = None;
        let mut counts: Vec<(String, usize)> = Vec::new();
        for header in self.text[..line_end].lines().map(str::trim) {
            if let Some(name) = header.strip_prefix("[[").and_then(|h| h.split_once("]]")) {
                let name = unquote(name.0);
                let n = match counts.iter_mut().find(|(k, _)| *k == name) {
                    Some((_, n)) => {
                        *n += 1;
                        *n
                    }
                    None => {
                        counts.push((name.clone(), 1));
                        1
                    }
                };
                table = Some(format!("{name}.{n}"));
            } else if let Some(name) = header.strip_prefix('[').and_then(|h| h.split_once(']')) {
                table = Some(unquote(name.0));
            }
        }
        if line.starts_with('[') {
            return table;
        }
        let key = unquote(line.split_once('=')?.0);
        if key.is_empty() {
            return table;
        }
        Some(match table {
            Some(t) => format!("{t}.{key}"),
            None => key,
        })
    }
}

/// `"name"` or ` name ` as `name`.
fn unquote(key: &str) -> String {
    key.trim()
        .trim_matches(|c| c == '"' || c == '\'')
        .to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_keys_from_offsets() {
        let text = "name = \"x\"\n[environment]\ngravity = 9.81\n[[stage]]\na = 1\n\
                    [[stage]]\n b = 2\n[check_valve]\n";
        let src = Source {
            name: "f.toml",
            text,
            syntax: Syntax::Toml,
        };
        let at = |needle: &str| text.find(needle).unwrap();
        assert_eq!(src.key_at(at("\"x\"")).as_deref(), Some("name"));
        assert_eq!(
            src.key_at(at("9.81")).as_deref(),
            Some("environment.gravity")
        );
        assert_eq!(src.key_at(at("a =")).as_deref(), Some("stage.1.a"));
        assert_eq!(src.key_at(at("b =")).as_deref(), Some("stage.2.b"));
        assert_eq!(src.key_at(at("[check")).as_deref(), Some("check_valve"));
        assert_eq!(src.key_at(text.len() + 5), None);
        assert_eq!(
            src.position(at("b =")),
            Some(Position { line: 7, column: 2 })
        );
        let e = src.error("stage.2.b", Some(at("b =")..at("b =") + 1), "bad");
        assert_eq!(e.to_string(), "f.toml:7:2: stage.2.b: bad");
        assert_eq!(src.bare("oops").to_string(), "f.toml: oops");
    }
}
