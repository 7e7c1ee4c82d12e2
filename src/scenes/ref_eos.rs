//! Scenes of the literature references: the hard-disk equations of state
//! of `crate::reference::eos` checked against each other and against their
//! closed forms. No engine runs.
use crate::harness::{
    Check, Column, Family, GoldenItem, GoldenRule, Plot, Reference, Rule, Scene, SceneContext,
    SceneMeta, SceneOutput, Series, Source, Suite, Value,
};
use crate::reference::eos;

/// Densities at which the references are tabulated (and the MD pressure
/// is checked): ν = 0.05 … 0.65.
pub const NU_GRID: [f64; 7] = [0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65];

use crate::tol::CLOSED_FORM_RTOL;

const CLISBY: &str = "Clisby & McCoy, J. Stat. Phys. 122, 15 (2006), Table 1";

pub(super) fn scenes() -> Vec<Box<dyn Scene>> {
    vec![Box::new(EosReferences)]
}

/// Henderson, the virial series and its Padé resummation cross-checked.
struct EosReferences;

impl Scene for EosReferences {
    fn meta(&self) -> SceneMeta {
        SceneMeta::new(
            "ref_eos_hard_disks",
            "Hard-disk EOS references: exact b3, b4 against Clisby & McCoy's digits; Padé [4/5] against the virial series at low ν; Henderson's deviation from the resummed series on ν = 0.05…0.65",
            &[Suite::Quick, Suite::Full],
            Family::Reference,
            0.01,
        )
        .with_parameters(serde_json::json!({ "nu": NU_GRID, "pade": "[4/5], spread vs [5/4], [4/4]" }))
    }
    fn run(&self, _ctx: &SceneContext) -> SceneOutput {
        let mut out = SceneOutput::default();
        coefficient_checks(&mut out);
        low_density_checks(&mut out);
        let cols = reference_columns(&mut out);
        golden_table(&mut out, &cols);
        plots(&mut out);
        out
    }
}

/// b3 and b4 in closed form against Clisby & McCoy's published digits.
fn coefficient_checks(out: &mut SceneOutput) {
    let [(b3p, e3), (b4p, e4)] = eos::PUBLISHED_B3_B4;
    for (name, exact, published, digits) in [
        ("b3 = 4/3 − √3/π", eos::b3_exact(), b3p, e3),
        ("b4 = 2 − 9√3/(2π) + 10/π²", eos::b4_exact(), b4p, e4),
    ] {
        out.checks.push(Check::compare(
            name,
            Value::exact(exact),
            Reference {
                value: Value::exact(published),
                source: Source::Literature(CLISBY.into()),
            },
            Rule::Truncation {
                bound: digits,
                reason: "published digits".into(),
            },
        ));
    }
}

/// The low-density limits: Padé [4/5] → the virial series (ν = 0.01,
/// 0.05), Henderson → the series through B₂ (ν = 1e-4).
fn low_density_checks(out: &mut SceneOutput) {
    // At low density the Padé resummation must reproduce the series it
    // was built from, up to the first omitted term b₁₁(2ν)¹⁰ < b₁₀(2ν)¹⁰.
    for nu in [0.01, 0.05] {
        let name = format!("Padé [4/5] = virial series at ν = {nu}");
        let b10 = eos::reduced_virial()[8].1;
        match (eos::pade(nu, 4, 5), eos::virial_series(nu)) {
            (Ok(p), Ok(s)) => out.checks.push(Check::compare(
                name,
                Value::exact(p),
                Reference {
                    value: Value::exact(s),
                    source: Source::Literature(format!("{CLISBY}, series to B10")),
                },
                Rule::Truncation {
                    bound: b10 * (2.0 * nu).powi(10),
                    reason: "first omitted term < b10 (2ν)^10".into(),
                },
            )),
            (Err(e), _) | (_, Err(e)) => out.checks.push(Check::error(name, &e, Rule::Exact)),
        }
    }
    // Henderson agrees with the virial series through B₂ exactly.
    let nu = 1e-4;
    match (eos::henderson(nu), eos::virial_series(nu)) {
        (Ok(h), Ok(s)) => out.checks.push(Check::compare(
            "Henderson → virial series as ν → 0 (ν = 1e-4)",
            Value::exact(h),
            Reference {
                value: Value::exact(s),
                source: Source::Literature(CLISBY.into()),
            },
            Rule::Truncation {
                bound: 0.01 * nu * nu,
                reason: "B3 term differs: |25/8 − 4 b3| ν² = 3.0e-3 ν²".into(),
            },
        )),
        (Err(e), _) | (_, Err(e)) => {
            out.checks
                .push(Check::error("Henderson low-density limit", &e, Rule::Exact))
        }
    }
}

