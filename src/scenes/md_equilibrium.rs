//! Check 1: elastic-limit equilibration. μ = 1, thermal wall at T_0 = 1,
//! the other wall elastic, both settings: the gas must reach equilibrium
//! at T_0 (canonical ensemble), so T(r) = 1, the density is uniform away
//! from the walls' contact layers, velocities are Maxwellian and
//! equipartition holds. Also the equilibration time from a cold start.
use super::md_common::{self, p_check};
use crate::harness::scene::{OrCheck, SceneError, SceneResult};
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::hydro::annular::WallSetting;
use crate::md::observables::{ObservableKind, PlanSpec};
use crate::md::{Domain, MdConfig};

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    let mk = |name, setting, warmup_cpp, cpp, suites: &'static [Suite], expected, seed| {
        Box::new(Equilibrium {
            name,
            setting,
            r_int: 10.0,
            omega: 2.5,
            nu: 0.1,
            warmup_cpp,
            cpp,
            suites,
            expected,
            seed,
        }) as Box<dyn Scene>
    };
    vec![
        mk(
            "md_equilibrium_main_quick",
            WallSetting::Main,
            200.0,
            3000.0,
            &[Suite::Quick],
            4.0,
            101,
        ),
        mk(
            "md_equilibrium_swapped_quick",
            WallSetting::Swapped,
            200.0,
            3000.0,
            &[Suite::Quick],
            4.0,
            102,
        ),
        mk(
            "md_equilibrium_main_full",
            WallSetting::Main,
            500.0,
            30000.0,
            &[Suite::Full],
            40.0,
            111,
        ),
        mk(
            "md_equilibrium_swapped_full",
            WallSetting::Swapped,
            500.0,
            30000.0,
            &[Suite::Full],
            40.0,
            112,
        ),
    ]
}

struct Equilibrium {
    name: &'static str,
    setting: WallSetting,
    r_int: f64,
    omega: f64,
    nu: f64,
    warmup_cpp: f64,
    cpp: f64,
    suites: &'static [Suite],
    expected: f64,
    seed: u64,
}

/// Bins of 1 d across the centre-accessible width; the first and last
/// `CONTACT_BINS` bins hold the walls' contact layers.
const CONTACT_BINS: usize = 2;

const EQUILIBRIUM: &str = "equilibrium at T_0 = 1 (canonical ensemble: elastic gas + thermal wall)";

impl Equilibrium {
    fn domain(&self) -> Domain {
        md_common::annulus(self.setting, self.r_int, self.omega, None)
    }
    fn bins(&self) -> usize {
        ((self.omega - 1.0) * self.r_int - 1.0).floor() as usize
    }
    fn n(&self) -> usize {
        crate::md::config::n_from_nu_annulus(self.nu, self.r_int, self.omega).unwrap_or(1)
    }
}

impl Scene for Equilibrium {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.name,
            {
                match self.setting {
                    WallSetting::Main => {
                        "Elastic limit (μ = 1), thermal inner wall T_0 = 1, elastic outer: T(r) = 1, uniform bulk density, Maxwellian velocities (χ²), equipartition, bulk pressure vs hard-disk EOS, equilibration time"
                    }
                    WallSetting::Swapped => {
                        "Elastic limit (μ = 1), elastic inner wall, thermal outer wall T_0 = 1: T(r) = 1, uniform bulk density, Maxwellian velocities (χ²), equipartition, bulk pressure vs hard-disk EOS, equilibration time"
                    }
                }
            },
            self.suites,
            Family::Md,
            self.expected,
        )
        .seeded(self.seed)
        .with_parameters(serde_json::json!({
                    "setting": self.setting, "r_int": self.r_int, "omega": self.omega, "nu": self.nu, "n": self.n(),
                    "mu": 1.0, "t_wall": 1.0, "warmup_cpp": self.warmup_cpp, "cpp": self.cpp, "sample_every_cpp": 10.0,
                    "bins": self.bins(), "contact_bins_excluded": CONTACT_BINS, "cold_start_t0": 0.1
                }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let stages = self.stages(ctx, &mut out);
        out.push_stage(stages);
        out
    }
}

/// The σ rule of every statistical check of these scenes.
fn sig() -> Rule {
    Rule::Sigma {
        k: crate::tol::SIGMA_PASS,
    }
}

