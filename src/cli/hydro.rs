//! `validate hydro ...` and `validate bench hydro`.
//!
//! | subcommand | output (`--json`: one JSON object on stdout) |
//! |---|---|
//! | `annular --omega W --lambda L (--z-omega Z \| --f F) [--swapped] [--profile-csv FILE]` | `f`, `z_omega`, `z_thermal`, `pressure`, `seconds` |
//! | `annular ... --wall-bc jump --r-int R` | the above (`pressure` with the jump) + `wall_bc`, `r_int`, `pressure_ideal`, `t_gas_wall`, `t_jump`, `jump_length`, `mean_free_path`, `zeta` |
//! | `borders --omega W --lambda L [--swapped] [--k K]` | `spinodal_f` ([f1, f2] or []), `marginal_f` ([f_min, f_max] or []), `kmax`, `seconds` |
//! | `borders ... --wall-bc jump --r-int R` | the same for the temperature-jump wall, + `wall_bc`, `r_int` |
//! | `critical --omega W [--swapped]` | `lambda_c`, `f_c`, `p_c`, `seconds` |
//! | `curves --omega W --lambda L [--swapped] --csv FILE` | CSV `z_omega [1],f [1],pressure [n_c T_0],k [1]` (`k` empty where the state is stable for every k) |
//! | `work-precision --csv FILE` | CSV of [`crate::hydro::workprecision::WorkPrecisionRow`] (`quantity,rtol [1],value [1],reference [1],reference_kind,rel_error [1],seconds [s],note`) |
//! | `branch --omega W --lambda L [--swapped] --border low\|high [--csv FILE]` | see [`crate::cli::hydro2d`] |
//! | `field <branch flags> --svg FILE` | SVG of the branch's most asymmetric state ([`crate::cli::hydro2d::run_field`]) |
//! | `growth ...`, `dispersion ...` | see [`super::growth`] |
//! | `binodal --lambda L --omega-from A --omega-to B --points N [--csv FILE]` | see [`crate::cli::hydro2d::run_binodal`] |
//!
//! `seconds` is the wall time of the computation (not of parsing or
//! printing). Bad input exits with code 2 and one line naming the
//! parameter and its allowed range; a result that cannot be computed to
//! the requested accuracy exits with code 1.
use crate::Error;
use crate::InvalidParameter;
use crate::hydro::annular::{self, AnnularState, HydroParams, WallSetting};
use crate::hydro::critical::{critical_point, critical_point_of};
use crate::hydro::spinodal::pressure_curve;
use crate::hydro::workprecision::{WorkPrecisionOptions, table};
use crate::hydro::{HydroError, stability};
use crate::hydro2d::{BorderSide, BranchOptions, follow_branch};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `validate hydro`.
#[derive(Debug, clap::Args)]
pub struct HydroArgs {
    /// What to compute.
    #[command(subcommand)]
    pub command: HydroCommand,
}

/// `validate hydro` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum HydroCommand {
    /// One annular state from z_Ω or f.
    Annular(AnnularArgs),
    /// Spinodal and marginal-stability borders, k_max.
    Borders(BordersArgs),
    /// The critical point (Λ_c, f_c, P_c) at fixed Ω.
    Critical(CriticalArgs),
    /// P(f) and k(f) along the family of annular states, as CSV.
    Curves(CurvesArgs),
    /// Work-precision table of all solver outputs, as CSV.
    WorkPrecision(WorkPrecisionArgs),
    /// The bifurcating k = 1 branch of 2-D steady states from a marginal point.
    Branch(crate::cli::hydro2d::BranchArgs),
    /// Marginal, spinodal and hydrostatic binodal borders over Ω.
    Binodal(crate::cli::hydro2d::BinodalArgs),
    /// SVG picture of the most asymmetric state of a k = 1 branch.
    Field(crate::cli::hydro2d::FieldArgs),
    /// Growth/decay rates of mode k from the linearised hydrodynamics.
    Growth(super::growth::GrowthArgs),
    /// γ(k) for k = 1 … K, or a γ₀(f) scan, as CSV.
    Dispersion(super::growth::DispersionArgs),
}

/// Flags shared by the state-level subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct StateFlags {
    /// Ω, Λ and the wall setting.
    #[command(flatten)]
    pub hydro: super::args::HydroStateArgs,
    /// Relative tolerance of the solvers (1e-14 … 1e-2).
    #[arg(long, default_value = "1e-10")] // = tol::SOLVER_RTOL_DEFAULT (tested)
    pub rtol: f64,
    /// Print one JSON object on stdout instead of a human-readable line.
    #[arg(long)]
    pub json: bool,
}

impl StateFlags {
    fn params(&self) -> Result<HydroParams, HydroError> {
        self.hydro.params(false)
    }
}

use super::args::setting;

