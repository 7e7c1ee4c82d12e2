//! Speed benchmark of the engine (one core): collisions per second, cost
//! per collision versus N, memory per disk.
//!
//! Cases (issue 3): the periodic box at N = 4096, ν = 0.45 (elastic hard
//! disks); the paper's annulus N = 5267, Ω = 4, R_int = 22, μ = 0.92
//! (thermal inner, elastic outer); the periodic box at ν = 0.45 with
//! N = 529, 5 041 and 50 176 ([`BOX_SIZES`]); the large dilute annulus of check 11's
//! quench, N = 86 295 ([`QUENCH_CASE`], issue 27), timed for
//! [`QUENCH_TIMED_CPP`] only. Every case is initialised and warmed up for
//! `warmup_cpp` collisions per particle (not timed) first; then each
//! round times every case once over `timed_cpp`, one case after the other,
//! for `rounds` rounds. A row's rate is its fastest round; its rate over
//! the dense box is the median over rounds of the two rates measured in
//! the same round (the machine may be shared, and a slow spell lasts
//! longer than a case: rounds meet it alike, where two repetitions of one
//! case in a row put the whole case inside or outside it). Time is
//! the CPU time of the running thread (`/proc/thread-self/schedstat`, ns;
//! wall clock only where that file is unreadable, flagged in the row), so
//! other processes on the machine do not inflate it. Timings are reported,
//! never used in results.
use crate::md::MdError;
use crate::md::config::{self, Domain, MdConfig};
use crate::md::engine::{Engine, SampleSchedule, Stop};
use serde::{Deserialize, Serialize};

/// One benchmark case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRow {
    /// Case name.
    pub case: String,
    /// Number of disks.
    pub n: usize,
    /// Covered area fraction.
    pub nu: f64,
    /// Timed disk–disk collisions.
    pub collisions: u64,
    /// Timed seconds of the faster repetition (thread CPU time).
    pub seconds: f64,
    /// Collisions per second of the faster repetition.
    pub collisions_per_second: f64,
    /// Collisions per second of each repetition, in run order.
    pub collisions_per_second_runs: Vec<f64>,
    /// True if `seconds` is thread CPU time (false: wall clock fallback).
    pub cpu_time: bool,
    /// Calendar events per disk–disk collision over both repetitions:
    /// (collisions + wall hits + cell crossings + stale entries) / collisions.
    pub events_per_collision: f64,
    /// Stale calendar entries per collision (part of the above).
    pub stale_per_collision: f64,
    /// Nanoseconds per collision.
    pub ns_per_collision: f64,
    /// Engine bytes per disk (excluding the cell grid).
    pub bytes_per_disk: f64,
    /// Bytes of the cell grid at their most over the case (warm-up and
    /// rounds: the cost model regrids as a state evolves, so the grid at
    /// the end depends on how long the case ran).
    pub grid_bytes: usize,
    /// Cell side of the grid at the end of the run, diameters.
    pub cell_side: f64,
    /// Collisions per second over that of the dense box (the first row,
    /// N = 4096, ν = 0.45): the median over rounds of the ratio within
    /// one round.
    pub rate_over_dense_box: f64,
    /// TC-model firings during the timed part.
    pub tc_elastic_collisions: u64,
}

/// Warm-up of the paper's annulus cases, collisions per particle: long
/// enough for the thermal-wall gradient and the density profile to form
/// from the uniform start (the dense box needs none).
pub const PAPER_WARMUP_CPP: f64 = 300.0;

/// The paper's annulus cases of the benchmark (issue 11): μ = 0.92,
/// R_int = 22, thermal inner and elastic outer wall; (Ω, N).
pub const PAPER_CASES: [(f64, usize); 5] = [
    (5.0, 527),
    (6.0, 1250),
    (3.0, 562),
    (5.0, 3000),
    (4.0, 5267),
];

/// The dense boxes (ν = 0.45) of the cost-versus-N rows besides N = 4096:
/// issue 27's sizes (23², 71², 224², the square-lattice boxes of the
/// side-by-side runs with the peer code).
pub const BOX_SIZES: [usize; 3] = [529, 5041, 50_176];

/// The large dilute annulus of check 11's hydrodynamic quench
/// (`md_quench_hydrodynamic_long`: Ω = 1.25, R_int = 1040, f = 0.0391,
/// μ = 0.986769, N = 86 295), from the uniform start: the one case past
/// the caches (issue 27). Timed for [`QUENCH_TIMED_CPP`] only.
pub const QUENCH_CASE: (f64, f64, usize, f64) = (1.25, 1040.0, 86_295, 0.986769);

/// Timed collisions per particle of the quench row, per repetition
/// (≈ 1.7 × 10⁵ collisions, a few seconds; the other rows use the
/// command's `timed_cpp`).
pub const QUENCH_TIMED_CPP: f64 = 2.0;

