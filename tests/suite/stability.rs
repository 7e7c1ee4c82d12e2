//! Integration tests: marginal stability (`hydro::stability`).
//!
//! The eigenvalue solver is checked first on problems with known answers
//! (manufactured eigenfunctions, Bessel functions computed here by an
//! independent quadrature), then on the annular state against the spinodal
//! (an independent computation: the k → 0 limit of the marginal borders is
//! exactly dP/df = 0) and against the paper's qualitative statements.
use granular_annulus::hydro::sturm::ModeProblem;
use std::f64::consts::{FRAC_PI_2, PI};

// ---------------------------------------------------------------------------
// Manufactured eigenfunction
// ---------------------------------------------------------------------------

/// `Γ(x) = sin(ax) exp(g(x))`, `a = π/(2L)`, `g = c(1 − cos 2ax)`: positive on
/// `(0, L]`, `Γ(0) = 0`, `Γ'(L) = 0`, so it is the ground state of
/// `−Γ'' + WΓ = −k²Γ` with
///
/// ```text
/// W = −k² + Γ''/Γ = −k² − a² + 8a²c cos²(ax) + 4a²c cos(2ax) + 4a²c² sin²(2ax).
/// ```
/// `c > 0` piles the eigenfunction against the Neumann end, `c < 0` against
/// the Dirichlet end; `|c|` large gives |W| ~ 4a²c², a deep narrow well.
fn manufactured(k: f64, c: f64, len: f64) -> impl Fn(f64) -> f64 {
    let a = FRAC_PI_2 / len;
    move |x: f64| {
        let (s2, c2) = (2.0 * a * x).sin_cos();
        let c1 = (a * x).cos();
        -k * k - a * a
            + 8.0 * a * a * c * c1 * c1
            + 4.0 * a * a * c * c2
            + 4.0 * a * a * c * c * s2 * s2
    }
}

#[test]
fn manufactured_eigenfunction_returns_its_k() {
    let len = 1.5f64.ln();
    for &(k, c) in &[
        (1.0, 0.0),
        (7.0, 3.0),
        (7.0, -3.0),
        (40.0, 30.0),
        (2.5, -30.0),
        (300.0, 120.0),
    ] {
        let w = manufactured(k, c, len);
        let p = ModeProblem::new(&w, len).unwrap();
        let gs = p.ground_state(1e-10, None).unwrap();
        let got = gs.marginal_k().expect("λ0 < 0");
        assert!(
            (got - k).abs() <= 1e-9 * k,
            "k={k}, c={c}: got {got} (λ0 = {}, est. error {:e}, {} integrations)",
            gs.eig,
            gs.error,
            gs.integrations
        );
        // The error estimate is honest: it bounds the true error (× a safety of 10).
        assert!(
            (gs.eig + k * k).abs() <= 10.0 * gs.error.max(1e-12 * k * k),
            "k={k}, c={c}"
        );
    }
}

/// A well as deep as the annular state's at Λ = 1e6 (|W| ~ 1e7): the answer
/// converges as the tolerance is tightened, and the error estimate tracks it.
#[test]
fn manufactured_deep_well_converges_with_tolerance() {
    let len = 1.5f64.ln();
    let (k, c) = (900.0, -400.0);
    let w = manufactured(k, c, len);
    let p = ModeProblem::new(&w, len).unwrap();
    let mut previous = f64::NAN;
    for &rtol in &[1e-4, 1e-6, 1e-8, 1e-10] {
        let got = p.ground_state(rtol, None).unwrap().marginal_k().unwrap();
        approx::assert_relative_eq!(got, k, max_relative = rtol);
        if previous.is_finite() {
            assert!((got - previous).abs() <= 2.0 * (previous - k).abs().max(rtol * k));
        }
        previous = got;
    }
}

// ---------------------------------------------------------------------------
// Bessel: V ≡ −c² in r, i.e. W(x) = −c² e^{2x}
// ---------------------------------------------------------------------------

/// Composite Simpson rule with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// `J_n(x) = (1/π)∫₀^π cos(nτ − x sin τ) dτ` (DLMF 10.9.2).
fn bessel_j(n: i32, x: f64) -> f64 {
    simpson(|t| (n as f64 * t - x * t.sin()).cos(), 0.0, PI, 4000) / PI
}

