//! The contract between the MD engine and its observables.
//!
//! At each scheduled sample event the engine synchronises every disk to the
//! current time and hands a [`SampleView`] to each [`Observer`]. Observers
//! never see the event queue and cannot change the event sequence (sampling
//! is a scheduled event that bends nothing). Accumulators in the view are
//! cumulative since the start of the run (including warm-up); an observer
//! takes differences between consecutive samples.
//!
//! Geometric convention: walls at R_int and R_ext = Ω R_int (lengths in
//! disk diameters d = 1); disk centres live in R_int + ½ ≤ r ≤ R_ext − ½.
//! Origin at the centre of the annulus. In the periodic box, positions are
//! in [0, L)².

/// Cumulative mechanical accumulators maintained by the engine.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Accumulators {
    /// Σ over disk–disk collisions of r_ij · Δp_i (r_ij = r_i − r_j at
    /// contact, Δp_i the impulse on disk i). Units m d²/t.
    pub virial: f64,
    /// Same sum restricted to collisions whose contact point lies in
    /// each radial bin of the engine's virial grid (empty if not requested).
    pub virial_by_bin: Vec<f64>,
    /// Total normal momentum delivered to the inner wall (Σ |Δp_n|).
    pub wall_impulse_inner: f64,
    /// Total normal momentum delivered to the outer wall (Σ |Δp_n|).
    pub wall_impulse_outer: f64,
    /// Kinetic energy injected by thermal walls (Σ ΔE over wall events).
    pub energy_injected: f64,
    /// Kinetic energy lost in inelastic disk–disk and disk–wall collisions.
    pub energy_dissipated: f64,
    /// Energy lost in disk–disk collisions whose contact point lies in each
    /// bin of the virial grid (transport tallies only; else empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loss_by_bin: Vec<f64>,
    /// Collisional energy transfer outward across each edge of the virial
    /// grid (`bins + 1` entries; the two wall edges stay 0): for a pair
    /// whose centres straddle the edge, the energy gained by the outer disk
    /// when the contact point lies inside the edge, or lost by the inner
    /// disk when it lies outside (the loss stays on the contact's side).
    /// Transport tallies only; else empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub transfer_by_edge: Vec<f64>,
}

/// Everything an observer may read at a sample.
#[derive(Debug, Clone, Copy)]
pub struct SampleView<'a> {
    /// Simulation time (units d (m/T_0)^½).
    pub time: f64,
    /// Disk–disk collisions so far.
    pub collisions: u64,
    /// All processed events so far (collisions, wall hits, cell crossings, samples).
    pub events: u64,
    /// Disk–disk collisions made elastic by the TC model so far.
    pub tc_elastic_collisions: u64,
    /// Number of disks.
    pub n: usize,
    /// Disk centres, synchronised to `time`; `[x, y]`.
    pub positions: &'a [[f64; 2]],
    /// Disk velocities at `time`; `[vx, vy]`.
    pub velocities: &'a [[f64; 2]],
    /// Cumulative accumulators.
    pub acc: &'a Accumulators,
}

/// Something that watches samples. Implemented by each observable.
pub trait Observer {
    /// Called at each sample event after the warm-up.
    fn on_sample(&mut self, view: &SampleView<'_>);
}
