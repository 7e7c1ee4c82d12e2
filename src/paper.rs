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

/// One row of the paper's Table I: case letter, Ω, N and ⟨A_k²⟩/a_0² ±
/// error for k = 1, 2, 3 (μ = 0.92, R_int = 22).
pub type TableIRow = (&'static str, f64, usize, [(f64, f64); 3]);

/// The paper's Table I: ⟨A_k²⟩/a_0² of cases (a)–(d).
pub const TABLE_I: [TableIRow; 4] = [
    ("a", 3.0, 2634, [(0.66, 0.05), (0.04, 0.02), (0.03, 0.02)]),
    ("b", 4.0, 5267, [(0.39, 0.04), (0.05, 0.02), (0.03, 0.03)]),
    ("c", 2.25, 1000, [(0.30, 0.08), (0.07, 0.01), (0.02, 0.02)]),
    ("d", 3.0, 1250, [(0.77, 0.05), (0.28, 0.09), (0.11, 0.08)]),
];

/// Λ as a point of a scene's (Ω, Λ) grid: the paper's exact [`LAMBDA`],
/// named on purpose, or any other value.
///
/// It prints and serialises as the paper prints it ([`LAMBDA_PRINTED`]),
/// so labels and scene parameters read "81.09", while [`GridLambda::value`]
/// gives the exact Λ to the solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GridLambda {
    /// The paper's Λ = (2π/3)(1 − μ) R_int² at μ = 0.92, R_int = 22.
    Paper,
    /// Any other Λ.
    Value(f64),
}

impl GridLambda {
    /// The Λ to compute with.
    pub fn value(self) -> f64 {
        match self {
            GridLambda::Paper => LAMBDA,
            GridLambda::Value(x) => x,
        }
    }

    /// The Λ to print ([`LAMBDA_PRINTED`] for the paper's).
    pub fn printed(self) -> f64 {
        match self {
            GridLambda::Paper => LAMBDA_PRINTED,
            GridLambda::Value(x) => x,
        }
    }
}

impl std::fmt::Display for GridLambda {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(&self.printed(), f)
    }
}

impl serde::Serialize for GridLambda {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.printed())
    }
}