/// One benchmark case: name, configuration, warm-up cpp, own timed cpp.
pub type BenchCase = (String, MdConfig, f64, Option<f64>);

/// The benchmark configurations: name, configuration, warm-up in
/// collisions per particle (at least the run's own warm-up), and the
/// row's own timed cpp where it is not the command's.
///
/// # Errors
/// Never for the built-in cases (they are valid).
pub fn cases() -> Result<Vec<BenchCase>, MdError> {
    let boxed = |n: usize, nu: f64| -> Result<MdConfig, MdError> {
        let side = config::box_side_for_nu(n, nu)?;
        MdConfig::new(Domain::PeriodicBox { side }, n, 1.0, 1)
    };
    let paper = |omega: f64, n: usize| {
        MdConfig::new(
            Domain::main_setting(crate::paper::R_INT, omega, 1.0, None),
            n,
            crate::paper::MU,
            1,
        )
    };
    let mut out = vec![(
        "box N=4096 nu=0.45".to_string(),
        boxed(4096, 0.45)?,
        0.0,
        None,
    )];
    for (omega, n) in PAPER_CASES {
        out.push((
            format!("paper annulus N={n} Omega={omega} R_int=22 mu=0.92"),
            paper(omega, n)?,
            PAPER_WARMUP_CPP,
            None,
        ));
    }
    out.push(("box N=4096 nu=0.034".into(), boxed(4096, 0.034)?, 0.0, None));
    for n in BOX_SIZES {
        out.push((format!("box N={n} nu=0.45"), boxed(n, 0.45)?, 0.0, None));
    }
    let (omega, r_int, n, mu) = QUENCH_CASE;
    out.push((
        format!("quench annulus N={n} Omega={omega} R_int={r_int}"),
        MdConfig::new(Domain::main_setting(r_int, omega, 1.0, None), n, mu, 1)?,
        0.0,
        Some(QUENCH_TIMED_CPP),
    ));
    Ok(out)
}

/// CPU time of the calling thread in seconds, from the first field of
/// `/proc/thread-self/schedstat` (ns on the CPU); `None` if unavailable.
fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

/// Seconds of `f` on this thread (CPU time; wall clock as fallback) and
/// whether it was CPU time.
pub fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, bool) {
    let wall = std::time::Instant::now();
    let c0 = thread_cpu_seconds();
    let out = f();
    match (c0, thread_cpu_seconds()) {
        (Some(a), Some(b)) => (out, b - a, true),
        _ => (out, wall.elapsed().as_secs_f64(), false),
    }
}

/// One case while the rounds run: its engine and what it started from.
struct Running {
    name: String,
    cfg: MdConfig,
    e: Engine,
    warmup_cpp: f64,
    timed_cpp: f64,
    warm: crate::md::engine::RunSummary,
    stale0: u64,
    /// The summary after the latest timed run (the warm-up's before the
    /// first round).
    last: crate::md::engine::RunSummary,
    runs: Vec<(u64, f64)>,
    cpu_time: bool,
}

/// Median of a non-empty list (the mean of the middle two for an even
/// length); 0 for an empty one.
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let k = v.len() / 2;
    if v.len() % 2 == 1 {
        v[k]
    } else {
        0.5 * (v[k - 1] + v[k])
    }
}

