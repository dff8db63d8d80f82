//! The shipped rocket files (`examples/`) with a few edits each: a value replaced by a valid or
//! a wild one, lines dropped, doubled, swapped or inserted, characters inserted or deleted,
//! the file cut short, or lines of another example spliced in.

use std::path::Path;

use proptest::prelude::*;
use proptest::sample::{select, Index};

use super::documents::{all_keys, any_line, valid, wild};

/// The text of every rocket file under `examples/`, in name order.
pub fn examples() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    paths.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    paths.sort();
    assert!(paths.len() >= 3, "examples/ holds {paths:?}");
    paths
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect()
}

/// One edit of a file's text. Positions are [`Index`]es, taken modulo the text's size when
/// the edit is made, so that every edit applies to any text.
#[derive(Debug, Clone)]
pub enum Edit {
    /// The value of the i-th `key = value` line becomes this TOML literal.
    ReplaceValue(Index, String),
    DeleteLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
    InsertLine(Index, String),
    DeleteChar(Index),
    InsertChar(Index, char),
    Truncate(Index),
    /// Lines `start..start + len` of example `from` inserted before line `at`.
    Splice {
        from: Index,
        start: Index,
        len: usize,
        at: Index,
    },
}

fn edit() -> BoxedStrategy<Edit> {
    let keys = all_keys();
    let literal = prop_oneof![
        1 => select(keys).prop_flat_map(valid),
        2 => wild(),
    ];
    let interesting = prop_oneof![
        select(vec![
            '[', ']', '=', '"', '\'', '#', '\n', ',', '{', '}', '.', '\\', '\0', '\u{feff}', 'é',
            ' ', '\t', '\r', '-', '_', 'e', '0', '9',
        ]),
        any::<char>(),
    ];
    prop_oneof![
        6 => (any::<Index>(), literal).prop_map(|(i, v)| Edit::ReplaceValue(i, v)),
        2 => any::<Index>().prop_map(Edit::DeleteLine),
        2 => any::<Index>().prop_map(Edit::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        2 => (any::<Index>(), any_line()).prop_map(|(i, l)| Edit::InsertLine(i, l)),
        2 => any::<Index>().prop_map(Edit::DeleteChar),
        2 => (any::<Index>(), interesting).prop_map(|(i, c)| Edit::InsertChar(i, c)),
        1 => any::<Index>().prop_map(Edit::Truncate),
        1 => (any::<Index>(), any::<Index>(), 1usize..12, any::<Index>())
            .prop_map(|(from, start, len, at)| Edit::Splice { from, start, len, at }),
    ]
    .boxed()
}

/// `text` with `edit` made; `all` are the examples (for splices).
fn apply(text: &str, edit: &Edit, all: &[String]) -> String {
    let mut lines: Vec<String> = text.split('\n').map(str::to_owned).collect();
    let char_at = |i: &Index| {
        let n = text.chars().count();
        let c = if n == 0 { 0 } else { i.index(n + 1) };
        text.char_indices().nth(c).map_or(text.len(), |(b, _)| b)
    };
    match edit {
        Edit::ReplaceValue(i, value) => {
            let assignments: Vec<usize> = (0..lines.len())
                .filter(|&n| {
                    let l = lines[n].trim_start();
                    !l.starts_with('[') && !l.starts_with('#') && l.contains('=')
                })
                .collect();
            if assignments.is_empty() {
                return text.to_owned();
            }
            let n = assignments[i.index(assignments.len())];
            let line = &lines[n];
            let (key, _) = line.split_once('=').unwrap_or((line, ""));
            lines[n] = format!("{key}= {value}");
        }
        Edit::DeleteLine(i) => {
            let n = i.index(lines.len());
            lines.remove(n);
        }
        Edit::DuplicateLine(i) => {
            let n = i.index(lines.len());
            let l = lines[n].clone();
            lines.insert(n, l);
        }
        Edit::SwapLines(a, b) => {
            let (a, b) = (a.index(lines.len()), b.index(lines.len()));
            lines.swap(a, b);
        }
        Edit::InsertLine(i, line) => {
            let n = i.index(lines.len() + 1);
            lines.insert(n, line.clone());
        }
        Edit::DeleteChar(i) => {
            let mut t = text.to_owned();
            let at = char_at(i);
            if at < t.len() {
                t.remove(at);
            }
            return t;
        }
        Edit::InsertChar(i, c) => {
            let mut t = text.to_owned();
            t.insert(char_at(i), *c);
            return t;
        }
        Edit::Truncate(i) => return text[..char_at(i)].to_owned(),
        Edit::Splice {
            from,
            start,
            len,
            at,
        } => {
            let other: Vec<&str> = all[from.index(all.len())].split('\n').collect();
            let s = start.index(other.len());
            let piece: Vec<String> = other[s..(s + len).min(other.len())]
                .iter()
                .map(|l| (*l).to_owned())
                .collect();
            let at = at.index(lines.len() + 1);
            lines.splice(at..at, piece);
        }
    }
    lines.join("\n")
}

/// An example with 1 to 8 edits.
pub fn mutated_example(all: Vec<String>) -> BoxedStrategy<String> {
    let n = all.len();
    (0..n, proptest::collection::vec(edit(), 1..=8))
        .prop_map(move |(which, edits)| {
            edits
                .iter()
                .fold(all[which].clone(), |text, e| apply(&text, e, &all))
        })
        .boxed()
}
