//! Integration tests: md_engine.
