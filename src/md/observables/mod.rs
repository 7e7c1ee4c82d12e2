//! MD observables: opt-in [`Observer`]s fed by the engine's samples, each
//! producing its own serialisable result with block-averaged errors.
//!
//! | name (`--observe`) | module | result |
//! |---|---|---|
//! | `energy` | [`energy`] | kinetic-energy and collisions-per-particle series, ⟨E⟩ ± error |
//! | `profile` | [`profile`] | radial density n(r)/n_c per bin |
//! | `temperature` | [`temperature`] | T(r) per bin, global T, equipartition, velocity subsample |
//! | `pressure` | [`pressure`] | collisional-virial pressure (box or per bin), wall momentum fluxes, βP/n |
//! | `transport` | [`transport`] | collisional loss I(r) per bin, radial heat flux from the energy balance and directly (annulus) |
//! | `spectrum` | [`spectrum`] | ⟨A_k²⟩/a_0² for k = 1..K |
//! | `p1` | [`p1`] | histogram P_1 of A_1²/a_0², its maximum and width |
//! | `com` | [`com`] | centre-of-mass trajectory |
//! | `snapshots` | [`snapshots`] | extended-XYZ frames in a file |
//!
//! The run itself: [`RunPlan`] (`plan.rs`: what to do and observe, validated)
//! and [`run_md`] (`run.rs`: the driver, [`MdResult`], [`RunError`],
//! resumable and checkpointed runs). This file holds the observables' shared
//! types ([`ObservableKind`], [`Scalar`], [`RadialBins`], [`ObserverSet`]).
//!
//! A run computes only the observables it is asked for (`RunPlan::observe`).
//! Every averaged number is a [`Scalar`] (mean, standard error, effective
//! sample count, integrated autocorrelation time, reliability flag) from
//! [`crate::stats`]. A run that leaves fewer than 2 samples is an error,
//! never a number without an error bar.
//!
//! # Radial bins
//! All radial observables share one grid ([`RadialBins`]): `bins` equal
//! bins in r spanning the centre-accessible region
//! R_int + ½ ≤ r ≤ R_ext − ½ (d = 1). `r` fields are bin centres in disk
//! diameters (origin at the annulus centre); `r_scaled` fields are the same
//! centres in units of R_int (the hydrostatic coordinate, 1 ≤ r ≤ Ω); the
//! hydrostatic comparison must remember that centres cannot reach the walls.
//! The engine's per-bin virial uses the same grid (contact points lie
//! between two centres, hence inside it).
use crate::InvalidParameter;
use crate::md::config::RadialGrid;
use crate::md::sample::{Observer, SampleView};
use crate::md::{Domain, MdConfig, MdError};
use crate::stats::{Estimate, StatsError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

pub mod com;
pub mod energy;
pub mod mode;
pub mod p1;
pub mod pressure;
pub mod profile;
pub mod snapshots;
pub mod spectrum;
pub mod temperature;
pub mod transport;

mod plan;
mod run;
pub use plan::*;
pub use run::*;

/// The observables, by their `--observe` names. Closed set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObservableKind {
    /// `energy`.
    Energy,
    /// `profile`.
    Profile,
    /// `temperature`.
    Temperature,
    /// `pressure`.
    Pressure,
    /// `transport`.
    Transport,
    /// `spectrum`.
    Spectrum,
    /// `p1`.
    P1,
    /// `com`.
    Com,
    /// `snapshots`.
    Snapshots,
    /// `mode`.
    Mode,
}

impl ObservableKind {
    /// All kinds, in output order.
    pub const ALL: [ObservableKind; 10] = [
        ObservableKind::Energy,
        ObservableKind::Profile,
        ObservableKind::Temperature,
        ObservableKind::Pressure,
        ObservableKind::Transport,
        ObservableKind::Spectrum,
        ObservableKind::P1,
        ObservableKind::Com,
        ObservableKind::Mode,
        ObservableKind::Snapshots,
    ];

