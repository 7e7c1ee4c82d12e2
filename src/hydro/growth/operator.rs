//! The linearised equations on the Chebyshev grid: base-state coefficients,
//! the operator `A` and mass matrix `B` of `A x = γ B x`, the boundary rows,
//! and the reduction to a standard eigenproblem.
//!
//! Unknowns per node: `n₁, T₁, u_r, w` with `u_θ = i w` (this makes the
//! operator real, so eigenvalues are real or complex-conjugate pairs).
//! With `p₁ = p_n n₁ + p_T T₁`, `κ₁ = κ_n n₁ + κ_T T₁`, `I₁ = I_n n₁ + I_T T₁`
//! and the base state's `η, ζ, κ, p₀, T₀' = dT₀/dr`:
//!
//! ```text
//! e_rr = u_r',  e_θθ = (u_r − k w)/r,  div = e_rr + e_θθ,  s = w' − w/r + k u_r/r
//! τ_rr = η (e_rr − e_θθ) + ζ div,   τ_θθ = η (e_θθ − e_rr) + ζ div,   τ_rθ = i η s
//!
//! γ n₁      = −(1/r)(r n₀ u_r)' + (k/r) n₀ w
//! γ n₀ u_r  = −p₁' + (1/r)(r τ_rr)' − (k/r) η s − τ_θθ/r
//! γ n₀ w    = −(k/r) p₁ + (1/r²)(r² η s)' + (k/r) τ_θθ
//! γ n₀ T₁   = −n₀ T₀' u_r − p₀ div + (1/r)(r (κ₀ T₁' + κ₁ T₀'))' − (k²/r²) κ₀ T₁ − I₁
//! ```
//!
//! The fluxes are differentiated as products on the grid (flux form), so
//! no derivative of a closure along r is needed.
use super::cheb::Cheb;
use super::transport;
use crate::hydro::annular::{AnnularState, WallSetting};
use crate::hydro::constitutive::Henderson;
use crate::units::N_CLOSE;
use faer::Mat;

/// Base-state coefficients at one node (MD units).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    pub r: f64,
    pub n: f64,
    pub t: f64,
    pub dt: f64,
    pub p: f64,
    pub p_n: f64,
    pub p_t: f64,
    pub kappa: f64,
    pub kappa_n: f64,
    pub kappa_t: f64,
    pub i_n: f64,
    pub i_t: f64,
    pub eta: f64,
    pub zeta: f64,
}

/// Base-state coefficients on the nodes `r̂_j` (hydrostatic units of `R`),
/// with the pressure scale `P = p_scaled` (the ideal wall's
/// `state.pressure()`, or the jump model's):
///
/// ```text
/// n₀ = n_c/z,   T₀ = P z/(1 + 2G(z)),   dT₀/dr = P z' (1 + 2G − 2zG')/(R (1 + 2G)²)
/// ```
pub(crate) fn base_nodes(
    state: &AnnularState,
    p_scaled: f64,
    r_unit: f64,
    one_minus_mu: f64,
    rhat: &[f64],
) -> Vec<Node> {
    let h = Henderson::of(state.params());
    rhat.iter()
        .map(|&rh| {
            let (z, dz) = (state.z(rh), state.dz(rh));
            let one2g = 1.0 + 2.0 * h.g(z);
            let n = N_CLOSE / z;
            let t = p_scaled * z / one2g;
            let dt = p_scaled * dz * (one2g - 2.0 * z * h.dg_dz(z)) / (one2g * one2g) / r_unit;
            let (p, p_n, p_t) = transport::partials(|a, b| transport::pressure(&h, a, b), n, t);
            let (kappa, kappa_n, kappa_t) =
                transport::partials(|a, b| transport::conductivity(&h, a, b), n, t);
            let (_, i_n, i_t) =
                transport::partials(|a, b| transport::loss_rate(&h, a, b, one_minus_mu), n, t);
            Node {
                r: rh * r_unit,
                n,
                t,
                dt,
                p,
                p_n,
                p_t,
                kappa,
                kappa_n,
                kappa_t,
                i_n,
                i_t,
                eta: transport::shear_viscosity(&h, n, t),
                zeta: transport::bulk_viscosity(&h, n, t),
            }
        })
        .collect()
}

