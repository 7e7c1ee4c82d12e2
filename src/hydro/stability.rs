//! Marginal stability of the annular state (paper eqs. (MSA), (MSA_BC)).
//!
//! Linearising `∇·[F(Z)∇Z] = ΛQ(Z)` about the annular state `z(r)` with
//! `Z = z + ε Ξ(r) sin kθ`, the function `Γ = F(z) Ξ` obeys
//!
//! ```text
//! Γ'' + Γ'/r − (k²/r² + Λ Q'(z)/F(z)) Γ = 0,   Γ(thermal wall) = 0,   Γ'(elastic wall) = 0.
//! ```
//!
//! (At an inelastic non-thermal wall the last condition is the Robin
//! condition of [`wall_robin`].)
//!
//! In the log-radius measured from the thermal wall, `x = ln r` (main
//! setting, thermal wall at r = 1) or `x = ln(Ω/r)` (swapped setting,
//! thermal wall at r = Ω), this is a Schrödinger problem of unit weight on
//! `0 ≤ x ≤ L = ln Ω`:
//!
//! ```text
//! −Γ_xx + W(x) Γ = E Γ,   W(x) = r² Λ Q'(z(r))/F(z(r)),   E = −k²,
//! Γ(0) = 0 (thermal wall),   Γ_x(L) = 0 (elastic wall).
//! ```
//!
//! Its lowest eigenvalue `E₀` belongs to the fundamental radial mode (no
//! interior node). Mode `k` is marginal when `E₀ = −k²` and unstable when
//! `k² < −E₀` (the operator `−∂²ₓ + W + k²` then has a negative eigenvalue,
//! a growing direction of the linearised time-dependent problem), so the
//! marginal curve is `k(f) = √(−E₀(f))` and the annular state is unstable
//! *below* it, as the paper's Fig. 2 states. Where `E₀ ≥ 0` every mode is
//! stable. At `k → 0` the marginal condition is `∂z_t/∂z_Ω = 0`, i.e.
//! `∂P/∂f = 0`: the marginal borders tend to the spinodal borders.
//!
//! # Numerics
//! The eigenvalue problem is solved by [`super::sturm`] (scaled Prüfer
//! transform, bracketed Newton on the angle mismatch).
//!
//! Over the family of annular states the search variable is
//! `u = ln(z_Ω − Z*)` (as in [`super::annular::z_elastic_of_f`]), f being
//! monotone in z_Ω. A scan of 25 states tests the sign of `Δ(0)` (is any
//! mode unstable?) and computes `E₀` only where it is negative (if none is,
//! `E₀` everywhere, so that a narrow instability near the critical point is
//! still found). The scan brackets the minimum of `E₀` (→ `k_max`, refined
//! by Brent's minimisation) and the crossings `E₀ = −k²` (→ the instability
//! interval, refined by Brent's root finder on `Δ(−k²)/∂Δ/∂E`: one annular
//! solve and one Prüfer integration per iterate, the bracket re-verified at
//! full accuracy).
//!
//! # References
//! * The paper, Section II, eqs. (MSA), (MSA_BC), Figs. 2, 3, 9.
use super::HydroError;
use super::annular::{self, AnnularState, HydroParams, WallSetting, z_elastic_search};
use super::closure::Constitutive;
use super::constitutive::{Henderson, Z_STAR};
use super::error::not_converged;
use super::roots::brent_known;
use super::roots::brent_localmin;
use super::sturm::{EIG_FLOOR, GroundState, MAX_ODE_TOL, MIN_ODE_TOL, ModeProblem};
use crate::InvalidParameter;

/// Scan points of `E₀(u)` over the z_Ω search range.
const SCAN_POINTS: usize = 25;

