//! Flag sets shared by several subcommands, one per concept, each
//! converting into the validated library type.
use crate::hydro::{HydroError, HydroParams, WallSetting};
use crate::md::config::{self, TC_DEFAULT};
use crate::md::observables::{ObservableKind, PlanSpec};
use crate::md::{Domain, MdConfig};
use crate::{Error, InvalidParameter};
use std::path::PathBuf;

/// The hydrostatic problem (Ω, Λ, which wall drives): `--omega`,
/// `--lambda`, `--swapped`. Flattened into the hydrostatic subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct HydroStateArgs {
    /// Aspect ratio Ω = R_ext/R_int (> 1).
    #[arg(long, allow_negative_numbers = true)]
    pub omega: f64,
    /// Inelastic loss parameter Λ = (2π/3)(1 − μ)(R_int/d)² (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub lambda: f64,
    /// Swapped setting: thermal wall at r = Ω, elastic wall at r = 1.
    #[arg(long)]
    pub swapped: bool,
    /// The inelastic non-thermal wall, if any.
    #[command(flatten)]
    pub wall: WallLossArgs,
}

/// The non-thermal wall's restitution and the length unit its loss group
/// needs: `--mu-wall`, `--r-int`. Flattened into [`HydroStateArgs`] and
/// the hydrostatic commands without a Λ of their own.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct WallLossArgs {
    /// Restitution μ_w in (0, 1] of the non-thermal wall (outer; inner
    /// with --swapped); omitted: elastic. Needs --r-int: the wall's loss
    /// group is β_w = (1 − μ_w²) R/(2√2).
    #[arg(long = "mu-wall", allow_negative_numbers = true)]
    pub mu_wall: Option<f64>,
    /// Hydrostatic unit of length R (the R_int of Λ) in disk diameters:
    /// needed by --mu-wall and, where the command has them, by --wall-bc
    /// jump and the growth rates [default there: 22].
    #[arg(long = "r-int", allow_negative_numbers = true)]
    pub r_int: Option<f64>,
}

/// `--swapped` as a wall setting.
pub fn setting(swapped: bool) -> WallSetting {
    if swapped {
        WallSetting::Swapped
    } else {
        WallSetting::Main
    }
}

impl HydroStateArgs {
    /// The wall setting of `--swapped`.
    pub fn setting(&self) -> WallSetting {
        setting(self.swapped)
    }
}

impl HydroStateArgs {
    /// The validated parameters, with the inelastic wall's loss group
    /// when `--mu-wall` is given (it needs `--r-int`). `r_int_elsewhere`:
    /// the command also uses `--r-int` on its own (the jump condition, the
    /// growth rates); otherwise `--r-int` without `--mu-wall` is refused as
    /// unused.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] naming the flag and its range.
    pub fn params(&self, r_int_elsewhere: bool) -> Result<HydroParams, HydroError> {
        let p = HydroParams::new(self.omega, self.lambda, self.setting())?;
        match (self.wall.mu_wall, self.wall.r_int) {
            (None, None) => Ok(p),
            (None, Some(_)) if r_int_elsewhere => Ok(p),
            (None, Some(r)) => Err(InvalidParameter::new(
                "--r-int",
                r,
                "--r-int only with --mu-wall (or --wall-bc jump in `annular`, or the growth rates): here it is unused",
            )
            .into()),
            (Some(_), None) => Err(InvalidParameter::new(
                "--r-int",
                "missing",
                "R > 0 disk diameters (required by --mu-wall: β_w = (1 − μ_w²) R/(2√2))",
            )
            .into()),
            (Some(mw), Some(r)) => p.with_wall_loss(crate::hydro::wall::loss_group(mw, r)?),
        }
    }
}

/// Most worker threads `--threads` may ask for (`report`, `bless`,
/// `sweep`): far above any core count, far below what a system grants.
pub const MAX_THREADS: usize = 1024;

/// The worker pool size: `--threads` (`report`, `bless`, `sweep`).
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct ThreadsArgs {
    /// Worker threads (default: every core). Results do not depend on it.
    #[arg(long = "threads", id = "threads", value_name = "THREADS")]
    pub count: Option<usize>,
}

impl ThreadsArgs {
    /// Run `f` on a pool of `--threads` workers, or on the global pool
    /// (every core) when it is not given.
    ///
    /// # Errors
    /// `--threads` outside 1 ≤ threads ≤ [`MAX_THREADS`], or a count the
    /// system does not grant.
    pub fn install<T: Send>(&self, f: impl FnOnce() -> T + Send) -> Result<T, Error> {
        let Some(n) = self.count else {
            return Ok(f());
        };
        if !(1..=MAX_THREADS).contains(&n) {
            return Err(InvalidParameter::new(
                "--threads",
                n,
                format!("1 ≤ threads ≤ {MAX_THREADS}"),
            )
            .into());
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| {
                InvalidParameter::new(
                    "--threads",
                    n,
                    format!("a thread count the system grants ({e})"),
                )
            })?;
        Ok(pool.install(f))
    }
}

