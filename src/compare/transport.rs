//! The heat conductivity and the collisional loss measured in one MD run,
//! against the Enskog (Jenkins–Richman) closures evaluated at the run's own
//! local density and temperature (issue 21).
//!
//! From the `transport` observable ([`crate::md::observables::transport`]):
//! ```text
//! q(r)     = Q(r) / (2π r)                       radial heat flux density
//! κ_MD(r)  = −q(r) / ∂_r T(r)                    at each inner bin edge
//! κ_E(r)   = (2 n T^½ G̃/√π)[1 + (9π/16)(1 + 2/(3G̃))²]
//! I_E(r)   = 4 (1 − μ²) n T^{3/2} G̃/√π           exact inelastic cooling
//! ```
//! with n, T the MD profiles (averaged over the two bins of an edge), ∂_r T
//! their difference quotient, and G̃ = νχ(ν) the paper's Henderson closure
//! ([`crate::hydro::growth::transport`], MD units d = m = 1). I_E uses the
//! exact loss factor (1 − μ²)/2 of the `cooling` model variant; the paper's
//! first-order form 1 − μ is larger by 2/(1 + μ) (4 % at μ = 0.92).
//!
//! Only edges between two non-contact bins, more than
//! [`BULK_MEAN_FREE_PATHS`] Enskog mean free paths ℓ = 1/(2√2 n χ) from
//! both walls, and with a temperature gradient significant at
//! [`GRADIENT_SIGMA`]σ, enter the summary ratios: inside the Knudsen layers
//! and the wall's contact layering a local conductivity is not defined.
use super::{Measured, bin_values};
use crate::hydro::constitutive::Henderson;
use crate::hydro::growth::transport::{conductivity, g_tilde_n, loss_rate};
use crate::md::observables::RadialProfile;
use crate::md::observables::transport::TransportResult;
use crate::units::N_CLOSE;
use std::f64::consts::{PI, TAU};

/// An edge enters the κ summary only this many mean free paths from both walls.
pub const BULK_MEAN_FREE_PATHS: f64 = 3.0;

/// An edge enters the κ summary only when |∂_r T| exceeds this many of its errors.
pub const GRADIENT_SIGMA: f64 = 3.0;

/// The transport comparison of one run (per-edge and per-bin arrays).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TransportComparison {
    /// Inner bin edges (d) of the flux columns.
    pub edge_r: Vec<f64>,
    /// Local ν = π n/4 at each edge (mean of the two bins).
    pub edge_nu: Vec<f64>,
    /// q from the energy balance, per unit length of the circle.
    pub q_balance: Vec<f64>,
    /// Its error.
    pub q_balance_err: Vec<f64>,
    /// q from the kinetic flux plus the collisional transfer.
    pub q_direct: Vec<f64>,
    /// Its error.
    pub q_direct_err: Vec<f64>,
    /// ∂_r T at each edge (MD T units per d).
    pub dt_dr: Vec<f64>,
    /// Its error.
    pub dt_dr_err: Vec<f64>,
    /// κ_MD = −q_balance/∂_r T.
    pub kappa_md: Vec<f64>,
    /// Its error (q and ∂_r T errors combined).
    pub kappa_md_err: Vec<f64>,
    /// κ_Enskog at the edge's n and T.
    pub kappa_enskog: Vec<f64>,
    /// Whether the edge enters the summary (bulk, significant gradient).
    pub bulk: Vec<bool>,
    /// Bin centres (d) of the loss columns.
    pub bin_r: Vec<f64>,
    /// Local ν per bin.
    pub bin_nu: Vec<f64>,
    /// MD collisional loss per unit area and time.
    pub i_md: Vec<f64>,
    /// Its error.
    pub i_md_err: Vec<f64>,
    /// Enskog loss at the bin's n and T (exact cooling factor).
    pub i_enskog: Vec<f64>,
    /// Weighted mean of κ_MD/κ_Enskog over the bulk edges.
    pub kappa_ratio: Option<Measured>,
    /// Weighted mean of I_MD/I_Enskog over the bins of the bulk edges.
    pub loss_ratio: Option<Measured>,
    /// χ² of q_direct against q_balance over all edges, and the edge count.
    pub flux_chi2: (f64, usize),
}

