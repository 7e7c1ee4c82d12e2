//! `validate md compare-hydro`: one MD run against the matching
//! hydrostatic state of each requested model (issue 12).
//!
//! ```sh
//! validate md compare-hydro --omega 2 --n 1250 --mu 0.92 --r-int 22 --cpp 3000 \
//!     --model paper --model jump --model cooling --model eos --json out.json --csv profiles/
//! ```
//!
//! The MD run takes the `md run` geometry and run-length flags (`--omega`,
//! `--r-int`, `--n`/`--f`/`--nu`, `--mu`, `--swapped`, `--t-wall`, `--seed`,
//! `--warmup-cpp`, `--cpp`, `--sample-every-cpp` [default here 10],
//! `--sample-every-time`, `--tc`, `--bins`), always with the observables
//! profile, temperature, pressure. `--box`, `--resume`, `--checkpoint`,
//! `--observe`, `--snapshots` are not its flags; `--mu-wall` is refused
//! (all exit 2).
//!
//! Hydrostatics: the centre-accessible mapping
//! ([`crate::units::centre_accessible`]: R' = R_int + ½,
//! Ω' = (R_ext − ½)/R', Λ' = (2π/3)(1 − μ)R'², f' from N), one state per
//! `--model` ([`HydroModel::parse`]; default `paper`). A `kappa-md` model
//! multiplies the Enskog κ by c(ν) = c₀ + c₁ν, fitted to the κ_MD/κ_Enskog
//! of this run's bulk edges ([`crate::compare::transport`],
//! [`crate::hydro::kappa`]), or given by `--kappa C0,C1`; its fit's
//! covariance is propagated to `l2_rel`, `t_l2_rel` and `pressure_ratio`
//! (the JSON's `kappa` object per model).
//!
//! Definitions (so that numbers compare across tools), per model:
//! * radial bins one diameter wide by default: `bins = ⌊(R_ext − R_int) − 1⌋`
//!   equal bins over the centre-accessible region; the first and last
//!   (contact) bins are left out of every comparison;
//! * `n_hydro` of a bin is the area average of n_c/z(r/R') over the bin
//!   (composite Simpson, 16 panels);
//! * `l2_rel = √(mean_k (n_MD/n_hydro − 1)²)` over the kept bins, with its
//!   delta-method `l2_rel_error`; `l2_rel_debiased = √max(0, mean(d² − σ_d²))`
//!   removes the noise floor (σ_d = σ_MD/n_hydro);
//! * `l2_sigma = √(mean_k ((n_MD − n_hydro)/σ_MD)²)`; `max_rel` the largest
//!   |n_MD/n_hydro − 1| with the error of that bin;
//! * `t_l2_rel`: the same RMS for T_MD(r)/T_hydro(r) − 1, T_hydro the
//!   density-weighted bin average of P τ(z) ([`crate::hydro::model`]);
//! * `pressure_md`: the bulk pressure, area-weighted mean of the local
//!   virial pressure P(r) over the kept bins, in n_c T_w units; error =
//!   area-weighted mean of the bin errors (the bins' errors are treated
//!   as fully correlated: an upper bound);
//! * `pressure_hydro`: the model's P = p/(n_c T_w); `pressure_ratio` =
//!   `pressure_md/pressure_hydro` (error from pressure_md);
//! * `t_gas_wall`: MD T/T_w extrapolated to the thermal wall's
//!   centre-accessible radius by a weighted straight-line fit to the first
//!   [`WALL_FIT_BINS`] non-contact bins, with the fit's standard error;
//! * `t_jump_predicted`: the model's T_gas − T_w at the wall (0 for an
//!   ideal wall), in T_w units;
//! * `seconds`: the hydrostatic solve of that model (`md_seconds`: the run).
//!
//! Output: a table on stdout; `--json FILE` writes the JSON object
//! atomically (`--json -`: stdout); `--csv DIR` writes
//! `DIR/compare-<model>.csv` (the crate's dialect, [`crate::table`]:
//! provenance in `compare-<model>.csv.json`) with columns
//! `r [d],n_md [n_c],n_md_err [n_c],n_hydro [n_c],t_md [T_w],t_md_err [T_w],
//! t_hydro [T_w],p_md [n_c T_w],p_md_err [n_c T_w]`, and
//! `DIR/transport-edges.csv`, `DIR/transport-bins.csv` with the heat flux,
//! κ and loss measured in the run ([`crate::compare::transport`]), and the
//! profiles as pictures `DIR/compare_density.svg`,
//! `DIR/compare_temperature.svg` (MD against every model,
//! [`crate::compare::plots`]; not with `--csv -`).
//! Exit codes: 0 ok; 2 bad input (one line naming the flag and range); 1
//! engine or solver failure.
use super::args::{
    AuditArgs, BinningArgs, OutputArgs, RunLengthArgs, SamplingArgs, SystemArgs, plan_spec,
};
use crate::Error;
use crate::InvalidParameter;
pub use crate::compare::*;
use crate::hydro::kappa::KappaCorrection;
use crate::hydro::model::{HydroModel, Kappa};
use crate::md::MdConfig;
use crate::md::observables::snapshots::write_atomic;
use crate::md::observables::{MdResult, RadialProfile, RunError, RunPlan, run_md};
use crate::table::described;