/// Default of `--omega`.
pub const DEFAULT_OMEGA: f64 = 4.0;
/// Default of `--t-wall`.
pub const DEFAULT_T_WALL: f64 = 1.0;
/// Default of `--seed`.
pub const DEFAULT_SEED: u64 = 1;
/// Default of `--warmup-cpp`.
pub const DEFAULT_WARMUP_CPP: f64 = 1000.0;
/// Default of `--cpp`.
pub const DEFAULT_CPP: f64 = 3000.0;
/// Default of `--bins`.
pub const DEFAULT_BINS: usize = 20;
/// Default of `--kmax`.
pub const DEFAULT_KMAX: usize = 5;
/// Default of `--p1-bin-width`.
pub const DEFAULT_P1_BIN_WIDTH: f64 = 0.02;

/// The simulated annulus: geometry, density (one of N, f, ν), restitutions,
/// setting, wall temperature and seed (`--omega` … `--seed`). Flattened
/// into `md run` and `md compare-hydro`; `None` means the default.
#[derive(Debug, Clone, clap::Args)]
pub struct SystemArgs {
    /// Aspect ratio Ω = R_ext / R_int (≥ 1 + (1 + 1e-6)/R_int, room for a disk) [default: 4].
    #[arg(long)]
    pub omega: Option<f64>,
    /// Inner wall radius R_int in disk diameters [default: 22].
    #[arg(long = "r-int")]
    pub r_int: Option<f64>,
    /// Number of disks N.
    #[arg(long)]
    pub n: Option<usize>,
    /// The paper's f (mean density over close packing); converted to N.
    #[arg(long)]
    pub f: Option<f64>,
    /// Covered area fraction ν = (π/(2√3)) f; converted to N (annulus) or
    /// the box side (with --box).
    #[arg(long)]
    pub nu: Option<f64>,
    /// Disk–disk restitution μ in (0, 1] [default: 0.92].
    #[arg(long)]
    pub mu: Option<f64>,
    /// Restitution μ_w of the non-thermal wall (outer; inner with
    /// --swapped); omitted: elastic.
    #[arg(long = "mu-wall")]
    pub mu_wall: Option<f64>,
    /// Swapped setting: thermal outer wall, elastic (or --mu-wall) inner wall.
    #[arg(long)]
    pub swapped: bool,
    /// Thermal wall temperature T_w [default: 1].
    #[arg(long = "t-wall")]
    pub t_wall: Option<f64>,
    /// Seed of all random streams [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
}

