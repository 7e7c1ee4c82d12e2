//! "For the right choice of parameters" (paper Sec. IV, Fig. 10): where
//! hydrostatics predicts phase separation with an inelastic outer wall.
//!
//! The k = 1 instability interval and the spinodal on the Ω–f plane at the
//! paper's Λ = 81.09 (μ = 0.92, R_int = 22 d, main setting) for
//! μ_w = 1, 0.995, 0.99, 0.98, with the wall condition of
//! [`crate::hydro::wall`] (β_w = (1 − μ_w²) R/(2√2), R = R_int as in Λ).
//! Beside them, the MD cases of check 6 and Fig. 10 (μ_w = 0.99) with the
//! verdicts their own scenes check (P₁ maximum at or away from zero),
//! placed against the μ_w = 0.99 hydrostatic k = 1 instability: an
//! annular MD case must lie outside it, a separated one is predicted when
//! it lies inside. No MD runs in this scene.
use crate::harness::scene::OrCheck;
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Series, Source, Suite,
};
use crate::hydro::annular::{HydroParams, WallSetting};
use crate::hydro::{spinodal, stability, wall};

/// Restitutions of the outer wall, most elastic first.
pub(super) const MU_WALLS: [f64; 4] = [1.0, 0.995, 0.99, 0.98];

/// Aspect ratios of the diagram.
const OMEGAS: [f64; 13] = [
    2.5, 3.0, 3.05, 3.1, 3.15, 3.25, 3.5, 4.0, 4.5, 5.0, 6.0, 7.0, 8.0,
];

/// Bracket and tolerance of the onset Ω* below which the k = 1 interval
/// is empty (elastic: Ω* = 2.9658, check 8).
const ONSET_BRACKET: (f64, f64) = (2.5, 5.0);
const ONSET_TOL: f64 = 1e-4;

/// Border tolerance (the placement margins are ≥ 1e-3 in f).
const RTOL: f64 = 1e-8;

/// An MD case with an inelastic outer wall and the verdict its scene checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MdPoint {
    /// The MD scene that runs it.
    pub scene: &'static str,
    /// Ω.
    pub omega: f64,
    /// N.
    pub n: usize,
    /// μ_w.
    pub mu_wall: f64,
    /// True where the MD P₁ maximum lies away from zero.
    pub separated: bool,
}

/// Check 6 (`md_p1_inelastic_wall_*`) and Fig. 10 (`paper_md_fig10_full`):
/// μ = 0.92, R_int = 22, main setting. (Tested against those scenes'
/// parameters, so the two lists cannot drift apart.)
pub(super) const MD_POINTS: [MdPoint; 4] = [
    MdPoint {
        scene: "md_p1_inelastic_wall_inside_full",
        omega: 3.0,
        n: 1500,
        mu_wall: 0.99,
        separated: true,
    },
    MdPoint {
        scene: "md_p1_inelastic_wall_outside_full",
        omega: 3.0,
        n: 421,
        mu_wall: 0.99,
        separated: false,
    },
    MdPoint {
        scene: "paper_md_fig10_full",
        omega: 5.0,
        n: 527,
        mu_wall: 0.99,
        separated: false,
    },
    MdPoint {
        scene: "paper_md_fig10_full",
        omega: 5.0,
        n: 3000,
        mu_wall: 0.99,
        separated: true,
    },
];

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(InelasticWall)]
}

struct InelasticWall;

/// The parameters at (Ω, μ_w): the paper's Λ, β_w of R = R_int.
fn params(omega: f64, mu_wall: f64, ctx: &SceneContext) -> Result<HydroParams, String> {
    let beta = wall::loss_group(mu_wall, crate::paper::R_INT).map_err(|e| e.to_string())?;
    HydroParams::new(omega, crate::paper::LAMBDA, WallSetting::Main)
        .and_then(|p| p.with_wall_loss(beta))
        .map(|p| p.with_perturbation(ctx.perturbation))
        .map_err(|e| e.to_string())
}

/// The k = 1 interval and the spinodal at (Ω, μ_w).
type Borders = (Option<(f64, f64)>, Option<(f64, f64)>);

fn borders(omega: f64, mu_wall: f64, ctx: &SceneContext) -> Result<Borders, String> {
    let p = params(omega, mu_wall, ctx)?;
    let k1 = stability::marginal_interval(&p, 1.0, RTOL).map_err(|e| e.to_string())?;
    let sp = spinodal::spinodal(&p, RTOL).map_err(|e| e.to_string())?;
    Ok((k1, sp))
}

