//! The picture of a 2-D hydrostatic state on the annulus (`validate hydro
//! field`): each finite-volume cell a polygon shaded from white (most
//! dilute) to black (densest), the lower half the mirror image of the
//! upper (the states are symmetric about θ = 0).
use super::{SCALE, draw_title, px, shown_at, title_size};
use plotters::prelude::*;

/// One cell of the upper half annulus: radii `r0..r1`, angles `t0..t1`
/// (0 ≤ t ≤ π), and its value.
pub type Cell = (f64, f64, f64, f64, f64);

/// Nominal size of the picture (square).
pub const FIELD_SIZE: (u32, u32) = (640, 640);

/// The SVG text: `cells` on the annulus 1 ≤ r ≤ `omega`, shaded linearly
/// between the smallest value (white) and the largest (black).
///
/// # Errors
/// The backend's message.
pub fn annulus_field_svg(title: &str, omega: f64, cells: &[Cell]) -> Result<String, String> {
    let (lo, hi) = cells
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
            (l.min(c.4), h.max(c.4))
        });
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (FIELD_SIZE.0 * SCALE, FIELD_SIZE.1 * SCALE))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let title_h = 34.0;
        let (top, rest) = root.split_vertically(px(title_h));
        draw_title(&top, title, title_size(title, FIELD_SIZE.0 as f64), title_h)?;
        let om = omega * 1.02;
        let mut chart = ChartBuilder::on(&rest)
            .margin(px(8.0))
            .build_cartesian_2d(-om..om, -om..om)
            .map_err(|e| e.to_string())?;
        let mut polys = Vec::with_capacity(2 * cells.len());
        for &(r0, r1, t0, t1, v) in cells {
            let shade = 1.0 - (v - lo) / (hi - lo).max(1e-300);
            let g = (255.0 * shade).round() as u8;
            for sign in [1.0, -1.0] {
                let pt = |r: f64, t: f64| (r * t.cos(), sign * r * t.sin());
                polys.push(Polygon::new(
                    vec![pt(r0, t0), pt(r1, t0), pt(r1, t1), pt(r0, t1)],
                    RGBColor(g, g, g).filled(),
                ));
            }
        }
        chart.draw_series(polys).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(shown_at(svg, FIELD_SIZE))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_is_shown_at_640_and_shades_from_white_to_black() {
        let cells = [
            (1.0, 1.5, 0.0, 1.0, 0.1),
            (1.5, 2.0, 0.0, 1.0, 0.4),
            (1.0, 2.0, 1.0, std::f64::consts::PI, 0.25),
        ];
        let s = annulus_field_svg("ν", 2.0, &cells).unwrap();
        assert!(s.contains("width=\"640\" height=\"640\" viewBox=\"0 0 2560 2560\""));
        assert!(s.contains("#FFFFFF") && s.contains("#000000"));
        assert_eq!(s.matches("<polygon").count(), 6);
    }
}