/// `Y_n(x) = (1/π)∫₀^π sin(x sin τ − nτ) dτ − (1/π)∫₀^∞ (e^{nt} + (−1)ⁿ e^{−nt}) e^{−x sinh t} dt`
/// (DLMF 10.9.7 at integer order).
fn bessel_y(n: i32, x: f64) -> f64 {
    let nf = n as f64;
    let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
    let first = simpson(|t| (x * t.sin() - nf * t).sin(), 0.0, PI, 4000) / PI;
    let t_max = (60.0 / x).asinh() + 2.0;
    let second = simpson(
        |t| ((nf * t).exp() + sign * (-nf * t).exp()) * (-x * t.sinh()).exp(),
        0.0,
        t_max,
        20000,
    ) / PI;
    first - second
}

/// Derivatives by `C_n' = (C_{n−1} − C_{n+1})/2` (DLMF 10.6.1).
fn bessel_jp(n: i32, x: f64) -> f64 {
    0.5 * (bessel_j(n - 1, x) - bessel_j(n + 1, x))
}
fn bessel_yp(n: i32, x: f64) -> f64 {
    0.5 * (bessel_y(n - 1, x) - bessel_y(n + 1, x))
}

/// Γ = J_n(cr)Y_n(c) − Y_n(cr)J_n(c) vanishes at r = 1; Γ'(Ω) = 0 is this cross product.
fn cross(n: i32, c: f64, omega: f64) -> f64 {
    bessel_jp(n, c * omega) * bessel_y(n, c) - bessel_yp(n, c * omega) * bessel_j(n, c)
}

#[test]
fn bessel_oracle_reproduces_tabulated_values() {
    // Abramowitz & Stegun Table 9.1.
    approx::assert_abs_diff_eq!(bessel_j(0, 1.0), 0.765_197_686_557_966_6, epsilon = 1e-12);
    approx::assert_abs_diff_eq!(bessel_j(1, 2.0), 0.576_724_807_756_873_4, epsilon = 1e-12);
    approx::assert_abs_diff_eq!(bessel_y(0, 1.0), 0.088_256_964_215_676_96, epsilon = 1e-10);
    approx::assert_abs_diff_eq!(
        bessel_y(1, 2.0),
        (-0.107_032_431_540_937_5),
        epsilon = 1e-10
    );
}

/// For integer order n, the smallest c > 0 at which the Bessel cross product
/// vanishes is where mode n is marginal; the solver fed W = −c² e^{2x} must
/// return k = n.
#[test]
fn constant_potential_in_r_is_bessel() {
    let omega = 2.0f64;
    let len = omega.ln();
    for &n in &[1, 3] {
        // Scan for the first sign change of the cross product, then bisect.
        let mut a = 0.05;
        let fa0 = cross(n, a, omega);
        let mut b = a;
        loop {
            b += 0.05;
            assert!(b < 30.0, "no root");
            if cross(n, b, omega).signum() != fa0.signum() {
                break;
            }
            a = b;
        }
        let mut fa = cross(n, a, omega);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            let fm = cross(n, m, omega);
            if fm.signum() == fa.signum() {
                a = m;
                fa = fm;
            } else {
                b = m;
            }
        }
        let c = 0.5 * (a + b);
        let w = move |x: f64| -c * c * (2.0 * x).exp();
        let gs = ModeProblem::new(w, len)
            .unwrap()
            .ground_state(1e-11, None)
            .unwrap();
        let k = gs.marginal_k().unwrap();
        approx::assert_abs_diff_eq!(k, n as f64, epsilon = 1e-7);
    }
}

#[test]
fn positive_potential_is_stable_for_every_k() {
    let len = 3f64.ln();
    let gs = ModeProblem::new(|x: f64| 5.0 + x, len)
        .unwrap()
        .ground_state(1e-10, None)
        .unwrap();
    assert!(gs.eig > 5.0 && gs.marginal_k().is_none());
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(ModeProblem::new(|_x: f64| 1.0, 0.0).is_err());
    assert!(ModeProblem::new(|_x: f64| f64::NAN, 1.0).is_err());
    let p = ModeProblem::new(|_x: f64| -4.0, 1.0).unwrap();
    for bad in [0.0, -1e-3, f64::NAN, 0.5] {
        let e = p.ground_state(bad, None).unwrap_err();
        assert!(e.is_invalid_input(), "{e}");
    }
}

