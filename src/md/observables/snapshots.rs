//! `snapshots`: extended-XYZ frames, read in full by ASE and OVITO.
//!
//! One frame per `every` samples (annulus shown; numbers in Rust's
//! shortest round-trip form):
//! ```text
//! N
//! Lattice="2R_ext 0 0 0 2R_ext 0 0 0 1" Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:momenta:R:3:masses:R:1:radius:R:1 Time=t pbc="F F F" dimensions=2 geometry=annulus centre="R_ext R_ext 0" R_int=… R_ext=… Omega=… N=… mu=… mu_w=… setting=main inner_wall=thermal T_w=1 outer_wall=elastic seed=… t_c=… units=d_m_T0
//! X id x y 0 vx vy 0 vx vy 0 1 0.5
//! ...
//! ```
//! * The cell has its origin at 0 (ASE ignores an `Origin` key), so in the
//!   annulus the positions are shifted by (R_ext, R_ext): the annulus
//!   centre is `centre=` and every disk lies inside the 2R_ext × 2R_ext
//!   cell. The periodic box is L × L from 0 (pbc T T F), positions as in
//!   the engine.
//! * Velocities twice: `velo` is the name OVITO maps to its Velocity
//!   property, `momenta` (with `masses` = 1, m = 1) is what ASE's reader
//!   turns into `get_velocities()` (ASE stores an unknown `velo` as a
//!   plain array and reports zero velocities).
//! * `id` (0-based disk index, the same disk in every frame; OVITO's
//!   Particle Identifier) and `radius` = ½ (d = 1; OVITO's Radius).
//! * Species `X` (ASE's dummy element, atomic mass 1).
//! * The header carries the run: R_int, R_ext, Ω, N, μ, μ_w (the
//!   restitution of the non-thermal wall, 1 when elastic), the setting
//!   (`main`: thermal inner wall, `swapped`: thermal outer wall, `other`),
//!   each wall, the seed and t_c. Lengths in d, time in d (m/T_0)^½.
//! * 2-D: z = 0 and the third cell vector is a unit thickness with pbc F,
//!   `dimensions=2`. OVITO's reader detects a 2-D cell only from a
//!   two-column `pos`, which ASE refuses (it needs three), so in OVITO set
//!   `data.cell_.is2D = True` (README, "Snapshots").
//!
//! The file is written as the run goes: each frame is appended whole (one
//! write, with SIGTERM and SIGINT held back until it is done,
//! [`crate::io::signals_deferred`]), so a run that is stopped leaves a
//! valid file of the complete frames so far. A fresh run starts the file
//! anew at its first frame. A resumed run (`--resume`) with the same file
//! continues it: the file is cut back to the frames the checkpoint had
//! written (later frames of the killed run are written again, identically)
//! and the new frames are appended, so the file equals the uninterrupted
//! run's. With a different file, it holds the frames of the resumed part
//! only.
use super::{Region, RunError};
use crate::md::sample::{Observer, SampleView};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Writes frames.
#[derive(Debug, Serialize, Deserialize)]
pub struct SnapshotsObserver {
    region: Region,
    path: PathBuf,
    every: usize,
    seen: u64,
    frames: u64,
    #[serde(skip)]
    out: Option<std::fs::File>,
    error: Option<String>,
    /// Run description for the frame header ([`frame_meta`]); empty in
    /// checkpoints written before it existed.
    #[serde(default)]
    meta: String,
    /// Bytes of the frames written so far (what a resume keeps of the
    /// file); 0 in checkpoints written before it existed.
    #[serde(default)]
    bytes: u64,
}

impl Clone for SnapshotsObserver {
    /// A clone does not share the open file: it opens it again on its
    /// next frame (a checkpoint's copy, continued by a resume).
    fn clone(&self) -> Self {
        Self {
            region: self.region,
            path: self.path.clone(),
            every: self.every,
            seen: self.seen,
            frames: self.frames,
            out: None,
            error: self.error.clone(),
            meta: self.meta.clone(),
            bytes: self.bytes,
        }
    }
}

