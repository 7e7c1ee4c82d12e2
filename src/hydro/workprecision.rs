//! Work-precision study of the hydrostatic solvers.
//!
//! For each solver output and each tolerance `rtol` (default
//! 1e-3 … 1e-12 by decades) the value, its relative error against a
//! reference and the wall time of that one computation:
//!
//! * `tight`: the same code at [`WorkPrecisionOptions::reference_rtol`];
//! * `analytic`: the first-order small-Λ solution, for `z_t` and `f`, at
//!   Λ = 1e-6 where the O(Λ) correction is 5e-7 relative and the
//!   neglected O(Λ²) term about 1e-13 relative (so rel_error below ~1e-12
//!   is not resolved by this reference):
//!
//! ```text
//! z(r) = z_el + (ΛQ(z_el)/F(z_el)) φ(r),   φ = (r² − r_e²)/4 − (r_e²/2) ln(r/r_e)
//! f    = 1/z_el − (2/(Ω² − 1)) (ΛQ/F)/z_el² ∫₁^Ω r φ(r) dr
//! ```
//!
//! Cases: Ω = 1.5, Λ = 1e4, main setting, z_Ω = 2 for the annular map;
//! the spinodal and marginal (k = 1) borders and k_max at the same (Λ, Ω);
//! the critical point at Ω = 1.5 (main); the analytic case Ω = 2, Λ = 1e-6,
//! z_Ω = 2.
use super::HydroError;
use super::annular::{
    HydroParams, WallSetting, f_of_z_elastic, sensitivities, solve_from_z_elastic, z_elastic_of_f,
};
use super::constitutive::{f_total, q};
use super::critical::critical_point;
use super::spinodal::spinodal_borders;
use super::stability;
use std::time::Instant;

/// One row of the table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WorkPrecisionRow {
    /// What is measured (e.g. `spinodal_f1`).
    pub quantity: String,
    /// Tolerance passed to the solver.
    pub rtol: f64,
    /// The value obtained (NaN if the solver returned an error).
    pub value: f64,
    /// The reference value.
    pub reference: f64,
    /// `"tight"` (same code at the reference tolerance) or `"analytic"`.
    pub reference_kind: String,
    /// `|value − reference| / |reference|`.
    pub rel_error: f64,
    /// Wall time of this computation (one run), seconds.
    pub seconds: f64,
    /// Empty, or the solver's error message.
    pub note: String,
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkPrecisionOptions {
    /// Tolerances to measure.
    pub rtols: Vec<f64>,
    /// Tolerance of the `tight` reference.
    pub reference_rtol: f64,
    /// Include the marginal borders and k_max (`hydro::stability`).
    pub stability: bool,
    /// Include the critical point.
    pub critical: bool,
}

impl Default for WorkPrecisionOptions {
    fn default() -> Self {
        Self {
            rtols: (3..=12).map(|e| 10f64.powi(-e)).collect(),
            reference_rtol: 1e-13,
            stability: true,
            critical: true,
        }
    }
}

type Measure = Box<dyn Fn(f64) -> Result<Vec<f64>, HydroError>>;

fn timed(m: &Measure, rtol: f64) -> (Result<Vec<f64>, HydroError>, f64) {
    let t = Instant::now();
    let r = m(rtol);
    (r, t.elapsed().as_secs_f64())
}

/// The small-Λ analytic `(z_t, f)` of the main setting (see module docs).
pub fn small_lambda_reference(omega: f64, lambda: f64, z_el: f64) -> (f64, f64) {
    let re = omega;
    let eps = lambda * q(z_el) / f_total(z_el);
    let phi = |r: f64| (r * r - re * re) / 4.0 - re * re / 2.0 * (r / re).ln();
    // ∫₁^Ω r φ dr in closed form
    let prim = |r: f64| {
        r.powi(4) / 16.0
            - re * re * r * r / 8.0
            - re * re / 2.0 * (r * r / 2.0 * (r / re).ln() - r * r / 4.0)
    };
    let int_rphi = prim(omega) - prim(1.0);
    (
        z_el + eps * phi(1.0),
        1.0 / z_el - 2.0 / (omega * omega - 1.0) * eps / (z_el * z_el) * int_rphi,
    )
}

