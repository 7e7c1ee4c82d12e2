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
//! Each corrector is a chord Newton iteration on the bordered matrix, which
//! is factorised afresh (numeric LU only: the sparsity pattern and its
//! symbolic factorisation are fixed, [`super::sparse::Pattern`]) whenever
//! an update shrinks by less than [`CHORD_RATE`]; the tangent solves the
//! exact matrix at the converged state by iterative refinement. A fold of f
//! is a sign change of `τ_f = df/ds` (not at a crossing of the annular
//! state, where `a_1/a_0` changes sign and the branch ends as reconnected);
//! it is located by regula falsi (Illinois) on the arclength from the last
//! point before it, to `|df/ds| ≤` [`FOLD_DFDS_TOL`]. The bifurcation is
//! supercritical when the branch enters the linearly unstable interval
//! (f > f_low at the low border, f < f_high at the high border), else
//! subcritical.
//!
//! # References
//! H. B. Keller, in *Applications of Bifurcation Theory* (Academic Press,
//! 1977), pp. 359–384 (pseudo-arclength); E. L. Allgower and K. Georg,
//! *Introduction to Numerical Continuation Methods* (SIAM, 2003), ch. 8;
//! the paper, Section II (marginal stability) and eq. (spectral).
use super::bifurcation::{Bifurcation, BorderSide, bifurcation_point};
use super::grid::Grid;
use super::sparse::{Factored, Pattern};
use super::steady::NEWTON_STEP_TOL;
use crate::InvalidParameter;
use crate::hydro::{HydroError, HydroParams};
use std::time::Instant;

/// Sub- or supercritical.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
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
    /// Stopped after the first fold (as asked).
    Fold,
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
            BranchEnd::Fold => "stopped at the first fold".to_string(),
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

/// Continuation options, valid by construction: build them with
/// [`BranchOptions::new`] (or take the [`Default`]) and the `with_*` setters,
/// each of which checks what it sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOptions {
    /// Radial intervals.
    nr: usize,
    /// Angular intervals on [0, π].
    nt: usize,
    /// First step (W-norm, i.e. RMS change of Z).
    ds0: f64,
    /// Largest step.
    ds_max: f64,
    /// Largest number of steps.
    max_steps: usize,
    /// Stop when `A_1²/a_0²` exceeds this.
    a1sq_max: f64,
    /// Stop after the first fold.
    stop_at_fold: bool,
}

impl Default for BranchOptions {
    fn default() -> Self {
        Self {
            nr: 40,
            nt: 32,
            ds0: 0.01,
            ds_max: 0.25,
            max_steps: 300,
            a1sq_max: 2.0,
            stop_at_fold: false,
        }
    }
}

impl BranchOptions {
    /// The default options on an `nr × nt` grid.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] if `nr` or `nt` is outside
    /// [`grid::NR_MIN`](crate::hydro2d::grid::NR_MIN) … [`grid::N_MAX`](crate::hydro2d::grid::N_MAX).
    pub fn new(nr: usize, nt: usize) -> Result<Self, HydroError> {
        crate::hydro2d::grid::check_size(nr, nt)?;
        Ok(Self {
            nr,
            nt,
            ..Self::default()
        })
    }

    /// Set the first and the largest step: `1e-6 ≤ ds0 ≤ 1`, `ds0 ≤ ds_max ≤ 10`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] naming the step and its range.
    pub fn with_steps(self, ds0: f64, ds_max: f64) -> Result<Self, HydroError> {
        InvalidParameter::check_in(crate::Param::Ds0, ds0, 1e-6, 1.0, "1e-6 ≤ ds0 ≤ 1")?;
        InvalidParameter::check_in(crate::Param::DsMax, ds_max, ds0, 10.0, "ds0 ≤ ds_max ≤ 10")?;
        Ok(Self {
            ds0,
            ds_max,
            ..self
        })
    }

    /// Set the largest step: `ds0 ≤ ds_max ≤ 10`.
    ///
    /// # Errors
    /// As [`BranchOptions::with_steps`].
    pub fn with_ds_max(self, ds_max: f64) -> Result<Self, HydroError> {
        self.with_steps(self.ds0, ds_max)
    }

