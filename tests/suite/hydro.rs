//! Integration tests: hydro.
