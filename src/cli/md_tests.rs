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
