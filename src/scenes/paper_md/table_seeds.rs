//! Table I (a) and (b) decided with errors that are honest for a switching
//! state (issue 20, item 5): `paper_md_table_i_long_full`.
//!
//! At Ω = 3, N = 2634 and Ω = 4, N = 5267 (Λ = 81.09) ⟨A_1²⟩/a_0² moves on
//! the run's own time scale, so the block error of one long run does not
//! fall as 1/√t (VALIDATION.md, check 7). One 72 000-cpp run at (b) sees
//! 29 switches between an annulus and a cluster (dwell times ≈ 1800 and
//! 2900 cpp); at (a) the cluster hardly leaves (4 switches) but its A_1²
//! wanders between 0.1 and 1.3 over thousands of cpp. So here each case
//! runs [`TABLE_SEEDS`] independent seeds of 2000 + 4500 cpp (the same
//! 72 000 cpp measured in all) and its error is the seeds' spread:
//! ```text
//! ⟨A_k²⟩/a_0² = (1/M) Σ_s m_s,   error = SD(m_s)/√M
//! ```
//! exact for independent runs whatever the dynamics inside one. The
//! two-state analysis of [`crate::stats::two_state`] (thresholds from all
//! seeds' A_1² together) gives the occupancy, dwell times and switch count
//! reported beside the mean.
use super::cases::{Case, CaseRun, Lengths, Wants, run_cases};
use super::figures;
use crate::harness::scene::{SceneError, SceneResult};
use crate::harness::{
    Artifact, ArtifactKind, Check, Family, GoldenItem, GoldenRule, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Source, Suite, Value, WorkPoint,
};
use crate::stats::two_state::{self, Estimate, Thresholds, mean_and_error};
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// Independent seeds per Table I case (issue 20 asks for ≥ 16).
pub const TABLE_SEEDS: usize = 16;

/// Two-sided level of the F-test that the two halves of the seeds have
/// the same spread.
const F_TEST_LEVEL: f64 = 0.01;