    /// The `--observe` name.
    pub fn name(self) -> &'static str {
        match self {
            ObservableKind::Energy => "energy",
            ObservableKind::Profile => "profile",
            ObservableKind::Temperature => "temperature",
            ObservableKind::Pressure => "pressure",
            ObservableKind::Transport => "transport",
            ObservableKind::Spectrum => "spectrum",
            ObservableKind::P1 => "p1",
            ObservableKind::Com => "com",
            ObservableKind::Snapshots => "snapshots",
            ObservableKind::Mode => "mode",
        }
    }

    /// Parse a comma-separated list (`energy,profile`); empty items are
    /// ignored, duplicates merged.
    ///
    /// # Errors
    /// [`InvalidParameter`] `--observe` for an unknown name.
    pub fn parse_list(list: &str) -> Result<BTreeSet<ObservableKind>, InvalidParameter> {
        let mut out = BTreeSet::new();
        for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            match Self::ALL.iter().find(|k| k.name() == item) {
                Some(k) => {
                    out.insert(*k);
                }
                None => {
                    return Err(InvalidParameter::new(
                        crate::Param::Observe,
                        item,
                        "comma-separated names from energy, profile, temperature, pressure, transport, spectrum, p1, com, mode, snapshots",
                    ));
                }
            }
        }
        Ok(out)
    }

    /// Whether this observable needs an annulus (angles or radii about a
    /// fixed centre are meaningless in a periodic box).
    pub fn needs_annulus(self) -> bool {
        matches!(
            self,
            ObservableKind::Profile
                | ObservableKind::Transport
                | ObservableKind::Spectrum
                | ObservableKind::P1
                | ObservableKind::Com
                | ObservableKind::Mode
        )
    }
}

/// An averaged number: `{"value": x, "error": e, ...}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scalar {
    /// The mean.
    pub value: f64,
    /// Its block-averaged standard error.
    pub error: f64,
    /// Effective number of independent samples.
    pub n_eff: f64,
    /// Integrated autocorrelation time, in samples.
    pub tau_int: f64,
    /// False when the blocking found no plateau with ≥ 16 blocks.
    pub reliable: bool,
}

/// [`Scalar::from_estimate`].
impl From<&Estimate> for Scalar {
    fn from(e: &Estimate) -> Self {
        Scalar::from_estimate(e)
    }
}

impl Scalar {
    /// From a statistics estimate.
    pub fn from_estimate(e: &Estimate) -> Self {
        Self {
            value: e.mean,
            error: e.error,
            n_eff: e.n_eff,
            tau_int: e.tau_int,
            reliable: e.reliable,
        }
    }

    /// `scale · estimate` (value and error scaled; counts unchanged).
    pub fn scaled(e: &Estimate, scale: f64) -> Self {
        Self {
            value: e.mean * scale,
            error: e.error * scale.abs(),
            ..Self::from_estimate(e)
        }
    }

    /// Block average of a series.
    ///
    /// # Errors
    /// [`RunError::Statistics`] for fewer than 2 samples.
    pub fn of_series(observable: &'static str, x: &[f64]) -> Result<Self, RunError> {
        Ok(Self::from_estimate(&stat(
            observable,
            crate::stats::block_average(x),
        )?))
    }
}

/// A radial profile: `{"r": [...], "value": [...], "error": [...]}` plus
/// `r_scaled` (= r / R_int), `r_edges` (bin edges in d) and `reliable`.
/// `value`/`error` are `null` in bins that no disk ever visited when the
/// quantity is a per-disk average (temperature, reduced pressure).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RadialProfile {
    /// Bin centres in disk diameters.
    pub r: Vec<f64>,
    /// Bin centres in units of R_int (the hydrostatic coordinate).
    pub r_scaled: Vec<f64>,
    /// Bin edges in disk diameters (`r.len() + 1` values).
    pub r_edges: Vec<f64>,
    /// Mean per bin.
    pub value: Vec<Option<f64>>,
    /// Standard error per bin.
    pub error: Vec<Option<f64>>,
    /// Per-bin reliability flag of the error.
    pub reliable: Vec<bool>,
    /// Per-bin effective number of independent samples.
    pub n_eff: Vec<Option<f64>>,
}

impl RadialProfile {
    /// Assemble from per-bin estimates (`None` for an undefined bin).
    pub fn from_estimates(bins: &RadialBins, est: &[Option<Estimate>], scale: f64) -> Self {
        Self {
            r: bins.centres(),
            r_scaled: bins.centres().iter().map(|r| r / bins.r_int).collect(),
            r_edges: bins.grid.edges(),
            value: est
                .iter()
                .map(|e| e.as_ref().map(|e| e.mean * scale))
                .collect(),
            error: est
                .iter()
                .map(|e| e.as_ref().map(|e| e.error * scale.abs()))
                .collect(),
            reliable: est
                .iter()
                .map(|e| e.as_ref().is_some_and(|e| e.reliable))
                .collect(),
            n_eff: est.iter().map(|e| e.as_ref().map(|e| e.n_eff)).collect(),
        }
    }
}

