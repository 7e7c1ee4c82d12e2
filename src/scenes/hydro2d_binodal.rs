//! Issue 6, full scene: the hydrostatic binodal line over Ω at the paper's
//! Λ = 81.09 (main setting) with a grid-convergence study of the fold, the
//! branch diagrams A₁²/a₀² against f, and a branch of the swapped setting.
//!
//! ```text
//! binodal border = fold f of the k = 1 branch   (subcritical bifurcation)
//!                = marginal f of mode k = 1      (supercritical bifurcation)
//! observed order p = log₂[(f_h − f_{h/2}) / (f_{h/2} − f_{h/4})]
//! Richardson       f_∞ = f_{h/4} + (f_{h/4} − f_{h/2})/(2² − 1)
//! ```
//!
//! Checks (each could fail):
//! * per Ω and border, the discrete bifurcation f (line grid) equals the
//!   continuous 1-D marginal border (`stability::marginal_interval`, an
//!   independent engine) within the difference to a grid half as fine (second order:
//!   the fine-grid error is ≈ ⅓ of it);
//! * the spinodal interval contains the k = 1 marginal interval;
//! * the binodal lies outside or on the marginal border (low binodal ≤
//!   low bifurcation, high binodal ≥ high bifurcation, same grid);
//! * the observed order of the fold f at Ω = 4 on the three finest grids is the
//!   scheme's formal order 2 within 0.3;
//! * the normalisation of the computed states holds to round-off;
//! * the mirror-symmetric state satisfies the full-circle equation;
//! * the residual of a state interpolated on a grid twice as fine is
//!   small and falls at second order (area-weighted L¹ norm).
//!
//! # References
//! The paper, Section II and Fig. 8 (axes Ω, f; Λ = 81.09); L. F.
//! Richardson, Phil. Trans. R. Soc. A 210, 307 (1911).
use crate::harness::{
    Check, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Series, Source, Suite, Value, WorkPoint,
};
use crate::hydro::HydroError;
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::spinodal::spinodal;
use crate::hydro::stability::marginal_interval;
use crate::hydro2d::Criticality;
use crate::hydro2d::Grid;
use crate::hydro2d::{
    BinodalPoint, BorderSide, Branch, BranchOptions, bifurcation_point, binodal_point,
    follow_branch,
};
use crate::perturb::Perturbation;
use std::time::Instant;

/// The scenes of this file.
pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Binodal(&FULL)), Box::new(Binodal(&QUICK))]
}

use crate::paper::LAMBDA;
/// What a variant computes.
struct Config {
    name: &'static str,
    description: &'static str,
    suites: &'static [Suite],
    expected_seconds: f64,
    /// Ω of the binodal line.
    omegas: &'static [f64],
    /// Grid of the binodal line and the coarser grid of its error bound.
    line_grid: (usize, usize),
    bound_grid: (usize, usize),
    /// Convergence grids (h and Δθ halved together), at least 3.
    conv_grids: &'static [(usize, usize)],
    /// Ω of the main-setting branch diagrams.
    diagram_omegas: &'static [f64],
    /// Ω of the swapped-setting binodal line at Λ = 377 (none: skipped).
    swapped_omegas: &'static [f64],
}

/// The full variant: the paper's Fig. 8 range, four grids.
const FULL: Config = Config {
    name: "hydro2d_binodal",
    description: "2-D steady states (the full θ-dependent hydrostatics): the hydrostatic binodal over 1.5 ≤ Ω ≤ 6 at Λ = 81.09 (main) beside the k = 1 marginal and spinodal lines; grid convergence of the Ω = 4 fold (20×16…160×128, order, Richardson, error vs time); branch diagrams A1²/a0² vs f (main Ω = 3, 4, 5; swapped Ω = 4, Λ = 377); the swapped binodal line at Λ = 377 (2.5 ≤ Ω ≤ 6)",
    suites: &[Suite::Full],
    expected_seconds: 25.0,
    omegas: &[1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0],
    line_grid: (40, 32),
    bound_grid: (20, 16),
    conv_grids: &[(20, 16), (40, 32), (80, 64), (160, 128)],
    diagram_omegas: &[3.0, 4.0, 5.0],
    swapped_omegas: &[2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0],
};

