//! The MD runs behind the paper's figures: a case (setting, μ, R_int, Ω, N,
//! exterior-wall restitution), its place in the hydrostatic stability
//! diagram, and one seeded run per case that records exactly what the
//! figures need (P_1 with its A_1²/a_0² series, optionally the spectrum
//! k ≤ 3, the centre of mass and one snapshot frame).
//!
//! Cases of one scene run in parallel (rayon); each run is a pure function
//! of its case and seed, so the results do not depend on the thread count.
use crate::harness::{Check, Rule, SceneOutput};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::md::MdConfig;
use crate::md::observables::com::ComResult;
use crate::md::observables::p1::P1Result;
use crate::md::observables::snapshots::Frame;
use crate::md::observables::spectrum::SpectrumResult;
use crate::md::observables::{ObservableKind, PlanSpec, RunPlan};
use crate::perturb::Perturbation;
use crate::scenes::md_common;
use rayon::prelude::*;
use std::collections::BTreeSet;

pub use crate::paper::{MU as PAPER_MU, R_INT as PAPER_R_INT};
/// Solver tolerance of the hydrostatic borders quoted beside each case (a
/// local choice: quoted to a few digits).
const CASES_HYDRO_RTOL: f64 = 1e-8;

/// One MD case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// File-safe key, unique within a scene (e.g. `o3_n1250`).
    pub key: &'static str,
    /// Which wall is thermal.
    pub setting: WallSetting,
    /// Disk–disk restitution μ.
    pub mu: f64,
    /// Interior radius R_int/d.
    pub r_int: f64,
    /// Aspect ratio Ω = R_ext/R_int.
    pub omega: f64,
    /// Number of disks N.
    pub n: usize,
    /// Restitution of the elastic wall (None: perfectly elastic).
    pub mu_wall: Option<f64>,
}

impl Case {
    /// A case at the paper's μ = 0.92, R_int = 22 (Λ = 81.09), main setting.
    pub const fn paper(key: &'static str, omega: f64, n: usize) -> Self {
        Self {
            key,
            setting: WallSetting::Main,
            mu: PAPER_MU,
            r_int: PAPER_R_INT,
            omega,
            n,
            mu_wall: None,
        }
    }

    /// The swapped-setting case of VALIDATION.md check 5: μ = 0.8,
    /// R_int = 30, Ω = 3, N = 1254 (f = 0.048, inside the swapped k = 1
    /// instability (0.0428, 0.0539)); `md_p1_swapped_inside_full` and
    /// `paper_md_swapped_full` run it.
    pub const SWAPPED_CHECK5: Case = Case {
        key: "swapped_o3_n1254",
        setting: WallSetting::Swapped,
        mu: 0.8,
        r_int: 30.0,
        omega: 3.0,
        n: 1254,
        mu_wall: None,
    };

    /// The same case with restitution `mu_wall` at the elastic wall.
    pub const fn with_mu_wall(mut self, mu_wall: f64) -> Self {
        self.mu_wall = Some(mu_wall);
        self
    }

    /// Λ = (2π/3)(1 − μ)(R_int/d)².
    pub fn lambda(&self) -> f64 {
        crate::units::lambda_of(self.mu, self.r_int)
    }

    /// The paper's f = N/(π n_c R_int² (Ω² − 1)).
    pub fn f(&self) -> f64 {
        crate::units::f_of_n(self.n, self.r_int, self.omega)
    }

    /// "Ω = 3, N = 1250".
    pub fn label(&self) -> String {
        format!("Ω = {}, N = {}", self.omega, self.n)
    }

    /// Expected CPU seconds of `cpp` collisions per particle (release, this
    /// machine), from the rates of `validate bench md` with the
    /// density-sized cell grid:
    ///
    /// ```text
    /// seconds = N · cpp · (1 + 0.01/f) / 2e6
    /// ```
    ///
    /// (~2e6 collisions/s when dense; a dilute gas still spends most events
    /// on cell crossings: ~0.8e6/s at f = 0.0125).
    pub fn expected_seconds(&self, cpp: f64) -> f64 {
        self.n as f64 * cpp * (1.0 + 0.01 / self.f()) / 2e6
    }