// ---------------------------------------------------------------------------
// The annular state
// ---------------------------------------------------------------------------

use granular_annulus::hydro::annular::{self, HydroParams, WallSetting};
use granular_annulus::hydro::stability::{self, mode_coefficient};
use granular_annulus::hydro::{HydroError, spinodal};

/// Lowest eigenvalue of the second-order finite-difference matrix of
/// `−Γ'' + WΓ` on `N` intervals (`Γ_0 = 0`, ghost-point Neumann `Γ_{N+1} =
/// Γ_{N−1}`), by bisection on the Sturm count of the symmetrised
/// tridiagonal matrix — no ODE integrator, no Prüfer angle.
fn fd_lowest_eigenvalue(w: &dyn Fn(f64) -> f64, len: f64, n: usize, lo: f64, hi: f64) -> f64 {
    let h = len / n as f64;
    let diag: Vec<f64> = (1..=n).map(|i| 2.0 / (h * h) + w(i as f64 * h)).collect();
    // Off-diagonal squares: 1/h⁴ except the last pair, (1/h²)(2/h²).
    let off2 = |i: usize| {
        if i == n - 1 {
            2.0 / h.powi(4)
        } else {
            1.0 / h.powi(4)
        }
    };
    let count_below = |lambda: f64| {
        let mut count = 0;
        let mut d = diag[0] - lambda;
        if d < 0.0 {
            count += 1;
        }
        for (i, &di) in diag.iter().enumerate().take(n).skip(1) {
            let prev = if d == 0.0 { 1e-300 } else { d };
            d = di - lambda - off2(i) / prev;
            if d < 0.0 {
                count += 1;
            }
        }
        count
    };
    let (mut a, mut b) = (lo, hi);
    assert!(count_below(a) == 0 && count_below(b) >= 1, "bad FD bracket");
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if count_below(m) >= 1 { b = m } else { a = m }
    }
    0.5 * (a + b)
}

/// The Prüfer eigenvalue of a real annular state (Ω = 1.5, Λ = 1e4, an
/// unstable and a stable state, both settings) agrees with an independent
/// finite-difference/Sturm-bisection eigenvalue, Richardson-extrapolated.
#[test]
fn prufer_eigenvalue_matches_finite_differences_on_annular_states() {
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        let p = HydroParams::new(1.5, 1e4, setting).unwrap();
        for &z_el in &[5.0, 1.2] {
            let state = annular::solve_from_z_elastic(&p, z_el, 1e-11).unwrap();
            let gs = stability::ground_state(&state, 1e-10, None).unwrap();
            let w = mode_coefficient(&state);
            let len = 1.5f64.ln();
            let (lo, hi) = (gs.eig - 50.0, gs.eig + 50.0);
            let l1 = fd_lowest_eigenvalue(&w, len, 4000, lo, hi);
            let l2 = fd_lowest_eigenvalue(&w, len, 8000, lo, hi);
            let richardson = (4.0 * l2 - l1) / 3.0;
            assert!(
                (gs.eig - richardson).abs() <= 1e-5 * gs.eig.abs().max(1.0),
                "{setting:?} z_el={z_el}: Prüfer {} vs FD {richardson} (N=4000: {l1}, 8000: {l2})",
                gs.eig
            );
            // The FD error really is second order: the extrapolation moved it.
            assert!((l2 - richardson).abs() < (l1 - richardson).abs());
        }
    }
}

