//! Bin-by-bin R_int → ∞ limits of a residual profile (issue 21, item 4).
//!
//! An RMS over bins is not a smooth function of 1/R_int near a zero
//! crossing of its bins, so the residual profile itself is extrapolated:
//! ```text
//! s         = (r − R_int)/(R_ext − R_int)                 (fixed r/R′ at fixed Ω)
//! d_j(R)    = mean over the kept bins with s ∈ cell j of  X_MD/X_hydro − 1
//! σ_j(R)    = √(Σ σ_bin²)/n_j                              (bins independent)
//! d_j(∞)    = fit of d_j(R) against 1/R_int, per cell      (three fit forms)
//! RMS(∞)    = √(mean_j d_j(∞)²),  debiased √(max(0, mean_j (d_j² − σ_j²)))
//! σ_RMS     = √(Σ_j (d_j σ_j)²)/(M · RMS)                  (delta method)
//! ```
//! on `M` = [`CELLS`] equal cells of s. The fit forms are a line in 1/R_int
//! over all sizes, a quadratic (≥ 4 sizes) and the line through the two
//! largest sizes; their spread is the fit-form systematic of the limit.
//! Cell j's mean s shifts slightly with R_int (the bins are ≈ 1 d wide, so a
//! cell holds 1–2 bins at R_int = 22 and ≈ 9 at 88); the shift is below
//! half a bin, O(1/R_int), and enters the extrapolation as such.
use super::{Extrapolation, bin_values, extrapolate};
use crate::md::observables::RadialProfile;

/// Cells of s across the annulus.
pub const CELLS: usize = 10;

/// One size's residual profile on the cells: (mean s, d, σ) per cell, `None`
/// for a cell without a usable bin.
#[derive(Debug, Clone, PartialEq)]
pub struct CellProfile {
    /// Per cell: mean s of its bins, the residual and its error.
    pub cells: Vec<Option<(f64, f64, f64)>>,
}

impl CellProfile {
    /// The residual X_MD/X_hydro − 1 of `md` (bins `1..nb−1`: the contact
    /// bins excluded) against the hydrostatic bin values `hydro`, averaged
    /// on the cells of s over [`r_in`, `r_out`] (the physical walls, d).
    pub fn of(md: &RadialProfile, hydro: &[f64], r_in: f64, r_out: f64) -> Self {
        let mut acc = vec![(0.0, 0.0, 0.0, 0usize); CELLS];
        let nb = md.r.len();
        for i in 1..nb.saturating_sub(1) {
            let (Some((v, e)), Some(&h)) = (bin_values(md, i), hydro.get(i)) else {
                continue;
            };
            if h.is_nan() || h <= 0.0 {
                continue;
            }
            let s = (md.r[i] - r_in) / (r_out - r_in);
            let j = ((s * CELLS as f64).floor().max(0.0) as usize).min(CELLS - 1);
            let a = &mut acc[j];
            a.0 += s;
            a.1 += v / h - 1.0;
            a.2 += (e / h).powi(2);
            a.3 += 1;
        }
        Self {
            cells: acc
                .into_iter()
                .map(|(s, d, v, n)| {
                    (n > 0).then(|| {
                        let k = n as f64;
                        (s / k, d / k, v.sqrt() / k)
                    })
                })
                .collect(),
        }
    }
}

/// A fit form of the per-cell extrapolation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum FitForm {
    /// a + b/R_int over all sizes.
    Linear,
    /// a + b/R_int + c/R_int² over all sizes (≥ 4).
    Quadratic,
    /// The line through the two largest sizes (≥ 3 sizes: with two it is
    /// the linear form).
    LastTwo,
}

impl FitForm {
    /// Every form, in report order.
    pub const ALL: [FitForm; 3] = [FitForm::Linear, FitForm::Quadratic, FitForm::LastTwo];

    /// Name in notes and golden keys.
    pub fn name(self) -> &'static str {
        match self {
            FitForm::Linear => "linear",
            FitForm::Quadratic => "quadratic",
            FitForm::LastTwo => "last two",
        }
    }

    /// The fit of one cell's residuals `y ± e` at x = 1/R_int (sizes in
    /// increasing R_int, so the last two are the largest); `None` when the
    /// form needs more sizes (or would repeat another form).
    fn fit(self, x: &[f64], y: &[f64], e: &[f64]) -> Option<Extrapolation> {
        match self {
            FitForm::Linear => extrapolate(x, y, e, 1),
            FitForm::Quadratic if x.len() >= 4 => extrapolate(x, y, e, 2),
            FitForm::Quadratic => None,
            FitForm::LastTwo if x.len() >= 3 => {
                let k = x.len() - 2;
                extrapolate(&x[k..], &y[k..], &e[k..], 1)
            }
            FitForm::LastTwo => None,
        }
    }
}

/// The extrapolated profile of one fit form and its RMS.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BinwiseLimit {
    /// The fit form.
    pub form: FitForm,
    /// Per cell (those present at every size): mean s over the sizes,
    /// d_j(∞), σ_j(∞).
    pub profile: Vec<(f64, f64, f64)>,
    /// RMS of the extrapolated profile and its delta-method error.
    pub rms: (f64, f64),
    /// The RMS with the noise floor Σσ_j² removed.
    pub rms_debiased: f64,
    /// Σ χ² and Σ dof of the per-cell fits (Birge-scaled errors).
    pub chi2: (f64, usize),
}

