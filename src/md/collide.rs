//! Collision rules: what happens at contact (never when).
//!
//! Disk–disk (paper eq. velocs, m = 1, equal masses):
//! ```text
//! v'_ij = v_ij − (1 + μ) (v_ij·r̂) r̂,   Δv_i = −Δv_j = −½ (1 + μ) (v_ij·r̂) r̂
//! energy lost  ΔE = ¼ (1 − μ²) (v_ij·r̂)²
//! virial term  r_ij·Δp_i = −½ (1 + μ) (v_ij·r̂) |r_ij|
//! ```
//! Walls (n̂ the unit radial vector at contact, v_n = v·n̂):
//! ```text
//! elastic     v' = v − 2 v_n n̂
//! inelastic   v' = v − (1 + μ_w) v_n n̂,   ΔE = ½ (1 − μ_w²) v_n²
//! thermal     v' = u_n ê_in + u_t t̂,   u_n = √(−2 T_w ln U), U ∈ (0, 1],
//!             u_t ~ N(0, T_w)          (flux-weighted Maxwellian, m = 1)
//! ```
//! where ê_in points from the wall into the gas.
//!
//! # References
//! Pöschel & Schwager, *Computational Granular Dynamics* (2005),
//! pp. 173–177 (thermal wall); Tehver et al., PRE 57, R17 (1998);
//! Box & Muller, Ann. Math. Stat. 29, 610 (1958) (Gaussian variates).
use crate::md::fmath;
use rand_chacha::ChaCha20Rng;

/// Result of a disk–disk collision rule.
#[derive(Debug, Clone, Copy)]
pub struct PairOutcome {
    /// Velocity change of disk i (disk j gets the opposite).
    pub dv: [f64; 2],
    /// Kinetic energy lost, ¼ (1 − μ²) (v_ij·r̂)² ≥ 0.
    pub energy_lost: f64,
    /// r_ij·Δp_i (≥ 0 for an approaching pair).
    pub virial: f64,
}

/// Disk–disk rule for separation `r` = r_i − r_j and relative velocity
/// `v` = v_i − v_j with restitution `mu` (paper eq. velocs). A pair that
/// is not approaching (v·r̂ ≥ 0, possible only through round-off) is left
/// unchanged.
#[inline]
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "the negated test sends a NaN down the early-return branch"
)]
pub fn pair(r: [f64; 2], v: [f64; 2], mu: f64) -> PairOutcome {
    let dist = (r[0] * r[0] + r[1] * r[1]).sqrt();
    let (nx, ny) = (r[0] / dist, r[1] / dist);
    let vn = v[0] * nx + v[1] * ny;
    if !(vn < 0.0) {
        return PairOutcome {
            dv: [0.0, 0.0],
            energy_lost: 0.0,
            virial: 0.0,
        };
    }
    let k = -0.5 * (1.0 + mu) * vn;
    PairOutcome {
        dv: [k * nx, k * ny],
        energy_lost: 0.25 * (1.0 - mu * mu) * vn * vn,
        virial: k * dist,
    }
}

/// Reflection off a wall with unit normal `n` (any orientation) and
/// restitution `mu_w` (1 = specular): v' = v − (1 + μ_w)(v·n̂)n̂.
/// Returns the new velocity and the energy lost ½ (1 − μ_w²) v_n².
#[inline]
pub fn reflect(v: [f64; 2], n: [f64; 2], mu_w: f64) -> ([f64; 2], f64) {
    let vn = v[0] * n[0] + v[1] * n[1];
    let k = (1.0 + mu_w) * vn;
    (
        [v[0] - k * n[0], v[1] - k * n[1]],
        0.5 * (1.0 - mu_w * mu_w) * vn * vn,
    )
}

/// A standard normal variate by the Box–Muller transform (cosine branch):
/// z = √(−2 ln U₁) cos(2π U₂), U₁ ∈ (0, 1], U₂ ∈ [0, 1).
#[inline]
pub fn standard_normal(rng: &mut ChaCha20Rng) -> f64 {
    use rand::RngExt;
    let u1 = crate::rng::uniform_open0(rng);
    let u2: f64 = rng.random();
    (-2.0 * fmath::ln(u1)).sqrt() * fmath::cos(std::f64::consts::TAU * u2)
}

/// Re-emission velocity at a thermal wall at temperature `t_wall`:
/// `e_in` is the unit normal pointing into the gas. Normal speed from the
/// flux-weighted (Rayleigh) density (u/T) exp(−u²/2T), tangential
/// component Gaussian of variance T (m = 1). Draw order: U for u_n, then
/// the two uniforms of the Gaussian.
#[inline]
pub fn thermal_emission(e_in: [f64; 2], t_wall: f64, rng: &mut ChaCha20Rng) -> [f64; 2] {
    let un = (-2.0 * t_wall * fmath::ln(crate::rng::uniform_open0(rng))).sqrt();
    let ut = t_wall.sqrt() * standard_normal(rng);
    // tangent t̂ = (−e_y, e_x)
    [un * e_in[0] - ut * e_in[1], un * e_in[1] + ut * e_in[0]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_pair_conserves_momentum_and_energy() {
        let r = [0.6, 0.8];
        let (vi, vj) = ([1.0, -0.3], [-0.5, 0.7]);
        let o = pair(r, [vi[0] - vj[0], vi[1] - vj[1]], 1.0);
        let vi2 = [vi[0] + o.dv[0], vi[1] + o.dv[1]];
        let vj2 = [vj[0] - o.dv[0], vj[1] - o.dv[1]];
        let e = |a: [f64; 2]| a[0] * a[0] + a[1] * a[1];
        assert!((e(vi) + e(vj) - e(vi2) - e(vj2)).abs() < 1e-14);
        assert_eq!(o.energy_lost, 0.0);
    }

    #[test]
    fn inelastic_pair_scales_normal_relative_velocity_by_minus_mu() {
        let r = [1.0, 0.0];
        let v = [-2.0, 0.5];
        let mu = 0.92;
        let o = pair(r, v, mu);
        let v2 = [v[0] + 2.0 * o.dv[0], v[1] + 2.0 * o.dv[1]];
        assert!((v2[0] - 2.0 * mu).abs() < 1e-14);
        assert!((v2[1] - 0.5).abs() < 1e-15);
        // energy ledger: ½·½(v_n² − v_n'²) with reduced mass ½
        assert!((o.energy_lost - 0.25 * (4.0 - 4.0 * mu * mu)).abs() < 1e-14);
        assert!((o.virial - 0.5 * 1.92 * 2.0).abs() < 1e-14);
    }

    #[test]
    fn wall_reflection_rules() {
        let (v, lost) = reflect([3.0, 1.0], [1.0, 0.0], 1.0);
        assert_eq!((v, lost), ([-3.0, 1.0], 0.0));
        let (v, lost) = reflect([3.0, 1.0], [1.0, 0.0], 0.5);
        assert_eq!(v, [-1.5, 1.0]);
        assert!((lost - 0.5 * 0.75 * 9.0).abs() < 1e-14);
    }
}