/// The geometry an observer needs, from the engine's [`Domain`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Region {
    /// Annulus R_int ≤ r ≤ R_ext about the origin.
    Annulus {
        /// Inner wall radius.
        r_int: f64,
        /// Outer wall radius.
        r_ext: f64,
    },
    /// Periodic square box [0, L)².
    PeriodicBox {
        /// Side L.
        side: f64,
    },
}

impl Region {
    /// From the engine's domain.
    pub fn of(domain: &Domain) -> Self {
        match *domain {
            Domain::Annulus { r_int, omega, .. } => Region::Annulus {
                r_int,
                r_ext: r_int * omega,
            },
            Domain::PeriodicBox { side } => Region::PeriodicBox { side },
        }
    }
}

/// Equal-width radial bins over the centre-accessible region
/// R_int + ½ ≤ r ≤ R_ext − ½ (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RadialBins {
    /// The grid (shared with the engine's per-bin virial).
    pub grid: RadialGrid,
    /// Inner wall radius R_int (for `r_scaled`).
    pub r_int: f64,
}

/// Centres that fall outside the accessible region by less than this (1e-9 d)
/// (round-off of a disk touching a wall) are counted in the edge bin.
const EDGE_SLACK: f64 = 1e-9;

impl RadialBins {
    /// `bins` bins for walls at `r_int`, `r_ext`.
    ///
    /// # Errors
    /// [`InvalidParameter`] `--bins` if `bins` is 0, or the walls leave no
    /// accessible region.
    pub fn new(r_int: f64, r_ext: f64, bins: usize) -> Result<Self, InvalidParameter> {
        if bins == 0 || bins > 100_000 {
            return Err(InvalidParameter::new(
                crate::Param::Bins,
                bins,
                "1 ≤ bins ≤ 100000",
            ));
        }
        let (lo, hi) = (r_int + 0.5, r_ext - 0.5);
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(InvalidParameter::new(
                crate::Param::Omega,
                r_ext / r_int,
                "walls at least one diameter apart",
            ));
        }
        Ok(Self {
            grid: RadialGrid {
                r_lo: lo,
                r_hi: hi,
                bins,
            },
            r_int,
        })
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.grid.bins
    }

    /// Always false (a grid has at least one bin).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Bin centres (arithmetic midpoints) in d.
    pub fn centres(&self) -> Vec<f64> {
        self.grid
            .edges()
            .windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .collect()
    }

    /// Bin areas π (r_{k+1}² − r_k²).
    pub fn areas(&self) -> Vec<f64> {
        self.grid
            .edges()
            .windows(2)
            .map(|w| std::f64::consts::PI * (w[1] * w[1] - w[0] * w[0]))
            .collect()
    }

    /// Bin of radius `r`; the upper edge belongs to the last bin and
    /// centres within 1e-9 d outside go to the edge bins. `None`
    /// for a centre truly outside (an engine bug the observer reports).
    pub fn bin_of(&self, r: f64) -> Option<usize> {
        let g = &self.grid;
        if r >= g.r_lo - EDGE_SLACK && r < g.r_lo {
            return Some(0);
        }
        if r >= g.r_hi && r <= g.r_hi + EDGE_SLACK {
            return Some(g.bins - 1);
        }
        g.bin_of(r)
    }
}

/// A sample view's per-sample increments, shared by observers that need
/// differences of the cumulative accumulators.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Previous {
    /// Time of the previous sample.
    pub time: f64,
    /// Accumulators at the previous sample.
    pub acc: crate::md::sample::Accumulators,
}

impl Previous {
    /// Store sample `v` in `slot` and return the sample it replaces with
    /// the interval Δt = t − t_prev > 0 between them; `None` on the first
    /// sample, and for two samples at one instant (no interval).
    pub(crate) fn step(slot: &mut Option<Previous>, v: &SampleView<'_>) -> Option<(Previous, f64)> {
        let now = Previous {
            time: v.time,
            acc: v.acc.clone(),
        };
        let prev = slot.replace(now)?;
        let dt = v.time - prev.time;
        (dt > 0.0).then_some((prev, dt))
    }
}

/// The results of the requested observables (absent ones are omitted).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Observables {
    /// `energy`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<energy::EnergyResult>,
    /// `profile`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<profile::ProfileResult>,
    /// `temperature`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature: Option<temperature::TemperatureResult>,
    /// `pressure`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure: Option<pressure::PressureResult>,
    /// `transport`.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub transport: Option<transport::TransportResult>,
    /// `spectrum`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<spectrum::SpectrumResult>,
    /// `p1`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p1: Option<p1::P1Result>,
    /// `com`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com: Option<com::ComResult>,
    /// `mode`.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub mode: Option<mode::ModeResult>,
    /// `snapshots`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snapshots: Option<snapshots::SnapshotsResult>,
}

