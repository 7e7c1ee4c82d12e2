//! Growth and decay rates of azimuthal perturbations of the annular state
//! from the linearised time-dependent granular hydrodynamics (issue 16).
//!
//! Continuity, momentum and energy of a gas of inelastic hard disks with
//! the Jenkins–Richman closures ([`transport`]) are linearised about the
//! annular state (`u = 0`, `n₀(r)`, `T₀(r)` from
//! [`crate::hydro::annular`]); perturbations go as `e^{ikθ + γt}`:
//!
//! ```text
//! ∂n/∂t + ∇·(n u) = 0
//! n (∂u/∂t + u·∇u) = −∇p + ∇·τ,        τ = η(∇u + ∇uᵀ − 𝟙 ∇·u) + ζ 𝟙 ∇·u      (2-D)
//! n (∂T/∂t + u·∇T) = ∇·(κ∇T) − p ∇·u + τ:∇u − I                          (d = m = 1)
//! ```
//!
//! The energy equation is the 2-D one (kinetic energy per disk `T`), so that
//! its steady, flow-free form is the paper's `∇·(κ∇T) = I`. The operator is
//! written out in `operator`; it is discretised by Chebyshev collocation
//! in r ([`cheb`]) and the generalised problem `A x = γ B x` (`B` diagonal:
//! `1, n₀, n₀, n₀` on the equation rows, zero on the boundary rows) is
//! reduced to a standard one by eliminating the six boundary unknowns and
//! solved by a dense real Schur eigen-decomposition (faer, already a
//! dependency).
//!
//! # Boundary conditions (k ≥ 1)
//! * **Both walls: no normal flow**, `u_r = 0` (impermeable walls).
//! * **Elastic (specular) wall: zero tangential stress**, `τ_rθ = 0`, i.e.
//!   `w' − w/r + k u_r/r = 0`. A specular wall reverses the normal velocity
//!   and transmits no tangential momentum (Maxwell's slip condition with
//!   accommodation coefficient 0: J. C. Maxwell, Phil. Trans. R. Soc. 170,
//!   231 (1879); for granular flows J. T. Jenkins, J. Appl. Mech. 59, 120
//!   (1992), the frictionless limit of its flat-wall conditions).
//! * **Elastic wall: zero heat flux**, `κ₀ T₁' + κ₁ T₀' = 0` (paper,
//!   eq. (boundary): no energy crosses an elastic wall).
//! * **Inelastic non-thermal wall** (μ_w < 1): the heat flux into the wall
//!   is its energy loss, `−n_r κ T' = D = (1 − μ_w²) p T^{1/2}/√(2π)`
//!   ([`crate::hydro::wall`]), linearised:
//!   `κ₀T₁' + κ₁T₀' + n_r [(D/p) p₁ + (D/2T) T₁] = 0`, with
//!   `1 − μ_w² = 2√2 β_w/R` from the base state's β_w (so the row is the
//!   linearisation of the condition the base state satisfies).
//! * **Thermal wall, ideal** ([`WallBc::Ideal`], default): `T₁ = 0` (the
//!   paper's `T = T_w`) and **no slip**, `u_r = u_θ = 0`: the diffuse wall
//!   re-emits disks with zero mean tangential velocity; at vanishing
//!   Knudsen number the Maxwell slip length (∝ mean free path) vanishes
//!   and the condition is no-slip (Maxwell 1879, accommodation 1;
//!   C. Cercignani, *The Boltzmann Equation and its Applications*
//!   (Springer, 1988), ch. V).
//! * **Thermal wall with the Knudsen layer** ([`WallBc::Jump`],
//!   [`GrowthProblem::with_wall_bc`]): the base state is the jump model's
//!   of [`crate::hydro::model`] (same density profile, pressure
//!   `P = T_w/(τ_t − s (ξ/R) τ'_t z'_t)`, so the gas at the wall is colder
//!   than T_w and every rate is on that temperature scale); the rows are
//!   the linearised jump `T₁ + n_r (ξ T₁' + ξ_n T₀' n₁) = 0` (ξ depends on
//!   n only) and Maxwell's first-order slip with full accommodation,
//!   `w + n_r ℓ_s (w' − w/r + k u_r/r) = 0`, `ℓ_s = η/(2j)`,
//!   `j = (p/T)√(T/2π)` the wall collision rate (the tangential-momentum
//!   balance of incoming and diffusely re-emitted disks, Maxwell 1879;
//!   E. H. Kennard, *Kinetic Theory of Gases* (1938), § 180; written with
//!   the model's own η, as ξ is with its κ; ℓ_s → the mean free path
//!   1/(2√2 n) in the dilute limit). `u_r = 0` at both walls.
//!
//! # Units and the extra parameter
//! Lengths in `d`, time in `d (m/T₀)^½`, so γ compares with MD directly.
//! The hydrostatics depends on (Ω, Λ, f) only; the dynamics also on the
//! length unit `R` (the inner radius in `d`, [`GrowthProblem::r_unit`]):
//! `1 − μ = 3Λ/(2πR²)`, diffusive rates scale as `1/R²`, acoustic ones as
//! `1/R`.
//!
//! # Why the zero crossing is the hydrostatic marginal border
//! At `γ = 0` with `u = 0` the continuity and θ-momentum equations reduce to
//! `∇p₁ = 0`, so `p₁ = 0` for `k ≥ 1`, and the energy equation becomes the
//! linearisation of `∇·(κ∇T) = I` at constant pressure, which is the
//! paper's (MSA) for `Γ = F(z) Ξ` with `Γ = 0` at the thermal wall (`T₁ = 0`
//! and `p₁ = 0` fix `z`) and `Γ' = 0` at the elastic wall (no heat flux).
//! So a static mode with `γ = 0` exists exactly at the marginal borders of
//! [`crate::hydro::stability`]; the quick-suite scene `hydro_growth`
//! checks it numerically.
//!
//! # References
//! * The paper, Section II (hydrostatics, eq. (MSA)).
//! * J. T. Jenkins and M. W. Richman, Phys. Fluids 28, 3485 (1985).
//! * L. D. Landau and E. M. Lifshitz, *Fluid Mechanics* (2nd ed.), §15
//!   (stress tensor components in polar coordinates).
//! * L. N. Trefethen, *Spectral Methods in MATLAB* (SIAM, 2000).
pub mod cheb;
pub(crate) mod operator;
pub mod scan;
pub mod transport;

