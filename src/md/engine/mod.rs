//! The event-driven engine: cell list, per-disk next event, event calendar.
//!
//! * **Cells.** A square grid of side s ≥ 1 (+10⁻⁶ margin for round-off in
//!   the integer-tracked cell membership), so two disks that can touch are
//!   always in the same or adjacent cells. The side comes from the cost
//!   model of `grid`: one diameter in a dense gas, several where the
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
//!   slot writes instead of linked-list pointer chasing. On a sparse grid
//!   (more than 4 cells per disk, e.g. a large half-empty annulus on cells
//!   one diameter wide) the records are a pool of N + 1 that only occupied
//!   cells hold, through a 4-byte map per cell.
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
//!   word), kept by conditional moves that the compiler cannot turn into
//!   jumps (`kernel::min_key`; the partner's counter is read once, after
//!   the scan). Crossing prediction and calendar keys use conditional
//!   moves too: a disk's direction, whether a neighbour approaches and
//!   whether it beats the best are coin flips that a branch predictor
//!   cannot learn.
//! * **Calendar.** A 4-ary tournament tree of ≈ 4N/3 nodes over the disks
//!   (leaf = the disk's earliest event; node s = min of its four children,
//!   which fill one 64-byte group, so an update reads one cache line per
//!   level, log₄ N levels, with early exit; no allocation after
//!   construction; `calendar::tree_layout`). Each node
//!   is one u128 key (16 bytes; time bits, kind, ids, owner bit) whose
//!   integer order is the total event order: time, then kind (pair < inner
//!   wall < outer wall < crossing; samples are handled outside), then ids.
//! * **Data layout.** One 64-byte record per disk with what the pair
//!   kernel and the collision rule read (x, y, vx, vy, t, t_last, counter,
//!   external id) and, in its spare bytes, the disk's cell; one 32-byte
//!   schedule record (events, crossing direction, slot).
//!   Disks are stored in cell order (rebuilt at the start, on restart and
//!   every 32 N events); every tie word, the hash, the sample view, the
//!   checkpoint and every sum use the external id (the index in the
//!   initial state), so no result depends on the storage order.
//! * **Prefetching** (speed only, results unchanged). A large system's
//!   arrays do not fit the L2 cache, and an event is then a chain of
//!   cache misses (calendar → schedule and disk records → cell records →
//!   candidates → calendar path). From N = 16 384 on, each event
//!   prefetches its calendar path (below the top 1024 nodes) as soon as
//!   its disk is known, and the schedule and disk records and the
//!   calendar path of the likely next event (the runner-up in the cached
//!   top of the tree); a crossing in the annulus prefetches the records
//!   it is about to read, and finds the disk in the record it leaves by
//!   a scan (the stored slot would be rewritten in the moved disk's
//!   schedule record, a miss of its own). Smaller systems run as before.
//! * **Lazy updates.** Disks are moved only when their velocity changes
//!   (and, in the periodic box, when they cross a cell edge, where they are
//!   also wrapped into [0, L)).
//! * **Samples** are scheduled events (by time or by collisions per
//!   particle) that read a synchronised copy of the state and change nothing.
//!
//! Collisions per particle (cpp) are C/N with C the number of disk–disk
//! collisions, each counted once.
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | the engine: construction, stepping, processing, samples, run, checkpoint |
//! | `cells.rs` | cell records, membership, candidate gather, storage order, regrid |
//! | `predict.rs` | pair, wall and crossing prediction |
//! | `calendar.rs` | schedule records, the u128 event key, the tournament tree |
//! | `audit.rs` | overlap checks and the energy ledger |
//! | `progress.rs` | progress on stderr: a bar on a terminal, plain lines in a log |
//!
//! Speed: `validate bench md`; the measured numbers of each change are in
//! VALIDATION.md ("Event-driven MD").
use crate::md::checkpoint::{Checkpoint, SampleState};
use crate::md::config::MdConfig;
use crate::md::init;
use crate::md::sample::{Observer, SampleView};
use crate::md::state::{
    self, Disk, Geom, KIND_CROSS, KIND_INNER, KIND_OUTER, KIND_PAIR, State, tie,
};
use crate::md::{MdError, grid, kernel};
use serde::{Deserialize, Serialize};

