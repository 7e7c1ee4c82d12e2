//! MD observables: opt-in [`Observer`]s fed by the engine's samples, each
//! producing its own serialisable result with block-averaged errors.
//!
//! | name (`--observe`) | module | result |
//! |---|---|---|
//! | `energy` | [`energy`] | kinetic-energy and collisions-per-particle series, ⟨E⟩ ± error |
//! | `profile` | [`profile`] | radial density n(r)/n_c per bin |
//! | `temperature` | [`temperature`] | T(r) per bin, global T, equipartition, velocity subsample |
//! | `pressure` | [`pressure`] | collisional-virial pressure (box or per bin), wall momentum fluxes, βP/n |
//! | `spectrum` | [`spectrum`] | ⟨A_k²⟩/a_0² for k = 1..K |
//! | `p1` | [`p1`] | histogram P_1 of A_1²/a_0², its maximum and width |
//! | `com` | [`com`] | centre-of-mass trajectory |
//! | `snapshots` | [`snapshots`] | extended-XYZ frames in a file |
//!
//! A run computes only the observables it is asked for ([`RunPlan::observe`]).
//! Every averaged number is a [`Scalar`] (mean, standard error, effective
//! sample count, integrated autocorrelation time, reliability flag) from
//! [`crate::stats`]. A run that leaves fewer than 2 samples is an error,
//! never a number without an error bar.
//!
//! # Radial bins
//! All radial observables share one grid ([`RadialBins`]): `bins` equal
//! bins in r spanning the centre-accessible region
//! R_int + ½ ≤ r ≤ R_ext − ½ (d = 1). `r` fields are bin centres in disk
//! diameters (origin at the annulus centre); `r_scaled` fields are the same
//! centres in units of R_int (the hydrostatic coordinate, 1 ≤ r ≤ Ω); the
//! hydrostatic comparison must remember that centres cannot reach the walls.
//! The engine's per-bin virial uses the same grid (contact points lie
//! between two centres, hence inside it).
use crate::InvalidParameter;
use crate::md::config::RadialGrid;
use crate::md::sample::{Observer, SampleView};
use crate::md::{Domain, MdConfig, MdError};
use crate::stats::{Estimate, StatsError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

pub mod com;
pub mod energy;
pub mod p1;
pub mod pressure;
pub mod profile;
pub mod snapshots;
pub mod spectrum;
pub mod temperature;

/// Close-packing density n_c = 2/√3 (d = 1).
pub const N_C: f64 = crate::md::config::N_CLOSE_PACKING;

/// Why a run with observables failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// An input outside its allowed range (exit code 2).
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// The engine failed.
    #[error(transparent)]
    Md(#[from] MdError),
    /// An observable cannot be estimated (e.g. fewer than 2 samples).
    #[error(
        "observable {observable}: {source}; run longer or sample more often (--cpp, --sample-every-cpp)"
    )]
    Statistics {
        /// The observable's name.
        observable: &'static str,
        /// The underlying statistics error.
        #[source]
        source: StatsError,
    },
    /// The engine did not deliver what an observer needs (a bug, not input).
    #[error("engine-observer contract violated: {0}")]
    Contract(String),
    /// Writing an output file failed.
    #[error("i/o error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
}

impl RunError {
    /// True for bad input (exit code 2): an invalid parameter, or an engine
    /// error that is the caller's input.
    pub fn is_invalid_input(&self) -> bool {
        match self {
            RunError::Invalid(_) => true,
            RunError::Md(e) => e.is_invalid_input(),
            _ => false,
        }
    }
}

/// Attach an observable name to a statistics error.
pub(crate) fn stat<T>(observable: &'static str, r: Result<T, StatsError>) -> Result<T, RunError> {
    r.map_err(|source| RunError::Statistics { observable, source })
}

/// The observables, by their `--observe` names. Closed set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObservableKind {
    /// `energy`.
    Energy,
    /// `profile`.
    Profile,
    /// `temperature`.
    Temperature,
    /// `pressure`.
    Pressure,
    /// `spectrum`.
    Spectrum,
    /// `p1`.
    P1,
    /// `com`.
    Com,
    /// `snapshots`.
    Snapshots,
}

impl ObservableKind {
    /// All kinds, in output order.
    pub const ALL: [ObservableKind; 8] = [
        ObservableKind::Energy,
        ObservableKind::Profile,
        ObservableKind::Temperature,
        ObservableKind::Pressure,
        ObservableKind::Spectrum,
        ObservableKind::P1,
        ObservableKind::Com,
        ObservableKind::Snapshots,
    ];

    /// The `--observe` name.
    pub fn name(self) -> &'static str {
        match self {
            ObservableKind::Energy => "energy",
            ObservableKind::Profile => "profile",
            ObservableKind::Temperature => "temperature",
            ObservableKind::Pressure => "pressure",
            ObservableKind::Spectrum => "spectrum",
            ObservableKind::P1 => "p1",
            ObservableKind::Com => "com",
            ObservableKind::Snapshots => "snapshots",
        }
    }

    /// Parse a comma-separated list (`energy,profile`); empty items are
    /// ignored, duplicates merged.
    ///
    /// # Errors
    /// [`InvalidParameter`] `--observe` for an unknown name.
    pub fn parse_list(list: &str) -> Result<BTreeSet<ObservableKind>, InvalidParameter> {
        let mut out = BTreeSet::new();
        for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            match Self::ALL.iter().find(|k| k.name() == item) {
                Some(k) => {
                    out.insert(*k);
                }
                None => {
                    return Err(InvalidParameter::new(
                        "--observe",
                        item,
                        "comma-separated names from energy, profile, temperature, pressure, spectrum, p1, com, snapshots",
                    ));
                }
            }
        }
        Ok(out)
    }

    /// Whether this observable needs an annulus (angles or radii about a
    /// fixed centre are meaningless in a periodic box).
    pub fn needs_annulus(self) -> bool {
        matches!(
            self,
            ObservableKind::Profile
                | ObservableKind::Spectrum
                | ObservableKind::P1
                | ObservableKind::Com
        )
    }
}

/// An averaged number: `{"value": x, "error": e, ...}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scalar {
    /// The mean.
    pub value: f64,
    /// Its block-averaged standard error.
    pub error: f64,
    /// Effective number of independent samples.
    pub n_eff: f64,
    /// Integrated autocorrelation time, in samples.
    pub tau_int: f64,
    /// False when the blocking found no plateau with ≥ 16 blocks.
    pub reliable: bool,
}

