//! The annular (azimuthally symmetric) state, paper eq. (annular).
//!
//! ```text
//! [r F(z) z']' = r Λ Q(z)          on the annulus 1 ≤ r ≤ Ω
//! z' = 0, z = z_el                 at the elastic wall (r = Ω main, r = 1 swapped)
//! F(z) ∂z/∂n = −β_w h(z), z = z_el at an inelastic wall (super::wall; n into the wall)
//! ∫₁^Ω z⁻¹ r dr = (Ω² − 1) f / 2   normalisation
//! P = (1 + 2G(z_t))/z_t            pressure, z_t = z at the thermal wall
//! ```
//!
//! The Cauchy problem from the elastic wall is integrated to the thermal
//! wall as the first-order system `y = [z, w = r F(z) z', m = ∫ r/z dr]`,
//! optionally extended by its first and second variational equations with
//! respect to `z_el` (used for ∂P/∂f and for the critical point):
//!
//! ```text
//! z' = w/(rF)        w' = rΛQ        m' = r/z
//! v' = s/(rF) − wF'v/(rF²)           s' = rΛQ'v        m_v' = −r v/z²
//! u' = σ/(rF) − wF'u/(rF²) − 2F'vs/(rF²) − w(F''/F² − 2F'²/F³) v²/r
//! σ' = rΛ(Q'u + Q''v²)               m_u' = r(2v²/z³ − u/z²)
//! ```
//! with `v = ∂z/∂z_el`, `u = ∂²z/∂z_el²` (and likewise for `w`, `m`).
//!
//! Integrator: `ode_solvers::Dop853` (Dormand–Prince 8(5,3), error
//! control on every component). Its own dense output only samples a fixed
//! grid `dx`, so the continuous extension is our quintic Hermite
//! interpolant through `(z, z', z'')` at the accepted steps, with `z''`
//! from the ODE itself: local error O(h⁶) in `z`, O(h⁵) in `z'`.
//!
//! # References
//! The paper, Section II, eq. (annular) and the paragraph below it;
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving ODEs I*, II.5 (DOP853).
use super::HydroError;
use super::closure::{Constitutive, Henderson, Z_SEARCH_MIN};
use super::constitutive::Z_STAR;
use super::roots::brent_known;
use crate::InvalidParameter;
use nalgebra::SVector;
use ode_solvers::{Dop853, OutputType, System};
use std::cell::Cell;

pub use super::params::{HydroParams, WallSetting};

/// Smallest accepted relative tolerance.
pub const RTOL_MIN: f64 = 1e-14;
/// Largest accepted relative tolerance.
pub const RTOL_MAX: f64 = 1e-2;

/// The z_el interval searched by [`solve_from_f`], [`f_range`] and the
/// spinodal scan: from `Z*(1 + 1e-6)` (near the Carnahan–Starling
/// singularity, f close to its supremum 1/Z* = 2√3/π) to
/// `max(1e4, 100 Ω √Λ)` (very dilute: there the loss changes z by a
/// relative O(ΛΩ²/z_el²) only, so the state is nearly uniform).
pub fn z_elastic_search(p: &HydroParams) -> (f64, f64) {
    (
        Z_ELASTIC_SEARCH.0,
        (100.0 * p.omega() * p.lambda().sqrt()).max(Z_ELASTIC_SEARCH.1),
    )
}

/// The base z_el search interval `(Z*(1 + 1e-6), 1e4)`; it equals
/// [`z_elastic_search`] whenever `100 Ω √Λ ≤ 1e4`, which extends the upper
/// end otherwise.
pub const Z_ELASTIC_SEARCH: (f64, f64) = (Z_SEARCH_MIN, 1e4);

/// Any state component beyond this magnitude is treated as a blow-up.
const BLOWUP: f64 = 1e100;

pub(crate) fn check_rtol(rtol: f64) -> Result<f64, HydroError> {
    Ok(InvalidParameter::check_in(
        crate::Param::Rtol,
        rtol,
        RTOL_MIN,
        RTOL_MAX,
        "1e-14 ≤ rtol ≤ 1e-2",
    )?)
}

fn check_z_elastic(z_elastic: f64) -> Result<f64, HydroError> {
    Ok(InvalidParameter::check_gt(
        crate::Param::ZOmega,
        z_elastic,
        Z_STAR,
        "z_Ω > π/(2√3) ≈ 0.906900 (finite)",
    )?)
}

