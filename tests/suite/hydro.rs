//! Integration tests: granular hydrostatics (annular state, spinodal,
//! critical point; extreme parameters; the paper's Fig. 1 caption; CLI).
use granular_annulus::hydro::annular::{
    HydroParams, WallSetting, f_of_z_elastic, f_range, sensitivities, solve_from_f,
    solve_from_z_elastic, z_elastic_of_f, z_elastic_search,
};
use granular_annulus::hydro::constitutive::Z_STAR;
use granular_annulus::hydro::critical::critical_point;
use granular_annulus::hydro::spinodal::{dp_df, spinodal};
use granular_annulus::hydro::{AnnularState, HydroError};
use granular_annulus::tol::close_rel;
use granular_annulus::units::N_CLOSE;
use std::f64::consts::PI;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_validate");
const SETTINGS: [WallSetting; 2] = [WallSetting::Main, WallSetting::Swapped];

fn params(omega: f64, lambda: f64, s: WallSetting) -> HydroParams {
    HydroParams::new(omega, lambda, s).unwrap()
}

/// Issue 2: f(z_Ω) is monotone. Shown on 60 states spaced in ln(z_Ω − Z*)
/// over the whole search range, for Λ ∈ {1, 1e2, 1e4, 1e6} and
/// Ω ∈ {1.01, 1.5, 5, 20}, both settings: f strictly decreases and the
/// variational ∂f/∂z_Ω is negative at every state.
#[test]
fn f_of_z_elastic_is_strictly_decreasing_over_the_domain() {
    for s in SETTINGS {
        for omega in [1.01, 1.5, 5.0, 20.0] {
            for lambda in [1.0, 1e2, 1e4, 1e6] {
                let p = params(omega, lambda, s);
                let (lo, hi) = z_elastic_search(&p);
                let (xl, xh) = ((lo - Z_STAR).ln(), (hi - Z_STAR).ln());
                let mut prev = f64::INFINITY;
                for i in 0..60 {
                    let z = Z_STAR + (xl + (xh - xl) * i as f64 / 59.0).exp();
                    let sens = sensitivities(&p, z, 1e-8, false).unwrap();
                    assert!(
                        sens.f < prev,
                        "{s:?} Ω={omega} Λ={lambda}: f not decreasing at z={z}"
                    );
                    assert!(
                        sens.df < 0.0,
                        "{s:?} Ω={omega} Λ={lambda}: ∂f/∂z ≥ 0 at z={z}"
                    );
                    prev = sens.f;
                }
            }
        }
    }
}

/// Relative agreement of a quantity at rtol 1e-6 and 1e-10 (issue 2:
/// converges as the tolerance tightens), with 1e-10 vs 1e-12 tighter still.
fn assert_converges(what: &str, g: impl Fn(f64) -> Result<f64, HydroError>) {
    let (a, b, c) = (g(1e-6).unwrap(), g(1e-10).unwrap(), g(1e-12).unwrap());
    assert!(
        a.is_finite() && b.is_finite() && c.is_finite(),
        "{what}: not finite"
    );
    assert!(
        close_rel(a, c, 1e-5),
        "{what}: rtol 1e-6 gives {a}, 1e-12 gives {c}"
    );
    assert!(
        close_rel(b, c, 1e-8),
        "{what}: rtol 1e-10 gives {b}, 1e-12 gives {c}"
    );
}

fn state_quantities(p: &HydroParams, z: f64, what: &str) {
    assert_converges(&format!("{what} f"), |r| f_of_z_elastic(p, z, r));
    assert_converges(&format!("{what} z_t"), |r| {
        Ok(solve_from_z_elastic(p, z, r)?.z_thermal())
    });
    assert_converges(&format!("{what} P"), |r| {
        Ok(solve_from_z_elastic(p, z, r)?.pressure())
    });
}

