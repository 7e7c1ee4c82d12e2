//! The event calendar: per-disk schedule records, the u128 event key whose
//! integer order is the total event order, and the tournament tree of 2N
//! nodes over the disks (O(log N) per update with early exit).
use super::*;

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
    pub(super) const EMPTY: Sched = Sched {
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
pub(super) fn calendar_key(t: f64, tie_word: u64, owner: usize) -> u128 {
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
pub(super) fn decode_key(key: u128) -> (f64, u64, usize, usize, usize) {
    let t = f64::from_bits((key >> 64) as u64);
    let low = key as u64;
    let kind = low >> 62;
    let a = ((low >> 32) & 0x3fff_ffff) as usize;
    let b = ((low >> 2) & 0x3fff_ffff) as usize;
    let owner = if low & 1 == 1 { b } else { a };
    (t, kind, a, b, owner)
}

impl Engine {
    /// Store disk i's best disk/wall event (time, tie key, partner counter),
    /// predict its next cell crossing, and update its calendar key.
    #[inline]
    pub(super) fn store_prediction(&mut self, i: usize, t: f64, tie_key: u64, partner_count: u32) {
        self.store_leaf(i, t, tie_key, partner_count);
        self.update_tree(i);
    }

    /// [`Self::store_prediction`] without replaying the tree above the leaf.
    #[inline]
    pub(super) fn store_leaf(&mut self, i: usize, t: f64, tie_key: u64, partner_count: u32) {
        self.sc[i].ev_t = t;
        self.sc[i].ev_tie = tie_key;
        self.sc[i].ev_pc = partner_count;
        self.predict_cross(i);
        self.nodes[self.leaf_base + i] = self.leaf_key(i);
    }

    /// Disk i's disk/wall event is a pair event whose partner changed
    /// velocity since the prediction (its counter moved on).
    #[inline]
    pub(super) fn is_stale(&self, i: usize) -> bool {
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
    pub(super) fn leaf_key(&self, i: usize) -> u128 {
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
    pub(super) fn update_tree(&mut self, i: usize) {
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

    /// Time of the next calendar entry (∞ if none).
    pub fn next_event_time(&self) -> f64 {
        decode_key(self.nodes[1]).0
    }
}
