//! The cell grid of the engine: square cells of side s ≥ 1 (+10⁻⁶), each
//! one fixed record `[count, members…]` of u32; membership, the 9-cell
//! block of a disk, the candidate gather, the storage order, and the
//! annulus regrid from [`grid::CostModel`] every
//! [`REGRID_EVENTS_PER_DISK`] N events. See the engine's module doc.
use super::*;

/// Events per disk between two refreshes of the storage order (a disk
/// moves about a diameter in that time at ν ≈ 0.45).
pub(super) const REORDER_EVENTS_PER_DISK: u64 = 32;

/// A grid with more than this many cells per disk keeps a pool of N + 1
/// records (only occupied cells hold one, through a 4-byte map per cell)
/// instead of one record per cell: e.g. the annulus at Ω = 5, N = 3000
/// on cells 1.15 diameters wide over its bounding square (12 cells per
/// disk, 20-byte records: grid 246 → 69 bytes per disk, `validate bench
/// md`). Denser grids keep one
/// record per cell (no indirection in the scans of the dense box). The
/// layout never changes a result (the scans' result does not depend on
/// where a record lives or on slot order).
pub(crate) const POOL_CELLS_PER_DISK: usize = 4;

/// A grid whose one record per cell would hold more than this many bytes
/// per disk is pooled too, where the pool is smaller: the share of issue
/// 27's budget of 250 bytes per disk left beside the 153 of the per-disk
/// records and the calendar. Between 2.7 and 4 cells per disk one record
/// per cell costs more: e.g. the Ω = 4, N = 5267 annulus once its grid
/// coarsens to cells 1.31 wide (3.4 cells per disk, 36-byte records: 123
/// bytes per disk, 276 in all, found by a one-round `validate bench md`;
/// pooled 50).
pub(crate) const GRID_BYTES_PER_DISK: usize = 96;

/// Events per disk between two evaluations of the annulus grid's cost
/// model ([`grid::CostModel`]); at absolute event counts, checkpointed, so
/// a resumed run regrids at the same events as the uninterrupted one.
pub(super) const REGRID_EVENTS_PER_DISK: u64 = 32;

