//! The paper's hydrostatic figures (2, 3, 4, 9) as SVG + CSV.
//!
//! Each figure is computed into [`Plot`]s (the harness's plot type, drawn
//! by [`crate::harness::plot::write_svg`]) and written as `figN.svg` with
//! `figN.csv` beside it (long format `series,style,x,y,error`: one row per point of
//! every curve, so that a reader can re-plot it).
//!
//! | figure | content |
//! |---|---|
//! | 2 | k(f) at Ω = 1.5 for Λ = 1e4, 5e4, 1e5 (unstable below the curve); inset `fig2_inset`: k_max against Λ^½ with the least-squares line a + b Λ^½ |
//! | 3 | k = 1 marginal curves on the [Λ, f(Ω²−1)/2] plane at Ω = 1.5, 3, 5; inset `fig3_inset`: Ω = 3 with the spinodal borders around it |
//! | 4 | P(f) at Ω = 1.5 for Λ = 1.1e3, 1.5e3, 3.5e3, 5e4; the spinodal balloon (f₁, P₁), (f₂, P₂) over Λ; the critical point |
//! | 9 | k = 1 marginal curves of the main and the swapped setting on the [Λ, f(Ω²−1)/2] plane at Ω = 3 (the paper does not state the plane; we use Fig. 3's) |
//!
//! Grid points where a solver fails are left out of the curve and listed
//! in the summary (never silently).
//!
//! # References
//! The paper, Section II, Figs. 2, 3, 4, 9.
use super::SweepError;
use crate::harness::{Plot, Series};
use crate::hydro::annular::{self, HydroParams, WallSetting};
use crate::hydro::{critical, spinodal, stability};
use std::path::Path;

/// Solver accuracy of every figure (relative); the value lives in `tol.rs`.
pub use crate::tol::FIGURE_RTOL;

/// The x label of the Λ axes (the paper's definition, Section II).
const LAMBDA_LABEL: &str = "Λ = (2π/3)(1−μ)(R_int/d)² [1]";

/// The label of an area-fraction axis (f = N/(π n_c R_int² (Ω²−1))).
const AREA_FRACTION: &str = "area fraction f [1]";

/// A curve as its x and y columns.
type Curve = (Vec<f64>, Vec<f64>);

fn series(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, points: bool) -> Series {
    Series {
        label: label.into(),
        x,
        y,
        err: None,
        points,
        colour: None,
    }
}

fn plot(
    name: &str,
    title: &str,
    xl: &str,
    yl: &str,
    log_x: bool,
    log_y: bool,
    s: Vec<Series>,
) -> Plot {
    Plot {
        name: name.into(),
        title: title.into(),
        x_label: xl.into(),
        y_label: yl.into(),
        log_x,
        log_y,
        series: s,
    }
}

fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (a.ln() + (b.ln() - a.ln()) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// Fig. 2 and its inset; `notes` collects numbers and failures.
///
/// # Errors
/// Hydrostatic errors of the k_max fit (a curve point that fails is noted, not fatal).
pub fn fig2(notes: &mut Vec<String>) -> Result<Vec<Plot>, SweepError> {
    let omega = 1.5;
    let mut curves = Vec::new();
    for lambda in [1e4, 5e4, 1e5] {
        let p = HydroParams::new(omega, lambda, WallSetting::Main)?;
        // The curve spans the k → 0 limit, i.e. the spinodal: sample f over
        // the spinodal interval (which contains every unstable f).
        let Some((f1, f2)) = spinodal::spinodal(&p, FIGURE_RTOL)? else {
            notes.push(format!("Fig. 2: Λ = {lambda:e}: no spinodal, no curve"));
            continue;
        };
        let km = stability::kmax(&p, FIGURE_RTOL)?;
        let (mut x, mut y) = (Vec::new(), Vec::new());
        let n = 40;
        for i in 1..n {
            let f = f1 + (f2 - f1) * i as f64 / n as f64;
            match annular::solve_from_f(&p, f, 0.1 * FIGURE_RTOL)
                .and_then(|s| stability::marginal_k(&s, FIGURE_RTOL))
            {
                Ok(Some(k)) => {
                    x.push(f);
                    y.push(k);
                }
                Ok(None) => {}
                Err(e) => notes.push(format!("Fig. 2: Λ = {lambda:e}, f = {f:.5}: {e}")),
            }
        }
        notes.push(format!(
            "Fig. 2: Λ = {lambda:e}: spinodal ({f1:.5}, {f2:.5}), k_max = {:.4} at f = {:.4}",
            km.k, km.f
        ));
        curves.push(series(format!("Λ = {lambda:e}"), x, y, true));
    }
    let main = plot(
        "fig2",
        "Fig. 2: marginal stability k(f), Ω = 1.5 (unstable below each curve)",
        AREA_FRACTION,
        "azimuthal wavenumber k [1]",
        false,
        false,
        curves,
    );
    let lambdas = [1e4, 2e4, 5e4, 1e5, 2e5, 5e5];
    let fit = crate::hydro::scaling::kmax_scaling(omega, WallSetting::Main, &lambdas, FIGURE_RTOL)?;
    let sq: Vec<f64> = fit.points.iter().map(|p| p.0.sqrt()).collect();
    let ks: Vec<f64> = fit.points.iter().map(|p| p.1).collect();
    let line: Vec<f64> = sq.iter().map(|s| fit.a + fit.b * s).collect();
    notes.push(format!(
        "Fig. 2 inset: k_max = a + b Λ^½ with a = {:.4}, b = {:.5} (Λ = 1e4 … 5e5); log-log slope {:.4}",
        fit.a, fit.b, fit.loglog_slope
    ));
    let inset = plot(
        "fig2_inset",
        &format!(
            "Fig. 2 inset: k_max vs Λ^½, Ω = 1.5; fit {:.3} + {:.5} Λ^½",
            fit.a, fit.b
        ),
        "Λ^½ [1]",
        "k_max [1]",
        false,
        false,
        vec![
            series("k_max", sq.clone(), ks, true),
            series(format!("{:.3} + {:.5} Λ^½", fit.a, fit.b), sq, line, false),
        ],
    );
    Ok(vec![main, inset])
}

/// Points of a curve's Λ grid: enough that the fold at its onset and the
/// decades above it are drawn without visible corners.
const CURVE_POINTS: usize = 48;

/// A Λ grid from `start` to `end` (> start) crowded at `start`, where a
/// curve folds back: ln(Λ/start) = u² ln(end/start), u = i/n (i = 1..n).
/// Near a fold f − f* ∝ (Λ − Λ*)^½ ∝ u, so the points fall evenly along
/// the curve there; far from it the spacing is at most 2/n of ln(end/start).
pub fn fold_grid(start: f64, end: f64, n: usize) -> Vec<f64> {
    let l = (end / start).ln();
    (1..=n)
        .map(|i| {
            let u = i as f64 / n as f64;
            start * (u * u * l).exp()
        })
        .collect()
}

/// The k = 1 marginal curve on the [Λ, f(Ω²−1)/2] plane, for Λ up to
/// `end`: a closed line (f_max branch from `end` down to the onset Λ*,
/// where f_min = f_max, then the f_min branch back up), or `None` if
/// never unstable. The onset is found on `coarse` and refined by
/// bisection; the curve is then sampled on a [`fold_grid`] from Λ*.
fn marginal_curve(
    omega: f64,
    setting: WallSetting,
    coarse: &[f64],
    notes: &mut Vec<String>,
    fig: &str,
) -> Result<Option<Curve>, SweepError> {
    let scale = 0.5 * (omega * omega - 1.0);
    let interval = |l: f64, notes: &mut Vec<String>| -> Result<Option<(f64, f64)>, SweepError> {
        let p = HydroParams::new(omega, l, setting)?;
        match stability::marginal_interval(&p, 1.0, FIGURE_RTOL) {
            Ok(v) => Ok(v),
            Err(e) => {
                notes.push(format!(
                    "{fig}: Ω = {omega}, Λ = {l:.4e} ({}): {e}",
                    setting.name()
                ));
                Ok(None)
            }
        }
    };
    let mut first = None;
    for (i, &l) in coarse.iter().enumerate() {
        if interval(l, notes)?.is_some() {
            first = Some(i);
            break;
        }
    }
    let Some(first) = first else {
        return Ok(None);
    };
    let end = *coarse.last().expect("a grid");
    let mut rows = Vec::new();
    let mut start = coarse[first];
    // The onset Λ* (k_max = 1, where f_min = f_max): bisection in ln Λ
    // between the last stable grid Λ and the first unstable.
    if first > 0 {
        let km = |l: f64| -> Result<stability::KMax, SweepError> {
            Ok(stability::kmax(
                &HydroParams::new(omega, l, setting)?,
                FIGURE_RTOL,
            )?)
        };
        let (mut lo, mut hi) = (coarse[first - 1].ln(), coarse[first].ln());
        let mut at = None;
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            match km(mid.exp()) {
                Ok(k) if k.k > 1.0 => {
                    hi = mid;
                    at = Some(k.f);
                }
                Ok(_) => lo = mid,
                Err(e) => {
                    notes.push(format!("{fig}: Ω = {omega} onset bisection: {e}"));
                    break;
                }
            }
        }
        if let Some(f) = at {
            notes.push(format!(
                "{fig}: Ω = {omega} ({}): k = 1 unstable from Λ* = {:.4} (f = {f:.5})",
                setting.name(),
                hi.exp()
            ));
            rows.push((hi.exp(), f * scale, f * scale));
            start = hi.exp();
        }
    }
    for l in fold_grid(start, end, CURVE_POINTS) {
        if let Some((lo, hi)) = interval(l, notes)? {
            rows.push((l, lo * scale, hi * scale));
        }
    }
    // Dense branch from large Λ down to the onset, then the dilute branch up.
    let mut x: Vec<f64> = rows.iter().rev().map(|r| r.0).collect();
    let mut y: Vec<f64> = rows.iter().rev().map(|r| r.2).collect();
    x.extend(rows.iter().skip(1).map(|r| r.0));
    y.extend(rows.iter().skip(1).map(|r| r.1));
    Ok(Some((x, y)))
}