/// Paper Fig. 3 inset and Section II: the negative-compressibility
/// (spinodal) interval contains the marginal-stability interval of k = 1,
/// f1 < f_min < f_max < f2, on a grid of (Λ, Ω), both settings. The
/// spinodal is an independent computation (roots of ∂z_t/∂z_Ω from the
/// variational equations of the annular state).
#[test]
fn spinodal_contains_marginal_interval() {
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        for &(omega, lambda) in &[(1.5, 1e4), (1.5, 1e5), (3.0, 1e4), (1.2, 3e4)] {
            let p = HydroParams::new(omega, lambda, setting).unwrap();
            let (f1, f2) = spinodal::spinodal(&p, 1e-9)
                .unwrap()
                .expect("spinodal exists");
            let (fmin, fmax) = stability::marginal_interval(&p, 1.0, 1e-9)
                .unwrap()
                .expect("k = 1 is unstable somewhere");
            assert!(
                f1 < fmin && fmin < fmax && fmax < f2,
                "{setting:?} Ω={omega} Λ={lambda}: spinodal ({f1}, {f2}), marginal ({fmin}, {fmax})"
            );
        }
    }
}

/// As k → 0 the marginal condition becomes ∂z_t/∂z_Ω = 0, i.e. ∂P/∂f = 0:
/// the marginal borders converge to the spinodal borders, quadratically in k.
#[test]
fn marginal_borders_tend_to_spinodal_as_k_vanishes() {
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        let p = HydroParams::new(1.5, 1e4, setting).unwrap();
        let (f1, f2) = spinodal::spinodal(&p, 1e-11).unwrap().unwrap();
        let gap = |k: f64| {
            let (a, b) = stability::marginal_interval(&p, k, 1e-11).unwrap().unwrap();
            ((a - f1) / f1).abs().max(((b - f2) / f2).abs())
        };
        let (g2, g3) = (gap(1e-2), gap(1e-3));
        assert!(
            g3 < 1e-6,
            "{setting:?}: borders at k = 1e-3 off the spinodal by {g3:e}"
        );
        // quadratic: 10× smaller k, ~100× smaller gap
        assert!(
            g3 < 0.03 * g2,
            "{setting:?}: gap {g2:e} (k=1e-2) → {g3:e} (k=1e-3)"
        );
    }
}

/// Paper Section IV, Fig. 9: the swapped setting's k = 1 instability
/// interval is narrower than the main setting's at the same (Λ, Ω).
#[test]
fn swapped_setting_interval_is_narrower() {
    for &(omega, lambda) in &[(1.5, 1e4), (3.0, 1e4), (1.5, 1e5)] {
        let width = |s| {
            let p = HydroParams::new(omega, lambda, s).unwrap();
            let (a, b) = stability::marginal_interval(&p, 1.0, 1e-8)
                .unwrap()
                .unwrap();
            b - a
        };
        let (main, swapped) = (width(WallSetting::Main), width(WallSetting::Swapped));
        assert!(
            swapped < main,
            "Ω={omega} Λ={lambda}: main {main}, swapped {swapped}"
        );
    }
}

/// Paper Fig. 2: the instability interval is largest for k = 1 and the
/// intervals of k = 1, 2, ... are nested, empty beyond k_max; the interval of
/// a k just below k_max surrounds the f of the maximum (k_max by Brent
/// minimisation, the interval by root finding: two different algorithms).
#[test]
fn intervals_are_nested_and_close_at_kmax() {
    let p = HydroParams::new(1.5, 1e4, WallSetting::Main).unwrap();
    let km = stability::kmax(&p, 1e-9).unwrap();
    let mut previous = (0.0, f64::INFINITY);
    let mut k = 1.0;
    while k < km.k {
        let (a, b) = stability::marginal_interval(&p, k, 1e-9).unwrap().unwrap();
        assert!(
            a > previous.0 && b < previous.1,
            "k={k}: ({a}, {b}) not inside {previous:?}"
        );
        previous = (a, b);
        k += 1.0;
    }
    assert!(
        stability::marginal_interval(&p, k, 1e-9).unwrap().is_none(),
        "k={k} > k_max"
    );
    let (a, b) = stability::marginal_interval(&p, km.k * (1.0 - 1e-4), 1e-10)
        .unwrap()
        .unwrap();
    assert!(
        a < km.f && km.f < b && (b - a) < 0.05 * km.f,
        "({a}, {b}) around {}",
        km.f
    );
    assert!(
        stability::marginal_interval(&p, km.k * (1.0 + 1e-6), 1e-10)
            .unwrap()
            .is_none()
    );
}

