//! Model variants of granular hydrostatics for the density residual of
//! check 3 (issue 12). One small typed selection, [`HydroModel`]; its
//! default [`HydroModel::PAPER`] is exactly the paper's model, bitwise (it
//! calls the same functions of [`super::constitutive`] in the same order).
//!
//! | ingredient | paper ([`HydroModel::PAPER`]) | variant |
//! |---|---|---|
//! | cooling factor | `1 − μ` (Jenkins–Richman, first order) | `(1 − μ²)/2`: Λ → Λ (1 + μ)/2 ([`Cooling::Exact`]) |
//! | equation of state | Henderson, `1 + 2G = (1 + ν²/8)/(1 − ν)²` | Padé [4/5] of the hard-disk virial series ([`Eos::Pade`]) |
//! | thermal-wall condition | `T = T_w` ([`WallBc::Ideal`]) | Knudsen-layer temperature jump ([`WallBc::Jump`]) |
//! | heat conductivity | Jenkins–Richman (Enskog) κ ([`Kappa::Enskog`]) | `c(ν) κ` with c fitted to κ_MD/κ_Enskog ([`Kappa::Measured`], [`super::kappa`]) |
//!
//! Not implemented: the O(1 − μ) density-gradient heat flux
//! `q = −κ∇T − μ_n ∇n` of the inelastic Enskog theory (Garzó & Dufty,
//! PRE 59, 5895 (1999)); it would change the density equation itself.
//!
//! # Exact cooling factor
//! The collisional energy loss per unit area of 2-D hard disks (m = d = 1,
//! Maxwellian pair distribution, Enskog factor χ) is
//! ```text
//! I = (1 − μ²) √π n² χ T^{3/2}
//! ```
//! (rate of collisions with normal relative speed g_n times the loss
//! (1 − μ²) g_n²/4 per collision; ⟨∫ g_n³⟩ = (4/3)·6√π T^{3/2} in 2-D; see
//! N. Brilliantov and T. Pöschel, *Kinetic Theory of Granular Gases*,
//! OUP 2004, ch. 6, and T. van Noije, M. Ernst, Granular Matter 1, 57
//! (1998)). With G̃ = νχ = (π n/4)χ the paper's Jenkins–Richman form
//! `8(1 − μ) n T^{3/2} G̃/√π = 2√π (1 − μ) n² χ T^{3/2}` is its first order,
//! since `1 − μ² = 2(1 − μ) − (1 − μ)²`. The exact factor multiplies Λ by
//! `(1 + μ)/2` (0.96 at μ = 0.92).
//!
//! # Accurate equation of state
//! `1 + 2G(Z) = Z_eos(ν)`, `ν = Z*/Z`, with `Z_eos` the [4/5] Padé
//! approximant of the hard-disk virial series B2…B10 (Clisby & McCoy,
//! J. Stat. Phys. 122, 15 (2006); [`crate::reference::eos::accurate`]).
//! G enters p, κ and I consistently through `G̃ = νχ = (Z_eos − 1)/2`; the
//! functions F1, F2 = 1 + 2G − 2ZG', F, Q keep the paper's form (see
//! [`super::constitutive`]). Valid on the fluid branch ν ≤ 0.85
//! ([`PADE_NU_MAX`]).
//!
//! # Temperature jump at the thermal wall (Smoluchowski type)
//! With `n` the gas-side normal pointing into the wall,
//! ```text
//! T_gas − T_w = −ξ ∂T/∂n,      ξ = ζ ℓ = κ / (2 h)
//! ```
//! Derivation (Maxwell–Smoluchowski, full accommodation α = 1, in 2-D):
//! disks hit the wall at the rate `j = n_w √(T/(2π))` per unit length and
//! carry the flux-weighted energy `(3/2)T` (`T/2` tangential, `T` normal)
//! in, `(3/2)T_w` out; the gas temperature at the wall is the mean of the
//! incoming and re-emitted populations, so the heat flux is
//! `q = 2h (T_w − T_gas)` with `h = (3/2) j`, and `q = −κ ∂T/∂n` gives
//! `ξ = κ/(2h)`. This is Kennard's formula
//! `ξ = [(2 − α)/α] [2γ/(γ + 1)] λ/Pr` (E. H. Kennard, *Kinetic Theory of
//! Gases*, McGraw-Hill 1938, §§ 180–182; M. von Smoluchowski, Ann. Phys.
//! 64, 101 (1898)) written for a 2-D gas (γ = 2). The formula's λ/Pr is a
//! stand-in for κ; the code uses the model's own κ directly (`ξ = κ/(2h)`
//! above), so no Prandtl number enters. (For first-Sonine hard disks
//! Pr = (d − 1)/d = 1/2; the dilute ζ₀ = 8/3 below follows from κ and h,
//! not from a Pr.)
//!
//! Enskog finite-density correction: κ is the model's own Jenkins–Richman
//! (Enskog) conductivity, collisional transfer included, and the wall
//! collision rate uses the contact density `n_w = n(1 + 2G̃) = p/T` (the
//! hard-wall contact theorem). With `d = m = 1`:
//! ```text
//! ξ(Z) = 2√2 G H / (3 (1 + 2G)),   H = 1 + (9π/16)(1 + 2/(3G))²
//! ℓ(Z) = 1/(2√2 n χ) = π/(8√2 G)   (Enskog mean free path of hard disks:
//!                                    mean speed √(πT/2) over collision
//!                                    frequency 2√π n χ √T)
//! ζ(Z) = ξ/ℓ = 32 G² H / (3π (1 + 2G))  → 8/3 in the dilute limit
//! ```
//! ξ depends on the density only (T cancels), so the jump condition fixes
//! the temperature scale, i.e. the pressure, and not the density profile
//! (the density equation is homogeneous in T):
//! ```text
//! T(r) = P τ(z),  τ = Z/(1 + 2G),  τ' = F2/(1 + 2G)²
//! P = T_w / (τ_t − s (ξ_t/R) τ'_t z'_t),   s = +1 main (wall at r = 1), −1 swapped
//! ```
//! with `R` the hydrostatic unit of length (R' of the centre-accessible
//! mapping) in disk diameters and `z'` the derivative in r = r_phys/R. In
//! the elastic limit Λ → 0, z' → 0 and the jump vanishes with the flux.
//!
//! Value used and why: ζ₀ = ξ₀/ℓ₀ = 8/3 in the dilute limit (ℓ₀ the
//! Enskog mean free path of hard disks above) is the Maxwell–Smoluchowski
//! value. Accurate
//! half-space solutions of the linearized Boltzmann equation for 3-D hard
//! spheres exceed the Maxwell–Smoluchowski estimate by roughly 10–20 %
//! (Sharipov, J. Phys. Chem. Ref. Data 40, 023101 (2011), review); no
//! half-space solution for 2-D hard disks was found, so the Maxwell value
//! is used, with that uncertainty stated, and no parameter is fitted.
use super::HydroError;
use super::annular::{self, AnnularState, HydroParams, WallSetting};
use super::kappa::{KappaCorrection, KappaScaled};
use crate::InvalidParameter;
use std::f64::consts::PI;

