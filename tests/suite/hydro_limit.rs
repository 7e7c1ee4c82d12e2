//! Integration tests of issue 12: the hydrostatic model variants (the
//! Knudsen-layer jump, exact cooling, Padé EOS), `validate md compare-hydro`
//! and the R_int → ∞ extrapolation.
use granular_annulus::cli::compare_hydro::extrapolate;
use granular_annulus::hydro::annular::{self, HydroParams, WallSetting};
use granular_annulus::hydro::model::{self, HydroModel, PhysicalScale, WallBc};
use rand::RngExt;
use std::f64::consts::PI;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn jump_model() -> HydroModel {
    HydroModel {
        wall_bc: WallBc::Jump,
        ..HydroModel::PAPER
    }
}

fn scale(r_unit: f64) -> Option<PhysicalScale> {
    Some(PhysicalScale {
        mu: 1.0,
        r_unit,
        t_wall: 1.0,
        kappa: None,
    })
}

/// In the elastic limit Λ → 0 the heat flux vanishes and so must the
/// jump: T_gas = T_w and P equals the ideal-wall pressure, linearly in Λ,
/// in both settings; at finite Λ the gas at the wall is colder than the wall.
#[test]
fn jump_vanishes_in_the_elastic_limit_in_both_settings() {
    for s in [WallSetting::Main, WallSetting::Swapped] {
        let jump = |lambda: f64| {
            let p = HydroParams::new(1.9, lambda, s).unwrap();
            model::solve_from_f(jump_model(), &p, 0.2, scale(22.5), 1e-10).unwrap()
        };
        let (a, b, c) = (jump(1e-9), jump(1e-7), jump(81.0));
        assert!(a.t_jump.abs() < 1e-9, "{s:?}: {}", a.t_jump);
        assert!(
            ((b.t_jump / a.t_jump) - 100.0).abs() < 1e-2,
            "{s:?}: not linear in Λ"
        );
        approx::assert_abs_diff_eq!(a.pressure / a.pressure_ideal, 1.0, epsilon = 1e-9);
        assert!(
            c.t_jump < -0.05 && c.pressure < c.pressure_ideal,
            "{s:?}: {}",
            c.t_jump
        );
        // The jump condition holds: T_gas − T_w = s ξ/R dT/dr at the wall,
        // with dT/dr from the profile (finite difference of P τ(z)).
        let rt = s.thermal_r(1.9);
        let h = 1e-6 * if s == WallSetting::Main { 1.0 } else { -1.0 };
        let dtdr = (c.temperature(rt + h) - c.temperature(rt)) / h;
        let sign = if s == WallSetting::Main { 1.0 } else { -1.0 };
        let predicted = sign * c.jump_length / 22.5 * dtdr;
        assert!(
            (c.t_jump - predicted).abs() < 1e-4 * c.t_jump.abs(),
            "{s:?}: {} vs {predicted}",
            c.t_jump
        );
        // A larger system (the same Λ) has a smaller jump: Knudsen ∝ 1/R.
        let p = HydroParams::new(1.9, 81.0, s).unwrap();
        let big = model::solve_from_f(jump_model(), &p, 0.2, scale(90.0), 1e-10).unwrap();
        assert!(big.t_jump.abs() < c.t_jump.abs() / 2.0);
    }
}

