//! The prepared annular start (issue 23): a model's hydrostatic annular
//! state, mapped onto an MD run's annulus, as the radial profile
//! ([`RadialStart`]) the run draws its initial disks from.
//!
//! The mapping is the one every MD–hydro comparison uses
//! ([`crate::units::centre_accessible`]): hydrostatic r = 1 … Ω' in units of
//! R' = R_int + ½ is the disk centres' range R_int + ½ … R_ext − ½, with
//! Λ' and f' of N disks there. The table has [`START_ROWS`] radii evenly
//! spaced over that range:
//! ```text
//! n(r) ∝ 1/z(r/R'),     T(r) = T_w · T_hydro(r/R')     (T_hydro in T_w units)
//! ```
//! Only the shape of n is used by the draw; N is the run's.
use super::{CompareError, mu_wall_of, setting_of, t_wall_of};
use crate::InvalidParameter;
use crate::hydro::HydroParams;
use crate::hydro::model::{self, HydroModel, Kappa, PhysicalScale};
use crate::md::{Domain, MdConfig, RadialStart};
use crate::units::centre_accessible;

/// Radii of the start table (evenly spaced over the centres' range).
pub const START_ROWS: usize = 2001;

/// The hydrostatic annular state of `model` for the run `cfg` (its Ω,
/// R_int, N, μ, walls and T_w) as a radial start table.
///
/// # Errors
/// [`CompareError::Invalid`] (`model`) for a kappa-md model (its
/// correction is measured in a run, so it cannot prepare one), or
/// (`start`) outside an annulus; [`CompareError::Hydro`] when the
/// hydrostatic state has no solution (e.g. f' beyond its range).
pub fn annular_start(cfg: &MdConfig, model: HydroModel) -> Result<RadialStart, CompareError> {
    if model.kappa == Kappa::Measured {
        return Err(InvalidParameter::new(
            crate::Param::Model,
            model.name(),
            "a model without kappa-md for a prepared start (paper, jump, cooling, eos, all or their '+'-combinations): the κ correction is measured in a run, not known before it",
        )
        .into());
    }
    let &Domain::Annulus { r_int, omega, .. } = cfg.domain() else {
        return Err(InvalidParameter::new(
            crate::Param::Start,
            "annular",
            "the uniform start in the periodic box (the annular state needs an annulus)",
        )
        .into());
    };
    let map = centre_accessible(r_int, omega, cfg.mu(), cfg.n());
    let mut p = HydroParams::new(map.omega, map.lambda, setting_of(cfg))?
        .with_perturbation(cfg.perturbation());
    if let Some(mw) = mu_wall_of(cfg) {
        p = p.with_wall_loss(crate::hydro::wall::loss_group(mw, map.r_unit)?)?;
    }
    let scale = PhysicalScale {
        mu: cfg.mu(),
        r_unit: map.r_unit,
        t_wall: 1.0,
        kappa: None,
    };
    let st = model::solve_from_f(model, &p, map.f, Some(scale), super::RTOL)?;
    let t_wall = t_wall_of(cfg);
    let (lo, hi) = (map.r_unit, map.r_unit * map.omega);
    let mut r = Vec::with_capacity(START_ROWS);
    let mut n = Vec::with_capacity(START_ROWS);
    let mut t = Vec::with_capacity(START_ROWS);
    for i in 0..START_ROWS {
        let ri = if i + 1 == START_ROWS {
            hi
        } else {
            lo + (hi - lo) * i as f64 / (START_ROWS - 1) as f64
        };
        let x = (ri / map.r_unit).clamp(1.0, map.omega);
        r.push(ri);
        n.push(1.0 / st.state.z(x));
        t.push(t_wall * st.temperature(x));
    }
    let source = format!(
        "hydrostatic annular state, model {}: Ω' = {:.6}, Λ' = {:.6}, f' = {:.6}, R' = {} d (centre-accessible mapping of Ω = {omega}, R_int = {r_int} d, N = {}, μ = {}), T_w = {t_wall}",
        model.name(),
        map.omega,
        map.lambda,
        map.f,
        map.r_unit,
        cfg.n(),
        cfg.mu()
    );
    Ok(RadialStart::new(r, n, t, source)?)
}
