//! A switching (two-state) time series: hysteresis classification, the
//! occupancy, the dwell times and the switching rates, and the error of the
//! mean by regenerative cycles.
//!
//! # Why
//! A state that switches between two levels (annular ↔ clustered) on the
//! run's own time scale breaks block averaging: the blocks are never
//! longer than the correlation time, so the block error does not fall as
//! 1/√t (VALIDATION.md, check 7). The switches themselves are the
//! independent events: each entry into the high state starts a new,
//! statistically independent cycle (a regeneration point).
//!
//! # Method
//! * **Classification** with hysteresis: the state goes high when
//!   `x ≥ high` and low again only when `x ≤ low`; a sample between the
//!   thresholds keeps the previous state. The thresholds come from the
//!   series: two-means clustering of `ln x` (Lloyd iterations started at
//!   the extremes) gives the level centres `c_lo < c_hi`; the thresholds
//!   are `c_lo + (c_hi − c_lo)/3` and `c_lo + 2(c_hi − c_lo)/3`.
//! * **Dwell times**: the lengths of the complete stays (between two
//!   switches); the first and the last stay are censored and left out.
//!   Rates are `1/⟨dwell⟩`.
//! * **Regenerative error** (Crane & Iglehart 1975; Asmussen & Glynn,
//!   *Stochastic Simulation*, Springer 2007, Sec. IV.4): over the `n`
//!   complete cycles j (from one entry into the high state to the next)
//!   with sums `Y_j = Σ x` and lengths `L_j`, the ratio estimator
//!   ```text
//!   m̂ = Σ Y_j / Σ L_j,   SE(m̂) = √( Σ_j (Y_j − m̂ L_j)² / (n (n − 1)) ) / L̄
//!   ```
//!   is consistent and its error is honest for any dwell-time law, as long
//!   as the cycles are many ([`MIN_CYCLES`]). The occupancy error follows
//!   with `Y_j` = the time spent high in cycle j.
use serde::Serialize;

/// Fewest complete cycles for a regenerative error (the estimator's
/// normal approximation; Asmussen & Glynn suggest tens of cycles; below 10
/// the error of the error exceeds ~25 %).
pub const MIN_CYCLES: usize = 10;

/// Hysteresis thresholds, `low < high`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Thresholds {
    /// Leave the high state at or below this.
    pub low: f64,
    /// Enter the high state at or above this.
    pub high: f64,
}

/// A value with its standard error (`error` is NaN when it cannot be
/// estimated: too few cycles or dwells).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// Value.
    pub value: f64,
    /// Standard error.
    pub error: f64,
}

/// The two-state analysis of a series sampled every `dt`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoState {
    /// The thresholds used.
    pub thresholds: Thresholds,
    /// Number of switches (either direction).
    pub switches: usize,
    /// Complete regenerative cycles (entry into high to the next).
    pub cycles: usize,
    /// Fraction of the time in the high state (regenerative error).
    pub occupancy_high: Estimate,
    /// Mean complete stay in the low state, in units of `dt`'s unit.
    pub dwell_low: Estimate,
    /// Mean complete stay in the high state.
    pub dwell_high: Estimate,
    /// Complete stays counted, low and high.
    pub dwells: [usize; 2],
    /// Mean of the series over all samples.
    pub mean: f64,
    /// Mean over the complete cycles with its regenerative error.
    pub mean_regenerative: Estimate,
    /// Means of the series in the low and the high state.
    pub level_means: [f64; 2],
}

impl TwoState {
    /// Whether the regenerative errors rest on at least [`MIN_CYCLES`]
    /// complete cycles.
    pub fn resolved(&self) -> bool {
        self.cycles >= MIN_CYCLES
    }
}

