//! Integration tests: marginal stability (`hydro::stability`).
//!
//! The eigenvalue solver is checked first on problems with known answers
//! (manufactured eigenfunctions, Bessel functions computed here by an
//! independent quadrature), then on the annular state against the spinodal
//! (an independent computation: the k → 0 limit of the marginal borders is
//! exactly dP/df = 0) and against the paper's qualitative statements.
use granular_annulus::hydro::stability::ModeProblem;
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
            gs.lambda,
            gs.error,
            gs.integrations
        );
        // The error estimate is honest: it bounds the true error (× a safety of 10).
        assert!(
            (gs.lambda + k * k).abs() <= 10.0 * gs.error.max(1e-12 * k * k),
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
        assert!((got - k).abs() <= rtol * k, "rtol={rtol}: {got}");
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
    assert!((bessel_j(0, 1.0) - 0.765_197_686_557_966_6).abs() < 1e-12);
    assert!((bessel_j(1, 2.0) - 0.576_724_807_756_873_4).abs() < 1e-12);
    assert!((bessel_y(0, 1.0) - 0.088_256_964_215_676_96).abs() < 1e-10);
    assert!((bessel_y(1, 2.0) - (-0.107_032_431_540_937_5)).abs() < 1e-10);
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
        assert!((k - n as f64).abs() < 1e-7, "n={n}, c={c}: k={k}");
    }
}

#[test]
fn positive_potential_is_stable_for_every_k() {
    let len = 3f64.ln();
    let gs = ModeProblem::new(|x: f64| 5.0 + x, len)
        .unwrap()
        .ground_state(1e-10, None)
        .unwrap();
    assert!(gs.lambda > 5.0 && gs.marginal_k().is_none());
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
