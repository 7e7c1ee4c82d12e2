//! Particle state and event execution, shared by the fast engine and the
//! all-pairs reference scheduler (so the oracle test checks the scheduling,
//! with identical arithmetic on both sides).
//!
//! Lazy (delayed-state) updates: disk i is stored at its own last-update
//! time `t[i]`; its position at time τ is `x[i] + vx[i] (τ − t[i])`.
//! Every prediction is a pure function of the stored states (it advances
//! both disks to t_ref = max(t_i, t_j)), so it does not depend on when or
//! by which scheduler it is made.
use crate::md::collide;
use crate::md::config::{Domain, MdConfig, RadialGrid, WallKind};
use crate::md::geometry;
use crate::md::sample::Accumulators;
use crate::rng::{self, Purpose};
use rand_chacha::ChaCha20Rng;

/// Event kinds in their rank of the total order (time, kind, ids).
pub(crate) const KIND_PAIR: u64 = 0;
/// Disk hits the inner wall.
pub(crate) const KIND_INNER: u64 = 1;
/// Disk hits the outer wall.
pub(crate) const KIND_OUTER: u64 = 2;
/// Disk crosses a cell edge (engine only; not hashed).
pub(crate) const KIND_CROSS: u64 = 3;

/// Tie-break word of an event: kind, then the lower id, then the higher
/// id (or the crossing direction). Ids below 2³⁰.
#[inline]
pub(crate) fn tie(kind: u64, a: usize, b: usize) -> u64 {
    (kind << 60) | ((a as u64) << 30) | b as u64
}

/// Kind of a tie word.
#[inline]
pub(crate) fn tie_kind(t: u64) -> u64 {
    t >> 60
}

/// The two ids of a tie word.
#[inline]
pub(crate) fn tie_ids(t: u64) -> (usize, usize) {
    (
        ((t >> 30) & 0x3fff_ffff) as usize,
        (t & 0x3fff_ffff) as usize,
    )
}

/// `(t1, k1) < (t2, k2)` in the total event order.
#[inline]
pub(crate) fn before(t1: f64, k1: u64, t2: f64, k2: u64) -> bool {
    t1 < t2 || (t1 == t2 && k1 < k2)
}

/// Compiled geometry.
#[derive(Debug, Clone)]
pub(crate) enum Geom {
    /// Annulus: centres in rc_in ≤ r ≤ rc_out.
    Annulus {
        /// R_int + ½.
        rc_in: f64,
        /// R_ext − ½.
        rc_out: f64,
        /// R_ext.
        r_ext: f64,
        /// Inner wall.
        inner: WallKind,
        /// Outer wall.
        outer: WallKind,
    },
    /// Periodic box of side L.
    Box {
        /// L.
        side: f64,
    },
}

impl Geom {
    pub(crate) fn of(d: &Domain) -> Self {
        match *d {
            Domain::Annulus {
                r_int,
                omega,
                inner,
                outer,
            } => Geom::Annulus {
                rc_in: r_int + 0.5,
                rc_out: omega * r_int - 0.5,
                r_ext: omega * r_int,
                inner,
                outer,
            },
            Domain::PeriodicBox { side } => Geom::Box { side },
        }
    }
}

/// All dynamical state (struct of arrays).
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub n: usize,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
    /// Own last-update time of each disk.
    pub t: Vec<f64>,
    /// Event counter of each disk (bumped at every velocity change).
    pub count: Vec<u32>,
    /// Time of each disk's last collision (TC model); −∞ if none.
    pub t_last: Vec<f64>,
    pub time: f64,
    pub collisions: u64,
    pub wall_hits: u64,
    pub events: u64,
    pub tc_elastic: u64,
    pub acc: Accumulators,
    pub rng_inner: Option<ChaCha20Rng>,
    pub rng_outer: Option<ChaCha20Rng>,
    pub hash: u64,
    pub geom: Geom,
    /// Disk–disk restitution actually used (μ, or μ − 0.02 under the
    /// `Restitution` test perturbation: read here and only here).
    pub mu_pair: f64,
    pub tc: f64,
    pub virial_grid: Option<RadialGrid>,
    /// Times the grazing guard acted (diagnostic).
    pub graze_fixes: u64,
}

/// Relative normal speed given to a grazing contact whose post-collision
/// normal velocity is below round-off (see `collide_pair`).
pub(crate) const GRAZE_REL: f64 = 1e-12;