/// The wall conditions beyond the paper's ideal walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Walls {
    /// `1 − μ_w²` of the non-thermal wall (0: elastic). Its energy loss
    /// per unit length `D = (1 − μ_w²) p T^{1/2}/√(2π)` equals the heat
    /// flux into it ([`crate::hydro::wall`]).
    pub wall_loss: f64,
    /// The temperature jump at the thermal wall, if any.
    pub jump: Option<Jump>,
}

/// The Knudsen-layer condition at the thermal wall ([`crate::hydro::model`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Jump {
    /// Jump length ξ at the wall (d).
    pub xi: f64,
    /// `dξ/dn` at the wall (d³).
    pub dxi_dn: f64,
}

/// Field blocks of the unknown vector.
pub(crate) const N1: usize = 0;
pub(crate) const T1: usize = 1;
pub(crate) const UR: usize = 2;
pub(crate) const W: usize = 3;

/// The reduced standard eigenproblem `M x_k = γ x_k` on the kept unknowns,
/// and the map `x_b = X x_k` back to the eliminated boundary unknowns.
pub(crate) struct Reduced {
    pub m: Mat<f64>,
    pub x: Mat<f64>,
    pub kept: Vec<usize>,
    pub bnd: Vec<usize>,
    /// Full index of each row/column of the P_N – P_{N−2} system.
    pub map: Vec<usize>,
    /// Wall extrapolation weights of n₁ (`r[0]`, `r[N]`).
    pub ext: [Vec<f64>; 2],
    pub np: usize,
    pub size: usize,
}

/// Assemble `A`, `B` and the boundary rows, then eliminate the six
/// boundary unknowns (`T₁, u_r, w` at both walls).
///
/// Boundary conditions (each with its source in [`super`]'s docs):
/// thermal wall `T₁ = 0, u_r = 0, w = 0` (with `walls.jump`: the
/// linearised jump and Maxwell slip instead of `T₁ = 0`, `w = 0`);
/// elastic wall `u_r = 0`, `s = 0` (`τ_rθ = 0`), `κ₀T₁' + κ₁T₀' = 0` (no
/// heat flux; with `walls.wall_loss > 0` the flux is the wall's loss).
pub(crate) fn assemble(
    cheb: &Cheb,
    nodes: &[Node],
    k: f64,
    setting: WallSetting,
    walls: &Walls,
) -> Result<Reduced, String> {
    let np = cheb.len();
    let (thermal, elastic) = match setting {
        // r[0] = b = Ω R (outer), r[N] = a = R (inner).
        WallSetting::Main => (np - 1, 0),
        WallSetting::Swapped => (0, np - 1),
    };
    let mut op = Operator {
        a: Mat::<f64>::zeros(4 * np, 4 * np),
        bdiag: vec![0.0; 4 * np],
        d: &cheb.d,
        nodes,
        k,
        np,
    };
    for i in 0..np {
        op.continuity(i);
        if i == thermal || i == elastic {
            continue;
        }
        op.r_momentum(i);
        op.theta_momentum(i);
        op.energy(i);
    }
    op.wall_rows(thermal, elastic);
    // n_r of each wall: +1 at the outer wall r[0], −1 at the inner r[N].
    let outward = |i: usize| if i == 0 { 1.0 } else { -1.0 };
    if walls.wall_loss > 0.0 {
        op.lossy_wall_row(elastic, outward(elastic), walls.wall_loss);
    }
    if let Some(j) = walls.jump {
        op.jump_rows(thermal, outward(thermal), j);
    }
    reduce(op.a, &op.bdiag, np, thermal, elastic)
}

/// The full operator `A` and the diagonal of `B` while they are assembled,
/// one interior equation (one row) at a time.
struct Operator<'a> {
    a: Mat<f64>,
    bdiag: Vec<f64>,
    d: &'a Mat<f64>,
    nodes: &'a [Node],
    k: f64,
    np: usize,
}

