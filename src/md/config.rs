//! Run configuration of the event-driven MD engine, and its validation.
//!
//! Geometric convention (paper Sec. III): the walls are the circles
//! r = R_int and r = R_ext = Ω R_int (lengths in disk diameters, d = 1), so
//! disk centres move in R_int + ½ ≤ r ≤ R_ext − ½. Origin at the centre.
//! The periodic box has side L and positions in [0, L)².
//!
//! Density variables, never mixed:
//! ```text
//! f  = N / (π n_c R_int² (Ω² − 1)),   n_c = 2/√3   (paper's f, number density over close packing)
//! ν  = (π/(2√3)) f = N (π/4) / (π (R_ext² − R_int²))   (covered area fraction)
//! ```
//! Both are measured over the wall-to-wall area π (R_ext² − R_int²).
//! In the periodic box ν = N (π/4) / L².
use crate::InvalidParameter;
use crate::md::MdError;
use crate::md::fmath;
use crate::md::start::Start;
use crate::perturb::Perturbation;
use crate::units::{N_CLOSE, f_of_nu, nu_of_f};
use serde::{Deserialize, Serialize};

/// Smallest allowed inner radius R_int (in d).
///
/// Below a few diameters the inner wall is no longer a wall but a post of
/// the size of a disk: the wall curvature radius R_int + ½ would be
/// comparable to the disk radius, and the hydrostatic description that the
/// runs are compared with (curvature ≪ 1/d) is meaningless. The engine's
/// geometry itself is exact for any radius; this is a modelling bound.
pub const R_INT_MIN: f64 = 2.0;

/// Least radial room for the disk centres, (Ω − 1) R_int − 1 (in d).
///
/// Centres move in R_int + ½ ≤ r ≤ R_ext − ½; with no room there
/// (Ω = 1 + 1/R_int) no disk can be placed (placement keeps 10⁻⁹ from each
/// wall). 10⁻⁶ d is far above that margin and the round-off of r ≤
/// [`R_EXT_MAX`], so every Ω ≥ [`omega_min`] can be placed; such narrow
/// annuli are slow (a warning estimates their cost), not refused.
pub const RADIAL_ROOM_MIN: f64 = 1e-6;

/// The smallest Ω at inner radius `r_int`: (Ω − 1) R_int = 1 +
/// [`RADIAL_ROOM_MIN`]. The one bound both the check and its message use.
pub fn omega_min(r_int: f64) -> f64 {
    1.0 + (1.0 + RADIAL_ROOM_MIN) / r_int
}

/// Smallest periodic box side L (in d): the cell grid needs at least
/// 5 cells of side ≥ 1 (+1e-6) per dimension so that the minimum image of two
/// disks in adjacent cells is unambiguous (|Δx| < 2 s < L/2).
pub const BOX_SIDE_MIN: f64 = 6.0;

/// Largest outer radius R_ext = Ω R_int (in d).
///
/// The engine's cell grid covers the square frame (2 R_ext)² with cells of
/// side between 1 and 2, each a record of at most 9 u32 (36 bytes): at
/// R_ext = 5000 that is 10⁸ cells, ≤ 3.6 GB ([`GRID_BYTES_MAX`]). The
/// project's largest annulus, R_int = 100 at Ω = 10, has R_ext = 1000.
pub const R_EXT_MAX: f64 = 5000.0;

/// Largest periodic box side L (in d): 10⁸ cells of side ≥ 1, as
/// [`R_EXT_MAX`] (N = 10⁵ at ν = 10⁻³ has L ≈ 8900).
pub const BOX_SIDE_MAX: f64 = 10_000.0;

/// The memory bound behind [`R_EXT_MAX`] and [`BOX_SIDE_MAX`]:
/// 10⁸ cells of at most 36 bytes.
pub const GRID_BYTES_MAX: f64 = 3.6e9;

/// Largest number of disks N (the engine needs < 200 bytes per disk, the
/// observers and the initial-state builder about as much again).
pub const N_MAX: usize = 10_000_000;

/// Allowed thermal-wall temperatures T_w, in units of the initial
/// temperature T_0 = 1. A wall far colder than the gas freezes it: at
/// T_w = 1e-3 a dilute run already needs ten times the events per
/// collision, at 1e-300 it never reaches its collision target; a wall
/// 1e300 times hotter stalls the same way. Six decades either side keep
/// every run finite.
pub const T_WALL_RANGE: (f64, f64) = (1e-6, 1e6);

