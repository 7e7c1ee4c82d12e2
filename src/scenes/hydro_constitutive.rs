//! Scenes of the constitutive layer (`crate::hydro::constitutive`): closed
//! forms, no solver.
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Reference, Rule, Scene, SceneContext, SceneMeta,
    SceneOutput, Source, Suite, Value,
};
use crate::hydro::constitutive as cst;

use crate::tol::CLOSED_FORM_RTOL;

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(Constitutive)]
}

/// Inverse densities Z of the golden table: near the singularity to dilute.
const Z_GRID: [f64; 8] = [0.95, 1.0, 1.1, 1.3, 1.6, 2.351, 5.0, 100.0];

struct Constitutive;

impl Scene for Constitutive {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "hydro_constitutive",
            "Constitutive relations: 1 + 2G̃(ν) against Henderson's hard-disk EOS (reference module) to round-off; G(Z) = G̃(Z*/Z); golden table of G, F1, F2, F, Q, dQ/dZ",
            &[Suite::Quick, Suite::Full],
            Family::Hydro,
            0.01,
        )
        .with_parameters(serde_json::json!({ "z": Z_GRID, "nu": super::ref_eos::NU_GRID }))
    }
    fn run(&self, ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        let closure = cst::Henderson::new(ctx.perturbation);
        for &nu in super::ref_eos::NU_GRID.iter() {
            let name = format!("1 + 2G̃ = Henderson at ν = {nu}");
            match crate::reference::eos::henderson(nu) {
                Ok(h) => out.checks.push(Check::compare(
                    name,
                    Value::exact(1.0 + 2.0 * closure.g_tilde(nu)),
                    Reference {
                        value: Value::exact(h),
                        source: Source::Literature("Henderson, Mol. Phys. 30, 971 (1975)".into()),
                    },
                    Rule::Roundoff,
                )),
                Err(e) => out.checks.push(Check::error(name, &e, Rule::Roundoff)),
            }
        }
        for &z in &[1.0, 2.351] {
            out.checks.push(Check::compare(
                format!("G(Z) = G̃(Z*/Z) at Z = {z}"),
                Value::exact(closure.g(z)),
                Reference {
                    value: Value::exact(closure.g_tilde(cst::nu_of_z(z))),
                    source: Source::Analytic("G̃(ν), ν = Z*/Z".into()),
                },
                Rule::Roundoff,
            ));
        }
        let det = GoldenRule::Deterministic {
            rtol: CLOSED_FORM_RTOL,
        };
        let col = |name: &str, f: &dyn Fn(f64) -> f64, rule| {
            Column::plain(name, Z_GRID.iter().map(|&z| f(z)).collect(), rule)
        };
        out.golden.push(GoldenItem::Table {
            name: "functions".into(),
            columns: vec![
                col("z [1]", &|z| z, GoldenRule::RecordOnly),
                col("g [1]", &|z| closure.g(z), det),
                col("f1 [1]", &|z| closure.f1(z), det),
                col("f2 [1]", &|z| closure.f2(z), det),
                col("f [1]", &|z| closure.f_total(z), det),
                col("q [1]", &|z| closure.q(z), det),
                col("dq_dz [1]", &|z| closure.dq_dz(z), det),
            ],
        });
        out
    }
}