/// The spinodal curve on the same plane at Ω, up to Λ = `end`: the f₂
/// branch from `end` down to the critical point (Λ_c, f_c), then the f₁
/// branch back up; one line, so no segment joins the branches at `end`.
fn spinodal_curve(
    omega: f64,
    end: f64,
    notes: &mut Vec<String>,
) -> Result<(Vec<f64>, Vec<f64>), SweepError> {
    let scale = 0.5 * (omega * omega - 1.0);
    let c = critical::critical_point(omega, WallSetting::Main, FIGURE_RTOL)?;
    let mut rows = vec![(c.lambda_c, c.f_c * scale, c.f_c * scale)];
    for l in fold_grid(c.lambda_c, end, CURVE_POINTS) {
        let p = HydroParams::new(omega, l, WallSetting::Main)?;
        match spinodal::spinodal(&p, FIGURE_RTOL) {
            Ok(Some((a, b))) => rows.push((l, a * scale, b * scale)),
            Ok(None) => {}
            Err(e) => notes.push(format!(
                "Fig. 3 inset: spinodal Ω = {omega}, Λ = {l:.4e}: {e}"
            )),
        }
    }
    let mut x: Vec<f64> = rows.iter().rev().map(|r| r.0).collect();
    let mut y: Vec<f64> = rows.iter().rev().map(|r| r.2).collect();
    x.extend(rows.iter().skip(1).map(|r| r.0));
    y.extend(rows.iter().skip(1).map(|r| r.1));
    Ok((x, y))
}

/// Coarse Λ grid of the marginal curves at Ω (where the onset is looked
/// for): from the critical Λ_c of the spinodal (no k = 1 instability
/// below it) to 1e5.
fn lambda_grid(omega: f64, setting: WallSetting, n: usize) -> Result<Vec<f64>, SweepError> {
    let c = critical::critical_point(omega, setting, FIGURE_RTOL)?;
    Ok(logspace(c.lambda_c, 1e5, n))
}