/// Flags of `validate md compare-hydro`: those of `md run` that apply to
/// a comparison in the annulus (no box, checkpoint, observables or
/// snapshots).
#[derive(Debug, Clone, clap::Args)]
#[command(allow_negative_numbers = true, mut_args(with_own_sampling_default))]
pub struct CompareArgs {
    /// What goes to stderr (from the global `-q` / `-v`).
    #[arg(skip)]
    pub verbosity: super::Verbosity,
    /// The annulus, its disks and walls, the seed.
    #[command(flatten)]
    pub system: SystemArgs,
    /// Warm-up and measured length.
    #[command(flatten)]
    pub length: RunLengthArgs,
    /// `--sample-every-cpp` [default here: 10], `--sample-every-time`.
    #[command(flatten)]
    pub sampling: SamplingArgs,
    /// TC-model duration t_c (0 switches it off) [default: 1e-5].
    #[arg(long)]
    pub tc: Option<f64>,
    /// `--json FILE` (the comparison JSON; `-` for stdout), `--csv DIR`
    /// (one profile CSV per model).
    #[command(flatten)]
    pub outputs: OutputArgs,
    /// `--bins` [default here: one diameter wide], `--kmax`, `--p1-bin-width`.
    #[command(flatten)]
    pub binning: BinningArgs,
    /// `--audit`.
    #[command(flatten)]
    pub audit: AuditArgs,
    /// Hydrostatic model(s): paper, jump, cooling, eos, kappa-md, all, or a
    /// '+'-joined combination (repeatable) [default: paper]. kappa-md
    /// multiplies κ by c(ν) = c₀ + c₁ν fitted to this run's κ_MD/κ_Enskog
    /// (or `--kappa`).
    #[arg(long = "model")]
    pub models: Vec<String>,
    /// `C0,C1`: the kappa-md models use κ = (C0 + C1 ν) κ_Enskog instead of
    /// the correction fitted in the run (needs a kappa-md `--model`).
    #[arg(long = "kappa", value_name = "C0,C1")]
    pub kappa: Option<String>,
}

/// `--sample-every-cpp` with the default of this command
/// ([`DEFAULT_SAMPLE_EVERY_CPP`]) in its help; every other flag as it is.
fn with_own_sampling_default(a: clap::Arg) -> clap::Arg {
    if a.get_id() == "sample_every_cpp" {
        a.help(format!(
            "Sampling interval in collisions per particle [default: {DEFAULT_SAMPLE_EVERY_CPP}]"
        ))
    } else {
        a
    }
}

/// Validated MD configuration and plan of compare-hydro, the models and
/// the `--kappa` correction.
pub struct Settings {
    /// The MD configuration.
    pub cfg: MdConfig,
    /// Its run plan.
    pub plan: RunPlan,
    /// The models, each once.
    pub models: Vec<HydroModel>,
    /// The given κ correction of the kappa-md models (`--kappa`).
    pub kappa: Option<KappaCorrection>,
}

