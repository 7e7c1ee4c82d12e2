//! SVG pictures of disk configurations (snapshots), drawn to scale.
//!
//! A pure function of its inputs: the same positions give the same bytes
//! (coordinates are written with a fixed number of decimals, no clock, no
//! random ids). The picture is in the disks' own length unit: the SVG
//! `viewBox` spans the annulus (plus a margin and a title band), so one
//! user unit is one disk diameter d when `diameter` = 1.
//!
//! ```text
//! disk i:      circle at (x_i, −y_i), radius diameter/2     (y up, as in the paper)
//! inner wall:  circle of radius R_int about the origin       (thermal in the main setting)
//! outer wall:  circle of radius R_ext about the origin
//! ```
//! Walls are drawn as circles of the wall radius: the disk centres stay in
//! R_int + d/2 ≤ r ≤ R_ext − d/2, so disks touch the wall lines.
use crate::InvalidParameter;
use crate::hydro::WallSetting;
use std::fmt::Write as _;

/// Decimals of every coordinate written (1e-3 d: far below a pixel).
const DECIMALS: usize = 3;

/// An SVG picture of disks of diameter `diameter` at `positions` (origin at
/// the annulus centre) between the walls `r_int` and `r_ext`, with `title`
/// above it. The thermal wall of `thermal` (main setting: the inner one) is
/// red, the other black; `None` (an elastic test system) draws both black.
///
/// # Errors
/// [`InvalidParameter`] naming the argument: `diameter` not finite or
/// not positive, `r_int` not finite or negative, `r_ext` not finite or not
/// above `r_int`, or a non-finite position.
///
/// # References
/// The paper's Fig. 5 (snapshots of the annulus, drawn to scale).
pub fn disk_picture_svg(
    positions: &[[f64; 2]],
    diameter: f64,
    r_int: f64,
    r_ext: f64,
    thermal: Option<WallSetting>,
    title: &str,
) -> Result<String, InvalidParameter> {
    if !(diameter.is_finite() && diameter > 0.0) {
        return Err(InvalidParameter::new(
            "diameter",
            diameter,
            "finite and > 0",
        ));
    }
    if !(r_int.is_finite() && r_int >= 0.0) {
        return Err(InvalidParameter::new("r_int", r_int, "finite and ≥ 0"));
    }
    if !(r_ext.is_finite() && r_ext > r_int) {
        return Err(InvalidParameter::new(
            "r_ext",
            r_ext,
            format!("finite and > r_int = {r_int}"),
        ));
    }
    if let Some(i) = positions
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(InvalidParameter::new(
            "positions",
            format!("disk {i} at {:?}", positions[i]),
            "finite coordinates",
        ));
    }
    let margin = 0.04 * r_ext + diameter;
    let title_band = 0.12 * r_ext + 2.0 * diameter;
    let font = 0.06 * r_ext + diameter;
    let side = 2.0 * (r_ext + margin);
    let (x0, y0) = (-(r_ext + margin), -(r_ext + margin) - title_band);
    let height = side + title_band;
    let px = 640.0;
    let stroke = (0.004 * r_ext).max(0.1 * diameter);
    let n = |x: f64| fmt_num(x);
    let (inner_colour, outer_colour) = match thermal {
        Some(WallSetting::Main) => ("#c0392b", "#000000"),
        Some(WallSetting::Swapped) => ("#000000", "#c0392b"),
        None => ("#000000", "#000000"),
    };
    let mut s = String::with_capacity(48 * positions.len() + 1024);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="{} {} {} {}">"#,
        n(px),
        n(px * height / side),
        n(x0),
        n(y0),
        n(side),
        n(height)
    );
    let _ = writeln!(
        s,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="white"/>"#,
        n(x0),
        n(y0),
        n(side),
        n(height)
    );
    let _ = writeln!(
        s,
        r#"<text x="0" y="{}" font-family="sans-serif" font-size="{}" text-anchor="middle">{}</text>"#,
        n(-(r_ext + margin) - 0.35 * title_band),
        n(font),
        xml_escape(title)
    );
    let _ = writeln!(
        s,
        r##"<g fill="#2e5fa3" fill-opacity="0.85" stroke="none">"##
    );
    let radius = n(0.5 * diameter);
    for p in positions {
        let _ = writeln!(
            s,
            r#"<circle cx="{}" cy="{}" r="{radius}"/>"#,
            n(p[0]),
            n(-p[1])
        );
    }
    let _ = writeln!(s, "</g>");
    for (class, r, colour) in [
        ("inner-wall", r_int, inner_colour),
        ("outer-wall", r_ext, outer_colour),
    ] {
        if r > 0.0 {
            let _ = writeln!(
                s,
                r#"<circle class="{class}" cx="0" cy="0" r="{}" fill="none" stroke="{colour}" stroke-width="{}"/>"#,
                n(r),
                n(stroke)
            );
        }
    }
    let _ = writeln!(s, "</svg>");
    Ok(s)
}

/// A coordinate with [`DECIMALS`] decimals, without a negative zero.
fn fmt_num(x: f64) -> String {
    let t = format!("{x:.DECIMALS$}");
    if t.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        t.trim_start_matches('-').to_string()
    } else {
        t
    }
}