use super::HydroError;
use super::annular::AnnularState;
use super::constitutive::Henderson;
use super::model::{self, WallBc};
use crate::InvalidParameter;
use crate::units::N_CLOSE;
use cheb::Cheb;

/// The grids tried by [`GrowthProblem::converged`], coarse to fine: the
/// first is the shipped grid; a finer one is used only where the two
/// coarsest disagree (dense, cold layers at large Λ).
pub const GRIDS: [usize; 5] = [40, 56, 80, 112, 160];

/// Accuracy target of [`GrowthProblem::converged`]: consecutive grids agree
/// on γ₀ to `CONVERGED_REL · max(|γ₀|, |γ₁|)` (the second eigenvalue sets
/// the scale where γ₀ crosses zero).
pub const CONVERGED_REL: f64 = 1e-6;

/// Widths of the mapped grids tried after the plain ones fail, in units
/// of the base state's front length `1/max|z'/z|` ([`Cheb::mapped`]).
pub const FRONT_WIDTHS: [f64; 3] = [2.0, 6.0, 0.7];

/// Uniform samples of the base state that locate the front.
pub const FRONT_SAMPLES: usize = 4000;

/// Smallest and largest accepted polynomial degree.
pub const GRID_RANGE: (usize, usize) = (8, 160);

