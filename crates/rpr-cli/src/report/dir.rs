//! The report directory: which files in it are rpr's, the manifest, the lock, and writing.
//!
//! `rpr report --out DIR` owns, in DIR:
//!
//! - `.rpr-manifest`: one line `HASH NAME` per file rpr wrote, `HASH` the FNV-1a 64-bit
//!   hash of the file's bytes in 16 hex digits ([`content_hash`]). A file is rpr's only while
//!   its content still has a hash its line gives (and it is a regular file, not a link), and
//!   only names rpr writes count (`*.svg`, `*.md`, `*.html`, no path separators, not hidden).
//!   A listed file whose content changed, or one the manifest does not list, is foreign.
//! - `.rpr-lock`: the lock. A run holds an exclusive `flock` on it while it writes DIR (a
//!   concurrent run waits, saying so on stderr); the check before the computation holds a
//!   shared one. While a run writes, the file records the prefix of its temporary names
//!   (`tmp .rpr-tmp-XXXXXXXX-`, see `crate::atomic::tmp_prefix`); a run killed midway
//!   leaves the line, and the next run removes exactly the files with that prefix and a
//!   counter. Any other `.rpr-tmp-` name is foreign. The lock file is never removed (removing
//!   a lock file others may wait on breaks the lock).
//!
//! Writing (`write_files`) goes: lock; check (unless `--force`); remove the temporary files
//! of unfinished runs; record this run's prefix; write the manifest listing both the old
//! files still present and the new ones with their new hashes (so a run killed at any later
//! point, or stopped by a full disk, leaves a directory the next run accepts); write each
//! file atomically; remove the old files this run does not write (only those whose content
//! still matches); write the final manifest; clear the prefix; unlock.

use std::collections::{BTreeMap, BTreeSet};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use crate::atomic::{is_tmp_name, is_tmp_prefix, tmp_prefix, write_atomic};
use crate::error::{CliError, Result};

/// The manifest file name.
pub const MANIFEST: &str = ".rpr-manifest";

/// The lock file name.
pub const LOCK: &str = ".rpr-lock";

/// The first line of the manifest.
const MANIFEST_HEAD: &str = "# rpr report manifest: HASH NAME per file rpr wrote here (HASH: FNV-1a 64 of its bytes); a re-run replaces or removes a file only while its content has that hash.";

/// The first line of the lock file.
const LOCK_HEAD: &str = "# rpr report lock: a run holds an flock on this file while it writes here; tmp lines name the temporary files of a run that did not finish.";

/// The largest manifest or lock file rpr reads (a report lists a few dozen files).
const MAX_BOOKKEEPING: u64 = 1 << 20;

/// The FNV-1a 64-bit hash of `bytes` (offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3): fixed by its definition, so a manifest stays valid across rpr and Rust
/// releases (unlike `std`'s `DefaultHasher`). It detects changed files, not attacks: a
/// manifest is as trustworthy as whoever may write the directory.
///
/// ```
/// assert_eq!(rpr_cli::report::dir::content_hash(b""), 0xcbf29ce484222325);
/// assert_eq!(rpr_cli::report::dir::content_hash(b"a"), 0xaf63dc4c8601ec8c);
/// ```
pub fn content_hash(bytes: &[u8]) -> u64 {
    let mut h = Fnv::default();
    h.update(bytes);
    h.0
}

/// FNV-1a 64, incrementally.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// The hash of a file's content, read in pieces.
fn file_hash(path: &Path) -> std::io::Result<u64> {
    let mut f = std::fs::File::open(path)?;
    let mut h = Fnv::default();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            return Ok(h.0);
        }
        h.update(&buf[..n]);
    }
}

/// Whether `name` is one rpr's report could write: a plain, visible file name ending in
/// `.svg`, `.md` or `.html`, without path separators or control characters.
pub(crate) fn is_report_name(name: &str) -> bool {
    !name.starts_with('.')
        && !name.contains(['/', '\\'])
        && !name.chars().any(char::is_control)
        && [".svg", ".md", ".html"].iter().any(|ext| name.len() > ext.len() && name.ends_with(ext))
}

