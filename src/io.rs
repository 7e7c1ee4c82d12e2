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

/// Longest file name (bytes) of one path component (Linux NAME_MAX).
pub const NAME_MAX: usize = 255;

/// Bytes of the target's name kept in a temporary name: the rest of
/// [`NAME_MAX`] holds `.`, `.tmp-`, the process id (≤ 10 digits), the
/// thread id (≤ 20) and the counter (≤ 20) with their dashes.
const TEMP_NAME_KEEP: usize = NAME_MAX - 60;

/// The output path that means standard output (`-`, for every output flag).
pub const STDOUT: &str = "-";

/// True when `path` is `-`: standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == STDOUT
}

/// The output gate: every write that must not be cut in half holds it
/// shared ([`signals_deferred`]); the `validate` binary's signal thread
/// takes it exclusively before it ends the process on SIGTERM or SIGINT
/// ([`hold_writes`]).
///
/// The one named exception to "no process-global mutable state" (issue
/// 24; allow-listed in the architecture test): a signal ends the whole
/// process, whichever thread is writing, so what it waits for must be
/// visible to every thread; passing a handle instead would thread it
/// through every writer of the crate (scenes, harness, snapshots) for no
/// gain. It holds no data, only orders a write before the end of the
/// process, and without the signal thread nobody takes it exclusively.
static WRITE_GATE: std::sync::RwLock<()> = std::sync::RwLock::new(());

/// Run `f` as one write that a SIGTERM or SIGINT waits for (a snapshot
/// frame; a temporary file, its data and its rename): in the `validate`
/// binary such a signal ends the process only between such writes, so an
/// output is never left half-written and no temporary file is left. Not
/// to be nested.
pub fn signals_deferred<T>(f: impl FnOnce() -> T) -> T {
    let _shared = WRITE_GATE
        .read()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    f()
}

/// Wait until no write of [`signals_deferred`] is in progress and hold
/// off new ones while the guard lives (the signal thread's, before it
/// ends the process).
pub fn hold_writes() -> std::sync::RwLockWriteGuard<'static, ()> {
    WRITE_GATE
        .write()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Write `data` to standard output and flush it.
///
/// # Errors
/// The underlying write error (a closed pipe ends the process by SIGPIPE
/// in the `validate` binary, which restores the default action).
pub fn write_stdout(data: &[u8]) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(data)?;
    out.flush()
}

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
                let next = if t.is_absolute() {
                    t
                } else {
                    match p.parent() {
                        Some(d) => d.join(t),
                        None => t,
                    }
                };
                // A kernel "magic" link (`/proc/self/fd/1` → `pipe:[123]`,
                // the target of `/dev/stdout` and of `>(…)`) names no path,
                // but opening the link itself reaches the pipe or socket:
                // the link is then the target (written through).
                if std::fs::symlink_metadata(&next).is_err()
                    && std::fs::metadata(&p).is_ok_and(|m| !m.is_file() && !m.is_dir())
                {
                    return Ok(p);
                }
                p = next;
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
    let mut name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    // The temporary name must be legal wherever the target's is (at most
    // NAME_MAX = 255 bytes): a long name is cut (on a character boundary)
    // to leave room for the `.`, `.tmp-PID-THREAD-K` suffix.
    if name.len() > TEMP_NAME_KEEP {
        let mut cut = TEMP_NAME_KEEP;
        while !name.is_char_boundary(cut) {
            cut -= 1;
        }
        name.truncate(cut);
    }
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
    if is_stdout(path) {
        return write_stdout(data);
    }
    let target = resolve(path)?;
    match target_kind(&target) {
        TargetKind::Directory => Err(is_a_directory(path)),
        TargetKind::Special => {
            let mut f = std::fs::OpenOptions::new().write(true).open(&target)?;
            f.write_all(data)?;
            f.flush()
        }
        kind => signals_deferred(|| {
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
        }),
    }
}