/// Paper Fig. 2 inset: k_max ∝ Λ^½ at large Λ (Ω = 1.5): the local log-log
/// slopes approach ½ monotonically and k_max/√Λ settles.
#[test]
fn kmax_scales_as_sqrt_lambda() {
    let lambdas = [1e4, 5e4, 1e5, 1e6];
    let fit =
        granular_annulus::hydro::scaling::kmax_scaling(1.5, WallSetting::Main, &lambdas, 1e-8)
            .unwrap();
    let dev: Vec<f64> = fit.local_slopes.iter().map(|s| (s - 0.5).abs()).collect();
    assert!(
        dev.windows(2).all(|w| w[1] < w[0]),
        "slopes {:?}",
        fit.local_slopes
    );
    assert!(dev[dev.len() - 1] < 0.01, "slopes {:?}", fit.local_slopes);
    let ratio: Vec<f64> = fit.points.iter().map(|(l, k, _)| k / l.sqrt()).collect();
    assert!(
        (ratio[3] / ratio[2] - 1.0).abs() < 0.02,
        "k_max/√Λ = {ratio:?}"
    );
    // The straight-line fit reproduces the points to within 1 mode.
    for &(l, k, _) in &fit.points {
        approx::assert_abs_diff_eq!(fit.a + fit.b * l.sqrt(), k, epsilon = 1.0);
    }
}

/// At Λ = 1e6 (|W| ~ 1e7) k(f) converges as the tolerances are tightened:
/// each result is within its requested accuracy of the tightest one.
#[test]
fn marginal_k_converges_at_lambda_1e6() {
    let p = HydroParams::new(1.5, 1e6, WallSetting::Main).unwrap();
    let k_at = |rtol: f64| {
        let state = annular::solve_from_z_elastic(&p, 5.0, (0.1 * rtol).max(1e-14)).unwrap();
        stability::marginal_k(&state, rtol)
            .unwrap()
            .expect("unstable state")
    };
    let reference = k_at(1e-12);
    for &rtol in &[1e-4, 1e-6, 1e-8, 1e-10] {
        let k = k_at(rtol);
        assert!(
            (k - reference).abs() <= rtol * reference,
            "rtol={rtol}: {k} vs {reference}"
        );
    }
}

/// A state with no negative-compressibility (the paper's MD example Ω = 2,
/// Λ = 81.09, f = 0.356) is stable for every k.
#[test]
fn papers_md_example_is_stable() {
    let p = HydroParams::new(2.0, 81.09, WallSetting::Main).unwrap();
    let state = annular::solve_from_f(&p, 0.356, 1e-10).unwrap();
    assert_eq!(stability::marginal_k(&state, 1e-10).unwrap(), None);
    assert_eq!(stability::marginal_interval(&p, 1.0, 1e-8).unwrap(), None);
    assert_eq!(stability::kmax(&p, 1e-8).unwrap().k, 0.0);
}

#[test]
fn physical_bad_inputs_are_typed_errors() {
    let p = HydroParams::new(1.5, 1e4, WallSetting::Main).unwrap();
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = stability::marginal_interval(&p, k, 1e-8).unwrap_err();
        assert!(
            e.is_invalid_input()
                && e.invalid_parameter().map(|p| &p.param) == Some(&granular_annulus::Param::K),
            "{e}"
        );
    }
    for rtol in [0.0, 1e-20, 0.5, f64::NAN] {
        assert!(stability::kmax(&p, rtol).unwrap_err().is_invalid_input());
    }
    let e =
        granular_annulus::hydro::scaling::kmax_scaling(1.5, WallSetting::Main, &[1e4, 1e4], 1e-6)
            .unwrap_err();
    assert!(e.is_invalid_input(), "{e}");
    let e =
        granular_annulus::hydro::scaling::kmax_scaling(1.5, WallSetting::Main, &[1e4, -3.0], 1e-6)
            .unwrap_err();
    assert!(
        e.is_invalid_input()
            && e.invalid_parameter().map(|p| &p.param) == Some(&granular_annulus::Param::Lambda),
        "{e}"
    );
}