pub use super::closure::{Constitutive, Henderson, PADE_NU_MAX, Pade};

/// Cooling factor of the loss term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Cooling {
    /// `1 − μ` (the paper, Jenkins–Richman).
    FirstOrder,
    /// `(1 − μ²)/2`: Λ → Λ (1 + μ)/2 (needs μ).
    Exact,
}

/// Equation of state (and with it G̃ = νχ in κ and I).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Eos {
    /// Henderson (the paper's "Carnahan–Starling").
    Henderson,
    /// [4/5] Padé of the hard-disk virial series.
    Pade,
}

/// Boundary condition at the thermal wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum WallBc {
    /// `T = T_w` (the paper).
    Ideal,
    /// Knudsen-layer temperature jump `T_gas − T_w = −ξ ∂T/∂n` (needs R).
    Jump,
}

impl WallBc {
    /// Parse `ideal` or `jump`.
    ///
    /// # Errors
    /// [`InvalidParameter`] naming `flag`.
    pub fn parse(flag: impl Into<crate::Param>, s: &str) -> Result<Self, InvalidParameter> {
        match s {
            "ideal" => Ok(WallBc::Ideal),
            "jump" => Ok(WallBc::Jump),
            _ => Err(InvalidParameter::new(flag, s, "ideal or jump")),
        }
    }
}

