//! Integration tests: the inelastic non-thermal wall in hydrostatics
//! (`--mu-wall` with `--r-int` on the hydrostatic commands).
use granular_annulus::hydro::annular::{HydroParams, WallSetting, sensitivities, z_elastic_search};
use granular_annulus::hydro::constitutive::Z_STAR;
use granular_annulus::hydro::wall::loss_group;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The JSON of a command without its wall time.
fn json_without_seconds(args: &[&str]) -> serde_json::Value {
    let (rc, out, err) = run(args);
    assert_eq!(rc, 0, "{args:?}: {err}");
    let mut v: serde_json::Value = serde_json::from_str(&out).unwrap();
    v.as_object_mut().unwrap().remove("seconds");
    v
}

/// `--mu-wall 1` gives the elastic numbers bitwise (the JSON is the same
/// but for the wall's own fields), on `borders` and `annular`, both settings.
#[test]
fn mu_wall_one_is_the_elastic_wall_bitwise() {
    for swapped in [false, true] {
        let mut base = vec![
            "hydro", "borders", "--omega", "5", "--lambda", "81.09", "--json",
        ];
        if swapped {
            base = vec![
                "hydro",
                "borders",
                "--omega",
                "1.5",
                "--lambda",
                "1e4",
                "--json",
                "--swapped",
            ];
        }
        let elastic = json_without_seconds(&base);
        let mut with = base.clone();
        with.extend(["--mu-wall", "1", "--r-int", "22"]);
        let mut w = json_without_seconds(&with);
        assert_eq!(w["wall_loss_group"], 0.0);
        for k in ["mu_wall", "r_int", "wall_loss_group"] {
            w.as_object_mut().unwrap().remove(k);
        }
        assert_eq!(elastic, w, "swapped = {swapped}");
        let lossy = {
            let mut a = base.clone();
            a.extend(["--mu-wall", "0.95", "--r-int", "22"]);
            json_without_seconds(&a)
        };
        assert_ne!(elastic["marginal_f"], lossy["marginal_f"]);
    }
    let a = [
        "hydro", "annular", "--omega", "2", "--lambda", "81.09", "--f", "0.356", "--json",
    ];
    let elastic = json_without_seconds(&a);
    let mut w = json_without_seconds(&[&a[..], &["--mu-wall", "1", "--r-int", "22"]].concat());
    assert_eq!(w["wall_loss_fraction"], 0.0);
    for k in ["mu_wall", "r_int", "wall_loss_group", "wall_loss_fraction"] {
        w.as_object_mut().unwrap().remove(k);
    }
    assert_eq!(elastic, w);
}

/// A lossy wall: the annular JSON reports β_w = (1 − μ_w²)R/(2√2) and a
/// wall share of the injected energy in (0, 1) that grows as μ_w falls.
#[test]
fn annular_reports_the_wall_loss() {
    let frac = |mw: &str| {
        let v = json_without_seconds(&[
            "hydro",
            "annular",
            "--omega",
            "2",
            "--lambda",
            "81.09",
            "--f",
            "0.356",
            "--json",
            "--mu-wall",
            mw,
            "--r-int",
            "22",
        ]);
        let beta = v["wall_loss_group"].as_f64().unwrap();
        let mw: f64 = mw.parse().unwrap();
        assert!((beta - (1.0 - mw * mw) * 22.0 / 8f64.sqrt()).abs() < 1e-14);
        v["wall_loss_fraction"].as_f64().unwrap()
    };
    let (a, b) = (frac("0.99"), frac("0.9"));
    assert!(0.0 < a && a < b && b < 1.0, "{a} {b}");
}