/// Standard output as a file (a duplicate of descriptor 1).
///
/// # Errors
/// Descriptor 1 is closed.
pub fn stdout_file() -> std::io::Result<std::fs::File> {
    use std::os::fd::AsFd;
    Ok(std::fs::File::from(
        std::io::stdout().as_fd().try_clone_to_owned()?,
    ))
}

/// Folders where no new file or folder is ever created: the kernel's
/// device and process trees. An existing device there (`/dev/null`,
/// `/dev/stdout`) is written through; a new name there (`/dev/null_plots`,
/// `/dev/x.json`) is refused.
pub const DEVICE_FOLDERS: [&str; 3] = ["/dev", "/proc", "/sys"];

/// True when the (absolute, canonical) `folder` is one of
/// [`DEVICE_FOLDERS`] or below one.
fn is_device_folder(folder: &Path) -> bool {
    DEVICE_FOLDERS.iter().any(|d| folder.starts_with(d))
}

/// The canonical form of `path` (which need not exist): its nearest
/// existing ancestor canonicalised, with the missing rest appended.
pub fn canonical(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let mut rest = Vec::new();
    let mut a = abs.as_path();
    loop {
        if let Ok(c) = std::fs::canonicalize(a) {
            let mut c = c;
            for r in rest.iter().rev() {
                c.push(r);
            }
            return c;
        }
        match (a.parent(), a.file_name()) {
            (Some(p), Some(n)) => {
                rest.push(n.to_os_string());
                a = p;
            }
            _ => return abs,
        }
    }
}

/// Refuse a new name (file or folder) to be created below a device folder,
/// and a name component longer than [`NAME_MAX`].
fn check_new_name(
    target: &Path,
    bad: &dyn Fn(String) -> InvalidParameter,
) -> Result<(), InvalidParameter> {
    if let Some(c) = target
        .components()
        .map(|c| c.as_os_str().len())
        .find(|&l| l > NAME_MAX)
    {
        return Err(bad(format!(
            "a path whose every name has at most {NAME_MAX} bytes (one has {c})"
        )));
    }
    let folder = canonical(&folder_of(target));
    if is_device_folder(&folder) {
        return Err(bad(format!(
            "a path outside the device folders {} (only an existing device there is written through; {} does not exist)",
            DEVICE_FOLDERS.join(", "),
            target.display()
        )));
    }
    Ok(())
}

/// Check, before any computation, that `path` can be written by
/// [`write_atomic`]: `-` (standard output) passes; symlinks resolve, the
/// target is not a directory, an existing regular file is writable, a new
/// file is not created below a device folder ([`DEVICE_FOLDERS`]), every
/// name has at most [`NAME_MAX`] bytes, and the folder exists (or can be
/// created) and accepts a new (temporary) file. Devices and FIFOs pass
/// (they are written through).
///
/// # Errors
/// [`InvalidParameter`] naming `flag` and saying what is wrong.
pub fn check_output_file(
    flag: impl Into<crate::Param>,
    path: &Path,
) -> Result<(), InvalidParameter> {
    let flag = flag.into();
    if is_stdout(path) {
        return Ok(());
    }
    let bad = |why: String| InvalidParameter::new(flag.clone(), path.display(), why);
    if path.as_os_str().is_empty() {
        return Err(bad("a file path (empty; `-` is standard output)".into()));
    }
    let target = resolve(path).map_err(|e| bad(format!("a writable file path ({e})")))?;
    match target_kind(&target) {
        TargetKind::Directory => Err(bad("a file path, not a directory".into())),
        TargetKind::Special => Ok(()),
        kind => {
            check_new_name(&target, &bad)?;
            if kind == TargetKind::Regular
                && std::fs::metadata(&target).is_ok_and(|m| m.permissions().readonly())
            {
                return Err(bad("a writable file (this one is read-only)".into()));
            }
            probe_folder(&target, &bad)
        }
    }
}