/// Λ = 1 and 1e6, Ω = 1.01 and 20, z_Ω next to Z* and at 1e4: every
/// corner converges under tolerance refinement (none errors here).
#[test]
fn extreme_parameters_converge_as_tolerance_tightens() {
    for s in SETTINGS {
        for (omega, lambda) in [
            (1.01, 1.0),
            (1.01, 1e6),
            (20.0, 1.0),
            (20.0, 1e6),
            (1.5, 1e4),
        ] {
            let p = params(omega, lambda, s);
            for z in [Z_STAR * (1.0 + 1e-6), Z_STAR * 1.01, 1.0, 10.0, 1e4] {
                state_quantities(&p, z, &format!("{s:?} Ω={omega} Λ={lambda} z_Ω={z}"));
            }
        }
    }
}

/// f at (just inside) both ends of `f_range` inverts to a state with that f,
/// and 0.1 % outside is a typed invalid-input error naming `--f`.
#[test]
fn f_near_both_ends_of_the_range() {
    for s in SETTINGS {
        for (omega, lambda) in [(1.01, 1.0), (20.0, 1e6), (1.5, 1e4)] {
            let p = params(omega, lambda, s);
            let (fmin, fmax) = f_range(&p, 1e-11).unwrap();
            assert!(
                0.0 < fmin && fmin < fmax && fmax < 1.0 / Z_STAR,
                "{s:?} Ω={omega} Λ={lambda}"
            );
            for f in [fmin * (1.0 + 1e-6), fmax * (1.0 - 1e-6)] {
                assert_converges(&format!("{s:?} z_Ω(f={f})"), |r| z_elastic_of_f(&p, f, r));
                let st = solve_from_f(&p, f, 1e-10).unwrap();
                assert!(close_rel(st.f(), f, 1e-8));
            }
            for f in [fmin * 0.999, fmax * 1.001] {
                let e = solve_from_f(&p, f, 1e-10).unwrap_err();
                assert!(
                    e.is_invalid_input()
                        && e.invalid_parameter().map(|p| &p.param)
                            == Some(&granular_annulus::Param::F),
                    "{e}"
                );
            }
        }
    }
}

/// Spinodal borders converge under tolerance refinement at large Λ, both
/// settings, and where the spinodal would reach past the densest state the
/// answer is a typed error, not a number.
#[test]
fn spinodal_borders_converge_or_fail_typed() {
    for s in SETTINGS {
        for (omega, lambda) in [(1.5, 1e6), (5.0, 1e4), (1.5, 1e4)] {
            let p = params(omega, lambda, s);
            let b = |r| spinodal(&p, r).map(|x| x.expect("spinodal exists"));
            assert_converges(&format!("{s:?} Ω={omega} Λ={lambda} f1"), |r| Ok(b(r)?.0));
            assert_converges(&format!("{s:?} Ω={omega} Λ={lambda} f2"), |r| Ok(b(r)?.1));
        }
    }
    // Swapped, Ω = 20, Λ = 1e4: ∂P/∂f < 0 down to z_Ω = Z*(1 + 1e-6).
    let p = params(20.0, 1e4, WallSetting::Swapped);
    assert!(dp_df(&p, Z_STAR * (1.0 + 1e-6), 1e-10).unwrap() < 0.0);
    assert!(matches!(
        spinodal(&p, 1e-8),
        Err(HydroError::Unresolvable { .. })
    ));
}

/// The swapped setting's spinodal is narrower than the main one (the paper's
/// Fig. 9 shows this for the marginal curves), on a grid of (Λ, Ω).
#[test]
fn swapped_spinodal_is_narrower_than_main() {
    for (omega, lambda) in [(1.5, 1e4), (1.5, 1e6), (3.0, 1e4), (5.0, 1e2), (5.0, 1e6)] {
        let (a1, a2) = spinodal(&params(omega, lambda, WallSetting::Main), 1e-8)
            .unwrap()
            .unwrap();
        let (b1, b2) = spinodal(&params(omega, lambda, WallSetting::Swapped), 1e-8)
            .unwrap()
            .unwrap();
        assert!(
            b2 - b1 < a2 - a1,
            "Ω={omega} Λ={lambda}: swapped ({b1},{b2}) vs main ({a1},{a2})"
        );
    }
}

