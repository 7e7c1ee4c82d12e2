//! Check 2: the hard-disk equation of state. The MD collisional-virial
//! pressure Z = βP/n of elastic disks in the periodic box against the
//! accurate reference (virial series B2…B10 of Clisby & McCoy, Padé [4/5])
//! within k standard errors; Henderson's deviation reported beside it.
use super::md_common;
use crate::harness::scene::{OrCheck, SceneError, SceneResult};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value, WorkPoint,
};
use crate::md::observables::{ObservableKind, PlanSpec, Scalar};
use crate::md::{Domain, MdConfig};
use crate::perturb::Perturbation;
use crate::reference::eos;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![
        Box::new(BoxPressure {
            name: "md_eos_box_quick",
            n: 512,
            nus: &[0.05, 0.35, 0.65],
            warmup_cpp: 100.0,
            cpp: 1500.0,
            suites: &[Suite::Quick],
            expected: 10.0,
            seed: 201,
            small_n: Some(128),
        }),
        Box::new(BoxPressure {
            name: "md_eos_box_full",
            n: 1024,
            nus: &super::ref_eos::NU_GRID,
            warmup_cpp: 200.0,
            cpp: 12000.0,
            suites: &[Suite::Full],
            expected: 150.0,
            seed: 211,
            small_n: Some(256),
        }),
    ]
}

struct BoxPressure {
    name: &'static str,
    n: usize,
    nus: &'static [f64],
    warmup_cpp: f64,
    cpp: f64,
    suites: &'static [Suite],
    expected: f64,
    seed: u64,
    /// A smaller system for the extrapolation N → ∞ (full suite):
    /// Z_∞ = (N Z_N − n Z_n)/(N − n), assuming the leading O(1/N)
    /// finite-size correction of a fixed-N, fixed-momentum periodic system.
    small_n: Option<usize>,
}

/// βP/n of a box run, or the scene error of check `name` saying `missing`.
fn reduced_z(run: &md_common::MdRun, name: &str, missing: &str) -> SceneResult<Scalar> {
    run.obs
        .pressure
        .as_ref()
        .and_then(|p| p.reduced.clone())
        .ok_or_else(|| SceneError::new(name, &missing, sig()))
}

impl BoxPressure {
    fn cfg(&self, nu: f64, i: usize, perturbation: Perturbation) -> Result<MdConfig, String> {
        self.cfg_n(nu, i, self.n, perturbation)
    }
    fn cfg_n(
        &self,
        nu: f64,
        i: usize,
        n: usize,
        perturbation: Perturbation,
    ) -> Result<MdConfig, String> {
        let side = crate::md::config::box_side_for_nu(n, nu).map_err(|e| e.to_string())?;
        MdConfig::new(
            Domain::PeriodicBox { side },
            n,
            1.0,
            crate::rng::replica_seed(self.seed, i as u32),
        )
        .map(|c| c.with_perturbation(perturbation))
        .map_err(|e| e.to_string())
    }
    fn plan(&self, cpp: f64) -> PlanSpec {
        PlanSpec {
            warmup_cpp: self.warmup_cpp,
            cpp,
            sample_every_cpp: 5.0,
            observe: [ObservableKind::Pressure].into_iter().collect(),
            ..PlanSpec::default()
        }
    }
}

impl Scene for BoxPressure {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            "Periodic box, elastic hard disks: MD virial Z = βP/n (full suite: extrapolated to N → ∞ from two sizes) against the Padé-resummed virial series (Clisby & McCoy) within 3σ; Henderson's deviation reported",
            self.suites,
            Family::Md,
            self.expected,
        )
        .seeded(self.seed)
        .with_parameters({
                serde_json::json!({ "n": self.n, "nu": self.nus, "mu": 1.0, "warmup_cpp": self.warmup_cpp, "cpp": self.cpp,
                    "sample_every_cpp": 5.0, "replica_seeds": "rng::replica_seed(seed, index of ν; + 1000 for the small system)", "small_n": self.small_n })
            })
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        use rayon::prelude::*;
        let mut out = SceneOutput::default();
        // Independent densities (independent seeds) in parallel, collected in order.
        let runs: Vec<_> = self
            .nus
            .par_iter()
            .enumerate()
            .map(|(i, &nu)| {
                self.cfg(nu, i, ctx.perturbation)
                    .and_then(|c| md_common::run(&c, &self.plan(self.cpp)))
            })
            .collect();
        // The smaller system for N → ∞ (seeds offset by 1000: independent).
        let small: Vec<Option<Result<md_common::MdRun, String>>> = self
            .nus
            .par_iter()
            .enumerate()
            .map(|(i, &nu)| {
                self.small_n.map(|n| {
                    self.cfg_n(nu, i + 1000, n, ctx.perturbation)
                        .and_then(|c| md_common::run(&c, &self.plan(self.cpp)))
                })
            })
            .collect();
        let mut md_pts = (Vec::new(), Vec::new(), Vec::new());
        for ((&nu, r), sm) in self.nus.iter().zip(&runs).zip(&small) {
            match self.density_check(&mut out, nu, r, sm.as_ref()) {
                Ok((z, e)) => {
                    md_pts.0.push(nu);
                    md_pts.1.push(z);
                    md_pts.2.push(e);
                }
                Err(e) => out.checks.push(e.into_check()),
            }
        }
        self.work_points(&mut out, ctx, &runs);
        golden_and_plots(&mut out, &md_pts);
        out
    }
}

