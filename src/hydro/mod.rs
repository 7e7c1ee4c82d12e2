//! Granular hydrostatics (paper Section II): ∇·[F(Z)∇Z] = ΛQ(Z).
//!
//! | module | what |
//! |---|---|
//! | [`params`] | Ω, Λ, the wall setting and the inelastic wall's loss group, validated |
//! | [`wall`] | the inelastic non-thermal wall: F ∂z/∂n = −β_w h(z), β_w = (1 − μ_w²)R/(2√2) |
//! | [`constitutive`] | G, F1, F2, F, Q, dQ/dZ; p, κ, I in physical units (no solver) |
//! | [`closure`] | the closure interface a solver integrates: Henderson (with the coefficient c of the parameters), Padé |
//! | [`annular`] | the annular state by a Cauchy problem from the elastic wall; f ↔ z_Ω |
//! | [`model`] | model variants (exact cooling factor, Padé EOS, Knudsen-layer temperature jump, measured κ); default = the paper |
//! | [`kappa`] | κ = c(ν) κ_Enskog: the fitted correction and its closure |
//! | [`spinodal`] | P(f), the spinodal borders (∂P/∂f = 0) |
//! | [`sturm`] | the Sturm–Liouville eigenvalue solver (scaled Prüfer, angle mismatch) |
//! | [`stability`] | marginal stability: k(f), (f_min, f_max) for integer k, k_max |
//! | [`scaling`] | the large-Λ fit of k_max(Λ) |
//! | [`growth`] | growth/decay rates γ(k, f) from the linearised full hydrodynamics (issue 16) |
//! | [`critical`] | the critical point (Λ_c, f_c, P_c) at fixed Ω |
//! | [`roots`] | bracketed root finding and minimisation (Brent) |
//! | [`workprecision`] | error against tolerance and run time of every solver output |
pub mod annular;
pub mod closure;
pub mod constitutive;
pub mod critical;
mod error;
pub mod growth;
pub mod kappa;
pub mod model;
pub mod params;
pub mod roots;
pub mod scaling;
pub mod spinodal;
pub mod stability;
pub mod sturm;
pub mod wall;
pub mod workprecision;

pub use annular::{AnnularState, HydroParams, WallSetting};
pub use error::HydroError;
pub use model::HydroModel;