    /// Set the largest number of steps: `1 ≤ max_steps ≤ 100 000`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] outside that range.
    pub fn with_max_steps(self, max_steps: usize) -> Result<Self, HydroError> {
        if !(1..=100_000).contains(&max_steps) {
            return Err(InvalidParameter::new(
                crate::Param::MaxSteps,
                max_steps,
                "1 ≤ max steps ≤ 100000",
            )
            .into());
        }
        Ok(Self { max_steps, ..self })
    }

    /// Set where the branch stops in `A_1²/a_0²`: `1e-8 ≤ a1sq_max ≤ 4`.
    ///
    /// # Errors
    /// [`HydroError::Invalid`] outside that range.
    pub fn with_a1sq_max(self, a1sq_max: f64) -> Result<Self, HydroError> {
        InvalidParameter::check_in(
            crate::Param::A1sqMax,
            a1sq_max,
            1e-8,
            4.0,
            "1e-8 ≤ A1²/a0² max ≤ 4",
        )?;
        Ok(Self { a1sq_max, ..self })
    }

    /// Stop after the first fold (or not).
    #[must_use]
    pub fn stopping_at_fold(self, stop_at_fold: bool) -> Self {
        Self {
            stop_at_fold,
            ..self
        }
    }

    /// Radial intervals.
    pub fn nr(&self) -> usize {
        self.nr
    }
    /// Angular intervals on [0, π].
    pub fn nt(&self) -> usize {
        self.nt
    }
    /// First step.
    pub fn ds0(&self) -> f64 {
        self.ds0
    }
    /// Largest step.
    pub fn ds_max(&self) -> f64 {
        self.ds_max
    }
    /// Largest number of steps.
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }
    /// Where the branch stops in `A_1²/a_0²`.
    pub fn a1sq_max(&self) -> f64 {
        self.a1sq_max
    }
    /// Whether the branch stops after its first fold.
    pub fn stops_at_fold(&self) -> bool {
        self.stop_at_fold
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
    /// Wall time of locating the discrete bifurcation point (s).
    pub bifurcation_seconds: f64,
    /// Numeric LU factorisations of the continuation matrix (one symbolic).
    pub factorizations: usize,
    /// Wall time of those factorisations (s).
    pub factor_seconds: f64,
}

/// The chord corrector refactorises when an update is larger than this
/// fraction of the previous one.
pub const CHORD_RATE: f64 = 0.1;
/// The tangent's iterative refinement stops when the correction is below
/// this fraction of its largest component.
pub const TANGENT_RTOL: f64 = 1e-12;
/// A step converging in at most this many chord solves with at most one
/// refactorisation lets the next step grow (three or more shrink it).
pub const CHORD_EASY_SOLVES: usize = 8;
/// Growth factor of an easy step.
pub const DS_GROWTH: f64 = 2.0;
/// Largest number of linear solves of one corrector.
pub const CHORD_MAX_SOLVES: usize = 24;

/// The extended system on one grid.
struct Extended<'a> {
    grid: &'a Grid,
    w: Vec<f64>,
    /// The fixed pattern of the bordered matrix (symbolic LU done once).
    pattern: Pattern,
}

/// One converged continuation point.
struct Point {
    y: Vec<f64>,
    tau: Vec<f64>,
    /// Linear solves of the corrector.
    solves: usize,
    /// Numeric factorisations done by the corrector.
    refreshes: usize,
    /// The last factorised bordered matrix, if this corrector factorised
    /// one (else the caller's is still the latest): the next corrector
    /// starts with it.
    lu: Option<Factored>,
}

impl<'a> Extended<'a> {
    fn new(grid: &'a Grid) -> Result<Self, HydroError> {
        let mut w = grid.l2_weights();
        w.push(1.0);
        let n = w.len();
        let m = grid.node_unknowns();
        let mut t = Vec::with_capacity(6 * n);
        grid.jacobian(&vec![2.0; n - 1], &mut t);
        t.push((m, n - 1, -1.0));
        let pattern = Pattern::new(n, &t, &[m, m + 1], "pseudo-arclength corrector")?;
        Ok(Self { grid, w, pattern })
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
        let mut t = Vec::with_capacity(6 * n);
        g.jacobian(x, &mut t);
        t.push((m, n - 1, -1.0));
        let mut grad_y = g.f_gradient(x);
        grad_y.push(0.0);
        let arc: Vec<f64> = (0..n).map(|c| self.w[c] * tau[c]).collect();
        self.pattern.factor(&t, &[&grad_y, &arc])
    }