/// The references on the MD density grid (ν, Henderson, series, Padé and
/// its error, Henderson's relative deviation), one note per ν.
fn reference_columns(out: &mut SceneOutput) -> [Vec<f64>; 6] {
    // The table of references on the MD density grid.
    let mut cols: [Vec<f64>; 6] = Default::default();
    for &nu in NU_GRID.iter() {
        let (h, s, a) = (
            eos::henderson(nu),
            eos::virial_series(nu),
            eos::accurate(nu),
        );
        match (h, s, a) {
            (Ok(h), Ok(s), Ok((z, e))) => {
                for (c, v) in cols.iter_mut().zip([nu, h, s, z, e, (h - z) / z]) {
                    c.push(v);
                }
                out.notes.push(format!(
                    "ν = {nu:.2}: Henderson {h:.5}, series(B10) {s:.5}, Padé[4/5] {z:.5} ± {e:.1e}; Henderson − Padé = {:+.2e} ({:+.3} %, {:.1} × the Padé uncertainty)",
                    h - z,
                    100.0 * (h - z) / z,
                    (h - z).abs() / e
                ));
            }
            (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => {
                out.checks.push(Check::error(
                    format!("references at ν = {nu}"),
                    &e,
                    Rule::Exact,
                ));
            }
        }
    }
    cols
}

/// The golden table `z` of [`reference_columns`].
fn golden_table(out: &mut SceneOutput, cols: &[Vec<f64>; 6]) {
    let det = GoldenRule::Deterministic {
        rtol: CLOSED_FORM_RTOL,
    };
    let names = [
        "nu [1]",
        "z_henderson [1]",
        "z_virial_b10 [1]",
        "z_pade45 [1]",
        "z_pade45_err [1]",
        "henderson_rel_dev [1]",
    ];
    let rules = [
        GoldenRule::RecordOnly,
        det,
        det,
        det,
        GoldenRule::RecordOnly,
        GoldenRule::RecordOnly,
    ];
    out.golden.push(GoldenItem::Table {
        name: "z".into(),
        columns: names
            .iter()
            .zip(rules)
            .zip(cols.iter())
            .map(|((n, r), v)| Column::plain(n, v.clone(), r))
            .collect(),
    });
}

/// The plots: Z(ν) of the three references, Henderson − Padé.
fn plots(out: &mut SceneOutput) {
    let fine: Vec<f64> = (1..=70).map(|i| i as f64 * 0.01).collect();
    let curve = |f: &dyn Fn(f64) -> Option<f64>| -> (Vec<f64>, Vec<f64>) {
        fine.iter().filter_map(|&x| f(x).map(|y| (x, y))).unzip()
    };
    let (xh, yh) = curve(&|x| eos::henderson(x).ok());
    let (xs, ys) = curve(&|x| eos::virial_series(x).ok());
    let (xp, yp) = curve(&|x| eos::accurate(x).ok().map(|a| a.0));
    let (xd, yd) = curve(&|x| match (eos::henderson(x), eos::accurate(x)) {
        (Ok(h), Ok((z, _))) => Some((h - z) / z),
        _ => None,
    });
    let line = |label: &str, x: Vec<f64>, y: Vec<f64>| Series {
        label: label.into(),
        x,
        y,
        err: None,
        points: false,
        colour: None,
    };
    out.plots.push(Plot {
        name: "z".into(),
        title: "hard-disk compressibility factor Z(ν)".into(),
        x_label: "area fraction ν [1]".into(),
        y_label: "Z = p/(nT) [1]".into(),
        log_x: false,
        log_y: true,
        series: vec![
            line("Henderson", xh, yh),
            line("virial series to B10", xs, ys),
            line("Padé [4/5]", xp, yp),
        ],
    });
    out.plots.push(Plot {
        name: "henderson_dev".into(),
        title: "Henderson relative to Padé [4/5]".into(),
        x_label: "area fraction ν [1]".into(),
        y_label: "(Z_H − Z_Padé)/Z_Padé [1]".into(),
        log_x: false,
        log_y: false,
        series: vec![line("Henderson − Padé", xd, yd)],
    });
}