impl Operator<'_> {
    /// `γ n₁ = −(1/r)(r n₀ u_r)' + (k/r) n₀ w` (all nodes).
    fn continuity(&mut self, i: usize) {
        let (np, k, d, nodes) = (self.np, self.k, self.d, self.nodes);
        let idx = |f: usize, j: usize| f * np + j;
        let ni = &nodes[i];
        let ri = ni.r;
        let row = idx(N1, i);
        self.bdiag[row] = 1.0;
        for j in 0..np {
            self.a[(row, idx(UR, j))] -= d[(i, j)] * nodes[j].r * nodes[j].n / ri;
        }
        self.a[(row, idx(W, i))] += k * ni.n / ri;
    }

    /// `γ n₀ u_r = −p₁' + (1/r)(r τ_rr)' − (k/r) η s − τ_θθ/r`.
    fn r_momentum(&mut self, i: usize) {
        let (np, k, d, nodes) = (self.np, self.k, self.d, self.nodes);
        let idx = |f: usize, j: usize| f * np + j;
        let ni = &nodes[i];
        let ri = ni.r;
        let row = idx(UR, i);
        self.bdiag[row] = ni.n;
        for j in 0..np {
            let dij = d[(i, j)];
            self.a[(row, idx(N1, j))] -= dij * nodes[j].p_n;
            self.a[(row, idx(T1, j))] -= dij * nodes[j].p_t;
            // (1/r_i) D_ij r_j τ_rr,j ;  τ_rr = η(e_rr − e_θθ) + ζ div
            let nj = &nodes[j];
            let c = dij * nj.r / ri;
            // e_rr_j = Σ_l D_jl ur_l ; e_θθ_j = (ur_j − k w_j)/r_j
            for l in 0..np {
                self.a[(row, idx(UR, l))] += c * (nj.eta + nj.zeta) * d[(j, l)];
            }
            self.a[(row, idx(UR, j))] += c * (nj.zeta - nj.eta) / nj.r;
            self.a[(row, idx(W, j))] += c * (nj.eta - nj.zeta) * k / nj.r;
        }
        // − (k/r) η s, s = k ur/r + w' − w/r
        let ck = -k * ni.eta / ri;
        self.a[(row, idx(UR, i))] += ck * k / ri;
        self.a[(row, idx(W, i))] -= ck / ri;
        for j in 0..np {
            self.a[(row, idx(W, j))] += ck * d[(i, j)];
        }
        self.tau_thetatheta(row, i, -1.0 / ri);
    }

    /// `γ n₀ w = −(k/r) p₁ + (1/r²)(r² η s)' + (k/r) τ_θθ`.
    fn theta_momentum(&mut self, i: usize) {
        let (np, k, d, nodes) = (self.np, self.k, self.d, self.nodes);
        let idx = |f: usize, j: usize| f * np + j;
        let ni = &nodes[i];
        let ri = ni.r;
        let row = idx(W, i);
        self.bdiag[row] = ni.n;
        self.a[(row, idx(N1, i))] -= k / ri * ni.p_n;
        self.a[(row, idx(T1, i))] -= k / ri * ni.p_t;
        for j in 0..np {
            // (1/r_i²) D_ij r_j² η_j s_j
            let nj = &nodes[j];
            let c = d[(i, j)] * nj.r * nj.r * nj.eta / (ri * ri);
            self.a[(row, idx(UR, j))] += c * k / nj.r;
            self.a[(row, idx(W, j))] -= c / nj.r;
            for l in 0..np {
                self.a[(row, idx(W, l))] += c * d[(j, l)];
            }
        }
        self.tau_thetatheta(row, i, k / ri);
    }

    /// `c τ_θθ` at node `i` into `row`, `τ_θθ = η(e_θθ − e_rr) + ζ div`.
    fn tau_thetatheta(&mut self, row: usize, i: usize, c: f64) {
        let (np, k, d) = (self.np, self.k, self.d);
        let idx = |f: usize, j: usize| f * np + j;
        let ni = &self.nodes[i];
        let ri = ni.r;
        for j in 0..np {
            self.a[(row, idx(UR, j))] += c * (ni.zeta - ni.eta) * d[(i, j)];
        }
        self.a[(row, idx(UR, i))] += c * (ni.eta + ni.zeta) / ri;
        self.a[(row, idx(W, i))] -= c * (ni.eta + ni.zeta) * k / ri;
    }

    /// `γ n₀ T₁ = −n₀ T₀' u_r − p₀ div + (1/r)(r (κ₀ T₁' + κ₁ T₀'))' − (k²/r²) κ₀ T₁ − I₁`.
    fn energy(&mut self, i: usize) {
        let (np, k, d, nodes) = (self.np, self.k, self.d, self.nodes);
        let idx = |f: usize, j: usize| f * np + j;
        let ni = &nodes[i];
        let ri = ni.r;
        let row = idx(T1, i);
        self.bdiag[row] = ni.n;
        self.a[(row, idx(UR, i))] -= ni.n * ni.dt;
        // − p₀ div
        for j in 0..np {
            self.a[(row, idx(UR, j))] -= ni.p * d[(i, j)];
        }
        self.a[(row, idx(UR, i))] -= ni.p / ri;
        self.a[(row, idx(W, i))] += ni.p * k / ri;
        // (1/r_i) D_ij r_j (κ_j D_jl T_l + κ_T,j T0'_j T_j + κ_n,j T0'_j n_j)
        for j in 0..np {
            let nj = &nodes[j];
            let c = d[(i, j)] * nj.r / ri;
            for l in 0..np {
                self.a[(row, idx(T1, l))] += c * nj.kappa * d[(j, l)];
            }
            self.a[(row, idx(T1, j))] += c * nj.kappa_t * nj.dt;
            self.a[(row, idx(N1, j))] += c * nj.kappa_n * nj.dt;
        }
        self.a[(row, idx(T1, i))] -= k * k / (ri * ri) * ni.kappa + ni.i_t;
        self.a[(row, idx(N1, i))] -= ni.i_n;
    }

    /// Thermal wall `T₁ = u_r = w = 0`; elastic wall `u_r = 0`,
    /// `s = w' − w/r + k u_r/r = 0`, `κ₀T₁' + κ₁T₀' = 0`.
    fn wall_rows(&mut self, thermal: usize, elastic: usize) {
        let (np, k, d) = (self.np, self.k, self.d);
        let idx = |f: usize, j: usize| f * np + j;
        for f in [T1, UR, W] {
            let t = idx(f, thermal);
            self.a[(t, t)] = 1.0;
        }
        let e = idx(UR, elastic);
        self.a[(e, e)] = 1.0;
        let ne = &self.nodes[elastic];
        let row = idx(W, elastic);
        for j in 0..np {
            self.a[(row, idx(W, j))] += d[(elastic, j)];
        }
        self.a[(row, idx(W, elastic))] -= 1.0 / ne.r;
        self.a[(row, idx(UR, elastic))] += k / ne.r;
        let row = idx(T1, elastic);
        for j in 0..np {
            self.a[(row, idx(T1, j))] += ne.kappa * d[(elastic, j)];
        }
        self.a[(row, idx(T1, elastic))] += ne.kappa_t * ne.dt;
        self.a[(row, idx(N1, elastic))] += ne.kappa_n * ne.dt;
    }
}

