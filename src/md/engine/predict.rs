//! Event prediction: a disk's earliest pair or wall event from the
//! candidates of its cell block (two at a time through the SSE2 kernel)
//! and its next cell crossing.
use super::*;

impl Engine {
    /// Best partner of disk i among the members of `cells`, against the
    /// running best: [`cells::Records::gather`] into the engine's scratch
    /// list, then [`Self::scan`] with the minimum image only where
    /// [`Self::needs_wrap`].
    #[inline(always)]
    pub(super) fn best_in(
        &mut self,
        i: usize,
        di: &Disk,
        cells: &[usize],
        best: &mut u128,
        pc: &mut u32,
    ) {
        // (the records and the scratch list are disjoint fields: no move
        // of the list out of the engine and back)
        let records = cells::Records {
            cells: &self.cells,
            rec_of: &self.rec_of,
            stride: self.stride,
        };
        let len = records.gather(cells, &mut self.gather_buf, i);
        let buf = &self.gather_buf;
        let before = *best;
        if self.needs_wrap(di.cx, di.cy) {
            self.scan::<true>(i, di, buf, len, best);
        } else {
            self.scan::<false>(i, di, buf, len, best);
        }
        if *best != before {
            // a candidate won: its counter, read once here rather than
            // selected per candidate
            let partner = state::tie_partner(*best as u64, di.id as usize);
            *pc = self.st.d[self.st.inv[partner] as usize].count;
        }
    }

    /// Best partner of disk i among the gathered disks (`cand[..len]`,
    /// with `cand[len]` = i as padding), against the running best key
    /// (the caller reads the winner's counter). The result is the minimum
    /// in the total order (t, tie word), kept as one u128 key (t ≥ 0, so
    /// its bits order like the value), so it does not depend on the order
    /// of the candidates; neither the kernel ([`kernel::pair_times_x2`])
    /// nor the running minimum ([`kernel::min_key`]) has a data-dependent
    /// branch.
    #[inline(always)]
    pub(super) fn scan<const WRAP: bool>(
        &self,
        i: usize,
        di: &Disk,
        cand: &[u32],
        len: usize,
        best: &mut u128,
    ) {
        let side = self.st.wrap_side();
        let mut consider = |j: usize, t: f64| {
            let dj = &self.st.d[j];
            let lo = di.id.min(dj.id);
            let hi = di.id.max(dj.id);
            let key =
                ((t.to_bits() as u128) << 64) | tie(KIND_PAIR, lo as usize, hi as usize) as u128;
            // conditional moves, no branch: whether the candidate is the
            // padding (odd lists; most scans of a dilute region are short)
            // and whether it beats the running best are coin flips, and
            // LLVM makes both jumps unless kept from it (`kernel::min_key`)
            *best = kernel::min_key(*best, kernel::key_unless(j == i, key));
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

    /// Next cell crossing of disk i from its stored state: (time, +∞ for
    /// none; direction), as [`Sched::cr_t`] and [`Sched::cr_dir`] hold it.
    #[inline(always)]
    pub(super) fn next_cross(&self, i: usize) -> (f64, u8) {
        use std::hint::select_unpredictable as pick;
        let d = &self.st.d[i];
        let (cx, cy) = (d.cx, d.cy);
        // both axes' `geometry::cell_exit` at once; conditional moves only:
        // the direction of a disk is a coin flip
        let (tx, ty, upx, upy) = kernel::cell_exits_x2(d, self.origin, self.s);
        let x_first = tx <= ty;
        let dt = pick(x_first, tx, ty);
        let dir = pick(x_first, pick(upx, 0usize, 1), pick(upy, 2usize, 3));
        let (nx, ny) = (cx + CROSS_STEP[dir].0, cy + CROSS_STEP[dir].1);
        // no crossing: the next cell lies outside the annulus' grid (the
        // periodic box wraps), or the disk is at rest on that axis pair
        // (dt ∈ [0, ∞]: an exit time is never negative or NaN)
        let (mu, outside_x, outside_y) = (self.m as u32, nx as u32, ny as u32);
        let outside = !self.periodic && (outside_x >= mu || outside_y >= mu);
        let none = outside || dt == f64::INFINITY;
        (pick(none, f64::INFINITY, d.t + dt), dir as u8)
    }

    /// Full re-prediction of disk i: walls, all pairs in the 3×3 cells,
    /// crossing; calendar updated.
    pub(super) fn predict_full(&mut self, i: usize) {
        self.predict_full_leaf(i);
        self.update_tree(i);
    }

    /// [`Self::predict_full`] without replaying the tree: after a pair
    /// collision both leaves are written first and the two walks share the
    /// upper part of their paths (the second stops where the first already
    /// left a node that is the min of its children).
    pub(super) fn predict_full_leaf(&mut self, i: usize) {
        let di = self.st.d[i];
        let cells = self.block(di.cx, di.cy);
        // (t = ∞, no event): the greatest key of any event
        let mut best = (f64::INFINITY.to_bits() as u128) << 64 | u64::MAX as u128;
        let mut pc = 0u32;
        self.best_in(i, &di, &cells, &mut best, &mut pc);
        if !self.periodic {
            // the wall event after the pairs: the minimum does not depend
            // on the order, and so the scan's running minimum does not
            // wait for the wall's square roots and division (the dense
            // paper annuli 4–8 % faster, VALIDATION.md)
            let (bt, bk) = self.st.wall_event(i);
            let wall = ((bt.to_bits() as u128) << 64) | bk as u128;
            let wall_wins = wall < best;
            best = kernel::min_key(best, wall);
            pc = std::hint::select_unpredictable(wall_wins, 0, pc);
        }
        self.store_leaf(i, f64::from_bits((best >> 64) as u64), best as u64, pc);
    }
}