/// The paper's model is bitwise the solver that existed before the model
/// variants: the golden values of `hydro_annular_fig1` (blessed before
/// issue 12) are reproduced to the last bit, and `model::solve_from_f`
/// with [`HydroModel::PAPER`] equals `annular::solve_from_f` bit for bit.
#[test]
fn paper_model_is_bitwise_unchanged() {
    let lambda = 2.0 * PI / 3.0 * (1.0 - 0.92) * 22.0 * 22.0;
    let p = HydroParams::new(2.0, lambda, WallSetting::Main).unwrap();
    let s = annular::solve_from_z_elastic(&p, 2.351, 1e-10).unwrap();
    let gold: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/golden/hydro_annular_fig1.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let g = |k: &str| gold["scalars"][k]["value"].as_f64().unwrap();
    assert_eq!(s.f().to_bits(), g("f").to_bits());
    assert_eq!(s.z_thermal().to_bits(), g("z_thermal").to_bits());
    assert_eq!(s.pressure().to_bits(), g("pressure").to_bits());
    for setting in [WallSetting::Main, WallSetting::Swapped] {
        let p = HydroParams::new(1.93, 84.8, setting).unwrap();
        let a = annular::solve_from_f(&p, 0.2486, 1e-9).unwrap();
        let m = model::solve_from_f(HydroModel::PAPER, &p, 0.2486, None, 1e-9).unwrap();
        let w = annular::solve_from_f_with(&p, 0.2486, 1e-9, &model::Henderson::of(&p)).unwrap();
        for b in [&m.state, &w] {
            assert_eq!(a.z_thermal().to_bits(), b.z_thermal().to_bits());
            assert_eq!(a.f().to_bits(), b.f().to_bits());
            assert_eq!(a.pressure().to_bits(), b.pressure().to_bits());
            for i in 0..=50 {
                let r = 1.0 + 0.93 * i as f64 / 50.0;
                assert_eq!(a.z(r).to_bits(), b.z(r).to_bits(), "z({r})");
            }
        }
        assert_eq!(m.pressure.to_bits(), a.pressure().to_bits());
        assert_eq!(m.t_jump, 0.0);
        assert_eq!(m.lambda_eff.to_bits(), 84.8f64.to_bits());
    }
}

/// The variants move what they should: the exact cooling factor lowers the
/// effective Λ by (1 + μ)/2; the Padé EOS changes P by well under 1 % at
/// this density; the jump leaves the density profile unchanged.
#[test]
fn variants_change_what_they_should() {
    let p = HydroParams::new(1.93, 84.8, WallSetting::Main).unwrap();
    let sc = Some(PhysicalScale {
        mu: 0.92,
        r_unit: 22.5,
        t_wall: 1.0,
        kappa: None,
    });
    let solve = |name: &str| {
        model::solve_from_f(HydroModel::parse(name).unwrap(), &p, 0.2486, sc, 1e-9).unwrap()
    };
    let (paper, cool, eos, jump) = (
        solve("paper"),
        solve("cooling"),
        solve("eos"),
        solve("jump"),
    );
    assert_eq!(cool.lambda_eff, 84.8 * 1.92 / 2.0);
    assert!(cool.state.z_thermal() < paper.state.z_thermal());
    approx::assert_abs_diff_eq!(eos.pressure / paper.pressure, 1.0, epsilon = 1e-2);
    assert_ne!(eos.pressure, paper.pressure);
    assert_eq!(
        jump.state.z_thermal().to_bits(),
        paper.state.z_thermal().to_bits()
    );
    assert!(jump.pressure < 0.7 * paper.pressure);
    // A missing physical scale is a typed input error naming the flag.
    let e = model::solve_from_f(HydroModel::parse("jump").unwrap(), &p, 0.2486, None, 1e-9)
        .unwrap_err();
    assert!(
        e.is_invalid_input()
            && e.invalid_parameter().map(|p| &p.param) == Some(&granular_annulus::Param::RInt),
        "{e}"
    );
    let e = model::solve_from_f(
        HydroModel::parse("cooling").unwrap(),
        &p,
        0.2486,
        None,
        1e-9,
    )
    .unwrap_err();
    assert!(
        e.is_invalid_input()
            && e.invalid_parameter().map(|p| &p.param) == Some(&granular_annulus::Param::Mu),
        "{e}"
    );
}

