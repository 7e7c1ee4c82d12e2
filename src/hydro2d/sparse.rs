//! Sparse direct solves: faer's sparse LU with partial pivoting
//! (COLAMD column ordering, supernodal/simplicial numeric factorisation).
//!
//! Why faer: it is the maintained pure-Rust sparse direct solver with an
//! unsymmetric LU (nalgebra-sparse has Cholesky only; our Jacobian is not
//! symmetric because F depends on Z, and the bordered continuation systems
//! are indefinite). The dense normalisation and arclength rows are handled
//! by the same factorisation (COLAMD sets dense rows aside).
//!
//! # References
//! faer 0.24, `faer::sparse::linalg::solvers::Lu`; T. A. Davis et al.,
//! ACM TOMS 30, 377 (2004) (COLAMD).
use crate::hydro::HydroError;
use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Lu;
use faer::sparse::{SparseColMat, Triplet};

/// An LU-factorised square sparse matrix.
pub struct Factored {
    lu: Lu<usize, f64>,
    n: usize,
    what: &'static str,
}

/// Factorise the `n × n` matrix given by `(row, column, value)` triplets
/// (duplicates are summed).
///
/// # Errors
/// [`HydroError::NoConvergence`] if the matrix is structurally singular or
/// the triplets are out of range.
pub fn factor(
    n: usize,
    triplets: &[(usize, usize, f64)],
    what: &'static str,
) -> Result<Factored, HydroError> {
    let fail = |reason: String| HydroError::NoConvergence {
        what: what.to_string(),
        rtol: 0.0,
        reason,
    };
    let t: Vec<Triplet<usize, usize, f64>> = triplets
        .iter()
        .map(|&(r, c, v)| Triplet::new(r, c, v))
        .collect();
    let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &t)
        .map_err(|e| fail(format!("sparse matrix assembly: {e:?}")))?;
    let lu = mat.sp_lu().map_err(|e| fail(format!("sparse LU: {e:?}")))?;
    Ok(Factored { lu, n, what })
}

impl Factored {
    /// Solve `A y = b`.
    ///
    /// # Errors
    /// [`HydroError::NoConvergence`] if the solution is not finite (a
    /// numerically singular matrix).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, HydroError> {
        let mut rhs = Mat::<f64>::from_fn(self.n, 1, |i, _| b[i]);
        self.lu.solve_in_place(&mut rhs);
        let y: Vec<f64> = (0..self.n).map(|i| rhs[(i, 0)]).collect();
        if y.iter().all(|v| v.is_finite()) {
            Ok(y)
        } else {
            Err(HydroError::NoConvergence {
                what: self.what.to_string(),
                rtol: 0.0,
                reason: "the Newton matrix is numerically singular".to_string(),
            })
        }
    }
}
