//! The paper's parameters: restitution μ = 0.92 and inner radius
//! R_int = 22 d, whence Λ = (2π/3)(1 − μ)(R_int/d)² = 81.0950… (printed
//! as 81.09 in the paper's captions and Fig. 8). Every scene that works at
//! the paper's state takes them from here.

/// Restitution of disk–disk collisions, μ.
pub const MU: f64 = 0.92;

/// Inner radius R_int, in d.
pub const R_INT: f64 = 22.0;

/// Λ as the paper prints it (two decimals); for labels and the literature
/// check of the captions only; computations use [`LAMBDA`].
pub const LAMBDA_PRINTED: f64 = 81.09;

/// Λ = (2π/3)(1 − μ) R_int² = 81.0950… at the paper's μ and R_int.
pub const LAMBDA: f64 = crate::units::lambda_of(MU, R_INT);
