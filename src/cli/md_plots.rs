//! `validate md run --csv DIR`: the pictures beside the CSVs
//! ([`super::md_csv`]): the kinetic-energy and A₁²/a₀² time series, the
//! azimuthal spectrum and the P₁ histogram, where the run observed them.
//! Units as in the CSVs (m = d = T_0 = 1).
use crate::harness::{Plot, Series};
use crate::md::observables::MdResult;

fn one(name: &str, title: String, x: &str, y: &str, log_y: bool, s: Series) -> Plot {
    Plot {
        name: name.into(),
        title,
        x_label: x.into(),
        y_label: y.into(),
        log_x: false,
        log_y,
        series: vec![s],
    }
}

fn line(label: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
    Series {
        label: label.into(),
        x,
        y,
        err: None,
        points: false,
        colour: None,
    }
}

/// The pictures of `r` (`head`: the run in a few words, for the titles),
/// named as the CSV they draw.
pub fn plots(r: &MdResult, head: &str) -> Vec<Plot> {
    let o = &r.observables;
    let mut out = Vec::new();
    if let Some(e) = &o.energy {
        out.push(one(
            "energy_series",
            format!("kinetic energy against time ({head})"),
            "t [d (m/T_0)^½]",
            "E_kin [T_0]",
            false,
            line("E_kin", e.time.clone(), e.kinetic_energy.clone()),
        ));
    }
    if let Some(p) = &o.p1 {
        if !p.series.is_empty() {
            out.push(one(
                "p1_series",
                format!("A_1²/a_0² at each sample ({head})"),
                "sample [1]",
                "A_1²/a_0² [1]",
                false,
                line(
                    "A_1²/a_0²",
                    (0..p.series.len()).map(|i| i as f64).collect(),
                    p.series.clone(),
                ),
            ));
        }
        out.push(one(
            "p1_histogram",
            format!("P_1 of A_1²/a_0² ({head})"),
            "A_1²/a_0² [1]",
            "P_1 (density in A_1²/a_0²) [1]",
            false,
            Series {
                label: "MD (±1 standard error)".into(),
                x: p.bins.clone(),
                y: p.density.clone(),
                err: Some(p.error.clone()),
                points: true,
                colour: None,
            },
        ));
    }
    if let Some(s) = &o.spectrum {
        let k: Vec<f64> = s.k.iter().map(|&k| k as f64).collect();
        let mut p = one(
            "spectrum",
            format!("azimuthal spectrum ({head})"),
            "azimuthal wavenumber k [1]",
            "⟨A_k²⟩/a_0² [1]",
            true,
            Series {
                label: "MD (±1 standard error)".into(),
                x: k.clone(),
                y: s.value.clone(),
                err: Some(s.error.clone()),
                points: true,
                colour: None,
            },
        );
        p.series.push(line(
            "4/N (independent uniform angles)",
            vec![
                k.first().copied().unwrap_or(1.0),
                k.last().copied().unwrap_or(1.0),
            ],
            vec![s.uniform_baseline; 2],
        ));
        out.push(p);
    }
    out
}