/// At the critical point ∂P/∂f = 0 and ∂²P/∂f² = 0: P(f) from plain solves
/// is flat to third order around f_c (centred second difference ≪ the
/// first-order change over the same step).
#[test]
fn critical_point_is_an_inflection_of_p_of_f_with_zero_slope() {
    for s in SETTINGS {
        let c = critical_point(1.5, s, 1e-10).unwrap();
        let p = params(1.5, c.lambda_c, s);
        let pf = |f: f64| solve_from_f(&p, f, 1e-12).unwrap().pressure();
        let d = 1e-2 * c.f_c;
        let (pm, p0, pp) = (pf(c.f_c - d), pf(c.f_c), pf(c.f_c + d));
        assert!(close_rel(p0, c.p_c, 1e-9));
        // generic smooth P: slope·d ~ 1e-2 P; at the critical point the
        // change is cubic: ~ (1e-2)³ relative
        assert!(
            ((pp - pm) / 2.0).abs() < 1e-5 * p0,
            "{s:?}: slope {}",
            (pp - pm) / (2.0 * d)
        );
        assert!((pp - 2.0 * p0 + pm).abs() < 1e-6 * p0, "{s:?}: curvature");
        assert!(
            pp > p0 && p0 > pm,
            "{s:?}: P must still increase through f_c"
        );
    }
}

/// The paper's Fig. 1 caption: Ω = 2, Λ = 81.09, z_Ω = 2.351, N = 1250,
/// R_int = 22, f = 0.356, μ = 0.92. Pins what is mutually consistent:
/// * Λ = (2π/3)(1 − μ)R_int² = 81.09498 (exact arithmetic), = 81.09 as quoted;
/// * f = N/(π n_c R_int²(Ω² − 1)) = 0.2373144 (exact arithmetic);
/// * the hydrostatic f(z_Ω) over the caption's rounding z_Ω ∈ [2.3505, 2.3515]
///   brackets the N-based f, whereas the quoted 0.356 is f(Ω² − 1)/2 = ∫ r/z dr
///   (the ordinate of the paper's Fig. 3), not f: f = 0.356 read literally
///   needs z_Ω = 1.4593.
#[test]
fn fig1_caption_consistency() {
    let (omega, lambda, z_omega, n, r_int, mu) = (2.0, 81.09, 2.351, 1250.0, 22.0, 0.92);
    let lambda_mu = 2.0 * PI / 3.0 * (1.0 - mu) * r_int * r_int;
    assert!(
        (lambda_mu - 81.094_978_364_664_5).abs() < 1e-9,
        "{lambda_mu}"
    );
    assert!(
        (lambda_mu - lambda).abs() < 0.005,
        "quoted Λ is Λ(μ, R_int) to its 4 digits"
    );
    let f_n = n / (PI * N_CLOSE * r_int * r_int * (omega * omega - 1.0));
    approx::assert_abs_diff_eq!(f_n, 0.237_314_435_012_823_7, epsilon = 1e-13);
    let p = params(omega, lambda, WallSetting::Main);
    let f_at = |z: f64| f_of_z_elastic(&p, z, 1e-12).unwrap();
    let (f_hi, f_mid, f_lo) = (f_at(z_omega - 5e-4), f_at(z_omega), f_at(z_omega + 5e-4));
    assert!(
        f_lo < f_n && f_n < f_hi,
        "N-based f {f_n} outside f(z_Ω ± 5e-4) = ({f_lo}, {f_hi})"
    );
    assert!(close_rel(f_mid, f_n, 5e-5), "f(2.351) = {f_mid} vs {f_n}");
    let half = f_mid * (omega * omega - 1.0) / 2.0;
    approx::assert_abs_diff_eq!(half, 0.356, epsilon = 5e-4);
    let z = z_elastic_of_f(&p, 0.356, 1e-12).unwrap();
    approx::assert_abs_diff_eq!(z, 1.4593, epsilon = 1e-4);
    // the two Λ values move f(z_Ω) by 1.7e-5 relative, and z_Ω(f_N) stays
    // 2.351 to the caption's digits for both
    let p_mu = params(omega, lambda_mu, WallSetting::Main);
    let s2 = f_of_z_elastic(&p_mu, z_omega, 1e-12).unwrap();
    assert!(
        close_rel(s2, f_mid, 3e-5) && !close_rel(s2, f_mid, 1e-5),
        "{s2} vs {f_mid}"
    );
    for q in [&p, &p_mu] {
        let z = z_elastic_of_f(q, f_n, 1e-12).unwrap();
        approx::assert_abs_diff_eq!(z, z_omega, epsilon = 5e-4);
    }
}

