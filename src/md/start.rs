//! How the initial state is drawn (issue 23): the paper's uniform start, or
//! a prepared radial start drawn from a given profile n(r), T(r) (the
//! hydrostatic annular state, built by [`crate::compare::start`]).
//!
//! A radial start places disk centres with density ∝ n(r) (r in d, linear
//! interpolation of the table), uniform in θ, non-overlapping, and gives
//! each disk Maxwellian velocities at its local T(r):
//! ```text
//! p(r) dr ∝ n(r) r dr   on [R_int + ½, R_ext − ½]      (the centre-accessible annulus)
//! v_x, v_y ~ N(0, T(r_i))                               (m = 1)
//! ```
//! The drawing is in [`crate::md::init`], from the same named streams as
//! the uniform start (`InitialPositions`, `InitialVelocities`): a start is
//! seeded and bitwise reproducible like every other.
use crate::InvalidParameter;
use serde::{Deserialize, Serialize};

/// Slack on the table's coverage of the centre-accessible range, in d.
const COVER_SLACK: f64 = 1e-9;

/// Most rows of a radial start table.
pub const TABLE_ROWS_MAX: usize = 100_000;

/// The initial state of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Start {
    /// Paper Sec. III: uniform random non-overlapping disks, Maxwellian
    /// velocities at T_0.
    #[default]
    Uniform,
    /// Drawn from a radial profile (annulus only).
    Radial(RadialStart),
}

impl Start {
    /// True for the paper's uniform start.
    pub fn is_uniform(&self) -> bool {
        matches!(self, Start::Uniform)
    }
}

/// A radial profile to draw the initial state from: disk-centre radius r
/// (d), number density n(r) (any normalisation: only its shape is used)
/// and temperature T(r) (the MD's temperature units), with a one-line
/// statement of where it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RadialStartRaw")]
pub struct RadialStart {
    r: Vec<f64>,
    density: Vec<f64>,
    temperature: Vec<f64>,
    source: String,
}

#[derive(Deserialize)]
struct RadialStartRaw {
    r: Vec<f64>,
    density: Vec<f64>,
    temperature: Vec<f64>,
    source: String,
}

impl TryFrom<RadialStartRaw> for RadialStart {
    type Error = InvalidParameter;
    fn try_from(t: RadialStartRaw) -> Result<Self, InvalidParameter> {
        RadialStart::new(t.r, t.density, t.temperature, t.source)
    }
}

impl RadialStart {
    /// A validated table.
    ///
    /// # Errors
    /// [`InvalidParameter`] (`start`) unless there are 2 … [`TABLE_ROWS_MAX`]
    /// rows of equal length, r finite and strictly increasing, n ≥ 0
    /// finite and not all zero, T > 0 finite.
    pub fn new(
        r: Vec<f64>,
        density: Vec<f64>,
        temperature: Vec<f64>,
        source: String,
    ) -> Result<Self, InvalidParameter> {
        let bad = |what: String, allowed: &str| {
            Err(InvalidParameter::new(
                crate::Param::Start,
                what,
                allowed.to_string(),
            ))
        };
        let rows = r.len();
        if !(2..=TABLE_ROWS_MAX).contains(&rows)
            || density.len() != rows
            || temperature.len() != rows
        {
            return bad(
                format!(
                    "a table of {rows} radii, {} densities, {} temperatures",
                    density.len(),
                    temperature.len()
                ),
                &format!("2 to {TABLE_ROWS_MAX} rows of (r, n, T), all columns alike long"),
            );
        }
        if !(r.iter().all(|x| x.is_finite()) && r.windows(2).all(|w| w[1] > w[0])) {
            return bad("radii".into(), "finite, strictly increasing radii");
        }
        if !density.iter().all(|x| x.is_finite() && *x >= 0.0) || !density.iter().any(|x| *x > 0.0)
        {
            return bad("densities".into(), "finite densities n ≥ 0, not all zero");
        }
        if !temperature.iter().all(|x| x.is_finite() && *x > 0.0) {
            return bad("temperatures".into(), "finite temperatures T > 0");
        }
        Ok(Self {
            r,
            density,
            temperature,
            source,
        })
    }

    /// Radii of the table (d).
    pub fn r(&self) -> &[f64] {
        &self.r
    }

