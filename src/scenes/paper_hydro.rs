//! Scenes of the paper's hydrostatic figures (2, 3, 4, 9), drawn by
//! [`crate::sweep::figures`]: the plots go into the report, the numbers
//! into its notes, and each figure's qualitative claim is a check.
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite,
};
use crate::sweep::figures;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Figures)]
}

struct Figures;

type FigureFn = fn(&mut Vec<String>) -> Result<Vec<crate::harness::Plot>, crate::sweep::SweepError>;

impl Scene for Figures {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "paper_hydro_figures",
            "Paper Figs. 2, 3, 4, 9 from the hydrostatic solvers (k(f), k_max vs Λ^½, marginal curves on [Λ, f(Ω²−1)/2], P(f) with the spinodal balloon and critical point, main vs swapped)",
            &[Suite::Full],
            Family::Hydro,
            60.0,
        )
        .with_parameters(serde_json::json!({ "rtol": figures::FIGURE_RTOL, "figures": [2, 3, 4, 9] }))
    }
    fn run(&self, _ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let mut notes = Vec::new();
        for (name, fig) in [
            ("Fig. 2", figures::fig2 as FigureFn),
            ("Fig. 3", figures::fig3),
            ("Fig. 4", figures::fig4),
            ("Fig. 9", figures::fig9),
        ] {
            let t0 = std::time::Instant::now();
            match fig(&mut notes) {
                Ok(plots) => {
                    let curves: usize = plots.iter().map(|p| p.series.len()).sum();
                    let empty = plots
                        .iter()
                        .flat_map(|p| &p.series)
                        .filter(|s| s.x.is_empty())
                        .count();
                    out.checks.push(
                        Check::statement(
                            format!("{name}: every curve computed"),
                            empty == 0,
                            format!("{curves} curves, {empty} empty"),
                            Source::Analytic("paper Sec. II".into()),
                        )
                        .timed(t0.elapsed().as_secs_f64()),
                    );
                    out.golden.extend(plots.iter().map(curves_table));
                    out.plots.extend(plots);
                }
                Err(e) => out.checks.push(Check::error(name, &e, Rule::Exact)),
            }
        }
        // Run times are not deterministic: keep them out of the notes.
        out.notes = notes.into_iter().filter(|n| !n.ends_with(" s")).collect();
        out
    }
}

/// The `[unit]` of an axis label ([`crate::table::unit_of`]).
fn unit_of(label: &str) -> String {
    crate::table::unit_of(label).unwrap_or_else(|| "[see the figure's axis]".into())
}

/// The golden table of one figure: every curve's points in order, with
/// the curve's index; the values at the figures' solver tolerance.
fn curves_table(plot: &Plot) -> GoldenItem {
    let det = GoldenRule::Deterministic {
        rtol: figures::FIGURE_RTOL,
    };
    let (mut index, mut x, mut y) = (vec![], vec![], vec![]);
    for (i, s) in plot.series.iter().enumerate() {
        index.extend(std::iter::repeat_n(i as f64, s.x.len()));
        x.extend(&s.x);
        y.extend(&s.y);
    }
    GoldenItem::Table {
        name: plot.name.clone(),
        columns: vec![
            Column::plain("curve [1]", index, GoldenRule::RecordOnly),
            Column::plain(&format!("x {}", unit_of(&plot.x_label)), x, det),
            Column::plain(&format!("y {}", unit_of(&plot.y_label)), y, det),
        ],
    }
}