/// The quick variant: three Ω, coarse grids.
const QUICK: Config = Config {
    name: "hydro2d_binodal_quick",
    description: "2-D steady states (the full θ-dependent hydrostatics), quick: the hydrostatic binodal at Ω = 3, 4, 5, Λ = 81.09 (main) on 24×16; fold convergence 12×8…48×32; branch diagrams (main Ω = 4; swapped Ω = 4, Λ = 377)",
    suites: &[Suite::Quick],
    expected_seconds: 2.0,
    omegas: &[3.0, 4.0, 5.0],
    line_grid: (24, 16),
    bound_grid: (12, 8),
    conv_grids: &[(12, 8), (24, 16), (48, 32)],
    diagram_omegas: &[4.0],
    swapped_omegas: &[],
};

/// The convergence study: Ω and (dense) border.
const CONV_OMEGA: f64 = 4.0;
/// Formal order of the finite-volume scheme.
const FORMAL_ORDER: f64 = 2.0;
/// Allowed deviation of the observed order from the formal one.
const ORDER_TOL: f64 = 0.3;
/// The swapped setting: Λ of the swapped MD case (no k = 1 instability at
/// Λ = 81.09 for Ω ≤ 6), Ω.
const SWAPPED_LAMBDA: f64 = 377.0;
const SWAPPED_OMEGA: f64 = 4.0;
/// 1-D curves of the phase diagram: Ω from 1.5 to 6 in this step.
const CURVE_STEP: f64 = 0.05;
/// Largest relative L¹ residual on the twice finer grid of the states of
/// the finest grid where it is computed ("small": a 1 % flux imbalance).
const FINE_RESIDUAL_MAX: f64 = 1e-2;
/// Tolerance of the 1-D border solvers.
const RTOL_1D: f64 = 1e-9;