/// The onset `(Ω*, f*)` at `mu_wall`: the smallest Ω of
/// [`ONSET_BRACKET`] with a k = 1 interval (bisection to [`ONSET_TOL`]),
/// and the interval's middle just above it.
fn onset(mu_wall: f64, ctx: &SceneContext) -> Result<(f64, f64), String> {
    let k1 = |o: f64| {
        params(o, mu_wall, ctx)
            .and_then(|p| stability::marginal_interval(&p, 1.0, RTOL).map_err(|e| e.to_string()))
    };
    let (mut lo, mut hi) = ONSET_BRACKET;
    if k1(lo)?.is_some() || k1(hi)?.is_none() {
        return Err(format!(
            "the onset is not bracketed by Ω ∈ {ONSET_BRACKET:?}"
        ));
    }
    let mut mid_f = f64::NAN;
    while hi - lo > ONSET_TOL {
        let m = 0.5 * (lo + hi);
        match k1(m)? {
            Some((a, b)) => {
                hi = m;
                mid_f = 0.5 * (a + b);
            }
            None => lo = m,
        }
    }
    if mid_f.is_nan() {
        mid_f = k1(hi)?.map_or(f64::NAN, |(a, b)| 0.5 * (a + b));
    }
    Ok((hi, mid_f))
}

fn fmt_iv(iv: Option<(f64, f64)>) -> String {
    iv.map_or("none".into(), |(a, b)| format!("({a:.5}, {b:.5})"))
}

