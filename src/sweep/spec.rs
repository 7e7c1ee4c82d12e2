//! The sweep specification (TOML or JSON) and its deterministic points.
//!
//! ```toml
//! name = "fig8"                 # [A-Za-z0-9_-]+
//! setting = "main"              # "main" (thermal inner wall) or "swapped"
//! mu = 0.92                     # disk–disk restitution
//! r_int = 22.0                  # inner radius R_int in d
//! t_wall = 1.0                  # optional, thermal wall temperature (default 1)
//! mu_wall = 0.99                # optional, restitution of the non-thermal wall (default elastic)
//! tc = 1e-5                     # optional, TC-model duration (default md::config::TC_DEFAULT)
//! warmup_cpp = 1000.0           # collisions per particle before sampling
//! cpp = 3000.0                  # measured collisions per particle
//! sample_every_cpp = 150.0      # optional (default 150, the paper's)
//! p1_bin_width = 0.02           # optional (default 0.02)
//! kmax = 5                      # optional, spectrum modes (default 5)
//! bins = 20                     # optional, radial bins (default 20)
//! observables = ["p1", "spectrum"]
//! seeds = [1, 2, 3]
//! n_range = [527, 7800]         # optional: drop grid points with N outside
//!
//! [axes]
//! omega = [1.5, 2.0, 3.0]
//! f = [0.05, 0.1]               # exactly one of f (the paper's f, converted to N) or n
//! ```
//!
//! # Points
//! The grid is the product Ω × density × seed, enumerated in this fixed
//! order (Ω outermost, seed innermost, each axis in the order given),
//! after dropping densities whose N falls outside `n_range`. Point
//! `index` is its position in that list (0-based). Shard `I/N` (0 ≤ I < N)
//! takes the points with `index % N == I` (round-robin, so that shards
//! get a similar mix of cheap small-N and expensive large-N points).
//!
//! Every field is checked before anything runs: unknown keys, wrong types,
//! values out of range and grid points the engine would refuse are
//! [`InvalidParameter`]s naming the field (exit code 2).
use crate::InvalidParameter;
use crate::hydro::annular::WallSetting;
use crate::md::config::{self, TC_DEFAULT};
use crate::md::observables::{ObservableKind, PlanSpec, RunPlan};
use crate::md::{Domain, MdConfig};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::Path;

/// The axes of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axes {
    /// Aspect ratios Ω.
    pub omega: Vec<f64>,
    /// Numbers of disks N (exclusive with `f`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<Vec<usize>>,
    /// The paper's f = N/(π n_c R_int² (Ω² − 1)), rounded to the nearest N
    /// (exclusive with `n`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f: Option<Vec<f64>>,
}

fn default_t_wall() -> f64 {
    1.0
}
fn default_tc() -> f64 {
    TC_DEFAULT
}
fn default_sample() -> f64 {
    150.0
}
fn default_p1_width() -> f64 {
    0.02
}
fn default_kmax() -> usize {
    5
}
fn default_bins() -> usize {
    20
}
fn default_setting() -> WallSetting {
    WallSetting::Main
}

/// A sweep specification (see the module doc for the file format).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Name of the sweep.
    pub name: String,
    /// Wall setting.
    #[serde(default = "default_setting")]
    pub setting: WallSetting,
    /// Disk–disk restitution μ.
    pub mu: f64,
    /// Inner wall radius R_int in d.
    pub r_int: f64,
    /// Thermal wall temperature T_w.
    #[serde(default = "default_t_wall")]
    pub t_wall: f64,
    /// Restitution of the non-thermal wall (absent: elastic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_wall: Option<f64>,
    /// TC-model duration t_c.
    #[serde(default = "default_tc")]
    pub tc: f64,
    /// Warm-up, collisions per particle.
    pub warmup_cpp: f64,
    /// Measured length, collisions per particle.
    pub cpp: f64,
    /// Sampling interval, collisions per particle.
    #[serde(default = "default_sample")]
    pub sample_every_cpp: f64,
    /// P_1 histogram bin width.
    #[serde(default = "default_p1_width")]
    pub p1_bin_width: f64,
    /// Largest spectrum mode K.
    #[serde(default = "default_kmax")]
    pub kmax: usize,
    /// Radial bins (profile, temperature, pressure).
    #[serde(default = "default_bins")]
    pub bins: usize,
    /// Observable names (`validate md run --observe` names but `snapshots`).
    pub observables: Vec<String>,
    /// Seeds; each grid point is run once per seed.
    pub seeds: Vec<u64>,
    /// Keep only grid points with `n_range[0] ≤ N ≤ n_range[1]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_range: Option<[usize; 2]>,
    /// The grid.
    pub axes: Axes,
}

