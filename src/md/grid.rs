//! Choice of the cell grid: the cell side that minimises the expected cost
//! per unit time of the engine for the current state.
//!
//! A cell of side s ≥ 1 holds the disks whose centres lie in it; a disk's
//! partners are searched in the 3 × 3 cells around it. With cells one
//! diameter wide a dilute gas (mean free path ℓ ≫ 1) crosses ≈ 2.5 ℓ/s
//! cells between two collisions, and each crossing is a calendar event; with
//! wide cells a dense region scans many disks per prediction. The cost
//! model weighs both for every disk i of the current state:
//!
//! ```text
//! C(s) = Σ_i  ω_i (c_ev + c_pair · 9 s² n_i)  +  (|v_x,i| + |v_y,i|)/s · (c_ev + c_pair · 3 s² n_i)
//! ```
//!
//! with n_i the local number density around disk i (disks in the 3 × 3
//! blocks of side [`DENSITY_BLOCK`] around it, itself excluded) and ω_i its
//! Enskog collision frequency ω = 2√2 n χ(ν) |v| (hard disks, d = 1;
//! χ the Henderson contact value, ν = π n/4), so ℓ = |v|/ω. Only the ratio
//! c_ev/c_pair of the cost of a calendar event (tree update, crossing
//! prediction, gather) to that of one scanned candidate enters; 8 was
//! chosen by `validate bench md` over 5, 8, 10, 20 and 40 on the paper's
//! annulus cases (thread CPU time; 5–10 within the noise, 20 and 40 up to
//! 1.6× slower on the mixed dense/dilute states); in an annulus of more
//! than 8 192 disks it grows with N (`event_over_pair`: there an event's
//! scattered reads miss the caches). Candidates are
//! the integer grids m = ⌊W/s⌋ for s from the smallest admissible side up
//! to [`MAX_CELL_SIDE`]; in the periodic box at least 5 cells a side (the
//! minimum image of a neighbour is then unambiguous).
//!
//! The choice only changes the cost, never the physical event sequence in
//! the annulus (stored disk states change only at physical events, so every
//! predicted time is the same function of the same data; the all-pairs
//! oracle checks it). In the periodic box disks are advanced and wrapped at
//! crossings, so there the grid is fixed when the engine is built.
//!
//! # References
//! D. Henderson, Mol. Phys. 30, 971 (1975) (contact value); the cost
//! balance of cell size against crossings: M. P. Allen & D. J. Tildesley,
//! *Computer Simulation of Liquids*, 2nd ed. (OUP 2017), Sec. 3.7.
use crate::md::state::Geom;

/// Relative margin of the cell side over one diameter (round-off in the
/// integer-tracked membership: a centre may sit 1e-9 outside its cell).
pub(crate) const CELL_MARGIN: f64 = 1e-6;

/// Largest cell side considered, in diameters (keeps a cell's Oler bound
/// on its members within the u8 slot index: 191 at s = 12).
pub(crate) const MAX_CELL_SIDE: f64 = 12.0;

/// Side of the blocks on which the local density is estimated, diameters.
const DENSITY_BLOCK: f64 = 4.0;

/// Cost of one calendar event relative to one candidate of a scan, up to
/// [`LARGE_ANNULUS_DISKS`] disks.
const EVENT_OVER_PAIR: f64 = 8.0;

/// Annulus size from which an event costs more relative to a candidate:
/// the engine's arrays (≈ 200 B per disk with the grid) outgrow the L2
/// cache, and an event's scattered reads (calendar path, schedule and
/// disk records, cell records) miss while the candidates of a scan sit
/// in consecutive disk records. The ratio grows as N / this size, up to
/// [`EVENT_OVER_PAIR_MAX`]. Measured on the large dilute quench
/// (Ω = 1.25, R_int = 1040, f = 0.0391, N = 86 295; VALIDATION.md):
/// the best ratio is 16 at N = 5 393, 32 at N = 21 574 and 64–128 at
/// N = 86 295 (R_int = 260, 520, 1040). Below this size nothing changes,
/// so the paper's annulus cases (N ≤ 5 267) keep their grids.
const LARGE_ANNULUS_DISKS: f64 = 8192.0;

/// Largest event/candidate cost ratio of the model (cells wider than
/// ≈ 7 diameters were slower on the quench).
const EVENT_OVER_PAIR_MAX: f64 = 64.0;

/// The event/candidate cost ratio of the model for `n` disks in `geom`:
/// [`EVENT_OVER_PAIR`], scaled up in large annuli (the periodic box keeps
/// the grid it is built with, and its disks are advanced at crossings, so
/// there the ratio stays fixed).
fn event_over_pair(geom: &Geom, n: usize) -> f64 {
    match geom {
        Geom::Annulus { .. } => (EVENT_OVER_PAIR * n as f64 / LARGE_ANNULUS_DISKS)
            .clamp(EVENT_OVER_PAIR, EVENT_OVER_PAIR_MAX),
        Geom::Box { .. } => EVENT_OVER_PAIR,
    }
}