/// `--model kappa-md` with a given correction: c ≡ 1 is the paper's model
/// (same residuals to 1e-9), c ≡ 1.3 moves them, and the JSON carries the
/// correction with zero propagated error (a given c has no covariance).
/// Without `--kappa`, a run too short for 3 bulk edges cannot fit c(ν):
/// exit 1 with a message that says so, not a silent paper model.
#[test]
fn compare_hydro_kappa_md_uses_the_given_or_fitted_correction() {
    let dir = std::env::temp_dir().join(format!("ga-compare-kappa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("k.json");
    let base = COMPARE_BASE;
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend(extra);
        validate(&a)
    };
    let js = json.to_str().unwrap();
    let mut models = vec![];
    for c in ["1,0", "1.3,0"] {
        let o = run(&[
            "--model", "paper", "--model", "kappa-md", "--kappa", c, "--json", js,
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        models.push(v["models"].clone());
    }
    let l2 = |m: &serde_json::Value, i: usize| m[i]["l2_rel"].as_f64().unwrap();
    assert_eq!(models[0][1]["model"], "kappa-md");
    assert!((l2(&models[0], 1) - l2(&models[0], 0)).abs() < 1e-9);
    assert!((l2(&models[1], 1) - l2(&models[1], 0)).abs() > 1e-4);
    let k = &models[1][1]["kappa"];
    assert_eq!(k["source"], "given");
    assert_eq!(k["correction"]["c0"].as_f64(), Some(1.3));
    assert_eq!(k["l2_rel_model_error"].as_f64(), Some(0.0));
    assert!(models[1][0].get("kappa").is_none());
    let o = run(&["--model", "kappa-md"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("kappa-md") && err.contains("bulk edges"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A short compare-hydro run (R_int = 8, 160 disks, 200 cpp) the CLI tests share.
const COMPARE_BASE: [&str; 16] = [
    "md",
    "compare-hydro",
    "--omega",
    "2",
    "--r-int",
    "8",
    "--n",
    "160",
    "--mu",
    "0.9",
    "--seed",
    "3",
    "--warmup-cpp",
    "50",
    "--cpp",
    "200",
];

fn validate(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).output().unwrap()
}

#[test]
fn compare_hydro_writes_every_field_and_refuses_bad_input_with_exit_2() {
    let dir = std::env::temp_dir().join(format!("ga-compare-hydro-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("c.json");
    let base = COMPARE_BASE;
    let mut a: Vec<&str> = base.to_vec();
    let (js, cs) = (json.to_str().unwrap(), dir.to_str().unwrap());
    a.extend([
        "--model", "paper", "--model", "jump", "--model", "all", "--json", js, "--csv", cs,
    ]);
    let o = validate(&a);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let models = v["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    for m in models {
        for k in [
            "l2_rel",
            "l2_sigma",
            "max_rel",
            "pressure_hydro",
            "t_jump_predicted",
            "seconds",
        ] {
            assert!(m[k].as_f64().is_some_and(f64::is_finite), "{k}: {m}");
        }
        for k in ["pressure_md", "pressure_ratio", "t_gas_wall"] {
            assert!(m[k]["value"].as_f64().is_some_and(f64::is_finite), "{k}");
            assert!(m[k]["error"].as_f64().is_some_and(|e| e >= 0.0), "{k}");
        }
    }
    assert_eq!(models[0]["model"], "paper");
    assert_eq!(models[0]["t_jump_predicted"].as_f64(), Some(0.0));
    assert!(models[1]["t_jump_predicted"].as_f64().unwrap() < 0.0);
    // The same MD numbers for every model; only hydrostatics differs.
    assert_eq!(models[0]["pressure_md"], models[1]["pressure_md"]);
    assert_eq!(models[0]["l2_rel"], models[1]["l2_rel"]);
    let csv = std::fs::read_to_string(dir.join("compare-jump.csv")).unwrap();
    assert!(csv.starts_with(
        "r [d],n_md [n_c],n_md_err [n_c],n_hydro [n_c],t_md [T_w],t_md_err [T_w],t_hydro [T_w],p_md [n_c T_w],p_md_err [n_c T_w]\n"
    ));
    assert!(crate::issue26::assert_csv_folder(&dir) >= 2);
    assert_eq!(
        csv.lines().count(),
        1 + v["bins"].as_u64().unwrap() as usize
    );
    for (extra, flag) in [
        (vec!["--model", "bogus"], "--model"),
        (vec!["--bins", "2"], "--bins"),
        (vec!["--box"], "--box"),
        (vec!["--observe", "energy"], "--observe"),
        (vec!["--mu", "1.5"], "--mu"),
        (vec!["--model", "kappa-md", "--kappa", "1"], "--kappa"),
        (vec!["--model", "kappa-md", "--kappa", "0,1"], "--kappa"),
        (vec!["--model", "kappa-md", "--kappa", "1,-1.5"], "--kappa"),
        (vec!["--model", "jump", "--kappa", "1,0"], "--kappa"),
    ] {
        let mut a: Vec<&str> = base.to_vec();
        a.extend(extra);
        let o = validate(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(err.contains(flag), "{flag}: {err}");
    }
    let o = validate(&[
        "hydro",
        "annular",
        "--omega",
        "2",
        "--lambda",
        "81",
        "--f",
        "0.2",
        "--wall-bc",
        "jump",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--r-int"));
    let o = validate(&[
        "hydro",
        "annular",
        "--omega",
        "2",
        "--lambda",
        "81",
        "--f",
        "0.2",
        "--wall-bc",
        "jump",
        "--r-int",
        "22",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["t_jump"].as_f64().unwrap() < 0.0
            && v["pressure"].as_f64() < v["pressure_ideal"].as_f64()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The extrapolation recovers exact lines and parabolas, and on noisy
/// synthetic data its error bar covers the truth at the stated rate.
#[test]
fn extrapolation_recovers_synthetic_limits_with_honest_errors() {
    let x: Vec<f64> = [22.0, 33.0, 44.0, 66.0, 88.0]
        .iter()
        .map(|r| 1.0 / r)
        .collect();
    let e = vec![0.002; 5];
    let y: Vec<f64> = x.iter().map(|x| 0.03 + 1.5 * x).collect();
    let f = extrapolate(&x, &y, &e, 1).unwrap();
    assert!((f.coefficients[0] - 0.03).abs() < 1e-12 && (f.coefficients[1] - 1.5).abs() < 1e-10);
    assert!(!f.consistent_with_zero());
    let y: Vec<f64> = x.iter().map(|x| 1.5 * x - 20.0 * x * x).collect();
    let f = extrapolate(&x, &y, &e, 2).unwrap();
    assert!(f.coefficients[0].abs() < 1e-10 && f.consistent_with_zero());
    assert!(extrapolate(&x[..2], &y[..2], &e[..2], 2).is_none());
    assert!(extrapolate(&x, &y, &[0.0; 5], 1).is_none());
    // Noisy: truth a = 0; |â| ≤ 3σ in ≥ 97 % of 400 trials, and the pulls
    // have unit variance within sampling error.
    let mut rng = granular_annulus::rng::stream(12, granular_annulus::rng::Purpose::Other(1212));
    let (mut covered, mut pull2) = (0, 0.0);
    let trials = 400;
    for _ in 0..trials {
        let y: Vec<f64> = x
            .iter()
            .map(|x| {
                let (u, v): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random::<f64>());
                1.5 * x + 0.002 * (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
            })
            .collect();
        let f = extrapolate(&x, &y, &e, 1).unwrap();
        if f.consistent_with_zero() {
            covered += 1;
        }
        // unscaled pull (the Birge factor only widens errors)
        let pull = f.coefficients[0] / f.errors[0];
        pull2 += pull * pull;
    }
    assert!(covered as f64 >= 0.97 * trials as f64, "{covered}/{trials}");
    let var = pull2 / trials as f64;
    assert!(
        var < 1.0 + 4.0 * (2.0 / trials as f64).sqrt(),
        "pull variance {var}"
    );
}
