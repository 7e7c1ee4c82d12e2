//! The paper's Sec. IV in MD: the weakly inelastic exterior wall
//! μ_w = 0.99 (Fig. 10: snapshots and P_1 for different N) and the swapped
//! setting (thermal exterior wall, elastic interior wall: clusters at the
//! interior wall).
//!
//! Fig. 10 uses Ω = 5 at the paper's Λ = 81.09 (μ = 0.92, R_int = 22):
//! N = 527 (dilute, below the hydrostatic instability: annular) and
//! N = 3000 (f = 0.071, deep inside it: the paper finds that "for the right
//! choice of parameters, the phase separation persists"). The Ω = 3 pair
//! is `md_p1_inelastic_wall_{inside,outside}_full`.
//!
//! The swapped setting has no k = 1 instability at Λ = 81.09 for Ω ≤ 6
//! (VALIDATION.md, check 5), so its case is the one of
//! `md_p1_swapped_inside_full` (μ = 0.8, R_int = 30, Ω = 3, N = 1254,
//! f = 0.048 inside the swapped interval (0.0428, 0.0539)), run here as an
//! independent replica (another seed, shorter) that adds the snapshot, the
//! COM and the check that the cluster sits at the interior wall.
use super::cases::{Case, CaseRun, Lengths, Wants, run_cases};
use super::figures::{self, State};
use crate::harness::{
    Check, Family, Reference, Rule, Scene, SceneContext, SceneMeta, SceneOutput, Source, Suite,
    Value,
};

const WANTS: Wants = Wants::COM_AND_SNAPSHOT;

/// Which variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// Fig. 10: μ_w = 0.99.
    InelasticWall,
    /// Sec. IV: thermal exterior wall.
    Swapped,
}

/// The scene of one variant.
pub struct WallVariant {
    /// Which variant.
    pub variant: Variant,
    /// Run lengths.
    pub len: Lengths,
    /// Seed of the first case.
    pub seed: u64,
}

impl WallVariant {
    fn cases(&self) -> Vec<(Case, Wants, State)> {
        match self.variant {
            Variant::InelasticWall => [
                ("o5_n527", 527, State::Annular),
                ("o5_n3000", 3000, State::Separated),
            ]
            .into_iter()
            .map(|(key, n, s)| (Case::paper(key, 5.0, n).with_mu_wall(0.99), WANTS, s))
            .collect(),
            Variant::Swapped => vec![(Case::SWAPPED_CHECK5, WANTS, State::Separated)],
        }
    }

    /// The cases with what their runs record (for [`run_cases`]).
    fn specs(&self) -> Vec<(Case, Wants)> {
        self.cases().into_iter().map(|(c, w, _)| (c, w)).collect()
    }
}

