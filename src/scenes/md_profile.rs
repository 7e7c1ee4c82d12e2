//! Check 3: hydrostatic profile agreement. The MD radial density against
//! the hydrostatic annular state, at the paper's Fig. 1 parameters and at
//! two more cases away from the instability (one swapped).
//!
//! Mapping (why): hydrostatics is a continuum theory whose walls are where
//! the boundary conditions act. In the MD, a disk centre cannot come closer
//! than d/2 to a wall, and every wall collision happens with the centre at
//! R_int + ½ or R_ext − ½: that is where heat is injected and where the
//! no-flux condition acts. So the hydrostatic domain is mapped onto the
//! centre-accessible annulus:
//!
//! ```text
//! R' = R_int + ½,  Ω' = (R_ext − ½)/(R_int + ½),  Λ' = (2π/3)(1 − μ) R'²,
//! f' = N / (π n_c R'² (Ω'² − 1)),  r' = r / R'
//! ```
//!
//! which conserves N over the same region the MD profile integrates over.
//! The nominal wall-to-wall mapping (R_int, Ω, Λ, f of the paper) is
//! reported beside it. The first and last 1-d bins (the walls' contact
//! layers, where hard disks layer and hydrostatics has no wall physics)
//! are left out of the comparison.
//!
//! The Fig. 1 scenes also keep the run's last snapshot and draw it to
//! scale (the paper's Fig. 1 left panel), as SVG and extended XYZ.
use super::md_common;
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::{self, HydroParams, WallSetting};
use crate::md::MdConfig;
use crate::md::observables::{ObservableKind, PlanSpec};
use crate::plot::disk_picture::snapshot_artifacts;

/// Solver tolerance of the hydrostatic profile the MD profile is compared
/// with: a local choice, far below the MD statistical errors (~1e-3).
const PROFILE_HYDRO_RTOL: f64 = 1e-9;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    let fig1 = |name, warmup_cpp, cpp, suites, expected, seed, strict| Profile {
        name,
        desc: "MD radial density against the hydrostatic annular state at the paper's Fig. 1 parameters (Ω = 2, N = 1250, μ = 0.92, R_int = 22, main setting) (VALIDATION.md check 3)",
        setting: WallSetting::Main,
        omega: 2.0,
        n: 1250,
        warmup_cpp,
        cpp,
        suites,
        expected,
        seed,
        strict,
        picture: true,
    };
    vec![
        Box::new(fig1(
            "md_profile_fig1_quick",
            500.0,
            2500.0,
            &[Suite::Quick],
            15.0,
            301,
            false,
        )) as Box<dyn Scene>,
        Box::new(fig1(
            "md_profile_fig1_full",
            1000.0,
            20000.0,
            &[Suite::Full],
            100.0,
            311,
            true,
        )),
        Box::new(Profile {
            name: "md_profile_main_dilute_full",
            desc: "MD radial density against hydrostatics, main setting, Ω = 3, N = 562 (f = 0.04, far below the k = 1 instability (0.099, 0.115)) (VALIDATION.md check 3)",
            setting: WallSetting::Main,
            omega: 3.0,
            n: 562,
            warmup_cpp: 1000.0,
            cpp: 20000.0,
            suites: &[Suite::Full],
            expected: 60.0,
            seed: 321,
            strict: true,
            picture: false,
        }),
        Box::new(Profile {
            name: "md_profile_swapped_full",
            desc: "MD radial density against hydrostatics, swapped setting, Ω = 2, N = 1250 (no spinodal at Λ = 81.09) (VALIDATION.md check 3)",
            setting: WallSetting::Swapped,
            omega: 2.0,
            n: 1250,
            warmup_cpp: 1000.0,
            cpp: 20000.0,
            suites: &[Suite::Full],
            expected: 100.0,
            seed: 331,
            strict: true,
            picture: false,
        }),
    ]
}

struct Profile {
    name: &'static str,
    desc: &'static str,
    setting: WallSetting,
    omega: f64,
    n: usize,
    warmup_cpp: f64,
    cpp: f64,
    suites: &'static [Suite],
    expected: f64,
    seed: u64,
    /// Gate on the χ² agreement (full suite) or only report it and pin the
    /// profiles by golden data (quick suite): see VALIDATION.md, check 3.
    strict: bool,
    /// Keep the last snapshot and draw it (the paper's Fig. 1 left panel).
    picture: bool,
}

use crate::paper::{MU, R_INT};
use crate::units::{centre_accessible, lambda_of};

impl Profile {
    fn bins(&self) -> usize {
        ((self.omega - 1.0) * R_INT - 1.0).floor() as usize
    }
}