/// The heat conductivity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Kappa {
    /// Jenkins–Richman (Enskog), the paper.
    Enskog,
    /// `c(ν) κ_Enskog` with a measured [`KappaCorrection`] (needs it in the
    /// [`PhysicalScale`]).
    Measured,
}

/// One selection of model ingredients; each switchable on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct HydroModel {
    /// The cooling factor.
    pub cooling: Cooling,
    /// The equation of state.
    pub eos: Eos,
    /// The thermal-wall condition.
    pub wall_bc: WallBc,
    /// The heat conductivity.
    pub kappa: Kappa,
}

/// Names accepted by [`HydroModel::parse`].
pub const MODEL_NAMES: &str = "paper, jump, cooling, eos, kappa-md, all (= cooling+eos+jump), or a '+'-joined combination of these (e.g. cooling+jump, all+kappa-md)";

impl Default for HydroModel {
    fn default() -> Self {
        Self::PAPER
    }
}

impl HydroModel {
    /// The paper's model (bitwise the pre-existing solver).
    pub const PAPER: Self = Self {
        cooling: Cooling::FirstOrder,
        eos: Eos::Henderson,
        wall_bc: WallBc::Ideal,
        kappa: Kappa::Enskog,
    };

    /// Parse a model name ([`MODEL_NAMES`]).
    ///
    /// # Errors
    /// [`InvalidParameter`] `--model` for an unknown name.
    pub fn parse(s: &str) -> Result<Self, InvalidParameter> {
        let bad = || InvalidParameter::new(crate::Param::Model, s, MODEL_NAMES);
        let mut m = Self::PAPER;
        if s == "paper" {
            return Ok(m);
        }
        for part in s.split('+') {
            match part {
                "jump" => m.wall_bc = WallBc::Jump,
                "cooling" => m.cooling = Cooling::Exact,
                "eos" => m.eos = Eos::Pade,
                "kappa-md" => m.kappa = Kappa::Measured,
                "all" => {
                    m.cooling = Cooling::Exact;
                    m.eos = Eos::Pade;
                    m.wall_bc = WallBc::Jump;
                }
                _ => return Err(bad()),
            }
        }
        Ok(m)
    }

    /// Canonical name: `paper`, or the '+'-joined variants in the order
    /// cooling, eos, jump, kappa-md.
    pub fn name(&self) -> String {
        let mut v = Vec::new();
        if self.cooling == Cooling::Exact {
            v.push("cooling");
        }
        if self.eos == Eos::Pade {
            v.push("eos");
        }
        if self.wall_bc == WallBc::Jump {
            v.push("jump");
        }
        if self.kappa == Kappa::Measured {
            v.push("kappa-md");
        }
        if v.is_empty() {
            "paper".into()
        } else {
            v.join("+")
        }
    }

    /// The closure of this model's EOS for the parameters `p` (the
    /// Henderson closure carries their perturbation, [`Henderson::of`]).
    pub fn closure(&self, p: &HydroParams) -> ModelClosure {
        match self.eos {
            Eos::Henderson => ModelClosure::Henderson(Henderson::of(p)),
            Eos::Pade => ModelClosure::Pade(Pade::get()),
        }
    }
}

/// The closure of a [`HydroModel`] for given parameters
/// ([`HydroModel::closure`]).
#[derive(Debug, Clone, Copy)]
pub enum ModelClosure {
    /// The paper's closure with the parameters' coefficient c.
    Henderson(Henderson),
    /// The shared Padé closure.
    Pade(&'static Pade),
}

impl ModelClosure {
    /// The closure as the solvers take it.
    pub fn as_dyn(&self) -> &dyn Constitutive {
        match self {
            ModelClosure::Henderson(h) => h,
            ModelClosure::Pade(p) => *p,
        }
    }
}

/// The physical scale a variant needs beyond (Ω, Λ, f).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhysicalScale {
    /// Restitution μ (for [`Cooling::Exact`]).
    pub mu: f64,
    /// Hydrostatic unit of length R in disk diameters (R' = R_int + ½ in
    /// the centre-accessible mapping), for [`WallBc::Jump`].
    pub r_unit: f64,
    /// Thermal wall temperature in units of T_0.
    pub t_wall: f64,
    /// The measured κ correction, for [`Kappa::Measured`].
    pub kappa: Option<KappaCorrection>,
}

