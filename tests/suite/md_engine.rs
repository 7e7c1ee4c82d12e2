//! Integration tests: the event-driven MD engine (issue 3).
//!
//! Each test checks against an independent oracle (the all-pairs reference
//! scheduler), an exact conservation law, an analytic distribution, or the
//! hard-disk equation of state; none compares with stored outputs of the
//! engine itself.
use granular_annulus::Param;
use granular_annulus::md::collide;
use granular_annulus::md::config::{self, Domain, MdConfig, WallKind};
use granular_annulus::md::oracle::Oracle;
use granular_annulus::md::sample::{Observer, SampleView};
use granular_annulus::md::{Checkpoint, Engine, MdError, SampleSchedule, Stop};
use granular_annulus::rng::{self, Purpose};
use granular_annulus::tol;

fn annulus(r_int: f64, omega: f64, inner: WallKind, outer: WallKind) -> Domain {
    Domain::Annulus {
        r_int,
        omega,
        inner,
        outer,
    }
}

fn cfg(domain: Domain, n: usize, mu: f64, seed: u64) -> MdConfig {
    let mut c = MdConfig::new(domain, n, mu, seed).expect("valid config");
    c = c.with_audit(true);
    c = c.with_progress(false);
    c
}

const THERMAL: WallKind = WallKind::Thermal { temperature: 1.0 };

/// Oracle: the fast engine (cells, stale events, tournament tree) and the
/// all-pairs reference scheduler give the identical event sequence hash
/// over the first 1e5 physical events, for several densities and both
/// wall settings.
#[test]
fn engine_matches_all_pairs_oracle() {
    let cases = [
        // (n, inner, outer, mu): dilute / moderate / dense (lattice-melt start)
        (60, THERMAL, WallKind::Elastic, 0.92),
        (200, THERMAL, WallKind::Inelastic { mu_wall: 0.99 }, 0.92),
        (200, WallKind::Elastic, THERMAL, 0.92),
        (300, THERMAL, WallKind::Elastic, 1.0),
    ];
    for (k, (n, inner, outer, mu)) in cases.into_iter().enumerate() {
        let c = cfg(annulus(5.0, 2.5, inner, outer), n, mu, 11 + k as u64);
        check_oracle(k, &c);
    }
    // dilute annuli: the cost model picks cells several diameters wide and
    // regrids as the profile forms
    for (k, (r_int, omega, n)) in [(10.0, 4.0, 60), (22.0, 5.0, 120)].into_iter().enumerate() {
        let c = cfg(
            annulus(r_int, omega, THERMAL, WallKind::Elastic),
            n,
            0.92,
            40 + k as u64,
        );
        check_oracle(10 + k, &c);
    }
}

/// Oracle in the periodic box: the engine advances and wraps disks at cell
/// crossings, the oracle only at collisions and refreshes, so the two
/// trajectories agree up to round-off, which the chaotic dynamics
/// amplifies (×e in ≈ 50 events in the dilute gas). So the oracle shadows
/// the engine: every 100 physical events it takes over the engine's state
/// ([`Oracle::resync`]), then both must give the same next 100 events,
/// kinds and ids exactly and times to 1e-9 relative. Over 20 collisions
/// per disk, for a dilute box (cells several diameters wide, chosen by the
/// cost model), a moderate and a dense one. A missed, invented or
/// reordered event breaks the sequence at once.
#[test]
fn box_engine_matches_all_pairs_oracle_event_by_event() {
    for (k, (n, nu)) in [(150usize, 0.03), (200, 0.3), (200, 0.6)]
        .into_iter()
        .enumerate()
    {
        let side = granular_annulus::md::config::box_side_for_nu(n, nu).unwrap();
        let mut c = cfg(Domain::PeriodicBox { side }, n, 0.95, 70 + k as u64);
        c = c.with_tc(0.0).expect("valid t_c");
        let mut e = Engine::new(&c).unwrap();
        let mut r = Oracle::new(&c).unwrap();
        let mut compared = 0;
        while e.collisions() < 20 * n as u64 {
            let v = e.view();
            let (p, w, t) = (v.positions.to_vec(), v.velocities.to_vec(), v.time);
            r.resync(&p, &w, t);
            for q in 0..100 {
                let a = e.step_physical().expect("events left");
                let b = r.step_event().expect("events left");
                assert_eq!(
                    (a.1, a.2, a.3),
                    (b.1, b.2, b.3),
                    "case {k} (ν = {nu}): event {q} after a resync at t = {t} differs: t {} vs {}",
                    a.0,
                    b.0
                );
                assert!(
                    (a.0 - b.0).abs() <= 1e-9 * a.0.abs().max(1.0),
                    "case {k} (ν = {nu}): event {q} after a resync at t = {t}: {} vs {}",
                    a.0,
                    b.0
                );
                compared += 1;
            }
        }
        assert!(compared >= 20 * n);
        e.audit_full().unwrap();
    }
}