/// The set of live observers of one run, in [`ObservableKind::ALL`] order.
/// Serialisable, so that a checkpoint carries the pending samples.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ObserverSet {
    /// Number of samples seen.
    pub samples: u64,
    energy: Option<energy::EnergyObserver>,
    profile: Option<profile::ProfileObserver>,
    temperature: Option<temperature::TemperatureObserver>,
    pressure: Option<pressure::PressureObserver>,
    #[serde(default)]
    transport: Option<transport::TransportObserver>,
    spectrum: Option<spectrum::SpectrumObserver>,
    p1: Option<p1::P1Observer>,
    com: Option<com::ComObserver>,
    #[serde(default)]
    mode: Option<mode::ModeObserver>,
    snapshots: Option<snapshots::SnapshotsObserver>,
}

impl ObserverSet {
    /// Observers for `plan` in `domain`.
    ///
    /// # Errors
    /// [`RunError::Io`] if the snapshot file cannot be created (the plan
    /// is valid by construction).
    pub fn new(plan: &RunPlan, domain: &Domain) -> Result<Self, RunError> {
        let region = Region::of(domain);
        let bins = match region {
            Region::Annulus { r_int, r_ext } => Some(RadialBins::new(r_int, r_ext, plan.bins)?),
            Region::PeriodicBox { .. } => None,
        };
        let want = |k: ObservableKind| plan.observe.contains(&k);
        // Annulus-only observables were refused in the box by `validate`.
        let profile = match (&bins, want(ObservableKind::Profile)) {
            (Some(b), true) => Some(profile::ProfileObserver::new(b.clone())),
            _ => None,
        };
        let transport = match (&bins, want(ObservableKind::Transport), domain) {
            (Some(b), true, Domain::Annulus { inner, outer, .. }) => Some(
                transport::TransportObserver::new(
                    b.clone(),
                    matches!(inner, crate::md::WallKind::Thermal { .. }),
                )
                .with_lossy_wall(
                    [inner, outer]
                        .iter()
                        .any(|w| matches!(w, crate::md::WallKind::Inelastic { .. })),
                ),
            ),
            _ => None,
        };
        Ok(Self {
            samples: 0,
            energy: want(ObservableKind::Energy).then(energy::EnergyObserver::new),
            profile,
            temperature: want(ObservableKind::Temperature).then(|| {
                temperature::TemperatureObserver::new(
                    region,
                    bins.clone(),
                    plan.max_velocity_samples,
                )
            }),
            pressure: want(ObservableKind::Pressure)
                .then(|| pressure::PressureObserver::new(region, bins.clone())),
            transport,
            spectrum: want(ObservableKind::Spectrum)
                .then(|| spectrum::SpectrumObserver::new(plan.kmax)),
            p1: want(ObservableKind::P1).then(|| p1::P1Observer::new(plan.p1_bin_width)),
            com: want(ObservableKind::Com).then(com::ComObserver::new),
            mode: want(ObservableKind::Mode).then(|| mode::ModeObserver::new(plan.kmax)),
            snapshots: match (want(ObservableKind::Snapshots), &plan.snapshots) {
                (true, Some(path)) => Some(snapshots::SnapshotsObserver::new(
                    region,
                    path,
                    plan.snapshot_every,
                )?),
                _ => None,
            },
        })
    }

    /// After a resume: the snapshot writer continues the checkpoint's file
    /// (cut back to its frames, then appended to) when the plan names the
    /// same file, else starts a fresh one
    /// ([`snapshots::SnapshotsObserver::continued`]).
    ///
    /// # Errors
    /// As [`ObserverSet::new`].
    pub fn restart_snapshots(&mut self, plan: &RunPlan) -> Result<(), RunError> {
        if let (Some(o), Some(path)) = (&self.snapshots, &plan.snapshots) {
            self.snapshots = Some(o.continued(path, plan.snapshot_every)?);
        }
        Ok(())
    }

    /// Describe the run in the snapshot frames' headers
    /// ([`snapshots::frame_meta`]); no-op without snapshots.
    pub fn describe_snapshots(&mut self, cfg: &MdConfig) {
        if let Some(o) = &mut self.snapshots {
            o.set_meta(snapshots::frame_meta(cfg));
        }
    }