/// `observables.snapshots`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SnapshotsResult {
    /// The file written.
    pub file: String,
    /// Number of frames in it.
    pub frames: u64,
}

/// A temporary sibling of `path` (see [`crate::io::temp_path`]).
pub fn temp_path(path: &Path) -> PathBuf {
    crate::io::temp_path(path)
}

/// Write `data` to `path` with [`crate::io::write_atomic`] (symlinks
/// followed, regular files replaced atomically, devices and FIFOs written
/// through). An existing regular `path` survives any failure unchanged.
///
/// # Errors
/// [`RunError::Io`] naming the file.
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), RunError> {
    crate::io::write_atomic(path, data).map_err(|source| RunError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// The run description of the frame header (key=value pairs, ASE's and
/// OVITO's comment-line syntax): geometry, N, μ, the walls, μ_w, the
/// setting, the seed and t_c.
pub fn frame_meta(cfg: &crate::md::MdConfig) -> String {
    use crate::md::{Domain, WallKind};
    let wall = |w: &WallKind| match *w {
        WallKind::Thermal { temperature } => ("thermal".to_string(), Some(temperature), 1.0),
        WallKind::Elastic => ("elastic".to_string(), None, 1.0),
        WallKind::Inelastic { mu_wall } => ("inelastic".to_string(), None, mu_wall),
    };
    let tail = format!(
        "N={} mu={} seed={} t_c={} units=d_m_T0",
        cfg.n(),
        cfg.mu(),
        cfg.seed(),
        cfg.tc()
    );
    match cfg.domain() {
        Domain::Annulus {
            r_int,
            omega,
            inner,
            outer,
        } => {
            let (ik, it, imu) = wall(inner);
            let (ok, ot, omu) = wall(outer);
            let (setting, mu_w) = match (it, ot) {
                (Some(_), None) => ("main", omu),
                (None, Some(_)) => ("swapped", imu),
                _ => ("other", if imu != 1.0 { imu } else { omu }),
            };
            let t_w = it.or(ot).map(|t| format!(" T_w={t}")).unwrap_or_default();
            format!(
                "R_int={r_int} R_ext={} Omega={omega} mu_w={mu_w} setting={setting} inner_wall={ik} outer_wall={ok}{t_w} {tail}",
                r_int * omega
            )
        }
        Domain::PeriodicBox { side } => format!("L={side} setting=box {tail}"),
    }
}

/// One extended-XYZ frame without a run description (see [`frame_with`]).
pub fn frame(region: Region, time: f64, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> String {
    frame_with(region, "", time, pos, vel)
}

/// One extended-XYZ frame (module doc), `meta` ([`frame_meta`]) appended
/// to the header. Positions are engine coordinates (annulus centre at 0);
/// in the annulus they are written shifted by (R_ext, R_ext).
pub fn frame_with(
    region: Region,
    meta: &str,
    time: f64,
    pos: &[[f64; 2]],
    vel: &[[f64; 2]],
) -> String {
    use std::fmt::Write as _;
    let (lx, shift, pbc, geometry) = match region {
        Region::Annulus { r_ext, .. } => (2.0 * r_ext, r_ext, "F F F", "annulus"),
        Region::PeriodicBox { side } => (side, 0.0, "T T F", "box"),
    };
    let mut s = String::with_capacity(96 * pos.len() + 400);
    let _ = writeln!(s, "{}", pos.len());
    let _ = write!(
        s,
        "Lattice=\"{lx} 0 0 0 {lx} 0 0 0 1\" Properties={PROPERTIES} Time={time} pbc=\"{pbc}\" dimensions=2 geometry={geometry} centre=\"{shift} {shift} 0\""
    );
    if !meta.is_empty() {
        let _ = write!(s, " {meta}");
    }
    s.push('\n');
    for (id, (p, v)) in pos.iter().zip(vel).enumerate() {
        let (x, y) = (p[0] + shift, p[1] + shift);
        let _ = writeln!(
            s,
            "X {id} {x} {y} 0 {vx} {vy} 0 {vx} {vy} 0 1 0.5",
            vx = v[0],
            vy = v[1]
        );
    }
    s
}

/// The per-disk columns (module doc).
pub const PROPERTIES: &str =
    "species:S:1:id:I:1:pos:R:3:velo:R:3:momenta:R:3:masses:R:1:radius:R:1";

/// The value of `key=` in a frame's comment line: a bare word or a
/// double-quoted string (quotes removed).
pub fn header_value<'a>(comment: &'a str, key: &str) -> Option<&'a str> {
    let mut rest = comment;
    let pat = format!("{key}=");
    loop {
        let at = rest.find(&pat)?;
        let before_ok = at == 0 || rest.as_bytes()[at - 1] == b' ';
        let after = &rest[at + pat.len()..];
        if before_ok {
            return Some(match after.strip_prefix('"') {
                Some(q) => &q[..q.find('"')?],
                None => after.split(' ').next().unwrap_or(""),
            });
        }
        rest = after;
    }
}

/// One frame read back from an extended-XYZ text written by [`frame`].
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The frame's own text (count line, comment line, one line per disk),
    /// a complete single-frame extended-XYZ file.
    pub text: String,
    /// The `Time=` of the comment line.
    pub time: f64,
    /// Disk centres (x, y) in engine coordinates (annulus centre at 0: the
    /// header's `centre=` subtracted).
    pub positions: Vec<[f64; 2]>,
}