fn check_oracle(k: usize, c: &MdConfig) {
    let n = c.n();
    {
        let mut e = Engine::new(c).unwrap();
        let mut r = Oracle::new(c).unwrap();
        let events = 100_000;
        e.run_physical_events(events);
        r.run_physical_events(events);
        assert_eq!(e.physical_events(), events);
        assert_eq!(
            e.event_hash(),
            r.event_hash(),
            "case {k} (N = {n}, ν = {:.3}): engine and oracle diverged",
            c.nu()
        );
        assert_eq!(e.time().to_bits(), r.time().to_bits());
        assert!(
            r.collisions() > events / 10,
            "case {k}: disk–disk collisions expected"
        );
        e.audit_full().unwrap();
    }
}

/// A run stopped at an arbitrary event count, checkpointed through JSON
/// text and resumed is bitwise identical to the uninterrupted run
/// (annulus with a thermal wall stream, and the periodic box), including
/// the sample schedule.
#[test]
fn checkpoint_restart_is_bitwise() {
    let domains = [
        annulus(6.0, 2.0, THERMAL, WallKind::Inelastic { mu_wall: 0.95 }),
        Domain::PeriodicBox { side: 20.0 },
    ];
    for d in domains {
        let c = cfg(d, 150, 0.9, 5);
        let sched = SampleSchedule {
            warmup_cpp: 5.0,
            every_cpp: Some(3.0),
            every_time: Some(0.7),
        };
        let total = Stop::Events(150_000);
        let mut a = Engine::new(&c).unwrap();
        let mut obs_a = Recorder::default();
        a.run(total, sched.clone(), &mut [&mut obs_a]).unwrap();
        for cut in [1u64, 33_333, 77_777] {
            let mut b = Engine::new(&c).unwrap();
            let mut obs_b = Recorder::default();
            b.run(Stop::Events(cut), sched.clone(), &mut [&mut obs_b])
                .unwrap();
            let text = b.checkpoint().to_json();
            let mut b = Engine::from_checkpoint(Checkpoint::from_json(&text).unwrap(), &c).unwrap();
            b.run(total, sched.clone(), &mut [&mut obs_b]).unwrap();
            assert_eq!(a.event_hash(), b.event_hash(), "cut at {cut}");
            assert_eq!(a.events(), b.events());
            assert_eq!(
                obs_a.samples, obs_b.samples,
                "sample sequence differs (cut {cut})"
            );
            assert_eq!(
                state_bits(&mut a),
                state_bits(&mut b),
                "state differs (cut {cut})"
            );
        }
    }
}

#[derive(Default)]
struct Recorder {
    samples: Vec<(u64, u64, u64)>,
}

impl Observer for Recorder {
    fn on_sample(&mut self, v: &SampleView<'_>) {
        let ke: f64 = v.velocities.iter().map(|u| u[0] * u[0] + u[1] * u[1]).sum();
        self.samples
            .push((v.time.to_bits(), v.collisions, ke.to_bits()));
    }
}

fn state_bits(e: &mut Engine) -> Vec<u64> {
    let v = e.view();
    let mut out = vec![
        v.time.to_bits(),
        v.collisions,
        v.events,
        v.tc_elastic_collisions,
    ];
    for (p, u) in v.positions.iter().zip(v.velocities) {
        out.extend([
            p[0].to_bits(),
            p[1].to_bits(),
            u[0].to_bits(),
            u[1].to_bits(),
        ]);
    }
    out.extend([
        v.acc.virial.to_bits(),
        v.acc.energy_injected.to_bits(),
        v.acc.energy_dissipated.to_bits(),
    ]);
    out
}