/// Largest covered area fraction ν the initial-state builder attempts.
///
/// Hexagonal close packing is ν = π/(2√3) ≈ 0.9069; a hexagonal lattice
/// start clipped by the curved walls and then melted in works well up to
/// about 0.80 in our geometries, above which placing N disks is not
/// guaranteed and we refuse rather than fail later.
pub const NU_MAX_PLACEABLE: f64 = 0.80;

/// Default TC-model duration t_c (time units d (m/T_0)^½).
///
/// Luding & McNamara (1998) require t_c far below the mean free time.
/// Here the mean free time of a disk is t_mf ≈ 1/(2 √π n √T g₂) with
/// g₂ the Enskog contact value: at the paper's densest clusters
/// (ν ≈ 0.8, n ≈ 1.0, g₂ ≈ 17) and a cold cluster temperature T ≈ 1e-3
/// it is t_mf ≈ 0.5, and in the hot dilute gas near the thermal wall
/// (n ≈ 0.1, T ≈ 1) t_mf ≈ 3. t_c = 1e-5 is ≥ 4 orders of magnitude
/// below both, so it only acts inside an incipient inelastic collapse,
/// where the interval between collisions shrinks geometrically to zero.
pub const TC_DEFAULT: f64 = 1e-5;

/// What a wall does to a disk that hits it. Closed set.
/// JSON: internally tagged, `{"kind": "Thermal", "temperature": 1.0}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
pub enum WallKind {
    /// Thermal wall at temperature T_w: the disk forgets its velocity and is
    /// re-emitted with the flux-weighted Maxwellian (normal component
    /// Rayleigh, tangential Gaussian of variance T_w; m = 1).
    Thermal {
        /// Wall temperature T_w (> 0).
        temperature: f64,
    },
    /// Specular reflection.
    Elastic,
    /// Normal component reversed and multiplied by μ_w.
    Inelastic {
        /// Wall restitution μ_w in (0, 1].
        mu_wall: f64,
    },
}

/// The simulation domain.
/// JSON: internally tagged, `{"kind": "Annulus", "r_int": 22.0, ...}`
/// (flat under `pandas.json_normalize`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
pub enum Domain {
    /// Annulus between circles of radii R_int and R_ext = Ω R_int.
    Annulus {
        /// Inner wall radius R_int (in d).
        r_int: f64,
        /// Aspect ratio Ω = R_ext / R_int (≥ [`omega_min`] of R_int).
        omega: f64,
        /// Inner wall behaviour.
        inner: WallKind,
        /// Outer wall behaviour.
        outer: WallKind,
    },
    /// Periodic square box of side L, no walls.
    PeriodicBox {
        /// Box side L (in d).
        side: f64,
    },
}

impl Domain {
    /// The paper's main setting: thermal inner wall at T_w, outer wall
    /// elastic (`mu_wall = None`) or inelastic with restitution μ_w.
    pub fn main_setting(r_int: f64, omega: f64, t_wall: f64, mu_wall: Option<f64>) -> Self {
        Domain::Annulus {
            r_int,
            omega,
            inner: WallKind::Thermal {
                temperature: t_wall,
            },
            outer: outer_or_elastic(mu_wall),
        }
    }

    /// The swapped setting (paper Sec. IV): elastic (or inelastic) inner
    /// wall, thermal outer wall at T_w.
    pub fn swapped_setting(r_int: f64, omega: f64, t_wall: f64, mu_wall: Option<f64>) -> Self {
        Domain::Annulus {
            r_int,
            omega,
            inner: outer_or_elastic(mu_wall),
            outer: WallKind::Thermal {
                temperature: t_wall,
            },
        }
    }

    /// Area available to the disks, measured wall to wall:
    /// π (R_ext² − R_int²) for the annulus, L² for the box.
    pub fn area(&self) -> f64 {
        match *self {
            Domain::Annulus { r_int, omega, .. } => {
                std::f64::consts::PI * r_int * r_int * (omega * omega - 1.0)
            }
            Domain::PeriodicBox { side } => side * side,
        }
    }
}

fn outer_or_elastic(mu_wall: Option<f64>) -> WallKind {
    match mu_wall {
        None | Some(1.0) => WallKind::Elastic,
        Some(mu_wall) => WallKind::Inelastic { mu_wall },
    }
}