/// Bad input exits 2 naming the flag and its range, in the 1-D and the
/// 2-D commands.
#[test]
fn bad_wall_input_is_refused_with_exit_2() {
    let base = ["hydro", "borders", "--omega", "5", "--lambda", "81.09"];
    for (extra, names) in [
        (vec!["--mu-wall", "0.9"], "--r-int"),
        (vec!["--r-int", "22"], "--r-int"),
        (vec!["--mu-wall", "0", "--r-int", "22"], "0 < μ_w ≤ 1"),
        (vec!["--mu-wall", "1.01", "--r-int", "22"], "0 < μ_w ≤ 1"),
        (vec!["--mu-wall", "nan", "--r-int", "22"], "--mu-wall"),
        (vec!["--mu-wall", "0.9", "--r-int", "-3"], "--r-int"),
    ] {
        let (rc, _, err) = run(&[&base[..], &extra[..]].concat());
        assert_eq!(rc, 2, "{extra:?}: {err}");
        assert!(err.contains(names), "{extra:?}: {err}");
    }
    let cmd = [
        "hydro",
        "branch",
        "--omega",
        "5",
        "--lambda",
        "81.09",
        "--border",
        "low",
        "--mu-wall",
        "0.9",
        "--r-int",
        "22",
    ];
    // The 2-D solvers take the wall; a lossy wall at Ω = 5 still needs
    // --r-int, and μ_w is range-checked there as everywhere.
    let (rc, _, err) = run(&cmd[..cmd.len() - 2]);
    assert_eq!(rc, 2, "{cmd:?}: {err}");
    assert!(err.contains("--r-int"), "{err}");
    let mut bad = cmd.to_vec();
    bad[9] = "1.5";
    let (rc, _, err) = run(&bad);
    assert_eq!(rc, 2, "{bad:?}: {err}");
    assert!(err.contains("0 < μ_w ≤ 1"), "{err}");
    let (rc, out, err) = run(&[
        "hydro",
        "critical",
        "--omega",
        "5",
        "--mu-wall",
        "0.95",
        "--r-int",
        "22",
        "--json",
    ]);
    assert_eq!(rc, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (rc, out, _) = run(&["hydro", "critical", "--omega", "5", "--json"]);
    assert_eq!(rc, 0);
    let e: serde_json::Value = serde_json::from_str(&out).unwrap();
    // A lossy wall cools the dense layer: phase separation needs a larger Λ.
    assert!(v["lambda_c"].as_f64().unwrap() > e["lambda_c"].as_f64().unwrap());
}

/// f(z_Ω) stays strictly decreasing with a lossy wall (so f ↔ z_Ω is one
/// to one), over the whole search range, both settings.
#[test]
fn f_of_z_elastic_is_decreasing_with_a_lossy_wall() {
    for s in [WallSetting::Main, WallSetting::Swapped] {
        for &(omega, lambda) in &[(1.5, 1e4), (5.0, 81.09), (20.0, 100.0)] {
            for mu_w in [0.99, 0.8, 0.3] {
                let p = HydroParams::new(omega, lambda, s)
                    .unwrap()
                    .with_wall_loss(loss_group(mu_w, 50.0).unwrap())
                    .unwrap();
                let (lo, hi) = z_elastic_search(&p);
                let (xl, xh) = ((lo - Z_STAR).ln(), (hi - Z_STAR).ln());
                let mut prev = f64::INFINITY;
                for i in 0..40 {
                    let z = Z_STAR + (xl + (xh - xl) * i as f64 / 39.0).exp();
                    let sens = sensitivities(&p, z, 1e-8, false).unwrap();
                    assert!(
                        sens.f < prev && sens.df < 0.0,
                        "{s:?} Ω={omega} Λ={lambda} μ_w={mu_w} z={z}"
                    );
                    prev = sens.f;
                }
            }
        }
    }
}

/// `compare-hydro --mu-wall`: the models carry the wall condition and the
/// result gives the wall's share, MD and model, both in (0, 1); without
/// the flag neither field appears.
#[test]
fn compare_hydro_with_an_inelastic_wall_reports_the_wall_share() {
    let base = [
        "md",
        "compare-hydro",
        "--omega",
        "3",
        "--n",
        "421",
        "--r-int",
        "22",
        "--warmup-cpp",
        "100",
        "--cpp",
        "600",
        "--json",
        "-",
        "-q",
    ];
    let with = json_without_seconds(&[&base[..], &["--mu-wall", "0.99"]].concat());
    assert_eq!(with["mu_wall"], 0.99);
    let md = with["wall_loss_fraction_md"]["value"].as_f64().unwrap();
    let model = with["models"][0]["wall_loss_fraction"].as_f64().unwrap();
    assert!(
        md > 0.0 && md < 1.0 && model > 0.0 && model < 1.0,
        "{md} {model}"
    );
    let elastic = json_without_seconds(&base);
    assert!(elastic.get("mu_wall").is_none());
    assert!(elastic.get("wall_loss_fraction_md").is_none());
    assert!(elastic["models"][0].get("wall_loss_fraction").is_none());
}

/// `hydro growth`: `--mu-wall 1` is the elastic wall bitwise, a lossy wall
/// changes γ₀; `--wall-bc jump` reports the jump's colder wall.
#[test]
fn growth_takes_the_wall_conditions() {
    let base = [
        "hydro", "growth", "--omega", "5", "--lambda", "81.09", "--f", "0.05", "--json",
    ];
    let g = |extra: &[&str]| json_without_seconds(&[&base[..], extra].concat());
    let elastic = g(&[]);
    let one = g(&["--mu-wall", "1", "--r-int", "22"]);
    assert_eq!(elastic["eigenvalues"], one["eigenvalues"]);
    let lossy = g(&["--mu-wall", "0.9", "--r-int", "22"]);
    assert_ne!(elastic["gamma"], lossy["gamma"]);
    let jump = g(&["--wall-bc", "jump"]);
    assert_eq!(elastic["t_gas_wall"], 1.0);
    let t = jump["t_gas_wall"].as_f64().unwrap();
    assert!(t > 0.0 && t < 1.0, "{t}");
    assert_ne!(elastic["gamma"], jump["gamma"]);
    let (rc, _, err) = run(&[&base[..], &["--wall-bc", "slip"]].concat());
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("--wall-bc"), "{err}");
}

