//! The transcendental functions of the MD engine and its observables, from
//! one pure-Rust implementation: the `libm` crate, a port of musl's libm.
//!
//! The platform libm is not the same function everywhere: on this machine
//! glibc's `ln` and musl's differ in the last bit for about 7 % of uniform
//! arguments in (0, 1), `cos`/`sin` for about 3 %, `hypot` for about 14 %
//! (VALIDATION.md, "One event hash on every platform"). A thermal-wall
//! re-emission draws ln U, so one differing bit sends a chaotic trajectory
//! elsewhere. Routed through this module, a seed gives the same event
//! sequence, bit for bit, on every platform. +, −, ×, ÷ and √ are correctly
//! rounded by IEEE 754 on every platform and need no routing.
//!
//! `clippy.toml` forbids the `f64` methods of the same names inside `md/`
//! (`#![deny(clippy::disallowed_methods)]` in `md/mod.rs`), so a new call
//! cannot bypass this module.

/// Natural logarithm ln x (musl `log`).
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// Base-10 logarithm (musl `log10`).
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

/// Exponential eˣ (musl `exp`).
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Cosine of `x` radians (musl `cos`).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Sine of `x` radians (musl `sin`).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// The point at radius `r` and angle `theta` (radians): (r cos θ, r sin θ).
#[inline]
pub fn polar(r: f64, theta: f64) -> [f64; 2] {
    [r * cos(theta), r * sin(theta)]
}

/// Distance from the origin √(x² + y²) without overflow (musl `hypot`).
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_platform_to_an_ulp() {
        // The routing changes last bits only: both libms are faithful.
        for i in 1..2000 {
            let x = i as f64 * 1.7e-3;
            #[allow(clippy::disallowed_methods)]
            let (l, c, s, e, h) = (x.ln(), x.cos(), x.sin(), (-x).exp(), x.hypot(1.0 - x));
            for (a, b) in [
                (ln(x), l),
                (cos(x), c),
                (sin(x), s),
                (exp(-x), e),
                (hypot(x, 1.0 - x), h),
            ] {
                assert!(
                    (a - b).abs() <= 2.0 * f64::EPSILON * b.abs().max(1e-300),
                    "{a} {b}"
                );
            }
        }
    }

    #[test]
    fn reference_values_are_bitwise_musl() {
        // Bits of musl's results, the same on every platform by construction.
        assert_eq!(ln(0.5).to_bits(), (-std::f64::consts::LN_2).to_bits());
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(polar(2.0, 0.0), [2.0, 0.0]);
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert_eq!(log10(1000.0), 3.0);
    }
}
