//! What the MD scenes share: the call into the MD engine, distribution
//! tests (statrs), profile χ², error-against-run-time rows.
use crate::harness::{Check, Reference, Rule, Source, Value, WorkPoint};
use crate::hydro::WallSetting;
use crate::md::observables::{Observables, PlanSpec, RadialProfile, RunPlan};
use crate::md::sample::Observer;
use crate::md::{Domain, Engine, MdConfig, SampleSchedule, Stop};
use statrs::distribution::{ChiSquared, ContinuousCDF, Normal};

/// The annulus of wall setting `setting` (the thermal wall at T_w = 1),
/// the non-thermal wall of restitution `mu_wall` (`None`: elastic).
pub fn annulus(setting: WallSetting, r_int: f64, omega: f64, mu_wall: Option<f64>) -> Domain {
    match setting {
        WallSetting::Main => Domain::main_setting(r_int, omega, 1.0, mu_wall),
        WallSetting::Swapped => Domain::swapped_setting(r_int, omega, 1.0, mu_wall),
    }
}

/// A private temporary file for a scene's snapshot frames (unique per
/// scene, case, seed and process); read back with [`take_last_frame`].
pub fn scratch_xyz(scene: &str, case: &str, seed: u64) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("{scene}-{case}-{seed}-{}.xyz", std::process::id()))
}

/// The last frame of the extended-XYZ file at `path`, which is removed
/// whether or not it could be read.
///
/// # Errors
/// Text naming the file when it cannot be read or holds no complete frame.
pub fn take_last_frame(
    path: &std::path::Path,
) -> Result<crate::md::observables::snapshots::Frame, String> {
    let text = std::fs::read_to_string(path);
    let _ = std::fs::remove_file(path);
    let text = text.map_err(|e| format!("snapshot file {}: {e}", path.display()))?;
    crate::md::observables::snapshots::last_frame(&text)
}

/// One finished MD run, as the scenes see it.
#[derive(Debug, Clone)]
pub struct MdRun {
    /// The requested observables.
    pub obs: Observables,
    /// Disk–disk collisions.
    pub collisions: u64,
    /// TC-model elastic collisions.
    pub tc_elastic: u64,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
}

impl MdRun {
    /// The report note of a run's cost: collisions, the rate (a timing,
    /// in `<sub>`) and the TC-model elastic collisions.
    pub fn collisions_note(&self) -> String {
        format!(
            "{} collisions, <sub>{:.0} collisions/s</sub>, TC-model elastic collisions: {}",
            self.collisions,
            self.collisions as f64 / self.seconds.max(1e-9),
            self.tc_elastic
        )
    }
}

/// Run the engine with the plan `spec` (only its observables are computed).
///
/// # Errors
/// The plan's or the engine's typed error, as text for the report.
pub fn run(cfg: &MdConfig, spec: &PlanSpec) -> Result<MdRun, String> {
    let plan = RunPlan::new(spec.clone(), cfg).map_err(|e| e.to_string())?;
    let r = crate::md::observables::run_md(cfg, &plan).map_err(|e| e.to_string())?;
    Ok(MdRun {
        obs: r.observables,
        collisions: r.collisions,
        tc_elastic: r.tc_elastic_collisions,
        seconds: r.seconds,
    })
}

/// Run one seed on the engine's own clock: a warm-up of `warmup_cpp`
/// collisions per particle, then `observers` sampled every `dt` for
/// `length` time units. The engine is returned for the caller's last look.
///
/// # Errors
/// The engine's typed error, as text for the report.
pub fn run_timed(
    cfg: &MdConfig,
    warmup_cpp: f64,
    dt: f64,
    length: f64,
    observers: &mut [&mut dyn Observer],
) -> Result<Engine, String> {
    let mut eng = Engine::new(cfg).map_err(|e| e.to_string())?;
    let sched = SampleSchedule {
        warmup_cpp,
        every_cpp: None,
        every_time: Some(dt),
    };
    eng.run(
        Stop::CollisionsPerParticle(warmup_cpp),
        sched.clone(),
        observers,
    )
    .map_err(|e| e.to_string())?;
    let t_end = eng.time() + length;
    eng.run(Stop::Time(t_end), sched, observers)
        .map_err(|e| e.to_string())?;
    Ok(eng)
}

/// χ² goodness of fit of `samples` (already divided by √T) to the standard
/// normal on `bins` equiprobable bins: (χ², degrees of freedom, p-value).
pub fn normal_chi2(samples: &[f64], bins: usize) -> Option<(f64, f64, f64)> {
    let n = samples.len();
    if n < 5 * bins || bins < 2 {
        return None;
    }
    let std = Normal::new(0.0, 1.0).ok()?;
    let edges: Vec<f64> = (1..bins)
        .map(|i| std.inverse_cdf(i as f64 / bins as f64))
        .collect();
    let mut counts = vec![0usize; bins];
    for &x in samples {
        let k = edges.partition_point(|&e| e <= x);
        counts[k] += 1;
    }
    let expected = n as f64 / bins as f64;
    let chi2: f64 = counts
        .iter()
        .map(|&c| (c as f64 - expected).powi(2) / expected)
        .sum();
    let dof = (bins - 1) as f64;
    Some((chi2, dof, ChiSquared::new(dof).ok()?.sf(chi2)))
}

