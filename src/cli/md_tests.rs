//! Unit tests of the `md` command line.
use super::*;
use crate::md::Domain;
use clap::Parser;

fn args(extra: &[&str]) -> RunArgs {
    let mut a = vec!["validate", "md", "run"];
    a.extend_from_slice(extra);
    match crate::cli::Cli::try_parse_from(a).unwrap().command {
        crate::cli::Command::Md(MdArgs {
            command: MdCommand::Run(r),
        }) => *r,
        _ => unreachable!(),
    }
}

#[test]
fn f_and_nu_flags_give_the_papers_n() {
    // Paper case (b): N = 5267, Ω = 4, R_int = 22 ⇒ f = 0.19999.
    let f = crate::units::f_of_n(5267, 22.0, 4.0);
    let (c, _) = settings(&args(&["--f", &f.to_string()])).unwrap();
    assert_eq!(c.n(), 5267);
    let nu = crate::units::nu_of_f(f);
    let (c, _) = settings(&args(&["--nu", &nu.to_string()])).unwrap();
    assert_eq!(c.n(), 5267);
    assert!((c.nu() - nu).abs() < 1e-12);
    // ν and f differ by π/(2√3) ≈ 0.9069: never mixed up.
    assert!((nu / f - std::f64::consts::PI / (2.0 * 3f64.sqrt())).abs() < 1e-12);
}

#[test]
fn box_side_from_n_and_nu_and_settings() {
    let (c, _) = settings(&args(&["--box", "--n", "4096", "--nu", "0.45"])).unwrap();
    assert!((c.nu() - 0.45).abs() < 1e-12);
    let (c, _) = settings(&args(&["--n", "100", "--swapped", "--mu-wall", "0.8"])).unwrap();
    match c.domain() {
        Domain::Annulus { inner, outer, .. } => {
            assert_eq!(*inner, crate::md::WallKind::Inelastic { mu_wall: 0.8 });
            assert!(matches!(outer, crate::md::WallKind::Thermal { .. }));
        }
        _ => panic!("annulus expected"),
    }
    let (c, _) = settings(&args(&["--n", "100", "--mu-wall", "0.8"])).unwrap();
    match c.domain() {
        Domain::Annulus { inner, outer, .. } => {
            assert!(matches!(inner, crate::md::WallKind::Thermal { .. }));
            assert_eq!(*outer, crate::md::WallKind::Inelastic { mu_wall: 0.8 });
        }
        _ => panic!("annulus expected"),
    }
}

#[test]
fn bench_targets_are_issue_27s_in_run_ratios() {
    let row = |case: &str, n: usize, nu: f64, ns: f64, rr: f64| crate::md::bench::BenchRow {
        case: case.into(),
        n,
        nu,
        collisions: 1,
        seconds: 1.0,
        collisions_per_second: 1e9 / ns,
        collisions_per_second_runs: vec![1e9 / ns],
        cpu_time: true,
        events_per_collision: 2.0,
        stale_per_collision: 0.1,
        ns_per_collision: ns,
        bytes_per_disk: 153.0,
        grid_bytes: 100 * n,
        cell_side: 1.0,
        rate_over_dense_box: rr,
        tc_elastic_collisions: 0,
    };
    let rows = vec![
        row("box N=4096 nu=0.45", 4096, 0.45, 400.0, 1.0),
        row(
            "paper annulus N=527 Omega=5 R_int=22 mu=0.92",
            527,
            0.011,
            1000.0,
            0.4,
        ),
        row("box N=50176 nu=0.45", 50_176, 0.45, 900.0, 400.0 / 900.0),
    ];
    let t = bench_targets(&rows);
    let get = |name: &str| t.iter().find(|t| t.name.starts_with(name)).unwrap();
    let cost = get("cost per collision N=50176 / N=4096");
    assert!((cost.value - 2.25).abs() < 1e-12 && !cost.met);
    let mem = get("bytes per disk");
    assert!((mem.value - 253.0).abs() < 1e-12 && !mem.met);
    let paper = get("rate / dense box, paper N=527 Omega=5");
    assert!((paper.value - 0.4).abs() < 1e-12 && !paper.met);
    // a paper case without a row is an unmet target, not a pass
    let missing = get("rate / dense box, paper N=5267 Omega=4");
    assert!(missing.value == 0.0 && !missing.met);
}
