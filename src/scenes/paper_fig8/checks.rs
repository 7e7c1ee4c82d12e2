//! The checks of the Fig. 8 scenes: the paper's inclusion claim
//! (instability ⊂ MD separation), the hydrostatic lines against their
//! solvers, the MD border against the 2-D binodal, and the run-length study.
use super::*;

impl Fig8 {
    /// Check 1: the hydrostatic instability region inside the MD phase
    /// separation region.
    pub(super) fn check_inclusion(
        &self,
        out: &mut SceneOutput,
        rows: &[Classified],
        borders: &[MarginalInterval],
        seconds: f64,
    ) {
        let inside: Vec<&Classified> = rows
            .iter()
            .filter(|r| {
                phase::interval_at(borders, r.omega).is_some_and(|(lo, hi)| r.f > lo && r.f < hi)
            })
            .collect();
        let count = |c: Class| inside.iter().filter(|r| r.class == c).count();
        let bad = phase::annular_inside_instability(rows, borders);
        let mut uncovered = Vec::new();
        for &(omega, _, _) in self.0.grid {
            let unstable = phase::interval_at(borders, omega).is_some();
            if unstable && !inside.iter().any(|r| r.omega == omega) {
                uncovered.push(omega);
            }
        }
        let mut detail = format!(
            "{} MD grid points lie inside the k = 1 interval: {} phase separated, {} uncertain, {} annular, {} failed",
            inside.len(),
            count(Class::PhaseSeparated),
            count(Class::Uncertain),
            count(Class::Annular),
            count(Class::Failed)
        );
        for (o, n, f) in &bad {
            let _ = write!(detail, "; ANNULAR inside: Ω = {o}, N = {n}, f = {f:.4}");
        }
        for r in inside.iter().filter(|r| r.class == Class::Failed) {
            let _ = write!(detail, "; FAILED inside: Ω = {}, N = {}", r.omega, r.n);
        }
        if !uncovered.is_empty() {
            let _ = write!(
                detail,
                "; unstable Ω without an MD point inside: {uncovered:?}"
            );
        }
        out.checks.push(
            Check::statement(
                "k = 1 instability region inside the MD phase-separation region",
                bad.is_empty() && count(Class::Failed) == 0 && uncovered.is_empty() && !inside.is_empty(),
                detail,
                Source::Literature(
                    "paper Sec. III, Fig. 8: the instability region is located within the phase separation region".into(),
                ),
            )
            .timed(seconds),
        );
        let uncertain: Vec<String> = rows
            .iter()
            .filter(|r| r.class == Class::Uncertain)
            .map(|r| {
                format!(
                    "Ω = {}, N = {} (f = {:.4}; {} of {} seeds separated)",
                    r.omega, r.n, r.f, r.phase_separated, r.seeds
                )
            })
            .collect();
        out.notes.push(format!(
            "MD classification: {} grid points: {} phase separated, {} annular, {} uncertain, {} failed. Uncertain (seeds disagree): {}.",
            rows.len(),
            rows.iter().filter(|r| r.class == Class::PhaseSeparated).count(),
            rows.iter().filter(|r| r.class == Class::Annular).count(),
            uncertain.len(),
            rows.iter().filter(|r| r.class == Class::Failed).count(),
            if uncertain.is_empty() {
                "none".to_string()
            } else {
                uncertain.join("; ")
            }
        ));
    }