/// Each fit form's limit of the residual profiles `sizes` (one per R_int,
/// in increasing R_int). A cell enters only if every size has it; `None`
/// for a form that cannot be fitted or leaves no cell.
pub fn limits(r_int: &[f64], sizes: &[CellProfile]) -> Vec<Option<BinwiseLimit>> {
    let x: Vec<f64> = r_int.iter().map(|r| 1.0 / r).collect();
    FitForm::ALL
        .iter()
        .map(|&form| {
            let mut profile = Vec::new();
            let (mut chi2, mut dof) = (0.0, 0usize);
            for j in 0..CELLS {
                let pts: Option<Vec<(f64, f64, f64)>> = sizes
                    .iter()
                    .map(|p| p.cells.get(j).copied().flatten())
                    .collect();
                let Some(pts) = pts else { continue };
                let y: Vec<f64> = pts.iter().map(|p| p.1).collect();
                let e: Vec<f64> = pts.iter().map(|p| p.2).collect();
                let f = form.fit(&x, &y, &e)?;
                let (a, ea) = f.at_zero();
                chi2 += f.chi2;
                dof += f.dof;
                let s = pts.iter().map(|p| p.0).sum::<f64>() / pts.len() as f64;
                profile.push((s, a, ea));
            }
            if profile.is_empty() {
                return None;
            }
            let m = profile.len() as f64;
            let s2: f64 = profile.iter().map(|p| p.1 * p.1).sum();
            let noise: f64 = profile.iter().map(|p| p.2 * p.2).sum();
            let rms = (s2 / m).sqrt();
            let err = if rms > 0.0 {
                profile
                    .iter()
                    .map(|p| (p.1 * p.2).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    / (m * rms)
            } else {
                0.0
            };
            Some(BinwiseLimit {
                form,
                profile,
                rms: (rms, err),
                rms_debiased: ((s2 - noise) / m).max(0.0).sqrt(),
                chi2: (chi2, dof),
            })
        })
        .collect()
}

/// Largest minus smallest RMS over the forms that could be fitted: the
/// fit-form spread of the limit.
pub fn spread(limits: &[Option<BinwiseLimit>]) -> Option<f64> {
    let v: Vec<f64> = limits.iter().flatten().map(|l| l.rms.0).collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (v.len() >= 2).then_some(hi - lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A residual profile d(s, R) = g(s) + h(s)/R on the cells, with a small
    /// error: every form recovers g exactly (the quadratic and the last two
    /// as well, since the data have no curvature).
    fn synthetic(r: f64) -> CellProfile {
        CellProfile {
            cells: (0..CELLS)
                .map(|j| {
                    let s = (j as f64 + 0.5) / CELLS as f64;
                    Some((s, 0.05 * (s - 0.5) + 0.3 * s / r, 1e-4))
                })
                .collect(),
        }
    }

    #[test]
    fn a_profile_linear_in_one_over_r_extrapolates_to_its_limit() {
        let r = [22.0, 33.0, 44.0, 66.0, 88.0];
        let sizes: Vec<_> = r.iter().map(|&r| synthetic(r)).collect();
        let lim = limits(&r, &sizes);
        let g_rms = ((0..CELLS)
            .map(|j| (0.05 * ((j as f64 + 0.5) / CELLS as f64 - 0.5)).powi(2))
            .sum::<f64>()
            / CELLS as f64)
            .sqrt();
        for l in lim.iter() {
            let l = l.as_ref().expect("five sizes fit every form");
            assert!((l.rms.0 - g_rms).abs() < 1e-9, "{:?}: {l:?}", l.form);
            assert!(l.chi2.0 < 1e-12);
        }
        assert!(spread(&lim).unwrap() < 1e-9);
    }

    #[test]
    fn the_quadratic_needs_four_sizes_and_a_cell_missing_at_one_size_is_left_out() {
        let r = [22.0, 44.0, 88.0];
        let mut sizes: Vec<_> = r.iter().map(|&r| synthetic(r)).collect();
        sizes[1].cells[0] = None;
        let lim = limits(&r, &sizes);
        assert!(lim[1].is_none());
        let lin = lim[0].as_ref().unwrap();
        assert_eq!(lin.profile.len(), CELLS - 1);
        assert!(lin.profile[0].0 > 0.1);
    }

    #[test]
    fn cells_average_the_bins_and_skip_the_contact_bins() {
        // 20 bins of 1 d on [20, 40]: the contact bins 0 and 19 are left out.
        let nb = 20;
        let p = RadialProfile {
            r: (0..nb).map(|i| 20.5 + i as f64).collect(),
            r_scaled: vec![0.0; nb],
            r_edges: (0..=nb).map(|i| 20.0 + i as f64).collect(),
            value: (0..nb).map(|i| Some(1.0 + 0.01 * i as f64)).collect(),
            error: vec![Some(0.02); nb],
            reliable: vec![true; nb],
            n_eff: vec![None; nb],
        };
        let c = CellProfile::of(&p, &vec![1.0; nb], 20.0, 40.0);
        // Cell 0 holds bin 1 only (bin 0 is a contact bin).
        let (s0, d0, e0) = c.cells[0].unwrap();
        assert!((s0 - 1.5 / 20.0).abs() < 1e-12);
        assert!((d0 - 0.01).abs() < 1e-12);
        assert!((e0 - 0.02).abs() < 1e-12);
        // Cell 4 holds bins 8 and 9: mean residual 0.085, error 0.02/√2.
        let (_, d4, e4) = c.cells[4].unwrap();
        assert!((d4 - 0.085).abs() < 1e-12);
        assert!((e4 - 0.02 / 2f64.sqrt()).abs() < 1e-12);
    }
}
