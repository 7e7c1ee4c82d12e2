//! Initial state (paper Sec. III): a uniform random distribution of
//! non-overlapping disks and Maxwellian velocities at T_0; or, for a
//! radial start ([`crate::md::start`]), disks drawn from a profile n(r)
//! with velocities at the local T(r) ([`positions`], [`velocities`]).
//!
//! Positions: random sequential addition (RSA) with a cell grid of side 1,
//! drawing from stream `InitialPositions` (annulus: r² uniform on
//! [(R_int+½)², (R_ext−½)²], θ uniform; box: uniform in [0, L)²), with a
//! budget of 200 N + 10⁴ trial insertions. RSA jams near ν ≈ 0.547 and is
//! slow well before; when the budget runs out we start instead from the
//! widest hexagonal lattice that holds N disks inside the domain, take a
//! random subset of its sites, and melt it: 20 collisions per particle of
//! elastic dynamics with elastic walls (velocities from the same
//! `InitialPositions` stream), after which the positions are kept and the
//! velocities discarded.
//!
//! Velocities: each component N(0, T_0) from stream `InitialVelocities`
//! (Box–Muller); in the periodic box the mean velocity is subtracted (total
//! momentum is conserved there and would otherwise drift the whole gas).
use crate::md::MdError;
use crate::md::collide::standard_normal;
use crate::md::config::{Domain, MdConfig};
use crate::md::engine::{Engine, SampleSchedule, Stop};
use crate::md::fmath;
use crate::md::start::{RadialStart, Start};
use crate::rng::{self, Purpose};
use rand::RngExt;
use rand_chacha::ChaCha20Rng;

/// Collisions per particle of elastic dynamics that melt a lattice start.
pub const MELT_CPP: f64 = 20.0;

/// Disks keep at least this much more than contact distance at placement.
const PLACE_MARGIN: f64 = 1e-9;

struct Grid {
    origin: f64,
    m: i64,
    periodic: Option<f64>,
    cells: Vec<Vec<u32>>,
}

/// Most cells of the placement grid: cells of side ≥ 1 over the frame,
/// but never more than about 4 per disk (a sparse gas gets larger cells;
/// the overlap test is exact whatever the cell side ≥ 1, so the positions
/// do not depend on it). 24 bytes per cell.
const GRID_CELLS_MAX: f64 = 1e8;

impl Grid {
    /// A grid over the square `[origin, origin + extent)²` for about
    /// `disks` disks.
    ///
    /// # Errors
    /// [`MdError::Invalid`] for a non-finite extent, or more than
    /// [`GRID_CELLS_MAX`] cells (10⁸, 2.4 GB) even at 4 cells per disk.
    fn new(origin: f64, extent: f64, periodic: Option<f64>, disks: usize) -> Result<Self, MdError> {
        let fine = (extent / 1.0).floor().max(1.0);
        let sparse = (4.0 * disks as f64 + 64.0).sqrt().ceil();
        let m = fine.min(sparse);
        if !(extent.is_finite() && origin.is_finite() && m * m <= GRID_CELLS_MAX) {
            return Err(crate::InvalidParameter::new(
                "placement grid",
                format!("{m}² cells over a frame of side {extent} d"),
                format!(
                    "at most {GRID_CELLS_MAX:e} cells (R_ext ≤ {} d, box side ≤ {} d, N ≤ {})",
                    crate::md::config::R_EXT_MAX,
                    crate::md::config::BOX_SIDE_MAX,
                    crate::md::config::N_MAX
                ),
            )
            .into());
        }
        let m = m as i64;
        Ok(Self {
            origin,
            m,
            periodic,
            cells: vec![Vec::new(); (m * m) as usize],
        })
    }
    fn side(&self, extent: f64) -> f64 {
        extent / self.m as f64
    }
    fn free(&self, pos: &[[f64; 2]], p: [f64; 2], s: f64) -> bool {
        let cx = (((p[0] - self.origin) / s).floor() as i64).clamp(0, self.m - 1);
        let cy = (((p[1] - self.origin) / s).floor() as i64).clamp(0, self.m - 1);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (mut a, mut b) = (cx + dx, cy + dy);
                if self.periodic.is_some() {
                    a = a.rem_euclid(self.m);
                    b = b.rem_euclid(self.m);
                } else if a < 0 || b < 0 || a >= self.m || b >= self.m {
                    continue;
                }
                for &k in &self.cells[(b * self.m + a) as usize] {
                    let q = pos[k as usize];
                    let (mut ddx, mut ddy) = (p[0] - q[0], p[1] - q[1]);
                    if let Some(l) = self.periodic {
                        ddx -= l * (ddx / l).round();
                        ddy -= l * (ddy / l).round();
                    }
                    if ddx * ddx + ddy * ddy < (1.0 + PLACE_MARGIN) * (1.0 + PLACE_MARGIN) {
                        return false;
                    }
                }
            }
        }
        true
    }
    fn insert(&mut self, p: [f64; 2], k: usize, s: f64) {
        let cx = (((p[0] - self.origin) / s).floor() as i64).clamp(0, self.m - 1);
        let cy = (((p[1] - self.origin) / s).floor() as i64).clamp(0, self.m - 1);
        self.cells[(cy * self.m + cx) as usize].push(k as u32);
    }
}

