//! Speed benchmark of the engine (one core): collisions per second, cost
//! per collision versus N, memory per disk.
//!
//! Cases (issue 3): the periodic box at N = 4096, ν = 0.45 (elastic hard
//! disks); the paper's annulus N = 5267, Ω = 4, R_int = 22, μ = 0.92
//! (thermal inner, elastic outer); the periodic box at ν = 0.45 with
//! N = 529, 5 041 and 50 176 ([`BOX_SIZES`]); the large dilute annulus of check 11's
//! quench, N = 86 295 ([`QUENCH_CASE`], issue 27), timed for
//! [`QUENCH_TIMED_CPP`] only. Each case is initialised, warmed up for
//! `warmup_cpp` collisions per particle (not timed), then timed over
//! `timed_cpp`, twice in a row (the machine may be shared: both
//! repetitions are reported, the faster one is the row's rate). Time is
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
    /// Bytes of the cell grid.
    pub grid_bytes: usize,
    /// Cell side of the grid at the end of the run, diameters.
    pub cell_side: f64,
    /// Collisions per second over that of the dense box (the first row,
    /// N = 4096, ν = 0.45) of the same benchmark run.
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

/// Run every case: warm-up `warmup_cpp`, then `timed_cpp` collisions per
/// particle timed, twice.
///
/// # Errors
/// [`MdError::Invalid`] if `timed_cpp` is not > 0 or `warmup_cpp` < 0.
pub fn run_bench(warmup_cpp: f64, timed_cpp: f64) -> Result<Vec<BenchRow>, MdError> {
    crate::InvalidParameter::check_gt("timed_cpp", timed_cpp, 0.0, "> 0 (finite)")?;
    crate::InvalidParameter::check_in("warmup_cpp", warmup_cpp, 0.0, f64::MAX, "≥ 0 (finite)")?;
    let mut rows = Vec::new();
    for (name, cfg, case_warmup, case_timed) in cases()? {
        let warmup_cpp = warmup_cpp.max(case_warmup);
        let timed_cpp = case_timed.unwrap_or(timed_cpp);
        let mut e = Engine::new(&cfg)?;
        let warm = e.run(
            Stop::CollisionsPerParticle(warmup_cpp),
            SampleSchedule::none(),
            &mut [],
        )?;
        let (c0, ev0, st0, tc0) = (
            warm.collisions,
            warm.events,
            e.stale_events,
            warm.tc_elastic_collisions,
        );
        let mut runs = Vec::new();
        let mut cpu_time = true;
        let mut last = warm;
        for rep in 1..=2 {
            let target = warmup_cpp + rep as f64 * timed_cpp;
            let (s, secs, cpu) = timed(|| {
                e.run(
                    Stop::CollisionsPerParticle(target),
                    SampleSchedule::none(),
                    &mut [],
                )
            });
            let s = s?;
            cpu_time &= cpu;
            runs.push((s.collisions_this_run, secs));
            last = s;
        }
        let (best_c, best_s) = runs
            .iter()
            .copied()
            .max_by(|a, b| (a.0 as f64 / a.1).total_cmp(&(b.0 as f64 / b.1)))
            .unwrap_or((0, 0.0));
        let dc = (last.collisions - c0).max(1) as f64;
        let (bpd, grid) = e.memory_bytes();
        rows.push(BenchRow {
            case: name,
            n: cfg.n(),
            nu: cfg.nu(),
            collisions: best_c,
            seconds: best_s,
            collisions_per_second: best_c as f64 / best_s,
            collisions_per_second_runs: runs.iter().map(|r| r.0 as f64 / r.1).collect(),
            cpu_time,
            events_per_collision: ((last.events - ev0) + (e.stale_events - st0)) as f64 / dc,
            stale_per_collision: (e.stale_events - st0) as f64 / dc,
            ns_per_collision: 1e9 * best_s / best_c.max(1) as f64,
            bytes_per_disk: bpd,
            grid_bytes: grid,
            cell_side: e.cell_side(),
            rate_over_dense_box: 0.0,
            tc_elastic_collisions: last.tc_elastic_collisions - tc0,
        });
    }
    let dense = rows.first().map_or(0.0, |r| r.collisions_per_second);
    for r in &mut rows {
        r.rate_over_dense_box = if dense > 0.0 {
            r.collisions_per_second / dense
        } else {
            0.0
        };
    }
    Ok(rows)
}

/// The rows as a fixed-width table: both repetitions, events and stale
/// entries per collision, memory.
pub fn table(rows: &[BenchRow]) -> String {
    let mut out = format!(
        "{:<46} {:>6} {:>5} {:>10} {:>10} {:>8} {:>7} {:>7} {:>6} {:>7} {:>9} {:>7}\n",
        "case",
        "N",
        "nu",
        "coll/s #1",
        "coll/s #2",
        "ns/coll",
        "ev/coll",
        "stale",
        "/box",
        "B/disk",
        "grid B",
        "cell s"
    );
    for r in rows {
        let rate = |k: usize| r.collisions_per_second_runs.get(k).copied().unwrap_or(0.0);
        out += &format!(
            "{:<46} {:>6} {:>5.3} {:>10.3e} {:>10.3e} {:>8.1} {:>7.3} {:>7.3} {:>6.2} {:>7.1} {:>9} {:>7.3}\n",
            r.case,
            r.n,
            r.nu,
            rate(0),
            rate(1),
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