/// Integrator statistics of one Cauchy solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected steps.
    pub rejected: u32,
}

/// Quantities at the thermal wall and their sensitivities to z_el.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensitivities {
    /// z at the elastic wall.
    pub z_elastic: f64,
    /// z at the thermal wall.
    pub z_thermal: f64,
    /// The normalisation f.
    pub f: f64,
    /// ∂z_t/∂z_el.
    pub dzt: f64,
    /// ∂f/∂z_el.
    pub df: f64,
    /// ∂²z_t/∂z_el² (NaN unless second order was requested).
    pub d2zt: f64,
    /// ∂²f/∂z_el² (NaN unless second order was requested).
    pub d2f: f64,
    /// Integrator statistics.
    pub stats: SolverStats,
}

/// Flags shared between the right-hand side and the step callback.
#[derive(Default)]
struct Watch {
    left_domain: Cell<bool>,
    blowup: Cell<Option<(f64, f64)>>,
}

/// The Cauchy system `[z, w, m, r]` (`N = 4`), + first variations
/// `[v, s, m_v]` (`N = 7`), + second variations `[u, σ, m_u]` (`N = 10`).
struct Cauchy<'a, const N: usize> {
    lambda: f64,
    watch: &'a Watch,
    closure: &'a dyn Constitutive,
}

impl<const N: usize> System<f64, SVector<f64, N>> for Cauchy<'_, N> {
    fn system(&self, _r: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) {
        let z = y[0];
        if !(z > self.closure.z_min() && z < BLOWUP) {
            // Outside the physical domain: return a huge (finite) slope so
            // that the error estimate rejects the step and the step shrinks.
            self.watch.left_domain.set(true);
            dy.fill(1e150);
            return;
        }
        // The radius is carried as a state component (autonomous form):
        // ode_solvers 0.6.2's DOP853 tableau has c12 = 0 instead of 1, which
        // makes it only first-order accurate in an explicit x-dependence.
        let (w, r) = (y[1], y[3]);
        let (f, fp, fpp) = self.closure.f_jet(z);
        let (q, qp, qpp) = self.closure.q_jet(z);
        let rf = r * f;
        dy[0] = w / rf;
        dy[1] = r * self.lambda * q;
        dy[2] = r / z;
        dy[3] = 1.0;
        if N >= 7 {
            let (v, s) = (y[4], y[5]);
            dy[4] = s / rf - w * fp * v / (rf * f);
            dy[5] = r * self.lambda * qp * v;
            dy[6] = -r * v / (z * z);
            if N >= 10 {
                let (u, sg) = (y[7], y[8]);
                dy[7] = sg / rf
                    - w * fp * u / (rf * f)
                    - 2.0 * fp * v * s / (rf * f)
                    - w * (fpp / (f * f) - 2.0 * fp * fp / (f * f * f)) * v * v / r;
                dy[8] = r * self.lambda * (qp * u + qpp * v * v);
                dy[9] = r * (2.0 * v * v / (z * z * z) - u / (z * z));
            }
        }
    }

    fn solout(&mut self, r: f64, y: &SVector<f64, N>, _dy: &SVector<f64, N>) -> bool {
        if let Some(bad) = y.iter().find(|v| v.is_nan() || v.abs() >= BLOWUP) {
            self.watch.blowup.set(Some((r, *bad)));
            return true;
        }
        false
    }
}

/// Raw result of one Cauchy integration.
struct Trajectory<const N: usize> {
    r: Vec<f64>,
    y: Vec<SVector<f64, N>>,
    stats: SolverStats,
}

fn integrate<const N: usize>(
    p: &HydroParams,
    z_el: f64,
    rtol: f64,
) -> Result<Trajectory<N>, HydroError> {
    integrate_with::<N>(p, z_el, rtol, &Henderson::of(p))
}