/// Number of eigenvalues (largest real part first) kept in a [`Spectrum`].
pub const EIGENVALUES_KEPT: usize = 8;

/// Relative size of an imaginary part below which an eigenvalue counts as
/// real: a few hundred ulps of the spectral radius of the reduced matrix
/// (faer's real Schur form returns real eigenvalues with a zero imaginary
/// part; this only absorbs round-off in a nearly defective pair).
pub const REAL_EIG_REL: f64 = 1e-13;

/// Velocity amplitude (Mach number per unit relative density amplitude)
/// below which a real leading mode counts as static. At γ = 0 a static
/// mode has `u = 0` exactly; away from it continuity slaves `u` to
/// `γ n₁/n₀` (`U ~ |γ| R/√T`), so this only marks modes within a few
/// percent of the crossing at the paper's sizes.
pub const STATIC_MACH: f64 = 1e-3;

/// One eigenvalue `γ = re + i im` (MD units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Rate {
    /// Real part: growth (> 0) or decay (< 0) rate.
    pub re: f64,
    /// Imaginary part: angular frequency (a complex pair has ± im).
    pub im: f64,
}

/// The leading eigenvalues of one (state, k) problem.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spectrum {
    /// Azimuthal wavenumber.
    pub k: u32,
    /// Polynomial degree of the grid.
    pub grid: usize,
    /// The first [`EIGENVALUES_KEPT`] eigenvalues by decreasing real part
    /// (of a complex pair only the one with `im > 0`).
    pub eigenvalues: Vec<Rate>,
    /// Whether the leading eigenvalue is real.
    pub leading_real: bool,
    /// `|γ₀(grid) − γ₀(previous grid)|` for [`GrowthProblem::converged`]
    /// (complex modulus), `None` for a single-grid [`GrowthProblem::spectrum`].
    pub error_estimate: Option<f64>,
    /// Velocity amplitude of the leading mode,
    /// `max|u|/√T₀` over `max|n₁|/n₀` (0 for a static mode).
    pub velocity_amplitude: f64,
    /// The front the grid was mapped to ([`Cheb::mapped`]), `None` for the
    /// plain Chebyshev grid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front: Option<cheb::Front>,
}

impl Spectrum {
    /// γ₀, the real part of the leading eigenvalue.
    pub fn gamma(&self) -> f64 {
        self.eigenvalues[0].re
    }

    /// A real leading mode with velocity amplitude below [`STATIC_MACH`].
    pub fn is_static(&self) -> bool {
        self.leading_real && self.velocity_amplitude < STATIC_MACH
    }
}

/// An annular state together with the length unit that makes it dynamic.
#[derive(Debug, Clone)]
pub struct GrowthProblem<'a> {
    state: &'a AnnularState,
    r_unit: f64,
    one_minus_mu: f64,
    /// The base state's pressure scale P = p/(n_c T_w) (ideal wall: the
    /// state's; jump: [`crate::hydro::model::jump_pressure`]).
    pressure: f64,
    walls: operator::Walls,
}

impl<'a> GrowthProblem<'a> {
    /// The problem of `state` at inner radius `r_unit` (in `d`).
    ///
    /// # Errors
    /// [`HydroError::Invalid`] (`--r-int`) unless `r_unit` is finite and
    /// `R > √(3Λ/(2π))`, i.e. the implied restitution `μ = 1 − 3Λ/(2πR²)`
    /// lies in `(0, 1)`.
    pub fn new(state: &'a AnnularState, r_unit: f64) -> Result<Self, HydroError> {
        let lambda = state.params().lambda();
        let rmin = (3.0 * lambda / (2.0 * std::f64::consts::PI)).sqrt();
        InvalidParameter::check_gt(
            crate::Param::RInt,
            r_unit,
            rmin,
            &format!("R_int > √(3Λ/2π) = {rmin:.6} (restitution μ = 1 − 3Λ/(2πR²) in (0, 1))"),
        )?;
        // 1 − μ_w² = 2√2 β_w/R (crate::hydro::wall), with the R of this
        // problem, so the wall row linearises the base state's condition.
        let wall_loss = 2.0 * std::f64::consts::SQRT_2 * state.params().wall_loss() / r_unit;
        Ok(Self {
            state,
            r_unit,
            one_minus_mu: 3.0 * lambda / (2.0 * std::f64::consts::PI * r_unit * r_unit),
            pressure: state.pressure(),
            walls: operator::Walls {
                wall_loss,
                jump: None,
            },
        })
    }