/// Validate the flags of compare-hydro ([`Settings`]).
///
/// # Errors
/// [`Error::Invalid`] naming the flag and its range.
pub fn settings(a: &CompareArgs) -> Result<Settings, Error> {
    let models = models(a)?;
    let kappa = kappa(a, &models)?;
    // The hydrostatic state needs Λ ∝ (1 − μ) > 0: an elastic gas has
    // none to compare with (said here, naming --mu, not as Λ = 0).
    if let Some(mu) = a.system.mu
        && mu.is_finite()
        && mu >= 1.0
    {
        return Err(InvalidParameter::new(
            "--mu",
            mu,
            "0 < μ < 1 in compare-hydro (the hydrostatic state needs an inelastic gas, Λ = (2π/3)(1 − μ) R_int² > 0)",
        )
        .into());
    }
    let spec = plan(a)?;
    let cfg = a
        .system
        .run_config(false, a.tc, a.audit.on)?
        .with_progress(a.verbosity.status()); // -q: no progress
    let plan = RunPlan::new(spec, &cfg)?;
    Ok(Settings {
        cfg,
        plan,
        models,
        kappa,
    })
}

/// The plan: profile, temperature and pressure, bins one diameter wide
/// unless `--bins` is given (at least 3).
fn plan(a: &CompareArgs) -> Result<crate::md::observables::PlanSpec, Error> {
    let (omega, r_int) = (a.system.omega(), a.system.r_int());
    let mut binning = a.binning.clone();
    if binning.bins.is_none()
        && omega.is_finite()
        && r_int.is_finite()
        && omega > 1.0
        && r_int > 0.0
    {
        binning.bins = Some(default_bins(r_int, omega));
    }
    if let Some(b) = binning.bins
        && b < 3
    {
        return Err(
            InvalidParameter::new("--bins", b, "≥ 3 (two contact bins are excluded)").into(),
        );
    }
    let every = a.sampling.every(DEFAULT_SAMPLE_EVERY_CPP);
    Ok(plan_spec(
        &a.length,
        every,
        crate::compare::observables(),
        &binning,
    ))
}

/// The models of `--model`, each once, in order (default `paper`).
fn models(a: &CompareArgs) -> Result<Vec<HydroModel>, Error> {
    let mut models = Vec::new();
    for s in &a.models {
        let m = HydroModel::parse(s)?;
        if !models.contains(&m) {
            models.push(m);
        }
    }
    if models.is_empty() {
        models.push(HydroModel::PAPER);
    }
    Ok(models)
}

/// The `--kappa` correction, checked before the run; it needs a kappa-md model.
fn kappa(a: &CompareArgs, models: &[HydroModel]) -> Result<Option<KappaCorrection>, Error> {
    let Some(s) = &a.kappa else {
        return Ok(None);
    };
    let c = KappaCorrection::parse(s)?;
    if !models.iter().any(|m| m.kappa == Kappa::Measured) {
        return Err(InvalidParameter::new(
            "--kappa",
            s.as_str(),
            "with a kappa-md --model (e.g. --model jump+kappa-md); alone it changes nothing",
        )
        .into());
    }
    Ok(Some(c))
}

/// Run `validate md compare-hydro`.
///
/// # Errors
/// Bad input (exit 2), engine/solver failures and i/o (exit 1).
pub fn run(a: &CompareArgs) -> Result<u8, Error> {
    let Settings {
        cfg,
        plan,
        models,
        kappa,
    } = settings(a)?;
    // every output path is checked before the run (exit 2), as `md run`
    let mut outputs = crate::io::OutputPlan::new();
    match &a.outputs.json {
        Some(p) => outputs.file("--json", p),
        None => outputs.stdout("--json (none: the table on standard output)"),
    };
    if let Some(dir) = &a.outputs.csv {
        outputs.folder("--csv", dir, crate::io::Shape::FolderOrStdout);
    }
    outputs.check()?;
    let md = run_md(&cfg, &plan)?;
    let (cmp, rows) = evaluate_with_kappa(&cfg, &md, &models, kappa)?;
    // Files first, standard output last; every output is attempted.
    let csvs = match &a.outputs.csv {
        Some(dir) => write_csvs(dir, &cmp, &rows, &md),
        None => Ok(()),
    };
    let json = serde_json::to_string_pretty(&cmp)
        .map_err(|e| RunError::Contract(format!("result not serialisable: {e}")))?;
    let main = match a.outputs.json.as_deref() {
        Some(p) if crate::io::is_stdout(p) => write_atomic(p, (json + "\n").as_bytes()),
        Some(p) => write_atomic(p, json.as_bytes()),
        None => {
            let mut text = table(&cmp);
            if let Some(t) = &cmp.transport {
                text += &transport::table(t);
                text += "\n";
            }
            write_atomic(std::path::Path::new(crate::io::STDOUT), text.as_bytes())
        }
    };
    csvs?;
    main?;
    crate::status!(
        a.verbosity,
        "compare-hydro: {} collisions in {:.2} s; {} model(s)",
        cmp.collisions,
        cmp.md_seconds,
        cmp.models.len()
    );
    Ok(0)
}

