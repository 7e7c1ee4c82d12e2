//! Integration tests: hydro2d (2-D steady states, the k = 1 branch, CLI).
use granular_annulus::hydro::annular::{HydroParams, WallSetting, solve_from_f};
use granular_annulus::hydro::stability::marginal_interval;
use granular_annulus::hydro2d::steady::{sample_annular, solve_at_f};
use granular_annulus::hydro2d::{BorderSide, BranchOptions, Grid, follow_branch};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_validate");
const SETTINGS: [WallSetting; 2] = [WallSetting::Main, WallSetting::Swapped];
/// The paper's Λ (Fig. 8).
const LAMBDA: f64 = 81.09;

fn params(omega: f64, lambda: f64, s: WallSetting) -> HydroParams {
    HydroParams::new(omega, lambda, s).unwrap()
}

/// A non-symmetric test field: the annular state times a smooth
/// r- and θ-dependent factor.
fn skewed(grid: &Grid, f: f64) -> Vec<f64> {
    let s = solve_from_f(grid.params(), f, 1e-10).unwrap();
    let om = grid.params().omega();
    grid.sample(
        |r, th| {
            s.z(r)
                * (1.0
                    + 0.1 * (r - 1.0) / (om - 1.0) * th.cos()
                    + 0.05 * ((r - 1.0) / (om - 1.0)).powi(2) * (2.0 * th).cos())
        },
        s.z_thermal(),
    )
}

/// The analytic Jacobian agrees with central differences of the residual
/// (every column, both settings, elastic and inelastic wall) to the
/// difference's truncation error.
#[test]
fn jacobian_matches_finite_differences_of_the_residual() {
    for (s, p) in SETTINGS.into_iter().flat_map(|s| {
        [
            (s, params(2.0, LAMBDA, s)),
            (s, lossy(params(2.0, LAMBDA, s))),
        ]
    }) {
        let g = Grid::new(&p, 6, 5).unwrap();
        let x = skewed(&g, 0.3);
        let mut trip = Vec::new();
        g.jacobian(&x, &mut trip);
        let (m, n) = (g.node_unknowns(), g.unknowns());
        let mut dense = vec![vec![0.0; n]; m];
        for (r, c, v) in trip {
            dense[r][c] += v;
        }
        let scale = dense.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        for c in 0..n {
            let h = 1e-6 * x[c];
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += h;
            xm[c] -= h;
            let (rp, rm) = (g.residual(&xp), g.residual(&xm));
            for r in 0..m {
                let fd = (rp[r] - rm[r]) / (2.0 * h);
                assert!(
                    (dense[r][c] - fd).abs() < 1e-7 * scale,
                    "{s:?} ∂R{r}/∂x{c}: {} vs {fd}",
                    dense[r][c]
                );
            }
        }
        // and ∂f/∂x against differences of f(x)
        let grad = g.f_gradient(&x);
        for (c, gc) in grad.iter().enumerate() {
            let h = 1e-6 * x[c];
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += h;
            xm[c] -= h;
            let fd = (g.f_of(&xp) - g.f_of(&xm)) / (2.0 * h);
            assert!((gc - fd).abs() < 1e-8 * grad.iter().fold(0.0f64, |a, v| a.max(v.abs())));
        }
    }
}

/// The normalisation quadrature integrates 1/Z = const exactly and the
/// solved state satisfies its f to round-off.
#[test]
fn normalisation_holds_to_roundoff() {
    for s in SETTINGS {
        let p = params(3.0, LAMBDA, s);
        let g = Grid::new(&p, 16, 8).unwrap();
        let uniform = g.sample(|_, _| 2.5, 2.5);
        approx::assert_abs_diff_eq!(g.f_of(&uniform), 0.4, epsilon = 1e-15);
        let f = 0.2;
        let st = solve_at_f(
            &g,
            f,
            &sample_annular(&g, &solve_from_f(&p, f, 1e-10).unwrap()),
        )
        .unwrap();
        approx::assert_abs_diff_eq!(g.f_of(&st.x), f, epsilon = 4.0 * f64::EPSILON);
        assert!(st.residual < 1e-9 * g.residual_scale(&st.x), "{s:?}");
    }
}

