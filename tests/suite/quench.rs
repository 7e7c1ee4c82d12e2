//! Issue 23: the prepared annular start (`md run --start annular`) and the
//! `mode` observable.
use super::md_observables::{scratch, validate};
use granular_annulus::compare::start::annular_start;
use granular_annulus::hydro::model::HydroModel;
use granular_annulus::md::{Domain, MdConfig, Start, init};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// A dilute annulus with a strong profile: Ω = 1.5, R_int = 60, f = 0.06,
/// μ = 0.7 (Λ ≈ 2300): the density rises about fourfold towards the
/// elastic wall, the temperature falls fivefold.
fn prepared(seed: u64) -> MdConfig {
    let n = granular_annulus::md::config::n_from_f(0.06, 60.0, 1.5).unwrap();
    let cfg = MdConfig::new(Domain::main_setting(60.0, 1.5, 1.0, None), n, 0.7, seed).unwrap();
    let table = annular_start(&cfg, HydroModel::parse("jump").unwrap()).unwrap();
    cfg.with_start(Start::Radial(table)).unwrap()
}

/// Expected disks per radial bin from the table: ∫ n(r) r dr over the bin
/// (trapezoids on a fine grid), normalised to N.
fn expected_counts(cfg: &MdConfig, edges: &[f64]) -> Vec<f64> {
    let Start::Radial(t) = cfg.start() else {
        panic!("radial start")
    };
    let weight = |a: f64, b: f64| {
        let m = 200;
        let h = (b - a) / m as f64;
        (0..m)
            .map(|i| {
                let (x0, x1) = (a + i as f64 * h, a + (i + 1) as f64 * h);
                0.5 * h * (t.density_at(x0) * x0 + t.density_at(x1) * x1)
            })
            .sum::<f64>()
    };
    let w: Vec<f64> = edges.windows(2).map(|e| weight(e[0], e[1])).collect();
    let total: f64 = w.iter().sum();
    w.iter().map(|x| x / total * cfg.n() as f64).collect()
}

#[test]
fn the_annular_start_follows_n_of_r_and_t_of_r_and_is_deterministic() {
    let cfg = prepared(7);
    let pos = init::positions(&cfg).unwrap();
    assert_eq!(pos.len(), cfg.n());
    // every centre in the centre-accessible annulus, no overlap
    let (lo, hi) = (60.5, 89.5);
    let r: Vec<f64> = pos.iter().map(|p| p[0].hypot(p[1])).collect();
    assert!(r.iter().all(|&x| x >= lo && x <= hi));
    let d = granular_annulus::md::observables::min_pair_distance(&pos, None);
    assert!(d >= 1.0, "closest pair {d}");
    // radial histogram against the table: χ² over 15 bins
    let bins = 15;
    let edges: Vec<f64> = (0..=bins)
        .map(|i| lo + (hi - lo) * i as f64 / bins as f64)
        .collect();
    let mut counts = vec![0.0; bins];
    for &x in &r {
        let b = (((x - lo) / (hi - lo)) * bins as f64).floor() as usize;
        counts[b.min(bins - 1)] += 1.0;
    }
    let exp = expected_counts(&cfg, &edges);
    let chi2: f64 = counts
        .iter()
        .zip(&exp)
        .map(|(o, e)| (o - e) * (o - e) / e)
        .sum();
    let p = 1.0 - ChiSquared::new((bins - 1) as f64).unwrap().cdf(chi2);
    assert!(p > 1e-3, "radial profile χ² = {chi2:.1}, p = {p:.2e}");
    assert!(exp[bins - 1] > 3.0 * exp[0], "the profile is not flat");
    // velocities: ⟨v²⟩/2 per inner and outer third against T(r)
    let vel = init::velocities(&cfg, &pos);
    let Start::Radial(t) = cfg.start() else {
        unreachable!()
    };
    for (a, b) in [(lo, lo + 10.0), (hi - 10.0, hi)] {
        let sel: Vec<usize> = (0..r.len()).filter(|&i| r[i] >= a && r[i] < b).collect();
        let m = sel.len() as f64;
        let ke = sel
            .iter()
            .map(|&i| 0.5 * (vel[i][0] * vel[i][0] + vel[i][1] * vel[i][1]))
            .sum::<f64>()
            / m;
        let tt = sel.iter().map(|&i| t.temperature_at(r[i])).sum::<f64>() / m;
        // ½v² of a 2-D Maxwellian at T has mean T and standard deviation T
        assert!(
            (ke - tt).abs() < 4.0 * tt / m.sqrt(),
            "{a}..{b}: ½⟨v²⟩ = {ke}, T = {tt}"
        );
    }
    // seeded and bitwise reproducible; another seed differs
    assert_eq!(init::positions(&prepared(7)).unwrap(), pos);
    assert_ne!(init::positions(&prepared(8)).unwrap(), pos);
}

