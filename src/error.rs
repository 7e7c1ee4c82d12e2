//! The ground floor of the errors: [`Param`], the parameters a user sets,
//! and [`InvalidParameter`], the record of an offending input (which
//! parameter, its value and the allowed range).
//!
//! Every layer (hydrostatics, MD, harness, sweeps) owns its own error enum
//! in its own module and wraps an [`InvalidParameter`] for bad input. This
//! module imports nothing of the crate: the library names a parameter by
//! what it is in the physics (`Ω`, `Λ`, `μ`, …); only the command line
//! (`crate::cli::flags`) knows which flag sets it. The crate-level error
//! that the binary maps to exit codes is [`crate::cli::Error`].
use std::borrow::Cow;
use std::fmt;

/// A parameter a user can set, named by what it is, not by how it is set.
///
/// `Display` gives the physics symbol (`Ω`, `Λ`, `μ_w`, …) or, for run and
/// output options, the name of the setting (`cpp`, `observe`, …).
/// [`Param::Other`] names anything else (a sweep-spec entry, an internal
/// argument).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Param {
    /// Aspect ratio Ω = R_ext/R_int.
    Omega,
    /// Inelasticity Λ = (2π/3)(1 − μ) R_int².
    Lambda,
    /// Disk–disk restitution μ.
    Mu,
    /// Wall restitution μ_w.
    MuWall,
    /// Thermal-wall temperature T_w.
    TWall,
    /// Initial temperature T_0.
    T0,
    /// Number of disks N.
    N,
    /// Mean density over close packing f.
    F,
    /// Covered area fraction ν.
    Nu,
    /// Rescaled inverse density at the elastic wall z_Ω.
    ZOmega,
    /// Inner radius R_int (in d).
    RInt,
    /// TC-model duration t_c.
    Tc,
    /// Periodic box side L.
    BoxSide,
    /// Azimuthal wavenumber k.
    K,
    /// Solver relative tolerance.
    Rtol,
    /// Smallest solver tolerance of a convergence study.
    RtolMin,
    /// Polynomial degree of the growth-rate grid.
    Grid,
    /// Radial intervals of the 2-D grid.
    Nr,
    /// Angular intervals of the 2-D grid.
    Ntheta,
    /// First continuation step.
    Ds0,
    /// Largest continuation step.
    DsMax,
    /// Largest number of continuation steps.
    MaxSteps,
    /// Largest A₁²/a₀² of a branch.
    A1sqMax,
    /// Number of points of a curve or scan.
    Points,
    /// Largest azimuthal mode of the spectrum.
    Kmax,
    /// Radial bins of the profiles.
    Bins,
    /// Measured run length, in collisions per particle.
    Cpp,
    /// Warm-up length, in collisions per particle.
    WarmupCpp,
    /// Sampling interval in collisions per particle.
    SampleEveryCpp,
    /// Sampling interval in time.
    SampleEveryTime,
    /// Bin width of the P_1 histogram.
    P1BinWidth,
    /// The observables of a run.
    Observe,
    /// The snapshot file.
    Snapshots,
    /// Snapshot interval in samples.
    SnapshotEvery,
    /// The checkpoint file.
    Checkpoint,
    /// Periodic checkpoint interval.
    CheckpointEvery,
    /// The hydrostatic model variant.
    Model,
    /// The wall boundary condition of the hydrostatic model.
    WallBc,
    /// The measured κ correction c₀,c₁ of the kappa-md model.
    Kappa,
    /// A JSON output file.
    Json,
    /// A CSV output file or folder.
    Csv,
    /// An SVG output file.
    Svg,
    /// An output folder.
    Out,
    /// The markdown report file.
    Report,
    /// The golden-data folder.
    GoldenDir,
    /// A shard `I/M` of a sweep.
    Shard,
    /// One point of a sweep.
    Point,
    /// Worker threads.
    Threads,
    /// The initial state of a MD run.
    Start,
    /// The radial grid of the per-bin collisional virial.
    VirialGrid,
    /// Anything else, by its name (a sweep-spec entry, an internal argument).
    Other(Cow<'static, str>),
}

