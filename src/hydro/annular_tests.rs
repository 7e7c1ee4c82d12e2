//! Unit tests of the annular state.
use super::*;
use crate::hydro::constitutive::{f_total, q};
use crate::tol::close_rel;

fn params(omega: f64, lambda: f64, setting: WallSetting) -> HydroParams {
    HydroParams::new(omega, lambda, setting).unwrap()
}

/// Small Λ: z = z_el + (ΛQ/F)[(r² − r_e²)/4 − (r_e²/2) ln(r/r_e)] + O(Λ²),
/// r_e the elastic radius; f = 1/z_el at Λ → 0.
#[test]
fn small_lambda_matches_first_order_perturbation_theory() {
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        let (omega, lambda, z_el) = (2.0, 1e-5, 1.7);
        let p = params(omega, lambda, setting);
        let s = solve_from_z_elastic(&p, z_el, 1e-12).unwrap();
        let (re, rt) = (setting.elastic_r(omega), setting.thermal_r(omega));
        let phi = (rt * rt - re * re) / 4.0 - re * re / 2.0 * (rt / re).ln();
        let predicted = z_el + lambda * q(z_el) / f_total(z_el) * phi;
        let first_order = predicted - z_el;
        assert!(
            (s.z_thermal() - predicted).abs() < 1e-3 * first_order.abs(),
            "{setting:?}"
        );
        assert!(close_rel(s.f(), 1.0 / z_el, 1e-4));
    }
}

/// The equation is invariant under r → c r, Λ → Λ/c², so z(r_mid) of
/// the (Ω, Λ) main state is z_t of the (Ω/r_mid, Λ r_mid²) main state:
/// an independent check of the dense output.
#[test]
fn dense_output_agrees_with_rescaled_direct_solves() {
    let (omega, lambda, z_el) = (1.5, 1e4, 1.3);
    let p = params(omega, lambda, WallSetting::Main);
    let rtol = 1e-10;
    let s = solve_from_z_elastic(&p, z_el, rtol).unwrap();
    let radii = s.step_radii();
    // mid-points of steps: the worst place for an interpolant
    for i in (1..radii.len()).step_by(3) {
        let rm = 0.5 * (radii[i - 1] + radii[i]);
        let q = params(omega / rm, lambda * rm * rm, WallSetting::Main);
        let direct = solve_from_z_elastic(&q, z_el, 1e-12).unwrap();
        assert!(
            close_rel(s.z(rm), direct.z_thermal(), 1e-8),
            "r={rm}: {} vs {}",
            s.z(rm),
            direct.z_thermal()
        );
        // z' scales as 1/c: dz/dr at rm equals dz'/dr' at r' = 1 divided by rm
        assert!(
            (s.dz(rm) - direct.dz(1.0) / rm).abs() < 100.0 * rtol * direct.dz(1.0).abs().max(1.0),
            "z' at r={rm}"
        );
    }
    assert_eq!(s.z(omega), z_el);
    assert!(s.dz(omega).abs() < 1e-14);
}

#[test]
fn variational_derivatives_match_finite_differences() {
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        assert_sensitivities_match_differences(&params(1.5, 1e4, setting));
    }
}

/// The z_el sensitivities of `p` (first and second order) against central
/// differences at z_el = 1.05, 2 and 10.
pub(crate) fn assert_sensitivities_match_differences(p: &HydroParams) {
    let setting = p.setting();
    for z_el in [1.05, 2.0, 10.0] {
        let s = sensitivities(p, z_el, 1e-12, true).unwrap();
        let h = 1e-4 * z_el;
        let sp = sensitivities(p, z_el + h, 1e-12, true).unwrap();
        let sm = sensitivities(p, z_el - h, 1e-12, true).unwrap();
        let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
        let tol = |x: f64, y: f64| 1e-6 * x.abs().max(y.abs());
        assert!(
            (s.dzt - fd(sp.z_thermal, sm.z_thermal)).abs() < tol(s.dzt, 1.0),
            "dzt {setting:?} {z_el}"
        );
        assert!(
            (s.df - fd(sp.f, sm.f)).abs() < tol(s.df, s.f / z_el),
            "df {setting:?} {z_el}"
        );
        assert!(
            (s.d2zt - fd(sp.dzt, sm.dzt)).abs() < tol(s.d2zt, s.dzt / z_el),
            "d2zt {setting:?} {z_el}"
        );
        assert!(
            (s.d2f - fd(sp.df, sm.df)).abs() < tol(s.d2f, s.df / z_el),
            "d2f {setting:?} {z_el}"
        );
    }
}

#[test]
fn f_inverse_round_trips() {
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        let p = params(2.0, 81.09, setting);
        for z_el in [0.95, 2.351, 40.0] {
            let f = f_of_z_elastic(&p, z_el, 1e-12).unwrap();
            let z = z_elastic_of_f(&p, f, 1e-11).unwrap();
            assert!(close_rel(z - Z_STAR, z_el - Z_STAR, 1e-8), "{z} vs {z_el}");
            let s = solve_from_f(&p, f, 1e-11).unwrap();
            assert!(close_rel(s.f(), f, 1e-9));
        }
    }
}

/// Far outside the supported Λ ≤ 1e6 the Cauchy problem cannot be
/// integrated to the requested accuracy: a typed solver error (exit 1),
/// never a NaN or an invalid-input error.
#[test]
fn absurd_lambda_is_a_typed_solver_error() {
    for lambda in [1e30, 1e300] {
        for setting in [WallSetting::Main, WallSetting::Swapped] {
            let p = params(20.0, lambda, setting);
            match solve_from_z_elastic(&p, 2.0, 1e-10) {
                Ok(s) => panic!("Λ = {lambda:e}: unexpected state f = {}", s.f()),
                Err(e) => assert!(
                    !e.is_invalid_input()
                        && matches!(
                            e,
                            HydroError::Integration { .. } | HydroError::BlowUp { .. }
                        ),
                    "{e}"
                ),
            }
        }
    }
}

#[test]
fn bad_inputs_are_typed_errors_naming_the_parameter() {
    let e = HydroParams::new(1.0, 1.0, WallSetting::Main).unwrap_err();
    assert!(
        e.is_invalid_input()
            && e.invalid_parameter().map(|p| &p.param) == Some(&crate::Param::Omega)
    );
    for l in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = HydroParams::new(2.0, l, WallSetting::Main).unwrap_err();
        assert!(
            e.is_invalid_input()
                && e.invalid_parameter().map(|p| &p.param) == Some(&crate::Param::Lambda)
        );
    }
    let p = params(2.0, 10.0, WallSetting::Main);
    let e = solve_from_z_elastic(&p, Z_STAR, 1e-8).unwrap_err();
    assert!(
        e.is_invalid_input()
            && e.invalid_parameter().map(|p| &p.param) == Some(&crate::Param::ZOmega)
    );
    let e = solve_from_z_elastic(&p, 2.0, 0.5).unwrap_err();
    assert!(
        e.is_invalid_input()
            && e.invalid_parameter().map(|p| &p.param) == Some(&crate::Param::Rtol)
    );
    let (fmin, fmax) = f_range(&p, 1e-10).unwrap();
    for f in [fmax * 1.01, fmin * 0.99, f64::NAN] {
        let e = solve_from_f(&p, f, 1e-10).unwrap_err();
        assert!(
            e.is_invalid_input()
                && e.invalid_parameter().map(|p| &p.param) == Some(&crate::Param::F),
            "{e}"
        );
    }
}
