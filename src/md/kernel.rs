//! The neighbour-scan kernel: two disk–disk contact times at once; and a
//! disk's two cell-exit times at once.
//!
//! [`pair_times_x2`] is [`crate::md::state::State::pair_time`] for two
//! partners q₀, q₁ of one disk p, evaluated in the two lanes of one SSE2
//! register (x86-64 baseline, so no run-time feature test): the same IEEE
//! operations in the same order (no fused multiply-add), so each lane is
//! bitwise equal to the scalar kernel. The case analysis of
//! [`crate::md::geometry::disk_disk_select`] is done with compare masks,
//! never with branches: LLVM turns the scalar selects back into
//! branches, and whether a neighbour approaches is a coin flip that the
//! branch predictor cannot learn (≈ 7 mispredictions per scan).
//!
//! ```text
//! t_r = max(t_p, t_q),   Δr = (r_p + v_p (t_r − t_p)) − (r_q + v_q (t_r − t_q))
//! Δr ← minimum image (periodic box: one conditional shift by ±L)
//! b = Δr·Δv,  c = |Δr|² − 1,  a = |Δv|²,  D = b² − a c
//! t = t_r + { ∞ if b ≥ 0;  0 if c ≤ 0;  ∞ if D ≤ 0;  c / (−b + √max(D, 0)) }
//! ```
//! Other targets use the scalar kernel.
//!
//! [`cell_exits_x2`] is the crossing prediction's
//! [`crate::md::geometry::cell_exit`] on both axes of one disk, in the
//! two lanes the same way (one division for both axes).
//!
//! [`min_key`] and [`key_unless`] are the scan's running minimum of u128
//! event keys as conditional moves that the compiler cannot turn back
//! into jumps (whether a candidate wins is a coin flip).
use crate::md::disk::Disk;

/// Contact times (absolute) of disk `p` with `q0` and with `q1`; `side` is
/// the periodic box side for the minimum image, or +∞ for no wrap. With
/// `WRAP = false` the minimum-image step is left out: the caller knows it
/// is a no-op (no partner across a periodic edge, |Δ| < L/2). Off x86-64
/// it is the scalar kernel twice.
#[inline(always)]
pub(crate) fn pair_times_x2<const WRAP: bool>(
    p: &Disk,
    q0: &Disk,
    q1: &Disk,
    side: f64,
) -> (f64, f64) {
    #[cfg(not(target_arch = "x86_64"))]
    return (pair_time(p, q0, side), pair_time(p, q1, side));
    // SAFETY: the intrinsics below only need SSE2, which every x86-64 CPU
    // has (it is part of the target's baseline); none touches memory.
    #[cfg(target_arch = "x86_64")]
    return unsafe {
        use std::arch::x86_64::*;
        // lane 0: q0, lane 1: q1 (`_mm_set_pd` takes the high lane first)
        let lanes = |a: f64, b: f64| _mm_set_pd(b, a);
        let qt = lanes(q0.t, q1.t);
        let pt = _mm_set1_pd(p.t);
        let tr = _mm_max_pd(pt, qt);
        let (dp, dq) = (_mm_sub_pd(tr, pt), _mm_sub_pd(tr, qt));
        let sep = |pc: f64, pv: f64, qc: __m128d, qv: __m128d| {
            let a = _mm_add_pd(_mm_set1_pd(pc), _mm_mul_pd(_mm_set1_pd(pv), dp));
            let b = _mm_add_pd(qc, _mm_mul_pd(qv, dq));
            _mm_sub_pd(a, b)
        };
        let (qvx, qvy) = (lanes(q0.vx, q1.vx), lanes(q0.vy, q1.vy));
        let dx = sep(p.x, p.vx, lanes(q0.x, q1.x), qvx);
        let dy = sep(p.y, p.vy, lanes(q0.y, q1.y), qvy);
        let select = |mask: __m128d, yes: __m128d, no: __m128d| {
            _mm_or_pd(_mm_and_pd(mask, yes), _mm_andnot_pd(mask, no))
        };
        let (l, h) = (_mm_set1_pd(side), _mm_set1_pd(0.5 * side));
        let wrap = |d: __m128d| {
            let d = select(_mm_cmpgt_pd(d, h), _mm_sub_pd(d, l), d);
            let mh = _mm_sub_pd(_mm_setzero_pd(), h);
            select(_mm_cmplt_pd(d, mh), _mm_add_pd(d, l), d)
        };
        let (dx, dy) = if WRAP { (wrap(dx), wrap(dy)) } else { (dx, dy) };
        let dvx = _mm_sub_pd(_mm_set1_pd(p.vx), qvx);
        let dvy = _mm_sub_pd(_mm_set1_pd(p.vy), qvy);
        let zero = _mm_setzero_pd();
        let one = _mm_set1_pd(1.0);
        let inf = _mm_set1_pd(f64::INFINITY);
        let b = _mm_add_pd(_mm_mul_pd(dx, dvx), _mm_mul_pd(dy, dvy));
        let c = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), one);
        let a = _mm_add_pd(_mm_mul_pd(dvx, dvx), _mm_mul_pd(dvy, dvy));
        let disc = _mm_sub_pd(_mm_mul_pd(b, b), _mm_mul_pd(a, c));
        let neg_b = _mm_xor_pd(b, _mm_set1_pd(-0.0));
        let t = _mm_div_pd(c, _mm_add_pd(neg_b, _mm_sqrt_pd(_mm_max_pd(disc, zero))));
        let t = select(_mm_cmple_pd(disc, zero), inf, t);
        let t = _mm_andnot_pd(_mm_cmple_pd(c, zero), t);
        let t = select(_mm_cmpge_pd(b, zero), inf, t);
        let t = _mm_add_pd(tr, t);
        (_mm_cvtsd_f64(t), _mm_cvtsd_f64(_mm_unpackhi_pd(t, t)))
    };
}

