//! The hydrostatic binodal at fixed (Λ, Ω): both k = 1 branches followed
//! from their bifurcation points; each side's border is the fold of f
//! (subcritical) or the bifurcation itself (supercritical).
use super::bifurcation::BorderSide;
use super::branch::{BranchOptions, Criticality, follow_branch};
use crate::hydro::stability::marginal_interval;
use crate::hydro::{HydroError, HydroParams};

/// One side of the existence region of non-symmetric states at fixed (Λ, Ω).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BinodalSide {
    /// The discrete bifurcation f.
    pub bifurcation_f: f64,
    /// Sub- or supercritical.
    pub criticality: Criticality,
    /// The first fold of f, if any.
    pub fold_f: Option<f64>,
    /// The border: the fold (subcritical) or the bifurcation (supercritical);
    /// `None` if subcritical without a located fold.
    pub border_f: Option<f64>,
    /// How the branch ended.
    pub end: String,
}

/// The hydrostatic binodal at fixed (Λ, Ω): both k = 1 branches.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BinodalPoint {
    /// Ω.
    pub omega: f64,
    /// Continuous k = 1 marginal interval.
    pub marginal_f: Option<(f64, f64)>,
    /// Spinodal interval.
    pub spinodal_f: Option<(f64, f64)>,
    /// Low and high sides (`None` where mode k = 1 is stable).
    pub low: Option<BinodalSide>,
    /// The high side.
    pub high: Option<BinodalSide>,
}

/// The existence border of non-symmetric states on each side: the fold
/// where the bifurcation is subcritical, the marginal point where it is
/// supercritical.
///
/// # Errors
/// As [`follow_branch`] (a stable mode k = 1 is not an error: both sides `None`).
pub fn binodal_point(p: &HydroParams, opt: &BranchOptions) -> Result<BinodalPoint, HydroError> {
    let marginal = marginal_interval(p, 1.0, 1e-9)?;
    let spinodal = crate::hydro::spinodal::spinodal(p, 1e-9)?;
    let side = |border| -> Result<Option<BinodalSide>, HydroError> {
        if marginal.is_none() {
            return Ok(None);
        }
        let b = follow_branch(p, border, &opt.stopping_at_fold(true))?;
        let fold_f = b.folds.first().map(|f| f.f);
        Ok(Some(BinodalSide {
            bifurcation_f: b.bifurcation.f,
            criticality: b.criticality,
            fold_f,
            border_f: match b.criticality {
                Criticality::Supercritical => Some(b.bifurcation.f),
                Criticality::Subcritical => fold_f,
            },
            end: b.end.describe(),
        }))
    };
    Ok(BinodalPoint {
        omega: p.omega(),
        marginal_f: marginal,
        spinodal_f: spinodal,
        low: side(BorderSide::Low)?,
        high: side(BorderSide::High)?,
    })
}