/// The equilibrium reference, sampled at fixed collision counts.
fn eq_source() -> Source {
    Source::Analytic(format!(
        "{EQUILIBRIUM}, sampled at fixed collision counts: T_0 (1 + 1/(2N))"
    ))
}

/// Bin `i` of `len` lies in the bulk (outside both contact layers).
fn bulk_bin(i: usize, len: usize) -> bool {
    i >= CONTACT_BINS && i + CONTACT_BINS < len
}

/// Inverse-variance sums (Σ 1/e², Σ v/e²) over the bins of `p` that are
/// bulk bins of a profile of `len` bins.
fn bulk_weights(p: &crate::md::observables::RadialProfile, len: usize) -> (f64, f64) {
    let (mut w, mut wx) = (0.0, 0.0);
    for i in (0..p.r.len()).filter(|&i| bulk_bin(i, len)) {
        if let (Some(v), Some(e)) = (p.value[i], p.error[i])
            && e > 0.0
        {
            w += 1.0 / (e * e);
            wx += v / (e * e);
        }
    }
    (w, wx)
}

/// Profile values with missing bins as NaN.
fn opt(v: &[Option<f64>]) -> Vec<f64> {
    v.iter().map(|x| x.unwrap_or(f64::NAN)).collect()
}

impl Equilibrium {
    /// The plan of the main run: energy, profile, temperature, pressure.
    fn plan(&self) -> PlanSpec {
        PlanSpec {
            warmup_cpp: self.warmup_cpp,
            cpp: self.cpp,
            sample_every_cpp: 10.0,
            observe: [
                ObservableKind::Energy,
                ObservableKind::Profile,
                ObservableKind::Temperature,
                ObservableKind::Pressure,
            ]
            .into_iter()
            .collect(),
            bins: self.bins(),
            ..PlanSpec::default()
        }
    }

    /// Configure and run the main MD run, then check everything it observed.
    fn stages(&self, ctx: &SceneContext, out: &mut SceneOutput) -> SceneResult<()> {
        let cfg = MdConfig::new(self.domain(), self.n(), 1.0, self.seed)
            .or_check("MD run", Rule::Exact)?
            .with_perturbation(ctx.perturbation);
        let run = md_common::run(&cfg, &self.plan()).or_check("MD run", sig())?;
        let secs = run.seconds;
        let (Some(temp), Some(prof), Some(press), Some(energy)) = (
            &run.obs.temperature,
            &run.obs.profile,
            &run.obs.pressure,
            &run.obs.energy,
        ) else {
            return Err(SceneError::new(
                "observables",
                &"engine returned without a requested observable",
                sig(),
            ));
        };
        // Samples are taken when the disk–disk collision counter crosses a
        // multiple of the interval, so a state is sampled in proportion to its
        // collision rate, which is ∝ √K at fixed positions (scaling every
        // velocity by λ scales the rate by λ). In the canonical ensemble
        // K ~ Gamma(N, T_0) (2N quadratic degrees of freedom, no momentum
        // conservation with walls), hence
        //   ⟨K/N⟩_sampled = ⟨K^{3/2}⟩/(N⟨K^{1/2}⟩) = T_0 (N + ½)/N.
        let t_ref = 1.0 + 0.5 / cfg.n() as f64;
        out.notes.push(format!(
            "temperature reference T_0 (1 + 1/(2N)) = {t_ref:.6}: sampling at fixed collision counts weights states by their collision rate ∝ √K"
        ));
        temperature_checks(out, temp, t_ref, secs);
        let mean = density_check(out, &prof.profile, secs);
        velocity_checks(out, temp, secs);
        if let Some(rp) = &press.reduced_profile {
            pressure_check(out, rp, prof.profile.r.len(), mean, t_ref, secs);
        }
        self.cold_start(out, &cfg);
        // Error against run time on the kinetic energy per disk.
        let per: Vec<f64> = energy
            .kinetic_energy
            .iter()
            .map(|k| k / cfg.n() as f64)
            .collect();
        let (w, note) = md_common::work_rows("E/N", &per, secs, self.warmup_cpp, self.cpp);
        out.work = w;
        out.notes.push(note);
        out.notes.push(run.collisions_note());
        golden_and_plot(out, temp, &prof.profile);
        Ok(())
    }

