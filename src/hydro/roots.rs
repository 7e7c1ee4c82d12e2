//! Bracketed scalar root finding (Brent's method).
//!
//! A compact implementation of Brent's `zeroin` (inverse quadratic
//! interpolation, secant and bisection with guaranteed bracketing). It is
//! written here rather than taken from a crate because the candidates are
//! either unmaintained (`roots`, last release 2022) or pull in a large
//! optimisation framework (`argmin`) for twenty lines, and because our
//! objective functions are fallible (`Result`), which neither supports.
//!
//! # References
//! R. P. Brent, *Algorithms for Minimization without Derivatives*
//! (Prentice-Hall, 1973), ch. 4.
use super::HydroError;
use super::error::not_converged;

/// Find `x` in `[a, b]` with `g(x) = 0`, to `|δx| <= xtol + 4 ε |x|`.
///
/// # Errors
/// [`HydroError::NoBracket`] if `g(a)` and `g(b)` have the same sign (or one
/// is not finite); [`HydroError::NoConvergence`] after 200 iterations; any
/// error of `g` is passed on.
pub fn brent<G>(what: &str, mut g: G, a: f64, b: f64, xtol: f64) -> Result<f64, HydroError>
where
    G: FnMut(f64) -> Result<f64, HydroError>,
{
    let (mut a, mut b) = (a, b);
    let mut fa = g(a)?;
    let mut fb = g(b)?;
    brent_with_values(what, &mut g, &mut a, &mut b, &mut fa, &mut fb, xtol)
}

/// As [`brent`], with `g(a)`, `g(b)` already known (saves two evaluations).
///
/// # Errors
/// As [`brent`].
pub fn brent_known<G>(
    what: &str,
    mut g: G,
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    xtol: f64,
) -> Result<f64, HydroError>
where
    G: FnMut(f64) -> Result<f64, HydroError>,
{
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    brent_with_values(what, &mut g, &mut a, &mut b, &mut fa, &mut fb, xtol)
}

fn brent_with_values<G>(
    what: &str,
    g: &mut G,
    a: &mut f64,
    b: &mut f64,
    fa: &mut f64,
    fb: &mut f64,
    xtol: f64,
) -> Result<f64, HydroError>
where
    G: FnMut(f64) -> Result<f64, HydroError>,
{
    if !(fa.is_finite() && fb.is_finite()) || (*fa > 0.0) == (*fb > 0.0) && *fa != 0.0 && *fb != 0.0
    {
        return Err(HydroError::NoBracket {
            what: what.to_string(),
            lo: a.min(*b),
            hi: a.max(*b),
        });
    }
    if *fa == 0.0 {
        return Ok(*a);
    }
    if *fb == 0.0 {
        return Ok(*b);
    }
    let (mut c, mut fc) = (*a, *fa);
    let mut d = *b - *a;
    let mut e = d;
    for _ in 0..200 {
        if (*fb > 0.0) == (fc > 0.0) {
            c = *a;
            fc = *fa;
            d = *b - *a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            *a = *b;
            *b = c;
            c = *a;
            *fa = *fb;
            *fb = fc;
            fc = *fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - *b);
        if m.abs() <= tol || *fb == 0.0 {
            return Ok(*b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = *fb / *fa;
            let (mut p, mut q);
            if *a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = *fa / fc;
                let r = *fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (*b - *a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        *a = *b;
        *fa = *fb;
        *b += if d.abs() > tol { d } else { tol.copysign(m) };
        *fb = g(*b)?;
        if !fb.is_finite() {
            return Err(HydroError::NoConvergence {
                what: what.to_string(),
                rtol: xtol,
                reason: format!("objective not finite at {}", *b),
            });
        }
    }
    Err(HydroError::NoConvergence {
        what: what.to_string(),
        rtol: xtol,
        reason: "Brent iteration limit (200) reached".to_string(),
    })
}

/// Minimise `g` on `[a, b]` from an interior point `x` with known `g(x)`,
/// to `|δx| ≲ tol` (golden section with parabolic steps; Brent 1973, ch. 5).
///
/// Written here because the crate's root finder (`roots`) has no minimiser
/// and our objective is fallible (`Result`); see `roots.rs` for the same
/// reasoning about crates.
pub(crate) fn brent_localmin<G>(
    g: &mut G,
    a: f64,
    b: f64,
    x: f64,
    gx: f64,
    tol: f64,
) -> Result<(f64, f64), HydroError>
where
    G: FnMut(f64) -> Result<f64, HydroError>,
{
    const GOLD: f64 = 0.381_966_011_250_105_1; // (3 − √5)/2
    let (mut a, mut b) = (a.min(b), a.max(b));
    let (mut x, mut w, mut v) = (x, x, x);
    let (mut fx, mut fw, mut fv) = (gx, gx, gx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let tol1 = f64::EPSILON.sqrt() * x.abs() * 1e-4 + tol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            return Ok((x, fx));
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let r = e;
            e = d;
            if p.abs() < (0.5 * q * r).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if x < m { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = GOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = g(u)?;
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Err(not_converged(
        "minimum of λ0 over the annular states",
        tol,
        "Brent's localmin did not converge in 200 steps".to_string(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn localmin_finds_a_parabola_minimum() {
        let mut g = |x: f64| -> Result<f64, HydroError> { Ok((x - 0.3).powi(2) + 2.0) };
        let (x, fx) = brent_localmin(&mut g, -1.0, 2.0, 0.0, 2.09, 1e-8).unwrap();
        assert!((x - 0.3).abs() < 1e-7 && (fx - 2.0).abs() < 1e-14);
    }

    #[test]
    fn finds_known_roots_and_rejects_non_brackets() {
        let r = brent("cubic", |x| Ok(x * x * x - 2.0), 0.0, 3.0, 1e-15).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-14);
        let r = brent("cos", |x: f64| Ok(x.cos() - x), 0.0, 1.0, 1e-15).unwrap();
        assert!((r - 0.739_085_133_215_160_6).abs() < 1e-14);
        assert!(matches!(
            brent("none", |x| Ok(x * x + 1.0), -1.0, 1.0, 1e-12),
            Err(HydroError::NoBracket { .. })
        ));
    }
}
