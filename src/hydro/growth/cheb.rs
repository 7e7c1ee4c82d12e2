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

/// An interior front that a mapped grid resolves: its position and
/// width in r.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Front {
    /// Where the nodes cluster.
    pub centre: f64,
    /// The width ε of the clustering.
    pub width: f64,
}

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

    /// `N + 1` nodes on `[a, b]` through the Bayliss–Turkel map, which
    /// clusters them at an interior front at `front.centre` of width
    /// `front.width` (both in r):
    ///
    /// ```text
    /// r(x) = r_c + ε tan(λ (x − x₀)),   λ = (atan A + atan B)/2,   x₀ = 1 − atan(B)/λ
    /// A = (r_c − a)/ε,   B = (b − r_c)/ε,   dr/dx = ελ (1 + ((r − r_c)/ε)²)
    /// ```
    /// The unknowns stay polynomials in x, so `d/dr = (dx/dr) d/dx` keeps
    /// spectral accuracy for functions smooth in x (A. Bayliss and
    /// E. Turkel, J. Comput. Phys. 101, 349 (1992)). `a < r_c < b`, `ε > 0`
    /// (the caller validates).
    pub fn mapped(n: usize, a: f64, b: f64, front: Front) -> Self {
        let plain = Self::new(n, -1.0, 1.0);
        let (rc, eps) = (front.centre, front.width);
        let (aa, bb) = ((rc - a) / eps, (b - rc) / eps);
        let lambda = 0.5 * (aa.atan() + bb.atan());
        let x0 = 1.0 - bb.atan() / lambda;
        let mut r: Vec<f64> = plain
            .r
            .iter()
            .map(|&x| rc + eps * (lambda * (x - x0)).tan())
            .collect();
        // The ends exactly (the map's round-off must not move the walls).
        r[0] = b;
        let last = r.len() - 1;
        r[last] = a;
        let mut d = plain.d;
        for (i, &ri) in r.iter().enumerate() {
            let u = (ri - rc) / eps;
            let dxdr = 1.0 / (eps * lambda * (1.0 + u * u));
            for j in 0..=n {
                d[(i, j)] *= dxdr;
            }
        }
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

    /// The mapped grid keeps the ends, clusters at the front and
    /// differentiates a steep tanh front that the plain grid of the same
    /// size cannot.
    #[test]
    fn mapped_grid_resolves_a_front() {
        let front = Front {
            centre: 2.8,
            width: 0.02,
        };
        let f = |r: f64| ((r - 2.8) / 0.02).tanh();
        let df = |r: f64| 1.0 / (0.02 * ((r - 2.8) / 0.02).cosh().powi(2));
        let err = |c: &Cheb| {
            (0..c.len())
                .map(|i| {
                    let d: f64 = (0..c.len()).map(|j| c.d[(i, j)] * f(c.r[j])).sum();
                    (d - df(c.r[i])).abs()
                })
                .fold(0.0, f64::max)
        };
        let m = Cheb::mapped(64, 1.0, 3.0, front);
        assert_eq!((m.r[0], m.r[64]), (3.0, 1.0));
        assert!(m.r.windows(2).all(|w| w[0] > w[1]), "monotone nodes");
        let near = m.r.iter().filter(|r| (**r - 2.8).abs() < 0.1).count();
        assert!(near > 20, "{near} nodes near the front");
        let (e_map, e_plain) = (err(&m), err(&Cheb::new(64, 1.0, 3.0)));
        assert!(e_map < 1e-6 * 50.0 && e_plain > 1.0, "{e_map} {e_plain}");
    }
}