/// (origin, extent, periodic side) of the square holding the domain.
fn frame(d: &Domain) -> (f64, f64, Option<f64>) {
    match *d {
        Domain::Annulus { r_int, omega, .. } => (-omega * r_int, 2.0 * omega * r_int, None),
        Domain::PeriodicBox { side } => (0.0, side, Some(side)),
    }
}

fn inside(d: &Domain, p: [f64; 2]) -> bool {
    match *d {
        Domain::Annulus { r_int, omega, .. } => {
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            r >= r_int + 0.5 + PLACE_MARGIN && r <= omega * r_int - 0.5 - PLACE_MARGIN
        }
        Domain::PeriodicBox { side } => p[0] >= 0.0 && p[0] < side && p[1] >= 0.0 && p[1] < side,
    }
}

/// `Ok(None)` when the trial budget runs out.
fn rsa(cfg: &MdConfig, rng: &mut ChaCha20Rng) -> Result<Option<Vec<[f64; 2]>>, MdError> {
    let (origin, extent, periodic) = frame(cfg.domain());
    let mut grid = Grid::new(origin, extent, periodic, cfg.n())?;
    let s = grid.side(extent);
    let mut pos = Vec::with_capacity(cfg.n());
    let budget = 200 * cfg.n() as u64 + 10_000;
    let mut tries = 0u64;
    while pos.len() < cfg.n() {
        if tries >= budget {
            return Ok(None);
        }
        tries += 1;
        let p = match cfg.domain() {
            Domain::Annulus { r_int, omega, .. } => {
                let (a, b) = (
                    r_int + 0.5 + PLACE_MARGIN,
                    omega * r_int - 0.5 - PLACE_MARGIN,
                );
                let r2 = a * a + (b * b - a * a) * rng.random::<f64>();
                let th = std::f64::consts::TAU * rng.random::<f64>();
                let r = r2.sqrt();
                fmath::polar(r, th)
            }
            Domain::PeriodicBox { side } => {
                [side * rng.random::<f64>(), side * rng.random::<f64>()]
            }
        };
        if !inside(cfg.domain(), p) || !grid.free(&pos, p, s) {
            continue;
        }
        grid.insert(p, pos.len(), s);
        pos.push(p);
    }
    Ok(Some(pos))
}

/// Sites of a hexagonal lattice of spacing `a` inside the domain that do not
/// overlap each other (periodic images included).
fn lattice_sites(d: &Domain, a: f64, disks: usize) -> Result<Vec<[f64; 2]>, MdError> {
    let (origin, extent, periodic) = frame(d);
    let h = a * 3f64.sqrt() / 2.0;
    let rows = (extent / h).floor() as i64 + 1;
    let cols = (extent / a).floor() as i64 + 1;
    let mut grid = Grid::new(origin, extent, periodic, disks)?;
    let s = grid.side(extent);
    let mut out = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let p = [
                origin + 0.25 + c as f64 * a + if r % 2 == 1 { 0.5 * a } else { 0.0 },
                origin + 0.25 + r as f64 * h,
            ];
            if inside(d, p) && grid.free(&out, p, s) {
                grid.insert(p, out.len(), s);
                out.push(p);
            }
        }
    }
    Ok(out)
}

fn lattice_melted(cfg: &MdConfig, rng: &mut ChaCha20Rng) -> Result<Vec<[f64; 2]>, MdError> {
    let nu = cfg.nu();
    let mut a = (std::f64::consts::PI / (2.0 * 3f64.sqrt()) / nu)
        .sqrt()
        .max(1.0 + 2.0 * PLACE_MARGIN);
    let mut sites = lattice_sites(cfg.domain(), a, cfg.n())?;
    while sites.len() < cfg.n() {
        a *= 0.995;
        if a < 1.0 + 2.0 * PLACE_MARGIN {
            return Err(MdError::Placement {
                n: cfg.n(),
                nu,
                why: format!(
                    "a hexagonal lattice of spacing 1 holds only {} sites here, so the lattice start takes at most {} disks at this size (ν = 0.8 is not reached in small or narrow domains)",
                    sites.len(),
                    sites.len()
                ),
            });
        }
        sites = lattice_sites(cfg.domain(), a, cfg.n())?;
    }
    // random subset: partial Fisher–Yates
    for k in 0..cfg.n() {
        let j = k + (rng.random::<u64>() % (sites.len() - k) as u64) as usize;
        sites.swap(k, j);
    }
    sites.truncate(cfg.n());
    // melt: elastic dynamics, elastic walls, no TC
    let melt = cfg.melt();
    let vel: Vec<[f64; 2]> = (0..cfg.n())
        .map(|_| [standard_normal(rng), standard_normal(rng)])
        .collect();
    let mut e = Engine::from_state(&melt, &sites, &vel);
    e.run(
        Stop::CollisionsPerParticle(MELT_CPP),
        SampleSchedule::none(),
        &mut [],
    )?;
    let v = e.view();
    Ok(v.positions.to_vec())
}