fn integrate_with<const N: usize>(
    p: &HydroParams,
    z_el: f64,
    rtol: f64,
    closure: &dyn Constitutive,
) -> Result<Trajectory<N>, HydroError> {
    let r0 = p.setting().elastic_r(p.omega());
    let r1 = p.setting().thermal_r(p.omega());
    let mut y0 = SVector::<f64, N>::zeros();
    y0[0] = z_el;
    y0[3] = r0;
    if N >= 7 {
        y0[4] = 1.0;
    }
    if !p.has_elastic_wall() {
        // F ∂z/∂n = −β_w h(z) (super::wall): w = rFz' = −n_r r β_w h, with
        // n_r = +1 at the outer wall, −1 at the inner one; its z_el
        // variations follow from h' and h''. At β_w = 0 nothing is set, so
        // the elastic wall's initial values stay exactly zero.
        let n_r = match p.setting() {
            WallSetting::Main => 1.0,
            WallSetting::Swapped => -1.0,
        };
        let a = -n_r * r0 * p.wall_loss();
        let (h, h1, h2) = closure.wall_h_jet(z_el);
        y0[1] = a * h;
        if N >= 7 {
            y0[5] = a * h1;
        }
        if N >= 10 {
            y0[8] = a * h2;
        }
    }
    let watch = Watch::default();
    let sys = Cauchy::<N> {
        lambda: p.lambda(),
        watch: &watch,
        closure,
    };
    // Absolute tolerance: the components start at 0 (w, m, variations);
    // a small multiple of rtol relative to their natural O(1)-or-larger scale.
    let atol = rtol * 1e-3;
    let h_max = (p.omega() - 1.0) / 8.0;
    let mut solver = Dop853::from_param(
        sys,
        r0,
        r1,
        0.0,
        y0,
        rtol,
        atol,
        0.9,
        0.0,
        0.333,
        6.0,
        h_max,
        0.0,
        200_000,
        1000,
        OutputType::Sparse,
    );
    let res = solver.integrate();
    let what = "annular Cauchy problem";
    let stats = match res {
        Ok(s) => SolverStats {
            evaluations: s.num_eval,
            accepted: s.accepted_steps,
            rejected: s.rejected_steps,
        },
        Err(e) => {
            let r = solver.x_out().last().copied().unwrap_or(r0);
            return Err(HydroError::Integration {
                what: what.to_string(),
                r,
                reason: format!(
                    "{e} (Λ = {:e}, Ω = {}, z_el = {z_el}, rtol = {})",
                    p.lambda(),
                    p.omega(),
                    super::error::tolerance(rtol)
                ),
            });
        }
    };
    if let Some((r, value)) = watch.blowup.get() {
        return Err(HydroError::BlowUp {
            what: format!(
                "annular state (Λ = {:e}, Ω = {}, z_el = {z_el})",
                p.lambda(),
                p.omega()
            ),
            r,
            value,
        });
    }
    let r = solver.x_out().clone();
    let y = solver.y_out().clone();
    let last = *r.last().unwrap_or(&r0);
    if (last - r1).abs() > 1e-12 * p.omega() || y.iter().any(|v| v.iter().any(|c| !c.is_finite())) {
        return Err(HydroError::Integration {
            what: what.to_string(),
            r: last,
            reason: "did not reach the thermal wall with a finite solution".to_string(),
        });
    }
    Ok(Trajectory { r, y, stats })
}

/// One node of the dense output: `z`, `z'`, `z''` at radius `r`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    r: f64,
    z: f64,
    dz: f64,
    d2z: f64,
}

/// The annular state: z(r) on [1, Ω] with dense output.
#[derive(Debug, Clone)]
pub struct AnnularState {
    params: HydroParams,
    /// Nodes sorted by increasing r.
    nodes: Vec<Node>,
    z_elastic: f64,
    z_thermal: f64,
    f: f64,
    /// `P = (1 + 2G(z_t))/z_t` with the closure's G.
    pressure: f64,
    stats: SolverStats,
}

impl AnnularState {
    /// `z(r)` by quintic Hermite interpolation through the accepted steps.
    ///
    /// Contract: `1 ≤ r ≤ Ω` (up to round-off, which is clamped); a radius
    /// outside is a caller bug, caught by a debug assertion. Use
    /// [`Self::try_z`] for untrusted radii.
    pub fn z(&self, r: f64) -> f64 {
        self.debug_check_r(r);
        self.hermite(r).0
    }

    fn debug_check_r(&self, r: f64) {
        let om = self.params.omega();
        debug_assert!(
            r >= 1.0 - 1e-12 * om && r <= om * (1.0 + 1e-12),
            "AnnularState::z: r = {r} outside [1, Ω = {om}]"
        );
    }

    /// `z'(r)`, as [`Self::z`].
    pub fn dz(&self, r: f64) -> f64 {
        self.debug_check_r(r);
        self.hermite(r).1
    }

