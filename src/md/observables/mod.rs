//! MD observables (placeholder).
