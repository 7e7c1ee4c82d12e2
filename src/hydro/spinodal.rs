//! P(f) curves and the spinodal (negative azimuthal compressibility).
//!
//! Along the family of annular states parameterised by `z_el`:
//!
//! ```text
//! P = (1 + 2G(z_t))/z_t,      ∂P/∂f = P'(z_t) (∂z_t/∂z_el) / (∂f/∂z_el)
//! ```
//!
//! with `∂z_t/∂z_el`, `∂f/∂z_el` from the variational equations integrated
//! alongside the state (see [`super::annular`]): exact to the integrator
//! tolerance, no differencing. Since `P'(z) < 0` (the equation of state's
//! pressure grows with density) and `∂f/∂z_el < 0` (f is monotone), the
//! sign of `∂P/∂f` is the sign of `φ(z_el) = ∂z_t/∂z_el`, and the spinodal
//! borders are the roots of `φ`. They are bracketed by a scan of
//! `x = ln(z_el − Z*)`, in which every local minimum of `φ` on the grid is
//! refined (root of `∂φ/∂z_el`, second variations) so that a narrow dip
//! below zero between grid points is not missed, and then refined by Brent.
//!
//! # References
//! The paper, Section II ("Phase separation"), Fig. 4.
use super::HydroError;
use super::annular::{
    HydroParams, Sensitivities, check_rtol, dpressure_dz_thermal, pressure_of_z_thermal,
    sensitivities, z_elastic_search,
};
use super::constitutive::Z_STAR;
use super::roots::brent_known;

/// Number of scan points in `ln(z_el − Z*)`.
pub const SCAN_POINTS: usize = 48;

/// One point of a P(f) curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    /// z at the elastic wall.
    pub z_elastic: f64,
    /// Area fraction over close packing.
    pub f: f64,
    /// Rescaled pressure `p/(n_c T_0)`.
    pub pressure: f64,
    /// `(∂P/∂f)_{Λ,Ω}`.
    pub dp_df: f64,
}

impl CurvePoint {
    fn from_sens(p: &HydroParams, s: &Sensitivities) -> Self {
        CurvePoint {
            z_elastic: s.z_elastic,
            f: s.f,
            pressure: pressure_of_z_thermal(p, s.z_thermal),
            dp_df: dpressure_dz_thermal(p, s.z_thermal) * s.dzt / s.df,
        }
    }
}

/// The spinodal borders with the states there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpinodalBorders {
    /// Lower border f1 (the more dilute state).
    pub f1: f64,
    /// Upper border f2.
    pub f2: f64,
    /// z_el at f1.
    pub z_elastic_1: f64,
    /// z_el at f2.
    pub z_elastic_2: f64,
    /// P at f1 (a local maximum of P(f): P falls on (f1, f2)).
    pub p1: f64,
    /// P at f2 (a local minimum of P(f)).
    pub p2: f64,
}

fn x_of(z: f64) -> f64 {
    (z - Z_STAR).ln()
}
fn z_of(x: f64) -> f64 {
    Z_STAR + x.exp()
}

/// The P(f) curve on `n ≥ 2` states spaced uniformly in `ln(z_el − Z*)`
/// over [`z_elastic_search`], ordered by increasing f.
///
/// # Errors
/// Invalid `rtol` or `n < 2`; solver errors of the annular state.
pub fn pressure_curve(p: &HydroParams, n: usize, rtol: f64) -> Result<Vec<CurvePoint>, HydroError> {
    check_rtol(rtol)?;
    if n < 2 {
        return Err(crate::InvalidParameter::new("points", n, "≥ 2").into());
    }
    let (lo, hi) = z_elastic_search(p);
    let (xl, xh) = (x_of(lo), x_of(hi));
    (0..n)
        .rev()
        .map(|i| {
            let x = xl + (xh - xl) * i as f64 / (n - 1) as f64;
            Ok(CurvePoint::from_sens(
                p,
                &sensitivities(p, z_of(x), rtol, false)?,
            ))
        })
        .collect()
}

/// `∂P/∂f` of the state with `z_elastic`.
///
/// # Errors
/// As [`sensitivities`].
pub fn dp_df(p: &HydroParams, z_elastic: f64, rtol: f64) -> Result<f64, HydroError> {
    Ok(CurvePoint::from_sens(p, &sensitivities(p, z_elastic, rtol, false)?).dp_df)
}

/// A local minimum of `φ = ∂z_t/∂z_el` in `x = ln(z_el − Z*)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhiMinimum {
    /// `x` of the minimum.
    pub x: f64,
    /// `φ` there.
    pub phi: f64,
}