/// [`crate::md::geometry::cell_exit`] on both axes of disk `p` in its
/// tracked cell (cx, cy) of a grid of cells of side `s` from `origin` (on
/// both axes), in the two lanes of one SSE2 register (lane 0: x, lane 1:
/// y): the same IEEE operations in the same order (lower edge lo =
/// origin + c s, upper edge lo + s, t = max((edge − x)/v, 0), +∞ for v =
/// 0), so each lane is the scalar time, except that a zero time may carry
/// either sign (as the scalar `f64::max` may: the crossing time t_p + Δt
/// and the axis compare are the same for both). Returns (Δt_x, Δt_y) and
/// whether each axis leaves by its upper edge. Conditional moves only,
/// no branch: a disk's direction is a coin flip. Off x86-64 it is the
/// scalar function twice.
#[inline(always)]
pub(crate) fn cell_exits_x2(p: &Disk, origin: f64, s: f64) -> (f64, f64, bool, bool) {
    #[cfg(not(target_arch = "x86_64"))]
    return {
        let lox = origin + p.cx as f64 * s;
        let loy = origin + p.cy as f64 * s;
        let (tx, upx) = crate::md::geometry::cell_exit(p.x, p.vx, lox, lox + s);
        let (ty, upy) = crate::md::geometry::cell_exit(p.y, p.vy, loy, loy + s);
        (tx, ty, upx, upy)
    };
    // SAFETY: the intrinsics below only need SSE2, which every x86-64 CPU
    // has (it is part of the target's baseline); none touches memory.
    #[cfg(target_arch = "x86_64")]
    return unsafe {
        use std::arch::x86_64::*;
        // (`_mm_set_pd` takes the high lane first; i32 → f64 is exact)
        let c = _mm_cvtepi32_pd(_mm_set_epi32(0, 0, p.cy, p.cx));
        let sv = _mm_set1_pd(s);
        let lo = _mm_add_pd(_mm_set1_pd(origin), _mm_mul_pd(c, sv));
        let hi = _mm_add_pd(lo, sv);
        let v = _mm_set_pd(p.vy, p.vx);
        let zero = _mm_setzero_pd();
        let up = _mm_cmpgt_pd(v, zero);
        let select = |mask: __m128d, yes: __m128d, no: __m128d| {
            _mm_or_pd(_mm_and_pd(mask, yes), _mm_andnot_pd(mask, no))
        };
        let edge = select(up, hi, lo);
        // max(q, 0) is q if q > 0, else 0 (also for a NaN q, as the
        // scalar `max`)
        let t = _mm_max_pd(_mm_div_pd(_mm_sub_pd(edge, _mm_set_pd(p.y, p.x)), v), zero);
        let t = select(_mm_cmpeq_pd(v, zero), _mm_set1_pd(f64::INFINITY), t);
        let bits = _mm_movemask_pd(up);
        (
            _mm_cvtsd_f64(t),
            _mm_cvtsd_f64(_mm_unpackhi_pd(t, t)),
            bits & 1 != 0,
            bits & 2 != 0,
        )
    };
}

