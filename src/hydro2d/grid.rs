//! The polar grid and the conservative (finite-volume) discretisation of
//! the density equation on the mirror-symmetric half annulus.
//!
//! ```text
//! ∇·[F(Z)∇Z] = ΛQ(Z)                 1 ≤ r ≤ Ω, 0 ≤ θ ≤ π, Z(r, θ) = Z(r, −θ)
//! Z = z_t (free constant)            on the thermal wall
//! F(Z) ∂Z/∂n = −β_w h(Z)             on the non-thermal wall (0: elastic)
//! ∂Z/∂θ = 0                          at θ = 0, π (mirror symmetry)
//! ∫₀^{2π}∫₁^Ω Z⁻¹ r dr dθ = π f (Ω² − 1)
//! ```
//!
//! Nodes `r_i = 1 + i h` (`i = 0..=n_r`), `θ_j = j Δθ` (`j = 0..=n_θ`,
//! `Δθ = π/n_θ`), vertex-centred control volumes (half cells on the walls
//! and at θ = 0, π). The flux balance of the cell of node (i, j) divided by
//! its area `a_ij = Δθ_j ∫ r dr`:
//!
//! ```text
//! R_ij = (1/a_ij) Σ_faces c F̄ (Z_nb − Z_ij) − ΛQ(Z_ij)
//! radial face  r_{i±½}:  c = r_{i±½} Δθ_j / h
//! angular face θ_{j±½}:  c = (∫ dr/r over the cell) / Δθ
//! F̄ = (F(Z_ij) + F(Z_nb))/2
//! wall face r_w (non-thermal row): −(r_w/∫r dr) β_w h(Z_ij)
//! ```
//! The wall face carries the inelastic wall's energy condition
//! ([`crate::hydro::wall`]: `h = √(Z/(1 + 2G))`, `β_w = (1 − μ_w²)R/(2√2)`);
//! it is not added at all for the elastic wall (β_w = 0), which keeps the
//! elastic discretisation bitwise.
//! second order in h and Δθ. The thermal-wall row of nodes is not an
//! unknown: its value is the single unknown `z_t`. The unknown vector is
//! `x = [Z at the non-thermal nodes (row-major: i outer, j inner), z_t]`.
//!
//! The normalisation uses the same control volumes (second order):
//! `f = Σ a_ij/Z_ij / Σ a_ij`.
//!
//! # References
//! The paper, Section II, eqs. (density_eq), (boundary), (norma), (spectral).
use crate::InvalidParameter;
use crate::hydro::constitutive::{Henderson, Z_STAR};
use crate::hydro::{HydroError, HydroParams, WallSetting};
use std::f64::consts::PI;

/// Smallest number of radial intervals.
pub const NR_MIN: usize = 4;
/// Smallest number of angular intervals on [0, π].
pub const NT_MIN: usize = 4;
/// Largest number of intervals in either direction.
pub const N_MAX: usize = 2048;

/// A tridiagonal radial system (see [`Grid::radial_system`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RadialSystem {
    /// The residual `R_i`.
    pub residual: Vec<f64>,
    /// Sub-diagonal (`lower[0]` unused).
    pub lower: Vec<f64>,
    /// Diagonal.
    pub diag: Vec<f64>,
    /// Super-diagonal (`upper[n−1]` unused).
    pub upper: Vec<f64>,
    /// `∂R/∂z_t` of the row next to the thermal wall (its index in the rows, value).
    pub thermal_coupling: (usize, f64),
}

/// A polar grid on the half annulus with its discretisation coefficients.
#[derive(Debug, Clone)]
pub struct Grid {
    params: HydroParams,
    /// The closure of `params` (the coefficient c of G̃, [`Henderson::of`]).
    closure: Henderson,
    nr: usize,
    nt: usize,
    h: f64,
    dth: f64,
    r: Vec<f64>,
    /// `∫ r dr` over the radial extent of the cell of row i.
    area_r: Vec<f64>,
    /// `∫ dr/r` over the radial extent of the cell of row i.
    log_r: Vec<f64>,
    /// `Δθ_j` (half at the ends).
    wt: Vec<f64>,
    total_area: f64,
}