impl SystemArgs {
    /// Ω, or its default.
    pub fn omega(&self) -> f64 {
        self.omega.unwrap_or(DEFAULT_OMEGA)
    }
    /// R_int, or its default (the paper's).
    pub fn r_int(&self) -> f64 {
        self.r_int.unwrap_or(crate::paper::R_INT)
    }
    /// The flags of this set that are given, by name.
    pub fn given(&self) -> Vec<&'static str> {
        [
            (self.omega.is_some(), "--omega"),
            (self.r_int.is_some(), "--r-int"),
            (self.n.is_some(), "--n"),
            (self.f.is_some(), "--f"),
            (self.nu.is_some(), "--nu"),
            (self.mu.is_some(), "--mu"),
            (self.mu_wall.is_some(), "--mu-wall"),
            (self.swapped, "--swapped"),
            (self.t_wall.is_some(), "--t-wall"),
            (self.seed.is_some(), "--seed"),
        ]
        .into_iter()
        .filter_map(|(g, f)| g.then_some(f))
        .collect()
    }

    /// True when any of these flags is given.
    pub fn any_given(&self) -> bool {
        self.omega.is_some()
            || self.r_int.is_some()
            || self.n.is_some()
            || self.f.is_some()
            || self.nu.is_some()
            || self.mu.is_some()
            || self.mu_wall.is_some()
            || self.swapped
            || self.t_wall.is_some()
            || self.seed.is_some()
    }

    /// The validated configuration, in the periodic box (`--box`, side
    /// from `--n` and `--nu`) or in the annulus.
    ///
    /// # Errors
    /// [`Error::Invalid`] / [`Error::Md`] naming the flag and range.
    pub fn config(&self, periodic_box: bool) -> Result<MdConfig, Error> {
        if let Some(n) = self.n
            && !(2..=config::N_MAX).contains(&n)
        {
            // (the engine holds one disk, but a run is counted in
            // disk–disk collisions: say the range a run has)
            return Err(InvalidParameter::new(
                "--n",
                n,
                format!(
                    "2 ≤ N ≤ {} (a run's length is counted in disk–disk collisions, which one disk never makes)",
                    config::N_MAX
                ),
            )
            .into());
        }
        let domain = if periodic_box {
            self.box_domain()?
        } else if self.swapped {
            Domain::swapped_setting(self.r_int(), self.omega(), self.t_wall(), self.mu_wall)
        } else {
            Domain::main_setting(self.r_int(), self.omega(), self.t_wall(), self.mu_wall)
        };
        if let Some(mw) = self.mu_wall {
            // mu_wall = 1 is mapped to an elastic wall; check the range here so
            // that values outside (0, 1] never pass silently.
            if !(mw.is_finite() && mw > 0.0 && mw <= 1.0) {
                return Err(InvalidParameter::new("--mu-wall", mw, "0 < μ_w ≤ 1").into());
            }
        }
        let n = if periodic_box {
            self.n.unwrap_or(0)
        } else {
            self.annulus_n()?
        };
        Ok(MdConfig::new(
            domain,
            n,
            self.mu.unwrap_or(crate::paper::MU),
            self.seed.unwrap_or(DEFAULT_SEED),
        )?)
    }

    /// The configuration of a command-line MD run: [`Self::config`] with
    /// the TC-model duration `--tc` (default [`TC_DEFAULT`]), `--audit` and
    /// the progress line on.
    ///
    /// # Errors
    /// As [`Self::config`], and [`Error::Md`] for an invalid t_c.
    pub fn run_config(
        &self,
        periodic_box: bool,
        tc: Option<f64>,
        audit: bool,
    ) -> Result<MdConfig, Error> {
        Ok(self
            .config(periodic_box)?
            .with_tc(tc.unwrap_or(TC_DEFAULT))?
            .with_audit(audit)
            .with_progress(true))
    }

    fn t_wall(&self) -> f64 {
        self.t_wall.unwrap_or(DEFAULT_T_WALL)
    }

    /// The periodic box of `--box`: `--n` and `--nu` only.
    fn box_domain(&self) -> Result<Domain, Error> {
        let annulus_only = [
            (self.swapped, "--swapped"),
            (self.mu_wall.is_some(), "--mu-wall"),
            (self.f.is_some(), "--f"),
            (self.omega.is_some(), "--omega"),
            (self.r_int.is_some(), "--r-int"),
            (self.t_wall.is_some(), "--t-wall"),
        ];
        if let Some((_, flag)) = annulus_only.iter().find(|(given, _)| *given) {
            return Err(InvalidParameter::new(
                "--box",
                format!("with {flag}"),
                "--box takes --n and --nu only (the periodic box has no walls: --omega, --r-int, --t-wall, --mu-wall, --swapped and --f describe the annulus)",
            )
            .into());
        }
        let (Some(n), Some(nu)) = (self.n, self.nu) else {
            return Err(InvalidParameter::new(
                "--box",
                "without --n and --nu",
                "--box needs both --n and --nu",
            )
            .into());
        };
        Ok(Domain::PeriodicBox {
            side: config::box_side_for_nu(n, nu)?,
        })
    }

    /// N in the annulus from exactly one of `--n`, `--f`, `--nu`.
    fn annulus_n(&self) -> Result<usize, Error> {
        let given = [self.n.is_some(), self.f.is_some(), self.nu.is_some()]
            .iter()
            .filter(|b| **b)
            .count();
        if given != 1 {
            return Err(InvalidParameter::new(
                "--n/--f/--nu",
                if given == 0 {
                    "none of them".to_string()
                } else {
                    format!("{given} of them")
                },
                "exactly one of --n (disks), --f (paper's f) or --nu (area fraction)",
            )
            .into());
        }
        let (r_int, omega) = (self.r_int(), self.omega());
        // Check the geometry before converting densities with it.
        config::check_annulus_geometry(r_int, omega)?;
        Ok(match (self.n, self.f, self.nu) {
            (Some(n), _, _) => n,
            (_, Some(f), _) => config::n_from_f(f, r_int, omega)?,
            (_, _, Some(nu)) => config::n_from_nu_annulus(nu, r_int, omega)?,
            _ => unreachable!("exactly one density flag was checked above"),
        })
    }
}

/// The annulus of `--omega` … `--seed` (no box).
impl TryFrom<&SystemArgs> for MdConfig {
    type Error = Error;
    fn try_from(a: &SystemArgs) -> Result<Self, Error> {
        a.config(false)
    }
}