/// The coefficient `W(x) = r² Λ Q'(z(r))/F(z(r))` of an annular state, with
/// `r = eˣ` (main setting) or `r = Ω e⁻ˣ` (swapped): `x = 0` is the
/// thermal wall, `x = ln Ω` the elastic wall.
pub fn mode_coefficient(state: &AnnularState) -> impl Fn(f64) -> f64 + '_ {
    let p = *state.params();
    let h = Henderson::of(&p);
    move |x: f64| {
        let r = match p.setting() {
            WallSetting::Main => x.exp(),
            WallSetting::Swapped => p.omega() * (-x).exp(),
        };
        let z = state.z(r);
        r * r * p.lambda() * h.dq_dz(z) / h.f_total(z)
    }
}

/// The mode problem of an annular state, on `[0, ln Ω]`.
///
/// # Errors
/// [`HydroError::Invalid`] if the coefficient is not finite (a broken state).
pub fn mode_problem(
    state: &AnnularState,
) -> Result<ModeProblem<impl Fn(f64) -> f64 + '_>, HydroError> {
    mode_problem_with(state, ThermalEnd::Ideal)
}

/// The thermal wall of the mode problem: the paper's `Γ = 0`, or the
/// linearised temperature jump of [`super::model`] ([`jump_robin`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThermalEnd {
    /// `T = T_w`: `Γ(0) = 0`.
    Ideal,
    /// The Knudsen-layer jump with the hydrostatic unit of length `r_unit`
    /// (d): `Γ(0) = ℓ Γ_x(0)`.
    Jump {
        /// R in disk diameters.
        r_unit: f64,
    },
}

/// [`mode_problem`] with the thermal-wall condition `end`.
///
/// # Errors
/// As [`mode_problem`]; [`HydroError::Invalid`] (R) for a jump with
/// `r_unit` not finite and positive.
pub fn mode_problem_with(
    state: &AnnularState,
    end: ThermalEnd,
) -> Result<ModeProblem<impl Fn(f64) -> f64 + '_>, HydroError> {
    let mut problem = ModeProblem::new(mode_coefficient(state), state.params().omega().ln())?;
    let alpha = wall_robin(state);
    if alpha != 0.0 {
        problem = problem.with_robin_end(alpha)?;
    }
    if let ThermalEnd::Jump { r_unit } = end {
        InvalidParameter::check_gt(crate::Param::RInt, r_unit, 0.0, "R > 0 disk diameters")?;
        problem = problem.with_robin_start(jump_robin(state, r_unit))?;
    }
    Ok(problem)
}

/// The extrapolation length `ℓ` (in x) of the linearised temperature jump
/// at the thermal wall, `Γ(0) = ℓ Γ_x(0)`. With `p₁ = 0` (k ≥ 1, u = 0),
/// `T₁ = P τ'(z) Ξ`, `Ξ = Γ/F`, the jump `T − T_w = −(n_r/R) ξ ∂_r T`
/// ([`super::model`], ξ(z) of the density only) linearises to
///
/// ```text
/// c₀ Γ + c₁ Γ_r = 0,   c₁ = (n_r/R) ξ τ',
/// c₀ = τ' + (n_r/R) z' (ξ τ'' + ξ_z τ' − ξ τ' F_z/F)      (at z_t, z' = dz/dr)
/// ```
/// and `Γ_r = s Γ_x / r_t` (`s = +1` main, −1 swapped), so
/// `ℓ = −c₁ s/(r_t c₀)`; `ℓ → ξ/R` where the wall flux vanishes.
pub fn jump_robin(state: &AnnularState, r_unit: f64) -> f64 {
    let p = state.params();
    let h = Henderson::of(p);
    let (r_t, n_r, s) = match p.setting() {
        WallSetting::Main => (1.0, -1.0, 1.0),
        WallSetting::Swapped => (p.omega(), 1.0, -1.0),
    };
    let z = state.z_thermal();
    let dz = state.dz(r_t);
    let (_, tau1, tau2) = num_dual::second_derivative(|x| x / (h.g_d(x) * 2.0 + 1.0), z);
    let (f, f_z, _) = h.f_jet(z);
    let xi = super::model::jump_length(&h, z);
    let xi_z = super::model::jump_length_dz(&h, z);
    let c1 = n_r / r_unit * xi * tau1;
    let c0 = tau1 + n_r / r_unit * dz * (xi * tau2 + xi_z * tau1 - xi * tau1 * f_z / f);
    -c1 * s / (r_t * c0)
}

