//! Integration tests: hydro2d.