/// Check a grid size: `NR_MIN ≤ nr ≤ N_MAX`, `NT_MIN ≤ nt ≤ N_MAX`.
///
/// # Errors
/// [`HydroError::Invalid`] naming the count and its range.
pub fn check_size(nr: usize, nt: usize) -> Result<(), HydroError> {
    for (name, n, lo) in [
        (crate::Param::Nr, nr, NR_MIN),
        (crate::Param::Ntheta, nt, NT_MIN),
    ] {
        if !(lo..=N_MAX).contains(&n) {
            return Err(
                InvalidParameter::new(name.clone(), n, format!("{lo} ≤ {name} ≤ {N_MAX}")).into(),
            );
        }
    }
    Ok(())
}

impl Grid {
    /// A grid of `nr` radial and `nt` angular intervals (on [0, π]).
    ///
    /// # Errors
    /// [`HydroError::Invalid`] (parameters `--nr`, `--ntheta`) unless
    /// `4 ≤ nr, nt ≤ 2048`, or for invalid `p`.
    pub fn new(p: &HydroParams, nr: usize, nt: usize) -> Result<Self, HydroError> {
        let p = *p;
        check_size(nr, nt)?;
        let h = (p.omega() - 1.0) / nr as f64;
        let dth = PI / nt as f64;
        let r: Vec<f64> = (0..=nr).map(|i| 1.0 + h * i as f64).collect();
        let lo = |i: usize| if i == 0 { r[0] } else { r[i] - 0.5 * h };
        let hi = |i: usize| if i == nr { r[nr] } else { r[i] + 0.5 * h };
        let area_r: Vec<f64> = (0..=nr)
            .map(|i| 0.5 * (hi(i).powi(2) - lo(i).powi(2)))
            .collect();
        let log_r: Vec<f64> = (0..=nr).map(|i| (hi(i) / lo(i)).ln()).collect();
        let wt: Vec<f64> = (0..=nt)
            .map(|j| if j == 0 || j == nt { 0.5 * dth } else { dth })
            .collect();
        let total_area = 0.5 * PI * (p.omega() * p.omega() - 1.0);
        Ok(Self {
            params: p,
            closure: Henderson::of(&p),
            nr,
            nt,
            h,
            dth,
            r,
            area_r,
            log_r,
            wt,
            total_area,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &HydroParams {
        &self.params
    }
    /// Radial intervals.
    pub fn nr(&self) -> usize {
        self.nr
    }
    /// Angular intervals on [0, π].
    pub fn nt(&self) -> usize {
        self.nt
    }
    /// Radius of row `i`.
    pub fn radius(&self, i: usize) -> f64 {
        self.r[i]
    }
    /// Angle of column `j`.
    pub fn angle(&self, j: usize) -> f64 {
        self.dth * j as f64
    }
    /// The row of nodes on the thermal wall (0 main, `nr` swapped).
    pub fn thermal_row(&self) -> usize {
        match self.params.setting() {
            WallSetting::Main => 0,
            WallSetting::Swapped => self.nr,
        }
    }
    /// The row of nodes on the non-thermal wall (`nr` main, 0 swapped).
    pub fn wall_row(&self) -> usize {
        self.nr - self.thermal_row()
    }
    /// The inelastic wall's face term of node row `i` and its derivative,
    /// `−(r_w/∫r dr) β_w (h, h')(z)`; `None` off the wall row or for the
    /// elastic wall.
    fn wall_term(&self, i: usize, z: f64) -> Option<(f64, f64)> {
        let beta = self.params.wall_loss();
        if i != self.wall_row() || beta == 0.0 {
            return None;
        }
        use crate::hydro::closure::Constitutive;
        let (h, h1, _) = self.closure.wall_h_jet(z);
        let c = -self.r[i] * beta / self.area_r[i];
        Some((c * h, c * h1))
    }
    /// Number of unknown node values (all rows but the thermal one).
    pub fn node_unknowns(&self) -> usize {
        self.nr * (self.nt + 1)
    }
    /// Length of the unknown vector `x` (node values and `z_t`).
    pub fn unknowns(&self) -> usize {
        self.node_unknowns() + 1
    }
    /// Index of `z_t` in `x`.
    pub fn zt_index(&self) -> usize {
        self.node_unknowns()
    }
    /// Index in `x` of the value at node (i, j): `z_t` on the thermal row.
    pub fn column(&self, i: usize, j: usize) -> usize {
        let it = self.thermal_row();
        if i == it {
            return self.zt_index();
        }
        let row = if it == 0 { i - 1 } else { i };
        row * (self.nt + 1) + j
    }
    /// Equation index of node (i, j) (not on the thermal row).
    fn equation(&self, i: usize, j: usize) -> usize {
        self.column(i, j)
    }

    /// All node values `Z_ij` (row-major, `(nr+1)(nt+1)`) of `x`.
    pub fn nodes(&self, x: &[f64]) -> Vec<f64> {
        let w = self.nt + 1;
        let mut z = vec![0.0; (self.nr + 1) * w];
        for i in 0..=self.nr {
            for j in 0..=self.nt {
                z[i * w + j] = x[self.column(i, j)];
            }
        }
        z
    }

    /// The unknown vector of node values given by `z(r, θ)` on the non-thermal
    /// nodes and `zt`.
    pub fn sample(&self, z: impl Fn(f64, f64) -> f64, zt: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.unknowns()];
        let it = self.thermal_row();
        for i in (0..=self.nr).filter(|&i| i != it) {
            for j in 0..=self.nt {
                x[self.column(i, j)] = z(self.r[i], self.angle(j));
            }
        }
        x[self.zt_index()] = zt;
        x
    }

    /// Check that every node value is a finite density below close packing.
    ///
    /// # Errors
    /// [`HydroError::Unresolvable`] naming the first bad node.
    pub fn check_physical(&self, x: &[f64]) -> Result<(), HydroError> {
        match x.iter().position(|z| !(z.is_finite() && *z > Z_STAR)) {
            None => Ok(()),
            Some(k) => Err(HydroError::Unresolvable {
                what: "2-D steady state".to_string(),
                reason: format!(
                    "Z = {} at unknown {k} is not a finite inverse density above Z* = π/(2√3)",
                    x[k]
                ),
            }),
        }
    }

    /// Coefficient of the radial face between rows `i` and `i + 1`, per unit
    /// `Δθ_j`, divided by the row area factor of row `k`.
    fn radial_coef(&self, i: usize) -> f64 {
        (self.r[i] + 0.5 * self.h) / self.h
    }

    /// The discrete residual `R_ij` at every non-thermal node (length
    /// [`Self::node_unknowns`]); see the module docs.
    pub fn residual(&self, x: &[f64]) -> Vec<f64> {
        let (nr, nt, w) = (self.nr, self.nt, self.nt + 1);
        let z = self.nodes(x);
        let fz: Vec<f64> = z.iter().map(|&v| self.closure.f_total(v)).collect();
        let lam = self.params.lambda();
        let it = self.thermal_row();
        let mut out = vec![0.0; self.node_unknowns()];
        for i in (0..=nr).filter(|&i| i != it) {
            let ar = self.area_r[i];
            let ang = self.log_r[i] / self.dth;
            for j in 0..=nt {
                let k = i * w + j;
                let mut s = 0.0;
                let mut face = |nb: usize, c: f64| s += c * 0.5 * (fz[k] + fz[nb]) * (z[nb] - z[k]);
                if i > 0 {
                    face(k - w, self.radial_coef(i - 1) / ar);
                }
                if i < nr {
                    face(k + w, self.radial_coef(i) / ar);
                }
                let ca = ang / (ar * self.wt[j]);
                if j > 0 {
                    face(k - 1, ca);
                }
                if j < nt {
                    face(k + 1, ca);
                }
                if let Some((wall, _)) = self.wall_term(i, z[k]) {
                    s += wall;
                }
                out[self.equation(i, j)] = s - lam * self.closure.q(z[k]);
            }
        }
        out
    }

    /// The Jacobian `∂R/∂x` as `(row, column, value)` triplets (analytic,
    /// from F' and Q'); no duplicate positions.
    pub fn jacobian(&self, x: &[f64], out: &mut Vec<(usize, usize, f64)>) {
        let (nr, nt, w) = (self.nr, self.nt, self.nt + 1);
        let z = self.nodes(x);
        let fz: Vec<f64> = z.iter().map(|&v| self.closure.f_total(v)).collect();
        let fp: Vec<f64> = z.iter().map(|&v| self.closure.df_dz(v)).collect();
        let lam = self.params.lambda();
        let it = self.thermal_row();
        for i in (0..=nr).filter(|&i| i != it) {
            let ar = self.area_r[i];
            let ang = self.log_r[i] / self.dth;
            for j in 0..=nt {
                let k = i * w + j;
                let row = self.equation(i, j);
                let mut diag = -lam * self.closure.dq_dz(z[k]);
                let mut face = |nb: usize, inb: usize, jnb: usize, c: f64| {
                    let fbar = 0.5 * (fz[k] + fz[nb]);
                    let dzv = z[nb] - z[k];
                    diag += c * (0.5 * fp[k] * dzv - fbar);
                    out.push((row, self.column(inb, jnb), c * (0.5 * fp[nb] * dzv + fbar)));
                };
                if i > 0 {
                    face(k - w, i - 1, j, self.radial_coef(i - 1) / ar);
                }
                if i < nr {
                    face(k + w, i + 1, j, self.radial_coef(i) / ar);
                }
                let ca = ang / (ar * self.wt[j]);
                if j > 0 {
                    face(k - 1, i, j - 1, ca);
                }
                if j < nt {
                    face(k + 1, i, j + 1, ca);
                }
                if let Some((_, d_wall)) = self.wall_term(i, z[k]) {
                    diag += d_wall;
                }
                out.push((row, row, diag));
            }
        }
    }

    /// The normalisation `f = Σ a_ij/Z_ij / Σ a_ij` (paper eq. (norma)).
    pub fn f_of(&self, x: &[f64]) -> f64 {
        let w = self.nt + 1;
        let z = self.nodes(x);
        let mut s = 0.0;
        for i in 0..=self.nr {
            for j in 0..=self.nt {
                s += self.area_r[i] * self.wt[j] / z[i * w + j];
            }
        }
        s / self.total_area
    }

    /// `∂f/∂x` (dense, length [`Self::unknowns`]).
    pub fn f_gradient(&self, x: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.unknowns()];
        for i in 0..=self.nr {
            for j in 0..=self.nt {
                let c = self.column(i, j);
                g[c] -= self.area_r[i] * self.wt[j] / (x[c] * x[c] * self.total_area);
            }
        }
        g
    }

    /// Weights of the discrete L² inner product `Σ a_ij u_ij v_ij / Σ a_ij`
    /// on the unknown vector (the thermal row's weight goes to `z_t`).
    pub fn l2_weights(&self) -> Vec<f64> {
        let mut g = vec![0.0; self.unknowns()];
        for i in 0..=self.nr {
            for j in 0..=self.nt {
                g[self.column(i, j)] += self.area_r[i] * self.wt[j] / self.total_area;
            }
        }
        g
    }

    /// `ν̂(θ_j) = ∫₁^Ω Z⁻¹ r dr` (paper, above eq. (nunorm)), per column.
    pub fn nu_hat(&self, x: &[f64]) -> Vec<f64> {
        let w = self.nt + 1;
        let z = self.nodes(x);
        (0..=self.nt)
            .map(|j| (0..=self.nr).map(|i| self.area_r[i] / z[i * w + j]).sum())
            .collect()
    }

    /// `A_1²/a_0²` of `ν̂(θ)` (paper eq. (spectral)); for a mirror-symmetric
    /// state `b_1 = 0` and, by the trapezoidal rule (exact for the
    /// trigonometric polynomials of degree < 2n_θ),
    ///
    /// ```text
    /// a_0 = (1/π) ∫₀^π ν̂ dθ,     a_1 = (2/π) ∫₀^π ν̂ cos θ dθ
    /// ```
    pub fn a1sq(&self, x: &[f64]) -> f64 {
        self.a1_over_a0(x).powi(2)
    }

    /// The signed `a_1/a_0` (see [`Self::a1sq`]): its sign tells the two
    /// mirror images of a pitchfork branch apart.
    pub fn a1_over_a0(&self, x: &[f64]) -> f64 {
        let nu = self.nu_hat(x);
        let (mut a0, mut a1) = (0.0, 0.0);
        for (j, v) in nu.iter().enumerate() {
            a0 += self.wt[j] * v / PI;
            a1 += 2.0 * self.wt[j] * v * self.angle(j).cos() / PI;
        }
        a1 / a0
    }

    /// The residual of the same discretisation on the full circle
    /// (`2n_θ` periodic columns, no symmetry used), with the state extended
    /// by `Z(r, 2π − θ) = Z(r, θ)`: the largest `|R|` over all nodes.
    pub fn full_circle_residual(&self, x: &[f64]) -> f64 {
        let (nr, nt) = (self.nr, self.nt);
        let n = 2 * nt;
        let half = self.nodes(x);
        let zf = |i: usize, j: usize| {
            let jj = if j <= nt { j } else { n - j };
            half[i * (nt + 1) + jj]
        };
        let lam = self.params.lambda();
        let it = self.thermal_row();
        let mut worst: f64 = 0.0;
        for i in (0..=nr).filter(|&i| i != it) {
            let ar = self.area_r[i];
            for j in 0..n {
                let zk = zf(i, j);
                let fk = self.closure.f_total(zk);
                let flux = |zn: f64, c: f64| c * 0.5 * (fk + self.closure.f_total(zn)) * (zn - zk);
                let mut s = 0.0;
                if i > 0 {
                    s += flux(zf(i - 1, j), (self.r[i] - 0.5 * self.h) * self.dth / self.h);
                }
                if i < nr {
                    s += flux(zf(i + 1, j), (self.r[i] + 0.5 * self.h) * self.dth / self.h);
                }
                let ca = self.log_r[i] / self.dth;
                s += flux(zf(i, (j + n - 1) % n), ca) + flux(zf(i, (j + 1) % n), ca);
                let wall = self.wall_term(i, zk).map_or(0.0, |(w, _)| w);
                worst = worst.max((s / (ar * self.dth) + wall - lam * self.closure.q(zk)).abs());
            }
        }
        worst
    }

    /// Scale of the residual: `max ΛQ(Z)` over the nodes of `x`.
    pub fn residual_scale(&self, x: &[f64]) -> f64 {
        self.nodes(x)
            .iter()
            .map(|&z| self.params.lambda() * self.closure.q(z))
            .fold(0.0, f64::max)
    }

    /// The rows of the radial (θ-independent) problem: all rows but the
    /// thermal one, in increasing `i`.
    pub fn radial_rows(&self) -> Vec<usize> {
        let it = self.thermal_row();
        (0..=self.nr).filter(|&i| i != it).collect()
    }

    /// The θ-independent unknown vector with row values `z_rows` (length
    /// `nr + 1`, the thermal row's value is `z_t`).
    pub fn from_rows(&self, z_rows: &[f64]) -> Vec<f64> {
        let zt = z_rows[self.thermal_row()];
        self.sample_rows(|i, _| z_rows[i], zt)
    }

    /// As [`Self::sample`], by node indices.
    pub fn sample_rows(&self, z: impl Fn(usize, usize) -> f64, zt: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.unknowns()];
        for i in self.radial_rows() {
            for j in 0..=self.nt {
                x[self.column(i, j)] = z(i, j);
            }
        }
        x[self.zt_index()] = zt;
        x
    }

