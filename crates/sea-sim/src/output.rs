//! Output that is whole or absent.
//!
//! - A single file ([`AtomicFile`], [`write_atomic`]) is written into a temporary file beside
//!   the target, synced and renamed over it: a reader sees the old file or the new one, never
//!   half of one.
//! - An output folder ([`OutputDir`]) is written into a fresh sibling folder, and that folder
//!   is renamed into place when everything is in it ([`OutputDir::commit`]); an earlier output
//!   there is replaced whole, so no file of an older run stays beside the new ones. A folder
//!   holding anything but an earlier `sea-sim` output is refused unless forced; a lock file
//!   beside the folder refuses a second concurrent run into it; an input inside the folder is
//!   refused.
//!
//! Every temporary file and folder is listed while it exists, so that a signal handler can
//! remove them all ([`remove_in_flight`]) before the program exits.

use std::collections::BTreeSet;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

use thiserror::Error;

/// The manifest an output folder gets last: the names of the files a run wrote there, one per
/// line. A folder whose every entry the manifest lists is an earlier output.
pub const MANIFEST: &str = ".sea-sim-output";

/// Why an output cannot be written where it was asked for.
#[derive(Debug, Error)]
pub enum OutputError {
    /// An output folder was asked for where a file (or something else) is.
    #[error("`{}` is a file, not a folder; give a folder to write the outputs into", path.display())]
    NotAFolder {
        /// The path given.
        path: PathBuf,
    },
    /// An output file was asked for where a folder is.
    #[error("`{}` is a folder; give the name of the file to write, e.g. `{}`", path.display(), path.join(example).display())]
    NotAFile {
        /// The path given.
        path: PathBuf,
        /// A file name to suggest.
        example: &'static str,
    },
    /// The folder holds files that are not an earlier output.
    #[error(
        "`{}` holds {count} entr{} that no earlier sea-sim run wrote (e.g. `{first}`); give a new or empty folder, or pass --force to replace the folder and everything in it",
        path.display(),
        if *count == 1 { "y" } else { "ies" }
    )]
    Foreign {
        /// The folder.
        path: PathBuf,
        /// One such entry.
        first: String,
        /// How many.
        count: usize,
    },
    /// The folder cannot be replaced: it is (or holds) the current folder, or is the root.
    #[error("`{}` is the current folder or holds it, and cannot be replaced; give a subfolder such as `{}`", path.display(), path.join("results").display())]
    Unreplaceable {
        /// The folder.
        path: PathBuf,
    },
    /// The output would overwrite (or delete) an input.
    #[error("`{}` would overwrite the input `{}`; write the output elsewhere", out.display(), input.display())]
    OverwritesInput {
        /// The output given.
        out: PathBuf,
        /// The input it would destroy.
        input: PathBuf,
    },
    /// Another run holds the lock on the output.
    #[error("another sea-sim run is writing `{}` (its lock `{}` is held); wait for it to finish or give another output", path.display(), lock.display())]
    Locked {
        /// The output.
        path: PathBuf,
        /// The lock file.
        lock: PathBuf,
    },
    /// The file system refused.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The output (never a temporary path).
        path: PathBuf,
        /// The error, without temporary paths.
        #[source]
        source: io::Error,
    },
}

impl OutputError {
    fn io(path: &Path, source: io::Error) -> Self {
        Self::Io {
            path: path.to_owned(),
            source: plain(source),
        }
    }
}

/// `e` without the temporary path some layers add to the message (`… at path "/x/.tmpAb12"`):
/// the operating system's error alone, or else its kind.
pub fn plain(e: io::Error) -> io::Error {
    if e.raw_os_error().is_some() || e.get_ref().is_none() {
        return e;
    }
    let os = e
        .get_ref()
        .and_then(|inner| inner.source())
        .and_then(|s| s.downcast_ref::<io::Error>())
        .and_then(io::Error::raw_os_error);
    match os {
        Some(code) => io::Error::from_raw_os_error(code),
        None => io::Error::from(e.kind()),
    }
}

/// The temporary files and folders that exist now.
static IN_FLIGHT: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

fn in_flight() -> MutexGuard<'static, BTreeSet<PathBuf>> {
    IN_FLIGHT.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Removes every temporary file and folder this process has in flight (for a signal handler:
/// call it, then exit). Outputs already in place are not touched.
pub fn remove_in_flight() {
    let mut paths = in_flight();
    for p in paths.iter() {
        // Best effort: the path may be gone already.
        let _ = if p.is_dir() {
            fs::remove_dir_all(p)
        } else {
            fs::remove_file(p)
        };
    }
    paths.clear();
}

/// A path listed in [`IN_FLIGHT`] while this guard lives.
#[derive(Debug)]
struct Tracked(PathBuf);

impl Tracked {
    fn new(path: &Path) -> Self {
        in_flight().insert(path.to_owned());
        Self(path.to_owned())
    }
}

impl Drop for Tracked {
    fn drop(&mut self) {
        in_flight().remove(&self.0);
    }
}

/// The folder `path` lies in (`.` for a bare name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// A file being written: a temporary file beside its target, created (so the folder is known
/// to be writable) before the content exists.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    tmp: tempfile::NamedTempFile,
    _tracked: Tracked,
}

