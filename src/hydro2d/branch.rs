//! The bifurcating k = 1 branch: the discrete bifurcation point, branch
//! switching, pseudo-arclength continuation in (Z, f), folds of f and the
//! criticality of the bifurcation.
//!
//! ```text
//! unknowns   y = (x, f),  x = (Z nodes, z_t)
//! equations  R(x) = 0,  f(x) − f = 0,  ⟨τ, y − y₀⟩_W = Δs
//! tangent    [∂R/∂x 0 ; ∂f/∂x −1 ; (Wτ₀)ᵀ] τ = (0, 0, 1),  ‖τ‖_W = 1
//! ⟨u, v⟩_W = Σ a_ij u_ij v_ij / Σ a_ij + u_f v_f      (area-weighted L²)
//! ```
//! The bifurcation point is located on the grid itself: the θ-independent
//! discrete state (parameter f) at which the k = 1 matrix `M` of
//! [`super::steady::k1_determinant`] is singular (Brent on f, started
//! from the continuous marginal border of [`crate::hydro::stability`]).
//! Branch switching: the first point solves the arclength system from the
//! bifurcation point along `τ₀ = ξ(r) cos θ` (the discrete null vector;
//! `ξ = Γ/F` of the continuous problem as the grid is refined), which
//! excludes the symmetric branch (orthogonal to `τ₀`).
//!
//! A fold of f is a sign change of `τ_f = df/ds`; it is located by Brent's
//! method on the arclength from the last point before it. The bifurcation is
//! supercritical when the branch enters the linearly unstable interval
//! (f > f_low at the low border, f < f_high at the high border), else
//! subcritical.
//!
//! # References
//! H. B. Keller, in *Applications of Bifurcation Theory* (Academic Press,
//! 1977), pp. 359–384 (pseudo-arclength); E. L. Allgower and K. Georg,
//! *Introduction to Numerical Continuation Methods* (SIAM, 2003), ch. 8;
//! the paper, Section II (marginal stability) and eq. (spectral).
use super::grid::Grid;
use super::sparse::{Factored, factor_with_dense_rows};
use super::steady::{NEWTON_STEP_TOL, k1_determinant, k1_null_vector, radial_state_at_f};
use crate::InvalidParameter;
use crate::hydro::annular::solve_from_f;
use crate::hydro::roots::brent;
use crate::hydro::stability::marginal_interval;
use crate::hydro::{HydroError, HydroParams};
use std::time::Instant;

/// Which marginal point of mode k = 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Border {
    /// The lower border f_min (dilute side).
    Low,
    /// The upper border f_max (dense side).
    High,
}

impl Border {
    /// `"low"` or `"high"`.
    pub fn name(self) -> &'static str {
        match self {
            Border::Low => "low",
            Border::High => "high",
        }
    }
}

/// The discrete bifurcation point of mode k = 1.
#[derive(Debug, Clone)]
pub struct Bifurcation {
    /// The grid.
    pub grid: Grid,
    /// Which border.
    pub border: Border,
    /// f of the discrete bifurcation point.
    pub f: f64,
    /// The continuous marginal border ([`marginal_interval`], rtol 1e-9).
    pub f_continuous: f64,
    /// The other continuous border of the unstable interval.
    pub f_other_continuous: f64,
    /// z at the thermal wall.
    pub z_thermal: f64,
    /// Row values of the θ-independent state (all `nr + 1` rows).
    pub rows: Vec<f64>,
    /// The k = 1 null vector over [`Grid::radial_rows`].
    pub xi: Vec<f64>,
}

