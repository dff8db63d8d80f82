//! Output files are written whole or not at all: to a temporary file `.NAME.PID.tmp` beside
//! the target, then renamed over it.
//!
//! A regular file (or a missing one) is replaced that way. A symlink is followed, so the
//! file it points to is replaced and the link kept. A FIFO, character device or other
//! special file (`--csv /dev/null`) is written straight through, with no temporary file.
//! SIGINT and SIGTERM remove the temporary files being written before the process ends, and
//! the first write into a folder removes stale temporary files of our pattern whose process
//! is gone.

use std::collections::HashSet;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

use anyhow::{bail, Context, Result};

/// The temporary files being written now: the signal thread removes them.
static IN_PROGRESS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// The folders already swept of stale temporary files by this process.
static SWEPT: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

/// Symlinks followed before giving up, as the system does (ELOOP).
const MAX_LINKS: usize = 40;

/// Writes `path` by calling `fill` on a buffered writer to a temporary file in the same
/// folder, then renaming it into place. On any error the temporary file is removed and
/// `path` is left as it was. A symlink is followed to the file it names; a special file is
/// written straight through (see the module's description).
///
/// # Errors
/// The folder cannot be written, `path` is a folder, `fill` fails, or the rename fails.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    let target = resolve_links(path)?;
    match fs::metadata(&target) {
        Ok(meta) if meta.is_dir() => bail!("{} is a folder, not a file", path.display()),
        Ok(meta) if !meta.is_file() => return write_through(&target, fill),
        _ => {}
    }
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    sweep_once(&dir);
    install_signal_cleanup();
    let tmp = temporary_path(&target);
    let result = (|| -> Result<()> {
        let file = create_tracked(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w
            .into_inner()
            .map_err(|e| io::Error::new(e.error().kind(), e.error().to_string()))
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        file.sync_all()
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        fs::rename(&tmp, &target).with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        // Best effort: the error that matters is the one we return.
        let _ = fs::remove_file(&tmp);
    }
    untrack(&tmp);
    result
}

/// Writes a FIFO or device in place: it cannot be renamed over, and what reads it (or the
/// device) sees the bytes as they come.
fn write_through(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let file = fs::OpenOptions::new()
        .write(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    let mut w = BufWriter::new(file);
    fill(&mut w)?;
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// `path`, or the file its chain of symlinks ends at (which need not exist yet).
fn resolve_links(path: &Path) -> Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = fs::read_link(&current)
                    .with_context(|| format!("cannot read the link {}", current.display()))?;
                current = match current.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    bail!("{}: too many levels of symlinks", path.display())
}

/// The lock on the temporary files in progress; a panic elsewhere does not make it useless.
fn in_progress() -> MutexGuard<'static, Vec<PathBuf>> {
    IN_PROGRESS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Creates `tmp` and records it, under one lock: the signal thread holds that lock while it
/// removes the files and ends the process, so no temporary file is created after it looked.
fn create_tracked(tmp: &Path) -> Result<fs::File> {
    let mut list = in_progress();
    let file = fs::File::create(tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
    list.push(tmp.to_path_buf());
    Ok(file)
}

fn untrack(tmp: &Path) {
    in_progress().retain(|p| p != tmp);
}

/// Starts, once, a thread that waits for SIGINT or SIGTERM, removes the temporary files in
/// progress and then ends the process as the signal's default action would.
#[cfg(unix)]
fn install_signal_cleanup() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    use signal_hook::iterator::Signals;
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        // Without the handler the signals keep their default action: outputs are still
        // whole or absent, only a temporary file may remain (and is swept later).
        let Ok(mut signals) = Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("output-cleanup".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    let list = in_progress();
                    for tmp in list.iter() {
                        let _ = fs::remove_file(tmp);
                    }
                    // Ends the process with the lock held, so no new temporary file starts.
                    let _ = signal_hook::low_level::emulate_default_handler(signal);
                    std::process::exit(128 + signal);
                }
            });
    });
}

#[cfg(not(unix))]
fn install_signal_cleanup() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {});
}

/// Removes, once per folder and process, the temporary files `.NAME.PID.tmp` in `dir` whose
/// process is no longer running: what a killed run left. Nothing else is touched.
fn sweep_once(dir: &Path) {
    let key = fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    {
        let mut swept = SWEPT
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if !swept.get_or_insert_with(HashSet::new).insert(key) {
            return;
        }
    }
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let me = std::process::id();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temporary_pid) else {
            continue;
        };
        // Only regular files: never a folder or a link someone named like ours.
        let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if is_file && pid != me && process_is_gone(pid) {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// The PID in a name of our temporary pattern `.NAME.PID.tmp` (NAME not empty), or `None`.
fn temporary_pid(name: &str) -> Option<u32> {
    let stem = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (base, pid) = stem.rsplit_once('.')?;
    if base.is_empty() || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok().filter(|&p| p > 0)
}

/// Whether no process `pid` runs now. When that cannot be told, the file is kept.
fn process_is_gone(pid: u32) -> bool {
    let proc_root = Path::new("/proc/self");
    if proc_root.exists() {
        return !Path::new("/proc").join(pid.to_string()).exists();
    }
    #[cfg(unix)]
    {
        // `kill -0` succeeds when the process exists (ours or another user's, EPERM aside).
        std::process::Command::new("kill")
            .args(["-0", &pid.to_string()])
            .stderr(std::process::Stdio::null())
            .status()
            .map(|s| !s.success())
            .unwrap_or(false)
    }
    #[cfg(not(unix))]
    {
        false
    }
}

fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Refuses outputs that would overwrite an input of the same command: each `(flag, path)`
/// in `outputs` against every path in `inputs`, compared as canonical paths (so a symlink
/// to an input, or another spelling of it, is refused too).
///
/// # Errors
/// An output names an input file.
pub fn refuse_inputs(outputs: &[(&str, Option<&Path>)], inputs: &[Option<&Path>]) -> Result<()> {
    let inputs: Vec<(&Path, PathBuf)> = inputs
        .iter()
        .flatten()
        .filter_map(|p| fs::canonicalize(p).ok().map(|c| (*p, c)))
        .collect();
    for (flag, output) in outputs {
        let Some(output) = output else { continue };
        let Ok(canonical) = resolve_links(output).and_then(|t| Ok(fs::canonicalize(t)?)) else {
            continue;
        };
        if let Some((input, _)) = inputs.iter().find(|(_, c)| *c == canonical) {
            bail!(
                "{flag} {}: that is the input file {} of this command; give another path \
                 for the output",
                output.display(),
                input.display()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failure_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        fs::write(&path, "old").unwrap();
        let err = write_atomically(&path, |w| {
            w.write_all(b"half")?;
            anyhow::bail!("failed half way")
        });
        assert!(err.is_err());
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        write_atomically(&path, |w| Ok(w.write_all(b"new")?)).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn only_our_pattern_names_a_pid() {
        assert_eq!(temporary_pid(".out.csv.123.tmp"), Some(123));
        assert_eq!(temporary_pid(".a.7.tmp"), Some(7));
        for name in [
            "out.csv.123.tmp",
            "..123.tmp",
            ".out.csv.tmp",
            ".out.csv.12a.tmp",
            ".out.csv.0.tmp",
            ".out.csv.123.tmp~",
            ".out.csv.-1.tmp",
        ] {
            assert_eq!(temporary_pid(name), None, "{name}");
        }
    }
}