/// One point of the sweep: a single MD run.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Position in the enumeration (0-based).
    pub index: usize,
    /// Ω.
    pub omega: f64,
    /// N.
    pub n: usize,
    /// The paper's f of this N.
    pub f: f64,
    /// The seed.
    pub seed: u64,
    /// The engine configuration.
    pub config: MdConfig,
}

/// A shard `I/N` of a sweep: the points [`balance`] assigns to shard I,
/// so that every shard has about the same expected cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// I, 0-based.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep (`0/1`).
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` with 0 ≤ I < N.
    ///
    /// # Errors
    /// [`InvalidParameter`] `--shard` for anything else.
    pub fn parse(s: &str) -> Result<Self, InvalidParameter> {
        let bad = || {
            InvalidParameter::new(
                crate::Param::Shard,
                s,
                "I/N with integers 0 ≤ I < N (0-based I)",
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        if count > MAX_SHARDS {
            return Err(InvalidParameter::new(
                crate::Param::Shard,
                s,
                format!(
                    "I/N with 0 ≤ I < N ≤ {MAX_SHARDS} (the most points a sweep may have; more shards than points leave shards empty)"
                ),
            ));
        }
        Ok(Self { index, count })
    }

    /// The indices of `points` this shard owns ([`balance`]), ascending.
    pub fn owned(&self, points: &[Point], plan_cpp: f64) -> Vec<usize> {
        let costs: Vec<f64> = points.iter().map(|p| expected_cost(p, plan_cpp)).collect();
        balance(&costs, self.count)
            .iter()
            .enumerate()
            .filter(|(_, s)| **s == self.index)
            .map(|(i, _)| points[i].index)
            .collect()
    }
}

/// Expected cost of a point in disk–disk collisions: N (warm-up + run
/// length in collisions per particle). The engine's time per collision
/// depends little on N (cell lists), so this is proportional to the run
/// time; points of one sweep differ by the ratio of their N (15× in the
/// paper's grid).
pub fn expected_cost(p: &Point, cpp_total: f64) -> f64 {
    p.n as f64 * cpp_total
}

/// Static shards balanced by expected cost: the shard of each point
/// (`costs[i]` of point i), by longest-processing-time-first: points in
/// order of decreasing cost (ties: lower index first) each go to the shard
/// with the least total so far (ties: lower shard). Deterministic, and the
/// heaviest shard is within 4/3 of the optimum (Graham 1969). With
/// `count = 1` every point is in shard 0.
///
/// Work and memory are O(P log P) for P points, whatever `count`: shards
/// beyond the P-th never receive a point (each point goes to the lowest
/// empty shard before any shard gets a second), so only min(count, P)
/// shards are kept, in a heap ordered by (load, shard).
pub fn balance(costs: &[f64], count: usize) -> Vec<usize> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    /// A shard's load with f64's total order.
    #[derive(PartialEq)]
    struct Load(f64);
    impl Eq for Load {}
    impl PartialOrd for Load {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Load {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            self.0.total_cmp(&o.0)
        }
    }
    let count = count.max(1).min(costs.len().max(1));
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    // The least-loaded shard, ties to the lower shard: the linear scan's
    // choice (the first s with a strictly smaller load wins).
    let mut heap: BinaryHeap<Reverse<(Load, usize)>> =
        (0..count).map(|s| Reverse((Load(0.0), s))).collect();
    let mut out = vec![0usize; costs.len()];
    for i in order {
        let Some(Reverse((Load(load), best))) = heap.pop() else {
            break;
        };
        out[i] = best;
        heap.push(Reverse((Load(load + costs[i]), best)));
    }
    out
}

/// Most points a sweep spec may describe (Ω values × densities × seeds),
/// each an MD run; also the most shards.
pub const MAX_POINTS: usize = 100_000;

/// Most shards `--shard I/N` may name ([`MAX_POINTS`]: more shards than
/// points would be empty).
pub const MAX_SHARDS: usize = MAX_POINTS;

fn field(
    name: &str,
    value: impl std::fmt::Display,
    allowed: impl Into<String>,
) -> InvalidParameter {
    InvalidParameter::new(format!("spec.{name}"), value, allowed)
}

impl SweepSpec {
    /// Read a spec file: JSON if the name ends in `.json`, TOML otherwise.
    ///
    /// # Errors
    /// [`InvalidParameter`] `SPEC` for an unreadable or malformed file (the
    /// parser's message names the key), or any error of [`SweepSpec::validate`].
    pub fn read(path: &Path) -> Result<Self, InvalidParameter> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            InvalidParameter::new(
                "SPEC",
                path.display(),
                format!("a readable spec file ({e})"),
            )
        })?;
        let json = path.extension().is_some_and(|e| e == "json");
        Self::parse(&text, json).map_err(|mut e| {
            if e.param.name() == "SPEC" {
                e.value = match e.value.strip_prefix("(line ") {
                    Some(line) => format!("{} (line {line}", path.display()),
                    None => path.display().to_string(),
                };
            }
            e
        })
    }

    /// Parse spec text (TOML, or JSON when `json`), then validate.
    ///
    /// # Errors
    /// As [`SweepSpec::read`].
    pub fn parse(text: &str, json: bool) -> Result<Self, InvalidParameter> {
        let spec: SweepSpec = if json {
            serde_json::from_str(text).map_err(|e| {
                InvalidParameter::new("SPEC", "(json)", format!("a sweep spec: {e}"))
            })?
        } else {
            toml::from_str(text).map_err(|e| toml_error(text, &e))?
        };
        spec.validate()?;
        Ok(spec)
    }

    /// The observables as a set.
    ///
    /// # Errors
    /// [`InvalidParameter`] `spec.observables` for an unknown name,
    /// `snapshots`, or an empty list.
    pub fn observable_set(&self) -> Result<BTreeSet<ObservableKind>, InvalidParameter> {
        const ALLOWED: &str = "a non-empty list from energy, profile, temperature, pressure, spectrum, p1, com (snapshots are not available in sweeps)";
        let mut set = BTreeSet::new();
        for o in &self.observables {
            let k = ObservableKind::parse_list(o).map_err(|_| field("observables", o, ALLOWED))?;
            if k.len() != 1 || k.contains(&ObservableKind::Snapshots) {
                return Err(field("observables", o, ALLOWED));
            }
            set.extend(k);
        }
        if set.is_empty() {
            return Err(field("observables", "[]", ALLOWED));
        }
        Ok(set)
    }

    /// The run plan shared by every point, as asked for (each point checks
    /// it against its own configuration, [`RunPlan::new`]).
    ///
    /// # Errors
    /// As [`SweepSpec::observable_set`].
    pub fn plan(&self) -> Result<PlanSpec, InvalidParameter> {
        Ok(PlanSpec {
            warmup_cpp: self.warmup_cpp,
            cpp: self.cpp,
            sample_every_cpp: self.sample_every_cpp,
            sample_every_time: None,
            observe: self.observable_set()?,
            bins: self.bins,
            kmax: self.kmax,
            p1_bin_width: self.p1_bin_width,
            snapshots: None,
            snapshot_every: 1,
            max_velocity_samples: PlanSpec::default().max_velocity_samples,
        })
    }

    fn domain(&self, omega: f64) -> Domain {
        match self.setting {
            WallSetting::Main => Domain::main_setting(self.r_int, omega, self.t_wall, self.mu_wall),
            WallSetting::Swapped => {
                Domain::swapped_setting(self.r_int, omega, self.t_wall, self.mu_wall)
            }
        }
    }

    /// The hydrostatic loss parameter Λ = (2π/3)(1 − μ)(R_int/d)² (paper Sec. II).
    pub fn lambda(&self) -> f64 {
        crate::units::lambda_of(self.mu, self.r_int)
    }

    /// Check every field and every grid point.
    ///
    /// # Errors
    /// [`InvalidParameter`] naming the field (`spec.name`, `spec.mu`,
    /// `spec.axes.omega`, ...) and its allowed range.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        self.check_name()?;
        self.check_physics()?;
        self.check_seeds()?;
        self.check_grid_size()?;
        self.check_omega_axis()?;
        self.check_density_axis()?;
        self.check_n_range()?;
        self.check_points()
    }

    /// `name`: a non-empty `[A-Za-z0-9_-]+`.
    fn check_name(&self) -> Result<(), InvalidParameter> {
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(field("name", &self.name, "a non-empty [A-Za-z0-9_-]+ name"));
        }
        Ok(())
    }

    /// μ, μ_w, R_int (also against the largest Ω's R_ext) and T_w.
    fn check_physics(&self) -> Result<(), InvalidParameter> {
        let in01 = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 && x <= 1.0 {
                Ok(())
            } else {
                Err(field(name, x, "0 < value ≤ 1"))
            }
        };
        in01("mu", self.mu)?;
        if let Some(m) = self.mu_wall {
            in01("mu_wall", m)?;
        }
        if !(self.r_int.is_finite() && self.r_int >= config::R_INT_MIN) {
            return Err(field(
                "r_int",
                self.r_int,
                format!("R_int ≥ {} (finite)", config::R_INT_MIN),
            ));
        }
        let largest_omega = self.axes.omega.iter().copied().fold(1.0, f64::max);
        let r_ext = self.r_int * largest_omega;
        if r_ext.is_nan() || r_ext > config::R_EXT_MAX {
            return Err(field(
                "r_int",
                self.r_int,
                format!(
                    "R_int · max(axes.omega) ≤ {} d (the cell grid of the (2 R_ext)² frame must stay below {:.1} GB)",
                    config::R_EXT_MAX,
                    config::GRID_BYTES_MAX / 1e9
                ),
            ));
        }
        let (lo, hi) = config::T_WALL_RANGE;
        if !(self.t_wall.is_finite() && (lo..=hi).contains(&self.t_wall)) {
            return Err(field("t_wall", self.t_wall, "1e-6 ≤ T_w ≤ 1e6"));
        }
        Ok(())
    }

    /// `seeds`: a non-empty list of distinct seeds.
    fn check_seeds(&self) -> Result<(), InvalidParameter> {
        if self.seeds.is_empty() {
            return Err(field("seeds", "[]", "a non-empty list of distinct seeds"));
        }
        let mut distinct: BTreeSet<u64> = BTreeSet::new();
        if let Some(dup) = self.seeds.iter().find(|s| !distinct.insert(**s)) {
            // The repeated value only: the list itself may be long.
            return Err(field(
                "seeds",
                format!("{dup} (repeated; {} seeds)", self.seeds.len()),
                "distinct seeds",
            ));
        }
        Ok(())
    }

    /// The grid (Ω × density × seed) has at most [`MAX_POINTS`] points.
    fn check_grid_size(&self) -> Result<(), InvalidParameter> {
        let per_omega = match (&self.axes.n, &self.axes.f) {
            (Some(n), _) => n.len(),
            (_, Some(f)) => f.len(),
            _ => 0,
        };
        let grid = (self.axes.omega.len() as f64) * (per_omega as f64) * (self.seeds.len() as f64);
        if grid > MAX_POINTS as f64 {
            return Err(field(
                "axes",
                format!(
                    "{} Ω × {per_omega} densities × {} seeds = {grid:.3e} points",
                    self.axes.omega.len(),
                    self.seeds.len()
                ),
                format!(
                    "at most {MAX_POINTS} points (each one an MD run; the list of points is held in memory)"
                ),
            ));
        }
        Ok(())
    }

    /// `axes.omega`: a non-empty list of distinct Ω, each at least the MD
    /// configuration's least Ω at this R_int (one bound, one message).
    fn check_omega_axis(&self) -> Result<(), InvalidParameter> {
        let lo = config::omega_min(self.r_int);
        let omega_range = format!(
            "Ω ≥ {lo} at r_int = {} (finite; room for the disk centres between the walls)",
            self.r_int
        );
        if self.axes.omega.is_empty() {
            return Err(field(
                "axes.omega",
                "[]",
                format!("a non-empty list of {omega_range}"),
            ));
        }
        for &o in &self.axes.omega {
            if !(o.is_finite() && o >= lo) {
                return Err(field("axes.omega", o, omega_range));
            }
        }
        if has_duplicates(&self.axes.omega) {
            return Err(field(
                "axes.omega",
                brief(&self.axes.omega),
                "distinct values",
            ));
        }
        Ok(())
    }

    /// Exactly one density axis: `axes.n` (distinct N ≥ 1) or `axes.f`
    /// (distinct finite f > 0), non-empty.
    fn check_density_axis(&self) -> Result<(), InvalidParameter> {
        match (&self.axes.n, &self.axes.f) {
            (Some(n), None) => {
                if n.is_empty() || n.contains(&0) {
                    return Err(field("axes.n", brief(n), "a non-empty list of N ≥ 1"));
                }
                let d: BTreeSet<usize> = n.iter().copied().collect();
                if d.len() != n.len() {
                    return Err(field("axes.n", brief(n), "distinct values"));
                }
            }
            (None, Some(f)) => {
                if f.is_empty() {
                    return Err(field("axes.f", "[]", "a non-empty list of f > 0"));
                }
                for &x in f {
                    if !(x.is_finite() && x > 0.0) {
                        return Err(field("axes.f", x, "f > 0 (finite)"));
                    }
                }
                if has_duplicates(f) {
                    return Err(field("axes.f", brief(f), "distinct values"));
                }
            }
            _ => {
                return Err(field(
                    "axes",
                    "n and f both or neither",
                    "exactly one density axis: axes.n (disks) or axes.f (the paper's f)",
                ));
            }
        }
        Ok(())
    }

    /// `n_range`: N_min ≤ N_max.
    fn check_n_range(&self) -> Result<(), InvalidParameter> {
        if let Some([lo, hi]) = self.n_range
            && lo > hi
        {
            return Err(field(
                "n_range",
                format!("[{lo}, {hi}]"),
                "[N_min, N_max] with N_min ≤ N_max",
            ));
        }
        Ok(())
    }

    /// The plan and every point's configuration, as the engine checks
    /// them; at least one point is left after `n_range`.
    fn check_points(&self) -> Result<(), InvalidParameter> {
        let plan = self.plan()?;
        let points = self.points()?;
        if points.is_empty() {
            return Err(field(
                "n_range",
                format!("{:?}", self.n_range),
                "a range keeping at least one grid point",
            ));
        }
        for p in &points {
            RunPlan::new(plan.clone(), &p.config)
                .map_err(|e| field(&plan_field(&e.param), e.value, e.allowed))?;
        }
        Ok(())
    }

    /// Every point, in enumeration order (see the module doc).
    ///
    /// # Errors
    /// [`InvalidParameter`] `spec.axes` naming the grid point whose
    /// configuration the engine refuses (e.g. ν above the placeable limit).
    pub fn points(&self) -> Result<Vec<Point>, InvalidParameter> {
        let mut out = Vec::new();
        for &omega in &self.axes.omega {
            let ns: Vec<usize> = match (&self.axes.n, &self.axes.f) {
                (Some(n), _) => n.clone(),
                (_, Some(f)) => f
                    .iter()
                    .map(|&x| {
                        config::n_from_f(x, self.r_int, omega).map_err(|e| {
                            field(
                                "axes.f",
                                x,
                                format!("a density giving a valid N at Ω = {omega} ({e})"),
                            )
                        })
                    })
                    .collect::<Result<_, _>>()?,
                _ => Vec::new(),
            };
            // f values that round to the same N would run the same point
            // twice (and count as two agreeing seeds in the merge).
            if let Some(f) = &self.axes.f {
                for (i, a) in ns.iter().enumerate() {
                    if let Some(j) = ns[..i].iter().position(|b| b == a) {
                        return Err(field(
                            "axes.f",
                            format!("[{}, {}]", f[j], f[i]),
                            format!("values giving distinct N (both give N = {a} at Ω = {omega})"),
                        ));
                    }
                }
            }
            for n in ns {
                if let Some([lo, hi]) = self.n_range
                    && !(lo..=hi).contains(&n)
                {
                    continue;
                }
                for &seed in &self.seeds {
                    let cfg = MdConfig::new(self.domain(omega), n, self.mu, seed)
                        .and_then(|c| c.with_tc(self.tc))
                        .map_err(|e| {
                            field(
                                "axes",
                                format!("(Ω = {omega}, N = {n})"),
                                format!("grid points the engine accepts: {e}"),
                            )
                        })?;
                    out.push(Point {
                        index: out.len(),
                        omega,
                        n,
                        f: crate::units::f_of_n(n, self.r_int, omega),
                        seed,
                        config: cfg,
                    });
                }
            }
        }
        Ok(out)
    }

    /// The canonical JSON of the spec (defaults filled in, fixed key order).
    pub fn canonical_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a spec is serialisable") + "\n"
    }

    /// SHA-256 of [`SweepSpec::canonical_json`], hex: identifies the sweep
    /// in every point file so that points of different sweeps never mix.
    pub fn digest(&self) -> String {
        use sha2::{Digest, Sha256};
        Sha256::digest(self.canonical_json().as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }
}

/// A TOML error as one line naming the key: `spec.KEY` (with its table,
/// e.g. `spec.axes.f`), the line it is on, and the parser's message
/// without the source excerpt.
fn toml_error(text: &str, e: &toml::de::Error) -> InvalidParameter {
    let msg = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    // a key named in the message: unknown field `x`, missing field `x`
    let quoted = msg
        .split('`')
        .nth(1)
        .filter(|_| msg.contains("field `"))
        .map(str::to_string);
    let mut table = String::new();
    let mut line_no = None;
    let mut line_key = None;
    if let Some(span) = e.span() {
        let start = span.start.min(text.len());
        let line = text[..start].matches('\n').count();
        line_no = Some(line + 1);
        for l in text.lines().take(line + 1) {
            let t = l.trim();
            if t.starts_with('[') && t.ends_with(']') {
                table = t.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            }
        }
        // a value of the wrong type or range: the key on that line (a
        // syntax error names the file and line instead)
        let data_error = [
            "invalid type",
            "invalid value",
            "invalid length",
            "unknown variant",
        ]
        .iter()
        .any(|p| msg.starts_with(p));
        line_key = text
            .lines()
            .nth(line)
            .filter(|_| data_error)
            .and_then(|l| l.split_once('='))
            .map(|(k, _)| k.trim().trim_matches('"').to_string())
            .filter(|k| !k.is_empty());
    }
    let key = match quoted.or(line_key) {
        Some(k) if table.is_empty() => k,
        Some(k) => format!("{table}.{k}"),
        None => String::new(),
    };
    let name = if key.is_empty() {
        "SPEC".to_string()
    } else {
        format!("spec.{key}")
    };
    let value = match line_no {
        Some(l) if !msg.starts_with("missing field") => format!("(line {l})"),
        _ => "(toml)".to_string(),
    };
    InvalidParameter::new(name, value, format!("a valid sweep spec entry ({msg})"))
}