    /// Equilibration from a cold start (T = 0.1): collisions per particle
    /// until E/N first reaches T_0 − σ, σ the stationary per-sample spread.
    fn cold_start(&self, out: &mut SceneOutput, cfg: &MdConfig) {
        let cold = cfg
            .clone()
            .with_initial_temperature(0.1)
            .expect("T_0 = 0.1 is valid");
        let cold_plan = PlanSpec {
            warmup_cpp: 0.0,
            cpp: 200.0,
            sample_every_cpp: 0.5,
            observe: [ObservableKind::Energy].into_iter().collect(),
            bins: self.bins(),
            ..PlanSpec::default()
        };
        match md_common::run(&cold, &cold_plan) {
            Ok(c) => {
                if let Some(e) = &c.obs.energy {
                    let n = cfg.n() as f64;
                    let per: Vec<f64> = e.kinetic_energy.iter().map(|k| k / n).collect();
                    let tail = &per[per.len() / 2..];
                    let m = tail.iter().sum::<f64>() / tail.len() as f64;
                    let s = (tail.iter().map(|x| (x - m).powi(2)).sum::<f64>() / tail.len() as f64)
                        .sqrt();
                    let hit = per.iter().position(|&x| x >= 1.0 - s);
                    let detail = match hit {
                        Some(i) => format!("cold start T = 0.1 → E/N ≥ T_0 − σ ({:.4}) after {:.1} collisions per particle", 1.0 - s, e.cpp[i]),
                        None => "cold start T = 0.1 did not reach T_0 − σ within 200 collisions per particle".into(),
                    };
                    out.notes.push(format!("equilibration: {detail}"));
                    out.checks.push(
                        Check::statement(
                            "equilibrates from a cold start within 200 cpp",
                            hit.is_some(),
                            detail,
                            eq_source(),
                        )
                        .timed(c.seconds),
                    );
                }
            }
            Err(e) => out
                .checks
                .push(Check::error("cold-start equilibration", &e, Rule::Exact)),
        }
    }
}

/// Global T and T(r) against T_0 (1 + 1/(2N)) (χ² over the bins).
fn temperature_checks(
    out: &mut SceneOutput,
    temp: &crate::md::observables::temperature::TemperatureResult,
    t_ref: f64,
    secs: f64,
) {
    out.checks.push(
        Check::compare(
            "global T = T_0 (1 + 1/(2N))",
            Value::from(&temp.global),
            Reference {
                value: Value::exact(t_ref),
                source: eq_source(),
            },
            sig(),
        )
        .timed(secs),
    );
    if let Some(tp) = &temp.profile {
        match md_common::profile_chi2(tp, &|_| true, &|_| t_ref, 0) {
            Some((chi2, dof, p, l2, max)) => out.checks.push(
                p_check(
                    "T(r) = T_0 (1 + 1/(2N)) in every bin (χ²)",
                    p,
                    &format!("χ² = {chi2:.2} for {dof} dof; L2 = {l2:.2}σ, max = {max:.2}σ"),
                    eq_source(),
                )
                .timed(secs),
            ),
            None => out.checks.push(Check::error(
                "T(r) = 1 (χ²)",
                &"profile without usable error bars",
                Rule::Significance {
                    alpha: crate::tol::SIGNIFICANCE,
                },
            )),
        }
    }
}

/// Density uniform away from the contact layers (one fitted mean, χ²);
/// returns the bulk mean n/n_c.
fn density_check(
    out: &mut SceneOutput,
    pr: &crate::md::observables::RadialProfile,
    secs: f64,
) -> f64 {
    let len = pr.r.len();
    let keep = |i: usize| bulk_bin(i, len);
    let (sw, swx) = bulk_weights(pr, len);
    let mean = if sw > 0.0 { swx / sw } else { f64::NAN };
    match md_common::profile_chi2(pr, &keep, &|_| mean, 1) {
        Some((chi2, dof, p, l2, max)) => out.checks.push(
            p_check(
                "bulk density uniform (χ² vs weighted mean)",
                p,
                &format!("bulk n/n_c = {mean:.5}; χ² = {chi2:.2} for {dof} dof; L2 = {l2:.2}σ, max = {max:.2}σ; {CONTACT_BINS} bins (1 d each) at each wall excluded"),
                Source::Analytic("equilibrium fluid: no external field, uniform bulk".into()),
            )
            .timed(secs),
        ),
        None => out.checks.push(Check::error("bulk density uniform", &"profile without usable error bars", Rule::Significance { alpha: crate::tol::SIGNIFICANCE })),
    }
    mean
}