/// An annular state of a model, with its pressure and wall temperature.
#[derive(Debug, Clone)]
pub struct ModelState {
    /// The model.
    pub model: HydroModel,
    /// The density profile z(r) (independent of the wall condition).
    pub state: AnnularState,
    /// Λ actually integrated (Λ (1 + μ)/2 with the exact cooling factor).
    pub lambda_eff: f64,
    /// Rescaled pressure P = p/(n_c T_0).
    pub pressure: f64,
    /// The pressure of the same profile with the ideal wall, T_w/τ(z_t).
    pub pressure_ideal: f64,
    /// Gas temperature at the thermal wall, T/T_0.
    pub t_gas_wall: f64,
    /// `T_gas − T_w` at the thermal wall (T_0 units; 0 for the ideal wall).
    pub t_jump: f64,
    /// Jump length ξ = ζ ℓ at the wall density, in d.
    pub jump_length: f64,
    /// Enskog mean free path ℓ at the wall density, in d.
    pub mean_free_path: f64,
    /// ζ = ξ/ℓ at the wall density.
    pub zeta: f64,
    /// The share of the injected energy an inelastic wall absorbs
    /// ([`super::wall::loss_fraction_with`] of this model's closure; 0 for
    /// the elastic wall).
    pub wall_loss_fraction: f64,
}

impl ModelState {
    /// `τ(z) = z/(1 + 2G(z))`: T/P at constant pressure.
    fn tau(&self, z: f64) -> f64 {
        z / (1.0 + 2.0 * self.model.closure(self.state.params()).as_dyn().g(z))
    }

    /// Hydrostatic temperature T(r)/T_0 = P τ(z(r)), r in units of R.
    pub fn temperature(&self, r: f64) -> f64 {
        self.pressure * self.tau(self.state.z(r))
    }
}

/// `ξ(Z) = 2√2 G H/(3(1 + 2G))` in d (module docs), for the closure's G.
pub fn jump_length(closure: &dyn Constitutive, z: f64) -> f64 {
    let g = closure.g(z);
    let b = 1.0 + 2.0 / (3.0 * g);
    let h = 1.0 + 9.0 * PI / 16.0 * b * b;
    2.0 * 2f64.sqrt() * g * h / (3.0 * (1.0 + 2.0 * g))
}

/// `dξ/dZ` of [`jump_length`]: `ξ = c G H/(1 + 2G)`, `c = 2√2/3`,
/// `dH/dG = −(3π/4)(1 + 2/(3G))/G²`, times `G'(Z)`.
pub fn jump_length_dz(closure: &dyn Constitutive, z: f64) -> f64 {
    let g = closure.g(z);
    let b = 1.0 + 2.0 / (3.0 * g);
    let h = 1.0 + 9.0 * PI / 16.0 * b * b;
    let dh = -3.0 * PI / 4.0 * b / (g * g);
    let one_2g = 1.0 + 2.0 * g;
    let dxi_dg =
        2.0 * 2f64.sqrt() / 3.0 * ((h + g * dh) * one_2g - 2.0 * g * h) / (one_2g * one_2g);
    dxi_dg * closure.dg_dz(z)
}

/// The pressure `P = T_w/(τ_t − s (ξ/R) τ'_t z'_t)` of the temperature-jump
/// condition for the density profile of `state` (module docs; `s = +1`
/// main, −1 swapped; `xi` the jump length at the thermal wall in d, `r_unit`
/// the hydrostatic unit of length in d).
pub fn jump_pressure(
    closure: &dyn Constitutive,
    state: &AnnularState,
    xi: f64,
    r_unit: f64,
    t_wall: f64,
) -> f64 {
    let p = state.params();
    let z_t = state.z_thermal();
    let g_t = closure.g(z_t);
    let tau_t = z_t / (1.0 + 2.0 * g_t);
    let s = match p.setting() {
        WallSetting::Main => 1.0,
        WallSetting::Swapped => -1.0,
    };
    let rt = p.setting().thermal_r(p.omega());
    let one_2g = 1.0 + 2.0 * g_t;
    let f2 = one_2g - 2.0 * z_t * closure.dg_dz(z_t);
    let tau_p = f2 / (one_2g * one_2g);
    let denom = tau_t - s * xi / r_unit * tau_p * state.dz(rt);
    t_wall / denom
}

