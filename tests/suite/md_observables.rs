//! Integration tests: MD observables and `validate md run` (the built binary).
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run the built `validate` binary (shared with `md_cli`).
pub(crate) fn validate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_validate"))
        .args(args)
        .output()
        .expect("the validate binary runs")
}

/// A fresh scratch folder for one test (shared with `md_cli`; names must
/// be unique across both modules).
pub(crate) fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ga-mdobs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A tiny, fast annulus run: N = 60, R_int = 5, Ω = 2.5 (ν ≈ 0.11).
const TINY: &[&str] = &[
    "md",
    "run",
    "--r-int",
    "5",
    "--omega",
    "2.5",
    "--n",
    "60",
    "--mu",
    "0.9",
    "--seed",
    "7",
    "--warmup-cpp",
    "20",
    "--cpp",
    "300",
    "--sample-every-cpp",
    "5",
];

/// [`TINY`] with `extra` flag–value pairs replacing or adding to its own.
fn tiny(extra: &[&str]) -> Output {
    let mut a: Vec<&str> = TINY.to_vec();
    for pair in extra.chunks(2) {
        match a.iter().position(|x| *x == pair[0]) {
            Some(i) if pair.len() == 2 => a[i + 1] = pair[1],
            _ => a.extend_from_slice(pair),
        }
    }
    validate(&a)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Bad input: exit code 2 and one line naming the parameter.
fn assert_bad(extra: &[&str], flag: &str) {
    let o = tiny(extra);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{extra:?}: {e}");
    assert_eq!(
        e.trim_end().lines().count(),
        1,
        "{extra:?}: one line expected, got {e}"
    );
    assert!(e.contains(flag), "{extra:?}: {e} should name {flag}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_inputs_exit_2_naming_the_parameter() {
    assert_bad(&["--omega", "1"], "--omega");
    assert_bad(&["--omega", "0.5"], "--omega");
    assert_bad(&["--omega", "NaN"], "--omega");
    assert_bad(&["--mu", "0"], "--mu");
    assert_bad(&["--mu", "1.5"], "--mu");
    assert_bad(&["--mu", "inf"], "--mu");
    assert_bad(&["--mu-wall", "0"], "--mu-wall");
    assert_bad(&["--mu-wall", "1.01"], "--mu-wall");
    assert_bad(&["--r-int", "1"], "--r-int");
    assert_bad(&["--observe", "energy,entropy"], "--observe");
    assert_bad(&["--bins", "0"], "--bins");
    assert_bad(&["--kmax", "0"], "--kmax");
    assert_bad(&["--sample-every-cpp", "0"], "--sample-every-cpp");
    assert_bad(&["--cpp", "-3"], "--cpp");
    assert_bad(&["--tc", "-1"], "--tc");
    assert_bad(&["--observe", "snapshots"], "--snapshots");
    assert_bad(&["--f", "0.1"], "--n/--f/--nu");
}

#[test]
fn bad_disk_numbers_exit_2() {
    let base = ["md", "run", "--r-int", "5", "--omega", "2.5"];
    for (n, flag) in [("0", "--n"), ("5000", "--n")] {
        let mut a = base.to_vec();
        a.extend(["--n", n]);
        let o = validate(&a);
        assert_eq!(o.status.code(), Some(2), "N = {n}: {}", stderr(&o));
        assert!(stderr(&o).contains(flag));
    }
    let o = validate(&["md", "run", "--box", "--n", "100"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--box"));
    let o = validate(&[
        "md",
        "run",
        "--box",
        "--n",
        "100",
        "--nu",
        "0.45",
        "--observe",
        "spectrum",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--observe"));
}

#[test]
fn corrupt_or_missing_checkpoint_exits_2_and_keeps_outputs() {
    let d = scratch("corrupt");
    let ck = d.join("ck.json");
    std::fs::write(&ck, "{ not a checkpoint").unwrap();
    let out = d.join("out.json");
    std::fs::write(&out, "precious").unwrap();
    let o = tiny(&[
        "--resume",
        ck.to_str().unwrap(),
        "--json",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--resume"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    assert_eq!(std::fs::read_to_string(&ck).unwrap(), "{ not a checkpoint");
    let o = tiny(&["--resume", d.join("missing.json").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&d).unwrap();
}

fn json_of(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Remove the wall-clock fields.
fn without_timing(mut v: serde_json::Value) -> serde_json::Value {
    let m = v.as_object_mut().unwrap();
    m.remove("seconds");
    m.remove("collisions_per_second");
    v
}

#[test]
fn tiny_run_has_the_documented_fields_and_is_deterministic() {
    let d = scratch("fields");
    let (a, b) = (d.join("a.json"), d.join("b.json"));
    let xyz = d.join("s.xyz");
    let all = "energy,profile,temperature,pressure,spectrum,p1,com,snapshots";
    let common = [
        "--observe",
        all,
        "--snapshots",
        xyz.to_str().unwrap(),
        "--snapshot-every",
        "20",
    ];
    let mut args = common.to_vec();
    args.extend(["--json", a.to_str().unwrap()]);
    let o = tiny(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut args = common.to_vec();
    args.extend(["--json", b.to_str().unwrap()]);
    assert_eq!(tiny(&args).status.code(), Some(0));
    let va = json_of(&a);
    for key in [
        "parameters",
        "collisions",
        "events",
        "seconds",
        "collisions_per_second",
        "tc_elastic_collisions",
    ] {
        assert!(va.get(key).is_some(), "missing {key}");
    }
    let obs = &va["observables"];
    assert!(obs["energy"]["value"].is_f64() && obs["energy"]["error"].is_f64());
    for p in ["profile"] {
        for f in ["r", "r_scaled", "value", "error"] {
            assert!(obs[p][f].is_array(), "{p}.{f}");
        }
    }
    assert!(obs["temperature"]["value"].is_f64());
    assert!(obs["temperature"]["profile"]["r"].is_array());
    assert!(obs["pressure"]["wall_inner"]["value"].is_f64());
    assert!(obs["pressure"]["profile"]["value"].is_array());
    for f in ["k", "value", "error"] {
        assert!(obs["spectrum"][f].is_array(), "spectrum.{f}");
    }
    assert!(obs["p1"]["bins"].is_array() && obs["p1"]["density"].is_array());
    assert!(obs["com"]["x"].is_array());
    assert!(obs["snapshots"]["frames"].as_u64().unwrap() >= 3);
    // The profile integrates to N.
    approx::assert_abs_diff_eq!(
        obs["profile"]["integral"].as_f64().unwrap(),
        60.0,
        epsilon = 1e-9
    );
    // Same seed, same JSON (minus wall-clock fields).
    assert_eq!(without_timing(va), without_timing(json_of(&b)));
    // Extended XYZ: N + 2 lines per frame.
    let text = std::fs::read_to_string(&xyz).unwrap();
    assert_eq!(text.lines().count() % 62, 0);
    assert!(
        text.lines()
            .nth(1)
            .unwrap()
            .contains("Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:momenta:R:3")
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn failed_run_keeps_existing_json() {
    let d = scratch("keep");
    let out = d.join("out.json");
    std::fs::write(&out, "precious").unwrap();
    // Two samples leave one virial interval: the pressure has no error
    // bar, so it is not computable — exit 1, one line, file untouched.
    let o = tiny(&[
        "--cpp",
        "5",
        "--observe",
        "pressure",
        "--json",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("pressure"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn checkpoint_then_resume_equals_uninterrupted_run() {
    let d = scratch("resume");
    let (full, part, rest, ck) = (
        d.join("full.json"),
        d.join("part.json"),
        d.join("rest.json"),
        d.join("ck.json"),
    );
    let obs = ["--observe", "energy,spectrum,pressure"];
    let run = |cpp: &str, extra: &[&str]| {
        let mut a = vec![
            "md",
            "run",
            "--r-int",
            "5",
            "--omega",
            "2.5",
            "--n",
            "60",
            "--seed",
            "3",
            "--warmup-cpp",
            "20",
            "--sample-every-cpp",
            "5",
            "--cpp",
            cpp,
        ];
        a.extend_from_slice(&obs);
        a.extend_from_slice(extra);
        let o = validate(&a);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    };
    run("200", &["--json", full.to_str().unwrap()]);
    run(
        "100",
        &[
            "--json",
            part.to_str().unwrap(),
            "--checkpoint",
            ck.to_str().unwrap(),
        ],
    );
    run(
        "200",
        &[
            "--json",
            rest.to_str().unwrap(),
            "--resume",
            ck.to_str().unwrap(),
        ],
    );
    let (a, b) = (
        without_timing(json_of(&full)),
        without_timing(json_of(&rest)),
    );
    assert_eq!(a["observables"], b["observables"]);
    assert_eq!(a["collisions"], b["collisions"]);
    assert_eq!(a["events"], b["events"]);
    // A checkpoint of another configuration is refused.
    let o = validate(&[
        "md",
        "run",
        "--r-int",
        "5",
        "--omega",
        "2.5",
        "--n",
        "61",
        "--seed",
        "3",
        "--warmup-cpp",
        "20",
        "--sample-every-cpp",
        "5",
        "--cpp",
        "200",
        "--observe",
        "energy,spectrum,pressure",
        "--resume",
        ck.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--resume"));
    std::fs::remove_dir_all(&d).unwrap();
}

mod library {
    //! Library-level runs through `run_md` (what the harness calls).
    use granular_annulus::md::observables::{ObservableKind, PlanSpec, RunPlan, run_md};
    use granular_annulus::md::{Domain, MdConfig};
    use granular_annulus::tol::{SIGMA_PASS, sigma_deviation};

    fn plan(observe: &str, warmup: f64, cpp: f64, every: f64) -> PlanSpec {
        PlanSpec {
            warmup_cpp: warmup,
            cpp,
            sample_every_cpp: every,
            observe: ObservableKind::parse_list(observe).unwrap(),
            bins: 6,
            ..PlanSpec::default()
        }
    }

    /// Elastic hard disks in a periodic box at ν = 0.2: βP/n against
    /// Henderson's equation Z = (1 + ν²/8)/(1 − ν)² (Mol. Phys. 30, 971,
    /// 1975), accurate to < 0.1 % at this density — far below the error bar.
    #[test]
    fn box_pressure_matches_the_hard_disk_eos() {
        let (n, nu) = (400usize, 0.2);
        let side = (n as f64 * std::f64::consts::FRAC_PI_4 / nu).sqrt();
        let mut cfg =
            MdConfig::new(Domain::PeriodicBox { side }, n, 1.0, 11).expect("valid config");
        cfg = cfg.with_progress(false);
        let r = run_md(
            &cfg,
            &RunPlan::new(
                plan("pressure,temperature,energy", 50.0, 2000.0, 10.0),
                &cfg,
            )
            .unwrap(),
        )
        .unwrap();
        let p = r.observables.pressure.unwrap();
        let z = p.reduced.unwrap();
        let henderson = (1.0 + nu * nu / 8.0) / (1.0 - nu).powi(2);
        let dev = sigma_deviation(z.value, z.error, henderson, 0.0);
        eprintln!(
            "box ν = 0.2: βP/n = {} ± {} (Henderson {henderson}), {dev:.2} σ",
            z.value, z.error
        );
        assert!(z.reliable, "{z:?}");
        assert!(dev < SIGMA_PASS, "{z:?} vs {henderson}");
        approx::assert_abs_diff_eq!(p.nu.unwrap(), nu, epsilon = 1e-12);
        // Elastic box: energy is conserved exactly, so the temperature is
        // the initial one up to round-off, and equipartition holds.
        let t = r.observables.temperature.unwrap();
        assert!(
            sigma_deviation(
                t.mean_vx2.value,
                t.mean_vx2.error,
                t.mean_vy2.value,
                t.mean_vy2.error
            ) < SIGMA_PASS
        );
    }

    /// The TC model must not move a paper-like observable: t_c = 10⁻⁶,
    /// 10⁻⁵ (default), 10⁻⁴ agree within SIGMA_PASS combined errors for the
    /// energy, the density next to each wall, and ⟨A_1²⟩/a_0².
    #[test]
    fn observables_do_not_depend_on_tc() {
        let run = |tc: f64| {
            let mut cfg = MdConfig::new(Domain::main_setting(8.0, 3.0, 1.0, None), 300, 0.92, 5)
                .expect("valid config");
            cfg = cfg.with_tc(tc).expect("valid t_c");
            cfg = cfg.with_progress(false);
            run_md(
                &cfg,
                &RunPlan::new(plan("energy,profile,spectrum", 300.0, 3000.0, 10.0), &cfg).unwrap(),
            )
            .unwrap()
        };
        let base = run(1e-5);
        let mut fired = vec![base.tc_elastic_collisions];
        for tc in [1e-6, 1e-4] {
            let other = run(tc);
            fired.push(other.tc_elastic_collisions);
            let (a, b) = (&base.observables, &other.observables);
            let (ea, eb) = (a.energy.as_ref().unwrap(), b.energy.as_ref().unwrap());
            let d = sigma_deviation(ea.mean.value, ea.mean.error, eb.mean.value, eb.mean.error);
            eprintln!(
                "t_c = {tc}: E {} ± {} vs {} ± {} ({d:.2} σ)",
                eb.mean.value, eb.mean.error, ea.mean.value, ea.mean.error
            );
            assert!(d < SIGMA_PASS, "energy moved by {d} σ at t_c = {tc}");
            let (pa, pb) = (a.profile.as_ref().unwrap(), b.profile.as_ref().unwrap());
            for k in [0, pa.profile.r.len() - 1] {
                let d = sigma_deviation(
                    pa.profile.value[k].unwrap(),
                    pa.profile.error[k].unwrap(),
                    pb.profile.value[k].unwrap(),
                    pb.profile.error[k].unwrap(),
                );
                assert!(d < SIGMA_PASS, "n(r) bin {k} moved by {d} σ at t_c = {tc}");
            }
            let (sa, sb) = (a.spectrum.as_ref().unwrap(), b.spectrum.as_ref().unwrap());
            let d = sigma_deviation(sa.value[0], sa.error[0], sb.value[0], sb.error[0]);
            assert!(d < SIGMA_PASS, "A_1² moved by {d} σ at t_c = {tc}");
        }
        // The guard is actually at work, more often for a longer t_c
        // (t_c = 1e-5, 1e-6, 1e-4 in that order).
        eprintln!("TC-elastic collisions for t_c = 1e-5, 1e-6, 1e-4: {fired:?}");
        assert!(
            fired[2] > fired[0] && fired[0] >= fired[1] && fired[2] > 0,
            "{fired:?}"
        );
    }
}

/// The paper-figure helpers: disk pictures, frames read back, the P_1 series.
mod paper_figures {
    use granular_annulus::hydro::WallSetting;
    use granular_annulus::md::observables::snapshots::{frame, last_frame};
    use granular_annulus::md::observables::{ObservableKind, PlanSpec, Region, RunPlan, run_md};
    use granular_annulus::md::{Domain, MdConfig};
    use granular_annulus::plot::disk_picture::disk_picture_svg;

    /// The value of attribute `name` in an SVG element line.
    fn attr(line: &str, name: &str) -> f64 {
        let key = format!(" {name}=\"");
        let start = line
            .find(&key)
            .unwrap_or_else(|| panic!("{name} in {line}"))
            + key.len();
        let end = start + line[start..].find('"').unwrap();
        line[start..end].parse().unwrap()
    }

    #[test]
    fn picture_draws_every_disk_to_scale_with_y_up() {
        let pos = [[10.0, 0.0], [0.0, 12.25], [-8.5, -9.0], [11.0, -3.0]];
        let svg =
            disk_picture_svg(&pos, 1.0, 5.0, 15.0, Some(WallSetting::Main), "N = 4 <a&b>").unwrap();
        assert_eq!(
            svg,
            disk_picture_svg(&pos, 1.0, 5.0, 15.0, Some(WallSetting::Main), "N = 4 <a&b>").unwrap()
        );
        assert!(svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("N = 4 &lt;a&amp;b&gt;"));
        let disks: Vec<&str> = svg
            .lines()
            .filter(|l| l.starts_with("<circle cx="))
            .collect();
        assert_eq!(disks.len(), pos.len());
        for (l, p) in disks.iter().zip(&pos) {
            approx::assert_abs_diff_eq!(attr(l, "cx"), p[0], epsilon = 5e-4);
            approx::assert_abs_diff_eq!(attr(l, "cy"), -p[1], epsilon = 5e-4);
            assert_eq!(attr(l, "r"), 0.5);
        }
        let inner = svg.lines().find(|l| l.contains("inner-wall")).unwrap();
        let outer = svg.lines().find(|l| l.contains("outer-wall")).unwrap();
        assert_eq!(attr(inner, "r"), 5.0);
        assert_eq!(attr(outer, "r"), 15.0);
        assert!(inner.contains("#c0392b") && !outer.contains("#c0392b"));
        // The view box holds the whole exterior wall.
        let vb: Vec<f64> = svg
            .split("viewBox=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect();
        assert!(vb[0] < -15.0 && vb[1] < -15.0 && vb[0] + vb[2] > 15.0 && vb[1] + vb[3] > 15.0);
        let swapped =
            disk_picture_svg(&pos, 1.0, 5.0, 15.0, Some(WallSetting::Swapped), "").unwrap();
        assert!(
            swapped
                .lines()
                .find(|l| l.contains("outer-wall"))
                .unwrap()
                .contains("#c0392b")
        );
    }

    #[test]
    fn picture_refuses_bad_geometry_naming_it() {
        let ok = [[6.0, 0.0]];
        let name = |r: Result<String, granular_annulus::InvalidParameter>| {
            r.unwrap_err().param.name().to_string()
        };
        assert_eq!(
            name(disk_picture_svg(
                &ok,
                0.0,
                5.0,
                15.0,
                Some(WallSetting::Main),
                ""
            )),
            "diameter"
        );
        assert_eq!(
            name(disk_picture_svg(
                &ok,
                f64::NAN,
                5.0,
                15.0,
                Some(WallSetting::Main),
                ""
            )),
            "diameter"
        );
        assert_eq!(
            name(disk_picture_svg(
                &ok,
                1.0,
                -1.0,
                15.0,
                Some(WallSetting::Main),
                ""
            )),
            "r_int"
        );
        assert_eq!(
            name(disk_picture_svg(
                &ok,
                1.0,
                5.0,
                5.0,
                Some(WallSetting::Main),
                ""
            )),
            "r_ext"
        );
        assert_eq!(
            name(disk_picture_svg(
                &[[f64::INFINITY, 0.0]],
                1.0,
                5.0,
                15.0,
                Some(WallSetting::Main),
                ""
            )),
            "positions"
        );
    }

    #[test]
    fn last_frame_reads_back_the_last_of_several_frames_exactly() {
        let region = Region::Annulus {
            r_int: 5.0,
            r_ext: 12.5,
        };
        let a = [[6.0, 0.1], [-7.0, 2.0]];
        let b = [[0.1 + 0.2, 9.876543210987654], [-1e-17, -6.5], [8.0, 1.0]];
        let vel = [[0.3, -0.1]; 3];
        let text = frame(region, 1.5, &a, &vel[..2]) + &frame(region, 2.25, &b, &vel);
        let f = last_frame(&text).unwrap();
        assert_eq!(f.time, 2.25);
        // Written shifted by R_ext (the cell starts at 0), read back
        // unshifted: equal to round-off of the shift.
        assert_eq!(f.positions.len(), b.len());
        for (p, q) in f.positions.iter().zip(&b) {
            approx::assert_abs_diff_eq!(p[0], q[0], epsilon = 4.0 * f64::EPSILON * 12.5);
            approx::assert_abs_diff_eq!(p[1], q[1], epsilon = 4.0 * f64::EPSILON * 12.5);
        }
        assert_eq!(f.text, frame(region, 2.25, &b, &vel));
        assert!(last_frame("").is_err());
        let cut: String = text.lines().take(6).collect::<Vec<_>>().join("\n");
        assert!(last_frame(&cut).unwrap_err().contains("truncated"));
        assert!(last_frame("two\nx\n").is_err());
    }

    /// P_1's A_1²/a_0² series is the spectrum's k = 1 quantity sample by
    /// sample (two code paths), so its mean is the spectrum's ⟨A_1²⟩/a_0²;
    /// the snapshot frame of the same run holds N disks between the walls.
    #[test]
    fn p1_series_matches_the_spectrum_and_frames_parse() {
        let dir = std::env::temp_dir().join(format!("ga-paperfig-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let xyz = dir.join("run.xyz");
        let mut cfg = MdConfig::new(Domain::main_setting(5.0, 2.5, 1.0, None), 60, 0.9, 3)
            .expect("valid config");
        cfg = cfg.with_progress(false);
        let plan = RunPlan::new(
            PlanSpec {
                warmup_cpp: 20.0,
                cpp: 200.0,
                sample_every_cpp: 5.0,
                observe: ObservableKind::parse_list("p1,spectrum,snapshots").unwrap(),
                kmax: 1,
                snapshots: Some(xyz.clone()),
                snapshot_every: 7,
                ..PlanSpec::default()
            },
            &cfg,
        )
        .expect("valid plan");
        let r = run_md(&cfg, &plan).unwrap();
        let p1 = r.observables.p1.unwrap();
        let sp = r.observables.spectrum.unwrap();
        assert_eq!(p1.series.len(), p1.samples);
        assert_eq!(p1.samples as u64, r.samples);
        let mean = p1.series.iter().sum::<f64>() / p1.series.len() as f64;
        assert!(
            (mean - sp.value[0]).abs() <= 1e-12 * sp.value[0].abs().max(1.0),
            "{mean} vs {}",
            sp.value[0]
        );
        approx::assert_abs_diff_eq!(mean, p1.mean.value, epsilon = 1e-12);
        assert!(p1.series.iter().all(|&a| (0.0..=4.0).contains(&a)));
        let text = std::fs::read_to_string(&xyz).unwrap();
        let f = last_frame(&text).unwrap();
        assert_eq!(f.positions.len(), 60);
        assert!(f.positions.iter().all(|p| {
            let rr = p[0].hypot(p[1]);
            (5.5 - 1e-9..=12.0 + 1e-9).contains(&rr)
        }));
        assert!(f.time <= r.time);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

mod sampling {
    //! The collision-count sampling bias and its removal by time sampling.
    use granular_annulus::md::observables::{ObservableKind, PlanSpec, RunPlan, run_md};
    use granular_annulus::md::{Domain, MdConfig};

    /// Elastic gas (μ = 1) between a thermal inner wall at T_0 = 1 and an
    /// elastic outer wall: equilibrium at T_0. Sampling right after every
    /// C-th collision weights states by the collision rate ∝ √K, so with
    /// K ~ Gamma(N, T_0) the sampled ⟨K⟩/N is T_0 (1 + 1/(2N)) exactly
    /// (VALIDATION.md, check 1); sampling at fixed times is unbiased. The
    /// same trajectories (same seeds) sampled both ways: the paired
    /// difference must be T_0/(2N) and the time-sampled T must be T_0,
    /// each within 4σ.
    #[test]
    fn time_sampling_removes_the_collision_sampling_bias() {
        let n = 76usize;
        let (mut diff, mut t_time, mut var_diff, mut var_time) = (0.0, 0.0, 0.0, 0.0);
        let seeds = [1u64, 2];
        for &seed in &seeds {
            let mut cfg = MdConfig::new(Domain::main_setting(5.0, 2.5, 1.0, None), n, 1.0, seed)
                .expect("valid config");
            cfg = cfg.with_progress(false);
            let plan = |time: Option<f64>| PlanSpec {
                warmup_cpp: 100.0,
                cpp: 30_000.0,
                sample_every_cpp: 5.0,
                sample_every_time: time,
                observe: [ObservableKind::Temperature].into_iter().collect(),
                bins: 4,
                ..PlanSpec::default()
            };
            let by_coll = run_md(&cfg, &RunPlan::new(plan(None), &cfg).unwrap()).unwrap();
            let by_time = run_md(&cfg, &RunPlan::new(plan(Some(0.5)), &cfg).unwrap()).unwrap();
            assert_eq!(by_coll.collisions, by_time.collisions);
            let (a, b) = (
                by_coll.observables.temperature.unwrap().global,
                by_time.observables.temperature.unwrap().global,
            );
            diff += a.value - b.value;
            t_time += b.value;
            // The paired difference is far less noisy than either; its
            // error is bounded by the larger of the two errors.
            var_diff += a.error.max(b.error).powi(2);
            var_time += b.error.powi(2);
        }
        let k = seeds.len() as f64;
        let (diff, t_time) = (diff / k, t_time / k);
        let (e_diff, e_time) = (var_diff.sqrt() / k, var_time.sqrt() / k);
        let bias = 1.0 / (2.0 * n as f64);
        assert!(
            (diff - bias).abs() < 4.0 * e_diff,
            "{diff} vs {bias} ± {e_diff}"
        );
        assert!(diff > 3.0 * e_diff, "bias {diff} not resolved (± {e_diff})");
        assert!((t_time - 1.0).abs() < 4.0 * e_time, "{t_time} ± {e_time}");
    }
}
