//! Tests of the inelastic non-thermal wall in the annular state, its
//! sensitivities, the marginal stability and the refusals.
use super::*;
use crate::hydro::annular::{self, HydroParams, WallSetting};
use crate::hydro::closure::Constitutive;
use crate::hydro::spinodal::spinodal;
use crate::hydro::stability::stability_borders;
use crate::hydro::sturm::ModeProblem;

const SETTINGS: [WallSetting; 2] = [WallSetting::Main, WallSetting::Swapped];

fn params(omega: f64, lambda: f64, setting: WallSetting, beta: f64) -> HydroParams {
    HydroParams::new(omega, lambda, setting)
        .unwrap()
        .with_wall_loss(beta)
        .unwrap()
}

/// μ_w = 1 is the paper's elastic wall exactly: β_w = 0 and the
/// parameters (so every solver result) are the elastic ones.
#[test]
fn elastic_wall_is_bitwise_the_paper() {
    let beta = loss_group(1.0, 22.0).unwrap();
    assert_eq!(beta.to_bits(), 0.0f64.to_bits());
    for s in SETTINGS {
        let p = HydroParams::new(5.0, 81.09, s).unwrap();
        let pw = p.with_wall_loss(beta).unwrap();
        assert_eq!(p, pw);
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            serde_json::to_string(&pw).unwrap()
        );
        let (a, b) = (
            annular::solve_from_f(&p, 0.06, 1e-10).unwrap(),
            annular::solve_from_f(&pw, 0.06, 1e-10).unwrap(),
        );
        assert_eq!(a.z_thermal().to_bits(), b.z_thermal().to_bits());
        assert_eq!(loss_fraction(&a), 0.0);
    }
}

