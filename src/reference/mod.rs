//! Literature references: hard-disk equations of state (placeholder).