/// The 2-D commands with the wall: `hydro branch` and `hydro binodal`
/// give the elastic numbers bitwise at `--mu-wall 1` (the JSON equal but
/// for the wall's own fields and timings), and with μ_w = 0.9 a branch
/// that starts at the lossy wall's marginal border (its continuous f is
/// `hydro borders`'s with the same wall), not at the elastic one.
#[test]
fn two_dimensional_states_take_the_inelastic_wall() {
    let strip = |mut v: serde_json::Value| {
        let o = v.as_object_mut().unwrap();
        for k in [
            "bifurcation_seconds",
            "factor_seconds",
            "mu_wall",
            "r_int",
            "wall_loss_group",
        ] {
            o.remove(k);
        }
        v
    };
    let branch = [
        "hydro",
        "branch",
        "--omega",
        "4",
        "--lambda",
        "81.09",
        "--border",
        "low",
        "--nr",
        "12",
        "--ntheta",
        "8",
        "--max-steps",
        "6",
        "--json",
    ];
    let wall = |mw: &'static str| [&branch[..], &["--mu-wall", mw, "--r-int", "22"]].concat();
    let elastic = json_without_seconds(&branch);
    let one = json_without_seconds(&wall("1"));
    assert_eq!(one["wall_loss_group"], 0.0);
    assert_eq!(strip(elastic.clone()), strip(one));
    let lossy = json_without_seconds(&wall("0.9"));
    let borders = json_without_seconds(&[
        "hydro",
        "borders",
        "--omega",
        "4",
        "--lambda",
        "81.09",
        "--mu-wall",
        "0.9",
        "--r-int",
        "22",
        "--json",
    ]);
    let f_cont = lossy["marginal_f_continuous"].as_f64().unwrap();
    let f_border = borders["marginal_f"][0].as_f64().unwrap();
    assert!((f_cont - f_border).abs() < 1e-8, "{f_cont} vs {f_border}");
    let (fe, fl) = (
        elastic["bifurcation_f"].as_f64().unwrap(),
        lossy["bifurcation_f"].as_f64().unwrap(),
    );
    assert!(fl - fe > 5e-3, "elastic {fe}, lossy {fl}");
    assert!(
        (fl - f_cont).abs() < 2e-3,
        "discrete {fl} vs continuous {f_cont}"
    );

    let binodal = [
        "hydro",
        "binodal",
        "--lambda",
        "81.09",
        "--omega-from",
        "4",
        "--omega-to",
        "4",
        "--points",
        "1",
        "--nr",
        "12",
        "--ntheta",
        "8",
        "--json",
    ];
    let elastic = json_without_seconds(&binodal);
    let one = json_without_seconds(&[&binodal[..], &["--mu-wall", "1", "--r-int", "22"]].concat());
    assert_eq!(strip(elastic.clone()), strip(one));
    let lossy =
        json_without_seconds(&[&binodal[..], &["--mu-wall", "0.9", "--r-int", "22"]].concat());
    let f_bin = lossy["points"][0]["marginal_f"][0].as_f64().unwrap();
    assert!((f_bin - f_border).abs() < 1e-7, "{f_bin} vs {f_border}");
    assert_ne!(elastic["points"], lossy["points"]);
}