/// The θ-independent 2-D solution reproduces the (continuous, 1e-11
/// accurate) annular state at second order: the node error falls by ≈ 4
/// per halving of h and Δθ; it is θ-independent to round-off; its
/// full-circle residual (no symmetry) vanishes with the half-domain one;
/// the residual of the solution interpolated on a grid twice as fine is
/// small and itself second order.
#[test]
fn annular_state_is_reproduced_at_second_order() {
    for s in SETTINGS {
        annular_state_at_second_order(params(2.0, LAMBDA, s));
    }
}

/// The same with the inelastic non-thermal wall (μ_w = 0.9, R = 22,
/// β_w = 1.48): the wall face's energy condition keeps the scheme second
/// order against the continuous lossy-wall state, both settings (the
/// fine-grid max residual of the coarsest grid, 0.037 in the main setting,
/// is the wall half cell's first-order error under a nonzero wall
/// gradient; from n = 20 on it is below the elastic bound); the
/// lossy state is not the elastic one (the test could not pass with the
/// wall term dropped).
#[test]
fn annular_state_with_an_inelastic_wall_is_reproduced_at_second_order() {
    for s in SETTINGS {
        let p = lossy(params(2.0, LAMBDA, s));
        annular_state_at_second_order(p);
        let (f, n) = (0.25, 20);
        let g = Grid::new(&p, n, 8).unwrap();
        let cont = solve_from_f(&p, f, 1e-11).unwrap();
        let st = solve_at_f(&g, f, &sample_annular(&g, &cont)).unwrap();
        let elastic = solve_from_f(&params(2.0, LAMBDA, s), f, 1e-11).unwrap();
        let z = g.nodes(&st.x);
        let iw = g.wall_row() * (g.nt() + 1);
        let r_w = g.radius(g.wall_row());
        assert!(
            (z[iw] - elastic.z(r_w)).abs() > 100.0 * (z[iw] - cont.z(r_w)).abs(),
            "{s:?}: lossy {} elastic {} discrete {}",
            cont.z(r_w),
            elastic.z(r_w),
            z[iw]
        );
    }
}

/// `p` with the inelastic wall μ_w = 0.9 at R = 22 (β_w = 1.48).
fn lossy(p: HydroParams) -> HydroParams {
    p.with_wall_loss(granular_annulus::hydro::wall::loss_group(0.9, 22.0).unwrap())
        .unwrap()
}

fn annular_state_at_second_order(p: HydroParams) {
    let s = p.setting();
    {
        let f = 0.25;
        let cont = solve_from_f(&p, f, 1e-11).unwrap();
        let mut errs = Vec::new();
        let mut fine_res = Vec::new();
        let mut fine_max = Vec::new();
        for n in [10usize, 20, 40] {
            let g = Grid::new(&p, n, 8).unwrap();
            let st = solve_at_f(&g, f, &sample_annular(&g, &cont)).unwrap();
            let z = g.nodes(&st.x);
            let mut e: f64 = 0.0;
            for i in 0..=n {
                for j in 0..=g.nt() {
                    let v = z[i * (g.nt() + 1) + j];
                    e = e.max((v - cont.z(g.radius(i))).abs());
                    assert!((v - z[i * (g.nt() + 1)]).abs() < 1e-11 * v, "θ-dependence");
                }
            }
            errs.push(e);
            let scale = g.residual_scale(&st.x);
            assert!(
                g.full_circle_residual(&st.x) < 1e-9 * scale,
                "{s:?} full circle"
            );
            let g2 = Grid::new(&p, 2 * n, 16).unwrap();
            let x2 = g.interpolate_to(&g2, &st.x).unwrap();
            let r2 = g2.residual(&x2);
            let rmax = r2.iter().fold(0.0f64, |a, v| a.max(v.abs())) / scale;
            // area-weighted L1 norm (the integrated flux imbalance): the
            // O(h) truncation error of the half cells at the Neumann wall
            // covers an O(h) area, so this norm is second order
            let w = g2.l2_weights();
            let r1: f64 = r2.iter().zip(&w).map(|(r, w)| r.abs() * w).sum::<f64>() / scale;
            if n > 10 || p.has_elastic_wall() {
                assert!(rmax < 3e-2, "{s:?}: fine-grid max residual {rmax}");
            }
            fine_max.push(rmax);
            fine_res.push(r1);
        }
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!((3.3..4.8).contains(&ratio), "{s:?}: errors {errs:?}");
        }
        assert!(errs[2] < 1e-3, "{s:?}: {errs:?}");
        // The max norm is the wall's half cell (first order there).
        assert!(
            fine_max.windows(2).all(|w| w[0] / w[1] > 1.4),
            "{s:?}: fine-grid max residuals {fine_max:?}"
        );
        assert!(
            fine_res[2] < 2e-2,
            "{s:?}: fine-grid residuals {fine_res:?}"
        );
        assert!(
            fine_res[1] / fine_res[2] > 3.0,
            "{s:?}: fine-grid residuals {fine_res:?}"
        );
    }
}