    /// The same problem with the thermal-wall condition `bc`: with
    /// [`WallBc::Jump`] the base state is the jump model's (same density
    /// profile, pressure [`crate::hydro::model::jump_pressure`], so every
    /// temperature and rate on its scale), and the operator's thermal-wall
    /// rows are the linearised jump `T₁ + s ξ T₁' + s ξ_n T₀' n₁ = 0` and
    /// Maxwell's slip `w + s ℓ_s (w' − w/r) = 0` (see the module docs).
    pub fn with_wall_bc(mut self, bc: WallBc) -> Self {
        match bc {
            WallBc::Ideal => {
                self.pressure = self.state.pressure();
                self.walls.jump = None;
            }
            WallBc::Jump => {
                let h = Henderson::of(self.state.params());
                let z_t = self.state.z_thermal();
                let xi = model::jump_length(&h, z_t);
                self.pressure = model::jump_pressure(&h, self.state, xi, self.r_unit, 1.0);
                // dξ/dn = (dξ/dZ)(dZ/dn), Z = n_c/n.
                let dxi_dn = -model::jump_length_dz(&h, z_t) * z_t * z_t / N_CLOSE;
                self.walls.jump = Some(operator::Jump { xi, dxi_dn });
            }
        }
        self
    }

    /// The base state's pressure scale `P = p/(n_c T_w)`.
    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// The gas temperature at the thermal wall, `T/T_w` (1 for the ideal
    /// wall; `P τ(z_t)` with the jump).
    pub fn t_gas_wall(&self) -> f64 {
        if self.walls.jump.is_none() {
            return 1.0;
        }
        let h = Henderson::of(self.state.params());
        let z_t = self.state.z_thermal();
        self.pressure * z_t / (1.0 + 2.0 * h.g(z_t))
    }

    /// The inner radius in `d` (the hydrostatic unit of length).
    pub fn r_unit(&self) -> f64 {
        self.r_unit
    }

    /// The implied restitution coefficient `μ = 1 − 3Λ/(2πR²)`.
    pub fn mu(&self) -> f64 {
        1.0 - self.one_minus_mu
    }

    /// The leading eigenvalues for mode `k` on the first grid of [`GRIDS`]
    /// where γ₀ agrees with the previous grid to [`CONVERGED_REL`].
    ///
    /// # Errors
    /// As [`Self::spectrum`]; [`HydroError::NoConvergence`] if no two
    /// consecutive grids agree.
    pub fn converged(&self, k: u32) -> Result<Spectrum, HydroError> {
        let plain = match self.converged_on(k, None) {
            Ok(s) => return Ok(s),
            Err(e) => e,
        };
        // A dense layer the plain grid does not resolve: the grids mapped
        // to the base state's steepest front, at FRONT_WIDTHS of its scale.
        let Some((centre, scale)) = self.steepest_front() else {
            return Err(plain);
        };
        let mut last = plain;
        for c in FRONT_WIDTHS {
            let front = cheb::Front {
                centre,
                width: c * scale,
            };
            match self.converged_on(k, Some(front)) {
                Ok(s) => return Ok(s),
                Err(e) => last = e,
            }
        }
        Err(last)
    }

