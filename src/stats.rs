//! Block averaging and standard errors (placeholder).