    /// `(2 − 2 cos Δθ)/Δθ²`: the discrete `k²` of `cos(kθ)`, `k = 1`, under the
    /// angular second difference (exact eigenvector, `→ 1` as `Δθ → 0`).
    pub fn discrete_k1_squared(&self) -> f64 {
        (2.0 - 2.0 * self.dth.cos()) / (self.dth * self.dth)
    }

    /// The radial problem of θ-independent states at fixed `z_t`, and its
    /// linearisation for the perturbation `ξ_i cos(kθ)` with discrete
    /// wavenumber² `k2`:
    ///
    /// ```text
    /// R_i = (1/A_i)[c_{i-½} F̄ (Z_{i-1} − Z_i) + c_{i+½} F̄ (Z_{i+1} − Z_i)] − ΛQ(Z_i)
    /// M = ∂R/∂Z − k2 diag((∫dr/r)_i F(Z_i)/A_i)
    /// ```
    /// over [`Self::radial_rows`] (`z_rows` has all `nr + 1` rows).
    /// Returns `(R, lower, diagonal, upper)` of the tridiagonal `M`.
    pub fn radial_system(&self, z_rows: &[f64], k2: f64) -> RadialSystem {
        let rows = self.radial_rows();
        let n = rows.len();
        let lam = self.params.lambda();
        let mut s = RadialSystem {
            residual: vec![0.0; n],
            lower: vec![0.0; n],
            diag: vec![0.0; n],
            upper: vec![0.0; n],
            thermal_coupling: (0, 0.0),
        };
        for (a, &i) in rows.iter().enumerate() {
            let ar = self.area_r[i];
            let (zk, fk, fpk) = (
                z_rows[i],
                self.closure.f_total(z_rows[i]),
                self.closure.df_dz(z_rows[i]),
            );
            let mut res = -lam * self.closure.q(zk);
            let mut diag = -lam * self.closure.dq_dz(zk) - k2 * self.log_r[i] * fk / ar;
            for (nb, c) in [
                (
                    i.checked_sub(1),
                    if i > 0 {
                        self.radial_coef(i - 1) / ar
                    } else {
                        0.0
                    },
                ),
                (
                    (i < self.nr).then_some(i + 1),
                    if i < self.nr {
                        self.radial_coef(i) / ar
                    } else {
                        0.0
                    },
                ),
            ] {
                let Some(nb) = nb else { continue };
                let (zn, fnb, fpn) = (
                    z_rows[nb],
                    self.closure.f_total(z_rows[nb]),
                    self.closure.df_dz(z_rows[nb]),
                );
                let fbar = 0.5 * (fk + fnb);
                res += c * fbar * (zn - zk);
                diag += c * (0.5 * fpk * (zn - zk) - fbar);
                let off = c * (0.5 * fpn * (zn - zk) + fbar);
                if nb == self.thermal_row() {
                    s.thermal_coupling = (a, off);
                    continue; // fixed z_t: not an unknown of M
                }
                if nb < i {
                    s.lower[a] = off;
                } else {
                    s.upper[a] = off;
                }
            }
            if let Some((wall, d_wall)) = self.wall_term(i, zk) {
                res += wall;
                diag += d_wall;
            }
            s.residual[a] = res;
            s.diag[a] = diag;
        }
        s
    }