/// Columns of `compare-MODEL.csv` (n in n_c, T in T_w, p in n_c T_w).
const COMPARE_COLUMNS: [&str; 9] = [
    "r [d]",
    "n_md [n_c]",
    "n_md_err [n_c]",
    "n_hydro [n_c]",
    "t_md [T_w]",
    "t_md_err [T_w]",
    "t_hydro [T_w]",
    "p_md [n_c T_w]",
    "p_md_err [n_c T_w]",
];

/// Columns of `transport-edges.csv` (MD units m = d = T_0 = 1).
const EDGE_COLUMNS: [&str; 12] = [
    "r [d]",
    "nu [1]",
    "q_balance [T_0 sqrt(T_0/m)/d^2]",
    "q_balance_err [T_0 sqrt(T_0/m)/d^2]",
    "q_direct [T_0 sqrt(T_0/m)/d^2]",
    "q_direct_err [T_0 sqrt(T_0/m)/d^2]",
    "dt_dr [T_0/d]",
    "dt_dr_err [T_0/d]",
    "kappa_md [sqrt(T_0/m)/d]",
    "kappa_md_err [sqrt(T_0/m)/d]",
    "kappa_enskog [sqrt(T_0/m)/d]",
    "bulk [1]",
];

/// Columns of `transport-bins.csv` (loss per area and time).
const BIN_COLUMNS: [&str; 5] = [
    "r [d]",
    "nu [1]",
    "i_md [T_0 sqrt(T_0/m)/d^3]",
    "i_md_err [T_0 sqrt(T_0/m)/d^3]",
    "i_enskog [T_0 sqrt(T_0/m)/d^3]",
];

/// The sidecar entries of every `--csv` table of a comparison.
fn csv_meta(c: &Comparison) -> Vec<(&'static str, String)> {
    let mut m = super::hydro::csv_meta("md compare-hydro");
    m.push((
        "parameters",
        serde_json::json!({
            "setting": c.setting, "n": c.n, "mu": c.mu, "r_int": c.r_int, "omega": c.omega,
            "t_wall": c.t_wall, "bins": c.bins, "mu_wall": c.mu_wall,
        })
        .to_string(),
    ));
    m.push((
        "units",
        "MD units m = d = T_0 = 1 (T_w: the thermal wall's temperature; n_c = 2/sqrt(3) close packing); errors: one standard error".into(),
    ));
    m
}

/// Write `t` as `name` into `dir` with its sidecar.
fn write_in_folder(
    dir: &std::path::Path,
    name: &str,
    t: &crate::table::TableFile,
) -> Result<(), Error> {
    crate::table::write_in_folder(dir, name, t)
        .map(|_| ())
        .map_err(|source| Error::Io {
            path: dir.join(name).display().to_string(),
            source,
        })
}