/// Check that a new file can be created in the folder of `target` (or, if
/// that folder is missing, in its nearest existing ancestor).
fn probe_folder(
    target: &Path,
    bad: &dyn Fn(String) -> InvalidParameter,
) -> Result<(), InvalidParameter> {
    let folder = folder_of(target);
    let probe_dir = if folder.is_dir() {
        folder
    } else {
        let a = existing_ancestor(target);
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

/// Check that an output *folder* `path` can be used: an existing folder
/// that accepts new files, or one that can be created (its nearest
/// existing ancestor is a writable folder, not below a device folder).
///
/// # Errors
/// [`InvalidParameter`] naming `flag`.
pub fn check_output_dir(
    flag: impl Into<crate::Param>,
    path: &Path,
) -> Result<(), InvalidParameter> {
    let flag = flag.into();
    let bad = |why: String| InvalidParameter::new(flag.clone(), path.display(), why);
    if is_stdout(path) {
        return Err(bad(
            "a folder (`-`, standard output, is for file outputs)".into()
        ));
    }
    if path.as_os_str().is_empty() {
        return Err(bad("a folder path (empty)".into()));
    }
    let target = resolve(path).map_err(|_| bad("a usable folder (broken symbolic link)".into()))?;
    match target_kind(&target) {
        TargetKind::Directory => probe_folder(&target.join("probe"), &bad),
        TargetKind::Missing => {
            check_new_name(&target, &bad)?;
            if existing_ancestor(&target).is_dir() {
                probe_folder(&target.join("probe"), &bad)
            } else {
                Err(bad("a folder path (a parent is not a folder)".into()))
            }
        }
        _ => Err(bad("a folder (this path is a file)".into())),
    }
}

/// Write the file `name` of an output folder `dir`: `dir/name` by
/// [`write_atomic`] (the folder created if missing), or, when `dir` is `-`,
/// to standard output after a `# file: NAME` line (the files of a folder
/// one after another).
///
/// # Errors
/// The underlying i/o error.
pub fn write_in_folder(dir: &Path, name: &str, data: &[u8]) -> std::io::Result<PathBuf> {
    if is_stdout(dir) {
        let mut text = format!("# file: {name}\n").into_bytes();
        text.extend_from_slice(data);
        write_stdout(&text)?;
        return Ok(dir.to_path_buf());
    }
    let path = dir.join(name);
    write_atomic(&path, data)?;
    Ok(path)
}

/// What an output of an [`OutputPlan`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One file (`-`: standard output).
    File,
    /// A folder of files.
    Folder,
    /// A folder of files, or `-`: the files one after another on standard
    /// output.
    FolderOrStdout,
}

/// Where an output or input really goes, for collision checks.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Identity {
    /// An existing file system object (device and inode).
    Node(u64, u64),
    /// A path that does not exist yet (canonical form).
    Path(PathBuf),
    /// The null device, or a descriptor that cannot be examined: never
    /// a collision.
    Sink,
}

fn identity(path: &Path) -> Identity {
    use std::os::unix::fs::MetadataExt;
    let meta = if is_stdout(path) {
        stdout_file().and_then(|f| f.metadata())
    } else {
        std::fs::metadata(path)
    };
    match meta {
        Ok(m) => {
            let null = std::fs::metadata("/dev/null").ok();
            if null.is_some_and(|n| n.rdev() == m.rdev() && m.rdev() != 0) {
                Identity::Sink
            } else {
                Identity::Node(m.dev(), m.ino())
            }
        }
        Err(_) if is_stdout(path) => Identity::Sink,
        Err(_) => Identity::Path(canonical(&resolve(path).unwrap_or_else(|_| path.into()))),
    }
}

/// One planned output or input.
#[derive(Debug, Clone)]
struct Planned {
    flag: crate::Param,
    path: PathBuf,
    shape: Shape,
    /// Another output with the same flag pair may share its path (a
    /// checkpoint written over the one it resumed).
    may_share: Option<crate::Param>,
}

impl Planned {
    /// `flag (path)`, as an error message names another path.
    fn named(&self) -> String {
        format!("{} ({})", self.flag, self.path.display())
    }

    /// The error that this path is refused: it should be `allowed`.
    fn refused(&self, allowed: String) -> InvalidParameter {
        InvalidParameter::new(self.flag.clone(), self.path.display(), allowed)
    }
}