impl Engine {
    /// Lay a grid of `m` cells a side (no disk linked; records of the
    /// smallest capacity, see [`Self::fit_records`]).
    pub(super) fn set_grid(&mut self, m: i32) {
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
    /// model of `grid`).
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
    pub(super) fn fit_records(&mut self) -> Result<(), &'static str> {
        let oler = self.oler_slots();
        let cells = (self.m as usize) * (self.m as usize);
        let cap = if oler <= 12 {
            oler
        } else {
            let mut occ = vec![0u32; cells];
            for d in &self.st.d {
                let c = self
                    .cell_index(d.cx, d.cy)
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
    pub(super) fn oler_slots(&self) -> usize {
        grid::cell_capacity(self.s).div_ceil(4) * 4
    }

    /// Records of `cap` member slots, all empty. One per cell, plus one at
    /// the end (the always-empty neighbour of edge cells in the annulus);
    /// or, on a grid of more than [`POOL_CELLS_PER_DISK`] cells per disk
    /// or one whose records would exceed [`GRID_BYTES_PER_DISK`] (if the
    /// pool is smaller), a pool: record 0 always empty (every empty cell
    /// and the outside map to it), records 1..=N free, linked through
    /// their first member slot.
    pub(super) fn resize_records(&mut self, cap: usize) {
        let cells = (self.m as usize) * (self.m as usize) + 1;
        let n = self.st.n;
        self.stride = cap + 1;
        self.cells.clear();
        self.rec_of.clear();
        self.free_rec = 0;
        // bytes of one record per cell, and of the pool with its map
        let per_cell = 4 * cells * self.stride;
        let pool = 4 * ((n + 1) * self.stride + cells);
        let heavy = per_cell > GRID_BYTES_PER_DISK * n && pool < per_cell;
        if cells - 1 > POOL_CELLS_PER_DISK * n || heavy {
            self.cells.resize((n + 1) * self.stride, 0);
            self.rec_of.resize(cells, 0);
            for r in (1..=n).rev() {
                self.cells[r * self.stride + 1] = self.free_rec;
                self.free_rec = r as u32;
            }
        } else {
            self.cells.resize(cells * self.stride, 0);
        }
        self.peak_grid_bytes = self.peak_grid_bytes();
        self.gather_buf.resize(9 * cap + 2, 0);
    }

    /// Whether the records are a pool (see [`Self::resize_records`]).
    #[inline(always)]
    pub(super) fn pooled(&self) -> bool {
        !self.rec_of.is_empty()
    }

    /// Record of cell index `c` (as [`Self::neighbour_cell`] gives it):
    /// itself, or its pooled record (0 if the cell is empty). The test is
    /// the same for the whole grid, so it is always predicted.
    #[inline(always)]
    pub(super) fn record(&self, c: usize) -> usize {
        if self.pooled() {
            self.rec_of[c] as usize
        } else {
            c
        }
    }

    /// A cell is full: widen every record by half (up to the Oler bound)
    /// and re-link every disk in its tracked cell (storage order and
    /// results unchanged: a scan's result does not depend on slot order).
    pub(super) fn grow_records(&mut self) -> Result<(), &'static str> {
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
    #[cfg(test)]
    pub(super) fn link_growing(&mut self, i: usize) {
        let c = self
            .cell_index(self.st.d[i].cx, self.st.d[i].cy)
            .expect("disk inside the grid");
        self.link_growing_at(i, c);
    }

    /// [`Self::link_growing`] into record `c` (disk i's tracked cell).
    #[inline(always)]
    pub(super) fn link_growing_at(&mut self, i: usize, c: usize) {
        if self.link_at(i, c).is_err() {
            self.grow_records()
                .expect("non-overlapping disks fit their cells (Oler bound)");
        }
    }

    /// Evaluate the grid's cost model on the current state and move to a
    /// cheaper grid if it gains at least [`grid::REGRID_GAIN`] (annulus
    /// only: there the grid never changes the physical event sequence;
    /// see [`grid`]). Every disk is then re-assigned to the cell of its
    /// current position and fully re-predicted over the new neighbourhood.
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "the negated test sends a NaN down the early-return branch"
    )]
    pub(super) fn maybe_regrid(&mut self) {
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
    pub(super) fn regrid(&mut self, m: i32) {
        self.set_grid(m);
        let now = self.st.time;
        for i in 0..self.st.n {
            let p = self.st.position_at(i, now);
            let (cx, cy) = self.cell_of(p[0], p[1]);
            self.st.d[i].cx = cx;
            self.st.d[i].cy = cy;
        }
        self.reorder()
            .expect("non-overlapping disks fit their cells (Oler bound)");
        for i in 0..self.st.n {
            self.predict_full_leaf(i);
        }
        self.build_tree();
    }

    // ---------------------------------------------------------------- cells

    pub(super) fn cell_of(&self, x: f64, y: f64) -> (i32, i32) {
        let f = |c: f64| {
            (((c - self.origin) / self.s).floor() as i64).clamp(0, self.m as i64 - 1) as i32
        };
        (f(x), f(y))
    }

    #[inline]
    pub(super) fn cell_index(&self, cx: i32, cy: i32) -> Option<usize> {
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
    pub(super) fn members(&self, c: usize) -> &[u32] {
        let base = self.record(c) * self.stride;
        let count = self.cells[base] as usize;
        &self.cells[base + 1..base + 1 + count]
    }

    /// Add disk i to the record of its cell (cx, cy). Fails if the cell is
    /// full: never for cells of side < 2 (their records hold the Oler bound
    /// [`grid::cell_capacity`]; a corrupt checkpoint can violate it), and
    /// for wider cells when the records must grow ([`Self::grow_records`]).
    #[inline]
    pub(super) fn link(&mut self, i: usize) -> Result<(), &'static str> {
        let c = self
            .cell_index(self.st.d[i].cx, self.st.d[i].cy)
            .ok_or("disk outside the cell grid")?;
        self.link_at(i, c)
    }

    /// [`Self::link`] into record `c` (the index of disk i's tracked cell).
    #[inline(always)]
    pub(super) fn link_at(&mut self, i: usize, c: usize) -> Result<(), &'static str> {
        let r = if self.pooled() {
            match self.rec_of[c] {
                0 => {
                    // an empty cell takes the first free record (there are
                    // N: at most N cells are occupied)
                    let r = self.free_rec;
                    assert!(r != 0, "a free record for every occupied cell");
                    self.free_rec = self.cells[r as usize * self.stride + 1];
                    self.rec_of[c] = r;
                    r as usize
                }
                r => r as usize,
            }
        } else {
            c
        };
        let base = r * self.stride;
        let count = self.cells[base] as usize;
        if count + 1 >= self.stride {
            return Err("more disks in one cell than can fit without overlap");
        }
        self.cells[base + 1 + count] = i as u32;
        self.cells[base] = (count + 1) as u32;
        self.sc[i].slot = count as u8;
        Ok(())
    }

    /// Remove disk i from its cell record `c` (the index of its tracked
    /// cell; the last member takes its place). A small system reads disk
    /// i's place from its stored slot and rewrites the moved disk's; a
    /// large one (`lookahead`) finds it by scanning the record, which the
    /// removal reads anyway, instead of rewriting the slot in the moved
    /// disk's schedule record (a cache line of its own: a miss per
    /// crossing when the arrays outgrow the cache).
    #[inline(always)]
    pub(super) fn unlink_at(&mut self, i: usize, c: usize) {
        let r = self.record(c);
        let base = r * self.stride;
        let last = self.cells[base] as usize - 1;
        if self.lookahead {
            let rec = &mut self.cells[base + 1..base + 2 + last];
            let k = rec
                .iter()
                .position(|&x| x == i as u32)
                .expect("disk linked in its cell");
            rec[k] = rec[last];
        } else {
            let moved = self.cells[base + 1 + last];
            let k = self.sc[i].slot as usize;
            self.cells[base + 1 + k] = moved;
            self.sc[moved as usize].slot = k as u8;
        }
        self.cells[base] = last as u32;
        if last == 0 && self.pooled() {
            // the emptied cell gives its record back
            self.cells[base + 1] = self.free_rec;
            self.free_rec = r as u32;
            self.rec_of[c] = 0;
        }
    }

    // ---------------------------------------------------------- prediction

    /// Record index of cell (cx, cy), with neighbours one cell outside the
    /// grid wrapped (periodic box) or sent to the always-empty record
    /// [`Self::empty_cell`] (annulus). Branch-free (selects only), for the
    /// neighbour scans.
    #[inline(always)]
    pub(super) fn neighbour_cell(&self, cx: i32, cy: i32) -> usize {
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
    pub(super) fn needs_wrap(&self, cx: i32, cy: i32) -> bool {
        self.periodic && !self.interior(cx, cy)
    }

    /// Whether all 8 neighbours of cell (cx, cy) lie inside the grid (every
    /// cell but the outer frame).
    #[inline(always)]
    pub(super) fn interior(&self, cx: i32, cy: i32) -> bool {
        cx >= 1 && cy >= 1 && cx < self.m - 1 && cy < self.m - 1
    }

    /// Record indices of the 3 × 3 cells centred on (cx, cy), as
    /// [`Self::neighbour_cell`] gives them: by fixed offsets for an
    /// interior cell, through [`Self::neighbour_cell`] on the frame.
    #[inline(always)]
    pub(super) fn block(&self, cx: i32, cy: i32) -> [usize; 9] {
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
    pub(super) fn empty_cell(&self) -> usize {
        (self.m as usize) * (self.m as usize)
    }

    /// [`Records::gather`] over this engine's records.
    #[cfg(test)]
    pub(super) fn gather(&self, cells: &[usize], buf: &mut [u32], pad: usize) -> usize {
        let records = Records {
            cells: &self.cells,
            rec_of: &self.rec_of,
            stride: self.stride,
        };
        records.gather(cells, buf, pad)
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
                self.st.d[k].cy as i64 * m + self.st.d[k].cx as i64,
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
        // (fitting the records empties them)
        self.fit_records()?;
        for i in 0..n {
            self.link(i)?;
        }
        for i in 0..n {
            self.set_leaf(i, self.leaf_key(i));
        }
        self.build_tree();
        self.reorder_at = self.st.events + REORDER_EVENTS_PER_DISK * n as u64;
        Ok(())
    }
}

/// The cell records of an engine, borrowed apart from its other fields
/// (so that a scan gathers into [`Engine::gather_buf`] without moving the
/// list out of the engine and back): the record slots, the cell → record
/// map of a pooled grid (empty: one record per cell), and the stride.
#[derive(Clone, Copy)]
pub(super) struct Records<'a> {
    pub(super) cells: &'a [u32],
    pub(super) rec_of: &'a [u32],
    pub(super) stride: usize,
}

impl Records<'_> {
    /// Record of cell index `c` (as [`Engine::record`]).
    #[inline(always)]
    fn record(&self, c: usize) -> usize {
        if self.rec_of.is_empty() {
            c
        } else {
            self.rec_of[c] as usize
        }
    }

    /// Copy the members of `cells` into `buf` (each record's full capacity
    /// is copied and the write position advances by its count, so there is
    /// no branch on the occupancy), append disk `pad` once (so the list
    /// splits into pairs) and return how many members were gathered.
    #[inline(always)]
    pub(super) fn gather(&self, cells: &[usize], buf: &mut [u32], pad: usize) -> usize {
        // the padded capacity is 4 for cell sides below √2, 8 or 12
        // below 2, else fitted to the occupancy. Each width a state
        // spends its time on has its own fixed-width copy loop (one
        // record per cell or pooled), so the dense box pays nothing for
        // the pool: 4, 8 and 12 in both layouts (the Ω = 5, N = 3000
        // paper state passes through pools of 12 and 8 slots as its
        // cluster forms), and 16 one per cell (the large dilute quench
        // annuli, cells ≈ 8 wide). The generic loop cost those 9–10 %.
        match (self.stride - 1, !self.rec_of.is_empty()) {
            (4, false) => self.gather_cap::<4, 5, false>(cells, buf, pad),
            (8, false) => self.gather_cap::<8, 9, false>(cells, buf, pad),
            (12, false) => self.gather_cap::<12, 13, false>(cells, buf, pad),
            (4, true) => self.gather_cap::<4, 5, true>(cells, buf, pad),
            (8, true) => self.gather_cap::<8, 9, true>(cells, buf, pad),
            (12, true) => self.gather_cap::<12, 13, true>(cells, buf, pad),
            (16, false) => self.gather_cap::<16, 17, false>(cells, buf, pad),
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
    pub(super) fn gather_any(&self, cells: &[usize], buf: &mut [u32], pad: usize) -> usize {
        let cap = self.stride - 1;
        assert!(cells.len() <= 9 && 9 * cap < buf.len() && cap.is_multiple_of(4));
        let mut len = 0usize;
        for &c in cells {
            let base = self.record(c) * self.stride;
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

    /// [`Self::gather`] for records of `CAP` member slots (`STRIDE` =
    /// CAP + 1 slots with the count), pooled
    /// (`POOL`, see [`Engine::resize_records`]) or one per cell.
    #[inline(always)]
    pub(super) fn gather_cap<const CAP: usize, const STRIDE: usize, const POOL: bool>(
        &self,
        cells: &[usize],
        buf: &mut [u32],
        pad: usize,
    ) -> usize {
        const { assert!(STRIDE == CAP + 1) };
        assert!(cells.len() <= 9 && 9 * CAP < buf.len() && self.stride == STRIDE);
        // the records as fixed arrays: one bounds check per record
        let (records, _) = self.cells.as_chunks::<STRIDE>();
        let mut len = 0usize;
        for &c in cells {
            let r = if POOL { self.rec_of[c] as usize } else { c };
            let rec = &records[r];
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
}