/// The Robin coefficient `α = r_w β_w h'(z_w)/F(z_w)` of the non-thermal
/// wall in `x` (`Γ_x + αΓ = 0` at `x = ln Ω`): the linearised
/// `F ∂z/∂n = −β_w h(z)` ([`super::wall`]) acts on `Γ = F Ξ` as
/// `∂Γ/∂n = −β_w (h'/F) Γ`, and `∂/∂x = r_w ∂/∂n` at the wall in both
/// settings. Exactly 0 for the elastic wall.
pub fn wall_robin(state: &AnnularState) -> f64 {
    let p = state.params();
    if p.has_elastic_wall() {
        return 0.0;
    }
    let h = Henderson::of(p);
    let z_w = state.z_elastic();
    let r_w = p.setting().elastic_r(p.omega());
    r_w * p.wall_loss() * Constitutive::wall_h_jet(&h, z_w).1 / h.f_total(z_w)
}

/// The lowest eigenvalue `E₀` of the state's mode problem (see module docs).
///
/// # Errors
/// As [`ModeProblem::ground_state`].
pub fn ground_state(
    state: &AnnularState,
    rtol: f64,
    guess: Option<f64>,
) -> Result<GroundState, HydroError> {
    mode_problem(state)?.ground_state(rtol, guess)
}

/// [`ground_state`] with the thermal-wall condition `end`.
///
/// # Errors
/// As [`ground_state`].
pub fn ground_state_with(
    state: &AnnularState,
    rtol: f64,
    guess: Option<f64>,
    end: ThermalEnd,
) -> Result<GroundState, HydroError> {
    mode_problem_with(state, end)?.ground_state(rtol, guess)
}

/// `k(f)` of the fundamental radial mode: `√(−E₀)` when `E₀ < 0`; `None`
/// when `E₀ ≥ 0` (the state is stable for every `k ≥ 0`).
///
/// ```text
/// k(f)² = −E₀,   −Γ_xx + r²ΛQ'(z)/F(z) Γ = E₀ Γ,   Γ(thermal) = 0, Γ_x(elastic) = 0
/// ```
/// Accuracy: relative `rtol` on `k` for `k ≥ 1` (absolute `rtol` on `k²`
/// below), for the eigenproblem of the given state (whose own accuracy is
/// the caller's).
///
/// # Errors
/// [`HydroError::Invalid`] for `rtol` outside `[1e-14, 1e-2]`;
/// [`HydroError::NoConvergence`] if `E₀` cannot be computed to `rtol`.
///
/// # References
/// The paper, eqs. (MSA), (MSA_BC), Fig. 2.
pub fn marginal_k(state: &AnnularState, rtol: f64) -> Result<Option<f64>, HydroError> {
    Ok(ground_state(state, rtol, None)?.marginal_k())
}

// ===========================================================================
// Curves over the family of annular states
// ===========================================================================

/// One annular state of the family and its lowest mode eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// The search variable `u = ln(z_Ω − Z*)`.
    pub u: f64,
    /// z at the elastic wall.
    pub z_elastic: f64,
    /// The area fraction over close packing.
    pub f: f64,
    /// The lowest eigenvalue `E₀`; `k(f) = √(−E₀)` where negative.
    pub eig0: f64,
    /// The ODE tolerance of its eigenvalue iteration.
    pub ode_tol: f64,
}

impl CurvePoint {
    /// `k(f)`, or `None` where every mode is stable.
    pub fn k(&self) -> Option<f64> {
        (self.eig0 < 0.0).then(|| (-self.eig0).sqrt())
    }
}

/// Tolerance of the annular solves under an eigenvalue of accuracy `rtol`.
fn state_rtol(rtol: f64) -> f64 {
    (0.1 * rtol).max(annular::RTOL_MIN)
}

/// `z_Ω` of the search variable `u`.
fn z_of_u(u: f64) -> f64 {
    Z_STAR + u.exp()
}