/// Velocities: Maxwellian at T_0 (χ² on 20 equiprobable bins) and equipartition.
fn velocity_checks(
    out: &mut SceneOutput,
    temp: &crate::md::observables::temperature::TemperatureResult,
    secs: f64,
) {
    let comps: Vec<f64> = temp
        .velocity_samples
        .iter()
        .flat_map(|v| [v[0], v[1]])
        .collect();
    match md_common::normal_chi2(&comps, 20) {
        Some((chi2, dof, p)) => out.checks.push(
            p_check(
                "velocity components ~ N(0, T_0) (χ², 20 bins)",
                p,
                &format!(
                    "χ² = {chi2:.2} for {dof} dof over {} components",
                    comps.len()
                ),
                Source::Analytic("Maxwell–Boltzmann at T_0 = 1".into()),
            )
            .timed(secs),
        ),
        None => out.checks.push(Check::error(
            "velocity distribution",
            &format!("only {} velocity samples", comps.len()),
            Rule::Significance {
                alpha: crate::tol::SIGNIFICANCE,
            },
        )),
    }
    if let Some(p) = velocity_plot(&comps) {
        out.plots.push(p);
    }
    let ep = |s: &crate::md::observables::Scalar| Value::from(s);
    out.checks.push(
        Check::compare(
            "equipartition ⟨v_x²⟩ = ⟨v_y²⟩",
            ep(&temp.mean_vx2),
            Reference {
                value: ep(&temp.mean_vy2),
                source: Source::Analytic("equipartition".into()),
            },
            sig(),
        )
        .timed(secs),
    );
    if let (Some(vr), Some(vt)) = (&temp.mean_vr2, &temp.mean_vt2) {
        out.checks.push(
            Check::compare(
                "equipartition ⟨v_r²⟩ = ⟨v_θ²⟩",
                ep(vr),
                Reference {
                    value: ep(vt),
                    source: Source::Analytic("equipartition".into()),
                },
                sig(),
            )
            .timed(secs),
        );
    }
}

/// The velocity components' histogram against the Maxwellian at T_0 = 1
/// (m = 1): 40 bins over ±4 (T_0/m)^½, density per unit v with its
/// Poisson standard error, on a log axis so the tails show; `None` for
/// fewer than 100 samples. Empty bins are left out (log axis).
fn velocity_plot(comps: &[f64]) -> Option<Plot> {
    if comps.len() < 100 {
        return None;
    }
    let (bins, lim) = (40usize, 4.0);
    let w = 2.0 * lim / bins as f64;
    let mut counts = vec![0usize; bins];
    for &v in comps {
        let k = ((v + lim) / w).floor();
        if (0.0..bins as f64).contains(&k) {
            counts[k as usize] += 1;
        }
    }
    let norm = comps.len() as f64 * w;
    let centre = |k: usize| -lim + (k as f64 + 0.5) * w;
    let (mut x, mut y, mut e) = (Vec::new(), Vec::new(), Vec::new());
    for (k, &c) in counts.iter().enumerate() {
        if c > 0 {
            x.push(centre(k));
            y.push(c as f64 / norm);
            e.push((c as f64).sqrt() / norm);
        }
    }
    let gauss = |v: f64| (-0.5 * v * v).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let fine: Vec<f64> = (0..=160)
        .map(|i| -lim + 2.0 * lim * i as f64 / 160.0)
        .collect();
    Some(Plot {
        name: "velocity_distribution".into(),
        title: format!(
            "velocity components v_x, v_y against the Maxwellian at T_0 ({} samples)",
            comps.len()
        ),
        x_label: "v_x, v_y [(T_0/m)^½]".into(),
        y_label: "probability density [(m/T_0)^½]".into(),
        log_x: false,
        log_y: true,
        series: vec![
            Series {
                label: "MD (±1 Poisson standard error)".into(),
                x,
                y,
                err: Some(e),
                points: true,
                colour: None,
            },
            Series {
                label: "Maxwellian exp(−v²/2)/√(2π)".into(),
                y: fine.iter().map(|&v| gauss(v)).collect(),
                x: fine,
                err: None,
                points: false,
                colour: None,
            },
        ],
    })
}

