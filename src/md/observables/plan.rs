//! The run plan: what a run should do and observe (warm-up, length,
//! sampling, the requested observables and their settings), validated
//! against the domain, and the bounds it is checked against.
use super::*;

/// What a run should do and observe (everything but the engine config), as
/// asked for: the unchecked description a caller fills in. A run takes a
/// [`RunPlan`], the same description checked against its configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanSpec {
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

impl Default for PlanSpec {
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

/// A validated run plan: a [`PlanSpec`] that passed every check against the
/// configuration it was built for ([`RunPlan::new`]). It reads like its
/// spec (`Deref`) and cannot be changed; to change a setting, take the spec
/// back ([`RunPlan::into_spec`]) and build a new plan. Serialised as its
/// spec; deserialising checks everything that does not need the
/// configuration (a resumed run checks the rest against its own).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PlanSpec", into = "PlanSpec")]
pub struct RunPlan {
    spec: PlanSpec,
}

impl RunPlan {
    /// Check `spec` against `cfg` (see [`PlanSpec::validate_for`]).
    ///
    /// # Errors
    /// [`InvalidParameter`] naming the parameter and its allowed range.
    pub fn new(spec: PlanSpec, cfg: &MdConfig) -> Result<Self, InvalidParameter> {
        spec.validate_for(cfg)?;
        Ok(Self { spec })
    }

    /// The description this plan was built from.
    pub fn spec(&self) -> &PlanSpec {
        &self.spec
    }

