//! (placeholder: see hydro/mod.rs)