/// The search range of `u` ([`z_elastic_search`], as `f_range` uses).
fn u_range(p: &HydroParams) -> (f64, f64) {
    let (lo, hi) = z_elastic_search(p);
    ((lo - Z_STAR).ln(), (hi - Z_STAR).ln())
}

/// The state at `u` and its `E₀`.
fn curve_point(
    p: &HydroParams,
    u: f64,
    rtol: f64,
    guess: Option<f64>,
    end: ThermalEnd,
) -> Result<CurvePoint, HydroError> {
    let z = z_of_u(u);
    let state = annular::solve_from_z_elastic(p, z, state_rtol(rtol))?;
    let gs = ground_state_with(&state, rtol, guess, end)?;
    Ok(CurvePoint {
        u,
        z_elastic: z,
        f: state.f(),
        eig0: gs.eig,
        ode_tol: gs.ode_tol,
    })
}

/// `E₀` on `n ≥ 2` states equally spaced in `u = ln(z_Ω − Z*)` over the
/// search range of [`z_elastic_search`] (`z_Ω` from `Z*(1 + 10⁻⁶)` to
/// `max(10⁴, 100 Ω √Λ)`; f decreasing along the list).
///
/// # Errors
/// [`HydroError::Invalid`] for bad parameters or `n < 2`; solver errors of
/// the annular state or the eigenvalue.
pub fn eig0_scan(p: &HydroParams, n: usize, rtol: f64) -> Result<Vec<CurvePoint>, HydroError> {
    eig0_scan_with(p, n, rtol, ThermalEnd::Ideal)
}

fn eig0_scan_with(
    p: &HydroParams,
    n: usize,
    rtol: f64,
    end: ThermalEnd,
) -> Result<Vec<CurvePoint>, HydroError> {
    let p = *p;
    annular::check_rtol(rtol)?;
    if n < 2 {
        return Err(InvalidParameter::new("points", n, "n ≥ 2").into());
    }
    let (u0, u1) = u_range(&p);
    let mut out: Vec<CurvePoint> = Vec::with_capacity(n);
    for i in 0..n {
        let u = u0 + (u1 - u0) * i as f64 / (n - 1) as f64;
        out.push(curve_point(&p, u, rtol, None, end)?);
    }
    Ok(out)
}

/// The maximum of the marginal curve `k(f)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KMax {
    /// `k_max = max_f k(f)`; `0` when the annular state is stable for every
    /// `k ≥ 0` at every f (`E₀ ≥ 0` throughout).
    pub k: f64,
    /// The f where the maximum is reached (where `E₀` is smallest, also when
    /// `k = 0`). Known only to about `√rtol` relative: `k` is stationary there.
    pub f: f64,
}

/// One state of the coarse scan: the sign of `E₀` always, its value where
/// negative (or where the fallback scan computed it).
#[derive(Debug, Clone, Copy, PartialEq)]
struct ScanPoint {
    u: f64,
    f: f64,
    /// `E₀` if computed; `None` for states known to have `E₀ > 0` only.
    eig0: Option<f64>,
}

impl ScanPoint {
    /// Is mode `k` (`E = −k²`) stable here?
    fn stable_for(&self, k: f64) -> bool {
        self.eig0.is_none_or(|l| l > -k * k)
    }
}

/// The refined minimum of `E₀(u)` and the scan it was bracketed on.
#[derive(Debug, Clone)]
struct CurveMinimum {
    scan: Vec<ScanPoint>,
    best: CurvePoint,
}

/// ODE tolerance of a sign-only test of `Δ` (the sign is re-verified where it matters).
fn sign_tol(rtol: f64) -> f64 {
    (0.1 * rtol).clamp(1e-10, 1e-6)
}