impl AtomicFile {
    /// Creates the temporary file beside `target`.
    pub fn create(target: &Path) -> io::Result<Self> {
        if target.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "is a folder, not a file",
            ));
        }
        let tmp = tempfile::Builder::new()
            .prefix(".sea-sim-")
            .suffix(".tmp")
            .tempfile_in(parent_of(target))
            .map_err(plain)?;
        let tracked = Tracked::new(tmp.path());
        Ok(Self {
            target: target.to_owned(),
            tmp,
            _tracked: tracked,
        })
    }

    /// Fills the file with `fill` (through a buffered writer) and renames it over the target;
    /// on any error the target is untouched and the temporary file removed.
    pub fn write(
        mut self,
        fill: impl FnOnce(&mut BufWriter<&mut File>) -> io::Result<()>,
    ) -> io::Result<()> {
        {
            let mut w = BufWriter::new(self.tmp.as_file_mut());
            fill(&mut w)?;
            w.flush()?;
        }
        publish(self.tmp, &self.target).map_err(plain)
    }
}

/// Writes `path` atomically with `fill`, which receives a buffered writer on a temporary file
/// in the same directory; the file replaces `path` only when `fill` succeeded.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<&mut File>) -> io::Result<()>,
) -> io::Result<()> {
    AtomicFile::create(path)?.write(fill)
}

/// Syncs `tmp`, gives it the usual permissions (`rw-r--r--` on Unix; temporary files are
/// created private) and renames it over `path`.
pub(crate) fn publish(tmp: tempfile::NamedTempFile, path: &Path) -> io::Result<()> {
    tmp.as_file().sync_all()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Whether `a` and `b` name the same existing file (also through links).
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(x), Ok(y)) = (fs::metadata(a), fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        x.dev() == y.dev() && x.ino() == y.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (x, y);
        fs::canonicalize(a).ok() == fs::canonicalize(b).ok()
    }
}

/// Checks that `out` can be written as one output file: not a folder, not one of `inputs`.
/// `example` is a file name to suggest when `out` is a folder.
pub fn check_output_file(
    out: &Path,
    inputs: &[&Path],
    example: &'static str,
) -> Result<(), OutputError> {
    if out.is_dir() {
        return Err(OutputError::NotAFile {
            path: out.to_owned(),
            example,
        });
    }
    match inputs.iter().find(|i| same_file(out, i)) {
        Some(input) => Err(OutputError::OverwritesInput {
            out: out.to_owned(),
            input: input.to_path_buf(),
        }),
        None => Ok(()),
    }
}

/// An exclusive lock on an output, held through a lock file beside it (`.<name>.sea-sim.lock`),
/// released and removed on drop.
#[derive(Debug)]
struct Lock {
    path: PathBuf,
    file: File,
    _tracked: Tracked,
}