/// The σ rule of the Z checks.
fn sig() -> Rule {
    Rule::Sigma {
        k: crate::tol::SIGMA_PASS,
    }
}

impl BoxPressure {
    /// Z(ν) of one density (or its N → ∞ extrapolation from the small
    /// system) against the Padé EOS; returns the MD Z_N and its error.
    fn density_check(
        &self,
        out: &mut SceneOutput,
        nu: f64,
        r: &Result<md_common::MdRun, String>,
        sm: Option<&Result<md_common::MdRun, String>>,
    ) -> SceneResult<(f64, f64)> {
        let name = match self.small_n {
            None => format!("Z(ν = {nu:.2}) = Z_hd"),
            Some(n) => format!(
                "Z(ν = {nu:.2}) extrapolated from N = {n}, {} to N → ∞ = Z_hd",
                self.n
            ),
        };
        let run = r.as_ref().or_check(name.clone(), sig())?;
        let z = reduced_z(run, &name, "no reduced pressure in the box result")?;
        let (zref, eref) = eos::accurate(nu).or_check(name.clone(), sig())?;
        let h = eos::henderson(nu).unwrap_or(f64::NAN);
        // The compared value: Z_N itself, or the N → ∞ extrapolation.
        let measured = match (self.small_n, sm) {
            (None, _) => Value::from(&z),
            (Some(n), Some(Ok(rs))) => {
                let zs = reduced_z(rs, &name, "no reduced pressure in the small-N result")?;
                let (bn, sn) = (self.n as f64, n as f64);
                let zi = (bn * z.value - sn * zs.value) / (bn - sn);
                let ei = ((bn * z.error).powi(2) + (sn * zs.error).powi(2)).sqrt() / (bn - sn);
                out.notes.push(format!(
                    "ν = {nu:.2}: Z_{n} = {:.5} ± {:.1e}, Z_{} = {:.5} ± {:.1e} → Z_∞ = {zi:.5} ± {ei:.1e}; Padé − Z_∞ = {:+.1}σ; finite-size slope N (Z_N − Z_∞) = {:+.3}",
                    zs.value,
                    zs.error,
                    self.n,
                    z.value,
                    z.error,
                    (zref - zi) / (ei * ei + eref * eref).sqrt(),
                    bn * (z.value - zi)
                ));
                Value::new(zi, ei)
            }
            (Some(_), Some(Err(e))) => return Err(SceneError::new(name, e, sig())),
            (Some(_), None) => return Err(SceneError::new(name, &"small-N run missing", sig())),
        };
        let mut c = Check::compare(
            name,
            measured,
            Reference {
                value: Value::new(zref, eref),
                source: Source::Literature("Clisby & McCoy 2006 B2..B10, Padé [4/5]".into()),
            },
            sig(),
        )
        .timed(run.seconds);
        if !z.reliable {
            c.message = Some(format!(
                "error bar not reliable (τ_int = {:.1} samples)",
                z.tau_int
            ));
        }
        out.checks.push(c);
        out.notes.push(format!(
            "ν = {nu:.2}: MD Z = {:.5} ± {:.1e} (n_eff {:.0}); Padé {zref:.5} ± {eref:.1e}; Henderson {h:.5}: Henderson − MD = {:+.2e} = {:+.1}σ, Padé − MD = {:+.1}σ",
            z.value,
            z.error,
            z.n_eff,
            h - z.value,
            (h - z.value) / z.error,
            (zref - z.value) / (z.error * z.error + eref * eref).sqrt()
        ));
        Ok((z.value, z.error))
    }