    /// Checks 2 and 3: binodal ⊇ marginal, spinodal ⊇ marginal.
    pub(super) fn check_hydro_lines(&self, out: &mut SceneOutput, hydro: &[HydroAt], seconds: f64) {
        let mut bin_ok = true;
        let mut bin_detail = Vec::new();
        let mut spin_ok = true;
        let mut spin_detail = Vec::new();
        let mut unstable = 0;
        for h in hydro {
            let Ok(Some((fmin, fmax))) = h.marginal.clone() else {
                if h.marginal.is_err() {
                    bin_detail.push(format!("Ω = {}: marginal interval not computed", h.omega));
                    spin_detail.push(format!("Ω = {}: marginal interval not computed", h.omega));
                    bin_ok = false;
                    spin_ok = false;
                }
                continue;
            };
            unstable += 1;
            match &h.spinodal {
                Ok(Some((f1, f2))) => {
                    let ok = *f1 < fmin && fmax < *f2;
                    spin_ok &= ok;
                    spin_detail.push(format!(
                        "Ω = {}: {f1:.5} < {fmin:.5} < {fmax:.5} < {f2:.5}{}",
                        h.omega,
                        if ok { "" } else { " VIOLATED" }
                    ));
                }
                other => {
                    spin_ok = false;
                    spin_detail.push(format!(
                        "Ω = {}: unstable but spinodal {}",
                        h.omega,
                        match other {
                            Ok(_) => "none".to_string(),
                            Err(e) => format!("not computed ({e})"),
                        }
                    ));
                }
            }
            match &h.binodal {
                Ok(b) => {
                    // The discrete bifurcation point's distance from the
                    // continuous border is the grid's measured error there.
                    let side = |s: &Option<crate::hydro2d::BinodalSide>,
                                border: f64,
                                low: bool|
                     -> (bool, String) {
                        match s {
                            Some(s) => {
                                let tol = (s.bifurcation_f - border).abs();
                                match s.border_f {
                                    Some(bf) => {
                                        let ok = if low {
                                            bf <= border + tol
                                        } else {
                                            bf >= border - tol
                                        };
                                        (ok, format!("{bf:.5} (±{tol:.1e})"))
                                    }
                                    None => (false, format!("no border ({})", s.end)),
                                }
                            }
                            None => (false, "no branch".into()),
                        }
                    };
                    let (ok_lo, d_lo) = side(&b.low, fmin, true);
                    let (ok_hi, d_hi) = side(&b.high, fmax, false);
                    bin_ok &= ok_lo && ok_hi;
                    bin_detail.push(format!(
                        "Ω = {}: binodal [{d_lo}, {d_hi}] ⊇ [{fmin:.5}, {fmax:.5}]{}",
                        h.omega,
                        if ok_lo && ok_hi { "" } else { " VIOLATED" }
                    ));
                }
                Err(e) => {
                    bin_ok = false;
                    bin_detail.push(format!("Ω = {}: binodal not computed ({e})", h.omega));
                }
            }
        }
        let src = Source::Engine(
            "hydrostatics: 1-D marginal stability, spinodal; hydro2d branch continuation (40×32)"
                .into(),
        );
        out.checks.push(
            Check::statement(
                "hydrostatic binodal contains the k = 1 interval",
                bin_ok && unstable > 0,
                format!("{unstable} unstable Ω: {}", bin_detail.join("; ")),
                src.clone(),
            )
            .timed(seconds),
        );
        out.checks.push(
            Check::statement(
                "spinodal contains the k = 1 interval",
                spin_ok && unstable > 0,
                format!("{unstable} unstable Ω: {}", spin_detail.join("; ")),
                Source::Literature(
                    "paper Sec. II: negative compressibility is necessary for the instability"
                        .into(),
                ),
            )
            .timed(seconds),
        );
    }