impl Scene for InelasticWall {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_inelastic_wall",
            "Inelastic outer wall in hydrostatics (Λ = 81.09, R_int = 22): the k = 1 instability and the spinodal on the Ω–f plane for μ_w = 1, 0.995, 0.99, 0.98; the intervals shrink nested as μ_w falls, the spinodal still contains the k = 1 interval, and the MD cases of check 6 and Fig. 10 placed against the μ_w = 0.99 interval (annular outside, separated inside)",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            1.5,
        )
        .with_parameters(serde_json::json!({ "lambda": crate::paper::LAMBDA, "mu": crate::paper::MU, "r_int": crate::paper::R_INT,
            "setting": "main", "mu_walls": MU_WALLS, "omegas": OMEGAS, "k": 1, "rtol": RTOL,
            "md_points": MD_POINTS.iter().map(|m| serde_json::json!({"scene": m.scene, "omega": m.omega, "n": m.n, "mu_wall": m.mu_wall, "separated": m.separated})).collect::<Vec<_>>() }))
    }

    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let analytic = || {
            Source::Analytic(
                "hydrostatics with the inelastic-wall energy condition (src/hydro/wall.rs)".into(),
            )
        };
        // grid[i][j]: Ω = OMEGAS[i], μ_w = MU_WALLS[j].
        let mut grid: Vec<Vec<Option<Borders>>> = Vec::new();
        let mut cols: [Vec<f64>; 6] = Default::default();
        for &omega in &OMEGAS {
            let mut row = Vec::new();
            for &mw in &MU_WALLS {
                let t0 = std::time::Instant::now();
                let b = out.ok(borders(omega, mw, ctx)
                    .or_check(format!("Ω = {omega}, μ_w = {mw}"), Rule::Exact));
                if let Some(b) = b {
                    if let (Some((a, bb)), Some((f1, f2))) = b {
                        for (c, v) in cols.iter_mut().zip([omega, mw, f1, a, bb, f2]) {
                            c.push(v);
                        }
                        out.checks.push(
                            Check::statement(
                                format!("Ω = {omega}, μ_w = {mw}: f1 < f_min < f_max < f2"),
                                f1 < a && a < bb && bb < f2,
                                format!("{f1:.6} < {a:.6} < {bb:.6} < {f2:.6}"),
                                analytic(),
                            )
                            .timed(t0.elapsed().as_secs_f64()),
                        );
                    } else if let (Some((a, bb)), None) = b {
                        out.checks.push(Check::statement(
                            format!("Ω = {omega}, μ_w = {mw}: instability implies spinodal"),
                            false,
                            format!("k = 1 unstable on ({a:.6}, {bb:.6}) without a spinodal"),
                            analytic(),
                        ));
                    }
                }
                row.push(b);
            }
            // Nested: a lossier wall never widens the interval.
            for j in 1..MU_WALLS.len() {
                if let (Some((Some(outer), _)), Some((inner, _))) = (row[j - 1], row[j]) {
                    let nested = inner.is_none_or(|(a, b)| outer.0 < a && b < outer.1);
                    out.checks.push(Check::statement(
                        format!(
                            "Ω = {omega}: k = 1 interval at μ_w = {} inside that at μ_w = {}",
                            MU_WALLS[j],
                            MU_WALLS[j - 1]
                        ),
                        nested,
                        format!("{} ⊂ {}", fmt_iv(inner), fmt_iv(Some(outer))),
                        analytic(),
                    ));
                }
            }
            out.notes.push(format!(
                "Ω = {omega}: k = 1 interval {}",
                MU_WALLS
                    .iter()
                    .zip(&row)
                    .map(|(mw, b)| format!(
                        "μ_w = {mw}: {}",
                        b.map_or("error".into(), |b| fmt_iv(b.0))
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            ));
            grid.push(row);
        }
        // The onset Ω*(μ_w): bisection on "the k = 1 interval exists".
        let mut onsets = Vec::new();
        for &mw in &MU_WALLS {
            let o = out.ok(onset(mw, ctx).or_check(format!("μ_w = {mw}: onset Ω*"), Rule::Exact));
            if let Some(o) = o {
                out.notes.push(format!(
                    "μ_w = {mw}: k = 1 instability for Ω > Ω* = {:.4} (± {ONSET_TOL:e}), at f ≈ {:.4} there",
                    o.0, o.1
                ));
            }
            onsets.push(o);
        }
        if let [Some(a), Some(b), Some(c), Some(d)] = onsets[..] {
            out.checks.push(Check::statement(
                "onset Ω* of the k = 1 instability rises as μ_w falls",
                a.0 < b.0 && b.0 < c.0 && c.0 < d.0,
                format!(
                    "Ω* = {:.4}, {:.4}, {:.4}, {:.4} at μ_w = {:?}",
                    a.0, b.0, c.0, d.0, MU_WALLS
                ),
                analytic(),
            ));
        }
        // μ_w = 1 is the paper's elastic wall bitwise.
        let elastic = HydroParams::new(5.0, crate::paper::LAMBDA, WallSetting::Main)
            .map(|p| p.with_perturbation(ctx.perturbation))
            .map_err(|e| e.to_string())
            .and_then(|p| stability::marginal_interval(&p, 1.0, RTOL).map_err(|e| e.to_string()));
        let via_wall = grid[OMEGAS.iter().position(|&o| o == 5.0).unwrap_or(0)][0].map(|b| b.0);
        out.checks.push(Check::statement(
            "Ω = 5: μ_w = 1 gives the elastic wall's k = 1 interval bitwise",
            matches!((&elastic, via_wall), (Ok(e), Some(w)) if *e == w),
            format!("elastic {:?}, μ_w = 1 {:?}", elastic, via_wall),
            Source::Analytic("β_w = 0 at μ_w = 1".into()),
        ));
        self.md_placement(&mut out, ctx);
        out.golden.push(GoldenItem::Table {
            name: "borders".into(),
            columns: [
                "omega [1]",
                "mu_wall [1]",
                "f1 [1]",
                "f_min [1]",
                "f_max [1]",
                "f2 [1]",
            ]
            .iter()
            .zip(cols.clone())
            .enumerate()
            .map(|(i, (n, v))| Column {
                name: (*n).into(),
                values: v,
                rule: if i < 2 {
                    GoldenRule::RecordOnly
                } else {
                    GoldenRule::Deterministic { rtol: RTOL }
                },
                error_column: None,
            })
            .collect(),
        });
        out.plots.push(diagram(&grid, &onsets));
        out
    }
}