    /// Error against run time: the middle density at ¼, ½ and all of the run
    /// (separate runs with the same seed: the shorter are prefixes of the longer).
    fn work_points(
        &self,
        out: &mut SceneOutput,
        ctx: &SceneContext,
        runs: &[Result<md_common::MdRun, String>],
    ) {
        let mid = self.nus.len() / 2;
        let nu = self.nus[mid];
        for frac in [0.25, 0.5] {
            match self
                .cfg(nu, mid, ctx.perturbation)
                .and_then(|c| md_common::run(&c, &self.plan(self.cpp * frac)))
            {
                Ok(r) => {
                    if let Some(z) = r.obs.pressure.as_ref().and_then(|p| p.reduced.clone()) {
                        out.work.push(WorkPoint {
                            series: format!("Z(ν = {nu:.2})"),
                            knob: format!("{frac} of run"),
                            error: z.error,
                            seconds: r.seconds,
                        });
                    }
                }
                Err(e) => out.notes.push(format!("prefix run failed: {e}")),
            }
        }
        if let Ok(r) = &runs[mid]
            && let Some(z) = r.obs.pressure.as_ref().and_then(|p| p.reduced.clone())
        {
            out.work.push(WorkPoint {
                series: format!("Z(ν = {nu:.2})"),
                knob: "all of run".into(),
                error: z.error,
                seconds: r.seconds,
            });
        }
        if out.work.len() == 3 {
            let (q, h) = (
                out.work[0].error / out.work[2].error,
                out.work[1].error / out.work[2].error,
            );
            out.notes.push(format!("error against run time at ν = {nu:.2}: err(¼)/err(all) = {q:.2} (1/√t: 2), err(½)/err(all) = {h:.2} (1/√t: 1.41)"));
        }
    }
}

/// Golden table Z(ν) and the plots of MD Z (ν, Z, error) against the references.
fn golden_and_plots(out: &mut SceneOutput, md_pts: &(Vec<f64>, Vec<f64>, Vec<f64>)) {
    out.golden.push(GoldenItem::Table {
        name: "z".into(),
        columns: vec![
            Column::plain("nu [1]", md_pts.0.clone(), GoldenRule::RecordOnly),
            Column {
                name: "z_md [1]".into(),
                values: md_pts.1.clone(),
                rule: GoldenRule::Statistical,
                error_column: Some(2),
            },
            Column::plain("z_md_err [1]", md_pts.2.clone(), GoldenRule::RecordOnly),
        ],
    });
    let fine: Vec<f64> = (1..=68).map(|i| i as f64 * 0.01).collect();
    let line = |label: &str, f: &dyn Fn(f64) -> Option<f64>| {
        let (x, y): (Vec<f64>, Vec<f64>) =
            fine.iter().filter_map(|&x| f(x).map(|y| (x, y))).unzip();
        Series {
            label: label.into(),
            x,
            y,
            err: None,
            points: false,
            colour: None,
        }
    };
    let dev = |f: &dyn Fn(f64) -> Option<f64>| -> Vec<f64> {
        md_pts
            .0
            .iter()
            .zip(&md_pts.1)
            .map(|(&x, &y)| f(x).map_or(f64::NAN, |r| (y - r) / r))
            .collect()
    };
    let pade = |x: f64| eos::accurate(x).ok().map(|a| a.0);
    let hend = |x: f64| eos::henderson(x).ok();
    out.plots.push(Plot {
        name: "z".into(),
        title: "hard-disk Z = βP/n: MD (box) against references".into(),
        x_label: "area fraction ν [1]".into(),
        y_label: "Z = p/(nT) [1]".into(),
        log_x: false,
        log_y: true,
        series: vec![
            line("Henderson", &hend),
            line("Padé [4/5]", &pade),
            Series {
                label: "MD".into(),
                x: md_pts.0.clone(),
                y: md_pts.1.clone(),
                err: Some(md_pts.2.clone()),
                points: true,
                colour: None,
            },
        ],
    });
    let rel_err: Vec<f64> = md_pts.1.iter().zip(&md_pts.2).map(|(y, e)| e / y).collect();
    out.plots.push(Plot {
        name: "z_rel".into(),
        title: "MD Z relative to the references".into(),
        x_label: "area fraction ν [1]".into(),
        y_label: "(Z_MD − Z_ref)/Z_ref [1]".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                label: "MD vs Padé [4/5]".into(),
                x: md_pts.0.clone(),
                y: dev(&pade),
                err: Some(rel_err.clone()),
                points: true,
                colour: None,
            },
            Series {
                label: "MD vs Henderson".into(),
                x: md_pts.0.clone(),
                y: dev(&hend),
                err: Some(rel_err),
                points: true,
                colour: None,
            },
        ],
    });
}