    /// `z(r)`, or an error naming the range if `r ∉ [1, Ω]`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] for `r` outside the annulus.
    pub fn try_z(&self, r: f64) -> Result<f64, HydroError> {
        InvalidParameter::check_in("r", r, 1.0, self.params.omega(), "1 ≤ r ≤ Ω")?;
        Ok(self.z(r))
    }

    /// `z` at the elastic wall (the CLI's `z_omega`).
    pub fn z_elastic(&self) -> f64 {
        self.z_elastic
    }

    /// `z` at the thermal wall.
    pub fn z_thermal(&self) -> f64 {
        self.z_thermal
    }

    /// The area fraction over close packing, from the normalisation.
    pub fn f(&self) -> f64 {
        self.f
    }

    /// `P = (1 + 2G(z_t))/z_t`.
    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// The parameters.
    pub fn params(&self) -> &HydroParams {
        &self.params
    }

    /// Integrator statistics of the solve.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// The radii of the accepted integration steps (increasing).
    pub fn step_radii(&self) -> Vec<f64> {
        self.nodes.iter().map(|n| n.r).collect()
    }

    fn hermite(&self, r: f64) -> (f64, f64) {
        let n = &self.nodes;
        let r = r.clamp(n[0].r, n[n.len() - 1].r);
        let i = match n.binary_search_by(|x| x.r.total_cmp(&r)) {
            Ok(i) => return (n[i].z, n[i].dz),
            Err(i) => i.clamp(1, n.len() - 1),
        };
        let (a, b) = (n[i - 1], n[i]);
        let h = b.r - a.r;
        let t = (r - a.r) / h;
        let (t2, t3) = (t * t, t * t * t);
        let (t4, t5) = (t3 * t, t3 * t2);
        let h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
        let h1 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
        let h2 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5);
        let h3 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5;
        let h4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
        let h5 = 0.5 * (t3 - 2.0 * t4 + t5);
        let z = a.z * h0
            + h * a.dz * h1
            + h * h * a.d2z * h2
            + b.z * h3
            + h * b.dz * h4
            + h * h * b.d2z * h5;
        let d0 = -30.0 * t2 + 60.0 * t3 - 30.0 * t4;
        let d1 = 1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4;
        let d2 = 0.5 * (2.0 * t - 9.0 * t2 + 12.0 * t3 - 5.0 * t4);
        let d4 = -12.0 * t2 + 28.0 * t3 - 15.0 * t4;
        let d5 = 0.5 * (3.0 * t2 - 8.0 * t3 + 5.0 * t4);
        let dz = (a.z * d0 + h * a.dz * d1 + h * h * a.d2z * d2 - b.z * d0
            + h * b.dz * d4
            + h * h * b.d2z * d5)
            / h;
        (z, dz)
    }
}

/// `P = (1 + 2G(z_t))/z_t`, the rescaled pressure `p/(n_c T_0)` of a state
/// of the parameters `p` whose thermal-wall inverse density is `z_t`.
pub fn pressure_of_z_thermal(p: &HydroParams, z_t: f64) -> f64 {
    Henderson::of(p).pressure_of_z_thermal(z_t)
}

/// `dP/dz_t` (for the parameters `p`).
pub fn dpressure_dz_thermal(p: &HydroParams, z_t: f64) -> f64 {
    let h = Henderson::of(p);
    let gp = h.dg_dz(z_t);
    (2.0 * gp * z_t - (1.0 + 2.0 * h.g(z_t))) / (z_t * z_t)
}

fn f_of_m(p: &HydroParams, m: f64) -> f64 {
    let sign = (p.setting().thermal_r(p.omega()) - p.setting().elastic_r(p.omega())).signum();
    2.0 * sign * m / (p.omega() * p.omega() - 1.0)
}

/// The annular state with inverse density `z_elastic` at the elastic wall.
///
/// # Errors
/// [`HydroError::Invalid`] for `z_elastic ≤ π/(2√3)` or rtol outside
/// `[1e-14, 1e-2]`; [`HydroError::Integration`] or [`HydroError::BlowUp`]
/// if the Cauchy problem cannot be integrated to the thermal wall.
pub fn solve_from_z_elastic(
    p: &HydroParams,
    z_elastic: f64,
    rtol: f64,
) -> Result<AnnularState, HydroError> {
    solve_from_z_elastic_with(p, z_elastic, rtol, &Henderson::of(p))
}

