//! Marginal stability of the annular state (placeholder).
