//! The one writer of output files (every file the crate writes goes
//! through here: JSON, CSV, SVG, markdown, checkpoints, snapshots, sweep
//! point files, golden data).
//!
//! Rules:
//! * **Symlinks are followed** to their final target; the link itself is
//!   never replaced.
//! * **Regular files** (or a path that does not exist yet) are written
//!   atomically: a temporary sibling of the target, flushed and synced,
//!   then renamed over it. An existing file survives any failure unchanged
//!   and is never half-written; its permissions are kept.
//! * **Non-regular files** (character devices such as `/dev/null` or
//!   `/dev/stdout`, FIFOs, sockets) are written *through*: opened for
//!   writing and written in place. They are never replaced by a regular
//!   file. A write error there (e.g. `/dev/full`) is an i/o error.
//! * **Directories** are refused.
//! * **Missing folders are created** (like `mkdir -p`), for output files
//!   and output folders alike, across the whole CLI; [`check_output_file`]
//!   refuses a path whose nearest existing ancestor is not a writable
//!   folder.
//!
//! [`check_output_file`] checks a path against these rules before a
//! computation starts, so that an unwritable output is bad input (exit 2)
//! instead of a lost run.
use crate::InvalidParameter;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Longest chain of symbolic links followed.
const MAX_LINKS: usize = 40;

/// What a (resolved) output path is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// Does not exist yet.
    Missing,
    /// A regular file.
    Regular,
    /// A directory.
    Directory,
    /// Anything else (device, FIFO, socket): written through.
    Special,
}

/// Follow symbolic links of `path` to the final target (which need not
/// exist). A relative link is resolved against the folder of the link.
///
/// # Errors
/// A link chain longer than 40, or an unreadable link.
pub fn resolve(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let t = std::fs::read_link(&p)?;
                p = if t.is_absolute() {
                    t
                } else {
                    match p.parent() {
                        Some(d) => d.join(t),
                        None => t,
                    }
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// The kind of the (already resolved) `target`.
pub fn target_kind(target: &Path) -> TargetKind {
    match std::fs::metadata(target) {
        Err(_) => TargetKind::Missing,
        Ok(m) if m.is_file() => TargetKind::Regular,
        Ok(m) if m.is_dir() => TargetKind::Directory,
        Ok(_) => TargetKind::Special,
    }
}

/// The folder holding `target` (`.` for a bare file name).
fn folder_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Create the folder of `target` if it is missing.
fn create_folder_of(target: &Path) -> std::io::Result<()> {
    let folder = folder_of(target);
    if folder.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(&folder)
}

/// The nearest existing ancestor of `path` (`.` for a relative path with
/// no existing ancestor).
fn existing_ancestor(path: &Path) -> PathBuf {
    let mut a = path;
    while let Some(p) = a.parent() {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        if p.exists() {
            return p.to_path_buf();
        }
        a = p;
    }
    PathBuf::from(".")
}

/// A fresh temporary sibling of `target`: `.NAME.tmp-PID-THREAD-K` with
/// the first K for which nothing exists yet. Unique per process and thread
/// (the thread id is in the name) and per call within a thread (a name in
/// use exists), with no process-global counter.
pub fn temp_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let thread: String = format!("{:?}", std::thread::current().id())
        .chars()
        .filter(char::is_ascii_digit)
        .collect();
    let pid = std::process::id();
    let mut k = 0u64;
    loop {
        let p = target.with_file_name(format!(".{name}.tmp-{pid}-{thread}-{k}"));
        if p.symlink_metadata().is_err() {
            return p;
        }
        k += 1;
    }
}

fn is_a_directory(path: &Path) -> std::io::Error {
    std::io::Error::other(format!("{} is a directory", path.display()))
}

/// Write `data` to `path` by the rules of the module doc: symlinks
/// followed, regular files atomically replaced (temp + rename), devices and
/// FIFOs written through, directories refused.
///
/// # Errors
/// The underlying i/o error; an existing regular file is then unchanged.
pub fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    let target = resolve(path)?;
    match target_kind(&target) {
        TargetKind::Directory => Err(is_a_directory(path)),
        TargetKind::Special => {
            let mut f = std::fs::OpenOptions::new().write(true).open(&target)?;
            f.write_all(data)?;
            f.flush()
        }
        kind => {
            create_folder_of(&target)?;
            let tmp = temp_path(&target);
            let result = (|| {
                let mut f = std::fs::File::create(&tmp)?;
                f.write_all(data)?;
                if kind == TargetKind::Regular
                    && let Ok(m) = std::fs::metadata(&target)
                {
                    f.set_permissions(m.permissions())?;
                }
                f.sync_all()?;
                std::fs::rename(&tmp, &target)
            })();
            if result.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            result
        }
    }
}