/// A corrupt or mismatched checkpoint is a typed error, never a panic.
#[test]
fn bad_checkpoints_are_typed_errors() {
    let c = cfg(annulus(6.0, 2.0, THERMAL, WallKind::Elastic), 100, 0.9, 1);
    let mut e = Engine::new(&c).unwrap();
    e.run(Stop::Events(5000), SampleSchedule::none(), &mut [])
        .unwrap();
    let text = e.checkpoint().to_json();
    assert!(matches!(
        Checkpoint::from_json("{not json"),
        Err(MdError::Checkpoint(_))
    ));
    let other = MdConfig::new(c.domain().clone(), c.n(), 0.8, c.seed()).unwrap();
    let ck = Checkpoint::from_json(&text).unwrap();
    assert!(matches!(
        Engine::from_checkpoint(ck.clone(), &other),
        Err(MdError::Checkpoint(_))
    ));
    let mut tampered = ck.clone();
    tampered.digest = "00".repeat(32);
    assert!(matches!(
        Engine::from_checkpoint(tampered, &c),
        Err(MdError::Checkpoint(_))
    ));
    let edited = text.replacen("\"collisions\":", "\"collisions\":1", 1);
    match Checkpoint::from_json(&edited) {
        Ok(ck) => assert!(matches!(
            Engine::from_checkpoint(ck, &c),
            Err(MdError::Checkpoint(_))
        )),
        Err(e) => assert!(matches!(e, MdError::Checkpoint(_))),
    }
    assert!(Engine::from_checkpoint(ck, &c).is_ok());
}

/// TC model: at μ = 0.5 and ν = 0.7 (inelastic collapse without it) the run
/// finishes, and the guard fired.
#[test]
fn tc_model_prevents_inelastic_collapse_hang() {
    let (r_int, omega) = (5.0, 3.0);
    let n = config::n_from_nu_annulus(0.7, r_int, omega).unwrap();
    let c = cfg(annulus(r_int, omega, THERMAL, WallKind::Elastic), n, 0.5, 3);
    let mut e = Engine::new(&c).unwrap();
    let s = e
        .run(
            Stop::CollisionsPerParticle(200.0),
            SampleSchedule::none(),
            &mut [],
        )
        .unwrap();
    assert!(s.collisions >= (200.0 * n as f64) as u64);
    assert!(s.tc_elastic_collisions > 0, "TC guard never fired: {s:?}");
    assert!(s.time > 0.0 && s.time.is_finite());
}

/// Closed elastic annulus (μ = 1, both walls elastic): energy conserved to
/// 1e-9 relative over 1e6 collisions, with the overlap audit on throughout.
/// (The 1e7 version is `energy_conservation_1e7_collisions`, ignored.)
#[test]
fn closed_elastic_annulus_conserves_energy() {
    conserve(1_000_000);
}

/// The full criterion: 1e7 collisions. `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn energy_conservation_1e7_collisions() {
    conserve(10_000_000);
}

fn conserve(collisions: u64) {
    let c = cfg(
        annulus(10.0, 2.0, WallKind::Elastic, WallKind::Elastic),
        400,
        1.0,
        9,
    );
    let mut e = Engine::new(&c).unwrap();
    let ke0 = e.kinetic_energy();
    let s = e
        .run(
            Stop::CollisionsPerParticle(collisions as f64 / 400.0),
            SampleSchedule::none(),
            &mut [],
        )
        .unwrap();
    assert!(s.collisions >= collisions);
    let rel = (e.kinetic_energy() - ke0).abs() / ke0;
    assert!(rel < 1e-9, "relative energy drift {rel:e}");
    assert_eq!(s.tc_elastic_collisions, 0);
}

/// Inelastic runs close the energy ledger (injected − dissipated = ΔKE) to
/// round-off (the audit checks it periodically; here once more at the end).
#[test]
fn energy_ledger_closes_with_thermal_and_inelastic_walls() {
    let c = cfg(
        annulus(8.0, 2.5, THERMAL, WallKind::Inelastic { mu_wall: 0.9 }),
        300,
        0.8,
        4,
    );
    let mut e = Engine::new(&c).unwrap();
    e.run(
        Stop::CollisionsPerParticle(300.0),
        SampleSchedule::none(),
        &mut [],
    )
    .unwrap();
    let v = e.view();
    assert!(v.acc.energy_injected > 0.0 && v.acc.energy_dissipated > 0.0);
    let scale = v.acc.energy_injected + v.acc.energy_dissipated;
    let res = e.energy_ledger_residual();
    assert!(
        res.abs() < tol::ENERGY_LEDGER_REL * scale,
        "residual {res:e} of {scale:e}"
    );
}

