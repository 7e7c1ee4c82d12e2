//! What the transport tallies cost a comparison run: the hydro-limit
//! scenes' run ([`super::comparison_plan`]) timed with and without
//! [`ObservableKind::Transport`], in the same benchmark run.
//!
//! Both runs have the same configuration and seed, so they follow the same
//! trajectory (the tallies read the collisions, they do not change them:
//! the collision counts are checked equal). They alternate A B A B and the
//! faster of each pair counts, in thread CPU time
//! ([`crate::md::bench::timed`]), so other processes on a shared machine
//! inflate neither side. The cost is `t_with/t_without − 1`.
use super::{CompareError, comparison_plan};
use crate::md::observables::{ObservableKind, RunPlan, run_md};
use crate::md::{Domain, MdConfig};
use serde::Serialize;

/// One case: both timings and the cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CostRow {
    /// Case name.
    pub case: String,
    /// Number of disks.
    pub n: usize,
    /// Disk–disk collisions of one run (warm-up included).
    pub collisions: u64,
    /// Seconds of each run without the tallies, in run order.
    pub seconds_without: Vec<f64>,
    /// Seconds of each run with them, in run order.
    pub seconds_with: Vec<f64>,
    /// `min(with)/min(without) − 1`.
    pub cost: f64,
    /// True if every time is thread CPU time (false: wall clock).
    pub cpu_time: bool,
}

/// The hydro-limit family of check 3 (Ω = 2, f = 0.2373, Λ = 81.09, μ from
/// Λ and R_int): the quick scene's R_int = 22 and a larger 44.
pub const CASES: [f64; 2] = [22.0, 44.0];

/// Warm-up and measured length of each timed run, collisions per particle.
pub const WARMUP_CPP: f64 = 100.0;
/// Measured length (samples every [`super::DEFAULT_SAMPLE_EVERY_CPP`]).
pub const MEASURED_CPP: f64 = 300.0;

/// Time the comparison run of every case of [`CASES`] without and with
/// the transport tallies, `repetitions` times each (alternating).
///
/// # Errors
/// Configuration or run errors (none for the built-in cases);
/// [`CompareError::Invalid`] if `repetitions` is 0 or the two runs do not
/// have the same collision count.
pub fn transport_cost(repetitions: usize) -> Result<Vec<CostRow>, CompareError> {
    crate::InvalidParameter::check_in(
        "repetitions",
        repetitions as f64,
        1.0,
        100.0,
        "1 ≤ repetitions ≤ 100",
    )?;
    let (omega, f) = (2.0, 0.2373);
    let mut rows = Vec::new();
    for r_int in CASES {
        let n = crate::units::n_of_f(f, r_int, omega);
        let mu = crate::units::mu_of(crate::paper::LAMBDA, r_int);
        let cfg = MdConfig::new(Domain::main_setting(r_int, omega, 1.0, None), n, mu, 1)?;
        let with = comparison_plan(WARMUP_CPP, MEASURED_CPP, r_int, omega);
        let mut without = with.clone();
        without.observe.remove(&ObservableKind::Transport);
        let (with, without) = (RunPlan::new(with, &cfg)?, RunPlan::new(without, &cfg)?);
        let (mut t_with, mut t_without, mut cpu_time) = (Vec::new(), Vec::new(), true);
        let mut collisions = None;
        for _ in 0..repetitions {
            for (plan, times) in [(&without, &mut t_without), (&with, &mut t_with)] {
                let (res, secs, cpu) = crate::md::bench::timed(|| run_md(&cfg, plan));
                let c = res?.collisions;
                if *collisions.get_or_insert(c) != c {
                    return Err(crate::InvalidParameter::new(
                        "transport",
                        c,
                        "the same collisions with and without the tallies",
                    )
                    .into());
                }
                times.push(secs);
                cpu_time &= cpu;
            }
        }
        let best = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        rows.push(CostRow {
            case: format!("hydro limit Omega=2 f=0.2373 R_int={r_int} N={n} mu={mu:.4}"),
            n,
            collisions: collisions.unwrap_or(0),
            cost: best(&t_with) / best(&t_without) - 1.0,
            seconds_without: t_without,
            seconds_with: t_with,
            cpu_time,
        });
    }
    Ok(rows)
}

/// The rows as a fixed-width table.
pub fn table(rows: &[CostRow]) -> String {
    let mut out = format!(
        "{:<52} {:>10} {:>22} {:>22} {:>8}\n",
        "transport tallies in the comparison run", "collisions", "s without", "s with", "cost"
    );
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for r in rows {
        out += &format!(
            "{:<52} {:>10} {:>22} {:>22} {:>7.1}%\n",
            r.case,
            r.collisions,
            list(&r.seconds_without),
            list(&r.seconds_with),
            100.0 * r.cost
        );
    }
    out
}