/// Scan the states, then refine the minimum of `E₀(u)` by Brent's `localmin`.
///
/// Phase 1: on [`SCAN_POINTS`] states equally spaced in `u`, the sign of
/// `Δ(0)` says whether `E₀ < 0` (one integration each); `E₀` is computed
/// only where negative. If no state is unstable, the smooth `E₀(u)` is
/// computed everywhere instead, so that a narrow instability between scan
/// points (near the critical point) is still found by the minimisation.
fn curve_minimum(p: &HydroParams, rtol: f64, end: ThermalEnd) -> Result<CurveMinimum, HydroError> {
    let p = *p;
    annular::check_rtol(rtol)?;
    let (u0, u1) = u_range(&p);
    let h = (u1 - u0) / (SCAN_POINTS - 1) as f64;
    let mut scan: Vec<ScanPoint> = Vec::with_capacity(SCAN_POINTS);
    for i in 0..SCAN_POINTS {
        let u = u0 + h * i as f64;
        let state = annular::solve_from_z_elastic(&p, z_of_u(u), state_rtol(rtol))?;
        let mp = mode_problem_with(&state, end)?;
        let eig0 = if mp.mismatch(0.0, sign_tol(rtol))?.delta < 0.0 {
            None
        } else {
            Some(mp.ground_state(rtol, None)?.eig)
        };
        scan.push(ScanPoint {
            u,
            f: state.f(),
            eig0,
        });
    }
    if scan.iter().all(|c| c.eig0.is_none()) {
        scan = eig0_scan_with(&p, SCAN_POINTS, rtol, end)?
            .into_iter()
            .map(|c| ScanPoint {
                u: c.u,
                f: c.f,
                eig0: Some(c.eig0),
            })
            .collect();
    }
    let value = |c: &ScanPoint| c.eig0.unwrap_or(f64::INFINITY);
    let i = (0..scan.len())
        .min_by(|&a, &b| value(&scan[a]).total_cmp(&value(&scan[b])))
        .expect("n ≥ 2");
    let m = scan[i];
    let m_eig = value(&m);
    let edge = i == 0 || i == scan.len() - 1;
    if edge && m_eig < 0.0 {
        // E₀ smallest at an end of the search range: the extremum is not
        // bracketed (k(f) would still grow beyond the searched f).
        return Err(HydroError::NoBracket {
            what: format!(
                "maximum of k(f) (E₀ smallest at the end z_Ω = {:e} of the search range)",
                z_of_u(m.u)
            ),
            lo: scan[scan.len() - 1].f,
            hi: scan[0].f,
        });
    }
    let start = curve_point(&p, m.u, rtol, Some(m_eig), end)?;
    if edge {
        // Stable everywhere, least stable at an end: nothing to refine.
        return Ok(CurveMinimum { scan, best: start });
    }
    // E₀ varies by O(|E₀|) over one scan spacing h, so E₀'' ~ |E₀|/h² and
    // ½ E₀'' δu² ≤ 0.1 rtol |E₀| needs δu ≲ h √(0.1 rtol).
    let u_tol = h * (0.1 * rtol).sqrt();
    let mut best = start;
    let mut eval = |u: f64| -> Result<f64, HydroError> {
        let c = curve_point(&p, u, rtol, Some(best.eig0), end)?;
        if c.eig0 < best.eig0 {
            best = c;
        }
        Ok(c.eig0)
    };
    brent_localmin(
        &mut eval,
        scan[i - 1].u,
        scan[i + 1].u,
        start.u,
        start.eig0,
        u_tol,
    )?;
    Ok(CurveMinimum { scan, best })
}

/// `k_max = max_f k(f)` of the fundamental radial mode and the f where it is
/// reached (`k = 0` if no mode is ever unstable).
///
/// A scan of 25 states equally spaced in `ln(z_Ω − Z*)` brackets the
/// minimum of `E₀`, refined by Brent's minimisation; `k_max` is accurate to
/// relative `rtol` (the f of the maximum only to about `√rtol`).
///
/// # Errors
/// [`HydroError::Invalid`] for bad parameters; [`HydroError::NoBracket`] if
/// `k(f)` is largest at an end of the search range; solver errors.
///
/// # References
/// The paper, Fig. 2 and its inset.
pub fn kmax(p: &HydroParams, rtol: f64) -> Result<KMax, HydroError> {
    let m = curve_minimum(p, rtol, ThermalEnd::Ideal)?;
    Ok(kmax_of(&m))
}

