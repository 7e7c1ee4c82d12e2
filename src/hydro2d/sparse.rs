//! Sparse direct solves: faer's sparse LU with partial pivoting
//! (COLAMD column ordering, supernodal/simplicial numeric factorisation).
//!
//! Why faer: it is the maintained pure-Rust sparse direct solver with an
//! unsymmetric LU (nalgebra-sparse has Cholesky only; our Jacobian is not
//! symmetric because F depends on Z, and the bordered continuation systems
//! are indefinite).
//!
//! Dense rows (the normalisation and arclength equations) are not given to
//! the LU as dense rows (a dense row makes the factorisation 100× slower at
//! 80 × 64): each becomes a chain of sparse partial-sum equations, an exact
//! reformulation that keeps full pivoting freedom (no singular core):
//!
//! ```text
//! Σ_c a_c y_c = b   →   u_0 = a_0 y_0,  u_c = u_{c−1} + a_c y_c,  u_{n−1} = b
//! ```
//! (one partial-sum unknown per column, zero coefficients included, so that
//! the pattern does not depend on the values; solves return the original
//! `n` unknowns).
//!
//! The sparsity pattern of a Newton or continuation matrix is fixed on a
//! grid, so a [`Pattern`] computes the symbolic factorisation (ordering,
//! elimination structure) and the triplet-to-CSC map once; each
//! [`Pattern::factor`] is then a numeric factorisation only.
//!
//! # References
//! faer 0.24, `faer::sparse::linalg::solvers::{SymbolicLu, Lu}`; T. A. Davis
//! et al., ACM TOMS 30, 377 (2004) (COLAMD).
use crate::hydro::HydroError;
use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use std::cell::Cell;

/// An LU-factorised square sparse matrix.
pub struct Factored {
    lu: Lu<usize, f64>,
    /// Size of the factorised (possibly augmented) matrix.
    n: usize,
    /// Size of the original system (the leading unknowns).
    n_orig: usize,
    what: &'static str,
}

fn failure(what: &str, reason: String) -> HydroError {
    HydroError::Numerical {
        what: what.to_string(),
        reason,
    }
}

/// A fixed sparsity pattern (sparse triplet positions plus dense rows over
/// all `n` columns) with its symbolic LU, for repeated numeric
/// factorisations.
pub struct Pattern {
    n: usize,
    n_aug: usize,
    positions: Vec<(usize, usize)>,
    dense_rows: Vec<usize>,
    symbolic: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    lu: SymbolicLu<usize>,
    what: &'static str,
    count: Cell<usize>,
    seconds: Cell<f64>,
}

