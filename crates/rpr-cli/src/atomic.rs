//! Writing output files: atomically where the target is a regular file (or new), through
//! the target where it is a device, FIFO or socket.
//!
//! Every `--out` of rpr (`export`, `import`, `workspace`, `retime`, and each file of
//! `report`) goes through [`write_atomic_with`]. What it does, by what the target is:
//!
//! | target | what happens |
//! |---|---|
//! | absent | a temporary file in the target's directory, written, `fsync`ed, renamed to the name |
//! | regular file | the same, and the new file gets the old one's permission bits (and owner and group where the process may `fchown`, e.g. as root) |
//! | symbolic link | the chain of links is followed (at most 40, relative links from the directory of the link); the file at its end is written as above, with the temporary file in *that* file's directory, so the link stays a link; a dangling link creates the file it names |
//! | character or block device, FIFO | opened and written in place: no temporary file, no rename, not atomic (a FIFO waits for its reader); a write error (`/dev/full`) is an error |
//! | Unix socket | connected to and written, like a FIFO |
//! | directory | refused |
//!
//! Temporary names are short and fixed in length (`.rpr-tmp-` with 8 hex digits chosen at
//! random once per process, `-`, and a counter: [`tmp_prefix`]), so any valid file name can
//! be written. On failure the temporary file is removed and the target keeps its previous
//! content. A hard-linked regular file gets a new inode: its other names keep the old content.
//!
//! `tempfile`'s `NamedTempFile::persist` and the `atomic-write-file` crate were considered:
//! both rename over the path they are given (replacing a link or a FIFO), and `tempfile`
//! makes new files mode 600; so this module does the resolving and the write-through itself
//! and uses only `std`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{CliError, Result};

/// Distinguishes the temporary files of concurrent writes within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The most symbolic links followed from an `--out` path (Linux's own limit is 40).
pub const MAX_LINKS: usize = 40;

/// The part every rpr temporary name starts with.
pub const TMP_MARK: &str = ".rpr-tmp-";

/// This process's prefix of temporary names: `.rpr-tmp-XXXXXXXX-`, with 8 lowercase hex
/// digits chosen at random once per process. A temporary name is the prefix and a decimal
/// counter, e.g. `.rpr-tmp-3fa2c901-0`: at most 38 bytes whatever the target's name.
pub fn tmp_prefix() -> &'static str {
    static PREFIX: OnceLock<String> = OnceLock::new();
    PREFIX.get_or_init(|| {
        use std::hash::{BuildHasher, Hasher};
        // RandomState is keyed from the operating system's randomness for each process.
        let mut h = std::collections::hash_map::RandomState::new().build_hasher();
        h.write_u32(std::process::id());
        if let Ok(d) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
            h.write_u128(d.as_nanos());
        }
        format!("{TMP_MARK}{:08x}-", h.finish() as u32)
    })
}

/// Whether `name` is a temporary name made with `prefix` (see [`tmp_prefix`]): the prefix,
/// then 1 to 20 decimal digits, nothing else.
pub fn is_tmp_name(name: &str, prefix: &str) -> bool {
    is_tmp_prefix(prefix)
        && name
            .strip_prefix(prefix)
            .is_some_and(|n| !n.is_empty() && n.len() <= 20 && n.bytes().all(|b| b.is_ascii_digit()))
}

/// Whether `prefix` has the form of a [`tmp_prefix`]: `.rpr-tmp-`, 8 lowercase hex digits, `-`.
pub fn is_tmp_prefix(prefix: &str) -> bool {
    prefix.strip_prefix(TMP_MARK).and_then(|r| r.strip_suffix('-')).is_some_and(|hex| {
        hex.len() == 8 && hex.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
    })
}