/// A regrid of the annulus is taken only if it lowers the modelled cost by
/// this factor (hysteresis against flipping between two near-equal grids).
/// 0.95 since session 22 (0.85 before): a forming cluster lowers the
/// modelled cost of finer grids gradually, and at 0.85 the Ω = 4,
/// N = 5267 paper state stayed on cells 1.31 wide for its whole 600 cpp
/// while the model put the finest grid 11–14 % cheaper; at 0.95 it moves
/// (8 % fewer instructions; Ω = 5, N = 3000 4 %; the dilute annuli
/// unchanged; VALIDATION.md). A regrid costs about one full prediction
/// per disk against the 32 N events between evaluations, so even a grid
/// taken and left at every evaluation would cost a few per cent.
pub(crate) const REGRID_GAIN: f64 = 0.95;

/// Width of the gridded square: 2 R_ext (annulus) or L (box).
pub(crate) fn grid_width(geom: &Geom) -> f64 {
    match *geom {
        Geom::Annulus { r_ext, .. } => 2.0 * r_ext,
        Geom::Box { side } => side,
    }
}

/// Finest grid: cells per side with side ≥ 1 + [`CELL_MARGIN`].
pub(crate) fn finest_cells(geom: &Geom) -> i32 {
    (grid_width(geom) / (1.0 + CELL_MARGIN)).floor().max(1.0) as i32
}

/// Whether `m` cells a side is an admissible grid for `geom`.
pub(crate) fn admissible(geom: &Geom, m: i32) -> bool {
    let fine = finest_cells(geom);
    let min = if matches!(geom, Geom::Box { .. }) {
        5.min(fine)
    } else {
        1
    };
    m >= min && m <= fine
}

/// The candidate grids (cells per side), finest first.
fn candidates(geom: &Geom) -> Vec<i32> {
    let w = grid_width(geom);
    let fine = finest_cells(geom);
    let mut out = vec![fine];
    let mut s = 1.0f64;
    while s < MAX_CELL_SIDE {
        s *= 1.15;
        let m = (w / s.min(MAX_CELL_SIDE)).ceil() as i32;
        if admissible(geom, m) && m < *out.last().expect("non-empty") {
            out.push(m);
        }
    }
    out
}

/// Henderson's contact value χ(ν) = (1 − 7ν/16)/(1 − ν)², ν capped at 0.85.
fn chi(nu: f64) -> f64 {
    let nu = nu.min(0.85);
    (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu))
}

/// Per-disk inputs of the cost model: local density n_i, Enskog collision
/// frequency ω_i and crossing speed |v_x| + |v_y|.
fn disk_rates(geom: &Geom, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Vec<(f64, f64, f64)> {
    let w = grid_width(geom);
    let (origin, periodic) = match *geom {
        Geom::Annulus { r_ext, .. } => (-r_ext, false),
        Geom::Box { .. } => (0.0, true),
    };
    let mb = ((w / DENSITY_BLOCK).floor() as i64).max(1);
    let b = w / mb as f64;
    let cell = |c: f64| (((c - origin) / b).floor() as i64).clamp(0, mb - 1);
    let mut count = vec![0u32; (mb * mb) as usize];
    for p in pos {
        count[(cell(p[1]) * mb + cell(p[0])) as usize] += 1;
    }
    pos.iter()
        .zip(vel)
        .map(|(p, v)| {
            let (cx, cy) = (cell(p[0]), cell(p[1]));
            let mut k = 0u32;
            let mut blocks = 0u32;
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (mut x, mut y) = (cx + dx, cy + dy);
                    if periodic {
                        x = x.rem_euclid(mb);
                        y = y.rem_euclid(mb);
                    } else if x < 0 || y < 0 || x >= mb || y >= mb {
                        continue;
                    }
                    k += count[(y * mb + x) as usize];
                    blocks += 1;
                }
            }
            let n = f64::from(k.saturating_sub(1)) / (f64::from(blocks) * b * b);
            let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
            let omega =
                2.0 * std::f64::consts::SQRT_2 * n * chi(std::f64::consts::FRAC_PI_4 * n) * speed;
            (n, omega, v[0].abs() + v[1].abs())
        })
        .collect()
}

/// Modelled cost per unit time of the grid with `m` cells a side, in units
/// of one scanned candidate.
fn cost(geom: &Geom, m: i32, rates: &[(f64, f64, f64)]) -> f64 {
    let s = grid_width(geom) / f64::from(m);
    let eop = event_over_pair(geom, rates.len());
    rates
        .iter()
        .map(|&(n, omega, cross)| {
            omega * (eop + 9.0 * s * s * n) + cross / s * (eop + 3.0 * s * s * n)
        })
        .sum()
}

/// The cost model evaluated on one state: the per-disk rates are computed
/// once, then any grid can be costed.
pub(crate) struct CostModel<'g> {
    geom: &'g Geom,
    rates: Vec<(f64, f64, f64)>,
}

impl<'g> CostModel<'g> {
    /// The model for the state (positions and velocities at one time).
    pub(crate) fn new(geom: &'g Geom, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Self {
        Self {
            geom,
            rates: disk_rates(geom, pos, vel),
        }
    }