impl Operator<'_> {
    /// The inelastic wall's energy condition `−n_r κ T' = D(p, T)`,
    /// `D = (1 − μ_w²) p T^{1/2}/√(2π)`, linearised and divided by `n_r`:
    /// `κ₀T₁' + κ₁T₀' + n_r [(D/p) p₁ + (D/2T) T₁] = 0` (the terms added to
    /// the elastic wall's row).
    fn lossy_wall_row(&mut self, wall: usize, n_r: f64, loss: f64) {
        let np = self.np;
        let idx = |f: usize, j: usize| f * np + j;
        let nw = &self.nodes[wall];
        let d = loss * nw.p * nw.t.sqrt() / (2.0 * std::f64::consts::PI).sqrt();
        let row = idx(T1, wall);
        self.a[(row, idx(N1, wall))] += n_r * d / nw.p * nw.p_n;
        self.a[(row, idx(T1, wall))] += n_r * (d / nw.p * nw.p_t + d / (2.0 * nw.t));
    }

    /// The thermal wall with the Knudsen layer, replacing `T₁ = 0` and
    /// `w = 0`: the linearised jump `T − T_w = −ξ ∂T/∂n` (`∂/∂n = n_r ∂/∂r`,
    /// ξ a function of n only), `T₁ + n_r (ξ T₁' + ξ_n T₀' n₁) = 0`, and
    /// Maxwell's slip with full accommodation, `u_θ = −n_r ℓ_s τ_rθ/η`:
    /// `w + n_r ℓ_s (w' − w/r + k u_r/r) = 0`, `ℓ_s = η/(2j)` with the wall
    /// collision rate `j = (p/T)√(T/2π)` (J. C. Maxwell, Phil. Trans. R.
    /// Soc. 170, 231 (1879), the tangential-momentum balance of incoming and
    /// diffusely re-emitted disks, written with the model's own η as ξ is
    /// with its κ; ℓ_s is the mean free path 1/(2√2 n) in the dilute limit).
    fn jump_rows(&mut self, wall: usize, n_r: f64, jump: Jump) {
        let (np, k, d) = (self.np, self.k, self.d);
        let idx = |f: usize, j: usize| f * np + j;
        let nw = self.nodes[wall];
        let row = idx(T1, wall);
        for j in 0..np {
            self.a[(row, idx(T1, j))] += n_r * jump.xi * d[(wall, j)];
        }
        self.a[(row, idx(N1, wall))] += n_r * jump.dxi_dn * nw.dt;
        let slip = nw.eta * (2.0 * std::f64::consts::PI * nw.t).sqrt() / (2.0 * nw.p);
        let row = idx(W, wall);
        for j in 0..np {
            self.a[(row, idx(W, j))] += n_r * slip * d[(wall, j)];
        }
        self.a[(row, idx(W, wall))] -= n_r * slip / nw.r;
        self.a[(row, idx(UR, wall))] += n_r * slip * k / nw.r;
    }
}

