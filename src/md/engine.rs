//! The event-driven engine: cell list, per-disk next event, event calendar.
//!
//! * **Cells.** A square grid of side s ≥ 1 (+10⁻⁶ margin for round-off in
//!   the integer-tracked cell membership), so two disks that can touch are
//!   always in the same or adjacent cells. The side comes from the cost
//!   model of [`grid`]: one diameter in a dense gas, several where the
//!   mean free path is long (a dilute gas otherwise spends its events on
//!   cell crossings). The annulus uses the bounding square [−R_ext, R_ext]²
//!   (cells outside the annulus stay empty) and is re-evaluated every
//!   32 N events (a grid never changes the annulus' physical event
//!   sequence); the periodic box keeps the grid it is built with, at least
//!   5 cells a side (the minimum image of neighbours is then unambiguous).
//!   Each cell is one fixed record `[count, members…]` of u32: for s < 2
//!   its capacity is Oler's bound on points at mutual distance ≥ 1 (it
//!   cannot overflow for disks that do not overlap; one cache line), for
//!   wider cells the largest occupancy plus headroom, grown on demand. A
//!   scan reads contiguous ids, and a crossing moves a disk with two O(1)
//!   slot writes instead of linked-list pointer chasing.
//! * **Per-disk next event.** Each disk keeps its earliest predicted
//!   collision-like event (partner disk or wall), the partner's event
//!   counter at prediction time (a stale event — the partner changed
//!   velocity since — is discarded in O(1) when it reaches the top and the
//!   disk re-predicts), and separately its next cell crossing. A crossing
//!   scans only the three newly adjacent cells and keeps the previous best.
//! * **Neighbour scan.** The member slots of the 9 (or, after a crossing,
//!   3) cell records are copied into one candidate list with no branch on
//!   the occupancy (fixed-width copy per record, write position advanced by
//!   the count), then the candidates go two at a time through the SSE2
//!   kernel `kernel::pair_times_x2` (compare masks instead of branches,
//!   bitwise equal to the scalar `State::pair_time`). The minimum image
//!   is skipped where it is a no-op (annulus, and box blocks away from the
//!   periodic edge). The running best is one u128 key (time bits, tie
//!   word). Crossing prediction and calendar keys use conditional moves:
//!   a disk's direction and whether a neighbour approaches are coin flips
//!   that a branch predictor cannot learn.
//! * **Calendar.** A tournament tree of 2N nodes over the disks (leaf = the
//!   disk's earliest event; node p = min of 2p and 2p + 1; O(log N) per
//!   update with early exit, no allocation after construction). Each node
//!   is one u128 key (16 bytes; time bits, kind, ids, owner bit) whose
//!   integer order is the total event order: time, then kind (pair < inner
//!   wall < outer wall < crossing; samples are handled outside), then ids.
//! * **Data layout.** One 64-byte record per disk with what the pair
//!   kernel and the collision rule read (x, y, vx, vy, t, t_last, counter,
//!   external id) and one 48-byte schedule record (cell, events, slot).
//!   Disks are stored in cell order (rebuilt at the start, on restart and
//!   every 32 N events); every tie word, the hash, the sample view, the
//!   checkpoint and every sum use the external id (the index in the
//!   initial state), so no result depends on the storage order.
//! * **Lazy updates.** Disks are moved only when their velocity changes
//!   (and, in the periodic box, when they cross a cell edge, where they are
//!   also wrapped into [0, L)).
//! * **Samples** are scheduled events (by time or by collisions per
//!   particle) that read a synchronised copy of the state and change nothing.
//!
//! Collisions per particle (cpp) are C/N with C the number of disk–disk
//! collisions, each counted once.
//!
//! # Measured
//! `validate bench md` (thread CPU time, best of two repetitions); the
//! dated numbers of each change, and what was tried without effect, are in
//! VALIDATION.md ("Event-driven MD"). Dense box ν = 0.45, N = 4096:
//! 2.5–3.2 M collisions/s, 1.75 calendar events per collision; the paper's
//! dilute annulus Ω = 5, N = 527: 0.75–0.85 M collisions/s, 9–11 events per
//! collision (0.14 M/s and 61.5 with cells one diameter wide).
use crate::md::checkpoint::{Checkpoint, SampleState};
use crate::md::config::MdConfig;
use crate::md::init;
use crate::md::sample::{Observer, SampleView};
use crate::md::state::{
    self, Disk, Geom, KIND_CROSS, KIND_INNER, KIND_OUTER, KIND_PAIR, State, tie,
};
use crate::md::{MdError, geometry, grid, kernel};
use serde::{Deserialize, Serialize};

/// Per-disk scheduling state in one 48-byte record (one or two cache
/// lines instead of eight scattered arrays): the cell, the earliest
/// disk/wall event with the partner's counter, the next crossing, and the
/// disk's slot in its cell record.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct Sched {
    /// Time of the earliest disk/wall event.
    pub ev_t: f64,
    /// Its tie word (u64::MAX: none).
    pub ev_tie: u64,
    /// Time of the next cell crossing.
    pub cr_t: f64,
    /// Its tie word (u64::MAX: none).
    pub cr_tie: u64,
    /// Partner's event counter when the pair event was predicted.
    pub ev_pc: u32,
    /// Cell column.
    pub cx: i32,
    /// Cell row.
    pub cy: i32,
    /// Position in the cell record.
    pub slot: u8,
}

impl Sched {
    const EMPTY: Sched = Sched {
        ev_t: f64::INFINITY,
        ev_tie: u64::MAX,
        cr_t: f64::INFINITY,
        cr_tie: u64::MAX,
        ev_pc: 0,
        cx: 0,
        cy: 0,
        slot: 0,
    };
}

/// Events per disk between two refreshes of the storage order (a disk
/// moves about a diameter in that time at ν ≈ 0.45).
const REORDER_EVENTS_PER_DISK: u64 = 32;

/// Events per disk between two evaluations of the annulus grid's cost
/// model ([`grid::CostModel`]); at absolute event counts, checkpointed, so
/// a resumed run regrids at the same events as the uninterrupted one.
const REGRID_EVENTS_PER_DISK: u64 = 32;

/// Calendar key of a disk's earliest event: one `u128` whose integer order
/// is the total event order (time, kind, lower id, higher id, owner).
///
/// ```text
/// bits 127..64  t.to_bits()     (t ≥ 0 or +∞: IEEE order = integer order)
/// bits 63..62   kind            (pair < inner < outer < crossing)
/// bits 61..32   lower id a      (or the disk of a wall hit / crossing)
/// bits 31..2    higher id b     (or the crossing direction, 0 for walls)
/// bit  0        owner           (1: the leaf is disk b of pair (a, b))
/// ```
/// The owner bit replaces the leaf index of the old 24-byte node: two
/// leaves can only hold equal (t, kind, a, b) for the two disks of one pair,
/// and the lower id a wins in both encodings. "No event" is
/// (+∞, u64::MAX); empty padding leaves are `u128::MAX`.
#[inline(always)]
fn calendar_key(t: f64, tie_word: u64, owner: usize) -> u128 {
    let kind = state::tie_kind(tie_word);
    let (a, b) = state::tie_ids(tie_word);
    let low = (kind << 62)
        | ((a as u64) << 32)
        | ((b as u64) << 2)
        | u64::from(kind == KIND_PAIR && owner == b);
    let low = std::hint::select_unpredictable(tie_word == u64::MAX, u64::MAX, low);
    ((t.to_bits() as u128) << 64) | low as u128
}