/// The k = 1 bifurcation point at `border` on `grid`.
///
/// # Errors
/// [`HydroError::Unresolvable`] if mode k = 1 is stable for every f at
/// these parameters; [`HydroError::NoBracket`] if the discrete point cannot
/// be bracketed near the continuous one; solver errors.
pub fn bifurcation_point(grid: &Grid, border: Border) -> Result<Bifurcation, HydroError> {
    let p = *grid.params();
    let Some((f_lo, f_hi)) = marginal_interval(&p, 1.0, 1e-9)? else {
        return Err(HydroError::Unresolvable {
            what: "k = 1 bifurcation".to_string(),
            reason: format!(
                "mode k = 1 is linearly stable for every f at Ω = {}, Λ = {}, {} setting (k_max < 1)",
                p.omega,
                p.lambda,
                p.setting.name()
            ),
        });
    };
    let (f_c, f_other) = match border {
        Border::Low => (f_lo, f_hi),
        Border::High => (f_hi, f_lo),
    };
    let state = solve_from_f(&p, f_c, 1e-10)?;
    let guess: Vec<f64> = (0..=grid.nr()).map(|i| state.z(grid.radius(i))).collect();
    let det_at = |f: f64| -> Result<f64, HydroError> {
        let rows = radial_state_at_f(grid, f, &guess)?;
        Ok(k1_determinant(grid, &rows))
    };
    let d0 = det_at(f_c)?;
    let mut delta = 1e-3;
    let mut bracket = None;
    while delta < 0.2 {
        let a = f_c * (1.0 - delta);
        let b = f_c * (1.0 + delta);
        if det_at(a)? * d0 <= 0.0 {
            bracket = Some((a, f_c));
            break;
        }
        if det_at(b)? * d0 <= 0.0 {
            bracket = Some((f_c, b));
            break;
        }
        delta *= 2.0;
    }
    let Some((a, b)) = bracket else {
        return Err(HydroError::NoBracket {
            what: format!("discrete k = 1 bifurcation ({} border)", border.name()),
            lo: f_c * 0.8,
            hi: f_c * 1.2,
        });
    };
    let f_b = brent("discrete k = 1 bifurcation", det_at, a, b, 1e-13 * f_c)?;
    let rows = radial_state_at_f(grid, f_b, &guess)?;
    let zt = rows[grid.thermal_row()];
    let xi = k1_null_vector(grid, &rows)?;
    Ok(Bifurcation {
        grid: grid.clone(),
        border,
        f: grid.radial_f(&rows),
        f_continuous: f_c,
        f_other_continuous: f_other,
        z_thermal: zt,
        rows,
        xi,
    })
}

/// Sub- or supercritical.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Criticality {
    /// The branch leaves the linearly unstable interval.
    Subcritical,
    /// The branch enters the linearly unstable interval.
    Supercritical,
}

impl Criticality {
    /// `"subcritical"` or `"supercritical"`.
    pub fn name(self) -> &'static str {
        match self {
            Criticality::Subcritical => "subcritical",
            Criticality::Supercritical => "supercritical",
        }
    }
}

/// How the continuation ended.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum BranchEnd {
    /// `a_1/a_0` changed sign: the branch rejoined the annular state (at
    /// this f, by linear interpolation in `a_1`), and continues as the
    /// mirror image of itself.
    Reconnected {
        /// f where the branch rejoined.
        f: f64,
    },
    /// The densest node reached hexagonal close packing (Z ≤ 1).
    ClosePacking,
    /// A₁²/a₀² reached the stated maximum.
    MaxAmplitude,
    /// The stated number of steps was taken.
    MaxSteps,
    /// The step size fell below its minimum (Newton failed repeatedly).
    StepUnderflow,
}

impl BranchEnd {
    /// A short description for the CLI (`end`).
    pub fn describe(&self) -> String {
        match self {
            BranchEnd::Reconnected { f } => {
                format!("reconnected to the annular state near f = {f:.6}")
            }
            BranchEnd::ClosePacking => "close packing (min Z ≤ 1)".to_string(),
            BranchEnd::MaxAmplitude => "maximum amplitude A1²/a0² reached".to_string(),
            BranchEnd::MaxSteps => "maximum number of steps".to_string(),
            BranchEnd::StepUnderflow => "step size underflow (Newton failed)".to_string(),
        }
    }
}

/// One state on the branch.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BranchPoint {
    /// Area fraction.
    pub f: f64,
    /// `A_1²/a_0²` of ν̂(θ).
    pub a1sq: f64,
    /// z at the thermal wall.
    pub z_thermal: f64,
    /// Smallest Z (densest node).
    pub z_min: f64,
    /// Pseudo-arclength from the bifurcation point.
    pub s: f64,
}

/// A located fold of f.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fold {
    /// f at the fold.
    pub f: f64,
    /// `A_1²/a_0²` at the fold.
    pub a1sq: f64,
    /// z at the thermal wall.
    pub z_thermal: f64,
    /// `df/ds` at the located point (≈ 0).
    pub df_ds: f64,
}

/// Continuation options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOptions {
    /// Radial intervals.
    pub nr: usize,
    /// Angular intervals on [0, π].
    pub nt: usize,
    /// First step (W-norm, i.e. RMS change of Z).
    pub ds0: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Largest number of steps.
    pub max_steps: usize,
    /// Stop when `A_1²/a_0²` exceeds this.
    pub a1sq_max: f64,
    /// Stop after the first fold.
    pub stop_at_fold: bool,
}

