//! Issue 13, beyond the list: property tests of every validated settings
//! constructor with a seeded generator (no new dependency). Random finite
//! and non-finite values and extreme magnitudes go in; each call must not
//! panic and must give either `Ok` or a typed error whose message names a
//! parameter (`invalid NAME = VALUE: allowed …`).
use clap::Parser;
use granular_annulus::cli::{Cli, Command, md as climd};
use granular_annulus::hydro::{HydroParams, WallSetting};
use granular_annulus::hydro2d::{BranchOptions, Grid};
use granular_annulus::md::config::{self, Domain, MdConfig};
use granular_annulus::md::observables::{ObservableKind, PlanSpec};
use granular_annulus::sweep::spec::SweepSpec;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// SplitMix64.
struct Gen(u64);

impl Gen {
    fn u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn pick<T: Copy>(&mut self, v: &[T]) -> T {
        v[(self.u64() % v.len() as u64) as usize]
    }
    fn unit(&mut self) -> f64 {
        (self.u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A float: special values, boundaries, or ± 10^[-320, 320] log-uniform.
    fn f64(&mut self) -> f64 {
        match self.u64() % 4 {
            0 => self.pick(&[
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                f64::MIN_POSITIVE,
                f64::MAX,
                f64::MIN,
                f64::EPSILON,
                5e-324,
            ]),
            1 => self.pick(&[
                0.5,
                0.8,
                0.9,
                0.92,
                1.0,
                1.0 + 1e-15,
                2.0,
                4.0,
                5.0,
                6.0,
                10.0,
                22.0,
                100.0,
                150.0,
                1e3,
                5e3,
                1e4,
                1e5,
                1e6,
                -1.0,
                1e-3,
                1e-5,
                1e-9,
            ]),
            2 => 10f64.powf(self.unit() * 8.0 - 4.0),
            _ => {
                let m = 10f64.powf(self.unit() * 640.0 - 320.0);
                if self.u64().is_multiple_of(2) { m } else { -m }
            }
        }
    }
    fn opt(&mut self) -> Option<f64> {
        let x = self.f64();
        (self.u64().is_multiple_of(2)).then_some(x)
    }
    fn usize(&mut self) -> usize {
        match self.u64() % 3 {
            0 => self.pick(&[
                0,
                1,
                2,
                3,
                4,
                10,
                20,
                1000,
                100_000,
                10_000_000,
                10_000_001,
                usize::MAX,
            ]),
            1 => (self.u64() % 5000) as usize,
            _ => self.u64() as usize,
        }
    }
}

/// `Ok` or an error naming a parameter; a panic fails with the inputs.
fn check<T, E: std::fmt::Display>(what: &str, f: impl FnOnce() -> Result<T, E>) {
    match catch_unwind(AssertUnwindSafe(f)) {
        Err(_) => panic!("{what}: panicked"),
        Ok(Ok(_)) => {}
        Ok(Err(e)) => {
            let m = e.to_string();
            assert!(
                m.starts_with("invalid ") && m.contains(" = ") && m.contains(": allowed "),
                "{what}: error does not name a parameter: {m}"
            );
            assert!(!m.contains('\n'), "{what}: one line: {m}");
        }
    }
}

const CASES: usize = 3000;

#[test]
fn issue13_beyond_property_md_config_and_densities() {
    let mut g = Gen(13);
    for _ in 0..CASES {
        let domain = match g.u64() % 3 {
            0 => Domain::main_setting(g.f64(), g.f64(), g.f64(), g.opt()),
            1 => Domain::swapped_setting(g.f64(), g.f64(), g.f64(), g.opt()),
            _ => Domain::PeriodicBox { side: g.f64() },
        };
        let (n, mu, seed, tc) = (g.usize(), g.f64(), g.u64(), g.f64());
        let t0 = g.u64().is_multiple_of(4).then(|| g.f64());
        check(
            &format!("MdConfig::new {domain:?} N = {n}, μ = {mu}, t_c = {tc}, T_0 = {t0:?}"),
            || {
                let c = MdConfig::new(domain.clone(), n, mu, seed)?.with_tc(tc)?;
                match t0 {
                    Some(t) => c.with_initial_temperature(t).map(|_| ()),
                    None => Ok(()),
                }
            },
        );
        let (r, o, x) = (g.f64(), g.f64(), g.f64());
        check(&format!("n_from_f({x}, {r}, {o})"), || {
            config::check_annulus_geometry(r, o)?;
            config::n_from_f(x, r, o)
        });
        check(&format!("n_from_nu_annulus({x}, {r}, {o})"), || {
            config::check_annulus_geometry(r, o)?;
            config::n_from_nu_annulus(x, r, o)
        });
        let n = g.usize();
        check(&format!("box_side_for_nu({n}, {x})"), || {
            config::box_side_for_nu(n, x)
        });
    }
}

#[test]
fn issue13_beyond_property_run_plan() {
    let mut g = Gen(17);
    let cfgs = [
        MdConfig::new(Domain::main_setting(5.0, 2.5, 1.0, None), 200, 0.9, 1)
            .expect("valid config"),
        MdConfig::new(
            Domain::swapped_setting(22.0, 4.0, 2.0, Some(0.9)),
            5267,
            0.92,
            1,
        )
        .expect("valid config"),
        MdConfig::new(Domain::PeriodicBox { side: 30.0 }, 300, 1.0, 1).expect("valid config"),
        MdConfig::new(Domain::main_setting(5.0, 2.5, 1.0, None), 1, 0.9, 1).expect("valid config"),
    ];
    let kinds = ObservableKind::ALL;
    for _ in 0..CASES {
        let cfg = &cfgs[(g.u64() % cfgs.len() as u64) as usize];
        let mut observe = std::collections::BTreeSet::new();
        for k in kinds {
            if g.u64().is_multiple_of(3) {
                observe.insert(k);
            }
        }
        let plan = PlanSpec {
            warmup_cpp: g.f64(),
            cpp: g.f64(),
            sample_every_cpp: g.f64(),
            sample_every_time: g.opt(),
            observe,
            bins: g.usize(),
            kmax: g.usize(),
            p1_bin_width: g.f64(),
            snapshots: g
                .pick(&[None, Some("/tmp/never-written.xyz")])
                .map(Into::into),
            snapshot_every: g.usize(),
            max_velocity_samples: 20_000,
        };
        check(&format!("RunPlan::validate_for {plan:?}"), || {
            plan.validate_for(cfg)
        });
        check(&format!("RunPlan::engine_config {plan:?}"), || {
            plan.engine_config(cfg)
        });
    }
}

#[test]
fn issue13_beyond_property_hydro_params_and_branch_options() {
    let mut g = Gen(19);
    for _ in 0..CASES {
        let setting = g.pick(&[WallSetting::Main, WallSetting::Swapped]);
        let (o, l) = (g.f64(), g.f64());
        check(&format!("HydroParams::new({o}, {l})"), || {
            HydroParams::new(o, l, setting)
        });
        let (nr, nt, ds0, ds_max, steps, a1) =
            (g.usize(), g.usize(), g.f64(), g.f64(), g.usize(), g.f64());
        check(
            &format!("BranchOptions({nr}, {nt}, {ds0}, {ds_max}, {steps}, {a1})"),
            || {
                BranchOptions::new(nr, nt)?
                    .with_steps(ds0, ds_max)?
                    .with_max_steps(steps)?
                    .with_a1sq_max(a1)
            },
        );
        // grids only at sizes that are refused or small (no big allocations)
        if let Ok(p) = HydroParams::new(2.0, 81.09, setting) {
            let (nr, nt) = (
                g.pick(&[0, 1, 3, 4, 6, 2049, usize::MAX]),
                g.pick(&[0, 3, 4, 5, 4097]),
            );
            check(&format!("Grid::new({nr}, {nt})"), || Grid::new(&p, nr, nt));
        }
    }
}

const SPEC: &str = r#"
name = "p"
mu = MU
r_int = RINT
t_wall = TWALL
tc = TC
warmup_cpp = WARM
cpp = CPP
sample_every_cpp = EVERY
p1_bin_width = WIDTH
kmax = KMAX
bins = BINS
observables = ["energy", "p1"]
seeds = [1, 2]

[axes]
omega = [OMEGA, 3.0]
f = [F1, F2]
"#;

fn toml_f64(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:e}")
    }
}