impl Scalar {
    /// From a statistics estimate.
    pub fn from_estimate(e: &Estimate) -> Self {
        Self {
            value: e.mean,
            error: e.error,
            n_eff: e.n_eff,
            tau_int: e.tau_int,
            reliable: e.reliable,
        }
    }

    /// `scale · estimate` (value and error scaled; counts unchanged).
    pub fn scaled(e: &Estimate, scale: f64) -> Self {
        Self {
            value: e.mean * scale,
            error: e.error * scale.abs(),
            ..Self::from_estimate(e)
        }
    }

    /// Block average of a series.
    ///
    /// # Errors
    /// [`RunError::Statistics`] for fewer than 2 samples.
    pub fn of_series(observable: &'static str, x: &[f64]) -> Result<Self, RunError> {
        Ok(Self::from_estimate(&stat(
            observable,
            crate::stats::block_average(x),
        )?))
    }
}

/// A radial profile: `{"r": [...], "value": [...], "error": [...]}` plus
/// `r_scaled` (= r / R_int), `r_edges` (bin edges in d) and `reliable`.
/// `value`/`error` are `null` in bins that no disk ever visited when the
/// quantity is a per-disk average (temperature, reduced pressure).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RadialProfile {
    /// Bin centres in disk diameters.
    pub r: Vec<f64>,
    /// Bin centres in units of R_int (the hydrostatic coordinate).
    pub r_scaled: Vec<f64>,
    /// Bin edges in disk diameters (`r.len() + 1` values).
    pub r_edges: Vec<f64>,
    /// Mean per bin.
    pub value: Vec<Option<f64>>,
    /// Standard error per bin.
    pub error: Vec<Option<f64>>,
    /// Per-bin reliability flag of the error.
    pub reliable: Vec<bool>,
    /// Per-bin effective number of independent samples.
    pub n_eff: Vec<Option<f64>>,
}

impl RadialProfile {
    /// Assemble from per-bin estimates (`None` for an undefined bin).
    pub fn from_estimates(bins: &RadialBins, est: &[Option<Estimate>], scale: f64) -> Self {
        Self {
            r: bins.centres(),
            r_scaled: bins.centres().iter().map(|r| r / bins.r_int).collect(),
            r_edges: bins.grid.edges(),
            value: est
                .iter()
                .map(|e| e.as_ref().map(|e| e.mean * scale))
                .collect(),
            error: est
                .iter()
                .map(|e| e.as_ref().map(|e| e.error * scale.abs()))
                .collect(),
            reliable: est
                .iter()
                .map(|e| e.as_ref().is_some_and(|e| e.reliable))
                .collect(),
            n_eff: est.iter().map(|e| e.as_ref().map(|e| e.n_eff)).collect(),
        }
    }
}

/// The geometry an observer needs, from the engine's [`Domain`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Region {
    /// Annulus R_int ≤ r ≤ R_ext about the origin.
    Annulus {
        /// Inner wall radius.
        r_int: f64,
        /// Outer wall radius.
        r_ext: f64,
    },
    /// Periodic square box [0, L)².
    PeriodicBox {
        /// Side L.
        side: f64,
    },
}

impl Region {
    /// From the engine's domain.
    pub fn of(domain: &Domain) -> Self {
        match *domain {
            Domain::Annulus { r_int, omega, .. } => Region::Annulus {
                r_int,
                r_ext: r_int * omega,
            },
            Domain::PeriodicBox { side } => Region::PeriodicBox { side },
        }
    }
}

/// Equal-width radial bins over the centre-accessible region
/// R_int + ½ ≤ r ≤ R_ext − ½ (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RadialBins {
    /// The grid (shared with the engine's per-bin virial).
    pub grid: RadialGrid,
    /// Inner wall radius R_int (for `r_scaled`).
    pub r_int: f64,
}

/// Centres that fall outside the accessible region by less than this (1e-9 d)
/// (round-off of a disk touching a wall) are counted in the edge bin.
const EDGE_SLACK: f64 = 1e-9;

impl RadialBins {
    /// `bins` bins for walls at `r_int`, `r_ext`.
    ///
    /// # Errors
    /// [`InvalidParameter`] `--bins` if `bins` is 0, or the walls leave no
    /// accessible region.
    pub fn new(r_int: f64, r_ext: f64, bins: usize) -> Result<Self, InvalidParameter> {
        if bins == 0 || bins > 100_000 {
            return Err(InvalidParameter::new("--bins", bins, "1 ≤ bins ≤ 100000"));
        }
        let (lo, hi) = (r_int + 0.5, r_ext - 0.5);
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(InvalidParameter::new(
                "--omega",
                r_ext / r_int,
                "walls at least one diameter apart",
            ));
        }
        Ok(Self {
            grid: RadialGrid {
                r_lo: lo,
                r_hi: hi,
                bins,
            },
            r_int,
        })
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.grid.bins
    }

    /// Always false (a grid has at least one bin).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Bin centres (arithmetic midpoints) in d.
    pub fn centres(&self) -> Vec<f64> {
        self.grid
            .edges()
            .windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .collect()
    }

    /// Bin areas π (r_{k+1}² − r_k²).
    pub fn areas(&self) -> Vec<f64> {
        self.grid
            .edges()
            .windows(2)
            .map(|w| std::f64::consts::PI * (w[1] * w[1] - w[0] * w[0]))
            .collect()
    }

    /// Bin of radius `r`; the upper edge belongs to the last bin and
    /// centres within 1e-9 d outside go to the edge bins. `None`
    /// for a centre truly outside (an engine bug the observer reports).
    pub fn bin_of(&self, r: f64) -> Option<usize> {
        let g = &self.grid;
        if r >= g.r_lo - EDGE_SLACK && r < g.r_lo {
            return Some(0);
        }
        if r >= g.r_hi && r <= g.r_hi + EDGE_SLACK {
            return Some(g.bins - 1);
        }
        g.bin_of(r)
    }
}

/// A sample view's per-sample increments, shared by observers that need
/// differences of the cumulative accumulators.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Previous {
    /// Time of the previous sample.
    pub time: f64,
    /// Accumulators at the previous sample.
    pub acc: crate::md::sample::Accumulators,
}