    /// The position of the largest `|z'/z|` of the base state (on
    /// [`FRONT_SAMPLES`] uniform points, walls excluded) and its length
    /// `1/max|z'/z|` (hydrostatic units), if it lies inside the annulus.
    fn steepest_front(&self) -> Option<(f64, f64)> {
        let om = self.state.params().omega();
        let (mut best, mut at) = (0.0f64, f64::NAN);
        for i in 1..FRONT_SAMPLES {
            let r = 1.0 + (om - 1.0) * i as f64 / FRONT_SAMPLES as f64;
            let g = (self.state.dz(r) / self.state.z(r)).abs();
            if g > best {
                (best, at) = (g, r);
            }
        }
        (best > 0.0 && at.is_finite()).then(|| (at, 1.0 / best))
    }

    /// [`Self::converged`] on plain grids (`front = None`) or grids mapped
    /// to `front`.
    fn converged_on(&self, k: u32, front: Option<cheb::Front>) -> Result<Spectrum, HydroError> {
        let mut prev = self.spectrum_on(k, GRIDS[0], front)?;
        let mut last_err = f64::NAN;
        for &grid in &GRIDS[1..] {
            let mut s = self.spectrum_on(k, grid, front)?;
            let (a, b) = (prev.eigenvalues[0], s.eigenvalues[0]);
            let err = (a.re - b.re).hypot(a.im - b.im);
            let scale =
                b.re.hypot(b.im)
                    .max(s.eigenvalues.get(1).map_or(0.0, |e| e.re.hypot(e.im)));
            s.error_estimate = Some(err);
            if err <= CONVERGED_REL * scale {
                return Ok(s);
            }
            last_err = err / scale;
            prev = s;
        }
        Err(HydroError::NoConvergence {
            what: format!("leading growth rate γ₀ of mode k = {k}"),
            rtol: CONVERGED_REL,
            reason: format!(
                "grids {} and {} still differ by {last_err:.2e} relative (dense layer not resolved{}; densest n/n_c = {:.4}, at the {} wall)",
                GRIDS[GRIDS.len() - 2],
                GRIDS[GRIDS.len() - 1],
                front.map_or(String::new(), |f| format!(
                    "; grid mapped to the front at r = {:.4}, width {:.2e}",
                    f.centre, f.width
                )),
                super::constitutive::Z_STAR / self.state.z_elastic().min(self.state.z_thermal()),
                if self.state.z_elastic() <= self.state.z_thermal() {
                    "non-thermal"
                } else {
                    "thermal"
                }
            ),
        })
    }

    /// The leading eigenvalues for azimuthal wavenumber `k` on a grid of
    /// degree `grid`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] for `k = 0` (`--k`, k ≥ 1) or `grid` outside
    /// [`GRID_RANGE`]; [`HydroError::Numerical`] if the eigen-solver
    /// fails.
    pub fn spectrum(&self, k: u32, grid: usize) -> Result<Spectrum, HydroError> {
        self.spectrum_on(k, grid, None)
    }