/// `hydro borders --wall-bc`: `ideal` is the default bitwise; `jump` needs
/// `--r-int` (exit 2 naming it), a bad value names `--wall-bc`; the jump
/// JSON names its condition and widens the spinodal around the k = 1
/// interval (the spinodal's check against P_jump(f) is in `stability`).
#[test]
fn borders_take_the_temperature_jump() {
    let base = [
        "hydro", "borders", "--omega", "5", "--lambda", "81.09", "--json",
    ];
    let with = |extra: &[&'static str]| [&base[..], extra].concat();
    assert_eq!(
        json_without_seconds(&base),
        json_without_seconds(&with(&["--wall-bc", "ideal"]))
    );
    let (rc, _, err) = run(&with(&["--wall-bc", "jump"]));
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("--r-int"), "{err}");
    let (rc, _, err) = run(&with(&["--wall-bc", "sticky", "--r-int", "22"]));
    assert_eq!(rc, 2, "{err}");
    assert!(err.contains("--wall-bc"), "{err}");
    let ideal = json_without_seconds(&base);
    let jump = json_without_seconds(&with(&["--wall-bc", "jump", "--r-int", "22"]));
    assert_eq!(jump["wall_bc"], "jump");
    assert_eq!(jump["r_int"], 22.0);
    let g = |v: &serde_json::Value, k: &str, i: usize| v[k][i].as_f64().unwrap();
    assert!(g(&jump, "spinodal_f", 0) < g(&ideal, "spinodal_f", 0));
    assert!(g(&jump, "spinodal_f", 0) < g(&jump, "marginal_f", 0));
    assert!(g(&jump, "marginal_f", 1) < g(&jump, "spinodal_f", 1));
}

/// `--mu-wall 1` is the elastic wall bitwise on the remaining commands:
/// `critical` (JSON but for the wall's fields), `curves` and `dispersion`
/// (the CSV files byte for byte but for provenance lines naming the
/// command), both settings for `curves`.
#[test]
fn mu_wall_one_is_elastic_on_critical_curves_and_dispersion() {
    let strip = |mut v: serde_json::Value| {
        for k in ["mu_wall", "r_int", "wall_loss_group"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    let crit = ["hydro", "critical", "--omega", "5", "--json"];
    assert_eq!(
        json_without_seconds(&crit),
        strip(json_without_seconds(
            &[&crit[..], &["--mu-wall", "1", "--r-int", "22"]].concat()
        ))
    );
    let dir = std::env::temp_dir().join(format!("ga-muw1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = |path: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(str::to_owned)
            .collect()
    };
    let cases: [(&str, Vec<&str>); 3] = [
        (
            "curves",
            vec![
                "hydro", "curves", "--omega", "4", "--lambda", "81.09", "--points", "12",
            ],
        ),
        (
            "curves-swapped",
            vec![
                "hydro",
                "curves",
                "--omega",
                "4",
                "--lambda",
                "300",
                "--points",
                "12",
                "--swapped",
            ],
        ),
        (
            "dispersion",
            vec![
                "hydro",
                "dispersion",
                "--omega",
                "5",
                "--lambda",
                "81.09",
                "--f",
                "0.06",
                "--kmax",
                "3",
            ],
        ),
    ];
    for (name, args) in cases {
        let (a, b) = (
            dir.join(format!("{name}-a.csv")),
            dir.join(format!("{name}-b.csv")),
        );
        let (sa, sb) = (a.to_str().unwrap(), b.to_str().unwrap());
        let (rc, _, err) = run(&[&args[..], &["--csv", sa]].concat());
        assert_eq!(rc, 0, "{name}: {err}");
        let (rc, _, err) =
            run(&[&args[..], &["--csv", sb, "--mu-wall", "1", "--r-int", "22"]].concat());
        assert_eq!(rc, 0, "{name}: {err}");
        crate::issue26::assert_csv_dialect(&a);
        crate::issue26::assert_csv_dialect(&b);
        let (da, db) = (data(&a), data(&b));
        assert!(da.len() > 2, "{name}: {da:?}");
        assert_eq!(da, db, "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