/// Equal-width radial bins r_lo ≤ r < r_hi (in d, from the annulus centre),
/// used for the per-bin collisional virial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RadialGrid {
    /// Inner edge of the first bin.
    pub r_lo: f64,
    /// Outer edge of the last bin.
    pub r_hi: f64,
    /// Number of bins (≥ 1).
    pub bins: usize,
}

impl RadialGrid {
    /// `bins` equal bins spanning the wall-to-wall annulus R_int ≤ r ≤ R_ext.
    pub fn wall_to_wall(r_int: f64, omega: f64, bins: usize) -> Self {
        Self {
            r_lo: r_int,
            r_hi: omega * r_int,
            bins,
        }
    }

    /// Bin edges, `bins + 1` values.
    pub fn edges(&self) -> Vec<f64> {
        let w = (self.r_hi - self.r_lo) / self.bins as f64;
        (0..=self.bins).map(|k| self.r_lo + w * k as f64).collect()
    }

    /// Bin index of radius `r`, `None` outside [r_lo, r_hi).
    pub fn bin_of(&self, r: f64) -> Option<usize> {
        if !(r >= self.r_lo && r < self.r_hi) {
            return None;
        }
        let k = ((r - self.r_lo) / (self.r_hi - self.r_lo) * self.bins as f64) as usize;
        Some(k.min(self.bins - 1))
    }
}

/// Full configuration of one MD run.
///
/// The fields are private: a value exists only through [`MdConfig::new`]
/// and the `with_*` setters (or deserialisation, which goes through the
/// same checks), so every `MdConfig` is valid and the engine, the oracle
/// and the run driver never check it again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MdConfigRaw")]
pub struct MdConfig {
    domain: Domain,
    n: usize,
    mu: f64,
    tc: f64,
    seed: u64,
    initial_temperature: f64,
    audit: bool,
    virial_grid: Option<RadialGrid>,
    /// Tally the collisional loss per bin and the collisional energy
    /// transfer across the bin edges of `virial_grid` (the `transport`
    /// observable); off, and absent from the serialised form, otherwise.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    transport: bool,
    progress: bool,
    #[serde(skip_serializing_if = "Perturbation::is_none")]
    perturbation: Perturbation,
    /// The initial state (absent from the serialised form for the
    /// paper's uniform start).
    #[serde(default, skip_serializing_if = "Start::is_uniform")]
    start: Start,
}

/// The unchecked serialised form of [`MdConfig`] (checkpoints, sweep files).
#[derive(Deserialize)]
struct MdConfigRaw {
    domain: Domain,
    n: usize,
    mu: f64,
    tc: f64,
    seed: u64,
    initial_temperature: f64,
    audit: bool,
    virial_grid: Option<RadialGrid>,
    #[serde(default)]
    transport: bool,
    progress: bool,
    #[serde(default)]
    perturbation: Perturbation,
    #[serde(default)]
    start: Start,
}

impl TryFrom<MdConfigRaw> for MdConfig {
    type Error = MdError;
    fn try_from(r: MdConfigRaw) -> Result<Self, MdError> {
        let c = MdConfig {
            domain: r.domain,
            n: r.n,
            mu: r.mu,
            tc: r.tc,
            seed: r.seed,
            initial_temperature: r.initial_temperature,
            audit: r.audit,
            virial_grid: r.virial_grid,
            transport: r.transport,
            progress: r.progress,
            perturbation: r.perturbation,
            start: r.start,
        };
        c.check()?;
        Ok(c)
    }
}

impl MdConfig {
    /// A validated configuration with the documented defaults:
    /// t_c = [`TC_DEFAULT`], T_0 = 1, audit off, no virial grid, progress
    /// bar off (the CLI turns it on), no perturbation.
    ///
    /// # Errors
    /// [`MdError::Invalid`] naming the parameter and its allowed range, for:
    /// R_int < [`R_INT_MIN`]; Ω < [`omega_min`]`(R_int)` (no room for the
    /// disk centres); μ or μ_w outside (0, 1]; T_w outside [`T_WALL_RANGE`]; N < 1;
    /// ν > [`NU_MAX_PLACEABLE`]; box side outside
    /// [[`BOX_SIDE_MIN`], [`BOX_SIDE_MAX`]]; any non-finite value.
    pub fn new(domain: Domain, n: usize, mu: f64, seed: u64) -> Result<Self, MdError> {
        let c = Self {
            domain,
            n,
            mu,
            tc: TC_DEFAULT,
            seed,
            initial_temperature: 1.0,
            audit: false,
            virial_grid: None,
            transport: false,
            progress: false,
            perturbation: Perturbation::None,
            start: Start::Uniform,
        };
        c.check()?;
        Ok(c)
    }