/// A non-symmetric state (from the branch) satisfies the equation on the
/// full circle without the mirror symmetry.
#[test]
fn branch_state_satisfies_the_full_circle_equation() {
    let p = params(3.0, LAMBDA, WallSetting::Main);
    let opt = BranchOptions::new(16, 12)
        .and_then(|o| o.with_max_steps(8))
        .unwrap();
    let b = follow_branch(&p, BorderSide::Low, &opt).unwrap();
    let g = Grid::new(&p, 16, 12).unwrap();
    assert!(g.a1sq(&b.last_x) > 1e-6);
    let scale = g.residual_scale(&b.last_x);
    assert!(g.full_circle_residual(&b.last_x) < 1e-9 * scale);
    let res = g
        .residual(&b.last_x)
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(res < 1e-9 * scale);
}

/// Issue 6: the A → 0 end of a branch reproduces the marginal f of the
/// hydrostatics layer to discretisation error: the discrete bifurcation
/// f converges to the continuous border at second order, and the branch's
/// f(A₁²/a₀²) extrapolates to the discrete bifurcation f.
#[test]
fn branch_start_reproduces_the_marginal_border() {
    branch_start_at_the_marginal_border(params(3.0, LAMBDA, WallSetting::Main));
}

/// The same with the inelastic wall (μ_w = 0.9, R = 22): the discrete
/// bifurcation converges at second order to the continuous marginal border
/// of the lossy wall (the Robin end of the mode problem), which the wall
/// moves well beyond the discretisation error (0.0558 → 0.0657 at Ω = 4);
/// swapped at Ω = 3, Λ = 1000, where mode k = 1 is unstable with the wall.
#[test]
fn branch_start_reproduces_the_lossy_marginal_border() {
    let main = params(4.0, LAMBDA, WallSetting::Main);
    let elastic = marginal_interval(&main, 1.0, 1e-10).unwrap().unwrap();
    let with_wall = marginal_interval(&lossy(main), 1.0, 1e-10)
        .unwrap()
        .unwrap();
    assert!(with_wall.0 - elastic.0 > 5e-3, "{elastic:?} {with_wall:?}");
    branch_start_at_the_marginal_border(lossy(main));
    branch_start_at_the_marginal_border(lossy(params(3.0, 1000.0, WallSetting::Swapped)));
}