/// φ on the scan grid (with ∂φ/∂x), and the refined local minima of φ.
struct Scan {
    x: Vec<f64>,
    phi: Vec<f64>,
    minima: Vec<PhiMinimum>,
}

/// `(φ, ∂φ/∂x)` at `x`.
fn phi_dphi(p: &HydroParams, x: f64, rtol: f64) -> Result<(f64, f64), HydroError> {
    let s = sensitivities(p, z_of(x), rtol, true)?;
    // dφ/dx = dφ/dz_el · (z_el − Z*)
    Ok((s.dzt, s.d2zt * x.exp()))
}

fn scan(p: &HydroParams, rtol: f64, xl: f64, xh: f64, n: usize) -> Result<Scan, HydroError> {
    let xs: Vec<f64> = (0..n)
        .map(|i| xl + (xh - xl) * i as f64 / (n - 1) as f64)
        .collect();
    let mut phi = Vec::with_capacity(n);
    let mut dphi = Vec::with_capacity(n);
    for &x in &xs {
        let (a, b) = phi_dphi(p, x, rtol)?;
        phi.push(a);
        dphi.push(b);
    }
    let mut minima = Vec::new();
    for i in 1..n {
        if dphi[i - 1] < 0.0 && dphi[i] >= 0.0 {
            let xm = brent_known(
                "minimum of ∂z_t/∂z_el",
                |x| Ok(phi_dphi(p, x, rtol)?.1),
                xs[i - 1],
                dphi[i - 1],
                xs[i],
                dphi[i],
                rtol,
            )?;
            minima.push(PhiMinimum {
                x: xm,
                phi: phi_dphi(p, xm, rtol)?.0,
            });
        }
    }
    Ok(Scan { x: xs, phi, minima })
}

/// Local minima of `φ = ∂z_t/∂z_el` over the whole z_el search range
/// (used by the critical-point search).
///
/// # Errors
/// As [`sensitivities`].
pub fn phi_minima(p: &HydroParams, rtol: f64) -> Result<Vec<PhiMinimum>, HydroError> {
    let (lo, hi) = z_elastic_search(p);
    Ok(scan(p, rtol, x_of(lo), x_of(hi), SCAN_POINTS)?.minima)
}

/// The global minimum of `φ` in `x ∈ [xl, xh]`, by a scan of `n` points.
///
/// # Errors
/// [`HydroError::NoBracket`] if φ has no interior minimum there.
pub fn phi_minimum_in(
    p: &HydroParams,
    rtol: f64,
    xl: f64,
    xh: f64,
    n: usize,
) -> Result<PhiMinimum, HydroError> {
    let s = scan(p, rtol, xl, xh, n)?;
    s.minima
        .into_iter()
        .min_by(|a, b| a.phi.total_cmp(&b.phi))
        .ok_or(HydroError::NoBracket {
            what: "interior minimum of ∂z_t/∂z_el".into(),
            lo: z_of(xl),
            hi: z_of(xh),
        })
}

