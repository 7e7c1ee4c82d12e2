//! The registry of named validation scenes (placeholder).
