//! Pure collision-time geometry: every prediction of the engine lives here.
//!
//! All functions take states already advanced to a common reference time
//! and return the time *from* that reference to contact (`f64::INFINITY`
//! when there is none). They are robust to round-off in the sense of
//! Bannerman & Lue (2014, "stable event detection"):
//!
//! * an event is predicted only while the pair (or disk and wall) is
//!   approaching, so a pair that has just collided, and touches or
//!   marginally overlaps by round-off, never re-collides spuriously;
//! * an approaching pair that is already touching or overlapping collides
//!   now (time 0), so nothing tunnels through a partner or a wall.
//!
//! Quadratics are solved in the cancellation-free form
//! ```text
//! |r + v t|² = σ²,  b = r·v,  c = |r|² − σ²,  a = |v|²,  D = b² − a c
//! approaching (b < 0), c > 0:  t = c / (−b + √D)        (smaller root)
//! from inside (c < 0):         t = −c / (b + √D)  if b > 0,
//!                              t = (−b + √D) / a  if b ≤ 0   (larger root)
//! ```
//!
//! # References
//! M. N. Bannerman, L. Lue, "Stable algorithms for event-driven molecular
//! dynamics", Comp. Part. Mech. (2014); Pöschel & Schwager, *Computational
//! Granular Dynamics* (2005), ch. 3.

/// Time to contact of two disks at separation `(dx, dy)` = r_i − r_j with
/// relative velocity `(dvx, dvy)` = v_i − v_j, contact distance σ = 1 (d = 1).
///
/// ```text
/// b = r·v < 0 required (approaching); c = r² − 1 ≤ 0 → 0 (touching now);
/// D = b² − v² c ≤ 0 → none (miss or graze); else t = c / (−b + √D)
/// ```
///
/// The same quadratic as [`circle_from_outside`] with `rc` = σ = 1: the
/// separation reaching the contact circle about the partner.
#[inline(always)]
pub fn disk_disk(dx: f64, dy: f64, dvx: f64, dvy: f64) -> f64 {
    circle_from_outside(dx, dy, dvx, dvy, 1.0)
}

/// [`disk_disk`] without data-dependent branches: every quantity is
/// computed and the case is chosen by selects, so a neighbour scan does not
/// pay a mispredicted branch per pair. Bitwise equal to [`disk_disk`] for
/// finite input (each case uses the same formula; √ of max(D, 0)).
#[inline(always)]
pub fn disk_disk_select(dx: f64, dy: f64, dvx: f64, dvy: f64) -> f64 {
    let b = dx * dvx + dy * dvy;
    let c = dx * dx + dy * dy - 1.0;
    let a = dvx * dvx + dvy * dvy;
    let disc = b * b - a * c;
    let t = c / (-b + disc.max(0.0).sqrt());
    let t = if disc <= 0.0 { f64::INFINITY } else { t };
    let t = if c <= 0.0 { 0.0 } else { t };
    if b >= 0.0 { f64::INFINITY } else { t }
}

/// Time until a disk centre at `(x, y)` with velocity `(vx, vy)`, outside
/// the circle of radius `rc` about the origin, reaches it (the inner wall:
/// rc = R_int + ½). Only while moving inwards (b = r·v < 0).
#[inline(always)]
pub fn circle_from_outside(x: f64, y: f64, vx: f64, vy: f64, rc: f64) -> f64 {
    let b = x * vx + y * vy;
    if b >= 0.0 {
        return f64::INFINITY;
    }
    let c = x * x + y * y - rc * rc;
    if c <= 0.0 {
        return 0.0;
    }
    let a = vx * vx + vy * vy;
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return f64::INFINITY;
    }
    c / (-b + disc.sqrt())
}

/// Time until a disk centre at `(x, y)` with velocity `(vx, vy)`, inside the
/// circle of radius `rc` about the origin, reaches it (the outer wall:
/// rc = R_ext − ½). A centre marginally outside by round-off and moving
/// outwards hits now; one marginally outside and moving inwards (just
/// reflected) gets the far root, the next chord.
#[inline]
pub fn circle_from_inside(x: f64, y: f64, vx: f64, vy: f64, rc: f64) -> f64 {
    let a = vx * vx + vy * vy;
    if a == 0.0 {
        return f64::INFINITY;
    }
    let b = x * vx + y * vy;
    let c = x * x + y * y - rc * rc;
    if c >= 0.0 && b > 0.0 {
        return 0.0;
    }
    let disc = (b * b - a * c).max(0.0);
    if b > 0.0 {
        -c / (b + disc.sqrt())
    } else {
        (-b + disc.sqrt()) / a
    }
}

/// Time until coordinate `x` moving at `v` reaches the cell edge `lo` (if
/// v < 0) or `hi` (if v > 0); never negative (a coordinate already past the
/// edge by round-off crosses now). Returns the time and whether the upper
/// edge is crossed.
#[inline]
pub fn cell_exit(x: f64, v: f64, lo: f64, hi: f64) -> (f64, bool) {
    // selects, not branches: the sign of v is a coin flip per crossing
    let up = v > 0.0;
    let edge = if up { hi } else { lo };
    let t = ((edge - x) / v).max(0.0);
    (if v == 0.0 { f64::INFINITY } else { t }, up)
}