/// Thresholds from two-means clustering of `ln x` (module docs), or
/// `None` if the series has fewer than 2 positive finite values or only one
/// level.
pub fn thresholds_from_levels(x: &[f64]) -> Option<Thresholds> {
    let logs: Vec<f64> = x
        .iter()
        .filter(|v| v.is_finite() && **v > 0.0)
        .map(|v| v.ln())
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let (mut lo, mut hi) = logs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi <= lo {
        return None;
    }
    // Lloyd's iterations in one dimension converge in a few steps; 100 is
    // a bound, not a tolerance.
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        let (mut s0, mut n0, mut s1, mut n1) = (0.0, 0usize, 0.0, 0usize);
        for &v in &logs {
            if v < mid {
                s0 += v;
                n0 += 1;
            } else {
                s1 += v;
                n1 += 1;
            }
        }
        if n0 == 0 || n1 == 0 {
            return None;
        }
        let (l, h) = (s0 / n0 as f64, s1 / n1 as f64);
        if l == lo && h == hi {
            break;
        }
        (lo, hi) = (l, h);
    }
    let gap = hi - lo;
    Some(Thresholds {
        low: (lo + gap / 3.0).exp(),
        high: (lo + 2.0 * gap / 3.0).exp(),
    })
}

/// The hysteresis states of `x` (`true` = high). Samples before the first
/// that crosses a threshold take the state of that first decided sample.
pub fn classify(x: &[f64], th: Thresholds) -> Vec<bool> {
    let first = x
        .iter()
        .find(|&&v| v >= th.high || v <= th.low)
        .is_some_and(|&v| v >= th.high);
    let mut state = first;
    x.iter()
        .map(|&v| {
            if v >= th.high {
                state = true;
            } else if v <= th.low {
                state = false;
            }
            state
        })
        .collect()
}

/// The stays of a classified series: (state, first index, length).
fn stays_of(states: &[bool]) -> Vec<(bool, usize, usize)> {
    let mut stays: Vec<(bool, usize, usize)> = Vec::new();
    for (i, &s) in states.iter().enumerate() {
        match stays.last_mut() {
            Some(last) if last.0 == s => last.2 += 1,
            _ => stays.push((s, i, 1)),
        }
    }
    stays
}

/// The lengths (in samples) of the complete stays of a classified series
/// ([`classify`]), low and high (the first and last stays are censored and
/// left out), and the number of switches: for pooling several independent
/// series.
pub fn complete_dwells(states: &[bool]) -> ([Vec<usize>; 2], usize) {
    let stays = stays_of(states);
    let mut d = [Vec::new(), Vec::new()];
    if stays.len() > 2 {
        for s in &stays[1..stays.len() - 1] {
            d[usize::from(s.0)].push(s.2);
        }
    }
    (d, stays.len().saturating_sub(1))
}

/// Mean and standard error `sd/√n` of independent values (NaN error for
/// fewer than 2; NaN value for none).
pub fn mean_and_error(d: &[f64]) -> Estimate {
    let n = d.len();
    if n == 0 {
        return Estimate {
            value: f64::NAN,
            error: f64::NAN,
        };
    }
    let m = d.iter().sum::<f64>() / n as f64;
    let error = if n < 2 {
        f64::NAN
    } else {
        (d.iter().map(|v| (v - m).powi(2)).sum::<f64>() / ((n - 1) * n) as f64).sqrt()
    };
    Estimate { value: m, error }
}