impl InelasticWall {
    /// The paper's claim with the wall, both ways: an MD-annular case must
    /// lie outside the μ_w hydrostatic k = 1 instability (inside ⇒
    /// separated), and an MD-separated case is predicted when it lies
    /// inside it. (MD separation extends beyond the linear instability
    /// with the elastic wall too, check 8; a separated case outside is a
    /// declared finding, stated with the spinodal.)
    fn md_placement(&self, out: &mut SceneOutput, ctx: &SceneContext) {
        for m in &MD_POINTS {
            let f = crate::units::f_of_n(m.n, crate::paper::R_INT, m.omega);
            let label = format!(
                "{} (Ω = {}, N = {}, f = {f:.4}, μ_w = {})",
                m.scene, m.omega, m.n, m.mu_wall
            );
            match borders(m.omega, m.mu_wall, ctx) {
                Ok((k1, sp)) => {
                    let inside = k1.is_some_and(|(a, b)| a < f && f < b);
                    let in_spinodal = sp.is_some_and(|(a, b)| a < f && f < b);
                    let detail = format!(
                        "f {} the k = 1 interval {}, {} the spinodal {} at μ_w = {}",
                        if inside { "inside" } else { "outside" },
                        fmt_iv(k1),
                        if in_spinodal { "inside" } else { "outside" },
                        fmt_iv(sp),
                        m.mu_wall
                    );
                    let (name, holds) = if m.separated {
                        (
                            "MD separated: inside the hydrostatic k = 1 instability",
                            inside,
                        )
                    } else {
                        (
                            "MD annular: outside the hydrostatic k = 1 instability",
                            !inside,
                        )
                    };
                    out.checks.push(Check::statement(
                        format!("{label}: {name}"),
                        holds,
                        detail,
                        Source::Engine(
                            "hydrostatics with the inelastic wall; MD verdict from the named scene"
                                .into(),
                        ),
                    ));
                }
                Err(e) => out.checks.push(Check::error(label, &e, Rule::Exact)),
            }
        }
    }
}

/// The Ω–f diagram: per μ_w the border of the k = 1 instability as one
/// curve through the onset (f_min below, f_max above), the MD points.
fn diagram(grid: &[Vec<Option<Borders>>], onsets: &[Option<(f64, f64)>]) -> Plot {
    let mut series = Vec::new();
    for (j, mw) in MU_WALLS.iter().enumerate() {
        let ivs: Vec<(f64, (f64, f64))> = OMEGAS
            .iter()
            .zip(grid)
            .filter_map(|(o, row)| row[j].and_then(|b| b.0).map(|iv| (*o, iv)))
            .collect();
        // f_min from the largest Ω in to the onset, f_max back out: the
        // region stays open where the grid ends.
        let mut pts: Vec<(f64, f64)> = Vec::new();
        pts.extend(ivs.iter().rev().map(|(o, iv)| (*o, iv.0)));
        pts.extend(onsets.get(j).copied().flatten());
        pts.extend(ivs.iter().map(|(o, iv)| (*o, iv.1)));
        let (x, y) = pts.into_iter().unzip();
        series.push(Series {
            label: format!("k = 1 border, μ_w = {mw}"),
            x,
            y,
            err: None,
            points: false,
            colour: None,
        });
    }
    for (label, sep) in [
        ("MD separated (μ_w = 0.99)", true),
        ("MD annular (μ_w = 0.99)", false),
    ] {
        let (x, y): (Vec<f64>, Vec<f64>) = MD_POINTS
            .iter()
            .filter(|m| m.separated == sep)
            .map(|m| {
                (
                    m.omega,
                    crate::units::f_of_n(m.n, crate::paper::R_INT, m.omega),
                )
            })
            .unzip();
        series.push(Series {
            label: label.into(),
            x,
            y,
            err: None,
            points: true,
            colour: None,
        });
    }
    Plot {
        name: "omega_f".into(),
        title: "k = 1 instability with an inelastic outer wall (Λ = 81.09, R_int = 22)".into(),
        x_label: "Ω = R_ext/R_int [1]".into(),
        y_label: "area fraction f [1]".into(),
        log_x: false,
        log_y: false,
        series,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The MD points are the cases the MD scenes run (Ω, N, μ_w, and for
    /// check 6 the expected verdict), read from the scenes' parameters.
    #[test]
    fn md_points_are_the_md_scenes_cases() {
        let reg = crate::scenes::registry();
        for m in &MD_POINTS {
            let meta = reg
                .iter()
                .map(|s| s.meta())
                .find(|s| s.name == m.scene)
                .unwrap_or_else(|| panic!("no scene {}", m.scene));
            let p = &meta.parameters;
            let cases: Vec<serde_json::Value> = match p.get("cases") {
                Some(c) => c.as_array().unwrap().clone(),
                None => vec![p.clone()],
            };
            let hit = cases.iter().any(|c| {
                c["omega"].as_f64() == Some(m.omega)
                    && c["n"].as_u64() == Some(m.n as u64)
                    && c["mu_wall"].as_f64() == Some(m.mu_wall)
                    && c["r_int"].as_f64() == Some(crate::paper::R_INT)
                    && c["mu"].as_f64() == Some(crate::paper::MU)
            });
            assert!(hit, "{m:?} not among {cases:?}");
            if let Some(sep) = p.get("expect_phase_separated") {
                assert_eq!(sep.as_bool(), Some(m.separated), "{m:?}");
            }
        }
    }
}