#[test]
fn issue13_beyond_property_sweep_spec() {
    let mut g = Gen(23);
    for _ in 0..CASES / 3 {
        let mut text = SPEC.to_string();
        for key in [
            "MU", "RINT", "TWALL", "TC", "WARM", "CPP", "EVERY", "WIDTH", "OMEGA", "F1", "F2",
        ] {
            let v = if g.u64().is_multiple_of(3) {
                toml_f64(g.f64())
            } else {
                // mostly plausible values, so that deeper checks are reached
                match key {
                    "MU" => "0.9".into(),
                    "RINT" => "5.0".into(),
                    "TWALL" => "1.0".into(),
                    "TC" => "1e-5".into(),
                    "WARM" => "10.0".into(),
                    "CPP" => "40.0".into(),
                    "EVERY" => "5.0".into(),
                    "WIDTH" => "0.02".into(),
                    "OMEGA" => "2.0".into(),
                    "F1" => "0.1".into(),
                    _ => "0.2".into(),
                }
            };
            text = text.replace(key, &v);
        }
        for key in ["KMAX", "BINS"] {
            let v = g.pick(&[
                "0",
                "1",
                "5",
                "20",
                "100001",
                "-1",
                "1e3",
                "99999999999999999999",
            ]);
            text = text.replace(key, v);
        }
        check(&format!("SweepSpec::parse\n{text}"), || {
            SweepSpec::parse(&text, false).and_then(|s| s.points().map(|_| ()))
        });
    }
}

#[test]
fn issue13_beyond_property_md_run_flags() {
    let mut g = Gen(29);
    let flags = [
        "--omega",
        "--r-int",
        "--mu",
        "--mu-wall",
        "--t-wall",
        "--warmup-cpp",
        "--cpp",
        "--sample-every-cpp",
        "--tc",
        "--p1-bin-width",
        "--f",
        "--nu",
    ];
    for _ in 0..CASES {
        let mut a: Vec<String> = vec!["validate".into(), "md".into(), "run".into()];
        for f in flags {
            if g.u64().is_multiple_of(3) {
                a.push(f.into());
                a.push(format!("{}", g.f64()));
            }
        }
        if g.u64().is_multiple_of(2) {
            a.push("--n".into());
            a.push(g.usize().to_string());
        }
        if g.u64().is_multiple_of(5) {
            a.push("--box".into());
        }
        if g.u64().is_multiple_of(5) {
            a.push("--swapped".into());
        }
        for (f, v) in [("--bins", g.usize()), ("--kmax", g.usize())] {
            if g.u64().is_multiple_of(4) {
                a.push(f.into());
                a.push(v.to_string());
            }
        }
        let Ok(cli) = Cli::try_parse_from(&a) else {
            continue; // clap's own usage error (exit 2)
        };
        let Command::Md(climd::MdArgs {
            command: climd::MdCommand::Run(r),
        }) = cli.command
        else {
            unreachable!()
        };
        check(&format!("md run settings {a:?}"), || climd::settings(&r));
    }
}