/// Solver statistics of a fixed case (regression record: a change of the
/// step control or of the right-hand side shows up here).
#[test]
fn solver_statistics_snapshot() {
    let p = params(2.0, 81.09, WallSetting::Main);
    let s: AnnularState = solve_from_z_elastic(&p, 2.351, 1e-10).unwrap();
    let sens = sensitivities(&params(1.5, 1e4, WallSetting::Swapped), 2.0, 1e-10, true).unwrap();
    insta::with_settings!({prepend_module_to_snapshot => false}, {
        insta::assert_json_snapshot!("hydro_solver_stats", serde_json::json!({
            "annular_main_omega2_lambda81.09_z2.351_rtol1e-10": s.stats(),
            "second_variations_swapped_omega1.5_lambda1e4_z2_rtol1e-10": sens.stats,
        }));
    });
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn cli_json_fields_and_exit_codes() {
    let (code, out, _) = cli(&[
        "hydro",
        "annular",
        "--omega",
        "2",
        "--lambda",
        "81.09",
        "--z-omega",
        "2.351",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in ["f", "z_omega", "z_thermal", "pressure", "seconds"] {
        assert!(v[k].is_number(), "annular: missing {k}");
    }
    let (code, out, _) = cli(&["hydro", "critical", "--omega", "1.5", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in ["lambda_c", "f_c", "p_c", "seconds"] {
        assert!(v[k].is_number(), "critical: missing {k}");
    }
    let (code, out, _) = cli(&[
        "hydro", "borders", "--omega", "1.5", "--lambda", "100", "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["spinodal_f"],
        serde_json::json!([]),
        "no spinodal at Λ = 100"
    );
    assert!(v["marginal_f"].is_array() && v["kmax"].is_number() && v["seconds"].is_number());
    for (args, name) in [
        (
            vec!["annular", "--omega", "1", "--lambda", "3", "--f", "0.2"],
            "--omega",
        ),
        (
            vec!["annular", "--omega", "2", "--lambda", "0", "--f", "0.2"],
            "--lambda",
        ),
        (
            vec!["annular", "--omega", "2", "--lambda", "inf", "--f", "0.2"],
            "--lambda",
        ),
        (
            vec!["annular", "--omega", "2", "--lambda", "3", "--f", "1.2"],
            "--f",
        ),
        (
            vec![
                "annular",
                "--omega",
                "2",
                "--lambda",
                "3",
                "--z-omega",
                "0.9",
            ],
            "--z-omega",
        ),
        (
            vec!["borders", "--omega", "2", "--lambda", "3", "--k", "0"],
            "--k",
        ),
        (
            vec![
                "annular",
                "--omega",
                "2",
                "--lambda",
                "3",
                "--z-omega",
                "2",
                "--bogus",
            ],
            "--bogus",
        ),
    ] {
        let mut a = vec!["hydro"];
        a.extend(args);
        let (code, _, err) = cli(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(name), "{a:?}: {err}");
    }
}