/// The spinodal borders, or `None` when P(f) is monotone.
///
/// # Errors
/// Solver errors; [`HydroError::Unresolvable`] if `φ` changes sign other
/// than exactly twice, or is negative at an end of the search range (the
/// spinodal would extend beyond it).
pub fn spinodal_borders(p: &HydroParams, rtol: f64) -> Result<Option<SpinodalBorders>, HydroError> {
    check_rtol(rtol)?;
    let (lo, hi) = z_elastic_search(p);
    let s = scan(p, rtol, x_of(lo), x_of(hi), SCAN_POINTS)?;
    let n = s.x.len();
    if s.phi[0] <= 0.0 || s.phi[n - 1] <= 0.0 {
        let end = if s.phi[0] <= 0.0 {
            format!("dense end z_Ω = {lo:.7}")
        } else {
            format!("dilute end z_Ω = {hi:e}")
        };
        return Err(HydroError::Unresolvable {
            what: "spinodal borders".into(),
            reason: format!(
                "∂P/∂f ≤ 0 at the {end} of the search range (Λ = {:e}, Ω = {}, {} setting): the spinodal extends beyond it",
                p.lambda(),
                p.omega(),
                p.setting().name()
            ),
        });
    }
    // Sign changes on the grid, with refined minima inserted as extra nodes.
    let mut nodes: Vec<(f64, f64)> = s.x.iter().copied().zip(s.phi.iter().copied()).collect();
    nodes.extend(s.minima.iter().map(|m| (m.x, m.phi)));
    nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let phi_of = |x: f64| Ok(sensitivities(p, z_of(x), rtol, false)?.dzt);
    let mut roots = Vec::new();
    for w in nodes.windows(2) {
        let ((xa, fa), (xb, fb)) = (w[0], w[1]);
        if (fa > 0.0) != (fb > 0.0) {
            roots.push(brent_known(
                "spinodal border (∂P/∂f = 0)",
                phi_of,
                xa,
                fa,
                xb,
                fb,
                rtol,
            )?);
        }
    }
    match roots.len() {
        0 => Ok(None),
        2 => {
            // larger z_el = smaller f
            let (x2, x1) = (roots[0], roots[1]);
            let s1 = sensitivities(p, z_of(x1), rtol, false)?;
            let s2 = sensitivities(p, z_of(x2), rtol, false)?;
            Ok(Some(SpinodalBorders {
                f1: s1.f,
                f2: s2.f,
                z_elastic_1: s1.z_elastic,
                z_elastic_2: s2.z_elastic,
                p1: pressure_of_z_thermal(p, s1.z_thermal),
                p2: pressure_of_z_thermal(p, s2.z_thermal),
            }))
        }
        k => Err(HydroError::Unresolvable {
            what: "spinodal borders".into(),
            reason: format!("∂P/∂f changes sign {k} times (expected 0 or 2)"),
        }),
    }
}

/// The spinodal interval `(f1, f2)`, or `None` when P(f) is monotone.
///
/// # Errors
/// As [`spinodal_borders`].
pub fn spinodal(p: &HydroParams, rtol: f64) -> Result<Option<(f64, f64)>, HydroError> {
    Ok(spinodal_borders(p, rtol)?.map(|b| (b.f1, b.f2)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::annular::{WallSetting, f_of_z_elastic, z_elastic_of_f};

    #[test]
    fn pressure_of_z_is_decreasing_so_the_border_is_a_root_of_dzt() {
        let p = HydroParams::new(4.0, 81.0, WallSetting::Main).unwrap();
        let mut z = Z_STAR * 1.000_001;
        while z < 1e6 {
            assert!(dpressure_dz_thermal(&p, z) < 0.0, "P'({z}) ≥ 0");
            z *= 1.1;
        }
    }

    #[test]
    fn borders_are_stationary_points_of_p_of_f_checked_by_differences() {
        // Independent of the variational equations: P(f) from plain solves at
        // f1 ± δ, f2 ± δ shows an extremum (max at f1, min at f2).
        let p = HydroParams::new(1.5, 1e4, WallSetting::Main).unwrap();
        let b = spinodal_borders(&p, 1e-10)
            .unwrap()
            .expect("spinodal at Λ = 1e4, Ω = 1.5");
        assert!(b.f1 < b.f2 && b.p1 > b.p2);
        let pf = |f: f64| {
            let z = z_elastic_of_f(&p, f, 1e-12).unwrap();
            crate::hydro::annular::solve_from_z_elastic(&p, z, 1e-12)
                .unwrap()
                .pressure()
        };
        for (f, is_min) in [(b.f1, false), (b.f2, true)] {
            let d = 1e-3 * f;
            let (pm, p0, pp) = (pf(f - d), pf(f), pf(f + d));
            if is_min {
                assert!(pm > p0 && pp > p0, "P not minimal at f2");
            } else {
                assert!(pm < p0 && pp < p0, "P not maximal at f1");
            }
            // the centred slope is O(d²) relative to the one-sided ones
            let one_sided = (pp - p0).abs() / d;
            assert!(((pp - pm) / (2.0 * d)).abs() < 1e-2 * one_sided);
        }
        // And f at the border z_el is consistent with the plain map.
        assert!(crate::tol::close_rel(
            f_of_z_elastic(&p, b.z_elastic_1, 1e-12).unwrap(),
            b.f1,
            1e-9
        ));
    }

    #[test]
    fn small_lambda_has_no_spinodal() {
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            let p = HydroParams::new(1.5, 100.0, setting).unwrap();
            assert_eq!(spinodal(&p, 1e-8).unwrap(), None);
            let c = pressure_curve(&p, 40, 1e-8).unwrap();
            assert!(
                c.windows(2)
                    .all(|w| w[1].f > w[0].f && w[1].pressure > w[0].pressure)
            );
            assert!(c.iter().all(|q| q.dp_df > 0.0));
        }
    }
}