/// The last complete frame of an extended-XYZ text written by [`frame`]
/// (frames one after another, as the observer writes them).
///
/// # Errors
/// A message naming the line that is not a frame of that format (a count
/// line, a comment line with `Time=`, then `X id x y z ...` lines), or
/// "no frame" for an empty text.
pub fn last_frame(text: &str) -> Result<Frame, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut at = 0usize;
    let mut last = None;
    while at < lines.len() {
        let count: usize = lines[at].trim().parse().map_err(|_| {
            format!(
                "line {}: expected a disk count, found {:?}",
                at + 1,
                lines[at]
            )
        })?;
        let end = at + 2 + count;
        if end > lines.len() {
            return Err(format!(
                "line {}: frame of {count} disks is truncated ({} lines left)",
                at + 1,
                lines.len() - at
            ));
        }
        last = Some((at, count));
        at = end;
    }
    let (start, count) = last.ok_or_else(|| "no frame".to_string())?;
    let comment = lines[start + 1];
    let time = header_value(comment, "Time")
        .and_then(|t| t.parse::<f64>().ok())
        .ok_or_else(|| format!("line {}: no Time= in the comment line", start + 2))?;
    let centre: Vec<f64> = match header_value(comment, "centre") {
        Some(c) => c
            .split(' ')
            .map(|x| x.parse::<f64>())
            .collect::<Result<_, _>>()
            .ok()
            .filter(|c: &Vec<f64>| c.len() == 3)
            .ok_or_else(|| format!("line {}: centre= is not three numbers", start + 2))?,
        None => vec![0.0; 3],
    };
    // Column of x: after `species` (and `id` when the frame has one).
    let skip = if comment.contains("species:S:1:id:I:1:pos") {
        2
    } else {
        1
    };
    let mut positions = Vec::with_capacity(count);
    for (k, line) in lines[start + 2..start + 2 + count].iter().enumerate() {
        let mut w = line.split_whitespace().skip(skip);
        let mut coord = || w.next().and_then(|x| x.parse::<f64>().ok());
        match (coord(), coord()) {
            (Some(x), Some(y)) => positions.push([x - centre[0], y - centre[1]]),
            _ => {
                return Err(format!(
                    "line {}: expected `X id x y ...`, found {line:?}",
                    start + 3 + k
                ));
            }
        }
    }
    let mut own = lines[start..start + 2 + count].join("\n");
    own.push('\n');
    Ok(Frame {
        text: own,
        time,
        positions,
    })
}

