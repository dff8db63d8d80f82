//! The README's ```` ```console ```` blocks, run: each `$ hydrostage ARGS` line is run with the
//! binary under test, from the repository's root, and what it prints to stdout must be the
//! lines under it, up to the next `$` line or the end of the block.
//!
//! The rules, so that a block stays what a user sees:
//! - a line that is only `...` stands for any number of lines (none included), and `[..]`
//!   inside a line for any text;
//! - wall times are the machine's: a number and a unit of time before `wall` (`(7 flights in
//!   7.6 ms wall, 2 threads)`) are replaced by `[time]` in the block and in the output alike,
//!   so the README keeps real figures;
//! - the thread count is the README's: the commands run with `RAYON_NUM_THREADS=2`;
//! - a command must succeed, with nothing on stderr;
//! - ```` ```console,ignore ```` marks a block too slow to run here, shown but not run: the
//!   10 000-flight Monte Carlo (`hydrostage montecarlo
//!   examples/chang-weng-table1-uncertainty.toml --samples 10000 --seed 1`, 15 s of CPU with
//!   the paper's Euler step), alone.
//!
//! Every `$ hydrostage` line of the README must be in a `console` block, so that no command
//! escapes the test by its fence. A small harness of our own rather than trycmd: the README is
//! Markdown with prose between the blocks, and the rules above are a page of code.

use std::path::{Path, PathBuf};

use super::support::hydrostage;

/// A block: where it starts in the README, whether it is ignored, and its lines.
struct Block {
    line: usize,
    ignore: bool,
    lines: Vec<String>,
}

fn readme() -> (PathBuf, String) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("README.md")).unwrap();
    (root, text)
}

/// The ```` ```console ```` blocks of `text`.
fn console_blocks(text: &str) -> Vec<Block> {
    let mut blocks = Vec::new();
    let mut open: Option<Block> = None;
    let mut in_other_fence = false;
    for (i, line) in text.lines().enumerate() {
        let fence = line.trim_start().strip_prefix("```");
        match (&mut open, fence) {
            (Some(_), Some(_)) => blocks.push(open.take().unwrap()),
            (Some(b), None) => b.lines.push(line.to_owned()),
            (None, Some(info)) if !in_other_fence => {
                let info = info.trim();
                if info == "console" || info == "console,ignore" {
                    open = Some(Block {
                        line: i + 1,
                        ignore: info.ends_with(",ignore"),
                        lines: Vec::new(),
                    });
                } else {
                    in_other_fence = true;
                }
            }
            (None, Some(_)) => in_other_fence = false,
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "README.md ends inside a console block");
    blocks
}

/// `line` with every wall time (`7.6 ms wall`) written `[time] wall`.
fn redact(line: &str) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    let mut out: Vec<&str> = Vec::with_capacity(words.len());
    let mut i = 0;
    while i < words.len() {
        let is_time = i + 2 < words.len()
            && words[i].parse::<f64>().is_ok()
            && ["ns", "µs", "us", "ms", "s", "min"].contains(&words[i + 1])
            && words[i + 2].starts_with("wall");
        if is_time {
            out.push("[time]");
            i += 2;
        } else {
            out.push(words[i]);
            i += 1;
        }
    }
    out.join(" ")
}

/// Whether `actual` fits `pattern`, in which `[..]` stands for any text.
fn line_matches(pattern: &str, actual: &str) -> bool {
    let pieces: Vec<&str> = pattern.split("[..]").collect();
    if pieces.len() == 1 {
        return pattern == actual;
    }
    let (first, last) = (pieces[0], pieces[pieces.len() - 1]);
    if !actual.starts_with(first) || actual.len() < first.len() + last.len() {
        return false;
    }
    let mut rest = &actual[first.len()..];
    for piece in &pieces[1..pieces.len() - 1] {
        match rest.find(piece) {
            Some(at) => rest = &rest[at + piece.len()..],
            None => return false,
        }
    }
    rest.ends_with(last)
}

/// Whether the output lines `actual` fit the block's lines `expected` (both redacted and
/// without trailing white space), a line `...` standing for any number of lines.
fn lines_match(expected: &[String], actual: &[String]) -> bool {
    // fits[i][j]: expected[i..] fits actual[j..].
    let (n, m) = (expected.len(), actual.len());
    let mut fits = vec![vec![false; m + 1]; n + 1];
    fits[n][m] = true;
    for i in (0..n).rev() {
        for j in (0..=m).rev() {
            fits[i][j] = if expected[i].trim() == "..." {
                fits[i + 1][j] || (j < m && fits[i][j + 1])
            } else {
                j < m && line_matches(&expected[i], &actual[j]) && fits[i + 1][j + 1]
            };
        }
    }
    fits[0][0]
}