/// Enskog mean free path of hard disks `ℓ = 1/(2√2 n χ) = π/(8√2 G)` in d.
pub fn mean_free_path(closure: &dyn Constitutive, z: f64) -> f64 {
    PI / (8.0 * 2f64.sqrt() * closure.g(z))
}

/// The annular state of `model` with area fraction `f`, and its pressure
/// and wall temperature.
///
/// # Errors
/// [`HydroError::Invalid`] naming `--mu` / `--r-int` when the model needs
/// a [`PhysicalScale`] that is missing or out of range; solver errors as
/// [`annular::solve_from_f`].
pub fn solve_from_f(
    model: HydroModel,
    p: &HydroParams,
    f: f64,
    scale: Option<PhysicalScale>,
    rtol: f64,
) -> Result<ModelState, HydroError> {
    let lambda_eff = match model.cooling {
        Cooling::FirstOrder => p.lambda(),
        Cooling::Exact => {
            let mu = needed(
                scale,
                crate::Param::Mu,
                "0 < μ ≤ 1 (the exact cooling factor needs μ)",
            )?
            .mu;
            InvalidParameter::check_in(crate::Param::Mu, mu, 0.0, 1.0, "0 < μ ≤ 1")?;
            p.lambda() * (1.0 + mu) / 2.0
        }
    };
    let t_wall = scale.map_or(1.0, |s| s.t_wall);
    InvalidParameter::check_gt(crate::Param::TWall, t_wall, 0.0, "T_w > 0 (finite)")?;
    let pe = p.with_lambda(lambda_eff)?;
    let model_closure = model.closure(&pe);
    let closure = model_closure.as_dyn();
    let kappa = match model.kappa {
        Kappa::Enskog => None,
        Kappa::Measured => Some(kappa_correction(scale)?),
    };
    let (state, wall_loss_fraction) = match (model.eos, kappa) {
        (_, Some(c)) => {
            let scaled = KappaScaled { inner: closure, c };
            let s = annular::solve_from_f_with(&pe, f, rtol, &scaled)?;
            let w = super::wall::loss_fraction_with(&s, &scaled);
            (s, w)
        }
        (Eos::Henderson, None) => {
            let s = annular::solve_from_f(&pe, f, rtol)?;
            let w = super::wall::loss_fraction_with(&s, closure);
            (s, w)
        }
        (Eos::Pade, None) => {
            let s = annular::solve_from_f_with(&pe, f, rtol, closure)?;
            let w = super::wall::loss_fraction_with(&s, closure);
            (s, w)
        }
    };
    let z_t = state.z_thermal();
    let g_t = closure.g(z_t);
    let tau_t = z_t / (1.0 + 2.0 * g_t);
    let pressure_ideal = t_wall * state.pressure();
    // ξ = κ/(2h) scales with κ.
    let c_wall = kappa.map_or(1.0, |c| c.at(super::constitutive::Z_STAR / z_t));
    let (xi, ell) = (
        c_wall * jump_length(closure, z_t),
        mean_free_path(closure, z_t),
    );
    let (pressure, t_jump) = match model.wall_bc {
        WallBc::Ideal => (pressure_ideal, 0.0),
        WallBc::Jump => {
            let r_unit = needed(
                scale,
                crate::Param::RInt,
                "R > 0 disk diameters (the jump condition needs the size)",
            )?
            .r_unit;
            InvalidParameter::check_gt(
                crate::Param::RInt,
                r_unit,
                0.0,
                "R > 0 disk diameters (finite)",
            )?;
            let pj = jump_pressure(closure, &state, xi, r_unit, t_wall);
            (pj, pj * tau_t - t_wall)
        }
    };
    Ok(ModelState {
        model,
        lambda_eff,
        pressure,
        pressure_ideal,
        t_gas_wall: t_wall + t_jump,
        t_jump,
        jump_length: xi,
        mean_free_path: ell,
        zeta: xi / ell,
        wall_loss_fraction,
        state,
    })
}