impl Param {
    /// The name the library uses for this parameter in messages.
    pub fn name(&self) -> &str {
        match self {
            Param::Omega => "Ω",
            Param::Lambda => "Λ",
            Param::Mu => "μ",
            Param::MuWall => "μ_w",
            Param::TWall => "T_w",
            Param::T0 => "T_0",
            Param::N => "N",
            Param::F => "f",
            Param::Nu => "ν",
            Param::ZOmega => "z_Ω",
            Param::RInt => "R_int",
            Param::Tc => "t_c",
            Param::BoxSide => "box side L",
            Param::K => "k",
            Param::Rtol => "rtol",
            Param::RtolMin => "smallest rtol",
            Param::Grid => "grid degree",
            Param::Nr => "nr",
            Param::Ntheta => "ntheta",
            Param::Ds0 => "ds0",
            Param::DsMax => "ds_max",
            Param::MaxSteps => "max_steps",
            Param::A1sqMax => "A1²/a0² max",
            Param::Points => "points",
            Param::Kmax => "kmax",
            Param::Bins => "bins",
            Param::Cpp => "cpp",
            Param::WarmupCpp => "warmup_cpp",
            Param::SampleEveryCpp => "sample_every_cpp",
            Param::SampleEveryTime => "sample_every_time",
            Param::P1BinWidth => "p1_bin_width",
            Param::Observe => "observe",
            Param::Snapshots => "snapshots",
            Param::SnapshotEvery => "snapshot_every",
            Param::Checkpoint => "checkpoint",
            Param::CheckpointEvery => "checkpoint_every",
            Param::Model => "model",
            Param::WallBc => "wall_bc",
            Param::Kappa => "kappa",
            Param::Json => "JSON file",
            Param::Csv => "CSV output",
            Param::Svg => "SVG file",
            Param::Out => "output",
            Param::Report => "report file",
            Param::GoldenDir => "golden directory",
            Param::Shard => "shard",
            Param::Point => "point",
            Param::Threads => "threads",
            Param::Start => "start",
            Param::VirialGrid => "virial_grid",
            Param::Other(s) => s,
        }
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl From<&'static str> for Param {
    fn from(s: &'static str) -> Self {
        Param::Other(Cow::Borrowed(s))
    }
}

impl From<String> for Param {
    fn from(s: String) -> Self {
        Param::Other(Cow::Owned(s))
    }
}

/// An input outside its allowed range.
///
/// `Display` gives one line, e.g. `invalid Ω = 0.5: allowed Ω > 1 (finite)`;
/// the command line shows the same line with the flag
/// (`invalid --omega = 0.5: ...`, see [`InvalidParameter::render`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct InvalidParameter {
    /// Which parameter.
    pub param: Param,
    /// The offending value, as given.
    pub value: String,
    /// The allowed range, in words or interval notation.
    pub allowed: String,
}

impl fmt::Display for InvalidParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(self.param.name()))
    }
}

impl InvalidParameter {
    /// Build from anything printable.
    pub fn new(
        param: impl Into<Param>,
        value: impl fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            param: param.into(),
            value: compact_number(value.to_string()),
            allowed: compact_numbers_in(&allowed.into()),
        }
    }

    /// The message with the parameter called `name` (the CLI passes the flag).
    pub fn render(&self, name: &str) -> String {
        format!("invalid {name} = {}: allowed {}", self.value, self.allowed)
    }

    /// `Ok(x)` if `x` is finite and `x > lo`, else the error.
    pub fn check_gt(param: impl Into<Param>, x: f64, lo: f64, allowed: &str) -> Result<f64, Self> {
        if x.is_finite() && x > lo {
            Ok(x)
        } else {
            Err(Self::new(param, x, allowed))
        }
    }

    /// `Ok(x)` if `x` is finite and `lo <= x <= hi`, else the error.
    pub fn check_in(
        param: impl Into<Param>,
        x: f64,
        lo: f64,
        hi: f64,
        allowed: &str,
    ) -> Result<f64, Self> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(x)
        } else {
            Err(Self::new(param, x, allowed))
        }
    }
}