    /// The same run with TC-model duration `tc`.
    ///
    /// # Errors
    /// [`MdError::Invalid`] unless t_c ≥ 0 and finite (0 switches it off).
    pub fn with_tc(mut self, tc: f64) -> Result<Self, MdError> {
        check_tc(tc)?;
        self.tc = tc;
        Ok(self)
    }

    /// The same run with a radial grid for the per-bin collisional virial.
    ///
    /// # Errors
    /// [`MdError::Invalid`] for an empty or non-finite grid, or any grid in
    /// the periodic box.
    pub fn with_virial_grid(mut self, grid: Option<RadialGrid>) -> Result<Self, MdError> {
        check_virial_grid(&self.domain, grid.as_ref())?;
        self.virial_grid = grid;
        Ok(self)
    }

    /// The same run with the transport tallies on or off: the collisional
    /// energy loss per bin of the virial grid (at the contact point) and
    /// the collisional energy transfer across its inner bin edges.
    ///
    /// # Errors
    /// [`MdError::Invalid`] when switched on without a virial grid.
    pub fn with_transport(mut self, on: bool) -> Result<Self, MdError> {
        self.transport = on;
        self.check()?;
        Ok(self)
    }

    /// The same run with an initial Maxwellian at temperature `t0`.
    ///
    /// # Errors
    /// [`MdError::Invalid`] unless T_0 > 0 and finite.
    pub fn with_initial_temperature(mut self, t0: f64) -> Result<Self, MdError> {
        InvalidParameter::check_gt(crate::Param::T0, t0, 0.0, "T_0 > 0 (finite)")?;
        self.initial_temperature = t0;
        Ok(self)
    }

    /// The same run with audit mode on or off (overlap checks after every
    /// event and an energy ledger).
    pub fn with_audit(mut self, audit: bool) -> Self {
        self.audit = audit;
        self
    }

    /// The same run with its progress display on stderr on or off.
    pub fn with_progress(mut self, progress: bool) -> Self {
        self.progress = progress;
        self
    }

    /// The same run under a test-only physics perturbation
    /// ([`Perturbation::Restitution`] acts on the collision rule).
    pub fn with_perturbation(mut self, perturbation: Perturbation) -> Self {
        self.perturbation = perturbation;
        self
    }

    /// The same run from the initial state `start`.
    ///
    /// # Errors
    /// [`MdError::Invalid`] (`start`) for a radial start outside an
    /// annulus, or one whose table does not cover the disk centres' range
    /// [R_int + ½, R_ext − ½].
    pub fn with_start(mut self, start: Start) -> Result<Self, MdError> {
        check_start(&self.domain, &start)?;
        self.start = start;
        Ok(self)
    }

    /// Geometry and walls.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }
    /// Number of disks N (≥ 1).
    pub fn n(&self) -> usize {
        self.n
    }
    /// Disk–disk restitution μ in (0, 1] (paper eq. velocs).
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// TC-model duration t_c ≥ 0 (0: off); see [`TC_DEFAULT`].
    pub fn tc(&self) -> f64 {
        self.tc
    }
    /// Scene seed for all named random streams.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Temperature of the initial Maxwellian (paper: T_0 = 1).
    pub fn initial_temperature(&self) -> f64 {
        self.initial_temperature
    }
    /// Audit mode: overlap checks after every event and an energy ledger.
    pub fn audit(&self) -> bool {
        self.audit
    }
    /// Radial grid for the per-bin collisional virial (annulus only).
    pub fn virial_grid(&self) -> Option<&RadialGrid> {
        self.virial_grid.as_ref()
    }
    /// Transport tallies on (see [`MdConfig::with_transport`]).
    pub fn transport(&self) -> bool {
        self.transport
    }
    /// Show progress on stderr: a bar when stderr is a terminal, plain
    /// lines otherwise (see [`crate::md::engine::progress`]).
    pub fn progress(&self) -> bool {
        self.progress
    }
    /// The test-only perturbation ([`Perturbation::None`] in every real run).
    pub fn perturbation(&self) -> Perturbation {
        self.perturbation
    }
    /// The initial state ([`Start::Uniform`]: the paper's).
    pub fn start(&self) -> &Start {
        &self.start
    }