/// Reduce the assembled `A x = γ B x` (`B` diagonal) to the P_N – P_{N−2}
/// system and eliminate the six boundary unknowns.
fn reduce(
    a: Mat<f64>,
    bdiag: &[f64],
    np: usize,
    thermal: usize,
    elastic: usize,
) -> Result<Reduced, String> {
    let size = 4 * np;
    let idx = |f: usize, j: usize| f * np + j;
    // P_N – P_{N−2}: n₁ is a polynomial of degree N − 2, fixed by its
    // values at the N − 1 interior nodes and extrapolated to the walls;
    // continuity is collocated at the interior nodes only. With n₁ of the
    // same degree as the velocity, the alternating mode T_N(x) (whose
    // derivative vanishes at every interior Gauss–Lobatto node) is a
    // spurious, nearly neutral pressure mode whose rate tends to 0 as N grows.
    let ext = wall_extrapolation(np);
    let first = idx(N1, 0);
    let last = idx(N1, np - 1);
    let map: Vec<usize> = (0..size).filter(|&i| i != first && i != last).collect();
    let rsize = map.len();
    let mut ar = Mat::<f64>::zeros(rsize, rsize);
    let mut brd = vec![0.0; rsize];
    for (p, &row) in map.iter().enumerate() {
        brd[p] = bdiag[row];
        for (q, &col) in map.iter().enumerate() {
            let mut v = a[(row, col)];
            if (1..np - 1).contains(&(col % np)) && col / np == N1 {
                let m = col % np - 1;
                v += a[(row, first)] * ext[0][m] + a[(row, last)] * ext[1][m];
            }
            ar[(p, q)] = v;
        }
    }
    let pos = |full: usize| map.iter().position(|&i| i == full).expect("kept index");
    let mut bnd = Vec::with_capacity(6);
    for f in [T1, UR, W] {
        bnd.push(pos(idx(f, thermal)));
        bnd.push(pos(idx(f, elastic)));
    }
    let kept: Vec<usize> = (0..rsize).filter(|i| !bnd.contains(i)).collect();
    // X = −C_b⁻¹ C_k (6 × m), by Gaussian elimination with partial pivoting.
    let nb = bnd.len();
    let m = kept.len();
    let mut cb = Mat::<f64>::zeros(nb, nb);
    let mut ck = Mat::<f64>::zeros(nb, m);
    for (p, &row) in bnd.iter().enumerate() {
        for (q, &col) in bnd.iter().enumerate() {
            cb[(p, q)] = ar[(row, col)];
        }
        for (q, &col) in kept.iter().enumerate() {
            ck[(p, q)] = -ar[(row, col)];
        }
    }
    let x = solve_small(cb, ck)?;
    let mut mm = Mat::<f64>::zeros(m, m);
    for (p, &row) in kept.iter().enumerate() {
        let inv = 1.0 / brd[row];
        for (q, &col) in kept.iter().enumerate() {
            let mut v = ar[(row, col)];
            for (s, &b) in bnd.iter().enumerate() {
                v += ar[(row, b)] * x[(s, q)];
            }
            mm[(p, q)] = v * inv;
        }
    }
    Ok(Reduced {
        m: mm,
        x,
        kept,
        bnd,
        map,
        ext,
        np,
        size,
    })
}