/// The solved state meets `F(z) ∂z/∂n = −β_w h(z)` at the wall (from its
/// dense output), and the energy injected at the thermal wall is the bulk
/// loss `∫ rΛQ dr` (composite Simpson on the dense output) plus the wall's.
#[test]
fn state_meets_the_wall_condition_and_the_energy_balance() {
    let c = crate::hydro::constitutive::Henderson::PAPER;
    for s in SETTINGS {
        for &(om, lam, f, beta) in &[
            (2.0, 81.09, 0.356, 1.5),
            (5.0, 81.09, 0.06, 0.15),
            (1.5, 1e4, 0.3, 20.0),
        ] {
            let p = params(om, lam, s, beta);
            let st = annular::solve_from_f(&p, f, 1e-11).unwrap();
            let r_w = s.elastic_r(om);
            let r_t = s.thermal_r(om);
            let n_r = if s == WallSetting::Main { 1.0 } else { -1.0 };
            let z_w = st.z_elastic();
            let lhs = c.f_total(z_w) * st.dz(r_w) * n_r;
            let rhs = -beta * c.wall_h_jet(z_w).0;
            assert!(
                (lhs / rhs - 1.0).abs() < 1e-9,
                "{s:?} Ω = {om}: {lhs} vs {rhs}"
            );
            let w = |r: f64| r * c.f_total(st.z(r)) * st.dz(r);
            let n = 4000;
            let h = (om - 1.0) / n as f64;
            let g = |r: f64| r * lam * c.q(st.z(r));
            let mut sum = g(1.0) + g(om);
            for i in 1..n {
                sum += g(1.0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let bulk = sum * h / 3.0; // = w(Ω) − w(1)
            let balance = (w(om) - w(1.0) - bulk) / bulk;
            assert!(balance.abs() < 1e-7, "{s:?} Ω = {om}: {balance}");
            let frac = loss_fraction(&st);
            assert!(frac > 0.0 && frac < 1.0, "{frac}");
            assert!((frac - w(r_w) / w(r_t)).abs() < 1e-15);
        }
    }
}

/// The z_el sensitivities (first and second order, with the wall's h'
/// and h'' in their initial values) against central differences.
#[test]
fn wall_sensitivities_match_finite_differences() {
    for s in SETTINGS {
        annular::tests::assert_sensitivities_match_differences(&params(1.5, 1e4, s, 10.0));
    }
}

/// Constant W with a Robin end: `Γ = sin κx`, `E = W + κ²`, with
/// `κ cos κL + α sin κL = 0` (κL ∈ (π/2, π) for α > 0), by bisection.
#[test]
fn robin_end_eigenvalue_is_exact_for_constant_w() {
    for &(w0, len, alpha) in &[(-50.0, 0.4, 3.0), (3.0, 1.0, 0.2), (0.0, 2.0, 40.0)] {
        let mp = ModeProblem::new(|_x: f64| w0, len)
            .unwrap()
            .with_robin_end(alpha)
            .unwrap();
        let secular = |k: f64| k * (k * len).cos() + alpha * (k * len).sin();
        let bracket = (
            std::f64::consts::FRAC_PI_2 / len,
            std::f64::consts::PI / len,
        );
        crate::hydro::sturm::assert_constant_w_exact(&mp, w0, secular, bracket);
    }
}

/// At k → 0 the marginal interval tends to the spinodal one with the
/// inelastic wall too: the Robin condition of the mode problem and the
/// wall's variational initial values of ∂P/∂f are the same linearisation.
/// The spinodal contains the k = 1 interval, which the wall narrows.
#[test]
fn marginal_tends_to_spinodal_and_lies_inside_it() {
    for s in SETTINGS {
        let (om, lam) = if s == WallSetting::Main {
            (5.0, 81.09)
        } else {
            (1.5, 1e4)
        };
        let elastic = HydroParams::new(om, lam, s).unwrap();
        let p = params(om, lam, s, loss_group(0.95, 22.0).unwrap());
        let sp = spinodal(&p, 1e-9).unwrap().expect("a spinodal");
        let m0 = stability_borders(&p, 1e-2, 1e-9).unwrap().interval.unwrap();
        assert!((m0.0 - sp.0).abs() < 1e-4 * sp.0, "{s:?} {m0:?} {sp:?}");
        assert!((m0.1 - sp.1).abs() < 1e-4 * sp.1, "{s:?} {m0:?} {sp:?}");
        let m1 = stability_borders(&p, 1.0, 1e-9).unwrap().interval.unwrap();
        assert!(sp.0 < m1.0 && m1.1 < sp.1, "{s:?}");
        let e1 = stability_borders(&elastic, 1.0, 1e-9)
            .unwrap()
            .interval
            .unwrap();
        assert!(e1.0 < m1.0 && m1.1 < e1.1, "{s:?}: {e1:?} → {m1:?}");
    }
}

/// Stiff cases with a lossy wall: large Λ, thin and wide annuli.
#[test]
fn stiff_cases_converge_with_a_lossy_wall() {
    let beta = loss_group(0.9, 100.0).unwrap();
    for &(om, lam) in &[(1.5, 1e5), (1.05, 3e4), (10.0, 81.09)] {
        for s in SETTINGS {
            let p = params(om, lam, s, beta);
            let r = stability_borders(&p, 1.0, 1e-8);
            assert!(r.is_ok(), "Ω = {om}, Λ = {lam}, {s:?}: {r:?}");
            if let (Some(sp), Some(m)) = (spinodal(&p, 1e-8).unwrap(), r.unwrap().interval) {
                assert!(sp.0 < m.0 && m.1 < sp.1, "Ω = {om}, Λ = {lam}, {s:?}");
            }
        }
    }
}

/// A bad loss group is refused, naming μ_w.
#[test]
fn bad_loss_group_is_refused() {
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = HydroParams::new(5.0, 81.09, WallSetting::Main)
            .unwrap()
            .with_wall_loss(bad)
            .unwrap_err();
        assert_eq!(e.invalid_parameter().unwrap().param, Param::MuWall);
    }
}