    /// Modelled cost of the grid with `m` cells a side.
    pub(crate) fn cost(&self, m: i32) -> f64 {
        cost(self.geom, m, &self.rates)
    }

    /// The grid of least modelled cost, and its cost; ties go to the finer
    /// grid.
    pub(crate) fn best(&self) -> (i32, f64) {
        let mut best = (finest_cells(self.geom), f64::INFINITY);
        for m in candidates(self.geom) {
            let c = self.cost(m);
            if c < best.1 {
                best = (m, c);
            }
        }
        best
    }
}

/// Upper bound on the number of disk centres in one cell of side `s`,
/// applied to the cell widened by a round-off margin (centres may sit
/// 1e-9 outside their tracked cell and touching disks 1e-9 closer than 1)
/// to side w: the lesser of
/// * Oler's inequality for points at mutual distance ≥ 1 in a convex
///   region K, n ≤ (2/√3) A(K) + P(K)/2 + 1;
/// * k², k = ⌊w√2⌋ + 1 (pigeonhole: the k × k sub-squares of side w/k
///   have diagonals w√2/k < 1, so each holds at most one centre). It is
///   the tighter one for 1.17 ≲ w < √2, where it gives 4 and Oler 5 or 6
///   (a record of 4 member slots instead of 8: e.g. the Ω = 4, N = 5267
///   annulus on cells 1.31 wide, 3.4 cells per disk, 68 instead of 123
///   grid bytes per disk).
///
/// # References
/// N. Oler, "An inequality in the geometry of numbers", Acta Math. 105,
/// 19 (1961).
pub(crate) fn cell_capacity(s: f64) -> usize {
    let w = (s + CELL_MARGIN) / (1.0 - CELL_MARGIN);
    let oler = ((2.0 / 3f64.sqrt()) * w * w + 2.0 * w + 1.0).floor() as usize;
    let k = (w * std::f64::consts::SQRT_2).floor() as usize + 1;
    oler.min(k * k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(side: f64, n: usize) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        // a deterministic quasi-uniform set (golden-ratio lattice) with unit
        // speeds in rotating directions
        let g = 0.618_033_988_749_894_9;
        let pos = (0..n)
            .map(|k| {
                [
                    side * ((k as f64 + 0.5) / n as f64),
                    side * ((k as f64 * g) % 1.0),
                ]
            })
            .collect();
        let vel = (0..n)
            .map(|k| {
                let a = k as f64 * 2.4;
                crate::md::fmath::polar(1.0, a)
            })
            .collect();
        (pos, vel)
    }

    #[test]
    fn dense_gas_keeps_the_finest_grid_and_dilute_gas_widens_it() {
        // ν = 0.45: the finest grid; ν ≈ 0.01: cells several diameters wide
        let dense = Geom::Box { side: 84.0 };
        let (p, v) = uniform(84.0, 4000);
        assert_eq!(
            CostModel::new(&dense, &p, &v).best().0,
            finest_cells(&dense)
        );
        let dilute = Geom::Box { side: 200.0 };
        let (p, v) = uniform(200.0, 500);
        let (m, _) = CostModel::new(&dilute, &p, &v).best();
        let s = 200.0 / f64::from(m);
        assert!((4.0..=MAX_CELL_SIDE).contains(&s), "s = {s}");
    }

    #[test]
    fn candidates_are_admissible_and_coarsen_monotonically() {
        for geom in [Geom::Box { side: 7.0 }, Geom::Box { side: 300.0 }] {
            let c = candidates(&geom);
            assert!(c.windows(2).all(|w| w[1] < w[0]));
            assert!(c.iter().all(|&m| admissible(&geom, m)));
            let w = grid_width(&geom);
            assert!(c.iter().all(|&m| w / f64::from(m) <= MAX_CELL_SIDE + 1e-12 || m == finest_cells(&geom)));
        }
        assert!(cell_capacity(MAX_CELL_SIDE * (1.0 + 1e-3)) < 252);
    }

    #[test]
    fn cell_capacity_holds_the_densest_arrangements() {
        // a square cell of side s ∈ [1, 2) holds the 4 corners (s ≥ 1) and
        // never 10 (the records stay within one cache line)
        for s in [1.0, 1.000_001, 1.2, 1.5, 1.999] {
            let c = cell_capacity(s);
            assert!((4..=9).contains(&c), "s = {s}: capacity {c}");
        }
        // hexagonal rows at s = 1.999: 2 + 2 (offset row at height √3/2)
        // + 2 (third row at √3 ≈ 1.732) = 6 points ≤ capacity
        assert!(cell_capacity(1.999) >= 6);
        // below √2 at most the 4 corners (pigeonhole over the quarters,
        // where Oler allows 5); from √2 on the 5th point at the centre
        for s in [1.2, 1.313, 1.414] {
            assert_eq!(cell_capacity(s), 4, "s = {s}");
        }
        assert!(cell_capacity(std::f64::consts::SQRT_2 + 1e-6) >= 5);
    }
}