impl Default for BranchOptions {
    fn default() -> Self {
        Self {
            nr: 40,
            nt: 32,
            ds0: 0.01,
            ds_max: 0.1,
            max_steps: 300,
            a1sq_max: 2.0,
            stop_at_fold: false,
        }
    }
}

impl BranchOptions {
    /// Validate.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] naming the option and its range.
    pub fn check(&self) -> Result<(), HydroError> {
        InvalidParameter::check_in("--ds0", self.ds0, 1e-6, 1.0, "1e-6 ≤ ds0 ≤ 1")?;
        InvalidParameter::check_in("--ds-max", self.ds_max, self.ds0, 10.0, "ds0 ≤ ds_max ≤ 10")?;
        InvalidParameter::check_in(
            "--a1sq-max",
            self.a1sq_max,
            1e-8,
            4.0,
            "1e-8 ≤ A1²/a0² max ≤ 4",
        )?;
        if !(1..=100_000).contains(&self.max_steps) {
            return Err(InvalidParameter::new(
                "--max-steps",
                self.max_steps,
                "1 ≤ max steps ≤ 100000",
            )
            .into());
        }
        Ok(())
    }
}

/// A computed branch.
#[derive(Debug, Clone)]
pub struct Branch {
    /// The bifurcation point it starts from.
    pub bifurcation: Bifurcation,
    /// Sub- or supercritical.
    pub criticality: Criticality,
    /// Located folds of f, in order along the branch.
    pub folds: Vec<Fold>,
    /// How it ended.
    pub end: BranchEnd,
    /// The states (the bifurcation point first).
    pub points: Vec<BranchPoint>,
    /// The last state's unknown vector (for pictures).
    pub last_x: Vec<f64>,
    /// The state of largest `A_1²/a_0²` (unknown vector).
    pub widest_x: Vec<f64>,
    /// Wall time (s).
    pub seconds: f64,
}

/// The extended system on one grid.
struct Extended<'a> {
    grid: &'a Grid,
    w: Vec<f64>,
}

/// One converged continuation point.
struct Point {
    y: Vec<f64>,
    tau: Vec<f64>,
    iterations: usize,
}

impl<'a> Extended<'a> {
    fn new(grid: &'a Grid) -> Self {
        let mut w = grid.l2_weights();
        w.push(1.0);
        Self { grid, w }
    }
    fn n(&self) -> usize {
        self.w.len()
    }
    fn dot(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.w)
            .map(|((x, y), w)| x * y * w)
            .sum()
    }
    fn normalise(&self, v: &mut [f64]) {
        let n = self.dot(v, v).sqrt();
        v.iter_mut().for_each(|x| *x /= n);
    }

    /// The bordered matrix at `y` with arclength row `tau`.
    fn matrix(&self, y: &[f64], tau: &[f64]) -> Result<Factored, HydroError> {
        let g = self.grid;
        let (m, n) = (g.node_unknowns(), self.n());
        let x = &y[..n - 1];
        let mut t = Vec::with_capacity(8 * n);
        g.jacobian(x, &mut t);
        t.push((m, n - 1, -1.0));
        let grad = g.f_gradient(x);
        let arc: Vec<f64> = (0..n).map(|c| self.w[c] * tau[c]).collect();
        factor_with_dense_rows(
            n,
            &t,
            &[(m, &grad), (m + 1, &arc)],
            "pseudo-arclength corrector",
        )
    }

    /// Newton on the arclength system from `y0` along `tau0`, step `ds`;
    /// returns the point and its tangent (oriented along `tau0`).
    fn correct(&self, y0: &[f64], tau0: &[f64], ds: f64) -> Result<Point, HydroError> {
        let g = self.grid;
        let n = self.n();
        let mut y: Vec<f64> = y0.iter().zip(tau0).map(|(a, t)| a + ds * t).collect();
        for it in 0..12 {
            g.check_physical(&y[..n - 1])?;
            let lu = self.matrix(&y, tau0)?;
            let mut rhs = g.residual(&y[..n - 1]);
            rhs.push(g.f_of(&y[..n - 1]) - y[n - 1]);
            let diff: Vec<f64> = y.iter().zip(y0).map(|(a, b)| a - b).collect();
            rhs.push(self.dot(tau0, &diff) - ds);
            rhs.iter_mut().for_each(|v| *v = -*v);
            let dy = lu.solve(&rhs)?;
            y.iter_mut().zip(&dy).for_each(|(a, d)| *a += d);
            let big = dy.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
            if big <= NEWTON_STEP_TOL * 10.0 {
                let mut e = vec![0.0; n];
                e[n - 1] = 1.0;
                let mut tau = lu.solve(&e)?;
                self.normalise(&mut tau);
                if self.dot(&tau, tau0) < 0.0 {
                    tau.iter_mut().for_each(|v| *v = -*v);
                }
                g.check_physical(&y[..n - 1])?;
                return Ok(Point {
                    y,
                    tau,
                    iterations: it + 1,
                });
            }
            if !big.is_finite() || big > 1.0 {
                break;
            }
        }
        Err(HydroError::NoConvergence {
            what: "pseudo-arclength corrector".to_string(),
            rtol: NEWTON_STEP_TOL,
            reason: format!("Newton failed at step {ds:e}"),
        })
    }

    fn point(&self, y: &[f64], s: f64) -> BranchPoint {
        let g = self.grid;
        let x = &y[..self.n() - 1];
        BranchPoint {
            f: y[self.n() - 1],
            a1sq: g.a1sq(x),
            z_thermal: x[g.zt_index()],
            z_min: x.iter().copied().fold(f64::INFINITY, f64::min),
            s,
        }
    }
}