/// Writes `bytes` to `path` (see [`write_atomic_with`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes the content that `produce` writes to its writer into `path`.
///
/// A symbolic link is followed to the file it names ([`resolve_links`]). A regular or
/// absent target is written atomically: the content goes to a new temporary file in the
/// target's directory (created exclusively, never through an existing file or link; for an
/// existing target with mode 600 until its permission bits and owner are copied), is flushed
/// and `fsync`ed, and only then renamed over the target (and the directory synced, best
/// effort). If `produce` or any step fails, the temporary file is removed and the target
/// keeps its previous content (or stays absent). A device, FIFO or socket is written
/// through instead (see the [module documentation](self)).
pub fn write_atomic_with<F>(path: &Path, produce: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let err = |source| CliError::WriteFile { path: path.to_path_buf(), source };
    let target = resolve_links(path).map_err(err)?;
    // Name the file at the end of the links in errors about it.
    let err = |e: std::io::Error| {
        if target == path {
            err(e)
        } else {
            err(std::io::Error::new(
                e.kind(),
                format!("{e} (writing {}, where the link leads)", target.display()),
            ))
        }
    };
    match std::fs::metadata(&target) {
        Ok(m) if m.is_dir() => {
            Err(err(std::io::Error::new(std::io::ErrorKind::IsADirectory, "is a directory")))
        }
        Ok(m) if m.is_file() => replace(&target, Some(&m), produce).map_err(err),
        Ok(_) => write_through(&target, produce).map_err(err),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => replace(&target, None, produce).map_err(err),
        Err(e) => Err(err(e)),
    }
}

/// The file a path names after following symbolic links in its last component: a path that
/// is not a link (or does not exist) is returned as it is; a link is replaced by what it
/// points to, a relative link read from the link's directory, until a non-link (or a name
/// that does not exist: a dangling link) is reached. More than [`MAX_LINKS`] links (a loop)
/// is an error. Links in the directories on the way need no resolving: a rename in the
/// directory reached through them is a rename in the real one.
pub fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..=MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(d) if to.is_relative() => d.join(to),
                    _ => to,
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links to follow (a loop?); the last was {}",
        p.display()
    )))
}

/// The directory a temporary file for `target` goes in.
fn dir_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Creates a new temporary file in `dir` (exclusively: an existing name, or a link planted
/// at it, is skipped, never opened). `private`: mode 600 (for copying an existing file's
/// mode onto later); otherwise the default 666 less the umask, as for any new file.
fn create_tmp(dir: &Path, private: bool) -> std::io::Result<(std::fs::File, PathBuf)> {
    let mut last = None;
    for _ in 0..64 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!("{}{n}", tmp_prefix()));
        let mut o = std::fs::OpenOptions::new();
        o.write(true).create_new(true);
        #[cfg(unix)]
        if private {
            use std::os::unix::fs::OpenOptionsExt;
            o.mode(0o600);
        }
        #[cfg(not(unix))]
        let _ = private;
        match o.open(&tmp) {
            Ok(f) => return Ok((f, tmp)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => {
                return Err(std::io::Error::new(
                    e.kind(),
                    format!("cannot create a temporary file in {}: {e}", dir.display()),
                ));
            }
        }
    }
    Err(last.unwrap_or_else(|| std::io::Error::other("no free temporary name")))
}

/// Gives the new file `f` the owner, group and permission bits of `old` where it can: the
/// owner and group only as a process that may `fchown` (root; or the group alone, for a group
/// the user is in), and failures to do so are not errors. The permission bits are the 9 rwx
/// bits: setuid and setgid are dropped, as the kernel drops them when a non-owner writes.
#[cfg(unix)]
fn copy_metadata(f: &std::fs::File, old: &std::fs::Metadata) -> std::io::Result<()> {
    use std::os::unix::fs::{MetadataExt, PermissionsExt};
    let now = f.metadata()?;
    if now.uid() != old.uid() {
        if std::os::unix::fs::fchown(f, Some(old.uid()), Some(old.gid())).is_err() {
            let _ = std::os::unix::fs::fchown(f, None, Some(old.gid()));
        }
    } else if now.gid() != old.gid() {
        let _ = std::os::unix::fs::fchown(f, None, Some(old.gid()));
    }
    f.set_permissions(std::fs::Permissions::from_mode(old.mode() & 0o777))
}