    /// Where the MD phase-separation region lies relative to the
    /// hydrostatic binodal, per MD Ω (notes).
    pub(super) fn md_against_binodal(
        &self,
        out: &mut SceneOutput,
        rows: &[Classified],
        hydro: &[HydroAt],
    ) {
        let sep = |c: Class| matches!(c, Class::PhaseSeparated | Class::Uncertain);
        for &(omega, _, _) in self.0.grid {
            let mut at: Vec<&Classified> = rows
                .iter()
                .filter(|r| r.omega == omega && r.class != Class::Failed)
                .collect();
            at.sort_by(|a, b| a.f.total_cmp(&b.f));
            let h = hydro.iter().find(|h| h.omega == omega);
            let (b_lo, b_hi) = match h.map(|h| &h.binodal) {
                Some(Ok(b)) => (
                    b.low.as_ref().and_then(|s| s.border_f),
                    b.high.as_ref().and_then(|s| s.border_f),
                ),
                _ => (None, None),
            };
            let absent = if matches!(h.map(|h| &h.binodal), Some(Ok(_))) {
                "no hydrostatic binodal here"
            } else {
                "hydrostatic binodal not computed"
            };
            let first = at.iter().position(|r| sep(r.class));
            let last = at.iter().rposition(|r| sep(r.class));
            let mut s = format!("MD vs hydrostatic binodal at Ω = {omega}: ");
            let (Some(first), Some(last)) = (first, last) else {
                let _ = write!(
                    s,
                    "no MD point phase separated ({} points, f = {:.4} … {:.4}); hydrostatic binodal {}",
                    at.len(),
                    at.first().map_or(f64::NAN, |r| r.f),
                    at.last().map_or(f64::NAN, |r| r.f),
                    if b_lo.is_some() || b_hi.is_some() {
                        format!(
                            "({}, {}): the MD sees no separation where hydrostatics admits it",
                            fmt_opt(b_lo),
                            fmt_opt(b_hi)
                        )
                    } else {
                        "absent (stable k = 1): agrees".into()
                    }
                );
                out.notes.push(s);
                continue;
            };
            let describe = |low: bool| -> String {
                let (inner, outer) = if low {
                    (at[first].f, (first > 0).then(|| at[first - 1].f))
                } else {
                    (at[last].f, (last + 1 < at.len()).then(|| at[last + 1].f))
                };
                let side = if low { "dilute" } else { "dense" };
                let hb = if low { b_lo } else { b_hi };
                let md = match outer {
                    Some(o) => {
                        format!("MD border between f = {o:.4} (annular) and {inner:.4} (separated)")
                    }
                    None => format!("MD separated up to the outermost point f = {inner:.4}"),
                };
                let rel = match (hb, outer) {
                    (None, _) => absent.to_string(),
                    (Some(b), Some(o)) => {
                        let beyond = if low { b > inner } else { b < inner };
                        let short = if low { b < o } else { b > o };
                        if beyond {
                            format!(
                                "hydrostatic binodal {b:.4}: MD separation extends BEYOND it (outside the hydrostatic existence region of non-symmetric states)"
                            )
                        } else if short {
                            format!(
                                "hydrostatic binodal {b:.4}: MD separation region lies INSIDE it (the annular MD point at {o:.4} is in the hydrostatic binodal: metastable there)"
                            )
                        } else {
                            format!(
                                "hydrostatic binodal {b:.4}: coincides within the MD grid spacing"
                            )
                        }
                    }
                    (Some(b), None) => {
                        let beyond = if low { b > inner } else { b < inner };
                        format!(
                            "hydrostatic binodal {b:.4}: {}",
                            if beyond {
                                "MD separation extends BEYOND it"
                            } else {
                                "not bracketed by the MD grid"
                            }
                        )
                    }
                };
                format!("{side} side: {md}; {rel}")
            };
            let _ = write!(s, "{}; {}", describe(true), describe(false));
            let annular_between = at[first..=last]
                .iter()
                .filter(|r| r.class == Class::Annular)
                .map(|r| format!("{:.4}", r.f))
                .collect::<Vec<_>>();
            if !annular_between.is_empty() {
                let _ = write!(
                    s,
                    "; annular points between separated ones at f = {}",
                    annular_between.join(", ")
                );
            }
            out.notes.push(s);
        }
    }

    /// Error of ⟨A_1²⟩/a_0² and the class against run length (first seed).
    pub(super) fn run_length_study(
        &self,
        out: &mut SceneOutput,
        jobs: &[Job],
        files: &[PointFile],
    ) {
        for &(omega, n) in self.0.study {
            let mut s = format!("run-length study Ω = {omega}, N = {n}, seed {}:", SEEDS[0]);
            let mut pts: Vec<(f64, &PointFile)> = jobs
                .iter()
                .zip(files)
                .filter(|(j, _)| {
                    j.point.omega == omega && j.point.n == n && j.point.seed == SEEDS[0]
                })
                .map(|(j, f)| (j.fraction, f))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (frac, f) in pts {
                let cpp = self.0.cpp * frac;
                match p1_of(&f.record) {
                    Some((at_zero, loc, mean, err)) => {
                        out.work.push(WorkPoint {
                            series: format!("⟨A_1²⟩/a_0² at Ω = {omega}, N = {n}"),
                            knob: format!("cpp = {cpp}"),
                            error: err,
                            seconds: f.seconds,
                        });
                        let _ = write!(
                            s,
                            " cpp {cpp}: {} (max at {loc:.2}), ⟨A_1²⟩/a_0² = {mean:.4} ± {err:.4};",
                            if at_zero { "annular" } else { "separated" }
                        );
                    }
                    None => {
                        let _ = write!(s, " cpp {cpp}: no P_1;");
                    }
                }
            }
            out.notes.push(s.trim_end_matches(';').to_string());
        }
    }
}
