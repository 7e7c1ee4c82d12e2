//! Integration tests: stability.