/// Every output path of one command, derived ones (the plot folder)
/// included, and its input paths, checked together before any
/// computation ([`OutputPlan::check`]): each output can be written
/// ([`check_output_file`], [`check_output_dir`]); no two outputs are the
/// same file or stream (after following symbolic links; the null device
/// excepted); no output is an input or lies below an input folder.
#[derive(Debug, Clone, Default)]
pub struct OutputPlan {
    outputs: Vec<Planned>,
    inputs: Vec<Planned>,
}

impl OutputPlan {
    /// An empty plan.
    pub fn new() -> Self {
        Self::default()
    }

    /// Plan an output file (`-`: standard output).
    pub fn file(&mut self, flag: impl Into<crate::Param>, path: &Path) -> &mut Self {
        self.outputs.push(Planned {
            flag: flag.into(),
            path: path.to_path_buf(),
            shape: Shape::File,
            may_share: None,
        });
        self
    }

    /// Plan the command's standard output (a result printed when no file
    /// is named); `what` names it in messages.
    pub fn stdout(&mut self, what: impl Into<crate::Param>) -> &mut Self {
        self.file(what, Path::new(STDOUT))
    }

    /// Plan an output folder.
    pub fn folder(
        &mut self,
        flag: impl Into<crate::Param>,
        path: &Path,
        shape: Shape,
    ) -> &mut Self {
        self.outputs.push(Planned {
            flag: flag.into(),
            path: path.to_path_buf(),
            shape,
            may_share: None,
        });
        self
    }

    /// Plan an input (file or folder) that no output may overwrite; an
    /// output of flag `may_share` may be the same file (a checkpoint
    /// written over the checkpoint it resumed).
    pub fn input(
        &mut self,
        flag: impl Into<crate::Param>,
        path: &Path,
        may_share: Option<crate::Param>,
    ) -> &mut Self {
        self.inputs.push(Planned {
            flag: flag.into(),
            path: path.to_path_buf(),
            shape: Shape::File,
            may_share,
        });
        self
    }

    /// Check the plan (see the type's doc).
    ///
    /// # Errors
    /// [`InvalidParameter`] naming the flag of the first offending output.
    pub fn check(&self) -> Result<(), InvalidParameter> {
        for o in &self.outputs {
            match o.shape {
                Shape::File => check_output_file(o.flag.clone(), &o.path)?,
                Shape::FolderOrStdout if is_stdout(&o.path) => {}
                Shape::Folder | Shape::FolderOrStdout => {
                    check_output_dir(o.flag.clone(), &o.path)?;
                }
            }
        }
        let ids: Vec<Identity> = self.outputs.iter().map(|o| identity(&o.path)).collect();
        for (i, a) in self.outputs.iter().enumerate() {
            for (j, b) in self.outputs.iter().enumerate().skip(i + 1) {
                if ids[i] != Identity::Sink && ids[i] == ids[j] {
                    return Err(b.refused(format!(
                        "a path different from that of the other output {}: two outputs on one path would lose one",
                        a.named()
                    )));
                }
            }
        }
        for inp in &self.inputs {
            let in_id = identity(&inp.path);
            let in_canon = canonical(&resolve(&inp.path).unwrap_or_else(|_| inp.path.clone()));
            let in_folder = std::fs::metadata(&inp.path).is_ok_and(|m| m.is_dir());
            for (o, id) in self.outputs.iter().zip(&ids) {
                if inp.may_share.as_ref() == Some(&o.flag) {
                    continue;
                }
                let same = *id != Identity::Sink && *id == in_id;
                let below = in_folder
                    && !is_stdout(&o.path)
                    && canonical(&resolve(&o.path).unwrap_or_else(|_| o.path.clone()))
                        .starts_with(&in_canon);
                if same || below {
                    return Err(o.refused(format!(
                        "an output path that is not the input {}{}",
                        inp.named(),
                        if below && !same { " nor inside it" } else { "" }
                    )));
                }
            }
        }
        Ok(())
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