struct Binodal(&'static Config);

/// One part of the scene's run.
type Part = fn(&Binodal, &mut SceneOutput, Perturbation) -> Result<(), HydroError>;

/// A plot of k = 1 branches: A1²/a0² against f, linear axes.
fn branch_plot(name: &str, title: String, series: Vec<Series>) -> Plot {
    Plot {
        name: name.into(),
        title,
        x_label: "area fraction f [1]".into(),
        y_label: "A1²/a0² [1]".into(),
        log_x: false,
        log_y: false,
        series,
    }
}

fn line_options(grid: (usize, usize)) -> Result<BranchOptions, HydroError> {
    BranchOptions::new(grid.0, grid.1)
}

/// Options of a branch diagram: the whole arc (to the reconnection), finer
/// steps for the picture.
fn diagram_options(grid: (usize, usize)) -> Result<BranchOptions, HydroError> {
    BranchOptions::new(grid.0, grid.1)?.with_ds_max(0.1)
}

fn engine(what: &str) -> Source {
    Source::Engine(what.into())
}

fn side_border(p: &BinodalPoint, border: BorderSide) -> Option<f64> {
    let s = match border {
        BorderSide::Low => &p.low,
        BorderSide::High => &p.high,
    };
    s.as_ref().and_then(|s| s.border_f)
}

/// Area-weighted L¹ norm of the residual of `x` (on `g`) interpolated on
/// the grid twice as fine, relative to the residual scale.
fn fine_grid_residual(g: &Grid, x: &[f64]) -> Result<f64, HydroError> {
    let fine = Grid::new(g.params(), 2 * g.nr(), 2 * g.nt())?;
    let xf = g.interpolate_to(&fine, x)?;
    let w = fine.l2_weights();
    let r: f64 = fine
        .residual(&xf)
        .iter()
        .zip(&w)
        .map(|(r, w)| r.abs() * w)
        .sum();
    Ok(r / g.residual_scale(x))
}

impl Binodal {
    /// The binodal line of the main setting at Λ = 81.09.
    fn line(&self, out: &mut SceneOutput, perturbation: Perturbation) -> Result<(), HydroError> {
        self.line_for(out, WallSetting::Main, LAMBDA, self.0.omegas, perturbation)
    }

    /// The binodal line of the swapped setting at Λ = 377 (if asked for).
    fn line_swapped(
        &self,
        out: &mut SceneOutput,
        perturbation: Perturbation,
    ) -> Result<(), HydroError> {
        if self.0.swapped_omegas.is_empty() {
            return Ok(());
        }
        self.line_for(
            out,
            WallSetting::Swapped,
            SWAPPED_LAMBDA,
            self.0.swapped_omegas,
            perturbation,
        )
    }

    /// A binodal line, its checks and the phase diagram.
    fn line_for(
        &self,
        out: &mut SceneOutput,
        setting: WallSetting,
        lambda: f64,
        omegas: &[f64],
        perturbation: Perturbation,
    ) -> Result<(), HydroError> {
        let t0 = Instant::now();
        let mut rows = Vec::new();
        let c = self.0;
        let tag = match setting {
            WallSetting::Main => String::new(),
            WallSetting::Swapped => format!("swapped, Λ = {lambda}: "),
        };
        let suffix = match setting {
            WallSetting::Main => "",
            WallSetting::Swapped => "_swapped",
        };
        let (lg, bg) = (c.line_grid, c.bound_grid);
        for &om in omegas {
            let p = HydroParams::new(om, lambda, setting)?.with_perturbation(perturbation);
            rows.push(binodal_point(&p, &line_options(lg)?)?);
        }
        let secs = t0.elapsed().as_secs_f64();
        let mut spin_ok = Vec::new();
        let mut bin_ok = Vec::new();
        for r in &rows {
            let p = HydroParams::new(r.omega, lambda, setting)?.with_perturbation(perturbation);
            let (Some(m), Some(s)) = (r.marginal_f, r.spinodal_f) else {
                out.notes.push(format!(
                    "{tag}Ω = {}: mode k = 1 stable for every f (marginal {:?}, spinodal {:?}): no branch",
                    r.omega, r.marginal_f, r.spinodal_f
                ));
                continue;
            };
            spin_ok.push((r.omega, s.0 <= m.0 && m.1 <= s.1, m, s));
            let coarse = Grid::new(&p, bg.0, bg.1)?;
            for (border, side, f_cont) in [
                (BorderSide::Low, &r.low, m.0),
                (BorderSide::High, &r.high, m.1),
            ] {
                let Some(side) = side else { continue };
                let f_coarse = bifurcation_point(&coarse, border)?.f;
                out.checks.push(
                    Check::compare(
                        format!(
                            "{tag}Ω = {}: {} bifurcation f ({}×{}) = continuous marginal f",
                            r.omega,
                            border.name(),
                            lg.0,
                            lg.1
                        ),
                        Value::exact(side.bifurcation_f),
                        Reference {
                            value: Value::exact(f_cont),
                            source: engine("hydrostatics: 1-D marginal stability"),
                        },
                        Rule::Truncation {
                            bound: (f_coarse - side.bifurcation_f).abs(),
                            reason: format!(
                                "second order: fine-grid error ≈ ⅓ |f({}×{}) − f({}×{})|",
                                bg.0, bg.1, lg.0, lg.1
                            ),
                        },
                    )
                    .timed(secs / omegas.len() as f64),
                );
                let outside = match (border, side.border_f) {
                    (BorderSide::Low, Some(b)) => b <= side.bifurcation_f,
                    (BorderSide::High, Some(b)) => b >= side.bifurcation_f,
                    (_, None) => false,
                };
                bin_ok.push((r.omega, border, outside, side.border_f, side.criticality));
            }
            out.notes.push(format!(
                "{tag}Ω = {}: marginal ({:.6}, {:.6}), spinodal ({:.6}, {:.6}); low {} → binodal {:?}; high {} → binodal {:?} (fold {:?}); ends: {} / {}",
                r.omega,
                m.0,
                m.1,
                s.0,
                s.1,
                r.low.as_ref().map_or("-", |s| s.criticality.name()),
                side_border(r, BorderSide::Low),
                r.high.as_ref().map_or("-", |s| s.criticality.name()),
                side_border(r, BorderSide::High),
                r.high.as_ref().and_then(|s| s.fold_f),
                r.low.as_ref().map_or("-", |s| s.end.as_str()),
                r.high.as_ref().map_or("-", |s| s.end.as_str()),
            ));
        }
        out.checks.push(Check::statement(
            format!("{tag}spinodal ⊇ k = 1 marginal interval (every Ω with an instability)"),
            !spin_ok.is_empty() && spin_ok.iter().all(|s| s.1),
            spin_ok
                .iter()
                .map(|(om, ok, m, s)| {
                    format!(
                        "Ω = {om}: spinodal ({:.5}, {:.5}) vs marginal ({:.5}, {:.5}){}",
                        s.0,
                        s.1,
                        m.0,
                        m.1,
                        if *ok { "" } else { " NOT CONTAINED" }
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
            engine("hydrostatics: spinodal and marginal stability"),
        ));
        out.checks.push(
            Check::statement(
                format!(
                    "{tag}binodal outside or on the marginal border (low ≤ f_b,low; high ≥ f_b,high)"
                ),
                !bin_ok.is_empty() && bin_ok.iter().all(|b| b.2),
                bin_ok
                    .iter()
                    .map(|(om, b, ok, f, c)| {
                        format!(
                            "Ω = {om} {}: {} {}{}",
                            b.name(),
                            f.map_or("none".to_string(), |f| format!("{f:.6}")),
                            c.name(),
                            if *ok { "" } else { " INSIDE" }
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; "),
                engine("hydro2d continuation"),
            )
            .timed(secs),
        );
        phase_plot(out, setting, lambda, omegas, perturbation, &rows, lg)?;
        golden_line(out, &rows, suffix);
        Ok(())
    }

    /// The grid-convergence study of the fold at Ω = 4 (dense border) and
    /// the residual/normalisation checks on its states.
    fn convergence(
        &self,
        out: &mut SceneOutput,
        perturbation: Perturbation,
    ) -> Result<(), HydroError> {
        let p = HydroParams::new(CONV_OMEGA, LAMBDA, WallSetting::Main)?
            .with_perturbation(perturbation);
        let mut runs: Vec<(usize, usize, Branch)> = Vec::new();
        let c = self.0;
        for &(nr, nt) in c.conv_grids {
            let opt = line_options((nr, nt))?.stopping_at_fold(true);
            runs.push((nr, nt, follow_branch(&p, BorderSide::High, &opt)?));
        }
        let mut folds = Vec::new();
        for (nr, nt, b) in &runs {
            match b.folds.first() {
                Some(f) => folds.push(f.f),
                None => {
                    out.checks.push(Check::statement(
                        format!("fold found on {nr}×{nt}"),
                        false,
                        format!("branch end: {}", b.end.describe()),
                        engine("hydro2d continuation"),
                    ));
                    return Ok(());
                }
            }
        }
        let k = folds.len();
        let order = |a: f64, b: f64, c: f64| ((a - b) / (b - c)).log2();
        let p_fine = order(folds[k - 3], folds[k - 2], folds[k - 1]);
        let p_coarse = order(folds[0], folds[1], folds[2]);
        let rich = folds[k - 1] + (folds[k - 1] - folds[k - 2]) / (2f64.powf(FORMAL_ORDER) - 1.0);
        let rich_obs = folds[k - 1] + (folds[k - 1] - folds[k - 2]) / (2f64.powf(p_fine) - 1.0);
        let total: f64 = runs.iter().map(|r| r.2.seconds).sum();
        out.checks.push(
            Check::compare(
                format!(
                    "observed order of the fold f (Ω = 4, dense border; {})",
                    grid_list(&c.conv_grids[k - 3..])
                ),
                Value::exact(p_fine),
                Reference {
                    value: Value::exact(FORMAL_ORDER),
                    source: Source::Analytic(
                        "formal order of the finite-volume scheme (second order in h, Δθ)".into(),
                    ),
                },
                Rule::Truncation {
                    bound: ORDER_TOL,
                    reason: "asymptotic range: higher-order terms".into(),
                },
            )
            .timed(total),
        );
        out.notes.push(format!(
            "fold f at Ω = 4 (dense border): {}; observed order {p_coarse:.3} (three coarsest grids), {p_fine:.3} (three finest); Richardson (p = 2) f_∞ = {rich:.9}, with the observed p {rich_obs:.9}",
            runs.iter()
                .zip(&folds)
                .map(|((nr, nt, b), f)| format!(
                    "{f:.9} ({nr}×{nt}, <sub>{:.2} s</sub>, {} LUs)",
                    b.seconds, b.factorizations
                ))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        for ((nr, nt, b), f) in runs.iter().zip(&folds) {
            out.work.push(WorkPoint {
                series: "fold f (Ω = 4, Λ = 81.09, dense border) vs Richardson".into(),
                knob: format!("{nr}×{nt}"),
                error: (f - rich).abs(),
                seconds: b.seconds,
            });
        }
        out.golden.push(GoldenItem::Scalar {
            name: "fold_f_richardson".into(),
            value: Value::new(rich, (rich - rich_obs).abs()),
            rule: GoldenRule::Deterministic { rtol: 1e-8 },
        });
        out.golden.push(GoldenItem::Scalar {
            name: "fold_f_order".into(),
            value: Value::exact(p_fine),
            rule: GoldenRule::Deterministic { rtol: 1e-5 },
        });
        // States: the last state of each run (just past the fold).
        let mut norm_dev: f64 = 0.0;
        let mut fine_res = Vec::new();
        for (idx, (nr, nt, b)) in runs.iter().enumerate() {
            let g = Grid::new(&p, *nr, *nt)?;
            let f_state = b.points.last().map_or(f64::NAN, |q| q.f);
            norm_dev = norm_dev.max((g.f_of(&b.last_x) - f_state).abs() / f_state);
            if idx + 1 < runs.len() {
                fine_res.push((*nr, *nt, fine_grid_residual(&g, &b.last_x)?));
            }
        }
        out.checks.push(Check::compare(
            "normalisation f(Z) of the computed states = their f (all grids, worst)",
            Value::exact(1.0 + norm_dev),
            Reference {
                value: Value::exact(1.0),
                source: Source::Analytic("the normalisation is one of the equations".into()),
            },
            Rule::Roundoff,
        ));
        let (nr, nt, b) = &runs[2];
        let g = Grid::new(&p, *nr, *nt)?;
        let scale = g.residual_scale(&b.last_x);
        let half = g
            .residual(&b.last_x)
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        let full = g.full_circle_residual(&b.last_x);
        out.checks.push(Check::compare(
            format!("full-circle residual (no symmetry) of a branch state, {nr}×{nt}, / max ΛQ"),
            Value::exact(full / scale),
            Reference {
                value: Value::exact(0.0),
                source: Source::Analytic("exact steady state".into()),
            },
            Rule::Truncation {
                bound: 1e-9,
                reason: format!(
                    "Newton termination (update ≤ 1e-10); half-domain residual {:.1e}",
                    half / scale
                ),
            },
        ));
        let ratios: Vec<f64> = fine_res.windows(2).map(|w| w[0].2 / w[1].2).collect();
        out.checks.push(Check::statement(
            "residual on the twice finer grid (interpolated state) is small (≤ 1e-2 on the finest pair) and second order (ratio > 2.8)",
            fine_res.last().is_some_and(|r| r.2 < FINE_RESIDUAL_MAX)
                && ratios.iter().all(|r| *r > 2.8),
            format!(
                "area-weighted L¹ residual / max ΛQ: {}; ratios {:?} (second order ≈ 4)",
                fine_res
                    .iter()
                    .map(|(a, b, r)| format!("{r:.3e} ({a}×{b} → {}×{})", 2 * a, 2 * b))
                    .collect::<Vec<_>>()
                    .join(", "),
                ratios.iter().map(|r| format!("{r:.2}")).collect::<Vec<_>>()
            ),
            engine("hydro2d grid"),
        ));
        Ok(())
    }

    /// Branch diagrams A₁²/a₀² against f: main setting at DIAGRAM_OMEGAS and
    /// the swapped setting at Λ = 377.
    fn diagrams(
        &self,
        out: &mut SceneOutput,
        perturbation: Perturbation,
    ) -> Result<(), HydroError> {
        let mut series = Vec::new();
        let lg = self.0.line_grid;
        for &om in self.0.diagram_omegas {
            let p =
                HydroParams::new(om, LAMBDA, WallSetting::Main)?.with_perturbation(perturbation);
            let b = follow_branch(&p, BorderSide::Low, &diagram_options(lg)?)?;
            series.extend(branch_series(&format!("Ω = {om}"), &b));
            out.notes.push(branch_note("main", om, LAMBDA, &b));
        }
        out.plots.push(branch_plot(
            "branches_main",
            format!(
            "k = 1 branches, main setting, Λ = {LAMBDA:.2}, {}×{} (from the low border to the reconnection)",
            lg.0, lg.1
        ),
            series,
        ));
        let p = HydroParams::new(SWAPPED_OMEGA, SWAPPED_LAMBDA, WallSetting::Swapped)?
            .with_perturbation(perturbation);
        let low = follow_branch(&p, BorderSide::Low, &diagram_options(lg)?)?;
        let high = follow_branch(&p, BorderSide::High, &diagram_options(lg)?)?;
        let mut series = branch_series("from the low border", &low);
        series.extend(branch_series("from the high border", &high));
        out.plots.push(branch_plot(
            "branches_swapped",
            format!(
            "k = 1 branches, swapped setting (thermal outer wall), Ω = {SWAPPED_OMEGA}, Λ = {SWAPPED_LAMBDA}, {}×{}",
            lg.0, lg.1
        ),
            series,
        ));
        let bg = self.0.bound_grid;
        let coarse = Grid::new(&p, bg.0, bg.1)?;
        for (b, border) in [(&low, BorderSide::Low), (&high, BorderSide::High)] {
            out.notes
                .push(branch_note("swapped", SWAPPED_OMEGA, SWAPPED_LAMBDA, b));
            let (fb, fc) = (b.bifurcation.f, b.bifurcation.f_continuous);
            let f_coarse = bifurcation_point(&coarse, border)?.f;
            out.checks.push(
                Check::compare(
                    format!(
                        "swapped Ω = {SWAPPED_OMEGA}, Λ = {SWAPPED_LAMBDA}: {} bifurcation f ({}×{}) = continuous marginal f ({})",
                        border.name(),
                        lg.0,
                        lg.1,
                        b.criticality.name()
                    ),
                    Value::exact(fb),
                    Reference {
                        value: Value::exact(fc),
                        source: engine("hydrostatics: 1-D marginal stability"),
                    },
                    Rule::Truncation {
                        bound: (f_coarse - fb).abs(),
                        reason: format!(
                            "second order: fine-grid error ≈ ⅓ |f({}×{}) − f({}×{})|",
                            bg.0, bg.1, lg.0, lg.1
                        ),
                    },
                )
                .timed(b.seconds),
            );
            // the existence border lies outside or on the marginal one
            let border_f = match b.criticality {
                Criticality::Supercritical => Some(fb),
                Criticality::Subcritical => b.folds.first().map(|f| f.f),
            };
            let outside = match (border, border_f) {
                (BorderSide::Low, Some(x)) => x <= fb,
                (BorderSide::High, Some(x)) => x >= fb,
                (_, None) => false,
            };
            out.checks.push(Check::statement(
                format!(
                    "swapped Ω = {SWAPPED_OMEGA}, Λ = {SWAPPED_LAMBDA}: {} binodal outside or on the marginal border",
                    border.name()
                ),
                outside,
                format!(
                    "bifurcation f = {fb:.7}, {}, binodal {:?}, fold {:?}, end: {}",
                    b.criticality.name(),
                    border_f,
                    b.folds.first().map(|f| f.f),
                    b.end.describe()
                ),
                engine("hydro2d continuation"),
            ));
            out.golden.push(GoldenItem::Text {
                name: format!("swapped_{}_criticality", border.name()),
                value: b.criticality.name().into(),
            });
        }
        Ok(())
    }
}

fn grid_list(grids: &[(usize, usize)]) -> String {
    grids
        .iter()
        .map(|(a, b)| format!("{a}×{b}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn branch_series(label: &str, b: &Branch) -> Vec<Series> {
    let mut v = vec![Series {
        label: label.into(),
        x: b.points.iter().map(|q| q.f).collect(),
        y: b.points.iter().map(|q| q.a1sq).collect(),
        err: None,
        points: false,
        colour: None,
    }];
    if let Some(f) = b.folds.first() {
        v.push(Series {
            label: format!("{label}: fold"),
            x: vec![f.f],
            y: vec![f.a1sq],
            err: None,
            points: true,
            colour: None,
        });
    }
    v
}

fn branch_note(setting: &str, om: f64, lam: f64, b: &Branch) -> String {
    format!(
        "{setting} Ω = {om}, Λ = {lam}, {} border: bifurcation f = {:.7} (continuous {:.7}), {}; folds {:?}; {} states; end: {} (<sub>{:.2} s</sub>)",
        b.bifurcation.border.name(),
        b.bifurcation.f,
        b.bifurcation.f_continuous,
        b.criticality.name(),
        b.folds.iter().map(|f| (f.f, f.a1sq)).collect::<Vec<_>>(),
        b.points.len(),
        b.end.describe(),
        b.seconds
    )
}

impl Scene for Binodal {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            self.0.name,
            self.0.description,
            self.0.suites,
            Family::Hydro,
            self.0.expected_seconds,
        )
        .with_parameters(serde_json::json!({
                    "lambda": LAMBDA, "omegas": self.0.omegas, "line_grid": self.0.line_grid, "bound_grid": self.0.bound_grid,
                    "convergence": {"omega": CONV_OMEGA, "border": "high", "grids": self.0.conv_grids},
                    "diagram_omegas": self.0.diagram_omegas,
                    "swapped": {"omega": SWAPPED_OMEGA, "lambda": SWAPPED_LAMBDA, "line_omegas": self.0.swapped_omegas},
                }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let parts: [(&str, Part); 4] = [
            ("binodal line", Self::line),
            ("binodal line (swapped)", Self::line_swapped),
            ("grid convergence", Self::convergence),
            ("branch diagrams", Self::diagrams),
        ];
        for (what, part) in parts {
            if let Err(e) = part(self, &mut out, ctx.perturbation) {
                out.checks.push(Check::error(what, &e, Rule::Exact));
            }
        }
        out
    }
}

/// The extended phase diagram of one line: the 1-D marginal and spinodal
/// curves on a fine Ω grid, the 2-D binodal at the line's Ω.
fn phase_plot(
    out: &mut SceneOutput,
    setting: WallSetting,
    lambda: f64,
    omegas: &[f64],
    perturbation: Perturbation,
    rows: &[BinodalPoint],
    lg: (usize, usize),
) -> Result<(), HydroError> {
    let suffix = match setting {
        WallSetting::Main => "",
        WallSetting::Swapped => "_swapped",
    };
    let mut curves: [Vec<(f64, f64)>; 4] = Default::default();
    let (om_lo, om_hi) = (omegas[0], omegas[omegas.len() - 1]);
    let steps = ((om_hi - om_lo) / CURVE_STEP).round() as usize;
    for k in 0..=steps {
        let om = om_lo + CURVE_STEP * k as f64;
        let p = HydroParams::new(om, lambda, setting)?.with_perturbation(perturbation);
        if let Some((a, b)) = marginal_interval(&p, 1.0, RTOL_1D)? {
            curves[0].push((om, a));
            curves[1].push((om, b));
        }
        if let Some((a, b)) = spinodal(&p, RTOL_1D)? {
            curves[2].push((om, a));
            curves[3].push((om, b));
        }
    }
    let line = |label: &str, pts: &[(f64, f64)], points: bool| Series {
        label: label.into(),
        x: pts.iter().map(|p| p.0).collect(),
        y: pts.iter().map(|p| p.1).collect(),
        err: None,
        points,
        colour: None,
    };
    let bin = |border| -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|r| side_border(r, border).map(|f| (r.omega, f)))
            .collect()
    };
    out.plots.push(Plot {
        name: format!("phase_diagram{suffix}"),
        title: format!(
            "Extended phase diagram, Λ = {lambda:.2} ({} setting): k = 1 marginal, spinodal (1-D), hydrostatic binodal (2-D, {}×{})",
            setting.name(),
            lg.0,
            lg.1
        ),
        x_label: "Ω = R_ext/R_int [1]".into(),
        y_label: "area fraction f [1]".into(),
        log_x: false,
        log_y: false,
        series: vec![
            line("marginal k = 1, f_min", &curves[0], false),
            line("marginal k = 1, f_max", &curves[1], false),
            line("spinodal, low", &curves[2], false),
            line("spinodal, high", &curves[3], false),
            line("binodal, low (2-D)", &bin(BorderSide::Low), true),
            line("binodal, high (2-D)", &bin(BorderSide::High), true),
        ],
    });
    Ok(())
}

/// Golden: the binodal line (Ω, low, high) where both sides exist.
fn golden_line(out: &mut SceneOutput, rows: &[BinodalPoint], suffix: &str) {
    let mut table = vec![
        ("omega [1]", Vec::new()),
        ("binodal_low [1]", Vec::new()),
        ("binodal_high [1]", Vec::new()),
    ];
    for r in rows {
        if let (Some(a), Some(b)) = (
            side_border(r, BorderSide::Low),
            side_border(r, BorderSide::High),
        ) {
            table[0].1.push(r.omega);
            table[1].1.push(a);
            table[2].1.push(b);
        }
    }
    out.golden.push(GoldenItem::Table {
        name: format!("binodal_line{suffix}"),
        columns: table
            .into_iter()
            .map(|(name, values)| {
                crate::harness::Column::plain(
                    name,
                    values,
                    GoldenRule::Deterministic { rtol: 1e-8 },
                )
            })
            .collect(),
    });
}