impl Scene for WallVariant {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            {
                match self.variant {
                    Variant::InelasticWall => "paper_md_fig10_full",
                    Variant::Swapped => "paper_md_swapped_full",
                }
            },
            {
                match self.variant {
                    Variant::InelasticWall => {
                        "Paper Fig. 10 (MD): inelastic exterior wall μ_w = 0.99, Ω = 5, N = 527 and 3000 at Λ = 81.09: snapshots to scale + XYZ and P_1; phase separation persists inside the instability"
                    }
                    Variant::Swapped => {
                        "Paper Sec. IV (MD): swapped setting (thermal exterior, elastic interior wall), μ = 0.8, R_int = 30, Ω = 3, N = 1254 inside the swapped k = 1 instability: snapshot, P_1, cluster at the interior wall"
                    }
                }
            },
            &[Suite::Full],
            Family::Md,
            self.len.expected_seconds(&self.specs()),
        )
        .seeded(self.seed)
        .with_parameters(self.len.scene_parameters(&self.specs()))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let cases = self.cases();
        let results = run_cases(
            self.name(),
            self.seed,
            &self.specs(),
            &self.len,
            ctx.perturbation,
        );
        let mut runs: Vec<(&CaseRun, State)> = Vec::new();
        let owned: Vec<Result<CaseRun, String>> = results;
        for (r, (_, _, state)) in owned.iter().zip(&cases) {
            match r {
                Ok(run) => runs.push((run, *state)),
                Err(e) => out.checks.push(Check::error("MD run", e, Rule::Exact)),
            }
        }
        let source = match self.variant {
            Variant::InelasticWall => {
                "paper Sec. IV, Fig. 10: with μ_w = 0.99 the phase separation persists for the right parameters"
            }
            Variant::Swapped => {
                "paper Sec. IV: in the swapped setting clusters appear near the elastic interior wall; symmetry breaking occurs as well"
            }
        };
        for (run, state) in &runs {
            out.checks.push(figures::classification_check(
                &run.case.label(),
                run,
                *state,
                source,
            ));
            out.checks.push(figures::snapshot_check(run));
            let name = format!("{}_snapshot", run.case.key);
            match figures::snapshot_artifacts(
                run,
                &name,
                &format!("{}: {}", self.title(), run.case.label()),
            ) {
                Ok(a) => out.artifacts.extend(a),
                Err(e) => out.checks.push(Check::error("snapshot", &e, Rule::Exact)),
            }
            out.notes.push(figures::p1_summary(run));
            let (w, note) = figures::work_points(run, &self.len);
            out.work.extend(w);
            out.notes.push(note);
            out.notes.push(figures::cost_note(run));
            out.golden.push(figures::golden_mean(run));
        }
        let all: Vec<&CaseRun> = runs.iter().map(|(r, _)| *r).collect();
        // The figure's curves, record-only, for `validate figures`.
        out.golden.extend([
            figures::stored::p1("p1", &all),
            figures::stored::snapshots("snapshots", &all),
        ]);
        out.plots.push(figures::p1_plot(
            "p1",
            &format!("{}: P_1(A_1²/a_0²)", self.title()),
            &all,
        ));
        if self.variant == Variant::Swapped {
            for (run, _) in &runs {
                out.checks.push(interior_cluster_check(run));
            }
        }
        out
    }
}

impl WallVariant {
    fn title(&self) -> &'static str {
        match self.variant {
            Variant::InelasticWall => "Fig. 10, μ_w = 0.99",
            Variant::Swapped => "swapped setting",
        }
    }
}

/// The dense phase at the elastic interior wall: in the snapshot the mean
/// radius of the disks lies below the area-weighted mean radius of the
/// accessible annulus, (2/3)(b³ − a³)/(b² − a²) (a uniform gas), by more
/// than the spread of a uniform gas of N disks, 3 σ_r/√N.
fn interior_cluster_check(run: &CaseRun) -> Check {
    let c = &run.case;
    let (a, b) = (c.r_int + 0.5, c.r_int * c.omega - 0.5);
    let uniform_mean = 2.0 / 3.0 * (b.powi(3) - a.powi(3)) / (b * b - a * a);
    let uniform_sq = 0.5 * (b * b + a * a);
    let sigma = (uniform_sq - uniform_mean * uniform_mean).sqrt() / (c.n as f64).sqrt();
    let mean = run.frame.as_ref().map(|f| {
        f.positions.iter().map(|p| p[0].hypot(p[1])).sum::<f64>() / f.positions.len().max(1) as f64
    });
    Check::compare(
        "swapped: disks nearer the interior (elastic) wall than a uniform gas (snapshot mean radius)",
        Value::exact(mean.unwrap_or(f64::NAN)),
        Reference {
            value: Value::new(uniform_mean, 3.0 * sigma),
            source: Source::Literature(
                "paper Sec. IV: clusters near the elastic interior wall".into(),
            ),
        },
        Rule::Below,
    )
}

/// The two scenes (Fig. 10, swapped) with their run lengths.
pub fn scenes(len: Lengths) -> Vec<WallVariant> {
    vec![
        WallVariant {
            variant: Variant::InelasticWall,
            len,
            seed: 5100,
        },
        WallVariant {
            variant: Variant::Swapped,
            len,
            seed: 5200,
        },
    ]
}
