//! The slow exact reference scheduler: all pairs, no cells, no calendar.
//!
//! The oracle for the fast engine. It shares the particle state and the
//! collision execution with the engine (the private `md::state`), so for the
//! same seed both must produce the same physical event sequence (the same
//! [`Reference::event_hash`] as [`crate::md::Engine::event_hash`]) if and
//! only if the engine's cell list, stale-event logic and calendar never
//! miss, reorder or invent an event. After each event every disk's next
//! event is brought up to date exactly: disks whose best event involved an
//! updated disk are re-predicted against all others, the rest are compared
//! with the updated disks only. Cost O(N) per event plus O(N) per
//! invalidated disk. Annulus only: in the periodic box the engine also
//! wraps disks at cell crossings, which this scheduler does not have.
use crate::md::config::{Domain, MdConfig};
use crate::md::state::{self, KIND_INNER, KIND_OUTER, KIND_PAIR, State, before, tie};
use crate::md::{MdError, init};

/// All-pairs event-driven MD (oracle).
#[derive(Debug, Clone)]
pub struct Reference {
    st: State,
    best_t: Vec<f64>,
    best_tie: Vec<u64>,
}

impl Reference {
    /// The same initial state as [`crate::md::Engine::new`] for `cfg`.
    ///
    /// # Errors
    /// As `Engine::new`; also [`MdError::Invalid`] for the periodic box.
    pub fn new(cfg: &MdConfig) -> Result<Self, MdError> {
        cfg.validate()?;
        if matches!(cfg.domain, Domain::PeriodicBox { .. }) {
            return Err(crate::InvalidParameter::new(
                "domain",
                "periodic box",
                "an annulus (the oracle has no periodic wrapping)",
            )
            .into());
        }
        let pos = init::positions(cfg)?;
        let vel = init::maxwellian(cfg);
        let st = State::new(cfg, &pos, &vel);
        let n = st.n;
        let mut r = Reference {
            st,
            best_t: vec![f64::INFINITY; n],
            best_tie: vec![u64::MAX; n],
        };
        for i in 0..n {
            r.predict(i);
        }
        Ok(r)
    }

    fn predict(&mut self, i: usize) {
        let (mut bt, mut bk) = self.st.wall_event(i);
        for j in 0..self.st.n {
            if j != i {
                let t = self.st.pair_time(i, j);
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
                let t = self.st.pair_time(k, u);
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
        let (te, k) = (self.best_t[w], self.best_tie[w]);
        if !te.is_finite() {
            return false;
        }
        let now = te.max(self.st.time);
        self.st.time = now;
        match state::tie_kind(k) {
            KIND_PAIR => {
                let (a, b) = state::tie_ids(k);
                self.st.collide_pair(a, b, now);
                self.refresh_after(a, b);
            }
            kind @ (KIND_INNER | KIND_OUTER) => {
                self.st.collide_wall(w, kind, now);
                self.refresh_after(w, w);
            }
            _ => unreachable!("the reference has no cell crossings"),
        }
        self.st.events += 1;
        true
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
