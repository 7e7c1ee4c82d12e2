//! Progress of a long run on stderr: a bar when stderr is a terminal, one
//! plain line now and then when it is not (a batch job's log), nothing when
//! the configuration turns progress off.
//!
//! A plain line is written at every [`LINE_STEP`] of the run, or after
//! [`LINE_MAX_GAP_SECONDS`] without one, whichever comes first, but never
//! within [`LINE_MIN_GAP_SECONDS`] of the previous line ([`LineSchedule`]).
//! It says the phase, done/total, the rate and the expected time left
//! ([`line()`]). A run made of several engine calls (periodic checkpoints)
//! keeps one schedule across them (`Carry`) and shows the whole run's
//! total. Progress is output only: no result depends on it.
use std::time::Instant;

/// A plain line at every this fraction of the run (5 %) …
pub const LINE_STEP: f64 = 0.05;
/// … or after this many seconds without one (5 min), whichever first …
pub const LINE_MAX_GAP_SECONDS: f64 = 300.0;
/// … but never two lines closer than this many seconds.
pub const LINE_MIN_GAP_SECONDS: f64 = 10.0;

/// When the next plain line is due; a pure function of the seconds since
/// the start and the fraction done (no clock inside, so it is tested
/// without waiting).
#[derive(Debug, Clone, PartialEq)]
pub struct LineSchedule {
    /// Seconds of the last line, `None` before the first.
    last: Option<f64>,
    /// The step (multiple of [`LINE_STEP`]) whose crossing is due next.
    next_step: u64,
}

impl LineSchedule {
    /// A schedule for a run that starts at `fraction` done (a resumed or
    /// chunked run starts above 0): its first line is due at the next step.
    pub fn new(fraction: f64) -> Self {
        LineSchedule {
            last: None,
            next_step: step_of(fraction) + 1,
        }
    }

    /// The schedule of the next engine call of the same run, at
    /// `fraction` of its total: the last line's time stays, so that the
    /// spacing holds across calls.
    pub fn next_call(mut self, fraction: f64) -> Self {
        self.next_step = step_of(fraction) + 1;
        self
    }

    /// True when a line is due at `seconds` with `fraction` done; it then
    /// counts as written.
    pub fn due(&mut self, seconds: f64, fraction: f64) -> bool {
        let since = seconds - self.last.unwrap_or(0.0);
        let stepped = step_of(fraction) >= self.next_step;
        let waited = since >= LINE_MAX_GAP_SECONDS;
        let spaced = self.last.is_none() || since >= LINE_MIN_GAP_SECONDS;
        if (stepped || waited) && spaced {
            self.last = Some(seconds);
            self.next_step = step_of(fraction) + 1;
            true
        } else {
            false
        }
    }
}

/// The number of whole [`LINE_STEP`]s in `fraction` (0 for NaN or < 0).
fn step_of(fraction: f64) -> u64 {
    // A small margin, so that 0.15 counts as three steps despite round-off.
    ((fraction / LINE_STEP) + 1e-9).floor().max(0.0) as u64
}

/// One plain progress line: `md progress: warm-up 1200000/3000000 coll
/// (40.0 %), 2.19 M coll/s, ETA 1.4 min`.
pub fn line(phase: &str, done: u64, total: u64, unit: &str, per_second: f64) -> String {
    let pct = if total > 0 {
        100.0 * done as f64 / total as f64
    } else {
        100.0
    };
    let left = total.saturating_sub(done) as f64;
    let eta = if per_second > 0.0 {
        duration(left / per_second)
    } else {
        "unknown".to_string()
    };
    format!(
        "md progress: {phase} {done}/{total} {unit} ({pct:.1} %), {}, ETA {eta}",
        crate::units::rate(per_second, unit)
    )
}

/// Seconds as `42 s`, `3.1 min`, `5.0 h`, `2.5 d`.
pub fn duration(s: f64) -> String {
    under_two_days(s).unwrap_or_else(|| format!("{:.1} d", s / 86400.0))
}

/// As [`duration`], with the days in scientific notation (`1.234e5 d`):
/// for estimates that may be very large.
pub fn estimated_duration(s: f64) -> String {
    under_two_days(s).unwrap_or_else(|| format!("{:.3e} d", s / 86400.0))
}

/// Seconds as `42 s`, `3.1 min`, `5.0 h`; `None` from two days on.
fn under_two_days(s: f64) -> Option<String> {
    if s < 120.0 {
        Some(format!("{s:.0} s"))
    } else if s < 7200.0 {
        Some(format!("{:.1} min", s / 60.0))
    } else if s < 172_800.0 {
        Some(format!("{:.1} h", s / 3600.0))
    } else {
        None
    }
}

/// The progress display of one [`super::Engine::run`] call.
pub(super) enum Progress {
    /// stderr is a terminal: indicatif's bar.
    Bar(indicatif::ProgressBar),
    /// stderr is a file or a pipe: plain lines.
    Lines(Lines),
}

/// The state of the plain lines of one run call.
pub(super) struct Lines {
    /// Start of this call (the rate is this call's).
    clock: Instant,
    start: u64,
    total: u64,
    unit: &'static str,
    carry: Carry,
}

/// What the plain lines carry from one engine call to the next: the clock
/// of the first call and the schedule (seconds since that clock).
#[derive(Debug, Clone)]
pub(super) struct Carry {
    origin: Instant,
    schedule: LineSchedule,
}