/// Fig. 3 and its inset.
///
/// # Errors
/// Hydrostatic errors of the critical point (grid points that fail are noted).
pub fn fig3(notes: &mut Vec<String>) -> Result<Vec<Plot>, SweepError> {
    let mut curves = Vec::new();
    let mut inset = Vec::new();
    for omega in [1.5, 3.0, 5.0] {
        let grid = lambda_grid(omega, WallSetting::Main, 24)?;
        if let Some((x, y)) = marginal_curve(omega, WallSetting::Main, &grid, notes, "Fig. 3")? {
            if omega == 3.0 {
                inset.push(series("marginal k = 1, Ω = 3", x.clone(), y.clone(), false));
            }
            curves.push(series(format!("Ω = {omega}"), x, y, false));
        } else {
            notes.push(format!(
                "Fig. 3: Ω = {omega}: no k = 1 instability for Λ ≤ 1e5"
            ));
        }
        if omega == 3.0 {
            let (x, y) = spinodal_curve(omega, 1e5, notes)?;
            inset.push(series("spinodal (∂P/∂f = 0), Ω = 3", x, y, false));
        }
    }
    Ok(vec![
        plot(
            "fig3",
            "Fig. 3: k = 1 marginal stability on the [Λ, f(Ω²−1)/2] plane",
            LAMBDA_LABEL,
            "f(Ω²−1)/2 [1]",
            true,
            false,
            curves,
        ),
        plot(
            "fig3_inset",
            "Fig. 3 inset: Ω = 3, marginal curve inside the spinodal region",
            LAMBDA_LABEL,
            "f(Ω²−1)/2 [1]",
            true,
            false,
            inset,
        ),
    ])
}

/// Fig. 4.
///
/// # Errors
/// Hydrostatic errors.
pub fn fig4(notes: &mut Vec<String>) -> Result<Vec<Plot>, SweepError> {
    let omega = 1.5;
    let f_max = 0.5;
    // The window starts where the curves part: below it P = f (the
    // dilute limit) for every Λ, two decades of one straight line.
    let f_min = 3e-3;
    let mut s = Vec::new();
    // In this order the lines get the paper's styles (Fig. 4 caption):
    // 5e4 solid, 3.5e3 dashed, 1.1e3 dotted, 1.5e3 dash-dotted.
    for lambda in [5e4, 3.5e3, 1.1e3, 1.5e3] {
        let p = HydroParams::new(omega, lambda, WallSetting::Main)?;
        let c = spinodal::pressure_curve(&p, 240, FIGURE_RTOL)?;
        let (x, y): (Vec<f64>, Vec<f64>) = c
            .iter()
            .filter(|q| (f_min..=f_max).contains(&q.f))
            .map(|q| (q.f, q.pressure))
            .unzip();
        s.push(series(format!("Λ = {lambda:e}"), x, y, false));
    }
    let cp = critical::critical_point(omega, WallSetting::Main, FIGURE_RTOL)?;
    notes.push(format!(
        "Fig. 4: critical point at Ω = 1.5: Λ_c = {:.2}, f_c = {:.5}, P_c = {:.5}",
        cp.lambda_c, cp.f_c, cp.p_c
    ));
    let mut rows = Vec::new();
    for l in logspace(cp.lambda_c * 1.0005, 5e4, 30) {
        let p = HydroParams::new(omega, l, WallSetting::Main)?;
        match spinodal::spinodal_borders(&p, FIGURE_RTOL) {
            Ok(Some(b)) => rows.push(b),
            Ok(None) => notes.push(format!(
                "Fig. 4: balloon Λ = {l:.2}: no spinodal found (just above Λ_c)"
            )),
            Err(e) => notes.push(format!("Fig. 4: balloon Λ = {l:.2}: {e}")),
        }
    }
    let mut bx = vec![cp.f_c];
    let mut by = vec![cp.p_c];
    bx.extend(rows.iter().map(|b| b.f1));
    by.extend(rows.iter().map(|b| b.p1));
    bx.extend(rows.iter().rev().map(|b| b.f2));
    by.extend(rows.iter().rev().map(|b| b.p2));
    bx.push(cp.f_c);
    by.push(cp.p_c);
    s.push(series("spinodal balloon", bx, by, false));
    s.push(series(
        format!(
            "critical point (Λ_c = {:.1}, f_c = {:.4}, P_c = {:.4})",
            cp.lambda_c, cp.f_c, cp.p_c
        ),
        vec![cp.f_c],
        vec![cp.p_c],
        true,
    ));
    Ok(vec![plot(
        "fig4",
        "Fig. 4: pressure P(f), Ω = 1.5, and the spinodal balloon (f ≥ 0.003; below it P ≈ f for every Λ)",
        AREA_FRACTION,
        "P = p/(n_c T_0) [1]",
        true,
        true,
        s,
    )])
}