/// What a run should do and observe (everything but the engine config).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunPlan {
    /// Warm-up length in collisions per particle (no samples before it).
    pub warmup_cpp: f64,
    /// Measured length after the warm-up, in collisions per particle.
    pub cpp: f64,
    /// Sampling interval in collisions per particle (paper: 150).
    pub sample_every_cpp: f64,
    /// Sampling interval in time instead (units of d/√(T_0/m)); when set,
    /// `sample_every_cpp` is not used. Samples at fixed times carry no
    /// collision-count bias: sampling right after every C-th collision
    /// raises the measured kinetic temperature of an elastic gas by
    /// T_0/(2N) (VALIDATION.md, check 1), sampling at fixed times does not.
    #[serde(default)]
    pub sample_every_time: Option<f64>,
    /// Observables to compute.
    pub observe: BTreeSet<ObservableKind>,
    /// Number of radial bins (profile, temperature, pressure).
    pub bins: usize,
    /// Largest azimuthal mode K of the spectrum.
    pub kmax: usize,
    /// Bin width of the P_1 histogram in A_1²/a_0².
    pub p1_bin_width: f64,
    /// File for the extended-XYZ frames (needed by `snapshots`).
    pub snapshots: Option<std::path::PathBuf>,
    /// Write a frame every this many samples (≥ 1).
    pub snapshot_every: usize,
    /// Bound on the number of stored velocity components for the KS test.
    pub max_velocity_samples: usize,
}

impl Default for RunPlan {
    /// Warm-up 1000 cpp, 3000 cpp measured, a sample every 150 cpp (paper),
    /// observe energy only, 20 bins, K = 5, P_1 bin width 0.02, a snapshot
    /// every sample, at most 20 000 velocity samples.
    fn default() -> Self {
        Self {
            warmup_cpp: 1000.0,
            cpp: 3000.0,
            sample_every_cpp: 150.0,
            sample_every_time: None,
            observe: [ObservableKind::Energy].into_iter().collect(),
            bins: 20,
            kmax: 5,
            p1_bin_width: 0.02,
            snapshots: None,
            snapshot_every: 1,
            max_velocity_samples: 20_000,
        }
    }
}

/// Smallest P_1 histogram bin width (4·10⁶ bins over A_1²/a_0² ∈ [0, 4];
/// a width of 1e-300 overflowed the bin count).
pub const P1_BIN_WIDTH_MIN: f64 = 1e-6;

/// Largest run length a plan may request: (warm-up + measured) · N
/// disk–disk collisions (about a core-year at 3·10⁶ collisions/s; keeps
/// every collision count far inside u64 and exact in f64).
pub const MAX_RUN_COLLISIONS: f64 = 1e14;

/// Most samples a plan may request (each observer keeps per-sample series,
/// up to a few hundred numbers per sample with radial bins).
pub const MAX_SAMPLES: f64 = 1e6;

/// Upper bound on the collision frequency per disk, in units of √T_max
/// (T_max the hottest of the thermal wall and the initial temperature),
/// used to bound the number of time-spaced samples from the run length:
/// the Enskog rate 2√π n g₂ √T of hard disks stays below ~60 √T up to the
/// placeable ν = 0.8, so 10³ is generous (it refuses only intervals that
/// would give too many samples even for a run 16 times faster).
pub const COLLISION_RATE_BOUND: f64 = 1e3;