/// The manifest's entries: each name with the hashes it may have.
type Listed = BTreeMap<String, BTreeSet<u64>>;

/// Parses a manifest: `HASH NAME` lines (16 hex digits, one space, the name). Comments,
/// blank lines, lines of another form (such as an older rpr's bare names) and names rpr does
/// not write are ignored, so what they name counts as foreign.
fn parse_manifest(text: &str) -> Listed {
    let mut listed = Listed::new();
    for line in text.lines() {
        let Some((hash, name)) = line.split_once(' ') else { continue };
        if hash.len() != 16 || !is_report_name(name) {
            continue;
        }
        if let Ok(h) = u64::from_str_radix(hash, 16) {
            listed.entry(name.to_string()).or_default().insert(h);
        }
    }
    listed
}

fn manifest_text<'a>(entries: impl IntoIterator<Item = (&'a str, u64)>) -> String {
    let mut s = format!("{MANIFEST_HEAD}\n");
    for (name, h) in entries {
        s.push_str(&format!("{h:016x} {name}\n"));
    }
    s
}

/// Parses the lock file's `tmp PREFIX` lines (other lines are ignored).
fn parse_lock(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix("tmp "))
        .filter(|p| is_tmp_prefix(p))
        .map(String::from)
        .collect()
}

/// Reads a bookkeeping file (manifest or lock) that must be a regular file (not a link) of
/// at most [`MAX_BOOKKEEPING`] bytes of UTF-8; `Ok(None)` if it does not exist, `Err(why)`
/// if it is not one rpr could have written.
fn read_bookkeeping(path: &Path) -> std::result::Result<Option<String>, String> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("cannot be read ({e})")),
        Ok(m) if !m.file_type().is_file() => Err("is not a regular file".into()),
        Ok(m) if m.len() > MAX_BOOKKEEPING => Err(format!("is larger than {MAX_BOOKKEEPING} bytes")),
        Ok(_) => match std::fs::read(path) {
            Ok(b) => String::from_utf8(b).map(Some).map_err(|_| "is not UTF-8 text".into()),
            Err(e) => Err(format!("cannot be read ({e})")),
        },
    }
}

/// What a directory holds, from rpr's point of view.
#[derive(Debug, Default)]
struct State {
    /// Files that are rpr's, verified: name and current hash.
    owned: BTreeMap<String, u64>,
    /// Temporary files of unfinished rpr runs (recorded in the lock file).
    leftovers: Vec<String>,
    /// Everything else, each with why it is foreign.
    foreign: Vec<(String, String)>,
    /// Whether there is a manifest.
    has_manifest: bool,
}

/// Classifies every entry of `dir` (which need not exist).
fn classify(dir: &Path) -> Result<State> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(State::default()),
        Err(source) => {
            if dir.exists() && !dir.is_dir() {
                return Err(CliError::BadArgument(format!(
                    "--out {} is not a directory; name a new or empty directory for the report",
                    dir.display()
                )));
            }
            return Err(CliError::WriteFile { path: dir.to_path_buf(), source });
        }
    };
    let mut st = State::default();
    let listed = match read_bookkeeping(&dir.join(MANIFEST)) {
        Ok(Some(text)) => {
            st.has_manifest = true;
            parse_manifest(&text)
        }
        Ok(None) => Listed::new(),
        Err(why) => {
            st.foreign.push((MANIFEST.into(), format!("which {why}, so it is not rpr's manifest")));
            Listed::new()
        }
    };
    let prefixes = match read_bookkeeping(&dir.join(LOCK)) {
        Ok(Some(text)) if text.is_empty() || text.starts_with("# rpr report lock") => parse_lock(&text),
        Ok(None) => Vec::new(),
        Ok(Some(_)) => {
            st.foreign.push((LOCK.into(), "which is not rpr's lock file".into()));
            Vec::new()
        }
        Err(why) => {
            st.foreign.push((LOCK.into(), format!("which {why}, so it is not rpr's lock file")));
            Vec::new()
        }
    };
    let mut names: Vec<String> =
        entries.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    for name in names {
        if name == MANIFEST || name == LOCK {
            continue;
        }
        if prefixes.iter().any(|p| is_tmp_name(&name, p)) {
            st.leftovers.push(name);
            continue;
        }
        let Some(hashes) = listed.get(&name) else {
            let why = if name.contains(crate::atomic::TMP_MARK) {
                format!(
                    "which is not in its {MANIFEST} (rpr did not write it; it is not a temporary file of an unfinished rpr run either)"
                )
            } else {
                format!("which is not in its {MANIFEST} (rpr did not write it)")
            };
            st.foreign.push((name, why));
            continue;
        };
        let path = dir.join(&name);
        let regular = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file());
        if !regular {
            st.foreign
                .push((name, format!("which its {MANIFEST} lists but which is no longer a regular file")));
            continue;
        }
        match file_hash(&path) {
            Ok(h) if hashes.contains(&h) => {
                st.owned.insert(name, h);
            }
            Ok(_) => st.foreign.push((
                name,
                format!("which its {MANIFEST} lists but whose content changed since rpr wrote it"),
            )),
            Err(source) => return Err(CliError::WriteFile { path, source }),
        }
    }
    Ok(st)
}

