//! The one table from library parameters to command-line flags.
//!
//! The library names a parameter by what it is ([`Param`]); only here is
//! it known which flag sets it, so that an error shown to a user names the
//! flag to change (`invalid --omega = 0.5: allowed Ω > 1 (finite)`).
use crate::{InvalidParameter, Param};

/// The flag that sets `p`, or `None` for a parameter that no flag sets
/// directly (a sweep-spec entry, an internal argument).
pub fn flag(p: &Param) -> Option<&'static str> {
    Some(match p {
        Param::Omega => "--omega",
        Param::Lambda => "--lambda",
        Param::Mu => "--mu",
        Param::MuWall => "--mu-wall",
        Param::TWall => "--t-wall",
        Param::T0 => "--t0",
        Param::N => "--n",
        Param::F => "--f",
        Param::Nu => "--nu",
        Param::ZOmega => "--z-omega",
        Param::RInt => "--r-int",
        Param::Tc => "--tc",
        Param::BoxSide => "--box",
        Param::K => "--k",
        Param::Rtol => "--rtol",
        Param::RtolMin => "--rtol-min",
        Param::Grid => "--grid",
        Param::Nr => "--nr",
        Param::Ntheta => "--ntheta",
        Param::Ds0 => "--ds0",
        Param::DsMax => "--ds-max",
        Param::MaxSteps => "--max-steps",
        Param::A1sqMax => "--a1sq-max",
        Param::Points => "--points",
        Param::Kmax => "--kmax",
        Param::Bins => "--bins",
        Param::Cpp => "--cpp",
        Param::WarmupCpp => "--warmup-cpp",
        Param::SampleEveryCpp => "--sample-every-cpp",
        Param::SampleEveryTime => "--sample-every-time",
        Param::P1BinWidth => "--p1-bin-width",
        Param::Observe => "--observe",
        Param::Snapshots => "--snapshots",
        Param::SnapshotEvery => "--snapshot-every",
        Param::Checkpoint => "--checkpoint",
        Param::CheckpointEvery => "--checkpoint-every",
        Param::Model => "--model",
        Param::WallBc => "--wall-bc",
        Param::Kappa => "--kappa",
        Param::Json => "--json",
        Param::Csv => "--csv",
        Param::Svg => "--svg",
        Param::Out => "--out",
        Param::Report => "--report",
        Param::GoldenDir => "--golden-dir",
        Param::Shard => "--shard",
        Param::Point => "--point",
        Param::Threads => "--threads",
        Param::Start => "--start",
        Param::VirialGrid | Param::Other(_) => return None,
    })
}

/// `text` (an error message containing `p`'s one-line message) with the
/// parameter called by its flag.
pub fn with_flag(text: &str, p: &InvalidParameter) -> String {
    match flag(&p.param) {
        Some(f) => text.replace(&p.to_string(), &p.render(f)),
        None => text.to_string(),
    }
}

/// `p`'s one-line message with its flag (`invalid --omega = ...`).
pub fn render(p: &InvalidParameter) -> String {
    with_flag(&p.to_string(), p)
}