impl RunPlan {
    /// [`RunPlan::validate`], plus the checks that need the configuration:
    /// N ≥ 2 (a run's length is counted in disk–disk collisions, which one
    /// disk never makes); (warm-up + measured) · N ≤ [`MAX_RUN_COLLISIONS`];
    /// at most [`MAX_SAMPLES`] samples (by collisions: `--cpp /
    /// --sample-every-cpp`; by time: the run's shortest plausible duration,
    /// see [`COLLISION_RATE_BOUND`], over `--sample-every-time`); and at
    /// least one collision between collision-spaced samples.
    ///
    /// # Errors
    /// [`InvalidParameter`] naming the flag (`--n`, `--cpp`,
    /// `--warmup-cpp`, `--sample-every-cpp`, `--sample-every-time`).
    pub fn validate_for(&self, cfg: &MdConfig) -> Result<(), InvalidParameter> {
        self.validate(&cfg.domain)?;
        if cfg.n < 2 {
            return Err(InvalidParameter::new(
                "--n",
                cfg.n,
                "N ≥ 2 (a run's length is counted in disk–disk collisions, which one disk never makes)",
            ));
        }
        let n = cfg.n as f64;
        let total = (self.warmup_cpp + self.cpp) * n;
        if total.is_nan() || total > MAX_RUN_COLLISIONS {
            let flag = if self.cpp >= self.warmup_cpp {
                ("--cpp", self.cpp)
            } else {
                ("--warmup-cpp", self.warmup_cpp)
            };
            return Err(InvalidParameter::new(
                flag.0,
                flag.1,
                format!(
                    "(--warmup-cpp + --cpp) · N ≤ {MAX_RUN_COLLISIONS:e} collisions, i.e. --warmup-cpp + --cpp ≤ {:.6e} for N = {}",
                    MAX_RUN_COLLISIONS / n,
                    cfg.n
                ),
            ));
        }
        match self.sample_every_time {
            None => {
                let min_every = (self.cpp / MAX_SAMPLES).max(1.0 / n);
                if self.sample_every_cpp < min_every {
                    return Err(InvalidParameter::new(
                        "--sample-every-cpp",
                        self.sample_every_cpp,
                        format!(
                            "{min_every:.6e} ≤ interval ≤ --cpp (at least one collision between samples, 1/N, and at most {MAX_SAMPLES:e} samples, --cpp/{MAX_SAMPLES:e})"
                        ),
                    ));
                }
            }
            Some(dt) => {
                let t_max = match &cfg.domain {
                    Domain::Annulus { inner, outer, .. } => [inner, outer]
                        .iter()
                        .filter_map(|w| match w {
                            crate::md::WallKind::Thermal { temperature } => Some(*temperature),
                            _ => None,
                        })
                        .fold(cfg.initial_temperature, f64::max),
                    Domain::PeriodicBox { .. } => cfg.initial_temperature,
                };
                let shortest = self.cpp / (COLLISION_RATE_BOUND * t_max.sqrt());
                let min_dt = shortest / MAX_SAMPLES;
                if dt.is_nan() || dt < min_dt {
                    return Err(InvalidParameter::new(
                        "--sample-every-time",
                        dt,
                        format!(
                            "≥ {min_dt:.3e} here (at most {MAX_SAMPLES:e} samples over the run: {} collisions per particle last at least {shortest:.3e} time units)",
                            self.cpp
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Check the plan against the domain.
    ///
    /// # Errors
    /// [`InvalidParameter`] naming the flag: `--warmup-cpp` < 0, `--cpp` ≤ 0,
    /// `--sample-every-cpp` ≤ 0 or > `--cpp` (when sampling by collisions),
    /// `--sample-every-time` ≤ 0 or
    /// non-finite, `--bins`, `--kmax` outside
    /// 1..=1000, `--p1-bin-width` outside (0, 4], `--snapshot-every` 0,
    /// `snapshots` without a file, or an annulus-only observable in the box.
    pub fn validate(&self, domain: &Domain) -> Result<(), InvalidParameter> {
        if !(self.warmup_cpp.is_finite() && self.warmup_cpp >= 0.0) {
            return Err(InvalidParameter::new(
                "--warmup-cpp",
                self.warmup_cpp,
                "≥ 0 (finite)",
            ));
        }
        InvalidParameter::check_gt("--cpp", self.cpp, 0.0, "> 0 (finite)")?;
        if self.sample_every_time.is_none()
            && !(self.sample_every_cpp.is_finite()
                && self.sample_every_cpp > 0.0
                && self.sample_every_cpp <= self.cpp)
        {
            return Err(InvalidParameter::new(
                "--sample-every-cpp",
                self.sample_every_cpp,
                format!("0 < interval ≤ --cpp = {}", self.cpp),
            ));
        }
        if let Some(dt) = self.sample_every_time {
            InvalidParameter::check_gt("--sample-every-time", dt, 0.0, "> 0 (finite)")?;
        }
        if self.bins == 0 || self.bins > 100_000 {
            return Err(InvalidParameter::new(
                "--bins",
                self.bins,
                "1 ≤ bins ≤ 100000",
            ));
        }
        if self.kmax == 0 || self.kmax > 1000 {
            return Err(InvalidParameter::new("--kmax", self.kmax, "1 ≤ K ≤ 1000"));
        }
        if !(self.p1_bin_width.is_finite() && (P1_BIN_WIDTH_MIN..=4.0).contains(&self.p1_bin_width))
        {
            return Err(InvalidParameter::new(
                "--p1-bin-width",
                self.p1_bin_width,
                format!("{P1_BIN_WIDTH_MIN:e} ≤ width ≤ 4 (A_1²/a_0² ∈ [0, 4]; at most 4e6 bins)"),
            ));
        }
        if self.snapshot_every == 0 {
            return Err(InvalidParameter::new("--snapshot-every", 0, "≥ 1"));
        }
        if self.observe.contains(&ObservableKind::Snapshots) && self.snapshots.is_none() {
            return Err(InvalidParameter::new(
                "--snapshots",
                "missing",
                "a file name when --observe has snapshots",
            ));
        }
        if let Some(path) = &self.snapshots
            && !self.observe.contains(&ObservableKind::Snapshots)
        {
            return Err(InvalidParameter::new(
                "--snapshots",
                path.display(),
                "only with --observe snapshots (nothing would be written)",
            ));
        }
        if let Domain::PeriodicBox { .. } = domain
            && let Some(k) = self.observe.iter().find(|k| k.needs_annulus())
        {
            {
                return Err(InvalidParameter::new(
                    "--observe",
                    k.name(),
                    "energy, temperature, pressure or snapshots in the periodic box (radii and angles need the annulus)",
                ));
            }
        }
        Ok(())
    }

    /// The engine configuration this plan needs: `cfg` with the per-bin
    /// virial grid switched on when pressure is observed in the annulus.
    ///
    /// # Errors
    /// `--bins` or geometry errors of [`RadialBins::new`].
    pub fn engine_config(&self, cfg: &MdConfig) -> Result<MdConfig, InvalidParameter> {
        let mut c = cfg.clone();
        if let Region::Annulus { r_int, r_ext } = Region::of(&cfg.domain)
            && self.observe.contains(&ObservableKind::Pressure)
        {
            {
                c.virial_grid = Some(RadialBins::new(r_int, r_ext, self.bins)?.grid);
            }
        }
        Ok(c)
    }
}

/// The results of the requested observables (absent ones are omitted).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Observables {
    /// `energy`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<energy::EnergyResult>,
    /// `profile`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<profile::ProfileResult>,
    /// `temperature`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature: Option<temperature::TemperatureResult>,
    /// `pressure`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure: Option<pressure::PressureResult>,
    /// `spectrum`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<spectrum::SpectrumResult>,
    /// `p1`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p1: Option<p1::P1Result>,
    /// `com`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com: Option<com::ComResult>,
    /// `snapshots`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snapshots: Option<snapshots::SnapshotsResult>,
}

/// The set of live observers of one run, in [`ObservableKind::ALL`] order.
/// Serialisable, so that a checkpoint carries the pending samples.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ObserverSet {
    /// Number of samples seen.
    pub samples: u64,
    energy: Option<energy::EnergyObserver>,
    profile: Option<profile::ProfileObserver>,
    temperature: Option<temperature::TemperatureObserver>,
    pressure: Option<pressure::PressureObserver>,
    spectrum: Option<spectrum::SpectrumObserver>,
    p1: Option<p1::P1Observer>,
    com: Option<com::ComObserver>,
    snapshots: Option<snapshots::SnapshotsObserver>,
}

impl ObserverSet {
    /// Observers for `plan` in `domain`.
    ///
    /// # Errors
    /// As [`RunPlan::validate`]; [`RunError::Io`] if the snapshot file
    /// cannot be created.
    pub fn new(plan: &RunPlan, domain: &Domain) -> Result<Self, RunError> {
        plan.validate(domain)?;
        let region = Region::of(domain);
        let bins = match region {
            Region::Annulus { r_int, r_ext } => Some(RadialBins::new(r_int, r_ext, plan.bins)?),
            Region::PeriodicBox { .. } => None,
        };
        let want = |k: ObservableKind| plan.observe.contains(&k);
        // Annulus-only observables were refused in the box by `validate`.
        let profile = match (&bins, want(ObservableKind::Profile)) {
            (Some(b), true) => Some(profile::ProfileObserver::new(b.clone())),
            _ => None,
        };
        Ok(Self {
            samples: 0,
            energy: want(ObservableKind::Energy).then(energy::EnergyObserver::new),
            profile,
            temperature: want(ObservableKind::Temperature).then(|| {
                temperature::TemperatureObserver::new(
                    region,
                    bins.clone(),
                    plan.max_velocity_samples,
                )
            }),
            pressure: want(ObservableKind::Pressure)
                .then(|| pressure::PressureObserver::new(region, bins.clone())),
            spectrum: want(ObservableKind::Spectrum)
                .then(|| spectrum::SpectrumObserver::new(plan.kmax)),
            p1: want(ObservableKind::P1).then(|| p1::P1Observer::new(plan.p1_bin_width)),
            com: want(ObservableKind::Com).then(com::ComObserver::new),
            snapshots: match (want(ObservableKind::Snapshots), &plan.snapshots) {
                (true, Some(path)) => Some(snapshots::SnapshotsObserver::new(
                    region,
                    path,
                    plan.snapshot_every,
                )?),
                _ => None,
            },
        })
    }

    /// After a resume: the snapshot writer starts a fresh file (it holds
    /// the frames of the continued part only).
    ///
    /// # Errors
    /// As [`ObserverSet::new`].
    pub fn restart_snapshots(&mut self, plan: &RunPlan) -> Result<(), RunError> {
        if let (Some(o), Some(path)) = (&self.snapshots, &plan.snapshots) {
            let mut fresh =
                snapshots::SnapshotsObserver::new(o.region(), path, plan.snapshot_every)?;
            fresh.set_meta(o.meta().to_string());
            self.snapshots = Some(fresh);
        }
        Ok(())
    }

    /// Describe the run in the snapshot frames' headers
    /// ([`snapshots::frame_meta`]); no-op without snapshots.
    pub fn describe_snapshots(&mut self, cfg: &MdConfig) {
        if let Some(o) = &mut self.snapshots {
            o.set_meta(snapshots::frame_meta(cfg));
        }
    }

    /// Finish every observer and collect the results.
    ///
    /// # Errors
    /// [`RunError::Statistics`] when an observable has too few samples;
    /// [`RunError::Io`] from the snapshot writer.
    pub fn finish(&mut self) -> Result<Observables, RunError> {
        Ok(Observables {
            energy: self.energy.as_ref().map(|o| o.finish()).transpose()?,
            profile: self.profile.as_ref().map(|o| o.finish()).transpose()?,
            temperature: self.temperature.as_ref().map(|o| o.finish()).transpose()?,
            pressure: self.pressure.as_ref().map(|o| o.finish()).transpose()?,
            spectrum: self.spectrum.as_ref().map(|o| o.finish()).transpose()?,
            p1: self.p1.as_ref().map(|o| o.finish()).transpose()?,
            com: self.com.as_ref().map(|o| o.finish()).transpose()?,
            snapshots: self.snapshots.as_mut().map(|o| o.finish()).transpose()?,
        })
    }
}

impl Observer for ObserverSet {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        self.samples += 1;
        if let Some(o) = &mut self.energy {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.profile {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.temperature {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.pressure {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.spectrum {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.p1 {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.com {
            o.on_sample(view);
        }
        if let Some(o) = &mut self.snapshots {
            o.on_sample(view);
        }
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Synthetic sample views for the observers' unit tests.
    use crate::md::sample::{Accumulators, SampleView};

    /// A view of `pos`/`vel` at `time`.
    pub fn view<'a>(
        time: f64,
        pos: &'a [[f64; 2]],
        vel: &'a [[f64; 2]],
        acc: &'a Accumulators,
    ) -> SampleView<'a> {
        SampleView {
            time,
            collisions: (time * 100.0) as u64,
            events: (time * 300.0) as u64,
            tc_elastic_collisions: 0,
            n: pos.len(),
            positions: pos,
            velocities: vel,
            acc,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observe_list_parses_and_rejects() {
        let s = ObservableKind::parse_list("energy, p1,energy,,spectrum").unwrap();
        assert_eq!(
            s.into_iter().collect::<Vec<_>>(),
            vec![
                ObservableKind::Energy,
                ObservableKind::Spectrum,
                ObservableKind::P1
            ]
        );
        let e = ObservableKind::parse_list("energy,entropy").unwrap_err();
        assert_eq!(e.name, "--observe");
        assert_eq!(e.value, "entropy");
    }

    #[test]
    fn bins_cover_the_accessible_region() {
        let b = RadialBins::new(22.0, 88.0, 4).unwrap();
        let e = b.grid.edges();
        assert_eq!(e[0], 22.5);
        assert_eq!(e[4], 87.5);
        assert_eq!(b.bin_of(22.5), Some(0));
        assert_eq!(b.bin_of(87.5), Some(3));
        assert_eq!(b.bin_of(22.5 - 1e-12), Some(0));
        assert_eq!(b.bin_of(22.0), None);
        let total: f64 = b.areas().iter().sum();
        assert!((total - std::f64::consts::PI * (87.5f64.powi(2) - 22.5f64.powi(2))).abs() < 1e-9);
    }

    #[test]
    fn plan_refuses_annulus_observables_in_the_box() {
        let mut p = RunPlan {
            observe: ObservableKind::parse_list("energy,spectrum").unwrap(),
            ..RunPlan::default()
        };
        let e = p.validate(&Domain::PeriodicBox { side: 30.0 }).unwrap_err();
        assert_eq!(e.name, "--observe");
        p.observe = ObservableKind::parse_list("snapshots").unwrap();
        assert_eq!(
            p.validate(&Domain::PeriodicBox { side: 30.0 })
                .unwrap_err()
                .name,
            "--snapshots"
        );
    }
}

// ------------------------------------------------------------------ runs

/// Parameters of a run as recorded in its JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// The engine configuration (as run, including the virial grid).
    pub config: MdConfig,
    /// The plan.
    pub plan: RunPlan,
    /// Number of disks N.
    pub n: usize,
    /// Covered area fraction ν = N (π/4)/A (A wall to wall, or L²).
    pub nu: f64,
    /// The paper's f = N/(π n_c R_int² (Ω² − 1)) (annulus only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f: Option<f64>,
    /// `"main"`, `"swapped"` or `"box"`.
    pub setting: String,
}

impl Parameters {
    fn of(cfg: &MdConfig, plan: &RunPlan) -> Self {
        let (f, setting) = match &cfg.domain {
            Domain::Annulus {
                r_int,
                omega,
                inner,
                ..
            } => (
                Some(crate::md::config::f_from_n(cfg.n, *r_int, *omega)),
                if matches!(inner, crate::md::WallKind::Thermal { .. }) {
                    "main"
                } else {
                    "swapped"
                },
            ),
            Domain::PeriodicBox { .. } => (None, "box"),
        };
        Self {
            config: cfg.clone(),
            plan: plan.clone(),
            n: cfg.n,
            nu: cfg.nu(),
            f,
            setting: setting.to_string(),
        }
    }
}

/// The result of [`run_md`]: the JSON of `validate md run`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MdResult {
    /// What was run.
    pub parameters: Parameters,
    /// Disk–disk collisions since the start (warm-up included).
    pub collisions: u64,
    /// All events since the start.
    pub events: u64,
    /// Wall-clock seconds of this call (the only non-deterministic field
    /// with `collisions_per_second`).
    pub seconds: f64,
    /// Collisions of this call per wall-clock second.
    pub collisions_per_second: f64,
    /// Collisions made elastic by the TC model since the start.
    pub tc_elastic_collisions: u64,
    /// Samples taken (after the warm-up).
    pub samples: u64,
    /// Simulation time at the end.
    pub time: f64,
    /// True if the engine ran out of events before the requested length
    /// (e.g. a box of inelastic disks that came to rest): the observables
    /// then cover a shorter run than asked.
    pub exhausted: bool,
    /// The requested observables.
    pub observables: Observables,
    /// Audit mode only: what was checked and the worst figures found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub audit: Option<AuditSummary>,
}

/// What audit mode checked in one run, and the worst figures found (the
/// run fails with [`MdError::Audit`] if any check is violated, so these
/// are the margins of a passing run).
///
/// The engine checks, after every disk–disk collision and wall hit, the
/// disks involved against their neighbours (distance ≥ 1 −
/// [`crate::tol::AUDIT_OVERLAP`]) and the walls; every `full_check_every`
/// such events, and at the end, every disk, and the energy ledger
/// (|residual| ≤ [`crate::tol::ENERGY_LEDGER_REL`] × scale).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AuditSummary {
    /// Events processed in this call with audit checks on.
    pub events_audited: u64,
    /// A full check (all disks, energy ledger) every this many audited
    /// events, max(N, 1000), and one at the end.
    pub full_check_every: u64,
    /// Overlap tolerance of the per-event checks.
    pub overlap_tolerance: f64,
    /// Largest overlap 1 − (closest pair distance), ≥ 0, over every sample
    /// and the final state (0: no pair closer than contact).
    pub worst_overlap: f64,
    /// Closest pair distance found at the samples and the end (d = 1).
    pub min_pair_distance: f64,
    /// States measured for `worst_overlap` (samples + the final state).
    pub states_measured: u64,
    /// Final energy-ledger residual KE(t) − KE(0) − (injected − dissipated).
    pub ledger_residual: f64,
    /// The same relative to KE(0) + KE(t) + |injected| + dissipated.
    pub ledger_residual_relative: f64,
    /// Tolerance of the relative ledger residual.
    pub ledger_tolerance: f64,
}

/// Closest centre-to-centre distance among `pos` (minimum image in a box
/// of side `side`), by a hashed grid of unit cells; +∞ for fewer than two.
pub fn min_pair_distance(pos: &[[f64; 2]], periodic: Option<f64>) -> f64 {
    use std::collections::HashMap;
    // cells of side ≥ 1: the box side split into m whole cells
    let (m, side) = match periodic {
        Some(l) => {
            let m = l.floor().max(1.0) as i64;
            (Some(m), l / m as f64)
        }
        None => (None, 1.0),
    };
    let cell = |p: &[f64; 2]| {
        let (a, b) = ((p[0] / side).floor() as i64, (p[1] / side).floor() as i64);
        match m {
            Some(m) => (a.clamp(0, m - 1), b.clamp(0, m - 1)),
            None => (a, b),
        }
    };
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in pos.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i);
    }
    let mut best = f64::INFINITY;
    for (i, p) in pos.iter().enumerate() {
        let (cx, cy) = cell(p);
        let mut seen = Vec::with_capacity(9);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let mut key = (cx + dx, cy + dy);
                if let Some(m) = m {
                    key = (key.0.rem_euclid(m), key.1.rem_euclid(m));
                }
                if seen.contains(&key) {
                    continue;
                }
                seen.push(key);
                let Some(list) = grid.get(&key) else { continue };
                for &j in list {
                    if j <= i {
                        continue;
                    }
                    let (mut ddx, mut ddy) = (p[0] - pos[j][0], p[1] - pos[j][1]);
                    if let Some(l) = periodic {
                        ddx -= l * (ddx / l).round();
                        ddy -= l * (ddy / l).round();
                    }
                    best = best.min((ddx * ddx + ddy * ddy).sqrt());
                }
            }
        }
    }
    best
}

/// Why a [`SampleGuard`] stopped a run.
struct TooManySamples(InvalidParameter);

/// Watches a fixed-time sampling schedule: more than [`MAX_SAMPLES`]
/// samples taken, or (after 10⁴ samples) a projection from the measured
/// collisions per sample of more than 10 × [`MAX_SAMPLES`] by the end, stops
/// the run (an unwind with [`TooManySamples`], caught by
/// [`run_md_resumable`]). The a-priori bound of
/// [`RunPlan::validate_for`] cannot know the collision rate; this one
/// measures it.
struct SampleGuard {
    every_time: f64,
    target_collisions: f64,
    /// Samples of the whole run (a resumed run's earlier ones included).
    samples: u64,
    /// Samples of this call, and the collision count at its first.
    seen: u64,
    first: Option<u64>,
}

impl Observer for SampleGuard {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        self.samples += 1;
        self.seen += 1;
        let first = *self.first.get_or_insert(view.collisions);
        let taken = self.samples as f64;
        let per_sample = (view.collisions - first) as f64 / self.seen as f64;
        let mut projected = taken;
        if self.seen >= 10_000 {
            let left = (self.target_collisions - view.collisions as f64).max(0.0);
            projected = if per_sample > 0.0 {
                taken + left / per_sample
            } else {
                f64::INFINITY
            };
        }
        if taken > MAX_SAMPLES || projected > 10.0 * MAX_SAMPLES {
            let factor = (projected / MAX_SAMPLES).max(taken / MAX_SAMPLES);
            std::panic::resume_unwind(Box::new(TooManySamples(InvalidParameter::new(
                "--sample-every-time",
                self.every_time,
                format!(
                    "an interval giving at most {MAX_SAMPLES:e} samples: this run measured {per_sample:.3} collisions per sample and would take about {projected:.3e} samples; try ≥ {:.3e}",
                    1.2 * self.every_time * factor
                ),
            ))));
        }
    }
}

/// The closest pair distance at each sample (audit mode).
struct AuditProbe {
    periodic: Option<f64>,
    min_distance: f64,
    states: u64,
}

impl Observer for AuditProbe {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        self.min_distance = self
            .min_distance
            .min(min_pair_distance(view.positions, self.periodic));
        self.states += 1;
    }
}

/// Everything needed to continue a run: engine checkpoint, observers with
/// their pending samples, and what was asked. Serialisable (the CLI's
/// `--checkpoint` file).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunState {
    /// The engine configuration the run used (virial grid included).
    pub config: MdConfig,
    /// The plan of the run that wrote this state.
    pub plan: RunPlan,
    /// The engine's full state.
    pub engine: crate::md::checkpoint::Checkpoint,
    /// The observers' accumulated samples.
    pub observers: ObserverSet,
    /// Hex SHA-256 of the JSON of everything above (configuration, plan,
    /// engine, observers): everything a resume reads. Set by
    /// [`RunState::seal`], checked by [`RunState::verify`].
    #[serde(default)]
    pub digest: String,
}

impl RunState {
    fn content_digest(&self) -> String {
        use sha2::{Digest, Sha256};
        let text =
            serde_json::to_string(&(&self.config, &self.plan, &self.engine, &self.observers))
                .unwrap_or_default();
        Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// Set [`RunState::digest`] from the current content.
    pub fn seal(&mut self) {
        self.digest = self.content_digest();
    }

    /// Check [`RunState::digest`] against the content.
    ///
    /// # Errors
    /// Why the state cannot be trusted (missing digest, or a mismatch: the
    /// file is corrupt or was edited).
    pub fn verify(&self) -> Result<(), String> {
        if self.digest.is_empty() {
            return Err("no digest (not written by this version's --checkpoint)".into());
        }
        if self.content_digest() != self.digest {
            return Err(
                "digest mismatch: the configuration, plan, engine or observer sections were changed (file corrupt or edited)"
                    .into(),
            );
        }
        Ok(())
    }

    /// Why this state cannot continue a run of `cfg` (`None` if it can).
    /// The progress flag and audit mode may differ; everything physical
    /// must be equal.
    pub fn mismatch(&self, cfg: &MdConfig) -> Option<String> {
        let a = &self.config;
        // every difference, checkpoint's value first
        let mut why: Vec<String> = Vec::new();
        let mut differ = |what: &str, x: String, y: String| {
            if x != y {
                why.push(format!("{what} {x} ≠ {y}"));
            }
        };
        differ("N", a.n.to_string(), cfg.n.to_string());
        match (&a.domain, &cfg.domain) {
            (
                Domain::Annulus {
                    r_int: r1,
                    omega: o1,
                    inner: i1,
                    outer: u1,
                },
                Domain::Annulus {
                    r_int: r2,
                    omega: o2,
                    inner: i2,
                    outer: u2,
                },
            ) => {
                differ("R_int", r1.to_string(), r2.to_string());
                differ("Ω", o1.to_string(), o2.to_string());
                differ("inner wall", format!("{i1:?}"), format!("{i2:?}"));
                differ("outer wall", format!("{u1:?}"), format!("{u2:?}"));
            }
            (Domain::PeriodicBox { side: l1 }, Domain::PeriodicBox { side: l2 }) => {
                differ("box side", l1.to_string(), l2.to_string());
            }
            (d1, d2) => differ("domain", format!("{d1:?}"), format!("{d2:?}")),
        }
        differ("μ", a.mu.to_string(), cfg.mu.to_string());
        differ("t_c", a.tc.to_string(), cfg.tc.to_string());
        differ(
            "T_0",
            a.initial_temperature.to_string(),
            cfg.initial_temperature.to_string(),
        );
        differ("seed", a.seed.to_string(), cfg.seed.to_string());
        if why.is_empty() && a.domain != cfg.domain {
            why.push("domain differs".into());
        }
        (!why.is_empty()).then(|| why.join(", "))
    }

    /// Why this state cannot be continued with `plan` (`None` if it can):
    /// everything but `cpp` (which may grow), the snapshot file and the
    /// snapshot spacing must match.
    pub fn plan_mismatch(&self, plan: &RunPlan) -> Option<String> {
        let a = &self.plan;
        let same = a.warmup_cpp == plan.warmup_cpp
            && a.sample_every_cpp == plan.sample_every_cpp
            && a.sample_every_time == plan.sample_every_time
            && a.observe == plan.observe
            && a.bins == plan.bins
            && a.kmax == plan.kmax
            && a.p1_bin_width == plan.p1_bin_width
            && a.max_velocity_samples == plan.max_velocity_samples;
        if !same {
            return Some(
                "warm-up, sampling interval, observables, bins, kmax or p1 bin width differ".into(),
            );
        }
        if plan.cpp < a.cpp {
            return Some(format!(
                "--cpp {} is below the checkpoint's {}",
                plan.cpp, a.cpp
            ));
        }
        None
    }
}

/// Run the MD engine with the observables of `plan` and collect their
/// estimates. Deterministic for a given `cfg` (seed included) and `plan`,
/// except the wall-clock fields `seconds` and `collisions_per_second`.
///
/// # Errors
/// [`RunError::Invalid`] / [`RunError::Md`] for bad input or an engine
/// failure; [`RunError::Statistics`] when the run leaves too few samples
/// (fewer than 2; 3 for pressure); [`RunError::Io`] from snapshots.
pub fn run_md(cfg: &MdConfig, plan: &RunPlan) -> Result<MdResult, RunError> {
    run_md_resumable(cfg, plan, None).map(|(r, _)| r)
}

/// [`run_md`], optionally continuing `resume` (to the absolute length
/// `plan.warmup_cpp + plan.cpp`), returning also the final state for a
/// later continuation. A continued run gives the same result as an
/// uninterrupted one of the same total length.
///
/// # Errors
/// As [`run_md`]; [`RunError::Md`] (`MdError::Checkpoint`) if `resume`
/// does not match `cfg` or `plan`.
pub fn run_md_resumable(
    cfg: &MdConfig,
    plan: &RunPlan,
    resume: Option<RunState>,
) -> Result<(MdResult, RunState), RunError> {
    run_md_checkpointed(cfg, plan, resume, None, &mut |_| {})
}

/// Most periodic checkpoints one run may write.
pub const MAX_PERIODIC_CHECKPOINTS: f64 = 1e5;

/// [`run_md_resumable`], handing a sealed [`RunState`] to `on_checkpoint`
/// every `every_cpp` collisions per particle (at the absolute lengths
/// k · `every_cpp` below the end; the final state is returned as usual).
/// The run is the same, bitwise, as without periodic checkpoints, and a
/// resume from any of them gives the uninterrupted run's result.
///
/// # Errors
/// As [`run_md_resumable`]; [`RunError::Invalid`] (`--checkpoint-every`)
/// for an interval that is not finite and > 0 or gives more than
/// [`MAX_PERIODIC_CHECKPOINTS`] checkpoints.
pub fn run_md_checkpointed(
    cfg: &MdConfig,
    plan: &RunPlan,
    resume: Option<RunState>,
    every_cpp: Option<f64>,
    on_checkpoint: &mut dyn FnMut(&RunState),
) -> Result<(MdResult, RunState), RunError> {
    use crate::md::engine::{Engine, SampleSchedule, Stop};
    plan.validate_for(cfg)?;
    let target = plan.warmup_cpp + plan.cpp;
    if let Some(e) = every_cpp
        && !(e.is_finite() && e > 0.0 && target / e <= MAX_PERIODIC_CHECKPOINTS)
    {
        return Err(InvalidParameter::new(
            "--checkpoint-every",
            e,
            format!(
                "{:.6e} ≤ interval (finite; at most {MAX_PERIODIC_CHECKPOINTS:e} checkpoints over --warmup-cpp + --cpp = {target})",
                target / MAX_PERIODIC_CHECKPOINTS
            ),
        )
        .into());
    }
    let ecfg = plan.engine_config(cfg)?;
    ecfg.validate()?;
    let (mut engine, mut observers) = match resume {
        None => (Engine::new(&ecfg)?, ObserverSet::new(plan, &cfg.domain)?),
        Some(state) => {
            state.verify().map_err(MdError::Checkpoint)?;
            if let Some(why) = state.mismatch(&ecfg).or_else(|| state.plan_mismatch(plan)) {
                return Err(MdError::Checkpoint(format!("does not match this run: {why}")).into());
            }
            let engine = Engine::from_checkpoint(state.engine, &ecfg)?;
            let mut observers = state.observers;
            observers.restart_snapshots(plan)?;
            (engine, observers)
        }
    };
    observers.describe_snapshots(cfg);
    let schedule = SampleSchedule {
        warmup_cpp: plan.warmup_cpp,
        every_cpp: match plan.sample_every_time {
            Some(_) => None,
            None => Some(plan.sample_every_cpp),
        },
        every_time: plan.sample_every_time,
    };
    let events_before = engine.events();
    let mut probe = AuditProbe {
        periodic: match cfg.domain {
            Domain::PeriodicBox { side } => Some(side),
            Domain::Annulus { .. } => None,
        },
        min_distance: f64::INFINITY,
        states: 0,
    };
    let mut guard = plan.sample_every_time.map(|dt| SampleGuard {
        every_time: dt,
        target_collisions: (target * cfg.n as f64).ceil(),
        samples: observers.samples,
        seen: 0,
        first: None,
    });
    // Chunk ends: the periodic checkpoints still ahead, then the target.
    let n = cfg.n as f64;
    let done_cpp = engine.collisions() as f64 / n;
    let mut stops: Vec<f64> = match every_cpp {
        Some(e) => (1..)
            .map(|k| k as f64 * e)
            .skip_while(|&c| c <= done_cpp)
            .take_while(|&c| c < target)
            .collect(),
        None => Vec::new(),
    };
    stops.push(target);
    let collisions_before = engine.collisions();
    let mut seconds = 0.0;
    let mut summary = None;
    for (k, &stop_cpp) in stops.iter().enumerate() {
        let mut list: Vec<&mut dyn Observer> = vec![&mut observers];
        if ecfg.audit {
            list.push(&mut probe);
        }
        if let Some(g) = guard.as_mut() {
            list.push(g);
        }
        // A SampleGuard unwinds (without the panic hook) out of the engine
        // when a fixed-time schedule turns out to need more than
        // MAX_SAMPLES samples; the run is then refused naming
        // --sample-every-time.
        let s = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            engine.run(
                Stop::CollisionsPerParticle(stop_cpp),
                schedule.clone(),
                &mut list,
            )
        })) {
            Ok(r) => r?,
            Err(payload) => match payload.downcast::<TooManySamples>() {
                Ok(t) => return Err(RunError::Invalid(t.0)),
                Err(other) => std::panic::resume_unwind(other),
            },
        };
        drop(list);
        seconds += s.seconds;
        let last = k + 1 == stops.len() || s.exhausted;
        if !last {
            let mut periodic = RunState {
                config: ecfg.clone(),
                plan: plan.clone(),
                engine: engine.checkpoint(),
                observers: observers.clone(),
                digest: String::new(),
            };
            periodic.seal();
            on_checkpoint(&periodic);
        }
        summary = Some(s);
        if last {
            break;
        }
    }
    let mut summary = summary.expect("at least one chunk (the target)");
    summary.seconds = seconds;
    summary.collisions_this_run = engine.collisions() - collisions_before;
    summary.collisions_per_second = if seconds > 0.0 {
        summary.collisions_this_run as f64 / seconds
    } else {
        0.0
    };
    let mut state = RunState {
        config: ecfg.clone(),
        plan: plan.clone(),
        engine: engine.checkpoint(),
        observers: observers.clone(),
        digest: String::new(),
    };
    state.seal();
    let observables = observers.finish()?;
    let audit = ecfg.audit.then(|| {
        let residual = engine.energy_ledger_residual();
        let ke0 = engine.initial_kinetic_energy();
        let ke = engine.kinetic_energy();
        let view = engine.view();
        let scale = ke0 + ke + view.acc.energy_injected.abs() + view.acc.energy_dissipated;
        let min_d = probe
            .min_distance
            .min(min_pair_distance(view.positions, probe.periodic));
        AuditSummary {
            events_audited: summary.events - events_before,
            full_check_every: (cfg.n as u64).max(1000),
            overlap_tolerance: crate::tol::AUDIT_OVERLAP,
            worst_overlap: (1.0 - min_d).max(0.0),
            min_pair_distance: min_d,
            states_measured: probe.states + 1,
            ledger_residual: residual,
            ledger_residual_relative: if scale > 0.0 {
                residual.abs() / scale
            } else {
                0.0
            },
            ledger_tolerance: crate::tol::ENERGY_LEDGER_REL,
        }
    });
    let result = MdResult {
        parameters: Parameters::of(&ecfg, plan),
        collisions: summary.collisions,
        events: summary.events,
        seconds: summary.seconds,
        collisions_per_second: summary.collisions_per_second,
        tc_elastic_collisions: summary.tc_elastic_collisions,
        samples: observers.samples,
        time: summary.time,
        exhausted: summary.exhausted,
        observables,
        audit,
    };
    Ok((result, state))
}