/// A Table I case: letter, case, the paper's ⟨A_k²⟩/a_0² ± error, k = 1..3.
type TableCase = (&'static str, Case, [(f64, f64); 3]);

/// Table I (a) and (b) with the paper's values of ⟨A_k²⟩/a_0², k = 1..3
/// ([`crate::paper::TABLE_I`]).
const TABLE_AB: [TableCase; 2] = [
    (
        "a",
        Case::paper("o3_n2634_long", 3.0, 2634),
        crate::paper::TABLE_I[0].3,
    ),
    (
        "b",
        Case::paper("o4_n5267_long", 4.0, 5267),
        crate::paper::TABLE_I[1].3,
    ),
];

/// Run lengths of one seed: [`TABLE_SEEDS`] × 4500 = 72 000 cpp measured
/// per case, as the single long run of issue 11.
const SEED_LEN: Lengths = Lengths {
    warmup_cpp: 2000.0,
    cpp: 4500.0,
    sample_every_cpp: 30.0,
    p1_bin_width: 0.02,
};

/// Table I (a) and (b) from [`TABLE_SEEDS`] seeds each.
pub struct TableLong {
    /// Seed of the first run (case i, seed j: `seed + TABLE_SEEDS i + j`).
    pub seed: u64,
}

impl Scene for TableLong {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_md_table_i_long_full",
            "Table I (a) Ω = 3, N = 2634 and (b) Ω = 4, N = 5267 at Λ = 81.09 from 16 independent seeds each (2000 + 4500 cpp; 72 000 cpp measured per case): ⟨A_k²⟩/a_0² ± SD/√16 against the paper, the two halves' spreads compared (F-test), occupancy, dwell times and switches of the annulus ↔ cluster state",
            &[Suite::Full],
            Family::Md,
            TABLE_AB
                .iter()
                .map(|(_, c, _)| {
                    TABLE_SEEDS as f64 * c.expected_seconds(SEED_LEN.warmup_cpp + SEED_LEN.cpp)
                })
                .sum(),
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({
            "lengths": SEED_LEN.json(),
            "seeds_per_case": TABLE_SEEDS,
            "cases": TABLE_AB.iter().map(|(_, c, _)| c.json()).collect::<Vec<_>>(),
        }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let cases: Vec<(Case, Wants)> = TABLE_AB
            .iter()
            .flat_map(|(_, c, _)| std::iter::repeat_n((c.clone(), Wants::TABLE), TABLE_SEEDS))
            .collect();
        let mut results =
            run_cases(self.name(), self.seed, &cases, &SEED_LEN, ctx.perturbation).into_iter();
        let mut csv =
            String::from("case,omega,n,k,ours,ours_error,paper,paper_error,deviation_sigma\n");
        let mut seeds_csv = String::from(
            "case,seed,mean_a1_sq,block_error_a1_sq,mean_a2_sq,mean_a3_sq,switches,occupancy_clustered\n",
        );
        for (letter, case, paper) in &TABLE_AB {
            let runs: Vec<_> = results.by_ref().take(TABLE_SEEDS).collect();
            let stage = seed_ensemble(letter, runs).map(|e| {
                report_case(&mut out, &mut csv, &mut seeds_csv, letter, case, paper, &e);
            });
            out.push_stage(stage);
        }
        for (name, title, content) in [
            (
                "table_i_long",
                "Table I (a), (b) from 16 seeds each: ours ± SD/√16 beside the paper's",
                csv,
            ),
            (
                "table_i_seeds",
                "Table I (a), (b): each seed's ⟨A_k²⟩/a_0², block error, switches and occupancy",
                seeds_csv,
            ),
        ] {
            out.artifacts.push(Artifact {
                name: name.into(),
                title: title.into(),
                kind: ArtifactKind::Csv,
                content,
            });
        }
        out
    }
}

/// The seeds of one case and what they give together.
struct Ensemble {
    /// The runs (their spectra moved to `spectra`).
    runs: Vec<CaseRun>,
    /// Each seed's spectrum, in seed order.
    spectra: Vec<crate::md::observables::spectrum::SpectrumResult>,
    /// ⟨A_k²⟩/a_0² ± SD/√M, k = 1..3.
    values: Vec<Estimate>,
    /// The seeds' block errors of ⟨A_1²⟩ combined as if they were honest:
    /// `√(Σ e_s²)/M`.
    block_error: f64,
    /// Thresholds of the two-state analysis (from all seeds' A_1²).
    thresholds: Thresholds,
    /// Per seed: switches and the clustered fraction.
    per_seed: Vec<(usize, f64)>,
    /// Complete dwells pooled over the seeds, annular and clustered, in cpp.
    dwells: [Estimate; 2],
    /// Their counts.
    dwell_counts: [usize; 2],
    /// Wall-clock seconds of all seeds.
    seconds: f64,
}

impl Ensemble {
    /// Each seed's ⟨A_1²/a_0²⟩.
    fn a1_means(&self) -> Vec<f64> {
        self.spectra.iter().map(|s| s.value[0]).collect()
    }
}

/// The seeds' A_k² means and their spread, and the pooled two-state
/// analysis.
fn seed_ensemble(letter: &str, results: Vec<Result<CaseRun, String>>) -> SceneResult<Ensemble> {
    let name = format!("Table I ({letter})");
    let mut runs = Vec::with_capacity(results.len());
    let mut spectra = Vec::with_capacity(results.len());
    for r in results {
        let mut run = r.map_err(|e| SceneError::new(&*name, &e, Rule::Exact))?;
        let sp = run
            .spectrum
            .take()
            .ok_or_else(|| SceneError::new(&*name, &"no spectrum", Rule::Exact))?;
        runs.push(run);
        spectra.push(sp);
    }
    let values = (0..3)
        .map(|k| mean_and_error(&spectra.iter().map(|s| s.value[k]).collect::<Vec<_>>()))
        .collect();
    let m = spectra.len() as f64;
    let block_error = spectra
        .iter()
        .map(|s| s.error[0].powi(2))
        .sum::<f64>()
        .sqrt()
        / m;
    let all: Vec<f64> = spectra
        .iter()
        .flat_map(|s| s.series[0].iter().copied())
        .collect();
    let thresholds = two_state::thresholds_from_levels(&all).ok_or_else(|| {
        SceneError::new(
            &*name,
            &"A_1² has one level only: no two-state analysis",
            Rule::Exact,
        )
    })?;
    let mut dwells = [Vec::new(), Vec::new()];
    let mut per_seed = Vec::new();
    for sp in &spectra {
        let high = two_state::classify(&sp.series[0], thresholds);
        let ([lo, hi], switches) = two_state::complete_dwells(&high);
        let occupancy = high.iter().filter(|&&h| h).count() as f64 / high.len().max(1) as f64;
        per_seed.push((switches, occupancy));
        for (pool, d) in dwells.iter_mut().zip([lo, hi]) {
            pool.extend(d.into_iter().map(|n| n as f64 * SEED_LEN.sample_every_cpp));
        }
    }
    Ok(Ensemble {
        seconds: runs.iter().map(|r| r.seconds).sum(),
        values,
        block_error,
        thresholds,
        per_seed,
        dwell_counts: [dwells[0].len(), dwells[1].len()],
        dwells: [mean_and_error(&dwells[0]), mean_and_error(&dwells[1])],
        runs,
        spectra,
    })
}

/// F-statistic of the seeds' ⟨A_1²⟩ in the first and the second half, and
/// its two-sided acceptance interval at [`F_TEST_LEVEL`].
fn halves_f_test(e: &Ensemble) -> (f64, f64, f64) {
    let means = e.a1_means();
    let (a, b) = means.split_at(means.len() / 2);
    let var = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
    };
    let f = var(a) / var(b);
    let dof = |v: &[f64]| (v.len() - 1) as f64;
    match FisherSnedecor::new(dof(a), dof(b)) {
        Ok(d) => (
            f,
            d.inverse_cdf(0.5 * F_TEST_LEVEL),
            d.inverse_cdf(1.0 - 0.5 * F_TEST_LEVEL),
        ),
        Err(_) => (f, f64::NAN, f64::NAN),
    }
}