/// A long plain decimal (Rust prints `1e300_f64` with 301 digits) in
/// exponent form; anything else unchanged.
fn compact_number(v: String) -> String {
    // (an integer of up to 21 digits is an integer flag: left as is)
    let long = if v.contains('.') {
        v.len() > 16
    } else {
        v.len() > 21
    };
    if long
        && v.bytes()
            .all(|b| b.is_ascii_digit() || b == b'.' || b == b'-')
        && let Ok(x) = v.parse::<f64>()
    {
        return format!("{x:e}");
    }
    v
}

/// `text` with every long plain decimal in it (more than 30 characters:
/// `0.000…01`, the 301 digits of `1e300`) in exponent form ([`compact_number`]); the rest unchanged.
pub(crate) fn compact_numbers_in(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut run = String::new();
    let flush = |run: &mut String, out: &mut String| {
        // (only runs longer than any number this crate prints on purpose)
        let r = std::mem::take(run);
        if r.len() > 30 {
            // (a full stop after the number stays: `x = 1000…0.`)
            let stop = r.ends_with('.');
            out.push_str(&compact_number(r.trim_end_matches('.').to_string()));
            if stop {
                out.push('.');
            }
        } else {
            out.push_str(&r);
        }
    };
    for c in text.chars() {
        if c.is_ascii_digit() || c == '.' || (c == '-' && run.is_empty()) {
            run.push(c);
        } else {
            flush(&mut run, &mut out);
            out.push(c);
        }
    }
    flush(&mut run, &mut out);
    out
}

/// Test-only counters of full validations per thread, by parameter type: a
/// test shows that one command validates each parameter set once.
#[cfg(test)]
mod compact_tests {
    #[test]
    fn item8_long_numbers_in_messages_are_in_exponent_form() {
        let tiny = format!("{}", 1e-300_f64);
        let huge = format!("{}", 1e300_f64);
        assert!(tiny.len() > 300 && huge.len() > 300);
        let e = super::InvalidParameter::new(
            "x",
            1e300_f64,
            format!(
                "0 < interval ≤ the measured length cpp = {tiny} (or {huge}); 1 ≤ N ≤ 10000000, Ω ≥ 1.0454545454545454"
            ),
        );
        let m = e.to_string();
        assert!(m.len() < 200, "{m}");
        assert!(m.contains("cpp = 1e-300") && m.contains("or 1e300"), "{m}");
        assert!(m.contains("invalid x = 1e300"), "{m}");
        assert_eq!(
            super::compact_numbers_in(&format!("stopped at x = {huge}. Step")),
            "stopped at x = 1e300. Step"
        );
        // Short numbers, ranges and words are left alone.
        assert!(
            m.contains("1 ≤ N ≤ 10000000, Ω ≥ 1.0454545454545454"),
            "{m}"
        );
    }
}

#[cfg(test)]
pub(crate) mod validation_count {
    use std::cell::Cell;

    /// Which validated type.
    #[derive(Clone, Copy)]
    pub(crate) enum Kind {
        /// `HydroParams::new`.
        Hydro,
        /// `MdConfig::check`.
        Md,
    }

    thread_local! {
        static COUNTS: [Cell<usize>; 2] = const { [Cell::new(0), Cell::new(0)] };
    }

    /// Count one validation of `kind` on this thread.
    pub(crate) fn count(kind: Kind) {
        COUNTS.with(|c| c[kind as usize].set(c[kind as usize].get() + 1));
    }

    /// Validations of `kind` so far on this thread.
    pub(crate) fn get(kind: Kind) -> usize {
        COUNTS.with(|c| c[kind as usize].get())
    }
}