impl Progress {
    /// The display of a run from `position` to `total` (in `unit`s), or
    /// `None` when `enabled` is false; `carry` is what the previous call
    /// of the same run left ([`Progress::finish`]).
    pub(super) fn start(
        enabled: bool,
        position: u64,
        total: u64,
        unit: &'static str,
        carry: Option<Carry>,
    ) -> Option<Progress> {
        use std::io::IsTerminal;
        if !enabled {
            return None;
        }
        if !std::io::stderr().is_terminal() {
            let f = fraction(position, total);
            let carry = match carry {
                Some(c) => Carry {
                    origin: c.origin,
                    schedule: c.schedule.next_call(f),
                },
                None => Carry {
                    origin: Instant::now(),
                    schedule: LineSchedule::new(f),
                },
            };
            return Some(Progress::Lines(Lines {
                clock: Instant::now(),
                start: position,
                total,
                unit,
                carry,
            }));
        }
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent}% {rate} ETA {eta}")
                .map(|s| {
                    s.with_key(
                        "rate",
                        move |st: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                            let _ = w.write_str(&crate::units::rate(st.per_sec(), unit));
                        },
                    )
                })
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_position(position);
        Some(Progress::Bar(b))
    }

    /// The run is at `position`, in `phase` (`warm-up`, `measuring`).
    pub(super) fn update(&mut self, position: u64, phase: &str) {
        match self {
            Progress::Bar(b) => b.set_position(position),
            Progress::Lines(l) => {
                let since_origin = l.carry.origin.elapsed().as_secs_f64();
                if l.carry
                    .schedule
                    .due(since_origin, fraction(position, l.total))
                {
                    let seconds = l.clock.elapsed().as_secs_f64();
                    let per_second = if seconds > 0.0 {
                        position.saturating_sub(l.start) as f64 / seconds
                    } else {
                        0.0
                    };
                    eprintln!("{}", line(phase, position, l.total, l.unit, per_second));
                }
            }
        }
    }

    /// The run call ended: the bar is cleared (the caller prints its
    /// summary); the lines' state is handed back for the next call.
    pub(super) fn finish(self) -> Option<Carry> {
        match self {
            Progress::Bar(b) => {
                b.finish_and_clear();
                None
            }
            Progress::Lines(l) => Some(l.carry),
        }
    }
}

fn fraction(position: u64, total: u64) -> f64 {
    if total == 0 {
        1.0
    } else {
        position as f64 / total as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines of a run of `seconds` at a constant speed, looked at every
    /// `every` seconds (the engine looks every 65 536 events).
    fn lines_of(seconds: f64, every: f64, start: f64) -> Vec<(f64, f64)> {
        let mut s = LineSchedule::new(start);
        let mut out = Vec::new();
        let mut t = 0.0;
        while t <= seconds {
            let f = start + (1.0 - start) * t / seconds;
            if s.due(t, f) {
                out.push((t, f));
            }
            t += every;
        }
        out
    }

    #[test]
    fn an_hour_long_run_writes_one_line_per_five_percent() {
        let l = lines_of(3600.0, 0.5, 0.0);
        assert_eq!(l.len(), 20, "{l:?}");
        assert!((l[0].1 - 0.05).abs() < 1e-3, "first at 5 %: {l:?}");
    }

    #[test]
    fn a_day_long_run_writes_a_line_every_five_minutes() {
        let l = lines_of(86_400.0, 1.0, 0.0);
        // 5 % is 72 min: the 5-minute gap decides (288 lines), plus a
        // line at each 5 % step that falls between two of them.
        assert!((288..=308).contains(&l.len()), "{}", l.len());
        for w in l.windows(2) {
            assert!(w[1].0 - w[0].0 <= LINE_MAX_GAP_SECONDS + 1.0);
        }
    }

    #[test]
    fn a_fast_run_writes_at_most_one_line_per_ten_seconds() {
        // 20 s in all: 5 % every second, but lines ≥ 10 s apart.
        let l = lines_of(20.0, 0.1, 0.0);
        assert!(!l.is_empty());
        assert!(
            (l[0].1 - 0.05).abs() < 1e-2,
            "the first step is shown: {l:?}"
        );
        for w in l.windows(2) {
            assert!(w[1].0 - w[0].0 >= LINE_MIN_GAP_SECONDS - 1e-9, "{l:?}");
        }
        assert!(l.len() <= 3, "{l:?}");
    }

    #[test]
    fn a_resumed_run_waits_for_its_next_step() {
        let mut s = LineSchedule::new(0.52);
        assert!(!s.due(1.0, 0.54));
        assert!(s.due(2.0, 0.55));
    }

    #[test]
    fn the_next_call_of_a_run_keeps_the_spacing() {
        // A line at 3 s; the next chunk starts at 4 s and crosses a step
        // at once: not before 13 s.
        let mut s = LineSchedule::new(0.0);
        assert!(s.due(3.0, 0.06));
        let mut s = s.next_call(0.30);
        assert!(!s.due(4.0, 0.36));
        assert!(!s.due(12.9, 0.37));
        assert!(s.due(13.0, 0.37));
    }

    #[test]
    fn a_line_names_phase_done_total_rate_and_eta() {
        let t = line("warm-up", 1_200_000, 3_000_000, "coll", 2.0e6);
        assert_eq!(
            t,
            "md progress: warm-up 1200000/3000000 coll (40.0 %), 2.00 M coll/s, ETA 1 s"
        );
        assert!(line("measuring", 5, 10, "coll", 0.0).ends_with("ETA unknown"));
        assert_eq!(duration(5400.0), "90.0 min");
        assert_eq!(duration(3.0 * 86400.0), "3.0 d");
        assert_eq!(estimated_duration(5400.0), "90.0 min");
        assert_eq!(estimated_duration(3.0 * 86400.0), "3.000e0 d");
    }
}