/// Deterministic uniforms in [0, 1) from a xorshift64 stream seeded with
/// `seed` (non-zero): the test input of the bitwise kernel comparisons.
#[cfg(test)]
pub(crate) fn uniforms(seed: u64) -> impl FnMut() -> f64 {
    let mut z = seed;
    move || {
        z ^= z << 13;
        z ^= z >> 7;
        z ^= z << 17;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_pair_meets_at_gap_over_speed() {
        // centres 3 apart, closing speed 2 → gap 2 closes in 1.
        let t = disk_disk(3.0, 0.0, -2.0, 0.0);
        assert!((t - 1.0).abs() < 1e-15);
        // receding pair never meets.
        assert_eq!(disk_disk(3.0, 0.0, 2.0, 0.0), f64::INFINITY);
    }

    #[test]
    fn oblique_pair_matches_closed_form() {
        // impact parameter h: contact when (3 − v t)² + h² = 1.
        let (h, v) = (0.6f64, 1.5);
        let t = disk_disk(3.0, h, -v, 0.0);
        let exact = (3.0 - (1.0 - h * h).sqrt()) / v;
        assert!((t - exact).abs() < 1e-14);
        // impact parameter > 1 misses.
        assert_eq!(disk_disk(3.0, 1.0001, -v, 0.0), f64::INFINITY);
    }

    #[test]
    fn touching_pairs_after_collision_do_not_recollide() {
        // marginal overlap by round-off, separating: no event.
        assert_eq!(disk_disk(1.0 - 1e-15, 0.0, 1e-3, 0.0), f64::INFINITY);
        // marginal overlap, approaching: collide now (no tunnelling).
        assert_eq!(disk_disk(1.0 - 1e-15, 0.0, -1e-3, 0.0), 0.0);
    }

    #[test]
    fn stable_root_for_nearly_touching_slow_pair() {
        // gap 1e-12 at speed 1: naive (−b − √D)/a loses all digits.
        let t = disk_disk(1.0 + 1e-12, 0.0, -1.0, 0.0);
        assert!((t / 1e-12 - 1.0).abs() < 1e-3, "t = {t}");
    }

    #[test]
    fn inner_circle_radial_and_tangent_cases() {
        let rc = 22.5;
        let t = circle_from_outside(30.0, 0.0, -2.0, 0.0, rc);
        assert!((t - 3.75).abs() < 1e-14);
        // moving outward: none; passing wide: none.
        assert_eq!(circle_from_outside(30.0, 0.0, 2.0, 0.0, rc), f64::INFINITY);
        assert_eq!(
            circle_from_outside(30.0, 23.0, -1.0, 0.0, rc),
            f64::INFINITY
        );
        // just reflected (on the circle, moving out): none.
        assert_eq!(
            circle_from_outside(rc - 1e-14, 0.0, 1.0, 0.0, rc),
            f64::INFINITY
        );
    }

    #[test]
    fn outer_circle_chord_and_roundoff() {
        let rc = 87.5;
        // radial from the centre: t = rc / v.
        assert!((circle_from_inside(0.0, 0.0, 0.0, 2.0, rc) - rc / 2.0).abs() < 1e-13);
        // just reflected at (rc, 0) moving at angle: next hit after the chord.
        let (vx, vy) = (-0.6f64, 0.8f64);
        let t = circle_from_inside(rc + 1e-13, 0.0, vx, vy, rc);
        let chord = 2.0 * rc * 0.6; // chord length 2 rc cos(angle to normal), |v| = 1
        assert!((t - chord).abs() < 1e-9, "t = {t}");
        // marginally outside and moving out: hit now.
        assert_eq!(circle_from_inside(rc + 1e-13, 0.0, 1.0, 0.0, rc), 0.0);
    }

    #[test]
    fn select_kernel_is_bitwise_the_branchy_one() {
        // deterministic pseudo-random separations and velocities covering
        // approach, recession, overlap, grazing and miss
        let mut u = uniforms(0x9e37_79b9_7f4a_7c15);
        let mut cases = 0;
        for _ in 0..200_000 {
            let (dx, dy) = (4.0 * u() - 2.0, 4.0 * u() - 2.0);
            let (vx, vy) = (4.0 * u() - 2.0, 4.0 * u() - 2.0);
            let (a, b) = (disk_disk(dx, dy, vx, vy), disk_disk_select(dx, dy, vx, vy));
            assert_eq!(a.to_bits(), b.to_bits(), "{dx} {dy} {vx} {vy}");
            cases += usize::from(a.is_finite() && a > 0.0);
        }
        assert!(cases > 10_000, "too few hits exercised: {cases}");
        for (dx, dy, vx, vy) in [
            (1.0 - 1e-15, 0.0, -1e-3, 0.0),
            (1.0 - 1e-15, 0.0, 1e-3, 0.0),
            (1.0 + 1e-12, 0.0, -1.0, 0.0),
            (3.0, 1.0, -1.0, 0.0),
            (0.0, 0.0, 0.0, 0.0),
        ] {
            assert_eq!(
                disk_disk(dx, dy, vx, vy).to_bits(),
                disk_disk_select(dx, dy, vx, vy).to_bits()
            );
        }
    }

    #[test]
    fn cell_exit_is_never_negative() {
        assert_eq!(cell_exit(2.0 + 1e-15, 1.0, 1.0, 2.0), (0.0, true));
        assert_eq!(cell_exit(1.5, -0.5, 1.0, 2.0), (1.0, false));
        assert_eq!(cell_exit(1.5, 0.0, 1.0, 2.0).0, f64::INFINITY);
    }
}