    /// Finish every observer and collect the results.
    ///
    /// # Errors
    /// [`RunError::Statistics`] when an observable has too few samples;
    /// [`RunError::Io`] from the snapshot writer.
    pub fn finish(&mut self) -> Result<Observables, RunError> {
        Ok(Observables {
            energy: self.energy.as_ref().map(|o| o.finish()).transpose()?,
            profile: self.profile.as_ref().map(|o| o.finish()).transpose()?,
            temperature: self.temperature.as_ref().map(|o| o.finish()).transpose()?,
            pressure: self.pressure.as_ref().map(|o| o.finish()).transpose()?,
            transport: self.transport.as_ref().map(|o| o.finish()).transpose()?,
            spectrum: self.spectrum.as_ref().map(|o| o.finish()).transpose()?,
            p1: self.p1.as_ref().map(|o| o.finish()).transpose()?,
            com: self.com.as_ref().map(|o| o.finish()).transpose()?,
            mode: self.mode.as_ref().map(|o| o.finish()).transpose()?,
            snapshots: self.snapshots.as_mut().map(|o| o.finish()).transpose()?,
        })
    }
}

impl ObserverSet {
    /// The live observers, in [`ObservableKind::ALL`] order.
    fn live(&mut self) -> impl Iterator<Item = &mut dyn Observer> {
        fn dynamic<O: Observer>(o: &mut Option<O>) -> Option<&mut dyn Observer> {
            o.as_mut().map(|o| o as &mut dyn Observer)
        }
        [
            dynamic(&mut self.energy),
            dynamic(&mut self.profile),
            dynamic(&mut self.temperature),
            dynamic(&mut self.pressure),
            dynamic(&mut self.transport),
            dynamic(&mut self.spectrum),
            dynamic(&mut self.p1),
            dynamic(&mut self.com),
            dynamic(&mut self.mode),
            dynamic(&mut self.snapshots),
        ]
        .into_iter()
        .flatten()
    }
}

impl Observer for ObserverSet {
    fn on_sample(&mut self, view: &SampleView<'_>) {
        self.samples += 1;
        for o in self.live() {
            o.on_sample(view);
        }
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Synthetic sample views for the observers' unit tests.
    use crate::md::sample::{Accumulators, SampleView};

    /// A view of `pos`/`vel` at `time`.
    pub fn view<'a>(
        time: f64,
        pos: &'a [[f64; 2]],
        vel: &'a [[f64; 2]],
        acc: &'a Accumulators,
    ) -> SampleView<'a> {
        SampleView {
            time,
            collisions: (time * 100.0) as u64,
            events: (time * 300.0) as u64,
            tc_elastic_collisions: 0,
            n: pos.len(),
            positions: pos,
            velocities: vel,
            acc,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observe_list_parses_and_rejects() {
        let s = ObservableKind::parse_list("energy, p1,energy,,spectrum").unwrap();
        assert_eq!(
            s.into_iter().collect::<Vec<_>>(),
            vec![
                ObservableKind::Energy,
                ObservableKind::Spectrum,
                ObservableKind::P1
            ]
        );
        let e = ObservableKind::parse_list("energy,entropy").unwrap_err();
        assert_eq!(e.param, crate::Param::Observe);
        assert_eq!(e.value, "entropy");
    }

    #[test]
    fn bins_cover_the_accessible_region() {
        let b = RadialBins::new(22.0, 88.0, 4).unwrap();
        let e = b.grid.edges();
        assert_eq!(e[0], 22.5);
        assert_eq!(e[4], 87.5);
        assert_eq!(b.bin_of(22.5), Some(0));
        assert_eq!(b.bin_of(87.5), Some(3));
        assert_eq!(b.bin_of(22.5 - 1e-12), Some(0));
        assert_eq!(b.bin_of(22.0), None);
        let total: f64 = b.areas().iter().sum();
        assert!((total - std::f64::consts::PI * (87.5f64.powi(2) - 22.5f64.powi(2))).abs() < 1e-9);
    }

    #[test]
    fn plan_refuses_annulus_observables_in_the_box() {
        let mut p = PlanSpec {
            observe: ObservableKind::parse_list("energy,spectrum").unwrap(),
            ..PlanSpec::default()
        };
        let e = p.validate(&Domain::PeriodicBox { side: 30.0 }).unwrap_err();
        assert_eq!(e.param, crate::Param::Observe);
        p.observe = ObservableKind::parse_list("snapshots").unwrap();
        assert_eq!(
            p.validate(&Domain::PeriodicBox { side: 30.0 })
                .unwrap_err()
                .param,
            crate::Param::Snapshots
        );
    }
}