/// Inverse of [`calendar_key`]: (time, kind, a, b, owning disk).
#[inline(always)]
fn decode_key(key: u128) -> (f64, u64, usize, usize, usize) {
    let t = f64::from_bits((key >> 64) as u64);
    let low = key as u64;
    let kind = low >> 62;
    let a = ((low >> 32) & 0x3fff_ffff) as usize;
    let b = ((low >> 2) & 0x3fff_ffff) as usize;
    let owner = if low & 1 == 1 { b } else { a };
    (t, kind, a, b, owner)
}

/// When a run stops. Counts are cumulative over the engine's life (a
/// resumed run continues to the same absolute target).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Stop {
    /// Stop once C/N reaches this value (C disk–disk collisions).
    CollisionsPerParticle(f64),
    /// Stop once this many events have been processed.
    Events(u64),
    /// Stop at this simulation time (the state is then at exactly this time).
    Time(f64),
}

/// When to sample. After the warm-up of `warmup_cpp` collisions per
/// particle a first sample is taken, then one every `every_cpp` collisions
/// per particle and/or every `every_time` time units after the warm-up end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleSchedule {
    /// Collisions per particle before the first sample.
    pub warmup_cpp: f64,
    /// Sample spacing in collisions per particle.
    pub every_cpp: Option<f64>,
    /// Sample spacing in time.
    pub every_time: Option<f64>,
}

impl SampleSchedule {
    /// No samples at all.
    pub fn none() -> Self {
        Self {
            warmup_cpp: f64::INFINITY,
            every_cpp: None,
            every_time: None,
        }
    }

    fn validate(&self) -> Result<(), MdError> {
        if !(self.warmup_cpp >= 0.0) {
            return Err(
                crate::InvalidParameter::new("--warmup-cpp", self.warmup_cpp, "≥ 0").into(),
            );
        }
        if let Some(e) = self.every_cpp {
            crate::InvalidParameter::check_gt("--sample-every-cpp", e, 0.0, "> 0 (finite)")?;
        }
        if let Some(e) = self.every_time {
            crate::InvalidParameter::check_gt("--sample-every-time", e, 0.0, "> 0 (finite)")?;
        }
        Ok(())
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Disk–disk collisions since the engine started.
    pub collisions: u64,
    /// Events (collisions, wall hits, cell crossings, samples) since start.
    pub events: u64,
    /// Wall hits since start.
    pub wall_collisions: u64,
    /// Disk–disk collisions made elastic by the TC model since start.
    pub tc_elastic_collisions: u64,
    /// Samples taken since start.
    pub samples: u64,
    /// Simulation time at the end.
    pub time: f64,
    /// Disk–disk collisions in this call.
    pub collisions_this_run: u64,
    /// Wall-clock seconds of this call (reporting only; never affects results).
    pub seconds: f64,
    /// `collisions_this_run / seconds`.
    pub collisions_per_second: f64,
    /// True if the run ended because no event was left (e.g. all disks at rest).
    pub exhausted: bool,
    /// Times the grazing guard acted since start (a contact whose
    /// post-collision normal velocity was below round-off, or a disk leaving
    /// the outer wall at an angle below 1e-6 rad; see `state.rs`).
    pub graze_guard_fixes: u64,
}

/// The event-driven MD engine.
#[derive(Debug, Clone)]
pub struct Engine {
    pub(crate) cfg: MdConfig,
    pub(crate) st: State,
    // cells
    m: i32,
    s: f64,
    origin: f64,
    periodic: bool,
    /// Slots per cell record: `[count, member₀, …, member_{cap−1}]`.
    stride: usize,
    /// Cell records, `stride` u32 each (one cache line for s < 2).
    cells: Vec<u32>,
    /// Event count at which the annulus grid's cost model is next
    /// evaluated ([`REGRID_EVENTS_PER_DISK`]; checkpointed).
    pub(crate) next_regrid: u64,
    /// Per-disk schedule record (cell, predicted events, slot in the cell
    /// record), storage order.
    pub(crate) sc: Vec<Sched>,
    // calendar: tournament tree of calendar keys over 2n nodes, leaves at
    // leaf_base + i with leaf_base = n (node p = min of 2p and 2p + 1)
    leaf_base: usize,
    /// Event count at which the storage order is next refreshed.
    reorder_at: u64,
    nodes: Vec<u128>,
    pub(crate) sched: Option<SampleState>,
    pub(crate) ke0: f64,
    /// Stale calendar entries discarded (diagnostic for the benchmark; not
    /// checkpointed, never part of a result).
    pub(crate) stale_events: u64,
    pos_buf: Vec<[f64; 2]>,
    vel_buf: Vec<[f64; 2]>,
    /// Scratch of the neighbour scans (9 records' capacity + 2 ids; not state).
    gather_buf: Vec<u32>,
}

impl Engine {
    /// A validated configuration → initial state (random sequential
    /// addition, or a melted lattice start at high density; Maxwellian
    /// velocities at T_0 from stream `InitialVelocities`) → engine at t = 0.
    ///
    /// # Errors
    /// [`MdError::Invalid`] for a bad configuration; [`MdError::Placement`]
    /// when N disks cannot be placed.
    pub fn new(cfg: &MdConfig) -> Result<Engine, MdError> {
        cfg.validate()?;
        let pos = init::positions(cfg)?;
        let vel = init::maxwellian(cfg);
        Ok(Self::from_state(cfg, &pos, &vel))
    }

    /// An engine at t = 0 from given non-overlapping positions and velocities
    /// (the configuration must already be validated; `pos.len()` disks).
    pub(crate) fn from_state(cfg: &MdConfig, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Engine {
        let st = State::new(cfg, pos, vel);
        let m = grid::CostModel::new(&st.geom, pos, vel).best().0;
        let mut e = Self::skeleton(cfg.clone(), st, m);
        for i in 0..e.st.n {
            let (cx, cy) = e.cell_of(e.st.d[i].x, e.st.d[i].y);
            e.sc[i].cx = cx;
            e.sc[i].cy = cy;
        }
        e.reorder()
            .expect("non-overlapping disks fit their cells (Oler bound)");
        for i in 0..e.st.n {
            e.predict_full(i);
        }
        e.build_tree();
        e.ke0 = e.st.kinetic_energy();
        e.next_regrid = REGRID_EVENTS_PER_DISK * e.st.n as u64;
        e
    }

    /// Engine with a grid of `m` cells a side (admissible for the
    /// geometry, see [`grid::admissible`]) and buffers, but no disks linked
    /// and no events.
    pub(crate) fn skeleton(cfg: MdConfig, st: State, m: i32) -> Engine {
        let n = st.n;
        let leaf_base = n.max(1);
        let (origin, periodic) = match st.geom {
            Geom::Annulus { r_ext, .. } => (-r_ext, false),
            Geom::Box { .. } => (0.0, true),
        };
        let mut e = Engine {
            cfg,
            st,
            m: 1,
            s: 1.0,
            origin,
            periodic,
            stride: 0,
            cells: Vec::new(),
            next_regrid: u64::MAX,
            sc: vec![Sched::EMPTY; n],
            leaf_base,
            nodes: vec![u128::MAX; 2 * leaf_base],
            reorder_at: 0,
            sched: None,
            ke0: 0.0,
            stale_events: 0,
            pos_buf: vec![[0.0; 2]; n],
            vel_buf: vec![[0.0; 2]; n],
            gather_buf: Vec::new(),
        };
        e.set_grid(m);
        e
    }

    /// Lay a grid of `m` cells a side (no disk linked; records of the
    /// smallest capacity, see [`Self::fit_records`]).
    fn set_grid(&mut self, m: i32) {
        self.m = m;
        self.s = grid::grid_width(&self.st.geom) / f64::from(m);
        self.stride = 0;
        self.cells.clear();
    }

    /// Cells a side of the current grid.
    pub(crate) fn grid_cells(&self) -> i32 {
        self.m
    }

    /// Side of the current grid's cells, diameters (chosen by the cost
    /// model of [`grid`]).
    pub fn cell_side(&self) -> f64 {
        self.s
    }

    /// Size the cell records for the disks' tracked cells: `[count,
    /// members…]` with the member slots padded to a multiple of 4 (the
    /// gather copies them in 16-byte chunks). Cells of side s < 2 get the
    /// full Oler bound [`grid::cell_capacity`] (4, 8 or 12 slots, one cache
    /// line, never full); wider cells get the largest current occupancy
    /// plus headroom and grow on demand ([`Self::grow_records`]), so a
    /// dilute gas in wide cells does not pay for the close-packed bound.
    /// The capacity never shrinks on one grid.
    fn fit_records(&mut self) -> Result<(), &'static str> {
        let oler = self.oler_slots();
        let cells = (self.m as usize) * (self.m as usize);
        let cap = if oler <= 12 {
            oler
        } else {
            let mut occ = vec![0u32; cells];
            for sc in &self.sc {
                let c = self
                    .cell_index(sc.cx, sc.cy)
                    .ok_or("disk outside the cell grid")?;
                occ[c] += 1;
            }
            let max = occ.iter().copied().max().unwrap_or(0) as usize;
            if max > oler {
                return Err("more disks in one cell than can fit without overlap");
            }
            (max + 2).max(4).div_ceil(4).saturating_mul(4).min(oler)
        };
        let cap = cap.max(self.stride.saturating_sub(1));
        self.resize_records(cap);
        Ok(())
    }