/// Run every case: warm-up `warmup_cpp` for all, then `rounds` rounds that
/// each time every case once over `timed_cpp` collisions per particle;
/// with `progress`, a line on stderr per warm-up and per round (the
/// whole takes minutes).
///
/// # Errors
/// [`MdError::Invalid`] if `timed_cpp` is not > 0, `warmup_cpp` < 0 or
/// `rounds` = 0.
pub fn run_bench(
    warmup_cpp: f64,
    timed_cpp: f64,
    rounds: usize,
    progress: bool,
) -> Result<Vec<BenchRow>, MdError> {
    crate::InvalidParameter::check_gt("timed_cpp", timed_cpp, 0.0, "> 0 (finite)")?;
    crate::InvalidParameter::check_in("warmup_cpp", warmup_cpp, 0.0, f64::MAX, "≥ 0 (finite)")?;
    if rounds == 0 {
        return Err(crate::InvalidParameter::new("rounds", rounds, "≥ 1").into());
    }
    let mut running = Vec::new();
    let all = cases()?;
    let count = all.len();
    for (k, (name, cfg, case_warmup, case_timed)) in all.into_iter().enumerate() {
        let warmup_cpp = warmup_cpp.max(case_warmup);
        if progress {
            eprintln!(
                "bench md: warm-up {}/{count}, {name} ({warmup_cpp} cpp)",
                k + 1
            );
        }
        let mut e = Engine::new(&cfg)?;
        let warm = e.run(
            Stop::CollisionsPerParticle(warmup_cpp),
            SampleSchedule::none(),
            &mut [],
        )?;
        running.push(Running {
            name,
            cfg,
            stale0: e.stale_events,
            e,
            warmup_cpp,
            timed_cpp: case_timed.unwrap_or(timed_cpp),
            last: warm.clone(),
            warm,
            runs: Vec::new(),
            cpu_time: true,
        });
    }
    for round in 1..=rounds {
        if progress {
            eprintln!("bench md: round {round}/{rounds} ({count} cases)");
        }
        for c in &mut running {
            let target = c.warmup_cpp + round as f64 * c.timed_cpp;
            let (s, secs, cpu) = timed(|| {
                c.e.run(
                    Stop::CollisionsPerParticle(target),
                    SampleSchedule::none(),
                    &mut [],
                )
            });
            let s = s?;
            c.cpu_time &= cpu;
            c.runs.push((s.collisions_this_run, secs));
            c.last = s;
        }
    }
    let rate = |r: &(u64, f64)| r.0 as f64 / r.1;
    let dense: Vec<f64> = running
        .first()
        .map_or(Vec::new(), |c| c.runs.iter().map(rate).collect());
    Ok(running
        .into_iter()
        .map(|c| {
            let (best_c, best_s) = c
                .runs
                .iter()
                .copied()
                .max_by(|a, b| rate(a).total_cmp(&rate(b)))
                .unwrap_or((0, 0.0));
            let last = &c.last;
            let dc = (last.collisions - c.warm.collisions).max(1) as f64;
            let stale = c.e.stale_events - c.stale0;
            let (bpd, _) = c.e.memory_bytes();
            // the grid at its largest over the case, not where it ended
            let grid = c.e.peak_grid_bytes();
            let ratios = c
                .runs
                .iter()
                .zip(&dense)
                .filter(|&(_, &d)| d > 0.0)
                .map(|(r, d)| rate(r) / d)
                .collect();
            BenchRow {
                case: c.name,
                n: c.cfg.n(),
                nu: c.cfg.nu(),
                collisions: best_c,
                seconds: best_s,
                collisions_per_second: best_c as f64 / best_s,
                collisions_per_second_runs: c.runs.iter().map(rate).collect(),
                cpu_time: c.cpu_time,
                events_per_collision: ((last.events - c.warm.events) + stale) as f64 / dc,
                stale_per_collision: stale as f64 / dc,
                ns_per_collision: 1e9 * best_s / best_c.max(1) as f64,
                bytes_per_disk: bpd,
                grid_bytes: grid,
                cell_side: c.e.cell_side(),
                rate_over_dense_box: median(ratios),
                tc_elastic_collisions: last.tc_elastic_collisions - c.warm.tc_elastic_collisions,
            }
        })
        .collect())
}

/// The rows as a fixed-width table: the fastest and the slowest round,
/// events and stale entries per collision, memory.
pub fn table(rows: &[BenchRow]) -> String {
    let mut out = format!(
        "{:<46} {:>6} {:>5} {:>10} {:>10} {:>8} {:>7} {:>7} {:>6} {:>7} {:>10} {:>7}\n",
        "case",
        "N",
        "nu",
        "coll/s max",
        "coll/s min",
        "ns/coll",
        "ev/coll",
        "stale",
        "/box",
        "B/disk",
        "grid B max",
        "cell s"
    );
    for r in rows {
        let runs = &r.collisions_per_second_runs;
        let fastest = runs.iter().copied().fold(0.0, f64::max);
        let slowest = runs.iter().copied().fold(f64::INFINITY, f64::min);
        let slowest = if slowest.is_finite() { slowest } else { 0.0 };
        out += &format!(
            "{:<46} {:>6} {:>5.3} {:>10.3e} {:>10.3e} {:>8.1} {:>7.3} {:>7.3} {:>6.2} {:>7.1} {:>10} {:>7.3}\n",
            r.case,
            r.n,
            r.nu,
            fastest,
            slowest,
            r.ns_per_collision,
            r.events_per_collision,
            r.stale_per_collision,
            r.rate_over_dense_box,
            r.bytes_per_disk,
            r.grid_bytes,
            r.cell_side
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_of_odd_and_even_lists() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(vec![0.7]), 0.7);
        assert_eq!(median(Vec::new()), 0.0);
    }

    #[test]
    fn no_rounds_is_bad_input_before_anything_runs() {
        let e = run_bench(0.0, 1.0, 0, false).unwrap_err();
        assert!(e.to_string().contains("rounds"), "{e}");
        assert!(run_bench(0.0, 0.0, 2, false).is_err());
    }
}