/// The refusal for a directory holding foreign files.
fn refusal(dir: &Path, st: &State) -> Option<CliError> {
    let (name, why) = st.foreign.first()?;
    let more = match st.foreign.len() - 1 {
        0 => String::new(),
        1 => " and 1 other foreign file".into(),
        n => format!(" and {n} other foreign files"),
    };
    Some(CliError::BadArgument(if st.has_manifest || name == MANIFEST || name == LOCK {
        format!(
            "--out {} holds {name:?}{more}, {why}; move it away, or pass --force to write there anyway",
            dir.display()
        )
    } else {
        format!(
            "--out {} is not empty and has no {MANIFEST}, so rpr did not make it (it holds {name:?}{more}); choose a new or empty directory, or pass --force to write there anyway",
            dir.display()
        )
    }))
}

/// A held lock on a report directory (released when dropped).
#[derive(Debug)]
pub(crate) struct DirLock {
    file: std::fs::File,
    path: PathBuf,
}

impl DirLock {
    /// Locks `dir` (which must exist): exclusively (creating the lock file if need be) or
    /// shared. If another run holds it, `on_wait` is called once and the call waits.
    /// `Ok(None)` for a shared lock when there is no lock file (no rpr run ever wrote there).
    fn acquire(dir: &Path, exclusive: bool, on_wait: &mut dyn FnMut()) -> Result<Option<DirLock>> {
        let path = dir.join(LOCK);
        let werr = |source| CliError::WriteFile { path: path.clone(), source };
        let foreign = |why: &str| {
            CliError::BadArgument(format!(
                "--out {} holds {LOCK:?}, which {why}, so it is not rpr's lock file; move it away",
                dir.display()
            ))
        };
        let file = loop {
            match std::fs::symlink_metadata(&path) {
                Ok(m) if !m.file_type().is_file() => return Err(foreign("is not a regular file")),
                Ok(m) => {
                    let f =
                        std::fs::OpenOptions::new().read(true).write(exclusive).open(&path).map_err(werr)?;
                    // The file opened must be the one examined (not a link swapped in since).
                    if !same_file(&f.metadata().map_err(werr)?, &m) {
                        continue;
                    }
                    break f;
                }
                Err(e) if e.kind() == std::io::ErrorKind::NotFound && !exclusive => return Ok(None),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    match std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path) {
                        Ok(f) => break f,
                        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                        Err(e) => return Err(werr(e)),
                    }
                }
                Err(e) => return Err(werr(e)),
            }
        };
        let tried = if exclusive { file.try_lock() } else { file.try_lock_shared() };
        match tried {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                on_wait();
                if exclusive { file.lock() } else { file.lock_shared() }.map_err(werr)?;
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(werr(e)),
        }
        let lock = DirLock { file, path: path.clone() };
        let len = lock.file.metadata().map_err(werr)?.len();
        if len > MAX_BOOKKEEPING {
            return Err(foreign(&format!("is larger than {MAX_BOOKKEEPING} bytes")));
        }
        let mut text = String::new();
        (&lock.file).read_to_string(&mut text).map_err(|_| foreign("is not UTF-8 text"))?;
        if !text.is_empty() && !text.starts_with("# rpr report lock") {
            return Err(foreign("does not start as rpr's lock file does"));
        }
        Ok(Some(lock))
    }

    /// Records `prefixes` as the temporary-name prefixes of the run in progress (one short
    /// write after truncating: a kill in between leaves an empty file, which is valid).
    fn record(&self, prefixes: &[&str]) -> Result<()> {
        let mut text = format!("{LOCK_HEAD}\n");
        for p in prefixes {
            text.push_str(&format!("tmp {p}\n"));
        }
        let werr = |source| CliError::WriteFile { path: self.path.clone(), source };
        let mut f = &self.file;
        f.set_len(0).map_err(werr)?;
        f.rewind().map_err(werr)?;
        f.write_all(text.as_bytes()).map_err(werr)?;
        f.sync_data().map_err(werr)
    }
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    true
}

