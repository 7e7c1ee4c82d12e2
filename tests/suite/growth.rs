//! `validate hydro growth` / `dispersion` (issue 16): JSON fields, exit
//! codes, CSV.
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_validate");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).output().unwrap()
}

#[test]
fn growth_json_has_the_documented_fields_and_a_static_mode_at_the_border() {
    // Ω = 3, Λ = 81.09 (R_int = 22): 1-D marginal border f_min = 0.0993023372.
    let o = run(&[
        "hydro",
        "growth",
        "--omega",
        "3",
        "--lambda",
        "81.09",
        "--f",
        "0.0993023372",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "gamma",
        "eigenvalues",
        "static",
        "k",
        "seconds",
        "real",
        "velocity_amplitude",
        "mu",
        "r_int",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert!(v["gamma"].as_f64().unwrap().abs() < 1e-8, "{v}");
    assert_eq!(v["static"], serde_json::Value::Bool(true));
    assert_eq!(v["k"], 1);
    let e = v["eigenvalues"].as_array().unwrap();
    assert!(e.len() >= 2 && e[0].as_array().unwrap().len() == 2);
}

#[test]
fn growth_bad_input_exits_2_naming_the_parameter() {
    for (args, name) in [
        (vec!["--f", "0.1", "--k", "0"], "--k"),
        (vec!["--f", "0.1", "--r-int", "2"], "--r-int"),
        (vec!["--f", "0.1", "--grid", "3"], "--grid"),
        (vec!["--f", "7"], "--f"),
        (vec!["--f", "0.1", "--z-omega", "3"], "--z-omega"),
    ] {
        let mut a = vec!["hydro", "growth", "--omega", "3", "--lambda", "81.09"];
        a.extend(args);
        let o = run(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains(name), "{a:?}: {err}");
    }
}

#[test]
fn dispersion_csv_has_one_row_per_k() {
    let dir = std::env::temp_dir().join(format!("granular_growth_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("d.csv");
    let o = run(&[
        "hydro",
        "dispersion",
        "--omega",
        "5",
        "--lambda",
        "81.09",
        "--f",
        "0.075",
        "--kmax",
        "3",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[0].starts_with("f [1],z_omega [1],k [1],gamma ["));
    crate::issue26::assert_csv_dialect(&csv);
    // k = 1, 2 grow at Ω = 5 near k_max's f (k(f) = 2.377), k = 3 decays.
    let g: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    assert!(g[0] > g[1] && g[1] > 0.0 && g[2] < 0.0, "{g:?}");
    let o = run(&[
        "hydro",
        "dispersion",
        "--omega",
        "5",
        "--lambda",
        "81.09",
        "--f-from",
        "0.05",
        "--f-to",
        "0.06",
        "--points",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}