impl SnapshotsObserver {
    /// Frames of every `every`-th sample into `path` (started anew at the
    /// first frame).
    ///
    /// # Errors
    /// [`RunError::Invalid`] (`--snapshots`) if `path` cannot be written
    /// ([`crate::io::check_output_file`]).
    pub fn new(region: Region, path: &Path, every: usize) -> Result<Self, RunError> {
        crate::io::check_output_file(crate::Param::Snapshots, path)?;
        Ok(Self {
            region,
            path: path.to_path_buf(),
            every: every.max(1),
            seen: 0,
            frames: 0,
            out: None,
            error: None,
            meta: String::new(),
            bytes: 0,
        })
    }

    /// The observer of a resumed run writing `path`: the checkpoint's own
    /// (`self`) continued when `path` is its file (the file is cut back to
    /// the checkpoint's frames and appended to; its `every` is kept, the
    /// plan's must match), else a fresh one for `path` with the same
    /// region and header.
    ///
    /// # Errors
    /// [`RunError::Invalid`] (`--snapshots`) when `path` cannot be written,
    /// or is the checkpoint's file but holds fewer bytes than the frames
    /// the checkpoint had written.
    pub fn continued(&self, path: &Path, every: usize) -> Result<Self, RunError> {
        let same = crate::io::canonical(&crate::io::resolve(path).unwrap_or_else(|_| path.into()))
            == crate::io::canonical(
                &crate::io::resolve(&self.path).unwrap_or_else(|_| self.path.clone()),
            );
        if !same || self.every != every.max(1) || crate::io::is_stdout(path) {
            let mut fresh = Self::new(self.region, path, every)?;
            fresh.set_meta(self.meta.clone());
            return Ok(fresh);
        }
        crate::io::check_output_file(crate::Param::Snapshots, path)?;
        let target = crate::io::resolve(path).unwrap_or_else(|_| path.into());
        if crate::io::target_kind(&target) == crate::io::TargetKind::Regular || self.bytes > 0 {
            let len = std::fs::metadata(&target).map_or(0, |m| m.len());
            if crate::io::target_kind(&target) != crate::io::TargetKind::Special && len < self.bytes
            {
                return Err(crate::InvalidParameter::new(
                    crate::Param::Snapshots,
                    path.display(),
                    format!(
                        "the checkpoint's snapshot file with its {} frames ({} bytes) to append to; it has {len} bytes (give another file to hold the resumed frames only)",
                        self.frames, self.bytes
                    ),
                )
                .into());
            }
        }
        let mut c = self.clone();
        c.path = path.to_path_buf();
        c.error = None;
        Ok(c)
    }

    /// Describe the run in every frame's header ([`frame_meta`]).
    pub fn set_meta(&mut self, meta: String) {
        self.meta = meta;
    }

    /// The run description of the frame headers.
    pub fn meta(&self) -> &str {
        &self.meta
    }

    /// The region the frames describe.
    pub fn region(&self) -> Region {
        self.region
    }

    /// The file written, and how many frames it holds. A run without a
    /// frame leaves an empty file (created now).
    ///
    /// # Errors
    /// [`RunError::Io`] for any write error during the run or now.
    pub fn finish(&mut self) -> Result<SnapshotsResult, RunError> {
        let io = |path: &Path, source| RunError::Io {
            path: path.display().to_string(),
            source,
        };
        if let Some(e) = &self.error {
            return Err(io(&self.path, std::io::Error::other(e.clone())));
        }
        if self.out.is_none() {
            self.open().map_err(|e| io(&self.path, e))?;
        }
        self.out = None;
        Ok(SnapshotsResult {
            file: self.path.display().to_string(),
            frames: self.frames,
        })
    }

