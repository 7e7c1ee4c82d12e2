//! Pictures of one comparison (`validate md compare-hydro --csv DIR`):
//! the MD density and temperature profiles, with their standard errors,
//! against the hydrostatic profile of every model. The data are those of
//! `DIR/compare-<model>.csv`.
use super::{Comparison, ProfileRows, bin_values};
use crate::harness::{Plot, Series};
use crate::md::observables::RadialProfile;

/// The MD points of `p` (scaled by `scale`), bins without a value left
/// out.
fn md_points(label: &str, r: &[f64], p: &RadialProfile, scale: f64) -> Series {
    let (mut x, mut y, mut e) = (Vec::new(), Vec::new(), Vec::new());
    for (i, &ri) in r.iter().enumerate() {
        if let Some((v, err)) = bin_values(p, i) {
            x.push(ri);
            y.push(v * scale);
            e.push(err * scale);
        }
    }
    Series {
        label: label.into(),
        x,
        y,
        err: Some(e),
        points: true,
        colour: None,
    }
}

/// `compare_density` (n/n_c against r) and, when the run measured T(r),
/// `compare_temperature` (T/T_w against r): MD points with ±1 standard
/// error, one line per model. Radii in disk diameters d.
pub fn profile_plots(
    c: &Comparison,
    rows: &[ProfileRows],
    density: Option<&RadialProfile>,
    temperature: Option<&RadialProfile>,
) -> Vec<Plot> {
    let Some(r) = rows.first().map(|r| r.r.clone()) else {
        return Vec::new();
    };
    let head = format!(
        "{} setting, Ω = {}, R_int = {} d, N = {}, μ = {}",
        c.setting, c.omega, c.r_int, c.n, c.mu
    );
    let lines = |pick: fn(&ProfileRows) -> &Vec<f64>| -> Vec<Series> {
        c.models
            .iter()
            .zip(rows)
            .map(|(m, row)| Series {
                label: format!("hydrostatics: {}", m.model),
                x: row.r.clone(),
                y: pick(row).clone(),
                err: None,
                points: false,
                colour: None,
            })
            .collect()
    };
    let mut out = Vec::new();
    let mut plot = |name: &str, what: &str, y_label: &str, md: Series, models: Vec<Series>| {
        let mut series = vec![md];
        series.extend(models);
        out.push(Plot {
            name: name.into(),
            title: format!("{what}: MD against hydrostatics ({head})"),
            x_label: "r [d]".into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series,
        });
    };
    if let Some(p) = density {
        plot(
            "compare_density",
            "n(r)/n_c",
            "n / n_c [1]",
            md_points("MD (±1 standard error)", &r, p, 1.0),
            lines(|row| &row.n_hydro),
        );
    }
    if let Some(p) = temperature {
        plot(
            "compare_temperature",
            "T(r)/T_w",
            "T / T_w [1]",
            md_points("MD (±1 standard error)", &r, p, 1.0 / c.t_wall),
            lines(|row| &row.t_hydro),
        );
    }
    out
}
