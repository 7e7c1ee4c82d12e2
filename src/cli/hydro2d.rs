//! `validate hydro branch` (and its arguments): the k = 1 branch from a
//! marginal point, as JSON, a line of text, and optionally CSV.
//!
//! | flags | JSON fields |
//! |---|---|
//! | `--omega W --lambda L [--swapped] --border low\|high [--nr N] [--ntheta M] [--ds0 S] [--ds-max S] [--max-steps K] [--a1sq-max A] [--stop-at-fold] [--csv FILE]` | `bifurcation_f`, `criticality`, `fold_f` (null if none), `fold_a1sq`, `end`, `branch` (`[{f, a1sq, z_thermal}]`), `seconds`; also `bifurcation_seconds`, `factorizations` (numeric LUs), `factor_seconds` |
//!
//! Bad input exits with code 2 and one line naming the parameter and its
//! range; a branch that cannot be computed exits with code 1.
use crate::Error;
use crate::hydro::HydroParams;
use crate::hydro2d::{BorderSide, Branch, BranchOptions, follow_branch};
use std::path::PathBuf;

/// `--border`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BorderSideArg {
    /// The lower marginal point f_min.
    Low,
    /// The upper marginal point f_max.
    High,
}

/// Arguments of `validate hydro branch`.
#[derive(Debug, Clone, clap::Args)]
pub struct BranchArgs {
    /// Ω, Λ and the wall setting.
    #[command(flatten)]
    pub hydro: super::args::HydroStateArgs,
    /// Which k = 1 marginal point to start from.
    #[arg(long, value_enum)]
    pub border: BorderSideArg,
    /// Radial intervals (4 … 2048, with nr × ntheta ≤ 512²).
    #[arg(long, default_value_t = 40)]
    pub nr: usize,
    /// Angular intervals on [0, π] (4 … 2048, with nr × ntheta ≤ 512²).
    #[arg(long, default_value_t = 32)]
    pub ntheta: usize,
    /// Largest number of continuation steps.
    #[arg(long, default_value_t = 300)]
    pub max_steps: usize,
    /// Stop when A1²/a0² exceeds this (1e-8 … 4).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub a1sq_max: f64,
    /// First arclength step (RMS change of Z).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub ds0: f64,
    /// Largest arclength step (RMS change of Z).
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub ds_max: f64,
    /// Stop after the first fold.
    #[arg(long)]
    pub stop_at_fold: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the branch `f [1],a1sq [1],z_thermal [1],z_min [1],s [1]` here
    /// (the crate's CSV dialect; provenance in the `FILE.json` sidecar).
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

impl BranchArgs {
    /// The parameters and options.
    ///
    /// # Errors
    /// Bad input ([`Error::exit_code`] 2).
    pub fn setup(&self) -> Result<(HydroParams, BorderSide, BranchOptions), Error> {
        let p = self.hydro.params(false)?;
        let border = match self.border {
            BorderSideArg::Low => BorderSide::Low,
            BorderSideArg::High => BorderSide::High,
        };
        let opt = {
            check_grid_cells(self.nr, self.ntheta)?;
            BranchOptions::new(self.nr, self.ntheta)?
        }
        .with_steps(self.ds0, self.ds_max)?
        .with_max_steps(self.max_steps)?
        .with_a1sq_max(self.a1sq_max)?
        .stopping_at_fold(self.stop_at_fold);
        Ok((p, border, opt))
    }
}

/// The JSON object of a branch (fields as in the module docs, plus context).
pub fn branch_json(p: &HydroParams, b: &Branch, opt: &BranchOptions) -> serde_json::Value {
    let fold = b.folds.first();
    serde_json::json!({
        "omega": p.omega(), "lambda": p.lambda(), "setting": p.setting().name(),
        "border": b.bifurcation.border.name(), "nr": opt.nr(), "ntheta": opt.nt(),
        "bifurcation_f": b.bifurcation.f,
        "marginal_f_continuous": b.bifurcation.f_continuous,
        "criticality": b.criticality.name(),
        "fold_f": fold.map(|f| f.f),
        "fold_a1sq": fold.map(|f| f.a1sq),
        "folds": b.folds,
        "end": b.end.describe(),
        "branch": b.points.iter().map(|q| serde_json::json!({"f": q.f, "a1sq": q.a1sq, "z_thermal": q.z_thermal})).collect::<Vec<_>>(),
        "seconds": b.seconds,
        "bifurcation_seconds": b.bifurcation_seconds,
        "factorizations": b.factorizations,
        "factor_seconds": b.factor_seconds,
    })
}

/// Run `validate hydro branch`.
///
/// # Errors
/// Bad input (exit 2), solver failure or i/o (exit 1).
pub fn run_branch(a: &BranchArgs) -> Result<u8, Error> {
    let (p, border, opt) = a.setup()?;
    super::hydro::check_outputs(
        Some(super::hydro::RESULT_ON_STDOUT),
        &[("--csv", a.csv.as_deref())],
    )?;
    let b = follow_branch(&p, border, &opt)?;
    // The file first, the result on standard output even if it failed.
    let mut written = Ok(());
    if let Some(path) = &a.csv {
        let num = |x: f64| crate::table::num(Some(x));
        let rows: Vec<Vec<String>> = b
            .points
            .iter()
            .map(|q| {
                vec![
                    num(q.f),
                    num(q.a1sq),
                    num(q.z_thermal),
                    num(q.z_min),
                    num(q.s),
                ]
            })
            .collect();
        let mut meta = super::hydro::csv_meta("hydro branch");
        meta.push(super::hydro::params_meta(&p));
        meta.push((
            "table",
            format!(
                "2-D hydrostatic branch from the k = 1 bifurcation ({} border, {} x {} grid): a1sq = A_1^2/a_0^2, z = n_c/n, s = pseudo-arclength",
                b.bifurcation.border.name(),
                opt.nr(),
                opt.nt()
            ),
        ));
        written = super::hydro::write_rows(
            path,
            &meta,
            &["f [1]", "a1sq [1]", "z_thermal [1]", "z_min [1]", "s [1]"],
            &rows,
        );
    }
    if a.json {
        let mut v = branch_json(&p, &b, &opt);
        super::hydro::add_wall_group(&mut v, &a.hydro, &p);
        println!("{v}");
    } else {
        let fold = match b.folds.first() {
            Some(f) => format!("fold at f = {:.8} (A1²/a0² = {:.5})", f.f, f.a1sq),
            None => "no fold".to_string(),
        };
        println!(
            "k = 1 branch ({} setting, Ω = {}, Λ = {}{}, {} border, {}×{} grid): bifurcation f = {:.8} (continuous {:.8}), {}, {}; {} states, end: {} ({:.3} s; bifurcation point {:.3} s; {} LU factorisations)",
            p.setting().name(),
            p.omega(),
            p.lambda(),
            super::hydro::wall_suffix(&a.hydro, &p),
            border.name(),
            opt.nr(),
            opt.nt(),
            b.bifurcation.f,
            b.bifurcation.f_continuous,
            b.criticality.name(),
            fold,
            b.points.len(),
            b.end.describe(),
            b.seconds,
            b.bifurcation_seconds,
            b.factorizations
        );
    }
    written?;
    Ok(0)
}

/// Arguments of `validate hydro binodal`.
#[derive(Debug, Clone, clap::Args)]
pub struct BinodalArgs {
    /// Inelastic loss parameter Λ (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub lambda: f64,
    /// First Ω (> 1).
    #[arg(long, allow_negative_numbers = true)]
    pub omega_from: f64,
    /// Last Ω (≥ first).
    #[arg(long, allow_negative_numbers = true)]
    pub omega_to: f64,
    /// Number of Ω values (1 … 1000, uniform).
    #[arg(long, default_value_t = 5)]
    pub points: usize,
    /// Swapped setting.
    #[arg(long)]
    pub swapped: bool,
    /// The inelastic non-thermal wall, if any (β_w the same at every Ω).
    #[command(flatten)]
    pub wall: super::args::WallLossArgs,
    /// Radial intervals.
    #[arg(long, default_value_t = 40)]
    pub nr: usize,
    /// Angular intervals on [0, π].
    #[arg(long, default_value_t = 32)]
    pub ntheta: usize,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write `omega [1],marginal_low [1],marginal_high [1],spinodal_low [1],
    /// spinodal_high [1],binodal_low [1],binodal_high [1],criticality_low,
    /// criticality_high` here (the crate's CSV dialect; provenance in the
    /// `FILE.json` sidecar).
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// Run `validate hydro binodal`: per Ω the marginal (k = 1), spinodal and
/// binodal borders (the fold where subcritical, the marginal point where
/// supercritical); empty where mode k = 1 is stable.
///
/// # Errors
/// Bad input (exit 2), solver failure or i/o (exit 1).
pub fn run_binodal(a: &BinodalArgs) -> Result<u8, Error> {
    use crate::InvalidParameter;
    let setting = super::args::setting(a.swapped);
    let state = |omega: f64| super::args::HydroStateArgs {
        omega,
        lambda: a.lambda,
        swapped: a.swapped,
        wall: a.wall,
    };
    let first = state(a.omega_from).params(false)?;
    InvalidParameter::check_in(
        "--omega-to",
        a.omega_to,
        a.omega_from,
        1e6,
        "omega_from ≤ omega_to",
    )?;
    if !(1..=1000).contains(&a.points) {
        return Err(InvalidParameter::new("--points", a.points, "1 ≤ N ≤ 1000").into());
    }
    check_grid_cells(a.nr, a.ntheta)?;
    super::hydro::check_outputs(
        Some(super::hydro::RESULT_ON_STDOUT),
        &[("--csv", a.csv.as_deref())],
    )?;
    let opt = BranchOptions::new(a.nr, a.ntheta)?;
    let t = std::time::Instant::now();
    let mut rows = Vec::new();
    for k in 0..a.points {
        let om = if a.points == 1 {
            a.omega_from
        } else {
            a.omega_from + (a.omega_to - a.omega_from) * k as f64 / (a.points - 1) as f64
        };
        let p = state(om).params(false)?;
        rows.push(crate::hydro2d::binodal_point(&p, &opt)?);
    }
    let seconds = t.elapsed().as_secs_f64();
    let pair =
        |x: Option<(f64, f64)>| x.map_or(serde_json::json!([]), |(u, v)| serde_json::json!([u, v]));
    let border = |s: &Option<crate::hydro2d::BinodalSide>| s.as_ref().and_then(|s| s.border_f);
    let crit =
        |s: &Option<crate::hydro2d::BinodalSide>| s.as_ref().map_or("", |s| s.criticality.name());
    // The file first, the result on standard output even if it failed.
    let mut written = Ok(());
    if let Some(path) = &a.csv {
        let o = crate::table::num;
        let table: Vec<Vec<String>> = rows
            .iter()
            .map(|r| {
                vec![
                    o(Some(r.omega)),
                    o(r.marginal_f.map(|m| m.0)),
                    o(r.marginal_f.map(|m| m.1)),
                    o(r.spinodal_f.map(|m| m.0)),
                    o(r.spinodal_f.map(|m| m.1)),
                    o(border(&r.low)),
                    o(border(&r.high)),
                    crit(&r.low).to_string(),
                    crit(&r.high).to_string(),
                ]
            })
            .collect();
        let mut meta = super::hydro::csv_meta("hydro binodal");
        meta.push((
            "table",
            format!(
                "per Omega: k = 1 marginal, spinodal and 2-D hydrostatic binodal borders (f; empty: none), {} x {} grid",
                a.nr, a.ntheta
            ),
        ));
        written = super::hydro::write_rows(
            path,
            &meta,
            &[
                "omega [1]",
                "marginal_low [1]",
                "marginal_high [1]",
                "spinodal_low [1]",
                "spinodal_high [1]",
                "binodal_low [1]",
                "binodal_high [1]",
                "criticality_low",
                "criticality_high",
            ],
            &table,
        );
    }
    if a.json {
        let list: Vec<_> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "omega": r.omega, "marginal_f": pair(r.marginal_f), "spinodal_f": pair(r.spinodal_f),
                    "binodal_f": [border(&r.low), border(&r.high)], "low": r.low, "high": r.high,
                })
            })
            .collect();
        let mut v = serde_json::json!({"lambda": a.lambda, "setting": setting.name(), "nr": opt.nr(), "ntheta": opt.nt(), "points": list, "seconds": seconds});
        super::hydro::add_wall_group(&mut v, &state(a.omega_from), &first);
        println!("{v}");
    } else {
        let wall = super::hydro::wall_suffix(&state(a.omega_from), &first);
        for r in &rows {
            println!(
                "Ω = {:.4}{wall}: marginal {}, spinodal {}, binodal [{:?} ({}), {:?} ({})]",
                r.omega,
                pair(r.marginal_f),
                pair(r.spinodal_f),
                border(&r.low),
                crit(&r.low),
                border(&r.high),
                crit(&r.high)
            );
        }
        println!("({seconds:.3} s)");
    }
    written?;
    Ok(0)
}

