//! Checks 5 (MD half) and 6: the P_1 diagnostic of phase separation.
//! P_1 is the distribution of A_1²/a_0² (paper Sec. III); its maximum away
//! from zero marks a phase-separated state, at zero an annular state.
//! * swapped setting, inside the swapped k = 1 instability: dense states at
//!   the elastic inner wall, maximum away from zero;
//! * inelastic outer wall μ_w = 0.99 (Fig. 10): inside the main instability
//!   region the maximum stays away from zero; well outside it is at zero.
//!
//! Each case first confirms from hydrostatics that it lies where claimed.
use super::md_common;
use super::paper_md::cases::Case;
use crate::harness::scene::{OrCheck, SceneError, SceneResult};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::md::MdConfig;
use crate::md::observables::p1::P1Result;
use crate::md::observables::profile::ProfileResult;
use crate::md::observables::{ObservableKind, PlanSpec};

/// Tolerance of the hydrostatic k = 1 interval that places each case
/// (the placement margins are ≥ 1e-3 in f).
const MARGINAL_RTOL: f64 = 1e-8;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![
        Box::new(P1Case {
            name: "md_p1_swapped_inside_full",
            desc: "Swapped setting in MD (μ = 0.8, R_int = 30, Ω = 3, N = 1254, f = 0.048 inside the swapped k = 1 instability (0.0428, 0.0539)): P_1 maximum away from zero (phase separated), dense at the inner elastic wall (VALIDATION.md check 5)",
            case: Case::SWAPPED_CHECK5,
            separated: true,
            seed: 501,
        }),
        Box::new(P1Case {
            name: "md_p1_inelastic_wall_inside_full",
            desc: "Inelastic outer wall μ_w = 0.99, main setting (μ = 0.92, R_int = 22, Ω = 3, N = 1500, f = 0.107 inside the k = 1 instability (0.0993, 0.1145)): P_1 maximum away from zero, phase separated (VALIDATION.md check 6)",
            case: Case::paper("o3_n1500", 3.0, 1500).with_mu_wall(0.99),
            separated: true,
            seed: 601,
        }),
        Box::new(P1Case {
            name: "md_p1_inelastic_wall_outside_full",
            desc: "Inelastic outer wall μ_w = 0.99, main setting (μ = 0.92, R_int = 22, Ω = 3, N = 421, f = 0.030, well below the k = 1 instability and the spinodal (0.0738, 0.1330)): P_1 maximum at zero, annular (VALIDATION.md check 6)",
            case: Case::paper("o3_n421", 3.0, 421).with_mu_wall(0.99),
            separated: false,
            seed: 602,
        }),
    ]
}

struct P1Case {
    name: &'static str,
    desc: &'static str,
    /// Setting, μ, R_int, Ω, N and wall restitution (its key is unused).
    case: Case,
    separated: bool,
    seed: u64,
}

const WARMUP_CPP: f64 = 2000.0;
const CPP: f64 = 12000.0;
const SAMPLE_EVERY_CPP: f64 = 20.0;

impl Scene for P1Case {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            self.desc,
            &[Suite::Full],
            Family::Md,
            self.case.n as f64 * (WARMUP_CPP + CPP) / 3e5,
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({ "setting": self.case.setting.name(), "mu": self.case.mu, "mu_wall": self.case.mu_wall, "r_int": self.case.r_int, "omega": self.case.omega,
                    "n": self.case.n, "lambda": self.case.lambda(), "warmup_cpp": WARMUP_CPP, "cpp": CPP, "sample_every_cpp": SAMPLE_EVERY_CPP,
                    "expect_phase_separated": self.separated }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        self.hydro_check(&mut out, ctx);
        let stage = self.md_run(ctx).and_then(|run| {
            let p1 = run
                .obs
                .p1
                .as_ref()
                .ok_or_else(|| SceneError::new("P_1", &"no p1 in the result", Rule::Exact))?;
            let detail = self.p1_check(&mut out, p1, run.seconds);
            if let Some(pr) = &run.obs.profile {
                self.profile_check(&mut out, pr);
            }
            out.notes.push(detail);
            out.notes.push(run.collisions_note());
            self.golden_and_plot(&mut out, p1);
            Ok(())
        });
        out.push_stage(stage);
        out
    }
}

impl P1Case {
    /// Where the case lies according to hydrostatics (elastic-wall theory):
    /// inside or outside the k = 1 marginal interval, as claimed.
    fn hydro_check(&self, out: &mut SceneOutput, ctx: &SceneContext) {
        let f = self.case.f();
        let hydro = HydroParams::new(self.case.omega, self.case.lambda(), self.case.setting)
            .map(|p| p.with_perturbation(ctx.perturbation))
            .and_then(|p| crate::hydro::stability::marginal_interval(&p, 1.0, MARGINAL_RTOL));
        let hsrc = Source::Engine("hydrostatics: k = 1 marginal interval".into());
        match hydro {
            Ok(iv) => {
                let inside = iv.is_some_and(|(a, b)| a < f && f < b);
                out.checks.push(Check::statement(
                    if self.separated {
                        "case inside the hydrostatic k = 1 instability"
                    } else {
                        "case outside the hydrostatic k = 1 instability"
                    },
                    inside == self.separated,
                    format!("f = {f:.5}, interval {iv:?}"),
                    hsrc,
                ));
            }
            Err(e) => out
                .checks
                .push(Check::error("hydrostatic interval", &e, Rule::Exact)),
        }
    }