/// The lesser of two u128 event keys, as `a.min(b)`, with no branch. LLVM
/// turns the `min` of the scan's loop-carried running best into a jump
/// (its x86 cmov-to-branch pass judges the conditional moves to lie on
/// the loop's critical path, and `select_unpredictable` does not survive
/// the split of a u128 into two registers), and that jump mispredicts on
/// about one candidate in four: measured, the dense box and the dense
/// paper annuli ran 13–14 % faster without it (VALIDATION.md). On x86-64
/// one compare with borrow across both halves and two conditional moves;
/// elsewhere `min`.
#[inline(always)]
pub(crate) fn min_key(a: u128, b: u128) -> u128 {
    #[cfg(target_arch = "x86_64")]
    {
        let (mut lo, mut hi) = (a as u64, (a >> 64) as u64);
        let (b_lo, b_hi) = (b as u64, (b >> 64) as u64);
        // SAFETY: register-only arithmetic and moves: no memory, no
        // stack, no other state than the flags (which asm may clobber).
        unsafe {
            std::arch::asm!(
                // borrow of b − a over both halves: CF = 1 iff b < a
                "cmp {b_lo}, {lo}",
                "sbb {t}, {hi}",
                "cmovb {lo}, {b_lo}",
                "cmovb {hi}, {b_hi}",
                lo = inout(reg) lo,
                hi = inout(reg) hi,
                b_lo = in(reg) b_lo,
                b_hi = in(reg) b_hi,
                t = inout(reg) b_hi => _,
                options(pure, nomem, nostack),
            );
        }
        (u128::from(hi) << 64) | u128::from(lo)
    }
    #[cfg(not(target_arch = "x86_64"))]
    a.min(b)
}

/// `key`, or `u128::MAX` (a key that never wins) if `skip`, with no branch
/// (as [`min_key`]: the scan's padding test is a coin flip on short
/// lists). On x86-64 two conditional moves; elsewhere a select.
#[inline(always)]
pub(crate) fn key_unless(skip: bool, key: u128) -> u128 {
    #[cfg(target_arch = "x86_64")]
    {
        let (mut lo, mut hi) = (key as u64, (key >> 64) as u64);
        // SAFETY: as in `min_key`.
        unsafe {
            std::arch::asm!(
                "test {skip}, {skip}",
                "cmovnz {lo}, {max}",
                "cmovnz {hi}, {max}",
                lo = inout(reg) lo,
                hi = inout(reg) hi,
                skip = in(reg) u64::from(skip),
                max = in(reg) u64::MAX,
                options(pure, nomem, nostack),
            );
        }
        (u128::from(hi) << 64) | u128::from(lo)
    }
    #[cfg(not(target_arch = "x86_64"))]
    if skip { u128::MAX } else { key }
}

/// The scalar kernel: contact time (absolute) of disks p and q, both
/// advanced to t_r = max(t_p, t_q), with the minimum image by `side` (+∞
/// for none). The reference of [`pair_times_x2`]'s bitwise test, the
/// all-pairs oracle's kernel (through `State::pair_time`), and the scan's
/// kernel off x86-64.
#[inline(always)]
pub(crate) fn pair_time(p: &Disk, q: &Disk, side: f64) -> f64 {
    let tr = p.t.max(q.t);
    let (dp, dq) = (tr - p.t, tr - q.t);
    let dx = min_image((p.x + p.vx * dp) - (q.x + q.vx * dq), side);
    let dy = min_image((p.y + p.vy * dp) - (q.y + q.vy * dq), side);
    tr + crate::md::geometry::disk_disk_select(dx, dy, p.vx - q.vx, p.vy - q.vy)
}

