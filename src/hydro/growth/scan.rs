//! Families of growth-rate problems: the dispersion relation γ(k), scans
//! γ₀(f), and the zero crossing of γ₀ next to a hydrostatic marginal border.
use super::{GrowthProblem, Spectrum};
use crate::InvalidParameter;
use crate::hydro::HydroError;
use crate::hydro::annular::{self, HydroParams};
use crate::hydro::model::WallBc;
use crate::hydro::roots::brent_known;

/// Tolerance of the annular solves under a growth rate: the base state
/// enters the operator through `z, z'` on the grid, so it is solved well
/// below the 1e-6 target of the rate (1e-12, above the 1e-14 floor).
pub const STATE_RTOL: f64 = 1e-12;

/// γ(k) for `k = 1 … kmax` of one state.
///
/// # Errors
/// As [`GrowthProblem::converged`]; [`HydroError::Invalid`] for `kmax = 0`.
pub fn dispersion(prob: &GrowthProblem, kmax: u32) -> Result<Vec<Spectrum>, HydroError> {
    if kmax == 0 {
        return Err(InvalidParameter::new(crate::Param::Kmax, kmax, "integer K ≥ 1").into());
    }
    (1..=kmax).map(|k| prob.converged(k)).collect()
}

/// One point of a γ₀(f) scan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScanPoint {
    /// Area fraction over close packing.
    pub f: f64,
    /// z at the elastic wall.
    pub z_omega: f64,
    /// The spectrum at this f.
    pub spectrum: Spectrum,
}

/// The spectrum of mode `k` at the state with area fraction `f`, with the
/// thermal-wall condition `bc` ([`GrowthProblem::with_wall_bc`]).
///
/// # Errors
/// As [`annular::solve_from_f`] and [`GrowthProblem::converged`].
pub fn at_f(
    p: &HydroParams,
    r_unit: f64,
    bc: WallBc,
    f: f64,
    k: u32,
) -> Result<ScanPoint, HydroError> {
    let state = annular::solve_from_f(p, f, STATE_RTOL)?;
    let spectrum = GrowthProblem::new(&state, r_unit)?
        .with_wall_bc(bc)
        .converged(k)?;
    Ok(ScanPoint {
        f: state.f(),
        z_omega: state.z_elastic(),
        spectrum,
    })
}

/// γ₀(f) of mode `k` on `points ≥ 2` area fractions equally spaced over
/// `[f_from, f_to]`.
///
/// # Errors
/// [`HydroError::Invalid`] for `points < 2` or f outside the achievable
/// range; solver errors as [`at_f`].
pub fn f_scan(
    p: &HydroParams,
    r_unit: f64,
    bc: WallBc,
    k: u32,
    (f_from, f_to): (f64, f64),
    points: usize,
) -> Result<Vec<ScanPoint>, HydroError> {
    if points < 2 {
        return Err(InvalidParameter::new(crate::Param::Points, points, "integer ≥ 2").into());
    }
    (0..points)
        .map(|i| {
            let f = f_from + (f_to - f_from) * i as f64 / (points - 1) as f64;
            at_f(p, r_unit, bc, f, k)
        })
        .collect()
}

/// The zero crossing of γ₀(f) for mode `k` near `f_guess`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Crossing {
    /// The f where γ₀ = 0 (Brent, to relative `1e-9`).
    pub f: f64,
    /// γ₀ at `f_guess (1 ∓ rel)` and `f_guess (1 ± rel)` (the bracket).
    pub bracket: [(f64, f64); 2],
    /// The spectrum at the crossing.
    pub spectrum: Spectrum,
}

/// Relative tolerance of [`crossing`]'s root in f.
pub const CROSSING_FTOL: f64 = 1e-9;

/// The zero of γ₀(f) of mode `k` bracketed by `f_guess (1 ± rel)`.
///
/// # Errors
/// [`HydroError::NoBracket`] if γ₀ has the same sign at both ends (no
/// crossing within `rel` of `f_guess`); solver errors as [`at_f`].
pub fn crossing(
    p: &HydroParams,
    r_unit: f64,
    bc: WallBc,
    k: u32,
    f_guess: f64,
    rel: f64,
) -> Result<Crossing, HydroError> {
    let (fa, fb) = (f_guess * (1.0 - rel), f_guess * (1.0 + rel));
    let ga = at_f(p, r_unit, bc, fa, k)?.spectrum.gamma();
    let gb = at_f(p, r_unit, bc, fb, k)?.spectrum.gamma();
    if ga.signum() == gb.signum() {
        return Err(HydroError::NoBracket {
            what: format!("zero of γ₀(f) for k = {k} (γ₀ = {ga:e}, {gb:e} at the ends)"),
            lo: fa,
            hi: fb,
        });
    }
    let f = brent_known(
        "zero of γ₀(f)",
        |f: f64| Ok(at_f(p, r_unit, bc, f, k)?.spectrum.gamma()),
        fa,
        ga,
        fb,
        gb,
        CROSSING_FTOL * f_guess,
    )?;
    Ok(Crossing {
        f,
        bracket: [(fa, ga), (fb, gb)],
        spectrum: at_f(p, r_unit, bc, f, k)?.spectrum,
    })
}
