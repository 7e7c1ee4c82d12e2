//! The discrete bifurcation point of the k = 1 branch: the θ-independent
//! discrete state (parameter f) at which the k = 1 matrix `M` of
//! [`super::steady::k1_determinant`] is singular (Brent on f, started from
//! the continuous marginal border of [`crate::hydro::stability`]), and the
//! discrete null vector `τ₀ = ξ(r) cos θ` along which the branch leaves it.
use super::grid::Grid;
use super::steady::{k1_determinant, k1_null_vector, radial_state_at_f};
use crate::hydro::HydroError;
use crate::hydro::annular::solve_from_f;
use crate::hydro::roots::brent;
use crate::hydro::stability::marginal_interval;

/// Which marginal point of mode k = 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum BorderSide {
    /// The lower border f_min (dilute side).
    Low,
    /// The upper border f_max (dense side).
    High,
}

impl BorderSide {
    /// `"low"` or `"high"`.
    pub fn name(self) -> &'static str {
        match self {
            BorderSide::Low => "low",
            BorderSide::High => "high",
        }
    }
}

/// The discrete bifurcation point of mode k = 1.
#[derive(Debug, Clone)]
pub struct Bifurcation {
    /// The grid.
    pub grid: Grid,
    /// Which border.
    pub border: BorderSide,
    /// f of the discrete bifurcation point.
    pub f: f64,
    /// The continuous marginal border ([`marginal_interval`], rtol 1e-9).
    pub f_continuous: f64,
    /// The other continuous border of the unstable interval.
    pub f_other_continuous: f64,
    /// z at the thermal wall.
    pub z_thermal: f64,
    /// Row values of the θ-independent state (all `nr + 1` rows).
    pub rows: Vec<f64>,
    /// The k = 1 null vector over [`Grid::radial_rows`].
    pub xi: Vec<f64>,
}

/// The k = 1 bifurcation point at `border` on `grid`.
///
/// # Errors
/// [`HydroError::Unresolvable`] if mode k = 1 is stable for every f at
/// these parameters; [`HydroError::NoBracket`] if the discrete point cannot
/// be bracketed near the continuous one; solver errors.
pub fn bifurcation_point(grid: &Grid, border: BorderSide) -> Result<Bifurcation, HydroError> {
    let p = *grid.params();
    let Some((f_lo, f_hi)) = marginal_interval(&p, 1.0, 1e-9)? else {
        return Err(HydroError::Unresolvable {
            what: "k = 1 bifurcation".to_string(),
            reason: format!(
                "mode k = 1 is linearly stable for every f at Ω = {}, Λ = {}, {} setting (k_max < 1)",
                p.omega(),
                p.lambda(),
                p.setting().name()
            ),
        });
    };
    let (f_c, f_other) = match border {
        BorderSide::Low => (f_lo, f_hi),
        BorderSide::High => (f_hi, f_lo),
    };
    let state = solve_from_f(&p, f_c, 1e-10)?;
    let guess: Vec<f64> = (0..=grid.nr()).map(|i| state.z(grid.radius(i))).collect();
    let det_at = |f: f64| -> Result<f64, HydroError> {
        let rows = radial_state_at_f(grid, f, &guess)?;
        Ok(k1_determinant(grid, &rows))
    };
    let d0 = det_at(f_c)?;
    let mut delta = 1e-3;
    let mut bracket = None;
    while delta < 0.2 {
        let a = f_c * (1.0 - delta);
        let b = f_c * (1.0 + delta);
        if det_at(a)? * d0 <= 0.0 {
            bracket = Some((a, f_c));
            break;
        }
        if det_at(b)? * d0 <= 0.0 {
            bracket = Some((f_c, b));
            break;
        }
        delta *= 2.0;
    }
    let Some((a, b)) = bracket else {
        return Err(HydroError::NoBracket {
            what: format!("discrete k = 1 bifurcation ({} border)", border.name()),
            lo: f_c * 0.8,
            hi: f_c * 1.2,
        });
    };
    let f_b = brent("discrete k = 1 bifurcation", det_at, a, b, 1e-13 * f_c)?;
    let rows = radial_state_at_f(grid, f_b, &guess)?;
    let zt = rows[grid.thermal_row()];
    let xi = k1_null_vector(grid, &rows)?;
    Ok(Bifurcation {
        grid: grid.clone(),
        border,
        f: grid.radial_f(&rows),
        f_continuous: f_c,
        f_other_continuous: f_other,
        z_thermal: zt,
        rows,
        xi,
    })
}
