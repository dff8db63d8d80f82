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

/// `v` as messages show a number: as Rust writes it (`0.5`, `-26.85`, `810400`), but with an
/// exponent below 1e-7 and from 1e21 in magnitude (`1e-300`, `1.5e21`), where JavaScript
/// switches too: Rust would write every digit, hundreds of them.
pub(crate) fn number(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-7..1e21).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// Words (runs without white space) longer than this many characters are cut in messages.
const LONGEST_WORD: usize = 120;

/// Stretches of text between two quote marks (`"` or `` ` ``) longer than this many
/// characters lose their middle: a quoted value of many short words, or toml's excerpt of a
/// long line (its `^` marker stands under the column, after as many spaces), is as
/// unreadable as one long word. The longest stretch the messages write themselves, in the
/// list of distributions, is about 190 characters.
const LONGEST_STRETCH: usize = 240;

/// What a stretch too long keeps at each end: the start of a value and its end (where toml
/// writes what broke, under the marker).
const STRETCH_KEPT: usize = 100;

/// Messages longer than this many characters once their long words and stretches are cut
/// (many quoted values, each short) lose their middle too.
const LONGEST_MESSAGE: usize = 900;

/// What a message longer than [`LONGEST_MESSAGE`] keeps: its start, which names the value,
/// and its end, where the messages say what is expected (the longest such end, the list of
/// `[[stage]]`'s keys, is about 300 characters).
const KEPT_START: usize = 450;
const KEPT_END: usize = 400;

/// `text` made readable: every stretch between quote marks longer than [`LONGEST_STRETCH`]
/// characters cut to its two ends and the count of what was left out; every word longer than
/// [`LONGEST_WORD`] characters cut to its first 60 and the count of the rest; and the whole,
/// if it is still longer than [`LONGEST_MESSAGE`], cut to its two ends. A key or a
/// value quoted from the file may be megabytes long, and an error message must stay
/// readable. Text within the limits comes back as it is.
pub(crate) fn readable(text: String) -> String {
    // Stretches first: cutting a long word first could take a quote mark with it.
    let text = cut_long_words(cut_long_stretches(text));
    cut_middle(&text, LONGEST_MESSAGE, KEPT_START, KEPT_END).unwrap_or(text)
}

/// `text` without its middle when it is longer than `longest` characters: its first `start`
/// and last `end` characters around the count of those left out.
fn cut_middle(text: &str, longest: usize, start: usize, end: usize) -> Option<String> {
    let n = text.chars().count();
    if n <= longest {
        return None;
    }
    let head: String = text.chars().take(start).collect();
    let tail: String = text.chars().skip(n - end).collect();
    Some(format!(
        "{head} … ({} characters left out) … {tail}",
        n - start - end
    ))
}

/// `text` with every stretch between quote marks longer than [`LONGEST_STRETCH`] characters
/// cut to its two ends ([`cut_middle`]).
fn cut_long_stretches(text: String) -> String {
    let quote = |c: char| c == '"' || c == '`';
    if text
        .split(quote)
        .all(|s| s.chars().count() <= LONGEST_STRETCH)
    {
        return text;
    }
    let mut out = String::with_capacity(4 * LONGEST_STRETCH);
    // Each piece is a stretch and the quote mark that ends it (the last may have none).
    for piece in text.split_inclusive(quote) {
        let (stretch, mark) = match piece.char_indices().last() {
            Some((i, c)) if quote(c) => piece.split_at(i),
            _ => (piece, ""),
        };
        match cut_middle(stretch, LONGEST_STRETCH, STRETCH_KEPT, STRETCH_KEPT) {
            Some(cut) => out.push_str(&cut),
            None => out.push_str(stretch),
        }
        out.push_str(mark);
    }
    out
}