/// Lagrange extrapolation of a polynomial of degree `N − 2` from its values
/// at the interior Chebyshev nodes `x_1 … x_{N−1}` to `x_0 = 1` and
/// `x_N = −1` (barycentric weights).
fn wall_extrapolation(np: usize) -> [Vec<f64>; 2] {
    let n = np - 1;
    let x: Vec<f64> = (1..n)
        .map(|j| (std::f64::consts::PI * j as f64 / n as f64).cos())
        .collect();
    let w: Vec<f64> = (0..x.len())
        .map(|m| {
            1.0 / (0..x.len())
                .filter(|&l| l != m)
                .map(|l| x[m] - x[l])
                .product::<f64>()
        })
        .collect();
    let at = |xe: f64| {
        let terms: Vec<f64> = (0..x.len()).map(|m| w[m] / (xe - x[m])).collect();
        let sum: f64 = terms.iter().sum();
        terms.iter().map(|t| t / sum).collect::<Vec<f64>>()
    };
    [at(1.0), at(-1.0)]
}

impl Reduced {
    /// The full unknown vector (`n₁, T₁, u_r, w` at every node) of an
    /// eigenvector given on the kept unknowns.
    pub fn expand(&self, kept: &[faer::c64]) -> Vec<faer::c64> {
        let zero = faer::c64::new(0.0, 0.0);
        let mut red = vec![zero; self.map.len()];
        for (q, &col) in self.kept.iter().enumerate() {
            red[col] = kept[q];
        }
        for (s, &b) in self.bnd.iter().enumerate() {
            red[b] = (0..self.kept.len()).fold(zero, |acc, q| acc + kept[q] * self.x[(s, q)]);
        }
        let mut full = vec![zero; self.size];
        for (p, &i) in self.map.iter().enumerate() {
            full[i] = red[p];
        }
        let np = self.np;
        for (e, wall) in [(0usize, N1 * np), (1, N1 * np + np - 1)] {
            full[wall] =
                (1..np - 1).fold(zero, |acc, j| acc + full[N1 * np + j] * self.ext[e][j - 1]);
        }
        full
    }
}

/// `C⁻¹ R` for a small square `C` (Gaussian elimination, partial pivoting).
fn solve_small(mut c: Mat<f64>, mut rhs: Mat<f64>) -> Result<Mat<f64>, String> {
    let n = c.nrows();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&a, &b| c[(a, col)].abs().total_cmp(&c[(b, col)].abs()))
            .expect("non-empty");
        if c[(piv, col)].abs() < 1e-300 {
            return Err("singular boundary block".into());
        }
        for j in 0..n {
            let t = c[(col, j)];
            c[(col, j)] = c[(piv, j)];
            c[(piv, j)] = t;
        }
        for j in 0..rhs.ncols() {
            let t = rhs[(col, j)];
            rhs[(col, j)] = rhs[(piv, j)];
            rhs[(piv, j)] = t;
        }
        for i in 0..n {
            if i != col {
                let f = c[(i, col)] / c[(col, col)];
                if f != 0.0 {
                    for j in 0..n {
                        c[(i, j)] -= f * c[(col, j)];
                    }
                    for j in 0..rhs.ncols() {
                        rhs[(i, j)] -= f * rhs[(col, j)];
                    }
                }
            }
        }
    }
    for i in 0..n {
        let p = c[(i, i)];
        for j in 0..rhs.ncols() {
            rhs[(i, j)] /= p;
        }
    }
    Ok(rhs)
}
