//! Checkpoint and restart: the full engine state, bitwise.
//!
//! Every f64 is stored as its IEEE-754 bit pattern (u64), so a JSON round
//! trip is exact regardless of the float parser. The per-disk event
//! calendar entries are stored too: a restored engine continues with the
//! very same predictions, and a run stopped and restarted at any event
//! count is bitwise identical to the uninterrupted run. Cell lists and the
//! tournament tree are rebuilt (their content is a function of the stored
//! keys). The configuration is stored as its JSON text and compared
//! textually; a SHA-256 digest of the payload detects corruption.
use crate::md::MdError;
use crate::md::config::MdConfig;
use crate::md::engine::{Engine, SampleSchedule};
use crate::md::sample::Accumulators;
use crate::md::state::{Disk, State};
use crate::rng::StreamState;
use serde::{Deserialize, Serialize};

/// Format version of [`Checkpoint`].
pub const CHECKPOINT_FORMAT: u32 = 2;

/// Progress of the sample schedule (part of the checkpoint).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleState {
    /// The schedule being followed.
    pub schedule: SampleSchedule,
    /// Warm-up over and first sample taken.
    pub started: bool,
    /// Time at the end of the warm-up.
    pub t_warm: f64,
    /// Collisions at the end of the warm-up.
    pub warm_collisions: u64,
    /// Index of the next cpp sample (threshold warm + k·every·N).
    pub k_cpp: u64,
    /// Index of the next time sample (at t_warm + k·every_time).
    pub k_time: u64,
    /// Samples taken so far.
    pub samples: u64,
}

impl SampleState {
    pub(crate) fn new(schedule: SampleSchedule) -> Self {
        Self {
            schedule,
            started: false,
            t_warm: 0.0,
            warm_collisions: 0,
            k_cpp: 1,
            k_time: 1,
            samples: 0,
        }
    }
}

/// Accumulators with f64 stored as bits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct AccBits {
    virial: u64,
    virial_by_bin: Vec<u64>,
    wall_impulse_inner: u64,
    wall_impulse_outer: u64,
    energy_injected: u64,
    energy_dissipated: u64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    loss_by_bin: Vec<u64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    transfer_by_edge: Vec<u64>,
}

/// A sample schedule and its progress, f64 as bits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SchedBits {
    warmup_cpp: u64,
    every_cpp: Option<u64>,
    every_time: Option<u64>,
    started: bool,
    t_warm: u64,
    warm_collisions: u64,
    k_cpp: u64,
    k_time: u64,
    samples: u64,
}

/// The serialisable payload (opaque; f64 stored as bits).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckpointState {
    n: usize,
    x: Vec<u64>,
    y: Vec<u64>,
    vx: Vec<u64>,
    vy: Vec<u64>,
    t: Vec<u64>,
    count: Vec<u32>,
    t_last: Vec<u64>,
    cx: Vec<i32>,
    cy: Vec<i32>,
    ev_t: Vec<u64>,
    ev_tie: Vec<u64>,
    ev_pc: Vec<u32>,
    cr_t: Vec<u64>,
    cr_tie: Vec<u64>,
    /// Cells a side of the engine's grid (the crossing predictions refer
    /// to it).
    grid_cells: i32,
    /// Event count of the next evaluation of the grid's cost model.
    next_regrid: u64,
    time: u64,
    collisions: u64,
    wall_hits: u64,
    events: u64,
    tc_elastic: u64,
    graze_fixes: u64,
    hash: u64,
    ke0: u64,
    acc: AccBits,
    rng_inner: Option<StreamState>,
    rng_outer: Option<StreamState>,
    sched: Option<SchedBits>,
}

/// A full engine snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// The configuration, as JSON text.
    pub config_json: String,
    /// Hex SHA-256 of the JSON of `state`.
    pub digest: String,
    /// The state.
    pub state: CheckpointState,
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn unbits(v: &[u64]) -> Vec<f64> {
    v.iter().map(|&b| f64::from_bits(b)).collect()
}

fn digest_of(s: &CheckpointState) -> String {
    use sha2::{Digest, Sha256};
    let text = serde_json::to_string(s).unwrap_or_default();
    let d = Sha256::digest(text.as_bytes());
    d.iter().map(|b| format!("{b:02x}")).collect()
}

fn config_text(cfg: &MdConfig) -> String {
    serde_json::to_string(cfg).unwrap_or_default()
}