/// `validate hydro annular`.
#[derive(Debug, Clone, clap::Args)]
#[command(group(clap::ArgGroup::new("density").required(true).args(["z_omega", "f"])))]
pub struct AnnularArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub state: StateFlags,
    /// Inverse density at the elastic wall, z_Ω > π/(2√3).
    #[arg(long, allow_negative_numbers = true)]
    pub z_omega: Option<f64>,
    /// Area fraction over close packing, f = N/(π n_c R_int²(Ω²−1)).
    #[arg(long, allow_negative_numbers = true)]
    pub f: Option<f64>,
    /// Write the profile `r [R_int],z [1],dz_dr [1/R_int],density [n_c]`
    /// (density = n/n_c = 1/z) here (provenance in the `FILE.json` sidecar).
    #[arg(long)]
    pub profile_csv: Option<PathBuf>,
    /// Number of profile points.
    #[arg(long, default_value_t = 201)]
    pub profile_points: usize,
    /// Thermal-wall condition: `ideal` (T = T_w, the paper) or `jump`
    /// (Knudsen-layer temperature jump, [`crate::hydro::model`]; needs
    /// `--r-int`). The density profile does not depend on it, P and T do.
    #[arg(long = "wall-bc", default_value = "ideal")]
    pub wall_bc: String,
}

/// `validate hydro borders`.
#[derive(Debug, Clone, clap::Args)]
pub struct BordersArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub state: StateFlags,
    /// Azimuthal mode number of the marginal interval (> 0).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub k: f64,
    /// Thermal-wall condition: `ideal` (T = T_w, the paper) or `jump`
    /// (Knudsen-layer temperature jump; needs `--r-int`): the spinodal of
    /// the jump pressure and the marginal borders of the linearised jump.
    #[arg(long = "wall-bc", default_value = "ideal")]
    pub wall_bc: String,
}

/// `validate hydro critical`.
#[derive(Debug, Clone, clap::Args)]
pub struct CriticalArgs {
    /// Aspect ratio Ω (> 1).
    #[arg(long, allow_negative_numbers = true)]
    pub omega: f64,
    /// Swapped setting.
    #[arg(long)]
    pub swapped: bool,
    /// The inelastic non-thermal wall, if any: the critical point is then
    /// that of fixed R and μ_w (β_w fixed, μ varying with Λ).
    #[command(flatten)]
    pub wall: super::args::WallLossArgs,
    /// Relative tolerance (1e-14 … 1e-2).
    #[arg(long, default_value = "1e-9")]
    pub rtol: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// `validate hydro curves`.
#[derive(Debug, Clone, clap::Args)]
pub struct CurvesArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub state: StateFlags,
    /// Output CSV file (`z_omega [1],f [1],pressure [n_c T_0],k [1]`;
    /// provenance in the `FILE.json` sidecar).
    #[arg(long)]
    pub csv: PathBuf,
    /// Number of states (uniform in ln(z_Ω − Z*)).
    #[arg(long, default_value_t = 64)]
    pub points: usize,
}

/// `validate hydro work-precision`.
#[derive(Debug, Clone, clap::Args)]
pub struct WorkPrecisionArgs {
    /// Output CSV file (provenance in the `FILE.json` sidecar).
    #[arg(long)]
    pub csv: PathBuf,
    /// Tightest tolerance measured (decades from 1e-3 down to this).
    #[arg(long, default_value = "1e-12")]
    pub rtol_min: f64,
    /// Skip the marginal-stability quantities.
    #[arg(long)]
    pub no_stability: bool,
    /// Skip the critical point.
    #[arg(long)]
    pub no_critical: bool,
}