/// The checks, notes, pins, work points and CSV rows of one case.
fn report_case(
    out: &mut SceneOutput,
    csv: &mut String,
    seeds_csv: &mut String,
    letter: &str,
    case: &Case,
    paper: &[(f64, f64); 3],
    e: &Ensemble,
) {
    let m = e.runs.len();
    let label = case.label();
    let ours: Vec<(f64, f64, String)> = e
        .values
        .iter()
        .map(|v| {
            (
                v.value,
                v.error,
                format!("error SD/√{m} over {m} independent seeds"),
            )
        })
        .collect();
    figures::table_i_rows(
        out,
        csv,
        (
            letter,
            &format!("{letter}_long"),
            &format!(
                "Table I ({letter}) {label}, {m} seeds × {} cpp",
                SEED_LEN.cpp
            ),
        ),
        case,
        &ours,
        e.seconds,
        paper,
    );
    let (f, lo, hi) = halves_f_test(e);
    out.checks.push(Check::statement(
        format!(
            "Table I ({letter}) {label}: the spread of ⟨A_1²/a_0²⟩ over seeds 1–{} and {}–{m} agrees (F-test, {} % two-sided)",
            m / 2,
            m / 2 + 1,
            100.0 * F_TEST_LEVEL
        ),
        (lo..=hi).contains(&f),
        format!("F = {f:.3}, accepted {lo:.3} … {hi:.3}"),
        Source::Analytic("independent seeds: the variance ratio of two halves follows F(M/2 − 1, M/2 − 1)".into()),
    ));
    let occupancy = mean_and_error(&e.per_seed.iter().map(|s| s.1).collect::<Vec<_>>());
    let switches: usize = e.per_seed.iter().map(|s| s.0).sum();
    let [da, dc] = e.dwells;
    out.notes.push(format!(
        "Table I ({letter}) {label}: ⟨A_1²/a_0²⟩ = {:.4} ± {:.4} from {m} seeds (their block errors combined would say ± {:.4}); two-state analysis of A_1²/a_0² (hysteresis thresholds {:.4}, {:.4} from two-means of ln A_1² over all seeds): {switches} switches in {m} × {} cpp; clustered fraction {:.3} ± {:.3}; mean complete dwell annular {:.0} ± {:.0} cpp ({} stays), clustered {:.0} ± {:.0} cpp ({} stays)",
        e.values[0].value,
        e.values[0].error,
        e.block_error,
        e.thresholds.low,
        e.thresholds.high,
        SEED_LEN.cpp,
        occupancy.value,
        occupancy.error,
        da.value,
        da.error,
        e.dwell_counts[0],
        dc.value,
        dc.error,
        e.dwell_counts[1],
    ));
    out.golden.push(GoldenItem::Scalar {
        name: format!("table_i_{letter}_long_clustered_fraction"),
        value: Value::new(occupancy.value, occupancy.error),
        rule: GoldenRule::Statistical,
    });
    work_points(out, e, &label);
    for ((r, sp), (sw, occ)) in e.runs.iter().zip(&e.spectra).zip(&e.per_seed) {
        seeds_csv.push_str(&format!(
            "{letter},{},{},{},{},{},{sw},{occ:.4}\n",
            r.seed, sp.value[0], sp.error[0], sp.value[1], sp.value[2]
        ));
    }
    let collisions: u64 = e.runs.iter().map(|r| r.collisions).sum();
    out.notes.push(format!(
        "Table I ({letter}) {label}: seeds {} … {}, {collisions} collisions in all",
        e.runs[0].seed,
        e.runs[m - 1].seed
    ));
}

/// Error of ⟨A_1²⟩ from the first 4, 8 and all seeds against their run
/// time: independent seeds fall as 1/√M.
fn work_points(out: &mut SceneOutput, e: &Ensemble, label: &str) {
    let (m, means) = (e.runs.len(), e.a1_means());
    for k in [m / 4, m / 2, m] {
        let part = &e.runs[..k];
        let est = mean_and_error(&means[..k]);
        out.work.push(WorkPoint {
            series: format!("⟨A_1²/a_0²⟩ {label}"),
            knob: format!("{k} seeds"),
            error: est.error,
            seconds: part.iter().map(|r| r.seconds).sum(),
        });
    }
}