fn clean(lines: impl Iterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = lines.map(|l| redact(l.trim_end())).collect();
    while v.last().is_some_and(|l| l.is_empty()) {
        v.pop();
    }
    v
}

/// Runs `$ hydrostage ARGS` from `root` and returns stdout, or why it failed.
fn run_command(root: &Path, args: &[&str]) -> Result<String, String> {
    let out = hydrostage()
        .args(args)
        .current_dir(root)
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .map_err(|e| e.to_string())?;
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() || !stderr.is_empty() {
        return Err(format!("exit {:?}, stderr:\n{stderr}", out.status.code()));
    }
    Ok(stdout)
}

#[test]
fn readme_console_blocks_match_the_binary() {
    let (root, text) = readme();
    let blocks = console_blocks(&text);
    let mut failures = Vec::new();
    let mut commands = 0;
    for block in blocks.iter().filter(|b| !b.ignore) {
        let mut lines = block.lines.iter().enumerate().peekable();
        assert!(
            block.lines.first().is_some_and(|l| l.starts_with("$ ")),
            "README.md:{}: a console block starts with a `$ ` command",
            block.line
        );
        while let Some((k, command)) = lines.next() {
            let at = block.line + 1 + k;
            let args: Vec<&str> = command
                .strip_prefix("$ hydrostage")
                .unwrap_or_else(|| panic!("README.md:{at}: not a `$ hydrostage` command"))
                .split_whitespace()
                .collect();
            let mut expected = Vec::new();
            while let Some((_, l)) = lines.next_if(|(_, l)| !l.starts_with("$ ")) {
                expected.push(l.clone());
            }
            commands += 1;
            let expected = clean(expected.into_iter());
            match run_command(&root, &args) {
                Err(e) => failures.push(format!("README.md:{at}: {command}: {e}")),
                Ok(stdout) => {
                    let actual = clean(stdout.lines().map(str::to_owned));
                    if !lines_match(&expected, &actual) {
                        failures.push(format!(
                            "README.md:{at}: {command}\n--- the README (redacted)\n{}\n--- the \
                             binary (redacted)\n{}",
                            expected.join("\n"),
                            actual.join("\n")
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // Every `$ hydrostage` line of the README is a command of a console block.
    let in_blocks: usize = blocks
        .iter()
        .map(|b| b.lines.iter().filter(|l| l.starts_with("$ ")).count())
        .sum();
    let everywhere = text
        .lines()
        .filter(|l| l.starts_with("$ hydrostage"))
        .count();
    assert_eq!(
        in_blocks, everywhere,
        "a `$ hydrostage` line of README.md is outside a ```console block"
    );
    assert!(commands >= 5, "only {commands} commands run");
}

/// The matching rules themselves, on lines that must and must not fit.
#[test]
fn readme_blocks_match_by_their_rules() {
    let v = |lines: &[&str]| -> Vec<String> { clean(lines.iter().map(|l| (*l).to_owned())) };
    assert_eq!(
        redact("(7 flights in 7.6 ms wall, 2 threads)"),
        "(7 flights in [time] wall, 2 threads)"
    );
    assert_eq!(
        redact("apogee 78.60 m at t = 3.796 s"),
        "apogee 78.60 m at t = 3.796 s"
    );
    let block = v(&["a", "...", "(in 1.0 s wall)", "b [..] d"]);
    assert!(lines_match(&block, &v(&["a", "(in 0.3 ms wall)", "b c d"])));
    assert!(lines_match(
        &block,
        &v(&["a", "x", "y", "(in 2 s wall)", "b  d"])
    ));
    assert!(!lines_match(&block, &v(&["a", "(in 1.0 s wall)", "b c e"])));
    assert!(!lines_match(&block, &v(&["(in 1.0 s wall)", "b c d"])));
    assert!(!lines_match(
        &block,
        &v(&["a", "(in 1.0 s wall)", "b c d", "extra"])
    ));
    assert!(!lines_match(&v(&["78.60 m"]), &v(&["78.61 m"])));
    assert!(lines_match(&v(&["x", "..."]), &v(&["x"])));
    let text = "```console\n$ hydrostage a\nout\n```\n```text\n$ hydrostage b\n```\n\
                ```console,ignore\n$ hydrostage c\n```\n";
    let blocks = console_blocks(text);
    assert_eq!(blocks.len(), 2);
    assert_eq!((blocks[0].line, blocks[0].ignore), (1, false));
    assert_eq!(blocks[0].lines, ["$ hydrostage a", "out"]);
    assert!(blocks[1].ignore);
}