    /// The parameters, for provenance.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({ "key": self.key, "setting": self.setting.name(), "mu": self.mu, "r_int": self.r_int,
            "omega": self.omega, "n": self.n, "mu_wall": self.mu_wall, "lambda": self.lambda(), "f": self.f() })
    }

    /// Where the case lies in the hydrostatic diagram (elastic-wall theory):
    /// a sentence with f, the k = 1 marginal interval and the spinodal.
    pub fn hydro_position(&self, perturbation: Perturbation) -> String {
        let p = match HydroParams::new(self.omega, self.lambda(), self.setting)
            .map(|p| p.with_perturbation(perturbation))
        {
            Ok(p) => p,
            Err(e) => return format!("f = {:.4}; hydrostatics: {e}", self.f()),
        };
        let f = self.f();
        let marginal = crate::hydro::stability::marginal_interval(&p, 1.0, CASES_HYDRO_RTOL);
        let spinodal = crate::hydro::spinodal::spinodal(&p, CASES_HYDRO_RTOL);
        let iv = |r: &Result<Option<(f64, f64)>, crate::hydro::HydroError>| match r {
            Ok(Some((a, b))) => {
                let side = if f < *a {
                    "below"
                } else if f > *b {
                    "above"
                } else {
                    "inside"
                };
                format!("{side} ({a:.4}, {b:.4})")
            }
            Ok(None) => "none".to_string(),
            Err(e) => format!("error: {e}"),
        };
        format!(
            "f = {f:.4}; k = 1 instability: {}; spinodal: {}",
            iv(&marginal),
            iv(&spinodal)
        )
    }
}

/// Run lengths shared by the cases of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lengths {
    /// Warm-up in collisions per particle (no samples).
    pub warmup_cpp: f64,
    /// Measured length in collisions per particle.
    pub cpp: f64,
    /// Sampling interval in collisions per particle.
    pub sample_every_cpp: f64,
    /// Bin width of the P_1 histogram.
    pub p1_bin_width: f64,
}

impl Lengths {
    /// The parameters, for provenance.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({ "warmup_cpp": self.warmup_cpp, "cpp": self.cpp,
            "sample_every_cpp": self.sample_every_cpp, "p1_bin_width": self.p1_bin_width })
    }

    /// Expected CPU seconds of one run of each case at these lengths: the
    /// sum of [`Case::expected_seconds`] over warm-up + measured cpp.
    pub fn expected_seconds(&self, cases: &[(Case, Wants)]) -> f64 {
        let cpp = self.warmup_cpp + self.cpp;
        cases.iter().map(|(c, _)| c.expected_seconds(cpp)).sum()
    }

    /// The provenance parameters of a scene that runs each of `cases` once
    /// at these lengths: `{"lengths": …, "cases": […]}`.
    pub fn scene_parameters(&self, cases: &[(Case, Wants)]) -> serde_json::Value {
        serde_json::json!({ "lengths": self.json(), "cases": cases.iter().map(|(c, _)| c.json()).collect::<Vec<_>>() })
    }
}

/// What a case's run records beyond P_1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Wants {
    /// ⟨A_k²⟩/a_0² for k = 1, 2, 3 (Table I).
    pub spectrum: bool,
    /// The centre-of-mass trajectory (Fig. 6).
    pub com: bool,
    /// One extended-XYZ frame (Figs. 5, 6, 10).
    pub snapshot: bool,
}

impl Wants {
    /// P_1 only.
    pub const P1_ONLY: Wants = Wants {
        spectrum: false,
        com: false,
        snapshot: false,
    };
    /// P_1 and ⟨A_k²⟩/a_0², k = 1..3 (Table I).
    pub const TABLE: Wants = Wants {
        spectrum: true,
        com: false,
        snapshot: false,
    };
    /// P_1, the centre of mass and a snapshot (Figs. 6 and 10, the quick
    /// scene, the swapped case).
    pub const COM_AND_SNAPSHOT: Wants = Wants {
        spectrum: false,
        com: true,
        snapshot: true,
    };
}