/// Fig. 9.
///
/// # Errors
/// Hydrostatic errors of the critical points.
pub fn fig9(notes: &mut Vec<String>) -> Result<Vec<Plot>, SweepError> {
    let omega = 3.0;
    let mut s = Vec::new();
    for (setting, label) in [
        (WallSetting::Main, "main (thermal inner wall)"),
        (WallSetting::Swapped, "swapped (thermal outer wall)"),
    ] {
        let grid = lambda_grid(omega, setting, 24)?;
        match marginal_curve(omega, setting, &grid, notes, "Fig. 9")? {
            Some((x, y)) => s.push(series(label, x, y, false)),
            None => notes.push(format!("Fig. 9: {label}: no k = 1 instability for Λ ≤ 1e5")),
        }
    }
    Ok(vec![plot(
        "fig9",
        "Fig. 9: k = 1 marginal stability, main vs swapped setting, Ω = 3",
        LAMBDA_LABEL,
        "f(Ω²−1)/2 [1]",
        true,
        false,
        s,
    )])
}

/// Write a plot as `dir/<name>.svg` and `dir/<name>.csv`.
///
/// # Errors
/// [`SweepError::Plot`], [`SweepError::Io`].
pub fn write_plot(dir: &Path, p: &Plot) -> Result<(), SweepError> {
    crate::harness::plot::write_svg(p, &dir.join(format!("{}.svg", p.name))).map_err(|e| {
        SweepError::Plot {
            path: dir.join(format!("{}.svg", p.name)).display().to_string(),
            message: e.to_string(),
        }
    })?;
    super::write_table(
        &dir.join(format!("{}.csv", p.name)),
        &crate::harness::plot::plot_csv(p, &[("written by", "validate sweep".into())]),
    )
}

/// What [`write_all`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The notes (numbers and any grid point that failed), one per line,
    /// as stored in `figures.txt`.
    pub notes: String,
    /// The compute time of each figure in seconds, by name (`fig2` …).
    /// Not stored: the folder's bytes do not depend on the machine or its
    /// load, so regenerating it changes nothing.
    pub seconds: Vec<(String, f64)>,
}

impl Written {
    /// The compute times as one line (`fig2 0.1 s, fig3 1.2 s, …`).
    pub fn timing_line(&self) -> String {
        self.seconds
            .iter()
            .map(|(n, s)| format!("{n} {s:.1} s"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Compute and write Figs. 2, 3, 4, 9 into `dir`, with their notes in
/// `figures.txt` (deterministic: no run time in it).
///
/// # Errors
/// Hydrostatic, plot and i/o errors.
pub fn write_all(dir: &Path) -> Result<Written, SweepError> {
    std::fs::create_dir_all(dir).map_err(|source| SweepError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut notes = Vec::new();
    let mut seconds = Vec::new();
    for fig in [fig2, fig3, fig4, fig9] {
        let t0 = std::time::Instant::now();
        let ps = fig(&mut notes)?;
        for p in &ps {
            write_plot(dir, p)?;
        }
        seconds.push((ps[0].name.clone(), t0.elapsed().as_secs_f64()));
    }
    let text = notes.join("\n") + "\n";
    super::write_file(&dir.join("figures.txt"), text.as_bytes())?;
    Ok(Written {
        notes: text,
        seconds,
    })
}