mod audit;
mod calendar;
mod cells;
mod predict;
pub mod progress;
#[cfg(test)]
mod tests;

use calendar::{Sched, decode_key};
use cells::REGRID_EVENTS_PER_DISK;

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

    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "the negated test sends a NaN down the early-return branch"
    )]
    fn validate(&self) -> Result<(), MdError> {
        if !(self.warmup_cpp >= 0.0) {
            return Err(crate::InvalidParameter::new(
                crate::Param::WarmupCpp,
                self.warmup_cpp,
                "≥ 0",
            )
            .into());
        }
        let intervals = [
            (crate::Param::SampleEveryCpp, self.every_cpp),
            (crate::Param::SampleEveryTime, self.every_time),
        ];
        for (param, every) in intervals {
            if let Some(e) = every {
                crate::InvalidParameter::check_gt(param, e, 0.0, "> 0 (finite)")?;
            }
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
    /// Cell records, `stride` u32 each (one cache line for s < 2): one per
    /// cell, or on a sparse grid a pool of N + 1 records of which only the
    /// occupied cells hold one ([`cells::POOL_CELLS_PER_DISK`]).
    cells: Vec<u32>,
    /// Pooled records: record of each cell (0, the always-empty record,
    /// for an empty cell); empty for one record per cell.
    rec_of: Vec<u32>,
    /// Pooled records: first free record (0: none); a free record's first
    /// member slot links to the next.
    free_rec: u32,
    /// Event count at which the annulus grid's cost model is next
    /// evaluated ([`REGRID_EVENTS_PER_DISK`]; checkpointed).
    pub(crate) next_regrid: u64,
    /// Per-disk schedule record (predicted events, crossing direction,
    /// slot in the cell record), storage order.
    pub(crate) sc: Vec<Sched>,
    // calendar: 4-ary tournament tree of calendar keys in 64-byte groups
    // (node s = min of group s − 2; leaves at leaf_base + i; see
    // `calendar::tree_layout`)
    leaf_base: usize,
    /// Event count at which the storage order is next refreshed.
    reorder_at: u64,
    /// Large system (N ≥ [`calendar::LOOKAHEAD_MIN_DISKS`]; speed only):
    /// each event prefetches its calendar path and the data of the likely
    /// next event, a crossing the records it will read, and a disk leaving
    /// a cell record is found by a scan of the record instead of its
    /// stored slot.
    lookahead: bool,
    nodes: Vec<calendar::Group>,
    pub(crate) sched: Option<SampleState>,
    pub(crate) ke0: f64,
    /// Stale calendar entries discarded (diagnostic for the benchmark; not
    /// checkpointed, never part of a result).
    pub(crate) stale_events: u64,
    /// Most bytes the cell grid held since construction (records and
    /// map; every regrid and record growth counts; diagnostic for the
    /// benchmark's memory row, not checkpointed, never part of a result).
    peak_grid_bytes: usize,
    pos_buf: Vec<[f64; 2]>,
    vel_buf: Vec<[f64; 2]>,
    /// Scratch of the neighbour scans (9 records' capacity + 2 ids; not state).
    gather_buf: Vec<u32>,
    /// Progress display only (not state, never part of a result): the
    /// collision count at which the whole run ends when it is made of
    /// several calls ([`Engine::set_progress_total`]) …
    progress_total: Option<u64>,
    /// … and what the plain progress lines carry from call to call.
    progress_carry: Option<progress::Carry>,
}

impl Engine {
    /// A validated configuration → initial state (random sequential
    /// addition, or a melted lattice start at high density; Maxwellian
    /// velocities at T_0 from stream `InitialVelocities`) → engine at t = 0.
    ///
    /// # Errors
    /// [`MdError::Placement`] when N disks cannot be placed (the
    /// configuration is valid by construction).
    pub fn new(cfg: &MdConfig) -> Result<Engine, MdError> {
        let pos = init::positions(cfg)?;
        let vel = init::velocities(cfg, &pos);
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
            e.st.d[i].cx = cx;
            e.st.d[i].cy = cy;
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
        let (leaf_base, groups) = calendar::tree_layout(n);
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
            rec_of: Vec::new(),
            free_rec: 0,
            next_regrid: u64::MAX,
            sc: vec![Sched::EMPTY; n],
            leaf_base,
            nodes: vec![calendar::Group([u128::MAX; 4]); groups],
            reorder_at: 0,
            lookahead: n >= calendar::LOOKAHEAD_MIN_DISKS,
            sched: None,
            ke0: 0.0,
            stale_events: 0,
            peak_grid_bytes: 0,
            pos_buf: vec![[0.0; 2]; n],
            vel_buf: vec![[0.0; 2]; n],
            gather_buf: Vec::new(),
            progress_total: None,
            progress_carry: None,
        };
        e.set_grid(m);
        e
    }

    /// Show `collisions` as the total of the progress display of runs to
    /// a collision count: the end of the whole run when it is made of
    /// several [`Engine::run`] calls (periodic checkpoints). Display only.
    pub fn set_progress_total(&mut self, collisions: Option<u64>) {
        self.progress_total = collisions;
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

    /// Disk i (the top of the calendar) crosses into the next cell in
    /// direction `dir`: move its cell record slot, then scan only the three
    /// newly adjacent cells against its kept best event.
    fn process_cross(&mut self, i: usize, dir: usize, now: f64) {
        if self.lookahead && !self.periodic {
            self.prefetch_cross(i, dir);
        }
        // a tracked cell lies inside the grid, so its record index is
        // row-major without a check
        let m = self.m;
        // (the new cell in locals, written once: stores through the disk
        // record would make every later read of `self.st.d` reload it)
        let (sx, sy) = CROSS_STEP[dir];
        let (mut cx, mut cy) = (self.st.d[i].cx, self.st.d[i].cy);
        let old = (cy * m + cx) as usize;
        self.unlink_at(i, old);
        cx += sx;
        cy += sy;
        if self.periodic {
            self.st.advance(i, now);
            if let Geom::Box { side } = self.st.geom {
                let d = &mut self.st.d[i];
                wrap_axis(&mut cx, &mut d.x, m, side);
                wrap_axis(&mut cy, &mut d.y, m, side);
            }
        }
        let d = &mut self.st.d[i];
        (d.cx, d.cy) = (cx, cy);
        let c = (cy * m + cx) as usize;
        self.link_growing_at(i, c);
        if self.is_stale(i) {
            self.predict_full_leaf(i);
            self.update_tree_from_top(i);
            return;
        }
        let mut best = ((self.sc[i].ev_t.to_bits() as u128) << 64) | self.sc[i].ev_tie as u128;
        let mut pc = self.sc[i].ev_pc;
        let di = self.st.d[i];
        let cells = if self.interior(cx, cy) {
            // the cell ahead and its two neighbours across the direction
            // of motion, by fixed offsets (the cells of `newly_adjacent`):
            // one step (sx, sy) ahead, ±1 row (x step) or ±1 column (y step)
            // across
            let mi = m as isize;
            let (sx, sy) = (sx as isize, sy as isize);
            let a = c as isize + sx + sy * mi;
            let across = sx.abs() * mi + sy.abs();
            [(a - across) as usize, a as usize, (a + across) as usize]
        } else {
            newly_adjacent(cx, cy, dir).map(|(ncx, ncy)| self.neighbour_cell(ncx, ncy))
        };
        self.best_in(i, &di, &cells, &mut best, &mut pc);
        self.store_leaf(i, f64::from_bits((best >> 64) as u64), best as u64, pc);
        self.update_tree_from_top(i);
    }

    /// Prefetch what a crossing of disk i in direction `dir` reads after
    /// leaving its cell record (annulus): the record it enters, the three
    /// records that become adjacent, and the disk record of its pair
    /// event's partner (the staleness test).
    #[inline(always)]
    fn prefetch_cross(&self, i: usize, dir: usize) {
        let (sx, sy) = CROSS_STEP[dir];
        let (cx, cy) = (self.st.d[i].cx + sx, self.st.d[i].cy + sy);
        let rec = |c: usize| {
            self.cells
                .as_ptr()
                .wrapping_add(self.record(c) * self.stride)
        };
        calendar::prefetch(rec(self.neighbour_cell(cx, cy)));
        for (ncx, ncy) in newly_adjacent(cx, cy, dir) {
            calendar::prefetch(rec(self.neighbour_cell(ncx, ncy)));
        }
        let tie_word = self.sc[i].ev_tie;
        if state::tie_kind(tie_word) == KIND_PAIR && tie_word != u64::MAX {
            let partner = state::tie_partner(tie_word, self.st.d[i].id as usize);
            if let Some(&j) = self.st.inv.get(partner) {
                calendar::prefetch(self.st.d.as_ptr().wrapping_add(j as usize));
            }
        }
    }

    /// Process the next calendar entry that is due before `t_limit`
    /// (exclusive of samples). Returns the kind processed, `None` if the top
    /// event is later than `t_limit` or there is none.
    #[inline]
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "the negated test sends a NaN down the early-return branch"
    )]
    fn step(&mut self, t_limit: f64) -> Option<(u64, usize, usize)> {
        if self.st.events >= self.next_regrid {
            self.maybe_regrid();
        }
        if self.st.events >= self.reorder_at {
            self.reorder()
                .expect("re-linking the disks of a consistent state cannot fail");
        }
        let (te, kind, a, b, owner) = decode_key(self.top());
        if !(te <= t_limit) || te == f64::INFINITY {
            return None;
        }
        let w = self.st.inv[owner] as usize;
        let ahead = if self.lookahead {
            self.prefetch_path(w);
            let o = self.runner_up(w);
            calendar::prefetch(self.st.inv.as_ptr().wrapping_add(o));
            o
        } else {
            usize::MAX
        };
        let now = te.max(self.st.time);
        self.st.time = now;
        let done = match kind {
            KIND_PAIR => {
                if self.is_stale(w) {
                    self.stale_events += 1;
                    self.predict_full_leaf(w);
                    self.update_tree_from_top(w);
                    (u64::MAX, w, w)
                } else {
                    let (a, b) = (self.st.inv[a] as usize, self.st.inv[b] as usize);
                    let other = a ^ b ^ w;
                    if self.lookahead {
                        self.prefetch_path(other);
                    }
                    self.st.collide_pair(a, b, now);
                    self.predict_full_leaf(a);
                    self.predict_full_leaf(b);
                    // the owner's leaf was the top: its path changes to the root
                    self.update_tree_from_top(w);
                    self.update_tree(other);
                    self.st.events += 1;
                    (kind, a, b)
                }
            }
            KIND_INNER | KIND_OUTER => {
                self.st.collide_wall(w, kind, now);
                self.predict_full_leaf(w);
                self.update_tree_from_top(w);
                self.st.events += 1;
                (kind, w, w)
            }
            _ => {
                self.process_cross(w, b, now);
                self.st.events += 1;
                (kind, w, w)
            }
        };
        if self.lookahead
            && let Some(&j) = self.st.inv.get(ahead)
        {
            self.prefetch_disk(j as usize);
        }
        Some(done)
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
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "the negated test sends a NaN down the early-return branch"
    )]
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
                return Err(
                    crate::InvalidParameter::new(crate::Param::Cpp, c, "≥ 0 (finite)").into(),
                );
            }
            Stop::Time(t) if !(t.is_finite()) => {
                return Err(crate::InvalidParameter::new("stop time", t, "finite").into());
            }
            _ => {}
        }
        schedule.validate()?;
        // (for the phase shown by the progress lines)
        let warmup_collisions = schedule.warmup_cpp * self.st.n as f64;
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
        let mut progress = self.start_progress(stop);
        let audit = self.cfg.audit();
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
            if self.st.events & 0xffff == 0
                && let Some(p) = progress.as_mut()
            {
                let phase = if (self.st.collisions as f64) < warmup_collisions {
                    "warm-up"
                } else {
                    "measuring"
                };
                p.update(progress_position(stop, self), phase);
            }
        }
        if let Some(p) = progress {
            self.progress_carry = p.finish();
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
    /// another configuration.
    pub fn from_checkpoint(c: Checkpoint, cfg: &MdConfig) -> Result<Engine, MdError> {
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
            let (_, _, a, b, _) = decode_key(self.top());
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

    /// The progress display of a run to `stop` (see [`progress`]):
    /// positions count collisions, events or whole time units from the
    /// engine's start.
    fn start_progress(&mut self, stop: Stop) -> Option<progress::Progress> {
        let (total, unit) = match stop {
            Stop::CollisionsPerParticle(c) => {
                let end = (c * self.st.n as f64) as u64;
                (end.max(self.progress_total.unwrap_or(0)), "coll")
            }
            Stop::Events(n) => (n, "events"),
            Stop::Time(t) => (t as u64, "t"),
        };
        progress::Progress::start(
            self.cfg.progress(),
            progress_position(stop, self),
            total,
            unit,
            self.progress_carry.take(),
        )
    }

    /// Bytes held per disk by the engine (state, events, calendar, cell
    /// links, sample buffers), and bytes of the cell grid (records, and
    /// the cell → record map of a pooled grid).
    pub fn memory_bytes(&self) -> (f64, usize) {
        let per_disk = std::mem::size_of::<state::Disk>() // x y vx vy t t_last count id cell
            + std::mem::size_of::<Sched>() // events, slot
            + 4 // inv
            + 16 * 2; // view buffers
        let tree = std::mem::size_of_val(self.nodes.as_slice());
        (
            (per_disk * self.st.n + tree) as f64 / self.st.n as f64,
            self.grid_bytes(),
        )
    }

    /// Bytes of the cell grid now: records and the cell → record map.
    fn grid_bytes(&self) -> usize {
        (self.cells.len() + self.rec_of.len()) * 4
    }

    /// The most bytes the cell grid has held since the engine was built
    /// (the grid changes as a state evolves: the regrids of the cost model,
    /// record growth), as [`Self::memory_bytes`] counts them now.
    pub fn peak_grid_bytes(&self) -> usize {
        self.peak_grid_bytes.max(self.grid_bytes())
    }
}

/// Cell step of a crossing in direction `dir` (0: +x, 1: −x, 2: +y, 3: −y).
const CROSS_STEP: [(i32, i32); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];

/// The three cells that become adjacent when a disk enters cell
/// (cx, cy) by a crossing in direction `dir`: the row beyond it, in the
/// order k = −1, 0, 1 across the step.
#[inline(always)]
fn newly_adjacent(cx: i32, cy: i32, dir: usize) -> [(i32, i32); 3] {
    [-1, 0, 1].map(|k| match dir {
        0 => (cx + 1, cy + k),
        1 => (cx - 1, cy + k),
        2 => (cx + k, cy + 1),
        _ => (cx + k, cy - 1),
    })
}

/// A cell index `c` that left the periodic box of `m` cells and side `L`
/// by one cell comes back by one period, and the stored coordinate `x`
/// with it (`c ≥ m`: c − m, x − L; `c < 0`: c + m, x + L).
#[inline(always)]
fn wrap_axis(c: &mut i32, x: &mut f64, m: i32, side: f64) {
    if *c >= m {
        *c -= m;
        *x -= side;
    } else if *c < 0 {
        *c += m;
        *x += side;
    }
}

/// Where a run to `stop` is, in the unit of [`start_progress`].
fn progress_position(stop: Stop, e: &Engine) -> u64 {
    match stop {
        Stop::CollisionsPerParticle(_) => e.st.collisions,
        Stop::Events(_) => e.st.events,
        Stop::Time(_) => e.st.time as u64,
    }
}