fn branch_start_at_the_marginal_border(p: HydroParams) {
    let (f_lo, _) = marginal_interval(&p, 1.0, 1e-10).unwrap().unwrap();
    let mut errs = Vec::new();
    for (nr, nt) in [(12usize, 8usize), (24, 16), (48, 32)] {
        let opt = BranchOptions::new(nr, nt)
            .and_then(|o| o.with_max_steps(4))
            .and_then(|o| o.with_steps(0.005, 0.005))
            .unwrap();
        let b = follow_branch(&p, BorderSide::Low, &opt).unwrap();
        errs.push((b.bifurcation.f - f_lo).abs());
        // f − f_b ∝ A² near a pitchfork: a linear fit in a1sq through the
        // first states extrapolates to f_b.
        let (p1, p2) = (b.points[1], b.points[2]);
        let slope = (p2.f - p1.f) / (p2.a1sq - p1.a1sq);
        let f0 = p1.f - slope * p1.a1sq;
        assert!(
            (f0 - b.bifurcation.f).abs() < 1e-2 * (p2.f - b.bifurcation.f).abs(),
            "extrapolated {f0} vs {}",
            b.bifurcation.f
        );
        assert!(b.points[0].a1sq < 1e-20);
    }
    for w in errs.windows(2) {
        assert!((3.0..5.0).contains(&(w[0] / w[1])), "errors {errs:?}");
    }
}

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn cli_branch_fields_and_exit_codes() {
    let (code, out, err) = run(&[
        "hydro",
        "branch",
        "--omega",
        "3",
        "--lambda",
        "81.09",
        "--border",
        "low",
        "--nr",
        "12",
        "--ntheta",
        "8",
        "--max-steps",
        "5",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    for k in [
        "bifurcation_f",
        "criticality",
        "fold_f",
        "fold_a1sq",
        "end",
        "branch",
        "seconds",
    ] {
        assert!(v.get(k).is_some(), "missing {k}: {out}");
    }
    let crit = v["criticality"].as_str().unwrap();
    assert!(crit == "subcritical" || crit == "supercritical");
    let br = v["branch"].as_array().unwrap();
    assert_eq!(br.len(), 6);
    for q in br {
        assert!(q["f"].is_f64() && q["a1sq"].is_f64() && q["z_thermal"].is_f64());
    }
    for (bad, name) in [
        (
            vec!["--omega", "1", "--lambda", "81.09", "--border", "low"],
            "--omega",
        ),
        (
            vec!["--omega", "3", "--lambda", "-1", "--border", "low"],
            "--lambda",
        ),
        (
            vec![
                "--omega", "3", "--lambda", "81.09", "--border", "low", "--nr", "2",
            ],
            "--nr",
        ),
        (
            vec![
                "--omega", "3", "--lambda", "81.09", "--border", "low", "--ntheta", "100000",
            ],
            "--ntheta",
        ),
        (
            vec!["--omega", "3", "--lambda", "81.09", "--border", "middle"],
            "--border",
        ),
    ] {
        let mut args = vec!["hydro", "branch"];
        args.extend(bad);
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
    }
    for (bad, name) in [
        (
            vec!["--lambda", "0", "--omega-from", "2", "--omega-to", "3"],
            "--lambda",
        ),
        (
            vec![
                "--lambda",
                "81.09",
                "--omega-from",
                "0.5",
                "--omega-to",
                "3",
            ],
            "--omega",
        ),
        (
            vec!["--lambda", "81.09", "--omega-from", "3", "--omega-to", "2"],
            "--omega-to",
        ),
        (
            vec![
                "--lambda",
                "81.09",
                "--omega-from",
                "2",
                "--omega-to",
                "3",
                "--points",
                "0",
            ],
            "--points",
        ),
    ] {
        let mut args = vec!["hydro", "binodal"];
        args.extend(bad);
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
    }
}

/// Timing probe (not a test): `cargo test --test suite hydro2d_timing -- --ignored --nocapture`.
#[test]
#[ignore]
fn hydro2d_timing_probe() {
    use granular_annulus::hydro2d::sparse::{factor, factor_with_dense_rows};
    use std::time::Instant;
    let p = params(3.0, LAMBDA, WallSetting::Main);
    for (nr, nt) in [(40usize, 32usize), (80, 64)] {
        let g = Grid::new(&p, nr, nt).unwrap();
        let x = skewed(&g, 0.1);
        let (m, n) = (g.node_unknowns(), g.unknowns());
        let t = Instant::now();
        let mut trip = Vec::new();
        g.jacobian(&x, &mut trip);
        let t_asm = t.elapsed().as_secs_f64();
        // square fixed-z_t part plus the identity row for z_t
        let mut sq = trip.clone();
        sq.push((m, m, 1.0));
        let t = Instant::now();
        let lu = factor(n, &sq, "probe").unwrap();
        let t_sparse = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let _ = lu.solve(&vec![1.0; n]).unwrap();
        let t_solve = t.elapsed().as_secs_f64();
        let mut dense = trip.clone();
        for (c, v) in g.f_gradient(&x).into_iter().enumerate() {
            dense.push((m, c, v));
        }
        let t = Instant::now();
        let _ = factor(n, &dense, "probe").unwrap();
        let t_dense = t.elapsed().as_secs_f64();
        let grad = g.f_gradient(&x);
        let t = Instant::now();
        let lu = factor_with_dense_rows(n, &trip, &[(m, &grad)], "probe").unwrap();
        let t_chain = t.elapsed().as_secs_f64();
        // the augmented factorisation solves the dense-row system exactly
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let y = lu.solve(&b).unwrap();
        let mut ay = vec![0.0; n];
        for &(r, c, v) in &dense {
            ay[r] += v * y[c];
        }
        let err = ay
            .iter()
            .zip(&b)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        println!("  chain LU {t_chain:.4}s, |Ay - b| = {err:e}");
        println!(
            "{nr}x{nt}: assemble {t_asm:.4}s, LU sparse {t_sparse:.4}s, solve {t_solve:.5}s, LU with dense row {t_dense:.4}s"
        );
    }
}

/// Issue 6: a fold's f converges at second order under grid refinement
/// (h and Δθ halved together), and the fold met from the other end of the
/// same branch (Ω = 4: the low border's supercritical branch runs to the
/// high border's subcritical fold) is the same state.
#[test]
fn fold_converges_at_second_order_and_is_met_from_both_ends() {
    let p = params(4.0, LAMBDA, WallSetting::Main);
    let mut folds = Vec::new();
    for (nr, nt) in [(12usize, 8usize), (24, 16), (48, 32)] {
        let opt = BranchOptions::new(nr, nt).unwrap().stopping_at_fold(true);
        let b = follow_branch(&p, BorderSide::High, &opt).unwrap();
        assert_eq!(b.criticality.name(), "subcritical");
        let fold = b.folds[0];
        assert!(fold.df_ds.abs() < 1e-6, "df/ds at the fold: {}", fold.df_ds);
        assert!(fold.f > b.bifurcation.f);
        folds.push(fold.f);
        if nr == 24 {
            let low = follow_branch(&p, BorderSide::Low, &opt.stopping_at_fold(true)).unwrap();
            assert_eq!(low.criticality.name(), "supercritical");
            assert!(
                (low.folds[0].f - fold.f).abs() < 1e-8,
                "{} vs {}",
                low.folds[0].f,
                fold.f
            );
        }
    }
    let ratio = (folds[0] - folds[1]) / (folds[1] - folds[2]);
    assert!(
        (3.2..5.0).contains(&ratio),
        "fold f {folds:?}: ratio {ratio}"
    );
}

/// The reusable pattern (symbolic LU once, numeric factorisations after)
/// solves the same bordered system as a one-off factorisation at another
/// state, exactly (the dense rows are exact partial-sum chains): the
/// solution satisfies the original equations to round-off; a matrix of
/// another pattern is a typed error, not a panic.
#[test]
fn pattern_reuse_solves_the_bordered_system_exactly() {
    use granular_annulus::hydro2d::sparse::{Pattern, factor_with_dense_rows};
    let p = params(3.0, LAMBDA, WallSetting::Main);
    let g = Grid::new(&p, 12, 8).unwrap();
    let (m, n) = (g.node_unknowns(), g.unknowns());
    let mut t0 = Vec::new();
    g.jacobian(&vec![2.0; n], &mut t0);
    let pattern = Pattern::new(n, &t0, &[m], "test").unwrap();
    let x = skewed(&g, 0.1);
    let mut t = Vec::new();
    g.jacobian(&x, &mut t);
    let grad = g.f_gradient(&x);
    let b: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin()).collect();
    let y = pattern.factor(&t, &[&grad]).unwrap().solve(&b).unwrap();
    let y1 = factor_with_dense_rows(n, &t, &[(m, &grad)], "test")
        .unwrap()
        .solve(&b)
        .unwrap();
    let mut ay = vec![0.0; n];
    for &(r, c, v) in &t {
        ay[r] += v * y[c];
    }
    ay[m] = grad.iter().zip(&y).map(|(a, b)| a * b).sum();
    let scale = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 0..n {
        assert!((ay[i] - b[i]).abs() < 1e-9 * (1.0 + b[i].abs()), "row {i}");
        assert!((y[i] - y1[i]).abs() < 1e-10 * scale, "unknown {i}");
    }
    assert_eq!(pattern.factorizations(), 1);
    assert!(pattern.factor(&t[1..], &[&grad]).is_err());
    assert!(pattern.factor(&t, &[]).is_err());
}

/// Ω = 3 (both bifurcations supercritical): the branch from the low border
/// passes through the pitchfork at the high border (a_1 changes sign, and
/// df/ds with it) and ends there as a reconnection, not a fold.
#[test]
fn supercritical_arc_reconnects_without_a_fold() {
    let p = params(3.0, LAMBDA, WallSetting::Main);
    let opt = BranchOptions::new(12, 8).unwrap();
    let b = follow_branch(&p, BorderSide::Low, &opt).unwrap();
    assert!(b.folds.is_empty(), "folds {:?}", b.folds);
    let high = follow_branch(&p, BorderSide::High, &opt).unwrap();
    match b.end {
        granular_annulus::hydro2d::BranchEnd::Reconnected { f } => {
            let fb = high.bifurcation.f;
            assert!(
                (f - fb).abs() < 1e-3 * fb,
                "reconnected at {f}, high border {fb}"
            );
        }
        e => panic!("end {e:?}"),
    }
}