impl Lock {
    fn acquire(out: &Path, path: PathBuf) -> Result<Self, OutputError> {
        loop {
            let file = File::options()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)
                .map_err(|e| OutputError::io(out, e))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    return Err(OutputError::Locked {
                        path: out.to_owned(),
                        lock: path,
                    });
                }
                Err(fs::TryLockError::Error(e)) => return Err(OutputError::io(out, e)),
            }
            // The holder before us may have removed the file after we opened it: then our lock
            // is on a file nobody else sees, and we start again.
            if Self::still_named(&file, &path) {
                let tracked = Tracked::new(&path);
                return Ok(Self {
                    path,
                    file,
                    _tracked: tracked,
                });
            }
        }
    }

    #[cfg(unix)]
    fn still_named(file: &File, path: &Path) -> bool {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }

    #[cfg(not(unix))]
    fn still_named(_file: &File, path: &Path) -> bool {
        path.exists()
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Remove the name while the lock is held, then release it (closing the file).
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

/// What is at an output folder's place now.
#[derive(Debug, PartialEq)]
enum Existing {
    /// Nothing, or an empty folder.
    Nothing,
    /// An earlier output (or a leftover of an interrupted older version's run).
    EarlierOutput,
    /// Something else.
    Foreign {
        /// One entry no run wrote.
        first: String,
        /// How many.
        count: usize,
    },
}

/// Whether a file named `name` is one an older `sea-sim` without a manifest wrote (traces,
/// summary, figures, a stray temporary file).
fn legacy_output_name(name: &str) -> bool {
    name == "summary.json"
        || name.ends_with(".csv")
        || (name.starts_with("figure1-") && (name.ends_with(".svg") || name.ends_with(".png")))
        || (name.starts_with(".sea-sim-") && (name.ends_with(".tmp") || name.ends_with(".png")))
}

/// Looks at the folder `dir` (which exists).
fn existing(dir: &Path) -> io::Result<Existing> {
    let mut names = Vec::new();
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        names.push((name, entry.file_type()?.is_file()));
    }
    if names.is_empty() {
        return Ok(Existing::Nothing);
    }
    let listed: Option<BTreeSet<String>> = fs::read_to_string(dir.join(MANIFEST))
        .ok()
        .map(|text| text.lines().map(str::to_owned).collect());
    let ours = |(name, is_file): &(String, bool)| {
        *is_file
            && match &listed {
                Some(files) => name == MANIFEST || files.contains(name),
                None => legacy_output_name(name),
            }
    };
    let has_summary = names.iter().any(|(n, _)| n == "summary.json");
    let mut foreign: Vec<&String> = names.iter().filter(|e| !ours(e)).map(|(n, _)| n).collect();
    foreign.sort();
    Ok(match foreign.first() {
        None if listed.is_some() || has_summary => Existing::EarlierOutput,
        None => Existing::Foreign {
            first: names[0].0.clone(),
            count: names.len(),
        },
        Some(first) => Existing::Foreign {
            first: (*first).clone(),
            count: foreign.len(),
        },
    })
}

/// An output folder being written: a fresh sibling folder ([`OutputDir::path`]) that
/// [`OutputDir::commit`] renames into place; dropped without a commit, it is removed and the
/// target is untouched.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: Option<tempfile::TempDir>,
    _staging_tracked: Tracked,
    _lock: Lock,
}

impl OutputDir {
    /// Prepares to write the folder `target`: checks it (an earlier output, absent, empty, or
    /// anything when `force`), refuses one that holds any of `inputs`, takes the lock, removes
    /// what interrupted runs left beside it, and creates the staging folder (so that the
    /// parent is known to be writable before anything is computed).
    pub fn prepare(target: &Path, force: bool, inputs: &[&Path]) -> Result<Self, OutputError> {
        let meta = fs::symlink_metadata(target);
        if let Ok(m) = &meta
            && !m.is_dir()
        {
            return Err(OutputError::NotAFolder {
                path: target.to_owned(),
            });
        }
        let name = target
            .file_name()
            .filter(|n| *n != "." && *n != "..")
            .map(|n| n.to_string_lossy().into_owned());
        let absolute = std::path::absolute(target).map_err(|e| OutputError::io(target, e))?;
        let cwd = std::env::current_dir().map_err(|e| OutputError::io(target, e))?;
        let resolved = fs::canonicalize(target).unwrap_or_else(|_| absolute.clone());
        let Some(name) =
            name.filter(|_| !cwd.starts_with(&resolved) && !cwd.starts_with(&absolute))
        else {
            return Err(OutputError::Unreplaceable {
                path: target.to_owned(),
            });
        };
        if meta.is_ok() {
            for input in inputs {
                if fs::canonicalize(input).is_ok_and(|i| i.starts_with(&resolved)) {
                    return Err(OutputError::OverwritesInput {
                        out: target.to_owned(),
                        input: input.to_path_buf(),
                    });
                }
            }
        }
        let parent = parent_of(target).to_owned();
        if parent.exists() && !parent.is_dir() {
            return Err(OutputError::NotAFolder { path: parent });
        }
        fs::create_dir_all(&parent).map_err(|e| OutputError::io(target, e))?;
        let lock = Lock::acquire(target, parent.join(format!(".{name}.sea-sim.lock")))?;
        if meta.is_ok() && !force {
            match existing(target).map_err(|e| OutputError::io(target, e))? {
                Existing::Nothing | Existing::EarlierOutput => {}
                Existing::Foreign { first, count } => {
                    return Err(OutputError::Foreign {
                        path: target.to_owned(),
                        first,
                        count,
                    });
                }
            }
        }
        let prefix = format!(".{name}.sea-sim-");
        remove_leftovers(&parent, &prefix);
        let staging = tempfile::Builder::new()
            .prefix(&prefix)
            .tempdir_in(&parent)
            .map_err(|e| OutputError::io(target, e))?;
        let tracked = Tracked::new(staging.path());
        Ok(Self {
            target: target.to_owned(),
            staging: Some(staging),
            _staging_tracked: tracked,
            _lock: lock,
        })
    }