/// Inverse-variance weighted mean of `(value, error)` pairs.
fn weighted_mean(v: impl Iterator<Item = (f64, f64)>) -> Option<Measured> {
    let (mut sw, mut swx) = (0.0, 0.0);
    for (x, e) in v.filter(|(x, e)| x.is_finite() && *e > 0.0) {
        sw += 1.0 / (e * e);
        swx += x / (e * e);
    }
    (sw > 0.0).then(|| Measured {
        value: swx / sw,
        error: sw.sqrt().recip(),
    })
}

/// Compare the run's transport with the Enskog closures. `dens` is n/n_c
/// per bin, `temp` the MD temperature per bin; `walls` = (R_int, R_ext).
/// `None` when the run has no `transport` observable or a profile misses
/// a bin the edges need.
pub fn compare(
    tr: &TransportResult,
    dens: &RadialProfile,
    temp: &RadialProfile,
    mu: f64,
    walls: (f64, f64),
) -> Option<TransportComparison> {
    let h = Henderson::PAPER;
    let nb = dens.r.len();
    let one_minus_mu_exact = 0.5 * (1.0 - mu * mu);
    let mut c = TransportComparison {
        edge_r: vec![],
        edge_nu: vec![],
        q_balance: vec![],
        q_balance_err: vec![],
        q_direct: vec![],
        q_direct_err: vec![],
        dt_dr: vec![],
        dt_dr_err: vec![],
        kappa_md: vec![],
        kappa_md_err: vec![],
        kappa_enskog: vec![],
        bulk: vec![],
        bin_r: dens.r.clone(),
        bin_nu: vec![],
        i_md: vec![],
        i_md_err: vec![],
        i_enskog: vec![],
        kappa_ratio: None,
        loss_ratio: None,
        flux_chi2: (0.0, 0),
    };
    for k in 0..nb {
        let (nz, _) = bin_values(dens, k)?;
        let (t, _) = bin_values(temp, k)?;
        let (i, ie) = bin_values(&tr.loss, k)?;
        let n = nz * N_CLOSE;
        c.bin_nu.push(0.25 * PI * n);
        c.i_md.push(i);
        c.i_md_err.push(ie);
        c.i_enskog.push(loss_rate(&h, n, t, one_minus_mu_exact));
    }
    let (mut ratios, mut bulk_bins, mut chi2) = (vec![], std::collections::BTreeSet::new(), 0.0);
    for (j, &r) in tr.edges.iter().enumerate() {
        // Edge j + 1 of the grid lies between bins j and j + 1.
        let (n0, n1) = (bin_values(dens, j)?.0, bin_values(dens, j + 1)?.0);
        let ((t0, e0), (t1, e1)) = (bin_values(temp, j)?, bin_values(temp, j + 1)?);
        let dr = dens.r[j + 1] - dens.r[j];
        let n = 0.5 * (n0 + n1) * N_CLOSE;
        let t = 0.5 * (t0 + t1);
        let (g, ge) = ((t1 - t0) / dr, e0.hypot(e1) / dr);
        let circle = TAU * r;
        let (qb, qbe) = (
            tr.q_balance[j].value / circle,
            tr.q_balance[j].error / circle,
        );
        let (qd, qde) = (tr.q_direct[j].value / circle, tr.q_direct[j].error / circle);
        chi2 += ((qd - qb) / qde.hypot(qbe)).powi(2);
        let kappa = -qb / g;
        let kappa_err = kappa.abs() * ((qbe / qb).powi(2) + (ge / g).powi(2)).sqrt();
        let ke = conductivity(&h, n, t);
        let nu = 0.25 * PI * n;
        let chi = g_tilde_n(&h, n) / nu;
        let ell = 1.0 / (2.0 * 2f64.sqrt() * n * chi);
        // Neither bin is a contact bin (layered next to a wall).
        let inside = j >= 1 && j + 2 < nb;
        let bulk = inside
            && (r - walls.0).min(walls.1 - r) > BULK_MEAN_FREE_PATHS * ell
            && g.abs() > GRADIENT_SIGMA * ge;
        if bulk {
            ratios.push((kappa / ke, kappa_err / ke));
            bulk_bins.extend([j, j + 1]);
        }
        c.edge_r.push(r);
        c.edge_nu.push(nu);
        c.q_balance.push(qb);
        c.q_balance_err.push(qbe);
        c.q_direct.push(qd);
        c.q_direct_err.push(qde);
        c.dt_dr.push(g);
        c.dt_dr_err.push(ge);
        c.kappa_md.push(kappa);
        c.kappa_md_err.push(kappa_err);
        c.kappa_enskog.push(ke);
        c.bulk.push(bulk);
    }
    c.kappa_ratio = weighted_mean(ratios.into_iter());
    // Each bin of a bulk edge once.
    c.loss_ratio = weighted_mean(
        bulk_bins
            .into_iter()
            .map(|k| (c.i_md[k] / c.i_enskog[k], c.i_md_err[k] / c.i_enskog[k])),
    );
    c.flux_chi2 = (chi2, tr.edges.len());
    Some(c)
}