impl Pattern {
    /// The pattern of an `n × n` matrix with sparse entries at the
    /// positions of `triplets` (values ignored) and dense rows
    /// `dense_rows` (added to any triplets of those rows).
    ///
    /// # Errors
    /// [`HydroError::Numerical`] if a position is out of range or the
    /// symbolic factorisation fails.
    pub fn new(
        n: usize,
        triplets: &[(usize, usize, f64)],
        dense_rows: &[usize],
        what: &'static str,
    ) -> Result<Self, HydroError> {
        let positions: Vec<(usize, usize)> = triplets.iter().map(|&(r, c, _)| (r, c)).collect();
        let n_aug = n + n * dense_rows.len();
        let mut idx: Vec<Pair<usize, usize>> = positions
            .iter()
            .map(|&(row, col)| Pair { row, col })
            .collect();
        let mut next = n;
        for &row in dense_rows {
            for c in 0..n {
                let u = next + c;
                idx.push(Pair { row: u, col: u });
                idx.push(Pair { row: u, col: c });
                if c > 0 {
                    idx.push(Pair { row: u, col: u - 1 });
                }
            }
            idx.push(Pair {
                row,
                col: next + n - 1,
            });
            next += n;
        }
        let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n_aug, n_aug, &idx)
            .map_err(|e| failure(what, format!("sparse pattern: {e:?}")))?;
        let lu = SymbolicLu::try_new(symbolic.as_ref())
            .map_err(|e| failure(what, format!("symbolic LU: {e:?}")))?;
        Ok(Self {
            n,
            n_aug,
            positions,
            dense_rows: dense_rows.to_vec(),
            symbolic,
            argsort,
            lu,
            what,
            count: Cell::new(0),
            seconds: Cell::new(0.0),
        })
    }

    /// Numeric LU of the matrix with these sparse `triplets` (same
    /// positions, same order as at construction) and the coefficients of
    /// the dense rows (one slice of length `n` per dense row, in order).
    ///
    /// # Errors
    /// [`HydroError::Numerical`] if the triplets do not match the
    /// pattern or the matrix is singular.
    pub fn factor(
        &self,
        triplets: &[(usize, usize, f64)],
        dense: &[&[f64]],
    ) -> Result<Factored, HydroError> {
        let same = triplets.len() == self.positions.len()
            && triplets
                .iter()
                .zip(&self.positions)
                .all(|(&(r, c, _), &(pr, pc))| r == pr && c == pc);
        if !same || dense.len() != self.dense_rows.len() || dense.iter().any(|d| d.len() != self.n)
        {
            return Err(failure(
                self.what,
                "the matrix does not have the pattern it was analysed for".to_string(),
            ));
        }
        let t0 = std::time::Instant::now();
        let mut val: Vec<f64> = Vec::with_capacity(triplets.len() + 3 * self.n * dense.len() + 2);
        val.extend(triplets.iter().map(|t| t.2));
        for coef in dense {
            for (c, &a) in coef.iter().enumerate() {
                val.push(1.0);
                val.push(-a);
                if c > 0 {
                    val.push(-1.0);
                }
            }
            val.push(1.0);
        }
        let mat = SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, &val)
            .map_err(|e| failure(self.what, format!("sparse matrix assembly: {e:?}")))?;
        let lu = Lu::try_new_with_symbolic(self.lu.clone(), mat.as_ref())
            .map_err(|e| failure(self.what, format!("sparse LU: {e:?}")))?;
        self.count.set(self.count.get() + 1);
        self.seconds
            .set(self.seconds.get() + t0.elapsed().as_secs_f64());
        Ok(Factored {
            lu,
            n: self.n_aug,
            n_orig: self.n,
            what: self.what,
        })
    }

    /// Number of numeric factorisations done with this pattern.
    pub fn factorizations(&self) -> usize {
        self.count.get()
    }

    /// Wall time spent in the numeric factorisations (s).
    pub fn factor_seconds(&self) -> f64 {
        self.seconds.get()
    }
}

/// Factorise the `n × n` matrix given by `(row, column, value)` triplets
/// (no duplicate positions) once (symbolic and numeric).
///
/// # Errors
/// [`HydroError::Numerical`] if the matrix is structurally singular or
/// the triplets are out of range.
pub fn factor(
    n: usize,
    triplets: &[(usize, usize, f64)],
    what: &'static str,
) -> Result<Factored, HydroError> {
    Pattern::new(n, triplets, &[], what)?.factor(triplets, &[])
}

/// Factorise once the `n × n` matrix whose rows are the sparse `triplets`
/// plus dense rows `(row, coefficients over all n columns)` (see the module
/// docs).
///
/// # Errors
/// As [`factor`].
pub fn factor_with_dense_rows(
    n: usize,
    triplets: &[(usize, usize, f64)],
    dense: &[(usize, &[f64])],
    what: &'static str,
) -> Result<Factored, HydroError> {
    let rows: Vec<usize> = dense.iter().map(|d| d.0).collect();
    let coefs: Vec<&[f64]> = dense.iter().map(|d| d.1).collect();
    Pattern::new(n, triplets, &rows, what)?.factor(triplets, &coefs)
}

impl Factored {
    /// Solve `A y = b`.
    ///
    /// # Errors
    /// [`HydroError::Numerical`] if the solution is not finite (a
    /// numerically singular matrix).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, HydroError> {
        let mut rhs =
            Mat::<f64>::from_fn(self.n, 1, |i, _| if i < self.n_orig { b[i] } else { 0.0 });
        self.lu.solve_in_place(&mut rhs);
        let y: Vec<f64> = (0..self.n_orig).map(|i| rhs[(i, 0)]).collect();
        if y.iter().all(|v| v.is_finite()) {
            Ok(y)
        } else {
            Err(failure(
                self.what,
                "the Newton matrix is numerically singular".to_string(),
            ))
        }
    }
}