/// χ² of a profile against a reference function of the bin index, over the
/// bins `keep`: Σ ((v_i − ref_i)/σ_i)²; `fitted` parameters reduce the
/// degrees of freedom. Returns (χ², dof, p, L2 = √(χ²/k), max |dev|/σ).
pub fn profile_chi2(
    prof: &RadialProfile,
    keep: &dyn Fn(usize) -> bool,
    reference: &dyn Fn(usize) -> f64,
    fitted: usize,
) -> Option<(f64, f64, f64, f64, f64)> {
    let mut chi2 = 0.0;
    let mut k = 0usize;
    let mut max_dev: f64 = 0.0;
    for i in 0..prof.r.len() {
        if !keep(i) {
            continue;
        }
        let (Some(v), Some(e)) = (prof.value[i], prof.error[i]) else {
            continue;
        };
        if e <= 0.0 || !e.is_finite() {
            return None;
        }
        let d = (v - reference(i)) / e;
        chi2 += d * d;
        max_dev = max_dev.max(d.abs());
        k += 1;
    }
    if k <= fitted {
        return None;
    }
    let dof = (k - fitted) as f64;
    Some((
        chi2,
        dof,
        ChiSquared::new(dof).ok()?.sf(chi2),
        (chi2 / k as f64).sqrt(),
        max_dev,
    ))
}

/// A significance check from a p-value.
pub fn p_check(name: impl Into<String>, p: f64, detail: &str, source: Source) -> Check {
    Check::compare(
        name,
        Value::exact(p),
        Reference {
            value: Value::exact(crate::tol::SIGNIFICANCE),
            source,
        },
        Rule::Significance {
            alpha: crate::tol::SIGNIFICANCE,
        },
    )
    .note(detail.to_string())
}

/// Error against run time from a series: the block-averaged standard error
/// on the first ¼, ½ and all of it. `seconds` is the run's wall-clock time,
/// apportioned linearly over (warm-up + measured) collisions. The returned
/// note says whether 1/√t holds (err(¼)/err(all) ≈ 2, err(½)/err(all) ≈ √2,
/// judged against the error of the error 1/√(2 · blocks)) or why not.
pub fn work_rows(
    label: &str,
    x: &[f64],
    seconds: f64,
    warmup_cpp: f64,
    cpp: f64,
) -> (Vec<WorkPoint>, String) {
    let Ok(rows) = crate::stats::error_vs_length(x) else {
        return (
            Vec::new(),
            format!("{label}: too few samples for error against run time"),
        );
    };
    let total = warmup_cpp + cpp;
    let pts: Vec<WorkPoint> = rows
        .iter()
        .map(|r| WorkPoint {
            series: label.into(),
            knob: format!("{} of run ({} samples)", frac_label(r.fraction), r.samples),
            error: r.estimate.error,
            seconds: seconds * (warmup_cpp + r.fraction * cpp) / total,
        })
        .collect();
    let all = &rows[rows.len() - 1].estimate;
    let unreliable: Vec<String> = rows
        .iter()
        .filter(|r| !r.estimate.reliable)
        .map(|r| frac_label(r.fraction))
        .collect();
    let q = rows[0].estimate.error / all.error;
    let h = rows[1].estimate.error / all.error;
    let rel = 1.0 / (2.0 * rows[0].estimate.blocks.max(1) as f64).sqrt();
    let ok = (q / 2.0 - 1.0).abs() <= 3.0 * rel && (h / 2f64.sqrt() - 1.0).abs() <= 3.0 * rel;
    let note = if !unreliable.is_empty() {
        format!(
            "{label}: 1/√t NOT established: no blocking plateau on the {} prefix (τ_int = {:.1} samples of {}): the correlation time is too long for this run",
            unreliable.join(", "),
            all.tau_int,
            all.samples
        )
    } else if ok {
        format!(
            "{label}: 1/√t holds: err(¼)/err(all) = {q:.2} (expect 2), err(½)/err(all) = {h:.2} (expect 1.41), τ_int = {:.1} samples",
            all.tau_int
        )
    } else {
        format!(
            "{label}: 1/√t does NOT hold within the error of the error (±{:.0} %): err(¼)/err(all) = {q:.2} (expect 2), err(½)/err(all) = {h:.2} (expect 1.41); drift or long correlations",
            300.0 * rel
        )
    };
    (pts, note)
}

fn frac_label(f: f64) -> String {
    if f == 0.25 {
        "1/4".into()
    } else if f == 0.5 {
        "1/2".into()
    } else if f == 1.0 {
        "all".into()
    } else {
        format!("{f}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn chi2_accepts_normal_and_rejects_uniform() {
        let mut r = crate::rng::stream(1, crate::rng::Purpose::Other(900));
        // Box–Muller normals.
        let normal: Vec<f64> = (0..4000)
            .map(|_| {
                let (u, v): (f64, f64) = (1.0 - r.random::<f64>(), r.random::<f64>());
                (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
            })
            .collect();
        let (_, _, p) = normal_chi2(&normal, 20).unwrap();
        assert!(p > 1e-3, "{p}");
        let uniform: Vec<f64> = (0..4000).map(|_| 4.0 * r.random::<f64>() - 2.0).collect();
        let (_, _, p) = normal_chi2(&uniform, 20).unwrap();
        assert!(p < 1e-6, "{p}");
    }
}