/// Run `validate hydro`.
///
/// # Errors
/// Bad input ([`Error::exit_code`] 2), solver failure or i/o (1).
pub fn run(a: HydroArgs) -> Result<u8, Error> {
    match a.command {
        HydroCommand::Annular(a) => run_annular(&a),
        HydroCommand::Borders(a) => run_borders(&a),
        HydroCommand::Critical(a) => run_critical(&a),
        HydroCommand::Curves(a) => run_curves(&a),
        HydroCommand::WorkPrecision(a) => run_work_precision(&a),
        HydroCommand::Branch(a) => crate::cli::hydro2d::run_branch(&a),
        HydroCommand::Binodal(a) => crate::cli::hydro2d::run_binodal(&a),
        HydroCommand::Field(a) => crate::cli::hydro2d::run_field(&a),
        HydroCommand::Growth(a) => super::growth::run_growth(&a),
        HydroCommand::Dispersion(a) => super::growth::run_dispersion(&a),
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The sidecar entries of a CSV a `validate` command writes: which
/// command (`written by`), its command line and the commit.
pub(crate) fn csv_meta(written_by: &str) -> Vec<(&'static str, String)> {
    vec![
        ("written by", format!("validate {written_by}")),
        ("command", std::env::args().collect::<Vec<_>>().join(" ")),
        ("commit", crate::harness::provenance::commit()),
    ]
}

/// The `parameters` sidecar entry of a hydrostatic state: Ω, Λ, setting.
pub(crate) fn params_meta(p: &HydroParams) -> (&'static str, String) {
    (
        "parameters",
        serde_json::json!({
            "omega": p.omega(), "lambda": p.lambda(), "setting": p.setting().name(),
        })
        .to_string(),
    )
}

/// Units of the hydrostatic CSVs (the paper's scaling).
pub(crate) const HYDRO_UNITS: &str = "hydrostatic scaling: r in R_int (1 <= r <= Omega), z = n_c/n, density n/n_c, pressure p/(n_c T_0), f = area fraction over close packing";

/// Where the sidecar of a CSV written to `path` goes: none for standard
/// output (`-`) or a device or FIFO (nothing is created beside a device).
pub(crate) fn sidecar_of(path: &Path) -> Option<PathBuf> {
    if crate::io::is_stdout(path) {
        return None;
    }
    let target = crate::io::resolve(path).unwrap_or_else(|_| path.to_path_buf());
    if crate::io::target_kind(&target) == crate::io::TargetKind::Special {
        return None;
    }
    Some(crate::table::sidecar_path(path))
}

/// Write a table of the crate's dialect ([`crate::table`]) to `path` and
/// its sidecar beside it, each atomically (an interrupted run never
/// destroys an existing file); to standard output or a device only the CSV.
pub(crate) fn write_table(path: &Path, t: &crate::table::TableFile) -> Result<(), Error> {
    let written = match sidecar_of(path) {
        Some(_) => crate::table::write(path, t),
        None => crate::io::write_atomic(path, &t.csv),
    };
    written.map_err(io_err(path))
}

/// [`write_table`] of `columns` and `rows` with `meta` in the sidecar.
pub(crate) fn write_rows(
    path: &Path,
    meta: &[(&str, String)],
    columns: &[&str],
    rows: &[Vec<String>],
) -> Result<(), Error> {
    write_table(path, &crate::table::render(meta, columns, rows))
}

/// Largest `--profile-points` (about 80 MB of CSV).
pub const MAX_PROFILE_POINTS: usize = 1_000_000;

/// Largest `--points` of `hydro curves` (each point is a full solve).
pub const MAX_CURVE_POINTS: usize = 100_000;

fn print_json(v: serde_json::Value) {
    println!("{v}");
}

/// What a hydro command prints on standard output, as an output of its
/// plan: a file output on `-` or `/dev/stdout` would be mixed into it.
pub(crate) const RESULT_ON_STDOUT: &str = "standard output (the result)";

/// Check every output path of a hydro command before any computation, by
/// the one [`crate::io::OutputPlan`] of all commands: standard output when
/// the command prints its result there (`result`), then each file given.
///
/// # Errors
/// [`Error::Invalid`] naming the flag of the first offending output.
pub(crate) fn check_outputs(
    result: Option<&'static str>,
    files: &[(&'static str, Option<&Path>)],
) -> Result<(), Error> {
    let mut plan = crate::io::OutputPlan::new();
    if let Some(what) = result {
        plan.stdout(what);
    }
    for (flag, path) in files {
        if let Some(p) = path {
            plan.file(*flag, p);
            if let Some(side) = sidecar_of(p) {
                plan.file(*flag, &side);
            }
        }
    }
    Ok(plan.check()?)
}

/// A "wrote FILE" summary: on standard output, or on standard error when
/// the file itself went to standard output (`-`), so as not to mix into it.
pub(crate) fn wrote_line(path: &Path, line: &str) {
    if crate::io::is_stdout(path) {
        eprintln!("{line}");
    } else {
        println!("{line}");
    }
}

/// Solve the annular state requested by the flags.
///
/// # Errors
/// As [`annular::solve_from_z_elastic`], [`annular::solve_from_f`].
pub fn annular_state(a: &AnnularArgs) -> Result<AnnularState, HydroError> {
    let p = a.state.params()?;
    match (a.z_omega, a.f) {
        (Some(z), None) => annular::solve_from_z_elastic(&p, z, a.state.rtol),
        (None, Some(f)) => annular::solve_from_f(&p, f, a.state.rtol),
        _ => Err(InvalidParameter::new(
            "--z-omega/--f",
            "both or neither",
            "exactly one of --z-omega, --f",
        )
        .into()),
    }
}

fn run_annular(a: &AnnularArgs) -> Result<u8, Error> {
    let wall_bc = crate::hydro::model::WallBc::parse("--wall-bc", &a.wall_bc)?;
    if wall_bc == crate::hydro::model::WallBc::Jump {
        return run_annular_jump(a);
    }
    if a.profile_csv.is_some() && !(2..=MAX_PROFILE_POINTS).contains(&a.profile_points) {
        return Err(InvalidParameter::new(
            "--profile-points",
            a.profile_points,
            format!("2 ≤ points ≤ {MAX_PROFILE_POINTS}"),
        )
        .into());
    }
    check_outputs(
        Some(RESULT_ON_STDOUT),
        &[("--profile-csv", a.profile_csv.as_deref())],
    )?;
    let t = Instant::now();
    let s = annular_state(a)?;
    let seconds = t.elapsed().as_secs_f64();
    // The file first, the result on standard output even if it failed.
    let written = match &a.profile_csv {
        None => Ok(()),
        Some(path) => {
            let om = s.params().omega();
            let rows: Vec<Vec<String>> = (0..a.profile_points)
                .map(|i| {
                    let r = 1.0 + (om - 1.0) * i as f64 / (a.profile_points - 1) as f64;
                    let z = s.z(r);
                    [r, z, s.dz(r), 1.0 / z]
                        .map(|x| crate::table::num(Some(x)))
                        .to_vec()
                })
                .collect();
            let mut meta = csv_meta("hydro annular --profile-csv");
            meta.push(params_meta(s.params()));
            meta.push(("f", crate::table::num(Some(s.f()))));
            meta.push(("units", HYDRO_UNITS.into()));
            write_rows(
                path,
                &meta,
                &["r [R_int]", "z [1]", "dz_dr [1/R_int]", "density [n_c]"],
                &rows,
            )
        }
    };
    if a.state.json {
        let mut v = serde_json::json!({
            "omega": s.params().omega(), "lambda": s.params().lambda(), "setting": s.params().setting().name(),
            "f": s.f(), "z_omega": s.z_elastic(), "z_thermal": s.z_thermal(), "pressure": s.pressure(),
            "rtol": a.state.rtol, "seconds": seconds,
        });
        add_wall_fields(&mut v, &a.state.hydro, &s);
        print_json(v);
    } else {
        println!(
            "annular state ({} setting, Ω = {}, Λ = {}): f = {:.12}, z_Ω = {:.12}, z_thermal = {:.12}, P = {:.12e} ({:.3} ms)",
            s.params().setting().name(),
            s.params().omega(),
            s.params().lambda(),
            s.f(),
            s.z_elastic(),
            s.z_thermal(),
            s.pressure(),
            seconds * 1e3
        );
        if let Some(line) = wall_line(&a.state.hydro, &s) {
            println!("{line}");
        }
    }
    written?;
    Ok(0)
}

/// With `--mu-wall`: `mu_wall`, `r_int`, the loss group `wall_loss_group`
/// (β_w) and `wall_loss_fraction` (the share of the injected energy the
/// wall absorbs, [`crate::hydro::wall::loss_fraction`]) in the JSON.
fn add_wall_fields(v: &mut serde_json::Value, h: &super::args::HydroStateArgs, s: &AnnularState) {
    add_wall_group(v, h, s.params());
    if let (Some(_), Some(o)) = (h.wall.mu_wall, v.as_object_mut()) {
        o.insert(
            "wall_loss_fraction".into(),
            crate::hydro::wall::loss_fraction(s).into(),
        );
    }
}

/// With `--mu-wall`: `mu_wall`, `r_int` and the loss group
/// `wall_loss_group` (β_w) in the JSON.
pub(super) fn add_wall_group(
    v: &mut serde_json::Value,
    h: &super::args::HydroStateArgs,
    p: &HydroParams,
) {
    if let (Some(mw), Some(o)) = (h.wall.mu_wall, v.as_object_mut()) {
        o.insert("mu_wall".into(), mw.into());
        o.insert("r_int".into(), h.wall.r_int.into());
        o.insert("wall_loss_group".into(), p.wall_loss().into());
    }
}

/// `, μ_w = …, R = … d, β_w = …` for a human-readable line, or nothing.
pub(super) fn wall_suffix(h: &super::args::HydroStateArgs, p: &HydroParams) -> String {
    h.wall.mu_wall.map_or(String::new(), |mw| {
        format!(
            ", μ_w = {mw}, R = {} d, β_w = {:.6e}",
            h.wall.r_int.unwrap_or(f64::NAN),
            p.wall_loss()
        )
    })
}

/// The human-readable line of the inelastic wall, if there is one.
fn wall_line(h: &super::args::HydroStateArgs, s: &AnnularState) -> Option<String> {
    let mw = h.wall.mu_wall?;
    Some(format!(
        "inelastic wall μ_w = {mw}, R = {} d: β_w = {:.6e}, the wall absorbs {:.4} % of the energy injected at the thermal wall",
        h.wall.r_int.unwrap_or(f64::NAN),
        s.params().wall_loss(),
        100.0 * crate::hydro::wall::loss_fraction(s)
    ))
}

/// `validate hydro annular --wall-bc jump`: the same density profile, the
/// pressure and wall temperature of the Knudsen-layer jump condition.
fn run_annular_jump(a: &AnnularArgs) -> Result<u8, Error> {
    use crate::hydro::model;
    if a.profile_csv.is_some() {
        return Err(InvalidParameter::new(
            "--profile-csv",
            "with --wall-bc jump",
            "--profile-csv with --wall-bc ideal (the density profile is the same)",
        )
        .into());
    }
    let t = Instant::now();
    let r_unit = jump_r_unit(&a.state.hydro)?;
    let p = a.state.hydro.params(true)?;
    let f = match (a.z_omega, a.f) {
        (Some(z), None) => annular::solve_from_z_elastic(&p, z, a.state.rtol)?.f(),
        (None, Some(f)) => f,
        _ => {
            return Err(InvalidParameter::new(
                "--z-omega/--f",
                "both or neither",
                "exactly one of --z-omega, --f",
            )
            .into());
        }
    };
    let s = model::solve_jump_from_f(&p, f, r_unit, a.state.rtol)?;
    let seconds = t.elapsed().as_secs_f64();
    let st = &s.state;
    if a.state.json {
        print_json(serde_json::json!({
            "omega": st.params().omega(), "lambda": st.params().lambda(), "setting": st.params().setting().name(),
            "f": st.f(), "z_omega": st.z_elastic(), "z_thermal": st.z_thermal(), "pressure": s.pressure,
            "wall_bc": "jump", "r_int": r_unit, "pressure_ideal": s.pressure_ideal, "t_gas_wall": s.t_gas_wall,
            "t_jump": s.t_jump, "jump_length": s.jump_length, "mean_free_path": s.mean_free_path, "zeta": s.zeta,
            "rtol": a.state.rtol, "seconds": seconds,
        }));
    } else {
        println!(
            "annular state ({} setting, Ω = {}, Λ = {}, R = {r_unit} d, temperature-jump wall): f = {:.12}, z_Ω = {:.12}, z_thermal = {:.12}, P = {:.12e} (ideal wall {:.12e}), T_gas(wall) = {:.6} T_w, jump length ξ = {:.4} d (ℓ = {:.4} d, ζ = {:.4}) ({:.3} ms)",
            st.params().setting().name(),
            st.params().omega(),
            st.params().lambda(),
            st.f(),
            st.z_elastic(),
            st.z_thermal(),
            s.pressure,
            s.pressure_ideal,
            s.t_gas_wall,
            s.jump_length,
            s.mean_free_path,
            s.zeta,
            seconds * 1e3
        );
    }
    Ok(0)
}

/// The result of `borders`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BordersReport {
    /// `(f1, f2)` or `None`.
    pub spinodal_f: Option<(f64, f64)>,
    /// `(f_min, f_max)` of mode k or `None`.
    pub marginal_f: Option<(f64, f64)>,
    /// k_max over f.
    pub kmax: f64,
    /// f at k_max.
    pub kmax_f: f64,
}

/// Spinodal borders, marginal interval of mode `k` and k_max, with the
/// thermal-wall condition `end`.
///
/// # Errors
/// As [`stability::spinodal_with`] and [`stability::stability_borders_with`].
pub fn borders(
    p: &HydroParams,
    k: f64,
    rtol: f64,
    end: stability::ThermalEnd,
) -> Result<BordersReport, HydroError> {
    InvalidParameter::check_gt("--k", k, 0.0, "K > 0 (finite)")?;
    let sp = stability::spinodal_with(p, rtol, end)?;
    let st = stability::stability_borders_with(p, k, rtol, end)?;
    Ok(BordersReport {
        spinodal_f: sp,
        marginal_f: st.interval,
        kmax: st.kmax.k,
        kmax_f: st.kmax.f,
    })
}

fn pair(x: Option<(f64, f64)>) -> serde_json::Value {
    match x {
        Some((a, b)) => serde_json::json!([a, b]),
        None => serde_json::json!([]),
    }
}

/// The thermal end of `--wall-bc` (`jump` needs `--r-int`), and the
/// parameters (with `--r-int` used by the jump when there is no `--mu-wall`).
fn thermal_end(
    wall_bc: &str,
    h: &super::args::HydroStateArgs,
) -> Result<(HydroParams, stability::ThermalEnd), Error> {
    use crate::hydro::model::WallBc;
    match WallBc::parse("--wall-bc", wall_bc)? {
        WallBc::Ideal => Ok((h.params(false)?, stability::ThermalEnd::Ideal)),
        WallBc::Jump => {
            let r_unit = jump_r_unit(h)?;
            Ok((h.params(true)?, stability::ThermalEnd::Jump { r_unit }))
        }
    }
}

/// `--r-int` of `--wall-bc jump`: required, finite and positive.
fn jump_r_unit(h: &super::args::HydroStateArgs) -> Result<f64, Error> {
    let Some(r_unit) = h.wall.r_int else {
        return Err(InvalidParameter::new(
            "--r-int",
            "missing",
            "R > 0 disk diameters (required by --wall-bc jump)",
        )
        .into());
    };
    InvalidParameter::check_gt("--r-int", r_unit, 0.0, "R > 0 disk diameters (finite)")?;
    Ok(r_unit)
}

fn run_borders(a: &BordersArgs) -> Result<u8, Error> {
    let (p, end) = thermal_end(&a.wall_bc, &a.state.hydro)?;
    let t = Instant::now();
    let b = borders(&p, a.k, a.state.rtol, end)?;
    let seconds = t.elapsed().as_secs_f64();
    let jump = match end {
        stability::ThermalEnd::Jump { r_unit } => Some(r_unit),
        stability::ThermalEnd::Ideal => None,
    };
    if a.state.json {
        let mut v = serde_json::json!({
            "omega": p.omega(), "lambda": p.lambda(), "setting": p.setting().name(), "k": a.k,
            "spinodal_f": pair(b.spinodal_f), "marginal_f": pair(b.marginal_f),
            "kmax": b.kmax, "kmax_f": b.kmax_f, "rtol": a.state.rtol, "seconds": seconds,
        });
        add_wall_group(&mut v, &a.state.hydro, &p);
        if let (Some(r_unit), Some(o)) = (jump, v.as_object_mut()) {
            o.insert("wall_bc".into(), "jump".into());
            o.insert("r_int".into(), r_unit.into());
        }
        print_json(v);
    } else {
        let show = |x: Option<(f64, f64)>| match x {
            Some((a, b)) => format!("({a:.10}, {b:.10})"),
            None => "none".to_string(),
        };
        println!(
            "borders ({} setting, Ω = {}, Λ = {}{}{}): spinodal f ∈ {}, marginal (k = {}) f ∈ {}, k_max = {:.6} at f ≈ {:.6} ({:.3} ms)",
            p.setting().name(),
            p.omega(),
            p.lambda(),
            wall_suffix(&a.state.hydro, &p),
            jump.map_or(String::new(), |r| format!(
                ", temperature-jump wall, R = {r} d"
            )),
            show(b.spinodal_f),
            a.k,
            show(b.marginal_f),
            b.kmax,
            b.kmax_f,
            seconds * 1e3
        );
    }
    Ok(0)
}

fn run_critical(a: &CriticalArgs) -> Result<u8, Error> {
    // Λ = 1 stands for the family: critical_point_of varies it.
    let state = super::args::HydroStateArgs {
        omega: a.omega,
        lambda: 1.0,
        swapped: a.swapped,
        wall: a.wall,
    };
    let template = state.params(false)?;
    let t = Instant::now();
    let c = critical_point_of(&template, a.rtol)?;
    let seconds = t.elapsed().as_secs_f64();
    if a.json {
        let mut v = serde_json::json!({
            "omega": c.omega, "setting": setting(a.swapped).name(), "lambda_c": c.lambda_c, "f_c": c.f_c,
            "p_c": c.p_c, "z_omega_c": c.z_elastic_c, "rtol": a.rtol, "seconds": seconds,
        });
        add_wall_group(&mut v, &state, &template);
        print_json(v);
    } else {
        println!(
            "critical point ({} setting, Ω = {}{}): Λ_c = {:.10}, f_c = {:.10}, P_c = {:.10e}, z_Ω,c = {:.8} ({:.1} ms)",
            setting(a.swapped).name(),
            c.omega,
            wall_suffix(&state, &template),
            c.lambda_c,
            c.f_c,
            c.p_c,
            c.z_elastic_c,
            seconds * 1e3
        );
    }
    Ok(0)
}

fn run_curves(a: &CurvesArgs) -> Result<u8, Error> {
    let p = a.state.params()?;
    let rtol = a.state.rtol;
    if a.points > MAX_CURVE_POINTS {
        return Err(InvalidParameter::new(
            "--points",
            a.points,
            format!("2 ≤ points ≤ {MAX_CURVE_POINTS}"),
        )
        .into());
    }
    let summary = a
        .state
        .json
        .then_some("--json (the summary on standard output)");
    check_outputs(summary, &[("--csv", Some(&a.csv))])?;
    let t = Instant::now();
    let curve = pressure_curve(&p, a.points, rtol)?;
    let mut ks = Vec::with_capacity(curve.len());
    for c in &curve {
        let s = annular::solve_from_z_elastic(&p, c.z_elastic, rtol)?;
        ks.push(stability::marginal_k(&s, rtol)?);
    }
    let seconds = t.elapsed().as_secs_f64();
    let path = &a.csv;
    let num = crate::table::num;
    let rows: Vec<Vec<String>> = curve
        .iter()
        .zip(&ks)
        .map(|(c, k)| {
            vec![
                num(Some(c.z_elastic)),
                num(Some(c.f)),
                num(Some(c.pressure)),
                num(*k),
            ]
        })
        .collect();
    let mut meta = csv_meta("hydro curves");
    meta.push(params_meta(&p));
    meta.push((
        "table",
        "pressure curve P(f) of the annular states and their marginal k (empty: stable for every k)".into(),
    ));
    meta.push(("units", HYDRO_UNITS.into()));
    write_rows(
        path,
        &meta,
        &["z_omega [1]", "f [1]", "pressure [n_c T_0]", "k [1]"],
        &rows,
    )?;
    if a.state.json {
        print_json({
            let mut v = serde_json::json!({"csv": path.display().to_string(), "points": curve.len(), "seconds": seconds});
            add_wall_group(&mut v, &a.state.hydro, &p);
            v
        });
    } else {
        wrote_line(
            path,
            &format!(
                "wrote {} states to {} ({:.3} s{})",
                curve.len(),
                path.display(),
                seconds,
                wall_suffix(&a.state.hydro, &p)
            ),
        );
    }
    Ok(0)
}

fn run_work_precision(a: &WorkPrecisionArgs) -> Result<u8, Error> {
    InvalidParameter::check_in(
        "--rtol-min",
        a.rtol_min,
        1e-13,
        1e-3,
        "1e-13 ≤ rtol-min ≤ 1e-3",
    )?;
    let mut opts = WorkPrecisionOptions {
        stability: !a.no_stability,
        critical: !a.no_critical,
        ..Default::default()
    };
    opts.rtols.retain(|&r| r >= a.rtol_min * (1.0 - 1e-9));
    check_outputs(Some(RESULT_ON_STDOUT), &[("--csv", Some(&a.csv))])?;
    let rows = table(&opts)?;
    let path = &a.csv;
    // The file first, the table on standard output even if it failed.
    let num = |x: f64| crate::table::num(Some(x));
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.quantity.clone(),
                num(r.rtol),
                num(r.value),
                num(r.reference),
                r.reference_kind.clone(),
                num(r.rel_error),
                num(r.seconds),
                r.note.clone(),
            ]
        })
        .collect();
    let mut meta = csv_meta("hydro work-precision");
    meta.push((
        "units",
        "value and reference are hydrostatic quantities in the paper's scaling (f, k, Lambda, pressure p/(n_c T_0)): pure numbers".into(),
    ));
    let written = write_rows(
        path,
        &meta,
        &[
            "quantity",
            "rtol [1]",
            "value [1]",
            "reference [1]",
            "reference_kind",
            "rel_error [1]",
            "seconds [s]",
            "note",
        ],
        &table,
    );
    println!(
        "{:<26} {:>8} {:>22} {:>10} {:>10} note",
        "quantity", "rtol", "value", "rel_error", "seconds"
    );
    for r in &rows {
        println!(
            "{:<26} {:>8.0e} {:>22.15e} {:>10.2e} {:>10.4} {}",
            r.quantity, r.rtol, r.value, r.rel_error, r.seconds, r.note
        );
    }
    written?;
    Ok(0)
}