/// Smallest inward angle (rad) of a disk leaving the concave outer wall
/// (see `wall_graze_guard`).
pub(crate) const GRAZE_WALL: f64 = 1e-6;

#[inline]
fn mix(h: u64, w: u64) -> u64 {
    // splitmix64 finaliser of (h ^ w)
    let mut z = (h ^ w).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl State {
    /// Fresh state at time 0 from positions and velocities.
    pub(crate) fn new(cfg: &MdConfig, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Self {
        let n = pos.len();
        let geom = Geom::of(&cfg.domain);
        let (rng_inner, rng_outer) = match &geom {
            Geom::Annulus { inner, outer, .. } => (
                matches!(inner, WallKind::Thermal { .. })
                    .then(|| rng::stream(cfg.seed, Purpose::ThermalWall(0))),
                matches!(outer, WallKind::Thermal { .. })
                    .then(|| rng::stream(cfg.seed, Purpose::ThermalWall(1))),
            ),
            Geom::Box { .. } => (None, None),
        };
        let mu_pair = if crate::perturb::active() == crate::perturb::Perturbation::Restitution {
            cfg.mu - 0.02
        } else {
            cfg.mu
        };
        let nb = cfg.virial_grid.as_ref().map_or(0, |g| g.bins);
        Self {
            n,
            x: pos.iter().map(|p| p[0]).collect(),
            y: pos.iter().map(|p| p[1]).collect(),
            vx: vel.iter().map(|v| v[0]).collect(),
            vy: vel.iter().map(|v| v[1]).collect(),
            t: vec![0.0; n],
            count: vec![0; n],
            t_last: vec![f64::NEG_INFINITY; n],
            time: 0.0,
            collisions: 0,
            wall_hits: 0,
            events: 0,
            tc_elastic: 0,
            acc: Accumulators {
                virial_by_bin: vec![0.0; nb],
                ..Default::default()
            },
            rng_inner,
            rng_outer,
            hash: 0x6772_616e_756c_6172,
            geom,
            mu_pair,
            tc: cfg.tc,
            virial_grid: cfg.virial_grid.clone(),
            graze_fixes: 0,
        }
    }

    /// Minimum-image correction of a separation component (box only).
    #[inline(always)]
    fn wrap_d(&self, d: f64) -> f64 {
        match self.geom {
            // stored box coordinates stay within [0, L) up to one cell of
            // lazy drift, so |d| < 3L/2 and one conditional shift suffices
            // (and avoids a libm `round` call per pair)
            Geom::Box { side } => {
                if d > 0.5 * side {
                    d - side
                } else if d < -0.5 * side {
                    d + side
                } else {
                    d
                }
            }
            Geom::Annulus { .. } => d,
        }
    }

    /// Absolute time of the next contact of disks i and j (∞ if none).
    /// Symmetric bitwise in (i, j).
    #[inline(always)]
    pub(crate) fn pair_time(&self, i: usize, j: usize) -> f64 {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        let tr = self.t[a].max(self.t[b]);
        let (da, db) = (tr - self.t[a], tr - self.t[b]);
        let dx = self.wrap_d((self.x[a] + self.vx[a] * da) - (self.x[b] + self.vx[b] * db));
        let dy = self.wrap_d((self.y[a] + self.vy[a] * da) - (self.y[b] + self.vy[b] * db));
        tr + geometry::disk_disk(dx, dy, self.vx[a] - self.vx[b], self.vy[a] - self.vy[b])
    }

    /// Next wall event of disk i: (absolute time, tie word). ∞ in the box.
    #[inline]
    pub(crate) fn wall_event(&self, i: usize) -> (f64, u64) {
        match self.geom {
            Geom::Annulus { rc_in, rc_out, .. } => {
                let (x, y, vx, vy) = (self.x[i], self.y[i], self.vx[i], self.vy[i]);
                let ti = self.t[i] + geometry::circle_from_outside(x, y, vx, vy, rc_in);
                let to = self.t[i] + geometry::circle_from_inside(x, y, vx, vy, rc_out);
                if ti <= to {
                    (ti, tie(KIND_INNER, i, 0))
                } else {
                    (to, tie(KIND_OUTER, i, 0))
                }
            }
            Geom::Box { .. } => (f64::INFINITY, u64::MAX),
        }
    }

    /// Move disk i to time `now`.
    #[inline]
    pub(crate) fn advance(&mut self, i: usize, now: f64) {
        let dt = now - self.t[i];
        self.x[i] += self.vx[i] * dt;
        self.y[i] += self.vy[i] * dt;
        self.t[i] = now;
    }

    #[inline]
    fn record(&mut self, now: f64, tie_word: u64) {
        self.hash = mix(mix(self.hash, now.to_bits()), tie_word);
    }

    /// Execute the collision of disks i and j at `now`.
    pub(crate) fn collide_pair(&mut self, i: usize, j: usize, now: f64) {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        self.advance(a, now);
        self.advance(b, now);
        let dx = self.wrap_d(self.x[a] - self.x[b]);
        let dy = self.wrap_d(self.y[a] - self.y[b]);
        let tc_fires =
            self.tc > 0.0 && (now - self.t_last[a] < self.tc || now - self.t_last[b] < self.tc);
        let mu = if tc_fires { 1.0 } else { self.mu_pair };
        let o = collide::pair(
            [dx, dy],
            [self.vx[a] - self.vx[b], self.vy[a] - self.vy[b]],
            mu,
        );
        if tc_fires && self.mu_pair < 1.0 {
            self.tc_elastic += 1;
        }
        self.vx[a] += o.dv[0];
        self.vy[a] += o.dv[1];
        self.vx[b] -= o.dv[0];
        self.vy[b] -= o.dv[1];
        self.acc.energy_dissipated += o.energy_lost;
        self.acc.virial += o.virial;
        if let Some(g) = &self.virial_grid {
            let cx = self.x[b] + 0.5 * dx;
            let cy = self.y[b] + 0.5 * dy;
            if let Some(k) = g.bin_of((cx * cx + cy * cy).sqrt()) {
                self.acc.virial_by_bin[k] += o.virial;
            }
        }
        // Grazing guard: the predictor must see the pair receding
        // (b' = r·v' > 0), else round-off in a grazing contact (|v_n| below
        // ~1e-15 |v|) could schedule the same contact again at once, for
        // ever. Add the smallest equal-and-opposite normal push that makes
        // b' = GRAZE_REL |v'| |r| (momentum kept; energy change ~1e-24 |v|²).
        let (rvx, rvy) = (self.vx[a] - self.vx[b], self.vy[a] - self.vy[b]);
        let bp = dx * rvx + dy * rvy;
        if bp <= 0.0 {
            let d2 = dx * dx + dy * dy;
            let k = (-bp + GRAZE_REL * (rvx * rvx + rvy * rvy).sqrt() * d2.sqrt()) / d2;
            self.vx[a] += 0.5 * k * dx;
            self.vy[a] += 0.5 * k * dy;
            self.vx[b] -= 0.5 * k * dx;
            self.vy[b] -= 0.5 * k * dy;
            self.graze_fixes += 1;
        }
        self.count[a] = self.count[a].wrapping_add(1);
        self.count[b] = self.count[b].wrapping_add(1);
        self.t_last[a] = now;
        self.t_last[b] = now;
        self.collisions += 1;
        self.record(now, tie(KIND_PAIR, a, b));
    }

    /// Execute the hit of disk i on wall `kind` (inner/outer) at `now`.
    pub(crate) fn collide_wall(&mut self, i: usize, kind: u64, now: f64) {
        self.advance(i, now);
        let Geom::Annulus { inner, outer, .. } = self.geom else {
            return;
        };
        let r = (self.x[i] * self.x[i] + self.y[i] * self.y[i]).sqrt();
        let n = [self.x[i] / r, self.y[i] / r];
        let v = [self.vx[i], self.vy[i]];
        let vn = v[0] * n[0] + v[1] * n[1];
        let (wall, inner_side) = if kind == KIND_INNER {
            (inner, true)
        } else {
            (outer, false)
        };
        let v2 = match wall {
            WallKind::Elastic => collide::reflect(v, n, 1.0).0,
            WallKind::Inelastic { mu_wall } => {
                let (v2, lost) = collide::reflect(v, n, mu_wall);
                self.acc.energy_dissipated += lost;
                v2
            }
            WallKind::Thermal { temperature } => {
                let e_in = if inner_side { n } else { [-n[0], -n[1]] };
                let rng = if inner_side {
                    self.rng_inner.as_mut()
                } else {
                    self.rng_outer.as_mut()
                };
                let rng = rng.expect("thermal wall has its stream");
                let v2 = collide::thermal_emission(e_in, temperature, rng);
                self.acc.energy_injected +=
                    0.5 * (v2[0] * v2[0] + v2[1] * v2[1]) - 0.5 * (v[0] * v[0] + v[1] * v[1]);
                v2
            }
        };
        let v2 = self.wall_graze_guard(i, v2, inner_side);
        let dpn = (v2[0] * n[0] + v2[1] * n[1] - vn).abs();
        if inner_side {
            self.acc.wall_impulse_inner += dpn;
        } else {
            self.acc.wall_impulse_outer += dpn;
        }
        self.vx[i] = v2[0];
        self.vy[i] = v2[1];
        self.count[i] = self.count[i].wrapping_add(1);
        self.t_last[i] = now;
        self.wall_hits += 1;
        self.record(now, tie(kind, i, 0));
    }

    /// Wall counterpart of the pair grazing guard.
    ///
    /// Inner (convex) wall: the predictor must see the disk leaving,
    /// b' = r·v' > 0; a round-off violation gets a normal component
    /// GRAZE_REL |v'| outwards. Outer (concave) wall: a disk leaving at
    /// grazing angle δ = |v'_n|/|v'| slides along the wall with a hit every
    /// 2 R δ / |v'| (the whispering-gallery orbit), which stalls the clock as
    /// δ → 0; this happens when a cold cluster presses a disk against the
    /// outer wall. There the post-collision velocity is rotated (speed kept,
    /// so energy is unchanged) to make the inward angle at least
    /// GRAZE_WALL = 1e-6 rad. Each intervention is counted (`graze_fixes`).
    fn wall_graze_guard(&mut self, i: usize, v2: [f64; 2], inner_side: bool) -> [f64; 2] {
        let (x, y) = (self.x[i], self.y[i]);
        let bp = x * v2[0] + y * v2[1];
        let r2 = x * x + y * y;
        let r = r2.sqrt();
        let speed = (v2[0] * v2[0] + v2[1] * v2[1]).sqrt();
        if inner_side {
            if bp > 0.0 {
                return v2;
            }
            let k = (GRAZE_REL * speed * r - bp) / r2;
            self.graze_fixes += 1;
            return [v2[0] + k * x, v2[1] + k * y];
        }
        if bp <= -GRAZE_WALL * speed * r {
            return v2;
        }
        let n = [x / r, y / r];
        let vn = v2[0] * n[0] + v2[1] * n[1];
        let vt = [v2[0] - vn * n[0], v2[1] - vn * n[1]];
        let vt_len = (vt[0] * vt[0] + vt[1] * vt[1]).sqrt();
        let vn_new = -GRAZE_WALL * speed;
        self.graze_fixes += 1;
        if vt_len == 0.0 {
            return [vn_new * n[0], vn_new * n[1]];
        }
        let scale = (speed * speed - vn_new * vn_new).sqrt() / vt_len;
        [vt[0] * scale + vn_new * n[0], vt[1] * scale + vn_new * n[1]]
    }

    /// Total kinetic energy ½ Σ v².
    pub(crate) fn kinetic_energy(&self) -> f64 {
        0.5 * self
            .vx
            .iter()
            .zip(&self.vy)
            .map(|(a, b)| a * a + b * b)
            .sum::<f64>()
    }

    /// Position of disk i at time τ (box: wrapped into [0, L)).
    #[inline]
    pub(crate) fn position_at(&self, i: usize, tau: f64) -> [f64; 2] {
        let dt = tau - self.t[i];
        let (x, y) = (self.x[i] + self.vx[i] * dt, self.y[i] + self.vy[i] * dt);
        match self.geom {
            Geom::Box { side } => [x.rem_euclid(side) % side, y.rem_euclid(side) % side],
            Geom::Annulus { .. } => [x, y],
        }
    }

    /// Separation of disks i, j at time τ (minimum image in the box).
    #[inline]
    pub(crate) fn distance_at(&self, i: usize, j: usize, tau: f64) -> f64 {
        let (di, dj) = (tau - self.t[i], tau - self.t[j]);
        let dx = self.wrap_d((self.x[i] + self.vx[i] * di) - (self.x[j] + self.vx[j] * dj));
        let dy = self.wrap_d((self.y[i] + self.vy[i] * di) - (self.y[j] + self.vy[j] * dj));
        (dx * dx + dy * dy).sqrt()
    }
}