/// An accuracy the eigenvalue cannot reach is a typed error, not a number:
/// the manufactured well piled against the Dirichlet end (k = 2.5, c = −30)
/// has an error estimate ~1e-11 at the smallest ODE tolerance, so 1e-13 is
/// out of reach; at Λ = 1e6 a request at the round-off floor gives either
/// the right value or the typed error.
#[test]
fn unreachable_accuracy_is_a_typed_error() {
    let len = 1.5f64.ln();
    let w = manufactured(2.5, -30.0, len);
    match ModeProblem::new(&w, len).unwrap().ground_state(1e-13, None) {
        Err(HydroError::NoConvergence { .. }) => {}
        other => panic!("expected NoConvergence, got {other:?}"),
    }
    let p = HydroParams::new(1.5, 1e6, WallSetting::Main).unwrap();
    let state = annular::solve_from_z_elastic(&p, 5.0, 1e-14).unwrap();
    let reference = stability::marginal_k(&state, 1e-11).unwrap().unwrap();
    match stability::marginal_k(&state, 1e-14) {
        Ok(Some(k)) => assert!(
            (k - reference).abs() <= 1e-11 * reference,
            "{k} vs {reference}"
        ),
        Err(HydroError::NoConvergence { .. }) => {}
        other => panic!("expected a value or NoConvergence, got {other:?}"),
    }
}

/// Near the critical point (an independent computation of the `hydro`
/// layer: where the spinodal interval shrinks to a point) the instability
/// interval of k → 0 is far narrower than the scan spacing; k_max must still
/// be found just above Λ_c, grow like (Λ − Λ_c)^½ (k² ∝ −λ0 is linear in the
/// distance from the critical point) and vanish just below Λ_c.
#[test]
fn kmax_switches_on_at_the_critical_point() {
    use granular_annulus::hydro::critical;
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        let c = critical::critical_point(1.5, setting, 1e-10).unwrap();
        let at = |factor: f64| {
            let p = HydroParams::new(1.5, c.lambda_c * factor, setting).unwrap();
            stability::kmax(&p, 1e-9).unwrap()
        };
        let (k3, k2, below) = (at(1.001), at(1.01), at(0.99));
        assert!(k3.k > 0.0 && k2.k < 1.0, "{setting:?}: {k3:?} {k2:?}");
        assert!(
            (k3.f - c.f_c).abs() < 0.01 * c.f_c,
            "{setting:?}: {k3:?} vs f_c = {}",
            c.f_c
        );
        let ratio = k2.k / k3.k;
        assert!(
            (ratio / 10f64.sqrt() - 1.0).abs() < 0.05,
            "{setting:?}: k ratio {ratio}"
        );
        assert_eq!(below.k, 0.0, "{setting:?} below Λ_c: {below:?}");
        // There is no room for k = 1 so close to the critical point.
        let p = HydroParams::new(1.5, c.lambda_c * 1.01, setting).unwrap();
        assert!(
            stability::marginal_interval(&p, 1.0, 1e-8)
                .unwrap()
                .is_none()
        );
    }
}

/// Near the round-off floor every request ends in a value within its
/// accuracy or a typed NoConvergence — never a panic or a silent number.
#[test]
fn tolerances_near_roundoff_give_value_or_typed_error() {
    let len = 1.5f64.ln();
    for &(k, c) in &[(7.0, -3.0), (2.5, -30.0), (300.0, 120.0), (900.0, -400.0)] {
        let w = manufactured(k, c, len);
        let p = ModeProblem::new(&w, len).unwrap();
        for &rtol in &[1e-12, 3e-13, 1e-13, 1e-14] {
            match p.ground_state(rtol, None) {
                Ok(gs) => {
                    let got = gs.marginal_k().unwrap();
                    assert!(
                        (got - k).abs() <= 10.0 * rtol * k,
                        "k={k} c={c} rtol={rtol}: {got}"
                    );
                }
                Err(HydroError::NoConvergence { .. }) => {}
                Err(e) => panic!("k={k} c={c} rtol={rtol}: unexpected {e}"),
            }
        }
    }
}

