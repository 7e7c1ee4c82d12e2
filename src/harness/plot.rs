//! The report's plots: SVG drawing lives in [`crate::plot`] (re-exported
//! here for the harness); this file keeps the plot data as CSV.
use super::scene::Plot;

pub use crate::plot::{render_svg, write_svg};

/// The data of a plot as long-format CSV in the crate's dialect
/// ([`crate::table`]), one row per point:
/// `series,style,<x label>,<y label>,error [<y unit>]` (ASCII labels with
/// their units; style `points` or `line`; error empty where a series has
/// none); `meta` and the plot's title, axes (with "(log axis)") and what
/// the error is go to the sidecar. Written beside every SVG so that a
/// reader can re-plot it (`ci/plot.py`).
pub fn plot_csv(p: &Plot, meta: &[(&str, String)]) -> crate::table::TableFile {
    use crate::table::{ascii_label, num};
    let mut m: Vec<(&str, String)> = meta.to_vec();
    m.push(("plot", p.name.clone()));
    m.push(("title", p.title.clone()));
    m.push((
        "x",
        format!("{}{}", p.x_label, if p.log_x { " (log axis)" } else { "" }),
    ));
    m.push((
        "y",
        format!("{}{}", p.y_label, if p.log_y { " (log axis)" } else { "" }),
    ));
    m.push((
        "error",
        "error-bar half-length in the units of y (empty: none)".into(),
    ));
    let (xl, yl) = (ascii_label(&p.x_label), ascii_label(&p.y_label));
    // Distinct names even when the axes share a label.
    let yl = if yl == xl || ["series", "style", "error"].contains(&yl.as_str()) {
        format!("y: {yl}")
    } else {
        yl
    };
    let xl = if ["series", "style", "error"].contains(&xl.as_str()) {
        format!("x: {xl}")
    } else {
        xl
    };
    let mut rows = Vec::new();
    for c in &p.series {
        for (i, (x, y)) in c.x.iter().zip(&c.y).enumerate() {
            let e = c.err.as_ref().map(|e| e[i]);
            let style = if c.points { "points" } else { "line" };
            rows.push(vec![
                c.label.clone(),
                style.into(),
                num(Some(*x)),
                num(Some(*y)),
                num(e),
            ]);
        }
    }
    // Series labels are data, but they are column values pandas users
    // filter on: ASCII too.
    for r in &mut rows {
        r[0] = ascii_label(&r[0]);
    }
    let unit = crate::table::unit_of(&yl).unwrap_or_else(|| "[same as y]".into());
    crate::table::render(
        &m,
        &[
            "series".into(),
            "style".into(),
            xl,
            yl,
            format!("error {unit}"),
        ],
        &rows,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::scene::Series;

    /// Issue 15 item 4: report plot data is in the one dialect: `#`
    /// provenance lines, then ASCII column names (no `²`, no U+2212).
    #[test]
    fn plot_csv_is_ascii_with_a_sidecar_and_style_column() {
        let p = Plot {
            name: "z_rel".into(),
            title: "(Z_MD − Z_ref)/Z_ref against ν".into(),
            x_label: "ν".into(),
            y_label: "A_1²/a_0²".into(),
            log_x: false,
            log_y: true,
            series: vec![Series {
                label: "MD ± σ".into(),
                x: vec![0.1, 0.2],
                y: vec![1.0, 2.0],
                err: Some(vec![0.5, f64::NAN]),
                points: true,
                colour: None,
            }],
        };
        let f = plot_csv(&p, &[("scene", "s".into())]);
        let t = String::from_utf8(f.csv).unwrap();
        assert!(t.is_ascii(), "{t}");
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines[0], "series,style,nu,A_1^2/a_0^2,error [same as y]");
        assert_eq!(lines[1], "MD +/- sigma,points,0.1,1,0.5");
        assert_eq!(lines[2], "MD +/- sigma,points,0.2,2,NaN");
        let j: serde_json::Value = serde_json::from_slice(&f.sidecar).unwrap();
        assert_eq!(j["meta"]["scene"], "s");
        assert_eq!(j["meta"]["y"], "A_1^2/a_0^2 (log axis)");
    }
}