/// Arguments of `validate hydro field`: the branch as `branch`, then a
/// picture of its most asymmetric state.
#[derive(Debug, Clone, clap::Args)]
pub struct FieldArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub branch: BranchArgs,
    /// Output SVG file.
    #[arg(long)]
    pub svg: PathBuf,
}

/// Run `validate hydro field`: the density `n/n_c = 1/Z` of the branch's state
/// of largest A₁²/a₀² on the full annulus (mirror image for θ < 0), grey
/// scale from white (dilute) to black (densest), as SVG.
///
/// # Errors
/// Bad input (exit 2), solver failure or i/o (exit 1).
pub fn run_field(a: &FieldArgs) -> Result<u8, Error> {
    let (p, border, opt) = a.branch.setup()?;
    if a.branch.csv.is_some() || a.branch.json {
        return Err(crate::InvalidParameter::new(
            "--csv/--json",
            "given",
            "neither with hydro field (it writes the --svg picture only; hydro branch writes the branch)",
        )
        .into());
    }
    super::hydro::check_outputs(None, &[("--svg", Some(&a.svg))])?;
    let b = follow_branch(&p, border, &opt)?;
    let grid = crate::hydro2d::Grid::new(&p, opt.nr(), opt.nt())?;
    let z = grid.nodes(&b.widest_x);
    let w = grid.nt() + 1;
    let draw_err = |e: String| Error::Io {
        path: a.svg.display().to_string(),
        source: std::io::Error::other(e),
    };
    let title = format!(
        "Density n/n_c = 1/Z, Ω = {}, Λ = {}, {} setting, f = {:.5}, A1²/a0² = {:.4}",
        p.omega(),
        p.lambda(),
        p.setting().name(),
        grid.f_of(&b.widest_x),
        grid.a1sq(&b.widest_x)
    );
    let h = (p.omega() - 1.0) / grid.nr() as f64;
    let dth = std::f64::consts::PI / grid.nt() as f64;
    let mut cells = Vec::new();
    for i in 0..=grid.nr() {
        let r0 = (grid.radius(i) - 0.5 * h).max(1.0);
        let r1 = (grid.radius(i) + 0.5 * h).min(p.omega());
        for j in 0..=grid.nt() {
            let t0 = (grid.angle(j) - 0.5 * dth).max(0.0);
            let t1 = (grid.angle(j) + 0.5 * dth).min(std::f64::consts::PI);
            cells.push((r0, r1, t0, t1, 1.0 / z[i * w + j]));
        }
    }
    let svg = crate::plot::field::annulus_field_svg(&title, "n/n_c = 1/Z [1]", p.omega(), &cells)
        .map_err(draw_err)?;
    crate::io::write_atomic(&a.svg, svg.as_bytes()).map_err(|e| draw_err(e.to_string()))?;
    super::hydro::wrote_line(
        &a.svg,
        &format!(
            "wrote {} (state of largest A1²/a0² on the {} border branch)",
            a.svg.display(),
            border.name()
        ),
    );
    Ok(0)
}