    /// The restitution the collision rule uses: μ, or μ − 0.02 under
    /// [`Perturbation::Restitution`].
    pub fn mu_pair(&self) -> f64 {
        match self.perturbation {
            Perturbation::Restitution => self.mu - 0.02,
            _ => self.mu,
        }
    }

    /// The configuration of the initial-state melt: the same disks and
    /// geometry with elastic walls, elastic collisions (μ = 1), no TC model,
    /// no audit and no virial grid (the perturbation is kept).
    pub(crate) fn melt(&self) -> Self {
        let mut melt = self.clone();
        melt.mu = 1.0;
        melt.tc = 0.0;
        melt.audit = false;
        melt.virial_grid = None;
        melt.transport = false;
        if let Domain::Annulus { inner, outer, .. } = &mut melt.domain {
            *inner = WallKind::Elastic;
            *outer = WallKind::Elastic;
        }
        melt
    }

    /// Covered area fraction ν = N (π/4) / area.
    pub fn nu(&self) -> f64 {
        self.n as f64 * std::f64::consts::FRAC_PI_4 / self.domain.area()
    }

    fn check(&self) -> Result<(), MdError> {
        match &self.domain {
            Domain::Annulus {
                r_int,
                omega,
                inner,
                outer,
            } => {
                check_annulus_geometry(*r_int, *omega)?;
                check_wall(inner)?;
                check_wall(outer)?;
            }
            Domain::PeriodicBox { side } => {
                if !(side.is_finite() && *side >= BOX_SIDE_MIN && *side <= BOX_SIDE_MAX) {
                    return Err(InvalidParameter::new(
                        crate::Param::BoxSide,
                        side,
                        format!(
                            "box side {BOX_SIDE_MIN} ≤ L ≤ {BOX_SIDE_MAX} (the cell grid of L² must stay below {:.1} GB)",
                            GRID_BYTES_MAX / 1e9
                        ),
                    )
                    .into());
                }
            }
        }
        if !(self.mu.is_finite() && self.mu > 0.0 && self.mu <= 1.0) {
            return Err(InvalidParameter::new(crate::Param::Mu, self.mu, "0 < μ ≤ 1").into());
        }
        check_tc(self.tc)?;
        InvalidParameter::check_gt(
            crate::Param::T0,
            self.initial_temperature,
            0.0,
            "T_0 > 0 (finite)",
        )?;
        if self.n < 1 || self.n > N_MAX {
            return Err(
                InvalidParameter::new(crate::Param::N, self.n, format!("1 ≤ N ≤ {N_MAX}")).into(),
            );
        }
        let nu = self.nu();
        // (a relative 1e-12 of slack: the box side from ν = 0.8 gives back
        // ν = 0.8 only up to round-off)
        if nu > NU_MAX_PLACEABLE * (1.0 + 1e-12) {
            let n_max =
                (NU_MAX_PLACEABLE * self.domain.area() / std::f64::consts::FRAC_PI_4).floor();
            return Err(InvalidParameter::new(
                crate::Param::N,
                self.n,
                format!(
                    "N ≤ {n_max} here (covered fraction ν = {nu:.4} exceeds the placeable maximum {NU_MAX_PLACEABLE})"
                ),
            )
            .into());
        }
        check_virial_grid(&self.domain, self.virial_grid.as_ref())?;
        check_start(&self.domain, &self.start)?;
        #[cfg(test)]
        crate::error::validation_count::count(crate::error::validation_count::Kind::Md);
        Ok(())
    }
}

fn check_tc(tc: f64) -> Result<(), MdError> {
    if !(tc.is_finite() && tc >= 0.0) {
        return Err(InvalidParameter::new(
            crate::Param::Tc,
            tc,
            "t_c ≥ 0 (finite; 0 switches the TC model off)",
        )
        .into());
    }
    Ok(())
}