/// Minimum image of a separation component in a periodic box of side
/// `side` (+∞: none, the annulus). Stored box coordinates stay within
/// [0, L) up to one cell of lazy drift, so |d| < 3L/2 and one conditional
/// shift suffices (two selects; the cases exclude each other).
#[inline(always)]
pub(crate) fn min_image(d: f64, side: f64) -> f64 {
    let d = if d > 0.5 * side { d - side } else { d };
    if d < -(0.5 * side) { d + side } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk(x: f64, y: f64, vx: f64, vy: f64, t: f64) -> Disk {
        Disk {
            cx: 0,
            cy: 0,
            x,
            y,
            vx,
            vy,
            t,
            t_last: f64::NEG_INFINITY,
            count: 0,
            id: 0,
        }
    }

    #[test]
    fn both_lanes_are_bitwise_the_scalar_kernel() {
        let mut u = crate::md::geometry::uniforms(0x2545_f491_4f6c_dd1d);
        let mut hits = 0;
        for side in [f64::INFINITY, 9.7] {
            for _ in 0..100_000 {
                let mut d = || {
                    disk(
                        3.0 * u(),
                        3.0 * u(),
                        4.0 * u() - 2.0,
                        4.0 * u() - 2.0,
                        if u() < 0.3 { 0.0 } else { u() },
                    )
                };
                let (p, q0, q1) = (d(), d(), d());
                let (t0, t1) = pair_times_x2::<true>(&p, &q0, &q1, side);
                if side.is_infinite() {
                    let (u0, u1) = pair_times_x2::<false>(&p, &q0, &q1, side);
                    assert_eq!((u0.to_bits(), u1.to_bits()), (t0.to_bits(), t1.to_bits()));
                }
                let (s0, s1) = (pair_time(&p, &q0, side), pair_time(&p, &q1, side));
                assert_eq!(t0.to_bits(), s0.to_bits(), "{p:?} {q0:?}");
                assert_eq!(t1.to_bits(), s1.to_bits(), "{p:?} {q1:?}");
                hits += usize::from(s0.is_finite() && s0 > p.t.max(q0.t));
            }
        }
        assert!(hits > 10_000, "too few contacts exercised: {hits}");
        // touching and separating, touching and approaching, self, wrap
        let p = disk(0.0, 0.0, 0.0, 0.0, 0.0);
        for q in [
            disk(1.0 - 1e-15, 0.0, 1e-3, 0.0, 0.0),
            disk(1.0 - 1e-15, 0.0, -1e-3, 0.0, 0.0),
            p,
            disk(9.0, 0.0, 1.0, 0.0, 0.5),
        ] {
            let (t, _) = pair_times_x2::<true>(&p, &q, &q, 9.7);
            assert_eq!(t.to_bits(), pair_time(&p, &q, 9.7).to_bits());
        }
    }

    #[test]
    fn the_branchless_key_minimum_and_skip_are_min_and_select() {
        let mut u = crate::md::geometry::uniforms(0x1234_5678_9abc_def1);
        let mut key = || {
            // equal high halves often (equal times), and the extremes
            let hi = [0, 1, u64::MAX, (u() * 4.0) as u64][(u() * 4.0) as usize];
            let lo = [0, 1, u64::MAX, (u() * 1e18) as u64][(u() * 4.0) as usize];
            (u128::from(hi) << 64) | u128::from(lo)
        };
        for _ in 0..100_000 {
            let (a, b) = (key(), key());
            assert_eq!(min_key(a, b), a.min(b), "{a:#x} {b:#x}");
            assert_eq!(min_key(a, a), a);
            assert_eq!(key_unless(false, a), a);
            assert_eq!(key_unless(true, a), u128::MAX);
        }
    }

    #[test]
    fn cell_exits_are_the_scalar_cell_exit_on_each_axis() {
        let mut u = crate::md::geometry::uniforms(0x9e37_79b9_7f4a_7c15);
        let scalar = |x: f64, v: f64, c: i32, origin: f64, s: f64| {
            let lo = origin + c as f64 * s;
            crate::md::geometry::cell_exit(x, v, lo, lo + s)
        };
        // equal bits, but a zero time of either sign (see the doc)
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0);
        for k in 0..200_000 {
            let (origin, s) = (-20.0 * u(), 0.5 + 12.0 * u());
            let (cx, cy) = ((u() * 40.0) as i32, (u() * 40.0) as i32);
            // inside the cell, on an edge, or past it by round-off; at
            // rest, slow, or fast on each axis
            let pos = |c: i32, w: f64| origin + (c as f64 + w) * s;
            let w = |r: f64| [r, 0.0, 1.0, -1e-15, 1.0 + 1e-15][k % 5];
            let vel = |r: f64| [4.0 * r - 2.0, 0.0, -0.0, 1e-300, -1e-300][(k / 5) % 5];
            let mut p = disk(pos(cx, w(u())), pos(cy, w(u())), vel(u()), vel(u()), 0.0);
            (p.cx, p.cy) = (cx, cy);
            let (tx, ty, upx, upy) = cell_exits_x2(&p, origin, s);
            let (sx, sux) = scalar(p.x, p.vx, cx, origin, s);
            let (sy, suy) = scalar(p.y, p.vy, cy, origin, s);
            assert!(same(tx, sx) && upx == sux, "{p:?} {origin} {s}: {tx} {sx}");
            assert!(same(ty, sy) && upy == suy, "{p:?} {origin} {s}: {ty} {sy}");
        }
    }
}
