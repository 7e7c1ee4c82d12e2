//! Steady states on the grid: the 2-D state at given f by Newton's method
//! with the analytic sparse Jacobian, and the θ-independent (discrete
//! annular) states at given `z_t` with their k = 1 linearisation.
//!
//! ```text
//! 2-D, given f:     [∂R/∂x ; ∂f/∂x] δx = −[R(x) ; f(x) − f]
//! radial, given z_t: tridiagonal Newton on R_i(Z) = 0
//! k = 1:            M ξ = 0,  M = ∂R/∂Z − k_h² diag(...)  (Grid::radial_system)
//! ```
//!
//! # References
//! The paper, Section II; C. T. Kelley, *Solving Nonlinear Equations with
//! Newton's Method* (SIAM, 2003), ch. 1 (damped Newton).
use super::grid::{Grid, RadialSystem};
use super::sparse::factor_with_dense_rows;
use crate::InvalidParameter;
use crate::hydro::constitutive::Z_STAR;
use crate::hydro::{AnnularState, HydroError};

/// Newton stops when the largest update is below this (Z is O(1)–O(10)).
pub const NEWTON_STEP_TOL: f64 = 1e-11;
/// Largest number of Newton iterations.
pub const NEWTON_MAX_ITER: usize = 30;

/// A converged 2-D steady state on a grid.
#[derive(Debug, Clone)]
pub struct SteadyState {
    /// The unknown vector (see [`Grid`]).
    pub x: Vec<f64>,
    /// Its area fraction f (normalisation).
    pub f: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Largest |R| at the solution.
    pub residual: f64,
}