/// Kolmogorov–Smirnov statistic of `x` against the CDF `f`.
fn ks(mut x: Vec<f64>, f: impl Fn(f64) -> f64) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            let c = f(v);
            (c - i as f64 / n).abs().max((c - (i + 1) as f64 / n).abs())
        })
        .fold(0.0, f64::max)
}

/// The thermal-wall sampler draws the flux-weighted Maxwellian: normal
/// speed Rayleigh, P(u_n < u) = 1 − exp(−u²/2T), tangential N(0, T)
/// (KS tests at the suite's significance level).
#[test]
fn thermal_wall_emission_is_flux_weighted() {
    use statrs::distribution::{ContinuousCDF, Normal};
    let t = 2.0;
    let mut r = rng::stream(99, Purpose::ThermalWall(0));
    let e_in = [0.6, 0.8];
    let draws: Vec<[f64; 2]> = (0..50_000)
        .map(|_| collide::thermal_emission(e_in, t, &mut r))
        .collect();
    let un: Vec<f64> = draws
        .iter()
        .map(|v| v[0] * e_in[0] + v[1] * e_in[1])
        .collect();
    let ut: Vec<f64> = draws
        .iter()
        .map(|v| -v[0] * e_in[1] + v[1] * e_in[0])
        .collect();
    assert!(un.iter().all(|&u| u >= 0.0), "emitted into the wall");
    let n = un.len() as f64;
    let crit = (-(tol::SIGNIFICANCE / 2.0).ln() / 2.0).sqrt() / n.sqrt();
    let d_n = ks(un.clone(), |u| 1.0 - (-u * u / (2.0 * t)).exp());
    let normal = Normal::new(0.0, t.sqrt()).unwrap();
    let d_t = ks(ut, |u| normal.cdf(u));
    assert!(d_n < crit, "normal component: KS D = {d_n} ≥ {crit}");
    assert!(d_t < crit, "tangential component: KS D = {d_t} ≥ {crit}");
    // a half-Maxwellian (the known error) is rejected by the same test
    let d_half = ks(un, |u| 2.0 * normal.cdf(u) - 1.0);
    assert!(
        d_half > crit,
        "test cannot tell Rayleigh from half-Maxwellian"
    );
}

/// Elastic gas between two thermal walls at T_w equilibrates to T = T_w
/// (a plain or half Maxwellian emission would give a colder gas).
#[test]
fn elastic_gas_between_thermal_walls_has_wall_temperature() {
    let t_w = 1.0;
    let c = cfg(annulus(4.0, 2.0, THERMAL, THERMAL), 40, 1.0, 21);
    let mut e = Engine::new(&c).unwrap();
    let mut obs = Recorder::default();
    let sched = SampleSchedule {
        warmup_cpp: 50.0,
        every_cpp: None,
        every_time: Some(2.0),
    };
    e.run(Stop::CollisionsPerParticle(6050.0), sched, &mut [&mut obs])
        .unwrap();
    // temperature per sample: Σ v² / (2 N)  (2-D, m = 1)
    let temps: Vec<f64> = obs
        .samples
        .iter()
        .map(|s| f64::from_bits(s.2) / (2.0 * 40.0))
        .collect();
    let (mean, err) = block_mean(&temps, 20);
    assert!(
        (mean - t_w).abs() < tol::SIGMA_PASS * err,
        "T = {mean} ± {err}, wall at {t_w}"
    );
    assert!(err < 0.02, "too noisy to tell ({err})");
}

fn block_mean(x: &[f64], blocks: usize) -> (f64, f64) {
    let m = x.len() / blocks;
    let means: Vec<f64> = (0..blocks)
        .map(|b| x[b * m..(b + 1) * m].iter().sum::<f64>() / m as f64)
        .collect();
    let mean = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (blocks as f64 - 1.0);
    (mean, (var / blocks as f64).sqrt())
}