    /// The Oler bound of the current cells, padded to a multiple of 4
    /// member slots (the most a record ever needs).
    fn oler_slots(&self) -> usize {
        grid::cell_capacity(self.s).div_ceil(4) * 4
    }

    /// Records of `cap` member slots, all empty (one extra record at the
    /// end: the always-empty neighbour of edge cells in the annulus).
    fn resize_records(&mut self, cap: usize) {
        let cells = (self.m as usize) * (self.m as usize) + 1;
        self.stride = cap + 1;
        self.cells.clear();
        self.cells.resize(cells * self.stride, 0);
        self.gather_buf.resize(9 * cap + 2, 0);
    }

    /// A cell is full: widen every record by half (up to the Oler bound)
    /// and re-link every disk in its tracked cell (storage order and
    /// results unchanged: a scan's result does not depend on slot order).
    fn grow_records(&mut self) -> Result<(), &'static str> {
        let oler = self.oler_slots();
        let cap = self.stride - 1;
        if cap >= oler {
            return Err("more disks in one cell than can fit without overlap");
        }
        let grown = (cap + (cap / 2).max(4)).div_ceil(4) * 4;
        self.resize_records(grown.min(oler));
        for i in 0..self.st.n {
            self.link(i)?;
        }
        Ok(())
    }

    /// Link disk i, widening the records if its cell is full.
    fn link_growing(&mut self, i: usize) {
        if self.link(i).is_err() {
            self.grow_records()
                .expect("non-overlapping disks fit their cells (Oler bound)");
        }
    }

    /// Evaluate the grid's cost model on the current state and move to a
    /// cheaper grid if it gains at least [`grid::REGRID_GAIN`] (annulus
    /// only: there the grid never changes the physical event sequence;
    /// see [`grid`]). Every disk is then re-assigned to the cell of its
    /// current position and fully re-predicted over the new neighbourhood.
    fn maybe_regrid(&mut self) {
        self.next_regrid = self
            .st
            .events
            .saturating_add(REGRID_EVENTS_PER_DISK * self.st.n as u64);
        if self.periodic || self.st.n == 0 {
            return;
        }
        self.sync_buffers();
        let model = grid::CostModel::new(&self.st.geom, &self.pos_buf, &self.vel_buf);
        let (m, best) = model.best();
        if m == self.m || !(best < grid::REGRID_GAIN * model.cost(self.m)) {
            return;
        }
        self.regrid(m);
    }

    /// Move to a grid of `m` cells a side: every disk to the cell of its
    /// current position, fully re-predicted over its new neighbourhood.
    fn regrid(&mut self, m: i32) {
        self.set_grid(m);
        let now = self.st.time;
        for i in 0..self.st.n {
            let p = self.st.position_at(i, now);
            let (cx, cy) = self.cell_of(p[0], p[1]);
            self.sc[i].cx = cx;
            self.sc[i].cy = cy;
        }
        self.reorder()
            .expect("non-overlapping disks fit their cells (Oler bound)");
        for i in 0..self.st.n {
            self.predict_full_leaf(i);
        }
        self.build_tree();
    }

    /// The configuration this engine runs.
    pub fn config(&self) -> &MdConfig {
        &self.cfg
    }

    /// Current simulation time.
    pub fn time(&self) -> f64 {
        self.st.time
    }

    /// Disk–disk collisions so far.
    pub fn collisions(&self) -> u64 {
        self.st.collisions
    }

    /// Events so far.
    pub fn events(&self) -> u64 {
        self.st.events
    }

    /// Collisions per particle so far, C/N.
    pub fn collisions_per_particle(&self) -> f64 {
        self.st.collisions as f64 / self.st.n as f64
    }

    /// Running hash of the physical event sequence: for every disk–disk
    /// collision and wall hit, its time bits, kind and ids are mixed in
    /// (splitmix64). Cell crossings and samples are not included, so the
    /// all-pairs oracle produces the same hash.
    pub fn event_hash(&self) -> u64 {
        self.st.hash
    }

    /// Total kinetic energy ½ Σ v² (m = 1).
    pub fn kinetic_energy(&self) -> f64 {
        self.st.kinetic_energy()
    }

    /// Kinetic energy at t = 0 (reference of the energy ledger).
    pub fn initial_kinetic_energy(&self) -> f64 {
        self.ke0
    }

    /// Energy-ledger residual KE(t) − KE(0) − (injected − dissipated); zero
    /// up to round-off.
    pub fn energy_ledger_residual(&self) -> f64 {
        self.st.kinetic_energy()
            - self.ke0
            - (self.st.acc.energy_injected - self.st.acc.energy_dissipated)
    }