/// The spec field of a run-plan parameter reported by the plan check.
fn plan_field(p: &crate::Param) -> String {
    use crate::Param;
    match p {
        Param::WarmupCpp => "warmup_cpp".into(),
        Param::Cpp => "cpp".into(),
        Param::SampleEveryCpp => "sample_every_cpp".into(),
        Param::Bins => "bins".into(),
        Param::Kmax => "kmax".into(),
        Param::P1BinWidth => "p1_bin_width".into(),
        Param::Observe => "observables".into(),
        Param::N => "axes".into(),
        other => other.name().to_string(),
    }
}

/// A list for a message: its first 8 values, then how many there are (a
/// spec may hold thousands; a message stays one short line).
fn brief<T: std::fmt::Debug>(v: &[T]) -> String {
    const SHOWN: usize = 8;
    if v.len() <= SHOWN {
        return format!("{v:?}");
    }
    let head: Vec<String> = v[..SHOWN].iter().map(|x| format!("{x:?}")).collect();
    format!("[{}, … ({} values)]", head.join(", "), v.len())
}

fn has_duplicates(x: &[f64]) -> bool {
    let mut v: Vec<f64> = x.to_vec();
    v.sort_by(f64::total_cmp);
    v.windows(2).any(|w| w[0] == w[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: &str = r#"
name = "tiny"
mu = 0.9
r_int = 5.0
warmup_cpp = 10.0
cpp = 40.0
sample_every_cpp = 5.0
observables = ["p1"]
seeds = [1, 2]
[axes]
omega = [2.0, 3.0]
n = [20, 30, 40]
"#;

    #[test]
    fn points_are_enumerated_omega_density_seed() {
        let s = SweepSpec::parse(TINY, false).unwrap();
        let p = s.points().unwrap();
        assert_eq!(p.len(), 12);
        assert_eq!((p[0].omega, p[0].n, p[0].seed), (2.0, 20, 1));
        assert_eq!((p[1].omega, p[1].n, p[1].seed), (2.0, 20, 2));
        assert_eq!((p[2].omega, p[2].n, p[2].seed), (2.0, 30, 1));
        assert_eq!((p[6].omega, p[6].n, p[6].seed), (3.0, 20, 1));
        assert!(p.iter().enumerate().all(|(i, q)| q.index == i));
    }

    #[test]
    fn shards_partition_the_points() {
        let sh: Vec<Shard> = (0..3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        let s = SweepSpec::parse(TINY, false).unwrap();
        let p = s.points().unwrap();
        let mut all: Vec<usize> = sh.iter().flat_map(|x| x.owned(&p, 1.0)).collect();
        all.sort_unstable();
        assert_eq!(all, (0..p.len()).collect::<Vec<_>>());
        // Balanced by cost (N = 20, 30, 40, each twice per Ω): every shard
        // carries 2 × (20 + 30 + 40) · 2 / 3 = 120; modulo 3 would give
        // shard loads 180, 180, 180 only by luck of this grid's order.
        let load = |x: &Shard| x.owned(&p, 1.0).iter().map(|&i| p[i].n).sum::<usize>();
        let loads: Vec<usize> = sh.iter().map(load).collect();
        assert_eq!(loads.iter().sum::<usize>(), 4 * 90);
        assert!(
            loads.iter().max().unwrap() - loads.iter().min().unwrap() <= 20,
            "{loads:?}"
        );
        for bad in ["3/3", "1/0", "a/2", "2", "-1/2"] {
            assert_eq!(
                Shard::parse(bad).unwrap_err().param,
                crate::Param::Shard,
                "{bad}"
            );
        }
    }

    #[test]
    fn balance_is_longest_first_and_beats_modulo_on_skewed_costs() {
        // Costs 15, 1, 1, 1, 15, 1, 1, 1 on 2 shards: modulo gives 17 / 19
        // (fine here) but on 4 costs 15, 15, 1, 1 modulo 2 gives 16 / 16;
        // take a case where modulo is bad: 15, 1, 15, 1 → modulo 30 / 2.
        let c = [15.0, 1.0, 15.0, 1.0];
        let a = balance(&c, 2);
        assert_eq!(a, vec![0, 0, 1, 1]);
        assert_eq!(balance(&c, 1), vec![0; 4]);
        assert_eq!(balance(&[], 3), Vec::<usize>::new());
        // Deterministic ties: equal costs fill shards in order.
        assert_eq!(balance(&[1.0; 5], 2), vec![0, 1, 0, 1, 0]);
    }

    #[test]
    fn bad_fields_are_named() {
        let cases = [
            ("mu = 0.9", "mu = 1.5", "spec.mu"),
            (
                "observables = [\"p1\"]",
                "observables = [\"entropy\"]",
                "spec.observables",
            ),
            (
                "observables = [\"p1\"]",
                "observables = [\"snapshots\"]",
                "spec.observables",
            ),
            ("seeds = [1, 2]", "seeds = [1, 1]", "spec.seeds"),
            ("omega = [2.0, 3.0]", "omega = [0.5]", "spec.axes.omega"),
            ("cpp = 40.0", "cpp = -1.0", "spec.cpp"),
            ("n = [20, 30, 40]", "n = [20]\nf = [0.1]", "spec.axes"),
            ("n = [20, 30, 40]", "n = [20000]", "spec.axes"),
            // parse errors name the key too (issue 13 item 14)
            ("mu = 0.9", "mu = 0.9\nmu_typo = 1", "spec.mu_typo"),
            ("mu = 0.9", "mu = \"high\"", "spec.mu"),
        ];
        for (from, to, name) in cases {
            let text = TINY.replace(from, to);
            let e = SweepSpec::parse(&text, false).unwrap_err();
            assert_eq!(e.param.name(), name, "{to}: {e}");
        }
    }

    #[test]
    fn f_axis_and_n_range() {
        let text = TINY
            .replace("n = [20, 30, 40]", "f = [0.1, 0.2]")
            .replace("seeds = [1, 2]", "seeds = [7]\nn_range = [0, 60]");
        let s = SweepSpec::parse(&text, false).unwrap();
        let p = s.points().unwrap();
        // Ω = 2: N = 0.1·π n_c 25·3 = 27.2 → 27, 54; Ω = 3: 73, 145 (dropped).
        let ns: Vec<usize> = p.iter().map(|q| q.n).collect();
        assert_eq!(ns, vec![27, 54]);
        assert!((p[0].f - 0.1).abs() < 0.01);
    }
}
