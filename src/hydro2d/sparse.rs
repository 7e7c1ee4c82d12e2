//! Sparse direct solves: faer's sparse LU with partial pivoting
//! (COLAMD column ordering, supernodal/simplicial numeric factorisation).
//!
//! Why faer: it is the maintained pure-Rust sparse direct solver with an
//! unsymmetric LU (nalgebra-sparse has Cholesky only; our Jacobian is not
//! symmetric because F depends on Z, and the bordered continuation systems
//! are indefinite). The dense normalisation and arclength rows are handled
//! are not given to the LU as dense rows (a dense row makes the
//! factorisation 100× slower at 80 × 64): each becomes a chain of sparse
//! partial-sum equations ([`factor_with_dense_rows`]), an exact
//! reformulation that keeps full pivoting freedom (no singular core).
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
    /// Size of the factorised (possibly augmented) matrix.
    n: usize,
    /// Size of the original system (the leading unknowns).
    n_orig: usize,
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
    Ok(Factored {
        lu,
        n,
        n_orig: n,
        what,
    })
}

/// Factorise the `n × n` matrix whose rows are the sparse `triplets` plus
/// dense rows `(row, coefficients over all n columns)` (added to any
/// triplets of that row), by the exact augmentation
///
/// ```text
/// Σ_c a_c y_c = b   →   u_1 = a_1 y_1,  u_k = u_{k−1} + a_k y_k,  u_K = b
/// ```
/// (one partial-sum unknown per nonzero coefficient; solves return the
/// original `n` unknowns).
///
/// # Errors
/// As [`factor`].
pub fn factor_with_dense_rows(
    n: usize,
    triplets: &[(usize, usize, f64)],
    dense: &[(usize, &[f64])],
    what: &'static str,
) -> Result<Factored, HydroError> {
    let mut t = triplets.to_vec();
    let mut next = n;
    for (row, coef) in dense {
        let mut prev: Option<usize> = None;
        for (c, &a) in coef.iter().enumerate() {
            if a == 0.0 {
                continue;
            }
            let u = next;
            next += 1;
            t.push((u, u, 1.0));
            t.push((u, c, -a));
            if let Some(pu) = prev {
                t.push((u, pu, -1.0));
            }
            prev = Some(u);
        }
        if let Some(pu) = prev {
            t.push((*row, pu, 1.0));
        }
    }
    let mut f = factor(next, &t, what)?;
    f.n_orig = n;
    Ok(f)
}

impl Factored {
    /// Solve `A y = b`.
    ///
    /// # Errors
    /// [`HydroError::NoConvergence`] if the solution is not finite (a
    /// numerically singular matrix).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, HydroError> {
        let mut rhs =
            Mat::<f64>::from_fn(self.n, 1, |i, _| if i < self.n_orig { b[i] } else { 0.0 });
        self.lu.solve_in_place(&mut rhs);
        let y: Vec<f64> = (0..self.n_orig).map(|i| rhs[(i, 0)]).collect();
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