    /// The state synchronised to the current time.
    pub fn view(&mut self) -> SampleView<'_> {
        self.sync_buffers();
        SampleView {
            time: self.st.time,
            collisions: self.st.collisions,
            events: self.st.events,
            tc_elastic_collisions: self.st.tc_elastic,
            n: self.st.n,
            positions: &self.pos_buf,
            velocities: &self.vel_buf,
            acc: &self.st.acc,
        }
    }

    fn sync_buffers(&mut self) {
        let tau = self.st.time;
        for i in 0..self.st.n {
            let e = self.st.d[i].id as usize;
            self.pos_buf[e] = self.st.position_at(i, tau);
            self.vel_buf[e] = [self.st.d[i].vx, self.st.d[i].vy];
        }
    }

    // ---------------------------------------------------------------- cells

    fn cell_of(&self, x: f64, y: f64) -> (i32, i32) {
        let f = |c: f64| {
            (((c - self.origin) / self.s).floor() as i64).clamp(0, self.m as i64 - 1) as i32
        };
        (f(x), f(y))
    }

    #[inline]
    fn cell_index(&self, cx: i32, cy: i32) -> Option<usize> {
        if self.periodic {
            // neighbours are at most one cell outside [0, m): a shift, not a division
            let w = |c: i32| {
                if c < 0 {
                    c + self.m
                } else if c >= self.m {
                    c - self.m
                } else {
                    c
                }
            };
            Some((w(cy) * self.m + w(cx)) as usize)
        } else if cx < 0 || cy < 0 || cx >= self.m || cy >= self.m {
            None
        } else {
            Some((cy * self.m + cx) as usize)
        }
    }

    /// Members of cell `c`.
    #[inline(always)]
    fn members(&self, c: usize) -> &[u32] {
        let base = c * self.stride;
        let count = self.cells[base] as usize;
        &self.cells[base + 1..base + 1 + count]
    }

    /// Add disk i to the record of its cell (cx, cy). Fails if the cell is
    /// full: never for cells of side < 2 (their records hold the Oler bound
    /// [`grid::cell_capacity`]; a corrupt checkpoint can violate it), and
    /// for wider cells when the records must grow ([`Self::grow_records`]).
    #[inline]
    fn link(&mut self, i: usize) -> Result<(), &'static str> {
        let c = self
            .cell_index(self.sc[i].cx, self.sc[i].cy)
            .ok_or("disk outside the cell grid")?;
        let base = c * self.stride;
        let count = self.cells[base] as usize;
        if count + 1 >= self.stride {
            return Err("more disks in one cell than can fit without overlap");
        }
        self.cells[base + 1 + count] = i as u32;
        self.cells[base] = (count + 1) as u32;
        self.sc[i].slot = count as u8;
        Ok(())
    }

    /// Remove disk i from its cell record (the last member takes its slot).
    #[inline]
    fn unlink(&mut self, i: usize) {
        let c = self
            .cell_index(self.sc[i].cx, self.sc[i].cy)
            .expect("disk inside the grid");
        let base = c * self.stride;
        let last = self.cells[base] as usize - 1;
        let moved = self.cells[base + 1 + last];
        let k = self.sc[i].slot as usize;
        self.cells[base + 1 + k] = moved;
        self.sc[moved as usize].slot = k as u8;
        self.cells[base] = last as u32;
    }

    // ---------------------------------------------------------- prediction

    /// Record index of cell (cx, cy), with neighbours one cell outside the
    /// grid wrapped (periodic box) or sent to the always-empty record
    /// [`Self::empty_cell`] (annulus). Branch-free (selects only), for the
    /// neighbour scans.
    #[inline(always)]
    fn neighbour_cell(&self, cx: i32, cy: i32) -> usize {
        let m = self.m;
        if self.periodic {
            let w = |c: i32| {
                let c = if c < 0 { c + m } else { c };
                if c >= m { c - m } else { c }
            };
            (w(cy) * m + w(cx)) as usize
        } else {
            let inside = (cx as u32) < m as u32 && (cy as u32) < m as u32;
            if inside {
                (cy * m + cx) as usize
            } else {
                self.empty_cell()
            }
        }
    }

    /// Whether partners in the 3 × 3 cells around (cx, cy) can lie across a
    /// periodic edge. Elsewhere the minimum image is a no-op: stored
    /// positions lie in their tracked cells up to round-off (a box disk is
    /// advanced and wrapped at every crossing), so |Δx| ≤ 2s + ε < L/2 for
    /// L ≥ 5s, and the scan may skip it with bitwise the same times.
    #[inline(always)]
    fn needs_wrap(&self, cx: i32, cy: i32) -> bool {
        self.periodic && !self.interior(cx, cy)
    }

    /// Whether all 8 neighbours of cell (cx, cy) lie inside the grid (every
    /// cell but the outer frame).
    #[inline(always)]
    fn interior(&self, cx: i32, cy: i32) -> bool {
        cx >= 1 && cy >= 1 && cx < self.m - 1 && cy < self.m - 1
    }

    /// Record indices of the 3 × 3 cells centred on (cx, cy), as
    /// [`Self::neighbour_cell`] gives them: by fixed offsets for an
    /// interior cell, through [`Self::neighbour_cell`] on the frame.
    #[inline(always)]
    fn block(&self, cx: i32, cy: i32) -> [usize; 9] {
        let mut out = [0usize; 9];
        if self.interior(cx, cy) {
            let m = self.m as isize;
            let c = cy as isize * m + cx as isize;
            for (k, off) in [-m - 1, -m, -m + 1, -1, 0, 1, m - 1, m, m + 1]
                .into_iter()
                .enumerate()
            {
                out[k] = (c + off) as usize;
            }
        } else {
            for (r, dy) in (-1..=1).enumerate() {
                for (q, dx) in (-1..=1).enumerate() {
                    out[3 * r + q] = self.neighbour_cell(cx + dx, cy + dy);
                }
            }
        }
        out
    }

    /// The record after the last grid cell: never linked, always empty.
    #[inline(always)]
    fn empty_cell(&self) -> usize {
        (self.m as usize) * (self.m as usize)
    }

    /// Copy the members of `cells` into `buf` (each record's full capacity
    /// is copied and the write position advances by its count, so there is
    /// no branch on the occupancy), append disk `pad` once (so the list
    /// splits into pairs) and return how many members were gathered.
    #[inline(always)]
    fn gather(&self, cells: &[usize], buf: &mut [u32], pad: usize) -> usize {
        // the padded capacity is 4 for cell sides below ≈ 1.19, 8 or 12
        // below 2 (a fixed width unrolls the copy), else fitted to the
        // occupancy
        match self.stride - 1 {
            4 => self.gather_cap::<4>(cells, buf, pad),
            8 => self.gather_cap::<8>(cells, buf, pad),
            12 => self.gather_cap::<12>(cells, buf, pad),
            _ => self.gather_any(cells, buf, pad),
        }
    }

    /// [`Self::gather`] for wide records (cells of side ≥ 2, capacity
    /// fitted to the occupancy, a multiple of 4): copies each record's
    /// members in 4-slot chunks (no call to `memcpy` per record; the
    /// chunks past the count are overwritten by the next record). Not
    /// inlined: it keeps the dense path's code compact (the wide cells it
    /// serves spend ~100 ns per event elsewhere).
    #[inline(never)]
    fn gather_any(&self, cells: &[usize], buf: &mut [u32], pad: usize) -> usize {
        let cap = self.stride - 1;
        assert!(cells.len() <= 9 && 9 * cap < buf.len() && cap.is_multiple_of(4));
        let mut len = 0usize;
        for &c in cells {
            let base = c * self.stride;
            let count = (self.cells[base] as usize).min(cap);
            let rec = &self.cells[base + 1..base + 1 + cap];
            for k in 0..count.div_ceil(4) {
                let (src, dst) = (&rec[4 * k..4 * k + 4], len + 4 * k);
                buf[dst..dst + 4].copy_from_slice(src);
            }
            len += count;
        }
        buf[len] = pad as u32;
        len
    }

    /// [`Self::gather`] for records of `CAP` member slots.
    #[inline(always)]
    fn gather_cap<const CAP: usize>(&self, cells: &[usize], buf: &mut [u32], pad: usize) -> usize {
        assert!(cells.len() <= 9 && 9 * CAP < buf.len() && self.stride == CAP + 1);
        let mut len = 0usize;
        for &c in cells {
            let rec = &self.cells[c * (CAP + 1)..(c + 1) * (CAP + 1)];
            // SAFETY: `rec` has 1 + CAP slots and len ≤ 8 CAP before the
            // last record (each step adds at most CAP), so the copy reads
            // inside `rec` and writes below 9 CAP < buf.len().
            unsafe {
                std::ptr::copy_nonoverlapping(rec.as_ptr().add(1), buf.as_mut_ptr().add(len), CAP);
            }
            len += (rec[0] as usize).min(CAP);
        }
        buf[len] = pad as u32;
        len
    }

    /// Best partner of disk i among the members of `cells`, against the
    /// running best: [`Self::gather`], then [`Self::scan`] with the minimum
    /// image only where [`Self::needs_wrap`].
    #[inline(always)]
    fn best_in(&mut self, i: usize, di: &Disk, cells: &[usize], best: &mut u128, pc: &mut u32) {
        let mut buf = std::mem::take(&mut self.gather_buf);
        let len = self.gather(cells, &mut buf, i);
        if self.needs_wrap(self.sc[i].cx, self.sc[i].cy) {
            self.scan::<true>(i, di, &buf, len, best, pc);
        } else {
            self.scan::<false>(i, di, &buf, len, best, pc);
        }
        self.gather_buf = buf;
    }

    /// Best partner of disk i among the gathered disks (`cand[..len]`,
    /// with `cand[len]` = i as padding), against the running best (key,
    /// partner counter). The result is the minimum in the total order (t,
    /// tie word), kept as one u128 key (t ≥ 0, so its bits order like the
    /// value), so it does not depend on the order of the candidates; the
    /// kernel has no data-dependent branches ([`kernel::pair_times_x2`]).
    #[inline(always)]
    fn scan<const WRAP: bool>(
        &self,
        i: usize,
        di: &Disk,
        cand: &[u32],
        len: usize,
        best: &mut u128,
        pc: &mut u32,
    ) {
        let side = self.st.wrap_side();
        let mut consider = |j: usize, t: f64| {
            let dj = &self.st.d[j];
            let lo = di.id.min(dj.id);
            let hi = di.id.max(dj.id);
            let key =
                ((t.to_bits() as u128) << 64) | tie(KIND_PAIR, lo as usize, hi as usize) as u128;
            let key = if j == i { u128::MAX } else { key };
            let better = key < *best;
            *best = if better { key } else { *best };
            *pc = if better { dj.count } else { *pc };
        };
        // one bounds check for the whole list (`len` + the padding), then
        // none per pair
        for pair in cand[..2 * len.div_ceil(2)].chunks_exact(2) {
            let (j0, j1) = (pair[0] as usize, pair[1] as usize);
            let (t0, t1) = kernel::pair_times_x2::<WRAP>(di, &self.st.d[j0], &self.st.d[j1], side);
            consider(j0, t0);
            consider(j1, t1);
        }
    }

    /// Next cell crossing of disk i from its stored state.
    fn predict_cross(&mut self, i: usize) {
        use std::hint::select_unpredictable as pick;
        let (cx, cy) = (self.sc[i].cx, self.sc[i].cy);
        let d = &self.st.d[i];
        let lox = self.origin + cx as f64 * self.s;
        let loy = self.origin + cy as f64 * self.s;
        // conditional moves only: the direction of a disk is a coin flip
        let (tx, upx) = geometry::cell_exit(d.x, d.vx, lox, lox + self.s);
        let (ty, upy) = geometry::cell_exit(d.y, d.vy, loy, loy + self.s);
        let x_first = tx <= ty;
        let dt = pick(x_first, tx, ty);
        let dir = pick(x_first, pick(upx, 0usize, 1), pick(upy, 2usize, 3));
        const STEP: [(i32, i32); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];
        let (nx, ny) = (cx + STEP[dir].0, cy + STEP[dir].1);
        let none = self.cell_index(nx, ny).is_none() || !dt.is_finite();
        let (t, id) = (d.t, d.id as usize);
        self.sc[i].cr_t = pick(none, f64::INFINITY, t + dt);
        self.sc[i].cr_tie = pick(none, u64::MAX, tie(KIND_CROSS, id, dir));
    }

    /// Store disk i's best disk/wall event (time, tie key, partner counter),
    /// predict its next cell crossing, and update its calendar key.
    #[inline]
    fn store_prediction(&mut self, i: usize, t: f64, tie_key: u64, partner_count: u32) {
        self.store_leaf(i, t, tie_key, partner_count);
        self.update_tree(i);
    }

    /// [`Self::store_prediction`] without replaying the tree above the leaf.
    #[inline]
    fn store_leaf(&mut self, i: usize, t: f64, tie_key: u64, partner_count: u32) {
        self.sc[i].ev_t = t;
        self.sc[i].ev_tie = tie_key;
        self.sc[i].ev_pc = partner_count;
        self.predict_cross(i);
        self.nodes[self.leaf_base + i] = self.leaf_key(i);
    }

    /// Full re-prediction of disk i: walls, all pairs in the 3×3 cells,
    /// crossing; calendar updated.
    fn predict_full(&mut self, i: usize) {
        self.predict_full_leaf(i);
        self.update_tree(i);
    }

    /// [`Self::predict_full`] without replaying the tree: after a pair
    /// collision both leaves are written first and the two walks share the
    /// upper part of their paths (the second stops where the first already
    /// left a node that is the min of its children).
    fn predict_full_leaf(&mut self, i: usize) {
        let (bt, bk) = self.st.wall_event(i);
        let mut best = ((bt.to_bits() as u128) << 64) | bk as u128;
        let mut pc = 0u32;
        let di = self.st.d[i];
        let cells = self.block(self.sc[i].cx, self.sc[i].cy);
        self.best_in(i, &di, &cells, &mut best, &mut pc);
        self.store_leaf(i, f64::from_bits((best >> 64) as u64), best as u64, pc);
    }

    /// Disk i's disk/wall event is a pair event whose partner changed
    /// velocity since the prediction (its counter moved on).
    #[inline]
    fn is_stale(&self, i: usize) -> bool {
        let k = self.sc[i].ev_tie;
        if state::tie_kind(k) != KIND_PAIR || k == u64::MAX {
            return false;
        }
        let (a, b) = state::tie_ids(k);
        let partner = if a == self.st.d[i].id as usize { b } else { a };
        self.st.d[self.st.inv[partner] as usize].count != self.sc[i].ev_pc
    }

    /// Calendar key of disk i: the earlier of its crossing and its
    /// disk/wall event.
    #[inline]
    fn leaf_key(&self, i: usize) -> u128 {
        // the key order is the event order (time, tie word), so the earlier
        // event is the smaller key; no branch on which one it is
        let id = self.st.d[i].id as usize;
        let cross = calendar_key(self.sc[i].cr_t, self.sc[i].cr_tie, id);
        let event = calendar_key(self.sc[i].ev_t, self.sc[i].ev_tie, id);
        std::hint::select_unpredictable(cross < event, cross, event)
    }

    // ------------------------------------------------------------- calendar

    pub(crate) fn build_tree(&mut self) {
        for p in (1..self.leaf_base).rev() {
            self.nodes[p] = self.nodes[2 * p].min(self.nodes[2 * p + 1]);
        }
    }

    /// Replay the matches above leaf i. Branch-light: a node is the `min`
    /// of its two children (one u128 compare, a conditional move); the
    /// walk stops once a node is unchanged (its ancestors then are too).
    #[inline]
    fn update_tree(&mut self, i: usize) {
        assert!(i < self.leaf_base && self.nodes.len() == 2 * self.leaf_base);
        let mut p = (self.leaf_base + i) >> 1;
        while p >= 1 {
            // SAFETY: 1 ≤ p < leaf_base (p starts at (leaf_base + i)/2 with
            // i < leaf_base and only halves), so 2p + 1 < 2 leaf_base =
            // nodes.len().
            unsafe {
                let w =
                    (*self.nodes.get_unchecked(2 * p)).min(*self.nodes.get_unchecked(2 * p + 1));
                let node = self.nodes.get_unchecked_mut(p);
                if *node == w {
                    break;
                }
                *node = w;
            }
            p >>= 1;
        }
    }

    // ------------------------------------------------------------ processing

    /// Put the disks in storage order (row-major by cell, then by
    /// external id), so that neighbours sit in nearby cache lines and
    /// calendar leaves; rebuild the cell records, the keys and the tree
    /// from the stored per-disk events. Called at the start, on restart
    /// and every [`REORDER_EVENTS_PER_DISK`] · N events. Results do not
    /// depend on the storage order: ties and sums use external ids.
    ///
    /// # Errors
    /// A message if a disk lies outside the grid or a cell is overfull
    /// (only possible for a corrupt checkpoint).
    pub(crate) fn reorder(&mut self) -> Result<(), &'static str> {
        let n = self.st.n;
        let m = self.m as i64;
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.sort_unstable_by_key(|&k| {
            let k = k as usize;
            (
                self.sc[k].cy as i64 * m + self.sc[k].cx as i64,
                self.st.d[k].id,
            )
        });
        fn gather<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            *v = order.iter().map(|&k| v[k as usize]).collect();
        }
        gather(&mut self.st.d, &order);
        gather(&mut self.sc, &order);
        for (k, d) in self.st.d.iter().enumerate() {
            self.st.inv[d.id as usize] = k as u32;
        }
        self.fit_records()?;
        self.cells.fill(0);
        for i in 0..n {
            self.link(i)?;
        }
        for i in 0..n {
            self.nodes[self.leaf_base + i] = self.leaf_key(i);
        }
        self.build_tree();
        self.reorder_at = self.st.events + REORDER_EVENTS_PER_DISK * n as u64;
        Ok(())
    }

    fn process_cross(&mut self, i: usize, dir: usize, now: f64) {
        self.unlink(i);
        if self.periodic {
            self.st.advance(i, now);
        }
        match dir {
            0 => self.sc[i].cx += 1,
            1 => self.sc[i].cx -= 1,
            2 => self.sc[i].cy += 1,
            _ => self.sc[i].cy -= 1,
        }
        if self.periodic {
            if let Geom::Box { side } = self.st.geom {
                if self.sc[i].cx >= self.m {
                    self.sc[i].cx -= self.m;
                    self.st.d[i].x -= side;
                } else if self.sc[i].cx < 0 {
                    self.sc[i].cx += self.m;
                    self.st.d[i].x += side;
                }
                if self.sc[i].cy >= self.m {
                    self.sc[i].cy -= self.m;
                    self.st.d[i].y -= side;
                } else if self.sc[i].cy < 0 {
                    self.sc[i].cy += self.m;
                    self.st.d[i].y += side;
                }
            }
        }
        self.link_growing(i);
        if self.is_stale(i) {
            self.predict_full(i);
            return;
        }
        let mut best = ((self.sc[i].ev_t.to_bits() as u128) << 64) | self.sc[i].ev_tie as u128;
        let mut pc = self.sc[i].ev_pc;
        let di = self.st.d[i];
        let (cx, cy) = (self.sc[i].cx, self.sc[i].cy);
        let mut cells = [0usize; 3];
        for (q, k) in (-1..=1).enumerate() {
            let (ncx, ncy) = match dir {
                0 => (cx + 1, cy + k),
                1 => (cx - 1, cy + k),
                2 => (cx + k, cy + 1),
                _ => (cx + k, cy - 1),
            };
            cells[q] = self.neighbour_cell(ncx, ncy);
        }
        self.best_in(i, &di, &cells, &mut best, &mut pc);
        self.store_prediction(i, f64::from_bits((best >> 64) as u64), best as u64, pc);
    }

    /// Process the next calendar entry that is due before `t_limit`
    /// (exclusive of samples). Returns the kind processed, `None` if the top
    /// event is later than `t_limit` or there is none.
    #[inline]
    fn step(&mut self, t_limit: f64) -> Option<(u64, usize, usize)> {
        if self.st.events >= self.next_regrid {
            self.maybe_regrid();
        }
        if self.st.events >= self.reorder_at {
            self.reorder()
                .expect("re-linking the disks of a consistent state cannot fail");
        }
        let (te, kind, a, b, owner) = decode_key(self.nodes[1]);
        if !(te <= t_limit) || te == f64::INFINITY {
            return None;
        }
        let w = self.st.inv[owner] as usize;
        let now = te.max(self.st.time);
        self.st.time = now;
        match kind {
            KIND_PAIR => {
                if self.is_stale(w) {
                    self.stale_events += 1;
                    self.predict_full(w);
                    return Some((u64::MAX, w, w));
                }
                let (a, b) = (self.st.inv[a] as usize, self.st.inv[b] as usize);
                self.st.collide_pair(a, b, now);
                self.predict_full_leaf(a);
                self.predict_full_leaf(b);
                self.update_tree(a);
                self.update_tree(b);
                self.st.events += 1;
                Some((kind, a, b))
            }
            KIND_INNER | KIND_OUTER => {
                self.st.collide_wall(w, kind, now);
                self.predict_full(w);
                self.st.events += 1;
                Some((kind, w, w))
            }
            _ => {
                self.process_cross(w, b, now);
                self.st.events += 1;
                Some((kind, w, w))
            }
        }
    }

    /// Time of the next calendar entry (∞ if none).
    pub fn next_event_time(&self) -> f64 {
        decode_key(self.nodes[1]).0
    }

    // ------------------------------------------------------------ sampling

    fn take_sample(&mut self, observers: &mut [&mut dyn Observer]) {
        self.st.events += 1;
        if let Some(s) = self.sched.as_mut() {
            s.samples += 1;
        }
        let view = self.view();
        for o in observers.iter_mut() {
            o.on_sample(&view);
        }
    }

    /// Warm-up bookkeeping: start the schedule once the warm-up is over.
    fn maybe_start_sampling(&mut self, observers: &mut [&mut dyn Observer]) {
        let n = self.st.n as f64;
        let Some(s) = self.sched.as_mut() else { return };
        if s.started || !(self.st.collisions as f64 >= s.schedule.warmup_cpp * n) {
            return;
        }
        s.started = true;
        s.t_warm = self.st.time;
        s.warm_collisions = self.st.collisions;
        s.k_cpp = 1;
        s.k_time = 1;
        self.take_sample(observers);
    }

    fn next_cpp_threshold(&self) -> u64 {
        match &self.sched {
            Some(s) if s.started => match s.schedule.every_cpp {
                Some(e) => {
                    s.warm_collisions + (e * self.st.n as f64 * s.k_cpp as f64).ceil() as u64
                }
                None => u64::MAX,
            },
            _ => u64::MAX,
        }
    }

    fn next_sample_time(&self) -> f64 {
        match &self.sched {
            Some(s) if s.started => match s.schedule.every_time {
                Some(dt) => s.t_warm + dt * s.k_time as f64,
                None => f64::INFINITY,
            },
            _ => f64::INFINITY,
        }
    }

    // ---------------------------------------------------------------- run

    /// Run until `stop`, sampling on `schedule` and handing each sample to
    /// every observer.
    ///
    /// # Errors
    /// [`MdError::Invalid`] for a bad stop or schedule; [`MdError::Audit`]
    /// in audit mode when an overlap beyond [`crate::tol::AUDIT_OVERLAP`]
    /// or an energy-ledger residual beyond [`crate::tol::ENERGY_LEDGER_REL`]
    /// is found.
    pub fn run(
        &mut self,
        stop: Stop,
        schedule: SampleSchedule,
        observers: &mut [&mut dyn Observer],
    ) -> Result<RunSummary, MdError> {
        match stop {
            Stop::CollisionsPerParticle(c) if !(c >= 0.0 && c.is_finite()) => {
                return Err(crate::InvalidParameter::new("--cpp", c, "≥ 0 (finite)").into());
            }
            Stop::Time(t) if !(t.is_finite()) => {
                return Err(crate::InvalidParameter::new("stop time", t, "finite").into());
            }
            _ => {}
        }
        schedule.validate()?;
        if self.sched.as_ref().map(|s| &s.schedule) != Some(&schedule) {
            self.sched = Some(SampleState::new(schedule));
        }
        let clock = std::time::Instant::now();
        let c0 = self.st.collisions;
        let n = self.st.n as f64;
        let (stop_coll, stop_events, stop_time) = match stop {
            Stop::CollisionsPerParticle(c) => ((c * n).ceil() as u64, u64::MAX, f64::INFINITY),
            Stop::Events(e) => (u64::MAX, e, f64::INFINITY),
            Stop::Time(t) => (u64::MAX, u64::MAX, t),
        };
        let bar = progress_bar(&self.cfg, stop, self);
        let audit = self.cfg.audit;
        let sweep_every = (self.st.n as u64).max(1000);
        let mut since_sweep = 0u64;
        let mut exhausted = false;
        self.maybe_start_sampling(observers);
        let mut next_cpp = self.next_cpp_threshold();
        let mut next_ts = self.next_sample_time();
        loop {
            if self.st.collisions >= stop_coll || self.st.events >= stop_events {
                break;
            }
            let te = self.next_event_time();
            if next_ts < te && next_ts <= stop_time {
                self.st.time = next_ts.max(self.st.time);
                self.take_sample(observers);
                if let Some(s) = self.sched.as_mut() {
                    s.k_time += 1;
                }
                next_ts = self.next_sample_time();
                continue;
            }
            let c_before = self.st.collisions;
            let Some((kind, a, b)) = self.step(stop_time) else {
                if te.is_infinite() {
                    exhausted = true;
                }
                if stop_time.is_finite() {
                    self.st.time = self.st.time.max(stop_time);
                }
                break;
            };
            if audit && kind != u64::MAX && kind != KIND_CROSS {
                self.audit_disk(a)?;
                self.audit_disk(b)?;
                since_sweep += 1;
                if since_sweep >= sweep_every {
                    since_sweep = 0;
                    self.audit_full()?;
                }
            }
            if self.st.collisions != c_before {
                if self.sched.as_ref().is_some_and(|s| !s.started) {
                    self.maybe_start_sampling(observers);
                    next_cpp = self.next_cpp_threshold();
                    next_ts = self.next_sample_time();
                } else if self.st.collisions >= next_cpp {
                    self.take_sample(observers);
                    if let Some(s) = self.sched.as_mut() {
                        s.k_cpp += 1;
                    }
                    next_cpp = self.next_cpp_threshold();
                }
            }
            if let Some(b) = &bar {
                if self.st.events & 0xffff == 0 {
                    b.set_position(match stop {
                        Stop::CollisionsPerParticle(_) => self.st.collisions,
                        Stop::Events(_) => self.st.events,
                        Stop::Time(_) => self.st.time as u64,
                    });
                }
            }
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        if audit {
            self.audit_full()?;
        }
        let seconds = clock.elapsed().as_secs_f64();
        let dc = self.st.collisions - c0;
        Ok(RunSummary {
            collisions: self.st.collisions,
            events: self.st.events,
            wall_collisions: self.st.wall_hits,
            tc_elastic_collisions: self.st.tc_elastic,
            samples: self.sched.as_ref().map_or(0, |s| s.samples),
            time: self.st.time,
            collisions_this_run: dc,
            seconds,
            collisions_per_second: if seconds > 0.0 {
                dc as f64 / seconds
            } else {
                0.0
            },
            exhausted,
            graze_guard_fixes: self.st.graze_fixes,
        })
    }

    // --------------------------------------------------------------- audit

    fn overlap_error(&self, i: usize, j: usize, d: f64) -> MdError {
        let (i, j) = (self.st.d[i].id, self.st.d[j].id);
        MdError::Audit {
            event: self.st.events,
            what: format!(
                "disks {i} and {j} overlap: distance {d:.17} < 1 − {}",
                crate::tol::AUDIT_OVERLAP
            ),
        }
    }

    fn audit_disk(&self, i: usize) -> Result<(), MdError> {
        let now = self.st.time;
        if let Geom::Annulus { rc_in, rc_out, .. } = self.st.geom {
            let p = self.st.position_at(i, now);
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            let tol = crate::tol::AUDIT_OVERLAP;
            if r < rc_in - tol || r > rc_out + tol {
                return Err(MdError::Audit {
                    event: self.st.events,
                    what: format!(
                        "disk {} at r = {r:.17} outside [{rc_in}, {rc_out}]",
                        self.st.d[i].id
                    ),
                });
            }
        }
        let (cx, cy) = (self.sc[i].cx, self.sc[i].cy);
        for dy in -1..=1 {
            for dx in -1..=1 {
                if let Some(c) = self.cell_index(cx + dx, cy + dy) {
                    for &k in self.members(c) {
                        let j = k as usize;
                        if j != i {
                            let d = self.st.distance_at(i, j, now);
                            if d < 1.0 - crate::tol::AUDIT_OVERLAP {
                                return Err(self.overlap_error(i, j, d));
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Full audit: every disk against its neighbours and the walls, the
    /// energy ledger, and the cell membership.
    ///
    /// # Errors
    /// [`MdError::Audit`] with the violated invariant.
    pub fn audit_full(&self) -> Result<(), MdError> {
        for i in 0..self.st.n {
            self.audit_disk(i)?;
        }
        let res = self.energy_ledger_residual();
        let scale = self.ke0
            + self.st.kinetic_energy()
            + self.st.acc.energy_injected.abs()
            + self.st.acc.energy_dissipated;
        if !(res.abs() <= crate::tol::ENERGY_LEDGER_REL * scale) {
            return Err(MdError::Audit {
                event: self.st.events,
                what: format!(
                    "energy ledger residual {res:e} exceeds {} × {scale:e}",
                    crate::tol::ENERGY_LEDGER_REL
                ),
            });
        }
        Ok(())
    }

    // ---------------------------------------------------------- checkpoint

    /// Snapshot of the full state (see [`Checkpoint`]).
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint::capture(self)
    }

    /// Continue from a checkpoint; `cfg` must be the configuration it was
    /// taken with.
    ///
    /// # Errors
    /// [`MdError::Checkpoint`] if the checkpoint is corrupt or was taken with
    /// another configuration; [`MdError::Invalid`] if `cfg` is invalid.
    pub fn from_checkpoint(c: Checkpoint, cfg: &MdConfig) -> Result<Engine, MdError> {
        cfg.validate()?;
        c.restore(cfg)
    }

    /// Physical events (disk–disk collisions + wall hits) so far.
    pub fn physical_events(&self) -> u64 {
        self.st.collisions + self.st.wall_hits
    }

    /// Process calendar entries up to and including the next physical
    /// event (disk–disk collision or wall hit) and return it as
    /// [`crate::md::oracle::Oracle::step_event`] does: (time, kind,
    /// lower external id, higher external id). `None` if no event is left.
    pub fn step_physical(&mut self) -> Option<(f64, u64, usize, usize)> {
        loop {
            let (_, _, a, b, _) = decode_key(self.nodes[1]);
            let (kind, _, _) = self.step(f64::INFINITY)?;
            if kind == KIND_PAIR {
                return Some((self.st.time, kind, a, b));
            }
            if kind == KIND_INNER || kind == KIND_OUTER {
                return Some((self.st.time, kind, a, a));
            }
        }
    }

    /// Run, without samples or audit, until `n` physical events have been
    /// processed in total (for comparison with [`crate::md::oracle`]).
    pub fn run_physical_events(&mut self, n: u64) {
        while self.physical_events() < n {
            if self.step(f64::INFINITY).is_none() {
                break;
            }
        }
    }

    /// Bytes held per disk by the engine (state, events, calendar, cell
    /// links, sample buffers), and bytes of the cell grid.
    pub fn memory_bytes(&self) -> (f64, usize) {
        let per_disk = std::mem::size_of::<state::Disk>() // x y vx vy t t_last count
            + std::mem::size_of::<Sched>() // cell, events, slot
            + 4 // inv
            + 16 * 2; // view buffers
        let tree = 2 * self.leaf_base * std::mem::size_of::<u128>();
        (
            (per_disk * self.st.n + tree) as f64 / self.st.n as f64,
            self.cells.len() * 4,
        )
    }
}

fn progress_bar(cfg: &MdConfig, stop: Stop, e: &Engine) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !cfg.progress || !std::io::stderr().is_terminal() {
        return None;
    }
    let len = match stop {
        Stop::CollisionsPerParticle(c) => (c * e.st.n as f64) as u64,
        Stop::Events(n) => n,
        Stop::Time(t) => t as u64,
    };
    let b = indicatif::ProgressBar::new(len);
    b.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {percent}% {per_sec} ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md::config::{Domain, WallKind, box_side_for_nu};

    /// Hash and full checkpoint after `events` events, re-sorting the
    /// storage order every `every` steps (`None`: never, not even the
    /// periodic refresh).
    fn run(cfg: &MdConfig, every: Option<u64>, events: u64) -> (u64, Checkpoint) {
        let mut e = Engine::new(cfg).expect("valid case");
        if every.is_none() {
            e.reorder_at = u64::MAX;
        }
        let mut steps = 0u64;
        while e.st.events < events {
            if let Some(k) = every {
                if steps % k == 0 {
                    e.reorder().expect("consistent state");
                    e.reorder_at = u64::MAX;
                }
            }
            steps += 1;
            if e.step(f64::INFINITY).is_none() {
                break;
            }
        }
        (e.event_hash(), e.checkpoint())
    }

    #[test]
    fn storage_order_never_changes_results() {
        let side = box_side_for_nu(300, 0.45).expect("valid density");
        let mut boxed = MdConfig::new(Domain::PeriodicBox { side }, 300, 1.0, 3);
        let mut annulus = MdConfig::new(
            Domain::Annulus {
                r_int: 10.0,
                omega: 2.0,
                inner: WallKind::Thermal { temperature: 1.0 },
                outer: WallKind::Elastic,
            },
            200,
            0.92,
            5,
        );
        for cfg in [boxed, annulus] {
            let (h0, c0) = run(&cfg, None, 20_000);
            for every in [1, 7, 997] {
                let (h, c) = run(&cfg, Some(every), 20_000);
                assert_eq!(
                    h, h0,
                    "event hash changed with re-sorting every {every} steps"
                );
                assert!(c == c0, "state changed with re-sorting every {every} steps");
            }
        }
    }

    #[test]
    fn every_cell_record_width_finds_every_contact() {
        // box sides giving 4- and 8-slot cell records (side 6: 5 cells of
        // 1.2 a side hold up to 5 centres); a candidate lost by the gather
        // shows up as an overlap in the audit after a few collisions
        for (side, n, width) in [(6.0, 30, 8), (12.0, 80, 4)] {
            let mut cfg = MdConfig::new(Domain::PeriodicBox { side }, n, 1.0, 9);
            cfg.audit = true;
            let mut e = Engine::new(&cfg).expect("valid case");
            assert_eq!(e.stride - 1, width, "side {side}");
            let run = e
                .run(Stop::Events(100_000), SampleSchedule::none(), &mut [])
                .expect("no overlap, energy conserved");
            assert!(
                run.collisions > 20_000,
                "side {side}: {} collisions",
                run.collisions
            );
            // the branch-free gather returns exactly the members of the
            // 3 × 3 block, then the padding disk
            let mut buf = vec![0u32; e.gather_buf.len()];
            for i in 0..n {
                let cells = e.block(e.sc[i].cx, e.sc[i].cy);
                let len = e.gather(&cells, &mut buf, i);
                let mut got = buf[..len].to_vec();
                let mut want: Vec<u32> =
                    cells.iter().flat_map(|&c| e.members(c).to_vec()).collect();
                got.sort_unstable();
                want.sort_unstable();
                assert_eq!(got, want, "side {side}, disk {i}");
                assert_eq!(buf[len] as usize, i);
            }
        }
    }

    #[test]
    fn wide_records_grow_and_regrids_keep_the_event_sequence() {
        // a dilute annulus gets cells several diameters wide with records
        // fitted to the occupancy; growing them (forced here down to the
        // smallest capacity) and regridding must leave the physical event
        // sequence and the audit clean
        let mut cfg = MdConfig::new(
            Domain::Annulus {
                r_int: 10.0,
                omega: 4.0,
                inner: WallKind::Thermal { temperature: 1.0 },
                outer: WallKind::Elastic,
            },
            60,
            0.92,
            4,
        );
        cfg.audit = true;
        let mut a = Engine::new(&cfg).expect("valid case");
        assert!(a.s >= 2.0, "dilute gas keeps a fine grid: s = {}", a.s);
        let mut b = a.clone();
        b.resize_records(4);
        for i in 0..b.st.n {
            b.link_growing(i);
        }
        let mut buf = vec![0u32; b.gather_buf.len()];
        for i in 0..b.st.n {
            let cells = b.block(b.sc[i].cx, b.sc[i].cy);
            let len = b.gather(&cells, &mut buf, i);
            let mut got = buf[..len].to_vec();
            let mut want: Vec<u32> = cells.iter().flat_map(|&c| b.members(c).to_vec()).collect();
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!(got, want, "disk {i}");
        }
        let ra = a
            .run(Stop::Events(200_000), SampleSchedule::none(), &mut [])
            .expect("audit clean");
        let rb = b
            .run(Stop::Events(200_000), SampleSchedule::none(), &mut [])
            .expect("audit clean");
        assert_eq!(ra.collisions, rb.collisions);
        assert_eq!(a.event_hash(), b.event_hash());
        assert!(ra.collisions > 5_000, "{} collisions", ra.collisions);
        // a grid forced to the finest one gives the same physics
        let mut c = Engine::new(&cfg).expect("valid case");
        c.regrid(grid::finest_cells(&c.st.geom));
        c.next_regrid = u64::MAX;
        // the same number of physical events (crossings differ with the grid)
        c.run_physical_events(a.physical_events());
        assert_eq!(
            c.event_hash(),
            a.event_hash(),
            "grid changed the event sequence"
        );
        c.audit_full().expect("audit clean");
    }
}