/// The work-precision table.
///
/// # Errors
/// Only if a reference computation fails (errors at a given `rtol` are
/// recorded in the row's `note`).
pub fn table(opts: &WorkPrecisionOptions) -> Result<Vec<WorkPrecisionRow>, HydroError> {
    let p = HydroParams::new(1.5, 1e4, WallSetting::Main)?;
    let z_el = 2.0;
    let mut groups: Vec<(Vec<&'static str>, Measure)> = vec![
        (
            vec!["f(z_omega)", "pressure"],
            Box::new(move |rtol| {
                let s = solve_from_z_elastic(&p, z_el, rtol)?;
                Ok(vec![s.f(), s.pressure()])
            }),
        ),
        (vec!["spinodal_f1", "spinodal_f2"], {
            Box::new(move |rtol| {
                let b = spinodal_borders(&p, rtol)?.ok_or(HydroError::NoConvergence {
                    what: "spinodal".into(),
                    rtol,
                    reason: "no spinodal found".into(),
                })?;
                Ok(vec![b.f1, b.f2])
            })
        }),
    ];
    // z_Ω(f) at the reference f of z_Ω = 2
    let f_ref = f_of_z_elastic(&p, z_el, opts.reference_rtol)?;
    groups.push((
        vec!["z_omega(f)"],
        Box::new(move |rtol| Ok(vec![z_elastic_of_f(&p, f_ref, rtol)?])),
    ));
    if opts.stability {
        groups.push((
            vec!["marginal_fmin_k1", "marginal_fmax_k1", "kmax"],
            Box::new(move |rtol| {
                let b = stability::stability_borders(&p, 1.0, rtol)?;
                let (a, c) = b.interval.ok_or(HydroError::NoConvergence {
                    what: "marginal interval".into(),
                    rtol,
                    reason: "mode k = 1 stable everywhere".into(),
                })?;
                Ok(vec![a, c, b.kmax.k])
            }),
        ));
    }
    if opts.critical {
        groups.push((
            vec!["critical_lambda_c", "critical_f_c", "critical_p_c"],
            Box::new(move |rtol| {
                let c = critical_point(1.5, WallSetting::Main, rtol)?;
                Ok(vec![c.lambda_c, c.f_c, c.p_c])
            }),
        ));
    }
    let mut rows = Vec::new();
    for (names, m) in &groups {
        // The tightest reference that works: reference_rtol, or up to 10× looser.
        let mut attempt = Err(HydroError::NoConvergence {
            what: "reference".into(),
            rtol: opts.reference_rtol,
            reason: "not tried".into(),
        });
        for factor in [1.0, 3.0, 10.0] {
            let ref_rtol = opts.reference_rtol * factor;
            attempt = timed(m, ref_rtol).0.map(|v| (v, ref_rtol));
            if attempt.is_ok() {
                break;
            }
        }
        let (reference, ref_rtol) = attempt?;
        let (_, ref_seconds) = timed(m, ref_rtol);
        for (i, name) in names.iter().enumerate() {
            rows.push(row(
                name,
                ref_rtol,
                Ok(reference[i]),
                reference[i],
                "tight",
                ref_seconds,
            ));
        }
        for &rtol in opts.rtols.iter().filter(|&&r| r > ref_rtol * (1.0 + 1e-9)) {
            let (v, secs) = timed(m, rtol);
            for (i, name) in names.iter().enumerate() {
                let vi = v.as_ref().map(|v| v[i]).map_err(|e| e.to_string());
                rows.push(row(name, rtol, vi, reference[i], "tight", secs));
            }
        }
    }
    // analytic small-Λ references
    let (omega, lambda, z0) = (2.0, 1e-6, 2.0);
    let pa = HydroParams::new(omega, lambda, WallSetting::Main)?;
    let (zt_a, f_a) = small_lambda_reference(omega, lambda, z0);
    for &rtol in std::iter::once(&opts.reference_rtol).chain(&opts.rtols) {
        let t = Instant::now();
        let s = sensitivities(&pa, z0, rtol, false);
        let secs = t.elapsed().as_secs_f64();
        let zt = s.as_ref().map(|s| s.z_thermal).map_err(|e| e.to_string());
        let f = s.as_ref().map(|s| s.f).map_err(|e| e.to_string());
        rows.push(row(
            "z_thermal small-Lambda",
            rtol,
            zt,
            zt_a,
            "analytic",
            secs,
        ));
        rows.push(row(
            "f(z_omega) small-Lambda",
            rtol,
            f,
            f_a,
            "analytic",
            secs,
        ));
    }
    Ok(rows)
}

fn row(
    quantity: &str,
    rtol: f64,
    v: Result<f64, String>,
    reference: f64,
    kind: &str,
    seconds: f64,
) -> WorkPrecisionRow {
    let (value, note) = match v {
        Ok(x) => (x, String::new()),
        Err(e) => (f64::NAN, e),
    };
    WorkPrecisionRow {
        quantity: quantity.to_string(),
        rtol,
        value,
        reference,
        reference_kind: kind.to_string(),
        rel_error: (value - reference).abs() / reference.abs(),
        seconds,
        note,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_lambda_reference_is_met_by_the_solver() {
        let (zt, f) = small_lambda_reference(2.0, 1e-6, 2.0);
        let p = HydroParams::new(2.0, 1e-6, WallSetting::Main).unwrap();
        let s = solve_from_z_elastic(&p, 2.0, 1e-12).unwrap();
        // O(Λ²) relative to the O(Λ) correction: 1e-6 of it
        assert!((s.z_thermal() - zt).abs() < 1e-5 * (zt - 2.0).abs());
        assert!((s.f() - f).abs() < 1e-5 * (f - 0.5).abs());
    }
}