    /// The description back, to change and validate again.
    pub fn into_spec(self) -> PlanSpec {
        self.spec
    }
}

impl std::ops::Deref for RunPlan {
    type Target = PlanSpec;
    fn deref(&self) -> &PlanSpec {
        &self.spec
    }
}

impl TryFrom<PlanSpec> for RunPlan {
    type Error = InvalidParameter;
    fn try_from(spec: PlanSpec) -> Result<Self, InvalidParameter> {
        spec.validate_common()?;
        Ok(Self { spec })
    }
}

impl From<RunPlan> for PlanSpec {
    fn from(p: RunPlan) -> Self {
        p.spec
    }
}

impl PlanSpec {
    /// [`PlanSpec::validate`], plus the checks that need the configuration:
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
        self.validate(cfg.domain())?;
        if cfg.n() < 2 {
            return Err(InvalidParameter::new(
                crate::Param::N,
                cfg.n(),
                "N ≥ 2 (a run's length is counted in disk–disk collisions, which one disk never makes)",
            ));
        }
        let n = cfg.n() as f64;
        let total = (self.warmup_cpp + self.cpp) * n;
        if total.is_nan() || total > MAX_RUN_COLLISIONS {
            let flag = if self.cpp >= self.warmup_cpp {
                (crate::Param::Cpp, self.cpp)
            } else {
                (crate::Param::WarmupCpp, self.warmup_cpp)
            };
            return Err(InvalidParameter::new(
                flag.0,
                flag.1,
                format!(
                    "(warm-up + measured length) · N ≤ {MAX_RUN_COLLISIONS:e} collisions, i.e. warmup_cpp + cpp ≤ {:.6e} for N = {}",
                    MAX_RUN_COLLISIONS / n,
                    cfg.n()
                ),
            ));
        }
        match self.sample_every_time {
            None => {
                let min_every = (self.cpp / MAX_SAMPLES).max(1.0 / n);
                if self.sample_every_cpp < min_every {
                    return Err(InvalidParameter::new(
                        crate::Param::SampleEveryCpp,
                        self.sample_every_cpp,
                        format!(
                            "{min_every:.6e} ≤ interval ≤ cpp (at least one collision between samples, 1/N, and at most {MAX_SAMPLES:e} samples, cpp/{MAX_SAMPLES:e})"
                        ),
                    ));
                }
            }
            Some(dt) => {
                let t_max = match cfg.domain() {
                    Domain::Annulus { inner, outer, .. } => [inner, outer]
                        .iter()
                        .filter_map(|w| match w {
                            crate::md::WallKind::Thermal { temperature } => Some(*temperature),
                            _ => None,
                        })
                        .fold(cfg.initial_temperature(), f64::max),
                    Domain::PeriodicBox { .. } => cfg.initial_temperature(),
                };
                let shortest = self.cpp / (COLLISION_RATE_BOUND * t_max.sqrt());
                let min_dt = shortest / MAX_SAMPLES;
                if dt.is_nan() || dt < min_dt {
                    return Err(InvalidParameter::new(
                        crate::Param::SampleEveryTime,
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
        self.validate_common()?;
        self.validate_domain(domain)
    }

    /// The checks of [`PlanSpec::validate`] that need no domain.
    fn validate_common(&self) -> Result<(), InvalidParameter> {
        if !(self.warmup_cpp.is_finite() && self.warmup_cpp >= 0.0) {
            return Err(InvalidParameter::new(
                crate::Param::WarmupCpp,
                self.warmup_cpp,
                "≥ 0 (finite)",
            ));
        }
        InvalidParameter::check_gt(crate::Param::Cpp, self.cpp, 0.0, "> 0 (finite)")?;
        if self.sample_every_time.is_none()
            && !(self.sample_every_cpp.is_finite()
                && self.sample_every_cpp > 0.0
                && self.sample_every_cpp <= self.cpp)
        {
            return Err(InvalidParameter::new(
                crate::Param::SampleEveryCpp,
                self.sample_every_cpp,
                format!("0 < interval ≤ the measured length cpp = {}", self.cpp),
            ));
        }
        if let Some(dt) = self.sample_every_time {
            InvalidParameter::check_gt(crate::Param::SampleEveryTime, dt, 0.0, "> 0 (finite)")?;
        }
        if self.bins == 0 || self.bins > 100_000 {
            return Err(InvalidParameter::new(
                crate::Param::Bins,
                self.bins,
                "1 ≤ bins ≤ 100000",
            ));
        }
        if self.kmax == 0 || self.kmax > 1000 {
            return Err(InvalidParameter::new(
                crate::Param::Kmax,
                self.kmax,
                "1 ≤ K ≤ 1000",
            ));
        }
        if !(self.p1_bin_width.is_finite() && (P1_BIN_WIDTH_MIN..=4.0).contains(&self.p1_bin_width))
        {
            return Err(InvalidParameter::new(
                crate::Param::P1BinWidth,
                self.p1_bin_width,
                format!("{P1_BIN_WIDTH_MIN:e} ≤ width ≤ 4 (A_1²/a_0² ∈ [0, 4]; at most 4e6 bins)"),
            ));
        }
        if self.snapshot_every == 0 {
            return Err(InvalidParameter::new(crate::Param::SnapshotEvery, 0, "≥ 1"));
        }
        if self.observe.contains(&ObservableKind::Snapshots) && self.snapshots.is_none() {
            return Err(InvalidParameter::new(
                crate::Param::Snapshots,
                "missing",
                "a file name when the snapshots observable is requested",
            ));
        }
        if let Some(path) = &self.snapshots
            && !self.observe.contains(&ObservableKind::Snapshots)
        {
            return Err(InvalidParameter::new(
                crate::Param::Snapshots,
                path.display(),
                "only when the snapshots observable is requested (nothing would be written)",
            ));
        }
        Ok(())
    }

    /// The check of [`PlanSpec::validate`] that needs the domain: no
    /// annulus-only observable in the periodic box.
    fn validate_domain(&self, domain: &Domain) -> Result<(), InvalidParameter> {
        if let Domain::PeriodicBox { .. } = domain
            && let Some(k) = self.observe.iter().find(|k| k.needs_annulus())
        {
            return Err(InvalidParameter::new(
                crate::Param::Observe,
                k.name(),
                "energy, temperature, pressure or snapshots in the periodic box (radii and angles need the annulus)",
            ));
        }
        Ok(())
    }

    /// The engine configuration this plan needs: `cfg` with the per-bin
    /// virial grid switched on when pressure or transport is observed in
    /// the annulus (and the transport tallies with transport).
    ///
    /// # Errors
    /// `--bins` or geometry errors of [`RadialBins::new`].
    pub fn engine_config(&self, cfg: &MdConfig) -> Result<MdConfig, InvalidParameter> {
        let transport = self.observe.contains(&ObservableKind::Transport);
        if let Region::Annulus { r_int, r_ext } = Region::of(cfg.domain())
            && (self.observe.contains(&ObservableKind::Pressure) || transport)
        {
            let grid = RadialBins::new(r_int, r_ext, self.bins)?.grid;
            return cfg
                .clone()
                .with_virial_grid(Some(grid))
                .and_then(|c| c.with_transport(transport))
                .map_err(|e| match e {
                    MdError::Invalid(p) => p,
                    other => {
                        InvalidParameter::new(crate::Param::Bins, self.bins, other.to_string())
                    }
                });
        }
        Ok(cfg.clone())
    }
}