fn kmax_of(m: &CurveMinimum) -> KMax {
    KMax {
        k: m.best.k().unwrap_or(0.0),
        f: m.best.f,
    }
}

/// `Δ(−k²)/∂Δ/∂E` of the state at `u` (≈ `−k² − E₀`, sign exact: positive
/// where mode `k` is unstable).
fn instability_distance(
    p: &HydroParams,
    u: f64,
    k: f64,
    rtol: f64,
    ode_tol: f64,
    end: ThermalEnd,
) -> Result<f64, HydroError> {
    let state = annular::solve_from_z_elastic(p, z_of_u(u), state_rtol(rtol))?;
    Ok(mode_problem_with(&state, end)?
        .mismatch(-k * k, ode_tol)?
        .distance())
}

/// The instability interval of mode `k` from a refined curve minimum.
fn interval_of(
    p: &HydroParams,
    m: &CurveMinimum,
    k: f64,
    rtol: f64,
    end: ThermalEnd,
) -> Result<Option<(f64, f64)>, HydroError> {
    let target = -k * k;
    if m.best.eig0 >= target {
        return Ok(None);
    }
    let scan = &m.scan;
    // Several separate unstable intervals are not one (f_min, f_max).
    let crossings = scan
        .windows(2)
        .filter(|w| w[0].stable_for(k) != w[1].stable_for(k))
        .count();
    if crossings > 2 {
        return Err(not_converged(
            &format!("instability interval of mode k = {k}"),
            rtol,
            format!("E₀(f) crosses −k² {crossings} times: the unstable set is not one interval"),
        ));
    }
    // Stable scan points on each side of the minimum.
    let left = scan
        .iter()
        .rev()
        .find(|c| c.u < m.best.u && c.stable_for(k));
    let right = scan.iter().find(|c| c.u > m.best.u && c.stable_for(k));
    let (Some(left), Some(right)) = (left, right) else {
        return Err(HydroError::NoBracket {
            what: format!(
                "border of the instability interval of mode k = {k} (unstable up to the end of the z_Ω search range)"
            ),
            lo: scan[scan.len() - 1].f,
            hi: scan[0].f,
        });
    };
    // δE ≲ 0.1 rtol max(k², 1): the eigenvalue iteration's tolerance at the
    // minimum, rescaled from |E₀| to k².
    let ode_tol = (m.best.ode_tol * target.abs().max(EIG_FLOOR) / m.best.eig0.abs().max(EIG_FLOOR))
        .clamp(MIN_ODE_TOL, MAX_ODE_TOL);
    let p = *p;
    let distance = |u: f64| instability_distance(&p, u, k, rtol, ode_tol, end);
    let inner = distance(m.best.u)?;
    let border = |outer: &ScanPoint| -> Result<f64, HydroError> {
        let what = format!("border of the instability interval of mode k = {k}");
        let d_outer = distance(outer.u)?;
        if !(d_outer < 0.0 && inner > 0.0) {
            return Err(HydroError::NoBracket {
                what: format!("{what} (signs not confirmed at full accuracy)"),
                lo: outer.f.min(m.best.f),
                hi: outer.f.max(m.best.f),
            });
        }
        let u = brent_known(
            &what,
            distance,
            outer.u,
            d_outer,
            m.best.u,
            inner,
            0.1 * rtol,
        )?;
        Ok(annular::solve_from_z_elastic(&p, z_of_u(u), state_rtol(rtol))?.f())
    };
    let f_dense = border(left)?; // small z_Ω: dense side, large f
    let f_dilute = border(right)?;
    Ok(Some((f_dilute.min(f_dense), f_dilute.max(f_dense))))
}

