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
pub(crate) use crate::md::disk::Disk;
use crate::md::fmath;
use crate::md::sample::Accumulators;
use crate::md::{geometry, kernel};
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

/// The other id of a pair tie word `t` that holds `id` (either of its two).
#[inline]
pub(crate) fn tie_partner(t: u64, id: usize) -> usize {
    let (a, b) = tie_ids(t);
    a ^ b ^ id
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

/// All dynamical state.
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub n: usize,
    /// Per-disk dynamical record, one cache line each, in storage order.
    pub d: Vec<Disk>,
    /// Storage slot of each external id: `d[inv[e]].id == e`.
    pub inv: Vec<u32>,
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
        let geom = Geom::of(cfg.domain());
        let (rng_inner, rng_outer) = match &geom {
            Geom::Annulus { inner, outer, .. } => (
                matches!(inner, WallKind::Thermal { .. })
                    .then(|| rng::stream(cfg.seed(), Purpose::ThermalWall(0))),
                matches!(outer, WallKind::Thermal { .. })
                    .then(|| rng::stream(cfg.seed(), Purpose::ThermalWall(1))),
            ),
            Geom::Box { .. } => (None, None),
        };
        let mu_pair = cfg.mu_pair();
        let nb = cfg.virial_grid().as_ref().map_or(0, |g| g.bins);
        Self {
            n,
            inv: (0..n as u32).collect(),
            d: pos
                .iter()
                .zip(vel)
                .enumerate()
                .map(|(e, (p, v))| Disk {
                    x: p[0],
                    y: p[1],
                    vx: v[0],
                    vy: v[1],
                    t: 0.0,
                    t_last: f64::NEG_INFINITY,
                    count: 0,
                    id: e as u32,
                    cx: 0,
                    cy: 0,
                })
                .collect(),
            time: 0.0,
            collisions: 0,
            wall_hits: 0,
            events: 0,
            tc_elastic: 0,
            acc: Accumulators {
                virial_by_bin: vec![0.0; nb],
                loss_by_bin: vec![0.0; if cfg.transport() { nb } else { 0 }],
                transfer_by_edge: vec![0.0; if cfg.transport() { nb + 1 } else { 0 }],
                ..Default::default()
            },
            rng_inner,
            rng_outer,
            hash: 0x6772_616e_756c_6172,
            geom,
            mu_pair,
            tc: cfg.tc(),
            virial_grid: cfg.virial_grid().cloned(),
            graze_fixes: 0,
        }
    }

    /// Box side for the minimum image of [`crate::md::kernel`] (+∞ in
    /// the annulus: no wrap).
    #[inline(always)]
    pub(crate) fn wrap_side(&self) -> f64 {
        match self.geom {
            Geom::Box { side } => side,
            Geom::Annulus { .. } => f64::INFINITY,
        }
    }

    /// Minimum-image correction of a separation component (box only):
    /// [`kernel::min_image`] with this geometry's side.
    #[inline(always)]
    fn wrap_d(&self, d: f64) -> f64 {
        kernel::min_image(d, self.wrap_side())
    }

    /// Absolute time of the next contact of disks i and j (∞ if none):
    /// [`kernel::pair_time`], the formula the engine's two-lane scan
    /// evaluates. Symmetric bitwise in (i, j).
    #[inline(always)]
    pub(crate) fn pair_time(&self, i: usize, j: usize) -> f64 {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        kernel::pair_time(&self.d[a], &self.d[b], self.wrap_side())
    }

    /// Next wall event of disk i: (absolute time, tie word). ∞ in the box.
    #[inline]
    pub(crate) fn wall_event(&self, i: usize) -> (f64, u64) {
        match self.geom {
            Geom::Annulus { rc_in, rc_out, .. } => {
                let (x, y, vx, vy) = (self.d[i].x, self.d[i].y, self.d[i].vx, self.d[i].vy);
                let ti = self.d[i].t + geometry::circle_from_outside(x, y, vx, vy, rc_in);
                let to = self.d[i].t + geometry::circle_from_inside(x, y, vx, vy, rc_out);
                if ti <= to {
                    (ti, tie(KIND_INNER, self.d[i].id as usize, 0))
                } else {
                    (to, tie(KIND_OUTER, self.d[i].id as usize, 0))
                }
            }
            Geom::Box { .. } => (f64::INFINITY, u64::MAX),
        }
    }

    /// Move disk i to time `now`.
    #[inline]
    pub(crate) fn advance(&mut self, i: usize, now: f64) {
        let dt = now - self.d[i].t;
        self.d[i].x += self.d[i].vx * dt;
        self.d[i].y += self.d[i].vy * dt;
        self.d[i].t = now;
    }

    #[inline]
    fn record(&mut self, now: f64, tie_word: u64) {
        self.hash = mix(mix(self.hash, now.to_bits()), tie_word);
    }

    /// Execute the collision of disks i and j at `now`.
    pub(crate) fn collide_pair(&mut self, i: usize, j: usize, now: f64) {
        // a = the lower external id (sign convention of r_ab and the hash)
        let (a, b) = if self.d[i].id < self.d[j].id {
            (i, j)
        } else {
            (j, i)
        };
        self.advance(a, now);
        self.advance(b, now);
        let dx = self.wrap_d(self.d[a].x - self.d[b].x);
        let dy = self.wrap_d(self.d[a].y - self.d[b].y);
        let tc_fires =
            self.tc > 0.0 && (now - self.d[a].t_last < self.tc || now - self.d[b].t_last < self.tc);
        let mu = if tc_fires { 1.0 } else { self.mu_pair };
        let o = collide::pair(
            [dx, dy],
            [self.d[a].vx - self.d[b].vx, self.d[a].vy - self.d[b].vy],
            mu,
        );
        if tc_fires && self.mu_pair < 1.0 {
            self.tc_elastic += 1;
        }
        self.d[a].vx += o.dv[0];
        self.d[a].vy += o.dv[1];
        self.d[b].vx -= o.dv[0];
        self.d[b].vy -= o.dv[1];
        self.acc.energy_dissipated += o.energy_lost;
        self.acc.virial += o.virial;
        if let Some(g) = &self.virial_grid {
            let cx = self.d[b].x + 0.5 * dx;
            let cy = self.d[b].y + 0.5 * dy;
            let rc = (cx * cx + cy * cy).sqrt();
            if let Some(k) = g.bin_of(rc) {
                self.acc.virial_by_bin[k] += o.virial;
                if !self.acc.loss_by_bin.is_empty() {
                    self.acc.loss_by_bin[k] += o.energy_lost;
                }
            }
            if !self.acc.transfer_by_edge.is_empty() {
                let ke = |d: &Disk| 0.5 * (d.vx * d.vx + d.vy * d.vy);
                let (da, db) = (&self.d[a], &self.d[b]);
                // Energy change of each disk: ½|v + Δv|² − ½|v|².
                let de_a = ke(da) - 0.5 * ((da.vx - o.dv[0]).powi(2) + (da.vy - o.dv[1]).powi(2));
                let de_b = ke(db) - 0.5 * ((db.vx + o.dv[0]).powi(2) + (db.vy + o.dv[1]).powi(2));
                let (ra, rb) = (fmath::hypot(da.x, da.y), fmath::hypot(db.x, db.y));
                let ((r_in, de_in), (r_out, de_out)) = if ra < rb {
                    ((ra, de_a), (rb, de_b))
                } else {
                    ((rb, de_b), (ra, de_a))
                };
                let w = (g.r_hi - g.r_lo) / g.bins as f64;
                let first = ((r_in - g.r_lo) / w).floor() as i64 + 1;
                let last = ((r_out - g.r_lo) / w).ceil() as i64 - 1;
                for j in first.max(1)..=last.min(g.bins as i64 - 1) {
                    let edge = g.r_lo + j as f64 * w;
                    if edge > r_in && edge < r_out {
                        self.acc.transfer_by_edge[j as usize] +=
                            if rc < edge { -de_in } else { de_out };
                    }
                }
            }
        }
        // Grazing guard: the predictor must see the pair receding
        // (b' = r·v' > 0), else round-off in a grazing contact (|v_n| below
        // ~1e-15 |v|) could schedule the same contact again at once, for
        // ever. Add the smallest equal-and-opposite normal push that makes
        // b' = GRAZE_REL |v'| |r| (momentum kept; energy change ~1e-24 |v|²).
        let (rvx, rvy) = (self.d[a].vx - self.d[b].vx, self.d[a].vy - self.d[b].vy);
        let bp = dx * rvx + dy * rvy;
        if bp <= 0.0 {
            let d2 = dx * dx + dy * dy;
            let k = (-bp + GRAZE_REL * (rvx * rvx + rvy * rvy).sqrt() * d2.sqrt()) / d2;
            self.d[a].vx += 0.5 * k * dx;
            self.d[a].vy += 0.5 * k * dy;
            self.d[b].vx -= 0.5 * k * dx;
            self.d[b].vy -= 0.5 * k * dy;
            self.graze_fixes += 1;
        }
        self.d[a].count = self.d[a].count.wrapping_add(1);
        self.d[b].count = self.d[b].count.wrapping_add(1);
        self.d[a].t_last = now;
        self.d[b].t_last = now;
        self.collisions += 1;
        self.record(
            now,
            tie(KIND_PAIR, self.d[a].id as usize, self.d[b].id as usize),
        );
    }

    /// Execute the hit of disk i on wall `kind` (inner/outer) at `now`.
    pub(crate) fn collide_wall(&mut self, i: usize, kind: u64, now: f64) {
        self.advance(i, now);
        let Geom::Annulus { inner, outer, .. } = self.geom else {
            return;
        };
        let r = (self.d[i].x * self.d[i].x + self.d[i].y * self.d[i].y).sqrt();
        let n = [self.d[i].x / r, self.d[i].y / r];
        let v = [self.d[i].vx, self.d[i].vy];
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
        self.d[i].vx = v2[0];
        self.d[i].vy = v2[1];
        self.d[i].count = self.d[i].count.wrapping_add(1);
        self.d[i].t_last = now;
        self.wall_hits += 1;
        self.record(now, tie(kind, self.d[i].id as usize, 0));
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
        let (x, y) = (self.d[i].x, self.d[i].y);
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
        // summed in external-id order: independent of the storage order
        0.5 * self
            .inv
            .iter()
            .map(|&k| {
                let d = &self.d[k as usize];
                d.vx * d.vx + d.vy * d.vy
            })
            .sum::<f64>()
    }

    /// Position of disk i at time τ (box: wrapped into [0, L)).
    #[inline]
    pub(crate) fn position_at(&self, i: usize, tau: f64) -> [f64; 2] {
        let dt = tau - self.d[i].t;
        let (x, y) = (
            self.d[i].x + self.d[i].vx * dt,
            self.d[i].y + self.d[i].vy * dt,
        );
        match self.geom {
            Geom::Box { side } => [x.rem_euclid(side) % side, y.rem_euclid(side) % side],
            Geom::Annulus { .. } => [x, y],
        }
    }

    /// Separation of disks i, j at time τ (minimum image in the box).
    #[inline]
    pub(crate) fn distance_at(&self, i: usize, j: usize, tau: f64) -> f64 {
        let (di, dj) = (tau - self.d[i].t, tau - self.d[j].t);
        let dx = self.wrap_d((self.d[i].x + self.d[i].vx * di) - (self.d[j].x + self.d[j].vx * dj));
        let dy = self.wrap_d((self.d[i].y + self.d[i].vy * di) - (self.d[j].y + self.d[j].vy * dj));
        (dx * dx + dy * dy).sqrt()
    }
}