#[cfg(not(unix))]
fn copy_metadata(f: &std::fs::File, old: &std::fs::Metadata) -> std::io::Result<()> {
    f.set_permissions(old.permissions())
}

/// The atomic path: temporary file beside `target`, then rename over it.
fn replace<F>(target: &Path, old: Option<&std::fs::Metadata>, produce: F) -> std::io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let dir = dir_of(target);
    let (file, tmp) = create_tmp(&dir, old.is_some())?;
    let result = (|| {
        if let Some(m) = old {
            copy_metadata(&file, m)?;
        }
        let mut w = std::io::BufWriter::new(file);
        produce(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, target)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    // Make the rename itself durable (best effort: not every platform can open a directory).
    if let Ok(d) = std::fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// The write-through path for a device, FIFO or socket: open (or connect) and write.
fn write_through<F>(target: &Path, produce: F) -> std::io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if std::fs::metadata(target)?.file_type().is_socket() {
            let s = std::os::unix::net::UnixStream::connect(target)?;
            let mut w = std::io::BufWriter::new(s);
            produce(&mut w)?;
            let s = w.into_inner().map_err(|e| e.into_error())?;
            return s.shutdown(std::net::Shutdown::Write);
        }
    }
    // No create, no truncate: the node is written as it is (`> /dev/null` semantics).
    let f = std::fs::OpenOptions::new().write(true).open(target)?;
    let mut w = std::io::BufWriter::new(f);
    produce(&mut w)?;
    w.into_inner().map_err(|e| e.into_error())?;
    Ok(())
}

/// The names in a directory, sorted (for tests).
#[cfg(test)]
pub(crate) fn sorted_names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[cfg(test)]
mod tests {
    use super::sorted_names as names;
    use super::*;