/// [`solve_from_z_elastic`] with another constitutive closure (model
/// variants, [`super::model`]); `&Henderson::of(p)` is the paper's, bitwise.
/// The closure carries its own coefficient c: pass `Henderson::of(p)`, so
/// that the perturbation of `p` (if any) acts.
///
/// # Errors
/// As [`solve_from_z_elastic`]; `--z-omega` must exceed the closure's
/// [`Constitutive::z_min`].
pub fn solve_from_z_elastic_with(
    p: &HydroParams,
    z_elastic: f64,
    rtol: f64,
    closure: &dyn Constitutive,
) -> Result<AnnularState, HydroError> {
    let p = *p;
    check_z_elastic(z_elastic)?;
    check_z_closure(z_elastic, closure)?;
    check_rtol(rtol)?;
    // The quintic Hermite interpolant's error scales as (h/L)⁶, DOP853's
    // local error as (h/L)⁸: integrating at rtol^{4/3} makes the dense
    // output as accurate as the end values (up to the 1e-14 floor).
    let tr = integrate_with::<4>(&p, z_elastic, rtol.powf(4.0 / 3.0).max(RTOL_MIN), closure)?;
    let mut nodes: Vec<Node> =
        tr.r.iter()
            .zip(&tr.y)
            .map(|(&r, y)| {
                let (z, w) = (y[0], y[1]);
                let (f, fp, _) = closure.f_jet(z);
                let (q, _, _) = closure.q_jet(z);
                let dz = w / (r * f);
                let d2z = (r * p.lambda() * q - (f + r * fp * dz) * dz) / (r * f);
                Node { r, z, dz, d2z }
            })
            .collect();
    // Dop853 may record a repeated initial point; keep r strictly increasing.
    nodes.sort_by(|a, b| a.r.total_cmp(&b.r));
    nodes.dedup_by(|a, b| a.r == b.r);
    let last = tr.y.last().expect("at least the initial point");
    Ok(AnnularState {
        params: p,
        nodes,
        z_elastic,
        z_thermal: last[0],
        f: f_of_m(&p, last[2]),
        pressure: closure.pressure_of_z_thermal(last[0]),
        stats: tr.stats,
    })
}

/// z_t, f and their first (and, if `second`, second) derivatives with
/// respect to z_el, from the variational equations.
///
/// # Errors
/// As [`solve_from_z_elastic`].
pub fn sensitivities(
    p: &HydroParams,
    z_elastic: f64,
    rtol: f64,
    second: bool,
) -> Result<Sensitivities, HydroError> {
    let p = *p;
    check_z_elastic(z_elastic)?;
    check_rtol(rtol)?;
    let sign = f_of_m(&p, 1.0);
    // The first-order components (z_T, f, dz_T, df) and, with `second`,
    // the second-order ones of the longer system.
    let (y, d2zt, d2f, stats) = if second {
        let tr = integrate::<10>(&p, z_elastic, rtol)?;
        let y = tr.y.last().expect("initial point");
        ([y[0], y[2], y[4], y[6]], y[7], sign * y[9], tr.stats)
    } else {
        let tr = integrate::<7>(&p, z_elastic, rtol)?;
        let y = tr.y.last().expect("initial point");
        ([y[0], y[2], y[4], y[6]], f64::NAN, f64::NAN, tr.stats)
    };
    Ok(Sensitivities {
        z_elastic,
        z_thermal: y[0],
        f: sign * y[1],
        dzt: y[2],
        df: sign * y[3],
        d2zt,
        d2f,
        stats,
    })
}

/// f of the state with `z_elastic`, without storing the profile.
///
/// # Errors
/// As [`solve_from_z_elastic`].
pub fn f_of_z_elastic(p: &HydroParams, z_elastic: f64, rtol: f64) -> Result<f64, HydroError> {
    f_of_z_elastic_with(p, z_elastic, rtol, &Henderson::of(p))
}

fn f_of_z_elastic_with(
    p: &HydroParams,
    z_elastic: f64,
    rtol: f64,
    closure: &dyn Constitutive,
) -> Result<f64, HydroError> {
    check_z_elastic(z_elastic)?;
    check_z_closure(z_elastic, closure)?;
    check_rtol(rtol)?;
    let p = *p;
    let tr = integrate_with::<4>(&p, z_elastic, rtol, closure)?;
    Ok(f_of_m(&p, tr.y.last().expect("initial point")[2]))
}