/// Analyse `x` (sampled every `dt`) with thresholds `th`.
pub fn analyse(x: &[f64], dt: f64, th: Thresholds) -> TwoState {
    let states = classify(x, th);
    let stays = stays_of(&states);
    let switches = stays.len().saturating_sub(1);
    let complete = if stays.len() > 2 {
        &stays[1..stays.len() - 1]
    } else {
        &stays[0..0]
    };
    let dwell = |high: bool| {
        let d: Vec<f64> = complete
            .iter()
            .filter(|s| s.0 == high)
            .map(|s| s.2 as f64 * dt)
            .collect();
        (mean_and_error(&d), d.len())
    };
    let (dwell_low, n_low) = dwell(false);
    let (dwell_high, n_high) = dwell(true);
    let cycles = cycles_of(&states, x);
    let level = |high: bool| {
        let v: Vec<f64> = x
            .iter()
            .zip(&states)
            .filter(|(_, s)| **s == high)
            .map(|(v, _)| *v)
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let occupancy = states.iter().filter(|&&s| s).count() as f64 / states.len().max(1) as f64;
    TwoState {
        thresholds: th,
        switches,
        cycles: cycles.len(),
        occupancy_high: Estimate {
            value: occupancy,
            error: ratio_error(&cycles, |c| c.1),
        },
        dwell_low,
        dwell_high,
        dwells: [n_low, n_high],
        mean: if x.is_empty() {
            f64::NAN
        } else {
            x.iter().sum::<f64>() / x.len() as f64
        },
        mean_regenerative: ratio_estimate(&cycles, |c| c.0),
        level_means: [level(false), level(true)],
    }
}

/// The regenerative mean and error of any other series `y` sampled at the
/// same times as the classified one (e.g. `A_2²` with the cycles of `A_1²`).
pub fn regenerative_mean(y: &[f64], x: &[f64], th: Thresholds) -> Estimate {
    ratio_estimate(&cycles_of(&classify(x, th), y), |c| c.0)
}

/// Regenerative cycles of `states`, from each entry into the high state to
/// the next: `(Σ y, samples high, length)` per cycle.
fn cycles_of(states: &[bool], y: &[f64]) -> Vec<(f64, f64, f64)> {
    let entries: Vec<usize> = (1..states.len())
        .filter(|&i| states[i] && !states[i - 1])
        .collect();
    entries
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let high = states[a..b].iter().filter(|&&s| s).count() as f64;
            (y[a..b].iter().sum(), high, (b - a) as f64)
        })
        .collect()
}

/// Ratio estimator `Σ Y / Σ L` over cycles `(·, ·, L)` with `Y = pick(c)`.
fn ratio_estimate(cycles: &[(f64, f64, f64)], pick: impl Fn(&(f64, f64, f64)) -> f64) -> Estimate {
    let l: f64 = cycles.iter().map(|c| c.2).sum();
    Estimate {
        value: if cycles.is_empty() {
            f64::NAN
        } else {
            cycles.iter().map(&pick).sum::<f64>() / l
        },
        error: ratio_error(cycles, pick),
    }
}