    #[test]
    fn replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.svg");
        write_atomic(&p, b"<svg/>").unwrap();
        write_atomic(&p, b"<svg></svg>").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "<svg></svg>");
        assert_eq!(names(dir.path()), ["f.svg"]);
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
        assert_eq!(names(dir.path()), ["samples.csv"], "the temporary file must be removed");
        // And where there was no file, there still is none.
        let q = dir.path().join("new.csv");
        assert!(write_atomic_with(&q, |w| w.write_all(b"x").and(Err(std::io::Error::other("no")))).is_err());
        assert!(!q.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_planted_temporary_link_is_skipped_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, b"keep").unwrap();
        let p = dir.path().join("f.svg");
        // Plant links at the next few temporary names this process would use.
        let next = COUNTER.load(Ordering::Relaxed);
        for n in next..next + 16 {
            std::os::unix::fs::symlink(&victim, dir.path().join(format!("{}{n}", tmp_prefix()))).unwrap();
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
        let e = write_atomic(&sub, b"y").unwrap_err();
        assert!(e.to_string().contains("is a directory"), "{e}");
        assert!(sub.join("inside").exists());
        assert_eq!(names(dir.path()), ["sub"]);
    }

    #[test]
    fn missing_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(&dir.path().join("no/such/dir/f.txt"), b"x").unwrap_err();
        assert!(e.to_string().contains("cannot write") && e.to_string().contains("temporary file"), "{e}");
    }

    #[test]
    fn temporary_names_are_short_and_recognisable() {
        let p = tmp_prefix();
        assert!(is_tmp_prefix(p) && p.len() == 18, "{p}");
        assert!(is_tmp_name(&format!("{p}0"), p) && is_tmp_name(&format!("{p}18446744073709551615"), p));
        for bad in
            [p.to_string(), format!("{p}1x"), format!("{p}-1"), format!("x{p}1"), ".f.svg.rpr-tmp-1-2".into()]
        {
            assert!(!is_tmp_name(&bad, p), "{bad}");
        }
        assert!(
            !is_tmp_prefix(".rpr-tmp-ABCDEF01-") && !is_tmp_prefix(".rpr-tmp-abc-") && !is_tmp_prefix("x")
        );
        // A 255-byte name (the usual file-name limit) is written: the temporary name is short.
        let dir = tempfile::tempdir().unwrap();
        let long = dir.path().join(format!("{}.svg", "a".repeat(251)));
        write_atomic(&long, b"<svg/>").unwrap();
        assert_eq!(std::fs::read(&long).unwrap(), b"<svg/>");
    }

    #[cfg(unix)]
    #[test]
    fn links_are_followed_to_their_end() {
        use std::os::unix::fs::symlink;
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("pkg")).unwrap();
        std::fs::write(d.join("pkg/robot.urdf"), b"old").unwrap();
        symlink("pkg/robot.urdf", d.join("a")).unwrap(); // relative, from d
        symlink(d.join("a"), d.join("b")).unwrap(); // absolute, to a link
        write_atomic(&d.join("b"), b"new").unwrap();
        assert_eq!(std::fs::read(d.join("pkg/robot.urdf")).unwrap(), b"new");
        for l in ["a", "b"] {
            assert!(std::fs::symlink_metadata(d.join(l)).unwrap().file_type().is_symlink(), "{l}");
        }
        assert_eq!(names(&d.join("pkg")), ["robot.urdf"]);
        assert_eq!(names(d), ["a", "b", "pkg"]);
        // A dangling link creates its target; a loop is an error that names it.
        symlink("pkg/new.urdf", d.join("c")).unwrap();
        write_atomic(&d.join("c"), b"made").unwrap();
        assert_eq!(std::fs::read(d.join("pkg/new.urdf")).unwrap(), b"made");
        symlink("loop2", d.join("loop1")).unwrap();
        symlink("loop1", d.join("loop2")).unwrap();
        let e = write_atomic(&d.join("loop1"), b"x").unwrap_err();
        assert!(e.to_string().contains("symbolic links") && e.to_string().contains("loop1"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn permission_bits_are_kept() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        for mode in [0o600, 0o640, 0o755, 0o444] {
            let p = dir.path().join(format!("f{mode:o}"));
            std::fs::write(&p, b"old").unwrap();
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode)).unwrap();
            write_atomic(&p, b"new").unwrap();
            let m = std::fs::metadata(&p).unwrap();
            assert_eq!(m.permissions().mode() & 0o7777, mode, "{mode:o}");
            assert_eq!(std::fs::read(&p).unwrap(), b"new");
        }
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn tmp_prefix() {
        let p = crate::atomic::tmp_prefix();
        assert!(p.starts_with(".rpr-tmp-") && p.ends_with('-') && p.len() == 18);
        assert!(crate::atomic::is_tmp_name(&format!("{p}12"), p));
        assert!(!crate::atomic::is_tmp_name("notes.rpr-tmp-x", p));
    }

    #[test]
    fn write_atomic() {
        let dir = std::env::temp_dir().join(format!("rpr-atomic-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.txt");
        crate::atomic::write_atomic(&p, b"one").unwrap();
        crate::atomic::write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn write_atomic_with() {
        let dir = std::env::temp_dir().join(format!("rpr-atomic-with-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        crate::atomic::write_atomic(&p, b"t,q1\n0,1\n").unwrap();
        let failed = crate::atomic::write_atomic_with(&p, |w| {
            w.write_all(b"t,q1\n0,")?;
            Err(std::io::Error::other("the producer stopped midway"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "t,q1\n0,1\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn resolve_links() {
        #[cfg(unix)]
        {
            let dir = tempfile::tempdir().unwrap();
            std::os::unix::fs::symlink("real.urdf", dir.path().join("a")).unwrap();
            std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
            assert_eq!(
                crate::atomic::resolve_links(&dir.path().join("b")).unwrap(),
                dir.path().join("real.urdf")
            );
        }
    }
}