/// `text` with every word longer than [`LONGEST_WORD`] characters cut to its first 60 and
/// the count of the rest.
fn cut_long_words(text: String) -> String {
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
                // A sub-table of the last item of an array of tables (`[stage.parachute]`
                // after the second `[[stage]]`) is that item's: `stage.2.parachute`.
                let name = unquote(name.0);
                let item = counts.iter().find_map(|(k, n)| {
                    name.strip_prefix(k.as_str())
                        .and_then(|rest| rest.strip_prefix('.'))
                        .map(|rest| format!("{k}.{n}.{rest}"))
                });
                table = Some(item.unwrap_or(name));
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

/// `"name"` or ` name ` as `name`; the empty key, `""` or `''`, as `""`, so that it still
/// names something.
fn unquote(key: &str) -> String {
    let written = key.trim();
    let name = written.trim_matches(|c| c == '"' || c == '\'');
    if name.is_empty() && written.len() >= 2 {
        "\"\"".to_owned()
    } else {
        name.to_owned()
    }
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
        let chute = "[[stage]]\n[stage.parachute]\nc = 1\n[[stage]]\n[stage.parachute]\nd = 2\n\
                     [stage_x]\ne = 3\n";
        let chutes = Source {
            name: "f.toml",
            text: chute,
            syntax: Syntax::Toml,
        };
        let key = |needle: &str| chutes.key_at(chute.find(needle).unwrap());
        assert_eq!(key("c =").as_deref(), Some("stage.1.parachute.c"));
        assert_eq!(key("d =").as_deref(), Some("stage.2.parachute.d"));
        assert_eq!(key("e =").as_deref(), Some("stage_x.e"));
        let empty = Source {
            name: "f.toml",
            text: "[[stage]]\n\"\" = 1\n = 2\n",
            syntax: Syntax::Toml,
        };
        assert_eq!(empty.key_at(10).as_deref(), Some("stage.1.\"\""));
        assert_eq!(empty.key_at(17).as_deref(), Some("stage.1"));
        let empty_table = Source {
            name: "f.toml",
            text: "[\"\"]\na = 1\n",
            syntax: Syntax::Toml,
        };
        assert_eq!(empty_table.key_at(0).as_deref(), Some("\"\""));
        assert_eq!(empty_table.key_at(6).as_deref(), Some("\"\".a"));
        assert_eq!(
            src.position(at("b =")),
            Some(Position { line: 7, column: 2 })
        );
        let e = src.error("stage.2.b", Some(at("b =")..at("b =") + 1), "bad");
        assert_eq!(e.to_string(), "f.toml:7:2: stage.2.b: bad");
        assert_eq!(src.bare("oops").to_string(), "f.toml: oops");
    }

    #[test]
    fn numbers_show_an_exponent_only_when_very_large_or_small() {
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(-26.85), "-26.85");
        assert_eq!(number(810_400.0), "810400");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-4.9e-6), "-0.0000049");
        assert_eq!(number(1e20), "100000000000000000000");
        assert_eq!(number(1e-300), "1e-300");
        assert_eq!(number(-1.5e21), "-1.5e21");
        assert_eq!(number(f64::MAX), "1.7976931348623157e308");
        assert_eq!(number(f64::NEG_INFINITY), "-inf");
        assert_eq!(number(f64::NAN), "NaN");
    }

    #[test]
    fn long_messages_keep_their_start_and_end() {
        let short = "\"1 a\": unknown unit `a`; expected a pressure".to_owned();
        assert_eq!(readable(short.clone()), short);
        // A long word: cut to its start, as a stretch is to its two ends.
        let long_word = format!("`{}`: unknown unit", "x".repeat(200));
        let cut = readable(long_word);
        assert!(
            cut.starts_with(&format!("`{}… (143 more characters)", "x".repeat(59))),
            "{cut}"
        );
        assert!(cut.ends_with(" unknown unit"), "{cut}");
        let long_stretch = format!("\"{}\": unknown unit", "x".repeat(500));
        let cut = readable(long_stretch);
        let x100 = "x".repeat(100);
        let expected = format!("\"{x100} … (300 characters left out) … {x100}\": unknown unit");
        assert_eq!(cut, expected);
        // A quoted value of many short words, twice: each copy loses its middle, and the
        // message keeps what lies between and after them.
        let value = format!("1{}", " a".repeat(5_000));
        let many = format!("\"{value}\": unknown unit `{value}`; expected a pressure");
        let cut = readable(many);
        assert!(cut.chars().count() < 600, "{cut}");
        let left_out = value.chars().count() - 2 * STRETCH_KEPT;
        let stretch_cut = format!(" … ({left_out} characters left out) … ");
        assert_eq!(cut.matches(&stretch_cut).count(), 2, "{cut}");
        assert!(cut.starts_with("\"1 a a a"), "{cut}");
        assert!(cut.contains(" a\": unknown unit `1 a a"), "{cut}");
        assert!(cut.ends_with(" a`; expected a pressure"), "{cut}");
        // Many short quoted values: the whole message loses its middle.
        let quoted = "\"a\" ".repeat(1_000);
        let n = quoted.chars().count();
        let cut = readable(quoted);
        let whole_cut = format!(" … ({} characters left out) … ", n - KEPT_START - KEPT_END);
        assert!(cut.contains(&whole_cut), "{cut}");
        assert_eq!(
            cut.chars().count(),
            KEPT_START + KEPT_END + whole_cut.chars().count()
        );
        // Cut by characters, not bytes.
        let wide = "é ".repeat(1_000);
        assert_eq!(readable(wide).chars().filter(|&c| c == 'é').count(), 100);
    }
}