/// The paper's model with the temperature-jump wall at hydrostatic unit
/// `r_unit` (d) and `T_w = T_0`: the state of `validate hydro annular
/// --wall-bc jump`.
///
/// # Errors
/// As [`solve_from_f`].
pub fn solve_jump_from_f(
    p: &HydroParams,
    f: f64,
    r_unit: f64,
    rtol: f64,
) -> Result<ModelState, HydroError> {
    let m = HydroModel {
        wall_bc: WallBc::Jump,
        ..HydroModel::PAPER
    };
    let scale = PhysicalScale {
        mu: f64::NAN,
        r_unit,
        t_wall: 1.0,
        kappa: None,
    };
    solve_from_f(m, p, f, Some(scale), rtol)
}

/// The scale's κ correction, checked ([`KappaCorrection::check`]).
/// The physical scale, which a variant needs for `param`; when it is
/// missing, the error that `param` (`allowed`) is.
fn needed(
    scale: Option<PhysicalScale>,
    param: crate::Param,
    allowed: &str,
) -> Result<PhysicalScale, InvalidParameter> {
    scale.ok_or_else(|| InvalidParameter::new(param, "missing", allowed))
}

fn kappa_correction(scale: Option<PhysicalScale>) -> Result<KappaCorrection, InvalidParameter> {
    let c = scale.and_then(|s| s.kappa).ok_or_else(|| {
        InvalidParameter::new(
            crate::Param::Kappa,
            "missing",
            "c₀,c₁ of κ = (c₀ + c₁ν) κ_Enskog (the kappa-md model needs a measured correction)",
        )
    })?;
    c.check()?;
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `dξ/dZ` against a central difference of `ξ(Z)`, dilute to dense.
    #[test]
    fn jump_length_derivative_is_the_difference_quotient() {
        let h = Henderson::PAPER;
        for z in [1.0, 1.5, 3.0, 10.0, 100.0] {
            let dz = 1e-5 * z;
            let fd = (jump_length(&h, z + dz) - jump_length(&h, z - dz)) / (2.0 * dz);
            let an = jump_length_dz(&h, z);
            assert!(
                (an - fd).abs() <= 1e-7 * an.abs().max(1e-12),
                "z = {z}: {an} vs {fd}"
            );
        }
    }

    #[test]
    fn names_round_trip() {
        for s in [
            "paper",
            "jump",
            "cooling",
            "eos",
            "kappa-md",
            "cooling+eos+jump",
            "cooling+eos+jump+kappa-md",
        ] {
            assert_eq!(HydroModel::parse(s).unwrap().name(), s);
        }
        assert_eq!(HydroModel::parse("all").unwrap().name(), "cooling+eos+jump");
        assert_eq!(
            HydroModel::parse("all+kappa-md").unwrap().name(),
            "cooling+eos+jump+kappa-md"
        );
        assert!(HydroModel::parse("bogus").is_err());
        assert_eq!(HydroModel::default(), HydroModel::PAPER);
    }

    #[test]
    fn dilute_zeta_is_eight_thirds_and_xi_four_thirds_of_the_3d_path() {
        let z = 1e7;
        let c = &Henderson::PAPER;
        let xi = jump_length(c, z);
        let ell = mean_free_path(c, z);
        assert!((xi / ell - 8.0 / 3.0).abs() < 1e-5, "{}", xi / ell);
        let n = crate::units::N_CLOSE / z;
        assert!((xi * 2f64.sqrt() * n - 4.0 / 3.0).abs() < 1e-5);
    }

    #[test]
    fn pade_closure_is_close_to_henderson_and_its_jets_are_consistent() {
        let p = Pade::get();
        for z in [1.5, 2.0, 5.0, 20.0] {
            let h = Henderson::PAPER;
            let (fh, fp) = (h.f_jet(z).0, p.f_jet(z).0);
            assert!((fh / fp - 1.0).abs() < 0.05, "F at {z}: {fh} vs {fp}");
            let (qh, qp) = (h.q_jet(z).0, p.q_jet(z).0);
            assert!((qh / qp - 1.0).abs() < 0.05, "Q at {z}");
            let h = 1e-5 * z;
            let fd = (p.g(z + h) - p.g(z - h)) / (2.0 * h);
            assert!((fd - p.dg_dz(z)).abs() < 1e-7 * p.dg_dz(z).abs());
            let fd = (p.f_jet(z + h).0 - p.f_jet(z - h).0) / (2.0 * h);
            assert!((fd - p.f_jet(z).1).abs() < 1e-6 * p.f_jet(z).1.abs().max(1e-3));
        }
    }

    /// A constant κ factor c is Λ → Λ/c in the density equation
    /// (c F ∇Z = Λ Q ⇔ F ∇Z = (Λ/c) Q), so kappa-md with c(ν) ≡ 1.25 has
    /// the density profile of the paper's model at Λ/1.25; and c ≡ 1 is the
    /// paper's model. The jump length scales with c. A κ that is not
    /// positive on 0 ≤ ν ≤ 1, or a missing correction, is refused naming
    /// `--kappa`.
    #[test]
    fn kappa_md_constant_factor_is_a_rescaled_lambda() {
        let (om, lam, f) = (1.93, 84.8, 0.2486);
        let p = HydroParams::new(om, lam, WallSetting::Main).unwrap();
        let scale = |c: KappaCorrection| {
            Some(PhysicalScale {
                mu: 0.92,
                r_unit: 22.5,
                t_wall: 1.0,
                kappa: Some(c),
            })
        };
        let km = HydroModel::parse("kappa-md").unwrap();
        let paper = |l: f64| {
            let p = HydroParams::new(om, l, WallSetting::Main).unwrap();
            solve_from_f(HydroModel::PAPER, &p, f, None, 1e-10).unwrap()
        };
        let one = solve_from_f(km, &p, f, scale(KappaCorrection::exact(1.0, 0.0)), 1e-10).unwrap();
        let c = solve_from_f(km, &p, f, scale(KappaCorrection::exact(1.25, 0.0)), 1e-10).unwrap();
        let (p1, pc) = (paper(lam), paper(lam / 1.25));
        for r in [1.0, 1.3, 1.6, om] {
            let rel = |a: &ModelState, b: &ModelState| a.state.z(r) / b.state.z(r) - 1.0;
            assert!(rel(&one, &p1).abs() < 1e-8, "c = 1 at r = {r}");
            assert!(rel(&c, &pc).abs() < 1e-8, "c = 1.25 at r = {r}");
            assert!(rel(&c, &p1).abs() > 1e-3, "c = 1.25 changes the profile");
        }
        let jm = HydroModel::parse("jump+kappa-md").unwrap();
        let j1 = solve_from_f(jm, &p, f, scale(KappaCorrection::exact(1.0, 0.0)), 1e-10).unwrap();
        let j2 = solve_from_f(jm, &p, f, scale(KappaCorrection::exact(2.0, 0.0)), 1e-10).unwrap();
        let z_ratio = j2.state.z_thermal() / j1.state.z_thermal();
        let ell_ratio = j2.mean_free_path / j1.mean_free_path;
        // ξ ∝ c κ(ν_wall); ℓ depends on the wall density only.
        let xi_per_ell =
            (j2.jump_length / j2.mean_free_path) / (j1.jump_length / j1.mean_free_path);
        assert!(z_ratio != 1.0 && ell_ratio.is_finite());
        let expected = jump_length(&Henderson::PAPER, j2.state.z_thermal())
            / jump_length(&Henderson::PAPER, j1.state.z_thermal())
            * 2.0
            / ell_ratio;
        assert!(
            (xi_per_ell - expected).abs() < 1e-12,
            "{xi_per_ell} vs {expected}"
        );
        for bad in [
            KappaCorrection::exact(0.0, 1.0),
            KappaCorrection::exact(1.0, -1.0),
        ] {
            let e = solve_from_f(km, &p, f, scale(bad), 1e-10).unwrap_err();
            assert_eq!(
                e.invalid_parameter().unwrap().param,
                crate::Param::Kappa,
                "{e}"
            );
        }
        let e = solve_from_f(km, &p, f, None, 1e-10).unwrap_err();
        assert_eq!(e.invalid_parameter().unwrap().param, crate::Param::Kappa);
    }
}