/// The run length: `--warmup-cpp`, `--cpp` (collisions per particle).
#[derive(Debug, Clone, clap::Args)]
pub struct RunLengthArgs {
    /// Warm-up in collisions per particle (no samples) [default: 1000].
    #[arg(long = "warmup-cpp")]
    pub warmup_cpp: Option<f64>,
    /// Measured run length after the warm-up, collisions per particle
    /// [default: 3000; with --resume: the checkpoint's, i.e. no new samples].
    #[arg(long)]
    pub cpp: Option<f64>,
}

/// The binning of the observables: `--bins`, `--kmax`, `--p1-bin-width`.
#[derive(Debug, Clone, clap::Args)]
pub struct BinningArgs {
    /// Radial bins of profile, temperature and pressure [default: 20].
    #[arg(long)]
    pub bins: Option<usize>,
    /// Largest azimuthal mode K of the spectrum [default: 5].
    #[arg(long)]
    pub kmax: Option<usize>,
    /// Bin width of the P_1 histogram in A_1²/a_0² [default: 0.02].
    #[arg(long = "p1-bin-width")]
    pub p1_bin_width: Option<f64>,
}

impl BinningArgs {
    /// True when any of these flags is given.
    pub fn any_given(&self) -> bool {
        self.bins.is_some() || self.kmax.is_some() || self.p1_bin_width.is_some()
    }
}

/// The sampling interval: `--sample-every-cpp`, `--sample-every-time`.
/// The default interval is the command's: its help is `md run`'s, and
/// `md compare-hydro` states its own.
#[derive(Debug, Clone, clap::Args)]
pub struct SamplingArgs {
    /// Sampling interval in collisions per particle (paper: 150) [default: 150].
    #[arg(long = "sample-every-cpp", conflicts_with = "sample_every_time")]
    pub sample_every_cpp: Option<f64>,
    /// Sample at fixed time intervals instead (no collision-count bias in
    /// the measured temperature).
    #[arg(long = "sample-every-time")]
    pub sample_every_time: Option<f64>,
}

impl SamplingArgs {
    /// The interval, every `default_cpp` collisions per particle unless
    /// given.
    pub fn every(&self, default_cpp: f64) -> SampleEvery {
        SampleEvery {
            cpp: self.sample_every_cpp.unwrap_or(default_cpp),
            time: self.sample_every_time,
        }
    }

    /// True when any of these flags is given.
    pub fn any_given(&self) -> bool {
        self.sample_every_cpp.is_some() || self.sample_every_time.is_some()
    }
}

/// Audit mode of an MD run: `--audit`.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct AuditArgs {
    /// Audit mode (slow): after every collision and wall hit the disks
    /// involved are checked for overlap with their neighbours and the walls;
    /// every max(N, 1000) such events and at the end, all disks and the
    /// energy ledger. The summary (events audited, worst overlap, ledger
    /// residual) goes to the JSON's `audit` and to stderr.
    #[arg(long = "audit", id = "audit")]
    pub on: bool,
}

/// How often to sample: every `cpp` collisions per particle, or every
/// `time` time units when given.
#[derive(Debug, Clone, Copy)]
pub struct SampleEvery {
    /// Interval in collisions per particle.
    pub cpp: f64,
    /// Interval in time (takes precedence).
    pub time: Option<f64>,
}

/// The plan of a run from its flag sets (defaults from this module); no
/// snapshots.
pub fn plan_spec(
    len: &RunLengthArgs,
    every: SampleEvery,
    observe: std::collections::BTreeSet<ObservableKind>,
    bins: &BinningArgs,
) -> PlanSpec {
    PlanSpec {
        warmup_cpp: len.warmup_cpp.unwrap_or(DEFAULT_WARMUP_CPP),
        cpp: len.cpp.unwrap_or(DEFAULT_CPP),
        sample_every_cpp: every.cpp,
        sample_every_time: every.time,
        observe,
        bins: bins.bins.unwrap_or(DEFAULT_BINS),
        kmax: bins.kmax.unwrap_or(DEFAULT_KMAX),
        p1_bin_width: bins.p1_bin_width.unwrap_or(DEFAULT_P1_BIN_WIDTH),
        snapshots: None,
        snapshot_every: 1,
        max_velocity_samples: PlanSpec::default().max_velocity_samples,
    }
}

/// The outputs of a run: `--json FILE`, `--csv DIR`.
#[derive(Debug, Clone, clap::Args)]
pub struct OutputArgs {
    /// Write the JSON result here (atomically) instead of stdout.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also write every profile, spectrum, histogram and time series as
    /// its own CSV into this folder (created if missing; units in the
    /// column names, provenance in a NAME.csv.json sidecar:
    /// `pandas.read_csv(path)`). In `compare-hydro`: one profile CSV per
    /// model and the transport tables.
    #[arg(long, value_name = "DIR")]
    pub csv: Option<PathBuf>,
}