/// Work-precision: the borders and k_max at a requested rtol agree with a
/// tight reference of the same code (rtol = 1e-11) to within rtol, both
/// settings, a small and a large Λ.
#[test]
fn borders_meet_their_requested_accuracy() {
    for &(omega, lambda, setting) in &[
        (1.5, 1e4, WallSetting::Main),
        (3.0, 1e5, WallSetting::Swapped),
    ] {
        let p = HydroParams::new(omega, lambda, setting).unwrap();
        let reference = stability::stability_borders(&p, 1.0, 1e-11).unwrap();
        let (a0, b0) = reference.interval.unwrap();
        for &rtol in &[1e-4, 1e-6, 1e-8] {
            let got = stability::stability_borders(&p, 1.0, rtol).unwrap();
            let (a, b) = got.interval.unwrap();
            let label = format!("{setting:?} Ω={omega} Λ={lambda} rtol={rtol}");
            approx::assert_relative_eq!(a, a0, max_relative = rtol);
            approx::assert_relative_eq!(b, b0, max_relative = rtol);
            let (k, k0) = (got.kmax.k, reference.kmax.k);
            approx::assert_relative_eq!(k, k0, max_relative = rtol);
            // The f of the maximum is only known to ~√rtol (k is stationary there).
            let (f, f0) = (got.kmax.f, reference.kmax.f);
            assert!(
                (f - f0).abs() <= 10.0 * rtol.sqrt() * f0,
                "{label}: f(k_max) {f} vs {f0}"
            );
        }
    }
}

/// Extreme states: in the very dilute limit (z_Ω = 1e4, Λ = 1) W is tiny,
/// so λ0 = k0² + ⟨W⟩ to first order (k0 = π/(2 ln Ω), ⟨W⟩ the average of W
/// over sin²(k0 x), computed here by Simpson's rule; the second-order term
/// is below |W|²/(λ1 − λ0) ~ 1e-12); near close packing (z_Ω = Z*(1 + 1e-6))
/// and at Λ = 1e6 the eigenvalue is still computed, and agrees between two
/// tolerances. Ω = 1.01 and 20, both settings.
#[test]
fn extreme_states_are_computed() {
    use granular_annulus::hydro::constitutive::Z_STAR;
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        for &omega in &[1.01, 20.0] {
            let len = f64::ln(omega);
            let k0 = FRAC_PI_2 / len;
            let p = HydroParams::new(omega, 1.0, setting).unwrap();
            let state = annular::solve_from_z_elastic(&p, 1e4, 1e-12).unwrap();
            let w = mode_coefficient(&state);
            let weight = |x: f64| (k0 * x).sin().powi(2);
            let mean_w =
                simpson(|x| w(x) * weight(x), 0.0, len, 2000) / simpson(weight, 0.0, len, 2000);
            let first_order = k0 * k0 + mean_w;
            let gs = stability::ground_state(&state, 1e-10, None).unwrap();
            assert!(
                (gs.eig - first_order).abs() <= 1e-9 * first_order,
                "{setting:?} Ω={omega}: λ0 = {} vs k0² + ⟨W⟩ = {first_order} (⟨W⟩ = {mean_w:e})",
                gs.eig
            );
            for &(lambda, z_el) in &[
                (1e6, Z_STAR * (1.0 + 1e-6)),
                (1e6, 1e4),
                (1.0, Z_STAR * (1.0 + 1e-6)),
            ] {
                let p = HydroParams::new(omega, lambda, setting).unwrap();
                let at = |rtol: f64| {
                    let s = annular::solve_from_z_elastic(&p, z_el, 0.1 * rtol).unwrap();
                    stability::ground_state(&s, rtol, None).unwrap().eig
                };
                let (l6, l10) = (at(1e-6), at(1e-10));
                assert!(
                    l10.is_finite() && (l6 - l10).abs() <= 1e-6 * l10.abs().max(1.0),
                    "{setting:?} Ω={omega} Λ={lambda} z_el={z_el}: {l6} vs {l10}"
                );
            }
        }
    }
}