/// Periodic box, elastic hard disks at ν = 0.45: the compressibility factor
/// from the collisional virial, Z = 1 + Σ r·Δp / (2 t N T), agrees with
/// Henderson's Z = (1 + ν²/8)/(1 − ν)² (Mol. Phys. 30, 971, 1975; accurate
/// to ≈ 0.5 % at this density) within 1 %.
#[test]
fn periodic_box_hard_disk_equation_of_state() {
    let nu = 0.45;
    let n = 1000;
    let side = config::box_side_for_nu(n, nu).unwrap();
    let c = cfg(Domain::PeriodicBox { side }, n, 1.0, 8);
    let mut e = Engine::new(&c).unwrap();
    e.run(
        Stop::CollisionsPerParticle(20.0),
        SampleSchedule::none(),
        &mut [],
    )
    .unwrap();
    let (t0, w0) = (e.time(), e.view().acc.virial);
    e.run(
        Stop::CollisionsPerParticle(220.0),
        SampleSchedule::none(),
        &mut [],
    )
    .unwrap();
    let v = e.view();
    let temp = v
        .velocities
        .iter()
        .map(|u| u[0] * u[0] + u[1] * u[1])
        .sum::<f64>()
        / (2.0 * n as f64);
    let z = 1.0 + (v.acc.virial - w0) / (2.0 * (v.time - t0) * n as f64 * temp);
    let henderson = (1.0 + nu * nu / 8.0) / ((1.0 - nu) * (1.0 - nu));
    assert!(
        (z / henderson - 1.0).abs() < 0.01,
        "Z = {z}, Henderson {henderson}"
    );
}

/// Bad configurations cannot be built: typed errors naming the parameter
/// (so `Engine::new` only ever sees a valid one).
#[test]
fn bad_configs_cannot_be_built() {
    let param = |r: Result<MdConfig, MdError>| match r {
        Err(MdError::Invalid(p)) => p.param,
        other => panic!("expected invalid input, got {other:?}"),
    };
    let new = |d: Domain, n: usize, mu: f64| MdConfig::new(d, n, mu, 1);
    let ok = annulus(22.0, 4.0, THERMAL, WallKind::Elastic);
    assert!(Engine::new(&cfg(ok.clone(), 500, 0.92, 1)).is_ok());
    let d = annulus(22.0, 0.5, THERMAL, WallKind::Elastic);
    assert_eq!(param(new(d, 500, 0.92)), Param::Omega);
    let d = annulus(f64::INFINITY, 4.0, THERMAL, WallKind::Elastic);
    assert_eq!(param(new(d, 500, 0.92)), Param::RInt);
    let d = annulus(22.0, 4.0, THERMAL, WallKind::Inelastic { mu_wall: 0.0 });
    assert_eq!(param(new(d, 500, 0.92)), Param::MuWall);
    assert_eq!(param(new(ok.clone(), 500, 1.2)), Param::Mu);
    assert_eq!(param(new(ok.clone(), 30_000, 0.92)), Param::N);
    assert_eq!(
        param(new(ok, 500, 0.92).unwrap().with_tc(f64::NAN)),
        Param::Tc
    );
    assert_eq!(
        param(new(Domain::PeriodicBox { side: 3.0 }, 4, 1.0)),
        Param::BoxSide
    );
}

/// TC sensitivity (issue 3): in the paper's case (N = 5267, Ω = 4,
/// R_int = 22, μ = 0.92) the time-averaged kinetic energy does not move
/// beyond its error bars when t_c changes 10× either way around the
/// default. Slow (~30 s in release): ignored in the suite.
#[test]
#[ignore]
fn tc_default_is_harmless_in_the_paper_case() {
    let mut means = Vec::new();
    for tc in [
        config::TC_DEFAULT / 10.0,
        config::TC_DEFAULT,
        config::TC_DEFAULT * 10.0,
    ] {
        let mut c = cfg(Domain::main_setting(22.0, 4.0, 1.0, None), 5267, 0.92, 7);
        c = c.with_tc(tc).expect("valid t_c");
        c = c.with_audit(false);
        let mut e = Engine::new(&c).unwrap();
        let mut obs = Recorder::default();
        let sched = SampleSchedule {
            warmup_cpp: 100.0,
            every_cpp: Some(2.0),
            every_time: None,
        };
        let s = e
            .run(Stop::CollisionsPerParticle(700.0), sched, &mut [&mut obs])
            .unwrap();
        let ke: Vec<f64> = obs
            .samples
            .iter()
            .map(|s| 0.5 * f64::from_bits(s.2))
            .collect();
        let (m, err) = block_mean(&ke, 10);
        eprintln!(
            "t_c = {tc:e}: <KE> = {m} ± {err}, TC fired {} times",
            s.tc_elastic_collisions
        );
        means.push((m, err));
    }
    for &(m, e) in &[means[0], means[2]] {
        let dev = tol::sigma_deviation(m, e, means[1].0, means[1].1);
        assert!(dev < tol::SIGMA_PASS, "<KE> moved by {dev:.2} σ: {means:?}");
    }
}