fn write_csvs(
    dir: &std::path::Path,
    c: &Comparison,
    rows: &[ProfileRows],
    md: &MdResult,
) -> Result<(), Error> {
    let obs = &md.observables;
    let dens = obs.profile.as_ref().map(|p| &p.profile);
    let temp = obs.temperature.as_ref().and_then(|t| t.profile.as_ref());
    let pres = obs.pressure.as_ref().and_then(|p| p.profile.as_ref());
    let nc = crate::units::N_CLOSE;
    let num = crate::table::num;
    let cell = |p: Option<&RadialProfile>, i: usize, scale: f64| -> (String, String) {
        match p.and_then(|p| bin_values(p, i)) {
            Some((v, e)) => (num(Some(v * scale)), num(Some(e * scale))),
            None => (String::new(), String::new()),
        }
    };
    let meta = csv_meta(c);
    for (m, r) in c.models.iter().zip(rows) {
        let table: Vec<Vec<String>> = (0..r.r.len())
            .map(|i| {
                let (n, ne) = cell(dens, i, 1.0);
                let (t, te) = cell(temp, i, 1.0 / c.t_wall);
                let (p, pe) = cell(pres, i, 1.0 / (nc * c.t_wall));
                vec![
                    num(Some(r.r[i])),
                    n,
                    ne,
                    num(Some(r.n_hydro[i])),
                    t,
                    te,
                    num(Some(r.t_hydro[i])),
                    p,
                    pe,
                ]
            })
            .collect();
        let mut mm = meta.clone();
        mm.push(("model", m.model.clone()));
        let name = format!("compare-{}.csv", m.model);
        let t = described(
            "radial profiles per bin, MD (with one standard error) against the model: density n, temperature T, pressure p; empty: no MD value in the bin",
            &mm,
            &COMPARE_COLUMNS,
            &table,
        );
        write_in_folder(dir, &name, &t)?;
    }
    if let Some(t) = &c.transport {
        write_transport_csvs(dir, t, &meta)?;
    }
    // The same profiles as pictures (not into a stdout stream).
    if !crate::io::is_stdout(dir) {
        for p in crate::compare::plots::profile_plots(c, rows, dens, temp) {
            let name = format!("{}.svg", p.name);
            let svg = crate::plot::render_svg(&p).map_err(|e| Error::Io {
                path: dir.join(&name).display().to_string(),
                source: std::io::Error::other(e),
            })?;
            crate::io::write_in_folder(dir, &name, svg.as_bytes()).map_err(|source| Error::Io {
                path: dir.join(&name).display().to_string(),
                source,
            })?;
        }
    }
    Ok(())
}

/// `DIR/transport-edges.csv` (per inner bin edge: r, ν, q from the balance
/// and directly, ∂_r T, κ_MD, κ_Enskog, bulk) and `DIR/transport-bins.csv`
/// (per bin: r, ν, I_MD, I_Enskog). MD units (d = m = 1).
fn write_transport_csvs(
    dir: &std::path::Path,
    t: &transport::TransportComparison,
    meta: &[(&'static str, String)],
) -> Result<(), Error> {
    let num = |x: f64| crate::table::num(Some(x));
    let edges: Vec<Vec<String>> = (0..t.edge_r.len())
        .map(|j| {
            vec![
                num(t.edge_r[j]),
                num(t.edge_nu[j]),
                num(t.q_balance[j]),
                num(t.q_balance_err[j]),
                num(t.q_direct[j]),
                num(t.q_direct_err[j]),
                num(t.dt_dr[j]),
                num(t.dt_dr_err[j]),
                num(t.kappa_md[j]),
                num(t.kappa_md_err[j]),
                num(t.kappa_enskog[j]),
                u8::from(t.bulk[j]).to_string(),
            ]
        })
        .collect();
    let write = |name: &str, description: &str, columns: &[&str], rows: &[Vec<String>]| {
        write_in_folder(dir, name, &described(description, meta, columns, rows))
    };
    write(
        "transport-edges.csv",
        "per inner bin edge: local area fraction nu, heat flux q per unit length of the circle from the energy balance and directly (kinetic + collisional), dT/dr, kappa_MD = -q_balance/(dT/dr), kappa_Enskog; bulk = 1 if the edge enters the kappa summary",
        &EDGE_COLUMNS,
        &edges,
    )?;
    let bins: Vec<Vec<String>> = (0..t.bin_r.len())
        .map(|k| {
            vec![
                num(t.bin_r[k]),
                num(t.bin_nu[k]),
                num(t.i_md[k]),
                num(t.i_md_err[k]),
                num(t.i_enskog[k]),
            ]
        })
        .collect();
    write(
        "transport-bins.csv",
        "per bin: local area fraction nu, collisional energy loss I per unit area and time, MD and Enskog (exact cooling factor)",
        &BIN_COLUMNS,
        &bins,
    )
}