    /// `∂f/∂Z_i` of a θ-independent state (all `nr + 1` rows).
    pub fn radial_f_gradient(&self, z_rows: &[f64]) -> Vec<f64> {
        (0..=self.nr)
            .map(|i| -self.area_r[i] * PI / (self.total_area * z_rows[i] * z_rows[i]))
            .collect()
    }

    /// `f` of a θ-independent state with row values `z_rows`.
    pub fn radial_f(&self, z_rows: &[f64]) -> f64 {
        let s: f64 = (0..=self.nr).map(|i| self.area_r[i] / z_rows[i]).sum();
        s * PI / self.total_area
    }

    /// `x` interpolated onto `fine` (same annulus): cubic Lagrange in r
    /// (one-sided at the walls) and in θ (with the mirror extension), so that
    /// the interpolation error, O(h⁴), does not swamp a second-order residual.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] if `fine` is not on the same parameters.
    pub fn interpolate_to(&self, fine: &Grid, x: &[f64]) -> Result<Vec<f64>, HydroError> {
        if fine.params != self.params {
            return Err(InvalidParameter::new(
                "grid",
                "different parameters",
                "the same (Ω, Λ, setting)",
            )
            .into());
        }
        let w = self.nt + 1;
        let z = self.nodes(x);
        let nt = self.nt as isize;
        let zij = |i: usize, j: isize| {
            // mirror extension in θ: θ_{-j} = −θ_j, θ_{nt+j} = 2π − θ_{nt−j}
            let jj = if j < 0 {
                -j
            } else if j > nt {
                2 * nt - j
            } else {
                j
            };
            z[i * w + jj as usize]
        };
        let cubic = |t: f64| {
            // Lagrange weights on nodes −1, 0, 1, 2 at offset t
            [
                -t * (t - 1.0) * (t - 2.0) / 6.0,
                (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0,
                -(t + 1.0) * t * (t - 2.0) / 2.0,
                (t + 1.0) * t * (t - 1.0) / 6.0,
            ]
        };
        let value = |rr: f64, th: f64| {
            let s = (rr - 1.0) / self.h;
            let i0 = (s.floor() as isize).clamp(1, self.nr as isize - 2);
            let wr = cubic(s - i0 as f64);
            let u = th / self.dth;
            let j0 = (u.floor() as isize).min(nt - 1);
            let wa = cubic(u - j0 as f64);
            let mut v = 0.0;
            for (a, wra) in wr.iter().enumerate() {
                let i = (i0 - 1 + a as isize) as usize;
                for (b, wab) in wa.iter().enumerate() {
                    v += wra * wab * zij(i, j0 - 1 + b as isize);
                }
            }
            v
        };
        let zt = x[self.zt_index()];
        Ok(fine.sample(value, zt))
    }
}
