//! Atomic file writing: write a temporary file in the same directory, then rename.
//!
//! A reader (or a crash) never sees a half-written figure or summary: the
//! rename replaces the old file in one step on the same file system.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{CliError, Result};

/// Distinguishes the temporary files of concurrent writes within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (temp file `.NAME.rpr-tmp-PID-N` beside it, then rename).
///
/// ```
/// let dir = std::env::temp_dir().join(format!("rpr-atomic-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let p = dir.join("a.txt");
/// rpr_cli::atomic::write_atomic(&p, b"one").unwrap();
/// rpr_cli::atomic::write_atomic(&p, b"two").unwrap();
/// assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes the content that `produce` writes to its writer into `path`, atomically: the
/// content goes to a new temporary file in the same directory (created exclusively, never
/// through an existing file or link), is flushed and `fsync`ed, and only then renamed over
/// `path` (and the directory synced, best effort). If `produce` or any step fails, the
/// temporary file is removed and `path` keeps its previous content (or stays absent).
///
/// ```
/// use std::io::Write;
/// let dir = std::env::temp_dir().join(format!("rpr-atomic-with-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let p = dir.join("a.csv");
/// rpr_cli::atomic::write_atomic(&p, b"t,q1\n0,1\n").unwrap();
/// let failed = rpr_cli::atomic::write_atomic_with(&p, |w| {
///     w.write_all(b"t,q1\n0,")?;
///     Err(std::io::Error::other("the producer stopped midway"))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read_to_string(&p).unwrap(), "t,q1\n0,1\n");
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic_with<F>(path: &Path, produce: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let err = |source| CliError::WriteFile { path: path.to_path_buf(), source };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.rpr-tmp-{}-{n}", std::process::id()));
    let result = (|| {
        let file = match std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                // A stale temporary file (or link) of a crashed run with this pid: replace it.
                std::fs::remove_file(&tmp)?;
                std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp)?
            }
            other => other?,
        };
        let mut w = std::io::BufWriter::new(file);
        produce(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e));
    }
    // Make the rename itself durable (best effort: not every platform can open a directory).
    if let Ok(d) = std::fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.svg");
        write_atomic(&p, b"<svg/>").unwrap();
        write_atomic(&p, b"<svg></svg>").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "<svg></svg>");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn a_write_that_fails_midway_keeps_the_previous_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("samples.csv");
        write_atomic(&p, b"t,q1\n0,1\n").unwrap();
        // A producer that writes part of a large file, then fails (a full disk, a library error).
        let e = write_atomic_with(&p, |w| {
            for k in 0..100_000 {
                writeln!(w, "{k},{k}")?;
            }
            Err(std::io::Error::other("stopped midway"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("stopped midway") && e.to_string().contains("samples.csv"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "t,q1\n0,1\n");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "the temporary file must be removed: {names:?}");
        // And where there was no file, there still is none.
        let q = dir.path().join("new.csv");
        assert!(write_atomic_with(&q, |w| w.write_all(b"x").and(Err(std::io::Error::other("no")))).is_err());
        assert!(!q.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_stale_temporary_link_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, b"keep").unwrap();
        let p = dir.path().join("f.svg");
        // Plant links at the next few temporary names this process would use.
        let next = COUNTER.load(Ordering::Relaxed);
        for n in next..next + 64 {
            let tmp = dir.path().join(format!(".f.svg.rpr-tmp-{}-{n}", std::process::id()));
            std::os::unix::fs::symlink(&victim, tmp).unwrap();
        }
        write_atomic(&p, b"<svg/>").unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "<svg/>");
    }

    #[test]
    fn writing_over_a_directory_fails_and_cleans_up() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join("inside"), b"x").unwrap();
        assert!(write_atomic(&sub, b"y").is_err());
        assert!(sub.join("inside").exists());
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn missing_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(&dir.path().join("no/such/dir/f.txt"), b"x").unwrap_err();
        assert!(e.to_string().contains("cannot write"), "{e}");
    }
}