/// Most grid cells `--nr` × `--ntheta` of a 2-D solve: the sparse LU's
/// memory and time grow faster than the cell count (measured on one
/// core: 64² 26 MB / 0.6 s, 128² 0.11 GB / 2.7 s, 256² 0.61 GB / 15 s per
/// step), so 512² takes about 3 GB and over a minute per step; beyond
/// it the factorisation runs out of memory.
pub const MAX_GRID_CELLS: usize = 512 * 512;

/// Refuse `nr × ntheta` above [`MAX_GRID_CELLS`], naming both flags.
///
/// # Errors
/// [`Error::Invalid`] naming `--nr`/`--ntheta`.
fn check_grid_cells(nr: usize, nt: usize) -> Result<(), Error> {
    match nr.checked_mul(nt) {
        Some(c) if c <= MAX_GRID_CELLS => Ok(()),
        _ => Err(crate::InvalidParameter::new(
            "--nr/--ntheta",
            format!("{nr} × {nt}"),
            format!(
                "{lo} ≤ nr, ntheta ≤ {hi} with nr × ntheta ≤ {MAX_GRID_CELLS} (512²: the sparse LU needs about 3 GB there and grows faster than the cells)",
                lo = crate::hydro2d::grid::NR_MIN,
                hi = crate::hydro2d::grid::N_MAX
            ),
        )
        .into()),
    }
}