/// The notes' text: the summary ratios and the per-edge table.
pub fn table(c: &TransportComparison) -> String {
    let m = |x: &Option<Measured>| {
        x.as_ref()
            .map_or("—".into(), |m| format!("{:.4} ± {:.4}", m.value, m.error))
    };
    let mut s = format!(
        "transport: κ_MD/κ_Enskog = {} (bulk edges), I_MD/I_Enskog = {} (their bins, exact cooling factor); q_direct vs q_balance χ² = {:.1} for {} edges\n  r [d]    ν       q_balance          q_direct           κ_MD               κ_Enskog  bulk",
        m(&c.kappa_ratio),
        m(&c.loss_ratio),
        c.flux_chi2.0,
        c.flux_chi2.1
    );
    for j in 0..c.edge_r.len() {
        s += &format!(
            "\n  {:7.2} {:.4}  {:.5} ± {:.5}  {:.5} ± {:.5}  {:8.4} ± {:7.4}  {:8.4}  {}",
            c.edge_r[j],
            c.edge_nu[j],
            c.q_balance[j],
            c.q_balance_err[j],
            c.q_direct[j],
            c.q_direct_err[j],
            c.kappa_md[j],
            c.kappa_md_err[j],
            c.kappa_enskog[j],
            if c.bulk[j] { "yes" } else { "no" }
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use crate::md::observables::{ObservableKind, PlanSpec, RunPlan, run_md};
    use crate::md::{Domain, MdConfig};

    fn run(observe: &[ObservableKind]) -> crate::md::observables::MdResult {
        let cfg = MdConfig::new(Domain::main_setting(10.0, 2.0, 1.0, None), 260, 0.9, 3).unwrap();
        let plan = PlanSpec {
            warmup_cpp: 200.0,
            cpp: 800.0,
            sample_every_cpp: 2.0,
            observe: observe.iter().copied().collect(),
            bins: 9,
            ..PlanSpec::default()
        };
        let plan = RunPlan::new(plan, &cfg).unwrap();
        run_md(&cfg, &plan).unwrap()
    }

    /// The tallies bend nothing: the same run with and without `transport`
    /// has the same collisions and bit-identical profiles. The two flux
    /// estimates (energy balance; kinetic + collisional transfer) agree
    /// edge by edge (χ² per edge below 3), and the heat flows away from the
    /// thermal wall.
    #[test]
    fn transport_fluxes_agree_and_do_not_change_the_run() {
        use ObservableKind::{Profile, Temperature, Transport};
        let with = run(&[Profile, Temperature, Transport]);
        let without = run(&[Profile, Temperature]);
        assert_eq!(with.collisions, without.collisions);
        assert_eq!(with.observables.profile, without.observables.profile);
        let o = &with.observables;
        let tr = o.transport.as_ref().unwrap();
        let dens = &o.profile.as_ref().unwrap().profile;
        let temp = o.temperature.as_ref().unwrap().profile.as_ref().unwrap();
        let c = super::compare(tr, dens, temp, 0.9, (10.0, 20.0)).unwrap();
        assert_eq!(c.edge_r.len(), 8);
        assert!(c.q_balance.iter().all(|&q| q > 0.0), "{:?}", c.q_balance);
        assert!(c.flux_chi2.0 < 3.0 * c.flux_chi2.1 as f64, "{c:#?}");
        assert!(c.dt_dr.iter().take(4).all(|&g| g < 0.0), "{:?}", c.dt_dr);
    }
}