impl Checkpoint {
    pub(crate) fn capture(e: &Engine) -> Self {
        let st = &e.st;
        let a = &st.acc;
        // per-disk arrays in external-id order (independent of the
        // engine's storage order)
        let ext: Vec<usize> = st.inv.iter().map(|&k| k as usize).collect();
        let by_id = |f: &dyn Fn(usize) -> u64| ext.iter().map(|&k| f(k)).collect::<Vec<u64>>();
        let state = CheckpointState {
            n: st.n,
            x: by_id(&|k| st.d[k].x.to_bits()),
            y: by_id(&|k| st.d[k].y.to_bits()),
            vx: by_id(&|k| st.d[k].vx.to_bits()),
            vy: by_id(&|k| st.d[k].vy.to_bits()),
            t: by_id(&|k| st.d[k].t.to_bits()),
            count: ext.iter().map(|&k| st.d[k].count).collect(),
            t_last: by_id(&|k| st.d[k].t_last.to_bits()),
            cx: ext.iter().map(|&k| st.d[k].cx).collect(),
            cy: ext.iter().map(|&k| st.d[k].cy).collect(),
            ev_t: by_id(&|k| e.sc[k].ev_t.to_bits()),
            ev_tie: by_id(&|k| e.sc[k].ev_tie),
            ev_pc: ext.iter().map(|&k| e.sc[k].ev_pc).collect(),
            cr_t: by_id(&|k| e.sc[k].cr_t.to_bits()),
            cr_tie: by_id(&|k| e.sc[k].cr_tie(st.d[k].id as usize)),
            grid_cells: e.grid_cells(),
            next_regrid: e.next_regrid,
            time: st.time.to_bits(),
            collisions: st.collisions,
            wall_hits: st.wall_hits,
            events: st.events,
            tc_elastic: st.tc_elastic,
            graze_fixes: st.graze_fixes,
            hash: st.hash,
            ke0: e.ke0.to_bits(),
            acc: AccBits {
                virial: a.virial.to_bits(),
                virial_by_bin: bits(&a.virial_by_bin),
                wall_impulse_inner: a.wall_impulse_inner.to_bits(),
                wall_impulse_outer: a.wall_impulse_outer.to_bits(),
                energy_injected: a.energy_injected.to_bits(),
                energy_dissipated: a.energy_dissipated.to_bits(),
                loss_by_bin: bits(&a.loss_by_bin),
                transfer_by_edge: bits(&a.transfer_by_edge),
            },
            rng_inner: st.rng_inner.as_ref().map(StreamState::capture),
            rng_outer: st.rng_outer.as_ref().map(StreamState::capture),
            sched: e.sched.as_ref().map(|s| SchedBits {
                warmup_cpp: s.schedule.warmup_cpp.to_bits(),
                every_cpp: s.schedule.every_cpp.map(f64::to_bits),
                every_time: s.schedule.every_time.map(f64::to_bits),
                started: s.started,
                t_warm: s.t_warm.to_bits(),
                warm_collisions: s.warm_collisions,
                k_cpp: s.k_cpp,
                k_time: s.k_time,
                samples: s.samples,
            }),
        };
        Checkpoint {
            format: CHECKPOINT_FORMAT,
            config_json: config_text(&e.cfg),
            digest: digest_of(&state),
            state,
        }
    }

    /// JSON text of the checkpoint.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parse a checkpoint from JSON text.
    ///
    /// # Errors
    /// [`MdError::Checkpoint`] if the text is not a checkpoint.
    pub fn from_json(text: &str) -> Result<Self, MdError> {
        serde_json::from_str(text)
            .map_err(|e| MdError::Checkpoint(format!("not a checkpoint: {e}")))
    }