    /// [`Self::spectrum`] on the plain grid or one mapped to `front`.
    fn spectrum_on(
        &self,
        k: u32,
        grid: usize,
        front: Option<cheb::Front>,
    ) -> Result<Spectrum, HydroError> {
        if k == 0 {
            return Err(InvalidParameter::new(crate::Param::K, k, "integer k ≥ 1").into());
        }
        if !(GRID_RANGE.0..=GRID_RANGE.1).contains(&grid) {
            return Err(InvalidParameter::new(
                crate::Param::Grid,
                grid,
                format!("{} ≤ grid ≤ {}", GRID_RANGE.0, GRID_RANGE.1),
            )
            .into());
        }
        let p = self.state.params();
        let cheb = match front {
            None => Cheb::new(grid, 1.0, p.omega()),
            Some(f) => Cheb::mapped(grid, 1.0, p.omega(), f),
        };
        let nodes = operator::base_nodes(
            self.state,
            self.pressure,
            self.r_unit,
            self.one_minus_mu,
            &cheb.r,
        );
        let mut dcheb = cheb.clone();
        for v in dcheb.d.col_iter_mut() {
            for x in v.iter_mut() {
                *x /= self.r_unit;
            }
        }
        let fail = |reason: String| HydroError::Numerical {
            what: format!("growth-rate eigenproblem (k = {k}, grid {grid})"),
            reason,
        };
        let red =
            operator::assemble(&dcheb, &nodes, k as f64, p.setting(), &self.walls).map_err(fail)?;
        let eig = faer::linalg::solvers::Eigen::new_from_real(red.m.as_ref())
            .map_err(|e| fail(format!("{e:?}")))?;
        let s = eig.S();
        let vals: Vec<(usize, f64, f64)> =
            (0..red.m.nrows()).map(|i| (i, s[i].re, s[i].im)).collect();
        let radius = vals.iter().map(|v| v.1.hypot(v.2)).fold(0.0, f64::max);
        let real_tol = REAL_EIG_REL * radius;
        let mut order: Vec<(usize, f64, f64)> =
            vals.into_iter().filter(|v| v.2 >= -real_tol).collect();
        order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.2.total_cmp(&b.2)));
        let eigenvalues: Vec<Rate> = order
            .iter()
            .take(EIGENVALUES_KEPT)
            .map(|v| Rate {
                re: v.1,
                im: if v.2.abs() <= real_tol { 0.0 } else { v.2 },
            })
            .collect();
        let lead = order[0].0;
        let leading_real = order[0].2.abs() <= real_tol;
        let u = eig.U();
        let np = cheb.len();
        let full = red.expand(
            &(0..red.kept.len())
                .map(|q| u[(q, lead)])
                .collect::<Vec<_>>(),
        );
        let (mut umax, mut nmax) = (0.0f64, 0.0f64);
        for (j, nd) in nodes.iter().enumerate() {
            nmax = nmax.max(full[operator::N1 * np + j].norm() / nd.n);
            let uj = full[operator::UR * np + j]
                .norm()
                .max(full[operator::W * np + j].norm());
            umax = umax.max(uj / nd.t.sqrt());
        }
        Ok(Spectrum {
            k,
            grid,
            eigenvalues,
            leading_real,
            error_estimate: None,
            velocity_amplitude: if nmax > 0.0 {
                umax / nmax
            } else {
                f64::INFINITY
            },
            front,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::annular::{HydroParams, WallSetting, solve_from_f};

    fn paper_state(omega: f64, f: f64) -> AnnularState {
        let lambda = 2.0 * std::f64::consts::PI / 3.0 * 0.08 * 22.0 * 22.0;
        let p = HydroParams::new(omega, lambda, WallSetting::Main).unwrap();
        solve_from_f(&p, f, 1e-12).unwrap()
    }

    /// With n₁ of the velocity's degree (P_N – P_N) a spurious density mode
    /// ∝ T_N(x) had a rate → 0 like 1/N² and became the "leading"
    /// eigenvalue of stable states; with P_N – P_{N−2} γ₀ converges.
    #[test]
    fn no_spurious_near_neutral_density_mode() {
        let st = paper_state(3.0, 0.05);
        let prob = GrowthProblem::new(&st, 22.0).unwrap();
        let a = prob.spectrum(1, 32).unwrap().gamma();
        let b = prob.spectrum(1, 64).unwrap().gamma();
        assert!(
            a < -1e-3,
            "γ₀ = {a}: the leading mode must be the physical one"
        );
        assert!((a - b).abs() < 1e-6 * a.abs(), "{a} vs {b}");
    }

    /// On a smooth state the grid mapped to the state's steepest front
    /// gives the plain grid's γ₀ (to the convergence target); on the dense
    /// cold layer (Ω = 3, Λ = 3000, f = 0.2) only the mapped grids
    /// converge.
    #[test]
    fn mapped_grid_agrees_on_smooth_states_and_resolves_the_dense_layer() {
        let st = paper_state(5.0, 0.05);
        let prob = GrowthProblem::new(&st, 22.0).unwrap();
        let (centre, scale) = prob.steepest_front().unwrap();
        let front = cheb::Front {
            centre,
            width: FRONT_WIDTHS[0] * scale,
        };
        let plain = prob.converged(1).unwrap();
        assert!(plain.front.is_none());
        let mapped = prob.spectrum_on(1, 112, Some(front)).unwrap();
        assert!(
            (mapped.gamma() - plain.gamma()).abs() <= CONVERGED_REL * plain.gamma().abs(),
            "{} vs {}",
            mapped.gamma(),
            plain.gamma()
        );
        let p = HydroParams::new(3.0, 3000.0, WallSetting::Main).unwrap();
        let dense = solve_from_f(&p, 0.2, 1e-12).unwrap();
        let prob = GrowthProblem::new(&dense, 60.0).unwrap();
        assert!(prob.converged_on(1, None).is_err());
        let s = prob.converged(1).unwrap();
        assert!(s.front.is_some() && s.gamma() < 0.0, "{s:?}");
    }

    /// With an inelastic wall (μ_w = 0.99, R = 22) γ₀ changes sign at the
    /// marginal border of the hydrostatics with the same wall (its Robin
    /// end, `stability::wall_robin`): the operator's wall row linearises
    /// the condition the base state satisfies.
    #[test]
    fn lossy_wall_growth_rate_changes_sign_at_its_marginal_border() {
        let lambda = 2.0 * std::f64::consts::PI / 3.0 * 0.08 * 22.0 * 22.0;
        let beta = crate::hydro::wall::loss_group(0.99, 22.0).unwrap();
        let p = HydroParams::new(5.0, lambda, WallSetting::Main)
            .unwrap()
            .with_wall_loss(beta)
            .unwrap();
        let (fmin, fmax) = crate::hydro::stability::marginal_interval(&p, 1.0, 1e-10)
            .unwrap()
            .unwrap();
        assert_sign_change_at(&p, fmin, 1.0);
        assert_sign_change_at(&p, fmax, -1.0);
    }

    /// γ₀ (k = 1, R = 22) changes sign across the marginal border `f` of
    /// `p`, growing on the side of the instability (`inside` = +1 when
    /// that is above `f`, −1 when below), and the mode there is static.
    fn assert_sign_change_at(p: &HydroParams, f: f64, inside: f64) {
        let g = |f: f64| {
            let st = solve_from_f(p, f, 1e-12).unwrap();
            GrowthProblem::new(&st, 22.0).unwrap().converged(1).unwrap()
        };
        let (lo, hi) = (g(f * (1.0 - 1e-5)), g(f * (1.0 + 1e-5)));
        assert!(
            inside * lo.gamma() < 0.0 && inside * hi.gamma() > 0.0,
            "f = {f}: {} {}",
            lo.gamma(),
            hi.gamma()
        );
        assert!(lo.is_static() && hi.is_static());
    }

    /// `with_wall_bc(Ideal)` is the default problem, bitwise; with the jump
    /// the base state is colder at the wall (P and T_gas below the ideal
    /// ones) and the spectrum differs.
    #[test]
    fn ideal_wall_bc_is_the_default_and_the_jump_changes_the_scale() {
        let st = paper_state(5.0, 0.05);
        let base = GrowthProblem::new(&st, 22.0).unwrap();
        let ideal = base.clone().with_wall_bc(WallBc::Ideal);
        assert_eq!(
            base.spectrum(1, 40).unwrap(),
            ideal.spectrum(1, 40).unwrap()
        );
        assert_eq!(ideal.t_gas_wall(), 1.0);
        let jump = base.clone().with_wall_bc(WallBc::Jump);
        assert!(jump.pressure() < ideal.pressure());
        assert!(jump.t_gas_wall() > 0.0 && jump.t_gas_wall() < 1.0);
        assert_ne!(
            jump.spectrum(1, 40).unwrap(),
            ideal.spectrum(1, 40).unwrap()
        );
    }

    /// With the jump the k = 1 zero crossing at the paper's mapped Fig. 10
    /// state (Ω' = 4.8667, Λ' = 84.823, R' = 22.5) moves from the ideal
    /// wall's f'_min = 0.04122 to 0.0385, where issue 22's independent
    /// shooting calculation with a linearised jump put it; the mode there
    /// is static (a hydrostatic marginal mode of the jump model).
    #[test]
    fn jump_moves_the_zero_crossing_to_the_shooting_result() {
        let p = HydroParams::new(109.5 / 22.5, 84.82300164692437, WallSetting::Main).unwrap();
        let c = scan::crossing(&p, 22.5, WallBc::Jump, 1, 0.0385, 0.01).unwrap();
        assert!((c.f - 0.0385).abs() < 2e-4, "{}", c.f);
        assert!(c.spectrum.is_static(), "{:?}", c.spectrum);
    }

    /// The jump model's hydrostatic marginal border (the mode problem with
    /// the linearised jump, `stability::ThermalEnd::Jump`) is where the
    /// growth operator with the jump has γ₀ = 0, on both borders of the
    /// mapped Fig. 10 state and in the swapped setting (Ω = 1.5, Λ = 1e4).
    #[test]
    fn jump_crossing_is_the_jump_models_marginal_border() {
        use crate::hydro::stability::{ThermalEnd, marginal_interval_with};
        for (omega, lambda, setting, r) in [
            (109.5 / 22.5, 84.82300164692437, WallSetting::Main, 22.5),
            (1.5, 1e4, WallSetting::Swapped, 244.0),
        ] {
            let p = HydroParams::new(omega, lambda, setting).unwrap();
            let (lo, hi) = marginal_interval_with(&p, 1.0, 1e-10, ThermalEnd::Jump { r_unit: r })
                .unwrap()
                .unwrap();
            for fb in [lo, hi] {
                let c = scan::crossing(&p, r, WallBc::Jump, 1, fb, 1e-3).unwrap();
                assert!(
                    (c.f - fb).abs() < 1e-6 * fb,
                    "{setting:?} Ω = {omega}: crossing {} vs border {fb}",
                    c.f
                );
            }
        }
    }

    /// γ₀ changes sign at the 1-D marginal border (Ω = 3, Λ = 81.09: f_min
    /// = 0.0993023, `validate hydro borders`), growing inside.
    #[test]
    fn growth_rate_changes_sign_at_the_marginal_border() {
        let lambda = 2.0 * std::f64::consts::PI / 3.0 * 0.08 * 22.0 * 22.0;
        let p = HydroParams::new(3.0, lambda, WallSetting::Main).unwrap();
        let (fmin, _) = crate::hydro::stability::marginal_interval(&p, 1.0, 1e-10)
            .unwrap()
            .unwrap();
        assert_sign_change_at(&p, fmin, 1.0);
    }

    #[test]
    fn bad_input_is_a_typed_error_naming_the_parameter() {
        let st = paper_state(3.0, 0.1);
        let err = |e: HydroError| match e {
            HydroError::Invalid(p) => p.param,
            other => panic!("not an input error: {other}"),
        };
        let msg = err(GrowthProblem::new(&st, 5.0).unwrap_err());
        assert_eq!(msg, crate::Param::RInt);
        let msg = err(GrowthProblem::new(&st, f64::NAN).unwrap_err());
        assert_eq!(msg, crate::Param::RInt);
        let prob = GrowthProblem::new(&st, 22.0).unwrap();
        assert_eq!(err(prob.spectrum(0, 40).unwrap_err()), crate::Param::K);
        assert_eq!(err(prob.spectrum(1, 4).unwrap_err()), crate::Param::Grid);
        assert!((prob.mu() - 0.92).abs() < 1e-4);
    }
}
