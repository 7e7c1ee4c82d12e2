//! Integration tests: md_observables.