    /// Open the file for appending: standard output, a device or FIFO as
    /// it is; a regular file (or a new one) cut to the frames written so
    /// far ([`Self::bytes`]: 0 in a fresh run).
    fn open(&mut self) -> std::io::Result<()> {
        use std::io::{Seek, SeekFrom};
        if crate::io::is_stdout(&self.path) {
            self.out = Some(crate::io::stdout_file()?);
            return Ok(());
        }
        let target = crate::io::resolve(&self.path)?;
        let f = match crate::io::target_kind(&target) {
            crate::io::TargetKind::Special => {
                std::fs::OpenOptions::new().write(true).open(&target)?
            }
            crate::io::TargetKind::Directory => {
                return Err(std::io::Error::other(format!(
                    "{} is a directory",
                    self.path.display()
                )));
            }
            _ => {
                if let Some(d) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(d)?;
                }
                let mut f = std::fs::OpenOptions::new()
                    .write(true)
                    .create(true)
                    .truncate(false)
                    .open(&target)?;
                f.set_len(self.bytes)?;
                f.seek(SeekFrom::End(0))?;
                f
            }
        };
        self.out = Some(f);
        Ok(())
    }

    fn write(&mut self, text: &str) -> std::io::Result<()> {
        use std::io::Write;
        if self.out.is_none() {
            self.open()?;
        }
        if let Some(f) = &mut self.out {
            crate::io::signals_deferred(|| f.write_all(text.as_bytes()))?;
            self.bytes += text.len() as u64;
        }
        Ok(())
    }
}

impl Observer for SnapshotsObserver {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        let take = self.seen.is_multiple_of(self.every as u64);
        self.seen += 1;
        if !take || self.error.is_some() {
            return;
        }
        let text = frame_with(self.region, &self.meta, v.time, v.positions, v.velocities);
        match self.write(&text) {
            Ok(()) => self.frames += 1,
            Err(e) => self.error = Some(e.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::observables::testing::view;
    use crate::md::sample::Accumulators;

    #[test]
    fn frames_parse_back_and_each_frame_is_written_at_once() {
        let dir = std::env::temp_dir().join(format!("ga-snap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.xyz");
        std::fs::write(&path, "old").unwrap();
        let region = Region::Annulus {
            r_int: 5.0,
            r_ext: 10.0,
        };
        let mut o = SnapshotsObserver::new(region, &path, 2).unwrap();
        let acc = Accumulators::default();
        let pos = [[6.0, 0.5], [-7.25, 1.0]];
        let vel = [[0.1, -0.2], [1e-3, 2.0]];
        for s in 0..5 {
            o.on_sample(&view(s as f64, &pos, &vel, &acc));
            // Each frame is in the file as soon as it is taken.
            let text = std::fs::read_to_string(&path).unwrap();
            assert_eq!(text.lines().count(), 4 * (s / 2 + 1), "sample {s}");
        }
        let r = o.finish().unwrap();
        assert_eq!(r.frames, 3);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3 * 4);
        assert_eq!(lines[0], "2");
        // Cell from the origin 0, positions shifted by R_ext = 10.
        assert!(lines[1].starts_with("Lattice=\"20 0 0 0 20 0 0 0 1\" Properties="));
        assert!(!lines[1].contains("Origin"));
        assert_eq!(header_value(lines[1], "centre"), Some("10 10 0"));
        assert_eq!(header_value(lines[1], "Time"), Some("0"));
        assert_eq!(header_value(lines[5], "Time"), Some("2"));
        let f: Vec<f64> = lines[3]
            .split_whitespace()
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(
            f,
            vec![
                1.0, 2.75, 11.0, 0.0, 1e-3, 2.0, 0.0, 1e-3, 2.0, 0.0, 1.0, 0.5
            ]
        );
        assert_eq!(last_frame(&text).unwrap().positions, pos.to_vec());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_write_replaces_whole_file() {
        let dir = std::env::temp_dir().join(format!("ga-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.json");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert!(write_atomic(&dir, b"x").is_err(), "a directory is refused");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
