//! The paper's MD figures and table: Figs. 1 (MD side), 5, 6, 7, 10, Table I and the swapped-setting MD case (issue 5).
//!
//! | scene | what |
//! |---|---|
//! | `paper_md_main_full` | Figs. 5, 6, 7 and Table I from twelve shared runs at Λ = 81.09 ([`main_figures`]) |
//! | `paper_md_fig10_full` | Fig. 10: exterior wall μ_w = 0.99 ([`wall_variants`]) |
//! | `paper_md_swapped_full` | Sec. IV: swapped setting, cluster at the interior wall ([`wall_variants`]) |
//! | `paper_md_quick` | the same pipeline, two short runs (quick suite) ([`quick`]) |
//! | `paper_md_dense_border_full` | Fig. 7(h) and the dense border at Ω = 5, 6, N ≤ 15 000 ([`findings`]) |
//! | `paper_md_table_i_long_full` | Table I (a), (b) from 16 independent seeds each, with the occupancy, dwell times and switches ([`table_seeds`]) |
//! | `paper_md_dilute_border_full` | Fig. 8's dilute border bisected to Δf ≤ 0.005 ([`findings`]) |
//!
//! Fig. 1 (MD side) is `md_profile_fig1_full` (src/scenes/md_profile.rs).
//! Run lengths were chosen from the measured error against run time (see
//! VALIDATION.md and each scene's work table); ~1e6 collisions per CPU
//! second in release on this machine.
use crate::harness::Scene;

pub(super) mod cases;
pub(crate) mod figures;
mod findings;
mod main_figures;
mod quick;
mod table_seeds;
mod wall_variants;

/// Run lengths of the main figures: 2000 cpp warm-up, 18 000 cpp measured,
/// a sample every 30 cpp (every 5th is the paper's 150-cpp series).
const MAIN_LENGTHS: cases::Lengths = cases::Lengths {
    warmup_cpp: 2000.0,
    cpp: 18000.0,
    sample_every_cpp: 30.0,
    p1_bin_width: 0.02,
};

/// Run lengths of Fig. 10 and the swapped case: 2000 + 12 000 cpp.
const VARIANT_LENGTHS: cases::Lengths = cases::Lengths {
    warmup_cpp: 2000.0,
    cpp: 12000.0,
    sample_every_cpp: 30.0,
    p1_bin_width: 0.02,
};

/// The scenes of this file.
pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    let mut v: Vec<Box<dyn Scene>> = vec![
        Box::new(main_figures::MainFigures {
            len: MAIN_LENGTHS,
            seed: 5000,
        }),
        Box::new(quick::Quick),
        Box::new(findings::DenseBorder { seed: 9000 }),
        Box::new(table_seeds::TableLong { seed: 9100 }),
        Box::new(findings::DiluteBorder { seed: 10000 }),
    ];
    for s in wall_variants::scenes(VARIANT_LENGTHS) {
        v.push(Box::new(s));
    }
    v
}