    /// The tangent at `y` (arclength row `tau0`): `A(y) τ = e_f`, solved by
    /// iterative refinement with the factorised matrix `lu` of a nearby
    /// state (residual with the exact `A(y)`), until the correction is below
    /// [`TANGENT_RTOL`]; `None` if the refinement does not contract fast.
    fn tangent(
        &self,
        y: &[f64],
        tau0: &[f64],
        lu: &Factored,
    ) -> Result<Option<Vec<f64>>, HydroError> {
        let g = self.grid;
        let (m, n) = (g.node_unknowns(), self.n());
        let x = &y[..n - 1];
        let mut t = Vec::with_capacity(6 * n);
        g.jacobian(x, &mut t);
        let grad = g.f_gradient(x);
        let apply = |v: &[f64]| -> Vec<f64> {
            let mut out = vec![0.0; n];
            for &(r, c, a) in &t {
                out[r] += a * v[c];
            }
            out[m] = grad.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() - v[n - 1];
            out[m + 1] = (0..n).map(|c| self.w[c] * tau0[c] * v[c]).sum();
            out
        };
        let mut e = vec![0.0; n];
        e[n - 1] = 1.0;
        let mut tau = lu.solve(&e)?;
        let mut prev = f64::INFINITY;
        for _ in 0..8 {
            let av = apply(&tau);
            let r: Vec<f64> = e.iter().zip(&av).map(|(a, b)| a - b).collect();
            let d = lu.solve(&r)?;
            tau.iter_mut().zip(&d).for_each(|(a, b)| *a += b);
            let size = d.iter().fold(0.0, |q: f64, v| q.max(v.abs()));
            let scale = tau.iter().fold(0.0, |q: f64, v| q.max(v.abs()));
            if size <= TANGENT_RTOL * scale {
                return Ok(Some(tau));
            }
            if prev.is_finite() && (size.is_nan() || size >= CHORD_RATE * prev) {
                return Ok(None);
            }
            prev = size;
        }
        Ok(None)
    }

    /// Newton on the arclength system from `y0` along `tau0`, step `ds`,
    /// from the predictor `y0 + ds τ0`, starting with the matrix `lu0`;
    /// returns the point and its tangent (oriented along `tau0`).
    fn correct(
        &self,
        y0: &[f64],
        tau0: &[f64],
        ds: f64,
        lu0: Option<&Factored>,
    ) -> Result<Point, HydroError> {
        let start: Vec<f64> = y0.iter().zip(tau0).map(|(a, t)| a + ds * t).collect();
        self.correct_from(y0, tau0, ds, start, lu0)
    }

    /// As [`Self::correct`], from the starting guess `start`: a chord
    /// (modified) Newton iteration
    ///
    /// ```text
    /// A δy = −(R, f(x) − f, ⟨τ₀, y − y₀⟩_W − ds),  A ≈ [∂R/∂x 0 ; ∂f/∂x −1 ; (Wτ₀)ᵀ]
    /// ```
    /// with `A` the matrix `lu0` (factorised at a nearby state) or factorised
    /// afresh whenever an update shrinks by less than [`CHORD_RATE`], until
    /// `max |δy| ≤ 10 NEWTON_STEP_TOL` (the same fixed point as full Newton:
    /// only the iteration matrix differs). The tangent solves the exact
    /// `A(y) τ = e_f` at the converged state ([`Self::tangent`]).
    ///
    /// If the iteration with `lu0` fails, it is repeated once from `start`
    /// with a matrix factorised there.
    fn correct_from(
        &self,
        y0: &[f64],
        tau0: &[f64],
        ds: f64,
        start: Vec<f64>,
        lu0: Option<&Factored>,
    ) -> Result<Point, HydroError> {
        match lu0 {
            Some(_) => self
                .chord(y0, tau0, ds, start.clone(), lu0)
                .or_else(|_| self.chord(y0, tau0, ds, start, None)),
            None => self.chord(y0, tau0, ds, start, None),
        }
    }