    /// The folder to write the outputs into.
    pub fn path(&self) -> &Path {
        self.staging
            .as_ref()
            .map_or(self.target.as_path(), |s| s.path())
    }

    /// The folder the outputs will be in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes the manifest, syncs, and puts the staging folder in the target's place (the
    /// earlier folder, if any, is moved aside and then deleted).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let target = self.target.clone();
        let io = |e| OutputError::io(&target, e);
        let staging = self.staging.take().expect("committed once");
        let mut names = Vec::new();
        for entry in fs::read_dir(staging.path()).map_err(io)? {
            names.push(
                entry
                    .map_err(io)?
                    .file_name()
                    .to_string_lossy()
                    .into_owned(),
            );
        }
        names.sort();
        write_atomic(&staging.path().join(MANIFEST), |w| {
            names.iter().try_for_each(|n| writeln!(w, "{n}"))
        })
        .map_err(io)?;
        sync_dir(staging.path());
        let parent = parent_of(&target).to_owned();
        let aside = tempfile::Builder::new()
            .prefix(&format!(
                ".{}.sea-sim-old-",
                target.file_name().unwrap_or_default().to_string_lossy()
            ))
            .tempdir_in(&parent)
            .map_err(io)?;
        let _aside_tracked = Tracked::new(aside.path());
        {
            // No signal handler may remove the staging folder between the two renames.
            let _hold = in_flight();
            let had_target = target.exists();
            if had_target {
                fs::rename(&target, aside.path()).map_err(io)?;
            }
            if let Err(e) = fs::rename(staging.path(), &target) {
                if had_target {
                    let _ = fs::rename(aside.path(), &target);
                }
                return Err(io(e));
            }
            let _ = staging.keep();
        }
        sync_dir(&parent);
        drop(aside);
        Ok(())
    }
}

/// Removes entries of `parent` named `<prefix>…` (staging and old folders of interrupted
/// runs into the same output; the caller holds that output's lock).
fn remove_leftovers(parent: &Path, prefix: &str) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        if entry.file_name().to_string_lossy().starts_with(prefix)
            && entry.file_type().is_ok_and(|t| t.is_dir())
        {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// Syncs a folder's entries to disk where the platform allows it (best effort).
fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_write_leaves_the_target_and_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("a.csv");
        fs::write(&target, "old").unwrap();
        let e = write_atomic(&target, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "disk full");
        assert_eq!(fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(names(dir.path()), ["a.csv"]);
        assert!(!in_flight().iter().any(|p| p.starts_with(dir.path())));
    }

    #[test]
    fn an_uncommitted_folder_leaves_the_earlier_one_whole() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let first = OutputDir::prepare(&target, false, &[]).unwrap();
        fs::write(first.path().join("summary.json"), "1").unwrap();
        fs::write(first.path().join("a.csv"), "1").unwrap();
        first.commit().unwrap();
        assert_eq!(names(&target), [MANIFEST, "a.csv", "summary.json"]);
        // A second run that fails half-way: the first output stays as it was.
        let second = OutputDir::prepare(&target, false, &[]).unwrap();
        fs::write(second.path().join("summary.json"), "2").unwrap();
        drop(second);
        assert_eq!(
            fs::read_to_string(target.join("summary.json")).unwrap(),
            "1"
        );
        assert_eq!(names(dir.path()), ["out"]);
        // A third that succeeds with fewer files replaces it whole.
        let third = OutputDir::prepare(&target, false, &[]).unwrap();
        fs::write(third.path().join("summary.json"), "3").unwrap();
        third.commit().unwrap();
        assert_eq!(names(&target), [MANIFEST, "summary.json"]);
        assert_eq!(names(dir.path()), ["out"]);
        assert!(!in_flight().iter().any(|p| p.starts_with(dir.path())));
    }

    #[test]
    fn a_second_writer_is_locked_out() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let first = OutputDir::prepare(&target, false, &[]).unwrap();
        let e = OutputDir::prepare(&target, false, &[]).unwrap_err();
        assert!(matches!(e, OutputError::Locked { .. }), "{e}");
        drop(first);
        OutputDir::prepare(&target, false, &[]).unwrap();
    }

    #[test]
    fn temporary_paths_are_kept_out_of_messages() {
        let e = tempfile::Builder::new()
            .tempfile_in("/nonexistent-folder")
            .unwrap_err();
        assert!(e.to_string().contains("nonexistent-folder"), "{e}");
        assert!(!plain(e).to_string().contains("nonexistent-folder"));
    }
}
