//! Two-dimensional steady states of the density equation and the
//! bifurcating k = 1 branches (issue 6).
//!
//! ```text
//! ∇·[F(Z)∇Z] = ΛQ(Z)   in 1 ≤ r ≤ Ω, mirror-symmetric Z(r, θ) = Z(r, −θ)
//! Z = z_t (free) on the thermal wall, F ∂Z/∂n = −β_w h(Z) on the other
//! (0: elastic; the inelastic wall of [`crate::hydro::wall`]),
//! ∫∫ Z⁻¹ r dr dθ = π f (Ω² − 1)
//! ```
//!
//! | module | what |
//! |---|---|
//! | [`grid`] | polar grid, conservative finite-volume residual, analytic Jacobian, f, A₁²/a₀², checks |
//! | [`sparse`] | faer sparse LU (why faer: see there) |
//! | [`steady`] | Newton at given f; θ-independent states at given z_t; the k = 1 matrix |
//! | [`bifurcation`] | the discrete bifurcation point of the k = 1 branch |
//! | [`branch`] | branch switching, pseudo-arclength continuation, folds, criticality |
//! | [`binodal`] | the hydrostatic binodal: both branches' borders at fixed (Λ, Ω) |
//!
//! The 1-D layer ([`crate::hydro`]) supplies the constitutive functions,
//! the continuous annular state (starting guesses, reference) and the
//! continuous marginal borders (starting brackets, reference).
pub mod bifurcation;
pub mod binodal;
pub mod branch;
pub mod grid;
pub mod sparse;
pub mod steady;

pub use bifurcation::{Bifurcation, BorderSide, bifurcation_point};
pub use binodal::{BinodalPoint, BinodalSide, binodal_point};
pub use branch::{Branch, BranchEnd, BranchOptions, BranchPoint, Criticality, Fold, follow_branch};
pub use grid::Grid;