/// Wells far deeper than any annular state's (|W| ~ 2e8, width ~ 1/45 of
/// the interval, the eigenfunction piled against either end): k to 1e-6,
/// including a small k = 5 on top of the deep well.
#[test]
fn manufactured_extreme_wells() {
    let len = 1.5f64.ln();
    for &(k, c) in &[
        (3000.0, -2000.0),
        (3000.0, 2000.0),
        (5.0, -2000.0),
        (5.0, 3000.0),
    ] {
        let w = manufactured(k, c, len);
        let gs = ModeProblem::new(&w, len)
            .unwrap()
            .ground_state(1e-6, None)
            .unwrap();
        let got = gs.marginal_k().unwrap();
        approx::assert_relative_eq!(got, k, max_relative = 1e-6);
    }
}

// ---------------------------------------------------------------------------
// The temperature-jump wall: spinodal and marginal borders
// ---------------------------------------------------------------------------

/// The jump pressure `P(f)` of the Knudsen-layer model at R (d).
fn jump_pressure_of_f(p: &granular_annulus::hydro::HydroParams, r_unit: f64, f: f64) -> f64 {
    granular_annulus::hydro::model::solve_jump_from_f(p, f, r_unit, 1e-12)
        .unwrap()
        .pressure
}

/// The jump model's spinodal (E₀ = 0 of the mode problem with the
/// linearised jump) lies on the extrema of its own pressure P_jump(f), an
/// independent computation (a parabola through five states on each
/// border): a local maximum at the dilute border, a local minimum at the
/// dense one, to the stencil's O(δ²) error (0.7–2.4e-5 relative at
/// δ = 2e-3 f, 4× less at δ/2: measured when written); it is not the ideal-wall
/// spinodal; and it contains the jump model's k = 1 interval. Main
/// setting Ω = 5, Λ = 81.09; swapped Ω = 5, Λ = 300; main with the
/// inelastic wall μ_w = 0.95 (R = 22 throughout).
#[test]
fn jump_spinodal_is_where_the_jump_pressure_turns() {
    use granular_annulus::hydro::stability::{ThermalEnd, marginal_interval_with, spinodal_with};
    use granular_annulus::hydro::{HydroParams, WallSetting, wall};
    let r_unit = 22.0;
    let cases = [
        HydroParams::new(5.0, 81.09, WallSetting::Main).unwrap(),
        HydroParams::new(5.0, 300.0, WallSetting::Swapped).unwrap(),
        HydroParams::new(4.0, 81.09, WallSetting::Main)
            .unwrap()
            .with_wall_loss(wall::loss_group(0.95, r_unit).unwrap())
            .unwrap(),
    ];
    for p in cases {
        let end = ThermalEnd::Jump { r_unit };
        let (f1, f2) = spinodal_with(&p, 1e-10, end).unwrap().unwrap();
        let (i1, _) = spinodal_with(&p, 1e-10, ThermalEnd::Ideal)
            .unwrap()
            .unwrap();
        assert!((f1 - i1).abs() > 1e-3, "{p:?}: jump {f1} vs ideal {i1}");
        for (fb, is_max) in [(f1, true), (f2, false)] {
            let d = 2e-3 * fb;
            let pr: Vec<f64> = (-2..=2)
                .map(|j| jump_pressure_of_f(&p, r_unit, fb + j as f64 * d))
                .collect();
            // Least-squares parabola on the symmetric stencil j = −2 … 2.
            let b = (-2.0 * pr[0] - pr[1] + pr[3] + 2.0 * pr[4]) / (10.0 * d);
            let c = (2.0 * pr[0] - pr[1] - 2.0 * pr[2] - pr[3] + 2.0 * pr[4]) / (14.0 * d * d);
            let vertex = fb - b / (2.0 * c);
            assert_eq!(c < 0.0, is_max, "{p:?} f = {fb}: curvature {c}");
            assert!(
                (vertex / fb - 1.0).abs() < 5e-5,
                "{p:?}: extremum of P_jump at {vertex}, spinodal border {fb}"
            );
        }
        let (m1, m2) = marginal_interval_with(&p, 1.0, 1e-10, end)
            .unwrap()
            .unwrap();
        assert!(
            f1 < m1 && m2 < f2,
            "{p:?}: spinodal ({f1}, {f2}) vs k = 1 ({m1}, {m2})"
        );
    }
}