/// The achievable interval `(f_min, f_max)` = `(f(z_hi), f(z_lo))` over
/// [`z_elastic_search`] (f decreases with z_el).
///
/// # Errors
/// As [`solve_from_z_elastic`].
pub fn f_range(p: &HydroParams, rtol: f64) -> Result<(f64, f64), HydroError> {
    let (lo, hi) = z_elastic_search(p);
    Ok((f_of_z_elastic(p, hi, rtol)?, f_of_z_elastic(p, lo, rtol)?))
}

/// The z_el whose state has area fraction `f`: Brent's method on
/// `x = ln(z_el − Z*)` over [`z_elastic_search`], to relative accuracy
/// `rtol` in `z_el − Z*`.
///
/// # Errors
/// [`HydroError::Invalid`] (parameter `--f`, with the achievable range) if
/// `f` is outside [`f_range`]; solver errors as [`solve_from_z_elastic`].
pub fn z_elastic_of_f(p: &HydroParams, f: f64, rtol: f64) -> Result<f64, HydroError> {
    z_elastic_of_f_with(p, f, rtol, &Henderson::of(p))
}

fn z_elastic_of_f_with(
    p: &HydroParams,
    f: f64,
    rtol: f64,
    closure: &dyn Constitutive,
) -> Result<f64, HydroError> {
    check_rtol(rtol)?;
    let p = *p;
    let (zlo, zhi) = z_elastic_search(&p);
    let zlo = zlo.max(closure.z_search_min());
    // Tighter integration than the root tolerance, so the root is not noise-limited.
    let irtol = (rtol * 0.1).max(RTOL_MIN);
    let (fmin, fmax) = (
        f_of_z_elastic_with(&p, zhi, irtol, closure)?,
        f_of_z_elastic_with(&p, zlo, irtol, closure)?,
    );
    if !(f.is_finite() && f >= fmin && f <= fmax) {
        return Err(InvalidParameter::new(
            crate::Param::F,
            f,
            format!(
                "{fmin:.10} ≤ f ≤ {fmax:.10} (achievable at Ω = {}, Λ = {:e}, {} setting, z_Ω in [{zlo:.7}, {zhi:e}])",
                p.omega(),
                p.lambda(),
                p.setting().name()
            ),
        )
        .into());
    }
    let x = |z: f64| (z - Z_STAR).ln();
    let xr = brent_known(
        "z_Ω(f)",
        |x: f64| Ok(f_of_z_elastic_with(&p, Z_STAR + x.exp(), irtol, closure)? - f),
        x(zlo),
        fmax - f,
        x(zhi),
        fmin - f,
        rtol,
    )?;
    Ok(Z_STAR + xr.exp())
}

/// The annular state with area fraction `f` ([`z_elastic_of_f`], then
/// [`solve_from_z_elastic`]).
///
/// # Errors
/// As [`z_elastic_of_f`].
pub fn solve_from_f(p: &HydroParams, f: f64, rtol: f64) -> Result<AnnularState, HydroError> {
    let z = z_elastic_of_f(p, f, rtol)?;
    solve_from_z_elastic(p, z, rtol)
}

/// [`solve_from_f`] with another constitutive closure ([`super::model`]).
///
/// # Errors
/// As [`solve_from_f`].
pub fn solve_from_f_with(
    p: &HydroParams,
    f: f64,
    rtol: f64,
    closure: &dyn Constitutive,
) -> Result<AnnularState, HydroError> {
    let z = z_elastic_of_f_with(p, f, rtol, closure)?;
    solve_from_z_elastic_with(p, z, rtol, closure)
}

/// `z_el` above the closure's lower end of validity (Henderson: Z*, the
/// same as [`check_z_elastic`]).
fn check_z_closure(z_elastic: f64, closure: &dyn Constitutive) -> Result<f64, HydroError> {
    Ok(InvalidParameter::check_gt(
        crate::Param::ZOmega,
        z_elastic,
        closure.z_min(),
        &format!(
            "z_Ω > {:.6} (lower end of the {} closure)",
            closure.z_min(),
            closure.name()
        ),
    )?)
}

#[cfg(test)]
#[path = "annular_tests.rs"]
pub(crate) mod tests;
