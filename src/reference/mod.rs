//! Literature references the validation checks compare against.
//!
//! | module | what |
//! |---|---|
//! | [`eos`] | hard-disk equations of state: Henderson, the virial series with B2…B10 (Clisby & McCoy 2006), its Padé resummation |
pub mod eos;