    /// Number density per row (shape only).
    pub fn density(&self) -> &[f64] {
        &self.density
    }

    /// Temperature per row.
    pub fn temperature(&self) -> &[f64] {
        &self.temperature
    }

    /// Where the profile came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Check that the table covers the disk centres' range [lo, hi] (d).
    ///
    /// # Errors
    /// [`InvalidParameter`] (`start`) naming the range to cover.
    pub fn check_covers(&self, lo: f64, hi: f64) -> Result<(), InvalidParameter> {
        let (a, b) = (self.r[0], self.r[self.r.len() - 1]);
        if a > lo + COVER_SLACK || b < hi - COVER_SLACK {
            return Err(InvalidParameter::new(
                crate::Param::Start,
                format!("a profile on [{a}, {b}] d"),
                format!("a profile covering the disk centres' range [{lo}, {hi}] d"),
            ));
        }
        Ok(())
    }

    /// Linear interpolation of column `y` at r (clamped to the table ends).
    fn at(&self, y: &[f64], r: f64) -> f64 {
        let k = self.r.partition_point(|&x| x <= r);
        if k == 0 {
            return y[0];
        }
        if k == self.r.len() {
            return y[k - 1];
        }
        let (x0, x1) = (self.r[k - 1], self.r[k]);
        let t = (r - x0) / (x1 - x0);
        y[k - 1] + t * (y[k] - y[k - 1])
    }

    /// n(r), linearly interpolated.
    pub fn density_at(&self, r: f64) -> f64 {
        self.at(&self.density, r)
    }

    /// T(r), linearly interpolated.
    pub fn temperature_at(&self, r: f64) -> f64 {
        self.at(&self.temperature, r)
    }

    /// The largest n over [lo, hi] (the rejection bound of the radial draw;
    /// the interpolant's maximum is at a row or an end).
    pub fn density_max_on(&self, lo: f64, hi: f64) -> f64 {
        let inner = self
            .r
            .iter()
            .zip(&self.density)
            .filter(|(r, _)| **r >= lo && **r <= hi)
            .map(|(_, n)| *n);
        inner
            .chain([self.density_at(lo), self.density_at(hi)])
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> RadialStart {
        RadialStart::new(
            vec![1.0, 2.0, 4.0],
            vec![0.0, 2.0, 1.0],
            vec![1.0, 0.5, 0.25],
            "test".into(),
        )
        .unwrap()
    }

    #[test]
    fn interpolates_linearly_and_clamps() {
        let t = table();
        assert_eq!(t.density_at(1.5), 1.0);
        assert_eq!(t.density_at(3.0), 1.5);
        assert_eq!(t.temperature_at(0.0), 1.0);
        assert_eq!(t.temperature_at(9.0), 0.25);
        assert_eq!(t.density_max_on(1.0, 1.5), 1.0);
        assert_eq!(t.density_max_on(1.0, 4.0), 2.0);
    }

    #[test]
    fn refuses_bad_tables() {
        let ok = || (vec![1.0, 2.0], vec![1.0, 1.0], vec![1.0, 1.0]);
        let (r, n, t) = ok();
        assert!(RadialStart::new(vec![2.0, 1.0], n, t, String::new()).is_err());
        let (r2, _, t) = ok();
        assert!(RadialStart::new(r2, vec![0.0, 0.0], t, String::new()).is_err());
        let (r3, n, _) = ok();
        assert!(RadialStart::new(r3, n, vec![1.0, -1.0], String::new()).is_err());
        let (_, n, t) = ok();
        assert!(RadialStart::new(vec![1.0], n, t, String::new()).is_err());
        assert!(RadialStart::new(r, vec![1.0, f64::NAN], vec![1.0, 1.0], String::new()).is_err());
        let e = table().check_covers(0.5, 4.0).unwrap_err();
        assert_eq!(e.param, crate::Param::Start);
    }

    #[test]
    fn deserialising_an_invalid_table_is_refused() {
        let j = r#"{"r":[1.0,0.5],"density":[1.0,1.0],"temperature":[1.0,1.0],"source":""}"#;
        assert!(serde_json::from_str::<RadialStart>(j).is_err());
        let s = serde_json::to_string(&Start::Radial(table())).unwrap();
        assert_eq!(
            serde_json::from_str::<Start>(&s).unwrap(),
            Start::Radial(table())
        );
    }
}