fn check_start(domain: &Domain, start: &Start) -> Result<(), MdError> {
    let Start::Radial(table) = start else {
        return Ok(());
    };
    match *domain {
        Domain::Annulus { r_int, omega, .. } => {
            Ok(table.check_covers(r_int + 0.5, omega * r_int - 0.5)?)
        }
        Domain::PeriodicBox { .. } => Err(InvalidParameter::new(
            crate::Param::Start,
            "a radial profile",
            "the uniform start in the periodic box (a radial start needs an annulus)",
        )
        .into()),
    }
}

fn check_virial_grid(domain: &Domain, grid: Option<&RadialGrid>) -> Result<(), MdError> {
    let Some(g) = grid else { return Ok(()) };
    if matches!(domain, Domain::PeriodicBox { .. }) {
        return Err(InvalidParameter::new(
            crate::Param::VirialGrid,
            "given",
            "none in the periodic box (radial bins need an annulus)",
        )
        .into());
    }
    let ok = g.bins >= 1 && g.r_lo.is_finite() && g.r_hi.is_finite() && g.r_hi > g.r_lo;
    if !ok {
        return Err(InvalidParameter::new(
            crate::Param::VirialGrid,
            format!("[{}, {}) in {} bins", g.r_lo, g.r_hi, g.bins),
            "≥ 1 bins over a finite interval r_lo < r_hi",
        )
        .into());
    }
    Ok(())
}

/// Check the annulus geometry: R_int ≥ [`R_INT_MIN`], Ω ≥
/// [`omega_min`]`(R_int)` (room for the disk centres), and R_ext = Ω R_int
/// ≤ [`R_EXT_MAX`] (the cell-grid memory bound), naming Ω or R_int.
///
/// # Errors
/// [`MdError::Invalid`] naming the parameter and the limit.
pub fn check_annulus_geometry(r_int: f64, omega: f64) -> Result<(), MdError> {
    if !(r_int.is_finite() && r_int >= R_INT_MIN) {
        return Err(InvalidParameter::new(
            crate::Param::RInt,
            r_int,
            format!("R_int ≥ {R_INT_MIN} disk diameters (finite)"),
        )
        .into());
    }
    let lo = omega_min(r_int);
    if omega.is_nan() || omega < lo {
        return Err(InvalidParameter::new(
            crate::Param::Omega,
            omega,
            format!(
                "Ω ≥ {lo} at R_int = {r_int}: (Ω − 1) R_int ≥ 1 + {RADIAL_ROOM_MIN:e}, room for the disk centres between the walls"
            ),
        )
        .into());
    }
    let r_ext = omega * r_int;
    if r_ext.is_nan() || r_ext > R_EXT_MAX {
        let why = format!(
            "R_ext = Ω R_int ≤ {R_EXT_MAX} d (the cell grid of the (2 R_ext)² frame must stay below {:.1} GB)",
            GRID_BYTES_MAX / 1e9
        );
        return Err(if R_EXT_MAX / omega >= R_INT_MIN {
            InvalidParameter::new(
                crate::Param::RInt,
                r_int,
                format!("R_int ≤ {} at Ω = {omega}: {why}", R_EXT_MAX / omega),
            )
        } else {
            InvalidParameter::new(
                crate::Param::Omega,
                omega,
                format!("Ω ≤ {} at R_int = {r_int}: {why}", R_EXT_MAX / r_int),
            )
        }
        .into());
    }
    Ok(())
}

/// `x` rounded down (`up` = false) or up to 6 significant digits, for
/// advice that must be satisfiable when typed back.
fn six_digits(x: f64, up: bool) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let e = 10f64.powi(5 - fmath::log10(x).floor() as i32);
    if up {
        (x * e).ceil() / e
    } else {
        (x * e).floor() / e
    }
}

/// Largest N that validation accepts in an annulus of this area.
fn n_max_for_area(area: f64) -> usize {
    ((NU_MAX_PLACEABLE * area / std::f64::consts::FRAC_PI_4).floor() as usize).min(N_MAX)
}

fn check_wall(w: &WallKind) -> Result<(), MdError> {
    match *w {
        WallKind::Thermal { temperature } => {
            InvalidParameter::check_in(
                crate::Param::TWall,
                temperature,
                T_WALL_RANGE.0,
                T_WALL_RANGE.1,
                "1e-6 ≤ T_w ≤ 1e6 (in units of the initial T_0 = 1)",
            )?;
        }
        WallKind::Elastic => {}
        WallKind::Inelastic { mu_wall } => {
            if !(mu_wall.is_finite() && mu_wall > 0.0 && mu_wall <= 1.0) {
                return Err(
                    InvalidParameter::new(crate::Param::MuWall, mu_wall, "0 < μ_w ≤ 1").into(),
                );
            }
        }
    }
    Ok(())
}

