//! Atomic file writing: write a temporary file in the same directory, then rename.
//!
//! A reader (or a crash) never sees a half-written figure or summary: the
//! rename replaces the old file in one step on the same file system.

use std::io::Write;
use std::path::Path;

use crate::error::{CliError, Result};

/// Writes `bytes` to `path` atomically (temp file `.NAME.rpr-tmp-PID` beside it, then rename).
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
    let err = |source| CliError::WriteFile { path: path.to_path_buf(), source };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.rpr-tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e));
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
    fn missing_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(&dir.path().join("no/such/dir/f.txt"), b"x").unwrap_err();
        assert!(e.to_string().contains("cannot write"), "{e}");
    }
}
