//! The registry of named validation scenes, one file per scene family.
//!
//! | file | scenes |
//! |---|---|
//! | `ref_eos.rs` | hard-disk EOS references cross-checked (no engine) |
//! | `hydro_constitutive.rs` | constitutive relations against Henderson; golden table |
//! | `hydro_annular.rs` | annular state: Fig. 1 consistency, stiff/extreme cases |
//! | `hydro_borders.rs` | spinodal ⊃ marginal (check 4), swapped narrower (check 5), k_max scaling, critical point |
//! | `hydro_inelastic_wall.rs` | the k = 1 instability and spinodal with an inelastic outer wall on the Ω–f plane; MD cases of check 6 and Fig. 10 placed |
//! | `md_inelastic_wall.rs` | MD with an inelastic outer wall against the inelastic-wall hydrostatics: wall share of the energy, profile (check 6) |
//! | `hydro_growth.rs` | growth rates of the linearised hydrodynamics: zero crossing = marginal border, dispersion, γ₀(f), convergence (issue 16) |
//! | `hydro_work_precision.rs` | error against run time of the solvers (golden/hydro_work_precision.csv) |
//! | `md_equilibrium.rs`, `md_pressure.rs`, `md_profile.rs` | MD checks 1, 2 and 3 |
//! | `md_hydro_limit.rs` | check 3 decided: MD vs hydrostatics at fixed Λ over R_int, model variants, R_int → ∞ (issue 12) |
//! | `md_p1.rs` | MD halves of checks 5 and 6 (P_1 maximum) |
//! | `md_growth.rs` | MD decay time of the first angular Fourier mode and early growth vs the hydrodynamic γ₀ (issue 16) |
//! | `md_kappa.rs` | the heat conductivity of elastic disks between two thermal walls against Enskog (issue 21) |
//! | `md_quench.rs` | beyond the paper: the MD dispersion relation after a quench from the prepared annular state vs the growth operator (issue 23) |
//! | `md_events.rs` | exact event hashes of short seeded trajectories |
//! | `hydro2d_branch.rs` | the 2-D k = 1 branch: bifurcation → marginal border, fold convergence (issue 6) |
//! | `hydro2d_binodal.rs` | the hydrostatic binodal over Ω, grid convergence, branch diagrams of both settings (issue 6) |
//! | `paper_md.rs` (+ `paper_md/`) | the paper's MD figures 1, 5, 6, 7, 10, Table I, swapped MD (issue 5) |
//! | `paper_fig8/` | the Ω–f phase diagram: MD sweep + hydrostatic marginal, spinodal, binodal (issues 5, 6); its checks in `checks.rs` |
//! | `paper_hydro.rs` | the paper's hydrostatic figures 2, 3, 4, 9 (written by the paper-reproduction work) |
//!
//! The registry is sorted by name; that order is the report's order.
use crate::harness::{HarnessError, Scene, Suite};

mod hydro2d_binodal;
mod hydro2d_branch;
mod hydro_annular;
mod hydro_borders;
mod hydro_constitutive;
mod hydro_growth;
mod hydro_inelastic_wall;
mod hydro_work_precision;
mod md_common;
mod md_equilibrium;
mod md_events;
mod md_growth;
mod md_hydro_limit;
mod md_inelastic_wall;
mod md_kappa;
mod md_p1;
mod md_pressure;
mod md_profile;
pub(crate) mod md_quench;
mod paper_fig8;
mod paper_hydro;
pub(crate) mod paper_md;
mod ref_eos;

/// Every scene, sorted by name.
pub fn registry() -> Vec<Box<dyn Scene>> {
    let mut v: Vec<Box<dyn Scene>> = Vec::new();
    v.extend(ref_eos::scenes());
    v.extend(hydro_constitutive::scenes());
    v.extend(hydro_annular::scenes());
    v.extend(hydro_borders::scenes());
    v.extend(hydro_growth::scenes());
    v.extend(hydro_inelastic_wall::scenes());
    v.extend(hydro_work_precision::scenes());
    v.extend(md_equilibrium::scenes());
    v.extend(md_pressure::scenes());
    v.extend(md_profile::scenes());
    v.extend(md_hydro_limit::scenes());
    v.extend(md_inelastic_wall::scenes());
    v.extend(md_p1::scenes());
    v.extend(md_events::scenes());
    v.extend(md_growth::scenes());
    v.extend(md_kappa::scenes());
    v.extend(md_quench::scenes());
    v.extend(paper_hydro::scenes());
    v.extend(hydro2d_branch::scenes());
    v.extend(hydro2d_binodal::scenes());
    v.extend(paper_md::scenes());
    v.extend(paper_fig8::scenes());
    v.sort_by(|a, b| a.name().cmp(b.name()));
    v
}

/// Names of a small, cheap selection of scenes (deterministic and seeded
/// ones) used by the thread-count-independence test.
pub fn determinism_selection() -> Vec<String> {
    [
        "hydro_annular_fig1",
        "hydro_constitutive",
        "md_eos_box_quick",
        "md_event_hashes",
        "ref_eos_hard_disks",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// The scenes selected by explicit names (in registry order, duplicates
/// dropped) or, when `names` is empty, by suite.
///
/// # Errors
/// [`HarnessError::UnknownScene`] for a name not in the registry.
pub fn select<'a>(
    all: &'a [Box<dyn Scene>],
    suite: Suite,
    names: &[String],
) -> Result<Vec<&'a dyn Scene>, HarnessError> {
    for n in names {
        if !all.iter().any(|s| s.name() == n) {
            return Err(HarnessError::UnknownScene { name: n.clone() });
        }
    }
    Ok(all
        .iter()
        .filter(|s| {
            if names.is_empty() {
                s.suites().contains(&suite)
            } else {
                names.iter().any(|n| n == s.name())
            }
        })
        .map(|s| s.as_ref())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_sorted_and_file_safe() {
        let r = registry();
        for w in r.windows(2) {
            assert!(
                w[0].name() < w[1].name(),
                "{} !< {}",
                w[0].name(),
                w[1].name()
            );
        }
        for s in &r {
            assert!(
                s.name()
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'),
                "{}",
                s.name()
            );
            assert!(!s.suites().is_empty());
        }
    }

    #[test]
    fn unknown_scene_is_invalid_input() {
        let r = registry();
        let e = select(&r, Suite::Quick, &["no_such_scene".into()])
            .err()
            .unwrap();
        assert!(e.is_invalid_input());
    }
}
