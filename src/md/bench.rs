//! Speed benchmark of the engine (one core): collisions per second, cost
//! per collision versus N, memory per disk.
//!
//! Cases (issue 3): the periodic box at N = 4096, ν = 0.45 (elastic hard
//! disks); the paper's annulus N = 5267, Ω = 4, R_int = 22, μ = 0.92
//! (thermal inner, elastic outer); the periodic box at ν = 0.45 with
//! N = 500, 5 000 and 50 000. Each case is initialised, warmed up for
//! `warmup_cpp` collisions per particle (not timed), then timed over
//! `timed_cpp`. Wall-clock numbers are reported, never used in results.
use crate::md::MdError;
use crate::md::config::{self, Domain, MdConfig, WallKind};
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
    /// Timed wall-clock seconds.
    pub seconds: f64,
    /// Collisions per second.
    pub collisions_per_second: f64,
    /// Nanoseconds per collision.
    pub ns_per_collision: f64,
    /// Engine bytes per disk (excluding the cell grid).
    pub bytes_per_disk: f64,
    /// Bytes of the cell grid.
    pub grid_bytes: usize,
    /// TC-model firings during the timed part.
    pub tc_elastic_collisions: u64,
}

/// The benchmark configurations, by name.
///
/// # Errors
/// Never for the built-in cases (they are valid).
pub fn cases() -> Result<Vec<(String, MdConfig)>, MdError> {
    let boxed = |n: usize| -> Result<MdConfig, MdError> {
        let side = config::box_side_for_nu(n, 0.45)?;
        Ok(MdConfig::new(Domain::PeriodicBox { side }, n, 1.0, 1))
    };
    let paper = MdConfig::new(
        Domain::Annulus {
            r_int: 22.0,
            omega: 4.0,
            inner: WallKind::Thermal { temperature: 1.0 },
            outer: WallKind::Elastic,
        },
        5267,
        0.92,
        1,
    );
    Ok(vec![
        ("box N=4096 nu=0.45".into(), boxed(4096)?),
        (
            "paper annulus N=5267 Omega=4 R_int=22 mu=0.92".into(),
            paper,
        ),
        ("box N=500 nu=0.45".into(), boxed(500)?),
        ("box N=5000 nu=0.45".into(), boxed(5000)?),
        ("box N=50000 nu=0.45".into(), boxed(50_000)?),
    ])
}

/// Run every case: warm-up `warmup_cpp`, then `timed_cpp` collisions per
/// particle timed.
///
/// # Errors
/// [`MdError::Invalid`] if `timed_cpp` is not > 0 or `warmup_cpp` < 0.
pub fn run_bench(warmup_cpp: f64, timed_cpp: f64) -> Result<Vec<BenchRow>, MdError> {
    crate::InvalidParameter::check_gt("timed_cpp", timed_cpp, 0.0, "> 0 (finite)")?;
    crate::InvalidParameter::check_in("warmup_cpp", warmup_cpp, 0.0, f64::MAX, "≥ 0 (finite)")?;
    let mut rows = Vec::new();
    for (name, mut cfg) in cases()? {
        cfg.progress = false;
        let mut e = Engine::new(&cfg)?;
        e.run(
            Stop::CollisionsPerParticle(warmup_cpp),
            SampleSchedule::none(),
            &mut [],
        )?;
        let tc0 = e
            .run(
                Stop::CollisionsPerParticle(warmup_cpp),
                SampleSchedule::none(),
                &mut [],
            )?
            .tc_elastic_collisions;
        let s = e.run(
            Stop::CollisionsPerParticle(warmup_cpp + timed_cpp),
            SampleSchedule::none(),
            &mut [],
        )?;
        let (bpd, grid) = e.memory_bytes();
        rows.push(BenchRow {
            case: name,
            n: cfg.n,
            nu: cfg.nu(),
            collisions: s.collisions_this_run,
            seconds: s.seconds,
            collisions_per_second: s.collisions_per_second,
            ns_per_collision: 1e9 * s.seconds / s.collisions_this_run.max(1) as f64,
            bytes_per_disk: bpd,
            grid_bytes: grid,
            tc_elastic_collisions: s.tc_elastic_collisions - tc0,
        });
    }
    Ok(rows)
}