/// A finished run of a case.
#[derive(Debug, Clone)]
pub struct CaseRun {
    /// The case.
    pub case: Case,
    /// Its seed.
    pub seed: u64,
    /// The test perturbation it ran under (normally `None`).
    pub perturbation: Perturbation,
    /// P_1 (with the A_1²/a_0² series).
    pub p1: P1Result,
    /// ⟨A_k²⟩/a_0², k = 1..3, if asked for.
    pub spectrum: Option<SpectrumResult>,
    /// The centre of mass, if asked for.
    pub com: Option<ComResult>,
    /// The last snapshot frame written, if asked for.
    pub frame: Option<Frame>,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
    /// Disk–disk collisions.
    pub collisions: u64,
    /// TC-model elastic collisions.
    pub tc_elastic: u64,
}

/// The runs that finished, in case order; an "MD run" error check in
/// `out` for each that did not.
pub fn finished_runs(out: &mut SceneOutput, results: Vec<Result<CaseRun, String>>) -> Vec<CaseRun> {
    let mut runs = Vec::new();
    for r in results {
        match r {
            Ok(run) => runs.push(run),
            Err(e) => out.checks.push(Check::error("MD run", &e, Rule::Exact)),
        }
    }
    runs
}

/// Run every case (in parallel), case i with seed `seed + i`. A failed run
/// comes back as its error text (for the report); the others still run.
pub fn run_cases(
    scene: &str,
    seed: u64,
    cases: &[(Case, Wants)],
    len: &Lengths,
    perturbation: Perturbation,
) -> Vec<Result<CaseRun, String>> {
    cases
        .par_iter()
        .enumerate()
        .map(|(i, (case, wants))| run_case(scene, seed + i as u64, case, *wants, len, perturbation))
        .collect()
}

fn run_case(
    scene: &str,
    seed: u64,
    case: &Case,
    wants: Wants,
    len: &Lengths,
    perturbation: Perturbation,
) -> Result<CaseRun, String> {
    let domain = md_common::annulus(case.setting, case.r_int, case.omega, case.mu_wall);
    let cfg = MdConfig::new(domain, case.n, case.mu, seed)
        .map_err(|e| e.to_string())?
        .with_perturbation(perturbation);
    let mut observe: BTreeSet<ObservableKind> = [ObservableKind::P1].into_iter().collect();
    if wants.spectrum {
        observe.insert(ObservableKind::Spectrum);
    }
    if wants.com {
        observe.insert(ObservableKind::Com);
    }
    // The snapshot file is a private temporary: read back, then removed.
    let xyz = wants
        .snapshot
        .then(|| md_common::scratch_xyz(scene, case.key, seed));
    if xyz.is_some() {
        observe.insert(ObservableKind::Snapshots);
    }
    let samples = (len.cpp / len.sample_every_cpp).floor().max(1.0) as usize;
    let plan = PlanSpec {
        warmup_cpp: len.warmup_cpp,
        cpp: len.cpp,
        sample_every_cpp: len.sample_every_cpp,
        observe,
        kmax: 3,
        p1_bin_width: len.p1_bin_width,
        snapshots: xyz.clone(),
        // About three frames (first, middle, last); the last one is kept.
        snapshot_every: (samples / 2).max(1),
        ..PlanSpec::default()
    };
    let result = RunPlan::new(plan, &cfg)
        .map_err(crate::md::observables::RunError::from)
        .and_then(|plan| crate::md::observables::run_md(&cfg, &plan));
    let frame = match &xyz {
        Some(path) => {
            let frame = md_common::take_last_frame(path);
            match (&result, frame) {
                (Ok(_), Ok(f)) => Some(f),
                (Ok(_), Err(e)) => return Err(format!("snapshot of {}: {e}", case.key)),
                (Err(_), _) => None,
            }
        }
        None => None,
    };
    let r = result.map_err(|e| format!("MD run {} ({}): {e}", case.key, case.label()))?;
    let o = r.observables;
    let p1 =
        o.p1.ok_or_else(|| format!("MD run {}: no p1 in the result", case.key))?;
    Ok(CaseRun {
        case: case.clone(),
        seed,
        perturbation,
        p1,
        spectrum: o.spectrum,
        com: o.com,
        frame,
        seconds: r.seconds,
        collisions: r.collisions,
        tc_elastic: r.tc_elastic_collisions,
    })
}