    /// The MD run: P_1 and the radial profile.
    fn md_run(&self, ctx: &SceneContext) -> SceneResult<md_common::MdRun> {
        let domain = md_common::annulus(
            self.case.setting,
            self.case.r_int,
            self.case.omega,
            self.case.mu_wall,
        );
        let cfg = MdConfig::new(domain, self.case.n, self.case.mu, self.seed)
            .or_check("MD run", Rule::Exact)?
            .with_perturbation(ctx.perturbation);
        let bins = ((self.case.omega - 1.0) * self.case.r_int / 2.0)
            .floor()
            .max(2.0) as usize;
        let plan = PlanSpec {
            warmup_cpp: WARMUP_CPP,
            cpp: CPP,
            sample_every_cpp: SAMPLE_EVERY_CPP,
            observe: [ObservableKind::P1, ObservableKind::Profile]
                .into_iter()
                .collect(),
            bins,
            p1_bin_width: 0.02,
            ..PlanSpec::default()
        };
        md_common::run(&cfg, &plan).or_check("MD run", Rule::Exact)
    }

    /// The claim on the P_1 maximum; returns the detail text (also a note).
    fn p1_check(&self, out: &mut SceneOutput, p1: &P1Result, seconds: f64) -> String {
        let src = Source::Literature(
            "paper Sec. III: P_1 maximum away from zero ⇔ phase separated".into(),
        );
        let detail = format!(
            "maximum at A_1²/a_0² = {:.3} ({}), width at half maximum {:.3}, ⟨A_1²/a_0²⟩ = {:.4} ± {:.1e} (uniform baseline 4/N = {:.4}), {} samples; bin width resolves the annular state: {}",
            p1.max_location,
            p1.classification,
            p1.width_half_max,
            p1.mean.value,
            p1.mean.error,
            p1.uniform_baseline,
            p1.samples,
            p1.bin_width_resolves_annular
        );
        let claim = if self.separated {
            "P_1 maximum away from zero"
        } else {
            "P_1 maximum at zero"
        };
        out.checks.push(
            Check::statement(claim, p1.max_at_zero != self.separated, detail.clone(), src)
                .timed(seconds),
        );
        detail
    }

    /// The dense phase sits at the elastic wall (inner in the swapped
    /// setting); the profile plot.
    fn profile_check(&self, out: &mut SceneOutput, pr: &ProfileResult) {
        let v: Vec<f64> = pr
            .profile
            .value
            .iter()
            .map(|x| x.unwrap_or(f64::NAN))
            .collect();
        let (first, last) = (v[0], v[v.len() - 1]);
        let dense_at_elastic = match self.case.setting {
            WallSetting::Main => last > first,
            WallSetting::Swapped => first > last,
        };
        out.checks.push(Check::statement(
            "dense states at the elastic wall",
            dense_at_elastic,
            format!("n/n_c at the inner bin {first:.4}, outer bin {last:.4}"),
            Source::Literature("paper Sec. IV".into()),
        ));
        out.plots.push(Plot {
            name: "profile".into(),
            title: "radial density n(r)/n_c".into(),
            x_label: "r [d]".into(),
            y_label: "n / n_c [1]".into(),
            log_x: false,
            log_y: false,
            series: vec![Series {
                label: "MD".into(),
                x: pr.profile.r.clone(),
                y: v,
                err: Some(
                    pr.profile
                        .error
                        .iter()
                        .map(|x| x.unwrap_or(f64::NAN))
                        .collect(),
                ),
                points: true,
                colour: None,
            }],
        });
    }

    /// Golden: ⟨A_1²/a_0²⟩ (statistical) and the P_1 histogram (recorded);
    /// the P_1 plot.
    fn golden_and_plot(&self, out: &mut SceneOutput, p1: &P1Result) {
        out.golden.push(GoldenItem::Scalar {
            name: "mean_a1_sq".into(),
            value: Value::from(&p1.mean),
            rule: GoldenRule::Statistical,
        });
        let column = |name: &str, values: &[f64]| {
            Column::plain(name, values.to_vec(), GoldenRule::RecordOnly)
        };
        out.golden.push(GoldenItem::Table {
            name: "p1".into(),
            columns: vec![
                column("bin [1]", &p1.bins),
                column("density [1]", &p1.density),
                column("error [1]", &p1.error),
            ],
        });
        out.plots.push(Plot {
            name: "p1".into(),
            title: format!("P_1(A_1²/a_0²), N = {}", self.case.n),
            x_label: "A_1²/a_0² [1]".into(),
            y_label: "P_1 (density in A_1²/a_0²) [1]".into(),
            log_x: false,
            log_y: false,
            series: vec![Series {
                label: "MD".into(),
                x: p1.bins.clone(),
                y: p1.density.clone(),
                err: Some(p1.error.clone()),
                points: true,
                colour: None,
            }],
        });
    }
}