/// N from the paper's f, rounded to the nearest integer (inverse of [`crate::units::f_of_n`]).
///
/// # Errors
/// [`MdError::Invalid`] (`--f`) if f is not finite and > 0, or the rounded
/// N is 0 or above what validation accepts (ν ≤ [`NU_MAX_PLACEABLE`],
/// N ≤ [`N_MAX`]); the message gives the f range that works here.
pub fn n_from_f(f: f64, r_int: f64, omega: f64) -> Result<usize, MdError> {
    InvalidParameter::check_gt(crate::Param::F, f, 0.0, "f > 0 (finite)")?;
    let per_f = std::f64::consts::PI * N_CLOSE * r_int * r_int * (omega * omega - 1.0);
    let n = (f * per_f).round();
    let n_max = n_max_for_area(std::f64::consts::PI * r_int * r_int * (omega * omega - 1.0));
    if !(n >= 1.0 && n <= n_max as f64) {
        return Err(InvalidParameter::new(
            crate::Param::F,
            f,
            format!(
                "{} ≤ f ≤ {} here (1 ≤ N ≤ {n_max}: covered fraction ν ≤ {NU_MAX_PLACEABLE}, N ≤ {N_MAX})",
                six_digits(0.5 / per_f, true).max(f64::MIN_POSITIVE),
                six_digits(n_max as f64 / per_f, false)
            ),
        )
        .into());
    }
    Ok(n as usize)
}

/// N for a covered fraction ν in an annulus (rounded):
/// N = ν π (R_ext² − R_int²) / (π/4).
///
/// # Errors
/// [`MdError::Invalid`] (`--nu`) if ν is not in (0, 1) or N rounds to 0 or
/// above what validation accepts; the message gives the ν range.
pub fn n_from_nu_annulus(nu: f64, r_int: f64, omega: f64) -> Result<usize, MdError> {
    if !(nu.is_finite() && nu > 0.0 && nu < 1.0) {
        return Err(InvalidParameter::new(crate::Param::Nu, nu, "0 < ν < 1").into());
    }
    let per_f = std::f64::consts::PI * N_CLOSE * r_int * r_int * (omega * omega - 1.0);
    n_from_f(f_of_nu(nu), r_int, omega).map_err(|_| {
        let n_max = n_max_for_area(std::f64::consts::PI * r_int * r_int * (omega * omega - 1.0));
        InvalidParameter::new(
            crate::Param::Nu,
            nu,
            format!(
                "{} ≤ ν ≤ {} here (1 ≤ N ≤ {n_max}: ν ≤ {NU_MAX_PLACEABLE} placeable, N ≤ {N_MAX})",
                six_digits(nu_of_f(0.5 / per_f), true),
                six_digits(nu_of_f(n_max as f64 / per_f), false)
            ),
        )
        .into()
    })
}

