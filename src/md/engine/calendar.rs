//! The event calendar: per-disk schedule records, the u128 event key whose
//! integer order is the total event order, and the 4-ary tournament tree
//! over the disks (≈ 4N/3 nodes, O(log₄ N) cache lines per update with
//! early exit).
use super::*;

/// Per-disk scheduling state in one 32-byte record (two per cache line):
/// the earliest disk/wall event with the partner's counter, the next
/// crossing, and the disk's slot in its cell record (not kept up to date
/// in a large system, which finds a disk in its record by a scan; the
/// cell itself is in the disk's dynamical record, [`Disk::cx`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct Sched {
    /// Time of the earliest disk/wall event.
    pub ev_t: f64,
    /// Its tie word (u64::MAX: none).
    pub ev_tie: u64,
    /// Time of the next cell crossing (+∞: none).
    pub cr_t: f64,
    /// Partner's event counter when the pair event was predicted.
    pub ev_pc: u32,
    /// Position in the cell record (small systems only).
    pub slot: u8,
    /// Direction of the next crossing (0: +x, 1: −x, 2: +y, 3: −y); its tie
    /// word is [`Sched::cr_tie`].
    pub cr_dir: u8,
}

impl Sched {
    pub(super) const EMPTY: Sched = Sched {
        ev_t: f64::INFINITY,
        ev_tie: u64::MAX,
        cr_t: f64::INFINITY,
        ev_pc: 0,
        slot: 0,
        cr_dir: 0,
    };

    /// Tie word of the next crossing of disk `id` (u64::MAX: none, i.e.
    /// `cr_t` = +∞; a finite crossing time is always finite, t + Δt with
    /// both finite).
    #[inline(always)]
    pub(crate) fn cr_tie(&self, id: usize) -> u64 {
        std::hint::select_unpredictable(
            self.cr_t == f64::INFINITY,
            u64::MAX,
            state::tie(KIND_CROSS, id, self.cr_dir as usize),
        )
    }

    /// Calendar key of disk `id` with this record: the earlier of its
    /// crossing and its disk/wall event.
    #[inline(always)]
    pub(super) fn key(&self, id: usize) -> u128 {
        // the key order is the event order (time, tie word), so the earlier
        // event is the smaller key; no branch on which one it is
        let cross = calendar_key(self.cr_t, self.cr_tie(id), id);
        let event = calendar_key(self.ev_t, self.ev_tie, id);
        std::hint::select_unpredictable(cross < event, cross, event)
    }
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
    let (_, b) = state::tie_ids(tie_word);
    // the tie word is kind << 60 | a << 30 | b (30-bit fields), so shifted
    // by 2 it is bits 63..2 above: kind << 62 | a << 32 | b << 2 (for any
    // word: the shift drops the same kind bits the layout has no room for)
    let low = (tie_word << 2) | u64::from(kind == KIND_PAIR && owner == b);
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

/// Ask the CPU to bring the cache line holding `p` into L1 (a hint: it
/// never faults and changes no result). Used where the engine knows the
/// addresses of an event's data well before it reads them, so that the
/// cache misses of a large system (N ≳ 20 000: the arrays outgrow the
/// L2 cache) overlap instead of following one another.
#[inline(always)]
pub(super) fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    #[allow(unused_unsafe)]
    // SAFETY: a prefetch instruction never faults, whatever the address,
    // and changes no architectural state.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p.cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// Calendar nodes below this index are not prefetched (the top of the
/// tree, 16 KiB, stays in the L1/L2 cache).
const PREFETCH_NODES_FROM: usize = 1024;

/// Four sibling nodes of the calendar tree: one 64-byte cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(super) struct Group(pub(super) [u128; 4]);

/// Node index of the root of the calendar tree (slot 3 of group 0; slots
/// 0–2 are padding).
pub(super) const ROOT: usize = 3;

/// Parent of node `s` > [`ROOT`] in the 4-ary calendar tree: node s is
/// slot s & 3 of group s >> 2, and the children of internal node s fill
/// group s − 2 (node indices 4s − 8 … 4s − 5), so a node is the min of
/// one cache line.
#[inline(always)]
pub(super) const fn parent(s: usize) -> usize {
    (s >> 2) + 2
}

/// Layout of the calendar tree over `n` disks: (index of leaf 0, number
/// of groups). Every internal node has four children, so the L leaves
/// number 3I + 1 for I internal nodes: L is n rounded up to 1 mod 3 (at
/// most 2 padding leaves, `u128::MAX`), the I internal nodes are 3 …
/// I + 2, the leaves I + 3 … 4I + 3, in I + 1 groups (64 (I + 1) ≈ 21 n
/// bytes; the binary tree of 2n u128 nodes held 32 n).
pub(super) const fn tree_layout(n: usize) -> (usize, usize) {
    let internal = n.saturating_sub(1).div_ceil(3);
    (internal + ROOT, internal + 1)
}

/// Systems from this size on prefetch (their calendar paths, the likely
/// next event's data ([`Engine::runner_up`]), a crossing's records) and
/// find a disk in its cell record by a scan: below it the arrays stay in
/// the L2 cache, and the prefetches and the scan would only add
/// instructions (2–5 % slower on the paper's annulus cases, measured).
pub(super) const LOOKAHEAD_MIN_DISKS: usize = 16_384;

impl Engine {
    /// External id owning the probable next event once disk i's (the
    /// top of the calendar) is processed: the least key among the
    /// siblings of i's path to the root in the cached top of the tree
    /// (nodes below [`PREFETCH_NODES_FROM`]). It is the true runner-up
    /// unless that one sits near i's leaf (probability ≈ 1000/N) or
    /// the event processed now makes an earlier one; a wrong guess only
    /// costs a useless prefetch.
    #[inline(always)]
    pub(super) fn runner_up(&self, i: usize) -> usize {
        let mut p = self.leaf_base + i;
        while p >= PREFETCH_NODES_FROM {
            p = parent(p);
        }
        let mut best = u128::MAX;
        while p > ROOT {
            // the siblings of p: its group but p itself (which holds the
            // key of disk i, the top)
            let g = &self.nodes[p >> 2].0;
            for (k, &key) in g.iter().enumerate() {
                let other = std::hint::select_unpredictable(k == p & 3, u128::MAX, key);
                best = best.min(other);
            }
            p = parent(p);
        }
        decode_key(best).4
    }