/// Checks that `dir` is a directory `rpr report` may write into: new, empty, or holding
/// only rpr's files (see the [module documentation](self)). Anything else is refused with
/// [`CliError::BadArgument`] (exit 2) naming the directory and one foreign file; `--force`
/// skips this check. A path that exists but is not a directory is refused too. While a run
/// writes the directory, the check waits for it (calling `on_wait` first).
pub(crate) fn check_with(dir: &Path, on_wait: &mut dyn FnMut()) -> Result<()> {
    let _lock = if dir.is_dir() { DirLock::acquire(dir, false, on_wait)? } else { None };
    let st = classify(dir)?;
    match refusal(dir, &st) {
        // A first run that started since may have made the lock file: look again under it.
        Some(_) if _lock.is_none() && dir.join(LOCK).exists() => {
            let _lock = DirLock::acquire(dir, false, on_wait)?;
            refusal(dir, &classify(dir)?).map_or(Ok(()), Err)
        }
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Writes `files` (name and content) into `dir` (created if need be) under its lock, as
/// the [module documentation](self) describes; `force` writes even where foreign files
/// are (replacing those with the names written, leaving the others). `on_wait` is called
/// if another run holds the lock. The names must satisfy [`is_report_name`].
pub(crate) fn write_files(
    dir: &Path,
    files: &[(String, &[u8])],
    force: bool,
    on_wait: &mut dyn FnMut(),
) -> Result<()> {
    let werr = |path: PathBuf| move |source| CliError::WriteFile { path, source };
    if let Some(bad) = files.iter().find(|(n, _)| !is_report_name(n)) {
        return Err(CliError::Library(format!("internal error: {:?} is not a report file name", bad.0)));
    }
    std::fs::create_dir_all(dir).map_err(werr(dir.to_path_buf()))?;
    let Some(lock) = DirLock::acquire(dir, true, on_wait)? else {
        return Err(CliError::Library("internal error: no exclusive lock".into()));
    };
    let st = classify(dir)?;
    if !force && let Some(e) = refusal(dir, &st) {
        return Err(e);
    }
    let manifest = dir.join(MANIFEST);
    if std::fs::symlink_metadata(&manifest).is_ok_and(|m| !m.file_type().is_file()) {
        // Even with --force: rpr would write through a link, or fail on a directory.
        return Err(CliError::BadArgument(format!(
            "--out {} holds {MANIFEST:?}, which is not a regular file, so it is not rpr's manifest; move it away",
            dir.display()
        )));
    }
    for t in &st.leftovers {
        match std::fs::remove_file(dir.join(t)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(werr(dir.join(t))(e)),
            _ => {}
        }
    }
    lock.record(&[tmp_prefix()])?;
    let new: Vec<(&str, u64)> = files.iter().map(|(n, b)| (n.as_str(), content_hash(b))).collect();
    let ahead = st.owned.iter().map(|(n, h)| (n.as_str(), *h)).chain(new.iter().copied());
    write_atomic(&manifest, manifest_text(ahead).as_bytes())?;
    for (name, bytes) in files {
        write_atomic(&dir.join(name), bytes)?;
    }
    for name in st.owned.keys().filter(|n| !new.iter().any(|(w, _)| w == n)) {
        match std::fs::remove_file(dir.join(name)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(werr(dir.join(name))(e)),
            _ => {}
        }
    }
    write_atomic(&manifest, manifest_text(new.iter().copied()).as_bytes())?;
    lock.record(&[])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atomic::sorted_names as names;

    fn write(dir: &Path, files: &[(&str, &str)], force: bool) -> Result<()> {
        let files: Vec<(String, &[u8])> = files.iter().map(|(n, c)| (n.to_string(), c.as_bytes())).collect();
        write_files(dir, &files, force, &mut || {})
    }

    #[test]
    fn manifest_round_trip_and_rejects() {
        let text = manifest_text([("a.svg", 1), ("b.md", u64::MAX)]);
        let l = parse_manifest(&text);
        assert_eq!(l.len(), 2);
        assert!(l["a.svg"].contains(&1) && l["b.md"].contains(&u64::MAX));
        // Old bare names, short hashes, foreign names and paths are not entries.
        let l = parse_manifest("a.svg\n12 b.svg\n0000000000000001 thesis.tex\n0000000000000001 ../x.svg\n");
        assert!(l.is_empty(), "{l:?}");
    }

    #[test]
    fn rerun_replaces_and_removes_only_unchanged_files() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path().join("r");
        write(&d, &[("a.svg", "A"), ("b.svg", "B"), ("c.svg", "C")], false).unwrap();
        assert_eq!(names(&d), [LOCK, MANIFEST, "a.svg", "b.svg", "c.svg"]);
        // The user edits b: it is theirs now, so a re-run is refused, naming it ...
        std::fs::write(d.join("b.svg"), "mine").unwrap();
        let e = write(&d, &[("a.svg", "A2")], false).unwrap_err();
        assert!(e.to_string().contains("\"b.svg\"") && e.to_string().contains("content changed"), "{e}");
        assert_eq!(e.exit_code(), 2);
        // ... and with --force, c (unchanged, not written any more) goes, b stays.
        write(&d, &[("a.svg", "A2")], true).unwrap();
        assert_eq!(names(&d), [LOCK, MANIFEST, "a.svg", "b.svg"]);
        assert_eq!(std::fs::read_to_string(d.join("b.svg")).unwrap(), "mine");
        let m = std::fs::read_to_string(d.join(MANIFEST)).unwrap();
        assert!(m.contains(&format!("{:016x} a.svg", content_hash(b"A2"))) && !m.contains("b.svg"), "{m}");
        assert_eq!(parse_lock(&std::fs::read_to_string(d.join(LOCK)).unwrap()), Vec::<String>::new());
    }

    #[test]
    fn a_tampered_manifest_deletes_nothing_of_the_users() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        write(d, &[("a.svg", "A")], false).unwrap();
        std::fs::write(d.join("thesis.svg"), "my figure").unwrap();
        std::fs::write(d.join("thesis.tex"), "my text").unwrap();
        // Listed by bare name, with a wrong hash, and a name rpr never writes with its right hash.
        let mut m = std::fs::read_to_string(d.join(MANIFEST)).unwrap();
        m.push_str("thesis.svg\n0123456789abcdef thesis.svg\n");
        m.push_str(&format!("{:016x} thesis.tex\n", content_hash(b"my text")));
        std::fs::write(d.join(MANIFEST), m).unwrap();
        let e = write(d, &[("a.svg", "A")], false).unwrap_err();
        assert!(e.to_string().contains("\"thesis.svg\"") && e.to_string().contains("1 other"), "{e}");
        write(d, &[("a.svg", "A")], true).unwrap();
        assert_eq!(std::fs::read_to_string(d.join("thesis.svg")).unwrap(), "my figure");
        assert_eq!(std::fs::read_to_string(d.join("thesis.tex")).unwrap(), "my text");
    }

    #[test]
    fn leftovers_of_an_unfinished_run_are_cleaned_and_others_are_foreign() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        write(d, &[("a.svg", "A")], false).unwrap();
        // What a run killed midway leaves: its prefix in the lock file, a temporary file,
        // the manifest written ahead with the new hash, and the new file itself.
        let dead = ".rpr-tmp-0badf00d-";
        std::fs::write(d.join(LOCK), format!("{LOCK_HEAD}\ntmp {dead}\n")).unwrap();
        std::fs::write(d.join(format!("{dead}7")), "half a figure").unwrap();
        let m = manifest_text([("a.svg", content_hash(b"A")), ("a.svg", content_hash(b"A-new"))]);
        std::fs::write(d.join(MANIFEST), m).unwrap();
        std::fs::write(d.join("a.svg"), "A-new").unwrap();
        check_with(d, &mut || {}).unwrap();
        write(d, &[("a.svg", "A3")], false).unwrap();
        assert_eq!(names(d), [LOCK, MANIFEST, "a.svg"]);
        // A foreign name containing .rpr-tmp- (or one that looks like rpr's but of no recorded
        // run) is foreign.
        for n in ["notes.rpr-tmp-1", ".rpr-tmp-0badf00d-7", ".rpr-tmp-0badf00d-x"] {
            std::fs::write(d.join(n), "mine").unwrap();
            let e = check_with(d, &mut || {}).unwrap_err();
            assert!(e.to_string().contains(&format!("{n:?}")) && e.to_string().contains("temporary"), "{e}");
            write(d, &[("a.svg", "A")], true).unwrap();
            assert_eq!(std::fs::read_to_string(d.join(n)).unwrap(), "mine");
            std::fs::remove_file(d.join(n)).unwrap();
        }
    }

    #[test]
    fn bookkeeping_files_must_be_rprs() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        std::fs::write(d.join(LOCK), "my lock file").unwrap();
        let e = write(d, &[("a.svg", "A")], true).unwrap_err();
        assert!(e.to_string().contains(".rpr-lock") && e.to_string().contains("not rpr's lock file"), "{e}");
        assert_eq!(std::fs::read_to_string(d.join(LOCK)).unwrap(), "my lock file");
        std::fs::remove_file(d.join(LOCK)).unwrap();
        std::fs::create_dir(d.join(MANIFEST)).unwrap();
        let e = check_with(d, &mut || {}).unwrap_err();
        assert!(
            e.to_string().contains(".rpr-manifest") && e.to_string().contains("not a regular file"),
            "{e}"
        );
        std::fs::remove_dir(d.join(MANIFEST)).unwrap();
        // A manifest that is a link is not written through, even with --force.
        #[cfg(unix)]
        {
            std::fs::write(d.join("elsewhere"), "keep").unwrap();
            std::os::unix::fs::symlink("elsewhere", d.join(MANIFEST)).unwrap();
            let e = write(d, &[("a.svg", "A")], true).unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{e}");
            assert_eq!(std::fs::read_to_string(d.join("elsewhere")).unwrap(), "keep");
        }
    }

    #[test]
    fn a_held_lock_makes_a_writer_wait() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path().to_path_buf();
        write(&d, &[("a.svg", "A")], false).unwrap();
        let held = std::fs::File::open(d.join(LOCK)).unwrap();
        held.lock().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let d2 = d.clone();
        let t = std::thread::spawn(move || {
            let files = vec![("a.svg".to_string(), &b"B"[..])];
            write_files(&d2, &files, false, &mut || tx.send(()).unwrap())
        });
        rx.recv_timeout(std::time::Duration::from_secs(10)).expect("the writer says it waits");
        assert_eq!(std::fs::read_to_string(d.join("a.svg")).unwrap(), "A", "nothing written while locked");
        held.unlock().unwrap();
        t.join().unwrap().unwrap();
        assert_eq!(std::fs::read_to_string(d.join("a.svg")).unwrap(), "B");
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn is_report_name() {
        use crate::report::dir::is_report_name;
        assert!(
            is_report_name("fig01-arm.svg") && is_report_name("index.html") && is_report_name("summary.md")
        );
        for n in ["thesis.tex", "../x.svg", "a/b.svg", ".hidden.svg", "x\n.svg", ".svg"] {
            assert!(!is_report_name(n), "{n}");
        }
    }
}