/// The interval `(f_min, f_max)` where mode `k` (any `k > 0`; the paper's
/// modes are integers) is unstable: the two roots of `k(f) = k`, bracketed
/// on the scan of `E₀` and refined by Brent's method; `None` if `k ≥ k_max`.
///
/// ```text
/// f_min < f < f_max  ⇔  E₀(f) < −k²
/// ```
/// The borders are accurate to about relative `rtol` (the state and the
/// eigenproblem are solved to `rtol/10`), except where the interval
/// degenerates (`k → k_max`).
///
/// # Errors
/// [`HydroError::Invalid`] for `k` not finite and positive or bad
/// parameters; [`HydroError::NoBracket`] if the state is unstable up to an
/// end of the search range; [`HydroError::NoConvergence`] if the unstable
/// set is not one interval; solver errors.
pub fn marginal_interval(
    p: &HydroParams,
    k: f64,
    rtol: f64,
) -> Result<Option<(f64, f64)>, HydroError> {
    marginal_interval_with(p, k, rtol, ThermalEnd::Ideal)
}

/// [`marginal_interval`] with the thermal-wall condition `end` (the
/// jump model's marginal borders with [`ThermalEnd::Jump`]).
///
/// # Errors
/// As [`marginal_interval`].
pub fn marginal_interval_with(
    p: &HydroParams,
    k: f64,
    rtol: f64,
    end: ThermalEnd,
) -> Result<Option<(f64, f64)>, HydroError> {
    InvalidParameter::check_gt(crate::Param::K, k, 0.0, "k > 0 (finite)")?;
    let m = curve_minimum(p, rtol, end)?;
    interval_of(p, &m, k, rtol, end)
}

/// The spinodal of the thermal-wall condition `end`: the interval where
/// `E₀(f) < 0`, the `k → 0` limit of the marginal borders.
///
/// A `k = 0` solution of the mode problem is a neighbouring annular state
/// at the same pressure that meets the same wall conditions, so `E₀ = 0`
/// is `∂P/∂f = 0` of that condition's pressure: for [`ThermalEnd::Ideal`]
/// `∂z_t/∂z_Ω = 0` (computed by [`super::spinodal::spinodal`], bitwise the
/// paper's), for [`ThermalEnd::Jump`] the extrema of the jump pressure
/// `P = T_w/(τ_t − s (ξ/R) τ'_t z'_t)` ([`super::model::jump_pressure`];
/// tested against a fit of P(f) at its extremum).
///
/// # Errors
/// As [`super::spinodal::spinodal`] (ideal) or [`marginal_interval`] (jump).
pub fn spinodal_with(
    p: &HydroParams,
    rtol: f64,
    end: ThermalEnd,
) -> Result<Option<(f64, f64)>, HydroError> {
    match end {
        ThermalEnd::Ideal => super::spinodal::spinodal(p, rtol),
        ThermalEnd::Jump { .. } => {
            let m = curve_minimum(p, rtol, end)?;
            interval_of(p, &m, 0.0, rtol, end)
        }
    }
}

/// Marginal borders of one mode and the curve maximum, sharing one scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginalStability {
    /// [`marginal_interval`] of the mode.
    pub interval: Option<(f64, f64)>,
    /// [`kmax`].
    pub kmax: KMax,
}

/// [`marginal_interval`] and [`kmax`] at once (one scan, one minimisation):
/// what `validate hydro borders` needs.
///
/// # Errors
/// As [`marginal_interval`].
pub fn stability_borders(
    p: &HydroParams,
    k: f64,
    rtol: f64,
) -> Result<MarginalStability, HydroError> {
    stability_borders_with(p, k, rtol, ThermalEnd::Ideal)
}

/// [`stability_borders`] with the thermal-wall condition `end`.
///
/// # Errors
/// As [`marginal_interval`].
pub fn stability_borders_with(
    p: &HydroParams,
    k: f64,
    rtol: f64,
    end: ThermalEnd,
) -> Result<MarginalStability, HydroError> {
    InvalidParameter::check_gt(crate::Param::K, k, 0.0, "k > 0 (finite)")?;
    let m = curve_minimum(p, rtol, end)?;
    Ok(MarginalStability {
        interval: interval_of(p, &m, k, rtol, end)?,
        kmax: kmax_of(&m),
    })
}

// ===========================================================================