impl Scene for Profile {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            self.desc,
            self.suites,
            Family::Md,
            self.expected,
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({ "setting": self.setting.name(), "omega": self.omega, "n": self.n, "mu": MU, "r_int": R_INT,
                    "warmup_cpp": self.warmup_cpp, "cpp": self.cpp, "sample_every_cpp": 10.0, "bins": self.bins(),
                    "mapping": "centre-accessible annulus R' = R_int + 1/2, Omega' = (R_ext - 1/2)/R'", "contact_bins_excluded": 1, "rtol": PROFILE_HYDRO_RTOL }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let r_ext = self.omega * R_INT;
        let domain = md_common::annulus(self.setting, R_INT, self.omega, None);
        // Hydrostatics first (cheap): both mappings.
        let map = centre_accessible(R_INT, self.omega, MU, self.n);
        let (rp, op) = (map.r_unit, map.omega);
        let (mapped, nominal) = match self.hydrostatics(ctx) {
            Ok((a, b, note)) => {
                out.notes.push(note);
                (a, b)
            }
            Err(e) => {
                out.checks
                    .push(Check::error("hydrostatic annular state", &e, Rule::Exact));
                return out;
            }
        };
        let cfg = match MdConfig::new(domain, self.n, MU, self.seed) {
            Ok(c) => c.with_perturbation(ctx.perturbation),
            Err(e) => {
                out.checks.push(Check::error("MD run", &e, Rule::Exact));
                return out;
            }
        };
        let mut plan = PlanSpec {
            warmup_cpp: self.warmup_cpp,
            cpp: self.cpp,
            sample_every_cpp: 10.0,
            observe: [ObservableKind::Profile, ObservableKind::Energy]
                .into_iter()
                .collect(),
            bins: self.bins(),
            ..PlanSpec::default()
        };
        // The snapshot file is a private temporary: read back, then removed.
        let xyz = self
            .picture
            .then(|| md_common::scratch_xyz(self.name, "fig1", self.seed));
        if let Some(path) = &xyz {
            plan.observe.insert(ObservableKind::Snapshots);
            plan.snapshots = Some(path.clone());
            // first, middle and last sample: the last frame is drawn
            plan.snapshot_every = ((self.cpp / plan.sample_every_cpp) as usize / 2).max(1);
        }
        let run = md_common::run(&cfg, &plan);
        if let Some(path) = &xyz {
            let frame = md_common::take_last_frame(path);
            if run.is_ok() {
                let thermal = Some(self.setting);
                let title = format!("Fig. 1 MD: Ω = {}, N = {}", self.omega, self.n);
                match frame
                    .and_then(|f| snapshot_artifacts(&f, R_INT, r_ext, thermal, "snapshot", &title))
                {
                    Ok(a) => out.artifacts.extend(a),
                    Err(e) => out.notes.push(format!("no snapshot picture: {e}")),
                }
            }
        }
        let run = match run {
            Ok(r) => r,
            Err(e) => {
                out.checks.push(Check::error(
                    "MD run",
                    &e,
                    Rule::Sigma {
                        k: crate::tol::SIGMA_PASS,
                    },
                ));
                return out;
            }
        };
        let Some(prof) = run.obs.profile.as_ref().map(|p| p.profile.clone()) else {
            out.checks.push(Check::error(
                "MD profile",
                &"no profile in the result",
                Rule::Exact,
            ));
            return out;
        };
        let nb = prof.r.len();
        let keep = |i: usize| i >= 1 && i + 1 < nb;
        let h_mapped = |i: usize| 1.0 / mapped.z((prof.r[i] / rp).clamp(1.0, op));
        let h_nominal = |i: usize| 1.0 / nominal.z((prof.r[i] / R_INT).clamp(1.0, self.omega));
        let src = Source::Engine("hydrostatics (annular state, centre-accessible mapping)".into());
        match (
            md_common::profile_chi2(&prof, &keep, &h_mapped, 0),
            md_common::profile_chi2(&prof, &keep, &h_nominal, 0),
        ) {
            (Some((chi2, dof, p, l2, max)), Some((_, _, pn, l2n, maxn))) => {
                let detail = format!(
                    "mapped: χ² = {chi2:.1} for {dof} dof, L2 = {l2:.2}σ, max = {max:.2}σ; nominal wall-to-wall mapping: L2 = {l2n:.2}σ, max = {maxn:.2}σ (p = {pn:.2e})"
                );
                out.notes.push(format!("profile agreement: {detail}"));
                if !self.strict {
                    out.notes.push("quick variant: agreement reported, not gated (hydrostatics is an approximate theory; the full-suite variants gate on it); the MD and hydrostatic profiles are pinned by golden data".into());
                    return self.finish(out, &run, &prof, &h_mapped, &h_nominal, cfg.n());
                }
                out.checks.push(
                    md_common::p_check(
                        "MD n(r)/n_c = 1/z(r') (χ², contact bins excluded)",
                        p,
                        &detail,
                        src.clone(),
                    )
                    .timed(run.seconds),
                );
                out.checks.push(
                    Check::compare(
                        "L2 deviation in MD error bars (mapped)",
                        Value::exact(l2),
                        Reference {
                            value: Value::exact(1.0),
                            source: src,
                        },
                        Rule::Truncation {
                            bound: 3.0 * (2.0 / dof).sqrt(),
                            reason: "√(χ²/k) of a correct model is 1 ± √(2/k); 3 of those".into(),
                        },
                    )
                    .timed(run.seconds),
                );
            }
            _ => out.checks.push(Check::error(
                "profile χ²",
                &"profile without usable error bars",
                Rule::Significance {
                    alpha: crate::tol::SIGNIFICANCE,
                },
            )),
        }
        self.finish(out, &run, &prof, &h_mapped, &h_nominal, cfg.n())
    }
}

