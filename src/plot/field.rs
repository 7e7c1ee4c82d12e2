//! The picture of a 2-D hydrostatic state on the annulus (`validate hydro
//! field`): each finite-volume cell a polygon shaded from white (most
//! dilute) to black (densest), the lower half the mirror image of the
//! upper (the states are symmetric about θ = 0); the two walls drawn as
//! circles, and a colour bar that says what the shades mean.
use super::{
    PALETTE, SCALE, TICK_PT, TitleBlock, axis_tick_label, draw_title, font, nice_step, pt_px, px,
    shown_at,
};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One cell of the upper half annulus: radii `r0..r1`, angles `t0..t1`
/// (0 ≤ t ≤ π), and its value.
pub type Cell = (f64, f64, f64, f64, f64);

/// Nominal size of the picture: the annulus in a square, the colour bar
/// beside it.
pub const FIELD_SIZE: (u32, u32) = (760, 640);

/// Width of the colour-bar band right of the annulus, nominal px.
const BAR_BAND: f64 = 150.0;

/// The grey of `v` on the scale `lo..hi` (white → black).
fn grey(v: f64, lo: f64, hi: f64) -> RGBColor {
    let shade = 1.0 - ((v - lo) / (hi - lo).max(1e-300)).clamp(0.0, 1.0);
    let g = (255.0 * shade).round() as u8;
    RGBColor(g, g, g)
}

/// The SVG text: `cells` on the annulus 1 ≤ r ≤ `omega` (radii in units
/// of R_int), shaded linearly between the smallest value (white) and the
/// largest (black), the walls r = 1 and r = Ω as vermillion circles, and
/// a colour bar labelled `bar_label` (the quantity and its unit).
///
/// # Errors
/// The backend's message.
pub fn annulus_field_svg(
    title: &str,
    bar_label: &str,
    omega: f64,
    cells: &[Cell],
) -> Result<String, String> {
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
        let t = TitleBlock::new(title, FIELD_SIZE.0 as f64);
        let (top, rest) = root.split_vertically(px(t.height()));
        draw_title(&top, &t)?;
        let (pic, bar) = rest.split_horizontally(px(FIELD_SIZE.0 as f64 - BAR_BAND));
        let om = omega * 1.02;
        // A square plotting area, centred: the annulus stays round.
        let (w, h) = pic.dim_in_pixel();
        let side = w.min(h) as i32 - 2 * px(8.0);
        let (mx, my) = ((w as i32 - side) / 2, (h as i32 - side) / 2);
        let mut chart = ChartBuilder::on(&pic)
            .margin_left(mx)
            .margin_right(mx)
            .margin_top(my)
            .margin_bottom(my)
            .build_cartesian_2d(-om..om, -om..om)
            .map_err(|e| e.to_string())?;
        let mut polys = Vec::with_capacity(2 * cells.len());
        for &(r0, r1, t0, t1, v) in cells {
            for sign in [1.0, -1.0] {
                let pt = |r: f64, t: f64| (r * t.cos(), sign * r * t.sin());
                polys.push(Polygon::new(
                    vec![pt(r0, t0), pt(r1, t0), pt(r1, t1), pt(r0, t1)],
                    grey(v, lo, hi).filled(),
                ));
            }
        }
        chart.draw_series(polys).map_err(|e| e.to_string())?;
        // The walls: inner r = 1, outer r = Ω (units of R_int).
        let wall = PALETTE[1].stroke_width(px(2.5) as u32);
        for r in [1.0, omega] {
            let ring: Vec<(f64, f64)> = (0..=360)
                .map(|i| {
                    let t = i as f64 * std::f64::consts::TAU / 360.0;
                    (r * t.cos(), r * t.sin())
                })
                .collect();
            chart
                .draw_series(std::iter::once(PathElement::new(ring, wall)))
                .map_err(|e| e.to_string())?;
        }
        colour_bar(&bar, bar_label, lo, hi)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(shown_at(svg, FIELD_SIZE))
}