/// An output file written incrementally and committed at the end
/// ([`AtomicFile::commit`]): a temporary sibling of the (resolved) target
/// for regular files, renamed over it on commit; for a device or FIFO the
/// data go to a temporary file in the system's temp folder and are copied
/// through on commit. Dropped without commit, the temporary file is removed
/// and the target is untouched.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    kind: TargetKind,
    tmp: PathBuf,
    out: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    /// Start writing `path`.
    ///
    /// # Errors
    /// A directory target; the temporary file cannot be created.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let target = resolve(path)?;
        let kind = target_kind(&target);
        if kind == TargetKind::Directory {
            return Err(is_a_directory(path));
        }
        let tmp = if kind == TargetKind::Special {
            temp_path(&std::env::temp_dir().join("granular-annulus-output"))
        } else {
            create_folder_of(&target)?;
            temp_path(&target)
        };
        let f = std::fs::File::create(&tmp)?;
        Ok(Self {
            target,
            kind,
            tmp,
            out: Some(std::io::BufWriter::new(f)),
        })
    }

    /// Append bytes.
    ///
    /// # Errors
    /// The underlying write error.
    pub fn write_all(&mut self, data: &[u8]) -> std::io::Result<()> {
        match &mut self.out {
            Some(w) => w.write_all(data),
            None => Err(std::io::Error::other("output already committed")),
        }
    }

    /// Flush, sync and put the data in place.
    ///
    /// # Errors
    /// The underlying i/o error (the target is then unchanged, except a
    /// device or FIFO that may have received part of the data).
    pub fn commit(mut self) -> std::io::Result<()> {
        let w = self
            .out
            .take()
            .ok_or_else(|| std::io::Error::other("output already committed"))?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()?;
        drop(f);
        let result = match self.kind {
            TargetKind::Special => (|| {
                let mut src = std::fs::File::open(&self.tmp)?;
                let mut dst = std::fs::OpenOptions::new().write(true).open(&self.target)?;
                std::io::copy(&mut src, &mut dst)?;
                dst.flush()
            })(),
            _ => {
                if self.kind == TargetKind::Regular
                    && let Ok(m) = std::fs::metadata(&self.target)
                {
                    let _ = std::fs::set_permissions(&self.tmp, m.permissions());
                }
                std::fs::rename(&self.tmp, &self.target)
            }
        };
        let _ = std::fs::remove_file(&self.tmp);
        result
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.is_some() {
            self.out = None;
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Check, before any computation, that `path` can be written by
/// [`write_atomic`]: symlinks resolve, the target is not a directory, an
/// existing regular file is writable, and its folder exists and accepts a
/// new (temporary) file. Devices and FIFOs pass (they are written through).
///
/// # Errors
/// [`InvalidParameter`] naming `flag` and saying what is wrong.
pub fn check_output_file(
    flag: impl Into<crate::Param>,
    path: &Path,
) -> Result<(), InvalidParameter> {
    let flag = flag.into();
    let bad = |why: String| InvalidParameter::new(flag.clone(), path.display(), why);
    let target = resolve(path).map_err(|e| bad(format!("a writable file path ({e})")))?;
    match target_kind(&target) {
        TargetKind::Directory => Err(bad("a file path, not a directory".into())),
        TargetKind::Special => Ok(()),
        kind => {
            if kind == TargetKind::Regular
                && std::fs::metadata(&target).is_ok_and(|m| m.permissions().readonly())
            {
                return Err(bad("a writable file (this one is read-only)".into()));
            }
            let folder = folder_of(&target);
            let probe_dir = if folder.is_dir() {
                folder
            } else {
                let a = existing_ancestor(&target);
                if !a.is_dir() {
                    return Err(bad(format!(
                        "a path whose folders exist or can be created ({} is not a folder)",
                        a.display()
                    )));
                }
                a
            };
            let probe = temp_path(&probe_dir.join("probe"));
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&probe)
            {
                Ok(_) => {
                    let _ = std::fs::remove_file(&probe);
                    Ok(())
                }
                Err(e) => Err(bad(format!(
                    "a file in a writable folder ({}: {e})",
                    probe_dir.display()
                ))),
            }
        }
    }
}

/// Check that an output *folder* `path` can be used: it is a directory or
/// can be created (its nearest existing ancestor is a directory).
///
/// # Errors
/// [`InvalidParameter`] naming `flag`.
pub fn check_output_dir(
    flag: impl Into<crate::Param>,
    path: &Path,
) -> Result<(), InvalidParameter> {
    let flag = flag.into();
    let bad = |why: &str| InvalidParameter::new(flag.clone(), path.display(), why);
    let target = resolve(path).map_err(|_| bad("a usable folder (broken symbolic link)"))?;
    match target_kind(&target) {
        TargetKind::Directory => Ok(()),
        TargetKind::Missing => {
            if existing_ancestor(&target).is_dir() {
                Ok(())
            } else {
                Err(bad("a folder path (a parent is not a folder)"))
            }
        }
        _ => Err(bad("a folder (this path is a file)")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("ga-io-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn regular_files_are_replaced_whole_and_symlinks_followed() {
        let d = dir("reg");
        let p = d.join("a.json");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        let link = d.join("link.json");
        std::os::unix::fs::symlink("a.json", &link).unwrap();
        write_atomic(&link, b"third").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&p).unwrap(), b"third");
        assert!(write_atomic(&d, b"x").is_err());
        assert!(
            check_output_file(crate::Param::Json, &p.join("x")).is_err(),
            "below a file"
        );
        assert!(check_output_file(crate::Param::Json, &d.join("new/sub/x")).is_ok());
        assert!(check_output_file(crate::Param::Json, &d).is_err());
        assert!(check_output_file(crate::Param::Json, &p).is_ok());
        let leftovers = std::fs::read_dir(&d).unwrap().count();
        assert_eq!(leftovers, 2, "no temporary files left");
        write_atomic(&d.join("new/sub/x.json"), b"y").unwrap();
        assert_eq!(std::fs::read(d.join("new/sub/x.json")).unwrap(), b"y");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn devices_are_written_through() {
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        assert!(
            std::fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device_like()
        );
        if Path::new("/dev/full").exists() {
            assert!(write_atomic(Path::new("/dev/full"), b"x").is_err());
        }
    }

    trait CharDev {
        fn is_char_device_like(&self) -> bool;
    }
    impl CharDev for std::fs::FileType {
        fn is_char_device_like(&self) -> bool {
            use std::os::unix::fs::FileTypeExt;
            self.is_char_device()
        }
    }
}