#[test]
fn the_start_is_refused_where_it_cannot_apply() {
    let cfg = prepared(1);
    let Start::Radial(t) = cfg.start().clone() else {
        unreachable!()
    };
    // a table that does not cover a wider annulus
    let wide = MdConfig::new(Domain::main_setting(60.0, 2.0, 1.0, None), 100, 0.92, 1).unwrap();
    let e = wide.with_start(Start::Radial(t.clone())).unwrap_err();
    assert!(e.to_string().contains("covering"), "{e}");
    // the periodic box
    let bx = MdConfig::new(Domain::PeriodicBox { side: 30.0 }, 100, 0.92, 1).unwrap();
    assert!(bx.with_start(Start::Radial(t)).is_err());
    // a deserialised config with a bad table is refused
    let mut v = serde_json::to_value(&cfg).unwrap();
    v["start"]["temperature"][3] = serde_json::json!(-1.0);
    assert!(serde_json::from_value::<MdConfig>(v).is_err());
}

#[test]
fn md_run_start_annular_and_the_mode_observable() {
    let dir = scratch("quench");
    let json = dir.join("q.json");
    let args = [
        "md",
        "run",
        "--omega",
        "1.5",
        "--r-int",
        "60",
        "--f",
        "0.06",
        "--start",
        "annular",
        "--warmup-cpp",
        "2",
        "--cpp",
        "20",
        "--sample-every-time",
        "20",
        "--observe",
        "mode,profile",
        "--kmax",
        "3",
        "--seed",
        "5",
        "--json",
    ];
    let run = |path: &std::path::Path| {
        let mut a = args.to_vec();
        a.push(path.to_str().unwrap());
        let o = validate(&a);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read_to_string(path).unwrap()
    };
    let text = run(&json);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let start = &v["parameters"]["config"]["start"];
    assert_eq!(start["kind"], "radial");
    assert!(start["source"].as_str().unwrap().contains("model jump"));
    let mode = &v["observables"]["mode"];
    assert_eq!(mode["k"], serde_json::json!([1, 2, 3]));
    let samples = mode["time"].as_array().unwrap().len();
    assert!(samples >= 2);
    for k in 0..3 {
        let re = mode["re"][k].as_array().unwrap();
        let im = mode["im"][k].as_array().unwrap();
        let a = mode["a_sq"][k].as_array().unwrap();
        assert_eq!(a.len(), samples);
        let (x, y) = (re[0].as_f64().unwrap(), im[0].as_f64().unwrap());
        assert!((a[0].as_f64().unwrap() - 4.0 * (x * x + y * y)).abs() < 1e-15);
    }
    // deterministic: the same command gives the same observables
    let again: serde_json::Value = serde_json::from_str(&run(&dir.join("q2.json"))).unwrap();
    assert_eq!(again["observables"], v["observables"]);
    // refusals name the flag: box, an unknown model, kappa-md
    let bad = |extra: &[&str], needle: &str| {
        let mut a = vec!["md", "run", "--n", "50", "--seed", "1"];
        a.extend_from_slice(extra);
        let o = validate(&a);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err}");
    };
    bad(&["--box", "--nu", "0.1", "--start", "annular"], "--start");
    bad(
        &["--start", "annular", "--start-model", "nonsense"],
        "--start-model",
    );
    bad(
        &["--start", "annular", "--start-model", "kappa-md"],
        "--start-model",
    );
}
