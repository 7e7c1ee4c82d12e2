//! The slow exact reference scheduler: all pairs, no cells, no calendar.
//!
//! The oracle for the fast engine. It shares the particle state and the
//! collision execution with the engine (the private `md::state`), so for the
//! same seed both must produce the same physical event sequence (the same
//! [`Oracle::event_hash`] as [`crate::md::Engine::event_hash`]) if and
//! only if the engine's cell list, stale-event logic and calendar never
//! miss, reorder or invent an event. After each event every disk's next
//! event is brought up to date exactly: disks whose best event involved an
//! updated disk are re-predicted against all others, the rest are compared
//! with the updated disks only. Cost O(N) per event plus O(N) per
//! invalidated disk.
//!
//! In the periodic box the engine advances and wraps a disk at every cell
//! crossing, which this scheduler (no cells) does not; it wraps a disk
//! into [0, L) after each of its collisions instead. Both trajectories are
//! then equal up to round-off only, so there the comparison is event by
//! event ([`Oracle::step_event`] against
//! [`crate::md::Engine::step_physical`]): the same kinds and ids in the same
//! order and times equal to a relative 1e-9, over a run short enough that
//! the chaotic growth of the round-off difference stays below that.
use crate::md::config::{Domain, MdConfig};
use crate::md::state::{self, KIND_INNER, KIND_OUTER, KIND_PAIR, State, before, tie};
use crate::md::{MdError, init};

/// All-pairs event-driven MD (oracle).
#[derive(Debug, Clone)]
pub struct Oracle {
    st: State,
    domain: Domain,
    /// Box only: time of the next refresh, when every disk is advanced,
    /// wrapped into [0, L) and re-predicted (∞ in the annulus).
    refresh_at: f64,
    best_t: Vec<f64>,
    best_tie: Vec<u64>,
}

impl Oracle {
    /// The same initial state as [`crate::md::Engine::new`] for `cfg`.
    ///
    /// # Errors
    /// As `Engine::new`.
    pub fn new(cfg: &MdConfig) -> Result<Self, MdError> {
        let pos = init::positions(cfg)?;
        let vel = init::velocities(cfg, &pos);
        let st = State::new(cfg, &pos, &vel);
        let n = st.n;
        let mut r = Oracle {
            st,
            domain: cfg.domain().clone(),
            refresh_at: f64::INFINITY,
            best_t: vec![f64::INFINITY; n],
            best_tie: vec![u64::MAX; n],
        };
        for i in 0..n {
            r.predict(i);
        }
        r.refresh_at = r.refresh_interval();
        Ok(r)
    }

    fn predict(&mut self, i: usize) {
        let (mut bt, mut bk) = self.st.wall_event(i);
        for j in 0..self.st.n {
            if j != i {
                let t = self.pair(i, j);
                let k = if i < j {
                    tie(KIND_PAIR, i, j)
                } else {
                    tie(KIND_PAIR, j, i)
                };
                if before(t, k, bt, bk) {
                    bt = t;
                    bk = k;
                }
            }
        }
        self.best_t[i] = bt;
        self.best_tie[i] = bk;
    }

    /// Next contact time of disks i and j: the engine's formula in the
    /// annulus; in the box the separation at the common time is reduced to
    /// the nearest image, d − L round(d/L), which is the image that can
    /// touch before the next refresh ([`Self::refresh_interval`]).
    fn pair(&self, i: usize, j: usize) -> f64 {
        let Domain::PeriodicBox { side } = self.domain else {
            return self.st.pair_time(i, j);
        };
        let (p, q) = if i < j {
            (&self.st.d[i], &self.st.d[j])
        } else {
            (&self.st.d[j], &self.st.d[i])
        };
        let tr = p.t.max(q.t);
        let (dp, dq) = (tr - p.t, tr - q.t);
        let wrap = |d: f64| d - side * (d / side).round();
        let dx = wrap((p.x + p.vx * dp) - (q.x + q.vx * dq));
        let dy = wrap((p.y + p.vy * dp) - (q.y + q.vy * dq));
        tr + crate::md::geometry::disk_disk_select(dx, dy, p.vx - q.vx, p.vy - q.vy)
    }