/// The colour bar in `area`: a vertical grey ramp from `lo` (bottom,
/// white) to `hi` (top, black), framed, with nice ticks and `label`
/// above it; under it a note on the wall circles.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
    lo: f64,
    hi: f64,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (_, h) = area.dim_in_pixel();
    let h = h as f64 / SCALE as f64;
    let (x0, x1) = (12.0, 36.0);
    let (y_top, y_bot) = (0.14 * h, 0.80 * h);
    let n = 96;
    for i in 0..n {
        let (a, b) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
        let v = lo + (hi - lo) * (a + b) / 2.0;
        let ya = y_bot - (y_bot - y_top) * a;
        let yb = y_bot - (y_bot - y_top) * b;
        area.draw(&Rectangle::new(
            [(px(x0), px(yb)), (px(x1), px(ya) + 1)],
            grey(v, lo, hi).filled(),
        ))
        .map_err(e)?;
    }
    let frame = BLACK.stroke_width(px(1.0) as u32);
    area.draw(&PathElement::new(
        vec![
            (px(x0), px(y_top)),
            (px(x1), px(y_top)),
            (px(x1), px(y_bot)),
            (px(x0), px(y_bot)),
            (px(x0), px(y_top)),
        ],
        frame,
    ))
    .map_err(e)?;
    let size = pt_px(TICK_PT, FIELD_SIZE.0 as f64);
    let text = |s: String, at: (f64, f64), h: HPos| {
        area.draw(&Text::new(
            s,
            (px(at.0), px(at.1)),
            ("sans-serif", font(size))
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(h, VPos::Center)),
        ))
        .map_err(e)
    };
    if hi > lo {
        let step = nice_step(hi - lo, 5.0);
        let k0 = (lo / step - 1e-9).ceil() as i64;
        let k1 = (hi / step + 1e-9).floor() as i64;
        for k in k0..=k1 {
            let v = k as f64 * step;
            let y = y_bot - (y_bot - y_top) * (v - lo) / (hi - lo);
            area.draw(&PathElement::new(
                vec![(px(x1), px(y)), (px(x1 + 5.0), px(y))],
                frame,
            ))
            .map_err(e)?;
            text(axis_tick_label(v, hi - lo), (x1 + 8.0, y), HPos::Left)?;
        }
    }
    // The label above the bar, wrapped at spaces into the band.
    let room = BAR_BAND - 12.0;
    let lines = super::wrap_words(label, room, size);
    let y0 = y_top - 10.0 - 1.3 * size * (lines.len() as f64 - 0.5);
    for (i, l) in lines.iter().enumerate() {
        text(l.clone(), (6.0, y0 + 1.3 * size * i as f64), HPos::Left)?;
    }
    let note = ["walls (red):", "r = R_int,", "r = Ω R_int"];
    for (i, l) in note.iter().enumerate() {
        text(
            (*l).to_string(),
            (6.0, y_bot + 22.0 + 1.3 * size * i as f64),
            HPos::Left,
        )?;
    }
    Ok(())
}

use plotters::coord::Shift;

#[cfg(test)]
mod tests {
    use super::*;

    fn svg() -> String {
        let cells = [
            (1.0, 1.5, 0.0, 1.0, 0.1),
            (1.5, 2.0, 0.0, 1.0, 0.4),
            (1.0, 2.0, 1.0, std::f64::consts::PI, 0.25),
        ];
        annulus_field_svg("a state", "n/n_c [1]", 2.0, &cells).unwrap()
    }

    #[test]
    fn field_is_shown_at_its_size_and_shades_from_white_to_black() {
        let s = svg();
        assert!(s.contains("width=\"760\" height=\"640\" viewBox=\"0 0 3040 2560\""));
        assert!(s.contains("#FFFFFF") && s.contains("#000000"));
        assert_eq!(s.matches("<polygon").count(), 6);
    }

    /// Issue 26: the field picture has a colour bar (ramp, ticks in data
    /// units, the quantity's label) and both walls.
    #[test]
    fn field_has_a_colour_bar_and_both_walls() {
        let s = svg();
        let texts: Vec<&str> = s.lines().map(str::trim).collect();
        assert!(texts.contains(&"n/n_c [1]"), "the bar's label");
        for t in ["0.1", "0.2", "0.3", "0.4"] {
            assert!(texts.contains(&t), "bar tick {t}");
        }
        // The ramp: many grey rectangles.
        assert!(s.matches("<rect").count() >= 96);
        // Two wall circles in vermillion (361-point polylines).
        let walls = s
            .lines()
            .filter(|l| l.contains("#D55E00") && l.contains("polyline"))
            .count();
        assert_eq!(walls, 2, "inner and outer wall");
        // Text no smaller than 7 pt at one column's width.
        let min = crate::plot::pt_px(crate::plot::MIN_TEXT_PT, FIELD_SIZE.0 as f64);
        for f in crate::plot::tests::font_sizes(&s) {
            assert!(f >= min, "{f} px < {min} px");
        }
    }
}
