//! The report's plots: SVG drawing lives in [`crate::plot`] (re-exported
//! here for the harness); this file keeps the plot data as CSV.
use super::scene::Plot;

pub use crate::plot::{render_svg, write_svg};

/// The data of a plot as long-format CSV in the crate's dialect
/// ([`crate::table`]), one row per point:
/// `series,<x label>,<y label>,error` (ASCII labels; error empty where a
/// series has none), after `meta` and the plot's own `#` lines (title, the
/// axes with their units, what the error is). Written beside every SVG so
/// that a reader can re-plot it (`ci/plot.py`).
pub fn plot_csv(p: &Plot, meta: &[(&str, String)]) -> Vec<u8> {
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
    let yl = if yl == xl || yl == "series" || yl == "error" {
        format!("y: {yl}")
    } else {
        yl
    };
    let xl = if xl == "series" || xl == "error" {
        format!("x: {xl}")
    } else {
        xl
    };
    let mut rows = Vec::new();
    for c in &p.series {
        for (i, (x, y)) in c.x.iter().zip(&c.y).enumerate() {
            let e = c.err.as_ref().map(|e| e[i]);
            rows.push(vec![c.label.clone(), num(Some(*x)), num(Some(*y)), num(e)]);
        }
    }
    // Series labels are data, but they are column values pandas users
    // filter on: ASCII too.
    for r in &mut rows {
        r[0] = ascii_label(&r[0]);
    }
    crate::table::render(&m, &["series".into(), xl, yl, "error".into()], &rows)
}