/// `SE = √(Σ (Y_j − m̂ L_j)² / (n (n − 1))) / L̄` (module docs); NaN for
/// fewer than 2 cycles.
fn ratio_error(cycles: &[(f64, f64, f64)], pick: impl Fn(&(f64, f64, f64)) -> f64) -> f64 {
    let n = cycles.len();
    if n < 2 {
        return f64::NAN;
    }
    let l: f64 = cycles.iter().map(|c| c.2).sum();
    let m = cycles.iter().map(&pick).sum::<f64>() / l;
    let ss: f64 = cycles.iter().map(|c| (pick(c) - m * c.2).powi(2)).sum();
    (ss / (n * (n - 1)) as f64).sqrt() / (l / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A telegraph signal: levels 0.01 and 0.5 (plus 20 % multiplicative
    /// noise), exponential dwells of mean `tau_lo`, `tau_hi` samples.
    fn telegraph(n: usize, tau_lo: f64, tau_hi: f64, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut high = false;
        let mut x = Vec::with_capacity(n);
        while x.len() < n {
            let tau = if high { tau_hi } else { tau_lo };
            let len = (-tau * (1.0 - rng.random::<f64>()).ln()).ceil() as usize;
            for _ in 0..len.min(n - x.len()) {
                let level = if high { 0.5 } else { 0.01 };
                x.push(level * (1.0 + 0.2 * (rng.random::<f64>() - 0.5)));
            }
            high = !high;
        }
        x
    }

    #[test]
    fn thresholds_sit_between_the_levels() {
        let x = telegraph(20_000, 50.0, 100.0, 1);
        let th = thresholds_from_levels(&x).unwrap();
        assert!(
            th.low > 0.011 && th.high < 0.45 && th.low < th.high,
            "{th:?}"
        );
        assert!(thresholds_from_levels(&[1.0; 10]).is_none());
        assert!(thresholds_from_levels(&[0.0, -1.0, f64::NAN]).is_none());
    }

    #[test]
    fn occupancy_and_dwells_of_a_telegraph_signal() {
        let x = telegraph(200_000, 50.0, 100.0, 2);
        let th = thresholds_from_levels(&x).unwrap();
        let a = analyse(&x, 1.0, th);
        // Occupancy 100/150 = 2/3; dwells 50 and 100 samples (the ceil adds ½).
        let occ = a.occupancy_high;
        assert!((occ.value - 2.0 / 3.0).abs() < 4.0 * occ.error, "{occ:?}");
        assert!(
            (a.dwell_low.value - 50.5).abs() < 4.0 * a.dwell_low.error,
            "{:?}",
            a.dwell_low
        );
        assert!(
            (a.dwell_high.value - 100.5).abs() < 4.0 * a.dwell_high.error,
            "{:?}",
            a.dwell_high
        );
        assert!(a.resolved() && a.cycles > 1000 && a.switches >= 2 * a.cycles);
    }

    /// The regenerative error is honest: over 200 independent signals the
    /// spread of the estimated means matches the mean estimated error.
    #[test]
    fn regenerative_error_matches_the_spread_of_means() {
        let (mut means, mut errs) = (Vec::new(), Vec::new());
        for seed in 0..200 {
            let x = telegraph(6000, 100.0, 150.0, 100 + seed);
            let th = thresholds_from_levels(&x).unwrap();
            let a = analyse(&x, 1.0, th);
            means.push(a.mean_regenerative.value);
            errs.push(a.mean_regenerative.error);
        }
        let m = means.iter().sum::<f64>() / 200.0;
        let sd = (means.iter().map(|v| (v - m).powi(2)).sum::<f64>() / 199.0).sqrt();
        let e = errs.iter().sum::<f64>() / 200.0;
        // The SD of 200 values is known to ±5 %; ~20 cycles per signal bias
        // the error low by a few per cent.
        assert!((e / sd - 1.0).abs() < 0.2, "mean error {e} vs spread {sd}");
        // A block error on such short signals would be far too small; the
        // expected mean is 0.6 × 0.5 + 0.4 × 0.01.
        assert!((m - 0.304).abs() < 4.0 * sd / 200f64.sqrt(), "{m}");
    }

    #[test]
    fn a_series_that_never_switches_has_no_cycles() {
        let x = vec![0.01; 100];
        let th = Thresholds {
            low: 0.05,
            high: 0.1,
        };
        let a = analyse(&x, 1.0, th);
        assert_eq!((a.switches, a.cycles), (0, 0));
        assert!(!a.resolved() && a.mean_regenerative.error.is_nan());
        assert_eq!(a.occupancy_high.value, 0.0);
    }

    #[test]
    fn pooled_dwells_match_the_single_analysis() {
        let x = telegraph(20_000, 40.0, 60.0, 4);
        let th = thresholds_from_levels(&x).unwrap();
        let a = analyse(&x, 2.0, th);
        let ([lo, hi], switches) = complete_dwells(&classify(&x, th));
        assert_eq!(switches, a.switches);
        assert_eq!([lo.len(), hi.len()], a.dwells);
        let lo: Vec<f64> = lo.iter().map(|&n| 2.0 * n as f64).collect();
        assert_eq!(mean_and_error(&lo), a.dwell_low);
    }

    #[test]
    fn other_series_share_the_cycles() {
        let x = telegraph(50_000, 50.0, 50.0, 3);
        let th = thresholds_from_levels(&x).unwrap();
        let a = analyse(&x, 1.0, th);
        let same = regenerative_mean(&x, &x, th);
        assert_eq!(same, a.mean_regenerative);
    }
}