/// Periodic box side L for N disks at covered fraction ν: L = sqrt(N π / (4 ν)).
///
/// # Errors
/// [`MdError::Invalid`]: `--n` if N is outside 1..=[`N_MAX`]; `--nu` if ν
/// is not in (0, [`NU_MAX_PLACEABLE`]] or gives a side outside
/// [[`BOX_SIDE_MIN`], [`BOX_SIDE_MAX`]] (the message gives the ν range for
/// this N).
pub fn box_side_for_nu(n: usize, nu: f64) -> Result<f64, MdError> {
    if !(1..=N_MAX).contains(&n) {
        return Err(InvalidParameter::new(crate::Param::N, n, format!("1 ≤ N ≤ {N_MAX}")).into());
    }
    let a = n as f64 * std::f64::consts::FRAC_PI_4;
    let side = (a / nu).sqrt();
    let ok = nu.is_finite()
        && nu > 0.0
        && nu <= NU_MAX_PLACEABLE
        && (BOX_SIDE_MIN..=BOX_SIDE_MAX).contains(&side);
    if !ok {
        let lo = a / (BOX_SIDE_MAX * BOX_SIDE_MAX);
        let hi = (a / (BOX_SIDE_MIN * BOX_SIDE_MIN)).min(NU_MAX_PLACEABLE);
        return Err(InvalidParameter::new(
            crate::Param::Nu,
            nu,
            format!(
                "{} ≤ ν ≤ {} for N = {n} in the box (ν ≤ {NU_MAX_PLACEABLE} placeable; side {BOX_SIDE_MIN} ≤ L ≤ {BOX_SIDE_MAX})",
                six_digits(lo, true),
                six_digits(hi, false)
            ),
        )
        .into());
    }
    Ok(side)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::units::f_of_n;

    fn paper_domain(r_int: f64, omega: f64, mu_wall: Option<f64>) -> Domain {
        Domain::main_setting(r_int, omega, 1.0, mu_wall)
    }

    fn paper(n: usize) -> MdConfig {
        MdConfig::new(paper_domain(22.0, 4.0, None), n, 0.92, 1).unwrap()
    }

    #[test]
    fn f_and_nu_round_trip_and_differ() {
        let f = f_of_n(5267, 22.0, 4.0);
        assert_eq!(n_from_f(f, 22.0, 4.0).unwrap(), 5267);
        let nu = nu_of_f(f);
        assert!((paper(5267).nu() - nu).abs() < 1e-12);
        assert!((f_of_nu(nu) - f).abs() < 1e-12);
        assert!(nu < f);
    }

    fn param_of<T: std::fmt::Debug>(r: Result<T, MdError>) -> crate::Param {
        match r {
            Err(MdError::Invalid(p)) => p.param,
            other => panic!("expected invalid, got {other:?}"),
        }
    }

    #[test]
    fn bad_inputs_name_their_parameter() {
        use crate::Param;
        // (R_int, Ω, μ_w, N, μ) and the parameter each bad value names.
        let cases = [
            (22.0, 1.0, None, 100, 0.92, Param::Omega),
            (1.0, 4.0, None, 100, 0.92, Param::RInt),
            (22.0, 4.0, None, 100, 0.0, Param::Mu),
            (22.0, 4.0, None, 100, f64::NAN, Param::Mu),
            (22.0, 4.0, Some(1.5), 100, 0.92, Param::MuWall),
            (22.0, 4.0, None, 0, 0.92, Param::N),
            (22.0, 4.0, None, 100_000, 0.92, Param::N),
        ];
        for (r_int, omega, mu_wall, n, mu, param) in cases {
            let cfg = MdConfig::new(paper_domain(r_int, omega, mu_wall), n, mu, 1);
            assert_eq!(param_of(cfg), param, "{r_int} {omega} {mu_wall:?} {n} {mu}");
        }
        assert_eq!(param_of(paper(100).with_tc(-1.0)), Param::Tc);
        assert_eq!(
            param_of(
                MdConfig::new(Domain::PeriodicBox { side: 20.0 }, 10, 1.0, 1)
                    .unwrap()
                    .with_virial_grid(Some(RadialGrid::wall_to_wall(22.0, 4.0, 4)))
            ),
            Param::VirialGrid
        );
    }

    #[test]
    fn deserialising_an_invalid_config_is_refused() {
        let good = serde_json::to_string(&paper(100)).unwrap();
        let back: MdConfig = serde_json::from_str(&good).unwrap();
        assert_eq!(back, paper(100));
        // The serialised form carries no perturbation field when there is none.
        assert!(!good.contains("perturbation"));
        let bad = good.replace("\"mu\":0.92", "\"mu\":1.5");
        assert_ne!(bad, good);
        let e = serde_json::from_str::<MdConfig>(&bad).unwrap_err();
        assert!(e.to_string().contains("μ"), "{e}");
        let bad_n = good.replace("\"n\":100", "\"n\":0");
        assert!(serde_json::from_str::<MdConfig>(&bad_n).is_err());
    }

    #[test]
    fn setters_do_not_revalidate_the_whole_config() {
        let before = crate::error::validation_count::get(crate::error::validation_count::Kind::Md);
        let c = paper(100)
            .with_tc(0.0)
            .unwrap()
            .with_audit(true)
            .with_progress(false)
            .with_virial_grid(Some(RadialGrid::wall_to_wall(22.0, 4.0, 8)))
            .unwrap();
        assert_eq!(
            crate::error::validation_count::get(crate::error::validation_count::Kind::Md) - before,
            1
        );
        assert_eq!(c.tc(), 0.0);
        assert!(c.audit());
    }
}