/// Bulk pressure: local P/(nT) against the accurate hard-disk EOS at the
/// bulk density `mean` (n/n_c); `len` bins of the density profile.
fn pressure_check(
    out: &mut SceneOutput,
    rp: &crate::md::observables::RadialProfile,
    len: usize,
    mean: f64,
    t_ref: f64,
    secs: f64,
) {
    let nu_bulk = mean * crate::units::N_CLOSE * std::f64::consts::FRAC_PI_4;
    let (w, wx) = bulk_weights(rp, len);
    // The estimator is ⟨K_k + W_k⟩/⟨K_k⟩ with K_k sampled (biased by
    // 1 + 1/(2N), see above) and the virial W_k a time average: the
    // expected value is 1 + (Z − 1)/(1 + 1/(2N)).
    match crate::reference::eos::accurate(nu_bulk) {
        Ok((z, ez)) if w > 0.0 => out.checks.push(
            Check::compare(
                format!("bulk P/(nT) = 1 + (Z_hd(ν = {nu_bulk:.4}) − 1)/(1 + 1/(2N))"),
                Value::new(wx / w, 1.0 / w.sqrt()),
                Reference {
                    value: Value::new(1.0 + (z - 1.0) / t_ref, ez),
                    source: Source::Literature(
                        "Clisby & McCoy B2..B10, Padé [4/5]; sampling correction".into(),
                    ),
                },
                sig(),
            )
            .timed(secs),
        ),
        Ok(_) => {}
        Err(e) => out.checks.push(Check::error("bulk P/(nT)", &e, sig())),
    }
}

/// Golden: global T, equipartition, profiles (statistical); the profile plot.
fn golden_and_plot(
    out: &mut SceneOutput,
    temp: &crate::md::observables::temperature::TemperatureResult,
    pr: &crate::md::observables::RadialProfile,
) {
    let stat = GoldenRule::Statistical;
    out.golden.push(GoldenItem::Scalar {
        name: "t_global".into(),
        value: Value::from(&temp.global),
        rule: stat,
    });
    out.golden.push(GoldenItem::Scalar {
        name: "mean_vx2".into(),
        value: Value::from(&temp.mean_vx2),
        rule: stat,
    });
    let mut cols = vec![Column::plain("r [d]", pr.r.clone(), GoldenRule::RecordOnly)];
    Column::push_with_errors(&mut cols, "density [n_c]", opt(&pr.value), opt(&pr.error));
    if let Some(tp) = &temp.profile {
        Column::push_with_errors(
            &mut cols,
            "temperature [T_0]",
            opt(&tp.value),
            opt(&tp.error),
        );
    }
    out.golden.push(GoldenItem::Table {
        name: "profiles".into(),
        columns: cols,
    });
    let pts = |label: &str, p: &crate::md::observables::RadialProfile| Series {
        label: label.into(),
        x: p.r.clone(),
        y: opt(&p.value),
        err: Some(opt(&p.error)),
        points: true,
        colour: None,
    };
    let mut series = vec![pts("n(r)/n_c", pr)];
    if let Some(tp) = &temp.profile {
        series.push(pts("T(r)/T_0", tp));
    }
    out.plots.push(Plot {
        name: "profiles".into(),
        title: "equilibrium profiles (density scaled, temperature)".into(),
        x_label: "r [d]".into(),
        y_label: "n(r)/n_c and T(r)/T_0 [1]".into(),
        log_x: false,
        log_y: false,
        series,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The velocity histogram is a probability density: Σ y Δv = 1 for
    /// samples inside ±4, each bar its Poisson error; the Maxwellian line
    /// peaks at 1/√(2π).
    #[test]
    fn velocity_plot_is_a_normalised_density_beside_the_maxwellian() {
        let comps: Vec<f64> = (0..1000)
            .map(|i| -3.0 + 6.0 * (i as f64 + 0.5) / 1000.0)
            .collect();
        let p = velocity_plot(&comps).unwrap();
        let (md, mx) = (&p.series[0], &p.series[1]);
        let total: f64 = md.y.iter().map(|y| y * 0.2).sum();
        assert!((total - 1.0).abs() < 1e-12, "{total}");
        let e = md.err.as_ref().unwrap();
        for (y, e) in md.y.iter().zip(e) {
            assert!((e / y - 1.0 / (y * 1000.0 * 0.2).sqrt()).abs() < 1e-12);
        }
        let peak = mx.y.iter().cloned().fold(0.0, f64::max);
        assert!((peak - 1.0 / (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-12);
        assert!(p.log_y && p.y_label.contains('['));
        assert!(velocity_plot(&comps[..50]).is_none());
    }
}