    /// Prefetch disk j's records (schedule, dynamics) and its calendar
    /// path: the head of the chain of misses of j's next event.
    #[inline(always)]
    pub(super) fn prefetch_disk(&self, j: usize) {
        prefetch(self.sc.as_ptr().wrapping_add(j));
        prefetch(self.st.d.as_ptr().wrapping_add(j));
        self.prefetch_path(j);
    }

    /// Prefetch the calendar nodes on the path from disk i's leaf up to
    /// [`PREFETCH_NODES_FROM`], which [`Self::update_tree`] reads and
    /// writes at the end of the event.
    #[inline(always)]
    pub(super) fn prefetch_path(&self, i: usize) {
        let mut p = self.leaf_base + i;
        while p >= PREFETCH_NODES_FROM {
            // the group of p: the children its parent's update reads
            prefetch(self.nodes.as_ptr().wrapping_add(p >> 2));
            p = parent(p);
        }
    }

    /// Store disk i's best disk/wall event (time, tie key, partner counter),
    /// predict its next cell crossing, and update its leaf (not the tree
    /// above it). Inlined into its two callers (a crossing, a full
    /// prediction): the call would cost more than the body saves.
    #[inline(always)]
    pub(super) fn store_leaf(&mut self, i: usize, t: f64, tie_key: u64, partner_count: u32) {
        let (cr_t, cr_dir) = self.next_cross(i);
        let id = self.st.d[i].id as usize;
        // the key from the values just written (no reload of the record)
        let s = &mut self.sc[i];
        (s.ev_t, s.ev_tie, s.ev_pc) = (t, tie_key, partner_count);
        (s.cr_t, s.cr_dir) = (cr_t, cr_dir);
        let key = s.key(id);
        self.set_leaf(i, key);
    }

    /// Disk i's disk/wall event is a pair event whose partner changed
    /// velocity since the prediction (its counter moved on).
    #[inline]
    pub(super) fn is_stale(&self, i: usize) -> bool {
        let k = self.sc[i].ev_tie;
        if state::tie_kind(k) != KIND_PAIR || k == u64::MAX {
            return false;
        }
        let partner = state::tie_partner(k, self.st.d[i].id as usize);
        self.st.d[self.st.inv[partner] as usize].count != self.sc[i].ev_pc
    }

    /// Calendar key of disk i: the earlier of its crossing and its
    /// disk/wall event ([`Sched::key`]).
    #[inline]
    pub(super) fn leaf_key(&self, i: usize) -> u128 {
        self.sc[i].key(self.st.d[i].id as usize)
    }

    // ------------------------------------------------------------- calendar

    /// The calendar's top: the least key (the next event).
    #[inline(always)]
    pub(super) fn top(&self) -> u128 {
        self.node(ROOT)
    }

