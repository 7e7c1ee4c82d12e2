//! Chebyshev–Gauss–Lobatto collocation on `[a, b]`.
//!
//! ```text
//! x_j = cos(π j/N),  j = 0 … N         (x_0 = 1, x_N = −1)
//! D_ij = (c_i/c_j) (−1)^{i+j}/(x_i − x_j),   i ≠ j,   c_0 = c_N = 2, else 1
//! D_ii = −Σ_{j≠i} D_ij                   (negative-sum trick: exact on constants)
//! r_j = (a + b)/2 + (b − a) x_j/2,       d/dr = (2/(b − a)) d/dx
//! ```
//!
//! # References
//! L. N. Trefethen, *Spectral Methods in MATLAB* (SIAM, 2000), ch. 6
//! (`cheb.m`); R. Baltensperger and M. R. Trummer, SIAM J. Sci. Comput. 24,
//! 1465 (2003) — the negative-sum diagonal.
use faer::Mat;
use std::f64::consts::PI;

/// Collocation nodes on `[a, b]` (decreasing from `b` to `a`) and the
/// first-derivative matrix with respect to `r`.
#[derive(Debug, Clone)]
pub struct Cheb {
    /// Nodes, `r[0] = b`, `r[N] = a`.
    pub r: Vec<f64>,
    /// `(N + 1) × (N + 1)` differentiation matrix in `r`.
    pub d: Mat<f64>,
}

impl Cheb {
    /// `N + 1` nodes on `[a, b]`; `n ≥ 2`, `a < b` (the caller validates).
    pub fn new(n: usize, a: f64, b: f64) -> Self {
        debug_assert!(n >= 2 && a < b);
        // sin form of x_i − x_j: accurate for the nodes next to ±1.
        let x: Vec<f64> = (0..=n).map(|j| (PI * j as f64 / n as f64).cos()).collect();
        let c = |i: usize| if i == 0 || i == n { 2.0 } else { 1.0 };
        let scale = 2.0 / (b - a);
        let mut d = Mat::<f64>::zeros(n + 1, n + 1);
        for i in 0..=n {
            let mut sum = 0.0;
            for j in 0..=n {
                if i != j {
                    let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
                    let th = PI / (2.0 * n as f64);
                    let dx =
                        -2.0 * (th * (i + j) as f64).sin() * (th * (i as f64 - j as f64)).sin();
                    let v = c(i) / c(j) * sign / dx;
                    d[(i, j)] = v * scale;
                    sum += v * scale;
                }
            }
            d[(i, i)] = -sum;
        }
        let r = x
            .iter()
            .map(|&x| 0.5 * (a + b) + 0.5 * (b - a) * x)
            .collect();
        Self { r, d }
    }

    /// Number of nodes `N + 1`.
    pub fn len(&self) -> usize {
        self.r.len()
    }

    /// Never empty (at least three nodes).
    pub fn is_empty(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differentiates_polynomials_exactly_and_smooth_functions_spectrally() {
        let c = Cheb::new(12, 1.0, 3.0);
        // x^5 exactly (degree ≤ N).
        for i in 0..c.len() {
            let d: f64 = (0..c.len()).map(|j| c.d[(i, j)] * c.r[j].powi(5)).sum();
            assert!(
                (d - 5.0 * c.r[i].powi(4)).abs() < 1e-10 * 81.0 * 5.0,
                "node {i}"
            );
        }
        let c = Cheb::new(32, 1.0, 3.0);
        for i in 0..c.len() {
            let d: f64 = (0..c.len()).map(|j| c.d[(i, j)] * c.r[j].sin()).sum();
            assert!((d - c.r[i].cos()).abs() < 1e-12, "node {i}");
        }
        assert_eq!(c.r[0], 3.0);
        assert!((c.r[32] - 1.0).abs() < 1e-15);
    }
}