    pub(crate) fn restore(self, cfg: &MdConfig) -> Result<Engine, MdError> {
        let bad = |w: &str| Err(MdError::Checkpoint(w.to_string()));
        if self.format != CHECKPOINT_FORMAT {
            return bad(&format!(
                "format {} (this build reads {CHECKPOINT_FORMAT})",
                self.format
            ));
        }
        if digest_of(&self.state) != self.digest {
            return bad("digest mismatch (file corrupt or edited)");
        }
        if self.config_json != config_text(cfg) {
            return bad("taken with a different configuration");
        }
        let s = self.state;
        let n = s.n;
        if n != cfg.n() {
            return bad("disk count differs from the configuration");
        }
        let lens = [
            s.x.len(),
            s.y.len(),
            s.vx.len(),
            s.vy.len(),
            s.t.len(),
            s.count.len(),
            s.t_last.len(),
            s.cx.len(),
            s.cy.len(),
            s.ev_t.len(),
            s.ev_tie.len(),
            s.ev_pc.len(),
            s.cr_t.len(),
            s.cr_tie.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return bad("per-disk arrays of the wrong length");
        }
        let mut st = State::new(cfg, &vec![[0.0; 2]; n], &vec![[0.0; 2]; n]);
        for (i, d) in st.d.iter_mut().enumerate() {
            *d = Disk {
                x: f64::from_bits(s.x[i]),
                y: f64::from_bits(s.y[i]),
                vx: f64::from_bits(s.vx[i]),
                vy: f64::from_bits(s.vy[i]),
                t: f64::from_bits(s.t[i]),
                t_last: f64::from_bits(s.t_last[i]),
                count: s.count[i],
                id: i as u32,
                cx: s.cx[i],
                cy: s.cy[i],
            };
        }
        st.time = f64::from_bits(s.time);
        st.collisions = s.collisions;
        st.wall_hits = s.wall_hits;
        st.events = s.events;
        st.tc_elastic = s.tc_elastic;
        st.graze_fixes = s.graze_fixes;
        st.hash = s.hash;
        let finite =
            st.d.iter()
                .all(|d| [d.x, d.y, d.vx, d.vy, d.t].iter().all(|v| v.is_finite()));
        if !finite || !st.time.is_finite() {
            return bad("non-finite disk state");
        }
        if s.acc.virial_by_bin.len() != st.acc.virial_by_bin.len()
            || s.acc.loss_by_bin.len() != st.acc.loss_by_bin.len()
            || s.acc.transfer_by_edge.len() != st.acc.transfer_by_edge.len()
        {
            return bad("virial grid or transport tallies differ");
        }
        st.acc = Accumulators {
            virial: f64::from_bits(s.acc.virial),
            virial_by_bin: unbits(&s.acc.virial_by_bin),
            wall_impulse_inner: f64::from_bits(s.acc.wall_impulse_inner),
            wall_impulse_outer: f64::from_bits(s.acc.wall_impulse_outer),
            energy_injected: f64::from_bits(s.acc.energy_injected),
            energy_dissipated: f64::from_bits(s.acc.energy_dissipated),
            loss_by_bin: unbits(&s.acc.loss_by_bin),
            transfer_by_edge: unbits(&s.acc.transfer_by_edge),
        };
        if st.rng_inner.is_some() != s.rng_inner.is_some()
            || st.rng_outer.is_some() != s.rng_outer.is_some()
        {
            return bad("thermal-wall streams differ from the configuration");
        }
        st.rng_inner = s.rng_inner.as_ref().map(StreamState::restore);
        st.rng_outer = s.rng_outer.as_ref().map(StreamState::restore);
        if !crate::md::grid::admissible(&st.geom, s.grid_cells) {
            return bad("cell grid not admissible for the geometry");
        }
        let m = s.grid_cells;
        let mut e = Engine::skeleton(cfg.clone(), st, m);
        e.next_regrid = s.next_regrid;
        if s.cx.iter().chain(&s.cy).any(|&c| c < 0 || c >= m) {
            return bad("cell index outside the grid");
        }
        let ids_ok = s.ev_tie.iter().chain(&s.cr_tie).all(|&k| {
            if k == u64::MAX {
                return true;
            }
            let (a, b) = crate::md::state::tie_ids(k);
            a < n && (crate::md::state::tie_kind(k) != crate::md::state::KIND_PAIR || b < n)
        });
        if !ids_ok {
            return bad("event refers to a disk that does not exist");
        }
        for (i, sc) in e.sc.iter_mut().enumerate() {
            sc.ev_t = f64::from_bits(s.ev_t[i]);
            sc.ev_tie = s.ev_tie[i];
            sc.ev_pc = s.ev_pc[i];
            sc.cr_t = f64::from_bits(s.cr_t[i]);
            // the engine keeps a crossing's direction only (its tie word
            // follows from the id); "none" is (+∞, u64::MAX)
            let k = s.cr_tie[i];
            let (a, dir) = crate::md::state::tie_ids(k);
            let none = k == u64::MAX;
            let cross = crate::md::state::tie_kind(k) == crate::md::state::KIND_CROSS;
            if none != (sc.cr_t == f64::INFINITY) || (!none && (!cross || a != i || dir > 3)) {
                return bad("cell crossing inconsistent with its disk");
            }
            sc.cr_dir = if none { 0 } else { dir as u8 };
        }
        e.ke0 = f64::from_bits(s.ke0);
        e.sched = s.sched.map(|b| SampleState {
            schedule: SampleSchedule {
                warmup_cpp: f64::from_bits(b.warmup_cpp),
                every_cpp: b.every_cpp.map(f64::from_bits),
                every_time: b.every_time.map(f64::from_bits),
            },
            started: b.started,
            t_warm: f64::from_bits(b.t_warm),
            warm_collisions: b.warm_collisions,
            k_cpp: b.k_cpp,
            k_time: b.k_time,
            samples: b.samples,
        });
        if let Err(w) = e.reorder() {
            return bad(w);
        }
        Ok(e)
    }
}