impl Profile {
    /// The hydrostatic states of the centre-accessible mapping (R', Ω', Λ',
    /// f') and of the nominal wall-to-wall one (R_int, Ω, Λ, f), with the
    /// note that states both.
    fn hydrostatics(
        &self,
        ctx: &SceneContext,
    ) -> Result<(annular::AnnularState, annular::AnnularState, String), crate::hydro::HydroError>
    {
        let map = centre_accessible(R_INT, self.omega, MU, self.n);
        let (rp, op, fp) = (map.r_unit, map.omega, map.f);
        let f_nom = crate::units::f_of_n(self.n, R_INT, self.omega);
        let hydro = |omega: f64, lambda: f64, f: f64| {
            HydroParams::new(omega, lambda, self.setting)
                .map(|p| p.with_perturbation(ctx.perturbation))
                .and_then(|p| annular::solve_from_f(&p, f, PROFILE_HYDRO_RTOL))
        };
        let mapped = hydro(op, map.lambda, fp)?;
        let nominal = hydro(self.omega, lambda_of(MU, R_INT), f_nom)?;
        let note = format!(
            "hydrostatics, mapped (R' = {rp}, Ω' = {op:.5}, Λ' = {:.3}, f' = {fp:.5}): z_Ω = {:.4}, z_thermal = {:.4}; nominal (Ω = {}, Λ = {:.3}, f = {f_nom:.5}): z_Ω = {:.4}",
            lambda_of(MU, rp),
            mapped.z_elastic(),
            mapped.z_thermal(),
            self.omega,
            lambda_of(MU, R_INT),
            nominal.z_elastic()
        );
        Ok((mapped, nominal, note))
    }

    fn finish(
        &self,
        mut out: SceneOutput,
        run: &md_common::MdRun,
        prof: &crate::md::observables::RadialProfile,
        h_mapped: &dyn Fn(usize) -> f64,
        h_nominal: &dyn Fn(usize) -> f64,
        n: usize,
    ) -> SceneOutput {
        let nb = prof.r.len();
        let cfg_n = n;
        if let Some(e) = &run.obs.energy {
            let per: Vec<f64> = e.kinetic_energy.iter().map(|k| k / cfg_n as f64).collect();
            let (w, note) =
                md_common::work_rows("E/N", &per, run.seconds, self.warmup_cpp, self.cpp);
            out.work = w;
            out.notes.push(note);
        }
        out.notes.push(run.collisions_note());
        let opt = |v: &[Option<f64>]| {
            v.iter()
                .map(|x| x.unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        };
        let hm: Vec<f64> = (0..nb).map(h_mapped).collect();
        let hn: Vec<f64> = (0..nb).map(h_nominal).collect();
        let hydro = GoldenRule::Deterministic {
            rtol: PROFILE_HYDRO_RTOL,
        };
        let mut columns = vec![Column::plain(
            "r [d]",
            prof.r.clone(),
            GoldenRule::RecordOnly,
        )];
        Column::push_with_errors(
            &mut columns,
            "density_md [n_c]",
            opt(&prof.value),
            opt(&prof.error),
        );
        columns.extend([
            Column::plain("density_hydro_mapped [n_c]", hm.clone(), hydro),
            Column::plain("density_hydro_nominal [n_c]", hn.clone(), hydro),
        ]);
        out.golden.push(GoldenItem::Table {
            name: "profile".into(),
            columns,
        });
        out.plots.push(Plot {
            name: "profile".into(),
            title: format!(
                "n(r)/n_c: MD against hydrostatics ({}, Ω = {}, N = {})",
                self.setting.name(),
                self.omega,
                self.n
            ),
            x_label: "r / R_int [1]".into(), // as hydro_annular_fig1 (issue 15)
            y_label: "n / n_c [1]".into(),
            log_x: false,
            log_y: false,
            series: vec![
                Series {
                    label: "MD".into(),
                    x: prof.r_scaled.clone(),
                    y: opt(&prof.value),
                    err: Some(opt(&prof.error)),
                    points: true,
                    colour: None,
                },
                Series {
                    label: "hydrostatics, centre-accessible mapping".into(),
                    x: prof.r_scaled.clone(),
                    y: hm,
                    err: None,
                    points: false,
                    colour: None,
                },
                Series {
                    label: "hydrostatics, nominal wall-to-wall".into(),
                    x: prof.r_scaled.clone(),
                    y: hn,
                    err: None,
                    points: false,
                    colour: None,
                },
            ],
        });
        out
    }
}