/// Escape `&`, `<`, `>`, `"` for SVG text.
fn xml_escape(t: &str) -> String {
    let mut o = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            _ => o.push(c),
        }
    }
    o
}

/// Pixel width of one panel of [`panel_grid_svg`].
const PANEL_PX: f64 = 400.0;

/// SVG pictures (each one from [`disk_picture_svg`]) as panels of one
/// figure, `cols` to a row, in order; each panel keeps its own viewBox
/// (so its scale), `PANEL_PX` wide. A picture without a viewBox is left
/// out (none of [`disk_picture_svg`]'s).
pub fn panel_grid_svg(pictures: &[String], cols: usize) -> String {
    let cols = cols.max(1);
    // (viewBox, aspect height/width, body) of each picture
    let panels: Vec<(&str, f64, &str)> = pictures
        .iter()
        .filter_map(|p| {
            let vb_at = p.find("viewBox=\"")? + "viewBox=\"".len();
            let vb = &p[vb_at..vb_at + p[vb_at..].find('"')?];
            let dims: Vec<f64> = vb.split(' ').filter_map(|x| x.parse().ok()).collect();
            let aspect = match dims.as_slice() {
                [_, _, w, h] if *w > 0.0 => h / w,
                _ => return None,
            };
            let body_at = p.find('>')? + 1;
            let body_end = p.rfind("</svg>")?;
            Some((vb, aspect, &p[body_at..body_end]))
        })
        .collect();
    let row_h = panels.iter().map(|p| p.1 * PANEL_PX).fold(0.0, f64::max);
    let rows = panels.len().div_ceil(cols);
    let (w, h) = (cols as f64 * PANEL_PX, rows as f64 * row_h);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}">"#,
        fmt_num(w),
        fmt_num(h),
        fmt_num(w),
        fmt_num(h)
    );
    let _ = writeln!(
        s,
        r#"<rect x="0" y="0" width="{}" height="{}" fill="white"/>"#,
        fmt_num(w),
        fmt_num(h)
    );
    for (i, (vb, aspect, body)) in panels.iter().enumerate() {
        let (x, y) = ((i % cols) as f64 * PANEL_PX, (i / cols) as f64 * row_h);
        let _ = writeln!(
            s,
            r#"<svg x="{}" y="{}" width="{}" height="{}" viewBox="{vb}">"#,
            fmt_num(x),
            fmt_num(y),
            fmt_num(PANEL_PX),
            fmt_num(aspect * PANEL_PX)
        );
        s.push_str(body);
        s.push_str("</svg>\n");
    }
    s.push_str("</svg>\n");
    s
}

/// A snapshot frame as report artifacts: the to-scale SVG picture
/// (`{name}_picture.svg`) and the extended-XYZ frame (`{name}_frame.xyz`,
/// readable by OVITO and ASE), captioned `title (t = …)`.
///
/// # Errors
/// Text for the report when the picture's inputs are invalid (see
/// [`disk_picture_svg`]).
pub fn snapshot_artifacts(
    frame: &crate::md::observables::snapshots::Frame,
    r_int: f64,
    r_ext: f64,
    thermal: Option<WallSetting>,
    name: &str,
    title: &str,
) -> Result<Vec<crate::harness::Artifact>, String> {
    use crate::harness::{Artifact, ArtifactKind};
    let caption = format!("{title} (t = {:.1})", frame.time);
    let svg = disk_picture_svg(&frame.positions, 1.0, r_int, r_ext, thermal, &caption)
        .map_err(|e| e.to_string())?;
    let wall = match thermal {
        None => "no thermal wall",
        Some(_) => "thermal wall red",
    };
    Ok(vec![
        Artifact {
            name: format!("{name}_picture"),
            title: format!("{caption}: disks to scale, {wall}"),
            kind: ArtifactKind::Svg,
            content: svg,
        },
        Artifact {
            name: format!("{name}_frame"),
            title: format!("{caption}: extended XYZ (OVITO, ASE)"),
            kind: ArtifactKind::Xyz,
            content: frame.text.clone(),
        },
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_keep_each_picture_and_its_view_box() {
        let a = disk_picture_svg(&[[3.0, 0.0]], 1.0, 2.0, 5.0, None, "a").unwrap();
        let b = disk_picture_svg(&[[0.0, 4.0], [0.0, -4.0]], 1.0, 2.0, 5.0, None, "b").unwrap();
        let g = panel_grid_svg(&[a.clone(), b, a], 2);
        assert_eq!(
            g.matches("<circle").count(),
            4 + 3 * 2,
            "disks plus two walls each"
        );
        assert_eq!(g.matches("<svg").count(), 4);
        assert_eq!(g.matches("</svg>").count(), 4);
        // two rows of two columns: 800 px wide
        assert!(
            g.starts_with(r#"<svg xmlns="http://www.w3.org/2000/svg" width="800.000""#),
            "{}",
            &g[..120]
        );
        assert!(
            panel_grid_svg(&["<svg>no box</svg>".into()], 3)
                .matches("<svg")
                .count()
                == 1
        );
    }
}