/// Largest step that keeps every node above `Z*` (with margin), ≤ 1.
fn damping(x: &[f64], dx: &[f64]) -> f64 {
    let mut t: f64 = 1.0;
    for (z, d) in x.iter().zip(dx) {
        if *d < 0.0 {
            let room = 0.5 * (z - Z_STAR);
            if -d > room {
                t = t.min(room / -d);
            }
        }
    }
    t
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The 2-D steady state with area fraction `f`, by Newton from `x0`.
///
/// # Errors
/// [`HydroError::Invalid`] for `f` not finite and positive or `x0` of the
/// wrong length or unphysical; [`HydroError::NoConvergence`] if Newton
/// does not converge in [`NEWTON_MAX_ITER`] iterations or its matrix is
/// singular (e.g. at a bifurcation point).
pub fn solve_at_f(grid: &Grid, f: f64, x0: &[f64]) -> Result<SteadyState, HydroError> {
    InvalidParameter::check_gt(crate::Param::F, f, 0.0, "f > 0 (finite)")?;
    let n = grid.unknowns();
    if x0.len() != n {
        return Err(InvalidParameter::new("x0", x0.len(), format!("length {n}")).into());
    }
    grid.check_physical(x0)?;
    let m = grid.node_unknowns();
    let mut x = x0.to_vec();
    let mut trip = Vec::with_capacity(6 * n);
    for it in 0..NEWTON_MAX_ITER {
        let mut rhs = grid.residual(&x);
        rhs.push(grid.f_of(&x) - f);
        rhs.iter_mut().for_each(|v| *v = -*v);
        trip.clear();
        grid.jacobian(&x, &mut trip);
        let grad = grid.f_gradient(&x);
        let dx = factor_with_dense_rows(n, &trip, &[(m, &grad)], "2-D steady state (Newton)")?
            .solve(&rhs)?;
        let t = damping(&x, &dx);
        x.iter_mut().zip(&dx).for_each(|(xi, d)| *xi += t * d);
        if t == 1.0 && max_abs(&dx) <= NEWTON_STEP_TOL * max_abs(&x) {
            let residual = max_abs(&grid.residual(&x));
            return Ok(SteadyState {
                f: grid.f_of(&x),
                x,
                iterations: it + 1,
                residual,
            });
        }
    }
    Err(HydroError::NoConvergence {
        what: format!("2-D steady state at f = {f}"),
        rtol: NEWTON_STEP_TOL,
        reason: format!("Newton did not converge in {NEWTON_MAX_ITER} iterations"),
    })
}

/// The annular state sampled on the grid (θ-independent starting guess).
pub fn sample_annular(grid: &Grid, state: &AnnularState) -> Vec<f64> {
    grid.sample(
        |r, _| state.z(r.clamp(1.0, grid.params().omega())),
        state.z_thermal(),
    )
}

/// Solve the tridiagonal system `(lower, diag, upper) y = b` (Thomas).
fn thomas(s: &RadialSystem, b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut den = s.diag[0];
    c[0] = s.upper[0] / den;
    d[0] = b[0] / den;
    for i in 1..n {
        den = s.diag[i] - s.lower[i] * c[i - 1];
        c[i] = s.upper[i] / den;
        d[i] = (b[i] - s.lower[i] * d[i - 1]) / den;
    }
    for i in (0..n - 1).rev() {
        d[i] -= c[i] * d[i + 1];
    }
    d
}

/// A radial Newton has converged: a full step (`t` = 1) of at most
/// [`NEWTON_STEP_TOL`] relative to `z`.
fn newton_converged(t: f64, dz: &[f64], z: &[f64]) -> bool {
    t == 1.0 && max_abs(dz) <= NEWTON_STEP_TOL * max_abs(z)
}

/// The error of a radial Newton that did not converge to `what`.
fn newton_failed(what: String) -> HydroError {
    HydroError::NoConvergence {
        what,
        rtol: NEWTON_STEP_TOL,
        reason: "radial Newton did not converge".to_string(),
    }
}

/// The θ-independent discrete state with thermal-wall value `zt`: Newton
/// on the tridiagonal radial problem from the row values `guess`
/// (all `nr + 1` rows; the thermal row is overwritten by `zt`).
///
/// # Errors
/// [`HydroError::NoConvergence`] if Newton fails.
pub fn radial_state(grid: &Grid, zt: f64, guess: &[f64]) -> Result<Vec<f64>, HydroError> {
    let rows = grid.radial_rows();
    let mut z = guess.to_vec();
    z[grid.thermal_row()] = zt;
    for _ in 0..NEWTON_MAX_ITER {
        let s = grid.radial_system(&z, 0.0);
        let b: Vec<f64> = s.residual.iter().map(|v| -v).collect();
        let dz = thomas(&s, &b);
        let cur: Vec<f64> = rows.iter().map(|&i| z[i]).collect();
        let t = damping(&cur, &dz);
        if !(t > 0.0 && dz.iter().all(|v| v.is_finite())) {
            break;
        }
        for (a, &i) in rows.iter().enumerate() {
            z[i] += t * dz[a];
        }
        if newton_converged(t, &dz, &z) {
            return Ok(z);
        }
    }
    Err(newton_failed(format!(
        "discrete annular state at z_t = {zt}"
    )))
}

/// The θ-independent discrete state with area fraction `f`: Newton on the
/// radial problem with `z_t` free and the normalisation (a bordered
/// tridiagonal system, solved by the sparse LU), from the row values `guess`.
///
/// # Errors
/// [`HydroError::NoConvergence`] if Newton fails.
pub fn radial_state_at_f(grid: &Grid, f: f64, guess: &[f64]) -> Result<Vec<f64>, HydroError> {
    let rows = grid.radial_rows();
    let it = grid.thermal_row();
    let n = rows.len() + 1; // rows, then z_t
    let mut z = guess.to_vec();
    for _ in 0..NEWTON_MAX_ITER {
        let s = grid.radial_system(&z, 0.0);
        let mut t = Vec::with_capacity(3 * n + 1);
        for a in 0..rows.len() {
            t.push((a, a, s.diag[a]));
            if a > 0 {
                t.push((a, a - 1, s.lower[a]));
            }
            if a + 1 < rows.len() {
                t.push((a, a + 1, s.upper[a]));
            }
        }
        t.push((s.thermal_coupling.0, n - 1, s.thermal_coupling.1));
        let g = grid.radial_f_gradient(&z);
        let mut grad: Vec<f64> = rows.iter().map(|&i| g[i]).collect();
        grad.push(g[it]);
        let mut b: Vec<f64> = s.residual.iter().map(|v| -v).collect();
        b.push(f - grid.radial_f(&z));
        let dz = factor_with_dense_rows(n, &t, &[(n - 1, &grad)], "discrete annular state at f")?
            .solve(&b)?;
        let mut cur: Vec<f64> = rows.iter().map(|&i| z[i]).collect();
        cur.push(z[it]);
        let tdamp = damping(&cur, &dz);
        for (a, &i) in rows.iter().enumerate() {
            z[i] += tdamp * dz[a];
        }
        z[it] += tdamp * dz[n - 1];
        if newton_converged(tdamp, &dz, &z) {
            return Ok(z);
        }
    }
    Err(newton_failed(format!("discrete annular state at f = {f}")))
}

/// The determinant of the k = 1 matrix `M` of a θ-independent state,
/// divided by `Π |M_ii|` (same sign and zeros as `det M`, continuous, no
/// overflow): zero exactly at a discrete bifurcation point of mode k = 1.
pub fn k1_determinant(grid: &Grid, z_rows: &[f64]) -> f64 {
    let s = grid.radial_system(z_rows, grid.discrete_k1_squared());
    // D_k = M_kk D_{k-1} − M_{k,k-1} M_{k-1,k} D_{k-2}, scaled by Π|M_ii|.
    let (mut e2, mut e1) = (1.0, s.diag[0] / s.diag[0].abs());
    for k in 1..s.diag.len() {
        let a = s.diag[k].abs();
        let e = s.diag[k] / a * e1 - s.lower[k] * s.upper[k - 1] / (a * s.diag[k - 1].abs()) * e2;
        e2 = e1;
        e1 = e;
    }
    e1
}

/// The null vector `ξ` of the k = 1 matrix at a bifurcation point, by
/// inverse iteration, over [`Grid::radial_rows`], scaled to `max |ξ| = 1`,
/// positive where largest.
///
/// # Errors
/// [`HydroError::NoConvergence`] if inverse iteration does not settle.
pub fn k1_null_vector(grid: &Grid, z_rows: &[f64]) -> Result<Vec<f64>, HydroError> {
    let mut s = grid.radial_system(z_rows, grid.discrete_k1_squared());
    // A tiny shift keeps the (nearly) singular solve finite.
    let shift = 1e-10 * max_abs(&s.diag);
    s.diag.iter_mut().for_each(|d| *d -= shift);
    let mut v = vec![1.0; s.diag.len()];
    let mut change = f64::INFINITY;
    for _ in 0..8 {
        let mut w = thomas(&s, &v);
        let big = w
            .iter()
            .copied()
            .fold(0.0, |m: f64, x| if x.abs() > m.abs() { x } else { m });
        w.iter_mut().for_each(|x| *x /= big);
        change = v
            .iter()
            .zip(&w)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        v = w;
        if change < 1e-12 {
            return Ok(v);
        }
    }
    Err(HydroError::NoConvergence {
        what: "k = 1 null vector".to_string(),
        rtol: 1e-12,
        reason: format!("inverse iteration changed by {change:e}"),
    })
}