    /// The chord iteration of [`Self::correct_from`].
    fn chord(
        &self,
        y0: &[f64],
        tau0: &[f64],
        ds: f64,
        start: Vec<f64>,
        lu0: Option<&Factored>,
    ) -> Result<Point, HydroError> {
        let g = self.grid;
        let n = self.n();
        let tol = NEWTON_STEP_TOL * 10.0;
        let mut y = start;
        let mut own: Option<Factored> = None;
        let mut refreshes = 0;
        let mut prev = f64::INFINITY;
        for it in 0..CHORD_MAX_SOLVES {
            g.check_physical(&y[..n - 1])?;
            if own.is_none() && lu0.is_none() {
                own = Some(self.matrix(&y, tau0)?);
                refreshes += 1;
            }
            let lu = own.as_ref().or(lu0).expect("a matrix");
            let mut rhs = g.residual(&y[..n - 1]);
            rhs.push(g.f_of(&y[..n - 1]) - y[n - 1]);
            let diff: Vec<f64> = y.iter().zip(y0).map(|(a, b)| a - b).collect();
            rhs.push(self.dot(tau0, &diff) - ds);
            rhs.iter_mut().for_each(|v| *v = -*v);
            let dy = lu.solve(&rhs)?;
            y.iter_mut().zip(&dy).for_each(|(a, d)| *a += d);
            let big = dy.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
            if big <= tol {
                g.check_physical(&y[..n - 1])?;
                let (mut tau, lu) = match self.tangent(&y, tau0, lu)? {
                    Some(t) => (t, own),
                    None => {
                        // factorised at y itself: the direct solve is the tangent
                        let fresh = self.matrix(&y, tau0)?;
                        refreshes += 1;
                        let mut e = vec![0.0; n];
                        e[n - 1] = 1.0;
                        let t = fresh.solve(&e)?;
                        (t, Some(fresh))
                    }
                };
                self.normalise(&mut tau);
                if self.dot(&tau, tau0) < 0.0 {
                    tau.iter_mut().for_each(|v| *v = -*v);
                }
                return Ok(Point {
                    y,
                    tau,
                    solves: it + 1,
                    refreshes,
                    lu,
                });
            }
            if !big.is_finite() || big > 1.0 {
                break;
            }
            if big > CHORD_RATE * prev {
                g.check_physical(&y[..n - 1])?;
                own = Some(self.matrix(&y, tau0)?);
                refreshes += 1;
                prev = f64::INFINITY;
            } else {
                prev = big;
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
    border: BorderSide,
    opt: &BranchOptions,
) -> Result<Branch, HydroError> {
    let t0 = Instant::now();
    let grid = Grid::new(p, opt.nr(), opt.nt())?;
    let bif = bifurcation_point(&grid, border)?;
    let bifurcation_seconds = t0.elapsed().as_secs_f64();
    let ext = Extended::new(&grid)?;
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
    let mut ds = opt.ds0();
    let ds_min = opt.ds0() * 1e-4;
    let mut s = 0.0;
    let mut end = BranchEnd::MaxSteps;
    let mut widest = (0.0, y.clone());
    let mut a1_prev = 0.0;
    let mut steps = 0;
    let mut lu: Option<Factored> = None;
    let mut last_refreshes = 0;
    while steps < opt.max_steps() {
        // Reuse the last matrix only while it still gives a fast chord
        // iteration; else factorise at the predictor straight away.
        let reuse = if last_refreshes == 0 {
            lu.as_ref()
        } else {
            None
        };
        let next = match ext.correct(&y, &tau, ds, reuse) {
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
        // Reconnection: a_1/a_0 changes sign (the branch passed through the
        // pitchfork of the annular state; df/ds changes sign there too, which
        // is not a fold).
        let a1 = grid.a1_over_a0(&next.y[..n - 1]);
        let crossed = steps > 1 && a1 * a1_prev < 0.0;
        let f_cross = points.last().map_or(bp.f, |q: &BranchPoint| {
            q.f + (bp.f - q.f) * a1_prev / (a1_prev - a1)
        });
        // Fold: df/ds changes sign (not on the first step, whose tangent τ₀ has τ_f = 0).
        if steps > 1 && !crossed && tau[n - 1] * next.tau[n - 1] < 0.0 {
            folds.push(locate_fold(&ext, &y, &tau, lu.as_ref(), ds, &next)?);
        }
        a1_prev = a1;
        if bp.a1sq > widest.0 {
            widest = (bp.a1sq, next.y.clone());
        }
        points.push(bp);
        y = next.y;
        tau = next.tau;
        if next.lu.is_some() {
            lu = next.lu;
        }
        last_refreshes = next.refreshes;
        if bp.z_min <= 1.0 {
            end = BranchEnd::ClosePacking;
            break;
        }
        if bp.a1sq >= opt.a1sq_max() {
            end = BranchEnd::MaxAmplitude;
            break;
        }
        if crossed {
            end = BranchEnd::Reconnected { f: f_cross };
            break;
        }
        if opt.stops_at_fold() && !folds.is_empty() {
            end = BranchEnd::Fold;
            break;
        }
        if next.refreshes <= 1 && next.solves <= CHORD_EASY_SOLVES {
            ds = (ds * DS_GROWTH).min(opt.ds_max());
        } else if next.refreshes >= 3 {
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
        bifurcation_seconds,
        factorizations: ext.pattern.factorizations(),
        factor_seconds: ext.pattern.factor_seconds(),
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
        BorderSide::Low => pt.f > bif.f,
        BorderSide::High => pt.f < bif.f,
    };
    Ok(if inward {
        Criticality::Supercritical
    } else {
        Criticality::Subcritical
    })
}

/// A fold is located when `|df/ds|` (W-unit tangent) is below this. Near
/// the fold `f(σ) ≈ f* − κ(σ − σ*)²/2` and `df/ds ≈ −κ(σ − σ*)`, so the
/// error of f is `(df/ds)²/(2κ)`: below 1e-16 for κ ≥ 1e-4 (the fold f is
/// located to round-off; κ ≈ 1e-2 on the Λ = 81.09 branches).
pub const FOLD_DFDS_TOL: f64 = 1e-10;

/// The fold between `y0` (tangent `tau0`) and the point `end` at
/// arclength `ds`: regula falsi (Illinois) on σ ∈ (0, ds) for
/// `τ_f(σ) = 0`, each corrector warm-started from the nearest state
/// already computed (tangent predictor onto the hyperplane
/// `⟨τ₀, y − y₀⟩_W = σ`).
///
/// # References
/// M. Dowell and P. Jarratt, BIT 11, 168 (1971) (Illinois method).
fn locate_fold(
    ext: &Extended,
    y0: &[f64],
    tau0: &[f64],
    lu_y0: Option<&Factored>,
    ds: f64,
    end: &Point,
) -> Result<Fold, HydroError> {
    let n = ext.n();
    let mut tried: Vec<(f64, Point)> = Vec::new();
    let mut latest: Option<Factored> = None;
    let (mut a, mut fa) = (0.0, tau0[n - 1]);
    let (mut b, mut fb) = (ds, end.tau[n - 1]);
    for _ in 0..60 {
        let mut sigma = b - fb * (b - a) / (fb - fa);
        if !(sigma > a.min(b) && sigma < a.max(b)) {
            sigma = 0.5 * (a + b);
        }
        // the nearest state already computed: (σ, y, τ)
        let mut near: (f64, &[f64], &[f64]) = (0.0, y0, tau0);
        for (sk, pk) in std::iter::once((ds, end)).chain(tried.iter().map(|(s, p)| (*s, p))) {
            if (sk - sigma).abs() < (near.0 - sigma).abs() {
                near = (sk, &pk.y, &pk.tau);
            }
        }
        let scale = (sigma - near.0) / ext.dot(tau0, near.2);
        let start: Vec<f64> = near
            .1
            .iter()
            .zip(near.2)
            .map(|(y, t)| y + scale * t)
            .collect();
        let lu = latest.as_ref().or(end.lu.as_ref()).or(lu_y0);
        let mut pt = ext.correct_from(y0, tau0, sigma, start, lu)?;
        if pt.lu.is_some() {
            latest = pt.lu.take();
        }
        let fs = pt.tau[n - 1];
        if fs.abs() <= FOLD_DFDS_TOL || (b - a).abs() <= 1e-13 * ds {
            let bp = ext.point(&pt.y, sigma);
            return Ok(Fold {
                f: bp.f,
                a1sq: bp.a1sq,
                z_thermal: bp.z_thermal,
                df_ds: fs,
            });
        }
        if fs * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = sigma;
        fb = fs;
        tried.push((sigma, pt));
    }
    Err(HydroError::NoConvergence {
        what: "fold of f".to_string(),
        rtol: FOLD_DFDS_TOL,
        reason: "regula falsi on df/ds did not converge in 60 correctors".to_string(),
    })
}