/// Best-of-`n` wall time of `f`, seconds.
fn best_of<T>(
    n: usize,
    mut f: impl FnMut() -> Result<T, HydroError>,
) -> Result<(f64, T), HydroError> {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..n {
        let t = Instant::now();
        let v = f()?;
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(v);
    }
    Ok((best, out.expect("n ≥ 1")))
}

/// The file `validate bench hydro` writes into `--out-dir`.
pub const BENCH_HYDRO_JSON: &str = "bench-hydro.json";

/// Target of the 2-D benchmark (issue 6): one branch from its bifurcation
/// point to its fold on an 80 × 64 grid, wall seconds.
pub const BRANCH2D_TARGET_SECONDS: f64 = 2.0;

/// CPU time (user + system) of this process so far, from `/proc/self/stat`
/// (Linux, `USER_HZ` = 100 ticks per second); `None` where unavailable.
fn process_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/stat").ok()?;
    // fields after the parenthesised command name; utime, stime are fields 14, 15
    let rest = &text[text.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// `validate bench hydro`: one annular solve, one `borders` call and one
/// `critical` call at Λ = 1e4, Ω = 1.5 (main), relative accuracy 1e-8, and
/// one 2-D branch (Ω = 4, Λ = 81.09, dense border, 80 × 64, bifurcation to
/// fold, target [`BRANCH2D_TARGET_SECONDS`]), best of several repetitions,
/// then the growth-rate rows of [`super::growth::bench`] (issue 16);
/// writes `bench-hydro.json` into `out_dir`.
///
/// # Errors
/// Solver failure or i/o.
pub fn bench(out_dir: Option<&Path>) -> Result<u8, Error> {
    let p = HydroParams::new(1.5, 1e4, WallSetting::Main)?;
    let rtol = 1e-8;
    let (t_annular, s) = best_of(20, || annular::solve_from_z_elastic(&p, 2.0, rtol))?;
    let (t_borders, b) = best_of(5, || borders(&p, 1.0, rtol, stability::ThermalEnd::Ideal))?;
    let (t_critical, c) = best_of(3, || critical_point(1.5, WallSetting::Main, rtol))?;
    // Issue 6: one 2-D branch from its bifurcation point to its fold, 80 × 64.
    let p2 = HydroParams::new(4.0, 81.09, WallSetting::Main)?;
    let opt2 = BranchOptions::new(80, 64)?.stopping_at_fold(true);
    let cpu0 = process_cpu_seconds();
    let (t_branch, br) = best_of(3, || follow_branch(&p2, BorderSide::High, &opt2))?;
    let cpu_branch = match (cpu0, process_cpu_seconds()) {
        (Some(a), Some(b)) => Some((b - a) / 3.0),
        _ => None,
    };
    let fold_f = br.folds.first().map(|f| f.f);
    let growth = super::growth::bench()?;
    let rows = [
        ("annular", t_annular, f64::NAN),
        ("borders", t_borders, 0.050),
        ("critical", t_critical, 0.500),
        ("branch2d", t_branch, BRANCH2D_TARGET_SECONDS),
    ];
    println!(
        "bench hydro (release build expected; Λ = 1e4, Ω = 1.5, main, rtol = 1e-8, best of n)"
    );
    println!(
        "{:<10} {:>12} {:>12} {:>6}",
        "call", "ms", "target ms", "met"
    );
    for (name, t, target) in rows {
        let (tg, met) = if target.is_nan() {
            ("-".to_string(), "-")
        } else {
            (
                format!("{:.0}", target * 1e3),
                if t < target { "yes" } else { "NO" },
            )
        };
        println!("{:<10} {:>12.3} {:>12} {:>6}", name, t * 1e3, tg, met);
    }
    println!(
        "annular f = {:.10}; spinodal {:?}; marginal {:?}; k_max = {:.6}; Λ_c = {:.8}, f_c = {:.8}",
        s.f(),
        b.spinodal_f,
        b.marginal_f,
        b.kmax,
        c.lambda_c,
        c.f_c
    );
    println!(
        "branch2d: Ω = 4, Λ = 81.09, main, high border, 80×64 grid, bifurcation f = {:.8} to fold f = {}: {} states, {} numeric LU factorisations ({:.3} s of the last run), mean CPU time {} s per run",
        br.bifurcation.f,
        fold_f.map_or("none".to_string(), |f| format!("{f:.10}")),
        br.points.len(),
        br.factorizations,
        br.factor_seconds,
        cpu_branch.map_or("n/a".to_string(), |c| format!("{c:.3}"))
    );
    if let Some(dir) = out_dir {
        let path = dir.join(BENCH_HYDRO_JSON);
        let v = serde_json::json!({
            "case": {"omega": 1.5, "lambda": 1e4, "setting": "main", "rtol": rtol},
            "release": !cfg!(debug_assertions),
            "annular_seconds": t_annular,
            "borders_seconds": t_borders, "borders_target_seconds": 0.050,
            "critical_seconds": t_critical, "critical_target_seconds": 0.500,
            "branch2d": {"omega": 4.0, "lambda": 81.09, "setting": "main", "border": "high", "nr": 80, "ntheta": 64,
                         "seconds": t_branch, "target_seconds": BRANCH2D_TARGET_SECONDS, "met": t_branch < BRANCH2D_TARGET_SECONDS,
                         "cpu_seconds": cpu_branch, "bifurcation_f": br.bifurcation.f, "fold_f": fold_f,
                         "states": br.points.len(), "factorizations": br.factorizations, "factor_seconds": br.factor_seconds},
            "growth": growth,
            "results": {"f": s.f(), "spinodal_f": pair(b.spinodal_f), "marginal_f": pair(b.marginal_f),
                         "kmax": b.kmax, "lambda_c": c.lambda_c, "f_c": c.f_c, "p_c": c.p_c},
        });
        crate::io::write_atomic(
            &path,
            (serde_json::to_string_pretty(&v).expect("json") + "\n").as_bytes(),
        )
        .map_err(io_err(&path))?;
    }
    Ok(0)
}