    /// Take over a state (positions and velocities by external id, all at
    /// `time`), as the engine's [`crate::md::Engine::view`] gives it, and
    /// re-predict every disk: the oracle then shadows the engine from that
    /// state on. Collision history (the TC model's last-collision times)
    /// is cleared, so compare runs with `tc = 0`.
    pub fn resync(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]], time: f64) {
        self.st.time = time;
        for (i, d) in self.st.d.iter_mut().enumerate() {
            d.x = pos[i][0];
            d.y = pos[i][1];
            d.vx = vel[i][0];
            d.vy = vel[i][1];
            d.t = time;
            d.t_last = f64::NEG_INFINITY;
        }
        if let Domain::PeriodicBox { side } = self.domain {
            for d in &mut self.st.d {
                wrap_into_box(d, side);
            }
        }
        for i in 0..self.st.n {
            self.predict(i);
        }
        self.refresh_at = self.refresh_interval();
    }

    /// Box: time between refreshes, ΔT = (L/2 − 1)/(2 v_max) with v_max =
    /// √(2 KE) the largest speed any disk can have (KE does not grow in the
    /// box): within ΔT of a prediction no pair closes by more than
    /// L/2 − 1, so only the nearest image at the prediction can touch.
    fn refresh_interval(&self) -> f64 {
        let Domain::PeriodicBox { side } = self.domain else {
            return f64::INFINITY;
        };
        let vmax = (2.0 * self.st.kinetic_energy()).sqrt();
        self.st.time + (0.5 * side - 1.0) / (2.0 * vmax).max(f64::MIN_POSITIVE)
    }

    /// Box: advance every disk to the refresh time, wrap it into [0, L)
    /// and re-predict every disk.
    fn refresh(&mut self) {
        let Domain::PeriodicBox { side } = self.domain else {
            return;
        };
        let t = self.refresh_at.max(self.st.time);
        self.st.time = t;
        for i in 0..self.st.n {
            self.st.advance(i, t);
            wrap_into_box(&mut self.st.d[i], side);
        }
        for i in 0..self.st.n {
            self.predict(i);
        }
        self.refresh_at = self.refresh_interval();
    }

    fn involves(&self, k: usize, a: usize) -> bool {
        let w = self.best_tie[k];
        if w == u64::MAX || state::tie_kind(w) != KIND_PAIR {
            return false;
        }
        let (p, q) = state::tie_ids(w);
        p == a || q == a
    }

    fn refresh_after(&mut self, a: usize, b: usize) {
        for k in 0..self.st.n {
            if k == a || k == b {
                continue;
            }
            if self.involves(k, a) || self.involves(k, b) {
                self.predict(k);
                continue;
            }
            let pair = [a, b];
            let us: &[usize] = if a == b { &pair[..1] } else { &pair[..] };
            for &u in us {
                let t = self.pair(k, u);
                let w = if k < u {
                    tie(KIND_PAIR, k, u)
                } else {
                    tie(KIND_PAIR, u, k)
                };
                if before(t, w, self.best_t[k], self.best_tie[k]) {
                    self.best_t[k] = t;
                    self.best_tie[k] = w;
                }
            }
        }
        self.predict(a);
        if b != a {
            self.predict(b);
        }
    }

    /// Process one physical event (disk–disk collision or wall hit).
    /// Returns false if no event is left.
    pub fn step(&mut self) -> bool {
        self.step_event().is_some()
    }

    /// Process one physical event and return it: (time, kind — 0 pair,
    /// 1 inner wall, 2 outer wall —, lower id, higher id; the disk twice
    /// for a wall hit). `None` if no event is left.
    pub fn step_event(&mut self) -> Option<(f64, u64, usize, usize)> {
        loop {
            let w = self.earliest();
            if self.best_t[w].is_finite() && self.best_t[w] > self.refresh_at {
                self.refresh();
            } else {
                return self.process(w);
            }
        }
    }

    /// The disk with the earliest predicted event.
    fn earliest(&self) -> usize {
        let mut w = 0;
        for i in 1..self.st.n {
            if before(
                self.best_t[i],
                self.best_tie[i],
                self.best_t[w],
                self.best_tie[w],
            ) {
                w = i;
            }
        }
        w
    }

    /// Process the predicted event of disk w.
    fn process(&mut self, w: usize) -> Option<(f64, u64, usize, usize)> {
        let (te, k) = (self.best_t[w], self.best_tie[w]);
        if !te.is_finite() {
            return None;
        }
        let now = te.max(self.st.time);
        self.st.time = now;
        match state::tie_kind(k) {
            KIND_PAIR => {
                let (a, b) = state::tie_ids(k);
                self.st.collide_pair(a, b, now);
                if let Domain::PeriodicBox { side } = self.domain {
                    wrap_into_box(&mut self.st.d[a], side);
                    wrap_into_box(&mut self.st.d[b], side);
                }
                self.refresh_after(a, b);
            }
            kind @ (KIND_INNER | KIND_OUTER) => {
                self.st.collide_wall(w, kind, now);
                self.refresh_after(w, w);
            }
            _ => unreachable!("the reference has no cell crossings"),
        }
        self.st.events += 1;
        let (a, b) = state::tie_ids(k);
        let kind = state::tie_kind(k);
        Some((now, kind, a, if kind == KIND_PAIR { b } else { a }))
    }

    /// Run until `n` physical events have been processed in total.
    pub fn run_physical_events(&mut self, n: u64) {
        while self.st.collisions + self.st.wall_hits < n {
            if !self.step() {
                break;
            }
        }
    }

    /// Running hash of the physical event sequence (as the engine's).
    pub fn event_hash(&self) -> u64 {
        self.st.hash
    }

    /// Current time.
    pub fn time(&self) -> f64 {
        self.st.time
    }

    /// Disk–disk collisions so far.
    pub fn collisions(&self) -> u64 {
        self.st.collisions
    }
}

/// Put a disk's stored position into [0, L)² (its time and velocity kept).
fn wrap_into_box(d: &mut crate::md::state::Disk, side: f64) {
    d.x -= side * (d.x / side).floor();
    d.y -= side * (d.y / side).floor();
}