/// Initial positions for a validated configuration.
///
/// # Errors
/// [`MdError::Placement`] when even the lattice start cannot hold N disks,
/// or a radial start cannot place a disk at its drawn radius.
pub fn positions(cfg: &MdConfig) -> Result<Vec<[f64; 2]>, MdError> {
    let mut rng = rng::stream(cfg.seed(), Purpose::InitialPositions);
    if let Start::Radial(table) = cfg.start() {
        return radial(cfg, table, &mut rng);
    }
    match rsa(cfg, &mut rng)? {
        Some(p) => Ok(p),
        None => lattice_melted(cfg, &mut rng),
    }
}

/// Angles tried at one drawn radius before the radial start gives up.
pub const RADIAL_ANGLE_TRIES: u64 = 10_000;

/// Radial start ([`crate::md::start`]): each disk's radius is drawn from
/// `n(r) r` by rejection (proposal uniform in area, r² uniform on the
/// centres' range; accepted with probability n(r)/n_max, so the accepted
/// radii follow the interpolated profile exactly), then angles uniform
/// in [0, 2π) are tried at that radius until the disk overlaps none placed
/// before. Keeping the radius while retrying the angle keeps the radial
/// distribution unbiased by crowding (a redrawn radius would thin the
/// dense rings).
fn radial(
    cfg: &MdConfig,
    table: &RadialStart,
    rng: &mut ChaCha20Rng,
) -> Result<Vec<[f64; 2]>, MdError> {
    let Domain::Annulus { r_int, omega, .. } = *cfg.domain() else {
        unreachable!("MdConfig refuses a radial start outside an annulus")
    };
    let (origin, extent, periodic) = frame(cfg.domain());
    let mut grid = Grid::new(origin, extent, periodic, cfg.n())?;
    let s = grid.side(extent);
    let (a, b) = (
        r_int + 0.5 + PLACE_MARGIN,
        omega * r_int - 0.5 - PLACE_MARGIN,
    );
    let n_max = table.density_max_on(a, b);
    let mut pos = Vec::with_capacity(cfg.n());
    while pos.len() < cfg.n() {
        let r = loop {
            let r = (a * a + (b * b - a * a) * rng.random::<f64>()).sqrt();
            if rng.random::<f64>() * n_max < table.density_at(r) {
                break r;
            }
        };
        let placed = (0..RADIAL_ANGLE_TRIES).find_map(|_| {
            let th = std::f64::consts::TAU * rng.random::<f64>();
            let p = fmath::polar(r, th);
            (inside(cfg.domain(), p) && grid.free(&pos, p, s)).then_some(p)
        });
        let Some(p) = placed else {
            return Err(MdError::Placement {
                n: cfg.n(),
                nu: cfg.nu(),
                why: format!(
                    "the radial start found no free angle at r = {r:.4} d in {RADIAL_ANGLE_TRIES} tries after {} disks (the profile is too dense there for random placement; the uniform start melts a lattice instead)",
                    pos.len()
                ),
            });
        };
        grid.insert(p, pos.len(), s);
        pos.push(p);
    }
    Ok(pos)
}

/// Initial velocities for the positions `pos` of a validated
/// configuration: [`maxwellian`] at T_0 for the uniform start; for a
/// radial start each component N(0, T(r_i)) at the disk's radius, from the
/// same `InitialVelocities` stream.
pub fn velocities(cfg: &MdConfig, pos: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let Start::Radial(table) = cfg.start() else {
        return maxwellian(cfg);
    };
    let mut rng = rng::stream(cfg.seed(), Purpose::InitialVelocities);
    pos.iter()
        .map(|p| {
            let s = table.temperature_at(fmath::hypot(p[0], p[1])).sqrt();
            [s * standard_normal(&mut rng), s * standard_normal(&mut rng)]
        })
        .collect()
}

/// Maxwellian velocities at T_0 (box: mean velocity removed).
pub fn maxwellian(cfg: &MdConfig) -> Vec<[f64; 2]> {
    let mut rng = rng::stream(cfg.seed(), Purpose::InitialVelocities);
    let s = cfg.initial_temperature().sqrt();
    let mut v: Vec<[f64; 2]> = (0..cfg.n())
        .map(|_| [s * standard_normal(&mut rng), s * standard_normal(&mut rng)])
        .collect();
    if matches!(cfg.domain(), Domain::PeriodicBox { .. }) && cfg.n() > 1 {
        let n = cfg.n() as f64;
        let mx = v.iter().map(|a| a[0]).sum::<f64>() / n;
        let my = v.iter().map(|a| a[1]).sum::<f64>() / n;
        for a in &mut v {
            a[0] -= mx;
            a[1] -= my;
        }
    }
    v
}