/// Follow the k = 1 branch from its bifurcation at `border`.
///
/// # Errors
/// [`HydroError::Invalid`] for bad options or parameters; as
/// [`bifurcation_point`]; [`HydroError::NoConvergence`] if not even the
/// first point can be computed or the criticality cannot be decided.
pub fn follow_branch(
    p: &HydroParams,
    border: Border,
    opt: &BranchOptions,
) -> Result<Branch, HydroError> {
    opt.check()?;
    let t0 = Instant::now();
    let grid = Grid::new(p, opt.nr, opt.nt)?;
    let bif = bifurcation_point(&grid, border)?;
    let ext = Extended::new(&grid);
    let n = ext.n();
    let mut y: Vec<f64> = grid.from_rows(&bif.rows);
    y.push(bif.f);
    // τ₀ = ξ(r) cos θ on the non-thermal nodes.
    let rows = grid.radial_rows();
    let mut tau = vec![0.0; n];
    for (a, &i) in rows.iter().enumerate() {
        for j in 0..=grid.nt() {
            tau[grid.column(i, j)] = bif.xi[a] * grid.angle(j).cos();
        }
    }
    ext.normalise(&mut tau);
    let mut points = vec![ext.point(&y, 0.0)];
    let mut folds = Vec::new();
    let mut ds = opt.ds0;
    let ds_min = opt.ds0 * 1e-4;
    let mut s = 0.0;
    let mut end = BranchEnd::MaxSteps;
    let mut widest = (0.0, y.clone());
    let mut a1_prev = 0.0;
    let mut steps = 0;
    while steps < opt.max_steps {
        let next = match ext.correct(&y, &tau, ds) {
            Ok(pt) => pt,
            Err(e) => {
                if steps == 0 && ds <= ds_min {
                    return Err(e);
                }
                ds *= 0.5;
                if ds < ds_min {
                    end = BranchEnd::StepUnderflow;
                    break;
                }
                continue;
            }
        };
        steps += 1;
        s += ds;
        let bp = ext.point(&next.y, s);
        // Fold: df/ds changes sign (not on the first step, whose tangent τ₀ has τ_f = 0).
        if steps > 1 && tau[n - 1] * next.tau[n - 1] < 0.0 {
            if let Ok(fold) = locate_fold(&ext, &y, &tau, ds) {
                folds.push(fold);
            }
        }
        let a1 = grid.a1_over_a0(&next.y[..n - 1]);
        let crossed = steps > 1 && a1 * a1_prev < 0.0;
        let f_cross = points.last().map_or(bp.f, |q: &BranchPoint| {
            q.f + (bp.f - q.f) * a1_prev / (a1_prev - a1)
        });
        a1_prev = a1;
        if bp.a1sq > widest.0 {
            widest = (bp.a1sq, next.y.clone());
        }
        points.push(bp);
        y = next.y;
        tau = next.tau;
        if bp.z_min <= 1.0 {
            end = BranchEnd::ClosePacking;
            break;
        }
        if bp.a1sq >= opt.a1sq_max {
            end = BranchEnd::MaxAmplitude;
            break;
        }
        if crossed {
            end = BranchEnd::Reconnected { f: f_cross };
            break;
        }
        if opt.stop_at_fold && !folds.is_empty() {
            end = BranchEnd::MaxSteps;
            break;
        }
        if next.iterations <= 3 {
            ds = (ds * 1.5).min(opt.ds_max);
        } else if next.iterations >= 6 {
            ds *= 0.7;
        }
    }
    let criticality = classify(&bif, &points)?;
    Ok(Branch {
        bifurcation: bif,
        criticality,
        folds,
        end,
        last_x: y[..n - 1].to_vec(),
        widest_x: widest.1[..n - 1].to_vec(),
        points,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Super- or subcritical from the first states of the branch (f − f_b
/// grows like A²: its sign at the first point with a resolvable change).
fn classify(bif: &Bifurcation, points: &[BranchPoint]) -> Result<Criticality, HydroError> {
    let scale = 1e-9 * bif.f;
    let Some(pt) = points
        .iter()
        .skip(1)
        .find(|pt| (pt.f - bif.f).abs() > scale)
    else {
        return Err(HydroError::NoConvergence {
            what: "criticality of the k = 1 bifurcation".to_string(),
            rtol: 1e-9,
            reason: "f does not move away from the bifurcation value along the computed branch"
                .to_string(),
        });
    };
    let inward = match bif.border {
        Border::Low => pt.f > bif.f,
        Border::High => pt.f < bif.f,
    };
    Ok(if inward {
        Criticality::Supercritical
    } else {
        Criticality::Subcritical
    })
}

/// The fold between `y0` (tangent `tau0`) and the point at arclength `ds`:
/// Brent on σ ∈ (0, ds) for `τ_f(σ) = 0`.
fn locate_fold(ext: &Extended, y0: &[f64], tau0: &[f64], ds: f64) -> Result<Fold, HydroError> {
    let n = ext.n();
    let tf = |sigma: f64| -> Result<f64, HydroError> {
        if sigma == 0.0 {
            return Ok(tau0[n - 1]);
        }
        Ok(ext.correct(y0, tau0, sigma)?.tau[n - 1])
    };
    let sigma = brent("fold of f", tf, 0.0, ds, 1e-10 * ds.max(1e-3))?;
    let pt = ext.correct(y0, tau0, sigma)?;
    let bp = ext.point(&pt.y, sigma);
    Ok(Fold {
        f: bp.f,
        a1sq: bp.a1sq,
        z_thermal: bp.z_thermal,
        df_ds: pt.tau[n - 1],
    })
}

/// One side of the existence region of non-symmetric states at fixed (Λ, Ω).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BinodalSide {
    /// The discrete bifurcation f.
    pub bifurcation_f: f64,
    /// Sub- or supercritical.
    pub criticality: Criticality,
    /// The first fold of f, if any.
    pub fold_f: Option<f64>,
    /// The border: the fold (subcritical) or the bifurcation (supercritical);
    /// `None` if subcritical without a located fold.
    pub border_f: Option<f64>,
    /// How the branch ended.
    pub end: String,
}

/// The hydrostatic binodal at fixed (Λ, Ω): both k = 1 branches.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BinodalPoint {
    /// Ω.
    pub omega: f64,
    /// Continuous k = 1 marginal interval.
    pub marginal_f: Option<(f64, f64)>,
    /// Spinodal interval.
    pub spinodal_f: Option<(f64, f64)>,
    /// Low and high sides (`None` where mode k = 1 is stable).
    pub low: Option<BinodalSide>,
    /// The high side.
    pub high: Option<BinodalSide>,
}

/// The existence border of non-symmetric states on each side: the fold
/// where the bifurcation is subcritical, the marginal point where it is
/// supercritical.
///
/// # Errors
/// As [`follow_branch`] (a stable mode k = 1 is not an error: both sides `None`).
pub fn binodal_point(p: &HydroParams, opt: &BranchOptions) -> Result<BinodalPoint, HydroError> {
    let marginal = marginal_interval(p, 1.0, 1e-9)?;
    let spinodal = crate::hydro::spinodal::spinodal(p, 1e-9)?;
    let side = |border| -> Result<Option<BinodalSide>, HydroError> {
        if marginal.is_none() {
            return Ok(None);
        }
        let b = follow_branch(
            p,
            border,
            &BranchOptions {
                stop_at_fold: true,
                ..*opt
            },
        )?;
        let fold_f = b.folds.first().map(|f| f.f);
        Ok(Some(BinodalSide {
            bifurcation_f: b.bifurcation.f,
            criticality: b.criticality,
            fold_f,
            border_f: match b.criticality {
                Criticality::Supercritical => Some(b.bifurcation.f),
                Criticality::Subcritical => fold_f,
            },
            end: b.end.describe(),
        }))
    };
    Ok(BinodalPoint {
        omega: p.omega,
        marginal_f: marginal,
        spinodal_f: spinodal,
        low: side(Border::Low)?,
        high: side(Border::High)?,
    })
}