    /// Node s of the calendar tree: slot s & 3 of group s >> 2.
    #[inline(always)]
    pub(super) fn node(&self, s: usize) -> u128 {
        self.nodes[s >> 2].0[s & 3]
    }

    /// [`Self::node`], to write.
    #[inline(always)]
    fn node_mut(&mut self, s: usize) -> &mut u128 {
        &mut self.nodes[s >> 2].0[s & 3]
    }

    /// Set disk i's leaf (not the tree above it).
    #[inline(always)]
    pub(super) fn set_leaf(&mut self, i: usize, key: u128) {
        *self.node_mut(self.leaf_base + i) = key;
    }

    /// Least key of group g (the children of node g + 2): one cache line,
    /// three u128 compares in two independent pairs.
    #[inline(always)]
    fn group_min(g: &Group) -> u128 {
        let [a, b, c, d] = g.0;
        a.min(b).min(c.min(d))
    }

    /// Every internal node from its children (leaves set), bottom up: the
    /// children of s lie above s.
    pub(crate) fn build_tree(&mut self) {
        for s in (ROOT..self.leaf_base).rev() {
            *self.node_mut(s) = Self::group_min(&self.nodes[s - 2]);
        }
    }

    /// Replay the matches above leaf i. Branch-light: a node is the `min`
    /// of its four children (one cache line, three u128 compares with
    /// conditional moves); the walk stops once a node is unchanged (its
    /// ancestors then are too).
    #[inline]
    pub(super) fn update_tree(&mut self, i: usize) {
        self.replay::<true>(i);
    }

    /// The walk of [`Self::update_tree`] (`EARLY_EXIT`) and of
    /// [`Self::update_tree_from_top`] (to the root). Node s is slot s & 3
    /// of group s >> 2, i.e. element s of the groups read as one array of
    /// u128 (a group is exactly four u128, no padding), at byte 16 s: the
    /// walk keeps that byte offset, so a node's address is no group and
    /// slot arithmetic, and the children of s's parent are the group at
    /// the offset rounded down to 64 bytes.
    #[inline(always)]
    fn replay<const EARLY_EXIT: bool>(&mut self, i: usize) {
        let len = 4 * self.nodes.len();
        let leaf = self.leaf_base + i;
        assert!(leaf < len);
        let base: *mut u8 = self.nodes.as_mut_ptr().cast();
        // byte offset of node s: 16 s (the walk keeps it in bytes: the
        // children of s's parent are the group at o & !63, the parent
        // (s >> 2) + 2 is at 16 (s >> 2) + 32 = (o >> 2 & !15) + 32)
        let mut o = 16 * leaf;
        while o > 16 * ROOT {
            let g = o & !63;
            o = ((o >> 2) & !15) + 32;
            // SAFETY: `Group` is `repr(C)` over `[u128; 4]` with size 64
            // (asserted at the end of this file), so the `nodes.len()`
            // groups are `len` contiguous, aligned u128 and `base` may
            // address them all (one exclusive borrow of `self.nodes` for
            // the whole walk; the buffer is 64-aligned, g a multiple of 64
            // and o of 16, so both reads are aligned). The first child s
            // satisfies s < len
            // (asserted above), so each later one does too (a parent is
            // smaller than its child); the group g / 64 = s >> 2 <
            // len / 4 = nodes.len() exists, and the parent (s >> 2) + 2 ≤
            // len / 4 + 1 < len (len ≥ 4: at least one group).
            unsafe {
                let [a, b, c, d] = (*base.add(g).cast::<Group>()).0;
                let w = a.min(b).min(c.min(d));
                let node = &mut *base.add(o).cast::<u128>();
                if EARLY_EXIT && *node == w {
                    break;
                }
                *node = w;
            }
        }
    }

    /// [`Self::update_tree`] for the leaf that held the calendar's top
    /// (the event being processed): every node on its path held that key,
    /// which no leaf holds any more (keys are unique: the owner bit tells
    /// the two leaves of a pair apart), so every node changes and the walk
    /// goes to the root without testing for an early exit.
    #[inline]
    pub(super) fn update_tree_from_top(&mut self, i: usize) {
        self.replay::<false>(i);
    }

    /// Time of the next calendar entry (∞ if none).
    pub fn next_event_time(&self) -> f64 {
        decode_key(self.top()).0
    }
}

// The per-disk records keep their sizes (memory per disk, issue 27).
const _: () = assert!(std::mem::size_of::<Sched>() == 32);
const _: () = assert!(std::mem::size_of::<Disk>() == 64);
const _: () = assert!(std::mem::size_of::<Group>() == 64);
